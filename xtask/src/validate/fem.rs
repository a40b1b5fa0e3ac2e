//! railnoise-fem: deal.II-style convergence tables of the manufactured
//! model problems −Δu = f (real) and −Δu − k²u = f (complex k²) on the
//! unit cube, Dirichlet data on the whole boundary, mildly distorted
//! (curved) meshes, for every 3-D element type.

use railnoise_fem::verification::{cube_space, solve_model_problem, ExpSinCos, ModelSolve};
use railnoise_fem::{
    c64, rate, Assembler, CellType, FillOrdering, Laplace, LinearSolver, Mass, Scalar, SparseLblt,
    SparseLu,
};

use super::{Comparison, Section, Table};

const SOLIDS: [CellType; 7] = [
    CellType::Tet4,
    CellType::Tet10,
    CellType::Hex8,
    CellType::Hex20,
    CellType::Hex27,
    CellType::Wedge6,
    CellType::Wedge15,
];

fn study<T: Scalar>(
    problem: &str,
    et: CellType,
    exact: &ExpSinCos,
    k2: c64,
) -> Result<(Table, Vec<Comparison>), String> {
    let cycles: Vec<usize> = if et.order() == 1 {
        vec![4, 8, 16, 32]
    } else {
        vec![2, 4, 8, 16]
    };
    let mut rows = Vec::new();
    let mut runs: Vec<ModelSolve> = Vec::new();
    for (c, &n) in cycles.iter().enumerate() {
        let space = cube_space(et, n, 0.03).map_err(|e| e.to_string())?;
        let r = solve_model_problem::<T>(&space, exact, k2).map_err(|e| e.to_string())?;
        let (rl, rh) = match runs.last() {
            Some(p) => (
                format!("{:.2}", rate(p.h, p.errors.l2, r.h, r.errors.l2)),
                format!("{:.2}", rate(p.h, p.errors.h1, r.h, r.errors.h1)),
            ),
            None => ("-".into(), "-".into()),
        };
        rows.push(vec![
            c.to_string(),
            format!("{:.4e}", r.h),
            r.n_dofs.to_string(),
            format!("{:.3e}", r.errors.l2),
            rl,
            format!("{:.3e}", r.errors.h1),
            rh,
        ]);
        runs.push(r);
    }
    let p = et.order() as f64;
    let (a, b) = (&runs[runs.len() - 2], &runs[runs.len() - 1]);
    let comparisons = vec![
        Comparison {
            quantity: format!("{problem} {et}: L2 rate, last two cycles"),
            measured: rate(a.h, a.errors.l2, b.h, b.errors.l2),
            reference: p + 1.0,
            unit: "-".into(),
            source: "a priori estimate, O(h^{p+1})".into(),
            tolerance: Some(0.15),
        },
        Comparison {
            quantity: format!("{problem} {et}: H1 rate, last two cycles"),
            measured: rate(a.h, a.errors.h1, b.h, b.errors.h1),
            reference: p,
            unit: "-".into(),
            source: "a priori estimate, O(h^p)".into(),
            tolerance: Some(0.15),
        },
    ];
    let table = Table {
        name: format!("fem_{}_{}", problem.to_lowercase(), et.name()),
        headers: ["cycle", "h", "dofs", "L2", "rate", "H1", "rate"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        rows,
    };
    Ok((table, comparisons))
}

/// Fill of the LBLᵀ and LU factors of the P2-tet Helmholtz matrix
/// K − (100 − i)M per fill-reducing ordering, and the agreement of the
/// solutions (small sizes: fills are exact counts, no timings here).
fn orderings() -> Result<Section, String> {
    let e = |e: railnoise_fem::FemError| e.to_string();
    let mut rows = Vec::new();
    let mut comparisons = Vec::new();
    for n in [4usize, 6, 8] {
        let space = cube_space(CellType::Tet10, n, 0.0).map_err(e)?;
        let asm = Assembler::new(&space).map_err(e)?;
        let k = asm
            .matrix(&space, &Laplace { coefficient: 1.0 })
            .map_err(e)?;
        let m = asm.matrix(&space, &Mass { coefficient: 1.0 }).map_err(e)?;
        let mut a = asm.zero_matrix::<c64>();
        a.set_linear_combination(&[(c64::new(1.0, 0.0), &k), (-c64::new(100.0, 1.0), &m)])
            .map_err(e)?;
        let b: Vec<c64> = (0..a.n()).map(|i| c64::new(1.0, (i % 7) as f64)).collect();
        let mut fills = Vec::new();
        let mut sols: Vec<Vec<c64>> = Vec::new();
        for o in [FillOrdering::Faer, FillOrdering::NestedDissection] {
            let mut ld = SparseLblt::<c64>::new().with_ordering(o);
            ld.analyse(asm.pattern()).map_err(e)?;
            ld.factorise(&a).map_err(e)?;
            let mut x = b.clone();
            ld.solve_in_place(&mut x).map_err(e)?;
            let mut lu = SparseLu::<c64>::new().with_ordering(o);
            lu.analyse(asm.pattern()).map_err(e)?;
            lu.factorise(&a).map_err(e)?;
            let mut y = b.clone();
            lu.solve_in_place(&mut y).map_err(e)?;
            fills.push((
                ld.stats().nnz_factor.unwrap_or(0),
                lu.stats().nnz_factor.unwrap_or(0),
            ));
            sols.push(x);
            sols.push(y);
        }
        let scale = sols[0].iter().map(|v| v.norm()).fold(0.0, f64::max);
        let diff = sols[1..]
            .iter()
            .flat_map(|s| s.iter().zip(&sols[0]).map(|(p, q)| (p - q).norm()))
            .fold(0.0, f64::max)
            / scale;
        rows.push(vec![
            a.n().to_string(),
            a.nnz().to_string(),
            fills[0].0.to_string(),
            fills[1].0.to_string(),
            format!("{:.2}", fills[1].0 as f64 / fills[0].0 as f64),
            fills[0].1.to_string(),
            fills[1].1.to_string(),
            format!("{:.2}", fills[1].1 as f64 / fills[0].1 as f64),
            format!("{diff:.1e}"),
        ]);
        if n == 8 {
            comparisons.push(Comparison {
                quantity: format!(
                    "{} DOFs: largest relative difference of the four solutions",
                    a.n()
                ),
                measured: diff,
                reference: 0.0,
                unit: "-".into(),
                source: "the ordering must not change the solution beyond rounding".into(),
                tolerance: Some(1e-10),
            });
            comparisons.push(Comparison {
                quantity: format!("{} DOFs: LBLT fill, nested dissection / AMD", a.n()),
                measured: fills[1].0 as f64 / fills[0].0 as f64,
                reference: 1.0,
                unit: "-".into(),
                source: "informative (below 1: dissection wins; 0.47 at 10^5 DOFs)".into(),
                tolerance: None,
            });
        }
    }
    Ok(Section {
        title: "Fill-reducing orderings of the 3-D Helmholtz matrix (railnoise-fem)".into(),
        text: "K − (100 − i)M, P2 tetrahedra on the unit cube. nnz(L) of the LBLᵀ factor of the \
               real-equivalent 2N system, and for the LU the nnz of chol(AᵀA) under the column \
               ordering (the bound on the LU factors' structure), with faer's ordering (AMD / \
               COLAMD) and railnoise's nested dissection (the default). Timings to 2·10⁵ DOFs: \
               `RAILNOISE_BENCH_SCALING=1 cargo bench -p railnoise-benches --bench fem` and the \
               railnoise-fem manual."
            .into(),
        comparisons,
        tables: vec![Table {
            name: "fem_orderings".into(),
            headers: [
                "dofs",
                "nnz(A)",
                "LBLT nnz(L) AMD",
                "LBLT nnz(L) ND",
                "ratio",
                "LU bound COLAMD",
                "LU bound ND",
                "ratio",
                "max rel. diff",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            rows,
        }],
    })
}

pub fn sections() -> Result<Vec<Section>, String> {
    let poisson = ExpSinCos {
        a: 0.5,
        b: 1.3,
        c: 0.2,
        d: 0.9,
        scale: c64::new(1.0, 0.0),
    };
    let helmholtz = ExpSinCos {
        a: 0.3,
        b: 2.5,
        c: 0.4,
        d: 2.0,
        scale: c64::new(1.0, 0.5),
    };
    let k2 = c64::new(3.5 * 3.5, 0.4);
    let mut out = Vec::new();
    for (problem, text) in [
        (
            "Poisson",
            "−Δu = f on the unit cube, u = e^{x/2} sin(1.3y + 0.2) cos(0.9z), Dirichlet data on \
             the whole boundary; meshes distorted by a smooth map of amplitude 0.03 (curved \
             isoparametric cells for p = 2). L2 and H1-seminorm errors by quadrature of degree \
             2p + 4; h is the longest edge. Expected rates: L2 p + 1, H1 p.",
        ),
        (
            "Helmholtz",
            "−Δu − k²u = f with k² = 12.25 + 0.4i (complex, non-Hermitian system, faer LU), \
             u = (1 + 0.5i) e^{0.3x} sin(2.5y + 0.4) cos(2z), same meshes and norms.",
        ),
    ] {
        for et in SOLIDS {
            let (t, c) = if problem == "Poisson" {
                study::<f64>(problem, et, &poisson, c64::new(0.0, 0.0))?
            } else {
                study::<c64>(problem, et, &helmholtz, k2)?
            };
            out.push(Section {
                title: format!("FE convergence: {problem}, {et} (railnoise-fem)"),
                text: text.to_string(),
                comparisons: c,
                tables: vec![t],
            });
        }
    }
    out.push(orderings()?);
    Ok(out)
}
