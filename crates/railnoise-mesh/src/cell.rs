//! Cell types, their node ordering, edges and faces.
//!
//! Node ordering is **VTK's** for every type except the wedges; mid-edge nodes
//! follow the edge order of [`CellType::edges`]. Wedges use **Gmsh's**
//! orientation (the right-hand normal of the triangle (0,1,2) points into the
//! cell, towards (3,4,5)), because VTK's linear wedge is the mirror image of
//! every other format's; the VTU writer permutes wedges on output.
//!
//! Reference (local) coordinates:
//! * lines, quads, hexes: ξ ∈ [−1, 1]^d;
//! * triangles, tetrahedra: the unit simplex r, s, t ≥ 0, r + s + t ≤ 1;
//! * wedges: (r, s) in the unit triangle times t ∈ [−1, 1] (t = −1 at (0,1,2)).

use serde::{Deserialize, Serialize};

/// The type of a cell. See the module docs for node ordering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellType {
    /// 2-node line.
    Line2,
    /// 3-node line (ends, then middle).
    Line3,
    /// 3-node triangle.
    Tri3,
    /// 6-node triangle: corners, then mid-edges (0,1), (1,2), (2,0).
    Tri6,
    /// 4-node quadrilateral, counter-clockwise.
    Quad4,
    /// 8-node serendipity quadrilateral: corners, then mid-edges (0,1), (1,2), (2,3), (3,0).
    Quad8,
    /// 9-node Lagrange quadrilateral: as `Quad8`, then the centre.
    Quad9,
    /// 4-node tetrahedron; (1−0)×(2−0)·(3−0) > 0.
    Tet4,
    /// 10-node tetrahedron: corners, then mid-edges (0,1), (1,2), (2,0), (0,3), (1,3), (2,3).
    Tet10,
    /// 8-node hexahedron: bottom face (0,1,2,3) counter-clockwise seen from the top face (4,5,6,7).
    Hex8,
    /// 20-node serendipity hexahedron: corners, then the 12 mid-edges of [`CellType::edges`].
    Hex20,
    /// 27-node Lagrange hexahedron: as `Hex20`, then the face centres x−, x+, y−, y+, z−, z+, then the centre.
    Hex27,
    /// 6-node wedge (prism), Gmsh orientation (see module docs).
    Wedge6,
    /// 15-node wedge: corners, then mid-edges (0,1), (1,2), (2,0), (3,4), (4,5), (5,3), (0,3), (1,4), (2,5).
    Wedge15,
}

/// The geometric family of a cell: its reference domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shape {
    /// Segment [−1, 1].
    Line,
    /// Unit triangle.
    Triangle,
    /// Square [−1, 1]².
    Quadrilateral,
    /// Unit tetrahedron.
    Tetrahedron,
    /// Cube [−1, 1]³.
    Hexahedron,
    /// Unit triangle × [−1, 1] (a prism).
    Wedge,
}

impl Shape {
    /// Topological dimension.
    pub fn dim(self) -> usize {
        match self {
            Shape::Line => 1,
            Shape::Triangle | Shape::Quadrilateral => 2,
            _ => 3,
        }
    }

    /// Measure (length, area, volume) of the reference domain.
    pub fn reference_measure(self) -> f64 {
        match self {
            Shape::Line => 2.0,
            Shape::Triangle => 0.5,
            Shape::Quadrilateral => 4.0,
            Shape::Tetrahedron => 1.0 / 6.0,
            Shape::Hexahedron => 8.0,
            Shape::Wedge => 1.0,
        }
    }
}

/// Every cell type, for tables and tests (also [`CellType::ALL`]).
pub const ALL_CELL_TYPES: [CellType; 14] = [
    CellType::Line2,
    CellType::Line3,
    CellType::Tri3,
    CellType::Tri6,
    CellType::Quad4,
    CellType::Quad8,
    CellType::Quad9,
    CellType::Tet4,
    CellType::Tet10,
    CellType::Hex8,
    CellType::Hex20,
    CellType::Hex27,
    CellType::Wedge6,
    CellType::Wedge15,
];

const LINE_EDGES: &[[usize; 2]] = &[[0, 1]];
const TRI_EDGES: &[[usize; 2]] = &[[0, 1], [1, 2], [2, 0]];
const QUAD_EDGES: &[[usize; 2]] = &[[0, 1], [1, 2], [2, 3], [3, 0]];
const TET_EDGES: &[[usize; 2]] = &[[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]];
const HEX_EDGES: &[[usize; 2]] = &[
    [0, 1],
    [1, 2],
    [2, 3],
    [3, 0],
    [4, 5],
    [5, 6],
    [6, 7],
    [7, 4],
    [0, 4],
    [1, 5],
    [2, 6],
    [3, 7],
];
const WEDGE_EDGES: &[[usize; 2]] = &[
    [0, 1],
    [1, 2],
    [2, 0],
    [3, 4],
    [4, 5],
    [5, 3],
    [0, 3],
    [1, 4],
    [2, 5],
];

const TET_FACES: &[&[usize]] = &[&[0, 2, 1], &[0, 1, 3], &[1, 2, 3], &[0, 3, 2]];
/// Hex faces in the order of the Hex27 face-centre nodes 20..25: x−, x+, y−, y+, z−, z+.
const HEX_FACES: &[&[usize]] = &[
    &[0, 4, 7, 3],
    &[1, 2, 6, 5],
    &[0, 1, 5, 4],
    &[2, 3, 7, 6],
    &[0, 3, 2, 1],
    &[4, 5, 6, 7],
];
const WEDGE_FACES: &[&[usize]] = &[
    &[0, 2, 1],
    &[3, 4, 5],
    &[0, 1, 4, 3],
    &[1, 2, 5, 4],
    &[2, 0, 3, 5],
];
const TRI_FACES: &[&[usize]] = &[&[0, 1], &[1, 2], &[2, 0]];
const QUAD_FACES: &[&[usize]] = &[&[0, 1], &[1, 2], &[2, 3], &[3, 0]];
const LINE_FACES: &[&[usize]] = &[&[0], &[1]];

// Reference node coordinates. The quadratic tables extend the linear ones (corners
// first), so a linear type is a prefix of its quadratic one: mid-edge node
// `n_corners + e` is the middle of edge `e`, then (hex27) the face centres in the
// order of `HEX_FACES`, then the centre.
const LINE3: [[f64; 3]; 3] = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
const TRI6: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.5, 0.0, 0.0],
    [0.5, 0.5, 0.0],
    [0.0, 0.5, 0.0],
];
const QUAD9: [[f64; 3]; 9] = [
    [-1.0, -1.0, 0.0],
    [1.0, -1.0, 0.0],
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
    [0.0, -1.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 0.0, 0.0],
];
const TET10: [[f64; 3]; 10] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.5, 0.0, 0.0],
    [0.5, 0.5, 0.0],
    [0.0, 0.5, 0.0],
    [0.0, 0.0, 0.5],
    [0.5, 0.0, 0.5],
    [0.0, 0.5, 0.5],
];
const HEX27: [[f64; 3]; 27] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
    [0.0, -1.0, -1.0],
    [1.0, 0.0, -1.0],
    [0.0, 1.0, -1.0],
    [-1.0, 0.0, -1.0],
    [0.0, -1.0, 1.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [-1.0, 0.0, 1.0],
    [-1.0, -1.0, 0.0],
    [1.0, -1.0, 0.0],
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
    [-1.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, -1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, -1.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, 0.0],
];
const WEDGE15: [[f64; 3]; 15] = [
    [0.0, 0.0, -1.0],
    [1.0, 0.0, -1.0],
    [0.0, 1.0, -1.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [0.5, 0.0, -1.0],
    [0.5, 0.5, -1.0],
    [0.0, 0.5, -1.0],
    [0.5, 0.0, 1.0],
    [0.5, 0.5, 1.0],
    [0.0, 0.5, 1.0],
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
];

impl CellType {
    /// Every cell type, for tables and tests.
    pub const ALL: [CellType; 14] = ALL_CELL_TYPES;

    /// Nodes per cell.
    pub fn n_nodes(self) -> usize {
        use CellType::*;
        match self {
            Line2 => 2,
            Line3 => 3,
            Tri3 => 3,
            Tri6 => 6,
            Quad4 => 4,
            Quad8 => 8,
            Quad9 => 9,
            Tet4 => 4,
            Tet10 => 10,
            Hex8 => 8,
            Hex20 => 20,
            Hex27 => 27,
            Wedge6 => 6,
            Wedge15 => 15,
        }
    }

    /// Corner (vertex) nodes per cell.
    pub fn n_corners(self) -> usize {
        self.linear().n_nodes()
    }

    /// Topological dimension (1, 2 or 3).
    pub fn dim(self) -> usize {
        use CellType::*;
        match self {
            Line2 | Line3 => 1,
            Tri3 | Tri6 | Quad4 | Quad8 | Quad9 => 2,
            _ => 3,
        }
    }

    /// Geometric order of the cell: 1 (linear) or 2 (quadratic).
    pub fn order(self) -> usize {
        if self.linear() == self {
            1
        } else {
            2
        }
    }

    /// The linear type with the same corners.
    pub fn linear(self) -> CellType {
        use CellType::*;
        match self {
            Line2 | Line3 => Line2,
            Tri3 | Tri6 => Tri3,
            Quad4 | Quad8 | Quad9 => Quad4,
            Tet4 | Tet10 => Tet4,
            Hex8 | Hex20 | Hex27 => Hex8,
            Wedge6 | Wedge15 => Wedge6,
        }
    }

    /// The geometric family (reference domain).
    pub fn shape(self) -> Shape {
        use CellType::*;
        match self.linear() {
            Line2 => Shape::Line,
            Tri3 => Shape::Triangle,
            Quad4 => Shape::Quadrilateral,
            Tet4 => Shape::Tetrahedron,
            Hex8 => Shape::Hexahedron,
            _ => Shape::Wedge,
        }
    }

    /// Is this a simplex (line, triangle, tetrahedron)?
    pub fn is_simplex(self) -> bool {
        matches!(
            self.linear(),
            CellType::Line2 | CellType::Tri3 | CellType::Tet4
        )
    }

    /// VTK cell type id (`vtkCellType.h`).
    pub fn vtk_id(self) -> u8 {
        use CellType::*;
        match self {
            Line2 => 3,
            Line3 => 21,
            Tri3 => 5,
            Tri6 => 22,
            Quad4 => 9,
            Quad8 => 23,
            Quad9 => 28,
            Tet4 => 10,
            Tet10 => 24,
            Hex8 => 12,
            Hex20 => 25,
            Hex27 => 29,
            Wedge6 => 13,
            Wedge15 => 26,
        }
    }

    /// Gmsh element type number (MSH format).
    pub fn gmsh_id(self) -> u32 {
        use CellType::*;
        match self {
            Line2 => 1,
            Line3 => 8,
            Tri3 => 2,
            Tri6 => 9,
            Quad4 => 3,
            Quad8 => 16,
            Quad9 => 10,
            Tet4 => 4,
            Tet10 => 11,
            Hex8 => 5,
            Hex20 => 17,
            Hex27 => 12,
            Wedge6 => 6,
            Wedge15 => 18,
        }
    }

    /// The cell type of a Gmsh element type number, if supported.
    pub fn from_gmsh_id(id: u32) -> Option<CellType> {
        ALL_CELL_TYPES.iter().copied().find(|c| c.gmsh_id() == id)
    }

    /// Lower-case name (`"hex20"`).
    pub fn name(self) -> &'static str {
        use CellType::*;
        match self {
            Line2 => "line2",
            Line3 => "line3",
            Tri3 => "tri3",
            Tri6 => "tri6",
            Quad4 => "quad4",
            Quad8 => "quad8",
            Quad9 => "quad9",
            Tet4 => "tet4",
            Tet10 => "tet10",
            Hex8 => "hex8",
            Hex20 => "hex20",
            Hex27 => "hex27",
            Wedge6 => "wedge6",
            Wedge15 => "wedge15",
        }
    }

    /// Edges as pairs of local corner nodes; for quadratic types, mid-edge node
    /// `n_corners() + e` sits on edge `e`.
    pub fn edges(self) -> &'static [[usize; 2]] {
        use CellType::*;
        match self.linear() {
            Line2 => LINE_EDGES,
            Tri3 => TRI_EDGES,
            Quad4 => QUAD_EDGES,
            Tet4 => TET_EDGES,
            Hex8 => HEX_EDGES,
            _ => WEDGE_EDGES,
        }
    }

    /// Faces (facets, dimension `dim() − 1`) as local corner lists, ordered
    /// so that the right-hand normal points out of the cell (for 2-D cells:
    /// the edges counter-clockwise, so the outward normal is the tangent
    /// turned clockwise in the cell's plane).
    pub fn face_corners(self) -> &'static [&'static [usize]] {
        use CellType::*;
        match self.linear() {
            Line2 => LINE_FACES,
            Tri3 => TRI_FACES,
            Quad4 => QUAD_FACES,
            Tet4 => TET_FACES,
            Hex8 => HEX_FACES,
            _ => WEDGE_FACES,
        }
    }

    /// Number of faces (edges of 2-D cells, end points of lines).
    pub fn n_faces(self) -> usize {
        self.face_corners().len()
    }

    /// The cell type of face `f` (same order as this cell), or `None` for the end
    /// points of a line or an out-of-range index.
    pub fn face_type(self, f: usize) -> Option<CellType> {
        use CellType::*;
        let corners = self.face_corners().get(f)?.len();
        let quadratic = self.order() == 2;
        Some(match (self.dim(), corners, quadratic) {
            (1, _, _) => return None,
            (2, _, false) => Line2,
            (2, _, true) => Line3,
            (3, 3, false) => Tri3,
            (3, 3, true) => Tri6,
            (3, _, false) => Quad4,
            (3, _, true) => {
                if self == Hex27 {
                    Quad9
                } else {
                    Quad8
                }
            }
            _ => return None,
        })
    }

    /// Local node indices of face `f` in the face type's own ordering
    /// (corners, mid-edges, centre), outward-oriented; `None` if `f` is out of
    /// range or the cell is a line.
    pub fn face_nodes(self, f: usize) -> Option<Vec<usize>> {
        self.face_type(f)?;
        let corners = self.face_corners().get(f)?;
        let mut out: Vec<usize> = corners.to_vec();
        if self.order() == 2 && self.dim() >= 2 {
            let nc = self.n_corners();
            let k = corners.len();
            let closed = self.dim() == 3;
            let pairs = if closed { k } else { 1 };
            for i in 0..pairs {
                let (a, b) = (corners[i], corners[(i + 1) % k]);
                if let Some(e) = self
                    .edges()
                    .iter()
                    .position(|&[p, q]| (p == a && q == b) || (p == b && q == a))
                {
                    out.push(nc + e);
                }
            }
            if self == CellType::Hex27 {
                out.push(20 + f);
            }
        }
        Some(out)
    }

    /// Reference coordinates of the nodes (unused components are 0).
    pub fn reference_nodes(self) -> &'static [[f64; 3]] {
        use CellType::*;
        match self {
            Line2 => &LINE3[..2],
            Line3 => &LINE3,
            Tri3 => &TRI6[..3],
            Tri6 => &TRI6,
            Quad4 => &QUAD9[..4],
            Quad8 => &QUAD9[..8],
            Quad9 => &QUAD9,
            Tet4 => &TET10[..4],
            Tet10 => &TET10,
            Hex8 => &HEX27[..8],
            Hex20 => &HEX27[..20],
            Hex27 => &HEX27,
            Wedge6 => &WEDGE15[..6],
            Wedge15 => &WEDGE15,
        }
    }

    /// Permutation from this crate's ordering to VTK's: VTK node `i` is our node `p[i]`.
    pub fn to_vtk_permutation(self) -> Option<&'static [usize]> {
        match self {
            CellType::Wedge6 => Some(&[0, 2, 1, 3, 5, 4]),
            CellType::Wedge15 => Some(&[0, 2, 1, 3, 5, 4, 8, 7, 6, 11, 10, 9, 12, 14, 13]),
            _ => None,
        }
    }

    /// Permutation from Gmsh's ordering to this crate's: our node `i` is Gmsh node `p[i]`.
    pub fn from_gmsh_permutation(self) -> Option<&'static [usize]> {
        match self {
            CellType::Tet10 => Some(&[0, 1, 2, 3, 4, 5, 6, 7, 9, 8]),
            CellType::Hex20 => Some(&[
                0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15,
            ]),
            CellType::Hex27 => Some(&[
                0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15, 22, 23, 21,
                24, 20, 25, 26,
            ]),
            // Gmsh prism15 mid-edges: (0,1) (0,2) (0,3) (1,2) (1,4) (2,5) (3,4) (3,5) (4,5).
            CellType::Wedge15 => Some(&[0, 1, 2, 3, 4, 5, 6, 9, 7, 12, 14, 13, 8, 10, 11]),
            _ => None,
        }
    }
}

impl std::fmt::Display for CellType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
