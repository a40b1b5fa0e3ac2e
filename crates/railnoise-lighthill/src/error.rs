//! The crate's error type.

use thiserror::Error;

/// Errors of the Lighthill stage. Each names the option, the value and what is allowed,
/// and keeps the source error of the crate it came from.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LighthillError {
    /// A parameter lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {value} is out of range; allowed {allowed}")]
    OutOfRange {
        /// The option's name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// Settings that cannot work together.
    #[error("{field}: {message}")]
    Inconsistent {
        /// The setting at fault.
        field: String,
        /// Why.
        message: String,
    },
    /// A buffer would exceed the memory limit.
    #[error(
        "{what} needs {needed_bytes} bytes, above the limit of {limit_bytes} bytes \
         (reduce the source region, the number of bins or the number of Welch blocks)"
    )]
    Memory {
        /// What would be allocated.
        what: String,
        /// Bytes needed.
        needed_bytes: u64,
        /// The limit.
        limit_bytes: u64,
    },
    /// A file could not be read.
    #[error("cannot read {path}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file of an external LES is malformed.
    #[error("{path}:{line}: expected {expected}, found {found}")]
    Parse {
        /// The file.
        path: String,
        /// Line (1-based; 0 when unknown).
        line: usize,
        /// What the reader expected.
        expected: String,
        /// What it found.
        found: String,
    },
    /// A valid input this reader does not support.
    #[error("{path}: {what} are not supported; {hint}")]
    Unsupported {
        /// The file.
        path: String,
        /// What is not supported.
        what: String,
        /// How to get a supported file.
        hint: String,
    },
    /// From the finite-element layer.
    #[error("finite elements")]
    Fem(#[from] railnoise_fem::FemError),
    /// A source's load vector failed.
    #[error("acoustic source")]
    Source(#[from] railnoise_fem::SourceError),
    /// From the acoustic solver.
    #[error("acoustic solver")]
    Helmholtz(#[from] railnoise_helmholtz::HelmholtzError),
    /// From the mesh generators.
    #[error("mesh")]
    Mesh(#[from] railnoise_mesh::MeshError),
    /// From the flow solver.
    #[error("flow")]
    Flow(#[from] railnoise_flow::FlowError),
    /// An error of the core vocabulary (a memory estimate above the limit).
    #[error(transparent)]
    Core(railnoise_core::CoreError),
}

/// The range check is core's (one definition in the workspace); its `OutOfRange`
/// becomes this crate's through `From<CoreError>`.
pub(crate) use railnoise_core::check_range;

// A range check's `OutOfRange` stays this crate's `OutOfRange`; other core errors are kept whole.
railnoise_core::impl_from_core_error!(LighthillError);
