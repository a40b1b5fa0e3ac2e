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

/// Accumulates T_ij = ρ0 u_i u_j (u less the reference velocity,
/// [`Self::with_reference_velocity`]; zero by default) over the source region from every snapshot after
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
    reference_velocity: [f64; 3],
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
            reference_velocity: [0.0; 3],
        })
    }

    /// Form T_ij = ρ0 (u_i − U_i)(u_j − U_j) with the uniform reference velocity `u` (m/s;
    /// the free stream of a wind-tunnel-frame LES) taken out of every sample. The terms
    /// ρ0(U_i v_j + v_i U_j) it drops (v = u − U) have ∂_i∂_j(…) = 2ρ0 U_i∂_i(∇·v) = 0 in an
    /// incompressible flow, so they radiate nothing; inside a truncated, tapered region
    /// they radiate through the taper's gradient, U_i v_j ∂_j w, wherever the flow crosses
    /// the region's faces (see the crate's manual).
    pub fn with_reference_velocity(mut self, u: [f64; 3]) -> Self {
        self.reference_velocity = u;
        self
    }

    /// The reference velocity taken out of every sample, m/s.
    pub fn reference_velocity(&self) -> [f64; 3] {
        self.reference_velocity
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
        let (k, [gx, gy, _]) = (r.coarsen, r.grid_n);
        let inv = density / (k * k * k) as f64;
        let u_ref = self.reference_velocity;
        self.tensor.par_iter_mut().enumerate().for_each(|(q, t)| {
            let (a, b, c) = (q % nx, (q / nx) % ny, q / (nx * ny));
            let first = r.grid_index(a, b, c);
            // the mean of u_i u_j over the region cell's k³ LES cells
            let mut s = [0.0; 6];
            for dz in 0..k {
                for dy in 0..k {
                    for dx in 0..k {
                        let w = velocity[first + dx + gx * (dy + gy * dz)];
                        let u = [w[0] - u_ref[0], w[1] - u_ref[1], w[2] - u_ref[2]];
                        s[0] += u[0] * u[0];
                        s[1] += u[1] * u[1];
                        s[2] += u[2] * u[2];
                        s[3] += u[0] * u[1];
                        s[4] += u[0] * u[2];
                        s[5] += u[1] * u[2];
                    }
                }
            }
            *t = s.map(|v| v * inv);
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

const STATE_MAGIC: &[u8; 8] = b"RNLHACC1";

/// Little-endian reader of [`LighthillAccumulator::save_state`]'s bytes.
struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl StateReader<'_> {
    fn word(&mut self) -> Result<u64, LighthillError> {
        let w = self
            .bytes
            .get(self.at..self.at + 8)
            .and_then(|b| b.try_into().ok())
            .map(u64::from_le_bytes)
            .ok_or_else(|| state_error("truncated"))?;
        self.at += 8;
        Ok(w)
    }
    fn real(&mut self) -> Result<f64, LighthillError> {
        self.word().map(f64::from_bits)
    }
    fn count(&mut self, max: usize) -> Result<usize, LighthillError> {
        let n = self.word()?;
        usize::try_from(n)
            .ok()
            .filter(|&n| n <= max)
            .ok_or_else(|| state_error(&format!("count {n} above {max}")))
    }
    fn tensors_c(&mut self, n: usize) -> Result<Vec<Tensor6<c64>>, LighthillError> {
        (0..n)
            .map(|_| {
                let mut t = [c64::new(0.0, 0.0); 6];
                for v in t.iter_mut() {
                    *v = c64::new(self.real()?, self.real()?);
                }
                Ok(t)
            })
            .collect()
    }
}

fn state_error(m: &str) -> LighthillError {
    LighthillError::Inconsistent {
        field: "accumulator state".into(),
        message: m.into(),
    }
}

impl LighthillAccumulator {
    /// Everything accumulated so far (samples, open and finished blocks), as bytes for a
    /// checkpoint; [`LighthillAccumulator::restore_state`] continues from them exactly.
    pub fn save_state(&self) -> Vec<u8> {
        let cells = self.region.len();
        let bins = self.plan.bins.len();
        let mut b =
            Vec::with_capacity(64 + (self.open.len() + self.finished.len()) * cells * bins * 96);
        let mut put = |w: u64| b.extend_from_slice(&w.to_le_bytes());
        put(u64::from_le_bytes(*STATE_MAGIC));
        for w in [cells, bins, self.plan.block_len, self.samples, self.started] {
            put(w as u64);
        }
        put(u64::from(self.last_time.is_some()));
        put(self.last_time.unwrap_or(0.0).to_bits());
        put(self.open.len() as u64);
        for o in &self.open {
            put(o.start_sample as u64);
            put(o.start_time.to_bits());
            for t in &o.sums {
                for v in t {
                    put(v.re.to_bits());
                    put(v.im.to_bits());
                }
            }
            for t in &o.mean {
                for v in t {
                    put(v.to_bits());
                }
            }
        }
        put(self.finished.len() as u64);
        for f in &self.finished {
            put(f.start_time.to_bits());
            for bin in &f.spectra {
                for t in bin {
                    for v in t {
                        put(v.re.to_bits());
                        put(v.im.to_bits());
                    }
                }
            }
        }
        b
    }

    /// Continue from [`LighthillAccumulator::save_state`]'s bytes, written by an accumulator
    /// with the same region and plan; the state is replaced only when the bytes are whole.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), LighthillError> {
        let mut r = StateReader { bytes, at: 0 };
        if r.word()? != u64::from_le_bytes(*STATE_MAGIC) {
            return Err(state_error("not a railnoise Lighthill accumulator state"));
        }
        let cells = self.region.len();
        let bins = self.plan.bins.len();
        let shape = [r.word()?, r.word()?, r.word()?];
        if shape != [cells as u64, bins as u64, self.plan.block_len as u64] {
            return Err(state_error(&format!(
                "made for {} cells, {} bins, {}-sample blocks; this accumulator has {cells}, \
                 {bins}, {}",
                shape[0], shape[1], shape[2], self.plan.block_len
            )));
        }
        let samples = r.count(usize::MAX >> 1)?;
        let started = r.count(self.plan.max_blocks)?;
        let has_time = r.word()? != 0;
        let t = r.real()?;
        let last_time = has_time.then_some(t);
        let n_open = r.count(self.plan.max_open_blocks())?;
        let mut open = Vec::with_capacity(n_open);
        for _ in 0..n_open {
            let start_sample = r.count(samples)?;
            let start_time = r.real()?;
            let sums = r.tensors_c(cells * bins)?;
            let mean = (0..cells)
                .map(|_| {
                    let mut m = [0.0; 6];
                    for v in m.iter_mut() {
                        *v = r.real()?;
                    }
                    Ok(m)
                })
                .collect::<Result<Vec<_>, LighthillError>>()?;
            open.push(OpenBlock {
                start_sample,
                start_time,
                sums,
                mean,
            });
        }
        let n_fin = r.count(self.plan.max_blocks)?;
        let mut finished = Vec::with_capacity(n_fin);
        for _ in 0..n_fin {
            let start_time = r.real()?;
            let spectra = (0..bins)
                .map(|_| r.tensors_c(cells))
                .collect::<Result<Vec<_>, _>>()?;
            finished.push(BlockSpectrum {
                start_time,
                spectra,
            });
        }
        if r.at != bytes.len() {
            return Err(state_error("trailing bytes"));
        }
        self.samples = samples;
        self.started = started;
        self.last_time = last_time;
        self.open = open;
        self.finished = finished;
        Ok(())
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
            .map_err(|e| FlowError::Observer {
                observer: "Lighthill accumulator".into(),
                source: Box::new(e),
            })
    }
}
