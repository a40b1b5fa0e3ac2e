//! The seed paper's structural models: the CHN60 rail on fasteners on the
//! CRTS II slab track, and the 920 mm wheel with its unsprung mass.
//!
//! Geometry comes from `railnoise-mesh` (linear cells), is converted to a
//! fem space and elevated to quadratic serendipity cells (wedge15 rail,
//! hex20 wheel) where bending must be resolved; the slab layers stay linear
//! hexahedra (they sit under soft pads and barely bend in the band of
//! interest). Model choices, all stated in the crate docs:
//! * fastener: the pad's total vertical stiffness and damping spread over
//!   parallel z-springs, one per vertex of the rail foot's footprint face set,
//!   weighted by tributary area, each to the nearest slab-top footprint vertex
//!   (or to ground for a rigid foundation);
//! * rail and slab ends: symmetry planes, `u_x = 0`; slab track half model
//!   with `u_y = 0` on y = 0; the base plate bottom fixed;
//! * wheel: the bore tied rigidly (translations) to one axle node carrying the
//!   unsprung mass; no primary suspension (its resonance is a few Hz).

use railnoise_core::c64;
use railnoise_fem::FeSpace;
use railnoise_mesh::{CellType, Mesh};

use crate::eigen::{lowest_modes, LanczosOptions, Mode};
use crate::elasticity::ElasticMaterial;
use crate::error::check_positive;
use crate::harmonic::HarmonicSystem;
use crate::model::{AssembledModel, StructuralModel};
use std::sync::Arc;

use crate::receptance::ReceptanceTable;
use crate::rom::{KrylovCache, ReducedModel};
use crate::{StructureError, SweepStore};

fn mesh_err(e: railnoise_mesh::MeshError) -> StructureError {
    StructureError::Mesh(e)
}

fn element_of(ct: CellType) -> Result<CellType, StructureError> {
    if ct.order() == 1 && ct.dim() >= 2 {
        return Ok(ct);
    }
    Err(StructureError::Unsupported {
        what: format!(
            "cell type {} not accepted here: give linear cells, the structure elevates them",
            ct.name()
        ),
    })
}

/// A fem space (3 components) from a linear mesh: its regions and face sets,
/// elevated to quadratic cells when `quadratic`.
pub fn space_from_mesh(mesh: &Mesh, quadratic: bool) -> Result<FeSpace, StructureError> {
    let mut space = FeSpace::new(mesh.nodes.clone(), 3)?;
    for r in &mesh.regions {
        for b in &r.blocks {
            space.add_cells(&r.name, element_of(b.cell_type)?, b.connectivity.clone())?;
        }
    }
    for f in &mesh.face_sets {
        for b in &f.blocks {
            space.add_faces(&f.name, element_of(b.cell_type)?, b.connectivity.clone())?;
        }
    }
    if quadratic {
        space = space.to_quadratic(false)?;
    }
    Ok(space)
}

/// The CHN60 profile of `railnoise-mesh` with each half reduced to
/// `points_per_half` vertices by Visvalingam–Whyatt (repeatedly dropping the
/// vertex that spans the smallest triangle), keeping the top and bottom
/// centre points and the left–right symmetry. The polyline fillets of the
/// full profile (108 vertices) would otherwise dictate ~200 triangles per
/// section; 14 vertices per half keep A and I_y within about 1 %.
pub fn coarse_chn60_profile(points_per_half: usize) -> Vec<[f64; 2]> {
    let full = railnoise_mesh::chn60_profile();
    // the right half runs from the top centre (0, 0) down to the bottom centre
    let start = full
        .iter()
        .position(|p| p[0].abs() < 1e-12 && p[1].abs() < 1e-12)
        .unwrap_or(0);
    let n = full.len();
    let rot: Vec<[f64; 2]> = (0..n).map(|i| full[(start + i) % n]).collect();
    let bottom = rot
        .iter()
        .position(|p| p[0].abs() < 1e-12 && p[1] < -0.1)
        .unwrap_or(n / 2);
    let (mut half, sign) = if rot[1][0] > 0.0 {
        (rot[..=bottom].to_vec(), 1.0)
    } else {
        let mut h: Vec<[f64; 2]> = rot[bottom..].to_vec();
        h.push(rot[0]);
        h.reverse();
        (h.iter().map(|p| [-p[0], p[1]]).collect(), -1.0)
    };
    let area = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs()
    };
    while half.len() > points_per_half.max(4) {
        let k = (1..half.len() - 1)
            .min_by(|&i, &j| {
                area(half[i - 1], half[i], half[i + 1]).total_cmp(&area(
                    half[j - 1],
                    half[j],
                    half[j + 1],
                ))
            })
            .unwrap_or(1);
        half.remove(k);
    }
    let _ = sign;
    // right half top → bottom, then the mirrored left half bottom → top
    let mut poly = half.clone();
    for p in half[1..half.len() - 1].iter().rev() {
        poly.push([-p[0], p[1]]);
    }
    if railnoise_mesh::profile::polygon_area(&poly) < 0.0 {
        poly.reverse();
    }
    poly
}

/// The rail of the track model: [`coarse_chn60_profile`] triangulated with
/// `h_section`, extruded along x over `spans` spans with cells ≤ `h_x` and
/// breakpoints at the model ends, x = 0 and the pad edges (as the mesh
/// crate's `rail_mesh`, whose full-resolution profile is too fine for a 3-D
/// quadratic model). Face sets `rail_surface`, `rail_x_min`, `rail_x_max`,
/// `rail_foot`, `fastener_K_rail`; node set `rail_contact`.
pub fn coarse_rail_mesh(
    spec: &railnoise_mesh::TrackSpec,
    h_section: f64,
    h_x: f64,
) -> Result<Mesh, StructureError> {
    use railnoise_mesh::{boundary_faces, BoundaryFace};
    let prof = coarse_chn60_profile(14);
    let section = railnoise_mesh::triangulate(
        &prof,
        &[],
        railnoise_mesh::TriangulateOptions::new(h_section),
        "rail",
    )
    .map_err(mesh_err)?;
    let half = 0.5 * spec.length();
    let mut b = vec![-half, half, 0.0];
    for k in 0..spec.spans {
        let xc = spec.fastener_x(k);
        b.push(xc - spec.pad_length / 2.0);
        b.push(xc + spec.pad_length / 2.0);
    }
    let x = railnoise_mesh::track::breakpoints_axis(b, h_x).map_err(mesh_err)?;
    let mut m = railnoise_mesh::extrude_x(&section, &x, [spec.rail_y, 0.0]).map_err(mesh_err)?;
    for f in m.face_sets.iter_mut() {
        f.name = match f.name.as_str() {
            "boundary" => "rail_surface".into(),
            "start" => "rail_x_min".into(),
            "end" => "rail_x_max".into(),
            other => other.into(),
        };
    }
    let zmin = prof.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let tol = 1e-9;
    let faces = boundary_faces(&m);
    let at = |f: &BoundaryFace, k: usize, v: f64| {
        f.nodes[..f.face_type.n_corners()]
            .iter()
            .all(|&n| (m.nodes[n][k] - v).abs() <= tol)
    };
    let foot: Vec<&BoundaryFace> = faces.iter().filter(|f| at(f, 2, zmin)).collect();
    let blocks = railnoise_mesh::surface::face_blocks(foot.iter().copied());
    let mut sets = vec![("rail_foot".to_string(), blocks)];
    for k in 0..spec.spans {
        let pad = spec.pad_faces(&m, &foot, k, tol);
        sets.push((
            format!("fastener_{}_rail", k + 1),
            railnoise_mesh::surface::face_blocks(pad),
        ));
    }
    for (name, blocks) in sets {
        m.add_face_set(&name, blocks).map_err(mesh_err)?;
    }
    let top = (0..m.n_nodes()).min_by(|&a, &b| {
        let d = |n: usize| {
            let p = m.nodes[n];
            p[0] * p[0] + (p[1] - spec.rail_y).powi(2) + p[2] * p[2]
        };
        d(a).total_cmp(&d(b))
    });
    if let Some(n) = top {
        m.add_node_set("rail_contact", vec![n]).map_err(mesh_err)?;
    }
    Ok(m)
}

/// Append `b` to `a` (nodes shifted), keeping regions and face sets.
fn merge_spaces(a: &FeSpace, b: &FeSpace) -> Result<(FeSpace, usize), StructureError> {
    let off = a.n_nodes();
    let mut nodes = a.nodes().to_vec();
    nodes.extend_from_slice(b.nodes());
    let mut s = FeSpace::new(nodes, 3)?;
    for (sp, shift) in [(a, 0), (b, off)] {
        for blk in sp.blocks() {
            let c = blk.connectivity().iter().map(|n| n + shift).collect();
            s.add_cells(blk.region(), blk.element(), c)?;
        }
        for f in sp.face_blocks() {
            let c = (0..f.len())
                .flat_map(|k| f.nodes(k).to_vec())
                .map(|n| n + shift)
                .collect();
            s.add_faces(f.name(), f.element(), c)?;
        }
    }
    Ok((s, off))
}

/// Vertex nodes of face set `name` with their tributary areas (each face's
/// area shared equally by its corners).
fn footprint(mesh: &Mesh, name: &str) -> Result<Vec<(usize, f64)>, StructureError> {
    let set = mesh.face_set(name).map_err(mesh_err)?;
    let mut w: std::collections::BTreeMap<usize, f64> = Default::default();
    for b in &set.blocks {
        let nc = b.cell_type.n_corners();
        for f in b.cells() {
            let p: Vec<[f64; 3]> = f[..nc].iter().map(|&n| mesh.nodes[n]).collect();
            let tri = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
                let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
                let x = [
                    u[1] * v[2] - u[2] * v[1],
                    u[2] * v[0] - u[0] * v[2],
                    u[0] * v[1] - u[1] * v[0],
                ];
                0.5 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
            };
            let area = if nc == 4 {
                tri(p[0], p[1], p[2]) + tri(p[0], p[2], p[3])
            } else {
                tri(p[0], p[1], p[2])
            };
            for &n in &f[..nc] {
                *w.entry(n).or_default() += area / nc as f64;
            }
        }
    }
    Ok(w.into_iter().collect())
}

/// How a fastener's pad stiffness and damping are spread over the rail foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum FastenerLayout {
    /// One spring per vertex of the pad's footprint, weighted by tributary
    /// area (the finest spread the mesh allows).
    #[default]
    FootprintVertices,
    /// `n` equal parallel springs (each k/n, c/n) on an `n_y × n_x` grid over
    /// the footprint (n_y across the foot, the largest divisor of n not above
    /// √n; n_x along the rail), at the footprint vertices nearest the centres
    /// of n equal cells (distinct rows and columns): the scenario's
    /// `fastener.springs`.
    Springs(usize),
}

/// `n` footprint vertices for [`FastenerLayout::Springs`], equal weights.
fn spring_grid(
    mesh: &Mesh,
    foot: &[(usize, f64)],
    n: usize,
) -> Result<Vec<(usize, f64)>, StructureError> {
    let err = |reason: String| StructureError::FastenerSprings {
        count: n,
        vertices: foot.len(),
        reason,
    };
    if n == 0 {
        return Err(err("a fastener needs at least one spring".into()));
    }
    if n > foot.len() {
        return Err(err(
            "more springs than footprint vertices; refine the rail mesh or use fewer springs"
                .into(),
        ));
    }
    let ny = (1..=n)
        .filter(|d| n.is_multiple_of(*d) && d * d <= n)
        .max()
        .unwrap_or(1);
    let nx = n / ny;
    // the footprint is a tensor grid (the rail is extruded): its distinct
    // x (rows along the rail) and y (across the foot) coordinates
    let distinct = |k: usize| {
        let mut v: Vec<f64> = foot.iter().map(|&(n, _)| mesh.nodes[n][k]).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
        v
    };
    let (xs, ys) = (distinct(0), distinct(1));
    if nx > xs.len() || ny > ys.len() {
        return Err(err(format!(
            "{n} springs need a grid of {ny} across × {nx} along the rail; the footprint has \
             {} × {} vertex positions; refine the rail mesh (h) or use another count",
            ys.len(),
            xs.len()
        )));
    }
    // k targets at the centres of k equal cells, each on the nearest
    // coordinate that keeps them distinct and in order
    let pick = |vals: &[f64], k: usize| -> Vec<f64> {
        let (lo, hi) = (vals[0], vals[vals.len() - 1]);
        let mut out = Vec::with_capacity(k);
        let mut next = 0;
        for i in 0..k {
            let t = lo + (i as f64 + 0.5) * (hi - lo) / k as f64;
            let last = vals.len() - (k - i);
            let j = (next..=last)
                .min_by(|&a, &b| (vals[a] - t).abs().total_cmp(&(vals[b] - t).abs()))
                .unwrap_or(next);
            out.push(vals[j]);
            next = j + 1;
        }
        out
    };
    let (px, py) = (pick(&xs, nx), pick(&ys, ny));
    let mut chosen: Vec<(usize, f64)> = Vec::with_capacity(n);
    for &x in &px {
        for &y in &py {
            let d = |v: usize| (mesh.nodes[v][0] - x).powi(2) + (mesh.nodes[v][1] - y).powi(2);
            let v = foot
                .iter()
                .map(|&(v, _)| v)
                .min_by(|&a, &b| d(a).total_cmp(&d(b)))
                .ok_or_else(|| err("the footprint has no vertices".into()))?;
            if d(v) > 1e-18 || chosen.iter().any(|&(u, _)| u == v) {
                return Err(err(format!(
                    "the footprint is not a grid: no free vertex at x = {x:.4} m, y = {y:.4} m"
                )));
            }
            chosen.push((v, 1.0));
        }
    }
    Ok(chosen)
}

fn nodes_of_set(mesh: &Mesh, name: &str) -> Result<Vec<usize>, StructureError> {
    let set = mesh.face_set(name).map_err(mesh_err)?;
    let mut v: Vec<usize> = set
        .blocks
        .iter()
        .flat_map(|b| b.connectivity.iter().copied())
        .collect();
    v.sort_unstable();
    v.dedup();
    Ok(v)
}

/// The track model before its end conditions: the rail (and slab) of
/// `params.spans` spans with fasteners, the slab's base and symmetry plane
/// constrained, the rail ends free.
pub(crate) struct TrackModel {
    pub(crate) model: StructuralModel,
    pub(crate) contact_dof: usize,
    pub(crate) radiating: Vec<String>,
    pub(crate) slab: bool,
    /// Model length along x, m (from −length/2 to length/2).
    pub(crate) length: f64,
    /// Lateral position of the rail centre line, m.
    pub(crate) rail_y: f64,
}

/// Build the [`TrackModel`]: x from −spans·spacing/2 to +spans·spacing/2,
/// fastener k at the centre of span k (one span: the fastener at x = 0).
pub(crate) fn track_model(
    params: &TrackParameters,
    layout: FastenerLayout,
) -> Result<TrackModel, StructureError> {
    params.rail.validate("rail")?;
    check_positive("fastener.stiffness", params.fastener_stiffness)?;
    crate::error::check_non_negative("fastener.damping", params.fastener_damping)?;
    check_positive("fastener.spacing", params.spacing)?;
    if params.spans == 0 || params.spans > 64 {
        return Err(StructureError::OutOfRange {
            field: "slab_track.spans".into(),
            value: params.spans as f64,
            allowed: "[1, 64]".into(),
        });
    }
    crate::error::check_range("element_size", params.element_size, 0.005, 0.2)?;
    crate::error::check_range(
        "section_element_size",
        params.section_element_size,
        0.005,
        0.1,
    )?;
    crate::error::check_range("slab_element_size", params.slab_element_size, 0.02, 1.0)?;
    let mut spec = railnoise_mesh::TrackSpec {
        spans: params.spans,
        span_m: params.spacing,
        h: params.element_size,
        h_slab: params.slab_element_size,
        quadratic: false,
        ..Default::default()
    };
    let mut materials = vec![("rail".to_string(), params.rail)];
    if let Foundation::Slab {
        slab,
        mortar,
        base_plate,
    } = params.foundation
    {
        spec.slab = [slab.width, slab.thickness];
        spec.mortar = [mortar.width, mortar.thickness];
        spec.base = [base_plate.width, base_plate.thickness];
        materials.push(("slab".into(), slab.material));
        materials.push(("ca_mortar".into(), mortar.material));
        materials.push(("base_plate".into(), base_plate.material));
    }
    let rail_mesh = coarse_rail_mesh(&spec, params.section_element_size, params.element_size)?;
    let rail_space = space_from_mesh(&rail_mesh, true)?;
    let slab_mesh = match params.foundation {
        Foundation::Rigid => None,
        Foundation::Slab { .. } => Some(railnoise_mesh::slab_mesh(&spec).map_err(mesh_err)?),
    };
    let (space, slab_off) = match &slab_mesh {
        None => (rail_space, 0),
        Some(sm) => merge_spaces(&rail_space, &space_from_mesh(sm, false)?)?,
    };
    let mut model = StructuralModel::new(space, materials)?;
    // fasteners
    for k in 1..=params.spans {
        let mut foot = footprint(&rail_mesh, &format!("fastener_{k}_rail"))?;
        if let FastenerLayout::Springs(n) = layout {
            foot = spring_grid(&rail_mesh, &foot, n)?;
        }
        let targets: Option<Vec<usize>> = match &slab_mesh {
            None => None,
            Some(sm) => {
                let cand = nodes_of_set(sm, &format!("fastener_{k}_slab"))?;
                let t = foot
                    .iter()
                    .map(|&(n, _)| {
                        let p = rail_mesh.nodes[n];
                        cand.iter()
                            .copied()
                            .min_by(|&a, &b| {
                                let d = |q: usize| {
                                    (sm.nodes[q][0] - p[0]).powi(2)
                                        + (sm.nodes[q][1] - p[1]).powi(2)
                                };
                                d(a).total_cmp(&d(b))
                            })
                            .map(|q| q + slab_off)
                            .ok_or_else(|| StructureError::MissingName {
                                what: "face set nodes".into(),
                                name: format!("fastener_{k}_slab"),
                                available: "none".into(),
                            })
                    })
                    .collect::<Result<_, _>>()?;
                Some(t)
            }
        };
        model.add_distributed_spring(
            &foot,
            targets.as_deref(),
            2,
            params.fastener_stiffness,
            params.fastener_damping,
        )?;
    }
    let mut radiating = vec!["rail_surface".to_string()];
    if let Some(sm) = &slab_mesh {
        let shift = |v: Vec<usize>| v.into_iter().map(|n| n + slab_off).collect::<Vec<_>>();
        model.fix_nodes(&shift(nodes_of_set(sm, "base_bottom")?), &[0, 1, 2])?;
        model.fix_nodes(&shift(nodes_of_set(sm, "symmetry_y0")?), &[1])?;
        radiating.push("track_surface".into());
    }
    let contact = rail_mesh.node_set("rail_contact").map_err(mesh_err)?.nodes[0];
    Ok(TrackModel {
        contact_dof: model.dof(contact, 2),
        model,
        radiating,
        slab: slab_mesh.is_some(),
        length: spec.length(),
        rail_y: spec.rail_y,
    })
}

/// A layer of the slab track: material and (full width, thickness), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlabLayer {
    /// Material.
    pub material: ElasticMaterial,
    /// Full width across the track, m.
    pub width: f64,
    /// Thickness, m.
    pub thickness: f64,
}

/// What is under the fasteners.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Foundation {
    /// Rigid ground (the pads' lower ends fixed): the analytic models' case.
    Rigid,
    /// The CRTS II slab, CA mortar and base plate, base plate bottom fixed.
    Slab {
        /// Track slab.
        slab: SlabLayer,
        /// CA mortar.
        mortar: SlabLayer,
        /// Base plate.
        base_plate: SlabLayer,
    },
}

/// Parameters of the track model.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackParameters {
    /// Rail steel.
    pub rail: ElasticMaterial,
    /// Pad vertical stiffness per fastener, N/m.
    pub fastener_stiffness: f64,
    /// Pad vertical viscous damping per fastener, N·s/m.
    pub fastener_damping: f64,
    /// Fastener spacing, m.
    pub spacing: f64,
    /// Fastener spans in the model (even, so the contact at x = 0 is mid-span).
    pub spans: usize,
    /// The foundation.
    pub foundation: Foundation,
    /// Rail element size along x, m.
    pub element_size: f64,
    /// Rail element size in the cross-section, m.
    pub section_element_size: f64,
    /// Slab element size in x and y, m.
    pub slab_element_size: f64,
}

/// One of the seed's structural models before assembly: the model (mesh as
/// fem space, materials, springs, constraints) and where it is loaded and
/// radiates. [`SeedStructure::from_model`] assembles it.
pub struct SeedModel {
    /// "rail", "track" or "wheel".
    pub name: String,
    /// The model (space, materials, springs, constraints).
    pub model: StructuralModel,
    /// Full DOF of the vertical displacement at the contact point.
    pub contact_dof: usize,
    /// Full DOF of the vertical axle (unsprung mass) motion, for the wheel.
    pub axle_dof: Option<usize>,
    /// Face sets that radiate sound.
    pub radiating: Vec<String>,
}

impl SeedModel {
    /// The CHN60 track model of [`SeedStructure::track_with_layout`].
    pub fn track_with_layout(
        params: &TrackParameters,
        layout: FastenerLayout,
    ) -> Result<Self, StructureError> {
        if params.spans < 2 || !params.spans.is_multiple_of(2) || params.spans > 64 {
            return Err(StructureError::OutOfRange {
                field: "slab_track.spans".into(),
                value: params.spans as f64,
                allowed: "even, [2, 64]".into(),
            });
        }
        let mut t = track_model(params, layout)?;
        // symmetric rail (and slab) ends
        let ends_q: Vec<usize> = {
            let half = 0.5 * t.length;
            t.model
                .space
                .nodes_where(|x| (x[0].abs() - half).abs() < 1e-9)
        };
        t.model.fix_nodes(&ends_q, &[0])?; // rail and slab ends alike
        Ok(Self {
            name: if t.slab { "track" } else { "rail" }.into(),
            model: t.model,
            contact_dof: t.contact_dof,
            axle_dof: None,
            radiating: t.radiating,
        })
    }

    /// The wheel model of [`SeedStructure::wheel`].
    pub fn wheel(
        steel: ElasticMaterial,
        unsprung_mass: f64,
        element_size: f64,
        n_theta: usize,
    ) -> Result<Self, StructureError> {
        steel.validate("wheel")?;
        check_positive("wheel.unsprung_mass", unsprung_mass)?;
        crate::error::check_range("element_size", element_size, 0.005, 0.2)?;
        if !(8..=720).contains(&n_theta) {
            return Err(StructureError::OutOfRange {
                field: "wheel cells around".into(),
                value: n_theta as f64,
                allowed: "[8, 720]".into(),
            });
        }
        let rail_y = railnoise_mesh::TrackSpec::default().rail_y;
        let mut mesh =
            railnoise_mesh::wheel_mesh(rail_y, element_size, n_theta, false).map_err(mesh_err)?;
        // the axle node: appended, carries the unsprung mass
        let axle = mesh.n_nodes();
        mesh.nodes.push([
            0.0,
            rail_y,
            railnoise_mesh::profile::wheel_dims::ROLLING_RADIUS,
        ]);
        let space = space_from_mesh(&mesh, true)?;
        let mut model = StructuralModel::new(space, vec![("wheel".into(), steel)])?;
        let bore = model.space.face_set_nodes("wheel_bore")?;
        model.tie_nodes(axle, &bore, &[0, 1, 2])?;
        model.add_point_mass(axle, unsprung_mass)?;
        let contact = mesh.node_set("wheel_contact").map_err(mesh_err)?.nodes[0];
        Ok(Self {
            name: "wheel".into(),
            contact_dof: model.dof(contact, 2),
            axle_dof: Some(model.dof(axle, 2)),
            model,
            radiating: vec!["wheel_surface".into()],
        })
    }
}

/// One of the seed's structures, assembled and ready for sweeps: a
/// [`SeedModel`]'s parts next to its reduced matrices ([`AssembledModel`]),
/// the harmonic solver ([`HarmonicSystem`]) and the Krylov model cache
/// ([`KrylovCache`]), each usable on its own.
pub struct SeedStructure {
    /// "rail", "track" or "wheel".
    pub name: String,
    /// The model (space, materials, springs, constraints).
    pub model: StructuralModel,
    /// The reduced matrices.
    pub assembled: AssembledModel,
    /// The merged-pattern harmonic solver.
    pub system: HarmonicSystem,
    /// Full DOF of the vertical displacement at the contact point.
    pub contact_dof: usize,
    /// Full DOF of the vertical axle (unsprung mass) motion, for the wheel.
    pub axle_dof: Option<usize>,
    /// Face sets that radiate sound.
    pub radiating: Vec<String>,
    /// How sweeps are solved.
    pub method: SweepMethod,
    /// The Krylov model of the last [`SweepMethod::Krylov`] sweep, reused
    /// while the method and the load DOF stay the same.
    krylov: KrylovCache,
}

/// How a [`SeedStructure`] solves a frequency sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SweepMethod {
    /// One sparse complex LU per frequency (exact; seconds per frequency at 10⁴–10⁵ DOFs).
    Direct,
    /// Krylov reduction ([`crate::rom::ReducedModel`]) with `size` vectors about
    /// σ = −(2π·`shift_hz`)²: one real Cholesky, then a dense solve per frequency.
    Krylov {
        /// Basis size.
        size: usize,
        /// Shift, Hz.
        shift_hz: f64,
    },
}

impl Default for SweepMethod {
    fn default() -> Self {
        SweepMethod::Krylov {
            size: 300,
            shift_hz: 5.0,
        }
    }
}

impl SeedStructure {
    /// The CHN60 track: rail on discrete fasteners on `params.foundation`,
    /// each pad spread over its footprint's vertices
    /// ([`FastenerLayout::FootprintVertices`]).
    pub fn track(params: &TrackParameters) -> Result<Self, StructureError> {
        Self::track_with_layout(params, FastenerLayout::FootprintVertices)
    }

    /// [`SeedStructure::track`] with the pads spread as `layout` says (e.g.
    /// the scenario's `fastener.springs` parallel springs).
    pub fn track_with_layout(
        params: &TrackParameters,
        layout: FastenerLayout,
    ) -> Result<Self, StructureError> {
        Self::from_model(SeedModel::track_with_layout(params, layout)?)
    }

    /// The 920 mm wheel with `unsprung_mass` (kg) on its axle node.
    pub fn wheel(
        steel: ElasticMaterial,
        unsprung_mass: f64,
        element_size: f64,
        n_theta: usize,
    ) -> Result<Self, StructureError> {
        Self::from_model(SeedModel::wheel(
            steel,
            unsprung_mass,
            element_size,
            n_theta,
        )?)
    }

    /// Assemble a seed model and analyse its harmonic system.
    pub fn from_model(seed: SeedModel) -> Result<Self, StructureError> {
        let assembled = seed.model.assemble()?;
        let system = HarmonicSystem::new(&assembled.matrices)?;
        Ok(Self {
            name: seed.name,
            model: seed.model,
            assembled,
            system,
            contact_dof: seed.contact_dof,
            axle_dof: seed.axle_dof,
            radiating: seed.radiating,
            method: SweepMethod::default(),
            krylov: KrylovCache::new(),
        })
    }

    /// Reduced unknowns (the size of the solved system).
    pub fn n_dofs(&self) -> usize {
        self.assembled.reduction.n_reduced()
    }

    /// The Krylov model of the current [`SweepMethod::Krylov`] method for the
    /// unit contact load: built (one real sparse Cholesky and the basis) on
    /// the first call, then shared by every later sweep, receptance and
    /// surface velocity until the method changes. `None` for
    /// [`SweepMethod::Direct`].
    pub fn krylov_model(&self) -> Result<Option<Arc<ReducedModel>>, StructureError> {
        let SweepMethod::Krylov { size, shift_hz } = self.method else {
            return Ok(None);
        };
        let rom = self.krylov.get_or_build(
            &self.assembled.matrices,
            self.contact_reduced_dof()?,
            size,
            shift_hz,
        )?;
        Ok(Some(rom))
    }

    /// Drop the cached Krylov model (the next Krylov sweep rebuilds it);
    /// needed only after changing `assembled` by hand.
    pub fn clear_krylov_model(&self) {
        self.krylov.clear();
    }

    /// Reduced index of the contact DOF (the row of the unit load).
    pub fn contact_reduced_dof(&self) -> Result<usize, StructureError> {
        self.assembled
            .reduction
            .reduced(self.contact_dof)
            .ok_or_else(|| StructureError::BadIndex {
                what: "contact DOF (it is constrained)".into(),
                index: self.contact_dof,
                count: self.assembled.reduction.n_full(),
            })
    }

    /// The unit vertical contact force on the reduced DOFs.
    pub fn unit_load(&self) -> Result<Vec<c64>, StructureError> {
        let r = self.contact_reduced_dof()?;
        let mut f = vec![c64::new(0.0, 0.0); self.n_dofs()];
        f[r] = c64::new(1.0, 0.0);
        Ok(f)
    }

    /// The content fingerprint of the structure, for the keys of stored sweeps: SHA-256 of
    /// its reduced K, K_η, C, M (patterns and values) and the loaded (contact) DOF. Another
    /// mesh, material, spring, damping or constraint gives another fingerprint.
    pub fn fingerprint(&self) -> Result<String, StructureError> {
        let m = &self.assembled.matrices;
        let mut h = railnoise_core::ContentHasher::new();
        h.text("railnoise-structure seed structure/1")
            .text(&self.name);
        for a in [&m.stiffness, &m.hysteretic, &m.damping, &m.mass] {
            h.usizes(a.pattern().col_ptr())
                .usizes(a.pattern().row_idx())
                .f64s(a.values());
        }
        h.usizes(&[self.contact_dof, self.contact_reduced_dof()?]);
        Ok(h.finish())
    }

    /// Responses at full DOFs `outputs` to a unit vertical force at the
    /// contact, per frequency. With a `store`, finished frequencies are
    /// written as they complete and ones already there are not recomputed
    /// (keyed by [`SweepStore::key`]: the structure's [`fingerprint`](Self::fingerprint),
    /// the method, the outputs and the frequency).
    /// `progress()` is called once per frequency.
    pub fn transfer(
        &self,
        frequencies_hz: &[f64],
        outputs: &[usize],
        store: Option<&SweepStore>,
        progress: impl Fn() + Sync,
    ) -> Result<Vec<Vec<c64>>, StructureError> {
        let f = self.unit_load()?;
        let red = &self.assembled.reduction;
        let idx: Vec<Option<usize>> = outputs.iter().map(|&d| red.reduced(d)).collect();
        // the stored frequencies, and the keys of the others
        let mut stored: Vec<Option<Vec<c64>>> = vec![None; frequencies_hz.len()];
        let mut todo_keys = Vec::new();
        if let Some(st) = store {
            let fingerprint = self.fingerprint()?;
            let method = format!("{:?}", self.method);
            for (slot, &fr) in stored.iter_mut().zip(frequencies_hz) {
                let key = st.key(&fingerprint, &method, outputs, fr)?;
                *slot = st.get(&key)?;
                if slot.is_none() {
                    todo_keys.push((fr.to_bits(), key));
                }
            }
        }
        let todo: Vec<f64> = frequencies_hz
            .iter()
            .zip(&stored)
            .filter(|(_, s)| s.is_none())
            .map(|(&x, _)| x)
            .collect();
        for _ in 0..frequencies_hz.len() - todo.len() {
            progress();
        }
        let write_err = std::sync::Mutex::new(None);
        let extract = |u: &[c64]| -> Vec<c64> {
            idx.iter()
                .map(|r| r.map_or(c64::new(0.0, 0.0), |r| u[r]))
                .collect::<Vec<c64>>()
        };
        let done = |fr: f64, v: &[c64]| {
            if let Some(s) = store {
                let key = todo_keys.iter().find(|(b, _)| *b == fr.to_bits());
                if let Some(Err(e)) = key.map(|(_, k)| s.write(k, v)) {
                    if let Ok(mut g) = write_err.lock() {
                        g.get_or_insert(e);
                    }
                }
            }
            progress();
        };
        let new: Vec<Vec<c64>> = match self.method {
            SweepMethod::Direct => {
                self.system
                    .sweep(&todo, &f, |_, u| extract(u), |_, fr, v| done(fr, v))?
            }
            SweepMethod::Krylov { .. } if !todo.is_empty() => {
                let rom = self
                    .krylov_model()?
                    .ok_or_else(|| StructureError::Unsupported {
                        what: "Krylov method without a Krylov model".into(),
                    })?;
                use rayon::prelude::*;
                todo.par_iter()
                    .map(|&fr| {
                        let y = rom.solve(fr)?;
                        let v: Vec<c64> = idx
                            .iter()
                            .map(|r| r.map_or(c64::new(0.0, 0.0), |r| rom.at(r, &y)))
                            .collect();
                        done(fr, &v);
                        Ok(v)
                    })
                    .collect::<Result<_, StructureError>>()?
            }
            SweepMethod::Krylov { .. } => Vec::new(),
        };
        if let Some(e) = write_err.into_inner().ok().flatten() {
            return Err(e);
        }
        let mut new = new.into_iter();
        stored
            .into_iter()
            .map(|s| match s {
                Some(v) => Ok(v),
                None => new.next().ok_or_else(|| StructureError::Unsupported {
                    what: "sweep returned fewer frequencies than asked".into(),
                }),
            })
            .collect()
    }

    /// The vertical point receptance at the contact.
    pub fn point_receptance(
        &self,
        frequencies_hz: &[f64],
        store: Option<&SweepStore>,
        progress: impl Fn() + Sync,
    ) -> Result<ReceptanceTable, StructureError> {
        let v = self.transfer(frequencies_hz, &[self.contact_dof], store, progress)?;
        let pts: Vec<(f64, c64)> = frequencies_hz
            .iter()
            .zip(&v)
            .map(|(&f, u)| (f, u[0]))
            .collect();
        ReceptanceTable::new(&format!("{} FE", self.name), &pts)
    }

    /// The lowest `count` natural modes at or above `min_hz`. The shift sits
    /// below `min_hz` (at 0.9·min_hz, or −(2π·1 Hz)² for min_hz < 1 Hz, so a
    /// free body's rigid modes at 0 Hz never make `K − σM` singular); modes
    /// below `min_hz` that Lanczos also finds are dropped and more are asked
    /// for until `count` remain.
    pub fn modes(&self, count: usize, min_hz: f64) -> Result<Vec<Mode>, StructureError> {
        crate::error::check_non_negative("min_hz", min_hz)?;
        let n = self.n_dofs();
        if count == 0 || count > n {
            return Err(StructureError::OutOfRange {
                field: "mode count".into(),
                value: count as f64,
                allowed: format!("[1, {n}]"),
            });
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        let shift = if min_hz >= 1.0 {
            (two_pi * 0.9 * min_hz).powi(2)
        } else {
            -(two_pi).powi(2)
        };
        let m = &self.assembled.matrices;
        let mut ask = count + 6;
        loop {
            let all = lowest_modes(
                &m.stiffness,
                &m.mass,
                ask.min(n),
                LanczosOptions {
                    shift,
                    max_dimension: 600.max(3 * ask),
                    ..Default::default()
                },
            )?;
            let above: Vec<Mode> = all
                .into_iter()
                .filter(|md| md.frequency_hz >= min_hz)
                .collect();
            if above.len() >= count || ask >= n {
                return Ok(above.into_iter().take(count).collect());
            }
            ask = (2 * ask).min(n);
        }
    }

    /// Write the solved system to `dir` (created if missing) in Matrix
    /// Market (`railnoise-fem`'s writer): `K.mtx`, `K_eta.mtx`, `C.mtx`,
    /// `M.mtx` (coordinate, real, general, 1-based, on the reduced DOFs:
    /// fixed DOFs eliminated, tied ones merged), the unit contact load
    /// `f.mtx` (array) and `manifest.json` (what each file is, the DOF
    /// count, the contact DOF, the sign convention). Returns the manifest.
    pub fn export_matrix_market(
        &self,
        dir: &std::path::Path,
    ) -> Result<serde_json::Value, StructureError> {
        let io = |file: &std::path::Path, source: std::io::Error| StructureError::Io {
            file: file.display().to_string(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let m = &self.assembled.matrices;
        let files = [
            ("K.mtx", &m.stiffness, "stiffness K, N/m"),
            (
                "K_eta.mtx",
                &m.hysteretic,
                "hysteretic (loss) stiffness K_η = Σ η_e K_e, N/m",
            ),
            (
                "C.mtx",
                &m.damping,
                "viscous damping C (dashpots, Rayleigh), N·s/m",
            ),
            (
                "M.mtx",
                &m.mass,
                "mass M (consistent, plus point masses), kg",
            ),
        ];
        let mut listing = serde_json::Map::new();
        for (name, a, what) in files {
            railnoise_fem::write_matrix_market(&dir.join(name), a)?;
            listing.insert(name.into(), what.into());
        }
        let f: Vec<f64> = self.unit_load()?.iter().map(|v| v.re).collect();
        railnoise_fem::write_vector_market(&dir.join("f.mtx"), &f)?;
        listing.insert(
            "f.mtx".into(),
            "unit vertical force (1 N) at the contact point, N".into(),
        );
        let manifest = serde_json::json!({
            "model": self.name,
            "dofs": self.n_dofs(),
            "contact_dof": self.contact_reduced_dof()?,
            "contact_dof_full": self.contact_dof,
            "axle_dof_full": self.axle_dof,
            "files": listing,
            "indexing": "Matrix Market, 1-based; contact_dof is 0-based (row contact_dof + 1 of f.mtx)",
            "dofs_meaning": "reduced unknowns: fixed DOFs eliminated, rigidly tied DOFs merged",
            "sign_convention": "time dependence e^{+iωt}; A(ω) = K + iK_η + iωC − ω²M; A(ω) u = f, u in m; the point receptance is u[contact_dof]",
            "units": "SI",
        });
        let path = dir.join("manifest.json");
        let text =
            serde_json::to_string_pretty(&manifest).map_err(|e| StructureError::BadFile {
                file: path.display().to_string(),
                message: e.to_string(),
            })?;
        std::fs::write(&path, text).map_err(|e| io(&path, e))?;
        Ok(manifest)
    }

    /// Normal velocity `v_n = iω u·n` at the centroid of every face of the
    /// radiating face set `set`, for a vertical contact force `force` (N) at
    /// `frequency_hz`, with the face's centroid, unit outward normal and area.
    pub fn surface_normal_velocity(
        &self,
        set: &str,
        frequency_hz: f64,
        force: c64,
    ) -> Result<Vec<FaceVelocity>, StructureError> {
        if !self.radiating.iter().any(|s| s == set) {
            return Err(StructureError::MissingName {
                what: "radiating face set".into(),
                name: set.into(),
                available: self.radiating.join(", "),
            });
        }
        let full = self.harmonic_displacement(frequency_hz, force)?;
        self.face_normal_velocities(set, frequency_hz, &full)
    }

    /// Full nodal displacement (3 per node, m; constrained DOFs expanded) for a vertical
    /// contact force `force` (N) at `frequency_hz`: the Krylov model when the sweep method
    /// is Krylov, else one direct solve.
    pub fn harmonic_displacement(
        &self,
        frequency_hz: f64,
        force: c64,
    ) -> Result<Vec<c64>, StructureError> {
        let mut u = match self.krylov_model()? {
            Some(rom) => rom.expand(&rom.solve(frequency_hz)?),
            None => {
                let mut u = self.unit_load()?;
                self.system
                    .solve_in_place(frequency_hz, &mut u, faer::Par::rayon(0))?;
                u
            }
        };
        u.iter_mut().for_each(|x| *x *= force);
        Ok(self.assembled.reduction.expand(&u))
    }

    /// The response to a unit vertical contact force at `frequency_hz`, from one solve: the
    /// point receptance a = u_c/F (m/N) and the full nodal displacement per newton. The force
    /// p = R/(a_w + a_r + a_c) needs the receptance before the displacement can be scaled by
    /// it; solving for each separately would factorise twice.
    pub fn unit_response(&self, frequency_hz: f64) -> Result<(c64, Vec<c64>), StructureError> {
        let full = self.harmonic_displacement(frequency_hz, c64::new(1.0, 0.0))?;
        let a = full
            .get(self.contact_dof)
            .copied()
            .ok_or_else(|| StructureError::BadIndex {
                what: "contact DOF".into(),
                index: self.contact_dof,
                count: full.len(),
            })?;
        Ok((a, full))
    }

    /// Normal velocity `v_n = iω u·n` of every face of face set `set` (faces of zero area
    /// skipped) for the full displacement `full` at `frequency_hz`.
    pub fn face_normal_velocities(
        &self,
        set: &str,
        frequency_hz: f64,
        full: &[c64],
    ) -> Result<Vec<FaceVelocity>, StructureError> {
        face_normal_velocities(&self.model.space, set, frequency_hz, full)
    }
}

/// Normal velocity `v_n = iω u·n` of every face of face set `set` of `space`
/// (faces of zero area skipped) for the full nodal displacement `full` at
/// `frequency_hz` (the [`SeedStructure`] method for any space: the periodic cell's too).
pub fn face_normal_velocities(
    space: &FeSpace,
    set: &str,
    frequency_hz: f64,
    full: &[c64],
) -> Result<Vec<FaceVelocity>, StructureError> {
    let n_full = space.n_dofs();
    if full.len() != n_full {
        return Err(StructureError::BadIndex {
            what: "full displacement length".into(),
            index: full.len(),
            count: n_full,
        });
    }
    let iw = c64::new(0.0, 2.0 * std::f64::consts::PI * frequency_hz);
    let mut out = Vec::new();
    for fb in space.face_set(set)? {
        let nv = fb.element().n_corners();
        for k in 0..fb.len() {
            let nodes = fb.nodes(k);
            let p: Vec<[f64; 3]> = nodes[..nv].iter().map(|&n| space.nodes()[n]).collect();
            let mut c = [0.0; 3];
            p.iter()
                .for_each(|q| (0..3).for_each(|d| c[d] += q[d] / nv as f64));
            // area vector: ½ Σ (p_i × p_{i+1}) around the polygon
            let mut a = [0.0; 3];
            for i in 0..nv {
                let (q, r) = (p[i], p[(i + 1) % nv]);
                a[0] += 0.5 * (q[1] * r[2] - q[2] * r[1]);
                a[1] += 0.5 * (q[2] * r[0] - q[0] * r[2]);
                a[2] += 0.5 * (q[0] * r[1] - q[1] * r[0]);
            }
            let area = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if area == 0.0 {
                continue;
            }
            let n = [a[0] / area, a[1] / area, a[2] / area];
            let mut un = c64::new(0.0, 0.0);
            for &node in nodes {
                for d in 0..3 {
                    un += full[3 * node + d] * n[d];
                }
            }
            un /= nodes.len() as f64;
            out.push(FaceVelocity {
                centroid: c,
                normal: n,
                area,
                normal_velocity: iw * un,
            });
        }
    }
    Ok(out)
}

/// The normal velocity of one radiating face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceVelocity {
    /// Face centroid, m.
    pub centroid: [f64; 3],
    /// Unit outward normal.
    pub normal: [f64; 3],
    /// Face area, m².
    pub area: f64,
    /// Complex normal velocity amplitude, m/s.
    pub normal_velocity: c64,
}
