//! The FE rolling-noise chain (`railnoise run --model fe`) end to end on a coarse, fast
//! configuration: two low bands, the coarse air fixture, infinite elements of order 2,
//! coarse FE wheel and rail. The error variants are tested through the library.

#[allow(dead_code)]
mod common;

use std::path::Path;

use common::railnoise;
use railnoise::fe_chain::{run_fe, run_gmsh_with, AirSource, FeChainError, FeOptions};
use railnoise::Scenario;

struct TempDir(std::path::PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let p = std::env::temp_dir().join(format!("railnoise-fe-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn small_scenario(dir: &Path, to_hz: f64) -> std::path::PathBuf {
    let mut s = Scenario::seed();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = to_hz;
    s.acoustic_domain.infinite_element_order = 2;
    let p = dir.join("small.toml");
    std::fs::write(&p, toml::to_string(&s).unwrap()).unwrap();
    p
}

const FE_ARGS: [&str; 9] = [
    "run",
    "--model",
    "fe",
    "--level",
    "0",
    "--wheel-h",
    "0.08",
    "--rail-h",
    "0.2",
];

/// `run --dry-run --json`: the FE bands of the store, in band order.
fn planned(scenario: &Path, out: &Path) -> Vec<serde_json::Value> {
    let o = railnoise()
        .args(FE_ARGS)
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(["--dry-run", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    j["stages"].as_array().unwrap().clone()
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
        "p_100.vtu",
        "p_125.vtu",
    ] {
        assert!(out.join(f).exists(), "{f}");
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
