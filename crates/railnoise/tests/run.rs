//! `railnoise run` and `railnoise track`: files promised are written and parse.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn railnoise(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_railnoise"))
        .args(args)
        .output()
        .expect("the railnoise binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("railnoise-run-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn read_csv(path: &Path) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(false)
        .from_path(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    r.records()
        .map(|rec| rec.unwrap().iter().map(str::to_string).collect())
        .collect()
}

const CSVS: [&str; 8] = [
    "roughness.csv",
    "excitation.csv",
    "transfer.csv",
    "response.csv",
    "sound_power.csv",
    "receivers.csv",
    "passby.csv",
    "cnossos.csv",
];

#[test]
fn the_built_in_scenario_runs_the_full_chain_by_default() {
    // the README's first command without a scenario file and without --model: FE rolling by
    // the 2.5D track and axisymmetric wheel radiation, and the aero stage (planned only here)
    let out = temp_dir("default");
    let o = railnoise(&["run", "--out", out.to_str().unwrap(), "--dry-run", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let names: Vec<&str> = v["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let count = |n: &str| names.iter().filter(|x| **x == n).count();
    // 18 bands, 100–5000 Hz, of each
    assert_eq!(count("reduced_band"), 18, "{names:?}");
    assert_eq!(count("aero_band"), 18, "{names:?}");
    assert_eq!(names.len(), 36, "{names:?}");
    // --model analytic keeps the screening path's stages
    let o = railnoise(&[
        "run",
        "--model",
        "analytic",
        "--out",
        out.to_str().unwrap(),
        "--dry-run",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let stages = v["stages"].as_array().unwrap();
    assert!(stages
        .iter()
        .all(|s| s["name"] != "reduced_band" && s["name"] != "aero_band"));
    assert!(!out.join("store").exists(), "a dry run computes nothing");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn run_seed_writes_every_promised_file() {
    let out = temp_dir("seed");
    let o = railnoise(&[
        "run",
        "--model",
        "analytic",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let files: Vec<String> = summary["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    for f in CSVS.iter().chain(&[
        "results.json",
        "summary.json",
        "report.md",
        "spectra.svg",
        "passby.svg",
        "components.svg",
    ]) {
        assert!(files.iter().any(|x| x == f), "{f} not listed");
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for f in &files {
        assert!(out.join(f).is_file(), "{f} listed but missing");
    }
    for f in CSVS {
        let rows = read_csv(&out.join(f));
        assert!(rows.len() > 2, "{f}");
        // Every numeric cell parses.
        for r in &rows[1..] {
            for c in &r[..] {
                if let Some(ch) = c.chars().next() {
                    if ch.is_ascii_digit() || ch == '-' {
                        assert!(c.parse::<f64>().is_ok() || c.ends_with("_hz"), "{f}: `{c}`");
                    }
                }
            }
        }
    }
    // 18 bands + header + overall rows in the band tables.
    assert_eq!(read_csv(&out.join("sound_power.csv")).len(), 1 + 18 + 2);
    // 36 seed receivers × 4 components.
    assert_eq!(read_csv(&out.join("receivers.csv")).len(), 1 + 36 * 4);
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(results["bands_hz"].as_array().unwrap().len(), 18);
    assert_eq!(results["receivers"].as_array().unwrap().len(), 36);
    for f in ["spectra.svg", "passby.svg", "components.svg"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            text.contains("<svg") && text.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("pass-by") && report.contains("dB(A)"));
    // the same report as a browser page: its tables and plots rendered, nothing left as
    // markdown
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"), "{}", &html[..40]);
    assert!(html.contains("<table>") && html.contains("<img src=\"spectra.svg\""));
    assert!(!html.contains("|---|"), "a table left as markdown");
    let passby = summary["passby_laeq_tp_dba"].as_f64().unwrap();
    assert!(
        passby.is_finite() && passby > 60.0 && passby < 140.0,
        "{passby}"
    );
}

#[test]
fn run_reads_a_scenario_with_a_user_roughness_csv_and_a_scenario_table() {
    let dir = temp_dir("user");
    std::fs::write(
        dir.join("rail.csv"),
        "wavelength_m,level_db\n0.25,10\n0.2,8\n0.16,6\n0.125,4\n0.1,2\n0.08,0\n0.063,-2\n0.05,-4\n0.04,-6\n0.0315,-8\n0.025,-10\n0.02,-11\n0.016,-12\n0.0125,-13\n0.01,-14\n",
    )
    .unwrap();
    let mut s = railnoise::Scenario::seed();
    s.roughness.rail = "rail.csv".into();
    s.roughness.wheel = "smooth".into();
    s.rolling
        .roughness_tables
        .push(railnoise::scenario::RoughnessTable {
            name: "smooth".into(),
            wavelengths_m: vec![0.1, 0.08, 0.063],
            levels_db: vec![-10.0, -12.0, -14.0],
        });
    s.rolling.track_model = railnoise::scenario::TrackModelChoice::EulerBernoulliContinuous;
    s.operation.speed_kmh = 250.0;
    // User text reaches report.md escaped: no tags, links or table cells from a title.
    s.title = "<b>[x](http://e)|*t*".into();
    let file = dir.join("s.toml");
    std::fs::write(&file, s.to_toml_string()).unwrap();
    let out = dir.join("out");
    let o = railnoise(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Held bands are reported on stderr as a warning.
    assert!(String::from_utf8_lossy(&o.stderr).contains("end value held"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains(r"# railnoise run: &lt;b&gt;\[x\]\(http://e\)\|\*t\*"),
        "{}",
        report.lines().next().unwrap_or("")
    );
    // report.html: the title as text in <title> and <h1>, never as markup
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("<title>railnoise run: &lt;b&gt;[x](http://e)|*t*</title>"),
        "{}",
        html.lines()
            .find(|l| l.starts_with("<title>"))
            .unwrap_or("")
    );
    assert!(!html.contains("<b>") && !html.contains("<a href"));
}

#[test]
fn run_bad_roughness_file_is_a_one_line_error() {
    let dir = temp_dir("bad");
    std::fs::write(dir.join("rail.csv"), "wavelength_m,level_db\n0.1,x\n").unwrap();
    let mut s = railnoise::Scenario::seed();
    s.roughness.rail = "rail.csv".into();
    let file = dir.join("s.toml");
    std::fs::write(&file, s.to_toml_string()).unwrap();
    let o = railnoise(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("rail.csv:2"), "{err}");
}

fn track_file(name: &str, text: &str) -> PathBuf {
    let d = temp_dir(name);
    let p = d.join("track.toml");
    std::fs::write(&p, text).unwrap();
    p
}

const CONTINUOUS: &str = r#"
model = "euler-bernoulli-continuous"
layers = 1
[rail]
youngs_modulus = 2.1e11
density = 7850.0
area = 7.745e-3
second_moment = 3.217e-5
loss_factor = 0.0
mass_per_length = 60.64
[pad]
stiffness = 9.230769e7
damping = 0.0
"#;

#[test]
fn track_json_gives_receptance_mobility_and_decay_rate() {
    let p = track_file("eb", CONTINUOUS);
    let o = railnoise(&[
        "track",
        p.to_str().unwrap(),
        "--freq",
        "0.01",
        "1000",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["frequencies"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for key in [
        "frequency_hz",
        "receptance_re",
        "receptance_im",
        "mobility_abs",
        "decay_rate_db_per_m",
    ] {
        assert!(rows[0][key].is_number(), "{key}");
    }
    // Static Winkler beam: Fβ/(2s), β = (s/4EI)^{1/4}.
    let s = 9.230769e7f64;
    let beta = (s / (4.0 * 2.1e11 * 3.217e-5f64)).powf(0.25);
    let re = rows[0]["receptance_re"].as_f64().unwrap();
    approx::assert_relative_eq!(re, beta / (2.0 * s), max_relative = 1e-3);
    // An undamped rail above cut-on: the propagating wave does not decay.
    assert!(rows[1]["decay_rate_db_per_m"].as_f64().unwrap() < 1e-6);
    let mob = rows[1]["mobility_abs"].as_f64().unwrap();
    let a = (rows[1]["receptance_re"].as_f64().unwrap().powi(2)
        + rows[1]["receptance_im"].as_f64().unwrap().powi(2))
    .sqrt();
    approx::assert_relative_eq!(
        mob,
        2.0 * std::f64::consts::PI * 1000.0 * a,
        max_relative = 1e-12
    );
}

#[test]
fn track_discrete_fixture_runs() {
    let root =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/track/seed_discrete.toml");
    let o = railnoise(&["track", root.to_str().unwrap(), "--freq", "300", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["frequencies"][0]["decay_rate_db_per_m"].as_f64().unwrap() > 0.0);
}

#[test]
fn track_bad_input_is_a_one_line_error() {
    for (text, needle) in [
        (
            CONTINUOUS.replace("damping = 0.0", "damping = 0.0\nloss_factor = 0.1"),
            "not both",
        ),
        (CONTINUOUS.replace("layers = 1", "layers = 3"), "layers = 3"),
        (
            CONTINUOUS.replace("euler-bernoulli-continuous", "winkler"),
            "winkler",
        ),
        (
            CONTINUOUS.replace("euler-bernoulli-continuous", "timoshenko-continuous"),
            "shear_modulus",
        ),
        (
            CONTINUOUS.replace("area = 7.745e-3", "area = -1.0"),
            "rail.area",
        ),
        (CONTINUOUS.replace("[pad]", "[pads]"), "pads"),
    ] {
        let p = track_file("bad", &text);
        let o = railnoise(&["track", p.to_str().unwrap(), "--freq", "100"]);
        assert!(!o.status.success(), "{needle}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{needle}: {err}");
    }
    let p = track_file("badf", CONTINUOUS);
    let o = railnoise(&["track", p.to_str().unwrap(), "--freq", "-5"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("-5"));
}

#[test]
fn rolling_section_checks_name_the_key() {
    use railnoise::{Scenario, ScenarioError};
    type Edit = Box<dyn Fn(&mut Scenario)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|s| s.rolling.frequencies_per_band = 0),
            "rolling.frequencies_per_band",
        ),
        (
            Box::new(|s| s.rolling.rail_radiating_radius = -0.1),
            "rolling.rail_radiating_radius",
        ),
        (
            Box::new(|s| {
                s.rolling.wheel_modes = railnoise_rolling::WheelModalSet::Illustrative920mm
                    .modes()
                    .expect("built-in set");
                s.rolling.wheel_modes[0].modal_mass = 0.0
            }),
            "rolling.wheel_modes[0].modal_mass",
        ),
        (
            Box::new(|s| s.rolling.passby.train_length = f64::NAN),
            "rolling.passby.train_length",
        ),
        (
            Box::new(|s| s.roughness.rail = "polished".into()),
            "roughness.rail",
        ),
        (
            Box::new(|s| s.rolling.wheel_hub_radius = 0.5),
            "rolling.wheel_hub_radius",
        ),
    ];
    for (edit, key) in cases {
        let mut s = Scenario::seed();
        edit(&mut s);
        match s.validate() {
            Err(ScenarioError::OutOfRange { key: k, .. })
            | Err(ScenarioError::UnknownChoice { key: k, .. }) => {
                assert_eq!(k, key)
            }
            other => panic!("{key}: {other:?}"),
        }
    }
    // The choices are types: a value outside the set is refused when the file is read,
    // naming the key and the allowed set.
    let seed = Scenario::seed().to_toml_string();
    for (from, to, key, allowed) in [
        (
            "track_model = \"timoshenko-continuous\"",
            "track_model = \"winkler\"",
            "rolling.track_model",
            "euler-bernoulli-continuous",
        ),
        (
            "contact_filter = \"analytic\"",
            "contact_filter = \"ideal\"",
            "rolling.contact_filter",
            "50kN-920mm",
        ),
        (
            "cnossos_track = \"monoblock-soft\"",
            "cnossos_track = \"ballast\"",
            "rolling.cnossos_track",
            "direct-fastening",
        ),
    ] {
        assert!(seed.contains(from), "{from}");
        match Scenario::from_toml_str(&seed.replace(from, to), "s.toml") {
            Err(ScenarioError::Parse { message, .. }) => {
                assert!(message.contains(&format!("({key})")), "{key}: {message}");
                assert!(message.contains(allowed), "{key}: {message}");
            }
            other => panic!("{key}: {other:?}"),
        }
    }
}

#[test]
fn hertz_contact_model_and_discrete_track_run_through_the_pipeline() {
    use railnoise::pipeline::Writer;
    use railnoise::stages::run_rolling;
    let mut s = railnoise::Scenario::seed();
    s.contact.model = railnoise::scenario::ContactModel::Hertz;
    s.rolling.track_model = railnoise::scenario::TrackModelChoice::TimoshenkoDiscrete;
    s.rolling.discrete_supports = 40;
    s.rolling.frequencies_per_band = 1;
    s.bands.from_hz = 200.0;
    s.bands.to_hz = 800.0;
    s.receivers.truncate(1);
    let mut w = Writer::new(None).unwrap();
    let r = run_rolling(&s, Path::new("."), &mut w).unwrap();
    approx::assert_relative_eq!(
        r.contact_receptance,
        1.0 / r.hertz.stiffness,
        max_relative = 1e-12
    );
    assert!(r.passby_dba.is_finite());
    // Octave bands skip the CNOSSOS comparison (its tables are 1/3 octaves).
    let mut s = railnoise::Scenario::seed();
    s.bands.fraction = railnoise_core::BandFraction::Octave;
    s.bands.from_hz = 125.0;
    s.bands.to_hz = 4000.0;
    let r = run_rolling(&s, Path::new("."), &mut Writer::new(None).unwrap()).unwrap();
    assert!(r.cnossos.is_none());
    assert_eq!(r.bands_hz.len(), 6);
}
