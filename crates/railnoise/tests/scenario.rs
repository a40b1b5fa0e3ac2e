//! The scenario: TOML round trip, unknown keys, ranges; and the commands that show and check it.

use railnoise::{Scenario, ScenarioError};
use std::process::Command;

fn railnoise() -> Command {
    Command::new(env!("CARGO_BIN_EXE_railnoise"))
}

#[test]
fn seed_scenario_is_valid_and_round_trips_through_toml() {
    let seed = Scenario::seed();
    seed.validate().unwrap();
    let text = seed.to_toml_string();
    let back = Scenario::from_toml_str(&text, "seed.toml").unwrap();
    assert_eq!(back, seed);
    approx::assert_relative_eq!(seed.operation.speed_m_per_s(), 97.2222, epsilon = 1e-4);
    assert_eq!(seed.bands.band_set().unwrap().len(), 18);
}

#[test]
fn unknown_key_is_an_error_naming_the_key() {
    let text = Scenario::seed()
        .to_toml_string()
        .replace("diameter = 0.92", "diameter = 0.92\ndiamter = 1.0");
    match Scenario::from_toml_str(&text, "bad.toml") {
        Err(ScenarioError::Parse { file, message }) => {
            assert_eq!(file, "bad.toml");
            assert!(message.contains("diamter"), "{message}");
            assert!(message.contains("line"), "{message}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn out_of_range_value_names_key_value_and_range() {
    let text = Scenario::seed()
        .to_toml_string()
        .replace("poisson_ratio = 0.2", "poisson_ratio = 0.7");
    match Scenario::from_toml_str(&text, "bad.toml") {
        Err(ScenarioError::OutOfRange {
            key,
            value,
            allowed,
        }) => {
            assert_eq!(key, "slab_track.slab.material.poisson_ratio");
            assert_eq!(value, 0.7);
            assert!(allowed.contains("0.499"), "{allowed}");
        }
        other => panic!("expected an out-of-range error, got {other:?}"),
    }
    let mut s = Scenario::seed();
    s.operation.speed_kmh = f64::NAN;
    assert!(
        matches!(s.validate(), Err(ScenarioError::OutOfRange { ref key, .. }) if key == "operation.speed_kmh")
    );
    // A choice outside its set is refused when the file is read, naming the key and the set.
    let text = Scenario::seed()
        .to_toml_string()
        .replace("model = \"fixed\"", "model = \"rigid\"");
    match Scenario::from_toml_str(&text, "rigid.toml") {
        Err(ScenarioError::Parse { file, message }) => {
            assert_eq!(file, "rigid.toml");
            assert!(message.contains("(contact.model)"), "{message}");
            assert!(message.contains("`rigid`"), "{message}");
            assert!(
                message.contains("fixed") && message.contains("hertz"),
                "{message}"
            );
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn scenario_show_output_passes_scenario_check() {
    let out = railnoise().args(["scenario", "show"]).output().unwrap();
    assert!(out.status.success());
    let path = std::env::temp_dir().join(format!("railnoise-seed-{}.toml", std::process::id()));
    std::fs::write(&path, &out.stdout).unwrap();
    let check = railnoise()
        .args(["scenario", "check", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    assert_eq!(v["valid"], true);
    std::fs::write(&path, "title = 3\n").unwrap();
    let bad = railnoise()
        .args(["scenario", "check"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(
        err.trim().lines().count(),
        1,
        "one-line error expected, got {err}"
    );
    let _ = std::fs::remove_file(&path);
}

#[test]
fn bands_json_lists_centres_edges_and_labels() {
    let out = railnoise()
        .args(["bands", "--from", "100", "--to", "5000", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let bands = v["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 18);
    assert_eq!(bands[0]["label"], "100");
    assert_eq!(bands[17]["label"], "5000");
    let c = bands[10]["centre_hz"].as_f64().unwrap();
    approx::assert_relative_eq!(c, 1000.0, max_relative = 1e-12);
    let oct = railnoise()
        .args([
            "bands", "--from", "63", "--to", "8000", "--octave", "--json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&oct.stdout).unwrap();
    assert_eq!(v["bands"].as_array().unwrap().len(), 8);
    let bad = railnoise()
        .args(["bands", "--from", "5000", "--to", "100"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
}
