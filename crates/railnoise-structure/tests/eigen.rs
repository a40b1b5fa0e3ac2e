//! Shift-invert Lanczos against the closed-form spectra of spring–mass chains.

use approx::assert_relative_eq;
use railnoise_structure::linalg::from_triplets;
use railnoise_structure::{lowest_modes, LanczosOptions};
use std::f64::consts::PI;

type Triplets = Vec<(usize, usize, f64)>;

fn chain(n: usize, k: f64, m: f64, grounded_ends: bool) -> (Triplets, Triplets) {
    let mut kt = Vec::new();
    for e in 0..n - 1 {
        kt.extend([(e, e, k), (e + 1, e + 1, k), (e, e + 1, -k), (e + 1, e, -k)]);
    }
    if grounded_ends {
        kt.extend([(0, 0, k), (n - 1, n - 1, k)]);
    }
    let mt = (0..n).map(|i| (i, i, m)).collect();
    (kt, mt)
}

#[test]
fn fixed_chain_spectrum() {
    let (n, k, m) = (400, 1e6, 0.5);
    let (kt, mt) = chain(n, k, m, true);
    let (kk, mm) = (
        from_triplets(n, &kt).unwrap(),
        from_triplets(n, &mt).unwrap(),
    );
    let modes = lowest_modes(&kk, &mm, 8, LanczosOptions::default()).unwrap();
    for (j, mode) in modes.iter().enumerate() {
        let w2 = 4.0 * k / m
            * (((j + 1) as f64) * PI / (2.0 * (n + 1) as f64))
                .sin()
                .powi(2);
        assert_relative_eq!(mode.omega_squared, w2, max_relative = 1e-8);
        // M-normalised shape: φᵀMφ = 1
        let norm: f64 = mode.shape.iter().map(|x| m * x * x).sum();
        assert_relative_eq!(norm, 1.0, max_relative = 1e-8);
    }
}

#[test]
fn free_chain_with_rigid_mode() {
    let (n, k, m) = (300, 2e5, 1.0);
    let (kt, mt) = chain(n, k, m, false);
    let (kk, mm) = (
        from_triplets(n, &kt).unwrap(),
        from_triplets(n, &mt).unwrap(),
    );
    let modes = lowest_modes(&kk, &mm, 6, LanczosOptions::default()).unwrap();
    assert!(
        modes[0].frequency_hz < 1e-3,
        "rigid mode {}",
        modes[0].frequency_hz
    );
    for (j, mode) in modes.iter().enumerate().skip(1) {
        let w2 = 4.0 * k / m * ((j as f64) * PI / (2.0 * n as f64)).sin().powi(2);
        assert_relative_eq!(mode.omega_squared, w2, max_relative = 1e-8);
    }
}

#[test]
fn interior_shift_finds_the_modes_around_it() {
    let (n, k, m) = (200, 1e6, 1.0);
    let (kt, mt) = chain(n, k, m, true);
    let (kk, mm) = (
        from_triplets(n, &kt).unwrap(),
        from_triplets(n, &mt).unwrap(),
    );
    let exact: Vec<f64> = (1..=n)
        .map(|j| 4.0 * k / m * ((j as f64) * PI / (2.0 * (n + 1) as f64)).sin().powi(2))
        .collect();
    let sigma = 0.5 * (exact[49] + exact[50]) + 1.0;
    let opts = LanczosOptions {
        shift: sigma,
        ..Default::default()
    };
    let modes = lowest_modes(&kk, &mm, 4, opts).unwrap();
    let got: Vec<f64> = modes.iter().map(|m| m.omega_squared).collect();
    for (g, e) in got.iter().zip(&exact[48..52]) {
        assert_relative_eq!(*g, *e, max_relative = 1e-8);
    }
}
