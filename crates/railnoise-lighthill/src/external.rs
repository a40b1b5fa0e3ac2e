//! Velocity series of an external LES (OpenFOAM time directories, a VTU/PVD series),
//! resampled onto the accumulator's structured source grid and fed to it one time step at
//! a time.

use std::time::Instant;

use rayon::prelude::*;

use railnoise_flow::Grid;
use railnoise_mesh::PointCloudLocator;
use serde::Serialize;

use crate::accumulator::LighthillAccumulator;
use crate::error::{check_range, LighthillError};

/// A time series of velocity samples at fixed positions (cell centres or mesh points), read
/// one step at a time.
pub trait VelocitySeries {
    /// The sample positions, m (in the series' own axes).
    fn positions(&self) -> &[[f64; 3]];
    /// The time of every step, s, increasing.
    fn times(&self) -> Vec<f64>;
    /// The file of step `step` (for messages).
    fn label(&self, step: usize) -> String;
    /// Read the velocities (m/s) of step `step` into `out` (one per position).
    fn read(&self, step: usize, out: &mut Vec<[f64; 3]>) -> Result<(), LighthillError>;
}

/// Check that `times` are equally spaced (each step within 1e-6 of the first, which
/// covers times written with six significant digits): the streaming DFT needs it. The
/// error names the two steps (`names`) where the spacing changes. Returns the mean step.
pub fn check_constant_step(times: &[f64], names: &[String]) -> Result<f64, LighthillError> {
    if times.len() < 2 {
        return Ok(0.0);
    }
    let n = times.len();
    let first = times[1] - times[0];
    for (i, w) in times.windows(2).enumerate() {
        let d = w[1] - w[0];
        let tol = 1e-6 * first.abs() + 1e-12 * w[1].abs();
        if d.is_nan() || d <= 0.0 || (d - first).abs() > tol {
            let name = |k: usize| names.get(k).cloned().unwrap_or_else(|| format!("{k}"));
            return Err(LighthillError::Inconsistent {
                field: "time steps".into(),
                message: format!(
                    "`{}` and `{}` are {d:e} s apart, the first two steps {first:e} s: the \
                     DFT needs equally spaced snapshots (write the LES at a fixed interval, or \
                     remove the odd directories)",
                    name(i),
                    name(i + 1)
                ),
            });
        }
    }
    // the mean step: the least rounded estimate of the written times' spacing
    Ok((times[n - 1] - times[0]) / (n - 1) as f64)
}

/// How the series' axes map onto the project's (x along the track, y lateral, z up):
/// project axis `d` is the series' axis `axes[d]`, for positions and velocity components
/// alike, and positions are then shifted by `offset`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Frame {
    /// Series axis of each project axis (a permutation of 0, 1, 2).
    pub axes: [usize; 3],
    /// Added to the permuted positions, m.
    pub offset: [f64; 3],
}

impl Default for Frame {
    fn default() -> Self {
        Frame {
            axes: [0, 1, 2],
            offset: [0.0; 3],
        }
    }
}

impl Frame {
    /// A frame from axis letters, e.g. `"yxz"`: project x is the series' y, and so on.
    pub fn from_letters(s: &str, offset: [f64; 3]) -> Result<Frame, LighthillError> {
        let mut axes = [0; 3];
        let chars: Vec<char> = s.chars().collect();
        let ok = chars.len() == 3 && {
            let mut seen = [false; 3];
            chars.iter().enumerate().all(|(d, c)| {
                let a = match c {
                    'x' => 0,
                    'y' => 1,
                    'z' => 2,
                    _ => return false,
                };
                axes[d] = a;
                !std::mem::replace(&mut seen[a], true)
            })
        };
        if !ok {
            return Err(LighthillError::Inconsistent {
                field: "axes".into(),
                message: format!(
                    "`{s}`: give a permutation of the letters x, y, z (e.g. `yxz`: the \
                     project's x is the series' y)"
                ),
            });
        }
        Ok(Frame { axes, offset })
    }

    /// A position in the project's axes.
    pub fn position(&self, p: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|d| p[self.axes[d]] + self.offset[d])
    }

    /// A vector's components in the project's axes.
    pub fn vector(&self, v: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|d| v[self.axes[d]])
    }
}

/// Nearest-sample resampling onto the cell centres of a structured grid: each grid cell
/// takes the velocity of the nearest sample (the finite-volume cell whose centre is
/// nearest, or the nearest VTU point). Built once per (series, grid) with the mesh crate's
/// [`PointCloudLocator`]; applying it is one gather per step.
///
/// Error: for a smooth field, |u(x) − u(x_s)| ≤ |∇u|·d with d the distance to the
/// nearest sample (at most half the largest sample-cell diagonal); zero where the grid's
/// centres coincide with the samples. The distances are kept ([`Self::max_distance`]).
#[derive(Debug, Clone)]
pub struct NearestResampler {
    index: Vec<u32>,
    distance: Vec<f64>,
    n_samples: usize,
}

impl NearestResampler {
    /// For every cell centre of `grid` (x fastest), the nearest of the `samples` positions
    /// mapped through `frame`. Fails if a centre is farther than `max_gap` (m) from every
    /// sample (the grid reaches outside the LES domain, or into a body).
    pub fn new(
        samples: &[[f64; 3]],
        frame: &Frame,
        grid: &Grid,
        max_gap: f64,
    ) -> Result<NearestResampler, LighthillError> {
        check_range("max_gap", max_gap, 0.0, f64::MAX)?;
        if samples.is_empty() {
            return Err(LighthillError::Inconsistent {
                field: "velocity series".into(),
                message: "no sample positions".into(),
            });
        }
        if samples.len() > u32::MAX as usize {
            return Err(LighthillError::OutOfRange {
                field: "sample positions".into(),
                value: samples.len() as f64,
                allowed: format!("at most {}", u32::MAX),
            });
        }
        let pts: Vec<[f64; 3]> = samples.iter().map(|p| frame.position(*p)).collect();
        let loc = PointCloudLocator::new(&pts).map_err(LighthillError::from)?;
        let (nx, ny) = (grid.nx, grid.ny);
        let found: Vec<(u32, f64)> = (0..grid.cells())
            .into_par_iter()
            .map(|q| {
                let (i, j, k) = (q % nx, (q / nx) % ny, q / (nx * ny));
                let x = grid.cell_centre(i + 1, j + 1, k + 1);
                loc.nearest(x)
                    .map_or((0, f64::INFINITY), |(s, d)| (s as u32, d))
            })
            .collect();
        if let Some((q, d)) = found
            .iter()
            .enumerate()
            .map(|(q, f)| (q, f.1))
            .find(|(_, d)| d.is_nan() || *d > max_gap)
        {
            let (i, j, k) = (q % nx, (q / nx) % ny, q / (nx * ny));
            return Err(LighthillError::Inconsistent {
                field: "max_gap".into(),
                message: format!(
                    "source-grid cell ({i}, {j}, {k}) at {:?} m is {d:e} m from the nearest LES \
                     sample, above max_gap = {max_gap:e} m (the source grid reaches outside \
                     the LES domain or into a body; shrink it or raise max_gap)",
                    grid.cell_centre(i + 1, j + 1, k + 1)
                ),
            });
        }
        let (index, distance) = found.into_iter().unzip();
        Ok(NearestResampler {
            index,
            distance,
            n_samples: samples.len(),
        })
    }

    /// Largest distance from a grid centre to its sample, m.
    pub fn max_distance(&self) -> f64 {
        self.distance.iter().copied().fold(0.0, f64::max)
    }

    /// The sample index of each grid cell.
    pub fn indices(&self) -> &[u32] {
        &self.index
    }

    /// Resample one step's velocities (in the series' axes) onto the grid (project axes).
    pub fn apply(
        &self,
        frame: &Frame,
        samples: &[[f64; 3]],
        out: &mut [[f64; 3]],
    ) -> Result<(), LighthillError> {
        if samples.len() != self.n_samples || out.len() != self.index.len() {
            return Err(LighthillError::Inconsistent {
                field: "velocity series".into(),
                message: format!(
                    "{} velocities for {} samples, {} grid cells for {}",
                    samples.len(),
                    self.n_samples,
                    out.len(),
                    self.index.len()
                ),
            });
        }
        out.par_iter_mut()
            .zip(self.index.par_iter())
            .for_each(|(o, &s)| *o = frame.vector(samples[s as usize]));
        Ok(())
    }
}

/// What feeding a series cost.
#[derive(Debug, Clone, Default, Serialize)]
pub struct FeedReport {
    /// Steps read.
    pub steps: usize,
    /// Samples (cells or points) per step.
    pub samples: usize,
    /// Source-grid cells.
    pub grid_cells: usize,
    /// The series' time step, s.
    pub dt: f64,
    /// Largest distance from a grid centre to its sample, m.
    pub max_resample_distance: f64,
    /// Seconds reading and parsing the files, all steps.
    pub read_s: f64,
    /// Seconds building the resampler (locator and queries).
    pub locate_s: f64,
    /// Seconds applying the resampler, all steps.
    pub resample_s: f64,
    /// Seconds in the accumulator, all steps.
    pub accumulate_s: f64,
}

/// Read every step of `series` from `first_step` on (until the accumulator's blocks are
/// full), resample it onto `grid` (the accumulator's LES grid) and record it. Times are
/// re-based to t₀ + m·Δt with the series' mean step Δt (already checked constant), so the
/// six-digit rounding of OpenFOAM's directory names does not reach the DFT.
pub fn feed(
    series: &dyn VelocitySeries,
    frame: &Frame,
    grid: &Grid,
    max_gap: f64,
    first_step: usize,
    density: f64,
    acc: &mut LighthillAccumulator,
) -> Result<FeedReport, LighthillError> {
    let times = series.times();
    let names: Vec<String> = (0..times.len()).map(|s| series.label(s)).collect();
    let dt = check_constant_step(&times, &names)?;
    let n = times.len();
    if first_step >= n {
        return Err(LighthillError::OutOfRange {
            field: "first step".into(),
            value: first_step as f64,
            allowed: format!("0..{n} (the series has {n} steps)"),
        });
    }
    let plan = acc.plan();
    if n > 1 && ((dt - plan.sample_dt).abs() > 1e-6 * plan.sample_dt) {
        return Err(LighthillError::Inconsistent {
            field: "welch.sample_dt".into(),
            message: format!(
                "the plan samples every {:e} s, the series' steps are {dt:e} s apart",
                plan.sample_dt
            ),
        });
    }
    let wanted = plan.samples_for(plan.max_blocks);
    let t0 = Instant::now();
    let res = NearestResampler::new(series.positions(), frame, grid, max_gap)?;
    let locate_s = t0.elapsed().as_secs_f64();
    let mut rep = FeedReport {
        samples: series.positions().len(),
        grid_cells: grid.cells(),
        dt,
        max_resample_distance: res.max_distance(),
        locate_s,
        ..Default::default()
    };
    let mut raw = Vec::with_capacity(series.positions().len());
    let mut u = vec![[0.0; 3]; grid.cells()];
    for (m, step) in (first_step..n).enumerate() {
        if acc.samples() >= wanted {
            break;
        }
        let t1 = Instant::now();
        series.read(step, &mut raw)?;
        let t2 = Instant::now();
        res.apply(frame, &raw, &mut u)?;
        let t3 = Instant::now();
        acc.record(times[first_step] + m as f64 * dt, &u, density)?;
        rep.read_s += (t2 - t1).as_secs_f64();
        rep.resample_s += (t3 - t2).as_secs_f64();
        rep.accumulate_s += t3.elapsed().as_secs_f64();
        rep.steps += 1;
    }
    Ok(rep)
}
