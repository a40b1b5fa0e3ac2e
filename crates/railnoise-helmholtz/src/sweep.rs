//! Frequency sweeps that lose nothing on interrupt.
//!
//! Each finished frequency is appended to a JSON-lines file (one
//! [`FrequencyRecord`] per line, flushed at once). A rerun with the same file
//! reads it back, skips the frequencies already there and computes only the
//! rest. Frequencies run in parallel with rayon; the solver inside each is
//! expected to be sequential (faer `Par::Seq`), since the parallelism is here.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::HelmholtzError;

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

/// A JSON-lines results file: read on open, appended to as frequencies finish.
pub struct ResultsFile {
    path: PathBuf,
    done: Vec<FrequencyRecord>,
    file: Mutex<File>,
}

impl ResultsFile {
    /// Open (or create) `path`, reading the records already in it. A
    /// truncated last line (an interrupted write) is dropped; a malformed line
    /// elsewhere is an error naming the file and line.
    pub fn open(path: &Path) -> Result<Self, HelmholtzError> {
        let io = |source: std::io::Error| HelmholtzError::Io {
            path: path.display().to_string(),
            source,
        };
        let mut done = Vec::new();
        if path.exists() {
            let lines: Vec<String> = BufReader::new(File::open(path).map_err(io)?)
                .lines()
                .collect::<Result<_, _>>()
                .map_err(io)?;
            let last = lines.len();
            for (i, line) in lines.iter().enumerate() {
                if line.trim().is_empty() {
                    continue;
                }
                match serde_json::from_str::<FrequencyRecord>(line) {
                    Ok(r) => done.push(r),
                    Err(_) if i + 1 == last => {
                        tracing::warn!("{}: dropping a truncated last line", path.display())
                    }
                    Err(e) => {
                        return Err(HelmholtzError::Parse {
                            path: path.display().to_string(),
                            message: format!("line {}: {e}", i + 1),
                        })
                    }
                }
            }
            // Rewrite without the truncated tail so appends start on a clean line.
            let mut f = File::create(path).map_err(io)?;
            for r in &done {
                writeln!(f, "{}", serde_json::to_string(r).map_err(|e| io(e.into()))?)
                    .map_err(io)?;
            }
        }
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io)?;
        Ok(ResultsFile {
            path: path.to_path_buf(),
            done,
            file: Mutex::new(file),
        })
    }

    /// Records read at open.
    pub fn records(&self) -> &[FrequencyRecord] {
        &self.done
    }

    /// Is `f` (to 1e-9 relative) already in the file?
    pub fn has(&self, f: f64) -> bool {
        self.done
            .iter()
            .any(|r| (r.frequency_hz - f).abs() <= 1e-9 * f.abs().max(1.0))
    }

    /// Append one record and flush.
    pub fn append(&self, r: &FrequencyRecord) -> Result<(), HelmholtzError> {
        let io = |source: std::io::Error| HelmholtzError::Io {
            path: self.path.display().to_string(),
            source,
        };
        let line = serde_json::to_string(r).map_err(|e| io(e.into()))?;
        let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        writeln!(f, "{line}").map_err(io)?;
        f.flush().map_err(io)
    }
}

/// Run `solve` at every frequency not yet in `store` (in parallel), appending
/// each result as it finishes; `progress(done, total)` is called after each.
/// Returns all records, old and new, sorted by frequency. The first error
/// stops the sweep (results finished so far stay in the file).
pub fn run_sweep<F>(
    frequencies: &[f64],
    store: Option<&ResultsFile>,
    progress: &(dyn Fn(usize, usize) + Sync),
    solve: F,
) -> Result<Vec<FrequencyRecord>, HelmholtzError>
where
    F: Fn(f64) -> Result<FrequencyRecord, HelmholtzError> + Sync,
{
    let todo: Vec<f64> = frequencies
        .iter()
        .copied()
        .filter(|&f| store.is_none_or(|s| !s.has(f)))
        .collect();
    let total = frequencies.len();
    let done = AtomicUsize::new(total - todo.len());
    progress(done.load(Ordering::Relaxed), total);
    let new: Vec<FrequencyRecord> = todo
        .par_iter()
        .map(|&f| {
            let r = solve(f)?;
            if let Some(s) = store {
                s.append(&r)?;
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(r)
        })
        .collect::<Result<_, HelmholtzError>>()?;
    let mut all: Vec<FrequencyRecord> = store
        .map(|s| s.records().to_vec())
        .unwrap_or_default()
        .into_iter()
        .filter(|r| {
            frequencies
                .iter()
                .any(|&f| (r.frequency_hz - f).abs() <= 1e-9 * f.abs().max(1.0))
        })
        .chain(new)
        .collect();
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
/// sequential inside), each written to `store` as it finishes. Bands whose
/// frequencies are all in `store` are not even meshed. `progress(done, total)`
/// counts frequencies over all bands.
pub fn sweep_bands<B, S>(
    bands: &[BandPlan],
    elements_per_wavelength: f64,
    speed_of_sound: f64,
    build: B,
    sources: S,
    outputs: &SweepOutputs<'_>,
    store: Option<&ResultsFile>,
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
        if band
            .frequencies
            .iter()
            .all(|&f| store.is_some_and(|s| s.has(f)))
        {
            all.extend(run_sweep(&band.frequencies, store, &band_progress, |f| {
                Err(HelmholtzError::Solve {
                    frequency_hz: f,
                    message: "unreachable".into(),
                })
            })?);
            done_before.fetch_add(band.frequencies.len(), Ordering::Relaxed);
            continue;
        }
        let h = speed_of_sound / (band.upper_hz * elements_per_wavelength);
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
