//! `railnoise bands`.

use clap::Args;
use railnoise_core::{BandFraction, BandSet};

use super::CliResult;

#[derive(Args)]
pub struct BandsArgs {
    /// Lowest nominal centre frequency, Hz.
    #[arg(long, default_value_t = 100.0)]
    from: f64,
    /// Highest nominal centre frequency, Hz.
    #[arg(long, default_value_t = 5000.0)]
    to: f64,
    /// Octave bands instead of 1/3 octaves.
    #[arg(long)]
    octave: bool,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn run(a: BandsArgs) -> CliResult {
    let fraction = if a.octave {
        BandFraction::Octave
    } else {
        BandFraction::Third
    };
    let set = BandSet::from_range(fraction, a.from, a.to)?;
    if a.json {
        let bands: Vec<_> = set
            .iter()
            .map(|b| {
                serde_json::json!({
                    "label": b.label(),
                    "nominal_hz": b.nominal_hz,
                    "centre_hz": b.centre_hz,
                    "lower_hz": b.lower_hz,
                    "upper_hz": b.upper_hz,
                })
            })
            .collect();
        super::print_json(&serde_json::json!({ "fraction": fraction.name(), "bands": bands }))
    } else {
        let mut text = format!(
            "{:>8} {:>12} {:>12} {:>12}\n",
            "nominal", "centre_hz", "lower_hz", "upper_hz"
        );
        for b in set.iter() {
            text += &format!(
                "{:>8} {:>12.4} {:>12.4} {:>12.4}\n",
                b.label(),
                b.centre_hz,
                b.lower_hz,
                b.upper_hz
            );
        }
        super::print_text(&text)
    }
}
