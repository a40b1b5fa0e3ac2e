//! # railnoise-structure: wheel–track structural dynamics
//!
//! The seed's wheel–rail coupling dynamic model (§3.1.1): solid FE models of
//! the CHN60 rail on discrete fasteners on the CRTS II slab track and of the
//! 920 mm wheel with its unsprung mass, the point receptances a_r and a_w of
//! the wheel–rail force `p = R/(a_w + a_r + a_c)`, and the surface normal
//! velocity that radiates rolling noise.
//!
//! ## Equations and weak form
//!
//! Linear elasticity, isotropic ([`elasticity`]): find u with
//! `∫ σ(u):ε(v) dΩ − ω² ∫ ρ u·v dΩ = Σ F·v` for all v, `σ = λ tr ε I + 2μ ε`.
//! Nodal Lagrange elements from `railnoise-fem` (P1/P2 tets, Q1/Q2 hexes,
//! wedges; consistent mass; fem's degree-2p quadrature; parallel assembly on a
//! pattern built once). Discrete springs and dashpots join DOFs or tie them to
//! ground; point masses add to the mass diagonal; fixed DOFs (clamps, symmetry
//! planes `u·n = 0`) and rigid translation ties are *eliminated*: they are
//! `railnoise-fem`'s [`railnoise_fem::Constraints`] lines, and fem's
//! [`railnoise_fem::Elimination`] ([`model::Reduction`]) forms `Tᵀ A T`, so
//! modal, transient and harmonic solvers see a regular system with no
//! spurious constrained modes. Every matrix is fem's
//! [`railnoise_fem::SparseMatrix`]; sums of matrices with different patterns
//! are fem's union and linear combination.
//!
//! ## Damping and sign conventions
//!
//! Time dependence e^{+iωt}: velocity iωu, acceleration −ω²u; receptance
//! a = u/F (m/N); a passive point receptance has Im a ≤ 0. Hysteretic damping
//! is the complex modulus E(1 + iη) per material, assembled as its own matrix
//! `K_η = Σ η_e K_e`; viscous damping (dashpots, Rayleigh `C = αM + βK`) adds
//! iωC. The harmonic system is `(K + iK_η + iωC − ω²M) u = F`
//! ([`HarmonicSystem`]). In the time domain ([`newmark`]) only C acts
//! (hysteretic damping has no causal time-domain form).
//!
//! ## Solvers
//!
//! Every sparse factorisation goes through `railnoise-fem`'s solver layer
//! ([`railnoise_fem::LinearSolver`]: symbolic analysis once, numeric
//! factorisation per matrix, a conditioning probe after each factorisation);
//! [`linalg`] only names the matrix in a [`StructureError::Singular`] error.
//! fem's errors keep their chain ([`StructureError::Fem`] holds the
//! [`railnoise_fem::FemError`] as its source).
//!
//! * [`newmark`]: Newmark-β, average acceleration by default (β = 1/4, γ = 1/2,
//!   the seed's "α = 0.25, β = 0.5" in ANSYS naming), general β, γ, consistent
//!   initial acceleration, energy history `E − E₀ − W_ext + W_damp` (zero to
//!   round-off for β = 1/4, γ = 1/2; tested). Verified against the closed-form
//!   SDOF free and forced response ([`Sdof`]): second order in Δt.
//! * [`eigen`](lowest_modes): shift-invert Lanczos with full M-reorthogonalisation
//!   on fem's sparse LU ([`railnoise_fem::SparseLu`]) of `K − σM`.
//!   [`SeedStructure::modes`] puts the shift below `min_hz` and drops the
//!   rigid-body modes below it (the free wheel has three at 0 Hz).
//! * [`HarmonicSystem`]: merged sparsity pattern, fem's complex sparse LU
//!   analysed once, numeric LU per frequency, rayon over frequencies with faer
//!   sequential inside; each finished frequency can go to a [`SweepStore`]
//!   (the artifact store of `railnoise_core::store`, keyed by the structure's content
//!   [`SeedStructure::fingerprint`], the method, the outputs and the frequency) that a
//!   rerun resumes from; another structure never reads its rows.
//! * [`rom::ReducedModel`]: load-dependent Krylov (Ritz) reduction about
//!   σ < 0 (one real sparse Cholesky, fem's [`railnoise_fem::SparseCholesky`]),
//!   classical Gram–Schmidt in the M inner product with a second pass when
//!   the norm drops by more than 1/√2, keeping the full non-proportional
//!   damping in the reduced m×m matrices; the default for the seed models
//!   ([`SweepMethod`]), checked against the direct solve.
//!   [`SeedStructure`] builds it on the first Krylov sweep and caches it
//!   ([`KrylovCache`], keyed by basis size, shift and load DOF), so every
//!   later sweep, receptance or surface velocity costs only m×m dense solves.
//! * [`timoshenko`]: exact Timoshenko frequency equations (free, cantilever,
//!   pinned, clamped) by a scaled 4×4 determinant, scanned and bisected; the
//!   pinned closed form checks the scan. [`beam::verify_beam`] compares a
//!   hex20 solid beam with it (`railnoise verify beam`).
//!
//! ## The seed models ([`seed`])
//!
//! Rail: the CHN60 profile of `railnoise-mesh`, reduced to 26 vertices
//! ([`seed::coarse_chn60_profile`]: A and I_y within 0.3 % of the standard),
//! triangulated, extruded over 8 spans and elevated to wedge15. Fasteners: the
//! pad's total stiffness (6e7 N/m) and damping (1e4 N·s/m) spread over
//! parallel vertical springs to the slab top (or to ground), either at every
//! footprint vertex weighted by area ([`FastenerLayout::FootprintVertices`],
//! [`SeedStructure::track`]) or as n equal springs on a grid over the
//! footprint ([`FastenerLayout::Springs`], the scenario's `fastener.springs`,
//! which the CLI uses); a count the footprint's vertices cannot host is a
//! [`StructureError::FastenerSprings`]. Rail and slab ends are symmetry planes
//! (`u_x = 0`), the half slab track has `u_y = 0` on y = 0 and the base plate
//! bottom is fixed. Wheel: the mesh crate's CRH3-type profile revolved,
//! hex20/wedge15, its bore tied to an axle node carrying the unsprung mass.
//!
//! The parts stand on their own: [`SeedModel`] is the model before assembly
//! (fem space from the mesh, materials, springs, constraints, contact DOF,
//! radiating face sets); [`StructuralModel::assemble`] gives the reduced
//! matrices ([`AssembledModel`]); [`HarmonicSystem`] solves them per
//! frequency; [`KrylovCache`] keeps one Krylov model. [`SeedStructure`]
//! holds one of each ([`SeedStructure::from_model`]) for the CLI's sweeps.
//!
//! ## The infinite periodic track ([`periodic`], [`PeriodicTrack`])
//!
//! One fastener span (x from −L/2 to L/2, the fastener at x = 0: rail,
//! pads and slab strip, [`PeriodicTrack::seed`]) is a [`PeriodicCell`] whose
//! end-face nodes are paired by (y, z) (a node without a partner, or a
//! component constrained on one face only, is a
//! [`StructureError::PeriodicFaces`]). Bloch waves `u(x + L) = e^{−iκL} u(x)`:
//! under e^{+iωt} Re κ > 0 travels towards +x and Im κ < 0 decays towards
//! +x; the decay rate is `−20 lg(e) Im κ = −8.686 Im κ` dB/m. The cell
//! operator is `T(κ)ᴴ D(ω) T(κ)` (`u_R = e^{−iκL} u_L`,
//! [`PeriodicCell::bloch_operator`]). Per frequency the cell is condensed to
//! its faces (one sparse LU of the interior, the face dynamic stiffness
//! S), and the response of the infinite track to a point force anywhere in
//! span 0 follows either
//! * by the inverse Floquet transform `u_m = (L/2π) ∫ û(κ) e^{−iκmL} dκ`
//!   over the Brillouin zone, trapezoid rule ([`PeriodicCell::floquet`]):
//!   N points are exactly a ring of N spans, so the error falls
//!   geometrically, as `e^{−|Im κ₁| L N}` of the least-decaying wave κ₁
//!   (tested: the measured ratio within 10 % of the predicted one); or
//! * exactly, by cyclic reduction of the face chain to the stiffness of
//!   the two semi-infinite tracks beside span 0 ([`PeriodicCell::infinite`],
//!   the default): it needs log₂ of the spans a wave takes to die, so it
//!   stays cheap when the quadrature would need 10⁴–10⁵ κ points (the
//!   rail's lateral waves on vertical-only pads decay by ~0.01 dB/m).
//!
//! The interior of any span n follows from its two faces, so
//! [`PeriodicTrack::span_displacement`] gives the full nodal field of span
//! n and [`PeriodicTrack::surface_normal_velocity`] the radiating faces'
//! normal velocity over several spans; [`PeriodicTrack::transfer`] the
//! rail-top receptance at any distance; [`Condensed::bloch_waves`] κ(ω) of
//! the waves (eigenvalues of the right propagator); and
//! [`PeriodicTrack::pinned_pinned_frequency`] the antiperiodic (κ = π/L)
//! vertical mode that keeps the rail still above the fastener.
//! [`PeriodicReceptance`] is core's `Receptance` on it, so the FE chain can
//! take it in place of the 8-span table.
//!
//! Verified ([`periodic_beam`], `railnoise verify periodic-beam`): an
//! Euler–Bernoulli beam on springs every L (Hermite cubics, support at the
//! middle node) against its closed forms (lattice sums of the free-beam
//! Green's function for the Bloch response, Mead's transfer matrix for
//! cos κL, the closed form integrated over κ for the infinite beam):
//! fourth order in h, 2.3e-7 at 64 elements per span. The solid rail on
//! rigid ground against the discrete-support Timoshenko model: pinned–pinned
//! 955.3 Hz against 952.9 Hz; mid-span point receptance within 1 dB and
//! EN 15461 decay rate within 12 % at 200 and 700 Hz (up to 2.8 dB near
//! the pinned–pinned peak, where the solid section differs from a beam).
//!
//! Finite model against the infinite track (rail on rigid ground, mid-span
//! point receptance, worst |ΔdB| over 200–1600 Hz at 7 frequencies; slow
//! test `finite_spans_converge_to_the_periodic_track`, dev profile, loaded):
//! 2 spans 19.3 dB (10.9 k DOFs, 49 s), 4 spans 13.5 dB (20.2 k, 100 s),
//! 8 spans 11.8 dB (39.0 k, 197 s), 16 spans 6.6 dB (76.4 k, 279 s), the
//! periodic cell 5.9 k DOFs, 7 frequencies in 159 s. Above ~400 Hz the
//! symmetric-end models keep standing waves: the decay over 16 spans
//! (10 m at ~1 dB/m) is not enough, so no span count of this family is
//! "converged" band by band; at 200 Hz (decay ~4 dB/m) 4 spans are within
//! 1 dB.
//!
//! **Where the gap comes from (issue #19, item 4): the finite model's
//! ends, not the periodic path.** The symmetric ends (u_x = 0, free shear)
//! are mirror planes at mid-span, so the N-span model *is* the infinite
//! track loaded at every x = m·N·L: its receptance is Σ_m a_∞(m·N·L), the
//! periodic track's rail-top transfer receptances over the images. Summing
//! them reproduces the finite model from the periodic path alone (rigid
//! rail, coarse section; test
//! `finite_model_is_the_periodic_track_plus_the_images_of_its_symmetric_ends`,
//! release): 2 spans at 1000 Hz, infinite track alone −19.28 dB from the
//! finite model, with the images +0.63 dB; 8 spans at 400 Hz, −2.48 dB →
//! +0.19 dB. Where the images die before they return (rail loss factor 1,
//! decay 1.7–6.8 dB/m), 8 spans equal the periodic answer within 0.11 dB at
//! 500–2000 Hz (`heavily_damped_finite_track_equals_the_periodic_track`):
//! that residual is the two models' own difference (their rail meshes along
//! x subdivide the gaps between pads differently). The Brillouin-zone
//! integral converges to the exact (cyclic-reduction) answer on the solid
//! cell: trapezoid errors 0.74, 0.21, 0.028, 3.2·10⁻⁴ at 16/32/64/128 κ
//! points at 1000 Hz, geometric at 0.934 per point
//! (`solid_cell_floquet_quadrature_converges_to_the_exact_response`); the
//! damping (rail η 0.02, pad viscous damping) keeps every Bloch wave off the
//! real axis (the cyclic reduction stops with an error otherwise). So the
//! periodic answer is the reference, and the 6.6 dB is physics of the
//! finite model: a track loaded every N·L, whose images come back at ~1
//! dB/m decay.
//!
//! ## Cost
//!
//! Assembly is O(cells) and parallel. A direct sparse complex LU of a slender
//! 3-D body behaves like a band solver with the section's DOFs b as bandwidth:
//! O(n b²) per frequency. The Krylov sweep costs, once per model and load,
//! one real sparse Cholesky (the same O(n b²)), m forward/back solves
//! O(m·nnz(L)), the M-orthogonalisation O(n m²) and the projection
//! O(m·nnz(A) + n m²); then O(m³) per frequency (one dense complex m×m LU)
//! plus O(m) per output DOF, independent of n. Memory: the factor plus 2m
//! vectors of n (Q and MQ).
//!
//! The Krylov build grows about like n^1.3 across the seed bodies; the cached
//! sweep is flat in n (m³ work) and agrees with the direct sweep (one complex
//! LU per frequency) to < 0.001 dB, at a small fraction of its cost. The model
//! caches its Krylov basis, so a caller going band by band pays the build once.
//! Figures (`cargo bench -p railnoise-benches --bench structure`) are in
//! `docs/performance.md`, section "Structure: Krylov sweep".
//!
//! ## Current limitations
//!
//! * Only isotropic materials; no pre-stress, no rotation of the wheel
//!   (no gyroscopic or split modes).
//! * The fastener is vertical springs only (the seed gives no lateral or
//!   longitudinal pad stiffness), so the rail's lateral rigid motion is
//!   restrained only by the slab's ties in z: it appears as near-0 Hz modes.
//! * The rail profile is simplified to 26 vertices to keep a quadratic 3-D
//!   model near 4·10⁴ DOFs; the wheel is meshed coarsely by default (h 40 mm).
//! * The seed's 8-span model with symmetric ends is a periodic track loaded
//!   every 5.2 m: above ~400 Hz its receptance shows standing waves that an
//!   infinite track has not (see the tests and the report).
//! * Rigid links tie translations only; the axle node has no rotational DOFs.
//! * The periodic cell's condensation is dense on the faces (n_f ≈ 500 DOFs
//!   per face for the rail, more with the slab): each frequency costs a
//!   sparse solve with 2n_f right-hand sides and ~15 dense n_f³ doubling
//!   steps, so the periodic sweep is slower per frequency than the cached
//!   Krylov sweep of the 8-span model (it has no Krylov model of its own).
//!   For the seed slab track the periodic sweep costs some 20–40× the
//!   finite model's (figures in `docs/performance.md`, periodic track row).
//!   The Floquet trapezoid rule needs ln(1/tol)/(|Im κ₁| L) points, far too
//!   many for the lightly damped lateral waves; it is there to show the
//!   transform and its rate, the exact condensation is the default. The FE
//!   chain takes it through scenario `track.model = "periodic"` (the
//!   `railnoise` crate's `fe_chain::track_model`, per band
//!   [`PeriodicTrack::solve`], [`PeriodicTrack::transfer_in`] and
//!   [`PeriodicTrack::span_displacement`]).
//! * The Krylov basis size is fixed per model (300); its accuracy is checked
//!   against the direct solve on small models (and on the default wheel by
//!   the bench's direct mode) only. The cache holds one model: a change of
//!   `method` or of the load DOF rebuilds it; after editing `assembled` by
//!   hand call [`SeedStructure::clear_krylov_model`].
//! * The contact force is a nodal point force: the FE point receptance
//!   includes a mesh-dependent local indentation (about 4·10⁻¹⁰ m/N on the
//!   coarse test rail, against 1.3·10⁻⁸ m/N rail-on-pad at 100 Hz); the
//!   contact spring of the rolling model is meant to carry that physics.
//! * [`FastenerLayout::Springs`] puts point springs on footprint vertices:
//!   the grid needs as many distinct vertex rows (along x) and columns
//!   (across) as it has springs, so fine counts need a fine rail mesh.
//! * The axle-box validation (seed §2.3) joins this crate's wheel and track
//!   with the roughness of `railnoise-rolling`, so it lives in the
//!   `railnoise` crate (`railnoise::axle_box`, `railnoise axle-box`,
//!   `cargo xtask validate --only structure`).

pub mod beam;
mod eigen;
pub mod elasticity;
mod error;
pub mod harmonic;
pub mod linalg;
pub mod model;
pub mod newmark;
pub mod periodic;
pub mod periodic_beam;
mod periodic_track;
mod receptance;
pub mod rom;
mod sdof;
pub mod seed;
pub mod store;
pub mod timoshenko;

pub use eigen::{lowest_modes, LanczosOptions, Mode};
pub use elasticity::{ElasticKernel, ElasticMaterial, ElasticMatrix};
pub use error::StructureError;
pub use harmonic::{HarmonicFactor, HarmonicSolver, HarmonicSystem, StructuralMatrices};
pub use model::{AssembledModel, Rayleigh, Reduction, Spring, StructuralModel};
pub use newmark::{EnergyRecord, NewmarkScheme, NewmarkSolver, NewmarkState};
pub use periodic::{BlochWave, Condensed, FaceResponse, PeriodicCell};
pub use periodic_beam::{verify_periodic_beam, PeriodicBeam, PeriodicBeamReport};
pub use periodic_track::{FloquetMethod, PeriodicReceptance, PeriodicSolution, PeriodicTrack};
pub use receptance::{log_frequencies, ReceptancePoint, ReceptanceTable};
pub use rom::KrylovCache;
pub use sdof::Sdof;
pub use seed::{
    FaceVelocity, FastenerLayout, Foundation, SeedModel, SeedStructure, SlabLayer, SweepMethod,
    TrackParameters,
};
pub use store::SweepStore;
pub use timoshenko::{BeamSupport, TimoshenkoBeam};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
