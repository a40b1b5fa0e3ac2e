//! Parallel assembly of element contributions into sparse matrices and
//! vectors on a sparsity pattern built once.
//!
//! Kernels compute one element's matrix or vector into a buffer the
//! assembler owns and zeroes; the assembler gathers coordinates and DOFs and
//! scatters into the global values without allocating per element. Work is
//! split into one contiguous range of cells per rayon thread, each summing
//! into its own copy of the value array, and the copies are added in
//! parallel at the end (memory: threads × nnz values; no locks, no unsafe).

use std::sync::Arc;

use rayon::prelude::*;

use crate::constraints::Constraints;
use crate::element::{CellType, MAX_NODES};
use crate::error::FemError;
use crate::quadrature::QuadratureRule;
use crate::space::FeSpace;
use crate::sparse::{Scalar, SparseMatrix, SparsityPattern};
use crate::values::{FaceValues, FeValues};

/// What a kernel sees of one cell.
#[derive(Debug, Clone, Copy)]
pub struct Cell<'a> {
    /// Global cell index (block by block).
    pub index: usize,
    /// Block index in the space.
    pub block: usize,
    /// Region name of the block.
    pub region: &'a str,
    /// Element type.
    pub element: CellType,
    /// Node indices.
    pub nodes: &'a [usize],
    /// Node coordinates.
    pub coords: &'a [[f64; 3]],
    /// DOFs per node.
    pub components: usize,
}

/// What a kernel sees of one boundary face.
#[derive(Debug, Clone, Copy)]
pub struct Face<'a> {
    /// Index of the face within its face set (all blocks of the set, in order).
    pub index: usize,
    /// Face set name.
    pub set: &'a str,
    /// Face element type.
    pub element: CellType,
    /// Node indices.
    pub nodes: &'a [usize],
    /// Node coordinates.
    pub coords: &'a [[f64; 3]],
    /// DOFs per node.
    pub components: usize,
}

/// An element matrix on cells. The local DOF order is node-major:
/// local DOF `k·components + c` is component `c` of the cell's node `k`;
/// `ke` is column-major, `ke[i + j·n_local]`, and arrives zeroed.
pub trait CellKernel<T: Scalar>: Sync {
    /// Quadrature for `element` (default: degree 2p, exact for a mass
    /// matrix on affine cells).
    fn quadrature(&self, element: CellType) -> Result<QuadratureRule, FemError> {
        QuadratureRule::for_element(element, 0)
    }
    /// Whether cells of `region` contribute (default: all).
    fn includes(&self, region: &str) -> bool {
        let _ = region;
        true
    }
    /// Add the element matrix into `ke`.
    fn matrix(&self, cell: &Cell<'_>, fv: &FeValues, ke: &mut [T]) -> Result<(), FemError>;
}

/// An element vector (load) on cells; `fe` arrives zeroed.
pub trait CellLoad<T: Scalar>: Sync {
    /// Quadrature for `element` (default: degree 2p + 2).
    fn quadrature(&self, element: CellType) -> Result<QuadratureRule, FemError> {
        QuadratureRule::for_element(element, 2)
    }
    /// Whether cells of `region` contribute (default: all).
    fn includes(&self, region: &str) -> bool {
        let _ = region;
        true
    }
    /// Add the element vector into `fe`.
    fn vector(&self, cell: &Cell<'_>, fv: &FeValues, fe: &mut [T]) -> Result<(), FemError>;
}

/// An element matrix on boundary faces (impedance, Robin, coupling terms).
pub trait FaceKernel<T: Scalar>: Sync {
    /// Quadrature for the face element (default: degree 2p).
    fn quadrature(&self, element: CellType) -> Result<QuadratureRule, FemError> {
        QuadratureRule::for_element(element, 0)
    }
    /// Add the face matrix into `ke` (column-major, zeroed).
    fn matrix(&self, face: &Face<'_>, fv: &FaceValues, ke: &mut [T]) -> Result<(), FemError>;
}

/// An element vector on boundary faces (Neumann data, normal velocity).
pub trait FaceLoad<T: Scalar>: Sync {
    /// Quadrature for the face element (default: degree 2p + 2).
    fn quadrature(&self, element: CellType) -> Result<QuadratureRule, FemError> {
        QuadratureRule::for_element(element, 2)
    }
    /// Add the face vector into `fe` (zeroed).
    fn vector(&self, face: &Face<'_>, fv: &FaceValues, fe: &mut [T]) -> Result<(), FemError>;
}

/// Builds the pattern once and assembles any number of matrices and vectors
/// on it.
#[derive(Debug, Clone)]
pub struct Assembler {
    pattern: Arc<SparsityPattern>,
    n_dofs: usize,
}

impl Assembler {
    /// The pattern of all cells of `space`.
    pub fn new(space: &FeSpace) -> Result<Assembler, FemError> {
        Self::build(space, 0, &[], None::<&Constraints<f64>>)
    }

    /// The pattern of all cells, plus the master–master couplings that
    /// multipoint constraints create.
    pub fn with_constraints<T: Scalar>(
        space: &FeSpace,
        constraints: &Constraints<T>,
    ) -> Result<Assembler, FemError> {
        Self::build(space, 0, &[], Some(constraints))
    }

    /// The general form: `extra_dofs` DOFs numbered after the space's own
    /// (e.g. the radial DOFs of infinite elements), `extra_elements` DOF
    /// lists whose DOFs all couple (assembled with
    /// [`Assembler::add_dof_elements`]), and optional constraints.
    pub fn build<T: Scalar>(
        space: &FeSpace,
        extra_dofs: usize,
        extra_elements: &[Vec<usize>],
        constraints: Option<&Constraints<T>>,
    ) -> Result<Assembler, FemError> {
        let n = space.n_dofs() + extra_dofs;
        let mut lists: Vec<Vec<usize>> = Vec::with_capacity(space.n_cells() + extra_elements.len());
        for b in space.blocks() {
            let nl = b.element().n_nodes() * space.components();
            for e in 0..b.len() {
                let mut d = vec![0; nl];
                space.gather_dofs(b.nodes(e), &mut d);
                lists.push(d);
            }
        }
        lists.extend(extra_elements.iter().cloned());
        if let Some(c) = constraints {
            if c.has_masters() {
                for l in &mut lists {
                    let mut extra = Vec::new();
                    for &d in l.iter() {
                        extra.extend(c.masters(d).iter().map(|&(m, _)| m));
                    }
                    if !extra.is_empty() {
                        l.extend(extra);
                        l.sort_unstable();
                        l.dedup();
                    }
                }
            }
        }
        let pattern = SparsityPattern::from_dof_lists(n, lists.iter().map(|l| l.as_slice()))?;
        Ok(Assembler {
            pattern: Arc::new(pattern),
            n_dofs: n,
        })
    }

    /// The shared pattern (analyse the solver on it once).
    pub fn pattern(&self) -> &Arc<SparsityPattern> {
        &self.pattern
    }
    /// System size.
    pub fn n_dofs(&self) -> usize {
        self.n_dofs
    }
    /// A zero matrix on the pattern.
    pub fn zero_matrix<T: Scalar>(&self) -> SparseMatrix<T> {
        SparseMatrix::zeros(self.pattern.clone())
    }

    /// Assemble Σ_cells kernel into a new matrix.
    pub fn matrix<T: Scalar, K: CellKernel<T>>(
        &self,
        space: &FeSpace,
        kernel: &K,
    ) -> Result<SparseMatrix<T>, FemError> {
        let mut m = self.zero_matrix();
        self.add_matrix(space, kernel, &mut m)?;
        Ok(m)
    }

    /// Add Σ_cells kernel into `out` (which must be on this pattern).
    pub fn add_matrix<T: Scalar, K: CellKernel<T>>(
        &self,
        space: &FeSpace,
        kernel: &K,
        out: &mut SparseMatrix<T>,
    ) -> Result<(), FemError> {
        self.check_out(out)?;
        let pattern = &self.pattern;
        let acc = for_each_cell(
            space,
            |r| kernel.includes(r),
            |et| kernel.quadrature(et),
            pattern.nnz(),
            Local::Matrix,
            |cell, fv, dofs, ke, acc| {
                kernel.matrix(cell, fv, ke)?;
                scatter_matrix(pattern, dofs, ke, acc)
            },
        )?;
        add_into(out.values_mut(), &acc);
        Ok(())
    }

    /// Assemble Σ_cells load into a new vector of length `n_dofs()`.
    pub fn vector<T: Scalar, L: CellLoad<T>>(
        &self,
        space: &FeSpace,
        load: &L,
    ) -> Result<Vec<T>, FemError> {
        let mut v = vec![T::zero(); self.n_dofs];
        self.add_vector(space, load, &mut v)?;
        Ok(v)
    }

    /// Add Σ_cells load into `out`.
    pub fn add_vector<T: Scalar, L: CellLoad<T>>(
        &self,
        space: &FeSpace,
        load: &L,
        out: &mut [T],
    ) -> Result<(), FemError> {
        self.check_len(out.len())?;
        let acc = for_each_cell(
            space,
            |r| load.includes(r),
            |et| load.quadrature(et),
            self.n_dofs,
            Local::Vector,
            |cell, fv, dofs, fe, acc| {
                load.vector(cell, fv, fe)?;
                scatter_vector(dofs, fe, acc);
                Ok(())
            },
        )?;
        add_into(out, &acc);
        Ok(())
    }

    /// Add Σ_faces of face set `set` of the kernel into `out`.
    pub fn add_face_matrix<T: Scalar, K: FaceKernel<T>>(
        &self,
        space: &FeSpace,
        set: &str,
        kernel: &K,
        out: &mut SparseMatrix<T>,
    ) -> Result<(), FemError> {
        self.check_out(out)?;
        let pattern = &self.pattern;
        let values = out.values_mut();
        for_each_face(
            space,
            set,
            |et| kernel.quadrature(et),
            Local::Matrix,
            |face, fv, dofs, ke| {
                kernel.matrix(face, fv, ke)?;
                scatter_matrix(pattern, dofs, ke, values)
            },
        )
    }

    /// Add Σ_faces of face set `set` of the load into `out` (the face loop is
    /// [`crate::add_face_vector`], which sources use without an assembler).
    pub fn add_face_vector<T: Scalar, L: FaceLoad<T>>(
        &self,
        space: &FeSpace,
        set: &str,
        load: &L,
        out: &mut [T],
    ) -> Result<(), FemError> {
        self.check_len(out.len())?;
        add_face_vector(space, set, load, out)
    }

    /// Add general element matrices given by DOF lists (infinite elements,
    /// discrete springs, coupling blocks): `f(k, ke)` fills the column-major
    /// matrix of list `k` (`ke` zeroed, size len²). The couplings must be in
    /// the pattern (pass the lists to [`Assembler::build`]).
    pub fn add_dof_elements<T: Scalar>(
        &self,
        lists: &[Vec<usize>],
        f: impl Fn(usize, &mut [T]) -> Result<(), FemError> + Sync,
        out: &mut SparseMatrix<T>,
    ) -> Result<(), FemError> {
        self.check_out(out)?;
        let items: Vec<(usize, usize)> = (0..lists.len()).map(|k| (0, k)).collect();
        let pattern = &self.pattern;
        let acc = parallel_sum(pattern.nnz(), &items, |chunk, acc| {
            let mut ke: Vec<T> = Vec::new();
            for &(_, k) in chunk {
                let d = &lists[k];
                ke.clear();
                ke.resize(d.len() * d.len(), T::zero());
                f(k, &mut ke)?;
                scatter_matrix(pattern, d, &ke, acc)?;
            }
            Ok(())
        })?;
        add_into(out.values_mut(), &acc);
        Ok(())
    }

    fn check_out<T: Scalar>(&self, out: &SparseMatrix<T>) -> Result<(), FemError> {
        if !Arc::ptr_eq(out.pattern(), &self.pattern) && **out.pattern() != *self.pattern {
            return Err(FemError::PatternMismatch {
                reason: "the output matrix is not on this assembler's pattern".into(),
            });
        }
        Ok(())
    }
    fn check_len(&self, len: usize) -> Result<(), FemError> {
        if len != self.n_dofs {
            return Err(FemError::SizeMismatch {
                what: "assembled vector".into(),
                expected: self.n_dofs,
                got: len,
            });
        }
        Ok(())
    }
}

/// The local array an element fills: a column-major matrix (nl²) or a vector (nl).
#[derive(Clone, Copy)]
pub(crate) enum Local {
    Matrix,
    Vector,
}

impl Local {
    fn len(self, nl: usize) -> usize {
        match self {
            Local::Matrix => nl * nl,
            Local::Vector => nl,
        }
    }
}

/// The cell loop of the assembler: the cells of the regions `include` accepts,
/// one contiguous range per rayon thread (see [`parallel_sum`]). Per cell it
/// gathers coordinates and DOFs, re-initialises the block's [`FeValues`] (quadrature
/// `rule`), zeroes the local array and calls `visit(cell, values, dofs, local, acc)`,
/// which adds into the thread's accumulator of length `len`. Returns the sum of
/// the accumulators. No allocation per cell.
fn for_each_cell<T: Scalar>(
    space: &FeSpace,
    include: impl Fn(&str) -> bool,
    rule: impl Fn(CellType) -> Result<QuadratureRule, FemError>,
    len: usize,
    local: Local,
    visit: impl Fn(&Cell<'_>, &FeValues, &[usize], &mut [T], &mut [T]) -> Result<(), FemError> + Sync,
) -> Result<Vec<T>, FemError> {
    let nc = space.components();
    let items = cell_items(space, include);
    let rules = block_rules(space, rule)?;
    parallel_sum(len, &items, |chunk, acc| {
        let mut fvs: Vec<Option<FeValues>> = vec![None; space.blocks().len()];
        let mut coords = [[0.0; 3]; MAX_NODES];
        let mut dofs = vec![0usize; MAX_NODES * nc];
        let mut buf = vec![T::zero(); local.len(MAX_NODES * nc)];
        for &(b, e) in chunk {
            let block = &space.blocks()[b];
            let et = block.element();
            let nodes = block.nodes(e);
            let nn = nodes.len();
            let nl = nn * nc;
            let index = block.first_index() + e;
            space.gather_coords(nodes, &mut coords[..nn]);
            space.gather_dofs(nodes, &mut dofs[..nl]);
            if fvs[b].is_none() {
                fvs[b] = Some(FeValues::new(et, rules[b].clone())?);
            }
            let Some(fv) = fvs[b].as_mut() else {
                continue;
            };
            fv.reinit(index, &coords[..nn])?;
            let cell = Cell {
                index,
                block: b,
                region: block.region(),
                element: et,
                nodes,
                coords: &coords[..nn],
                components: nc,
            };
            let buf = &mut buf[..local.len(nl)];
            buf.iter_mut().for_each(|v| *v = T::zero());
            visit(&cell, fv, &dofs[..nl], buf, acc)?;
        }
        Ok(())
    })
}

/// Add Σ over the faces of face set `set` of `load`'s face vectors into `rhs`, at the
/// entries of the space's DOFs (`rhs` may be longer: infinite-element DOFs follow the
/// space's). The one face loop: [`crate::Assembler::add_face_vector`] and every
/// face-integrated [`crate::AcousticSource`] (a vibrating surface) use it, so a source writes
/// only its integrand as a [`FaceLoad`].
pub fn add_face_vector<T: Scalar, L: FaceLoad<T>>(
    space: &FeSpace,
    set: &str,
    load: &L,
    rhs: &mut [T],
) -> Result<(), FemError> {
    if rhs.len() < space.n_dofs() {
        return Err(FemError::SizeMismatch {
            what: format!("right-hand side of face set {set:?}"),
            expected: space.n_dofs(),
            got: rhs.len(),
        });
    }
    for_each_face(
        space,
        set,
        |et| load.quadrature(et),
        Local::Vector,
        |face, fv, dofs, fe| {
            load.vector(face, fv, fe)?;
            scatter_vector(dofs, fe, rhs);
            Ok(())
        },
    )
}

/// The face loop of the assembler over face set `set` (in order, sequential):
/// per face it gathers coordinates and DOFs, re-initialises the block's
/// [`FaceValues`] (quadrature `rule`), zeroes the local array and calls
/// `visit(face, values, dofs, local)`.
pub(crate) fn for_each_face<T: Scalar>(
    space: &FeSpace,
    set: &str,
    rule: impl Fn(CellType) -> Result<QuadratureRule, FemError>,
    local: Local,
    mut visit: impl FnMut(&Face<'_>, &FaceValues, &[usize], &mut [T]) -> Result<(), FemError>,
) -> Result<(), FemError> {
    let nc = space.components();
    let blocks = space.face_set(set)?;
    let mut index = 0;
    let mut coords = [[0.0; 3]; MAX_NODES];
    let mut dofs = vec![0usize; MAX_NODES * nc];
    let mut buf = vec![T::zero(); local.len(MAX_NODES * nc)];
    for fb in blocks {
        let et = fb.element();
        let mut fv = FaceValues::new(et, rule(et)?)?;
        for f in 0..fb.len() {
            let nodes = fb.nodes(f);
            let nn = nodes.len();
            let nl = nn * nc;
            space.gather_coords(nodes, &mut coords[..nn]);
            space.gather_dofs(nodes, &mut dofs[..nl]);
            fv.reinit(index, &coords[..nn])?;
            let face = Face {
                index,
                set,
                element: et,
                nodes,
                coords: &coords[..nn],
                components: nc,
            };
            let buf = &mut buf[..local.len(nl)];
            buf.iter_mut().for_each(|v| *v = T::zero());
            visit(&face, &fv, &dofs[..nl], buf)?;
            index += 1;
        }
    }
    Ok(())
}

/// Add a local vector into the global one.
#[inline]
pub(crate) fn scatter_vector<T: Scalar>(dofs: &[usize], fe: &[T], out: &mut [T]) {
    for (k, &d) in dofs.iter().enumerate() {
        out[d] += fe[k];
    }
}

fn cell_items(space: &FeSpace, include: impl Fn(&str) -> bool) -> Vec<(usize, usize)> {
    let mut items = Vec::with_capacity(space.n_cells());
    for (b, block) in space.blocks().iter().enumerate() {
        if include(block.region()) {
            items.extend((0..block.len()).map(|e| (b, e)));
        }
    }
    items
}

fn block_rules(
    space: &FeSpace,
    rule: impl Fn(CellType) -> Result<QuadratureRule, FemError>,
) -> Result<Vec<QuadratureRule>, FemError> {
    space.blocks().iter().map(|b| rule(b.element())).collect()
}

/// Scatter a column-major local matrix into CSC values.
#[inline]
fn scatter_matrix<T: Scalar>(
    pattern: &SparsityPattern,
    dofs: &[usize],
    ke: &[T],
    values: &mut [T],
) -> Result<(), FemError> {
    let nl = dofs.len();
    let cp = pattern.col_ptr();
    let ri = pattern.row_idx();
    for (j, &gj) in dofs.iter().enumerate() {
        let start = cp[gj];
        let rows = &ri[start..cp[gj + 1]];
        for (i, &gi) in dofs.iter().enumerate() {
            let v = ke[i + j * nl];
            if v == T::zero() {
                continue;
            }
            match rows.binary_search(&gi) {
                Ok(k) => values[start + k] += v,
                Err(_) => {
                    return Err(FemError::PatternMismatch {
                        reason: format!("entry ({gi}, {gj}) is not in the sparsity pattern"),
                    })
                }
            }
        }
    }
    Ok(())
}

/// Run `work` on one contiguous chunk of `items` per thread, each into its
/// own zeroed array of `len`, and return the sum.
fn parallel_sum<T: Scalar>(
    len: usize,
    items: &[(usize, usize)],
    work: impl Fn(&[(usize, usize)], &mut [T]) -> Result<(), FemError> + Sync,
) -> Result<Vec<T>, FemError> {
    let threads = rayon::current_num_threads().max(1);
    let n_chunks = threads.min(items.len().div_ceil(64)).max(1);
    let size = items.len().div_ceil(n_chunks).max(1);
    let parts: Vec<Result<Vec<T>, FemError>> = items
        .par_chunks(size)
        .map(|chunk| {
            let mut acc = vec![T::zero(); len];
            work(chunk, &mut acc)?;
            Ok(acc)
        })
        .collect();
    let mut parts = parts.into_iter().collect::<Result<Vec<_>, _>>()?;
    let Some(mut total) = parts.pop() else {
        return Ok(vec![T::zero(); len]);
    };
    if !parts.is_empty() {
        const CHUNK: usize = 1 << 15;
        total
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(k, out)| {
                let s = k * CHUNK;
                let m = out.len();
                for p in &parts {
                    for (o, v) in out.iter_mut().zip(&p[s..s + m]) {
                        *o += *v;
                    }
                }
            });
    }
    Ok(total)
}

fn add_into<T: Scalar>(out: &mut [T], acc: &[T]) {
    out.par_iter_mut()
        .zip(acc.par_iter())
        .for_each(|(o, a)| *o += *a);
}
