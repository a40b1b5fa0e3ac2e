//! The point receptance of a user's beam on springs: an infinite Euler–Bernoulli rail on
//! discrete pads, by the periodic-cell finite elements, checked against the closed form.
//!
//! One support bay [−L/2, L/2] is meshed with Hermite cubic beam elements, the pad a spring
//! and dashpot at its middle node; the cell is condensed to its faces per frequency and the
//! infinite track's response to a load above a support follows from the semi-infinite
//! condensation (no truncation, no absorbing ends). The closed form is the Floquet
//! solution: the free-beam Green's function summed over the lattice of supports,
//!
//! ```text
//! G(x) = −(i e^{−ik|x|} + e^{−k|x|}) / (4EI*k³),   k⁴ = ω²m/EI*,   EI* = EI(1 + iη)
//! ```
//!
//! the Bloch response w_κ(x) in closed form, and a(0) = (L/2π)∫ w_κ(0) dκ over the
//! Brillouin zone (2¹⁴ trapezoid points, spectrally accurate for a periodic integrand).
//! The program exits non-zero when the two differ by more than 1e-4 (relative) at any
//! frequency.
//!
//! `cargo run -p railnoise-structure --example beam_on_springs`

use std::f64::consts::PI;
use std::process::ExitCode;

use railnoise_core::c64;
use railnoise_structure::{PeriodicBeam, StructureError};

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<bool, StructureError> {
    // the user's track: a 54 kg/m rail on 150 MN/m pads every 0.6 m
    let beam = PeriodicBeam {
        bending_stiffness: 2.1e11 * 2.35e-5,
        mass_per_length: 54.8,
        loss_factor: 0.02,
        support_stiffness: 1.5e8,
        support_damping: 2e4,
        span: 0.6,
    };
    let elements = 16;
    let cell = beam.cell(elements)?;
    // w of the support node (node elements/2; DOFs (w, θ) per node)
    let support_w = elements;
    let mut load = vec![c64::new(0.0, 0.0); cell.n_dofs()];
    load[support_w] = c64::new(1.0, 0.0);
    let loads = [load];
    println!(
        "{:>7} {:>12} {:>9} {:>12} {:>9}",
        "Hz", "|a| FE m/N", "phase °", "closed form", "rel err"
    );
    let mut worst: f64 = 0.0;
    for f in [50.0, 200.0, 500.0, 1000.0, 2000.0, 4000.0] {
        let condensed = cell.condense(f, &loads)?;
        let field = cell.infinite(&condensed, 0)?;
        let a_fe = cell.span_response(&condensed, &field, 0, 0)?[support_w];
        let np = 1 << 14;
        let a_exact = (0..np)
            .map(|j| {
                let kappa = (-PI + 2.0 * PI * j as f64 / np as f64) / beam.span;
                beam.bloch_response(f, kappa, 0.0, 0.0)
            })
            .sum::<c64>()
            / np as f64;
        let err = (a_fe - a_exact).norm() / a_exact.norm();
        worst = worst.max(err);
        println!(
            "{f:>7} {:>12.4e} {:>9.1} {:>12.4e} {err:>9.1e}",
            a_fe.norm(),
            a_fe.arg().to_degrees(),
            a_exact.norm()
        );
    }
    println!("worst relative error {worst:.1e} (Hermite cubics, {elements} per span)");
    Ok(worst < 1e-4)
}
