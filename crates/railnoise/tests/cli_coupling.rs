//! The coupling verification commands: `railnoise verify piston`.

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
