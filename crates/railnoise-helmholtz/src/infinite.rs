//! Astley–Leis conjugated infinite elements (mapped wave envelope elements).
//!
//! An infinite element sits on one face of the FE mesh's outer envelope (the
//! *base face*) and extends along rays to infinity:
//!
//! * **spherical envelope**: rays from a pole `c`; a base point `x_b` at
//!   distance `d = |x_b − c|` maps to `x(ξ, ρ) = c + (x_b(ξ) − c)/ρ`, ρ ∈ (0, 1];
//! * **cylindrical envelope**: rays perpendicular to an axis; `P(x_b)` is the
//!   foot of the perpendicular from `x_b` to the axis and
//!   `x(ξ, ρ) = P(x_b) + (x_b − P(x_b))/ρ`.
//!
//! So ρ = d/r is the inverse radial coordinate and μ = r − d = d(1/ρ − 1) the
//! distance travelled from the base along the ray. The trial functions are
//!
//! `P_{aj} = N_a(ξ) ψ_j(ρ) e^{−ikμ}`, `ψ_j = ρ^γ g_j(ρ)`, j = 0..N−1,
//!
//! with γ = 1 on a spherical envelope (3-D waves, p ~ e^{−ikr}/r Σ r^{−j}) and
//! γ = 1/2 on a cylindrical one (2-D waves, p ~ e^{−iks}/√s Σ s^{−j}, the
//! Hankel asymptotic series). The radial polynomials are built on Legendre
//! polynomials in t = 2ρ − 1 so that high orders stay usable: g_0 = 1 (equal to
//! 1 on the base, so the first radial DOF *is* the FE nodal value and the
//! field is continuous) and g_j = L_j(t) − L_{j−1}(t) for j ≥ 1, which vanish
//! on the base (ρ = 1) and are "bubbles" in the radial direction.
//!
//! The test functions are the *conjugated* ones of Astley, Macaulay & Coyette
//! (1994):
//!
//! `W_{ai} = D(ρ) N_a(ξ) ψ_i(ρ) e^{+ikμ}`, D = ρ²,
//!
//! so the phase factors cancel in every product and the element integrals of
//! the weak form ∫(∇W·∇P − k² W P) dV are finite without any limit at
//! infinity. Writing W = w e^{+ikμ}, P = q e^{−ikμ}:
//!
//! `∇W·∇P − k²WP = ∇w·∇q + ik (w ∇q·∇μ − q ∇w·∇μ) + k² w q (|∇μ|² − 1)`,
//!
//! which gives three frequency-independent element matrices
//!
//! * K = ∫ ∇w·∇q dV,
//! * C = ∫ (w ∇q·∇μ − q ∇w·∇μ) dV,
//! * M = −∫ w q (|∇μ|² − 1) dV,
//!
//! and the element's contribution K + ikC − k²M to the global system. (On an
//! exact sphere or cylinder |∇μ| = 1 and M vanishes; on the faceted or
//! curved-quadratic envelope it does not quite.) The surface integral at
//! infinity vanishes because W = O(r^{−3}) on a spherical envelope
//! (see Astley 2000, "Infinite elements for wave problems: a review of current
//! formulations and an assessment of accuracy", IJNME 49, and Astley 1998,
//! "Mapped spheroidal wave-envelope elements for unbounded wave problems",
//! IJNME 41). The test and trial spaces differ, so the system is unsymmetric.
//!
//! All integrals are computed on the reference element with the face
//! quadrature in ξ and Gauss–Legendre in ρ ∈ (0, 1); for an exact envelope the
//! ρ-integrands are polynomials, integrated exactly with N + 4 points.

use std::collections::HashMap;
use std::sync::Arc;

use railnoise_core::c64;
use serde::{Deserialize, Serialize};

use crate::error::HelmholtzError;

/// Highest radial order implemented (the seed uses 10).
pub const MAX_RADIAL_ORDER: usize = 10;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// The envelope the infinite elements sit on: how rays run to infinity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Envelope {
    /// Rays from the pole `centre`; amplitudes decay as 1/r.
    Spherical {
        /// Pole of the rays (centre of the spherical envelope), m.
        centre: [f64; 3],
    },
    /// Rays perpendicular to the axis through `point` along `direction`;
    /// amplitudes decay as 1/√s (s: distance from the axis). The seed's
    /// quarter cylinder has its axis on the track centre line (along x).
    Cylindrical {
        /// A point on the axis, m.
        point: [f64; 3],
        /// Axis direction (normalised on use).
        direction: [f64; 3],
    },
}

impl Envelope {
    /// The seed's cylindrical envelope: axis along x through (0, y, z).
    pub fn cylinder_along_x(y: f64, z: f64) -> Envelope {
        Envelope::Cylindrical {
            point: [0.0, y, z],
            direction: [1.0, 0.0, 0.0],
        }
    }

    /// Exponent γ of the amplitude factor ρ^γ.
    pub fn decay_exponent(&self) -> f64 {
        match self {
            Envelope::Spherical { .. } => 1.0,
            Envelope::Cylindrical { .. } => 0.5,
        }
    }

    fn unit_axis(direction: [f64; 3]) -> [f64; 3] {
        let n = norm(direction);
        [direction[0] / n, direction[1] / n, direction[2] / n]
    }

    /// Foot P(x) of the ray through `x` (the pole, or the nearest axis point).
    pub fn foot(&self, x: [f64; 3]) -> [f64; 3] {
        match *self {
            Envelope::Spherical { centre } => centre,
            Envelope::Cylindrical { point, direction } => {
                let e = Self::unit_axis(direction);
                let s = dot(sub(x, point), e);
                [
                    point[0] + s * e[0],
                    point[1] + s * e[1],
                    point[2] + s * e[2],
                ]
            }
        }
    }

    /// Derivative of [`Envelope::foot`] along the tangent `t`.
    fn foot_tangent(&self, t: [f64; 3]) -> [f64; 3] {
        match *self {
            Envelope::Spherical { .. } => [0.0; 3],
            Envelope::Cylindrical { direction, .. } => {
                let e = Self::unit_axis(direction);
                let s = dot(t, e);
                [s * e[0], s * e[1], s * e[2]]
            }
        }
    }

    /// Distance of `x` from the pole or axis (r or s).
    pub fn radius(&self, x: [f64; 3]) -> f64 {
        norm(sub(x, self.foot(x)))
    }
}

/// The radial functions ψ_j(ρ) = ρ^γ g_j(ρ) of an infinite element of order N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialBasis {
    order: usize,
    gamma: f64,
}

impl RadialBasis {
    /// Basis of radial order `order` (1..=10) with amplitude exponent `gamma`.
    pub fn new(order: usize, gamma: f64) -> Result<Self, HelmholtzError> {
        if order == 0 || order > MAX_RADIAL_ORDER {
            return Err(HelmholtzError::InfiniteElementOrder {
                order,
                max: MAX_RADIAL_ORDER,
            });
        }
        Ok(RadialBasis { order, gamma })
    }

    /// Radial order N (number of radial functions).
    pub fn order(&self) -> usize {
        self.order
    }

    /// ψ_j(ρ) and dψ_j/dρ for j = 0..N−1 into `psi`, `dpsi`.
    pub fn eval(&self, rho: f64, psi: &mut [f64], dpsi: &mut [f64]) {
        let n = self.order;
        let t = 2.0 * rho - 1.0;
        // Legendre L_m(t) and L_m'(t), m = 0..n−1
        let mut l = [0.0; MAX_RADIAL_ORDER + 1];
        let mut dl = [0.0; MAX_RADIAL_ORDER + 1];
        l[0] = 1.0;
        if n > 1 {
            l[1] = t;
            dl[1] = 1.0;
        }
        for m in 1..n.saturating_sub(1) {
            let mf = m as f64;
            l[m + 1] = ((2.0 * mf + 1.0) * t * l[m] - mf * l[m - 1]) / (mf + 1.0);
            dl[m + 1] = dl[m - 1] + (2.0 * mf + 1.0) * l[m];
        }
        let rg = rho.powf(self.gamma);
        let drg = self.gamma * rho.powf(self.gamma - 1.0);
        for j in 0..n {
            let (g, dg) = if j == 0 {
                (1.0, 0.0)
            } else {
                (l[j] - l[j - 1], 2.0 * (dl[j] - dl[j - 1]))
            };
            psi[j] = rg * g;
            dpsi[j] = drg * g + rg * dg;
        }
    }
}

/// Interpolation on the base faces (a surface element type of the FE mesh):
/// shape functions of the reference face and a quadrature rule on it.
pub trait FaceInterpolation: Send + Sync {
    /// Number of nodes of the face.
    fn n_nodes(&self) -> usize;
    /// Values `n[a]` and reference gradients `dn[a] = (∂N_a/∂ξ₁, ∂N_a/∂ξ₂)` at `xi`.
    fn eval(&self, xi: [f64; 2], n: &mut [f64], dn: &mut [[f64; 2]]);
    /// Quadrature points and weights on the reference face.
    fn quadrature(&self) -> Vec<([f64; 2], f64)>;
    /// Is `xi` inside the reference face (within `tol`)?
    fn contains(&self, xi: [f64; 2], tol: f64) -> bool;
    /// Centroid of the reference face.
    fn centre(&self) -> [f64; 2];
}

/// Largest number of nodes on a base face (a 9-node quadrilateral).
pub const MAX_FACE_NODES: usize = 9;

/// The three frequency-independent matrices of one infinite element, each
/// `n × n` row-major with local index `l = j·n_face + a` (radial function j,
/// face node a); rows are test functions, columns trial functions.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementMatrices {
    /// Local size n = n_face_nodes · N.
    pub n: usize,
    /// Stiffness-like K.
    pub k: Vec<f64>,
    /// Convective C (multiplies ik).
    pub c: Vec<f64>,
    /// Mass-like M (multiplies −k²).
    pub m: Vec<f64>,
}

/// A set of infinite elements on the faces of one envelope, with their
/// degrees of freedom: the first radial function of each base node uses the
/// FE DOF of that node; the other N − 1 are new DOFs numbered after
/// `first_extra_dof`.
pub struct InfiniteElements {
    envelope: Envelope,
    basis: RadialBasis,
    interp: Arc<dyn FaceInterpolation>,
    faces: Vec<usize>,
    coords: Vec<[f64; 3]>,
    base_dof: Vec<usize>,
    node_slot: HashMap<usize, usize>,
    first_extra_dof: usize,
    radial_rule: (Vec<f64>, Vec<f64>),
}

impl InfiniteElements {
    /// Infinite elements of radial order `order` on `faces` (flat connectivity
    /// into `nodes`, `interp.n_nodes()` per face). `node_dof[n]` is the global
    /// FE DOF of mesh node `n`; extra DOFs are numbered from `first_extra_dof`.
    pub fn new(
        envelope: Envelope,
        order: usize,
        interp: Arc<dyn FaceInterpolation>,
        faces: &[usize],
        nodes: &[[f64; 3]],
        node_dof: &[usize],
        first_extra_dof: usize,
    ) -> Result<Self, HelmholtzError> {
        let basis = RadialBasis::new(order, envelope.decay_exponent())?;
        let nf = interp.n_nodes();
        if nf == 0 || nf > MAX_FACE_NODES || !faces.len().is_multiple_of(nf) {
            return Err(HelmholtzError::OutOfRange {
                field: "infinite-element face connectivity length".into(),
                value: faces.len() as f64,
                allowed: format!("a multiple of {nf} (nodes per face, at most {MAX_FACE_NODES})"),
            });
        }
        if let Envelope::Cylindrical { direction, .. } = envelope {
            crate::error::check_positive("cylindrical envelope axis length", norm(direction))?;
        }
        let mut node_slot = HashMap::new();
        let mut coords = Vec::with_capacity(faces.len());
        let mut base_dof = Vec::with_capacity(faces.len());
        for (f, face) in faces.chunks_exact(nf).enumerate() {
            for &n in face {
                let (x, dof) = match (nodes.get(n), node_dof.get(n)) {
                    (Some(x), Some(&d)) => (*x, d),
                    _ => {
                        return Err(HelmholtzError::OutOfRange {
                            field: format!("infinite-element face {f} node index"),
                            value: n as f64,
                            allowed: format!("[0, {})", nodes.len().min(node_dof.len())),
                        })
                    }
                };
                let dist = envelope.radius(x);
                if dist.is_nan() || dist <= 1e-12 {
                    return Err(HelmholtzError::EnvelopeGeometry {
                        face: f,
                        distance: dist,
                    });
                }
                let next = node_slot.len();
                node_slot.entry(n).or_insert(next);
                coords.push(x);
                base_dof.push(dof);
            }
        }
        let radial_rule = gauss_legendre_unit(order + 4);
        Ok(InfiniteElements {
            envelope,
            basis,
            interp,
            faces: faces.to_vec(),
            coords,
            base_dof,
            node_slot,
            first_extra_dof,
            radial_rule,
        })
    }

    /// The envelope.
    pub fn envelope(&self) -> Envelope {
        self.envelope
    }

    /// Radial order N.
    pub fn order(&self) -> usize {
        self.basis.order
    }

    /// Number of infinite elements.
    pub fn len(&self) -> usize {
        self.faces.len() / self.interp.n_nodes()
    }

    /// True if there are no elements.
    pub fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// Number of new DOFs: (N − 1) per distinct base node.
    pub fn n_extra_dofs(&self) -> usize {
        self.node_slot.len() * (self.basis.order - 1)
    }

    /// Global DOFs of element `e`, in local order l = j·n_face + a.
    pub fn element_dofs(&self, e: usize, out: &mut Vec<usize>) {
        let nf = self.interp.n_nodes();
        out.clear();
        for j in 0..self.basis.order {
            for a in 0..nf {
                let i = e * nf + a;
                if j == 0 {
                    out.push(self.base_dof[i]);
                } else {
                    let slot = self.node_slot[&self.faces[i]];
                    out.push(self.first_extra_dof + slot * (self.basis.order - 1) + j - 1);
                }
            }
        }
    }

    /// The K, C, M matrices of element `e`.
    pub fn element_matrices(&self, e: usize) -> Result<ElementMatrices, HelmholtzError> {
        let nf = self.interp.n_nodes();
        let nr = self.basis.order;
        let n = nf * nr;
        let mut out = ElementMatrices {
            n,
            k: vec![0.0; n * n],
            c: vec![0.0; n * n],
            m: vec![0.0; n * n],
        };
        let x = &self.coords[e * nf..(e + 1) * nf];
        let mut sh = [0.0; MAX_FACE_NODES];
        let mut dsh = [[0.0; 2]; MAX_FACE_NODES];
        let mut psi = [0.0; MAX_RADIAL_ORDER];
        let mut dpsi = [0.0; MAX_RADIAL_ORDER];
        let mut phi = [0.0; MAX_RADIAL_ORDER];
        let mut dphi = [0.0; MAX_RADIAL_ORDER];
        // per-point gradients of the test and trial functions and ∇μ
        let mut gq = vec![[0.0; 3]; n];
        let mut gw = vec![[0.0; 3]; n];
        let mut vq = vec![0.0; n];
        let mut vw = vec![0.0; n];
        let (rp, rw) = &self.radial_rule;
        for (xi, wxi) in self.interp.quadrature() {
            self.interp.eval(xi, &mut sh, &mut dsh);
            let g = self.base_geometry(x, &sh[..nf], &dsh[..nf], e)?;
            for (&rho, &wr) in rp.iter().zip(rw) {
                let sigma = 1.0 / rho;
                let jac = g.jacobian(sigma);
                let (det, jinv_t) = invert_transpose(&jac);
                if det == 0.0 || !det.is_finite() {
                    return Err(HelmholtzError::InvertedElement {
                        kind: "infinite element",
                        index: e,
                        det,
                    });
                }
                let dv = det.abs() * wxi * wr;
                let dmu = [
                    g.dd[0] * (sigma - 1.0),
                    g.dd[1] * (sigma - 1.0),
                    -g.d * sigma * sigma,
                ];
                let gmu = apply(&jinv_t, dmu);
                let mu2m1 = dot(gmu, gmu) - 1.0;
                self.basis.eval(rho, &mut psi, &mut dpsi);
                for j in 0..nr {
                    phi[j] = rho * rho * psi[j];
                    dphi[j] = 2.0 * rho * psi[j] + rho * rho * dpsi[j];
                }
                for j in 0..nr {
                    for a in 0..nf {
                        let l = j * nf + a;
                        vq[l] = sh[a] * psi[j];
                        gq[l] = apply(
                            &jinv_t,
                            [dsh[a][0] * psi[j], dsh[a][1] * psi[j], sh[a] * dpsi[j]],
                        );
                        vw[l] = sh[a] * phi[j];
                        gw[l] = apply(
                            &jinv_t,
                            [dsh[a][0] * phi[j], dsh[a][1] * phi[j], sh[a] * dphi[j]],
                        );
                    }
                }
                let gqmu: Vec<f64> = gq.iter().map(|v| dot(*v, gmu)).collect();
                for r in 0..n {
                    let gwmu = dot(gw[r], gmu);
                    let row = r * n;
                    for col in 0..n {
                        out.k[row + col] += dot(gw[r], gq[col]) * dv;
                        out.c[row + col] += (vw[r] * gqmu[col] - vq[col] * gwmu) * dv;
                        out.m[row + col] -= vw[r] * vq[col] * mu2m1 * dv;
                    }
                }
            }
        }
        Ok(out)
    }

    fn base_geometry(
        &self,
        x: &[[f64; 3]],
        sh: &[f64],
        dsh: &[[f64; 2]],
        e: usize,
    ) -> Result<BaseGeometry, HelmholtzError> {
        let mut xb = [0.0; 3];
        let mut t = [[0.0; 3]; 2];
        for (a, xa) in x.iter().enumerate() {
            for c in 0..3 {
                xb[c] += sh[a] * xa[c];
                t[0][c] += dsh[a][0] * xa[c];
                t[1][c] += dsh[a][1] * xa[c];
            }
        }
        let p = self.envelope.foot(xb);
        let dp = [
            self.envelope.foot_tangent(t[0]),
            self.envelope.foot_tangent(t[1]),
        ];
        let dvec = sub(xb, p);
        let d = norm(dvec);
        if d.is_nan() || d <= 1e-12 {
            return Err(HelmholtzError::EnvelopeGeometry {
                face: e,
                distance: d,
            });
        }
        let dd_vec = [sub(t[0], dp[0]), sub(t[1], dp[1])];
        let dd = [dot(dvec, dd_vec[0]) / d, dot(dvec, dd_vec[1]) / d];
        Ok(BaseGeometry {
            p,
            dp,
            dvec,
            dd_vec,
            d,
            dd,
        })
    }

    /// Locate `x` in the infinite-element region: (element, ξ, ρ), if any.
    pub fn locate(&self, x: [f64; 3]) -> Option<(usize, [f64; 2], f64)> {
        let nf = self.interp.n_nodes();
        let r = self.envelope.radius(x);
        let mut sh = [0.0; MAX_FACE_NODES];
        let mut dsh = [[0.0; 2]; MAX_FACE_NODES];
        // Order candidate faces by how close the ray through their centre passes.
        let c0 = self.interp.centre();
        self.interp.eval(c0, &mut sh, &mut dsh);
        let mut cand: Vec<(f64, usize)> = (0..self.len())
            .filter_map(|e| {
                let xs = &self.coords[e * nf..(e + 1) * nf];
                let g = self.base_geometry(xs, &sh[..nf], &dsh[..nf], e).ok()?;
                if r < g.d * (1.0 - 1e-9) {
                    return None;
                }
                let y = g.map(r / g.d);
                Some((norm(sub(y, x)), e))
            })
            .collect();
        cand.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, e) in cand.iter().take(64) {
            if let Some((xi, rho)) = self.invert_map(e, x) {
                if self.interp.contains(xi, 1e-9) && rho > 0.0 && rho <= 1.0 + 1e-9 {
                    return Some((e, xi, rho.min(1.0)));
                }
            }
        }
        None
    }

    /// Newton inversion of x(ξ, σ) = P(ξ) + σ D(ξ) with σ = 1/ρ.
    fn invert_map(&self, e: usize, x: [f64; 3]) -> Option<([f64; 2], f64)> {
        let nf = self.interp.n_nodes();
        let xs = &self.coords[e * nf..(e + 1) * nf];
        let mut sh = [0.0; MAX_FACE_NODES];
        let mut dsh = [[0.0; 2]; MAX_FACE_NODES];
        let mut xi = self.interp.centre();
        let mut sigma = 1.0;
        for it in 0..30 {
            self.interp.eval(xi, &mut sh, &mut dsh);
            let g = self.base_geometry(xs, &sh[..nf], &dsh[..nf], e).ok()?;
            if it == 0 {
                sigma = self.envelope.radius(x) / g.d;
            }
            let y = g.map(sigma);
            let res = sub(x, y);
            let cols = [
                add(g.dp[0], scale(g.dd_vec[0], sigma)),
                add(g.dp[1], scale(g.dd_vec[1], sigma)),
                g.dvec,
            ];
            let jac = [
                [cols[0][0], cols[1][0], cols[2][0]],
                [cols[0][1], cols[1][1], cols[2][1]],
                [cols[0][2], cols[1][2], cols[2][2]],
            ];
            let (det, jinv_t) = invert_transpose(&jac);
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            // jinv = transpose(jinv_t)
            let delta = [
                jinv_t[0][0] * res[0] + jinv_t[1][0] * res[1] + jinv_t[2][0] * res[2],
                jinv_t[0][1] * res[0] + jinv_t[1][1] * res[1] + jinv_t[2][1] * res[2],
                jinv_t[0][2] * res[0] + jinv_t[1][2] * res[1] + jinv_t[2][2] * res[2],
            ];
            xi[0] += delta[0];
            xi[1] += delta[1];
            sigma += delta[2];
            if !xi[0].is_finite() || xi[0].abs() > 10.0 || xi[1].abs() > 10.0 {
                return None;
            }
            if delta[0].abs() + delta[1].abs() < 1e-13 && delta[2].abs() < 1e-13 * sigma {
                return Some((xi, 1.0 / sigma));
            }
        }
        None
    }

    /// The field at `x` in the infinite-element region from the solution
    /// vector `u` (FE and extra DOFs) at wavenumber `k`; `None` if `x` is not
    /// in the region.
    pub fn evaluate(&self, u: &[c64], k: c64, x: [f64; 3]) -> Option<c64> {
        let (e, xi, rho) = self.locate(x)?;
        Some(self.evaluate_at(u, k, e, xi, rho))
    }

    /// The field at reference point (ξ, ρ) of element `e`.
    pub fn evaluate_at(&self, u: &[c64], k: c64, e: usize, xi: [f64; 2], rho: f64) -> c64 {
        let nf = self.interp.n_nodes();
        let mut sh = [0.0; MAX_FACE_NODES];
        let mut dsh = [[0.0; 2]; MAX_FACE_NODES];
        let mut psi = [0.0; MAX_RADIAL_ORDER];
        let mut dpsi = [0.0; MAX_RADIAL_ORDER];
        self.interp.eval(xi, &mut sh, &mut dsh);
        self.basis.eval(rho, &mut psi, &mut dpsi);
        let xs = &self.coords[e * nf..(e + 1) * nf];
        let d = match self.base_geometry(xs, &sh[..nf], &dsh[..nf], e) {
            Ok(g) => g.d,
            Err(_) => return c64::new(f64::NAN, f64::NAN),
        };
        let mu = d * (1.0 / rho - 1.0);
        let mut dofs = Vec::with_capacity(nf * self.basis.order);
        self.element_dofs(e, &mut dofs);
        let mut amp = c64::new(0.0, 0.0);
        for j in 0..self.basis.order {
            for a in 0..nf {
                amp += u[dofs[j * nf + a]] * (sh[a] * psi[j]);
            }
        }
        amp * (-I * k * mu).exp()
    }

    /// Physical point of reference point (ξ, ρ) of element `e`.
    pub fn point(&self, e: usize, xi: [f64; 2], rho: f64) -> [f64; 3] {
        let nf = self.interp.n_nodes();
        let mut sh = [0.0; MAX_FACE_NODES];
        let mut dsh = [[0.0; 2]; MAX_FACE_NODES];
        self.interp.eval(xi, &mut sh, &mut dsh);
        let xs = &self.coords[e * nf..(e + 1) * nf];
        match self.base_geometry(xs, &sh[..nf], &dsh[..nf], e) {
            Ok(g) => g.map(1.0 / rho),
            Err(_) => [f64::NAN; 3],
        }
    }
}

/// Base-point geometry at one face point: foot P and its tangents, D = x_b − P,
/// its tangents, |D| and the tangential derivatives of |D|.
struct BaseGeometry {
    p: [f64; 3],
    dp: [[f64; 3]; 2],
    dvec: [f64; 3],
    dd_vec: [[f64; 3]; 2],
    d: f64,
    dd: [f64; 2],
}

impl BaseGeometry {
    fn map(&self, sigma: f64) -> [f64; 3] {
        add(self.p, scale(self.dvec, sigma))
    }

    /// J = ∂x/∂(ξ₁, ξ₂, ρ) with σ = 1/ρ (rows: x components).
    fn jacobian(&self, sigma: f64) -> [[f64; 3]; 3] {
        let c0 = add(self.dp[0], scale(self.dd_vec[0], sigma));
        let c1 = add(self.dp[1], scale(self.dd_vec[1], sigma));
        let c2 = scale(self.dvec, -sigma * sigma);
        [
            [c0[0], c1[0], c2[0]],
            [c0[1], c1[1], c2[1]],
            [c0[2], c1[2], c2[2]],
        ]
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// det J and J^{−T}.
fn invert_transpose(j: &[[f64; 3]; 3]) -> (f64, [[f64; 3]; 3]) {
    let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
    let r = 1.0 / det;
    // cofactor matrix / det = J^{-T}
    let it = [
        [
            (j[1][1] * j[2][2] - j[1][2] * j[2][1]) * r,
            (j[1][2] * j[2][0] - j[1][0] * j[2][2]) * r,
            (j[1][0] * j[2][1] - j[1][1] * j[2][0]) * r,
        ],
        [
            (j[0][2] * j[2][1] - j[0][1] * j[2][2]) * r,
            (j[0][0] * j[2][2] - j[0][2] * j[2][0]) * r,
            (j[0][1] * j[2][0] - j[0][0] * j[2][1]) * r,
        ],
        [
            (j[0][1] * j[1][2] - j[0][2] * j[1][1]) * r,
            (j[0][2] * j[1][0] - j[0][0] * j[1][2]) * r,
            (j[0][0] * j[1][1] - j[0][1] * j[1][0]) * r,
        ],
    ];
    (det, it)
}

fn apply(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// Gauss–Legendre rule on (0, 1): fem's rule on [−1, 1], mapped.
fn gauss_legendre_unit(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (x, w) = railnoise_fem::gauss_legendre(n);
    (
        x.iter().map(|t| 0.5 * (1.0 + t)).collect(),
        w.iter().map(|w| 0.5 * w).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radial_rule_integrates_polynomials() {
        for n in 1..15 {
            let (x, w) = gauss_legendre_unit(n);
            for deg in 0..2 * n {
                let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                assert!(
                    (s - 1.0 / (deg as f64 + 1.0)).abs() < 1e-13,
                    "n {n} deg {deg}"
                );
            }
        }
    }

    #[test]
    fn radial_basis_matches_legendre_and_vanishes_on_base() {
        let b = RadialBasis::new(10, 1.0).unwrap();
        let mut psi = [0.0; 10];
        let mut dpsi = [0.0; 10];
        b.eval(1.0, &mut psi, &mut dpsi);
        assert!((psi[0] - 1.0).abs() < 1e-15);
        for j in 1..10 {
            assert!(psi[j].abs() < 1e-13, "psi_{j}(1) = {}", psi[j]);
        }
        // derivative by finite differences
        let h = 1e-6;
        let (mut p1, mut p2, mut d) = ([0.0; 10], [0.0; 10], [0.0; 10]);
        b.eval(0.37 + h, &mut p1, &mut d);
        b.eval(0.37 - h, &mut p2, &mut d);
        b.eval(0.37, &mut psi, &mut dpsi);
        for j in 0..10 {
            assert!(((p1[j] - p2[j]) / (2.0 * h) - dpsi[j]).abs() < 1e-6);
        }
        assert!(matches!(
            RadialBasis::new(11, 1.0),
            Err(HelmholtzError::InfiniteElementOrder { order: 11, max: 10 })
        ));
    }
}
