//! The mesh container: nodes, regions of cells, face sets and node sets.

use std::collections::HashMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cell::CellType;
use crate::error::MeshError;
use crate::shape;

/// Cells of one type, stored as flat connectivity (`n_nodes()` node indices per cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellBlock {
    /// The type of every cell in the block.
    pub cell_type: CellType,
    /// Node indices, `cell_type.n_nodes()` per cell, in the ordering of [`crate::cell`].
    pub connectivity: Vec<usize>,
}

impl CellBlock {
    /// A block from flat connectivity.
    pub fn new(cell_type: CellType, connectivity: Vec<usize>) -> Self {
        CellBlock {
            cell_type,
            connectivity,
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.connectivity.len() / self.cell_type.n_nodes()
    }

    /// Is the block empty?
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Node indices of cell `i` (empty slice if out of range).
    pub fn cell(&self, i: usize) -> &[usize] {
        let n = self.cell_type.n_nodes();
        self.connectivity.get(i * n..(i + 1) * n).unwrap_or(&[])
    }

    /// Iterate over the cells' node lists.
    pub fn cells(&self) -> std::slice::ChunksExact<'_, usize> {
        self.connectivity.chunks_exact(self.cell_type.n_nodes())
    }
}

/// A named volume region (or, in a 2-D mesh, area region): the cells of one material or part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// Stable id (Gmsh physical tag on import; assigned in creation order by generators).
    pub id: u32,
    /// Name, e.g. `"rail"`, `"slab"`, `"air"`.
    pub name: String,
    /// The cells, one block per type.
    pub blocks: Vec<CellBlock>,
}

/// A named set of boundary faces (surface cells for a 3-D mesh, line cells for a
/// 2-D one). Generators orient each face so that its right-hand normal points
/// out of the region it bounds (for an interface: out of the first-named region).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaceSet {
    /// Stable id.
    pub id: u32,
    /// Name, e.g. `"rail_surface"`, `"fastener_3"`, `"symmetry_y0"`.
    pub name: String,
    /// The faces, one block per face type.
    pub blocks: Vec<CellBlock>,
}

/// A named set of nodes (e.g. the wheel–rail contact pair: wheel node first, rail node second).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeSet {
    /// Stable id.
    pub id: u32,
    /// Name.
    pub name: String,
    /// Node indices.
    pub nodes: Vec<usize>,
}

/// An unstructured mesh with named regions, face sets and node sets.
///
/// Global cell index: cells are numbered region by region (in `regions` order),
/// block by block, in connectivity order. [`Mesh::cells`] iterates in that order,
/// and VTU cell data follow it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// Node coordinates, m.
    pub nodes: Vec<[f64; 3]>,
    /// Volume regions.
    pub regions: Vec<Region>,
    /// Boundary (or interface) face sets.
    pub face_sets: Vec<FaceSet>,
    /// Node sets.
    pub node_sets: Vec<NodeSet>,
}

/// One cell seen through [`Mesh::cells`].
#[derive(Debug, Clone, Copy)]
pub struct CellRef<'a> {
    /// Global cell index.
    pub index: usize,
    /// Index into `mesh.regions`.
    pub region: usize,
    /// Cell type.
    pub cell_type: CellType,
    /// Node indices.
    pub nodes: &'a [usize],
}

/// A cell flagged by [`Mesh::validate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BadCell {
    /// Global cell index.
    pub cell: usize,
    /// Region name.
    pub region: String,
    /// Cell type.
    pub cell_type: CellType,
    /// Smallest Jacobian (3-D: det J; 2-D: signed area metric) at the nodes and centre.
    pub min_jacobian: f64,
}

/// Result of [`Mesh::validate`].
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ValidationReport {
    /// Cells with a negative Jacobian somewhere (at a node or the centre).
    pub inverted: Vec<BadCell>,
    /// Cells whose Jacobian is (relatively) zero somewhere.
    pub degenerate: Vec<BadCell>,
    /// Nodes used by no region cell.
    pub unused_nodes: Vec<usize>,
    /// Pairs (kept, duplicate) of nodes closer than the tolerance.
    pub duplicate_nodes: Vec<(usize, usize)>,
}

impl ValidationReport {
    /// No inverted or degenerate cell, no unused or duplicate node.
    pub fn is_clean(&self) -> bool {
        self.inverted.is_empty()
            && self.degenerate.is_empty()
            && self.unused_nodes.is_empty()
            && self.duplicate_nodes.is_empty()
    }

    /// The first inverted or degenerate cell as an error (unused and duplicate nodes are
    /// tolerated: an FE solver can live with them).
    pub fn cells_ok(&self) -> Result<(), MeshError> {
        if let Some(b) = self.inverted.first().or(self.degenerate.first()) {
            return Err(MeshError::BadCell {
                cell: b.cell,
                cell_type: b.cell_type,
                region: b.region.clone(),
                jacobian: b.min_jacobian,
            });
        }
        Ok(())
    }
}

fn names<'a>(it: impl Iterator<Item = &'a str>) -> String {
    let v: Vec<&str> = it.collect();
    if v.is_empty() {
        "(none)".into()
    } else {
        v.join(", ")
    }
}

impl Mesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Number of region cells.
    pub fn n_cells(&self) -> usize {
        self.regions
            .iter()
            .flat_map(|r| &r.blocks)
            .map(CellBlock::len)
            .sum()
    }

    /// Largest cell dimension among the regions (0 if there are none).
    pub fn dim(&self) -> usize {
        self.regions
            .iter()
            .flat_map(|r| &r.blocks)
            .map(|b| b.cell_type.dim())
            .max()
            .unwrap_or(0)
    }

    fn next_id<T>(items: &[T], id: impl Fn(&T) -> u32) -> u32 {
        items.iter().map(id).max().map_or(1, |m| m + 1)
    }

    /// Add a region; returns its id (one more than the largest id so far).
    pub fn add_region(&mut self, name: &str, blocks: Vec<CellBlock>) -> Result<u32, MeshError> {
        if let Some(r) = self.regions.iter().find(|r| r.name == name) {
            return Err(MeshError::DuplicateName {
                kind: "region".into(),
                name: name.into(),
                id: r.id,
            });
        }
        let id = Self::next_id(&self.regions, |r| r.id);
        self.regions.push(Region {
            id,
            name: name.into(),
            blocks,
        });
        Ok(id)
    }

    /// Add a face set; returns its id.
    pub fn add_face_set(&mut self, name: &str, blocks: Vec<CellBlock>) -> Result<u32, MeshError> {
        if let Some(r) = self.face_sets.iter().find(|r| r.name == name) {
            return Err(MeshError::DuplicateName {
                kind: "face set".into(),
                name: name.into(),
                id: r.id,
            });
        }
        let id = Self::next_id(&self.face_sets, |r| r.id);
        self.face_sets.push(FaceSet {
            id,
            name: name.into(),
            blocks,
        });
        Ok(id)
    }

    /// Add a node set; returns its id.
    pub fn add_node_set(&mut self, name: &str, nodes: Vec<usize>) -> Result<u32, MeshError> {
        if let Some(r) = self.node_sets.iter().find(|r| r.name == name) {
            return Err(MeshError::DuplicateName {
                kind: "node set".into(),
                name: name.into(),
                id: r.id,
            });
        }
        let id = Self::next_id(&self.node_sets, |r| r.id);
        self.node_sets.push(NodeSet {
            id,
            name: name.into(),
            nodes,
        });
        Ok(id)
    }

    /// The region called `name`.
    pub fn region(&self, name: &str) -> Result<&Region, MeshError> {
        self.regions
            .iter()
            .find(|r| r.name == name)
            .ok_or_else(|| MeshError::UnknownName {
                kind: "region".into(),
                name: name.into(),
                available: names(self.regions.iter().map(|r| r.name.as_str())),
            })
    }

    /// The face set called `name`.
    pub fn face_set(&self, name: &str) -> Result<&FaceSet, MeshError> {
        self.face_sets
            .iter()
            .find(|r| r.name == name)
            .ok_or_else(|| MeshError::UnknownName {
                kind: "face set".into(),
                name: name.into(),
                available: names(self.face_sets.iter().map(|r| r.name.as_str())),
            })
    }

    /// The node set called `name`.
    pub fn node_set(&self, name: &str) -> Result<&NodeSet, MeshError> {
        self.node_sets
            .iter()
            .find(|r| r.name == name)
            .ok_or_else(|| MeshError::UnknownName {
                kind: "node set".into(),
                name: name.into(),
                available: names(self.node_sets.iter().map(|r| r.name.as_str())),
            })
    }

    /// Iterate over all region cells in global order.
    pub fn cells(&self) -> impl Iterator<Item = CellRef<'_>> + '_ {
        let mut index = 0usize;
        self.regions
            .iter()
            .enumerate()
            .flat_map(move |(ri, r)| {
                r.blocks
                    .iter()
                    .flat_map(move |b| b.cells().map(move |nodes| (ri, b.cell_type, nodes)))
            })
            .map(move |(region, cell_type, nodes)| {
                let c = CellRef {
                    index,
                    region,
                    cell_type,
                    nodes,
                };
                index += 1;
                c
            })
    }

    /// Coordinates of the given nodes (out-of-range indices give NaN).
    pub fn coords(&self, nodes: &[usize]) -> Vec<[f64; 3]> {
        nodes
            .iter()
            .map(|&i| self.nodes.get(i).copied().unwrap_or([f64::NAN; 3]))
            .collect()
    }

    /// Structural check: connectivity lengths, node indices in range, finite coordinates.
    pub fn check(&self) -> Result<(), MeshError> {
        let n_nodes = self.nodes.len();
        for (i, p) in self.nodes.iter().enumerate() {
            if p.iter().any(|x| !x.is_finite()) {
                return Err(MeshError::NonFiniteNode {
                    node: i,
                    coords: *p,
                });
            }
        }
        let blocks = self
            .regions
            .iter()
            .map(|r| (format!("region `{}`", r.name), &r.blocks))
            .chain(
                self.face_sets
                    .iter()
                    .map(|r| (format!("face set `{}`", r.name), &r.blocks)),
            );
        for (name, bs) in blocks {
            for b in bs {
                let n = b.cell_type.n_nodes();
                if b.connectivity.len() % n != 0 {
                    return Err(MeshError::ConnectivityLength {
                        block: name,
                        cell_type: b.cell_type,
                        n,
                        len: b.connectivity.len(),
                    });
                }
                if let Some(pos) = b.connectivity.iter().position(|&k| k >= n_nodes) {
                    return Err(MeshError::NodeIndexOutOfRange {
                        block: name,
                        cell: pos / n,
                        node: b.connectivity[pos],
                        n_nodes,
                    });
                }
            }
        }
        for s in &self.node_sets {
            if let Some(&k) = s.nodes.iter().find(|&&k| k >= n_nodes) {
                return Err(MeshError::NodeIndexOutOfRange {
                    block: format!("node set `{}`", s.name),
                    cell: 0,
                    node: k,
                    n_nodes,
                });
            }
        }
        Ok(())
    }

    /// Validation pass: [`Mesh::check`] first (an `Err` for structural defects), then a
    /// report of inverted and degenerate cells (Jacobian at every node and the centre;
    /// degenerate means |J| < 1e-12·h^d with h the cell's longest corner edge), unused
    /// nodes and duplicate nodes (closer than 1e-9 × the bounding-box diagonal).
    ///
    /// 2-D cells: if every node lies in one coordinate plane, the Jacobian is signed
    /// against that plane's normal (+x, +y or +z); otherwise against the cell's own
    /// normal at its centre, which detects folded cells only.
    pub fn validate(&self) -> Result<ValidationReport, MeshError> {
        self.check()?;
        let plane_normal = self.plane_normal();
        let cells: Vec<CellRef<'_>> = self.cells().collect();
        let flags: Vec<Option<(bool, BadCell)>> = cells
            .par_iter()
            .map(|c| {
                let coords = self.coords(c.nodes);
                let jmin = min_jacobian(c.cell_type, &coords, plane_normal);
                let h = longest_edge(c.cell_type, &coords);
                let scale = h.powi(c.cell_type.dim() as i32);
                let bad = |inv| {
                    Some((
                        inv,
                        BadCell {
                            cell: c.index,
                            region: self.regions[c.region].name.clone(),
                            cell_type: c.cell_type,
                            min_jacobian: jmin,
                        },
                    ))
                };
                if !jmin.is_finite() || jmin.abs() <= 1e-12 * scale || scale == 0.0 {
                    bad(false)
                } else if jmin < 0.0 {
                    bad(true)
                } else {
                    None
                }
            })
            .collect();
        let mut report = ValidationReport::default();
        for (inv, b) in flags.into_iter().flatten() {
            if inv {
                report.inverted.push(b);
            } else {
                report.degenerate.push(b);
            }
        }
        let mut used = vec![false; self.nodes.len()];
        for c in &cells {
            for &n in c.nodes {
                used[n] = true;
            }
        }
        report.unused_nodes = (0..used.len()).filter(|&i| !used[i]).collect();
        report.duplicate_nodes = self.duplicate_nodes(1e-9 * self.bbox_diagonal());
        Ok(report)
    }

    /// Bounding box (min, max); zeros for an empty mesh.
    pub fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        if self.nodes.is_empty() {
            return ([0.0; 3], [0.0; 3]);
        }
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &self.nodes {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }

    fn bbox_diagonal(&self) -> f64 {
        let (lo, hi) = self.bounding_box();
        shape::norm(shape::sub(hi, lo))
    }

    fn plane_normal(&self) -> Option<[f64; 3]> {
        let (lo, hi) = self.bounding_box();
        let d = self.bbox_diagonal();
        (0..3).find(|&k| hi[k] - lo[k] <= 1e-12 * d).map(|k| {
            let mut n = [0.0; 3];
            n[k] = 1.0;
            n
        })
    }

    /// Pairs (first, later) of nodes closer than `tol`, found with a hash grid.
    pub fn duplicate_nodes(&self, tol: f64) -> Vec<(usize, usize)> {
        let tol = if tol > 0.0 && tol.is_finite() {
            tol
        } else {
            1e-300
        };
        let key = |p: &[f64; 3]| -> [i64; 3] {
            [
                (p[0] / tol).floor() as i64,
                (p[1] / tol).floor() as i64,
                (p[2] / tol).floor() as i64,
            ]
        };
        let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::with_capacity(self.nodes.len());
        let mut out = Vec::new();
        for (i, p) in self.nodes.iter().enumerate() {
            if p.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let k = key(p);
            let mut found = None;
            'search: for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                            for &j in list {
                                if shape::norm(shape::sub(self.nodes[j], *p)) <= tol {
                                    found = Some(j);
                                    break 'search;
                                }
                            }
                        }
                    }
                }
            }
            match found {
                Some(j) => out.push((j, i)),
                None => grid.entry(k).or_default().push(i),
            }
        }
        out
    }

    /// Merge nodes closer than `tol` (keeping the first), renumber all cells, face sets
    /// and node sets, and drop the removed nodes. Returns the old → new node map.
    pub fn merge_duplicate_nodes(&mut self, tol: f64) -> Vec<usize> {
        let dups = self.duplicate_nodes(tol);
        let mut target: Vec<usize> = (0..self.nodes.len()).collect();
        for (keep, dup) in dups {
            target[dup] = target[keep];
        }
        let mut new_index = vec![usize::MAX; self.nodes.len()];
        let mut nodes = Vec::with_capacity(self.nodes.len());
        for i in 0..self.nodes.len() {
            if target[i] == i {
                new_index[i] = nodes.len();
                nodes.push(self.nodes[i]);
            }
        }
        let map: Vec<usize> = (0..self.nodes.len())
            .map(|i| new_index[target[i]])
            .collect();
        self.nodes = nodes;
        self.renumber(&map);
        map
    }

    /// Apply a node renumbering `old → new` to every block and node set.
    fn renumber(&mut self, map: &[usize]) {
        let blocks = self
            .regions
            .iter_mut()
            .flat_map(|r| r.blocks.iter_mut())
            .chain(self.face_sets.iter_mut().flat_map(|f| f.blocks.iter_mut()));
        for b in blocks {
            for n in &mut b.connectivity {
                *n = map[*n];
            }
        }
        for s in &mut self.node_sets {
            for n in &mut s.nodes {
                *n = map[*n];
            }
        }
    }

    /// Append another mesh: its nodes are appended (offset), its regions, face sets and
    /// node sets keep their names and receive new ids after this mesh's. Names that
    /// already exist are an error.
    pub fn append(&mut self, other: &Mesh) -> Result<(), MeshError> {
        let off = self.nodes.len();
        self.nodes.extend_from_slice(&other.nodes);
        let shift = |bs: &[CellBlock]| -> Vec<CellBlock> {
            bs.iter()
                .map(|b| CellBlock {
                    cell_type: b.cell_type,
                    connectivity: b.connectivity.iter().map(|n| n + off).collect(),
                })
                .collect()
        };
        for r in &other.regions {
            self.add_region(&r.name, shift(&r.blocks))?;
        }
        for f in &other.face_sets {
            self.add_face_set(&f.name, shift(&f.blocks))?;
        }
        for s in &other.node_sets {
            self.add_node_set(&s.name, s.nodes.iter().map(|n| n + off).collect())?;
        }
        Ok(())
    }

    /// Volume (area in 2-D) of a block list by Gauss quadrature of the isoparametric map.
    pub fn blocks_measure(&self, blocks: &[CellBlock]) -> f64 {
        blocks
            .iter()
            .map(|b| {
                b.connectivity
                    .par_chunks_exact(b.cell_type.n_nodes())
                    .map(|c| shape::cell_measure(b.cell_type, &self.coords(c)))
                    .sum::<f64>()
            })
            .sum()
    }

    /// Volume (3-D) or area (2-D) of the region called `name`, m³ or m².
    pub fn region_measure(&self, name: &str) -> Result<f64, MeshError> {
        Ok(self.blocks_measure(&self.region(name)?.blocks))
    }

    /// Area of the face set called `name`, m² (length in 2-D).
    pub fn face_set_measure(&self, name: &str) -> Result<f64, MeshError> {
        Ok(self.blocks_measure(&self.face_set(name)?.blocks))
    }

    /// A mesh made of the cells of the named face sets only (one region per face set),
    /// with compact node numbering; also returns the new → old node map.
    pub fn face_set_mesh(&self, names: &[&str]) -> Result<(Mesh, Vec<usize>), MeshError> {
        let mut sets = Vec::new();
        for n in names {
            sets.push(self.face_set(n)?);
        }
        let mut old_to_new: HashMap<usize, usize> = HashMap::new();
        let mut new_to_old = Vec::new();
        let mut out = Mesh::new();
        for s in sets {
            let mut blocks = Vec::new();
            for b in &s.blocks {
                let conn = b
                    .connectivity
                    .iter()
                    .map(|&o| {
                        *old_to_new.entry(o).or_insert_with(|| {
                            new_to_old.push(o);
                            new_to_old.len() - 1
                        })
                    })
                    .collect();
                blocks.push(CellBlock::new(b.cell_type, conn));
            }
            out.add_region(&s.name, blocks)?;
        }
        out.nodes = new_to_old.iter().map(|&o| self.nodes[o]).collect();
        Ok((out, new_to_old))
    }

    /// Transform every node by `f` (e.g. a translation).
    pub fn map_nodes(&mut self, f: impl Fn([f64; 3]) -> [f64; 3] + Sync) {
        self.nodes.par_iter_mut().for_each(|p| *p = f(*p));
    }
}

fn longest_edge(ct: CellType, coords: &[[f64; 3]]) -> f64 {
    ct.edges()
        .iter()
        .map(|&[a, b]| shape::norm(shape::sub(coords[a], coords[b])))
        .fold(0.0, f64::max)
}

/// Smallest Jacobian of a cell over its nodes and centre.
pub(crate) fn min_jacobian(
    ct: CellType,
    coords: &[[f64; 3]],
    plane_normal: Option<[f64; 3]>,
) -> f64 {
    let mut pts = ct.reference_nodes().to_vec();
    pts.push(shape::reference_centre(ct));
    let centre_normal = if ct.dim() == 2 {
        let j = shape::jacobian(ct, coords, shape::reference_centre(ct));
        let n = shape::cross(j[0], j[1]);
        let l = shape::norm(n);
        plane_normal.unwrap_or(if l > 0.0 {
            [n[0] / l, n[1] / l, n[2] / l]
        } else {
            [0.0, 0.0, 1.0]
        })
    } else {
        [0.0; 3]
    };
    let mut jmin = f64::INFINITY;
    for xi in pts {
        let j = shape::jacobian(ct, coords, xi);
        let d = match ct.dim() {
            3 => shape::dot(shape::cross(j[0], j[1]), j[2]),
            2 => shape::dot(shape::cross(j[0], j[1]), centre_normal),
            _ => shape::norm(j[0]),
        };
        if d.is_nan() {
            return f64::NAN;
        }
        jmin = jmin.min(d);
    }
    jmin
}
