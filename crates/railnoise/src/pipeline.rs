//! The pipeline: the stages of a scenario run in order, each written to disk as it finishes.
//!
//! [`run_rolling`] runs the analytic (screening) rolling path of
//! `railnoise-rolling`: roughness → contact filter → frequency bands → receptances → force →
//! vibration → sound power → sound pressure at the receivers → ISO 3095 pass-by, beside the
//! CNOSSOS-EU emission mode. A-weighting comes from `railnoise-post`.

use std::path::{Path, PathBuf};

use railnoise_core::fmt::escape_markdown;
use railnoise_core::{BandSet, CoreError, Quantity, Spectrum};
use railnoise_post::{PostError, Weighting};
use railnoise_rolling::contact::correlated_filter_band_db;
use railnoise_rolling::radiation::passby_geometry;
use railnoise_rolling::roughness::{energy_sum, to_frequency_bands};
use railnoise_rolling::{
    cnossos, hertz, BandTransfer, BeamTheory, ContinuousTrack, DiscreteTrack, Elastic,
    HertzContact, HertzInput, LoadPosition, ModalWheel, PassBy, RailBeam, RollingError,
    RollingModel, SourceGeometry, Support, TableRoughness, TrackModel,
};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::scenario::{ContactFilterChoice, ContactModel, TrackModelChoice};
use crate::{Scenario, ScenarioError};

/// Errors of a pipeline run.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The rolling-noise model failed.
    #[error(transparent)]
    Rolling(#[from] RollingError),
    /// Post-processing failed.
    #[error(transparent)]
    Post(#[from] PostError),
    /// The FE structure failed.
    #[error(transparent)]
    Structure(#[from] railnoise_structure::StructureError),
    /// The core vocabulary rejected a value.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The FE chain (acoustic domain, transfer, per-band solve) failed.
    #[error(transparent)]
    FeChain(Box<crate::fe_chain::FeChainError>),
    /// The artifact store failed (I/O, lock held by another run).
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
    /// Writing a result failed.
    #[error("{file}: cannot write")]
    Io {
        /// The file.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A plot could not be drawn (the plotting library's message).
    #[error("{file}: {message}")]
    Plot {
        /// The file.
        file: String,
        /// The plotting library's message.
        message: String,
    },
    /// A mesh operation failed (the radiating surface's mesh).
    #[error("mesh")]
    Mesh(#[from] railnoise_mesh::MeshError),
}

/// A spectrum with its A-weighted overall level, for the JSON tables.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LabelledSpectrum {
    /// What it is.
    pub name: String,
    /// Levels per band, dB.
    pub levels_db: Vec<f64>,
    /// Unweighted overall level, dB.
    pub overall_db: f64,
    /// A-weighted overall level, dB(A) (sound quantities only).
    pub overall_dba: Option<f64>,
}

/// The sound pressure at one receiver.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReceiverResult {
    /// Receiver set.
    pub set: String,
    /// Receiver name.
    pub name: String,
    /// Distance from the centre line, m.
    pub y: f64,
    /// Height above the rail top, m.
    pub z: f64,
    /// Rail, wheel, slab and total, dB re 20 µPa per band.
    pub rail: LabelledSpectrum,
    /// Wheel.
    pub wheel: LabelledSpectrum,
    /// Slab.
    pub slab: LabelledSpectrum,
    /// Total.
    pub total: LabelledSpectrum,
}

/// The CNOSSOS-EU comparison at the scenario's speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CnossosComparison {
    /// CNOSSOS total effective roughness L_R,TOT, dB re 1 µm.
    pub roughness: LabelledSpectrum,
    /// CNOSSOS track sound power per axle, dB re 1 pW.
    pub track: LabelledSpectrum,
    /// CNOSSOS wheel sound power per axle.
    pub wheel: LabelledSpectrum,
    /// Analytic track (rail + slab, both rails) per axle, on the same roughness L_R,TOT.
    pub analytic_track: LabelledSpectrum,
    /// Analytic wheels (both) per axle, on the same roughness.
    pub analytic_wheel: LabelledSpectrum,
    /// Pass-by L_pAeq,Tp from the CNOSSOS emission, dB(A).
    pub passby_dba: f64,
    /// Pass-by from the analytic path on the same roughness L_R,TOT, dB(A).
    pub analytic_passby_dba: f64,
}

/// Everything a rolling run produces.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RollingResults {
    /// Scenario title.
    pub title: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Band nominal centres, Hz.
    pub bands_hz: Vec<f64>,
    /// Hertz contact of the static load.
    pub hertz: HertzContact,
    /// Contact receptance used, m/N.
    pub contact_receptance: f64,
    /// Effective roughness (combined, contact-filtered) on the bands, dB re 1 µm.
    pub roughness: LabelledSpectrum,
    /// Bands where the roughness table's end value was held.
    pub roughness_held_bands_hz: Vec<f64>,
    /// The effective roughness by each of the three wavelength → frequency rules.
    pub roughness_by_rule: Vec<LabelledSpectrum>,
    /// Per wavelength band: wavelength (m), rail, wheel, combined, contact filter, effective
    /// roughness (dB re 1 µm).
    pub roughness_wavelength_rows: Vec<[f64; 6]>,
    /// Per-band transfers per unit roughness.
    pub transfers: Vec<BandTransfer>,
    /// Force (dB re 1 N), and wheel, rail and slab velocities (dB re 1e-9 m/s).
    pub response: Vec<LabelledSpectrum>,
    /// Sound power of one contact: rail, wheel, slab, total (dB re 1 pW).
    pub sound_power: Vec<LabelledSpectrum>,
    /// Sound power per unit roughness L_H (dB re 1 pW for 0 dB re 1 µm): rail, wheel, slab.
    pub transfer_db: Vec<LabelledSpectrum>,
    /// Sound pressure at the receivers.
    pub receivers: Vec<ReceiverResult>,
    /// ISO 3095 pass-by L_pAeq,Tp per band: rail, wheel, slab, total (dB re 20 µPa).
    pub passby: Vec<LabelledSpectrum>,
    /// The overall pass-by L_pAeq,Tp, dB(A).
    pub passby_dba: f64,
    /// The CNOSSOS-EU comparison (1/3 octaves within 50 Hz–10 kHz only).
    pub cnossos: Option<CnossosComparison>,
    /// Directivity on each receiver arc.
    pub directivity: Vec<Directivity>,
}

/// Overall A-weighted SPL on one receiver arc, per component, in angle order.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Directivity {
    /// Receiver set.
    pub set: String,
    /// Angles from the horizontal field side (+y) towards up (+z), degrees.
    pub angles_deg: Vec<f64>,
    /// Rail, dB(A).
    pub rail_dba: Vec<f64>,
    /// Wheel, dB(A).
    pub wheel_dba: Vec<f64>,
    /// Slab, dB(A).
    pub slab_dba: Vec<f64>,
    /// Total, dB(A).
    pub total_dba: Vec<f64>,
}

fn io_err(path: &Path, source: std::io::Error) -> PipelineError {
    PipelineError::Io {
        file: path.display().to_string(),
        source,
    }
}

/// Resolve a roughness name: built-in CNOSSOS table, a `[[rolling.roughness_tables]]` entry,
/// or a CSV file (relative to `base_dir`).
pub fn resolve_roughness(
    s: &Scenario,
    name: &str,
    rail: bool,
    base_dir: &Path,
) -> Result<TableRoughness, PipelineError> {
    let builtin = if rail {
        TableRoughness::cnossos_rail(name)
    } else {
        TableRoughness::cnossos_wheel(name)
    };
    if let Ok(t) = builtin {
        return Ok(t);
    }
    if let Some(t) = s.rolling.roughness_tables.iter().find(|t| t.name == name) {
        let pairs: Vec<(f64, f64)> = t
            .wavelengths_m
            .iter()
            .copied()
            .zip(t.levels_db.iter().copied())
            .collect();
        return Ok(TableRoughness::from_pairs(
            name,
            &format!("rolling.roughness_tables `{name}`"),
            &pairs,
        )?);
    }
    let path = base_dir.join(name);
    Ok(TableRoughness::from_csv_file(&path)?)
}

/// The rail beam of the scenario.
pub fn rail_beam(s: &Scenario) -> RailBeam {
    let m = &s.rail.material;
    RailBeam {
        youngs_modulus: m.youngs_modulus,
        shear_modulus: m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio)),
        density: m.density,
        area: s.rail.area,
        second_moment: s.rail.second_moment,
        shear_coefficient: s.rail.shear_coefficient,
        loss_factor: m.loss_factor,
        mass_per_length: s.rail.mass_per_length,
    }
}

/// The two-layer support of one rail, per support: the fastener, the slab mass under one
/// fastener (half the slab width) and the CA-mortar layer as its foundation (the base plate is
/// taken as rigid, as the seed fixes the slab bottom).
pub fn support_per_fastener(s: &Scenario) -> Support {
    let d = s.fastener.spacing;
    let slab = &s.slab_track.slab;
    let mortar = &s.slab_track.mortar;
    let mass = slab.material.density * slab.thickness * 0.5 * slab.width * d;
    let k_mortar = mortar.material.youngs_modulus * 0.5 * mortar.width * d / mortar.thickness;
    Support {
        pad: Elastic {
            stiffness: s.fastener.stiffness,
            damping: s.fastener.damping,
            loss_factor: 0.0,
        },
        lower: Some((
            mass,
            Elastic {
                stiffness: k_mortar,
                damping: 0.0,
                loss_factor: mortar.material.loss_factor,
            },
        )),
    }
}

fn per_metre(sup: &Support, d: f64) -> Support {
    let e = |x: Elastic| Elastic {
        stiffness: x.stiffness / d,
        damping: x.damping / d,
        loss_factor: x.loss_factor,
    };
    Support {
        pad: e(sup.pad),
        lower: sup.lower.map(|(m, f)| (m / d, e(f))),
    }
}

/// The Hertz contact of the scenario's static wheel load.
pub fn hertz_contact(s: &Scenario) -> Result<HertzContact, PipelineError> {
    let c = s.rolling.wheel_transverse_curvature;
    Ok(hertz(&HertzInput {
        load: s.wheel.static_load,
        wheel_radius: 0.5 * s.wheel.diameter,
        wheel_transverse_radius: if c == 0.0 { f64::INFINITY } else { 1.0 / c },
        rail_transverse_radius: s.rolling.rail_head_radius,
        wheel_youngs_modulus: s.wheel.material.youngs_modulus,
        wheel_poisson_ratio: s.wheel.material.poisson_ratio,
        rail_youngs_modulus: s.rail.material.youngs_modulus,
        rail_poisson_ratio: s.rail.material.poisson_ratio,
    })?)
}

/// The analytic rolling model of a scenario.
pub fn rolling_model(s: &Scenario) -> Result<(RollingModel, HertzContact), PipelineError> {
    let r = &s.rolling;
    let rail = rail_beam(s);
    let d = s.fastener.spacing;
    let sup = support_per_fastener(s);
    let track =
        match r.track_model {
            TrackModelChoice::EulerBernoulliContinuous => TrackModel::Continuous(
                ContinuousTrack::new(rail, per_metre(&sup, d), BeamTheory::EulerBernoulli)?,
            ),
            TrackModelChoice::TimoshenkoContinuous => TrackModel::Continuous(ContinuousTrack::new(
                rail,
                per_metre(&sup, d),
                BeamTheory::Timoshenko,
            )?),
            TrackModelChoice::TimoshenkoDiscrete => TrackModel::Discrete(DiscreteTrack::new(
                rail,
                sup,
                d,
                r.discrete_supports as usize,
                LoadPosition::MidSpan,
            )?),
        };
    let wheel = ModalWheel::new(
        s.wheel.unsprung_mass,
        0.5 * s.wheel.diameter,
        r.wheel_tread_width,
        r.wheel_hub_radius,
        r.resolved_wheel_modes()?,
    )?;
    let h = hertz_contact(s)?;
    let contact_receptance = match s.contact.model {
        ContactModel::Hertz => h.receptance(),
        ContactModel::Fixed => s.contact.receptance,
    };
    Ok((
        RollingModel {
            track,
            wheel,
            contact_receptance,
            rail_radius: r.rail_radiating_radius,
            slab_width: 0.5 * s.slab_track.slab.width,
            support_spacing: d,
            air: s.air,
            geometry: SourceGeometry {
                rail_y: r.rail_lateral_position,
                rail_z: r.rail_radiating_height,
                wheel_z: 0.5 * s.wheel.diameter,
                slab_z: r.slab_surface_height,
            },
            frequencies_per_band: r.frequencies_per_band as usize,
            coupling_frequencies_per_band: railnoise_rolling::model::FINE_FREQUENCIES_PER_BAND,
        },
        h,
    ))
}

/// The contact filter in dB for wavelength band w.
pub(crate) fn contact_filter(
    s: &Scenario,
    h: &HertzContact,
) -> Result<Box<dyn Fn(i32) -> f64>, PipelineError> {
    let a = h.semi_axis_x;
    Ok(match &s.rolling.contact_filter {
        ContactFilterChoice::Analytic => Box::new(move |w| correlated_filter_band_db(w, a)),
        ContactFilterChoice::None => Box::new(|_| 0.0),
        ContactFilterChoice::Cnossos(name) => {
            let t = TableRoughness::cnossos_contact_filter(name.as_str())?;
            Box::new(move |w| t.level_held(w).0)
        }
    })
}

/// The scenario's effective roughness on frequency bands at `speed_m_per_s`: rail and wheel
/// roughness summed by energy, the contact filter applied, f = v/λ by the scenario's rule.
pub fn effective_roughness_bands(
    s: &Scenario,
    base_dir: &Path,
    speed_m_per_s: f64,
    bands: &BandSet,
) -> Result<railnoise_rolling::roughness::FrequencyRoughness, PipelineError> {
    let rail_r = resolve_roughness(s, &s.roughness.rail, true, base_dir)?;
    let wheel_r = resolve_roughness(s, &s.roughness.wheel, false, base_dir)?;
    let filter = contact_filter(s, &hertz_contact(s)?)?;
    let effective = energy_sum("combined", &rail_r, &wheel_r).with_offsets("effective", &filter);
    Ok(to_frequency_bands(
        &effective,
        speed_m_per_s,
        bands,
        s.rolling.band_conversion,
    )?)
}

pub(crate) fn labelled(
    name: &str,
    s: &Spectrum,
    sound: bool,
) -> Result<LabelledSpectrum, PipelineError> {
    let overall_dba = if sound {
        Some(railnoise_post::overall_db(s, Weighting::A)?)
    } else {
        None
    };
    Ok(LabelledSpectrum {
        name: name.into(),
        levels_db: s.levels_db.clone(),
        overall_db: s.overall_db(),
        overall_dba,
    })
}

pub(crate) fn spectrum_from(
    bands: &BandSet,
    q: Quantity,
    energies: impl Iterator<Item = f64>,
) -> Result<Spectrum, PipelineError> {
    let e: Vec<f64> = energies.collect();
    Ok(Spectrum::from_energies(bands.clone(), q, &e)?)
}

/// Writes files into the output folder as stages finish.
pub struct Writer {
    dir: Option<PathBuf>,
    /// Files written, in order.
    pub files: Vec<PathBuf>,
}

impl Writer {
    /// A writer into `dir` (created), or one that writes nothing.
    pub fn new(dir: Option<&Path>) -> Result<Writer, PipelineError> {
        if let Some(d) = dir {
            std::fs::create_dir_all(d).map_err(|e| io_err(d, e))?;
        }
        Ok(Writer {
            dir: dir.map(Path::to_path_buf),
            files: vec![],
        })
    }
    /// Write `contents` to `name` in the folder.
    pub fn write(&mut self, name: &str, contents: &str) -> Result<(), PipelineError> {
        if let Some(d) = &self.dir {
            let path = d.join(name);
            std::fs::write(&path, contents).map_err(|e| io_err(&path, e))?;
            tracing::info!("wrote {}", path.display());
            self.files.push(path);
        }
        Ok(())
    }
    /// The output folder.
    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }
}

fn csv_table(headers: &[String], rows: &[Vec<String>]) -> String {
    let mut s = headers.join(",");
    s.push('\n');
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    s
}

fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        String::new()
    }
}

fn band_csv(bands: &BandSet, columns: &[&LabelledSpectrum]) -> String {
    let mut headers = vec!["band_hz".to_string()];
    headers.extend(columns.iter().map(|c| c.name.clone()));
    let rows: Vec<Vec<String>> = bands
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let mut r = vec![b.label()];
            r.extend(columns.iter().map(|c| f(c.levels_db[i])));
            r
        })
        .collect();
    let mut s = csv_table(&headers, &rows);
    let mut overall = vec!["overall".to_string()];
    overall.extend(columns.iter().map(|c| f(c.overall_db)));
    s.push_str(&overall.join(","));
    s.push('\n');
    if columns.iter().any(|c| c.overall_dba.is_some()) {
        let mut a = vec!["overall_dBA".to_string()];
        a.extend(
            columns
                .iter()
                .map(|c| c.overall_dba.map(f).unwrap_or_default()),
        );
        s.push_str(&a.join(","));
        s.push('\n');
    }
    s
}

fn json(value: &impl Serialize) -> String {
    serde_json::to_string_pretty(value).expect("results serialise to JSON")
}

/// Run the analytic rolling path of `s` without a store (every stage computed) and write its
/// tables into `writer`. `base_dir` resolves relative roughness CSV paths.
pub fn run_rolling(
    s: &Scenario,
    base_dir: &Path,
    writer: &mut Writer,
) -> Result<RollingResults, PipelineError> {
    let (results, _) = crate::stages::run_stages(s, base_dir, None)?;
    write_tables(&results, &s.bands.band_set()?, writer)?;
    Ok(results)
}

/// Write the CSV tables of a run on `bands` (formatting only: every number comes from `r`).
pub fn write_tables(
    r: &RollingResults,
    bands: &BandSet,
    writer: &mut Writer,
) -> Result<(), PipelineError> {
    let strings = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<String>>();
    {
        let rows: Vec<Vec<String>> = r
            .roughness_wavelength_rows
            .iter()
            .map(|row| {
                let mut v = vec![format!("{:.6}", row[0])];
                v.extend(row[1..].iter().map(|&x| f(x)));
                v
            })
            .collect();
        let headers = strings(&[
            "wavelength_m",
            "rail_db",
            "wheel_db",
            "combined_db",
            "contact_filter_db",
            "effective_db",
        ]);
        writer.write("roughness.csv", &csv_table(&headers, &rows))?;
    }
    {
        let mut cols = vec![&r.roughness];
        cols.extend(r.roughness_by_rule.iter());
        writer.write("excitation.csv", &band_csv(bands, &cols))?;
    }
    {
        let headers = strings(&[
            "band_hz",
            "wheel_receptance_m_per_n",
            "rail_receptance_m_per_n",
            "contact_receptance_m_per_n",
            "decay_rate_db_per_m",
            "force_per_roughness_n_per_m",
            "rail_power_transfer_db",
            "wheel_power_transfer_db",
            "slab_power_transfer_db",
        ]);
        let rows: Vec<Vec<String>> = r
            .transfers
            .iter()
            .zip(bands.iter())
            .map(|(t, b)| {
                vec![
                    b.label(),
                    format!("{:.4e}", t.wheel_receptance),
                    format!("{:.4e}", t.rail_receptance),
                    format!("{:.4e}", t.contact_receptance),
                    f(t.decay_rate),
                    format!("{:.4e}", t.force.sqrt()),
                    f(10.0 * t.rail_power.log10()),
                    f(10.0 * t.wheel_power.log10()),
                    f(10.0 * t.slab_power.log10()),
                ]
            })
            .collect();
        writer.write("transfer.csv", &csv_table(&headers, &rows))?;
    }
    writer.write(
        "response.csv",
        &band_csv(bands, &r.response.iter().collect::<Vec<_>>()),
    )?;
    {
        let mut cols: Vec<&LabelledSpectrum> = r.sound_power.iter().collect();
        cols.extend(r.transfer_db.iter());
        writer.write("sound_power.csv", &band_csv(bands, &cols))?;
    }
    {
        let mut headers = strings(&["set", "receiver", "y_m", "z_m", "component"]);
        headers.extend(bands.iter().map(|b| format!("{}_hz", b.label())));
        headers.push("overall_db".into());
        headers.push("overall_dBA".into());
        let mut rows = vec![];
        for x in &r.receivers {
            for c in [&x.rail, &x.wheel, &x.slab, &x.total] {
                let mut row = vec![
                    x.set.clone(),
                    x.name.clone(),
                    f(x.y),
                    f(x.z),
                    c.name.clone(),
                ];
                row.extend(c.levels_db.iter().map(|&v| f(v)));
                row.push(f(c.overall_db));
                row.push(c.overall_dba.map(f).unwrap_or_default());
                rows.push(row);
            }
        }
        writer.write("receivers.csv", &csv_table(&headers, &rows))?;
    }
    writer.write(
        "passby.csv",
        &band_csv(bands, &r.passby.iter().collect::<Vec<_>>()),
    )?;
    if let Some(c) = &r.cnossos {
        let cols = [
            &c.roughness,
            &c.track,
            &c.wheel,
            &c.analytic_track,
            &c.analytic_wheel,
        ];
        writer.write("cnossos.csv", &band_csv(bands, &cols))?;
    }
    Ok(())
}

/// The CNOSSOS-EU emission at the scenario's speed and the analytic path on the same total
/// effective roughness L_R,TOT (so only the transfer functions differ). `None` when the bands
/// are not 1/3 octaves within 50 Hz–10 kHz.
pub fn cnossos_comparison(
    s: &Scenario,
    base_dir: &Path,
    bands: &BandSet,
    transfers: &[BandTransfer],
    pb: &PassBy,
) -> Result<Option<CnossosComparison>, PipelineError> {
    let in_table = bands.fraction() == railnoise_core::BandFraction::Third
        && bands.lower_hz() > 44.0
        && bands.upper_hz() < 11300.0;
    if !in_table {
        return Ok(None);
    }
    let rail_r = resolve_roughness(s, &s.roughness.rail, true, base_dir)?;
    let wheel_r = resolve_roughness(s, &s.roughness.wheel, false, base_dir)?;
    let a3 = TableRoughness::cnossos_contact_filter(s.rolling.cnossos_contact_filter.as_str())?;
    let e = cnossos::emission(
        &rail_r,
        &wheel_r,
        &a3,
        s.operation.speed_m_per_s(),
        bands,
        s.rolling.band_conversion,
        s.rolling.cnossos_track.as_str(),
        s.rolling.cnossos_wheel.as_str(),
        1.0,
    )?;
    let ms = e.roughness.energies();
    // Analytic per axle: two contacts.
    let an_track = spectrum_from(
        bands,
        Quantity::SoundPower,
        transfers
            .iter()
            .zip(&ms)
            .map(|(t, m)| 2.0 * (t.rail_power + t.slab_power) * m),
    )?;
    let an_wheel = spectrum_from(
        bands,
        Quantity::SoundPower,
        transfers
            .iter()
            .zip(&ms)
            .map(|(t, m)| 2.0 * t.wheel_power * m),
    )?;
    // CNOSSOS pass-by: the per-axle power on a line at the centre line, 0.05 m above the rail
    // head (source A of the 2021 text), same spreading as the analytic path, no directivity.
    let rho_c = s.air.impedance();
    let density = pb.axles as f64 / pb.length;
    let d = (pb.distance.powi(2) + (pb.height - 0.05).powi(2)).sqrt();
    let g = rho_c * density * passby_geometry(pb.length, d);
    let total = e.total.energies();
    let cn_p = spectrum_from(bands, Quantity::SoundPressure, total.iter().map(|w| g * w))?;
    let an_p = spectrum_from(
        bands,
        Quantity::SoundPressure,
        transfers
            .iter()
            .zip(&ms)
            .map(|(t, m)| t.passby.map_or(0.0, |p| p[0] + p[1] + p[2]) * m),
    )?;
    Ok(Some(CnossosComparison {
        roughness: labelled("cnossos_total_effective_roughness_db", &e.roughness, false)?,
        track: labelled("cnossos_track_per_axle_db", &e.track, true)?,
        wheel: labelled("cnossos_wheel_per_axle_db", &e.wheel, true)?,
        analytic_track: labelled("analytic_track_per_axle_db", &an_track, true)?,
        analytic_wheel: labelled("analytic_wheel_per_axle_db", &an_wheel, true)?,
        passby_dba: railnoise_post::overall_db(&cn_p, Weighting::A)?,
        analytic_passby_dba: railnoise_post::overall_db(&an_p, Weighting::A)?,
    }))
}

/// The TSI NOISE pass-by limit for EMUs at speed v: 95 dB(A) at 250 km/h, 7.5 m, 1.2 m,
/// with the speed normalisation 50 lg(v/250) (for v > 250 km/h; the limit at v is
/// 95 + 50 lg(v/250)).
pub fn tsi_limit_dba(speed_kmh: f64) -> f64 {
    95.0 + 50.0 * (speed_kmh.max(250.0) / 250.0).log10()
}

/// The headline figures of a run, written as `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenario title.
    pub title: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Sound power of one wheel–rail contact, dB(A) re 1 pW: rail, wheel, slab, total.
    pub sound_power_dba: [f64; 4],
    /// Component shares of the A-weighted sound power, %: rail, wheel, slab.
    pub sound_power_share_percent: [f64; 3],
    /// ISO 3095 pass-by L_pAeq,Tp, dB(A).
    pub passby_laeq_tp_dba: f64,
    /// TSI NOISE limit at this speed, dB(A).
    pub tsi_limit_dba: f64,
    /// CNOSSOS-EU pass-by on the same geometry, dB(A).
    pub cnossos_passby_dba: Option<f64>,
    /// Analytic pass-by on the CNOSSOS total effective roughness, dB(A).
    pub analytic_passby_on_cnossos_roughness_dba: Option<f64>,
    /// Overall A-weighted SPL per receiver (set/name), dB(A).
    pub receivers_dba: Vec<(String, f64)>,
    /// Contact semi-axes (x, y), m, and receptance used, m/N.
    pub contact: (f64, f64, f64),
    /// Wall-clock time of the computation, s.
    pub elapsed_s: f64,
    /// Files written.
    pub files: Vec<String>,
}

/// Build the summary of a run.
pub fn summary(r: &RollingResults, elapsed_s: f64, files: &[PathBuf]) -> Summary {
    let dba = |i: usize| r.sound_power[i].overall_dba.unwrap_or(f64::NAN);
    let e: Vec<f64> = (0..3).map(|i| 10f64.powf(dba(i) / 10.0)).collect();
    let tot: f64 = e.iter().sum();
    Summary {
        title: r.title.clone(),
        speed_kmh: r.speed_kmh,
        sound_power_dba: [dba(0), dba(1), dba(2), dba(3)],
        sound_power_share_percent: [100.0 * e[0] / tot, 100.0 * e[1] / tot, 100.0 * e[2] / tot],
        passby_laeq_tp_dba: r.passby_dba,
        tsi_limit_dba: tsi_limit_dba(r.speed_kmh),
        cnossos_passby_dba: r.cnossos.as_ref().map(|c| c.passby_dba),
        analytic_passby_on_cnossos_roughness_dba: r.cnossos.as_ref().map(|c| c.analytic_passby_dba),
        receivers_dba: r
            .receivers
            .iter()
            .map(|x| {
                (
                    format!("{}/{}", x.set, x.name),
                    x.total.overall_dba.unwrap_or(f64::NAN),
                )
            })
            .collect(),
        contact: (
            r.hertz.semi_axis_x,
            r.hertz.semi_axis_y,
            r.contact_receptance,
        ),
        elapsed_s,
        files: files
            .iter()
            .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect(),
    }
}

/// One SVG of labelled spectra into `dir/name`, recorded in the writer's file list.
fn spectra_plot(
    writer: &mut Writer,
    dir: &Path,
    name: &str,
    title: &str,
    y_label: &str,
    bands_hz: &[f64],
    spectra: &[LabelledSpectrum],
) -> Result<(), PipelineError> {
    let curves: Vec<crate::plots::Curve<'_>> = spectra
        .iter()
        .map(|s| crate::plots::Curve {
            name: &s.name,
            levels: &s.levels_db,
        })
        .collect();
    let p = dir.join(name);
    crate::plots::spectra_svg(&p, title, y_label, bands_hz, &curves).map_err(|m| {
        PipelineError::Plot {
            file: p.display().to_string(),
            message: m,
        }
    })?;
    writer.files.push(p);
    Ok(())
}

/// Write the JSON tables, the SVG plots and `report.md` after [`run_rolling`].
pub fn write_reports(
    r: &RollingResults,
    writer: &mut Writer,
    elapsed_s: f64,
) -> Result<(), PipelineError> {
    writer.write("results.json", &json(r))?;
    if let Some(dir) = writer.dir().map(Path::to_path_buf) {
        spectra_plot(
            writer,
            &dir,
            "spectra.svg",
            "Sound power of one wheel–rail contact",
            "L_W, dB re 1 pW",
            &r.bands_hz,
            &r.sound_power,
        )?;
        spectra_plot(
            writer,
            &dir,
            "passby.svg",
            "ISO 3095 pass-by L_pAeq,Tp at 7.5 m, 1.2 m",
            "L_p, dB re 20 µPa",
            &r.bands_hz,
            &r.passby,
        )?;
        // Shares per band of the sound power.
        let e: Vec<Vec<f64>> = r.sound_power[..3]
            .iter()
            .map(|s| s.levels_db.iter().map(|l| 10f64.powf(l / 10.0)).collect())
            .collect();
        let n = r.bands_hz.len();
        let shares: Vec<Vec<f64>> = (0..3)
            .map(|c| {
                (0..n)
                    .map(|i| 100.0 * e[c][i] / (e[0][i] + e[1][i] + e[2][i]))
                    .collect()
            })
            .collect();
        let labels: Vec<String> = r
            .bands_hz
            .iter()
            .map(|f| crate::plots::hz_label(*f))
            .collect();
        let p = dir.join("components.svg");
        crate::plots::shares_svg(
            &p,
            "Component split of the sound power",
            &labels,
            &["rail", "wheel", "slab"],
            &shares,
        )
        .map_err(|m| PipelineError::Plot {
            file: p.display().to_string(),
            message: m,
        })?;
        writer.files.push(p);
        for (i, d) in r.directivity.iter().enumerate() {
            let name = directivity_file(i);
            let p = dir.join(&name);
            // The order of the spectra plots, so each component keeps its colour.
            let curves = [
                ("rail", &d.rail_dba),
                ("wheel", &d.wheel_dba),
                ("slab", &d.slab_dba),
                ("total", &d.total_dba),
            ];
            let curves: Vec<crate::plots::PolarCurve<'_>> = curves
                .iter()
                .map(|(n, l)| crate::plots::PolarCurve {
                    name: n,
                    angles_deg: &d.angles_deg,
                    levels: l,
                })
                .collect();
            crate::plots::polar_svg(
                &p,
                &format!("Directivity on arc `{}`, overall dB(A)", d.set),
                &curves,
            )
            .map_err(|m| PipelineError::Plot {
                file: p.display().to_string(),
                message: m,
            })?;
            writer.files.push(p);
        }
    }
    let mut names = writer.files.clone();
    names.push(PathBuf::from("summary.json"));
    names.push(PathBuf::from("report.md"));
    let sm = summary(r, elapsed_s, &names);
    writer.write("summary.json", &json(&sm))?;
    writer.write("report.md", &report_md(r, &sm))?;
    Ok(())
}

fn directivity_file(i: usize) -> String {
    if i == 0 {
        "directivity.svg".into()
    } else {
        format!("directivity_{i}.svg")
    }
}

/// Text from the scenario in a Markdown table cell: no HTML, no cell breaks.
fn report_md(r: &RollingResults, sm: &Summary) -> String {
    use std::fmt::Write as _;
    let mut m = String::new();
    let _ = writeln!(m, "# railnoise run: {}\n", escape_markdown(&r.title));
    let _ = writeln!(
        m,
        "Analytic (TWINS-style) rolling-noise path of `railnoise-rolling` at {} km/h; \
         computed in {:.3} s. The FE chain is not yet part of `railnoise run`.\n",
        r.speed_kmh, sm.elapsed_s
    );
    let _ = writeln!(m, "## Headline figures\n");
    let _ = writeln!(m, "| quantity | value |\n|---|---|");
    let _ = writeln!(
        m,
        "| ISO 3095 pass-by L_pAeq,Tp (7.5 m, 1.2 m), rolling noise only | {:.1} dB(A) |",
        sm.passby_laeq_tp_dba
    );
    let _ = writeln!(
        m,
        "| TSI NOISE limit for EMUs at this speed (95 dB(A) + 50 lg(v/250)) | {:.1} dB(A) |",
        sm.tsi_limit_dba
    );
    if let (Some(c), Some(a)) = (
        sm.cnossos_passby_dba,
        sm.analytic_passby_on_cnossos_roughness_dba,
    ) {
        let _ = writeln!(
            m,
            "| CNOSSOS-EU emission mode, same pass-by geometry | {c:.1} dB(A) |"
        );
        let _ = writeln!(
            m,
            "| analytic path on the CNOSSOS total effective roughness | {a:.1} dB(A) |"
        );
    }
    let names = ["rail", "wheel", "slab", "total"];
    for (i, n) in names.iter().enumerate() {
        let share = if i < 3 {
            format!(" ({:.1} %)", sm.sound_power_share_percent[i])
        } else {
            String::new()
        };
        let _ = writeln!(
            m,
            "| sound power of one contact, {n} | {:.1} dB(A){share} |",
            sm.sound_power_dba[i]
        );
    }
    let _ = writeln!(
        m,
        "| Hertz contact semi-axes (x, y) | {:.2} mm, {:.2} mm |\n| contact receptance used | {:.3e} m/N |\n",
        sm.contact.0 * 1e3,
        sm.contact.1 * 1e3,
        sm.contact.2
    );
    if !r.roughness_held_bands_hz.is_empty() {
        let _ = writeln!(
            m,
            "Bands {:?} Hz needed roughness wavelengths beyond the tables; their end values were held.\n",
            r.roughness_held_bands_hz
        );
    }
    let _ = writeln!(m, "## Plots\n");
    let _ = writeln!(
        m,
        "![Sound power of one contact per component](spectra.svg)\n\n\
         ![ISO 3095 pass-by per component](passby.svg)\n\n\
         ![Component split of the sound power per band](components.svg)\n"
    );
    for (i, d) in r.directivity.iter().enumerate() {
        let _ = writeln!(
            m,
            "![Directivity on arc {}]({})\n",
            escape_markdown(&d.set),
            directivity_file(i)
        );
    }
    let _ = writeln!(m, "## Receivers (overall, dB(A))\n");
    let _ = writeln!(m, "| set | receiver | y, m | z, m | rail | wheel | slab | total |\n|---|---|---|---|---|---|---|---|");
    for x in &r.receivers {
        let a = |s: &LabelledSpectrum| s.overall_dba.unwrap_or(f64::NAN);
        let _ = writeln!(
            m,
            "| {} | {} | {:.2} | {:.3} | {:.1} | {:.1} | {:.1} | {:.1} |",
            escape_markdown(&x.set),
            escape_markdown(&x.name),
            x.y,
            x.z,
            a(&x.rail),
            a(&x.wheel),
            a(&x.slab),
            a(&x.total)
        );
    }
    for d in &r.directivity {
        let _ = writeln!(
            m,
            "\n## Directivity on arc `{}` (overall, dB(A))\n",
            escape_markdown(&d.set)
        );
        let _ = writeln!(
            m,
            "| angle | rail | wheel | slab | total |\n|---|---|---|---|---|"
        );
        for (i, a) in d.angles_deg.iter().enumerate() {
            let at = |v: &[f64]| v.get(i).copied().unwrap_or(f64::NAN);
            let _ = writeln!(
                m,
                "| {a:.0}° | {:.1} | {:.1} | {:.1} | {:.1} |",
                at(&d.rail_dba),
                at(&d.wheel_dba),
                at(&d.slab_dba),
                at(&d.total_dba)
            );
        }
    }
    let _ = writeln!(m, "\n## Files\n");
    let _ = writeln!(m, "| file | contents |\n|---|---|");
    for (f, what) in [
        ("roughness.csv", "rail, wheel, combined roughness, contact filter and effective roughness per wavelength band (dB re 1 µm)"),
        ("excitation.csv", "effective roughness per frequency band, with the three wavelength→frequency rules"),
        ("transfer.csv", "receptances, decay rate, force per unit roughness, sound power per unit roughness"),
        ("response.csv", "contact force (dB re 1 N), wheel, rail and slab velocity (dB re 1e-9 m/s)"),
        ("sound_power.csv", "sound power of one contact per component (dB re 1 pW) and per unit roughness L_H"),
        ("receivers.csv", "SPL per receiver, component and band, with overall dB and dB(A)"),
        ("passby.csv", "ISO 3095 pass-by L_pAeq,Tp per component and band"),
        ("cnossos.csv", "CNOSSOS-EU per-axle sound power beside the analytic path on the same roughness"),
        ("results.json", "every table above as JSON"),
        ("summary.json", "the headline figures"),
        ("spectra.svg", "sound power spectra per component"),
        ("passby.svg", "pass-by spectra per component"),
        ("components.svg", "component split of the sound power per band"),
        ("directivity.svg", "overall dB(A) per component on the receiver arc (polar)"),
        ("store/", "the stages' artifacts, keyed by their inputs (a rerun reads them back)"),
    ] {
        let _ = writeln!(m, "| `{f}` | {what} |");
    }
    let _ = writeln!(
        m,
        "\n## Model\n\nRoughness (CNOSSOS-EU tables or user spectra) → contact filter → f = v/λ → \
         p = R/(a_w + a_r + a_c) with analytic track and wheel receptances → rail, wheel and slab \
         vibration → TWINS-style radiation efficiencies → hemispherical spreading to the receivers and \
         the ISO 3095 pass-by. See the crate documentation of `railnoise-rolling` for the equations \
         and its \"Current limitations\" (vertical dynamics only, illustrative wheel modes, analytic \
         radiation efficiencies, no directivity or ground effect)."
    );
    m
}
