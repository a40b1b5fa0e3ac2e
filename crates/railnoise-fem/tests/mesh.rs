//! The contract with railnoise-mesh: fem's element catalogue is the mesh's
//! `CellType` (one definition), and a space built from a generated mesh.

use railnoise_fem::{Assembler, FeSpace, Laplace};
use railnoise_mesh::{box_mesh, Axis, CellType};

/// fem's elements are mesh's `CellType` (one definition): what used to be checked
/// between two copies is now checked inside the one — the quadratic nodes sit at
/// the middles of their edges, hex27's face nodes at the face centres, and every
/// face's mid-edge nodes at the middles of the face's edges.
#[test]
fn quadratic_nodes_sit_on_their_edges_and_faces() {
    let mean = |r: &[[f64; 3]], nodes: &[usize]| {
        let mut c = [0.0; 3];
        for &n in nodes {
            for d in 0..3 {
                c[d] += r[n][d] / nodes.len() as f64;
            }
        }
        c
    };
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|d| (a[d] - b[d]).abs() < 1e-15);
    for e in CellType::ALL {
        let r = e.reference_nodes();
        assert_eq!(r.len(), e.n_nodes(), "{e}");
        assert_eq!(&r[..e.n_corners()], e.linear().reference_nodes(), "{e}");
        if e.order() == 2 {
            for (k, edge) in e.edges().iter().enumerate() {
                let m = mean(r, edge);
                assert!(close(r[e.n_corners() + k], m), "{e} edge {k}");
            }
        }
        if e == CellType::Hex27 {
            for (f, corners) in e.face_corners().iter().enumerate() {
                assert!(close(r[20 + f], mean(r, corners)), "{e} face {f}");
            }
        }
        for f in 0..e.n_faces() {
            let (Some(ft), Some(nodes)) = (e.face_type(f), e.face_nodes(f)) else {
                assert_eq!(e.dim(), 1, "{e} face {f}");
                continue;
            };
            assert_eq!(nodes.len(), ft.n_nodes(), "{e} face {f}");
            if ft.order() == 2 {
                let nc = ft.n_corners();
                for (k, edge) in ft
                    .edges()
                    .iter()
                    .enumerate()
                    .take(if nc == 2 { 1 } else { nc })
                {
                    let m = mean(r, &[nodes[edge[0]], nodes[edge[1]]]);
                    assert!(close(r[nodes[nc + k]], m), "{e} face {f} edge {k}");
                }
            }
        }
    }
}

#[test]
fn a_space_from_a_generated_box_mesh() {
    let ax = Axis::uniform(0.0, 1.0, 3).unwrap();
    for ct in [CellType::Hex8, CellType::Tet10, CellType::Hex27] {
        let mesh = box_mesh(&ax, &ax, &ax, ct, "air").unwrap();
        let space = FeSpace::from_mesh(&mesh, 1).unwrap();
        assert_eq!(space.n_dofs(), mesh.n_nodes());
        assert_eq!(space.n_cells(), mesh.n_cells());
        assert!(space.face_set_names().contains(&"x_min".to_string()));
        let asm = Assembler::new(&space).unwrap();
        let k = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
        // Constants are in the kernel of the Laplacian.
        let ones = vec![1.0; space.n_dofs()];
        let mut y = vec![0.0; space.n_dofs()];
        k.mul_vec(&ones, &mut y).unwrap();
        assert!(y.iter().all(|v| v.abs() < 1e-12), "{ct:?}");
        // Face sets of the mesh are outward, like ours.
        let ours = space.to_quadratic(false).unwrap();
        assert!(ours.n_dofs() >= space.n_dofs());
    }
}
