//! The crate's error type.

use thiserror::Error;

/// Errors of the coupling stage. Each names the option or face set, the value
/// and what is allowed; errors of the crates below are kept as sources.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CouplingError {
    /// A parameter lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {value} is out of range; allowed {allowed}")]
    OutOfRange {
        /// The option or parameter name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range, in words or interval notation.
        allowed: String,
    },
    /// A face set named for the coupling does not exist on one side.
    #[error("the {side} mesh has no face set {name:?}; available: {available}")]
    MissingFaceSet {
        /// "structure" or "air".
        side: &'static str,
        /// The name asked for.
        name: String,
        /// The face sets present.
        available: String,
    },
    /// The two sides of the interface do not describe the same surface: a
    /// point of one lies farther from the other than allowed.
    #[error(
        "interface {structure_set:?} (structure) / {air_set:?} (air) does not close: a {side}-side \
         point at ({x:.6}, {y:.6}, {z:.6}) m lies {gap:e} m from the other surface; allowed \
         {allowed:e} m ({ratio} × the local face size, option max_gap_ratio)"
    )]
    InterfaceGap {
        /// Structure face set.
        structure_set: String,
        /// Air face set.
        air_set: String,
        /// The side the offending point belongs to ("structure" or "air").
        side: &'static str,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
        /// Its z, m.
        z: f64,
        /// Its distance to the other surface, m.
        gap: f64,
        /// The largest distance allowed there, m.
        allowed: f64,
        /// The ratio used.
        ratio: f64,
    },
    /// Conforming (strong) coupling: an interface node of one side has no node
    /// of the other side at the same position.
    #[error(
        "conforming interface {structure_set:?} / {air_set:?}: {side} node {node} at ({x:.6}, \
         {y:.6}, {z:.6}) m has no partner node within {tolerance:e} m (strong coupling needs \
         coincident nodes; use the one-way transfer for non-conforming meshes)"
    )]
    NonConformingInterface {
        /// Structure face set.
        structure_set: String,
        /// Air face set.
        air_set: String,
        /// "structure" or "air".
        side: &'static str,
        /// The node without partner.
        node: usize,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
        /// Its z, m.
        z: f64,
        /// The matching tolerance, m.
        tolerance: f64,
    },
    /// A field given to the coupling has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    FieldLength {
        /// Which field.
        what: String,
        /// Length required.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// The transfer would need more memory than allowed.
    #[error(
        "{what} would need about {needed_gib:.2} GiB (limit {limit_gib:.1} GiB): coarsen the air \
         face set or split it"
    )]
    TooLarge {
        /// What would be allocated.
        what: String,
        /// Estimated need, GiB.
        needed_gib: f64,
        /// The limit, GiB.
        limit_gib: f64,
    },
    /// The partitioned (block Gauss–Seidel) fixed point of the strong coupling did not reach
    /// its tolerance: within `max_iterations`, or its change grows (a heavy fluid: the
    /// iteration diverges).
    #[error(
        "partitioned strong coupling did not converge: relative change {change:e} after \
         {iterations} iterations (tolerance {tolerance:e}, option max_iterations = \
         {max_iterations}, allowed 1..=1000){}",
        if *diverging {
            "; the change grows: the fluid loading is too heavy for the fixed point (use the \
             monolithic strong coupling on a conforming interface)"
        } else {
            ""
        }
    )]
    PartitionedNotConverged {
        /// Iterations done.
        iterations: usize,
        /// The option's value.
        max_iterations: usize,
        /// The last relative change.
        change: f64,
        /// The tolerance.
        tolerance: f64,
        /// Whether the change was growing (divergence) rather than converging too slowly.
        diverging: bool,
    },
    /// A mesh operation failed.
    #[error("mesh")]
    Mesh(#[from] railnoise_mesh::MeshError),
    /// A finite-element operation failed.
    #[error("finite elements")]
    Fem(#[from] railnoise_fem::FemError),
    /// The structural stage failed.
    #[error("structure")]
    Structure(#[from] railnoise_structure::StructureError),
    /// The acoustic stage failed.
    #[error("acoustics")]
    Helmholtz(#[from] railnoise_helmholtz::HelmholtzError),
    /// An error of the core vocabulary (a memory estimate above the limit).
    #[error(transparent)]
    Core(railnoise_core::CoreError),
}

/// The range check is core's (one definition in the workspace); its `OutOfRange`
/// becomes this crate's through `From<CoreError>`.
pub(crate) use railnoise_core::check_range;

// A range check's `OutOfRange` stays this crate's `OutOfRange`; other core errors are kept whole.
railnoise_core::impl_from_core_error!(CouplingError);
