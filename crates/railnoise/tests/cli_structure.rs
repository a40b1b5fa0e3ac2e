//! The structure commands: `railnoise verify newmark-sdof|beam`, `receptance`, `modes`.

#[allow(dead_code)]
mod common;
use common::{json, railnoise};

#[test]
fn verify_newmark_sdof_converges_at_second_order() {
    let e1 = json(&[
        "verify",
        "newmark-sdof",
        "--dt",
        "0.01",
        "--damping-ratio",
        "0.05",
        "--json",
    ])["max_rel_error"]
        .as_f64()
        .unwrap();
    let e2 = json(&[
        "verify",
        "newmark-sdof",
        "--dt",
        "0.005",
        "--damping-ratio",
        "0.05",
        "--json",
    ])["max_rel_error"]
        .as_f64()
        .unwrap();
    approx::assert_abs_diff_eq!((e1 / e2).log2(), 2.0, epsilon = 0.1);
    assert!(e1 < 1e-3);
}

#[test]
fn verify_newmark_sdof_rejects_a_negative_step_in_one_line() {
    let out = railnoise()
        .args(["verify", "newmark-sdof", "--dt=-0.01"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("dt") && err.lines().count() == 1, "{err}");
}

#[test]
fn receptance_rejects_an_inverted_range_in_one_line() {
    let out = railnoise()
        .args([
            "receptance",
            "rail",
            "--from",
            "500",
            "--to",
            "100",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("to_hz") && err.lines().count() == 1, "{err}");
}

#[test]
fn verify_beam_pinned_is_within_one_percent() {
    let v = json(&["verify", "beam", "--support", "pinned", "--json"]);
    assert!(v["max_rel_error"].as_f64().unwrap() < 0.01);
    assert_eq!(v["modes"].as_array().unwrap().len(), 3);
}

#[test]
fn receptance_wheel_json_has_the_documented_schema() {
    let v = json(&[
        "receptance",
        "wheel",
        "--from",
        "50",
        "--to",
        "200",
        "--per-band",
        "1",
        "--h",
        "0.1",
        "--json",
    ]);
    let pts = v["receptance"].as_array().unwrap();
    // one point per 1/3 octave from 50 Hz, plus the 200 Hz end
    assert!((7..=8).contains(&pts.len()), "{v}");
    approx::assert_relative_eq!(pts[0]["frequency_hz"].as_f64().unwrap(), 50.0);
    approx::assert_relative_eq!(pts[pts.len() - 1]["frequency_hz"].as_f64().unwrap(), 200.0);
    for p in pts {
        let mut keys: Vec<&str> = p.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        keys.sort_unstable();
        assert_eq!(keys, ["frequency_hz", "im", "magnitude", "phase_rad", "re"]);
        let num = |k: &str| {
            p[k].as_f64()
                .unwrap_or_else(|| panic!("{k} missing in {p}"))
        };
        let (f, re, im, mag, ph) = (
            num("frequency_hz"),
            num("re"),
            num("im"),
            num("magnitude"),
            num("phase_rad"),
        );
        assert!((50.0 * 0.99..=200.0 * 1.01).contains(&f));
        approx::assert_relative_eq!(mag, re.hypot(im), max_relative = 1e-9);
        approx::assert_abs_diff_eq!(ph, im.atan2(re), epsilon = 1e-9);
        // passive; below the wheel's first mode (~190 Hz) mass-like, Re a < 0
        assert!(im <= 0.0, "{p}");
        if f < 150.0 {
            assert!(re < 0.0, "{p}");
        }
    }
}

#[test]
fn modes_wheel_json_lists_the_requested_modes() {
    let v = json(&["modes", "wheel", "--count", "4", "--h", "0.1", "--json"]);
    let m = v["modes"].as_array().unwrap();
    assert_eq!(m.len(), 4, "{v}");
    let f: Vec<f64> = m
        .iter()
        .map(|x| x["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(f[0] >= 1.0 && f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    assert!(v["dofs"].as_u64().unwrap() > 1000);
}

#[test]
fn export_matrix_writes_symmetric_matrices_and_a_manifest() {
    let dir = std::env::temp_dir().join(format!("railnoise-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let v = json(&[
        "modes",
        "wheel",
        "--count",
        "1",
        "--h",
        "0.1",
        "--json",
        "--export-matrix",
        dir.to_str().unwrap(),
    ]);
    let n = v["dofs"].as_u64().unwrap() as usize;
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["dofs"].as_u64().unwrap() as usize, n);
    assert!(manifest["sign_convention"]
        .as_str()
        .unwrap()
        .contains("e^{+iωt}"));
    for name in ["K.mtx", "K_eta.mtx", "C.mtx", "M.mtx"] {
        assert!(
            manifest["files"][name].is_string(),
            "{name} not in {manifest}"
        );
        let a = railnoise_fem::read_matrix_market(&dir.join(name)).unwrap();
        assert_eq!(a.n(), n, "{name}");
        assert!(a.asymmetry() < 1e-12, "{name}: asymmetry {}", a.asymmetry());
    }
    let m = railnoise_fem::read_matrix_market(&dir.join("M.mtx")).unwrap();
    assert!(m.values().iter().any(|v| v.re > 0.0));
    // the load: one unit entry at the contact DOF
    let f = std::fs::read_to_string(dir.join("f.mtx")).unwrap();
    let vals: Vec<f64> = f
        .lines()
        .skip(2)
        .map(|l| l.trim().parse().unwrap())
        .collect();
    assert_eq!(vals.len(), n);
    let c = manifest["contact_dof"].as_u64().unwrap() as usize;
    assert_eq!(vals[c], 1.0);
    assert_eq!(vals.iter().filter(|&&x| x != 0.0).count(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn verify_periodic_beam_is_within_1e_6() {
    let v = json(&["verify", "periodic-beam", "--json"]);
    assert!(v["max_rel_error"].as_f64().unwrap() < 1e-6, "{v}");
    assert_eq!(v["elements"].as_u64(), Some(64));
}

#[test]
fn receptance_periodic_json_has_the_schema_plus_decay_rate() {
    let v = json(&[
        "receptance",
        "rigid-rail",
        "--model",
        "periodic",
        "--from",
        "700",
        "--to",
        "710",
        "--per-band",
        "1",
        "--h",
        "0.2",
        "--json",
    ]);
    let pts = v["receptance"].as_array().unwrap();
    assert!(!pts.is_empty() && pts.len() <= 2, "{v}");
    for key in ["frequency_hz", "re", "im", "magnitude", "phase_rad"] {
        assert!(pts[0][key].is_f64(), "{key}: {v}");
    }
    // the rail on pads above the pad resonance: ~1 dB/m (discrete Timoshenko: 0.99)
    let dr = pts[0]["decay_rate_db_per_m"].as_f64().unwrap();
    assert!((0.5..2.0).contains(&dr), "{dr}");
    // a passive point receptance: Im a ≤ 0 under e^{+iωt}
    assert!(pts[0]["im"].as_f64().unwrap() < 0.0);
    assert_eq!(v["model"], "periodic");
}

#[test]
fn receptance_wheel_has_no_periodic_model() {
    let out = railnoise()
        .args(["receptance", "wheel", "--model", "periodic", "--json"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--model periodic"));
}
