//! Vibration outputs of the FE structures through the `railnoise` crate.
//!
//! * Axle box (`railnoise::axle_box`, `railnoise axle-box`): the P2 resonance against its
//!   closed-form estimate, linearity in the roughness, the energy sum, errors, and the CLI.
//!   RAILNOISE_SLOW_TESTS=1 adds the FE wheel + FE slab track run and the regeneration of the
//!   committed FE wheel mode table (`railnoise::wheel_modes`).
//! * Surface velocity (`railnoise::surface_velocity`, `railnoise surface-velocity`): the rigid
//!   wheel limit, linearity, resume from the per-band table, VTU output, errors.

use approx::assert_relative_eq;
use railnoise::axle_box::{axle_box_vibration, AxleBoxModel, AxleBoxOptions};
use railnoise::pipeline::PipelineError;
use railnoise::scenario::RoughnessTable;
use railnoise::Scenario;
use railnoise_core::CoreError;
use std::path::Path;

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

fn run(s: &Scenario, opts: &AxleBoxOptions) -> railnoise::axle_box::AxleBoxResult {
    axle_box_vibration(s, Path::new("."), opts, |_, _| {}).expect("axle-box run")
}

/// Continuous Euler–Bernoulli rail on the pads (Winkler): static stiffness 8EIβ³ with
/// β⁴ = k/(4EI), in series with the contact; P2 ≈ √(K/M)/2π.
fn p2_estimate_hz(s: &Scenario) -> f64 {
    let ei = s.rail.material.youngs_modulus * s.rail.second_moment;
    let k = s.fastener.stiffness / s.fastener.spacing;
    let beta = (k / (4.0 * ei)).powf(0.25);
    let k_track = 8.0 * ei * beta.powi(3);
    let k_eff = 1.0 / (1.0 / k_track + s.contact.receptance);
    (k_eff / s.wheel.unsprung_mass).sqrt() / (2.0 * std::f64::consts::PI)
}

#[test]
fn analytic_peak_is_the_p2_resonance_of_the_unsprung_mass() {
    let s = Scenario::seed();
    let r = run(&s, &AxleBoxOptions::default());
    let f_est = p2_estimate_hz(&s);
    // the estimate is ≈ 38.9 Hz for the seed; the peak band is within one 1/3 octave of it
    assert_relative_eq!(f_est, 38.9, max_relative = 0.01);
    let third = 2f64.powf(1.0 / 3.0);
    assert!(
        (r.low_frequency_peak_hz / f_est).ln().abs() < third.ln() * 1.05,
        "peak {} Hz vs P2 estimate {f_est:.1} Hz",
        r.low_frequency_peak_hz
    );
    // and a heavier unsprung mass lowers it
    let mut heavy = s.clone();
    heavy.wheel.unsprung_mass *= 4.0;
    let rh = run(&heavy, &AxleBoxOptions::default());
    assert!(rh.low_frequency_peak_hz < r.low_frequency_peak_hz);
}

#[test]
fn overall_level_is_the_energy_sum_of_the_bands() {
    let r = run(&Scenario::seed(), &AxleBoxOptions::default());
    let sum: f64 = r
        .bands
        .iter()
        .map(|b| 10f64.powf(b.acceleration_db / 10.0))
        .sum();
    assert_relative_eq!(r.overall_db, 10.0 * sum.log10(), epsilon = 1e-9);
    assert_eq!(r.bands.len(), 25); // 20 Hz … 5 kHz
    let from_100: f64 = r
        .bands
        .iter()
        .filter(|b| b.nominal_hz >= 100.0)
        .map(|b| 10f64.powf(b.acceleration_db / 10.0))
        .sum();
    assert_relative_eq!(
        r.overall_from_100hz_db,
        10.0 * from_100.log10(),
        epsilon = 1e-9
    );
    // the irregularity reaches 5 m: no band is held at 225 km/h (20 Hz needs 3.5 m)
    assert_eq!(r.irregularity, "german-low-disturbance");
    assert!(r.bands.iter().all(|b| !b.roughness_held));
    // acoustic roughness only: the bands needing λ > 2 m at 225 km/h are flagged as held
    let iso = run(&Scenario::seed(), &acoustic_only());
    assert!(iso.bands[0].roughness_held && iso.bands[1].roughness_held);
    assert!(!iso.bands[2].roughness_held);
}

fn acoustic_only() -> AxleBoxOptions {
    AxleBoxOptions {
        irregularity: None,
        ..AxleBoxOptions::default()
    }
}

#[test]
fn irregularity_raises_the_low_bands_and_leaves_the_high_ones() {
    use railnoise_rolling::TrackIrregularity;
    let s = Scenario::seed();
    let iso = run(&s, &acoustic_only());
    let low = run(&s, &AxleBoxOptions::default());
    let high = run(
        &s,
        &AxleBoxOptions {
            irregularity: Some(TrackIrregularity::GermanHighDisturbance),
            ..AxleBoxOptions::default()
        },
    );
    for ((i, l), h) in iso.bands.iter().zip(&low.bands).zip(&high.bands) {
        // linear in the mean-square roughness: the acceleration follows the roughness exactly
        assert_relative_eq!(
            l.acceleration_db - i.acceleration_db,
            l.roughness_db - i.roughness_db,
            epsilon = 1e-9
        );
        assert!(h.roughness_db >= l.roughness_db && l.roughness_db >= i.roughness_db - 1e-12);
        // at 225 km/h the irregularity stops at 0.316 m, i.e. above 62.5/0.316/10^0.05 = 222 Hz
        if i.nominal_hz >= 250.0 {
            assert_relative_eq!(l.roughness_db, i.roughness_db, epsilon = 1e-9);
        }
    }
    // at 40 Hz (λ 1.56 m) the low-disturbance track is ~13 dB above the 17.1 dB ISO limit
    let b40 = iso
        .bands
        .iter()
        .position(|b| b.nominal_hz == 40.0)
        .expect("40 Hz");
    assert!(low.bands[b40].roughness_db - iso.bands[b40].roughness_db > 10.0);
    assert!(high.overall_db > low.overall_db && low.overall_db > iso.overall_db);
}

fn flat_roughness(level_db: f64) -> Scenario {
    let mut s = Scenario::seed();
    let wavelengths: Vec<f64> = (-30..=3).map(|w| 10f64.powf(w as f64 / 10.0)).collect();
    for (name, l) in [("flat-rail", level_db), ("flat-wheel", -200.0)] {
        s.rolling.roughness_tables.push(RoughnessTable {
            name: name.into(),
            wavelengths_m: wavelengths.clone(),
            levels_db: vec![l; wavelengths.len()],
        });
    }
    s.roughness.rail = "flat-rail".into();
    s.roughness.wheel = "flat-wheel".into();
    s.rolling.contact_filter = railnoise::scenario::ContactFilterChoice::None;
    s
}

#[test]
fn acceleration_is_linear_in_the_roughness() {
    let a = run(&flat_roughness(0.0), &acoustic_only());
    let b = run(&flat_roughness(20.0), &acoustic_only());
    for (x, y) in a.bands.iter().zip(&b.bands) {
        assert_relative_eq!(x.roughness_db, 0.0, epsilon = 1e-9);
        assert_relative_eq!(y.acceleration_db - x.acceleration_db, 20.0, epsilon = 1e-9);
        assert_relative_eq!(y.force_db - x.force_db, 20.0, epsilon = 1e-9);
        // rigid axle: A = p/M exactly, so L_A − L_F = 20 lg(1e6 / M)
        let m = Scenario::seed().wheel.unsprung_mass;
        assert_relative_eq!(
            x.acceleration_db - x.force_db,
            20.0 * (1e6 / m).log10(),
            epsilon = 1e-9
        );
    }
}

#[test]
fn bad_speed_is_an_out_of_range_error() {
    for v in [0.0, -10.0, f64::NAN, 1e4] {
        let opts = AxleBoxOptions {
            speed_kmh: v,
            ..AxleBoxOptions::default()
        };
        let e = axle_box_vibration(&Scenario::seed(), Path::new("."), &opts, |_, _| {});
        assert!(
            matches!(e, Err(PipelineError::Core(CoreError::OutOfRange { ref field, .. })) if field == "speed_kmh"),
            "speed {v}: {e:?}"
        );
    }
}

#[test]
fn cli_axle_box_json_and_files() {
    let dir = std::env::temp_dir().join(format!("railnoise-axle-box-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_railnoise"))
        .args(["axle-box", "--json", "--out"])
        .arg(&dir)
        .output()
        .expect("railnoise runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let overall = v["result"]["overall_db"].as_f64().expect("overall_db");
    assert_relative_eq!(
        v["error_vs_measured_db"].as_f64().unwrap(),
        overall - 152.7,
        epsilon = 1e-9
    );
    assert_eq!(v["seed"]["peak_hz"].as_f64(), Some(40.0));
    let lib = run(&Scenario::seed(), &AxleBoxOptions::default());
    assert_relative_eq!(overall, lib.overall_db, epsilon = 1e-9);
    let csv = std::fs::read_to_string(dir.join("axle_box.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 26);
    let svg = std::fs::read_to_string(dir.join("axle_box.svg")).expect("svg");
    assert!(svg.starts_with("<svg") || svg.contains("<svg"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fe_axle_box_peak_within_a_band_of_the_p2_estimate() {
    if !slow() {
        return;
    }
    let s = Scenario::seed();
    let dir = std::env::temp_dir().join(format!("railnoise-axle-box-fe-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = AxleBoxOptions {
        model: AxleBoxModel::FiniteElement {
            wheel_h: None,
            rail_h: None,
            per_band: 3,
        },
        store_dir: Some(dir.clone()),
        ..AxleBoxOptions::default()
    };
    let fe = run(&s, &opts);
    // every frequency of both sweeps is in the store (75 each), and a rerun reads them back
    let stored = std::fs::read_dir(dir.join("store/structure_sweep"))
        .expect("store")
        .count();
    assert_eq!(stored, 2 * 25 * 3);
    let again = run(&s, &opts);
    assert_relative_eq!(again.overall_db, fe.overall_db, epsilon = 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
    let an = run(&s, &AxleBoxOptions::default());
    // The FE wheel adds its own mass to the unsprung mass and the slab is flexible: P2 is
    // lower, by at most one band.
    let third = 2f64.powf(1.0 / 3.0);
    let ratio = an.low_frequency_peak_hz / fe.low_frequency_peak_hz;
    assert!((1.0 / 1.05..third * 1.05).contains(&ratio), "{ratio}");
    assert!(
        (fe.low_frequency_peak_hz / 40.0).ln().abs() < third.ln() * 1.05,
        "FE peak {} Hz vs the seed's 40 Hz",
        fe.low_frequency_peak_hz
    );
    assert!(fe.dofs[0] > 1000 && fe.dofs[1] > 10_000, "{:?}", fe.dofs);
}

#[test]
fn wheel_surface_velocity_rigid_limit_linearity_resume_and_errors() {
    use railnoise::structures::seed_wheel;
    use railnoise::surface_velocity::surface_velocity_bands;
    use railnoise_core::{c64, BandSet};
    use railnoise_structure::StructureError;

    let s = Scenario::seed();
    let wheel = seed_wheel(&s, Some(0.1)).expect("coarse FE wheel");
    // 10 and 12.5 Hz: the wheel's elastic deflection relative to its rigid motion scales as
    // f² (measured 3.4 % face-wise at 50 Hz), so here it is ~0.1 %.
    let bands = BandSet::thirds(10.0, 12.5).unwrap();
    let f = bands.iter().next().unwrap().centre_hz;

    // Rigid limit: well below the first elastic mode the wheel translates with the axle, so
    // ⟨v_n²⟩ = |iω u_axle|² Σ n_z² A / Σ A.
    let r = surface_velocity_bands(&wheel, &bands, &[1.0, 1.0], None, |_, _| {}).unwrap();
    let axle = wheel.axle_dof.expect("axle DOF");
    let u = wheel.transfer(&[f], &[axle], None, || {}).unwrap()[0][0];
    let v2 = (2.0 * std::f64::consts::PI * f * u.norm()).powi(2);
    let full = wheel.harmonic_displacement(f, c64::new(1.0, 0.0)).unwrap();
    let faces = wheel
        .face_normal_velocities("wheel_surface", f, &full)
        .unwrap();
    let area: f64 = faces.iter().map(|x| x.area).sum();
    let nz2: f64 = faces
        .iter()
        .map(|x| x.normal[2].powi(2) * x.area)
        .sum::<f64>()
        / area;
    // Face by face away from the contact (the point force deforms the mesh locally):
    let c = wheel.model.space.nodes()[wheel.contact_dof / 3];
    let iw = c64::new(0.0, 2.0 * std::f64::consts::PI * f);
    let mut worst: f64 = 0.0;
    for x in &faces {
        let d = (0..3)
            .map(|k| (x.centroid[k] - c[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        if d > 0.15 {
            let rigid = iw * u * x.normal[2];
            worst = worst.max((x.normal_velocity - rigid).norm() / (iw * u).norm());
        }
    }
    assert!(
        worst < 5e-3,
        "far faces deviate from the rigid motion by {worst:.2e}"
    );
    // and over the whole surface, the contact's local deformation included
    let ms = r[0].sets[0].mean_square_normal_velocity;
    assert_relative_eq!(ms, v2 * nz2, max_relative = 3e-3);
    assert_relative_eq!(r[0].sets[0].area_m2, area, max_relative = 1e-12);
    // the rigid wheel + unsprung mass: |u| = 1/(M_total ω²) with M_total ≥ the unsprung mass
    let m_total = 1.0 / (u.norm() * (2.0 * std::f64::consts::PI * f).powi(2));
    assert!(
        m_total > s.wheel.unsprung_mass && m_total < s.wheel.unsprung_mass + 800.0,
        "{m_total}"
    );

    // Linearity: 10× the force is +20 dB.
    let r10 = surface_velocity_bands(&wheel, &bands, &[10.0, 10.0], None, |_, _| {}).unwrap();
    for (a, b) in r.iter().zip(&r10) {
        assert_relative_eq!(
            b.sets[0].level_db - a.sets[0].level_db,
            20.0,
            epsilon = 1e-9
        );
    }

    // Resume: each band's VTU and artifact (OUT/store/surface_velocity) are written; a rerun
    // reads them back.
    let dir = std::env::temp_dir().join(format!("railnoise-surface-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let first = surface_velocity_bands(&wheel, &bands, &[1.0, 1.0], Some(&dir), |_, _| {}).unwrap();
    let stage = dir.join("store").join("surface_velocity");
    // the artifacts by file identity: a recomputed band is a new file (write, then rename)
    let artifacts = |ext: &str| -> Vec<(std::path::PathBuf, u64)> {
        use std::os::unix::fs::MetadataExt;
        let mut v: Vec<_> = std::fs::read_dir(&stage)
            .unwrap()
            .flatten()
            .filter(|e| e.path().to_string_lossy().ends_with(ext))
            .map(|e| (e.path(), e.metadata().unwrap().ino()))
            .collect();
        v.sort();
        v
    };
    let stored = artifacts(".art");
    assert_eq!(stored.len(), 2);
    for label in ["10", "12.5"] {
        let vtu =
            std::fs::read_to_string(dir.join(format!("surface_velocity_{label}.vtu"))).unwrap();
        assert!(
            vtu.contains("Name=\"velocity_re\"") && vtu.contains("Name=\"normal_velocity_abs\"")
        );
    }
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let second = surface_velocity_bands(&wheel, &bands, &[1.0, 1.0], Some(&dir), |_, _| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(first, second);
    assert_eq!(calls.into_inner(), 2);
    assert_eq!(
        artifacts(".art"),
        stored,
        "nothing recomputed, nothing rewritten"
    );
    // another force in the second band recomputes that band only
    let stronger =
        surface_velocity_bands(&wheel, &bands, &[1.0, 2.0], Some(&dir), |_, _| {}).unwrap();
    assert_eq!(stronger[0], first[0]);
    assert_relative_eq!(
        stronger[1].sets[0].level_db - first[1].sets[0].level_db,
        20.0 * 2f64.log10(),
        epsilon = 1e-9
    );
    let now = artifacts(".art");
    assert_eq!(now.len(), 3);
    assert!(
        stored.iter().all(|a| now.contains(a)),
        "the first two kept as they were"
    );
    // a corrupted artifact is detected, moved aside (with a warning) and recomputed
    for (p, _) in &stored {
        let mut bytes = std::fs::read(p).unwrap();
        let last = bytes.len() - 1;
        bytes[last] ^= 0x01;
        std::fs::write(p, &bytes).unwrap();
    }
    let fixed = surface_velocity_bands(&wheel, &bands, &[1.0, 1.0], Some(&dir), |_, _| {}).unwrap();
    assert_eq!(fixed, first);
    assert_eq!(artifacts(".art.corrupt").len(), 2);
    assert_eq!(artifacts(".art").len(), 3);
    let _ = std::fs::remove_dir_all(&dir);

    // Errors name what is wrong.
    let e = surface_velocity_bands(&wheel, &bands, &[1.0], None, |_, _| {});
    assert!(matches!(
        e,
        Err(PipelineError::Structure(StructureError::BadIndex {
            index: 1,
            count: 2,
            ..
        }))
    ));
    let e = surface_velocity_bands(&wheel, &bands, &[1.0, f64::NAN], None, |_, _| {});
    assert!(
        matches!(e, Err(PipelineError::Core(CoreError::OutOfRange { ref field, .. })) if field == "force_rms[1]")
    );
    let e = wheel.face_normal_velocities("wheel_surface", f, &full[..10]);
    assert!(matches!(e, Err(StructureError::BadIndex { .. })));
}

#[test]
fn fe_wheel_modes_reproduce_the_committed_table() {
    if !slow() {
        return;
    }
    use railnoise_rolling::WheelModalSet;
    let fe = railnoise::wheel_modes::fe_wheel_modes(&Scenario::seed(), None, 6000.0)
        .expect("FE wheel modes");
    let committed = WheelModalSet::FeSeed.modes().expect("committed table");
    assert_eq!(fe.modes.len(), committed.len());
    for (a, b) in fe.modes.iter().zip(&committed) {
        assert_eq!((a.family, a.nodal_diameters), (b.family, b.nodal_diameters));
        assert_relative_eq!(a.frequency_hz, b.frequency_hz, epsilon = 2e-3);
        assert_relative_eq!(a.modal_mass, b.modal_mass, max_relative = 1e-4);
        assert_relative_eq!(
            a.radiating_modal_mass,
            b.radiating_modal_mass,
            max_relative = 1e-4
        );
    }
}

#[test]
fn fe_wheel_modes_bad_limit_is_an_out_of_range_error() {
    for max_hz in [10.0, f64::NAN, 1e6] {
        let e = railnoise::wheel_modes::fe_wheel_modes(&Scenario::seed(), None, max_hz);
        assert!(
            matches!(e, Err(PipelineError::Core(CoreError::OutOfRange { ref field, .. })) if field == "max_hz"),
            "{max_hz}: {e:?}"
        );
    }
}
