//! `railnoise verify quadrupole|vortex-pair`.

#[allow(dead_code)]
mod common;
use common::json;

#[test]
fn verify_quadrupole_reports_far_field_and_directivity_errors() {
    let v = json(&[
        "verify",
        "quadrupole",
        "--cells-per-sigma",
        "2",
        "--grid-cells-per-sigma",
        "4",
        "--radius-sigmas",
        "3",
        "--json",
    ]);
    let e = v["rel_error_far_field"].as_f64().unwrap();
    let d = v["directivity_max_error_db"].as_f64().unwrap();
    // measured 0.0163 and 0.22 dB on this coarse source grid (0.0089 with 6 cells per σ)
    assert!(e < 0.025, "{v}");
    assert!(d < 0.35, "{v}");
}

#[test]
fn verify_vortex_pair_rejects_a_bad_taper() {
    let out = common::railnoise()
        .args(["verify", "vortex-pair", "--taper", "0.7", "--json"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("source_region.taper"), "{err}");
}

fn openfoam_fixture() -> String {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/openfoam/cylinder_re100"
    )
    .to_string()
}

#[test]
fn lighthill_reads_the_openfoam_fixture_and_writes_band_spectra() {
    let out = std::env::temp_dir().join(format!("railnoise_cli_lighthill_{}", std::process::id()));
    let case = openfoam_fixture();
    let v = json(&[
        "lighthill",
        "--openfoam",
        &case,
        "--axes",
        "yxz",
        "--box",
        "0,0.6,-1.9,0.1,8.4,1.9",
        "--spacing",
        "0.2",
        "--density",
        "1",
        "--speed-of-sound",
        "10",
        "--cells-across",
        "4",
        "--radius",
        "40",
        "--angles",
        "0,90,180,270",
        "--bands",
        "0.1:0.4",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let r = &v["result"];
    // 32-sample blocks every 0.75 s: bins of 1/24 Hz; the wake's Strouhal bin is 4/24
    let res = r["resolution_hz"].as_f64().unwrap();
    assert!((res - 1.0 / 24.0).abs() < 1e-9, "{res}");
    let peak = r["peak_hz"].as_f64().unwrap();
    assert!((peak - 4.0 / 24.0).abs() < 1e-9, "{peak}");
    assert_eq!(r["blocks"].as_u64(), Some(3));
    assert_eq!(r["feed"]["steps"].as_u64(), Some(64));
    let bands = std::fs::read_to_string(out.join("bands.csv")).unwrap();
    assert!(
        bands.starts_with("frequency_hz,r0_mean_square_pa2,r0_spl_db"),
        "{bands}"
    );
    assert!(bands.lines().count() >= 5, "{bands}");
    assert!(out.join("bins.csv").is_file() && out.join("lighthill.json").is_file());
}

#[test]
fn lighthill_rejects_a_box_outside_the_les_and_bad_axes() {
    let case = openfoam_fixture();
    let run = |axes: &str, b: &str| {
        let out = common::railnoise()
            .args(["lighthill", "--openfoam", &case, "--axes", axes, "--box", b])
            .args(["--spacing", "0.2", "--radius", "40", "--out"])
            .arg(std::env::temp_dir().join("railnoise_cli_lighthill_err"))
            .output()
            .unwrap();
        assert!(!out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let e = run("yxz", "0,0.6,-1.9,0.1,20,1.9");
    assert!(e.contains("max_gap"), "{e}");
    let e = run("yyz", "0,0.6,-1.9,0.1,8.4,1.9");
    assert!(e.contains("axes"), "{e}");
}
