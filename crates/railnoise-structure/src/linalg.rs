//! Small sparse helpers on faer matrices, and the bridge to `railnoise-fem`'s
//! solver layer ([`LinearSolver`]: symbolic analysis once, numeric
//! factorisation, a conditioning probe), which every factorisation of this
//! crate goes through. [`Factored`] only adds the name of the matrix to the
//! errors, so a singular system reports which one and its likely cause.

use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};
use railnoise_fem::{FemError, LinearSolver, SparseCholesky, SparseLu};

use crate::model::fem;
use crate::StructureError;

/// Real sparse matrix in compressed-column form, the type the solvers take.
pub type SparseMatrix = SparseColMat<usize, f64>;

/// `y += alpha · A x` for a CSC matrix; no allocation (faer's sparse × dense
/// kernel, optimised even in the dev profile).
pub fn mul_add(a: SparseColMatRef<'_, usize, f64>, x: &[f64], alpha: f64, y: &mut [f64]) {
    faer::sparse::linalg::matmul::sparse_dense_matmul(
        faer::ColMut::from_slice_mut(y).as_mat_mut(),
        faer::Accum::Add,
        a,
        faer::ColRef::from_slice(x).as_mat(),
        alpha,
        faer::Par::Seq,
    );
}

/// `xᵀ A y` for a CSC matrix.
pub fn quad_form(a: SparseColMatRef<'_, usize, f64>, x: &[f64], y: &[f64]) -> f64 {
    let cp = a.col_ptr();
    let ri = a.row_idx();
    let v = a.val();
    let mut s = 0.0;
    for j in 0..a.ncols() {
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
) -> Result<SparseMatrix, StructureError> {
    let t: Vec<Triplet<usize, usize, f64>> = entries
        .iter()
        .map(|&(r, c, v)| Triplet::new(r, c, v))
        .collect();
    for &(r, c, _) in entries {
        if r >= n || c >= n {
            return Err(StructureError::BadIndex {
                what: "matrix entry row/column".into(),
                index: r.max(c),
                count: n,
            });
        }
    }
    SparseMatrix::try_new_from_triplets(n, n, &t).map_err(|e| StructureError::Singular {
        what: "triplet assembly".into(),
        detail: format!("{e:?}"),
    })
}

/// `a·A + b·B + c·C` for square matrices of equal size (patterns may differ).
pub fn linear_combination(
    terms: &[(f64, SparseColMatRef<'_, usize, f64>)],
) -> Result<SparseMatrix, StructureError> {
    let n = terms.first().map(|t| t.1.nrows()).unwrap_or(0);
    let mut entries = Vec::new();
    for (s, m) in terms {
        check_square("linear combination term", *m, n)?;
        let cp = m.col_ptr();
        let ri = m.row_idx();
        let v = m.val();
        for j in 0..m.ncols() {
            for p in cp[j]..cp[j + 1] {
                entries.push((ri[p], j, s * v[p]));
            }
        }
    }
    from_triplets(n, &entries)
}

pub(crate) fn check_square(
    what: &str,
    m: SparseColMatRef<'_, usize, f64>,
    n: usize,
) -> Result<(), StructureError> {
    if m.nrows() != n {
        return Err(StructureError::DimensionMismatch {
            what: format!("{what} rows"),
            expected: n,
            got: m.nrows(),
        });
    }
    if m.ncols() != n {
        return Err(StructureError::DimensionMismatch {
            what: format!("{what} columns"),
            expected: n,
            got: m.ncols(),
        });
    }
    Ok(())
}

/// fem's matrix type (its pattern: ours plus the diagonal) for fem's solvers.
pub fn to_fem(
    a: SparseColMatRef<'_, usize, f64>,
) -> Result<railnoise_fem::SparseMatrix<f64>, StructureError> {
    let n = a.nrows();
    check_square("matrix", a, n)?;
    let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.val());
    let entries: Vec<(usize, usize)> = (0..n)
        .flat_map(|j| (cp[j]..cp[j + 1]).map(move |p| (ri[p], j)))
        .collect();
    let pattern = railnoise_fem::SparsityPattern::from_entries(n, &entries).map_err(fem)?;
    let mut m = railnoise_fem::SparseMatrix::zeros(std::sync::Arc::new(pattern));
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            m.add(ri[p], j, v[p]).map_err(fem)?;
        }
    }
    Ok(m)
}

/// A failure of fem's solver layer on the matrix `what`: singular, not
/// positive definite and non-finite systems become [`StructureError::Singular`].
pub(crate) fn solver_err(what: &str, e: FemError) -> StructureError {
    match e {
        FemError::SingularSystem { .. }
        | FemError::NotPositiveDefinite { .. }
        | FemError::NonFinite { .. } => StructureError::Singular {
            what: what.into(),
            detail: e.to_string(),
        },
        other => fem(other),
    }
}

/// A matrix factorised by one of fem's [`LinearSolver`]s, named for errors.
pub struct Factored<S> {
    solver: S,
    what: String,
}

impl<S: LinearSolver<f64>> Factored<S> {
    /// Analyse and factorise `a` with `solver`; `what` names the matrix in errors.
    pub fn new(
        mut solver: S,
        a: SparseColMatRef<'_, usize, f64>,
        what: &str,
    ) -> Result<Self, StructureError> {
        check_square(what, a, a.nrows())?;
        if a.val().iter().any(|v| !v.is_finite()) {
            return Err(StructureError::Singular {
                what: what.into(),
                detail: "matrix has non-finite entries".into(),
            });
        }
        let m = to_fem(a)?;
        solver
            .analyse(m.pattern())
            .and_then(|_| solver.factorise(&m))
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
pub fn spd_factor(
    a: SparseColMatRef<'_, usize, f64>,
    what: &str,
) -> Result<SpdFactor, StructureError> {
    Factored::new(SparseCholesky::new(), a, what)
}

/// Factorise a general `a` by sparse LU.
pub fn lu_factor(
    a: SparseColMatRef<'_, usize, f64>,
    what: &str,
) -> Result<LuFactor, StructureError> {
    Factored::new(SparseLu::new(), a, what)
}
