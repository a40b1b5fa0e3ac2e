//! The reduced radiation verification commands: `railnoise verify point-over-plane --method 2.5d`
//! and `railnoise verify axisymmetric-sphere --order N`.

#[allow(dead_code)]
mod common;
use common::{json, railnoise, TempDir};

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
fn a_sharded_reduced_run_is_refused_not_run_as_3d() {
    let dir = std::env::temp_dir().join(format!("railnoise-shard-2p5d-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = railnoise()
        .args(common::REDUCED_RUN)
        .args(["--shard", "0/2"])
        .arg("--out")
        .arg(&dir)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("--shard 0/2") && err.contains("--radiation 2.5d"),
        "{err}"
    );
    // nothing computed: no band of either path in the store
    let stored = std::fs::read_dir(dir.join("store"))
        .map(|d| d.count())
        .unwrap_or(0);
    assert_eq!(stored, 0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dry_run_lists_the_reduced_bands() {
    let dir = std::env::temp_dir().join(format!("railnoise-dry-2p5d-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = railnoise()
        .args(common::REDUCED_RUN)
        .args(["--dry-run", "--json"])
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
        .args(common::REDUCED_RUN)
        .arg("--dry-run")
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

/// `--track periodic` is a 2.5D source (it was refused before): `--dry-run` lists its bands
/// with the κ counts planned for the span window at its cap (an upper bound, said so), and
/// the window's options enter the periodic bands' keys but not the finite track's.
#[test]
fn dry_run_plans_the_periodic_track_at_the_window_cap() {
    let dir = TempDir::new("dry-periodic");
    let plan = |extra: &[&str]| -> Vec<serde_json::Value> {
        let o = railnoise()
            .args(common::REDUCED_RUN)
            .args(["--dry-run", "--json"])
            .args(extra)
            .arg("--out")
            .arg(dir.path())
            .output()
            .expect("runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        j["stages"].as_array().expect("stages").clone()
    };
    let finite = plan(&[]);
    let periodic = plan(&["--track", "periodic"]);
    assert_eq!(periodic.len(), 18);
    for (p, f) in periodic.iter().zip(&finite) {
        assert_eq!(p["kappa_is_bound"], true, "{p}");
        assert_eq!(f["kappa_is_bound"], false, "{f}");
        // the cap's window: (100 + ½) spans of 0.65 m and the mid-span contact's ½ span
        let half = p["source_half_length_m"].as_f64().expect("half");
        assert!((half - (100.5 * 0.65 + 0.325)).abs() < 1e-9, "{p}");
        assert!((f["source_half_length_m"].as_f64().expect("half") - 2.6).abs() < 1e-9);
        // the same section, many more κ for the window's length
        assert_eq!(p["track_dofs"], f["track_dofs"]);
        assert!(
            p["n_kappa"].as_u64().expect("κ") > 5 * f["n_kappa"].as_u64().expect("κ"),
            "{p} {f}"
        );
        assert_ne!(p["key"], f["key"]);
    }
    let key = |b: &Vec<serde_json::Value>| -> Vec<String> {
        b.iter().map(|x| x["key"].to_string()).collect()
    };
    // the window's options: in the periodic keys, not in the finite track's
    let periodic_5 = plan(&["--track", "periodic", "--max-spans", "5"]);
    assert!(key(&periodic_5)
        .iter()
        .zip(key(&periodic))
        .all(|(a, b)| *a != b));
    let finite_5 = plan(&["--max-spans", "5", "--span-tolerance", "1e-3"]);
    assert_eq!(key(&finite_5), key(&finite));
    let text = railnoise()
        .args(common::REDUCED_RUN)
        .args(["--track", "periodic"])
        .arg("--dry-run")
        .arg("--out")
        .arg(dir.path())
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("upper bound") && text.contains("reduced_band"),
        "{text}"
    );
}

/// The 2.5D run of the resume test: coarse FE wheel and rail (as the 3-D resume test).
const REDUCED_ARGS: [&str; 9] = [
    "run",
    "--model",
    "fe",
    "--radiation",
    "2.5d",
    "--wheel-h",
    "0.08",
    "--rail-h",
    "0.2",
];

/// `scenario` with two low bands on a 2-span track (the FE track's Krylov model is most of
/// a run's time in the dev profile: 8 spans ≈ 27 s, 2 spans ≈ 10 s a run).
fn tiny_reduced(
    dir: &std::path::Path,
    name: &str,
    edit: impl FnOnce(&mut railnoise::Scenario),
) -> std::path::PathBuf {
    let mut s = railnoise::Scenario::seed();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = 125.0;
    s.slab_track.spans = 2;
    edit(&mut s);
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, toml::to_string(&s).expect("toml")).expect("write");
    p
}

/// `run … --json` into `out` (stopped after `stop_after` computed bands).
fn run_reduced(
    scenario: &std::path::Path,
    out: &std::path::Path,
    stop_after: Option<usize>,
) -> std::process::Output {
    let mut c = railnoise();
    c.args(REDUCED_ARGS)
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .arg("--json");
    match stop_after {
        Some(n) => c.env("RAILNOISE_FE_STOP_AFTER", n.to_string()),
        None => c.env_remove("RAILNOISE_FE_STOP_AFTER"),
    };
    c.output().expect("runs")
}

/// `run … --dry-run --json`: the `reduced_band`s.
fn planned_reduced(scenario: &std::path::Path, out: &std::path::Path) -> Vec<serde_json::Value> {
    let o = railnoise()
        .args(REDUCED_ARGS)
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(["--dry-run", "--json"])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    j["stages"].as_array().expect("stages").clone()
}

fn reduced_artifact(out: &std::path::Path, band: &serde_json::Value) -> std::path::PathBuf {
    out.join("store/reduced_band")
        .join(format!("{}.art", band["key"].as_str().expect("key")))
}

/// `summary.json` of a successful run's stdout.
fn summary(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("json")
}

/// `results.json` without what a run's clock and memory decide (elapsed, the per-band
/// seconds and peak memory) and the count of bands computed in it: the numbers.
fn results_numbers(out: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("results.json")).expect("results.json");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let m = v.as_object_mut().expect("object");
    m.remove("elapsed_s");
    m.remove("computed_bands");
    for b in m["bands"].as_array_mut().expect("bands") {
        for k in [
            "build_s",
            "factorise_s",
            "solve_s",
            "structure_s",
            "peak_memory_mb",
        ] {
            b.as_object_mut().expect("band").remove(k);
        }
    }
    for b in m["reduced"].as_array_mut().expect("reduced") {
        for k in ["track_s", "wheel_s"] {
            b.as_object_mut().expect("band").remove(k);
        }
    }
    v
}

/// `run --model fe --radiation 2.5d` keeps each finished band in OUT/store (stage
/// `reduced_band`): a stopped run resumes to the bytes of an uninterrupted one, a rerun
/// computes nothing (and builds no FE structure), a field the bands read changes every key
/// and those they do not read (the title, the 3-D air domain's) none, and a corrupted
/// artifact is recomputed with a warning. Four runs build the structures: 44 s in the dev
/// profile on this 2-core machine.
#[test]
fn reduced_run_stores_its_bands_and_resumes_to_the_same_result() {
    let dir = TempDir::new("resume");
    let scenario = tiny_reduced(&dir.0, "tiny", |_| {});
    let out = dir.0.join("run");
    // stopped after the first band
    let o = run_reduced(&scenario, &out, Some(1));
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("stopped after 1 bands"), "{e}");
    let plan = planned_reduced(&scenario, &out);
    assert_eq!(plan.len(), 2);
    assert_eq!(plan[0]["name"], "reduced_band");
    assert_eq!(
        plan[0]["key"].as_str().map(str::len),
        Some(64),
        "{}",
        plan[0]
    );
    assert_eq!(plan[0]["cached"], true);
    assert_eq!(plan[1]["cached"], false);
    assert!(reduced_artifact(&out, &plan[0]).exists());
    assert!(!reduced_artifact(&out, &plan[1]).exists());
    let first = std::fs::read(reduced_artifact(&out, &plan[0])).expect("artifact");
    let text = railnoise()
        .args(REDUCED_ARGS)
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .arg("--dry-run")
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&text.stdout);
    let short = plan[0]["key"]
        .as_str()
        .and_then(|k| k.get(..12))
        .expect("key");
    assert!(
        text.contains(short) && text.contains("cached") && text.contains("to compute"),
        "{text}"
    );

    // the resume computes the second band only
    let j = summary(&run_reduced(&scenario, &out, None));
    assert_eq!(j["computed_bands"], 1, "{j}");
    assert_eq!(
        std::fs::read(reduced_artifact(&out, &plan[0])).expect("artifact"),
        first
    );
    assert!(planned_reduced(&scenario, &out)
        .iter()
        .all(|b| b["cached"] == true));
    let csv = std::fs::read(out.join("receivers.csv")).expect("receivers.csv");
    let numbers = results_numbers(&out);
    let full = std::fs::read_to_string(out.join("results.json")).expect("results.json");

    // a rerun computes nothing: the same tables, timings included (they are the stored ones)
    let t = std::time::Instant::now();
    let j = summary(&run_reduced(&scenario, &out, None));
    let rerun_s = t.elapsed().as_secs_f64();
    assert_eq!(j["computed_bands"], 0, "{j}");
    assert_eq!(std::fs::read(out.join("receivers.csv")).expect("csv"), csv);
    let mut again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("json");
    let mut before: serde_json::Value = serde_json::from_str(&full).expect("json");
    for v in [&mut again, &mut before] {
        let m = v.as_object_mut().expect("object");
        m.remove("elapsed_s");
        m.remove("computed_bands");
    }
    assert_eq!(again, before);
    // … and builds no FE wheel or track (the library's progress says which steps ran)
    let s = railnoise::Scenario::from_file(&scenario).expect("scenario");
    let o = railnoise::fe_chain::radiation::ReducedOptions {
        structure_h: (Some(0.08), Some(0.2)),
        ..Default::default()
    };
    let steps = std::sync::Mutex::new(Vec::<String>::new());
    let r = railnoise::fe_chain::radiation::run_reduced(&s, &dir.0, Some(&out), &o, &|p| {
        steps.lock().expect("lock").push(p.message.to_string())
    })
    .expect("loads");
    let steps = steps.into_inner().expect("lock");
    assert_eq!(r.computed_bands, 0);
    assert!(
        !steps.iter().any(|m| m == "FE wheel and track"),
        "{steps:?}"
    );
    assert_eq!(
        steps.iter().filter(|m| *m == "loaded").count(),
        2,
        "{steps:?}"
    );
    assert_eq!(r.bands.len(), 2);
    assert_eq!(r.reduced.len(), 2);
    println!("rerun with every band stored: {rerun_s:.2} s");

    // an uninterrupted run in a fresh folder: the same numbers, bit for bit
    let fresh = dir.0.join("fresh");
    let j = summary(&run_reduced(&scenario, &fresh, None));
    assert_eq!(j["computed_bands"], 2, "{j}");
    assert_eq!(
        std::fs::read(fresh.join("receivers.csv")).expect("csv"),
        csv
    );
    assert_eq!(results_numbers(&fresh), numbers);

    // a field the bands read (the pad stiffness, the speed) changes every key; the title none
    for changed in [
        tiny_reduced(&dir.0, "stiffer", |s| s.fastener.stiffness *= 2.0),
        tiny_reduced(&dir.0, "faster", |s| {
            s.operation.speed_kmh += 10.0;
            s.title.push_str(" at +10 km/h");
        }),
    ] {
        let p = planned_reduced(&changed, &out);
        assert!(p.iter().all(|b| b["cached"] == false), "{p:?}");
        assert!(p.iter().zip(&plan).all(|(a, b)| a["key"] != b["key"]));
    }
    // … nor the 3-D air domain's settings (`--radiation 2.5d` or the scenario's: one key)
    let renamed = tiny_reduced(&dir.0, "renamed", |s| {
        s.title = "renamed, same bands".into();
        s.acoustic_domain.radiation = railnoise::scenario::RadiationChoice::TwoPointFiveD;
        s.acoustic_domain.elements_per_wavelength += 2.0;
    });
    let p = planned_reduced(&renamed, &out);
    assert!(p.iter().all(|b| b["cached"] == true), "{p:?}");
    assert!(p.iter().zip(&plan).all(|(a, b)| a["key"] == b["key"]));

    // a corrupted artifact: warned, moved aside, recomputed to the same bytes
    let second = reduced_artifact(&out, &plan[1]);
    let mut bytes = std::fs::read(&second).expect("artifact");
    let last = bytes.len() - 1;
    bytes[last] ^= 0x5a;
    std::fs::write(&second, &bytes).expect("write");
    let o = run_reduced(&scenario, &out, None);
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    let j = summary(&o);
    assert!(e.contains("corrupted"), "{e}");
    assert_eq!(j["computed_bands"], 1, "{j}");
    assert!(second.with_extension("art.corrupt").exists());
    assert!(second.exists());
    assert_eq!(std::fs::read(out.join("receivers.csv")).expect("csv"), csv);
    assert_eq!(results_numbers(&out), numbers);
}
