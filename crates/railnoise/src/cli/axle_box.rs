//! `railnoise axle-box`: the seed's axle-box vibration validation case (225 km/h).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use railnoise::axle_box::{
    axle_box_vibration, AxleBoxModel, AxleBoxOptions, SEED_MEASURED_DB, SEED_PEAK_HZ,
    SEED_SIMULATED_DB,
};
use railnoise::plots::{spectra_svg, Curve};
use railnoise_rolling::TrackIrregularity;

use super::CliResult;

/// Which receptances drive the axle box.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Model {
    /// Analytic track of the scenario and the rigid unsprung mass (milliseconds).
    Analytic,
    /// FE wheel and FE slab track (minutes).
    Fe,
}

/// Long-wave track irregularity added to the acoustic roughness.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Irregularity {
    /// German low-disturbance track spectrum (the validation default).
    GermanLowDisturbance,
    /// German high-disturbance track spectrum.
    GermanHighDisturbance,
    /// None: the scenario's acoustic roughness only (the sensitivity case).
    None,
}

impl Irregularity {
    fn spectrum(self) -> Option<TrackIrregularity> {
        match self {
            Irregularity::GermanLowDisturbance => Some(TrackIrregularity::GermanLowDisturbance),
            Irregularity::GermanHighDisturbance => Some(TrackIrregularity::GermanHighDisturbance),
            Irregularity::None => None,
        }
    }
}

#[derive(Args)]
#[command(
    after_help = "Roughness (contact filter included) drives p = R/(a_w + a_r + a_c); the axle box \
                  follows the axle: A = −ω² H_axle p. Levels are dB re 1e-6 m/s², the overall level \
                  is the energy sum over the bands (also given from 100 Hz up). By default the German \
                  low-disturbance track spectrum (S = A_v Ω_c²/((Ω² + Ω_r²)(Ω² + Ω_c²)), one-sided) is \
                  added to the acoustic roughness on the wavelength bands 5 m … 0.316 m: the acoustic \
                  tables are a smooth rail at the 0.6–3 m wavelengths that drive the P2 resonance. The seed (§2.3, CR400BF at 225 km/h) measured \
                  152.7 dB and simulated 149.8 dB, with the main peak at 40 Hz."
)]
pub struct AxleBoxArgs {
    /// Scenario file (TOML); the built-in seed scenario when omitted.
    scenario: Option<PathBuf>,
    /// Train speed, km/h.
    #[arg(long, default_value_t = 225.0)]
    speed: f64,
    /// Receptance model.
    #[arg(long, value_enum, default_value_t = Model::Analytic)]
    model: Model,
    /// Lowest band's nominal centre, Hz.
    #[arg(long, default_value_t = 20.0)]
    from: f64,
    /// Highest band's nominal centre, Hz.
    #[arg(long, default_value_t = 5000.0)]
    to: f64,
    /// Long-wave track irregularity added to the acoustic roughness (5 m … 0.316 m).
    #[arg(long, value_enum, default_value_t = Irregularity::GermanLowDisturbance)]
    irregularity: Irregularity,
    /// FE frequencies per 1/3-octave band.
    #[arg(long = "per-band", default_value_t = 3)]
    per_band: usize,
    /// FE wheel element size, m.
    #[arg(long = "wheel-h")]
    wheel_h: Option<f64>,
    /// FE rail element size along x, m.
    #[arg(long = "rail-h")]
    rail_h: Option<f64>,
    /// Write axle_box.csv, axle_box.json and axle_box.svg here (and, for the FE model, each
    /// finished frequency of the wheel and track sweeps, which a rerun resumes from).
    #[arg(long)]
    out: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn run(a: AxleBoxArgs) -> CliResult {
    let (scenario, base) = super::load_scenario(a.scenario.as_deref())?;
    let model = match a.model {
        Model::Analytic => AxleBoxModel::Analytic,
        Model::Fe => AxleBoxModel::FiniteElement {
            wheel_h: a.wheel_h,
            rail_h: a.rail_h,
            per_band: a.per_band,
        },
    };
    let opts = AxleBoxOptions {
        speed_kmh: a.speed,
        from_hz: a.from,
        to_hz: a.to,
        model,
        irregularity: a.irregularity.spectrum(),
        store_dir: a.out.clone(),
    };
    let bar = indicatif::ProgressBar::hidden();
    if a.model == Model::Fe {
        bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} FE frequencies {elapsed} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
    }
    let r = axle_box_vibration(&scenario, &base, &opts, |k, n| {
        bar.set_length(n as u64);
        bar.set_position(k as u64);
    })?;
    bar.finish_and_clear();
    let report = serde_json::json!({
        "result": r,
        "seed": {
            "measured_db": SEED_MEASURED_DB,
            "simulated_db": SEED_SIMULATED_DB,
            "peak_hz": SEED_PEAK_HZ,
        },
        "error_vs_measured_db": r.overall_db - SEED_MEASURED_DB,
        "error_vs_simulated_db": r.overall_db - SEED_SIMULATED_DB,
    });
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir)?;
        let mut csv = String::from(
            "band_hz,roughness_db,roughness_held,force_db_re_1n,acceleration_db_re_1e-6\n",
        );
        for b in &r.bands {
            csv += &format!(
                "{},{:.3},{},{:.3},{:.3}\n",
                b.nominal_hz, b.roughness_db, b.roughness_held, b.force_db, b.acceleration_db
            );
        }
        std::fs::write(dir.join("axle_box.csv"), csv)?;
        std::fs::write(
            dir.join("axle_box.json"),
            serde_json::to_string_pretty(&report)?,
        )?;
        let hz: Vec<f64> = r.bands.iter().map(|b| b.nominal_hz).collect();
        let acc: Vec<f64> = r.bands.iter().map(|b| b.acceleration_db).collect();
        spectra_svg(
            &dir.join("axle_box.svg"),
            &format!("Axle-box acceleration, {} km/h ({})", r.speed_kmh, r.model),
            "dB re 1e-6 m/s²",
            &hz,
            &[Curve {
                name: "axle box",
                levels: &acc,
            }],
        )?;
    }
    if a.json {
        return super::print_json(&report);
    }
    let mut text = format!(
        "{:>8} {:>12} {:>10} {:>14}\n",
        "band_hz", "roughness_db", "force_db", "accel_db"
    );
    for b in &r.bands {
        text += &format!(
            "{:>8} {:>12.1} {:>10.1} {:>14.1}\n",
            b.nominal_hz, b.roughness_db, b.force_db, b.acceleration_db
        );
    }
    text += &format!(
        "overall {:.1} dB re 1e-6 m/s² (seed: {SEED_MEASURED_DB} measured, {SEED_SIMULATED_DB} simulated), \
         {:.1} dB from 100 Hz; irregularity {}; peak {} Hz, below 200 Hz {} Hz (seed: {SEED_PEAK_HZ} Hz)\n",
        r.overall_db, r.overall_from_100hz_db, r.irregularity, r.peak_hz, r.low_frequency_peak_hz
    );
    super::print_text(&text)
}
