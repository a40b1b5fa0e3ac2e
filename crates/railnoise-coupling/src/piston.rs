//! Verification of the one-way transfer end to end: a baffled circular piston
//! (`railnoise verify piston`).
//!
//! A rigid piston of radius a in the rigid plane z = 0 vibrates with uniform
//! normal velocity v0 into the half space z > 0. Under e^{+iωt} the Rayleigh
//! integral p = (iωρ/2π) ∫ v0 e^{−ikR}/R dS gives on the axis the closed form
//!
//! p(z) = ρc v0 (e^{−ikz} − e^{−ik√(z² + a²)}).
//!
//! The air domain is the octant x, y, z ≥ 0 of the half ball r ≤ R (the
//! planes x = 0 and y = 0 are symmetry planes, z = 0 the baffle: all rigid,
//! natural), closed by spherical Astley–Leis infinite elements on r = R. Its
//! mesh is a cubed-sphere ball of radius a (a core cube and three patches)
//! inside the helmholtz verification's spherical shell a ≤ r ≤ R, so the
//! piston rim r = a is a mesh line of the baffle, Q2 hexahedra with nodes on
//! the true spheres. The velocity comes from a *non-conforming* "structure":
//! a steel quarter disc (hex20, its own O-grid with other divisions and core
//! size) whose top face carries the nodal displacement u_z = v0/(iω),
//! transferred by [`crate::OneWayTransfer`] onto the air's `piston` faces.
//!
//! Measured: the relative discrete L2 error of p over on-axis receivers at
//! z/a ∈ {0.25, 0.5, 0.75, 1, 1.25} (FE region) and {2.5, 4, 7, 10, 20}
//! (infinite-element region) and the same split by region.

use std::f64::consts::FRAC_PI_4;
use std::time::Instant;

use railnoise_core::{c64, Air};
use railnoise_fem::{FeSpace, Par};
use railnoise_helmholtz::exact::Harmonic;
use railnoise_helmholtz::infinite::{Envelope, MAX_RADIAL_ORDER};
use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec};
use railnoise_mesh::generate::{
    drop_unused_nodes, spherical_shell, structured_block, Axis, SphereSector,
};
use railnoise_mesh::{boundary_faces, CellBlock, CellType, Mesh};
use serde::{Deserialize, Serialize};

use crate::error::{check_range, CouplingError};
use crate::one_way::{OneWayTransfer, SurfaceMotion};

/// Piston radius of the case, m.
pub const PISTON_RADIUS: f64 = 0.1;

/// Options of `railnoise verify piston`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PistonOptions {
    /// ka (wavenumber × piston radius), (0, 10].
    pub ka: f64,
    /// Elements per wavelength on the outer sphere (element size λ/E, at most a/2).
    pub elements_per_wavelength: f64,
    /// Outer radius R of the FE domain in piston radii, [1.25, 10].
    pub outer_radius: f64,
    /// Radial order of the infinite elements, 1..=10.
    pub ie_order: usize,
}

impl Default for PistonOptions {
    fn default() -> Self {
        PistonOptions {
            ka: 2.0,
            elements_per_wavelength: 8.0,
            outer_radius: 1.5,
            ie_order: 8,
        }
    }
}

/// The answer of `railnoise verify piston`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PistonReport {
    /// Relative discrete L2 error of the on-axis pressure, all receivers.
    pub rel_error_on_axis: f64,
    /// The same over the receivers inside the FE domain.
    pub rel_error_fe: f64,
    /// The same over the receivers in the infinite-element region.
    pub rel_error_ie: f64,
    /// Relative difference of the air side's and the structure's volume velocity.
    pub volume_velocity_defect: f64,
    /// The transfer's largest gap between the two surfaces, m.
    pub max_gap_m: f64,
    /// Unknowns (FE + infinite-element radial DOFs).
    pub dofs: usize,
    /// Cells of the air mesh.
    pub cells: usize,
    /// Cells per 45° of the air mesh.
    pub cells_per_octant_arc: usize,
    /// Element size asked for, m.
    pub element_size: f64,
    /// Seconds: meshes and assembly of the acoustic matrices.
    pub assemble_s: f64,
    /// Seconds: building the transfer and the source.
    pub transfer_s: f64,
    /// Seconds: system fill, factorisation and solve.
    pub solve_s: f64,
    /// The options run.
    pub options: PistonOptions,
}

/// Check the options; the error names the CLI option.
pub fn check_options(o: &PistonOptions) -> Result<(), CouplingError> {
    check_range("--ka", o.ka, 1e-3, 10.0)?;
    check_range(
        "--elements-per-wavelength",
        o.elements_per_wavelength,
        1.0,
        40.0,
    )?;
    check_range("--outer-radius", o.outer_radius, 1.25, 10.0)?;
    if o.ie_order == 0 || o.ie_order > MAX_RADIAL_ORDER {
        return Err(CouplingError::OutOfRange {
            field: "--ie-order".into(),
            value: o.ie_order as f64,
            allowed: format!("1..={MAX_RADIAL_ORDER}"),
        });
    }
    Ok(())
}

/// Equiangular coordinate of the cubed sphere, parameter p ∈ [0, 1] ↦ tan(pπ/4).
fn eq(p: f64) -> f64 {
    (p * FRAC_PI_4).tan()
}

/// The octant x, y, z ≥ 0 of the ball r ≤ `radius`: a core cube of half size
/// `core` and three cubed-sphere patches of `m` × `m` × `m_t` cells, whose
/// outer nodes are those of [`spherical_shell`] with `2m` cells per 90°.
fn ball_octant(
    radius: f64,
    core: f64,
    m: usize,
    m_t: usize,
    ct: CellType,
) -> Result<(Vec<[f64; 3]>, Vec<usize>), CouplingError> {
    let a = Axis::uniform(0.0, 1.0, m)?;
    let t = Axis::uniform(0.0, 1.0, m_t)?;
    let mut nodes = Vec::new();
    let mut conn = Vec::new();
    let mut push = |(n, b): (Vec<[f64; 3]>, CellBlock)| {
        let off = nodes.len();
        nodes.extend(n);
        conn.extend(b.connectivity.iter().map(|k| k + off));
    };
    push(structured_block([&a, &a, &a], ct, |p| {
        [core * eq(p[0]), core * eq(p[1]), core * eq(p[2])]
    })?);
    // patch directions, each right-handed in (p0, p1, outward)
    let dirs: [fn(f64, f64) -> [f64; 3]; 3] =
        [|u, v| [1.0, u, v], |u, v| [v, 1.0, u], |u, v| [u, v, 1.0]];
    for d in dirs {
        push(structured_block([&a, &a, &t], ct, |p| {
            let dd = d(eq(p[0]), eq(p[1]));
            let l = (dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]).sqrt();
            let s = (1.0 - p[2]) * core + p[2] * radius / l;
            [s * dd[0], s * dd[1], s * dd[2]]
        })?);
    }
    Ok((nodes, conn))
}

/// The air mesh of the piston case: region `air`, face sets `piston`,
/// `baffle`, `symmetry_x0`, `symmetry_y0`, `outer`.
pub fn piston_air_mesh(a: f64, outer: f64, size: f64) -> Result<Mesh, CouplingError> {
    let ct = CellType::Hex27;
    // cells per 45° from the outer sphere's arc, at least 2
    let m = ((FRAC_PI_4 * outer / size).ceil() as usize).max(2);
    let m_t = ((0.55 * m as f64).ceil() as usize).max(1);
    let n_r = (((outer - a) / size).ceil() as usize).max(1);
    let (mut nodes, mut conn) = ball_octant(a, 0.4 * a, m, m_t, ct)?;
    let shell = spherical_shell(a, outer, 2 * m, n_r, SphereSector::Octant, ct)?;
    let off = nodes.len();
    nodes.extend_from_slice(&shell.nodes);
    for r in &shell.regions {
        for b in &r.blocks {
            conn.extend(b.connectivity.iter().map(|k| k + off));
        }
    }
    let mut mesh = Mesh::new();
    mesh.nodes = nodes;
    mesh.add_region("air", vec![CellBlock::new(ct, conn)])?;
    mesh.merge_duplicate_nodes(1e-9 * outer);
    drop_unused_nodes(&mut mesh);
    let faces = boundary_faces(&mesh);
    let tol = 1e-9 * outer;
    let rho = |p: [f64; 3]| (p[0] * p[0] + p[1] * p[1]).sqrt();
    let r = |p: [f64; 3]| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    mesh.add_boundary_face_set("piston", &faces, |p| p[2].abs() <= tol && rho(p) <= a + tol)?;
    mesh.add_boundary_face_set("baffle", &faces, |p| p[2].abs() <= tol && rho(p) >= a - tol)?;
    mesh.add_boundary_face_set("symmetry_x0", &faces, |p| p[0].abs() <= tol)?;
    mesh.add_boundary_face_set("symmetry_y0", &faces, |p| p[1].abs() <= tol)?;
    mesh.add_boundary_face_set("outer", &faces, |p| (r(p) - outer).abs() <= tol)?;
    Ok(mesh)
}

/// The "structure" of the piston case: a quarter disc r ≤ a, −a/10 ≤ z ≤ 0
/// of hex20 cells on its own O-grid (`m` cells per 45°, core half size
/// 0.55a), face set `top` (z = 0, normal +z).
pub fn piston_disc_mesh(a: f64, m: usize) -> Result<Mesh, CouplingError> {
    let ct = CellType::Hex20;
    let core = 0.55 * a;
    let ax = Axis::uniform(0.0, 1.0, m)?;
    let tr = Axis::uniform(0.0, 1.0, ((0.6 * m as f64).ceil() as usize).max(1))?;
    let z = Axis::uniform(-0.1 * a, 0.0, 1)?;
    let mut nodes = Vec::new();
    let mut conn = Vec::new();
    let mut push = |(n, b): (Vec<[f64; 3]>, CellBlock)| {
        let off = nodes.len();
        nodes.extend(n);
        conn.extend(b.connectivity.iter().map(|k| k + off));
    };
    push(structured_block([&ax, &ax, &z], ct, |p| {
        [core * eq(p[0]), core * eq(p[1]), p[2]]
    })?);
    let ring = |u: f64, t: f64| {
        let l = (1.0 + u * u).sqrt();
        (1.0 - t) * core + t * a / l
    };
    // +x patch: (t, p, z); +y patch: (p, t, z), both right-handed
    push(structured_block([&tr, &ax, &z], ct, |p| {
        let u = eq(p[1]);
        let s = ring(u, p[0]);
        [s, s * u, p[2]]
    })?);
    push(structured_block([&ax, &tr, &z], ct, |p| {
        let u = eq(p[0]);
        let s = ring(u, p[1]);
        [s * u, s, p[2]]
    })?);
    let mut mesh = Mesh::new();
    mesh.nodes = nodes;
    mesh.add_region("steel", vec![CellBlock::new(ct, conn)])?;
    mesh.merge_duplicate_nodes(1e-9 * a);
    drop_unused_nodes(&mut mesh);
    let faces = boundary_faces(&mesh);
    mesh.add_boundary_face_set("top", &faces, |p| p[2].abs() <= 1e-9 * a)?;
    Ok(mesh)
}

/// The closed-form on-axis pressure of a baffled piston (e^{+iωt}).
pub fn on_axis_pressure(h: &Harmonic, a: f64, v0: c64, z: f64) -> c64 {
    let k = h.k;
    let rho_c = h.density * h.omega / k.re;
    let r1 = (z * z + a * a).sqrt();
    v0 * rho_c * ((-c64::new(0.0, 1.0) * k * z).exp() - (-c64::new(0.0, 1.0) * k * r1).exp())
}

/// Run the piston case.
pub fn run(o: &PistonOptions) -> Result<PistonReport, CouplingError> {
    check_options(o)?;
    let t0 = Instant::now();
    let a = PISTON_RADIUS;
    let outer = o.outer_radius * a;
    let air = Air::default();
    let h = Harmonic::from_ka(&air, o.ka, a)?;
    let lambda = 2.0 * std::f64::consts::PI / h.k.re;
    let size = (lambda / o.elements_per_wavelength).min(0.5 * a);
    let mesh = piston_air_mesh(a, outer, size)?;
    let m = ((FRAC_PI_4 * outer / size).ceil() as usize).max(2);
    let model = AcousticModel::new(
        fe_space_from_mesh(&mesh)?,
        ModelSpec {
            air,
            absorption_np_per_m: 0.0,
            admittance: vec![],
            infinite: Some(InfiniteBoundary {
                face_set: "outer".into(),
                envelope: Envelope::Spherical { centre: [0.0; 3] },
                order: o.ie_order,
            }),
        },
    )?;
    let assemble_s = t0.elapsed().as_secs_f64();
    // the structure: its own, non-conforming disc (one more cell per 45°)
    let t1 = Instant::now();
    let disc = piston_disc_mesh(a, m + 1)?;
    let st = FeSpace::from_mesh(&disc, 3)?;
    let transfer = OneWayTransfer::for_model(&st, "top", &model, "piston")?;
    let v0 = c64::new(1e-3, 0.0);
    let uz = v0 / c64::new(0.0, h.omega);
    let mut u = vec![c64::new(0.0, 0.0); st.n_dofs()];
    for i in 0..st.n_nodes() {
        u[st.dof(i, 2)] = uz;
    }
    let src = transfer.source(h.omega, SurfaceMotion::Displacement(&u))?;
    let q = src.volume_velocity();
    let volume_velocity_defect = (src.air_volume_velocity() - q).norm() / q.norm();
    let transfer_s = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    let mut solver = model.analysed_solver(Par::rayon(0))?;
    let sol = model.solve(h.frequency_hz(), &[&src], &mut solver)?;
    let solve_s = t2.elapsed().as_secs_f64();
    let mut acc = [(0.0, 0.0); 2];
    for (region, zs) in [
        (0, &[0.25, 0.5, 0.75, 1.0, 1.25][..]),
        (1, &[2.5, 4.0, 7.0, 10.0, 20.0][..]),
    ] {
        for &za in zs {
            let z = za * a;
            if region == 0 && z >= outer {
                continue;
            }
            let p = model.evaluate(&sol, [0.0, 0.0, z])?;
            let pe = on_axis_pressure(&h, a, v0, z);
            acc[region].0 += (p - pe).norm_sqr();
            acc[region].1 += pe.norm_sqr();
        }
    }
    let rel = |e: f64, n: f64| if n > 0.0 { (e / n).sqrt() } else { 0.0 };
    Ok(PistonReport {
        rel_error_on_axis: rel(acc[0].0 + acc[1].0, acc[0].1 + acc[1].1),
        rel_error_fe: rel(acc[0].0, acc[0].1),
        rel_error_ie: rel(acc[1].0, acc[1].1),
        volume_velocity_defect,
        max_gap_m: transfer.max_gap(),
        dofs: model.n_dofs(),
        cells: mesh.n_cells(),
        cells_per_octant_arc: m,
        element_size: size,
        assemble_s,
        transfer_s,
        solve_s,
        options: *o,
    })
}
