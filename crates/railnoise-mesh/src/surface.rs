//! Boundary faces of a mesh, their normals and areas.

use rayon::prelude::*;

use crate::cell::CellType;
use crate::error::MeshError;
use crate::mesh::{CellBlock, Mesh};
use crate::shape;

/// A face of a region cell: a boundary face (one adjacent cell) or an interface face.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryFace {
    /// Global index of the cell the face belongs to (the face points out of it).
    pub cell: usize,
    /// Index into `mesh.regions` of that cell.
    pub region: usize,
    /// Local face number of the cell ([`CellType::face_corners`]).
    pub face: usize,
    /// The face's cell type.
    pub face_type: CellType,
    /// Global node indices in the face type's ordering, outward-oriented.
    pub nodes: Vec<usize>,
}

type FaceKey = [usize; 4];

fn face_key(nodes: &[usize], corners: usize) -> FaceKey {
    let mut k = [usize::MAX; 4];
    k[..corners].copy_from_slice(&nodes[..corners]);
    k[..corners].sort_unstable();
    k
}

fn all_faces(mesh: &Mesh) -> Vec<(FaceKey, usize, u8)> {
    let cells: Vec<_> = mesh.cells().collect();
    let mut faces: Vec<(FaceKey, usize, u8)> = cells
        .par_iter()
        .flat_map_iter(|c| {
            let ct = c.cell_type;
            ct.face_corners()
                .iter()
                .enumerate()
                .map(move |(f, corners)| {
                    let ids: Vec<usize> = corners.iter().map(|&i| c.nodes[i]).collect();
                    (face_key(&ids, ids.len()), c.index, f as u8)
                })
        })
        .collect();
    faces.par_sort_unstable();
    faces
}

fn make_face(
    mesh: &Mesh,
    cell_of: &[(usize, CellType, usize)],
    cell: usize,
    f: usize,
) -> Option<BoundaryFace> {
    let &(region, ct, start) = cell_of.get(cell)?;
    let block_nodes = cell_nodes(mesh, region, start, ct)?;
    let local = ct.face_nodes(f)?;
    Some(BoundaryFace {
        cell,
        region,
        face: f,
        face_type: ct.face_type(f)?,
        nodes: local.iter().map(|&i| block_nodes[i]).collect(),
    })
}

fn cell_nodes(mesh: &Mesh, region: usize, start: usize, ct: CellType) -> Option<&[usize]> {
    // `start` encodes (block index << 40) | cell index inside the block
    let block = start >> 40;
    let i = start & ((1 << 40) - 1);
    let b = mesh.regions.get(region)?.blocks.get(block)?;
    let n = ct.n_nodes();
    b.connectivity.get(i * n..(i + 1) * n)
}

fn cell_table(mesh: &Mesh) -> Vec<(usize, CellType, usize)> {
    let mut t = Vec::with_capacity(mesh.n_cells());
    for (ri, r) in mesh.regions.iter().enumerate() {
        for (bi, b) in r.blocks.iter().enumerate() {
            for i in 0..b.len() {
                t.push((ri, b.cell_type, (bi << 40) | i));
            }
        }
    }
    t
}

/// Faces that belong to exactly one region cell (the outer boundary and the walls of
/// holes), oriented out of the mesh. Faces shared by two cells of different regions
/// are interfaces, not boundary: see [`interface_faces`].
pub fn boundary_faces(mesh: &Mesh) -> Vec<BoundaryFace> {
    let faces = all_faces(mesh);
    let table = cell_table(mesh);
    let mut out = Vec::new();
    let mut i = 0;
    while i < faces.len() {
        let mut j = i + 1;
        while j < faces.len() && faces[j].0 == faces[i].0 {
            j += 1;
        }
        if j - i == 1 {
            if let Some(f) = make_face(mesh, &table, faces[i].1, faces[i].2 as usize) {
                out.push(f);
            }
        }
        i = j;
    }
    out
}

/// Faces shared by a cell of region `a` and a cell of region `b` (names), oriented
/// out of `a`.
pub fn interface_faces(mesh: &Mesh, a: &str, b: &str) -> Result<Vec<BoundaryFace>, MeshError> {
    let ia = mesh.regions.iter().position(|r| r.name == a);
    let ib = mesh.regions.iter().position(|r| r.name == b);
    let (Some(ia), Some(ib)) = (ia, ib) else {
        let missing = if ia.is_none() { a } else { b };
        return mesh.region(missing).map(|_| Vec::new());
    };
    let faces = all_faces(mesh);
    let table = cell_table(mesh);
    let mut out = Vec::new();
    let mut i = 0;
    while i < faces.len() {
        let mut j = i + 1;
        while j < faces.len() && faces[j].0 == faces[i].0 {
            j += 1;
        }
        if j - i == 2 {
            let (c0, c1) = (faces[i], faces[i + 1]);
            let (r0, r1) = (table[c0.1].0, table[c1.1].0);
            let pick = if r0 == ia && r1 == ib {
                Some(c0)
            } else if r1 == ia && r0 == ib {
                Some(c1)
            } else {
                None
            };
            if let Some(c) = pick {
                if let Some(f) = make_face(mesh, &table, c.1, c.2 as usize) {
                    out.push(f);
                }
            }
        }
        i = j;
    }
    Ok(out)
}

/// Group faces into cell blocks by face type (for a [`crate::FaceSet`]).
pub fn face_blocks<'a>(faces: impl IntoIterator<Item = &'a BoundaryFace>) -> Vec<CellBlock> {
    let mut blocks: Vec<CellBlock> = Vec::new();
    for f in faces {
        match blocks.iter_mut().find(|b| b.cell_type == f.face_type) {
            Some(b) => b.connectivity.extend_from_slice(&f.nodes),
            None => blocks.push(CellBlock::new(f.face_type, f.nodes.clone())),
        }
    }
    blocks
}

/// Geometry of one surface cell: centroid, unit normal (right-hand rule on the face
/// ordering, i.e. outward for generated and extracted faces) and area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceGeometry {
    /// Centroid (image of the reference centre), m.
    pub centroid: [f64; 3],
    /// Unit normal at the centroid.
    pub normal: [f64; 3],
    /// Area by Gauss quadrature, m² (length for line faces of 2-D meshes, m).
    pub area: f64,
}

/// Centroid, normal and area of a surface cell of type `ct` with node coordinates
/// `coords`. For line faces (2-D meshes in a coordinate plane with normal `e`) the
/// normal is tangent × e, so counter-clockwise boundaries give outward normals;
/// `plane_normal` defaults to +x (the y–z section plane of the track).
pub fn face_geometry(
    ct: CellType,
    coords: &[[f64; 3]],
    plane_normal: Option<[f64; 3]>,
) -> FaceGeometry {
    let xc = shape::reference_centre(ct);
    let centroid = shape::map_point(ct, coords, xc);
    let j = shape::jacobian(ct, coords, xc);
    let n = match ct.dim() {
        2 => shape::cross(j[0], j[1]),
        _ => shape::cross(j[0], plane_normal.unwrap_or([1.0, 0.0, 0.0])),
    };
    let l = shape::norm(n);
    let normal = if l > 0.0 {
        [n[0] / l, n[1] / l, n[2] / l]
    } else {
        [0.0; 3]
    };
    FaceGeometry {
        centroid,
        normal,
        area: shape::cell_measure(ct, coords),
    }
}

impl Mesh {
    /// Geometry (centroid, outward normal, area) of every face of the face set `name`,
    /// block by block.
    pub fn face_set_geometry(&self, name: &str) -> Result<Vec<FaceGeometry>, MeshError> {
        let fs = self.face_set(name)?;
        let mut out = Vec::new();
        for b in &fs.blocks {
            for c in b.cells() {
                out.push(face_geometry(b.cell_type, &self.coords(c), None));
            }
        }
        Ok(out)
    }

    /// Add a face set made of the boundary faces whose corner nodes all satisfy `pred`.
    /// Returns the new face set's id and the number of faces.
    pub fn add_boundary_face_set(
        &mut self,
        name: &str,
        faces: &[BoundaryFace],
        pred: impl Fn([f64; 3]) -> bool,
    ) -> Result<(u32, usize), MeshError> {
        let chosen: Vec<&BoundaryFace> = faces
            .iter()
            .filter(|f| {
                let corners = f.face_type.n_corners();
                f.nodes[..corners].iter().all(|&n| pred(self.nodes[n]))
            })
            .collect();
        let n = chosen.len();
        let id = self.add_face_set(name, face_blocks(chosen))?;
        Ok((id, n))
    }
}
