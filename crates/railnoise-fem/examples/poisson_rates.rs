//! A user's own Poisson problem, assembled and solved with the crate's pieces, and its
//! convergence rates measured against the exact solution.
//!
//! −Δu = f on the unit cube, u = 0 on its boundary, with the exact solution
//!
//! ```text
//! u(x, y, z) = sin(πx)·sin(πy)·sin(πz),    f = 3π²·u
//! ```
//!
//! Linear tetrahedra (six Kuhn tetrahedra per cube) on n = 4, 8, 16 cells a side; the
//! stiffness and load are assembled in parallel, the Dirichlet rows set by `Constraints`,
//! the system solved by the sparse Cholesky factorisation. P1 elements converge as h² in L2
//! and h in H1; the program exits non-zero when a measured rate on the finest pair is more
//! than 0.15 off.
//!
//! `cargo run -p railnoise-fem --example poisson_rates`

use std::f64::consts::PI;
use std::process::ExitCode;

use railnoise_core::{c64, ExactSolution};
use railnoise_fem::verification::{unit_cube, Family};
use railnoise_fem::{
    error_norms, rate, Assembler, BodyLoad, Constraints, FemError, Laplace, LinearSolver,
    SparseCholesky,
};

/// The exact solution, for the error norms.
struct SineCube;

impl ExactSolution for SineCube {
    fn value(&self, x: [f64; 3]) -> c64 {
        c64::new(
            (PI * x[0]).sin() * (PI * x[1]).sin() * (PI * x[2]).sin(),
            0.0,
        )
    }
    fn gradient(&self, x: [f64; 3]) -> [c64; 3] {
        let (s, c) = (x.map(|t| (PI * t).sin()), x.map(|t| (PI * t).cos()));
        [
            c64::new(PI * c[0] * s[1] * s[2], 0.0),
            c64::new(PI * s[0] * c[1] * s[2], 0.0),
            c64::new(PI * s[0] * s[1] * c[2], 0.0),
        ]
    }
}

/// Solve on n³ cubes; (h, L2 error, H1 error, DOFs).
fn solve(n: usize) -> Result<(f64, f64, f64, usize), FemError> {
    let space = unit_cube(n, Family::Tet, 1)?;
    let asm = Assembler::new(&space)?;
    let mut k = asm.matrix(&space, &Laplace { coefficient: 1.0 })?;
    let mut u = asm.vector(
        &space,
        &BodyLoad {
            f: |x: [f64; 3]| 3.0 * PI * PI * SineCube.value(x).re,
            extra_degree: 3,
        },
    )?;
    let mut c = Constraints::new();
    for node in space.face_set_nodes("boundary")? {
        c.add_dirichlet(space.dof(node, 0), 0.0)?;
    }
    c.apply(&mut k, &mut [&mut u])?;
    let mut solver = SparseCholesky::new();
    solver.analyse(asm.pattern())?;
    solver.factorise(&k)?;
    solver.solve_in_place(&mut u)?;
    c.distribute(&mut u)?;
    let e = error_norms(&space, &u, 0, &SineCube, 4)?;
    Ok((space.max_edge_length(), e.l2, e.h1, space.n_dofs()))
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<bool, FemError> {
    let rows = [4, 8, 16].map(solve);
    let mut done = Vec::new();
    println!(
        "{:>6} {:>8} {:>12} {:>12}",
        "n", "DOFs", "L2 error", "H1 error"
    );
    for (n, r) in [4, 8, 16].iter().zip(rows) {
        let (h, l2, h1, dofs) = r?;
        println!("{n:>6} {dofs:>8} {l2:>12.4e} {h1:>12.4e}");
        done.push((h, l2, h1));
    }
    let [(h0, l0, g0), (h1, l1, g1)] = [done[1], done[2]];
    let (rl, rg) = (rate(h0, l0, h1, l1), rate(h0, g0, h1, g1));
    println!("rates on the finest pair: L2 {rl:.3} (expected 2), H1 {rg:.3} (expected 1)");
    Ok((rl - 2.0).abs() <= 0.15 && (rg - 1.0).abs() <= 0.15)
}
