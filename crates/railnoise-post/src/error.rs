use thiserror::Error;

/// Errors of the post-processing stage. Each names the argument, the value
/// given and what is allowed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum PostError {
    /// The time series is shorter than one analysis block.
    #[error("{samples} samples are too few for a block of {block}; give at least {block} samples or a shorter block")]
    TooFewSamples {
        /// Number of samples given.
        samples: usize,
        /// Block (segment) length asked for.
        block: usize,
    },
    /// A block too short to hold a spectrum.
    #[error("block = {block} samples is too short; allowed >= 2")]
    BlockTooShort {
        /// Block length asked for.
        block: usize,
    },
    /// Sample rate zero, negative or not finite.
    #[error("sample rate = {value} Hz is out of range; allowed (0, inf)")]
    InvalidSampleRate {
        /// The sample rate given, Hz.
        value: f64,
    },
    /// A NaN or infinite sample in a time series.
    #[error("sample {index} is {value}; every sample must be a finite number")]
    NonFiniteSample {
        /// 0-based position in the series.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// Segment overlap outside [0, 1).
    #[error("overlap = {value} is out of range; allowed [0, 1)")]
    OverlapOutOfRange {
        /// The overlap fraction given.
        value: f64,
    },
    /// Narrowband bin width zero, negative or not finite.
    #[error("bin width df = {value} Hz is out of range; allowed (0, inf)")]
    InvalidBinWidth {
        /// The bin width given, Hz.
        value: f64,
    },
    /// A negative, NaN or infinite value in a narrowband spectrum.
    #[error("narrowband value [{index}] = {value} is out of range; allowed [0, inf)")]
    InvalidNarrowbandValue {
        /// 0-based bin index.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A narrowband spectrum with no bins, or a level list with no levels.
    #[error("{what} is empty; give at least one value")]
    Empty {
        /// What was empty.
        what: String,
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
    /// A number outside its allowed range (levels, durations, angles).
    #[error("{field} = {value} is out of range; allowed {allowed}")]
    OutOfRange {
        /// The field or argument, with its index where there is one.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// A receiver set used for directivity that is not an arc.
    #[error(
        "receiver set `{name}` has no arc angles; directivity needs a set made by ReceiverSet::arc"
    )]
    NotAnArc {
        /// Name of the receiver set.
        name: String,
    },
    /// Bands that reach above the Nyquist frequency of the sampled signal.
    #[error("band {label} Hz reaches {upper_hz:.1} Hz, above the Nyquist frequency {nyquist_hz} Hz (sample rate {sample_rate_hz} Hz); lower the top band or raise the sample rate")]
    AboveNyquist {
        /// Nominal label of the offending band.
        label: String,
        /// Its upper edge, Hz.
        upper_hz: f64,
        /// Half the sample rate, Hz.
        nyquist_hz: f64,
        /// The sample rate, Hz.
        sample_rate_hz: f64,
    },
    /// A weighting name that is not A, C or Z.
    #[error("weighting \"{value}\" is unknown; choose one of: A, C, Z")]
    UnknownWeighting {
        /// The name given.
        value: String,
    },
    /// A time-series CSV that cannot be read strictly (the message names the line).
    #[error("{file}: {message}")]
    Csv {
        /// File name.
        file: String,
        /// What is wrong, with the line number where there is one.
        message: String,
    },
    /// An error from the core vocabulary (band sets, spectra).
    #[error(transparent)]
    Core(#[from] railnoise_core::CoreError),
}
