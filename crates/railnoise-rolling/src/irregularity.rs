//! Long-wave vertical track irregularity: the German low- and high-disturbance track spectra,
//! as 1/3-octave wavelength-band roughness levels, and their energy sum with an acoustic
//! roughness table.
//!
//! The acoustic roughness tables (CNOSSOS-EU, ISO 3095) stop at 2 m and are flat above
//! 0.4 m; below ~200 Hz at 225–350 km/h the wheel–rail force is driven by 0.3–5 m
//! wavelengths, where real track is rougher. The vertical profile spectrum is
//!
//! `S_v(Ω) = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))`  [m²/(rad/m)],  Ω = 2π/λ [rad/m],
//!
//! with (A_v [m·rad], Ω_c, Ω_r [rad/m]) = (4.032e-7, 0.8246, 0.0206) for low and
//! (1.080e-6, 0.8246, 0.0206) for high disturbance (W. Zhai, *Vehicle–Track Coupled
//! Dynamics*, Springer 2020; ORE/ERRI B176; transcribed in `shared/reference/irregularity/`).
//!
//! **Convention.** S_v is read as **one-sided**: the mean-square profile in a wavenumber band
//! is ∫ S_v dΩ over positive Ω only. (Read as two-sided, every level below would be 3 dB
//! higher.) The band level of the base-10 wavelength band λ_w = 10^{w/10} m (edges
//! λ_w·10^{±1/20}, so Ω from 2π/λ_w·10^{−1/20} to 2π/λ_w·10^{1/20}) is the exact integral,
//! by partial fractions,
//!
//! `∫ S_v dΩ = A_v Ω_c²/(Ω_c² − Ω_r²) · [atan(Ω/Ω_r)/Ω_r − atan(Ω/Ω_c)/Ω_c]` between the edges,
//!
//! as L = 10 lg(∫ S_v dΩ / (1 µm)²) in dB re 1 µm. The point estimate
//! S_v(Ω)·0.2316·Ω of `shared/reference/irregularity/README.md` is lower by up to 0.08 dB
//! (for S ∝ Ω⁻⁴ the ratio is sinh(3h)/(3 sinh h), h = ln 10/20; tested).

use serde::{Deserialize, Serialize};

use crate::error::{Result, RollingError};
use crate::roughness::{wavelength_band_centre, TableRoughness};

/// Longest wavelength band of the irregularity tables: w = 7, λ = 5.01 m, so the 20 Hz band is
/// reached at 350 km/h (97.2 m/s / 20 Hz = 4.9 m).
pub const LONGEST_BAND: i32 = 7;
/// Shortest wavelength band the irregularity is added to: w = −5, λ = 0.316 m (the "31.5 cm"
/// band); below it the acoustic roughness alone describes the rail.
pub const SHORTEST_BAND: i32 = -5;

/// A long-wave vertical track irregularity spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum TrackIrregularity {
    /// German low-disturbance track spectrum (lines for high speed).
    GermanLowDisturbance,
    /// German high-disturbance track spectrum.
    GermanHighDisturbance,
}

impl TrackIrregularity {
    /// Every spectrum, for option lists.
    pub const ALL: [TrackIrregularity; 2] = [
        TrackIrregularity::GermanLowDisturbance,
        TrackIrregularity::GermanHighDisturbance,
    ];

    /// Name used in options and tables.
    pub fn name(self) -> &'static str {
        match self {
            TrackIrregularity::GermanLowDisturbance => "german-low-disturbance",
            TrackIrregularity::GermanHighDisturbance => "german-high-disturbance",
        }
    }

    /// The spectrum called `name` (see [`TrackIrregularity::name`]).
    pub fn from_name(field: &str, name: &str) -> Result<TrackIrregularity> {
        Self::ALL
            .into_iter()
            .find(|t| t.name() == name)
            .ok_or_else(|| RollingError::UnknownName {
                field: field.into(),
                value: name.into(),
                allowed: Self::ALL.map(|t| t.name()).join(", "),
            })
    }

    /// (A_v in m·rad, Ω_c in rad/m, Ω_r in rad/m).
    pub fn constants(self) -> (f64, f64, f64) {
        match self {
            TrackIrregularity::GermanLowDisturbance => (4.032e-7, 0.8246, 0.0206),
            TrackIrregularity::GermanHighDisturbance => (1.080e-6, 0.8246, 0.0206),
        }
    }

    /// One-sided spectral density S_v(Ω), m²/(rad/m), at wavenumber Ω (rad/m).
    pub fn density(self, omega: f64) -> f64 {
        let (a, c, r) = self.constants();
        let o2 = omega * omega;
        a * c * c / ((o2 + r * r) * (o2 + c * c))
    }

    /// ∫ S_v dΩ from 0 to Ω, m² (the antiderivative of [`TrackIrregularity::density`]).
    fn cumulative(self, omega: f64) -> f64 {
        let (a, c, r) = self.constants();
        a * c * c / (c * c - r * r) * ((omega / r).atan() / r - (omega / c).atan() / c)
    }

    /// Mean-square profile in the base-10 1/3-octave wavelength band w, m².
    pub fn band_mean_square(self, w: i32) -> f64 {
        let centre = 2.0 * std::f64::consts::PI / wavelength_band_centre(w);
        let edge = 10f64.powf(1.0 / 20.0);
        self.cumulative(centre * edge) - self.cumulative(centre / edge)
    }

    /// Level of band w, dB re 1 µm.
    pub fn band_level_db(self, w: i32) -> f64 {
        10.0 * (self.band_mean_square(w) / 1e-12).log10()
    }

    /// The spectrum as a wavelength-band table from [`LONGEST_BAND`] to [`SHORTEST_BAND`].
    pub fn table(self) -> TableRoughness {
        TableRoughness {
            name: self.name().into(),
            levels: (SHORTEST_BAND..=LONGEST_BAND)
                .rev()
                .map(|w| (w, self.band_level_db(w)))
                .collect(),
        }
    }
}

/// The acoustic roughness `acoustic` plus the irregularity `irregularity`, by energy, band by
/// band. The acoustic table holds its end values beyond its range (as everywhere in this
/// crate); the irregularity adds nothing outside its own range (it is not held), so the
/// result spans the union of both ranges.
pub fn with_irregularity(
    name: &str,
    acoustic: &TableRoughness,
    irregularity: &TableRoughness,
) -> TableRoughness {
    let (a0, a1) = acoustic.index_range();
    let (i0, i1) = irregularity.index_range();
    let levels = (a1.min(i1)..=a0.max(i0))
        .rev()
        .map(|w| {
            let mut e = 10f64.powf(acoustic.level_held(w).0 / 10.0);
            if (i1..=i0).contains(&w) {
                e += 10f64.powf(irregularity.level_held(w).0 / 10.0);
            }
            (w, 10.0 * e.log10())
        })
        .collect();
    TableRoughness {
        name: name.into(),
        levels,
    }
}
