//! The report's track-model comparison (runs with `track.model = "periodic"`): per band the
//! point receptance |a_r| at the contact and the track decay rate of the finite model
//! (`fe-8-span`), the infinite periodic track and the analytic track of the rolling path
//! (`rolling.track_model`, at the band centre), as `track_models.csv`,
//! `track_models.svg` (20 lg |a_r| re 1 m/N), a section of `report.md` and `track_models`
//! in `summary.json`.
//!
//! Written only when the FE run had the periodic track: that run computes both FE models
//! per band (the finite one is cheap beside the acoustics); an `fe-8-span` run computes
//! only its own, and leaves the comparison out rather than building the periodic cell.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::{complex, FeChainError, FeResults};
use crate::pipeline::RollingResults;
use crate::plots::{spectra_svg, Curve};

/// One quantity of the three track models.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModelValues {
    /// The finite model (`slab_track.spans` spans).
    pub fe_8_span: f64,
    /// The infinite periodic track.
    pub periodic: f64,
    /// The analytic track (absent without the analytic path).
    pub analytic: Option<f64>,
}

/// One band of the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackModelRow {
    /// Nominal band centre, Hz.
    pub band_hz: f64,
    /// |a_r| at the contact, m/N.
    pub a_r_m_per_n: ModelValues,
    /// Track decay rate, dB/m.
    pub decay_rate_db_per_m: ModelValues,
}

/// The comparison, when the run had the periodic track.
pub fn rows(r: &FeResults, analytic: Option<&RollingResults>) -> Option<Vec<TrackModelRow>> {
    let rows: Vec<TrackModelRow> = r
        .bands
        .iter()
        .filter_map(|b| {
            let t = b.track_models?;
            let an = analytic.and_then(|a| {
                a.bands_hz
                    .iter()
                    .position(|&x| x == b.band_hz)
                    .and_then(|i| a.transfers.get(i))
            });
            Some(TrackModelRow {
                band_hz: b.band_hz,
                a_r_m_per_n: ModelValues {
                    fe_8_span: complex(t.finite_receptance).norm(),
                    periodic: complex(t.periodic_receptance).norm(),
                    analytic: an.map(|x| x.rail_receptance),
                },
                decay_rate_db_per_m: ModelValues {
                    fe_8_span: t.finite_decay_rate_db_per_m,
                    periodic: t.periodic_decay_rate_db_per_m,
                    analytic: an.map(|x| x.decay_rate),
                },
            })
        })
        .collect();
    (!rows.is_empty()).then_some(rows)
}

fn g(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4e}")
    } else {
        String::new()
    }
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

/// `track_models.csv`.
pub fn csv(rows: &[TrackModelRow]) -> String {
    let mut t = String::from(
        "band_hz,a_r_fe_8_span_m_per_n,a_r_periodic_m_per_n,a_r_analytic_m_per_n,\
         periodic_vs_8_span_db,decay_fe_8_span_db_per_m,decay_periodic_db_per_m,\
         decay_analytic_db_per_m\n",
    );
    for r in rows {
        let (a, d) = (&r.a_r_m_per_n, &r.decay_rate_db_per_m);
        let _ = writeln!(
            t,
            "{},{},{},{},{:.3},{},{},{}",
            r.band_hz,
            g(a.fe_8_span),
            g(a.periodic),
            a.analytic.map(g).unwrap_or_default(),
            db(a.periodic / a.fe_8_span),
            g(d.fe_8_span),
            g(d.periodic),
            d.analytic.map(g).unwrap_or_default(),
        );
    }
    t
}

/// `track_models.svg`: 20 lg |a_r| of the three models.
pub fn svg(path: &Path, rows: &[TrackModelRow]) -> Result<(), FeChainError> {
    let bands: Vec<f64> = rows.iter().map(|r| r.band_hz).collect();
    let fin: Vec<f64> = rows.iter().map(|r| db(r.a_r_m_per_n.fe_8_span)).collect();
    let per: Vec<f64> = rows.iter().map(|r| db(r.a_r_m_per_n.periodic)).collect();
    let an: Vec<f64> = rows
        .iter()
        .map(|r| r.a_r_m_per_n.analytic.map_or(f64::NAN, db))
        .collect();
    let mut curves = vec![
        Curve {
            name: "FE, finite (slab_track.spans spans)",
            levels: &fin,
        },
        Curve {
            name: "FE, periodic (infinite)",
            levels: &per,
        },
    ];
    if an.iter().any(|x| x.is_finite()) {
        curves.push(Curve {
            name: "analytic",
            levels: &an,
        });
    }
    spectra_svg(
        path,
        "Track point receptance at the contact",
        "20 lg |a_r| re 1 m/N, dB",
        &bands,
        &curves,
    )
    .map_err(|e| FeChainError::Io {
        file: path.display().to_string(),
        source: std::io::Error::other(e),
    })
}

/// The report's section.
pub fn markdown(rows: &[TrackModelRow]) -> String {
    let mut m = String::from(
        "\n## Track models: finite, periodic and analytic\n\n\
         The chain used the infinite periodic track (one fastener span, Floquet–Bloch). Beside \
         it, the finite FE model of `slab_track.spans` spans with symmetric ends, and the \
         analytic track of the rolling path at the band centre. Decay rates: the EN 15461 \
         estimator on rail-top transfer receptances (the finite model's sum stops at its end, \
         which overstates the decay where waves reach it). Plot: `track_models.svg`.\n\n\
         | band Hz | \\|a_r\\| 8-span m/N | \\|a_r\\| periodic | \\|a_r\\| analytic | periodic − 8-span dB | \
         decay 8-span dB/m | decay periodic | decay analytic |\n|---|---|---|---|---|---|---|---|\n",
    );
    let opt = |x: Option<f64>, p: usize| x.map_or(String::new(), |v| format!("{v:.p$e}"));
    let optf = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.2}"));
    for r in rows {
        let (a, d) = (&r.a_r_m_per_n, &r.decay_rate_db_per_m);
        let _ = writeln!(
            m,
            "| {} | {:.3e} | {:.3e} | {} | {:+.2} | {:.2} | {:.2} | {} |",
            r.band_hz,
            a.fe_8_span,
            a.periodic,
            opt(a.analytic, 3),
            db(a.periodic / a.fe_8_span),
            d.fe_8_span,
            d.periodic,
            optf(d.analytic),
        );
    }
    m
}
