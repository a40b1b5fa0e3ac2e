//! `railnoise verify quadrupole|vortex-pair`: the Lighthill chain against exact solutions.

use clap::Args;
use railnoise_lighthill::verify::{self, QuadrupoleOptions, VortexPairOptions};

use super::CliResult;

#[derive(Args)]
pub struct QuadrupoleArgs {
    /// kσ of the Gaussian quadrupole T_ij = A_ij exp(−r²/σ²) (σ = 0.1 m).
    #[arg(long = "k-sigma", default_value_t = 1.0)]
    k_sigma: f64,
    /// FE (Q2) cells per σ at the centre of the ball octant.
    #[arg(long = "cells-per-sigma", default_value_t = 3.0)]
    cells_per_sigma: f64,
    /// Source-grid cells per σ (T̂ is sampled there, differentiated and interpolated).
    #[arg(long = "grid-cells-per-sigma", default_value_t = 8.0)]
    grid_cells_per_sigma: f64,
    /// Radius of the FE ball (base of the infinite elements), in σ.
    #[arg(long = "radius-sigmas", default_value_t = 3.5)]
    radius_sigmas: f64,
    /// Radial order of the infinite elements (1..=10).
    #[arg(long = "ie-order", default_value_t = 4)]
    ie_order: usize,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn quadrupole(a: QuadrupoleArgs) -> CliResult {
    let r = verify::quadrupole(&QuadrupoleOptions {
        sigma: 0.1,
        k_sigma: a.k_sigma,
        radius_sigmas: a.radius_sigmas,
        cells_per_sigma: a.cells_per_sigma,
        grid_cells_per_sigma: a.grid_cells_per_sigma,
        ie_order: a.ie_order,
    })?;
    if a.json {
        return super::print_json(&r);
    }
    super::print_text(&format!(
        "Gaussian quadrupole, kσ = {} ({:.1} Hz), {} DOFs, {} source points: far field (50σ) \
         rel. error {:.3e}, directivity max error {:.3} dB, near field (5σ) {:.3e}; \
         mapping {:.2} s, rhs {:.3} s, solve {:.2} s\n",
        a.k_sigma,
        r.frequency_hz,
        r.ndof,
        r.source_points,
        r.rel_error_far_field,
        r.directivity_max_error_db,
        r.rel_error_near,
        r.mapping_s,
        r.rhs_s,
        r.solve_s
    ))
}

#[derive(Args)]
pub struct VortexPairArgs {
    /// kr₀ of the radiated wave (sets the circulation Γ = kr₀·2πr₀c; r₀ = 0.05 m).
    #[arg(long = "k-r0", default_value_t = 0.1)]
    k_r0: f64,
    /// Lamb–Oseen core radius over r₀.
    #[arg(long = "core-ratio", default_value_t = 0.3)]
    core_ratio: f64,
    /// Source-grid cells per r₀.
    #[arg(long = "grid-cells-per-r0", default_value_t = 8.0)]
    grid_cells_per_r0: f64,
    /// FE (Q2) cells per r₀ at the centre of the disk.
    #[arg(long = "cells-per-r0", default_value_t = 3.0)]
    cells_per_r0: f64,
    /// Half-width of the source box, in r₀.
    #[arg(long = "source-half-width", default_value_t = 12.0)]
    source_half_width: f64,
    /// Tapered fraction of the source box at each end (0..=0.5).
    #[arg(long, default_value_t = 0.25)]
    taper: f64,
    /// Welch blocks (50 % overlap, 4 periods each).
    #[arg(long, default_value_t = 3)]
    blocks: usize,
    /// Radial order of the cylindrical infinite elements (1..=10).
    #[arg(long = "ie-order", default_value_t = 8)]
    ie_order: usize,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn vortex_pair(a: VortexPairArgs) -> CliResult {
    let d = VortexPairOptions::default();
    let r = verify::vortex_pair(&VortexPairOptions {
        k_r0: a.k_r0,
        core_ratio: a.core_ratio,
        grid_cells_per_r0: a.grid_cells_per_r0,
        cells_per_r0: a.cells_per_r0,
        source_half_width: a.source_half_width,
        acoustic_radius: (a.source_half_width * 14.0 / 12.0).max(d.acoustic_radius),
        taper: a.taper,
        blocks: a.blocks,
        ie_order: a.ie_order,
        ..d
    })?;
    if a.json {
        return super::print_json(&r);
    }
    super::print_text(&format!(
        "co-rotating Lamb–Oseen pair, kr0 = {}, M = {:.3}, tone {:.2} Hz, {} DOFs, {} source cells: \
         rel. error {:.3e}, level error {:.3} dB, band factorisation − per-bin {:+.3} dB; \
         accumulate {:.2} s, solve {:.2} s\n",
        a.k_r0,
        r.mach,
        r.frequency_hz,
        r.ndof,
        r.source_cells,
        r.rel_error,
        r.level_error_db,
        r.band_approximation_db,
        r.accumulate_s,
        r.solve_s
    ))
}
