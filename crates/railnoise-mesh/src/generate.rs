//! Structured generators: graded boxes, spherical and cylindrical shells, the
//! quarter-cylinder O-grid; element sizes from elements per wavelength.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cell::CellType;
use crate::error::{count, in_range, positive, MeshError};
use crate::mesh::{CellBlock, Mesh};
use crate::surface::boundary_faces;

/// Element size for air from a target number of elements per wavelength:
/// h = c / (f_max · n). With quadratic elements, n counts elements (two node
/// intervals each).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WavelengthSizing {
    /// Highest frequency the mesh must resolve, Hz.
    pub max_frequency_hz: f64,
    /// Speed of sound, m/s.
    pub sound_speed: f64,
    /// Elements per wavelength (the seed uses 10).
    pub elements_per_wavelength: f64,
}

impl WavelengthSizing {
    /// The element size h = c / (f n), m; an error names a bad field.
    pub fn element_size(&self) -> Result<f64, MeshError> {
        let f = positive("max_frequency_hz", self.max_frequency_hz)?;
        let c = positive("sound_speed", self.sound_speed)?;
        let n = in_range(
            "elements_per_wavelength",
            self.elements_per_wavelength,
            1.0,
            1e3,
        )?;
        Ok(c / (f * n))
    }
}

/// Node coordinates along one axis of a structured grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Node coordinates, strictly increasing, at least two.
    pub points: Vec<f64>,
}

impl Axis {
    /// `n` equal cells on [a, b].
    pub fn uniform(a: f64, b: f64, n: usize) -> Result<Axis, MeshError> {
        Axis::graded(a, b, n, 1.0)
    }

    /// `n` cells on [a, b] whose sizes grow geometrically so that the last cell is
    /// `ratio` times the first (ratio < 1 refines towards b).
    pub fn graded(a: f64, b: f64, n: usize, ratio: f64) -> Result<Axis, MeshError> {
        in_range("axis start", a, -1e6, 1e6)?;
        in_range("axis end", b, -1e6, 1e6)?;
        if b <= a {
            return Err(MeshError::OutOfRange {
                field: "axis end".into(),
                value: b,
                allowed: format!("> start {a}"),
            });
        }
        count("cells along axis", n, 1, 10_000_000)?;
        in_range("grading ratio", ratio, 1e-6, 1e6)?;
        let q = if n > 1 {
            ratio.powf(1.0 / (n as f64 - 1.0))
        } else {
            1.0
        };
        let mut w: Vec<f64> = (0..n).map(|i| q.powi(i as i32)).collect();
        let s: f64 = w.iter().sum();
        w.iter_mut().for_each(|x| *x /= s);
        let mut points = Vec::with_capacity(n + 1);
        let mut x = a;
        points.push(a);
        for wi in &w[..n - 1] {
            x += wi * (b - a);
            points.push(x);
        }
        points.push(b);
        Ok(Axis { points })
    }

    /// `[a, b]` with cells no larger than `h`.
    pub fn with_size(a: f64, b: f64, h: f64) -> Result<Axis, MeshError> {
        positive("element size h", h)?;
        let n = ((b - a).abs() / h).ceil().max(1.0) as usize;
        Axis::uniform(a, b, n)
    }

    /// Explicit node coordinates (strictly increasing, finite, at least two).
    pub fn from_points(points: Vec<f64>) -> Result<Axis, MeshError> {
        if points.len() < 2 {
            return Err(MeshError::OutOfRange {
                field: "axis points".into(),
                value: points.len() as f64,
                allowed: "at least 2".into(),
            });
        }
        for w in points.windows(2) {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)
                || !w[0].is_finite()
                || !w[1].is_finite()
            {
                return Err(MeshError::OutOfRange {
                    field: "axis point".into(),
                    value: w[1],
                    allowed: format!("finite and > {}", w[0]),
                });
            }
        }
        Ok(Axis { points })
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.points.len() - 1
    }

    /// Node coordinates refined by midpoints when `quadratic`.
    fn fine(&self, quadratic: bool) -> Vec<f64> {
        if !quadratic {
            return self.points.clone();
        }
        let mut v = Vec::with_capacity(2 * self.points.len());
        for w in self.points.windows(2) {
            v.push(w[0]);
            v.push(0.5 * (w[0] + w[1]));
        }
        v.push(*self.points.last().unwrap_or(&0.0));
        v
    }
}

fn check_volume_type(ct: CellType) -> Result<(), MeshError> {
    match ct {
        CellType::Hex8 | CellType::Hex20 | CellType::Hex27 | CellType::Tet4 | CellType::Tet10 => {
            Ok(())
        }
        other => Err(MeshError::Unsupported {
            operation: "structured volume mesh".into(),
            message: format!("cell type {other}; use hex8, hex20, hex27, tet4 or tet10"),
        }),
    }
}

/// The six tetrahedra of the Kuhn split of a hex along its diagonal 0–6, as hex
/// corner offsets; conforming between neighbouring hexes of a structured grid.
fn kuhn_tets() -> Vec<[[usize; 3]; 4]> {
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut out = Vec::new();
    for p in perms {
        let mut c = [0usize; 3];
        let mut t = [[0usize; 3]; 4];
        t[0] = c;
        for (s, &axis) in p.iter().enumerate() {
            c[axis] = 1;
            t[s + 1] = c;
        }
        // orientation: swap two corners if the signed volume is negative
        let d = |a: [usize; 3], b: [usize; 3]| {
            [
                a[0] as f64 - b[0] as f64,
                a[1] as f64 - b[1] as f64,
                a[2] as f64 - b[2] as f64,
            ]
        };
        let v = crate::shape::dot(
            crate::shape::cross(d(t[1], t[0]), d(t[2], t[0])),
            d(t[3], t[0]),
        );
        if v < 0.0 {
            t.swap(1, 2);
        }
        out.push(t);
    }
    out
}

/// A structured block of cells of type `ct` (hex8/20/27, tet4/10) on the tensor grid of
/// the three parametric axes, with node positions `map(parametric point)`.
/// Quadratic nodes are placed at `map` of the parametric mid-points, so a map onto
/// a curved surface puts them on it. Returns nodes and the cell block (no unused nodes).
pub fn structured_block(
    axes: [&Axis; 3],
    ct: CellType,
    map: impl Fn([f64; 3]) -> [f64; 3] + Sync,
) -> Result<(Vec<[f64; 3]>, CellBlock), MeshError> {
    check_volume_type(ct)?;
    let quad = ct.order() == 2;
    let s = if quad { 2 } else { 1 };
    let fine: Vec<Vec<f64>> = axes.iter().map(|a| a.fine(quad)).collect();
    let nf = [fine[0].len(), fine[1].len(), fine[2].len()];
    let nc = [axes[0].n_cells(), axes[1].n_cells(), axes[2].n_cells()];
    let total = nc[0]
        .checked_mul(nc[1])
        .and_then(|v| v.checked_mul(nc[2]))
        .unwrap_or(usize::MAX);
    count("structured cells", total, 1, 50_000_000)?;
    let lin = |i: usize, j: usize, k: usize| i + nf[0] * (j + nf[1] * k);
    // local node offsets on the fine grid
    let offsets: Vec<Vec<[usize; 3]>> = match ct {
        CellType::Hex8 | CellType::Hex20 | CellType::Hex27 => {
            let o: Vec<[usize; 3]> = ct
                .reference_nodes()
                .iter()
                .map(|x| {
                    [
                        ((x[0] + 1.0) / 2.0 * s as f64).round() as usize,
                        ((x[1] + 1.0) / 2.0 * s as f64).round() as usize,
                        ((x[2] + 1.0) / 2.0 * s as f64).round() as usize,
                    ]
                })
                .collect();
            vec![o]
        }
        _ => kuhn_tets()
            .into_iter()
            .map(|t| {
                let mut o: Vec<[usize; 3]> = t.iter().map(|c| c.map(|v| v * s)).collect();
                if quad {
                    for &[a, b] in CellType::Tet10.edges() {
                        o.push([
                            (o[a][0] + o[b][0]) / 2,
                            (o[a][1] + o[b][1]) / 2,
                            (o[a][2] + o[b][2]) / 2,
                        ]);
                    }
                }
                o
            })
            .collect(),
    };
    let npc = ct.n_nodes();
    let per_hex = offsets.len();
    // What this allocates: connectivity, the used/renumbering maps of the fine grid and the
    // kept coordinates (an upper bound: every fine node kept).
    let n_fine_est = nf[0] as f64 * nf[1] as f64 * nf[2] as f64;
    let word = std::mem::size_of::<usize>() as f64;
    let bytes = total as f64 * (per_hex * npc) as f64 * word + n_fine_est * (1.0 + word + 24.0);
    railnoise_core::check_memory(
        &format!("a structured mesh of {total} {} cells", ct.name()),
        bytes,
        "a coarser mesh size or a smaller domain",
    )?;
    let mut conn = vec![0usize; total * per_hex * npc];
    conn.par_chunks_mut(per_hex * npc)
        .enumerate()
        .for_each(|(c, out)| {
            let i = c % nc[0];
            let j = (c / nc[0]) % nc[1];
            let k = c / (nc[0] * nc[1]);
            let base = [i * s, j * s, k * s];
            for (t, off) in offsets.iter().enumerate() {
                for (n, o) in off.iter().enumerate() {
                    out[t * npc + n] = lin(base[0] + o[0], base[1] + o[1], base[2] + o[2]);
                }
            }
        });
    // compact: keep only the fine-grid nodes used (hex20/tets skip some)
    let n_fine = nf[0] * nf[1] * nf[2];
    let mut used = vec![false; n_fine];
    for &n in &conn {
        used[n] = true;
    }
    let mut new_id = vec![usize::MAX; n_fine];
    let mut kept = Vec::new();
    for (g, u) in used.iter().enumerate() {
        if *u {
            new_id[g] = kept.len();
            kept.push(g);
        }
    }
    conn.par_iter_mut().for_each(|n| *n = new_id[*n]);
    let nodes: Vec<[f64; 3]> = kept
        .par_iter()
        .map(|&g| {
            let i = g % nf[0];
            let j = (g / nf[0]) % nf[1];
            let k = g / (nf[0] * nf[1]);
            map([fine[0][i], fine[1][j], fine[2][k]])
        })
        .collect();
    Ok((nodes, CellBlock::new(ct, conn)))
}

/// A graded structured box `x × y × z` of one region with face sets `x_min`, `x_max`,
/// `y_min`, `y_max`, `z_min`, `z_max`. Tets come from the Kuhn split (6 per hex).
pub fn box_mesh(
    x: &Axis,
    y: &Axis,
    z: &Axis,
    ct: CellType,
    region: &str,
) -> Result<Mesh, MeshError> {
    let (nodes, block) = structured_block([x, y, z], ct, |p| p)?;
    let mut m = Mesh::new();
    m.nodes = nodes;
    m.add_region(region, vec![block])?;
    let faces = boundary_faces(&m);
    let (lo, hi) = (
        [x.points[0], y.points[0], z.points[0]],
        [
            *x.points.last().unwrap_or(&0.0),
            *y.points.last().unwrap_or(&0.0),
            *z.points.last().unwrap_or(&0.0),
        ],
    );
    let tol = 1e-9 * (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        m.add_boundary_face_set(&format!("{axis}_min"), &faces, |p| {
            (p[k] - lo[k]).abs() <= tol
        })?;
        m.add_boundary_face_set(&format!("{axis}_max"), &faces, |p| {
            (p[k] - hi[k]).abs() <= tol
        })?;
    }
    Ok(m)
}

/// Which part of a sphere a shell covers; cut planes become symmetry face sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum SphereSector {
    /// The whole sphere.
    Full,
    /// z ≥ 0 (face set `symmetry_z0`).
    Half,
    /// y ≥ 0, z ≥ 0 (`symmetry_y0`, `symmetry_z0`).
    Quarter,
    /// x, y, z ≥ 0 (`symmetry_x0`, `symmetry_y0`, `symmetry_z0`).
    Octant,
}

/// A spherical shell r_i ≤ r ≤ r_o about the origin, built as a cubed sphere (six
/// equiangular patches, no polar singularity). `n_quarter` cells span 90° (must be
/// even so that the cut planes are grid planes), `n_radial` cells span the thickness.
/// All nodes, including quadratic ones, lie on the true spheres r = const.
/// Face sets: `inner`, `outer` and the symmetry planes of the sector.
pub fn spherical_shell(
    inner: f64,
    outer: f64,
    n_quarter: usize,
    n_radial: usize,
    sector: SphereSector,
    ct: CellType,
) -> Result<Mesh, MeshError> {
    positive("inner radius", inner)?;
    if outer.partial_cmp(&inner) != Some(std::cmp::Ordering::Greater) || !outer.is_finite() {
        return Err(MeshError::OutOfRange {
            field: "outer radius".into(),
            value: outer,
            allowed: format!("finite and > inner radius {inner}"),
        });
    }
    count("n_quarter", n_quarter, 2, 2000)?;
    if !n_quarter.is_multiple_of(2) {
        return Err(MeshError::OutOfRange {
            field: "n_quarter".into(),
            value: n_quarter as f64,
            allowed: "an even number".into(),
        });
    }
    let a = Axis::uniform(-1.0, 1.0, n_quarter)?;
    let r = Axis::uniform(inner, outer, n_radial)?;
    let mut mesh = Mesh::new();
    // six patches: (normal axis, sign)
    let mut blocks_nodes = Vec::new();
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let (nodes, block) = structured_block([&a, &a, &r], ct, |p| {
                let (u, v) = ((p[0] * FRAC_PI_4).tan(), (p[1] * FRAC_PI_4).tan());
                let mut d = [0.0; 3];
                d[axis] = sign;
                // keep each patch right-handed: (u, v, outward) positively oriented
                d[(axis + 1) % 3] = u * sign;
                d[(axis + 2) % 3] = v;
                let l = crate::shape::norm(d);
                [d[0] / l * p[2], d[1] / l * p[2], d[2] / l * p[2]]
            })?;
            blocks_nodes.push((nodes, block));
        }
    }
    let mut conn_all = Vec::new();
    for (nodes, block) in blocks_nodes {
        let off = mesh.nodes.len();
        mesh.nodes.extend(nodes);
        conn_all.extend(block.connectivity.iter().map(|n| n + off));
    }
    // keep the cells of the sector (by centroid of corners)
    let npc = ct.n_nodes();
    let nc = ct.n_corners();
    let keep = |c: &[usize]| {
        let mut cen = [0.0; 3];
        for &n in &c[..nc] {
            for k in 0..3 {
                cen[k] += mesh.nodes[n][k];
            }
        }
        match sector {
            SphereSector::Full => true,
            SphereSector::Half => cen[2] > 0.0,
            SphereSector::Quarter => cen[1] > 0.0 && cen[2] > 0.0,
            SphereSector::Octant => cen[0] > 0.0 && cen[1] > 0.0 && cen[2] > 0.0,
        }
    };
    let conn: Vec<usize> = conn_all
        .chunks_exact(npc)
        .filter(|c| keep(c))
        .flatten()
        .copied()
        .collect();
    mesh.add_region("shell", vec![CellBlock::new(ct, conn)])?;
    mesh.merge_duplicate_nodes(1e-9 * outer);
    drop_unused_nodes(&mut mesh);
    let faces = boundary_faces(&mesh);
    let tol = 1e-9 * outer;
    let rad = |p: [f64; 3]| crate::shape::norm(p);
    mesh.add_boundary_face_set("inner", &faces, |p| (rad(p) - inner).abs() <= tol)?;
    mesh.add_boundary_face_set("outer", &faces, |p| (rad(p) - outer).abs() <= tol)?;
    let planes: &[usize] = match sector {
        SphereSector::Full => &[],
        SphereSector::Half => &[2],
        SphereSector::Quarter => &[1, 2],
        SphereSector::Octant => &[0, 1, 2],
    };
    for &k in planes {
        let name = ["symmetry_x0", "symmetry_y0", "symmetry_z0"][k];
        mesh.add_boundary_face_set(name, &faces, |p| p[k].abs() <= tol)?;
    }
    Ok(mesh)
}

/// Remove nodes no region cell uses, renumbering everything.
pub fn drop_unused_nodes(mesh: &mut Mesh) {
    let mut used = vec![false; mesh.nodes.len()];
    for r in &mesh.regions {
        for b in &r.blocks {
            for &n in &b.connectivity {
                if let Some(u) = used.get_mut(n) {
                    *u = true;
                }
            }
        }
    }
    for s in &mesh.node_sets {
        for &n in &s.nodes {
            if let Some(u) = used.get_mut(n) {
                *u = true;
            }
        }
    }
    let mut map = vec![usize::MAX; mesh.nodes.len()];
    let mut nodes = Vec::new();
    for (i, &u) in used.iter().enumerate() {
        if u {
            map[i] = nodes.len();
            nodes.push(mesh.nodes[i]);
        }
    }
    mesh.nodes = nodes;
    for r in mesh.regions.iter_mut() {
        for b in r.blocks.iter_mut() {
            b.connectivity.iter_mut().for_each(|n| *n = map[*n]);
        }
    }
    for f in mesh.face_sets.iter_mut() {
        for b in f.blocks.iter_mut() {
            b.connectivity.iter_mut().for_each(|n| *n = map[*n]);
        }
    }
    for s in mesh.node_sets.iter_mut() {
        s.nodes.iter_mut().for_each(|n| *n = map[*n]);
    }
}

/// A cylindrical shell r_i ≤ r ≤ r_o about the x axis, 0 ≤ θ ≤ `angle` (θ from +y
/// towards +z), extruded along x over `x`. `n_theta` cells span the angle. All nodes
/// lie on the true cylinders. Face sets: `inner`, `outer`, `x_min`, `x_max`, and
/// for a partial angle `theta_min` (y ≥ 0 half of the plane z = 0) and `theta_max`.
pub fn cylindrical_shell(
    inner: f64,
    outer: f64,
    angle: f64,
    n_theta: usize,
    n_radial: usize,
    x: &Axis,
    ct: CellType,
) -> Result<Mesh, MeshError> {
    positive("inner radius", inner)?;
    if outer.partial_cmp(&inner) != Some(std::cmp::Ordering::Greater) || !outer.is_finite() {
        return Err(MeshError::OutOfRange {
            field: "outer radius".into(),
            value: outer,
            allowed: format!("finite and > inner radius {inner}"),
        });
    }
    in_range("angle", angle, 1e-6, 2.0 * PI)?;
    let t = Axis::uniform(0.0, angle, n_theta)?;
    let r = Axis::uniform(inner, outer, n_radial)?;
    // parametric (r, θ, x): (r, θ) counter-clockwise seen from +x ⇒ right-handed with x
    let (nodes, block) = structured_block([&r, &t, x], ct, |p| {
        [p[2], p[0] * p[1].cos(), p[0] * p[1].sin()]
    })?;
    let mut mesh = Mesh::new();
    mesh.nodes = nodes;
    mesh.add_region("shell", vec![block])?;
    let full = (angle - 2.0 * PI).abs() < 1e-12;
    if full {
        mesh.merge_duplicate_nodes(1e-9 * outer);
    }
    let faces = boundary_faces(&mesh);
    let tol = 1e-9 * outer.max(x.points[x.n_cells()] - x.points[0]);
    let rad = |p: [f64; 3]| (p[1] * p[1] + p[2] * p[2]).sqrt();
    let (x0, x1) = (x.points[0], x.points[x.n_cells()]);
    mesh.add_boundary_face_set("inner", &faces, |p| (rad(p) - inner).abs() <= tol)?;
    mesh.add_boundary_face_set("outer", &faces, |p| (rad(p) - outer).abs() <= tol)?;
    mesh.add_boundary_face_set("x_min", &faces, |p| (p[0] - x0).abs() <= tol)?;
    mesh.add_boundary_face_set("x_max", &faces, |p| (p[0] - x1).abs() <= tol)?;
    if !full {
        let (s, c) = angle.sin_cos();
        mesh.add_boundary_face_set("theta_min", &faces, |p| p[2].abs() <= tol && p[1] >= -tol)?;
        mesh.add_boundary_face_set("theta_max", &faces, |p| {
            (p[2] * c - p[1] * s).abs() <= tol && p[1] * c + p[2] * s >= -tol
        })?;
    }
    Ok(mesh)
}

/// A quarter cylinder y ≥ 0, z ≥ 0, y² + z² ≤ R² about the x axis (shifted so its axis
/// passes through `(y0, z0)`), meshed as an O-grid: a square core [0, R/2]² and two
/// curved patches out to the arc, extruded along x. `n` cells span the core side (and
/// each patch tangentially), `n_radial` cells span core to arc. Nodes on the arc lie on
/// the true circle. Face sets: `arc`, `symmetry_y0` (y = y0), `bottom_z0` (z = z0),
/// `x_min`, `x_max`.
pub fn quarter_cylinder_ogrid(
    radius: f64,
    axis_yz: [f64; 2],
    n: usize,
    n_radial: usize,
    x: &Axis,
    ct: CellType,
    region: &str,
) -> Result<Mesh, MeshError> {
    positive("radius", radius)?;
    let core = 0.5 * radius;
    let u = Axis::uniform(0.0, 1.0, n)?;
    let s = Axis::uniform(0.0, 1.0, n_radial)?;
    let [y0, z0] = axis_yz;
    let mut mesh = Mesh::new();
    let mut conn = Vec::new();
    let mut add = |nodes: Vec<[f64; 3]>, block: CellBlock| {
        let off = mesh.nodes.len();
        mesh.nodes.extend(nodes);
        conn.extend(block.connectivity.iter().map(|k| k + off));
    };
    // core: parametric (y, z, x) is right-handed
    let (nd, b) = structured_block([&u, &u, x], ct, |p| {
        [p[2], y0 + core * p[0], z0 + core * p[1]]
    })?;
    add(nd, b);
    // patch A: from the core side y = core (t: z from 0 to core) out to the arc θ ∈ [0, π/4]
    let (nd, b) = structured_block([&s, &u, x], ct, |p| {
        let (sv, t) = (p[0], p[1]);
        let th = t * FRAC_PI_4;
        let inner = [core, core * t];
        let outer = [radius * th.cos(), radius * th.sin()];
        [
            p[2],
            y0 + (1.0 - sv) * inner[0] + sv * outer[0],
            z0 + (1.0 - sv) * inner[1] + sv * outer[1],
        ]
    })?;
    add(nd, b);
    // patch B: from the core side z = core (t: y from core down to 0) out to θ ∈ [π/4, π/2]
    let (nd, b) = structured_block([&s, &u, x], ct, |p| {
        let (sv, t) = (p[0], p[1]);
        let th = FRAC_PI_4 + t * FRAC_PI_4;
        let inner = [core * (1.0 - t), core];
        let outer = [radius * th.cos(), radius * th.sin()];
        [
            p[2],
            y0 + (1.0 - sv) * inner[0] + sv * outer[0],
            z0 + (1.0 - sv) * inner[1] + sv * outer[1],
        ]
    })?;
    add(nd, b);
    mesh.add_region(region, vec![CellBlock::new(ct, conn)])?;
    mesh.merge_duplicate_nodes(1e-9 * radius);
    let faces = boundary_faces(&mesh);
    let tol = 1e-9 * radius.max(x.points[x.n_cells()] - x.points[0]);
    let (x0, x1) = (x.points[0], x.points[x.n_cells()]);
    let rad = |p: [f64; 3]| ((p[1] - y0).powi(2) + (p[2] - z0).powi(2)).sqrt();
    mesh.add_boundary_face_set("arc", &faces, |p| (rad(p) - radius).abs() <= tol)?;
    mesh.add_boundary_face_set("symmetry_y0", &faces, |p| (p[1] - y0).abs() <= tol)?;
    mesh.add_boundary_face_set("bottom_z0", &faces, |p| (p[2] - z0).abs() <= tol)?;
    mesh.add_boundary_face_set("x_min", &faces, |p| (p[0] - x0).abs() <= tol)?;
    mesh.add_boundary_face_set("x_max", &faces, |p| (p[0] - x1).abs() <= tol)?;
    Ok(mesh)
}

/// Cells per quarter arc of radius `r` for an element size `h` (at least 2, even).
pub fn cells_for_arc(r: f64, angle: f64, h: f64) -> Result<usize, MeshError> {
    positive("element size h", h)?;
    let n = ((r * angle / h).ceil() as usize).max(2);
    Ok(n + n % 2)
}

/// Half of π, re-exported for callers building sectors.
pub const QUARTER_TURN: f64 = FRAC_PI_2;
