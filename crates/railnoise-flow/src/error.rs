use thiserror::Error;

/// Errors of the flow solver. Each names the field, the value and what is allowed.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FlowError {
    /// The run's interrupt flag ([`crate::RunOptions::interrupt`]) was raised: the run stopped
    /// after step `step` and wrote its checkpoint (when it has one).
    #[error("interrupted after step {step}; the checkpoint holds it")]
    Interrupted {
        /// The last step taken.
        step: u64,
    },
    /// A parameter outside its allowed range (or NaN).
    #[error("{field} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// The parameter's name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// A combination of settings that cannot work together.
    #[error("{field}: {message}")]
    Inconsistent {
        /// The setting at fault.
        field: String,
        /// Why.
        message: String,
    },
    /// The solution became NaN or grew beyond bounds. The solver state is the last good one.
    #[error(
        "flow blew up at step {step} (t = {time:.6e} s): {reason}; max |u| = {max_velocity:.3e} m/s, \
         CFL = {cfl:.3}; the solver keeps the state of step {last_good_step} (reduce dt or the CFL target)"
    )]
    BlowUp {
        /// Step at which the blow-up was detected.
        step: u64,
        /// Time of that step, s.
        time: f64,
        /// What was detected.
        reason: String,
        /// Largest velocity magnitude component seen, m/s (NaN if the field is NaN).
        max_velocity: f64,
        /// CFL number of the failed step.
        cfl: f64,
        /// The step whose state was restored.
        last_good_step: u64,
    },
    /// A file could not be read or written.
    #[error("{path}: cannot read or write")]
    Io {
        /// File path.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A checkpoint written for other inputs (another scenario, grid, viscosity, speed or
    /// program version) than the run that would resume from it.
    #[error(
        "checkpoint {path} was written for other inputs (another scenario, grid or program \
         version); remove it or write to another folder"
    )]
    CheckpointMismatch {
        /// File path.
        path: String,
        /// The key stored in the file.
        stored: String,
        /// The key of this run.
        expected: String,
    },
    /// A checkpoint that does not match the solver it is loaded into.
    #[error("checkpoint {path}: {message}")]
    Checkpoint {
        /// File path.
        path: String,
        /// What does not match.
        message: String,
    },
    /// An observer of the run (a stage fed by the snapshots, e.g. the Lighthill
    /// accumulator) failed; its own error is the source.
    #[error("{observer} failed")]
    Observer {
        /// Which observer, and at which step or file where known.
        observer: String,
        /// The observer's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// An error of the core vocabulary (a memory estimate above the limit).
    #[error(transparent)]
    Core(railnoise_core::CoreError),
}

// A range check's `OutOfRange` stays this crate's `OutOfRange`; other core errors are kept whole.
railnoise_core::impl_from_core_error!(FlowError);

/// The range checks are core's (one definition in the workspace); their `OutOfRange`
/// becomes this crate's through `From<CoreError>`.
pub(crate) use railnoise_core::{check_positive, check_range};
