//! The acoustic FE model: frequency-independent matrices assembled once,
//! the system A(k) = K + ikC − k²M re-filled per frequency on one sparsity
//! pattern, and its solution.

use std::sync::Arc;
use std::time::Instant;

use railnoise_core::{c64, Air};
use railnoise_fem::{
    AcousticSource, Assembler, CellType, FaceMass, FeSpace, Laplace, LinearSolver, Mass, Par,
    QuadratureRule, SolverBackend, SparseLu, SparseMatrix, SparsityPattern,
};
use railnoise_mesh::Mesh;
use rayon::prelude::*;

use crate::error::HelmholtzError;
use crate::exact::Harmonic;
use crate::infinite::{ElementMatrices, Envelope, FaceInterpolation, InfiniteElements};
use crate::locate::PointLocator;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// A locally reacting boundary of normalised specific admittance
/// β = ρc/Z_n: ∂p/∂n = −ikβ p (n out of the fluid). β = 1 absorbs plane
/// waves at normal incidence; β = 0 is rigid.
#[derive(Clone)]
pub struct AdmittanceBoundary {
    /// Face set of the mesh.
    pub face_set: String,
    /// β as a function of frequency (Hz).
    pub admittance: Arc<dyn Fn(f64) -> c64 + Send + Sync>,
}

impl std::fmt::Debug for AdmittanceBoundary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "AdmittanceBoundary({})", self.face_set)
    }
}

/// Infinite elements on the face set `face_set` (the outer envelope).
#[derive(Debug, Clone, PartialEq)]
pub struct InfiniteBoundary {
    /// Face set of the mesh where the infinite elements sit.
    pub face_set: String,
    /// Envelope geometry.
    pub envelope: Envelope,
    /// Radial order, 1..=10.
    pub order: usize,
}

/// Everything but the sources: mesh, medium and boundary conditions.
/// Face sets not named here are rigid (∂p/∂n = 0), which is also the
/// condition on a symmetry plane.
#[derive(Debug, Clone)]
pub struct ModelSpec {
    /// The acoustic medium.
    pub air: Air,
    /// Air absorption, Np/m (0 for none): k̃ = k − iα.
    pub absorption_np_per_m: f64,
    /// Admittance (impedance) boundaries.
    pub admittance: Vec<AdmittanceBoundary>,
    /// Infinite elements closing the domain, if any.
    pub infinite: Option<InfiniteBoundary>,
}

/// The assembled acoustic model.
pub struct AcousticModel {
    space: FeSpace,
    spec: ModelSpec,
    n: usize,
    pattern: Arc<SparsityPattern>,
    k: SparseMatrix<f64>,
    c: SparseMatrix<f64>,
    m: SparseMatrix<f64>,
    admittance: Vec<SparseMatrix<f64>>,
    ie: Option<InfiniteElements>,
    locator: PointLocator,
    /// Seconds spent assembling.
    pub assemble_s: f64,
}

/// Adapter: a fem surface element type as an infinite-element base face.
struct FemFace {
    element: CellType,
    rule: Vec<([f64; 2], f64)>,
}

impl FemFace {
    fn new(element: CellType) -> Result<Self, HelmholtzError> {
        let rule = QuadratureRule::new(element.shape(), 2 * element.order() + 2)?;
        let rule = rule
            .points()
            .iter()
            .zip(rule.weights())
            .map(|(p, w)| ([p[0], p[1]], *w))
            .collect();
        Ok(FemFace { element, rule })
    }
}

impl FaceInterpolation for FemFace {
    fn n_nodes(&self) -> usize {
        self.element.n_nodes()
    }
    fn eval(&self, xi: [f64; 2], n: &mut [f64], dn: &mut [[f64; 2]]) {
        let nn = self.element.n_nodes();
        let mut g = [[0.0; 3]; railnoise_fem::MAX_NODES];
        self.element.shape_values([xi[0], xi[1], 0.0], &mut n[..nn]);
        self.element
            .shape_gradients([xi[0], xi[1], 0.0], &mut g[..nn]);
        for a in 0..nn {
            dn[a] = [g[a][0], g[a][1]];
        }
    }
    fn quadrature(&self) -> Vec<([f64; 2], f64)> {
        self.rule.clone()
    }
    fn contains(&self, xi: [f64; 2], tol: f64) -> bool {
        match self.element.n_corners() {
            3 => xi[0] >= -tol && xi[1] >= -tol && xi[0] + xi[1] <= 1.0 + tol,
            _ => xi[0].abs() <= 1.0 + tol && xi[1].abs() <= 1.0 + tol,
        }
    }
    fn centre(&self) -> [f64; 2] {
        match self.element.n_corners() {
            3 => [1.0 / 3.0, 1.0 / 3.0],
            _ => [0.0, 0.0],
        }
    }
}

/// A fem [`FeSpace`] with one pressure DOF per node from a railnoise-mesh
/// [`Mesh`]: regions become cell blocks, face sets face blocks.
pub fn fe_space_from_mesh(mesh: &Mesh) -> Result<FeSpace, HelmholtzError> {
    Ok(FeSpace::from_mesh(mesh, 1)?)
}

impl AcousticModel {
    /// Assemble K, M (and the IE and admittance matrices) on `space`.
    pub fn new(space: FeSpace, spec: ModelSpec) -> Result<Self, HelmholtzError> {
        let t0 = Instant::now();
        spec.air.validate()?;
        crate::error::check_range("absorption_np_per_m", spec.absorption_np_per_m, 0.0, 1e3)?;
        let n_fe = space.n_dofs();
        let node_dof: Vec<usize> = (0..space.n_nodes()).map(|i| space.dof(i, 0)).collect();
        let ie = match &spec.infinite {
            None => None,
            Some(b) => {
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
                let face = Arc::new(FemFace::new(fb.element())?);
                Some(InfiniteElements::new(
                    b.envelope,
                    b.order,
                    face,
                    &conn,
                    space.nodes(),
                    &node_dof,
                    n_fe,
                )?)
            }
        };
        let n_extra = ie.as_ref().map_or(0, |ie| ie.n_extra_dofs());
        let ie_lists: Vec<Vec<usize>> = ie
            .as_ref()
            .map(|ie| {
                (0..ie.len())
                    .map(|e| {
                        let mut d = Vec::new();
                        ie.element_dofs(e, &mut d);
                        d
                    })
                    .collect()
            })
            .unwrap_or_default();
        let asm = Assembler::build(
            &space,
            n_extra,
            &ie_lists,
            None::<&railnoise_fem::Constraints<f64>>,
        )?;
        let mut k = asm.matrix(&space, &Laplace { coefficient: 1.0 })?;
        let mut m = asm.matrix(&space, &Mass { coefficient: 1.0 })?;
        let mut c = asm.zero_matrix::<f64>();
        if let Some(ie) = &ie {
            // element matrices once, shared by the three scatters
            let mats: Vec<ElementMatrices> = (0..ie.len())
                .into_par_iter()
                .map(|e| ie.element_matrices(e))
                .collect::<Result<_, _>>()?;
            let mats = &mats;
            let fill = |which: u8| {
                move |e: usize, ke: &mut [f64]| -> Result<(), railnoise_fem::FemError> {
                    let em = &mats[e];
                    let src = match which {
                        0 => &em.k,
                        1 => &em.c,
                        _ => &em.m,
                    };
                    let n = em.n;
                    // ours is row-major (test row), fem's column-major
                    for r in 0..n {
                        for col in 0..n {
                            ke[r + col * n] = src[r * n + col];
                        }
                    }
                    Ok(())
                }
            };
            asm.add_dof_elements(&ie_lists, fill(0), &mut k)?;
            asm.add_dof_elements(&ie_lists, fill(1), &mut c)?;
            asm.add_dof_elements(&ie_lists, fill(2), &mut m)?;
        }
        let mut admittance = Vec::new();
        for a in &spec.admittance {
            let mut b = asm.zero_matrix::<f64>();
            asm.add_face_matrix(&space, &a.face_set, &FaceMass { coefficient: 1.0 }, &mut b)?;
            admittance.push(b);
        }
        let locator = PointLocator::new(&space)?;
        Ok(AcousticModel {
            pattern: asm.pattern().clone(),
            n: asm.n_dofs(),
            k,
            c,
            m,
            admittance,
            ie,
            locator,
            spec,
            space,
            assemble_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// Number of unknowns (FE nodes plus infinite-element radial DOFs).
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// The FE space.
    pub fn space(&self) -> &FeSpace {
        &self.space
    }

    /// The model description.
    pub fn spec(&self) -> &ModelSpec {
        &self.spec
    }

    /// The infinite elements, if any.
    pub fn infinite_elements(&self) -> Option<&InfiniteElements> {
        self.ie.as_ref()
    }

    /// The point locator of the FE mesh.
    pub fn locator(&self) -> &PointLocator {
        &self.locator
    }

    /// The sparsity pattern shared by every matrix of the model.
    pub fn pattern(&self) -> &Arc<SparsityPattern> {
        &self.pattern
    }

    /// The medium at `frequency_hz` (with the model's absorption).
    pub fn harmonic(&self, frequency_hz: f64) -> Result<Harmonic, HelmholtzError> {
        Harmonic::new(&self.spec.air, frequency_hz, self.spec.absorption_np_per_m)
    }

    /// A(k̃) = K + ik̃C + i(ω/c)Σ β_s B_s − k̃²M into `a` (on the model's pattern).
    pub fn fill_system(
        &self,
        h: &Harmonic,
        a: &mut SparseMatrix<c64>,
    ) -> Result<(), HelmholtzError> {
        let k = h.k;
        let betas: Vec<c64> = self
            .spec
            .admittance
            .iter()
            .map(|b| (b.admittance)(h.frequency_hz()))
            .collect();
        if let Some((i, b)) = betas
            .iter()
            .enumerate()
            .find(|(_, b)| !(b.re.is_finite() && b.im.is_finite()))
        {
            return Err(HelmholtzError::OutOfRange {
                field: format!(
                    "admittance of face set {:?}",
                    self.spec.admittance[i].face_set
                ),
                value: b.re,
                allowed: "finite complex values".into(),
            });
        }
        let ik = I * k;
        // the wall admittance term is iωρ/Z = i(ω/c)β, with the real ω/c
        let ik0 = I * (h.omega / self.spec.air.speed_of_sound);
        let k2 = k * k;
        let kv = self.k.values();
        let cv = self.c.values();
        let mv = self.m.values();
        let bv: Vec<&[f64]> = self.admittance.iter().map(|b| b.values()).collect();
        a.values_mut()
            .par_iter_mut()
            .enumerate()
            .for_each(|(p, out)| {
                let mut c = c64::new(0.0, 0.0);
                for (b, beta) in bv.iter().zip(&betas) {
                    c += *beta * b[p];
                }
                *out = kv[p] + ik * cv[p] + ik0 * c - k2 * mv[p];
            });
        Ok(())
    }

    /// A solver with the symbolic factorisation of the model's pattern done.
    pub fn analysed_solver(&self, par: Par) -> Result<SparseLu<c64>, HelmholtzError> {
        Ok(SolverBackend::analysed_faer_lu(par, &self.pattern)?)
    }

    /// A solver of the configured `backend` (faer's LU by default, MUMPS with
    /// railnoise-fem's `mumps` feature) with the symbolic analysis of the pattern done;
    /// pass it to the solves like the faer one.
    pub fn analysed_solver_with(
        &self,
        par: Par,
        backend: &SolverBackend,
    ) -> Result<Box<dyn LinearSolver<c64>>, HelmholtzError> {
        Ok(backend.analysed(par, &self.pattern)?)
    }

    /// Solve at `frequency_hz` for the sum of `sources`, reusing `solver`'s
    /// symbolic factorisation.
    pub fn solve(
        &self,
        frequency_hz: f64,
        sources: &[&dyn AcousticSource],
        solver: &mut (impl LinearSolver<c64> + ?Sized),
    ) -> Result<Solution, HelmholtzError> {
        let t = Instant::now();
        let mut rhs = self.rhs(frequency_hz, sources)?;
        let h = self.factorise_at(frequency_hz, solver)?;
        solver
            .solve_in_place(&mut rhs)
            .map_err(|e| solver_failed(frequency_hz, e))?;
        Ok(Solution {
            p: rhs,
            medium: h,
            solve_s: t.elapsed().as_secs_f64(),
        })
    }

    /// Solve, with one factorisation of the system at `frequency_hz`, every right-hand side
    /// of `sources` (each a source evaluated at its own angular frequency: the system's ω
    /// for rolling components, a DFT bin inside the band for the Lighthill source); one
    /// solution per source, in order. Reuses `solver`'s symbolic factorisation; a failed
    /// factorisation or solve is [`HelmholtzError::SolverFailed`].
    pub fn solve_many(
        &self,
        frequency_hz: f64,
        sources: &[SourceRhs<'_>],
        solver: &mut (impl LinearSolver<c64> + ?Sized),
    ) -> Result<Solutions, HelmholtzError> {
        let t0 = Instant::now();
        let h = self.factorise_at(frequency_hz, solver)?;
        let t1 = Instant::now();
        let mut solutions = Vec::with_capacity(sources.len());
        for r in sources {
            let ts = Instant::now();
            let mut p = vec![c64::new(0.0, 0.0); self.n];
            r.source.add_to_rhs(r.omega, &self.space, &mut p)?;
            solver
                .solve_in_place(&mut p)
                .map_err(|e| solver_failed(frequency_hz, e))?;
            solutions.push(Solution {
                p,
                medium: h,
                solve_s: ts.elapsed().as_secs_f64(),
            });
        }
        Ok(Solutions {
            solutions,
            factorise_s: (t1 - t0).as_secs_f64(),
            solve_s: t1.elapsed().as_secs_f64(),
        })
    }

    /// Fill the system at `frequency_hz` and factorise it numerically in `solver`.
    fn factorise_at(
        &self,
        frequency_hz: f64,
        solver: &mut (impl LinearSolver<c64> + ?Sized),
    ) -> Result<Harmonic, HelmholtzError> {
        let h = self.harmonic(frequency_hz)?;
        let mut a = SparseMatrix::<c64>::zeros(self.pattern.clone());
        self.fill_system(&h, &mut a)?;
        solver
            .factorise(&a)
            .map_err(|e| solver_failed(frequency_hz, e))?;
        Ok(h)
    }

    /// The right-hand side of the sum of `sources` at `frequency_hz`.
    pub fn rhs(
        &self,
        frequency_hz: f64,
        sources: &[&dyn AcousticSource],
    ) -> Result<Vec<c64>, HelmholtzError> {
        let h = self.harmonic(frequency_hz)?;
        let mut rhs = vec![c64::new(0.0, 0.0); self.n];
        for s in sources {
            s.add_to_rhs(h.omega, &self.space, &mut rhs)?;
        }
        Ok(rhs)
    }

    /// Write the frequency-independent matrices (`K`, `C`, `M`, one `B_<i>`
    /// per admittance boundary) and, per entry of `frequencies` (frequency,
    /// right-hand side, optional solution), `rhs_<j>` (and `p_<j>`) to `dir`
    /// in Matrix Market format, with a `manifest.json` giving the
    /// composition A = K + ik̃C + i(ω/c)Σβ_i B_i − k̃²M as numeric
    /// coefficients per frequency (see [`railnoise_fem::write_system_export`]).
    pub fn export_matrix_market(
        &self,
        dir: &std::path::Path,
        frequencies: &[FrequencyExport],
    ) -> Result<std::path::PathBuf, HelmholtzError> {
        use railnoise_fem::{ExportData, ExportEntry, ExportFrequency};
        let mut entries = vec![
            ExportEntry {
                name: "K".into(),
                description:
                    "stiffness ∫∇p·∇q plus the infinite elements' k-independent part, real".into(),
                data: ExportData::RealMatrix(&self.k),
            },
            ExportEntry {
                name: "C".into(),
                description:
                    "infinite-element part multiplied by ik̃ (zero without infinite elements)".into(),
                data: ExportData::RealMatrix(&self.c),
            },
            ExportEntry {
                name: "M".into(),
                description: "mass ∫p q plus the infinite elements' part, multiplied by −k̃²".into(),
                data: ExportData::RealMatrix(&self.m),
            },
        ];
        for (i, b) in self.admittance.iter().enumerate() {
            entries.push(ExportEntry {
                name: format!("B_{i}"),
                description: format!(
                    "boundary mass of admittance face set {:?}, multiplied by i(ω/c)β(f)",
                    self.spec.admittance[i].face_set
                ),
                data: ExportData::RealMatrix(b),
            });
        }
        let mut records = Vec::new();
        for (j, (f, rhs, _)) in frequencies.iter().enumerate() {
            let h = self.harmonic(*f)?;
            let ik0 = I * (h.omega / self.spec.air.speed_of_sound);
            let mut coefficients = vec![
                ("K".to_string(), c64::new(1.0, 0.0)),
                ("C".to_string(), I * h.k),
                ("M".to_string(), -(h.k * h.k)),
            ];
            for (i, b) in self.spec.admittance.iter().enumerate() {
                coefficients.push((format!("B_{i}"), ik0 * (b.admittance)(*f)));
            }
            records.push(ExportFrequency {
                frequency_hz: *f,
                coefficients,
                rhs: format!("rhs_{j}"),
                solution: frequencies[j].2.as_ref().map(|_| format!("p_{j}")),
            });
            let _ = rhs;
        }
        for (j, (f, rhs, p)) in frequencies.iter().enumerate() {
            entries.push(ExportEntry {
                name: format!("rhs_{j}"),
                description: format!("right-hand side (source terms) at {f} Hz"),
                data: ExportData::ComplexVector(rhs),
            });
            if let Some(p) = p {
                entries.push(ExportEntry {
                    name: format!("p_{j}"),
                    description: format!(
                        "railnoise's solution at {f} Hz (Pa, then IE radial DOFs)"
                    ),
                    data: ExportData::ComplexVector(p),
                });
            }
        }
        let n_fe = self.space.n_dofs();
        let header = [
            (
                "convention",
                "time dependence e^{+iωt}; A(f) p = rhs with A(f) = Σ coefficient·matrix \
                 = K + ik̃C + i(ω/c)Σβ_i B_i − k̃²M, k̃ = ω/c − iα (α: air absorption, Np/m)"
                    .to_string(),
            ),
            (
                "unknowns",
                format!(
                    "{n_fe} nodal pressures (Pa, DOF = node index) then {} infinite-element radial DOFs",
                    self.n - n_fe
                ),
            ),
            (
                "symmetry",
                "relative_asymmetry is measured per file: the FE parts are symmetric, the \
                 conjugated Astley–Leis infinite elements are not, so A is unsymmetric with \
                 infinite elements (solve it with an LU)"
                    .to_string()),
            ("medium", format!("c = {} m/s, ρ = {} kg/m³, α = {} Np/m", self.spec.air.speed_of_sound, self.spec.air.density, self.spec.absorption_np_per_m)),
        ];
        Ok(railnoise_fem::write_system_export(
            dir, self.n, &header, &entries, &records,
        )?)
    }

    /// The field of `sol` at `x`: from the FE interpolation inside the mesh,
    /// from the radial expansion in the infinite-element region.
    pub fn evaluate(&self, sol: &Solution, x: [f64; 3]) -> Result<c64, HelmholtzError> {
        if let Some((cell, xi)) = self.locator.locate(&self.space, x) {
            return Ok(self.locator.interpolate(&self.space, cell, xi, &sol.p));
        }
        if let Some(ie) = &self.ie {
            if let Some(p) = ie.evaluate(&sol.p, sol.medium.k, x) {
                return Ok(p);
            }
        }
        Err(HelmholtzError::PointOutside {
            x: x[0],
            y: x[1],
            z: x[2],
        })
    }
}

/// One frequency of [`AcousticModel::export_matrix_market`]: (frequency Hz,
/// right-hand side, railnoise's solution if it is to be written too).
pub type FrequencyExport = (f64, Vec<c64>, Option<Vec<c64>>);

/// The 3-D model's factorisation or solve failing at `frequency_hz`.
fn solver_failed(frequency_hz: f64, source: railnoise_fem::FemError) -> HelmholtzError {
    HelmholtzError::SolverFailed {
        frequency_hz,
        system: "3-D model".into(),
        source: Box::new(source),
    }
}

/// One right-hand side of [`AcousticModel::solve_many`]: a source evaluated at angular
/// frequency `omega` (rad/s); its name is the source's [`AcousticSource::name`].
#[derive(Clone, Copy)]
pub struct SourceRhs<'a> {
    /// Angular frequency at which the source is evaluated, rad/s.
    pub omega: f64,
    /// The source.
    pub source: &'a dyn AcousticSource,
}

/// The solutions of [`AcousticModel::solve_many`] with the cost of their shared
/// factorisation.
#[derive(Debug, Clone)]
pub struct Solutions {
    /// One per right-hand side, in order (`solve_s` of each: its right-hand side and
    /// triangular solves).
    pub solutions: Vec<Solution>,
    /// Seconds: system fill and numeric factorisation.
    pub factorise_s: f64,
    /// Seconds: all right-hand sides and triangular solves.
    pub solve_s: f64,
}

/// A solved pressure field: nodal values (then the IE radial DOFs).
#[derive(Debug, Clone)]
pub struct Solution {
    /// DOF values, Pa.
    pub p: Vec<c64>,
    /// Medium and frequency.
    pub medium: Harmonic,
    /// Seconds of system fill, factorisation and solve.
    pub solve_s: f64,
}
