//! The analytic rolling path: the seed scenario's band transfers (continuous Timoshenko track,
//! 18 bands × 32 frequencies, 36 receivers + pass-by) and one discrete-support solve.

use criterion::{criterion_group, criterion_main, Criterion};
use railnoise::pipeline::{rail_beam, rolling_model, support_per_fastener, Writer};
use railnoise::stages::run_rolling;
use railnoise::Scenario;
use railnoise_rolling::{DiscreteTrack, LoadPosition};
use std::hint::black_box;

fn rolling(c: &mut Criterion) {
    let s = Scenario::seed();
    c.bench_function("rolling/seed run_rolling (no files)", |b| {
        b.iter(|| {
            let mut w = Writer::new(None).expect("no folder");
            run_rolling(black_box(&s), std::path::Path::new("."), &mut w).expect("seed runs")
        })
    });
    let (m, _) = rolling_model(&s).expect("seed model");
    let bands = s.bands.band_set().expect("seed bands");
    c.bench_function("rolling/seed band transfers, no receivers", |b| {
        b.iter(|| {
            m.band_transfers(black_box(&bands), &[], None)
                .expect("runs")
        })
    });
    for n in [51usize, 101, 201] {
        let t = DiscreteTrack::new(
            rail_beam(&s),
            support_per_fastener(&s),
            0.65,
            n,
            LoadPosition::MidSpan,
        )
        .expect("valid track");
        c.bench_function(&format!("rolling/discrete track solve N = {n}"), |b| {
            b.iter(|| t.solve(black_box(1000.0)).expect("solves"))
        });
    }
}

criterion_group!(benches, rolling);
criterion_main!(benches);
