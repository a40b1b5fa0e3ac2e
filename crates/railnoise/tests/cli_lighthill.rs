//! `railnoise verify quadrupole|vortex-pair`.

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
