//! `railnoise flow [SCENARIO.toml] [--steps N] [--out DIR]`: the wheel–rail LES.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use railnoise::Scenario;
use railnoise_flow::{ProbeWriter, RunOptions, VtrWriter, WheelRailCase};

use super::{CliError, CliResult};

#[derive(Args)]
#[command(
    after_help = "Runs the seed's near-field LES (§3.2.1): a box around one wheel and its rail, velocity \
                  inlet at the train speed, pressure outlet, no-slip wheel, rail and slab through the immersed \
                  boundary, Smagorinsky. Writes probes.csv (every les.grid.probe_every steps), VTK .vtr \
                  snapshots with a .pvd collection, flow.json (resolution, cut-off frequency, timings) and a \
                  checkpoint. A rerun with the same --out resumes from the checkpoint: probes.csv is cut back to \
                  the checkpoint's step and the snapshot series continues, so a run killed at any point and \
                  rerun has every step exactly once. The checkpoint is keyed by the scenario's LES inputs and \
                  the program version: one from other inputs is refused (use --restart). The folder is locked \
                  while a run writes into it."
)]
pub struct FlowArgs {
    /// Scenario file (TOML); the built-in seed scenario when omitted.
    scenario: Option<PathBuf>,
    /// Total number of steps (default: les.startup_steps + les.recorded_steps).
    #[arg(long)]
    steps: Option<u64>,
    /// Output folder.
    #[arg(long, default_value = "out/flow")]
    out: PathBuf,
    /// Print flow.json to stdout as well.
    #[arg(long)]
    json: bool,
    /// Discard the checkpoint, probes and snapshots in --out and start again from step 0.
    #[arg(long)]
    restart: bool,
}

/// What makes the checkpoint's state (and the probe rows): the case, the probes, their
/// interval and the program version. Not --steps, vtk_every or checkpoint_every.
fn checkpoint_key(case: &WheelRailCase, probe_every: u32) -> Result<String, CliError> {
    Ok(serde_json::to_string(&serde_json::json!({
        "program": format!("railnoise {}", env!("CARGO_PKG_VERSION")),
        "case": case,
        "probes": case.probes(),
        "probe_every": probe_every,
    }))?)
}

/// The leaves of two JSON values that differ, as `path: old → new`.
fn differences(
    old: &serde_json::Value,
    new: &serde_json::Value,
    path: &str,
    out: &mut Vec<String>,
) {
    use serde_json::Value;
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in b {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                differences(a.get(k).unwrap_or(&Value::Null), v, &p, out);
            }
        }
        (a, b) if a != b => {
            let short = |v: &Value| {
                let t = v.to_string();
                if t.chars().count() > 60 {
                    format!("{}…", t.chars().take(60).collect::<String>())
                } else {
                    t
                }
            };
            out.push(format!("{path}: {} → {}", short(a), short(b)));
        }
        _ => {}
    }
}

/// Remove the files a run writes into `out` (for --restart).
fn discard_run(out: &std::path::Path) -> Result<(), CliError> {
    for name in ["checkpoint.bin", "probes.csv", "flow.json"] {
        let p = out.join(name);
        match std::fs::remove_file(&p) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!("{}: cannot remove: {e}", p.display()).into())
            }
            _ => {}
        }
    }
    let snaps = out.join("snapshots");
    if snaps.is_dir() {
        for entry in std::fs::read_dir(&snaps).map_err(|e| format!("{}: {e}", snaps.display()))? {
            let entry = entry.map_err(|e| format!("{}: {e}", snaps.display()))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with("flow") && (name.ends_with(".vtr") || name.ends_with(".pvd")) {
                std::fs::remove_file(entry.path())
                    .map_err(|e| format!("{}: cannot remove: {e}", entry.path().display()))?;
            }
        }
    }
    Ok(())
}

/// The flow case of a scenario.
pub fn case_of(s: &Scenario) -> WheelRailCase {
    s.les_case()
}

pub fn run(a: FlowArgs) -> CliResult {
    let (scenario, _) = super::load_scenario(a.scenario.as_deref())?;
    let case = case_of(&scenario);
    let g = &scenario.les.grid;
    let total = a
        .steps
        .unwrap_or(scenario.les.startup_steps as u64 + scenario.les.recorded_steps as u64);
    railnoise::output::prepare_dir(&a.out)?;
    let _lock = railnoise::output::OutputLock::acquire(&a.out)?;
    if a.restart {
        discard_run(&a.out)?;
    }
    let key = checkpoint_key(&case, g.probe_every)?;
    let res = case.resolution()?;
    eprintln!(
        "railnoise flow: {} cells ({}×{}×{}), Δx = {} m, first-cell y+ ≈ {:.0}, resolved sources up to \
         f ≈ U/(4Δx) = {:.0} Hz (U/(8Δx) = {:.0} Hz)",
        res.cells, res.dims[0], res.dims[1], res.dims[2], res.spacing, res.first_cell_y_plus,
        res.cutoff_frequency_4, res.cutoff_frequency_8
    );
    let build = Instant::now();
    let mut solver = case.build()?;
    let build_s = build.elapsed().as_secs_f64();
    let checkpoint = a.out.join("checkpoint.bin");
    let resuming = checkpoint.exists();
    let mut probes = ProbeWriter::create(&a.out.join("probes.csv"), case.probes(), resuming)?;
    let snapshots = a.out.join("snapshots");
    railnoise::output::prepare_dir(&snapshots)?;
    let mut vtr = VtrWriter::new(
        &snapshots,
        "flow",
        (g.vtk_every / g.probe_every).max(1) as u64,
    )?;
    let opts = RunOptions {
        steps: total,
        snapshot_every: g.probe_every as u64,
        checkpoint_every: g.checkpoint_every as u64,
        checkpoint: Some(checkpoint.clone()),
        checkpoint_key: key,
        interrupt: Some(railnoise::interrupt::flag()),
    };
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} steps, ETA {eta} {msg}",
        )
        .map_err(|e| e.to_string())?,
    );
    let t0 = Instant::now();
    let start_step = if resuming { None } else { Some(0) };
    let mut first: Option<u64> = start_step;
    let mut last = None;
    let mut observers: Vec<&mut dyn railnoise_flow::FlowObserver> = vec![&mut probes];
    if g.vtk_every > 0 {
        observers.push(&mut vtr);
    }
    let result = railnoise_flow::run(&mut solver, &opts, &mut observers, |r| {
        if first.is_none() {
            first = Some(r.step - 1);
        }
        bar.set_position(r.step);
        bar.set_message(format!(
            "t = {:.4} s, CFL {:.2}, max |u| {:.1} m/s",
            r.time, r.cfl, r.max_velocity
        ));
        last = Some(*r);
    });
    bar.finish_and_clear();
    let wall = t0.elapsed().as_secs_f64();
    let resumed = match result {
        Err(railnoise_flow::FlowError::CheckpointMismatch {
            path,
            stored,
            expected,
        }) => {
            let mut diff = vec![];
            match (
                serde_json::from_str::<serde_json::Value>(&stored),
                serde_json::from_str::<serde_json::Value>(&expected),
            ) {
                (Ok(old), Ok(new)) => differences(&old, &new, "", &mut diff),
                _ => diff.push(stored),
            }
            return Err(format!(
                "{path} was written by a run with other inputs ({}); rerun with --restart to \
                 discard that run's outputs in {}, or give another --out",
                diff.join("; "),
                a.out.display()
            )
            .into());
        }
        Err(railnoise_flow::FlowError::Interrupted { step }) => {
            return Err(railnoise::interrupt::Interrupted {
                at: format!(
                    "after step {step} of {total}; {} holds it",
                    checkpoint.display()
                ),
            }
            .into())
        }
        other => other?,
    };
    if resumed && first.is_none() {
        // Nothing was run: keep flow.json and the collection of the run that got there.
        let msg = format!(
            "railnoise flow: {} already holds step {} (--steps {total}); nothing to run, outputs \
             unchanged",
            a.out.display(),
            solver.steps()
        );
        if a.json {
            match std::fs::read_to_string(a.out.join("flow.json")) {
                Ok(text) => println!("{text}"),
                Err(_) => eprintln!("{msg}"),
            }
        } else {
            println!("{msg}");
        }
        return Ok(());
    }
    let taken = solver.steps() - first.unwrap_or(solver.steps());
    let summary = serde_json::json!({
        "steps": solver.steps(),
        "time_s": solver.time(),
        "resumed": resumed,
        "steps_this_run": taken,
        "wall_s": wall,
        "setup_s": build_s,
        "cell_steps_per_s": if wall > 0.0 { res.cells as f64 * taken as f64 / wall } else { 0.0 },
        "last_step": last,
        "resolution": res,
        "frame": g.frame,
        "forcing_points": solver.forcing_points(),
        "solid_forces_n": solver.solid_forces(),
        "files": ["probes.csv", "snapshots/flow.pvd", "checkpoint.bin", "flow.json"],
    });
    let text = serde_json::to_string_pretty(&summary)?;
    let json_path = a.out.join("flow.json");
    std::fs::write(&json_path, &text).map_err(|e| format!("{}: {e}", json_path.display()))?;
    if a.json {
        println!("{text}");
    } else {
        println!(
            "railnoise flow: {} steps to t = {:.4} s in {:.1} s ({} this run); results in {}",
            solver.steps(),
            solver.time(),
            wall,
            taken,
            a.out.display()
        );
    }
    Ok(())
}
