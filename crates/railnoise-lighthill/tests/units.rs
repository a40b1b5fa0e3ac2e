//! Welch plan, accumulator and mapping units: exact values and error variants.

use approx::assert_relative_eq;
use railnoise_core::c64;
use railnoise_flow::Grid;
use railnoise_lighthill::{
    divergence, tukey, LighthillAccumulator, LighthillError, SourceRegion, WelchPlan,
};

#[test]
fn tone_at_a_bin_has_the_power_of_the_signal() {
    // T = ρ u² with u = U0 + a cos(ωt): the ω bin of T carries 2ρU0 a, the 2ω bin ρa²/2.
    let n = 32;
    let dt = 1e-3;
    let k = 4;
    let plan = WelchPlan::new(n, 0.5, dt, vec![k - 1, k, k + 1, 2 * k], 3).unwrap();
    let grid = Grid::uniform([2, 1, 1], [0.0; 3], [2.0, 1.0, 1.0]).unwrap();
    let region = SourceRegion::from_box(&grid, [0.0; 3], [2.0, 1.0, 1.0], 0.0).unwrap();
    let mut acc = LighthillAccumulator::new(plan.clone(), region, 0, 1 << 20).unwrap();
    let (u0, a, rho) = (3.0, 0.5, 1.2);
    let w = 2.0 * std::f64::consts::PI * plan.frequency(k);
    for s in 0..plan.samples_for(3) {
        let t = s as f64 * dt;
        let u = u0 + a * (w * t).cos();
        acc.record(t, &[[u, 0.0, 0.0], [0.0, u, 0.0]], rho).unwrap();
    }
    assert_eq!(acc.blocks().len(), 3);
    for blk in acc.blocks() {
        // power over the three bins around ω = (2ρU0a)²/2
        let p1: f64 = (0..3).map(|b| 0.5 * blk.spectra[b][0][0].norm_sqr()).sum();
        assert_relative_eq!(p1, 0.5 * (2.0 * rho * u0 * a).powi(2), max_relative = 1e-12);
        // the second cell has the same in T_yy, nothing in T_xx
        assert_relative_eq!(
            blk.spectra[1][1][1].norm(),
            blk.spectra[1][0][0].norm(),
            max_relative = 1e-12
        );
        assert!(blk.spectra[1][1][0].norm() < 1e-12);
        // the 2ω bin alone carries 2/3 of the ρa²/2 tone's power (Hann: 1/6 to each side bin)
        let p2 = 0.5 * blk.spectra[3][0][0].norm_sqr();
        assert_relative_eq!(
            p2,
            2.0 / 3.0 * 0.5 * (0.5 * rho * a * a).powi(2),
            max_relative = 1e-12
        );
    }
}

#[test]
fn divergence_of_a_linear_tensor_is_exact() {
    let grid = Grid::uniform([5, 4, 6], [0.0; 3], [1.0, 0.8, 1.2]).unwrap();
    let r = SourceRegion::from_box(&grid, [0.0; 3], [1.0, 0.8, 1.2], 0.0).unwrap();
    let mut t = vec![[c64::new(0.0, 0.0); 6]; r.len()];
    for c in 0..r.n[2] {
        for b in 0..r.n[1] {
            for a in 0..r.n[0] {
                let x = r.centre(a, b, c);
                // T_xx = 2x, T_xy = 3y, T_zz = −z, T_yz = x + z
                t[r.index(a, b, c)] = [
                    c64::new(2.0 * x[0], 0.0),
                    c64::new(0.0, 0.0),
                    c64::new(-x[2], 0.0),
                    c64::new(3.0 * x[1], 0.0),
                    c64::new(0.0, 0.0),
                    c64::new(x[0] + x[2], 0.0),
                ];
            }
        }
    }
    let d = divergence(&r, &t).unwrap();
    for v in d {
        // D_x = ∂x T_xx + ∂y T_xy = 5, D_y = ∂z T_yz = 1, D_z = ∂y T_yz + ∂z T_zz = −1
        assert_relative_eq!(v[0].re, 5.0, epsilon = 1e-12);
        assert_relative_eq!(v[1].re, 1.0, epsilon = 1e-12);
        assert_relative_eq!(v[2].re, -1.0, epsilon = 1e-12);
    }
}

#[test]
fn tukey_taper_is_zero_at_the_ends_and_one_inside() {
    assert_eq!(tukey(0.0, 0.25), 0.0);
    assert_eq!(tukey(1.0, 0.25), 0.0);
    assert_eq!(tukey(0.5, 0.25), 1.0);
    assert_relative_eq!(tukey(0.125, 0.25), 0.5, epsilon = 1e-12);
}

#[test]
fn errors_name_the_option() {
    assert!(matches!(
        WelchPlan::new(32, 0.9, 1e-3, vec![2], 1),
        Err(LighthillError::OutOfRange { ref field, .. }) if field == "welch.overlap"
    ));
    assert!(matches!(
        WelchPlan::new(32, 0.5, 1e-3, vec![16], 1),
        Err(LighthillError::OutOfRange { ref field, .. }) if field == "welch.bins"
    ));
    let grid = Grid::uniform([64, 64, 64], [0.0; 3], [1.0; 3]).unwrap();
    let region = SourceRegion::from_box(&grid, [0.0; 3], [1.0; 3], 0.1).unwrap();
    let plan = WelchPlan::new(64, 0.5, 1e-3, (1..20).collect(), 10).unwrap();
    assert!(matches!(
        LighthillAccumulator::new(plan.clone(), region.clone(), 0, 1 << 30),
        Err(LighthillError::Memory { .. })
    ));
    let mut acc = LighthillAccumulator::new(
        WelchPlan::new(64, 0.5, 1e-3, vec![3], 1).unwrap(),
        region,
        0,
        1 << 30,
    )
    .unwrap();
    let u = vec![[0.0; 3]; grid.cells()];
    acc.record(0.0, &u, 1.2).unwrap();
    assert!(matches!(
        acc.record(2e-3, &u, 1.2),
        Err(LighthillError::Inconsistent { ref field, .. }) if field == "welch.sample_dt"
    ));
    assert!(matches!(
        acc.record(3e-3, &u[..10], 1.2),
        Err(LighthillError::Inconsistent { .. })
    ));
    assert!(matches!(
        SourceRegion::from_box(&grid, [2.0; 3], [3.0; 3], 0.1),
        Err(LighthillError::Inconsistent { .. })
    ));
}

/// A field that varies in space and time, sampled at every cell centre.
fn swirl(grid: &Grid, t: f64) -> Vec<[f64; 3]> {
    let mut v = Vec::with_capacity(grid.cells());
    for k in 1..=grid.nz {
        for j in 1..=grid.ny {
            for i in 1..=grid.nx {
                let x = grid.cell_centre(i, j, k);
                let s = (40.0 * t + 3.0 * x[0] - x[1]).sin();
                v.push([1.0 + s * x[2], 0.5 * s + x[0], (20.0 * t).cos() * x[1]]);
            }
        }
    }
    v
}

#[test]
fn coarse_region_cells_carry_the_mean_of_their_les_cells_and_the_state_restores_exactly() {
    let grid = Grid::uniform([6, 4, 4], [0.0; 3], [1.2, 0.8, 0.8]).unwrap();
    let plan = WelchPlan::new(16, 0.5, 1e-3, vec![1, 2, 3], 3).unwrap();
    let fine = SourceRegion::from_box(&grid, [0.0; 3], [1.2, 0.8, 0.8], 0.0).unwrap();
    let coarse =
        SourceRegion::from_box_coarse(&grid, [0.0; 3], [1.2, 0.8, 0.8], [0.0; 3], 2).unwrap();
    assert_eq!(coarse.n, [3, 2, 2]);
    assert_relative_eq!(coarse.centres[0][1], 0.6, max_relative = 1e-12);
    let mut af = LighthillAccumulator::new(plan.clone(), fine.clone(), 0, 1 << 24).unwrap();
    let mut ac = LighthillAccumulator::new(plan.clone(), coarse.clone(), 0, 1 << 24).unwrap();
    // the same run in two halves, through save_state/restore_state
    let mut ah = LighthillAccumulator::new(plan.clone(), coarse.clone(), 0, 1 << 24).unwrap();
    let n = plan.samples_for(3);
    for s in 0..n {
        let t = s as f64 * 1e-3;
        let v = swirl(&grid, t);
        af.record(t, &v, 1.2).unwrap();
        ac.record(t, &v, 1.2).unwrap();
        ah.record(t, &v, 1.2).unwrap();
        if s == n / 2 {
            let bytes = ah.save_state();
            ah = LighthillAccumulator::new(plan.clone(), coarse.clone(), 0, 1 << 24).unwrap();
            ah.restore_state(&bytes).unwrap();
        }
    }
    assert_eq!(ac.blocks().len(), 3);
    for ((bf, bc), bh) in af.blocks().iter().zip(ac.blocks()).zip(ah.blocks()) {
        for b in 0..3 {
            assert_eq!(bc.spectra[b], bh.spectra[b], "restored state differs");
            for (a, c, d) in [(1, 0, 1), (2, 1, 0)] {
                let q = coarse.index(a, c, d);
                for comp in 0..6 {
                    let mut mean = c64::new(0.0, 0.0);
                    for (dx, dy, dz) in (0..8).map(|m| (m & 1, (m >> 1) & 1, m >> 2)) {
                        mean += bf.spectra[b][fine.index(2 * a + dx, 2 * c + dy, 2 * d + dz)][comp]
                            / 8.0;
                    }
                    let got = bc.spectra[b][q][comp];
                    assert!(
                        (got - mean).norm() <= 1e-12 * mean.norm().max(1e-3),
                        "{got} {mean}"
                    );
                }
            }
        }
    }
    // a state from another region is refused
    let other = LighthillAccumulator::new(plan, fine, 0, 1 << 24).unwrap();
    let e = other.save_state();
    assert!(matches!(
        ac.restore_state(&e),
        Err(LighthillError::Inconsistent { .. })
    ));
}
