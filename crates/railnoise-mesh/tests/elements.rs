//! Cell tables and geometric shape functions of every cell type.

use approx::assert_abs_diff_eq;
use railnoise_mesh::shape::{self, cell_measure, map_point, quadrature, shape};
use railnoise_mesh::{CellType, ALL_CELL_TYPES};

#[test]
fn shape_functions_are_nodal_and_sum_to_one() {
    for ct in ALL_CELL_TYPES {
        let refs = ct.reference_nodes();
        assert_eq!(refs.len(), ct.n_nodes(), "{ct}");
        for (j, xj) in refs.iter().enumerate() {
            let s = shape(ct, *xj);
            for i in 0..ct.n_nodes() {
                let expect = if i == j { 1.0 } else { 0.0 };
                assert_abs_diff_eq!(s.values[i], expect, epsilon = 1e-12);
            }
        }
        let xi = [0.21, 0.17, 0.13];
        let s = shape(ct, xi);
        assert_abs_diff_eq!(
            s.values[..ct.n_nodes()].iter().sum::<f64>(),
            1.0,
            epsilon = 1e-12
        );
        for k in 0..ct.dim() {
            let g: f64 = (0..ct.n_nodes()).map(|i| s.gradients[i][k]).sum();
            assert_abs_diff_eq!(g, 0.0, epsilon = 1e-12);
        }
    }
}

#[test]
fn gradients_match_finite_differences() {
    let h = 1e-6;
    for ct in ALL_CELL_TYPES {
        let xi = [0.23, 0.31, 0.17];
        let s = shape(ct, xi);
        for k in 0..ct.dim() {
            let mut p = xi;
            let mut m = xi;
            p[k] += h;
            m[k] -= h;
            let (sp, sm) = (shape(ct, p), shape(ct, m));
            for i in 0..ct.n_nodes() {
                let fd = (sp.values[i] - sm.values[i]) / (2.0 * h);
                assert!(
                    (fd - s.gradients[i][k]).abs() < 1e-7,
                    "{ct} node {i} dir {k}: {fd} vs {}",
                    s.gradients[i][k]
                );
            }
        }
    }
}

#[test]
fn reference_cells_have_the_right_measure_and_positive_orientation() {
    let expected = |ct: CellType| match ct.linear() {
        CellType::Line2 => 2.0,
        CellType::Tri3 => 0.5,
        CellType::Quad4 => 4.0,
        CellType::Tet4 => 1.0 / 6.0,
        CellType::Hex8 => 8.0,
        _ => 1.0,
    };
    for ct in ALL_CELL_TYPES {
        let refs = ct.reference_nodes();
        assert_abs_diff_eq!(cell_measure(ct, refs), expected(ct), epsilon = 1e-12);
        let w: f64 = quadrature(ct, 3).iter().map(|q| q.1).sum();
        assert_abs_diff_eq!(w, expected(ct), epsilon = 1e-12);
    }
}

#[test]
fn faces_point_outward_and_match_their_type() {
    for ct in ALL_CELL_TYPES.into_iter().filter(|c| c.dim() == 3) {
        let refs = ct.reference_nodes();
        let centre = map_point(ct, refs, shape::reference_centre(ct));
        for f in 0..ct.face_corners().len() {
            let nodes = ct.face_nodes(f).unwrap();
            let ft = ct.face_type(f).unwrap();
            assert_eq!(nodes.len(), ft.n_nodes(), "{ct} face {f}");
            let fc: Vec<[f64; 3]> = nodes.iter().map(|&i| refs[i]).collect();
            // the face's own nodes must reproduce its mid-points (ordering check)
            for (i, fr) in ft.reference_nodes().iter().enumerate() {
                let x = map_point(ft, &fc, *fr);
                for k in 0..3 {
                    assert_abs_diff_eq!(x[k], fc[i][k], epsilon = 1e-12);
                }
            }
            let fcen = map_point(ft, &fc, shape::reference_centre(ft));
            let j = shape::jacobian(ft, &fc, shape::reference_centre(ft));
            let n = shape::cross(j[0], j[1]);
            assert!(
                shape::dot(n, shape::sub(fcen, centre)) > 0.0,
                "{ct} face {f} points inward"
            );
        }
    }
}

#[test]
fn gmsh_and_vtk_permutations_are_permutations() {
    for ct in ALL_CELL_TYPES {
        for p in [ct.from_gmsh_permutation(), ct.to_vtk_permutation()]
            .into_iter()
            .flatten()
        {
            let mut s = p.to_vec();
            s.sort();
            assert_eq!(s, (0..ct.n_nodes()).collect::<Vec<_>>(), "{ct}");
        }
        assert_eq!(CellType::from_gmsh_id(ct.gmsh_id()), Some(ct));
    }
}
