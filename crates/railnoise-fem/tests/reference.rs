//! Reference elements and quadrature: exactness on monomials, partition of
//! unity, nodal interpolation, polynomial reproduction, gradient consistency.

use approx::assert_relative_eq;
use railnoise_fem::{
    gauss_legendre, map_point, CellType, FeValues, Jacobian, QuadratureRule, Shape, MAX_NODES,
};

fn factorial(n: u32) -> f64 {
    (1..=n).map(|k| k as f64).product()
}

/// Exact ∫ x^a y^b z^c over the reference element.
fn exact_monomial(shape: Shape, e: [u32; 3]) -> f64 {
    let line = |p: u32| {
        if p % 2 == 1 {
            0.0
        } else {
            2.0 / (p as f64 + 1.0)
        }
    };
    match shape {
        Shape::Line => line(e[0]),
        Shape::Quadrilateral => line(e[0]) * line(e[1]),
        Shape::Hexahedron => line(e[0]) * line(e[1]) * line(e[2]),
        Shape::Triangle => factorial(e[0]) * factorial(e[1]) / factorial(e[0] + e[1] + 2),
        Shape::Tetrahedron => {
            factorial(e[0]) * factorial(e[1]) * factorial(e[2]) / factorial(e[0] + e[1] + e[2] + 3)
        }
        Shape::Wedge => factorial(e[0]) * factorial(e[1]) / factorial(e[0] + e[1] + 2) * line(e[2]),
    }
}

/// Monomials a rule of degree d must integrate exactly (module convention).
fn monomials(shape: Shape, d: u32) -> Vec<[u32; 3]> {
    let mut out = Vec::new();
    for a in 0..=d {
        for b in 0..=d {
            for c in 0..=d {
                let ok = match shape {
                    Shape::Line => b == 0 && c == 0,
                    Shape::Quadrilateral => c == 0,
                    Shape::Hexahedron => true,
                    Shape::Triangle => c == 0 && a + b <= d,
                    Shape::Tetrahedron => a + b + c <= d,
                    Shape::Wedge => a + b <= d,
                };
                if ok {
                    out.push([a, b, c]);
                }
            }
        }
    }
    out
}

#[test]
fn gauss_legendre_is_exact_to_degree_2n_minus_1_up_to_20_points() {
    for n in 1..=20 {
        let (x, w) = gauss_legendre(n);
        assert_eq!(x.len(), n);
        for p in 0..(2 * n) as i32 {
            let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum();
            let exact = if p % 2 == 1 {
                0.0
            } else {
                2.0 / (p as f64 + 1.0)
            };
            assert!((got - exact).abs() < 1e-14, "n={n} p={p}: {got} vs {exact}");
        }
        // and not exact at degree 2n (so the degree claim is sharp)
        if n > 8 {
            continue;
        }
        let p = 2 * n as i32;
        let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum();
        assert!((got - 2.0 / (p as f64 + 1.0)).abs() > 1e-8, "n={n}");
    }
}

#[test]
fn every_rule_integrates_every_monomial_of_its_degree() {
    let shapes = [
        Shape::Line,
        Shape::Triangle,
        Shape::Quadrilateral,
        Shape::Tetrahedron,
        Shape::Hexahedron,
        Shape::Wedge,
    ];
    for shape in shapes {
        for degree in 0..=10 {
            let rule = QuadratureRule::new(shape, degree).unwrap();
            assert!(rule.degree() >= degree, "{shape:?} {degree}");
            for e in monomials(shape, rule.degree() as u32) {
                let got: f64 = rule
                    .points()
                    .iter()
                    .zip(rule.weights())
                    .map(|(p, w)| {
                        w * p[0].powi(e[0] as i32) * p[1].powi(e[1] as i32) * p[2].powi(e[2] as i32)
                    })
                    .sum();
                let exact = exact_monomial(shape, e);
                assert!(
                    (got - exact).abs() < 2e-14 * exact.abs() + 1e-15,
                    "{shape:?} rule {degree} ({}): x^{:?}: {got:e} vs {exact:e}",
                    rule.source(),
                    e
                );
            }
        }
    }
}

#[test]
fn simplex_rules_have_positive_weights_and_interior_points() {
    for degree in 0..=12 {
        for shape in [Shape::Triangle, Shape::Tetrahedron, Shape::Wedge] {
            let rule = QuadratureRule::new(shape, degree).unwrap();
            for (p, w) in rule.points().iter().zip(rule.weights()) {
                assert!(*w > 0.0, "{shape:?} degree {degree}");
                let s = match shape {
                    Shape::Tetrahedron => p[0] + p[1] + p[2],
                    _ => p[0] + p[1],
                };
                assert!(p[0] >= 0.0 && p[1] >= 0.0 && s <= 1.0 + 1e-15);
            }
        }
    }
}

#[test]
fn tabulated_simplex_rules_are_the_cited_ones() {
    let counts = [(1, 1), (2, 3), (4, 6), (5, 7), (6, 12)];
    for (d, n) in counts {
        let r = QuadratureRule::new(Shape::Triangle, d).unwrap();
        assert_eq!(r.len(), n, "triangle degree {d}");
        assert!(r.source().contains("Dunavant"));
    }
    for (d, n) in [(1, 1), (2, 4), (5, 15), (6, 24)] {
        let r = QuadratureRule::new(Shape::Tetrahedron, d).unwrap();
        assert_eq!(r.len(), n, "tet degree {d}");
        assert!(r.source().contains("Keast"));
    }
}

#[test]
fn shape_functions_are_nodal_a_partition_of_unity_and_reproduce_polynomials() {
    for e in CellType::ALL {
        let nn = e.n_nodes();
        let refs = e.reference_nodes();
        let mut n = [0.0; MAX_NODES];
        // Kronecker property at the nodes.
        for (j, r) in refs.iter().enumerate() {
            e.shape_values(*r, &mut n);
            for i in 0..nn {
                let expect = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (n[i] - expect).abs() < 1e-14,
                    "{e}: N_{i}(node {j}) = {}",
                    n[i]
                );
            }
        }
        // Partition of unity and reproduction of the complete polynomials of
        // the element's order, at the points of a quadrature rule.
        let rule = QuadratureRule::new(e.shape(), 5).unwrap();
        let p = e.order() as i32;
        let dim = e.dim();
        for x in rule.points() {
            e.shape_values(*x, &mut n);
            let sum: f64 = n[..nn].iter().sum();
            assert_relative_eq!(sum, 1.0, epsilon = 1e-13);
            for a in 0..=p {
                for b in 0..=(p - a) {
                    for c in 0..=(p - a - b) {
                        if (dim < 2 && b > 0) || (dim < 3 && c > 0) {
                            continue;
                        }
                        let f = |y: &[f64; 3]| y[0].powi(a) * y[1].powi(b) * y[2].powi(c);
                        let interp: f64 = (0..nn).map(|i| n[i] * f(&refs[i])).sum();
                        assert!(
                            (interp - f(x)).abs() < 1e-13,
                            "{e}: x^{a} y^{b} z^{c} at {x:?}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn gradients_match_finite_differences() {
    let h = 1e-6;
    for e in CellType::ALL {
        let nn = e.n_nodes();
        let rule = QuadratureRule::new(e.shape(), 3).unwrap();
        let mut dn = [[0.0; 3]; MAX_NODES];
        let mut np = [0.0; MAX_NODES];
        let mut nm = [0.0; MAX_NODES];
        for x in rule.points() {
            e.shape_gradients(*x, &mut dn);
            let mut sum = [0.0; 3];
            for k in 0..e.dim() {
                let (mut xp, mut xm) = (*x, *x);
                xp[k] += h;
                xm[k] -= h;
                e.shape_values(xp, &mut np);
                e.shape_values(xm, &mut nm);
                for i in 0..nn {
                    let fd = (np[i] - nm[i]) / (2.0 * h);
                    assert!(
                        (fd - dn[i][k]).abs() < 1e-8,
                        "{e}: dN_{i}/dxi_{k}: {} vs {fd}",
                        dn[i][k]
                    );
                    sum[k] += dn[i][k];
                }
            }
            for s in sum {
                assert!(
                    s.abs() < 1e-12,
                    "{e}: gradients of a partition of unity sum to 0"
                );
            }
        }
    }
}

#[test]
fn faces_are_outward_and_carry_their_nodes() {
    for e in CellType::ALL.into_iter().filter(|e| e.dim() >= 2) {
        let refs = e.reference_nodes();
        let nv = e.n_corners();
        let mut centre = [0.0; 3];
        for r in &refs[..nv] {
            for d in 0..3 {
                centre[d] += r[d] / nv as f64;
            }
        }
        for f in 0..e.n_faces() {
            let ft = e.face_type(f).unwrap();
            let nodes = e.face_nodes(f).unwrap();
            assert_eq!(nodes.len(), ft.n_nodes(), "{e} face {f}");
            let coords: Vec<[f64; 3]> = nodes.iter().map(|&i| refs[i]).collect();
            // Face nodes sit where the face type's own reference nodes map.
            for (k, r) in ft.reference_nodes().iter().enumerate() {
                let x = map_point(ft.linear(), &coords[..ft.n_corners()], *r);
                for d in 0..3 {
                    assert!((x[d] - coords[k][d]).abs() < 1e-14, "{e} face {f} node {k}");
                }
            }
            // Outward: normal · (face centre − element centre) > 0.
            let mut fv = railnoise_fem::FaceValues::with_degree(ft, 0).unwrap();
            let mut c3 = coords.clone();
            if e.dim() == 2 {
                for c in &mut c3 {
                    c[2] = 0.0;
                }
            }
            fv.reinit(f, &c3).unwrap();
            let n = fv.normal(0);
            let p = fv.point(0);
            let dot: f64 = (0..3).map(|d| n[d] * (p[d] - centre[d])).sum();
            assert!(dot > 0.0, "{e} face {f} normal {n:?} points inward");
        }
    }
}

#[test]
fn element_measure_from_jacobians_on_an_affinely_distorted_element() {
    // x = A ξ + b with det A = 2.5: the element's volume is 2.5 × the reference one.
    let a = [[1.2, 0.3, 0.1], [0.2, 1.5, -0.2], [0.0, 0.4, 1.0]];
    let det_a = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for e in CellType::ALL.into_iter().filter(|e| e.dim() == 3) {
        let coords: Vec<[f64; 3]> = e
            .reference_nodes()
            .iter()
            .map(|r| {
                let mut x = [0.5, -1.0, 2.0];
                for i in 0..3 {
                    for j in 0..3 {
                        x[i] += a[i][j] * r[j];
                    }
                }
                x
            })
            .collect();
        let mut fv = FeValues::with_degree(e, 0).unwrap();
        fv.reinit(7, &coords).unwrap();
        let vol: f64 = (0..fv.n_points()).map(|q| fv.jxw(q)).sum();
        assert_relative_eq!(
            vol,
            det_a * e.shape().reference_measure(),
            max_relative = 1e-13
        );
        let j = Jacobian::at(e, &coords, [0.1, 0.2, 0.3]);
        assert_relative_eq!(j.det, det_a, max_relative = 1e-13);
        // J J⁻¹ = I
        for r in 0..3 {
            for c in 0..3 {
                let s: f64 = (0..3).map(|k| j.matrix[r][k] * j.inverse[k][c]).sum();
                assert!((s - if r == c { 1.0 } else { 0.0 }).abs() < 1e-13);
            }
        }
        // Physical gradients of x reproduce the identity: Σ x_i ∇N_i = I.
        for q in 0..fv.n_points() {
            for r in 0..3 {
                for c in 0..3 {
                    let s: f64 = (0..e.n_nodes())
                        .map(|i| coords[i][r] * fv.grad(q, i)[c])
                        .sum();
                    assert!((s - if r == c { 1.0 } else { 0.0 }).abs() < 1e-12, "{e}");
                }
            }
        }
    }
}

#[test]
fn face_rules_map_into_the_element_and_sum_to_the_face_measure() {
    for e in [
        CellType::Tet10,
        CellType::Hex27,
        CellType::Wedge15,
        CellType::Hex8,
    ] {
        for f in 0..e.n_faces() {
            let (ft, rule) = QuadratureRule::on_face(e, f, 4).unwrap();
            let sum: f64 = rule.weights().iter().sum();
            assert_relative_eq!(sum, ft.shape().reference_measure(), max_relative = 1e-14);
            // Points lie on the face: the face's vertices span them.
            let nodes = e.face_nodes(f).unwrap();
            let r = e.reference_nodes();
            for p in rule.points() {
                // For axis-aligned reference faces one coordinate is constant,
                // for the slanted tet face the barycentric sum is 1.
                let on = (0..3).any(|d| nodes.iter().all(|&n| (r[n][d] - p[d]).abs() < 1e-14))
                    || (p[0] + p[1] + p[2] - 1.0).abs() < 1e-14
                    || (p[0] + p[1] - 1.0).abs() < 1e-14;
                assert!(on, "{e} face {f}: {p:?}");
            }
        }
    }
}
