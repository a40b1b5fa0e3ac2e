//! Welch's averaged-periodogram estimate of a one-sided PSD.

use rayon::prelude::*;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use crate::{Narrowband, PostError};

/// Data window applied to each segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Window {
    /// Periodic Hann, w_n = ½ − ½ cos(2πn/N) (the DFT-even form used for
    /// spectral analysis; its equivalent noise bandwidth is 1.5 bins).
    Hann,
    /// Rectangular (no window), w_n = 1.
    Rectangular,
}

impl Window {
    /// Short name for tables and JSON: "hann", "rect".
    pub fn name(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Rectangular => "rect",
        }
    }

    /// The N window coefficients.
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
                .collect(),
        }
    }
}

/// Settings of a Welch estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WelchConfig {
    /// Segment (block) length N in samples; the bin width is fs/N.
    pub block: usize,
    /// Overlap of consecutive segments as a fraction of N, in [0, 1).
    pub overlap: f64,
    /// Data window.
    pub window: Window,
    /// Subtract each segment's mean before windowing.
    pub remove_mean: bool,
}

impl WelchConfig {
    /// Hann window, 50 % overlap, mean removal: the usual choice for noise.
    pub fn hann(block: usize) -> WelchConfig {
        WelchConfig {
            block,
            overlap: 0.5,
            window: Window::Hann,
            remove_mean: true,
        }
    }

    /// Rectangular window, no overlap, no mean removal: the periodogram
    /// average, which meets Parseval's theorem exactly.
    pub fn rectangular(block: usize) -> WelchConfig {
        WelchConfig {
            block,
            overlap: 0.0,
            window: Window::Rectangular,
            remove_mean: false,
        }
    }

    /// Hop between segment starts: N − round(overlap·N), at least 1.
    pub fn hop(&self) -> usize {
        let overlap = (self.overlap * self.block as f64).round() as usize;
        self.block.saturating_sub(overlap).max(1)
    }

    /// Number of whole segments in `samples` samples (trailing samples that
    /// do not fill a segment are not used).
    pub fn segments(&self, samples: usize) -> usize {
        if samples < self.block || self.block == 0 {
            0
        } else {
            1 + (samples - self.block) / self.hop()
        }
    }

    fn check(&self, samples: usize) -> Result<(), PostError> {
        if self.block < 2 {
            return Err(PostError::BlockTooShort { block: self.block });
        }
        if !(self.overlap.is_finite() && self.overlap >= 0.0 && self.overlap < 1.0) {
            return Err(PostError::OverlapOutOfRange {
                value: self.overlap,
            });
        }
        if samples < self.block {
            return Err(PostError::TooFewSamples {
                samples,
                block: self.block,
            });
        }
        Ok(())
    }
}

/// A Welch estimate: the one-sided PSD and how it was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WelchPsd {
    /// One-sided PSD on bins k·fs/N, k = 0 … ⌊N/2⌋, in (signal unit)²/Hz.
    pub psd: Narrowband,
    /// Number of segments averaged.
    pub segments: usize,
    /// Hop between segment starts, samples.
    pub hop: usize,
    /// The settings used.
    pub config: WelchConfig,
}

/// Segments per parallel task: large enough to amortise the FFT scratch,
/// small enough to balance two to eight cores. Fixed, so the summation order
/// (and the result) does not depend on the number of threads.
const SEGMENTS_PER_TASK: usize = 32;

/// Welch PSD of `samples` taken at `sample_rate_hz`.
///
/// Each segment x (length N, hop from [`WelchConfig::hop`]) is optionally
/// mean-removed, multiplied by the window w and transformed,
/// X_k = Σ_n w_n x_n e^{−2πikn/N}. With U = Σ w_n², the one-sided PSD is
/// P_k = c_k |X_k|² / (fs·U), c_k = 1 at k = 0 and at k = N/2 (N even) and 2
/// otherwise, averaged over the segments. Then Σ_k P_k·df (df = fs/N) is the
/// mean square of the windowed-and-normalised data; for the rectangular
/// window with no overlap it is exactly the mean square of the samples used.
///
/// Cost O(M log N) for M samples, parallel over segments.
pub fn welch(
    samples: &[f64],
    sample_rate_hz: f64,
    config: &WelchConfig,
) -> Result<WelchPsd, PostError> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(PostError::InvalidSampleRate {
            value: sample_rate_hz,
        });
    }
    config.check(samples.len())?;
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(PostError::NonFiniteSample { index, value });
    }
    let n = config.block;
    let hop = config.hop();
    let segments = config.segments(samples.len());
    let window = config.window.coefficients(n);
    let u: f64 = window.iter().map(|w| w * w).sum();
    let bins = n / 2 + 1;
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);

    let tasks = segments.div_ceil(SEGMENTS_PER_TASK);
    let partial: Vec<Vec<f64>> = (0..tasks)
        .into_par_iter()
        .map(|t| {
            let mut input = fft.make_input_vec();
            let mut spectrum = fft.make_output_vec();
            let mut scratch = fft.make_scratch_vec();
            let mut acc = vec![0.0; bins];
            let end = ((t + 1) * SEGMENTS_PER_TASK).min(segments);
            for s in t * SEGMENTS_PER_TASK..end {
                let seg = &samples[s * hop..s * hop + n];
                let mean = if config.remove_mean {
                    seg.iter().sum::<f64>() / n as f64
                } else {
                    0.0
                };
                for ((x, &v), &w) in input.iter_mut().zip(seg).zip(&window) {
                    *x = (v - mean) * w;
                }
                fft.process_with_scratch(&mut input, &mut spectrum, &mut scratch)
                    .expect("buffer lengths come from the plan");
                for (a, z) in acc.iter_mut().zip(&spectrum) {
                    *a += z.norm_sqr();
                }
            }
            acc
        })
        .collect();

    let mut acc = vec![0.0; bins];
    for p in &partial {
        for (a, v) in acc.iter_mut().zip(p) {
            *a += v;
        }
    }
    let scale = 1.0 / (sample_rate_hz * u * segments as f64);
    for (k, a) in acc.iter_mut().enumerate() {
        let one_sided = if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
            1.0
        } else {
            2.0
        };
        *a *= one_sided * scale;
    }
    Ok(WelchPsd {
        psd: Narrowband {
            f0_hz: 0.0,
            df_hz: sample_rate_hz / n as f64,
            density: acc,
        },
        segments,
        hop,
        config: *config,
    })
}
