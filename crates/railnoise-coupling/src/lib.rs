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
//! [`CouplingError::InterfaceGap`]. A structure set longer than the air (the
//! seed's 8-span track under a 2-span air) is cut by
//! `TransferOptions::structure_window`, an axis-aligned [`Window`]: the
//! structure's quadrature points outside it are left out of Q and of the gap
//! check (a face straddling the window's edge is cut at its quadrature points:
//! exact where the structure has element boundaries there, as the seed track
//! has at ±1 span). On a closed body (rail, wheel) the net Q is a small
//! residual of the flux ∫|v_n| dS; the conservation holds to round-off of the
//! flux (tested on a closed non-conforming sphere pair), and a smooth field's
//! v_n converges at rate 3 in h on quadratic faces (measured 3.3, octant
//! sphere, structure hex20 4 → 8 cells per 90°, air Q2 6 → 12). [`OneWayTransfer::source`] gives, per
//! frequency and per component, a [`SurfaceVelocitySource`]: an
//! `railnoise_fem::AcousticSource` whose right-hand side is a sparse scatter.
//!
//! Cost: building is O(n_q log n_s) (R-tree closest points, parallel), memory
//! ≈ n_q × 16 × (nodes of a structure face + nodes of an air face) bytes for
//! n_q air quadrature points (checked against [`one_way::MAX_TRANSFER_BYTES`]);
//! each source is O(n_q × nodes per face), no factorisation.
//!
//! ## Strong u–p coupling ([`strong`], the seed's eq. 2)
//!
//! On a conforming interface (coincident nodes, same face elements), with n
//! out of the fluid and R = ∮ N_f n N_sᵀ dΓ:
//!
//! [K_s + iK_η + iωC_s − ω²M_s, −Rᵀ; −ω²ρ_f R, K_f + ikC_f − k²M_f + IE] [u; p] = [f_s; f_f].
//!
//! −Rᵀp is the fluid's traction +p n on the structure; −ω²ρ_f R u the wall
//! condition ∂p/∂n = −iωρ_f v·n = ω²ρ_f u·n in the acoustic weak form
//! (derivation in [`strong`]). [`strong::StrongCoupling`] builds the
//! monolithic pattern once from the structure crate's reduced matrices and
//! helmholtz's `AcousticModel` (its own `fill_system`, infinite elements
//! included) and refills values per frequency; fem's `SparseLu` factorises it.
//! A node of either side without a partner is a
//! [`CouplingError::NonConformingInterface`].
//!
//! ## Strong coupling on a non-conforming interface ([`partitioned`])
//!
//! The seed's structure and air meshes do not conform, so eq. 2 is solved there by a
//! partitioned fixed point (block Gauss–Seidel) with the one-way transfer in place of R.
//! Writing the transfer as g = G v (air load ∫ N_i v_n dS, n out of the fluid, of the
//! structure's nodal velocity v = iωu; G includes the closest-point interpolation and the
//! volume-velocity correction), the coupled system is
//!
//! D(ω) u − Gᵀ p = f_s,   A(ω) p − ω²ρ_f G u = f_f,
//!
//! D = K + iK_η + iωC − ω²M, A = K_f + ikC_f − k²M_f (+ IE). The fluid's load on the
//! structure, f = Gᵀ p = ∫ N_s p n dS = −∫ N_s p n_s dS (n_s out of the structure: the air
//! pushes on the steel), is the **adjoint** of the transfer
//! ([`OneWayTransfer::traction`]), not a second interpolation: pᵀ(G v) = (Gᵀp)ᵀ v holds to
//! round-off (tested, 1e-13 on non-conforming Tet10/Q2 faces), so the discrete power the
//! air receives is the power the fluid traction takes from the structure, as R and Rᵀ in
//! the monolithic matrix. From the one-way solution (u⁰ = D⁻¹f_s, p⁰ its air solve),
//!
//! u^{k+1} = u⁰ + D⁻¹ Gᵀ p^k,   p^{k+1} = A⁻¹(f_f + ω²ρ_f G u^{k+1}),
//!
//! each iteration one structural solve (a factorisation of D per frequency:
//! `railnoise_structure::HarmonicSystem::factorise`) and one acoustic solve (the band's
//! factorisation, new right-hand side), until the relative change of the receiver pressures
//! and of the surface displacement is below [`PartitionedOptions::tolerance`] (1e-8).
//! The error contracts by the spectral radius of ω²ρ_f A⁻¹ G D⁻¹ Gᵀ, the fluid loading on
//! the structure's dynamic stiffness: light in air, so it converges to the monolithic
//! solution in a few iterations; heavy in water, where an iteration factor above 1 makes it
//! diverge. A growing change or `max_iterations` without convergence is
//! [`CouplingError::PartitionedNotConverged`] (naming the option), never a silently wrong
//! answer. Measured on the conforming shell (`shell::run_partitioned`, ka = 2, 8 Q2 cells
//! per 90°), partitioned against the monolithic [`strong::StrongCoupling`]:
//!
//! | case | iterations | first change | u rel. diff | p rel. diff | u_r / p error vs exact |
//! |---|---|---|---|---|---|
//! | air, n = 0 | 2 | 1.0e-5 | 7.2e-13 | 7.7e-10 | 3.0e-4 / 5.2e-5 |
//! | air, n = 1 | 3 | 6.7e-4 | 3.0e-12 | 7.0e-11 | 3.5e-6 / 2.8e-6 |
//! | water, n = 0 | 11 | 0.17 | 4.1e-9 | 1.5e-9 | 3.5e-4 / 4.9e-5 |
//! | water, n = 1 | diverges | 0.58 | — | — | — |
//!
//! (the exact-solution errors are the monolithic solve's: the fixed point adds nothing). In
//! water at n = 1 the change falls by ≈ 0.47 per iteration to 3e-8, then a mode with
//! iteration factor ≈ 1.7, seeded by round-off, takes over: reported after 27 iterations.
//! The seed's FE chain uses it per band (`railnoise run --model fe --coupling strong`).
//!
//! ## Verification (`railnoise verify piston|shell`)
//!
//! * [`piston`]: baffled circular piston, on-axis pressure against
//!   p(z) = ρc v0 (e^{−ikz} − e^{−ik√(z²+a²)}), the velocity transferred from
//!   a non-conforming hex20 disc onto a Q2 half-ball with infinite elements
//!   (ka = 2, R = 1.5a, IE order 8; dev profile):
//!
//! | cells per 45° | DOFs | on-axis rel. error | solve s |
//! |---|---|---|---|
//! | 3 | 2 248 | 4.8e-4 | 1.1 |
//! | 4 | 4 418 | 1.2e-4 | 2.9 |
//! | 7 | 16 626 | 4.2e-5 | 31.5 |
//!
//!   The last pair gives a rate of 1.8 in h: the velocity jump at the rim
//!   (an edge singularity of p) limits it below the Q2 rate of 3.
//! * [`shell`]: steel spherical shell (a = 0.5 m, h = a/25), breathing (n = 0)
//!   under a uniform inner pressure, or in its first oscillating mode (n = 1)
//!   under p_in cos θ, in air and in water, strong coupling
//!   against the exact elastodynamic thick-shell solution with the exact
//!   radiation impedance −iρc h₀(ka)/h₀′(ka) (so no thin-shell error enters;
//!   Junger & Feit's membrane model would differ by O(h/a) ≈ 4 %). At ka = 2,
//!   8 Q2 cells per 90°: u_r error 3.0e-4 (air) / 3.5e-4 (water), pressure
//!   5.2e-5 / 4.9e-5; in water p(a)/p_in = 0.19 (strong fluid loading).
//!   n = 1 (quarter sector, IE order 2, 9 369 DOFs): u_r 3.5e-6 (air) /
//!   8.7e-5 (water), pressure 2.8e-6 / 4.0e-6.
//!   The same run solves the one-way chain (shell in vacuo, its motion
//!   through [`OneWayTransfer`]): it differs from the strong solution by
//!   4e-5 dB (n = 0) and 0.0035 dB (n = 1) in air, 0.61 and 2.5 dB in water
//!   (`one_way_minus_strong_db`): one-way is right for steel in air only.
//!
//! ## Current limitations
//!
//! * The shell case covers n = 0 and 1 only, with the pole of n = 1 on the x
//!   axis. Its mesh keeps one Q2 cell through the thickness at every
//!   refinement: in water, 8 → 10 cells per 90° (`--elements-per-wavelength
//!   16`) takes the n = 0 u_r error from 3.5e-4 to 1.9e-4 (rate 2.7) but its
//!   pressure error stays at 4.6e-5, and the n = 1 pressure error rises from
//!   4.0e-6 to 3.9e-5 (u_r falls from 8.7e-5 to 4.6e-5): below 1e-4
//!   everywhere, but not yet a clean convergence study.
//! * One-way against strong on the seed's rail, wheel, slab and air is the partitioned
//!   fixed point ([`partitioned`]; the monolithic solver needs a conforming interface).
//!   It suits light fluids only (air); in water use the monolithic solve.
//! * railnoise-core's `Air` accepts densities up to 100 kg/m³: the water
//!   shell builds its acoustic model with water's c only and passes ρ_f to
//!   the coupling block (the acoustic operator does not depend on ρ).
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
pub mod partitioned;
pub mod piston;
pub mod shell;
pub mod strong;

pub use error::CouplingError;
pub use one_way::{OneWayTransfer, SurfaceMotion, SurfaceVelocitySource, TransferOptions, Window};
pub use partitioned::{Partitioned, PartitionedOptions};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
