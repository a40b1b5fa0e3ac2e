//! Shape functions, gradients and Jacobian-weighted quadrature on physical
//! elements (the deal.II `FEValues` idea): tabulate on the reference element
//! once, then [`FeValues::reinit`] per element without allocating.

use crate::element::{CellType, MAX_NODES};
use crate::error::FemError;
use crate::quadrature::QuadratureRule;

/// The isoparametric Jacobian J_ab = ∂x_a/∂ξ_b at one point, its determinant
/// and inverse (only the leading `dim × dim` block is used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobian {
    /// J_ab = ∂x_a/∂ξ_b.
    pub matrix: [[f64; 3]; 3],
    /// det J.
    pub det: f64,
    /// J⁻¹ (zero if det J = 0).
    pub inverse: [[f64; 3]; 3],
}

impl Jacobian {
    /// The Jacobian of a `dim`-dimensional element from node coordinates and
    /// reference gradients of its shape functions.
    pub fn from_gradients(dim: usize, coords: &[[f64; 3]], dn: &[[f64; 3]]) -> Jacobian {
        let mut j = [[0.0; 3]; 3];
        for (x, g) in coords.iter().zip(dn) {
            for a in 0..dim {
                for b in 0..dim {
                    j[a][b] += x[a] * g[b];
                }
            }
        }
        let (det, inverse) = invert(dim, &j);
        Jacobian {
            matrix: j,
            det,
            inverse,
        }
    }

    /// The Jacobian of `element` with nodes `coords` at reference point `xi`.
    pub fn at(element: CellType, coords: &[[f64; 3]], xi: [f64; 3]) -> Jacobian {
        let mut dn = [[0.0; 3]; MAX_NODES];
        element.shape_gradients(xi, &mut dn);
        Jacobian::from_gradients(element.dim(), coords, &dn[..element.n_nodes()])
    }
}

fn invert(dim: usize, j: &[[f64; 3]; 3]) -> (f64, [[f64; 3]; 3]) {
    let mut inv = [[0.0; 3]; 3];
    let det = match dim {
        1 => j[0][0],
        2 => j[0][0] * j[1][1] - j[0][1] * j[1][0],
        _ => {
            j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
                - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
                + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0])
        }
    };
    if det == 0.0 || !det.is_finite() {
        return (det, inv);
    }
    let r = 1.0 / det;
    match dim {
        1 => inv[0][0] = r,
        2 => {
            inv[0][0] = j[1][1] * r;
            inv[0][1] = -j[0][1] * r;
            inv[1][0] = -j[1][0] * r;
            inv[1][1] = j[0][0] * r;
        }
        _ => {
            inv[0][0] = (j[1][1] * j[2][2] - j[1][2] * j[2][1]) * r;
            inv[0][1] = (j[0][2] * j[2][1] - j[0][1] * j[2][2]) * r;
            inv[0][2] = (j[0][1] * j[1][2] - j[0][2] * j[1][1]) * r;
            inv[1][0] = (j[1][2] * j[2][0] - j[1][0] * j[2][2]) * r;
            inv[1][1] = (j[0][0] * j[2][2] - j[0][2] * j[2][0]) * r;
            inv[1][2] = (j[0][2] * j[1][0] - j[0][0] * j[1][2]) * r;
            inv[2][0] = (j[1][0] * j[2][1] - j[1][1] * j[2][0]) * r;
            inv[2][1] = (j[0][1] * j[2][0] - j[0][0] * j[2][1]) * r;
            inv[2][2] = (j[0][0] * j[1][1] - j[0][1] * j[1][0]) * r;
        }
    }
    (det, inv)
}

/// Physical position of reference point `xi` of `element` with nodes `coords`.
pub fn map_point(element: CellType, coords: &[[f64; 3]], xi: [f64; 3]) -> [f64; 3] {
    let mut n = [0.0; MAX_NODES];
    element.shape_values(xi, &mut n);
    let mut x = [0.0; 3];
    for (c, ni) in coords.iter().zip(&n[..element.n_nodes()]) {
        for d in 0..3 {
            x[d] += ni * c[d];
        }
    }
    x
}

/// Shape values, physical gradients, points and J×w of one volume element
/// (an element whose dimension equals the space dimension: 3-D elements in
/// space, 2-D elements in the xy plane, lines on the x axis).
#[derive(Debug, Clone)]
pub struct FeValues {
    element: CellType,
    rule: QuadratureRule,
    nn: usize,
    ref_values: Vec<f64>,
    ref_grads: Vec<[f64; 3]>,
    grads: Vec<[f64; 3]>,
    jxw: Vec<f64>,
    points: Vec<[f64; 3]>,
}

impl FeValues {
    /// Tabulate `element` on `rule` (which must be on the element's shape).
    pub fn new(element: CellType, rule: QuadratureRule) -> Result<FeValues, FemError> {
        if rule.shape() != element.shape() {
            return Err(FemError::UnsupportedElement {
                element_type: element.name().into(),
                reason: format!("the quadrature rule is on a {:?}", rule.shape()),
            });
        }
        let nn = element.n_nodes();
        let nq = rule.len();
        let mut ref_values = vec![0.0; nq * nn];
        let mut ref_grads = vec![[0.0; 3]; nq * nn];
        for (q, p) in rule.points().iter().enumerate() {
            element.shape_values(*p, &mut ref_values[q * nn..(q + 1) * nn]);
            element.shape_gradients(*p, &mut ref_grads[q * nn..(q + 1) * nn]);
        }
        Ok(FeValues {
            element,
            nn,
            grads: vec![[0.0; 3]; nq * nn],
            jxw: vec![0.0; nq],
            points: vec![[0.0; 3]; nq],
            rule,
            ref_values,
            ref_grads,
        })
    }

    /// With the default rule for `element` (degree 2p + `extra`).
    pub fn with_degree(element: CellType, extra: usize) -> Result<FeValues, FemError> {
        FeValues::new(element, QuadratureRule::for_element(element, extra)?)
    }

    /// Compute the physical quantities for the element with node coordinates
    /// `coords`. `index` is only used to name the element in the error if its
    /// map is inverted or degenerate (det J ≤ 0 or not finite).
    pub fn reinit(&mut self, index: usize, coords: &[[f64; 3]]) -> Result<(), FemError> {
        if coords.len() != self.nn {
            return Err(FemError::SizeMismatch {
                what: format!("node coordinates of element {index} ({})", self.element),
                expected: self.nn,
                got: coords.len(),
            });
        }
        let dim = self.element.dim();
        let nn = self.nn;
        for q in 0..self.rule.len() {
            let rg = &self.ref_grads[q * nn..(q + 1) * nn];
            let jac = Jacobian::from_gradients(dim, coords, rg);
            if jac.det.is_nan() || jac.det <= 0.0 || !jac.det.is_finite() {
                return Err(FemError::InvertedElement {
                    element: index,
                    element_type: self.element.name().into(),
                    det: jac.det,
                    point: q,
                });
            }
            self.jxw[q] = jac.det * self.rule.weights()[q];
            let inv = &jac.inverse;
            let mut x = [0.0; 3];
            for i in 0..nn {
                let g = &rg[i];
                let mut pg = [0.0; 3];
                for a in 0..dim {
                    let mut s = 0.0;
                    for b in 0..dim {
                        s += inv[b][a] * g[b];
                    }
                    pg[a] = s;
                }
                self.grads[q * nn + i] = pg;
                let v = self.ref_values[q * nn + i];
                for d in 0..3 {
                    x[d] += v * coords[i][d];
                }
            }
            self.points[q] = x;
        }
        Ok(())
    }

    /// The element type.
    pub fn element(&self) -> CellType {
        self.element
    }
    /// The quadrature rule.
    pub fn rule(&self) -> &QuadratureRule {
        &self.rule
    }
    /// Number of quadrature points.
    pub fn n_points(&self) -> usize {
        self.rule.len()
    }
    /// Number of shape functions (nodes).
    pub fn n_nodes(&self) -> usize {
        self.nn
    }
    /// N_i at point q.
    #[inline]
    pub fn shape(&self, q: usize, i: usize) -> f64 {
        self.ref_values[q * self.nn + i]
    }
    /// All N_i at point q.
    #[inline]
    pub fn shapes(&self, q: usize) -> &[f64] {
        &self.ref_values[q * self.nn..(q + 1) * self.nn]
    }
    /// Physical gradient ∇N_i at point q (after `reinit`).
    #[inline]
    pub fn grad(&self, q: usize, i: usize) -> [f64; 3] {
        self.grads[q * self.nn + i]
    }
    /// All physical gradients at point q.
    #[inline]
    pub fn grads(&self, q: usize) -> &[[f64; 3]] {
        &self.grads[q * self.nn..(q + 1) * self.nn]
    }
    /// det J × weight at point q.
    #[inline]
    pub fn jxw(&self, q: usize) -> f64 {
        self.jxw[q]
    }
    /// Physical position of point q.
    #[inline]
    pub fn point(&self, q: usize) -> [f64; 3] {
        self.points[q]
    }
}

/// Shape values, points, unit normals and surface J×w on a boundary element
/// (a triangle or quadrilateral in 3-D space, or a line in the xy plane).
#[derive(Debug, Clone)]
pub struct FaceValues {
    element: CellType,
    rule: QuadratureRule,
    nn: usize,
    ref_values: Vec<f64>,
    ref_grads: Vec<[f64; 3]>,
    jxw: Vec<f64>,
    normals: Vec<[f64; 3]>,
    points: Vec<[f64; 3]>,
}

impl FaceValues {
    /// Tabulate the surface element `element` (dimension 1 or 2) on `rule`.
    pub fn new(element: CellType, rule: QuadratureRule) -> Result<FaceValues, FemError> {
        if rule.shape() != element.shape() || element.dim() == 3 {
            return Err(FemError::UnsupportedElement {
                element_type: element.name().into(),
                reason: "face values need a line, triangle or quadrilateral and a rule on it"
                    .into(),
            });
        }
        let nn = element.n_nodes();
        let nq = rule.len();
        let mut ref_values = vec![0.0; nq * nn];
        let mut ref_grads = vec![[0.0; 3]; nq * nn];
        for (q, p) in rule.points().iter().enumerate() {
            element.shape_values(*p, &mut ref_values[q * nn..(q + 1) * nn]);
            element.shape_gradients(*p, &mut ref_grads[q * nn..(q + 1) * nn]);
        }
        Ok(FaceValues {
            element,
            nn,
            jxw: vec![0.0; nq],
            normals: vec![[0.0; 3]; nq],
            points: vec![[0.0; 3]; nq],
            rule,
            ref_values,
            ref_grads,
        })
    }

    /// With the default rule for `element` (degree 2p + `extra`).
    pub fn with_degree(element: CellType, extra: usize) -> Result<FaceValues, FemError> {
        FaceValues::new(element, QuadratureRule::for_element(element, extra)?)
    }

    /// Compute normals, points and J×w for the face with nodes `coords`.
    /// The normal follows the right-hand rule of the node order (outward for
    /// faces produced by [`CellType::face_nodes`]); for lines it is the
    /// tangent turned clockwise in the xy plane. A face of zero area is an
    /// error naming `index`.
    pub fn reinit(&mut self, index: usize, coords: &[[f64; 3]]) -> Result<(), FemError> {
        if coords.len() != self.nn {
            return Err(FemError::SizeMismatch {
                what: format!("node coordinates of face {index} ({})", self.element),
                expected: self.nn,
                got: coords.len(),
            });
        }
        let nn = self.nn;
        for q in 0..self.rule.len() {
            let mut t1 = [0.0; 3];
            let mut t2 = [0.0; 3];
            let mut x = [0.0; 3];
            for i in 0..nn {
                let g = self.ref_grads[q * nn + i];
                let v = self.ref_values[q * nn + i];
                for d in 0..3 {
                    t1[d] += coords[i][d] * g[0];
                    t2[d] += coords[i][d] * g[1];
                    x[d] += coords[i][d] * v;
                }
            }
            let n = if self.element.dim() == 1 {
                [t1[1], -t1[0], 0.0]
            } else {
                [
                    t1[1] * t2[2] - t1[2] * t2[1],
                    t1[2] * t2[0] - t1[0] * t2[2],
                    t1[0] * t2[1] - t1[1] * t2[0],
                ]
            };
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if len.is_nan() || len <= 0.0 || !len.is_finite() {
                return Err(FemError::InvertedElement {
                    element: index,
                    element_type: self.element.name().into(),
                    det: len,
                    point: q,
                });
            }
            self.normals[q] = [n[0] / len, n[1] / len, n[2] / len];
            self.jxw[q] = len * self.rule.weights()[q];
            self.points[q] = x;
        }
        Ok(())
    }

    /// The face element type.
    pub fn element(&self) -> CellType {
        self.element
    }
    /// Number of quadrature points.
    pub fn n_points(&self) -> usize {
        self.rule.len()
    }
    /// Number of shape functions.
    pub fn n_nodes(&self) -> usize {
        self.nn
    }
    /// N_i at point q.
    #[inline]
    pub fn shape(&self, q: usize, i: usize) -> f64 {
        self.ref_values[q * self.nn + i]
    }
    /// All N_i at point q.
    #[inline]
    pub fn shapes(&self, q: usize) -> &[f64] {
        &self.ref_values[q * self.nn..(q + 1) * self.nn]
    }
    /// |∂x/∂ξ × ∂x/∂η| × weight at point q.
    #[inline]
    pub fn jxw(&self, q: usize) -> f64 {
        self.jxw[q]
    }
    /// Unit normal at point q.
    #[inline]
    pub fn normal(&self, q: usize) -> [f64; 3] {
        self.normals[q]
    }
    /// Physical position of point q.
    #[inline]
    pub fn point(&self, q: usize) -> [f64; 3] {
        self.points[q]
    }
}
