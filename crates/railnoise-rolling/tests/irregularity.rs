//! The German track irregularity spectra as wavelength-band roughness levels.

use approx::assert_relative_eq;
use railnoise_rolling::irregularity::{with_irregularity, LONGEST_BAND, SHORTEST_BAND};
use railnoise_rolling::roughness::wavelength_band_centre;
use railnoise_rolling::{RollingError, TableRoughness, TrackIrregularity};
use std::f64::consts::PI;

const LOW: TrackIrregularity = TrackIrregularity::GermanLowDisturbance;
const HIGH: TrackIrregularity = TrackIrregularity::GermanHighDisturbance;

#[test]
fn density_matches_a_hand_computed_value() {
    // λ = 1 m: Ω = 2π = 6.28319 rad/m, Ω² = 39.4784; Ω_c² = 0.679965, Ω_r² = 4.2436e-4.
    // S = 4.032e-7 · 0.679965 / ((39.4784 + 0.000424) · (39.4784 + 0.679965))
    //   = 2.74162e-7 / (39.47884 · 40.15837) = 2.74162e-7 / 1585.405 = 1.72929e-10 m²/(rad/m).
    assert_relative_eq!(LOW.density(2.0 * PI), 1.72929e-10, max_relative = 1e-5);
    // Band w = 0 (λ 1 m): edges Ω = 2π·10^{∓1/20} = 5.59999, 7.04970 rad/m. The point
    // estimate S·(10^{1/20} − 10^{−1/20})·Ω = 1.72929e-10 · 0.230768 · 6.28319 = 2.50739e-10 m²,
    // 10 lg(250.739) = 23.992 dB. Here S ∝ Ω⁻⁴ nearly (Ω ≫ Ω_c), for which the exact band
    // integral exceeds the point estimate by sinh(3h)/(3 sinh h) = 1.01776 (h = ln10/20),
    // +0.077 dB: 24.068 dB; the remaining 0.002 dB is the departure from Ω⁻⁴.
    assert_relative_eq!(LOW.band_level_db(0), 24.068, epsilon = 0.005);
    // High disturbance differs only by A_v: 10 lg(1.080/0.4032) = 4.279 dB everywhere.
    for w in SHORTEST_BAND..=LONGEST_BAND {
        assert_relative_eq!(
            HIGH.band_level_db(w) - LOW.band_level_db(w),
            4.279,
            epsilon = 1e-3
        );
    }
}

#[test]
fn band_integral_agrees_with_quadrature_at_fourth_order() {
    // Composite Simpson on the band's Ω range: the error falls as h⁴ onto the closed form.
    for w in [LONGEST_BAND, 0, SHORTEST_BAND] {
        let c = 2.0 * PI / wavelength_band_centre(w);
        let (a, b) = (c / 10f64.powf(0.05), c * 10f64.powf(0.05));
        let exact = LOW.band_mean_square(w);
        let simpson = |n: usize| {
            let h = (b - a) / n as f64;
            let mut s = LOW.density(a) + LOW.density(b);
            for i in 1..n {
                s += LOW.density(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            s * h / 3.0
        };
        let e4 = (simpson(4) - exact).abs();
        let e8 = (simpson(8) - exact).abs();
        assert!(e8 < 1e-5 * exact, "band {w}: Simpson(8) error {e8:e}");
        let rate = (e4 / e8).log2();
        assert!(
            (3.5..4.5).contains(&rate),
            "band {w}: observed order {rate}"
        );
    }
}

#[test]
fn levels_match_the_reference_table() {
    // shared/reference/irregularity/README.md (one-sided reading), dB re 1 µm, at the nominal
    // band labels; the README uses the point estimate with the base-2 bandwidth 0.2316, which
    // the exact band integral exceeds by up to 0.08 dB (see above).
    let rows = [
        (3.15, 38.3, 42.6),
        (2.0, 32.8, 37.1),
        (1.0, 24.0, 28.3),
        (0.5, 15.0, 19.3),
        (0.315, 9.0, 13.3),
    ];
    for (lam, low, high) in rows {
        let w = railnoise_rolling::roughness::wavelength_band_index(lam).expect("band");
        assert_relative_eq!(LOW.band_level_db(w), low, epsilon = 0.15);
        assert_relative_eq!(HIGH.band_level_db(w), high, epsilon = 0.15);
    }
    let t = LOW.table();
    assert_eq!(t.index_range(), (7, -5));
    assert_relative_eq!(wavelength_band_centre(7), 5.012, epsilon = 1e-3);
}

#[test]
fn sum_with_acoustic_roughness_is_bounded_to_long_waves() {
    let iso = TableRoughness::cnossos_rail("iso3095-limit").expect("iso");
    let sum = with_irregularity("iso+low", &iso, &LOW.table());
    // spans 5 m (irregularity) down to 0.8 mm (acoustic)
    assert_eq!(sum.index_range(), (7, iso.index_range().1));
    let level = |w: i32| sum.level_held(w).0;
    // 2 m: ISO 17.1 dB ⊕ low 32.8 dB
    let w2 = 3;
    let expect = 10.0 * (10f64.powf(1.71) + 10f64.powf(LOW.band_level_db(w2) / 10.0)).log10();
    assert_relative_eq!(level(w2), expect, epsilon = 1e-9);
    // 5 m: the ISO end value 17.1 dB held, plus the irregularity
    let expect = 10.0 * (10f64.powf(1.71) + 10f64.powf(LOW.band_level_db(7) / 10.0)).log10();
    assert_relative_eq!(level(7), expect, epsilon = 1e-9);
    // below 31.5 cm the acoustic roughness is unchanged (the irregularity is not held)
    for w in iso.index_range().1..SHORTEST_BAND {
        assert_relative_eq!(level(w), iso.level_held(w).0, epsilon = 1e-12);
    }
}

#[test]
fn unknown_name_lists_the_spectra() {
    assert_eq!(
        TrackIrregularity::from_name("irregularity", "german-low-disturbance").expect("ok"),
        LOW
    );
    match TrackIrregularity::from_name("irregularity", "chinese") {
        Err(RollingError::UnknownName { field, allowed, .. }) => {
            assert_eq!(field, "irregularity");
            assert!(allowed.contains("german-high-disturbance"));
        }
        other => panic!("expected UnknownName, got {other:?}"),
    }
}
