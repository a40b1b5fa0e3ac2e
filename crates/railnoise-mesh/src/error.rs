use thiserror::Error;

use crate::cell::CellType;

/// Errors of the mesh crate. Each names what is wrong and where.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A memory estimate above the limit ([`railnoise_core::check_memory`]), made before a
    /// generator or reader allocates.
    #[error(transparent)]
    Core(#[from] railnoise_core::CoreError),
    /// An argument lies outside its allowed range (or is NaN/infinite).
    #[error("{field} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// The argument's name.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// A cell block's connectivity is not a multiple of the cell's node count.
    #[error("{block}: connectivity of {len} entries is not a multiple of {n} ({cell_type} cells)")]
    ConnectivityLength {
        /// Which block (region or face set name).
        block: String,
        /// The cell type.
        cell_type: CellType,
        /// Nodes per cell.
        n: usize,
        /// Length given.
        len: usize,
    },
    /// A cell refers to a node that does not exist.
    #[error("{block}: cell {cell} refers to node {node}, but the mesh has {n_nodes} nodes")]
    NodeIndexOutOfRange {
        /// Which block.
        block: String,
        /// Cell index inside the block.
        cell: usize,
        /// The bad node index.
        node: usize,
        /// Number of nodes.
        n_nodes: usize,
    },
    /// A node coordinate is NaN or infinite.
    #[error("node {node} has a non-finite coordinate {coords:?}")]
    NonFiniteNode {
        /// Node index.
        node: usize,
        /// Its coordinates.
        coords: [f64; 3],
    },
    /// A cell is inverted or degenerate.
    #[error("cell {cell} ({cell_type}, region `{region}`) has Jacobian {jacobian:e} (inverted or degenerate)")]
    BadCell {
        /// Global cell index.
        cell: usize,
        /// Its type.
        cell_type: CellType,
        /// Its region.
        region: String,
        /// The smallest Jacobian found on it.
        jacobian: f64,
    },
    /// No region, face set or node set of that name.
    #[error("no {kind} named `{name}`; available: {available}")]
    UnknownName {
        /// "region", "face set" or "node set".
        kind: String,
        /// The name asked for.
        name: String,
        /// The names present.
        available: String,
    },
    /// Two names or ids collide.
    #[error("{kind} `{name}` (id {id}) already exists")]
    DuplicateName {
        /// "region", "face set" or "node set".
        kind: String,
        /// The name.
        name: String,
        /// The id.
        id: u32,
    },
    /// A field's length does not match the mesh.
    #[error("field `{name}`: expected {expected} values (one per {per}), got {got}")]
    FieldLength {
        /// The field's name.
        name: String,
        /// Required length.
        expected: usize,
        /// Given length.
        got: usize,
        /// "node" or "cell".
        per: String,
    },
    /// A 2-D polygon cannot be meshed (self-intersecting, too few points, ...).
    #[error("polygon `{name}`: {message}")]
    BadPolygon {
        /// Which polygon.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// An operation needs cells of another dimension or type.
    #[error("{operation}: {message}")]
    Unsupported {
        /// What was attempted.
        operation: String,
        /// Why it cannot be done.
        message: String,
    },
    /// A malformed text file: the line number is 1-based.
    #[error("{file}:{line}: {message}")]
    Parse {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A malformed binary section, with the byte offset in the file.
    #[error("{file}: byte offset {offset}: {message}")]
    ParseBinary {
        /// File name.
        file: String,
        /// Byte offset from the start of the file.
        offset: usize,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

impl MeshError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        MeshError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, MeshError> {
    railnoise_core::check_positive(field, value).map_err(MeshError::from_core)
}

/// Check that `value` is finite and in `[lo, hi]`.
pub(crate) fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64, MeshError> {
    railnoise_core::check_range(field, value, lo, hi).map_err(MeshError::from_core)
}

/// Check a count is in `[lo, hi]`.
pub(crate) fn count(field: &str, value: usize, lo: usize, hi: usize) -> Result<usize, MeshError> {
    if value < lo || value > hi {
        return Err(MeshError::OutOfRange {
            field: field.into(),
            value: value as f64,
            allowed: format!("[{lo}, {hi}]"),
        });
    }
    Ok(value)
}

impl MeshError {
    /// A core range check's error as this crate's `OutOfRange` (one definition of the
    /// checks, in `railnoise-core`; the variant callers match stays).
    pub(crate) fn from_core(e: railnoise_core::CoreError) -> Self {
        match e {
            railnoise_core::CoreError::OutOfRange {
                field,
                value,
                allowed,
            } => MeshError::OutOfRange {
                field,
                value,
                allowed,
            },
            other => MeshError::Core(other),
        }
    }
}
