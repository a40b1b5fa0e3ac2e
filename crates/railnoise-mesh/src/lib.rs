//! # railnoise-mesh: meshes and geometry of the wheel–rail region
//!
//! The structural, acoustic and flow stages take their geometry from this crate.
//!
//! ## The mesh contract
//!
//! A [`Mesh`] is
//! * `nodes: Vec<[f64; 3]>`, coordinates in metres, axes per `docs/conventions.md`
//!   (x along the track, y lateral from the track centre line, z up, z = 0 at the rail top);
//! * `regions: Vec<Region>`: named volume (or, for a 2-D mesh, area) regions, each a list of
//!   [`CellBlock`]s (one cell type per block, flat connectivity);
//! * `face_sets: Vec<FaceSet>`: named boundary or interface faces, stored as surface cells
//!   (line cells for 2-D meshes), oriented so that the right-hand normal points out of the
//!   region they bound;
//! * `node_sets: Vec<NodeSet>`: named node lists (e.g. the wheel–rail contact pair).
//!
//! Every region, face set and node set has a stable `u32` id (the Gmsh physical tag on
//! import, creation order in the generators) and a unique name. The global cell index runs
//! over regions, then blocks, then cells; VTU cell data follow it.
//!
//! ## Cell types and node ordering
//!
//! | type | nodes | VTK id | Gmsh id | ordering |
//! |---|---|---|---|---|
//! | line2 / line3 | 2 / 3 | 3 / 21 | 1 / 8 | ends, then middle |
//! | tri3 / tri6 | 3 / 6 | 5 / 22 | 2 / 9 | VTK = Gmsh |
//! | quad4 / quad8 / quad9 | 4 / 8 / 9 | 9 / 23 / 28 | 3 / 16 / 10 | VTK = Gmsh |
//! | tet4 / tet10 | 4 / 10 | 10 / 24 | 4 / 11 | VTK (Gmsh swaps nodes 8, 9) |
//! | hex8 / hex20 / hex27 | 8 / 20 / 27 | 12 / 25 / 29 | 5 / 17 / 12 | VTK (Gmsh permuted on import) |
//! | wedge6 / wedge15 | 6 / 15 | 13 / 26 | 6 / 18 | Gmsh corners, VTK-style edge order; permuted to VTK on output |
//!
//! Mid-edge node `n_corners + e` sits on edge `e` of [`CellType::edges`]. Wedges keep
//! Gmsh's orientation (the triangle (0,1,2) turns counter-clockwise seen from (3,4,5)),
//! since VTK's linear wedge is the mirror image of every other format's.
//! Reference coordinates: [−1, 1]^d for lines, quads and hexes; the unit simplex for
//! triangles and tetrahedra; unit triangle × [−1, 1] for wedges ([`Shape`]). [`shape`] has
//! the Lagrange basis ([`CellType::shape_functions`]), Jacobians and quadrature; railnoise-fem
//! uses `CellType` as its element catalogue and this basis for the solution, so there is one
//! reference element and one basis in the workspace.
//!
//! ## Validation
//!
//! [`Mesh::validate`] returns an error for structural defects (node index out of range,
//! non-finite coordinate, bad connectivity length) and otherwise a [`ValidationReport`]:
//! inverted cells (det J < 0 at a node or the centre) and degenerate cells
//! (|det J| < 1e-12 h^d), each with its global index and the Jacobian value; unused nodes;
//! duplicate nodes. [`ValidationReport::cells_ok`] turns the first bad cell into a
//! [`MeshError::BadCell`].
//!
//! ## VTU export
//!
//! [`VtuWriter`] writes ASCII XML `.vtu` with point and cell data, scalars and vectors;
//! complex fields become `_re`, `_im`, `_abs` and `_arg` (phase, rad) arrays. Region cells
//! are written in global order with a `region_id` cell array; face sets can be written as
//! their own mesh through [`Mesh::face_set_mesh`].
//!
//! ## Generators ([`generate`])
//!
//! * [`box_mesh`]: graded structured box ([`Axis::graded`]: geometric cell growth), hex8,
//!   hex20, hex27, or tet4/tet10 by the conforming Kuhn split (6 tets per hex); face sets
//!   `x_min` … `z_max`.
//! * [`spherical_shell`]: cubed-sphere shell (no polar singularity), full, half, quarter
//!   or octant with `symmetry_*` face sets, `inner`, `outer`.
//! * [`cylindrical_shell`]: annulus about the x axis over any angle, extruded along x.
//! * [`quarter_cylinder_ogrid`]: the y ≥ 0, z ≥ 0 quarter cylinder as an O-grid (square core
//!   and two curved patches) with `arc`, `symmetry_y0`, `bottom_z0`.
//! * Quadratic nodes are placed at the image of the parametric mid-points, so curved
//!   boundaries carry them on the true surface; the shell volumes then converge at rate 4
//!   (quadratic) and 2 (linear) — `tests/generators.rs` measures it.
//! * [`WavelengthSizing`]: h = c/(f_max·n) for meshes of air (the seed: 10 per wavelength).
//!
//! ## Profiles, sweeps and the seed's track ([`profile`], [`track`])
//!
//! * [`chn60_profile`]: the CHN60 rail section as a counter-clockwise polygon in (y, z), m,
//!   z = 0 at the rail top, y = 0 on the rail's centre line — for immersed-boundary use by
//!   the flow solver and for meshing. Meshed with h = 4 mm its section is A = 77.23 cm²
//!   (−0.3 % of 77.45), I_y = 3251 cm⁴ (+1.1 % of 3217), I_z = 519 cm⁴ (−1.0 % of 524),
//!   centroid 80.1 mm above the foot (standard 81 mm); [`section_properties`] computes them.
//! * [`crh3_wheel_profile`]: a 920 mm CRH3-type wheel (rim, web, hub) in (axial, radial).
//! * [`triangulate`]: constrained Delaunay triangulation of a polygon with holes (spade) with
//!   Ruppert-type refinement (area ≤ √3/4 h², minimum angle 25°), graded from `h_holes` to
//!   `h`; tri3 or tri6.
//! * [`sweep`], [`extrude_x`], [`revolve_about_y`]: tri3/6 → wedge6/15, quad4/8/9 →
//!   hex8/20/27, with graded layers; revolved quadratic nodes lie on the true circles.
//! * [`track_mesh`] = [`rail_mesh`] + [`slab_mesh`]: the half model (y ≥ 0) of the seed —
//!   CHN60 rail over `spans` fastener spans of 0.65 m; CRTS II slab 200 mm, CA mortar 30 mm,
//!   base plate 300 mm (conforming hexes); face sets `fastener_K_rail` (under the foot) and
//!   `fastener_K_slab` (on the slab top) for K = 1..spans, so parallel springs can join them;
//!   `rail_surface`, `track_surface` (radiating), `base_bottom` (fixed), `symmetry_y0`, ends.
//! * [`wheel_mesh`], [`seed_structure`]: the wheel by revolution; the node set
//!   `wheel_rail_contact` = [wheel node, rail node] at (0, rail_y, 0).
//! * [`acoustic_domain`]: the quarter cylinder of radius 4.25 m about the track centre line
//!   at ground level, body-fitted around rail and slab track (wedges), with `rail_surface_air`,
//!   `track_surface_air`, `arc` (for infinite elements), `symmetry_y0`, `ground`, ends.
//!
//! ## Gmsh, surfaces and point location
//!
//! * [`read_msh`]: MSH 4.1, ASCII and binary (either endianness); physical groups become
//!   regions, face sets and node sets with the physical tags as ids; Gmsh node orders are
//!   permuted to this crate's. Errors carry the line (ASCII) or byte offset (binary).
//!   [`write_msh`] writes ASCII 4.1 back. `fixtures/mesh/box_sphere.geo` made the fixtures.
//! * [`boundary_faces`], [`interface_faces`]: faces of one cell, or shared by two regions,
//!   outward-oriented; [`Mesh::face_set_geometry`] gives centroids, unit normals and areas.
//! * [`PointLocator`]: an R-tree (rstar) of cell bounding boxes; `locate` inverts the
//!   isoparametric map by Newton's method and returns the cell and local coordinates;
//!   `closest` projects onto surface cells. [`PointCloudLocator`]: the nearest of a cloud of
//!   sample points (cell centres of an external LES), on the same R-tree. [`Transfer`] is the resulting sparse
//!   interpolation operator from one surface's nodes to another's (non-conforming
//!   structure–air coupling): build once, apply at every frequency.
//!
//! ## Cost
//!
//! Generation, validation and surface extraction are O(N) in the number of cells (surface
//! extraction sorts the 4–6 N face keys, O(N log N), in parallel with rayon); building the
//! R-tree is O(N log N) and each query O(log N). On the project's 2-core machine
//! (`cargo bench -p railnoise-benches --bench mesh`): a graded 100³ hex8 box (10^6 cells)
//! with its six face sets in 2.9 s, a 6·55³ ≈ 10^6-cell tet4 box in 1.6 s, the R-tree of
//! 10^6 hexes in 1.1 s, and 10^4 point locations in 26 ms. Meshing a polygon costs
//! O(n log n) in its triangles.
//!
//! ## Current limitations
//!
//! * VTU output is ASCII only (no base64/appended binary); a 10^6-cell file is ~100 MB.
//! * 2-D cells embedded in 3-D are checked for inversion only against a coordinate plane
//!   normal (planar meshes) or their own centre normal (folded cells).
//! * The acoustic domain is body-fitted around the rail and the slab track only; the wheel
//!   is not cut out of the air (that needs a 3-D mesher: import a Gmsh mesh with
//!   [`read_msh`]). Pyramids and prism18 are not supported (Gmsh import rejects them).
//! * Profiles are polygons: the CHN60 fillets are polylines and its web is straight (the
//!   standard's R400 flanks are not modelled); the rail stands upright (no 1:40 cant). The
//!   wheel is CRH3-*type* (typical dimensions, not a drawing).
//! * The track is a half model (y ≥ 0, one rail); fasteners sit at span centres, so the
//!   contact at x = 0 is mid-span for an even number of spans. The rail and the slab are
//!   not node-conforming (springs join the footprints).
//! * Mesh sizing is uniform per part (h, h_slab, h_near/h_far): no a-posteriori adaptivity.
//! * Gmsh import needs nodes without parametric coordinates and, in binary files, no
//!   sections other than MeshFormat, PhysicalNames, Entities, Nodes and Elements.

pub mod cell;
mod error;
pub mod generate;
pub mod gmsh;
pub mod locate;
mod mesh;
pub mod profile;
pub mod shape;
pub mod surface;
pub mod track;
mod vtu;

pub use cell::{CellType, Shape, ALL_CELL_TYPES};
pub use error::MeshError;
pub use generate::{
    box_mesh, cylindrical_shell, quarter_cylinder_ogrid, spherical_shell, structured_block, Axis,
    SphereSector, WavelengthSizing,
};
pub use gmsh::{read_msh, write_msh};
pub use locate::{Location, PointCloudLocator, PointLocator, Transfer};
pub use mesh::{BadCell, CellBlock, CellRef, FaceSet, Mesh, NodeSet, Region, ValidationReport};
pub use profile::{
    chn60_profile, crh3_wheel_profile, extrude_x, revolve_about_y, section_properties, sweep,
    triangulate, SectionProperties, TriangulateOptions,
};
pub use surface::{boundary_faces, interface_faces, BoundaryFace, FaceGeometry};
pub use track::{
    acoustic_domain, rail_mesh, seed_structure, slab_mesh, track_mesh, wheel_mesh,
    AcousticDomainSpec, TrackSpec,
};
pub use vtu::{Field, VtuWriter};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
