use thiserror::Error;

/// Errors reading, validating or running a scenario.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read")]
    Io {
        /// File path.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax error, unknown key or wrong type (the message names the key, line and column).
    #[error("{file}: {message}")]
    Parse {
        /// File path.
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A number outside its allowed range.
    #[error("{key} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// Dotted TOML key, e.g. `wheel.diameter`.
        key: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// A string that is not one of the allowed choices.
    #[error("{key} = \"{value}\" is not allowed; choose one of: {allowed}")]
    UnknownChoice {
        /// Dotted TOML key.
        key: String,
        /// The value given.
        value: String,
        /// The allowed values.
        allowed: String,
    },
    /// A value of the wrong kind where a table belongs (serde alone would accept an array
    /// for a table).
    #[error("{file}: {key} must be {expected}, not {found}")]
    WrongKind {
        /// File path.
        file: String,
        /// Dotted TOML key.
        key: String,
        /// "a table", "an array of tables".
        expected: String,
        /// The kind given.
        found: String,
    },
    /// Two entries with the same name where names identify them.
    #[error("{key}: the name {name} is used twice; names must be unique")]
    DuplicateName {
        /// Dotted TOML key of the second entry.
        key: String,
        /// The name (quoted).
        name: String,
    },
    /// A text field that cannot be used as a name.
    #[error("{key} = {value} is not allowed: {reason}")]
    BadText {
        /// Dotted TOML key.
        key: String,
        /// The value (quoted, escaped).
        value: String,
        /// Why.
        reason: String,
    },
    /// An error from the core vocabulary.
    #[error(transparent)]
    Core(#[from] railnoise_core::CoreError),
}

impl ScenarioError {
    /// A core range check's error with the TOML key.
    pub(crate) fn from_core(e: railnoise_core::CoreError) -> Self {
        match e {
            railnoise_core::CoreError::OutOfRange {
                field,
                value,
                allowed,
            } => ScenarioError::OutOfRange {
                key: field,
                value,
                allowed,
            },
            other => ScenarioError::Core(other),
        }
    }
}
