//! The seed's FE rail against Timoshenko theory (RAILNOISE_SLOW_TESTS=1: a
//! 39k-DOF quadratic model), and fast checks on a small rail: the fastener
//! spring layouts and the surface normal velocity.

use railnoise_core::{c64, Receptance};
use railnoise_structure::{
    log_frequencies, ElasticMaterial, FastenerLayout, Foundation, SeedStructure, StructureError,
    SweepMethod, TimoshenkoBeam, TrackParameters,
};

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

fn rail_on_rigid_ground() -> SeedStructure {
    let rail = ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, 0.02).unwrap();
    let p = TrackParameters {
        rail,
        fastener_stiffness: 6e7,
        fastener_damping: 1e4,
        spacing: 0.65,
        spans: 8,
        foundation: Foundation::Rigid,
        element_size: 0.1,
        section_element_size: 0.03,
        slab_element_size: 0.3,
    };
    let mut s = SeedStructure::track(&p).unwrap();
    s.method = SweepMethod::Krylov {
        size: 300,
        shift_hz: 5.0,
    };
    s
}

fn beam() -> railnoise_rolling::RailBeam {
    railnoise_rolling::RailBeam {
        youngs_modulus: 2.1e11,
        shear_modulus: 2.1e11 / 2.6,
        density: 7850.0,
        area: 7.745e-3,
        second_moment: 3.217e-5,
        shear_coefficient: 0.4,
        loss_factor: 0.02,
        mass_per_length: 60.64,
    }
}

#[test]
fn fe_rail_pinned_pinned_and_band_receptance_against_timoshenko() {
    if !slow() {
        return;
    }
    let s = rail_on_rigid_ground();
    // pinned–pinned: the sharpest peak of the mid-span receptance near the span's resonance
    let f_pp = TimoshenkoBeam::new(2.1e11, 2.1e11 / 2.6, 7850.0, 7.745e-3, 3.217e-5, 0.4, 0.65)
        .unwrap()
        .pinned_pinned_hz(1)
        .0;
    let fr: Vec<f64> = (0..=60)
        .map(|i| 0.8 * f_pp * (1.5f64).powf(i as f64 / 60.0))
        .collect();
    let t = s.point_receptance(&fr, None, || {}).unwrap();
    let k = (1..fr.len() - 1)
        .max_by(|&a, &b| t.points[a].magnitude.total_cmp(&t.points[b].magnitude))
        .unwrap();
    let fe_pp = fr[k];
    eprintln!(
        "pinned-pinned: FE {fe_pp:.1} Hz, Timoshenko {f_pp:.1} Hz, {} DOFs",
        s.n_dofs()
    );
    assert!((fe_pp / f_pp - 1.0).abs() < 0.03, "FE {fe_pp} vs {f_pp}");

    // 1/3-octave band receptance 100–2500 Hz (upper edge 2.8 kHz) against the
    // analytic discrete-support Timoshenko track with the seed's symmetric ends
    // (images of the load every model length L) and against the infinite track
    let per_band = 5;
    let l = 0.65 * 8.0;
    let sup = railnoise_rolling::Support {
        pad: railnoise_rolling::Elastic {
            stiffness: 6e7,
            damping: 1e4,
            loss_factor: 0.0,
        },
        lower: None,
    };
    let long = railnoise_rolling::DiscreteTrack::new(
        beam(),
        sup,
        0.65,
        8 * 41,
        railnoise_rolling::LoadPosition::MidSpan,
    )
    .unwrap();
    let mut worst_images: f64 = 0.0;
    let mut worst_infinite: f64 = 0.0;
    for x in -10..=4 {
        let fc = 1000.0 * 10f64.powf(x as f64 / 10.0);
        let f = log_frequencies(fc * 10f64.powf(-0.05), fc * 10f64.powf(0.05), per_band).unwrap();
        let fe = s.point_receptance(&f, None, || {}).unwrap();
        let (mut e_fe, mut e_im, mut e_inf) = (0.0, 0.0, 0.0);
        for (p, &fi) in fe.points.iter().zip(&f) {
            let sol = long.solve(fi).unwrap();
            let im: c64 = (-20i32..=20).map(|m| sol.at(m as f64 * l)).sum();
            e_fe += p.magnitude.powi(2);
            e_im += im.norm_sqr();
            e_inf += long.receptance(fi).unwrap().norm_sqr();
        }
        let d_im = 10.0 * (e_fe / e_im).log10();
        let d_inf = 10.0 * (e_fe / e_inf).log10();
        eprintln!("band {fc:7.1} Hz: FE − symmetric-end theory {d_im:+.2} dB, FE − infinite track {d_inf:+.2} dB");
        worst_images = worst_images.max(d_im.abs());
        worst_infinite = worst_infinite.max(d_inf.abs());
    }
    eprintln!(
        "max |ΔL|: {worst_images:.2} dB (same ends), {worst_infinite:.2} dB (infinite track)"
    );
    assert!(worst_images < 2.0, "{worst_images} dB");
}

/// A small rail on rigid ground (2 spans, h 0.2 m, section h 0.05 m) for
/// the fast tests.
fn small_rail(layout: FastenerLayout) -> Result<SeedStructure, StructureError> {
    small_rail_h(layout, 0.2)
}

fn small_rail_h(layout: FastenerLayout, h: f64) -> Result<SeedStructure, StructureError> {
    small_rail_with(layout, h, 6e7)
}

fn small_rail_with(
    layout: FastenerLayout,
    h: f64,
    fastener_stiffness: f64,
) -> Result<SeedStructure, StructureError> {
    let rail = ElasticMaterial::new("rail", 2.1e11, 0.3, 7850.0, 0.02).unwrap();
    let p = TrackParameters {
        rail,
        fastener_stiffness,
        fastener_damping: 1e4,
        spacing: 0.65,
        spans: 2,
        foundation: Foundation::Rigid,
        element_size: h,
        section_element_size: 0.05,
        slab_element_size: 0.3,
    };
    SeedStructure::track_with_layout(&p, layout)
}

/// e_zᵀ K e_z for the uniform vertical translation e_z: the elastic part
/// vanishes, leaving the sum of the springs to ground.
fn vertical_spring_sum(s: &SeedStructure) -> f64 {
    let red = &s.assembled.reduction;
    let mut e = vec![0.0; s.n_dofs()];
    for node in 0..s.model.space.n_nodes() {
        if let Some(r) = red.reduced(s.model.dof(node, 2)) {
            e[r] = 1.0;
        }
    }
    railnoise_structure::linalg::quad_form(&s.assembled.matrices.stiffness, &e, &e)
}

#[test]
fn fastener_springs_keep_the_pad_total_and_reject_what_the_footprint_cannot_host() {
    let mut built = Vec::new();
    for layout in [
        FastenerLayout::FootprintVertices,
        FastenerLayout::Springs(1),
        FastenerLayout::Springs(4),
    ] {
        let s = small_rail(layout).unwrap();
        approx::assert_relative_eq!(vertical_spring_sum(&s), 2.0 * 6e7, max_relative = 1e-9);
        built.push(s);
    }
    // h 0.1 m: three vertex rows per pad, two springs along the rail (the
    // cell centres fall midway between rows; the edge rows are taken)
    let s = small_rail_h(FastenerLayout::Springs(4), 0.1).unwrap();
    approx::assert_relative_eq!(vertical_spring_sum(&s), 2.0 * 6e7, max_relative = 1e-9);
    // 4 springs vs the full footprint spread: the same pad, nearly the same rail
    let f = [50.0, 200.0];
    let av = built[0].point_receptance(&f, None, || {}).unwrap();
    let a4 = built[2].point_receptance(&f, None, || {}).unwrap();
    for (p, q) in a4.points.iter().zip(&av.points) {
        assert!(
            (p.magnitude / q.magnitude - 1.0).abs() < 0.05,
            "{} Hz: {} vs {}",
            p.frequency_hz,
            p.magnitude,
            q.magnitude
        );
    }
    for n in [0, 1000] {
        let r = small_rail(FastenerLayout::Springs(n));
        assert!(
            matches!(r, Err(StructureError::FastenerSprings { count, vertices, .. })
                if count == n && vertices > 0),
            "{n}: {:?}",
            r.err()
        );
    }
    // the 2-vertex-row pad (h 0.2 m > pad length) cannot take 3 rows along the rail
    let r = small_rail(FastenerLayout::Springs(6));
    assert!(
        matches!(r, Err(StructureError::FastenerSprings { count: 6, ref reason, .. })
            if reason.contains("2 across × 3 along")),
        "{:?}",
        r.err()
    );
}

/// Nodes of the face of `set` whose vertex centroid is `c`.
fn face_nodes(s: &SeedStructure, set: &str, c: [f64; 3]) -> Vec<usize> {
    let space = &s.model.space;
    for fb in space.face_set(set).unwrap() {
        let nv = fb.element().n_corners();
        for k in 0..fb.len() {
            let nodes = fb.nodes(k);
            let mut m = [0.0; 3];
            for &n in &nodes[..nv] {
                (0..3).for_each(|d| m[d] += space.nodes()[n][d] / nv as f64);
            }
            if (0..3).all(|d| (m[d] - c[d]).abs() < 1e-12) {
                return nodes.to_vec();
            }
        }
    }
    panic!("no face at {c:?}");
}

#[test]
fn rail_head_normal_velocity_near_the_contact_is_i_omega_times_the_contact_displacement() {
    let mut s = small_rail(FastenerLayout::Springs(4)).unwrap();
    let rail_y = railnoise_mesh::TrackSpec::default().rail_y;
    for f in [100.0, 800.0] {
        let iw = c64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let a = s.point_receptance(&[f], None, || {}).unwrap().points[0];
        let v = s
            .surface_normal_velocity("rail_surface", f, c64::new(1.0, 0.0))
            .unwrap();
        // the head-top face nearest the contact point (0, rail_y, 0)
        let top = v
            .iter()
            .filter(|x| x.normal[2] > 0.99)
            .min_by(|p, q| {
                let d = |x: &railnoise_structure::FaceVelocity| {
                    x.centroid[0].powi(2) + (x.centroid[1] - rail_y).powi(2)
                };
                d(p).total_cmp(&d(q))
            })
            .unwrap();
        // v_n is iω times the face's mean normal displacement …
        let nodes = face_nodes(&s, "rail_surface", top.centroid);
        let dofs: Vec<usize> = nodes
            .iter()
            .flat_map(|&n| (0..3).map(move |d| (n, d)))
            .map(|(n, d)| s.model.dof(n, d))
            .collect();
        let u = s.transfer(&[f], &dofs, None, || {}).unwrap();
        let mean: c64 = u[0]
            .iter()
            .enumerate()
            .map(|(k, x)| *x * top.normal[k % 3])
            .sum::<c64>()
            / nodes.len() as f64;
        let e_face = (top.normal_velocity - iw * mean).norm() / top.normal_velocity.norm();
        // … which near the contact is the contact displacement, up to the local
        // indentation under the nodal point force (~4e-10 m/N at this mesh,
        // the same at both frequencies),
        // small against the rail-on-pad compliance at 100 Hz
        let want = iw * c64::new(a.re, a.im);
        let e_contact = (top.normal_velocity - want).norm() / want.norm();
        eprintln!(
            "{f} Hz: head-top v_n {:.3e} vs iω·mean u_n {e_face:.1e}, vs iω a {e_contact:.2e}",
            top.normal_velocity
        );
        assert!(e_face < 1e-9, "{f} Hz: {e_face}");
        assert!(top.normal_velocity.re * want.re + top.normal_velocity.im * want.im > 0.0);
        if f < 200.0 {
            assert!(e_contact < 0.05, "{f} Hz: {e_contact}");
        }
        // the Krylov field against the direct solve
        s.method = SweepMethod::Direct;
        let d = s
            .surface_normal_velocity("rail_surface", f, c64::new(1.0, 0.0))
            .unwrap();
        s.method = SweepMethod::default();
        let vmax = d
            .iter()
            .map(|x| x.normal_velocity.norm())
            .fold(0.0, f64::max);
        let diff = v
            .iter()
            .zip(&d)
            .map(|(x, y)| (x.normal_velocity - y.normal_velocity).norm())
            .fold(0.0, f64::max);
        assert!(
            diff < 1e-3 * vmax,
            "{f} Hz: Krylov − direct {diff:e} of {vmax:e}"
        );
    }
    let r = s.surface_normal_velocity("wheel_surface", 100.0, c64::new(1.0, 0.0));
    assert!(
        matches!(r, Err(StructureError::MissingName { ref name, .. }) if name == "wheel_surface"),
        "{r:?}"
    );
}

/// `receptance --store` with the Krylov path: each row is on disk when its progress tick
/// comes (not at the end of the sweep), and a rerun answers from the store without solving.
#[test]
fn krylov_sweep_writes_each_row_to_the_store_as_it_finishes() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let mut s = small_rail(FastenerLayout::FootprintVertices).unwrap();
    s.method = SweepMethod::Krylov {
        size: 60,
        shift_hz: 5.0,
    };
    let path = std::env::temp_dir().join(format!("railnoise-krylov-store-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&path);
    let freqs = log_frequencies(100.0, 2000.0, 2).unwrap();
    let stage = path.join(railnoise_structure::store::SWEEP_STAGE);
    let files = |ext: &str| -> Vec<std::path::PathBuf> {
        let mut v: Vec<_> = std::fs::read_dir(&stage)
            .map(|d| d.flatten().map(|e| e.path()).collect())
            .unwrap_or_default();
        v.retain(|p: &std::path::PathBuf| p.to_string_lossy().ends_with(ext));
        v.sort();
        v
    };
    let rows_on_disk = || files(".art").len();
    let ticks = AtomicUsize::new(0);
    let behind = AtomicUsize::new(0);
    let store = railnoise_structure::SweepStore::open(&path, "small rail").unwrap();
    let first = s
        .point_receptance(&freqs, Some(&store), || {
            let t = ticks.fetch_add(1, Ordering::SeqCst) + 1;
            // rows finished in parallel may be ahead of the ticks, never behind them
            if rows_on_disk() < t {
                behind.fetch_add(1, Ordering::SeqCst);
            }
        })
        .unwrap();
    assert_eq!(ticks.load(Ordering::SeqCst), freqs.len());
    assert_eq!(behind.load(Ordering::SeqCst), 0);
    assert_eq!(rows_on_disk(), freqs.len());
    drop(store);
    // the rerun reads every row back; the answers are the stored ones, bit for bit
    let store = railnoise_structure::SweepStore::open(&path, "small rail").unwrap();
    s.clear_krylov_model();
    let again = s.point_receptance(&freqs, Some(&store), || {}).unwrap();
    assert_eq!(first.points, again.points);
    assert_eq!(rows_on_disk(), freqs.len(), "nothing recomputed");
    // a 100× stiffer fastener under the same label is another structure: it never reads the
    // first one's rows
    let mut stiff = small_rail_with(FastenerLayout::FootprintVertices, 0.2, 6e9).unwrap();
    stiff.method = s.method;
    assert_ne!(stiff.fingerprint().unwrap(), s.fingerprint().unwrap());
    let other = stiff.point_receptance(&freqs, Some(&store), || {}).unwrap();
    assert_eq!(rows_on_disk(), 2 * freqs.len());
    assert!(other
        .points
        .iter()
        .zip(&first.points)
        .all(|(a, b)| (a.magnitude - b.magnitude).abs() > 1e-6 * b.magnitude));
    // so does another sweep method of the same structure
    s.method = SweepMethod::Direct;
    let direct = s
        .point_receptance(&freqs[..1], Some(&store), || {})
        .unwrap();
    assert_eq!(rows_on_disk(), 2 * freqs.len() + 1);
    approx::assert_relative_eq!(
        direct.points[0].magnitude,
        first.points[0].magnitude,
        max_relative = 1e-3
    );
    s.method = SweepMethod::Krylov {
        size: 60,
        shift_hz: 5.0,
    };
    // a corrupted row is detected, moved aside (with a warning) and recomputed
    let rows = files(".art");
    let mut bytes = std::fs::read(&rows[0]).unwrap();
    bytes[10] ^= 0x04;
    std::fs::write(&rows[0], &bytes).unwrap();
    s.clear_krylov_model();
    let fixed = s.point_receptance(&freqs, Some(&store), || {}).unwrap();
    let fixed_stiff = stiff.point_receptance(&freqs, Some(&store), || {}).unwrap();
    assert_eq!(files(".art.corrupt").len(), 1);
    assert_eq!(rows_on_disk(), 2 * freqs.len() + 1);
    assert_eq!(fixed.points, first.points);
    assert_eq!(fixed_stiff.points, other.points);
    drop(store);
    let _ = std::fs::remove_dir_all(&path);
}
