//! Roughness spectra on 1/3-octave wavelength bands and their conversion to
//! frequency bands at a train speed.
//!
//! Wavelength bands are the base-10 thirds λ_w = 10^{w/10} m (w integer), with
//! edges λ_w·10^{±1/20}; the CNOSSOS-EU tables label them 2000, 1600, … 0.8 mm.

use railnoise_core::{
    Band, BandFraction, BandSet, Quantity, RoughnessBand, RoughnessSpectrum, Spectrum,
};
use serde::{Deserialize, Serialize};

use crate::error::{speed as check_speed, Result, RollingError};

/// The CNOSSOS-EU rail roughness and contact-filter table (Directive (EU) 2015/996 Annex II as
/// amended by (EU) 2021/1226, Tables G-1b and G-2), copied from `shared/reference/cnossos/`.
pub const CNOSSOS_RAIL_CSV: &str =
    include_str!("../data/cnossos/rail_roughness_contact_filter_2021.csv");
/// The CNOSSOS-EU wheel roughness table (Table G-1a), copied from `shared/reference/cnossos/`.
pub const CNOSSOS_WHEEL_CSV: &str = include_str!("../data/cnossos/wheel_roughness.csv");

/// Built-in rail roughness names and their CNOSSOS columns.
pub const RAIL_ROUGHNESS_NAMES: [(&str, &str); 3] = [
    ("iso3095-limit", "rail_iso3095_limit_db"),
    ("average-network", "rail_average_network_db"),
    ("sncf-lgv", "rail_sncf_lgv_db"),
];
/// Built-in wheel roughness names and their CNOSSOS columns.
pub const WHEEL_ROUGHNESS_NAMES: [(&str, &str); 3] = [
    ("cast-iron-tread", "cast_iron_tread_db"),
    ("composite-tread", "composite_tread_db"),
    ("disc-braked", "disc_braked_db"),
];
/// Built-in CNOSSOS A3 contact filters (wheel load, wheel diameter) and their columns.
pub const CONTACT_FILTER_NAMES: [(&str, &str); 5] = [
    ("50kN-360mm", "a3_50kN_360mm_db"),
    ("50kN-680mm", "a3_50kN_680mm_db"),
    ("25kN-920mm", "a3_25kN_920mm_db"),
    ("50kN-920mm", "a3_50kN_920mm_db"),
    ("100kN-920mm", "a3_100kN_920mm_db"),
];

/// Index w of the base-10 1/3-octave wavelength band containing `wavelength_m`
/// (λ_w = 10^{w/10} m), if it lies within 3 % of a band centre.
pub fn wavelength_band_index(wavelength_m: f64) -> Option<i32> {
    if !(wavelength_m.is_finite() && wavelength_m > 0.0) {
        return None;
    }
    let x = 10.0 * wavelength_m.log10();
    let w = x.round();
    // Nominal labels (e.g. 120 mm for 125.9 mm) differ from the exact centre by up to ~5 %.
    ((x - w).abs() < 0.25).then_some(w as i32)
}

/// Exact centre wavelength of band `w`, m.
pub fn wavelength_band_centre(w: i32) -> f64 {
    10f64.powf(w as f64 / 10.0)
}

/// A roughness spectrum held as a table of 1/3-octave wavelength bands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableRoughness {
    /// Name used in tables and reports.
    pub name: String,
    /// Band index w (λ = 10^{w/10} m) and level in dB re 1 µm, longest wavelength first,
    /// consecutive indices.
    pub levels: Vec<(i32, f64)>,
}

impl RoughnessSpectrum for TableRoughness {
    fn bands(&self) -> Vec<RoughnessBand> {
        self.levels
            .iter()
            .map(|&(w, l)| RoughnessBand {
                wavelength_m: wavelength_band_centre(w),
                level_db: l,
            })
            .collect()
    }
    fn name(&self) -> String {
        self.name.clone()
    }
}

fn csv_err(file: &str, line: usize, message: impl Into<String>) -> RollingError {
    RollingError::RoughnessCsv {
        file: file.into(),
        line,
        message: message.into(),
    }
}

/// Read one column of a CNOSSOS-style table (first column `wavelength_mm`).
fn cnossos_column(file: &str, text: &str, column: &str) -> Result<Vec<(i32, f64)>> {
    let mut lines = text.lines().enumerate();
    let (_, header) = lines
        .next()
        .ok_or_else(|| csv_err(file, 1, "empty table"))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = names
        .iter()
        .position(|n| *n == column)
        .ok_or_else(|| csv_err(file, 1, format!("no column `{column}`")))?;
    let mut out = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let lam_mm: f64 = cells[0].parse().map_err(|_| {
            csv_err(
                file,
                i + 1,
                format!("wavelength `{}` is not a number", cells[0]),
            )
        })?;
        let level: f64 = cells
            .get(col)
            .ok_or_else(|| csv_err(file, i + 1, format!("missing column {}", col + 1)))?
            .parse()
            .map_err(|_| csv_err(file, i + 1, "level is not a number"))?;
        let w = wavelength_band_index(lam_mm / 1000.0).ok_or_else(|| {
            csv_err(
                file,
                i + 1,
                format!("{lam_mm} mm is not a 1/3-octave band centre"),
            )
        })?;
        out.push((w, level));
    }
    Ok(out)
}

impl TableRoughness {
    /// A table from (wavelength in m, level in dB re 1 µm) pairs, in any order. Each
    /// wavelength must be a 1/3-octave band centre; the bands must be consecutive.
    /// `origin` names the source in errors (pairs are numbered from 1 as "lines").
    pub fn from_pairs(name: &str, origin: &str, pairs: &[(f64, f64)]) -> Result<TableRoughness> {
        let mut levels = Vec::with_capacity(pairs.len());
        for (i, &(lam, level)) in pairs.iter().enumerate() {
            if !(lam.is_finite() && lam > 0.0) {
                return Err(csv_err(
                    origin,
                    i + 1,
                    format!("wavelength {lam} m must be finite and > 0"),
                ));
            }
            if !level.is_finite() {
                return Err(csv_err(
                    origin,
                    i + 1,
                    format!("level {level} dB must be finite"),
                ));
            }
            let w = wavelength_band_index(lam).ok_or_else(|| {
                csv_err(
                    origin,
                    i + 1,
                    format!("{lam} m is not a 1/3-octave wavelength band centre (10^(w/10) m)"),
                )
            })?;
            levels.push((w, level));
        }
        Self::from_levels(name, origin, levels)
    }

    fn from_levels(
        name: &str,
        origin: &str,
        mut levels: Vec<(i32, f64)>,
    ) -> Result<TableRoughness> {
        if levels.is_empty() {
            return Err(RollingError::EmptyRoughness { name: name.into() });
        }
        levels.sort_by_key(|l| std::cmp::Reverse(l.0));
        for pair in levels.windows(2) {
            if pair[0].0 == pair[1].0 {
                return Err(csv_err(
                    origin,
                    0,
                    format!(
                        "wavelength band {:.4} m given twice",
                        wavelength_band_centre(pair[0].0)
                    ),
                ));
            }
            if pair[0].0 != pair[1].0 + 1 {
                return Err(csv_err(
                    origin,
                    0,
                    format!(
                        "bands between {:.4} m and {:.4} m are missing",
                        wavelength_band_centre(pair[0].0),
                        wavelength_band_centre(pair[1].0)
                    ),
                ));
            }
        }
        Ok(TableRoughness {
            name: name.into(),
            levels,
        })
    }

    /// Parse a user CSV with the header `wavelength_m,level_db` (wavelength in m, level in
    /// dB re 1 µm). Errors name the file and the 1-based line.
    pub fn from_csv_str(name: &str, file: &str, text: &str) -> Result<TableRoughness> {
        let mut levels = Vec::new();
        let mut header_seen = false;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            if !header_seen {
                header_seen = true;
                let cols: Vec<&str> = line.split(',').map(str::trim).collect();
                if cols != ["wavelength_m", "level_db"] {
                    return Err(csv_err(
                        file,
                        i + 1,
                        format!("expected the header `wavelength_m,level_db`, found `{line}`"),
                    ));
                }
                continue;
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != 2 {
                return Err(csv_err(
                    file,
                    i + 1,
                    format!("expected 2 columns, found {}", cells.len()),
                ));
            }
            let lam: f64 = cells[0].parse().map_err(|_| {
                csv_err(
                    file,
                    i + 1,
                    format!("wavelength `{}` is not a number", cells[0]),
                )
            })?;
            let level: f64 = cells[1].parse().map_err(|_| {
                csv_err(file, i + 1, format!("level `{}` is not a number", cells[1]))
            })?;
            if !(lam.is_finite() && lam > 0.0) {
                return Err(csv_err(
                    file,
                    i + 1,
                    format!("wavelength {lam} m must be finite and > 0"),
                ));
            }
            if !level.is_finite() {
                return Err(csv_err(
                    file,
                    i + 1,
                    format!("level {level} dB must be finite"),
                ));
            }
            let w = wavelength_band_index(lam).ok_or_else(|| {
                csv_err(
                    file,
                    i + 1,
                    format!("{lam} m is not a 1/3-octave wavelength band centre (10^(w/10) m)"),
                )
            })?;
            levels.push((w, level));
        }
        if !header_seen {
            return Err(csv_err(
                file,
                1,
                "empty file; expected the header `wavelength_m,level_db`",
            ));
        }
        Self::from_levels(name, file, levels)
    }

    /// Read a user CSV file (see [`TableRoughness::from_csv_str`]).
    pub fn from_csv_file(path: &std::path::Path) -> Result<TableRoughness> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| RollingError::Io {
            path: file.clone(),
            source,
        })?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| file.clone());
        Self::from_csv_str(&name, &file, &text)
    }

    /// A CNOSSOS-EU rail roughness: `iso3095-limit`, `average-network` or `sncf-lgv`.
    pub fn cnossos_rail(name: &str) -> Result<TableRoughness> {
        let col = lookup(&RAIL_ROUGHNESS_NAMES, "rail roughness", name)?;
        let levels = cnossos_column(
            "rail_roughness_contact_filter_2021.csv",
            CNOSSOS_RAIL_CSV,
            col,
        )?;
        Self::from_levels(name, "rail_roughness_contact_filter_2021.csv", levels)
    }

    /// A CNOSSOS-EU wheel roughness: `cast-iron-tread`, `composite-tread` or `disc-braked`.
    pub fn cnossos_wheel(name: &str) -> Result<TableRoughness> {
        let col = lookup(&WHEEL_ROUGHNESS_NAMES, "wheel roughness", name)?;
        let levels = cnossos_column("wheel_roughness.csv", CNOSSOS_WHEEL_CSV, col)?;
        Self::from_levels(name, "wheel_roughness.csv", levels)
    }

    /// A CNOSSOS-EU A3 contact filter (dB per wavelength band), e.g. `50kN-920mm`.
    pub fn cnossos_contact_filter(name: &str) -> Result<TableRoughness> {
        let col = lookup(&CONTACT_FILTER_NAMES, "contact filter", name)?;
        let levels = cnossos_column(
            "rail_roughness_contact_filter_2021.csv",
            CNOSSOS_RAIL_CSV,
            col,
        )?;
        Self::from_levels(name, "rail_roughness_contact_filter_2021.csv", levels)
    }

    /// Level of band `w`, holding the end value outside the table. The flag is true when held.
    pub fn level_held(&self, w: i32) -> (f64, bool) {
        let first = self.levels[0];
        let last = self.levels[self.levels.len() - 1];
        if w > first.0 {
            (first.1, true)
        } else if w < last.0 {
            (last.1, true)
        } else {
            (self.levels[(first.0 - w) as usize].1, false)
        }
    }

    /// Longest and shortest band index.
    pub fn index_range(&self) -> (i32, i32) {
        (self.levels[0].0, self.levels[self.levels.len() - 1].0)
    }

    /// Add `offset_db(w)` to every band (a contact filter, for instance).
    pub fn with_offsets(&self, name: &str, offset_db: impl Fn(i32) -> f64) -> TableRoughness {
        TableRoughness {
            name: name.into(),
            levels: self
                .levels
                .iter()
                .map(|&(w, l)| (w, l + offset_db(w)))
                .collect(),
        }
    }
}

fn lookup<'a>(table: &[(&str, &'a str)], field: &str, name: &str) -> Result<&'a str> {
    table
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, c)| *c)
        .ok_or_else(|| RollingError::UnknownName {
            field: field.into(),
            value: name.into(),
            allowed: table.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "),
        })
}

/// Convert any [`RoughnessSpectrum`] into a [`TableRoughness`] (checks the bands).
pub fn to_table(spectrum: &dyn RoughnessSpectrum) -> Result<TableRoughness> {
    let pairs: Vec<(f64, f64)> = spectrum
        .bands()
        .iter()
        .map(|b| (b.wavelength_m, b.level_db))
        .collect();
    TableRoughness::from_pairs(&spectrum.name(), &spectrum.name(), &pairs)
}

/// Energy sum of two roughness spectra (wheel and rail), band by band:
/// L = 10 lg(10^{L_1/10} + 10^{L_2/10}). Where one table does not reach, its end
/// value is held (logged at `info` level).
pub fn energy_sum(name: &str, a: &TableRoughness, b: &TableRoughness) -> TableRoughness {
    let (a0, a1) = a.index_range();
    let (b0, b1) = b.index_range();
    let (hi, lo) = (a0.max(b0), a1.min(b1));
    let mut held = Vec::new();
    let levels = (lo..=hi)
        .rev()
        .map(|w| {
            let (la, ha) = a.level_held(w);
            let (lb, hb) = b.level_held(w);
            if ha || hb {
                held.push(wavelength_band_centre(w));
            }
            (
                w,
                10.0 * (10f64.powf(la / 10.0) + 10f64.powf(lb / 10.0)).log10(),
            )
        })
        .collect();
    if !held.is_empty() {
        // Informative only: a frequency band that uses these wavelengths is not flagged by
        // `to_frequency_bands`, which warns about wavelengths beyond the combined table.
        tracing::info!(
            "roughness `{}` + `{}`: end values held at wavelengths {:?} m",
            a.name,
            b.name,
            held
        );
    }
    TableRoughness {
        name: name.into(),
        levels,
    }
}

/// How wavelength bands become frequency bands at speed v (f = v/λ).
///
/// The Directive gives no rule; the open implementations differ by up to ~1 dB per band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum BandConversion {
    /// railnoise's rule: each wavelength band's mean-square roughness is spread uniformly over
    /// its band in lg λ, mapped by f = v/λ, and each frequency band receives the share of each
    /// wavelength band it overlaps. Conserves roughness energy exactly.
    #[default]
    BandOverlap,
    /// Linear interpolation of the energy 10^{L/10} against lg f between the mapped band
    /// centres, read at the frequency band centre (the rule of NoiseModelling's CNOSSOS module).
    /// On base-10 1/3-octave grids this is the same formula as [`BandConversion::BandOverlap`],
    /// (1 − t)E_w + tE_{w+1}; it is coded independently and the tests check the identity.
    EnergyLogInterpolation,
    /// Linear interpolation of the level in dB against λ (linear), read at λ = v/f_m (the
    /// default "proportional" rule of phonometry's `cnossos_rail`).
    LevelLinearInterpolation,
}

/// A roughness spectrum on frequency bands.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyRoughness {
    /// Levels in dB re 1 µm per frequency band.
    pub spectrum: Spectrum,
    /// Positions (in `spectrum.bands`) of bands that needed wavelengths outside the table.
    pub held_bands: Vec<usize>,
}

/// Convert a wavelength-band roughness to frequency bands at `speed_m_per_s` by f = v/λ.
///
/// Octave band sets are computed in thirds and energy-summed. Bands that need wavelengths
/// beyond the table hold the end value, with a `tracing` warning. Zero, negative or
/// non-finite speeds are an error.
pub fn to_frequency_bands(
    table: &TableRoughness,
    speed_m_per_s: f64,
    bands: &BandSet,
    rule: BandConversion,
) -> Result<FrequencyRoughness> {
    let v = check_speed(speed_m_per_s)?;
    let thirds: Vec<Vec<i32>> = match bands.fraction() {
        BandFraction::Third => bands.iter().map(|b| vec![b.index]).collect(),
        BandFraction::Octave => bands
            .iter()
            .map(|b| vec![3 * b.index - 1, 3 * b.index, 3 * b.index + 1])
            .collect(),
    };
    let mut energies = Vec::with_capacity(thirds.len());
    let mut held_bands = Vec::new();
    for (pos, group) in thirds.iter().enumerate() {
        let mut e = 0.0;
        let mut held = false;
        for &x in group {
            let (ex, h) = third_energy(table, v, x, rule);
            e += ex;
            held |= h;
        }
        if held {
            held_bands.push(pos);
        }
        energies.push(e);
    }
    if !held_bands.is_empty() {
        let labels: Vec<String> = held_bands
            .iter()
            .filter_map(|&p| bands.get(p).map(|b| b.label()))
            .collect();
        tracing::warn!(
            "roughness `{}` at {:.1} km/h: bands {} Hz need wavelengths outside the table; end value held",
            table.name,
            v * 3.6,
            labels.join(", ")
        );
    }
    let spectrum = Spectrum::from_energies(bands.clone(), Quantity::Roughness, &energies)?;
    Ok(FrequencyRoughness {
        spectrum,
        held_bands,
    })
}

/// Mean-square roughness (m²) in third-octave frequency band `x`, and whether an end value was held.
fn third_energy(table: &TableRoughness, v: f64, x: i32, rule: BandConversion) -> (f64, bool) {
    let e_of = |w: i32| -> (f64, bool) {
        let (l, h) = table.level_held(w);
        (Quantity::Roughness.energy_from_level(l), h)
    };
    let band = Band::new(BandFraction::Third, x);
    // Position of the frequency band in units of wavelength-band index: f = v/λ with
    // λ = 10^{w/10} gives w(f) = 10 lg(v/f).
    let wc = 10.0 * (v / band.centre_hz).log10();
    match rule {
        BandConversion::BandOverlap => {
            // Frequency band edges map to w in [wc - 1/2, wc + 1/2]; wavelength band w
            // occupies [w - 1/2, w + 1/2].
            let (lo, hi) = (wc - 0.5, wc + 0.5);
            let mut e = 0.0;
            let mut held = false;
            let w_lo = (lo + 0.5).floor() as i32;
            let w_hi = (hi + 0.5).ceil() as i32;
            for w in w_lo..=w_hi {
                let overlap = (hi.min(w as f64 + 0.5) - lo.max(w as f64 - 0.5)).max(0.0);
                if overlap > 1e-9 {
                    let (ew, h) = e_of(w);
                    e += overlap * ew;
                    held |= h;
                }
            }
            (e, held)
        }
        BandConversion::EnergyLogInterpolation => {
            let w0 = wc.floor() as i32;
            let t = wc - w0 as f64;
            let (e0, h0) = e_of(w0);
            let (e1, h1) = e_of(w0 + 1);
            let held = (h0 && t < 1.0 - 1e-9) || (h1 && t > 1e-9);
            ((1.0 - t) * e0 + t * e1, held)
        }
        BandConversion::LevelLinearInterpolation => {
            let w0 = wc.floor() as i32;
            let t_log = wc - w0 as f64;
            let (l0, h0) = table.level_held(w0);
            let (l1, h1) = table.level_held(w0 + 1);
            let lam = 10f64.powf(wc / 10.0);
            let (lam0, lam1) = (wavelength_band_centre(w0), wavelength_band_centre(w0 + 1));
            let t = (lam - lam0) / (lam1 - lam0);
            let held = (h0 && t_log < 1.0 - 1e-9) || (h1 && t_log > 1e-9);
            let level = (1.0 - t) * l0 + t * l1;
            (Quantity::Roughness.energy_from_level(level), held)
        }
    }
}
