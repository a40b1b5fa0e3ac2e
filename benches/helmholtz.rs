//! Acoustic solver against the NGSolve peer (issue 5): pulsating sphere
//! a = 0.5 m, FE shell to 1.0 m, ka = 2. The peer (NGSolve 6.2, radial PML,
//! UMFPACK) reaches 4.5e-3 relative L2 error with P2 and 61k DOFs in 13.3 s of
//! solve time, and stalls at 3.0e-3 with P3 in 127 s.
//!
//! Each benchmark is one whole `railnoise verify sphere` run (mesh, assembly,
//! analysis, factorisation, solve, error evaluation); the error it reaches is
//! printed once before timing.

use criterion::{criterion_group, criterion_main, Criterion};
use railnoise_helmholtz::verify::{run, Case, CellShape, VerifyOptions};
use std::hint::black_box;

fn configs() -> Vec<(&'static str, VerifyOptions)> {
    let base = VerifyOptions {
        ka: 2.0,
        outer_radius: 2.0,
        ..Default::default()
    };
    vec![
        (
            "Q2 hex octant, 3 el/λ, IE 1",
            VerifyOptions {
                elements_per_wavelength: 3.0,
                ..base
            },
        ),
        (
            "Q2 hex octant, 6 el/λ, IE 1",
            VerifyOptions {
                elements_per_wavelength: 6.0,
                ..base
            },
        ),
        (
            "Q2 hex full sphere, 3 el/λ, IE 1",
            VerifyOptions {
                elements_per_wavelength: 3.0,
                full: true,
                ..base
            },
        ),
        (
            "P2 tet full sphere, 4 el/λ, IE 1",
            VerifyOptions {
                elements_per_wavelength: 4.0,
                full: true,
                cell: CellShape::Tet,
                ..base
            },
        ),
    ]
}

fn sphere(c: &mut Criterion) {
    let mut g = c.benchmark_group("helmholtz/pulsating sphere ka 2");
    g.sample_size(10);
    for (name, o) in configs() {
        let r = run(Case::Sphere, &o).expect("verification run");
        eprintln!(
            "{name}: {} DOFs, rel. L2 error {:.3e}, receivers {:.3e}, assemble {:.3} s, solve {:.3} s",
            r.ndof, r.rel_l2_error, r.max_rel_error_at_receivers, r.assemble_s, r.solve_s
        );
        g.bench_function(name, |b| {
            b.iter(|| run(Case::Sphere, black_box(&o)).expect("run"))
        });
    }
    g.finish();
}

/// Receiver location in the FE space (the receivers, field samples and point sources of every
/// acoustic solve): index the cells of a P2 tet sphere shell (a = 0.5 m to 1 m, 16 cells per
/// quarter circle, 4 radial layers), then locate 10 000 points spread through the shell.
/// Measured against the bucket grid it replaced (same run conditions, release, 2 shared
/// cores at load 18): indexing 87 vs 90 ms, locating 1.49 s vs 0.87 s (−42 %).
fn locate(c: &mut Criterion) {
    use railnoise_helmholtz::model::fe_space_from_mesh;
    use railnoise_helmholtz::PointLocator;
    use railnoise_mesh::generate::{spherical_shell, SphereSector};
    use railnoise_mesh::CellType;
    let mesh = spherical_shell(0.5, 1.0, 16, 4, SphereSector::Full, CellType::Tet10)
        .expect("sphere shell mesh");
    let space = fe_space_from_mesh(&mesh).expect("P2 space");
    // points on a golden-angle spiral at radii 0.55..0.95 m
    let points: Vec<[f64; 3]> = (0..10_000)
        .map(|i| {
            let t = (i as f64 + 0.5) / 10_000.0;
            let z = 1.0 - 2.0 * t;
            let phi = i as f64 * 2.399_963_229_728_653;
            let r = 0.55 + 0.4 * ((i * 7919) % 10_000) as f64 / 10_000.0;
            let s = (1.0 - z * z).sqrt();
            [r * s * phi.cos(), r * s * phi.sin(), r * z]
        })
        .collect();
    let mut g = c.benchmark_group("helmholtz/locate");
    g.sample_size(10);
    g.bench_function("index P2 tet shell", |b| {
        b.iter(|| black_box(PointLocator::new(&space).expect("locator")))
    });
    let loc = PointLocator::new(&space).expect("locator");
    let found = points
        .iter()
        .filter(|&&x| loc.locate(&space, x).is_some())
        .count();
    eprintln!(
        "{} cells; located {found} of {} points",
        mesh.n_cells(),
        points.len()
    );
    g.bench_function("locate 10k points", |b| {
        b.iter(|| {
            points
                .iter()
                .filter(|&&x| loc.locate(&space, black_box(x)).is_some())
                .count()
        })
    });
    g.finish();
}

criterion_group!(benches, sphere, locate);
criterion_main!(benches);
