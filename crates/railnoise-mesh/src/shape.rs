//! Shape functions, Jacobians and quadrature of every [`CellType`].
//!
//! The Lagrange basis here ([`CellType::shape_functions`]) is the one basis of the
//! workspace: it maps the geometry (isoparametric mapping from the reference cell
//! of [`crate::cell`]) and, in railnoise-fem, carries the solution.

use crate::cell::CellType;

/// Largest number of nodes of any cell type.
pub const MAX_NODES: usize = 27;

/// Shape function values and reference derivatives at one local point.
#[derive(Debug, Clone, Copy)]
pub struct ShapeValues {
    /// Number of valid entries.
    pub n: usize,
    /// N_i(ξ).
    pub values: [f64; MAX_NODES],
    /// ∂N_i/∂ξ_k (unused components 0).
    pub gradients: [[f64; 3]; MAX_NODES],
}

fn lagrange1(x: f64, node: f64) -> (f64, f64) {
    // linear Lagrange on [-1, 1] with nodes ±1
    ((1.0 + node * x) / 2.0, node / 2.0)
}

fn lagrange2(x: f64, node: f64) -> (f64, f64) {
    // quadratic Lagrange on [-1, 1] with nodes −1, 0, 1
    if node < -0.5 {
        (x * (x - 1.0) / 2.0, x - 0.5)
    } else if node > 0.5 {
        (x * (x + 1.0) / 2.0, x + 0.5)
    } else {
        (1.0 - x * x, -2.0 * x)
    }
}

/// The Lagrange basis of every cell type: the geometry's shape functions here and
/// the FE crate's solution basis (isoparametric elements) are the same functions.
impl CellType {
    /// The shape functions N_i(ξ) into `n[..n_nodes()]` and their reference
    /// gradients ∂N_i/∂ξ_k into `dn[..n_nodes()]` (components beyond `dim()` are 0).
    /// Both slices need at least `n_nodes()` entries.
    pub fn shape_functions(self, xi: [f64; 3], n: &mut [f64], dn: &mut [[f64; 3]]) {
        use CellType::*;
        let refs = self.reference_nodes();
        let nn = refs.len();
        n[..nn].iter_mut().for_each(|v| *v = 0.0);
        dn[..nn].iter_mut().for_each(|g| *g = [0.0; 3]);
        match self {
            Line2 | Quad4 | Hex8 | Line3 | Quad9 | Hex27 => {
                let d = self.dim();
                let quad = self.order() == 2;
                for (i, node) in refs.iter().enumerate() {
                    let mut v = [1.0; 3];
                    let mut g = [0.0; 3];
                    for k in 0..d {
                        let (vk, gk) = if quad {
                            lagrange2(xi[k], node[k])
                        } else {
                            lagrange1(xi[k], node[k])
                        };
                        v[k] = vk;
                        g[k] = gk;
                    }
                    let prod: f64 = v[..d].iter().product();
                    n[i] = prod;
                    for k in 0..d {
                        let mut p = g[k];
                        for m in 0..d {
                            if m != k {
                                p *= v[m];
                            }
                        }
                        dn[i][k] = p;
                    }
                }
            }
            Quad8 => {
                let (x, y) = (xi[0], xi[1]);
                for (i, r) in refs.iter().enumerate() {
                    let (a, b) = (r[0], r[1]);
                    if i < 4 {
                        let (p, q) = (1.0 + a * x, 1.0 + b * y);
                        let r = a * x + b * y - 1.0;
                        n[i] = p * q * r / 4.0;
                        dn[i][0] = (a * q * r + p * q * a) / 4.0;
                        dn[i][1] = (p * b * r + p * q * b) / 4.0;
                    } else if a == 0.0 {
                        n[i] = (1.0 - x * x) * (1.0 + b * y) / 2.0;
                        dn[i][0] = -x * (1.0 + b * y);
                        dn[i][1] = (1.0 - x * x) * b / 2.0;
                    } else {
                        n[i] = (1.0 + a * x) * (1.0 - y * y) / 2.0;
                        dn[i][0] = a * (1.0 - y * y) / 2.0;
                        dn[i][1] = -(1.0 + a * x) * y;
                    }
                }
            }
            Hex20 => {
                let (x, y, z) = (xi[0], xi[1], xi[2]);
                for (i, r) in refs.iter().enumerate() {
                    let (a, b, c) = (r[0], r[1], r[2]);
                    if i < 8 {
                        let (p, q, r) = (1.0 + a * x, 1.0 + b * y, 1.0 + c * z);
                        let t = a * x + b * y + c * z - 2.0;
                        n[i] = p * q * r * t / 8.0;
                        dn[i][0] = a * q * r * (t + p) / 8.0;
                        dn[i][1] = b * p * r * (t + q) / 8.0;
                        dn[i][2] = c * p * q * (t + r) / 8.0;
                    } else {
                        // one of a, b, c is zero: that direction is quadratic
                        let coords = [x, y, z];
                        let nn = [a, b, c];
                        let zero = (0..3).find(|&k| nn[k] == 0.0).unwrap_or(0);
                        let mut f = [0.0; 3];
                        let mut df = [0.0; 3];
                        for k in 0..3 {
                            if k == zero {
                                f[k] = 1.0 - coords[k] * coords[k];
                                df[k] = -2.0 * coords[k];
                            } else {
                                f[k] = 1.0 + nn[k] * coords[k];
                                df[k] = nn[k];
                            }
                        }
                        n[i] = f[0] * f[1] * f[2] / 4.0;
                        dn[i][0] = df[0] * f[1] * f[2] / 4.0;
                        dn[i][1] = f[0] * df[1] * f[2] / 4.0;
                        dn[i][2] = f[0] * f[1] * df[2] / 4.0;
                    }
                }
            }
            Tri3 | Tri6 | Tet4 | Tet10 => {
                let d = self.dim();
                // barycentric coordinates L0 = 1 − Σξ, L_k = ξ_{k−1}
                let mut l = [0.0; 4];
                let mut dl = [[0.0; 3]; 4];
                l[0] = 1.0 - xi[..d].iter().sum::<f64>();
                for k in 0..d {
                    dl[0][k] = -1.0;
                    l[k + 1] = xi[k];
                    dl[k + 1][k] = 1.0;
                }
                let nc = d + 1;
                if self.order() == 1 {
                    n[..nc].copy_from_slice(&l[..nc]);
                    dn[..nc].copy_from_slice(&dl[..nc]);
                } else {
                    for i in 0..nc {
                        n[i] = l[i] * (2.0 * l[i] - 1.0);
                        for k in 0..3 {
                            dn[i][k] = (4.0 * l[i] - 1.0) * dl[i][k];
                        }
                    }
                    for (e, &[a, b]) in self.edges().iter().enumerate() {
                        n[nc + e] = 4.0 * l[a] * l[b];
                        for k in 0..3 {
                            dn[nc + e][k] = 4.0 * (dl[a][k] * l[b] + l[a] * dl[b][k]);
                        }
                    }
                }
            }
            Wedge6 | Wedge15 => {
                let (r, ss, t) = (xi[0], xi[1], xi[2]);
                let l = [1.0 - r - ss, r, ss];
                let dl = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
                if self == Wedge6 {
                    for i in 0..6 {
                        let (tri, c) = (i % 3, if i < 3 { -1.0 } else { 1.0 });
                        let h = (1.0 + c * t) / 2.0;
                        n[i] = l[tri] * h;
                        dn[i] = [dl[tri][0] * h, dl[tri][1] * h, l[tri] * c / 2.0];
                    }
                } else {
                    for i in 0..6 {
                        let (a, c) = (i % 3, if i < 3 { -1.0 } else { 1.0 });
                        let la = l[a];
                        // N = L(2L−1)(1+ct)/2 − L(1−t²)/2
                        let h = (1.0 + c * t) / 2.0;
                        let q = (1.0 - t * t) / 2.0;
                        n[i] = la * (2.0 * la - 1.0) * h - la * q;
                        let dldl = (4.0 * la - 1.0) * h - q;
                        dn[i] = [
                            dldl * dl[a][0],
                            dldl * dl[a][1],
                            la * (2.0 * la - 1.0) * c / 2.0 + la * t,
                        ];
                    }
                    for (e, &[a, b]) in self.edges().iter().enumerate() {
                        let i = 6 + e;
                        if e < 6 {
                            // triangle mid-edge in the bottom (e < 3) or top plane
                            let (ta, tb) = (a % 3, b % 3);
                            let c = if e < 3 { -1.0 } else { 1.0 };
                            let h = 1.0 + c * t;
                            let p = 2.0 * l[ta] * l[tb];
                            n[i] = p * h;
                            dn[i] = [
                                2.0 * (dl[ta][0] * l[tb] + l[ta] * dl[tb][0]) * h,
                                2.0 * (dl[ta][1] * l[tb] + l[ta] * dl[tb][1]) * h,
                                p * c,
                            ];
                        } else {
                            let ta = a % 3;
                            let q = 1.0 - t * t;
                            n[i] = l[ta] * q;
                            dn[i] = [dl[ta][0] * q, dl[ta][1] * q, -2.0 * t * l[ta]];
                        }
                    }
                }
            }
        }
    }

    /// The shape functions N_i(ξ) into `n` (`n.len() >= n_nodes()`).
    pub fn shape_values(self, xi: [f64; 3], n: &mut [f64]) {
        let mut dn = [[0.0; 3]; MAX_NODES];
        self.shape_functions(xi, n, &mut dn);
    }

    /// The reference gradients ∂N_i/∂ξ_k at `xi` into `dn`
    /// (`dn.len() >= n_nodes()`; components beyond `dim()` are 0).
    pub fn shape_gradients(self, xi: [f64; 3], dn: &mut [[f64; 3]]) {
        let mut n = [0.0; MAX_NODES];
        self.shape_functions(xi, &mut n, dn);
    }
}

/// Evaluate the shape functions of `ct` at local coordinates `xi`.
pub fn shape(ct: CellType, xi: [f64; 3]) -> ShapeValues {
    let mut s = ShapeValues {
        n: ct.n_nodes(),
        values: [0.0; MAX_NODES],
        gradients: [[0.0; 3]; MAX_NODES],
    };
    ct.shape_functions(xi, &mut s.values, &mut s.gradients);
    s
}

/// Map local coordinates to physical coordinates.
pub fn map_point(ct: CellType, coords: &[[f64; 3]], xi: [f64; 3]) -> [f64; 3] {
    let s = shape(ct, xi);
    let mut x = [0.0; 3];
    for i in 0..s.n.min(coords.len()) {
        for k in 0..3 {
            x[k] += s.values[i] * coords[i][k];
        }
    }
    x
}

/// x(ξ) and the Jacobian columns ∂x/∂ξ_k (k < dim) from one shape evaluation.
pub fn map_and_jacobian(
    ct: CellType,
    coords: &[[f64; 3]],
    xi: [f64; 3],
) -> ([f64; 3], [[f64; 3]; 3]) {
    let s = shape(ct, xi);
    let mut x = [0.0; 3];
    let mut j = [[0.0; 3]; 3];
    for i in 0..s.n.min(coords.len()) {
        for m in 0..3 {
            x[m] += s.values[i] * coords[i][m];
        }
        for k in 0..ct.dim() {
            for m in 0..3 {
                j[k][m] += s.gradients[i][k] * coords[i][m];
            }
        }
    }
    (x, j)
}

/// Jacobian columns ∂x/∂ξ_k (k < dim) at `xi`.
pub fn jacobian(ct: CellType, coords: &[[f64; 3]], xi: [f64; 3]) -> [[f64; 3]; 3] {
    let s = shape(ct, xi);
    let mut j = [[0.0; 3]; 3];
    for i in 0..s.n.min(coords.len()) {
        for k in 0..ct.dim() {
            for m in 0..3 {
                j[k][m] += s.gradients[i][k] * coords[i][m];
            }
        }
    }
    j
}

/// Cross product.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Dot product.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Euclidean norm.
pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Difference a − b.
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Measure density of the mapping: det J for 3-D cells, |J₁ × J₂| for 2-D
/// cells (area metric), |J₁| for lines. Signed only for 3-D cells.
pub fn measure_density(ct: CellType, coords: &[[f64; 3]], xi: [f64; 3]) -> f64 {
    let j = jacobian(ct, coords, xi);
    match ct.dim() {
        3 => dot(cross(j[0], j[1]), j[2]),
        2 => norm(cross(j[0], j[1])),
        _ => norm(j[0]),
    }
}

/// Gauss–Legendre points and weights on [−1, 1] (n = 1..=5).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (p, w): (&[f64], &[f64]) = match n {
        0 | 1 => (&[0.0], &[2.0]),
        2 => (
            &[-0.577_350_269_189_625_8, 0.577_350_269_189_625_8],
            &[1.0, 1.0],
        ),
        3 => (
            &[-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4],
            &[5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0],
        ),
        4 => (
            &[
                -0.861_136_311_594_052_6,
                -0.339_981_043_584_856_3,
                0.339_981_043_584_856_3,
                0.861_136_311_594_052_6,
            ],
            &[
                0.347_854_845_137_453_9,
                0.652_145_154_862_546_1,
                0.652_145_154_862_546_1,
                0.347_854_845_137_453_9,
            ],
        ),
        _ => (
            &[
                -0.906_179_845_938_664,
                -0.538_469_310_105_683_1,
                0.0,
                0.538_469_310_105_683_1,
                0.906_179_845_938_664,
            ],
            &[
                0.236_926_885_056_189_1,
                0.478_628_670_499_366_5,
                0.568_888_888_888_888_9,
                0.478_628_670_499_366_5,
                0.236_926_885_056_189_1,
            ],
        ),
    };
    (p.to_vec(), w.to_vec())
}

/// A quadrature rule on the reference cell of `ct`, exact for polynomials
/// of degree ≤ 2n − 1 in each direction (simplices by the collapsed-coordinate
/// (Duffy) map of a Gauss tensor rule, so degree ≤ 2n − 2 − dim there).
pub fn quadrature(ct: CellType, n: usize) -> Vec<([f64; 3], f64)> {
    let (gp, gw) = gauss_legendre(n);
    let u: Vec<f64> = gp.iter().map(|x| (x + 1.0) / 2.0).collect();
    let uw: Vec<f64> = gw.iter().map(|w| w / 2.0).collect();
    let mut out = Vec::new();
    let lin = ct.linear();
    match lin {
        CellType::Line2 => {
            for i in 0..gp.len() {
                out.push(([gp[i], 0.0, 0.0], gw[i]));
            }
        }
        CellType::Quad4 => {
            for i in 0..gp.len() {
                for j in 0..gp.len() {
                    out.push(([gp[i], gp[j], 0.0], gw[i] * gw[j]));
                }
            }
        }
        CellType::Hex8 => {
            for i in 0..gp.len() {
                for j in 0..gp.len() {
                    for k in 0..gp.len() {
                        out.push(([gp[i], gp[j], gp[k]], gw[i] * gw[j] * gw[k]));
                    }
                }
            }
        }
        CellType::Tri3 | CellType::Wedge6 => {
            let tz: Vec<(f64, f64)> = if lin == CellType::Wedge6 {
                gp.iter().copied().zip(gw.iter().copied()).collect()
            } else {
                vec![(0.0, 1.0)]
            };
            for i in 0..u.len() {
                for j in 0..u.len() {
                    let r = u[i];
                    let s = u[j] * (1.0 - u[i]);
                    let w = uw[i] * uw[j] * (1.0 - u[i]);
                    for &(t, wt) in &tz {
                        out.push(([r, s, t], w * wt));
                    }
                }
            }
        }
        _ => {
            for i in 0..u.len() {
                for j in 0..u.len() {
                    for k in 0..u.len() {
                        let r = u[i];
                        let s = u[j] * (1.0 - u[i]);
                        let t = u[k] * (1.0 - u[i]) * (1.0 - u[j]);
                        let w = uw[i] * uw[j] * uw[k] * (1.0 - u[i]).powi(2) * (1.0 - u[j]);
                        out.push(([r, s, t], w));
                    }
                }
            }
        }
    }
    out
}

/// Measure (length, area or volume) of one cell by Gauss quadrature of the
/// isoparametric map (3-D: signed, negative if inverted).
pub fn cell_measure(ct: CellType, coords: &[[f64; 3]]) -> f64 {
    let n = if ct.order() == 2 { 4 } else { 2 };
    quadrature(ct, n)
        .iter()
        .map(|&(xi, w)| w * measure_density(ct, coords, xi))
        .sum()
}

/// The centroid of the reference cell.
pub fn reference_centre(ct: CellType) -> [f64; 3] {
    match ct.linear() {
        CellType::Tri3 => [1.0 / 3.0, 1.0 / 3.0, 0.0],
        CellType::Tet4 => [0.25, 0.25, 0.25],
        CellType::Wedge6 => [1.0 / 3.0, 1.0 / 3.0, 0.0],
        _ => [0.0; 3],
    }
}

/// Is `xi` inside the reference cell (with tolerance `tol`)?
pub fn inside_reference(ct: CellType, xi: [f64; 3], tol: f64) -> bool {
    let d = ct.dim();
    match ct.linear() {
        CellType::Line2 | CellType::Quad4 | CellType::Hex8 => {
            xi[..d].iter().all(|x| x.abs() <= 1.0 + tol)
        }
        CellType::Tri3 | CellType::Tet4 => {
            xi[..d].iter().all(|&x| x >= -tol) && xi[..d].iter().sum::<f64>() <= 1.0 + tol
        }
        _ => {
            xi[0] >= -tol && xi[1] >= -tol && xi[0] + xi[1] <= 1.0 + tol && xi[2].abs() <= 1.0 + tol
        }
    }
}
