use thiserror::Error;

/// Errors of the structural solvers and models. Each names the field or
/// object, the value and what was allowed or expected.
#[derive(Debug, Error)]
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
        /// What was found, in a few words.
        detail: String,
        /// The FE solver's error, kept whole, when the solver found it.
        #[source]
        source: Option<Box<railnoise_fem::FemError>>,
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
    #[error("{file}: cannot read or write")]
    Io {
        /// File path.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file that was read but does not hold what it must (malformed line, a store
    /// written for another model).
    #[error("{file}: {message}")]
    BadFile {
        /// File path.
        file: String,
        /// What is wrong, with the line where known.
        message: String,
    },
    /// A request the code path cannot serve (an element kind it does not take, a method
    /// without its model).
    #[error("{what}")]
    Unsupported {
        /// What was asked for, and what to give instead.
        what: String,
    },
    /// An error from the FE layer (assembly, quadrature, solver), kept whole.
    #[error("FE layer")]
    Fem(#[source] railnoise_fem::FemError),
    /// An error from the mesh layer (generators, readers, face sets), kept whole.
    #[error("mesh")]
    Mesh(#[from] railnoise_mesh::MeshError),
    /// An error from the core vocabulary.
    #[error(transparent)]
    Core(railnoise_core::CoreError),
    /// The artifact store of a sweep failed (`railnoise_core::store`).
    #[error("sweep store")]
    Store(#[from] railnoise_core::StoreError),
}

/// The range checks are core's (one definition in the workspace); their `OutOfRange`
/// becomes this crate's through `From<CoreError>`.
pub(crate) use railnoise_core::{check_non_negative, check_positive, check_range};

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

// A range check's `OutOfRange` stays this crate's `OutOfRange`; other core errors are kept whole.
railnoise_core::impl_from_core_error!(StructureError);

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
