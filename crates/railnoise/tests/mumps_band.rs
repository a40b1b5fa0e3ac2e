//! MUMPS (feature `mumps`) on the FE chain's seed acoustic system of one band: the
//! level-0 air domain of the fixture (curved P2 tetrahedra, infinite elements of the
//! seed's order 10 on the arc) at the 1 kHz band, factorised by MUMPS on two MPI ranks
//! (`mpirun -np 2`, skipped when not installed) against faer's LU on one; and the
//! scenario key `acoustic_domain.solver` with and without the feature.

use railnoise::scenario::AcousticSolverChoice;
use railnoise::{Scenario, ScenarioError};

fn with_solver(value: &str) -> Result<Scenario, ScenarioError> {
    let text = Scenario::seed().to_toml_string().replace(
        "[acoustic_domain]\n",
        &format!("[acoustic_domain]\nsolver = \"{value}\"\n"),
    );
    assert!(
        text.contains("solver = "),
        "no [acoustic_domain] table in the seed's TOML"
    );
    Scenario::from_toml_str(&text, "test.toml")
}

#[test]
fn acoustic_domain_solver_is_read_and_faer_stays_the_default() {
    let seed = Scenario::seed();
    assert_eq!(seed.acoustic_domain.solver, AcousticSolverChoice::Faer);
    // the default is not written: the seed's text (and its stage hashes) are unchanged
    assert!(!seed.to_toml_string().contains("solver"));
    assert_eq!(
        with_solver("faer").unwrap().acoustic_domain.solver,
        AcousticSolverChoice::Faer
    );
    match with_solver("pardiso") {
        Err(ScenarioError::Parse { message, .. }) => {
            assert!(message.contains("mumps-out-of-core"), "{message}")
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    for (value, choice) in [
        ("mumps", AcousticSolverChoice::Mumps),
        ("mumps-out-of-core", AcousticSolverChoice::MumpsOutOfCore),
    ] {
        match with_solver(value) {
            Ok(s) if cfg!(feature = "mumps") => assert_eq!(s.acoustic_domain.solver, choice),
            Err(ScenarioError::UnknownChoice {
                key,
                value: v,
                allowed,
            }) if !cfg!(feature = "mumps") => {
                assert_eq!(
                    (key.as_str(), v.as_str()),
                    ("acoustic_domain.solver", value)
                );
                assert!(allowed.contains("--features mumps"), "{allowed}");
            }
            other => panic!("{value}: {other:?}"),
        }
    }
}

#[cfg(feature = "mumps")]
mod with_mumps {
    use railnoise::fe_chain::domain::{coarse_air, AirDomain, AirGeometry};
    use railnoise_core::{c64, Air};
    use railnoise_fem::{LinearSolver, MumpsRanks, Par, SolverBackend, SparseMatrix};

    const BAND_HZ: f64 = 1000.0;

    /// The band's system matrix and a deterministic right-hand side.
    fn band_system() -> (AirDomain, SparseMatrix<c64>, Vec<c64>) {
        let g = AirGeometry::fixture();
        let d = AirDomain::new(0, coarse_air().unwrap(), &g, Air::default(), 10, vec![]).unwrap();
        let h = d.model.harmonic(BAND_HZ).unwrap();
        let mut a = SparseMatrix::<c64>::zeros(d.model.pattern().clone());
        d.model.fill_system(&h, &mut a).unwrap();
        let b = (0..d.n_dofs())
            .map(|i| c64::new(((i * 37) % 101) as f64 / 101.0 - 0.5, ((i * 11) % 7) as f64))
            .collect();
        (d, a, b)
    }

    fn solve(s: &mut dyn LinearSolver<c64>, a: &SparseMatrix<c64>, b: &[c64]) -> Vec<c64> {
        s.analyse(a.pattern()).unwrap();
        s.factorise(a).unwrap();
        let mut x = b.to_vec();
        s.solve_in_place(&mut x).unwrap();
        x
    }

    #[test]
    fn mumps_on_two_ranks_matches_faer_on_the_seed_band_system() {
        let Some(out) =
            railnoise_fem::verification::mpirun_self("with_mumps::band_rank_worker", 2).unwrap()
        else {
            return;
        };
        assert_eq!(
            out.matches("band: ranks 2, MUMPS vs faer OK").count(),
            2,
            "{out}"
        );
    }

    /// Run by the test above under `mpirun`.
    #[test]
    #[ignore = "a worker started by mumps_on_two_ranks_matches_faer_on_the_seed_band_system"]
    fn band_rank_worker() {
        let (d, a, b) = band_system();
        let backend = SolverBackend::Mumps {
            out_of_core: false,
            ranks: MumpsRanks::All,
        };
        let x = solve(&mut *backend.complex_solver(Par::Seq).unwrap(), &a, &b);
        let y = solve(
            &mut *SolverBackend::FaerLu.complex_solver(Par::Seq).unwrap(),
            &a,
            &b,
        );
        let e: f64 = x
            .iter()
            .zip(&y)
            .map(|(p, q)| (p - q).norm_sqr())
            .sum::<f64>()
            / y.iter().map(|q| q.norm_sqr()).sum::<f64>();
        let e = e.sqrt();
        let (rank, size) = railnoise_fem::MumpsLu::<c64>::mpi_world().unwrap();
        assert!(e < 1e-10, "rank {rank}/{size}: {e:.2e}");
        println!(
        "rank {rank}: n = {} DOFs, {BAND_HZ} Hz, relative difference {e:.1e}; band: ranks {size}, MUMPS vs faer OK",
        d.n_dofs()
    );
    }
}
