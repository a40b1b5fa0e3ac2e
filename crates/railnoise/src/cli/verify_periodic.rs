//! `railnoise verify periodic-beam`: the periodic (Floquet–Bloch) cell FE of
//! an Euler–Bernoulli beam on point springs against its closed-form Floquet
//! solution.

use clap::Args;
use railnoise_structure::{verify_periodic_beam, PeriodicBeam};

use super::CliResult;

#[derive(Args)]
pub struct PeriodicBeamArgs {
    /// Hermite beam elements per span (even).
    #[arg(long, default_value_t = 64)]
    elements: usize,
    /// Frequencies, Hz.
    #[arg(long = "freq", num_args = 1.., default_values_t = [100.0, 300.0, 600.0, 1000.0, 1500.0, 2500.0])]
    freq: Vec<f64>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn periodic_beam(a: PeriodicBeamArgs) -> CliResult {
    let beam = PeriodicBeam::default();
    let r = verify_periodic_beam(&beam, a.elements, &a.freq)?;
    if a.json {
        super::print_json(&r)
    } else {
        println!(
            "periodic EB beam (EI {:.4e} N·m², m {} kg/m, η {}, k {:.3e} N/m, c {:.3e} N·s/m, \
             L {} m), {} elements per span",
            beam.bending_stiffness,
            beam.mass_per_length,
            beam.loss_factor,
            beam.support_stiffness,
            beam.support_damping,
            beam.span,
            r.elements
        );
        println!(
            "  Bloch response (5 κ × 2 load positions): {:.3e}",
            r.response_rel_error
        );
        println!(
            "  cos κL of both wave pairs:              {:.3e}",
            r.dispersion_rel_error
        );
        println!(
            "  infinite-beam point receptance:         {:.3e}",
            r.infinite_rel_error
        );
        println!(
            "  max relative error:                     {:.3e}",
            r.max_rel_error
        );
        Ok(())
    }
}
