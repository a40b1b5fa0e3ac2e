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
use railnoise_fem::FeSpace;

use crate::pipeline::PipelineError;

/// One right-hand side of a band: a source evaluated at angular frequency `omega` (rad/s);
/// the acoustic model's own [`railnoise_helmholtz::model::SourceRhs`], which
/// [`railnoise_helmholtz::model::AcousticModel::solve_many`] solves with one factorisation.
pub type BandRhs<'a> = railnoise_helmholtz::model::SourceRhs<'a>;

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

    /// The FE space the solves use (volume sources such as the Lighthill source are mapped
    /// onto it).
    fn fe_space(&self) -> &FeSpace;

    /// Whether the box `lo..hi` lies inside the domain (solids inside it are allowed: they
    /// are holes in the mesh). Default: inside the bounding box of the space's nodes.
    fn encloses(&self, lo: [f64; 3], hi: [f64; 3]) -> bool {
        let mut a = [f64::INFINITY; 3];
        let mut b = [f64::NEG_INFINITY; 3];
        for p in self.fe_space().nodes() {
            for d in 0..3 {
                a[d] = a[d].min(p[d]);
                b[d] = b[d].max(p[d]);
            }
        }
        (0..3).all(|d| lo[d] >= a[d] && hi[d] <= b[d])
    }
}
