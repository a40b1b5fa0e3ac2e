//! 2.5D radiation: the axial-wavenumber transform, its quadrature, and the
//! point-over-plane verification (`railnoise verify point-over-plane --method 2.5d`).
//!
//! A body invariant along x radiates p(x, y, z) = (1/2π)∫ p̂(κ, y, z) e^{−iκx} dκ,
//! p̂(κ) = ∫ p(x) e^{+iκx} dx. Each p̂(κ) solves the plane problem of
//! [`crate::reduced`] with k_eff = √(k² − κ²), taken with Im k_eff ≤ 0: real
//! for |κ| < k (propagating), −i√(κ² − k²) for |κ| > k (evanescent, decaying
//! as e^{−√(κ²−k²) s}). The 2-D problem depends on κ² only, so one
//! factorisation serves ±κ (and every source at that κ).
//!
//! ## The κ quadrature ([`WavenumberRule`])
//!
//! p̂ has branch points at κ = ±k, where k_eff = 0 and p̂ ~ ln|k_eff| (the 2-D
//! Green's function). The substitutions κ = k cos θ on [0, k] and κ = k cosh t
//! on [k, κ_max] put the factor dκ = k sin θ dθ = k_eff dθ (resp.
//! k sinh t dt) in front of the logarithm, leaving a θ ln θ endpoint
//! behaviour that Gauss–Legendre integrates at an algebraic rate (measured:
//! see the tests). The evanescent tail is cut at κ_max where
//! √(κ_max² − k²)·s_min = [`EVANESCENT_DECADES`]·ln 10 (s_min: the smallest
//! source–receiver distance in the cross-section).

use std::time::Instant;

use railnoise_core::{c64, Air, ExactSolution};
use railnoise_fem::Par;
use serde::{Deserialize, Serialize};

use crate::error::{check_positive, check_range, HelmholtzError};
use crate::exact::{hankel2, Harmonic, ImageSource};
use crate::infinite::MAX_RADIAL_ORDER;
use crate::reduced::{
    half_disc, plane_mesh, PlaneInfiniteBoundary, ReducedModel, ReducedSpec, Reduction,
};

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// Decades of evanescent decay kept at the cut κ_max of the evanescent tail.
pub const EVANESCENT_DECADES: f64 = 12.0;

/// The cross-section wavenumber k_eff = √(k² − κ²) on the branch Im ≤ 0
/// (propagating for |κ| < k, decaying otherwise; a complex k for absorption).
pub fn cross_wavenumber(k: c64, kappa: f64) -> c64 {
    let s = (k * k - kappa * kappa).sqrt();
    if s.im > 0.0 {
        -s
    } else {
        s
    }
}

/// Nodes κ_j ≥ 0 and weights w_j of ∫_0^{κ_max} f(κ) dκ ≈ Σ w_j f(κ_j).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WavenumberRule {
    /// Axial wavenumbers, rad/m.
    pub kappa: Vec<f64>,
    /// Weights, rad/m.
    pub weight: Vec<f64>,
    /// Nodes below k (propagating).
    pub n_propagating: usize,
}

impl WavenumberRule {
    /// `n_propagating` Gauss points in θ (κ = k cos θ) and `n_evanescent` in t
    /// (κ = k cosh t, up to κ_max); `kappa_max` ≤ k drops the evanescent part.
    pub fn new(
        k: f64,
        n_propagating: usize,
        n_evanescent: usize,
        kappa_max: f64,
    ) -> Result<Self, HelmholtzError> {
        check_positive("acoustic wavenumber k", k)?;
        check_range("propagating κ points", n_propagating as f64, 1.0, 1e5)?;
        check_range("evanescent κ points", n_evanescent as f64, 0.0, 1e5)?;
        check_positive("kappa_max", kappa_max)?;
        let mut kappa = Vec::new();
        let mut weight = Vec::new();
        let (x, w) = railnoise_fem::gauss_legendre(n_propagating);
        let half = 0.25 * std::f64::consts::PI;
        for (x, w) in x.iter().zip(&w) {
            let th = half * (1.0 + x);
            kappa.push(k * th.cos());
            weight.push(k * th.sin() * half * w);
        }
        if kappa_max > k && n_evanescent > 0 {
            let tmax = (kappa_max / k).acosh();
            let (x, w) = railnoise_fem::gauss_legendre(n_evanescent);
            for (x, w) in x.iter().zip(&w) {
                let t = 0.5 * tmax * (1.0 + x);
                kappa.push(k * t.cosh());
                weight.push(k * t.sinh() * 0.5 * tmax * w);
            }
        }
        Ok(WavenumberRule {
            kappa,
            weight,
            n_propagating,
        })
    }

    /// κ_max of the evanescent tail for a smallest source–receiver distance
    /// `s_min` in the cross-section.
    pub fn evanescent_cut(k: f64, s_min: f64) -> Result<f64, HelmholtzError> {
        check_positive("smallest source–receiver distance", s_min)?;
        let q = EVANESCENT_DECADES * std::f64::consts::LN_10 / s_min;
        Ok((k * k + q * q).sqrt())
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.kappa.len()
    }

    /// True if empty.
    pub fn is_empty(&self) -> bool {
        self.kappa.is_empty()
    }

    /// p(x) = (1/2π)∫ p̂(κ) e^{−iκx} dκ for p̂ even in κ: (1/π) Σ w_j p̂_j cos κ_j x.
    pub fn inverse_even(&self, p_hat: &[c64], x: f64) -> c64 {
        self.kappa
            .iter()
            .zip(&self.weight)
            .zip(p_hat)
            .map(|((k, w), p)| *p * (w * (k * x).cos()))
            .sum::<c64>()
            / std::f64::consts::PI
    }

    /// p(x) = (1/2π)∫ p̂(κ) e^{−iκx} dκ from the values at +κ_j and −κ_j.
    pub fn inverse(&self, p_plus: &[c64], p_minus: &[c64], x: f64) -> c64 {
        let mut s = c64::new(0.0, 0.0);
        for j in 0..self.len() {
            let e = (-I * self.kappa[j] * x).exp();
            s += (p_plus[j] * e + p_minus[j] * e.conj()) * self.weight[j];
        }
        s / (2.0 * std::f64::consts::PI)
    }
}

/// The exact κ-domain field of a monopole Q at (y_s, z_s) over the rigid
/// plane z = 0: p̂ = iωρQ (−i/4)[H₀⁽²⁾(k_eff s) + H₀⁽²⁾(k_eff s′)].
pub fn point_over_plane_hat(
    medium: &Harmonic,
    volume_velocity: c64,
    source_yz: [f64; 2],
    kappa: f64,
    yz: [f64; 2],
) -> Result<c64, HelmholtzError> {
    let ke = cross_wavenumber(medium.k, kappa);
    let mut sum = c64::new(0.0, 0.0);
    for zs in [source_yz[1], -source_yz[1]] {
        let s = ((yz[0] - source_yz[0]).powi(2) + (yz[1] - zs).powi(2)).sqrt();
        sum += hankel2(0.0, ke * s)?;
    }
    Ok(I * medium.omega * medium.density * volume_velocity * (-0.25 * I) * sum)
}

/// Options of the point-over-plane 2.5D verification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointOverPlaneOptions {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Source (y, z), m; x = 0.
    pub source_yz: [f64; 2],
    /// Envelope radius (half-disc over the plane), m.
    pub radius: f64,
    /// P2 elements per wavelength at k.
    pub elements_per_wavelength: f64,
    /// Infinite-element radial order.
    pub ie_order: usize,
    /// κ points on [0, k].
    pub n_propagating: usize,
    /// κ points on [k, κ_max].
    pub n_evanescent: usize,
    /// Receivers (x, y, z), m (z > 0).
    pub receivers: Vec<[f64; 3]>,
}

impl Default for PointOverPlaneOptions {
    fn default() -> Self {
        PointOverPlaneOptions {
            frequency_hz: 250.0,
            source_yz: [0.1, 0.25],
            radius: 1.0,
            elements_per_wavelength: 8.0,
            ie_order: 6,
            n_propagating: 48,
            n_evanescent: 16,
            receivers: vec![
                [0.0, 2.0, 1.0],
                [1.0, -1.5, 0.5],
                [2.0, 0.5, 3.0],
                [0.5, 0.6, 0.3],
            ],
        }
    }
}

/// Result of the point-over-plane verification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointOverPlaneReport {
    /// max over receivers |p_2.5D − p_image|/|p_image| (the answer).
    pub rel_error: f64,
    /// The same for the exact κ-domain field through the same κ rule (the κ-quadrature error alone).
    pub kappa_rule_error: f64,
    /// max over receivers of Σ_j w_j|p̂_h − p̂|/Σ_j w_j|p̂| over the κ nodes (the 2-D FE error alone).
    pub fe_error_kappa: f64,
    /// Unknowns per 2-D problem.
    pub ndof: usize,
    /// Number of κ (one factorisation each).
    pub n_kappa: usize,
    /// Element size, m.
    pub element_size: f64,
    /// Seconds: mesh and assembly.
    pub assemble_s: f64,
    /// Seconds: all κ solves.
    pub solve_s: f64,
}

/// Run the point-over-plane check: a monopole at (0, y_s, z_s) over the rigid
/// plane z = 0, solved per κ on a half-disc with 2-D infinite elements,
/// transformed back and compared with the exact image solution.
pub fn point_over_plane(o: &PointOverPlaneOptions) -> Result<PointOverPlaneReport, HelmholtzError> {
    check_positive("frequency_hz", o.frequency_hz)?;
    check_range(
        "elements_per_wavelength",
        o.elements_per_wavelength,
        2.0,
        40.0,
    )?;
    check_range("ie_order", o.ie_order as f64, 1.0, MAX_RADIAL_ORDER as f64)?;
    check_positive("radius", o.radius)?;
    check_positive("source height", o.source_yz[1])?;
    if o.source_yz[0].hypot(o.source_yz[1]) >= o.radius {
        return Err(HelmholtzError::OutOfRange {
            field: "source distance from the envelope centre".into(),
            value: o.source_yz[0].hypot(o.source_yz[1]),
            allowed: format!("< radius {}", o.radius),
        });
    }
    let t0 = Instant::now();
    let air = Air::default();
    let medium = Harmonic::new(&air, o.frequency_hz, 0.0)?;
    let k = medium.k.re;
    let h = 2.0 * std::f64::consts::PI / k / o.elements_per_wavelength;
    let h = h.min(o.radius / 4.0);
    let mesh = plane_mesh(
        &half_disc(o.radius, 0.0, h),
        &[],
        h,
        [0.0, 0.0],
        o.radius,
        &[],
    )?;
    let model = ReducedModel::new(
        mesh,
        ReducedSpec {
            air,
            reduction: Reduction::TwoHalfD,
            infinite: PlaneInfiniteBoundary {
                face_set: "arc".into(),
                pole: [0.0, 0.0],
                order: o.ie_order,
            },
        },
    )?;
    let q = c64::new(1e-3, 0.0);
    let weights = model.point_weights(o.source_yz)?;
    let n = model.n_dofs();
    let s_min = o
        .receivers
        .iter()
        .map(|r| (r[1] - o.source_yz[0]).hypot(r[2] - o.source_yz[1]))
        .fold(f64::INFINITY, f64::min);
    let rule = WavenumberRule::new(
        k,
        o.n_propagating,
        o.n_evanescent,
        WavenumberRule::evanescent_cut(k, s_min)?,
    )?;
    let assemble_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut solver = model.analysed_solver(Par::Seq)?;
    let nr = o.receivers.len();
    let mut fe_hat = vec![vec![c64::new(0.0, 0.0); rule.len()]; nr];
    let mut ex_hat = vec![vec![c64::new(0.0, 0.0); rule.len()]; nr];
    let mut rhs = vec![c64::new(0.0, 0.0); n];
    let mut fe_err = vec![0.0; nr];
    let mut fe_ref = vec![0.0; nr];
    for (j, &kappa) in rule.kappa.iter().enumerate() {
        let ke = cross_wavenumber(medium.k, kappa);
        rhs.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
        let s = I * medium.omega * medium.density * q;
        for &(d, w) in &weights {
            rhs[d] += s * w;
        }
        model.solve_many(ke, 0, &mut rhs, 1, &mut solver)?;
        for (i, r) in o.receivers.iter().enumerate() {
            let ph = model.evaluate(&rhs, ke, [r[1], r[2]])?;
            let pe = point_over_plane_hat(&medium, q, o.source_yz, kappa, [r[1], r[2]])?;
            fe_err[i] += rule.weight[j] * (ph - pe).norm();
            fe_ref[i] += rule.weight[j] * pe.norm();
            fe_hat[i][j] = ph;
            ex_hat[i][j] = pe;
        }
    }
    let exact = ImageSource::new([0.0, o.source_yz[0], o.source_yz[1]], 0.0, medium, q)?;
    let mut rel: f64 = 0.0;
    let mut rule_err: f64 = 0.0;
    for (i, r) in o.receivers.iter().enumerate() {
        let pe = exact.value(*r);
        rel = rel.max((rule.inverse_even(&fe_hat[i], r[0]) - pe).norm() / pe.norm());
        rule_err = rule_err.max((rule.inverse_even(&ex_hat[i], r[0]) - pe).norm() / pe.norm());
    }
    Ok(PointOverPlaneReport {
        rel_error: rel,
        kappa_rule_error: rule_err,
        fe_error_kappa: fe_err
            .iter()
            .zip(&fe_ref)
            .map(|(e, r)| e / r)
            .fold(0.0, f64::max),
        ndof: n,
        n_kappa: rule.len(),
        element_size: h,
        assemble_s,
        solve_s: t1.elapsed().as_secs_f64(),
    })
}

/// The κ-quadrature error alone: the exact κ-domain field of the point over
/// the plane through [`WavenumberRule`] with `n_propagating` and
/// `n_evanescent` points, against the exact 3-D image solution at `receivers`
/// (max relative error). No FE solve; used for the convergence rate.
pub fn kappa_rule_error(
    frequency_hz: f64,
    source_yz: [f64; 2],
    receivers: &[[f64; 3]],
    n_propagating: usize,
    n_evanescent: usize,
) -> Result<f64, HelmholtzError> {
    let medium = Harmonic::new(&Air::default(), frequency_hz, 0.0)?;
    let k = medium.k.re;
    let q = c64::new(1e-3, 0.0);
    let s_min = receivers
        .iter()
        .map(|r| (r[1] - source_yz[0]).hypot(r[2] - source_yz[1]))
        .fold(f64::INFINITY, f64::min);
    let rule = WavenumberRule::new(
        k,
        n_propagating,
        n_evanescent,
        WavenumberRule::evanescent_cut(k, s_min)?,
    )?;
    let exact = ImageSource::new([0.0, source_yz[0], source_yz[1]], 0.0, medium, q)?;
    let mut err: f64 = 0.0;
    for r in receivers {
        let hat: Vec<c64> = rule
            .kappa
            .iter()
            .map(|&kp| point_over_plane_hat(&medium, q, source_yz, kp, [r[1], r[2]]))
            .collect::<Result<_, _>>()?;
        let pe = exact.value(*r);
        err = err.max((rule.inverse_even(&hat, r[0]) - pe).norm() / pe.norm());
    }
    Ok(err)
}
