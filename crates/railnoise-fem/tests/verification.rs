//! Verification: patch tests on distorted meshes and manufactured-solution
//! convergence of −Δu = f and −Δu − k²u = f for every 3-D element type.
//! `RAILNOISE_SLOW_TESTS=1` adds one finer cycle.

mod common;

use railnoise_core::ExactSolution;
use railnoise_fem::verification::{cube_space, solve_model_problem, ExpSinCos};
use railnoise_fem::{
    c64, rate, Assembler, CellType, Constraints, FaceFluxLoad, FeSpace, Laplace, LinearSolver,
    SparseLu,
};

const SOLIDS: [CellType; 7] = [
    CellType::Tet4,
    CellType::Tet10,
    CellType::Hex8,
    CellType::Hex20,
    CellType::Hex27,
    CellType::Wedge6,
    CellType::Wedge15,
];

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

/// Move every interior node by a pseudo-random offset of up to `frac`·h.
fn perturb_interior(space: &mut FeSpace, frac: f64, h: f64) {
    let boundary: std::collections::HashSet<usize> = space
        .boundary_faces()
        .into_iter()
        .flat_map(|(_, n)| n)
        .collect();
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % 1_000_000) as f64 / 1_000_000.0 - 0.5
    };
    for (i, x) in space.nodes_mut().iter_mut().enumerate() {
        let d = [next(), next(), next()];
        if !boundary.contains(&i) {
            for k in 0..3 {
                x[k] += 2.0 * frac * h * d[k];
            }
        }
    }
}

fn linear(x: [f64; 3]) -> f64 {
    1.0 + 2.0 * x[0] - x[1] + 0.5 * x[2]
}

#[test]
fn linear_patch_test_on_distorted_meshes() {
    for et in SOLIDS {
        let n = if et.order() == 2 { 2 } else { 3 };
        let mut space = cube_space(et, n, 0.0).unwrap();
        let h = 1.0 / n as f64 / et.order() as f64;
        perturb_interior(&mut space, 0.12, h);
        let asm = Assembler::new(&space).unwrap();
        let mut a = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
        // Dirichlet on x = 0 only; the flux ∇u·n on the other five sides.
        let mut b = vec![0.0; asm.n_dofs()];
        for side in ["xmax", "ymin", "ymax", "zmin", "zmax"] {
            asm.add_face_vector(
                &space,
                side,
                &FaceFluxLoad {
                    g: |_x: [f64; 3], nrm: [f64; 3]| 2.0 * nrm[0] - nrm[1] + 0.5 * nrm[2],
                    extra_degree: 0,
                },
                &mut b,
            )
            .unwrap();
        }
        let mut c = Constraints::new();
        for node in space.face_set_nodes("xmin").unwrap() {
            c.add_dirichlet(node, linear(space.nodes()[node])).unwrap();
        }
        c.apply(&mut a, &mut [&mut b]).unwrap();
        let mut lu = SparseLu::new();
        lu.analyse(asm.pattern()).unwrap();
        lu.factorise(&a).unwrap();
        lu.solve_in_place(&mut b).unwrap();
        c.distribute(&mut b).unwrap();
        let err = space
            .nodes()
            .iter()
            .zip(&b)
            .map(|(x, u)| (u - linear(*x)).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "{et}: max nodal error {err:e}");
    }
}

#[test]
fn quadratic_patch_test_on_affine_meshes() {
    // u = x² − y² + yz is harmonic and in every quadratic space.
    let u = |x: [f64; 3]| x[0] * x[0] - x[1] * x[1] + x[1] * x[2];
    for et in SOLIDS.into_iter().filter(|e| e.order() == 2) {
        let space = cube_space(et, 2, 0.0).unwrap();
        let asm = Assembler::new(&space).unwrap();
        let mut a = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
        let mut b = vec![0.0; asm.n_dofs()];
        let mut c = Constraints::new();
        for node in space.face_set_nodes("boundary").unwrap() {
            c.add_dirichlet(node, u(space.nodes()[node])).unwrap();
        }
        c.apply(&mut a, &mut [&mut b]).unwrap();
        let mut lu = SparseLu::new();
        lu.analyse(asm.pattern()).unwrap();
        lu.factorise(&a).unwrap();
        lu.solve_in_place(&mut b).unwrap();
        c.distribute(&mut b).unwrap();
        let err = space
            .nodes()
            .iter()
            .zip(&b)
            .map(|(x, v)| (v - u(*x)).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "{et}: {err:e}");
    }
}

fn poisson_exact() -> ExpSinCos {
    ExpSinCos {
        a: 0.5,
        b: 1.3,
        c: 0.2,
        d: 0.9,
        scale: c64::new(1.0, 0.0),
    }
}

fn helmholtz_exact() -> ExpSinCos {
    ExpSinCos {
        a: 0.3,
        b: 2.5,
        c: 0.4,
        d: 2.0,
        scale: c64::new(1.0, 0.5),
    }
}

/// k² with a little damping: −Δu − k²u = f is then non-Hermitian.
fn helmholtz_k2() -> c64 {
    c64::new(3.5 * 3.5, 0.4)
}

fn cycles(et: CellType) -> Vec<usize> {
    let mut v = if et.order() == 1 {
        vec![4, 8, 16]
    } else {
        vec![2, 4, 8]
    };
    if slow() {
        v.push(2 * v[v.len() - 1]);
    }
    v
}

fn check_rates(et: CellType, what: &str, rows: &[(f64, f64, f64)]) {
    let p = et.order() as f64;
    let n = rows.len();
    let (h0, l0, g0) = rows[n - 2];
    let (h1, l1, g1) = rows[n - 1];
    let rl = rate(h0, l0, h1, l1);
    let rg = rate(h0, g0, h1, g1);
    assert!(
        (rl - (p + 1.0)).abs() <= 0.15,
        "{what} {et}: L2 rate {rl:.3}, rows {rows:?}"
    );
    assert!(
        (rg - p).abs() <= 0.15,
        "{what} {et}: H1 rate {rg:.3}, rows {rows:?}"
    );
}

#[test]
fn poisson_converges_at_the_optimal_rates() {
    let exact = poisson_exact();
    for et in SOLIDS {
        let rows: Vec<(f64, f64, f64)> = cycles(et)
            .into_iter()
            .map(|n| {
                let s = cube_space(et, n, 0.03).unwrap();
                let r = solve_model_problem::<f64>(&s, &exact, c64::new(0.0, 0.0)).unwrap();
                (r.h, r.errors.l2, r.errors.h1)
            })
            .collect();
        check_rates(et, "Poisson", &rows);
    }
}

#[test]
fn complex_helmholtz_converges_at_the_optimal_rates() {
    let exact = helmholtz_exact();
    for et in SOLIDS {
        let rows: Vec<(f64, f64, f64)> = cycles(et)
            .into_iter()
            .map(|n| {
                let s = cube_space(et, n, 0.03).unwrap();
                let r = solve_model_problem::<c64>(&s, &exact, helmholtz_k2()).unwrap();
                (r.h, r.errors.l2, r.errors.h1)
            })
            .collect();
        check_rates(et, "Helmholtz", &rows);
    }
}

#[test]
fn the_exact_solution_is_consistent() {
    // Gradient by central differences, and −Δu = λu by second differences.
    let u = helmholtz_exact();
    let x = [0.3, 0.6, 0.2];
    let h = 1e-4;
    let g = u.gradient(x);
    let mut lap = c64::new(0.0, 0.0);
    for d in 0..3 {
        let (mut p, mut m) = (x, x);
        p[d] += h;
        m[d] -= h;
        let fd = (u.value(p) - u.value(m)) / (2.0 * h);
        assert!((fd - g[d]).norm() < 1e-7);
        lap += (u.value(p) - u.value(x) * 2.0 + u.value(m)) / (h * h);
    }
    assert!((-lap - u.value(x) * u.laplacian_factor()).norm() < 1e-5);
}
