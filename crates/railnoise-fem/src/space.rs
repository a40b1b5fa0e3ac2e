//! The finite-element space: nodes, typed cell blocks, named boundary face
//! sets and the nodal DOF map.
//!
//! DOFs are nodal (Lagrange): node `i` carries `components` DOFs numbered
//! `i·components + c` (interleaved, so a vector field keeps the node
//! locality of the mesh numbering). The geometry is isoparametric: the nodes
//! that carry DOFs are the nodes that map the element.

use std::collections::HashMap;

use railnoise_mesh::Mesh;

use crate::element::{CellType, Shape};
use crate::error::FemError;

/// Cells of one element type in one named region.
#[derive(Debug, Clone, PartialEq)]
pub struct CellBlock {
    element: CellType,
    region: String,
    connectivity: Vec<usize>,
    first: usize,
}

impl CellBlock {
    /// Element type of every cell in the block.
    pub fn element(&self) -> CellType {
        self.element
    }
    /// Region name.
    pub fn region(&self) -> &str {
        &self.region
    }
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.connectivity.len() / self.element.n_nodes()
    }
    /// True if the block has no cells.
    pub fn is_empty(&self) -> bool {
        self.connectivity.is_empty()
    }
    /// Node indices of cell `e` (local to the block).
    #[inline]
    pub fn nodes(&self, e: usize) -> &[usize] {
        let n = self.element.n_nodes();
        &self.connectivity[e * n..(e + 1) * n]
    }
    /// Global index of the block's first cell (cells are numbered block by
    /// block; errors name cells by this global index).
    pub fn first_index(&self) -> usize {
        self.first
    }
    /// The flat connectivity.
    pub fn connectivity(&self) -> &[usize] {
        &self.connectivity
    }
}

/// Boundary faces of one element type belonging to a named face set.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceBlock {
    name: String,
    element: CellType,
    connectivity: Vec<usize>,
}

impl FaceBlock {
    /// Face set name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Face element type (line, triangle or quadrilateral).
    pub fn element(&self) -> CellType {
        self.element
    }
    /// Number of faces.
    pub fn len(&self) -> usize {
        self.connectivity.len() / self.element.n_nodes()
    }
    /// True if there are no faces.
    pub fn is_empty(&self) -> bool {
        self.connectivity.is_empty()
    }
    /// Node indices of face `f`.
    #[inline]
    pub fn nodes(&self, f: usize) -> &[usize] {
        let n = self.element.n_nodes();
        &self.connectivity[f * n..(f + 1) * n]
    }
}

/// Nodes, cells, face sets and the DOF map of a Lagrange FE space.
#[derive(Debug, Clone, PartialEq)]
pub struct FeSpace {
    nodes: Vec<[f64; 3]>,
    components: usize,
    blocks: Vec<CellBlock>,
    faces: Vec<FaceBlock>,
    n_cells: usize,
}

impl FeSpace {
    /// A space on `nodes` with `components` DOFs per node (1 for pressure,
    /// 3 for displacement), without cells yet.
    pub fn new(nodes: Vec<[f64; 3]>, components: usize) -> Result<FeSpace, FemError> {
        if components == 0 || components > 6 {
            return Err(FemError::OutOfRange {
                field: "components per node".into(),
                value: components as f64,
                allowed: "1..=6".into(),
            });
        }
        if let Some(i) = nodes.iter().position(|x| x.iter().any(|c| !c.is_finite())) {
            return Err(FemError::NonFinite {
                what: "node coordinates".into(),
                index: i,
            });
        }
        Ok(FeSpace {
            nodes,
            components,
            blocks: Vec::new(),
            faces: Vec::new(),
            n_cells: 0,
        })
    }

    /// The space of `mesh` with `components` DOFs per node, at the mesh's
    /// own element order: one cell block per mesh block (named after its
    /// region), one face block per face-set block. Node numbering and node
    /// order are the mesh's (the two crates share the ordering), so DOF
    /// `dof(i, c)` belongs to mesh node `i`. Use [`FeSpace::to_quadratic`]
    /// for P2/Q2 on a linear mesh, or generate a quadratic mesh (its
    /// mid-edge nodes then follow curved boundaries).
    pub fn from_mesh(mesh: &Mesh, components: usize) -> Result<FeSpace, FemError> {
        mesh.check().map_err(FemError::Mesh)?;
        let mut s = FeSpace::new(mesh.nodes.clone(), components)?;
        for r in &mesh.regions {
            for b in &r.blocks {
                s.add_cells(&r.name, b.cell_type, b.connectivity.clone())?;
            }
        }
        for f in &mesh.face_sets {
            for b in &f.blocks {
                s.add_faces(&f.name, b.cell_type, b.connectivity.clone())?;
            }
        }
        Ok(s)
    }

    fn check_connectivity(&self, element: CellType, conn: &[usize]) -> Result<(), FemError> {
        let nn = element.n_nodes();
        if !conn.len().is_multiple_of(nn) {
            return Err(FemError::SizeMismatch {
                what: format!("{element} connectivity length (a multiple of {nn})"),
                expected: (conn.len() / nn + 1) * nn,
                got: conn.len(),
            });
        }
        if let Some(&bad) = conn.iter().find(|&&i| i >= self.nodes.len()) {
            return Err(FemError::IndexOutOfRange {
                what: "node".into(),
                index: bad,
                len: self.nodes.len(),
            });
        }
        Ok(())
    }

    /// Add cells of type `element` in region `region` (flat connectivity,
    /// `n_nodes()` entries per cell, the mesh crate's node order).
    pub fn add_cells(
        &mut self,
        region: &str,
        element: CellType,
        connectivity: Vec<usize>,
    ) -> Result<(), FemError> {
        self.check_connectivity(element, &connectivity)?;
        let block = CellBlock {
            element,
            region: region.to_string(),
            connectivity,
            first: self.n_cells,
        };
        self.n_cells += block.len();
        self.blocks.push(block);
        Ok(())
    }

    /// Add boundary faces to the face set `name`. Their node order sets the
    /// normal by the right-hand rule (outward for faces taken from
    /// [`CellType::face_nodes`]).
    pub fn add_faces(
        &mut self,
        name: &str,
        element: CellType,
        connectivity: Vec<usize>,
    ) -> Result<(), FemError> {
        if element.dim() == 3 {
            return Err(FemError::UnsupportedElement {
                element_type: element.name().into(),
                reason: "a face set holds lines, triangles or quadrilaterals".into(),
            });
        }
        self.check_connectivity(element, &connectivity)?;
        self.faces.push(FaceBlock {
            name: name.to_string(),
            element,
            connectivity,
        });
        Ok(())
    }

    /// Node coordinates.
    pub fn nodes(&self) -> &[[f64; 3]] {
        &self.nodes
    }
    /// Mutable node coordinates (e.g. to move added mid-edge nodes onto a
    /// curved boundary).
    pub fn nodes_mut(&mut self) -> &mut [[f64; 3]] {
        &mut self.nodes
    }
    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }
    /// DOFs per node.
    pub fn components(&self) -> usize {
        self.components
    }
    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.nodes.len() * self.components
    }
    /// DOF of component `c` at node `node`.
    #[inline]
    pub fn dof(&self, node: usize, c: usize) -> usize {
        node * self.components + c
    }
    /// Cell blocks.
    pub fn blocks(&self) -> &[CellBlock] {
        &self.blocks
    }
    /// Total number of cells.
    pub fn n_cells(&self) -> usize {
        self.n_cells
    }
    /// All face blocks.
    pub fn face_blocks(&self) -> &[FaceBlock] {
        &self.faces
    }
    /// Names of the face sets (sorted, unique).
    pub fn face_set_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.faces.iter().map(|f| f.name.clone()).collect();
        v.sort();
        v.dedup();
        v
    }
    /// The blocks of face set `name`; an error naming the available sets if
    /// there is none.
    pub fn face_set(&self, name: &str) -> Result<Vec<&FaceBlock>, FemError> {
        let v: Vec<&FaceBlock> = self.faces.iter().filter(|f| f.name == name).collect();
        if v.is_empty() {
            return Err(FemError::UnknownName {
                kind: "face set".into(),
                name: name.into(),
                available: self.face_set_names().join(", "),
            });
        }
        Ok(v)
    }
    /// Sorted unique nodes of face set `name`.
    pub fn face_set_nodes(&self, name: &str) -> Result<Vec<usize>, FemError> {
        let mut v: Vec<usize> = self
            .face_set(name)?
            .iter()
            .flat_map(|b| b.connectivity.iter().copied())
            .collect();
        v.sort_unstable();
        v.dedup();
        Ok(v)
    }
    /// Nodes whose position satisfies `pred`.
    pub fn nodes_where(&self, pred: impl Fn([f64; 3]) -> bool) -> Vec<usize> {
        (0..self.nodes.len())
            .filter(|&i| pred(self.nodes[i]))
            .collect()
    }
    /// Copy the coordinates of `nodes` into `out`.
    #[inline]
    pub fn gather_coords(&self, nodes: &[usize], out: &mut [[f64; 3]]) {
        for (o, &n) in out.iter_mut().zip(nodes) {
            *o = self.nodes[n];
        }
    }
    /// Write the DOFs of `nodes` (node-major, component-minor) into `out`.
    #[inline]
    pub fn gather_dofs(&self, nodes: &[usize], out: &mut [usize]) {
        let nc = self.components;
        for (k, &n) in nodes.iter().enumerate() {
            for c in 0..nc {
                out[k * nc + c] = n * nc + c;
            }
        }
    }
    /// The largest vertex-to-vertex edge length over all cells (the mesh
    /// size h of convergence tables).
    pub fn max_edge_length(&self) -> f64 {
        let mut h: f64 = 0.0;
        for b in &self.blocks {
            let et = b.element;
            for e in 0..b.len() {
                let n = b.nodes(e);
                for [a, c] in et.edges() {
                    let (p, q) = (self.nodes[n[*a]], self.nodes[n[*c]]);
                    let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2))
                        .sqrt();
                    h = h.max(d);
                }
            }
        }
        h
    }

    /// The same space with quadratic elements: linear cells and faces gain
    /// straight-sided mid-edge nodes (and, with `full_q2`, face- and
    /// cell-centre nodes, giving quad9/hex27 instead of serendipity
    /// quad8/hex20). Nodes shared by several cells are created once; the
    /// original nodes keep their indices. Quadratic cells are kept as they
    /// are. Added nodes lie on the straight chords: move them with
    /// [`FeSpace::nodes_mut`] for curved boundaries.
    pub fn to_quadratic(&self, full_q2: bool) -> Result<FeSpace, FemError> {
        let mut nodes = self.nodes.clone();
        let mut edge_nodes: HashMap<(usize, usize), usize> = HashMap::new();
        let mut face_nodes: HashMap<[usize; 4], usize> = HashMap::new();
        let mut out = FeSpace {
            nodes: Vec::new(),
            components: self.components,
            blocks: Vec::new(),
            faces: Vec::new(),
            n_cells: 0,
        };
        let mut elevate = |et: CellType, conn: &[usize]| -> (CellType, Vec<usize>) {
            let target = quadratic_of(et, full_q2);
            if et.order() == 2 {
                return (et, conn.to_vec());
            }
            let nv = et.n_nodes();
            let mut new_conn = Vec::with_capacity(conn.len() / nv * target.n_nodes());
            for cell in conn.chunks(nv) {
                new_conn.extend_from_slice(cell);
                for [a, b] in et.edges() {
                    let (p, q) = (cell[*a], cell[*b]);
                    let key = (p.min(q), p.max(q));
                    let id = *edge_nodes.entry(key).or_insert_with(|| {
                        nodes.push(mean(&[nodes[p], nodes[q]]));
                        nodes.len() - 1
                    });
                    new_conn.push(id);
                }
                if matches!(target, CellType::Quad9 | CellType::Hex27) {
                    for f in centre_quads(et) {
                        let mut key = [cell[f[0]], cell[f[1]], cell[f[2]], cell[f[3]]];
                        key.sort_unstable();
                        let id = *face_nodes.entry(key).or_insert_with(|| {
                            let pts: Vec<[f64; 3]> = f.iter().map(|&k| nodes[cell[k]]).collect();
                            nodes.push(mean(&pts));
                            nodes.len() - 1
                        });
                        new_conn.push(id);
                    }
                }
                if target == CellType::Hex27 {
                    let pts: Vec<[f64; 3]> = cell.iter().map(|&k| nodes[k]).collect();
                    nodes.push(mean(&pts));
                    new_conn.push(nodes.len() - 1);
                }
            }
            (target, new_conn)
        };
        let mut blocks = Vec::new();
        for b in &self.blocks {
            let (t, c) = elevate(b.element, &b.connectivity);
            blocks.push((b.region.clone(), t, c));
        }
        let mut faces = Vec::new();
        for f in &self.faces {
            let (t, c) = elevate(f.element, &f.connectivity);
            faces.push((f.name.clone(), t, c));
        }
        out.nodes = nodes;
        for (r, t, c) in blocks {
            out.add_cells(&r, t, c)?;
        }
        for (r, t, c) in faces {
            out.add_faces(&r, t, c)?;
        }
        Ok(out)
    }

    /// Faces of the cells that belong to exactly one cell (the boundary),
    /// with outward node order, as (face type, nodes). Faces are matched by
    /// their vertex sets.
    pub fn boundary_faces(&self) -> Vec<(CellType, Vec<usize>)> {
        let mut count: HashMap<Vec<usize>, (usize, CellType, Vec<usize>)> = HashMap::new();
        for b in &self.blocks {
            let et = b.element;
            for e in 0..b.len() {
                let cell = b.nodes(e);
                for f in 0..et.n_faces() {
                    let (Some(ft), Some(local)) = (et.face_type(f), et.face_nodes(f)) else {
                        continue;
                    };
                    let nodes: Vec<usize> = local.iter().map(|&k| cell[k]).collect();
                    let mut key = nodes[..ft.n_corners()].to_vec();
                    key.sort_unstable();
                    count
                        .entry(key)
                        .and_modify(|c| c.0 += 1)
                        .or_insert((1, ft, nodes));
                }
            }
        }
        let mut out: Vec<(CellType, Vec<usize>)> = count
            .into_values()
            .filter(|c| c.0 == 1)
            .map(|c| (c.1, c.2))
            .collect();
        out.sort_by(|a, b| a.1.cmp(&b.1));
        out
    }

    /// Add the boundary faces whose vertex centroid satisfies `pred` as face
    /// set `name`; returns how many were added.
    pub fn add_boundary_face_set(
        &mut self,
        name: &str,
        pred: impl Fn([f64; 3]) -> bool,
    ) -> Result<usize, FemError> {
        let mut by_type: Vec<(CellType, Vec<usize>)> = Vec::new();
        let mut added = 0;
        for (ft, nodes) in self.boundary_faces() {
            let pts: Vec<[f64; 3]> = nodes[..ft.n_corners()]
                .iter()
                .map(|&k| self.nodes[k])
                .collect();
            if !pred(mean(&pts)) {
                continue;
            }
            added += 1;
            match by_type.iter_mut().find(|(t, _)| *t == ft) {
                Some((_, c)) => c.extend(nodes),
                None => by_type.push((ft, nodes)),
            }
        }
        for (ft, c) in by_type {
            self.add_faces(name, ft, c)?;
        }
        Ok(added)
    }

    /// Space dimension: 3 if any cell is 3-D, else the largest cell dimension.
    pub fn dim(&self) -> usize {
        self.blocks
            .iter()
            .map(|b| b.element.dim())
            .max()
            .unwrap_or(3)
    }
}

fn mean(p: &[[f64; 3]]) -> [f64; 3] {
    let mut c = [0.0; 3];
    for x in p {
        for d in 0..3 {
            c[d] += x[d] / p.len() as f64;
        }
    }
    c
}

/// The quadratic element of the same shape.
pub fn quadratic_of(et: CellType, full_q2: bool) -> CellType {
    if et.order() == 2 {
        return et;
    }
    match et.shape() {
        Shape::Line => CellType::Line3,
        Shape::Triangle => CellType::Tri6,
        Shape::Quadrilateral if full_q2 => CellType::Quad9,
        Shape::Quadrilateral => CellType::Quad8,
        Shape::Tetrahedron => CellType::Tet10,
        Shape::Hexahedron if full_q2 => CellType::Hex27,
        Shape::Hexahedron => CellType::Hex20,
        Shape::Wedge => CellType::Wedge15,
    }
}

/// The quadrilaterals whose centres are nodes of the full Q2 element: quad9's cell,
/// hex27's faces (in the order of its face-centre nodes).
fn centre_quads(et: CellType) -> &'static [&'static [usize]] {
    match et.shape() {
        Shape::Quadrilateral => &[&[0, 1, 2, 3]],
        Shape::Hexahedron => et.face_corners(),
        _ => &[],
    }
}
