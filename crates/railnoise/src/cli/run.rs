//! `railnoise run [SCENARIO.toml] [--out DIR] [--dry-run]`: the main job.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use railnoise::pipeline::{write_reports, write_tables, Writer};
use railnoise::scenario::ModelChoice;
use railnoise::stages::{plan, run_stages, StageStatus};
use railnoise::store::ArtifactStore;
use serde::Serialize;

use super::CliResult;

#[derive(Args)]
#[command(
    after_help = "Until the FE chain lands, this runs the analytic (TWINS-style) rolling-noise path: \
                  roughness, contact filter, wheel/track receptances, force, vibration, radiation, SPL at \
                  the scenario's receivers, the ISO 3095 pass-by, and the CNOSSOS-EU emission mode beside \
                  it.\n\nEach stage's result is kept in OUT/store, keyed by every input it reads: a rerun \
                  reads what is up to date and recomputes what a changed scenario field invalidates \
                  (--dry-run lists which). Then the CSV tables, results.json, summary.json, the SVG \
                  plots and report.md are written."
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
    /// milliseconds) or fe (the seed's FE chain, minutes; options below).
    #[arg(long, value_enum)]
    model: Option<ModelChoice>,
    /// Also compute the aerodynamic noise (LES → Lighthill sources in the FE air, summed with
    /// the rolling noise by energy; sets the scenario's `aero.enabled`; needs --model fe).
    #[arg(long)]
    aero: bool,
    #[command(flatten)]
    fe: super::run_fe::FeArgs,
}

#[derive(Serialize)]
struct DryRun {
    stages: Vec<StageStatus>,
}

pub fn run(a: RunArgs) -> CliResult {
    let start = Instant::now();
    let (mut scenario, base) = super::load_scenario(a.scenario.as_deref())?;
    if let Some(m) = a.model {
        scenario.model = m;
    }
    if a.aero {
        scenario.aero.enabled = true;
    }
    if scenario.aero.enabled && scenario.model != ModelChoice::Fe {
        return Err(railnoise::aero::AeroError::NeedsFeModel.into());
    }
    if scenario.model == ModelChoice::Fe && !a.dry_run {
        return super::run_fe::run(&scenario, &base, &a.out, a.json, &a.fe, start);
    }
    let store_dir = a.out.join("store");
    if a.dry_run {
        // Read-only: open the store only if it exists (and then take its lock, so the listing
        // is not raced by a running writer).
        let store = if store_dir.is_dir() {
            Some(ArtifactStore::open(&store_dir)?)
        } else {
            None
        };
        let stages = plan(&scenario, &base, store.as_ref())?;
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
