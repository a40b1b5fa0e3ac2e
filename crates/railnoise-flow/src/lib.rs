//! # railnoise-flow: incompressible LES on a staggered Cartesian grid
//!
//! The near-field flow model of the seed paper (§3.2.1): the incompressible
//! Navier–Stokes equations with a Smagorinsky subgrid model, around immersed
//! solids (wheel, rail, slab), on a box with per-face boundary conditions. Its
//! snapshots ([`Snapshot`], via [`FlowObserver`]) feed the Lighthill source.
//! This crate knows no acoustics.
//!
//! ## Equations
//!
//! ∂u/∂t + ∇·(u u) = −∇p + ∇·[(ν + ν_t)(∇u + ∇uᵀ)] + f,  ∇·u = 0,
//!
//! with p the kinematic pressure (Pa/ρ), ν the kinematic viscosity (m²/s), f the
//! immersed-boundary forcing, and the Smagorinsky eddy viscosity
//! ν_t = (C_s Δ D)² |S|, |S| = √(2 S_ij S_ij), Δ = (Δx Δy Δz)^{1/3}, C_s = 0.1 by
//! default, D = 1 − exp(−y⁺/26) with optional van Driest damping (y⁺ from the
//! wall distance and the local u_τ ≈ √(ν|S|) of the viscous sublayer). SI units.
//!
//! ## Discretisation
//!
//! * **Grid** ([`Grid`]): staggered (MAC) cells, uniform in x and y, any
//!   increasing face distribution in z ([`Grid::geometric_z`],
//!   [`Grid::clustered_z`]). Pressure at cell centres, u, v, w on the x-, y-,
//!   z-faces; one ghost layer.
//! * **Space**: second-order central differences. Convection in divergence form
//!   with midpoint interpolation, δ_j(ū_j^i ū_i^j), which conserves kinetic energy
//!   for a discretely divergence-free field on a uniform grid (Morinishi et al.
//!   1998): without viscosity the scheme does no work (tested: |ΔK|/K < 1e-5 over
//!   50 steps, the RK3 time error). Viscous and subgrid stresses in the full
//!   stress form; without a subgrid model the plain Laplacian.
//! * **Time**: low-storage three-stage Runge–Kutta (Wray; γ = 8/15, 5/12, 3/4,
//!   ζ = 0, −17/60, −5/12), fully explicit, with a projection at each stage
//!   (u* = uᵏ⁻¹ + Δt(γ_k Hᵏ⁻¹ + ζ_k Hᵏ⁻²); L φ = D u*/(c_k Δt);
//!   uᵏ = u* − c_k Δt G φ, c_k = γ_k + ζ_k). Stable to CFL ≈ 1.7 and a viscous
//!   number Δt ν Σ 1/Δx_i² ≈ 0.6. [`TimeStep`] is fixed or adaptive (target CFL).
//! * **Pressure** ([`PoissonSolver`]): the MAC Laplacian L = D G solved
//!   directly: real FFT (periodic), DCT-II/III (Neumann), DST-II/III
//!   (Dirichlet) or DCT-IV (mixed) in x and y, and one tridiagonal system per
//!   mode in z (cyclic for periodic z). The divergence after projection is
//!   round-off (≈1e-15·|u|/Δx). Planned and allocated once.
//! * **Immersed solids** ([`ImmersedSolid`]: signed distance, closest point,
//!   material velocity; [`BoxSolid`], [`Cylinder`], [`ExtrudedProfile`] for the
//!   CHN60 rail, [`RevolvedProfile`] for the wheel, all from plain polygons):
//!   Fadlun-type direct forcing. Velocity points inside a solid take the solid's
//!   velocity; fluid points with a solid neighbour along a grid line are set by
//!   linear interpolation between the surface point on that line (located from
//!   the signed distance, so the true surface, not a staircase) and the next
//!   fluid point. The forcing acts on the predicted velocity before each
//!   projection; the force on each solid is the forcing impulse
//!   ([`FlowSolver::solid_forces`]). [`SolidMotion`] prescribes fixed,
//!   translating (moving ground) or rotating (rolling wheel) solids; the
//!   geometry must be invariant under its own motion.
//!
//! ## Boundary conditions ([`Boundary`], per face)
//!
//! periodic; no-slip wall; moving wall (tangential velocity); slip (symmetry);
//! velocity inlet (uniform or a profile function); convective outlet
//! ∂u/∂t + U_c ∂u/∂n = 0 with the mean outflow U_c and an exact mass correction
//! (pressure Neumann); pressure outlet (p = 0 on the face, outflow predicted
//! convectively and corrected by the pressure gradient). Tangential velocities
//! use mirrored ghost cells; walls and inlets give Neumann pressure.
//!
//! ## Running, output and robustness
//!
//! [`FlowSolver::step`] returns a [`StepReport`] (CFL, viscous number, max |u|,
//! max divergence). NaN or a velocity above `blow_up_velocity` stops
//! [`FlowSolver::advance`] with [`FlowError::BlowUp`] and restores the last good
//! state. [`run`] resumes from a binary checkpoint (written atomically every
//! `checkpoint_every` steps and at the end), calls each [`FlowObserver`] with a
//! [`Snapshot`] (cell-centred velocity and pressure and the grid), and reports
//! progress through a callback (the progress bar lives in the CLI).
//! [`ProbeWriter`] writes probes to CSV, [`VtrWriter`] VTK rectilinear-grid files
//! with a `.pvd` collection.
//!
//! **Exact resume.** The checkpoint holds the whole state (u, p, t, step: the RK3 scheme
//! keeps no history across steps) and a key, the text identity of the inputs that made it
//! ([`RunOptions::checkpoint_key`]; `railnoise flow` uses the case, the probes, their
//! interval and the program version): a checkpoint of another key is refused
//! ([`FlowError::CheckpointMismatch`]). Observers are flushed (and fsynced) before each
//! checkpoint is written, and on resume at step S they drop what lies after S
//! ([`FlowObserver::start`]): probe rows after S or torn by a kill are cut, snapshot files
//! after S deleted and the collection rebuilt, so a run killed at any instant (SIGKILL
//! included) and rerun has every snapshot step exactly once, with the values of the
//! uninterrupted run to the last bit (tested by killing the CLI at random instants).
//! Snapshot files are chosen by the step, not by a count, so the series continues across
//! resumes. Checkpoints and `.vtr`/`.pvd` files are written to a temporary file and renamed.
//!
//! ## Verification ([`cases`]; `railnoise verify tgv|cavity|cylinder-wake`)
//!
//! * Poisson solver: manufactured discrete solutions for every combination of
//!   side conditions, stretched z: error ≈ 1e-15 (round-off).
//! * 2-D Taylor–Green vortex: second order in space (rates 1.97, 1.99 on
//!   16→32→64), third order in time (the projection is exact for periodic
//!   boxes; measured rates 3.01).
//! * Lid-driven cavity against Ghia et al. (1982): RMS error 0.0018 (u) and
//!   0.0043 (v) of the lid velocity at Re 100 on 64², 0.0018 and 0.0058 at
//!   Re 1000 on 128² (slow test).
//! * Couette flow against an immersed moving plate between grid points: the
//!   linear profile is exact (the forcing interpolates to the true surface).
//! * Cylinder at Re 100 (16 cells per D): St ≈ 0.167, Cd ≈ 1.39.
//! * 3-D Taylor–Green at Re 1600 on 64³ (Δt = 0.02, no subgrid model) against
//!   the 512³ DNS in `cargo xtask validate`: peak −dK/dt 0.01189 at t = 8.36
//!   (DNS 0.01286 at 8.97; OpenFOAM pimpleFoam on the same grid 0.00972 at 7.9).
//!   −dK/dt and 2νΩ agree to 0.1 %: the scheme adds no numerical dissipation,
//!   the remaining gap is the unresolved enstrophy of the 64³ grid.
//!
//! ## The seed case ([`WheelRailCase`], `railnoise flow`)
//!
//! A box around one wheel and its rail: inlet at 350 km/h, pressure outlet,
//! slip sides and top, no-slip slab floor, rail, wheel and axle through the
//! immersed boundary, C_s = 0.1, Δt = 1e-4 s. The default grid (2 cm cells,
//! 120 × 35 × 66 = 277 k cells) runs on a laptop. **Near-wall resolution**: the
//! flat-plate friction velocity over a wheel diameter is u_τ ≈ 3.5 m/s, so the
//! first cell centre sits at y⁺ ≈ 2400; boundary layers are not resolved (no
//! wall model), separation from the sharp edges is. **Resolved source
//! spectrum**: an eddy convected at U needs n ≈ 4–8 cells per wavelength, so the
//! source spectrum is cut off at f ≈ U/(nΔx) ≈ 600–1200 Hz on the default grid;
//! the seed's 5 kHz would need Δx ≈ U/(4·5000) ≈ 5 mm, 64× the cells
//! (≈ 18 M) and 4× the steps. [`WheelRailCase::resolution`] reports these numbers.
//! The train frame ([`Frame::Train`]) moves rail and floor at U and rolls the
//! wheel (ω = U/R). With the seed's Δt = 1e-4 s the inflow CFL is 0.49, but the
//! flow squeezed into the wedge ahead of the wheel–rail contact reaches
//! |u| ≈ 2.2 U, a local CFL ≈ 1.6 (RK3 limit ≈ 1.7): on finer grids reduce Δt.
//!
//! ## Cost
//!
//! Per step O(N) for the stencils and O(N log N) for the Poisson solve (N cells:
//! N log(nx ny) for the transforms, N for the tridiagonal solves); a run to a
//! fixed time at fixed CFL costs O(N^{4/3} log N). Loops run in parallel over
//! z-slabs (rayon); a step allocates nothing. Throughput (cell-steps per second) is
//! highest near 64³: below, rayon's per-slab overhead is not amortised; above, the
//! field arrays are far larger than the caches and the stencil passes are
//! memory-bound, so the step time grows a little faster than N. The measured
//! figures (`cargo bench -p railnoise-benches --bench flow`) are in
//! `docs/performance.md`, section "LES step".
//!
//! ## Current limitations
//!
//! * Explicit time stepping: on strongly stretched grids or at low Reynolds
//!   numbers the viscous limit Δt < 0.6/(ν Σ 1/Δx²) governs.
//! * The convective scheme is energy-conserving only on uniform grids; on a
//!   stretched z it uses arithmetic averages (second order on smooth stretching).
//! * No wall model: the near-wall layer of the seed case is under-resolved
//!   (y⁺ ≈ 2400 on the default grid), and the Smagorinsky model is not dynamic.
//! * The direct forcing is applied before the projection, so velocities inside
//!   the solids are zero only to O(Δt ∇p) (about 0.05 % of U in the seed case);
//!   bodies thinner than two cells are held at the solid velocity (staircase).
//! * Solid geometry must be invariant under its motion (spinning wheel, sliding
//!   rail); moving or deforming boundaries that change shape are not supported.
//! * Periodic z must be uniform; a direction with a non-periodic face needs at
//!   least two cells; no MPI or GPU; VTK output is ASCII `.vtr` (the mesh
//!   crate's VTU writer is for unstructured meshes).
//! * The pressure is the projection variable φ (first-order accurate in time
//!   near walls); velocities are second order.

mod boundary;
pub mod cases;
mod error;
mod grid;
mod immersed;
mod observer;
mod poisson;
mod solver;
pub mod wheel_rail;
pub use boundary::{Boundaries, Boundary, Inlet, ProfileFn};
pub use error::FlowError;
pub use grid::Grid;
pub use immersed::{
    BoxSolid, Cylinder, ExtrudedProfile, ImmersedSolid, Polygon, RevolvedProfile, SolidMotion,
};
pub use observer::{
    run, write_vtr, FlowObserver, ProbeWriter, RunOptions, Snapshot, SnapshotBuffers, VtrWriter,
};
pub use poisson::{PoissonSolver, PressureBc};
pub use solver::{FlowConfig, FlowSolver, Smagorinsky, StepReport, TimeStep};
pub use wheel_rail::{Frame, Resolution, WheelRailCase};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
