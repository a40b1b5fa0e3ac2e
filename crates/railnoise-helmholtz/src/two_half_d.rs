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
//!
//! A far receiver's p̂(κ) = a(κ) e^{−ik_eff μ} oscillates in κ with its distance; the
//! amplitude a does not. [`InterpolatedRule`] solves the 2-D problem on a rule sized by the
//! envelope and the source, interpolates a (barycentric, on the Gauss nodes in θ) to a rule
//! sized by the farthest receiver and puts the exact phase back there (measured on the
//! point over the plane with receivers to 30 m: see `railnoise`'s radiation tests).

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
        Self::evanescent_cut_decades(k, s_min, EVANESCENT_DECADES)
    }

    /// [`Self::evanescent_cut`] at `decades` of decay.
    pub fn evanescent_cut_decades(k: f64, s_min: f64, decades: f64) -> Result<f64, HelmholtzError> {
        check_positive("smallest source–receiver distance", s_min)?;
        check_range("evanescent decades", decades, 1.0, 30.0)?;
        let q = decades * std::f64::consts::LN_10 / s_min;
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

/// A κ rule whose propagating part is solved on fewer nodes than it is integrated on.
///
/// A 2-D solution seen at a receiver is p̂(κ) = a(κ) e^{−ik_eff μ} with μ its distance past
/// the envelope ([`crate::reduced::PointFunctional`]): the fast phase k_eff μ of a far
/// receiver is known, and the amplitude a(κ) varies only on the scale of the source's extent
/// and the envelope. The FE is solved at the `solved` rule's nodes; a(κ) is carried to the
/// `fine` rule's propagating nodes by barycentric Lagrange interpolation on the
/// Gauss–Legendre nodes in θ (κ = k cos θ), the exact phase put back there, and the
/// integral taken with the fine rule. The evanescent nodes are the same in both (solved,
/// not interpolated). The number of 2-D solves then grows with the envelope's size, not
/// with the farthest receiver's distance.
#[derive(Debug, Clone, PartialEq)]
pub struct InterpolatedRule {
    /// The nodes where the 2-D problem is solved.
    pub solved: WavenumberRule,
    /// The nodes of the inverse transform (propagating: interpolated; evanescent: `solved`'s).
    pub fine: WavenumberRule,
    /// Row-major n_fine_prop × n_solved_prop interpolation weights (empty: fine = solved).
    interp: Vec<f64>,
}

impl InterpolatedRule {
    /// `n_solved` propagating nodes solved, `n_fine` integrated (`n_fine` ≤ `n_solved`: no
    /// interpolation), `n_evanescent` evanescent nodes up to `kappa_max`.
    pub fn new(
        k: f64,
        n_solved: usize,
        n_fine: usize,
        n_evanescent: usize,
        kappa_max: f64,
    ) -> Result<Self, HelmholtzError> {
        let solved = WavenumberRule::new(k, n_solved, n_evanescent, kappa_max)?;
        if n_fine <= n_solved {
            return Ok(InterpolatedRule {
                fine: solved.clone(),
                solved,
                interp: Vec::new(),
            });
        }
        let fine = WavenumberRule::new(k, n_fine, n_evanescent, kappa_max)?;
        let (xs, ws) = railnoise_fem::gauss_legendre(n_solved);
        let (xf, _) = railnoise_fem::gauss_legendre(n_fine);
        // barycentric weights of the Gauss–Legendre nodes: (−1)^j √((1 − x_j²) w_j)
        let lambda: Vec<f64> = xs
            .iter()
            .zip(&ws)
            .enumerate()
            .map(|(j, (x, w))| {
                let s = ((1.0 - x * x) * w).sqrt();
                if j % 2 == 0 {
                    s
                } else {
                    -s
                }
            })
            .collect();
        let mut interp = vec![0.0; n_fine * n_solved];
        for (i, &t) in xf.iter().enumerate() {
            let row = &mut interp[i * n_solved..(i + 1) * n_solved];
            if let Some(j) = xs.iter().position(|&x| (x - t).abs() < 1e-15) {
                row[j] = 1.0;
                continue;
            }
            let mut den = 0.0;
            for (j, (&x, &l)) in xs.iter().zip(&lambda).enumerate() {
                row[j] = l / (t - x);
                den += row[j];
            }
            row.iter_mut().for_each(|v| *v /= den);
        }
        Ok(InterpolatedRule {
            solved,
            fine,
            interp,
        })
    }

    /// p(x) = (1/2π)∫ p̂(κ) e^{−iκx} dκ for p̂(±κ) = a(±κ) e^{−ik_eff μ}, from the
    /// amplitudes `amp_plus`, `amp_minus` at the solved nodes, at wavenumber `k`.
    pub fn inverse(&self, k: c64, amp_plus: &[c64], amp_minus: &[c64], mu: f64, x: f64) -> c64 {
        let ns = self.solved.n_propagating;
        let phase = |kappa: f64| (-I * cross_wavenumber(k, kappa) * mu).exp();
        let mut s = c64::new(0.0, 0.0);
        let mut term = |kappa: f64, w: f64, ap: c64, am: c64| {
            let e = (-I * kappa * x).exp();
            s += (ap * e + am * e.conj()) * (phase(kappa) * w);
        };
        if self.interp.is_empty() {
            for j in 0..self.solved.len() {
                term(
                    self.solved.kappa[j],
                    self.solved.weight[j],
                    amp_plus[j],
                    amp_minus[j],
                );
            }
        } else {
            let nf = self.fine.n_propagating;
            for i in 0..nf {
                let row = &self.interp[i * ns..(i + 1) * ns];
                let (mut ap, mut am) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
                for ((r, p), m) in row.iter().zip(amp_plus).zip(amp_minus) {
                    ap += *p * *r;
                    am += *m * *r;
                }
                term(self.fine.kappa[i], self.fine.weight[i], ap, am);
            }
            for j in ns..self.solved.len() {
                term(
                    self.solved.kappa[j],
                    self.solved.weight[j],
                    amp_plus[j],
                    amp_minus[j],
                );
            }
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
    /// Propagating κ points where the 2-D problem is solved, the amplitudes interpolated to
    /// the `n_propagating` of the quadrature ([`InterpolatedRule`]); `None`: all solved.
    #[serde(default)]
    pub n_propagating_solved: Option<usize>,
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
            n_propagating_solved: None,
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
    /// Number of κ of the inverse transform (≥ `n_kappa` with interpolation).
    #[serde(default)]
    pub n_kappa_quadrature: usize,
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
    let rule = InterpolatedRule::new(
        k,
        o.n_propagating_solved.unwrap_or(o.n_propagating),
        o.n_propagating,
        o.n_evanescent,
        WavenumberRule::evanescent_cut(k, s_min)?,
    )?;
    let assemble_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut solver = model.analysed_solver(Par::Seq)?;
    let nr = o.receivers.len();
    let functionals: Vec<_> = o
        .receivers
        .iter()
        .map(|r| model.point_functional([r[1], r[2]]))
        .collect::<Result<_, _>>()?;
    let ns = rule.solved.len();
    let mut amp = vec![vec![c64::new(0.0, 0.0); ns]; nr];
    let mut rhs = vec![c64::new(0.0, 0.0); n];
    let mut fe_err = vec![0.0; nr];
    let mut fe_ref = vec![0.0; nr];
    for (j, &kappa) in rule.solved.kappa.iter().enumerate() {
        let ke = cross_wavenumber(medium.k, kappa);
        rhs.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
        let s = I * medium.omega * medium.density * q;
        for &(d, w) in &weights {
            rhs[d] += s * w;
        }
        model.solve_many(ke, 0, &mut rhs, 1, &mut solver)?;
        for (i, r) in o.receivers.iter().enumerate() {
            let a = functionals[i].amplitude(&rhs);
            let ph = a * (-I * ke * functionals[i].mu).exp();
            let pe = point_over_plane_hat(&medium, q, o.source_yz, kappa, [r[1], r[2]])?;
            fe_err[i] += rule.solved.weight[j] * (ph - pe).norm();
            fe_ref[i] += rule.solved.weight[j] * pe.norm();
            amp[i][j] = a;
        }
    }
    let exact = ImageSource::new([0.0, o.source_yz[0], o.source_yz[1]], 0.0, medium, q)?;
    let mut rel: f64 = 0.0;
    let mut rule_err: f64 = 0.0;
    for (i, r) in o.receivers.iter().enumerate() {
        let pe = exact.value(*r);
        let p = rule.inverse(medium.k, &amp[i], &amp[i], functionals[i].mu, r[0]);
        rel = rel.max((p - pe).norm() / pe.norm());
        let ex_hat: Vec<c64> = rule
            .fine
            .kappa
            .iter()
            .map(|&kp| point_over_plane_hat(&medium, q, o.source_yz, kp, [r[1], r[2]]))
            .collect::<Result<_, _>>()?;
        rule_err = rule_err.max((rule.fine.inverse_even(&ex_hat, r[0]) - pe).norm() / pe.norm());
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
        n_kappa: rule.solved.len(),
        n_kappa_quadrature: rule.fine.len(),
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
    kappa_rule_error_with(
        frequency_hz,
        source_yz,
        receivers,
        n_propagating,
        n_evanescent,
        EVANESCENT_DECADES,
    )
}

/// [`kappa_rule_error`] with the evanescent tail cut at `decades` of decay at the nearest
/// receiver ([`WavenumberRule::evanescent_cut_decades`]): the truncation error of the cut.
pub fn kappa_rule_error_with(
    frequency_hz: f64,
    source_yz: [f64; 2],
    receivers: &[[f64; 3]],
    n_propagating: usize,
    n_evanescent: usize,
    decades: f64,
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
        WavenumberRule::evanescent_cut_decades(k, s_min, decades)?,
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
