//! The 2.5D track radiation of one band (issue 20): the seed's compact section about the
//! rail, the seed's 36 receivers (to 30 m), a synthetic decaying bending wave on the rail
//! (`railnoise::radiation_2p5d::rail_wave_profiles`, so no FE track is built), 8 P2
//! elements per wavelength at the band's upper edge. One iteration is one whole band:
//! mesh, assembly, the receivers' functionals, every solved κ (an LU each, rayon over κ)
//! and the interpolated inverse transform. The sizes are printed once before timing.

use criterion::{criterion_group, criterion_main, Criterion};
use railnoise::radiation_2p5d::{
    rail_wave_profiles, seed_track_spec, track_pressure_profiles, TrackRadiationOptions,
};
use railnoise_core::c64;
use std::hint::black_box;

fn band(c: &mut Criterion) {
    let s = railnoise::Scenario::seed();
    let spec = seed_track_spec(&s);
    let rec: Vec<[f64; 3]> = s
        .receivers
        .iter()
        .flat_map(|set| set.receivers.iter().map(|r| r.position()))
        .collect();
    let mut g = c.benchmark_group("radiation/2.5D track band");
    g.sample_size(10);
    // (centre, upper edge) of third-octave bands
    for (f, upper) in [(1000.0, 1122.0), (2500.0, 2818.0)] {
        let o = TrackRadiationOptions {
            elements_per_wavelength: 8.0 * upper / f,
            ..Default::default()
        };
        let src = || {
            // bending wave of the free rail ≈ 10 rad/m at 1 kHz, decaying 1 dB/m
            let beta = c64::new(10.0 * (f / 1000.0_f64).sqrt(), -0.115);
            vec![("rail".to_string(), rail_wave_profiles(&spec, 0.1, beta))]
        };
        let r = track_pressure_profiles(&spec, spec.length() / 2.0, f, src(), &rec, &o)
            .expect("2.5D band");
        eprintln!(
            "{f} Hz: {} DOFs, {} κ solved ({} in the quadrature), {:.2} s",
            r.ndof, r.n_kappa, r.n_kappa_quadrature, r.solve_s
        );
        g.bench_function(format!("{f} Hz"), |b| {
            b.iter(|| {
                black_box(
                    track_pressure_profiles(&spec, spec.length() / 2.0, f, src(), &rec, &o)
                        .unwrap(),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, band);
criterion_main!(benches);
