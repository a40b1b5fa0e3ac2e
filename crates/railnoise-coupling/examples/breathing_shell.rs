//! A structure's surface motion radiated through a non-conforming one-way transfer: a
//! breathing steel shell, its sound field checked against the exact pulsating sphere.
//!
//! The structure is the octant of a shell, outer radius a = 0.5 m, meshed with serendipity
//! hexahedra (hex20, 8 cells per 90°); the air is a Q2 shell a ≤ r ≤ 2a with 6 cells per
//! 90° — its faces on r = a do not match the structure's. The structure moves radially,
//! u = u₀ r̂ with v₀ = iωu₀ = 1 mm/s (as a structural solve would hand it over: nodal
//! displacements). [`OneWayTransfer`] maps that motion onto the air face set, conserving
//! the volume velocity Q = ∫ v·n dS exactly; spherical infinite elements close the air at
//! r = 2a. At ka = 1 the pressure at four points (two in the mesh, two in the
//! infinite-element region, to 17 m) is compared with the exact monopole
//!
//! ```text
//! p(r) = ρc v₀ · ika/(1 + ika) · (a/r) · e^{−ik(r−a)}        (e^{+iωt})
//! ```
//!
//! The program exits non-zero when Q is off by more than 2e-4 (the serendipity faces' area
//! error) or a pressure by more than 1e-3 (relative).
//!
//! `cargo run -p railnoise-coupling --example breathing_shell`

use std::process::ExitCode;

use railnoise_core::{c64, Air, ExactSolution};
use railnoise_coupling::{OneWayTransfer, SurfaceMotion};
use railnoise_fem::{FeSpace, Par};
use railnoise_helmholtz::exact::{Harmonic, PulsatingSphere};
use railnoise_helmholtz::infinite::Envelope;
use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec};
use railnoise_mesh::generate::{spherical_shell, SphereSector};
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
    let a = 0.5;
    let air = Air::default();
    let h = Harmonic::from_ka(&air, 1.0, a)?;
    // the structure: 3 displacement components per node; "outer" faces the air
    let steel = FeSpace::from_mesh(
        &spherical_shell(0.45, a, 8, 1, SphereSector::Octant, CellType::Hex20)?,
        3,
    )?;
    let model = AcousticModel::new(
        fe_space_from_mesh(&spherical_shell(
            a,
            2.0 * a,
            6,
            4,
            SphereSector::Octant,
            CellType::Hex27,
        )?)?,
        ModelSpec {
            air,
            absorption_np_per_m: 0.0,
            admittance: vec![],
            infinite: Some(InfiniteBoundary {
                face_set: "outer".into(),
                envelope: Envelope::Spherical { centre: [0.0; 3] },
                order: 1,
            }),
        },
    )?;
    // built once per pair of meshes; reused for every frequency and load case
    let transfer = OneWayTransfer::for_model(&steel, "outer", &model, "inner")?;

    let v0 = c64::new(1e-3, 0.0);
    let u0 = v0 / c64::new(0.0, h.omega);
    let mut u = vec![c64::new(0.0, 0.0); steel.n_dofs()];
    for (i, p) in steel.nodes().iter().enumerate() {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        for d in 0..3 {
            u[steel.dof(i, d)] = u0 * p[d] / r;
        }
    }
    let source = transfer.source(h.omega, SurfaceMotion::Displacement(&u))?;
    let q_exact = v0 * (4.0 * std::f64::consts::PI * a * a / 8.0);
    let q_err = (source.volume_velocity() - q_exact).norm() / q_exact.norm();
    println!(
        "structure {} DOFs, air {} DOFs, largest gap between the surfaces {:.1e} m",
        steel.n_dofs(),
        model.n_dofs(),
        transfer.max_gap()
    );
    println!(
        "volume velocity {:.6e} m³/s (exact {:.6e}, relative error {q_err:.1e})",
        source.volume_velocity().norm(),
        q_exact.norm()
    );

    let mut solver = model.analysed_solver(Par::Seq)?;
    let sol = model.solve(h.frequency_hz(), &[&source], &mut solver)?;
    let exact = PulsatingSphere::new([0.0; 3], a, h, v0)?;
    let mut worst: f64 = 0.0;
    for x in [
        [0.6, 0.2, 0.3],
        [0.4, 0.4, 0.4],
        [3.0, 2.0, 1.0],
        [10.0, 10.0, 10.0],
    ] {
        let (p, pe) = (model.evaluate(&sol, x)?, exact.value(x));
        let err = (p - pe).norm() / pe.norm();
        worst = worst.max(err);
        let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        println!(
            "r = {r:>6.2} m: |p| {:.4e} Pa, exact {:.4e} Pa, relative error {err:.1e}",
            p.norm(),
            pe.norm()
        );
    }
    Ok(q_err < 2e-4 && worst < 1e-3)
}
