//! The lowest natural modes of `K φ = ω² M φ` by shift-invert Lanczos.
//!
//! The operator `A = (K − σM)⁻¹ M` is self-adjoint in the `M` inner product;
//! its largest eigenvalues `θ = 1/(ω² − σ)` belong to the modes nearest the
//! shift σ. Lanczos with full `M`-reorthogonalisation (twice, classical
//! Gram–Schmidt) builds the tridiagonal `T`, whose eigenpairs give Ritz
//! values; a pair is converged when its residual estimate
//! `|β_m s_m| ≤ tol·|θ|`. The Krylov space grows (no restart) until the wanted
//! pairs converge, so the cost is one sparse factorisation plus, per step, one
//! solve, one product with `M` and `O(n·m)` reorthogonalisation.
//!
//! A shift σ < 0 below the lowest eigenvalue keeps `K − σM` positive definite
//! even with rigid-body modes (free–free bodies); it is factorised by sparse LU,
//! so any shift works.

use railnoise_fem::SparseMatrix;

use crate::linalg::{check_square, linear_combination, lu_factor, mul_add};
use crate::StructureError;

/// A natural mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Natural frequency, Hz (NaN-free; negative ω² from a rigid-body mode gives 0).
    pub frequency_hz: f64,
    /// Eigenvalue ω², rad²/s².
    pub omega_squared: f64,
    /// Mode shape, normalised to φᵀMφ = 1.
    pub shape: Vec<f64>,
}

/// Settings of the Lanczos iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LanczosOptions {
    /// Shift σ in rad²/s² (e.g. −(2π·1 Hz)² for a structure with rigid modes).
    pub shift: f64,
    /// Relative convergence tolerance on the Ritz residual.
    pub tolerance: f64,
    /// Largest Krylov dimension before giving up.
    pub max_dimension: usize,
}

impl Default for LanczosOptions {
    fn default() -> Self {
        Self {
            shift: -(2.0 * std::f64::consts::PI).powi(2),
            tolerance: 1e-10,
            max_dimension: 600,
        }
    }
}

/// The `count` modes nearest the shift (the lowest ones for a shift below the
/// spectrum), sorted by frequency.
pub fn lowest_modes(
    k: &SparseMatrix<f64>,
    m: &SparseMatrix<f64>,
    count: usize,
    options: LanczosOptions,
) -> Result<Vec<Mode>, StructureError> {
    let n = k.n();
    check_square("stiffness matrix", k, n)?;
    check_square("mass matrix", m, n)?;
    if count == 0 || count > n {
        return Err(StructureError::OutOfRange {
            field: "mode count".into(),
            value: count as f64,
            allowed: format!("[1, {n}]"),
        });
    }
    let shifted = linear_combination(&[(1.0, k), (-options.shift, m)])?;
    let factor = lu_factor(&shifted, "shifted stiffness K − σM")?;
    let max_dim = options.max_dimension.min(n).max(count);
    let mut q: Vec<Vec<f64>> = Vec::new();
    let mut alpha: Vec<f64> = Vec::new();
    let mut beta: Vec<f64> = Vec::new();
    let mut mq = vec![0.0; n];
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut random = |n: usize| -> Vec<f64> {
        (0..n)
            .map(|_| {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    };
    let m_dot = |x: &[f64], y: &[f64], mq: &mut Vec<f64>| -> f64 {
        mq.iter_mut().for_each(|v| *v = 0.0);
        mul_add(m, y, 1.0, mq);
        x.iter().zip(mq.iter()).map(|(a, b)| a * b).sum()
    };
    // start vector: A·random, which removes components in the null space of M
    let mut v = random(n);
    let mut w = vec![0.0; n];
    mul_add(m, &v, 1.0, &mut w);
    factor.solve_in_place(&mut w)?;
    v = w.clone();
    let mut last_check = 0;
    loop {
        // normalise v into q_j (restart with a fresh vector on breakdown)
        let mut nv = m_dot(&v, &v, &mut mq).max(0.0).sqrt();
        if nv < 1e-300 || !nv.is_finite() {
            return Err(StructureError::Singular {
                what: "mass matrix".into(),
                detail: "the Lanczos start vector has zero M-norm".into(),
                source: None,
            });
        }
        v.iter_mut().for_each(|x| *x /= nv);
        q.push(v.clone());
        let j = q.len() - 1;
        // w = A q_j
        w.iter_mut().for_each(|x| *x = 0.0);
        mul_add(m, &q[j], 1.0, &mut w);
        factor.solve_in_place(&mut w)?;
        let a_j = m_dot(&q[j], &w, &mut mq);
        alpha.push(a_j);
        // full reorthogonalisation, twice
        for _ in 0..2 {
            mq.iter_mut().for_each(|x| *x = 0.0);
            mul_add(m, &w, 1.0, &mut mq);
            for qi in &q {
                let c: f64 = qi.iter().zip(mq.iter()).map(|(a, b)| a * b).sum();
                w.iter_mut().zip(qi.iter()).for_each(|(x, y)| *x -= c * y);
            }
        }
        nv = m_dot(&w, &w, &mut mq).max(0.0).sqrt();
        let dim = q.len();
        let check = dim >= count + 10
            && (dim - last_check >= 10 || dim == max_dim || nv < 1e-12 * a_j.abs());
        if check || dim == n {
            last_check = dim;
            let (theta, s) = tridiagonal_eigen(&alpha, &beta)?;
            // wanted: largest |θ| (nearest the shift)
            let mut order: Vec<usize> = (0..dim).collect();
            order.sort_by(|&a, &b| theta[b].abs().total_cmp(&theta[a].abs()));
            let wanted = &order[..count.min(dim)];
            let converged = wanted.iter().all(|&i| {
                (nv * s[(dim - 1) * dim + i]).abs() <= options.tolerance * theta[i].abs()
            });
            if (converged && wanted.len() == count) || dim == n || nv < 1e-14 {
                let mut modes: Vec<Mode> = wanted
                    .iter()
                    .map(|&i| {
                        let mut shape = vec![0.0; n];
                        for (r, qr) in q.iter().enumerate() {
                            let c = s[r * dim + i];
                            shape.iter_mut().zip(qr).for_each(|(x, y)| *x += c * y);
                        }
                        let w2 = options.shift + 1.0 / theta[i];
                        Mode {
                            frequency_hz: w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                            omega_squared: w2,
                            shape,
                        }
                    })
                    .collect();
                modes.sort_by(|a, b| a.omega_squared.total_cmp(&b.omega_squared));
                if modes.len() < count {
                    return Err(StructureError::NotConverged {
                        what: "Lanczos".into(),
                        iterations: dim,
                        detail: format!("only {} of {count} modes", modes.len()),
                    });
                }
                return Ok(modes);
            }
            if dim >= max_dim {
                return Err(StructureError::NotConverged {
                    what: "Lanczos".into(),
                    iterations: dim,
                    detail: format!("{count} modes not converged to {:e}", options.tolerance),
                });
            }
        }
        beta.push(nv);
        v.clone_from(&w);
    }
}

/// Eigen-decomposition of the symmetric tridiagonal matrix (α on the
/// diagonal, β below it); eigenvectors row-major `s[row·n + col]`.
fn tridiagonal_eigen(alpha: &[f64], beta: &[f64]) -> Result<(Vec<f64>, Vec<f64>), StructureError> {
    let n = alpha.len();
    let t = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        if i == j {
            alpha[i]
        } else if i == j + 1 {
            beta[j]
        } else if j == i + 1 {
            beta[i]
        } else {
            0.0
        }
    });
    let eig =
        t.self_adjoint_eigen(faer::Side::Lower)
            .map_err(|e| StructureError::NotConverged {
                what: "tridiagonal eigenproblem".into(),
                iterations: n,
                detail: format!("{e:?}"),
            })?;
    let vals = eig.S().column_vector();
    let vecs = eig.U();
    let theta: Vec<f64> = (0..n).map(|i| vals[i]).collect();
    let mut s = vec![0.0; n * n];
    for r in 0..n {
        for c in 0..n {
            s[r * n + c] = vecs[(r, c)];
        }
    }
    Ok((theta, s))
}
