//! Verification of the strong coupling: a fluid-loaded elastic spherical
//! shell (`railnoise verify shell`).
//!
//! A steel shell b ≤ r ≤ a (a = 0.5 m, thickness a/25), vacuum inside, is
//! driven by a pressure on its inner surface and radiates into air or water
//! outside: uniform p_in (breathing mode, n = 0) or p_in cos θ (first
//! oscillating mode, n = 1, θ from the x axis; exact solution in
//! `Oscillating`, two potentials). Junger & Feit's thin-shell
//! model (membrane, ring frequency Ω² = 2E/((1−ν)ρ_s a²)) would carry an
//! O(h/a) ≈ 4 % thickness error against a solid model; here the reference is
//! instead the *exact* elastodynamic solution of the thick shell, so the
//! measured error is the FE and coupling error alone:
//!
//! u_r = A j₁(k_L r) + B y₁(k_L r),  σ_rr = (λ+2μ) u_r′ + 2λ u_r / r,
//!
//! σ_rr(b) = −p_in, σ_rr(a) = −p(a), p(a) = Z_0 iω u_r(a), with the exact
//! specific radiation impedance of the n = 0 mode
//! Z_0 = −iρ_f c_f h₀(k a)/h₀′(k a) (h = h⁽²⁾, outgoing under e^{+iωt}), and
//! outside p(r) = p(a) h₀(kr)/h₀(ka).
//!
//! The FE model: the shell octant (Q2 hexahedra, symmetry planes u_x = 0,
//! u_y = 0, u_z = 0), the fluid shell a ≤ r ≤ 1.5a on the same surface grid
//! (conforming), spherical infinite elements of order 1 (exact for n = 0),
//! solved as one [`StrongCoupling`] system. Measured: the largest relative
//! error of u_r over the wetted nodes and of p at receivers in the FE region
//! (r = 1.25a) and the infinite-element region (r = 10a, 50a).
//!
//! Water (ρ 1000 kg/m³, c 1500 m/s) is outside the range of railnoise-core's
//! `Air`: the acoustic model is built with c only (its operator does not
//! depend on ρ) and ρ_f enters through the coupling block.

use std::f64::consts::FRAC_PI_2;
use std::time::Instant;

use railnoise_core::{c64, Air};
use railnoise_fem::{FaceValues, FeSpace, LinearSolver, Par, QuadratureRule, MAX_NODES};
use railnoise_helmholtz::infinite::Envelope;
use railnoise_helmholtz::model::{fe_space_from_mesh, AcousticModel, InfiniteBoundary, ModelSpec};
use railnoise_mesh::generate::{cells_for_arc, spherical_shell, SphereSector};
use railnoise_mesh::CellType;
use railnoise_structure::{ElasticMaterial, StructuralModel};
use serde::{Deserialize, Serialize};

use crate::error::{check_range, CouplingError};
use crate::one_way::{OneWayTransfer, SurfaceMotion};
use crate::strong::StrongCoupling;

/// Outer radius of the shell, m.
pub const SHELL_RADIUS: f64 = 0.5;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// The surrounding fluid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Fluid {
    /// The seed's air: ρ 1.225 kg/m³, c 340 m/s.
    Air,
    /// Water: ρ 1000 kg/m³, c 1500 m/s.
    Water,
}

impl Fluid {
    /// (density kg/m³, speed of sound m/s).
    pub fn properties(self) -> (f64, f64) {
        match self {
            Fluid::Air => {
                let a = Air::default();
                (a.density, a.speed_of_sound)
            }
            Fluid::Water => (1000.0, 1500.0),
        }
    }
}

/// Options of `railnoise verify shell`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShellOptions {
    /// The fluid outside.
    pub fluid: Fluid,
    /// Circumferential mode: 0 (breathing) or 1 (first oscillating mode).
    pub mode: usize,
    /// k a in the fluid, (0, 6].
    pub ka: f64,
    /// Elements per wavelength in the fluid (element size λ/E, at most a/4).
    pub elements_per_wavelength: f64,
}

impl Default for ShellOptions {
    fn default() -> Self {
        ShellOptions {
            fluid: Fluid::Air,
            mode: 0,
            ka: 2.0,
            elements_per_wavelength: 8.0,
        }
    }
}

/// The answer of `railnoise verify shell`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShellReport {
    /// Largest of the errors below.
    pub rel_error: f64,
    /// Largest relative error of the radial displacement on the wetted surface.
    pub rel_error_displacement: f64,
    /// Largest relative error of the pressure at the receivers.
    pub rel_error_pressure: f64,
    /// Largest |L_one-way − L_strong| at the receivers, dB: the one-way chain
    /// (shell in vacuo, its motion transferred) against the strong coupling.
    pub one_way_minus_strong_db: f64,
    /// |Z_0 iω u_r(a)| / p_in of the exact solution: how much the fluid loads the shell.
    pub fluid_loading: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Unknowns of the monolithic system.
    pub dofs: usize,
    /// Seconds: meshes, assembly and the coupled pattern.
    pub assemble_s: f64,
    /// Seconds: fill, factorisation and solve.
    pub solve_s: f64,
    /// The options run.
    pub options: ShellOptions,
}

/// Check the options; the error names the CLI option.
pub fn check_options(o: &ShellOptions) -> Result<(), CouplingError> {
    if o.mode > 1 {
        return Err(CouplingError::OutOfRange {
            field: "--mode".into(),
            value: o.mode as f64,
            allowed: "0 (breathing) or 1 (first oscillating mode)".into(),
        });
    }
    check_range("--ka", o.ka, 1e-2, 6.0)?;
    check_range(
        "--elements-per-wavelength",
        o.elements_per_wavelength,
        2.0,
        40.0,
    )?;
    Ok(())
}

/// Spherical Bessel functions j₁, y₁ and their derivatives at x > 0.
fn bessel1(x: f64) -> (f64, f64, f64, f64) {
    let (s, c) = x.sin_cos();
    let j0 = s / x;
    let y0 = -c / x;
    let j1 = s / (x * x) - c / x;
    let y1 = -c / (x * x) - s / x;
    (j1, j0 - 2.0 * j1 / x, y1, y0 - 2.0 * y1 / x)
}

/// h₀⁽²⁾(x) and its derivative.
fn hankel0(x: f64) -> (c64, c64) {
    // h0 = i e^{−ix}/x, h0' = −h1 = −(j1 − i y1)
    let e = (-I * x).exp();
    let h0 = I * e / x;
    let (j1, _, y1, _) = bessel1(x);
    (h0, -(c64::new(j1, 0.0) - I * y1))
}

/// The exact thick-shell, fluid-loaded breathing solution: (u_r(a), p(r)).
struct Breathing {
    a: f64,
    k_l: f64,
    coef: (c64, c64),
    k_f: f64,
    p_a: c64,
}

impl Breathing {
    fn new(
        m: &ElasticMaterial,
        b: f64,
        a: f64,
        omega: f64,
        rho_f: f64,
        c_f: f64,
        p_in: f64,
    ) -> Self {
        let (lam, mu) = m.lame();
        let k_l = omega / ((lam + 2.0 * mu) / m.density).sqrt();
        let k_f = omega / c_f;
        let (h0, dh0) = hankel0(k_f * a);
        let z0 = -I * rho_f * c_f * h0 / dh0;
        let stress = |r: f64| {
            let (j1, dj1, y1, dy1) = bessel1(k_l * r);
            (
                (lam + 2.0 * mu) * k_l * dj1 + 2.0 * lam * j1 / r,
                (lam + 2.0 * mu) * k_l * dy1 + 2.0 * lam * y1 / r,
                j1,
                y1,
            )
        };
        let (sjb, syb, _, _) = stress(b);
        let (sja, sya, j1a, y1a) = stress(a);
        // [sjb syb; sja + iωZ j1a, sya + iωZ y1a] (A, B) = (−p_in, 0)
        let m11 = c64::new(sjb, 0.0);
        let m12 = c64::new(syb, 0.0);
        let m21 = sja + I * omega * z0 * j1a;
        let m22 = sya + I * omega * z0 * y1a;
        let det = m11 * m22 - m12 * m21;
        let rhs = c64::new(-p_in, 0.0);
        let ca = rhs * m22 / det;
        let cb = -rhs * m21 / det;
        let u_a = ca * j1a + cb * y1a;
        Breathing {
            a,
            k_l,
            coef: (ca, cb),
            k_f,
            p_a: z0 * I * omega * u_a,
        }
    }
    fn u_r(&self, r: f64) -> c64 {
        let (j1, _, y1, _) = bessel1(self.k_l * r);
        self.coef.0 * j1 + self.coef.1 * y1
    }
    fn pressure(&self, r: f64) -> c64 {
        self.p_a * hankel0(self.k_f * r).0 / hankel0(self.k_f * self.a).0
    }
}

/// Radial functions of one spherical Bessel basis function z₁(kr) (j₁ or
/// y₁): value, first and second derivative in r (from Bessel's equation).
fn radial(k: f64, r: f64, y: bool) -> (f64, f64, f64) {
    let (j1, dj1, y1, dy1) = bessel1(k * r);
    let (f, df) = if y { (y1, k * dy1) } else { (j1, k * dj1) };
    let d2f = -2.0 / r * df - (k * k - 2.0 / (r * r)) * f;
    (f, df, d2f)
}

/// The exact thick-shell, fluid-loaded n = 1 solution under p_in cos θ on the
/// inner surface (θ from the x axis). u = ∇φ + ∇×∇×(**r**ψ), φ = f(r) cos θ,
/// ψ = g(r) cos θ, f and g combinations of j₁, y₁ of k_L r and k_T r:
/// u_r = U cos θ, u_θ = −V sin θ with U = f′ + 2g/r, V = (f + g)/r + g′;
/// σ_rr = [λ(U′ + 2(U − V)/r) + 2μU′] cos θ, σ_rθ = −μ(U/r + V′ − V/r) sin θ.
/// Conditions: σ_rr(b) = −p_in, σ_rθ(b) = 0, σ_rr(a) = −Z₁ iω U(a),
/// σ_rθ(a) = 0, Z₁ = −iρc h₁(ka)/h₁′(ka).
struct Oscillating {
    a: f64,
    k_f: f64,
    u_a: c64,
    p_a: c64,
}

impl Oscillating {
    fn new(
        m: &ElasticMaterial,
        b: f64,
        a: f64,
        omega: f64,
        rho_f: f64,
        c_f: f64,
        p_in: f64,
    ) -> Result<Self, CouplingError> {
        let (lam, mu) = m.lame();
        let k_l = omega / ((lam + 2.0 * mu) / m.density).sqrt();
        let k_t = omega / (mu / m.density).sqrt();
        let k_f = omega / c_f;
        let h1 = |x: f64| {
            let (j1, dj1, y1, dy1) = bessel1(x);
            (c64::new(j1, -y1), c64::new(dj1, -dy1))
        };
        let (h, dh) = h1(k_f * a);
        let z1 = -I * rho_f * c_f * h / dh;
        // (U, U', V, V') of basis function i at r: 0, 1 → f = j₁, y₁(k_L r); 2, 3 → g
        let uv = |i: usize, r: f64| {
            let (k, y, is_f) = match i {
                0 => (k_l, false, true),
                1 => (k_l, true, true),
                2 => (k_t, false, false),
                _ => (k_t, true, false),
            };
            let (z, dz, d2z) = radial(k, r, y);
            let (f, df, d2f, g, dg, d2g) = if is_f {
                (z, dz, d2z, 0.0, 0.0, 0.0)
            } else {
                (0.0, 0.0, 0.0, z, dz, d2z)
            };
            let u = df + 2.0 * g / r;
            let du = d2f + 2.0 * dg / r - 2.0 * g / (r * r);
            let v = (f + g) / r + dg;
            let dv = df / r - f / (r * r) + dg / r - g / (r * r) + d2g;
            (u, du, v, dv)
        };
        let srr = |(u, du, v, _): (f64, f64, f64, f64), r: f64| {
            lam * (du + 2.0 * (u - v) / r) + 2.0 * mu * du
        };
        let srt = |(u, _, v, dv): (f64, f64, f64, f64), r: f64| u / r + dv - v / r;
        let mut mat = [[c64::new(0.0, 0.0); 5]; 4];
        for i in 0..4 {
            let qb = uv(i, b);
            let qa = uv(i, a);
            mat[0][i] = c64::new(srr(qb, b), 0.0);
            mat[1][i] = c64::new(srt(qb, b), 0.0);
            mat[2][i] = srr(qa, a) + I * omega * z1 * qa.0;
            mat[3][i] = c64::new(srt(qa, a), 0.0);
        }
        mat[0][4] = c64::new(-p_in, 0.0);
        let x = gauss4(mat).ok_or(CouplingError::OutOfRange {
            field: "shell n = 1 exact solution (singular system)".into(),
            value: omega,
            allowed: "a frequency off the shell's resonances".into(),
        })?;
        let u_a: c64 = (0..4).map(|i| x[i] * uv(i, a).0).sum();
        Ok(Oscillating {
            a,
            k_f,
            u_a,
            p_a: z1 * I * omega * u_a,
        })
    }
    fn pressure(&self, r: f64) -> c64 {
        let h = |x: f64| {
            let (j1, _, y1, _) = bessel1(x);
            c64::new(j1, -y1)
        };
        self.p_a * h(self.k_f * r) / h(self.k_f * self.a)
    }
}

/// Gaussian elimination with partial pivoting of a 4×4 augmented system.
fn gauss4(mut m: [[c64; 5]; 4]) -> Option<[c64; 4]> {
    for c in 0..4 {
        let p = (c..4).max_by(|&i, &j| m[i][c].norm().total_cmp(&m[j][c].norm()))?;
        if m[p][c].norm() == 0.0 || !m[p][c].norm().is_finite() {
            return None;
        }
        m.swap(c, p);
        for r in c + 1..4 {
            let f = m[r][c] / m[c][c];
            for k in c..5 {
                let t = m[c][k];
                m[r][k] -= f * t;
            }
        }
    }
    let mut x = [c64::new(0.0, 0.0); 4];
    for r in (0..4).rev() {
        let mut s = m[r][4];
        for k in r + 1..4 {
            s -= m[r][k] * x[k];
        }
        x[r] = s / m[r][r];
    }
    Some(x)
}

/// The shell case's models, load and exact solution.
struct Case {
    s_space: FeSpace,
    assembled: railnoise_structure::AssembledModel,
    acoustic: AcousticModel,
    load: Vec<c64>,
    rho_f: f64,
    c_f: f64,
    omega: f64,
    frequency_hz: f64,
    a: f64,
    b: f64,
    steel: ElasticMaterial,
    p_in: f64,
}

impl Case {
    /// The angular factor of the load and of the exact fields: 1 (n = 0) or cos θ.
    fn angular(mode: usize, x: [f64; 3]) -> f64 {
        if mode == 0 {
            1.0
        } else {
            x[0] / (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
        }
    }
}

/// The receivers: the FE region (1.25a) and the infinite-element region (10a, 50a).
fn receiver_points(a: f64) -> Vec<[f64; 3]> {
    [1.25 * a, 10.0 * a, 50.0 * a]
        .iter()
        .map(|&r| {
            let u: [f64; 3] = [1.0, 0.7, 0.4];
            let l = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            [r * u[0] / l, r * u[1] / l, r * u[2] / l]
        })
        .collect()
}

fn setup(o: &ShellOptions) -> Result<Case, CouplingError> {
    check_options(o)?;
    let a = SHELL_RADIUS;
    let b = a - a / 25.0;
    let outer = 1.5 * a;
    let (rho_f, c_f) = o.fluid.properties();
    let k = o.ka / a;
    let omega = k * c_f;
    let frequency_hz = omega / (2.0 * std::f64::consts::PI);
    let size = (2.0 * std::f64::consts::PI / k / o.elements_per_wavelength).min(0.25 * a);
    let mut nq = cells_for_arc(outer, FRAC_PI_2, size)?;
    nq += nq % 2;
    let n_r = (((outer - a) / size).ceil() as usize).max(1);
    let ct = CellType::Hex27;
    // structure: the steel shell octant, symmetry planes
    let steel = ElasticMaterial::new("shell", 2.1e11, 0.3, 7850.0, 0.0)?;
    // n = 0: the octant; n = 1 (θ from the x axis): the quarter y, z ≥ 0
    let sector = if o.mode == 0 {
        SphereSector::Octant
    } else {
        SphereSector::Quarter
    };
    let s_mesh = spherical_shell(b, a, nq, 1, sector, ct)?;
    let s_space = FeSpace::from_mesh(&s_mesh, 3)?;
    let mut model = StructuralModel::new(s_space.clone(), vec![("shell".into(), steel)])?;
    let planes: &[(&str, usize)] = if o.mode == 0 {
        &[("symmetry_x0", 0), ("symmetry_y0", 1), ("symmetry_z0", 2)]
    } else {
        &[("symmetry_y0", 1), ("symmetry_z0", 2)]
    };
    for &(set, comp) in planes {
        let nodes = s_space.face_set_nodes(set)?;
        model.fix_nodes(&nodes, &[comp])?;
    }
    let assembled = model.assemble()?;
    // fluid: conforming shell outside, IE order 1
    let f_mesh = spherical_shell(a, outer, nq, n_r, sector, ct)?;
    let air = Air {
        speed_of_sound: c_f,
        ..Air::default()
    };
    let acoustic = AcousticModel::new(
        fe_space_from_mesh(&f_mesh)?,
        ModelSpec {
            air,
            absorption_np_per_m: 0.0,
            admittance: vec![],
            infinite: Some(InfiniteBoundary {
                face_set: "outer".into(),
                envelope: Envelope::Spherical { centre: [0.0; 3] },
                order: o.mode + 1,
            }),
        },
    )?;
    // the load: p_in (n = 0) or p_in cos θ (n = 1, θ from the x axis) on the
    // inner surface, whose face normal points to the centre
    let p_in = 1.0;
    let mode = o.mode;
    let angular = move |x: [f64; 3]| Case::angular(mode, x);
    let mut load = vec![c64::new(0.0, 0.0); s_space.n_dofs()];
    for fb in s_space.face_set("inner")? {
        let et = fb.element();
        let nn = et.n_nodes();
        let mut fv = FaceValues::new(et, QuadratureRule::for_element(et, 2)?)?;
        let mut xs = [[0.0; 3]; MAX_NODES];
        for f in 0..fb.len() {
            let nodes = fb.nodes(f);
            s_space.gather_coords(nodes, &mut xs[..nn]);
            fv.reinit(f, &xs[..nn])?;
            for q in 0..fv.n_points() {
                let n = fv.normal(q);
                let angular = angular(fv.point(q));
                for (i, &node) in nodes.iter().enumerate() {
                    let w = -p_in * angular * fv.shape(q, i) * fv.jxw(q);
                    for d in 0..3 {
                        load[s_space.dof(node, d)] += w * n[d];
                    }
                }
            }
        }
    }
    Ok(Case {
        s_space,
        assembled,
        acoustic,
        load,
        rho_f,
        c_f,
        omega,
        frequency_hz,
        a,
        b,
        steel,
        p_in,
    })
}

/// Run the shell case.
pub fn run(o: &ShellOptions) -> Result<ShellReport, CouplingError> {
    let t0 = Instant::now();
    let c = setup(o)?;
    let coupled = StrongCoupling::new(
        &c.s_space,
        &c.assembled,
        "outer",
        &c.acoustic,
        "inner",
        c.rho_f,
    )?;
    let mode = o.mode;
    let angular = move |x: [f64; 3]| Case::angular(mode, x);
    let assemble_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut solver = coupled.analysed_solver(Par::rayon(0))?;
    let sol = coupled.solve(
        &c.acoustic,
        &c.assembled,
        c.frequency_hz,
        &c.load,
        &[],
        &mut solver,
    )?;
    let solve_s = t1.elapsed().as_secs_f64();
    let (ua, p_a, exact_p) = exact(
        &c.steel,
        [c.a, c.b],
        c.omega,
        [c.rho_f, c.c_f],
        c.p_in,
        o.mode,
    )?;
    let mut err_u: f64 = 0.0;
    for n in c.s_space.face_set_nodes("outer")? {
        let x = c.s_space.nodes()[n];
        let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let ur: c64 = (0..3)
            .map(|d| sol.displacement[c.s_space.dof(n, d)] * (x[d] / r))
            .sum();
        // normalised by the mode's amplitude (u_r vanishes where cos θ does)
        err_u = err_u.max((ur - ua * angular(x)).norm() / ua.norm());
    }
    // one-way: the shell in vacuo, its motion transferred onto the fluid
    let hs = railnoise_structure::HarmonicSystem::new(&c.assembled.matrices)?;
    let mut u_red = c.assembled.reduction.restrict(&c.load);
    hs.solve_in_place(c.frequency_hz, &mut u_red, Par::rayon(0))?;
    let u_vacuo = c.assembled.reduction.expand(&u_red);
    let transfer = OneWayTransfer::new(&c.s_space, "outer", c.acoustic.space(), "inner", c.rho_f)?;
    let src = transfer.source(c.omega, SurfaceMotion::Displacement(&u_vacuo))?;
    let mut a_solver = c.acoustic.analysed_solver(Par::rayon(0))?;
    let one_way = c.acoustic.solve(c.frequency_hz, &[&src], &mut a_solver)?;
    let mut err_p: f64 = 0.0;
    let mut db: f64 = 0.0;
    let receivers = [1.25 * c.a, 10.0 * c.a, 50.0 * c.a];
    let points = receiver_points(c.a);
    for (&r, &x) in receivers.iter().zip(&points) {
        let p = c.acoustic.evaluate(&sol.pressure, x)?;
        let pe = exact_p(r) * angular(x);
        err_p = err_p.max((p - pe).norm() / pe.norm());
        let p1 = c.acoustic.evaluate(&one_way, x)?;
        db = db.max((20.0 * (p1.norm() / p.norm()).log10()).abs());
    }
    Ok(ShellReport {
        rel_error: err_u.max(err_p),
        rel_error_displacement: err_u,
        rel_error_pressure: err_p,
        one_way_minus_strong_db: db,
        fluid_loading: p_a.norm() / c.p_in,
        frequency_hz: c.frequency_hz,
        dofs: coupled.n_dofs(),
        assemble_s,
        solve_s,
        options: *o,
    })
}

/// The partitioned fixed point ([`crate::partitioned`]) on the shell, against the monolithic
/// solve of the same (conforming) problem and against the exact solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartitionedShellReport {
    /// Iterations after the one-way solution.
    pub iterations: usize,
    /// The relative change of each iteration.
    pub changes: Vec<f64>,
    /// Largest |u_partitioned − u_monolithic| over the wetted nodes, relative to the largest
    /// |u_monolithic| there.
    pub rel_diff_displacement: f64,
    /// Largest relative |p_partitioned − p_monolithic| at the receivers.
    pub rel_diff_pressure: f64,
    /// Largest relative error of u_r on the wetted surface against the exact solution
    /// (normalised by the mode's amplitude, as [`ShellReport::rel_error_displacement`]).
    pub rel_error_displacement: f64,
    /// Largest relative error of the pressure at the receivers against the exact solution.
    pub rel_error_pressure: f64,
    /// The options run.
    pub options: ShellOptions,
}

/// The exact u_r(a), the surface pressure p(a) and the pressure p(r) of the case (the
/// angular factor left out).
type Exact = (c64, c64, Box<dyn Fn(f64) -> c64>);

/// The exact fluid-loaded solution of mode `mode` for the shell of radii `[a, b]` (outer,
/// inner) in the fluid `[ρ_f, c_f]` under the inner pressure `p_in`.
fn exact(
    steel: &ElasticMaterial,
    [a, b]: [f64; 2],
    omega: f64,
    [rho_f, c_f]: [f64; 2],
    p_in: f64,
    mode: usize,
) -> Result<Exact, CouplingError> {
    Ok(if mode == 0 {
        let e = Breathing::new(steel, b, a, omega, rho_f, c_f, p_in);
        (e.u_r(a), e.p_a, Box::new(move |r| e.pressure(r)))
    } else {
        let e = Oscillating::new(steel, b, a, omega, rho_f, c_f, p_in)?;
        (e.u_a, e.p_a, Box::new(move |r| e.pressure(r)))
    })
}

/// Solve the shell case by the partitioned fixed point with the one-way transfer and its
/// adjoint ([`OneWayTransfer::traction`]), one factorisation of the shell and one of the
/// fluid; compare with the monolithic [`StrongCoupling`] and the exact solution. In water
/// the fixed point diverges: [`CouplingError::PartitionedNotConverged`].
pub fn run_partitioned(
    o: &ShellOptions,
    p: &crate::partitioned::PartitionedOptions,
) -> Result<PartitionedShellReport, CouplingError> {
    use crate::partitioned::{fixed_point, AirState, Body};
    use railnoise_helmholtz::model::Solution;
    p.check()?;
    let c = setup(o)?;
    let mode = o.mode;
    let angular = move |x: [f64; 3]| Case::angular(mode, x);
    let transfer = OneWayTransfer::new(&c.s_space, "outer", c.acoustic.space(), "inner", c.rho_f)?;
    let hs = railnoise_structure::HarmonicSystem::new(&c.assembled.matrices)?;
    let factor = hs.factorise(c.frequency_hz, Par::rayon(0))?;
    let red = &c.assembled.reduction;
    let solve_structure = |f: &[c64]| -> Result<Vec<c64>, CouplingError> {
        let mut x = red.restrict(f);
        factor.solve_in_place(&mut x)?;
        Ok(red.expand(&x))
    };
    let u0 = solve_structure(&c.load)?;
    let receivers = receiver_points(c.a);
    let mut a_solver = c.acoustic.analysed_solver(Par::rayon(0))?;
    let mut factorised = false;
    let air = |u: &[Vec<c64>]| -> Result<AirState<Solution>, CouplingError> {
        let u = u.first().map_or(&[][..], Vec::as_slice);
        let src = transfer.source(c.omega, SurfaceMotion::Displacement(u))?;
        let sol = if factorised {
            let mut rhs = c.acoustic.rhs(c.frequency_hz, &[&src])?;
            a_solver.solve_in_place(&mut rhs)?;
            Solution {
                p: rhs,
                medium: c.acoustic.harmonic(c.frequency_hz)?,
                solve_s: 0.0,
            }
        } else {
            factorised = true;
            c.acoustic.solve(c.frequency_hz, &[&src], &mut a_solver)?
        };
        let at = receivers
            .iter()
            .map(|&x| c.acoustic.evaluate(&sol, x))
            .collect::<Result<Vec<c64>, _>>()?;
        Ok(AirState {
            pressure: sol.p.clone(),
            receivers: at,
            extra: sol,
        })
    };
    let bodies = [Body {
        one_way: u0,
        transfers: vec![&transfer],
    }];
    let part = fixed_point(p, &bodies, air, |_, f| solve_structure(f))?;
    // the monolithic solve of the same problem
    let coupled = StrongCoupling::new(
        &c.s_space,
        &c.assembled,
        "outer",
        &c.acoustic,
        "inner",
        c.rho_f,
    )?;
    let mut solver = coupled.analysed_solver(Par::rayon(0))?;
    let mono = coupled.solve(
        &c.acoustic,
        &c.assembled,
        c.frequency_hz,
        &c.load,
        &[],
        &mut solver,
    )?;
    let (ua, _, exact_p) = exact(
        &c.steel,
        [c.a, c.b],
        c.omega,
        [c.rho_f, c.c_f],
        c.p_in,
        mode,
    )?;
    let u = part.displacements.first().map_or(&[][..], Vec::as_slice);
    if u.len() != c.s_space.n_dofs() {
        return Err(CouplingError::FieldLength {
            what: "partitioned shell displacement".into(),
            expected: c.s_space.n_dofs(),
            got: u.len(),
        });
    }
    let (mut du, mut umax, mut err_u): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for n in c.s_space.face_set_nodes("outer")? {
        let x = c.s_space.nodes()[n];
        let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let (mut d2, mut m2) = (0.0, 0.0);
        let mut ur = c64::new(0.0, 0.0);
        for d in 0..3 {
            let i = c.s_space.dof(n, d);
            d2 += (u[i] - mono.displacement[i]).norm_sqr();
            m2 += mono.displacement[i].norm_sqr();
            ur += u[i] * (x[d] / r);
        }
        du = du.max(d2.sqrt());
        umax = umax.max(m2.sqrt());
        err_u = err_u.max((ur - ua * angular(x)).norm() / ua.norm());
    }
    let (mut dp, mut err_p): (f64, f64) = (0.0, 0.0);
    for (x, pp) in receivers.iter().zip(&part.air.receivers) {
        let pm = c.acoustic.evaluate(&mono.pressure, *x)?;
        dp = dp.max((*pp - pm).norm() / pm.norm());
        let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let pe = exact_p(r) * angular(*x);
        err_p = err_p.max((*pp - pe).norm() / pe.norm());
    }
    Ok(PartitionedShellReport {
        iterations: part.iterations,
        changes: part.changes,
        rel_diff_displacement: if umax > 0.0 { du / umax } else { du },
        rel_diff_pressure: dp,
        rel_error_displacement: err_u,
        rel_error_pressure: err_p,
        options: *o,
    })
}
