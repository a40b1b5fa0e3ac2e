//! The source region: a box of LES cells, their centres, and the spatial taper.

use railnoise_flow::Grid;
use serde::Serialize;

use crate::error::{check_range, LighthillError};

/// A box of cells of an LES grid where the Lighthill tensor is recorded, with a
/// Tukey (cos²) taper per axis that brings the source smoothly to zero at the box faces.
///
/// A region cell is `coarsen`³ LES cells (1: the LES cells themselves); T_ij of a region
/// cell is the mean of ρ0 u_i u_j over its LES cells (a box filter of the tensor, not the
/// product of filtered velocities).
#[derive(Debug, Clone, Serialize)]
pub struct SourceRegion {
    /// First LES cell of the box per axis (0-based interior index of the LES grid).
    pub lo: [usize; 3],
    /// Region cells of the box per axis.
    pub n: [usize; 3],
    /// LES cells per region cell and axis (1: no coarsening).
    pub coarsen: usize,
    /// Region-cell centre coordinates per axis, m.
    pub centres: [Vec<f64>; 3],
    /// The LES grid's cells per axis (to index its snapshots).
    pub grid_n: [usize; 3],
    /// Extent of the region's support per axis (first to last centre; the cell faces when an
    /// axis has one cell), m.
    pub support: [[f64; 2]; 3],
    /// Tapered fraction of the length at each end, per axis (0: no taper).
    pub taper: [f64; 3],
    /// Taper weight of each cell (x fastest).
    #[serde(skip)]
    pub weights: Vec<f64>,
}

/// The Tukey weight at s ∈ [0, 1] with a cos² ramp over the fraction `alpha` at each end:
/// sin²(πs/(2α)) for s < α, 1 in the middle; 0 at both ends.
pub fn tukey(s: f64, alpha: f64) -> f64 {
    if alpha <= 0.0 {
        return 1.0;
    }
    let d = s.min(1.0 - s).max(0.0);
    if d >= alpha {
        1.0
    } else {
        (std::f64::consts::FRAC_PI_2 * d / alpha).sin().powi(2)
    }
}

impl SourceRegion {
    /// The cells of `grid` whose centres lie in the box `min..max`, tapered over the fraction
    /// `taper` (in [0, 0.5]) of the box length at each end of every axis with ≥ 3 cells.
    pub fn from_box(
        grid: &Grid,
        min: [f64; 3],
        max: [f64; 3],
        taper: f64,
    ) -> Result<SourceRegion, LighthillError> {
        SourceRegion::from_box_coarse(grid, min, max, [taper; 3], 1)
    }

    /// [`SourceRegion::from_box`] with a taper fraction per axis and region cells of
    /// `coarsen`³ LES cells (the LES cells left over at the box's upper faces are dropped).
    pub fn from_box_coarse(
        grid: &Grid,
        min: [f64; 3],
        max: [f64; 3],
        taper: [f64; 3],
        coarsen: usize,
    ) -> Result<SourceRegion, LighthillError> {
        for t in taper {
            check_range("source_region.taper", t, 0.0, 0.5)?;
        }
        check_range("source_region.coarsen", coarsen as f64, 1.0, 8.0)?;
        let gn = [grid.nx, grid.ny, grid.nz];
        let centre = |d: usize, i: usize| match d {
            0 => grid.xc(i + 1),
            1 => grid.yc(i + 1),
            _ => grid.zc(i + 1),
        };
        let mut lo = [0; 3];
        let mut n = [0; 3];
        let mut centres: [Vec<f64>; 3] = Default::default();
        let mut support = [[0.0; 2]; 3];
        for d in 0..3 {
            let idx: Vec<usize> = (0..gn[d])
                .filter(|&i| {
                    let c = centre(d, i);
                    c >= min[d] && c <= max[d]
                })
                .collect();
            let (Some(&a), Some(&b)) = (idx.first(), idx.last()) else {
                return Err(LighthillError::Inconsistent {
                    field: "source_region".into(),
                    message: format!(
                        "no LES cell centre in [{}, {}] along axis {d} (grid {:?} cells)",
                        min[d], max[d], gn
                    ),
                });
            };
            lo[d] = a;
            n[d] = (b - a + 1) / coarsen;
            if n[d] == 0 {
                return Err(LighthillError::Inconsistent {
                    field: "source_region.coarsen".into(),
                    message: format!(
                        "{} LES cells along axis {d} in [{}, {}], fewer than one region cell \
                         of {coarsen}",
                        b - a + 1,
                        min[d],
                        max[d]
                    ),
                });
            }
            centres[d] = (0..n[d])
                .map(|i| {
                    (0..coarsen)
                        .map(|k| centre(d, a + i * coarsen + k))
                        .sum::<f64>()
                        / coarsen as f64
                })
                .collect();
            support[d] = if n[d] == 1 {
                let e = a + coarsen;
                let (f0, f1) = match d {
                    0 => (grid.xf(a), grid.xf(e)),
                    1 => (grid.yf(a), grid.yf(e)),
                    _ => (grid.zf(a), grid.zf(e)),
                };
                [f0, f1]
            } else {
                [centres[d][0], centres[d][n[d] - 1]]
            };
        }
        let taper3 = std::array::from_fn(|d| if n[d] >= 3 { taper[d] } else { 0.0 });
        let mut r = SourceRegion {
            lo,
            n,
            coarsen,
            centres,
            grid_n: gn,
            support,
            taper: taper3,
            weights: vec![],
        };
        r.weights = r.taper_weights();
        Ok(r)
    }

    fn taper_weights(&self) -> Vec<f64> {
        let axis = |d: usize| -> Vec<f64> {
            let c = &self.centres[d];
            let len = self.support[d][1] - self.support[d][0];
            c.iter()
                .map(|&x| {
                    if self.n[d] < 3 {
                        1.0
                    } else {
                        tukey((x - self.support[d][0]) / len, self.taper[d])
                    }
                })
                .collect()
        };
        let (wx, wy, wz) = (axis(0), axis(1), axis(2));
        let mut w = Vec::with_capacity(self.len());
        for z in &wz {
            for y in &wy {
                for x in &wx {
                    w.push(x * y * z);
                }
            }
        }
        w
    }

    /// Cells in the region.
    pub fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// True when the region has no cells (never, once built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of region cell (a, b, c).
    #[inline]
    pub fn index(&self, a: usize, b: usize, c: usize) -> usize {
        a + self.n[0] * (b + self.n[1] * c)
    }

    /// Index in the LES snapshot arrays of the first LES cell of region cell (a, b, c).
    #[inline]
    pub fn grid_index(&self, a: usize, b: usize, c: usize) -> usize {
        let k = self.coarsen;
        (self.lo[0] + k * a)
            + self.grid_n[0] * ((self.lo[1] + k * b) + self.grid_n[1] * (self.lo[2] + k * c))
    }

    /// Centre of region cell (a, b, c), m.
    pub fn centre(&self, a: usize, b: usize, c: usize) -> [f64; 3] {
        [self.centres[0][a], self.centres[1][b], self.centres[2][c]]
    }

    /// Smallest centre spacing over the axes with ≥ 2 cells, m.
    pub fn min_spacing(&self) -> f64 {
        let mut h = f64::INFINITY;
        for d in 0..3 {
            for w in self.centres[d].windows(2) {
                h = h.min(w[1] - w[0]);
            }
        }
        h
    }

    /// Trilinear interpolation stencil at `x`: 8 (cell index, weight) pairs, or `None`
    /// outside the support box.
    pub fn stencil(&self, x: [f64; 3]) -> Option<[(u32, f64); 8]> {
        let mut lo = [0usize; 3];
        let mut w = [0.0; 3];
        for d in 0..3 {
            let [a, b] = self.support[d];
            let tol = 1e-12 * (b - a).abs().max(1e-300);
            if x[d] < a - tol || x[d] > b + tol {
                return None;
            }
            let c = &self.centres[d];
            if self.n[d] == 1 {
                lo[d] = 0;
                w[d] = 0.0;
                continue;
            }
            // last centre ≤ x (bounded so that lo + 1 exists)
            let i = c
                .partition_point(|&v| v <= x[d])
                .saturating_sub(1)
                .min(self.n[d] - 2);
            lo[d] = i;
            w[d] = ((x[d] - c[i]) / (c[i + 1] - c[i])).clamp(0.0, 1.0);
        }
        let mut out = [(0u32, 0.0); 8];
        for (corner, o) in out.iter_mut().enumerate() {
            let off = [corner & 1, (corner >> 1) & 1, (corner >> 2) & 1];
            let mut wt = 1.0;
            let mut ijk = [0usize; 3];
            for d in 0..3 {
                ijk[d] = (lo[d] + off[d]).min(self.n[d] - 1);
                wt *= if off[d] == 1 { w[d] } else { 1.0 - w[d] };
            }
            *o = (self.index(ijk[0], ijk[1], ijk[2]) as u32, wt);
        }
        Some(out)
    }
}
