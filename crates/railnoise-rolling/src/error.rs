//! Errors of the rolling-noise crate. Each names the field, the value and the allowed range.

use thiserror::Error;

/// Errors of `railnoise-rolling`.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RollingError {
    /// A parameter lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// The parameter name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// The train speed is zero, negative or not finite.
    #[error("speed = {value} m/s is not allowed; the speed must be finite and > 0")]
    NonPositiveSpeed {
        /// The speed given, m/s.
        value: f64,
    },
    /// A roughness CSV line that cannot be read.
    #[error("{file}:{line}: {message}")]
    RoughnessCsv {
        /// File name (or the embedded table's name).
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file (a user roughness CSV) that cannot be read.
    #[error("{path}: cannot read")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A wheel mode table line that cannot be read.
    #[error("wheel mode table {file}:{line}: {message}")]
    ModeTable {
        /// File name (or the embedded table's name).
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A roughness spectrum with no band.
    #[error("roughness spectrum `{name}` has no band")]
    EmptyRoughness {
        /// Spectrum name.
        name: String,
    },
    /// A name that is not one of the built-in tables or models.
    #[error("{field} = \"{value}\" is not known; choose one of: {allowed}")]
    UnknownName {
        /// The field.
        field: String,
        /// The value given.
        value: String,
        /// The allowed names.
        allowed: String,
    },
    /// A frequency the model cannot evaluate.
    #[error("frequency {} Hz is out of range for {model}; allowed {allowed}", railnoise_core::Short(*frequency_hz))]
    BadFrequency {
        /// The model.
        model: String,
        /// The frequency given, Hz.
        frequency_hz: f64,
        /// Allowed range.
        allowed: String,
    },
    /// The linear system of the discretely supported track is singular at this frequency.
    #[error("singular support system at {frequency_hz} Hz (support {support})")]
    SingularSupports {
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Index of the pivot that vanished.
        support: usize,
    },
    /// A special function failed (argument outside its domain).
    #[error("Bessel function failed for argument {argument} (error code {code})")]
    Bessel {
        /// The argument.
        argument: f64,
        /// The library's error code.
        code: i32,
    },
    /// An error from the core vocabulary.
    #[error(transparent)]
    Core(#[from] railnoise_core::CoreError),
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, RollingError>;

/// Check that `value` is finite and > 0.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64> {
    railnoise_core::check_positive(field, value).map_err(RollingError::from_core)
}

/// Check that `value` is finite and >= 0.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<f64> {
    railnoise_core::check_non_negative(field, value).map_err(RollingError::from_core)
}

/// Check that the speed is finite and > 0.
pub(crate) fn speed(v: f64) -> Result<f64> {
    if !v.is_finite() || v <= 0.0 {
        return Err(RollingError::NonPositiveSpeed { value: v });
    }
    Ok(v)
}

impl RollingError {
    /// A core range check's error as this crate's `OutOfRange` (one definition of the
    /// checks, in `railnoise-core`; the variant callers match stays).
    pub(crate) fn from_core(e: railnoise_core::CoreError) -> Self {
        match e {
            railnoise_core::CoreError::OutOfRange {
                field,
                value,
                allowed,
            } => RollingError::OutOfRange {
                field,
                value,
                allowed,
            },
            other => RollingError::Core(other),
        }
    }
}
