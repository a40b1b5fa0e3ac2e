//! # railnoise-helmholtz: acoustic FEM with Astley–Leis infinite elements
//!
//! The acoustic stage of railnoise: the sound field radiated by vibrating
//! surfaces (rolling noise), point sources (verification) and volume sources
//! (Lighthill, aerodynamic noise) into an unbounded domain of air, as in the
//! seed paper's eqs. 3, 4, 6 and 7.
//!
//! ## Conventions
//!
//! Time dependence e^{+iωt}; outgoing waves e^{−ikr}; k = ω/c; SI units. The
//! normal n of a boundary points *out of the fluid*. Air absorption enters as
//! a complex wavenumber k̃ = k − iα (α in Np/m, [`model::ModelSpec::absorption_np_per_m`]),
//! so that e^{−ik̃r} decays.
//!
//! ## Equations and weak form
//!
//! The pressure amplitude p solves the Helmholtz equation (the seed's eq. 6
//! with m = ik̃, q the volume velocity density and **f** a force density)
//!
//! ∇²p + k̃²p = −iωρ q + ∇·**f**  in Ω,
//!
//! with, on the boundary of the FE domain,
//!
//! * rigid walls and symmetry planes: ∂p/∂n = 0 (natural; nothing to assemble);
//! * a vibrating wall with normal velocity v_n (eq. 4): ∂p/∂n = −iωρ v_n
//!   ([`sources::NormalVelocity`]);
//! * a locally reacting (impedance) wall of normalised admittance β = ρc/Z_n:
//!   ∂p/∂n = −i(ω/c)β p ([`model::AdmittanceBoundary`]; β may depend on
//!   frequency, e.g. an absorbing ground);
//! * the outer envelope: Astley–Leis infinite elements ([`infinite`]).
//!
//! Multiplying by a test function N_i and integrating by parts,
//!
//! ∫_Ω (∇N_i·∇p − k̃² N_i p) dV + i(ω/c) Σ_s β_s ∮_{Γ_s} N_i p dS
//!   = −iωρ ∮_{Γ_v} N_i v_n dS + iωρ ∫ N_i q dV − ∫ **f**·∇N_i dV … (point forms below),
//!
//! plus the infinite-element region, whose conjugated test functions make its
//! integrals finite and frequency independent (module [`infinite`] derives
//! them). The discrete system is
//!
//! A(ω) u = f(ω),  A = K + ik̃ C − k̃² M + i(ω/c) Σ β_s B_s,
//!
//! with K = ∫∇N_i·∇N_j + K_IE, M = ∫N_i N_j + M_IE, C = C_IE and
//! B_s = ∮ N_i N_j, all real and assembled **once per mesh** on one sparsity
//! pattern ([`model::AcousticModel::new`]); per frequency only the values of A
//! are re-filled ([`model::AcousticModel::fill_system`]) and factorised. The
//! unknowns are the nodal pressures followed by N − 1 radial DOFs per node
//! of the envelope. The infinite elements make A unsymmetric: it is solved
//! with the fem crate's sparse LU (faer), whose symbolic analysis is done once
//! per mesh and reused for every frequency.
//!
//! Sources ([`sources`], all `railnoise_fem::AcousticSource`):
//!
//! * monopole of volume velocity Q at x_s: f_i = iωρQ N_i(x_s), free field
//!   iωρQ e^{−ikR}/(4πR);
//! * dipole (point force **F**): f_i = **F**·∇N_i(x_s), free field −**F**·∇G;
//! * volume sources (the Lighthill crate) implement the same trait.
//!
//! [`model::AcousticModel::solve_many`] solves several sources (each at its own ω)
//! with one factorisation; the FE chain's rail, wheel and slab right-hand sides and the
//! Lighthill bins of a band go through it.
//!
//! ## Infinite elements
//!
//! Astley–Leis conjugated (mapped wave envelope) elements of radial order
//! N = 1..10 on a spherical envelope (rays from a pole) or on the cylindrical
//! envelope of the seed's quarter cylinder (axis along the track, x; rays in
//! the y–z cross-section). Trial functions N_a(ξ) ρ^γ g_j(ρ) e^{−ikμ}, with
//! ρ = d/r, μ = r − d, γ = 1 (sphere) or ½ (cylinder) and Legendre-based
//! radial polynomials g_j; test functions with the conjugate phase e^{+ikμ}
//! and the weight ρ². See [`infinite`] for the derivation and the references
//! (Astley, Macaulay & Coyette 1994; Astley 1998; Astley 2000). The field
//! anywhere in the infinite-element region comes from the radial expansion
//! ([`infinite::InfiniteElements::evaluate`], used by
//! [`model::AcousticModel::evaluate`]), so receivers at 7.5, 25 or 30 m need
//! no mesh out there.
//!
//! ## Field evaluation and checks
//!
//! * inside the FE domain: interpolation in the cell found by [`PointLocator`];
//! * in the infinite-element region: the radial expansion;
//! * the Kirchhoff–Helmholtz integral (eq. 7) over a closed surface
//!   ([`surface::kirchhoff_helmholtz`], samples from [`field::surface_samples`]),
//!   and the radiated sound power W = ½ Re ∮ p v_n* dS ([`surface::sound_power`]);
//! * exact solutions for verification ([`exact`]): pulsating sphere,
//!   oscillating rigid sphere (dipole), pulsating infinite cylinder (Hankel
//!   functions H₀⁽²⁾, H₁⁽²⁾), monopole above a rigid plane (image source);
//!   the cases of `railnoise verify` are in [`verify`].
//!
//! ## Frequency sweeps
//!
//! [`sweep::run_sweep`] runs frequencies in parallel with rayon (each with a
//! clone of the analysed solver, faer sequential inside), stores every
//! finished frequency in the artifact store ([`sweep::ResultsStore`]: keyed by the
//! caller's model key and the frequency, so two models never share a result) and
//! skips, on a rerun, what the store already holds. [`sweep_bands`] builds one mesh per band, sized for
//! the band's upper edge at a given number of elements per wavelength.
//!
//! ## Cost
//!
//! Assembly is O(n_cells) and parallel; the infinite elements cost
//! O(n_faces · (n_face_nodes·N)² · n_quadrature) once per mesh. The sparse LU
//! dominates: for 3-D meshes its fill grows roughly as n^{4/3}–n^{1.5} and its
//! time as n² or worse (nested dissection, the default; faer's COLAMD was
//! slower). The solve times of the pulsating-sphere meshes (`railnoise verify
//! sphere`) are in `docs/performance.md`, section "Acoustic FE + infinite elements".
//!
//! Against a PML peer (NGSolve with a radial PML, figures in
//! `docs/performance.md`) the infinite elements have no truncation floor and
//! need no absorbing layer, so far fewer DOFs reach a lower error.
//! High elements-per-wavelength on large domains is nevertheless expensive;
//! prefer quadratic elements with curved geometry, symmetry planes and an
//! envelope close to the sources.
//!
//! ## Reduced models: 2.5D and axisymmetric ([`reduced`], [`two_half_d`], [`axisymmetric`])
//!
//! Where the 3-D air cannot be meshed at 5 kHz, two reductions separate the
//! problem into 2-D ones on a plane tri6 mesh (coordinates (a, b, 0) of the
//! FE space's xy plane):
//!
//! * **2.5D** (a body invariant along x, e.g. the rail and slab): (a, b) =
//!   (y, z); p = (1/2π)∫ p̂(κ) e^{−iκx} dκ, and per axial wavenumber κ
//!   (∇²_yz + k_eff²) p̂ = source with k_eff = √(k² − κ²), Im k_eff ≤ 0
//!   (k_eff = −i√(κ² − k²) for κ > k, decaying). Weak form
//!   ∫(∇N_i·∇p̂ − k_eff² N_i p̂) dA + IE = −iωρ∮ N_i v̂_n dl + iωρQ N_i(x_s).
//!   The inverse transform uses [`two_half_d::WavenumberRule`]: κ = k cos θ on
//!   [0, k] and κ = k cosh t beyond, which turns the ln|k_eff| branch-point
//!   behaviour at κ = ±k into θ ln θ; Gauss–Legendre then converges at
//!   fourth order (measured N = 16, 32, 64, 128: 1.2e-2, 6.4e-4, 4.2e-5,
//!   2.7e-6 on the point over the plane at 250 Hz). The evanescent tail is cut
//!   where its decay reaches 12 decades at the nearest receiver.
//! * **Axisymmetric** (a body of revolution about z, e.g. the wheel): (a, b) =
//!   (r, z); p = Σ_n p_n cos nφ, per order n
//!   ∫(∇N_i·∇p_n + n²/r² N_i p_n − k² N_i p_n) r dA + IE = −iωρ∮ N_i v_n r dl;
//!   for n ≥ 1 the axis nodes (and their IE DOFs) are held at zero. A point
//!   source at (r_s, z_s) loads order n with iωρQ N_i/c_n, c_0 = 2π, c_n = π.
//!
//! Infinite elements in the plane ([`plane_infinite`]): the conjugated
//! Astley–Leis elements of [`infinite`] on line2/line3 base edges, rays from a
//! pole of the plane, radial basis ψ_j = ρ^γ g_j with γ = ½ (2.5D, cylindrical
//! waves in k_eff) or γ = 1 (axisymmetric, spherical waves, measure r dA, and
//! an extra K_n = ∫ w q / r² r dA). The system is K + n²K_n + ikC − k²M with
//! all four real matrices assembled once per mesh; per κ or n only values are
//! re-combined on one pattern and one symbolic LU is reused.
//!
//! Verification (tests `tests/reduced.rs`, CLI `railnoise verify
//! point-over-plane --method 2.5d` and `railnoise verify axisymmetric-sphere
//! --order N`):
//!
//! | case | measured |
//! |---|---|
//! | pulsating cylinder, ka = 2, κ/k = 0, 0.8, 1.5 (evanescent), h = 0.1 m, IE order 6 | 4.6e-4, 8.2e-5, 1.2e-3 at receivers 0.75–4 m |
//! | point over rigid plane, 250 Hz, 8 P2/λ, 699 DOFs, 64 κ | 7.9e-4 (κ rule alone 6.4e-4, 2-D FE per κ, weighted, 4.7e-4) |
//! | breathing sphere (n = 0), ka = 2, 4 → 12 P2/λ | nodal L2 2.0e-3 → 2.5e-4, rate 3.2 |
//! | sphere in P_2^2 cos 2φ (n = 2), same meshes | 3.1e-3 → 4.7e-4, rate 2.9 |
//! | off-axis point source, orders 0..N summed, 150 Hz | N = 0: 0.71, 1: 0.16, 2: 2.3e-2, 4: 5.8e-3, 6: 2.3e-3, then the FE floor 2.0e-3 |
//!
//! Cost: per 2-D problem an LU of a 2-D P2 matrix (fill ~ N log N); one
//! factorisation per κ (2.5D) or per n (axisymmetric), each serving every
//! source and receiver at that κ or n.
//!
//! ## Current limitations
//!
//! * One element type per infinite-element face set; mixed triangle/quad
//!   envelopes need two face sets.
//! * The cylindrical envelope's radial basis carries 2-D (cylindrical) waves
//!   exactly; a 3-D source of finite length seen through a cylindrical envelope
//!   is represented only approximately (better with higher radial order).
//! * The sparse LU uses railnoise-fem's default nested-dissection ordering
//!   (faer's COLAMD before: on the 51 766-DOF full tet sphere, factorisation
//!   60 s → 20 s, METIS 16 s; see railnoise-fem's Cost section); above ~50k
//!   DOFs factorisation still dominates everything.
//! * The Kirchhoff–Helmholtz check takes ∂p/∂n from the boundary condition
//!   where known, else from the FE gradient of the adjacent cell (one order
//!   less accurate).
//! * Point location uses a bucket grid of cell bounding boxes enlarged by 5 %;
//!   strongly curved cells may need the nearest-miss fallback.
//! * The `image-source` case measures its L2 error outside a ball of radius
//!   max(2h, a/4) about the point source (the FE field of a point load does
//!   not converge near it); the ball shrinks with h, so that figure is not
//!   monotone under refinement. Its receiver errors are.
//! * The FE convergence of P2 tetrahedra and the ka = 8 cases are tested only
//!   with `RAILNOISE_SLOW_TESTS=1`.
//! * Reduced models: the 2-D infinite elements carry H₀⁽²⁾(k_eff s) only
//!   asymptotically, so the κ nodes nearest the branch point (k_eff R ≪ 1,
//!   where the field is logarithmic) are the least accurate; the θ
//!   substitution weights them by k_eff. The κ count grows with
//!   k·(source length/2 + receiver distance) (the integrand's phase), so
//!   far receivers at high frequency need many factorisations; no
//!   stationary-phase far-field shortcut yet. Plane meshes come from the
//!   Delaunay triangulator; only boundary nodes on the envelope circle (and
//!   listed circles) are moved onto the true curve.
//! * No Dirichlet (pressure-release) boundary, no periodic or coupled (u–p)
//!   interfaces: those live in the coupling crate.

pub mod axisymmetric;
mod error;
pub mod exact;
pub mod field;
pub mod infinite;
mod locate;
pub mod model;
pub mod plane_infinite;
pub mod reduced;
pub mod sources;
pub mod surface;
pub mod sweep;
pub mod two_half_d;
pub mod verify;

pub use locate::PointLocator;
pub use sweep::{sweep_bands, BandPlan, SweepOutputs};

pub use error::HelmholtzError;

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
