//! The reduced (2.5D and axisymmetric) acoustic models against exact
//! solutions, with measured convergence rates.

use railnoise_core::{c64, Air, ExactSolution};
use railnoise_fem::{AcousticSource, Par};
use railnoise_helmholtz::axisymmetric::{self, SphereOptions};
use railnoise_helmholtz::exact::{Harmonic, PulsatingCylinder};
use railnoise_helmholtz::reduced::{
    arc_points, plane_mesh, PlaneInfiniteBoundary, ReducedModel, ReducedSpec, Reduction,
};
use railnoise_helmholtz::sources::NormalVelocity;
use railnoise_helmholtz::two_half_d::{
    cross_wavenumber, kappa_rule_error, point_over_plane, PointOverPlaneOptions, WavenumberRule,
};
use railnoise_helmholtz::HelmholtzError;

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

fn rate(e_coarse: f64, e_fine: f64, ratio: f64) -> f64 {
    (e_coarse / e_fine).ln() / ratio.ln()
}

/// Pulsating cylinder of radius 0.5 m in the annulus to 1 m (ka = 2) at axial
/// wavenumber κ: the 2.5D model with k_eff against A H₀⁽²⁾(k_eff s); returns
/// the largest relative error at receivers inside the mesh and in the IE
/// region (0.75, 1.5 and 4 m).
fn cylinder(kappa_over_k: f64, h: f64, ie_order: usize) -> Result<f64, HelmholtzError> {
    let air = Air::default();
    let (a, big) = (0.5, 1.0);
    let medium = Harmonic::from_ka(&air, 2.0, a)?;
    let ke = cross_wavenumber(medium.k, kappa_over_k * medium.k.re);
    let tau = 2.0 * std::f64::consts::PI;
    let mut outer = arc_points([0.0, 0.0], big, 0.0, tau, h);
    outer.pop();
    let mut hole = arc_points([0.0, 0.0], a, 0.0, tau, h);
    hole.pop();
    let mesh = plane_mesh(&outer, &[hole], h, [0.0, 0.0], big, &[([0.0, 0.0], a)])?;
    let model = ReducedModel::new(
        mesh,
        ReducedSpec {
            air,
            reduction: Reduction::TwoHalfD,
            infinite: PlaneInfiniteBoundary {
                face_set: "arc".into(),
                pole: [0.0, 0.0],
                order: ie_order,
            },
        },
    )?;
    let exact = PulsatingCylinder::new(
        [0.0, 0.0],
        a,
        Harmonic { k: ke, ..medium },
        c64::new(1e-3, 0.0),
    )?;
    let v = exact.velocity;
    let src = NormalVelocity {
        face_set: "walls".into(),
        density: medium.density,
        // the outward radial velocity runs against n (out of the fluid)
        velocity: move |_x: [f64; 3], _n: [f64; 3]| -v,
    };
    let mut rhs = vec![c64::new(0.0, 0.0); model.n_dofs()];
    src.add_to_rhs(medium.omega, model.space(), &mut rhs)?;
    let mut solver = model.analysed_solver(Par::Seq)?;
    model.solve_many(ke, 0, &mut rhs, 1, &mut solver)?;
    let mut err: f64 = 0.0;
    for s in [0.75, 1.5, 4.0] {
        for th in [0.2f64, 1.9, 4.0] {
            let x = [s * th.cos(), s * th.sin()];
            let pe = exact.value([0.0, x[0], x[1]]);
            let ph = model.evaluate(&rhs, ke, x)?;
            err = err.max((ph - pe).norm() / pe.norm());
        }
    }
    Ok(err)
}

#[test]
fn cross_section_cylinder_propagating_and_evanescent() {
    // measured (h = 0.1 m, IE order 6): κ/k = 0: 4.6e-4, 0.8: 8.2e-5, 1.5: 1.2e-3
    for (q, tol) in [(0.0, 1e-3), (0.8, 3e-4), (1.5, 3e-3)] {
        let e = cylinder(q, 0.1, 6).unwrap();
        assert!(e < tol, "κ/k = {q}: error {e:.3e} ≥ {tol:.0e}");
    }
}

#[test]
fn cross_section_cylinder_converges_under_refinement() {
    let e1 = cylinder(0.8, 0.2, 6).unwrap();
    let e2 = cylinder(0.8, 0.1, 6).unwrap();
    let r = rate(e1, e2, 2.0);
    println!("cylinder κ = 0.8k: h 0.2 → 0.1: {e1:.3e} → {e2:.3e}, rate {r:.2}");
    assert!(r > 2.5, "P2 rate {r:.2} (errors {e1:.3e}, {e2:.3e})");
}

#[test]
fn wavenumber_rule_converges_at_fourth_order() {
    // measured: n = 16 1.2e-2, 32 6.4e-4, 64 4.2e-5, 128 2.7e-6 (rates 4.2, 3.9, 4.0)
    let rec = PointOverPlaneOptions::default().receivers;
    let e: Vec<f64> = [16, 32, 64]
        .iter()
        .map(|&n| kappa_rule_error(250.0, [0.1, 0.25], &rec, n, n / 2).unwrap())
        .collect();
    let r = rate(e[1], e[2], 2.0);
    println!("κ rule: {e:?}, rate {r:.2}");
    assert!(e[2] < 1e-4, "64 points: {:.3e}", e[2]);
    assert!(r > 3.5, "rate {r:.2}");
}

#[test]
fn wavenumber_rule_integrates_the_branch_point_weight() {
    // ∫_0^k dκ/√(k² − κ²) = π/2 exactly: the θ substitution makes it a constant
    let k = 3.0;
    let rule = WavenumberRule::new(k, 5, 0, k).unwrap();
    let s: f64 = rule
        .kappa
        .iter()
        .zip(&rule.weight)
        .map(|(kp, w)| w / (k * k - kp * kp).sqrt())
        .sum();
    assert!((s - std::f64::consts::FRAC_PI_2).abs() < 1e-13, "{s}");
    assert!(matches!(
        WavenumberRule::new(-1.0, 5, 0, 1.0),
        Err(HelmholtzError::OutOfRange { ref field, .. }) if field.contains("wavenumber")
    ));
}

#[test]
fn point_over_plane_by_2p5d() {
    // measured: 699 DOFs, 64 κ: 7.9e-4 (κ rule alone 6.4e-4, 2-D FE per κ 4.7e-4)
    let r = point_over_plane(&PointOverPlaneOptions::default()).unwrap();
    println!("{r:?}");
    assert!(r.rel_error < 2e-3, "{r:?}");
    assert!(r.kappa_rule_error < 1.5e-3, "{r:?}");
    assert!(r.fe_error_kappa < 2e-3, "{r:?}");
}

#[test]
fn point_over_plane_rejects_a_source_outside() {
    let o = PointOverPlaneOptions {
        source_yz: [0.0, 2.0],
        ..Default::default()
    };
    assert!(matches!(
        point_over_plane(&o),
        Err(HelmholtzError::OutOfRange { ref field, .. }) if field.contains("source")
    ));
}

#[test]
fn axisymmetric_sphere_breathing_and_order_two() {
    // measured (ka 2, outer 2a): n = 0: L2 2.0e-3 (epw 4) → 2.5e-4 (epw 12), rate 3.2;
    // n = 2: 3.1e-3 → 4.7e-4, rate 2.9
    for (n, tol) in [(0usize, 2e-3), (2, 3e-3)] {
        let run = |epw: f64| {
            axisymmetric::sphere(&SphereOptions {
                order: n,
                elements_per_wavelength: epw,
                ..Default::default()
            })
            .unwrap()
        };
        let (c, f) = (run(4.0), run(12.0));
        let r = rate(
            c.rel_l2_error,
            f.rel_l2_error,
            c.element_size / f.element_size,
        );
        println!("n = {n}: {c:?}\n        {f:?}\n        rate {r:.2}");
        assert!(f.rel_error < tol, "n = {n}: {f:?}");
        assert!(f.max_rel_error_at_receivers < tol, "n = {n}: {f:?}");
        assert!(r > 2.5, "n = {n}: rate {r:.2}");
    }
    assert!(matches!(
        axisymmetric::sphere(&SphereOptions {
            ka: -1.0,
            ..Default::default()
        }),
        Err(HelmholtzError::OutOfRange { ref field, .. }) if field == "ka"
    ));
}

#[test]
fn circumferential_truncation_converges_geometrically() {
    // an off-axis point source in free space, summed over orders 0..=N
    // measured: N = 0 0.71, 1 0.16, 2 2.3e-2, 3 1.0e-2, 4 5.8e-3, 6 2.3e-3, floor 2.0e-3 (FE)
    let rec = [
        [2.0, 0.0, 0.5],
        [1.5, 1.0, -1.0],
        [3.0, 2.5, 1.0],
        [0.8, 0.5, 0.3],
    ];
    let (e, _) = axisymmetric::point_source_orders(150.0, [0.3, 0.2], 1.0, 8.0, &rec, 10).unwrap();
    println!("n-truncation: {e:?}");
    assert!(
        e[0] > 0.3 && e[2] < 0.05 && e[6] < 4e-3 && e[10] < 3e-3,
        "{e:?}"
    );
    assert!(e[1] / e[3] > 8.0, "{e:?}");
}

#[test]
fn slow_point_over_plane_refinement() {
    if !slow() {
        return;
    }
    for epw in [6.0, 8.0, 12.0] {
        for n in [32, 64] {
            let r = point_over_plane(&PointOverPlaneOptions {
                elements_per_wavelength: epw,
                n_propagating: n,
                n_evanescent: n / 3,
                ..Default::default()
            })
            .unwrap();
            println!("epw {epw} κ {n}: {r:?}");
        }
    }
}
