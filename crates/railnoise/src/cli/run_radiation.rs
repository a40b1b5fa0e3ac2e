//! `railnoise run --model fe --radiation 2.5d`: the FE chain with the 2.5D track and
//! axisymmetric wheel radiation (`railnoise::fe_chain::radiation`).

use std::path::Path;

use railnoise::fe_chain::radiation::{run_reduced as run, ReducedOptions};
use railnoise::fe_chain::{FeChainError, FeProgress, FeResults};
use railnoise::Scenario;

/// The reduced-radiation run with options `o` into `out` (its bands in `out/store`, stage
/// `reduced_band`: a rerun resumes).
pub fn run_reduced(
    scenario: &Scenario,
    base: &Path,
    out: &Path,
    o: &ReducedOptions,
    progress: &dyn Fn(FeProgress<'_>),
) -> Result<FeResults, FeChainError> {
    run(scenario, base, Some(out), o, progress)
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
    let min_epw = 6.0;
    // the 3-D path only up to the last band its mesh resolves (the planned levels' edge
    // size; the comparison then keeps the bands the run measured at ≥ 6 P2/λ)
    let planned = railnoise::fe_chain::planned_elements_per_wavelength(scenario, o)?;
    let Some(&(last, _)) = planned.iter().rev().find(|(_, e)| *e >= min_epw * 0.95) else {
        return Err(format!(
            "--compare-3d: no band of {}–{} Hz where the 3-D air mesh has {min_epw} P2              elements per wavelength (raise --max-dofs)",
            scenario.bands.from_hz, scenario.bands.to_hz
        )
        .into());
    };
    let mut s3 = scenario.clone();
    s3.bands.to_hz = last;
    let r3 = railnoise::fe_chain::run_fe(&s3, base, Some(&dir), o, progress)?;
    railnoise::fe_chain::report::write_all(&dir, &r3, None, &s3.title)?;
    let rows = railnoise::fe_chain::radiation::compare_bands(reduced, &r3, min_epw);
    let section = railnoise::fe_chain::radiation::comparison_section(&rows, min_epw);
    let path = out.join("report.md");
    let mut text = std::fs::read_to_string(&path)?;
    text.push_str(&section);
    railnoise::fe_chain::write_atomic(&path, &text)?;
    // summary.json: the same rows, dB (reduced − 3-D)
    let path = out.join("summary.json");
    let mut sum: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path)?)?;
    let rows: Vec<serde_json::Value> = rows
        .iter()
        .map(|(b, d)| {
            serde_json::json!({
                "band_hz": b,
                "rail_db": d[0],
                "wheel_db": d[1],
                "slab_db": d[2],
                "total_db": d[3],
            })
        })
        .collect();
    if let Some(m) = sum.as_object_mut() {
        m.insert(
            "compare_3d".into(),
            serde_json::json!({ "min_elements_per_wavelength": min_epw, "bands": rows }),
        );
    }
    railnoise::fe_chain::write_atomic(&path, &serde_json::to_string_pretty(&sum)?)?;
    Ok(())
}
