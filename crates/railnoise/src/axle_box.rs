//! Axle-box vibration: the seed's validation case (§2.3: CR400BF at 225 km/h; 152.7 dB measured,
//! 149.8 dB simulated, main peak at 40 Hz).
//!
//! The combined roughness R (dB re 1 µm per frequency band, contact filter included, f = v/λ)
//! drives the wheel–rail force `p = R/(a_w + a_r + a_c)` (seed eq. 1). The axle box moves with
//! the axle, so its acceleration per unit roughness is
//!
//! `A_ax(f) = −ω² H_ax(f) / (a_w + a_r + a_c)`,
//!
//! with H_ax the wheel's transfer receptance from the contact to the axle (m/N). Per band the
//! mean square is `⟨|A_ax|²⟩_band · R²_band`, with ⟨·⟩ the mean over frequencies spaced
//! uniformly in ln f inside the band; the level is dB re 1e-6 m/s² and the overall level is
//! the energy sum over the bands (20 Hz–5 kHz by default: the seed does not say which range its
//! "total vibration level" covers).
//!
//! Two models:
//! * [`AxleBoxModel::Analytic`]: the analytic path of `railnoise-rolling` (the scenario's track
//!   model and modal wheel). The axle is the rigid unsprung mass M, so H_ax = −1/(Mω²) and
//!   A_ax = p/M: the band mean square is the rolling model's band force over M².
//! * [`AxleBoxModel::FiniteElement`]: the FE wheel (bore tied to the axle node carrying the
//!   unsprung mass) and the FE CHN60 track on the CRTS II slab of `railnoise-structure`;
//!   a_w, H_ax and a_r are their harmonic responses to a unit contact force.
//!
//! **Roughness.** Below ~200 Hz at 225 km/h the force is driven by 0.3–3 m wavelengths, where
//! the acoustic roughness tables (ISO 3095 limit, CNOSSOS-EU) stop or hold a flat 17 dB: a
//! smooth rail. By default ([`AxleBoxOptions::irregularity`]) the German low-disturbance
//! track spectrum ([`railnoise_rolling::irregularity`]) is added to the rail and wheel
//! roughness by energy on the wavelength bands 5 m … 0.316 m, before the contact filter.
//! *Assumed:* the CRTS III slab line of the seed's measurement is at least as good as the
//! German low-disturbance track (the spectrum is a literature class, not a measurement of that
//! line; the Chinese ballastless-track spectrum of TB/T 3352 lies ~5 dB below it at λ ≥ 2 m);
//! the irregularity is the same quantity as the acoustic roughness (the vertical profile
//! seen by the contact), fully correlated across the contact patch. `None` is the
//! acoustic-roughness-only sensitivity case.
//!
//! The main peak below 100 Hz is the P2 resonance: the unsprung mass bouncing on the track
//! (and contact) stiffness, `f ≈ (1/2π)√(k_track/M)`.

use std::path::Path;

use railnoise_core::{BandSet, Quantity, Spectrum};
use railnoise_structure::{SeedStructure, SweepStore};
use serde::Serialize;

use railnoise_rolling::irregularity::with_irregularity;
use railnoise_rolling::roughness::{energy_sum, to_frequency_bands, FrequencyRoughness};
use railnoise_rolling::TrackIrregularity;

use crate::pipeline::{
    contact_filter, effective_roughness_bands, hertz_contact, resolve_roughness, rolling_model,
    PipelineError,
};
use crate::structures::{seed_track, seed_wheel, TrackFoundation};
use crate::Scenario;

/// The seed's measured axle-box vibration level at 225 km/h, dB re 1e-6 m/s².
pub const SEED_MEASURED_DB: f64 = 152.7;
/// The seed's simulated axle-box vibration level at 225 km/h, dB re 1e-6 m/s².
pub const SEED_SIMULATED_DB: f64 = 149.8;
/// The seed's main peak of the axle-box vibration spectrum, Hz.
pub const SEED_PEAK_HZ: f64 = 40.0;

/// Which receptances drive the axle box.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum AxleBoxModel {
    /// The analytic track of the scenario and the rigid unsprung mass.
    Analytic,
    /// The FE wheel and FE slab track of `railnoise-structure`.
    FiniteElement {
        /// Wheel element size in the profile, m (`None`: the default 40 mm).
        wheel_h: Option<f64>,
        /// Rail element size along x, m (`None`: the default 0.1 m).
        rail_h: Option<f64>,
        /// Frequencies per band at which the FE responses are evaluated.
        per_band: usize,
    },
}

/// Options of an axle-box run.
#[derive(Debug, Clone, PartialEq)]
pub struct AxleBoxOptions {
    /// Train speed, km/h (the seed's validation case: 225).
    pub speed_kmh: f64,
    /// Lowest band's nominal centre, Hz.
    pub from_hz: f64,
    /// Highest band's nominal centre, Hz.
    pub to_hz: f64,
    /// The receptance model.
    pub model: AxleBoxModel,
    /// Long-wave track irregularity added to the acoustic roughness (default: the German
    /// low-disturbance spectrum; `None`: acoustic roughness only, the sensitivity case).
    pub irregularity: Option<TrackIrregularity>,
    /// FE only: keep each finished frequency of the wheel and track sweeps in the artifact
    /// store `store/` here (stage `structure_sweep`), and resume from it.
    pub store_dir: Option<std::path::PathBuf>,
}

impl Default for AxleBoxOptions {
    fn default() -> Self {
        AxleBoxOptions {
            speed_kmh: 225.0,
            from_hz: 20.0,
            to_hz: 5000.0,
            model: AxleBoxModel::Analytic,
            irregularity: Some(TrackIrregularity::GermanLowDisturbance),
            store_dir: None,
        }
    }
}

/// One band of the axle-box spectrum.
#[derive(Debug, Clone, Serialize)]
pub struct AxleBoxBand {
    /// Nominal band centre, Hz.
    pub nominal_hz: f64,
    /// Effective roughness (contact filter included), dB re 1 µm.
    pub roughness_db: f64,
    /// True when the band needed wavelengths beyond the roughness table (its end level held).
    pub roughness_held: bool,
    /// Wheel–rail force, dB re 1 N.
    pub force_db: f64,
    /// Axle-box acceleration, dB re 1e-6 m/s².
    pub acceleration_db: f64,
}

/// The axle-box vibration spectrum.
#[derive(Debug, Clone, Serialize)]
pub struct AxleBoxResult {
    /// "analytic" or "fe".
    pub model: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// The long-wave irregularity added to the roughness ("none" for acoustic roughness only).
    pub irregularity: String,
    /// The bands.
    pub bands: Vec<AxleBoxBand>,
    /// Energy sum over the bands, dB re 1e-6 m/s².
    pub overall_db: f64,
    /// Energy sum over the bands from 100 Hz (nominal) up, dB re 1e-6 m/s² (the part the
    /// long-wave irregularity barely touches).
    pub overall_from_100hz_db: f64,
    /// Nominal centre of the loudest band, Hz.
    pub peak_hz: f64,
    /// Nominal centre of the loudest band below 200 Hz (the P2 resonance), Hz.
    pub low_frequency_peak_hz: f64,
    /// Reduced DOFs of the FE wheel and track (0 for the analytic model).
    pub dofs: [usize; 2],
}

/// Frequencies spaced uniformly in ln f inside each band: the midpoints of `n` equal
/// sub-intervals of [ln f_lower, ln f_upper].
pub fn in_band_frequencies(bands: &BandSet, n: usize) -> Vec<f64> {
    let n = n.max(1);
    bands
        .iter()
        .flat_map(|b| {
            let (l, u) = (b.lower_hz.ln(), b.upper_hz.ln());
            (0..n).map(move |i| (l + (i as f64 + 0.5) * (u - l) / n as f64).exp())
        })
        .collect()
}

/// The axle-box vibration of scenario `s` (its roughness, contact and structures) at
/// `opts.speed_kmh`. `progress(done, total)` reports FE frequencies as they finish.
pub fn axle_box_vibration(
    s: &Scenario,
    base_dir: &Path,
    opts: &AxleBoxOptions,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<AxleBoxResult, PipelineError> {
    s.validate()?;
    railnoise_core::check_range("speed_kmh", opts.speed_kmh, 1.0, 600.0)?;
    let bands = BandSet::thirds(opts.from_hz, opts.to_hz)?;
    let v = opts.speed_kmh / 3.6;
    let (model, _) = rolling_model(s)?;
    let rf = roughness_bands(s, base_dir, v, &bands, opts.irregularity)?;
    let ms_r: Vec<f64> = rf.spectrum.energies();

    // Per band: mean-square force and axle acceleration per unit mean-square roughness.
    let (force, accel, dofs, name): (Vec<f64>, Vec<f64>, [usize; 2], &str) = match opts.model {
        AxleBoxModel::Analytic => {
            let t = model.band_transfers(&bands, &[], None)?;
            let m = s.wheel.unsprung_mass;
            let f: Vec<f64> = t.iter().map(|b| b.force).collect();
            let a = f.iter().map(|p| p / (m * m)).collect();
            (f, a, [0, 0], "analytic")
        }
        AxleBoxModel::FiniteElement {
            wheel_h,
            rail_h,
            per_band,
        } => {
            let per_band = per_band.clamp(1, 64);
            let freqs = in_band_frequencies(&bands, per_band);
            let total = 2 * freqs.len();
            let done = std::sync::atomic::AtomicUsize::new(0);
            let tick = || {
                let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(k, total);
            };
            let store =
                |name: &str, st: &SeedStructure| -> Result<Option<SweepStore>, PipelineError> {
                    let Some(dir) = &opts.store_dir else {
                        return Ok(None);
                    };
                    let key = format!(
                        "axle-box {name}: {} DOFs, wheel h {wheel_h:?}, rail h {rail_h:?}",
                        st.n_dofs()
                    );
                    Ok(Some(SweepStore::open(&dir.join("store"), &key)?))
                };
            let wheel = seed_wheel(s, wheel_h)?;
            let axle = axle_dof(&wheel)?;
            let ws = store("wheel", &wheel)?;
            let w = wheel.transfer(&freqs, &[wheel.contact_dof, axle], ws.as_ref(), tick)?;
            let wheel_dofs = wheel.n_dofs();
            drop(wheel); // before the larger track model is built
            let track = seed_track(s, rail_h, TrackFoundation::Slab)?;
            let ts = store("track", &track)?;
            let r = track.transfer(&freqs, &[track.contact_dof], ts.as_ref(), tick)?;
            let a_c = model.contact_receptance;
            let mut f = vec![0.0; bands.len()];
            let mut a = vec![0.0; bands.len()];
            for (i, fr) in freqs.iter().enumerate() {
                let omega = 2.0 * std::f64::consts::PI * fr;
                let p = railnoise_rolling::contact_force(w[i][0], r[i][0], a_c);
                let acc = w[i][1] * p * (omega * omega);
                f[i / per_band] += p.norm_sqr() / per_band as f64;
                a[i / per_band] += acc.norm_sqr() / per_band as f64;
            }
            let dofs = [wheel_dofs, track.n_dofs()];
            (f, a, dofs, "fe")
        }
    };

    let to_db = |x: f64, q: Quantity| 10.0 * (x / (q.reference() * q.reference())).log10();
    let rows: Vec<AxleBoxBand> = bands
        .iter()
        .enumerate()
        .map(|(i, b)| AxleBoxBand {
            nominal_hz: b.nominal_hz,
            roughness_db: rf.spectrum.levels_db[i],
            roughness_held: rf.held_bands.contains(&i),
            force_db: to_db(force[i] * ms_r[i], Quantity::Force),
            acceleration_db: to_db(accel[i] * ms_r[i], Quantity::Acceleration),
        })
        .collect();
    let energies: Vec<f64> = (0..bands.len()).map(|i| accel[i] * ms_r[i]).collect();
    let spectrum = Spectrum::from_energies(bands.clone(), Quantity::Acceleration, &energies)?;
    let peak = |upto: f64| {
        rows.iter()
            .filter(|r| r.nominal_hz <= upto)
            .max_by(|a, b| a.acceleration_db.total_cmp(&b.acceleration_db))
            .map_or(f64::NAN, |r| r.nominal_hz)
    };
    let from_100: f64 = energies
        .iter()
        .zip(bands.iter())
        .filter(|(_, b)| b.nominal_hz >= 100.0)
        .map(|(e, _)| e)
        .sum();
    let to_db_a = |e: f64| {
        let r = Quantity::Acceleration.reference();
        10.0 * (e / (r * r)).log10()
    };
    Ok(AxleBoxResult {
        model: name.into(),
        speed_kmh: opts.speed_kmh,
        irregularity: opts.irregularity.map_or("none", |t| t.name()).into(),
        overall_db: spectrum.overall_db(),
        overall_from_100hz_db: if from_100 > 0.0 {
            to_db_a(from_100)
        } else {
            f64::NAN
        },
        peak_hz: peak(f64::INFINITY),
        low_frequency_peak_hz: peak(200.0),
        bands: rows,
        dofs,
    })
}

/// The scenario's effective roughness on `bands` at `v` (m/s), with the long-wave
/// irregularity `irregularity` added on the wavelength bands before the contact filter.
fn roughness_bands(
    s: &Scenario,
    base_dir: &Path,
    v: f64,
    bands: &BandSet,
    irregularity: Option<TrackIrregularity>,
) -> Result<FrequencyRoughness, PipelineError> {
    let Some(irregularity) = irregularity else {
        return effective_roughness_bands(s, base_dir, v, bands);
    };
    let rail = resolve_roughness(s, &s.roughness.rail, true, base_dir)?;
    let wheel = resolve_roughness(s, &s.roughness.wheel, false, base_dir)?;
    let filter = contact_filter(s, &hertz_contact(s)?)?;
    let acoustic = energy_sum("combined", &rail, &wheel);
    let total = with_irregularity(
        &format!("combined + {}", irregularity.name()),
        &acoustic,
        &irregularity.table(),
    )
    .with_offsets("effective", &filter);
    Ok(to_frequency_bands(
        &total,
        v,
        bands,
        s.rolling.band_conversion,
    )?)
}

fn axle_dof(wheel: &SeedStructure) -> Result<usize, PipelineError> {
    wheel.axle_dof.ok_or_else(|| {
        PipelineError::Structure(railnoise_structure::StructureError::MissingName {
            what: "axle DOF of the wheel model".into(),
            name: "axle".into(),
            available: String::new(),
        })
    })
}
