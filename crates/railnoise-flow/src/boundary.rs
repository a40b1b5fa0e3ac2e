//! Boundary conditions on the six faces of the box.

use crate::poisson::PressureBc;
use std::sync::Arc;

/// A velocity profile on an inlet face: position (m) → velocity (m/s).
pub type ProfileFn = Arc<dyn Fn([f64; 3]) -> [f64; 3] + Send + Sync>;

/// A velocity inlet: uniform, or a profile over the face.
#[derive(Clone)]
pub struct Inlet {
    /// Velocity when no profile is given, m/s.
    pub uniform: [f64; 3],
    /// Optional profile; overrides `uniform`.
    pub profile: Option<ProfileFn>,
}

impl std::fmt::Debug for Inlet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Inlet")
            .field("uniform", &self.uniform)
            .field("profile", &self.profile.as_ref().map(|_| "fn"))
            .finish()
    }
}

impl Inlet {
    /// Velocity at a point of the face.
    pub fn velocity(&self, x: [f64; 3]) -> [f64; 3] {
        match &self.profile {
            Some(f) => f(x),
            None => self.uniform,
        }
    }
}

/// Condition on one face of the box.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Boundary {
    /// Periodic with the opposite face (both faces of a direction must say so).
    Periodic,
    /// Fixed no-slip wall.
    NoSlip,
    /// No-slip wall moving tangentially with the given velocity (the normal part is ignored), m/s.
    MovingWall([f64; 3]),
    /// Free-slip (zero normal velocity, zero shear).
    Slip,
    /// Velocity inlet.
    Inlet(Inlet),
    /// Convective outlet ∂u/∂t + U_c ∂u/∂n = 0 with U_c the mean outflow; the
    /// outflow is corrected so that mass is conserved exactly (pressure: Neumann).
    ConvectiveOutlet,
    /// Pressure outlet: p = 0 on the face; the outflow velocity is predicted by
    /// the convective condition and corrected by the pressure gradient.
    PressureOutlet,
}

impl Boundary {
    /// A uniform velocity inlet.
    pub fn uniform_inlet(velocity: [f64; 3]) -> Boundary {
        Boundary::Inlet(Inlet {
            uniform: velocity,
            profile: None,
        })
    }

    /// The pressure condition this face implies.
    pub fn pressure_bc(&self) -> PressureBc {
        match self {
            Boundary::Periodic => PressureBc::Periodic,
            Boundary::PressureOutlet => PressureBc::Dirichlet,
            _ => PressureBc::Neumann,
        }
    }

    /// Whether this is a wall where the velocity is prescribed (no-slip or moving).
    pub fn is_no_slip_wall(&self) -> bool {
        matches!(self, Boundary::NoSlip | Boundary::MovingWall(_))
    }

    pub(crate) fn is_outlet(&self) -> bool {
        matches!(self, Boundary::ConvectiveOutlet | Boundary::PressureOutlet)
    }

    /// Name for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Boundary::Periodic => "periodic",
            Boundary::NoSlip => "no-slip",
            Boundary::MovingWall(_) => "moving wall",
            Boundary::Slip => "slip",
            Boundary::Inlet(_) => "inlet",
            Boundary::ConvectiveOutlet => "convective outlet",
            Boundary::PressureOutlet => "pressure outlet",
        }
    }
}

/// Boundaries of the box: `faces[d][0]` is the low face of direction d (x, y, z), `faces[d][1]` the high one.
#[derive(Debug, Clone)]
pub struct Boundaries {
    /// The six faces.
    pub faces: [[Boundary; 2]; 3],
}

impl Boundaries {
    /// Periodic in all three directions.
    pub fn periodic() -> Boundaries {
        Boundaries {
            faces: std::array::from_fn(|_| [Boundary::Periodic, Boundary::Periodic]),
        }
    }

    /// The pressure conditions per face.
    pub fn pressure_bcs(&self) -> [[PressureBc; 2]; 3] {
        std::array::from_fn(|d| {
            [
                self.faces[d][0].pressure_bc(),
                self.faces[d][1].pressure_bc(),
            ]
        })
    }
}
