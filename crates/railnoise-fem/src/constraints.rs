//! Dirichlet and multipoint (linear) constraints.
//!
//! A constraint line reads u_s = Σ_m w_m u_m + g_s: a Dirichlet value has no
//! masters, a symmetry plane with an oblique normal, a rigid link or a
//! periodic pair has some. Constraints are applied to an assembled system
//! (after any linear combination, e.g. per frequency) by the congruence
//! A ← Tᵀ A T, b ← Tᵀ (b − A g), written into the same sparsity pattern —
//! so the symbolic factorisation stays valid across a sweep. The
//! constrained rows become `d·u_s = d·g_s` (d = the mean |diagonal| of A, to
//! keep the scaling), and [`Constraints::distribute`] fills the slave values
//! into a solution afterwards. The pattern must contain the master–master
//! couplings: build it with [`crate::Assembler::with_constraints`].
//!
//! Where the constrained DOFs must leave the system instead (an eigenproblem
//! would keep the identity rows as spurious modes), [`Constraints::elimination`]
//! gives the map `T` from the free DOFs to all DOFs (u = T ū, free DOFs
//! numbered in ascending order), and [`Elimination::eliminate`] the reduced
//! matrix `Tᵀ A T` on a pattern of its own; homogeneous constraints only.

use std::collections::BTreeMap;
use std::sync::Arc;

use rayon::prelude::*;

use crate::error::FemError;
use crate::sparse::{Scalar, SparseMatrix, SparsityPattern};

#[derive(Debug, Clone, PartialEq)]
struct Line<T> {
    masters: Vec<(usize, f64)>,
    value: T,
}

/// A set of constraint lines on the DOFs of one system.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Constraints<T> {
    lines: BTreeMap<usize, Line<T>>,
}

impl<T: Scalar> Constraints<T> {
    /// No constraints.
    pub fn new() -> Constraints<T> {
        Constraints {
            lines: BTreeMap::new(),
        }
    }

    /// u_dof = value. A second Dirichlet value on the same DOF replaces the
    /// first; a Dirichlet value on a DOF that already has masters is an error.
    pub fn add_dirichlet(&mut self, dof: usize, value: T) -> Result<(), FemError> {
        if !value.finite() {
            return Err(FemError::NonFinite {
                what: format!("Dirichlet value of DOF {dof}"),
                index: dof,
            });
        }
        if let Some(l) = self.lines.get(&dof) {
            if !l.masters.is_empty() {
                return Err(FemError::Constraint {
                    dof,
                    reason: "already constrained by a multipoint constraint".into(),
                });
            }
        }
        self.lines.insert(
            dof,
            Line {
                masters: Vec::new(),
                value,
            },
        );
        Ok(())
    }

    /// u_slave = Σ w_m u_m + value. The slave must not be constrained yet
    /// and must not appear among its masters.
    pub fn add_line(
        &mut self,
        slave: usize,
        masters: &[(usize, f64)],
        value: T,
    ) -> Result<(), FemError> {
        if self.lines.contains_key(&slave) {
            return Err(FemError::Constraint {
                dof: slave,
                reason: "constrained twice".into(),
            });
        }
        if masters.iter().any(|&(m, _)| m == slave) {
            return Err(FemError::Constraint {
                dof: slave,
                reason: "a DOF cannot be its own master".into(),
            });
        }
        if let Some(&(m, w)) = masters.iter().find(|(_, w)| !w.is_finite()) {
            return Err(FemError::Constraint {
                dof: slave,
                reason: format!("weight {w} of master {m} is not finite"),
            });
        }
        self.lines.insert(
            slave,
            Line {
                masters: masters.to_vec(),
                value,
            },
        );
        Ok(())
    }

    /// Resolve chains (a master that is itself a slave is replaced by its
    /// own line) and check every index against `n_dofs`. Cycles are errors.
    pub fn close(&mut self, n_dofs: usize) -> Result<(), FemError> {
        if let Some((&s, _)) = self.lines.range(n_dofs..).next() {
            return Err(FemError::IndexOutOfRange {
                what: "constrained DOF".into(),
                index: s,
                len: n_dofs,
            });
        }
        let keys: Vec<usize> = self.lines.keys().copied().collect();
        for s in keys {
            let mut depth = 0;
            loop {
                let line = &self.lines[&s];
                let Some(pos) = line
                    .masters
                    .iter()
                    .position(|(m, _)| self.lines.contains_key(m))
                else {
                    break;
                };
                depth += 1;
                if depth > self.lines.len() {
                    return Err(FemError::Constraint {
                        dof: s,
                        reason: "the constraint lines form a cycle".into(),
                    });
                }
                let (m, w) = line.masters[pos];
                let sub = self.lines[&m].clone();
                let line = self.lines.get_mut(&s).expect("key exists");
                line.masters.remove(pos);
                for (mm, ww) in sub.masters {
                    if mm == s {
                        return Err(FemError::Constraint {
                            dof: s,
                            reason: "the constraint lines form a cycle".into(),
                        });
                    }
                    match line.masters.iter_mut().find(|(k, _)| *k == mm) {
                        Some(e) => e.1 += w * ww,
                        None => line.masters.push((mm, w * ww)),
                    }
                }
                line.value += sub.value * w;
            }
            if let Some(&(m, _)) = self.lines[&s].masters.iter().find(|(m, _)| *m >= n_dofs) {
                return Err(FemError::IndexOutOfRange {
                    what: format!("master DOF of constraint on {s}"),
                    index: m,
                    len: n_dofs,
                });
            }
        }
        Ok(())
    }

    /// Number of constrained DOFs.
    pub fn len(&self) -> usize {
        self.lines.len()
    }
    /// True if nothing is constrained.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
    /// True if `dof` is constrained.
    pub fn is_constrained(&self, dof: usize) -> bool {
        self.lines.contains_key(&dof)
    }
    /// The constrained DOFs, ascending.
    pub fn constrained_dofs(&self) -> impl Iterator<Item = usize> + '_ {
        self.lines.keys().copied()
    }
    /// Masters and weights of `dof` (empty for Dirichlet or unconstrained).
    pub fn masters(&self, dof: usize) -> &[(usize, f64)] {
        self.lines
            .get(&dof)
            .map(|l| l.masters.as_slice())
            .unwrap_or(&[])
    }
    /// True if some line has masters (the pattern then needs extra couplings).
    pub fn has_masters(&self) -> bool {
        self.lines.values().any(|l| !l.masters.is_empty())
    }

    /// Apply to the system A u = b (one or several right-hand sides): see the
    /// module docs. Call [`Constraints::close`] first (done here if needed).
    pub fn apply(&self, a: &mut SparseMatrix<T>, rhs: &mut [&mut [T]]) -> Result<(), FemError> {
        let n = a.n();
        for b in rhs.iter() {
            if b.len() != n {
                return Err(FemError::SizeMismatch {
                    what: "right-hand side".into(),
                    expected: n,
                    got: b.len(),
                });
            }
        }
        if let Some((&s, _)) = self.lines.range(n..).next() {
            return Err(FemError::IndexOutOfRange {
                what: "constrained DOF".into(),
                index: s,
                len: n,
            });
        }
        for (s, l) in &self.lines {
            if let Some((m, _)) = l.masters.iter().find(|(m, _)| self.lines.contains_key(m)) {
                return Err(FemError::Constraint {
                    dof: *s,
                    reason: format!("master {m} is itself constrained; call close() first"),
                });
            }
        }
        let pattern = a.pattern().clone();
        let cp = pattern.col_ptr().to_vec();
        let ri = pattern.row_idx();
        // Scale of the identity rows.
        let mut dsum = 0.0;
        let mut dcount = 0usize;
        for i in 0..n {
            if !self.lines.contains_key(&i) {
                let d = a.get(i, i).modulus();
                if d > 0.0 {
                    dsum += d;
                    dcount += 1;
                }
            }
        }
        let d = if dcount > 0 {
            dsum / dcount as f64
        } else {
            1.0
        };

        // b ← b − A g.
        for (&s, l) in &self.lines {
            if l.value == T::zero() {
                continue;
            }
            for p in cp[s]..cp[s + 1] {
                let i = ri[p];
                let v = a.values()[p] * l.value;
                for b in rhs.iter_mut() {
                    b[i] -= v;
                }
            }
        }
        let missing = |i: usize, j: usize| FemError::PatternMismatch {
            reason: format!(
                "constraint coupling ({i}, {j}) is not in the pattern; build the assembler with \
                 Assembler::with_constraints"
            ),
        };
        // Columns: A ← A T.
        for (&s, l) in &self.lines {
            for &(m, w) in &l.masters {
                for p in cp[s]..cp[s + 1] {
                    let i = ri[p];
                    let v = a.values()[p] * w;
                    let q = pattern.position(i, m).ok_or_else(|| missing(i, m))?;
                    a.values_mut()[q] += v;
                }
            }
        }
        // Rows: A ← Tᵀ A, b ← Tᵀ b (row s has the pattern of column s).
        for (&s, l) in &self.lines {
            if l.masters.is_empty() {
                continue;
            }
            for k in cp[s]..cp[s + 1] {
                let j = ri[k];
                let ps = pattern.position(s, j).ok_or_else(|| missing(s, j))?;
                let v = a.values()[ps];
                for &(m, w) in &l.masters {
                    let q = pattern.position(m, j).ok_or_else(|| missing(m, j))?;
                    a.values_mut()[q] += v * w;
                }
            }
            for b in rhs.iter_mut() {
                let bs = b[s];
                for &(m, w) in &l.masters {
                    b[m] += bs * w;
                }
            }
        }
        // Zero the slave rows and columns, put d on the diagonal.
        for (&s, l) in &self.lines {
            for k in cp[s]..cp[s + 1] {
                let j = ri[k];
                a.values_mut()[k] = T::zero();
                if let Some(ps) = pattern.position(s, j) {
                    a.values_mut()[ps] = T::zero();
                }
            }
            let pd = pattern.position(s, s).ok_or_else(|| missing(s, s))?;
            a.values_mut()[pd] = T::from_f64(d);
            for b in rhs.iter_mut() {
                b[s] = l.value * d;
            }
        }
        Ok(())
    }

    /// The elimination map `T` on `n_dofs` DOFs (see the module docs): each
    /// free DOF is an unknown, a slave is the weighted sum of its masters'
    /// unknowns, a Dirichlet DOF is zero. The lines must be closed
    /// ([`Constraints::close`]) and homogeneous (g = 0).
    pub fn elimination(&self, n_dofs: usize) -> Result<Elimination, FemError> {
        if let Some((&s, _)) = self.lines.range(n_dofs..).next() {
            return Err(FemError::IndexOutOfRange {
                what: "constrained DOF".into(),
                index: s,
                len: n_dofs,
            });
        }
        let mut free = vec![usize::MAX; n_dofs];
        let mut n_reduced = 0;
        for (d, f) in free.iter_mut().enumerate() {
            if !self.lines.contains_key(&d) {
                *f = n_reduced;
                n_reduced += 1;
            }
        }
        let mut row_ptr = Vec::with_capacity(n_dofs + 1);
        row_ptr.push(0);
        let mut cols = Vec::with_capacity(n_dofs);
        let mut weights = Vec::with_capacity(n_dofs);
        for (d, &f) in free.iter().enumerate() {
            match self.lines.get(&d) {
                None => {
                    cols.push(f);
                    weights.push(1.0);
                }
                Some(l) => {
                    if l.value != T::zero() {
                        return Err(FemError::Constraint {
                            dof: d,
                            reason: "an inhomogeneous value cannot be eliminated; use apply()"
                                .into(),
                        });
                    }
                    for &(m, w) in &l.masters {
                        let r = free.get(m).copied().unwrap_or(usize::MAX);
                        if r == usize::MAX {
                            return Err(FemError::Constraint {
                                dof: d,
                                reason: format!(
                                    "master {m} is itself constrained or out of range; call \
                                     close() first"
                                ),
                            });
                        }
                        cols.push(r);
                        weights.push(w);
                    }
                }
            }
            row_ptr.push(cols.len());
        }
        Ok(Elimination {
            row_ptr,
            cols,
            weights,
            n_reduced,
        })
    }

    /// Set every constrained entry of a solution: u_s = Σ w_m u_m + g_s.
    pub fn distribute(&self, u: &mut [T]) -> Result<(), FemError> {
        for (&s, l) in &self.lines {
            if s >= u.len() {
                return Err(FemError::IndexOutOfRange {
                    what: "constrained DOF".into(),
                    index: s,
                    len: u.len(),
                });
            }
            let mut v = l.value;
            for &(m, w) in &l.masters {
                v += u[m] * w;
            }
            u[s] = v;
        }
        Ok(())
    }
}

/// The map `u = T ū` from the free DOFs ū to all DOFs that eliminates a set
/// of homogeneous constraints ([`Constraints::elimination`]); row `d` of `T`
/// is `[1]` for a free DOF, the master weights for a slave, empty for a
/// Dirichlet DOF.
#[derive(Debug, Clone, PartialEq)]
pub struct Elimination {
    row_ptr: Vec<usize>,
    cols: Vec<usize>,
    weights: Vec<f64>,
    n_reduced: usize,
}

impl Elimination {
    /// Nothing constrained on `n` DOFs.
    pub fn identity(n: usize) -> Elimination {
        Elimination {
            row_ptr: (0..=n).collect(),
            cols: (0..n).collect(),
            weights: vec![1.0; n],
            n_reduced: n,
        }
    }
    /// Number of all DOFs (rows of `T`).
    pub fn n_full(&self) -> usize {
        self.row_ptr.len() - 1
    }
    /// Number of free DOFs (columns of `T`).
    pub fn n_reduced(&self) -> usize {
        self.n_reduced
    }
    /// Row `d` of `T`: the free unknowns and weights DOF `d` is made of
    /// (empty for a Dirichlet DOF or `d` out of range).
    pub fn row(&self, d: usize) -> (&[usize], &[f64]) {
        match (self.row_ptr.get(d), self.row_ptr.get(d + 1)) {
            (Some(&a), Some(&b)) => (&self.cols[a..b], &self.weights[a..b]),
            _ => (&[], &[]),
        }
    }
    /// The free unknown DOF `d` equals (a free DOF, or a slave tied to one
    /// master with weight 1); `None` for a Dirichlet DOF or another combination.
    pub fn reduced(&self, d: usize) -> Option<usize> {
        match self.row(d) {
            ([r], [w]) => (*w == 1.0).then_some(*r),
            _ => None,
        }
    }
    /// All DOFs from the free ones: `T ū`.
    pub fn expand<S: Scalar>(&self, u: &[S]) -> Vec<S> {
        (0..self.n_full())
            .map(|d| {
                let (c, w) = self.row(d);
                c.iter().zip(w).fold(S::zero(), |s, (&r, &w)| {
                    s + u.get(r).copied().unwrap_or_default() * w
                })
            })
            .collect()
    }
    /// The reduced load `Tᵀ f` from a load on all DOFs.
    pub fn restrict<S: Scalar>(&self, f: &[S]) -> Vec<S> {
        let mut out = vec![S::zero(); self.n_reduced];
        for (d, fd) in f.iter().enumerate().take(self.n_full()) {
            let (c, w) = self.row(d);
            for (&r, &w) in c.iter().zip(w) {
                out[r] += *fd * w;
            }
        }
        out
    }
    /// The reduced matrix `Tᵀ A T` (its pattern: the couplings that survive,
    /// plus the diagonal), built column by column in parallel.
    pub fn eliminate<S: Scalar>(&self, a: &SparseMatrix<S>) -> Result<SparseMatrix<S>, FemError> {
        let n = self.n_full();
        if a.n() != n {
            return Err(FemError::SizeMismatch {
                what: "matrix to eliminate constraints from".into(),
                expected: n,
                got: a.n(),
            });
        }
        // Tᵀ by columns of T: for each free unknown, the DOFs and weights it enters
        let mut t_ptr = vec![0usize; self.n_reduced + 1];
        for &r in &self.cols {
            t_ptr[r + 1] += 1;
        }
        for r in 0..self.n_reduced {
            t_ptr[r + 1] += t_ptr[r];
        }
        let mut fill = t_ptr.clone();
        let mut t_rows = vec![(0usize, 0.0f64); self.cols.len()];
        for d in 0..n {
            let (c, w) = self.row(d);
            for (&r, &w) in c.iter().zip(w) {
                t_rows[fill[r]] = (d, w);
                fill[r] += 1;
            }
        }
        let (cp, ri, v) = (a.pattern().col_ptr(), a.pattern().row_idx(), a.values());
        let columns: Vec<(Vec<usize>, Vec<S>)> = (0..self.n_reduced)
            .into_par_iter()
            .map(|c| {
                let mut e: Vec<(usize, S)> = vec![(c, S::zero())];
                for &(j, wj) in &t_rows[t_ptr[c]..t_ptr[c + 1]] {
                    for p in cp[j]..cp[j + 1] {
                        let (rc, rw) = self.row(ri[p]);
                        for (&r, &wi) in rc.iter().zip(rw) {
                            e.push((r, v[p] * (wi * wj)));
                        }
                    }
                }
                e.sort_by_key(|&(r, _)| r);
                let mut rows: Vec<usize> = Vec::with_capacity(e.len());
                let mut vals: Vec<S> = Vec::with_capacity(e.len());
                for (r, x) in e {
                    if rows.last() == Some(&r) {
                        if let Some(l) = vals.last_mut() {
                            *l += x;
                        }
                    } else {
                        rows.push(r);
                        vals.push(x);
                    }
                }
                (rows, vals)
            })
            .collect();
        let mut values = Vec::with_capacity(columns.iter().map(|c| c.1.len()).sum());
        let mut cols = Vec::with_capacity(self.n_reduced);
        for (rows, vals) in columns {
            values.extend(vals);
            cols.push(rows);
        }
        let pattern = SparsityPattern::from_sorted_columns(self.n_reduced, cols);
        SparseMatrix::from_values(Arc::new(pattern), values)
    }
}
