//! 2.5D radiation of the FE track (rail and slab) to receivers: the
//! structure's surface velocity, Fourier-transformed along x, drives one 2-D
//! acoustic problem per axial wavenumber κ in the cross-section
//! ([`railnoise_helmholtz::reduced`], [`railnoise_helmholtz::two_half_d`]).
//!
//! Per band (one frequency):
//!
//! 1. the track's harmonic displacement for the contact force
//!    ([`SeedStructure::harmonic_displacement`]) gives the normal velocity
//!    v_n of every face of `rail_surface` and `track_surface`;
//! 2. each 3-D face whose normal lies in the cross-section (|n_x| < ½; the
//!    rail's end caps are left out) becomes a line load at the projection of
//!    its centroid on the nearest wall edge of the same component in the
//!    2-D section: v̂_n(κ) = Σ_faces v_n A e^{iκx_c} (midpoint rule along x; the
//!    total flux Σ v_n A is conserved exactly);
//! 3. per κ of a [`WavenumberRule`] (propagating points ∝ k(L/2 + s_max),
//!    evanescent tail to the decay cut or the Nyquist wavenumber π/Δx of the
//!    faces' sampling along x, whichever is lower), one LU of the 2-D system and four
//!    right-hand sides (rail and slab at ±κ); the receivers' p̂ from the FE
//!    field or the radial IE expansion;
//! 4. p(x) = (1/2π)Σ_j w_j [p̂(κ_j) e^{−iκ_j x} + p̂(−κ_j) e^{iκ_j x}].
//!
//! Geometry: the seed's quarter domain y ≥ 0 over the rigid ground at the
//! base-plate bottom, the symmetry plane y = 0 (the second rail mirrored, as
//! in the 3-D chain), the rail (CHN60) and the slab-track block as walls, 2-D
//! infinite elements on the arc of radius `radius` about (0, ground).
//! **The wheel is ignored** in this model (no wheel, no baffle above the
//! rail): it is an x-invariant section, so the wheel's scattering and
//! shielding of the rail's sound are not in it — the 3-D chain has them.
//! Receivers with y < 0 are mirrored to |y|.
//!
//! Cost (measured, dev profile, the 2 cores shared at load ≈ 19): 315 Hz, 8 P2/λ,
//! 2 296 DOFs per 2-D problem; 1250 Hz: 13 918 DOFs, 72 κ, 42 s for the band.
//! The DOFs grow as f² and the κ count as f (the phase k(L/2 + s) of the
//! integrand), so the band cost grows as f³ or faster: 5 kHz would need
//! ≈ 2·10⁵ DOFs and ≈ 300 κ — far from the 5-minute target for all
//! 18 bands. A stationary-phase far-field evaluation (one κ per receiver
//! direction) or a smaller envelope would be the next step.
//!
//! Convergence in κ (seed track, 315 Hz, 1 N, V1–V9 at 1 m, `RAILNOISE_SLOW_TESTS=1 cargo
//! test -p railnoise --test radiation_2p5d`): the rail's levels with 31 and 60 κ agree to
//! 0.16 dB; the slab's do not (0.6 dB at V1: its 0.3 m faces along x and the finite slab's
//! ends), but it lies ≥ 34 dB below the rail there.
//!
//! Not done here: the wheel (the axisymmetric model of
//! [`railnoise_helmholtz::axisymmetric`] exists and is verified, but the FE
//! wheel's surface velocity is not yet decomposed into circumferential
//! orders), and the hook into `railnoise run`.

use std::time::Instant;

use railnoise_core::c64;
use railnoise_fem::{Par, MAX_NODES};
use railnoise_helmholtz::reduced::{
    arc_points, plane_mesh_graded, PlaneInfiniteBoundary, ReducedModel, ReducedSpec, Reduction,
};
use railnoise_helmholtz::two_half_d::{cross_wavenumber, WavenumberRule};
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
}

/// Rail foot width and height of the CHN60 section, m (the box that tells rail faces from slab faces).
const RAIL_BOX: [f64; 2] = [0.150, 0.176];

/// Options of the 2.5D track radiation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackRadiationOptions {
    /// P2 elements per wavelength in the cross-section.
    pub elements_per_wavelength: f64,
    /// Element size on the rail, m (its profile's detail; capped by the wavelength size).
    pub h_rail: f64,
    /// Envelope radius about (0, ground), m.
    pub radius: f64,
    /// Radial order of the infinite elements.
    pub ie_order: usize,
    /// Propagating κ points per radian of k(L/2 + s_max) (at least `min_kappa`).
    pub kappa_per_radian: f64,
    /// Smallest number of propagating κ points.
    pub min_kappa: usize,
}

impl Default for TrackRadiationOptions {
    fn default() -> Self {
        TrackRadiationOptions {
            elements_per_wavelength: 8.0,
            h_rail: 0.01,
            radius: 1.8,
            ie_order: 6,
            kappa_per_radian: 1.0,
            min_kappa: 24,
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
    /// Number of axial wavenumbers (one LU each).
    pub n_kappa: usize,
    /// Element size in the air, m.
    pub element_size: f64,
    /// Components ("rail", "slab") and their pressures, one per receiver.
    pub components: Vec<(String, Vec<c64>)>,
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

/// One wall edge of the section: DOFs, nodes' plane coordinates.
struct WallEdge {
    dofs: Vec<usize>,
    coords: Vec<[f64; 3]>,
}

fn wall_edges(model: &ReducedModel, set: &str) -> Result<Vec<WallEdge>, HelmholtzError> {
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

/// Loads of one component: per 3-D face, x of its centroid, iωρ v_n A and the
/// (DOF, N_i) of its projection on the section wall.
struct ComponentLoad {
    x: Vec<f64>,
    amplitude: Vec<c64>,
    weights: Vec<Vec<(usize, f64)>>,
}

fn component_load(
    faces: &[railnoise_structure::FaceVelocity],
    edges: &[WallEdge],
    factor: c64,
) -> ComponentLoad {
    let mut load = ComponentLoad {
        x: Vec::new(),
        amplitude: Vec::new(),
        weights: Vec::new(),
    };
    if edges.is_empty() {
        return load;
    }
    for f in faces {
        if f.normal[0].abs() >= 0.5 {
            continue; // end caps
        }
        let q = [f.centroid[1].abs(), f.centroid[2]];
        // nearest edge (chord of its end nodes), parameter t ∈ [0, 1] along it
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
        let ed = &edges[best.1];
        let et = if ed.dofs.len() == 3 {
            railnoise_fem::ElementType::Line3
        } else {
            railnoise_fem::ElementType::Line2
        };
        let mut n = [0.0; MAX_NODES];
        et.shape_values([2.0 * best.2 - 1.0, 0.0, 0.0], &mut n[..ed.dofs.len()]);
        // the structure's v_n is along its outward normal, into the air: against the
        // acoustic n (out of the fluid), so −iωρ ∮ v_n^{ac} N_i = +iωρ v_n A N_i
        load.x.push(f.centroid[0]);
        load.amplitude.push(factor * f.normal_velocity * f.area);
        load.weights
            .push(ed.dofs.iter().zip(&n).map(|(&d, &w)| (d, w)).collect());
    }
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
    let t0 = Instant::now();
    let air = railnoise_core::Air::default();
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let k = omega / air.speed_of_sound;
    let h = 2.0 * std::f64::consts::PI / k / o.elements_per_wavelength;
    let h = h.min(o.radius / 6.0);
    let mesh = track_section(track, o.radius, h, o.h_rail)?;
    let model = ReducedModel::new(
        mesh,
        ReducedSpec {
            air,
            reduction: Reduction::TwoHalfD,
            infinite: PlaneInfiniteBoundary {
                face_set: "arc".into(),
                pole: [0.0, track.ground()],
                order: o.ie_order,
            },
        },
    )?;
    let factor = c64::new(0.0, omega * air.density);
    let mut loads = Vec::new();
    for (name, set3, set2) in [
        ("rail", "rail_surface", "rail"),
        ("slab", "track_surface", "slab"),
    ] {
        if !structure.radiating.iter().any(|s| s == set3) {
            continue;
        }
        let faces = structure.face_normal_velocities(set3, frequency_hz, &full)?;
        let edges = wall_edges(&model, set2)?;
        loads.push((name.to_string(), component_load(&faces, &edges, factor)));
    }
    let recv: Vec<[f64; 2]> = receivers.iter().map(|r| [r[1].abs(), r[2]]).collect();
    let s_max = recv
        .iter()
        .map(|r| (r[0] - track.rail_y).hypot(r[1]))
        .fold(0.0, f64::max);
    let s_min = recv
        .iter()
        .map(|r| ((r[0] - track.rail_y).hypot(r[1]) - RAIL_BOX[1]).max(0.05))
        .fold(f64::INFINITY, f64::min);
    let n_prop = ((o.kappa_per_radian * k * (track.length() / 2.0 + s_max)).ceil() as usize)
        .max(o.min_kappa);
    // the faces sample v_n along x at their centroids: above the Nyquist wavenumber π/Δx of
    // a component's sampling its transform aliases, so that component's load stops there
    // and the evanescent tail ends at the finest component's
    let nyquist: Vec<f64> = loads
        .iter()
        .map(|(_, l)| {
            let mut xs = l.x.clone();
            xs.sort_by(f64::total_cmp);
            xs.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
            let mut gaps: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
            gaps.sort_by(f64::total_cmp);
            std::f64::consts::PI / gaps.get(gaps.len() / 2).copied().unwrap_or(track.length())
        })
        .collect();
    let kappa_max =
        WavenumberRule::evanescent_cut(k, s_min)?.min(nyquist.iter().copied().fold(0.0, f64::max));
    let rule = WavenumberRule::new(k, n_prop, n_prop.div_ceil(3), kappa_max)?;
    let n = model.n_dofs();
    let nc = loads.len();
    let solver0 = model.analysed_solver(Par::Seq)?;
    // per κ: p̂ at each receiver for each component at +κ and −κ
    let hats: Vec<Vec<[c64; 2]>> = rule
        .kappa
        .par_iter()
        .map_init(
            || solver0.clone(),
            |solver, &kappa| -> Result<Vec<[c64; 2]>, HelmholtzError> {
                let ke = cross_wavenumber(c64::new(k, 0.0), kappa);
                let mut rhs = vec![c64::new(0.0, 0.0); n * 2 * nc];
                for (c, (_, l)) in loads.iter().enumerate() {
                    if kappa > nyquist[c] {
                        continue;
                    }
                    for sgn in 0..2 {
                        let s = if sgn == 0 { kappa } else { -kappa };
                        let col = &mut rhs[(2 * c + sgn) * n..(2 * c + sgn + 1) * n];
                        for ((x, a), w) in l.x.iter().zip(&l.amplitude).zip(&l.weights) {
                            let v = *a * c64::new(0.0, s * x).exp();
                            for &(d, nw) in w {
                                col[d] += v * nw;
                            }
                        }
                    }
                }
                model.solve_many(ke, 0, &mut rhs, 2 * nc, solver)?;
                let mut out = Vec::with_capacity(nc * recv.len());
                for c in 0..nc {
                    for r in &recv {
                        let p = model.evaluate(&rhs[2 * c * n..(2 * c + 1) * n], ke, *r)?;
                        let m = model.evaluate(&rhs[(2 * c + 1) * n..(2 * c + 2) * n], ke, *r)?;
                        out.push([p, m]);
                    }
                }
                Ok(out)
            },
        )
        .collect::<Result<_, _>>()?;
    let nr = receivers.len();
    let mut components = Vec::new();
    for (c, (name, _)) in loads.iter().enumerate() {
        let mut p = Vec::with_capacity(nr);
        for (i, r) in receivers.iter().enumerate() {
            let plus: Vec<c64> = hats.iter().map(|h| h[c * nr + i][0]).collect();
            let minus: Vec<c64> = hats.iter().map(|h| h[c * nr + i][1]).collect();
            p.push(rule.inverse(&plus, &minus, r[0]));
        }
        components.push((name.clone(), p));
    }
    Ok(TrackRadiationBand {
        frequency_hz,
        ndof: n,
        n_kappa: rule.len(),
        element_size: h,
        components,
        solve_s: t0.elapsed().as_secs_f64(),
    })
}
