//! One-way coupling: the structure's surface motion on a face set becomes a
//! normal-velocity source on an acoustic face set that need not conform
//! (other nodes, other cell types, other geometric resolution).
//!
//! Built once per (structure set, air set, meshes), frequency independent:
//!
//! 1. every quadrature point x_q of the air face set (fem [`FaceValues`], unit
//!    normal n_q out of the fluid) is projected onto the closest point of the
//!    structure face set (railnoise-mesh [`Transfer::to_points`]), giving
//!    interpolation weights w_qj on structure nodes;
//! 2. the air nodal load g_i = ∫ N_i v_n dS is then the linear map
//!    g_i = Σ_q N_i(x_q) |J|w_q Σ_j w_qj v_j·n_q of the structure's nodal
//!    velocity v_j = iω u_j (or −Σ_j w_qj v_{n,j} for a nodal normal velocity
//!    along the structure's outward normal, which is −n_q);
//! 3. the volume velocity Q = ∫ v·n_s dS of the structure set (n_s out of the
//!    structure, into the fluid) is integrated on the structure's own faces;
//!    the air side carries −Σ_i g_i. Their difference (interpolation and
//!    geometry error) is spread as the uniform normal velocity that corrects
//!    it with the least L2 norm: g ← g − m (Q + Σ g)/A, m_i = ∫ N_i dS,
//!    A = Σ m_i. After it the air side's volume velocity equals the
//!    structure's to round-off.
//!
//! The source's right-hand side is that of helmholtz's `NormalVelocity`,
//! f_i = −iωρ g_i (e^{+iωt}, ∂p/∂n = −iωρ v_n with n out of the fluid). Its
//! face loop is not reused because the transfer needs the per-point linear
//! map, built once, rather than a closure of (x, n) evaluated per frequency.

use railnoise_core::c64;
use railnoise_fem::{AcousticSource, FaceValues, FeSpace, QuadratureRule, SourceError, MAX_NODES};
use railnoise_helmholtz::model::AcousticModel;
use railnoise_mesh::{CellBlock, Mesh, Transfer};

use crate::error::{check_range, CouplingError};

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// Memory the per-point tables of one transfer may take, bytes.
pub const MAX_TRANSFER_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Default of [`TransferOptions::max_gap_ratio`].
pub const DEFAULT_MAX_GAP_RATIO: f64 = 0.25;

/// Options of [`OneWayTransfer`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferOptions {
    /// Largest distance between the two surfaces, as a fraction of the local
    /// face size (longest corner edge of the face the point lies on), checked
    /// both ways; larger gaps mean the face sets do not describe the same
    /// surface and are an error. Range (0, 10].
    pub max_gap_ratio: f64,
    /// Extra quadrature degree on the air faces beyond 2 × their order (the
    /// transferred field is only piecewise smooth on them). Range 0..=8.
    pub extra_quadrature_degree: usize,
    /// The part of the structure face set the air faces: structure quadrature
    /// points outside this box radiate into no part of this air (a track
    /// longer than the air domain) and are left out of the volume velocity
    /// and of the structure → air gap check. `None`: all of the set.
    pub structure_window: Option<Window>,
}

/// An axis-aligned box [lower, upper] (m; ±∞ for an open side), closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Lower corner, m.
    pub lower: [f64; 3],
    /// Upper corner, m.
    pub upper: [f64; 3],
}

impl Window {
    /// The slab lower ≤ x ≤ upper (all y, z).
    pub fn x_range(lower: f64, upper: f64) -> Self {
        Window {
            lower: [lower, f64::NEG_INFINITY, f64::NEG_INFINITY],
            upper: [upper, f64::INFINITY, f64::INFINITY],
        }
    }

    /// Whether `p` lies in the box.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        (0..3).all(|d| p[d] >= self.lower[d] && p[d] <= self.upper[d])
    }
}

impl Default for TransferOptions {
    fn default() -> Self {
        TransferOptions {
            max_gap_ratio: DEFAULT_MAX_GAP_RATIO,
            extra_quadrature_degree: 2,
            structure_window: None,
        }
    }
}

/// The structure's motion on its face set, as nodal values of its FE space.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum SurfaceMotion<'a> {
    /// Complex displacement amplitude u, m, laid out as the structure space's
    /// DOFs (3 components per node); v = iωu.
    Displacement(&'a [c64]),
    /// Complex velocity amplitude v, m/s, same layout.
    Velocity(&'a [c64]),
    /// Complex normal velocity v_n, m/s, one value per node of the structure
    /// space, along the structure's outward normal (into the fluid).
    NormalVelocity(&'a [c64]),
}

/// The frequency-independent one-way map from structure surface motion to an
/// acoustic normal-velocity load (see the module docs).
#[derive(Debug, Clone)]
pub struct OneWayTransfer {
    structure_set: String,
    air_set: String,
    density: f64,
    /// Structure space: nodes and components.
    n_structure_nodes: usize,
    structure_components: usize,
    /// Air space size.
    n_air_nodes: usize,
    n_air_dofs: usize,
    /// Per air quadrature point: unit normal out of the fluid.
    normals: Vec<[f64; 3]>,
    /// Per air quadrature point: |J| w, m².
    air_jxw: Vec<f64>,
    /// Per air quadrature point: its position, m.
    air_points: Vec<[f64; 3]>,
    /// Per air quadrature point q: structure nodes and weights in
    /// `rows[row_ptr[q]..row_ptr[q + 1]]`.
    row_ptr: Vec<usize>,
    rows: Vec<(usize, f64)>,
    /// Per air quadrature point q: (air DOF, N_a |J| w) in
    /// `loads[load_ptr[q]..load_ptr[q + 1]]`.
    load_ptr: Vec<usize>,
    loads: Vec<(usize, f64)>,
    /// m_i = ∫ N_i dS on the air set, sparse (air DOF, value).
    air_mass: Vec<(usize, f64)>,
    air_area: f64,
    /// Q = Σ coefficient × nodal value on the structure side, for 3-component
    /// motion (DOF, n_s·N |J| w) and for nodal normal velocity (node, N |J| w).
    structure_q_vector: Vec<(usize, f64)>,
    structure_q_scalar: Vec<(usize, f64)>,
    structure_area: f64,
    max_gap: f64,
}

fn face_set_names(space: &FeSpace) -> String {
    let names = space.face_set_names();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

fn check_face_set(space: &FeSpace, side: &'static str, name: &str) -> Result<(), CouplingError> {
    let present = space
        .face_blocks()
        .iter()
        .any(|b| b.name() == name && !b.is_empty());
    if present {
        Ok(())
    } else {
        Err(CouplingError::MissingFaceSet {
            side,
            name: name.into(),
            available: face_set_names(space),
        })
    }
}

/// A railnoise-mesh [`Mesh`] holding only the faces of `set` of `space` (all
/// of the space's nodes), for the point locator.
pub(crate) fn face_set_mesh(space: &FeSpace, set: &str) -> Result<Mesh, CouplingError> {
    let mut mesh = Mesh::new();
    mesh.nodes = space.nodes().to_vec();
    let mut blocks: Vec<CellBlock> = Vec::new();
    for fb in space.face_set(set)? {
        let ct = fb.element();
        let mut conn = Vec::with_capacity(fb.len() * fb.element().n_nodes());
        for f in 0..fb.len() {
            conn.extend_from_slice(fb.nodes(f));
        }
        match blocks.iter_mut().find(|b| b.cell_type == ct) {
            Some(b) => b.connectivity.extend(conn),
            None => blocks.push(CellBlock::new(ct, conn)),
        }
    }
    mesh.add_face_set(set, blocks)?;
    Ok(mesh)
}

/// Longest corner-to-corner edge of a face with corner coordinates `c`.
fn face_size(c: &[[f64; 3]]) -> f64 {
    let mut h: f64 = 0.0;
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            let d = [c[i][0] - c[j][0], c[i][1] - c[j][1], c[i][2] - c[j][2]];
            h = h.max((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
        }
    }
    h
}

/// Quadrature points of a face set: (point, normal, |J|w, face size, face
/// nodes, shape values), face by face.
struct FacePoints {
    points: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    jxw: Vec<f64>,
    sizes: Vec<f64>,
    /// (node, N) per point, flat with `ptr`.
    ptr: Vec<usize>,
    shapes: Vec<(usize, f64)>,
}

impl FacePoints {
    /// Keep the points where `keep` holds.
    fn retain(&mut self, keep: impl Fn([f64; 3]) -> bool) {
        let mut out = FacePoints {
            points: Vec::new(),
            normals: Vec::new(),
            jxw: Vec::new(),
            sizes: Vec::new(),
            ptr: vec![0],
            shapes: Vec::new(),
        };
        for q in 0..self.points.len() {
            if keep(self.points[q]) {
                out.points.push(self.points[q]);
                out.normals.push(self.normals[q]);
                out.jxw.push(self.jxw[q]);
                out.sizes.push(self.sizes[q]);
                out.shapes
                    .extend_from_slice(&self.shapes[self.ptr[q]..self.ptr[q + 1]]);
                out.ptr.push(out.shapes.len());
            }
        }
        *self = out;
    }
}

fn face_points(space: &FeSpace, set: &str, extra: usize) -> Result<FacePoints, CouplingError> {
    let mut out = FacePoints {
        points: Vec::new(),
        normals: Vec::new(),
        jxw: Vec::new(),
        sizes: Vec::new(),
        ptr: vec![0],
        shapes: Vec::new(),
    };
    for fb in space.face_set(set)? {
        let et = fb.element();
        let nn = et.n_nodes();
        let nv = et.n_corners();
        let mut fv = FaceValues::new(et, QuadratureRule::for_element(et, extra)?)?;
        let mut xs = [[0.0; 3]; MAX_NODES];
        for f in 0..fb.len() {
            let nodes = fb.nodes(f);
            space.gather_coords(nodes, &mut xs[..nn]);
            fv.reinit(f, &xs[..nn])?;
            let h = face_size(&xs[..nv]);
            for q in 0..fv.n_points() {
                out.points.push(fv.point(q));
                out.normals.push(fv.normal(q));
                out.jxw.push(fv.jxw(q));
                out.sizes.push(h);
                for (a, &node) in nodes.iter().enumerate() {
                    out.shapes.push((node, fv.shape(q, a)));
                }
                out.ptr.push(out.shapes.len());
            }
        }
    }
    Ok(out)
}

impl OneWayTransfer {
    /// Build the transfer from face set `structure_set` of the structure's FE
    /// space (any number of components; the motion's layout is its DOF map) to
    /// face set `air_set` of the acoustic space (one pressure DOF per node),
    /// for air of density `density` (kg/m³), with default options.
    pub fn new(
        structure: &FeSpace,
        structure_set: &str,
        air: &FeSpace,
        air_set: &str,
        density: f64,
    ) -> Result<Self, CouplingError> {
        Self::with_options(
            structure,
            structure_set,
            air,
            air_set,
            density,
            &TransferOptions::default(),
        )
    }

    /// [`OneWayTransfer::new`] onto the space and air of an acoustic model.
    pub fn for_model(
        structure: &FeSpace,
        structure_set: &str,
        model: &AcousticModel,
        air_set: &str,
    ) -> Result<Self, CouplingError> {
        Self::new(
            structure,
            structure_set,
            model.space(),
            air_set,
            model.spec().air.density,
        )
    }

    /// [`OneWayTransfer::new`] with explicit options.
    pub fn with_options(
        structure: &FeSpace,
        structure_set: &str,
        air: &FeSpace,
        air_set: &str,
        density: f64,
        options: &TransferOptions,
    ) -> Result<Self, CouplingError> {
        check_range("density", density, 1e-6, 1e5)?;
        check_range("max_gap_ratio", options.max_gap_ratio, 1e-12, 10.0)?;
        check_range(
            "extra_quadrature_degree",
            options.extra_quadrature_degree as f64,
            0.0,
            8.0,
        )?;
        check_face_set(structure, "structure", structure_set)?;
        check_face_set(air, "air", air_set)?;
        if air.components() != 1 {
            return Err(CouplingError::FieldLength {
                what: "components per node of the air space".into(),
                expected: 1,
                got: air.components(),
            });
        }
        let ratio = options.max_gap_ratio;
        let air_pts = face_points(air, air_set, options.extra_quadrature_degree)?;
        let mut st_pts = face_points(structure, structure_set, 2)?;
        if let Some(w) = &options.structure_window {
            st_pts.retain(|p| w.contains(p));
            if st_pts.points.is_empty() {
                return Err(CouplingError::OutOfRange {
                    field: format!("structure_window of face set {structure_set:?}"),
                    value: f64::NAN,
                    allowed: format!(
                        "a box holding part of the set (lower {:?}, upper {:?} m holds none)",
                        w.lower, w.upper
                    ),
                });
            }
        }
        // memory of the per-point tables (the transfer rows have as many
        // entries as a structure face has nodes)
        let n_q = air_pts.points.len();
        let max_face_nodes = structure
            .face_set(structure_set)?
            .iter()
            .map(|b| b.element().n_nodes())
            .max()
            .unwrap_or(0);
        let bytes = n_q as f64 * (16.0 * (max_face_nodes as f64 + MAX_NODES as f64) + 48.0);
        if bytes > MAX_TRANSFER_BYTES {
            return Err(CouplingError::TooLarge {
                what: format!("the transfer tables of air face set {air_set:?} ({n_q} points)"),
                needed_gib: bytes / 1024f64.powi(3),
                limit_gib: MAX_TRANSFER_BYTES / 1024f64.powi(3),
            });
        }
        // air → structure: closest points, weights and gaps
        let s_mesh = face_set_mesh(structure, structure_set)?;
        let to_structure = Transfer::to_points(&s_mesh, &[structure_set], &air_pts.points)?;
        // the largest gap of `side`'s points, or the first beyond `ratio` × the local face size
        let check_gaps = |gaps: &[f64], pts: &FacePoints, side: &'static str| {
            let mut max_gap: f64 = 0.0;
            for (q, &g) in gaps.iter().enumerate() {
                let allowed = ratio * pts.sizes[q];
                if g.is_nan() || g > allowed {
                    let p = pts.points[q];
                    return Err(CouplingError::InterfaceGap {
                        structure_set: structure_set.into(),
                        air_set: air_set.into(),
                        side,
                        x: p[0],
                        y: p[1],
                        z: p[2],
                        gap: g,
                        allowed,
                        ratio,
                    });
                }
                max_gap = max_gap.max(g);
            }
            Ok(max_gap)
        };
        let max_gap_air = check_gaps(&to_structure.gaps, &air_pts, "air")?;
        // structure → air: every structure point must see the air surface too
        // (else the structure's volume velocity is not the air's)
        let a_mesh = face_set_mesh(air, air_set)?;
        let to_air = Transfer::to_points(&a_mesh, &[air_set], &st_pts.points)?;
        let max_gap = max_gap_air.max(check_gaps(&to_air.gaps, &st_pts, "structure")?);
        // flat tables
        let mut row_ptr = Vec::with_capacity(n_q + 1);
        row_ptr.push(0);
        let mut rows = Vec::new();
        for r in &to_structure.rows {
            rows.extend_from_slice(r);
            row_ptr.push(rows.len());
        }
        let mut load_ptr = Vec::with_capacity(n_q + 1);
        load_ptr.push(0);
        let mut loads = Vec::with_capacity(air_pts.shapes.len());
        let mut mass = vec![0.0; air.n_dofs()];
        for q in 0..n_q {
            for &(node, n) in &air_pts.shapes[air_pts.ptr[q]..air_pts.ptr[q + 1]] {
                let dof = air.dof(node, 0);
                loads.push((dof, n * air_pts.jxw[q]));
                mass[dof] += n * air_pts.jxw[q];
            }
            load_ptr.push(loads.len());
        }
        let air_mass: Vec<(usize, f64)> = mass
            .iter()
            .enumerate()
            .filter(|(_, &m)| m != 0.0)
            .map(|(i, &m)| (i, m))
            .collect();
        let air_area: f64 = air_pts.jxw.iter().sum();
        // structure-side volume-velocity functionals
        let nc = structure.components();
        let mut qv = vec![0.0; if nc == 3 { structure.n_dofs() } else { 0 }];
        let mut qs = vec![0.0; structure.n_nodes()];
        for q in 0..st_pts.points.len() {
            let n = st_pts.normals[q];
            let w = st_pts.jxw[q];
            for &(node, s) in &st_pts.shapes[st_pts.ptr[q]..st_pts.ptr[q + 1]] {
                qs[node] += s * w;
                if nc == 3 {
                    for d in 0..3 {
                        qv[structure.dof(node, d)] += s * w * n[d];
                    }
                }
            }
        }
        let sparse = |v: Vec<f64>| -> Vec<(usize, f64)> {
            v.into_iter()
                .enumerate()
                .filter(|(_, x)| *x != 0.0)
                .collect()
        };
        Ok(OneWayTransfer {
            structure_set: structure_set.into(),
            air_set: air_set.into(),
            density,
            n_structure_nodes: structure.n_nodes(),
            structure_components: nc,
            n_air_nodes: air.n_nodes(),
            n_air_dofs: air.n_dofs(),
            normals: air_pts.normals,
            air_jxw: air_pts.jxw,
            air_points: air_pts.points,
            row_ptr,
            rows,
            load_ptr,
            loads,
            air_mass,
            air_area,
            structure_q_vector: sparse(qv),
            structure_q_scalar: sparse(qs),
            structure_area: st_pts.jxw.iter().sum(),
            max_gap,
        })
    }

    /// The structure face set.
    pub fn structure_set(&self) -> &str {
        &self.structure_set
    }

    /// The air face set.
    pub fn air_set(&self) -> &str {
        &self.air_set
    }

    /// Area of the air face set, m².
    pub fn air_area(&self) -> f64 {
        self.air_area
    }

    /// Area of the structure face set, m².
    pub fn structure_area(&self) -> f64 {
        self.structure_area
    }

    /// Largest distance found between the two surfaces (both ways), m.
    pub fn max_gap(&self) -> f64 {
        self.max_gap
    }

    /// Number of air quadrature points carrying the transfer.
    pub fn n_points(&self) -> usize {
        self.normals.len()
    }

    /// Nodal velocity (3 per node) or nodal normal velocity of `motion` at
    /// angular frequency `omega`, checked against the structure space.
    fn velocity(&self, omega: f64, motion: SurfaceMotion<'_>) -> Result<Velocity, CouplingError> {
        let (what, data, scale, per) = match motion {
            SurfaceMotion::Displacement(u) => ("displacement", u, I * omega, 3),
            SurfaceMotion::Velocity(v) => ("velocity", v, c64::new(1.0, 0.0), 3),
            SurfaceMotion::NormalVelocity(v) => ("normal velocity", v, c64::new(1.0, 0.0), 1),
        };
        if per == 3 && self.structure_components != 3 {
            return Err(CouplingError::FieldLength {
                what: format!(
                    "components per node of the structure space for a nodal {what} \
                     (give SurfaceMotion::NormalVelocity instead)"
                ),
                expected: 3,
                got: self.structure_components,
            });
        }
        let expected = self.n_structure_nodes * if per == 3 { 3 } else { 1 };
        if data.len() != expected {
            return Err(CouplingError::FieldLength {
                what: format!(
                    "nodal {what} of structure face set {:?}",
                    self.structure_set
                ),
                expected,
                got: data.len(),
            });
        }
        if let Some(i) = data
            .iter()
            .position(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(CouplingError::OutOfRange {
                field: format!("nodal {what}[{i}]"),
                value: data[i].re,
                allowed: "finite complex values".into(),
            });
        }
        Ok(Velocity {
            data: data.to_vec(),
            scale,
            vector: per == 3,
        })
    }

    /// The volume velocity Q = ∫ v·n dS (m³/s, n out of the structure into the
    /// fluid) of `motion` on the structure's faces, and the air side's before
    /// the conservation correction.
    pub fn volume_velocities(
        &self,
        omega: f64,
        motion: SurfaceMotion<'_>,
    ) -> Result<(c64, c64), CouplingError> {
        let v = self.velocity(omega, motion)?;
        let g = self.raw_load(&v);
        let q_air = -g.iter().sum::<c64>();
        Ok((self.structure_q(&v), q_air))
    }

    fn structure_q(&self, v: &Velocity) -> c64 {
        let table = if v.vector {
            &self.structure_q_vector
        } else {
            &self.structure_q_scalar
        };
        table.iter().map(|&(i, c)| v.data[i] * c).sum::<c64>() * v.scale
    }

    /// g_i = ∫ N_i v_n dS before the correction (n out of the fluid).
    fn raw_load(&self, v: &Velocity) -> Vec<c64> {
        let mut g = vec![c64::new(0.0, 0.0); self.n_air_dofs];
        for (q, vn) in self.point_normal_velocities(v).into_iter().enumerate() {
            for &(dof, nw) in &self.loads[self.load_ptr[q]..self.load_ptr[q + 1]] {
                g[dof] += vn * nw;
            }
        }
        g
    }

    /// v_n (n out of the fluid) at every air quadrature point, before the
    /// correction.
    fn point_normal_velocities(&self, v: &Velocity) -> Vec<c64> {
        let nc = self.structure_components;
        let mut out = Vec::with_capacity(self.normals.len());
        for q in 0..self.normals.len() {
            let row = &self.rows[self.row_ptr[q]..self.row_ptr[q + 1]];
            let vn = if v.vector {
                let n = self.normals[q];
                let mut acc = c64::new(0.0, 0.0);
                for &(node, w) in row {
                    let b = node * nc;
                    acc += (v.data[b] * n[0] + v.data[b + 1] * n[1] + v.data[b + 2] * n[2]) * w;
                }
                acc
            } else {
                // the structure's outward normal is minus the air's
                -row.iter().map(|&(node, w)| v.data[node] * w).sum::<c64>()
            } * v.scale;
            out.push(vn);
        }
        out
    }

    /// The transferred normal velocity (n out of the fluid, after the
    /// conservation correction) at every air quadrature point: (point, |J| w,
    /// v_n), for measuring the transfer against a known field.
    pub fn air_normal_velocity(
        &self,
        omega: f64,
        motion: SurfaceMotion<'_>,
    ) -> Result<Vec<([f64; 3], f64, c64)>, CouplingError> {
        let v = self.velocity(omega, motion)?;
        let vn = self.point_normal_velocities(&v);
        let raw: c64 = vn.iter().zip(&self.air_jxw).map(|(x, &w)| *x * w).sum();
        let c = if self.air_area > 0.0 {
            (self.structure_q(&v) + raw) / self.air_area
        } else {
            c64::new(0.0, 0.0)
        };
        Ok(self
            .air_points
            .iter()
            .zip(&self.air_jxw)
            .zip(vn)
            .map(|((&p, &w), x)| (p, w, x - c))
            .collect())
    }

    /// The adjoint of the transfer: the nodal force (N, the structure space's DOFs, 3 per
    /// node) of the fluid pressure `pressure` (Pa, the air space's nodal DOFs first; further
    /// entries, e.g. infinite-element DOFs, are ignored) on the structure's face set,
    /// f = Gᵀ p, where g = G v is the air load [`OneWayTransfer::source`] builds from the
    /// nodal velocity v (closest-point interpolation, the air normal, the volume-velocity
    /// correction). So pᵀ g = fᵀ v exactly: the power the discrete air receives is the power
    /// the discrete structure gives (no second interpolation). With n out of the fluid,
    /// f_j = ∫ N_j p n dS = −∫ N_j p n_s dS (n_s out of the structure): the traction of the
    /// fluid on the wetted surface, `−Rᵀp` moved to the right-hand side in [`crate::strong`]'s
    /// notation.
    pub fn traction(&self, pressure: &[c64]) -> Result<Vec<c64>, CouplingError> {
        if self.structure_components != 3 {
            return Err(CouplingError::FieldLength {
                what: "components per node of the structure space for a traction".into(),
                expected: 3,
                got: self.structure_components,
            });
        }
        if pressure.len() < self.n_air_dofs {
            return Err(CouplingError::FieldLength {
                what: format!("nodal pressure of air face set {:?}", self.air_set),
                expected: self.n_air_dofs,
                got: pressure.len(),
            });
        }
        let zero = c64::new(0.0, 0.0);
        // the correction's adjoint: the mean pressure over the air set
        let mean = if self.air_area > 0.0 {
            self.air_mass
                .iter()
                .map(|&(i, m)| pressure[i] * m)
                .sum::<c64>()
                / self.air_area
        } else {
            zero
        };
        let mut f = vec![zero; self.n_structure_nodes * 3];
        for q in 0..self.normals.len() {
            let mut pq = zero;
            for &(dof, nw) in &self.loads[self.load_ptr[q]..self.load_ptr[q + 1]] {
                pq += (pressure[dof] - mean) * nw;
            }
            let n = self.normals[q];
            for &(node, w) in &self.rows[self.row_ptr[q]..self.row_ptr[q + 1]] {
                let b = node * 3;
                for d in 0..3 {
                    f[b + d] += pq * (w * n[d]);
                }
            }
        }
        for &(i, c) in &self.structure_q_vector {
            f[i] -= mean * c;
        }
        Ok(f)
    }

    /// The structure's DOFs (3 per node) the transfer reads: those of the structure nodes
    /// interpolated at the air quadrature points, sorted.
    pub fn structure_surface_dofs(&self) -> Vec<usize> {
        let mut nodes: Vec<usize> = self.rows.iter().map(|&(n, _)| n).collect();
        nodes.sort_unstable();
        nodes.dedup();
        let nc = self.structure_components;
        nodes
            .into_iter()
            .flat_map(|n| (0..nc).map(move |d| n * nc + d))
            .collect()
    }

    /// The acoustic source of `motion` at angular frequency `omega` (rad/s):
    /// the air nodal load with the volume velocity of the structure set.
    pub fn source(
        &self,
        omega: f64,
        motion: SurfaceMotion<'_>,
    ) -> Result<SurfaceVelocitySource, CouplingError> {
        check_range("omega", omega, 0.0, 1e8)?;
        let v = self.velocity(omega, motion)?;
        let vn = self.point_normal_velocities(&v);
        let mut g = vec![c64::new(0.0, 0.0); self.n_air_dofs];
        for (q, &x) in vn.iter().enumerate() {
            for &(dof, nw) in &self.loads[self.load_ptr[q]..self.load_ptr[q + 1]] {
                g[dof] += x * nw;
            }
        }
        let q_s = self.structure_q(&v);
        let defect = q_s + g.iter().sum::<c64>();
        let c = if self.air_area > 0.0 {
            defect / self.air_area
        } else {
            c64::new(0.0, 0.0)
        };
        for &(i, m) in &self.air_mass {
            g[i] -= c * m;
        }
        // the corrected v_n at the points: v_n − c (Σ_i N_i = 1)
        let (mut abs_q, mut energy) = (0.0, 0.0);
        for (x, &w) in vn.iter().zip(&self.air_jxw) {
            let y = *x - c;
            abs_q += y.norm() * w;
            energy += y.norm_sqr() * w;
        }
        let load: Vec<(usize, c64)> = g
            .into_iter()
            .enumerate()
            .filter(|(_, z)| z.re != 0.0 || z.im != 0.0)
            .collect();
        Ok(SurfaceVelocitySource {
            name: format!("{} → {}", self.structure_set, self.air_set),
            omega,
            density: self.density,
            n_air_nodes: self.n_air_nodes,
            load,
            volume_velocity: q_s,
            absolute_volume_velocity: abs_q,
            normal_velocity_energy: energy,
        })
    }
}

struct Velocity {
    data: Vec<c64>,
    scale: c64,
    vector: bool,
}

/// A transferred surface normal velocity on the air mesh, as an
/// [`AcousticSource`]: f_i = −iωρ ∫ N_i v_n dS at the frequency it was built
/// for.
#[derive(Debug, Clone)]
pub struct SurfaceVelocitySource {
    name: String,
    omega: f64,
    density: f64,
    n_air_nodes: usize,
    /// (air DOF, ∫ N_i v_n dS), m³/s.
    load: Vec<(usize, c64)>,
    volume_velocity: c64,
    absolute_volume_velocity: f64,
    normal_velocity_energy: f64,
}

impl SurfaceVelocitySource {
    /// The angular frequency it was built for, rad/s.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Volume velocity of the structure set, m³/s (n into the fluid); the air
    /// side's −Σ_i ∫ N_i v_n dS equals it to round-off.
    pub fn volume_velocity(&self) -> c64 {
        self.volume_velocity
    }

    /// Volume velocity carried by the air-side load, −Σ_i ∫ N_i v_n dS, m³/s.
    pub fn air_volume_velocity(&self) -> c64 {
        -self.load.iter().map(|(_, g)| *g).sum::<c64>()
    }

    /// The air nodal load (DOF, ∫ N_i v_n dS), m³/s.
    pub fn load(&self) -> &[(usize, c64)] {
        &self.load
    }

    /// ∫ |v_n| dS of the transferred (corrected) normal velocity over the air
    /// set, m³/s: the flux that does not cancel, the scale of the volume
    /// velocity's round-off on a closed body whose net Q is small.
    pub fn absolute_volume_velocity(&self) -> f64 {
        self.absolute_volume_velocity
    }

    /// ∫ |v_n|² dS of the transferred (corrected) normal velocity over the
    /// air set, m⁴/s².
    pub fn normal_velocity_energy(&self) -> f64 {
        self.normal_velocity_energy
    }
}

impl AcousticSource for SurfaceVelocitySource {
    fn add_to_rhs(&self, omega: f64, space: &FeSpace, rhs: &mut [c64]) -> Result<(), SourceError> {
        if (omega - self.omega).abs() > 1e-12 * self.omega.abs().max(1.0) {
            return Err(SourceError::OutOfRange {
                field: format!("angular frequency of source {:?}", self.name),
                value: omega,
                allowed: format!("{} rad/s, the frequency it was built for", self.omega),
            });
        }
        if space.n_nodes() != self.n_air_nodes {
            return Err(SourceError::SizeMismatch {
                what: format!("air space nodes of source {:?}", self.name),
                expected: self.n_air_nodes,
                got: space.n_nodes(),
            });
        }
        if let Some(&(last, _)) = self.load.last() {
            if last >= rhs.len() {
                return Err(SourceError::SizeMismatch {
                    what: format!("right-hand side of source {:?}", self.name),
                    expected: last + 1,
                    got: rhs.len(),
                });
            }
        }
        let f = -I * omega * self.density;
        for &(i, g) in &self.load {
            rhs[i] += f * g;
        }
        Ok(())
    }

    fn name(&self) -> String {
        format!("transferred surface velocity {}", self.name)
    }
}
