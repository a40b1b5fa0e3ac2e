//! Scalars, sparsity patterns and sparse matrices (faer CSC storage).

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use std::sync::Arc;

use faer::sparse::{SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use railnoise_core::c64;
use rayon::prelude::*;

use crate::error::FemError;

/// A field scalar the assembly and solvers work in: `f64` or [`c64`].
pub trait Scalar:
    faer::traits::ComplexField
    + Copy
    + Send
    + Sync
    + Default
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + 'static
{
    /// True for complex scalars.
    const IS_COMPLEX: bool;
    /// Embed a real number.
    fn from_f64(x: f64) -> Self;
    /// Convert from complex; `None` for a real scalar and a non-zero imaginary part.
    fn from_c64(x: c64) -> Option<Self>;
    /// As a complex number.
    fn to_c64(self) -> c64;
    /// Modulus.
    fn modulus(self) -> f64;
    /// Both parts finite.
    fn finite(self) -> bool;
    /// Zero.
    fn zero() -> Self {
        Self::from_f64(0.0)
    }
}

impl Scalar for f64 {
    const IS_COMPLEX: bool = false;
    #[inline]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline]
    fn from_c64(x: c64) -> Option<Self> {
        (x.im == 0.0).then_some(x.re)
    }
    #[inline]
    fn to_c64(self) -> c64 {
        c64::new(self, 0.0)
    }
    #[inline]
    fn modulus(self) -> f64 {
        self.abs()
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Scalar for c64 {
    const IS_COMPLEX: bool = true;
    #[inline]
    fn from_f64(x: f64) -> Self {
        c64::new(x, 0.0)
    }
    #[inline]
    fn from_c64(x: c64) -> Option<Self> {
        Some(x)
    }
    #[inline]
    fn to_c64(self) -> c64 {
        self
    }
    #[inline]
    fn modulus(self) -> f64 {
        self.norm()
    }
    #[inline]
    fn finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

/// Widening of matrix entries into the scalar of a combination (`f64 → c64`).
pub trait Lift<S>: Scalar {
    /// Convert an entry.
    fn lift(s: S) -> Self;
}
impl<T: Scalar> Lift<T> for T {
    #[inline]
    fn lift(s: T) -> T {
        s
    }
}
impl Lift<f64> for c64 {
    #[inline]
    fn lift(s: f64) -> c64 {
        c64::new(s, 0.0)
    }
}

/// A square CSC sparsity pattern with sorted row indices and every diagonal
/// entry present. FE patterns are structurally symmetric.
#[derive(Debug, Clone)]
pub struct SparsityPattern {
    symbolic: SymbolicSparseColMat<usize>,
}

impl PartialEq for SparsityPattern {
    fn eq(&self, other: &Self) -> bool {
        self.n() == other.n()
            && self.col_ptr() == other.col_ptr()
            && self.row_idx() == other.row_idx()
    }
}

impl SparsityPattern {
    /// The union of the full couplings of each DOF list in `elements` (every
    /// pair of DOFs in one list couples), plus the diagonal.
    pub fn from_dof_lists<'a, I>(n: usize, elements: I) -> Result<SparsityPattern, FemError>
    where
        I: IntoIterator<Item = &'a [usize]>,
    {
        let lists: Vec<&[usize]> = elements.into_iter().collect();
        // DOF → elements adjacency (CSR).
        let mut count = vec![0usize; n + 1];
        for l in &lists {
            for &d in l.iter() {
                if d >= n {
                    return Err(FemError::IndexOutOfRange {
                        what: "DOF".into(),
                        index: d,
                        len: n,
                    });
                }
                count[d + 1] += 1;
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut adj = vec![0usize; count[n]];
        for (e, l) in lists.iter().enumerate() {
            for &d in l.iter() {
                adj[fill[d]] = e;
                fill[d] += 1;
            }
        }
        let cols: Vec<Vec<usize>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut rows = vec![j];
                for &e in &adj[count[j]..count[j + 1]] {
                    rows.extend_from_slice(lists[e]);
                }
                rows.sort_unstable();
                rows.dedup();
                rows
            })
            .collect();
        Ok(Self::from_columns(n, cols))
    }

    /// From explicit (row, column) entries; the diagonal is added.
    pub fn from_entries(n: usize, entries: &[(usize, usize)]) -> Result<SparsityPattern, FemError> {
        let mut cols: Vec<Vec<usize>> = (0..n).map(|j| vec![j]).collect();
        for &(i, j) in entries {
            if i >= n || j >= n {
                return Err(FemError::IndexOutOfRange {
                    what: "matrix entry".into(),
                    index: i.max(j),
                    len: n,
                });
            }
            cols[j].push(i);
        }
        for c in &mut cols {
            c.sort_unstable();
            c.dedup();
        }
        Ok(Self::from_columns(n, cols))
    }

    /// The union of two patterns of the same size.
    pub fn union(&self, other: &SparsityPattern) -> Result<SparsityPattern, FemError> {
        if self.n() != other.n() {
            return Err(FemError::SizeMismatch {
                what: "pattern union".into(),
                expected: self.n(),
                got: other.n(),
            });
        }
        let cols = (0..self.n())
            .map(|j| {
                let mut c = self.column(j).to_vec();
                c.extend_from_slice(other.column(j));
                c.sort_unstable();
                c.dedup();
                c
            })
            .collect();
        Ok(Self::from_columns(self.n(), cols))
    }

    /// From the sorted, duplicate-free row indices of each column, each
    /// containing its diagonal (the caller guarantees both).
    pub(crate) fn from_sorted_columns(n: usize, cols: Vec<Vec<usize>>) -> SparsityPattern {
        Self::from_columns(n, cols)
    }

    fn from_columns(n: usize, cols: Vec<Vec<usize>>) -> SparsityPattern {
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let nnz: usize = cols.iter().map(|c| c.len()).sum();
        let mut row_idx = Vec::with_capacity(nnz);
        for c in cols {
            row_idx.extend_from_slice(&c);
            col_ptr.push(row_idx.len());
        }
        SparsityPattern {
            symbolic: SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx),
        }
    }

    /// Matrix dimension.
    pub fn n(&self) -> usize {
        self.symbolic.nrows()
    }
    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }
    /// Column pointers (length n + 1).
    pub fn col_ptr(&self) -> &[usize] {
        self.symbolic.col_ptr()
    }
    /// Row indices, column by column, sorted within each column.
    pub fn row_idx(&self) -> &[usize] {
        self.symbolic.row_idx()
    }
    /// The row indices of column `j`.
    pub fn column(&self, j: usize) -> &[usize] {
        let p = self.col_ptr();
        &self.row_idx()[p[j]..p[j + 1]]
    }
    /// Position of entry (i, j) in the value array, if stored.
    #[inline]
    pub fn position(&self, i: usize, j: usize) -> Option<usize> {
        let p = self.col_ptr();
        let (a, b) = (*p.get(j)?, *p.get(j + 1)?);
        let rows = &self.row_idx()[a..b];
        rows.binary_search(&i).ok().map(|k| a + k)
    }
    /// The faer symbolic view.
    pub fn symbolic(&self) -> SymbolicSparseColMatRef<'_, usize> {
        self.symbolic.as_ref()
    }
}

/// A sparse matrix: shared pattern plus values. Cloning shares the pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct SparseMatrix<T> {
    pattern: Arc<SparsityPattern>,
    values: Vec<T>,
}

impl<T: Scalar> SparseMatrix<T> {
    /// All-zero matrix on `pattern`.
    pub fn zeros(pattern: Arc<SparsityPattern>) -> SparseMatrix<T> {
        let values = vec![T::zero(); pattern.nnz()];
        SparseMatrix { pattern, values }
    }

    /// From a pattern and values (one per stored entry).
    pub fn from_values(
        pattern: Arc<SparsityPattern>,
        values: Vec<T>,
    ) -> Result<SparseMatrix<T>, FemError> {
        if values.len() != pattern.nnz() {
            return Err(FemError::SizeMismatch {
                what: "matrix values".into(),
                expected: pattern.nnz(),
                got: values.len(),
            });
        }
        Ok(SparseMatrix { pattern, values })
    }

    /// A square `n × n` matrix from (row, column, value) triplets, duplicates
    /// summed; the pattern is the entries' plus the diagonal.
    pub fn from_triplets(
        n: usize,
        entries: &[(usize, usize, T)],
    ) -> Result<SparseMatrix<T>, FemError> {
        let ij: Vec<(usize, usize)> = entries.iter().map(|&(i, j, _)| (i, j)).collect();
        let mut m = Self::zeros(Arc::new(SparsityPattern::from_entries(n, &ij)?));
        for &(i, j, v) in entries {
            m.add(i, j, v)?;
        }
        Ok(m)
    }

    /// The same matrix on a larger `pattern` (which must contain this one's
    /// entries): the step before [`Self::set_linear_combination`] of
    /// matrices with different patterns.
    pub fn on_pattern(&self, pattern: Arc<SparsityPattern>) -> Result<SparseMatrix<T>, FemError> {
        if Arc::ptr_eq(&pattern, &self.pattern) {
            return Ok(self.clone());
        }
        if pattern.n() != self.n() {
            return Err(FemError::SizeMismatch {
                what: "matrix moved to another pattern".into(),
                expected: self.n(),
                got: pattern.n(),
            });
        }
        let mut m = Self::zeros(pattern);
        for j in 0..self.n() {
            let p0 = self.pattern.col_ptr()[j];
            for (k, &i) in self.pattern.column(j).iter().enumerate() {
                m.add(i, j, self.values[p0 + k])?;
            }
        }
        Ok(m)
    }

    /// Σ c_k A_k of square matrices of one size on the union of their patterns.
    pub fn linear_combination(
        terms: &[(T, &SparseMatrix<T>)],
    ) -> Result<SparseMatrix<T>, FemError> {
        let Some((_, first)) = terms.first() else {
            return Err(FemError::SizeMismatch {
                what: "linear combination terms".into(),
                expected: 1,
                got: 0,
            });
        };
        let mut pattern = first.pattern.clone();
        for (_, m) in &terms[1..] {
            if !Arc::ptr_eq(&m.pattern, &pattern) && *m.pattern != *pattern {
                pattern = Arc::new(pattern.union(&m.pattern)?);
            }
        }
        let moved = terms
            .iter()
            .map(|(c, m)| Ok((*c, m.on_pattern(pattern.clone())?)))
            .collect::<Result<Vec<_>, FemError>>()?;
        let refs: Vec<(T, &SparseMatrix<T>)> = moved.iter().map(|(c, m)| (*c, m)).collect();
        let mut out = Self::zeros(pattern);
        out.set_linear_combination(&refs)?;
        Ok(out)
    }

    /// The identity on `pattern`'s diagonal.
    pub fn identity(pattern: Arc<SparsityPattern>) -> SparseMatrix<T> {
        let mut m = Self::zeros(pattern);
        for i in 0..m.n() {
            if let Some(p) = m.pattern.position(i, i) {
                m.values[p] = T::from_f64(1.0);
            }
        }
        m
    }

    /// Dimension.
    pub fn n(&self) -> usize {
        self.pattern.n()
    }
    /// Stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
    /// The shared pattern.
    pub fn pattern(&self) -> &Arc<SparsityPattern> {
        &self.pattern
    }
    /// Values in CSC order.
    pub fn values(&self) -> &[T] {
        &self.values
    }
    /// Mutable values in CSC order.
    pub fn values_mut(&mut self) -> &mut [T] {
        &mut self.values
    }
    /// Entry (i, j) (zero if not stored).
    pub fn get(&self, i: usize, j: usize) -> T {
        self.pattern
            .position(i, j)
            .map(|p| self.values[p])
            .unwrap_or_default()
    }
    /// Add `v` to entry (i, j); an error if it is not in the pattern.
    pub fn add(&mut self, i: usize, j: usize, v: T) -> Result<(), FemError> {
        match self.pattern.position(i, j) {
            Some(p) => {
                self.values[p] += v;
                Ok(())
            }
            None => Err(FemError::PatternMismatch {
                reason: format!("entry ({i}, {j}) is not in the sparsity pattern"),
            }),
        }
    }
    /// Set every value to zero (keeping the pattern).
    pub fn set_zero(&mut self) {
        self.values.par_iter_mut().for_each(|v| *v = T::zero());
    }
    /// The faer view, for faer's own routines.
    pub fn as_faer(&self) -> SparseColMatRef<'_, usize, T> {
        SparseColMatRef::new(self.pattern.symbolic(), &self.values)
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[T], y: &mut [T]) -> Result<(), FemError> {
        let n = self.n();
        if x.len() != n || y.len() != n {
            return Err(FemError::SizeMismatch {
                what: "matrix-vector product".into(),
                expected: n,
                got: x.len().min(y.len()),
            });
        }
        y.iter_mut().for_each(|v| *v = T::zero());
        let cp = self.pattern.col_ptr();
        let ri = self.pattern.row_idx();
        for j in 0..n {
            let xj = x[j];
            for p in cp[j]..cp[j + 1] {
                y[ri[p]] += self.values[p] * xj;
            }
        }
        Ok(())
    }

    /// Overwrite with Σ c_k A_k, all on the same pattern (the sweep path:
    /// A(ω) = K + iωC − ω²M re-filled without touching the structure).
    pub fn set_linear_combination<S: Scalar>(
        &mut self,
        terms: &[(T, &SparseMatrix<S>)],
    ) -> Result<(), FemError>
    where
        T: Lift<S>,
    {
        for (_, m) in terms {
            if !Arc::ptr_eq(&m.pattern, &self.pattern) && *m.pattern != *self.pattern {
                return Err(FemError::PatternMismatch {
                    reason: "linear combination of matrices on different patterns".into(),
                });
            }
        }
        const CHUNK: usize = 1 << 14;
        self.values
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(k, out)| {
                let start = k * CHUNK;
                for (i, o) in out.iter_mut().enumerate() {
                    let mut s = T::zero();
                    for (c, m) in terms {
                        s += *c * T::lift(m.values[start + i]);
                    }
                    *o = s;
                }
            });
        Ok(())
    }

    /// A complex copy.
    pub fn to_complex(&self) -> SparseMatrix<c64> {
        SparseMatrix {
            pattern: self.pattern.clone(),
            values: self.values.iter().map(|v| v.to_c64()).collect(),
        }
    }

    /// Largest |a_ij − a_ji| relative to the largest |a_ij| (0 for symmetric).
    pub fn asymmetry(&self) -> f64 {
        let mut max_abs: f64 = 0.0;
        let mut max_diff: f64 = 0.0;
        for j in 0..self.n() {
            let p0 = self.pattern.col_ptr()[j];
            for (k, &i) in self.pattern.column(j).iter().enumerate() {
                let a = self.values[p0 + k];
                max_abs = max_abs.max(a.modulus());
                let t = self.get(j, i);
                max_diff = max_diff.max((a - t).modulus());
            }
        }
        if max_abs == 0.0 {
            0.0
        } else {
            max_diff / max_abs
        }
    }
}
