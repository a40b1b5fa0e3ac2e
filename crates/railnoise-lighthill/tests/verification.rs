//! The chain against exact solutions: Gaussian quadrupole, co-rotating vortex pair, U⁸
//! scaling, and the taper. Coarse settings (the CLI's defaults are finer); tolerances sit
//! about 1.5× above the measured values quoted in each test.

use railnoise_lighthill::verify::{
    quadrupole, quadrupole_images, speed_sweep, taper_leak, vortex_pair, QuadrupoleOptions,
    VortexPairOptions,
};

fn coarse_pair() -> VortexPairOptions {
    VortexPairOptions {
        cells_per_r0: 2.0,
        grid_cells_per_r0: 6.0,
        ie_order: 6,
        blocks: 2,
        ..Default::default()
    }
}

#[test]
fn gaussian_quadrupole_far_field() {
    let o = QuadrupoleOptions {
        radius_sigmas: 3.0,
        cells_per_sigma: 2.0,
        grid_cells_per_sigma: 6.0,
        ..Default::default()
    };
    let r = quadrupole(&o).unwrap();
    println!("{r:?}");
    // measured 8.9e-3, 0.18 dB, 7.9e-3
    assert!(r.rel_error_far_field < 0.015, "{}", r.rel_error_far_field);
    assert!(
        r.directivity_max_error_db < 0.3,
        "{}",
        r.directivity_max_error_db
    );
    assert!(r.rel_error_near < 0.012, "{}", r.rel_error_near);
}

#[test]
fn corotating_vortex_pair() {
    let r = vortex_pair(&coarse_pair()).unwrap();
    println!("{r:?}");
    // measured 0.076, 0.48 dB (Hann leakage into the side bins solved at their own ω),
    // band approximation −0.23 dB
    assert!(r.rel_error < 0.11, "{}", r.rel_error);
    assert!(r.level_error_db < 0.7, "{}", r.level_error_db);
    assert!(
        r.band_approximation_db.abs() < 0.4,
        "{}",
        r.band_approximation_db
    );
}

#[test]
fn u8_scaling() {
    let r = speed_sweep(&[10.0, 20.0, 40.0], 0.1).unwrap();
    println!("{r:?}");
    // measured 7.8793 against the closed form's 7.8797; level error 1.19 dB (lowest speed)
    assert!((r.exponent - r.exact_exponent).abs() < 0.02, "{r:?}");
    assert!((r.exact_exponent - 8.0).abs() < 0.2, "{r:?}");
    assert!(r.level_error_db < 1.8, "{r:?}");
}

#[test]
fn taper_suppresses_truncation() {
    let r = taper_leak(&coarse_pair(), 20.0).unwrap();
    println!("{r:?}");
    // measured: −24.9 dB re the pair's radiation with the taper, +9.8 dB without
    assert!(r.tapered_db < -20.0, "{r:?}");
    assert!(r.untapered_db - r.tapered_db > 30.0, "{r:?}");
    // the stream (20 m/s) is slower than the vortex's own velocity: leaving it in the
    // velocity changes little (measured −24.5 dB)
    assert!((r.stream_left_in_db - r.tapered_db).abs() < 1.5, "{r:?}");
}

#[test]
fn free_stream_taken_out_of_the_source() {
    // a fast stream (150 m/s, several times the vortex's own velocity, as the wheel's LES at
    // 350 km/h): its linear terms ρ0(U_i v_j + v_i U_j) radiate through the taper's gradient
    // where the vortex crosses the box's face; measured +1.9 dB re the pair with the stream
    // taken out, +20.5 dB with it left in (60 m/s: −6.4 / +0.9 dB; 5 m/s: equal)
    let r = taper_leak(&coarse_pair(), 150.0).unwrap();
    println!("{r:?}");
    assert!(r.stream_left_in_db - r.tapered_db > 15.0, "{r:?}");
    assert!(r.untapered_db - r.tapered_db > 5.0, "{r:?}");
}

#[test]
fn image_integral_over_a_rigid_plane() {
    // the Gaussian quadrupole 5σ above a rigid plane, its image summed, against the exact
    // pair at 50σ; second order in the source grid (midpoint rule, central differences)
    let r: Vec<_> = [2.0, 4.0, 8.0]
        .iter()
        .map(|&g| quadrupole_images(1.0, g, 5.0).unwrap())
        .collect();
    for x in &r {
        println!("{x:?}");
    }
    let rate = (r[1].rel_error_far_field / r[2].rel_error_far_field).log2();
    println!("rate {rate:.2}");
    // measured: 4.06e-2, 1.02e-2, 2.57e-3 (0.448, 0.111, 0.028 dB) at 2, 4, 8 cells per σ;
    // rate 2.00
    assert!(r[2].rel_error_far_field < 4e-3, "{r:?}");
    assert!(r[2].directivity_max_error_db < 0.04, "{r:?}");
    assert!(rate > 1.9, "rate {rate}");
}

#[test]
fn image_planes_are_checked() {
    use railnoise_lighthill::{ImageIntegral, LighthillError, RigidPlane, SourceRegion};
    let grid = railnoise_flow::Grid::uniform([4, 4, 4], [0.0; 3], [1.0; 3]).unwrap();
    let region = SourceRegion::from_box(&grid, [0.0; 3], [1.0; 3], 0.0).unwrap();
    let two = [
        RigidPlane { axis: 2, at: 0.0 },
        RigidPlane { axis: 2, at: 1.0 },
    ];
    assert!(matches!(
        ImageIntegral::new(&region, &two),
        Err(LighthillError::Inconsistent { .. })
    ));
    assert!(matches!(
        ImageIntegral::new(&region, &[RigidPlane { axis: 3, at: 0.0 }]),
        Err(LighthillError::OutOfRange { .. })
    ));
    let planes = [
        RigidPlane { axis: 1, at: 0.0 },
        RigidPlane { axis: 2, at: 0.0 },
    ];
    let i = ImageIntegral::new(&region, &planes).unwrap();
    assert_eq!(i.n_images(), 4);
    let t = vec![[railnoise_core::c64::new(0.0, 0.0); 6]; region.len()];
    assert!(matches!(
        i.pressures(&t, 0.0, &[[5.0, 0.0, 0.0]]),
        Err(LighthillError::OutOfRange { .. })
    ));
    assert!(matches!(
        i.pressures(&t[1..], 1.0, &[[5.0, 0.0, 0.0]]),
        Err(LighthillError::Inconsistent { .. })
    ));
}
