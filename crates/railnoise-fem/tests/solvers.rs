//! Sparse solvers, constraints and Matrix Market export on small assembled
//! systems.

mod common;

use common::{unit_cube, Family};
use railnoise_fem::{
    c64, read_matrix_market, write_matrix_market, Assembler, BodyLoad, Constraints, FeSpace,
    FemError, Laplace, LinearSolver, Mass, Par, SparseCholesky, SparseLblt, SparseLu, SparseMatrix,
};

fn residual<T: railnoise_fem::Scalar>(a: &SparseMatrix<T>, x: &[T], b: &[T]) -> f64 {
    let mut ax = vec![T::zero(); x.len()];
    a.mul_vec(x, &mut ax).unwrap();
    let r: f64 = ax
        .iter()
        .zip(b)
        .map(|(p, q)| (*p - *q).modulus().powi(2))
        .sum();
    let nb: f64 = b.iter().map(|q| q.modulus().powi(2)).sum();
    (r / nb).sqrt()
}

fn poisson(space: &FeSpace) -> (Assembler, SparseMatrix<f64>, Vec<f64>) {
    let asm = Assembler::new(space).unwrap();
    let k = asm.matrix(space, &Laplace { coefficient: 1.0 }).unwrap();
    let f = asm
        .vector(
            space,
            &BodyLoad {
                f: |x: [f64; 3]| 1.0 + x[0],
                extra_degree: 1,
            },
        )
        .unwrap();
    (asm, k, f)
}

fn dirichlet_on(space: &FeSpace, set: &str) -> Constraints<f64> {
    let mut c = Constraints::new();
    for n in space.face_set_nodes(set).unwrap() {
        c.add_dirichlet(space.dof(n, 0), 0.0).unwrap();
    }
    c
}

#[test]
fn lu_and_cholesky_agree_on_a_dirichlet_poisson_problem_and_reuse_the_analysis() {
    let space = unit_cube(5, Family::Tet, 1);
    let (asm, k, f) = poisson(&space);
    let c = dirichlet_on(&space, "boundary");
    let mut a = k.clone();
    let mut b = f.clone();
    c.apply(&mut a, &mut [&mut b]).unwrap();
    let mut lu = SparseLu::<f64>::new();
    lu.analyse(asm.pattern()).unwrap();
    lu.factorise(&a).unwrap();
    let mut x_lu = b.clone();
    lu.solve_in_place(&mut x_lu).unwrap();
    assert!(residual(&a, &x_lu, &b) < 1e-12);

    let mut ch = SparseCholesky::<f64>::new().with_parallelism(Par::Seq);
    ch.analyse(asm.pattern()).unwrap();
    ch.factorise(&a).unwrap();
    let mut x_ch = b.clone();
    ch.solve_in_place(&mut x_ch).unwrap();
    let diff = x_lu
        .iter()
        .zip(&x_ch)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-12, "LU vs Cholesky: {diff}");
    assert!(ch.stats().nnz_factor.unwrap() >= a.nnz() / 2);

    // Second numeric factorisation on the same analysis: 2A gives x/2.
    let mut a2 = asm.zero_matrix::<f64>();
    a2.set_linear_combination(&[(2.0, &a)]).unwrap();
    lu.factorise(&a2).unwrap();
    let mut x2 = b.clone();
    lu.solve_in_place(&mut x2).unwrap();
    for (p, q) in x2.iter().zip(&x_lu) {
        assert!((2.0 * p - q).abs() < 1e-12);
    }
}

#[test]
fn several_right_hand_sides_in_one_solve() {
    let space = unit_cube(4, Family::Hex, 1);
    let (asm, k, f) = poisson(&space);
    let c = dirichlet_on(&space, "boundary");
    let n = asm.n_dofs();
    let mut a = k.clone();
    let mut b1 = f.clone();
    let mut b2: Vec<f64> = f.iter().map(|v| 3.0 * v).collect();
    c.apply(&mut a, &mut [&mut b1, &mut b2]).unwrap();
    let mut lu = SparseLu::new();
    lu.analyse(asm.pattern()).unwrap();
    lu.factorise(&a).unwrap();
    let mut both = [b1.clone(), b2.clone()].concat();
    lu.solve_many_in_place(&mut both, 2).unwrap();
    for i in 0..n {
        assert!((3.0 * both[i] - both[n + i]).abs() < 1e-12);
    }
    assert!(residual(&a, &both[..n], &b1) < 1e-12);
}

#[test]
fn complex_helmholtz_system_with_lu() {
    let space = unit_cube(4, Family::Tet, 1).to_quadratic(false).unwrap();
    let asm = Assembler::new(&space).unwrap();
    let k = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
    let m = asm.matrix(&space, &Mass { coefficient: 1.0 }).unwrap();
    let kk = 7.3f64;
    let mut a = asm.zero_matrix::<c64>();
    a.set_linear_combination(&[(c64::new(1.0, 0.0), &k), (c64::new(-kk * kk, 0.1), &m)])
        .unwrap();
    let b: Vec<c64> = (0..asm.n_dofs())
        .map(|i| c64::new(1.0, (i % 3) as f64))
        .collect();
    let mut lu = SparseLu::<c64>::new();
    lu.analyse(asm.pattern()).unwrap();
    lu.factorise(&a).unwrap();
    let mut x = b.clone();
    lu.solve_in_place(&mut x).unwrap();
    assert!(residual(&a, &x, &b) < 1e-10);
    // complex symmetric, not Hermitian
    assert!(a.asymmetry() < 1e-14);
}

#[test]
fn a_floating_body_is_a_named_error() {
    let space = unit_cube(3, Family::Hex, 1);
    let (asm, k, _) = poisson(&space);
    let mut lu = SparseLu::new();
    lu.analyse(asm.pattern()).unwrap();
    let e = lu.factorise(&k).unwrap_err();
    assert!(matches!(e, FemError::SingularSystem { .. }), "{e}");
    assert!(e.to_string().contains("floating body"));
    let mut x = vec![1.0; asm.n_dofs()];
    assert!(matches!(
        lu.solve_in_place(&mut x),
        Err(FemError::NotFactorised)
    ));

    let mut ch = SparseCholesky::new();
    ch.analyse(asm.pattern()).unwrap();
    let e = ch.factorise(&k).unwrap_err();
    assert!(
        matches!(
            e,
            FemError::SingularSystem { .. } | FemError::NotPositiveDefinite { .. }
        ),
        "{e}"
    );
    // An indefinite matrix is not SPD.
    let mut neg = asm.zero_matrix::<f64>();
    neg.set_linear_combination(&[(-1.0, &k)]).unwrap();
    assert!(matches!(
        ch.factorise(&neg),
        Err(FemError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn solver_input_errors_are_named() {
    let space = unit_cube(2, Family::Hex, 1);
    let (asm, k, _) = poisson(&space);
    let mut lu = SparseLu::<f64>::new();
    assert!(matches!(
        lu.factorise(&k),
        Err(FemError::PatternMismatch { .. })
    ));
    let other = Assembler::new(&unit_cube(3, Family::Hex, 1)).unwrap();
    lu.analyse(other.pattern()).unwrap();
    assert!(matches!(
        lu.factorise(&k),
        Err(FemError::PatternMismatch { .. })
    ));
    lu.analyse(asm.pattern()).unwrap();
    let mut nan = k.clone();
    nan.values_mut()[3] = f64::NAN;
    assert!(matches!(
        lu.factorise(&nan),
        Err(FemError::NonFinite { .. })
    ));
    let mut c = dirichlet_on(&space, "boundary");
    let mut a = k.clone();
    let mut b = vec![0.0; asm.n_dofs()];
    c.apply(&mut a, &mut [&mut b]).unwrap();
    lu.factorise(&a).unwrap();
    let mut short = vec![0.0; 3];
    assert!(matches!(
        lu.solve_in_place(&mut short),
        Err(FemError::SizeMismatch { .. })
    ));
    assert!(matches!(
        c.add_line(0, &[(1, 1.0)], 0.0),
        Err(FemError::Constraint { .. })
    ));
    assert!(matches!(
        c.add_line(99_999, &[(99_999, 1.0)], 0.0),
        Err(FemError::Constraint { .. })
    ));
    assert!(matches!(
        c.add_dirichlet(5, f64::NAN),
        Err(FemError::NonFinite { .. })
    ));
    c.add_dirichlet(asm.n_dofs() + 10, 0.0).unwrap();
    assert!(matches!(
        c.close(asm.n_dofs()),
        Err(FemError::IndexOutOfRange { .. })
    ));
}

#[test]
fn multipoint_constraints_give_the_constrained_minimiser() {
    // Dirichlet on xmin, and three interior-free DOFs tied to others,
    // including a chain (s2 → s1 → masters) that close() resolves.
    let space = unit_cube(4, Family::Hex, 1);
    let n = space.n_dofs();
    let (_, k, f) = poisson(&space);
    let mut c = dirichlet_on(&space, "xmin");
    c.add_dirichlet(space.dof(0, 0), 0.25).unwrap(); // inhomogeneous, on xmin
    let free: Vec<usize> = (0..n).filter(|&d| !c.is_constrained(d)).collect();
    let (s1, s2, m1, m2, m3) = (free[10], free[20], free[30], free[40], free[50]);
    c.add_line(s1, &[(m1, 0.5), (m2, 0.25)], 0.1).unwrap();
    c.add_line(s2, &[(s1, 2.0), (m3, -1.0)], 0.0).unwrap();
    c.close(n).unwrap();
    assert_eq!(c.masters(s2).len(), 3);
    let asm = Assembler::with_constraints(&space, &c).unwrap();
    let k2 = {
        let mut m = asm.zero_matrix::<f64>();
        let kk = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
        m.set_linear_combination(&[(1.0, &kk)]).unwrap();
        m
    };
    let mut a = k2.clone();
    let mut b = f.clone();
    c.apply(&mut a, &mut [&mut b]).unwrap();
    let mut lu = SparseLu::new();
    lu.analyse(asm.pattern()).unwrap();
    lu.factorise(&a).unwrap();
    let mut u = b.clone();
    lu.solve_in_place(&mut u).unwrap();
    c.distribute(&mut u).unwrap();
    // Constraints hold.
    assert!((u[s1] - (0.5 * u[m1] + 0.25 * u[m2] + 0.1)).abs() < 1e-12);
    assert!((u[s2] - (2.0 * u[s1] - u[m3])).abs() < 1e-12);
    assert!((u[space.dof(0, 0)] - 0.25).abs() < 1e-14);
    // Tᵀ (K u − f) = 0: the residual vanishes on free DOFs once the slave
    // residuals are passed to their masters.
    let mut r = vec![0.0; n];
    k.mul_vec(&u, &mut r).unwrap();
    for i in 0..n {
        r[i] -= f[i];
    }
    let mut red = r.clone();
    for s in [s1, s2] {
        for &(m, w) in c.masters(s) {
            red[m] += w * r[s];
        }
    }
    let scale = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for d in 0..n {
        if !c.is_constrained(d) {
            assert!(red[d].abs() < 1e-10 * scale, "DOF {d}: {}", red[d]);
        }
    }
    // Without the extra couplings the pattern cannot hold the constraint.
    let plain = Assembler::new(&space).unwrap();
    let mut a3 = plain.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
    let mut b3 = f.clone();
    assert!(matches!(
        c.apply(&mut a3, &mut [&mut b3]),
        Err(FemError::PatternMismatch { .. })
    ));
}

#[test]
fn matrix_market_round_trip() {
    let space = unit_cube(2, Family::Wedge, 1);
    let (asm, k, _) = poisson(&space);
    let dir = std::env::temp_dir().join(format!("railnoise-fem-mtx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("k.mtx");
    write_matrix_market(&path, &k).unwrap();
    let back = read_matrix_market(&path).unwrap();
    assert_eq!(back.n(), asm.n_dofs());
    assert_eq!(back.nnz(), k.nnz());
    for (a, b) in k.values().iter().zip(back.values()) {
        assert_eq!(*a, b.re);
    }
    let zc = k.to_complex();
    let pc = dir.join("kc.mtx");
    write_matrix_market(&pc, &zc).unwrap();
    assert!(std::fs::read_to_string(&pc)
        .unwrap()
        .starts_with("%%MatrixMarket matrix coordinate complex"));
    std::fs::write(
        dir.join("bad.mtx"),
        "%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1.0\n",
    )
    .unwrap();
    match read_matrix_market(&dir.join("bad.mtx")) {
        Err(FemError::Parse { path, .. }) => assert!(path.ends_with("bad.mtx:3"), "{path}"),
        other => panic!("{other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn symmetric_lblt_matches_lu_on_complex_symmetric_and_real_indefinite_systems() {
    let space = unit_cube(4, Family::Tet, 1).to_quadratic(false).unwrap();
    let asm = Assembler::new(&space).unwrap();
    let k = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
    let m = asm.matrix(&space, &Mass { coefficient: 1.0 }).unwrap();
    let n = asm.n_dofs();
    // Complex symmetric: K − (k² − 0.3i) M at k = 9 (indefinite real part).
    let mut a = asm.zero_matrix::<c64>();
    a.set_linear_combination(&[(c64::new(1.0, 0.0), &k), (c64::new(-81.0, 0.3), &m)])
        .unwrap();
    let b: Vec<c64> = (0..2 * n)
        .map(|i| c64::new(1.0 + (i % 5) as f64, -((i % 3) as f64)))
        .collect();
    let mut lu = SparseLu::<c64>::new();
    lu.analyse(asm.pattern()).unwrap();
    lu.factorise(&a).unwrap();
    let mut x_lu = b.clone();
    lu.solve_many_in_place(&mut x_lu, 2).unwrap();
    let mut ld = SparseLblt::<c64>::new();
    ld.analyse(asm.pattern()).unwrap();
    ld.factorise(&a).unwrap();
    let mut x_ld = b.clone();
    ld.solve_many_in_place(&mut x_ld, 2).unwrap();
    let scale = x_lu.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let diff = x_lu
        .iter()
        .zip(&x_ld)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    assert!(
        diff < 1e-9 * scale,
        "LBLT vs LU: {diff:e} (scale {scale:e})"
    );
    assert!(residual(&a, &x_ld[..n], &b[..n]) < 1e-10);
    // Real symmetric indefinite: K − 81 M.
    let mut r = asm.zero_matrix::<f64>();
    r.set_linear_combination(&[(1.0, &k), (-81.0, &m)]).unwrap();
    let br: Vec<f64> = (0..n).map(|i| 1.0 + (i % 4) as f64).collect();
    let mut ldr = SparseLblt::<f64>::new();
    ldr.analyse(asm.pattern()).unwrap();
    ldr.factorise(&r).unwrap();
    let mut xr = br.clone();
    ldr.solve_in_place(&mut xr).unwrap();
    assert!(residual(&r, &xr, &br) < 1e-10);
    // A floating body is still caught.
    assert!(matches!(
        ldr.factorise(&k),
        Err(FemError::SingularSystem { .. })
    ));
}

// ---- fill-reducing orderings ----

use railnoise_fem::verification::cube_space;
use railnoise_fem::{
    check_permutation, nested_dissection, CellType, FillOrdering, SparsityPattern,
};

fn orderings() -> Vec<FillOrdering> {
    let mut o = vec![FillOrdering::Faer, FillOrdering::NestedDissection];
    if cfg!(feature = "metis") {
        o.push(FillOrdering::Metis);
    }
    o
}

#[test]
fn nested_dissection_is_a_permutation_for_any_pattern() {
    // 1×1, empty (diagonal only), two disconnected grids, a star, a clique
    let mut cases: Vec<SparsityPattern> = vec![
        SparsityPattern::from_entries(1, &[(0, 0)]).unwrap(),
        SparsityPattern::from_entries(500, &(0..500).map(|i| (i, i)).collect::<Vec<_>>()).unwrap(),
    ];
    let mut e = Vec::new();
    let side = 30;
    for block in 0..2 {
        let off = block * side * side;
        for i in 0..side {
            for j in 0..side {
                let v = off + i * side + j;
                e.push((v, v));
                if i + 1 < side {
                    e.push((v, v + side));
                    e.push((v + side, v));
                }
                if j + 1 < side {
                    e.push((v, v + 1));
                    e.push((v + 1, v));
                }
            }
        }
    }
    // isolated vertex at the end
    let n_grid = 2 * side * side + 1;
    e.push((n_grid - 1, n_grid - 1));
    cases.push(SparsityPattern::from_entries(n_grid, &e).unwrap());
    let star: Vec<(usize, usize)> = (0..400).flat_map(|i| [(0, i), (i, 0), (i, i)]).collect();
    cases.push(SparsityPattern::from_entries(400, &star).unwrap());
    let clique: Vec<(usize, usize)> = (0..300)
        .flat_map(|i| (0..300).map(move |j| (i, j)))
        .collect();
    cases.push(SparsityPattern::from_entries(300, &clique).unwrap());
    // unsymmetric pattern (a lower bidiagonal chain)
    let chain: Vec<(usize, usize)> = (0..1000)
        .flat_map(|i| [(i, i), ((i + 1) % 1000, i)])
        .collect();
    cases.push(SparsityPattern::from_entries(1000, &chain).unwrap());
    for p in &cases {
        let perm = nested_dissection(p).unwrap();
        check_permutation(&perm, p.n()).unwrap();
    }
    // and the checker rejects non-permutations
    assert!(check_permutation(&[0, 0], 2).is_err());
    assert!(check_permutation(&[0, 2], 2).is_err());
    assert!(check_permutation(&[0], 2).is_err());
}

#[test]
fn every_ordering_solves_a_one_by_one_and_a_disconnected_system() {
    let one = std::sync::Arc::new(SparsityPattern::from_entries(1, &[(0, 0)]).unwrap());
    let a = SparseMatrix::from_values(one.clone(), vec![4.0]).unwrap();
    // two decoupled 1-D Laplacians
    let n = 600;
    let mut e = Vec::new();
    for i in 0..n {
        e.push((i, i));
        if i + 1 < n && i + 1 != n / 2 {
            e.push((i, i + 1));
            e.push((i + 1, i));
        }
    }
    let p = std::sync::Arc::new(SparsityPattern::from_entries(n, &e).unwrap());
    let mut m = SparseMatrix::<f64>::zeros(p.clone());
    for &(i, j) in &e {
        m.add(i, j, if i == j { 2.5 } else { -1.0 }).unwrap();
    }
    let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 5) as f64).collect();
    for o in orderings() {
        let mut x = vec![8.0];
        let mut s = SparseCholesky::<f64>::new().with_ordering(o);
        s.analyse(&one).unwrap();
        s.factorise(&a).unwrap();
        s.solve_in_place(&mut x).unwrap();
        assert!((x[0] - 2.0).abs() < 1e-15, "{o:?}");
        let mut lu = SparseLu::<f64>::new().with_ordering(o);
        lu.analyse(&one).unwrap();
        lu.factorise(&a).unwrap();
        let mut x = vec![8.0];
        lu.solve_in_place(&mut x).unwrap();
        assert!((x[0] - 2.0).abs() < 1e-15, "{o:?}");
        let mut lu = SparseLu::<f64>::new().with_ordering(o);
        lu.analyse(&p).unwrap();
        lu.factorise(&m).unwrap();
        let mut x = b.clone();
        lu.solve_in_place(&mut x).unwrap();
        assert!(residual(&m, &x, &b) < 1e-13, "{o:?}");
        let mut ld = SparseLblt::<f64>::new().with_ordering(o);
        ld.analyse(&p).unwrap();
        ld.factorise(&m).unwrap();
        let mut x = b.clone();
        ld.solve_in_place(&mut x).unwrap();
        assert!(residual(&m, &x, &b) < 1e-13, "{o:?}");
    }
}

/// K − (100 − i)M on P2 tets, the 3-D complex-symmetric Helmholtz matrix.
fn helmholtz_cube(n: usize) -> (Assembler, SparseMatrix<c64>, Vec<c64>) {
    let space = cube_space(CellType::Tet10, n, 0.0).unwrap();
    let asm = Assembler::new(&space).unwrap();
    let k = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
    let m = asm.matrix(&space, &Mass { coefficient: 1.0 }).unwrap();
    let mut a = asm.zero_matrix::<c64>();
    a.set_linear_combination(&[(c64::new(1.0, 0.0), &k), (-c64::new(100.0, 1.0), &m)])
        .unwrap();
    let b = (0..a.n())
        .map(|i| c64::new(1.0, (i % 7) as f64 - 3.0))
        .collect();
    (asm, a, b)
}

#[test]
fn every_ordering_gives_the_same_helmholtz_solution() {
    let (asm, a, b) = helmholtz_cube(4);
    let mut reference: Option<Vec<c64>> = None;
    for o in orderings() {
        let mut lu = SparseLu::<c64>::new().with_ordering(o);
        lu.analyse(asm.pattern()).unwrap();
        lu.factorise(&a).unwrap();
        let mut x = b.clone();
        lu.solve_in_place(&mut x).unwrap();
        let mut ld = SparseLblt::<c64>::new().with_ordering(o);
        ld.analyse(asm.pattern()).unwrap();
        ld.factorise(&a).unwrap();
        let mut y = b.clone();
        ld.solve_in_place(&mut y).unwrap();
        let r = reference.get_or_insert_with(|| x.clone());
        let scale = r.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for z in [&x, &y] {
            let d = z
                .iter()
                .zip(r.iter())
                .map(|(p, q)| (p - q).norm())
                .fold(0.0, f64::max);
            assert!(
                d / scale < 1e-10,
                "{o:?}: relative difference {:.1e}",
                d / scale
            );
        }
        assert!(lu.stats().nnz_factor.unwrap() >= a.nnz() / 2);
    }
}

#[test]
fn nested_dissection_has_less_fill_than_amd_on_a_3d_grid() {
    // P1 tets on a 24³ cube (15 625 DOFs): the asymptotic regime where
    // dissection wins (measured ratio 0.72)
    let space = cube_space(CellType::Tet4, 24, 0.0).unwrap();
    let asm = Assembler::new(&space).unwrap();
    let fill = |o: FillOrdering| {
        let mut s = SparseCholesky::<f64>::new().with_ordering(o);
        s.analyse(asm.pattern()).unwrap();
        s.stats().nnz_factor.unwrap() as f64
    };
    let (amd, nd) = (
        fill(FillOrdering::Faer),
        fill(FillOrdering::NestedDissection),
    );
    assert!(
        nd < 0.85 * amd,
        "nested dissection {nd:.3e} vs AMD {amd:.3e}"
    );
}

#[test]
fn metis_without_its_feature_is_a_named_backend_error() {
    let p = SparsityPattern::from_entries(3, &[(0, 0), (1, 1), (2, 2), (0, 1), (1, 0)]).unwrap();
    let r = SparseLu::<f64>::new()
        .with_ordering(FillOrdering::Metis)
        .analyse(&p);
    if cfg!(feature = "metis") {
        r.unwrap();
    } else {
        match r {
            Err(FemError::Backend(m)) => assert!(m.contains("`metis` cargo feature"), "{m}"),
            other => panic!("expected a Backend error, got {other:?}"),
        }
    }
}

/// Elimination of homogeneous constraints: a fixed–free chain of unit
/// masses and springs with its ground DOF fixed reduces to the exact
/// tridiagonal stiffness (2 on the diagonal, 1 at the free end, −1 off it);
/// a weighted line gives the dense `Tᵀ A T`; expand and restrict are adjoint.
#[test]
fn constraint_elimination_gives_the_reduced_chain_and_dense_congruence() {
    let n = 6; // DOF 0 grounded, 1..=5 free, DOF 5 tied to 4 in one case
    let mut k = Vec::new();
    for e in 0..n - 1 {
        let (a, b) = (e, e + 1);
        k.extend([(a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)]);
    }
    let a = SparseMatrix::from_triplets(n, &k).unwrap();
    let mut c = Constraints::<f64>::new();
    c.add_dirichlet(0, 0.0).unwrap();
    c.close(n).unwrap();
    let t = c.elimination(n).unwrap();
    assert_eq!((t.n_full(), t.n_reduced()), (n, n - 1));
    assert_eq!(t.reduced(0), None);
    assert_eq!(t.reduced(3), Some(2));
    let r = t.eliminate(&a).unwrap();
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            let exact = match (i, j) {
                _ if i == j && i == n - 2 => 1.0,
                _ if i == j => 2.0,
                _ if i.abs_diff(j) == 1 => -1.0,
                _ => 0.0,
            };
            assert_eq!(r.get(i, j), exact, "({i}, {j})");
        }
    }
    // a slave on two masters with weights, and a chain through a tie
    let mut c = Constraints::<f64>::new();
    c.add_dirichlet(0, 0.0).unwrap();
    c.add_line(2, &[(1, 0.25), (3, 0.75)], 0.0).unwrap();
    c.add_line(5, &[(2, 2.0)], 0.0).unwrap();
    c.close(n).unwrap();
    let t = c.elimination(n).unwrap();
    assert_eq!(t.n_reduced(), 3); // DOFs 1, 3, 4
    let (cols, w) = t.row(5);
    let mut row5: Vec<(usize, f64)> = cols.iter().copied().zip(w.iter().copied()).collect();
    row5.sort_by_key(|e| e.0);
    assert_eq!(row5, vec![(0, 0.5), (1, 1.5)]);
    // dense T and Tᵀ A T by hand
    let mut td = vec![vec![0.0; 3]; n];
    for (d, row) in td.iter_mut().enumerate() {
        let (cols, w) = t.row(d);
        for (&j, &x) in cols.iter().zip(w) {
            row[j] += x;
        }
    }
    let r = t.eliminate(&a).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            let mut s = 0.0;
            for p in 0..n {
                for q in 0..n {
                    s += td[p][i] * a.get(p, q) * td[q][j];
                }
            }
            assert!(
                (r.get(i, j) - s).abs() < 1e-14,
                "({i}, {j}): {} vs {s}",
                r.get(i, j)
            );
        }
    }
    // adjoint: (T ū)·f = ū·(Tᵀ f)
    let u = [
        c64::new(1.0, -2.0),
        c64::new(0.5, 0.25),
        c64::new(-3.0, 1.0),
    ];
    let f: Vec<c64> = (0..n).map(|d| c64::new(d as f64, 1.0 - d as f64)).collect();
    let lhs: c64 = t.expand(&u).iter().zip(&f).map(|(a, b)| a * b).sum();
    let rhs: c64 = u.iter().zip(&t.restrict(&f)).map(|(a, b)| a * b).sum();
    assert!((lhs - rhs).norm() < 1e-13 * lhs.norm());
    // an inhomogeneous value cannot be eliminated
    let mut c = Constraints::<f64>::new();
    c.add_dirichlet(1, 0.5).unwrap();
    assert!(matches!(
        c.elimination(n),
        Err(FemError::Constraint { dof: 1, .. })
    ));
}
