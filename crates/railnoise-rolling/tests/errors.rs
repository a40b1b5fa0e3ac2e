//! Every error path of the rolling crate, matched by variant.

use railnoise_core::BandSet;
use railnoise_rolling::roughness::to_frequency_bands;
use railnoise_rolling::*;

#[test]
fn speed_must_be_positive() {
    let t = TableRoughness::cnossos_rail("iso3095-limit").unwrap();
    let bands = BandSet::seed();
    for v in [0.0, -10.0, f64::NAN] {
        let e = to_frequency_bands(&t, v, &bands, BandConversion::BandOverlap).unwrap_err();
        assert!(matches!(e, RollingError::NonPositiveSpeed { .. }), "{e}");
    }
}

#[test]
fn csv_errors_name_file_and_line() {
    let e = TableRoughness::from_csv_str("u", "u.csv", "wavelength_m,level_db\n0.1,3\n0.08,abc\n")
        .unwrap_err();
    match e {
        RollingError::RoughnessCsv {
            file,
            line,
            message,
        } => {
            assert_eq!(file, "u.csv");
            assert_eq!(line, 3);
            assert!(message.contains("abc"), "{message}");
        }
        other => panic!("{other}"),
    }
    let e = TableRoughness::from_csv_str("u", "u.csv", "lambda,L\n0.1,3\n").unwrap_err();
    assert!(
        matches!(e, RollingError::RoughnessCsv { line: 1, .. }),
        "{e}"
    );
    let e =
        TableRoughness::from_csv_str("u", "u.csv", "wavelength_m,level_db\n0.11,3\n").unwrap_err();
    assert!(
        matches!(e, RollingError::RoughnessCsv { line: 2, .. }),
        "{e}"
    );
    let e =
        TableRoughness::from_csv_str("u", "u.csv", "wavelength_m,level_db\n-0.1,3\n").unwrap_err();
    assert!(
        matches!(e, RollingError::RoughnessCsv { line: 2, .. }),
        "{e}"
    );
    let e = TableRoughness::from_csv_str("u", "u.csv", "wavelength_m,level_db\n0.1,3\n0.05,2\n")
        .unwrap_err();
    assert!(matches!(e, RollingError::RoughnessCsv { .. }), "gap: {e}");
    let e = TableRoughness::from_csv_str("u", "u.csv", "wavelength_m,level_db\n").unwrap_err();
    assert!(matches!(e, RollingError::EmptyRoughness { .. }), "{e}");
    // A missing file is an I/O error naming the file, with the OS error as its source.
    let e = TableRoughness::from_csv_file(std::path::Path::new("/nonexistent/r.csv")).unwrap_err();
    match &e {
        RollingError::Io { path, source } => {
            assert_eq!(path, "/nonexistent/r.csv");
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected Io, got {other}"),
    }
    assert!(std::error::Error::source(&e).is_some());
}

#[test]
fn unknown_table_names() {
    for e in [
        TableRoughness::cnossos_rail("smooth").unwrap_err(),
        TableRoughness::cnossos_wheel("smooth").unwrap_err(),
        TableRoughness::cnossos_contact_filter("1kN").unwrap_err(),
        cnossos::transfer_table("track", "ballast").unwrap_err(),
    ] {
        assert!(matches!(e, RollingError::UnknownName { .. }), "{e}");
    }
}

fn rail() -> RailBeam {
    RailBeam {
        youngs_modulus: 2.1e11,
        shear_modulus: 8.1e10,
        density: 7850.0,
        area: 7.745e-3,
        second_moment: 3.217e-5,
        shear_coefficient: 0.4,
        loss_factor: 0.02,
        mass_per_length: 60.64,
    }
}

fn pad() -> Support {
    Support {
        pad: Elastic {
            stiffness: 6e7,
            damping: 1e4,
            loss_factor: 0.0,
        },
        lower: None,
    }
}

#[test]
fn track_parameters_are_checked() {
    let bad = RailBeam {
        second_moment: -1.0,
        ..rail()
    };
    let e = ContinuousTrack::new(bad, pad(), BeamTheory::Timoshenko).unwrap_err();
    assert!(
        matches!(e, RollingError::OutOfRange { ref field, .. } if field == "rail.second_moment"),
        "{e}"
    );
    let bad = Support {
        pad: Elastic {
            stiffness: f64::NAN,
            damping: 0.0,
            loss_factor: 0.0,
        },
        lower: None,
    };
    let e = ContinuousTrack::new(rail(), bad, BeamTheory::Timoshenko).unwrap_err();
    assert!(
        matches!(e, RollingError::OutOfRange { ref field, .. } if field == "pad.stiffness"),
        "{e}"
    );
    let e = DiscreteTrack::new(rail(), pad(), 0.65, 1, LoadPosition::MidSpan).unwrap_err();
    assert!(
        matches!(e, RollingError::OutOfRange { ref field, .. } if field == "supports"),
        "{e}"
    );
    let e = DiscreteTrack::new(rail(), pad(), 0.0, 10, LoadPosition::MidSpan).unwrap_err();
    assert!(
        matches!(e, RollingError::OutOfRange { ref field, .. } if field == "support.spacing"),
        "{e}"
    );
    let t = ContinuousTrack::new(rail(), pad(), BeamTheory::Timoshenko).unwrap();
    for f in [0.0, -1.0, f64::INFINITY] {
        let e = t.waves(f).unwrap_err();
        assert!(matches!(e, RollingError::BadFrequency { .. }), "{e}");
    }
    let d = DiscreteTrack::new(rail(), pad(), 0.65, 10, LoadPosition::MidSpan).unwrap();
    assert!(matches!(
        d.solve(f64::NAN).unwrap_err(),
        RollingError::BadFrequency { .. }
    ));
}

#[test]
fn hertz_inputs_are_checked() {
    let ok = HertzInput {
        load: 70e3,
        wheel_radius: 0.46,
        wheel_transverse_radius: f64::INFINITY,
        rail_transverse_radius: 0.3,
        wheel_youngs_modulus: 2.06e11,
        wheel_poisson_ratio: 0.3,
        rail_youngs_modulus: 2.1e11,
        rail_poisson_ratio: 0.3,
    };
    for bad in [
        HertzInput { load: -1.0, ..ok },
        HertzInput {
            wheel_radius: 0.0,
            ..ok
        },
        HertzInput {
            rail_poisson_ratio: 0.6,
            ..ok
        },
        HertzInput {
            wheel_transverse_radius: -0.2,
            ..ok
        }, // concave tighter than the rail crown
        HertzInput {
            wheel_transverse_radius: 0.0,
            ..ok
        },
    ] {
        let e = hertz(&bad).unwrap_err();
        assert!(matches!(e, RollingError::OutOfRange { .. }), "{e}");
    }
}

#[test]
fn wheel_parameters_are_checked() {
    let mut modes = ModalWheel::default_920mm(2000.0).modes;
    modes[0].modal_mass = 0.0;
    let e = ModalWheel::new(2000.0, 0.46, 0.135, 0.12, modes).unwrap_err();
    assert!(
        matches!(e, RollingError::OutOfRange { ref field, .. } if field == "wheel.modes[0].modal_mass"),
        "{e}"
    );
    let e = ModalWheel::new(2000.0, 0.46, 0.135, 0.5, vec![]).unwrap_err();
    assert!(
        matches!(e, RollingError::OutOfRange { ref field, .. } if field == "wheel.hub_radius"),
        "{e}"
    );
}

#[test]
fn cnossos_bands_outside_the_table() {
    let bands = BandSet::thirds(20.0, 100.0).unwrap();
    let r = railnoise_core::Spectrum::from_levels(
        bands.clone(),
        railnoise_core::Quantity::Roughness,
        vec![0.0; bands.len()],
    )
    .unwrap();
    let e = cnossos::emission_from_roughness(&r, "monoblock-soft", "920mm", 4.0).unwrap_err();
    assert!(matches!(e, RollingError::BadFrequency { .. }), "{e}");
}

#[test]
fn radiation_arguments_are_checked() {
    let e = radiation::rail_radiation_efficiency(0.0).unwrap_err();
    assert!(matches!(e, RollingError::OutOfRange { .. }), "{e}");
}

#[test]
fn bessel_failure_is_reported() {
    // The Amos routines refuse arguments beyond their range; the error names the argument.
    match radiation::rail_radiation_efficiency(1e300) {
        Err(RollingError::Bessel { argument, .. }) => assert_eq!(argument, 1e300),
        Ok(v) => panic!("expected a Bessel error, got {v}"),
        Err(e) => panic!("{e}"),
    }
}
