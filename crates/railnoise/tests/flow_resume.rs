//! `railnoise flow` killed at random instants (SIGKILL, SIGTERM, SIGINT) and rerun: every
//! step appears in probes.csv exactly once, with the values of an uninterrupted run; one
//! continuous snapshot series; the folder lock; checkpoints keyed by the inputs.

#[allow(dead_code)]
mod common;

use common::railnoise;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

const STEPS: u64 = 200;

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("railnoise-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A coarse scenario (10 cm cells, about 2 k cells): a step takes well under a millisecond.
fn coarse_scenario(dir: &Path, speed_kmh: f64) -> PathBuf {
    let mut s = railnoise::Scenario::seed();
    s.les.grid.spacing = 0.1;
    s.les.grid.probe_every = 1;
    s.les.grid.vtk_every = 2;
    s.les.grid.checkpoint_every = 3;
    s.les.inlet_speed_kmh = speed_kmh;
    let file = dir.join(format!("coarse_{speed_kmh}.toml"));
    std::fs::write(&file, s.to_toml_string()).unwrap();
    file
}

fn flow(file: &Path, out: &Path, steps: u64) -> std::process::Command {
    let mut c = railnoise();
    c.args(["flow", file.to_str().unwrap(), "--steps"])
        .arg(steps.to_string())
        .args(["--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

/// The steps of probes.csv's rows, and its text after the header.
fn probe_rows(out: &Path) -> (Vec<u64>, String) {
    let text = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("step,time,"));
    let body: Vec<&str> = lines.collect();
    let steps = body
        .iter()
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    (steps, body.join("\n"))
}

/// The files listed in the collection, in order.
fn pvd_files(out: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(out.join("snapshots/flow.pvd")).unwrap();
    text.lines()
        .filter_map(|l| {
            let rest = &l[l.find("file=\"")? + 6..];
            Some(rest[..rest.find('"')?].to_string())
        })
        .collect()
}

/// A small deterministic generator, so a failure can be replayed.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn a_run_killed_at_random_points_and_rerun_has_every_step_exactly_once() {
    let dir = tmpdir("kill");
    let file = coarse_scenario(&dir, 350.0);
    // Uninterrupted reference.
    let reference = dir.join("reference");
    let t0 = Instant::now();
    let out = flow(&file, &reference, STEPS).output().unwrap();
    let full = t0.elapsed();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (ref_steps, ref_text) = probe_rows(&reference);
    assert_eq!(ref_steps, (1..=STEPS).collect::<Vec<_>>());

    let out = dir.join("killed");
    let mut rng = Lcg(17);
    let mut kills = 0;
    // Kill 10 runs at instants spread over a whole run's duration (set-up included), cycling
    // through the signals; a run that finished before its signal counts as done.
    for round in 0..10 {
        let mut child = flow(&file, &out, STEPS).spawn().unwrap();
        // Up to 30 % of the reference run: each killed run gets only part of the way.
        std::thread::sleep(full.mul_f64(0.3 * rng.next()));
        let signal = ["KILL", "TERM", "INT"][round % 3];
        if child.try_wait().unwrap().is_none() {
            if signal == "KILL" {
                let _ = child.kill();
            } else {
                let _ = std::process::Command::new("kill")
                    .arg(format!("-{signal}"))
                    .arg(child.id().to_string())
                    .status();
            }
            kills += 1;
        }
        let _ = child.wait_with_output().unwrap();
        // Between kills the folder is always consistent: rows 1..=k for some k.
        if out.join("probes.csv").exists() {
            let (steps, _) = probe_rows(&out);
            let n = steps.len() as u64;
            assert_eq!(steps, (1..=n).collect::<Vec<_>>(), "round {round}");
        }
    }
    assert!(
        kills >= 3,
        "only {kills} runs were killed before they finished"
    );
    let done = flow(&file, &out, STEPS).output().unwrap();
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let (steps, text) = probe_rows(&out);
    assert_eq!(steps, (1..=STEPS).collect::<Vec<_>>());
    assert_eq!(
        text, ref_text,
        "a resumed run reproduces the uninterrupted one to the last digit"
    );
    // One continuous snapshot series: every other snapshot step (1, 3, …), each file present,
    // no stray file from a killed run.
    let want: Vec<String> = (1..=STEPS)
        .step_by(2)
        .map(|s| format!("flow_{s:07}.vtr"))
        .collect();
    assert_eq!(pvd_files(&out), want);
    let mut on_disk: Vec<String> = std::fs::read_dir(out.join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".vtr"))
        .collect();
    on_disk.sort();
    assert_eq!(on_disk, want);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("flow.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], STEPS);
}

#[test]
fn a_rerun_with_fewer_steps_keeps_the_outputs() {
    let dir = tmpdir("fewer");
    let file = coarse_scenario(&dir, 350.0);
    let out = dir.join("out");
    assert!(flow(&file, &out, 8).status().unwrap().success());
    let json = std::fs::read_to_string(out.join("flow.json")).unwrap();
    let pvd = std::fs::read_to_string(out.join("snapshots/flow.pvd")).unwrap();
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let o = flow(&file, &out, 3).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(out.join("flow.json")).unwrap(),
        json
    );
    assert_eq!(
        std::fs::read_to_string(out.join("snapshots/flow.pvd")).unwrap(),
        pvd
    );
    assert_eq!(
        std::fs::read_to_string(out.join("probes.csv")).unwrap(),
        probes
    );
    assert_eq!(pvd_files(&out).len(), 4);
}

#[test]
fn a_checkpoint_of_another_speed_is_refused_and_restart_discards_it() {
    let dir = tmpdir("key");
    let fast = coarse_scenario(&dir, 350.0);
    let slow = coarse_scenario(&dir, 200.0);
    let out = dir.join("out");
    assert!(flow(&fast, &out, 4).status().unwrap().success());
    let o = flow(&slow, &out, 6).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("case.speed") && err.contains("--restart") && err.contains("checkpoint.bin"),
        "{err}"
    );
    let (steps, _) = probe_rows(&out);
    assert_eq!(
        steps,
        vec![1, 2, 3, 4],
        "a refused resume leaves the folder alone"
    );
    let o = flow(&slow, &out, 3)
        .arg("--restart")
        .arg("--json")
        .stdout(Stdio::piped())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["resumed"], false);
    assert_eq!(probe_rows(&out).0, vec![1, 2, 3]);
}

#[test]
fn a_second_writer_into_the_same_folder_is_refused() {
    let dir = tmpdir("lock");
    let file = coarse_scenario(&dir, 350.0);
    let out = dir.join("out");
    let mut first = flow(&file, &out, 1_000_000).spawn().unwrap();
    // The lock is taken before probes.csv is created.
    let t0 = Instant::now();
    while !out.join("probes.csv").exists() && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    let second = flow(&file, &out, 10).output().unwrap();
    let _ = first.kill();
    let _ = first.wait();
    assert!(!second.status.success());
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(
        err.contains("in use by another railnoise process") && err.contains(out.to_str().unwrap()),
        "{err}"
    );
    // SIGKILL leaves no stale lock: the next run resumes.
    let o = flow(&file, &out, 2).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_file_where_the_output_folder_should_be_is_named() {
    let dir = tmpdir("notdir");
    let file = coarse_scenario(&dir, 350.0);
    let out = dir.join("taken");
    std::fs::write(&out, "not a folder").unwrap();
    let o = flow(&file, &out, 2).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(out.to_str().unwrap()) && err.contains("not a folder"),
        "{err}"
    );
}

/// SIGINT is graceful: the run stops after the current step, writes its checkpoint (here the
/// only one: checkpoint_every is far beyond the run), exits 130 saying how to resume, and a
/// rerun continues from that step with every step exactly once.
#[test]
fn sigint_stops_after_the_step_with_a_checkpoint_and_a_rerun_resumes() {
    let dir = tmpdir("sigint");
    let mut s = railnoise::Scenario::seed();
    s.les.grid.spacing = 0.1;
    s.les.grid.probe_every = 1;
    s.les.grid.vtk_every = 0;
    s.les.grid.checkpoint_every = 1_000_000;
    let file = dir.join("coarse.toml");
    std::fs::write(&file, s.to_toml_string()).unwrap();
    let out = dir.join("out");
    let mut child = flow(&file, &out, 1_000_000).spawn().unwrap();
    // wait for some steps on disk (probes are flushed per row)
    let t0 = Instant::now();
    while std::fs::read_to_string(out.join("probes.csv"))
        .map(|t| t.lines().count() < 20)
        .unwrap_or(true)
    {
        assert!(t0.elapsed() < Duration::from_secs(120), "no progress");
        assert!(child.try_wait().unwrap().is_none(), "exited early");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::process::Command::new("kill")
        .arg("-INT")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    let t1 = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if t1.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("did not stop within 60 s of SIGINT");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = {
        use std::io::Read;
        let mut e = String::new();
        child.stderr.take().unwrap().read_to_string(&mut e).unwrap();
        e
    };
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted (SIGINT/SIGTERM) after step")
            && stderr.contains("rerun the same command to resume"),
        "{stderr}"
    );
    assert!(out.join("checkpoint.bin").is_file());
    let (steps, _) = probe_rows(&out);
    let k = steps.len() as u64;
    assert!(k >= 20);
    assert_eq!(steps, (1..=k).collect::<Vec<_>>());
    // the rerun starts after step k: k + 5 steps in all, each once
    let done = flow(&file, &out, k + 5).output().unwrap();
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let (steps, _) = probe_rows(&out);
    assert_eq!(steps, (1..=k + 5).collect::<Vec<_>>());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("flow.json")).unwrap()).unwrap();
    assert_eq!(
        (
            summary["resumed"].as_bool(),
            summary["steps_this_run"].as_u64()
        ),
        (Some(true), Some(5))
    );
}
