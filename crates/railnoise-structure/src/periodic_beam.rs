//! Verification of the periodic cell: an Euler–Bernoulli beam on point
//! springs at spacing L, against its closed-form Floquet solution.
//!
//! The beam `EI w'''' − ω² m w = F δ(x − x₀) − Σ_n s w(nL) δ(x − nL)`, with
//! the complex `EI(1 + iη)` and the support's dynamic stiffness
//! `s = k + iωc`, supports at x = nL.
//!
//! * Free-beam Green's function (e^{+iωt}, outgoing):
//!   `G(x) = −(i e^{−ik|x|} + e^{−k|x|}) / (4EIk³)`, `k⁴ = ω²m/EI`, Im k < 0.
//! * Bloch loads `F e^{−iκnL}` at x₀ + nL: the lattice sums
//!   `Ĝ(x) = Σ_n e^{−iκnL} G(x − nL)` are geometric series in closed form
//!   (for x in [0, L): `Σ_n e^{−iκnL} e^{−q|x−nL|} = e^{−qx}/(1 − e^{(iκ−q)L})
//!   + e^{−q(L−x)} e^{−iκL}/(1 − e^{−(iκ+q)L})`, q = ik and q = k), and
//!   `w(x) = Ĝ(x − x₀) − s w(0) Ĝ(x)`, `w(0) = Ĝ(−x₀)/(1 + s Ĝ(0))`.
//! * Dispersion (Mead): the transfer matrix of one period in the state
//!   `(w, w', w'', w''')`, `T = J E(L)` (free span `E(L) = Φ(L)Φ(0)⁻¹`,
//!   support jump `[w'''] = −s w/EI`), has the palindromic characteristic
//!   polynomial `λ⁴ − aλ³ + bλ² − aλ + 1` (a = tr T, b = (a² − tr T²)/2), so
//!   `c = λ + 1/λ = 2 cos κL` solves `c² − ac + b − 2 = 0`.
//!
//! The cell FE: Hermite cubic beam elements (consistent mass), support at
//! the middle node, one cell [−L/2, L/2] as a [`PeriodicCell`].

use std::f64::consts::PI;

use faer::Mat;
use railnoise_core::c64;
use serde::Serialize;

use crate::harmonic::StructuralMatrices;
use crate::linalg::from_triplets;
use crate::model::Reduction;
use crate::periodic::PeriodicCell;
use crate::StructureError;

/// A uniform Euler–Bernoulli beam on point springs at spacing `span`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeriodicBeam {
    /// Bending stiffness EI, N·m².
    pub bending_stiffness: f64,
    /// Mass per length m, kg/m.
    pub mass_per_length: f64,
    /// Hysteretic loss factor η of the beam.
    pub loss_factor: f64,
    /// Support stiffness k, N/m.
    pub support_stiffness: f64,
    /// Support viscous damping c, N·s/m.
    pub support_damping: f64,
    /// Support spacing L, m.
    pub span: f64,
}

impl Default for PeriodicBeam {
    /// The seed's rail and pads: CHN60 (E 2.1e11 Pa, I 3.217e-5 m⁴,
    /// 60.64 kg/m, η 0.02) on 6e7 N/m, 1e4 N·s/m every 0.65 m.
    fn default() -> Self {
        Self {
            bending_stiffness: 2.1e11 * 3.217e-5,
            mass_per_length: 60.64,
            loss_factor: 0.02,
            support_stiffness: 6e7,
            support_damping: 1e4,
            span: 0.65,
        }
    }
}

impl PeriodicBeam {
    fn ei(&self) -> c64 {
        c64::new(1.0, self.loss_factor) * self.bending_stiffness
    }

    fn support(&self, omega: f64) -> c64 {
        c64::new(self.support_stiffness, omega * self.support_damping)
    }

    /// Free-beam wavenumber k (Re k > 0, Im k ≤ 0), rad/m.
    fn wavenumber(&self, omega: f64) -> c64 {
        let k4 = c64::new(omega * omega * self.mass_per_length, 0.0) / self.ei();
        let k = k4.powf(0.25);
        // principal root: arg in (−π/4, 0] for Im EI > 0
        c64::new(k.re.abs(), -k.im.abs())
    }

    /// The cell FE: `elements` (even, ≥ 2) Hermite elements over
    /// [−L/2, L/2], the support at the middle node. DOFs (w, θ) per node.
    pub fn cell(&self, elements: usize) -> Result<PeriodicCell, StructureError> {
        if elements < 2 || !elements.is_multiple_of(2) || elements > 100_000 {
            return Err(StructureError::OutOfRange {
                field: "periodic beam elements per span".into(),
                value: elements as f64,
                allowed: "even, [2, 100000]".into(),
            });
        }
        crate::error::check_positive("bending_stiffness", self.bending_stiffness)?;
        crate::error::check_positive("mass_per_length", self.mass_per_length)?;
        crate::error::check_non_negative("loss_factor", self.loss_factor)?;
        crate::error::check_non_negative("support_stiffness", self.support_stiffness)?;
        crate::error::check_non_negative("support_damping", self.support_damping)?;
        crate::error::check_positive("span", self.span)?;
        let n = 2 * (elements + 1);
        let h = self.span / elements as f64;
        let (ei, m) = (self.bending_stiffness, self.mass_per_length);
        let ke = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        let me = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        let (mut k, mut kh, mut mm) = (Vec::new(), Vec::new(), Vec::new());
        for e in 0..elements {
            for a in 0..4 {
                for b in 0..4 {
                    let (r, c) = (2 * e + a, 2 * e + b);
                    let kv = ei / h.powi(3) * ke[a][b];
                    k.push((r, c, kv));
                    kh.push((r, c, self.loss_factor * kv));
                    mm.push((r, c, m * h / 420.0 * me[a][b]));
                }
            }
        }
        let mid = elements; // w DOF of the middle node
        k.push((mid, mid, self.support_stiffness));
        let c = vec![(mid, mid, self.support_damping)];
        let matrices = StructuralMatrices {
            stiffness: from_triplets(n, &k)?,
            hysteretic: from_triplets(n, &kh)?,
            damping: from_triplets(n, &c)?,
            mass: from_triplets(n, &mm)?,
        };
        PeriodicCell::new(
            matrices,
            Reduction::identity(n),
            self.span,
            vec![0, 1],
            vec![n - 2, n - 1],
        )
    }

    /// `Σ_n e^{−iκnL} e^{−q|x − nL|}`.
    fn lattice(&self, q: c64, kappa: f64, x: f64) -> c64 {
        let l = self.span;
        let j = (x / l).floor();
        let xr = x - j * l;
        let ik = c64::new(0.0, kappa);
        let a = (-q * xr).exp() / (1.0 - ((ik - q) * l).exp());
        let b = (-q * (l - xr)).exp() * (-ik * l).exp() / (1.0 - (-(ik + q) * l).exp());
        (-ik * (j * l)).exp() * (a + b)
    }

    /// `Ĝ(x) = Σ_n e^{−iκnL} G(x − nL)`.
    fn lattice_green(&self, omega: f64, kappa: f64, x: f64) -> c64 {
        let k = self.wavenumber(omega);
        let i = c64::new(0.0, 1.0);
        -(i * self.lattice(i * k, kappa, x) + self.lattice(k, kappa, x))
            / (4.0 * self.ei() * k * k * k)
    }

    /// Closed-form Bloch response w(x), m/N, to unit loads `e^{−iκnL}` at x₀ + nL.
    pub fn bloch_response(&self, frequency_hz: f64, kappa: f64, x0: f64, x: f64) -> c64 {
        let omega = 2.0 * PI * frequency_hz;
        let s = self.support(omega);
        let g0 = self.lattice_green(omega, kappa, 0.0);
        let w0 = self.lattice_green(omega, kappa, -x0) / (1.0 + s * g0);
        self.lattice_green(omega, kappa, x - x0) - s * w0 * self.lattice_green(omega, kappa, x)
    }

    /// The two values of `cos κL` of the beam's wave pairs (Mead's transfer matrix).
    pub fn cos_kappa_l(&self, frequency_hz: f64) -> [c64; 2] {
        let omega = 2.0 * PI * frequency_hz;
        let k = self.wavenumber(omega);
        let l = self.span;
        let phi = |x: f64| {
            let (kx, one) = (k * x, c64::new(1.0, 0.0));
            let (c, s, ch, sh) = (kx.cos(), kx.sin(), kx.cosh(), kx.sinh());
            let rows = [
                [c, s, ch, sh],
                [-k * s, k * c, k * sh, k * ch],
                [-k * k * c, -k * k * s, k * k * ch, k * k * sh],
                [
                    k * k * k * s,
                    -k * k * k * c,
                    k * k * k * sh,
                    k * k * k * ch,
                ],
            ];
            let _ = one;
            Mat::<c64>::from_fn(4, 4, |i, j| rows[i][j])
        };
        let p0 = phi(0.0);
        let inv = {
            use faer::linalg::solvers::Solve;
            p0.partial_piv_lu().solve(Mat::<c64>::identity(4, 4))
        };
        let e = phi(l) * inv;
        let s = self.support(omega) / self.ei();
        let mut j = Mat::<c64>::identity(4, 4);
        j[(3, 0)] = -s;
        let t = j * e;
        let t2 = &t * &t;
        let tr = |m: &Mat<c64>| (0..4).map(|i| m[(i, i)]).sum::<c64>();
        let a = tr(&t);
        let b = 0.5 * (a * a - tr(&t2));
        let disc = (a * a - 4.0 * (b - 2.0)).sqrt();
        [0.25 * (a + disc), 0.25 * (a - disc)]
    }
}

/// The periodic-beam verification: cell FE against the closed forms.
#[derive(Debug, Clone, Serialize)]
pub struct PeriodicBeamReport {
    /// The largest of the errors below.
    pub max_rel_error: f64,
    /// Bloch response at real κ, nodal w over the cell, FE vs closed form
    /// (max |Δw| / max |w| per case, largest case).
    pub response_rel_error: f64,
    /// `cos κL` of both wave pairs, FE (eigenvalues of the propagator) vs
    /// the transfer matrix, |Δ| / max(1, |cos κL|).
    pub dispersion_rel_error: f64,
    /// Infinite-beam point receptance, FE (semi-infinite condensation) vs
    /// the closed-form Bloch response integrated over κ (2¹⁴ trapezoid points).
    pub infinite_rel_error: f64,
    /// Elements per span.
    pub elements: usize,
    /// Frequencies checked, Hz.
    pub frequencies_hz: Vec<f64>,
    /// The beam.
    pub beam: PeriodicBeam,
}

/// Check the cell FE of `beam` with `elements` per span at `frequencies_hz`:
/// Bloch responses for loads above a support and at mid-span at five κ per
/// frequency, the dispersion and the infinite-beam point receptance.
pub fn verify_periodic_beam(
    beam: &PeriodicBeam,
    elements: usize,
    frequencies_hz: &[f64],
) -> Result<PeriodicBeamReport, StructureError> {
    let cell = beam.cell(elements)?;
    let l = beam.span;
    let n = cell.n_dofs();
    let h = l / elements as f64;
    let mid = elements; // w of the support node
    let unit = |d: usize| {
        let mut f = vec![c64::new(0.0, 0.0); n];
        f[d] = c64::new(1.0, 0.0);
        f
    };
    // loads: above the support (x = 0) and at mid-span (x = −L/2)
    let loads = [(mid, 0.0), (0, -0.5 * l)];
    let load_vecs: Vec<Vec<c64>> = loads.iter().map(|&(d, _)| unit(d)).collect();
    let (mut resp, mut disp, mut inf) = (0.0f64, 0.0f64, 0.0f64);
    for &f in frequencies_hz {
        let c = cell.condense(f, &load_vecs)?;
        for (li, &(dof, x0)) in loads.iter().enumerate() {
            for kl in [-0.9, -0.35, 0.0, 0.5, 1.0] {
                let kappa = kl * PI / l;
                let u = cell.bloch_response(&c, li, kappa)?;
                let mut num = 0.0f64;
                let mut den = 0.0f64;
                for node in 0..=elements {
                    let x = -0.5 * l + node as f64 * h;
                    let w = beam.bloch_response(f, kappa, x0, x);
                    num = num.max((u[2 * node] - w).norm());
                    den = den.max(w.norm());
                }
                resp = resp.max(num / den);
            }
            // infinite beam: FE exact vs the closed form integrated over κ
            let field = cell.infinite(&c, li)?;
            let a_fe = cell.span_response(&c, &field, li, 0)?[dof];
            let np = 1 << 14;
            let a_cf = (0..np)
                .map(|j| {
                    let kappa = (-PI + 2.0 * PI * j as f64 / np as f64) / l;
                    beam.bloch_response(f, kappa, x0, x0)
                })
                .sum::<c64>()
                / np as f64;
            inf = inf.max((a_fe - a_cf).norm() / a_cf.norm());
        }
        let exact = beam.cos_kappa_l(f);
        for w in c.bloch_waves()? {
            let cfe = 0.5 * (w.lambda + w.lambda.inv());
            let e = exact
                .iter()
                .map(|x| (cfe - x).norm() / x.norm().max(1.0))
                .fold(f64::INFINITY, f64::min);
            disp = disp.max(e);
        }
    }
    Ok(PeriodicBeamReport {
        max_rel_error: resp.max(disp).max(inf),
        response_rel_error: resp,
        dispersion_rel_error: disp,
        infinite_rel_error: inf,
        elements,
        frequencies_hz: frequencies_hz.to_vec(),
        beam: *beam,
    })
}
