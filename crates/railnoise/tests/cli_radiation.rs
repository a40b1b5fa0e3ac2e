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
