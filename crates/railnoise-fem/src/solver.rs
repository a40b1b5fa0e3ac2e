//! The sparse direct solver layer: symbolic analysis once per pattern,
//! numeric factorisation per frequency, solves with one or many right-hand
//! sides. Backed by faer's supernodal/simplicial sparse LU (COLAMD column
//! ordering, partial pivoting) and sparse Cholesky (AMD ordering).

use std::sync::Arc;
use std::time::Instant;

use faer::dyn_stack::StackReq;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::linalg::lu::supernodal::{SupernodalLu, SymbolicSupernodalLu};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuRef, NumericLu, SymbolicLu};
use faer::sparse::linalg::LuError;
use faer::{Conj, MatMut, Side};

pub use faer::Par;

use crate::error::FemError;

/// A faer scratch buffer of `req`, or `FemError::Backend` naming `what` when the
/// allocation is refused (faer reports it without context).
fn workspace(req: StackReq, what: &str) -> Result<MemBuffer, FemError> {
    MemBuffer::try_new(req).map_err(|_| FemError::Backend(format!("out of memory for the {what}")))
}
use crate::ordering::{self, FillOrdering};
use crate::sparse::{Scalar, SparseMatrix, SparsityPattern};

/// Which MPI ranks share one MUMPS system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum MumpsRanks {
    /// Each process solves its own system alone (MPI_COMM_SELF): ranks that split
    /// bands between them, or a run without `mpirun`.
    #[default]
    This,
    /// All ranks of MPI_COMM_WORLD factorise one system together (distributed
    /// assembled input); every rank makes the same solver calls.
    All,
}

/// Sizes and timings of the last analysis and factorisation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolverStats {
    /// Matrix dimension.
    pub n: usize,
    /// Stored entries of A.
    pub nnz_a: usize,
    /// Stored entries of the factor: the Cholesky / LBLᵀ factor L; for the
    /// LU, nnz of the Cholesky factor of AᵀA under the column ordering
    /// (the George–Ng bound on the structure of U and of L).
    pub nnz_factor: Option<usize>,
    /// Seconds in the symbolic analysis.
    pub analyse_s: f64,
    /// Seconds in the last numeric factorisation.
    pub factorise_s: f64,
}

/// A sparse direct solver: `analyse` once per pattern, `factorise` per
/// matrix with that pattern (e.g. per frequency), then any number of solves.
///
/// Implementations are `Clone` cheaply in their symbolic part, so a
/// frequency sweep analyses once and clones the solver into each rayon
/// worker (with [`Par::Seq`] inside).
pub trait LinearSolver<T: Scalar>: Send + Sync {
    /// Fill-reducing ordering and symbolic factorisation of `pattern`.
    fn analyse(&mut self, pattern: &SparsityPattern) -> Result<(), FemError>;
    /// Numeric factorisation of `a`, whose pattern must be the analysed one.
    /// A singular or numerically singular matrix is a
    /// [`FemError::SingularSystem`] (or [`FemError::NotPositiveDefinite`]).
    fn factorise(&mut self, a: &SparseMatrix<T>) -> Result<(), FemError>;
    /// Solve `A x = b` in place (`b` becomes `x`).
    fn solve_in_place(&self, b: &mut [T]) -> Result<(), FemError> {
        self.solve_many_in_place(b, 1)
    }
    /// Solve for `n_rhs` right-hand sides stored column-major in `b`
    /// (`b.len() == n × n_rhs`).
    fn solve_many_in_place(&self, b: &mut [T], n_rhs: usize) -> Result<(), FemError>;
    /// Dimension of the analysed pattern (0 before `analyse`).
    fn n(&self) -> usize;
    /// Sizes and timings.
    fn stats(&self) -> SolverStats;
    /// Backend name for reports.
    fn name(&self) -> &'static str;
}

/// A boxed solver (e.g. from [`crate::SolverBackend::complex_solver`]) is a solver.
impl<T: Scalar, S: LinearSolver<T> + ?Sized> LinearSolver<T> for Box<S> {
    fn analyse(&mut self, pattern: &SparsityPattern) -> Result<(), FemError> {
        (**self).analyse(pattern)
    }
    fn factorise(&mut self, a: &SparseMatrix<T>) -> Result<(), FemError> {
        (**self).factorise(a)
    }
    fn solve_in_place(&self, b: &mut [T]) -> Result<(), FemError> {
        (**self).solve_in_place(b)
    }
    fn solve_many_in_place(&self, b: &mut [T], n_rhs: usize) -> Result<(), FemError> {
        (**self).solve_many_in_place(b, n_rhs)
    }
    fn n(&self) -> usize {
        (**self).n()
    }
    fn stats(&self) -> SolverStats {
        (**self).stats()
    }
    fn name(&self) -> &'static str {
        (**self).name()
    }
}

/// Default relative error bound of the conditioning probe (see
/// [`SparseLu::with_probe`]).
pub const DEFAULT_PROBE_TOLERANCE: f64 = 1e-4;

pub(crate) fn check_rhs(n: usize, len: usize, n_rhs: usize) -> Result<(), FemError> {
    if n_rhs == 0 || len != n * n_rhs {
        return Err(FemError::SizeMismatch {
            what: format!("right-hand sides ({n_rhs} column(s) of length {n})"),
            expected: n * n_rhs.max(1),
            got: len,
        });
    }
    Ok(())
}

pub(crate) fn check_pattern(
    analysed: &Option<Arc<SparsityPattern>>,
    a: &SparseMatrix<impl Scalar>,
) -> Result<(), FemError> {
    let p = analysed.as_ref().ok_or(FemError::PatternMismatch {
        reason: "analyse() was not called".into(),
    })?;
    if !Arc::ptr_eq(p, a.pattern()) && **p != **a.pattern() {
        return Err(FemError::PatternMismatch {
            reason: format!(
                "analysed n = {}, nnz = {}; matrix n = {}, nnz = {}",
                p.n(),
                p.nnz(),
                a.n(),
                a.nnz()
            ),
        });
    }
    if let Some(i) = a.values().iter().position(|v| !v.finite()) {
        return Err(FemError::NonFinite {
            what: "system matrix values".into(),
            index: i,
        });
    }
    Ok(())
}

/// A deterministic probe vector with entries in [1, 2).
/// A non-finite entry in a solution means a (numerically) singular factor.
pub(crate) fn finite_solution<T: Scalar>(b: &[T], n: usize) -> Result<(), FemError> {
    match b.iter().position(|v| !v.finite()) {
        Some(i) => Err(FemError::SingularSystem {
            n,
            detail: format!("the solution is not finite (entry {i})"),
        }),
        None => Ok(()),
    }
}

fn probe_vector<T: Scalar>(n: usize) -> Vec<T> {
    (0..n)
        .map(|i| T::from_f64(1.0 + ((i * 7919 + 13) % 1009) as f64 / 1009.0))
        .collect()
}

/// Solve A x = A v for the probe v and compare: a singular or badly
/// conditioned matrix amplifies rounding into a large error.
fn probe<T: Scalar>(
    a: &SparseMatrix<T>,
    tol: f64,
    solve: impl Fn(&mut [T]) -> Result<(), FemError>,
) -> Result<(), FemError> {
    let n = a.n();
    let v = probe_vector::<T>(n);
    let mut b = vec![T::zero(); n];
    a.mul_vec(&v, &mut b)?;
    solve(&mut b)?;
    let mut err: f64 = 0.0;
    for (x, y) in b.iter().zip(&v) {
        let d = (*x - *y).modulus();
        if d.is_nan() {
            err = f64::INFINITY;
            break;
        }
        err = err.max(d);
    }
    // max |v| < 2
    let rel = err / 2.0;
    if rel > tol {
        return Err(FemError::SingularSystem {
            n,
            detail: format!(
                "a probe solve with a known solution came back with relative error {rel:.2e} \
                 (allowed {tol:.0e})"
            ),
        });
    }
    Ok(())
}

/// Symbolic supernodal LU with our own column ordering (faer's
/// lower-level API).
struct CustomLu {
    symbolic: SymbolicSupernodalLu<usize>,
    col_fwd: Vec<usize>,
    col_inv: Vec<usize>,
}

/// The transpose of a pattern as (col_ptr, row_idx).
fn transpose_pattern(n: usize, cp: &[usize], ri: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let mut count = vec![0usize; n + 1];
    for &i in &ri[..cp[n]] {
        count[i + 1] += 1;
    }
    for i in 0..n {
        count[i + 1] += count[i];
    }
    let mut next = count[..n].to_vec();
    let mut out = vec![0usize; cp[n]];
    for j in 0..n {
        for &i in &ri[cp[j]..cp[j + 1]] {
            out[next[i]] = j;
            next[i] += 1;
        }
    }
    (count, out)
}

/// Column elimination tree of A (= etree of AᵀA) under `perm`, its
/// postorder and the column counts of chol(AᵀA) (faer's lower-level sparse
/// QR helpers); then `then(etree, post, col_counts, min_col)`.
fn ata_analysis<R>(
    pattern: &SparsityPattern,
    at: (&[usize], &[usize]),
    fwd: &[usize],
    inv: &[usize],
    then: impl FnOnce(
        faer::sparse::linalg::cholesky::simplicial::EliminationTreeRef<'_, usize>,
        &[usize],
        &[usize],
        &[usize],
    ) -> Result<R, FemError>,
) -> Result<R, FemError> {
    use faer::sparse::linalg::qr;
    let n = pattern.n();
    let a = pattern.symbolic();
    let at = faer::sparse::SymbolicSparseColMatRef::new_checked(n, n, at.0, None, at.1);
    let perm = PermRef::new_checked(fwd, inv, n);
    let req = StackReq::any_of(&[
        qr::col_etree_scratch::<usize>(n, n),
        qr::postorder_scratch::<usize>(n),
        StackReq::new::<usize>(6 * n + 8),
    ]);
    let mut mem = workspace(req, "LU analysis")?;
    let stack = MemStack::new(&mut mem);
    let mut etree = vec![0usize; n];
    let mut post = vec![0usize; n];
    let mut col_counts = vec![0usize; n];
    let mut min_col = vec![0usize; n];
    let et = qr::col_etree(a, Some(perm), &mut etree, stack);
    qr::postorder(&mut post, et, stack);
    qr::column_counts_ata(
        &mut col_counts,
        &mut min_col,
        at,
        Some(perm),
        et,
        &post,
        stack,
    );
    then(et, &post, &col_counts, &min_col)
}

fn invert(fwd: &[usize]) -> Vec<usize> {
    let mut inv = vec![0usize; fwd.len()];
    for (k, &p) in fwd.iter().enumerate() {
        inv[p] = k;
    }
    inv
}

/// nnz of chol(AᵀA) under the column ordering `fwd` (see
/// [`SolverStats::nnz_factor`]).
fn ata_fill(pattern: &SparsityPattern, fwd: &[usize]) -> Result<usize, FemError> {
    let n = pattern.n();
    let (tcp, tri) = transpose_pattern(n, pattern.col_ptr(), pattern.row_idx());
    ata_analysis(pattern, (&tcp, &tri), fwd, &invert(fwd), |_, _, c, _| {
        Ok(c.iter().sum())
    })
}

impl CustomLu {
    fn new(pattern: &SparsityPattern, perm: Vec<usize>) -> Result<(CustomLu, usize), FemError> {
        use faer::sparse::linalg::lu::supernodal as sn;
        let n = pattern.n();
        let (tcp, tri) = transpose_pattern(n, pattern.col_ptr(), pattern.row_idx());
        // postorder along the column elimination tree, then analyse again
        let post = ata_analysis(
            pattern,
            (&tcp, &tri),
            &perm,
            &invert(&perm),
            |_, p, _, _| Ok(p.to_vec()),
        )?;
        let fwd: Vec<usize> = post.iter().map(|&k| perm[k]).collect();
        let inv = invert(&fwd);
        let (symbolic, fill) = ata_analysis(
            pattern,
            (&tcp, &tri),
            &fwd,
            &inv,
            |et, _, counts, min_col| {
                let mut mem = workspace(
                    sn::factorize_supernodal_symbolic_lu_scratch::<usize>(n, n),
                    "LU analysis",
                )?;
                let s = sn::factorize_supernodal_symbolic_lu::<usize>(
                    pattern.symbolic(),
                    Some(PermRef::new_checked(&fwd, &inv, n)),
                    min_col,
                    et,
                    counts,
                    MemStack::new(&mut mem),
                    Default::default(),
                )
                .map_err(|e| FemError::Backend(format!("{e:?}")))?;
                Ok((s, counts.iter().sum()))
            },
        )?;
        Ok((
            CustomLu {
                symbolic,
                col_fwd: fwd,
                col_inv: inv,
            },
            fill,
        ))
    }
}

/// What every direct solver here is configured with.
#[derive(Debug, Clone, Copy)]
struct SolverOptions {
    /// faer's parallelism.
    par: Par,
    /// Relative error bound of the conditioning probe (`None`: no probe).
    probe_tol: Option<f64>,
    /// Fill-reducing ordering of the symbolic analysis.
    ordering: FillOrdering,
}

/// The factor storage of one direct method: its symbolic analysis, numeric
/// factorisation and solve. [`SolverCore`] does the rest (pattern checks,
/// timing, the conditioning probe, the state and the stats) for all of them.
trait Factors<T: Scalar>: Clone + Send + Sync {
    /// Symbolic analysis of `pattern`; returns the stored entries of the factor
    /// (after checking that it fits in memory).
    fn analyse(&mut self, o: &SolverOptions, pattern: &SparsityPattern) -> Result<usize, FemError>;
    /// Numeric factorisation of `a` (its pattern already checked).
    fn factorise(&mut self, o: &SolverOptions, a: &SparseMatrix<T>) -> Result<(), FemError>;
    /// Solve with the `n_rhs` columns of `b` (sizes already checked).
    fn solve(&self, o: &SolverOptions, n: usize, b: &mut [T], n_rhs: usize)
        -> Result<(), FemError>;
    /// Backend name under `ordering`.
    fn name(ordering: FillOrdering) -> &'static str;
}

/// The part that LU, Cholesky and LBLᵀ share: options, the analysed pattern,
/// the factorised flag and the stats, around the method's [`Factors`].
#[derive(Clone)]
struct SolverCore<F> {
    options: SolverOptions,
    pattern: Option<Arc<SparsityPattern>>,
    factorised: bool,
    stats: SolverStats,
    factors: F,
}

impl<F> SolverCore<F> {
    fn new(factors: F) -> SolverCore<F> {
        SolverCore {
            options: SolverOptions {
                par: faer::get_global_parallelism(),
                probe_tol: Some(DEFAULT_PROBE_TOLERANCE),
                ordering: FillOrdering::default(),
            },
            pattern: None,
            factorised: false,
            stats: SolverStats::default(),
            factors,
        }
    }

    fn analyse<T: Scalar>(&mut self, pattern: &SparsityPattern) -> Result<(), FemError>
    where
        F: Factors<T>,
    {
        let t = Instant::now();
        self.factorised = false;
        let fill = self.factors.analyse(&self.options, pattern)?;
        self.pattern = Some(Arc::new(pattern.clone()));
        self.stats = SolverStats {
            n: pattern.n(),
            nnz_a: pattern.nnz(),
            nnz_factor: Some(fill),
            analyse_s: t.elapsed().as_secs_f64(),
            factorise_s: 0.0,
        };
        Ok(())
    }

    fn factorise<T: Scalar>(&mut self, a: &SparseMatrix<T>) -> Result<(), FemError>
    where
        F: Factors<T>,
    {
        check_pattern(&self.pattern, a)?;
        let t = Instant::now();
        self.factorised = false;
        self.factors.factorise(&self.options, a)?;
        self.factorised = true;
        self.stats.factorise_s = t.elapsed().as_secs_f64();
        if let Some(tol) = self.options.probe_tol {
            let r = probe(a, tol, |b| self.solve_raw(b, 1));
            if r.is_err() {
                self.factorised = false;
            }
            r?;
        }
        Ok(())
    }

    fn solve_raw<T: Scalar>(&self, b: &mut [T], n_rhs: usize) -> Result<(), FemError>
    where
        F: Factors<T>,
    {
        if !self.factorised {
            return Err(FemError::NotFactorised);
        }
        let n = self.stats.n;
        check_rhs(n, b.len(), n_rhs)?;
        self.factors.solve(&self.options, n, b, n_rhs)
    }

    fn solve<T: Scalar>(&self, b: &mut [T], n_rhs: usize) -> Result<(), FemError>
    where
        F: Factors<T>,
    {
        self.solve_raw(b, n_rhs)?;
        finite_solution(b, self.stats.n)
    }
}

/// The constructor, the `with_*` builders and [`LinearSolver`] of a solver
/// `$solver<T>(SolverCore<$factors<T>>)`, written once for the three.
macro_rules! direct_solver {
    ($solver:ident, $factors:ident) => {
        impl<T: Scalar> Default for $solver<T> {
            fn default() -> Self {
                Self::new()
            }
        }

        impl<T: Scalar> $solver<T> {
            /// With faer's global parallelism, the conditioning probe on and
            /// the default ordering ([`FillOrdering::Faer`]).
            pub fn new() -> $solver<T> {
                $solver(SolverCore::new($factors::default()))
            }
            /// Set faer's parallelism (use [`Par::Seq`] inside a parallel sweep).
            pub fn with_parallelism(mut self, par: Par) -> Self {
                self.0.options.par = par;
                self
            }
            /// After each factorisation, solve with a known solution and fail with
            /// [`FemError::SingularSystem`] if the relative error exceeds `tol`
            /// (`None` switches the probe off; it costs one solve and one product).
            pub fn with_probe(mut self, tol: Option<f64>) -> Self {
                self.0.options.probe_tol = tol;
                self
            }
            /// The fill-reducing ordering computed by `analyse` (the type's docs
            /// say what [`FillOrdering::Faer`] is for this method).
            pub fn with_ordering(mut self, ordering: FillOrdering) -> Self {
                self.0.options.ordering = ordering;
                self
            }
        }

        impl<T: Scalar> LinearSolver<T> for $solver<T> {
            fn analyse(&mut self, pattern: &SparsityPattern) -> Result<(), FemError> {
                self.0.analyse(pattern)
            }
            fn factorise(&mut self, a: &SparseMatrix<T>) -> Result<(), FemError> {
                self.0.factorise(a)
            }
            fn solve_many_in_place(&self, b: &mut [T], n_rhs: usize) -> Result<(), FemError> {
                self.0.solve(b, n_rhs)
            }
            fn n(&self) -> usize {
                self.0.stats.n
            }
            fn stats(&self) -> SolverStats {
                self.0.stats
            }
            fn name(&self) -> &'static str {
                <$factors<T> as Factors<T>>::name(self.0.options.ordering)
            }
        }
    };
}

/// Sparse LU with partial pivoting (faer): general, unsymmetric and
/// complex-symmetric systems, real or complex. Column ordering by
/// [`FillOrdering`] ([`SparseLu::with_ordering`]): [`FillOrdering::Faer`] is
/// faer's COLAMD; the others go through faer's lower-level supernodal LU with
/// our permutation.
#[derive(Clone)]
pub struct SparseLu<T: Scalar>(SolverCore<LuFactors<T>>);

direct_solver!(SparseLu, LuFactors);

#[derive(Clone)]
struct LuFactors<T: Scalar> {
    symbolic: Option<Arc<SymbolicLu<usize>>>,
    numeric: NumericLu<usize, T>,
    custom: Option<Arc<CustomLu>>,
    sn: SupernodalLu<usize, T>,
    row_fwd: Vec<usize>,
    row_inv: Vec<usize>,
}

impl<T: Scalar> Default for LuFactors<T> {
    fn default() -> Self {
        LuFactors {
            symbolic: None,
            numeric: NumericLu::new(),
            custom: None,
            sn: SupernodalLu::new(),
            row_fwd: Vec::new(),
            row_inv: Vec::new(),
        }
    }
}

impl<T: Scalar> Factors<T> for LuFactors<T> {
    fn analyse(&mut self, o: &SolverOptions, pattern: &SparsityPattern) -> Result<usize, FemError> {
        self.symbolic = None;
        self.custom = None;
        let fill = match ordering::compute(o.ordering, pattern, true)? {
            Some(perm) if pattern.n() > 1 => {
                let (c, fill) = CustomLu::new(pattern, perm)?;
                self.custom = Some(Arc::new(c));
                self.row_fwd = vec![0; pattern.n()];
                self.row_inv = vec![0; pattern.n()];
                fill
            }
            _ => {
                let symbolic = factorize_symbolic_lu(pattern.symbolic(), Default::default())
                    .map_err(|e| FemError::Backend(format!("{e:?}")))?;
                let fill = ata_fill(pattern, symbolic.col_perm().arrays().0)?;
                self.symbolic = Some(Arc::new(symbolic));
                fill
            }
        };
        check_factor_memory("sparse LU", pattern.n(), fill, std::mem::size_of::<T>())?;
        Ok(fill)
    }

    fn factorise(&mut self, o: &SolverOptions, a: &SparseMatrix<T>) -> Result<(), FemError> {
        let res = if let Some(c) = self.custom.clone() {
            use faer::sparse::linalg::lu::supernodal as sn;
            let n = a.n();
            let at = a
                .as_faer()
                .transpose()
                .to_col_major()
                .map_err(|e| FemError::Backend(format!("{e:?}")))?;
            let req = sn::factorize_supernodal_numeric_lu_scratch::<usize, T>(
                &c.symbolic,
                Default::default(),
            );
            let mut mem = workspace(req, "LU workspace")?;
            sn::factorize_supernodal_numeric_lu::<usize, T>(
                &mut self.row_fwd,
                &mut self.row_inv,
                &mut self.sn,
                a.as_faer(),
                at.as_ref(),
                PermRef::new_checked(&c.col_fwd, &c.col_inv, n),
                &c.symbolic,
                o.par,
                MemStack::new(&mut mem),
                Default::default(),
            )
        } else {
            let symbolic = self.symbolic.clone().ok_or(FemError::NotFactorised)?;
            let req = symbolic.factorize_numeric_lu_scratch::<T>(o.par, Default::default());
            let mut mem = workspace(req, "LU workspace")?;
            symbolic
                .factorize_numeric_lu::<T>(
                    &mut self.numeric,
                    a.as_faer(),
                    o.par,
                    MemStack::new(&mut mem),
                    Default::default(),
                )
                .map(|_| ())
        };
        match res {
            Ok(_) => Ok(()),
            Err(LuError::SymbolicSingular { index }) => Err(FemError::SingularSystem {
                n: a.n(),
                detail: format!("no non-zero pivot in column {index} (structurally singular)"),
            }),
            Err(LuError::Generic(e)) => Err(FemError::Backend(format!("{e:?}"))),
        }
    }

    fn solve(
        &self,
        o: &SolverOptions,
        n: usize,
        b: &mut [T],
        n_rhs: usize,
    ) -> Result<(), FemError> {
        if let Some(c) = &self.custom {
            use faer::sparse::linalg::lu::supernodal as sn;
            let mut mem = workspace(
                sn::solve_in_place_scratch::<usize, T>(n, n_rhs, o.par),
                "solve workspace",
            )?;
            let rhs = MatMut::from_column_major_slice_mut(b, n, n_rhs);
            self.sn.solve_in_place_with_conj(
                PermRef::new_checked(&self.row_fwd, &self.row_inv, n),
                PermRef::new_checked(&c.col_fwd, &c.col_inv, n),
                Conj::No,
                rhs,
                o.par,
                MemStack::new(&mut mem),
            );
            return Ok(());
        }
        let symbolic = self.symbolic.as_ref().ok_or(FemError::NotFactorised)?;
        let lu = LuRef::<usize, T>::new_unchecked(symbolic, &self.numeric);
        let mut mem = workspace(
            symbolic.solve_in_place_scratch::<T>(n_rhs, o.par),
            "solve workspace",
        )?;
        let rhs = MatMut::from_column_major_slice_mut(b, n, n_rhs);
        lu.solve_in_place_with_conj(Conj::No, rhs, o.par, MemStack::new(&mut mem));
        Ok(())
    }

    fn name(ordering: FillOrdering) -> &'static str {
        match ordering {
            FillOrdering::Faer => "faer sparse LU (COLAMD)",
            FillOrdering::NestedDissection => "faer sparse LU (nested dissection)",
            FillOrdering::Metis => "faer sparse LU (METIS)",
        }
    }
}

/// Refuse a factorisation whose factor (the fill from the symbolic step: values, row
/// indices, and the numeric workspace, taken as one more copy of the values) would not fit
/// the memory limit. Called after the symbolic step, before the numeric one allocates.
fn check_factor_memory(
    what: &str,
    n: usize,
    fill: usize,
    value_bytes: usize,
) -> Result<(), FemError> {
    let bytes = fill as f64 * (2 * value_bytes + std::mem::size_of::<usize>()) as f64;
    railnoise_core::check_memory(
        &format!("the {what} factor of {n} unknowns ({fill} non-zeros)"),
        bytes,
        "a coarser mesh (fewer DOFs) or another solver",
    )?;
    Ok(())
}

/// faer's symbolic Cholesky with AMD (`perm == None`) or our permutation.
fn symbolic_cholesky(
    a: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
    perm: Option<Vec<usize>>,
) -> Result<SymbolicCholesky<usize>, FemError> {
    let inv = perm.as_deref().map(invert);
    let ord = match (&perm, &inv) {
        (Some(p), Some(i)) if p.len() > 1 => {
            SymmetricOrdering::Custom(PermRef::new_checked(p, i, p.len()))
        }
        _ => SymmetricOrdering::Amd,
    };
    factorize_symbolic_cholesky(a, Side::Lower, ord, Default::default())
        .map_err(|e| FemError::Backend(format!("{e:?}")))
}

/// Sparse Cholesky LLᴴ (faer) for symmetric (Hermitian) positive definite
/// systems; [`FillOrdering::Faer`] is faer's AMD. Only the lower triangle of
/// A is read.
#[derive(Clone)]
pub struct SparseCholesky<T: Scalar>(SolverCore<CholeskyFactors<T>>);

direct_solver!(SparseCholesky, CholeskyFactors);

#[derive(Clone)]
struct CholeskyFactors<T: Scalar> {
    symbolic: Option<Arc<SymbolicCholesky<usize>>>,
    values: Vec<T>,
}

impl<T: Scalar> Default for CholeskyFactors<T> {
    fn default() -> Self {
        CholeskyFactors {
            symbolic: None,
            values: Vec::new(),
        }
    }
}

impl<T: Scalar> Factors<T> for CholeskyFactors<T> {
    fn analyse(&mut self, o: &SolverOptions, pattern: &SparsityPattern) -> Result<usize, FemError> {
        let perm = ordering::compute(o.ordering, pattern, false)?;
        let symbolic = symbolic_cholesky(pattern.symbolic(), perm)?;
        let len = symbolic.len_val();
        check_factor_memory(
            "sparse Cholesky",
            pattern.n(),
            len,
            std::mem::size_of::<T>(),
        )?;
        self.values = vec![T::zero(); len];
        self.symbolic = Some(Arc::new(symbolic));
        Ok(len)
    }

    fn factorise(&mut self, o: &SolverOptions, a: &SparseMatrix<T>) -> Result<(), FemError> {
        let symbolic = self.symbolic.clone().ok_or(FemError::NotFactorised)?;
        let req = symbolic.factorize_numeric_llt_scratch::<T>(o.par, Default::default());
        let mut mem = workspace(req, "Cholesky workspace")?;
        let res = symbolic.factorize_numeric_llt::<T>(
            &mut self.values,
            a.as_faer(),
            Side::Lower,
            LltRegularization::default(),
            o.par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        match res {
            Ok(_) => Ok(()),
            Err(LltError::NonPositivePivot { index }) => {
                Err(FemError::NotPositiveDefinite { pivot: index })
            }
        }
    }

    fn solve(
        &self,
        o: &SolverOptions,
        n: usize,
        b: &mut [T],
        n_rhs: usize,
    ) -> Result<(), FemError> {
        let symbolic = self.symbolic.as_ref().ok_or(FemError::NotFactorised)?;
        let llt = LltRef::<usize, T>::new(symbolic, &self.values);
        let mut mem = workspace(
            symbolic.solve_in_place_scratch::<T>(n_rhs, o.par),
            "solve workspace",
        )?;
        let rhs = MatMut::from_column_major_slice_mut(b, n, n_rhs);
        llt.solve_in_place_with_conj(Conj::No, rhs, o.par, MemStack::new(&mut mem));
        Ok(())
    }

    fn name(ordering: FillOrdering) -> &'static str {
        match ordering {
            FillOrdering::Faer => "faer sparse Cholesky (AMD)",
            FillOrdering::NestedDissection => "faer sparse Cholesky (nested dissection)",
            FillOrdering::Metis => "faer sparse Cholesky (METIS)",
        }
    }
}

/// Sparse symmetric-indefinite LBLᵀ (faer's supernodal Cholesky structure
/// with intranode Bunch–Kaufman pivoting) for **symmetric**
/// systems Aᵀ = A: real symmetric indefinite ones directly, and
/// complex-symmetric (non-Hermitian) ones such as the damped Helmholtz
/// matrix K − k²M through the real equivalent
/// `[[B, C], [C, −B]] [x; −y] = [f; g]` for (B + iC)(x + iy) = f + ig,
/// interleaved per DOF. The fill follows the pattern of A (not of AᵀA as
/// in the column-pivoted LU), which is what makes it cheaper on FE
/// matrices; pivoting stays inside supernodes, so the conditioning probe
/// is the safeguard. Only the lower triangle of A is read: the caller
/// guarantees symmetry. [`FillOrdering::Faer`] is faer's AMD on the
/// real-equivalent pattern; the others order the DOF graph and keep each
/// DOF's real and imaginary rows together.
#[derive(Clone)]
pub struct SparseLblt<T: Scalar>(SolverCore<LbltFactors<T>>);

direct_solver!(SparseLblt, LbltFactors);

#[derive(Clone)]
struct LbltFactors<T: Scalar> {
    symbolic: Option<Arc<SymbolicCholesky<usize>>>,
    s_col_ptr: Arc<Vec<usize>>,
    s_row_idx: Arc<Vec<usize>>,
    s_values: Vec<f64>,
    values: Vec<f64>,
    subdiag: Vec<f64>,
    perm_fwd: Vec<usize>,
    perm_inv: Vec<usize>,
    _t: std::marker::PhantomData<T>,
}

impl<T: Scalar> Default for LbltFactors<T> {
    fn default() -> Self {
        LbltFactors {
            symbolic: None,
            s_col_ptr: Arc::new(Vec::new()),
            s_row_idx: Arc::new(Vec::new()),
            s_values: Vec::new(),
            values: Vec::new(),
            subdiag: Vec::new(),
            perm_fwd: Vec::new(),
            perm_inv: Vec::new(),
            _t: std::marker::PhantomData,
        }
    }
}

impl<T: Scalar> LbltFactors<T> {
    /// Real unknowns per DOF of the real-equivalent system.
    fn width() -> usize {
        if T::IS_COMPLEX {
            2
        } else {
            1
        }
    }
}

impl<T: Scalar> Factors<T> for LbltFactors<T> {
    fn analyse(&mut self, o: &SolverOptions, pattern: &SparsityPattern) -> Result<usize, FemError> {
        let n = pattern.n();
        let w = Self::width();
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let mut s_cp = Vec::with_capacity(n * w + 1);
        let mut s_ri = Vec::with_capacity(pattern.nnz() * w * w);
        s_cp.push(0);
        for j in 0..n {
            for _b in 0..w {
                for &i in &ri[cp[j]..cp[j + 1]] {
                    for a in 0..w {
                        s_ri.push(w * i + a);
                    }
                }
                s_cp.push(s_ri.len());
            }
        }
        let ns = n * w;
        let sym = faer::sparse::SymbolicSparseColMatRef::new_checked(ns, ns, &s_cp, None, &s_ri);
        let perm = ordering::compute(o.ordering, pattern, false)?.map(|p| {
            p.iter()
                .flat_map(|&i| (0..w).map(move |a| w * i + a))
                .collect::<Vec<usize>>()
        });
        let symbolic = symbolic_cholesky(sym, perm)?;
        let len = symbolic.len_val();
        check_factor_memory("sparse LBLT", ns, len, std::mem::size_of::<f64>())?;
        self.values = vec![0.0; len];
        self.subdiag = vec![0.0; ns];
        self.perm_fwd = vec![0; ns];
        self.perm_inv = vec![0; ns];
        self.s_values = vec![0.0; s_ri.len()];
        self.s_col_ptr = Arc::new(s_cp);
        self.s_row_idx = Arc::new(s_ri);
        self.symbolic = Some(Arc::new(symbolic));
        Ok(len)
    }

    fn factorise(&mut self, o: &SolverOptions, a: &SparseMatrix<T>) -> Result<(), FemError> {
        let symbolic = self.symbolic.clone().ok_or(FemError::NotFactorised)?;
        let w = Self::width();
        let n = a.n();
        {
            let (cp, s_cp) = (a.pattern().col_ptr(), self.s_col_ptr.clone());
            for j in 0..n {
                let len = cp[j + 1] - cp[j];
                for k in 0..len {
                    let v = a.values()[cp[j] + k].to_c64();
                    if w == 1 {
                        self.s_values[s_cp[j] + k] = v.re;
                    } else {
                        let (c0, c1) = (s_cp[2 * j], s_cp[2 * j + 1]);
                        self.s_values[c0 + 2 * k] = v.re;
                        self.s_values[c0 + 2 * k + 1] = v.im;
                        self.s_values[c1 + 2 * k] = v.im;
                        self.s_values[c1 + 2 * k + 1] = -v.re;
                    }
                }
            }
        }
        let req =
            symbolic.factorize_numeric_intranode_lblt_scratch::<f64>(o.par, Default::default());
        let mut mem = workspace(req, "LBLT workspace")?;
        let s_cp = self.s_col_ptr.clone();
        let s_ri = self.s_row_idx.clone();
        let ns = s_cp.len() - 1;
        let s = faer::sparse::SparseColMatRef::new(
            faer::sparse::SymbolicSparseColMatRef::new_checked(ns, ns, &s_cp, None, &s_ri),
            &self.s_values,
        );
        symbolic.factorize_numeric_intranode_lblt::<f64>(
            &mut self.values,
            &mut self.subdiag,
            &mut self.perm_fwd,
            &mut self.perm_inv,
            s,
            Side::Lower,
            o.par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        if let Some(i) = self.values.iter().position(|v| !v.is_finite()) {
            return Err(FemError::SingularSystem {
                n,
                detail: format!("a zero pivot made factor entry {i} non-finite"),
            });
        }
        Ok(())
    }

    fn solve(
        &self,
        o: &SolverOptions,
        n: usize,
        b: &mut [T],
        n_rhs: usize,
    ) -> Result<(), FemError> {
        let symbolic = self.symbolic.as_ref().ok_or(FemError::NotFactorised)?;
        let w = Self::width();
        let ns = n * w;
        let mut r = vec![0.0; ns * n_rhs];
        for k in 0..n_rhs {
            for i in 0..n {
                let v = b[k * n + i].to_c64();
                r[k * ns + w * i] = v.re;
                if w == 2 {
                    r[k * ns + 2 * i + 1] = v.im;
                }
            }
        }
        let perm = faer::perm::PermRef::new_checked(&self.perm_fwd, &self.perm_inv, ns);
        let lblt = faer::sparse::linalg::cholesky::IntranodeLbltRef::<usize, f64>::new(
            symbolic,
            &self.values,
            &self.subdiag,
            perm,
        );
        let req = symbolic.solve_in_place_scratch::<f64>(n_rhs, o.par);
        let mut mem = workspace(req.and(req), "solve workspace")?;
        let rhs = MatMut::from_column_major_slice_mut(&mut r, ns, n_rhs);
        lblt.solve_in_place_with_conj(Conj::No, rhs, o.par, MemStack::new(&mut mem));
        for k in 0..n_rhs {
            for i in 0..n {
                let z = if w == 2 {
                    railnoise_core::c64::new(r[k * ns + 2 * i], -r[k * ns + 2 * i + 1])
                } else {
                    railnoise_core::c64::new(r[k * ns + i], 0.0)
                };
                b[k * n + i] = T::from_c64(z).unwrap_or_default();
            }
        }
        Ok(())
    }

    fn name(ordering: FillOrdering) -> &'static str {
        match ordering {
            FillOrdering::Faer => "faer sparse LBLT (AMD, intranode Bunch-Kaufman)",
            FillOrdering::NestedDissection => {
                "faer sparse LBLT (nested dissection, intranode Bunch-Kaufman)"
            }
            FillOrdering::Metis => "faer sparse LBLT (METIS, intranode Bunch-Kaufman)",
        }
    }
}
