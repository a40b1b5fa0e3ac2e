//! The stages of `railnoise run` and their artifact store: kill and resume, invalidation by a
//! changed input, corruption, the folder lock, `--dry-run`.

#[allow(dead_code)]
mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::railnoise;
use railnoise::stages::ABORT_AFTER_STAGES_ENV;

const STAGES: [&str; 11] = [
    "geometry",
    "contact",
    "receptances",
    "excitation",
    "transfers",
    "contact-force",
    "surface-motion",
    "rolling-sources",
    "receiver-pressures",
    "post-processing",
    "report",
];

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "railnoise-stages-test-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small scenario (few bands, one receiver set) so each run takes a fraction of a second.
fn scenario(dir: &Path, fastener_stiffness: f64) -> PathBuf {
    let mut s = railnoise::Scenario::seed();
    s.bands.from_hz = 250.0;
    s.bands.to_hz = 1000.0;
    s.rolling.frequencies_per_band = 2;
    s.receivers.truncate(1);
    s.fastener.stiffness = fastener_stiffness;
    let file = dir.join(format!("s-{fastener_stiffness:e}.toml"));
    std::fs::write(&file, s.to_toml_string()).unwrap();
    file
}

fn run(file: &Path, out: &Path, extra: &[&str], abort_after: Option<usize>) -> Output {
    let mut c = railnoise();
    c.arg("run").arg(file).arg("--out").arg(out).args(extra);
    match abort_after {
        Some(n) => c.env(ABORT_AFTER_STAGES_ENV, n.to_string()),
        None => c.env_remove(ABORT_AFTER_STAGES_ENV),
    };
    c.output().unwrap()
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// `run --dry-run --json`: (name, key, cached) per stage.
fn dry_run(file: &Path, out: &Path) -> Vec<(String, String, bool)> {
    let v = common::json(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--dry-run",
        "--json",
    ]);
    v["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["name"].as_str().unwrap().to_string(),
                s["key"].as_str().unwrap().to_string(),
                s["cached"].as_bool().unwrap(),
            )
        })
        .collect()
}

/// The computed outputs of a run folder (everything but the timing-bearing summary and
/// report), as bytes.
fn outputs(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(out)
        .unwrap()
        .flatten()
        .filter(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.ends_with(".csv") || n == "results.json"
        })
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    assert!(files.len() >= 9, "{files:?}");
    files
}

#[test]
fn dry_run_lists_every_stage_uncached_then_cached() {
    let dir = temp_dir("dry");
    let file = scenario(&dir, 6e7);
    let out = dir.join("out");
    let before = dry_run(&file, &out);
    let names: Vec<&str> = before.iter().map(|(n, _, _)| n.as_str()).collect();
    assert_eq!(names, STAGES);
    assert!(before.iter().all(|(_, k, c)| k.len() == 64 && !c));
    assert!(!out.exists(), "a dry run writes nothing");
    let text = ok(&run(&file, &out, &[], None));
    assert!(text.contains("0 of 11 stages cached"), "{text}");
    let after = dry_run(&file, &out);
    assert!(after.iter().all(|(_, _, c)| *c), "{after:?}");
    // Same keys: the dry run and the run agree.
    let keys = |v: &[(String, String, bool)]| v.iter().map(|x| x.1.clone()).collect::<Vec<_>>();
    assert_eq!(keys(&before), keys(&after));
    let text = ok(&run(&file, &out, &[], None));
    assert!(text.contains("11 of 11 stages cached"), "{text}");
}

#[test]
fn a_killed_run_resumes_to_bit_identical_results() {
    let dir = temp_dir("kill");
    let file = scenario(&dir, 6e7);
    let clean = dir.join("clean");
    ok(&run(&file, &clean, &[], None));
    let reference = outputs(&clean);
    for n in [1, 4, 9] {
        let out = dir.join(format!("killed-{n}"));
        let o = run(&file, &out, &[], Some(n));
        assert!(
            !o.status.success(),
            "abort after {n} stages did not stop the run"
        );
        #[cfg(unix)]
        {
            use std::os::unix::process::ExitStatusExt;
            assert_eq!(o.status.signal(), Some(6), "killed by SIGABRT");
        }
        // Exactly the first n stages survived the kill.
        let cached: Vec<bool> = dry_run(&file, &out).iter().map(|x| x.2).collect();
        let expected: Vec<bool> = (0..STAGES.len()).map(|i| i < n).collect();
        assert_eq!(cached, expected, "after a kill at stage {n}");
        let text = ok(&run(&file, &out, &[], None));
        assert!(
            text.contains(&format!("{n} of 11 stages cached")),
            "{n}: {text}"
        );
        let resumed = outputs(&out);
        assert_eq!(resumed.len(), reference.len());
        for ((na, a), (nb, b)) in reference.iter().zip(&resumed) {
            assert_eq!(na, nb);
            assert!(
                a == b,
                "{na} differs after a kill at stage {n} and a resume"
            );
        }
    }
}

#[test]
fn a_stiffer_fastener_recomputes_the_structure_stages_and_nothing_upstream() {
    let dir = temp_dir("pad");
    let soft = scenario(&dir, 6e7);
    let stiff = scenario(&dir, 6e9);
    let out = dir.join("out");
    ok(&run(&soft, &out, &[], None));
    let plan = dry_run(&stiff, &out);
    let upstream = ["geometry", "contact", "excitation"];
    for (name, _, cached) in &plan {
        assert_eq!(
            *cached,
            upstream.contains(&name.as_str()),
            "{name}: cached = {cached} after the pad stiffness changed"
        );
    }
    let before = std::fs::read_to_string(out.join("results.json")).unwrap();
    let text = ok(&run(&stiff, &out, &[], None));
    assert!(text.contains("3 of 11 stages cached"), "{text}");
    let after = std::fs::read_to_string(out.join("results.json")).unwrap();
    let rail = |t: &str| -> Vec<f64> {
        let v: serde_json::Value = serde_json::from_str(t).unwrap();
        v["transfers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| b["rail_receptance"].as_f64().unwrap())
            .collect()
    };
    // 100× stiffer pads: the rail receptance at 250 Hz (below the pinned–pinned region,
    // near the pad resonance) changes by far more than rounding.
    let (a, b) = (rail(&before), rail(&after));
    assert!((a[0] / b[0] - 1.0).abs() > 0.1, "{a:?} vs {b:?}");
    // Back to the soft pads: everything is cached again (the old artifacts are kept).
    let text = ok(&run(&soft, &out, &[], None));
    assert!(text.contains("11 of 11 stages cached"), "{text}");
    assert_eq!(
        std::fs::read_to_string(out.join("results.json")).unwrap(),
        before
    );
}

#[test]
fn a_corrupted_artifact_is_detected_and_recomputed_with_a_warning() {
    let dir = temp_dir("corrupt");
    let file = scenario(&dir, 6e7);
    let out = dir.join("out");
    ok(&run(&file, &out, &[], None));
    let reference = outputs(&out);
    let plan = dry_run(&file, &out);
    let (_, key, _) = plan.iter().find(|x| x.0 == "transfers").unwrap();
    let art = out
        .join("store")
        .join("transfers")
        .join(format!("{key}.art"));
    let mut bytes = std::fs::read(&art).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x20;
    std::fs::write(&art, &bytes).unwrap();
    // Every stage but `transfers` is read back; it is recomputed with a warning.
    let o = run(&file, &out, &["--log", "warn"], None);
    let text = ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("corrupted") && err.contains("transfers"),
        "{err}"
    );
    assert!(text.contains("10 of 11 stages cached"), "{text}");
    assert!(art.exists());
    assert!(art.with_extension("art.corrupt").exists());
    assert_eq!(outputs(&out), reference);
}

#[test]
fn a_second_writer_gets_a_clear_error() {
    let dir = temp_dir("lock");
    let file = scenario(&dir, 6e7);
    let out = dir.join("out");
    // This test process holds the store, as a running `railnoise run` would.
    let held = railnoise::store::ArtifactStore::open(&out.join("store")).unwrap();
    let o = run(&file, &out, &[], None);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("in use by another railnoise process"), "{err}");
    drop(held);
    ok(&run(&file, &out, &[], None));
}

#[test]
fn the_fe_receptance_store_key_covers_the_structure_inputs() {
    use railnoise::structures::{structure_key, StructureKind, TrackFoundation};
    let seed = railnoise::Scenario::seed();
    let track = StructureKind::Track(TrackFoundation::Slab);
    let key = |s: &railnoise::Scenario, k, h| structure_key(s, k, h).unwrap();
    let base = key(&seed, track, None);
    assert_eq!(base, key(&seed.clone(), track, None));
    let mut stiff = seed.clone();
    stiff.fastener.stiffness *= 100.0;
    let mut slab = seed.clone();
    slab.slab_track.mortar.material.youngs_modulus *= 2.0;
    for other in [
        key(&stiff, track, None),
        key(&slab, track, None),
        key(&seed, StructureKind::Track(TrackFoundation::Rigid), None),
        key(&seed, track, Some(0.05)),
    ] {
        assert_ne!(other, base);
    }
    // The wheel does not stand on the fasteners: its key ignores them.
    let wheel = key(&seed, StructureKind::Wheel, None);
    assert_eq!(wheel, key(&stiff, StructureKind::Wheel, None));
    let mut heavy = seed.clone();
    heavy.wheel.unsprung_mass *= 1.5;
    assert_ne!(wheel, key(&heavy, StructureKind::Wheel, None));
}
