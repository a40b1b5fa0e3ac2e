//! Generators: region volumes against exact values and convergence at the element order's rate.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use railnoise_mesh::{
    box_mesh, cylindrical_shell, quarter_cylinder_ogrid, spherical_shell, Axis, CellType, Mesh,
    MeshError, SphereSector, WavelengthSizing,
};

fn clean(m: &Mesh) {
    let r = m.validate().unwrap();
    assert!(
        r.is_clean(),
        "{:?}",
        (
            r.inverted.first(),
            r.degenerate.first(),
            r.unused_nodes.len(),
            r.duplicate_nodes.len()
        )
    );
}

#[test]
fn graded_boxes_have_exact_volume_and_face_areas() {
    let x = Axis::graded(0.0, 2.0, 5, 4.0).unwrap();
    let y = Axis::uniform(-0.5, 0.5, 3).unwrap();
    let z = Axis::graded(1.0, 1.5, 4, 0.25).unwrap();
    let h0 = x.points[1] - x.points[0];
    let hl = x.points[5] - x.points[4];
    assert_relative_eq!(hl / h0, 4.0, max_relative = 1e-12);
    for ct in [
        CellType::Hex8,
        CellType::Hex20,
        CellType::Hex27,
        CellType::Tet4,
        CellType::Tet10,
    ] {
        let m = box_mesh(&x, &y, &z, ct, "air").unwrap();
        clean(&m);
        let per_hex = if ct.is_simplex() { 6 } else { 1 };
        assert_eq!(m.n_cells(), 5 * 3 * 4 * per_hex);
        assert_relative_eq!(m.region_measure("air").unwrap(), 1.0, max_relative = 1e-12);
        assert_relative_eq!(
            m.face_set_measure("x_min").unwrap(),
            0.5,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            m.face_set_measure("z_max").unwrap(),
            2.0,
            max_relative = 1e-12
        );
        // outward normals
        for g in m.face_set_geometry("y_min").unwrap() {
            assert_relative_eq!(g.normal[1], -1.0, max_relative = 1e-12);
        }
        for g in m.face_set_geometry("z_max").unwrap() {
            assert_relative_eq!(g.normal[2], 1.0, max_relative = 1e-12);
        }
    }
}

fn rate(e1: f64, e2: f64) -> f64 {
    (e1 / e2).log2()
}

#[test]
fn spherical_shell_volume_converges_at_the_element_order() {
    let (ri, ro) = (1.0, 1.5);
    let exact = 4.0 / 3.0 * PI * (ro * ro * ro - ri * ri * ri) / 8.0;
    let mut errs = Vec::new();
    for ct in [
        CellType::Hex8,
        CellType::Hex27,
        CellType::Tet4,
        CellType::Tet10,
    ] {
        let e: Vec<f64> = [2, 4, 8]
            .iter()
            .map(|&n| {
                let m = spherical_shell(ri, ro, n, 2, SphereSector::Octant, ct).unwrap();
                clean(&m);
                (m.region_measure("shell").unwrap() - exact).abs() / exact
            })
            .collect();
        errs.push((ct, e));
    }
    for (ct, e) in &errs {
        let r = rate(e[1], e[2]);
        if ct.order() == 1 {
            assert!(r > 1.9 && r < 2.2, "{ct}: rate {r} errors {e:?}");
        } else {
            assert!(r > 3.8, "{ct}: rate {r} errors {e:?}");
        }
    }
}

#[test]
fn shell_sectors_and_face_sets() {
    let (ri, ro) = (0.5, 1.0);
    let full = spherical_shell(ri, ro, 4, 1, SphereSector::Full, CellType::Hex27).unwrap();
    clean(&full);
    let exact = 4.0 / 3.0 * PI * (ro.powi(3) - ri.powi(3));
    assert_relative_eq!(
        full.region_measure("shell").unwrap(),
        exact,
        max_relative = 2e-3
    );
    assert_relative_eq!(
        full.face_set_measure("outer").unwrap(),
        4.0 * PI,
        max_relative = 2e-3
    );
    assert!(full.face_set("symmetry_z0").is_err());
    let half = spherical_shell(ri, ro, 4, 1, SphereSector::Half, CellType::Hex20).unwrap();
    assert_relative_eq!(
        half.face_set_measure("symmetry_z0").unwrap(),
        PI * (ro * ro - ri * ri),
        max_relative = 2e-3
    );
    for g in half.face_set_geometry("symmetry_z0").unwrap() {
        assert_relative_eq!(g.normal[2], -1.0, max_relative = 1e-9);
    }
    for g in half.face_set_geometry("inner").unwrap() {
        let r = railnoise_mesh::shape::norm(g.centroid);
        assert!(railnoise_mesh::shape::dot(g.normal, g.centroid) / r < -0.99);
    }
    // quadratic nodes on the true sphere
    let q = spherical_shell(ri, ro, 2, 1, SphereSector::Quarter, CellType::Tet10).unwrap();
    for p in &q.nodes {
        let r = railnoise_mesh::shape::norm(*p);
        let on = [(r - ri).abs(), (r - 0.75).abs(), (r - ro).abs()];
        assert!(
            on.iter().any(|d| *d < 1e-12),
            "node off the spheres: r = {r}"
        );
    }
}

#[test]
fn cylindrical_shell_volume_converges() {
    let (ri, ro, len) = (0.2, 0.4, 0.3);
    let x = Axis::uniform(0.0, len, 2).unwrap();
    let exact = PI * (ro * ro - ri * ri) * len / 4.0;
    for ct in [CellType::Hex8, CellType::Hex20, CellType::Tet10] {
        let e: Vec<f64> = [2, 4, 8]
            .iter()
            .map(|&n| {
                let m = cylindrical_shell(ri, ro, PI / 2.0, n, 1, &x, ct).unwrap();
                clean(&m);
                (m.region_measure("shell").unwrap() - exact).abs() / exact
            })
            .collect();
        let r = rate(e[1], e[2]);
        let want = if ct.order() == 1 { 1.9 } else { 3.8 };
        assert!(r > want, "{ct}: rate {r}, errors {e:?}");
    }
    let full = cylindrical_shell(ri, ro, 2.0 * PI, 16, 2, &x, CellType::Hex27).unwrap();
    clean(&full);
    // Q2 geometry error of 16 cells per turn: about (π/8)^4/500 ≈ 5e-5
    assert_relative_eq!(
        full.region_measure("shell").unwrap(),
        4.0 * exact,
        max_relative = 1e-4
    );
    assert_relative_eq!(
        full.face_set_measure("inner").unwrap(),
        2.0 * PI * ri * len,
        max_relative = 1e-4
    );
    let quarter = cylindrical_shell(ri, ro, PI / 2.0, 4, 2, &x, CellType::Hex8).unwrap();
    assert_relative_eq!(
        quarter.face_set_measure("theta_min").unwrap(),
        (ro - ri) * len,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        quarter.face_set_measure("theta_max").unwrap(),
        (ro - ri) * len,
        max_relative = 1e-12
    );
}

#[test]
fn quarter_cylinder_ogrid_volume_and_faces() {
    let r = 4.25;
    let x = Axis::uniform(-1.0, 1.0, 2).unwrap();
    let exact = PI * r * r / 4.0 * 2.0;
    let mut e = Vec::new();
    for n in [2, 4, 8] {
        let m = quarter_cylinder_ogrid(r, [0.0, -0.7], n, n, &x, CellType::Hex27, "air").unwrap();
        clean(&m);
        e.push((m.region_measure("air").unwrap() - exact).abs() / exact);
        assert_relative_eq!(
            m.face_set_measure("symmetry_y0").unwrap(),
            2.0 * r,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            m.face_set_measure("bottom_z0").unwrap(),
            2.0 * r,
            max_relative = 1e-12
        );
    }
    assert!(rate(e[1], e[2]) > 3.8, "{e:?}");
}

#[test]
fn sizing_from_wavelength() {
    let s = WavelengthSizing {
        max_frequency_hz: 5000.0,
        sound_speed: 340.0,
        elements_per_wavelength: 10.0,
    };
    assert_relative_eq!(s.element_size().unwrap(), 0.0068, max_relative = 1e-12);
    let bad = WavelengthSizing {
        max_frequency_hz: f64::NAN,
        ..s
    };
    assert!(
        matches!(bad.element_size(), Err(MeshError::OutOfRange { field, .. }) if field == "max_frequency_hz")
    );
    assert!(matches!(
        Axis::uniform(1.0, 0.0, 3),
        Err(MeshError::OutOfRange { .. })
    ));
    assert!(matches!(
        spherical_shell(1.0, 2.0, 3, 1, SphereSector::Full, CellType::Hex8),
        Err(MeshError::OutOfRange { field, .. }) if field == "n_quarter"
    ));
    assert!(matches!(
        box_mesh(
            &Axis::uniform(0.0, 1.0, 1).unwrap(),
            &Axis::uniform(0.0, 1.0, 1).unwrap(),
            &Axis::uniform(0.0, 1.0, 1).unwrap(),
            CellType::Wedge6,
            "a"
        ),
        Err(MeshError::Unsupported { .. })
    ));
}

#[test]
fn curved_quadratic_cells_have_positive_jacobians_at_every_gauss_point() {
    use railnoise_mesh::shape::{cross, dot, jacobian, quadrature};
    let min_det = |m: &Mesh| {
        m.cells()
            .flat_map(|c| {
                let x = m.coords(c.nodes);
                quadrature(c.cell_type, 3).into_iter().map(move |(xi, _)| {
                    let j = jacobian(c.cell_type, &x, xi);
                    dot(cross(j[0], j[1]), j[2])
                })
            })
            .fold(f64::INFINITY, f64::min)
    };
    for sector in [
        SphereSector::Octant,
        SphereSector::Quarter,
        SphereSector::Full,
    ] {
        for (ro, nq, nr) in [(1.0, 2, 1), (2.0, 6, 3)] {
            for ct in [CellType::Hex27, CellType::Hex20, CellType::Tet10] {
                let m = spherical_shell(0.5, ro, nq, nr, sector, ct).unwrap();
                assert!(min_det(&m) > 0.0, "{ct} {sector:?} {ro} {nq} {nr}");
            }
        }
    }
    let x = Axis::uniform(0.0, 0.2, 2).unwrap();
    for angle in [PI / 2.0, PI, 2.0 * PI] {
        let m = cylindrical_shell(0.5, 1.0, angle, 4, 2, &x, CellType::Hex27).unwrap();
        assert!(min_det(&m) > 0.0, "cylinder {angle}");
    }
}

/// A request beyond the memory limit is refused from its estimate, before allocating (the
/// limit is this test binary's: 4 GiB, far above what the other tests here need).
#[test]
fn a_huge_mesh_is_refused_before_it_is_allocated() {
    railnoise_core::memory::set_memory_limit(4 << 30);
    // 300³ hex27 cells: about 5.8 GB of connectivity alone
    let axis = Axis::uniform(0.0, 1.0, 300).unwrap();
    let t = std::time::Instant::now();
    match box_mesh(&axis, &axis, &axis, CellType::Hex27, "air") {
        Err(MeshError::Core(railnoise_core::CoreError::InsufficientMemory(m))) => {
            assert!(m.what.contains("27000000 hex27 cells"), "{}", m.what);
            assert_eq!(m.limit_from, "--max-memory");
        }
        other => panic!("{:?}", other.map(|m| m.n_nodes())),
    }
    // refused from the estimate: no time spent filling gigabytes
    assert!(t.elapsed().as_secs_f64() < 5.0);
    // a .msh header claiming 10⁹ nodes likewise
    let head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1000000000 1 1000000000\n";
    assert!(matches!(
        railnoise_mesh::gmsh::parse_msh(head.as_bytes(), "big.msh"),
        Err(MeshError::Core(
            railnoise_core::CoreError::InsufficientMemory(_)
        ))
    ));
    // a small mesh still builds under the same limit
    let small = Axis::uniform(0.0, 1.0, 4).unwrap();
    assert!(box_mesh(&small, &small, &small, CellType::Hex27, "air").is_ok());
}
