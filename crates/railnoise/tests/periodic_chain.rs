//! The FE chain on the infinite periodic track (`track.model = "periodic"`, `run --track
//! periodic`): the scenario's choices and their errors, the transfer of the periodic track's
//! span fields onto the air's face sets (volume velocity conserved per face set), and, slow
//! (RAILNOISE_SLOW_TESTS=1), the run end to end with its comparison report and the resume
//! keyed by the track model.

#[allow(dead_code)]
mod common;

use railnoise::fe_chain::domain::{coarse_air, p2_space, AirGeometry, RAIL_SET, SLAB_SET};
use railnoise::fe_chain::track_model::ChainTrack;
use railnoise::scenario::{ContactPosition, FeTrackModel};
use railnoise::{Scenario, ScenarioError};
use railnoise_core::c64;

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

/// The seed scenario's TOML with `[track]` replaced by `section`.
fn with_track(section: &str) -> String {
    let mut t: toml::Table = Scenario::seed().to_toml_string().parse().unwrap();
    t.remove("track");
    format!("{}\n[track]\n{section}\n", toml::to_string(&t).unwrap())
}

#[test]
fn track_model_defaults_to_the_8_span_model_and_unknown_values_name_the_allowed_set() {
    let s = Scenario::seed();
    assert_eq!(s.track.model, FeTrackModel::Fe8Span);
    assert_eq!(s.track.contact, ContactPosition::MidSpan);
    let p = Scenario::from_toml_str(&with_track("model = \"periodic\""), "t.toml").unwrap();
    assert_eq!(p.track.model, FeTrackModel::Periodic);
    let e = Scenario::from_toml_str(&with_track("model = \"periodc\""), "t.toml").unwrap_err();
    match &e {
        ScenarioError::Parse { message, .. } => {
            assert!(message.contains("track.model"), "{message}");
            assert!(
                message.contains("fe-8-span") && message.contains("periodic"),
                "{message}"
            );
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    // the finite model has its contact at mid-span only
    let e = Scenario::from_toml_str(&with_track("contact = \"support\""), "t.toml").unwrap_err();
    assert!(
        matches!(&e, ScenarioError::UnknownChoice { key, value, .. } if key == "track.contact" && value == "support"),
        "{e:?}"
    );
    let ok = Scenario::from_toml_str(
        &with_track("model = \"periodic\"\ncontact = \"support\""),
        "t.toml",
    )
    .unwrap();
    assert_eq!(ok.track.contact, ContactPosition::Support);
}

#[test]
fn run_track_option_rejects_an_unknown_model() {
    let out = common::railnoise()
        .args(["run", "--model", "fe", "--track", "infinite", "--out"])
        .arg(std::env::temp_dir().join("railnoise-periodic-chain-none"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("fe-8-span") && err.contains("periodic"),
        "{err}"
    );
}

/// The periodic track's span fields through the chain's conservative transfer onto the
/// coarse air's rail and slab face sets: the air side's volume velocity ∮ v·n dS (n out of
/// the air) against the structure's own −∫ v_n dS (n out of the structure) over the air's
/// stretch of track. The rail is a closed body to both sides (its net volume velocity is
/// the small compression term), so its difference is measured against the flux that does
/// not cancel, ∫|v_n| dS; the slab's top is open and is measured against its own. Measured
/// (400 Hz, mid-span), against the structure's centroid-rule Q: rail ΔQ 1.4e-4 of ∫|v_n| dS,
/// slab 5e-16 of Q (the closest-point transfer before the correction: 0.5 % and 0.75 %);
/// against the transfer's own quadrature of the structure's Q, round-off.
#[test]
fn periodic_surface_velocity_reaches_the_air_with_its_volume_velocity() {
    let mut s = Scenario::seed();
    s.track.model = FeTrackModel::Periodic;
    let g = AirGeometry::fixture();
    let half = 0.5 * g.length;
    let space = p2_space(&coarse_air().unwrap(), &g).unwrap();
    let contacts: &[ContactPosition] = if slow() {
        &[ContactPosition::MidSpan, ContactPosition::Support]
    } else {
        &[ContactPosition::MidSpan]
    };
    for &contact in contacts {
        s.track.contact = contact;
        let t = ChainTrack::periodic(&s, Some(0.2), g.length, false).unwrap();
        let maps = t.maps(&space, [RAIL_SET, SLAB_SET], 1.2, half).unwrap();
        let f = 400.0;
        let omega = 2.0 * std::f64::consts::PI * f;
        let band = t.band(f).unwrap();
        assert!(band.receptance.norm() > 1e-10 && band.receptance.norm() < 1e-7);
        let force = c64::new(-1.0, 0.0);
        let u = band.displacement(force);
        for (k, map) in maps.iter().enumerate() {
            let air = map.source(&u, omega).unwrap();
            // n out of the air, as the structure's −∫ v_n dS below
            let q_air = -air.air_volume_velocity();
            let q_struct = -band.volume_velocity(k, force, half);
            let flux: f64 = band
                .faces(k)
                .iter()
                .filter(|x| x.centroid[0].abs() <= half)
                .map(|x| x.normal_velocity.norm() * x.area)
                .sum();
            let e_air = air.normal_velocity_energy();
            let e_struct = band.normal_velocity_energy(k, 1.0, half);
            let scale = if k == 0 { flux } else { q_struct.norm() };
            let rel = (q_air - q_struct).norm() / scale;
            eprintln!(
                "{contact:?} set {k}: Q air {q_air:.4e}, Q structure {q_struct:.4e}, \
                 ∫|v_n| dS {flux:.4e}: ΔQ {rel:.3e} of the scale; ∮|v_n|² air/structure \
                 {:.4}; gap {:.2e} m",
                e_air / e_struct,
                map.max_gap
            );
            assert!(rel < 0.02, "{contact:?} set {k}: {rel}");
            // the transfer's own books: the structure's quadrature Q restored to round-off
            assert!(
                air.volume_velocity_defect < 1e-12,
                "{contact:?} set {k}: {:e}",
                air.volume_velocity_defect
            );
            // the centroid rule of the structure's faces against the air's quadrature: 1.03
            // (rail) and 1.23 (slab) here, 1.09 and 1.17 for the 8-span model
            assert!((e_air / e_struct - 1.0).abs() < 0.35, "{contact:?} set {k}");
        }
    }
}

/// `run --model fe --track periodic` on one band, coarse: the comparison files and JSON, and
/// an 8-span rerun into the same folder recomputes the band (the artifact key names the
/// track model). Minutes in the dev profile: RAILNOISE_SLOW_TESTS=1.
#[test]
fn run_with_the_periodic_track_reports_three_models_and_does_not_resume_an_8_span_run() {
    if !slow() {
        eprintln!("skipped: set RAILNOISE_SLOW_TESTS=1");
        return;
    }
    let dir = std::env::temp_dir().join(format!("railnoise-periodic-chain-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut s = Scenario::seed();
    // the coarse air (level 0) resolves up to the 315 Hz band
    s.bands.from_hz = 250.0;
    s.bands.to_hz = 250.0;
    s.acoustic_domain.infinite_element_order = 2;
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, s.to_toml_string()).unwrap();
    let out = dir.join("out");
    let run = |track: &str| -> serde_json::Value {
        let o = common::railnoise()
            .args(["run", "--model", "fe", "--level", "0", "--wheel-h", "0.08"])
            .args(["--rail-h", "0.2", "--no-vtu", "--json", "--track", track])
            .arg(&scenario)
            .arg("--out")
            .arg(&out)
            .env_remove("RAILNOISE_FE_STOP_AFTER")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let p = run("periodic");
    assert_eq!(p["computed_bands"], 1);
    let rows = p["track_models"]
        .as_array()
        .expect("track_models in summary.json");
    assert_eq!(rows.len(), 1);
    let a = &rows[0]["a_r_m_per_n"];
    for m in ["fe_8_span", "periodic", "analytic"] {
        let v = a[m].as_f64().unwrap();
        assert!(v > 1e-10 && v < 1e-7, "{m}: {v}");
    }
    let d = &rows[0]["decay_rate_db_per_m"];
    assert!(d["periodic"].as_f64().unwrap() > 0.0);
    assert!(out.join("track_models.svg").is_file());
    let csv = std::fs::read_to_string(out.join("track_models.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2, "{csv}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Track models"), "{md}");
    // the same folder, the 8-span model: the band is recomputed, not read back
    let f = run("fe-8-span");
    assert_eq!(f["computed_bands"], 1);
    assert!(f.get("track_models").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}
