//! The pulsating-sphere verification case (P2 hex27 octant, infinite elements) with
//! MUMPS (feature `mumps`) against faer's LU: one analysis over three frequencies,
//! out-of-core, and two MPI ranks through `mpirun` (skipped when not installed).
#![cfg(feature = "mumps")]

use railnoise_core::{c64, Air, ExactSolution};
use railnoise_fem::{LinearSolver, MumpsRanks, Par, SolverBackend};
use railnoise_helmholtz::exact::{Harmonic, PulsatingSphere};
use railnoise_helmholtz::infinite::Envelope;
use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec};
use railnoise_helmholtz::sources::NormalVelocity;
use railnoise_helmholtz::verify::SOURCE_RADIUS;
use railnoise_mesh::generate::{cells_for_arc, spherical_shell, SphereSector};
use railnoise_mesh::CellType;

/// The octant model of `railnoise verify sphere` meshed for `ka_max` (λ/6, outer
/// radius 2a, infinite elements of order 3 on the outer sphere).
fn sphere_model(ka_max: f64) -> AcousticModel {
    let a = SOURCE_RADIUS;
    let r_out = 2.0 * a;
    let air = Air::default();
    let h = Harmonic::from_ka(&air, ka_max, a).unwrap();
    let size = (2.0 * std::f64::consts::PI / h.k.re / 6.0).min(0.5 * a);
    let n_radial = ((r_out - a) / size).ceil().max(1.0) as usize;
    let nq = cells_for_arc(r_out, std::f64::consts::FRAC_PI_2, size).unwrap();
    let mesh = spherical_shell(
        a,
        r_out,
        nq,
        n_radial,
        SphereSector::Octant,
        CellType::Hex27,
    )
    .unwrap();
    let spec = ModelSpec {
        air,
        absorption_np_per_m: 0.0,
        admittance: vec![],
        infinite: Some(InfiniteBoundary {
            face_set: "outer".into(),
            envelope: Envelope::Spherical { centre: [0.0; 3] },
            order: 3,
        }),
    };
    AcousticModel::new(fe_space_from_mesh(&mesh).unwrap(), spec).unwrap()
}

/// The pressure at ka with the exact sphere's normal velocity on the body, by `solver`.
fn solve(
    model: &AcousticModel,
    ka: f64,
    solver: &mut (impl LinearSolver<c64> + ?Sized),
) -> Vec<c64> {
    let a = SOURCE_RADIUS;
    let h = Harmonic::from_ka(&model.spec().air, ka, a).unwrap();
    let exact = PulsatingSphere::new([0.0; 3], a, h, c64::new(1e-3, 0.0)).unwrap();
    let omega_rho = h.omega * h.density;
    let velocity = NormalVelocity {
        face_set: "inner".into(),
        density: h.density,
        velocity: |x: [f64; 3], n: [f64; 3]| {
            let g = exact.gradient(x);
            -(g[0] * n[0] + g[1] * n[1] + g[2] * n[2]) / (c64::new(0.0, 1.0) * omega_rho)
        },
    };
    model
        .solve(h.frequency_hz(), &[&velocity], solver)
        .unwrap()
        .p
}

fn rel_diff(x: &[c64], y: &[c64]) -> f64 {
    let d: f64 = x.iter().zip(y).map(|(a, b)| (a - b).norm_sqr()).sum();
    let s: f64 = y.iter().map(|b| b.norm_sqr()).sum();
    (d / s).sqrt()
}

fn mumps(out_of_core: bool, ranks: MumpsRanks) -> SolverBackend {
    SolverBackend::Mumps { out_of_core, ranks }
}

#[test]
fn mumps_matches_faer_on_the_sphere_over_three_frequencies_and_out_of_core() {
    let model = sphere_model(2.0);
    let mut faer = model.analysed_solver(Par::rayon(0)).unwrap();
    let mut m = model
        .analysed_solver_with(Par::Seq, &mumps(false, MumpsRanks::This))
        .unwrap();
    let mut ooc = model
        .analysed_solver_with(Par::Seq, &mumps(true, MumpsRanks::This))
        .unwrap();
    assert_eq!(m.name(), "MUMPS LU");
    assert_eq!(ooc.name(), "MUMPS LU (out-of-core)");
    for ka in [1.0, 1.5, 2.0] {
        let p0 = solve(&model, ka, &mut faer);
        let e = rel_diff(&solve(&model, ka, &mut *m), &p0);
        assert!(e < 1e-10, "ka = {ka}: MUMPS vs faer {e:.2e}");
        let e = rel_diff(&solve(&model, ka, &mut ooc), &p0);
        assert!(e < 1e-10, "ka = {ka}: MUMPS out-of-core vs faer {e:.2e}");
    }
}

/// `mpirun -np 2` of [`sphere_rank_worker`]: the ranks share one system.
#[test]
fn two_mpi_ranks_match_faer_on_the_sphere() {
    let Some(out) = railnoise_fem::verification::mpirun_self("sphere_rank_worker", 2).unwrap()
    else {
        return;
    };
    assert_eq!(
        out.matches("sphere: ranks 2, MUMPS vs faer OK").count(),
        2,
        "{out}"
    );
}

/// Run by [`two_mpi_ranks_match_faer_on_the_sphere`] under `mpirun`.
#[test]
#[ignore = "a worker started by two_mpi_ranks_match_faer_on_the_sphere through mpirun"]
fn sphere_rank_worker() {
    let model = sphere_model(2.0);
    let mut m = model
        .analysed_solver_with(Par::Seq, &mumps(false, MumpsRanks::All))
        .unwrap();
    let mut faer = model.analysed_solver(Par::Seq).unwrap();
    let (rank, size) = railnoise_fem::MumpsLu::<c64>::mpi_world().unwrap();
    let e = rel_diff(&solve(&model, 2.0, &mut *m), &solve(&model, 2.0, &mut faer));
    assert!(e < 1e-10, "rank {rank}/{size}: {e:.2e}");
    println!(
        "rank {rank}: n = {}, sphere: ranks {size}, MUMPS vs faer OK",
        model.n_dofs()
    );
}
