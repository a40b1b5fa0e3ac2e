//! The acoustic domain of the FE chain: the committed coarse Gmsh fixture of the air around
//! wheel, rail and slab track (`crates/railnoise/data/mesh/fe_chain_air.msh`, made by
//! `crates/railnoise/data/mesh/fe_chain_air.py`), refined in Rust per band (each tetrahedron split in
//! eight, new boundary nodes projected onto the true wheel surface and the arc), made
//! quadratic (P2, mid-edge nodes on the wheel and the arc projected too), closed by
//! Astley–Leis infinite elements on the arc, and solved per band with one factorisation for
//! every right-hand side ([`BandSolver`]).

use std::collections::HashMap;
use std::time::Instant;

use railnoise_core::{c64, Air, Receiver};
use railnoise_fem::{FeSpace, LinearSolver, Par, SolverBackend};
use railnoise_helmholtz::infinite::Envelope;
use railnoise_helmholtz::model::{AcousticModel, InfiniteBoundary, ModelSpec, Solution};
use railnoise_helmholtz::HelmholtzError;
use railnoise_mesh::profile::wheel_dims;
use railnoise_mesh::{crh3_wheel_profile, CellBlock, CellType, Mesh, TrackSpec};

use super::FeChainError;
use crate::band_solver::{BandRhs, BandSolver, ReceiverPressures};
use crate::pipeline::PipelineError;

/// The coarse air fixture (MSH 4.1 binary), level 0 of the per-band refinement.
pub const FIXTURE: &[u8] = include_bytes!("../../data/mesh/fe_chain_air.msh");

/// Face sets of the air domain.
pub const WHEEL_SET: &str = "wheel_surface_air";
/// The rail's wall.
pub const RAIL_SET: &str = "rail_surface_air";
/// The slab track's exposed faces.
pub const SLAB_SET: &str = "track_surface_air";
/// The outer arc, where the infinite elements sit.
pub const ARC_SET: &str = "arc";

/// The true geometry new boundary nodes are projected onto, in the air's coordinates
/// (docs/conventions.md: x along the track, y lateral, z up, z = 0 rail top).
#[derive(Debug, Clone, PartialEq)]
pub struct AirGeometry {
    /// Radius of the quarter cylinder about the centre line at ground level, m.
    pub radius: f64,
    /// z of the ground (the axis of the arc), m.
    pub ground_z: f64,
    /// y of the wheel profile's axial origin (back face of the rim), m.
    pub wheel_y0: f64,
    /// z of the wheel axle in the air mesh (1 mm lower than in the structure: the fixture
    /// lowers the wheel into the rail so the air has no zero-angle gap at the contact), m.
    pub axle_z: f64,
    /// The wheel profile, (axial, radial), m.
    pub wheel_profile: Vec<[f64; 2]>,
    /// Length of the domain along x (rigid ends at ±length/2), m.
    pub length: f64,
}

impl AirGeometry {
    /// The geometry of the committed fixture.
    pub fn fixture() -> Self {
        let t = TrackSpec::default();
        AirGeometry {
            radius: 2.0,
            ground_z: t.ground(),
            wheel_y0: t.rail_y - wheel_dims::TAPING_LINE,
            axle_z: wheel_dims::ROLLING_RADIUS - 0.001,
            wheel_profile: crh3_wheel_profile(),
            length: 2.0 * t.span_m,
        }
    }

    /// The closest point of the wheel surface (the profile revolved about the axle).
    pub fn project_wheel(&self, p: [f64; 3]) -> [f64; 3] {
        let a = p[1] - self.wheel_y0;
        let (dx, dz) = (p[0], p[2] - self.axle_z);
        let r = dx.hypot(dz);
        if r < 1e-12 {
            return p;
        }
        let q = closest_on_polygon(&self.wheel_profile, [a, r]);
        let s = q[1] / r;
        [dx * s, self.wheel_y0 + q[0], self.axle_z + dz * s]
    }

    /// The closest point of the arc (radius about the axis y = 0, z = ground).
    pub fn project_arc(&self, p: [f64; 3]) -> [f64; 3] {
        let (y, z) = (p[1], p[2] - self.ground_z);
        let r = y.hypot(z);
        if r < 1e-12 {
            return p;
        }
        let s = self.radius / r;
        [p[0], y * s, self.ground_z + z * s]
    }

    fn project(&self, set: &str, p: [f64; 3]) -> [f64; 3] {
        match set {
            WHEEL_SET => self.project_wheel(p),
            ARC_SET => self.project_arc(p),
            _ => p,
        }
    }
}

/// The closest point to `p` on the closed polygon `poly`.
fn closest_on_polygon(poly: &[[f64; 2]], p: [f64; 2]) -> [f64; 2] {
    let mut best = (f64::INFINITY, p);
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 {
            (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [a[0] + t * d[0], a[1] + t * d[1]];
        let dist = (q[0] - p[0]).hypot(q[1] - p[1]);
        if dist < best.0 {
            best = (dist, q);
        }
    }
    best.1
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn tet_volume(n: &[[f64; 3]], c: &[usize]) -> f64 {
    let (a, b, cc, d) = (n[c[0]], n[c[1]], n[c[2]], n[c[3]]);
    dot(sub(b, a), cross(sub(cc, a), sub(d, a))) / 6.0
}

fn tets(m: &Mesh) -> Result<&[usize], FeChainError> {
    let r = m.region("air")?;
    match r.blocks.as_slice() {
        [b] if b.cell_type == CellType::Tet4 => Ok(&b.connectivity),
        _ => Err(FeChainError::AirMesh {
            message: "region \"air\" must be one block of linear tetrahedra".into(),
        }),
    }
}

fn tris(m: &Mesh, set: &str) -> Result<Vec<usize>, FeChainError> {
    let fs = m.face_set(set)?;
    let mut out = Vec::new();
    for b in &fs.blocks {
        if b.cell_type != CellType::Tri3 {
            return Err(FeChainError::AirMesh {
                message: format!("face set {set:?} must be linear triangles"),
            });
        }
        out.extend_from_slice(&b.connectivity);
    }
    Ok(out)
}

/// Orient every face-set triangle with its normal out of the air (into the solids, out
/// through the arc): the convention of `railnoise_helmholtz::NormalVelocity`.
pub fn orient_faces(m: &mut Mesh) -> Result<(), FeChainError> {
    let mut opposite: HashMap<[usize; 3], usize> = HashMap::new();
    for c in tets(m)?.chunks_exact(4) {
        for (f, o) in [
            ([1, 2, 3], 0),
            ([0, 2, 3], 1),
            ([0, 1, 3], 2),
            ([0, 1, 2], 3),
        ] {
            let mut k = [c[f[0]], c[f[1]], c[f[2]]];
            k.sort_unstable();
            opposite.insert(k, c[o]);
        }
    }
    let nodes = m.nodes.clone();
    for fs in m.face_sets.iter_mut() {
        for b in fs.blocks.iter_mut() {
            for t in b.connectivity.chunks_exact_mut(3) {
                let mut k = [t[0], t[1], t[2]];
                k.sort_unstable();
                let Some(&o) = opposite.get(&k) else {
                    return Err(FeChainError::AirMesh {
                        message: format!(
                            "face set {:?} has a triangle that bounds no tetrahedron",
                            fs.name
                        ),
                    });
                };
                let n = cross(sub(nodes[t[1]], nodes[t[0]]), sub(nodes[t[2]], nodes[t[0]]));
                if dot(n, sub(nodes[o], nodes[t[0]])) > 0.0 {
                    t.swap(1, 2);
                }
            }
        }
    }
    Ok(())
}

/// The coarse fixture (level 0), its faces oriented out of the air.
pub fn coarse_air() -> Result<Mesh, FeChainError> {
    let mut m = railnoise_mesh::gmsh::parse_msh(FIXTURE, "fe_chain_air.msh")?;
    orient_faces(&mut m)?;
    Ok(m)
}

/// Split every tetrahedron in eight (Bey's rule: four corner tets and the inner octahedron
/// cut along its shortest diagonal) and every face-set triangle in four. Midpoints of edges
/// on the wheel and the arc are projected onto the true surfaces of `g`; a projection that
/// would invert a cell is undone. Returns the mesh and the number of undone projections.
pub fn refine(m: &Mesh, g: &AirGeometry) -> Result<(Mesh, usize), FeChainError> {
    let conn = tets(m)?;
    let mut nodes = m.nodes.clone();
    let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
    let mut midpoint = |a: usize, b: usize, nodes: &mut Vec<[f64; 3]>| -> usize {
        let key = (a.min(b), a.max(b));
        *mid.entry(key).or_insert_with(|| {
            let (p, q) = (nodes[a], nodes[b]);
            nodes.push([
                0.5 * (p[0] + q[0]),
                0.5 * (p[1] + q[1]),
                0.5 * (p[2] + q[2]),
            ]);
            nodes.len() - 1
        })
    };
    let mut out = Vec::with_capacity(conn.len() * 8);
    for c in conn.chunks_exact(4) {
        let v = [c[0], c[1], c[2], c[3]];
        let mut e = [[0usize; 4]; 4];
        for i in 0..4 {
            for j in (i + 1)..4 {
                let k = midpoint(v[i], v[j], &mut nodes);
                e[i][j] = k;
                e[j][i] = k;
            }
        }
        for i in 0..4 {
            let mut t = [v[i], 0, 0, 0];
            let mut k = 1;
            for j in 0..4 {
                if j != i {
                    t[k] = e[i][j];
                    k += 1;
                }
            }
            out.extend_from_slice(&t);
        }
        // the octahedron: diagonals (0-1, 2-3), (0-2, 1-3), (0-3, 1-2)
        let diagonals = [(0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2)];
        let len = |p: usize, q: usize, r: usize, s: usize| {
            let d = sub(nodes[e[p][q]], nodes[e[r][s]]);
            dot(d, d)
        };
        let (p, q, r, s) = diagonals
            .into_iter()
            .min_by(|a, b| len(a.0, a.1, a.2, a.3).total_cmp(&len(b.0, b.1, b.2, b.3)))
            .unwrap_or(diagonals[0]);
        let ring = [e[p][r], e[r][q], e[q][s], e[s][p]];
        for i in 0..4 {
            out.extend_from_slice(&[e[p][q], e[r][s], ring[i], ring[(i + 1) % 4]]);
        }
    }
    // orient each child positively, before any node moves off its chord
    let mut vol0 = Vec::with_capacity(out.len() / 4);
    for t in out.chunks_exact_mut(4) {
        if tet_volume(&nodes, t) < 0.0 {
            t.swap(2, 3);
        }
        vol0.push(tet_volume(&nodes, t));
    }
    let mut face_sets = Vec::new();
    let mut moved: HashMap<usize, [f64; 3]> = HashMap::new();
    for fs in &m.face_sets {
        let t = tris(m, &fs.name)?;
        let mut split = Vec::with_capacity(t.len() * 4);
        for f in t.chunks_exact(3) {
            let (a, b, c) = (f[0], f[1], f[2]);
            let (ab, bc, ca) = (
                midpoint(a, b, &mut nodes),
                midpoint(b, c, &mut nodes),
                midpoint(c, a, &mut nodes),
            );
            split.extend_from_slice(&[a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca]);
            for k in [ab, bc, ca] {
                if moved.contains_key(&k) {
                    continue; // shared by two faces: projected once
                }
                let p = nodes[k];
                let q = g.project(&fs.name, p);
                if q != p {
                    moved.insert(k, p);
                    nodes[k] = q;
                }
            }
        }
        face_sets.push((fs.name.clone(), split));
    }
    // undo projections that invert a cell
    let mut undone = 0;
    let original = moved;
    // putting a node back can fold a neighbour: repeat until none folds (each pass puts at
    // least one node back, so this ends)
    for _ in 0..=original.len() {
        let mut undo = Vec::new();
        for (t, v0) in out.chunks_exact(4).zip(&vol0) {
            if tet_volume(&nodes, t) <= 0.2 * v0 {
                undo.extend(
                    t.iter()
                        .copied()
                        .filter(|n| original.get(n).is_some_and(|p| nodes[*n] != *p)),
                );
            }
        }
        if undo.is_empty() {
            break;
        }
        for n in undo {
            if let Some(p) = original.get(&n) {
                if nodes[n] != *p {
                    nodes[n] = *p;
                    undone += 1;
                }
            }
        }
    }
    let mut r = Mesh::new();
    r.nodes = nodes;
    r.add_region("air", vec![CellBlock::new(CellType::Tet4, out)])?;
    for (name, c) in face_sets {
        r.add_face_set(&name, vec![CellBlock::new(CellType::Tri3, c)])?;
    }
    orient_faces(&mut r)?;
    Ok((r, undone))
}

/// The P2 space of a linear air mesh, with the mid-edge nodes of the wheel and the arc
/// projected onto the true surfaces (isoparametric curved boundary).
pub fn p2_space(m: &Mesh, g: &AirGeometry) -> Result<FeSpace, FeChainError> {
    let mut space = FeSpace::from_mesh(m, 1)?.to_quadratic(false)?;
    let mut moves = Vec::new();
    for set in [WHEEL_SET, ARC_SET] {
        for fb in space.face_set(set)? {
            for f in 0..fb.len() {
                for &n in &fb.nodes(f)[3..] {
                    moves.push((n, set));
                }
            }
        }
    }
    let chord: HashMap<usize, [f64; 3]> = moves
        .iter()
        .filter_map(|&(n, _)| space.nodes().get(n).map(|p| (n, *p)))
        .collect();
    {
        let nodes = space.nodes_mut();
        for (n, set) in moves {
            if let Some(p) = nodes.get_mut(n) {
                *p = g.project(set, *p);
            }
        }
    }
    // a curved face must not fold its cell: where det J drops below a fifth of the straight
    // cell's anywhere a quadrature rule samples it, the cell's mid-nodes go back to the chords
    // each pass puts at least one node back, so this ends
    for _ in 0..=chord.len() {
        let mut undo = Vec::new();
        for b in space.blocks() {
            let et = b.element();
            let nn = et.n_nodes();
            let mut samples: Vec<[f64; 3]> = Vec::new();
            for degree in [2, 4, 6] {
                let rule = railnoise_fem::QuadratureRule::new(et.shape(), degree)?;
                samples.extend_from_slice(rule.points());
            }
            // the reference tet's vertices and mid-edges
            let v = [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ];
            for i in 0..4 {
                samples.push(v[i]);
                for j in (i + 1)..4 {
                    samples.push([
                        0.5 * (v[i][0] + v[j][0]),
                        0.5 * (v[i][1] + v[j][1]),
                        0.5 * (v[i][2] + v[j][2]),
                    ]);
                }
            }
            let mut xs = vec![[0.0; 3]; nn];
            let mut dn = vec![[0.0; 3]; nn];
            for e in 0..b.len() {
                let cell = b.nodes(e);
                if !cell.iter().any(|n| chord.contains_key(n)) {
                    continue;
                }
                space.gather_coords(cell, &mut xs);
                let straight = 6.0 * tet_volume(&xs, &[0, 1, 2, 3]).abs();
                let bad = samples.iter().any(|q| {
                    et.shape_gradients(*q, &mut dn);
                    railnoise_fem::Jacobian::from_gradients(3, &xs, &dn).det < 0.2 * straight
                });
                if bad {
                    undo.extend(cell.iter().copied().filter(|n| {
                        chord
                            .get(n)
                            .is_some_and(|c| space.nodes().get(*n) != Some(c))
                    }));
                }
            }
        }
        if undo.is_empty() {
            break;
        }
        let nodes = space.nodes_mut();
        for n in undo {
            if let (Some(p), Some(c)) = (nodes.get_mut(n), chord.get(&n)) {
                *p = *c;
            }
        }
    }
    Ok(space)
}

/// Edge-length statistics of a linear tetrahedral mesh: (largest edge, largest edge of the
/// cells within `near` m of the contact point (0, rail_y, 0)).
pub fn edge_sizes(m: &Mesh, near: f64) -> Result<(f64, f64), FeChainError> {
    let rail_y = TrackSpec::default().rail_y;
    let (mut h, mut hn) = (0.0f64, 0.0f64);
    for c in tets(m)?.chunks_exact(4) {
        let mut l = 0.0f64;
        let mut close = false;
        for i in 0..4 {
            let p = m.nodes[c[i]];
            if p[0].hypot(p[1] - rail_y).hypot(p[2]) < near {
                close = true;
            }
            for j in (i + 1)..4 {
                let d = sub(p, m.nodes[c[j]]);
                l = l.max(dot(d, d).sqrt());
            }
        }
        h = h.max(l);
        if close {
            hn = hn.max(l);
        }
    }
    Ok((h, hn))
}

/// Timings and size of one band's solve.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolveStats {
    /// Seconds: system fill and numeric factorisation.
    pub factorise_s: f64,
    /// Seconds: right-hand sides, triangular solves and receiver evaluation.
    pub solve_s: f64,
}

/// One refinement level of the air domain, assembled and analysed: the [`BandSolver`] of the
/// FE chain.
pub struct AirDomain {
    /// Refinement level (0: the fixture).
    pub level: usize,
    /// The linear mesh of this level (for the VTU files).
    pub mesh: Mesh,
    /// The acoustic model (P2 + infinite elements).
    pub model: AcousticModel,
    /// Largest edge of the linear mesh, m.
    pub h_max: f64,
    /// Largest edge of the cells within 0.5 m of the contact, m.
    pub h_near: f64,
    /// Seconds: refinement, P2 space, assembly and symbolic analysis.
    pub build_s: f64,
    /// Timing of the last band.
    pub last: SolveStats,
    /// The true geometry (the arc, the length) the mesh approximates.
    pub geometry: AirGeometry,
    solver: Box<dyn LinearSolver<c64>>,
    receivers: Vec<Receiver>,
}

impl AirDomain {
    /// Level `level` of the fixture (`mesh`: that level's linear mesh), with infinite
    /// elements of radial order `ie_order` on the arc, evaluated at `receivers`.
    pub fn new(
        level: usize,
        mesh: Mesh,
        g: &AirGeometry,
        air: Air,
        ie_order: usize,
        receivers: Vec<Receiver>,
    ) -> Result<Self, FeChainError> {
        Self::with_backend(
            level,
            mesh,
            g,
            air,
            ie_order,
            receivers,
            &SolverBackend::FaerLu,
        )
    }

    /// [`AirDomain::new`] with the sparse direct solver `backend` (the scenario's
    /// `acoustic_domain.solver`).
    pub fn with_backend(
        level: usize,
        mesh: Mesh,
        g: &AirGeometry,
        air: Air,
        ie_order: usize,
        receivers: Vec<Receiver>,
        backend: &SolverBackend,
    ) -> Result<Self, FeChainError> {
        let t0 = Instant::now();
        let (h_max, h_near) = edge_sizes(&mesh, 0.5)?;
        let space = p2_space(&mesh, g)?;
        let spec = ModelSpec {
            air,
            absorption_np_per_m: 0.0,
            admittance: vec![],
            infinite: Some(InfiniteBoundary {
                face_set: ARC_SET.into(),
                envelope: Envelope::cylinder_along_x(0.0, g.ground_z),
                order: ie_order,
            }),
        };
        let model = AcousticModel::new(space, spec)?;
        let solver = model.analysed_solver_with(Par::rayon(0), backend)?;
        Ok(AirDomain {
            level,
            mesh,
            model,
            h_max,
            h_near,
            build_s: t0.elapsed().as_secs_f64(),
            last: SolveStats::default(),
            geometry: g.clone(),
            solver,
            receivers,
        })
    }

    /// Unknowns (P2 nodes and infinite-element radial DOFs).
    pub fn n_dofs(&self) -> usize {
        self.model.n_dofs()
    }

    /// Factorise at `band_hz` and solve every right-hand side; the full solutions
    /// ([`AcousticModel::solve_many`]: one factorisation for all of them).
    pub fn solve_full(
        &mut self,
        band_hz: f64,
        rhs: &[BandRhs<'_>],
    ) -> Result<Vec<Solution>, FeChainError> {
        let many = self
            .model
            .solve_many(band_hz, rhs, self.solver.as_mut())
            .map_err(|e| match e {
                HelmholtzError::SolverFailed { source, .. } => FeChainError::Solve {
                    band_hz,
                    source: *source,
                },
                other => FeChainError::Helmholtz(other),
            })?;
        self.last = SolveStats {
            factorise_s: many.factorise_s,
            solve_s: many.solve_s,
        };
        Ok(many.solutions)
    }

    /// Solve every right-hand side with the factorisation of the last [`AirDomain::solve_full`]
    /// (at `band_hz`, which must be that band's): new right-hand sides only, for the
    /// iterations of the partitioned strong coupling.
    pub fn solve_again(
        &self,
        band_hz: f64,
        rhs: &[BandRhs<'_>],
    ) -> Result<Vec<Solution>, FeChainError> {
        let medium = self.model.harmonic(band_hz)?;
        let space = self.model.space();
        rhs.iter()
            .map(|r| {
                let mut p = vec![c64::new(0.0, 0.0); self.model.n_dofs()];
                r.source.add_to_rhs(r.omega, space, &mut p)?;
                self.solver
                    .solve_in_place(&mut p)
                    .map_err(|source| FeChainError::Solve { band_hz, source })?;
                Ok(Solution {
                    p,
                    medium,
                    solve_s: 0.0,
                })
            })
            .collect()
    }

    /// The pressure of `sol` at a receiver; the half model's symmetry plane y = 0 mirrors
    /// receivers at y < 0 (the arc beyond 90°) onto y > 0.
    pub fn pressure_at(&self, sol: &Solution, r: &Receiver) -> Result<c64, FeChainError> {
        let x = [r.x, r.y.abs(), r.z];
        Ok(self.model.evaluate(sol, x)?)
    }
}

impl BandSolver for AirDomain {
    fn receivers(&self) -> &[Receiver] {
        &self.receivers
    }

    fn solve_band(
        &mut self,
        band_hz: f64,
        rhs: &[BandRhs<'_>],
    ) -> Result<Vec<ReceiverPressures>, PipelineError> {
        let sols = self.solve_full(band_hz, rhs).map_err(Box::new)?;
        let mut out = Vec::with_capacity(sols.len());
        for s in &sols {
            let p = self
                .receivers
                .iter()
                .map(|r| self.pressure_at(s, r))
                .collect::<Result<Vec<_>, _>>()
                .map_err(Box::new)?;
            out.push(p);
        }
        Ok(out)
    }

    fn fe_space(&self) -> &FeSpace {
        self.model.space()
    }

    /// Inside the half model: |x| ≤ length/2, y ≥ 0, z ≥ ground and within the arc's
    /// radius (the domain is convex in x and in (y, z), so the corners decide).
    fn encloses(&self, lo: [f64; 3], hi: [f64; 3]) -> bool {
        let g = &self.geometry;
        let half = g.length / 2.0;
        let tol = 1e-9 * g.radius;
        (0..8).all(|c| {
            let p = [
                if c & 1 == 0 { lo[0] } else { hi[0] },
                if c & 2 == 0 { lo[1] } else { hi[1] },
                if c & 4 == 0 { lo[2] } else { hi[2] },
            ];
            p[0].abs() <= half + tol
                && p[1] >= -tol
                && p[2] >= g.ground_z - tol
                && p[1].hypot(p[2] - g.ground_z) <= g.radius + tol
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn worst_det(space: &FeSpace) -> (f64, usize) {
        let mut worst = (f64::INFINITY, 0);
        let mut k = 0;
        for b in space.blocks() {
            let et = b.element();
            let nn = et.n_nodes();
            let rule = railnoise_fem::QuadratureRule::new(et.shape(), 4).unwrap();
            let mut xs = vec![[0.0; 3]; nn];
            let mut dn = vec![[0.0; 3]; nn];
            for e in 0..b.len() {
                space.gather_coords(b.nodes(e), &mut xs);
                let straight = 6.0 * tet_volume(&xs, &[0, 1, 2, 3]);
                for q in rule.points() {
                    et.shape_gradients(*q, &mut dn);
                    let d = railnoise_fem::Jacobian::from_gradients(3, &xs, &dn).det / straight;
                    if d < worst.0 {
                        worst = (d, k);
                    }
                }
                k += 1;
            }
        }
        worst
    }

    #[test]
    fn fixture_and_its_refinement_give_valid_curved_p2_cells() {
        let g = AirGeometry::fixture();
        let m0 = coarse_air().unwrap();
        let r = m0.validate().unwrap();
        assert!(r.inverted.is_empty(), "{:?}", r.inverted.first());
        let s0 = FeSpace::from_mesh(&m0, 1)
            .unwrap()
            .to_quadratic(false)
            .unwrap();
        let (w, k) = worst_det(&s0);
        assert!(w > 0.99, "straight P2: det ratio {w} in cell {k}");
        let s = p2_space(&m0, &g).unwrap();
        let (w, k) = worst_det(&s);
        assert!(w > 0.19, "curved P2: det ratio {w} in cell {k}");
        // one split: 8× the cells, the same air volume up to the wheel's and the arc's
        // curvature, the arc's area closer to the true quarter cylinder's
        let (m1, _undone) = refine(&m0, &g).unwrap();
        let vol = |m: &Mesh| -> f64 {
            tets(m)
                .unwrap()
                .chunks_exact(4)
                .map(|c| tet_volume(&m.nodes, c))
                .sum()
        };
        assert_eq!(tets(&m1).unwrap().len(), 8 * tets(&m0).unwrap().len());
        let bad: Vec<f64> = tets(&m1)
            .unwrap()
            .chunks_exact(4)
            .map(|c| tet_volume(&m1.nodes, c))
            .filter(|v| *v <= 0.0)
            .collect();
        assert!(
            bad.is_empty(),
            "{} cells, {:?}, undone {_undone}",
            bad.len(),
            &bad[..bad.len().min(5)]
        );
        assert!(
            (vol(&m1) / vol(&m0) - 1.0).abs() < 5e-3,
            "{} {}",
            vol(&m1),
            vol(&m0)
        );
        let exact = std::f64::consts::FRAC_PI_2 * g.radius * g.length;
        let a0 = m0.face_set_measure(ARC_SET).unwrap();
        let a1 = m1.face_set_measure(ARC_SET).unwrap();
        assert!(
            (a1 - exact).abs() < 0.3 * (a0 - exact).abs(),
            "{a0} {a1} {exact}"
        );
        let m1b = m1.validate().unwrap();
        assert!(m1b.inverted.is_empty());
    }
}
