//! `railnoise run [SCENARIO.toml] [--out DIR] [--dry-run] [--shard I/N|auto]`: the main job.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use railnoise::fe_chain::plan_fe;
use railnoise::pipeline::{write_reports, write_tables, Writer};
use railnoise::scenario::ModelChoice;
use railnoise::shard::{Shard, ShardSpec};
use railnoise::stages::{plan, run_stages, StageStatus};
use railnoise::store::ArtifactStore;
use railnoise::Scenario;
use serde::Serialize;

use super::CliResult;

#[derive(Args)]
#[command(
    after_help = "Without a scenario file and without --model this runs the seed's full chain \
                  (3.5 min on 2 cores): the FE rolling chain with the 2.5D track and \
                  axisymmetric wheel radiation to 5 kHz, and the aerodynamic noise (LES at the \
                  train speed → Lighthill sources, in the 3-D FE air where it resolves a band, \
                  else by the image integral), summed by energy at the receivers. --model \
                  analytic runs the millisecond analytic (TWINS-style) rolling-noise path \
                  (roughness, contact filter, wheel/track receptances, force, vibration, \
                  radiation, SPL at the scenario's receivers, the ISO 3095 pass-by, and the \
                  CNOSSOS-EU emission model beside it); so does a scenario file without `model`. \
                  --model fe runs the FE chain as the scenario says (the built-in one: the 3-D \
                  air; --radiation 2.5d for the 2.5D track and axisymmetric wheel to 5 kHz) and \
                  --aero adds the LES and Lighthill source.\n\n\
                  Each stage's result is kept in OUT/store, keyed by every input it reads: a rerun \
                  reads what is up to date and recomputes what a changed scenario field invalidates \
                  (--dry-run lists which). Then the CSV tables, results.json, summary.json, the SVG \
                  plots and report.md are written.\n\n\
                  On a cluster: --shard I/N (0-based, 0 ≤ I < N) computes only shard I's share of \
                  the bands into OUT/store and writes no tables; the shards may run at the same time \
                  on the same OUT (a shared lock). A later plain `railnoise run` on the same OUT \
                  computes whatever is missing and writes the tables. The FE bands are dealt out by \
                  their expected cost (N_dofs² of each band's mesh level, greedy longest-first), not \
                  by count; the analytic stages take milliseconds and all go to shard 0. \
                  --shard auto reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT (and \
                  SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_STEP) inside a Slurm array job; without \
                  --shard the Slurm variables are ignored. `railnoise slurm` writes the sbatch \
                  scripts."
)]
pub struct RunArgs {
    /// Scenario file (TOML); the built-in seed scenario when omitted.
    scenario: Option<PathBuf>,
    /// Output folder (its `store/` keeps the stages' artifacts).
    #[arg(long, default_value = "out/run")]
    out: PathBuf,
    /// Print summary.json to stdout as well (with --dry-run: the stage list).
    #[arg(long)]
    json: bool,
    /// List the stages, their keys and whether each is cached; compute nothing.
    #[arg(long)]
    dry_run: bool,
    /// The rolling-noise chain (overrides the scenario's `model`): analytic (screening,
    /// milliseconds) or fe (the seed's FE chain, minutes; options below). Without it and
    /// without a scenario file: the seed's full chain (FE rolling by 2.5D + aero).
    #[arg(long, value_enum)]
    model: Option<ModelChoice>,
    /// Compute only shard I of N (0-based: 0/3, 1/3, 2/3) into OUT/store and write no tables,
    /// or `auto`: the Slurm array task's shard (see below).
    #[arg(long, value_name = "I/N|auto")]
    shard: Option<String>,
    /// Also compute the aerodynamic noise (LES → Lighthill sources in the FE air, summed with
    /// the rolling noise by energy; sets the scenario's `aero.enabled`; needs --model fe).
    #[arg(long)]
    aero: bool,
    #[command(flatten)]
    fe: super::run_fe::FeArgs,
}

/// One line of the FE chain's dry run: a rolling band (`R`: the 3-D or the reduced path's)
/// or an aero band (both `{"name","key","cached","band_hz",...}`).
#[derive(Serialize)]
#[serde(untagged)]
enum FeDryRunBand<R> {
    Rolling(R),
    Aero(railnoise::aero::AeroBandStatus),
}

/// The aero bands of a dry run (none when aero is off or for a shard: `--shard` runs the
/// rolling bands only).
fn plan_aero_bands(
    scenario: &Scenario,
    a: &RunArgs,
    shard: Option<Shard>,
) -> Result<Vec<railnoise::aero::AeroBandStatus>, super::CliError> {
    if !scenario.aero.enabled || shard.is_some() {
        return Ok(Vec::new());
    }
    let domains = railnoise::aero::FeDomains::new(scenario, &a.fe.options(), Some(&a.out))?;
    let store = listing_store(&a.out.join("store"))?;
    Ok(railnoise::aero::plan_aero(
        scenario,
        &domains,
        store.as_ref(),
    )?)
}

/// A dry run's view of the store `dir`: opened only if it exists, with a shared lock (so the
/// listing is not raced by a merge, and shards may be writing beside it); `None` otherwise.
fn listing_store(dir: &std::path::Path) -> Result<Option<ArtifactStore>, super::CliError> {
    Ok(if dir.is_dir() {
        Some(ArtifactStore::open_shared(dir)?)
    } else {
        None
    })
}

/// A dry run's JSON of the FE chain: its rolling bands (3-D or reduced), then the aero bands.
fn print_fe_plan<R: Serialize>(
    bands: Vec<R>,
    aero: Vec<railnoise::aero::AeroBandStatus>,
) -> CliResult {
    let stages = bands
        .into_iter()
        .map(FeDryRunBand::Rolling)
        .chain(aero.into_iter().map(FeDryRunBand::Aero))
        .collect();
    super::print_json(&DryRun::<FeDryRunBand<R>> { stages })
}

/// The dry run's aero lines.
fn aero_lines(aero: &[railnoise::aero::AeroBandStatus], text: &mut String) {
    for b in aero {
        text.push_str(&format!(
            "{:<14} {:>7} Hz  {}  {}\n",
            b.name,
            b.band_hz,
            b.key.get(..12).unwrap_or(&b.key),
            if b.cached { "cached" } else { "to compute" }
        ));
    }
}

#[derive(Serialize)]
struct DryRun<T> {
    stages: Vec<T>,
}

/// What an analytic shard did.
#[derive(Serialize)]
struct AnalyticShard {
    shard: String,
    stages: Vec<StageStatus>,
    elapsed_s: f64,
}

/// The shard `--shard` names (Slurm's for `auto`), or `None`.
fn shard_of(a: &RunArgs) -> Result<Option<Shard>, railnoise::shard::ShardError> {
    a.shard
        .as_deref()
        .map(|text| {
            text.parse::<ShardSpec>()?
                .resolve(|k| std::env::var(k).ok())
        })
        .transpose()
}

pub fn run(a: RunArgs) -> CliResult {
    #[cfg(feature = "mpi")]
    {
        mpi_ranks::run(a)
    }
    #[cfg(not(feature = "mpi"))]
    {
        let shard = shard_of(&a)?;
        run_as(&a, shard, false)
    }
}

/// The run as shard `shard` (the whole run for `None`); `quiet`: print nothing (an MPI rank's
/// shard). A whole run ends with `report.html` rendered from the `report.md` it wrote.
fn run_as(a: &RunArgs, shard: Option<Shard>, quiet: bool) -> CliResult {
    run_stages_as(a, shard, quiet)?;
    if shard.is_none() && !a.dry_run {
        railnoise::report_html::write(&a.out)?;
    }
    Ok(())
}

fn run_stages_as(a: &RunArgs, shard: Option<Shard>, quiet: bool) -> CliResult {
    let start = Instant::now();
    let (mut scenario, base) = super::load_scenario(a.scenario.as_deref())?;
    if a.scenario.is_none() && a.model.is_none() {
        // the README's first command: the seed's full chain (--model analytic screens)
        scenario = scenario.with_full_chain();
    }
    if let Some(m) = a.model {
        scenario.model = m;
    }
    if a.aero {
        scenario.aero.enabled = true;
    }
    if scenario.aero.enabled && scenario.model != ModelChoice::Fe {
        return Err(railnoise::aero::AeroError::NeedsFeModel.into());
    }
    let fe = scenario.model == ModelChoice::Fe;
    if fe && a.dry_run {
        if a.fe.radiation(&scenario) == railnoise::scenario::RadiationChoice::TwoPointFiveD {
            return dry_run_reduced(&scenario, &base, a);
        }
        return dry_run_fe(&scenario, &base, a, shard);
    }
    if fe {
        return match shard {
            Some(_) if scenario.aero.enabled => Err(
                "--shard computes the rolling-noise bands only: run the aero stage (--aero, \
                 [aero] enabled) without --shard"
                    .into(),
            ),
            Some(sh) => {
                super::run_fe::run_shard(&scenario, &base, &a.out, a.json, &a.fe, sh, quiet)
            }
            None => super::run_fe::run(&scenario, &base, &a.out, a.json, &a.fe, start),
        };
    }
    let store_dir = a.out.join("store");
    if a.dry_run {
        let store = listing_store(&store_dir)?;
        let mut stages = plan(&scenario, &base, store.as_ref())?;
        if shard.is_some_and(|sh| sh.index() != 0) {
            stages.clear(); // the analytic stages are shard 0's
        }
        if a.json {
            return super::print_json(&DryRun { stages });
        }
        let mut text = String::new();
        for s in &stages {
            text.push_str(&format!(
                "{:<20} {}  {}\n",
                s.name,
                s.key.get(..12).unwrap_or(&s.key),
                if s.cached { "cached" } else { "to compute" }
            ));
        }
        return super::print_text(&text);
    }
    if let Some(sh) = shard {
        return analytic_shard(&scenario, &base, &store_dir, a.json, sh, start, quiet);
    }
    let store = ArtifactStore::open(&store_dir)?;
    let (results, log) = run_stages(&scenario, &base, Some(&store))?;
    let mut writer = Writer::new(Some(&a.out))?;
    write_tables(&results, &scenario.bands.band_set()?, &mut writer)?;
    write_reports(&results, &mut writer, start.elapsed().as_secs_f64())?;
    if a.json {
        let text = std::fs::read_to_string(a.out.join("summary.json"))?;
        println!("{text}");
    } else {
        let cached = log.iter().filter(|s| s.cached).count();
        println!(
            "{}: pass-by L_pAeq,Tp {:.1} dB(A) (TSI limit {:.1} dB(A)); {} of {} stages cached; \
             wrote {} files to {} in {:.3} s",
            scenario.title,
            results.passby_dba,
            railnoise::pipeline::tsi_limit_dba(scenario.operation.speed_kmh),
            cached,
            log.len(),
            writer.files.len(),
            a.out.display(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// An analytic shard: shard 0 computes every stage into the store (milliseconds), the other
/// shards have nothing to do; no tables either way.
fn analytic_shard(
    scenario: &Scenario,
    base: &std::path::Path,
    store_dir: &std::path::Path,
    json: bool,
    sh: Shard,
    start: Instant,
    quiet: bool,
) -> CliResult {
    let stages = if sh.index() == 0 {
        let store = ArtifactStore::open_shared(store_dir)?;
        run_stages(scenario, base, Some(&store))?.1
    } else {
        Vec::new()
    };
    if quiet {
        tracing::info!("shard {sh}: {} analytic stages", stages.len());
        return Ok(());
    }
    if json {
        return super::print_json(&AnalyticShard {
            shard: sh.to_string(),
            stages,
            elapsed_s: start.elapsed().as_secs_f64(),
        });
    }
    let cached = stages.iter().filter(|s| s.cached).count();
    super::print_text(&format!(
        "shard {sh}: {} analytic stages ({} computed, {} cached; the analytic stages are all shard \
         0's); no tables written: run `railnoise run` without --shard on the same --out to \
         assemble\n",
        stages.len(),
        stages.len() - cached,
        cached
    ))
}

/// `--dry-run` of `--radiation 2.5d`: one line per band, the 2-D problems' sizes, the key
/// and whether OUT/store holds it.
fn dry_run_reduced(scenario: &Scenario, base: &std::path::Path, a: &RunArgs) -> CliResult {
    // the keys as the run computes them (with `--track` applied)
    let mut owned = None;
    let scenario = super::run_fe::with_track(scenario, &a.fe, &mut owned)?;
    let bands = railnoise::fe_chain::radiation::plan_reduced(
        scenario,
        base,
        Some(&a.out),
        &a.fe.reduced_options(),
    )?;
    let aero = plan_aero_bands(scenario, a, None)?;
    if a.json {
        return print_fe_plan(bands, aero);
    }
    let mut text = String::new();
    if bands.iter().any(|b| b.kappa_is_bound) {
        text.push_str(&format!(
            "periodic track: the κ counts are an upper bound, planned for the span window at \
             its cap (±{} spans, {:.1} m); each band's solve grows its window to the \
             tolerance, usually to fewer spans\n",
            a.fe.reduced_options().window.max_spans,
            2.0 * bands.first().map_or(0.0, |b| b.source_half_length_m)
        ));
    }
    for b in &bands {
        text.push_str(&format!(
            "{:<14} {:>7} Hz  track ~{:>6} DOFs × {:>4} κ ({} in the quadrature)  wheel {:>6} nodes  {:.1} P2/λ  {}  {}\n",
            b.name,
            b.band_hz,
            b.track_dofs,
            b.n_kappa,
            b.n_kappa_quadrature,
            b.wheel_nodes,
            b.elements_per_wavelength,
            b.key.get(..12).unwrap_or(&b.key),
            if b.cached { "cached" } else { "to compute" }
        ));
    }
    aero_lines(&aero, &mut text);
    super::print_text(&text)
}

/// `--dry-run` of the FE chain: one line per band (of the shard's, with `--shard`).
fn dry_run_fe(
    scenario: &Scenario,
    base: &std::path::Path,
    a: &RunArgs,
    shard: Option<Shard>,
) -> CliResult {
    // the keys as the run computes them (with `--track` and `--coupling` applied)
    let mut owned = None;
    let scenario = super::run_fe::with_track(scenario, &a.fe, &mut owned)?;
    let mut bands = plan_fe(
        scenario,
        base,
        Some(&a.out),
        &a.fe.options(),
        shard.map_or(1, Shard::count),
    )?;
    if let Some(sh) = shard {
        bands.retain(|b| b.shard == sh.index());
    }
    let aero = plan_aero_bands(scenario, a, shard)?;
    if a.json {
        return print_fe_plan(bands, aero);
    }
    let mut text = String::new();
    for b in &bands {
        text.push_str(&format!(
            "{:<14} {:>7} Hz  level {}  ~{:>9} DOFs  cost {:>8.1}  {}  {}\n",
            b.name,
            b.band_hz,
            b.level,
            b.dofs,
            b.relative_cost,
            b.key.get(..12).unwrap_or(&b.key),
            if b.cached { "cached" } else { "to compute" }
        ));
    }
    aero_lines(&aero, &mut text);
    super::print_text(&text)
}

/// `mpirun -np N railnoise run`: rank r computes shard r/N of the bands into the store, then
/// (after every rank has finished: an all-reduce of the ranks' failures, which is also the
/// barrier) rank 0 assembles and writes the results like a plain run. Outside an MPI launcher
/// (none of [`mpi_ranks::LAUNCHED`] set), on one rank, with `--shard` or `--dry-run`, it is
/// the plain command.
#[cfg(feature = "mpi")]
mod mpi_ranks {
    use mpi::collective::SystemOperation;
    use mpi::traits::{Communicator, CommunicatorCollectives};

    use super::*;

    /// Variables the MPI launchers set (Open MPI's mpirun, PMI/PMIx: MPICH's hydra, srun).
    const LAUNCHED: [&str; 4] = [
        "OMPI_COMM_WORLD_SIZE",
        "PMI_SIZE",
        "PMIX_RANK",
        "MPI_LOCALNRANKS",
    ];

    pub(super) fn run(a: RunArgs) -> CliResult {
        let shard = shard_of(&a)?;
        // MPI only under an MPI launcher: a plain run of an `mpi` build does not start MPI
        if !LAUNCHED.iter().any(|v| std::env::var_os(v).is_some()) {
            return run_as(&a, shard, false);
        }
        let Some(universe) = mpi::initialize() else {
            return run_as(&a, shard, false);
        };
        let world = universe.world();
        let (rank, size) = (world.rank(), world.size());
        if size <= 1 || shard.is_some() || a.dry_run {
            return if rank == 0 {
                run_as(&a, shard, false)
            } else {
                Ok(())
            };
        }
        let mine = usize::try_from(rank)
            .ok()
            .zip(usize::try_from(size).ok())
            .and_then(|(r, n)| Shard::new(r, n))
            .ok_or_else(|| format!("MPI rank {rank} of {size}: not a shard"))?;
        let done = run_as(&a, Some(mine), true);
        let failed = i32::from(done.is_err());
        let mut any = 0i32;
        world.all_reduce_into(&failed, &mut any, SystemOperation::max());
        done?;
        if any != 0 {
            return Err(format!(
                "MPI rank {rank}: another rank failed, so nothing was assembled; run again \
                 (the bands already stored are kept)"
            )
            .into());
        }
        if rank == 0 {
            run_as(&a, None, false)
        } else {
            Ok(())
        }
    }
}
