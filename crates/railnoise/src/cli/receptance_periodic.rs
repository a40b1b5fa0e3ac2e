//! `railnoise receptance rail|rigid-rail --model periodic`: the infinite
//! periodic track from one fastener span (Floquet–Bloch), point receptance
//! and the track decay rate (EN 15461's estimator on the infinite track's
//! rail-top transfer receptances) per frequency.

use clap::{Args, ValueEnum};
use railnoise::structures::{periodic_track, TrackFoundation};
use railnoise::Scenario;
use railnoise_structure::FloquetMethod;

use super::CliResult;

/// Which track model.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum TrackModelKind {
    /// The scenario's finite model (`slab_track.spans` spans, symmetric ends).
    #[default]
    Spans,
    /// The infinite periodic track from one span (Floquet–Bloch cell).
    Periodic,
}

/// Where the load sits in the span.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum LoadAt {
    /// Mid-way between two fasteners (as the finite model's contact).
    #[default]
    MidSpan,
    /// Directly above a fastener.
    Support,
}

#[derive(Args)]
pub struct PeriodicArgs {
    /// Track model: `spans` (finite, the scenario's spans) or `periodic` (infinite, one span).
    #[arg(long, value_enum, default_value_t = TrackModelKind::Spans)]
    model: TrackModelKind,
    /// Load position in the span for --model periodic.
    #[arg(long = "load-at", value_enum, default_value_t = LoadAt::MidSpan)]
    load_at: LoadAt,
    /// Inverse Floquet transform by the trapezoid rule with this many κ points
    /// (even); 0 = exact semi-infinite condensation (cyclic reduction).
    #[arg(long = "floquet-points", default_value_t = 0)]
    floquet_points: usize,
}

impl PeriodicArgs {
    /// Whether the periodic model was asked for.
    pub fn is_periodic(&self) -> bool {
        self.model == TrackModelKind::Periodic
    }
}

/// The periodic track on `foundation` (the caller has refused the wheel).
pub fn run(
    foundation: TrackFoundation,
    scenario: &Scenario,
    h: Option<f64>,
    freqs: &[f64],
    a: &PeriodicArgs,
    json: bool,
) -> CliResult {
    eprintln!("railnoise: building the periodic cell (one fastener span) …");
    let t = periodic_track(scenario, h, foundation)?;
    let x_load = match a.load_at {
        LoadAt::MidSpan => -0.5 * t.length(),
        LoadAt::Support => 0.0,
    };
    let method = match a.floquet_points {
        0 => FloquetMethod::Exact,
        n => FloquetMethod::Trapezoid(n),
    };
    eprintln!(
        "railnoise: {} DOFs in the cell ({} per end face), {} frequencies",
        t.cell.n_dofs(),
        t.cell.n_face(),
        freqs.len()
    );
    // the track decay rate: EN 15461's estimator on the rail-top transfer
    // receptances of the infinite track (position 0 is the point receptance)
    let positions = railnoise_rolling::track::en15461_positions(t.length());
    let rows = t.transfer(freqs, x_load, &positions, method)?;
    let decay: Vec<f64> = rows
        .iter()
        .map(|r| railnoise_rolling::track::en15461_decay_rate(&positions, r))
        .collect();
    let pts: Vec<(f64, railnoise_core::c64)> =
        freqs.iter().zip(&rows).map(|(&f, r)| (f, r[0])).collect();
    let table =
        railnoise_structure::ReceptanceTable::new(&format!("{} periodic FE", t.name), &pts)?;
    if json {
        let points: Vec<serde_json::Value> = table
            .points
            .iter()
            .zip(&decay)
            .map(|(p, d)| {
                serde_json::json!({
                    "frequency_hz": p.frequency_hz,
                    "re": p.re,
                    "im": p.im,
                    "magnitude": p.magnitude,
                    "phase_rad": p.phase_rad,
                    "decay_rate_db_per_m": d,
                })
            })
            .collect();
        super::print_json(&serde_json::json!({
            "receptance": points,
            "dofs": t.cell.n_dofs(),
            "model": "periodic",
            "face_dofs": t.cell.n_face(),
            "span_m": t.length(),
            "load_x_m": x_load,
        }))
    } else {
        println!(
            "{:>10} {:>13} {:>13} {:>13} {:>9} {:>10}",
            "f_hz", "re", "im", "magnitude", "phase", "dB/m"
        );
        for (p, d) in table.points.iter().zip(&decay) {
            println!(
                "{:>10.2} {:>13.5e} {:>13.5e} {:>13.5e} {:>9.4} {:>10.4}",
                p.frequency_hz, p.re, p.im, p.magnitude, p.phase_rad, d
            );
        }
        Ok(())
    }
}
