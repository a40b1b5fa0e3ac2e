//! `railnoise verify sphere|dipole-sphere|cylinder|image-source`: the
//! acoustic solver (FE + Astley–Leis infinite elements) against exact
//! radiation fields.

use clap::Args;
use railnoise_helmholtz::verify::{run_with_export, Case, CellShape, VerifyOptions};

use super::CliResult;

#[derive(Args)]
pub struct AcousticArgs {
    /// ka: wavenumber times the body radius (a = 0.5 m).
    #[arg(long, default_value_t = 2.0)]
    ka: f64,
    /// FE order: 1 (P1/Q1) or 2 (P2/Q2).
    #[arg(long, default_value_t = 2)]
    order: usize,
    /// Radial order of the infinite elements, 1..=10 (default: sphere 1, dipole 2, others 10).
    #[arg(long = "ie-order")]
    ie_order: Option<usize>,
    /// Elements per wavelength of the FE mesh.
    #[arg(long = "elements-per-wavelength", default_value_t = 6.0)]
    elements_per_wavelength: f64,
    /// Outer radius of the FE domain, in body radii.
    #[arg(long = "outer-radius", default_value_t = 2.0)]
    outer_radius: f64,
    /// Cell shape: hex or tet.
    #[arg(long, default_value = "hex", value_parser = ["hex", "tet"])]
    cell: String,
    /// Mesh the whole body instead of the symmetric sector.
    #[arg(long)]
    full: bool,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
    /// Write the assembled system (K, C, M, right-hand side, solution) as Matrix Market
    /// files with a manifest.json to this directory.
    #[arg(long = "export-matrix", value_name = "DIR")]
    pub export_matrix: Option<std::path::PathBuf>,
}

pub fn run_case(case: Case, a: AcousticArgs) -> CliResult {
    let opts = VerifyOptions {
        ka: a.ka,
        order: a.order,
        ie_order: a.ie_order,
        elements_per_wavelength: a.elements_per_wavelength,
        outer_radius: a.outer_radius,
        cell: if a.cell == "tet" {
            CellShape::Tet
        } else {
            CellShape::Hex
        },
        full: a.full,
    };
    let r = run_with_export(case, &opts, a.export_matrix.as_deref())?;
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "{}: ka {}, order {}, IE order {}, {} DOFs: relative L2 error {:.3e}, receivers (10a, 50a) {:.3e}, \
             Kirchhoff–Helmholtz {:.3e}; assemble {:.3} s, solve {:.3} s",
            r.case,
            r.ka,
            r.order,
            r.ie_order,
            r.ndof,
            r.rel_l2_error,
            r.max_rel_error_at_receivers,
            r.max_rel_error_kirchhoff_helmholtz,
            r.assemble_s,
            r.solve_s
        );
    }
    Ok(())
}
