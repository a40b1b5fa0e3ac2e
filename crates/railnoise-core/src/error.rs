use thiserror::Error;

/// Errors of the core vocabulary. Each names the offending field and value.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CoreError {
    /// A number lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {} is out of range; allowed {allowed}", crate::Short(*value))]
    OutOfRange {
        /// The field or argument name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range, in words or interval notation.
        allowed: String,
    },
    /// A band range that contains no band.
    #[error("no {fraction} band has its centre in [{from_hz} Hz, {to_hz} Hz]")]
    EmptyBandRange {
        /// "1/3-octave" or "octave".
        fraction: String,
        /// Lower frequency asked for, Hz.
        from_hz: f64,
        /// Upper frequency asked for, Hz.
        to_hz: f64,
    },
    /// Two sequences that must have equal length do not.
    #[error("{what}: expected {expected} values, got {got}")]
    LengthMismatch {
        /// What was being combined.
        what: String,
        /// Length required.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// Spectra on different band sets cannot be combined band by band.
    #[error("band sets differ: {left} vs {right}")]
    BandSetMismatch {
        /// Description of the first band set.
        left: String,
        /// Description of the second band set.
        right: String,
    },
    /// A level in a quantity that cannot be combined with another.
    #[error("quantities differ: {left:?} vs {right:?}")]
    QuantityMismatch {
        /// First quantity.
        left: crate::Quantity,
        /// Second quantity.
        right: crate::Quantity,
    },
    /// A request that needs more memory than the limit allows (boxed: keeps every
    /// crate's error small).
    #[error(
        "{} needs about {} but {} are available ({}); use {}, or raise the limit with \
         --max-memory / RAILNOISE_MAX_MEMORY",
        .0.what, .0.needed, .0.available, .0.limit_from, .0.change
    )]
    InsufficientMemory(Box<MemoryShortfall>),
    /// A memory size that cannot be read.
    #[error(
        "memory size {text} is not a size; give bytes or a number with k, M, G or T (e.g. 8G)"
    )]
    BadSize {
        /// The text given (quoted).
        text: String,
    },
}

/// What [`CoreError::InsufficientMemory`] reports.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryShortfall {
    /// What would be allocated.
    pub what: String,
    /// Estimated bytes, printed short.
    pub needed: String,
    /// The limit, printed short.
    pub available: String,
    /// Where the limit comes from.
    pub limit_from: String,
    /// The option that makes the request smaller.
    pub change: String,
}
