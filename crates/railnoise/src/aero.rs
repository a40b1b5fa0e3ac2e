//! The aerodynamic-noise stage of `railnoise run --aero` (seed §3.2, eq. 5–7), in the same
//! acoustic domain as the rolling noise.
//!
//! ## The chain
//!
//! 1. **LES** of the wheel–rail box ([`railnoise_flow::WheelRailCase`] from `[les]`, as
//!    `railnoise flow` runs it, with the inlet at the train speed `operation.speed_kmh`):
//!    `les.startup_steps` start-up steps (500, the seed's), then `aero.recorded_steps`.
//! 2. **Lighthill accumulator** ([`railnoise_lighthill::LighthillAccumulator`]): a sample
//!    every `aero.sample_every` steps after the start-up; T_ij = ρ0 v_i v_j with v = u − U
//!    (the inlet's free stream U taken out: `aero.subtract_free_stream`, the default; the
//!    dropped linear terms are divergence-free and radiate only through the taper — see
//!    the lighthill crate's manual) box-filtered over `aero.coarsen`³ LES cells, Hann blocks of `aero.block_len` samples with
//!    `aero.overlap`, a streaming DFT at the bins inside the bands and below the cut-off,
//!    Tukey taper (`aero.taper` along x and y, `aero.taper_z` along z) over the **source
//!    region**: the LES box minus `aero.margin_cells` at each face, clipped to
//!    `aero.region_x|y|z`. The region must lie inside the acoustic domain (checked against
//!    every band's domain, [`BandSolver::encloses`]: [`AeroError::SourceOutsideDomain`]).
//!    The LES box itself may reach beyond it: with its outlet 0.14 m behind the wheel (a box
//!    inside the 1.3 m long FE air) the LES blows up within 0.02–0.04 s (measured at 5 and
//!    10 cm cells), so the box keeps `[les.grid]`'s 1.6 m downstream and only the part
//!    inside the air radiates.
//! 3. **Per band**, in the band's acoustic domain (a [`BandSolver`]; for `--model fe` the FE
//!    chain's [`AirDomain`] at the band's refinement level): a
//!    [`railnoise_lighthill::SourceMapping`] onto its FE space (once per domain), then every
//!    bin of the band and every Welch block as one right-hand side of one factorisation at
//!    the band centre — **where that domain resolves the band** (the FE chain's criterion,
//!    [`crate::fe_chain::accuracy::RESOLVED_ERROR`], at the band's upper edge:
//!    [`BandDomains::elements_per_wavelength`]). The built-in 2-span air (level 0, 17 210
//!    DOFs; level 1 does not fit the default `--max-dofs` budget beside the LES) resolves
//!    100–200 Hz only; at 1 kHz it has under one P2 element per wavelength. Every other band
//!    goes through **the image integral** ([`railnoise_lighthill::ImageIntegral`]:
//!    p̂ = −∫∂_jT̂_ij ∂_iG dV, each bin at its own k, with the images of the slab top — the
//!    LES box's floor — and of the y = 0 symmetry plane): no scattering by the wheel and the
//!    rail, but no mesh to resolve. Every band with bins also carries the image integral's
//!    levels (`image_mean_square`), so the bands the FE domain resolves compare the two
//!    (`aero_bands.csv`: `acoustics`, `elements_per_wavelength`, `image_minus_fe_db_max`).
//! 4. **Levels**: the aero band mean square at receiver r is
//!    p²_aero = (1/B) Σ_blocks Σ_bins |p̂|²/2, with p̂ the pressure of the *power-amplitude*
//!    spectrum T̂ = 2X/√(NΣw²) of the accumulator (so Σ_bins |T̂|²/2 is the band's mean square:
//!    [`railnoise_lighthill::band_mean_square`], as `railnoise verify vortex-pair`). The rolling
//!    phasors of the FE chain are rms, |p|² is their mean square: the two add as energies,
//!    p²_total = p²_rolling + p²_aero (uncorrelated sources), and the rolling share at a
//!    receiver is Σ_bands A·p²_rolling / Σ_bands A·p²_total (A the A-weighting gain).
//!
//! The half model's symmetry plane y = 0 mirrors the LES's wheel into the axle's other
//! wheel (coherent, as for rolling noise) and the rigid ends at |x| = 0.65 m image the source
//! every 1.3 m along the track, as for rolling noise.
//!
//! ## Resolved frequencies
//!
//! * **Grid cut-off** f_max = U/(4Δx) ([`railnoise_flow::Resolution::cutoff_frequency_4`]):
//!   the shortest eddy the second-order LES carries with moderate dissipation spans about
//!   4 cells, convected at the inflow speed U (an upper bound: in the wheel's wake the
//!   convection speed is lower, so the true cut-off is lower). 2 cm cells at 350 km/h:
//!   1215 Hz. Bins above it are not kept.
//! * **Record**: bin spacing Δf = 1/(N·sample_every·Δt) = 19.5 Hz by default; a band
//!   narrower than 2Δf holds at most one or two bins (a Hann-windowed tone leaks into its
//!   neighbours) and is flagged. The default record resolves the bands from 200 Hz (100 Hz
//!   holds one bin, 125 and 160 Hz two: flagged `below_record`).
//! * Each band gets a status ([`BandStatus`]): `resolved`, `below_record` (narrower than
//!   2Δf), `partly_above_cutoff` (upper edge above f_max: only the bins below it count) or
//!   `above_cutoff` (no bin: no aero level; the energy sum there is rolling noise alone). The
//!   status goes into `aero_bands.csv`, `summary.json` and the report.
//!
//! ## Checkpoints and resume
//!
//! Every result of the stage that a rerun reuses is in the run's artifact store `OUT/store`
//! ([`crate::store`], the FE chain's): each finished band under stage `aero_band`
//! ([`AERO_BAND_STAGE`]; key: the scenario without title and band range, the LES / source
//! region / record identity [`AeroSetup`] hashes, the band's acoustic domain
//! ([`BandDomains::key`]: the level-0 air mesh's SHA-256, the level, the infinite-element
//! order), the band's centre and edges and the stage's code version), and the accumulator's state at
//! each LES checkpoint under stage `aero_accumulator` ([`ACCUMULATOR_STAGE`]; key: the LES
//! identity and the step; the last two kept, so the one matching the checkpoint survives a
//! kill between the two writes). The LES checkpoint itself is the flow crate's
//! (`OUT/aero/les_checkpoint.bin`, with its own key check). A rerun loads the finished bands,
//! continues the LES from its checkpoint without losing a block, and skips the LES when
//! every band is stored. A corrupted band or state is reported with a warning, moved aside
//! and recomputed (a lost state restarts the LES from step 0). `run --dry-run --aero` lists
//! the aero bands with their keys ([`plan_aero`]). Band files of earlier versions
//! (`OUT/aero/bands/*.json`, FNV keys) are not read: they are recomputed once.
//!
//! ## The seed case, measured (untuned)
//!
//! The README's first command, `railnoise run --json --no-vtu` (the full chain: 2.5D rolling
//! and this stage with `aero.acoustics = "image-integral"`), release build, alone on the
//! 2-core machine (182 % of the two cores): whole run 3 min 30 s wall, peak RSS 2.2 GB; 2.5D
//! rolling 118 s; aero stage 92 s (LES 85 s = 6.7·10⁶ cell-steps/s). Shared with another job
//! (84 % of a core): 6 min 17 s; aero stage 130 s (LES 118 s: 2 036 steps on 277 200 cells with the wheel, rail and
//! axle immersed, 4.8·10⁶ cell-steps/s; the image integral 11.4 s over the 12 bands with bins,
//! 0.14–2.6 s per band, ∝ region cells × receivers × images × bins × blocks). The LES grows
//! with its cells × steps; the acoustics with the bins (∝ the bands' widths) per band.
//! Beside the seed, and the earlier states of this stage on the same LES record:
//!
//! | quantity | seed | full chain (image integral) | `auto`: FE air 100–200 Hz, integral above | FE air in every band, stream taken out | FE air in every band, full velocity |
//! |---|---|---|---|---|---|
//! | aero share of the energy, V1–V9 | 13–21 % | 6.9–67.5 % | 5.2–69.3 % | 25.9–69.6 % | 38.5–85.6 % |
//! | V1–V9 aero maximum, dB(A) | 109.74 at axle height | 119.97 at 0.1 m | 120.18 at 0.1 m | 118.50 at 0.35 m | 121.57 at 0.35 m |
//! | aero at 0.2 m / 1.2 m, dB(A) | 105.96 / 102.33 | 116.57 / 105.09 | 116.76 / 105.69 | 116.96 / 113.97 | 120.59 / 117.80 |
//! | V1–V9 aero spread, dB(A) | 7.4 | 14.9 | 14.5 | 4.5 | 3.8 |
//! | aero directivity maximum, 2.5 m arc | 70–90° | 90° | 90° | 90° | 90° |
//!
//! Aero dominates the rolling noise at V5 in the bands 100–800 Hz and 1250 Hz (the seed: below
//! 300 Hz). The shares of the last three columns are against the 3-D rolling chain, the first's
//! against the 2.5D one.
//!
//! **The FE air against the image integral** (`auto`, 100–200 Hz, the bands the level-0 air
//! resolves by the FE chain's criterion): on the V1–V9 line, 1 m from the centre line,
//! image − FE is −10.4…+1.1 dB (−3.0…−1.6 dB at V1–V4 below 200 Hz); farther out the FE
//! air is far louder: at 100 Hz −9.5 dB at 1.5 m, −29 dB at 5 m, −38 dB at 25 m and
//! −17…−21 dB on the 2.5 m arc (at 200 Hz −5, −14, −21 and −2…−11 dB). The 2-span air's rigid ends at
//! |x| = 0.65 m image the compact source every 1.3 m along the track — a line array that
//! spreads cylindrically — and above 200 Hz its P2 mesh has fewer than 3.5 elements per
//! wavelength (0.7 at 1 kHz). So the full chain propagates every band by the integral.
//!
//! What remains of the gap to the seed near the wheel is not explained: the V1–V3 receivers
//! at 1 m lie inside the source region's taper, in the slab floor's boundary layer of the LES
//! (no wall model, 2 cm cells), and the 5-block record starts 0.05 s after an impulsive
//! start (about two flow-throughs of the box).
//!
//! ## Current limitations
//!
//! * The record is 5 blocks (halving it to 3 blocks would save about 40 % of the LES and
//!   of the right-hand sides, at a ±3 dB scatter per band).
//! * The aero pass factorises each band's operator once more (the rolling pass has already
//!   factorised the same matrix): shared factorisations would save one LU per band.
//! * The default record (1536 steps, 5 blocks of 256 samples) is far shorter than the
//!   seed's 10 000 steps: the band levels have the scatter of a 5-block Welch average
//!   (about ±2 dB for one bin), and nothing below 200 Hz is resolved.
//! * The source region is limited by the 2.0 m, 2-span air: |x| ≤ 0.6 m, y ≤ 1.05 m,
//!   z ≤ 0.95 m, so the wheel's wake is cut 0.6 m downstream (the taper keeps the cut
//!   quiet) and the flow above the wheel top is left out. The seed's 4.25 m air holds the
//!   whole box.
//! * The 2 cm grid resolves eddies up to about 1.2 kHz (f_max above); no wall model.
//! * The image integral (the full chain's, and `auto`'s above 200 Hz) has no scattering and
//!   shielding by the wheel and the rail; the 3-D air that has them is unresolved above
//!   200 Hz and images the source along x (see above).
//! * Volume quadrupoles only: the surface (Curle) dipole of the wheel and rail is not a
//!   separate source (the immersed solids are holes in the acoustic mesh).
//! * `--model analytic` has no acoustic FE domain: `--aero` with it is an error.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use railnoise_core::{Band, BandSet, Receiver};
use railnoise_flow::{FlowError, FlowObserver, RunOptions, Snapshot, WheelRailCase};
use railnoise_lighthill::{
    ImageIntegral, LighthillAccumulator, LighthillError, RigidPlane, SourceMapping, SourceRegion,
    WelchPlan,
};
use railnoise_post::Weighting;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::band_solver::{BandRhs, BandSolver};
use crate::fe_chain::domain::{refine, AirDomain, AirGeometry};
use crate::fe_chain::{FeChainError, FeOptions};
use crate::pipeline::PipelineError;
use crate::store::{content_hash, ArtifactStore, StageKey, StoreError};
use crate::Scenario;

pub mod report;

/// Errors of the aero stage.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum AeroError {
    /// The source region is not inside the acoustic domain.
    #[error(
        "the Lighthill source region x ∈ [{:.3}, {:.3}], y ∈ [{:.3}, {:.3}], z ∈ [{:.3}, {:.3}] m \
         is not inside the acoustic domain of the {band_hz} Hz band (the seed computes rolling \
         and aero noise in one domain); narrow aero.region_x, aero.region_y or aero.region_z",
        lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]
    )]
    SourceOutsideDomain {
        /// Lower corner of the source region's support, m.
        lo: [f64; 3],
        /// Upper corner, m.
        hi: [f64; 3],
        /// The band whose domain was checked, Hz.
        band_hz: f64,
    },
    /// The aero stage needs the FE acoustic domain.
    #[error(
        "--aero (aero.enabled) needs the acoustic FE domain: run with --model fe (the analytic \
         rolling model has no acoustic mesh to put the Lighthill sources in)"
    )]
    NeedsFeModel,
    /// No DFT bin falls in any band below the cut-off.
    #[error(
        "no DFT bin of the record (spacing {bin_spacing_hz:.3} Hz) lies in a band below the \
         LES cut-off {cutoff_hz:.0} Hz; raise aero.block_len or lower les.grid.spacing"
    )]
    NoBins {
        /// Bin spacing, Hz.
        bin_spacing_hz: f64,
        /// The grid's cut-off, Hz.
        cutoff_hz: f64,
    },
    /// The record is shorter than one Welch block.
    #[error(
        "aero.recorded_steps = {recorded} is shorter than one block (aero.block_len {block} × \
         aero.sample_every {every} = {need} steps)"
    )]
    RecordTooShort {
        /// Recorded steps.
        recorded: u64,
        /// Block length, samples.
        block: u64,
        /// Steps per sample.
        every: u64,
        /// Steps needed.
        need: u64,
    },
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] crate::ScenarioError),
    /// The flow solver failed.
    #[error("aero LES")]
    Flow(#[from] FlowError),
    /// The Lighthill stage failed.
    #[error("Lighthill source")]
    Lighthill(#[from] LighthillError),
    /// The acoustic domain failed.
    #[error("aero acoustics")]
    Pipeline(#[from] Box<PipelineError>),
    /// The FE chain's domain failed.
    #[error("aero acoustic domain")]
    FeChain(#[from] Box<FeChainError>),
    /// The artifact store failed (the bands and the accumulator states live in `OUT/store`).
    #[error("aero stage")]
    Store(#[from] StoreError),
    /// Reading or writing a file failed.
    #[error("{file}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A run stopped on purpose (`RAILNOISE_AERO_STOP_AFTER_STEPS` / `_BANDS`, for tests of
    /// the resume).
    #[error("aero stage stopped on purpose ({what})")]
    Stopped {
        /// Where it stopped.
        what: String,
    },
}

impl From<PipelineError> for AeroError {
    fn from(e: PipelineError) -> Self {
        AeroError::Pipeline(Box::new(e))
    }
}

impl From<FeChainError> for AeroError {
    fn from(e: FeChainError) -> Self {
        AeroError::FeChain(Box::new(e))
    }
}

fn io(file: &Path) -> impl FnOnce(std::io::Error) -> AeroError + '_ {
    move |source| AeroError::Io {
        file: file.display().to_string(),
        source,
    }
}

/// How a band is covered by the LES and the record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BandStatus {
    /// Below the grid cut-off and at least two bin spacings wide.
    Resolved,
    /// Narrower than two bin spacings of the record.
    BelowRecord,
    /// The band's upper edge is above the grid cut-off (only the bins below it count).
    PartlyAboveCutoff,
    /// No bin below the cut-off: no aero level.
    AboveCutoff,
}

impl BandStatus {
    /// The name in tables.
    pub fn name(self) -> &'static str {
        match self {
            BandStatus::Resolved => "resolved",
            BandStatus::BelowRecord => "below_record",
            BandStatus::PartlyAboveCutoff => "partly_above_cutoff",
            BandStatus::AboveCutoff => "above_cutoff",
        }
    }
}

/// Everything the aero stage is made of, derived from the scenario (no work done yet).
#[derive(Debug, Clone)]
pub struct AeroSetup {
    /// The LES.
    pub case: WheelRailCase,
    /// The source region on the LES grid.
    pub region: SourceRegion,
    /// The Welch plan.
    pub plan: WelchPlan,
    /// The grid's cut-off U/(4Δx), Hz.
    pub cutoff_hz: f64,
    /// First recorded step (`les.startup_steps`).
    pub start_step: u64,
    /// Total LES steps.
    pub total_steps: u64,
    /// Steps per sample.
    pub sample_every: u64,
    /// LES box, lower and upper corners, m.
    pub les_box: ([f64; 3], [f64; 3]),
    /// The bands.
    pub bands: BandSet,
    /// Per band: its status and the indices (into `plan.bins`) of its bins.
    pub band_bins: Vec<(BandStatus, Vec<usize>)>,
    /// LES cells.
    pub les_cells: usize,
    /// Steps between checkpoints (a multiple of `sample_every`; 0: none).
    pub checkpoint_every: u64,
    /// The free stream taken out of the velocity before T_ij is formed
    /// (`aero.subtract_free_stream`; zero when off), m/s.
    pub reference_velocity: [f64; 3],
}

impl AeroSetup {
    /// The setup of scenario `s`.
    pub fn new(s: &Scenario) -> Result<AeroSetup, AeroError> {
        s.validate()?;
        let a = &s.aero;
        let mut case = s.les_case();
        case.speed = s.operation.speed_m_per_s();
        let grid = case.grid()?;
        let res = case.resolution()?;
        let cutoff_hz = res.cutoff_frequency_4;
        let every = a.sample_every as u64;
        let sample_dt = every as f64 * case.dt;
        let block = a.block_len as usize;
        let recorded = a.recorded_steps as u64;
        let need = block as u64 * every;
        if recorded < need {
            return Err(AeroError::RecordTooShort {
                recorded,
                block: block as u64,
                every,
                need,
            });
        }
        let hop = ((block as f64 * (1.0 - a.overlap)).round() as u64).max(1);
        let samples = recorded / every;
        let blocks = ((samples - block as u64) / hop + 1) as usize;
        let bands = s.bands.band_set().map_err(crate::ScenarioError::from)?;
        let df = 1.0 / (block as f64 * sample_dt);
        let plan = WelchPlan::for_bands(&bands, cutoff_hz, block, a.overlap, sample_dt, blocks)
            .map_err(|e| match e {
                LighthillError::Inconsistent { .. } => AeroError::NoBins {
                    bin_spacing_hz: df,
                    cutoff_hz,
                },
                e => e.into(),
            })?;
        // the region: the LES box minus the margin, clipped to aero.region_*, in region cells
        // of coarsen³ LES cells
        let m = a.margin_cells as f64;
        let lo = [grid.xf(0), grid.yf(0), grid.zf(0)];
        let hi = [grid.xf(grid.nx), grid.yf(grid.ny), grid.zf(grid.nz)];
        let h = grid.min_spacing();
        let eps = 1e-9 * h;
        let want = [a.region_x, a.region_y, a.region_z];
        let min = [0, 1, 2].map(|d| (lo[d] + m * h + eps).max(want[d][0]));
        let max = [0, 1, 2].map(|d| (hi[d] - m * h - eps).min(want[d][1]));
        let region = SourceRegion::from_box_coarse(
            &grid,
            min,
            max,
            [a.taper, a.taper, a.taper_z],
            a.coarsen as usize,
        )?;
        let band_bins = bands
            .iter()
            .map(|b| {
                let idx: Vec<usize> = plan
                    .bins
                    .iter()
                    .enumerate()
                    .filter(|(_, &k)| b.contains(plan.frequency(k)))
                    .map(|(i, _)| i)
                    .collect();
                let status = if idx.is_empty() {
                    if b.lower_hz >= cutoff_hz {
                        BandStatus::AboveCutoff
                    } else {
                        BandStatus::BelowRecord
                    }
                } else if b.upper_hz > cutoff_hz {
                    BandStatus::PartlyAboveCutoff
                } else if b.width_hz() < 2.0 * df {
                    BandStatus::BelowRecord
                } else {
                    BandStatus::Resolved
                };
                (status, idx)
            })
            .collect();
        let start_step = s.les.startup_steps as u64;
        // a multiple of the sample interval, so a resumed run samples the same steps
        let checkpoint_every = (s.les.grid.checkpoint_every as u64).div_ceil(every) * every;
        let reference_velocity = if a.subtract_free_stream {
            [case.speed, 0.0, 0.0]
        } else {
            [0.0; 3]
        };
        Ok(AeroSetup {
            reference_velocity,
            checkpoint_every,
            les_cells: grid.cells(),
            case,
            region,
            plan,
            cutoff_hz,
            start_step,
            total_steps: start_step + recorded,
            sample_every: every,
            les_box: (lo, hi),
            bands,
            band_bins,
        })
    }

    /// The image integral's planes: the slab top (the LES box's floor, rigid) and the half
    /// model's symmetry plane y = 0 (the axle's other wheel, as in the FE domain).
    pub fn image_planes(&self) -> [RigidPlane; 2] {
        [
            RigidPlane { axis: 1, at: 0.0 },
            RigidPlane {
                axis: 2,
                at: self.les_box.0[2],
            },
        ]
    }

    /// Angular frequency of kept bin index `k` (into `plan.bins`), rad/s.
    fn bin_omega(&self, k: usize) -> f64 {
        2.0 * std::f64::consts::PI * self.plan.frequency(self.plan.bins[k])
    }

    /// Bin spacing, Hz.
    pub fn bin_spacing_hz(&self) -> f64 {
        self.plan.resolution_hz()
    }

    /// The lowest band with status `resolved`, nominal Hz.
    pub fn lowest_resolved_hz(&self) -> Option<f64> {
        self.bands
            .iter()
            .zip(&self.band_bins)
            .find(|(_, (s, _))| *s == BandStatus::Resolved)
            .map(|(b, _)| b.nominal_hz)
    }

    /// The identity of the LES and the record (the checkpoint key).
    fn les_key(&self) -> String {
        serde_json::json!({
            "program": format!("railnoise {}", env!("CARGO_PKG_VERSION")),
            "case": self.case,
            "region": self.region,
            "plan": self.plan,
            "start_step": self.start_step,
            "sample_every": self.sample_every,
            "reference_velocity": self.reference_velocity,
        })
        .to_string()
    }
}

/// The acoustic domain of each band.
pub trait BandDomains {
    /// The domain of band `band` (index into the scenario's band set), built if needed.
    fn domain(&mut self, band: usize) -> Result<&mut dyn BandSolver, AeroError>;
    /// The identity of band `band`'s domain: equal keys share one source mapping, and the key
    /// goes into the band's artifact key.
    fn key(&self, band: usize) -> String;
    /// The receivers' positions, m, in the order of every band domain's
    /// [`BandSolver::receivers`] (the image integral's receivers; known without building a
    /// domain).
    fn receiver_positions(&self) -> Vec<[f64; 3]>;
    /// P2 elements per wavelength of band `band`'s domain at the band's upper edge (`None`:
    /// not known, the domain is taken as resolved). A band whose domain is not resolved
    /// ([`crate::fe_chain::accuracy::RESOLVED_ERROR`]) is propagated by the image integral
    /// instead (see the module documentation).
    fn elements_per_wavelength(&self, _band: usize) -> Option<f64> {
        None
    }
}

/// The FE chain's air domains (`--model fe`), at the refinement levels it chooses per band.
pub struct FeDomains {
    mesh0: railnoise_mesh::Mesh,
    geometry: AirGeometry,
    levels: Vec<usize>,
    /// Per band: P2 elements per wavelength at its upper edge on its level.
    epw: Vec<f64>,
    mesh_hash: String,
    scenario: Scenario,
    receivers: Vec<Receiver>,
    current: Option<AirDomain>,
}

impl FeDomains {
    /// The domains of `s` with the FE options `o` (`work`: where a `.geo` is meshed).
    pub fn new(s: &Scenario, o: &FeOptions, work: Option<&Path>) -> Result<FeDomains, AeroError> {
        let (mesh0, geometry, levels) = crate::fe_chain::band_levels(s, o, work)?;
        let mesh_hash = content_hash(&mesh0)?;
        let epw = crate::fe_chain::level_elements_per_wavelength(s, &mesh0, &levels)?;
        Ok(FeDomains {
            mesh0,
            geometry,
            levels,
            epw,
            mesh_hash,
            scenario: s.clone(),
            receivers: s
                .receivers
                .iter()
                .flat_map(|set| set.receivers.iter().cloned())
                .collect(),
            current: None,
        })
    }
}

impl BandDomains for FeDomains {
    fn domain(&mut self, band: usize) -> Result<&mut dyn BandSolver, AeroError> {
        let level = self.levels.get(band).copied().unwrap_or(0);
        if self.current.as_ref().is_none_or(|d| d.level != level) {
            drop(self.current.take());
            let mut mesh = self.mesh0.clone();
            for _ in 0..level {
                mesh = refine(&mesh, &self.geometry)?.0;
            }
            self.current = Some(AirDomain::new(
                level,
                mesh,
                &self.geometry,
                self.scenario.air,
                self.scenario.acoustic_domain.infinite_element_order as usize,
                self.receivers.clone(),
            )?);
        }
        match self.current.as_mut() {
            Some(d) => Ok(d),
            None => Err(FeChainError::AirMesh {
                message: "air domain not built".into(),
            }
            .into()),
        }
    }

    fn key(&self, band: usize) -> String {
        format!(
            "fe-air|{}|level {}|ie {}",
            self.mesh_hash,
            self.levels.get(band).copied().unwrap_or(0),
            self.scenario.acoustic_domain.infinite_element_order
        )
    }

    fn elements_per_wavelength(&self, band: usize) -> Option<f64> {
        self.epw.get(band).copied()
    }

    fn receiver_positions(&self) -> Vec<[f64; 3]> {
        self.receivers.iter().map(|r| r.position()).collect()
    }
}

/// How a band's aero sources reached the receivers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AeroAcoustics {
    /// The acoustic FE domain (with the bodies' scattering).
    #[default]
    FeDomain,
    /// The image integral over the slab-top and symmetry planes (the FE domain does not
    /// resolve the band; no scattering by the wheel and rail).
    ImageIntegral,
    /// No bin in the band: nothing propagated.
    None,
}

impl AeroAcoustics {
    /// The name in the tables.
    pub fn name(self) -> &'static str {
        match self {
            AeroAcoustics::FeDomain => "fe-domain",
            AeroAcoustics::ImageIntegral => "image-integral",
            AeroAcoustics::None => "none",
        }
    }
}

/// One band of the aero stage (the resume artifact).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AeroBand {
    /// The hash of its `aero_band` [`StageKey`] (everything that made it).
    pub key: String,
    /// Nominal centre, Hz.
    pub band_hz: f64,
    /// Status.
    pub status: BandStatus,
    /// Frequencies of the band's bins, Hz.
    pub bins_hz: Vec<f64>,
    /// Welch blocks.
    pub blocks: usize,
    /// Mean square aero pressure per receiver, Pa² (empty when the band has no bin).
    pub mean_square: Vec<f64>,
    /// Acoustic cells carrying source and quadrature points in the region (0 if no bin).
    pub mapped_cells: usize,
    /// Quadrature points.
    pub mapped_points: usize,
    /// Seconds: building the source mapping, when this band built it.
    pub mapping_s: f64,
    /// Seconds: the band's sources (∂_jT̂_ij on the region per bin and block; their mapping
    /// onto the mesh runs inside the solve).
    pub sources_s: f64,
    /// Seconds: factorisation, right-hand sides on the mesh, solves and receiver evaluation.
    pub solve_s: f64,
    /// How the band was propagated: the FE domain where it resolves the band, else the
    /// image integral.
    #[serde(default)]
    pub acoustics: AeroAcoustics,
    /// P2 elements per wavelength of the band's FE domain at its upper edge (`None`: not
    /// known).
    #[serde(default)]
    pub elements_per_wavelength: Option<f64>,
    /// The image integral's mean square per receiver, Pa² (every band with bins: beside
    /// the FE domain's, the cross-check of the two).
    #[serde(default)]
    pub image_mean_square: Vec<f64>,
    /// Seconds: the image integral.
    #[serde(default)]
    pub image_s: f64,
}

/// What the aero stage produced.
#[derive(Debug, Clone, Serialize)]
pub struct AeroResults {
    /// Per band.
    pub bands: Vec<AeroBand>,
    /// The grid cut-off U/(4Δx), Hz.
    pub cutoff_hz: f64,
    /// Bin spacing, Hz.
    pub bin_spacing_hz: f64,
    /// The lowest resolved band, Hz.
    pub lowest_resolved_hz: Option<f64>,
    /// Welch blocks.
    pub blocks: usize,
    /// Samples per block.
    pub block_len: usize,
    /// Steps per sample.
    pub sample_every: u64,
    /// LES steps in all (start-up + recorded).
    pub les_steps: u64,
    /// LES cells.
    pub les_cells: usize,
    /// LES cells per direction.
    pub les_dims: [usize; 3],
    /// Source-region cells.
    pub region_cells: usize,
    /// LES steps computed in this run.
    pub les_steps_run: u64,
    /// Seconds of LES (and accumulation) in this run.
    pub les_s: f64,
    /// LES cell-steps per second in this run (0 if none ran).
    pub cell_steps_per_s: f64,
    /// Bands computed in this run.
    pub computed_bands: usize,
    /// Seconds of this run.
    pub elapsed_s: f64,
}

/// Progress of the aero stage.
pub struct AeroProgress<'a> {
    /// Units done (LES steps, then bands).
    pub done: u64,
    /// Units in all.
    pub total: u64,
    /// What is happening.
    pub message: &'a str,
}

/// Options of a run (the stop points simulate a kill, for tests of the resume).
#[derive(Debug, Clone, Default)]
pub struct AeroOptions {
    /// Stop the LES after this step (checkpoint and accumulator state written).
    pub stop_after_steps: Option<u64>,
    /// Stop after this many bands computed.
    pub stop_after_bands: Option<usize>,
}

impl AeroOptions {
    /// From `RAILNOISE_AERO_STOP_AFTER_STEPS` and `RAILNOISE_AERO_STOP_AFTER_BANDS`.
    pub fn from_env() -> AeroOptions {
        let get = |k: &str| std::env::var(k).ok().and_then(|v| v.parse().ok());
        AeroOptions {
            stop_after_steps: get("RAILNOISE_AERO_STOP_AFTER_STEPS"),
            stop_after_bands: get("RAILNOISE_AERO_STOP_AFTER_BANDS").map(|v: u64| v as usize),
        }
    }
}

/// Bump when the stage's numbers change for the same inputs (2: the bands and accumulator
/// states moved into the artifact store, SHA-256 keys; 3: the free stream taken out of
/// T_ij by default; 4: bands the FE domain does not resolve propagated by the image
/// integral, which every band also carries).
const AERO_VERSION: u32 = 4;

/// The store stage of one aero band.
pub const AERO_BAND_STAGE: &str = "aero_band";

/// The store stage of the accumulator's state at an LES checkpoint.
pub const ACCUMULATOR_STAGE: &str = "aero_accumulator";

/// The accumulator as a flow observer that persists its state at every checkpoint, in the
/// artifact store under the LES key and the step.
struct Recorder {
    acc: LighthillAccumulator,
    store: Option<ArtifactStore>,
    les: String,
    step: u64,
    last_flushed: Option<u64>,
    /// The state at the checkpoint's step was absent or corrupted: the LES must start again.
    lost_state: bool,
}

impl Recorder {
    fn state_key(&self, step: u64) -> Result<StageKey, StoreError> {
        StageKey::new(
            ACCUMULATOR_STAGE,
            AERO_VERSION,
            &(self.les.as_str(), step),
            &[],
        )
    }
}

fn observer_error(what: &str, e: impl std::error::Error + Send + Sync + 'static) -> FlowError {
    FlowError::Observer {
        observer: format!("Lighthill accumulator {what}"),
        source: Box::new(e),
    }
}

impl FlowObserver for Recorder {
    fn start(&mut self, step: u64, _every: u64) -> Result<(), FlowError> {
        self.step = step;
        let Some(store) = self.store.clone() else {
            return Ok(());
        };
        let store_err = |e| observer_error("state in the artifact store", e);
        if step == 0 {
            // a fresh LES: the states of earlier records answer for nothing
            return store.retain(ACCUMULATOR_STAGE, &[]).map_err(store_err);
        }
        let key = self.state_key(step).map_err(store_err)?;
        let Some(bytes) = store.get_bytes(&key).map_err(store_err)? else {
            self.lost_state = true;
            return Err(FlowError::Checkpoint {
                path: store.path_of(&key).display().to_string(),
                message: format!("no sound accumulator state at step {step}"),
            });
        };
        self.acc
            .restore_state(&bytes)
            .map_err(|e| observer_error(&format!("state {key}"), e))?;
        // the states of other steps are not needed any more
        store
            .retain(ACCUMULATOR_STAGE, &[&key])
            .map_err(store_err)?;
        self.last_flushed = Some(step);
        Ok(())
    }

    fn observe(&mut self, s: &Snapshot<'_>) -> Result<(), FlowError> {
        self.step = s.step;
        self.acc.observe(s)
    }

    fn flush(&mut self) -> Result<(), FlowError> {
        let Some(store) = self.store.clone() else {
            return Ok(());
        };
        let store_err = |e| observer_error("state in the artifact store", e);
        let key = self.state_key(self.step).map_err(store_err)?;
        store
            .put_bytes(&key, &self.acc.save_state())
            .map_err(store_err)?;
        // keep this state and the one before (the checkpoint may still be the previous one)
        let before = match self.last_flushed {
            Some(s) if s != self.step => Some(self.state_key(s).map_err(store_err)?),
            _ => None,
        };
        let keep: Vec<&StageKey> = std::iter::once(&key).chain(before.as_ref()).collect();
        store.retain(ACCUMULATOR_STAGE, &keep).map_err(store_err)?;
        self.last_flushed = Some(self.step);
        Ok(())
    }
}

/// Everything one aero band's result depends on (its [`StageKey`]'s inputs).
#[derive(Serialize)]
struct AeroBandInputs<'a> {
    /// The scenario without `title` and `bands` (the bins of all bands are in `les`).
    scenario: &'a serde_json::Value,
    /// The LES, the source region and the record ([`AeroSetup::les_key`]).
    les: &'a str,
    /// The acoustic domain ([`BandDomains::key`]).
    domain: &'a str,
    /// Nominal, exact centre, lower and upper edge, Hz.
    band_hz: [f64; 4],
}

/// The `aero_band` keys of every band of `s` in `domains`.
pub fn aero_band_keys(s: &Scenario, domains: &dyn BandDomains) -> Result<Vec<StageKey>, AeroError> {
    let setup = AeroSetup::new(s)?;
    band_keys(s, &setup, domains)
}

fn band_keys(
    s: &Scenario,
    setup: &AeroSetup,
    domains: &dyn BandDomains,
) -> Result<Vec<StageKey>, AeroError> {
    let mut scenario = serde_json::to_value(s).map_err(|e| StoreError::Serialize {
        stage: AERO_BAND_STAGE.into(),
        what: "inputs",
        source: e.into(),
    })?;
    if let Some(m) = scenario.as_object_mut() {
        m.remove("title");
        m.remove("bands");
    }
    let les = setup.les_key();
    setup
        .bands
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let inputs = AeroBandInputs {
                scenario: &scenario,
                les: &les,
                domain: &domains.key(i),
                band_hz: [b.nominal_hz, b.centre_hz, b.lower_hz, b.upper_hz],
            };
            Ok(StageKey::new(AERO_BAND_STAGE, AERO_VERSION, &inputs, &[])?)
        })
        .collect()
}

/// One aero band of a dry run: `{"name","key","cached","band_hz"}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroBandStatus {
    /// The store stage, [`AERO_BAND_STAGE`].
    pub name: String,
    /// The key's hash (64 hex digits).
    pub key: String,
    /// Whether the artifact is in the store (not verified: see `ArtifactStore::contains`).
    pub cached: bool,
    /// Nominal centre, Hz.
    pub band_hz: f64,
}

/// The aero bands of `s` in `domains`, their keys and whether each is in `store`, without
/// computing anything (`run --dry-run --aero`).
pub fn plan_aero(
    s: &Scenario,
    domains: &dyn BandDomains,
    store: Option<&ArtifactStore>,
) -> Result<Vec<AeroBandStatus>, AeroError> {
    let setup = AeroSetup::new(s)?;
    let keys = band_keys(s, &setup, domains)?;
    Ok(setup
        .bands
        .iter()
        .zip(&keys)
        .map(|(b, k)| AeroBandStatus {
            name: AERO_BAND_STAGE.into(),
            key: k.hash().to_string(),
            cached: store.is_some_and(|st| st.contains(k)),
            band_hz: b.nominal_hz,
        })
        .collect())
}

/// Run the LES and the accumulator (resuming from the checkpoint in `dir` and the state in
/// `store` when given); the finished blocks.
fn run_les(
    setup: &AeroSetup,
    dir: Option<&Path>,
    store: Option<&ArtifactStore>,
    o: &AeroOptions,
    memory_limit_bytes: u64,
    progress: &dyn Fn(AeroProgress<'_>),
    total_units: u64,
) -> Result<(LighthillAccumulator, u64, f64), AeroError> {
    let key = setup.les_key();
    let checkpoint = dir.map(|d| d.join("les_checkpoint.bin"));
    let remove_checkpoint = |why: &str| -> Result<(), AeroError> {
        if let Some(cp) = checkpoint.as_ref().filter(|cp| cp.exists()) {
            tracing::warn!("{}: {why}; the LES starts again", cp.display());
            std::fs::remove_file(cp).map_err(io(cp))?;
        }
        Ok(())
    };
    if let Some(d) = dir {
        // a checkpoint of other inputs is stale: start again
        let kf = d.join("les_key.json");
        let old = std::fs::read_to_string(&kf).ok();
        if old.as_deref() != Some(key.as_str()) {
            remove_checkpoint("made from other inputs")?;
            std::fs::write(&kf, &key).map_err(io(&kf))?;
        }
    }
    let steps = o
        .stop_after_steps
        .map_or(setup.total_steps, |s| s.min(setup.total_steps));
    let opts = RunOptions {
        steps,
        snapshot_every: setup.sample_every,
        checkpoint_every: if dir.is_some() {
            setup.checkpoint_every
        } else {
            0
        },
        checkpoint: checkpoint.clone(),
        checkpoint_key: key.clone(),
        // SIGINT/SIGTERM: stop after the step, with the checkpoint and the accumulator flushed
        interrupt: Some(crate::interrupt::flag()),
    };
    // at most twice: once more from step 0 when the checkpoint's accumulator state is lost
    let mut attempt = 0;
    let (rec, first, last, les_s) = loop {
        let mut rec = Recorder {
            acc: LighthillAccumulator::new(
                setup.plan.clone(),
                setup.region.clone(),
                setup.start_step,
                memory_limit_bytes,
            )?
            .with_reference_velocity(setup.reference_velocity),
            store: store.cloned(),
            les: key.clone(),
            step: 0,
            last_flushed: None,
            lost_state: false,
        };
        let mut solver = setup.case.build()?;
        let t0 = Instant::now();
        let mut first: Option<u64> = None;
        let mut last = 0u64;
        let ran = railnoise_flow::run(&mut solver, &opts, &mut [&mut rec], |r| {
            if first.is_none() {
                first = Some(r.step - 1);
            }
            last = r.step;
            if r.step % 10 == 0 {
                progress(AeroProgress {
                    done: r.step,
                    total: total_units,
                    message: "aero LES",
                });
            }
        });
        match ran {
            Err(_) if rec.lost_state && attempt == 0 => {
                remove_checkpoint("its accumulator state is missing or corrupted")?;
                attempt += 1;
            }
            Err(e) => return Err(e.into()),
            Ok(_) => break (rec, first, last, t0.elapsed().as_secs_f64()),
        }
    };
    let run_steps = first.map_or(0, |f| last - f);
    if steps < setup.total_steps {
        return Err(AeroError::Stopped {
            what: format!("LES at step {steps}"),
        });
    }
    Ok((rec.acc, run_steps, les_s))
}

/// Run the aero stage of scenario `s` in `domains`; with `out` (the run's output folder),
/// every finished band and the accumulator's state at each LES checkpoint go into the
/// artifact store `out/store` (the FE chain's), the LES checkpoint into `out/aero/`, and a
/// rerun resumes.
pub fn run_aero(
    s: &Scenario,
    domains: &mut dyn BandDomains,
    out: Option<&Path>,
    o: &AeroOptions,
    progress: &dyn Fn(AeroProgress<'_>),
) -> Result<AeroResults, AeroError> {
    let start = Instant::now();
    let setup = AeroSetup::new(s)?;
    let dir = out.map(|d| d.join("aero"));
    if let Some(d) = &dir {
        std::fs::create_dir_all(d).map_err(io(d))?;
    }
    let dir = dir.as_deref();
    let store = out
        .map(|d| ArtifactStore::open(&d.join("store")))
        .transpose()?;
    let bands: Vec<Band> = setup.bands.iter().collect();
    let keys = band_keys(s, &setup, domains)?;
    let mut rows: Vec<Option<AeroBand>> = keys
        .iter()
        .map(|k| match &store {
            Some(st) => st.get::<AeroBand>(k),
            None => Ok(None),
        })
        .collect::<Result<_, _>>()?;
    let need: Vec<usize> = (0..bands.len()).filter(|&i| rows[i].is_none()).collect();
    let total_units = setup.total_steps + bands.len() as u64;
    let sup = setup.region.support;
    let (lo, hi) = (sup.map(|a| a[0]), sup.map(|a| a[1]));
    // per band: whether its FE domain resolves it (else the image integral)
    let image_only = s.aero.acoustics == crate::scenario::AeroAcousticsChoice::ImageIntegral;
    let fe_bands: Vec<bool> = (0..bands.len())
        .map(|i| {
            !image_only
                && domains.elements_per_wavelength(i).is_none_or(|e| {
                    crate::fe_chain::accuracy::expected_rel_error(e)
                        <= crate::fe_chain::accuracy::RESOLVED_ERROR
                })
        })
        .collect();
    // one domain: check the box before the LES runs
    if let Some(&i) = need
        .iter()
        .find(|&&i| !setup.band_bins[i].1.is_empty() && fe_bands[i])
    {
        progress(AeroProgress {
            done: 0,
            total: total_units,
            message: "aero: acoustic domain",
        });
        let d = domains.domain(i)?;
        if !d.encloses(lo, hi) {
            return Err(AeroError::SourceOutsideDomain {
                lo,
                hi,
                band_hz: bands[i].nominal_hz,
            });
        }
    }
    let mut acc: Option<LighthillAccumulator> = None;
    let images = ImageIntegral::new(&setup.region, &setup.image_planes())?;
    let points = domains.receiver_positions();
    let (mut les_steps_run, mut les_s) = (0u64, 0.0);
    let memory_limit = (s.aero.memory_limit_mb * 1e6) as u64;
    let mut mapping: Option<(String, Arc<SourceMapping>)> = None;
    let mut computed = 0usize;
    for (i, b) in bands.iter().enumerate() {
        if rows[i].is_some() {
            continue;
        }
        let (status, idx) = &setup.band_bins[i];
        if o.stop_after_bands.is_some_and(|n| computed >= n) {
            return Err(AeroError::Stopped {
                what: format!("after {computed} bands"),
            });
        }
        let mut row = AeroBand {
            key: keys[i].hash().to_string(),
            band_hz: b.nominal_hz,
            status: *status,
            bins_hz: idx
                .iter()
                .map(|&k| setup.plan.frequency(setup.plan.bins[k]))
                .collect(),
            blocks: 0,
            mean_square: vec![],
            mapped_cells: 0,
            mapped_points: 0,
            mapping_s: 0.0,
            sources_s: 0.0,
            solve_s: 0.0,
            acoustics: AeroAcoustics::None,
            elements_per_wavelength: domains.elements_per_wavelength(i),
            image_mean_square: vec![],
            image_s: 0.0,
        };
        let fe_resolved = fe_bands[i];
        if !idx.is_empty() {
            if acc.is_none() {
                let (a, n, t) = run_les(
                    &setup,
                    dir,
                    store.as_ref(),
                    o,
                    memory_limit,
                    progress,
                    total_units,
                )?;
                acc = Some(a);
                les_steps_run = n;
                les_s = t;
            }
            let blocks = acc.as_ref().map_or(&[][..], |a| a.blocks());
            progress(AeroProgress {
                done: setup.total_steps + i as u64,
                total: total_units,
                message: "aero: band acoustics",
            });
            let t = Instant::now();
            row.image_mean_square =
                image_mean_square(&setup, s.air.speed_of_sound, &images, blocks, idx, &points)?;
            row.image_s = t.elapsed().as_secs_f64();
            row.blocks = blocks.len();
            if fe_resolved {
                row.acoustics = AeroAcoustics::FeDomain;
                row.mean_square =
                    fe_mean_square(&setup, domains, i, b, blocks, idx, &mut mapping, &mut row)?;
            } else {
                row.acoustics = AeroAcoustics::ImageIntegral;
                row.mean_square = row.image_mean_square.clone();
            }
        }
        if let Some(st) = &store {
            st.put(&keys[i], &row)?;
        }
        rows[i] = Some(row);
        computed += 1;
        progress(AeroProgress {
            done: setup.total_steps + i as u64 + 1,
            total: total_units,
            message: "aero: band solved",
        });
    }
    let cells_steps = les_steps_run as f64 * setup.les_cells as f64;
    let g = setup.case.grid()?;
    Ok(AeroResults {
        bands: rows.into_iter().flatten().collect(),
        cutoff_hz: setup.cutoff_hz,
        bin_spacing_hz: setup.bin_spacing_hz(),
        lowest_resolved_hz: setup.lowest_resolved_hz(),
        blocks: setup.plan.max_blocks,
        block_len: setup.plan.block_len,
        sample_every: setup.sample_every,
        les_steps: setup.total_steps,
        les_cells: setup.les_cells,
        les_dims: [g.nx, g.ny, g.nz],
        region_cells: setup.region.len(),
        les_steps_run,
        les_s,
        cell_steps_per_s: if les_s > 0.0 {
            cells_steps / les_s
        } else {
            0.0
        },
        computed_bands: computed,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// One band's aero mean square per receiver through its FE domain (`domains`' band `i`):
/// the source mapping (reused from `mapping` while the domain's key is the same), every bin
/// `idx` of every block as a right-hand side of one factorisation at the band centre; the
/// costs and mapping sizes go into `row`.
fn fe_mean_square(
    setup: &AeroSetup,
    domains: &mut dyn BandDomains,
    i: usize,
    b: &Band,
    blocks: &[railnoise_lighthill::BlockSpectrum],
    idx: &[usize],
    mapping: &mut Option<(String, Arc<SourceMapping>)>,
    row: &mut AeroBand,
) -> Result<Vec<f64>, AeroError> {
    let sup = setup.region.support;
    let (lo, hi) = (sup.map(|a| a[0]), sup.map(|a| a[1]));
    let dkey = domains.key(i);
    let d = domains.domain(i)?;
    if !d.encloses(lo, hi) {
        return Err(AeroError::SourceOutsideDomain {
            lo,
            hi,
            band_hz: b.nominal_hz,
        });
    }
    let map = match &mapping {
        Some((k, m)) if *k == dkey => m.clone(),
        _ => {
            let t = Instant::now();
            let m = Arc::new(SourceMapping::new(
                d.fe_space(),
                setup.region.clone(),
                None,
            )?);
            row.mapping_s = t.elapsed().as_secs_f64();
            *mapping = Some((dkey, m.clone()));
            m
        }
    };
    row.mapped_cells = map.n_cells();
    row.mapped_points = map.n_points();
    let t = Instant::now();
    let mut sources = Vec::with_capacity(blocks.len() * idx.len());
    let mut omegas = Vec::with_capacity(sources.capacity());
    for blk in blocks {
        for &k in idx {
            sources.push(map.source(bin_spectrum(blk, k)?)?);
            omegas.push(setup.bin_omega(k));
        }
    }
    row.sources_s = t.elapsed().as_secs_f64();
    let rhs: Vec<BandRhs<'_>> = sources
        .iter()
        .zip(&omegas)
        .map(|(src, &omega)| BandRhs { omega, source: src })
        .collect();
    let t = Instant::now();
    let p = d.solve_band(b.centre_hz, &rhs)?;
    row.solve_s = t.elapsed().as_secs_f64();
    Ok(railnoise_lighthill::band_mean_square(
        p.iter().map(Vec::as_slice),
        d.receivers().len(),
        blocks.len(),
    ))
}

/// Block `blk`'s tensor spectrum at kept bin index `k`.
fn bin_spectrum(
    blk: &railnoise_lighthill::BlockSpectrum,
    k: usize,
) -> Result<&[railnoise_lighthill::Tensor6<railnoise_core::c64>], LighthillError> {
    blk.spectra
        .get(k)
        .map(Vec::as_slice)
        .ok_or_else(|| LighthillError::Inconsistent {
            field: "accumulator".into(),
            message: format!("block without bin {k}"),
        })
}

/// The image integral's band mean square per receiver: every bin `idx` of every block, as
/// the FE path averages them (mean over blocks of Σ_bins |p̂|²/2), each bin at its own k.
fn image_mean_square(
    setup: &AeroSetup,
    c: f64,
    images: &ImageIntegral,
    blocks: &[railnoise_lighthill::BlockSpectrum],
    idx: &[usize],
    points: &[[f64; 3]],
) -> Result<Vec<f64>, AeroError> {
    let mut p = Vec::with_capacity(blocks.len() * idx.len());
    for blk in blocks {
        for &k in idx {
            p.push(images.pressures(bin_spectrum(blk, k)?, setup.bin_omega(k) / c, points)?);
        }
    }
    Ok(railnoise_lighthill::band_mean_square(
        p.iter().map(Vec::as_slice),
        points.len(),
        blocks.len(),
    ))
}

/// The rolling mean squares of an FE run, per receiver and band, Pa²: |p_rail + p_wheel +
/// p_slab|² of its rms phasors (0 where a band lacks the receiver) — what [`combine`] adds
/// the aero mean squares to.
pub fn rolling_mean_squares(fe: &crate::fe_chain::FeResults, receivers: usize) -> Vec<Vec<f64>> {
    (0..receivers)
        .map(|j| {
            fe.bands
                .iter()
                .map(|b| {
                    b.pressures.get(j).map_or(0.0, |p| {
                        let s = p.iter().fold([0.0, 0.0], |s, x| [s[0] + x[0], s[1] + x[1]]);
                        s[0] * s[0] + s[1] * s[1]
                    })
                })
                .collect()
        })
        .collect()
}

/// Aero and rolling noise at one receiver, summed by energy.
#[derive(Debug, Clone, Serialize)]
pub struct AeroReceiver {
    /// Receiver set.
    pub set: String,
    /// Receiver name.
    pub name: String,
    /// Distance from the centre line, m.
    pub y: f64,
    /// Height above the rail top, m.
    pub z: f64,
    /// Aero SPL per band, dB re 20 µPa (`None`: no bin in the band).
    pub aero_db: Vec<Option<f64>>,
    /// Aero overall, dB(A).
    pub aero_dba: f64,
    /// Rolling overall, dB(A).
    pub rolling_dba: f64,
    /// Rolling + aero per band, dB.
    pub total_db: Vec<f64>,
    /// Rolling + aero overall, dB(A).
    pub total_dba: f64,
    /// A-weighted rolling energy over the total.
    pub rolling_share: f64,
}

/// Energy sum of rolling (mean squares per receiver and band, Pa²) and aero.
pub fn combine(
    bands_hz: &[f64],
    receivers: &[(String, Receiver)],
    rolling_ms: &[Vec<f64>],
    aero: &AeroResults,
) -> Vec<AeroReceiver> {
    let p2 = 4e-10;
    let db = |e: f64| 10.0 * (e / p2).log10();
    let gain: Vec<f64> = bands_hz
        .iter()
        .map(|&b| Weighting::A.power_gain(b))
        .collect();
    receivers
        .iter()
        .enumerate()
        .map(|(j, (set, r))| {
            let roll = rolling_ms.get(j).cloned().unwrap_or_default();
            let aer: Vec<Option<f64>> = bands_hz
                .iter()
                .map(|&b| {
                    aero.bands
                        .iter()
                        .find(|x| x.band_hz == b && !x.bins_hz.is_empty())
                        .and_then(|x| x.mean_square.get(j).copied())
                })
                .collect();
            let (mut ea, mut er) = (0.0, 0.0);
            let mut total = Vec::with_capacity(bands_hz.len());
            for (k, g) in gain.iter().enumerate() {
                let a = aer[k].unwrap_or(0.0);
                let rr = roll.get(k).copied().unwrap_or(0.0);
                ea += g * a;
                er += g * rr;
                total.push(db(a + rr));
            }
            AeroReceiver {
                set: set.clone(),
                name: r.name.clone(),
                y: r.y,
                z: r.z,
                aero_db: aer.iter().map(|a| a.map(db)).collect(),
                aero_dba: db(ea),
                rolling_dba: db(er),
                total_db: total,
                total_dba: db(ea + er),
                rolling_share: if ea + er > 0.0 {
                    er / (ea + er)
                } else {
                    f64::NAN
                },
            }
        })
        .collect()
}
