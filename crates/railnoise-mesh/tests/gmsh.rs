//! Gmsh MSH 4.1 import of a fixture made by Gmsh (`fixtures/mesh/box_sphere.geo`), ASCII and
//! binary, round trip through the writer, and errors with line numbers and byte offsets.

use std::f64::consts::PI;
use std::path::PathBuf;

use approx::assert_relative_eq;
use railnoise_mesh::gmsh::{msh_string, parse_msh};
use railnoise_mesh::{read_msh, CellType, MeshError};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/mesh")
        .join(name)
}

#[test]
fn gmsh_fixture_is_imported_with_its_physical_groups() {
    let m = read_msh(&fixture("box_sphere.msh")).unwrap();
    let air = m.region("air").unwrap();
    assert_eq!(air.id, 7);
    assert_eq!(air.blocks.len(), 1);
    assert_eq!(air.blocks[0].cell_type, CellType::Tet10);
    assert_eq!(m.face_set("sphere").unwrap().id, 11);
    assert_eq!(
        m.face_set("outer").unwrap().blocks[0].cell_type,
        CellType::Tri6
    );
    assert_eq!(m.node_set("corner").unwrap().nodes.len(), 1);
    let r = m.validate().unwrap();
    assert!(
        r.inverted.is_empty() && r.degenerate.is_empty(),
        "{:?}",
        r.inverted.first()
    );
    // the tet10 node order is converted: volumes are positive and add up
    let exact = 8.0 - 4.0 / 3.0 * PI * 0.125;
    assert_relative_eq!(m.region_measure("air").unwrap(), exact, max_relative = 2e-3);
    assert_relative_eq!(
        m.face_set_measure("outer").unwrap(),
        24.0,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        m.face_set_measure("sphere").unwrap(),
        PI,
        max_relative = 1e-2
    );
}

#[test]
fn binary_and_ascii_files_agree() {
    let a = read_msh(&fixture("box_sphere.msh")).unwrap();
    let b = read_msh(&fixture("box_sphere_bin.msh")).unwrap();
    assert_eq!(a.n_nodes(), b.n_nodes());
    for (p, q) in a.nodes.iter().zip(&b.nodes) {
        for k in 0..3 {
            assert_eq!(p[k], q[k], "{p:?} vs {q:?}");
        }
    }
    assert_eq!(a.regions, b.regions);
    assert_eq!(a.face_sets, b.face_sets);
    assert_eq!(a.node_sets, b.node_sets);
}

#[test]
fn fixture_round_trips_through_the_writer() {
    let a = read_msh(&fixture("box_sphere.msh")).unwrap();
    let text = msh_string(&a).unwrap();
    let b = parse_msh(text.as_bytes(), "roundtrip.msh").unwrap();
    assert_eq!(a.nodes, b.nodes);
    assert_eq!(a.regions, b.regions);
    assert_eq!(a.face_sets, b.face_sets);
    assert_eq!(a.node_sets, b.node_sets);
    // a generated hex27 / wedge mesh survives too (Gmsh node orders both ways)
    let g = railnoise_mesh::spherical_shell(
        1.0,
        2.0,
        2,
        1,
        railnoise_mesh::SphereSector::Octant,
        CellType::Hex27,
    )
    .unwrap();
    let h = parse_msh(msh_string(&g).unwrap().as_bytes(), "shell.msh").unwrap();
    assert_eq!(g.nodes, h.nodes);
    assert_eq!(g.regions, h.regions);
    assert_eq!(g.face_sets, h.face_sets);
}

#[test]
fn malformed_files_name_the_line_or_offset() {
    let text = std::fs::read_to_string(fixture("box_sphere.msh")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let el = lines.iter().position(|l| *l == "$Elements").unwrap();
    // replace the element type of the first block (a point) by a pyramid (7)
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    bad[el + 2] = "0 1 7 1".into();
    let e = parse_msh(bad.join("\n").as_bytes(), "bad.msh").unwrap_err();
    match e {
        MeshError::Parse { line, message, .. } => {
            assert!(
                message.contains("unsupported Gmsh element type 7"),
                "{message}"
            );
            assert!((line as i64 - (el as i64 + 3)).abs() <= 1, "line {line}");
        }
        other => panic!("{other:?}"),
    }
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let nodes = lines.iter().position(|l| *l == "$Nodes").unwrap();
    bad[nodes + 1] = "1 x 1 2".into();
    match parse_msh(bad.join("\n").as_bytes(), "bad.msh").unwrap_err() {
        MeshError::Parse { line, .. } => assert_eq!(line, nodes + 2),
        other => panic!("{other:?}"),
    }
    // an unknown node tag in the last element line is reported at that line (was line 0)
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let end = lines.iter().position(|l| *l == "$EndElements").unwrap();
    let mut fields: Vec<String> = bad[end - 1].split_whitespace().map(String::from).collect();
    *fields.last_mut().unwrap() = "987654321".into();
    bad[end - 1] = fields.join(" ");
    match parse_msh(bad.join("\n").as_bytes(), "bad.msh").unwrap_err() {
        MeshError::Parse { line, message, .. } => {
            assert!(message.contains("unknown node tag 987654321"), "{message}");
            assert_eq!(line, end, "{message}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        parse_msh(b"$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", "old.msh"),
        Err(MeshError::Parse { line: 2, .. })
    ));
    assert!(matches!(
        parse_msh(b"hello", "x.msh"),
        Err(MeshError::Parse { line: 1, .. })
    ));
    let bin = std::fs::read(fixture("box_sphere_bin.msh")).unwrap();
    let cut = bin.len() / 2;
    match parse_msh(&bin[..cut], "cut.msh").unwrap_err() {
        MeshError::ParseBinary { offset, .. } => assert!(offset <= cut && offset > 100),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        read_msh(&fixture("missing.msh")),
        Err(MeshError::Io { .. })
    ));
}

#[test]
fn wheel_rail_air_fixture_is_body_fitted_and_named() {
    use railnoise_mesh::{chn60_profile, crh3_wheel_profile};
    let m = read_msh(&fixture("wheel_rail_air.msh")).unwrap();
    let r = m.validate().unwrap();
    assert!(
        r.inverted.is_empty() && r.degenerate.is_empty(),
        "{:?}",
        r.inverted.first()
    );
    assert_eq!(m.region("air").unwrap().blocks[0].cell_type, CellType::Tet4);
    let len = 1.3;
    let perim = |p: &[[f64; 2]]| -> f64 {
        (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .sum()
    };
    // rail: perimeter × length (less the 1 mm-deep contact patch)
    let rail = m.face_set_measure("rail_surface_air").unwrap();
    assert_relative_eq!(rail, perim(&chn60_profile()) * len, max_relative = 0.01);
    // wheel: Pappus, 2π ∫ r ds over the profile outline
    let w = crh3_wheel_profile();
    let pappus: f64 = (0..w.len())
        .map(|i| {
            let (a, b) = (w[i], w[(i + 1) % w.len()]);
            2.0 * PI * 0.5 * (a[1] + b[1]) * (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum();
    let wheel = m.face_set_measure("wheel_surface_air").unwrap();
    assert_relative_eq!(wheel, pappus, max_relative = 0.02);
    // the air lies inside the quarter cylinder of radius 4.25 m about the centre line
    let (z0, r) = (-0.741, 4.25);
    assert_relative_eq!(
        m.face_set_measure("ground").unwrap(),
        (r - 1.475) * len,
        max_relative = 1e-9
    );
    for p in &m.nodes {
        assert!(p[1] >= -1e-9 && p[2] >= z0 - 1e-9 && p[1].hypot(p[2] - z0) <= r + 1e-6);
    }
    let arc = m.face_set_measure("arc").unwrap();
    assert_relative_eq!(arc, PI / 2.0 * r * len, max_relative = 0.01);
}
