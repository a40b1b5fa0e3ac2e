//! Three uncorrelated sources on the seed's 1/3-octave bands: their energy sum, overall level
//! and shares, checked against the closed forms.
//!
//! A user has the sound power of the rail, the wheel and the slab in each band (dB re 1 pW).
//! Uncorrelated sources add by energy,
//!
//! ```text
//! L_total = 10·log10(10^{L_rail/10} + 10^{L_wheel/10} + 10^{L_slab/10})
//! ```
//!
//! and the overall level is the same energy sum over the bands. The rail and wheel levels
//! are chosen equal in every band, so the total is exactly 10·log10(2) ≈ 3.0103 dB above
//! either when the slab is negligible, and each share is 50 %. The program exits non-zero
//! when a level is off by more than 1e-9 dB or a share by more than 1e-9 %.
//!
//! `cargo run -p railnoise-core --example source_sum`

use std::process::ExitCode;

use railnoise_core::{BandSet, Quantity, Spectrum};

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
    let bands = BandSet::thirds(100.0, 5000.0)?;
    // a made-up but typical rail spectrum: rising 2 dB a band to 1 kHz, then falling
    let rail: Vec<f64> = (0..bands.len())
        .map(|i| 90.0 + 2.0 * (i.min(10) as f64) - 3.0 * (i.saturating_sub(10) as f64))
        .collect();
    let wheel = rail.clone();
    // the slab, 200 dB down: no energy within f64 rounding of the others
    let slab: Vec<f64> = rail.iter().map(|l| l - 200.0).collect();
    let rail = Spectrum::from_levels(bands.clone(), Quantity::SoundPower, rail)?;
    let wheel = Spectrum::from_levels(bands.clone(), Quantity::SoundPower, wheel)?;
    let slab = Spectrum::from_levels(bands.clone(), Quantity::SoundPower, slab)?;
    let parts = [&rail, &wheel, &slab];
    let total = Spectrum::energy_sum(&parts)?;
    let shares = Spectrum::shares_percent(&parts)?;

    let doubling = 10.0 * 2f64.log10();
    let mut worst_db: f64 = 0.0;
    println!("{:>6} {:>8} {:>8} {:>8}", "Hz", "rail", "total", "rail %");
    for (i, b) in bands.iter().enumerate() {
        let exact = rail.levels_db[i] + doubling;
        worst_db = worst_db.max((total.levels_db[i] - exact).abs());
        println!(
            "{:>6} {:>8.2} {:>8.2} {:>8.2}",
            b.label(),
            rail.levels_db[i],
            total.levels_db[i],
            shares[0][i]
        );
    }
    // the overall level by hand: energy sum over the bands of both sources
    let overall_exact = 10.0
        * (2.0
            * rail
                .levels_db
                .iter()
                .map(|l| 10f64.powf(l / 10.0))
                .sum::<f64>())
        .log10();
    worst_db = worst_db.max((total.overall_db() - overall_exact).abs());
    let worst_share = shares[..2]
        .iter()
        .flatten()
        .map(|s| (s - 50.0).abs())
        .fold(0.0, f64::max);
    println!(
        "overall {:.4} dB re 1 pW (closed form {overall_exact:.4}); worst level error {worst_db:.1e} dB, worst share error {worst_share:.1e} %",
        total.overall_db()
    );
    Ok(worst_db < 1e-9 && worst_share < 1e-9)
}
