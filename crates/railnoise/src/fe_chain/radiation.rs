//! `railnoise run --model fe --radiation 2.5d`: the FE chain's structural side (FE
//! receptances, contact force, the wheel's and the track's harmonic response) with the
//! radiation of [`crate::radiation_2p5d`] (rail and slab: 2.5D, one 2-D problem per axial
//! wavenumber κ) and [`crate::radiation_axisym`] (wheel: one meridian problem per
//! circumferential order n) instead of the 3-D air domain.
//!
//! Per band the structure is solved once (two harmonic displacements, shared by the three
//! components); the tables are the 3-D path's ([`super::report::write_all`]): the same
//! receivers, components, shares and `acoustic_bands` rows, with the number of κ and n.
//!
//! ## The track: finite or infinite periodic
//!
//! `track.model = "fe-8-span"` (default): the finite FE track of `slab_track.spans` spans
//! and its Krylov model; the 2.5D source is its rail and slab over the model's length.
//!
//! `track.model = "periodic"`: the infinite track from one fastener span
//! ([`PeriodicChainTrack`], built without the finite model beside it). Per band: the exact
//! periodic solve at the band centre (semi-infinite condensation, one load at the contact:
//! mid-span, cell x = −L/2, or above the support, x = 0, as `track.contact` says), a_r = u
//! at the contact DOF for the contact force (the track loaded by −F, as the finite branch);
//! then the source is the **window of spans −N..=N**, each span's full displacement
//! (`span_displacement`) turned into face profiles of the cell's faces with x shifted to
//! x + nL − x_load (the contact at x = 0, as in the finite model; one
//! [`face_profiles_by`] for both models). N grows span by span until the rail's ∫|v_n|² dS
//! in span N and in span −N are both at most [`SpanWindowOptions::tolerance`] (1e-4,
//! 40 dB) of span 0's, at most [`SpanWindowOptions::max_spans`] (100) per side; the energy
//! beyond the window is estimated by extending each side's decay over its last two spans
//! geometrically ([`ReducedBand::window_energy_beyond`]). A band whose window reaches the
//! cap is warned about and flagged ([`ReducedBand::window_capped`], `resolved` false). The
//! κ rule sees the window's length ((N + ½)L + |x_load| each side of the contact), the
//! section stays the seed's cross-section. The surface mean-square velocities are those of
//! the spans over the finite model's length (as the 3-D chain's periodic track). The
//! window's options enter the keys of the periodic bands only.
//!
//! Cost and accuracy (measured, see `docs/performance.md`): the rail of the seed track
//! decays slowly (40 dB over 30–60 m), so the window is ±31–91 spans (42–120 m; ±60–91
//! from 125 Hz to 2 kHz, shrinking to ±31 at 5 kHz) and the κ count is 14× the finite
//! model's (propagating κ ∝ k(L/2 + s_near), evanescent ∝ (κ_max − k)(L/2 + |x|_max), L
//! the window's length): `railnoise run --model fe --radiation 2.5d --track periodic --json
//! --no-vtu` (release, seed, 18 bands, the 2-core machine shared) took **24 min 42 s**
//! wall against the finite model's 1 min 50 s: 45 391 κ solved against 3 208, 2.5D track
//! 1 293 s (5 kHz alone 442 s: 52 147 DOFs × 2 341 κ), the periodic solves and windows
//! 4–16 s a band (177 s in all), no band capped. The window's
//! truncation costs little: the rail's level at every receiver moves by less than 0.05 dB
//! from tolerance 1e-3 to 1e-5 (`cargo test -p railnoise --test periodic_2p5d`, damped
//! track); where the finite model's end reflections are damped (loss factors 1) the two
//! tracks' rail levels at V1–V9 agree within 0.8 dB (the contact force and the rail beyond
//! the finite model's ends, which only the window has); on the seed (0.02) they differ by
//! several dB: the 8-span model is a resonator between its ends.
//!
//! Elements per wavelength: [`TrackRadiationOptions::elements_per_wavelength`] (8) at the
//! band's upper edge in both reduced models, so every band is meshed to the same resolution
//! (the scenario's `acoustic_domain.elements_per_wavelength` is the 3-D domain's); DOFs grow
//! as f² and the κ count as f.
//!
//! ## Store and resume
//!
//! With an output folder (`railnoise run` always gives one), every finished band — its
//! [`BandResult`] row and its [`ReducedBand`] — is stored at once in `OUT/store` (stage
//! [`super::REDUCED_BAND_STAGE`], [`crate::store`]) under a [`StageKey`] of everything the
//! band reads: the scenario without its title, band range, aero, `model` and
//! `acoustic_domain` (the 3-D air domain's settings), the band's nominal, centre and edge
//! frequencies, its mean-square effective roughness, the [`ReducedOptions`] (track and wheel
//! models, FE element sizes), [`CHAIN_VERSION`] and [`REDUCED_VERSION`]. A rerun loads the stored bands and
//! computes only the missing ones; the FE wheel and track and their Krylov models are built
//! on the first missing band, so a rerun with every band stored builds no structure. Loaded
//! bands keep their stored numbers and timings, so a resumed run's tables are those of an
//! uninterrupted one. A corrupted artifact is warned about, moved aside and recomputed. The
//! run stops between bands on SIGINT/SIGTERM ([`crate::interrupt`]: exit 130, the finished
//! bands stored). [`plan_reduced`] (`run --dry-run`) lists each band's key and whether the
//! store holds it.
//!
//! ## Cost (measured)
//!
//! `railnoise run --model fe --radiation 2.5d --json --no-vtu` (release, seed scenario, 36
//! receivers, 18 bands 100–5000 Hz, 8 P2/λ at each band's upper edge in both reduced
//! models, no band unresolved), alone on this 2-core machine: **1 min 50 s wall** (184 % of
//! the two cores, peak RSS 2.2 GB), of which the FE wheel and track with their Krylov models
//! (built side by side) 21.7 s and the band solves 84.3 s:
//!
//! | band Hz | track DOFs | κ solved | κ quadrature | wheel DOFs | n | track s | wheel s |
//! |---|---|---|---|---|---|---|---|
//! | 100 | 2 384 | 146 | 159 | 2 046 | 6 | 0.2 | 0.0 |
//! | 400 | 2 384 | 138 | 262 | 2 066 | 29 | 0.2 | 0.1 |
//! | 1000 | 3 970 | 157 | 469 | 4 573 | 19 | 0.6 | 0.1 |
//! | 1600 | 6 953 | 178 | 674 | 8 882 | 4 | 1.4 | 0.1 |
//! | 2000 | 9 975 | 195 | 818 | 13 038 | 6 | 2.5 | 0.2 |
//! | 2500 | 14 571 | 216 | 1 001 | 19 696 | 6 | 4.5 | 0.4 |
//! | 3150 | 21 829 | 245 | 1 233 | 29 749 | 6 | 8.0 | 0.7 |
//! | 4000 | 33 623 | 284 | 1 528 | 45 672 | 11 | 17.8 | 1.7 |
//! | 5000 | 52 147 | 334 | 1 900 | 71 290 | 11 | 38.8 | 3.1 |
//!
//! (every band in `docs/performance.md`). The cost grows with the 2-D DOFs (∝ f²) times the
//! solved κ (∝ k(L/2 + s_near) plus the evanescent tail) times the 2-D LU's cost per DOF: the
//! 5 kHz band alone is 46 % of the band solves. The same binary with the verification's
//! 12-decade evanescent cut instead of the default 6 ([`TRACK_EVANESCENT_DECADES`](crate::radiation_2p5d::TRACK_EVANESCENT_DECADES)) took 2 min 15 s
//! (band solves 110.2 s; 5 353 κ solved against 3 208), with every level of every receiver,
//! component and band within 5.3·10⁻⁵ dB of the default's. Further levers, by measurement:
//! the compact radius (0.3 m: 2.9× fewer DOFs; `RAILNOISE_SLOW_TESTS=1 cargo test -p
//! railnoise --test radiation_2p5d compact_options_on_the_rail_wave` prints it against the
//! reference) and the solved-κ density (`kappa_per_radian_solved`).
//!
//! # Current limitations
//!
//! * The periodic track's window is a truncation of the infinite source, and its κ rule is
//!   the finite model's for the window's length (no nodes placed at the rail's free-wave
//!   poles near the real κ axis): the κ count grows with the window, so a periodic run costs
//!   far more than a finite one; the dry run's periodic κ counts are planned for the window
//!   at its cap (an upper bound).
//! * The structural response is computed by this path itself: with `--compare-3d` the 3-D
//!   run computes it again (once per band per path, not shared across the two paths).
//! * Only the bands are stored: a rerun with a band missing builds the FE wheel and track
//!   and their Krylov models again.
//! * The limitations of [`crate::radiation_2p5d`] (slab-top baffle) and
//!   [`crate::radiation_axisym`] (rail below the wheel ignored).

use std::path::Path;
use std::time::Instant;

use railnoise_core::{c64, Band, BandSet, Receiver};
use railnoise_mesh::TrackSpec;
use railnoise_structure::{PeriodicSolution, SeedStructure};
use serde::{Deserialize, Serialize};

use super::track_model::{PeriodicChainTrack, RAIL_FACES, SLAB_FACES};
use super::{
    accuracy, assemble, peak_memory_mb, phasor, BandResult, FeChainError, FeProgress, FeResults,
    CHAIN_VERSION, REDUCED_BAND_STAGE,
};
use crate::pipeline::{effective_roughness_bands, PipelineError};
use crate::radiation_2p5d::{
    face_profiles_by, seed_track_spec, track_pressure_profiles, track_profiles, FaceProfile,
    Radiation2p5dError, TrackRadiationOptions,
};
use crate::radiation_axisym::{wheel_pressure_from, WheelRadiationOptions};
use crate::scenario::FeTrackModel;
use crate::store::StageKey;
use crate::structures::{seed_track, seed_wheel, TrackFoundation};
use crate::Scenario;

/// What the reduced models did in one band (beside [`BandResult`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReducedBand {
    /// Nominal centre, Hz.
    pub band_hz: f64,
    /// Unknowns of the 2-D track section.
    pub track_dofs: usize,
    /// Axial wavenumbers solved (one LU each).
    pub n_kappa: usize,
    /// Axial wavenumbers of the inverse transform (the solved amplitudes interpolated).
    #[serde(default)]
    pub n_kappa_quadrature: usize,
    /// Unknowns of the wheel's meridian.
    pub wheel_dofs: usize,
    /// Circumferential orders (one LU each).
    pub n_orders: usize,
    /// Surface energy of the wheel's orders left out, fraction.
    pub wheel_energy_left_out: f64,
    /// Seconds: track (all κ), wheel (all n).
    pub track_s: f64,
    /// Seconds: the wheel.
    pub wheel_s: f64,
    /// Periodic track: spans N per side of the source window −N..=N (0: the finite track).
    #[serde(default)]
    pub window_spans: usize,
    /// Periodic track: the rail's ∫|v_n|² dS beyond the window, estimated by extrapolating
    /// each side's decay over its last spans geometrically, as a fraction of the rail's
    /// whole (window and beyond); 1 if a side does not decay. 0 for the finite track.
    #[serde(default)]
    pub window_energy_beyond: f64,
    /// Periodic track: the window stopped at [`SpanWindowOptions::max_spans`] before its
    /// outermost spans met the tolerance (the band is then also unresolved).
    #[serde(default)]
    pub window_capped: bool,
}

/// The window of spans −N..=N of the infinite periodic track that is the 2.5D source
/// (`track.model = "periodic"`; not read by the finite track).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpanWindowOptions {
    /// The window grows span by span (N = 1, 2, …) until the rail's ∫|v_n|² dS in span N
    /// and in span −N are both at most this fraction of span 0's, in (0, 1).
    pub tolerance: f64,
    /// Most spans per side, ≥ 1: a band whose window reaches it unconverged is flagged
    /// ([`ReducedBand::window_capped`], unresolved, a warning).
    pub max_spans: usize,
}

impl Default for SpanWindowOptions {
    fn default() -> Self {
        SpanWindowOptions {
            tolerance: 1e-4,
            max_spans: 100,
        }
    }
}

impl SpanWindowOptions {
    /// The options' ranges (an [`FeChainError::Option`] naming the first one outside).
    pub fn validate(&self) -> Result<(), FeChainError> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(FeChainError::Option {
                option: "window.tolerance (the periodic track's 2.5D span window)".into(),
                value: self.tolerance.to_string(),
                allowed: "a fraction of span 0's rail energy in (0, 1), e.g. 1e-4".into(),
            });
        }
        if self.max_spans == 0 {
            return Err(FeChainError::Option {
                option: "window.max_spans (the periodic track's 2.5D span window)".into(),
                value: self.max_spans.to_string(),
                allowed: "at least 1 span per side".into(),
            });
        }
        Ok(())
    }
}

/// Options of the reduced (2.5D + axisymmetric) radiation.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ReducedOptions {
    /// The track's 2.5D model.
    pub track: TrackRadiationOptions,
    /// The wheel's axisymmetric model.
    pub wheel: WheelRadiationOptions,
    /// FE element size of the wheel and of the rail along x, m (as [`super::FeOptions`]).
    pub structure_h: (Option<f64>, Option<f64>),
    /// The periodic track's span window (in the bands' keys for `track.model = "periodic"`
    /// only: the finite track does not read it).
    #[serde(default)]
    pub window: SpanWindowOptions,
}

impl From<Radiation2p5dError> for FeChainError {
    fn from(e: Radiation2p5dError) -> Self {
        match e {
            Radiation2p5dError::Structure(e) => FeChainError::Structure(e),
            Radiation2p5dError::Helmholtz(e) => FeChainError::Helmholtz(e),
            Radiation2p5dError::Fem(e) => FeChainError::Fem(e),
        }
    }
}

/// One stored band of [`run_reduced`] (stage [`REDUCED_BAND_STAGE`]): its row of the
/// tables and what the reduced models did.
type StoredBand = (BandResult, ReducedBand);

/// Everything one reduced band's result depends on (its [`StageKey`]'s inputs).
#[derive(Serialize)]
struct ReducedBandInputs<'a> {
    /// The scenario without `title`, `bands` and `aero` (as the 3-D path's bands), and
    /// without `model` and `acoustic_domain` (the 3-D air domain's; not read here).
    scenario: &'a serde_json::Value,
    /// Nominal, exact centre, lower and upper edge, Hz.
    band_hz: [f64; 4],
    /// Mean-square effective roughness of the band, m² (the roughness files' content).
    mean_square_roughness: f64,
    /// The track's and the wheel's options and the FE element sizes ([`ReducedOptions`]
    /// without `window` for the finite track, which does not read it: its keys are those
    /// of the runs before the periodic source).
    options: &'a serde_json::Value,
    /// [`CHAIN_VERSION`]: the structural side and the contact force shared with the 3-D path.
    chain_version: u32,
}

/// The version of the `reduced_band` artifacts' own numerics (the 2.5D and axisymmetric
/// radiation): bump when they change for the same inputs and [`ReducedOptions`]; a bump of
/// [`CHAIN_VERSION`] (the shared structural side) also invalidates them, the 3-D bands are
/// kept by a bump of this one.
pub const REDUCED_VERSION: u32 = 1;

/// The bands of `s`, their mean-square effective roughness and their
/// [`REDUCED_BAND_STAGE`] keys (nothing heavy: the roughness spectrum).
fn reduced_keys(
    s: &Scenario,
    base_dir: &Path,
    o: &ReducedOptions,
) -> Result<(BandSet, Vec<f64>, Vec<StageKey>), FeChainError> {
    let bands = s.bands.band_set().map_err(PipelineError::from)?;
    let rf = effective_roughness_bands(s, base_dir, s.operation.speed_m_per_s(), &bands)?;
    let r_ms = rf.spectrum.energies();
    let mut scenario = super::band_key_scenario(s, REDUCED_BAND_STAGE)?;
    if let Some(m) = scenario.as_object_mut() {
        // not read by a reduced band: the chain (`model`, set by `run --model fe`) and the
        // 3-D air domain (`acoustic_domain`: its size, IE order, solver, and `radiation`, which
        // `--radiation 2.5d` overrides; the reduced models' own are in `ReducedOptions`), so
        // `--radiation 2.5d` and `radiation = "2.5d"` in the scenario share the bands
        m.remove("model");
        m.remove("acoustic_domain");
    }
    let mut options = serde_json::to_value(o).map_err(|e| FeChainError::Option {
        option: "reduced options".into(),
        value: e.to_string(),
        allowed: "options serialisable to JSON".into(),
    })?;
    if s.track.model == FeTrackModel::Fe8Span {
        if let Some(m) = options.as_object_mut() {
            m.remove("window");
        }
    }
    let keys = bands
        .iter()
        .zip(&r_ms)
        .map(|(b, &ms)| {
            let inputs = ReducedBandInputs {
                scenario: &scenario,
                band_hz: [b.nominal_hz, b.centre_hz, b.lower_hz, b.upper_hz],
                mean_square_roughness: ms,
                options: &options,
                chain_version: CHAIN_VERSION,
            };
            Ok(StageKey::new(
                REDUCED_BAND_STAGE,
                REDUCED_VERSION,
                &inputs,
                &[],
            )?)
        })
        .collect::<Result<Vec<_>, FeChainError>>()?;
    Ok((bands, r_ms, keys))
}

/// The track of a reduced run: the finite FE track or the infinite periodic one.
enum TrackStructure {
    /// `fe-8-span`: the finite model with its Krylov model.
    Finite(Box<SeedStructure>),
    /// `periodic`: the cell (no finite model beside it).
    Periodic(Box<PeriodicChainTrack>),
}

/// The FE wheel and track of a reduced run with their Krylov models.
struct Structures {
    wheel: SeedStructure,
    track: TrackStructure,
    /// Seconds of the two Krylov models, or of the wheel's and the periodic cell's build
    /// (booked to the first computed band's `structure_s`).
    setup_s: f64,
}

impl Structures {
    fn build(s: &Scenario, o: &ReducedOptions) -> Result<Structures, FeChainError> {
        let wheel = seed_wheel(s, o.structure_h.0)?;
        let (wk, track, setup_s) = match s.track.model {
            FeTrackModel::Fe8Span => {
                let track = seed_track(s, o.structure_h.1, TrackFoundation::Slab)?;
                // the two Krylov models (most of the structure's cost: one factorisation
                // and the Arnoldi solves each, largely sequential) are built side by side on
                // the two cores
                let t_setup = Instant::now();
                let (wk, tk) = rayon::join(|| wheel.krylov_model(), || track.krylov_model());
                tk?;
                let setup_s = t_setup.elapsed().as_secs_f64();
                (wk, TrackStructure::Finite(Box::new(track)), setup_s)
            }
            FeTrackModel::Periodic => {
                // the wheel's Krylov model beside the cell's assembly
                let t_setup = Instant::now();
                let (wk, p) = rayon::join(
                    || wheel.krylov_model(),
                    || PeriodicChainTrack::new(s, o.structure_h.1, 0.0, false),
                );
                let setup_s = t_setup.elapsed().as_secs_f64();
                (wk, TrackStructure::Periodic(Box::new(p?)), setup_s)
            }
        };
        wk?;
        Ok(Structures {
            wheel,
            track,
            setup_s,
        })
    }
}

/// The track's side of one band for the 2.5D model: the components' face profiles (chain
/// coordinates, the contact at x = 0) for the band's contact force, their surface
/// mean-square normal velocities, the sources' half-extent along x and, for the periodic
/// track, its span window.
struct TrackSource {
    profiles: Vec<(String, Vec<FaceProfile>)>,
    /// Rail, slab: (m/s)², over the finite model (the periodic track: over its length,
    /// `slab_track.spans` spans about the contact, as the 3-D chain's periodic track).
    mean_square_velocity: [f64; 2],
    half_length: f64,
    window: Option<SpanWindow>,
}

/// What the periodic track's span window did in one band.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SpanWindow {
    spans: usize,
    energy_beyond: f64,
    capped: bool,
    /// The rail's energy in the outermost spans ±N relative to span 0's (the larger).
    edge: f64,
}

/// Each side's ∫|v_n|² dS beyond its last span, from the geometric decay of the last spans
/// (`side`: span 0 and the side's spans 1, 2, … N outwards, N ≥ 1): E_N r/(1 − r), r the
/// decay per span over the last two spans ((E_N/E_{N−2})^{1/2}; E_N/E_{N−1} for N = 1);
/// infinite if the side does not decay.
fn energy_beyond(side: &[f64]) -> f64 {
    let n = side.len().saturating_sub(1);
    let last = side.get(n).copied().unwrap_or(0.0);
    if n == 0 || last <= 0.0 {
        return 0.0;
    }
    let r = if n >= 2 {
        (last / side[n - 2]).sqrt()
    } else {
        last / side[n - 1]
    };
    if r < 1.0 {
        last * r / (1.0 - r)
    } else {
        f64::INFINITY
    }
}

/// The periodic track's source for the contact force `force` (N, the track's: −F): span
/// 0's full displacement per newton `u0` and the solution `sol` at `f` Hz; the window
/// −N..=N grown span by span until the rail's energy in spans ±N is below
/// `o.tolerance` of span 0's, at most `o.max_spans` (see [`SpanWindowOptions`]).
fn span_window(
    p: &PeriodicChainTrack,
    sol: &PeriodicSolution,
    u0: Vec<c64>,
    f: f64,
    force: c64,
    o: &SpanWindowOptions,
) -> Result<TrackSource, FeChainError> {
    let space = &p.track.model.space;
    let half_model = p.half_length();
    let (mut rail, mut slab) = (Vec::new(), Vec::new());
    // (Σ|v_n|²A, ΣA) of rail and slab over the finite model's length
    let mut msq = [(0.0, 0.0); 2];
    // span n: its profiles appended, the rail's energy returned
    let mut add = |n: i64, mut u: Vec<c64>| -> Result<f64, FeChainError> {
        u.iter_mut().for_each(|v| *v *= force);
        let dx = p.shift(n);
        let coord = move |c: [f64; 3]| c[0] + dx;
        let section = |c: [f64; 3]| [c[1].abs(), c[2]];
        let r = face_profiles_by(space, RAIL_FACES, f, &u, coord, None, section)?;
        let e: f64 = r.iter().map(FaceProfile::energy).sum();
        rail.extend(r);
        slab.extend(face_profiles_by(
            space, SLAB_FACES, f, &u, coord, None, section,
        )?);
        if p.model_spans.contains(&n) {
            for (k, set) in [RAIL_FACES, SLAB_FACES].into_iter().enumerate() {
                for fv in railnoise_structure::seed::face_normal_velocities(space, set, f, &u)? {
                    if (fv.centroid[0] + dx).abs() <= half_model + 1e-9 {
                        msq[k].0 += fv.normal_velocity.norm_sqr() * fv.area;
                        msq[k].1 += fv.area;
                    }
                }
            }
        }
        Ok(e)
    };
    let e0 = add(0, u0)?;
    let (mut plus, mut minus) = (vec![e0], vec![e0]);
    let limit = o.tolerance * e0;
    let mut n = 0usize;
    let converged = loop {
        if n >= o.max_spans {
            break false;
        }
        n += 1;
        let k = n as i64;
        plus.push(add(k, p.track.span_displacement(sol, 0, k)?)?);
        minus.push(add(-k, p.track.span_displacement(sol, 0, -k)?)?);
        if plus[n] <= limit && minus[n] <= limit {
            break true;
        }
    };
    let inside: f64 = plus.iter().chain(&minus[1..]).sum();
    let beyond = energy_beyond(&plus) + energy_beyond(&minus);
    let energy_beyond = if beyond == 0.0 {
        0.0
    } else if beyond.is_finite() {
        beyond / (inside + beyond)
    } else {
        1.0
    };
    let edge = if e0 > 0.0 {
        plus[n].max(minus[n]) / e0
    } else {
        0.0
    };
    let ms = |(e, a): (f64, f64)| if a > 0.0 { e / a } else { 0.0 };
    Ok(TrackSource {
        profiles: vec![("rail".into(), rail), ("slab".into(), slab)],
        mean_square_velocity: [ms(msq[0]), ms(msq[1])],
        // span n covers [nL − x_load − L/2, nL − x_load + L/2]
        half_length: (n as f64 + 0.5) * p.track.length() + p.shift(0).abs(),
        window: Some(SpanWindow {
            spans: n,
            energy_beyond,
            capped: !converged,
            edge,
        }),
    })
}

/// Run the FE chain with the reduced radiation on scenario `s` (`base_dir` resolves
/// relative roughness files). With `out`, every finished band goes into `out/store`
/// (stage [`REDUCED_BAND_STAGE`]) at once, and a rerun loads the stored bands and computes
/// only the missing ones (the FE wheel and track only if one is missing); see the module
/// documentation.
pub fn run_reduced(
    s: &Scenario,
    base_dir: &Path,
    out: Option<&Path>,
    o: &ReducedOptions,
    progress: &dyn Fn(FeProgress<'_>),
) -> Result<FeResults, FeChainError> {
    let start = Instant::now();
    s.validate().map_err(PipelineError::from)?;
    o.window.validate()?;
    let (bands, r_ms, keys) = reduced_keys(s, base_dir, o)?;
    let receivers: Vec<(String, Receiver)> = s.named_receivers();
    let points: Vec<[f64; 3]> = receivers.iter().map(|(_, r)| r.position()).collect();
    let spec = seed_track_spec(s);
    let store = super::band_store(out, None)?;
    let mut stored: Vec<Option<StoredBand>> = super::load_bands(store.as_ref(), &keys)?;
    let to_compute = stored.iter().filter(|b| b.is_none()).count();
    let stop_after = super::stop_after();
    // built on the first band to compute (never, if every band is stored)
    let mut structures: Option<Structures> = None;
    let mut computed = 0usize;
    for (i, b) in bands.iter().enumerate() {
        if stored[i].is_some() {
            progress(FeProgress {
                done: i + 1,
                total: bands.len(),
                to_compute: to_compute - computed,
                message: "loaded",
            });
            continue;
        }
        super::before_band(&b, computed, stop_after)?;
        let st = match &mut structures {
            Some(st) => st,
            None => {
                progress(FeProgress {
                    done: i,
                    total: bands.len(),
                    to_compute: to_compute - computed,
                    message: "FE wheel and track",
                });
                structures.insert(Structures::build(s, o)?)
            }
        };
        progress(FeProgress {
            done: i,
            total: bands.len(),
            to_compute: to_compute - computed,
            message: "solving",
        });
        let (mut row, red) = solve_band(s, st, &spec, &b, r_ms[i], &points, o)?;
        row.key = keys[i].hash().to_string();
        row.structure_s += std::mem::take(&mut st.setup_s);
        let band = (row, red);
        if let Some(store) = &store {
            store.put(&keys[i], &band)?;
        }
        stored[i] = Some(band);
        computed += 1;
        progress(FeProgress {
            done: i + 1,
            total: bands.len(),
            to_compute: to_compute - computed,
            message: "solved",
        });
    }
    let (rows, reduced): (Vec<BandResult>, Vec<ReducedBand>) = stored.into_iter().flatten().unzip();
    let mut r = assemble(
        s,
        &bands,
        &receivers,
        rows,
        o.track.radius,
        o.track.ie_order,
        computed,
        start,
    )?;
    r.reduced = reduced;
    r.radiation = "2.5d".into();
    Ok(r)
}

/// One band of [`run_reduced`]: the structure's response, the contact force and both
/// reduced radiation models (`key` empty: the caller's).
fn solve_band(
    s: &Scenario,
    st: &Structures,
    spec: &TrackSpec,
    b: &Band,
    r_ms: f64,
    points: &[[f64; 3]],
    o: &ReducedOptions,
) -> Result<StoredBand, FeChainError> {
    let wheel = &st.wheel;
    let c = s.air.speed_of_sound;
    let epw = o.track.elements_per_wavelength;
    let f = b.centre_hz;
    let t0 = Instant::now();
    // one solve per structure: the receptance and the displacement per newton
    let (aw, mut uw) = wheel.unit_response(f)?;
    let force_for = |ar: c64| {
        r_ms.sqrt() * railnoise_rolling::contact_force(aw, ar, s.contact.receptance).norm()
    };
    let ms = |st: &SeedStructure, set: &str, u: &[c64]| {
        super::surface_mean_square_velocity(st, set, f, u)
    };
    // the track is loaded by −F (the wheel by +F)
    let (ar, force, source) = match &st.track {
        TrackStructure::Finite(track) => {
            let (ar, mut ut) = track.unit_response(f)?;
            let force = force_for(ar);
            ut.iter_mut().for_each(|u| *u *= -force);
            let source = TrackSource {
                mean_square_velocity: [ms(track, RAIL_FACES, &ut)?, ms(track, SLAB_FACES, &ut)?],
                profiles: track_profiles(track, f, &ut)?,
                half_length: spec.length() / 2.0,
                window: None,
            };
            (ar, force, source)
        }
        TrackStructure::Periodic(p) => {
            let (sol, ar, u0) = p.unit_solution(f)?;
            let force = force_for(ar);
            let source = span_window(p, &sol, u0, f, c64::new(-force, 0.0), &o.window)?;
            (ar, force, source)
        }
    };
    uw.iter_mut().for_each(|u| *u *= force);
    let mean_square_velocity = [
        ms(wheel, "wheel_surface", &uw)?,
        source.mean_square_velocity[0],
        source.mean_square_velocity[1],
    ];
    let window = source.window;
    if let Some(w) = window.filter(|w| w.capped) {
        tracing::warn!(
            "2.5D band {} Hz: the periodic track's span window stopped at its cap of {} spans              per side with the rail's energy in the outermost spans at {:.1e} of span 0's              (tolerance {:.1e}); about {:.1e} of the rail's energy lies beyond the window:              the band is flagged unresolved (raise window.max_spans)",
            b.nominal_hz,
            w.spans,
            w.edge,
            o.window.tolerance,
            w.energy_beyond
        );
    }
    let structure_s = t0.elapsed().as_secs_f64();
    // the section's element size at the band's upper edge
    let to = TrackRadiationOptions {
        elements_per_wavelength: epw * b.upper_hz / f,
        ..o.track.clone()
    };
    let wo = WheelRadiationOptions {
        elements_per_wavelength: epw * b.upper_hz / f,
        ..o.wheel.clone()
    };
    let tr = track_pressure_profiles(spec, source.half_length, f, source.profiles, points, &to)?;
    let wr = wheel_pressure_from(wheel, spec, f, &uw, points, &wo)?;
    let comp = |name: &str| {
        tr.components
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, p)| p.clone())
            .unwrap_or_else(|| vec![c64::new(0.0, 0.0); points.len()])
    };
    let (pr, ps) = (comp("rail"), comp("slab"));
    let drop = |name: &str| {
        tr.components
            .iter()
            .position(|(n, _)| n == name)
            .and_then(|k| tr.dropped_fraction.get(k))
            .map_or(f64::NAN, |d| 1.0 - d)
    };
    let pressures = (0..points.len())
        .map(|j| [phasor(pr[j]), phasor(wr.pressures[j]), phasor(ps[j])])
        .collect();
    // the coarser of the two meshes sets the band's resolution
    let h = tr
        .element_size
        .max((c / f / wo.elements_per_wavelength).min(wo.radius / 6.0));
    let achieved = c / (b.upper_hz * h);
    let expected = accuracy::expected_rel_error(achieved);
    let row = BandResult {
        key: String::new(),
        band_hz: b.nominal_hz,
        frequency_hz: f,
        level: 0,
        dofs: tr.ndof + wr.ndof,
        elements_per_wavelength: achieved,
        elements_per_wavelength_near: achieved,
        expected_rel_error: expected,
        resolved: expected <= accuracy::RESOLVED_ERROR && !window.is_some_and(|w| w.capped),
        wheel_receptance: phasor(aw),
        rail_receptance: phasor(ar),
        track_models: None,
        force_rms: force,
        mean_square_velocity,
        transfer_ratio: [drop("rail"), 1.0 - wr.dropped_fraction, drop("slab")],
        checks: super::BandChecks::default(),
        pressures,
        build_s: 0.0,
        factorise_s: tr.solve_s + wr.solve_s,
        solve_s: 0.0,
        structure_s,
        peak_memory_mb: peak_memory_mb(),
        coupling: None,
    };
    let reduced = ReducedBand {
        band_hz: b.nominal_hz,
        track_dofs: tr.ndof,
        n_kappa: tr.n_kappa,
        n_kappa_quadrature: tr.n_kappa_quadrature,
        wheel_dofs: wr.ndof,
        n_orders: wr.n_orders,
        wheel_energy_left_out: wr.energy_left_out,
        track_s: tr.solve_s,
        wheel_s: wr.solve_s,
        window_spans: window.map_or(0, |w| w.spans),
        window_energy_beyond: window.map_or(0.0, |w| w.energy_beyond),
        window_capped: window.is_some_and(|w| w.capped),
    };
    if let Some(w) = window {
        tracing::info!(
            "2.5D band {} Hz: periodic track, source window ±{} spans ({:.1} m), {:.1e} of \
             the rail's energy beyond it",
            b.nominal_hz,
            w.spans,
            2.0 * source.half_length,
            w.energy_beyond
        );
    }
    tracing::info!(
        "2.5D band {} Hz: track {} DOFs × {} κ in {:.1} s, wheel {} DOFs × {} n in {:.1} s",
        b.nominal_hz,
        tr.ndof,
        tr.n_kappa,
        tr.solve_s,
        wr.ndof,
        wr.n_orders,
        wr.solve_s
    );
    Ok((row, reduced))
}

/// One band of a `--radiation 2.5d` run as `--dry-run` lists it (the sizes are known before
/// any solve; the wheel's orders n are chosen from its response, so only its meridian's
/// size is listed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReducedBandPlan {
    /// The stage, `reduced_band`.
    pub name: String,
    /// The key's hash (64 hex digits).
    pub key: String,
    /// Whether the run's store holds it (a rerun loads it instead of computing it).
    pub cached: bool,
    /// Nominal centre, Hz.
    pub band_hz: f64,
    /// Unknowns of the 2-D track section.
    pub track_dofs: usize,
    /// Axial wavenumbers solved (one LU each).
    pub n_kappa: usize,
    /// Axial wavenumbers of the inverse transform.
    pub n_kappa_quadrature: usize,
    /// Nodes of the wheel's meridian mesh (its P2 unknowns without the infinite elements').
    pub wheel_nodes: usize,
    /// P2 elements per wavelength at the band's upper edge (the coarser of the two meshes).
    pub elements_per_wavelength: f64,
    /// The track sources' half-extent along x the κ counts are planned for, m: the finite
    /// track's half-length, or the periodic track's span window at its cap
    /// ([`SpanWindowOptions::max_spans`]).
    #[serde(default)]
    pub source_half_length_m: f64,
    /// The κ counts are an upper bound, not the run's: the periodic track's window is
    /// grown in the band's solve, usually to fewer spans than the cap.
    #[serde(default)]
    pub kappa_is_bound: bool,
}

/// What [`run_reduced`] on `s` into `out` would solve per band (meshes only: no structure,
/// no solve), each band's key and whether `out/store` holds it (opened only if it exists,
/// with a shared lock: a dry run writes nothing). For the periodic track the κ counts are
/// planned for the span window at its cap (an upper bound: the window is grown in the
/// solve, [`ReducedBandPlan::kappa_is_bound`]).
pub fn plan_reduced(
    s: &Scenario,
    base_dir: &Path,
    out: Option<&Path>,
    o: &ReducedOptions,
) -> Result<Vec<ReducedBandPlan>, FeChainError> {
    s.validate().map_err(PipelineError::from)?;
    o.window.validate()?;
    let (bands, _, keys) = reduced_keys(s, base_dir, o)?;
    let store = super::existing_store(out)?;
    let c = s.air.speed_of_sound;
    let spec = seed_track_spec(s);
    let periodic = s.track.model == FeTrackModel::Periodic;
    let half_length = if periodic {
        // the window −N..=N at its cap, as `span_window` lays it
        let l = s.fastener.spacing;
        let x_load = match s.track.contact {
            crate::scenario::ContactPosition::MidSpan => 0.5 * l,
            crate::scenario::ContactPosition::Support => 0.0,
        };
        (o.window.max_spans as f64 + 0.5) * l + x_load
    } else {
        spec.length() / 2.0
    };
    let points: Vec<[f64; 3]> = s
        .receivers
        .iter()
        .flat_map(|set| set.receivers.iter().map(|r| r.position()))
        .collect();
    let mut plan = Vec::with_capacity(bands.len());
    for (b, k) in bands.iter().zip(&keys) {
        let f = b.centre_hz;
        let epw = o.track.elements_per_wavelength * b.upper_hz / f;
        let to = TrackRadiationOptions {
            elements_per_wavelength: epw,
            ..o.track.clone()
        };
        let (track_dofs, n_kappa, n_kappa_quadrature, h) =
            crate::radiation_2p5d::track_band_plan(&spec, half_length, f, &points, &to)?;
        let k_air = 2.0 * std::f64::consts::PI * f / c;
        let hw = (2.0 * std::f64::consts::PI / k_air / epw).min(o.wheel.radius / 6.0);
        let wheel_nodes =
            crate::radiation_axisym::wheel_meridian(o.wheel.radius, hw, o.wheel.h_wheel)
                .map_err(Radiation2p5dError::from)?
                .n_nodes();
        plan.push(ReducedBandPlan {
            name: REDUCED_BAND_STAGE.into(),
            key: k.hash().to_string(),
            cached: store.as_ref().is_some_and(|st| st.contains(k)),
            band_hz: b.nominal_hz,
            track_dofs,
            n_kappa,
            n_kappa_quadrature,
            wheel_nodes,
            elements_per_wavelength: c / (b.upper_hz * h.max(hw)),
            source_half_length_m: half_length,
            kappa_is_bound: periodic,
        });
    }
    Ok(plan)
}

/// The report's description of the reduced radiation and its per-band cost (the section
/// `report.md` shows in place of the 3-D air domain's).
pub fn report_section(r: &FeResults) -> String {
    use std::fmt::Write as _;
    let mut m = String::new();
    let _ = writeln!(
        m,
        "Radiation: **2.5D + axisymmetric** (`--radiation 2.5d`). Rail and slab: one 2-D \
         problem per axial wavenumber κ on the half disc of radius {} m about the rail over the \
         slab top (infinite elements of order {} beyond it; the slab top an infinite rigid \
         plane; the second rail mirrored). Wheel: one meridian problem per circumferential \
         order n (spherical infinite elements; the rail below it ignored; the second wheel \
         mirrored and both reflected in the slab top). Band levels are the levels at each \
         band's centre frequency.\n",
        r.radius_m, r.ie_order
    );
    let _ = writeln!(
        m,
        "| band Hz | track DOFs | κ | wheel DOFs | n | wheel energy left out | track s | wheel s |\n|---|---|---|---|---|---|---|---|"
    );
    for b in &r.reduced {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} | {:.1e} | {:.1} | {:.1} |",
            b.band_hz,
            b.track_dofs,
            b.n_kappa,
            b.wheel_dofs,
            b.n_orders,
            b.wheel_energy_left_out,
            b.track_s,
            b.wheel_s
        );
    }
    let _ = writeln!(m);
    if r.reduced.iter().any(|b| b.window_spans > 0) {
        let _ = writeln!(
            m,
            "Track: the infinite periodic track. Its source is the window of spans −N..=N \
             about the contact, grown per band until the rail's energy in spans ±N fell below \
             the tolerance relative to span 0's; the energy beyond it is extrapolated from the \
             last spans' decay.\n\n| band Hz | spans N | rail energy beyond | capped |\n|---|---|---|---|"
        );
        for b in &r.reduced {
            let _ = writeln!(
                m,
                "| {} | {} | {:.1e} | {} |",
                b.band_hz,
                b.window_spans,
                b.window_energy_beyond,
                if b.window_capped { "**yes**" } else { "no" }
            );
        }
        let _ = writeln!(m);
    }
    m
}

/// Per band where the 3-D run `three_d` has at least `min_epw` P2 elements per wavelength:
/// the reduced path's level minus the 3-D path's per component (rail, wheel, slab, total),
/// dB, the receivers' energies summed. Rows: (band Hz, [rail, wheel, slab, total]).
pub fn compare_bands(
    reduced: &FeResults,
    three_d: &FeResults,
    min_epw: f64,
) -> Vec<(f64, [f64; 4])> {
    let energy = |b: &BandResult, k: usize| -> f64 {
        b.pressures
            .iter()
            .map(|p| match k {
                3 => {
                    (super::complex(p[0]) + super::complex(p[1]) + super::complex(p[2])).norm_sqr()
                }
                _ => super::complex(p[k]).norm_sqr(),
            })
            .sum()
    };
    let mut out = Vec::new();
    for b3 in three_d
        .bands
        .iter()
        .filter(|b| b.elements_per_wavelength >= min_epw)
    {
        let Some(b2) = reduced.bands.iter().find(|b| b.band_hz == b3.band_hz) else {
            continue;
        };
        if b2.pressures.len() != b3.pressures.len() {
            continue;
        }
        let d = [0, 1, 2, 3].map(|k| 10.0 * (energy(b2, k) / energy(b3, k)).log10());
        out.push((b3.band_hz, d));
    }
    out
}

/// The report's comparison of the two paths ([`compare_bands`]) as a Markdown section.
pub fn comparison_section(rows: &[(f64, [f64; 4])], min_epw: f64) -> String {
    use std::fmt::Write as _;
    let mut m = String::new();
    let _ = writeln!(
        m,
        "\n## 2.5D + axisymmetric against the 3-D air domain\n\nBands where the 3-D mesh has at \
         least {min_epw} P2 elements per wavelength; level difference (reduced − 3-D) of the \
         receivers' summed energy, dB, untuned.\n\n\
         What differs between the two models (not numerical error): the 2.5D track radiates \
         over an infinite rigid slab-top plane with the second rail as a mirror image and the \
         rail alone in its section (no wheel above it to scatter or shield its sound); the \
         3-D domain is the finite quarter cylinder (8 spans) with the slab, its edges and the \
         ground and both bodies in one air, so the wheel–rail acoustic interaction (the \
         wheel's scattering of the rail's field and the reverse) is in the 3-D numbers only. \
         The wheel's meridian problems ignore the rail below it and reflect the wheel in the \
         slab-top plane (an image), where the 3-D path has the rail and the finite slab. \
         Both take the same structural response (same FE wheel and track, same contact \
         force).\n"
    );
    let _ = writeln!(
        m,
        "| band Hz | rail | wheel | slab | total |\n|---|---|---|---|---|"
    );
    for (b, d) in rows {
        let _ = writeln!(
            m,
            "| {b} | {:+.2} | {:+.2} | {:+.2} | {:+.2} |",
            d[0], d[1], d[2], d[3]
        );
    }
    m
}
