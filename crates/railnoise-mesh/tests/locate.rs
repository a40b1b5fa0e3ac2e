//! Point location, interpolation and surface transfer.

use std::f64::consts::PI;

use approx::assert_abs_diff_eq;
use railnoise_core::c64;
use railnoise_mesh::{
    box_mesh, cylindrical_shell, spherical_shell, Axis, CellType, PointLocator, SphereSector,
    Transfer,
};

/// A small deterministic generator (xorshift), so tests need no extra crate.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn random_points_are_found_in_the_right_cell() {
    let (nx, ny, nz) = (7, 5, 4);
    let x = Axis::uniform(0.0, 1.4, nx).unwrap();
    let y = Axis::uniform(-0.5, 0.5, ny).unwrap();
    let z = Axis::uniform(0.0, 0.8, nz).unwrap();
    let mut rng = Rng(0x9e3779b97f4a7c15);
    for ct in [CellType::Hex8, CellType::Hex27, CellType::Tet10] {
        let m = box_mesh(&x, &y, &z, ct, "air").unwrap();
        let loc = PointLocator::new(&m).unwrap();
        assert_eq!(loc.len(), m.n_cells());
        for _ in 0..300 {
            let p = [1.4 * rng.next(), rng.next() - 0.5, 0.8 * rng.next()];
            let l = loc.locate(p).expect("inside the box");
            // the hex index follows from the coordinates (structured order, 6 tets per hex)
            let (i, j, k) = (
                (p[0] / 0.2) as usize,
                ((p[1] + 0.5) / 0.2) as usize,
                (p[2] / 0.2) as usize,
            );
            let hex = i + nx * (j + ny * k);
            let per = if ct.is_simplex() { 6 } else { 1 };
            assert_eq!(l.cell / per, hex, "{ct} at {p:?}");
            for d in 0..3 {
                assert_abs_diff_eq!(l.point[d], p[d], epsilon = 1e-12);
            }
            // a linear field is interpolated exactly
            let f: Vec<f64> = m
                .nodes
                .iter()
                .map(|q| 1.0 + 2.0 * q[0] - q[1] + 0.5 * q[2])
                .collect();
            let v = loc.interpolate(&l, &f).unwrap();
            assert_abs_diff_eq!(v, 1.0 + 2.0 * p[0] - p[1] + 0.5 * p[2], epsilon = 1e-12);
        }
        assert!(loc.locate([2.0, 0.0, 0.0]).is_none());
        assert!(loc.locate([f64::NAN, 0.0, 0.0]).is_none());
    }
}

#[test]
fn curved_quadratic_cells_locate_points() {
    let m = spherical_shell(1.0, 2.0, 4, 2, SphereSector::Octant, CellType::Hex27).unwrap();
    let loc = PointLocator::new(&m).unwrap();
    // isoparametric: the coordinate fields are reproduced exactly on curved cells
    let f: Vec<c64> = m
        .nodes
        .iter()
        .map(|q| c64::new(q[0] - q[1], 2.0 * q[2]))
        .collect();
    let mut rng = Rng(12345);
    let mut found = 0;
    for _ in 0..200 {
        let r = 1.0 + rng.next();
        let (th, ph) = (0.5 * PI * rng.next(), 0.5 * PI * rng.next());
        let p = [
            r * th.sin() * ph.cos(),
            r * th.sin() * ph.sin(),
            r * th.cos(),
        ];
        if let Some(l) = loc.locate(p) {
            found += 1;
            let v = loc.interpolate(&l, &f).unwrap();
            assert_abs_diff_eq!(v.re, p[0] - p[1], epsilon = 1e-10);
            assert_abs_diff_eq!(v.im, 2.0 * p[2], epsilon = 1e-10);
        }
    }
    // the cells' curved faces follow the sphere only to O(h³): a few points near r = 1 or 2 may fall outside
    assert!(found >= 190, "{found}");
}

#[test]
fn surface_transfer_between_non_conforming_meshes_converges() {
    let x = Axis::uniform(0.0, 0.5, 4).unwrap();
    let fine = cylindrical_shell(
        0.3,
        0.4,
        PI / 2.0,
        24,
        1,
        &Axis::uniform(0.0, 0.5, 10).unwrap(),
        CellType::Hex8,
    )
    .unwrap();
    let f = |p: [f64; 3]| (3.0 * p[1]).sin() + p[0] * p[2];
    let mut errs = Vec::new();
    for n in [6, 12] {
        let src = cylindrical_shell(0.3, 0.4, PI / 2.0, n, 1, &x, CellType::Hex20).unwrap();
        let field: Vec<f64> = src.nodes.iter().map(|&p| f(p)).collect();
        let t = Transfer::between_surfaces(&src, &["outer"], &fine, &["outer"]).unwrap();
        let out = t.apply(&field).unwrap();
        let mut e: f64 = 0.0;
        for (i, row) in t.rows.iter().enumerate() {
            if !row.is_empty() {
                e = e.max((out[i] - f(fine.nodes[i])).abs());
                assert!(t.gaps[i] < 2e-3, "gap {}", t.gaps[i]);
            }
        }
        errs.push(e);
    }
    // quadratic source faces: error falls at least ~h³ (geometry) / h³ (field)
    assert!(errs[1] < errs[0] / 6.0, "{errs:?}");
    assert!(errs[1] < 1e-3, "{errs:?}");
    let bad = Transfer::to_points(&fine, &["outer"], &[[0.0; 3]]).unwrap();
    assert!(bad.apply(&[1.0; 3]).is_err());
}

#[test]
fn from_cells_locates_like_new_and_rejects_bad_cells() {
    let x = Axis::uniform(0.0, 1.0, 2).unwrap();
    let mesh = box_mesh(&x, &x, &x, CellType::Tet10, "air").unwrap();
    let cells: Vec<(CellType, Vec<usize>)> = mesh
        .cells()
        .map(|c| (c.cell_type, c.nodes.to_vec()))
        .collect();
    let a = PointLocator::new(&mesh).unwrap();
    let b = PointLocator::from_cells(mesh.nodes.clone(), cells.clone()).unwrap();
    for p in [[0.1, 0.2, 0.3], [0.9, 0.5, 0.05], [0.5, 0.5, 0.5]] {
        let (la, lb) = (a.locate(p).unwrap(), b.locate(p).unwrap());
        assert_eq!(la.cell, lb.cell);
        assert!((0..3).all(|k| (la.point[k] - p[k]).abs() < 1e-12));
    }
    let mut bad = cells.clone();
    bad[3].1[2] = mesh.nodes.len();
    match PointLocator::from_cells(mesh.nodes.clone(), bad) {
        Err(railnoise_mesh::MeshError::NodeIndexOutOfRange { cell: 3, node, .. }) => {
            assert_eq!(node, mesh.nodes.len())
        }
        other => panic!("expected NodeIndexOutOfRange, got {other:?}"),
    }
    let mut short = cells;
    short[0].1.pop();
    assert!(matches!(
        PointLocator::from_cells(mesh.nodes.clone(), short),
        Err(railnoise_mesh::MeshError::OutOfRange { .. })
    ));
}
