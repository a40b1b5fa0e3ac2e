//! The verification cases behind `railnoise verify sphere|dipole-sphere|cylinder|image-source`.
//!
//! Each builds a mesh with railnoise-mesh's generators (quadratic nodes on the
//! true surfaces), closes it with infinite elements, solves at one frequency
//! and measures the error against the exact solution of [`crate::exact`]:
//!
//! * the relative L2 error over the FE domain (for `image-source` outside a
//!   ball of radius max(2h, a/4) around the point source, where the FE
//!   solution of a point load cannot converge pointwise);
//! * the largest relative error at receivers at 10 and 50 source radii, in
//!   the infinite-element region (from the radial expansion, no mesh there);
//! * the same receivers from the Kirchhoff–Helmholtz integral over the body
//!   surface (an independent check of the near field).
//!
//! Source radius a = 0.5 m in the seed's air (ρ 1.225 kg/m³, c 340 m/s).
//! Symmetry planes cut each case to the smallest sector its field allows.

use std::time::Instant;

use railnoise_core::{c64, Air, ExactSolution};
use railnoise_fem::{AcousticSource, LinearSolver, Par};
use railnoise_mesh::generate::{
    cells_for_arc, cylindrical_shell, spherical_shell, Axis, SphereSector,
};
use railnoise_mesh::CellType;
use serde::{Deserialize, Serialize};

use crate::error::{check_range, HelmholtzError};
use crate::exact::{Harmonic, ImageSource, OscillatingSphere, PulsatingCylinder, PulsatingSphere};
use crate::field::{relative_l2_error, surface_samples};
use crate::infinite::{Envelope, MAX_RADIAL_ORDER};
use crate::model::{fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec};
use crate::sources::{NormalVelocity, PointMonopole};
use crate::surface::kirchhoff_helmholtz;

/// Radius of the body (sphere, cylinder) of every case, m.
pub const SOURCE_RADIUS: f64 = 0.5;

/// The verification cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Case {
    /// Pulsating sphere (monopole), spherical envelope.
    Sphere,
    /// Rigid sphere oscillating along x (dipole, n = 1), spherical envelope.
    DipoleSphere,
    /// Pulsating infinite cylinder about the x axis, cylindrical envelope.
    Cylinder,
    /// Point monopole above a rigid plane z = 0, spherical envelope.
    ImageSource,
}

impl Case {
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Case::Sphere => "sphere",
            Case::DipoleSphere => "dipole-sphere",
            Case::Cylinder => "cylinder",
            Case::ImageSource => "image-source",
        }
    }

    /// All cases.
    pub const ALL: [Case; 4] = [
        Case::Sphere,
        Case::DipoleSphere,
        Case::Cylinder,
        Case::ImageSource,
    ];

    /// Default radial order: the lowest that carries the case's field exactly
    /// (sphere 1, dipole 2), or the seed's 10 where no finite order does.
    pub fn default_ie_order(self) -> usize {
        match self {
            Case::Sphere => 1,
            Case::DipoleSphere => 2,
            Case::Cylinder | Case::ImageSource => 10,
        }
    }
}

/// Cell shape of the generated meshes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellShape {
    /// Hexahedra (Q1: 8 nodes, Q2: 27 nodes).
    Hex,
    /// Tetrahedra (P1: 4 nodes, P2: 10 nodes), six per hexahedron.
    Tet,
}

/// Options of a verification run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VerifyOptions {
    /// ka (k times the source radius).
    pub ka: f64,
    /// FE order, 1 or 2.
    pub order: usize,
    /// Radial order of the infinite elements (None: [`Case::default_ie_order`]).
    pub ie_order: Option<usize>,
    /// Elements per wavelength (element size λ/E, also capped by the geometry).
    pub elements_per_wavelength: f64,
    /// Outer radius of the FE domain in source radii.
    pub outer_radius: f64,
    /// Cell shape.
    pub cell: CellShape,
    /// Mesh the whole body instead of the symmetric sector.
    pub full: bool,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions {
            ka: 2.0,
            order: 2,
            ie_order: None,
            elements_per_wavelength: 6.0,
            outer_radius: 2.0,
            cell: CellShape::Hex,
            full: false,
        }
    }
}

/// The answer of a verification run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerifyReport {
    /// Case name.
    pub case: String,
    /// ‖p_h − p‖/‖p‖ over the FE domain.
    pub rel_l2_error: f64,
    /// Largest |p_h − p|/|p| at the receivers (10 and 50 source radii, IE region).
    pub max_rel_error_at_receivers: f64,
    /// Largest relative error at the receivers of the Kirchhoff–Helmholtz integral over the body.
    pub max_rel_error_kirchhoff_helmholtz: f64,
    /// Unknowns (FE + infinite-element radial DOFs).
    pub ndof: usize,
    /// Seconds: mesh generation and assembly of the frequency-independent matrices.
    pub assemble_s: f64,
    /// Seconds: symbolic analysis, system fill, numeric factorisation and solve.
    pub solve_s: f64,
    /// ka.
    pub ka: f64,
    /// FE order.
    pub order: usize,
    /// Infinite-element radial order.
    pub ie_order: usize,
    /// Elements per wavelength asked for.
    pub elements_per_wavelength: f64,
    /// Outer radius in source radii.
    pub outer_radius: f64,
    /// Cells of the FE mesh.
    pub cells: usize,
    /// Element size used, m.
    pub element_size: f64,
}

/// Check the options; the error names the option.
pub fn check_options(o: &VerifyOptions) -> Result<usize, HelmholtzError> {
    check_range("--ka", o.ka, 1e-3, 50.0)?;
    if o.order != 1 && o.order != 2 {
        return Err(HelmholtzError::OutOfRange {
            field: "--order".into(),
            value: o.order as f64,
            allowed: "1 or 2".into(),
        });
    }
    check_range(
        "--elements-per-wavelength",
        o.elements_per_wavelength,
        0.5,
        200.0,
    )?;
    check_range("--outer-radius", o.outer_radius, 1.05, 50.0)?;
    let ie = o.ie_order.unwrap_or(1);
    if ie == 0 || ie > MAX_RADIAL_ORDER {
        return Err(HelmholtzError::InfiniteElementOrder {
            order: ie,
            max: MAX_RADIAL_ORDER,
        });
    }
    Ok(ie)
}

fn cell_type(o: &VerifyOptions) -> CellType {
    match (o.cell, o.order) {
        (CellShape::Hex, 1) => CellType::Hex8,
        (CellShape::Hex, _) => CellType::Hex27,
        (CellShape::Tet, 1) => CellType::Tet4,
        (CellShape::Tet, _) => CellType::Tet10,
    }
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// Receivers at 10 and 50 source radii along `dirs`.
fn receivers(dirs: &[[f64; 3]], centre: [f64; 3]) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for r in [10.0 * SOURCE_RADIUS, 50.0 * SOURCE_RADIUS] {
        for d in dirs {
            let u = unit(*d);
            out.push([
                centre[0] + r * u[0],
                centre[1] + r * u[1],
                centre[2] + r * u[2],
            ]);
        }
    }
    out
}

/// Run one verification case.
pub fn run(case: Case, o: &VerifyOptions) -> Result<VerifyReport, HelmholtzError> {
    run_with_export(case, o, None)
}

/// [`run`], also writing the assembled system, right-hand side and solution
/// to `export` ([`AcousticModel::export_matrix_market`]) when given.
pub fn run_with_export(
    case: Case,
    o: &VerifyOptions,
    export: Option<&std::path::Path>,
) -> Result<VerifyReport, HelmholtzError> {
    check_options(o)?;
    let ie_order = o.ie_order.unwrap_or(case.default_ie_order());
    let t0 = Instant::now();
    let a = SOURCE_RADIUS;
    let r_out = o.outer_radius * a;
    let air = Air::default();
    let h = Harmonic::from_ka(&air, o.ka, a)?;
    let k = h.k.re;
    let lambda = 2.0 * std::f64::consts::PI / k;
    // element size: λ/E, and at most a/2 so the body is resolved at low ka
    let size = (lambda / o.elements_per_wavelength).min(0.5 * a);
    let n_radial = ((r_out - a) / size).ceil().max(1.0) as usize;
    let ct = cell_type(o);
    let v0 = c64::new(1e-3, 0.0);
    let mesh_err = HelmholtzError::Mesh;
    let (mesh, exact, envelope, dirs, source_fraction): (
        _,
        Box<dyn ExactSolution>,
        _,
        Vec<[f64; 3]>,
        f64,
    ) = match case {
        Case::Sphere | Case::DipoleSphere | Case::ImageSource => {
            let nq = cells_for_arc(r_out, std::f64::consts::FRAC_PI_2, size).map_err(mesh_err)?;
            let sector = match (case, o.full) {
                (_, true) => SphereSector::Full,
                (Case::DipoleSphere, false) => SphereSector::Quarter,
                _ => SphereSector::Octant,
            };
            if case == Case::ImageSource && o.full {
                return Err(HelmholtzError::OutOfRange {
                    field: "--full".into(),
                    value: 1.0,
                    allowed: "not for image-source (the rigid plane z = 0 bounds its domain)"
                        .into(),
                });
            }
            let mesh = spherical_shell(a, r_out, nq, n_radial, sector, ct).map_err(mesh_err)?;
            let env = Envelope::Spherical { centre: [0.0; 3] };
            let dirs = vec![[1.0, 1.0, 1.0], [1.0, 0.2, 0.5], [0.3, 0.9, 0.3]];
            let exact: Box<dyn ExactSolution> = match case {
                Case::Sphere => Box::new(PulsatingSphere::new([0.0; 3], a, h, v0)?),
                Case::DipoleSphere => {
                    Box::new(OscillatingSphere::new([0.0; 3], [1.0, 0.0, 0.0], a, h, v0)?)
                }
                _ => {
                    if r_out <= 1.5 * a * 1.2 {
                        return Err(HelmholtzError::OutOfRange {
                            field: "--outer-radius".into(),
                            value: o.outer_radius,
                            allowed: "> 1.8 for image-source (the source sits at 1.5 source radii)"
                                .into(),
                        });
                    }
                    Box::new(ImageSource::new([0.0, 0.0, 1.5 * a], 0.0, h, v0 * (a * a))?)
                }
            };
            // the source on the x = 0 and y = 0 planes carries a quarter of Q in the octant
            (mesh, exact, env, dirs, 0.25)
        }
        Case::Cylinder => {
            let nt = cells_for_arc(r_out, std::f64::consts::FRAC_PI_2, size).map_err(mesh_err)?;
            let x = Axis::uniform(0.0, size, 1).map_err(mesh_err)?;
            let (angle, nt) = if o.full {
                (2.0 * std::f64::consts::PI, 4 * nt)
            } else {
                (std::f64::consts::FRAC_PI_2, nt)
            };
            let mesh =
                cylindrical_shell(a, r_out, angle, nt, n_radial, &x, ct).map_err(mesh_err)?;
            let exact: Box<dyn ExactSolution> =
                Box::new(PulsatingCylinder::new([0.0, 0.0], a, h, v0)?);
            let dirs = vec![[0.0, 1.0, 1.0], [0.0, 1.0, 0.2], [0.0, 0.3, 0.9]];
            (mesh, exact, Envelope::cylinder_along_x(0.0, 0.0), dirs, 1.0)
        }
    };
    let cells = mesh.n_cells();
    let space = fe_space_from_mesh(&mesh)?;
    let spec = ModelSpec {
        air,
        absorption_np_per_m: 0.0,
        admittance: vec![],
        infinite: Some(InfiniteBoundary {
            face_set: "outer".into(),
            envelope,
            order: ie_order,
        }),
    };
    let model = AcousticModel::new(space, spec)?;
    let assemble_s = t0.elapsed().as_secs_f64();
    // The body's normal velocity from the exact field: v_n = −∂p/∂n/(iωρ).
    let omega_rho = h.omega * h.density;
    let exact_ref: &dyn ExactSolution = exact.as_ref();
    let velocity = NormalVelocity {
        face_set: "inner".into(),
        density: h.density,
        velocity: move |x: [f64; 3], n: [f64; 3]| {
            let g = exact_ref.gradient(x);
            -(g[0] * n[0] + g[1] * n[1] + g[2] * n[2]) / (c64::new(0.0, 1.0) * omega_rho)
        },
    };
    let mut sources: Vec<&dyn AcousticSource> = vec![&velocity];
    let monopole;
    if case == Case::ImageSource {
        monopole = PointMonopole::new(
            model.space(),
            [0.0, 0.0, 1.5 * a],
            v0 * (a * a) * source_fraction,
            h.density,
        )?;
        sources.push(&monopole);
    }
    let t1 = Instant::now();
    let mut solver = model.analysed_solver(Par::rayon(0))?;
    let sol = model.solve(h.frequency_hz(), &sources, &mut solver)?;
    let solve_s = t1.elapsed().as_secs_f64();
    let _ = solver.stats();
    if let Some(dir) = export {
        let rhs = model.rhs(h.frequency_hz(), &sources)?;
        model.export_matrix_market(dir, &[(h.frequency_hz(), rhs, Some(sol.p.clone()))])?;
    }
    let exclude_r = (2.0 * size).max(0.25 * a);
    let src = [0.0, 0.0, 1.5 * a];
    let include = move |x: [f64; 3]| {
        let d = [x[0] - src[0], x[1] - src[1], x[2] - src[2]];
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() > exclude_r
    };
    let rel_l2_error = relative_l2_error(
        &model,
        &sol,
        exact.as_ref(),
        if case == Case::ImageSource {
            Some(&include)
        } else {
            None
        },
    )?;
    let recv = receivers(&dirs, [0.0; 3]);
    let mut max_rec: f64 = 0.0;
    for x in &recv {
        let p = model.evaluate(&sol, *x)?;
        let e = exact.value(*x);
        max_rec = max_rec.max((p - e).norm() / e.norm());
    }
    // Kirchhoff–Helmholtz over the body (normals flipped to point into the
    // fluid, away from the body), with the prescribed ∂p/∂n. It needs the
    // whole closed surface, so it is evaluated only for full meshes and for
    // the cases whose image in the symmetry planes is the field itself.
    let mut max_kh: f64 = f64::NAN;
    if case != Case::Cylinder && case != Case::ImageSource {
        let dpdn = |x: [f64; 3], n: [f64; 3]| {
            let g = exact.gradient(x);
            g[0] * n[0] + g[1] * n[1] + g[2] * n[2]
        };
        let samples = surface_samples(&model, &sol, "inner", -1.0, Some(&dpdn))?;
        let samples = mirror_samples(&samples, &mesh_symmetry(case, o.full));
        max_kh = 0.0;
        for x in &recv {
            let p = kirchhoff_helmholtz(&samples, h.k, *x);
            let e = exact.value(*x);
            max_kh = max_kh.max((p - e).norm() / e.norm());
        }
    }
    Ok(VerifyReport {
        case: case.name().into(),
        rel_l2_error,
        max_rel_error_at_receivers: max_rec,
        max_rel_error_kirchhoff_helmholtz: max_kh,
        ndof: model.n_dofs(),
        assemble_s,
        solve_s,
        ka: o.ka,
        order: o.order,
        ie_order,
        elements_per_wavelength: o.elements_per_wavelength,
        outer_radius: o.outer_radius,
        cells,
        element_size: size,
    })
}

/// Symmetry planes (axis index, parity ±1) of each case's sector.
fn mesh_symmetry(case: Case, full: bool) -> Vec<(usize, f64)> {
    if full {
        return vec![];
    }
    match case {
        Case::Sphere => vec![(0, 1.0), (1, 1.0), (2, 1.0)],
        Case::DipoleSphere => vec![(1, 1.0), (2, 1.0)],
        _ => vec![],
    }
}

/// Complete sector samples to the whole surface by mirroring in the
/// symmetry planes (even parity: p and ∂p/∂n mirror unchanged).
fn mirror_samples(
    s: &[crate::surface::SurfaceSample],
    planes: &[(usize, f64)],
) -> Vec<crate::surface::SurfaceSample> {
    let mut out = s.to_vec();
    for &(axis, parity) in planes {
        let mut m = out.clone();
        for q in m.iter_mut() {
            q.x[axis] = -q.x[axis];
            q.normal[axis] = -q.normal[axis];
            q.p *= parity;
            q.dpdn *= parity;
        }
        out.extend(m);
    }
    out
}
