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
    /// The factorisation or solve of the system failed at one frequency; the solver's
    /// error (which names the likely cause) is the source.
    #[error("solve failed at {frequency_hz} Hz ({system})")]
    SolverFailed {
        /// Frequency, Hz (NaN where the caller gives a wavenumber instead).
        frequency_hz: f64,
        /// Which system: "3-D model", or the reduced model's wavenumber and order.
        system: String,
        /// The solver's error (boxed: keeps the crate's error small).
        #[source]
        source: Box<railnoise_fem::FemError>,
    },
    /// Reading or writing a results file failed.
    #[error("{path}: cannot read or write")]
    Io {
        /// File path.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A results file that was read but holds a malformed line.
    #[error("{path}: {message}")]
    Parse {
        /// File path.
        path: String,
        /// What is wrong, starting with `line N`.
        message: String,
    },
    /// A lower-level railnoise error.
    #[error(transparent)]
    Core(railnoise_core::CoreError),
    /// An error of the FE machinery (element, quadrature, assembly, solver).
    #[error(transparent)]
    Fem(#[from] railnoise_fem::FemError),
    /// A source's load vector failed.
    #[error("acoustic source")]
    Source(#[from] railnoise_fem::SourceError),
    /// An error of the mesh crate (generator arguments, missing face set).
    #[error(transparent)]
    Mesh(#[from] railnoise_mesh::MeshError),
    /// The artifact store of a sweep failed (`railnoise_core::store`).
    #[error("sweep results store")]
    Store(#[from] railnoise_core::StoreError),
}

/// The range checks are core's (one definition in the workspace); their `OutOfRange`
/// becomes this crate's through `From<CoreError>`.
pub(crate) use railnoise_core::{check_positive, check_range};

// A range check's `OutOfRange` stays this crate's `OutOfRange`; other core errors are kept whole.
railnoise_core::impl_from_core_error!(HelmholtzError);
