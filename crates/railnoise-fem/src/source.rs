//! The acoustic source interface at the stage boundary (architecture page):
//! anything that contributes to the right-hand side of the acoustic system
//! at one angular frequency — point monopoles/dipoles and surface normal
//! velocity (Helmholtz crate), Lighthill volume sources (Lighthill crate).

use railnoise_core::c64;
use thiserror::Error;

use crate::error::FemError;
use crate::space::FeSpace;

/// Errors of an [`AcousticSource`]'s load vector: the source used outside what it was
/// built for, or the FE machinery failing while it integrates (kept whole).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SourceError {
    /// A source used at a frequency (or with a parameter) it was not built for.
    #[error("{field} = {} is out of range; allowed {allowed}", railnoise_core::Short(*value))]
    OutOfRange {
        /// What was given (names the source).
        field: String,
        /// The value given.
        value: f64,
        /// What the source accepts.
        allowed: String,
    },
    /// The space or right-hand side does not match the source.
    #[error("{what}: expected {expected}, got {got}")]
    SizeMismatch {
        /// What was checked (names the source).
        what: String,
        /// Size required.
        expected: usize,
        /// Size given.
        got: usize,
    },
    /// The FE layer failed while integrating the source (face set, quadrature, element map).
    #[error("integrating the source")]
    Fem(#[from] FemError),
    /// A failure of the stage that defines the source (its own error, kept whole).
    #[error("{source_name}")]
    Stage {
        /// The source's name.
        source_name: String,
        /// The stage's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// Adds its contribution to the acoustic right-hand side f at angular
/// frequency `omega` (rad/s), under e^{+iωt}: for the weak form
/// ∫ ∇p·∇q − k² p q dΩ + boundary terms = ⟨f, q⟩, with `rhs[dof]` the
/// entry of the nodal DOF `dof` of `space` (length `space.n_dofs()`, or
/// longer when the solver appends infinite-element DOFs after the space's).
pub trait AcousticSource: Send + Sync {
    /// Add (do not overwrite) this source's load vector into `rhs`.
    fn add_to_rhs(&self, omega: f64, space: &FeSpace, rhs: &mut [c64]) -> Result<(), SourceError>;

    /// Short name for reports and contribution tables.
    fn name(&self) -> String {
        "acoustic source".into()
    }
}

/// Several sources acting together.
#[derive(Default)]
pub struct SourceSum(pub Vec<Box<dyn AcousticSource>>);

impl AcousticSource for SourceSum {
    fn add_to_rhs(&self, omega: f64, space: &FeSpace, rhs: &mut [c64]) -> Result<(), SourceError> {
        for s in &self.0 {
            s.add_to_rhs(omega, space, rhs)?;
        }
        Ok(())
    }
    fn name(&self) -> String {
        self.0
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(" + ")
    }
}
