//! `railnoise slurm SCENARIO --shards N [...] [-- RUN-OPTIONS]`: the sbatch scripts of a
//! sharded run: an array job of N shards (`railnoise run --shard auto`), then a merge job
//! that waits for all of them (`--dependency=afterok`), and a driver that submits both.

use std::path::{Path, PathBuf};

use clap::{Args, Parser};
use railnoise::shard::MAX_SHARDS;
use serde::Serialize;
use thiserror::Error;

use super::CliResult;

#[derive(Args)]
#[command(
    after_help = "Writes OUT/slurm/shards.sbatch (an array job --array=0-(N-1): each task runs \
                  `railnoise run SCENARIO --out OUT --shard auto`, which reads SLURM_ARRAY_TASK_ID \
                  and computes its share of the bands into OUT/store), OUT/slurm/merge.sbatch \
                  (`railnoise run SCENARIO --out OUT`: assembles the results, computing whatever \
                  is missing) and OUT/slurm/submit.sh, which submits the array with \
                  `sbatch --parsable` and the merge with --dependency=afterok:<array> \
                  --kill-on-invalid-dep=yes (a failed shard cancels the merge; rerun \
                  submit.sh: the finished bands are kept). Logs go to OUT/slurm/logs.\n\n\
                  Options after `--` are passed to both `railnoise run` lines (e.g. \
                  `-- --model fe --max-dofs 400000`) and checked now. OUT, SCENARIO and the \
                  railnoise program must be on storage every node sees; the paths are written \
                  absolute. RAYON_NUM_THREADS is set to the task's CPUs.\n\n\
                  Example: railnoise slurm seed.toml --shards 8 --partition compute --time 4:00:00 \
                  --mem 20G --cpus-per-task 8 --out /scratch/run1 -- --model fe && bash \
                  /scratch/run1/slurm/submit.sh"
)]
pub struct SlurmArgs {
    /// Scenario file (TOML); the built-in seed scenario when omitted.
    scenario: Option<PathBuf>,
    /// Number of shards (array tasks), 1 to 100000 (Slurm's MaxArraySize, 1001 by default,
    /// may be lower).
    #[arg(long)]
    shards: usize,
    /// Slurm partition (sbatch --partition); the cluster's default when omitted.
    #[arg(long)]
    partition: Option<String>,
    /// Wall time per task (sbatch --time: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS).
    #[arg(long)]
    time: Option<String>,
    /// Memory per task (sbatch --mem: a number with an optional K, M, G or T suffix).
    #[arg(long)]
    mem: Option<String>,
    /// CPUs per task (sbatch --cpus-per-task), 1 to 4096.
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
    /// The run's output folder (its store/ collects the shards' bands); the scripts go to
    /// OUT/slurm.
    #[arg(long, default_value = "out/run")]
    out: PathBuf,
    /// Job name (sbatch --job-name); `railnoise-<scenario name>` when omitted.
    #[arg(long)]
    job_name: Option<String>,
    /// The railnoise program the jobs run; this one when omitted.
    #[arg(long)]
    program: Option<PathBuf>,
    /// Print the written files as JSON.
    #[arg(long)]
    json: bool,
    /// Options of `railnoise run` for both jobs (after `--`).
    #[arg(last = true, allow_hyphen_values = true)]
    run_options: Vec<String>,
}

/// An option of `railnoise slurm` out of range.
#[derive(Debug, Error)]
#[error("{option} = `{value}` is not allowed: {allowed}")]
pub struct SlurmOptionError {
    /// The option.
    pub option: &'static str,
    /// The value given.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

fn bad(option: &'static str, value: &str, allowed: impl Into<String>) -> SlurmOptionError {
    SlurmOptionError {
        option,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// The run options after `--`, checked by the `run` command's own parser.
#[derive(Parser)]
struct RunCheck {
    #[command(flatten)]
    run: super::run::RunArgs,
}

/// sbatch --time: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS, or UNLIMITED.
fn valid_time(t: &str) -> bool {
    if t.eq_ignore_ascii_case("unlimited") || t.eq_ignore_ascii_case("infinite") {
        return true;
    }
    let num = |x: &str| !x.is_empty() && x.len() <= 6 && x.bytes().all(|b| b.is_ascii_digit());
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, t),
    };
    let parts: Vec<&str> = rest.split(':').collect();
    if !parts.iter().all(|p| num(p)) || days.is_some_and(|d| !num(d)) {
        return false;
    }
    (1..=3).contains(&parts.len())
}

/// sbatch --mem: digits and an optional K/M/G/T suffix, not zero.
fn valid_mem(m: &str) -> bool {
    let digits = m.trim_end_matches(['K', 'M', 'G', 'T', 'k', 'm', 'g', 't']);
    m.len() - digits.len() <= 1
        && !digits.is_empty()
        && digits.bytes().all(|b| b.is_ascii_digit())
        && digits.bytes().any(|b| b != b'0')
}

fn valid_name(n: &str, extra: &[u8]) -> bool {
    !n.is_empty()
        && n.len() <= 128
        && n.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"_.-".contains(&b) || extra.contains(&b))
}

/// A path for a `#SBATCH` line or a script: absolute, and without characters sbatch or the
/// shell would read.
fn script_path(option: &'static str, p: &Path) -> Result<String, SlurmOptionError> {
    let text = p.display().to_string();
    if text
        .chars()
        .any(|c| c.is_whitespace() || c.is_control() || c == '%')
    {
        return Err(bad(
            option,
            &text,
            "a path without spaces, control characters or `%` (sbatch reads them in \
             --output)",
        ));
    }
    Ok(text)
}

/// `text` single-quoted for bash.
fn quote(text: &str) -> String {
    if !text.is_empty()
        && text
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"_./-=:,+@".contains(&b))
    {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
}

/// The three files of a sharded run.
#[derive(Debug, Clone, PartialEq)]
pub struct Scripts {
    /// `shards.sbatch`.
    pub shards: String,
    /// `merge.sbatch`.
    pub merge: String,
    /// `submit.sh`.
    pub submit: String,
}

/// Everything the scripts say, checked.
struct Plan {
    shards: usize,
    header: Vec<String>,
    run: Vec<String>,
    logs: String,
}

fn plan(
    a: &SlurmArgs,
    out_abs: &Path,
    scenario_abs: Option<&Path>,
) -> Result<Plan, SlurmOptionError> {
    if !(1..=MAX_SHARDS).contains(&a.shards) {
        return Err(bad(
            "--shards",
            &a.shards.to_string(),
            format!("1 to {MAX_SHARDS}"),
        ));
    }
    if !(1..=4096).contains(&a.cpus_per_task) {
        return Err(bad(
            "--cpus-per-task",
            &a.cpus_per_task.to_string(),
            "1 to 4096",
        ));
    }
    let mut header = Vec::new();
    let name = match &a.job_name {
        Some(n) => n.clone(),
        None => format!(
            "railnoise-{}",
            a.scenario
                .as_deref()
                .and_then(Path::file_stem)
                .map_or("seed".into(), |s| s.to_string_lossy().into_owned())
        ),
    };
    if !valid_name(&name, &[]) {
        return Err(bad(
            "--job-name",
            &name,
            "1–128 characters of A–Z, a–z, 0–9, `_`, `.`, `-` (give --job-name if the scenario's \
             file name has others)",
        ));
    }
    header.push(format!("--job-name={name}"));
    header.push("--ntasks=1".into());
    header.push(format!("--cpus-per-task={}", a.cpus_per_task));
    if let Some(m) = &a.mem {
        if !valid_mem(m) {
            return Err(bad(
                "--mem",
                m,
                "a positive number with an optional K, M, G or T suffix (e.g. 16G)",
            ));
        }
        header.push(format!("--mem={m}"));
    }
    if let Some(t) = &a.time {
        if !valid_time(t) {
            return Err(bad(
                "--time",
                t,
                "MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS (e.g. 4:00:00)",
            ));
        }
        header.push(format!("--time={t}"));
    }
    if let Some(p) = &a.partition {
        if !valid_name(p, b",") {
            return Err(bad(
                "--partition",
                p,
                "a partition name (A–Z, a–z, 0–9, `_`, `.`, `-`; a comma-separated list)",
            ));
        }
        header.push(format!("--partition={p}"));
    }
    for o in &a.run_options {
        if ["--out", "--shard", "--dry-run"]
            .iter()
            .any(|x| o == x || o.starts_with(&format!("{x}=")))
        {
            return Err(bad(
                "run options after --",
                o,
                "any `railnoise run` option but --out, --shard and --dry-run (railnoise slurm \
                 sets them)",
            ));
        }
    }
    let program = match &a.program {
        Some(p) => p.clone(),
        None => std::env::current_exe().unwrap_or_else(|_| PathBuf::from("railnoise")),
    };
    let mut run = vec![quote(&script_path("--program", &program)?), "run".into()];
    let mut check = vec!["railnoise-run".to_string()];
    if let Some(s) = scenario_abs {
        run.push(quote(&s.display().to_string()));
        check.push(s.display().to_string());
    }
    let out = script_path("--out", out_abs)?;
    run.push("--out".into());
    run.push(quote(&out));
    check.extend(["--out".into(), out.clone()]);
    check.extend(a.run_options.iter().cloned());
    if let Err(e) = RunCheck::try_parse_from(&check) {
        let text = e.to_string();
        let first = text
            .lines()
            .next()
            .unwrap_or_default()
            .trim_start_matches("error: ");
        return Err(bad(
            "run options after --",
            &a.run_options.join(" "),
            format!("options of `railnoise run` ({first})"),
        ));
    }
    run.extend(a.run_options.iter().map(|o| quote(o)));
    Ok(Plan {
        shards: a.shards,
        header,
        run,
        logs: format!("{out}/slurm/logs"),
    })
}

/// The scripts of `plan`.
fn scripts(p: &Plan) -> Scripts {
    let version = env!("CARGO_PKG_VERSION");
    let head = |what: &str, extra: &[String]| {
        let mut s =
            format!("#!/bin/bash\n# Written by `railnoise slurm` (railnoise {version}): {what}\n");
        for h in p.header.iter().chain(extra) {
            s.push_str(&format!("#SBATCH {h}\n"));
        }
        s.push_str("set -euo pipefail\nexport RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
        s
    };
    let run = p.run.join(" ");
    let last = p.shards - 1;
    let shards = head(
        &format!(
            "the {} shards of the run, one array task each; task k computes shard k/{} of the \
             bands into the store.",
            p.shards, p.shards
        ),
        &[
            format!("--array=0-{last}"),
            format!("--output={}/shard-%A_%a.out", p.logs),
        ],
    ) + &format!("exec {run} --shard auto\n");
    let merge = head(
        "the merge: assembles the shards' bands (computing any that are missing) and writes the \
         tables.",
        &[format!("--output={}/merge-%j.out", p.logs)],
    ) + &format!("exec {run}\n");
    let submit = format!(
        "#!/bin/bash\n\
         # Written by `railnoise slurm` (railnoise {version}): submits the {n} shards as an array \
         job, then the merge,\n\
         # which starts when every shard has succeeded (a failed shard cancels it: fix, then run \
         this again;\n\
         # the bands already in the store are not recomputed).\n\
         set -euo pipefail\n\
         cd \"$(dirname \"$0\")\"\n\
         array=$(sbatch --parsable shards.sbatch)\n\
         array=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes merge.sbatch)\n\
         merge=${{merge%%;*}}\n\
         echo \"submitted: shards job $array (array 0-{last}), merge job $merge (after all shards)\"\n",
        n = p.shards
    );
    Scripts {
        shards,
        merge,
        submit,
    }
}

#[derive(Serialize)]
struct Written {
    shards: usize,
    files: Vec<String>,
    submit: String,
}

fn absolute(option: &'static str, p: &Path) -> Result<PathBuf, SlurmOptionError> {
    std::path::absolute(p).map_err(|e| bad(option, &p.display().to_string(), e.to_string()))
}

pub fn run(a: SlurmArgs) -> CliResult {
    // the scenario must load now, not on the cluster
    let _ = super::load_scenario(a.scenario.as_deref())?;
    let scenario_abs = match &a.scenario {
        Some(s) => Some(std::fs::canonicalize(s)?),
        None => None,
    };
    let out = absolute("--out", &a.out)?;
    let p = plan(&a, &out, scenario_abs.as_deref())?;
    let text = scripts(&p);
    let dir = out.join("slurm");
    std::fs::create_dir_all(dir.join("logs"))?;
    let mut files = Vec::new();
    for (name, body, exec) in [
        ("shards.sbatch", &text.shards, false),
        ("merge.sbatch", &text.merge, false),
        ("submit.sh", &text.submit, true),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, body)?;
        if exec {
            use std::os::unix::fs::PermissionsExt as _;
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))?;
        }
        files.push(path.display().to_string());
    }
    let submit = dir.join("submit.sh").display().to_string();
    if a.json {
        return super::print_json(&Written {
            shards: p.shards,
            files,
            submit,
        });
    }
    super::print_text(&format!(
        "wrote {}; submit with: bash {submit}\n",
        files.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_time_and_memory_formats() {
        for t in [
            "30",
            "30:00",
            "4:00:00",
            "1-0",
            "1-12:00",
            "2-00:00:00",
            "UNLIMITED",
        ] {
            assert!(valid_time(t), "{t}");
        }
        for t in ["", "1h", "1:2:3:4", "-1", "1-", "a-1", "1-1:2:3:4", "1.5"] {
            assert!(!valid_time(t), "{t}");
        }
        for m in ["16G", "4000", "512M", "1T", "8g"] {
            assert!(valid_mem(m), "{m}");
        }
        for m in ["", "0", "0G", "G", "16GB", "1.5G", "-1G", "16 G"] {
            assert!(!valid_mem(m), "{m}");
        }
        assert_eq!(quote("/a/b-c.toml"), "/a/b-c.toml");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote(""), "''");
    }
}
