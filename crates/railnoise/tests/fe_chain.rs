//! The FE rolling-noise chain (`railnoise run --model fe`) end to end on a coarse, fast
//! configuration: two low bands, the coarse air fixture, infinite elements of order 2,
//! coarse FE wheel and rail. The error variants are tested through the library.

#[allow(dead_code)]
mod common;

use std::path::Path;

use common::{
    fe_plan, fe_plan_keys, railnoise, small_fe_scenario as small_scenario, TempDir, FE_ARGS,
};
use railnoise::fe_chain::{run_fe, run_gmsh_with, AirSource, FeChainError, FeOptions};
use railnoise::Scenario;

/// `run --dry-run --json`: the FE bands of the store, in band order.
fn planned(scenario: &Path, out: &Path) -> Vec<serde_json::Value> {
    fe_plan(scenario, out, &[])
}

fn artifact(out: &Path, band: &serde_json::Value) -> std::path::PathBuf {
    out.join("store/acoustic_band")
        .join(format!("{}.art", band["key"].as_str().unwrap()))
}

fn run(scenario: &Path, out: &Path, stop_after: Option<usize>) -> std::process::Output {
    let mut c = railnoise();
    c.args(FE_ARGS)
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .arg("--json");
    match stop_after {
        Some(n) => c.env("RAILNOISE_FE_STOP_AFTER", n.to_string()),
        None => c.env_remove("RAILNOISE_FE_STOP_AFTER"),
    };
    c.output().unwrap()
}

fn receivers(out: &Path) -> serde_json::Value {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    v["receivers"].clone()
}

/// About 110 s of CPU in the dev profile (most of it the FE wheel and track and two P2
/// factorisations), above the CI budget: run with RAILNOISE_SLOW_TESTS=1.
#[test]
fn fe_chain_runs_end_to_end_and_an_interrupted_run_resumes_to_the_same_result() {
    if std::env::var("RAILNOISE_SLOW_TESTS").is_err() {
        eprintln!("skipped: set RAILNOISE_SLOW_TESTS=1");
        return;
    }
    let dir = TempDir::new("resume");
    let scenario = small_scenario(dir.path(), 125.0);
    let out = dir.path().join("fe");
    // interrupted after the first band
    let o = run(&scenario, &out, Some(1));
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("stopped after 1 bands"), "{e}");
    let plan = planned(&scenario, &out);
    assert_eq!(plan.len(), 2);
    assert_eq!(plan[0]["name"], "acoustic_band");
    assert_eq!(plan[0]["band_hz"], 100.0);
    assert_eq!(plan[0]["cached"], true);
    assert_eq!(plan[1]["cached"], false);
    assert!(artifact(&out, &plan[0]).exists() && !artifact(&out, &plan[1]).exists());
    let first = std::fs::read(artifact(&out, &plan[0])).unwrap();
    // the rerun keeps band 100 and computes band 125
    let o = run(&scenario, &out, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["model"], "fe");
    assert_eq!(j["computed_bands"], 1);
    assert_eq!(std::fs::read(artifact(&out, &plan[0])).unwrap(), first);
    assert!(planned(&scenario, &out).iter().all(|b| b["cached"] == true));
    let bands = j["acoustic_bands"].as_array().unwrap();
    assert_eq!(bands.len(), 2);
    for b in bands {
        assert!(b["dofs"].as_u64().unwrap() > 5_000);
        let e = b["elements_per_wavelength"].as_f64().unwrap();
        assert!(e > 4.0 && e < 20.0, "{e}");
        assert!(b["expected_rel_error"].as_f64().unwrap() < 0.05);
    }
    let s = &j["shares"];
    let sum: f64 = ["rail", "wheel", "slab"]
        .iter()
        .map(|k| s[k].as_f64().unwrap())
        .sum();
    assert!((sum - 1.0).abs() < 1e-9, "{sum}");
    for k in ["rail", "wheel", "slab"] {
        assert!(s[k].as_f64().unwrap() > 0.0);
    }
    for r in j["receivers"].as_array().unwrap() {
        let t = r["total_dba"].as_f64().unwrap();
        assert!(t.is_finite() && t > 0.0 && t < 140.0, "{r}");
    }
    for f in [
        "receivers.csv",
        "acoustic_bands.csv",
        "response.csv",
        "report.md",
        "report.html",
        "p_100.vtu",
        "p_125.vtu",
        "spectra.svg",
        "vertical.svg",
        "lateral.svg",
        "components.svg",
        "directivity.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("![") && report.contains("(directivity.svg)"));
    // the transfer conserves each face set's volume velocity to round-off of ∫|v_n| dS
    let csv = std::fs::read_to_string(out.join("acoustic_bands.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    for row in lines {
        let cells: Vec<&str> = row.split(',').collect();
        for part in ["rail", "wheel", "slab"] {
            let col = format!("volume_velocity_defect_{part}");
            let i = head.iter().position(|h| *h == col).expect("defect column");
            let d: f64 = cells[i].parse().unwrap();
            assert!(d < 1e-12, "{part}: {d:e} in {row}");
        }
    }
    // a third run computes nothing and gives the same receivers, bit for bit
    let before = receivers(&out);
    let o = run(&scenario, &out, None);
    assert!(o.status.success());
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["computed_bands"], 0);
    assert_eq!(receivers(&out), before);
    // an uninterrupted run in a fresh folder gives the same numbers
    let fresh = dir.path().join("fresh");
    let o = run(&scenario, &fresh, None);
    assert!(o.status.success());
    assert_eq!(receivers(&fresh), before);
}

#[test]
fn a_band_above_a_forced_mesh_resolution_is_an_error_naming_the_band() {
    let mut s = Scenario::seed();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = 5000.0;
    let o = FeOptions {
        air: AirSource::Fixture { level: Some(0) },
        ..FeOptions::default()
    };
    match run_fe(&s, Path::new("."), None, &o, &|_| {}) {
        Err(FeChainError::BandAboveResolution {
            band_hz,
            elements_per_wavelength,
            minimum,
        }) => {
            assert!(band_hz > 200.0 && band_hz < 2000.0, "{band_hz}");
            assert!(elements_per_wavelength < minimum);
        }
        other => panic!("{:?}", other.err()),
    }
    let o = FeOptions {
        max_dofs: 10,
        ..FeOptions::default()
    };
    assert!(matches!(
        run_fe(&s, Path::new("."), None, &o, &|_| {}),
        Err(FeChainError::Option { .. })
    ));
}

#[test]
fn a_missing_gmsh_is_a_clear_error() {
    let dir = TempDir::new("gmsh");
    let geo = dir.path().join("air.geo");
    std::fs::write(&geo, "// empty\n").unwrap();
    let e = run_gmsh_with("/nonexistent/gmsh", &geo, &dir.path().join("air.msh")).unwrap_err();
    assert!(matches!(e, FeChainError::GmshMissing { .. }), "{e:?}");
    assert!(e.to_string().contains("pip install gmsh"));
    assert!(std::error::Error::source(&e).is_some());
}

/// The Kirchhoff–Helmholtz integral of the chain (the rigid-ended duct's Green function over
/// the arc) against exact fields of the chain's kind of domain: a quarter annulus
/// 0.3 ≤ r ≤ 0.8 m about the x axis between rigid ends 0.6 m apart, the planes y = 0 and
/// z = 0 rigid, closed by cylindrical infinite elements (order 6) on r = 0.8 m, k = 8/m
/// (axial modes 0 and 1 propagate), driven on its inner wall by the exact normal velocity of
/// p = H₀⁽²⁾(kr)/H₀⁽²⁾(ka) + b cos(π(x + L/2)/L) H₀⁽²⁾(k₁r)/H₀⁽²⁾(k₁a), k₁ = √(k² − (π/L)²).
///
/// * b = 0 (a pulsating cylinder, the chain's mode 0): the integral over the FE field on the
///   arc and the infinite elements agree with the exact field beyond the arc (1.2, 2.5, 6 m).
///   The integral's error is the FE gradient's ∂p/∂n on the arc: 2.8e-2 → 7.0e-3 (rate 2.0)
///   from 10×6 to 20×12 cells per 90° × radius; the infinite elements' 4.8e-4 → 3.0e-5.
/// * b = 1: the integral of the *exact* arc field reproduces it to round-off at every
///   distance (the Green function and its mode sum are right); the FE field itself is off by
///   tens of % (the integral of it: 0.25 at 1.2 m), because the infinite elements expand
///   mode 1 in k, not k₁, and reflect it (their error 0.08 at 1.2 m, 0.27 at 2.5 m, 0.62 at
///   6 m): the disagreement the report's table shows in the chain's upper bands.
#[test]
fn kirchhoff_helmholtz_over_the_arc_against_exact_duct_fields() {
    use railnoise::fe_chain::kirchhoff::DuctGreen;
    use railnoise_core::{c64, Air};
    use railnoise_fem::Par;
    use railnoise_helmholtz::exact::hankel2;
    use railnoise_helmholtz::field::surface_samples;
    use railnoise_helmholtz::infinite::Envelope;
    use railnoise_helmholtz::model::{
        fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec,
    };
    use railnoise_helmholtz::sources::NormalVelocity;
    use railnoise_mesh::{cylindrical_shell, Axis, CellType};

    let (a, r_arc, l, k) = (0.3, 0.8, 0.6, 8.0);
    let air = Air::default();
    let rho = air.density;
    let f = k * air.speed_of_sound / (2.0 * std::f64::consts::PI);
    let omega = 2.0 * std::f64::consts::PI * f;
    let q1 = std::f64::consts::PI / l;
    let k1 = (k * k - q1 * q1).sqrt();
    let h = |n: f64, z: f64| hankel2(n, c64::new(z, 0.0)).unwrap();
    let (n0, n1) = (h(0.0, k * a), h(0.0, k1 * a));
    let psi = move |x: f64| (q1 * (x + 0.5 * l)).cos();
    let exact = move |b: f64, x: [f64; 3]| {
        let r = x[1].hypot(x[2]);
        h(0.0, k * r) / n0 + b * psi(x[0]) * h(0.0, k1 * r) / n1
    };
    let dpdr = move |b: f64, x: [f64; 3]| {
        let r = x[1].hypot(x[2]);
        -k * h(1.0, k * r) / n0 - b * psi(x[0]) * k1 * h(1.0, k1 * r) / n1
    };
    let i = c64::new(0.0, 1.0);
    let model_of = |n_theta: usize, n_radial: usize| {
        let mesh = cylindrical_shell(
            a,
            r_arc,
            std::f64::consts::FRAC_PI_2,
            n_theta,
            n_radial,
            &Axis::uniform(-0.5 * l, 0.5 * l, 6).unwrap(),
            CellType::Hex27,
        )
        .unwrap();
        AcousticModel::new(
            fe_space_from_mesh(&mesh).unwrap(),
            ModelSpec {
                air,
                absorption_np_per_m: 0.0,
                admittance: vec![],
                infinite: Some(InfiniteBoundary {
                    face_set: "outer".into(),
                    envelope: Envelope::cylinder_along_x(0.0, 0.0),
                    order: 6,
                }),
            },
        )
        .unwrap()
    };
    let receivers = [(1.2, 30.0, 0.1), (2.5, 60.0, 0.1), (6.0, 45.0, -0.2)];
    // worst KH and IE error of b = 0 per mesh
    let mut worst = Vec::new();
    for (b, n_theta, n_radial) in [(0.0, 10, 6), (0.0, 20, 12), (1.0, 10, 6)] {
        let model = model_of(n_theta, n_radial);
        let mut solver = model.analysed_solver(Par::Seq).unwrap();
        // n out of the fluid is −r̂ on the inner wall: v_n = ∂p/∂n/(−iωρ) = ∂p/∂r/(iωρ)
        let src = NormalVelocity {
            face_set: "inner".into(),
            density: rho,
            velocity: move |x: [f64; 3], _n: [f64; 3]| dpdr(b, x) / (i * omega * rho),
        };
        let sol = model.solve(f, &[&src], &mut solver).unwrap();
        let samples = surface_samples(&model, &sol, "outer", 1.0, None).unwrap();
        // the same arc samples with the exact p and ∂p/∂n
        let exact_samples: Vec<_> = samples
            .iter()
            .map(|s| {
                let mut t = *s;
                let r = s.x[1].hypot(s.x[2]);
                t.p = exact(b, s.x);
                t.dpdn = dpdr(b, s.x) * (s.normal[1] * s.x[1] + s.normal[2] * s.x[2]) / r;
                t
            })
            .collect();
        let (mut w_kh, mut w_ie) = (0.0f64, 0.0f64);
        for (r, theta_deg, x) in receivers {
            let t = f64::to_radians(theta_deg);
            let p = [x, r * t.cos(), r * t.sin()];
            let green = DuctGreen::new(c64::new(k, 0.0), l, 0.0, r - r_arc).unwrap();
            let pe = exact(b, p);
            let rel = |q: c64| (q - pe).norm() / pe.norm();
            let kh = green.integrate(&samples, p).unwrap();
            let ie = model.evaluate(&sol, p).unwrap();
            let kh_exact = green.integrate(&exact_samples, p).unwrap();
            eprintln!(
                "b = {b}, {n_theta}×{n_radial} cells, r = {r} m ({} modes): KH of the FE field \
                 {:.2e}, IE {:.2e}, KH of the exact arc field {:.2e}",
                green.n_modes(),
                rel(kh),
                rel(ie),
                rel(kh_exact)
            );
            assert!(
                rel(kh_exact) < 1e-9,
                "b = {b}, r = {r}: {:e}",
                rel(kh_exact)
            );
            w_kh = w_kh.max(rel(kh));
            w_ie = w_ie.max(rel(ie));
        }
        if b == 0.0 {
            worst.push((w_kh, w_ie));
        }
    }
    // b = 0: the integral's error is that of the FE gradient ∂p/∂n on the arc, O(h²)
    let rate = (worst[0].0 / worst[1].0).log2();
    eprintln!(
        "b = 0: KH {:.2e} → {:.2e} (rate {rate:.2}), IE {:.2e} → {:.2e}",
        worst[0].0, worst[1].0, worst[0].1, worst[1].1
    );
    assert!(rate > 1.7, "KH rate {rate}");
    assert!(worst[1].0 < 1e-2, "KH {:e}", worst[1].0);
    assert!(worst[1].1 < 1e-3, "IE {:e}", worst[1].1);
}

/// `--track` reaches the dry run as it reaches the run: its keys are those of the scenario
/// that names the same track model, and not those of the default track.
#[test]
fn the_dry_run_applies_the_track_option_as_the_run_does() {
    let tmp = TempDir::new("dry-track");
    let plain = small_scenario(tmp.path(), 125.0);
    let out = tmp.path().join("out");
    let keys = |scenario: &Path, extra: &[&str]| fe_plan_keys(scenario, &out, extra);
    // the same scenario, naming the periodic track itself
    let text = std::fs::read_to_string(&plain).unwrap();
    let mut s = Scenario::from_toml_str(&text, "small.toml").unwrap();
    s.track.model = railnoise::scenario::FeTrackModel::Periodic;
    let periodic = tmp.path().join("periodic.toml");
    std::fs::write(&periodic, toml::to_string(&s).unwrap()).unwrap();
    let by_option = keys(&plain, &["--track", "periodic"]);
    let by_scenario = keys(&periodic, &[]);
    let finite = keys(&plain, &[]);
    assert_eq!(by_option.len(), 2);
    assert_eq!(by_option, by_scenario);
    assert!(by_option.iter().zip(&finite).all(|(a, b)| a != b));
}
