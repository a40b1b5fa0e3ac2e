//! `railnoise flow [SCENARIO.toml] [--steps N] [--out DIR]`: the wheel–rail LES.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use railnoise::Scenario;
use railnoise_flow::{Frame, ProbeWriter, RunOptions, VtrWriter, WheelRailCase};

use super::CliResult;

#[derive(Args)]
#[command(
    after_help = "Runs the seed's near-field LES (§3.2.1): a box around one wheel and its rail, velocity \
                  inlet at the train speed, pressure outlet, no-slip wheel, rail and slab through the immersed \
                  boundary, Smagorinsky. Writes probes.csv (every les.grid.probe_every steps), VTK .vtr \
                  snapshots with a .pvd collection, flow.json (resolution, cut-off frequency, timings) and a \
                  checkpoint; a rerun with the same --out resumes from the checkpoint."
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
}

/// The flow case of a scenario.
pub fn case_of(s: &Scenario) -> WheelRailCase {
    let l = &s.les;
    let g = &l.grid;
    WheelRailCase {
        speed: l.inlet_speed_kmh / 3.6,
        spacing: g.spacing,
        z_stretch: g.z_stretch,
        upstream: g.upstream,
        downstream: g.downstream,
        half_width: g.half_width,
        height: g.height,
        slab_depth: g.slab_depth,
        rail_y: WheelRailCase::seed().rail_y,
        frame: match g.frame {
            railnoise::scenario::GridFrame::Train => Frame::Train,
            railnoise::scenario::GridFrame::Seed => Frame::Seed,
        },
        smagorinsky: l.smagorinsky,
        van_driest: g.van_driest,
        dt: l.dt,
        viscosity: s.air.kinematic_viscosity(),
        density: s.air.density,
    }
}

pub fn run(a: FlowArgs) -> CliResult {
    let (scenario, _) = super::load_scenario(a.scenario.as_deref())?;
    let case = case_of(&scenario);
    let g = &scenario.les.grid;
    let total = a
        .steps
        .unwrap_or(scenario.les.startup_steps as u64 + scenario.les.recorded_steps as u64);
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", a.out.display()))?;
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
    let mut vtr = VtrWriter::new(
        &a.out.join("snapshots"),
        "flow",
        (g.vtk_every / g.probe_every).max(1) as u64,
    )?;
    let opts = RunOptions {
        steps: total,
        snapshot_every: g.probe_every as u64,
        checkpoint_every: g.checkpoint_every as u64,
        checkpoint: Some(checkpoint.clone()),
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
    let resumed = result?;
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
    std::fs::write(a.out.join("flow.json"), &text)
        .map_err(|e| format!("{}: {e}", a.out.display()))?;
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
