//! Verification against exact solutions: the baffled piston (the one-way
//! transfer end to end). Larger cases run with RAILNOISE_SLOW_TESTS=1.

use railnoise_coupling::piston::{check_options, run, PistonOptions};
use railnoise_coupling::CouplingError;

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

fn piston(ka: f64, epw: f64) -> railnoise_coupling::piston::PistonReport {
    run(&PistonOptions {
        ka,
        elements_per_wavelength: epw,
        ..Default::default()
    })
    .unwrap()
}

#[test]
fn baffled_piston_on_axis_pressure_converges() {
    // ka = 2, R = 1.5a, Q2 hexahedra, IE order 8. Measured (dev profile):
    // m = 3 cells per 45°: 4.8e-4; m = 4: 1.2e-4; m = 7: 4.2e-5.
    let coarse = piston(2.0, 4.0);
    let fine = piston(2.0, 8.0);
    assert_eq!(
        (coarse.cells_per_octant_arc, fine.cells_per_octant_arc),
        (3, 4)
    );
    for r in [&coarse, &fine] {
        // the transfer carries the disc's volume velocity exactly
        assert!(r.volume_velocity_defect < 1e-13, "{r:?}");
        assert!(r.max_gap_m < 1e-9, "{r:?}");
    }
    assert!(coarse.rel_error_on_axis < 1e-3, "{coarse:?}");
    assert!(fine.rel_error_on_axis < 2.5e-4, "{fine:?}");
    assert!(fine.rel_error_ie < 2.5e-4, "{fine:?}");
    assert!(fine.rel_error_on_axis < 0.5 * coarse.rel_error_on_axis);
    if slow() {
        // the rim (a velocity jump on the baffle) limits the rate: measured 1.8
        let finer = piston(2.0, 16.0);
        let rate = (fine.rel_error_on_axis / finer.rel_error_on_axis).ln()
            / (finer.cells_per_octant_arc as f64 / fine.cells_per_octant_arc as f64).ln();
        assert!(rate > 1.5, "rate {rate}: {finer:?}");
        assert!(finer.rel_error_on_axis < 6e-5, "{finer:?}");
        // a higher ka at the same resolution per wavelength
        let ka5 = piston(5.0, 8.0);
        assert!(ka5.rel_error_on_axis < 2e-3, "{ka5:?}");
    }
}

#[test]
fn piston_options_are_checked() {
    let bad = [
        PistonOptions {
            ka: -1.0,
            ..Default::default()
        },
        PistonOptions {
            ka: f64::NAN,
            ..Default::default()
        },
        PistonOptions {
            elements_per_wavelength: 0.5,
            ..Default::default()
        },
        PistonOptions {
            outer_radius: 1.0,
            ..Default::default()
        },
        PistonOptions {
            ie_order: 11,
            ..Default::default()
        },
    ];
    let names = [
        "--ka",
        "--ka",
        "--elements-per-wavelength",
        "--outer-radius",
        "--ie-order",
    ];
    for (o, name) in bad.iter().zip(names) {
        match check_options(o) {
            Err(CouplingError::OutOfRange { field, .. }) => assert_eq!(field, name),
            other => panic!("{o:?}: expected OutOfRange, got {other:?}"),
        }
    }
}

#[test]
fn fluid_loaded_shell_breathing_mode_against_the_exact_solution() {
    use railnoise_coupling::shell::{run, Fluid, ShellOptions};
    let mut out = Vec::new();
    for fluid in [Fluid::Air, Fluid::Water] {
        let epws: &[f64] = if slow() { &[8.0, 16.0] } else { &[8.0] };
        for &epw in epws {
            let r = run(&ShellOptions {
                fluid,
                elements_per_wavelength: epw,
                ..Default::default()
            })
            .unwrap();
            eprintln!("{}", serde_json::to_string(&r).unwrap());
            out.push(r);
        }
    }
    // measured at 8 elements per wavelength (size cap a/4: 8 Q2 cells per
    // 90°): air u_r 3.0e-4, p 5.2e-5; water u_r 3.5e-4, p 4.9e-5
    for r in &out {
        assert!(r.rel_error_displacement < 1e-3, "{r:?}");
        assert!(r.rel_error_pressure < 2e-4, "{r:?}");
    }
    // the water really loads the shell (the exact p(a)/p_in), air barely
    let air = &out[0];
    let water = out.last().unwrap();
    assert!(
        air.fluid_loading < 1e-4 && water.fluid_loading > 0.1,
        "{air:?} {water:?}"
    );
}

#[test]
fn strong_coupling_errors() {
    use railnoise_coupling::shell::{check_options, Fluid, ShellOptions};
    assert!(matches!(
        check_options(&ShellOptions { mode: 2, ..Default::default() }),
        Err(CouplingError::OutOfRange { field, .. }) if field == "--mode"
    ));
    assert!(matches!(
        check_options(&ShellOptions { fluid: Fluid::Water, ka: 0.0, ..Default::default() }),
        Err(CouplingError::OutOfRange { field, .. }) if field == "--ka"
    ));
    use railnoise_coupling::strong::StrongCoupling;
    use railnoise_fem::FeSpace;
    use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, ModelSpec};
    use railnoise_mesh::generate::{spherical_shell, SphereSector};
    use railnoise_mesh::CellType;
    use railnoise_structure::{ElasticMaterial, StructuralModel};
    let steel = ElasticMaterial::new("shell", 2.1e11, 0.3, 7850.0, 0.0).unwrap();
    let s_mesh = spherical_shell(0.48, 0.5, 4, 1, SphereSector::Octant, CellType::Hex27).unwrap();
    let s_space = FeSpace::from_mesh(&s_mesh, 3).unwrap();
    let mut model = StructuralModel::new(s_space.clone(), vec![("shell".into(), steel)]).unwrap();
    model
        .fix_nodes(&s_space.face_set_nodes("symmetry_z0").unwrap(), &[2])
        .unwrap();
    let assembled = model.assemble().unwrap();
    let fluid = |nq: usize, inner: f64| {
        let m = spherical_shell(inner, 0.75, nq, 2, SphereSector::Octant, CellType::Hex27).unwrap();
        AcousticModel::new(
            fe_space_from_mesh(&m).unwrap(),
            ModelSpec {
                air: Default::default(),
                absorption_np_per_m: 0.0,
                admittance: vec![],
                infinite: None,
            },
        )
        .unwrap()
    };
    // conforming: fine, with the interface node count of a 4-cell octant
    let ok =
        StrongCoupling::new(&s_space, &assembled, "outer", &fluid(4, 0.5), "inner", 1.2).unwrap();
    assert_eq!(ok.n_interface_nodes(), 3 * 5 * 5 - 3 * 5 + 1);
    // another surface grid: the interface does not conform
    assert!(matches!(
        StrongCoupling::new(&s_space, &assembled, "outer", &fluid(6, 0.5), "inner", 1.2),
        Err(CouplingError::NonConformingInterface { side: "air", .. })
    ));
    // a fluid that does not touch the structure: does not close
    assert!(matches!(
        StrongCoupling::new(&s_space, &assembled, "outer", &fluid(4, 0.52), "inner", 1.2),
        Err(CouplingError::NonConformingInterface { .. })
    ));
    // missing face sets, each side
    assert!(matches!(
        StrongCoupling::new(&s_space, &assembled, "wetted", &fluid(4, 0.5), "inner", 1.2),
        Err(CouplingError::MissingFaceSet {
            side: "structure",
            ..
        })
    ));
    assert!(matches!(
        StrongCoupling::new(&s_space, &assembled, "outer", &fluid(4, 0.5), "wetted", 1.2),
        Err(CouplingError::MissingFaceSet { side: "air", .. })
    ));
    assert!(matches!(
        StrongCoupling::new(&s_space, &assembled, "outer", &fluid(4, 0.5), "inner", 0.0),
        Err(CouplingError::OutOfRange { field, .. }) if field == "fluid_density"
    ));
}

#[test]
fn fluid_loaded_shell_first_oscillating_mode_against_the_exact_solution() {
    use railnoise_coupling::shell::{run, Fluid, ShellOptions};
    // p_in cos θ inside (θ from x), quarter sector, IE order 2. Measured at
    // the defaults (8 Q2 cells per 90°, 9 369 DOFs): water u_r 8.7e-5, p
    // 4.0e-6, one-way 2.5 dB off; air u_r 3.5e-6, p 2.8e-6, one-way 0.0035 dB
    let fluids: &[Fluid] = if slow() {
        &[Fluid::Water, Fluid::Air]
    } else {
        &[Fluid::Water]
    };
    for &fluid in fluids {
        let r = run(&ShellOptions {
            fluid,
            mode: 1,
            ..Default::default()
        })
        .unwrap();
        assert!(r.rel_error_displacement < 5e-4, "{r:?}");
        assert!(r.rel_error_pressure < 5e-5, "{r:?}");
        match fluid {
            Fluid::Water => {
                assert!(r.fluid_loading > 0.1, "{r:?}");
                assert!(r.one_way_minus_strong_db > 0.5, "{r:?}");
            }
            Fluid::Air => assert!(r.one_way_minus_strong_db < 0.1, "{r:?}"),
        }
    }
}

/// The partitioned fixed point (one-way transfer and its adjoint) on the conforming shell in
/// air, against the monolithic solve and the exact solution. Measured (defaults: ka = 2, 8 Q2
/// cells per 90°): n = 0 two iterations, u 7.2e-13 and p 7.7e-10 from the monolithic
/// solve, u_r 3.0e-4 and p 5.2e-5 from the exact one; n = 1 three iterations, 3.0e-12 and
/// 7.0e-11, 3.5e-6 and 2.8e-6.
#[test]
fn partitioned_fixed_point_matches_the_monolithic_solve_in_air() {
    use railnoise_coupling::partitioned::PartitionedOptions;
    use railnoise_coupling::shell::{run_partitioned, Fluid, ShellOptions};
    for mode in [0, 1] {
        let o = ShellOptions {
            fluid: Fluid::Air,
            mode,
            ..Default::default()
        };
        let r = run_partitioned(&o, &PartitionedOptions::default()).unwrap();
        eprintln!("{}", serde_json::to_string(&r).unwrap());
        assert!(r.iterations >= 2, "{r:?}");
        assert!(r.changes.last().unwrap() < &1e-8, "{r:?}");
        assert!(r.rel_diff_displacement <= 1e-6, "{r:?}");
        assert!(r.rel_diff_pressure <= 1e-6, "{r:?}");
        // the existing tests' tolerances against the exact solution
        if mode == 0 {
            assert!(r.rel_error_displacement < 1e-3, "{r:?}");
            assert!(r.rel_error_pressure < 2e-4, "{r:?}");
        } else {
            assert!(r.rel_error_displacement < 5e-4, "{r:?}");
            assert!(r.rel_error_pressure < 5e-5, "{r:?}");
        }
    }
}

/// In water the fluid loading is heavy: at n = 1 the change falls by ≈ 0.47 per iteration to
/// 3e-8, then grows (an iteration factor ≈ 1.7 seeded by round-off): reported after 27
/// iterations as not converged and diverging, not returned as an answer. (n = 0 in water
/// converges, in 11 iterations, to 4e-9 of the monolithic solve.)
#[test]
fn partitioned_fixed_point_in_water_is_reported_not_converged() {
    use railnoise_coupling::partitioned::PartitionedOptions;
    use railnoise_coupling::shell::{run_partitioned, Fluid, ShellOptions};
    let o = ShellOptions {
        fluid: Fluid::Water,
        mode: 1,
        ..Default::default()
    };
    match run_partitioned(&o, &PartitionedOptions::default()) {
        Err(e @ CouplingError::PartitionedNotConverged { .. }) => {
            let msg = e.to_string();
            eprintln!("{msg}");
            assert!(msg.contains("max_iterations"), "{msg}");
            assert!(
                matches!(
                    e,
                    CouplingError::PartitionedNotConverged {
                        diverging: true,
                        ..
                    }
                ),
                "{e:?}"
            );
        }
        Err(e) => panic!("another error: {e}"),
        Ok(r) => panic!("converged in water: {r:?}"),
    }
    // the option's range is checked and named
    let bad = PartitionedOptions {
        max_iterations: 0,
        ..Default::default()
    };
    match run_partitioned(&ShellOptions::default(), &bad) {
        Err(CouplingError::OutOfRange { field, .. }) => assert_eq!(field, "max_iterations"),
        other => panic!("{:?}", other.err()),
    }
}
