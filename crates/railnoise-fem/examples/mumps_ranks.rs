//! MUMPS against faer's LU on the impedance cube (P2 Helmholtz K − k²M + ikB), and the
//! driver of the MUMPS measurements in docs/performance.md.
//!
//! `mumps_ranks [n] [solver] [--no-check]`, `solver` one of `mumps` (default),
//! `mumps-ooc`, `mumps-sym`, `faer`; `n` cube cells per side ((2n + 1)³ DOFs, default 4).
//! Under `mpirun -np R` (MUMPS only) all ranks factorise the one system together,
//! each passing its share of the entries. Unless `--no-check`, faer's LU solves the
//! same system and the example exits non-zero when they differ by more than 1e-10.
//! Each rank prints its peak RSS (VmHWM) before the check.
//! Without the `mumps` feature it says so and exits 0.

#[cfg(not(feature = "mumps"))]
fn main() {
    println!("mumps_ranks: railnoise-fem built without the `mumps` feature; nothing to check");
}

#[cfg(feature = "mumps")]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    use railnoise_fem::verification::ImpedanceCube;
    use railnoise_fem::{c64, LinearSolver, MumpsLu, MumpsOptions, MumpsRanks, Par, SparseLu};
    use std::time::Instant;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().map_or(Ok(4), |s| s.parse())?;
    let solver = args.get(1).map_or("mumps", |s| s.as_str());
    let check = !args.iter().any(|a| a == "--no-check");
    let (rank, size) = MumpsLu::<c64>::mpi_world()?;
    let t = Instant::now();
    let cube = ImpedanceCube::new(n)?;
    let a = cube.system(7.0, false)?;
    let b = cube.rhs(2);
    let assemble_s = t.elapsed().as_secs_f64();
    let mut s: Box<dyn LinearSolver<c64>> = match solver {
        "faer" => Box::new(SparseLu::<c64>::new().with_probe(None)),
        "mumps" | "mumps-ooc" | "mumps-sym" => {
            Box::new(MumpsLu::<c64>::with_options(MumpsOptions {
                ranks: MumpsRanks::All,
                out_of_core: solver == "mumps-ooc",
                symmetric: solver == "mumps-sym",
                ..Default::default()
            }))
        }
        other => {
            return Err(
                format!("solver {other:?}: allowed mumps, mumps-ooc, mumps-sym, faer").into(),
            )
        }
    };
    let t = Instant::now();
    s.analyse(cube.pattern())?;
    s.factorise(&a)?;
    let t_fact = Instant::now();
    let mut x = b.clone();
    s.solve_many_in_place(&mut x, 2)?;
    let st = s.stats();
    if rank == 0 {
        println!(
            "mumps_ranks: {} with {size} rank(s): n = {} DOFs, nnz(A) = {}, factor entries {:?}; \
             assembly {assemble_s:.2} s, analysis {:.2} s, factorisation {:.2} s, 2 solves {:.2} s",
            s.name(),
            cube.n(),
            st.nnz_a,
            st.nnz_factor,
            st.analyse_s,
            st.factorise_s,
            t_fact.elapsed().as_secs_f64(),
        );
        let _ = t;
    }
    // Each rank's own peak (for `mpirun`, `/usr/bin/time -v` sees only the largest process)
    if let Some(kb) = peak_rss_kib() {
        println!(
            "mumps_ranks: rank {rank}/{size} peak RSS {:.2} GB (VmHWM) before the check",
            kb as f64 * 1024.0 / 1e9
        );
    }
    if check {
        let mut lu = SparseLu::<c64>::new().with_parallelism(Par::Seq);
        lu.analyse(cube.pattern())?;
        lu.factorise(&a)?;
        let mut y = b;
        lu.solve_many_in_place(&mut y, 2)?;
        let d: f64 = x.iter().zip(&y).map(|(p, q)| (p - q).norm_sqr()).sum();
        let m: f64 = y.iter().map(|q| q.norm_sqr()).sum();
        let e = (d / m).sqrt();
        if e.is_nan() || e >= 1e-10 {
            return Err(
                format!("rank {rank}/{size}: {} vs faer differ by {e:.2e}", s.name()).into(),
            );
        }
        if rank == 0 {
            println!("relative difference to faer's LU {e:.2e}: OK");
        }
    }
    Ok(())
}

/// The process's peak resident set (Linux `/proc/self/status` VmHWM, KiB); `None` elsewhere.
#[cfg(feature = "mumps")]
fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
