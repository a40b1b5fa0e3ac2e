//! Point location with an R-tree (rstar), local coordinates by Newton inversion of the
//! isoparametric map, interpolation of nodal fields, and surface-to-surface transfer for
//! non-conforming structure–air coupling.

use rayon::prelude::*;
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};

use crate::cell::CellType;
use crate::error::MeshError;
use crate::mesh::Mesh;
use crate::shape;

type Entry = GeomWithData<Rectangle<[f64; 3]>, usize>;

/// Where a point lies: the cell, its local coordinates and the image point.
#[derive(Debug, Clone, PartialEq)]
pub struct Location {
    /// Index of the cell in the locator (the global cell index for [`PointLocator::new`]).
    pub cell: usize,
    /// Cell type.
    pub cell_type: CellType,
    /// Local (reference) coordinates.
    pub local: [f64; 3],
    /// x(local): the point itself when inside, its projection for [`PointLocator::closest`].
    pub point: [f64; 3],
    /// Distance from the query point to `point`, m.
    pub distance: f64,
}

/// A spatial index over the cells of a mesh (its region cells or some face sets).
#[derive(Debug, Clone)]
pub struct PointLocator {
    nodes: Vec<[f64; 3]>,
    cells: Vec<(CellType, Vec<usize>)>,
    tree: RTree<Entry>,
    scale: f64,
}

fn envelope(coords: &[[f64; 3]], pad: f64) -> Rectangle<[f64; 3]> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in coords {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    // curved quadratic cells bulge beyond their nodes only slightly; pad a little
    let d = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max) * pad;
    Rectangle::from_corners(
        [lo[0] - d, lo[1] - d, lo[2] - d],
        [hi[0] + d, hi[1] + d, hi[2] + d],
    )
}

impl PointLocator {
    /// Index every region cell of `mesh` (global cell order).
    pub fn new(mesh: &Mesh) -> Result<Self, MeshError> {
        mesh.check()?;
        let cells: Vec<(CellType, Vec<usize>)> = mesh
            .cells()
            .map(|c| (c.cell_type, c.nodes.to_vec()))
            .collect();
        Ok(Self::build(mesh.nodes.clone(), cells))
    }

    /// Index the faces of the named face sets (surface cells), in face-set, block and face order.
    pub fn for_face_sets(mesh: &Mesh, names: &[&str]) -> Result<Self, MeshError> {
        mesh.check()?;
        let mut cells = Vec::new();
        for n in names {
            for b in &mesh.face_set(n)?.blocks {
                for c in b.cells() {
                    cells.push((b.cell_type, c.to_vec()));
                }
            }
        }
        Ok(Self::build(mesh.nodes.clone(), cells))
    }

    /// Index arbitrary cells over `nodes` (e.g. the cells of an FE space whose nodes are not a
    /// [`Mesh`]'s); the cells keep the given order. A node index outside `nodes` or a cell with
    /// the wrong node count is an error.
    pub fn from_cells(
        nodes: Vec<[f64; 3]>,
        cells: Vec<(CellType, Vec<usize>)>,
    ) -> Result<Self, MeshError> {
        for (i, (ct, c)) in cells.iter().enumerate() {
            if c.len() != ct.n_nodes() {
                return Err(MeshError::OutOfRange {
                    field: format!("node count of a {ct} cell"),
                    value: c.len() as f64,
                    allowed: format!("{}", ct.n_nodes()),
                });
            }
            if let Some(&bad) = c.iter().find(|&&n| n >= nodes.len()) {
                return Err(MeshError::NodeIndexOutOfRange {
                    block: "located cells".into(),
                    cell: i,
                    node: bad,
                    n_nodes: nodes.len(),
                });
            }
        }
        Ok(Self::build(nodes, cells))
    }

    fn build(nodes: Vec<[f64; 3]>, cells: Vec<(CellType, Vec<usize>)>) -> Self {
        let entries: Vec<Entry> = cells
            .par_iter()
            .enumerate()
            .map(|(i, (_, c))| {
                let coords: Vec<[f64; 3]> = c.iter().map(|&n| nodes[n]).collect();
                GeomWithData::new(envelope(&coords, 0.05), i)
            })
            .collect();
        let (lo, hi) = bbox(&nodes);
        let scale = shape::norm(shape::sub(hi, lo)).max(1e-300);
        PointLocator {
            nodes,
            cells,
            tree: RTree::bulk_load(entries),
            scale,
        }
    }

    /// Number of indexed cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Is the index empty?
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The nodal coordinates of `cell`, on the stack (no allocation in the search loops).
    fn coords(&self, cell: usize) -> ([[f64; 3]; shape::MAX_NODES], usize) {
        let mut xs = [[0.0; 3]; shape::MAX_NODES];
        let c = &self.cells[cell].1;
        for (x, &n) in xs.iter_mut().zip(c) {
            *x = self.nodes[n];
        }
        (xs, c.len().min(shape::MAX_NODES))
    }

    /// The cell containing `p` (relative tolerance 1e-9 on the reference cell), with its
    /// local coordinates; `None` if `p` is outside the mesh or not finite.
    pub fn locate(&self, p: [f64; 3]) -> Option<Location> {
        if p.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let env = AABB::from_point(p);
        let mut best: Option<Location> = None;
        for e in self.tree.locate_in_envelope_intersecting(&env) {
            let i = e.data;
            let ct = self.cells[i].0;
            let (xs, n) = self.coords(i);
            let (xi, x) = invert(ct, &xs[..n], p, false);
            let d = shape::norm(shape::sub(x, p));
            if d <= 1e-9 * self.scale && shape::inside_reference(ct, xi, 1e-9) {
                let loc = Location {
                    cell: i,
                    cell_type: ct,
                    local: xi,
                    point: x,
                    distance: d,
                };
                // prefer the lowest cell index on shared faces, for determinism
                if best.as_ref().is_none_or(|b| i < b.cell) {
                    best = Some(loc);
                }
            }
        }
        best
    }

    /// The closest point to `p` on the indexed cells (for surfaces): cell, local
    /// coordinates of the projection, and the distance. `None` for an empty index.
    pub fn closest(&self, p: [f64; 3]) -> Option<Location> {
        if p.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let mut best: Option<Location> = None;
        for (e, d2) in self.tree.nearest_neighbor_iter_with_distance_2(&p) {
            if let Some(b) = &best {
                if d2.sqrt() > b.distance {
                    break;
                }
            }
            let i = e.data;
            let ct = self.cells[i].0;
            let (xs, n) = self.coords(i);
            let (xi, x) = invert(ct, &xs[..n], p, true);
            let d = shape::norm(shape::sub(x, p));
            if best
                .as_ref()
                .is_none_or(|b| d < b.distance - 1e-15 * self.scale)
            {
                best = Some(Location {
                    cell: i,
                    cell_type: ct,
                    local: xi,
                    point: x,
                    distance: d,
                });
            }
        }
        best
    }

    /// Interpolation weights (node, N_i) of a location.
    pub fn weights(&self, loc: &Location) -> Vec<(usize, f64)> {
        let s = shape::shape(loc.cell_type, loc.local);
        self.cells[loc.cell]
            .1
            .iter()
            .enumerate()
            .map(|(i, &n)| (n, s.values[i]))
            .collect()
    }

    /// Interpolate a nodal field (f64, c64, ...) at a location.
    pub fn interpolate<T>(&self, loc: &Location, field: &[T]) -> Result<T, MeshError>
    where
        T: Copy + Default + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
    {
        if field.len() != self.nodes.len() {
            return Err(MeshError::FieldLength {
                name: "interpolated field".into(),
                expected: self.nodes.len(),
                got: field.len(),
                per: "node".into(),
            });
        }
        Ok(self
            .weights(loc)
            .into_iter()
            .fold(T::default(), |acc, (n, w)| acc + field[n] * w))
    }
}

/// The nearest of a cloud of sample points (the cell centres of a finite-volume mesh, the
/// points of a VTU file): the same R-tree as [`PointLocator`], for samples without cells.
/// Building is O(N log N), each query O(log N).
#[derive(Debug)]
pub struct PointCloudLocator {
    tree: RTree<GeomWithData<[f64; 3], usize>>,
    len: usize,
}

impl PointCloudLocator {
    /// Index `points` (their order is the index returned by [`Self::nearest`]).
    pub fn new(points: &[[f64; 3]]) -> Result<Self, MeshError> {
        if let Some((node, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| p.iter().any(|x| !x.is_finite()))
        {
            return Err(MeshError::NonFiniteNode { node, coords: *p });
        }
        let entries = points
            .iter()
            .enumerate()
            .map(|(i, p)| GeomWithData::new(*p, i))
            .collect();
        Ok(PointCloudLocator {
            tree: RTree::bulk_load(entries),
            len: points.len(),
        })
    }

    /// Number of indexed points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Is the index empty?
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The index of the point nearest to `p` and its distance; `None` for an empty index
    /// or a non-finite `p`.
    pub fn nearest(&self, p: [f64; 3]) -> Option<(usize, f64)> {
        if p.iter().any(|x| !x.is_finite()) {
            return None;
        }
        self.tree
            .nearest_neighbor_iter_with_distance_2(&p)
            .next()
            .map(|(e, d2)| (e.data, d2.sqrt()))
    }
}

fn bbox(nodes: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in nodes {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if nodes.is_empty() {
        ([0.0; 3], [0.0; 3])
    } else {
        (lo, hi)
    }
}

/// Clamp local coordinates into the reference cell.
fn clamp(ct: CellType, xi: &mut [f64; 3]) {
    let d = ct.dim();
    match ct.linear() {
        CellType::Line2 | CellType::Quad4 | CellType::Hex8 => {
            for x in xi.iter_mut().take(d) {
                *x = x.clamp(-1.0, 1.0);
            }
        }
        CellType::Tri3 | CellType::Tet4 => {
            for x in xi.iter_mut().take(d) {
                *x = x.max(0.0);
            }
            let s: f64 = xi[..d].iter().sum();
            if s > 1.0 {
                for x in xi.iter_mut().take(d) {
                    *x /= s;
                }
            }
        }
        _ => {
            xi[0] = xi[0].max(0.0);
            xi[1] = xi[1].max(0.0);
            let s = xi[0] + xi[1];
            if s > 1.0 {
                xi[0] /= s;
                xi[1] /= s;
            }
            xi[2] = xi[2].clamp(-1.0, 1.0);
        }
    }
}

/// Gauss–Newton inversion x(ξ) = p; `project` keeps ξ in the reference cell (closest
/// point). Returns (ξ, x(ξ)).
fn invert(ct: CellType, coords: &[[f64; 3]], p: [f64; 3], project: bool) -> ([f64; 3], [f64; 3]) {
    let d = ct.dim();
    let mut xi = shape::reference_centre(ct);
    let (mut x, mut j) = shape::map_and_jacobian(ct, coords, xi);
    for _ in 0..30 {
        let r = shape::sub(p, x);
        // normal equations (JᵀJ) δ = Jᵀ r, d ≤ 3
        let mut a = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for m in 0..d {
            b[m] = shape::dot(j[m], r);
            for n in 0..d {
                a[m][n] = shape::dot(j[m], j[n]);
            }
        }
        let Some(delta) = solve(a, b, d) else {
            break;
        };
        let mut next = xi;
        for k in 0..d {
            next[k] += delta[k];
        }
        // keep far-away iterates bounded: the answer is then "outside" anyway
        for v in next.iter_mut() {
            *v = v.clamp(-3.0, 3.0);
        }
        if project {
            clamp(ct, &mut next);
        }
        let step: f64 = (0..d).map(|k| (next[k] - xi[k]).abs()).fold(0.0, f64::max);
        xi = next;
        (x, j) = shape::map_and_jacobian(ct, coords, xi);
        if step < 1e-13 {
            break;
        }
    }
    (xi, x)
}

fn solve(a: [[f64; 3]; 3], b: [f64; 3], d: usize) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| match d {
        1 => m[0][0],
        2 => m[0][0] * m[1][1] - m[0][1] * m[1][0],
        _ => {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        }
    };
    let dd = det(&a);
    if dd.abs() < 1e-300 || !dd.is_finite() {
        return None;
    }
    let mut out = [0.0; 3];
    for k in 0..d {
        let mut m = a;
        for r in 0..d {
            m[r][k] = b[r];
        }
        out[k] = det(&m) / dd;
    }
    Some(out)
}

/// A linear map from nodal values on a source surface to values at target points
/// (closest-point interpolation): build once, apply at every frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Transfer {
    /// For each target point, (source node, weight) pairs.
    pub rows: Vec<Vec<(usize, f64)>>,
    /// Distance from each target point to the source surface, m (a gap check).
    pub gaps: Vec<f64>,
    n_source: usize,
}

impl Transfer {
    /// Transfer from the face sets `source_sets` of `source` to the points `targets`.
    pub fn to_points(
        source: &Mesh,
        source_sets: &[&str],
        targets: &[[f64; 3]],
    ) -> Result<Self, MeshError> {
        let loc = PointLocator::for_face_sets(source, source_sets)?;
        if loc.is_empty() {
            return Err(MeshError::Unsupported {
                operation: "surface transfer".into(),
                message: format!("face sets {source_sets:?} have no faces"),
            });
        }
        let found: Vec<(Vec<(usize, f64)>, f64)> = targets
            .par_iter()
            .map(|&p| match loc.closest(p) {
                Some(l) => (loc.weights(&l), l.distance),
                None => (Vec::new(), f64::INFINITY),
            })
            .collect();
        let (rows, gaps) = found.into_iter().unzip();
        Ok(Transfer {
            rows,
            gaps,
            n_source: source.n_nodes(),
        })
    }

    /// Transfer from the face sets `source_sets` of `source` to the nodes of the face sets
    /// `target_sets` of `target` (one row per target mesh node; rows of nodes off the
    /// target sets are empty).
    pub fn between_surfaces(
        source: &Mesh,
        source_sets: &[&str],
        target: &Mesh,
        target_sets: &[&str],
    ) -> Result<Self, MeshError> {
        let mut on = vec![false; target.n_nodes()];
        for n in target_sets {
            for b in &target.face_set(n)?.blocks {
                for &k in &b.connectivity {
                    if let Some(o) = on.get_mut(k) {
                        *o = true;
                    }
                }
            }
        }
        let idx: Vec<usize> = (0..on.len()).filter(|&i| on[i]).collect();
        let pts: Vec<[f64; 3]> = idx.iter().map(|&i| target.nodes[i]).collect();
        let part = Transfer::to_points(source, source_sets, &pts)?;
        let mut rows = vec![Vec::new(); target.n_nodes()];
        let mut gaps = vec![f64::NAN; target.n_nodes()];
        for (k, &i) in idx.iter().enumerate() {
            rows[i] = part.rows[k].clone();
            gaps[i] = part.gaps[k];
        }
        Ok(Transfer {
            rows,
            gaps,
            n_source: source.n_nodes(),
        })
    }

    /// Apply to a source nodal field (f64, c64, ...).
    pub fn apply<T>(&self, source_field: &[T]) -> Result<Vec<T>, MeshError>
    where
        T: Copy
            + Default
            + Send
            + Sync
            + std::ops::Add<Output = T>
            + std::ops::Mul<f64, Output = T>,
    {
        if source_field.len() != self.n_source {
            return Err(MeshError::FieldLength {
                name: "transferred field".into(),
                expected: self.n_source,
                got: source_field.len(),
                per: "source node".into(),
            });
        }
        Ok(self
            .rows
            .par_iter()
            .map(|row| {
                row.iter()
                    .fold(T::default(), |acc, &(n, w)| acc + source_field[n] * w)
            })
            .collect())
    }
}
