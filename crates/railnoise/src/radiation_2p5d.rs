//! 2.5D radiation of the FE track (rail and slab) to receivers: the
//! structure's surface velocity, Fourier-transformed along x, drives one 2-D
//! acoustic problem per axial wavenumber κ in the cross-section
//! ([`railnoise_helmholtz::reduced`], [`railnoise_helmholtz::two_half_d`]).
//!
//! Per band (one frequency):
//!
//! 1. the track's harmonic displacement for the contact force (computed once per band and
//!    shared: [`track_pressure_from`]) gives, per face of `rail_surface` and
//!    `track_surface` that spans x, its normal velocity as a function of x — Lagrange
//!    interpolation through the face's node layers along x ([`FaceProfile`]), so the
//!    transform v̂_n(κ) = ∫ v_n w e^{iκx} dx is that of the FE field itself (Gauss–Legendre
//!    on each face). The centroid (midpoint) rule used before aliased above κ = π/Δx — with
//!    the rail's 0.1 m elements above 1.7 kHz; the interpolant has no such cut, so no finer
//!    structural x-mesh is needed;
//! 2. each face is placed at the projection of its centroid on the nearest wall edge of the
//!    same component in the 2-D section (within 3 cm; the rest is counted in
//!    [`TrackRadiationBand::dropped_fraction`]);
//! 3. per solved κ of an [`InterpolatedRule`], one LU of the 2-D system (the K, M and
//!    infinite-element matrices assembled once per band and combined per κ on one symbolic
//!    analysis; the factorisations parallel over κ with rayon, one solver and matrix
//!    workspace per thread) and 2·(components) right-hand sides (rail and slab at ±κ), the
//!    loads one sparse product with e^{iκx} at the faces' shared Gauss points
//!    (a `WallSource`); the receivers' amplitudes a = Σ w_i u_i from functionals located
//!    once per band ([`railnoise_helmholtz::reduced::PointFunctional`]);
//! 4. the amplitudes interpolated to the fine rule, the outgoing phase e^{−ik_eff μ} put
//!    back, p(x) = (1/2π)Σ_j w_j [p̂(κ_j) e^{−iκ_j x} + p̂(−κ_j) e^{iκ_j x}].
//!
//! **κ count and the evanescent cut.** L is the source's extent along x, given to
//! [`track_pressure_profiles`] as its half-length: the finite track's length, or the
//! periodic track's span window ((2N + 1) spans, [`crate::fe_chain::radiation`]); the
//! section is the seed's cross-section either way. Quadrature (fine) propagating points:
//! `kappa_per_radian` × k(L/2 + s_max) (the integrand's phase: the source's extent along
//! x and the receivers' distance), at least `min_kappa`; solved propagating points:
//! `kappa_per_radian_solved` × k(L/2 + s_near), s_near the farthest receiver's distance to
//! the envelope where its phase is taken out (≈ 0.6 m instead of 30.75 m: 6–10× fewer
//! LUs); evanescent points on [k, κ_max] (solved): `kappa_per_radian` × (κ_max − k)(L/2 +
//! |x|_max). The tail is cut at κ_max where the slowest decay, e^{−√(κ²−k²) s_min} (s_min:
//! nearest receiver to the rail surface), has fallen by `evanescent_decades` decades
//! ([`TRACK_EVANESCENT_DECADES`], 6, by default).
//!
//! ## The two sections ([`SectionShape`])
//!
//! * [`SectionShape::Compact`] (the default): the half disc of radius 0.5 m about the rail's
//!   foot centre on the slab top ([`compact_section`]); the infinite elements carry the
//!   field to every receiver beyond it, over the slab-top plane taken as an infinite rigid
//!   baffle (the slab's edges 0.52 m from the rail and the 0.53 m step down to the ground
//!   are not in it); the second rail is the mirror image, p(y) + p(−y) (the rails do not
//!   scatter each other's sound). Only the slab top inside the disc radiates (the slab's
//!   share is 0.1 % in the seed). DOFs ∝ area·f²: at 8 P2/λ about 0.39 m² of air.
//! * [`SectionShape::Quarter`]: the quarter disc y ≥ 0 about (0, ground) with the whole
//!   slab-track block, the symmetry plane y = 0 and the ground at the base-plate bottom
//!   ([`track_section`]); radius ≥ 1.58 m, so ≥ 6.5× the compact section's DOFs.
//!
//! Premise of the compact section, checked on the exact point-over-plane case (1 kHz,
//! receivers at 7.5 m and 30 m and one at 1.4 m, 540 κ; `cargo test -p railnoise --test
//! radiation_2p5d small_envelope`): relative error 1.5·10⁻³ with a 0.3 m half disc (863
//! DOFs), 8.4·10⁻⁴ at 0.5 m (2 125 DOFs), 1.2·10⁻³ at 1.0 m (7 214 DOFs) — the infinite
//! elements take the field to 30 m as accurately from the small disc as from the large one.
//!
//! **The wheel is not in this model** (no wheel, no baffle above the rail): the wheel's
//! scattering and shielding of the rail's sound are missing (the 3-D chain has them); the
//! wheel's own radiation is [`crate::radiation_axisym`]'s. Receivers with y < 0 are
//! mirrored to |y|; receivers below the slab top are outside the compact model.
//!
//! Convergence in κ (quarter section, seed track, 315 Hz, 1 N, V1–V9 at 1 m,
//! `RAILNOISE_SLOW_TESTS=1 cargo test -p railnoise --test radiation_2p5d`): the rail's
//! levels with 31 and 60 κ agree to 0.16 dB.
//!
//! # Current limitations
//!
//! * The compact section's infinite slab-top baffle: the slab edges, the ground 0.53 m
//!   lower and the slab faces outside the disc are missing.
//! * The rail's end caps (the finite 8-span model's ends) do not radiate.
//! * The κ rule is sized by the source's length (above): a long source (the periodic
//!   track's window of ±N spans) needs proportionally more κ; no node is placed at the
//!   rail's free-wave poles near the real κ axis.
//! * No wheel in the track's section (see above).

use std::time::Instant;

use railnoise_core::c64;
use railnoise_fem::{FeSpace, Par, MAX_NODES};
use railnoise_helmholtz::reduced::{
    arc_points, plane_mesh_graded, PlaneInfiniteBoundary, PointFunctional, ReducedModel,
    ReducedSpec, Reduction,
};
use railnoise_helmholtz::two_half_d::{cross_wavenumber, InterpolatedRule, WavenumberRule};
use railnoise_helmholtz::HelmholtzError;
use railnoise_mesh::{chn60_profile, Mesh, TrackSpec};
use railnoise_structure::SeedStructure;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Errors of the 2.5D track radiation.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Radiation2p5dError {
    /// The structure's response failed.
    #[error(transparent)]
    Structure(#[from] railnoise_structure::StructureError),
    /// The acoustic model failed (mesh, options, solve).
    #[error(transparent)]
    Helmholtz(#[from] HelmholtzError),
    /// The structure's FE space (its face sets) failed.
    #[error(transparent)]
    Fem(#[from] railnoise_fem::FemError),
}

/// Rail foot width and height of the CHN60 section, m (the box that tells rail faces from slab faces).
const RAIL_BOX: [f64; 2] = [0.150, 0.176];

/// The 2-D air section of the 2.5D track model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SectionShape {
    /// The quarter disc y ≥ 0 about (0, ground) with the whole slab-track block, the symmetry
    /// plane y = 0 and the ground at the base-plate bottom ([`track_section`]); `radius` must
    /// clear the base plate (> 1.575 m for the seed).
    Quarter,
    /// The half disc about the rail over the slab top ([`compact_section`]): the infinite
    /// elements carry the field beyond it over the slab-top plane taken as an infinite rigid
    /// baffle; the second rail is the mirror image (p(y) + p(−y)).
    Compact,
}

/// Decades of evanescent decay at the nearest receiver where the track's κ tail is cut
/// by default. The tail beyond the cut falls with the decades as 2.7·10⁻³, 6.4·10⁻⁵ at 2,
/// 4 decades (relative to the nearest receiver's field, point over the plane: the test
/// `evanescent_cut_converges_with_the_decades`), so 6 decades leave about 10⁻⁶ (10⁻⁵ dB).
/// The verification's cut ([`railnoise_helmholtz::two_half_d::EVANESCENT_DECADES`], 12)
/// doubles the evanescent solves, which were about 250 of the solved κ in every band.
pub const TRACK_EVANESCENT_DECADES: f64 = 6.0;

/// Options of the 2.5D track radiation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackRadiationOptions {
    /// P2 elements per wavelength in the cross-section.
    pub elements_per_wavelength: f64,
    /// Element size on the rail, m (its profile's detail; capped by the wavelength size).
    pub h_rail: f64,
    /// The section's shape.
    pub section: SectionShape,
    /// Envelope radius, m: about (0, ground) for [`SectionShape::Quarter`], about the rail's
    /// foot centre on the slab top for [`SectionShape::Compact`].
    pub radius: f64,
    /// Radial order of the infinite elements.
    pub ie_order: usize,
    /// κ points per radian of the integrand's phase: k(L/2 + s_max) on the propagating part,
    /// (κ_max − k)(L/2 + |x|_max) on the evanescent part.
    pub kappa_per_radian: f64,
    /// Solved propagating κ points per radian of k(L/2 + s_near), s_near the farthest
    /// receiver's distance to where its outgoing phase e^{−ik_eff μ} is taken out (the
    /// envelope); the amplitudes are interpolated to the `kappa_per_radian` rule.
    pub kappa_per_radian_solved: f64,
    /// Decades of evanescent decay at the nearest receiver where the κ tail is cut.
    pub evanescent_decades: f64,
    /// Smallest number of propagating κ points (half as many evanescent at least).
    pub min_kappa: usize,
}

impl Default for TrackRadiationOptions {
    fn default() -> Self {
        TrackRadiationOptions {
            elements_per_wavelength: 8.0,
            h_rail: 0.01,
            section: SectionShape::Compact,
            radius: 0.5,
            ie_order: 6,
            kappa_per_radian: 0.6,
            kappa_per_radian_solved: 1.0,
            evanescent_decades: TRACK_EVANESCENT_DECADES,
            min_kappa: 24,
        }
    }
}

impl TrackRadiationOptions {
    /// The quarter-disc model of radius 1.8 m (the whole slab-track block in the section).
    pub fn quarter() -> Self {
        TrackRadiationOptions {
            section: SectionShape::Quarter,
            radius: 1.8,
            ..Default::default()
        }
    }
}

/// Complex pressure (Pa) at the receivers, per component, in one band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackRadiationBand {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Unknowns of the 2-D problem.
    pub ndof: usize,
    /// Number of axial wavenumbers solved (one LU each).
    pub n_kappa: usize,
    /// Number of axial wavenumbers of the inverse transform (the propagating ones beyond
    /// `n_kappa` interpolated: [`InterpolatedRule`]).
    #[serde(default)]
    pub n_kappa_quadrature: usize,
    /// Element size in the air, m.
    pub element_size: f64,
    /// Propagating κ points (below k).
    pub n_propagating: usize,
    /// Components ("rail", "slab") and their pressures, one per receiver.
    pub components: Vec<(String, Vec<c64>)>,
    /// Per component: the fraction of the structure's ∫|v_n|² dS (side faces, end caps
    /// excluded) that found no wall edge of the section (slab faces outside the compact disc).
    pub dropped_fraction: Vec<f64>,
    /// Seconds for the band (structure response excluded).
    pub solve_s: f64,
}

/// The track geometry the FE track of [`crate::structures::seed_track`] is built on.
pub fn seed_track_spec(s: &crate::Scenario) -> TrackSpec {
    let st = &s.slab_track;
    TrackSpec {
        spans: st.spans as usize,
        span_m: s.fastener.spacing,
        slab: [st.slab.width, st.slab.thickness],
        mortar: [st.mortar.width, st.mortar.thickness],
        base: [st.base_plate.width, st.base_plate.thickness],
        ..Default::default()
    }
}

/// The 2-D air section of the track: quarter disc y ≥ 0 about (0, ground),
/// minus the rail and the slab-track block; face sets `arc`, `rail`, `slab`
/// (the slab track's exposed faces) and `walls` (all non-arc walls).
pub fn track_section(
    track: &TrackSpec,
    radius: f64,
    h: f64,
    h_rail: f64,
) -> Result<Mesh, HelmholtzError> {
    track.validate()?;
    let z0 = track.ground();
    let zt = track.slab_top();
    let (sw, bw) = (track.slab[0] / 2.0, track.base[0] / 2.0);
    let zb = zt - track.slab[1] - track.mortar[1];
    if radius <= bw + 0.1 {
        return Err(HelmholtzError::OutOfRange {
            field: "radius".into(),
            value: radius,
            allowed: format!("> base half-width + 0.1 m = {}", bw + 0.1),
        });
    }
    let hn = h.min(0.05);
    let seg = |a: [f64; 2], b: [f64; 2], h: f64| -> Vec<[f64; 2]> {
        let l = (b[0] - a[0]).hypot(b[1] - a[1]);
        let n = (l / h).ceil().max(1.0) as usize;
        (0..n)
            .map(|i| {
                let t = i as f64 / n as f64;
                [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
            })
            .collect()
    };
    let mut outer = Vec::new();
    outer.extend(seg([0.0, zt], [sw, zt], hn));
    outer.extend(seg([sw, zt], [sw, zb], hn));
    outer.extend(seg([sw, zb], [bw, zb], hn));
    outer.extend(seg([bw, zb], [bw, z0], hn));
    outer.extend(seg([bw, z0], [radius, z0], h));
    let mut arc = arc_points([0.0, z0], radius, 0.0, std::f64::consts::FRAC_PI_2, h);
    arc.pop();
    outer.extend(arc);
    outer.extend(seg([0.0, z0 + radius], [0.0, zt], h));
    let rail: Vec<[f64; 2]> = chn60_profile()
        .iter()
        .map(|p| [p[0] + track.rail_y, p[1]])
        .collect();
    let mut mesh = plane_mesh_graded(&outer, &[rail], h, h_rail.min(h), [0.0, z0], radius, &[])?;
    let faces = railnoise_mesh::boundary_faces(&mesh);
    let tol = 1e-9;
    let ry = track.rail_y;
    let in_rail = |p: [f64; 3]| {
        (p[0] - ry).abs() <= RAIL_BOX[0] / 2.0 + 1e-6 && p[1] >= -RAIL_BOX[1] - 1e-6 && p[1] <= 1e-6
    };
    let on_arc =
        |p: [f64; 3]| ((p[0].powi(2) + (p[1] - z0).powi(2)).sqrt() - radius).abs() < 1e-6 * radius;
    let (mut rail_f, mut slab_f) = (Vec::new(), Vec::new());
    for f in &faces {
        let c = &f.nodes[..f.face_type.n_corners()];
        let pts: Vec<[f64; 3]> = c.iter().map(|&n| mesh.nodes[n]).collect();
        if pts.iter().all(|p| on_arc(*p)) || pts.iter().all(|p| p[0].abs() <= tol) {
            continue; // envelope or symmetry line
        }
        if pts
            .iter()
            .all(|p| (p[1] - z0).abs() <= tol && p[0] >= bw - tol)
        {
            continue; // the ground beside the track
        }
        if pts.iter().all(|p| in_rail(*p)) {
            rail_f.push(f);
        } else {
            slab_f.push(f);
        }
    }
    mesh.add_face_set("rail", railnoise_mesh::surface::face_blocks(rail_f))?;
    mesh.add_face_set("slab", railnoise_mesh::surface::face_blocks(slab_f))?;
    Ok(mesh)
}

/// The compact 2-D air section: the half disc of radius `radius` about the rail's foot
/// centre on the slab top, (rail_y, slab_top), over the slab-top line, minus the rail;
/// face sets `arc`, `rail`, `slab` (the slab top inside the disc) and `walls`.
pub fn compact_section(
    track: &TrackSpec,
    radius: f64,
    h: f64,
    h_rail: f64,
) -> Result<Mesh, HelmholtzError> {
    track.validate()?;
    let zt = track.slab_top();
    let ry = track.rail_y;
    let lo = RAIL_BOX[1] + track.fastener_height + 0.05;
    let hi = (track.slab[0] / 2.0 - ry).min(ry);
    if !(radius >= lo && radius <= hi) {
        return Err(HelmholtzError::OutOfRange {
            field: "compact section radius".into(),
            value: radius,
            allowed: format!(
                "[{lo:.3}, {hi:.3}] m (clear of the rail by 5 cm, inside the slab top and y ≥ 0)"
            ),
        });
    }
    let centre = [ry, zt];
    let outer = arc_points(centre, radius, 0.0, std::f64::consts::PI, h);
    let rail: Vec<[f64; 2]> = chn60_profile().iter().map(|p| [p[0] + ry, p[1]]).collect();
    let mut mesh = plane_mesh_graded(&outer, &[rail], h, h_rail.min(h), centre, radius, &[])?;
    let faces = railnoise_mesh::boundary_faces(&mesh);
    let on_arc = |p: [f64; 3]| {
        ((p[0] - ry).hypot(p[1] - zt) - radius).abs() < h * h / (2.0 * radius) + 1e-6 * radius
    };
    let in_rail = |p: [f64; 3]| {
        (p[0] - ry).abs() <= RAIL_BOX[0] / 2.0 + 1e-6 && p[1] >= -RAIL_BOX[1] - 1e-6 && p[1] <= 1e-6
    };
    let (mut rail_f, mut slab_f) = (Vec::new(), Vec::new());
    for f in &faces {
        let c = &f.nodes[..f.face_type.n_corners()];
        let pts: Vec<[f64; 3]> = c.iter().map(|&n| mesh.nodes[n]).collect();
        if pts.iter().all(|p| on_arc(*p)) {
            continue;
        }
        if pts.iter().all(|p| (p[1] - zt).abs() <= 1e-9) {
            slab_f.push(f);
        } else if pts.iter().all(|p| in_rail(*p)) {
            rail_f.push(f);
        }
    }
    mesh.add_face_set("rail", railnoise_mesh::surface::face_blocks(rail_f))?;
    mesh.add_face_set("slab", railnoise_mesh::surface::face_blocks(slab_f))?;
    Ok(mesh)
}

/// One wall edge of the section (or of the wheel's meridian): DOFs, nodes' plane coordinates.
pub(crate) struct WallEdge {
    /// The pressure DOFs of the edge's nodes.
    pub(crate) dofs: Vec<usize>,
    /// The nodes' coordinates in the plane (x, y, 0).
    pub(crate) coords: Vec<[f64; 3]>,
}

/// The edges of face set `set` of `model`'s 2-D mesh, in the set's order.
pub(crate) fn wall_edges(model: &ReducedModel, set: &str) -> Result<Vec<WallEdge>, HelmholtzError> {
    let space = model.space();
    let mut out = Vec::new();
    for fb in space.face_set(set)? {
        for f in 0..fb.len() {
            let nodes = fb.nodes(f);
            out.push(WallEdge {
                dofs: nodes.iter().map(|&n| space.dof(n, 0)).collect(),
                coords: nodes.iter().map(|&n| space.nodes()[n]).collect(),
            });
        }
    }
    Ok(out)
}

/// Farthest a 3-D face's centroid may lie from the section's wall (the coarse FE rail
/// profile against the section's CHN60 polygon differs by millimetres), m.
const PROJECTION_TOLERANCE: f64 = 0.03;

/// The normal velocity of one radiating 3-D face as a function of x: Lagrange
/// interpolation through the face's node layers along x (2 or 3), times the face's width
/// in the cross-section (area / length along x), so ∫ v_n(x) w dx over the face is its
/// volume velocity.
#[derive(Debug, Clone)]
pub struct FaceProfile {
    /// Cross-section position (|y|, z) of the centroid, m.
    pub yz: [f64; 2],
    /// Node layers along x, m (ascending).
    pub x: Vec<f64>,
    /// v_n at each layer (mean over its nodes), m/s.
    pub v: Vec<c64>,
    /// Width in the cross-section, m.
    pub width: f64,
}

impl FaceProfile {
    /// ∫ v_n(x) w e^{iκx} dx over the face (Gauss–Legendre on the interpolant).
    pub fn transform(&self, kappa: f64, gl: &(Vec<f64>, Vec<f64>)) -> c64 {
        let (a, b) = (self.x[0], self.x[self.x.len() - 1]);
        let (c, hw) = (0.5 * (a + b), 0.5 * (b - a));
        let mut s = c64::new(0.0, 0.0);
        for (t, w) in gl.0.iter().zip(&gl.1) {
            let x = c + hw * t;
            s += self.value_at(x) * c64::new(0.0, kappa * x).exp() * w;
        }
        s * (hw * self.width)
    }

    /// v_n(x): the Lagrange interpolant through the node layers.
    pub fn value_at(&self, x: f64) -> c64 {
        let mut v = c64::new(0.0, 0.0);
        for (i, (xi, vi)) in self.x.iter().zip(&self.v).enumerate() {
            let mut l = 1.0;
            for (j, xj) in self.x.iter().enumerate() {
                if i != j {
                    l *= (x - xj) / (xi - xj);
                }
            }
            v += *vi * l;
        }
        v
    }

    /// Σ v_n A over the face (the transform at κ = 0).
    pub fn volume_velocity(&self) -> c64 {
        self.transform(0.0, &railnoise_fem::gauss_legendre(4))
    }

    /// ∫|v_n|² dS over the face estimated from its layers: the layers' mean |v_n|² times
    /// the face's area (width × extent), m⁴/s².
    pub fn energy(&self) -> f64 {
        self.v.iter().map(|v| v.norm_sqr()).sum::<f64>() / self.v.len() as f64
            * self.width
            * (self.x[self.x.len() - 1] - self.x[0])
    }
}

/// The x-profiles of the faces of `set` that span x (the rail's end caps are left out),
/// from the full displacement `full`; the cross-section position is (|y|, z).
pub fn face_profiles(
    structure: &SeedStructure,
    set: &str,
    frequency_hz: f64,
    full: &[c64],
) -> Result<Vec<FaceProfile>, Radiation2p5dError> {
    face_profiles_by(
        &structure.model.space,
        set,
        frequency_hz,
        full,
        |p| p[0],
        None,
        |c| [c[1].abs(), c[2]],
    )
}

/// Profiles of the faces of `set` of the structural space `space` (a [`SeedStructure`]'s, or
/// the periodic cell's) for its full nodal displacement `full`, along the layer coordinate
/// `coord` (x for the track, shifted to a span's place for the periodic cell; the angle φ
/// about the axle for the wheel: `period` 2π unwraps it across the seam), with the 2-D
/// position `section(centroid)`. Faces of zero extent in `coord` are left out.
pub fn face_profiles_by(
    space: &FeSpace,
    set: &str,
    frequency_hz: f64,
    full: &[c64],
    coord: impl Fn([f64; 3]) -> f64,
    period: Option<f64>,
    section: impl Fn([f64; 3]) -> [f64; 2],
) -> Result<Vec<FaceProfile>, Radiation2p5dError> {
    let faces = railnoise_structure::seed::face_normal_velocities(space, set, frequency_hz, full)?;
    let iw = c64::new(0.0, 2.0 * std::f64::consts::PI * frequency_hz);
    let mut out = Vec::with_capacity(faces.len());
    let mut i = 0usize;
    for fb in space.face_set(set)? {
        for f in 0..fb.len() {
            let nodes = fb.nodes(f);
            // face_normal_velocities skips faces of zero area: match by centroid
            let nv = fb.element().n_corners();
            let mut c = [0.0; 3];
            for &n in &nodes[..nv] {
                let p = space.nodes()[n];
                (0..3).for_each(|d| c[d] += p[d] / nv as f64);
            }
            let Some(fv) = faces.get(i) else { break };
            if (0..3).map(|d| (fv.centroid[d] - c[d]).abs()).sum::<f64>() > 1e-12 {
                continue; // the zero-area face the list skipped
            }
            i += 1;
            let c0 = coord(fv.centroid);
            let xs: Vec<f64> = nodes
                .iter()
                .map(|&n| {
                    let x = coord(space.nodes()[n]);
                    match period {
                        Some(t) => x - t * ((x - c0) / t).round(),
                        None => x,
                    }
                })
                .collect();
            let (x0, x1) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, &x| {
                (m.0.min(x), m.1.max(x))
            });
            let len = x1 - x0;
            if len <= 1e-9 {
                continue; // end caps
            }
            let mut layers: Vec<(f64, c64, usize)> = Vec::new();
            for (&n, &x) in nodes.iter().zip(&xs) {
                let mut un = c64::new(0.0, 0.0);
                for d in 0..3 {
                    un += full.get(3 * n + d).copied().unwrap_or_default() * fv.normal[d];
                }
                match layers.iter_mut().find(|l| (l.0 - x).abs() <= 1e-6 * len) {
                    Some(l) => {
                        l.1 += un;
                        l.2 += 1;
                    }
                    None => layers.push((x, un, 1)),
                }
            }
            layers.sort_by(|a, b| a.0.total_cmp(&b.0));
            if layers.len() > 3 {
                // not a layered face: constant at its centroid value
                let u = fv.normal_velocity / iw;
                layers = vec![(x0, u, 1), (x1, u, 1)];
            }
            out.push(FaceProfile {
                yz: section(fv.centroid),
                x: layers.iter().map(|l| l.0).collect(),
                v: layers.iter().map(|l| iw * l.1 / l.2 as f64).collect(),
                width: fv.area / len,
            });
        }
    }
    Ok(out)
}

/// Where a face sits on the wall: the edge closest to its section point `face.yz` (measured
/// to the chord of the edge's end nodes, at the parameter t ∈ [0, 1] along it), if it lies
/// within `tolerance` (m), and the Line2/Line3 shape weights (DOF, N_i) of that point, which
/// spread the face's load onto the edge's DOFs. `None`: no edge that close.
pub(crate) fn place_on_profile(
    face: &FaceProfile,
    edges: &[WallEdge],
    tolerance: f64,
) -> Option<Vec<(usize, f64)>> {
    let q = face.yz;
    let mut best = (f64::INFINITY, 0usize, 0.0);
    for (e, ed) in edges.iter().enumerate() {
        let (a, b) = (ed.coords[0], ed.coords[1]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 {
            (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = [a[0] + t * d[0], a[1] + t * d[1]];
        let dist = (p[0] - q[0]).hypot(p[1] - q[1]);
        if dist < best.0 {
            best = (dist, e, t);
        }
    }
    let ed = edges.get(best.1).filter(|_| best.0 <= tolerance)?;
    let et = if ed.dofs.len() == 3 {
        railnoise_fem::CellType::Line3
    } else {
        railnoise_fem::CellType::Line2
    };
    let mut n = [0.0; MAX_NODES];
    let n = n.get_mut(..ed.dofs.len())?;
    et.shape_values([2.0 * best.2 - 1.0, 0.0, 0.0], n);
    Some(
        ed.dofs
            .iter()
            .zip(n.iter())
            .map(|(&d, &w)| (d, w))
            .collect(),
    )
}

/// Loads of one component: per face its profile and the (DOF, N_i) of its projection on
/// the section wall.
struct ComponentLoad {
    faces: Vec<FaceProfile>,
    weights: Vec<Vec<(usize, f64)>>,
    /// Fraction of ∫|v_n|² dS on faces with no wall edge within [`PROJECTION_TOLERANCE`].
    dropped: f64,
}

fn component_load(profiles: Vec<FaceProfile>, edges: &[WallEdge]) -> ComponentLoad {
    let mut load = ComponentLoad {
        faces: Vec::new(),
        weights: Vec::new(),
        dropped: 0.0,
    };
    let (mut kept, mut lost) = (0.0, 0.0);
    for f in profiles {
        let e2 = f.energy();
        let Some(weights) = place_on_profile(&f, edges, PROJECTION_TOLERANCE) else {
            lost += e2;
            continue;
        };
        kept += e2;
        load.weights.push(weights);
        load.faces.push(f);
    }
    load.dropped = if kept + lost > 0.0 {
        lost / (kept + lost)
    } else {
        0.0
    };
    load
}

/// The complex pressure at `receivers` (x, y, z) radiated in one band by the
/// track's rail and slab for a vertical contact force `force` (N) at
/// `frequency_hz`, by the 2.5D model. `track` must be the geometry `structure`
/// was built on.
pub fn track_pressure(
    structure: &SeedStructure,
    track: &TrackSpec,
    frequency_hz: f64,
    force: c64,
    receivers: &[[f64; 3]],
    o: &TrackRadiationOptions,
) -> Result<TrackRadiationBand, Radiation2p5dError> {
    let full = structure.harmonic_displacement(frequency_hz, force)?;
    track_pressure_from(structure, track, frequency_hz, &full, receivers, o)
}

/// [`track_pressure`] for the track's full nodal displacement `full` at `frequency_hz`
/// (computed once per band and shared with other paths).
pub fn track_pressure_from(
    structure: &SeedStructure,
    track: &TrackSpec,
    frequency_hz: f64,
    full: &[c64],
    receivers: &[[f64; 3]],
    o: &TrackRadiationOptions,
) -> Result<TrackRadiationBand, Radiation2p5dError> {
    let t0 = Instant::now();
    let profiles = track_profiles(structure, frequency_hz, full)?;
    let mut band = track_pressure_profiles(
        track,
        track.length() / 2.0,
        frequency_hz,
        profiles,
        receivers,
        o,
    )?;
    band.solve_s = t0.elapsed().as_secs_f64();
    Ok(band)
}

/// The components of the finite FE track `structure` for [`track_pressure_profiles`]:
/// ("rail", the profiles of `rail_surface`) and ("slab", of `track_surface`), each if the
/// structure radiates it, from its full nodal displacement `full`.
pub fn track_profiles(
    structure: &SeedStructure,
    frequency_hz: f64,
    full: &[c64],
) -> Result<Vec<(String, Vec<FaceProfile>)>, Radiation2p5dError> {
    let mut profiles = Vec::new();
    for (name, set3) in [("rail", "rail_surface"), ("slab", "track_surface")] {
        if !structure.radiating.iter().any(|s| s == set3) {
            continue;
        }
        profiles.push((
            name.to_string(),
            face_profiles(structure, set3, frequency_hz, full)?,
        ));
    }
    Ok(profiles)
}

/// The sizes one band of the 2.5D track model would have for a source of half-extent
/// `source_half_length` (m, about x = 0) along x: (DOFs of the 2-D section, κ solved, κ of
/// the quadrature, element size m). Meshes the section (no assembly, no solve; μ from the
/// envelope's circle, so the κ count may differ from the run's by a few): the `--dry-run`
/// listing.
pub fn track_band_plan(
    track: &TrackSpec,
    source_half_length: f64,
    frequency_hz: f64,
    receivers: &[[f64; 3]],
    o: &TrackRadiationOptions,
) -> Result<(usize, usize, usize, f64), Radiation2p5dError> {
    let k =
        2.0 * std::f64::consts::PI * frequency_hz / railnoise_core::Air::default().speed_of_sound;
    let (mesh, pole, h) = section_mesh(track, k, o)?;
    // P2 nodes plus the infinite elements' radial DOFs (order − 1 per arc node: the first
    // radial function is the arc node's own)
    let arc_nodes = mesh
        .face_set("arc")
        .map(|set| {
            let mut nodes: Vec<usize> = set
                .blocks
                .iter()
                .flat_map(|b| b.connectivity.iter().copied())
                .collect();
            nodes.sort_unstable();
            nodes.dedup();
            nodes.len()
        })
        .unwrap_or(0);
    let ndof = mesh.n_nodes() + arc_nodes * o.ie_order.saturating_sub(1);
    let recv = section_receivers(receivers, o.section == SectionShape::Compact);
    // μ of the envelope's circle (the run takes it from the infinite elements' edges)
    let mu: Vec<f64> = recv
        .iter()
        .map(|r| ((r[0] - pole[0]).hypot(r[1] - pole[1]) - o.radius).max(0.0))
        .collect();
    let rule = kappa_rule(track, source_half_length, k, &recv, receivers, &mu, o)?;
    Ok((ndof, rule.solved.len(), rule.fine.len(), h))
}

/// The section mesh for wavenumber `k`: (mesh, the infinite elements' pole, element size).
fn section_mesh(
    track: &TrackSpec,
    k: f64,
    o: &TrackRadiationOptions,
) -> Result<(Mesh, [f64; 2], f64), HelmholtzError> {
    let h = 2.0 * std::f64::consts::PI / k / o.elements_per_wavelength;
    let h = h.min(o.radius / 6.0);
    Ok(if o.section == SectionShape::Compact {
        (
            compact_section(track, o.radius, h, o.h_rail)?,
            [track.rail_y, track.slab_top()],
            h,
        )
    } else {
        (
            track_section(track, o.radius, h, o.h_rail)?,
            [0.0, track.ground()],
            h,
        )
    })
}

/// The receivers in the section, (|y|, z); the compact model adds the mirror rail's
/// receivers (−|y|, z) after them.
fn section_receivers(receivers: &[[f64; 3]], compact: bool) -> Vec<[f64; 2]> {
    let mut recv: Vec<[f64; 2]> = receivers.iter().map(|r| [r[1].abs(), r[2]]).collect();
    if compact {
        let mirror: Vec<[f64; 2]> = recv.iter().map(|r| [-r[0], r[1]]).collect();
        recv.extend(mirror);
    }
    recv
}

/// The κ rule of a band for a source of half-extent L/2 = `half` along x: solved
/// propagating nodes `kappa_per_radian_solved` × k(L/2 + s_near) (s_near: the farthest
/// receiver's distance to where its outgoing phase is taken out, `mu`), integrated on
/// `kappa_per_radian` × k(L/2 + s_max); evanescent `kappa_per_radian` × (κ_max − k)(L/2 +
/// |x|_max), solved. `track` gives the cross-section only (the rail's place).
fn kappa_rule(
    track: &TrackSpec,
    half: f64,
    k: f64,
    recv: &[[f64; 2]],
    receivers: &[[f64; 3]],
    mu: &[f64],
    o: &TrackRadiationOptions,
) -> Result<InterpolatedRule, HelmholtzError> {
    let rail_c = [track.rail_y, -RAIL_BOX[1] / 2.0];
    let dist = |r: &[f64; 2]| (r[0] - rail_c[0]).hypot(r[1] - rail_c[1]);
    let s_max = recv.iter().map(dist).fold(0.0, f64::max);
    let s_near = recv
        .iter()
        .zip(mu)
        .map(|(r, m)| dist(r) - m)
        .fold(0.0, f64::max);
    let s_min = recv
        .iter()
        .map(|r| (dist(r) - RAIL_BOX[1] / 2.0).max(0.05))
        .fold(f64::INFINITY, f64::min);
    let x_max = receivers.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
    if !(half.is_finite() && half > 0.0) {
        return Err(HelmholtzError::OutOfRange {
            field: "source half-length along x".into(),
            value: half,
            allowed: "a finite length > 0 m".into(),
        });
    }
    let n_fine = ((o.kappa_per_radian * k * (half + s_max)).ceil() as usize).max(o.min_kappa);
    let n_solved = ((o.kappa_per_radian_solved * k * (half + s_near)).ceil() as usize)
        .max(o.min_kappa)
        .min(n_fine);
    let kappa_max = WavenumberRule::evanescent_cut_decades(k, s_min, o.evanescent_decades)?;
    let n_evan = ((o.kappa_per_radian * (kappa_max - k) * (half + x_max)).ceil() as usize)
        .max(o.min_kappa.div_ceil(2));
    InterpolatedRule::new(k, n_solved, n_fine, n_evan, kappa_max)
}

/// The source of one component on the section's wall: per (wall DOF, x node) the
/// coefficient c, so the load at κ is f_d(κ) = Σ_u c_du e^{iκx_u} (Gauss–Legendre on the
/// faces' interpolants, faces sharing an x interval sharing its nodes): built once per band,
/// applied per κ as one sparse product, no exponential per face.
struct WallSource {
    /// (DOF, x-node index, coefficient).
    entries: Vec<(usize, usize, c64)>,
}

/// The faces' profiles of every component turned into [`WallSource`]s on one shared list of
/// x nodes; returns (x nodes, sources).
fn wall_sources(
    loads: &[(String, ComponentLoad)],
    gl: &(Vec<f64>, Vec<f64>),
    factor: c64,
) -> (Vec<f64>, Vec<WallSource>) {
    use std::collections::HashMap;
    let mut xs: Vec<f64> = Vec::new();
    let mut index: HashMap<i64, usize> = HashMap::new();
    let mut out = Vec::with_capacity(loads.len());
    for (_, l) in loads {
        let mut acc: HashMap<(usize, usize), c64> = HashMap::new();
        for (f, w) in l.faces.iter().zip(&l.weights) {
            let (a, b) = (f.x[0], f.x[f.x.len() - 1]);
            let (c, hw) = (0.5 * (a + b), 0.5 * (b - a));
            for (t, gw) in gl.0.iter().zip(&gl.1) {
                let x = c + hw * t;
                let v = f.value_at(x);
                let key = (x * 1e9).round() as i64;
                let u = *index.entry(key).or_insert_with(|| {
                    xs.push(x);
                    xs.len() - 1
                });
                let amp = factor * v * (gw * hw * f.width);
                for &(d, nw) in w {
                    *acc.entry((d, u)).or_default() += amp * nw;
                }
            }
        }
        let mut entries: Vec<(usize, usize, c64)> =
            acc.into_iter().map(|((d, u), c)| (d, u, c)).collect();
        entries.sort_unstable_by_key(|e| (e.0, e.1));
        out.push(WallSource { entries });
    }
    (xs, out)
}

/// The 2.5D pressure of the faces' x-profiles `profiles` (component name, which is also the
/// section's wall set: "rail", "slab") at `receivers`, at `frequency_hz`. `track` gives the
/// cross-section (the seed's); `source_half_length` (m) is the sources' half-extent along x
/// about x = 0, which sets the κ rule's density: `track.length() / 2` for the finite FE
/// track, the span window's for the periodic track.
///
/// Per band: the section meshed and assembled once, the receivers' functionals located
/// once, the sources reduced to wall sources (`WallSource`); per solved κ (rayon, one
/// workspace per thread): the system's values combined on one symbolic analysis, one LU, the 2·(number of
/// components) right-hand sides (±κ), the receivers' amplitudes; then the
/// [`InterpolatedRule`]'s inverse transform.
pub fn track_pressure_profiles(
    track: &TrackSpec,
    source_half_length: f64,
    frequency_hz: f64,
    profiles: Vec<(String, Vec<FaceProfile>)>,
    receivers: &[[f64; 3]],
    o: &TrackRadiationOptions,
) -> Result<TrackRadiationBand, Radiation2p5dError> {
    let t0 = Instant::now();
    let air = railnoise_core::Air::default();
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let k = omega / air.speed_of_sound;
    let compact = o.section == SectionShape::Compact;
    let (mesh, pole, h) = section_mesh(track, k, o)?;
    let model = ReducedModel::new(
        mesh,
        ReducedSpec {
            air,
            reduction: Reduction::TwoHalfD,
            infinite: PlaneInfiniteBoundary {
                face_set: "arc".into(),
                pole,
                order: o.ie_order,
            },
        },
    )?;
    let factor = c64::new(0.0, omega * air.density);
    let mut loads = Vec::new();
    for (name, faces) in profiles {
        let edges = wall_edges(&model, &name)?;
        let load = component_load(faces, &edges);
        loads.push((name, load));
    }
    let recv = section_receivers(receivers, compact);
    let functionals: Vec<PointFunctional> = recv
        .iter()
        .map(|r| model.point_functional(*r))
        .collect::<Result<_, _>>()?;
    let mu: Vec<f64> = functionals.iter().map(|f| f.mu).collect();
    let rule = kappa_rule(track, source_half_length, k, &recv, receivers, &mu, o)?;
    let kappa_max = rule.solved.kappa.iter().copied().fold(k, f64::max);
    // Gauss points per face: enough for κ_max·(face length)/2 radians of phase
    let longest = loads
        .iter()
        .flat_map(|(_, l)| l.faces.iter().map(|f| f.x[f.x.len() - 1] - f.x[0]))
        .fold(0.0, f64::max);
    let gl = railnoise_fem::gauss_legendre(
        ((kappa_max * longest / 2.0).ceil() as usize + 6).clamp(6, 64),
    );
    let (xs, sources) = wall_sources(&loads, &gl, factor);
    let n = model.n_dofs();
    let nc = loads.len();
    let solver0 = model.analysed_solver(Par::Seq)?;
    let nrec = recv.len();
    // per solved κ: the amplitude at each section receiver, per component, at +κ and −κ
    let hats: Vec<Vec<[c64; 2]>> = rule
        .solved
        .kappa
        .par_iter()
        .map_init(
            || {
                (
                    solver0.clone(),
                    vec![c64::new(0.0, 0.0); n * 2 * nc],
                    model.system_workspace(),
                    vec![c64::new(0.0, 0.0); xs.len()],
                )
            },
            |(solver, rhs, a, e), &kappa| -> Result<Vec<[c64; 2]>, HelmholtzError> {
                let ke = cross_wavenumber(c64::new(k, 0.0), kappa);
                for (ei, x) in e.iter_mut().zip(&xs) {
                    *ei = c64::new(0.0, kappa * x).exp();
                }
                rhs.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
                for (c, src) in sources.iter().enumerate() {
                    let (plus, rest) = rhs[2 * c * n..(2 * c + 2) * n].split_at_mut(n);
                    for &(d, u, cf) in &src.entries {
                        plus[d] += cf * e[u];
                        rest[d] += cf * e[u].conj();
                    }
                }
                model.solve_many_in(ke, 0, rhs, 2 * nc, solver, a)?;
                let mut out = Vec::with_capacity(nc * nrec);
                for c in 0..nc {
                    let (plus, minus) = (
                        &rhs[2 * c * n..(2 * c + 1) * n],
                        &rhs[(2 * c + 1) * n..(2 * c + 2) * n],
                    );
                    for f in &functionals {
                        out.push([f.amplitude(plus), f.amplitude(minus)]);
                    }
                }
                Ok(out)
            },
        )
        .collect::<Result<_, _>>()?;
    let nr = receivers.len();
    let kc = c64::new(k, 0.0);
    let mut components = Vec::new();
    let mut dropped = Vec::new();
    for (c, (name, l)) in loads.iter().enumerate() {
        let p: Vec<c64> = receivers
            .par_iter()
            .enumerate()
            .map(|(i, r)| {
                let mut sum = c64::new(0.0, 0.0);
                for j in (i..nrec).step_by(nr) {
                    let plus: Vec<c64> = hats.iter().map(|h| h[c * nrec + j][0]).collect();
                    let minus: Vec<c64> = hats.iter().map(|h| h[c * nrec + j][1]).collect();
                    sum += rule.inverse(kc, &plus, &minus, mu[j], r[0]);
                }
                sum
            })
            .collect();
        components.push((name.clone(), p));
        dropped.push(l.dropped);
    }
    Ok(TrackRadiationBand {
        frequency_hz,
        ndof: n,
        n_kappa: rule.solved.len(),
        n_kappa_quadrature: rule.fine.len(),
        n_propagating: rule.solved.n_propagating,
        element_size: h,
        components,
        dropped_fraction: dropped,
        solve_s: t0.elapsed().as_secs_f64(),
    })
}

/// A synthetic rail source for benchmarks and checks without the FE track: faces on every
/// edge of the CHN60 section polygon (at `track.rail_y`), elements of length `dx` along the
/// track's length, the normal velocity v_n(x) = e^{−iβx} (1 m/s; β complex for a decaying
/// wave) on each face (quadratic interpolation through three layers).
pub fn rail_wave_profiles(track: &TrackSpec, dx: f64, beta: c64) -> Vec<FaceProfile> {
    let p = chn60_profile();
    let half = track.length() / 2.0;
    let n = ((2.0 * half / dx.max(1e-3)).ceil() as usize).max(1);
    let step = 2.0 * half / n as f64;
    let mut out = Vec::with_capacity(n * p.len());
    for e in 0..p.len() {
        let (a, b) = (p[e], p[(e + 1) % p.len()]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if len <= 0.0 {
            continue;
        }
        let yz = [0.5 * (a[0] + b[0]) + track.rail_y, 0.5 * (a[1] + b[1])];
        for i in 0..n {
            let x0 = -half + i as f64 * step;
            let x = vec![x0, x0 + 0.5 * step, x0 + step];
            let v = x.iter().map(|&x| (-I * beta * x).exp()).collect();
            out.push(FaceProfile {
                yz,
                x,
                v,
                width: len,
            });
        }
    }
    out
}

const I: c64 = c64 { re: 0.0, im: 1.0 };
