//! `railnoise surface-velocity`: the FE wheel's or track's surface vibration for a force
//! spectrum, as band tables and VTU fields.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use railnoise::structures::{seed_track, seed_wheel, TrackFoundation};
use railnoise::surface_velocity::{analytic_force_spectrum, surface_velocity_bands};
use railnoise_core::BandSet;

use super::CliResult;

/// Which structure.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Structure {
    /// The CHN60 rail on fasteners on the CRTS II slab (faces: rail, slab top).
    Rail,
    /// The 920 mm wheel with its unsprung mass.
    Wheel,
}

#[derive(Args)]
#[command(
    after_help = "Per 1/3-octave band, the structure's response at the band centre to the band's rms \
                  contact force: the surface-averaged mean-square normal velocity of each radiating \
                  face set (dB re 1e-9 m/s) and, with --out, one VTU per band (point field `velocity`, \
                  cell field `normal_velocity`, complex rms phasors) for ParaView. The force is the \
                  analytic rolling model's contact force for the scenario's roughness and speed, or a \
                  flat --force-db. Each finished band is kept in the artifact store DIR/store (keyed by \
                  the structure's content, the band and the force); a rerun resumes."
)]
pub struct SurfaceArgs {
    /// rail or wheel.
    which: Structure,
    /// Scenario file (TOML); the built-in seed scenario when omitted.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Lowest band's nominal centre, Hz.
    #[arg(long, default_value_t = 100.0)]
    from: f64,
    /// Highest band's nominal centre, Hz.
    #[arg(long, default_value_t = 5000.0)]
    to: f64,
    /// A flat rms contact force in every band, dB re 1 N (default: the analytic contact force).
    #[arg(long = "force-db")]
    force_db: Option<f64>,
    /// Element size, m (rail: along x; wheel: in the profile).
    #[arg(long)]
    h: Option<f64>,
    /// Output folder for the VTU files and the resume table.
    #[arg(long)]
    out: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

pub fn run(a: SurfaceArgs) -> CliResult {
    let (scenario, base) = super::load_scenario(a.scenario.as_deref())?;
    let bands = BandSet::thirds(a.from, a.to)?;
    let force: Vec<f64> = match a.force_db {
        Some(db) => {
            railnoise_core::check_range("--force-db", db, -100.0, 200.0)?;
            vec![10f64.powf(db / 20.0); bands.len()]
        }
        None => analytic_force_spectrum(&scenario, &base, &bands)?,
    };
    eprintln!("railnoise: building the FE model …");
    let s = match a.which {
        Structure::Wheel => seed_wheel(&scenario, a.h)?,
        Structure::Rail => seed_track(&scenario, a.h, TrackFoundation::Slab)?,
    };
    let bar = indicatif::ProgressBar::new(bands.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} bands {elapsed} (eta {eta})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let r = surface_velocity_bands(&s, &bands, &force, a.out.as_deref(), |k, _| {
        bar.set_position(k as u64)
    })?;
    bar.finish_and_clear();
    if a.json {
        return super::print_json(&serde_json::json!({ "dofs": s.n_dofs(), "bands": r }));
    }
    let mut text = format!("{} DOFs\n{:>8} {:>10}", s.n_dofs(), "band_hz", "force_db");
    for set in &s.radiating {
        text += &format!(" {set:>16}");
    }
    text.push('\n');
    for b in &r {
        text += &format!("{:>8} {:>10.1}", b.nominal_hz, 20.0 * b.force_rms.log10());
        for set in &b.sets {
            text += &format!(" {:>16.1}", set.level_db);
        }
        text.push('\n');
    }
    text += "levels: surface-averaged normal velocity, dB re 1e-9 m/s\n";
    super::print_text(&text)
}
