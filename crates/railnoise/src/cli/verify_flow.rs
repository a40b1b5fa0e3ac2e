//! `railnoise verify tgv|cavity|cylinder-wake`: the flow solver's verification cases.

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use railnoise_flow::cases::{self, reference};

use railnoise_core::{check_count, check_positive, check_range};

use super::CliResult;

fn bar(len: u64) -> ProgressBar {
    let b = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} ETA {eta} {msg}",
    ) {
        b.set_style(style);
    }
    b
}

#[derive(Args)]
pub struct TgvArgs {
    /// Cells per direction (the box is [−π, π]³).
    #[arg(long, default_value_t = 64)]
    n: usize,
    /// Reynolds number (ν = 1/Re).
    #[arg(long, default_value_t = 1600.0)]
    re: f64,
    /// End time, at most 20 (the span of the DNS reference).
    #[arg(long = "t-end", default_value_t = 10.0)]
    t_end: f64,
    /// Time step.
    #[arg(long, default_value_t = 0.02)]
    dt: f64,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The DNS reference (`tgv_re1600_dns.csv`) ends at t = 19.99: a verification run past it
/// has nothing to be compared with, and a typo in `--t-end` would run for hours.
const TGV_T_END_MAX: f64 = 20.0;

pub fn tgv(a: TgvArgs) -> CliResult {
    check_count("--n", a.n as f64, 4, 1024)?;
    check_positive("--re", a.re)?;
    railnoise_core::check_positive_max("--t-end", a.t_end, TGV_T_END_MAX)?;
    check_range("--dt", a.dt, f64::MIN_POSITIVE, a.t_end)?;
    check_range("--t-end / --dt (steps)", (a.t_end / a.dt).round(), 1.0, 1e6)?;
    let steps = (a.t_end / a.dt).round().max(1.0) as u64;
    let b = bar(steps);
    let r = cases::run_taylor_green_3d(a.n, a.re, a.t_end, a.dt, |s, _| b.set_position(s))?;
    b.finish_and_clear();
    if a.json {
        return super::print_json(&r);
    }
    println!(
        "Taylor–Green Re {} on {}³, dt {}: peak −dK/dt = {:.5} at t = {:.2}; peak 2νΩ = {:.5} at t = {:.2}; \
         {:.2} M cell-steps/s (DNS: 0.012857 at t = 8.97)",
        a.re,
        a.n,
        a.dt,
        r.peak_dissipation,
        r.peak_time,
        r.peak_two_nu_enstrophy,
        r.peak_enstrophy_time,
        r.cell_steps_per_s / 1e6
    );
    Ok(())
}

#[derive(Args)]
pub struct CavityArgs {
    /// Reynolds number (lid speed 1, side 1).
    #[arg(long, default_value_t = 100.0)]
    re: f64,
    /// Cells per side (even).
    #[arg(long, default_value_t = 64)]
    n: usize,
    /// Steady when max |∂u/∂t| falls below this.
    #[arg(long, default_value_t = 1e-5)]
    tol: f64,
    /// Give up at this time (in lid-passage times).
    #[arg(long = "t-max", default_value_t = 200.0)]
    t_max: f64,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn cavity(a: CavityArgs) -> CliResult {
    check_positive("--re", a.re)?;
    check_count("--n", a.n as f64, 4, 2048)?;
    check_positive("--tol", a.tol)?;
    check_positive("--t-max", a.t_max)?;
    let b = bar(1000);
    let r = cases::run_cavity(a.re, a.n, a.tol, a.t_max, |t, res| {
        b.set_position((t / a.t_max * 1000.0) as u64);
        b.set_message(format!("t = {t:.1}, residual {res:.1e}"));
    })?;
    b.finish_and_clear();
    let ghia =
        reference::ghia(reference::GHIA_U, a.re).zip(reference::ghia(reference::GHIA_V, a.re));
    let errors = ghia.map(|(gu, gv)| {
        (
            cases::rms_against(&r.u_centreline, &gu),
            cases::rms_against(&r.v_centreline, &gv),
        )
    });
    let converged = r.residual <= a.tol;
    if !converged {
        tracing::warn!(
            "the cavity did not reach a steady state: residual {:.1e} > --tol {:.1e} at --t-max {}",
            r.residual,
            a.tol,
            a.t_max
        );
    }
    if a.json {
        let mut v = serde_json::to_value(&r)?;
        v["converged"] = converged.into();
        if let Some((eu, ev)) = errors {
            v["ghia_rms_u"] = eu.into();
            v["ghia_rms_v"] = ev.into();
        }
        return super::print_json(&v);
    }
    if converged {
        print!(
            "cavity Re {} on {}²: steady at t = {:.1} (residual {:.1e})",
            a.re, a.n, r.time, r.residual
        );
    } else {
        print!(
            "cavity Re {} on {}²: NOT converged at t = {:.1} (residual {:.1e} > --tol {:.1e}; raise --t-max)",
            a.re, a.n, r.time, r.residual, a.tol
        );
    }
    match errors {
        Some((eu, ev)) => println!(
            "; RMS difference from Ghia et al. (1982): u {eu:.4}, v {ev:.4} (lid velocity 1)"
        ),
        None => println!("; Ghia et al. tabulate Re 100 and 1000 only"),
    }
    Ok(())
}

#[derive(Args)]
pub struct CylinderArgs {
    /// Reynolds number U D / ν.
    #[arg(long, default_value_t = 100.0)]
    pub re: f64,
    /// Cells across the diameter.
    #[arg(long = "cells-per-diameter", default_value_t = 16)]
    pub cells_per_diameter: usize,
    /// Simulated time in D/U (the last half is analysed).
    #[arg(long = "t-end", default_value_t = 100.0)]
    pub t_end: f64,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
}

pub fn cylinder(a: CylinderArgs) -> CliResult {
    check_positive("--re", a.re)?;
    // Fewer than 4 cells across the cylinder resolve no wake (and 1 is a single cell).
    check_count("--cells-per-diameter", a.cells_per_diameter as f64, 4, 256)?;
    check_positive("--t-end", a.t_end)?;
    let b = bar(1000);
    let r = cases::run_cylinder(a.re, a.cells_per_diameter, a.t_end, |t, te| {
        b.set_position((t / te * 1000.0) as u64)
    })?;
    b.finish_and_clear();
    if a.json {
        return super::print_json(&r);
    }
    println!(
        "cylinder Re {} with {} cells per D: St = {:.4}, mean Cd = {:.3}, RMS Cl = {:.3} (t = {:.0} D/U)",
        r.reynolds, r.cells_per_diameter, r.strouhal, r.drag_coefficient, r.lift_rms, r.time
    );
    Ok(())
}
