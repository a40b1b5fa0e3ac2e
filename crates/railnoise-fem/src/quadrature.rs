//! Quadrature rules on the reference elements.
//!
//! * **Gauss–Legendre** on [−1, 1], any number of points (computed by Newton
//!   iteration on P_n to round-off; n points are exact to degree 2n − 1). Used
//!   for lines, as tensor products on quadrilaterals and hexahedra, in ζ on
//!   wedges, and by the radial direction of infinite elements.
//! * **Triangles**: the symmetric rules of D. A. Dunavant, "High degree
//!   efficient symmetrical Gaussian quadrature rules for the triangle",
//!   IJNME 21 (1985) 1129–1148, degrees 1, 2, 4, 5 and 6 (1, 3, 6, 7, 12
//!   points; all weights positive, all points inside). Degree 3 uses the
//!   degree-4 rule (Dunavant's degree-3 rule has a negative weight).
//! * **Tetrahedra**: P. Keast, "Moderate-degree tetrahedral quadrature
//!   formulas", CMAME 55 (1986) 339–348: the 4-point degree-2 rule, the
//!   15-point degree-5 rule (Keast #6) for degrees 3–5, and the 24-point
//!   degree-6 rule (Keast #7). These three have positive weights; Keast's
//!   5-point degree-3 and 11-point degree-4 rules have a negative weight and
//!   are not used.
//! * Degrees above the tabulated ones (triangles and tetrahedra above 6) use
//!   Stroud's collapsed (Duffy) product of Gauss–Legendre rules: exact for
//!   any degree, positive weights, more points.
//!
//! Degree convention: a simplex rule of degree d integrates every polynomial
//! of total degree ≤ d exactly; a tensor rule (quadrilateral, hexahedron)
//! integrates every monomial whose degree in *each* coordinate is ≤ d; a
//! wedge rule is exact for total degree ≤ d in (ξ, η) times degree ≤ d in ζ.

use crate::element::{CellType, Shape};
use crate::error::FemError;

/// Highest degree a [`QuadratureRule`] may be asked for.
pub const MAX_DEGREE: usize = 61;

/// Points and weights on a reference element.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadratureRule {
    shape: Shape,
    degree: usize,
    points: Vec<[f64; 3]>,
    weights: Vec<f64>,
    source: &'static str,
}

/// Gauss–Legendre points and weights on [−1, 1] with `n ≥ 1` points, exact
/// for polynomials of degree 2n − 1.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let n = n.max(1);
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // Tricomi's initial guess, then Newton on P_n.
        let mut t = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre_and_derivative(n, t);
            dp = d;
            let dt = p / d;
            t -= dt;
            if dt.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre_and_derivative(n, t);
        if d.is_finite() {
            dp = d;
        }
        let wi = 2.0 / ((1.0 - t * t) * dp * dp);
        x[i] = -t;
        x[n - 1 - i] = t;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if n % 2 == 1 {
        x[n / 2] = 0.0;
    }
    (x, w)
}

/// P_n(t) and P_n'(t) by the three-term recurrence.
fn legendre_and_derivative(n: usize, t: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, t);
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * t * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    let d = n as f64 * (t * p1 - p0) / (t * t - 1.0);
    (p1, d)
}

/// Number of Gauss points for exactness at degree `d`.
fn gauss_points_for(d: usize) -> usize {
    d / 2 + 1
}

const DUNAVANT: &str = "Dunavant (1985), IJNME 21:1129";
const KEAST: &str = "Keast (1986), CMAME 55:339";
const GAUSS: &str = "Gauss-Legendre product";
const STROUD: &str = "Stroud collapsed Gauss-Legendre product";

impl QuadratureRule {
    /// The rule of at least `degree` on `shape` (see the module docs for the
    /// degree convention).
    pub fn new(shape: Shape, degree: usize) -> Result<QuadratureRule, FemError> {
        if degree > MAX_DEGREE {
            return Err(FemError::OutOfRange {
                field: "quadrature degree".into(),
                value: degree as f64,
                allowed: format!("0..={MAX_DEGREE}"),
            });
        }
        Ok(match shape {
            Shape::Line => Self::line(degree),
            Shape::Quadrilateral => Self::tensor(shape, degree, 2),
            Shape::Hexahedron => Self::tensor(shape, degree, 3),
            Shape::Triangle => Self::triangle(degree),
            Shape::Tetrahedron => Self::tetrahedron(degree),
            Shape::Wedge => Self::wedge(degree),
        })
    }

    /// The default rule for a mass-type integrand (∫ N_i N_j) on `element`
    /// plus `extra` degrees (for coefficients or source terms).
    pub fn for_element(element: CellType, extra: usize) -> Result<QuadratureRule, FemError> {
        Self::new(element.shape(), 2 * element.order() + extra)
    }

    fn line(degree: usize) -> QuadratureRule {
        let (x, w) = gauss_legendre(gauss_points_for(degree));
        QuadratureRule {
            shape: Shape::Line,
            degree: 2 * x.len() - 1,
            points: x.iter().map(|&t| [t, 0.0, 0.0]).collect(),
            weights: w,
            source: GAUSS,
        }
    }

    fn tensor(shape: Shape, degree: usize, dim: usize) -> QuadratureRule {
        let (x, w) = gauss_legendre(gauss_points_for(degree));
        let n = x.len();
        let mut points = Vec::new();
        let mut weights = Vec::new();
        let nz = if dim == 3 { n } else { 1 };
        for k in 0..nz {
            for j in 0..n {
                for i in 0..n {
                    let z = if dim == 3 { x[k] } else { 0.0 };
                    let wz = if dim == 3 { w[k] } else { 1.0 };
                    points.push([x[i], x[j], z]);
                    weights.push(w[i] * w[j] * wz);
                }
            }
        }
        QuadratureRule {
            shape,
            degree: 2 * n - 1,
            points,
            weights,
            source: GAUSS,
        }
    }

    fn triangle(degree: usize) -> QuadratureRule {
        // Orbits in barycentric coordinates, weights normalised to area 1.
        let mut b = Orbits::default();
        let d = match degree {
            0 | 1 => {
                b.s3(1.0);
                1
            }
            2 => {
                b.s21(1.0 / 3.0, 1.0 / 6.0);
                2
            }
            3 | 4 => {
                b.s21(0.223381589678011, 0.445948490915965);
                b.s21(0.109951743655322, 0.091576213509771);
                4
            }
            5 => {
                b.s3(0.225);
                b.s21(0.132394152788506, 0.470142064105115);
                b.s21(0.125939180544827, 0.101286507323456);
                5
            }
            6 => {
                b.s21(0.116786275726379, 0.249286745170910);
                b.s21(0.050844906370207, 0.063089014491502);
                b.s111(0.082851075618374, 0.053145049844817, 0.310352451033784);
                6
            }
            _ => return Self::collapsed_triangle(degree),
        };
        let mut points = Vec::new();
        let mut weights = Vec::new();
        for (w, l) in b.0 {
            points.push([l[1], l[2], 0.0]);
            weights.push(0.5 * w);
        }
        QuadratureRule {
            shape: Shape::Triangle,
            degree: d,
            points,
            weights,
            source: DUNAVANT,
        }
    }

    fn tetrahedron(degree: usize) -> QuadratureRule {
        let mut b = Orbits4::default();
        let d = match degree {
            0 | 1 => {
                b.s4(1.0);
                1
            }
            2 => {
                b.s31(0.25, (5.0 - 5f64.sqrt()) / 20.0);
                2
            }
            3..=5 => {
                b.s4(6544.0 / 36015.0);
                b.s31(81.0 / 2240.0, 1.0 / 3.0);
                b.s31(161051.0 / 2304960.0, 1.0 / 11.0);
                b.s22(338.0 / 5145.0, 0.25 - 91f64.sqrt() / 52.0);
                5
            }
            6 => {
                b.s31(0.0399227502581679, 0.2146028712591517);
                b.s31(0.0100772110553207, 0.0406739585346113);
                b.s31(0.0553571815436544, 0.3223378901422757);
                b.s211(27.0 / 560.0, 0.0636610018750175, 0.2696723314583159);
                6
            }
            _ => return Self::collapsed_tetrahedron(degree),
        };
        let mut points = Vec::new();
        let mut weights = Vec::new();
        for (w, l) in b.0 {
            points.push([l[1], l[2], l[3]]);
            weights.push(w / 6.0);
        }
        QuadratureRule {
            shape: Shape::Tetrahedron,
            degree: d,
            points,
            weights,
            source: KEAST,
        }
    }

    fn collapsed_triangle(degree: usize) -> QuadratureRule {
        let n = gauss_points_for(degree + 1);
        let (x, w) = gauss_legendre(n);
        let mut points = Vec::new();
        let mut weights = Vec::new();
        for i in 0..n {
            let u = 0.5 * (x[i] + 1.0);
            for j in 0..n {
                let v = 0.5 * (x[j] + 1.0);
                points.push([u, v * (1.0 - u), 0.0]);
                weights.push(0.25 * w[i] * w[j] * (1.0 - u));
            }
        }
        QuadratureRule {
            shape: Shape::Triangle,
            degree,
            points,
            weights,
            source: STROUD,
        }
    }

    fn collapsed_tetrahedron(degree: usize) -> QuadratureRule {
        let n = gauss_points_for(degree + 2);
        let (x, w) = gauss_legendre(n);
        let mut points = Vec::new();
        let mut weights = Vec::new();
        for i in 0..n {
            let u = 0.5 * (x[i] + 1.0);
            for j in 0..n {
                let v = 0.5 * (x[j] + 1.0);
                for k in 0..n {
                    let t = 0.5 * (x[k] + 1.0);
                    points.push([u, v * (1.0 - u), t * (1.0 - u) * (1.0 - v)]);
                    weights.push(0.125 * w[i] * w[j] * w[k] * (1.0 - u) * (1.0 - u) * (1.0 - v));
                }
            }
        }
        QuadratureRule {
            shape: Shape::Tetrahedron,
            degree,
            points,
            weights,
            source: STROUD,
        }
    }

    fn wedge(degree: usize) -> QuadratureRule {
        let tri = Self::triangle(degree);
        let (x, w) = gauss_legendre(gauss_points_for(degree));
        let mut points = Vec::new();
        let mut weights = Vec::new();
        for k in 0..x.len() {
            for (p, wt) in tri.points.iter().zip(&tri.weights) {
                points.push([p[0], p[1], x[k]]);
                weights.push(wt * w[k]);
            }
        }
        QuadratureRule {
            shape: Shape::Wedge,
            degree: tri.degree.min(2 * x.len() - 1),
            points,
            weights,
            source: if tri.source == DUNAVANT {
                "Dunavant (1985) x Gauss-Legendre"
            } else {
                STROUD
            },
        }
    }

    /// The rule of the face `face` of `element` (degree `degree` on the face's
    /// own reference element), with its points mapped into the reference
    /// coordinates of `element`. Weights stay those of the face reference
    /// element; multiply by the surface Jacobian of the physical face.
    pub fn on_face(
        element: CellType,
        face: usize,
        degree: usize,
    ) -> Result<(CellType, QuadratureRule), FemError> {
        let face_type = element
            .face_type(face)
            .ok_or_else(|| FemError::OutOfRange {
                field: format!("face index of {element}"),
                value: face as f64,
                allowed: format!("0..{}", element.n_faces()),
            })?;
        let nodes = element.face_nodes(face).unwrap_or_default();
        let mut rule = Self::new(face_type.shape(), degree)?;
        let lin = face_type.linear();
        let nv = lin.n_nodes();
        let refs = element.reference_nodes();
        let mut n = [0.0; 4];
        for p in &mut rule.points {
            lin.shape_values(*p, &mut n);
            let mut x = [0.0; 3];
            for v in 0..nv {
                for d in 0..3 {
                    x[d] += n[v] * refs[nodes[v]][d];
                }
            }
            *p = x;
        }
        Ok((face_type, rule))
    }

    /// The reference shape.
    pub fn shape(&self) -> Shape {
        self.shape
    }
    /// Degree of exactness (see the module docs).
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// Reference coordinates of the points.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }
    /// Weights (summing to the reference measure).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// True if the rule has no points (never, for rules built here).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Literature source of the tabulated values.
    pub fn source(&self) -> &'static str {
        self.source
    }
}

/// Symmetric orbits in triangle barycentric coordinates.
#[derive(Default)]
struct Orbits(Vec<(f64, [f64; 3])>);

impl Orbits {
    fn s3(&mut self, w: f64) {
        self.0.push((w, [1.0 / 3.0; 3]));
    }
    /// The three points with two equal coordinates `b` (third 1 − 2b).
    fn s21(&mut self, w: f64, b: f64) {
        let a = 1.0 - 2.0 * b;
        for l in [[a, b, b], [b, a, b], [b, b, a]] {
            self.0.push((w, l));
        }
    }
    /// The six permutations of (a, b, 1 − a − b).
    fn s111(&mut self, w: f64, a: f64, b: f64) {
        let c = 1.0 - a - b;
        for l in [
            [a, b, c],
            [a, c, b],
            [b, a, c],
            [b, c, a],
            [c, a, b],
            [c, b, a],
        ] {
            self.0.push((w, l));
        }
    }
}

/// Symmetric orbits in tetrahedron barycentric coordinates.
#[derive(Default)]
struct Orbits4(Vec<(f64, [f64; 4])>);

impl Orbits4 {
    fn s4(&mut self, w: f64) {
        self.0.push((w, [0.25; 4]));
    }
    /// The four points (a, a, a, 1 − 3a) and permutations.
    fn s31(&mut self, w: f64, a: f64) {
        let b = 1.0 - 3.0 * a;
        for k in 0..4 {
            let mut l = [a; 4];
            l[k] = b;
            self.0.push((w, l));
        }
    }
    /// The six points (a, a, b, b), b = 1/2 − a, and permutations.
    fn s22(&mut self, w: f64, a: f64) {
        let b = 0.5 - a;
        for (i, j) in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)] {
            let mut l = [b; 4];
            l[i] = a;
            l[j] = a;
            self.0.push((w, l));
        }
    }
    /// The twelve points (a, a, b, c), c = 1 − 2a − b, and permutations.
    fn s211(&mut self, w: f64, a: f64, b: f64) {
        let c = 1.0 - 2.0 * a - b;
        for i in 0..4 {
            for j in 0..4 {
                if i == j {
                    continue;
                }
                let mut l = [a; 4];
                l[i] = b;
                l[j] = c;
                self.0.push((w, l));
            }
        }
    }
}
