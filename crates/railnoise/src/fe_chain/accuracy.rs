//! The expected FE error of a band from its elements per wavelength: the measured convergence
//! of P2 tetrahedra with infinite elements on the pulsating sphere (exact monopole field).
//!
//! Measured data, dev profile, this 2-core machine (2026-12-16), with
//! `railnoise verify sphere --cell tet --outer-radius 3 --ka KA --elements-per-wavelength E --json`
//! (KA = 4 for E ≥ 3, KA = 10 below, where the sphere's geometry cap on the element size
//! would otherwise hold E up; E = 3 at ka 4 is capped to 3.14). The error is
//! `max_rel_error_at_receivers`: the largest |p_h − p|/|p| at 10 and 50 sphere radii, i.e. in
//! the infinite-element region where the chain's far receivers sit.
//!
//! The sphere's FE shell is one to two wavelengths thick; the air of the FE chain is up to
//! a dozen, and dispersion error grows with the distance travelled in the mesh, so the table
//! is a lower bound of the chain's error at the same elements per wavelength.

/// (elements per wavelength, relative pressure error at the receivers).
pub const SPHERE_P2_TET: [(f64, f64); 6] = [
    (1.5, 2.31),
    (2.0, 0.598),
    (std::f64::consts::PI, 0.0766), // λ/h = 0.785/0.25 = π: the geometry cap
    (4.0, 0.0174),
    (6.0, 0.00562),
    (8.0, 0.00159),
];

/// Below this many elements per wavelength a band is not resolved (error of order one).
pub const MIN_ELEMENTS_PER_WAVELENGTH: f64 = 2.0;

/// A band is called resolved when its expected error is at most this (about 1 dB).
pub const RESOLVED_ERROR: f64 = 0.12;

/// Expected relative pressure error at `epw` elements per wavelength: log–log interpolation
/// of [`SPHERE_P2_TET`], extrapolated with the slope of the nearest pair beyond its ends.
pub fn expected_rel_error(epw: f64) -> f64 {
    let t = &SPHERE_P2_TET;
    if !(epw.is_finite() && epw > 0.0) {
        return f64::INFINITY;
    }
    let i = t
        .windows(2)
        .position(|w| epw <= w[1].0)
        .unwrap_or(t.len() - 2);
    let (a, b) = (t[i], t[i + 1]);
    let s = (b.1.ln() - a.1.ln()) / (b.0.ln() - a.0.ln());
    (a.1.ln() + s * (epw.ln() - a.0.ln())).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_table_interpolates_through_its_points_and_falls_with_resolution() {
        for (e, err) in SPHERE_P2_TET {
            assert!((expected_rel_error(e) / err - 1.0).abs() < 1e-12);
        }
        let mut last = f64::INFINITY;
        for k in 1..40 {
            let e = 0.5 * k as f64;
            let x = expected_rel_error(e);
            assert!(x < last, "{e}: {x} ≥ {last}");
            last = x;
        }
        assert!(expected_rel_error(1.0) > 2.31);
        assert_eq!(expected_rel_error(0.0), f64::INFINITY);
    }
}
