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
//! * The periodic track is not a 2.5D source (the run refuses `track.model = "periodic"`):
//!   the infinite track's transform along x has the rail's free-wave poles close to the real
//!   κ axis, which the κ rule here does not place nodes for.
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
use railnoise_structure::SeedStructure;
use serde::{Deserialize, Serialize};

use super::{
    accuracy, assemble, peak_memory_mb, phasor, BandResult, FeChainError, FeProgress, FeResults,
    CHAIN_VERSION, REDUCED_BAND_STAGE,
};
use crate::pipeline::{effective_roughness_bands, PipelineError};
use crate::radiation_2p5d::{
    seed_track_spec, track_pressure_from, Radiation2p5dError, TrackRadiationOptions,
};
use crate::radiation_axisym::{wheel_pressure_from, WheelRadiationOptions};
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
    /// The track's and the wheel's options and the FE element sizes.
    options: &'a ReducedOptions,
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
    let keys = bands
        .iter()
        .zip(&r_ms)
        .map(|(b, &ms)| {
            let inputs = ReducedBandInputs {
                scenario: &scenario,
                band_hz: [b.nominal_hz, b.centre_hz, b.lower_hz, b.upper_hz],
                mean_square_roughness: ms,
                options: o,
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

/// The FE wheel and track of a reduced run with their Krylov models.
struct Structures {
    wheel: SeedStructure,
    track: SeedStructure,
    /// Seconds of the two Krylov models (booked to the first computed band's
    /// `structure_s`).
    setup_s: f64,
}

impl Structures {
    fn build(s: &Scenario, o: &ReducedOptions) -> Result<Structures, FeChainError> {
        let wheel = seed_wheel(s, o.structure_h.0)?;
        let track = seed_track(s, o.structure_h.1, TrackFoundation::Slab)?;
        // the two Krylov models (most of the structure's cost: one factorisation and the
        // Arnoldi solves each, largely sequential) are built side by side on the two cores
        let t_setup = Instant::now();
        let (wk, tk) = rayon::join(|| wheel.krylov_model(), || track.krylov_model());
        wk?;
        tk?;
        Ok(Structures {
            wheel,
            track,
            setup_s: t_setup.elapsed().as_secs_f64(),
        })
    }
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
    if s.track.model != crate::scenario::FeTrackModel::Fe8Span {
        // the 2.5D sources are Fourier transforms of the finite FE track's response
        return Err(FeChainError::Option {
            option: "track.model (with acoustic_domain.radiation = \"2.5d\")".into(),
            value: "periodic".into(),
            allowed: "fe-8-span (the periodic track is not yet a 2.5D source)".into(),
        });
    }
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
    let (wheel, track) = (&st.wheel, &st.track);
    let c = s.air.speed_of_sound;
    let epw = o.track.elements_per_wavelength;
    let f = b.centre_hz;
    let t0 = Instant::now();
    // one solve per structure: the receptance and the displacement per newton
    let (aw, mut uw) = wheel.unit_response(f)?;
    let (ar, mut ut) = track.unit_response(f)?;
    let force = r_ms.sqrt() * railnoise_rolling::contact_force(aw, ar, s.contact.receptance).norm();
    uw.iter_mut().for_each(|u| *u *= force);
    ut.iter_mut().for_each(|u| *u *= -force);
    let ms = |st: &SeedStructure, set: &str, u: &[c64]| {
        super::surface_mean_square_velocity(st, set, f, u)
    };
    let mean_square_velocity = [
        ms(wheel, "wheel_surface", &uw)?,
        ms(track, "rail_surface", &ut)?,
        ms(track, "track_surface", &ut)?,
    ];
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
    let tr = track_pressure_from(track, spec, f, &ut, points, &to)?;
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
        resolved: expected <= accuracy::RESOLVED_ERROR,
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
    };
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
}

/// What [`run_reduced`] on `s` into `out` would solve per band (meshes only: no structure,
/// no solve), each band's key and whether `out/store` holds it (opened only if it exists,
/// with a shared lock: a dry run writes nothing).
pub fn plan_reduced(
    s: &Scenario,
    base_dir: &Path,
    out: Option<&Path>,
    o: &ReducedOptions,
) -> Result<Vec<ReducedBandPlan>, FeChainError> {
    s.validate().map_err(PipelineError::from)?;
    let (bands, _, keys) = reduced_keys(s, base_dir, o)?;
    let store = super::existing_store(out)?;
    let c = s.air.speed_of_sound;
    let spec = seed_track_spec(s);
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
            crate::radiation_2p5d::track_band_plan(&spec, f, &points, &to)?;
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
