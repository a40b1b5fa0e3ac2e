//! The reduced radiation verification commands: `railnoise verify point-over-plane --method 2.5d`
//! and `railnoise verify axisymmetric-sphere --order N`.

mod common;
use common::{json, railnoise};

#[test]
fn point_over_plane_2p5d_gives_rel_error() {
    let v = json(&["verify", "point-over-plane", "--method", "2.5d", "--json"]);
    let e = v["rel_error"].as_f64().expect("rel_error");
    // measured 7.9e-4 at 250 Hz, 8 P2/λ, 64 κ
    assert!(e < 2e-3, "{v}");
    assert!(v["n_kappa"].as_u64().expect("n_kappa") >= 48, "{v}");
    assert!(v["ndof"].as_u64().expect("ndof") > 100, "{v}");
}

#[test]
fn axisymmetric_sphere_orders_zero_and_two() {
    for (n, tol) in [("0", 5e-3), ("2", 4e-3)] {
        let v = json(&["verify", "axisymmetric-sphere", "--order", n, "--json"]);
        let e = v["rel_error"].as_f64().expect("rel_error");
        // measured (8 P2/λ): n = 0 3.8e-3, n = 2 2.3e-3
        assert!(e < tol, "order {n}: {v}");
    }
}

#[test]
fn bad_options_name_the_option() {
    let out = railnoise()
        .args(["verify", "axisymmetric-sphere", "--ka=-1"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("ka"), "{err}");
    let out = railnoise()
        .args(["verify", "point-over-plane", "--method", "3d"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
}

/// `run --model fe --radiation 2.5d --dry-run` lists the 2.5D bands (the 2-D problems'
/// sizes and κ counts), not the 3-D air domain's.
#[test]
fn dry_run_lists_the_reduced_bands() {
    let dir = std::env::temp_dir().join(format!("railnoise-dry-2p5d-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = railnoise()
        .args([
            "run",
            "--model",
            "fe",
            "--radiation",
            "2.5d",
            "--dry-run",
            "--json",
        ])
        .arg("--out")
        .arg(&dir)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let bands = j["stages"].as_array().expect("stages");
    // the seed's 18 third-octave bands, 100 Hz to 5 kHz
    assert_eq!(bands.len(), 18, "{j}");
    let mut last = 0;
    for b in bands {
        assert_eq!(b["name"], "reduced_band", "{b}");
        let dofs = b["track_dofs"].as_u64().expect("track_dofs");
        assert!(dofs >= last, "DOFs grow with the band: {b}");
        last = dofs;
        assert!(b["n_kappa"].as_u64().expect("n_kappa") >= 24, "{b}");
        assert!(
            b["n_kappa_quadrature"].as_u64() >= b["n_kappa"].as_u64(),
            "{b}"
        );
        assert!(
            b["elements_per_wavelength"].as_f64().expect("epw") >= 8.0 - 1e-9,
            "{b}"
        );
    }
    assert_eq!(bands[17]["band_hz"].as_f64(), Some(5000.0), "{j}");
    // nothing was computed or stored
    assert!(!dir.join("store").exists());
    let text = railnoise()
        .args(["run", "--model", "fe", "--radiation", "2.5d", "--dry-run"])
        .arg("--out")
        .arg(&dir)
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("reduced_band") && !text.contains("acoustic_band"),
        "{text}"
    );
}
