//! The Lighthill volume source on the acoustic mesh, in weak form.

use std::sync::Arc;

use rayon::prelude::*;

use railnoise_core::c64;
use railnoise_fem::{
    AcousticSource, FeSpace, FeValues, FemError, QuadratureRule, SourceError, MAX_DEGREE,
};

use crate::accumulator::Tensor6;
use crate::error::LighthillError;
use crate::region::SourceRegion;

/// The acoustic cells that overlap the source region, with the quadrature points inside
/// it and their trilinear stencils into the region's cells. Built once per (acoustic mesh,
/// source region); every bin and block of a band reuses it.
pub struct SourceMapping {
    region: SourceRegion,
    cells: Vec<MappedCell>,
    degree: usize,
    n_dofs: usize,
    points: usize,
}

struct MappedCell {
    block: usize,
    element: usize,
    degree: usize,
    points: Vec<(usize, [(u32, f64); 8])>,
}

impl SourceMapping {
    /// Find the acoustic cells of `space` that overlap `region` and tabulate their quadrature
    /// points in it. The rule has `points_per_direction` Gauss points per direction
    /// (`None`: enough that the point spacing is at most the LES spacing, at least p + 1,
    /// at most 16).
    pub fn new(
        space: &FeSpace,
        region: SourceRegion,
        points_per_direction: Option<usize>,
    ) -> Result<SourceMapping, LighthillError> {
        let sup = region.support;
        let inside_box =
            |lo: [f64; 3], hi: [f64; 3]| (0..3).all(|d| hi[d] >= sup[d][0] && lo[d] <= sup[d][1]);
        let mut candidates = vec![];
        let mut h_max: f64 = 0.0;
        let mut order = 1;
        for (b, blk) in space.blocks().iter().enumerate() {
            let nn = blk.element().n_nodes();
            let mut xs = vec![[0.0; 3]; nn];
            for e in 0..blk.len() {
                space.gather_coords(blk.nodes(e), &mut xs);
                let mut lo = [f64::INFINITY; 3];
                let mut hi = [f64::NEG_INFINITY; 3];
                for x in &xs {
                    for d in 0..3 {
                        lo[d] = lo[d].min(x[d]);
                        hi[d] = hi[d].max(x[d]);
                    }
                }
                if inside_box(lo, hi) {
                    let h = (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
                    candidates.push((b, e, h));
                    h_max = h_max.max(h);
                    order = order.max(blk.element().order());
                }
            }
        }
        if candidates.is_empty() {
            return Err(LighthillError::Inconsistent {
                field: "source_region".into(),
                message: format!("no acoustic cell overlaps the source region {sup:?} m"),
            });
        }
        if let Some(n) = points_per_direction {
            crate::error::check_range("points_per_direction", n as f64, 1.0, 30.0)?;
        }
        let spacing = region.min_spacing();
        let degree_of = |h: f64| -> usize {
            let npd = points_per_direction.unwrap_or_else(|| {
                let n = if spacing.is_finite() {
                    (h / spacing).ceil() as usize + 1
                } else {
                    order + 1
                };
                n.clamp(order + 1, 16)
            });
            (2 * npd - 1).min(MAX_DEGREE)
        };
        let degree = degree_of(h_max);
        let region_ref = &region;
        let cells: Vec<MappedCell> = candidates
            .par_iter()
            .map(|&(b, e, h)| -> Result<Option<MappedCell>, FemError> {
                let degree = degree_of(h);
                let blk = &space.blocks()[b];
                let et = blk.element();
                let mut fv = FeValues::new(et, QuadratureRule::new(et.shape(), degree)?)?;
                let mut xs = vec![[0.0; 3]; et.n_nodes()];
                space.gather_coords(blk.nodes(e), &mut xs);
                fv.reinit(blk.first_index() + e, &xs)?;
                let points: Vec<_> = (0..fv.n_points())
                    .filter_map(|q| region_ref.stencil(fv.point(q)).map(|s| (q, s)))
                    .collect();
                Ok((!points.is_empty()).then_some(MappedCell {
                    block: b,
                    element: e,
                    degree,
                    points,
                }))
            })
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .flatten()
            .collect();
        let points = cells.iter().map(|c| c.points.len()).sum();
        Ok(SourceMapping {
            region,
            cells,
            degree,
            n_dofs: space.n_dofs(),
            points,
        })
    }

    /// The source region.
    pub fn region(&self) -> &SourceRegion {
        &self.region
    }

    /// Acoustic cells that carry source.
    pub fn n_cells(&self) -> usize {
        self.cells.len()
    }

    /// Quadrature points inside the source region.
    pub fn n_points(&self) -> usize {
        self.points
    }

    /// Highest degree of the quadrature rules (per cell: Gauss points spaced at most one LES
    /// cell apart).
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// D_i = ∂_j T̂_ij at the region's cell centres (second-order central differences,
    /// one-sided at the region's faces; an axis with one cell has no derivative).
    pub fn divergence(&self, t: &[Tensor6<c64>]) -> Result<Vec<[c64; 3]>, LighthillError> {
        divergence(&self.region, t)
    }

    /// The acoustic source of one bin from its tensor spectrum over the region.
    pub fn source(self: &Arc<Self>, t: &[Tensor6<c64>]) -> Result<LighthillSource, LighthillError> {
        Ok(LighthillSource {
            mapping: self.clone(),
            divergence: self.divergence(t)?,
        })
    }
}

/// D_i = Σ_j ∂_j T_ij on the region's cells.
pub fn divergence(r: &SourceRegion, t: &[Tensor6<c64>]) -> Result<Vec<[c64; 3]>, LighthillError> {
    if t.len() != r.len() {
        return Err(LighthillError::Inconsistent {
            field: "tensor spectrum".into(),
            message: format!("{} cells, the source region has {}", t.len(), r.len()),
        });
    }
    let n = r.n;
    // component of T_ij for (i, j)
    const IJ: [[usize; 3]; 3] = [[0, 3, 4], [3, 1, 5], [4, 5, 2]];
    let out = (0..r.len())
        .into_par_iter()
        .map(|q| {
            let ijk = [q % n[0], (q / n[0]) % n[1], q / (n[0] * n[1])];
            let mut d = [c64::new(0.0, 0.0); 3];
            for j in 0..3 {
                if n[j] < 2 {
                    continue;
                }
                let c = &r.centres[j];
                let i0 = ijk[j].saturating_sub(1);
                let i1 = (ijk[j] + 1).min(n[j] - 1);
                let mut a = ijk;
                a[j] = i0;
                let mut b = ijk;
                b[j] = i1;
                let (qa, qb) = (r.index(a[0], a[1], a[2]), r.index(b[0], b[1], b[2]));
                let h = c[i1] - c[i0];
                for i in 0..3 {
                    d[i] += (t[qb][IJ[i][j]] - t[qa][IJ[i][j]]) / h;
                }
            }
            d
        })
        .collect();
    Ok(out)
}

/// The Lighthill source of one DFT bin: f_a = −∫ ∂_iN_a ∂_jT̂_ij dV over the source region,
/// with ∂_jT̂_ij interpolated trilinearly from the LES cell centres to the acoustic
/// quadrature points.
pub struct LighthillSource {
    mapping: Arc<SourceMapping>,
    divergence: Vec<[c64; 3]>,
}

impl LighthillSource {
    /// A source from D_i = ∂_jT̂_ij given directly at the region's cells (for analytic tests).
    pub fn from_divergence(
        mapping: Arc<SourceMapping>,
        divergence: Vec<[c64; 3]>,
    ) -> Result<LighthillSource, LighthillError> {
        if divergence.len() != mapping.region.len() {
            return Err(LighthillError::Inconsistent {
                field: "divergence".into(),
                message: format!(
                    "{} cells, the source region has {}",
                    divergence.len(),
                    mapping.region.len()
                ),
            });
        }
        Ok(LighthillSource {
            mapping,
            divergence,
        })
    }
}

impl AcousticSource for LighthillSource {
    fn add_to_rhs(&self, _omega: f64, space: &FeSpace, rhs: &mut [c64]) -> Result<(), SourceError> {
        let m = &self.mapping;
        if space.n_dofs() != m.n_dofs || rhs.len() < m.n_dofs {
            return Err(SourceError::SizeMismatch {
                what: "Lighthill source: DOFs of the space it was mapped on".into(),
                expected: m.n_dofs,
                got: space.n_dofs().min(rhs.len()),
            });
        }
        type Tabulated = std::collections::HashMap<(usize, usize), FeValues>;
        let contributions: Vec<Vec<(usize, c64)>> =
            m.cells
                .par_iter()
                .map_init(
                    Tabulated::new,
                    |tab, cell| -> Result<Vec<(usize, c64)>, FemError> {
                        let blk = &space.blocks()[cell.block];
                        let et = blk.element();
                        let nn = et.n_nodes();
                        let fv = match tab.entry((cell.block, cell.degree)) {
                            std::collections::hash_map::Entry::Occupied(o) => o.into_mut(),
                            std::collections::hash_map::Entry::Vacant(v) => v.insert(
                                FeValues::new(et, QuadratureRule::new(et.shape(), cell.degree)?)?,
                            ),
                        };
                        let nodes = blk.nodes(cell.element);
                        let mut xs = vec![[0.0; 3]; nn];
                        space.gather_coords(nodes, &mut xs);
                        fv.reinit(blk.first_index() + cell.element, &xs)?;
                        let mut local = vec![c64::new(0.0, 0.0); nn];
                        for (q, st) in &cell.points {
                            let mut d = [c64::new(0.0, 0.0); 3];
                            for &(idx, w) in st {
                                if w != 0.0 {
                                    let v = self.divergence[idx as usize];
                                    for i in 0..3 {
                                        d[i] += v[i] * w;
                                    }
                                }
                            }
                            let jxw = fv.jxw(*q);
                            for (a, l) in local.iter_mut().enumerate() {
                                let g = fv.grad(*q, a);
                                *l -= (d[0] * g[0] + d[1] * g[1] + d[2] * g[2]) * jxw;
                            }
                        }
                        Ok(nodes.iter().map(|&n| space.dof(n, 0)).zip(local).collect())
                    },
                )
                .collect::<Result<_, _>>()?;
        for c in contributions {
            for (dof, v) in c {
                rhs[dof] += v;
            }
        }
        Ok(())
    }

    fn name(&self) -> String {
        "Lighthill volume source".into()
    }
}
