//! The 2.5D track radiation on the seed's FE track: per-component pressures at
//! the vertical receivers V1–V9 (1 m from the centre line), and the
//! convergence of the κ quadrature on that real source.

use railnoise::radiation_2p5d::{
    seed_track_spec, track_pressure, track_section, TrackRadiationOptions,
};
use railnoise::structures::{seed_track, TrackFoundation};
use railnoise_core::c64;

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
            ..Default::default()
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
