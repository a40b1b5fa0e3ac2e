//! The infinite periodic track as the 2.5D source (`run --model fe --radiation 2.5d --track
//! periodic`): the span window's convergence with its tolerance, the periodic track against
//! the finite 8-span model where the finite model's end reflections are damped, the cap's
//! flag and warning, the options' errors and the dry run's plan.
//!
//! The scenario of the numerical tests is the seed at 400 Hz with the rail's, the slab's and
//! the base plate's loss factors 1 (instead of 0.02): the rail's waves then decay by about
//! 40 dB in 12 spans, so the window is short (a fast test) and the finite model's waves
//! come back from its ends (2.6 m away) some 30 dB down; with the seed's 0.02 the window
//! grows to 70–90 spans (100 m) at 250–1000 Hz and the 8-span model is a resonator, several
//! dB from the infinite track.

#[allow(dead_code)]
mod common;

use common::{railnoise, TempDir};
use railnoise::fe_chain::radiation::{run_reduced, ReducedOptions, SpanWindowOptions};
use railnoise::fe_chain::{FeChainError, FeResults};
use railnoise::scenario::FeTrackModel;
use railnoise::Scenario;

/// The damped seed at the 400 Hz band with the model `model`.
fn damped(model: FeTrackModel) -> Scenario {
    let mut s = Scenario::seed();
    s.bands.from_hz = 400.0;
    s.bands.to_hz = 400.0;
    s.rail.material.loss_factor = 1.0;
    s.slab_track.slab.material.loss_factor = 1.0;
    s.slab_track.base_plate.material.loss_factor = 1.0;
    s.track.model = model;
    s
}

/// The coarse FE wheel and rail (as `common::FE_ARGS`) with the span window `window`.
fn options(window: SpanWindowOptions) -> ReducedOptions {
    ReducedOptions {
        structure_h: (Some(0.08), Some(0.2)),
        window,
        ..Default::default()
    }
}

fn window(tolerance: f64, max_spans: usize) -> SpanWindowOptions {
    SpanWindowOptions {
        tolerance,
        max_spans,
    }
}

fn run(s: &Scenario, o: &ReducedOptions) -> FeResults {
    run_reduced(s, std::path::Path::new("."), None, o, &|_| {}).expect("2.5D run")
}

/// The rail's level (dB re 20 µPa, band 0) at the receivers of set `set`.
fn rail_levels(r: &FeResults, set: &str) -> Vec<f64> {
    r.receivers
        .iter()
        .zip(&r.bands[0].pressures)
        .filter(|(rc, _)| rc.set == set)
        .map(|(_, p)| 10.0 * ((p[0][0].powi(2) + p[0][1].powi(2)) / 4e-10).log10())
        .collect()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The window's convergence: tolerance 1e-3 against 1e-5 (N grows from 9 to 15 spans per
/// side here; the energy estimated beyond the window 3.9e-4 → 3.5e-6), the rail's level at
/// every receiver of every set. Measured: 0.045 dB at most.
#[test]
fn the_rail_level_converges_with_the_window_tolerance() {
    let s = damped(FeTrackModel::Periodic);
    let coarse = run(&s, &options(window(1e-3, 100)));
    let fine = run(&s, &options(window(1e-5, 100)));
    let (nc, nf) = (coarse.reduced[0].window_spans, fine.reduced[0].window_spans);
    assert!(nf > nc && nc >= 2, "spans {nc} → {nf}");
    for r in [&coarse, &fine] {
        assert!(!r.reduced[0].window_capped);
        assert!(r.bands[0].resolved);
    }
    // the estimated energy beyond the window falls with the tolerance
    let (ec, ef) = (
        coarse.reduced[0].window_energy_beyond,
        fine.reduced[0].window_energy_beyond,
    );
    assert!(ef < ec && ec < 1e-2 && ef > 0.0, "{ec:e} → {ef:e}");
    let mut worst = 0.0_f64;
    for set in coarse.receivers.iter().map(|r| r.set.clone()) {
        worst = worst.max(max_abs_diff(
            &rail_levels(&coarse, &set),
            &rail_levels(&fine, &set),
        ));
    }
    eprintln!("spans {nc} → {nf}, energy beyond {ec:.1e} → {ef:.1e}: rail ΔL ≤ {worst:.4} dB");
    assert!(worst < 0.05, "{worst} dB");
}

/// The periodic track against the finite 8-span model, both 2.5D, where the finite
/// model's end reflections are damped: the rail's level at V1–V9 (1 m from the rail's
/// centre line). Measured: 0.56 dB at most. What remains: the contact force (|a_r| differs
/// by 4.4 %: the finite model's ends are damped, not gone) and the rail beyond the finite
/// model's 2.6 m each side, which only the periodic window has (±12 spans here). On the
/// seed's loss factors the two differ by 2–4 dB at 250–800 Hz and 14 dB at 1 kHz (the
/// 8-span model's resonance), so only the damped track is a like-for-like check.
#[test]
fn periodic_and_finite_tracks_agree_where_the_ends_are_damped() {
    let o = options(SpanWindowOptions::default());
    let p = run(&damped(FeTrackModel::Periodic), &o);
    let f = run(&damped(FeTrackModel::Fe8Span), &o);
    assert_eq!(f.reduced[0].window_spans, 0);
    assert!(p.reduced[0].window_spans > 4);
    let d = max_abs_diff(
        &rail_levels(&p, "vertical-1m"),
        &rail_levels(&f, "vertical-1m"),
    );
    let ar = |r: &FeResults| {
        let a = r.bands[0].rail_receptance;
        a[0].hypot(a[1])
    };
    eprintln!(
        "V1–V9 rail: periodic − finite ≤ {d:.3} dB; a_r {:.4e} / {:.4e}",
        ar(&p),
        ar(&f)
    );
    assert!(d < 0.8, "{d} dB");
}

/// A cap too small for the decay: the band is flagged (capped, unresolved) and the run
/// warns, with the cap and the energy left out.
#[test]
fn a_window_cap_too_small_flags_the_band_and_warns() {
    let dir = TempDir::new("periodic-cap");
    let scenario = dir.path().join("damped.toml");
    std::fs::write(&scenario, damped(FeTrackModel::Periodic).to_toml_string()).expect("write");
    let out = dir.path().join("out");
    let o = railnoise()
        .args(common::FE_ARGS)
        .args([
            "--radiation",
            "2.5d",
            "--max-spans",
            "2",
            "--no-vtu",
            "--json",
        ])
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("span window stopped at its cap of 2 spans") && err.contains("unresolved"),
        "{err}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("json");
    let red = &r["reduced"][0];
    assert_eq!(red["window_capped"], true, "{red}");
    assert_eq!(red["window_spans"], 2, "{red}");
    // 2 spans leave far more than the tolerance beyond the window
    assert!(
        red["window_energy_beyond"].as_f64().expect("beyond") > 1e-2,
        "{red}"
    );
    assert_eq!(r["bands"][0]["resolved"], false);
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).expect("summary");
    assert_eq!(summary["unresolved_bands_hz"][0], 400.0, "{summary}");
    // the band is stored under its window's options: the same cap finds it, another not
    let cached = |max_spans: &str| -> serde_json::Value {
        let p = common::fe_plan(
            &scenario,
            &out,
            &["--radiation", "2.5d", "--max-spans", max_spans],
        );
        p[0]["cached"].clone()
    };
    assert_eq!(cached("2"), true);
    assert_eq!(cached("3"), false);
}

/// The window's options out of range: the run stops before any structure, naming the
/// option and its range.
#[test]
fn window_options_out_of_range_name_the_option() {
    let s = damped(FeTrackModel::Periodic);
    for (w, name) in [
        (window(0.0, 10), "window.tolerance"),
        (window(1.5, 10), "window.tolerance"),
        (window(1e-4, 0), "window.max_spans"),
    ] {
        let e = run_reduced(&s, std::path::Path::new("."), None, &options(w), &|_| {})
            .expect_err("out of range");
        match &e {
            FeChainError::Option {
                option, allowed, ..
            } => {
                assert!(option.contains(name), "{e}");
                assert!(!allowed.is_empty(), "{e}");
            }
            other => panic!("expected FeChainError::Option, got {other:?}"),
        }
    }
    let o = railnoise()
        .args(common::REDUCED_RUN)
        .args(["--track", "periodic"])
        .args(["--span-tolerance", "2", "--dry-run", "--out"])
        .arg(std::env::temp_dir().join("railnoise-periodic-2p5d-none"))
        .output()
        .expect("runs");
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("window.tolerance") && err.contains("(0, 1)"),
        "{err}"
    );
}
