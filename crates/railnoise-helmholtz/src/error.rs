//! The crate's error type.

use thiserror::Error;

/// Errors of the acoustic solver. Each names the field, the value and what is
/// allowed, or the element, face, frequency or file concerned.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum HelmholtzError {
    /// A parameter lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// The parameter name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range, in words or interval notation.
        allowed: String,
    },
    /// The radial order of the infinite elements is not supported.
    #[error("infinite-element radial order {order} is not supported; allowed 1..={max}")]
    InfiniteElementOrder {
        /// Order asked for.
        order: usize,
        /// Largest order implemented.
        max: usize,
    },
    /// An element has a non-positive (or non-finite) Jacobian determinant.
    #[error("{kind} {index} is inverted or degenerate: Jacobian determinant {det:e} at a quadrature point")]
    InvertedElement {
        /// "cell", "face" or "infinite element".
        kind: &'static str,
        /// Index of the element in its list.
        index: usize,
        /// The determinant found.
        det: f64,
    },
    /// An infinite-element base face does not face away from the envelope's pole or axis.
    #[error("infinite-element base face {face}: its points must lie away from the envelope's pole/axis (distance {distance:e} m)")]
    EnvelopeGeometry {
        /// Face index.
        face: usize,
        /// Distance of the offending point from the pole or axis.
        distance: f64,
    },
    /// A named face set or region is missing from the mesh.
    #[error("mesh has no face set or region named {name:?}; available: {available}")]
    MissingRegion {
        /// Name asked for.
        name: String,
        /// Names present.
        available: String,
    },
    /// A point where the field is asked for lies in no element.
    #[error("point ({x}, {y}, {z}) lies outside the finite and infinite elements")]
    PointOutside {
        /// x, m.
        x: f64,
        /// y, m.
        y: f64,
        /// z, m.
        z: f64,
    },
    /// A Bessel/Hankel function evaluation failed (AMOS error code).
    #[error("Hankel function of order {order} at argument {argument} failed (AMOS ierr {code})")]
    Bessel {
        /// Order.
        order: f64,
        /// Real argument.
        argument: f64,
        /// AMOS error flag.
        code: i32,
    },
    /// The linear solve failed at one frequency.
    #[error("solve failed at {frequency_hz} Hz: {message}")]
    Solve {
        /// Frequency, Hz.
        frequency_hz: f64,
        /// The solver's message (names the likely cause).
        message: String,
    },
    /// Reading or writing a results file failed.
    #[error("{path}: {message}")]
    Io {
        /// File path.
        path: String,
        /// What went wrong (with the line number where known).
        message: String,
    },
    /// A lower-level railnoise error.
    #[error(transparent)]
    Core(#[from] railnoise_core::CoreError),
    /// An error of the FE machinery (element, quadrature, assembly, solver).
    #[error(transparent)]
    Fem(#[from] railnoise_fem::FemError),
    /// An error of the mesh crate (generator arguments, missing face set).
    #[error(transparent)]
    Mesh(#[from] railnoise_mesh::MeshError),
}

/// Check that `value` is finite and inside `[lo, hi]`.
pub(crate) fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, HelmholtzError> {
    railnoise_core::check_range(field, value, lo, hi).map_err(HelmholtzError::from_core)
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn check_positive(field: &str, value: f64) -> Result<f64, HelmholtzError> {
    railnoise_core::check_positive(field, value).map_err(HelmholtzError::from_core)
}

impl HelmholtzError {
    /// A core range check's error as this crate's `OutOfRange` (one definition of the
    /// checks, in `railnoise-core`; the variant callers match stays).
    pub(crate) fn from_core(e: railnoise_core::CoreError) -> Self {
        match e {
            railnoise_core::CoreError::OutOfRange {
                field,
                value,
                allowed,
            } => HelmholtzError::OutOfRange {
                field,
                value,
                allowed,
            },
            other => HelmholtzError::Core(other),
        }
    }
}
