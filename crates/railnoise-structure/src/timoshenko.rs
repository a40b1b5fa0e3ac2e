//! Timoshenko beam theory: exact natural frequencies, for verification.
//!
//! Deflection `w(x)` and cross-section rotation `ψ(x)` obey
//! `ρA ẅ = κGA (w'' − ψ')` and `ρI ψ̈ = EI ψ'' + κGA (w' − ψ)`.
//! For `e^{λx}` solutions at angular frequency ω the wavenumbers satisfy
//! `κGA·EI s² + ω²(κGA·ρI + ρA·EI) s + ρAω²(ρIω² − κGA) = 0`, `s = λ²`.
//! Below the cut-off `ω_c = √(κGA/ρI)` one root is positive (`s = α²`,
//! hyperbolic) and one negative (`s = −β²`, trigonometric); above it both are
//! trigonometric and the second ("shear") spectrum appears.
//!
//! With the four basis solutions written about the beam's midpoint (so the
//! hyperbolic functions grow as `e^{αL/2}`, not `e^{αL}`) the boundary
//! conditions — free: `EIψ' = 0`, `κGA(w' − ψ) = 0`; clamped: `w = 0`,
//! `ψ = 0`; pinned: `w = 0`, `ψ' = 0` — give a 4×4 frequency determinant.
//! Its columns are scaled to unit maximum (a positive, continuous factor, so
//! the sign and the roots are unchanged); the roots are bracketed by a fine
//! scan (step a small fraction of the Euler–Bernoulli fundamental) and
//! refined by bisection to machine precision. The pinned–pinned case also has
//! the closed form used to check the scan:
//! `(ρ²I/κG) ω⁴ − [ρA + ρI k²(1 + E/κG)] ω² + EI k⁴ = 0`, `k = nπ/L`.

use std::f64::consts::PI;

use crate::error::{check_positive, check_range};
use crate::StructureError;

/// End conditions of a single-span beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum BeamSupport {
    /// Both ends free.
    FreeFree,
    /// Clamped at x = 0, free at x = L.
    Cantilever,
    /// Simply supported (pinned) at both ends.
    PinnedPinned,
    /// Clamped at both ends.
    ClampedClamped,
}

impl BeamSupport {
    /// Parse "free", "cantilever", "pinned" or "clamped".
    pub fn parse(s: &str) -> Result<Self, StructureError> {
        match s {
            "free" | "free-free" => Ok(Self::FreeFree),
            "cantilever" => Ok(Self::Cantilever),
            "pinned" | "pinned-pinned" => Ok(Self::PinnedPinned),
            "clamped" | "clamped-clamped" => Ok(Self::ClampedClamped),
            _ => Err(StructureError::MissingName {
                what: "beam support".into(),
                name: s.into(),
                available: "free, cantilever, pinned, clamped".into(),
            }),
        }
    }
}

/// A uniform Timoshenko beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimoshenkoBeam {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Cross-section area A, m².
    pub area: f64,
    /// Second moment of area I about the bending axis, m⁴.
    pub second_moment: f64,
    /// Shear coefficient κ.
    pub shear_coefficient: f64,
    /// Length L, m.
    pub length: f64,
}

#[derive(Clone, Copy)]
enum EndKind {
    Free,
    Clamped,
    Pinned,
}

impl TimoshenkoBeam {
    /// A beam from its properties; every one must be positive and finite.
    pub fn new(
        youngs_modulus: f64,
        shear_modulus: f64,
        density: f64,
        area: f64,
        second_moment: f64,
        shear_coefficient: f64,
        length: f64,
    ) -> Result<Self, StructureError> {
        check_positive("youngs_modulus", youngs_modulus)?;
        check_positive("shear_modulus", shear_modulus)?;
        check_positive("density", density)?;
        check_positive("area", area)?;
        check_positive("second_moment", second_moment)?;
        check_range("shear_coefficient", shear_coefficient, 1e-3, 1.0)?;
        check_positive("length", length)?;
        Ok(Self {
            youngs_modulus,
            shear_modulus,
            density,
            area,
            second_moment,
            shear_coefficient,
            length,
        })
    }

    /// A rectangular section `width × height` bending about the width axis,
    /// with Cowper's shear coefficient `κ = 10(1 + ν)/(12 + 11ν)`.
    pub fn rectangular(
        youngs_modulus: f64,
        poisson_ratio: f64,
        density: f64,
        width: f64,
        height: f64,
        length: f64,
    ) -> Result<Self, StructureError> {
        check_range("poisson_ratio", poisson_ratio, -0.99, 0.499)?;
        check_positive("width", width)?;
        check_positive("height", height)?;
        let g = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
        let kappa = 10.0 * (1.0 + poisson_ratio) / (12.0 + 11.0 * poisson_ratio);
        Self::new(
            youngs_modulus,
            g,
            density,
            width * height,
            width * height.powi(3) / 12.0,
            kappa,
            length,
        )
    }

    /// The cut-off angular frequency √(κGA/ρI), rad/s, where the second spectrum starts.
    pub fn cutoff_omega(&self) -> f64 {
        (self.shear_coefficient * self.shear_modulus * self.area
            / (self.density * self.second_moment))
            .sqrt()
    }

    /// Euler–Bernoulli pinned–pinned angular frequency of mode `n`, rad/s.
    pub fn euler_bernoulli_pinned(&self, n: usize) -> f64 {
        let k = n as f64 * PI / self.length;
        k * k * (self.youngs_modulus * self.second_moment / (self.density * self.area)).sqrt()
    }

    /// Closed-form pinned–pinned natural frequencies of mode `n` (1-based), Hz:
    /// the bending (lower) and the shear (upper) branch.
    pub fn pinned_pinned_hz(&self, n: usize) -> (f64, f64) {
        let (e, g, rho, a, i, kap) = self.props();
        let k = n as f64 * PI / self.length;
        let qa = rho * rho * i / (kap * g);
        let qb = -(rho * a + rho * i * k * k * (1.0 + e / (kap * g)));
        let qc = e * i * k.powi(4);
        let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
        // stable quadratic roots
        let q = -0.5 * (qb - disc); // qb < 0
        let (r1, r2) = (qc / q, q / qa);
        let (lo, hi) = if r1 < r2 { (r1, r2) } else { (r2, r1) };
        (lo.sqrt() / (2.0 * PI), hi.sqrt() / (2.0 * PI))
    }

    fn props(&self) -> (f64, f64, f64, f64, f64, f64) {
        (
            self.youngs_modulus,
            self.shear_modulus,
            self.density,
            self.area,
            self.second_moment,
            self.shear_coefficient,
        )
    }

    /// The lowest `count` natural frequencies, Hz, for `support`, from the
    /// exact frequency determinant. Rigid-body modes (free–free) are not
    /// listed. Above the cut-off frequency the shear-spectrum roots are
    /// included in order.
    pub fn natural_frequencies_hz(
        &self,
        support: BeamSupport,
        count: usize,
    ) -> Result<Vec<f64>, StructureError> {
        if count == 0 || count > 200 {
            return Err(StructureError::OutOfRange {
                field: "count".into(),
                value: count as f64,
                allowed: "[1, 200]".into(),
            });
        }
        let (left, right) = match support {
            BeamSupport::FreeFree => (EndKind::Free, EndKind::Free),
            BeamSupport::Cantilever => (EndKind::Clamped, EndKind::Free),
            BeamSupport::PinnedPinned => (EndKind::Pinned, EndKind::Pinned),
            BeamSupport::ClampedClamped => (EndKind::Clamped, EndKind::Clamped),
        };
        // the cantilever fundamental is ~0.36 of the pinned one; step well below it
        let w1 = self.euler_bernoulli_pinned(1);
        let step = 0.3 * w1 / 400.0;
        let w_cut = self.cutoff_omega();
        let mut roots = Vec::new();
        let mut w0 = 0.02 * w1;
        let mut d0 = self.determinant(left, right, w0);
        let max_w = 4.0 * self.euler_bernoulli_pinned(count + 2) + 4.0 * w_cut;
        let mut steps = 0usize;
        while roots.len() < count {
            // refine the step near the cut-off, where the basis changes character
            let h = if (w0 - w_cut).abs() < 10.0 * step {
                step / 10.0
            } else {
                step
            };
            let w1s = w0 + h;
            let d1 = self.determinant(left, right, w1s);
            if d0 == 0.0 {
                roots.push(w0);
            } else if d0.signum() != d1.signum() && d1 != 0.0 {
                let (mut a, mut b, mut fa) = (w0, w1s, d0);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if m <= a || m >= b {
                        break;
                    }
                    let fm = self.determinant(left, right, m);
                    if fm == 0.0 {
                        a = m;
                        b = m;
                        break;
                    }
                    if fm.signum() == fa.signum() {
                        a = m;
                        fa = fm;
                    } else {
                        b = m;
                    }
                }
                // a sign change across the cut-off itself is not a root
                let r = 0.5 * (a + b);
                if (r - w_cut).abs() > 1e-9 * w_cut {
                    roots.push(r);
                }
            }
            w0 = w1s;
            d0 = d1;
            steps += 1;
            if w0 > max_w || steps > 50_000_000 {
                return Err(StructureError::NotConverged {
                    what: "Timoshenko frequency scan".into(),
                    iterations: steps,
                    detail: format!(
                        "found {} of {count} roots below {:.1} Hz",
                        roots.len(),
                        w0 / (2.0 * PI)
                    ),
                });
            }
        }
        Ok(roots.iter().map(|w| w / (2.0 * PI)).collect())
    }

    /// Frequency determinant with columns scaled to unit maximum.
    fn determinant(&self, left: EndKind, right: EndKind, w: f64) -> f64 {
        let (e, g, rho, a, i, kap) = self.props();
        let (ka, ei) = (kap * g * a, e * i);
        let qa = ka * ei;
        let qb = w * w * (ka * rho * i + rho * a * ei);
        let qc = rho * a * w * w * (rho * i * w * w - ka);
        let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
        // roots of qa s² + qb s + qc, computed without cancellation (qb > 0)
        let q = -0.5 * (qb + disc);
        let s_big = q / qa; // most negative: trigonometric
        let s_other = if q != 0.0 { qc / q } else { 0.0 };
        let r = rho * w * w / (kap * g);
        let half = 0.5 * self.length;
        let beta = (-s_big).sqrt();
        // basis: [w, ψ, ψ', Q = w' − ψ] at ξ = x − L/2
        type Col = [f64; 4];
        let trig = |b: f64, xi: f64| -> (Col, Col) {
            let (s, c) = (b * xi).sin_cos();
            let f = (r - b * b) / b;
            (
                [c, f * s, (r - b * b) * c, -r / b * s],
                [s, -f * c, (r - b * b) * s, r / b * c],
            )
        };
        let hyp = |al: f64, xi: f64| -> (Col, Col) {
            let (s, c) = ((al * xi).sinh(), (al * xi).cosh());
            let f = (al * al + r) / al;
            (
                [c, f * s, (al * al + r) * c, -r / al * s],
                [s, f * c, (al * al + r) * s, -r / al * c],
            )
        };
        let basis = |xi: f64| -> [Col; 4] {
            let (c3, c4) = trig(beta, xi);
            let (c1, c2) = if s_other > 0.0 {
                hyp(s_other.sqrt(), xi)
            } else {
                trig((-s_other).sqrt().max(1e-300), xi)
            };
            [c1, c2, c3, c4]
        };
        let rows = |kind: EndKind| -> [usize; 2] {
            match kind {
                EndKind::Free => [2, 3],
                EndKind::Clamped => [0, 1],
                EndKind::Pinned => [0, 2],
            }
        };
        let b0 = basis(-half);
        let b1 = basis(half);
        let mut m = [[0.0; 4]; 4];
        for (j, (c0, c1)) in b0.iter().zip(b1.iter()).enumerate() {
            let [r0, r1] = rows(left);
            let [r2, r3] = rows(right);
            m[0][j] = c0[r0];
            m[1][j] = c0[r1];
            m[2][j] = c1[r2];
            m[3][j] = c1[r3];
        }
        // column and row scaling: positive, continuous factors that keep the sign
        for j in 0..4 {
            let s = (0..4).fold(0.0f64, |acc, i| acc.max(m[i][j].abs()));
            if s > 0.0 {
                (0..4).for_each(|i| m[i][j] /= s);
            }
        }
        for row in m.iter_mut() {
            let s = row.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            if s > 0.0 {
                row.iter_mut().for_each(|v| *v /= s);
            }
        }
        det4(m)
    }
}

/// Determinant of a 4×4 matrix by Gaussian elimination with partial pivoting.
fn det4(mut m: [[f64; 4]; 4]) -> f64 {
    let mut det = 1.0;
    for k in 0..4 {
        let p = (k..4)
            .max_by(|&a, &b| m[a][k].abs().total_cmp(&m[b][k].abs()))
            .unwrap_or(k);
        if m[p][k] == 0.0 {
            return 0.0;
        }
        if p != k {
            m.swap(p, k);
            det = -det;
        }
        det *= m[k][k];
        for r in k + 1..4 {
            let f = m[r][k] / m[k][k];
            for c in k..4 {
                m[r][c] -= f * m[k][c];
            }
        }
    }
    det
}
