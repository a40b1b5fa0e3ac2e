//! railnoise-structure: a 21-band harmonic sweep (one frequency per 1/3-octave
//! centre, 50 Hz – 5 kHz) of the seed's FE track and wheel at the CLI's
//! default resolution (`railnoise receptance rail|wheel`), by the Krylov
//! method with its model cached (criterion), and the Krylov model build of a
//! coarse wheel (criterion).
//!
//! `cargo bench -p railnoise-benches --bench structure`. The default models
//! take tens of seconds to assemble and reduce, too long for criterion's ten
//! samples: their DOFs, assembly and Krylov-build times are printed as
//! one-shot timings. With `RAILNOISE_BENCH_DIRECT=1` the bench also times the
//! direct method (one sparse complex LU per frequency) over the 21 bands for
//! the wheel, the smaller model (one shot, minutes).

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, BenchmarkId, Criterion};
use railnoise::Scenario;
use railnoise_structure::{
    ElasticMaterial, FastenerLayout, Foundation, HarmonicSolver, HarmonicSystem, SeedStructure,
    SlabLayer, SweepMethod, TrackParameters,
};

/// The 21 nominal 1/3-octave centres 50 Hz – 5 kHz (exact base-10 values).
fn band_centres() -> Vec<f64> {
    (-13..=7)
        .map(|k| 1000.0 * 10f64.powf(k as f64 / 10.0))
        .collect()
}

fn material(m: &railnoise::scenario::Material, name: &str) -> ElasticMaterial {
    ElasticMaterial::new(
        name,
        m.youngs_modulus,
        m.poisson_ratio,
        m.density,
        m.loss_factor,
    )
    .expect("seed material")
}

/// `railnoise receptance rail` with its defaults: the seed's slab track,
/// rail h 0.1 m, section 0.03 m, slab 0.3 m, the scenario's fastener springs.
fn default_track(sc: &Scenario) -> SeedStructure {
    let st = &sc.slab_track;
    let layer = |l: &railnoise::scenario::Layer, n: &str| SlabLayer {
        material: material(&l.material, n),
        width: l.width,
        thickness: l.thickness,
    };
    let p = TrackParameters {
        rail: material(&sc.rail.material, "rail"),
        fastener_stiffness: sc.fastener.stiffness,
        fastener_damping: sc.fastener.damping,
        spacing: sc.fastener.spacing,
        spans: st.spans as usize,
        foundation: Foundation::Slab {
            slab: layer(&st.slab, "slab"),
            mortar: layer(&st.mortar, "mortar"),
            base_plate: layer(&st.base_plate, "base_plate"),
        },
        element_size: 0.1,
        section_element_size: 0.03,
        slab_element_size: 0.3,
    };
    let layout = FastenerLayout::Springs(sc.fastener.springs as usize);
    SeedStructure::track_with_layout(&p, layout).expect("track model")
}

/// `railnoise receptance wheel` with its defaults (h 40 mm), or a coarser `h`.
fn wheel(sc: &Scenario, h: f64) -> SeedStructure {
    let n_theta = ((2.0 * std::f64::consts::PI * 0.46 / (2.0 * h)).ceil() as usize).clamp(24, 360);
    SeedStructure::wheel(
        material(&sc.wheel.material, "wheel"),
        sc.wheel.unsprung_mass,
        h,
        n_theta,
    )
    .expect("wheel model")
}

/// Build, print DOFs and the one-shot assembly / Krylov times.
fn prepared(name: &str, build: impl FnOnce() -> SeedStructure) -> SeedStructure {
    let t = Instant::now();
    let s = build();
    let t_asm = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let rom = s.krylov_model().expect("krylov").expect("krylov method");
    let t_rom = t.elapsed().as_secs_f64();
    println!(
        "structure one-shot: {name}: {} DOFs, model build (mesh, assembly, symbolic LU) {t_asm:.2} s, \
         Krylov model ({} vectors, real Cholesky + basis + projection) {t_rom:.2} s, rayon threads {}",
        s.n_dofs(),
        rom.size(),
        rayon::current_num_threads()
    );
    s
}

fn sweeps(c: &mut Criterion) {
    let sc = Scenario::seed();
    let f = band_centres();
    let models = [
        ("wheel", prepared("wheel (h 40 mm)", || wheel(&sc, 0.04))),
        (
            "track",
            prepared("track (slab, rail h 0.1 m)", || default_track(&sc)),
        ),
    ];
    let mut g = c.benchmark_group("structure/21-band sweep, Krylov (cached model)");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    for (name, s) in &models {
        g.bench_with_input(BenchmarkId::new(*name, s.n_dofs()), s, |b, s| {
            b.iter(|| black_box(s.point_receptance(&f, None, || {}).expect("sweep")))
        });
    }
    g.finish();
    if std::env::var("RAILNOISE_BENCH_DIRECT").is_ok_and(|v| v == "1") {
        let (_, w) = &models[0];
        let mut direct = wheel(&sc, 0.04);
        direct.method = SweepMethod::Direct;
        let t = Instant::now();
        let d = direct
            .point_receptance(&f, None, || {})
            .expect("direct sweep");
        let t_d = t.elapsed().as_secs_f64();
        let k = w.point_receptance(&f, None, || {}).expect("krylov sweep");
        let worst = d
            .points
            .iter()
            .zip(&k.points)
            .map(|(p, q)| (20.0 * (q.magnitude / p.magnitude).log10()).abs())
            .fold(0.0, f64::max);
        println!(
            "structure one-shot: wheel (h 40 mm) 21-band sweep, direct LU per frequency: {t_d:.1} s \
             ({} DOFs); Krylov vs direct max |ΔL| {worst:.3} dB",
            direct.n_dofs()
        );
    }
}

fn krylov_build(c: &mut Criterion) {
    let sc = Scenario::seed();
    let s = wheel(&sc, 0.08);
    let mut g = c.benchmark_group("structure/Krylov model build");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_with_input(BenchmarkId::new("wheel h 80 mm", s.n_dofs()), &s, |b, s| {
        b.iter(|| {
            s.clear_krylov_model();
            black_box(s.krylov_model().expect("krylov"))
        })
    });
    g.finish();
}

/// One direct harmonic solve (numeric factorisation + solve of the complex
/// symmetric K + iK_η + iωC − ω²M, symbolic analysis shared) of a coarse
/// wheel at 1 kHz: fem's LU against fem's LBLᵀ; prints their agreement.
fn harmonic_factorisation(c: &mut Criterion) {
    let sc = Scenario::seed();
    let s = wheel(&sc, 0.08);
    let f = s.unit_load().expect("unit load");
    let systems = [HarmonicSolver::Lu, HarmonicSolver::Lblt].map(|kind| {
        HarmonicSystem::with_solver(&s.assembled.matrices, kind).expect("harmonic system")
    });
    let solve = |sys: &HarmonicSystem| {
        let mut u = f.clone();
        sys.solve_in_place(1000.0, &mut u, railnoise_fem::Par::Seq)
            .expect("harmonic solve");
        u
    };
    let (lu, lblt) = (solve(&systems[0]), solve(&systems[1]));
    let scale = lu.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let diff = lu
        .iter()
        .zip(&lblt)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    println!(
        "structure one-shot: wheel h 80 mm at 1 kHz, {} DOFs: max |u_LBLT − u_LU| / max |u_LU| = {:.2e}",
        s.n_dofs(),
        diff / scale
    );
    let mut g = c.benchmark_group("structure/harmonic solve at 1 kHz, wheel h 80 mm");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, sys) in [("LU", &systems[0]), ("LBLT", &systems[1])] {
        g.bench_with_input(BenchmarkId::new(name, s.n_dofs()), sys, |b, sys| {
            b.iter(|| black_box(solve(sys)))
        });
    }
    g.finish();
}

criterion_group!(benches, krylov_build, harmonic_factorisation, sweeps);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
