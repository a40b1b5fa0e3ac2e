//! `railnoise spectrum`: band SPLs of a sound pressure time series in a CSV file.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use railnoise_core::{BandFraction, BandSet};
use railnoise_post::{band_spl, PostError, Weighting, WelchConfig, Window};

use super::CliResult;

/// Default block when `--block` is not given (shortened to fit a short file).
const DEFAULT_BLOCK: usize = 8192;

#[derive(Args)]
#[command(
    after_help = "The CSV holds sound pressure in Pa, one sample per row, equally spaced; a \
                        header row is allowed and lines starting with # are skipped. Levels are \
                        dB re 20 µPa from a Welch PSD (bins weighted at their frequencies, then \
                        split into bands so energy is conserved); the overall level is the energy \
                        sum over the bands listed. In --json a band with no energy has level null."
)]
pub struct SpectrumArgs {
    /// CSV file of sound pressure samples, Pa.
    file: PathBuf,
    /// Sample rate, Hz.
    #[arg(long, allow_negative_numbers = true)]
    sample_rate: f64,
    /// Column to read: a header name, or a 1-based number (needed if the file has several columns).
    #[arg(long)]
    column: Option<String>,
    /// Frequency weighting: A, C or Z (none).
    #[arg(long, default_value = "Z", value_parser = parse_weighting)]
    weighting: Weighting,
    /// Band width: 1/3 octaves or octaves (IEC 61260-1, base 10).
    #[arg(long, value_enum, default_value_t = BandsArg::Third)]
    bands: BandsArg,
    /// Lowest nominal band centre, Hz.
    #[arg(long, default_value_t = 25.0, allow_negative_numbers = true)]
    from: f64,
    /// Highest nominal band centre, Hz [default: 20000, or the highest band below the Nyquist frequency].
    #[arg(long, allow_negative_numbers = true)]
    to: Option<f64>,
    /// Welch block length, samples (bin width = sample rate / block) [default: 8192, or the
    /// largest power of two that fits a shorter file].
    #[arg(long)]
    block: Option<usize>,
    /// Overlap of consecutive blocks, fraction in [0, 1).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    overlap: f64,
    /// Data window of each block.
    #[arg(long, value_enum, default_value_t = WindowArg::Hann)]
    window: WindowArg,
    /// JSON output: {"bands":[{"label","centre_hz","level_db"}],"overall_db","weighting",...}.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum BandsArg {
    /// 1/3-octave bands.
    Third,
    /// Octave bands.
    Octave,
}

#[derive(Clone, Copy, ValueEnum)]
enum WindowArg {
    /// Periodic Hann window.
    Hann,
    /// Rectangular window (no window).
    Rect,
}

fn parse_weighting(s: &str) -> Result<Weighting, String> {
    s.parse::<Weighting>().map_err(|e| e.to_string())
}

pub fn run(a: SpectrumArgs) -> CliResult {
    // Cheap checks first, so a bad option is reported before a large file is read.
    if !(a.sample_rate.is_finite() && a.sample_rate > 0.0) {
        return Err(PostError::InvalidSampleRate {
            value: a.sample_rate,
        }
        .into());
    }
    let fraction = match a.bands {
        BandsArg::Third => BandFraction::Third,
        BandsArg::Octave => BandFraction::Octave,
    };
    let bands = choose_bands(fraction, a.from, a.to, a.sample_rate)?;
    let (samples, column) = read_column(&a.file, a.column.as_deref())?;
    let block = match a.block {
        Some(b) => b,
        None => default_block(samples.len()),
    };
    let config = WelchConfig {
        block,
        overlap: a.overlap,
        window: match a.window {
            WindowArg::Hann => Window::Hann,
            WindowArg::Rect => Window::Rectangular,
        },
        remove_mean: true,
    };
    let r = band_spl(&samples, a.sample_rate, &config, &bands, a.weighting)?;
    let coarse: Vec<String> = bands
        .iter()
        .filter(|b| b.width_hz() < 2.0 * r.df_hz)
        .map(|b| b.label())
        .collect();
    if !coarse.is_empty() {
        tracing::warn!(
            "bands {} Hz are narrower than two bins (df = {:.3} Hz); their levels are coarse, use a longer --block",
            coarse.join(", "),
            r.df_hz
        );
    }

    if a.json {
        let rows: Vec<_> = bands
            .iter()
            .zip(&r.spectrum.levels_db)
            .map(|(b, l)| {
                serde_json::json!({
                    "label": b.label(),
                    "centre_hz": b.centre_hz,
                    "level_db": finite_or_null(*l),
                })
            })
            .collect();
        let value = serde_json::json!({
            "bands": rows,
            "overall_db": finite_or_null(r.overall_db),
            "weighting": a.weighting.label(),
            "fraction": fraction.name(),
            "file": a.file.display().to_string(),
            "column": column,
            "samples": samples.len(),
            "sample_rate_hz": a.sample_rate,
            "block": block,
            "overlap": a.overlap,
            "window": window_name(config.window),
            "segments": r.segments,
            "df_hz": r.df_hz,
        });
        // Write errors (a closed pipe) become an error message, not a panic.
        let mut out = std::io::stdout().lock();
        serde_json::to_writer_pretty(&mut out, &value)?;
        writeln!(out)?;
        Ok(())
    } else {
        let mut out = std::io::stdout().lock();
        writeln!(
            out,
            "# {}, column {column}: {} samples at {} Hz; Welch {}, block {block} (df {:.4} Hz), overlap {}, {} segments",
            a.file.display(),
            samples.len(),
            a.sample_rate,
            window_name(config.window),
            r.df_hz,
            a.overlap,
            r.segments
        )?;
        writeln!(
            out,
            "# {} bands, {}-weighted, dB re 20 µPa",
            fraction.name(),
            a.weighting
        )?;
        let unit = format!("L{}_dB", a.weighting);
        writeln!(out, "{:>8} {:>12} {:>10}", "nominal", "centre_hz", unit)?;
        for (b, l) in bands.iter().zip(&r.spectrum.levels_db) {
            writeln!(out, "{:>8} {:>12.4} {:>10.2}", b.label(), b.centre_hz, l)?;
        }
        writeln!(out, "{:>8} {:>12} {:>10.2}", "overall", "", r.overall_db)?;
        Ok(())
    }
}

fn finite_or_null(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::Value::Null
    }
}

fn window_name(w: Window) -> &'static str {
    w.name()
}

/// Largest power of two ≤ `samples`, at most [`DEFAULT_BLOCK`] (at least 2,
/// so that too short a file is reported by the Welch check).
fn default_block(samples: usize) -> usize {
    if samples >= DEFAULT_BLOCK {
        DEFAULT_BLOCK
    } else if samples < 2 {
        2
    } else {
        1 << (usize::BITS - 1 - samples.leading_zeros())
    }
}

/// The bands asked for; without `--to`, those up to 20 kHz that lie below the
/// Nyquist frequency.
fn choose_bands(
    fraction: BandFraction,
    from: f64,
    to: Option<f64>,
    sample_rate: f64,
) -> Result<BandSet, super::CliError> {
    if let Some(to) = to {
        return Ok(BandSet::from_range(fraction, from, to)?);
    }
    let all = BandSet::from_range(fraction, from, 20000f64.max(from))?;
    let nyquist = 0.5 * sample_rate;
    let fit = all.iter().take_while(|b| b.upper_hz <= nyquist).count();
    if fit == 0 {
        let b = all.get(0).expect("a band set is never empty");
        return Err(PostError::AboveNyquist {
            label: b.label(),
            upper_hz: b.upper_hz,
            nyquist_hz: nyquist,
            sample_rate_hz: sample_rate,
        }
        .into());
    }
    Ok(BandSet::from_indices(
        fraction,
        all.first_index(),
        all.first_index() + fit as i32 - 1,
    )?)
}

/// Read one numeric column (strictly: `railnoise_post::read_samples_csv`).
fn read_column(path: &Path, column: Option<&str>) -> Result<(Vec<f64>, String), super::CliError> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(railnoise_post::read_samples_csv(
        &bytes,
        &path.display().to_string(),
        column,
    )?)
}
