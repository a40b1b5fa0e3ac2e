//! Newmark-β against the closed-form SDOF response.

use approx::assert_abs_diff_eq;
use railnoise_structure::newmark::{standard_sdof, verify_sdof};
use railnoise_structure::{NewmarkScheme, Sdof};

fn rate(e1: f64, e2: f64) -> f64 {
    (e1 / e2).log2()
}

#[test]
fn average_acceleration_is_second_order_free_and_forced() {
    for zeta in [0.0, 0.05, 0.3] {
        let s = standard_sdof(zeta).unwrap();
        let errs: Vec<f64> = [0.01, 0.005, 0.0025]
            .iter()
            .map(|&dt| {
                verify_sdof(&s, NewmarkScheme::default(), dt, 10.0)
                    .unwrap()
                    .max_rel_error
            })
            .collect();
        let (r1, r2) = (rate(errs[0], errs[1]), rate(errs[1], errs[2]));
        eprintln!("zeta {zeta}: errors {errs:?}, rates {r1:.3} {r2:.3}");
        assert_abs_diff_eq!(r1, 2.0, epsilon = 0.15);
        assert_abs_diff_eq!(r2, 2.0, epsilon = 0.15);
        assert!(errs[2] < 2e-3, "zeta {zeta}: error {}", errs[2]);
    }
}

#[test]
fn gamma_above_half_is_first_order() {
    // γ = 0.6 adds numerical damping and drops the order to one: the rate check can fail.
    let s = standard_sdof(0.02).unwrap();
    let scheme = NewmarkScheme::new(0.3025, 0.6).unwrap();
    let e: Vec<f64> = [0.004, 0.002, 0.001]
        .iter()
        .map(|&dt| verify_sdof(&s, scheme, dt, 10.0).unwrap().max_rel_error)
        .collect();
    assert_abs_diff_eq!(rate(e[1], e[2]), 1.0, epsilon = 0.15);
}

#[test]
fn linear_acceleration_is_second_order() {
    let s = standard_sdof(0.05).unwrap();
    let e: Vec<f64> = [0.01, 0.005]
        .iter()
        .map(|&dt| {
            verify_sdof(&s, NewmarkScheme::LINEAR_ACCELERATION, dt, 10.0)
                .unwrap()
                .max_rel_error
        })
        .collect();
    assert_abs_diff_eq!(rate(e[0], e[1]), 2.0, epsilon = 0.15);
}

#[test]
fn undamped_free_vibration_keeps_its_energy_and_amplitude() {
    let mut s = Sdof::new(2.0, 8.0e4, 0.0).unwrap();
    s.x0 = 1e-3;
    let one = |v: f64| railnoise_structure::linalg::from_triplets(1, &[(0, 0, v)]).unwrap();
    let (m, c, k) = (one(s.mass), one(0.0), one(s.stiffness));
    // a coarse step (20 per period): energy is still exact, only the period drifts
    let period = 2.0 * std::f64::consts::PI / s.omega0();
    let dt = period / 20.0;
    let mut solver = railnoise_structure::NewmarkSolver::new(
        &m,
        &c,
        &k,
        NewmarkScheme::default(),
        dt,
        vec![s.x0],
        vec![0.0],
        &[0.0],
    )
    .unwrap();
    let mut peak_late: f64 = 0.0;
    let steps = 20 * 200;
    let mut n = 0;
    solver
        .run(
            steps,
            |_, f| f[0] = 0.0,
            |st| {
                n += 1;
                if n > steps - 40 {
                    peak_late = peak_late.max(st.u[0].abs());
                }
            },
        )
        .unwrap();
    let e0 = 0.5 * s.stiffness * s.x0 * s.x0;
    for e in solver.energy_history() {
        assert_abs_diff_eq!((e.kinetic + e.strain) / e0, 1.0, epsilon = 1e-12);
    }
    // after 200 periods the sampled peak is still the initial amplitude (no decay)
    assert!(peak_late / s.x0 > 0.98 && peak_late / s.x0 <= 1.0 + 1e-12);
}

#[test]
fn energy_balance_closes_to_round_off_with_damping_and_force() {
    let s = standard_sdof(0.1).unwrap();
    let r = verify_sdof(&s, NewmarkScheme::default(), 0.01, 10.0).unwrap();
    assert!(r.max_energy_residual < 1e-11, "{}", r.max_energy_residual);
    // with γ ≠ ½ the scheme dissipates numerically: the balance does not close
    let r = verify_sdof(&s, NewmarkScheme::new(0.3025, 0.6).unwrap(), 0.01, 10.0).unwrap();
    assert!(r.max_energy_residual > 1e-4);
}

#[test]
fn multi_dof_matches_modal_superposition() {
    // two masses, spring to ground and between them; undamped free vibration
    use railnoise_structure::linalg::from_triplets;
    let (m1, m2, k1, k2) = (1.0, 2.0, 4.0e4, 2.0e4);
    let m = from_triplets(2, &[(0, 0, m1), (1, 1, m2)]).unwrap();
    let c = from_triplets(2, &[]).unwrap();
    let k = from_triplets(2, &[(0, 0, k1 + k2), (0, 1, -k2), (1, 0, -k2), (1, 1, k2)]).unwrap();
    // eigen of M^{-1}K by hand
    let (a, b, cc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (b * b - 4.0 * a * cc).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    let modes: Vec<[f64; 2]> = w2
        .iter()
        .map(|&l| [1.0, ((k1 + k2) - m1 * l) / k2])
        .collect();
    // u0 = mode0 + 0.5·mode1
    let u0 = vec![
        modes[0][0] + 0.5 * modes[1][0],
        modes[0][1] + 0.5 * modes[1][1],
    ];
    let dt = 2e-5;
    let mut solver = railnoise_structure::NewmarkSolver::new(
        &m,
        &c,
        &k,
        NewmarkScheme::default(),
        dt,
        u0.clone(),
        vec![0.0, 0.0],
        &[0.0, 0.0],
    )
    .unwrap();
    solver.run(5000, |_, f| f.fill(0.0), |_| {}).unwrap();
    let t = solver.state().t;
    for i in 0..2 {
        let exact =
            modes[0][i] * (w2[0].sqrt() * t).cos() + 0.5 * modes[1][i] * (w2[1].sqrt() * t).cos();
        assert_abs_diff_eq!(solver.state().u[i], exact, epsilon = 1e-4);
    }
}
