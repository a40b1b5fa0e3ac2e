//! Welch blocks with a periodic Hann window, and the DFT bins the source is needed at.

use railnoise_core::{c64, BandSet};
use serde::Serialize;

use crate::error::{check_range, LighthillError};

/// How the recorded samples are cut into blocks and which DFT bins are kept.
///
/// Block `b` covers samples `b·hop .. b·hop + block_len`; bin `k` is the frequency
/// `k / (block_len · sample_dt)`. Only bins 1 ≤ k < block_len/2 are allowed (no mean,
/// no Nyquist bin).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WelchPlan {
    /// Samples per block, N.
    pub block_len: usize,
    /// Samples between the starts of two blocks (N/2 for 50 % overlap).
    pub hop: usize,
    /// Time between two samples (snapshots), s.
    pub sample_dt: f64,
    /// Kept DFT bin indices, increasing.
    pub bins: Vec<usize>,
    /// Blocks recorded at most (later samples are ignored), which bounds the memory.
    pub max_blocks: usize,
}

impl WelchPlan {
    /// A plan with explicit bins. `overlap` is the fraction of a block shared with the next,
    /// in [0, 0.75].
    pub fn new(
        block_len: usize,
        overlap: f64,
        sample_dt: f64,
        bins: Vec<usize>,
        max_blocks: usize,
    ) -> Result<WelchPlan, LighthillError> {
        check_range("welch.block_len", block_len as f64, 4.0, 1048576.0)?;
        check_range("welch.overlap", overlap, 0.0, 0.75)?;
        check_range("welch.sample_dt", sample_dt, 1e-12, 1e3)?;
        check_range("welch.max_blocks", max_blocks as f64, 1.0, 1e6)?;
        let hop = ((block_len as f64 * (1.0 - overlap)).round() as usize).max(1);
        if bins.is_empty() {
            return Err(LighthillError::Inconsistent {
                field: "welch.bins".into(),
                message: "no DFT bin requested (no bin frequency falls inside the bands)".into(),
            });
        }
        for w in bins.windows(2) {
            if w[1] <= w[0] {
                return Err(LighthillError::Inconsistent {
                    field: "welch.bins".into(),
                    message: format!("bins must increase strictly ({} then {})", w[0], w[1]),
                });
            }
        }
        for &k in &bins {
            if k == 0 || 2 * k >= block_len {
                return Err(LighthillError::OutOfRange {
                    field: "welch.bins".into(),
                    value: k as f64,
                    allowed: format!(
                        "1..{} (below the Nyquist bin of a {block_len}-sample block)",
                        block_len.div_ceil(2)
                    ),
                });
            }
        }
        Ok(WelchPlan {
            block_len,
            hop,
            sample_dt,
            bins,
            max_blocks,
        })
    }

    /// Every bin whose frequency lies inside one of `bands` (and below `f_max_hz`).
    pub fn for_bands(
        bands: &BandSet,
        f_max_hz: f64,
        block_len: usize,
        overlap: f64,
        sample_dt: f64,
        max_blocks: usize,
    ) -> Result<WelchPlan, LighthillError> {
        check_range("welch.sample_dt", sample_dt, 1e-12, 1e3)?;
        let df = 1.0 / (block_len as f64 * sample_dt);
        let bins = (1..block_len.div_ceil(2))
            .filter(|&k| {
                let f = k as f64 * df;
                f <= f_max_hz && bands.position_of(f).is_some()
            })
            .collect();
        WelchPlan::new(block_len, overlap, sample_dt, bins, max_blocks)
    }

    /// Frequency of bin `k`, Hz.
    pub fn frequency(&self, k: usize) -> f64 {
        k as f64 / (self.block_len as f64 * self.sample_dt)
    }

    /// Bin spacing, Hz.
    pub fn resolution_hz(&self) -> f64 {
        self.frequency(1)
    }

    /// Periodic Hann window w_m = sin²(πm/N), m = 0..N−1.
    pub fn window(&self, m: usize) -> f64 {
        let s = (std::f64::consts::PI * m as f64 / self.block_len as f64).sin();
        s * s
    }

    /// e^{−2πikm/N}·w_m: the weight of sample m in bin k.
    pub fn kernel(&self, k: usize, m: usize) -> c64 {
        let ph =
            -2.0 * std::f64::consts::PI * ((k * m) % self.block_len) as f64 / self.block_len as f64;
        c64::from_polar(self.window(m), ph)
    }

    /// W_k = Σ_m w_m e^{−2πikm/N}, the bin-k response to a constant (to remove the block mean).
    pub fn window_dft(&self, k: usize) -> c64 {
        (0..self.block_len).map(|m| self.kernel(k, m)).sum()
    }

    /// Scale from the windowed sum X_k to the *power amplitude* of a bin: 2/√(N Σw²), so that
    /// Σ_k |X̂_k|²/2 over the bins of a band is the band's mean square (Welch's one-sided
    /// PSD times the bin width), whatever the window.
    pub fn power_scale(&self) -> f64 {
        let s2: f64 = (0..self.block_len).map(|m| self.window(m).powi(2)).sum();
        2.0 / (self.block_len as f64 * s2).sqrt()
    }

    /// Blocks completed by `samples` samples (at most `max_blocks`).
    pub fn blocks_in(&self, samples: usize) -> usize {
        if samples < self.block_len {
            0
        } else {
            ((samples - self.block_len) / self.hop + 1).min(self.max_blocks)
        }
    }

    /// Samples needed for `blocks` blocks.
    pub fn samples_for(&self, blocks: usize) -> usize {
        self.block_len + blocks.saturating_sub(1) * self.hop
    }

    /// Blocks that are open at the same time (the running memory), ⌈N/hop⌉.
    pub fn max_open_blocks(&self) -> usize {
        self.block_len.div_ceil(self.hop).min(self.max_blocks)
    }
}

/// The Welch band mean square per receiver, Pa²: the mean over `blocks` Welch blocks of
/// Σ_bins |p̂|²/2, from the `receivers` pressures of every (block, bin) right-hand side (p̂
/// of the power-amplitude spectrum, [`WelchPlan::power_scale`]).
pub fn band_mean_square<'a>(
    pressures: impl IntoIterator<Item = &'a [c64]>,
    receivers: usize,
    blocks: usize,
) -> Vec<f64> {
    let mut ms = vec![0.0; receivers];
    for p in pressures {
        for (m, v) in ms.iter_mut().zip(p) {
            *m += 0.5 * v.norm_sqr();
        }
    }
    let nb = blocks.max(1) as f64;
    ms.into_iter().map(|m| m / nb).collect()
}
