//! Every error path returns its variant, never a panic.

use railnoise_structure::linalg::from_triplets;
use railnoise_structure::{NewmarkScheme, NewmarkSolver, Sdof, StructureError};

#[test]
fn newmark_rejects_bad_parameters() {
    assert!(matches!(
        NewmarkScheme::new(0.0, 0.5),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "newmark.beta"
    ));
    assert!(matches!(
        NewmarkScheme::new(0.25, f64::NAN),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "newmark.gamma"
    ));
    let one = from_triplets(1, &[(0, 0, 1.0)]).unwrap();
    let r = NewmarkSolver::new(
        &one,
        &one,
        &one,
        NewmarkScheme::default(),
        -1e-3,
        vec![0.0],
        vec![0.0],
        &[0.0],
    );
    assert!(
        matches!(r, Err(StructureError::OutOfRange { ref field, .. }) if field == "newmark.dt")
    );
    let r = NewmarkSolver::new(
        &one,
        &one,
        &one,
        NewmarkScheme::default(),
        1e-3,
        vec![0.0, 1.0],
        vec![0.0],
        &[0.0],
    );
    assert!(matches!(r, Err(StructureError::DimensionMismatch { .. })));
    let r = NewmarkSolver::new(
        &one,
        &one,
        &one,
        NewmarkScheme::default(),
        1e-3,
        vec![f64::NAN],
        vec![0.0],
        &[0.0],
    );
    assert!(matches!(r, Err(StructureError::OutOfRange { .. })));
}

#[test]
fn newmark_names_a_singular_mass() {
    let m = from_triplets(2, &[(0, 0, 1.0)]).unwrap();
    let k = from_triplets(2, &[(0, 0, 1.0), (1, 1, 1.0)]).unwrap();
    let c = from_triplets(2, &[]).unwrap();
    let r = NewmarkSolver::new(
        &m,
        &c,
        &k,
        NewmarkScheme::default(),
        1e-3,
        vec![0.0; 2],
        vec![0.0; 2],
        &[0.0; 2],
    );
    assert!(matches!(r, Err(StructureError::Singular { ref what, .. }) if what.contains("mass")));
}

#[test]
fn a_singular_factorisation_keeps_the_fem_error_as_its_source() {
    use railnoise_fem::FemError;
    // diag(1, 0): not positive definite
    let m = from_triplets(2, &[(0, 0, 1.0)]).unwrap();
    match railnoise_structure::linalg::spd_factor(&m, "mass matrix").err() {
        Some(StructureError::Singular {
            what,
            source: Some(fem),
            ..
        }) => {
            assert_eq!(what, "mass matrix");
            assert!(
                matches!(
                    *fem,
                    FemError::NotPositiveDefinite { .. } | FemError::SingularSystem { .. }
                ),
                "{fem:?}"
            );
        }
        other => panic!("expected Singular with a fem source, got {other:?}"),
    }
}

#[test]
fn sdof_rejects_bad_input() {
    assert!(matches!(
        Sdof::new(-1.0, 1.0, 0.0),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "mass"
    ));
    assert!(matches!(
        Sdof::new(1.0, 1.0, -0.1),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "damping_ratio"
    ));
    assert!(matches!(
        from_triplets(2, &[(2, 0, 1.0)]),
        Err(StructureError::BadIndex {
            index: 2,
            count: 2,
            ..
        })
    ));
}

#[test]
fn receptance_tables_and_track_parameters_reject_bad_input() {
    use railnoise_core::{c64, Receptance};
    use railnoise_structure::{log_frequencies, ReceptanceTable};
    assert!(matches!(
        log_frequencies(100.0, 50.0, 3),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "to_hz"
    ));
    assert!(matches!(
        log_frequencies(50.0, 5000.0, 0),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "per_band"
    ));
    let t = ReceptanceTable::new(
        "t",
        &[
            (100.0, c64::new(1e-9, -1e-10)),
            (200.0, c64::new(-1e-9, -1e-10)),
        ],
    )
    .unwrap();
    assert!(t.receptance(300.0).is_err());
    assert!(matches!(
        ReceptanceTable::new(
            "t",
            &[(200.0, c64::new(1.0, 0.0)), (100.0, c64::new(1.0, 0.0))]
        ),
        Err(StructureError::OutOfRange { .. })
    ));
    let rail =
        railnoise_structure::ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, 0.02).unwrap();
    let p = railnoise_structure::TrackParameters {
        rail,
        fastener_stiffness: 6e7,
        fastener_damping: 1e4,
        spacing: 0.65,
        spans: 7,
        foundation: railnoise_structure::Foundation::Rigid,
        element_size: 0.1,
        section_element_size: 0.03,
        slab_element_size: 0.3,
    };
    assert!(matches!(
        railnoise_structure::SeedStructure::track(&p),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "slab_track.spans"
    ));
    assert!(matches!(
        railnoise_structure::ElasticMaterial::new("slab", 3.57e10, 0.6, 2500.0, 0.02),
        Err(StructureError::OutOfRange { ref field, .. }) if field == "slab.poisson_ratio"
    ));
}

#[test]
fn receptance_table_interpolates_between_points() {
    use railnoise_core::{c64, Receptance};
    let a = c64::from_polar(2e-9, -0.5);
    let b = c64::from_polar(8e-9, -1.5);
    let t = railnoise_structure::ReceptanceTable::new("t", &[(100.0, a), (400.0, b)]).unwrap();
    let m = t.receptance(200.0).unwrap();
    // halfway in lg f: geometric mean of magnitudes, mean phase
    approx::assert_relative_eq!(m.norm(), 4e-9, max_relative = 1e-12);
    approx::assert_relative_eq!(m.arg(), -1.0, max_relative = 1e-12);
}
