//! # railnoise-lighthill: Lighthill's analogy, from LES snapshots to acoustic sources
//!
//! The aerodynamic-noise source of the seed paper (§3.2, eq. 5–7): the near-field LES
//! (railnoise-flow) gives the velocity; this crate forms Lighthill's tensor, transforms it
//! to the frequency domain in Welch blocks, tapers it at the edges of the source region,
//! and maps it onto the acoustic mesh as a weak-form volume source
//! ([`LighthillSource`], a `railnoise_fem::AcousticSource`). The acoustic solve is the
//! helmholtz crate's (the same domain as rolling noise, through the main crate's
//! `BandSolver`).
//!
//! ## Equations
//!
//! Lighthill's equation ∂²ρ'/∂t² − c₀²∇²ρ' = ∂_i∂_j T_ij with the seed's full tensor
//! T_ij = ρu_iu_j − e_ij + δ_ij(p − c₀²ρ'). Kept: **T_ij = ρ₀u_iu_j** (Pa). Dropped, and why:
//!
//! * the viscous stress e_ij: its ratio to ρu_iu_j is 1/Re; at 350 km/h over a wheel,
//!   Re ≈ 6·10⁶;
//! * the entropy term δ_ij(p − c₀²ρ'): zero for isentropic flow (no heat sources; the LES
//!   is isothermal);
//! * ρ → ρ₀: the LES is incompressible; density fluctuations are O(M²) ≈ 0.08 at M = 0.29.
//!
//! **The free stream** ([`LighthillAccumulator::with_reference_velocity`]). An LES in the
//! wheel's frame carries the air past at U (97 m/s at 350 km/h). With u = U + v,
//! ρ₀u_iu_j = ρ₀U_iU_j + ρ₀(U_iv_j + v_iU_j) + ρ₀v_iv_j: the first is steady (the time mean
//! goes), and the linear terms have ∂_i∂_j(U_iv_j + v_iU_j) = 2U_i∂_i(∇·v) = 0 in an
//! incompressible flow, so they radiate nothing — except through the truncated region's
//! taper w, as U_i∂_i(v_j∂_jw), where the wake crosses the region's faces. They are
//! O(U/|v|) larger than ρ₀v_iv_j, so the accumulator takes the reference velocity U out of
//! every sample (the main crate's aero stage: the inlet velocity). Measured with a vortex
//! carried by a 150 m/s stream across the box's face ([`verify::taper_leak`]): +20.5 dB
//! re the co-rotating pair with the stream left in, +1.9 dB with it taken out; at 20 m/s
//! (slower than the vortex's own velocity) the two agree within 0.4 dB.
//!
//! With p = c₀²ρ' and e^{+iωt} (the project's convention; k = ω/c₀), the transform obeys
//!
//! ∇²p̂ + k²p̂ = −∂_i∂_jT̂_ij.
//!
//! The helmholtz crate's weak form is ∫(∇N_a·∇p − k²N_a p) dV + (boundary and
//! infinite-element terms) = f_a for ∇²p + k²p = −s with f_a = ∫N_a s dV. Here
//! s = ∂_i∂_jT̂_ij; one integration by parts (the boundary term vanishes because the taper
//! brings T̂ to zero at the region's faces) gives
//!
//! **f_a = −∫ ∂_iN_a ∂_jT̂_ij dV**, no factor of ω.
//!
//! Sign check: the free-field solution is p̂ = ∫ T̂_ij ∂_i∂_jG dV, G = e^{−ikr}/(4πr), whose
//! far field is −k² x̂_ix̂_j T̃_ij(kx̂) e^{−ikr}/(4πr) ([`exact::gaussian_quadrupole`]);
//! the verification below matches it in amplitude and phase.
//!
//! **Why one derivative on each side** (not ∫ ∂_i∂_jN_a T̂_ij dV): with C⁰ elements the
//! second derivatives of N_a have jumps across faces; the twice-integrated form needs face
//! terms (and vanishes on linear elements). ∂_jT̂_ij = D_i is computed once per bin on the
//! LES grid by second-order central differences (one-sided at the region's faces, where the
//! taper makes T̂ ≈ 0) and interpolated trilinearly to the acoustic quadrature points. The
//! discrete source has exactly zero monopole moment (Σ_a N_a = 1 ⇒ Σ_a f_a = 0).
//!
//! ## Time: Welch blocks and a streaming DFT ([`WelchPlan`], [`LighthillAccumulator`])
//!
//! Samples are snapshots every `sample_dt` (snapshot interval × LES step) after
//! `start_step` (the start-up transient). Block b holds samples b·hop .. b·hop + N with the
//! periodic Hann window w_m = sin²(πm/N) (50 % overlap by default). For each kept bin k
//! (1 ≤ k < N/2; [`WelchPlan::for_bands`] keeps the bins inside the requested bands and
//! below the resolved cut-off) the accumulator adds, at each sample,
//! X_k += w_m e^{−2πikm/N} T(t_m) for every region cell and component — a streaming DFT:
//! its memory is ⌈N/hop⌉ open blocks × bins × cells × 6 complex values, independent of the
//! number of steps. **Mean removal**: per block, exactly: the block mean T̄ is accumulated
//! alongside and X_k − T̄ W_k (W_k the window's own DFT) is the DFT of T − T̄ (for the Hann
//! window W_k = 0 for k ≥ 2, so only bin 1 changes). Finished blocks are scaled to the
//! **power amplitude** T̂_k = 2X_k/√(N Σw²): Σ_k |T̂_k|²/2 over a band's bins is that band's
//! mean square (Welch's PSD × bin width), so band levels from any window are
//! power-correct. A pure tone at bin k appears as √(2/3)·A in bin k and −A/√6 in k ± 1
//! (phase referred to the block's first sample). Finished blocks are kept until
//! `max_blocks` (the memory is estimated and checked against a limit up front:
//! [`LighthillError::Memory`]).
//!
//! **Checkpoints**: [`LighthillAccumulator::save_state`] gives the running sums, block means
//! and finished blocks as bytes; [`LighthillAccumulator::restore_state`] continues from them
//! exactly (the main crate's aero stage writes them at every LES checkpoint).
//!
//! ## Space: region and taper ([`SourceRegion`])
//!
//! The LES cells whose centres lie in a box (optionally grouped into region cells of k³ LES
//! cells, T_ij their mean: [`SourceRegion::from_box_coarse`]), with a Tukey window per axis
//! (one fraction per axis): 1 inside, a cos²
//! ramp sin²(πd/(2α)) over the fraction α of the length at each end, 0 at the outermost
//! centres. The taper multiplies T̂ (it is time-independent, so it commutes with the DFT).
//! A truncated source radiates its cut (the dropped face term ∮N T̂_ij n_j): the taper makes
//! it smooth and small (checked below).
//!
//! ## Band levels
//!
//! Per band, every kept bin of every Welch block is one right-hand side; the band's mean
//! square at a receiver is the mean over blocks of Σ_bins |p̂|²/2 (pressures averaged, not
//! source spectra). One factorisation per band (at the band centre) serves all of them;
//! the difference to per-bin factorisations is measured (vortex pair: −0.23 dB with the tone
//! and its two Hann side bins at ±25 % frequency).
//!
//! ## Verification ([`verify`]; `railnoise verify quadrupole|vortex-pair`)
//!
//! Measured with the test binary's coarse settings (`cargo test -p railnoise-lighthill
//! --test verification -- --nocapture`) and the CLI defaults:
//!
//! | case | coarse (test) | CLI default |
//! |---|---|---|
//! | Gaussian quadrupole, kσ = 1, FE octant ball + IE order 4: far field (50σ) rel. error | 8.9e-3 (3 604 DOFs) | 4.06e-3 (13 044 DOFs; 1.6e-2 with 4 source cells per σ instead of 6) |
//! | directivity max error | 0.18 dB | 0.064 dB |
//! | co-rotating Lamb–Oseen pair, kr₀ = 0.1, complex p̂ at 40 and 100 r₀ | 0.076 (18 363 DOFs) | 0.070 (26 403 DOFs; level 0.42 dB) |
//! | U⁸: fitted exponent over 10, 20, 40 m/s (closed form 7.880, roll-off of the Gaussian) | 7.879 | |
//! | taper: convected vortex cut by the box, re the pair's level | −24.9 dB (untapered +9.8 dB) | |
//! | the same vortex in a 150 m/s stream: stream taken out / left in | +1.9 / +20.5 dB | |
//! | image integral ([`ImageIntegral`]): Gaussian quadrupole 5σ above a rigid plane, 50σ, 2/4/8 cells per σ | 4.1e-2 / 1.0e-2 / 2.6e-3 (rate 2.00; 0.028 dB at 8) | |
//!
//! The vortex pair is a **prescribed** analytic field (two Lamb–Oseen vortices rotating at
//! Ω = Γ/(4πr₀²)) sampled on a grid and fed through the accumulator, mapping and a 2-D FE
//! slab (y–z plane, rigid x faces, cylindrical infinite elements), not the LES's own pair:
//! the LES's viscosity and outflow would let the cores merge within a few turns. The
//! closed form is Müller & Obermeier's rotating quadrupole
//! p̂ = −iρΓ⁴/(64π³r₀⁴c²) H₂⁽²⁾(kr) e^{−2iθ} ([`exact::corotating_pair`]).
//!
//! ## Without an acoustic mesh: the image integral ([`images`])
//!
//! Where an acoustic FE domain cannot resolve a band, [`ImageIntegral`] evaluates
//! p̂(x) = −∫ ∂_jT̂_ij ∂_iG dV over the region by the midpoint rule, with the images of
//! rigid planes (a ground, a symmetry plane); the bodies' scattering is then left out.
//!
//! ## External LES ([`external`], [`openfoam`], [`vtk_series`])
//!
//! For flows larger than one machine, the velocity time series of another solver (OpenFOAM
//! on MPI, say) feeds the same chain. Two readers implement [`VelocitySeries`] (sample
//! positions, times, one step read at a time, so memory holds one step):
//!
//! * [`OpenFoamCase`]: the time directories with a `U` file, sorted numerically; the cell
//!   centres from `postProcess -func writeCellCentres` (`0/C`, `constant/C` or the first
//!   time's `C`; `constant/polyMesh` is not read). ASCII `volVectorField`s with
//!   `internalField uniform (a b c)`, `nonuniform List<vector> N (...)` or `N{(a b c)}`;
//!   binary and compressed files are refused with what to set (`writeFormat ascii`,
//!   `writeCompression off`); malformed files name the file, the line and what was
//!   expected ([`LighthillError::Parse`]).
//! * [`VtuSeries`]: a `.pvd` collection of `.vtu` files, or ParaView's JSON `.series` of
//!   `.vtu` or `.vtm` multiblock files (OpenFOAM v1912's `foamToVTK` writes
//!   `VTK/case.vtm.series`; the `internal` block is read; checked on the fixture's full run:
//!   the same bins as its time directories to 3.8 % in mean square, the vertex averages of
//!   the O-grid's cells not being their centroids), the
//!   array `U` as cell data (at the cells' vertex averages) or point data; ASCII, inline
//!   base64 and appended raw or base64 data, Int/UInt/Float of 8–64 bits, either byte
//!   order; compressed data and multi-piece files are refused.
//!
//! Both require **equally spaced times** (each step within 10⁻⁶ of the first; the error
//! names the two directories or files where the spacing changes); [`feed`] re-bases the
//! times to t₀ + mΔt with the mean step, so six-digit directory names do not reach the DFT.
//! A [`Frame`] permutes the series' axes into the project's (`yxz`: the series' x–z plane
//! becomes the acoustic slab's y–z plane).
//!
//! **Resampling: nearest sample** ([`NearestResampler`]). Each cell centre of the
//! accumulator's structured LES grid takes the velocity of the nearest sample, found once
//! with the mesh crate's `PointCloudLocator` (an R-tree: O(N log N) to build, O(M log N)
//! for the M grid centres), then one gather per step. Why not inverse-distance or a
//! feed at scattered points: the accumulator's derivatives ∂_jT̂_ij and the trilinear
//! mapping are built on the structured grid, and nearest-sample keeps the finite-volume
//! solution's own cell values (no smoothing of the velocity, whose square is the source).
//! Its error for a smooth field is |Δu| ≤ |∇u|·d, d the distance to the nearest sample
//! (≤ half a sample cell's diagonal; 0 where the grid's centres are the samples), so
//! |ΔT_ij| ≤ ρ(2|u||Δu| + |Δu|²) and per bin |ΔT̂| ≤ (power scale)·(N/2)·max|ΔT| (tested;
//! the largest d is reported). Choose the source grid at or below the LES's spacing; a
//! centre farther than `max_gap` from every sample (outside the LES, inside a body) is
//! an error.
//!
//! **The chain for a 2-D series** ([`external_slab::slab_spectra`], `railnoise
//! lighthill`): the series → a source grid of one cell across x over a box in the y–z
//! plane → accumulator → mapping → the [`domain::disk_slab`] around the box (cylindrical
//! infinite elements) → one LU per DFT bin, every Welch block a right-hand side → Welch
//! mean square per bin and per band at receivers.
//!
//! **OpenFOAM against our LES** (`tests/external.rs`, the Re = 100 cylinder wake of
//! `fixtures/openfoam/cylinder_re100`, OpenFOAM v1912 `pimpleFoam` on 6 144 cells, St 0.164
//! from its lift; our LES with `run_cylinder`'s set-up at 8 cells per D): the wake box
//! x ∈ [0.6, 8.4] D, z ∈ [−1.9, 1.9] D on a 0.1 D source grid, 64 samples every 0.75 D/U
//! from t = 100.5, 3 Welch blocks of 32 (bins of 1/24 ≈ 0.042 in St), taper 0.25, c₀ = 10U
//! (M = 0.1), receivers at 40 D. Untuned: both peak in the bin **St = 1/6**; the peak bin's
//! receiver-mean level differs by **0.82 dB** (−71.98 vs −71.16 dB re 1 Pa²) and the sum
//! over the 15 bins by **0.55 dB**. (This is Lighthill's volume term of the wake only;
//! the cylinder's surface dipole, which dominates its real sound, is not in this chain.)
//!
//! ## Cost
//!
//! * Accumulation: per sample, cells × bins × 6 complex multiply-adds per open block
//!   (parallel over cells); on the 36 864-cell vortex-pair grid, 128 samples take 0.9–3 s
//!   (dev profile, shared machine).
//! * Mapping ([`SourceMapping::new`], once per mesh and region): the acoustic cells that
//!   overlap the region, with a Gauss rule of ⌈h_cell/Δx_LES⌉ + 1 points per direction
//!   (≤ 16) so the quadrature samples every LES cell; 0.12–1.2 s for 34k–343k points.
//! * Right-hand side per bin and block: O(points × nodes per cell); 1e-3 s for the
//!   quadrupole's 34k points, ≈ 1.3 s for the vortex slab (its outer cells take 16³ points).
//!   It grows linearly with the LES cells in the region and the number of bins × blocks;
//!   the factorisation (once per band) is the acoustic chain's.
//!
//! * External series (measured in `tests/external.rs` on the shared 2-core machine, dev
//!   profile): reading the fixture's ASCII `U` costs 1.4 ms per step of 1 622 cells; a
//!   synthetic 200 000-cell case (4.5 MB per `U`, `railnoise lighthill` on `/tmp`) 95 ms per
//!   step, **≈ 0.5 µs per cell**, linear in the cells (one pass, one step in memory). The
//!   locator (built once): 17 ms for 2 964 source-grid cells over 1 622 samples, 2.0 s for
//!   157 500 over 200 000 (O(N log N + M log N)). The resampling gather per step: 0.4 ms
//!   and 6.6 ms (linear in the source-grid cells). Both are small beside the accumulation
//!   (cells × bins per sample) and the solves (one LU per bin: ≈ 1.2 s each for the
//!   8 715-DOF slab).
//!
//! ## Current limitations
//!
//! * Low-frequency quadrupoles: at kσ ≲ 0.1 the radiated field is a small remainder of a
//!   near field ≈ 2/(kR)² larger at the FE boundary, so the FE's near-field error is
//!   amplified (kσ = 0.03: 55 % far-field error on the coarse mesh, 0.4 % near field).
//!   Refine the mesh or put receivers where the near field has decayed; the U⁸ test stays
//!   at kσ ≥ 0.12.
//! * The Welch band level of a tone solved bin by bin at the bins' own ω is biased by the
//!   Hann side bins (+0.5 dB for a tone at a bin centre); the band factorisation removes
//!   that bias for tones but not for broadband sources (there it is the approximation).
//! * The right-hand side re-tabulates each acoustic cell's quadrature per bin (no stored
//!   gradients, to keep memory low): expensive for coarse acoustic cells over a fine LES.
//! * The LES cells must be at least as fine as the acoustic mesh's features of the source;
//!   the interpolation is trilinear and the derivatives second order.
//! * Errors inside `FlowObserver::observe` are reported as `FlowError::Inconsistent` with
//!   this crate's message (the flow crate's trait fixes the error type).
//! * External series: the standalone chain ([`external_slab`], `railnoise lighthill`)
//!   is 2-D (the y–z slab); a 3-D external LES feeds [`feed`] and the accumulator, but its
//!   acoustic domain is the main job's. ASCII OpenFOAM fields only (no binary, no compressed, no
//!   decomposed `processor*` directories: reconstruct first); VTU without compression;
//!   nearest-sample resampling is first order in the sample spacing. No wall model, so the
//!   LES's resolved cut-off (railnoise-flow's `WheelRailCase::resolution`) bounds the bins.
//! * The accumulator keeps every finished block in memory (region cells × bins × blocks ×
//!   96 bytes); [`SourceRegion::from_box_coarse`] box-filters T_ij over k³ LES cells to
//!   shrink it by k³ (the acoustic mesh's P2 gradients filter those scales anyway). The seed's
//!   aero stage (`railnoise run --model fe --aero`, the main crate's `aero` module) uses k = 2.

mod accumulator;
pub mod domain;
mod error;
pub mod exact;
pub mod external;
pub mod external_slab;
pub mod images;
mod mapping;
pub mod openfoam;
mod region;
pub mod verify;
pub mod vtk_series;
mod welch;

pub use accumulator::{BlockSpectrum, LighthillAccumulator, Tensor6};
pub use error::LighthillError;
pub use external::{feed, FeedReport, Frame, NearestResampler, VelocitySeries};
pub use images::{ImageIntegral, RigidPlane};
pub use mapping::{divergence, LighthillSource, SourceMapping};
pub use openfoam::OpenFoamCase;
pub use region::{tukey, SourceRegion};
pub use vtk_series::{Association, VtuSeries};
pub use welch::{band_mean_square, WelchPlan};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
