//! `railnoise verify piston`: the structure–air coupling (railnoise-coupling)
//! against exact solutions.

use clap::Args;
use railnoise_coupling::piston::{self, PistonOptions};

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
