//! Small acoustic domains around a source region (an octant ball, a thin disk slab) with
//! infinite elements, and a solver that factorises once per frequency and solves many
//! right-hand sides: the verification cases' (and tests') stand-in for the FE chain.

use railnoise_core::{c64, Air};
use railnoise_fem::{AcousticSource, LinearSolver, Par, SparseLu, SparseMatrix};
use railnoise_helmholtz::infinite::Envelope;
use railnoise_helmholtz::model::{
    fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec, Solution,
};
use railnoise_mesh::generate::{box_mesh, Axis};
use railnoise_mesh::{boundary_faces, CellType, Mesh};

use crate::error::LighthillError;

/// Points on [0, r] (or [−r, r] when `symmetric`): spacing `h0` up to `a`, then growing by
/// `ratio` per cell up to `h_max`, the last cells stretched to end exactly at r.
pub fn graded_points(r: f64, a: f64, h0: f64, ratio: f64, h_max: f64, symmetric: bool) -> Vec<f64> {
    let mut p = vec![0.0];
    let mut h = h0;
    while *p.last().unwrap_or(&0.0) < r - 1e-9 * r {
        let x = *p.last().unwrap_or(&0.0);
        if x >= a - 1e-12 {
            h = (h * ratio).min(h_max);
        }
        p.push(x + h);
    }
    // stretch to end at r
    let last = *p.last().unwrap_or(&r);
    for v in p.iter_mut() {
        *v *= r / last;
    }
    if symmetric {
        let mut s: Vec<f64> = p.iter().rev().map(|v| -v).collect();
        s.extend_from_slice(&p[1..]);
        s
    } else {
        p
    }
}

/// Blend a point of the square/cube of half-width 1 (max-norm s) towards the ball:
/// x ↦ x((1 − s) + s·s/|x|), which maps the max-norm sphere s = 1 onto |x| = 1 and keeps
/// the centre Cartesian; monotone along every ray.
fn to_ball(p: &[f64]) -> Vec<f64> {
    let s = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let r = p.iter().map(|v| v * v).sum::<f64>().sqrt();
    if r == 0.0 {
        return p.to_vec();
    }
    let f = (1.0 - s) + s * s / r;
    p.iter().map(|v| v * f).collect()
}

/// The octant x, y, z ≥ 0 of the ball |x| ≤ `radius` (Q2 hex27), graded from the centre;
/// face sets `outer` (the sphere) and the symmetry planes `x_min`, `y_min`, `z_min`.
pub fn ball_octant(radius: f64, points: &[f64]) -> Result<Mesh, LighthillError> {
    let ax = Axis::from_points(points.iter().map(|v| v / radius).collect())?;
    let mut m = box_mesh(&ax, &ax, &ax, CellType::Hex27, "air")?;
    m.map_nodes(|p| {
        let q = to_ball(&p);
        [q[0] * radius, q[1] * radius, q[2] * radius]
    });
    let faces = boundary_faces(&m);
    let tol = 1e-9 * radius;
    m.add_boundary_face_set("outer", &faces, |p| {
        ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - radius).abs() <= tol
    })?;
    Ok(m)
}

/// A disk y² + z² ≤ `radius`² (graded `points` per axis in [−R, R]) extruded over
/// 0 ≤ x ≤ `thickness` (one Q2 layer): a 2-D acoustic domain in the y–z plane; face set
/// `outer` (the cylinder) and the rigid faces `x_min`, `x_max`.
pub fn disk_slab(radius: f64, points: &[f64], thickness: f64) -> Result<Mesh, LighthillError> {
    let ay = Axis::from_points(points.iter().map(|v| v / radius).collect())?;
    let ax = Axis::uniform(0.0, thickness, 1)?;
    let mut m = box_mesh(&ax, &ay, &ay, CellType::Hex27, "air")?;
    m.map_nodes(|p| {
        let q = to_ball(&p[1..]);
        [p[0], q[0] * radius, q[1] * radius]
    });
    let faces = boundary_faces(&m);
    let tol = 1e-9 * radius;
    m.add_boundary_face_set("outer", &faces, |p| {
        ((p[1] * p[1] + p[2] * p[2]).sqrt() - radius).abs() <= tol
    })?;
    Ok(m)
}

/// An acoustic model with an LU that is factorised once per frequency and then solves any
/// number of right-hand sides.
pub struct AcousticDomain {
    model: AcousticModel,
    solver: SparseLu<c64>,
    matrix: SparseMatrix<c64>,
    factorised_hz: Option<f64>,
    /// Factorisations done.
    pub factorisations: usize,
}

impl AcousticDomain {
    /// The model of `mesh` in `air` with infinite elements of `ie_order` on face set `outer`.
    pub fn new(
        mesh: &Mesh,
        air: Air,
        envelope: Envelope,
        ie_order: usize,
    ) -> Result<AcousticDomain, LighthillError> {
        let space = fe_space_from_mesh(mesh)?;
        let spec = ModelSpec {
            air,
            absorption_np_per_m: 0.0,
            admittance: vec![],
            infinite: Some(InfiniteBoundary {
                face_set: "outer".into(),
                envelope,
                order: ie_order,
            }),
        };
        let model = AcousticModel::new(space, spec)?;
        let solver = model.analysed_solver(Par::rayon(0))?;
        let matrix = SparseMatrix::<c64>::zeros(model.pattern().clone());
        Ok(AcousticDomain {
            model,
            solver,
            matrix,
            factorised_hz: None,
            factorisations: 0,
        })
    }

    /// The model.
    pub fn model(&self) -> &AcousticModel {
        &self.model
    }

    /// Factorise the operator at `frequency_hz` (nothing if it already is).
    pub fn factorise(&mut self, frequency_hz: f64) -> Result<(), LighthillError> {
        if self.factorised_hz == Some(frequency_hz) {
            return Ok(());
        }
        let h = self.model.harmonic(frequency_hz)?;
        self.model.fill_system(&h, &mut self.matrix)?;
        self.solver.factorise(&self.matrix)?;
        self.factorised_hz = Some(frequency_hz);
        self.factorisations += 1;
        Ok(())
    }

    /// Solve for `source` evaluated at angular frequency `omega`, with the operator of the
    /// frequency last factorised (`factorise` first).
    pub fn solve(
        &mut self,
        omega: f64,
        source: &dyn AcousticSource,
    ) -> Result<Solution, LighthillError> {
        let f = self
            .factorised_hz
            .ok_or_else(|| LighthillError::Inconsistent {
                field: "acoustic domain".into(),
                message: "solve before factorise".into(),
            })?;
        let mut rhs = vec![c64::new(0.0, 0.0); self.model.n_dofs()];
        source.add_to_rhs(omega, self.model.space(), &mut rhs)?;
        self.solver.solve_in_place(&mut rhs)?;
        Ok(Solution {
            p: rhs,
            medium: self.model.harmonic(f)?,
            solve_s: 0.0,
        })
    }

    /// The field of `sol` at the points `x`.
    pub fn evaluate(&self, sol: &Solution, x: &[[f64; 3]]) -> Result<Vec<c64>, LighthillError> {
        x.iter()
            .map(|p| self.model.evaluate(sol, *p).map_err(LighthillError::from))
            .collect()
    }
}
