//! The acoustic verification commands: `railnoise verify sphere|dipole-sphere|cylinder|image-source`.

#[allow(dead_code)]
mod common;
use common::{json, railnoise};

#[test]
fn verify_sphere_prints_the_issue_fields() {
    let v = json(&[
        "verify",
        "sphere",
        "--ka",
        "2",
        "--order",
        "2",
        "--ie-order",
        "1",
        "--elements-per-wavelength",
        "8",
        "--outer-radius",
        "2",
        "--json",
    ]);
    for key in [
        "case",
        "rel_l2_error",
        "max_rel_error_at_receivers",
        "ndof",
        "assemble_s",
        "solve_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["case"], "sphere");
    // NGSolve + PML reaches 4.5e-3 on this geometry
    assert!(v["rel_l2_error"].as_f64().unwrap() < 4.5e-3, "{v}");
    assert!(
        v["max_rel_error_at_receivers"].as_f64().unwrap() < 4.5e-3,
        "{v}"
    );
}

#[test]
fn verify_cylinder_and_dipole_run() {
    for case in ["cylinder", "dipole-sphere"] {
        let v = json(&["verify", case, "--json"]);
        assert_eq!(v["case"], case);
        assert!(v["rel_l2_error"].as_f64().unwrap() < 1e-2, "{v}");
    }
}

#[test]
fn bad_options_are_one_line_errors() {
    for args in [
        &["verify", "sphere", "--ka=-1"][..],
        &["verify", "cylinder", "--ie-order", "11"][..],
        &["verify", "sphere", "--order", "3"][..],
    ] {
        let out = railnoise().args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("railnoise: error"), "{err}");
    }
}

#[test]
fn export_matrix_writes_a_system_that_re_solves_to_the_same_pressure() {
    use railnoise_fem::{
        c64, read_matrix_market, read_vector_market, FillOrdering, LinearSolver, SparseLu,
    };
    let dir = std::env::temp_dir().join(format!("railnoise-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let v = json(&[
        "verify",
        "sphere",
        "--ka",
        "1",
        "--order",
        "1",
        "--elements-per-wavelength",
        "4",
        "--json",
        "--export-matrix",
        d,
    ]);
    let ndof = v["ndof"].as_u64().unwrap() as usize;
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["n_dofs"].as_u64().unwrap() as usize, ndof);
    assert!(manifest["convention"]
        .as_str()
        .unwrap()
        .contains("e^{+iωt}"));
    let f = &manifest["frequencies"][0];
    // ka = 1, a = 0.5 m, c = 340 m/s
    let f_hz = f["frequency_hz"].as_f64().unwrap();
    assert!(
        (f_hz - 340.0 / std::f64::consts::PI).abs() < 1e-9 * f_hz,
        "{f_hz}"
    );
    let file = |name: &str| dir.join(format!("{name}.mtx"));
    // A = Σ c_i M_i from the manifest's coefficients
    let mut a: Option<railnoise_fem::SparseMatrix<c64>> = None;
    for (name, c) in f["coefficients"].as_object().unwrap() {
        let m = read_matrix_market(&file(name)).unwrap();
        assert_eq!(m.n(), ndof, "{name}");
        let c = c64::new(c[0].as_f64().unwrap(), c[1].as_f64().unwrap());
        a = Some(match a {
            None => {
                let mut s = m.clone();
                s.values_mut().iter_mut().for_each(|x| *x *= c);
                s
            }
            Some(acc) => {
                // same pattern for every exported matrix of one model
                assert_eq!(acc.pattern().as_ref(), m.pattern().as_ref(), "{name}");
                let mut s = acc;
                for (x, y) in s.values_mut().iter_mut().zip(m.values()) {
                    *x += c * *y;
                }
                s
            }
        });
    }
    let a = a.unwrap();
    // K and M are symmetric away from the envelope (nodes where the
    // infinite elements' C has no entry); the infinite elements are not
    let n_fe = ndof
        - manifest["unknowns"]
            .as_str()
            .unwrap()
            .split("then ")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse::<usize>().ok())
            .unwrap();
    let c = read_matrix_market(&file("C")).unwrap();
    let interior: Vec<bool> = (0..ndof)
        .map(|j| {
            j < n_fe
                && c.pattern()
                    .column(j)
                    .iter()
                    .all(|&i| c.get(i, j).norm() == 0.0)
        })
        .collect();
    assert!(interior.iter().filter(|&&b| b).count() > n_fe / 4);
    for name in ["K", "M"] {
        let m = read_matrix_market(&file(name)).unwrap();
        let mut max: f64 = 0.0;
        let mut asym: f64 = 0.0;
        for j in (0..n_fe).filter(|&j| interior[j]) {
            for &i in m.pattern().column(j) {
                if interior[i] {
                    max = max.max(m.get(i, j).norm());
                    asym = asym.max((m.get(i, j) - m.get(j, i)).norm());
                }
            }
        }
        assert!(
            asym <= 1e-14 * max,
            "{name}: interior asymmetry {asym:e} of {max:e}"
        );
    }
    assert!(
        a.asymmetry() > 1e-6,
        "the infinite elements make A unsymmetric"
    );
    // re-solve with an independent ordering and compare with railnoise's solution
    let rhs = read_vector_market(&file(f["rhs"].as_str().unwrap())).unwrap();
    let p = read_vector_market(&file(f["solution"].as_str().unwrap())).unwrap();
    assert_eq!((rhs.len(), p.len()), (ndof, ndof));
    let mut lu = SparseLu::<c64>::new().with_ordering(FillOrdering::Faer);
    lu.analyse(a.pattern()).unwrap();
    lu.factorise(&a).unwrap();
    let mut x = rhs.clone();
    lu.solve_in_place(&mut x).unwrap();
    let scale = p.iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert!(scale > 0.0);
    let diff = x
        .iter()
        .zip(&p)
        .map(|(u, w)| (u - w).norm())
        .fold(0.0, f64::max);
    assert!(
        diff < 1e-8 * scale,
        "re-solve differs by {:.1e}",
        diff / scale
    );
    let _ = std::fs::remove_dir_all(&dir);
}
