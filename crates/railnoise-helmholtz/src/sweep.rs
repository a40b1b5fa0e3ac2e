//! Frequency sweeps that lose nothing on interrupt.
//!
//! Each finished frequency is one [`FrequencyRecord`] in the artifact store
//! ([`railnoise_core::store`]), written atomically as soon as it is solved. A
//! [`ResultsStore`] is a store folder and a **model key**: everything that makes the
//! result (the caller's model description: geometry, mesh, air, boundary conditions,
//! sources, receivers, solver options). Each frequency's key is stage
//! `helmholtz_frequency`, the frequency's bits and the model key as its upstream, so a
//! rerun of the same model skips the frequencies already stored and computes only the
//! rest, and two different models never share a result. A corrupted record is reported
//! with a warning, moved aside and recomputed. Frequencies run in parallel with rayon; the
//! solver inside each is expected to be sequential (faer `Par::Seq`), since the
//! parallelism is here.
//!
//! The JSON-lines `ResultsFile` of earlier versions had no model key (results of two
//! models could mix); its files are not read.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use railnoise_core::store::{ArtifactStore, StageKey};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::HelmholtzError;

/// The store stage of one frequency of a sweep.
pub const FREQUENCY_STAGE: &str = "helmholtz_frequency";

/// The store stage of a model's key (the upstream of its frequencies' keys).
pub const MODEL_STAGE: &str = "helmholtz_model";

/// Bump when a record's numbers change for the same model and frequency.
const SWEEP_VERSION: u32 = 1;

/// The result at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyRecord {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Complex pressure at each receiver, Pa, as (re, im).
    pub pressure: Vec<[f64; 2]>,
    /// Radiated sound power, W, where computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_power_w: Option<f64>,
    /// Number of unknowns of the system solved.
    pub ndof: usize,
    /// Seconds of factorisation and solve.
    pub solve_s: f64,
}

/// The records of one model's sweeps in an artifact store.
#[derive(Debug, Clone)]
pub struct ResultsStore {
    store: ArtifactStore,
    model: StageKey,
}

impl ResultsStore {
    /// Open (or create) the store folder `dir` for the model described by `model`: every
    /// input that makes its results (serialised to canonical JSON into the model key).
    pub fn open(dir: &Path, model: &impl Serialize) -> Result<ResultsStore, HelmholtzError> {
        Self::in_store(&ArtifactStore::open(dir)?, model)
    }

    /// The same on an open artifact store (a run's `OUT/store`).
    pub fn in_store(
        store: &ArtifactStore,
        model: &impl Serialize,
    ) -> Result<ResultsStore, HelmholtzError> {
        Ok(ResultsStore {
            store: store.clone(),
            model: StageKey::new(MODEL_STAGE, SWEEP_VERSION, model, &[])?,
        })
    }

    /// A store for a variant of this model (`extra`: what the variant adds, e.g. a band's
    /// mesh size): its own model key, derived from this one.
    pub fn variant(&self, extra: &impl Serialize) -> Result<ResultsStore, HelmholtzError> {
        Ok(ResultsStore {
            store: self.store.clone(),
            model: StageKey::new(MODEL_STAGE, SWEEP_VERSION, extra, &[&self.model])?,
        })
    }

    /// The model key.
    pub fn model_key(&self) -> &StageKey {
        &self.model
    }

    /// The key of frequency `f` of this model.
    pub fn key(&self, f: f64) -> Result<StageKey, HelmholtzError> {
        Ok(StageKey::new(
            FREQUENCY_STAGE,
            SWEEP_VERSION,
            &f.to_bits(),
            &[&self.model],
        )?)
    }

    /// The stored record of frequency `f`, or `None` (absent, or corrupted: warned and
    /// moved aside so the caller recomputes it).
    pub fn get(&self, f: f64) -> Result<Option<FrequencyRecord>, HelmholtzError> {
        Ok(self.store.get(&self.key(f)?)?)
    }

    /// Whether frequency `f` is stored (not verified: see `ArtifactStore::contains`).
    pub fn has(&self, f: f64) -> Result<bool, HelmholtzError> {
        Ok(self.store.contains(&self.key(f)?))
    }

    /// Store one record, atomically.
    pub fn put(&self, r: &FrequencyRecord) -> Result<(), HelmholtzError> {
        Ok(self.store.put(&self.key(r.frequency_hz)?, r)?)
    }

    /// The artifact store.
    pub fn store(&self) -> &ArtifactStore {
        &self.store
    }
}

/// Run `solve` at every frequency not yet in `store` (in parallel), storing
/// each result as it finishes; `progress(done, total)` is called after each.
/// Returns all records, old and new, sorted by frequency. The first error
/// stops the sweep (results finished so far stay in the store).
pub fn run_sweep<F>(
    frequencies: &[f64],
    store: Option<&ResultsStore>,
    progress: &(dyn Fn(usize, usize) + Sync),
    solve: F,
) -> Result<Vec<FrequencyRecord>, HelmholtzError>
where
    F: Fn(f64) -> Result<FrequencyRecord, HelmholtzError> + Sync,
{
    let stored: Vec<Option<FrequencyRecord>> = frequencies
        .iter()
        .map(|&f| match store {
            Some(s) => s.get(f),
            None => Ok(None),
        })
        .collect::<Result<_, _>>()?;
    let todo: Vec<f64> = frequencies
        .iter()
        .zip(&stored)
        .filter(|(_, r)| r.is_none())
        .map(|(&f, _)| f)
        .collect();
    let total = frequencies.len();
    let done = AtomicUsize::new(total - todo.len());
    progress(done.load(Ordering::Relaxed), total);
    let new: Vec<FrequencyRecord> = todo
        .par_iter()
        .map(|&f| {
            let r = solve(f)?;
            if let Some(s) = store {
                s.put(&r)?;
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(r)
        })
        .collect::<Result<_, HelmholtzError>>()?;
    let mut all: Vec<FrequencyRecord> = stored.into_iter().flatten().chain(new).collect();
    all.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(all)
}

/// One band of a per-band sweep: its upper edge sizes the mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandPlan {
    /// Upper band edge, Hz (sets the element size c/(f·E)).
    pub upper_hz: f64,
    /// Frequencies to solve in this band, Hz.
    pub frequencies: Vec<f64>,
}

/// What a band adds to the model key of a per-band sweep.
#[derive(Serialize)]
struct BandVariant<'a> {
    element_size_bits: u64,
    upper_hz: f64,
    elements_per_wavelength: f64,
    speed_of_sound: f64,
    receivers: &'a [[f64; 3]],
    power_surface: Option<(&'a str, f64)>,
}

/// What a per-band sweep evaluates at each frequency.
pub struct SweepOutputs<'a> {
    /// Receivers, m (in the FE mesh or the infinite-element region).
    pub receivers: &'a [[f64; 3]],
    /// A closed face set enclosing the sources, with the orientation of its
    /// normals (+1 if they already point away from the sources), for the
    /// radiated sound power.
    pub power_surface: Option<(&'a str, f64)>,
}

/// A frequency sweep with one mesh per band: for each band, `build(h)` makes
/// the model with element size h = c/(f_upper·E) (assembled once), the solver
/// is analysed once, and the band's frequencies run in parallel (faer
/// sequential inside), each written to `store` as it finishes, under the band's own model
/// key (`store`'s, with the band's element size, the outputs and the sweep's options added).
/// Bands whose frequencies are all in `store` are not even meshed. `progress(done, total)`
/// counts frequencies over all bands.
pub fn sweep_bands<B, S>(
    bands: &[BandPlan],
    elements_per_wavelength: f64,
    speed_of_sound: f64,
    build: B,
    sources: S,
    outputs: &SweepOutputs<'_>,
    store: Option<&ResultsStore>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<FrequencyRecord>, HelmholtzError>
where
    B: Fn(f64) -> Result<crate::model::AcousticModel, HelmholtzError>,
    S: Fn(
        &crate::model::AcousticModel,
    ) -> Result<Vec<Box<dyn railnoise_fem::AcousticSource>>, HelmholtzError>,
{
    crate::error::check_range(
        "elements_per_wavelength",
        elements_per_wavelength,
        0.5,
        200.0,
    )?;
    crate::error::check_positive("speed_of_sound", speed_of_sound)?;
    let total: usize = bands.iter().map(|b| b.frequencies.len()).sum();
    let done_before = AtomicUsize::new(0);
    let mut all = Vec::new();
    for band in bands {
        crate::error::check_positive("band upper edge (Hz)", band.upper_hz)?;
        let offset = done_before.load(Ordering::Relaxed);
        let band_progress = |d: usize, _t: usize| progress(offset + d, total);
        let h = speed_of_sound / (band.upper_hz * elements_per_wavelength);
        let band_store = match store {
            Some(s) => Some(s.variant(&BandVariant {
                element_size_bits: h.to_bits(),
                upper_hz: band.upper_hz,
                elements_per_wavelength,
                speed_of_sound,
                receivers: outputs.receivers,
                power_surface: outputs.power_surface,
            })?),
            None => None,
        };
        let store = band_store.as_ref();
        if let Some(st) = store {
            // every frequency stored and sound: no mesh (a corrupted one is moved aside here
            // with a warning, so the band runs and recomputes it)
            let stored: Vec<Option<FrequencyRecord>> = band
                .frequencies
                .iter()
                .map(|&f| st.get(f))
                .collect::<Result<_, _>>()?;
            if stored.iter().all(Option::is_some) {
                all.extend(stored.into_iter().flatten());
                let n = done_before.fetch_add(band.frequencies.len(), Ordering::Relaxed);
                progress(n + band.frequencies.len(), total);
                continue;
            }
        }
        let model = build(h)?;
        let srcs = sources(&model)?;
        let src_refs: Vec<&dyn railnoise_fem::AcousticSource> =
            srcs.iter().map(|b| b.as_ref()).collect();
        let solver = model.analysed_solver(railnoise_fem::Par::Seq)?;
        let recs = run_sweep(&band.frequencies, store, &band_progress, |f| {
            let mut s = solver.clone();
            let sol = model.solve(f, &src_refs, &mut s)?;
            let pressure = outputs
                .receivers
                .iter()
                .map(|x| model.evaluate(&sol, *x).map(|p| [p.re, p.im]))
                .collect::<Result<Vec<_>, _>>()?;
            let sound_power_w = match outputs.power_surface {
                Some((name, orientation)) => {
                    let samples =
                        crate::field::surface_samples(&model, &sol, name, orientation, None)?;
                    Some(crate::surface::sound_power(
                        &samples,
                        sol.medium.omega,
                        sol.medium.density,
                    ))
                }
                None => None,
            };
            Ok(FrequencyRecord {
                frequency_hz: f,
                pressure,
                sound_power_w,
                ndof: model.n_dofs(),
                solve_s: sol.solve_s,
            })
        })?;
        all.extend(recs);
        done_before.fetch_add(band.frequencies.len(), Ordering::Relaxed);
    }
    all.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(all)
}
