//! Surface vibration of the FE wheel and track for a contact-force spectrum: the input of the
//! rolling-noise radiation (seed §3.1: "the vibration results at the solid boundary surface
//! output by the vibration model are considered the input").
//!
//! Per band, at the band's exact centre frequency, the structure's response to a vertical
//! contact force of the band's rms amplitude F gives the nodal velocity `v = iωu` (complex rms
//! phasors, m/s) and the normal velocity `v_n` of every face of each radiating face set. The
//! surface-averaged mean-square normal velocity of a set is
//!
//! `⟨v_n²⟩ = Σ_faces |v_n|² A / Σ_faces A`,
//!
//! reported as a level in dB re 1e-9 m/s. The force spectrum is either the analytic rolling
//! model's contact force for the scenario's roughness and speed ([`analytic_force_spectrum`])
//! or any spectrum the caller gives.
//!
//! With an output folder `OUT`, every band writes `surface_velocity_<band>.vtu` (the radiating
//! surfaces with point field `velocity` and cell field `normal_velocity`, complex) and its
//! [`SurfaceBand`] into the artifact store `OUT/store` (stage `surface_velocity`, key: the
//! structure's content fingerprint [`SeedStructure::fingerprint`], the radiating face sets,
//! the band's nominal and solved frequency and the rms force) as soon as it is finished; a
//! rerun reads the finished bands back instead of recomputing them (a band whose VTU is
//! missing is recomputed), another structure or force recomputes, and a corrupted artifact
//! is reported with a warning, moved aside and recomputed. The `surface_velocity.jsonl` of
//! earlier versions is not read.

use std::path::Path;

use railnoise_core::{c64, BandSet, Quantity};
use railnoise_mesh::{CellBlock, Mesh, VtuWriter};
use railnoise_structure::{SeedStructure, StructureError};
use serde::{Deserialize, Serialize};

use crate::pipeline::{effective_roughness_bands, rolling_model, PipelineError};
use crate::store::{ArtifactStore, StageKey};
use crate::Scenario;

/// The store stage of one band's surface vibration.
pub const SURFACE_STAGE: &str = "surface_velocity";

/// Bump when a band's numbers change for the same inputs.
const SURFACE_VERSION: u32 = 1;

/// Everything one band's [`SurfaceBand`] depends on.
#[derive(Serialize)]
struct SurfaceInputs<'a> {
    /// [`SeedStructure::fingerprint`].
    structure: &'a str,
    radiating: &'a [String],
    nominal_hz: f64,
    frequency_hz: f64,
    force_rms: f64,
}

/// One radiating face set in one band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSetBand {
    /// Face set name.
    pub set: String,
    /// Total area, m².
    pub area_m2: f64,
    /// Surface-averaged mean-square normal velocity, (m/s)².
    pub mean_square_normal_velocity: f64,
    /// Its level, dB re 1e-9 m/s.
    pub level_db: f64,
}

/// The surface vibration in one band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceBand {
    /// Nominal band centre, Hz.
    pub nominal_hz: f64,
    /// Frequency solved (exact band centre), Hz.
    pub frequency_hz: f64,
    /// rms contact force, N.
    pub force_rms: f64,
    /// The radiating face sets.
    pub sets: Vec<SurfaceSetBand>,
}

/// The analytic rolling model's rms contact force per band (N) for the scenario's roughness,
/// contact filter and speed: `F² = R² ⟨1/|a_w + a_r + a_c|²⟩_band`.
pub fn analytic_force_spectrum(
    s: &Scenario,
    base_dir: &Path,
    bands: &BandSet,
) -> Result<Vec<f64>, PipelineError> {
    s.validate()?;
    let (model, _) = rolling_model(s)?;
    let rf = effective_roughness_bands(s, base_dir, s.operation.speed_m_per_s(), bands)?;
    let t = model.band_transfers(bands, &[], None)?;
    Ok(t.iter()
        .zip(rf.spectrum.energies())
        .map(|(b, r2)| (b.force * r2).sqrt())
        .collect())
}

/// The surface vibration of `structure` in each band of `bands` for the rms contact forces
/// `force_rms` (N, one per band). `out`: where the per-band VTU files and the resume table go.
/// `progress(done, total)` is called after each band.
pub fn surface_velocity_bands(
    structure: &SeedStructure,
    bands: &BandSet,
    force_rms: &[f64],
    out: Option<&Path>,
    progress: impl Fn(usize, usize),
) -> Result<Vec<SurfaceBand>, PipelineError> {
    if force_rms.len() != bands.len() {
        return Err(PipelineError::Structure(StructureError::BadIndex {
            what: "force spectrum length (one rms force per band)".into(),
            index: force_rms.len(),
            count: bands.len(),
        }));
    }
    if let Some((i, f)) = force_rms
        .iter()
        .enumerate()
        .find(|(_, f)| !f.is_finite() || **f < 0.0)
    {
        return Err(PipelineError::Core(railnoise_core::CoreError::OutOfRange {
            field: format!("force_rms[{i}]"),
            value: *f,
            allowed: "[0, ∞) N".into(),
        }));
    }
    let io = |p: &Path, source: std::io::Error| PipelineError::Io {
        file: p.display().to_string(),
        source,
    };
    let store = match out {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
            Some(ArtifactStore::open(&dir.join("store"))?)
        }
        None => None,
    };
    let fingerprint = match &store {
        Some(_) => structure.fingerprint()?,
        None => String::new(),
    };
    let surface = match out {
        Some(_) => Some(radiating_surface(structure)?),
        None => None,
    };
    let mut results = Vec::with_capacity(bands.len());
    for (i, band) in bands.iter().enumerate() {
        let f = band.centre_hz;
        let vtu = out.map(|d| d.join(format!("surface_velocity_{}.vtu", band.label())));
        let key = match &store {
            Some(_) => Some(StageKey::new(
                SURFACE_STAGE,
                SURFACE_VERSION,
                &SurfaceInputs {
                    structure: &fingerprint,
                    radiating: &structure.radiating,
                    nominal_hz: band.nominal_hz,
                    frequency_hz: f,
                    force_rms: force_rms[i],
                },
                &[],
            )?),
            None => None,
        };
        let again = match (&store, &key, vtu.as_ref().is_none_or(|p| p.exists())) {
            (Some(st), Some(k), true) => st.get::<SurfaceBand>(k)?,
            _ => None,
        };
        if let Some(b) = again {
            results.push(b);
            progress(i + 1, bands.len());
            continue;
        }
        let full = structure.harmonic_displacement(f, c64::new(force_rms[i], 0.0))?;
        let iw = c64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let mut sets = Vec::new();
        let mut vn_cells: Vec<c64> = Vec::new();
        for set in &structure.radiating {
            let faces = structure.face_normal_velocities(set, f, &full)?;
            let area: f64 = faces.iter().map(|x| x.area).sum();
            let ms = if area > 0.0 {
                faces
                    .iter()
                    .map(|x| x.normal_velocity.norm_sqr() * x.area)
                    .sum::<f64>()
                    / area
            } else {
                0.0
            };
            let r = Quantity::Velocity.reference();
            sets.push(SurfaceSetBand {
                set: set.clone(),
                area_m2: area,
                mean_square_normal_velocity: ms,
                level_db: 10.0 * (ms / (r * r)).log10(),
            });
            if vtu.is_some() {
                vn_cells.extend(faces.iter().map(|x| x.normal_velocity));
            }
        }
        if let (Some(path), Some((surface, used, n_faces))) = (&vtu, &surface) {
            let velocity: Vec<[c64; 3]> = used
                .iter()
                .map(|&n| [iw * full[3 * n], iw * full[3 * n + 1], iw * full[3 * n + 2]])
                .collect();
            let mut w = VtuWriter::new(surface);
            w.point_field("velocity", railnoise_mesh::Field::ComplexVector(&velocity))?;
            // zero-area faces have no normal velocity: then the cells do not line up
            if *n_faces == vn_cells.len() {
                w.cell_field(
                    "normal_velocity",
                    railnoise_mesh::Field::ComplexScalar(&vn_cells),
                )?;
            }
            w.write(path)?;
        }
        let row = SurfaceBand {
            nominal_hz: band.nominal_hz,
            frequency_hz: f,
            force_rms: force_rms[i],
            sets,
        };
        if let (Some(st), Some(k)) = (&store, &key) {
            st.put(k, &row)?;
        }
        results.push(row);
        progress(i + 1, bands.len());
    }
    Ok(results)
}

/// The radiating face sets as a surface mesh (one region per set) on the nodes they use, the
/// structure's node index of each of its nodes, and the number of faces written.
fn radiating_surface(
    structure: &SeedStructure,
) -> Result<(Mesh, Vec<usize>, usize), PipelineError> {
    let space = &structure.model.space;
    let mut new_index = vec![usize::MAX; space.nodes().len()];
    let mut used = Vec::new();
    let mut surface = Mesh::new();
    let mut n_faces = 0;
    for set in &structure.radiating {
        let mut blocks = Vec::new();
        for fb in space.face_set(set).map_err(StructureError::from)? {
            let ct = fb.element();
            if ct.dim() != 2 {
                continue;
            }
            let mut conn = Vec::with_capacity(fb.len() * fb.element().n_nodes());
            for k in 0..fb.len() {
                for &n in fb.nodes(k) {
                    if new_index[n] == usize::MAX {
                        new_index[n] = used.len();
                        used.push(n);
                    }
                    conn.push(new_index[n]);
                }
            }
            n_faces += fb.len();
            blocks.push(CellBlock::new(ct, conn));
        }
        surface.add_region(set, blocks)?;
    }
    surface.nodes = used.iter().map(|&n| space.nodes()[n]).collect();
    Ok((surface, used, n_faces))
}
