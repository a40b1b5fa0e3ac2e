//! The whole chain for a 2-D external LES: series → nearest resampling onto a structured
//! source grid → accumulator → mapping → the 2-D acoustic slab ([`disk_slab`], y–z plane,
//! cylindrical infinite elements) → Welch spectra at receivers, per bin and per band.

use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Instant;

use railnoise_core::{Air, BandSet};
use railnoise_flow::Grid;
use railnoise_helmholtz::infinite::Envelope;
use serde::Serialize;

use crate::accumulator::LighthillAccumulator;
use crate::domain::{disk_slab, graded_points, AcousticDomain};
use crate::error::{check_range, LighthillError};
use crate::external::{feed, FeedReport, Frame, VelocitySeries};
use crate::mapping::SourceMapping;
use crate::region::SourceRegion;
use crate::verify::mean_square;
use crate::welch::WelchPlan;

/// Settings of [`slab_spectra`]. Lengths in m, in the project's axes (after the frame):
/// the flow lies in the y–z plane, x is the slab's thickness.
#[derive(Debug, Clone, Serialize)]
pub struct SlabOptions {
    /// How the series' axes map onto the project's.
    pub frame: Frame,
    /// Source box: lower corner (x, y, z).
    pub box_min: [f64; 3],
    /// Source box: upper corner.
    pub box_max: [f64; 3],
    /// Source-grid spacing in y and z (one cell across x).
    pub spacing: f64,
    /// Tapered fraction of the box at each end of y and z.
    pub taper: f64,
    /// Largest allowed distance from a source-grid centre to its LES sample.
    pub max_gap: f64,
    /// Samples per Welch block.
    pub block_len: usize,
    /// Welch overlap, in [0, 0.75].
    pub overlap: f64,
    /// Welch blocks.
    pub blocks: usize,
    /// First step of the series used (skip the start-up).
    pub first_step: usize,
    /// Bands for the band levels (`None`: every bin below the Nyquist bin, no bands).
    pub bands: Option<BandSet>,
    /// Air (density for T_ij = ρ₀u_iu_j, speed of sound for the acoustics).
    pub air: Air,
    /// Acoustic cells (Q2) across the source box's smaller side.
    pub cells_across: f64,
    /// Radial order of the infinite elements.
    pub ie_order: usize,
    /// Receiver radii from the box centre.
    pub radii: Vec<f64>,
    /// Receiver angles in the y–z plane from +y towards +z, degrees.
    pub angles_deg: Vec<f64>,
}

/// One receiver.
#[derive(Debug, Clone, Serialize)]
pub struct Receiver {
    /// Position (x, y, z), m.
    pub position: [f64; 3],
    /// Radius from the box centre, m.
    pub radius: f64,
    /// Angle from +y towards +z, degrees.
    pub angle_deg: f64,
}

/// Result of [`slab_spectra`].
#[derive(Debug, Clone, Serialize)]
pub struct SlabReport {
    /// The receivers.
    pub receivers: Vec<Receiver>,
    /// Bin frequencies, Hz.
    pub bin_hz: Vec<f64>,
    /// Bin spacing, Hz.
    pub resolution_hz: f64,
    /// Welch mean square per bin and receiver, Pa² (`[bin][receiver]`).
    pub bin_mean_square: Vec<Vec<f64>>,
    /// Centres of the bands that hold at least one bin, Hz (empty without bands).
    pub band_hz: Vec<f64>,
    /// Band mean square per band and receiver, Pa² (sum of the band's bins).
    pub band_mean_square: Vec<Vec<f64>>,
    /// The bin whose receiver-averaged mean square is largest, Hz.
    pub peak_hz: f64,
    /// Welch blocks used.
    pub blocks: usize,
    /// Acoustic DOFs.
    pub ndof: usize,
    /// Source-grid cells.
    pub source_cells: usize,
    /// Reading, resampling and accumulating.
    pub feed: FeedReport,
    /// Seconds building the acoustic model and the mapping.
    pub setup_s: f64,
    /// Seconds factorising and solving (one factorisation per bin).
    pub solve_s: f64,
}

/// Run the chain. One LU per bin (at the bin's frequency), every Welch block a right-hand
/// side.
pub fn slab_spectra(
    series: &dyn VelocitySeries,
    o: &SlabOptions,
) -> Result<SlabReport, LighthillError> {
    check_range("spacing", o.spacing, 1e-6, 1e6)?;
    // fewer cells leave the disk's square-to-circle blend with inverted corner cells
    check_range("cells_across", o.cells_across, 4.0, 64.0)?;
    check_range("ie_order", o.ie_order as f64, 1.0, 12.0)?;
    let (lo, hi) = (o.box_min, o.box_max);
    for d in 0..3 {
        if hi[d].is_nan() || lo[d].is_nan() || hi[d] <= lo[d] {
            return Err(LighthillError::Inconsistent {
                field: "source box".into(),
                message: format!("axis {d}: max {} must exceed min {}", hi[d], lo[d]),
            });
        }
    }
    let ny = ((hi[1] - lo[1]) / o.spacing).round().max(1.0) as usize;
    let nz = ((hi[2] - lo[2]) / o.spacing).round().max(1.0) as usize;
    let grid = Grid::uniform(
        [1, ny, nz],
        lo,
        [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]],
    )?;
    let region = SourceRegion::from_box(&grid, lo, hi, o.taper)?;
    let times = series.times();
    let names: Vec<String> = (0..times.len()).map(|s| series.label(s)).collect();
    let dt = crate::external::check_constant_step(&times, &names)?;
    if times.len() < 2 {
        return Err(LighthillError::OutOfRange {
            field: "time steps".into(),
            value: times.len() as f64,
            allowed: "at least 2".into(),
        });
    }
    let plan = match &o.bands {
        Some(b) => WelchPlan::for_bands(b, f64::INFINITY, o.block_len, o.overlap, dt, o.blocks)?,
        None => {
            let bins = (1..o.block_len.div_ceil(2)).collect();
            WelchPlan::new(o.block_len, o.overlap, dt, bins, o.blocks)?
        }
    };
    let have = times.len().saturating_sub(o.first_step);
    if have < plan.samples_for(o.blocks) {
        return Err(LighthillError::Inconsistent {
            field: "welch.blocks".into(),
            message: format!(
                "{} blocks of {} samples ({} overlap) need {} steps, the series has {have} \
                 from step {}",
                o.blocks,
                o.block_len,
                o.overlap,
                plan.samples_for(o.blocks),
                o.first_step
            ),
        });
    }
    let t0 = Instant::now();
    // the acoustic slab around the box, centred on it
    let (cy, cz) = (0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]));
    let half = [0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])];
    let radius = 1.1 * (half[0] * half[0] + half[1] * half[1]).sqrt();
    let h0 = half[0].min(half[1]) * 2.0 / o.cells_across;
    let pts = graded_points(radius, radius, h0, 1.2, h0, true);
    let thickness = hi[0] - lo[0];
    let mut mesh = disk_slab(radius, &pts, thickness)?;
    mesh.map_nodes(|p| [p[0] + lo[0], p[1] + cy, p[2] + cz]);
    let mut dom =
        AcousticDomain::new(&mesh, o.air, Envelope::cylinder_along_x(cy, cz), o.ie_order)?;
    let mapping = Arc::new(SourceMapping::new(
        dom.model().space(),
        region.clone(),
        None,
    )?);
    let setup_s = t0.elapsed().as_secs_f64();
    let source_cells = region.len();
    let mut acc = LighthillAccumulator::new(plan, region, 0, 4 << 30)?;
    let fr = feed(
        series,
        &o.frame,
        &grid,
        o.max_gap,
        o.first_step,
        o.air.density,
        &mut acc,
    )?;
    let mut receivers = vec![];
    for &r in &o.radii {
        check_range("radius", r, radius, 1e9)?;
        for &a in &o.angles_deg {
            let th = a.to_radians();
            receivers.push(Receiver {
                position: [0.5 * (lo[0] + hi[0]), cy + r * th.cos(), cz + r * th.sin()],
                radius: r,
                angle_deg: a,
            });
        }
    }
    let xs: Vec<[f64; 3]> = receivers.iter().map(|r| r.position).collect();
    let t1 = Instant::now();
    let plan = acc.plan().clone();
    let blocks = acc.blocks();
    let mut per_block = vec![vec![vec![]; plan.bins.len()]; blocks.len()];
    for (b, &k) in plan.bins.iter().enumerate() {
        let f = plan.frequency(k);
        dom.factorise(f)?;
        for (i, blk) in blocks.iter().enumerate() {
            let src = mapping.source(&blk.spectra[b])?;
            let sol = dom.solve(2.0 * PI * f, &src)?;
            per_block[i][b] = dom.evaluate(&sol, &xs)?;
        }
    }
    let solve_s = t1.elapsed().as_secs_f64();
    let bin_mean_square: Vec<Vec<f64>> = (0..plan.bins.len())
        .map(|b| {
            let one: Vec<Vec<Vec<_>>> = per_block.iter().map(|blk| vec![blk[b].clone()]).collect();
            mean_square(&one)
        })
        .collect();
    let bin_hz: Vec<f64> = plan.bins.iter().map(|&k| plan.frequency(k)).collect();
    let mut band_hz = vec![];
    let mut band_mean_square = vec![];
    if let Some(bands) = &o.bands {
        for (i, band) in bands.iter().enumerate() {
            let mut ms = vec![0.0; xs.len()];
            let mut any = false;
            for (b, f) in bin_hz.iter().enumerate() {
                if bands.position_of(*f) == Some(i) {
                    any = true;
                    for (m, v) in ms.iter_mut().zip(&bin_mean_square[b]) {
                        *m += v;
                    }
                }
            }
            // a band narrower than the bin spacing may hold no bin: no level, not zero
            if !any {
                continue;
            }
            band_hz.push(band.centre_hz);
            band_mean_square.push(ms);
        }
    }
    let peak = bin_mean_square
        .iter()
        .map(|v| v.iter().sum::<f64>())
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
        .0;
    Ok(SlabReport {
        receivers,
        peak_hz: bin_hz.get(peak).copied().unwrap_or(f64::NAN),
        resolution_hz: plan.resolution_hz(),
        bin_hz,
        bin_mean_square,
        band_hz,
        band_mean_square,
        blocks: blocks.len(),
        ndof: dom.model().n_dofs(),
        source_cells,
        feed: fr,
        setup_s,
        solve_s,
    })
}

/// An in-memory series (our own LES's snapshots, or a test's).
#[derive(Debug, Clone, Default)]
pub struct MemorySeries {
    /// Sample positions.
    pub positions: Vec<[f64; 3]>,
    /// Times.
    pub times: Vec<f64>,
    /// Velocities per step.
    pub steps: Vec<Vec<[f64; 3]>>,
}

impl VelocitySeries for MemorySeries {
    fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }
    fn times(&self) -> Vec<f64> {
        self.times.clone()
    }
    fn label(&self, step: usize) -> String {
        format!("step {step}")
    }
    fn read(&self, step: usize, out: &mut Vec<[f64; 3]>) -> Result<(), LighthillError> {
        let v = self
            .steps
            .get(step)
            .ok_or_else(|| LighthillError::OutOfRange {
                field: "time step".into(),
                value: step as f64,
                allowed: format!("0..{}", self.steps.len()),
            })?;
        out.clear();
        out.extend_from_slice(v);
        Ok(())
    }
}
