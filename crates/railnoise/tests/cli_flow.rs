//! `railnoise flow` and `railnoise verify tgv|cavity|cylinder`.

use std::process::Command;

fn railnoise() -> Command {
    Command::new(env!("CARGO_BIN_EXE_railnoise"))
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = railnoise().args(args).output().expect("runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn verify_tgv_gives_the_dissipation_history() {
    let v = json(&[
        "verify", "tgv", "--n", "8", "--re", "100", "--t-end", "0.2", "--dt", "0.05", "--json",
    ]);
    for key in ["peak_dissipation", "peak_time", "cell_steps_per_s"] {
        assert!(v[key].is_number(), "{key} in {v}");
    }
    let series = v["series"].as_array().unwrap();
    assert_eq!(series.len(), 5);
    for key in ["t", "k", "dkdt", "two_nu_enstrophy"] {
        assert!(series[0][key].is_number());
    }
    // K starts at 1/8 for the Taylor–Green field.
    assert!((series[0]["k"].as_f64().unwrap() - 0.125).abs() < 0.01);
}

#[test]
fn verify_cavity_gives_centre_lines() {
    let v = json(&[
        "verify", "cavity", "--re", "100", "--n", "16", "--t-max", "2", "--json",
    ]);
    let u = v["u_centreline"].as_array().unwrap();
    assert_eq!(u.len(), 18);
    assert_eq!(u.last().unwrap()[1].as_f64().unwrap(), 1.0);
    assert!(v["v_centreline"].as_array().unwrap().len() == 18);
    assert!(v["ghia_rms_u"].is_number());
}

#[test]
fn verify_cylinder_reports_strouhal_and_drag() {
    let v = json(&[
        "verify",
        "cylinder",
        "--re",
        "100",
        "--cells-per-diameter",
        "4",
        "--t-end",
        "1",
        "--json",
    ]);
    assert!(v.get("strouhal").is_some() && v["drag_coefficient"].is_number());
}

#[test]
fn flow_runs_writes_outputs_and_resumes() {
    let dir = std::env::temp_dir().join(format!("railnoise-cli-flow-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut s = railnoise::Scenario::seed();
    s.les.grid.spacing = 0.1;
    s.les.grid.vtk_every = 2;
    s.les.grid.checkpoint_every = 2;
    let file = dir.join("coarse.toml");
    std::fs::write(&file, s.to_toml_string()).unwrap();
    let out = dir.join("out");
    let f = file.to_str().unwrap();
    let o = out.to_str().unwrap();
    let v = json(&["flow", f, "--steps", "4", "--out", o, "--json"]);
    assert_eq!(v["steps"], 4);
    assert_eq!(v["resumed"], false);
    assert!(v["resolution"]["cutoff_frequency_4"].as_f64().unwrap() > 0.0);
    assert!(out.join("probes.csv").exists() && out.join("snapshots/flow.pvd").exists());
    let v = json(&["flow", f, "--steps", "6", "--out", o, "--json"]);
    assert_eq!(v["resumed"], true);
    assert_eq!(v["steps_this_run"], 2);
    let rows = std::fs::read_to_string(out.join("probes.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 6);
}

#[test]
fn a_bad_les_grid_setting_is_one_line_and_a_failure() {
    let dir = std::env::temp_dir().join(format!("railnoise-cli-flow-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = railnoise::Scenario::seed().to_toml_string();
    assert!(text.contains("frame = \"seed\""));
    let file = dir.join("bad.toml");
    std::fs::write(
        &file,
        text.replace("frame = \"seed\"", "frame = \"tunnel\""),
    )
    .unwrap();
    let out = railnoise()
        .args(["flow", file.to_str().unwrap(), "--steps", "1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("les.grid.frame"), "{err}");
}

#[test]
fn flow_options_of_verify_cylinder_need_re() {
    // without --re the acoustic cylinder runs: a flow option must not be silently ignored
    for args in [["--t-end", "0"], ["--cells-per-diameter", "1"]] {
        let out = railnoise()
            .args(["verify", "cylinder"])
            .args(args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--re"), "{err}");
    }
}

#[test]
fn verify_tgv_refuses_an_end_time_past_the_dns_reference() {
    let out = railnoise()
        .args([
            "verify", "tgv", "--n", "4", "--t-end", "23090", "--dt", "0.5",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--t-end") && err.contains("(0, 20]"), "{err}");
}
