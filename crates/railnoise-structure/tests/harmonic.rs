//! Harmonic response against closed forms, sweep order, and the on-disk store.

use approx::assert_relative_eq;
use railnoise_core::c64;
use railnoise_structure::linalg::from_triplets;
use railnoise_structure::{HarmonicSystem, StructuralMatrices, SweepStore};

fn two_dof() -> (StructuralMatrices, [f64; 6]) {
    // m1 –k1(η)– ground, m1 –k2, c2– m2
    let (m1, m2, k1, k2, c2, eta) = (10.0, 2.0, 1e6, 3e5, 50.0, 0.05);
    let mats = StructuralMatrices {
        stiffness: from_triplets(2, &[(0, 0, k1 + k2), (0, 1, -k2), (1, 0, -k2), (1, 1, k2)])
            .unwrap(),
        hysteretic: from_triplets(2, &[(0, 0, eta * k1)]).unwrap(),
        damping: from_triplets(2, &[(0, 0, c2), (0, 1, -c2), (1, 0, -c2), (1, 1, c2)]).unwrap(),
        mass: from_triplets(2, &[(0, 0, m1), (1, 1, m2)]).unwrap(),
    };
    (mats, [m1, m2, k1, k2, c2, eta])
}

fn exact_receptance(p: [f64; 6], w: f64) -> c64 {
    let [m1, m2, k1, k2, c2, eta] = p;
    let i = c64::new(0.0, 1.0);
    let z2 = k2 + i * w * c2; // coupling
    let d11 = k1 * (1.0 + i * eta) + z2 - m1 * w * w;
    let d22 = z2 - m2 * w * w;
    // u1 for a unit force on mass 1
    d22 / (d11 * d22 - z2 * z2)
}

#[test]
fn two_dof_receptance_matches_closed_form() {
    let (mats, p) = two_dof();
    let sys = HarmonicSystem::new(&mats).unwrap();
    for f in [10.0, 55.0, 61.3, 200.0, 1000.0] {
        let mut u = vec![c64::new(1.0, 0.0), c64::new(0.0, 0.0)];
        sys.solve_in_place(f, &mut u, faer::Par::Seq).unwrap();
        let e = exact_receptance(p, 2.0 * std::f64::consts::PI * f);
        assert_relative_eq!(u[0].re, e.re, max_relative = 1e-10);
        assert_relative_eq!(u[0].im, e.im, max_relative = 1e-10);
        // e^{+iωt}: a passive point receptance has Im ≤ 0
        assert!(u[0].im < 0.0);
    }
}

#[test]
fn parallel_sweep_returns_input_order_and_reports_each_frequency() {
    let (mats, p) = two_dof();
    let sys = HarmonicSystem::new(&mats).unwrap();
    let freqs: Vec<f64> = (1..40).map(|i| 5.0 * i as f64).collect();
    let rhs = vec![c64::new(1.0, 0.0), c64::new(0.0, 0.0)];
    let count = std::sync::atomic::AtomicUsize::new(0);
    let out = sys
        .sweep(
            &freqs,
            &rhs,
            |_, u| u[0],
            |_, _, _| {
                count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            },
        )
        .unwrap();
    assert_eq!(count.into_inner(), freqs.len());
    for (f, a) in freqs.iter().zip(&out) {
        let e = exact_receptance(p, 2.0 * std::f64::consts::PI * f);
        assert_relative_eq!(a.norm(), e.norm(), max_relative = 1e-10);
    }
}

#[test]
fn store_resumes_and_never_answers_for_another_model() {
    let dir =
        std::env::temp_dir().join(format!("railnoise-structure-store-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let key = |s: &SweepStore, f: f64| s.key("structure-a", "Direct", &[7], f).unwrap();
    {
        let s = SweepStore::open(&dir, "model-a").unwrap();
        s.write(&key(&s, 100.0), &[c64::new(1.0, -2.0)]).unwrap();
        s.write(&key(&s, 125.0), &[c64::new(3.0, -4.0)]).unwrap();
    }
    // a rerun reads the rows back, bit for bit
    let s = SweepStore::open(&dir, "model-a").unwrap();
    assert_eq!(
        s.get(&key(&s, 125.0)).unwrap(),
        Some(vec![c64::new(3.0, -4.0)])
    );
    assert_eq!(s.get(&key(&s, 160.0)).unwrap(), None);
    // every input of the key matters: label, structure, method, outputs, frequency
    let b = SweepStore::open(&dir, "model-b").unwrap();
    for other in [
        key(&b, 100.0),
        s.key("structure-b", "Direct", &[7], 100.0).unwrap(),
        s.key("structure-a", "Krylov", &[7], 100.0).unwrap(),
        s.key("structure-a", "Direct", &[7, 8], 100.0).unwrap(),
        s.key("structure-a", "Direct", &[7], 100.0 * (1.0 + f64::EPSILON))
            .unwrap(),
    ] {
        assert_ne!(other, key(&s, 100.0));
        assert_eq!(s.get(&other).unwrap(), None);
    }
    // a corrupted row is detected and moved aside: absent, so the caller recomputes it
    let p = s.store().path_of(&key(&s, 100.0));
    let mut bytes = std::fs::read(&p).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x01;
    std::fs::write(&p, &bytes).unwrap();
    assert_eq!(s.get(&key(&s, 100.0)).unwrap(), None);
    assert!(p.with_extension("art.corrupt").exists());
    drop((s, b));
    let _ = std::fs::remove_dir_all(&dir);
}

/// One factorisation, several general loads: each the closed form, as `solve_in_place`
/// (which factorises per call) gives it; both solvers; a wrong length is an error.
#[test]
fn a_factorisation_solves_any_load() {
    use railnoise_structure::HarmonicSolver;
    let (mats, p) = two_dof();
    for kind in [HarmonicSolver::Lblt, HarmonicSolver::Lu] {
        let sys = HarmonicSystem::with_solver(&mats, kind).unwrap();
        let f = 61.3;
        let h = sys.factorise(f, faer::Par::Seq).unwrap();
        assert_eq!(h.n_dofs(), 2);
        assert_eq!(h.frequency_hz(), f);
        let mut u = vec![c64::new(1.0, 0.0), c64::new(0.0, 0.0)];
        h.solve_in_place(&mut u).unwrap();
        let e = exact_receptance(p, 2.0 * std::f64::consts::PI * f);
        assert_relative_eq!(u[0].re, e.re, max_relative = 1e-10);
        assert_relative_eq!(u[0].im, e.im, max_relative = 1e-10);
        let load = vec![c64::new(0.3, -0.2), c64::new(-1.5, 0.7)];
        let mut a = load.clone();
        h.solve_in_place(&mut a).unwrap();
        let mut b = load.clone();
        sys.solve_in_place(f, &mut b, faer::Par::Seq).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!((*x - *y).norm() <= 1e-12 * y.norm(), "{x} vs {y}");
        }
        assert!(h.solve_in_place(&mut [c64::new(1.0, 0.0)]).is_err());
        assert!(sys.factorise(-1.0, faer::Par::Seq).is_err());
    }
}
