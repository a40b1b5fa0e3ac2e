//! Core vocabulary against its defining formulas.

use approx::assert_relative_eq;
use railnoise_core::{
    Air, Band, BandFraction, BandSet, CoreError, Quantity, ReceiverSet, Spectrum,
};

#[test]
fn third_octave_centres_and_edges_follow_iec_61260_1() {
    let g = 10f64.powf(0.3);
    let set = BandSet::from_indices(BandFraction::Third, -20, 13).unwrap();
    assert_eq!(set.len(), 34);
    for b in set.iter() {
        let fm = 1000.0 * g.powf(b.index as f64 / 3.0);
        assert_relative_eq!(b.centre_hz, fm, max_relative = 1e-9);
        assert_relative_eq!(
            b.centre_hz,
            1000.0 * 10f64.powf(b.index as f64 / 10.0),
            max_relative = 1e-9
        );
        assert_relative_eq!(b.lower_hz, fm * g.powf(-1.0 / 6.0), max_relative = 1e-9);
        assert_relative_eq!(b.upper_hz, fm * g.powf(1.0 / 6.0), max_relative = 1e-9);
        // Geometric centre, and contiguous bands.
        assert_relative_eq!((b.lower_hz * b.upper_hz).sqrt(), fm, max_relative = 1e-12);
        let next = Band::new(BandFraction::Third, b.index + 1);
        assert_relative_eq!(b.upper_hz, next.lower_hz, max_relative = 1e-12);
    }
}

#[test]
fn octave_centres_and_edges_follow_iec_61260_1() {
    let g = 10f64.powf(0.3);
    for x in -5..=4 {
        let b = Band::new(BandFraction::Octave, x);
        let fm = 1000.0 * g.powi(x);
        assert_relative_eq!(b.centre_hz, fm, max_relative = 1e-9);
        assert_relative_eq!(b.lower_hz, fm / g.sqrt(), max_relative = 1e-9);
        assert_relative_eq!(b.upper_hz, fm * g.sqrt(), max_relative = 1e-9);
    }
}

#[test]
fn band_labels_stay_short_at_the_extremes() {
    // 1 Hz … 20 kHz: the preferred numbers' own digits, never rounded to two decimals
    let labels: Vec<String> = BandSet::thirds(1.0, 20.0)
        .unwrap()
        .iter()
        .map(|b| b.label())
        .collect();
    assert_eq!(
        labels,
        ["1", "1.25", "1.6", "2", "2.5", "3.15", "4", "5", "6.3", "8", "10", "12.5", "16", "20"]
    );
    let third = |x: i32| Band::new(BandFraction::Third, x).label();
    // below 1 Hz (was "0.13" and "0.32")
    assert_eq!(third(-39), "0.125");
    assert_eq!(third(-35), "0.315");
    assert_eq!(third(-60), "0.001");
    // far outside: exponent form, not 20 digits
    assert_eq!(third(-61), "8e-4");
    assert_eq!(third(35), "3.15e6");
    assert_eq!(third(1000), "1e103");
    assert_eq!(Band::new(BandFraction::Octave, 12).label(), "4e6");
    for x in -400..400 {
        let l = third(x);
        assert!(l.len() <= 8, "band {x}: {l}");
    }
}

#[test]
fn nominal_labels_are_the_preferred_numbers() {
    let set = BandSet::thirds(25.0, 20000.0).unwrap();
    let labels: Vec<String> = set.iter().map(|b| b.label()).collect();
    let expected = [
        "25", "31.5", "40", "50", "63", "80", "100", "125", "160", "200", "250", "315", "400",
        "500", "630", "800", "1000", "1250", "1600", "2000", "2500", "3150", "4000", "5000",
        "6300", "8000", "10000", "12500", "16000", "20000",
    ];
    assert_eq!(labels, expected);
    let oct: Vec<String> = BandSet::octaves(31.5, 16000.0)
        .unwrap()
        .iter()
        .map(|b| b.label())
        .collect();
    assert_eq!(
        oct,
        ["31.5", "63", "125", "250", "500", "1000", "2000", "4000", "8000", "16000"]
    );
    // Nominal and exact centres differ by under 2.5 % (the standard's rounding).
    for b in set.iter() {
        assert!(
            (b.nominal_hz / b.centre_hz - 1.0).abs() < 0.025,
            "{}",
            b.label()
        );
    }
}

#[test]
fn seed_band_set_is_100_to_5000() {
    let s = BandSet::seed();
    assert_eq!(s, BandSet::thirds(100.0, 5000.0).unwrap());
    assert_eq!(s.len(), 18);
    assert_relative_eq!(s.lower_hz(), 89.125, max_relative = 1e-4);
    assert_relative_eq!(s.upper_hz(), 5623.4, max_relative = 1e-4);
}

#[test]
fn position_of_finds_the_band_at_and_near_edges() {
    let s = BandSet::seed();
    for (i, b) in s.iter().enumerate() {
        assert_eq!(s.position_of(b.centre_hz), Some(i));
        assert_eq!(s.position_of(b.lower_hz * (1.0 + 1e-12)), Some(i));
        assert_eq!(s.position_of(b.upper_hz * (1.0 - 1e-12)), Some(i));
    }
    assert_eq!(s.position_of(50.0), None);
    assert_eq!(s.position_of(f64::NAN), None);
    assert_eq!(s.position_of(-1.0), None);
}

#[test]
fn db_references_are_the_conventional_ones() {
    assert_eq!(Quantity::SoundPressure.reference(), 20e-6);
    assert_eq!(Quantity::SoundPower.reference(), 1e-12);
    assert_eq!(Quantity::Velocity.reference(), 1e-9);
    assert_eq!(Quantity::Acceleration.reference(), 1e-6);
    assert_eq!(Quantity::Roughness.reference(), 1e-6);
    assert_eq!(Quantity::Force.reference(), 1.0);
    // 1 Pa RMS is 93.98 dB; 1 W is 120 dB; amplitude √2 Pa is 1 Pa RMS.
    assert_relative_eq!(
        Quantity::SoundPressure.level_from_rms(1.0),
        93.9794,
        epsilon = 1e-4
    );
    assert_relative_eq!(
        Quantity::SoundPower.level_from_rms(1.0),
        120.0,
        epsilon = 1e-12
    );
    assert_relative_eq!(
        Quantity::SoundPressure.level_from_amplitude(2f64.sqrt()),
        Quantity::SoundPressure.level_from_rms(1.0),
        epsilon = 1e-12
    );
    for q in [
        Quantity::SoundPressure,
        Quantity::SoundPower,
        Quantity::Velocity,
    ] {
        let l = 73.2;
        assert_relative_eq!(
            q.level_from_energy(q.energy_from_level(l)),
            l,
            epsilon = 1e-12
        );
    }
}

#[test]
fn spectrum_energy_sum_and_shares() {
    let bands = BandSet::thirds(100.0, 125.0).unwrap();
    let a =
        Spectrum::from_levels(bands.clone(), Quantity::SoundPressure, vec![80.0, 70.0]).unwrap();
    let b = Spectrum::from_levels(
        bands.clone(),
        Quantity::SoundPressure,
        vec![80.0, f64::NEG_INFINITY],
    )
    .unwrap();
    let s = Spectrum::energy_sum(&[&a, &b]).unwrap();
    assert_relative_eq!(s.levels_db[0], 80.0 + 10.0 * 2f64.log10(), epsilon = 1e-12);
    assert_relative_eq!(s.levels_db[1], 70.0, epsilon = 1e-12);
    let overall = 10.0 * (10f64.powf(8.0) + 10f64.powf(7.0)).log10();
    assert_relative_eq!(a.overall_db(), overall, epsilon = 1e-12);
    let shares = Spectrum::shares_percent(&[&a, &b]).unwrap();
    assert_relative_eq!(shares[0][0], 50.0, epsilon = 1e-12);
    assert_relative_eq!(shares[0][1], 100.0, epsilon = 1e-12);
    assert_relative_eq!(shares[0][2] + shares[1][2], 100.0, epsilon = 1e-12);
}

#[test]
fn spectrum_errors_name_the_problem() {
    let bands = BandSet::thirds(100.0, 125.0).unwrap();
    let e = Spectrum::from_levels(bands.clone(), Quantity::SoundPressure, vec![1.0]).unwrap_err();
    assert!(matches!(
        e,
        CoreError::LengthMismatch {
            expected: 2,
            got: 1,
            ..
        }
    ));
    let e = Spectrum::from_levels(bands.clone(), Quantity::SoundPressure, vec![1.0, f64::NAN])
        .unwrap_err();
    assert!(matches!(e, CoreError::OutOfRange { ref field, .. } if field == "levels_db[1]"));
    let other = Spectrum::silent(
        BandSet::thirds(200.0, 250.0).unwrap(),
        Quantity::SoundPressure,
    );
    let a = Spectrum::silent(bands.clone(), Quantity::SoundPressure);
    assert!(matches!(
        Spectrum::energy_sum(&[&a, &other]),
        Err(CoreError::BandSetMismatch { .. })
    ));
    let w = Spectrum::silent(bands, Quantity::SoundPower);
    assert!(matches!(
        Spectrum::energy_sum(&[&a, &w]),
        Err(CoreError::QuantityMismatch { .. })
    ));
}

#[test]
fn band_range_errors() {
    assert!(matches!(
        BandSet::thirds(5000.0, 100.0),
        Err(CoreError::OutOfRange { .. })
    ));
    assert!(matches!(
        BandSet::thirds(-1.0, 100.0),
        Err(CoreError::OutOfRange { .. })
    ));
    assert!(matches!(
        BandSet::thirds(f64::NAN, 100.0),
        Err(CoreError::OutOfRange { .. })
    ));
    assert!(matches!(
        BandSet::thirds(105.0, 110.0),
        Err(CoreError::EmptyBandRange { .. })
    ));
    assert!(matches!(
        BandSet::from_indices(BandFraction::Third, 3, 1),
        Err(CoreError::OutOfRange { .. })
    ));
}

#[test]
fn air_and_wavenumbers() {
    let air = Air::default();
    air.validate().unwrap();
    assert_relative_eq!(
        air.wavenumber(340.0),
        2.0 * std::f64::consts::PI,
        epsilon = 1e-12
    );
    assert_relative_eq!(air.wavelength(5000.0), 0.068, epsilon = 1e-12);
    assert_relative_eq!(air.impedance(), 416.5, epsilon = 1e-9);
    // e^{-i k̃ r} decays outward under e^{+iωt}.
    let k = air.complex_wavenumber(1000.0, 0.01);
    let r = 100.0;
    let decay = (-railnoise_core::c64::i() * k * r).exp().norm();
    assert_relative_eq!(decay, (-0.01f64 * r).exp(), epsilon = 1e-12);
    let bad = Air {
        density: -1.0,
        ..Air::default()
    };
    assert!(
        matches!(bad.validate(), Err(CoreError::OutOfRange { ref field, .. }) if field == "air.density")
    );
}

#[test]
fn receiver_sets_have_the_right_geometry() {
    let arc = ReceiverSet::arc("arc", (0.0, 0.0), 2.5, &[0.0, 90.0, 180.0]).unwrap();
    assert_relative_eq!(arc.receivers[0].y, 2.5, epsilon = 1e-12);
    assert_relative_eq!(arc.receivers[1].z, 2.5, epsilon = 1e-12);
    assert_relative_eq!(arc.receivers[1].y, 0.0, epsilon = 1e-12);
    assert_relative_eq!(arc.receivers[2].y, -2.5, epsilon = 1e-12);
    let seed = ReceiverSet::seed();
    assert_eq!(seed[0].len(), 9);
    assert_eq!(seed[1].len(), 8);
    assert!(seed[0].receivers.iter().all(|r| r.y == 1.0));
    assert!(
        seed[0].receivers.iter().any(|r| r.z == 0.2)
            && seed[0].receivers.iter().any(|r| r.z == 1.2)
    );
    assert!(
        seed[1].receivers.iter().any(|r| r.y == 7.5)
            && seed[1].receivers.iter().any(|r| r.y == 30.0)
    );
    assert_eq!(seed[2].angles_deg.first(), Some(&0.0));
    assert_eq!(seed[2].angles_deg.last(), Some(&180.0));
    assert!(matches!(
        ReceiverSet::arc("a", (0.0, 0.0), 0.0, &[0.0]),
        Err(CoreError::OutOfRange { .. })
    ));
    assert!(matches!(
        ReceiverSet::vertical_line("v", 1.0, &[]),
        Err(CoreError::LengthMismatch { .. })
    ));
    assert!(matches!(
        ReceiverSet::lateral_line("l", 0.0, &[1.0, f64::INFINITY]),
        Err(CoreError::OutOfRange { .. })
    ));
}

#[test]
fn serde_round_trip_of_bands_and_receivers() {
    let s = BandSet::seed();
    let j = serde_json::to_string(&s).unwrap();
    assert_eq!(serde_json::from_str::<BandSet>(&j).unwrap(), s);
    let r = ReceiverSet::seed();
    let j = serde_json::to_string(&r).unwrap();
    assert_eq!(serde_json::from_str::<Vec<ReceiverSet>>(&j).unwrap(), r);
}
