//! A, C and Z frequency weightings of IEC 61672-1 (Annex E analytic form).

use std::sync::OnceLock;

use railnoise_core::Spectrum;
use serde::{Deserialize, Serialize};

use crate::PostError;

/// A frequency weighting of IEC 61672-1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Weighting {
    /// A-weighting: 4 poles at f₁ and f₄ (double), f₂ and f₃; 4 zeros at 0 Hz.
    A,
    /// C-weighting: double poles at f₁ and f₄; 2 zeros at 0 Hz.
    C,
    /// Z-weighting: 0 dB at every frequency.
    Z,
}

/// Pole frequencies and normalisation of IEC 61672-1 Annex E, computed once
/// from the defining quantities (not from the rounded published values).
struct Constants {
    f1: f64,
    f2: f64,
    f3: f64,
    f4: f64,
    /// Unnormalised A power response at 1 kHz (linear).
    a1000_power: f64,
    /// Unnormalised C power response at 1 kHz (linear).
    c1000_power: f64,
}

fn constants() -> &'static Constants {
    static C: OnceLock<Constants> = OnceLock::new();
    C.get_or_init(|| {
        // E.2: f_r = 1 kHz, f_L = 10^1.5 Hz, f_H = 10^3.9 Hz, D² = 1/2.
        let fr2 = 1e6_f64;
        let fl2 = 10f64.powf(3.0);
        let fh2 = 10f64.powf(7.8);
        let d = 0.5f64.sqrt();
        let c = fl2 * fh2;
        let b = (fr2 + c / fr2 - d * (fl2 + fh2)) / (1.0 - d);
        let disc = (b * b - 4.0 * c).sqrt();
        let f1 = ((-b - disc) / 2.0).sqrt();
        let f4 = ((-b + disc) / 2.0).sqrt();
        // E.3: f_A = 10^2.45 Hz.
        let fa = 10f64.powf(2.45);
        let s5 = 5f64.sqrt();
        let f2 = (3.0 - s5) / 2.0 * fa;
        let f3 = (3.0 + s5) / 2.0 * fa;
        let mut k = Constants {
            f1,
            f2,
            f3,
            f4,
            a1000_power: 1.0,
            c1000_power: 1.0,
        };
        k.a1000_power = raw_a_power(&k, 1000.0);
        k.c1000_power = raw_c_power(&k, 1000.0);
        k
    })
}

fn raw_c_power(k: &Constants, f: f64) -> f64 {
    let f2 = f * f;
    let r = k.f4 * k.f4 * f2 / ((f2 + k.f1 * k.f1) * (f2 + k.f4 * k.f4));
    r * r
}

fn raw_a_power(k: &Constants, f: f64) -> f64 {
    let f2 = f * f;
    let num = k.f4 * k.f4 * f2 * f2;
    let den1 = (f2 + k.f1 * k.f1) * (f2 + k.f4 * k.f4);
    num * num / (den1 * den1 * (f2 + k.f2 * k.f2) * (f2 + k.f3 * k.f3))
}

/// The four pole frequencies f₁, f₂, f₃, f₄ of IEC 61672-1 (Hz), computed
/// from eqs. (E.2)–(E.5); the standard rounds them to 20.60, 107.7, 737.9 and 12 194 Hz.
pub fn pole_frequencies_hz() -> [f64; 4] {
    let k = constants();
    [k.f1, k.f2, k.f3, k.f4]
}

/// The normalisation constant A₁₀₀₀ in dB (the standard gives −2.000 dB):
/// the unnormalised A response at 1 kHz, so that A(1 kHz) = 0 dB exactly.
pub fn a1000_db() -> f64 {
    10.0 * constants().a1000_power.log10()
}

/// The normalisation constant C₁₀₀₀ in dB (the standard gives −0.062 dB).
pub fn c1000_db() -> f64 {
    10.0 * constants().c1000_power.log10()
}

impl Weighting {
    /// Every weighting, A first.
    pub const ALL: [Weighting; 3] = [Weighting::A, Weighting::C, Weighting::Z];

    /// Power (energy) gain at frequency `f_hz` ≥ 0, linear: 10^{W(f)/10}.
    /// A and C give exactly 0 at 0 Hz.
    pub fn power_gain(self, f_hz: f64) -> f64 {
        let k = constants();
        match self {
            Weighting::A => raw_a_power(k, f_hz) / k.a1000_power,
            Weighting::C => raw_c_power(k, f_hz) / k.c1000_power,
            Weighting::Z => 1.0,
        }
    }

    /// Weighting W(f) in dB at frequency `f_hz` ≥ 0 (−∞ at 0 Hz for A and C).
    ///
    /// A(f) = 20 lg[f₄² f⁴ / ((f² + f₁²)(f² + f₂²)^½ (f² + f₃²)^½ (f² + f₄²))] − A₁₀₀₀,
    /// C(f) = 20 lg[f₄² f² / ((f² + f₁²)(f² + f₄²))] − C₁₀₀₀, Z(f) = 0.
    pub fn gain_db(self, f_hz: f64) -> f64 {
        match self {
            Weighting::Z => 0.0,
            _ => 10.0 * self.power_gain(f_hz).log10(),
        }
    }

    /// The weighting at the exact mid-band frequency of each band, dB.
    pub fn band_offsets_db(self, bands: &railnoise_core::BandSet) -> Vec<f64> {
        bands.iter().map(|b| self.gain_db(b.centre_hz)).collect()
    }

    /// A band spectrum weighted at the exact mid-band frequencies (the usual
    /// rule for band data, e.g. L_A = 10 lg Σ 10^{(L_i + A_i)/10}).
    pub fn apply(self, spectrum: &Spectrum) -> Result<Spectrum, PostError> {
        Ok(spectrum.with_offsets(&self.band_offsets_db(&spectrum.bands))?)
    }

    /// "A", "C" or "Z".
    pub fn label(self) -> &'static str {
        match self {
            Weighting::A => "A",
            Weighting::C => "C",
            Weighting::Z => "Z",
        }
    }
}

impl std::fmt::Display for Weighting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

impl std::str::FromStr for Weighting {
    type Err = PostError;

    /// "A", "C" or "Z", either case.
    fn from_str(s: &str) -> Result<Weighting, PostError> {
        match s.trim() {
            "A" | "a" => Ok(Weighting::A),
            "C" | "c" => Ok(Weighting::C),
            "Z" | "z" => Ok(Weighting::Z),
            other => Err(PostError::UnknownWeighting {
                value: other.to_string(),
            }),
        }
    }
}

/// IEC 61672-1:2013 Table 3, the design-goal weightings: (nominal frequency Hz, A dB, C dB).
/// The values are the Annex E formulas at the exact base-10 frequencies, rounded to 0.1 dB;
/// Z is 0 dB everywhere. The tests and `cargo xtask validate` compare [`Weighting`] with it.
pub const IEC_61672_TABLE_3: [(f64, f64, f64); 34] = [
    (10.0, -70.4, -14.3),
    (12.5, -63.4, -11.2),
    (16.0, -56.7, -8.5),
    (20.0, -50.5, -6.2),
    (25.0, -44.7, -4.4),
    (31.5, -39.4, -3.0),
    (40.0, -34.6, -2.0),
    (50.0, -30.2, -1.3),
    (63.0, -26.2, -0.8),
    (80.0, -22.5, -0.5),
    (100.0, -19.1, -0.3),
    (125.0, -16.1, -0.2),
    (160.0, -13.4, -0.1),
    (200.0, -10.9, 0.0),
    (250.0, -8.6, 0.0),
    (315.0, -6.6, 0.0),
    (400.0, -4.8, 0.0),
    (500.0, -3.2, 0.0),
    (630.0, -1.9, 0.0),
    (800.0, -0.8, 0.0),
    (1000.0, 0.0, 0.0),
    (1250.0, 0.6, 0.0),
    (1600.0, 1.0, -0.1),
    (2000.0, 1.2, -0.2),
    (2500.0, 1.3, -0.3),
    (3150.0, 1.2, -0.5),
    (4000.0, 1.0, -0.8),
    (5000.0, 0.5, -1.3),
    (6300.0, -0.1, -2.0),
    (8000.0, -1.1, -3.0),
    (10000.0, -2.5, -4.4),
    (12500.0, -4.3, -6.2),
    (16000.0, -6.6, -8.5),
    (20000.0, -9.3, -11.2),
];
