//! The [`FlowObserver`] that turns LES snapshots into Welch-block spectra of T_ij.

use rayon::prelude::*;

use railnoise_core::c64;
use railnoise_flow::{FlowError, FlowObserver, Snapshot};

use crate::error::LighthillError;
use crate::region::SourceRegion;
use crate::welch::WelchPlan;

/// The six independent components of the symmetric T_ij, in the order
/// `[xx, yy, zz, xy, xz, yz]`.
pub type Tensor6<T> = [T; 6];

/// One finished Welch block: per kept bin, the tapered power-amplitude spectrum
/// T̂_ij (Pa) of every region cell.
#[derive(Debug, Clone)]
pub struct BlockSpectrum {
    /// Time of the block's first sample, s; the DFT phase is referred to it.
    pub start_time: f64,
    /// `spectra[b][cell]`: bin `plan.bins[b]`, region cell `cell`.
    pub spectra: Vec<Vec<Tensor6<c64>>>,
}

struct OpenBlock {
    start_sample: usize,
    start_time: f64,
    sums: Vec<Tensor6<c64>>,
    mean: Vec<Tensor6<f64>>,
}

/// Accumulates T_ij = ρ0 u_i u_j over the source region from every snapshot after
/// `start_step`, as a streaming Hann-windowed DFT at the plan's bins, one sum per open
/// Welch block. The running memory is ⌈N/hop⌉ open blocks (independent of the number of
/// steps); finished blocks are kept until `max_blocks` (both checked against a memory
/// limit when the accumulator is built).
pub struct LighthillAccumulator {
    plan: WelchPlan,
    region: SourceRegion,
    start_step: u64,
    samples: usize,
    started: usize,
    last_time: Option<f64>,
    open: Vec<OpenBlock>,
    finished: Vec<BlockSpectrum>,
    tensor: Vec<Tensor6<f64>>,
    kernels: Vec<c64>,
    window_dft: Vec<c64>,
    scale: f64,
}

/// Bytes of one tensor spectrum of the region at one bin.
fn bytes_per_bin(region: &SourceRegion) -> u64 {
    region.len() as u64 * std::mem::size_of::<Tensor6<c64>>() as u64
}

impl LighthillAccumulator {
    /// An accumulator for `region` with `plan`, ignoring snapshots at steps < `start_step`
    /// (the start-up transient). Fails if the open and finished blocks together would
    /// need more than `memory_limit_bytes`.
    pub fn new(
        plan: WelchPlan,
        region: SourceRegion,
        start_step: u64,
        memory_limit_bytes: u64,
    ) -> Result<LighthillAccumulator, LighthillError> {
        let per_block = bytes_per_bin(&region) * plan.bins.len() as u64;
        let needed = per_block * (plan.max_open_blocks() + plan.max_blocks) as u64;
        if needed > memory_limit_bytes {
            return Err(LighthillError::Memory {
                what: format!(
                    "Lighthill spectra ({} cells × {} bins × {} blocks)",
                    region.len(),
                    plan.bins.len(),
                    plan.max_open_blocks() + plan.max_blocks
                ),
                needed_bytes: needed,
                limit_bytes: memory_limit_bytes,
            });
        }
        let n = plan.block_len;
        let kernels = plan
            .bins
            .iter()
            .flat_map(|&k| (0..n).map(move |m| (k, m)))
            .map(|(k, m)| plan.kernel(k, m))
            .collect();
        let window_dft = plan.bins.iter().map(|&k| plan.window_dft(k)).collect();
        let scale = plan.power_scale();
        Ok(LighthillAccumulator {
            tensor: vec![[0.0; 6]; region.len()],
            plan,
            region,
            start_step,
            samples: 0,
            started: 0,
            last_time: None,
            open: vec![],
            finished: vec![],
            kernels,
            window_dft,
            scale,
        })
    }

    /// The plan.
    pub fn plan(&self) -> &WelchPlan {
        &self.plan
    }

    /// The region.
    pub fn region(&self) -> &SourceRegion {
        &self.region
    }

    /// Samples recorded so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The finished blocks.
    pub fn blocks(&self) -> &[BlockSpectrum] {
        &self.finished
    }

    /// Take the finished blocks out.
    pub fn into_blocks(self) -> Vec<BlockSpectrum> {
        self.finished
    }

    /// Record one sample: velocities (m/s) of the whole LES grid (x fastest), at time `time`.
    pub fn record(
        &mut self,
        time: f64,
        velocity: &[[f64; 3]],
        density: f64,
    ) -> Result<(), LighthillError> {
        let want = self.region.grid_n.iter().product::<usize>();
        if velocity.len() != want {
            return Err(LighthillError::Inconsistent {
                field: "snapshot velocity".into(),
                message: format!(
                    "{} values, the source region's grid has {want} cells",
                    velocity.len()
                ),
            });
        }
        if let Some(t0) = self.last_time {
            let dt = time - t0;
            if (dt - self.plan.sample_dt).abs() > 1e-6 * self.plan.sample_dt {
                return Err(LighthillError::Inconsistent {
                    field: "welch.sample_dt".into(),
                    message: format!(
                        "the plan samples every {:e} s, the snapshots came {dt:e} s apart \
                         (set sample_dt = snapshot interval × time step)",
                        self.plan.sample_dt
                    ),
                });
            }
        }
        self.last_time = Some(time);
        // T_ij = ρ0 u_i u_j at the region's cell centres
        let r = &self.region;
        let [nx, ny, _] = r.n;
        self.tensor.par_iter_mut().enumerate().for_each(|(q, t)| {
            let (a, b, c) = (q % nx, (q / nx) % ny, q / (nx * ny));
            let u = velocity[r.grid_index(a, b, c)];
            *t = [
                density * u[0] * u[0],
                density * u[1] * u[1],
                density * u[2] * u[2],
                density * u[0] * u[1],
                density * u[0] * u[2],
                density * u[1] * u[2],
            ];
        });
        let n = self.plan.block_len;
        if self.samples.is_multiple_of(self.plan.hop) && self.started < self.plan.max_blocks {
            self.open.push(OpenBlock {
                start_sample: self.samples,
                start_time: time,
                sums: vec![[c64::new(0.0, 0.0); 6]; r.len() * self.plan.bins.len()],
                mean: vec![[0.0; 6]; r.len()],
            });
            self.started += 1;
        }
        let cells = r.len();
        let tensor = &self.tensor;
        for blk in self.open.iter_mut() {
            let m = self.samples - blk.start_sample;
            let kern: Vec<c64> = (0..self.plan.bins.len())
                .map(|b| self.kernels[b * n + m])
                .collect();
            blk.sums
                .par_chunks_mut(4096)
                .enumerate()
                .for_each(|(chunk, out)| {
                    for (o, s) in out.iter_mut().zip(chunk * 4096..) {
                        let (b, q) = (s / cells, s % cells);
                        let kb = kern[b];
                        let t = &tensor[q];
                        for c in 0..6 {
                            s_add(&mut o[c], kb, t[c]);
                        }
                    }
                });
            blk.mean
                .par_iter_mut()
                .zip(tensor.par_iter())
                .for_each(|(m, t)| {
                    for c in 0..6 {
                        m[c] += t[c];
                    }
                });
        }
        self.samples += 1;
        // close the blocks that are full
        let mut i = 0;
        while i < self.open.len() {
            if self.samples - self.open[i].start_sample == n {
                let blk = self.open.remove(i);
                self.finished.push(self.close_block(blk));
            } else {
                i += 1;
            }
        }
        Ok(())
    }

    fn close_block(&self, blk: OpenBlock) -> BlockSpectrum {
        let cells = self.region.len();
        let n = self.plan.block_len as f64;
        let w = &self.region.weights;
        let mut spectra = Vec::with_capacity(self.plan.bins.len());
        let mut sums = blk.sums;
        for (b, chunk) in sums.chunks_mut(cells).enumerate() {
            let wk = self.window_dft[b];
            chunk.par_iter_mut().enumerate().for_each(|(q, s)| {
                // remove the block mean exactly: DFT(T − T̄) = DFT(T) − T̄ W_k
                let f = self.scale * w[q];
                for c in 0..6 {
                    s[c] = (s[c] - wk * (blk.mean[q][c] / n)) * f;
                }
            });
            spectra.push(chunk.to_vec());
        }
        BlockSpectrum {
            start_time: blk.start_time,
            spectra,
        }
    }
}

#[inline]
fn s_add(o: &mut c64, k: c64, t: f64) {
    o.re += k.re * t;
    o.im += k.im * t;
}

impl FlowObserver for LighthillAccumulator {
    fn observe(&mut self, s: &Snapshot<'_>) -> Result<(), FlowError> {
        if s.step < self.start_step {
            return Ok(());
        }
        self.record(s.time, s.velocity, s.density)
            .map_err(|e| FlowError::Inconsistent {
                field: "Lighthill accumulator".into(),
                message: e.to_string(),
            })
    }
}
