//! `railnoise run --model fe --radiation 2.5d`: the FE chain with the 2.5D track and
//! axisymmetric wheel radiation (`railnoise::fe_chain::radiation`).

use std::path::Path;

use railnoise::fe_chain::radiation::{run_reduced as run, ReducedOptions};
use railnoise::fe_chain::{FeChainError, FeProgress, FeResults};
use railnoise::Scenario;

/// The reduced-radiation run with the FE structures' element sizes `wheel_h`, `rail_h`.
pub fn run_reduced(
    scenario: &Scenario,
    base: &Path,
    wheel_h: Option<f64>,
    rail_h: Option<f64>,
    progress: &dyn Fn(FeProgress<'_>),
) -> Result<FeResults, FeChainError> {
    let o = ReducedOptions {
        structure_h: (wheel_h, rail_h),
        ..Default::default()
    };
    run(scenario, base, &o, progress)
}

/// `--compare-3d`: the 3-D path on the same scenario into `<out>/3d/`, and the comparison
/// section appended to `<out>/report.md`.
pub fn compare_3d(
    scenario: &Scenario,
    base: &Path,
    out: &Path,
    reduced: &FeResults,
    o: &railnoise::fe_chain::FeOptions,
    progress: &dyn Fn(FeProgress<'_>),
) -> super::CliResult {
    let dir = out.join("3d");
    std::fs::create_dir_all(&dir)?;
    let r3 = railnoise::fe_chain::run_fe(scenario, base, Some(&dir), o, progress)?;
    railnoise::fe_chain::report::write_all(&dir, &r3, None, &scenario.title)?;
    let min_epw = 6.0;
    let rows = railnoise::fe_chain::radiation::compare_bands(reduced, &r3, min_epw);
    let section = railnoise::fe_chain::radiation::comparison_section(&rows, min_epw);
    let path = out.join("report.md");
    let mut text = std::fs::read_to_string(&path)?;
    text.push_str(&section);
    railnoise::fe_chain::write_atomic(&path, &text)?;
    Ok(())
}
