//! # railnoise-post: from pressures to the numbers engineers report
//!
//! Post-processing of railnoise results and of measured or simulated time
//! series: narrowband spectra to band levels, frequency weightings, Leq,
//! energy sums and source shares, Welch PSD, directivity on an arc.
//! Levels and bands are those of `railnoise-core` (dB re 20 µPa for sound
//! pressure, exact IEC 61260-1 base-10 bands).
//!
//! ```
//! use railnoise_core::BandSet;
//! use railnoise_post::{band_spl, WelchConfig, Weighting};
//!
//! // 1 s of a 1 Pa, 500 Hz tone sampled at 16 kHz.
//! let fs = 16_000.0;
//! let p: Vec<f64> = (0..16_000)
//!     .map(|i| (2.0 * std::f64::consts::PI * 500.0 * i as f64 / fs).sin())
//!     .collect();
//! let bands = BandSet::thirds(100.0, 5000.0)?;
//! let r = band_spl(&p, fs, &WelchConfig::hann(4096), &bands, Weighting::A)?;
//! // 90.97 dB re 20 µPa, A-weighted by −3.25 dB at 500 Hz.
//! assert!((r.overall_db - (90.969 + Weighting::A.gain_db(500.0))).abs() < 0.01);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Narrowband to bands ([`Narrowband`])
//!
//! A one-sided density S_k (e.g. Pa²/Hz) on bins centred at f_k = f₀ + k·Δf is
//! read as piecewise constant: bin k holds the energy S_k·Δf spread uniformly
//! over [f_k − Δf/2, f_k + Δf/2). The energy of a band [f_l, f_u) is the integral
//! E = Σ_k S_k·|[f_k − Δf/2, f_k + Δf/2) ∩ [f_l, f_u)|, so a bin that straddles a
//! band edge is split by frequency between the two bands. Adjacent bands share
//! their edge, so the band energies sum to the energy of the bins they cover
//! (to rounding, 1e-12 relative in the tests). A power spectrum (energy per
//! bin, Pa²) enters through [`Narrowband::from_power`], density = power/Δf.
//! The band level is L = 10 lg(E/p₀²), p₀ = 20 µPa.
//!
//! ## Frequency weightings ([`Weighting`])
//!
//! IEC 61672-1:2013 Annex E:
//!
//! C(f) = 20 lg[f₄² f² / ((f² + f₁²)(f² + f₄²))] − C₁₀₀₀,
//!
//! A(f) = 20 lg[f₄² f⁴ / ((f² + f₁²)(f² + f₂²)^½ (f² + f₃²)^½ (f² + f₄²))] − A₁₀₀₀,
//!
//! Z(f) = 0. The pole frequencies are computed from their definitions
//! (f_r = 1 kHz, f_L = 10^1.5 Hz, f_H = 10^3.9 Hz, D² = ½, f_A = 10^2.45 Hz),
//! giving f₁ = 20.599, f₂ = 107.65, f₃ = 737.86, f₄ = 12 194.2 Hz. The
//! normalisation constants A₁₀₀₀ and C₁₀₀₀ are the unnormalised responses at
//! 1 kHz, computed (−1.9997 and −0.0619 dB; the standard prints them rounded to
//! −2.000 and −0.062 dB), so A(1 kHz) = C(1 kHz) = 0 dB exactly.
//!
//! The standard's Table 3 lists the design-goal weightings at the *nominal*
//! frequencies 10 Hz–20 kHz, but they are the formula evaluated at the *exact*
//! base-10 frequencies 1000·10^{x/10} Hz and rounded to 0.1 dB. The tests
//! check this: at the exact frequencies every tabulated A and C value is met
//! within 0.05 dB (rounding); at the nominal frequencies the A-weighting misses
//! the table by more than 0.1 dB at the lowest bands (0.18 dB at 12.5 Hz,
//! 0.28 dB at 16 Hz, where the nominal and exact frequencies differ by about
//! 0.01 octave on a slope of 20–27 dB/octave).
//!
//! Band spectra are weighted at the exact mid-band frequencies
//! ([`Weighting::apply`]); narrowband spectra bin by bin at the bin
//! frequencies ([`Narrowband::weighted`]), as an ideal weighting filter ahead
//! of the band filters would.
//!
//! ## Welch PSD ([`welch`])
//!
//! Segments of N samples, hop N − round(overlap·N); each segment has its mean
//! removed (if asked), is multiplied by the window w (periodic Hann or
//! rectangular) and transformed with realfft, X_k = Σ_n w_n x_n e^{−2πikn/N}.
//! With U = Σ w_n² the one-sided PSD is P_k = c_k |X_k|²/(f_s U), c_k = 1 at DC
//! and at Nyquist (N even), 2 between, averaged over segments; Δf = f_s/N and
//! the unit is (signal unit)²/Hz. This "density" scaling makes Σ P_k Δf the
//! mean square: exactly so (Parseval) for the rectangular window without
//! overlap, and on average for a window, whose spread of a tone over its
//! main lobe (equivalent noise bandwidth 1.5 bins for Hann) integrates back to
//! the tone's mean square A²/2. Hence a tone's amplitude is recovered by
//! integrating the PSD over a band, not by reading the peak bin.
//!
//! Cost: O(M log N) for M samples, parallel over segments (rayon, in fixed
//! chunks of 32 segments, so the result does not depend on the thread count);
//! banding is O(bins + bands).
//!
//! ## Levels, sums and shares ([`levels`])
//!
//! SPL L = 20 lg(p_rms/p₀); L_eq = 10 lg((1/T)∫p² dt / p₀²) from a series;
//! energy average of levels L_eq = 10 lg(Σ t_i 10^{L_i/10} / Σ t_i); incoherent
//! sum 10 lg Σ 10^{L_i/10}; share of source i 100·10^{L_i/10}/Σ_j 10^{L_j/10} %.
//! [`Contributions`] weights band spectra of named sources and builds on
//! `Spectrum::energy_sum` and `Spectrum::shares_percent` of the core.
//!
//! ## Directivity ([`Directivity`])
//!
//! Level against angle on an arc made by `ReceiverSet::arc` (degrees from +y,
//! the field side, towards +z, up), overall or in one band, weighted, with
//! normalisation to the peak, to one angle, or to the energy mean over the
//! points (a directivity index).
//!
//! ## Time series to band SPL ([`band_spl`])
//!
//! Welch, then bin-by-bin weighting, then banding; the overall level is the
//! energy sum over the chosen bands. Bands above f_s/2 are an error.
//!
//! ## Current limitations
//!
//! * No time-domain weighting filters and no time weightings (F, S, I):
//!   weighted levels are computed in the frequency domain, so a weighted Leq
//!   comes from [`band_spl`] over the bands asked for.
//! * Band levels come from the ideal (brick-wall) band split of a PSD, not
//!   from the IEC 61260-1 filter shapes; bands narrower than a few bins
//!   (low bands with a short block) are estimated coarsely — use a longer block.
//! * Welch offers Hann and rectangular windows only, no linear detrending
//!   (mean removal only), and drops trailing samples that do not fill a
//!   segment. Confidence intervals of the estimate are not computed.
//! * Directivity points are equally weighted in the energy mean, which is the
//!   arc average only for equally spaced angles.

mod directivity;
mod error;
pub mod levels;
mod narrowband;
mod timeseries;
mod weighting;
mod welch;

pub use directivity::Directivity;
pub use error::PostError;
pub use levels::{
    energy_sum_db, leq_from_levels, leq_from_samples, overall_db, shares_percent, spl_from_rms,
    Contributions,
};
pub use narrowband::{band_edges, Narrowband};
pub use timeseries::{band_spl, BandSpl};
pub use weighting::{a1000_db, c1000_db, pole_frequencies_hz, Weighting, IEC_61672_TABLE_3};
pub use welch::{welch, WelchConfig, WelchPsd, Window};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
