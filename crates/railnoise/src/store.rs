//! The artifact store, re-exported from [`railnoise_core::store`] (its home, so the library
//! crates store through it too): content-addressed by [`StageKey`], atomic writes, a lock per
//! folder, corruption detected and recomputed with a warning.

pub use railnoise_core::store::*;
