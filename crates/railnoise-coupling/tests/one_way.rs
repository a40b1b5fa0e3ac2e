//! The one-way transfer: volume-velocity conservation to round-off on
//! non-conforming meshes, consistency with helmholtz's `NormalVelocity`, an
//! end-to-end pulsating sphere, and the error variants.

use railnoise_core::{c64, Air, ExactSolution};
use railnoise_coupling::{CouplingError, OneWayTransfer, SurfaceMotion, TransferOptions, Window};
use railnoise_fem::{AcousticSource, FeSpace, Par, SourceError};
use railnoise_helmholtz::exact::{Harmonic, PulsatingSphere};
use railnoise_helmholtz::infinite::Envelope;
use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec};
use railnoise_helmholtz::sources::NormalVelocity;
use railnoise_mesh::generate::{box_mesh, spherical_shell, Axis, SphereSector};
use railnoise_mesh::CellType;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// Air box z ∈ [0, 0.4] over the square [0, 1] × [0, 0.6] (Q2), structure
/// slab z ∈ [−0.1, 0] below it with other divisions and cell type.
fn boxes(structure_ct: CellType, shift: [f64; 2], nx_s: usize) -> (FeSpace, FeSpace) {
    let air = box_mesh(
        &Axis::uniform(0.0, 1.0, 5).unwrap(),
        &Axis::uniform(0.0, 0.6, 3).unwrap(),
        &Axis::uniform(0.0, 0.4, 2).unwrap(),
        CellType::Hex27,
        "air",
    )
    .unwrap();
    let st = box_mesh(
        &Axis::graded(shift[0], 1.0 + shift[0], nx_s, 1.3).unwrap(),
        &Axis::uniform(shift[1], 0.6 + shift[1], 4).unwrap(),
        &Axis::uniform(-0.1, 0.0, 1).unwrap(),
        structure_ct,
        "steel",
    )
    .unwrap();
    (
        FeSpace::from_mesh(&st, 3).unwrap(),
        fe_space_from_mesh(&air).unwrap(),
    )
}

/// Nodal displacement with u_z = f(x, y), u_x, u_y arbitrary (tangential:
/// they must not matter).
fn displacement(space: &FeSpace, f: impl Fn(f64, f64) -> f64) -> Vec<c64> {
    let mut u = vec![c64::new(0.0, 0.0); space.n_dofs()];
    for (i, p) in space.nodes().iter().enumerate() {
        u[space.dof(i, 0)] = c64::new(0.3 * p[1], 0.1);
        u[space.dof(i, 1)] = c64::new(-0.2, p[0]);
        u[space.dof(i, 2)] = c64::new(f(p[0], p[1]), 0.5 * f(p[1], p[0]));
    }
    u
}

#[test]
fn volume_velocity_is_conserved_to_round_off_on_non_conforming_faces() {
    let omega = 2.0 * std::f64::consts::PI * 500.0;
    for ct in [
        CellType::Hex8,
        CellType::Tet4,
        CellType::Hex20,
        CellType::Tet10,
    ] {
        // linear faces get twice the cells (their interpolant converges as h²)
        let nx = if ct.order() == 2 { 7 } else { 14 };
        let (st, air) = boxes(ct, [0.0, 0.0], nx);
        let t = OneWayTransfer::new(&st, "z_max", &air, "z_min", 1.225).unwrap();
        assert!(t.max_gap() < 1e-12, "{ct:?}: gap {}", t.max_gap());
        assert!((t.air_area() - 0.6).abs() < 1e-12 && (t.structure_area() - 0.6).abs() < 1e-12);
        let u = displacement(&st, |x, y| (3.0 * x).cos() * (2.0 * y).sin() + x * x * y);
        let motion = SurfaceMotion::Displacement(&u);
        let (q_s, q_raw) = t.volume_velocities(omega, motion).unwrap();
        let src = t.source(omega, motion).unwrap();
        // the correction makes the air side carry the structure's Q exactly
        let q_air = src.air_volume_velocity();
        assert!(
            (q_air - q_s).norm() <= 1e-13 * q_s.norm(),
            "{ct:?}: Q air {q_air} vs structure {q_s}"
        );
        assert_eq!(src.volume_velocity(), q_s);
        // the interpolation defect it removed is small but not zero
        let defect = (q_raw - q_s).norm() / q_s.norm();
        assert!(defect < 2e-2, "{ct:?}: raw defect {defect:e}");
        // Q against the exact ∫∫ iω f dx dy of the field the nodes sample
        // (the linear structure faces integrate the interpolant: O(h²))
        let exact_int = |f: &dyn Fn(f64, f64) -> f64| {
            let n = 400;
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let (x, y) = (
                        (i as f64 + 0.5) / n as f64,
                        0.6 * (j as f64 + 0.5) / n as f64,
                    );
                    s += f(x, y) * 0.6 / (n * n) as f64;
                }
            }
            s
        };
        let fz = |x: f64, y: f64| (3.0 * x).cos() * (2.0 * y).sin() + x * x * y;
        let fz2 = |x: f64, y: f64| 0.5 * ((3.0 * y).cos() * (2.0 * x).sin() + y * y * x);
        let q_exact = I * omega * c64::new(exact_int(&fz), exact_int(&fz2));
        let tol = if ct.order() == 2 { 1e-4 } else { 2e-2 };
        assert!(
            (q_s - q_exact).norm() < tol * q_exact.norm(),
            "{ct:?}: Q {q_s} vs exact {q_exact}"
        );
    }
}

#[test]
fn a_field_the_structure_represents_is_transferred_exactly() {
    // a bilinear normal displacement is exact on hex8 faces: the transferred
    // load must equal helmholtz's NormalVelocity of the same field, and the
    // correction must be round-off
    let omega = 1000.0;
    let rho = 1.2;
    let (st, air) = boxes(CellType::Hex8, [0.0, 0.0], 6);
    let t = OneWayTransfer::new(&st, "z_max", &air, "z_min", rho).unwrap();
    let f = |x: f64, y: f64| 1e-6 * (1.0 + 2.0 * x - y + 0.5 * x * y);
    let u = displacement(&st, f);
    let (q_s, q_raw) = t
        .volume_velocities(omega, SurfaceMotion::Displacement(&u))
        .unwrap();
    assert!((q_s - q_raw).norm() < 1e-12 * q_s.norm());
    let src = t.source(omega, SurfaceMotion::Displacement(&u)).unwrap();
    let mut a = vec![c64::new(0.0, 0.0); air.n_dofs()];
    src.add_to_rhs(omega, &air, &mut a).unwrap();
    // the air normal is −z: v_n = v·n = −iω u_z
    let reference = NormalVelocity {
        face_set: "z_min".into(),
        density: rho,
        velocity: move |x: [f64; 3], _n: [f64; 3]| {
            -I * omega * c64::new(f(x[0], x[1]), 0.5 * f(x[1], x[0]))
        },
    };
    let mut b = vec![c64::new(0.0, 0.0); air.n_dofs()];
    reference.add_to_rhs(omega, &air, &mut b).unwrap();
    let diff: f64 = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).norm_sqr())
        .sum::<f64>()
        .sqrt();
    let norm: f64 = b.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
    assert!(
        norm > 0.0 && diff < 1e-12 * norm,
        "rel diff {:e}",
        diff / norm
    );
    // the same through a nodal normal velocity (along +z, the structure's normal)
    let vn: Vec<c64> = st
        .nodes()
        .iter()
        .map(|p| I * omega * c64::new(f(p[0], p[1]), 0.5 * f(p[1], p[0])))
        .collect();
    let src2 = t.source(omega, SurfaceMotion::NormalVelocity(&vn)).unwrap();
    let mut c = vec![c64::new(0.0, 0.0); air.n_dofs()];
    src2.add_to_rhs(omega, &air, &mut c).unwrap();
    let diff2: f64 = c
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).norm_sqr())
        .sum::<f64>()
        .sqrt();
    assert!(
        diff2 < 1e-12 * norm,
        "normal velocity: rel diff {:e}",
        diff2 / norm
    );
}

#[test]
fn pulsating_sphere_through_a_non_conforming_transfer() {
    // structure: a steel shell octant (hex20, 8 cells per 90°); air: Q2 shell
    // to 2a with 6 cells per 90° and spherical infinite elements of order 1
    let a = 0.5;
    let air_cfg = Air::default();
    let h = Harmonic::from_ka(&air_cfg, 1.0, a).unwrap();
    let st_mesh = spherical_shell(0.45, a, 8, 1, SphereSector::Octant, CellType::Hex20).unwrap();
    let st = FeSpace::from_mesh(&st_mesh, 3).unwrap();
    let air_mesh =
        spherical_shell(a, 2.0 * a, 6, 4, SphereSector::Octant, CellType::Hex27).unwrap();
    let model = AcousticModel::new(
        fe_space_from_mesh(&air_mesh).unwrap(),
        ModelSpec {
            air: air_cfg,
            absorption_np_per_m: 0.0,
            admittance: vec![],
            infinite: Some(InfiniteBoundary {
                face_set: "outer".into(),
                envelope: Envelope::Spherical { centre: [0.0; 3] },
                order: 1,
            }),
        },
    )
    .unwrap();
    let t = OneWayTransfer::for_model(&st, "outer", &model, "inner").unwrap();
    // gap: the structure's serendipity faces (11.25° wide) and the air's Q2
    // faces (15°) leave the sphere by O(h³) between their nodes
    assert!(t.max_gap() < 1e-3 * a, "gap {}", t.max_gap());
    // breathing displacement u = u0 r̂ with v0 = iω u0 = 1 mm/s
    let v0 = c64::new(1e-3, 0.0);
    let u0 = v0 / (I * h.omega);
    let mut u = vec![c64::new(0.0, 0.0); st.n_dofs()];
    for (i, p) in st.nodes().iter().enumerate() {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        for d in 0..3 {
            u[st.dof(i, d)] = u0 * p[d] / r;
        }
    }
    let src = t.source(h.omega, SurfaceMotion::Displacement(&u)).unwrap();
    let q_exact = v0 * (4.0 * std::f64::consts::PI * a * a / 8.0);
    // the serendipity faces' area error (1.2e-3 with 22.5° faces, O(h⁴))
    let q_err = (src.volume_velocity() - q_exact).norm() / q_exact.norm();
    assert!(q_err < 2e-4, "Q error {q_err:e}");
    assert!((src.air_volume_velocity() - src.volume_velocity()).norm() < 1e-13 * q_exact.norm());
    let mut solver = model.analysed_solver(Par::Seq).unwrap();
    let sol = model.solve(h.frequency_hz(), &[&src], &mut solver).unwrap();
    let exact = PulsatingSphere::new([0.0; 3], a, h, v0).unwrap();
    let mut worst: f64 = 0.0;
    for x in [
        [0.6, 0.2, 0.3],
        [0.4, 0.4, 0.4],
        [3.0, 2.0, 1.0],
        [10.0, 10.0, 10.0],
    ] {
        let p = model.evaluate(&sol, x).unwrap();
        let pe = exact.value(x);
        worst = worst.max((p - pe).norm() / pe.norm());
    }
    // measured 2.2e-4 (FE and IE discretisation; a sign error would give 2)
    assert!(worst < 1e-3, "worst relative pressure error {worst:e}");
}

#[test]
fn error_variants() {
    let (st, air) = boxes(CellType::Hex8, [0.0, 0.0], 5);
    // missing face sets, each side
    match OneWayTransfer::new(&st, "rail_surface", &air, "z_min", 1.2) {
        Err(CouplingError::MissingFaceSet {
            side: "structure",
            name,
            available,
        }) => {
            assert_eq!(name, "rail_surface");
            assert!(available.contains("z_max"));
        }
        other => panic!("expected MissingFaceSet, got {other:?}"),
    }
    assert!(matches!(
        OneWayTransfer::new(&st, "z_max", &air, "piston", 1.2),
        Err(CouplingError::MissingFaceSet { side: "air", .. })
    ));
    // the wrong face of the structure: far from the air face
    assert!(matches!(
        OneWayTransfer::new(&st, "z_min", &air, "z_min", 1.2),
        Err(CouplingError::InterfaceGap { side: "air", .. })
    ));
    // the structure shifted by 0.3 m in x: air points beyond its end do not close
    let (st2, air2) = boxes(CellType::Hex8, [0.3, 0.0], 5);
    assert!(matches!(
        OneWayTransfer::new(&st2, "z_max", &air2, "z_min", 1.2),
        Err(CouplingError::InterfaceGap { .. })
    ));
    // the structure wider than the air face: its extra area has no air
    let big = box_mesh(
        &Axis::uniform(-0.5, 1.0, 6).unwrap(),
        &Axis::uniform(0.0, 0.6, 3).unwrap(),
        &Axis::uniform(-0.1, 0.0, 1).unwrap(),
        CellType::Hex8,
        "steel",
    )
    .unwrap();
    let big = FeSpace::from_mesh(&big, 3).unwrap();
    assert!(matches!(
        OneWayTransfer::new(&big, "z_max", &air, "z_min", 1.2),
        Err(CouplingError::InterfaceGap {
            side: "structure",
            ..
        })
    ));
    // a gap within the allowed ratio passes, and the ratio is an option
    let opts = TransferOptions {
        max_gap_ratio: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        OneWayTransfer::with_options(&st, "z_max", &air, "z_min", 1.2, &opts),
        Err(CouplingError::OutOfRange { field, .. }) if field == "max_gap_ratio"
    ));
    assert!(matches!(
        OneWayTransfer::new(&st, "z_max", &air, "z_min", -1.0),
        Err(CouplingError::OutOfRange { field, .. }) if field == "density"
    ));
    let t = OneWayTransfer::new(&st, "z_max", &air, "z_min", 1.2).unwrap();
    // a motion of the wrong length
    let short = vec![c64::new(1.0, 0.0); st.n_dofs() - 1];
    assert!(matches!(
        t.source(10.0, SurfaceMotion::Displacement(&short)),
        Err(CouplingError::FieldLength { expected, got, .. }) if expected == st.n_dofs() && got == st.n_dofs() - 1
    ));
    let nan = vec![c64::new(f64::NAN, 0.0); st.n_nodes()];
    assert!(matches!(
        t.source(10.0, SurfaceMotion::NormalVelocity(&nan)),
        Err(CouplingError::OutOfRange { .. })
    ));
    // a source used at another frequency, or on another space
    let ok = vec![c64::new(1.0, 0.0); st.n_nodes()];
    let src = t.source(10.0, SurfaceMotion::NormalVelocity(&ok)).unwrap();
    let mut rhs = vec![c64::new(0.0, 0.0); air.n_dofs()];
    assert!(matches!(
        src.add_to_rhs(11.0, &air, &mut rhs),
        Err(SourceError::OutOfRange { .. })
    ));
    assert!(matches!(
        src.add_to_rhs(10.0, &st, &mut rhs),
        Err(SourceError::SizeMismatch { .. })
    ));
    // the error message names the option
    let e = OneWayTransfer::new(&st, "z_min", &air, "z_min", 1.2).unwrap_err();
    assert!(e.to_string().contains("max_gap_ratio"), "{e}");
}

#[test]
fn seed_rail_onto_the_seed_air_domain() {
    // the structure crate's coarse-profile quadratic rail (2 spans, rigid
    // foundation) onto the mesh crate's body-fitted air domain around the
    // full-resolution CHN60 profile: the two rails differ by a few mm
    use railnoise_mesh::{acoustic_domain, AcousticDomainSpec, TrackSpec};
    use railnoise_structure::{
        ElasticMaterial, Foundation, SeedStructure, SweepMethod, TrackParameters,
    };
    let p = TrackParameters {
        rail: ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, 0.02).unwrap(),
        fastener_stiffness: 6e7,
        fastener_damping: 1e4,
        spacing: 0.65,
        spans: 2,
        foundation: Foundation::Rigid,
        element_size: 0.1,
        section_element_size: 0.03,
        slab_element_size: 0.3,
    };
    let mut s = SeedStructure::track(&p).unwrap();
    s.method = SweepMethod::Direct;
    let spec = TrackSpec {
        spans: 2,
        ..TrackSpec::default()
    };
    let air_spec = AcousticDomainSpec {
        h_near: 0.03,
        h_far: 0.6,
        h_x: 0.65,
        ..AcousticDomainSpec::default()
    };
    let air = fe_space_from_mesh(&acoustic_domain(&spec, &air_spec).unwrap()).unwrap();
    let t = OneWayTransfer::new(
        &s.model.space,
        "rail_surface",
        &air,
        "rail_surface_air",
        1.225,
    )
    .unwrap();
    // measured 2.4 mm between the coarse and the full profile; areas 0.870, 0.881 m²
    assert!(t.max_gap() < 5e-3, "gap {}", t.max_gap());
    assert!((t.air_area() / t.structure_area() - 1.0).abs() < 0.02);
    let f = 500.0;
    let omega = 2.0 * std::f64::consts::PI * f;
    let u = s.harmonic_displacement(f, c64::new(1.0, 0.0)).unwrap();
    let (q_s, q_raw) = t
        .volume_velocities(omega, SurfaceMotion::Displacement(&u))
        .unwrap();
    let src = t.source(omega, SurfaceMotion::Displacement(&u)).unwrap();
    // a bending rail: Q is a small residual of ∫|v_n| dS (measured 2.5e-4);
    // the two discretisations' Q differ by as much, which the correction removes
    let scale: f64 = src.load().iter().map(|(_, g)| g.norm()).sum();
    assert!(
        (q_raw - q_s).norm() < 1e-3 * scale,
        "{q_raw} vs {q_s}, scale {scale:e}"
    );
    assert!((src.air_volume_velocity() - q_s).norm() < 1e-12 * scale);
}

/// A closed steel sphere (serendipity hex20 shell, `n_s` cells per 90°) inside a Q2 air
/// shell of other divisions (`n_a`): the structure's `outer` and the air's `inner`.
fn spheres(n_s: usize, n_a: usize, sector: SphereSector) -> (FeSpace, FeSpace) {
    let a = 0.5;
    let st = spherical_shell(0.9 * a, a, n_s, 1, sector, CellType::Hex20).unwrap();
    let air = spherical_shell(a, 1.5 * a, n_a, 1, sector, CellType::Hex27).unwrap();
    (
        FeSpace::from_mesh(&st, 3).unwrap(),
        fe_space_from_mesh(&air).unwrap(),
    )
}

#[test]
fn a_closed_body_keeps_its_volume_velocity_to_round_off_of_its_flux() {
    // A rigid translation and a shear v = x (1 + 3y²) ẑ of a closed sphere, each with a
    // small swelling (z + 0.3)² ẑ: the first two have no net Q (by symmetry), the swelling a
    // small one, far below the flux ∫|v_n| dS, so conservation is measured against the
    // flux, as the chain's rail and wheel need it.
    let omega = 2.0 * std::f64::consts::PI * 800.0;
    let (st, air) = spheres(4, 6, SphereSector::Full);
    let t = OneWayTransfer::new(&st, "outer", &air, "inner", 1.2).unwrap();
    for name in ["translation", "shear"] {
        let mut v = vec![c64::new(0.0, 0.0); st.n_dofs()];
        for (i, p) in st.nodes().iter().enumerate() {
            let swell = (p[2] + 0.3) * (p[2] + 0.3);
            let field = if name == "translation" {
                [100.0, 30.0, -20.0 + swell]
            } else {
                [0.0, 0.0, 100.0 * p[0] * (1.0 + 3.0 * p[1] * p[1]) + swell]
            };
            for d in 0..3 {
                v[st.dof(i, d)] = c64::new(field[d], 0.1 * field[d]);
            }
        }
        let src = t.source(omega, SurfaceMotion::Velocity(&v)).unwrap();
        let flux = src.absolute_volume_velocity();
        let dq = (src.air_volume_velocity() - src.volume_velocity()).norm();
        let net = src.volume_velocity().norm() / flux;
        eprintln!(
            "{name}: ∫|v_n| dS {flux:.4e}, |Q|/flux {net:.2e}, ΔQ/flux {:.2e}",
            dq / flux
        );
        assert!(flux > 1.0 && net < 0.05, "{name}: flux {flux}, net {net}");
        assert!(dq <= 1e-12 * flux, "{name}: ΔQ {dq:e} of flux {flux:e}");
        // the raw (uncorrected) air side differs by more than round-off: the correction
        // is what conserves
        let (q_s, q_raw) = t
            .volume_velocities(omega, SurfaceMotion::Velocity(&v))
            .unwrap();
        assert!(
            (q_raw - q_s).norm() > 1e3 * dq,
            "{name}: raw {q_raw} vs {q_s}"
        );
    }
}

#[test]
fn a_window_keeps_the_part_of_a_longer_structure_the_air_faces() {
    // the structure plate runs over x ∈ [−0.5, 1] and the air face over [0, 1]: without a
    // window the extra structure is an InterfaceGap (error_variants); with the window x ∈
    // [0, 1] its volume velocity over the window is carried exactly
    let (st, air) = boxes(CellType::Hex8, [0.0, 0.0], 5);
    drop(st);
    let big = box_mesh(
        &Axis::uniform(-0.5, 1.0, 6).unwrap(),
        &Axis::uniform(0.0, 0.6, 3).unwrap(),
        &Axis::uniform(-0.1, 0.0, 1).unwrap(),
        CellType::Hex8,
        "steel",
    )
    .unwrap();
    let big = FeSpace::from_mesh(&big, 3).unwrap();
    let opts = TransferOptions {
        structure_window: Some(Window::x_range(0.0, 1.0)),
        ..Default::default()
    };
    let t = OneWayTransfer::with_options(&big, "z_max", &air, "z_min", 1.2, &opts).unwrap();
    assert!(
        (t.structure_area() - 0.6).abs() < 1e-12,
        "{}",
        t.structure_area()
    );
    let omega = 100.0;
    // bilinear: exact on hex8 faces; u_z = f(x, y) + 0.5 i f(y, x)
    let u = displacement(&big, |x, y| 1.0 + 2.0 * x - y);
    let src = t.source(omega, SurfaceMotion::Displacement(&u)).unwrap();
    let q_exact = I * omega * c64::new(1.02, 0.33);
    assert!(
        (src.volume_velocity() - q_exact).norm() < 1e-12 * q_exact.norm(),
        "{} vs {q_exact}",
        src.volume_velocity()
    );
    assert!((src.air_volume_velocity() - q_exact).norm() < 1e-12 * q_exact.norm());
    // a window holding none of the set names the option
    let none = TransferOptions {
        structure_window: Some(Window::x_range(5.0, 6.0)),
        ..Default::default()
    };
    match OneWayTransfer::with_options(&big, "z_max", &air, "z_min", 1.2, &none) {
        Err(CouplingError::OutOfRange { field, .. }) => {
            assert!(field.contains("structure_window"), "{field}")
        }
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

/// L2 error of the transferred v_n of v = g(x) r̂ against the exact g(p) r̂(p)·n(p) at the air
/// points, over the exact field's L2 norm.
fn sphere_transfer_error(n_s: usize, n_a: usize) -> f64 {
    let (st, air) = spheres(n_s, n_a, SphereSector::Octant);
    let t = OneWayTransfer::new(&st, "outer", &air, "inner", 1.2).unwrap();
    let g = |p: &[f64; 3]| (3.0 * p[0]).cos() + 2.0 * p[1] * p[2];
    let mut v = vec![c64::new(0.0, 0.0); st.n_dofs()];
    for (i, p) in st.nodes().iter().enumerate() {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        for d in 0..3 {
            v[st.dof(i, d)] = c64::new(g(p) * p[d] / r, 0.0);
        }
    }
    let omega = 1000.0;
    let pts = t
        .air_normal_velocity(omega, SurfaceMotion::Velocity(&v))
        .unwrap();
    let (mut e2, mut n2) = (0.0, 0.0);
    for (p, w, vn) in pts {
        // n out of the fluid at the air's inner sphere: −r̂
        let exact = -g(&p);
        e2 += (vn - exact).norm_sqr() * w;
        n2 += exact * exact * w;
    }
    (e2 / n2).sqrt()
}

#[test]
fn a_smooth_field_converges_at_the_quadratic_rate_on_non_conforming_spheres() {
    // both meshes refined together (structure 2:3 against the air): the closest-point
    // interpolant of a smooth v = g(x) r̂ on serendipity faces and the two surfaces' O(h³)
    // geometric gap both converge at rate 3
    let e1 = sphere_transfer_error(4, 6);
    let e2 = sphere_transfer_error(8, 12);
    let rate = (e1 / e2).log2();
    eprintln!("v_n L2 error {e1:.3e} → {e2:.3e}, rate {rate:.2}");
    assert!(e2 < 1e-3, "{e2:e}");
    assert!(rate > 2.7, "rate {rate}");
}

/// The traction is the transfer's adjoint: pᵀ (G v) = (Gᵀ p)ᵀ v for any nodal velocity v
/// and pressure p, on non-conforming faces (structure Tet10, graded and shifted, under a Q2
/// air), so the discrete power exchanged is the same on both sides.
#[test]
fn the_traction_is_the_adjoint_of_the_transfer() {
    let omega = 2.0 * std::f64::consts::PI * 300.0;
    let (st, air) = boxes(CellType::Tet10, [0.0, 0.0], 7);
    let t = OneWayTransfer::new(&st, "z_max", &air, "z_min", 1.225).unwrap();
    let v = displacement(&st, |x, y| (3.0 * x).cos() * (2.0 * y).sin() + x * x * y);
    let p: Vec<c64> = air
        .nodes()
        .iter()
        .map(|x| c64::new((2.0 * x[0]).sin() + x[1], x[0] * x[1] - 0.3))
        .collect();
    let src = t.source(omega, SurfaceMotion::Velocity(&v)).unwrap();
    let air_power: c64 = src.load().iter().map(|&(i, g)| p[i] * g).sum();
    let f = t.traction(&p).unwrap();
    assert_eq!(f.len(), st.n_dofs());
    let structure_power: c64 = f.iter().zip(&v).map(|(a, b)| *a * *b).sum();
    let scale: f64 = src.load().iter().map(|&(i, g)| (p[i] * g).norm()).sum();
    assert!(
        (air_power - structure_power).norm() < 1e-13 * scale,
        "{air_power} vs {structure_power} (scale {scale})"
    );
    // a uniform pressure p = 1 Pa on the structure's top (n_s = +z out of the structure,
    // area 0.6 m²) pushes it down: the nodal forces sum to f_z = −p A
    let one = vec![c64::new(1.0, 0.0); air.n_dofs()];
    let f = t.traction(&one).unwrap();
    let fz: c64 = (0..st.n_nodes()).map(|n| f[st.dof(n, 2)]).sum();
    assert!((fz + c64::new(0.6, 0.0)).norm() < 1e-12, "{fz}");
    // too short a pressure vector is an error naming the field
    assert!(matches!(
        t.traction(&one[..3]),
        Err(CouplingError::FieldLength { .. })
    ));
}
