//! Strong coupling on a non-conforming interface: the partitioned (block Gauss–Seidel)
//! fixed point of eq. 2.
//!
//! With the one-way transfer g = G v (air load of the structure's nodal velocity,
//! [`OneWayTransfer`]) in place of the conforming R of [`crate::strong`], eq. 2 reads
//!
//! D(ω) u − Gᵀ p = f_s,   A(ω) p − ω²ρ G u = f_f,
//!
//! D = K + iK_η + iωC − ω²M the structure's dynamic stiffness, A the acoustic operator
//! (infinite elements included), n out of the fluid. Gᵀ is the *adjoint* of the transfer
//! ([`OneWayTransfer::traction`]), not a second interpolation: the discrete power the air
//! receives, pᵀ(ω²ρ G u), and the power the fluid traction does on the structure,
//! (Gᵀp)ᵀ u, come from one matrix, as R and Rᵀ do in the monolithic system. The iteration,
//! from the one-way solution u⁰ = D⁻¹ f_s, p⁰ = A⁻¹(f_f + ω²ρ G u⁰), is
//!
//! u^{k+1} = u⁰ + D⁻¹ Gᵀ p^k,   p^{k+1} = A⁻¹(f_f + ω²ρ G u^{k+1}),
//!
//! one structural and one acoustic solve per iteration with the band's factorisations
//! (new right-hand sides only). The error contracts by the spectral radius of
//! ω²ρ A⁻¹ G D⁻¹ Gᵀ, the fluid loading relative to the structure's dynamic stiffness: for
//! steel in air the first change is 1e-5–7e-4 on the shell and 5e-4–1.2e-3 on the seed's
//! track and wheel, and each iteration gains two to four digits; for the steel shell in water
//! the factor is ≈ 0.2 (n = 0, converges) and above 1 for a mode of n = 1 (diverges). It stops when the relative change of the
//! receiver pressures and of the structure's surface displacement (the DOFs the transfers
//! read) both fall below [`PartitionedOptions::tolerance`]; a change that keeps growing, or
//! no convergence within [`PartitionedOptions::max_iterations`], is
//! [`CouplingError::PartitionedNotConverged`] (heavy fluid: use the monolithic
//! [`crate::strong::StrongCoupling`] on a conforming interface).

use railnoise_core::c64;

use crate::error::{check_range, CouplingError};
use crate::one_way::OneWayTransfer;

/// Default of [`PartitionedOptions::tolerance`].
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// Default of [`PartitionedOptions::max_iterations`].
pub const DEFAULT_MAX_ITERATIONS: usize = 30;

/// Options of [`fixed_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartitionedOptions {
    /// Relative change of the receiver pressures and of the surface displacement below which
    /// the iteration stops. Range [1e-14, 1e-2].
    pub tolerance: f64,
    /// Iterations (structure + air solves after the one-way solution) at most. Range 1..=1000.
    pub max_iterations: usize,
}

impl Default for PartitionedOptions {
    fn default() -> Self {
        PartitionedOptions {
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

impl PartitionedOptions {
    /// Check the ranges; the error names the option.
    pub fn check(&self) -> Result<(), CouplingError> {
        check_range("tolerance", self.tolerance, 1e-14, 1e-2)?;
        check_range("max_iterations", self.max_iterations as f64, 1.0, 1000.0)?;
        Ok(())
    }
}

/// One structural body of the coupled problem: its one-way displacement and the transfers
/// of its wetted face sets.
pub struct Body<'a> {
    /// The one-way (in vacuo, contact-loaded) full displacement u⁰, m.
    pub one_way: Vec<c64>,
    /// The transfers from its face sets to the air (the traction sums over them).
    pub transfers: Vec<&'a OneWayTransfer>,
}

/// The air's answer to the bodies' displacements.
pub struct AirState<S> {
    /// The total acoustic solution's nodal pressures (the traction's input), Pa.
    pub pressure: Vec<c64>,
    /// The total pressure at the receivers (the convergence measure), Pa.
    pub receivers: Vec<c64>,
    /// Whatever else the caller keeps of the solve (per-component solutions).
    pub extra: S,
}

/// The converged partitioned solution.
pub struct Partitioned<S> {
    /// Full displacement per body, m.
    pub displacements: Vec<Vec<c64>>,
    /// The last air solve.
    pub air: AirState<S>,
    /// Iterations after the one-way solution (each one structure and one air solve).
    pub iterations: usize,
    /// The relative change of each iteration.
    pub changes: Vec<f64>,
}

fn rel_change(new: &[c64], old: &[c64]) -> f64 {
    let (mut d, mut n) = (0.0, 0.0);
    for (a, b) in new.iter().zip(old) {
        d += (*a - *b).norm_sqr();
        n += a.norm_sqr();
    }
    if n > 0.0 {
        (d / n).sqrt()
    } else if d > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// The block Gauss–Seidel fixed point (module docs). `air(u)` solves the acoustic problem for
/// the bodies' full displacements `u` (the sources through the same transfers, the band's
/// factorisation); `structure(b, f)` returns D⁻¹ f for body `b` and the nodal force `f` (full
/// DOFs, N), the body's factorised dynamic stiffness. Iterate 0 is `air` of the one-way
/// displacements; the result has at least one iteration.
pub fn fixed_point<S, E: From<CouplingError>>(
    options: &PartitionedOptions,
    bodies: &[Body<'_>],
    mut air: impl FnMut(&[Vec<c64>]) -> Result<AirState<S>, E>,
    mut structure: impl FnMut(usize, &[c64]) -> Result<Vec<c64>, E>,
) -> Result<Partitioned<S>, E> {
    options.check()?;
    let surface: Vec<Vec<usize>> = bodies
        .iter()
        .map(|b| {
            let mut d: Vec<usize> = b
                .transfers
                .iter()
                .flat_map(|t| t.structure_surface_dofs())
                .collect();
            d.sort_unstable();
            d.dedup();
            d
        })
        .collect();
    let gather = |u: &[Vec<c64>]| -> Vec<c64> {
        surface
            .iter()
            .zip(u)
            .flat_map(|(d, u)| d.iter().map(|&i| u.get(i).copied().unwrap_or_default()))
            .collect()
    };
    let mut u: Vec<Vec<c64>> = bodies.iter().map(|b| b.one_way.clone()).collect();
    let mut state = air(&u)?;
    let mut changes = Vec::new();
    for k in 1..=options.max_iterations {
        let mut next = Vec::with_capacity(bodies.len());
        for (bi, b) in bodies.iter().enumerate() {
            let mut f = vec![c64::new(0.0, 0.0); b.one_way.len()];
            for t in &b.transfers {
                let ft = t.traction(&state.pressure)?;
                if ft.len() != f.len() {
                    return Err(CouplingError::FieldLength {
                        what: format!("one-way displacement of body {bi}"),
                        expected: ft.len(),
                        got: f.len(),
                    }
                    .into());
                }
                f.iter_mut().zip(&ft).for_each(|(a, b)| *a += *b);
            }
            let du = structure(bi, &f)?;
            if du.len() != f.len() {
                return Err(CouplingError::FieldLength {
                    what: format!("structural response of body {bi}"),
                    expected: f.len(),
                    got: du.len(),
                }
                .into());
            }
            next.push(b.one_way.iter().zip(&du).map(|(a, b)| *a + *b).collect());
        }
        let new_state = air(&next)?;
        let change = rel_change(&new_state.receivers, &state.receivers)
            .max(rel_change(&gather(&next), &gather(&u)));
        changes.push(change);
        u = next;
        state = new_state;
        if change < options.tolerance {
            return Ok(Partitioned {
                displacements: u,
                air: state,
                iterations: k,
                changes,
            });
        }
        let n = changes.len();
        let growing = n >= 3 && changes[n - 1] > changes[n - 2] && changes[n - 2] > changes[n - 3];
        if !change.is_finite() || growing || k == options.max_iterations {
            return Err(CouplingError::PartitionedNotConverged {
                iterations: k,
                max_iterations: options.max_iterations,
                change,
                tolerance: options.tolerance,
                diverging: !change.is_finite() || growing,
            }
            .into());
        }
    }
    // max_iterations ≥ 1 (checked): the loop returns
    Err(CouplingError::PartitionedNotConverged {
        iterations: 0,
        max_iterations: options.max_iterations,
        change: f64::NAN,
        tolerance: options.tolerance,
        diverging: false,
    }
    .into())
}
