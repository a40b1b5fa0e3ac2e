//! Structure → air, one way: the FE structure's nodal surface motion on a radiating face set
//! becomes a normal-velocity source on the air's face set of the same surface. The meshes do
//! not conform (the air is a coarse Gmsh mesh, the structure its own), so every P2 node of
//! the air face set takes the velocity *vector* of the closest point of the structure surface
//! (`railnoise_mesh::Transfer`, built once per level), and the source integrates
//! v_n = v·n with the air face's own normal (n out of the air), so a rigid motion gives the
//! exact volume velocity of the air's faceted surface. Nothing is enforced; the transfer is
//! measured per component and band: ∮|v_n|² dS on the air side
//! ([`SurfaceVelocity::normal_velocity_energy`]) against the structure's own over the same
//! stretch of track ([`structure_normal_velocity_energy`]).
//!
//! Replaced by `railnoise-coupling`'s conservative transfer once that lands (one function,
//! [`SurfaceMap::new`]).

use railnoise_core::c64;
use railnoise_fem::{
    add_face_vector, AcousticSource, CellType, Face, FaceLoad, FaceValues, FeSpace, FemError,
    QuadratureRule, SourceError, MAX_NODES,
};
use railnoise_mesh::{CellBlock, Mesh, Transfer};
use railnoise_structure::SeedStructure;

use super::FeChainError;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// A structure's radiating face sets as a surface mesh on all the nodes of its FE space.
pub fn structure_surface(space: &FeSpace, sets: &[&str]) -> Result<Mesh, FeChainError> {
    let mut m = Mesh::new();
    m.nodes = space.nodes().to_vec();
    for set in sets {
        let mut blocks = Vec::new();
        for fb in space.face_set(set)? {
            let ct = fb.element();
            if ct.dim() != 2 {
                continue;
            }
            let conn: Vec<usize> = (0..fb.len())
                .flat_map(|k| fb.nodes(k).iter().copied())
                .collect();
            blocks.push(CellBlock::new(ct, conn));
        }
        m.add_face_set(set, blocks)?;
    }
    Ok(m)
}

/// The closest-point map from a structure's face sets to one air face set.
pub struct SurfaceMap {
    /// The air face set.
    pub air_set: String,
    /// Air FE-space nodes on the set.
    pub air_nodes: Vec<usize>,
    /// One row per entry of `air_nodes`: (structure node, weight).
    pub transfer: Transfer,
    /// Largest distance from an air node to the structure surface, m.
    pub max_gap: f64,
}

impl SurfaceMap {
    /// The map from `structure`'s face sets `sets` to the air set `air_set` of `air`.
    pub fn new(
        structure: &SeedStructure,
        sets: &[&str],
        air: &FeSpace,
        air_set: &str,
    ) -> Result<Self, FeChainError> {
        let source = structure_surface(&structure.model.space, sets)?;
        Self::from_surface(&source, sets, air, air_set)
    }

    /// The map from the face sets `sets` of the surface mesh `source` to the air set
    /// `air_set` of `air`; [`Self::source`] then takes a displacement vector on `source`'s
    /// nodes (3 per node).
    pub fn from_surface(
        source: &Mesh,
        sets: &[&str],
        air: &FeSpace,
        air_set: &str,
    ) -> Result<Self, FeChainError> {
        let mut on = vec![false; air.n_nodes()];
        for fb in air.face_set(air_set)? {
            for f in 0..fb.len() {
                for &n in fb.nodes(f) {
                    on[n] = true;
                }
            }
        }
        let air_nodes: Vec<usize> = (0..on.len()).filter(|&i| on[i]).collect();
        let pts: Vec<[f64; 3]> = air_nodes.iter().map(|&i| air.nodes()[i]).collect();
        let transfer = Transfer::to_points(source, sets, &pts)?;
        let max_gap = transfer.gaps.iter().copied().fold(0.0, f64::max);
        Ok(SurfaceMap {
            air_set: air_set.into(),
            air_nodes,
            transfer,
            max_gap,
        })
    }

    /// The source of the full structural displacement `full` (3 per node, m) at angular
    /// frequency `omega`: v = iωu at the air nodes.
    pub fn source(
        &self,
        full: &[c64],
        omega: f64,
        density: f64,
        n_air_nodes: usize,
    ) -> SurfaceVelocity {
        let mut velocity = vec![[c64::new(0.0, 0.0); 3]; n_air_nodes];
        for (row, &n) in self.transfer.rows.iter().zip(&self.air_nodes) {
            let mut v = [c64::new(0.0, 0.0); 3];
            for &(s, w) in row {
                for d in 0..3 {
                    if let Some(u) = full.get(3 * s + d) {
                        v[d] += *u * w;
                    }
                }
            }
            if let Some(out) = velocity.get_mut(n) {
                *out = v.map(|x| I * omega * x);
            }
        }
        SurfaceVelocity {
            face_set: self.air_set.clone(),
            density,
            velocity,
        }
    }
}

/// Nodal velocity vectors (m/s, complex) on an air face set; the source integrates
/// f_i = −iωρ ∮ N_i v·n dS with n out of the air.
pub struct SurfaceVelocity {
    /// The air face set.
    pub face_set: String,
    /// Air density, kg/m³.
    pub density: f64,
    /// Velocity per air FE-space node (zero off the set).
    pub velocity: Vec<[c64; 3]>,
}

impl SurfaceVelocity {
    fn for_each_point(
        &self,
        space: &FeSpace,
        mut visit: impl FnMut(&[usize], &FaceValues, usize, c64),
    ) -> Result<(), FemError> {
        for fb in space.face_set(&self.face_set)? {
            let et = fb.element();
            let nn = et.n_nodes();
            let mut fv = FaceValues::new(et, QuadratureRule::for_element(et, 4)?)?;
            let mut xs = [[0.0; 3]; MAX_NODES];
            for f in 0..fb.len() {
                let nodes = fb.nodes(f);
                space.gather_coords(nodes, &mut xs[..nn]);
                fv.reinit(f, &xs[..nn])?;
                for q in 0..fv.n_points() {
                    visit(
                        nodes,
                        &fv,
                        q,
                        normal_velocity_at(&self.velocity, nodes, &fv, q),
                    );
                }
            }
        }
        Ok(())
    }

    /// Volume velocity ∮ v·n dS (n out of the air), m³/s.
    pub fn volume_velocity(&self, space: &FeSpace) -> Result<c64, FemError> {
        let mut q = c64::new(0.0, 0.0);
        self.for_each_point(space, |_, fv, k, vn| q += vn * fv.jxw(k))?;
        Ok(q)
    }

    /// ∮ |v_n|² dS over the set, m⁴/s².
    pub fn normal_velocity_energy(&self, space: &FeSpace) -> Result<f64, FemError> {
        let mut e = 0.0;
        self.for_each_point(space, |_, fv, k, vn| e += vn.norm_sqr() * fv.jxw(k))?;
        Ok(e)
    }

    /// Surface mean square normal velocity ⟨|v_n|²⟩ over the set, (m/s)².
    pub fn mean_square(&self, space: &FeSpace) -> Result<f64, FemError> {
        let (mut e, mut a) = (0.0, 0.0);
        self.for_each_point(space, |_, fv, k, vn| {
            e += vn.norm_sqr() * fv.jxw(k);
            a += fv.jxw(k);
        })?;
        Ok(if a > 0.0 { e / a } else { 0.0 })
    }
}

/// v·n at quadrature point `q` of a face, interpolated from the nodal velocities (zero
/// for a node without one).
fn normal_velocity_at(velocity: &[[c64; 3]], nodes: &[usize], fv: &FaceValues, q: usize) -> c64 {
    let n = fv.normal(q);
    let mut vn = c64::new(0.0, 0.0);
    for (a, &node) in nodes.iter().enumerate() {
        let v = velocity.get(node).copied().unwrap_or_default();
        vn += (v[0] * n[0] + v[1] * n[1] + v[2] * n[2]) * fv.shape(q, a);
    }
    vn
}

/// The integrand of [`SurfaceVelocity`] on one face: f_i = −iωρ ∮ N_i v·n dS.
struct SurfaceVelocityLoad<'a> {
    factor: c64,
    velocity: &'a [[c64; 3]],
}

impl FaceLoad<c64> for SurfaceVelocityLoad<'_> {
    fn quadrature(&self, element: CellType) -> Result<QuadratureRule, FemError> {
        QuadratureRule::for_element(element, 4)
    }
    fn vector(&self, face: &Face<'_>, fv: &FaceValues, fe: &mut [c64]) -> Result<(), FemError> {
        for q in 0..fv.n_points() {
            let v = self.factor * normal_velocity_at(self.velocity, face.nodes, fv, q) * fv.jxw(q);
            for (a, out) in fe.iter_mut().enumerate().take(face.nodes.len()) {
                *out += v * fv.shape(q, a);
            }
        }
        Ok(())
    }
}

impl AcousticSource for SurfaceVelocity {
    fn add_to_rhs(&self, omega: f64, space: &FeSpace, rhs: &mut [c64]) -> Result<(), SourceError> {
        let load = SurfaceVelocityLoad {
            factor: -I * omega * self.density,
            velocity: &self.velocity,
        };
        Ok(add_face_vector(space, &self.face_set, &load, rhs)?)
    }

    fn name(&self) -> String {
        format!("surface velocity on {}", self.face_set)
    }
}

/// The structure's own ∫ |v_n|² dS over the faces of `set` whose centroid lies within
/// |x| ≤ `half_length`, m⁴/s² (the air side's [`SurfaceVelocity::normal_velocity_energy`]
/// should match it: wheel and rail are closed bodies, so their net volume velocity nearly
/// cancels and is no measure of the transfer).
pub fn structure_normal_velocity_energy(
    s: &SeedStructure,
    set: &str,
    frequency_hz: f64,
    full: &[c64],
    half_length: f64,
) -> Result<f64, FeChainError> {
    Ok(s.face_normal_velocities(set, frequency_hz, full)?
        .iter()
        .filter(|f| f.centroid[0].abs() <= half_length)
        .map(|f| f.normal_velocity.norm_sqr() * f.area)
        .sum())
}
