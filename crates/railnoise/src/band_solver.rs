//! The seam between the acoustic domain of one band and the sources that load it.
//!
//! The seed computes rolling and aerodynamic noise in the *same* acoustic FE domain (§3.1.2).
//! Per 1/3-octave band the FE chain builds (or reuses) an acoustic model, factorises its
//! operator once at the band's centre frequency, and solves every right-hand side of the band
//! against that factorisation:
//! - rolling: one right-hand side per radiating component (rail, wheel, slab), so their
//!   contributions and their sum come from one factorisation;
//! - aero: one right-hand side per DFT bin and Welch block of the Lighthill source.
//!
//! A source evaluated at its own angular frequency `omega` (a bin inside the band) against the
//! operator of the band centre is an approximation; the aero chain measures it against per-bin
//! factorisations.
//!
//! Implemented by the FE chain's per-band domain (and by simple verification domains); used by
//! the rolling and aero stages, which know nothing of how the band is meshed or factorised.

use railnoise_core::{c64, Receiver};
use railnoise_fem::AcousticSource;

use crate::pipeline::PipelineError;

/// One right-hand side of a band: a source evaluated at angular frequency `omega` (rad/s).
pub struct BandRhs<'a> {
    /// Angular frequency at which the source is evaluated, rad/s.
    pub omega: f64,
    /// The source.
    pub source: &'a dyn AcousticSource,
}

/// Complex receiver pressures (Pa, e^{+iωt}) of one right-hand side, in the order of
/// [`BandSolver::receivers`].
pub type ReceiverPressures = Vec<c64>;

/// An acoustic domain that solves many right-hand sides per band with one factorisation.
pub trait BandSolver {
    /// The receivers every solve reports, in order.
    fn receivers(&self) -> &[Receiver];

    /// Solve, with the operator of the band centred at `band_hz` (factorised once), every
    /// right-hand side in `rhs`; return, per right-hand side, the receiver pressures.
    fn solve_band(
        &mut self,
        band_hz: f64,
        rhs: &[BandRhs<'_>],
    ) -> Result<Vec<ReceiverPressures>, PipelineError>;
}
