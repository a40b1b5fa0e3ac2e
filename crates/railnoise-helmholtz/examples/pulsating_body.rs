//! A pulsating body in free field, closed by Astley–Leis infinite elements, and its far field.
//!
//! The body is a sphere of radius a = 0.2 m pulsating with a uniform normal velocity
//! v0 = 1 mm/s at 850 Hz (ka ≈ 3.1) in air. The FE domain is the octant of the shell
//! a ≤ r ≤ 2a (quadratic hexahedra, 8 per wavelength) with infinite elements on r = 2a; the
//! three symmetry planes are natural (rigid) boundaries. The pressure is evaluated at 1, 5 and
//! 25 m — in the infinite-element region, where there is no mesh — and compared with the exact
//! monopole field
//!
//! ```text
//! p(r) = ρc v0 · ika/(1 + ika) · (a/r) · e^{−ik(r−a)}        (e^{+iωt})
//! ```
//!
//! The program exits non-zero when the error exceeds 1 %.
//!
//! `cargo run --release -p railnoise-helmholtz --example pulsating_body`

use std::process::ExitCode;

use railnoise_core::{c64, Air};
use railnoise_fem::{AcousticSource, Par};
use railnoise_helmholtz::infinite::Envelope;
use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec};
use railnoise_helmholtz::sources::NormalVelocity;
use railnoise_mesh::generate::{cells_for_arc, spherical_shell, SphereSector};
use railnoise_mesh::CellType;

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
    let (a, r_out, f, v0) = (0.2, 0.4, 850.0, 1e-3);
    let air = Air::default();
    let k = 2.0 * std::f64::consts::PI * f / air.speed_of_sound;
    let h = (2.0 * std::f64::consts::PI / k) / 8.0;
    // the body: octant of a spherical shell, faces "inner" (the body) and "outer" (the IE face)
    let nq = cells_for_arc(r_out, std::f64::consts::FRAC_PI_2, h)?;
    let nr = ((r_out - a) / h).ceil() as usize;
    let mesh = spherical_shell(a, r_out, nq, nr, SphereSector::Octant, CellType::Hex27)?;
    let spec = ModelSpec {
        air,
        absorption_np_per_m: 0.0,
        admittance: vec![],
        infinite: Some(InfiniteBoundary {
            face_set: "outer".into(),
            envelope: Envelope::Spherical { centre: [0.0; 3] },
            order: 2,
        }),
    };
    let model = AcousticModel::new(fe_space_from_mesh(&mesh)?, spec)?;
    // v_n is along the normal out of the fluid, i.e. into the body: −v0 for an outward pulsation
    let body = NormalVelocity {
        face_set: "inner".into(),
        density: air.density,
        velocity: move |_x: [f64; 3], _n: [f64; 3]| c64::new(-v0, 0.0),
    };
    let sources: [&dyn AcousticSource; 1] = [&body];
    let mut solver = model.analysed_solver(Par::rayon(0))?;
    let sol = model.solve(f, &sources, &mut solver)?;
    println!(
        "pulsating sphere a = {a} m, {f} Hz (ka = {:.2}): {} DOFs",
        k * a,
        model.n_dofs()
    );
    let ika = c64::new(0.0, k * a);
    let mut worst: f64 = 0.0;
    for r in [1.0, 5.0, 25.0] {
        let d = r / 3f64.sqrt();
        let p = model.evaluate(&sol, [d, d, d])?;
        let exact = air.density * air.speed_of_sound * v0 * ika / (1.0 + ika)
            * (a / r)
            * c64::new(0.0, -k * (r - a)).exp();
        let e = (p - exact).norm() / exact.norm();
        worst = worst.max(e);
        println!(
            "r = {r:>4} m: |p| = {:.4e} Pa (exact {:.4e}), relative error {e:.2e}",
            p.norm(),
            exact.norm()
        );
    }
    let ok = worst < 1e-2;
    println!(
        "{}: worst relative error {worst:.2e} (limit 1e-2)",
        if ok { "ok" } else { "MISMATCH" }
    );
    Ok(ok)
}
