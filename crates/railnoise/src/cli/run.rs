//! `railnoise run [SCENARIO.toml] [--out DIR]`: the main job.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use railnoise::pipeline::{run_rolling, write_reports, Writer};
use railnoise::scenario::ModelChoice;

use super::CliResult;

#[derive(Args)]
#[command(
    after_help = "Until the FE chain lands, this runs the analytic (TWINS-style) rolling-noise path: \
                  roughness, contact filter, wheel/track receptances, force, vibration, radiation, SPL at \
                  the scenario's receivers, the ISO 3095 pass-by, and the CNOSSOS-EU emission mode beside \
                  it. Each stage's CSV is written as soon as it is finished; then results.json, \
                  summary.json, the SVG plots and report.md."
)]
pub struct RunArgs {
    /// Scenario file (TOML); the built-in seed scenario when omitted.
    scenario: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out/run")]
    out: PathBuf,
    /// Print summary.json to stdout as well.
    #[arg(long)]
    json: bool,
    /// Rolling-noise chain: analytic (screening, milliseconds) or fe (the seed's FE chain,
    /// minutes); default: the scenario's `model` (analytic when absent).
    #[arg(long, value_enum)]
    model: Option<ModelChoice>,
    #[command(flatten)]
    fe: super::run_fe::FeArgs,
}

pub fn run(a: RunArgs) -> CliResult {
    let start = Instant::now();
    let (scenario, base) = super::load_scenario(a.scenario.as_deref())?;
    if a.model.unwrap_or(scenario.model) == ModelChoice::Fe {
        return super::run_fe::run(&scenario, &base, &a.out, a.json, &a.fe, start);
    }
    let mut writer = Writer::new(Some(&a.out))?;
    let results = run_rolling(&scenario, &base, &mut writer)?;
    write_reports(&results, &mut writer, start.elapsed().as_secs_f64())?;
    if a.json {
        let text = std::fs::read_to_string(a.out.join("summary.json"))?;
        println!("{text}");
    } else {
        println!(
            "{}: pass-by L_pAeq,Tp {:.1} dB(A) (TSI limit {:.1} dB(A)); wrote {} files to {} in {:.3} s",
            scenario.title,
            results.passby_dba,
            railnoise::pipeline::tsi_limit_dba(scenario.operation.speed_kmh),
            writer.files.len(),
            a.out.display(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
