//! The CNOSSOS-EU railway rolling-noise emission (Directive (EU) 2015/996 Annex II §2.3.2 as
//! amended by (EU) 2021/1226): L_W,0,i = L_R,TOT,i + L_H,i + 10 lg N_a, with the track and
//! wheel transfer functions of Tables G-3a/G-3b (`transfer_functions_2021.csv`, 24 bands
//! 50 Hz–10 kHz, sound power per axle for 0 dB re 1 µm total effective roughness).

use railnoise_core::{BandSet, Quantity, Spectrum};

use crate::error::{Result, RollingError};
use crate::roughness::{energy_sum, to_frequency_bands, BandConversion, TableRoughness};

/// The transfer-function table, copied from `shared/reference/cnossos/`.
pub const CNOSSOS_TRANSFER_CSV: &str = include_str!("../data/cnossos/transfer_functions_2021.csv");

/// Track transfer names and columns (Table G-3a).
pub const TRACK_TRANSFER_NAMES: [(&str, &str); 8] = [
    ("monoblock-soft", "track_monoblock_soft_db"),
    ("monoblock-medium", "track_monoblock_medium_db"),
    ("monoblock-hard", "track_monoblock_hard_db"),
    ("biblock-soft", "track_biblock_soft_db"),
    ("biblock-medium", "track_biblock_medium_db"),
    ("biblock-hard", "track_biblock_hard_db"),
    ("wood", "track_wood_db"),
    ("direct-fastening", "track_direct_fastening_db"),
];
/// Wheel transfer names and columns (Table G-3b).
pub const WHEEL_TRANSFER_NAMES: [(&str, &str); 4] = [
    ("920mm", "wheel_920mm_db"),
    ("840mm", "wheel_840mm_db"),
    ("680mm", "wheel_680mm_db"),
    ("1200mm", "wheel_1200mm_db"),
];

/// A transfer function: (nominal band centre Hz, L_H dB per axle).
pub fn transfer_table(kind: &str, name: &str) -> Result<Vec<(f64, f64)>> {
    let table: &[(&str, &str)] = match kind {
        "track" => &TRACK_TRANSFER_NAMES,
        _ => &WHEEL_TRANSFER_NAMES,
    };
    let col = table
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, c)| *c)
        .ok_or_else(|| RollingError::UnknownName {
            field: format!("cnossos {kind} transfer"),
            value: name.into(),
            allowed: table.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "),
        })?;
    let file = "transfer_functions_2021.csv";
    let mut lines = CNOSSOS_TRANSFER_CSV.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let c = header
        .iter()
        .position(|h| *h == col)
        .ok_or_else(|| RollingError::RoughnessCsv {
            file: file.into(),
            line: 1,
            message: format!("no column {col}"),
        })?;
    let mut out = Vec::new();
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let parse = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| RollingError::RoughnessCsv {
                    file: file.into(),
                    line: i + 2,
                    message: format!("`{s}` is not a number"),
                })
        };
        out.push((
            parse(cells[0])?,
            parse(cells.get(c).copied().unwrap_or(""))?,
        ));
    }
    Ok(out)
}

/// Pick the rows of a 50 Hz–10 kHz table for the bands of `bands` (1/3 octaves only).
fn on_bands(table: &[(f64, f64)], bands: &BandSet, what: &str) -> Result<Vec<f64>> {
    bands
        .iter()
        .map(|b| {
            table
                .iter()
                .find(|(f, _)| (f / b.nominal_hz - 1.0).abs() < 1e-6)
                .map(|(_, l)| *l)
                .ok_or_else(|| RollingError::BadFrequency {
                    model: format!("CNOSSOS-EU {what}"),
                    frequency_hz: b.nominal_hz,
                    allowed: "1/3-octave bands 50 Hz – 10 kHz".into(),
                })
        })
        .collect()
}

/// The CNOSSOS-EU rolling emission of one vehicle (or one axle with `axles = 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct CnossosEmission {
    /// Total effective roughness L_R,TOT on the frequency bands, dB re 1 µm.
    pub roughness: Spectrum,
    /// Track part L_W,0,tr, dB re 1 pW.
    pub track: Spectrum,
    /// Vehicle (wheel) part L_W,0,veh, dB re 1 pW.
    pub wheel: Spectrum,
    /// Their energy sum, dB re 1 pW.
    pub total: Spectrum,
}

/// L_R,TOT(λ) = 10 lg(10^{L_r,TR/10} + 10^{L_r,VEH/10}) + A₃(λ), on the wavelength bands.
pub fn total_effective_roughness(
    rail: &TableRoughness,
    wheel: &TableRoughness,
    contact_filter: &TableRoughness,
) -> TableRoughness {
    let sum = energy_sum("combined", rail, wheel);
    sum.with_offsets("total effective roughness", |w| {
        contact_filter.level_held(w).0
    })
}

/// The emission for a total effective roughness already on the frequency bands:
/// L_W,tr = L_R,TOT + L_H,TR + 10 lg N_a and L_W,veh = L_R,TOT + L_H,VEH + 10 lg N_a.
pub fn emission_from_roughness(
    roughness: &Spectrum,
    track_transfer: &str,
    wheel_transfer: &str,
    axles: f64,
) -> Result<CnossosEmission> {
    crate::error::positive("axles", axles)?;
    let bands = &roughness.bands;
    if bands.fraction() != railnoise_core::BandFraction::Third {
        return Err(RollingError::UnknownName {
            field: "CNOSSOS-EU band fraction".into(),
            value: bands.fraction().name().into(),
            allowed: "1/3-octave".into(),
        });
    }
    let lt = on_bands(
        &transfer_table("track", track_transfer)?,
        bands,
        "track transfer",
    )?;
    let lv = on_bands(
        &transfer_table("wheel", wheel_transfer)?,
        bands,
        "wheel transfer",
    )?;
    let na = 10.0 * axles.log10();
    let track: Vec<f64> = roughness
        .levels_db
        .iter()
        .zip(&lt)
        .map(|(r, h)| r + h + na)
        .collect();
    let wheel: Vec<f64> = roughness
        .levels_db
        .iter()
        .zip(&lv)
        .map(|(r, h)| r + h + na)
        .collect();
    let track = Spectrum::from_levels(bands.clone(), Quantity::SoundPower, track)?;
    let wheel = Spectrum::from_levels(bands.clone(), Quantity::SoundPower, wheel)?;
    let total = Spectrum::energy_sum(&[&track, &wheel])?;
    Ok(CnossosEmission {
        roughness: roughness.clone(),
        track,
        wheel,
        total,
    })
}

/// The whole CNOSSOS-EU rolling emission at a speed: total effective roughness on the
/// wavelength bands, converted to frequency bands with `rule`, plus the transfer functions.
pub fn emission(
    rail: &TableRoughness,
    wheel: &TableRoughness,
    contact_filter: &TableRoughness,
    speed_m_per_s: f64,
    bands: &BandSet,
    rule: BandConversion,
    track_transfer: &str,
    wheel_transfer: &str,
    axles: f64,
) -> Result<CnossosEmission> {
    let total = total_effective_roughness(rail, wheel, contact_filter);
    let rf = to_frequency_bands(&total, speed_m_per_s, bands, rule)?;
    emission_from_roughness(&rf.spectrum, track_transfer, wheel_transfer, axles)
}
