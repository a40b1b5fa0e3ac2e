//! Astley–Leis conjugated infinite elements in a plane, for the reduced
//! (2.5D and axisymmetric) problems of [`crate::reduced`].
//!
//! The plane problems live in the xy plane of a 2-D FE space, with plane
//! coordinates (a, b): (y, z) for the 2.5D track cross-section, (r, z) for the
//! axisymmetric meridian. A base edge (line2/line3) of the mesh's outer
//! envelope maps along rays from a pole `c` of the plane:
//! x(ξ, ρ) = c + (x_b(ξ) − c)/ρ, ρ ∈ (0, 1], with the same trial and test
//! functions as the 3-D elements of [`crate::infinite`] (the radial basis
//! [`RadialBasis`] ψ_j = ρ^γ g_j, the conjugated test weight D = ρ², the phase
//! e^{∓ikμ}, μ = d(1/ρ − 1)):
//!
//! * 2.5D: γ = ½ (2-D cylindrical waves, H₀⁽²⁾(k_eff s) ~ e^{−ik_eff s}/√s),
//!   measure dA; k is the cross-section wavenumber k_eff = √(k² − κ²);
//! * axisymmetric: γ = 1 (3-D spherical waves from a pole on the axis),
//!   measure r dA and the extra circumferential term n²/r² w q.
//!
//! Element matrices (frequency independent; the system takes
//! K + n²K_n + ikC − k²M):
//! K = ∫∇w·∇q, K_n = ∫ w q / r², C = ∫(w∇q·∇μ − q∇w·∇μ), M = −∫ w q (|∇μ|² − 1),
//! each with the measure above. With a complex k (evanescent k_eff = −i|k_eff|,
//! or air absorption) the same matrices hold: the conjugated phases cancel in
//! every product, so the integrals stay finite, and the trial functions decay.

use std::collections::HashMap;

use railnoise_core::c64;
use railnoise_fem::{CellType, MAX_NODES};

use crate::error::HelmholtzError;
use crate::infinite::{RadialBasis, MAX_RADIAL_ORDER};

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// The measure of a plane problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PlaneMeasure {
    /// dA: the 2.5D cross-section (y, z).
    Area,
    /// r dA with r the first plane coordinate: the axisymmetric meridian (r, z).
    Axisymmetric,
}

/// Frequency-independent matrices of one plane infinite element, row-major
/// (rows: test functions), local index l = j·n_face + a.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneElementMatrices {
    /// Local size.
    pub n: usize,
    /// ∫∇w·∇q.
    pub k: Vec<f64>,
    /// ∫ w q / r² (axisymmetric only, zero otherwise); multiplies n².
    pub kn: Vec<f64>,
    /// Convective part; multiplies ik.
    pub c: Vec<f64>,
    /// Mass-like part; multiplies −k².
    pub m: Vec<f64>,
}

/// Infinite elements on the line faces of a plane mesh's envelope.
#[derive(Debug, Clone)]
pub struct PlaneInfiniteElements {
    pole: [f64; 2],
    basis: RadialBasis,
    measure: PlaneMeasure,
    element: CellType,
    faces: Vec<usize>,
    coords: Vec<[f64; 2]>,
    base_dof: Vec<usize>,
    node_slot: HashMap<usize, usize>,
    first_extra_dof: usize,
    edge_rule: (Vec<f64>, Vec<f64>),
    radial_rule: (Vec<f64>, Vec<f64>),
}

impl PlaneInfiniteElements {
    /// Elements of radial order `order` on the faces `faces` (flat, `element`
    /// line2 or line3) of the nodes `nodes` (plane coordinates in x, y), rays
    /// from `pole`. FE DOF of node n: `node_dof[n]`; the extra radial DOFs are
    /// numbered from `first_extra_dof`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pole: [f64; 2],
        order: usize,
        measure: PlaneMeasure,
        element: CellType,
        faces: &[usize],
        nodes: &[[f64; 3]],
        node_dof: &[usize],
        first_extra_dof: usize,
    ) -> Result<Self, HelmholtzError> {
        let gamma = match measure {
            PlaneMeasure::Area => 0.5,
            PlaneMeasure::Axisymmetric => 1.0,
        };
        let basis = RadialBasis::new(order, gamma)?;
        if !matches!(element, CellType::Line2 | CellType::Line3) {
            return Err(HelmholtzError::OutOfRange {
                field: format!("plane infinite-element face type {element}"),
                value: element.n_nodes() as f64,
                allowed: "line2 or line3 faces (2 or 3 nodes)".into(),
            });
        }
        let nf = element.n_nodes();
        if faces.is_empty() || !faces.len().is_multiple_of(nf) {
            return Err(HelmholtzError::OutOfRange {
                field: "plane infinite-element face connectivity length".into(),
                value: faces.len() as f64,
                allowed: format!("a positive multiple of {nf}"),
            });
        }
        let mut node_slot = HashMap::new();
        let mut coords = Vec::with_capacity(faces.len());
        let mut base_dof = Vec::with_capacity(faces.len());
        for (f, face) in faces.chunks_exact(nf).enumerate() {
            for &n in face {
                let (x, dof) = match (nodes.get(n), node_dof.get(n)) {
                    (Some(x), Some(&d)) => ([x[0], x[1]], d),
                    _ => {
                        return Err(HelmholtzError::OutOfRange {
                            field: format!("plane infinite-element face {f} node index"),
                            value: n as f64,
                            allowed: format!("[0, {})", nodes.len().min(node_dof.len())),
                        })
                    }
                };
                let dist = ((x[0] - pole[0]).powi(2) + (x[1] - pole[1]).powi(2)).sqrt();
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
        let edge_rule = railnoise_fem::gauss_legendre(2 * element.order() + 3);
        let (x, w) = railnoise_fem::gauss_legendre(order + 6);
        let radial_rule = (
            x.iter().map(|t| 0.5 * (1.0 + t)).collect(),
            w.iter().map(|w| 0.5 * w).collect(),
        );
        Ok(PlaneInfiniteElements {
            pole,
            basis,
            measure,
            element,
            faces: faces.to_vec(),
            coords,
            base_dof,
            node_slot,
            first_extra_dof,
            edge_rule,
            radial_rule,
        })
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.faces.len() / self.element.n_nodes()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// Radial order N.
    pub fn order(&self) -> usize {
        self.basis.order()
    }

    /// (N − 1) extra DOFs per distinct base node.
    pub fn n_extra_dofs(&self) -> usize {
        self.node_slot.len() * (self.order() - 1)
    }

    /// Global DOFs of element `e`, local order l = j·n_face + a.
    pub fn element_dofs(&self, e: usize, out: &mut Vec<usize>) {
        let nf = self.element.n_nodes();
        out.clear();
        for j in 0..self.order() {
            for a in 0..nf {
                let i = e * nf + a;
                if j == 0 {
                    out.push(self.base_dof[i]);
                } else {
                    let slot = self.node_slot.get(&self.faces[i]).copied().unwrap_or(0);
                    out.push(self.first_extra_dof + slot * (self.order() - 1) + j - 1);
                }
            }
        }
    }

    /// All DOFs (base and radial) that belong to mesh node `node`, if it is a base node.
    pub fn node_dofs(&self, node: usize) -> Vec<usize> {
        let Some(&slot) = self.node_slot.get(&node) else {
            return Vec::new();
        };
        let nr = self.order() - 1;
        (0..nr)
            .map(|j| self.first_extra_dof + slot * nr + j)
            .collect()
    }

    fn shape(&self, xi: f64, n: &mut [f64], dn: &mut [f64]) {
        let nf = self.element.n_nodes();
        let mut g = [[0.0; 3]; MAX_NODES];
        self.element.shape_values([xi, 0.0, 0.0], &mut n[..nf]);
        self.element.shape_gradients([xi, 0.0, 0.0], &mut g[..nf]);
        for a in 0..nf {
            dn[a] = g[a][0];
        }
    }

    /// Base point D = x_b − c and its tangent at ξ.
    fn base(&self, e: usize, n: &[f64], dn: &[f64]) -> ([f64; 2], [f64; 2]) {
        let nf = self.element.n_nodes();
        let x = &self.coords[e * nf..(e + 1) * nf];
        let mut d = [-self.pole[0], -self.pole[1]];
        let mut t = [0.0; 2];
        for a in 0..nf {
            for c in 0..2 {
                d[c] += n[a] * x[a][c];
                t[c] += dn[a] * x[a][c];
            }
        }
        (d, t)
    }

    /// The K, K_n, C, M matrices of element `e`.
    pub fn element_matrices(&self, e: usize) -> Result<PlaneElementMatrices, HelmholtzError> {
        let nf = self.element.n_nodes();
        let nr = self.order();
        let n = nf * nr;
        let mut out = PlaneElementMatrices {
            n,
            k: vec![0.0; n * n],
            kn: vec![0.0; n * n],
            c: vec![0.0; n * n],
            m: vec![0.0; n * n],
        };
        let mut sh = [0.0; MAX_NODES];
        let mut dsh = [0.0; MAX_NODES];
        let mut psi = [0.0; MAX_RADIAL_ORDER];
        let mut dpsi = [0.0; MAX_RADIAL_ORDER];
        let mut phi = [0.0; MAX_RADIAL_ORDER];
        let mut dphi = [0.0; MAX_RADIAL_ORDER];
        let mut gq = vec![[0.0; 2]; n];
        let mut gw = vec![[0.0; 2]; n];
        let mut vq = vec![0.0; n];
        let mut vw = vec![0.0; n];
        let (ep, ew) = &self.edge_rule;
        let (rp, rw) = &self.radial_rule;
        for (&xi, &wxi) in ep.iter().zip(ew) {
            self.shape(xi, &mut sh, &mut dsh);
            let (dv, tv) = self.base(e, &sh, &dsh);
            let d = (dv[0] * dv[0] + dv[1] * dv[1]).sqrt();
            if d.is_nan() || d <= 1e-12 {
                return Err(HelmholtzError::EnvelopeGeometry {
                    face: e,
                    distance: d,
                });
            }
            let dd = (dv[0] * tv[0] + dv[1] * tv[1]) / d;
            for (&rho, &wr) in rp.iter().zip(rw) {
                let s = 1.0 / rho;
                // J = ∂x/∂(ξ, ρ): columns σ t and −σ² D
                let j = [[s * tv[0], -s * s * dv[0]], [s * tv[1], -s * s * dv[1]]];
                let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                if det == 0.0 || !det.is_finite() {
                    return Err(HelmholtzError::InvertedElement {
                        kind: "plane infinite element",
                        index: e,
                        det,
                    });
                }
                // J^{-T}
                let it = [
                    [j[1][1] / det, -j[1][0] / det],
                    [-j[0][1] / det, j[0][0] / det],
                ];
                let grad = |g: [f64; 2]| {
                    [
                        it[0][0] * g[0] + it[0][1] * g[1],
                        it[1][0] * g[0] + it[1][1] * g[1],
                    ]
                };
                let r = self.pole[0] + s * dv[0];
                let weight = match self.measure {
                    PlaneMeasure::Area => 1.0,
                    PlaneMeasure::Axisymmetric => r,
                };
                let da = det.abs() * wxi * wr * weight;
                let gmu = grad([dd * (s - 1.0), -d * s * s]);
                let mu2m1 = gmu[0] * gmu[0] + gmu[1] * gmu[1] - 1.0;
                self.basis.eval(rho, &mut psi, &mut dpsi);
                for jr in 0..nr {
                    phi[jr] = rho * rho * psi[jr];
                    dphi[jr] = 2.0 * rho * psi[jr] + rho * rho * dpsi[jr];
                }
                for jr in 0..nr {
                    for a in 0..nf {
                        let l = jr * nf + a;
                        vq[l] = sh[a] * psi[jr];
                        gq[l] = grad([dsh[a] * psi[jr], sh[a] * dpsi[jr]]);
                        vw[l] = sh[a] * phi[jr];
                        gw[l] = grad([dsh[a] * phi[jr], sh[a] * dphi[jr]]);
                    }
                }
                let inv_r2 = match self.measure {
                    PlaneMeasure::Area => 0.0,
                    PlaneMeasure::Axisymmetric => 1.0 / (r * r),
                };
                for row in 0..n {
                    let gwmu = gw[row][0] * gmu[0] + gw[row][1] * gmu[1];
                    let o = row * n;
                    for col in 0..n {
                        let gqmu = gq[col][0] * gmu[0] + gq[col][1] * gmu[1];
                        out.k[o + col] += (gw[row][0] * gq[col][0] + gw[row][1] * gq[col][1]) * da;
                        out.kn[o + col] += vw[row] * vq[col] * inv_r2 * da;
                        out.c[o + col] += (vw[row] * gqmu - vq[col] * gwmu) * da;
                        out.m[o + col] -= vw[row] * vq[col] * mu2m1 * da;
                    }
                }
            }
        }
        Ok(out)
    }

    /// Locate plane point `x` in the infinite-element region: (element, ξ, ρ).
    pub fn locate(&self, x: [f64; 2]) -> Option<(usize, f64, f64)> {
        let v = [x[0] - self.pole[0], x[1] - self.pole[1]];
        let rv = (v[0] * v[0] + v[1] * v[1]).sqrt();
        if rv.is_nan() || rv <= 0.0 {
            return None;
        }
        let mut sh = [0.0; MAX_NODES];
        let mut dsh = [0.0; MAX_NODES];
        let mut cross = |e: usize, xi: f64| {
            self.shape(xi, &mut sh, &mut dsh);
            let (d, _) = self.base(e, &sh, &dsh);
            (d[0] * v[1] - d[1] * v[0], d[0] * v[0] + d[1] * v[1], d)
        };
        for e in 0..self.len() {
            let (f0, p0, _) = cross(e, -1.0);
            let (f1, p1, _) = cross(e, 1.0);
            if p0 <= 0.0 && p1 <= 0.0 {
                continue;
            }
            if f0 * f1 > 0.0 {
                continue;
            }
            // bisection: D(ξ) × v changes sign along the edge
            let (mut a, mut b, mut fa) = (-1.0, 1.0, f0);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                let (fm, _, _) = cross(e, m);
                if (fm <= 0.0) == (fa <= 0.0) {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                }
            }
            let xi = 0.5 * (a + b);
            let (_, dot, d) = cross(e, xi);
            if dot <= 0.0 {
                continue;
            }
            let dn = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let sigma = rv / dn;
            if sigma < 1.0 - 1e-9 {
                continue;
            }
            return Some((e, xi, 1.0 / sigma.max(1.0)));
        }
        None
    }

    /// The field at plane point `x` of the infinite-element region from the
    /// DOF vector `u` at wavenumber `k`; `None` outside the region.
    pub fn evaluate(&self, u: &[c64], k: c64, x: [f64; 2]) -> Option<c64> {
        let (weights, mu) = self.functional(x)?;
        let mut amp = c64::new(0.0, 0.0);
        for (d, w) in weights {
            amp += *u.get(d)? * w;
        }
        Some(amp * (-I * k * mu).exp())
    }

    /// The field at plane point `x` as a wavenumber-independent functional: p(x) =
    /// e^{−ikμ} Σ w_i u_i with the (DOF, w_i) and μ (the distance past the base edge along
    /// the ray) returned; `None` outside the region. Located once, applied at every k.
    pub fn functional(&self, x: [f64; 2]) -> Option<(Vec<(usize, f64)>, f64)> {
        let (e, xi, rho) = self.locate(x)?;
        let nf = self.element.n_nodes();
        let mut sh = [0.0; MAX_NODES];
        let mut dsh = [0.0; MAX_NODES];
        let mut psi = [0.0; MAX_RADIAL_ORDER];
        let mut dpsi = [0.0; MAX_RADIAL_ORDER];
        self.shape(xi, &mut sh, &mut dsh);
        self.basis.eval(rho, &mut psi, &mut dpsi);
        let (d, _) = self.base(e, &sh, &dsh);
        let d = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let mu = d * (1.0 / rho - 1.0);
        let mut dofs = Vec::with_capacity(nf * self.order());
        self.element_dofs(e, &mut dofs);
        let mut out = Vec::with_capacity(dofs.len());
        for j in 0..self.order() {
            for a in 0..nf {
                out.push((*dofs.get(j * nf + a)?, sh[a] * psi[j]));
            }
        }
        Some((out, mu))
    }
}
