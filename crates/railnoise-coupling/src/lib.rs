//! # railnoise-coupling: structure ↔ air
//!
//! The only crate that knows both the structural stage (`railnoise-structure`)
//! and the acoustic stage (`railnoise-helmholtz`). It turns the vibration of
//! the wheel, rail and slab surfaces into the acoustic sources of the seed's
//! eq. 4, either one way (the default: air loading on steel is small) or
//! strongly coupled (eq. 2).
//!
//! ## Conventions
//!
//! Time dependence e^{+iωt}; outgoing waves e^{−ikr}; SI units. Face-set
//! normals are those of their own mesh: a structure face set points out of the
//! structure (into the fluid), an air face set out of the fluid (into the
//! structure), as railnoise-mesh's generators orient them. The volume velocity
//! Q = ∫ v·n dS of a surface is counted positive into the fluid.
//!
//! ## One-way transfer ([`one_way`])
//!
//! With n out of the fluid, the fluid momentum equation iωρ**v** = −∇p gives
//! on a vibrating wall ∂p/∂n = −iωρ v_n, v_n = **v**·n, and the acoustic weak
//! form ∫(∇N_i·∇p − k²N_i p) dV − ∮N_i ∂p/∂n dS = 0 the load
//!
//! f_i = −iωρ ∮ N_i v_n dS
//!
//! (helmholtz's `NormalVelocity`, same sign). [`OneWayTransfer`] builds, once
//! per pair of meshes, the linear map from the structure's nodal motion
//! (displacement u with v = iωu, velocity, or nodal normal velocity) on one of
//! its face sets to g_i = ∮ N_i v_n dS on an air face set that need not
//! conform: each air quadrature point is projected onto the closest point of
//! the structure surface (railnoise-mesh `Transfer`), the structure's velocity
//! interpolated there and dotted with the air normal. The volume velocity of
//! the structure set, integrated on the structure's own faces, is then
//! restored exactly on the air side by the least-L2 (uniform) normal-velocity
//! correction, so −Σ_i g_i = Q_structure to round-off (tested). Both surfaces
//! must describe the same surface: a point of either one farther than
//! `max_gap_ratio` × its face size from the other is an
//! [`CouplingError::InterfaceGap`]. [`OneWayTransfer::source`] gives, per
//! frequency and per component, a [`SurfaceVelocitySource`]: an
//! `railnoise_fem::AcousticSource` whose right-hand side is a sparse scatter.
//!
//! Cost: building is O(n_q log n_s) (R-tree closest points, parallel), memory
//! ≈ n_q × 16 × (nodes of a structure face + nodes of an air face) bytes for
//! n_q air quadrature points (checked against [`one_way::MAX_TRANSFER_BYTES`]);
//! each source is O(n_q × nodes per face), no factorisation.
//!
//! ## Current limitations
//!
//! * The transfer is closest-point interpolation at the air quadrature points
//!   plus a uniform volume-velocity correction, not a full mortar projection:
//!   it is consistent (exact for fields the structure's faces represent) and
//!   conservative, but where the two surfaces' geometry differ by more than
//!   round-off the local normal velocity carries that geometric error.
//! * Face-set orientation is taken from the meshes (outward from each mesh);
//!   an inward-oriented structure set flips the sign of Q and is not detected.

mod error;
pub mod one_way;

pub use error::CouplingError;
pub use one_way::{OneWayTransfer, SurfaceMotion, SurfaceVelocitySource, TransferOptions};
