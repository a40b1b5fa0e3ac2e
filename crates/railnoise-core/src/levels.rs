//! Decibel references.

use serde::{Deserialize, Serialize};

/// A physical quantity expressed in decibels, with its reference value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Quantity {
    /// Sound pressure, re 20 µPa (field quantity).
    SoundPressure,
    /// Sound power, re 1 pW (power quantity).
    SoundPower,
    /// Vibration velocity, re 1e-9 m/s (field quantity).
    Velocity,
    /// Vibration acceleration, re 1e-6 m/s² (field quantity).
    Acceleration,
    /// Roughness displacement, re 1 µm (field quantity).
    Roughness,
    /// Force, re 1 N (field quantity).
    Force,
}

impl Quantity {
    /// Reference value in SI units (Pa, W, m/s, m/s², m, N).
    pub fn reference(self) -> f64 {
        match self {
            Quantity::SoundPressure => 20e-6,
            Quantity::SoundPower => 1e-12,
            Quantity::Velocity => 1e-9,
            Quantity::Acceleration => 1e-6,
            Quantity::Roughness => 1e-6,
            Quantity::Force => 1.0,
        }
    }

    /// True for power-like quantities (level = 10 lg(W/W₀)).
    pub fn is_power(self) -> bool {
        matches!(self, Quantity::SoundPower)
    }

    /// The "energy" that adds incoherently: mean square for field
    /// quantities, the power itself for power quantities.
    /// Level from that energy.
    pub fn level_from_energy(self, energy: f64) -> f64 {
        let r = self.reference();
        let e0 = if self.is_power() { r } else { r * r };
        10.0 * (energy / e0).log10()
    }

    /// Energy (mean square or power) from a level in dB.
    pub fn energy_from_level(self, level_db: f64) -> f64 {
        let r = self.reference();
        let e0 = if self.is_power() { r } else { r * r };
        e0 * 10f64.powf(level_db / 10.0)
    }

    /// Level of an RMS value (field quantities) or of a power.
    pub fn level_from_rms(self, rms: f64) -> f64 {
        if self.is_power() {
            self.level_from_energy(rms)
        } else {
            self.level_from_energy(rms * rms)
        }
    }

    /// Level of a complex harmonic amplitude under e^{+iωt}: RMS = |X|/√2.
    pub fn level_from_amplitude(self, amplitude: f64) -> f64 {
        self.level_from_energy(0.5 * amplitude * amplitude)
    }

    /// Unit suffix for tables, e.g. "dB re 20 µPa".
    pub fn unit_label(self) -> &'static str {
        match self {
            Quantity::SoundPressure => "dB re 20 µPa",
            Quantity::SoundPower => "dB re 1 pW",
            Quantity::Velocity => "dB re 1e-9 m/s",
            Quantity::Acceleration => "dB re 1e-6 m/s²",
            Quantity::Roughness => "dB re 1 µm",
            Quantity::Force => "dB re 1 N",
        }
    }
}
