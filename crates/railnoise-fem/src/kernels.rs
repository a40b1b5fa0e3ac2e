//! Standard kernels: the Laplacian (stiffness), mass, body loads and
//! boundary mass / loads. Vector fields (`components > 1`) get the same
//! operator on every component (block diagonal).

use crate::assembly::{Cell, CellKernel, CellLoad, Face, FaceKernel, FaceLoad};
use crate::error::FemError;
use crate::sparse::Scalar;
use crate::values::{FaceValues, FeValues};

/// ∫ c ∇u·∇v dΩ.
#[derive(Debug, Clone, Copy)]
pub struct Laplace<T> {
    /// Coefficient c.
    pub coefficient: T,
}

impl<T: Scalar> CellKernel<T> for Laplace<T> {
    fn quadrature(&self, element: crate::CellType) -> Result<crate::QuadratureRule, FemError> {
        // 2(p−1) suffices on affine cells; 2p covers mildly curved ones.
        crate::QuadratureRule::for_element(element, 0)
    }
    fn matrix(&self, cell: &Cell<'_>, fv: &FeValues, ke: &mut [T]) -> Result<(), FemError> {
        let nn = fv.n_nodes();
        let nc = cell.components;
        let nl = nn * nc;
        // Symmetric: accumulate the upper triangle, mirror once.
        for q in 0..fv.n_points() {
            let w = fv.jxw(q);
            let g = fv.grads(q);
            for j in 0..nn {
                let gj = g[j];
                for i in 0..=j {
                    let s = (g[i][0] * gj[0] + g[i][1] * gj[1] + g[i][2] * gj[2]) * w;
                    for c in 0..nc {
                        ke[(i * nc + c) + (j * nc + c) * nl] += self.coefficient * s;
                    }
                }
            }
        }
        mirror_upper(ke, nl);
        Ok(())
    }
}

/// ∫ c u v dΩ.
#[derive(Debug, Clone, Copy)]
pub struct Mass<T> {
    /// Coefficient c.
    pub coefficient: T,
}

impl<T: Scalar> CellKernel<T> for Mass<T> {
    fn matrix(&self, cell: &Cell<'_>, fv: &FeValues, ke: &mut [T]) -> Result<(), FemError> {
        let nn = fv.n_nodes();
        let nc = cell.components;
        let nl = nn * nc;
        for q in 0..fv.n_points() {
            let w = fv.jxw(q);
            let n = fv.shapes(q);
            for j in 0..nn {
                let nj = n[j] * w;
                for i in 0..=j {
                    let s = n[i] * nj;
                    for c in 0..nc {
                        ke[(i * nc + c) + (j * nc + c) * nl] += self.coefficient * s;
                    }
                }
            }
        }
        mirror_upper(ke, nl);
        Ok(())
    }
}

/// ∫ f(x) v dΩ for a scalar field.
pub struct BodyLoad<F> {
    /// The source density f(x).
    pub f: F,
    /// Extra quadrature degrees above 2p for a non-polynomial f.
    pub extra_degree: usize,
}

impl<T: Scalar, F: Fn([f64; 3]) -> T + Sync> CellLoad<T> for BodyLoad<F> {
    fn quadrature(&self, element: crate::CellType) -> Result<crate::QuadratureRule, FemError> {
        crate::QuadratureRule::for_element(element, self.extra_degree)
    }
    fn vector(&self, cell: &Cell<'_>, fv: &FeValues, fe: &mut [T]) -> Result<(), FemError> {
        if cell.components != 1 {
            return Err(FemError::SizeMismatch {
                what: "components of a scalar body load".into(),
                expected: 1,
                got: cell.components,
            });
        }
        for q in 0..fv.n_points() {
            let v = (self.f)(fv.point(q)) * fv.jxw(q);
            for (i, n) in fv.shapes(q).iter().enumerate() {
                fe[i] += v * *n;
            }
        }
        Ok(())
    }
}

/// ∫_Γ c u v dΓ on a face set (Robin / impedance terms).
#[derive(Debug, Clone, Copy)]
pub struct FaceMass<T> {
    /// Coefficient c.
    pub coefficient: T,
}

impl<T: Scalar> FaceKernel<T> for FaceMass<T> {
    fn matrix(&self, face: &Face<'_>, fv: &FaceValues, ke: &mut [T]) -> Result<(), FemError> {
        let nn = fv.n_nodes();
        let nc = face.components;
        let nl = nn * nc;
        for q in 0..fv.n_points() {
            let w = fv.jxw(q);
            let n = fv.shapes(q);
            for j in 0..nn {
                let nj = n[j] * w;
                for i in 0..=j {
                    let s = n[i] * nj;
                    for c in 0..nc {
                        ke[(i * nc + c) + (j * nc + c) * nl] += self.coefficient * s;
                    }
                }
            }
        }
        mirror_upper(ke, nl);
        Ok(())
    }
}

/// ∫_Γ g(x, n) v dΓ for a scalar field (Neumann data; `n` is the unit
/// normal of the face's node order).
pub struct FaceFluxLoad<G> {
    /// The flux g(x, n).
    pub g: G,
    /// Extra quadrature degrees above 2p.
    pub extra_degree: usize,
}

impl<T: Scalar, G: Fn([f64; 3], [f64; 3]) -> T + Sync> FaceLoad<T> for FaceFluxLoad<G> {
    fn quadrature(&self, element: crate::CellType) -> Result<crate::QuadratureRule, FemError> {
        crate::QuadratureRule::for_element(element, self.extra_degree)
    }
    fn vector(&self, face: &Face<'_>, fv: &FaceValues, fe: &mut [T]) -> Result<(), FemError> {
        if face.components != 1 {
            return Err(FemError::SizeMismatch {
                what: "components of a scalar face load".into(),
                expected: 1,
                got: face.components,
            });
        }
        for q in 0..fv.n_points() {
            let v = (self.g)(fv.point(q), fv.normal(q)) * fv.jxw(q);
            for (i, n) in fv.shapes(q).iter().enumerate() {
                fe[i] += v * *n;
            }
        }
        Ok(())
    }
}

/// Copy the upper triangle of a column-major n × n matrix into the lower.
#[inline]
fn mirror_upper<T: Scalar>(ke: &mut [T], n: usize) {
    for j in 0..n {
        for i in 0..j {
            ke[j + i * n] = ke[i + j * n];
        }
    }
}
