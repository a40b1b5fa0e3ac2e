//! MUMPS backend (feature `mumps`): against faer's LU on complex Helmholtz
//! systems of the unit cube, analysis reuse over frequencies, out-of-core,
//! the symmetric mode, dmumps, two MPI ranks (through `mpirun`, when found)
//! and the error paths. Without the feature only the selection error is tested.

mod common;

use railnoise_fem::SolverBackend;

#[cfg(not(feature = "mumps"))]
#[test]
fn choosing_mumps_without_the_feature_names_the_option_and_the_feature() {
    let b = SolverBackend::Mumps {
        out_of_core: false,
        ranks: Default::default(),
    };
    assert!(!b.available());
    match b.complex_solver(railnoise_fem::Par::Seq) {
        Err(railnoise_fem::FemError::FeatureDisabled {
            option,
            value,
            feature,
            how,
        }) => {
            assert_eq!((option.as_str(), value.as_str()), ("solver", "mumps"));
            assert_eq!(feature, "mumps");
            assert!(how.contains("libmumps-dev") && how.contains("--features mumps"));
        }
        other => panic!(
            "expected FeatureDisabled, got {:?}",
            other.map(|s| s.name())
        ),
    }
    assert!(SolverBackend::FaerLu
        .complex_solver(railnoise_fem::Par::Seq)
        .is_ok());
}

#[test]
fn solver_backend_reads_from_configuration() {
    let b: SolverBackend =
        serde_json::from_str(r#"{"backend": "mumps", "out_of_core": true}"#).unwrap();
    assert_eq!(
        b,
        SolverBackend::Mumps {
            out_of_core: true,
            ranks: railnoise_fem::MumpsRanks::This
        }
    );
    let f: SolverBackend = serde_json::from_str(r#"{"backend": "faer_lu"}"#).unwrap();
    assert_eq!(f, SolverBackend::FaerLu);
    assert_eq!(SolverBackend::default(), SolverBackend::FaerLu);
    assert!(serde_json::from_str::<SolverBackend>(r#"{"backend": "pardiso"}"#).is_err());
}

#[cfg(feature = "mumps")]
mod with_mumps {
    use super::common::{unit_cube, Family};
    use railnoise_fem::verification::ImpedanceCube;
    use railnoise_fem::{
        c64, Assembler, BodyLoad, Constraints, FemError, Laplace, LinearSolver, MumpsLu,
        MumpsOptions, MumpsRanks, Par, SolverBackend, SparseCholesky, SparseLu, SparseMatrix,
    };

    fn cube(n: usize) -> ImpedanceCube {
        ImpedanceCube::new(n).unwrap()
    }

    fn rel_diff(x: &[c64], y: &[c64]) -> f64 {
        let d: f64 = x.iter().zip(y).map(|(a, b)| (a - b).norm_sqr()).sum();
        let s: f64 = y.iter().map(|b| b.norm_sqr()).sum();
        (d / s).sqrt()
    }

    fn faer_solution(a: &SparseMatrix<c64>, b: &[c64], n_rhs: usize) -> Vec<c64> {
        let mut lu = SparseLu::<c64>::new().with_parallelism(Par::Seq);
        lu.analyse(a.pattern()).unwrap();
        lu.factorise(a).unwrap();
        let mut x = b.to_vec();
        lu.solve_many_in_place(&mut x, n_rhs).unwrap();
        x
    }

    #[test]
    fn mumps_lu_matches_faer_over_three_frequencies_with_one_analysis() {
        let c = cube(4);
        let mut mumps = MumpsLu::<c64>::new();
        mumps.analyse(c.pattern()).unwrap();
        let analysis = mumps.stats();
        assert_eq!(analysis.n, c.n());
        assert!(analysis.nnz_factor.unwrap() >= c.k.nnz());
        let b = c.rhs(3);
        for (kw, skew) in [(2.0, false), (5.0, true), (8.0, false)] {
            let a = c.system(kw, skew).unwrap();
            mumps.factorise(&a).unwrap();
            let mut x = b.clone();
            mumps.solve_many_in_place(&mut x, 3).unwrap();
            let e = rel_diff(&x, &faer_solution(&a, &b, 3));
            assert!(e < 1e-10, "k = {kw}: MUMPS vs faer {e:.2e}");
            // the analysis of the first call serves every frequency
            assert_eq!(mumps.stats().analyse_s, analysis.analyse_s);
            assert!(mumps.infog(29) != 0, "INFOG(29): entries in the factors");
        }
        assert_eq!(mumps.name(), "MUMPS LU");
    }

    #[test]
    fn out_of_core_and_symmetric_modes_give_the_same_answer() {
        let c = cube(4);
        let a = c.system(6.0, false).unwrap();
        let b = c.rhs(2);
        let reference = faer_solution(&a, &b, 2);
        let dir = std::env::temp_dir().join(format!("railnoise-mumps-ooc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (ooc, symmetric) in [(true, false), (false, true), (true, true)] {
            let mut s = MumpsLu::<c64>::with_options(MumpsOptions {
                out_of_core: ooc,
                ooc_tmpdir: Some(dir.clone()),
                symmetric,
                ..Default::default()
            });
            s.analyse(c.pattern()).unwrap();
            s.factorise(&a).unwrap();
            let mut x = b.clone();
            s.solve_many_in_place(&mut x, 2).unwrap();
            let e = rel_diff(&x, &reference);
            assert!(e < 1e-10, "ooc {ooc}, symmetric {symmetric}: {e:.2e}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn symmetric_mode_refuses_an_unsymmetric_matrix() {
        let c = cube(2);
        let mut s = MumpsLu::<c64>::with_options(MumpsOptions {
            symmetric: true,
            ..Default::default()
        });
        s.analyse(c.pattern()).unwrap();
        match s.factorise(&c.system(3.0, true).unwrap()) {
            Err(FemError::OutOfRange { field, value, .. }) => {
                assert!(field.contains("symmetric"), "{field}");
                assert!(value > 1e-3, "{value}");
            }
            other => panic!("expected OutOfRange, got {other:?}"),
        }
    }

    #[test]
    fn dmumps_matches_faer_cholesky_on_a_dirichlet_poisson_problem() {
        let space = unit_cube(5, Family::Hex, 1);
        let asm = Assembler::new(&space).unwrap();
        let mut k = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
        let mut f = asm
            .vector(
                &space,
                &BodyLoad {
                    f: |x: [f64; 3]| 1.0 + x[0],
                    extra_degree: 1,
                },
            )
            .unwrap();
        let mut cons = Constraints::new();
        for n in space.face_set_nodes("boundary").unwrap() {
            cons.add_dirichlet(space.dof(n, 0), 0.0).unwrap();
        }
        cons.apply(&mut k, &mut [&mut f]).unwrap();
        let mut chol = SparseCholesky::new();
        chol.analyse(asm.pattern()).unwrap();
        chol.factorise(&k).unwrap();
        let mut x0 = f.clone();
        chol.solve_in_place(&mut x0).unwrap();
        let mut s = MumpsLu::<f64>::new();
        s.analyse(asm.pattern()).unwrap();
        s.factorise(&k).unwrap();
        let mut x = f.clone();
        s.solve_in_place(&mut x).unwrap();
        let d = x
            .iter()
            .zip(&x0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let m = x0.iter().map(|a| a.abs()).fold(0.0, f64::max);
        assert!(d / m < 1e-12, "{:.2e}", d / m);
    }

    #[test]
    fn errors_map_to_fem_error_variants() {
        let c = cube(2);
        let mut s = MumpsLu::<c64>::new();
        let a = c.system(3.0, false).unwrap();
        assert!(matches!(
            s.factorise(&a),
            Err(FemError::PatternMismatch { .. })
        ));
        s.analyse(c.pattern()).unwrap();
        let mut b = vec![c64::new(1.0, 0.0); c.n()];
        assert!(matches!(
            s.solve_in_place(&mut b),
            Err(FemError::NotFactorised)
        ));
        // DOF 0 decoupled with a zero diagonal: a zero pivot, MUMPS's INFOG(1) = −10
        let mut singular = a.clone();
        let p = c.pattern().clone();
        for j in 0..p.n() {
            for (q, &i) in p.column(j).iter().enumerate() {
                if i == 0 || j == 0 {
                    singular.values_mut()[p.col_ptr()[j] + q] = c64::new(0.0, 0.0);
                }
            }
        }
        match s.factorise(&singular) {
            Err(FemError::SingularSystem { n, detail }) => {
                assert_eq!(n, c.n());
                assert!(detail.contains("-10"), "{detail}");
            }
            other => panic!("expected SingularSystem, got {other:?}"),
        }
        // a zero matrix delays every pivot: the workspace runs out even after the retry
        let zero = SparseMatrix::<c64>::zeros(c.pattern().clone());
        match s.factorise(&zero) {
            Err(FemError::Mumps { code, .. }) => assert!(matches!(code, -9 | -8), "{code}"),
            Err(FemError::SingularSystem { .. }) => {}
            other => panic!("expected a MUMPS error, got {other:?}"),
        }
        s.factorise(&a).unwrap();
        let mut short = vec![c64::new(1.0, 0.0); c.n() - 1];
        assert!(matches!(
            s.solve_in_place(&mut short),
            Err(FemError::SizeMismatch { .. })
        ));
        // an out-of-core directory longer than MUMPS's 255 bytes is named
        let mut long = MumpsLu::<c64>::with_options(MumpsOptions {
            out_of_core: true,
            ooc_tmpdir: Some(std::path::PathBuf::from(
                "/tmp/".to_string() + &"d".repeat(300),
            )),
            ..Default::default()
        });
        match long.analyse(c.pattern()) {
            Err(FemError::OutOfRange { field, value, .. }) => {
                assert!(field.contains("ooc_tmpdir"), "{field}");
                assert_eq!(value, 305.0);
            }
            other => panic!("expected OutOfRange, got {other:?}"),
        }
        // a missing out-of-core directory fails in the factorisation with MUMPS's code
        let mut missing = MumpsLu::<c64>::with_options(MumpsOptions {
            out_of_core: true,
            ooc_tmpdir: Some("/nonexistent/railnoise-ooc".into()),
            ..Default::default()
        });
        missing.analyse(c.pattern()).unwrap();
        match missing.factorise(&a) {
            Err(FemError::Mumps { code, meaning, .. }) => {
                assert_eq!(code, -90, "{meaning}");
                assert!(meaning.contains("out-of-core"));
            }
            other => panic!("expected Mumps -90, got {other:?}"),
        }
    }

    #[test]
    fn solver_backend_builds_a_working_mumps_solver() {
        let c = cube(2);
        let a = c.system(4.0, true).unwrap();
        let b = c.rhs(1);
        let mut s = SolverBackend::Mumps {
            out_of_core: false,
            ranks: Default::default(),
        }
        .complex_solver(Par::Seq)
        .unwrap();
        s.analyse(c.pattern()).unwrap();
        s.factorise(&a).unwrap();
        let mut x = b.clone();
        s.solve_in_place(&mut x).unwrap();
        assert!(rel_diff(&x, &faer_solution(&a, &b, 1)) < 1e-10);
        assert_eq!(s.name(), "MUMPS LU");
    }

    /// `mpirun -np 2` of [`rank_worker`]: both ranks share one system (distributed
    /// assembled input); skipped with a note when `mpirun` is not installed.
    #[test]
    fn two_mpi_ranks_match_faer() {
        let Some(out) =
            railnoise_fem::verification::mpirun_self("with_mumps::rank_worker", 2).unwrap()
        else {
            return;
        };
        assert!(out.contains("ranks 2,"), "{out}");
        assert_eq!(out.matches("MUMPS vs faer OK").count(), 2, "{out}");
    }

    /// Run by [`two_mpi_ranks_match_faer`] under `mpirun` (on one rank when run alone).
    #[test]
    #[ignore = "a worker started by two_mpi_ranks_match_faer through mpirun"]
    fn rank_worker() {
        let (rank, size) = MumpsLu::<c64>::mpi_world().unwrap();
        let c = cube(3);
        let mut s = MumpsLu::<c64>::with_options(MumpsOptions {
            ranks: MumpsRanks::All,
            ..Default::default()
        });
        s.analyse(c.pattern()).unwrap();
        assert_eq!(s.ranks(), (rank, size));
        for (kw, skew) in [(3.0, false), (7.0, true)] {
            let a = c.system(kw, skew).unwrap();
            s.factorise(&a).unwrap();
            let b = c.rhs(2);
            let mut x = b.clone();
            s.solve_many_in_place(&mut x, 2).unwrap();
            // every rank has the solution
            let e = rel_diff(&x, &faer_solution(&a, &b, 2));
            assert!(e < 1e-10, "rank {rank}/{size}, k = {kw}: {e:.2e}");
        }
        println!("rank {rank}: ranks {size}, MUMPS vs faer OK");
    }
}
