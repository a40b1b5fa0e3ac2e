//! Verification cases with known answers: Taylor–Green vortices, the lid-driven
//! cavity and the circular cylinder wake. The CLI (`railnoise verify`), the tests
//! and `cargo xtask validate` all run these same functions.

use crate::boundary::{Boundaries, Boundary};
use crate::error::FlowError;
use crate::grid::Grid;
use crate::immersed::{Cylinder, ImmersedSolid, SolidMotion};
use crate::solver::{FlowConfig, FlowSolver, TimeStep};
use serde::Serialize;
use std::f64::consts::PI;

fn config(grid: Grid, boundaries: Boundaries, nu: f64, time_step: TimeStep) -> FlowConfig {
    FlowConfig {
        grid,
        boundaries,
        viscosity: nu,
        density: 1.0,
        smagorinsky: None,
        time_step,
        blow_up_velocity: 1e3,
    }
}

/// The 2-D Taylor–Green vortex on [0, 2π]², periodic: u = sin x cos y F(t),
/// v = −cos x sin y F(t), F = exp(−2νt). One cell in z.
pub fn taylor_green_2d(n: usize, nu: f64, dt: f64) -> Result<FlowSolver, FlowError> {
    let l = 2.0 * PI;
    let grid = Grid::uniform([n, n, 1], [0.0; 3], [l, l, l / n as f64])?;
    let mut s = FlowSolver::new(
        config(grid, Boundaries::periodic(), nu, TimeStep::Fixed(dt)),
        vec![],
    )?;
    s.set_velocity(|x| [x[0].sin() * x[1].cos(), -x[0].cos() * x[1].sin(), 0.0])?;
    Ok(s)
}

/// Largest error of u and v against the exact 2-D Taylor–Green solution at the solver's time.
pub fn taylor_green_2d_error(s: &FlowSolver) -> f64 {
    let g = s.grid();
    let f = (-2.0 * s.config().viscosity * s.time()).exp();
    let mut err = 0.0f64;
    for j in 1..=g.ny {
        for i in 1..=g.nx {
            let q = g.idx(i, j, 1);
            let xu = g.face_position(0, i, j, 1);
            let xv = g.face_position(1, i, j, 1);
            err = err.max((s.velocity()[0][q] - xu[0].sin() * xu[1].cos() * f).abs());
            err = err.max((s.velocity()[1][q] + xv[0].cos() * xv[1].sin() * f).abs());
        }
    }
    err
}

/// The 3-D Taylor–Green vortex on [−π, π]³ (High-Order CFD Workshop case C3.5):
/// u = sin x cos y cos z, v = −cos x sin y cos z, w = 0, ν = 1/Re.
pub fn taylor_green_3d(n: usize, re: f64, dt: f64) -> Result<FlowSolver, FlowError> {
    let grid = Grid::uniform([n, n, n], [-PI; 3], [2.0 * PI; 3])?;
    let mut s = FlowSolver::new(
        config(grid, Boundaries::periodic(), 1.0 / re, TimeStep::Fixed(dt)),
        vec![],
    )?;
    s.set_velocity(|x| {
        [
            x[0].sin() * x[1].cos() * x[2].cos(),
            -x[0].cos() * x[1].sin() * x[2].cos(),
            0.0,
        ]
    })?;
    Ok(s)
}

/// One sample of the Taylor–Green history.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TgvSample {
    /// Time.
    pub t: f64,
    /// Mean kinetic energy ½⟨|u|²⟩.
    pub k: f64,
    /// dK/dt (central difference of the history).
    pub dkdt: f64,
    /// 2νΩ with Ω = ½⟨|ω|²⟩.
    pub two_nu_enstrophy: f64,
}

/// Result of a Taylor–Green run.
#[derive(Debug, Clone, Serialize)]
pub struct TgvResult {
    /// Peak of −dK/dt.
    pub peak_dissipation: f64,
    /// Its time.
    pub peak_time: f64,
    /// Peak of 2νΩ.
    pub peak_two_nu_enstrophy: f64,
    /// Its time.
    pub peak_enstrophy_time: f64,
    /// Throughput of the time stepping: cells × steps / wall-clock second.
    pub cell_steps_per_s: f64,
    /// The history.
    pub series: Vec<TgvSample>,
}

/// Run the 3-D Taylor–Green vortex to `t_end` with step `dt`; `progress(step, steps)` after each step.
pub fn run_taylor_green_3d(
    n: usize,
    re: f64,
    t_end: f64,
    dt: f64,
    mut progress: impl FnMut(u64, u64),
) -> Result<TgvResult, FlowError> {
    let mut s = taylor_green_3d(n, re, dt)?;
    let steps = (t_end / dt).round().max(1.0) as u64;
    let nu = 1.0 / re;
    let mut raw = vec![(0.0, s.kinetic_energy(), 2.0 * nu * s.enstrophy())];
    let mut stepping = 0.0;
    for st in 0..steps {
        let t0 = std::time::Instant::now();
        s.step()?;
        stepping += t0.elapsed().as_secs_f64();
        raw.push((s.time(), s.kinetic_energy(), 2.0 * nu * s.enstrophy()));
        progress(st + 1, steps);
    }
    let m = raw.len();
    let series: Vec<TgvSample> = (0..m)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(m - 1));
            TgvSample {
                t: raw[i].0,
                k: raw[i].1,
                dkdt: (raw[b].1 - raw[a].1) / (raw[b].0 - raw[a].0),
                two_nu_enstrophy: raw[i].2,
            }
        })
        .collect();
    let (pi, pd) = series
        .iter()
        .enumerate()
        .map(|(i, x)| (i, -x.dkdt))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    let (ei, ed) = series
        .iter()
        .enumerate()
        .map(|(i, x)| (i, x.two_nu_enstrophy))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    Ok(TgvResult {
        peak_dissipation: pd,
        peak_time: series[pi].t,
        peak_two_nu_enstrophy: ed,
        peak_enstrophy_time: series[ei].t,
        cell_steps_per_s: s.grid().cells() as f64 * steps as f64 / stepping.max(1e-12),
        series,
    })
}

/// The lid-driven square cavity at Reynolds number `re` (lid speed 1, side 1) on n×n cells, in x–y.
pub fn lid_driven_cavity(re: f64, n: usize) -> Result<FlowSolver, FlowError> {
    let h = 1.0 / n as f64;
    let grid = Grid::uniform([n, n, 1], [0.0; 3], [1.0, 1.0, h])?;
    let boundaries = Boundaries {
        faces: [
            [Boundary::NoSlip, Boundary::NoSlip],
            [Boundary::NoSlip, Boundary::MovingWall([1.0, 0.0, 0.0])],
            [Boundary::Periodic, Boundary::Periodic],
        ],
    };
    let nu = 1.0 / re;
    // Explicit viscous limit of RK3 (about 2.5/(8ν/h²) in 2-D) and CFL 1 at the lid.
    let dt = (0.25 * h * h / nu).min(0.6 * h);
    FlowSolver::new(config(grid, boundaries, nu, TimeStep::Fixed(dt)), vec![])
}

/// Centre-line profiles of the cavity.
#[derive(Debug, Clone, Serialize)]
pub struct CavityResult {
    /// u on the vertical centre line x = ½: pairs (y, u), including the walls.
    pub u_centreline: Vec<[f64; 2]>,
    /// v on the horizontal centre line y = ½: pairs (x, v), including the walls.
    pub v_centreline: Vec<[f64; 2]>,
    /// Time at which the steady state was declared.
    pub time: f64,
    /// Largest |∂u/∂t| at the end.
    pub residual: f64,
}

/// March the cavity to a steady state: max |Δu|/Δt below `tol`, or `t_max` reached.
pub fn run_cavity(
    re: f64,
    n: usize,
    tol: f64,
    t_max: f64,
    mut progress: impl FnMut(f64, f64),
) -> Result<CavityResult, FlowError> {
    if !n.is_multiple_of(2) {
        return Err(FlowError::OutOfRange {
            field: "n".into(),
            value: n as f64,
            allowed: "an even number (the centre lines must be grid lines)".into(),
        });
    }
    let mut s = lid_driven_cavity(re, n)?;
    let mut prev = s.velocity()[0].clone();
    let mut residual = f64::INFINITY;
    let check_every = 50u64;
    while s.time() < t_max {
        let r = s.step()?;
        if s.steps() % check_every == 0 {
            let u = &s.velocity()[0];
            let d = u
                .iter()
                .zip(&prev)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            residual = d / (r.dt * check_every as f64);
            prev.copy_from_slice(u);
            progress(s.time(), residual);
            if residual < tol {
                break;
            }
        }
    }
    let g = s.grid();
    let (u, v) = (&s.velocity()[0], &s.velocity()[1]);
    let m = n / 2;
    let mut uc = vec![[0.0, 0.0]];
    for j in 1..=n {
        uc.push([g.yc(j), u[g.idx(m, j, 1)]]);
    }
    uc.push([1.0, 1.0]);
    let mut vc = vec![[0.0, 0.0]];
    for i in 1..=n {
        vc.push([g.xc(i), v[g.idx(i, m, 1)]]);
    }
    vc.push([1.0, 0.0]);
    Ok(CavityResult {
        u_centreline: uc,
        v_centreline: vc,
        time: s.time(),
        residual,
    })
}

/// Linear interpolation in a table of (x, y) pairs sorted by x.
pub fn interpolate(table: &[[f64; 2]], x: f64) -> f64 {
    let i = table
        .partition_point(|p| p[0] < x)
        .clamp(1, table.len() - 1);
    let (a, b) = (table[i - 1], table[i]);
    a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
}

/// RMS difference between a computed profile and reference points (x, value).
pub fn rms_against(profile: &[[f64; 2]], reference: &[[f64; 2]]) -> f64 {
    let sum: f64 = reference
        .iter()
        .map(|r| (interpolate(profile, r[0]) - r[1]).powi(2))
        .sum();
    (sum / reference.len() as f64).sqrt()
}

/// Result of the cylinder wake.
#[derive(Debug, Clone, Serialize)]
pub struct CylinderResult {
    /// Reynolds number U D / ν.
    pub reynolds: f64,
    /// Strouhal number f D / U from the lift oscillation.
    pub strouhal: f64,
    /// Mean drag coefficient.
    pub drag_coefficient: f64,
    /// RMS lift coefficient.
    pub lift_rms: f64,
    /// Cells across the diameter.
    pub cells_per_diameter: usize,
    /// Simulated time (in D/U).
    pub time: f64,
}

/// Flow past a circular cylinder (D = 1, U = 1) through the immersed boundary, in the
/// x–z plane (axis along y): inlet 10 D upstream, convective outlet 15 D downstream,
/// slip walls 12 D above and below on a z grid clustered about the cylinder
/// (blockage 1/24).
pub fn run_cylinder(
    re: f64,
    cells_per_diameter: usize,
    t_end: f64,
    mut progress: impl FnMut(f64, f64),
) -> Result<CylinderResult, FlowError> {
    let h = 1.0 / cells_per_diameter as f64;
    let lx = 25.0;
    let nx = (lx / h).round() as usize;
    let z = Grid::clustered_z(-12.0, 12.0, [-1.0, 1.0], h, 1.06)?;
    let grid = Grid::stretched(nx, 1, [-10.0, 0.0, 0.0], [lx, h], z)?;
    let boundaries = Boundaries {
        faces: [
            [
                Boundary::uniform_inlet([1.0, 0.0, 0.0]),
                Boundary::ConvectiveOutlet,
            ],
            [Boundary::Periodic, Boundary::Periodic],
            [Boundary::Slip, Boundary::Slip],
        ],
    };
    let cyl = Cylinder {
        centre: [0.0, 0.0, 0.0],
        axis: 1,
        radius: 0.5,
        motion: SolidMotion::Fixed,
    };
    let solids: Vec<Box<dyn ImmersedSolid>> = vec![Box::new(cyl)];
    let dt = (0.8 * h / 1.6).min(0.3 * h * h * re);
    let mut s = FlowSolver::new(
        config(grid, boundaries, 1.0 / re, TimeStep::Fixed(dt)),
        solids,
    )?;
    // A small asymmetric disturbance starts the shedding early.
    s.set_velocity(|x| {
        [
            1.0,
            0.0,
            0.05 * (-(x[0] - 2.0).powi(2) - x[2].powi(2)).exp(),
        ]
    })?;
    let lz = h;
    let q = 0.5 * 1.0 * lz; // ½ρU²·D·L_z with D = 1
    let mut lift = vec![];
    let mut drag = vec![];
    while s.time() < t_end {
        s.step()?;
        let f = s.solid_forces()[0];
        lift.push((s.time(), f[2] / q));
        drag.push(f[0] / q);
        if s.steps() % 100 == 0 {
            progress(s.time(), t_end);
        }
    }
    // Analyse the last half of the record.
    let start = lift.len() / 2;
    let tail = &lift[start..];
    let mean_l = tail.iter().map(|p| p.1).sum::<f64>() / tail.len() as f64;
    let mut crossings = vec![];
    for w in tail.windows(2) {
        let (a, b) = (w[0].1 - mean_l, w[1].1 - mean_l);
        if a < 0.0 && b >= 0.0 {
            crossings.push(w[0].0 + (w[1].0 - w[0].0) * (-a) / (b - a));
        }
    }
    let strouhal = if crossings.len() >= 2 {
        (crossings.len() - 1) as f64 / (crossings[crossings.len() - 1] - crossings[0])
    } else {
        f64::NAN
    };
    let cd = drag[start..].iter().sum::<f64>() / (drag.len() - start) as f64;
    let cl_rms =
        (tail.iter().map(|p| (p.1 - mean_l).powi(2)).sum::<f64>() / tail.len() as f64).sqrt();
    Ok(CylinderResult {
        reynolds: re,
        strouhal,
        drag_coefficient: cd,
        lift_rms: cl_rms,
        cells_per_diameter,
        time: s.time(),
    })
}

/// Reference data shipped in `crates/railnoise-flow/data/flow/` (see its README for the sources).
pub mod reference {
    /// Ghia, Ghia & Shin (1982) Table I: u on the vertical centre line (y, u) for Re 100 and 1000.
    pub const GHIA_U: &str = include_str!("../data/flow/ghia1982_u_vertical_centreline.csv");
    /// Ghia, Ghia & Shin (1982) Table II: v on the horizontal centre line (x, v) for Re 100 and 1000.
    pub const GHIA_V: &str = include_str!("../data/flow/ghia1982_v_horizontal_centreline.csv");
    /// 512³ spectral DNS of the Taylor–Green vortex at Re 1600: t, K, 2νΩ, Ω.
    pub const TGV_1600_DNS: &str = include_str!("../data/flow/tgv_re1600_dns.csv");

    /// Parse a numeric CSV with one header line.
    pub fn parse(text: &str) -> Vec<Vec<f64>> {
        text.lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                l.split(',')
                    .map(|x| x.trim().parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect()
    }

    /// The Ghia points (coordinate, value) of `table` (GHIA_U or GHIA_V) for Re 100 or 1000, sorted.
    pub fn ghia(table: &str, re: f64) -> Option<Vec<[f64; 2]>> {
        let col = if re == 100.0 {
            1
        } else if re == 1000.0 {
            2
        } else {
            return None;
        };
        let mut v: Vec<[f64; 2]> = parse(table).iter().map(|r| [r[0], r[col]]).collect();
        v.sort_by(|a, b| a[0].total_cmp(&b[0]));
        Some(v)
    }
}
