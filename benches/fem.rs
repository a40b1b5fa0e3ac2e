//! railnoise-fem: assembly throughput (cells/s) for P1 and P2 tetrahedra and
//! Q2 hexahedra, and factorisation / solve time of the complex-symmetric 3-D
//! Helmholtz matrix K − k²M (P2 tetrahedra on the unit cube) against DOFs, by
//! faer's sparse LU and by the symmetric LBLᵀ of [`SparseLblt`], each with
//! faer's ordering (COLAMD / AMD), the pure-Rust nested dissection and (with
//! `--features metis`) METIS.
//!
//! `cargo bench -p railnoise-benches --bench fem`. With
//! `RAILNOISE_BENCH_SCALING=1` the bench also prints one-shot timings and
//! fills for larger systems (up to `RAILNOISE_BENCH_MAX_DOFS`, default
//! 2.2e5; the LU only up to `RAILNOISE_BENCH_LU_MAX_DOFS`, faer's orderings
//! only up to `RAILNOISE_BENCH_FAER_MAX_DOFS`, both default 6e4; orderings
//! from `RAILNOISE_BENCH_ORDERINGS`, e.g. `faer,nd,metis`) with the fitted
//! growth exponents, since criterion's ten samples would take too long.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use railnoise_fem::verification::cube_space;
use railnoise_fem::{
    c64, Assembler, CellType, FeSpace, FillOrdering, Laplace, LinearSolver, Mass, SparseLblt,
    SparseLu, SparseMatrix,
};

fn assembly(c: &mut Criterion) {
    let mut g = c.benchmark_group("fem/assemble stiffness+mass");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    for (et, n) in [
        (CellType::Tet4, 16),
        (CellType::Tet10, 10),
        (CellType::Hex20, 14),
        (CellType::Hex27, 14),
    ] {
        let space = cube_space(et, n, 0.0).expect("mesh");
        let asm = Assembler::new(&space).expect("pattern");
        g.throughput(Throughput::Elements(space.n_cells() as u64));
        g.bench_with_input(
            BenchmarkId::new(et.name(), space.n_cells()),
            &space,
            |b, s| {
                let mut k: SparseMatrix<f64> = asm.zero_matrix();
                let mut m: SparseMatrix<f64> = asm.zero_matrix();
                b.iter(|| {
                    k.set_zero();
                    m.set_zero();
                    asm.add_matrix(s, &Laplace { coefficient: 1.0 }, &mut k)
                        .expect("K");
                    asm.add_matrix(s, &Mass { coefficient: 1.0 }, &mut m)
                        .expect("M");
                    black_box(k.values()[0] + m.values()[0])
                })
            },
        );
    }
    g.finish();
}

/// K, M and the pattern for P2 tets with `n` cubes per side.
fn helmholtz_system(n: usize) -> (FeSpace, Assembler, SparseMatrix<c64>) {
    let space = cube_space(CellType::Tet10, n, 0.0).expect("mesh");
    let asm = Assembler::new(&space).expect("pattern");
    let k = asm
        .matrix(&space, &Laplace { coefficient: 1.0 })
        .expect("K");
    let m = asm.matrix(&space, &Mass { coefficient: 1.0 }).expect("M");
    let mut a = asm.zero_matrix::<c64>();
    let k2 = c64::new(100.0, 1.0);
    a.set_linear_combination(&[(c64::new(1.0, 0.0), &k), (-k2, &m)])
        .expect("A");
    (space, asm, a)
}

fn factorisation(c: &mut Criterion) {
    let mut g = c.benchmark_group("fem/helmholtz P2 tet");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for n in [11usize, 14] {
        let (space, asm, a) = helmholtz_system(n);
        let dofs = space.n_dofs();
        let rhs: Vec<c64> = (0..dofs).map(|i| c64::new(1.0, (i % 7) as f64)).collect();
        for o in bench_orderings() {
            let tag = match o {
                FillOrdering::Faer => "amd",
                FillOrdering::NestedDissection => "nd",
                FillOrdering::Metis => "metis",
                other => other.name(),
            };
            let mut ld = SparseLblt::<c64>::new().with_probe(None).with_ordering(o);
            ld.analyse(asm.pattern()).expect("analyse");
            g.bench_with_input(
                BenchmarkId::new(format!("lblt {tag} factorise"), dofs),
                &a,
                |b, a| b.iter(|| ld.factorise(a).expect("factorise")),
            );
            ld.factorise(&a).expect("factorise");
            g.bench_with_input(
                BenchmarkId::new(format!("lblt {tag} solve"), dofs),
                &rhs,
                |b, rhs| {
                    b.iter(|| {
                        let mut x = rhs.clone();
                        ld.solve_in_place(&mut x).expect("solve");
                        black_box(x[0])
                    })
                },
            );
            if n == 11 {
                let tag = if o == FillOrdering::Faer {
                    "colamd"
                } else {
                    tag
                };
                let mut lu = SparseLu::<c64>::new().with_probe(None).with_ordering(o);
                lu.analyse(asm.pattern()).expect("analyse");
                g.bench_with_input(
                    BenchmarkId::new(format!("lu {tag} factorise"), dofs),
                    &a,
                    |b, a| b.iter(|| lu.factorise(a).expect("factorise")),
                );
                lu.factorise(&a).expect("factorise");
                g.bench_with_input(
                    BenchmarkId::new(format!("lu {tag} solve"), dofs),
                    &rhs,
                    |b, rhs| {
                        b.iter(|| {
                            let mut x = rhs.clone();
                            lu.solve_in_place(&mut x).expect("solve");
                            black_box(x[0])
                        })
                    },
                );
            }
        }
    }
    g.finish();
}

/// (dofs, factorise s, solve s, fill).
type Point = (f64, f64, f64, f64);

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The orderings named in `RAILNOISE_BENCH_ORDERINGS` (comma-separated
/// `faer`, `nd`, `metis`; default `faer,nd`, plus `metis` when built with
/// the `metis` feature).
fn bench_orderings() -> Vec<FillOrdering> {
    let default = if cfg!(feature = "metis") {
        "faer,nd,metis"
    } else {
        "faer,nd"
    };
    let list = std::env::var("RAILNOISE_BENCH_ORDERINGS").unwrap_or_else(|_| default.into());
    list.split(',')
        .filter_map(|k| match k.trim() {
            "faer" => Some(FillOrdering::Faer),
            "nd" => Some(FillOrdering::NestedDissection),
            "metis" => Some(FillOrdering::Metis),
            _ => None,
        })
        .collect()
}

fn key(o: FillOrdering) -> &'static str {
    match o {
        FillOrdering::Faer => "faer (AMD / COLAMD)",
        FillOrdering::NestedDissection => "nested dissection",
        other => other.name(),
    }
}

fn fit(pts: &[Point], f: &dyn Fn(&Point) -> f64) -> f64 {
    let n = pts.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for p in pts {
        let (x, y) = (p.0.ln(), f(p).ln());
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}

/// Analyse, factorise and solve once; (analyse s, factorise s, solve s, fill, x).
fn one_shot(
    solver: &mut dyn LinearSolver<c64>,
    asm: &Assembler,
    a: &SparseMatrix<c64>,
    rhs: &[c64],
) -> (f64, f64, f64, usize, Vec<c64>) {
    let t = Instant::now();
    solver.analyse(asm.pattern()).expect("analyse");
    let t_a = t.elapsed().as_secs_f64();
    let t = Instant::now();
    solver.factorise(a).expect("factorise");
    let t_f = t.elapsed().as_secs_f64();
    let mut x = rhs.to_vec();
    let t = Instant::now();
    solver.solve_in_place(&mut x).expect("solve");
    let t_s = t.elapsed().as_secs_f64();
    (t_a, t_f, t_s, solver.stats().nnz_factor.unwrap_or(0), x)
}

/// One-shot timings for larger systems, per solver and fill-reducing
/// ordering, with least-squares growth exponents.
fn scaling() {
    if std::env::var("RAILNOISE_BENCH_SCALING").map_or(true, |v| v != "1") {
        return;
    }
    let max = env_usize("RAILNOISE_BENCH_MAX_DOFS", 220_000);
    let lu_max = env_usize("RAILNOISE_BENCH_LU_MAX_DOFS", 60_000);
    let faer_max = env_usize("RAILNOISE_BENCH_FAER_MAX_DOFS", 60_000);
    let orderings = bench_orderings();
    println!(
        "\nfem scaling: P2 tets, complex Helmholtz K - (100 - i) M, rayon threads = {}",
        rayon::current_num_threads()
    );
    println!(
        "| dofs | nnz(A) | solver | ordering | fill nnz(L) | analyse s | factorise s | solve s \
         | max rel. diff |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut series: Vec<(String, Vec<Point>)> = Vec::new();
    let mut push = |name: String, p: Point| match series.iter_mut().find(|s| s.0 == name) {
        Some(s) => s.1.push(p),
        None => series.push((name, vec![p])),
    };
    for n in [11usize, 14, 18, 23, 29, 36] {
        let dofs = (2 * n + 1).pow(3);
        if dofs > max {
            break;
        }
        let (_space, asm, a) = helmholtz_system(n);
        let rhs: Vec<c64> = (0..dofs).map(|i| c64::new(1.0, (i % 7) as f64)).collect();
        let mut reference: Option<Vec<c64>> = None;
        for &o in &orderings {
            if o == FillOrdering::Faer && dofs > faer_max {
                continue;
            }
            for solver in ["LBLT", "LU"] {
                if solver == "LU" && dofs > lu_max {
                    continue;
                }
                let mut s: Box<dyn LinearSolver<c64>> = if solver == "LU" {
                    Box::new(SparseLu::<c64>::new().with_ordering(o).with_probe(None))
                } else {
                    Box::new(SparseLblt::<c64>::new().with_ordering(o).with_probe(None))
                };
                let (t_a, t_f, t_s, fill, x) = one_shot(s.as_mut(), &asm, &a, &rhs);
                let r = reference.get_or_insert_with(|| x.clone());
                let scale = r.iter().map(|v| v.norm()).fold(0.0, f64::max);
                let diff = x
                    .iter()
                    .zip(r.iter())
                    .map(|(p, q)| (p - q).norm())
                    .fold(0.0, f64::max)
                    / scale;
                println!(
                    "| {dofs} | {} | {solver} | {} | {fill:.3e} | {t_a:.2} | {t_f:.2} | {t_s:.3} \
                     | {diff:.1e} |",
                    a.nnz(),
                    key(o)
                );
                push(
                    format!("{solver} {}", key(o)),
                    (dofs as f64, t_f, t_s, fill as f64),
                );
            }
        }
    }
    for (name, pts) in &series {
        if pts.len() >= 2 {
            println!(
                "{name}: growth exponents (~ dofs^e) over {} sizes: factorise {:.2}, solve {:.2}, \
                 fill {:.2}",
                pts.len(),
                fit(pts, &|p| p.1),
                fit(pts, &|p| p.2),
                fit(pts, &|p| p.3)
            );
        }
    }
}

criterion_group!(benches, assembly, factorisation);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    scaling();
}
