//! Harmonic response `(K + iK_η + iωC − ω²M) u = F` over a frequency sweep.
//!
//! Under e^{+iωt} a hysteretic material contributes `K_η = Σ_e η_e K_e` (its
//! modulus is `E(1 + iη)`), viscous dashpots and Rayleigh damping contribute
//! `iωC`, and inertia `−ω²M`. The four real matrices are assembled once and
//! moved onto the union of their patterns (`railnoise-fem`'s
//! [`SparsityPattern::union`]); the symbolic factorisation on that pattern is
//! computed once. Each frequency then only refills the values
//! ([`SparseMatrix::set_linear_combination`], no allocation of structure) and
//! runs a numeric factorisation and a solve. The dynamic stiffness is complex
//! symmetric (Aᵀ = A, not Hermitian): besides the default
//! [`HarmonicSolver::Lu`] (fem's [`SparseLu`], nested-dissection ordering,
//! partial pivoting) it can be factorised by [`HarmonicSolver::Lblt`] (fem's
//! [`SparseLblt`]: fill on the pattern of A, pivoting inside supernodes);
//! the bench `structure/harmonic solve` times the two on a wheel.
//! Frequencies are distributed over rayon's threads with faer sequential
//! inside each, which on a few cores beats a parallel factorisation of one
//! matrix at a time; every finished frequency is handed to a callback (e.g.
//! a [`crate::SweepStore`] writing to disk).

use std::sync::Arc;

use faer::Par;
use railnoise_fem::{LinearSolver, SparseLblt, SparseLu, SparseMatrix, SparsityPattern};
use rayon::prelude::*;

use crate::error::check_len;
use crate::linalg::{check_square, solver_err};
use crate::StructureError;
use railnoise_core::c64;

/// The frequency-independent matrices of a damped structure.
#[derive(Debug, Clone)]
pub struct StructuralMatrices {
    /// Stiffness K, N/m.
    pub stiffness: SparseMatrix<f64>,
    /// Hysteretic (loss) stiffness K_η = Σ η_e K_e, N/m.
    pub hysteretic: SparseMatrix<f64>,
    /// Viscous damping C (dashpots, Rayleigh), N·s/m.
    pub damping: SparseMatrix<f64>,
    /// Mass M, kg.
    pub mass: SparseMatrix<f64>,
}

impl StructuralMatrices {
    /// Number of degrees of freedom.
    pub fn n_dofs(&self) -> usize {
        self.stiffness.n()
    }
}

/// The sparse direct solver of the complex-symmetric dynamic stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HarmonicSolver {
    /// fem's [`SparseLblt`] (symmetric indefinite, on the real equivalent); the default: on
    /// a 9 939-DOF wheel at 1 kHz it factorises and solves in 0.61 s against LU's 1.56 s,
    /// agreeing to 7e-11 (`cargo bench -p railnoise-benches --bench structure -- harmonic`).
    #[default]
    Lblt,
    /// fem's [`SparseLu`] (partial pivoting).
    Lu,
}

#[derive(Clone)]
enum Factor {
    Lblt(Box<SparseLblt<c64>>),
    Lu(Box<SparseLu<c64>>),
}

/// A structure prepared for repeated harmonic solves: the matrices on their
/// union pattern and `railnoise-fem`'s sparse solver analysed on it once.
pub struct HarmonicSystem {
    n: usize,
    pattern: Arc<SparsityPattern>,
    k: SparseMatrix<f64>,
    kh: SparseMatrix<f64>,
    c: SparseMatrix<f64>,
    m: SparseMatrix<f64>,
    solver: Factor,
}

impl HarmonicSystem {
    /// Merge the patterns and compute the symbolic factorisation (the
    /// default solver, [`HarmonicSolver::Lblt`]).
    pub fn new(mats: &StructuralMatrices) -> Result<Self, StructureError> {
        Self::with_solver(mats, HarmonicSolver::default())
    }

    /// As [`Self::new`] with the sparse solver `kind`.
    pub fn with_solver(
        mats: &StructuralMatrices,
        kind: HarmonicSolver,
    ) -> Result<Self, StructureError> {
        let n = mats.n_dofs();
        let parts = [
            ("stiffness", &mats.stiffness),
            ("hysteretic stiffness", &mats.hysteretic),
            ("damping", &mats.damping),
            ("mass", &mats.mass),
        ];
        let mut pattern = mats.stiffness.pattern().clone();
        for (what, a) in parts {
            check_square(what, a, n)?;
            if let Some(p) = a.values().iter().position(|v| !v.is_finite()) {
                return Err(StructureError::OutOfRange {
                    field: format!("{what} matrix entry {p}"),
                    value: a.values()[p],
                    allowed: "finite".into(),
                });
            }
            if !Arc::ptr_eq(a.pattern(), &pattern) && **a.pattern() != *pattern {
                pattern = Arc::new(pattern.union(a.pattern())?);
            }
        }
        let [k, kh, c, m] = parts.map(|(_, a)| a.on_pattern(pattern.clone()));
        let what = "dynamic stiffness (symbolic factorisation)";
        let solver = match kind {
            HarmonicSolver::Lblt => {
                let mut s = SparseLblt::new();
                s.analyse(&pattern).map_err(|e| solver_err(what, e))?;
                Factor::Lblt(Box::new(s))
            }
            HarmonicSolver::Lu => {
                let mut s = SparseLu::new();
                s.analyse(&pattern).map_err(|e| solver_err(what, e))?;
                Factor::Lu(Box::new(s))
            }
        };
        Ok(Self {
            n,
            pattern,
            k: k?,
            kh: kh?,
            c: c?,
            m: m?,
            solver,
        })
    }

    /// The sparse solver in use.
    pub fn solver(&self) -> HarmonicSolver {
        match self.solver {
            Factor::Lblt(_) => HarmonicSolver::Lblt,
            Factor::Lu(_) => HarmonicSolver::Lu,
        }
    }

    /// Number of degrees of freedom.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Non-zeros of the merged pattern.
    pub fn nnz(&self) -> usize {
        self.pattern.nnz()
    }

    /// The dynamic stiffness `K + iK_η + iωC − ω²M` on the merged pattern,
    /// written into `out` (whose pattern must be [`Self::pattern`]).
    pub fn fill(&self, omega: f64, out: &mut SparseMatrix<c64>) -> Result<(), StructureError> {
        let one = c64::new(1.0, 0.0);
        out.set_linear_combination(&[
            (one, &self.k),
            (c64::new(0.0, 1.0), &self.kh),
            (c64::new(0.0, omega), &self.c),
            (c64::new(-omega * omega, 0.0), &self.m),
        ])?;
        Ok(())
    }

    /// The merged pattern of K, K_η, C and M.
    pub fn pattern(&self) -> &Arc<SparsityPattern> {
        &self.pattern
    }

    /// Solve at one frequency for the right-hand sides in `rhs` (column-major,
    /// `n × r`), overwritten by the displacements. `par` is faer's parallelism
    /// inside the factorisation.
    pub fn solve_in_place(
        &self,
        frequency_hz: f64,
        rhs: &mut [c64],
        par: Par,
    ) -> Result<(), StructureError> {
        check_frequency(frequency_hz)?;
        if self.n == 0 || !rhs.len().is_multiple_of(self.n) {
            return Err(StructureError::DimensionMismatch {
                what: "harmonic right-hand side (n × r, column-major)".into(),
                expected: self.n,
                got: rhs.len(),
            });
        }
        self.factorise(frequency_hz, par)?.solve_many_in_place(rhs)
    }

    /// The dynamic stiffness at `frequency_hz`, factorised once, for any number of later
    /// solves with general loads ([`HarmonicFactor::solve_in_place`]; e.g. the fluid traction
    /// of a partitioned strong coupling, one solve per iteration). `par` is faer's
    /// parallelism inside the factorisation.
    pub fn factorise(&self, frequency_hz: f64, par: Par) -> Result<HarmonicFactor, StructureError> {
        check_frequency(frequency_hz)?;
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let mut a = SparseMatrix::<c64>::zeros(self.pattern.clone());
        self.fill(omega, &mut a)?;
        let what = format!("dynamic stiffness at {frequency_hz} Hz");
        let solver: Box<dyn LinearSolver<c64>> = match &self.solver {
            Factor::Lblt(s) => {
                let mut s = (**s).clone().with_parallelism(par);
                s.factorise(&a).map_err(|e| solver_err(&what, e))?;
                Box::new(s)
            }
            Factor::Lu(s) => {
                let mut s = (**s).clone().with_parallelism(par);
                s.factorise(&a).map_err(|e| solver_err(&what, e))?;
                Box::new(s)
            }
        };
        Ok(HarmonicFactor {
            n: self.n,
            frequency_hz,
            solver,
        })
    }

    /// Sweep `frequencies_hz`: for each, solve with `rhs` (column-major
    /// `n × r`), reduce the solution with `extract(f, u)` and pass the result
    /// to `done(index, f, &value)` as soon as it is ready (in any order).
    /// Frequencies run in parallel over rayon's pool, faer sequential inside.
    /// Results come back in input order; the first error stops the sweep.
    pub fn sweep<T: Send>(
        &self,
        frequencies_hz: &[f64],
        rhs: &[c64],
        extract: impl Fn(f64, &[c64]) -> T + Sync,
        done: impl Fn(usize, f64, &T) + Sync,
    ) -> Result<Vec<T>, StructureError> {
        if self.n == 0 || !rhs.len().is_multiple_of(self.n) || rhs.is_empty() {
            check_len("harmonic right-hand side", self.n, rhs.len())?;
        }
        frequencies_hz
            .par_iter()
            .enumerate()
            .map(|(i, &f)| {
                let mut u = rhs.to_vec();
                self.solve_in_place(f, &mut u, Par::Seq)?;
                let v = extract(f, &u);
                done(i, f, &v);
                Ok(v)
            })
            .collect()
    }
}

/// The dynamic stiffness `K + iK_η + iωC − ω²M` of a [`HarmonicSystem`] factorised at one
/// frequency ([`HarmonicSystem::factorise`]).
pub struct HarmonicFactor {
    n: usize,
    frequency_hz: f64,
    solver: Box<dyn LinearSolver<c64>>,
}

impl HarmonicFactor {
    /// The frequency it was factorised at, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_hz
    }

    /// Reduced unknowns.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Solve for the load `rhs` (reduced DOFs, N), overwritten by the displacement (m).
    pub fn solve_in_place(&self, rhs: &mut [c64]) -> Result<(), StructureError> {
        check_len("harmonic right-hand side", self.n, rhs.len())?;
        self.solve_many_in_place(rhs)
    }

    /// Solve for the loads in `rhs` (column-major, n × r; the caller checked r·n), overwritten
    /// by the displacements.
    fn solve_many_in_place(&self, rhs: &mut [c64]) -> Result<(), StructureError> {
        let r = rhs.len() / self.n.max(1);
        self.solver
            .solve_many_in_place(rhs, r)
            .map_err(|e| solver_err(&format!("dynamic stiffness at {} Hz", self.frequency_hz), e))
    }
}

fn check_frequency(frequency_hz: f64) -> Result<(), StructureError> {
    if !frequency_hz.is_finite() || frequency_hz < 0.0 {
        return Err(StructureError::OutOfRange {
            field: "frequency_hz".into(),
            value: frequency_hz,
            allowed: "[0, inf)".into(),
        });
    }
    Ok(())
}
