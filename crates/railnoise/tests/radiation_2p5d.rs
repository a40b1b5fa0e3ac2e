//! The 2.5D track radiation on the seed's FE track: per-component pressures at
//! the vertical receivers V1–V9 (1 m from the centre line), and the
//! convergence of the κ quadrature on that real source.

use railnoise::radiation_2p5d::{
    compact_section, seed_track_spec, track_pressure, track_section, TrackRadiationOptions,
};
use railnoise::radiation_axisym::wheel_meridian;
use railnoise::structures::{seed_track, TrackFoundation};
use railnoise_core::c64;
use railnoise_helmholtz::two_half_d::{point_over_plane, PointOverPlaneOptions};

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

#[test]
fn track_section_has_the_rail_and_slab_walls() {
    let spec = seed_track_spec(&railnoise::Scenario::seed());
    let m = track_section(&spec, 1.8, 0.1, 0.02).expect("section");
    let len = |set: &str| m.face_set_measure(set).expect(set);
    // CHN60 perimeter ≈ 0.63 m (the polygon of the mesh crate); the slab track's exposed
    // faces: slab top (air gap under the rail foot), slab and mortar side, base step, base side
    // = 1.275 + 0.23 + 0.2 + 0.3 = 2.005
    let (rail, slab) = (len("rail"), len("slab"));
    println!(
        "rail {rail:.4} m, slab {slab:.4} m, arc {:.4} m",
        len("arc")
    );
    assert!((0.5..0.8).contains(&rail), "rail perimeter {rail}");
    assert!((1.9..2.3).contains(&slab), "slab walls {slab}");
    assert!((len("arc") - 1.8 * std::f64::consts::FRAC_PI_2).abs() < 1e-3);
    assert!(track_section(&spec, 1.0, 0.1, 0.02).is_err());
}

/// Slow (RAILNOISE_SLOW_TESTS=1): the FE track's response dominates (≈ 5 min in the dev
/// profile on a loaded machine).
#[test]
fn seed_track_rail_and_slab_at_v1_to_v9() {
    if !slow() {
        return;
    }
    let s = railnoise::Scenario::seed();
    let track = seed_track(&s, None, TrackFoundation::Slab).expect("track");
    let spec = seed_track_spec(&s);
    let heights = [0.0, 0.1, 0.2, 0.35, 0.502, 0.65, 0.8, 1.0, 1.2];
    let rec: Vec<[f64; 3]> = heights.iter().map(|&z| [0.0, 1.0, z]).collect();
    let f = 315.0;
    let run = |f: f64, kpr: f64| {
        let o = TrackRadiationOptions {
            kappa_per_radian: kpr,
            min_kappa: 8,
            ..TrackRadiationOptions::quarter()
        };
        track_pressure(&track, &spec, f, c64::new(1.0, 0.0), &rec, &o).expect("2.5D")
    };
    // measured (8 P2/λ, IE order 6): 0.5 rad⁻¹ (16 κ) vs 1.5 (46 κ) differ by up to 0.5 dB
    // at V8, so the check compares 1.0 with 2.0; 1250 Hz: 13 918 DOFs, 72 κ at 0.6 rad⁻¹,
    // 42 s (dev profile, load ≈ 19 on the 2 cores)
    let (a, b) = (run(f, 1.0), run(f, 2.0));
    println!("{a:?}\n{b:?}");
    for ((name, pa), (_, pb)) in a.components.iter().zip(&b.components) {
        for (i, (x, y)) in pa.iter().zip(pb).enumerate() {
            let la = 20.0 * (x.norm() / 2e-5).log10();
            let lb = 20.0 * (y.norm() / 2e-5).log10();
            println!(
                "{name} V{}: {la:.2} dB ({} κ) {lb:.2} dB ({} κ)",
                i + 1,
                a.n_kappa,
                b.n_kappa
            );
            assert!(x.norm() > 0.0 && x.norm().is_finite());
            if name == "rail" {
                // measured: largest difference 0.16 dB (V2)
                assert!((la - lb).abs() < 0.2, "{name} V{}: {la} vs {lb}", i + 1);
            }
        }
    }
    // The slab is not converged in κ (measured 0.6 dB between 31 and 60 κ at V1: its
    // 0.3 m faces along x and the finite slab's ends); it lies ≥ 34 dB below the rail
    // at every receiver (measured), so the total is the rail's.
    let (rail, slab) = (&b.components[0].1, &b.components[1].1);
    for (i, (r, s)) in rail.iter().zip(slab).enumerate() {
        let gap = 20.0 * (r.norm() / s.norm()).log10();
        assert!(
            gap > 25.0,
            "V{}: slab only {gap:.1} dB below the rail",
            i + 1
        );
    }
}

#[test]
fn compact_section_has_the_rail_and_the_slab_top() {
    let spec = seed_track_spec(&railnoise::Scenario::seed());
    let m = compact_section(&spec, 0.5, 0.05, 0.02).expect("section");
    let len = |set: &str| m.face_set_measure(set).expect(set);
    let (rail, slab, arc) = (len("rail"), len("slab"), len("arc"));
    println!("rail {rail:.4} m, slab {slab:.4} m, arc {arc:.4} m");
    assert!((0.5..0.8).contains(&rail), "rail perimeter {rail}");
    // the slab top across the disc, 1.0 m (the rail stands 35 mm above it on its pads)
    assert!((slab - 1.0).abs() < 1e-6, "slab top {slab}");
    assert!((arc - 0.5 * std::f64::consts::PI).abs() < 2e-3, "arc {arc}");
    // outside the slab top (1.275 − 0.7535 = 0.52 m) or touching the rail: refused
    for r in [0.6, 0.2] {
        match compact_section(&spec, r, 0.05, 0.02) {
            Err(railnoise_helmholtz::HelmholtzError::OutOfRange { field, .. }) => {
                assert!(field.contains("radius"), "{field}")
            }
            other => panic!("radius {r}: {:?}", other.map(|m| m.n_nodes())),
        }
    }
}

/// The compact section's premise: a small half disc about the source, with the infinite
/// elements carrying the field to receivers far outside it (7.5 m and 30 m, as the seed's
/// lateral line), on the exact point-over-plane case.
#[test]
fn small_envelope_reaches_far_receivers() {
    let mut errs = Vec::new();
    for radius in [0.3, 0.5] {
        let o = PointOverPlaneOptions {
            frequency_hz: 1000.0,
            source_yz: [0.0, 0.1],
            radius,
            n_propagating: 320,
            n_evanescent: 32,
            receivers: vec![[0.0, 7.5, 0.2], [0.0, 30.0, 0.2], [1.0, 1.0, 0.5]],
            ..Default::default()
        };
        let r = point_over_plane(&o).expect("point over plane");
        println!(
            "radius {radius}: rel_error {:.2e} (κ rule {:.2e}, FE {:.2e}), {} DOFs, {} κ",
            r.rel_error, r.kappa_rule_error, r.fe_error_kappa, r.ndof, r.n_kappa
        );
        errs.push(r.rel_error);
    }
    // measured (540 κ): 1.5e-3 at 0.3 m, 8.4e-4 at 0.5 m, 1.2e-3 at 1.0 m (7 214 DOFs): the
    // far receivers are as accurate from the small disc as from the large one
    for (e, radius) in errs.iter().zip([0.3, 0.5]) {
        assert!(*e < 3e-3, "radius {radius}: {e}");
    }
}

#[test]
fn wheel_meridian_closes_the_bore_with_the_axle() {
    let m = wheel_meridian(0.6, 0.05, 0.01).expect("meridian");
    let walls = m.face_set_measure("walls").expect("walls");
    let arc = m.face_set_measure("arc").expect("arc");
    println!("walls {walls:.4} m, arc {arc:.4} m, {} nodes", m.n_nodes());
    assert!((arc - 0.6 * std::f64::consts::PI).abs() < 2e-3, "arc {arc}");
    // the wheel's outline without the bore (0.19 m), the axle stub's ends (2 × 0.1 m) and the
    // axis below and above the wheel (1.2 − 0.19 m)
    let p = railnoise_mesh::crh3_wheel_profile();
    let perimeter: f64 = (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum();
    let expected = perimeter - 0.19 + 0.2 + (1.2 - 0.19);
    assert!(
        (walls - expected).abs() < 1e-6,
        "walls {walls}, expected {expected}"
    );
    assert!(wheel_meridian(0.4, 0.05, 0.01).is_err());
}

/// Slow (RAILNOISE_SLOW_TESTS=1): the compact section against the quarter disc with the
/// whole slab-track block (what the infinite slab-top baffle costs), and the κ convergence
/// of the compact model's default rule, at `RAILNOISE_RAD_F` Hz (default 500), on the seed's
/// receivers.
#[test]
fn compact_against_quarter_section_on_the_seed_track() {
    if !slow() {
        return;
    }
    let s = railnoise::Scenario::seed();
    let track = seed_track(&s, None, TrackFoundation::Slab).expect("track");
    let spec = seed_track_spec(&s);
    let rec: Vec<[f64; 3]> = s
        .receivers
        .iter()
        .flat_map(|set| set.receivers.iter().map(|r| r.position()))
        .collect();
    let f: f64 = std::env::var("RAILNOISE_RAD_F")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(500.0);
    let u = track
        .harmonic_displacement(f, c64::new(1.0, 0.0))
        .expect("response");
    let run = |o: &TrackRadiationOptions| {
        railnoise::radiation_2p5d::track_pressure_from(&track, &spec, f, &u, &rec, o).expect("2.5D")
    };
    let db = |p: c64| 20.0 * (p.norm() / 2e-5).log10();
    let compact = run(&TrackRadiationOptions::default());
    let fine = run(&TrackRadiationOptions {
        kappa_per_radian: 1.2,
        ..Default::default()
    });
    let quarter = run(&TrackRadiationOptions::quarter());
    println!(
        "{f} Hz: compact {} DOFs × {} κ in {:.1} s; 2× κ {} in {:.1} s; quarter {} DOFs × {} κ in {:.1} s; dropped {:?}",
        compact.ndof, compact.n_kappa, compact.solve_s, fine.n_kappa, fine.solve_s,
        quarter.ndof, quarter.n_kappa, quarter.solve_s, compact.dropped_fraction
    );
    let (mut dk, mut dq) = (0.0f64, Vec::new());
    for (i, r) in rec.iter().enumerate() {
        let (a, b, q) = (
            db(compact.components[0].1[i]),
            db(fine.components[0].1[i]),
            db(quarter.components[0].1[i]),
        );
        println!("rail at {r:?}: compact {a:.2} dB, 2× κ {b:.2}, quarter {q:.2}");
        dk = dk.max((a - b).abs());
        dq.push(a - q);
    }
    let mean = dq.iter().sum::<f64>() / dq.len() as f64;
    let worst = dq.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    println!(
        "κ: largest change {dk:.3} dB; compact − quarter: mean {mean:.2} dB, largest {worst:.2} dB"
    );
    assert!(dk < 0.3, "κ rule not converged: {dk} dB");
}

/// Slow (RAILNOISE_SLOW_TESTS=1; release advised): the 2.5D + axisymmetric path against the
/// 3-D chain on the seed structure, per component, in the bands where the 3-D mesh (level 0,
/// the default) has at least 6 P2 elements per wavelength (100–200 Hz). Untuned numbers are
/// printed; the assertion is only that both paths give every component in those bands.
#[test]
fn reduced_against_3d_chain_in_the_resolved_bands() {
    if !slow() {
        return;
    }
    let mut s = railnoise::Scenario::seed();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = 200.0;
    let base = std::path::Path::new(".");
    let r2 =
        railnoise::fe_chain::radiation::run_reduced(&s, base, None, &Default::default(), &|_| {})
            .expect("reduced");
    let o = railnoise::fe_chain::FeOptions {
        vtu: false,
        ..Default::default()
    };
    let r3 = railnoise::fe_chain::run_fe(&s, base, None, &o, &|_| {}).expect("3-D");
    let rows = railnoise::fe_chain::radiation::compare_bands(&r2, &r3, 6.0);
    for (b, d) in &rows {
        println!(
            "{b} Hz: reduced − 3-D: rail {:+.2} dB, wheel {:+.2} dB, slab {:+.2} dB, total {:+.2} dB",
            d[0], d[1], d[2], d[3]
        );
    }
    for b in &r3.bands {
        println!(
            "3-D {} Hz: {:.2} P2/λ",
            b.band_hz, b.elements_per_wavelength
        );
    }
    assert!(!rows.is_empty(), "no band with 6 P2/λ in the 3-D path");
    assert!(rows.iter().all(|(_, d)| d.iter().all(|x| x.is_finite())));
}

/// The interpolated κ rule (`InterpolatedRule`): the 2-D problem solved at few propagating
/// κ, the amplitudes a(κ) = p̂ e^{ik_eff μ} interpolated to the quadrature's 330 nodes, on the
/// exact point-over-plane case with receivers at 7.5 m and 30 m: the error falls with the
/// number of solves to the all-solved value.
#[test]
fn interpolated_kappa_rule_reaches_far_receivers_with_few_solves() {
    let base = PointOverPlaneOptions {
        frequency_hz: 1000.0,
        source_yz: [0.0, 0.1],
        radius: 0.3,
        n_propagating: 330,
        n_evanescent: 32,
        receivers: vec![[0.0, 7.5, 0.2], [0.0, 30.0, 0.2], [1.0, 1.0, 0.5]],
        ..Default::default()
    };
    let mut errs = Vec::new();
    for solved in [6, 12, 24, 48] {
        let r = point_over_plane(&PointOverPlaneOptions {
            n_propagating_solved: Some(solved),
            ..base.clone()
        })
        .expect("point over plane");
        println!(
            "{solved} solved of {}: rel_error {:.2e} ({} DOFs)",
            r.n_kappa_quadrature, r.rel_error, r.ndof
        );
        errs.push(r.rel_error);
    }
    // the interpolation alone on the exact κ-domain field (same rules, Python/mpmath check):
    // at 30 m 3.7e-2, 1.2e-2, 4.2e-3, 8.1e-4 for 6, 12, 24, 48 solved; 7.5 m 2.4e-2 … 1.6e-3;
    // the FE floor with all 330 solved is ≈ 1.5e-3 (small_envelope_reaches_far_receivers)
    // budget: the FE floor 1.5e-3 plus the interpolation's 1.6e-3 (7.5 m) at 48 solved
    println!("{errs:?}");
    assert!(errs[3] < 5e-3, "48 solved: {errs:?}");
    assert!(errs[2] < 1e-2, "24 solved: {errs:?}");
    assert!(
        errs[0] > 2.0 * errs[3],
        "no convergence with the solves: {errs:?}"
    );
}

/// The truncation of the evanescent κ tail: the exact κ-domain field through the rule cut at
/// D decades of decay at the nearest receiver, against the exact image solution.
#[test]
fn evanescent_cut_converges_with_the_decades() {
    use railnoise_helmholtz::two_half_d::kappa_rule_error_with;
    let rec = [[0.0, 0.3, 0.2], [0.5, 1.0, 0.5]];
    let e: Vec<f64> = [2.0, 4.0, 6.0, 8.0, 12.0]
        .iter()
        .map(|&d| kappa_rule_error_with(1000.0, [0.0, 0.1], &rec, 256, 128, d).expect("rule"))
        .collect();
    println!("cut at 2, 4, 6, 8, 12 decades: {e:?}");
    // the tail alone (mpmath, against a 16-decade cut): 2.7e-3, 6.4e-5 at 2, 4 decades, then
    // the quadrature's floor
    assert!(e[0] > 1e-3, "{e:?}");
    assert!(e[0] > 10.0 * e[2], "{e:?}");
    assert!(e[3] < 2e-4 && e[4] < 2e-4, "{e:?}");
}

/// Measurement (RAILNOISE_SLOW_TESTS=1): the compact section's radius, the evanescent cut and
/// the κ densities on the synthetic rail wave at the seed's receivers, at `RAILNOISE_RAD_F`
/// Hz (default 500): level changes against the reference options.
#[test]
fn compact_options_on_the_rail_wave() {
    if !slow() {
        return;
    }
    use railnoise::radiation_2p5d::{rail_wave_profiles, track_pressure_profiles};
    let s = railnoise::Scenario::seed();
    let spec = seed_track_spec(&s);
    let rec: Vec<[f64; 3]> = s
        .receivers
        .iter()
        .flat_map(|set| set.receivers.iter().map(|r| r.position()))
        .collect();
    let f: f64 = std::env::var("RAILNOISE_RAD_F")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(500.0);
    let beta = c64::new(10.0 * (f / 1000.0_f64).sqrt(), -0.115);
    let run = |o: &TrackRadiationOptions| {
        let src = vec![("rail".to_string(), rail_wave_profiles(&spec, 0.1, beta))];
        track_pressure_profiles(&spec, spec.length() / 2.0, f, src, &rec, o).expect("2.5D")
    };
    let db = |p: c64| 20.0 * (p.norm() / 2e-5).log10();
    let reference = run(&TrackRadiationOptions {
        kappa_per_radian: 1.0,
        kappa_per_radian_solved: 1.5,
        ..Default::default()
    });
    let cases = [
        ("default", TrackRadiationOptions::default()),
        (
            "radius 0.3",
            TrackRadiationOptions {
                radius: 0.3,
                ..Default::default()
            },
        ),
        (
            "radius 0.35",
            TrackRadiationOptions {
                radius: 0.35,
                ..Default::default()
            },
        ),
        (
            "6 decades",
            TrackRadiationOptions {
                evanescent_decades: 6.0,
                ..Default::default()
            },
        ),
        (
            "4 decades",
            TrackRadiationOptions {
                evanescent_decades: 4.0,
                ..Default::default()
            },
        ),
        (
            "solved 0.6",
            TrackRadiationOptions {
                kappa_per_radian_solved: 0.6,
                ..Default::default()
            },
        ),
        (
            "0.45 per radian",
            TrackRadiationOptions {
                kappa_per_radian: 0.45,
                kappa_per_radian_solved: 0.8,
                ..Default::default()
            },
        ),
    ];
    println!(
        "{f} Hz reference: {} DOFs, {} κ solved of {}, {:.1} s",
        reference.ndof, reference.n_kappa, reference.n_kappa_quadrature, reference.solve_s
    );
    for (name, o) in cases {
        let r = run(&o);
        let d = (0..rec.len())
            .map(|i| (db(r.components[0].1[i]) - db(reference.components[0].1[i])).abs())
            .fold(0.0f64, f64::max);
        println!(
            "{name}: {} DOFs, {} κ solved of {}, {:.1} s: largest change {d:.3} dB",
            r.ndof, r.n_kappa, r.n_kappa_quadrature, r.solve_s
        );
    }
}
