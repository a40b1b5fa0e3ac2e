//! Axisymmetric radiation per circumferential order, and the sphere
//! verification (`railnoise verify axisymmetric-sphere --order N`).
//!
//! A body of revolution about the z axis with surface velocity
//! v(r, φ, z) = Σ_n v_n(r, z) cos nφ radiates p = Σ_n p_n(r, z) cos nφ, each
//! p_n from the meridian problem of [`crate::reduced`] with order n
//! (spherical infinite elements on a semicircle about a pole on the axis).
//!
//! The exact check ([`SphericalRadiator`]): a sphere of radius a whose
//! surface moves radially with V P_l^m(cos θ) cos mφ radiates
//! p = A h_l⁽²⁾(kR) P_l^m(cos θ) cos mφ, A = −iωρV/(k h_l⁽²⁾′(ka)) (from
//! ∂p/∂R = −iωρ v_R), h_l⁽²⁾(z) = √(π/2z) H⁽²⁾_{l+½}(z) ~ i^{l+1} e^{−iz}/z.
//! The case with order n uses l = m = n: n = 0 is the breathing sphere,
//! n = 2 the sectoral "oscillating" mode v ∝ sin²θ cos 2φ.

use std::time::Instant;

use railnoise_core::{c64, Air};
use railnoise_fem::{AcousticSource, Par};
use serde::{Deserialize, Serialize};

use crate::error::{check_positive, check_range, HelmholtzError};
use crate::exact::{hankel2, Harmonic};
use crate::infinite::MAX_RADIAL_ORDER;
use crate::reduced::{
    arc_points, meridian_polygon, plane_mesh, PlaneInfiniteBoundary, ReducedModel, ReducedSpec,
    Reduction,
};
use crate::sources::NormalVelocity;

/// Spherical Hankel function of the second kind h_l⁽²⁾(z).
pub fn spherical_hankel2(l: usize, z: c64) -> Result<c64, HelmholtzError> {
    let h = hankel2(l as f64 + 0.5, z)?;
    Ok(h * (std::f64::consts::PI / (2.0 * z)).sqrt())
}

/// Associated Legendre function P_l^m(x) without the Condon–Shortley phase.
pub fn associated_legendre(l: usize, m: usize, x: f64) -> f64 {
    if m > l {
        return 0.0;
    }
    // P_m^m = (2m−1)!! (1 − x²)^{m/2}
    let s = (1.0 - x * x).max(0.0).sqrt();
    let mut pmm = 1.0;
    for i in 0..m {
        pmm *= (2 * i + 1) as f64 * s;
    }
    if l == m {
        return pmm;
    }
    let mut pm1 = x * (2 * m + 1) as f64 * pmm;
    if l == m + 1 {
        return pm1;
    }
    let mut pl = 0.0;
    for ll in m + 2..=l {
        pl = ((2 * ll - 1) as f64 * x * pm1 - (ll + m - 1) as f64 * pmm) / (ll - m) as f64;
        pmm = pm1;
        pm1 = pl;
    }
    pl
}

/// The field of a sphere vibrating in one spherical harmonic (meridian part,
/// without the cos mφ factor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalRadiator {
    /// Radius a, m (centre at the origin).
    pub radius: f64,
    /// Degree l.
    pub degree: usize,
    /// Circumferential order m ≤ l.
    pub order: usize,
    /// Medium.
    pub medium: Harmonic,
    /// Velocity amplitude V, m/s.
    pub velocity: c64,
    amplitude: c64,
}

impl SphericalRadiator {
    /// A sphere of radius `radius` with radial surface velocity V P_l^m(cos θ).
    pub fn new(
        radius: f64,
        degree: usize,
        order: usize,
        medium: Harmonic,
        velocity: c64,
    ) -> Result<Self, HelmholtzError> {
        check_positive("sphere radius", radius)?;
        if order > degree {
            return Err(HelmholtzError::OutOfRange {
                field: "circumferential order m".into(),
                value: order as f64,
                allowed: format!("0..={degree} (the degree l)"),
            });
        }
        let k = medium.k;
        let z = k * radius;
        let hl = spherical_hankel2(degree, z)?;
        // h_l' = h_{l−1} − (l+1)/z h_l; h_{−1}... for l = 0: h_0' = −h_1
        let dh = if degree == 0 {
            -spherical_hankel2(1, z)?
        } else {
            spherical_hankel2(degree - 1, z)? - hl * ((degree + 1) as f64) / z
        };
        let amplitude = -c64::new(0.0, 1.0) * medium.omega * medium.density * velocity / (k * dh);
        Ok(SphericalRadiator {
            radius,
            degree,
            order,
            medium,
            velocity,
            amplitude,
        })
    }

    /// p_m(r, z) at meridian point (r, z).
    pub fn value(&self, rz: [f64; 2]) -> Result<c64, HelmholtzError> {
        let rr = rz[0].hypot(rz[1]);
        let ct = rz[1] / rr;
        Ok(self.amplitude
            * spherical_hankel2(self.degree, self.medium.k * rr)?
            * associated_legendre(self.degree, self.order, ct))
    }

    /// Radial surface velocity V P_l^m(cos θ) at meridian point (r, z) of the sphere.
    pub fn surface_velocity(&self, rz: [f64; 2]) -> c64 {
        let ct = rz[1] / rz[0].hypot(rz[1]);
        self.velocity * associated_legendre(self.degree, self.order, ct)
    }
}

/// Options of the axisymmetric sphere check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SphereOptions {
    /// Circumferential order n (= degree l of the mode).
    pub order: usize,
    /// ka.
    pub ka: f64,
    /// Outer (envelope) radius in sphere radii.
    pub outer_radius: f64,
    /// P2 elements per wavelength.
    pub elements_per_wavelength: f64,
    /// Infinite-element radial order (None: n + 1, which carries h_n exactly).
    pub ie_order: Option<usize>,
}

impl Default for SphereOptions {
    fn default() -> Self {
        SphereOptions {
            order: 0,
            ka: 2.0,
            outer_radius: 2.0,
            elements_per_wavelength: 8.0,
            ie_order: None,
        }
    }
}

/// Result of the sphere check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphereReport {
    /// Circumferential order n.
    pub order: usize,
    /// max over FE nodes and receivers (10 and 50 radii) of |p_h − p|/max|p| on the same set.
    pub rel_error: f64,
    /// Relative nodal ℓ2 error over the FE mesh.
    pub rel_l2_error: f64,
    /// Largest relative error at receivers at 10 and 50 radii (IE region).
    pub max_rel_error_at_receivers: f64,
    /// Unknowns.
    pub ndof: usize,
    /// Element size, m.
    pub element_size: f64,
    /// IE radial order.
    pub ie_order: usize,
    /// Seconds: mesh and assembly.
    pub assemble_s: f64,
    /// Seconds: factorisation and solve.
    pub solve_s: f64,
}

/// Radius of the sphere of the check, m.
pub const SPHERE_RADIUS: f64 = 0.5;

/// Run the sphere check at circumferential order `o.order`.
pub fn sphere(o: &SphereOptions) -> Result<SphereReport, HelmholtzError> {
    check_range("order", o.order as f64, 0.0, 20.0)?;
    check_range("ka", o.ka, 1e-3, 50.0)?;
    check_range("outer_radius", o.outer_radius, 1.05, 20.0)?;
    check_range(
        "elements_per_wavelength",
        o.elements_per_wavelength,
        2.0,
        40.0,
    )?;
    let ie_order = o.ie_order.unwrap_or((o.order + 1).min(MAX_RADIAL_ORDER));
    check_range("ie_order", ie_order as f64, 1.0, MAX_RADIAL_ORDER as f64)?;
    let t0 = Instant::now();
    let a = SPHERE_RADIUS;
    let air = Air::default();
    let medium = Harmonic::from_ka(&air, o.ka, a)?;
    let k = medium.k.re;
    let h = (2.0 * std::f64::consts::PI / k / o.elements_per_wavelength).min(a / 2.0);
    let big = o.outer_radius * a;
    let half = std::f64::consts::FRAC_PI_2;
    let mut body = arc_points([0.0, 0.0], a, half, -half, h);
    for p in &mut body {
        if p[0].abs() < 1e-12 {
            p[0] = 0.0;
        }
    }
    let poly = meridian_polygon(big, &body, h);
    let mesh = plane_mesh(&poly, &[], h, [0.0, 0.0], big, &[([0.0, 0.0], a)])?;
    let model = ReducedModel::new(
        mesh,
        ReducedSpec {
            air,
            reduction: Reduction::Axisymmetric,
            infinite: PlaneInfiniteBoundary {
                face_set: "arc".into(),
                pole: [0.0, 0.0],
                order: ie_order,
            },
        },
    )?;
    let exact = SphericalRadiator::new(a, o.order, o.order, medium, c64::new(1e-3, 0.0))?;
    // the walls are the axis (no load: r = 0) and the sphere; the outward
    // body velocity runs against n (out of the fluid), and r weights the measure
    let ex = exact;
    let source = NormalVelocity {
        face_set: "walls".into(),
        density: medium.density,
        velocity: move |x: [f64; 3], _n: [f64; 3]| -ex.surface_velocity([x[0], x[1]]) * x[0],
    };
    let n = model.n_dofs();
    let mut rhs = vec![c64::new(0.0, 0.0); n];
    source.add_to_rhs(medium.omega, model.space(), &mut rhs)?;
    let assemble_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut solver = model.analysed_solver(Par::Seq)?;
    model.solve_many(medium.k, o.order, &mut rhs, 1, &mut solver)?;
    let solve_s = t1.elapsed().as_secs_f64();
    let (mut e2, mut r2, mut emax, mut rmax) = (0.0, 0.0, 0.0f64, 0.0f64);
    for (i, x) in model.space().nodes().iter().enumerate() {
        let pe = exact.value([x[0], x[1]])?;
        let d = (rhs[model.space().dof(i, 0)] - pe).norm();
        e2 += d * d;
        r2 += pe.norm_sqr();
        emax = emax.max(d);
        rmax = rmax.max(pe.norm());
    }
    let mut rec_err: f64 = 0.0;
    for dist in [10.0 * a, 50.0 * a] {
        for th in [0.3f64, 0.9, 1.5, 2.2] {
            let x = [dist * th.sin(), dist * th.cos()];
            let pe = exact.value(x)?;
            let ph = model.evaluate(&rhs, medium.k, x)?;
            rec_err = rec_err.max((ph - pe).norm() / pe.norm());
        }
    }
    Ok(SphereReport {
        order: o.order,
        rel_error: (emax / rmax).max(rec_err),
        rel_l2_error: (e2 / r2).sqrt(),
        max_rel_error_at_receivers: rec_err,
        ndof: n,
        element_size: h,
        ie_order,
        assemble_s,
        solve_s,
    })
}

/// The n-truncation check: a point monopole Q at the off-axis meridian point
/// `source_rz` in free space, solved per order n = 0..=`n_max` on the meridian
/// half-disc of radius `radius` (the load of order n is iωρQ N_i(x_s)/c_n,
/// c_0 = 2π, c_n = π, from the φ integral of cos² nφ), summed as
/// p = Σ_n p_n cos nφ at `receivers` (r, φ, z) and compared with the free
/// field iωρQ e^{−ikR}/(4πR). Returns the largest relative error after each
/// truncation N = 0..=n_max, and the DOFs per meridian problem.
pub fn point_source_orders(
    frequency_hz: f64,
    source_rz: [f64; 2],
    radius: f64,
    elements_per_wavelength: f64,
    receivers: &[[f64; 3]],
    n_max: usize,
) -> Result<(Vec<f64>, usize), HelmholtzError> {
    check_positive("frequency_hz", frequency_hz)?;
    check_positive("source r", source_rz[0])?;
    check_range("n_max", n_max as f64, 0.0, 200.0)?;
    check_range(
        "elements_per_wavelength",
        elements_per_wavelength,
        2.0,
        40.0,
    )?;
    let air = Air::default();
    let medium = Harmonic::new(&air, frequency_hz, 0.0)?;
    let k = medium.k.re;
    let h = (2.0 * std::f64::consts::PI / k / elements_per_wavelength).min(radius / 4.0);
    let half = std::f64::consts::FRAC_PI_2;
    let poly = meridian_polygon(radius, &[], h);
    let _ = half;
    let mesh = plane_mesh(&poly, &[], h, [0.0, 0.0], radius, &[])?;
    let model = ReducedModel::new(
        mesh,
        ReducedSpec {
            air,
            reduction: Reduction::Axisymmetric,
            infinite: PlaneInfiniteBoundary {
                face_set: "arc".into(),
                pole: [0.0, 0.0],
                order: MAX_RADIAL_ORDER,
            },
        },
    )?;
    let q = c64::new(1e-3, 0.0);
    let weights = model.point_weights(source_rz)?;
    let mut solver = model.analysed_solver(Par::Seq)?;
    let n = model.n_dofs();
    let mut sums = vec![c64::new(0.0, 0.0); receivers.len()];
    let exact: Vec<c64> = receivers
        .iter()
        .map(|r| {
            let xs = [source_rz[0], 0.0, source_rz[1]];
            let x = [r[0] * r[1].cos(), r[0] * r[1].sin(), r[2]];
            crate::exact::green_3d(medium.k, x, xs)
                * (c64::new(0.0, 1.0) * medium.omega * medium.density * q)
        })
        .collect();
    let mut errors = Vec::with_capacity(n_max + 1);
    let mut rhs = vec![c64::new(0.0, 0.0); n];
    for order in 0..=n_max {
        let cn = if order == 0 { 2.0 } else { 1.0 } * std::f64::consts::PI;
        rhs.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
        let s = c64::new(0.0, 1.0) * medium.omega * medium.density * q / cn;
        for &(d, w) in &weights {
            rhs[d] += s * w;
        }
        model.solve_many(medium.k, order, &mut rhs, 1, &mut solver)?;
        let mut e: f64 = 0.0;
        for (i, r) in receivers.iter().enumerate() {
            sums[i] += model.evaluate(&rhs, medium.k, [r[0], r[2]])? * (order as f64 * r[1]).cos();
            e = e.max((sums[i] - exact[i]).norm() / exact[i].norm());
        }
        errors.push(e);
    }
    Ok((errors, n))
}
