//! Track geometry of the seed scenario: CHN60 rail on a CRTS II slab track (slab, CA
//! mortar, base plate), fastener footprints, the CRH3-type wheel, the wheel–rail contact
//! node pair, and the acoustic domain (quarter cylinder about the track centre line).
//!
//! All track meshes are half models (y ≥ 0, the field-side rail) with the plane y = 0 as a
//! symmetry face set, matching the quarter-cylinder acoustic domain.

use serde::{Deserialize, Serialize};

use crate::cell::CellType;
use crate::error::{count, in_range, positive, MeshError};
use crate::generate::{structured_block, Axis};
use crate::mesh::{CellBlock, Mesh};
use crate::profile::{
    chn60_profile, crh3_wheel_profile, extrude_x, revolve_about_y, triangulate, wheel_dims,
    TriangulateOptions,
};
use crate::surface::{boundary_faces, face_blocks, BoundaryFace};

/// CHN60 rail height, m.
pub const RAIL_HEIGHT: f64 = 0.176;
/// CHN60 foot width, m.
pub const RAIL_FOOT_WIDTH: f64 = 0.150;

/// Dimensions of the slab track model. Defaults: the seed scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackSpec {
    /// Number of fastener spans (the seed: 8).
    pub spans: usize,
    /// Fastener spacing, m (0.65).
    pub span_m: f64,
    /// Target element size of the rail section and along x, m.
    pub h: f64,
    /// Element size of the slab layers in y and x, m (coarser than the rail).
    pub h_slab: f64,
    /// Lateral position of the rail centre line, m: 1435/2 mm gauge plus half the
    /// 73 mm head (gauge measured at the head's full width) = 0.7535.
    pub rail_y: f64,
    /// Height of the fastener system between the rail foot and the slab top, m
    /// (rail pad and baseplate of a WJ-8-type fastener, about 35 mm).
    pub fastener_height: f64,
    /// Length along x of each fastener footprint (rail pad), m.
    pub pad_length: f64,
    /// Track slab (CRTS II) full width and thickness, m (2.55 × 0.20).
    pub slab: [f64; 2],
    /// CA mortar layer full width and thickness, m (2.55 × 0.03).
    pub mortar: [f64; 2],
    /// Base plate full width and thickness, m (2.95 × 0.30).
    pub base: [f64; 2],
    /// Quadratic cells (wedge15 rail, hex20 slab) instead of linear (wedge6, hex8).
    pub quadratic: bool,
}

impl Default for TrackSpec {
    fn default() -> Self {
        TrackSpec {
            spans: 8,
            span_m: 0.65,
            h: 0.02,
            h_slab: 0.1,
            rail_y: 0.7535,
            fastener_height: 0.035,
            pad_length: 0.18,
            slab: [2.55, 0.20],
            mortar: [2.55, 0.03],
            base: [2.95, 0.30],
            quadratic: false,
        }
    }
}

impl TrackSpec {
    /// Check every field; the error names it.
    pub fn validate(&self) -> Result<(), MeshError> {
        count("spans", self.spans, 1, 200)?;
        in_range("span_m", self.span_m, 0.2, 2.0)?;
        in_range("h", self.h, 1e-3, 0.2)?;
        in_range("h_slab", self.h_slab, 1e-3, 1.0)?;
        in_range("rail_y", self.rail_y, 0.2, 2.0)?;
        in_range("fastener_height", self.fastener_height, 0.0, 0.2)?;
        in_range("pad_length", self.pad_length, 0.01, self.span_m * 0.9)?;
        for (name, v) in [
            ("slab", self.slab),
            ("mortar", self.mortar),
            ("base", self.base),
        ] {
            in_range(&format!("{name} width"), v[0], 0.5, 10.0)?;
            in_range(&format!("{name} thickness"), v[1], 0.005, 2.0)?;
        }
        let foot_out = self.rail_y + RAIL_FOOT_WIDTH / 2.0;
        if foot_out >= self.slab[0] / 2.0 {
            return Err(MeshError::OutOfRange {
                field: "rail_y".into(),
                value: self.rail_y,
                allowed: format!(
                    "rail foot inside the slab half-width {}",
                    self.slab[0] / 2.0
                ),
            });
        }
        if self.base[0] < self.slab[0] || self.mortar[0] > self.base[0] {
            return Err(MeshError::OutOfRange {
                field: "base width".into(),
                value: self.base[0],
                allowed: "≥ slab and mortar widths".into(),
            });
        }
        Ok(())
    }

    /// Model length along x, m.
    pub fn length(&self) -> f64 {
        self.spans as f64 * self.span_m
    }

    /// x of fastener k (0-based): span centres, so x = 0 (the contact) is mid-span for an
    /// even number of spans.
    pub fn fastener_x(&self, k: usize) -> f64 {
        -self.length() / 2.0 + (k as f64 + 0.5) * self.span_m
    }

    /// The faces of `foot` (rail-foot faces of mesh `m`) whose corners all lie within the pad
    /// footprint of fastener k along x (± `pad_length`/2, tolerance `tol`).
    pub fn pad_faces<'a>(
        &self,
        m: &Mesh,
        foot: &[&'a BoundaryFace],
        k: usize,
        tol: f64,
    ) -> Vec<&'a BoundaryFace> {
        let xc = self.fastener_x(k);
        foot.iter()
            .copied()
            .filter(|f| {
                f.nodes[..f.face_type.n_corners()]
                    .iter()
                    .all(|&n| (m.nodes[n][0] - xc).abs() <= self.pad_length / 2.0 + tol)
            })
            .collect()
    }

    /// z of the slab top, m.
    pub fn slab_top(&self) -> f64 {
        -RAIL_HEIGHT - self.fastener_height
    }

    /// z of the bottom of the base plate (the ground), m.
    pub fn ground(&self) -> f64 {
        self.slab_top() - self.slab[1] - self.mortar[1] - self.base[1]
    }

    /// The x axis: breakpoints at the model ends, the pad edges and x = 0, cells ≤ `h`.
    fn x_axis(&self, h: f64) -> Result<Axis, MeshError> {
        let half = self.length() / 2.0;
        let mut b = vec![-half, half, 0.0];
        for k in 0..self.spans {
            let xc = self.fastener_x(k);
            b.push(xc - self.pad_length / 2.0);
            b.push(xc + self.pad_length / 2.0);
        }
        breakpoints_axis(b, h)
    }
}

/// An axis through every breakpoint (sorted, deduplicated) with cells ≤ `h` in between.
pub fn breakpoints_axis(mut b: Vec<f64>, h: f64) -> Result<Axis, MeshError> {
    positive("h", h)?;
    b.sort_by(|p, q| p.total_cmp(q));
    b.dedup_by(|p, q| (*p - *q).abs() < 1e-9);
    let mut pts = vec![b[0]];
    for w in b.windows(2) {
        let n = ((w[1] - w[0]) / h).ceil().max(1.0) as usize;
        for i in 1..=n {
            pts.push(w[0] + (w[1] - w[0]) * i as f64 / n as f64);
        }
    }
    Axis::from_points(pts)
}

fn all_at(m: &Mesh, f: &BoundaryFace, k: usize, v: f64, tol: f64) -> bool {
    f.nodes[..f.face_type.n_corners()]
        .iter()
        .all(|&n| (m.nodes[n][k] - v).abs() <= tol)
}

fn add_faces(m: &mut Mesh, name: &str, faces: &[&BoundaryFace]) -> Result<u32, MeshError> {
    m.add_face_set(name, face_blocks(faces.iter().copied()))
}

/// Nearest node to `p` among `nodes` (none if the list is empty).
fn nearest_node(m: &Mesh, p: [f64; 3], candidates: impl Iterator<Item = usize>) -> Option<usize> {
    candidates.min_by(|&a, &b| {
        let da = crate::shape::norm(crate::shape::sub(m.nodes[a], p));
        let db = crate::shape::norm(crate::shape::sub(m.nodes[b], p));
        da.total_cmp(&db)
    })
}

/// The rail: CHN60 extruded along x over the model length.
///
/// Region `rail`; face sets `rail_surface` (the radiating surface: all but the ends),
/// `rail_x_min`, `rail_x_max` (symmetric ends), `rail_foot` (the whole underside) and
/// `fastener_K_rail` for K = 1..spans (the footprints under the foot, x within the pad);
/// node set `rail_contact` (the rail-top node at x = 0, y = rail_y).
pub fn rail_mesh(spec: &TrackSpec) -> Result<Mesh, MeshError> {
    spec.validate()?;
    let opts = TriangulateOptions {
        quadratic: spec.quadratic,
        ..TriangulateOptions::new(spec.h.min(0.03))
    };
    let section = triangulate(&chn60_profile(), &[], opts, "rail")?;
    let x = spec.x_axis(spec.h)?;
    let mut m = extrude_x(&section, &x, [spec.rail_y, 0.0])?;
    let tol = 1e-9;
    // rename the swept sets
    for f in m.face_sets.iter_mut() {
        f.name = match f.name.as_str() {
            "boundary" => "rail_surface".into(),
            "start" => "rail_x_min".into(),
            "end" => "rail_x_max".into(),
            other => other.into(),
        };
    }
    let faces = boundary_faces(&m);
    let foot: Vec<&BoundaryFace> = faces
        .iter()
        .filter(|f| all_at(&m, f, 2, -RAIL_HEIGHT, tol))
        .collect();
    add_faces(&mut m, "rail_foot", &foot)?;
    for k in 0..spec.spans {
        let pad = spec.pad_faces(&m, &foot, k, tol);
        add_faces(&mut m, &format!("fastener_{}_rail", k + 1), &pad)?;
    }
    let top = nearest_node(&m, [0.0, spec.rail_y, 0.0], 0..m.n_nodes());
    if let Some(n) = top {
        m.add_node_set("rail_contact", vec![n])?;
    }
    Ok(m)
}

/// The slab track below the rail: CRTS II slab, CA mortar and base plate (half model,
/// 0 ≤ y ≤ width/2), hexahedra conforming between the layers.
///
/// Regions `slab`, `ca_mortar`, `base_plate`; face sets `fastener_K_slab` (slab-top
/// footprints under the rail foot), `track_surface` (every face exposed to air),
/// `base_bottom` (the fixed bottom), `symmetry_y0`, `track_x_min`, `track_x_max`.
pub fn slab_mesh(spec: &TrackSpec) -> Result<Mesh, MeshError> {
    spec.validate()?;
    let ct = if spec.quadratic {
        CellType::Hex20
    } else {
        CellType::Hex8
    };
    let x = spec.x_axis(spec.h_slab)?;
    let foot = [
        spec.rail_y - RAIL_FOOT_WIDTH / 2.0,
        spec.rail_y + RAIL_FOOT_WIDTH / 2.0,
    ];
    let (sw, mw, bw) = (spec.slab[0] / 2.0, spec.mortar[0] / 2.0, spec.base[0] / 2.0);
    let y = breakpoints_axis(vec![0.0, foot[0], foot[1], sw, mw, bw], spec.h_slab)?;
    let zt = spec.slab_top();
    let z1 = zt - spec.slab[1];
    let z2 = z1 - spec.mortar[1];
    let z3 = z2 - spec.base[1];
    let dz = spec.h_slab.min(0.05);
    let z = breakpoints_axis(vec![z3, z2, z1, zt], dz)?;
    let (nodes, block) = structured_block([&x, &y, &z], ct, |p| p)?;
    let mut m = Mesh::new();
    m.nodes = nodes;
    let npc = ct.n_nodes();
    let nc = ct.n_corners();
    let mut layers: [Vec<usize>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for c in block.connectivity.chunks_exact(npc) {
        let mut cen = [0.0; 3];
        for &n in &c[..nc] {
            for k in 0..3 {
                cen[k] += m.nodes[n][k] / nc as f64;
            }
        }
        let (layer, width) = if cen[2] > z1 {
            (0, sw)
        } else if cen[2] > z2 {
            (1, mw)
        } else {
            (2, bw)
        };
        if cen[1] < width {
            layers[layer].extend_from_slice(c);
        }
    }
    let [l0, l1, l2] = layers;
    m.add_region("slab", vec![CellBlock::new(ct, l0)])?;
    m.add_region("ca_mortar", vec![CellBlock::new(ct, l1)])?;
    m.add_region("base_plate", vec![CellBlock::new(ct, l2)])?;
    crate::generate::drop_unused_nodes(&mut m);
    let faces = boundary_faces(&m);
    let tol = 1e-9;
    let half = spec.length() / 2.0;
    let mut groups: [Vec<&BoundaryFace>; 5] = Default::default();
    for f in &faces {
        let g = if all_at(&m, f, 0, -half, tol) {
            3
        } else if all_at(&m, f, 0, half, tol) {
            4
        } else if all_at(&m, f, 2, z3, tol) {
            1
        } else if all_at(&m, f, 1, 0.0, tol) {
            2
        } else {
            0
        };
        groups[g].push(f);
    }
    let surface = groups[0].clone();
    for k in 0..spec.spans {
        let xc = spec.fastener_x(k);
        let pad: Vec<&BoundaryFace> = surface
            .iter()
            .copied()
            .filter(|f| {
                all_at(&m, f, 2, zt, tol)
                    && f.nodes[..f.face_type.n_corners()].iter().all(|&n| {
                        let p = m.nodes[n];
                        (p[0] - xc).abs() <= spec.pad_length / 2.0 + tol
                            && p[1] >= foot[0] - tol
                            && p[1] <= foot[1] + tol
                    })
            })
            .collect();
        add_faces(&mut m, &format!("fastener_{}_slab", k + 1), &pad)?;
    }
    for (g, name) in [
        "track_surface",
        "base_bottom",
        "symmetry_y0",
        "track_x_min",
        "track_x_max",
    ]
    .iter()
    .enumerate()
    {
        add_faces(&mut m, name, &groups[g])?;
    }
    Ok(m)
}

/// The rail and the slab track in one mesh (not node-conforming: the rail hangs on the
/// fastener footprints, `fastener_K_rail` above `fastener_K_slab`, through springs).
pub fn track_mesh(spec: &TrackSpec) -> Result<Mesh, MeshError> {
    let mut m = rail_mesh(spec)?;
    m.append(&slab_mesh(spec)?)?;
    Ok(m)
}

/// The CRH3-type wheel (profile of [`crh3_wheel_profile`]) revolved about its axle, the
/// tread's taping line standing on the rail top at x = 0, y = `rail_y`, z = 0.
///
/// Region `wheel`; face sets `wheel_surface` (all of it), `wheel_bore` (the axle seat);
/// node set `wheel_contact`. `n_theta` cells around (≥ 2π·0.46/h is advisable).
pub fn wheel_mesh(rail_y: f64, h: f64, n_theta: usize, quadratic: bool) -> Result<Mesh, MeshError> {
    in_range("h", h, 1e-3, 0.2)?;
    let opts = TriangulateOptions {
        quadratic,
        ..TriangulateOptions::new(h)
    };
    let prof = triangulate(&crh3_wheel_profile(), &[], opts, "wheel")?;
    let y0 = rail_y - wheel_dims::TAPING_LINE;
    let mut m = revolve_about_y(&prof, y0, [0.0, wheel_dims::ROLLING_RADIUS], n_theta)?;
    for f in m.face_sets.iter_mut() {
        if f.name == "boundary" {
            f.name = "wheel_surface".into();
        }
    }
    let faces = boundary_faces(&m);
    let zc = wheel_dims::ROLLING_RADIUS;
    let bore: Vec<&BoundaryFace> = faces
        .iter()
        .filter(|f| {
            f.nodes[..f.face_type.n_corners()].iter().all(|&n| {
                let p = m.nodes[n];
                ((p[0].powi(2) + (p[2] - zc).powi(2)).sqrt() - wheel_dims::BORE_RADIUS).abs() < 1e-6
            })
        })
        .collect();
    add_faces(&mut m, "wheel_bore", &bore)?;
    if let Some(n) = nearest_node(&m, [0.0, rail_y, 0.0], 0..m.n_nodes()) {
        m.add_node_set("wheel_contact", vec![n])?;
    }
    Ok(m)
}

/// The structural model of the seed: rail, slab track and wheel in one mesh, with the node
/// set `wheel_rail_contact` = [wheel node, rail node] (coincident points, distinct nodes:
/// the contact spring joins them, so `validate` lists them as a duplicate pair).
pub fn seed_structure(spec: &TrackSpec, wheel_n_theta: usize) -> Result<Mesh, MeshError> {
    let mut m = track_mesh(spec)?;
    let w = wheel_mesh(spec.rail_y, spec.h.max(0.01), wheel_n_theta, spec.quadratic)?;
    let off = m.n_nodes();
    m.append(&w)?;
    let rail = m.node_set("rail_contact")?.nodes[0];
    let wheel = w.node_set("wheel_contact")?.nodes[0] + off;
    m.add_node_set("wheel_rail_contact", vec![wheel, rail])?;
    Ok(m)
}

/// The acoustic domain of the seed around the rail and slab track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AcousticDomainSpec {
    /// Radius of the quarter cylinder about the track centre line, m (the seed: 4.25).
    pub radius: f64,
    /// Element size on the rail and track surfaces, m (the seed: 0.005 at 5 kHz).
    pub h_near: f64,
    /// Element size far out and on the arc, m (the seed: 0.05).
    pub h_far: f64,
    /// Element size along x, m.
    pub h_x: f64,
    /// Quadratic (wedge15) cells.
    pub quadratic: bool,
}

impl Default for AcousticDomainSpec {
    fn default() -> Self {
        AcousticDomainSpec {
            radius: 4.25,
            h_near: 0.005,
            h_far: 0.05,
            h_x: 0.05,
            quadratic: false,
        }
    }
}

impl AcousticDomainSpec {
    /// Sizes from a [`crate::WavelengthSizing`]: h_far at the top frequency, h_near a tenth
    /// of it (the rail's curvature needs it).
    pub fn from_sizing(radius: f64, sizing: &crate::WavelengthSizing) -> Result<Self, MeshError> {
        let h = sizing.element_size()?;
        Ok(AcousticDomainSpec {
            radius,
            h_near: h / 10.0,
            h_far: h,
            h_x: h,
            quadratic: false,
        })
    }
}

/// The air around the rail and slab track: the quarter cylinder y ≥ 0, z ≥ ground,
/// radius `radius` about the track centre line at ground level, minus the rail and the
/// slab-track block, extruded over the track length. The section is a constrained
/// Delaunay mesh graded from `h_near` on the solids to `h_far`; the rail and the track
/// are body-fitted (the wheel is not: see the crate's limitations).
///
/// Region `air`; face sets `rail_surface_air`, `track_surface_air` (the solid walls, their
/// normals out of the air, into the solids), `arc` (for infinite elements),
/// `symmetry_y0`, `ground`, `air_x_min`, `air_x_max`.
pub fn acoustic_domain(track: &TrackSpec, spec: &AcousticDomainSpec) -> Result<Mesh, MeshError> {
    track.validate()?;
    in_range("radius", spec.radius, 2.0, 50.0)?;
    in_range("h_near", spec.h_near, 1e-3, 1.0)?;
    in_range("h_far", spec.h_far, spec.h_near, 2.0)?;
    in_range("h_x", spec.h_x, 1e-3, 2.0)?;
    let z0 = track.ground();
    let zt = track.slab_top();
    let (sw, bw) = (track.slab[0] / 2.0, track.base[0] / 2.0);
    let zb = zt - track.slab[1] - track.mortar[1];
    let r = spec.radius;
    if r <= bw + 0.5 || zt - z0 > r - 0.5 {
        return Err(MeshError::OutOfRange {
            field: "radius".into(),
            value: r,
            allowed: format!("> base half-width + 0.5 m = {}", bw + 0.5),
        });
    }
    // outer loop, counter-clockwise in (y, z): along the slab top, down the track's side,
    // out along the ground, up the arc, down the symmetry line; the notch at h_near
    let fine = |a: [f64; 2], b: [f64; 2], h: f64| -> Vec<[f64; 2]> {
        let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let n = (l / h).ceil().max(1.0) as usize;
        (0..n)
            .map(|i| {
                let t = i as f64 / n as f64;
                [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
            })
            .collect()
    };
    let hn = spec.h_near.max(0.2 * spec.h_far).min(spec.h_far);
    let mut outer = Vec::new();
    outer.extend(fine([0.0, zt], [sw, zt], hn));
    outer.extend(fine([sw, zt], [sw, zb], hn));
    outer.extend(fine([sw, zb], [bw, zb], hn));
    outer.extend(fine([bw, zb], [bw, z0], hn));
    outer.extend(fine([bw, z0], [r, z0], spec.h_far));
    let n_arc = ((r * std::f64::consts::FRAC_PI_2) / spec.h_far)
        .ceil()
        .max(4.0) as usize;
    for i in 0..n_arc {
        let th = std::f64::consts::FRAC_PI_2 * i as f64 / n_arc as f64;
        outer.push([r * th.cos(), z0 + r * th.sin()]);
    }
    outer.extend(fine([0.0, z0 + r], [0.0, zt], spec.h_far));
    let rail: Vec<[f64; 2]> = chn60_profile()
        .iter()
        .map(|p| [p[0] + track.rail_y, p[1]])
        .collect();
    let opts = TriangulateOptions {
        h: spec.h_far,
        h_holes: Some(spec.h_near),
        min_angle_deg: 25.0,
        quadratic: spec.quadratic,
    };
    let section = triangulate(&outer, &[rail], opts, "air")?;
    let half = track.length() / 2.0;
    let x = breakpoints_axis(vec![-half, 0.0, half], spec.h_x)?;
    let mut m = extrude_x(&section, &x, [0.0, 0.0])?;
    m.face_sets.clear();
    let faces = boundary_faces(&m);
    let tol = 1e-9;
    let mut groups: [Vec<&BoundaryFace>; 7] = Default::default();
    let rail_box = |p: [f64; 3]| {
        (p[1] - track.rail_y).abs() <= RAIL_FOOT_WIDTH / 2.0 + tol
            && p[2] >= -RAIL_HEIGHT - tol
            && p[2] <= tol
    };
    for f in &faces {
        let corners = &f.nodes[..f.face_type.n_corners()];
        let g = if all_at(&m, f, 0, -half, tol) {
            5
        } else if all_at(&m, f, 0, half, tol) {
            6
        } else if corners.iter().all(|&n| rail_box(m.nodes[n])) {
            0
        } else if corners.iter().all(|&n| {
            let p = m.nodes[n];
            ((p[1].powi(2) + (p[2] - z0).powi(2)).sqrt() - r).abs() < 1e-6 * r
        }) {
            2
        } else if all_at(&m, f, 1, 0.0, tol) {
            3
        } else if corners.iter().all(|&n| {
            let p = m.nodes[n];
            (p[2] - z0).abs() <= tol && p[1] >= bw - tol
        }) {
            4
        } else {
            1
        };
        groups[g].push(f);
    }
    for (g, name) in [
        "rail_surface_air",
        "track_surface_air",
        "arc",
        "symmetry_y0",
        "ground",
        "air_x_min",
        "air_x_max",
    ]
    .iter()
    .enumerate()
    {
        add_faces(&mut m, name, &groups[g])?;
    }
    Ok(m)
}
