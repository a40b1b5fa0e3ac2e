//! Lighthill's integral solution over rigid planes ([`ImageIntegral`]): the far-field
//! propagation of the source region's tensor spectrum without an acoustic mesh, for the
//! bands an acoustic FE domain cannot resolve.
//!
//! With e^{+iωt} and G = e^{−ikr}/(4πr) the solution of ∇²p̂ + k²p̂ = −∂_i∂_jT̂_ij in free
//! space is p̂(x) = ∫ T̂_ij ∂_i∂_jG dV; one integration by parts (the taper brings T̂ to zero
//! at the region's faces) gives
//!
//! **p̂(x) = −∫ D_i(y) ∂G/∂y_i dV = ∫ D_i (y_i − x_i) (ik + 1/r) G / r dV**, D_i = ∂_jT̂_ij,
//!
//! the same D_i as the FE mapping's ([`crate::divergence`]), integrated by the midpoint rule
//! on the region's cells (volumes from the centres' spacing). Its kernel is O(1/r²), so a
//! receiver inside the source region (the seed's V1–V9 line at 1 m is inside the default
//! region's taper) gets a bounded, first-order quadrature error, not a singular sum.
//!
//! **Rigid planes** x_d = a: the image of the flow in the plane (the mirrored velocity)
//! has T'_ij = R T R with R the reflection, so D' = R D at the mirrored point; each plane
//! doubles the images (all 2^m combinations of m planes are summed). A symmetry plane of a
//! half model is the same image.
//!
//! What this leaves out against the FE domain: the scattering and shielding by the wheel,
//! the rail and every surface that is not one of the planes.

use rayon::prelude::*;

use railnoise_core::c64;

use crate::accumulator::Tensor6;
use crate::error::LighthillError;
use crate::mapping::divergence;
use crate::region::SourceRegion;

/// A rigid (or symmetry) plane x_axis = `at`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidPlane {
    /// 0, 1 or 2 (x, y, z).
    pub axis: usize,
    /// Position of the plane along its axis, m.
    pub at: f64,
}

/// One image of the region: the axes it is mirrored in and the mirrored coordinates'
/// offsets (y'_d = 2a_d − y_d).
#[derive(Debug, Clone, Copy)]
struct Image {
    flip: [bool; 3],
    twice_at: [f64; 3],
}

/// Lighthill's integral over the source region with rigid-plane images.
#[derive(Debug, Clone)]
pub struct ImageIntegral {
    region: SourceRegion,
    volumes: Vec<f64>,
    images: Vec<Image>,
}

/// Cell widths of one axis from its centres: half the distance to each neighbour (one
/// neighbour's full spacing at the ends; `support` when the axis has one cell).
fn widths(c: &[f64], support: [f64; 2]) -> Vec<f64> {
    match c.len() {
        0 => vec![],
        1 => vec![(support[1] - support[0]).abs()],
        n => (0..n)
            .map(|i| {
                let lo = if i == 0 { c[1] - c[0] } else { c[i] - c[i - 1] };
                let hi = if i + 1 == n {
                    c[n - 1] - c[n - 2]
                } else {
                    c[i + 1] - c[i]
                };
                0.5 * (lo + hi)
            })
            .collect(),
    }
}

impl ImageIntegral {
    /// The integral over `region` with the images in `planes` (at most one per axis).
    pub fn new(region: &SourceRegion, planes: &[RigidPlane]) -> Result<Self, LighthillError> {
        let mut seen = [false; 3];
        for p in planes {
            if p.axis > 2 {
                return Err(LighthillError::OutOfRange {
                    field: "rigid plane axis".into(),
                    value: p.axis as f64,
                    allowed: "0, 1 or 2 (x, y, z)".into(),
                });
            }
            if seen[p.axis] {
                return Err(LighthillError::Inconsistent {
                    field: "rigid planes".into(),
                    message: format!("two planes normal to axis {}", p.axis),
                });
            }
            if !p.at.is_finite() {
                return Err(LighthillError::OutOfRange {
                    field: "rigid plane position".into(),
                    value: p.at,
                    allowed: "a finite coordinate, m".into(),
                });
            }
            seen[p.axis] = true;
        }
        let images = (0..1usize << planes.len())
            .map(|mask| {
                let mut im = Image {
                    flip: [false; 3],
                    twice_at: [0.0; 3],
                };
                for (b, p) in planes.iter().enumerate() {
                    if mask & (1 << b) != 0 {
                        im.flip[p.axis] = true;
                        im.twice_at[p.axis] = 2.0 * p.at;
                    }
                }
                im
            })
            .collect();
        let w: Vec<Vec<f64>> = (0..3)
            .map(|d| widths(&region.centres[d], region.support[d]))
            .collect();
        let n = region.n;
        let volumes = (0..region.len())
            .map(|q| {
                let (a, b, c) = (q % n[0], (q / n[0]) % n[1], q / (n[0] * n[1]));
                w[0][a] * w[1][b] * w[2][c]
            })
            .collect();
        Ok(ImageIntegral {
            region: region.clone(),
            volumes,
            images,
        })
    }

    /// Images summed (2^planes).
    pub fn n_images(&self) -> usize {
        self.images.len()
    }

    /// The pressure p̂ (Pa) at `receivers` of the tensor spectrum `t` (one value per region
    /// cell, tapered) at wavenumber `k` (rad/m).
    pub fn pressures(
        &self,
        t: &[Tensor6<c64>],
        k: f64,
        receivers: &[[f64; 3]],
    ) -> Result<Vec<c64>, LighthillError> {
        if !(k.is_finite() && k > 0.0) {
            return Err(LighthillError::OutOfRange {
                field: "wavenumber k".into(),
                value: k,
                allowed: "finite and > 0 rad/m".into(),
            });
        }
        let d = divergence(&self.region, t)?;
        let r = &self.region;
        let n = r.n;
        let four_pi = 4.0 * std::f64::consts::PI;
        Ok(receivers
            .par_iter()
            .map(|x| {
                let mut p = c64::new(0.0, 0.0);
                for (q, (di, &v)) in d.iter().zip(&self.volumes).enumerate() {
                    if di.iter().all(|c| c.re == 0.0 && c.im == 0.0) {
                        continue;
                    }
                    let y0 = r.centre(q % n[0], (q / n[0]) % n[1], q / (n[0] * n[1]));
                    for im in &self.images {
                        let mut s = c64::new(0.0, 0.0);
                        let mut r2 = 0.0;
                        for a in 0..3 {
                            let (y, da) = if im.flip[a] {
                                (im.twice_at[a] - y0[a], -di[a])
                            } else {
                                (y0[a], di[a])
                            };
                            let dy = y - x[a];
                            r2 += dy * dy;
                            s += da * dy;
                        }
                        if r2 == 0.0 {
                            // the cell's own centre: the O(1/r²) kernel's principal value
                            // over a symmetric cell is zero
                            continue;
                        }
                        let dist = r2.sqrt();
                        let g = c64::from_polar(1.0 / (four_pi * dist), -k * dist);
                        p += s * c64::new(1.0 / dist, k) * g * (v / dist);
                    }
                }
                p
            })
            .collect())
    }
}
