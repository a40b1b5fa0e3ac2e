//! Sources of the acoustic system, as fem [`AcousticSource`]s: a vibrating
//! surface (prescribed normal velocity, the seed's eq. 4), point monopoles
//! and point dipoles.
//!
//! With the weak form ∫(∇N_i·∇p − k²N_i p) dV − ∮ N_i ∂p/∂n dS = ⟨f, N_i⟩
//! of ∇²p + k²p = −iωρq + ∇·**f**:
//!
//! * normal velocity v_n on a face set (n out of the fluid): ∂p/∂n = −iωρ v_n,
//!   so f_i = −iωρ ∮ v_n N_i dS;
//! * monopole of volume velocity Q (m³/s) at x_s: f_i = iωρ Q N_i(x_s), whose
//!   free field is p = iωρQ e^{−ikR}/(4πR);
//! * dipole of point force **F** (N) at x_s: f_i = **F**·∇N_i(x_s), whose free
//!   field is p = −**F**·∇G = (1 + ikR) e^{−ikR}/(4πR²) **F**·**R̂**.

use railnoise_core::c64;
use railnoise_fem::{
    add_face_vector, AcousticSource, CellType, Face, FaceLoad, FaceValues, FeSpace, FemError,
    Jacobian, QuadratureRule, SourceError,
};

use crate::error::HelmholtzError;
use crate::locate::PointLocator;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// Normal velocity `v_n(x, n)` (m/s, along the unit normal n out of the
/// fluid) on the faces of `face_set`.
pub struct NormalVelocity<F> {
    /// Face set of the vibrating surface.
    pub face_set: String,
    /// Fluid density ρ, kg/m³.
    pub density: f64,
    /// v_n at a point with its unit normal.
    pub velocity: F,
}

/// The integrand of [`NormalVelocity`] on one face: f_i = factor ∮ v_n N_i dS with
/// factor = −iωρ.
struct NormalVelocityLoad<'a, F> {
    factor: c64,
    velocity: &'a F,
}

impl<F: Fn([f64; 3], [f64; 3]) -> c64 + Send + Sync> FaceLoad<c64> for NormalVelocityLoad<'_, F> {
    fn quadrature(&self, element: CellType) -> Result<QuadratureRule, FemError> {
        QuadratureRule::for_element(element, 3)
    }
    fn vector(&self, face: &Face<'_>, fv: &FaceValues, fe: &mut [c64]) -> Result<(), FemError> {
        for q in 0..fv.n_points() {
            let v = self.factor * (self.velocity)(fv.point(q), fv.normal(q)) * fv.jxw(q);
            for (a, out) in fe.iter_mut().enumerate().take(face.nodes.len()) {
                *out += v * fv.shape(q, a);
            }
        }
        Ok(())
    }
}

impl<F: Fn([f64; 3], [f64; 3]) -> c64 + Send + Sync> AcousticSource for NormalVelocity<F> {
    fn add_to_rhs(&self, omega: f64, space: &FeSpace, rhs: &mut [c64]) -> Result<(), SourceError> {
        let load = NormalVelocityLoad {
            factor: -I * omega * self.density,
            velocity: &self.velocity,
        };
        Ok(add_face_vector(space, &self.face_set, &load, rhs)?)
    }
    fn name(&self) -> String {
        format!("normal velocity on {}", self.face_set)
    }
}

/// Add `values` at `dofs` of `rhs`; a right-hand side too short for the located point's DOFs
/// (another space than the one the source was located in) is an error, not a panic.
fn add_at(
    rhs: &mut [c64],
    dofs: &[usize],
    values: impl Iterator<Item = c64>,
    name: &str,
) -> Result<(), SourceError> {
    let len = rhs.len();
    for (&d, v) in dofs.iter().zip(values) {
        *rhs.get_mut(d).ok_or_else(|| SourceError::SizeMismatch {
            what: format!("right-hand side of the {name} (its DOF {d})"),
            expected: d + 1,
            got: len,
        })? += v;
    }
    Ok(())
}

/// Shape values and physical gradients of a located point.
#[derive(Debug, Clone)]
struct LocatedPoint {
    dofs: Vec<usize>,
    values: Vec<f64>,
    grads: Vec<[f64; 3]>,
}

fn locate_point(space: &FeSpace, x: [f64; 3]) -> Result<LocatedPoint, HelmholtzError> {
    let loc = PointLocator::new(space)?;
    let ((b, e), xi) = loc.locate(space, x).ok_or(HelmholtzError::PointOutside {
        x: x[0],
        y: x[1],
        z: x[2],
    })?;
    let blk = &space.blocks()[b];
    let et = blk.element();
    let nn = et.n_nodes();
    let nodes = blk.nodes(e);
    let mut n = vec![0.0; nn];
    let mut dn = vec![[0.0; 3]; nn];
    et.shape_values(xi, &mut n);
    et.shape_gradients(xi, &mut dn);
    let mut xs = vec![[0.0; 3]; nn];
    space.gather_coords(nodes, &mut xs);
    let jac = Jacobian::from_gradients(3, &xs, &dn);
    let grads = dn
        .iter()
        .map(|g| std::array::from_fn(|d| (0..3).map(|b| jac.inverse[b][d] * g[b]).sum()))
        .collect();
    Ok(LocatedPoint {
        dofs: nodes.iter().map(|&i| space.dof(i, 0)).collect(),
        values: n,
        grads,
    })
}

/// A point monopole of volume velocity `Q` at a point of the FE mesh.
#[derive(Debug, Clone)]
pub struct PointMonopole {
    /// Position, m.
    pub position: [f64; 3],
    /// Volume velocity Q, m³/s.
    pub volume_velocity: c64,
    /// Fluid density ρ, kg/m³.
    pub density: f64,
    at: LocatedPoint,
}

impl PointMonopole {
    /// Locate `position` in `space` once; an error if it lies outside the mesh.
    pub fn new(
        space: &FeSpace,
        position: [f64; 3],
        volume_velocity: c64,
        density: f64,
    ) -> Result<Self, HelmholtzError> {
        Ok(PointMonopole {
            at: locate_point(space, position)?,
            position,
            volume_velocity,
            density,
        })
    }
}

impl AcousticSource for PointMonopole {
    fn add_to_rhs(&self, omega: f64, _space: &FeSpace, rhs: &mut [c64]) -> Result<(), SourceError> {
        let s = I * omega * self.density * self.volume_velocity;
        let values = self.at.values.iter().map(|&v| s * v);
        add_at(rhs, &self.at.dofs, values, "point monopole")
    }
    fn name(&self) -> String {
        "point monopole".into()
    }
}

/// A point dipole: a point force **F** on the fluid at a point of the FE mesh.
#[derive(Debug, Clone)]
pub struct PointDipole {
    /// Position, m.
    pub position: [f64; 3],
    /// Force amplitude **F**, N.
    pub force: [c64; 3],
    at: LocatedPoint,
}

impl PointDipole {
    /// Locate `position` in `space` once; an error if it lies outside the mesh.
    pub fn new(
        space: &FeSpace,
        position: [f64; 3],
        force: [c64; 3],
    ) -> Result<Self, HelmholtzError> {
        Ok(PointDipole {
            at: locate_point(space, position)?,
            position,
            force,
        })
    }
}

impl AcousticSource for PointDipole {
    fn add_to_rhs(
        &self,
        _omega: f64,
        _space: &FeSpace,
        rhs: &mut [c64],
    ) -> Result<(), SourceError> {
        let f = self.force;
        let values = self
            .at
            .grads
            .iter()
            .map(|g| f[0] * g[0] + f[1] * g[1] + f[2] * g[2]);
        add_at(rhs, &self.at.dofs, values, "point dipole")
    }
    fn name(&self) -> String {
        "point dipole".into()
    }
}
