//! The coupling verification commands: `railnoise verify piston|shell`.

#[allow(dead_code)]
mod common;
use common::{json, railnoise};

#[test]
fn verify_piston_prints_the_issue_fields() {
    let v = json(&[
        "verify",
        "piston",
        "--ka",
        "2",
        "--elements-per-wavelength",
        "4",
        "--json",
    ]);
    for key in [
        "rel_error_on_axis",
        "rel_error_fe",
        "rel_error_ie",
        "dofs",
        "solve_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    // measured 4.8e-4 on this mesh (3 Q2 cells per 45°, IE order 8)
    assert!(v["rel_error_on_axis"].as_f64().unwrap() < 1e-3, "{v}");
    assert!(v["volume_velocity_defect"].as_f64().unwrap() < 1e-13, "{v}");
}

#[test]
fn bad_piston_options_are_one_line_errors() {
    for (args, word) in [
        (&["verify", "piston", "--ka=-1"][..], "--ka"),
        (&["verify", "piston", "--ie-order", "11"][..], "--ie-order"),
        (
            &["verify", "piston", "--outer-radius", "1"][..],
            "--outer-radius",
        ),
    ] {
        let out = railnoise().args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(word), "{args:?}: {err}");
    }
}

#[test]
fn verify_shell_prints_the_issue_fields() {
    // measured 3.5e-4 (u_r) and 4.9e-5 (pressure) in water at the defaults
    let v = json(&[
        "verify", "shell", "--fluid", "water", "--mode", "0", "--json",
    ]);
    assert!(v["rel_error"].as_f64().unwrap() < 1e-3, "{v}");
    assert!(v["fluid_loading"].as_f64().unwrap() > 0.1, "{v}");
    let out = railnoise()
        .args(["verify", "shell", "--mode", "2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mode"));
}
