//! The small traits that join stages.

use serde::{Deserialize, Serialize};

use crate::{c64, CoreError};

/// Complex point receptance (displacement over force) a(f), m/N, under e^{+iωt}.
///
/// Implemented by the analytic track and wheel models and by tables extracted
/// from FE models. The wheel–rail force is `p = R/(a_w + a_r + a_c)`.
pub trait Receptance: Send + Sync {
    /// Receptance at `frequency_hz`; an error if the frequency is outside the model's range.
    fn receptance(&self, frequency_hz: f64) -> Result<c64, CoreError>;

    /// Short name for tables and plots.
    fn name(&self) -> String {
        "receptance".into()
    }
}

/// A borrowed receptance is one: a model that owns its bodies can lend them
/// (`&*boxed as &dyn Receptance`) to code that takes `Box<dyn Receptance + '_>`.
impl<T: Receptance + ?Sized> Receptance for &T {
    fn receptance(&self, frequency_hz: f64) -> Result<c64, CoreError> {
        (**self).receptance(frequency_hz)
    }

    fn name(&self) -> String {
        (**self).name()
    }
}

/// One 1/3-octave wavelength band of a roughness spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RoughnessBand {
    /// Centre wavelength, m.
    pub wavelength_m: f64,
    /// Roughness level, dB re 1 µm.
    pub level_db: f64,
}

/// Roughness level per 1/3-octave wavelength band, dB re 1 µm.
pub trait RoughnessSpectrum: Send + Sync {
    /// The bands, longest wavelength first.
    fn bands(&self) -> Vec<RoughnessBand>;

    /// Short name for tables and reports.
    fn name(&self) -> String {
        "roughness".into()
    }
}

/// A closed-form complex field for verification: value and gradient at a point.
pub trait ExactSolution: Send + Sync {
    /// Field value at `x` (SI units of the field).
    fn value(&self, x: [f64; 3]) -> c64;
    /// Gradient at `x`, per metre.
    fn gradient(&self, x: [f64; 3]) -> [c64; 3];
}
