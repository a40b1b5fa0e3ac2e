//! Error paths: each bad input is a named error variant, never a panic.

mod common;

use common::{unit_cube, Family};
use railnoise_fem::{
    Assembler, BodyLoad, CellType, FaceValues, FeSpace, FeValues, FemError, Laplace,
    QuadratureRule, Shape, MAX_DEGREE,
};

#[test]
fn an_inverted_element_names_its_index_and_jacobian() {
    let mut space = unit_cube(2, Family::Hex, 1);
    // Swap two nodes of cell 5: the map folds over.
    let conn: Vec<usize> = space.blocks()[0].connectivity().to_vec();
    let mut bad = conn.clone();
    bad.swap(5 * 8, 5 * 8 + 6);
    let mut s = FeSpace::new(space.nodes().to_vec(), 1).unwrap();
    s.add_cells("cube", CellType::Hex8, bad).unwrap();
    let asm = Assembler::new(&s).unwrap();
    match asm.matrix(&s, &Laplace { coefficient: 1.0 }) {
        Err(FemError::InvertedElement {
            element,
            det,
            element_type,
            ..
        }) => {
            assert_eq!(element, 5);
            assert!(det <= 0.0);
            assert_eq!(element_type, "hex8");
        }
        other => panic!("expected InvertedElement, got {other:?}"),
    }
    // A collapsed (degenerate) tet: all four nodes in a plane.
    let mut fv = FeValues::with_degree(CellType::Tet4, 0).unwrap();
    let flat = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let e = fv.reinit(42, &flat).unwrap_err();
    assert!(
        matches!(e, FemError::InvertedElement { element: 42, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("det J"));
    // NaN coordinates.
    let nan = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, f64::NAN, 0.0],
        [0.0, 0.0, 1.0],
    ];
    assert!(matches!(
        fv.reinit(1, &nan),
        Err(FemError::InvertedElement { .. })
    ));
    assert!(matches!(
        FeSpace::new(vec![[0.0, f64::NAN, 0.0]], 1),
        Err(FemError::NonFinite { .. })
    ));
    // Wrong node count.
    assert!(matches!(
        fv.reinit(1, &flat[..3]),
        Err(FemError::SizeMismatch { .. })
    ));
    // A zero-area face.
    let mut ff = FaceValues::with_degree(CellType::Tri3, 0).unwrap();
    let line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    assert!(matches!(
        ff.reinit(3, &line),
        Err(FemError::InvertedElement { element: 3, .. })
    ));
    space.nodes_mut()[0] = [0.0; 3];
}

#[test]
fn bad_space_input_is_rejected() {
    let nodes = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    assert!(matches!(
        FeSpace::new(nodes.clone(), 0),
        Err(FemError::OutOfRange { .. })
    ));
    let mut s = FeSpace::new(nodes, 1).unwrap();
    assert!(matches!(
        s.add_cells("r", CellType::Tet4, vec![0, 1, 2]),
        Err(FemError::SizeMismatch { .. })
    ));
    assert!(matches!(
        s.add_cells("r", CellType::Tet4, vec![0, 1, 2, 9]),
        Err(FemError::IndexOutOfRange { index: 9, .. })
    ));
    assert!(matches!(
        s.add_faces("f", CellType::Tet4, vec![0, 1, 2, 3]),
        Err(FemError::UnsupportedElement { .. })
    ));
    s.add_cells("r", CellType::Tet4, vec![0, 1, 2, 3]).unwrap();
    match s.face_set("nope") {
        Err(FemError::UnknownName { name, .. }) => assert_eq!(name, "nope"),
        other => panic!("{other:?}"),
    }
    let asm = Assembler::new(&s).unwrap();
    let load = BodyLoad {
        f: |_x: [f64; 3]| 1.0,
        extra_degree: 0,
    };
    let mut short = vec![0.0; 2];
    assert!(matches!(
        asm.add_vector(&s, &load, &mut short),
        Err(FemError::SizeMismatch { .. })
    ));
    // A scalar load on a vector space.
    let v = unit_cube(1, Family::Tet, 3);
    let av = Assembler::new(&v).unwrap();
    assert!(matches!(
        av.vector(&v, &load),
        Err(FemError::SizeMismatch { .. })
    ));
    // A matrix from another pattern.
    let mut other = Assembler::new(&v).unwrap().zero_matrix::<f64>();
    assert!(matches!(
        asm.add_matrix(&s, &Laplace { coefficient: 1.0 }, &mut other),
        Err(FemError::PatternMismatch { .. })
    ));
}

#[test]
fn quadrature_and_element_queries_out_of_range() {
    assert!(matches!(
        QuadratureRule::new(Shape::Tetrahedron, MAX_DEGREE + 1),
        Err(FemError::OutOfRange { .. })
    ));
    assert!(matches!(
        QuadratureRule::on_face(CellType::Hex8, 6, 2),
        Err(FemError::OutOfRange { .. })
    ));
    assert!(CellType::Tet4.face_nodes(4).is_none());
    let tri_rule = QuadratureRule::new(Shape::Triangle, 2).unwrap();
    assert!(matches!(
        FeValues::new(CellType::Tet4, tri_rule.clone()),
        Err(FemError::UnsupportedElement { .. })
    ));
    assert!(matches!(
        FaceValues::new(CellType::Quad4, tri_rule),
        Err(FemError::UnsupportedElement { .. })
    ));
}
