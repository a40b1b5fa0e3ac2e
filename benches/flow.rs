//! Flow solver throughput: one RK3 step of the 32³, 64³ and 128³ Taylor–Green vortex
//! (3 Poisson solves per step), and one 64³ periodic Poisson solve.
//!
//! Throughput is reported in cells (cell-steps per second = 262 144 × steps/s).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use railnoise_flow::cases;

fn taylor_green_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("flow");
    group.sample_size(20);
    for n in [32usize, 64, 128] {
        let mut s = cases::taylor_green_3d(n, 1600.0, 0.01).expect("valid case");
        group.throughput(Throughput::Elements((n * n * n) as u64));
        group.bench_function(format!("tgv {n}^3 rk3 step"), |b| {
            b.iter(|| s.step().expect("stable"))
        });
    }
    let mut s = cases::taylor_green_3d(64, 1600.0, 0.01).expect("valid case");
    let len = 64 * 64 * 64;
    let rhs: Vec<f64> = (0..len).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut p = railnoise_flow::PoissonSolver::new(
        s.grid(),
        [[railnoise_flow::PressureBc::Periodic; 2]; 3],
    )
    .expect("plan");
    let mut out = vec![0.0; len];
    group.throughput(Throughput::Elements(len as u64));
    group.bench_function("poisson 64^3 periodic solve", |b| {
        b.iter(|| p.solve(&rhs, &mut out).expect("sizes"))
    });
    s.step().expect("stable");
    group.finish();
}

criterion_group!(benches, taylor_green_step);
criterion_main!(benches);
