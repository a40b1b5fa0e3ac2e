use thiserror::Error;

/// Errors of the finite-element layer. Each names what was wrong, the value,
/// and where (element, DOF, file) when that is known.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FemError {
    /// A number lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// The field or argument name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// An element whose isoparametric map is inverted or degenerate.
    #[error(
        "element {element} ({element_type}) is inverted or degenerate: det J = {det:e} at \
         quadrature point {point} (must be > 0; check the node order and coordinates)"
    )]
    InvertedElement {
        /// Global element index (in the FE space's numbering, block by block).
        element: usize,
        /// Element type name.
        element_type: String,
        /// The Jacobian determinant found.
        det: f64,
        /// Index of the quadrature point where it was found.
        point: usize,
    },
    /// An element type not supported in this context.
    #[error("element type {element_type} is not supported here: {reason}")]
    UnsupportedElement {
        /// Element type name.
        element_type: String,
        /// Why.
        reason: String,
    },
    /// Sizes that must agree do not.
    #[error("{what}: expected {expected}, got {got}")]
    SizeMismatch {
        /// What was being checked.
        what: String,
        /// Size required.
        expected: usize,
        /// Size given.
        got: usize,
    },
    /// A node or DOF index outside its range.
    #[error("{what} index {index} is out of range (there are {len})")]
    IndexOutOfRange {
        /// What kind of index.
        what: String,
        /// The index given.
        index: usize,
        /// The number of items.
        len: usize,
    },
    /// A named region or face set that does not exist.
    #[error("no {kind} named {name:?}; available: {available}")]
    UnknownName {
        /// "face set" or "region".
        kind: String,
        /// The name asked for.
        name: String,
        /// The names that exist.
        available: String,
    },
    /// A non-finite number (NaN or ±∞) in input data.
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite {
        /// What was being checked.
        what: String,
        /// Index of the first bad entry.
        index: usize,
    },
    /// An inconsistent constraint set.
    #[error("constraint on DOF {dof}: {reason}")]
    Constraint {
        /// The constrained DOF.
        dof: usize,
        /// What is wrong.
        reason: String,
    },
    /// A matrix whose sparsity pattern differs from the one analysed.
    #[error("matrix pattern differs from the analysed one: {reason}")]
    PatternMismatch {
        /// How it differs.
        reason: String,
    },
    /// `factorise` was not called before `solve`.
    #[error("the solver has no numeric factorisation yet; call factorise() first")]
    NotFactorised,
    /// A singular or numerically singular system.
    #[error(
        "the system matrix (n = {n}) is singular or too ill-conditioned to solve: {detail}. \
         Likely cause: a floating body (a rigid-body or constant mode left free) or a missing \
         Dirichlet/support constraint"
    )]
    SingularSystem {
        /// Matrix dimension.
        n: usize,
        /// What was observed (zero pivot, error growth of the probe solve, …).
        detail: String,
    },
    /// Cholesky met a non-positive pivot.
    #[error(
        "the matrix is not symmetric positive definite (Cholesky pivot {pivot} is not > 0): \
         a floating body or missing constraint makes it singular; an indefinite or complex \
         non-Hermitian system needs the LU solver instead"
    )]
    NotPositiveDefinite {
        /// Index (in the fill-reducing order) of the failing pivot.
        pivot: usize,
    },
    /// A failure inside faer (allocation, index overflow).
    #[error("sparse linear algebra failed: {0}")]
    Backend(String),
    /// MUMPS returned a negative INFOG(1) (feature `mumps`).
    #[error("MUMPS {phase} failed: INFOG(1) = {code} ({meaning}), INFOG(2) = {detail}")]
    Mumps {
        /// The phase: analysis, factorisation, solve, MPI initialisation.
        phase: String,
        /// INFOG(1) (or the MPI error code).
        code: i32,
        /// INFOG(2): the detail MUMPS gives with the code.
        detail: i32,
        /// MUMPS's meaning of the code.
        meaning: String,
    },
    /// An option value whose backend is not compiled into this build.
    #[error("{option} = {value:?} needs railnoise built with the `{feature}` feature: {how}")]
    FeatureDisabled {
        /// The option.
        option: String,
        /// The value chosen.
        value: String,
        /// The Cargo feature that provides it.
        feature: String,
        /// How to enable it.
        how: String,
    },
    /// The mesh failed its structural check.
    #[error("mesh")]
    Mesh(#[source] railnoise_mesh::MeshError),
    /// File input/output.
    #[error("{path}: cannot read or write")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file that was read but is not what it must be (a Matrix Market line that
    /// does not parse); `path` is `file:line`.
    #[error("{path}: {message}")]
    Parse {
        /// The file and line, `file:line`.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A memory estimate above the limit (or another core-vocabulary error).
    #[error(transparent)]
    Core(#[from] railnoise_core::CoreError),
}
