//! Load-dependent Krylov (Ritz) reduction for fast, wide-band harmonic sweeps.
//!
//! A direct complex LU of a 3-D quadratic rail model costs seconds per
//! frequency (the factor of a slender body is banded with the section's DOFs
//! as bandwidth). The sweep instead projects the damped dynamic stiffness onto
//! the shift-invert Krylov space of the load,
//! `span{A⁻¹F, (A⁻¹M)A⁻¹F, …}`, `A = K − σM` (σ < 0, so `A` is positive
//! definite and factorised once by sparse Cholesky), built by Lanczos with full
//! M-reorthogonalisation. The reduced matrices `QᵀKQ`, `QᵀK_ηQ`, `QᵀCQ`,
//! `QᵀMQ` keep the full, non-proportional damping coupling; each frequency is
//! then one dense m×m complex solve. These are Wilson's load-dependent Ritz
//! vectors: the static response is reproduced exactly and the basis
//! converges outward from ω² = σ, so m is chosen to cover the band
//! (tests compare against the direct solve).

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, Par};

use crate::harmonic::StructuralMatrices;
use crate::linalg::{linear_combination, mul_add, spd_factor};
use crate::StructureError;
use railnoise_core::c64;

/// A structure reduced onto a Krylov basis for one load vector.
pub struct ReducedModel {
    /// The M-orthonormal basis, n × m (column j is q_j).
    q: Mat<f64>,
    k: Mat<f64>,
    kh: Mat<f64>,
    c: Mat<f64>,
    m: Mat<f64>,
    f: Vec<f64>,
}

/// `Qᵀ A Q`: one sparse × dense and one dense product.
fn project(a: &railnoise_fem::SparseMatrix<f64>, q: faer::MatRef<'_, f64>) -> Mat<f64> {
    let (n, m) = (q.nrows(), q.ncols());
    let mut aq = Mat::<f64>::zeros(n, m);
    faer::sparse::linalg::matmul::sparse_dense_matmul(
        aq.as_mut(),
        Accum::Replace,
        a.as_faer(),
        q,
        1.0,
        Par::rayon(0),
    );
    let mut out = Mat::<f64>::zeros(m, m);
    matmul(
        out.as_mut(),
        Accum::Replace,
        q.transpose(),
        aq.as_ref(),
        1.0,
        Par::rayon(0),
    );
    // symmetrise the rounding
    for j in 0..m {
        for i in 0..j {
            let v = 0.5 * (out[(i, j)] + out[(j, i)]);
            out[(i, j)] = v;
            out[(j, i)] = v;
        }
    }
    out
}

impl ReducedModel {
    /// Reduce `mats` for the real load `load` (reduced DOFs) with `size`
    /// Krylov vectors about the shift σ = −(2π·`shift_hz`)² (σ < 0).
    pub fn new(
        mats: &StructuralMatrices,
        load: &[f64],
        shift_hz: f64,
        size: usize,
    ) -> Result<Self, StructureError> {
        let n = mats.n_dofs();
        crate::error::check_len("Krylov load", n, load.len())?;
        crate::error::check_positive("krylov shift_hz", shift_hz)?;
        if size == 0 || size > n.min(5000) {
            return Err(StructureError::OutOfRange {
                field: "krylov basis size".into(),
                value: size as f64,
                allowed: format!("[1, {}]", n.min(5000)),
            });
        }
        let sigma = -(2.0 * std::f64::consts::PI * shift_hz).powi(2);
        let a = linear_combination(&[(1.0, &mats.stiffness), (-sigma, &mats.mass)])?;
        let factor = spd_factor(&a, "shifted stiffness K + |σ|M (Krylov reduction)")?;
        let mm = &mats.mass;
        let mut q = Mat::<f64>::zeros(n, size);
        // M q_j alongside q_j: the Gram–Schmidt coefficients Qᵀ(Mv) = (MQ)ᵀv
        // are then dense products only
        let mut mq = Mat::<f64>::zeros(n, size);
        let mut mv = vec![0.0; n];
        let mut coef = Mat::<f64>::zeros(size, 1);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut v = load.to_vec();
        factor.solve_in_place(&mut v)?;
        mul_add(mm, &v, 1.0, &mut mv);
        let mut nv = dot(&v, &mv).max(0.0).sqrt();
        let scale0 = nv;
        let mut used = 0;
        while used < size {
            // classical Gram–Schmidt in the M inner product, repeated once
            // when the norm drops by more than 1/√2 (the DGKS criterion)
            for _ in 0..2 {
                if used == 0 {
                    break;
                }
                let before = nv;
                let mut c = coef.as_mut().subrows_mut(0, used);
                matmul(
                    c.as_mut(),
                    Accum::Replace,
                    mq.as_ref().subcols(0, used).transpose(),
                    faer::ColRef::from_slice(&v).as_mat(),
                    1.0,
                    Par::Seq,
                );
                for (basis, out) in [(&q, &mut v), (&mq, &mut mv)] {
                    matmul(
                        faer::ColMut::from_slice_mut(out).as_mat_mut(),
                        Accum::Add,
                        basis.as_ref().subcols(0, used),
                        c.as_ref(),
                        -1.0,
                        Par::Seq,
                    );
                }
                nv = dot(&v, &mv).max(0.0).sqrt();
                if nv > std::f64::consts::FRAC_1_SQRT_2 * before {
                    break;
                }
            }
            if nv.partial_cmp(&(1e-13 * scale0)) != Some(std::cmp::Ordering::Greater) {
                break; // the Krylov space is exhausted (invariant subspace)
            }
            let qj = q.col_as_slice_mut(used);
            qj.iter_mut().zip(&v).for_each(|(a, b)| *a = b / nv);
            let mqj = mq.col_as_slice_mut(used);
            mqj.iter_mut().zip(&mv).for_each(|(a, b)| *a = b / nv);
            // next: A⁻¹ M q_j
            v.copy_from_slice(mqj);
            used += 1;
            factor.solve_in_place(&mut v)?;
            mv.iter_mut().for_each(|x| *x = 0.0);
            mul_add(mm, &v, 1.0, &mut mv);
            nv = dot(&v, &mv).max(0.0).sqrt();
        }
        let q = q.subcols(0, used).to_owned();
        let f: Vec<f64> = (0..used).map(|j| dot(q.col_as_slice(j), load)).collect();
        Ok(Self {
            k: project(&mats.stiffness, q.as_ref()),
            kh: project(&mats.hysteretic, q.as_ref()),
            c: project(&mats.damping, q.as_ref()),
            m: project(mm, q.as_ref()),
            f,
            q,
        })
    }

    /// Basis size.
    pub fn size(&self) -> usize {
        self.q.ncols()
    }
    /// Generalised coordinates at `frequency_hz` (a dense complex solve).
    pub fn solve(&self, frequency_hz: f64) -> Result<Vec<c64>, StructureError> {
        if !frequency_hz.is_finite() || frequency_hz < 0.0 {
            return Err(StructureError::OutOfRange {
                field: "frequency_hz".into(),
                value: frequency_hz,
                allowed: "[0, inf)".into(),
            });
        }
        let w = 2.0 * std::f64::consts::PI * frequency_hz;
        let m = self.size();
        let a = Mat::<c64>::from_fn(m, m, |i, j| {
            c64::new(
                self.k[(i, j)] - w * w * self.m[(i, j)],
                self.kh[(i, j)] + w * self.c[(i, j)],
            )
        });
        let mut rhs = Mat::<c64>::from_fn(m, 1, |i, _| c64::new(self.f[i], 0.0));
        a.partial_piv_lu().solve_in_place(rhs.as_mut());
        let y: Vec<c64> = (0..m).map(|i| rhs[(i, 0)]).collect();
        if y.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
            return Err(StructureError::Singular {
                what: format!("reduced dynamic stiffness at {frequency_hz} Hz"),
                detail: "solution is not finite".into(),
                source: None,
            });
        }
        Ok(y)
    }

    /// The response at reduced DOF `r` from generalised coordinates `y`.
    pub fn at(&self, r: usize, y: &[c64]) -> c64 {
        (0..self.size())
            .map(|j| y[j] * self.q.col_as_slice(j)[r])
            .sum()
    }

    /// The full reduced-DOF response from generalised coordinates `y`.
    pub fn expand(&self, y: &[c64]) -> Vec<c64> {
        let n = self.q.nrows();
        let mut u = vec![c64::new(0.0, 0.0); n];
        for (j, yj) in y.iter().enumerate().take(self.size()) {
            u.iter_mut()
                .zip(self.q.col_as_slice(j))
                .for_each(|(x, v)| *x += *yj * *v);
        }
        u
    }
}

/// What a cached Krylov model was built for.
#[derive(Debug, Clone, Copy, PartialEq)]
struct KrylovKey {
    size: usize,
    shift_hz: f64,
    load_dof: usize,
    n: usize,
}

/// A [`ReducedModel`] for a unit load at one reduced DOF, built on first use
/// and shared (thread-safe) by every later call with the same basis size,
/// shift, load DOF and system size; any other request rebuilds it.
#[derive(Default)]
pub struct KrylovCache {
    slot: std::sync::Mutex<Option<(KrylovKey, std::sync::Arc<ReducedModel>)>>,
}

impl KrylovCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The Krylov model of `mats` with `size` vectors (at most the DOF count)
    /// about the shift `shift_hz` for a unit load at reduced DOF `load_dof`.
    pub fn get_or_build(
        &self,
        mats: &StructuralMatrices,
        load_dof: usize,
        size: usize,
        shift_hz: f64,
    ) -> Result<std::sync::Arc<ReducedModel>, StructureError> {
        let n = mats.n_dofs();
        if load_dof >= n {
            return Err(StructureError::BadIndex {
                what: "Krylov load DOF".into(),
                index: load_dof,
                count: n,
            });
        }
        let key = KrylovKey {
            size: size.min(n),
            shift_hz,
            load_dof,
            n,
        };
        // a poisoned lock only means another sweep panicked: rebuild
        let mut slot = self.slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((k, rom)) = slot.as_ref() {
            if *k == key {
                return Ok(rom.clone());
            }
        }
        let mut load = vec![0.0; n];
        load[load_dof] = 1.0;
        let rom = std::sync::Arc::new(ReducedModel::new(mats, &load, shift_hz, key.size)?);
        *slot = Some((key, rom.clone()));
        Ok(rom)
    }

    /// Drop the cached model.
    pub fn clear(&self) {
        *self.slot.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }
}
