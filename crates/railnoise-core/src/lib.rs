//! # railnoise-core: the shared vocabulary
//!
//! Every railnoise stage speaks in the types of this crate, and this crate
//! depends on no other stage.
//!
//! ## Conventions
//!
//! * **Time dependence e^{+iωt}.** A harmonic quantity is `Re{X e^{iωt}}`.
//!   Outgoing waves therefore go as `e^{−ikr}`, with `k = ω/c`; the time
//!   derivative is `iω`, so the Euler equation reads `∂p/∂n = −iωρ v_n`.
//! * **SI units** everywhere: m, s, kg, N, Pa, Hz. Angles in radians inside
//!   the library, in degrees only where a user types them.
//! * **Axes.** x along the track (direction of travel), y lateral from the
//!   track centre line towards the field side, z up; z = 0 at the top of the
//!   rail, y = 0 on the track centre line. A [`Receiver`] is given as
//!   (distance from the centre line, height above the rail top).
//! * **Levels** ([`Quantity`]): sound pressure re 20 µPa, sound power re 1 pW,
//!   velocity re 1e-9 m/s, acceleration re 1e-6 m/s², roughness re 1 µm,
//!   force re 1 N. Field quantities use 20 lg(x/x₀) of the RMS value, power
//!   uses 10 lg(W/W₀).
//! * **Bands** ([`BandSet`]): exact IEC 61260-1 base-10 fractional-octave bands,
//!   centre `f_m = 1000·G^{x/b}` with `G = 10^{3/10}` and edges
//!   `f_m·G^{∓1/(2b)}`; for thirds (`b = 3`) `f_m = 1000·10^{x/10}`.
//!   Nominal labels follow the standard's preferred numbers.
//! * **Complex numbers**: [`c64`] is `num_complex::Complex<f64>`, the same type
//!   as `faer::c64`, so values pass to the solvers without conversion.
//!
//! ## Stage-boundary traits
//!
//! * [`Receptance`]: complex point receptance a(f) in m/N (analytic track and
//!   wheel models, FE-extracted tables).
//! * [`RoughnessSpectrum`]: roughness level per 1/3-octave wavelength band, dB
//!   re 1 µm (standard tables, user CSV).
//! * [`ExactSolution`]: value and gradient of a complex field, for verification.
//!
//! `LinearSolver` and `AcousticSource` need sparse matrices and a DOF map, so
//! they live in `railnoise-fem`; `FlowObserver` needs the flow snapshot type,
//! so it lives in `railnoise-flow` (see `docs/architecture.md`).
//!
//! ## The artifact store
//!
//! [`store`] is the one resume format of every stage: an [`ArtifactStore`] folder holds each
//! result under a [`StageKey`] (the stage's name and a SHA-256 of its code version, the
//! canonical JSON of every input that made it, and the keys of the upstream artifacts it
//! read). Writes are atomic (temporary file, fsync, rename); every file carries its key and
//! the payload's SHA-256, so a corrupted file is detected, reported with a `tracing` warning,
//! moved aside and recomputed. It lives here so that the library crates (structure sweeps,
//! helmholtz sweeps) and the `railnoise` pipeline store through the same code.
//!
//! ## Current limitations
//!
//! * Only base-10 bands of 1/1 and 1/3 octave are provided (the standard also
//!   allows base 2 and other fractions).
//! * [`Air`] has no humidity or temperature model; absorption is a single
//!   user-given attenuation coefficient per band where a stage needs it.
//! * The store's `flock` is advisory and, on network file systems, only as good as the
//!   server's lock support; `ArtifactStore::contains` does not verify a file (a corrupted
//!   artifact counts as cached until it is read).

mod air;
mod bands;
mod error;
pub mod fmt;
mod levels;
pub mod memory;
mod receivers;
mod spectrum;
pub mod store;
mod traits;

pub use air::Air;
pub use bands::{Band, BandFraction, BandSet, NOMINAL_THIRD_OCTAVE_MANTISSAS};
pub use error::{CoreError, MemoryShortfall};
pub use fmt::Short;
pub use levels::Quantity;
pub use memory::check_memory;
pub use receivers::{Receiver, ReceiverSet};
pub use spectrum::Spectrum;
pub use store::{ArtifactStore, ContentHasher, StageKey, StoreError};
pub use traits::{ExactSolution, Receptance, RoughnessBand, RoughnessSpectrum};

/// Double-precision complex number; identical to `faer::c64`.
#[allow(non_camel_case_types)]
pub type c64 = num_complex::Complex<f64>;

/// `impl From<CoreError> for $error`: a range check's [`CoreError::OutOfRange`] becomes the
/// crate's own `OutOfRange { field, value, allowed }` (the variant its callers match), and
/// every other core error the crate's `Core(CoreError)`, kept whole as its source. With it
/// a crate calls [`check_range`], [`check_positive`], … directly with `?`: one definition of
/// the checks and of their conversion for every crate's error.
#[macro_export]
macro_rules! impl_from_core_error {
    ($error:ident) => {
        impl ::core::convert::From<$crate::CoreError> for $error {
            fn from(e: $crate::CoreError) -> Self {
                match e {
                    $crate::CoreError::OutOfRange {
                        field,
                        value,
                        allowed,
                    } => $error::OutOfRange {
                        field,
                        value,
                        allowed,
                    },
                    other => $error::Core(other),
                }
            }
        }
    };
}

/// Check that `value` is finite and inside `[lo, hi]`; the error names the field (the
/// option or key the user typed) and prints the numbers short. The one range check of the
/// workspace: every crate's `OutOfRange` comes from here (through `#[from] CoreError`).
pub fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64, CoreError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(CoreError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: format!("[{}, {}]", Short(lo), Short(hi)),
        });
    }
    Ok(value)
}

/// Check that `value` is finite and not negative; the error names the field.
pub fn check_non_negative(field: &str, value: f64) -> Result<f64, CoreError> {
    if !value.is_finite() || value < 0.0 {
        return Err(CoreError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: "[0, inf)".to_string(),
        });
    }
    Ok(value)
}

/// Check that `value` is finite, positive and at most `hi`; the error names the field.
pub fn check_positive_max(field: &str, value: f64, hi: f64) -> Result<f64, CoreError> {
    if !value.is_finite() || value <= 0.0 || value > hi {
        return Err(CoreError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: format!("(0, {}]", Short(hi)),
        });
    }
    Ok(value)
}

/// Check that `value` is a whole number in `[lo, hi]` (a count given as a float or an
/// integer option); the error names the field.
pub fn check_count(field: &str, value: f64, lo: u64, hi: u64) -> Result<u64, CoreError> {
    if !value.is_finite() || value.fract() != 0.0 || value < lo as f64 || value > hi as f64 {
        return Err(CoreError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: format!("whole numbers {lo}..={hi}"),
        });
    }
    Ok(value as u64)
}

/// Check that `value` is finite and strictly positive; the error names the field.
pub fn check_positive(field: &str, value: f64) -> Result<f64, CoreError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(CoreError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: "(0, inf)".to_string(),
        });
    }
    Ok(value)
}

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
