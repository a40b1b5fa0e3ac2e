//! Band shards (`railnoise run --shard I/N`, `--shard auto` in a Slurm array), the merge, the
//! cost balancing of the FE bands, and `railnoise slurm`'s scripts. The FE end-to-end variant
//! is gated by `RAILNOISE_SLOW_TESTS=1`, the real Slurm run by `RAILNOISE_SLURM_TESTS=1`.

#[allow(dead_code)]
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::railnoise;
use railnoise::stages::ABORT_AFTER_STAGES_ENV;

const SLURM_VARS: [&str; 4] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_STEP",
];

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "railnoise-shards-test-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small analytic scenario (a fraction of a second per run).
fn analytic_scenario(dir: &Path) -> PathBuf {
    let mut s = railnoise::Scenario::seed();
    s.bands.from_hz = 250.0;
    s.bands.to_hz = 1000.0;
    s.rolling.frequencies_per_band = 2;
    s.receivers.truncate(1);
    let file = dir.join("analytic.toml");
    std::fs::write(&file, s.to_toml_string()).unwrap();
    file
}

/// `railnoise run FILE --out OUT EXTRA…`, with no Slurm variables (unless `env` sets them).
fn run(file: &Path, out: &Path, extra: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = railnoise();
    c.arg("run").arg(file).arg("--out").arg(out).args(extra);
    for v in SLURM_VARS
        .iter()
        .chain(&[ABORT_AFTER_STAGES_ENV, "RAILNOISE_FE_STOP_AFTER"])
    {
        c.env_remove(v);
    }
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(&ok(o)).unwrap()
}

/// The result tables of a run folder (CSV and results.json; not summary.json and report.md,
/// which carry the run time), as bytes.
fn tables(out: &Path) -> Vec<(String, Vec<u8>)> {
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
    files
}

/// Every artifact of a store: `stage/hash.art` and its bytes.
fn artifacts(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::new();
    for stage in std::fs::read_dir(out.join("store")).unwrap().flatten() {
        if !stage.path().is_dir() {
            continue;
        }
        for f in std::fs::read_dir(stage.path()).unwrap().flatten() {
            let name = format!(
                "{}/{}",
                stage.file_name().to_string_lossy(),
                f.file_name().to_string_lossy()
            );
            v.push((name, std::fs::read(f.path()).unwrap()));
        }
    }
    v.sort();
    v
}

fn cached_stages(file: &Path, out: &Path, extra: &[&str]) -> Vec<bool> {
    let mut args = vec!["--dry-run", "--json"];
    args.extend_from_slice(extra);
    json(&run(file, out, &args, &[]))["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["cached"].as_bool().unwrap())
        .collect()
}

#[test]
fn three_analytic_shards_then_a_merge_equal_an_unsharded_run_bit_for_bit() {
    let dir = temp_dir("analytic");
    let file = analytic_scenario(&dir);
    let whole = dir.join("whole");
    ok(&run(&file, &whole, &[], &[]));
    let sharded = dir.join("sharded");
    for i in 0..3 {
        let shard = format!("{i}/3");
        let j = json(&run(&file, &sharded, &["--shard", &shard, "--json"], &[]));
        assert_eq!(j["shard"], shard.as_str());
        // the analytic stages are all shard 0's
        let n = j["stages"].as_array().unwrap().len();
        assert_eq!(n, if i == 0 { 11 } else { 0 }, "{j}");
    }
    assert!(tables(&sharded).is_empty(), "a shard writes no tables");
    assert!(cached_stages(&file, &sharded, &[]).iter().all(|c| *c));
    let text = ok(&run(&file, &sharded, &[], &[]));
    assert!(text.contains("11 of 11 stages cached"), "{text}");
    let t = tables(&whole);
    assert!(t.len() >= 9, "{t:?}");
    assert_eq!(tables(&sharded), t);
    assert_eq!(artifacts(&sharded), artifacts(&whole));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_shard_reruns_alone_and_the_merge_completes() {
    let dir = temp_dir("killed");
    let file = analytic_scenario(&dir);
    let whole = dir.join("whole");
    ok(&run(&file, &whole, &[], &[]));
    let out = dir.join("out");
    // shard 0 is killed (SIGABRT) after its third stage; shards 1 and 2 finish
    let o = run(
        &file,
        &out,
        &["--shard", "0/3"],
        &[(ABORT_AFTER_STAGES_ENV, "3")],
    );
    assert!(!o.status.success());
    for s in ["1/3", "2/3"] {
        ok(&run(&file, &out, &["--shard", s], &[]));
    }
    let cached = cached_stages(&file, &out, &[]);
    assert_eq!(cached.iter().filter(|c| **c).count(), 3, "{cached:?}");
    // shard 0 again, alone: it keeps its three stages and computes the rest
    let j = json(&run(&file, &out, &["--shard", "0/3", "--json"], &[]));
    let st = j["stages"].as_array().unwrap();
    assert_eq!(st.iter().filter(|s| s["cached"] == true).count(), 3, "{j}");
    assert_eq!(st.len(), 11);
    let text = ok(&run(&file, &out, &[], &[]));
    assert!(text.contains("11 of 11 stages cached"), "{text}");
    assert_eq!(tables(&out), tables(&whole));
    assert_eq!(artifacts(&out), artifacts(&whole));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_shard_values_are_errors_naming_the_option_and_the_range() {
    let dir = temp_dir("bad");
    let file = analytic_scenario(&dir);
    let out = dir.join("out");
    for bad in ["3/3", "0/0", "-1/3", "1", "x/3", "1/3/3"] {
        let arg = format!("--shard={bad}");
        let o = run(&file, &out, &[&arg], &[]);
        assert!(!o.status.success(), "{bad}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains(&format!("--shard = `{bad}`")) && e.contains("0 ≤ I < N"),
            "{bad}: {e}"
        );
    }
    // --shard auto outside a Slurm array job
    let o = run(&file, &out, &["--shard", "auto"], &[]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("SLURM_ARRAY_TASK_ID is not set"), "{e}");
    // a task id beyond the count
    let o = run(
        &file,
        &out,
        &["--shard", "auto"],
        &[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    );
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("SLURM_ARRAY_TASK_COUNT = 3"), "{e}");
    assert!(!out.join("results.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shard_auto_reads_the_slurm_array_and_a_plain_run_ignores_it() {
    let dir = temp_dir("auto");
    let file = analytic_scenario(&dir);
    let out = dir.join("out");
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "4"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
        ("SLURM_ARRAY_TASK_MIN", "3"),
    ];
    let j = json(&run(&file, &out, &["--shard", "auto", "--json"], &slurm));
    assert_eq!(j["shard"], "1/3");
    assert_eq!(j["stages"].as_array().unwrap().len(), 0);
    // no --shard: an unrelated array job's variables do not shard the run
    let text = ok(&run(&file, &out, &[], &slurm));
    assert!(text.contains("0 of 11 stages cached"), "{text}");
    assert!(out.join("results.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The FE plan (no FE computed): 100–630 Hz at 3 elements per wavelength within 400 k DOFs
/// gives 4 bands at level 0 and 5 at level 1 (≈ 8× the DOFs, ≈ 50× the cost); three shards.
#[test]
fn fe_bands_are_balanced_by_expected_cost_not_by_count() {
    let dir = temp_dir("fe-plan");
    let mut s = railnoise::Scenario::seed();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = 630.0;
    s.acoustic_domain.elements_per_wavelength = 3.0;
    let file = dir.join("fe.toml");
    std::fs::write(&file, s.to_toml_string()).unwrap();
    let out = dir.join("out");
    let plan = |extra: &[&str]| -> Vec<serde_json::Value> {
        let mut args = vec![
            "--model",
            "fe",
            "--max-dofs",
            "400000",
            "--dry-run",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&run(&file, &out, &args, &[]))["stages"]
            .as_array()
            .unwrap()
            .clone()
    };
    let all = plan(&[]);
    assert_eq!(all.len(), 9);
    assert!(all
        .iter()
        .all(|b| b["name"] == "acoustic_band" && b["cached"] == false && b["shard"] == 0));
    let levels: Vec<u64> = all.iter().map(|b| b["level"].as_u64().unwrap()).collect();
    assert_eq!(levels, [0, 0, 0, 0, 1, 1, 1, 1, 1], "{all:?}");
    let cost = |b: &serde_json::Value| b["relative_cost"].as_f64().unwrap();
    let expensive = cost(&all[8]);
    assert!((40.0..80.0).contains(&expensive), "{expensive}");
    let shards: Vec<Vec<serde_json::Value>> = (0..3)
        .map(|i| plan(&["--shard", &format!("{i}/3")]))
        .collect();
    assert_eq!(shards.iter().map(Vec::len).sum::<usize>(), 9);
    let load = |v: &[serde_json::Value]| v.iter().map(cost).sum::<f64>();
    let l1 = |v: &[serde_json::Value]| v.iter().filter(|b| b["level"] == 1).count();
    // LPT: two expensive bands on each of two shards, the fifth with the four cheap ones;
    // the makespan is two expensive bands, the optimum
    let mut split: Vec<(usize, usize)> = shards.iter().map(|v| (l1(v), v.len())).collect();
    split.sort();
    assert_eq!(split, [(1, 5), (2, 2), (2, 2)], "{shards:?}");
    let makespan = shards.iter().map(|v| load(v)).fold(0.0, f64::max);
    assert!((makespan - 2.0 * expensive).abs() < 1e-9, "{makespan}");
    // (dealt by count in contiguous blocks of three, the last shard would get three
    // expensive bands: 1.5× this makespan)
    assert!(!out.exists(), "a dry run writes nothing");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Three FE shards (one band each, level 0, coarse structures), a lost shard rerun alone and
/// the merge, against an unsharded run. Five runs build the FE wheel and track: about 45 min
/// of wall time on the loaded 2-core machine (each shard ≈ 8.7 min, the unsharded run ≈ 16
/// min), so gated.
#[test]
fn three_fe_shards_and_a_merge_equal_an_unsharded_run() {
    if std::env::var("RAILNOISE_SLOW_TESTS").is_err() {
        eprintln!("skipped: set RAILNOISE_SLOW_TESTS=1");
        return;
    }
    let dir = temp_dir("fe");
    let mut s = railnoise::Scenario::seed();
    s.bands.from_hz = 100.0;
    s.bands.to_hz = 160.0;
    s.acoustic_domain.infinite_element_order = 2;
    let file = dir.join("fe.toml");
    std::fs::write(&file, s.to_toml_string()).unwrap();
    // the coarse FE chain without `run` (`run` here adds it)
    let with = |extra: &[&str]| -> Vec<String> {
        common::FE_ARGS[1..]
            .iter()
            .chain(&["--no-vtu"])
            .chain(extra)
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
    };
    let whole = dir.join("whole");
    ok(&run(&file, &whole, &strs(&with(&[])), &[]));
    let out = dir.join("out");
    for i in 0..3 {
        let shard = format!("{i}/3");
        let j = json(&run(
            &file,
            &out,
            &strs(&with(&["--shard", &shard, "--json"])),
            &[],
        ));
        assert_eq!(j["computed_bands_hz"].as_array().unwrap().len(), 1, "{j}");
        assert_eq!(j["other_bands"], 2);
    }
    assert!(!out.join("results.json").exists());
    // shard 1's band is lost: it reruns alone and recomputes just that band
    let plan = json(&run(
        &file,
        &out,
        &strs(&with(&["--dry-run", "--json", "--shard", "1/3"])),
        &[],
    ));
    let lost = &plan["stages"][0];
    std::fs::remove_file(
        out.join("store/acoustic_band")
            .join(format!("{}.art", lost["key"].as_str().unwrap())),
    )
    .unwrap();
    let cached = cached_stages(&file, &out, &strs(&with(&[])));
    assert_eq!(cached.iter().filter(|c| !**c).count(), 1);
    let j = json(&run(
        &file,
        &out,
        &strs(&with(&["--shard", "1/3", "--json"])),
        &[],
    ));
    assert_eq!(j["computed_bands_hz"][0], lost["band_hz"]);
    let j = json(&run(&file, &out, &strs(&with(&["--json"])), &[]));
    assert_eq!(j["computed_bands"], 0);
    // the band results and the receiver tables are those of the unsharded run, bit for bit
    // (the per-band timings and the run times differ)
    let strip = |out: &Path| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap())
                .unwrap();
        for b in v["bands"].as_array_mut().unwrap() {
            for k in [
                "build_s",
                "factorise_s",
                "solve_s",
                "structure_s",
                "peak_memory_mb",
            ] {
                b.as_object_mut().unwrap().remove(k);
            }
        }
        for k in ["elapsed_s", "computed_bands"] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    assert_eq!(strip(&out), strip(&whole));
    for f in ["receivers.csv", "response.csv"] {
        assert_eq!(
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(whole.join(f)).unwrap(),
            "{f}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn slurm(args: &[&str]) -> Output {
    railnoise().arg("slurm").args(args).output().unwrap()
}

#[test]
fn slurm_writes_an_array_job_a_dependent_merge_and_a_driver() {
    let dir = temp_dir("slurm");
    let file = analytic_scenario(&dir);
    let out = dir.join("run");
    let o = slurm(&[
        file.to_str().unwrap(),
        "--shards",
        "3",
        "--partition",
        "debug",
        "--time",
        "0:30:00",
        "--mem",
        "4G",
        "--cpus-per-task",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--program",
        "/opt/railnoise/bin/railnoise",
        "--",
        "--model",
        "analytic",
        "--log",
        "info",
    ]);
    let text = ok(&o);
    assert!(text.contains("submit with: bash"), "{text}");
    let read = |n: &str| {
        std::fs::read_to_string(out.join("slurm").join(n))
            .unwrap()
            .replace(dir.to_str().unwrap(), "<DIR>")
    };
    let v = env!("CARGO_PKG_VERSION");
    let header = "#SBATCH --job-name=railnoise-analytic\n\
                  #SBATCH --ntasks=1\n\
                  #SBATCH --cpus-per-task=2\n\
                  #SBATCH --mem=4G\n\
                  #SBATCH --time=0:30:00\n\
                  #SBATCH --partition=debug\n";
    let env = "set -euo pipefail\nexport RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n";
    let cmd = "/opt/railnoise/bin/railnoise run <DIR>/analytic.toml --out <DIR>/run --model \
               analytic --log info";
    assert_eq!(
        read("shards.sbatch"),
        format!(
            "#!/bin/bash\n# Written by `railnoise slurm` (railnoise {v}): the 3 shards of the \
             run, one array task each; task k computes shard k/3 of the bands into the store.\n\
             {header}#SBATCH --array=0-2\n#SBATCH --output=<DIR>/run/slurm/logs/shard-%A_%a.out\n\
             {env}exec {cmd} --shard auto\n"
        )
    );
    assert_eq!(
        read("merge.sbatch"),
        format!(
            "#!/bin/bash\n# Written by `railnoise slurm` (railnoise {v}): the merge: assembles \
             the shards' bands (computing any that are missing) and writes the tables.\n\
             {header}#SBATCH --output=<DIR>/run/slurm/logs/merge-%j.out\n{env}exec {cmd}\n"
        )
    );
    let submit = read("submit.sh");
    assert!(submit.starts_with("#!/bin/bash\n"), "{submit}");
    for line in [
        "array=$(sbatch --parsable shards.sbatch)\n",
        "merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes \
         merge.sbatch)\n",
        "cd \"$(dirname \"$0\")\"\n",
    ] {
        assert!(submit.contains(line), "{line}\n{submit}");
    }
    assert!(out.join("slurm/logs").is_dir());
    // the driver is valid bash
    let o = Command::new("bash")
        .arg("-n")
        .arg(out.join("slurm/submit.sh"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn slurm_options_are_validated_with_errors_naming_them() {
    let dir = temp_dir("slurm-bad");
    let file = analytic_scenario(&dir);
    let f = file.to_str().unwrap();
    let out = dir.join("run");
    let o = out.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["--shards", "0"],
            "--shards = `0` is not allowed: 1 to 100000",
        ),
        (vec!["--shards", "2", "--time", "1h"], "--time = `1h`"),
        (vec!["--shards", "2", "--mem", "16GB"], "--mem = `16GB`"),
        (
            vec!["--shards", "2", "--partition", "a b"],
            "--partition = `a b`",
        ),
        (
            vec!["--shards", "2", "--cpus-per-task", "0"],
            "--cpus-per-task = `0`",
        ),
        (vec!["--shards", "2", "--", "--shard", "0/2"], "--shard"),
        (
            vec!["--shards", "2", "--", "--no-such-option"],
            "--no-such-option",
        ),
        (vec!["--shards", "2", "--", "--model", "quantum"], "quantum"),
    ] {
        let mut a = vec![f, "--out", o];
        a.extend(args.iter());
        let r = slurm(&a);
        assert!(!r.status.success(), "{args:?}");
        let e = String::from_utf8_lossy(&r.stderr);
        assert!(e.contains(needle), "{args:?}: {e}");
    }
    assert!(!out.exists(), "nothing written on an error");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `mpirun -np 2 railnoise run` (feature `mpi`, and `mpirun` on the PATH): rank r computes
/// shard r/2, rank 0 assembles; the tables equal an unsharded run's.
#[cfg(feature = "mpi")]
#[test]
fn mpirun_with_two_ranks_equals_an_unsharded_run() {
    if Command::new("mpirun").arg("--version").output().is_err() {
        eprintln!("skipped: no mpirun (Debian: openmpi-bin)");
        return;
    }
    let dir = temp_dir("mpi");
    let file = analytic_scenario(&dir);
    let whole = dir.join("whole");
    ok(&run(&file, &whole, &[], &[]));
    let out = dir.join("mpi");
    let o = Command::new("mpirun")
        .args(["--allow-run-as-root", "--oversubscribe", "-np", "2"])
        .arg(env!("CARGO_BIN_EXE_railnoise"))
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let text = ok(&o);
    assert!(text.contains("11 of 11 stages cached"), "{text}");
    assert_eq!(
        text.matches("pass-by").count(),
        1,
        "rank 0 alone reports: {text}"
    );
    assert_eq!(tables(&out), tables(&whole));
    assert_eq!(artifacts(&out), artifacts(&whole));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The whole thing on a real single-node Slurm (slurmctld + slurmd on localhost):
/// `.ci/slurm-test.sh` installs and starts it, runs `railnoise slurm` with 3 shards, submits,
/// waits and compares the merged results with an unsharded run.
#[test]
fn a_real_slurm_runs_the_scripts() {
    if std::env::var("RAILNOISE_SLURM_TESTS").is_err() {
        eprintln!("skipped: set RAILNOISE_SLURM_TESTS=1 (needs root, Debian's slurm-wlm)");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let o = Command::new("bash")
        .arg(root.join(".ci/slurm-test.sh"))
        .env("RAILNOISE_BIN", env!("CARGO_BIN_EXE_railnoise"))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("slurm-test: merged results equal the unsharded run"),
        "{text}"
    );
}
