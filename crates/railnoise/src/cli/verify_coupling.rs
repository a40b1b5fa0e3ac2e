//! `railnoise verify piston|shell`: the structure–air coupling
//! (railnoise-coupling) against exact solutions.

use clap::Args;
use railnoise_coupling::piston::{self, PistonOptions};
use railnoise_coupling::shell::{self, Fluid, ShellOptions};

use super::CliResult;

#[derive(Args)]
pub struct PistonArgs {
    /// ka: wavenumber times the piston radius (a = 0.1 m), (0, 10].
    #[arg(long, default_value_t = 2.0)]
    ka: f64,
    /// Elements per wavelength on the outer sphere (element size λ/E, at most a/2).
    #[arg(long = "elements-per-wavelength", default_value_t = 8.0)]
    elements_per_wavelength: f64,
    /// Outer radius of the FE domain, in piston radii, [1.25, 10].
    #[arg(long = "outer-radius", default_value_t = 1.5)]
    outer_radius: f64,
    /// Radial order of the infinite elements, 1..=10.
    #[arg(long = "ie-order", default_value_t = 8)]
    ie_order: usize,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// Baffled circular piston, velocity transferred from a non-conforming disc.
pub fn piston(a: PistonArgs) -> CliResult {
    let r = piston::run(&PistonOptions {
        ka: a.ka,
        elements_per_wavelength: a.elements_per_wavelength,
        outer_radius: a.outer_radius,
        ie_order: a.ie_order,
    })?;
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "baffled piston: ka {}, {} DOFs ({} cells, {} per 45°), IE order {}: on-axis relative \
             error {:.3e} (FE region {:.3e}, IE region {:.3e}); volume-velocity defect {:.1e}; \
             assemble {:.3} s, transfer {:.3} s, solve {:.3} s",
            r.options.ka,
            r.dofs,
            r.cells,
            r.cells_per_octant_arc,
            r.options.ie_order,
            r.rel_error_on_axis,
            r.rel_error_fe,
            r.rel_error_ie,
            r.volume_velocity_defect,
            r.assemble_s,
            r.transfer_s,
            r.solve_s
        );
    }
    Ok(())
}

#[derive(Args)]
pub struct ShellArgs {
    /// The fluid outside the shell: air (ρ 1.225, c 340) or water (ρ 1000, c 1500).
    #[arg(long, default_value = "air", value_parser = ["air", "water"])]
    fluid: String,
    /// Circumferential mode: 0 (breathing, uniform inner pressure) or 1 (first oscillating
    /// mode, inner pressure p cos θ).
    #[arg(long, default_value_t = 0)]
    mode: usize,
    /// ka in the fluid (a = 0.5 m), (0, 6].
    #[arg(long, default_value_t = 2.0)]
    ka: f64,
    /// Elements per wavelength in the fluid (element size λ/E, at most a/4).
    #[arg(long = "elements-per-wavelength", default_value_t = 8.0)]
    elements_per_wavelength: f64,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// Fluid-loaded steel spherical shell, strong u–p coupling against the exact solution.
pub fn shell(a: ShellArgs) -> CliResult {
    let r = shell::run(&ShellOptions {
        fluid: if a.fluid == "water" {
            Fluid::Water
        } else {
            Fluid::Air
        },
        mode: a.mode,
        ka: a.ka,
        elements_per_wavelength: a.elements_per_wavelength,
    })?;
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "spherical shell in {}, mode {}, ka {} ({:.1} Hz), {} DOFs: relative error {:.3e} \
             (u_r {:.3e}, pressure {:.3e}); fluid loading p(a)/p_in {:.3e}; assemble {:.3} s, \
             solve {:.3} s",
            a.fluid,
            r.options.mode,
            r.options.ka,
            r.frequency_hz,
            r.dofs,
            r.rel_error,
            r.rel_error_displacement,
            r.rel_error_pressure,
            r.fluid_loading,
            r.assemble_s,
            r.solve_s
        );
    }
    Ok(())
}
