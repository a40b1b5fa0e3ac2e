//! Wheel–rail contact: Hertz theory (semi-axes, approach, linearised stiffness, contact
//! receptance) and the contact filter.

use railnoise_core::{c64, Receptance};
use serde::{Deserialize, Serialize};

use crate::error::{positive, Result, RollingError};

/// The wheel–rail contact force per unit roughness displacement (seed eq. 1), N/m:
/// `p/R = 1/(a_w + a_r + a_c)`, with the wheel and rail point receptances `a_w`, `a_r`
/// and the contact receptance `a_c` (all m/N, e^{+iωt}). The one definition of the
/// coupling: the analytic rolling model, the axle box and the FE chain all call it,
/// whether the receptances come from analytic models or from FE tables.
pub fn contact_force(wheel: c64, rail: c64, contact: f64) -> c64 {
    (wheel + rail + contact).inv()
}

/// The two bodies of one wheel–rail contact as point receptances, behind the
/// [`Receptance`] seam: analytic models (`ModalWheel`, the track models) or FE tables
/// (`railnoise_structure::ReceptanceTable`) plug in alike. The bodies are owned
/// (`Box::new(table)`) or borrowed (`Box::new(&table as &dyn Receptance)`, as
/// [`crate::RollingModel::contact_pair`] does), hence the lifetime.
pub struct ContactPair<'a> {
    /// The wheel's point receptance a_w at the contact, m/N.
    pub wheel: Box<dyn Receptance + 'a>,
    /// The track's (rail's) point receptance a_r at the contact, m/N.
    pub track: Box<dyn Receptance + 'a>,
    /// The contact receptance a_c, m/N.
    pub contact_receptance: f64,
}

impl<'a> ContactPair<'a> {
    /// A pair with a positive, finite contact receptance (option `contact_receptance`).
    pub fn new(
        wheel: Box<dyn Receptance + 'a>,
        track: Box<dyn Receptance + 'a>,
        contact_receptance: f64,
    ) -> Result<Self> {
        positive("contact_receptance", contact_receptance)?;
        Ok(Self {
            wheel,
            track,
            contact_receptance,
        })
    }

    /// (a_w, a_r) at `frequency_hz`, m/N.
    pub fn receptances(&self, frequency_hz: f64) -> Result<(c64, c64)> {
        let w = self
            .wheel
            .receptance(frequency_hz)
            .map_err(RollingError::from_core)?;
        let r = self
            .track
            .receptance(frequency_hz)
            .map_err(RollingError::from_core)?;
        Ok((w, r))
    }

    /// The contact force per unit roughness at `frequency_hz` ([`contact_force`]), N/m.
    pub fn force(&self, frequency_hz: f64) -> Result<c64> {
        let (w, r) = self.receptances(frequency_hz)?;
        Ok(contact_force(w, r, self.contact_receptance))
    }
}

/// Complete elliptic integrals K(m) and E(m) of parameter m = e² (0 ≤ m < 1), by the
/// arithmetic–geometric mean (Abramowitz & Stegun 17.6).
pub fn elliptic_ke(m: f64) -> (f64, f64) {
    let mut a = 1.0;
    let mut b = (1.0 - m).sqrt();
    let mut c = m.sqrt();
    let mut sum = 0.5 * c * c; // 2^{n-1} c_n² at n = 0
    let mut pow = 0.5;
    for _ in 0..60 {
        if c.abs() < 1e-16 {
            break;
        }
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        c = 0.5 * (a - b);
        a = an;
        b = bn;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let k = std::f64::consts::PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Geometry and materials of a wheel–rail contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HertzInput {
    /// Normal (static wheel) load P, N.
    pub load: f64,
    /// Wheel rolling radius, m (curvature in the rolling direction x).
    pub wheel_radius: f64,
    /// Wheel transverse profile radius, m (convex > 0; `f64::INFINITY` for a flat, conical tread).
    pub wheel_transverse_radius: f64,
    /// Rail head (crown) transverse radius, m.
    pub rail_transverse_radius: f64,
    /// Young's modulus of the wheel, Pa.
    pub wheel_youngs_modulus: f64,
    /// Poisson's ratio of the wheel.
    pub wheel_poisson_ratio: f64,
    /// Young's modulus of the rail, Pa.
    pub rail_youngs_modulus: f64,
    /// Poisson's ratio of the rail.
    pub rail_poisson_ratio: f64,
}

/// Result of the Hertz contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HertzContact {
    /// Semi-axis along the rolling direction x, m.
    pub semi_axis_x: f64,
    /// Semi-axis across the rail y, m.
    pub semi_axis_y: f64,
    /// Eccentricity e = √(1 − b²/a²) of the ellipse (a ≥ b).
    pub eccentricity: f64,
    /// Mutual approach δ of distant points, m.
    pub approach: f64,
    /// Linearised contact stiffness k_H = dP/dδ = 3P/(2δ), N/m.
    pub stiffness: f64,
    /// Maximum contact pressure p₀ = 3P/(2πab), Pa.
    pub max_pressure: f64,
    /// Contact modulus E* with 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂, Pa.
    pub contact_modulus: f64,
}

impl HertzContact {
    /// Contact receptance a_c = 1/k_H, m/N (real: the linearised contact spring).
    pub fn receptance(&self) -> f64 {
        1.0 / self.stiffness
    }
}

/// Hertz contact of two elastic bodies with aligned principal curvatures, from Johnson,
/// *Contact Mechanics* (1985), §4.2, eqs. (4.26)–(4.30) in elliptic-integral form:
///
/// * A = ½(1/R₁ₓ + 1/R₂ₓ), B = ½(1/R₁ᵧ + 1/R₂ᵧ); with a ≥ b along the axis of the smaller
///   relative curvature, the eccentricity solves B/A = [(a/b)² E(e) − K(e)] / [K(e) − E(e)];
/// * a³ = 3P [K(e) − E(e)] / (2π E* e² A), b = a√(1 − e²);
/// * δ = 3P K(e) / (2π a E*);
/// * k_H = dP/dδ = 3P/(2δ) since P ∝ δ^{3/2} at fixed e.
///
/// In the circular limit (A = B = 1/(2R)) these reduce to a = (3PR/(4E*))^{1/3},
/// δ = a²/R and k_H = 2E*a.
pub fn hertz(input: &HertzInput) -> Result<HertzContact> {
    let p = positive("contact load", input.load)?;
    let rw = positive("wheel radius", input.wheel_radius)?;
    let rr = positive("rail transverse radius", input.rail_transverse_radius)?;
    let rwt = input.wheel_transverse_radius;
    if rwt.is_nan() || rwt == 0.0 {
        return Err(RollingError::OutOfRange {
            field: "wheel transverse radius".into(),
            value: rwt,
            allowed: "non-zero (inf for a flat tread, negative for a concave worn tread)".into(),
        });
    }
    let e1 = positive("wheel Young's modulus", input.wheel_youngs_modulus)?;
    let e2 = positive("rail Young's modulus", input.rail_youngs_modulus)?;
    for (f, nu) in [
        ("wheel Poisson's ratio", input.wheel_poisson_ratio),
        ("rail Poisson's ratio", input.rail_poisson_ratio),
    ] {
        if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
            return Err(RollingError::OutOfRange {
                field: f.into(),
                value: nu,
                allowed: "[0, 0.5)".into(),
            });
        }
    }
    let estar = 1.0
        / ((1.0 - input.wheel_poisson_ratio.powi(2)) / e1
            + (1.0 - input.rail_poisson_ratio.powi(2)) / e2);
    let a_curv = 0.5 / rw; // rail is straight along x
    let b_curv = 0.5 * (1.0 / rwt + 1.0 / rr);
    if b_curv.is_nan() || b_curv <= 0.0 {
        return Err(RollingError::OutOfRange {
            field: "wheel transverse radius".into(),
            value: rwt,
            allowed: format!("a relative transverse curvature > 0 (|R| > {rr} m when concave)"),
        });
    }
    let (small, large) = (a_curv.min(b_curv), a_curv.max(b_curv));
    let ratio = large / small;
    let (major, minor, e, approach);
    if ratio - 1.0 < 1e-9 {
        // Circular contact: Johnson eq. (4.22)–(4.23).
        let r = 0.5 / small;
        let a = (3.0 * p * r / (4.0 * estar)).cbrt();
        major = a;
        minor = a;
        e = 0.0;
        approach = a * a / r;
    } else {
        let m = solve_eccentricity(ratio);
        let (k, ee) = elliptic_ke(m);
        let a3 = 3.0 * p * (k - ee) / (2.0 * std::f64::consts::PI * estar * m * small);
        let a = a3.cbrt();
        major = a;
        minor = a * (1.0 - m).sqrt();
        e = m.sqrt();
        approach = 3.0 * p * k / (2.0 * std::f64::consts::PI * a * estar);
    }
    // The major axis lies along the direction of the smaller relative curvature.
    let (ax, ay) = if a_curv <= b_curv {
        (major, minor)
    } else {
        (minor, major)
    };
    Ok(HertzContact {
        semi_axis_x: ax,
        semi_axis_y: ay,
        eccentricity: e,
        approach,
        stiffness: 1.5 * p / approach,
        max_pressure: 3.0 * p / (2.0 * std::f64::consts::PI * major * minor),
        contact_modulus: estar,
    })
}

/// Solve B/A = [(1/(1−m))E − K]/(K − E) = ratio (> 1) for m = e² by bisection.
fn solve_eccentricity(ratio: f64) -> f64 {
    let g = |m: f64| {
        let (k, e) = elliptic_ke(m);
        (e / (1.0 - m) - k) / (k - e) - ratio
    };
    // g increases monotonically from 0 (m → 0) to ∞ (m → 1); bisect in t = −lg(1 − m).
    let (mut lo, mut hi) = (1e-12f64, 15.0f64);
    let m_of = |t: f64| 1.0 - 10f64.powf(-t);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(m_of(mid)) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    m_of(0.5 * (lo + hi))
}

/// The contact model that supplies a_c.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum ContactReceptance {
    /// A fixed contact receptance, m/N (the seed uses 1e-9 m/N).
    Fixed(f64),
    /// The linearised Hertz spring a_c = 1/k_H.
    Hertz(HertzContact),
}

impl ContactReceptance {
    /// a_c, m/N.
    pub fn value(&self) -> f64 {
        match self {
            ContactReceptance::Fixed(a) => *a,
            ContactReceptance::Hertz(h) => h.receptance(),
        }
    }
}

/// Bessel function J₁(x) for real x ≥ 0 (power series below 8, Hankel asymptotic above;
/// relative error below 1e-7 on the range the contact filter uses).
fn bessel_j1(x: f64) -> f64 {
    if x < 8.0 {
        // Σ (−1)^k (x/2)^{2k+1} / (k!(k+1)!)
        let h = 0.5 * x;
        let mut term = h;
        let mut sum = h;
        for k in 1..40 {
            term *= -h * h / (k as f64 * (k + 1) as f64);
            sum += term;
            if term.abs() < 1e-17 * sum.abs().max(1e-300) {
                break;
            }
        }
        sum
    } else {
        match complex_bessel::besselj(1.0, num_complex::Complex64::new(x, 0.0)) {
            Ok(v) => v.re,
            Err(_) => {
                (2.0 / (std::f64::consts::PI * x)).sqrt() * (x - 0.75 * std::f64::consts::PI).cos()
            }
        }
    }
}

/// The analytic contact filter |H(k)|² of a contact patch with semi-axis `a` along the
/// rolling direction, for roughness fully correlated across the contact width:
/// the roughness is averaged over the patch with the chord-length weight √(1 − x²/a²),
/// whose Fourier transform gives H(ka) = 2J₁(ka)/(ka) (Remington, J. Acoust. Soc. Am. 81,
/// 1987, "Wheel/rail rolling noise I"; Thompson, *Railway Noise and Vibration*, 2009, §5.6).
pub fn correlated_filter_power(k: f64, a: f64) -> f64 {
    let x = k * a;
    if x < 1e-6 {
        return 1.0;
    }
    let h = 2.0 * bessel_j1(x) / x;
    h * h
}

/// The analytic contact filter in dB for wavelength band w (λ = 10^{w/10} m): |H|² averaged
/// over the band (32 points uniform in lg λ), so that the zeros of J₁ do not dominate.
pub fn correlated_filter_band_db(w: i32, semi_axis_x: f64) -> f64 {
    let n = 32;
    let mut sum = 0.0;
    for i in 0..n {
        let t = (i as f64 + 0.5) / n as f64 - 0.5; // in band units
        let lam = 10f64.powf((w as f64 + t) / 10.0);
        sum += correlated_filter_power(2.0 * std::f64::consts::PI / lam, semi_axis_x);
    }
    10.0 * (sum / n as f64).log10()
}
