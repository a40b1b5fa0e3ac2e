//! From velocity snapshots to the radiated sound: a user's oscillating flow through the
//! whole Lighthill chain, checked against the closed-form quadrupole.
//!
//! The "flow" is a Gaussian blob of axial velocity oscillating in time (a stand-in for LES
//! snapshots, so the answer is known):
//!
//! ```text
//! u_x(x, t) = V e^{−r²/σ_u²} cos(Ωt),   u_y = u_z = 0
//! T_xx = ρ₀u_x² = ½ρ₀V² e^{−r²/σ²} (1 + cos 2Ωt),   σ = σ_u/√2
//! ```
//!
//! so Lighthill's tensor has a tone at f = 2Ω/2π of amplitude A = ½ρ₀V² and a Gaussian
//! shape. 32 snapshots per Welch block go through [`LighthillAccumulator`] (Hann window; a
//! tone at a bin centre appears there with the power amplitude √(2/3)·A); the block's
//! spectrum at that bin becomes a weak-form volume source on an FE ball octant (Q2, the
//! symmetry planes rigid, infinite elements of order 4 beyond r = 3σ) through
//! [`SourceMapping`]. The pressure at 50σ in 15 directions is compared with
//! √(2/3)·`exact::gaussian_quadrupole` (kσ = 1). The program exits non-zero when the
//! largest difference exceeds 2 % of the largest exact value.
//!
//! `cargo run -p railnoise-lighthill --example pulsating_jet`

use std::f64::consts::PI;
use std::process::ExitCode;
use std::sync::Arc;

use railnoise_core::{c64, Air};
use railnoise_flow::Grid;
use railnoise_helmholtz::infinite::Envelope;
use railnoise_lighthill::domain::{ball_octant, graded_points, AcousticDomain};
use railnoise_lighthill::exact::gaussian_quadrupole;
use railnoise_lighthill::{LighthillAccumulator, SourceMapping, SourceRegion, WelchPlan};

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

fn run() -> Result<bool, Box<dyn std::error::Error>> {
    let air = Air::default();
    let (sigma, v) = (0.1, 5.0);
    let sigma_u = sigma * 2f64.sqrt();
    let k = 1.0 / sigma;
    let f = k * air.speed_of_sound / (2.0 * PI);
    let omega_u = PI * f; // u oscillates at f/2, T at f
                          // Welch plan: 32 samples a block, the tone in bin 4
    let (n_block, bin) = (32, 4);
    let dt = bin as f64 / (n_block as f64 * f);
    let plan = WelchPlan::new(n_block, 0.5, dt, vec![bin], 1)?;

    // the "LES" grid: 6 cells per σ over the octant and two cells beyond its planes
    let radius = 3.0 * sigma;
    let h = sigma / 6.0;
    let n = ((radius + 3.0 * h) / h).ceil() as usize;
    let grid = Grid::uniform([n; 3], [-2.0 * h; 3], [n as f64 * h; 3])?;
    let region = SourceRegion::from_box(&grid, [-2.0 * h; 3], [radius + 2.0 * h; 3], 0.0)?;
    let mut acc = LighthillAccumulator::new(plan.clone(), region.clone(), 0, 1 << 30)?;
    let centres: Vec<[f64; 3]> = (0..n * n * n)
        .map(|c| {
            let (i, j, l) = (c % n, (c / n) % n, c / (n * n));
            [i, j, l].map(|m| -2.0 * h + (m as f64 + 0.5) * h)
        })
        .collect();
    let mut velocity = vec![[0.0; 3]; centres.len()];
    for s in 0..plan.samples_for(1) {
        let t = s as f64 * dt;
        for (u, x) in velocity.iter_mut().zip(&centres) {
            let r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
            u[0] = v * (-r2 / (sigma_u * sigma_u)).exp() * (omega_u * t).cos();
        }
        acc.record(t, &velocity, air.density)?;
    }
    let blocks = acc.into_blocks();
    let spectrum = &blocks.first().ok_or("no finished Welch block")?.spectra[0];

    // the acoustic side: an FE ball octant with infinite elements, and the mapping onto it
    let points = graded_points(radius, 0.6 * radius, sigma / 2.0, 1.25, sigma, false);
    let mut domain = AcousticDomain::new(
        &ball_octant(radius, &points)?,
        air,
        Envelope::Spherical { centre: [0.0; 3] },
        4,
    )?;
    let mapping = Arc::new(SourceMapping::new(domain.model().space(), region, None)?);
    let source = mapping.source(spectrum)?;
    domain.factorise(f)?;
    let sol = domain.solve(2.0 * PI * f, &source)?;

    let a = 0.5 * air.density * v * v;
    let a_ij = [[a, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
    let r = 50.0 * sigma;
    let mut dirs = vec![[0.0, 0.0, 1.0]];
    for it in 1..=4 {
        for ip in 0..=4 {
            let (th, ph) = (PI / 8.0 * it as f64, PI / 8.0 * ip as f64);
            dirs.push([th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()]);
        }
    }
    let xs: Vec<[f64; 3]> = dirs.iter().map(|d| d.map(|c| c * r)).collect();
    let p = domain.evaluate(&sol, &xs)?;
    let exact: Vec<c64> = xs
        .iter()
        .map(|x| (2.0f64 / 3.0).sqrt() * gaussian_quadrupole(a_ij, sigma, k, *x))
        .collect();
    let e_max = exact.iter().map(|e| e.norm()).fold(0.0, f64::max);
    let worst = p
        .iter()
        .zip(&exact)
        .map(|(p, e)| (p - e).norm())
        .fold(0.0, f64::max)
        / e_max;
    println!(
        "tone {f:.1} Hz (kσ = 1), {} LES cells, {} acoustic DOFs",
        centres.len(),
        domain.model().n_dofs()
    );
    println!("{:>8} {:>12} {:>12}", "θ °", "|p| Pa", "exact Pa");
    for (d, (p, e)) in dirs.iter().zip(p.iter().zip(&exact)).step_by(5) {
        println!(
            "{:>8.1} {:>12.4e} {:>12.4e}",
            d[2].acos().to_degrees(),
            p.norm(),
            e.norm()
        );
    }
    println!("far field at 50σ: largest difference {worst:.2e} of the largest exact value");
    Ok(worst < 0.02)
}
