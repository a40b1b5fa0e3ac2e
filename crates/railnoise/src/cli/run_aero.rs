//! `railnoise run --aero` (with `--model fe`): the aero stage (`railnoise::aero`) after the FE
//! rolling chain, in the same air domains, with a progress bar, resume from the artifact store
//! `OUT/store` (and the LES checkpoint in `OUT/aero/`), and its files, summary keys and report
//! section.

use std::path::Path;

use railnoise::aero::{
    combine, report, rolling_mean_squares, run_aero, AeroOptions, AeroProgress, FeDomains,
};
use railnoise::fe_chain::{FeOptions, FeResults};
use railnoise::Scenario;

use super::CliError;

/// Run the aero stage of `scenario` (bands and states into `out/store`, the LES checkpoint
/// into `out/aero`) and write its results beside the FE run's `fe`; returns the one-line
/// text summary.
pub fn run(
    scenario: &Scenario,
    out: &Path,
    o: &FeOptions,
    fe: &FeResults,
) -> Result<String, CliError> {
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} LES steps + bands  {elapsed} (time left {eta})  {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let progress = |p: AeroProgress<'_>| {
        if bar.length() != Some(p.total) {
            bar.set_length(p.total);
        }
        bar.set_position(p.done);
        bar.set_message(p.message.to_string());
    };
    let mut domains = FeDomains::new(scenario, o, Some(out))?;
    let a = run_aero(
        scenario,
        &mut domains,
        Some(out),
        &AeroOptions::from_env(),
        &progress,
    )?;
    bar.finish_and_clear();
    let receivers: Vec<(String, railnoise_core::Receiver)> = scenario.named_receivers();
    let rolling = rolling_mean_squares(fe, receivers.len());
    let rec = combine(&fe.bands_hz, &receivers, &rolling, &a);
    report::write_all(out, &a, &fe.bands_hz, &rec)?;
    let cmp = report::seed_comparison(&fe.bands_hz, &rec);
    Ok(format!(
        "aero: {} LES steps ({} run, {:.2e} cell-steps/s), cut-off {:.0} Hz, bins every {:.1} Hz; \
         aero share on V1–V9 {:.1}–{:.1} % (seed 13–21 %); V1–V9 aero maximum {:.1} dB(A) at {} m \
         (seed 109.74); {} bands computed in {:.1} s",
        a.les_steps,
        a.les_steps_run,
        a.cell_steps_per_s,
        a.cutoff_hz,
        a.bin_spacing_hz,
        100.0 * cmp.aero_share_range[0],
        100.0 * cmp.aero_share_range[1],
        cmp.vline_max_dba.0,
        cmp.vline_max_dba.1,
        a.computed_bands,
        a.elapsed_s
    ))
}
