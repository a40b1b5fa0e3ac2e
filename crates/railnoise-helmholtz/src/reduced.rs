//! Reduced acoustic FE models on a plane mesh: the 2.5D cross-section of a
//! body invariant along x, and the axisymmetric meridian of a body of
//! revolution.
//!
//! The plane mesh is a 2-D railnoise mesh (tri6, nodes (a, b, 0)):
//!
//! * [`Reduction::TwoHalfD`]: (a, b) = (y, z). A field p(x, y, z) =
//!   (1/2π)∫ p̂(κ, y, z) e^{−iκx} dκ has per axial wavenumber κ
//!   (∇²_yz + k_eff²) p̂ = source, k_eff² = k² − κ²; weak form
//!   ∫(∇N_i·∇p̂ − k_eff² N_i p̂) dA = sources; system K + ik_eff C − k_eff² M.
//! * [`Reduction::Axisymmetric`]: (a, b) = (r, z), the axis r = 0 along z.
//!   A field p = Σ_n p_n(r, z) cos nφ (or sin nφ) has per order n, with the
//!   3-D weak form integrated over φ,
//!   ∫(∂_r N_i ∂_r p_n + ∂_z N_i ∂_z p_n + n²/r² N_i p_n − k² N_i p_n) r dA
//!   = −iωρ∮ N_i v_n r dl; system K + n²K_n + ikC − k²M. For n ≥ 1 the field
//!   vanishes on the axis (p_n ~ rⁿ): the axis nodes are constrained to zero
//!   (their radial IE DOFs too); for n = 0 the axis is natural.
//!
//! K, K_n, C and M are assembled once per mesh on one pattern; per (k, n) only
//! the values are combined, so one symbolic LU serves every κ, n and band.

use std::time::Instant;

use railnoise_core::{c64, Air};
use railnoise_fem::{
    Assembler, Cell, CellKernel, CellType, Constraints, FeSpace, FeValues, FemError, Laplace,
    LinearSolver, Mass, Par, QuadratureRule, SolverBackend, SparseLu, SparseMatrix,
};
use railnoise_mesh::profile::{triangulate, TriangulateOptions};
use railnoise_mesh::{Mesh, PointLocator as MeshLocator};
use rayon::prelude::*;

use crate::error::{check_positive, HelmholtzError};
use crate::plane_infinite::{PlaneElementMatrices, PlaneInfiniteElements, PlaneMeasure};

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// Which reduction of the 3-D problem the plane mesh carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Reduction {
    /// Cross-section (y, z) of an x-invariant body, one problem per axial wavenumber.
    TwoHalfD,
    /// Meridian (r, z) of a body of revolution about z, one problem per circumferential order.
    Axisymmetric,
}

/// Infinite elements on a face set of the plane mesh, rays from `pole`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneInfiniteBoundary {
    /// Face set (line faces) of the envelope.
    pub face_set: String,
    /// Pole of the rays in plane coordinates (on the axis for the axisymmetric case).
    pub pole: [f64; 2],
    /// Radial order 1..=10.
    pub order: usize,
}

/// Medium, reduction and envelope of a reduced model.
#[derive(Debug, Clone)]
pub struct ReducedSpec {
    /// The air.
    pub air: Air,
    /// The reduction.
    pub reduction: Reduction,
    /// Infinite elements closing the domain.
    pub infinite: PlaneInfiniteBoundary,
}

/// ∫ c(r) ∇N_i·∇N_j r dA, ∫ N_i N_j r dA or ∫ N_i N_j / r dA on a meridian.
struct Axisymmetric {
    which: AxiTerm,
}

#[derive(Clone, Copy)]
enum AxiTerm {
    Stiffness,
    Mass,
    Order,
}

impl CellKernel<f64> for Axisymmetric {
    fn quadrature(&self, element: CellType) -> Result<QuadratureRule, FemError> {
        // one degree more for r; the 1/r term is not polynomial near the axis
        QuadratureRule::for_element(
            element,
            if matches!(self.which, AxiTerm::Order) {
                4
            } else {
                2
            },
        )
    }
    fn matrix(&self, _cell: &Cell<'_>, fv: &FeValues, ke: &mut [f64]) -> Result<(), FemError> {
        let nn = fv.n_nodes();
        for q in 0..fv.n_points() {
            let r = fv.point(q)[0];
            let w = fv.jxw(q);
            let n = fv.shapes(q);
            let g = fv.grads(q);
            for j in 0..nn {
                for i in 0..nn {
                    let v = match self.which {
                        AxiTerm::Stiffness => (g[i][0] * g[j][0] + g[i][1] * g[j][1]) * r,
                        AxiTerm::Mass => n[i] * n[j] * r,
                        AxiTerm::Order => n[i] * n[j] / r,
                    };
                    ke[i + j * nn] += v * w;
                }
            }
        }
        Ok(())
    }
}

/// An assembled reduced model.
pub struct ReducedModel {
    mesh: Mesh,
    space: FeSpace,
    spec: ReducedSpec,
    locator: MeshLocator,
    ie: PlaneInfiniteElements,
    k: SparseMatrix<f64>,
    kn: SparseMatrix<f64>,
    c: SparseMatrix<f64>,
    m: SparseMatrix<f64>,
    axis_dofs: Vec<usize>,
    /// Seconds spent assembling.
    pub assemble_s: f64,
}

impl ReducedModel {
    /// Assemble the model on the plane mesh `mesh` (2-D cells in the xy plane).
    pub fn new(mesh: Mesh, spec: ReducedSpec) -> Result<Self, HelmholtzError> {
        let t0 = Instant::now();
        spec.air.validate()?;
        let space = FeSpace::from_mesh(&mesh, 1)?;
        if space.dim() != 2 {
            return Err(HelmholtzError::OutOfRange {
                field: "dimension of the reduced model's mesh".into(),
                value: space.dim() as f64,
                allowed: "2 (a plane mesh)".into(),
            });
        }
        let measure = match spec.reduction {
            Reduction::TwoHalfD => PlaneMeasure::Area,
            Reduction::Axisymmetric => PlaneMeasure::Axisymmetric,
        };
        let b = &spec.infinite;
        let blocks = space.face_set(&b.face_set)?;
        if blocks.len() != 1 {
            return Err(HelmholtzError::OutOfRange {
                field: format!(
                    "element types in infinite-element face set {:?}",
                    b.face_set
                ),
                value: blocks.len() as f64,
                allowed: "exactly 1".into(),
            });
        }
        let fb = blocks[0];
        let conn: Vec<usize> = (0..fb.len())
            .flat_map(|f| fb.nodes(f).iter().copied())
            .collect();
        let node_dof: Vec<usize> = (0..space.n_nodes()).map(|i| space.dof(i, 0)).collect();
        let ie = PlaneInfiniteElements::new(
            b.pole,
            b.order,
            measure,
            fb.element(),
            &conn,
            space.nodes(),
            &node_dof,
            space.n_dofs(),
        )?;
        let ie_lists: Vec<Vec<usize>> = (0..ie.len())
            .map(|e| {
                let mut d = Vec::new();
                ie.element_dofs(e, &mut d);
                d
            })
            .collect();
        let asm = Assembler::build(
            &space,
            ie.n_extra_dofs(),
            &ie_lists,
            None::<&Constraints<f64>>,
        )?;
        let (mut k, mut kn, mut m) = match spec.reduction {
            Reduction::TwoHalfD => (
                asm.matrix(&space, &Laplace { coefficient: 1.0 })?,
                asm.zero_matrix::<f64>(),
                asm.matrix(&space, &Mass { coefficient: 1.0 })?,
            ),
            Reduction::Axisymmetric => (
                asm.matrix(
                    &space,
                    &Axisymmetric {
                        which: AxiTerm::Stiffness,
                    },
                )?,
                asm.matrix(
                    &space,
                    &Axisymmetric {
                        which: AxiTerm::Order,
                    },
                )?,
                asm.matrix(
                    &space,
                    &Axisymmetric {
                        which: AxiTerm::Mass,
                    },
                )?,
            ),
        };
        let mut c = asm.zero_matrix::<f64>();
        let mats: Vec<PlaneElementMatrices> = (0..ie.len())
            .into_par_iter()
            .map(|e| ie.element_matrices(e))
            .collect::<Result<_, _>>()?;
        let mats = &mats;
        for (which, target) in [(0u8, &mut k), (1, &mut kn), (2, &mut c), (3, &mut m)] {
            asm.add_dof_elements(
                &ie_lists,
                |e: usize, ke: &mut [f64]| -> Result<(), FemError> {
                    let em = &mats[e];
                    let src = match which {
                        0 => &em.k,
                        1 => &em.kn,
                        2 => &em.c,
                        _ => &em.m,
                    };
                    let n = em.n;
                    for r in 0..n {
                        for col in 0..n {
                            ke[r + col * n] = src[r * n + col];
                        }
                    }
                    Ok(())
                },
                target,
            )?;
        }
        let mut axis_dofs = Vec::new();
        if spec.reduction == Reduction::Axisymmetric {
            let (lo, hi) = mesh.bounding_box();
            let tol = 1e-9 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
            for (i, x) in space.nodes().iter().enumerate() {
                if x[0] < -tol {
                    return Err(HelmholtzError::OutOfRange {
                        field: format!("r coordinate of meridian node {i}"),
                        value: x[0],
                        allowed: "r ≥ 0 (the meridian half-plane)".into(),
                    });
                }
                if x[0].abs() <= tol {
                    axis_dofs.push(space.dof(i, 0));
                    axis_dofs.extend(ie.node_dofs(i));
                }
            }
        }
        let locator = MeshLocator::new(&mesh)?;
        Ok(ReducedModel {
            mesh,
            space,
            spec,
            locator,
            ie,
            k,
            kn,
            c,
            m,
            axis_dofs,
            assemble_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// Number of unknowns (nodes plus radial IE DOFs).
    pub fn n_dofs(&self) -> usize {
        self.k.n()
    }

    /// The FE space.
    pub fn space(&self) -> &FeSpace {
        &self.space
    }

    /// The plane mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The model description.
    pub fn spec(&self) -> &ReducedSpec {
        &self.spec
    }

    /// A solver with the symbolic analysis of the model's pattern done.
    pub fn analysed_solver(&self, par: Par) -> Result<SparseLu<c64>, HelmholtzError> {
        Ok(SolverBackend::analysed_faer_lu(par, self.k.pattern())?)
    }

    /// A solver of the configured `backend` (faer's LU by default, MUMPS with
    /// railnoise-fem's `mumps` feature) with the symbolic analysis of the pattern done;
    /// pass it to the solves like the faer one.
    pub fn analysed_solver_with(
        &self,
        par: Par,
        backend: &SolverBackend,
    ) -> Result<Box<dyn LinearSolver<c64>>, HelmholtzError> {
        Ok(backend.analysed(par, self.k.pattern())?)
    }

    /// A = K + n²K_n + ikC − k²M into `a` (the model's pattern).
    pub fn fill_system(&self, k: c64, order: usize, a: &mut SparseMatrix<c64>) {
        let n2 = (order * order) as f64;
        let (kv, knv, cv, mv) = (
            self.k.values(),
            self.kn.values(),
            self.c.values(),
            self.m.values(),
        );
        let ik = I * k;
        let k2 = k * k;
        a.values_mut()
            .par_iter_mut()
            .enumerate()
            .for_each(|(p, out)| {
                *out = c64::new(kv[p] + n2 * knv[p], 0.0) + ik * cv[p] - k2 * mv[p];
            });
    }

    /// Solve for `n_rhs` right-hand sides (column-major in `rhs`, replaced by
    /// the solutions) at cross-section / meridian wavenumber `k` and
    /// circumferential order `order` (0 for 2.5D), reusing `solver`'s analysis.
    pub fn solve_many(
        &self,
        k: c64,
        order: usize,
        rhs: &mut [c64],
        n_rhs: usize,
        solver: &mut (impl LinearSolver<c64> + ?Sized),
    ) -> Result<(), HelmholtzError> {
        let mut a = self.system_workspace();
        self.solve_many_in(k, order, rhs, n_rhs, solver, &mut a)
    }

    /// A complex matrix on the model's pattern, the workspace of [`Self::solve_many_in`]
    /// (one per thread: no allocation per wavenumber).
    pub fn system_workspace(&self) -> SparseMatrix<c64> {
        SparseMatrix::<c64>::zeros(self.k.pattern().clone())
    }

    /// [`Self::solve_many`] with the system assembled into the workspace `a`
    /// ([`Self::system_workspace`]).
    pub fn solve_many_in(
        &self,
        k: c64,
        order: usize,
        rhs: &mut [c64],
        n_rhs: usize,
        solver: &mut (impl LinearSolver<c64> + ?Sized),
        a: &mut SparseMatrix<c64>,
    ) -> Result<(), HelmholtzError> {
        let n = self.n_dofs();
        if a.n() != n {
            return Err(HelmholtzError::Fem(FemError::SizeMismatch {
                what: "reduced-model system workspace".into(),
                expected: n,
                got: a.n(),
            }));
        }
        if rhs.len() != n * n_rhs {
            return Err(HelmholtzError::Fem(FemError::SizeMismatch {
                what: "reduced-model right-hand sides".into(),
                expected: n * n_rhs,
                got: rhs.len(),
            }));
        }
        self.fill_system(k, order, a);
        let fail = |source: FemError| HelmholtzError::SolverFailed {
            frequency_hz: f64::NAN,
            system: format!("reduced model, wavenumber {k}, order {order}"),
            source: Box::new(source),
        };
        let constraints = if order > 0 && !self.axis_dofs.is_empty() {
            let mut c = Constraints::<c64>::new();
            for &d in &self.axis_dofs {
                c.add_dirichlet(d, c64::new(0.0, 0.0))?;
            }
            c.close(n)?;
            let mut cols: Vec<&mut [c64]> = rhs.chunks_exact_mut(n).collect();
            c.apply(a, &mut cols)?;
            Some(c)
        } else {
            None
        };
        solver.factorise(a).map_err(fail)?;
        solver.solve_many_in_place(rhs, n_rhs).map_err(fail)?;
        if let Some(c) = constraints {
            for col in rhs.chunks_exact_mut(n) {
                c.distribute(col)?;
            }
        }
        Ok(())
    }

    /// Interpolation weights (DOF, N_i(x)) of plane point `x` in the FE mesh.
    pub fn point_weights(&self, x: [f64; 2]) -> Result<Vec<(usize, f64)>, HelmholtzError> {
        let p = [x[0], x[1], 0.0];
        let loc = self.locator.locate(p).ok_or(HelmholtzError::PointOutside {
            x: x[0],
            y: x[1],
            z: 0.0,
        })?;
        Ok(self
            .locator
            .weights(&loc)
            .into_iter()
            .map(|(n, w)| (self.space.dof(n, 0), w))
            .collect())
    }

    /// The field of the solution `u` (at wavenumber `k`) at plane point `x`:
    /// FE interpolation inside the mesh, the radial expansion beyond it.
    pub fn evaluate(&self, u: &[c64], k: c64, x: [f64; 2]) -> Result<c64, HelmholtzError> {
        if u.len() != self.n_dofs() {
            return Err(HelmholtzError::Fem(FemError::SizeMismatch {
                what: "reduced-model solution vector".into(),
                expected: self.n_dofs(),
                got: u.len(),
            }));
        }
        if let Some(loc) = self.locator.locate([x[0], x[1], 0.0]) {
            let mut s = c64::new(0.0, 0.0);
            for (n, w) in self.locator.weights(&loc) {
                s += u[self.space.dof(n, 0)] * w;
            }
            return Ok(s);
        }
        self.ie
            .evaluate(u, k, x)
            .ok_or(HelmholtzError::PointOutside {
                x: x[0],
                y: x[1],
                z: 0.0,
            })
    }

    /// The field at plane point `x` as a functional located once and applied at every
    /// wavenumber ([`PointFunctional::apply`]): the FE interpolation inside the mesh (μ = 0),
    /// the radial expansion beyond it.
    pub fn point_functional(&self, x: [f64; 2]) -> Result<PointFunctional, HelmholtzError> {
        if let Some(loc) = self.locator.locate([x[0], x[1], 0.0]) {
            return Ok(PointFunctional {
                weights: self
                    .locator
                    .weights(&loc)
                    .into_iter()
                    .map(|(n, w)| (self.space.dof(n, 0), w))
                    .collect(),
                mu: 0.0,
            });
        }
        let (weights, mu) = self.ie.functional(x).ok_or(HelmholtzError::PointOutside {
            x: x[0],
            y: x[1],
            z: 0.0,
        })?;
        Ok(PointFunctional { weights, mu })
    }

    /// The infinite elements.
    pub fn infinite_elements(&self) -> &PlaneInfiniteElements {
        &self.ie
    }
}

/// The field at one plane point as a linear functional of the solution: p = e^{−ikμ}
/// Σ w_i u_i ([`ReducedModel::point_functional`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PointFunctional {
    /// (DOF, weight).
    pub weights: Vec<(usize, f64)>,
    /// Distance past the envelope along the infinite element's ray, m (0 inside the mesh).
    pub mu: f64,
}

impl PointFunctional {
    /// The amplitude Σ w_i u_i (the field without its outgoing phase e^{−ikμ}).
    pub fn amplitude(&self, u: &[c64]) -> c64 {
        self.weights
            .iter()
            .map(|&(d, w)| u.get(d).copied().unwrap_or_default() * w)
            .sum()
    }

    /// The field e^{−ikμ} Σ w_i u_i at wavenumber `k`.
    pub fn apply(&self, u: &[c64], k: c64) -> c64 {
        self.amplitude(u) * (-I * k * self.mu).exp()
    }
}

/// Points on the arc of radius `radius` about `centre` from angle `a0` to `a1`
/// (radians, both ends included), spaced at most `h`.
pub fn arc_points(centre: [f64; 2], radius: f64, a0: f64, a1: f64, h: f64) -> Vec<[f64; 2]> {
    let n = ((radius * (a1 - a0).abs() / (0.95 * h)).ceil() as usize).max(2);
    (0..=n)
        .map(|i| {
            let t = a0 + (a1 - a0) * i as f64 / n as f64;
            [centre[0] + radius * t.cos(), centre[1] + radius * t.sin()]
        })
        .collect()
}

/// A quadratic (tri6) mesh of the polygon `outer` with `holes`, element size
/// `h`; the boundary nodes near the circle (`centre`, `radius`) are moved onto
/// it and its boundary faces become the face set `arc`; every other boundary
/// face is in `walls`. `circles` lists further true circles (e.g. a sphere's
/// meridian) whose boundary nodes are snapped the same way.
pub fn plane_mesh(
    outer: &[[f64; 2]],
    holes: &[Vec<[f64; 2]>],
    h: f64,
    centre: [f64; 2],
    radius: f64,
    circles: &[([f64; 2], f64)],
) -> Result<Mesh, HelmholtzError> {
    plane_mesh_graded(outer, holes, h, h, centre, radius, circles)
}

/// [`plane_mesh`] with element size `h_holes` on the holes' boundaries
/// (graded to `h` away from them).
pub fn plane_mesh_graded(
    outer: &[[f64; 2]],
    holes: &[Vec<[f64; 2]>],
    h: f64,
    h_holes: f64,
    centre: [f64; 2],
    radius: f64,
    circles: &[([f64; 2], f64)],
) -> Result<Mesh, HelmholtzError> {
    check_positive("element size h", h)?;
    check_positive("element size on the holes", h_holes)?;
    check_positive("envelope radius", radius)?;
    let mut opts = TriangulateOptions::new(h);
    opts.h_holes = Some(h_holes);
    opts.quadratic = true;
    let mut mesh = triangulate(outer, holes, opts, "air")?;
    let faces = railnoise_mesh::surface::boundary_faces(&mesh);
    let snap = |mesh: &mut Mesh, c: [f64; 2], r: f64| -> Vec<bool> {
        // a chord midpoint lies h²/(8r) inside the circle
        let tol = h * h / (2.0 * r) + 1e-9 * r;
        let on =
            |p: [f64; 3]| (((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt() - r).abs() <= tol;
        let mut chosen = Vec::with_capacity(faces.len());
        for f in &faces {
            let nc = f.face_type.n_corners();
            let is_on = f.nodes[..nc].iter().all(|&n| on(mesh.nodes[n]));
            if is_on {
                for &n in &f.nodes {
                    let p = mesh.nodes[n];
                    let d = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
                    if d > 0.0 {
                        mesh.nodes[n] = [
                            c[0] + (p[0] - c[0]) * r / d,
                            c[1] + (p[1] - c[1]) * r / d,
                            0.0,
                        ];
                    }
                }
            }
            chosen.push(is_on);
        }
        chosen
    };
    for &(c, r) in circles {
        snap(&mut mesh, c, r);
    }
    let on_arc = snap(&mut mesh, centre, radius);
    let arc: Vec<&railnoise_mesh::surface::BoundaryFace> = faces
        .iter()
        .zip(&on_arc)
        .filter(|(_, &a)| a)
        .map(|(f, _)| f)
        .collect();
    let walls: Vec<&railnoise_mesh::surface::BoundaryFace> = faces
        .iter()
        .zip(&on_arc)
        .filter(|(_, &a)| !a)
        .map(|(f, _)| f)
        .collect();
    mesh.add_face_set("arc", railnoise_mesh::surface::face_blocks(arc))?;
    mesh.add_face_set("walls", railnoise_mesh::surface::face_blocks(walls))?;
    Ok(mesh)
}

/// Polygon of a half-disc of radius `radius` over the ground b = `ground`,
/// centred at a = 0 (counter-clockwise, arc from (R, g) to (−R, g)).
pub fn half_disc(radius: f64, ground: f64, h: f64) -> Vec<[f64; 2]> {
    arc_points([0.0, ground], radius, 0.0, std::f64::consts::PI, h)
}

/// Polygon of a meridian half-annulus: the semicircle of radius `outer` about
/// the origin (r ≥ 0), the axis, and the body profile `body`, a polyline from
/// (0, z_top) round to (0, z_bottom) through r > 0 (clockwise about the body).
pub fn meridian_polygon(outer: f64, body: &[[f64; 2]], h: f64) -> Vec<[f64; 2]> {
    let half = std::f64::consts::FRAC_PI_2;
    let mut p = arc_points([0.0, 0.0], outer, -half, half, h);
    for q in &mut p {
        if q[0].abs() < 1e-12 * outer {
            q[0] = 0.0;
        }
    }
    p.extend_from_slice(body);
    p
}
