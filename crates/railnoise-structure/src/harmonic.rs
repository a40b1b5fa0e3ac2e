//! Harmonic response `(K + iK_η + iωC − ω²M) u = F` over a frequency sweep.
//!
//! Under e^{+iωt} a hysteretic material contributes `K_η = Σ_e η_e K_e` (its
//! modulus is `E(1 + iη)`), viscous dashpots and Rayleigh damping contribute
//! `iωC`, and inertia `−ω²M`. The four real matrices are assembled once; their
//! patterns are merged into one, whose symbolic LU (`railnoise-fem`'s
//! [`SparseLu`]: nested-dissection fill ordering by default, supernodal when
//! it pays) is computed once. Each frequency then only
//! refills the values (no allocation of structure) and runs a numeric
//! factorisation and a solve. Frequencies are distributed over rayon's
//! threads with faer sequential inside each, which on a few cores beats a
//! parallel factorisation of one matrix at a time; every finished frequency
//! is handed to a callback (e.g. a [`crate::SweepStore`] writing to disk).

use std::sync::Arc;

use faer::sparse::SparseColMatRef;
use faer::Par;
use railnoise_fem::{LinearSolver, SparseLu, SparsityPattern};
use rayon::prelude::*;

use crate::error::check_len;
use crate::linalg::{check_square, solver_err, SparseMatrix};
use crate::model::fem;
use crate::StructureError;
use railnoise_core::c64;

/// The frequency-independent matrices of a damped structure.
#[derive(Debug, Clone)]
pub struct StructuralMatrices {
    /// Stiffness K, N/m.
    pub stiffness: SparseMatrix,
    /// Hysteretic (loss) stiffness K_η = Σ η_e K_e, N/m.
    pub hysteretic: SparseMatrix,
    /// Viscous damping C (dashpots, Rayleigh), N·s/m.
    pub damping: SparseMatrix,
    /// Mass M, kg.
    pub mass: SparseMatrix,
}

impl StructuralMatrices {
    /// Number of degrees of freedom.
    pub fn n_dofs(&self) -> usize {
        self.stiffness.nrows()
    }
}

/// A structure prepared for repeated harmonic solves: the merged pattern and
/// `railnoise-fem`'s sparse LU analysed on it once.
pub struct HarmonicSystem {
    n: usize,
    pattern: Arc<SparsityPattern>,
    k: Vec<f64>,
    kh: Vec<f64>,
    c: Vec<f64>,
    m: Vec<f64>,
    solver: SparseLu<c64>,
}

fn scatter(
    pattern: &SparsityPattern,
    a: SparseColMatRef<'_, usize, f64>,
    out: &mut [f64],
) -> Result<(), StructureError> {
    let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.val());
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            // the union pattern contains every entry
            let q = pattern
                .position(ri[p], j)
                .ok_or_else(|| StructureError::BadIndex {
                    what: "matrix entry in the union pattern".into(),
                    index: ri[p],
                    count: pattern.n(),
                })?;
            out[q] += v[p];
        }
    }
    Ok(())
}

impl HarmonicSystem {
    /// Merge the patterns and compute the symbolic factorisation.
    pub fn new(mats: &StructuralMatrices) -> Result<Self, StructureError> {
        let n = mats.n_dofs();
        let parts = [
            ("stiffness", mats.stiffness.as_ref()),
            ("hysteretic stiffness", mats.hysteretic.as_ref()),
            ("damping", mats.damping.as_ref()),
            ("mass", mats.mass.as_ref()),
        ];
        let mut entries = Vec::new();
        for (what, a) in parts {
            check_square(what, a, n)?;
            if let Some(p) = a.val().iter().position(|v| !v.is_finite()) {
                return Err(StructureError::OutOfRange {
                    field: format!("{what} matrix entry {p}"),
                    value: a.val()[p],
                    allowed: "finite".into(),
                });
            }
            let (cp, ri) = (a.col_ptr(), a.row_idx());
            for j in 0..n {
                for p in cp[j]..cp[j + 1] {
                    entries.push((ri[p], j));
                }
            }
        }
        let pattern = Arc::new(SparsityPattern::from_entries(n, &entries).map_err(fem)?);
        let nnz = pattern.nnz();
        let mut vals = [
            vec![0.0; nnz],
            vec![0.0; nnz],
            vec![0.0; nnz],
            vec![0.0; nnz],
        ];
        for ((_, a), out) in parts.iter().zip(vals.iter_mut()) {
            scatter(&pattern, *a, out)?;
        }
        let mut solver = SparseLu::new();
        solver
            .analyse(&pattern)
            .map_err(|e| solver_err("dynamic stiffness (symbolic LU)", e))?;
        let [k, kh, c, m] = vals;
        Ok(Self {
            n,
            pattern,
            k,
            kh,
            c,
            m,
            solver,
        })
    }

    /// Number of degrees of freedom.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Non-zeros of the merged pattern.
    pub fn nnz(&self) -> usize {
        self.k.len()
    }

    /// Values of the dynamic stiffness `K + iK_η + iωC − ω²M` on the merged pattern.
    pub fn fill(&self, omega: f64, out: &mut [c64]) {
        let w2 = omega * omega;
        for p in 0..out.len() {
            out[p] = c64::new(self.k[p] - w2 * self.m[p], self.kh[p] + omega * self.c[p]);
        }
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
        if !frequency_hz.is_finite() || frequency_hz < 0.0 {
            return Err(StructureError::OutOfRange {
                field: "frequency_hz".into(),
                value: frequency_hz,
                allowed: "[0, inf)".into(),
            });
        }
        if self.n == 0 || !rhs.len().is_multiple_of(self.n) {
            return Err(StructureError::DimensionMismatch {
                what: "harmonic right-hand side (n × r, column-major)".into(),
                expected: self.n,
                got: rhs.len(),
            });
        }
        let r = rhs.len() / self.n;
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let mut vals = vec![c64::new(0.0, 0.0); self.nnz()];
        self.fill(omega, &mut vals);
        let a =
            railnoise_fem::SparseMatrix::from_values(self.pattern.clone(), vals).map_err(fem)?;
        // the symbolic part is shared (Arc); only the numeric factor is new
        let mut lu = self.solver.clone().with_parallelism(par);
        let what = format!("dynamic stiffness at {frequency_hz} Hz");
        lu.factorise(&a).map_err(|e| solver_err(&what, e))?;
        lu.solve_many_in_place(rhs, r)
            .map_err(|e| solver_err(&what, e))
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
