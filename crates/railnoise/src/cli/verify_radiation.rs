//! `railnoise verify point-over-plane --method 2.5d` and
//! `railnoise verify axisymmetric-sphere --order N`: the reduced radiation
//! models (2.5D cross-section per axial wavenumber, axisymmetric meridian per
//! circumferential order) against exact solutions.

use clap::Args;
use railnoise_helmholtz::axisymmetric::{sphere, SphereOptions};
use railnoise_helmholtz::two_half_d::{point_over_plane, PointOverPlaneOptions};

use super::CliResult;

#[derive(Args)]
pub struct PointOverPlaneArgs {
    /// Method: 2.5d (2-D FE + infinite elements per axial wavenumber, inverse transform in κ).
    #[arg(long, default_value = "2.5d", value_parser = ["2.5d"])]
    method: String,
    /// Frequency, Hz.
    #[arg(long, default_value_t = 250.0)]
    frequency: f64,
    /// P2 elements per wavelength.
    #[arg(long = "elements-per-wavelength", default_value_t = 8.0)]
    elements_per_wavelength: f64,
    /// Radial order of the 2-D infinite elements, 1..=10.
    #[arg(long = "ie-order", default_value_t = 6)]
    ie_order: usize,
    /// Axial wavenumbers on [0, k] (Gauss points in θ, κ = k cos θ); half as many on the evanescent tail.
    #[arg(long = "kappa-points", default_value_t = 48)]
    kappa_points: usize,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn point_over_plane_cmd(a: PointOverPlaneArgs) -> CliResult {
    let _ = a.method;
    let opts = PointOverPlaneOptions {
        frequency_hz: a.frequency,
        elements_per_wavelength: a.elements_per_wavelength,
        ie_order: a.ie_order,
        n_propagating: a.kappa_points,
        n_evanescent: a.kappa_points.div_ceil(3),
        ..Default::default()
    };
    let r = point_over_plane(&opts)?;
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "point over a rigid plane, 2.5D at {} Hz: {} DOFs per 2-D problem, {} axial wavenumbers: \
             relative error {:.3e} (κ rule alone {:.3e}, 2-D FE per κ {:.3e}); assemble {:.3} s, solve {:.3} s",
            a.frequency,
            r.ndof,
            r.n_kappa,
            r.rel_error,
            r.kappa_rule_error,
            r.fe_error_kappa,
            r.assemble_s,
            r.solve_s
        );
    }
    Ok(())
}

#[derive(Args)]
pub struct AxisymmetricSphereArgs {
    /// Circumferential order n: the sphere vibrates as P_n^n(cos θ) cos nφ (0: breathing).
    #[arg(long, default_value_t = 0)]
    order: usize,
    /// ka: wavenumber times the sphere radius (a = 0.5 m).
    #[arg(long, default_value_t = 2.0)]
    ka: f64,
    /// P2 elements per wavelength.
    #[arg(long = "elements-per-wavelength", default_value_t = 8.0)]
    elements_per_wavelength: f64,
    /// Envelope radius in sphere radii.
    #[arg(long = "outer-radius", default_value_t = 2.0)]
    outer_radius: f64,
    /// Radial order of the infinite elements (default n + 1, exact for h_n).
    #[arg(long = "ie-order")]
    ie_order: Option<usize>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn axisymmetric_sphere_cmd(a: AxisymmetricSphereArgs) -> CliResult {
    let r = sphere(&SphereOptions {
        order: a.order,
        ka: a.ka,
        outer_radius: a.outer_radius,
        elements_per_wavelength: a.elements_per_wavelength,
        ie_order: a.ie_order,
    })?;
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "axisymmetric sphere, order {}, ka {}: {} DOFs, IE order {}: relative error {:.3e} \
             (nodal L2 {:.3e}, receivers at 10a and 50a {:.3e}); assemble {:.3} s, solve {:.3} s",
            r.order,
            a.ka,
            r.ndof,
            r.ie_order,
            r.rel_error,
            r.rel_l2_error,
            r.max_rel_error_at_receivers,
            r.assemble_s,
            r.solve_s
        );
    }
    Ok(())
}
