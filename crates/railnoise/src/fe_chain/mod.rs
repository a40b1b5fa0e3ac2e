//! The FE rolling-noise chain of `railnoise run --model fe` (seed §3.1, eq. 2–4 and 7):
//!
//! roughness → FE receptances a_w, a_r → contact force p = R/(a_w + a_r + a_c) → wheel, rail
//! and slab surface vibration → one-way transfer to the air → per-band acoustic FE with
//! infinite elements, one factorisation and three right-hand sides (rail, wheel, slab) →
//! complex pressures at every receiver per component, their complex sum, SPL.
//!
//! Per band, at the band's exact centre frequency f (the band level is the level of the
//! centre frequency, not a band average):
//! - R² is the band's mean-square effective roughness (combined rail + wheel roughness with
//!   the contact filter, [`crate::pipeline::effective_roughness_bands`]);
//! - a_w, a_r are the FE point receptances of the wheel (with its unsprung mass) and of the
//!   track (CHN60 on fasteners on the CRTS II slab) at the contact: the wheel from
//!   [`railnoise_structure::SeedStructure`] (Krylov), the track from the model
//!   `track.model` names ([`track_model`]): `fe-8-span`, the finite model of
//!   `slab_track.spans` spans with the contact at mid-span (the default, the seed's), or
//!   `periodic`, the infinite track from one fastener span (Floquet–Bloch, exact
//!   semi-infinite condensation) with the contact at mid-span or above a fastener
//!   (`track.contact`);
//! - the rms contact force is F = R/|a_w + a_r + a_c|; the wheel is loaded by +F (up), the
//!   rail by −F (down), and their full nodal displacements u give v = iωu on the surfaces
//!   (the periodic track: each span's field from the inverse Floquet transform, the spans
//!   under the air laid end to end);
//! - [`transfer`] maps the wheel's and the track's surface velocity vectors onto the air's
//!   `wheel_surface_air`, `rail_surface_air` and `track_surface_air` (slab) face sets, the
//!   same conservative transfer for both track models (closest-point interpolation, then the
//!   face set's volume velocity over the stretch under the air restored to round-off);
//! - [`domain::AirDomain`] (a [`crate::band_solver::BandSolver`]) factorises
//!   A = K + ikC − k²M (+ infinite elements) once and solves the three right-hand sides;
//! - p_c at each receiver (rms phasors, Pa) gives L_c = 10 lg(|p_c|²/p_ref²) per component
//!   and L_total from |p_rail + p_wheel + p_slab|² (coherent: one force drives all three).
//!
//! The air is a half model (symmetry plane y = 0: both rails and both wheels of the axle
//! radiate in phase) of length two fastener spans with rigid ends (images of the source
//! every 1.3 m along the track), a quarter cylinder of radius 2.0 m about the centre line at
//! ground level closed by infinite elements on the arc (the seed: 4.25 m). Receivers beyond
//! the arc are evaluated in the infinite-element region; receivers at y < 0 (the arc beyond
//! 90°) are mirrored. At up to [`KIRCHHOFF_RECEIVERS`] of them (within [`KIRCHHOFF_MAX_WORK`])
//! the band also records the
//! Kirchhoff–Helmholtz integral (eq. 7) over the arc with the Green function of the
//! rigid-ended region ([`kirchhoff`]), and the report tabulates the two and their difference.
//!
//! Each band is meshed at the refinement level of the fixture that reaches the scenario's
//! elements per wavelength at the band's upper edge within the DOF budget
//! ([`FeOptions::max_dofs`]); the achieved elements per wavelength, the expected error from
//! the sphere convergence table ([`accuracy`]) and whether the band is resolved go into the
//! results.
//!
//! # Strong coupling
//!
//! With `acoustic_domain.coupling = "strong"` (`run --model fe --coupling strong`; the 3-D
//! air and the `fe-8-span` track only) each band is solved one way first, then by the
//! partitioned fixed point of eq. 2 from that solution ([`strong`]): the total pressure
//! loads the wheel and the track through the adjoint of each surface transfer (n out of the
//! air in the transfer: the traction −∫ N p n_s dS, n_s out of the steel), their factorised
//! dynamic stiffness gives the displacement change, the band's air factorisation the new
//! pressures, until the relative change is below 1e-8. The band's `pressures` are then the
//! strong ones, its `coupling` ([`strong::CouplingBand`]) the one-way pressures, the
//! iterations and the largest |ΔL| over every receiver and component; `summary.json`
//! carries `"coupling":{"bands":[{"band_hz","max_delta_db","max_delta_total_db","resolved","iterations"}]}`, `coupling.csv`
//! every level of both and `report.md` a section. The contact force stays the one-way
//! chain's: on the seed at 100 and 125 Hz the fluid loading moves the contact displacement
//! by 9e-6 (wheel) and 1.1e-4 / 1.7e-4 (track) relative, so the force by less than 2e-4.
//! Measured there (coarse test options: level 0, `--wheel-h 0.08 --rail-h 0.2`, IE order 2,
//! dev build): max |ΔL| 0.028 dB at 100 Hz (3 iterations), 0.032 dB at 125 Hz (4), the
//! largest at the low-level lateral receiver L1's wheel component; the run took 32.7 s
//! against the one-way run's 29.5 s (two structural factorisations and 3–4 air and
//! structure solves per band), and its one-way levels equal the one-way run's (to the
//! 1e-4 dB of `receivers.csv`).
//!
//! # Resume and shards
//!
//! Every finished band is stored at once in the run's artifact store (`OUT/store`, stage
//! `acoustic_band`, [`crate::store`]) under a [`StageKey`] of everything the band reads: the
//! scenario without its title and band range, the band's own centre and edges, its
//! mean-square effective roughness, its mesh level, the content of the level-0 air mesh, the
//! FE element sizes and [`CHAIN_VERSION`]. A rerun loads it instead of recomputing; adding a
//! band to the range or renaming the run keeps the others. [`plan_fe`] lists the bands, their
//! keys and whether each is cached without computing anything (`run --dry-run`).
//! [`run_fe_shard`] computes only one shard's bands ([`crate::shard`]: greedy LPT on the
//! expected cost `N_dofs²` of each band's level) and assembles nothing; a later [`run_fe`] on
//! the same store computes what is missing and assembles the results. The VTU files are
//! written beside the store as before, by whichever process computes the band. The 2.5D +
//! axisymmetric path ([`radiation::run_reduced`]) stores and resumes its bands the same way
//! (stage [`REDUCED_BAND_STAGE`]; its module documentation lists the key).
//!
//! With the periodic track, each band also records the finite model's a_r and both models'
//! decay rates ([`track_model::TrackModels`]), and the report compares them with the analytic
//! track ([`report_track`]: `track_models.csv`, `track_models.svg`, a `report.md` section,
//! `track_models` in `summary.json`). The band key covers the whole scenario, so the track
//! model too: a periodic band never answers for an 8-span run. Cost: one periodic
//! condensation per band (dense work in the face DOFs, tens of seconds; see
//! `docs/performance.md`) plus the finite model's Krylov model once; small beside the
//! acoustic factorisations of the upper bands.

pub mod accuracy;
pub mod domain;
pub mod kirchhoff;
pub mod radiation;
pub mod report;
pub mod report_plots;
pub mod report_track;
pub mod strong;
pub mod track_model;
pub mod transfer;

use std::path::{Path, PathBuf};
use std::time::Instant;

use railnoise_core::{c64, BandSet, Quantity, Receiver, Spectrum};
use railnoise_post::Weighting;
use railnoise_structure::SeedStructure;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::band_solver::BandRhs;
use crate::pipeline::{effective_roughness_bands, LabelledSpectrum, PipelineError};
use crate::scenario::{CouplingChoice, FeTrackModel};
use crate::shard::{self, Shard};
use crate::store::{content_hash, ArtifactStore, StageKey, StoreError};
use crate::structures::seed_wheel;
use crate::Scenario;
use domain::{AirDomain, AirGeometry, RAIL_SET, SLAB_SET, WHEEL_SET};
use track_model::{ChainTrack, TrackModels};
use transfer::{structure_normal_velocity_energy, SurfaceMap};

/// Errors of the FE chain.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FeChainError {
    /// A stage of the pipeline (scenario, roughness, structure, post-processing) failed.
    #[error(transparent)]
    Pipeline(Box<PipelineError>),
    /// The structure failed.
    #[error(transparent)]
    Structure(#[from] railnoise_structure::StructureError),
    /// The mesh failed.
    #[error(transparent)]
    Mesh(#[from] railnoise_mesh::MeshError),
    /// The FE space or a solver failed.
    #[error(transparent)]
    Fem(#[from] railnoise_fem::FemError),
    /// The acoustic model failed.
    #[error(transparent)]
    Helmholtz(#[from] railnoise_helmholtz::HelmholtzError),
    /// The structure → air transfer failed.
    #[error(transparent)]
    Coupling(#[from] railnoise_coupling::CouplingError),
    /// A source's load vector failed.
    #[error("acoustic source")]
    Source(#[from] railnoise_fem::SourceError),
    /// A band's factorisation or solve failed.
    #[error("acoustic solve of the {band_hz} Hz band")]
    Solve {
        /// Band centre, Hz.
        band_hz: f64,
        /// The solver's error.
        #[source]
        source: railnoise_fem::FemError,
    },
    /// The air mesh is not what the chain needs.
    #[error("air mesh: {message}")]
    AirMesh {
        /// What is wrong.
        message: String,
    },
    /// The Gmsh program is not installed (a user's own geometry needs it).
    #[error(
        "--air-geo needs the Gmsh program `{program}` (pip install gmsh, or apt install gmsh; \
         or set RAILNOISE_GMSH to its path)"
    )]
    GmshMissing {
        /// The program looked for.
        program: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// Gmsh ran but failed.
    #[error("gmsh failed on {file} ({status}): {stderr}")]
    GmshFailed {
        /// The geometry file.
        file: String,
        /// Exit status.
        status: String,
        /// The end of its error output.
        stderr: String,
    },
    /// A forced mesh cannot resolve a band.
    #[error(
        "band {band_hz} Hz is above the resolution of the forced mesh (--air-mesh/--air-geo/--level): \
         {elements_per_wavelength:.2} elements per wavelength at the band's upper edge, at least \
         {minimum} needed; lower bands.to_hz or give a finer mesh"
    )]
    BandAboveResolution {
        /// Band nominal centre, Hz.
        band_hz: f64,
        /// Elements per wavelength the mesh has there.
        elements_per_wavelength: f64,
        /// The minimum.
        minimum: f64,
    },
    /// An option is out of range.
    #[error("{option} = {value} is out of range: allowed {allowed}")]
    Option {
        /// The option.
        option: String,
        /// The value given.
        value: String,
        /// The allowed range.
        allowed: String,
    },
    /// Reading or writing a file failed.
    #[error("{file}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The artifact store failed.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A run stopped on purpose after some bands (`RAILNOISE_FE_STOP_AFTER`, for tests of
    /// the resume).
    #[error("stopped after {bands} bands (RAILNOISE_FE_STOP_AFTER)")]
    Stopped {
        /// Bands finished.
        bands: usize,
    },
    /// SIGINT or SIGTERM: the bands before are stored, a rerun resumes.
    #[error("{0}")]
    Interrupted(#[from] crate::interrupt::Interrupted),
}

impl From<PipelineError> for FeChainError {
    fn from(e: PipelineError) -> Self {
        FeChainError::Pipeline(Box::new(e))
    }
}

impl From<Box<FeChainError>> for PipelineError {
    fn from(e: Box<FeChainError>) -> Self {
        PipelineError::FeChain(e)
    }
}

fn io(file: &Path) -> impl FnOnce(std::io::Error) -> FeChainError + '_ {
    move |source| FeChainError::Io {
        file: file.display().to_string(),
        source,
    }
}

/// Where the air mesh comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum AirSource {
    /// The committed fixture, refined per band (the default; needs nothing installed).
    Fixture {
        /// Force this refinement level for every band (`None`: chosen per band).
        level: Option<usize>,
    },
    /// A user's own Gmsh mesh (MSH 4.1, linear tets, region `air`, the chain's face sets).
    Msh(PathBuf),
    /// A user's own Gmsh geometry (.geo), meshed by the `gmsh` program.
    Geo(PathBuf),
}

/// Options of the FE chain.
#[derive(Debug, Clone, PartialEq)]
pub struct FeOptions {
    /// Largest acoustic system per band (P2 nodes plus infinite-element DOFs).
    pub max_dofs: usize,
    /// The air mesh.
    pub air: AirSource,
    /// Write `p_<band>.vtu`.
    pub vtu: bool,
    /// FE element size of the wheel (profile) and of the rail (along x), m; `None`: the
    /// defaults of [`crate::structures`].
    pub structure_h: (Option<f64>, Option<f64>),
}

impl Default for FeOptions {
    fn default() -> Self {
        FeOptions {
            max_dofs: 120_000,
            air: AirSource::Fixture { level: None },
            vtu: true,
            structure_h: (None, None),
        }
    }
}

/// Complex pressure, for JSON.
pub type Phasor = [f64; 2];

fn phasor(p: c64) -> Phasor {
    [p.re, p.im]
}

fn complex(p: Phasor) -> c64 {
    c64::new(p[0], p[1])
}

/// Everything one band produced (the resume artifact).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandResult {
    /// The key of everything that made it.
    pub key: String,
    /// Nominal centre, Hz.
    pub band_hz: f64,
    /// Frequency solved (the exact band centre), Hz.
    pub frequency_hz: f64,
    /// Refinement level of the air mesh.
    pub level: usize,
    /// Acoustic unknowns (P2 nodes and infinite-element DOFs).
    pub dofs: usize,
    /// Elements per wavelength at the band's upper edge, largest element of the mesh.
    pub elements_per_wavelength: f64,
    /// The same within 0.5 m of the contact.
    pub elements_per_wavelength_near: f64,
    /// Expected relative pressure error (sphere table at `elements_per_wavelength`).
    pub expected_rel_error: f64,
    /// Expected error at most [`accuracy::RESOLVED_ERROR`].
    pub resolved: bool,
    /// Wheel point receptance at the contact, m/N (re, im).
    pub wheel_receptance: Phasor,
    /// Track point receptance at the contact, m/N.
    pub rail_receptance: Phasor,
    /// rms contact force, N.
    pub force_rms: f64,
    /// Surface mean-square normal velocity on the structure: wheel, rail, slab, (m/s)².
    pub mean_square_velocity: [f64; 3],
    /// ∮|v_n|² dS on the air's surface over the structure's own on the same stretch of
    /// track: rail, wheel, slab (1 for a faithful transfer).
    pub transfer_ratio: [f64; 3],
    /// The transfer's conservation and the Kirchhoff–Helmholtz integral beside the infinite
    /// elements (the 3-D air only).
    #[serde(default)]
    pub checks: BandChecks,
    /// Receiver pressures, rms phasors (Pa): per receiver [rail, wheel, slab].
    pub pressures: Vec<[Phasor; 3]>,
    /// Seconds: building the level (refinement, assembly, symbolic analysis), when this band
    /// built it.
    pub build_s: f64,
    /// Seconds: system fill and numeric factorisation.
    pub factorise_s: f64,
    /// Seconds: three right-hand sides, solves and receiver evaluation.
    pub solve_s: f64,
    /// Seconds: the structural response of the band.
    pub structure_s: f64,
    /// Peak resident memory of the process so far, MB (Linux VmHWM; 0 where unknown).
    pub peak_memory_mb: f64,
    /// The periodic and the finite track side by side (runs with `track.model = "periodic"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_models: Option<TrackModels>,
    /// The strong coupling's record beside the one-way levels (runs with
    /// `acoustic_domain.coupling = "strong"`; `pressures` are then the strong ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling: Option<strong::CouplingBand>,
}

/// A band's checks of the 3-D air path.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BandChecks {
    /// |Q_air − Q_structure| / ∫|v_n| dS of the conservative transfer: rail, wheel, slab
    /// (round-off; [`transfer`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volume_velocity_defect: Option<[f64; 3]>,
    /// The receivers beyond the arc: infinite elements and Kirchhoff–Helmholtz
    /// ([`kirchhoff`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kirchhoff: Vec<kirchhoff::KirchhoffReceiver>,
    /// Seconds the integral took.
    #[serde(default)]
    pub kirchhoff_s: f64,
}

/// The acoustic summary of one band, as `--json` gives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AcousticBand {
    /// Nominal centre, Hz.
    pub band_hz: f64,
    /// Unknowns.
    pub dofs: usize,
    /// Elements per wavelength at the upper edge (largest element).
    pub elements_per_wavelength: f64,
    /// Expected relative error.
    pub expected_rel_error: f64,
    /// Resolved (expected error ≤ 0.12, about 1 dB).
    pub resolved: bool,
    /// `--radiation 2.5d`: axial wavenumbers of the track's 2-D problems.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_kappa: Option<usize>,
    /// `--radiation 2.5d`: circumferential orders of the wheel's meridian problems.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_orders: Option<usize>,
}

/// Fractions of the rolling sound energy (A-weighted, summed over bands and receivers).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shares {
    /// Rail.
    pub rail: f64,
    /// Wheel.
    pub wheel: f64,
    /// Slab.
    pub slab: f64,
}

/// The FE chain's results at one receiver.
#[derive(Debug, Clone, Serialize)]
pub struct FeReceiver {
    /// Receiver set.
    pub set: String,
    /// Receiver name.
    pub name: String,
    /// Distance from the centre line, m.
    pub y: f64,
    /// Height above the rail top, m.
    pub z: f64,
    /// Rail.
    pub rail: LabelledSpectrum,
    /// Wheel.
    pub wheel: LabelledSpectrum,
    /// Slab.
    pub slab: LabelledSpectrum,
    /// Total (complex sum of the three).
    pub total: LabelledSpectrum,
}

/// Everything the FE chain produced.
#[derive(Debug, Clone, Serialize)]
pub struct FeResults {
    /// Bands, nominal Hz.
    pub bands_hz: Vec<f64>,
    /// Per band.
    pub bands: Vec<BandResult>,
    /// Per receiver.
    pub receivers: Vec<FeReceiver>,
    /// Shares of the rolling energy.
    pub shares: Shares,
    /// Radius of the air's arc, m.
    pub radius_m: f64,
    /// Infinite-element radial order.
    pub ie_order: usize,
    /// Bands computed in this run (the rest came from disk).
    pub computed_bands: usize,
    /// Seconds of this run.
    pub elapsed_s: f64,
    /// The radiation model: "3d" (the air domain) or "2.5d" ([`radiation`]).
    pub radiation: String,
    /// Per band, with `--radiation 2.5d`: the reduced models' sizes and times.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub reduced: Vec<radiation::ReducedBand>,
}

impl FeResults {
    /// The per-band acoustic summary.
    pub fn acoustic_bands(&self) -> Vec<AcousticBand> {
        self.bands
            .iter()
            .map(|b| AcousticBand {
                band_hz: b.band_hz,
                dofs: b.dofs,
                elements_per_wavelength: b.elements_per_wavelength,
                expected_rel_error: b.expected_rel_error,
                resolved: b.resolved,
                n_kappa: self
                    .reduced
                    .iter()
                    .find(|r| r.band_hz == b.band_hz)
                    .map(|r| r.n_kappa),
                n_orders: self
                    .reduced
                    .iter()
                    .find(|r| r.band_hz == b.band_hz)
                    .map(|r| r.n_orders),
            })
            .collect()
    }
}

/// Progress of a run: bands done, bands in all, the band just finished.
pub struct FeProgress<'a> {
    /// Bands finished (loaded or computed).
    pub done: usize,
    /// Bands in all.
    pub total: usize,
    /// Bands still to compute.
    pub to_compute: usize,
    /// What is happening.
    pub message: &'a str,
}

/// The version of the `acoustic_band` artifacts and of the structural side the
/// `reduced_band` artifacts share ([`radiation::REDUCED_VERSION`] is theirs alone): bump when
/// the chain's numbers change for the same inputs (every stored band is then recomputed).
pub const CHAIN_VERSION: u32 = 3;
/// The air mesh of level 0, its geometry and the refinement level of each band, as
/// [`run_fe`] chooses them (the aero stage solves in the same domains); `work` is where a
/// `.geo` is meshed.
pub fn band_levels(
    s: &Scenario,
    o: &FeOptions,
    work: Option<&Path>,
) -> Result<(railnoise_mesh::Mesh, AirGeometry, Vec<usize>), FeChainError> {
    let (mesh0, g, levels, _) = air_levels(s, o, work)?;
    Ok((mesh0, g, levels))
}

/// [`band_levels`] and the estimated P2 DOFs of each level.
fn air_levels(
    s: &Scenario,
    o: &FeOptions,
    work: Option<&Path>,
) -> Result<(railnoise_mesh::Mesh, AirGeometry, Vec<usize>, Vec<usize>), FeChainError> {
    let bands = s.bands.band_set().map_err(PipelineError::from)?;
    let c = s.air.speed_of_sound;
    let ie_order = s.acoustic_domain.infinite_element_order as usize;
    let (mesh0, g, forced) = level0(o, work)?;
    let (h0, _) = domain::edge_sizes(&mesh0, 0.5)?;
    let size0 = p2_size(&mesh0)?;
    let (mut levels, est) = plan_levels(
        &bands,
        c,
        h0,
        size0,
        ie_order,
        s.acoustic_domain.elements_per_wavelength,
        o.max_dofs,
    );
    match &o.air {
        AirSource::Fixture { level: Some(l) } => {
            if *l > 3 {
                return Err(FeChainError::Option {
                    option: "--level".into(),
                    value: l.to_string(),
                    allowed: "0 to 3".into(),
                });
            }
            levels.iter_mut().for_each(|x| *x = *l);
        }
        AirSource::Fixture { level: None } => {}
        _ => levels.iter_mut().for_each(|x| *x = 0),
    }
    if forced {
        for (b, &l) in bands.iter().zip(&levels) {
            let epw = c / (b.upper_hz * h0 / 2f64.powi(l as i32));
            if epw < accuracy::MIN_ELEMENTS_PER_WAVELENGTH {
                return Err(FeChainError::BandAboveResolution {
                    band_hz: b.nominal_hz,
                    elements_per_wavelength: epw,
                    minimum: accuracy::MIN_ELEMENTS_PER_WAVELENGTH,
                });
            }
        }
    }
    Ok((mesh0, g, levels, est))
}

/// Per band of `s`: (nominal Hz, P2 elements per wavelength at the band's upper edge) the
/// 3-D air mesh of [`run_fe`] would have (the planned refinement level's edge size; no
/// solve). `--compare-3d` runs the 3-D path only in the bands it resolves.
pub fn planned_elements_per_wavelength(
    s: &Scenario,
    o: &FeOptions,
) -> Result<Vec<(f64, f64)>, FeChainError> {
    let bands = s.bands.band_set().map_err(PipelineError::from)?;
    let (mesh0, _, levels, _) = air_levels(s, o, None)?;
    let epw = level_elements_per_wavelength(s, &mesh0, &levels)?;
    Ok(bands.iter().map(|b| b.nominal_hz).zip(epw).collect())
}

/// P2 elements per wavelength at each band's upper edge on its mesh level `levels[band]` of
/// the level-0 air `mesh0`: its median edge, halved per level.
pub fn level_elements_per_wavelength(
    s: &Scenario,
    mesh0: &railnoise_mesh::Mesh,
    levels: &[usize],
) -> Result<Vec<f64>, FeChainError> {
    let bands = s.bands.band_set().map_err(PipelineError::from)?;
    let (h0, _) = domain::edge_sizes(mesh0, 0.5)?;
    Ok(bands
        .iter()
        .zip(levels)
        .map(|(b, &l)| s.air.speed_of_sound / (b.upper_hz * h0 / 2f64.powi(l as i32)))
        .collect())
}

/// The area-weighted mean square of the normal velocity over face set `set` of `st` for the
/// displacement `u` at `f` Hz (0 for an empty set): the surface velocity level of the tables.
pub(crate) fn surface_mean_square_velocity(
    st: &SeedStructure,
    set: &str,
    f: f64,
    u: &[c64],
) -> Result<f64, FeChainError> {
    let faces = st.face_normal_velocities(set, f, u)?;
    let a: f64 = faces.iter().map(|x| x.area).sum();
    Ok(if a > 0.0 {
        faces
            .iter()
            .map(|x| x.normal_velocity.norm_sqr() * x.area)
            .sum::<f64>()
            / a
    } else {
        0.0
    })
}

/// Receivers the Kirchhoff–Helmholtz integral is evaluated at per band: those at least
/// this far beyond the arc, m.
pub const KIRCHHOFF_MARGIN: f64 = 0.5;
/// At most this many of them (the first, in the scenario's order).
pub const KIRCHHOFF_RECEIVERS: usize = 5;
/// Largest arc samples × modes × receivers the integral is evaluated for in a band: each
/// term is four pairs of Hankel functions, about 30 µs (level 0, 5 receivers, ~60 k terms:
/// 1.8 s per band on this machine), so about 12 s at the limit. Levels 0 and 1 are
/// evaluated; the finer levels of the upper bands skip it, and the report says so.
pub const KIRCHHOFF_MAX_WORK: usize = 400_000;

/// The store stage of one band.
pub const BAND_STAGE: &str = "acoustic_band";
/// The store stage of one band of the reduced (2.5D + axisymmetric) radiation
/// ([`radiation::run_reduced`]).
pub const REDUCED_BAND_STAGE: &str = "reduced_band";

fn peak_memory_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb / 1024.0)
}

/// The air mesh of level 0 and its geometry.
fn level0(
    o: &FeOptions,
    work: Option<&Path>,
) -> Result<(railnoise_mesh::Mesh, AirGeometry, bool), FeChainError> {
    let g = AirGeometry::fixture();
    match &o.air {
        AirSource::Fixture { level } => Ok((domain::coarse_air()?, g, level.is_some())),
        AirSource::Msh(p) => {
            let mut m = railnoise_mesh::read_msh(p)?;
            domain::orient_faces(&mut m)?;
            let g = AirGeometry {
                radius: arc_radius(&m, &g)?,
                ..g
            };
            Ok((m, g, true))
        }
        AirSource::Geo(p) => {
            let dir = work.map_or_else(std::env::temp_dir, Path::to_path_buf);
            std::fs::create_dir_all(&dir).map_err(io(&dir))?;
            // meshed under this process's own name (shards may mesh at once into one OUT),
            // then renamed to the name the user sees
            let tmp = dir.join(format!(".air_from_geo.{}.msh", std::process::id()));
            run_gmsh(p, &tmp)?;
            let read = railnoise_mesh::read_msh(&tmp);
            let out = dir.join("air_from_geo.msh");
            std::fs::rename(&tmp, &out).map_err(io(&out))?;
            let mut m = read?;
            domain::orient_faces(&mut m)?;
            let g = AirGeometry {
                radius: arc_radius(&m, &g)?,
                ..g
            };
            Ok((m, g, true))
        }
    }
}

/// The arc's radius about the axis y = 0, z = ground (mean over its nodes).
fn arc_radius(m: &railnoise_mesh::Mesh, g: &AirGeometry) -> Result<f64, FeChainError> {
    let fs = m.face_set(domain::ARC_SET)?;
    let (mut s, mut n) = (0.0, 0usize);
    for b in &fs.blocks {
        for &k in &b.connectivity {
            if let Some(p) = m.nodes.get(k) {
                s += p[1].hypot(p[2] - g.ground_z);
                n += 1;
            }
        }
    }
    if n == 0 {
        return Err(FeChainError::AirMesh {
            message: "face set \"arc\" is empty".into(),
        });
    }
    Ok(s / n as f64)
}

/// The Gmsh program: `RAILNOISE_GMSH`, else `gmsh` on the PATH.
pub fn gmsh_program() -> String {
    std::env::var("RAILNOISE_GMSH").unwrap_or_else(|_| "gmsh".into())
}

/// Mesh the geometry `geo` with the Gmsh program ([`gmsh_program`]) into `out` (MSH 4.1,
/// 3-D, linear).
pub fn run_gmsh(geo: &Path, out: &Path) -> Result<(), FeChainError> {
    run_gmsh_with(&gmsh_program(), geo, out)
}

/// [`run_gmsh`] with the program `program`.
pub fn run_gmsh_with(program: &str, geo: &Path, out: &Path) -> Result<(), FeChainError> {
    let program = program.to_string();
    let r = std::process::Command::new(&program)
        .arg(geo)
        .args(["-3", "-format", "msh41", "-o"])
        .arg(out)
        .output()
        .map_err(|source| FeChainError::GmshMissing {
            program: program.clone(),
            source,
        })?;
    if !r.status.success() {
        let e = String::from_utf8_lossy(&r.stderr);
        let tail: String = e
            .chars()
            .rev()
            .take(400)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        return Err(FeChainError::GmshFailed {
            file: geo.display().to_string(),
            status: r.status.to_string(),
            stderr: tail,
        });
    }
    Ok(())
}

/// The P2 DOF count of a linear tet mesh (nodes + edges) and its arc nodes, for the plan.
fn p2_size(m: &railnoise_mesh::Mesh) -> Result<(usize, usize), FeChainError> {
    let space = domain::p2_space(m, &AirGeometry::fixture())?;
    let mut arc = std::collections::HashSet::new();
    for fb in space.face_set(domain::ARC_SET)? {
        for f in 0..fb.len() {
            arc.extend(fb.nodes(f).iter().copied());
        }
    }
    Ok((space.n_nodes(), arc.len()))
}

/// The refinement level of each band: the coarsest that reaches `target_epw` at the band's
/// upper edge, but no finer than the DOF budget allows. Returns (levels, estimated DOFs per
/// level).
pub fn plan_levels(
    bands: &BandSet,
    c: f64,
    h0: f64,
    dofs0: (usize, usize),
    ie_order: usize,
    target_epw: f64,
    max_dofs: usize,
) -> (Vec<usize>, Vec<usize>) {
    // each split: 8× cells, ≈8× P2 nodes, 4× arc nodes
    let est = |l: u32| dofs0.0 * 8usize.pow(l) + dofs0.1 * 4usize.pow(l) * (ie_order - 1);
    let mut affordable = 0u32;
    while affordable < 4 && est(affordable + 1) <= max_dofs {
        affordable += 1;
    }
    let levels = bands
        .iter()
        .map(|b| {
            let mut l = 0u32;
            while l < affordable && c / (b.upper_hz * h0 / 2f64.powi(l as i32)) < target_epw {
                l += 1;
            }
            l as usize
        })
        .collect();
    (levels, (0..=affordable).map(est).collect())
}

struct Structures {
    wheel: SeedStructure,
    track: ChainTrack,
}

/// The per-level state: the domain and the structure → air maps.
struct Level {
    domain: AirDomain,
    maps: [SurfaceMap; 3],
}

fn build_level(
    level: usize,
    mesh0: &railnoise_mesh::Mesh,
    g: &AirGeometry,
    s: &Scenario,
    st: &Structures,
    receivers: Vec<Receiver>,
) -> Result<Level, FeChainError> {
    let mut mesh = mesh0.clone();
    for _ in 0..level {
        mesh = domain::refine(&mesh, g)?.0;
    }
    let domain = AirDomain::with_backend(
        level,
        mesh,
        g,
        s.air,
        s.acoustic_domain.infinite_element_order as usize,
        receivers,
        &s.acoustic_domain.solver.backend(),
    )?;
    let space = domain.model.space();
    let rho = s.air.density;
    let [rail, slab] = st
        .track
        .maps(space, [RAIL_SET, SLAB_SET], rho, g.length / 2.0)?;
    let maps = [
        rail,
        SurfaceMap::new(&st.wheel, "wheel_surface", space, WHEEL_SET, rho, None)?,
        slab,
    ];
    Ok(Level { domain, maps })
}

/// Everything one band's result depends on (its [`StageKey`]'s inputs).
#[derive(Serialize)]
struct BandInputs<'a> {
    /// The scenario without `title` and `bands` (a band does not read the other bands).
    scenario: &'a serde_json::Value,
    /// Nominal, exact centre, lower and upper edge, Hz.
    band_hz: [f64; 4],
    /// Mean-square effective roughness of the band, m² (the roughness files' content).
    mean_square_roughness: f64,
    level: usize,
    /// `fixture`, `msh` or `geo`, and the SHA-256 of the level-0 air mesh.
    air: (&'static str, &'a str),
    structure_h: (Option<f64>, Option<f64>),
}

/// The scenario as a rolling band's key reads it (stage `stage`, for the error): without
/// `title` and `bands` (a band does not read the other bands) and `aero` (the rolling bands
/// do not read the aero stage's settings).
fn band_key_scenario(s: &Scenario, stage: &str) -> Result<serde_json::Value, FeChainError> {
    let mut scenario = serde_json::to_value(s).map_err(|e| StoreError::Serialize {
        stage: stage.into(),
        what: "inputs",
        source: e.into(),
    })?;
    if let Some(m) = scenario.as_object_mut() {
        m.remove("title");
        m.remove("bands");
        m.remove("aero");
    }
    Ok(scenario)
}

/// The `acoustic_band` keys of every band.
fn band_keys(
    s: &Scenario,
    o: &FeOptions,
    mesh0: &railnoise_mesh::Mesh,
    bands: &BandSet,
    levels: &[usize],
    r_ms: &[f64],
) -> Result<Vec<StageKey>, FeChainError> {
    let scenario = band_key_scenario(s, BAND_STAGE)?;
    let mesh = content_hash(mesh0)?;
    let air = match o.air {
        AirSource::Fixture { .. } => "fixture",
        AirSource::Msh(_) => "msh",
        AirSource::Geo(_) => "geo",
    };
    bands
        .iter()
        .zip(levels)
        .zip(r_ms)
        .map(|((b, &level), &ms)| {
            let inputs = BandInputs {
                scenario: &scenario,
                band_hz: [b.nominal_hz, b.centre_hz, b.lower_hz, b.upper_hz],
                mean_square_roughness: ms,
                level,
                air: (air, &mesh),
                structure_h: o.structure_h,
            };
            Ok(StageKey::new(BAND_STAGE, CHAIN_VERSION, &inputs, &[])?)
        })
        .collect()
}

/// The store of a run in `out` (`out/store`): exclusive for a whole run, shared for a shard.
fn band_store(
    out: Option<&Path>,
    shard: Option<Shard>,
) -> Result<Option<ArtifactStore>, FeChainError> {
    let Some(dir) = out.map(|d| d.join("store")) else {
        return Ok(None);
    };
    Ok(Some(if shard.is_some() {
        ArtifactStore::open_shared(&dir)?
    } else {
        ArtifactStore::open(&dir)?
    }))
}

/// The stored bands (`None`: absent, or corrupted and moved aside with a warning).
fn load_bands<T: serde::de::DeserializeOwned>(
    store: Option<&ArtifactStore>,
    keys: &[StageKey],
) -> Result<Vec<Option<T>>, FeChainError> {
    keys.iter()
        .map(|k| match store {
            Some(st) => Ok(st.get::<T>(k)?),
            None => Ok(None),
        })
        .collect()
}

/// The store of `out` for a dry run: opened only if it exists (a dry run creates nothing),
/// with a shared lock (it reads).
fn existing_store(out: Option<&Path>) -> Result<Option<ArtifactStore>, FeChainError> {
    Ok(match out.map(|d| d.join("store")) {
        Some(d) if d.is_dir() => Some(ArtifactStore::open_shared(&d)?),
        _ => None,
    })
}

/// `RAILNOISE_FE_STOP_AFTER`: stop after this many computed bands (tests of the resume).
fn stop_after() -> Option<usize> {
    std::env::var("RAILNOISE_FE_STOP_AFTER")
        .ok()
        .and_then(|v| v.parse().ok())
}

/// Before computing band `b` (`computed` bands computed so far in this run): stop with
/// [`FeChainError::Stopped`] at `RAILNOISE_FE_STOP_AFTER`, or with
/// [`FeChainError::Interrupted`] after SIGINT/SIGTERM (the bands before are stored).
fn before_band(
    b: &railnoise_core::Band,
    computed: usize,
    stop_after: Option<usize>,
) -> Result<(), FeChainError> {
    if stop_after.is_some_and(|n| computed >= n) {
        return Err(FeChainError::Stopped { bands: computed });
    }
    crate::interrupt::check(|| format!("before the {} Hz band ({computed} computed)", b.label()))?;
    Ok(())
}

/// The owner shard of each band: greedy LPT on the expected cost of its level's DOFs.
fn band_owners(levels: &[usize], est: &[usize], shards: usize) -> Vec<usize> {
    let costs: Vec<f64> = levels
        .iter()
        .map(|&l| shard::band_cost(est.get(l).copied().unwrap_or(0)))
        .collect();
    shard::assign(&costs, shards)
}

/// Write `text` to `path` atomically (a temporary file, then rename).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), FeChainError> {
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, text).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

fn labelled(name: &str, s: &Spectrum) -> Result<LabelledSpectrum, FeChainError> {
    Ok(LabelledSpectrum {
        name: name.into(),
        levels_db: s.levels_db.clone(),
        overall_db: s.overall_db(),
        overall_dba: Some(
            railnoise_post::overall_db(s, Weighting::A).map_err(PipelineError::from)?,
        ),
    })
}

/// The plan of a run: the bands, their levels, DOF estimates and artifact keys.
struct BandPlan {
    bands: BandSet,
    levels: Vec<usize>,
    /// Estimated DOFs per level.
    est: Vec<usize>,
    mesh0: railnoise_mesh::Mesh,
    g: AirGeometry,
    r_ms: Vec<f64>,
    keys: Vec<StageKey>,
}

/// Validate the options, choose each band's level and key it; computes nothing heavy (the
/// level-0 air mesh and its P2 size).
fn plan_bands(
    s: &Scenario,
    base_dir: &Path,
    out: Option<&Path>,
    o: &FeOptions,
) -> Result<BandPlan, FeChainError> {
    s.validate().map_err(PipelineError::from)?;
    if !(1_000..=50_000_000).contains(&o.max_dofs) {
        return Err(FeChainError::Option {
            option: "--max-dofs".into(),
            value: o.max_dofs.to_string(),
            allowed: "1000 to 50000000".into(),
        });
    }
    let bands = s.bands.band_set().map_err(PipelineError::from)?;
    let (mesh0, g, levels, est) = air_levels(s, o, out)?;
    let rf = effective_roughness_bands(s, base_dir, s.operation.speed_m_per_s(), &bands)?;
    let r_ms = rf.spectrum.energies();
    let keys = band_keys(s, o, &mesh0, &bands, &levels, &r_ms)?;
    Ok(BandPlan {
        bands,
        levels,
        est,
        mesh0,
        g,
        r_ms,
        keys,
    })
}

/// One band of [`plan_fe`]: what a run would compute and what the store holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeBandStatus {
    /// The stage, `acoustic_band`.
    pub name: String,
    /// The key's hash (64 hex digits).
    pub key: String,
    /// Whether the store holds it.
    pub cached: bool,
    /// Nominal centre, Hz.
    pub band_hz: f64,
    /// Refinement level of the air mesh.
    pub level: usize,
    /// Estimated acoustic DOFs of the level.
    pub dofs: usize,
    /// Expected cost relative to the cheapest band ([`shard::band_cost`]).
    pub relative_cost: f64,
    /// The shard that computes it, for the shard count asked (0 without shards).
    pub shard: usize,
}

/// What a run of the FE chain on `s` into `out` would compute and what its store holds,
/// and (for `shards` > 1) which shard computes each band. Opens the store only if it exists,
/// with a shared lock (it reads).
pub fn plan_fe(
    s: &Scenario,
    base_dir: &Path,
    out: Option<&Path>,
    o: &FeOptions,
    shards: usize,
) -> Result<Vec<FeBandStatus>, FeChainError> {
    let p = plan_bands(s, base_dir, out, o)?;
    let store = existing_store(out)?;
    let owners = band_owners(&p.levels, &p.est, shards);
    let cost = |l: usize| shard::band_cost(p.est.get(l).copied().unwrap_or(0));
    let cheapest = p
        .levels
        .iter()
        .map(|&l| cost(l))
        .fold(f64::INFINITY, f64::min);
    Ok(p.bands
        .iter()
        .zip(&p.levels)
        .zip(&p.keys)
        .zip(&owners)
        .map(|(((b, &level), k), &owner)| FeBandStatus {
            name: BAND_STAGE.into(),
            key: k.hash().to_string(),
            cached: store.as_ref().is_some_and(|st| st.contains(k)),
            band_hz: b.nominal_hz,
            level,
            dofs: p.est.get(level).copied().unwrap_or(0),
            relative_cost: cost(level) / cheapest,
            shard: owner,
        })
        .collect())
}

/// What one shard did ([`run_fe_shard`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShardRun {
    /// `I/N`.
    pub shard: String,
    /// Bands of this shard computed now, nominal Hz.
    pub computed_bands_hz: Vec<f64>,
    /// Bands of this shard already in the store.
    pub cached_bands_hz: Vec<f64>,
    /// Bands of the other shards.
    pub other_bands: usize,
    /// This shard's share of the expected cost of all bands.
    pub cost_share: f64,
    /// Seconds of this run.
    pub elapsed_s: f64,
}

/// Run the FE chain on scenario `s` (`base_dir` resolves relative roughness files); with
/// `out`, every band's artifact goes into `out/store` (and its VTU into `out`) as it
/// finishes, and a rerun resumes.
pub fn run_fe(
    s: &Scenario,
    base_dir: &Path,
    out: Option<&Path>,
    o: &FeOptions,
    progress: &dyn Fn(FeProgress<'_>),
) -> Result<FeResults, FeChainError> {
    match run_bands(s, base_dir, out, o, None, progress)? {
        Outcome::Complete(r) => Ok(*r),
        Outcome::Shard(_) => Err(FeChainError::AirMesh {
            message: "internal: a whole run returned a shard".into(),
        }),
    }
}

/// Compute only the bands of `shard` into `out/store` (a shared lock, so the other shards
/// can run at the same time) and assemble nothing; see the module documentation.
pub fn run_fe_shard(
    s: &Scenario,
    base_dir: &Path,
    out: &Path,
    o: &FeOptions,
    shard: Shard,
    progress: &dyn Fn(FeProgress<'_>),
) -> Result<ShardRun, FeChainError> {
    match run_bands(s, base_dir, Some(out), o, Some(shard), progress)? {
        Outcome::Shard(r) => Ok(r),
        Outcome::Complete(_) => Err(FeChainError::AirMesh {
            message: "internal: a shard returned a whole run".into(),
        }),
    }
}

/// Strong coupling needs the finite track's harmonic solve.
fn strong_track_error() -> FeChainError {
    FeChainError::Option {
        option: "acoustic_domain.coupling".into(),
        value: "strong".into(),
        allowed: "\"strong\" with track.model = \"fe-8-span\" only (the periodic track has no \
                  general-load harmonic solve); \"one-way\" with any track"
            .into(),
    }
}

enum Outcome {
    Complete(Box<FeResults>),
    Shard(ShardRun),
}

fn run_bands(
    s: &Scenario,
    base_dir: &Path,
    out: Option<&Path>,
    o: &FeOptions,
    shard: Option<Shard>,
    progress: &dyn Fn(FeProgress<'_>),
) -> Result<Outcome, FeChainError> {
    let start = Instant::now();
    if s.acoustic_domain.coupling == CouplingChoice::Strong
        && s.track.model != FeTrackModel::Fe8Span
    {
        return Err(strong_track_error());
    }
    let receivers: Vec<(String, Receiver)> = s.named_receivers();
    let plain: Vec<Receiver> = receivers.iter().map(|(_, r)| r.clone()).collect();
    if let Some(d) = out {
        std::fs::create_dir_all(d).map_err(io(d))?;
    }
    let n_bands = s.bands.band_set().map_or(0, |b| b.len());
    progress(FeProgress {
        done: 0,
        total: n_bands,
        to_compute: n_bands,
        message: "air mesh",
    });
    let BandPlan {
        bands,
        levels,
        est,
        mesh0,
        g,
        r_ms,
        keys,
    } = plan_bands(s, base_dir, out, o)?;
    let c = s.air.speed_of_sound;
    let ie_order = s.acoustic_domain.infinite_element_order as usize;
    let store = band_store(out, shard)?;
    let mut results: Vec<Option<BandResult>> = load_bands(store.as_ref(), &keys)?;
    let owners = band_owners(&levels, &est, shard.map_or(1, Shard::count));
    let mine = |i: usize| shard.is_none_or(|sh| sh.owns(&owners, i));
    let cached_before: Vec<bool> = results.iter().map(Option::is_some).collect();
    let to_compute = (0..bands.len())
        .filter(|&i| results[i].is_none() && mine(i))
        .count();
    let stop_after = stop_after();

    let mut structures: Option<Structures> = None;
    let mut level: Option<Level> = None;
    let mut computed = 0usize;
    for (i, b) in bands.iter().enumerate() {
        if results[i].is_some() || !mine(i) {
            progress(FeProgress {
                done: i + 1,
                total: bands.len(),
                to_compute: to_compute - computed,
                message: if mine(i) { "loaded" } else { "another shard's" },
            });
            continue;
        }
        before_band(&b, computed, stop_after)?;
        let f = b.centre_hz;
        let omega = 2.0 * std::f64::consts::PI * f;
        if structures.is_none() {
            progress(FeProgress {
                done: i,
                total: bands.len(),
                to_compute: to_compute - computed,
                message: "FE wheel and track",
            });
            structures = Some(Structures {
                wheel: seed_wheel(s, o.structure_h.0)?,
                track: ChainTrack::build(s, o.structure_h.1, g.length)?,
            });
        }
        let st = structures.as_ref().ok_or(FeChainError::AirMesh {
            message: "structures not built".into(),
        })?;
        let mut build_s = 0.0;
        if level.as_ref().is_none_or(|l| l.domain.level != levels[i]) {
            progress(FeProgress {
                done: i,
                total: bands.len(),
                to_compute: to_compute - computed,
                message: "air domain",
            });
            drop(level.take()); // free the previous level first
            let l = build_level(levels[i], &mesh0, &g, s, st, plain.clone())?;
            build_s = l.domain.build_s;
            level = Some(l);
        }
        let lv = level.as_mut().ok_or(FeChainError::AirMesh {
            message: "air domain not built".into(),
        })?;
        progress(FeProgress {
            done: i,
            total: bands.len(),
            to_compute: to_compute - computed,
            message: "solving",
        });
        // structure
        let t0 = Instant::now();
        // one wheel solve: the receptance and the displacement per newton
        let (aw, mut uw) = st.wheel.unit_response(f)?;
        let tb = st.track.band(f)?;
        let force = r_ms[i].sqrt()
            * railnoise_rolling::contact_force(aw, tb.receptance, s.contact.receptance).norm();
        uw.iter_mut().for_each(|u| *u *= force);
        let ut = tb.displacement(c64::new(-force, 0.0));
        let ms = |st: &railnoise_structure::SeedStructure, set: &str, u: &[c64]| {
            surface_mean_square_velocity(st, set, f, u)
        };
        let mean_square_velocity = [
            ms(&st.wheel, "wheel_surface", &uw)?,
            tb.mean_square_velocity(0, force),
            tb.mean_square_velocity(1, force),
        ];
        let structure_s = t0.elapsed().as_secs_f64();
        // air
        let sources = [
            lv.maps[0].source(&ut, omega)?,
            lv.maps[1].source(&uw, omega)?,
            lv.maps[2].source(&ut, omega)?,
        ];
        let half = g.length / 2.0;
        let e_struct = [
            tb.normal_velocity_energy(0, force, half),
            structure_normal_velocity_energy(&st.wheel, "wheel_surface", f, &uw, f64::INFINITY)?,
            tb.normal_velocity_energy(1, force, half),
        ];
        let mut transfer_ratio = [0.0; 3];
        let mut volume_velocity_defect = [0.0; 3];
        for k in 0..3 {
            volume_velocity_defect[k] = sources[k].volume_velocity_defect;
            let ea = sources[k].normal_velocity_energy();
            transfer_ratio[k] = if e_struct[k] > 0.0 {
                ea / e_struct[k]
            } else {
                f64::NAN
            };
        }
        let rhs: Vec<BandRhs<'_>> = sources
            .iter()
            .map(|src| BandRhs {
                omega,
                source: &src.source,
            })
            .collect();
        let sols = lv.domain.solve_full(f, &rhs)?;
        // strong coupling: the partitioned fixed point from the one-way solution
        let (sols, mut coupling) = if s.acoustic_domain.coupling == CouplingChoice::Strong {
            let ChainTrack::Finite(ft) = &st.track else {
                return Err(strong_track_error());
            };
            let (strong_sols, band) = strong::solve(
                f,
                omega,
                &st.wheel,
                &ft.structure,
                &uw,
                &ut,
                &lv.maps,
                &lv.domain,
                &plain,
                &sols,
            )?;
            (strong_sols, Some(band))
        } else {
            (sols, None)
        };
        let mut pressures = Vec::with_capacity(plain.len());
        let mut totals = Vec::with_capacity(plain.len());
        for r in &plain {
            let mut p = [[0.0; 2]; 3];
            let mut t = c64::new(0.0, 0.0);
            for k in 0..3 {
                let pk = lv.domain.pressure_at(&sols[k], r)?;
                t += pk;
                p[k] = phasor(pk);
            }
            pressures.push(p);
            totals.push(t);
        }
        if let Some(c) = coupling.as_mut() {
            strong::finish(c, &pressures);
        }
        let chosen = kirchhoff::chosen_receivers(
            &receivers,
            g.radius,
            g.ground_z,
            KIRCHHOFF_MARGIN,
            KIRCHHOFF_RECEIVERS,
        );
        let t_kh = Instant::now();
        let kirchhoff = kirchhoff::compare(
            &lv.domain.model,
            &sols,
            domain::ARC_SET,
            g.length,
            g.ground_z,
            &plain,
            &chosen,
            &totals,
            KIRCHHOFF_MAX_WORK,
        )?;
        if let (true, Some(d)) = (o.vtu, out) {
            report::write_band_vtu(d, &b.label(), &lv.domain, &sols)?;
        }
        let epw = c / (b.upper_hz * lv.domain.h_max);
        let expected = accuracy::expected_rel_error(epw);
        let row = BandResult {
            key: keys[i].hash().to_string(),
            band_hz: b.nominal_hz,
            frequency_hz: f,
            level: levels[i],
            dofs: lv.domain.n_dofs(),
            elements_per_wavelength: epw,
            elements_per_wavelength_near: c / (b.upper_hz * lv.domain.h_near),
            expected_rel_error: expected,
            resolved: expected <= accuracy::RESOLVED_ERROR,
            wheel_receptance: phasor(aw),
            rail_receptance: phasor(tb.receptance),
            force_rms: force,
            mean_square_velocity,
            transfer_ratio,
            checks: BandChecks {
                volume_velocity_defect: Some(volume_velocity_defect),
                kirchhoff,
                kirchhoff_s: t_kh.elapsed().as_secs_f64(),
            },
            pressures,
            build_s,
            factorise_s: lv.domain.last.factorise_s,
            solve_s: lv.domain.last.solve_s,
            structure_s,
            peak_memory_mb: peak_memory_mb(),
            track_models: tb.models,
            coupling,
        };
        if let Some(st) = &store {
            st.put(&keys[i], &row)?;
        }
        results[i] = Some(row);
        computed += 1;
        progress(FeProgress {
            done: i + 1,
            total: bands.len(),
            to_compute: to_compute - computed,
            message: "solved",
        });
    }
    if let Some(sh) = shard {
        return Ok(Outcome::Shard(shard_run(
            sh,
            &bands,
            &levels,
            &est,
            &owners,
            &cached_before,
            start,
        )));
    }
    let bands_out: Vec<BandResult> = results.into_iter().flatten().collect();
    assemble(
        s, &bands, &receivers, bands_out, g.radius, ie_order, computed, start,
    )
    .map(|r| Outcome::Complete(Box::new(r)))
}

/// The report of shard `sh` after its band loop.
fn shard_run(
    sh: Shard,
    bands: &BandSet,
    levels: &[usize],
    est: &[usize],
    owners: &[usize],
    cached_before: &[bool],
    start: Instant,
) -> ShardRun {
    let costs: Vec<f64> = levels
        .iter()
        .map(|&l| shard::band_cost(est.get(l).copied().unwrap_or(0)))
        .collect();
    let total: f64 = costs.iter().sum();
    let load = shard::loads(&costs, owners, sh.count());
    let mut r = ShardRun {
        shard: sh.to_string(),
        computed_bands_hz: Vec::new(),
        cached_bands_hz: Vec::new(),
        other_bands: 0,
        cost_share: if total > 0.0 {
            load.get(sh.index()).copied().unwrap_or(0.0) / total
        } else {
            0.0
        },
        elapsed_s: start.elapsed().as_secs_f64(),
    };
    for (i, b) in bands.iter().enumerate() {
        if !sh.owns(owners, i) {
            r.other_bands += 1;
        } else if cached_before.get(i).copied().unwrap_or(false) {
            r.cached_bands_hz.push(b.nominal_hz);
        } else {
            r.computed_bands_hz.push(b.nominal_hz);
        }
    }
    r
}

#[allow(clippy::too_many_arguments)]
fn assemble(
    _s: &Scenario,
    bands: &BandSet,
    receivers: &[(String, Receiver)],
    rows: Vec<BandResult>,
    radius_m: f64,
    ie_order: usize,
    computed: usize,
    start: Instant,
) -> Result<FeResults, FeChainError> {
    let spec = |e: Vec<f64>| -> Result<Spectrum, FeChainError> {
        Ok(
            Spectrum::from_energies(bands.clone(), Quantity::SoundPressure, &e)
                .map_err(PipelineError::from)?,
        )
    };
    let a_gain: Vec<f64> = bands
        .iter()
        .map(|b| Weighting::A.power_gain(b.nominal_hz))
        .collect();
    let mut energy = [0.0; 3];
    let mut out = Vec::with_capacity(receivers.len());
    for (j, (set, r)) in receivers.iter().enumerate() {
        let comp = |k: usize| {
            rows.iter()
                .map(|b| complex(b.pressures[j][k]).norm_sqr())
                .collect::<Vec<f64>>()
        };
        let (er, ew, es) = (comp(0), comp(1), comp(2));
        let et: Vec<f64> = rows
            .iter()
            .map(|b| {
                let p = b.pressures[j];
                (complex(p[0]) + complex(p[1]) + complex(p[2])).norm_sqr()
            })
            .collect();
        for (k, e) in [&er, &ew, &es].iter().enumerate() {
            energy[k] += e.iter().zip(&a_gain).map(|(x, g)| x * g).sum::<f64>();
        }
        out.push(FeReceiver {
            set: set.clone(),
            name: r.name.clone(),
            y: r.y,
            z: r.z,
            rail: labelled("rail", &spec(er)?)?,
            wheel: labelled("wheel", &spec(ew)?)?,
            slab: labelled("slab", &spec(es)?)?,
            total: labelled("total", &spec(et)?)?,
        });
    }
    let sum: f64 = energy.iter().sum();
    let share = |k: usize| if sum > 0.0 { energy[k] / sum } else { 0.0 };
    Ok(FeResults {
        bands_hz: bands.iter().map(|b| b.nominal_hz).collect(),
        bands: rows,
        receivers: out,
        shares: Shares {
            rail: share(0),
            wheel: share(1),
            slab: share(2),
        },
        radius_m,
        ie_order,
        computed_bands: computed,
        elapsed_s: start.elapsed().as_secs_f64(),
        radiation: "3d".into(),
        reduced: Vec::new(),
    })
}
