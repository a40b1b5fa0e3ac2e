//! The seed's FE wheel end to end: rigid-mass limit, passivity, modes and
//! receptance peaks, surface normal velocity. A coarse mesh (h 80 mm, 16
//! cells around, ~6.6k DOFs) built once per binary keeps these at seconds;
//! RAILNOISE_SLOW_TESTS=1 repeats the rigid-mass and passivity checks on the
//! CLI's default wheel (h 40 mm).

use std::f64::consts::PI;
use std::sync::OnceLock;

use railnoise_core::c64;
use railnoise_structure::{log_frequencies, ElasticMaterial, SeedStructure, StructureError};

const H: f64 = 0.08;
const N_THETA: usize = 16;
const UNSPRUNG: f64 = 2000.0;

fn slow() -> bool {
    std::env::var("RAILNOISE_SLOW_TESTS").is_ok_and(|v| v == "1")
}

/// The scenario's wheel steel (E 2.06e11 Pa, ρ 7830 kg/m³, η 1e-4).
fn steel() -> ElasticMaterial {
    ElasticMaterial::new("wheel", 2.06e11, 0.3, 7830.0, 1e-4).unwrap()
}

fn coarse() -> &'static SeedStructure {
    static W: OnceLock<SeedStructure> = OnceLock::new();
    W.get_or_init(|| SeedStructure::wheel(steel(), UNSPRUNG, H, N_THETA).unwrap())
}

/// Wheel mass from the mesh volume (the mesh crate's cell measures) × density.
fn wheel_mass(h: f64, n_theta: usize) -> f64 {
    let rail_y = railnoise_mesh::TrackSpec::default().rail_y;
    let mesh = railnoise_mesh::wheel_mesh(rail_y, h, n_theta, false).unwrap();
    7830.0 * mesh.region_measure("wheel").unwrap()
}

/// |a·(−Mω²) − 1| at 2, 4 and 8 Hz for the total mass M.
fn rigid_mass_deviation(s: &SeedStructure, total_mass: f64) -> Vec<f64> {
    let f = [2.0, 4.0, 8.0];
    let t = s.point_receptance(&f, None, || {}).unwrap();
    t.points
        .iter()
        .map(|p| {
            let w = 2.0 * PI * p.frequency_hz;
            let a = railnoise_core::c64::new(p.re, p.im);
            (a * (-total_mass * w * w) - 1.0).norm()
        })
        .collect()
}

#[test]
fn low_frequency_receptance_is_the_rigid_mass_limit() {
    let m_wheel = wheel_mass(H, N_THETA);
    // a 920 mm solid wheel is 300–450 kg
    assert!((300.0..450.0).contains(&m_wheel), "wheel mass {m_wheel} kg");
    let d = rigid_mass_deviation(coarse(), m_wheel + UNSPRUNG);
    eprintln!(
        "wheel mass {m_wheel:.1} kg; |a(−Mω²) − 1| at 2, 4, 8 Hz: {:.2e} {:.2e} {:.2e}",
        d[0], d[1], d[2]
    );
    // within 0.05 % at 2 Hz; the remainder is the wheel's elastic (static)
    // flexibility, which grows like ω² relative to the mass term
    assert!(d[0] < 5e-4, "{d:?}");
    for k in 0..2 {
        let ratio = d[k + 1] / d[k];
        assert!(
            (3.5..4.5).contains(&ratio),
            "deviation ratio {ratio} ({d:?})"
        );
    }
}

#[test]
fn wheel_receptance_is_passive_from_50_hz_to_5_khz() {
    let f = log_frequencies(50.0, 5000.0, 3).unwrap();
    let t = coarse().point_receptance(&f, None, || {}).unwrap();
    for p in &t.points {
        // Im a ≤ 0 up to rounding
        assert!(
            p.im <= 1e-9 * p.magnitude,
            "{} Hz: Im a = {:e}",
            p.frequency_hz,
            p.im
        );
    }
}

#[test]
fn wheel_modes_are_plausible_and_the_receptance_peaks_at_them() {
    let s = coarse();
    let modes = s.modes(20, 1.0).unwrap();
    let fr: Vec<f64> = modes.iter().map(|m| m.frequency_hz).collect();
    eprintln!("wheel modes (Hz): {fr:.1?}");
    // rigid translations (0 Hz) are skipped; the lowest elastic modes of a
    // 920 mm wheel with its hub held by the axle lie at a few hundred Hz
    assert!((100.0..600.0).contains(&fr[0]), "lowest mode {} Hz", fr[0]);
    assert!(fr.windows(2).all(|w| w[0] <= w[1]));
    // modes seen at the contact: a large vertical contact amplitude φ_c²
    let c = s.contact_reduced_dof().unwrap();
    let part: Vec<f64> = modes.iter().map(|m| m.shape[c].powi(2)).collect();
    let top = part.iter().cloned().fold(0.0, f64::max);
    // log sweep 100 Hz – 2 kHz, 24 points per 1/3 octave (steps of 0.96 %)
    let f = log_frequencies(100.0, 2000.0, 24).unwrap();
    let step = f[1] / f[0];
    let a: Vec<f64> = s
        .point_receptance(&f, None, || {})
        .unwrap()
        .points
        .iter()
        .map(|p| p.magnitude)
        .collect();
    let peaks: Vec<f64> = (1..f.len() - 1)
        .filter(|&i| a[i] > a[i - 1] && a[i] > a[i + 1])
        .map(|i| f[i])
        .collect();
    eprintln!("receptance peaks (Hz): {peaks:.1?}");
    // every peak of the sweep sits within one step of a mode …
    for &p in &peaks {
        let near = fr.iter().any(|&m| (p / m).ln().abs() <= step.ln() * 1.01);
        assert!(near, "peak at {p} Hz is not within a step of a mode");
    }
    // … and every mode with a strong contact amplitude in the band makes a peak
    let mut checked = 0;
    for (m, &pc) in fr.iter().zip(&part) {
        if pc >= 0.05 * top && (f[1]..f[f.len() - 2]).contains(m) {
            let hit = peaks
                .iter()
                .any(|&p| (p / m).ln().abs() <= step.ln() * 1.01);
            assert!(hit, "mode at {m} Hz (φ_c² = {pc:e}) has no peak");
            checked += 1;
        }
    }
    assert!(checked >= 2, "only {checked} modes checked");
}

#[test]
fn rigid_like_wheel_moves_no_net_volume_through_its_closed_surface() {
    let v = coarse()
        .surface_normal_velocity("wheel_surface", 2.0, railnoise_core::c64::new(1.0, 0.0))
        .unwrap();
    let net: railnoise_core::c64 = v.iter().map(|f| f.normal_velocity * f.area).sum();
    let gross: f64 = v.iter().map(|f| f.normal_velocity.norm() * f.area).sum();
    let area: f64 = v.iter().map(|f| f.area).sum();
    eprintln!(
        "{} faces, area {area:.3} m², |Σ v_n A| / Σ|v_n| A = {:.2e}",
        v.len(),
        net.norm() / gross
    );
    assert!(gross > 0.0);
    assert!(net.norm() < 1e-3 * gross, "{} vs {gross}", net.norm());
}

#[test]
fn surface_velocity_names_an_unknown_face_set() {
    let r = coarse().surface_normal_velocity("rail_surface", 100.0, 1.0.into());
    assert!(
        matches!(r, Err(StructureError::MissingName { ref name, ref available, .. })
            if name == "rail_surface" && available.contains("wheel_surface")),
        "{r:?}"
    );
}

#[test]
fn default_wheel_rigid_mass_limit_and_passivity() {
    if !slow() {
        return;
    }
    // the CLI's default: h 40 mm, cells around from the rolling circle
    let h = 0.04;
    let n_theta = ((2.0 * PI * 0.46 / (2.0 * h)).ceil() as usize).clamp(24, 360);
    let s = SeedStructure::wheel(steel(), UNSPRUNG, h, n_theta).unwrap();
    let m_wheel = wheel_mass(h, n_theta);
    let d = rigid_mass_deviation(&s, m_wheel + UNSPRUNG);
    eprintln!(
        "default wheel: {} DOFs, {m_wheel:.1} kg, deviation at 2, 4, 8 Hz {:.2e} {:.2e} {:.2e}",
        s.n_dofs(),
        d[0],
        d[1],
        d[2]
    );
    assert!(d[0] < 1e-3, "{d:?}");
    let f = log_frequencies(50.0, 5000.0, 3).unwrap();
    for p in s.point_receptance(&f, None, || {}).unwrap().points {
        assert!(
            p.im <= 1e-9 * p.magnitude,
            "{} Hz: {:e}",
            p.frequency_hz,
            p.im
        );
    }
    let modes = s.modes(6, 1.0).unwrap();
    eprintln!(
        "default wheel modes (Hz): {:.1?}",
        modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>()
    );
    assert!((100.0..600.0).contains(&modes[0].frequency_hz));
}

#[test]
fn unit_response_is_the_point_receptance_and_the_displacement_per_newton() {
    let s = coarse();
    for f in [125.0, 1000.0, 3150.0] {
        let p = s.point_receptance(&[f], None, || {}).unwrap().points[0];
        let a = c64::new(p.re, p.im);
        let (a1, full) = s.unit_response(f).unwrap();
        let u = s.harmonic_displacement(f, c64::new(2.5, 0.0)).unwrap();
        assert!((a1 - a).norm() <= 1e-9 * a.norm(), "{f} Hz: {a1} vs {a}");
        assert_eq!(full.len(), u.len());
        let err = full
            .iter()
            .zip(&u)
            .map(|(x, y)| (2.5 * x - y).norm())
            .fold(0.0, f64::max);
        let scale = u.iter().map(|y| y.norm()).fold(0.0, f64::max);
        assert!(err <= 1e-12 * scale, "{f} Hz: {err:e} of {scale:e}");
    }
}
