//! IEC 61260-1 base-10 fractional-octave bands.

use serde::{Deserialize, Serialize};

use crate::CoreError;

/// Preferred-number mantissas of the ten 1/3-octave bands in a decade
/// (IEC 61260-1 Annex E / ISO 266): 1, 1.25, 1.6, … 8.
pub const NOMINAL_THIRD_OCTAVE_MANTISSAS: [f64; 10] =
    [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];

/// The octave ratio of base-10 bands, G = 10^{3/10}.
pub fn octave_ratio() -> f64 {
    10f64.powf(0.3)
}

/// Bandwidth designator: the b in 1/b octave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BandFraction {
    /// 1/1-octave bands (b = 1).
    Octave,
    /// 1/3-octave bands (b = 3).
    Third,
}

impl BandFraction {
    /// The designator b.
    pub fn b(self) -> i32 {
        match self {
            BandFraction::Octave => 1,
            BandFraction::Third => 3,
        }
    }

    /// Human-readable name.
    pub fn name(self) -> &'static str {
        match self {
            BandFraction::Octave => "octave",
            BandFraction::Third => "1/3-octave",
        }
    }
}

impl std::fmt::Display for BandFraction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One band: its index x, exact centre and edges, and nominal label.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Band number x in `f_m = 1000·G^{x/b}` (x = 0 is 1 kHz).
    pub index: i32,
    /// Octave or third.
    pub fraction: BandFraction,
    /// Exact mid-band frequency f_m, Hz.
    pub centre_hz: f64,
    /// Lower edge f_m·G^{−1/(2b)}, Hz.
    pub lower_hz: f64,
    /// Upper edge f_m·G^{+1/(2b)}, Hz.
    pub upper_hz: f64,
    /// Nominal (preferred-number) mid-band frequency, Hz, e.g. 31.5.
    pub nominal_hz: f64,
}

impl Band {
    /// Band number `index` of the given fraction.
    pub fn new(fraction: BandFraction, index: i32) -> Band {
        let b = fraction.b() as f64;
        let g = octave_ratio();
        let centre = 1000.0 * g.powf(index as f64 / b);
        let half = g.powf(1.0 / (2.0 * b));
        // Octave band x coincides with 1/3-octave band 3x, which fixes its label.
        let third_index = match fraction {
            BandFraction::Third => index,
            BandFraction::Octave => 3 * index,
        };
        Band {
            index,
            fraction,
            centre_hz: centre,
            lower_hz: centre / half,
            upper_hz: centre * half,
            nominal_hz: nominal_third(third_index),
        }
    }

    /// Nominal label as the standard writes it: "31.5", "1000", "12500"; below 1 Hz
    /// "0.315", "0.125" (the preferred number's own digits, never rounded), and from 1 MHz
    /// or below 1 mHz in exponent form, "3.15e6", so a label stays short at any index.
    pub fn label(&self) -> String {
        let third_index = match self.fraction {
            BandFraction::Third => self.index,
            BandFraction::Octave => self.index.saturating_mul(3),
        };
        nominal_label(third_index)
    }

    /// Bandwidth, Hz.
    pub fn width_hz(&self) -> f64 {
        self.upper_hz - self.lower_hz
    }

    /// True if `f` lies in [lower, upper).
    pub fn contains(&self, f: f64) -> bool {
        f >= self.lower_hz && f < self.upper_hz
    }
}

fn nominal_third(index: i32) -> f64 {
    let m = index.rem_euclid(10) as usize;
    let decade = 3 + index.div_euclid(10);
    NOMINAL_THIRD_OCTAVE_MANTISSAS[m] * 10f64.powi(decade)
}

/// The digits of the preferred numbers `NOMINAL_THIRD_OCTAVE_MANTISSAS` (1.0 → "1",
/// 3.15 → "315"): labels are written from these, not from the rounded f64.
const NOMINAL_THIRD_OCTAVE_DIGITS: [&str; 10] =
    ["1", "125", "16", "2", "25", "315", "4", "5", "63", "8"];

/// Label of the 1/3-octave band `index` (x = 0 is 1 kHz): decimal between 1 mHz and
/// 1 MHz, exponent form outside.
fn nominal_label(index: i32) -> String {
    let m = index.rem_euclid(10) as usize;
    let digits = NOMINAL_THIRD_OCTAVE_DIGITS[m];
    // value = 0.d1d2d3 · 10^(decade + 1), i.e. the first digit sits at 10^decade
    let decade = 3 + index.div_euclid(10);
    if !(-3..6).contains(&decade) {
        let (head, tail) = digits.split_at(1);
        return if tail.is_empty() {
            format!("{head}e{decade}")
        } else {
            format!("{head}.{tail}e{decade}")
        };
    }
    let n = digits.len() as i32;
    if decade + 1 >= n {
        // integer: the digits, then zeros
        let zeros = (decade + 1 - n) as usize;
        format!("{digits}{}", "0".repeat(zeros))
    } else if decade >= 0 {
        let (int, frac) = digits.split_at((decade + 1) as usize);
        format!("{int}.{frac}")
    } else {
        let zeros = (-decade - 1) as usize;
        format!("0.{}{digits}", "0".repeat(zeros))
    }
}

/// A contiguous run of bands of one fraction, from `first` to `last` index.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct BandSet {
    fraction: BandFraction,
    first: i32,
    last: i32,
}

impl BandSet {
    /// Bands by index, inclusive. `first > last` is an error.
    pub fn from_indices(
        fraction: BandFraction,
        first: i32,
        last: i32,
    ) -> Result<BandSet, CoreError> {
        if first > last {
            return Err(CoreError::OutOfRange {
                field: "first band index".into(),
                value: first as f64,
                allowed: format!("<= last band index {last}"),
            });
        }
        Ok(BandSet {
            fraction,
            first,
            last,
        })
    }

    /// All bands whose exact centre lies in `[from_hz, to_hz]`, with a relative
    /// tolerance of 1 % so that nominal values (e.g. 5000 for 4 981 Hz) select
    /// their band.
    pub fn from_range(
        fraction: BandFraction,
        from_hz: f64,
        to_hz: f64,
    ) -> Result<BandSet, CoreError> {
        crate::check_positive("from_hz", from_hz)?;
        crate::check_positive("to_hz", to_hz)?;
        if from_hz > to_hz {
            return Err(CoreError::OutOfRange {
                field: "from_hz".into(),
                value: from_hz,
                allowed: format!("<= to_hz = {to_hz}"),
            });
        }
        let b = fraction.b() as f64;
        let g = octave_ratio();
        // x = b·log_G(f/1000)
        let x_of = |f: f64| b * (f / 1000.0).ln() / g.ln();
        let tol = b * (1.01f64).ln() / g.ln();
        let first = (x_of(from_hz) - tol).ceil() as i32;
        let last = (x_of(to_hz) + tol).floor() as i32;
        if first > last {
            return Err(CoreError::EmptyBandRange {
                fraction: fraction.name().into(),
                from_hz,
                to_hz,
            });
        }
        Ok(BandSet {
            fraction,
            first,
            last,
        })
    }

    /// 1/3-octave bands between two nominal frequencies, e.g. `thirds(100.0, 5000.0)`.
    pub fn thirds(from_hz: f64, to_hz: f64) -> Result<BandSet, CoreError> {
        Self::from_range(BandFraction::Third, from_hz, to_hz)
    }

    /// Octave bands between two nominal frequencies.
    pub fn octaves(from_hz: f64, to_hz: f64) -> Result<BandSet, CoreError> {
        Self::from_range(BandFraction::Octave, from_hz, to_hz)
    }

    /// The seed scenario's bands: 1/3 octaves 100 Hz–5 kHz.
    pub fn seed() -> BandSet {
        BandSet {
            fraction: BandFraction::Third,
            first: -10,
            last: 7,
        }
    }

    /// Octave or third.
    pub fn fraction(&self) -> BandFraction {
        self.fraction
    }

    /// Index of the first band.
    pub fn first_index(&self) -> i32 {
        self.first
    }

    /// Index of the last band.
    pub fn last_index(&self) -> i32 {
        self.last
    }

    /// Number of bands.
    pub fn len(&self) -> usize {
        (self.last - self.first + 1) as usize
    }

    /// Never true: a band set holds at least one band.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Band `i` (0-based) of the set.
    pub fn get(&self, i: usize) -> Option<Band> {
        (i < self.len()).then(|| Band::new(self.fraction, self.first + i as i32))
    }

    /// All bands, lowest first.
    pub fn bands(&self) -> Vec<Band> {
        (self.first..=self.last)
            .map(|x| Band::new(self.fraction, x))
            .collect()
    }

    /// Iterator over the bands, lowest first.
    pub fn iter(&self) -> impl Iterator<Item = Band> + '_ {
        (self.first..=self.last).map(move |x| Band::new(self.fraction, x))
    }

    /// Exact centre frequencies, Hz.
    pub fn centres_hz(&self) -> Vec<f64> {
        self.iter().map(|b| b.centre_hz).collect()
    }

    /// Lower edge of the first band, Hz.
    pub fn lower_hz(&self) -> f64 {
        Band::new(self.fraction, self.first).lower_hz
    }

    /// Upper edge of the last band, Hz.
    pub fn upper_hz(&self) -> f64 {
        Band::new(self.fraction, self.last).upper_hz
    }

    /// Position (0-based) of the band containing `f`, if any.
    pub fn position_of(&self, f: f64) -> Option<usize> {
        if !f.is_finite() || f <= 0.0 {
            return None;
        }
        let b = self.fraction.b() as f64;
        let x = b * (f / 1000.0).ln() / octave_ratio().ln();
        let idx = x.round() as i32;
        // Rounding of log is exact enough except at an edge; check neighbours.
        for cand in [idx - 1, idx, idx + 1] {
            if cand >= self.first && cand <= self.last && Band::new(self.fraction, cand).contains(f)
            {
                return Some((cand - self.first) as usize);
            }
        }
        None
    }

    /// Short description, e.g. "1/3-octave 100–5000 Hz (18 bands)".
    pub fn describe(&self) -> String {
        format!(
            "{} {}–{} Hz ({} bands)",
            self.fraction,
            Band::new(self.fraction, self.first).label(),
            Band::new(self.fraction, self.last).label(),
            self.len()
        )
    }
}
