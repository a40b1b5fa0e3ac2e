//! The rolling noise of a user's track, from a roughness CSV.
//!
//! A rail on a continuous resilient pad over a slab on an elastic layer (Euler–Bernoulli
//! beam, two-layer support), the illustrative 920 mm
//! wheel, and a combined wheel + rail roughness read from a CSV `wavelength_m,level_db`
//! (give your own file as the argument; without one the program writes a typical spectrum to
//! the temporary folder and reads that). At 300 km/h the roughness is converted to
//! 1/3-octave frequency bands by f = v/λ, and the band transfers give the sound power of
//! rail, wheel and slab per band, L_W = L_R + 10·lg(W/R² · (1 µm)²/1 pW).
//!
//! Checks, each against a closed form (the program exits non-zero on a mismatch):
//! * the rail receptance at every band centre is the Euler–Bernoulli point receptance
//!   `a_r = −i(1 − i)/(4EI*k³)`, `k⁴ = (mω² − s)/EI*`, `EI* = EI(1 + iη)`, with the two-layer
//!   support `s = s_p(s_f − m_sω²)/(s_p + s_f − m_sω²)`, `s_p = k_p(1 + iη_p) + iωc_p`,
//!   `s_f = k_f(1 + iη_f)` (relative error < 1e-9);
//! * the wheel, a point source over rigid ground, gives p² = ρcW/(2πr²) at a receiver 30 m
//!   from it (relative error < 1e-9).
//!
//! `cargo run -p railnoise-rolling --example track_rolling_noise [-- ROUGHNESS.csv]`

use std::process::ExitCode;

use railnoise_core::{c64, Air, BandSet, Receiver};
use railnoise_rolling::model::FINE_FREQUENCIES_PER_BAND;
use railnoise_rolling::roughness::to_frequency_bands;
use railnoise_rolling::{
    BandConversion, BeamTheory, ContinuousTrack, Elastic, ModalWheel, RailBeam, RollingModel,
    SourceGeometry, Support, TableRoughness,
};

/// A typical combined roughness, dB re 1 µm, on 1/3-octave wavelength bands.
const EXAMPLE_CSV: &str = "wavelength_m,level_db
0.25,8
0.2,7
0.16,6
0.125,5
0.1,4
0.08,2
0.063,0
0.05,-2
0.04,-4
0.0315,-6
0.025,-8
0.02,-10
0.016,-12
0.0125,-14
0.01,-16
";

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
    let path = match std::env::args_os().nth(1) {
        Some(p) => std::path::PathBuf::from(p),
        None => {
            let p = std::env::temp_dir().join("railnoise-example-roughness.csv");
            std::fs::write(&p, EXAMPLE_CSV)?;
            p
        }
    };
    let roughness = TableRoughness::from_csv_file(&path)?;

    // the user's track: a 60 kg/m rail on a continuous pad of 100 MN/m per metre, over a
    // 600 kg/m slab on a 300 MN/m² elastic layer
    let rail = RailBeam {
        youngs_modulus: 2.1e11,
        shear_modulus: 2.1e11 / 2.6,
        density: 7850.0,
        area: 7.7e-3,
        second_moment: 3.0e-5,
        shear_coefficient: 0.4,
        loss_factor: 0.02,
        mass_per_length: 60.0,
    };
    let pad = Elastic {
        stiffness: 1e8,
        damping: 0.0,
        loss_factor: 0.25,
    };
    let (slab_mass, layer) = (
        600.0,
        Elastic {
            stiffness: 3e8,
            damping: 0.0,
            loss_factor: 0.1,
        },
    );
    let support = Support {
        pad,
        lower: Some((slab_mass, layer)),
    };
    let spacing = 0.6;
    let model = RollingModel {
        track: Box::new(ContinuousTrack::new(
            rail,
            support,
            BeamTheory::EulerBernoulli,
        )?),
        wheel: Box::new(ModalWheel::default_920mm(1500.0)),
        contact_receptance: 1e-9,
        rail_radius: 0.088,
        slab_width: 1.2,
        support_spacing: spacing,
        air: Air::default(),
        geometry: SourceGeometry {
            rail_y: 0.75,
            rail_z: -0.09,
            wheel_z: 0.46,
            slab_z: -0.2,
        },
        frequencies_per_band: 8,
        coupling_frequencies_per_band: FINE_FREQUENCIES_PER_BAND,
    };

    let speed = 300.0 / 3.6;
    let bands = BandSet::thirds(250.0, 5000.0)?;
    let lr = to_frequency_bands(&roughness, speed, &bands, BandConversion::BandOverlap)?;
    let far = Receiver::new("far", model.geometry.rail_y + 30.0, model.geometry.wheel_z);
    let t = model.band_transfers(&bands, std::slice::from_ref(&far), None)?;

    let level = |l_r: f64, w: f64| l_r + 10.0 * (w * 1e-12 / 1e-12).log10();
    let (mut e_rail, mut e_wheel, mut e_slab) = (0.0, 0.0, 0.0);
    let (mut worst_receptance, mut worst_far): (f64, f64) = (0.0, 0.0);
    let ei =
        c64::new(rail.youngs_modulus * rail.second_moment, 0.0) * c64::new(1.0, rail.loss_factor);
    println!("{} at 300 km/h; sound power, dB re 1 pW", path.display());
    println!(
        "{:>6} {:>8} {:>8} {:>8} {:>8}",
        "Hz", "L_R", "rail", "wheel", "slab"
    );
    for (i, (b, x)) in bands.iter().zip(&t).enumerate() {
        let l_r = lr.spectrum.levels_db[i];
        let (lw_r, lw_w, lw_s) = (
            level(l_r, x.rail_power),
            level(l_r, x.wheel_power),
            level(l_r, x.slab_power),
        );
        println!(
            "{:>6} {l_r:>8.1} {lw_r:>8.1} {lw_w:>8.1} {lw_s:>8.1}",
            b.label()
        );
        for (e, l) in [
            (&mut e_rail, lw_r),
            (&mut e_wheel, lw_w),
            (&mut e_slab, lw_s),
        ] {
            *e += 10f64.powf(l / 10.0);
        }
        // the closed-form Euler–Bernoulli point receptance at the band centre
        let omega = 2.0 * std::f64::consts::PI * b.centre_hz;
        let s_p = c64::new(
            pad.stiffness,
            pad.stiffness * pad.loss_factor + omega * pad.damping,
        );
        let s_f = c64::new(layer.stiffness, layer.stiffness * layer.loss_factor);
        let m_s = c64::new(slab_mass * omega * omega, 0.0);
        let s = s_p * (s_f - m_s) / (s_p + s_f - m_s);
        let k4 = (c64::new(rail.mass_per_length * omega * omega, 0.0) - s) / ei;
        // the root with Re k > 0, Im k < 0: e^{−ik|x|} and e^{−k|x|} both decay
        let k = (0..4)
            .map(|q| k4.powf(0.25) * c64::new(0.0, 1.0).powi(q))
            .find(|k| k.re > 0.0 && k.im <= 0.0)
            .ok_or("no decaying wavenumber")?;
        let a_r = c64::new(0.0, -1.0) * c64::new(1.0, -1.0) / (4.0 * ei * k * k * k);
        worst_receptance = worst_receptance.max((x.rail_receptance / a_r.norm() - 1.0).abs());
        // the wheel as a point source: p² = ρcW/(2πr²), r = 30 m
        let p2 = model.air.impedance() * x.wheel_power / (2.0 * std::f64::consts::PI * 900.0);
        worst_far = worst_far.max((x.receivers[0][1] / p2 - 1.0).abs());
    }
    let db = |e: f64| 10.0 * e.log10();
    println!(
        "overall: rail {:.1}, wheel {:.1}, slab {:.1} dB re 1 pW",
        db(e_rail),
        db(e_wheel),
        db(e_slab)
    );
    if !lr.held_bands.is_empty() {
        println!(
            "({} bands beyond the CSV's wavelengths hold its end value)",
            lr.held_bands.len()
        );
    }
    println!(
        "rail receptance vs closed form: worst relative error {worst_receptance:.1e}; wheel at 30 m vs ρcW/(2πr²): {worst_far:.1e}"
    );
    Ok(worst_receptance < 1e-9 && worst_far < 1e-9)
}
