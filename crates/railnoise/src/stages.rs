//! The typed stages of the analytic rolling path, each stored in the [`ArtifactStore`].
//!
//! A stage has an input (the scenario fields and options it reads, serialised into its key),
//! a [`StageKey`] (those inputs, the stage's version and the keys of the upstream artifacts
//! it reads) and a serialisable output. Keys are computed without computing anything, so
//! [`plan`] tells what a run would compute and what is cached (`railnoise run --dry-run`).
//!
//! | stage | reads | output |
//! |---|---|---|
//! | `geometry` | bands, speed, receivers, pass-by position, air | band centres, receivers, pass-by |
//! | `contact` | wheel load, radii, elastic constants, `contact.*` | Hertz patch, a_c |
//! | `receptances` | rail, fastener, slab track, wheel modes, track model; geometry | a_w, a_r per band, through `dyn Receptance` |
//! | `excitation` | roughness tables (their content), contact filter, band rule; geometry, contact | effective roughness per band |
//! | `transfers` | radiation geometry, air, frequencies per band; geometry, contact, receptances | per-band transfers per unit roughness |
//! | `contact-force` | transfers, excitation | force spectrum |
//! | `surface-motion` | transfers, excitation | wheel, rail, slab velocity |
//! | `rolling-sources` | transfers, excitation | sound power per component |
//! | `receiver-pressures` | geometry, transfers, excitation | SPL per receiver, ISO 3095 pass-by |
//! | `post-processing` | CNOSSOS-EU choices; geometry, transfers | the CNOSSOS-EU comparison |
//! | `report` | title; every stage above | [`RollingResults`] |
//!
//! Formatting (CSV, JSON, SVG, `report.md`) is done from [`RollingResults`] by
//! [`crate::pipeline::write_reports`], outside the stages.

use std::path::Path;

use railnoise_core::{BandSet, Quantity, Receiver, Spectrum};
use railnoise_rolling::radiation::PassBy;
use railnoise_rolling::roughness::{energy_sum, to_frequency_bands};
use railnoise_rolling::{BandConversion, BandTransfer, HertzContact, TableRoughness};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::pipeline::{
    cnossos_comparison, contact_filter, labelled, resolve_roughness, rolling_model, spectrum_from,
    CnossosComparison, Directivity, LabelledSpectrum, PipelineError, ReceiverResult,
    RollingResults,
};
use crate::store::{ArtifactStore, StageKey};
use crate::Scenario;

/// The test hook of the kill-and-resume tests: with `RAILNOISE_TEST_ABORT_AFTER_STAGES=N`, the
/// process aborts (SIGABRT, no clean-up, as a kill) right after the N-th computed stage is
/// stored.
pub const ABORT_AFTER_STAGES_ENV: &str = "RAILNOISE_TEST_ABORT_AFTER_STAGES";

/// One stage of a plan: its name, key and whether its artifact is stored.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StageStatus {
    /// Stage name.
    pub name: String,
    /// The key's hash (64 hex digits).
    pub key: String,
    /// Whether the store holds it (so a run reads it instead of computing it).
    pub cached: bool,
}

/// The keys of every stage of the analytic path, in run order.
#[derive(Debug, Clone)]
pub struct Keys {
    geometry: StageKey,
    contact: StageKey,
    receptances: StageKey,
    excitation: StageKey,
    transfers: StageKey,
    force: StageKey,
    motion: StageKey,
    sources: StageKey,
    pressures: StageKey,
    post: StageKey,
    report: StageKey,
}

impl Keys {
    /// The stages in run order.
    pub fn list(&self) -> [&StageKey; 11] {
        [
            &self.geometry,
            &self.contact,
            &self.receptances,
            &self.excitation,
            &self.transfers,
            &self.force,
            &self.motion,
            &self.sources,
            &self.pressures,
            &self.post,
            &self.report,
        ]
    }
}

/// The keys of the analytic path for `s`, computed from its inputs only (the roughness files
/// are read: their content, not their name, is in the key).
pub fn keys(s: &Scenario, base_dir: &Path) -> Result<Keys, PipelineError> {
    s.validate()?;
    let r = &s.rolling;
    let geometry = StageKey::new(
        "geometry",
        1,
        &(&s.bands, &s.operation, &s.receivers, &r.passby, &s.air),
        &[],
    )?;
    let contact = StageKey::new(
        "contact",
        1,
        &(
            &s.wheel,
            &s.rail.material,
            r.rail_head_radius,
            r.wheel_transverse_curvature,
            &s.contact,
        ),
        &[],
    )?;
    let receptances = StageKey::new(
        "receptances",
        1,
        &(
            &s.rail,
            &s.fastener,
            &s.slab_track,
            (s.wheel.unsprung_mass, s.wheel.diameter),
            (r.track_model, r.discrete_supports),
            (
                r.wheel_tread_width,
                r.wheel_hub_radius,
                r.wheel_modal_set,
                &r.wheel_modes,
            ),
        ),
        &[&geometry],
    )?;
    let (rail_r, wheel_r) = roughness_tables(s, base_dir)?;
    let excitation = StageKey::new(
        "excitation",
        1,
        &(&rail_r, &wheel_r, &r.contact_filter, r.band_conversion),
        &[&geometry, &contact],
    )?;
    let transfers = StageKey::new(
        "transfers",
        1,
        &(
            r.frequencies_per_band,
            (r.rail_radiating_radius, r.rail_lateral_position),
            (r.rail_radiating_height, r.slab_surface_height),
            railnoise_rolling::model::FINE_FREQUENCIES_PER_BAND,
        ),
        &[&geometry, &contact, &receptances],
    )?;
    let both = [&transfers, &excitation];
    let force = StageKey::new("contact-force", 1, &(), &both)?;
    let motion = StageKey::new("surface-motion", 1, &(), &both)?;
    let sources = StageKey::new("rolling-sources", 1, &(), &both)?;
    let pressures = StageKey::new(
        "receiver-pressures",
        1,
        &(),
        &[&geometry, &transfers, &excitation],
    )?;
    let post = StageKey::new(
        "post-processing",
        1,
        &(
            &rail_r,
            &wheel_r,
            &r.cnossos_contact_filter,
            &r.cnossos_track,
            &r.cnossos_wheel,
            r.band_conversion,
        ),
        &[&geometry, &transfers],
    )?;
    let report = StageKey::new(
        "report",
        1,
        &s.title,
        &[
            &geometry,
            &contact,
            &excitation,
            &transfers,
            &force,
            &motion,
            &sources,
            &pressures,
            &post,
        ],
    )?;
    Ok(Keys {
        geometry,
        contact,
        receptances,
        excitation,
        transfers,
        force,
        motion,
        sources,
        pressures,
        post,
        report,
    })
}

/// What a run of `s` would compute and what `store` already holds.
pub fn plan(
    s: &Scenario,
    base_dir: &Path,
    store: Option<&ArtifactStore>,
) -> Result<Vec<StageStatus>, PipelineError> {
    Ok(keys(s, base_dir)?
        .list()
        .iter()
        .map(|k| StageStatus {
            name: k.stage().to_string(),
            key: k.hash().to_string(),
            cached: store.is_some_and(|st| st.contains(k)),
        })
        .collect())
}

fn roughness_tables(
    s: &Scenario,
    base_dir: &Path,
) -> Result<(TableRoughness, TableRoughness), PipelineError> {
    Ok((
        resolve_roughness(s, &s.roughness.rail, true, base_dir)?,
        resolve_roughness(s, &s.roughness.wheel, false, base_dir)?,
    ))
}

/// Runs stages against an optional store, recording what was computed.
struct Runner<'a> {
    store: Option<&'a ArtifactStore>,
    computed: usize,
    abort_after: Option<usize>,
    log: Vec<StageStatus>,
}

impl Runner<'_> {
    fn stage<T: Serialize + DeserializeOwned>(
        &mut self,
        key: &StageKey,
        compute: impl FnOnce() -> Result<T, PipelineError>,
    ) -> Result<T, PipelineError> {
        if let Some(store) = self.store {
            if let Some(v) = store.get(key)? {
                tracing::info!("stage {key}: cached");
                self.log.push(status(key, true));
                return Ok(v);
            }
        }
        let v = compute()?;
        if let Some(store) = self.store {
            store.put(key, &v)?;
        }
        tracing::info!("stage {key}: computed");
        self.log.push(status(key, false));
        self.computed += 1;
        if self.abort_after == Some(self.computed) {
            tracing::error!("{ABORT_AFTER_STAGES_ENV}: aborting after stage {key}");
            std::process::abort();
        }
        Ok(v)
    }
}

fn status(key: &StageKey, cached: bool) -> StageStatus {
    StageStatus {
        name: key.stage().to_string(),
        key: key.hash().to_string(),
        cached,
    }
}

/// Output of `geometry`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Geometry {
    /// Band nominal centres, Hz.
    pub bands_hz: Vec<f64>,
    /// Speed, m/s.
    pub speed_m_per_s: f64,
    /// Receivers with their set names.
    pub receivers: Vec<(String, Receiver)>,
    /// The ISO 3095 pass-by.
    pub passby: PassBy,
    /// Receiver sets on an arc: set name and the angle of each receiver, degrees.
    pub arcs: Vec<(String, Vec<f64>)>,
}

/// Output of `contact`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ContactStage {
    /// Hertz contact of the static load.
    pub hertz: HertzContact,
    /// Contact receptance used, m/N.
    pub contact_receptance: f64,
}

/// One band of `receptances`: complex point receptances at the band centre, m/N.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReceptanceRow {
    /// Exact band centre, Hz.
    pub centre_hz: f64,
    /// Wheel a_w (re, im).
    pub wheel: (f64, f64),
    /// Rail a_r (re, im).
    pub rail: (f64, f64),
}

/// Output of `receptances`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Receptances {
    /// The receptance models' names (`Receptance::name`).
    pub models: (String, String),
    /// Per band.
    pub rows: Vec<ReceptanceRow>,
}

/// Output of `excitation`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Excitation {
    /// Per wavelength band: wavelength (m), rail, wheel, combined, contact filter, effective
    /// (dB re 1 µm).
    pub wavelength_rows: Vec<[f64; 6]>,
    /// Effective roughness on the frequency bands by the scenario's rule.
    pub roughness: LabelledSpectrum,
    /// The same by the three rules (band overlap, energy log-interpolation, level
    /// linear-interpolation), for the comparison table.
    pub by_rule: Vec<LabelledSpectrum>,
    /// Bands where the table's end value was held, Hz.
    pub held_bands_hz: Vec<f64>,
    /// Mean-square effective roughness per band, m².
    pub mean_square: Vec<f64>,
}

/// Output of `receiver-pressures`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Pressures {
    /// Per receiver.
    pub receivers: Vec<ReceiverResult>,
    /// ISO 3095 pass-by per component and total.
    pub passby: Vec<LabelledSpectrum>,
    /// Overall pass-by, dB(A).
    pub passby_dba: f64,
}

/// Run the analytic rolling path of `s` stage by stage; with a store, each stage's artifact
/// is read if present and written as soon as it is computed. Returns the results and what
/// each stage did.
pub fn run_stages(
    s: &Scenario,
    base_dir: &Path,
    store: Option<&ArtifactStore>,
) -> Result<(RollingResults, Vec<StageStatus>), PipelineError> {
    let k = keys(s, base_dir)?;
    let abort_after = std::env::var(ABORT_AFTER_STAGES_ENV)
        .ok()
        .and_then(|v| v.parse::<usize>().ok());
    let mut run = Runner {
        store,
        computed: 0,
        abort_after,
        log: Vec::new(),
    };
    let bands = s.bands.band_set()?;
    let geometry: Geometry = run.stage(&k.geometry, || {
        Ok(Geometry {
            bands_hz: bands.iter().map(|b| b.nominal_hz).collect(),
            speed_m_per_s: s.operation.speed_m_per_s(),
            receivers: s.named_receivers(),
            passby: PassBy {
                distance: s.rolling.passby.distance,
                height: s.rolling.passby.height,
                axles: s.rolling.passby.axles,
                length: s.rolling.passby.train_length,
            },
            arcs: s
                .receivers
                .iter()
                .filter(|set| {
                    set.angles_deg.len() == set.receivers.len() && !set.angles_deg.is_empty()
                })
                .map(|set| (set.name.clone(), set.angles_deg.clone()))
                .collect(),
        })
    })?;
    let contact: ContactStage = run.stage(&k.contact, || {
        let (model, hertz) = rolling_model(s)?;
        Ok(ContactStage {
            hertz,
            contact_receptance: model.contact_receptance,
        })
    })?;
    let _receptances: Receptances = run.stage(&k.receptances, || receptances(s, &bands))?;
    let excitation: Excitation = run.stage(&k.excitation, || {
        excitation(s, base_dir, &bands, geometry.speed_m_per_s, &contact.hertz)
    })?;
    let transfers: Vec<BandTransfer> = run.stage(&k.transfers, || {
        let (model, _) = rolling_model(s)?;
        let plain: Vec<Receiver> = geometry.receivers.iter().map(|(_, r)| r.clone()).collect();
        Ok(model.band_transfers(&bands, &plain, Some(&geometry.passby))?)
    })?;
    let ms_r = &excitation.mean_square;
    let at = |sel: &dyn Fn(&BandTransfer) -> f64| -> Vec<f64> {
        transfers
            .iter()
            .zip(ms_r)
            .map(|(t, m)| sel(t) * m)
            .collect()
    };
    let force: LabelledSpectrum = run.stage(&k.force, || {
        labelled(
            "force_db_re_1N",
            &spectrum_from(&bands, Quantity::Force, at(&|t| t.force).into_iter())?,
            false,
        )
    })?;
    let motion: Vec<LabelledSpectrum> = run.stage(&k.motion, || {
        let v = |name: &str, sel: &dyn Fn(&BandTransfer) -> f64| {
            labelled(
                name,
                &spectrum_from(&bands, Quantity::Velocity, at(sel).into_iter())?,
                false,
            )
        };
        Ok(vec![
            v("wheel_velocity_db", &|t| t.wheel_velocity)?,
            v("rail_velocity_db", &|t| t.rail_velocity)?,
            v("slab_velocity_db", &|t| t.slab_velocity)?,
        ])
    })?;
    let (sound_power, transfer_db): (Vec<LabelledSpectrum>, Vec<LabelledSpectrum>) =
        run.stage(&k.sources, || {
            let w = |sel: &dyn Fn(&BandTransfer) -> f64| {
                spectrum_from(&bands, Quantity::SoundPower, at(sel).into_iter())
            };
            let (rail_w, wheel_w, slab_w) = (
                w(&|t| t.rail_power)?,
                w(&|t| t.wheel_power)?,
                w(&|t| t.slab_power)?,
            );
            let total_w = Spectrum::energy_sum(&[&rail_w, &wheel_w, &slab_w])?;
            let unit = |sel: &dyn Fn(&BandTransfer) -> f64| {
                spectrum_from(
                    &bands,
                    Quantity::SoundPower,
                    transfers.iter().map(|t| 1e-12 * sel(t)),
                )
            };
            Ok((
                vec![
                    labelled("rail_db", &rail_w, true)?,
                    labelled("wheel_db", &wheel_w, true)?,
                    labelled("slab_db", &slab_w, true)?,
                    labelled("total_db", &total_w, true)?,
                ],
                vec![
                    labelled("rail_transfer_db", &unit(&|t| t.rail_power)?, false)?,
                    labelled("wheel_transfer_db", &unit(&|t| t.wheel_power)?, false)?,
                    labelled("slab_transfer_db", &unit(&|t| t.slab_power)?, false)?,
                ],
            ))
        })?;
    let pressures: Pressures = run.stage(&k.pressures, || {
        pressures(&bands, &geometry, &transfers, ms_r)
    })?;
    let cnossos: Option<CnossosComparison> = run.stage(&k.post, || {
        cnossos_comparison(s, base_dir, &bands, &transfers, &geometry.passby)
    })?;
    let results: RollingResults = run.stage(&k.report, || {
        let mut response = vec![force.clone()];
        response.extend(motion.iter().cloned());
        Ok(RollingResults {
            title: s.title.clone(),
            speed_kmh: s.operation.speed_kmh,
            bands_hz: geometry.bands_hz.clone(),
            hertz: contact.hertz,
            contact_receptance: contact.contact_receptance,
            roughness: excitation.roughness.clone(),
            roughness_held_bands_hz: excitation.held_bands_hz.clone(),
            roughness_by_rule: excitation.by_rule.clone(),
            roughness_wavelength_rows: excitation.wavelength_rows.clone(),
            transfers: transfers.clone(),
            response,
            sound_power: sound_power.clone(),
            transfer_db: transfer_db.clone(),
            receivers: pressures.receivers.clone(),
            passby: pressures.passby.clone(),
            passby_dba: pressures.passby_dba,
            cnossos: cnossos.clone(),
            directivity: directivity(&geometry, &pressures.receivers),
        })
    })?;
    Ok((results, run.log))
}

/// The wheel and track point receptances at the band centres, through `dyn Receptance`: the
/// analytic models here; an FE table (`railnoise_structure::ReceptanceTable`) plugs in the same
/// way.
fn receptances(s: &Scenario, bands: &BandSet) -> Result<Receptances, PipelineError> {
    let (model, _) = rolling_model(s)?;
    let pair = model.contact_pair()?;
    let rows = bands
        .iter()
        .map(|b| {
            let (w, r) = pair.receptances(b.centre_hz)?;
            Ok(ReceptanceRow {
                centre_hz: b.centre_hz,
                wheel: (w.re, w.im),
                rail: (r.re, r.im),
            })
        })
        .collect::<Result<Vec<_>, PipelineError>>()?;
    Ok(Receptances {
        models: (pair.wheel.name(), pair.track.name()),
        rows,
    })
}

fn excitation(
    s: &Scenario,
    base_dir: &Path,
    bands: &BandSet,
    v: f64,
    h: &HertzContact,
) -> Result<Excitation, PipelineError> {
    // The one place the roughness is resolved for the run.
    let (rail_r, wheel_r) = roughness_tables(s, base_dir)?;
    let combined = energy_sum("combined", &rail_r, &wheel_r);
    let filter = contact_filter(s, h)?;
    let effective = combined.with_offsets("effective", &filter);
    let wavelength_rows = combined
        .levels
        .iter()
        .zip(&effective.levels)
        .map(|(&(w, lc), &(_, le))| {
            [
                10f64.powf(w as f64 / 10.0),
                rail_r.level_held(w).0,
                wheel_r.level_held(w).0,
                lc,
                filter(w),
                le,
            ]
        })
        .collect();
    let rf = to_frequency_bands(&effective, v, bands, s.rolling.band_conversion)?;
    let roughness = labelled("effective_roughness_db", &rf.spectrum, false)?;
    let mut by_rule = Vec::new();
    for (name, rule) in [
        ("band_overlap_db", BandConversion::BandOverlap),
        (
            "energy_log_interpolation_db",
            BandConversion::EnergyLogInterpolation,
        ),
        (
            "level_linear_interpolation_db",
            BandConversion::LevelLinearInterpolation,
        ),
    ] {
        let alt = to_frequency_bands(&effective, v, bands, rule)?;
        by_rule.push(labelled(name, &alt.spectrum, false)?);
    }
    Ok(Excitation {
        wavelength_rows,
        roughness,
        by_rule,
        held_bands_hz: rf
            .held_bands
            .iter()
            .filter_map(|&i| bands.get(i).map(|b| b.nominal_hz))
            .collect(),
        mean_square: rf.spectrum.energies(),
    })
}

fn pressures(
    bands: &BandSet,
    geometry: &Geometry,
    transfers: &[BandTransfer],
    ms_r: &[f64],
) -> Result<Pressures, PipelineError> {
    let mut receivers = Vec::with_capacity(geometry.receivers.len());
    for (i, (set, r)) in geometry.receivers.iter().enumerate() {
        let comp = |c: usize| {
            spectrum_from(
                bands,
                Quantity::SoundPressure,
                transfers
                    .iter()
                    .zip(ms_r)
                    .map(move |(t, m)| t.receivers.get(i).map_or(0.0, |p| p[c]) * m),
            )
        };
        let (sr, sw, ss) = (comp(0)?, comp(1)?, comp(2)?);
        let st = Spectrum::energy_sum(&[&sr, &sw, &ss])?;
        receivers.push(ReceiverResult {
            set: set.clone(),
            name: r.name.clone(),
            y: r.y,
            z: r.z,
            rail: labelled("rail", &sr, true)?,
            wheel: labelled("wheel", &sw, true)?,
            slab: labelled("slab", &ss, true)?,
            total: labelled("total", &st, true)?,
        });
    }
    let pcomp = |c: usize| {
        spectrum_from(
            bands,
            Quantity::SoundPressure,
            transfers
                .iter()
                .zip(ms_r)
                .map(move |(t, m)| t.passby.map_or(0.0, |p| p[c]) * m),
        )
    };
    let (pr, pw, ps) = (pcomp(0)?, pcomp(1)?, pcomp(2)?);
    let pt = Spectrum::energy_sum(&[&pr, &pw, &ps])?;
    let passby = vec![
        labelled("rail_db", &pr, true)?,
        labelled("wheel_db", &pw, true)?,
        labelled("slab_db", &ps, true)?,
        labelled("total_db", &pt, true)?,
    ];
    let passby_dba = passby
        .get(3)
        .and_then(|p| p.overall_dba)
        .unwrap_or(f64::NAN);
    Ok(Pressures {
        receivers,
        passby,
        passby_dba,
    })
}

/// The overall A-weighted level per component on each arc, in the arc's angle order.
fn directivity(geometry: &Geometry, receivers: &[ReceiverResult]) -> Vec<Directivity> {
    geometry
        .arcs
        .iter()
        .map(|(set, angles)| {
            let on: Vec<&ReceiverResult> = receivers.iter().filter(|r| &r.set == set).collect();
            let dba = |sel: &dyn Fn(&ReceiverResult) -> &LabelledSpectrum| -> Vec<f64> {
                on.iter()
                    .map(|r| sel(r).overall_dba.unwrap_or(f64::NAN))
                    .collect()
            };
            Directivity {
                set: set.clone(),
                angles_deg: angles.clone(),
                rail_dba: dba(&|r| &r.rail),
                wheel_dba: dba(&|r| &r.wheel),
                slab_dba: dba(&|r| &r.slab),
                total_dba: dba(&|r| &r.total),
            }
        })
        .collect()
}

/// Run the analytic rolling path of `s` without a store (every stage computed) and write its
/// tables into `writer` ([`crate::pipeline::write_tables`]). `base_dir` resolves relative
/// roughness CSV paths.
pub fn run_rolling(
    s: &Scenario,
    base_dir: &Path,
    writer: &mut crate::pipeline::Writer,
) -> Result<RollingResults, PipelineError> {
    let (results, _) = run_stages(s, base_dir, None)?;
    crate::pipeline::write_tables(&results, &s.bands.band_set()?, writer)?;
    Ok(results)
}
