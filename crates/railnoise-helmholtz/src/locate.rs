//! Point location in the FE space: the workspace's one locator,
//! [`railnoise_mesh::PointLocator`] (an R-tree of cell boxes, then Newton inversion of the
//! isoparametric map), over the space's 3-D cells, with interpolation and gradients of the
//! FE pressure by fem's elements.
//!
//! A point on a curved boundary may fall a hair outside every cell's isoparametric image
//! (the P2 faces are curved, the receiver is placed on the exact surface): such a point is
//! accepted in the closest cell when it lies within 10⁻⁶ of that cell's size.

use railnoise_core::c64;
use railnoise_fem::{FeSpace, Jacobian, MAX_NODES};

use crate::error::HelmholtzError;

/// Accepted distance outside a curved cell, relative to the cell's size.
const BOUNDARY_TOLERANCE: f64 = 1e-6;

/// Finds the cell (block, index in block) and reference coordinates of a point in an
/// [`FeSpace`].
#[derive(Debug, Clone)]
pub struct PointLocator {
    inner: railnoise_mesh::PointLocator,
    /// Locator cell → (block, cell in block, cell size in m).
    cells: Vec<(u32, u32, f64)>,
}

impl PointLocator {
    /// Index the 3-D cells of `space`.
    pub fn new(space: &FeSpace) -> Result<Self, HelmholtzError> {
        let nodes = space.nodes();
        let mut cells = Vec::new();
        let mut index = Vec::new();
        for (bi, b) in space.blocks().iter().enumerate() {
            let ct = b.element();
            if ct.dim() != 3 {
                continue;
            }
            for e in 0..b.len() {
                let c = b.nodes(e);
                let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                for &i in c {
                    for d in 0..3 {
                        lo[d] = lo[d].min(nodes[i][d]);
                        hi[d] = hi[d].max(nodes[i][d]);
                    }
                }
                let size = (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
                index.push((bi as u32, e as u32, size));
                cells.push((ct, c.to_vec()));
            }
        }
        let inner = railnoise_mesh::PointLocator::from_cells(nodes.to_vec(), cells)?;
        Ok(PointLocator {
            inner,
            cells: index,
        })
    }

    /// The cell (block, index in block) and reference coordinates of `x`, if inside the mesh
    /// (or within 10⁻⁶ of the cell size of a curved boundary cell).
    pub fn locate(&self, _space: &FeSpace, x: [f64; 3]) -> Option<((usize, usize), [f64; 3])> {
        let loc = match self.inner.locate(x) {
            Some(l) => l,
            None => {
                let l = self.inner.closest(x)?;
                let size = self.cells.get(l.cell)?.2;
                if l.distance > BOUNDARY_TOLERANCE * size {
                    return None;
                }
                l
            }
        };
        let &(b, e, _) = self.cells.get(loc.cell)?;
        Some(((b as usize, e as usize), loc.local))
    }

    /// Σ N_i(ξ) u_i in cell `cell`.
    pub fn interpolate(
        &self,
        space: &FeSpace,
        cell: (usize, usize),
        xi: [f64; 3],
        u: &[c64],
    ) -> c64 {
        let blk = &space.blocks()[cell.0];
        let et = blk.element();
        let mut n = [0.0; MAX_NODES];
        et.shape_values(xi, &mut n[..et.n_nodes()]);
        blk.nodes(cell.1)
            .iter()
            .zip(&n)
            .map(|(&i, &v)| u[space.dof(i, 0)] * v)
            .sum()
    }

    /// ∇(Σ N_i u_i) at ξ in cell `cell`.
    pub fn gradient(
        &self,
        space: &FeSpace,
        cell: (usize, usize),
        xi: [f64; 3],
        u: &[c64],
    ) -> [c64; 3] {
        let blk = &space.blocks()[cell.0];
        let et = blk.element();
        let nn = et.n_nodes();
        let mut dn = [[0.0; 3]; MAX_NODES];
        et.shape_gradients(xi, &mut dn[..nn]);
        let mut xs = [[0.0; 3]; MAX_NODES];
        for (a, &i) in blk.nodes(cell.1).iter().enumerate() {
            xs[a] = space.nodes()[i];
        }
        let jac = Jacobian::from_gradients(3, &xs[..nn], &dn[..nn]);
        let mut g = [c64::new(0.0, 0.0); 3];
        for (a, &i) in blk.nodes(cell.1).iter().enumerate() {
            for d in 0..3 {
                let pg = jac.inverse[0][d] * dn[a][0]
                    + jac.inverse[1][d] * dn[a][1]
                    + jac.inverse[2][d] * dn[a][2];
                g[d] += u[space.dof(i, 0)] * pg;
            }
        }
        g
    }
}
