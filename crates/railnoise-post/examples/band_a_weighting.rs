//! Band and A-weight a recorded sound pressure signal.
//!
//! The "recording" is two tones, 1 Pa rms at 1 kHz and 0.1 Pa rms at 250 Hz, sampled at
//! 25.6 kHz for 4 s. Welch (Hann, 8192-sample blocks, 50 % overlap), A-weighting bin by bin,
//! and energy-conserving 1/3-octave banding give the band levels; the expected values are
//! 94.0 dB(A) in the 1 kHz band (A(1 kHz) = 0 dB) and 74.0 − 8.68 = 65.32 dB(A) in the 250 Hz
//! band (IEC 61672-1's closed form gives A(250 Hz) = −8.68 dB; its Table 3 rounds it to
//! −8.6). The program exits non-zero when a band is off by more than 0.05 dB.
//!
//! `cargo run -p railnoise-post --example band_a_weighting`

use std::process::ExitCode;

use railnoise_core::BandSet;
use railnoise_post::{band_spl, Weighting, WelchConfig};

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<bool, Box<dyn std::error::Error>> {
    let fs = 25_600.0;
    let two_pi = 2.0 * std::f64::consts::PI;
    let samples: Vec<f64> = (0..(4.0 * fs) as usize)
        .map(|n| {
            let t = n as f64 / fs;
            2f64.sqrt() * ((two_pi * 1000.0 * t).sin() + 0.1 * (two_pi * 250.0 * t).sin())
        })
        .collect();
    let bands = BandSet::thirds(100.0, 5000.0)?;
    let out = band_spl(&samples, fs, &WelchConfig::hann(8192), &bands, Weighting::A)?;
    let mut ok = true;
    for (centre, expected) in [(1000.0, 94.0), (250.0, 65.32)] {
        let i = bands.position_of(centre).ok_or("band not in the set")?;
        let got = out.spectrum.levels_db[i];
        let pass = (got - expected).abs() <= 0.05;
        ok &= pass;
        println!(
            "{centre:>6} Hz band: {got:6.2} dB(A), expected {expected:5.2} {}",
            if pass { "ok" } else { "MISMATCH" }
        );
    }
    println!(
        "overall {:.2} dB(A) from {} Welch segments, bin width {:.2} Hz",
        out.overall_db, out.segments, out.df_hz
    );
    Ok(ok)
}
