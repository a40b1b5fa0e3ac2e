//! Reference elements: the mesh crate's [`CellType`] is also the FE crate's
//! element catalogue (one definition of node order, faces, reference domains
//! and the Lagrange basis; see `railnoise_mesh::cell` and `railnoise_mesh::shape`).
//!
//! Node ordering is VTK's for every type but the wedges, which keep Gmsh's
//! corner orientation (the right-hand normal of (0,1,2) points into the cell)
//! with VTK-style edge order. Mid-edge node `n_corners + e` sits on edge `e`
//! of [`CellType::edges`]; hex27 face centres follow the faces x−, x+, y−,
//! y+, z−, z+. Face `f` of [`CellType::face_nodes`] is outward-oriented.
//! (Gmsh files are permuted on import by the mesh crate.)
//!
//! Reference domains ([`Shape`]): simplices use the unit simplex (vertices at
//! 0 and the unit vectors), tensor elements use [−1, 1]^d, the wedge is the
//! unit triangle × [−1, 1] in ζ. Shape functions and reference gradients:
//! [`CellType::shape_values`], [`CellType::shape_gradients`].

pub use railnoise_mesh::shape::MAX_NODES;
pub use railnoise_mesh::{CellType, Shape};
