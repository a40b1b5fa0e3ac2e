//! Small sparse helpers on fem's [`SparseMatrix`], and the bridge to `railnoise-fem`'s
//! solver layer ([`LinearSolver`]: symbolic analysis once, numeric
//! factorisation, a conditioning probe), which every factorisation of this
//! crate goes through. [`Factored`] only adds the name of the matrix to the
//! errors, so a singular system reports which one and its likely cause.

use railnoise_fem::{FemError, LinearSolver, SparseCholesky, SparseLu, SparseMatrix};

use crate::StructureError;

/// `y += alpha · A x`; no allocation (faer's sparse × dense kernel,
/// optimised even in the dev profile).
pub fn mul_add(a: &SparseMatrix<f64>, x: &[f64], alpha: f64, y: &mut [f64]) {
    faer::sparse::linalg::matmul::sparse_dense_matmul(
        faer::ColMut::from_slice_mut(y).as_mat_mut(),
        faer::Accum::Add,
        a.as_faer(),
        faer::ColRef::from_slice(x).as_mat(),
        alpha,
        faer::Par::Seq,
    );
}

/// `xᵀ A y`.
pub fn quad_form(a: &SparseMatrix<f64>, x: &[f64], y: &[f64]) -> f64 {
    let p = a.pattern();
    let (cp, ri, v) = (p.col_ptr(), p.row_idx(), a.values());
    let mut s = 0.0;
    for j in 0..a.n() {
        let mut cj = 0.0;
        for p in cp[j]..cp[j + 1] {
            cj += v[p] * x[ri[p]];
        }
        s += cj * y[j];
    }
    s
}

/// Build a square matrix from (row, col, value) triplets; duplicates are summed.
pub fn from_triplets(
    n: usize,
    entries: &[(usize, usize, f64)],
) -> Result<SparseMatrix<f64>, StructureError> {
    if let Some(&(r, c, _)) = entries.iter().find(|&&(r, c, _)| r >= n || c >= n) {
        return Err(StructureError::BadIndex {
            what: "matrix entry row/column".into(),
            index: r.max(c),
            count: n,
        });
    }
    Ok(SparseMatrix::from_triplets(n, entries)?)
}

/// `a·A + b·B + c·C` for square matrices of equal size (patterns may
/// differ: fem's union of the patterns and linear combination).
pub fn linear_combination(
    terms: &[(f64, &SparseMatrix<f64>)],
) -> Result<SparseMatrix<f64>, StructureError> {
    let n = terms.first().map(|t| t.1.n()).unwrap_or(0);
    for (_, m) in terms {
        check_square("linear combination term", m, n)?;
    }
    Ok(SparseMatrix::linear_combination(terms)?)
}

/// The matrix `m` (square by construction) has dimension `n`.
pub(crate) fn check_square(
    what: &str,
    m: &SparseMatrix<f64>,
    n: usize,
) -> Result<(), StructureError> {
    if m.n() != n {
        return Err(StructureError::DimensionMismatch {
            what: format!("{what} rows"),
            expected: n,
            got: m.n(),
        });
    }
    Ok(())
}

/// A failure of fem's solver layer on the matrix `what`: singular, not
/// positive definite and non-finite systems become [`StructureError::Singular`],
/// with fem's error kept whole as its source.
pub(crate) fn solver_err(what: &str, e: FemError) -> StructureError {
    let detail = match e {
        FemError::SingularSystem { .. } => "the factorisation found it singular",
        FemError::NotPositiveDefinite { .. } => "a Cholesky pivot is not > 0",
        FemError::NonFinite { .. } => "non-finite values",
        other => return other.into(),
    };
    StructureError::Singular {
        what: what.into(),
        detail: detail.into(),
        source: Some(Box::new(e)),
    }
}

/// A matrix factorised by one of fem's [`LinearSolver`]s, named for errors.
pub struct Factored<S> {
    solver: S,
    what: String,
}

impl<S: LinearSolver<f64>> Factored<S> {
    /// Analyse and factorise `a` with `solver`; `what` names the matrix in errors.
    pub fn new(mut solver: S, a: &SparseMatrix<f64>, what: &str) -> Result<Self, StructureError> {
        if a.values().iter().any(|v| !v.is_finite()) {
            return Err(StructureError::Singular {
                what: what.into(),
                detail: "matrix has non-finite entries".into(),
                source: None,
            });
        }
        solver
            .analyse(a.pattern())
            .and_then(|_| solver.factorise(a))
            .map_err(|e| solver_err(what, e))?;
        Ok(Self {
            solver,
            what: what.into(),
        })
    }

    /// Solve `A x = b` in place (`x` holds `b` on entry).
    pub fn solve_in_place(&self, x: &mut [f64]) -> Result<(), StructureError> {
        crate::error::check_len(
            &format!("right-hand side of {}", self.what),
            self.solver.n(),
            x.len(),
        )?;
        self.solver
            .solve_in_place(x)
            .map_err(|e| solver_err(&self.what, e))
    }

    /// Dimension.
    pub fn n(&self) -> usize {
        self.solver.n()
    }
}

/// Sparse Cholesky (fem's [`SparseCholesky`]) of a symmetric positive definite matrix.
pub type SpdFactor = Factored<SparseCholesky<f64>>;

/// Sparse LU with partial pivoting (fem's [`SparseLu`]) of a general real matrix.
pub type LuFactor = Factored<SparseLu<f64>>;

/// Factorise a symmetric positive definite `a` by sparse Cholesky.
pub fn spd_factor(a: &SparseMatrix<f64>, what: &str) -> Result<SpdFactor, StructureError> {
    Factored::new(SparseCholesky::new(), a, what)
}

/// Factorise a general `a` by sparse LU.
pub fn lu_factor(a: &SparseMatrix<f64>, what: &str) -> Result<LuFactor, StructureError> {
    Factored::new(SparseLu::new(), a, what)
}
