use thiserror::Error;

/// Errors of the structural solvers and models. Each names the field or
/// object, the value and what was allowed or expected.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StructureError {
    /// A number lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// The field or argument name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range, in words or interval notation.
        allowed: String,
    },
    /// Vectors or matrices whose sizes do not fit together.
    #[error("{what}: expected size {expected}, got {got}")]
    DimensionMismatch {
        /// What was being combined.
        what: String,
        /// Size required.
        expected: usize,
        /// Size given.
        got: usize,
    },
    /// A factorisation failed or produced a non-finite solution.
    #[error(
        "{what} is singular or not positive definite ({detail}); likely cause: a floating body, \
         a missing constraint or a zero mass"
    )]
    Singular {
        /// Which matrix (e.g. "Newmark effective stiffness").
        what: String,
        /// What the factorisation reported.
        detail: String,
    },
    /// An iteration did not converge.
    #[error("{what} did not converge after {iterations} iterations: {detail}")]
    NotConverged {
        /// Which iteration.
        what: String,
        /// Iterations done.
        iterations: usize,
        /// Residual or other detail.
        detail: String,
    },
    /// A node, DOF or face-set reference that does not exist.
    #[error("{what} {index} does not exist; the model has {count}")]
    BadIndex {
        /// What was referenced ("node", "DOF", ...).
        what: String,
        /// The index given.
        index: usize,
        /// How many exist.
        count: usize,
    },
    /// A named region or face set the model needs is missing.
    #[error("{what} \"{name}\" not found; available: {available}")]
    MissingName {
        /// What kind of name ("face set", "region").
        what: String,
        /// The name asked for.
        name: String,
        /// The names that exist.
        available: String,
    },
    /// An element with a non-positive Jacobian (inverted or degenerate).
    #[error("element {element} is inverted or degenerate (det J = {det_j:e})")]
    InvertedElement {
        /// Element index.
        element: usize,
        /// Jacobian determinant found.
        det_j: f64,
    },
    /// A fastener spring count the pad's footprint cannot host.
    #[error(
        "fastener.springs = {count} cannot be placed on the pad footprint's {vertices} vertices: \
         {reason}; allowed [1, {vertices}] on distinct vertices"
    )]
    FastenerSprings {
        /// The springs asked for.
        count: usize,
        /// Vertices of one pad's footprint.
        vertices: usize,
        /// Why they do not fit.
        reason: String,
    },
    /// The end faces of a periodic cell do not match: a node of one face
    /// has no partner at the same (y, z) on the other, or a DOF is
    /// constrained on one face only.
    #[error(
        "periodic cell end faces do not match at node {node} (x = {}, y = {}, z = {}): {reason}",
        position[0], position[1], position[2]
    )]
    PeriodicFaces {
        /// The node (or reduced DOF) concerned.
        node: usize,
        /// Its position, m.
        position: [f64; 3],
        /// What does not match.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{file}: {message}")]
    Io {
        /// File path.
        file: String,
        /// The operating system's or parser's message.
        message: String,
    },
    /// An error from the FE layer (assembly, quadrature, constraints, solver).
    #[error("FE layer: {0}")]
    Fem(#[source] railnoise_fem::FemError),
    /// An error from the mesh layer (generation, reading), as its message.
    #[error("mesh: {0}")]
    Mesh(String),
    /// An error from the core vocabulary.
    #[error(transparent)]
    Core(#[from] railnoise_core::CoreError),
}

/// Check that `value` is finite and in `[lo, hi]`.
pub(crate) fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, StructureError> {
    railnoise_core::check_range(field, value, lo, hi).map_err(StructureError::from_core)
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn check_positive(field: &str, value: f64) -> Result<f64, StructureError> {
    railnoise_core::check_positive(field, value).map_err(StructureError::from_core)
}

/// Check that `value` is finite and non-negative.
pub(crate) fn check_non_negative(field: &str, value: f64) -> Result<f64, StructureError> {
    railnoise_core::check_non_negative(field, value).map_err(StructureError::from_core)
}

pub(crate) fn check_len(what: &str, expected: usize, got: usize) -> Result<(), StructureError> {
    if expected != got {
        return Err(StructureError::DimensionMismatch {
            what: what.into(),
            expected,
            got,
        });
    }
    Ok(())
}

/// fem's errors: an inverted element and an unknown region or face-set name
/// become this crate's own variants (callers match them); every other error
/// is kept whole as the source of [`StructureError::Fem`].
impl From<railnoise_fem::FemError> for StructureError {
    fn from(e: railnoise_fem::FemError) -> Self {
        use railnoise_fem::FemError as F;
        match e {
            F::InvertedElement { element, det, .. } => StructureError::InvertedElement {
                element,
                det_j: det,
            },
            F::UnknownName {
                kind,
                name,
                available,
            } => StructureError::MissingName {
                what: kind,
                name,
                available,
            },
            other => StructureError::Fem(other),
        }
    }
}

impl StructureError {
    /// A core range check's error as this crate's `OutOfRange` (one definition of the
    /// checks, in `railnoise-core`; the variant callers match stays).
    pub(crate) fn from_core(e: railnoise_core::CoreError) -> Self {
        match e {
            railnoise_core::CoreError::OutOfRange {
                field,
                value,
                allowed,
            } => StructureError::OutOfRange {
                field,
                value,
                allowed,
            },
            other => StructureError::Core(other),
        }
    }
}
