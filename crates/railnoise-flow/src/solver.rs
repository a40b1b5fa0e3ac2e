//! The incompressible LES solver: projection with low-storage RK3 on the MAC grid.

use crate::boundary::{Boundaries, Boundary};
use crate::error::{check_positive, check_range, FlowError};
use crate::grid::Grid;
use crate::immersed::{build_forcing, ForcingPoint, ImmersedSolid};
use crate::poisson::{PoissonSolver, PressureBc};
use rayon::prelude::*;

/// Low-storage RK3 coefficients (Wray 1990; Spalart, Moser & Rogers 1991): γ_k and ζ_k.
const RK3: [(f64, f64); 3] = [
    (8.0 / 15.0, 0.0),
    (5.0 / 12.0, -17.0 / 60.0),
    (3.0 / 4.0, -5.0 / 12.0),
];

/// Smagorinsky subgrid model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Smagorinsky {
    /// C_s (the seed's "subgrid turbulent viscosity coefficient", 0.1).
    pub coefficient: f64,
    /// Van Driest damping `1 − exp(−y⁺/26)` of the length scale near no-slip walls and solids.
    pub van_driest: bool,
}

impl Default for Smagorinsky {
    fn default() -> Self {
        Smagorinsky {
            coefficient: 0.1,
            van_driest: false,
        }
    }
}

/// Time-step control.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum TimeStep {
    /// A fixed step, s.
    Fixed(f64),
    /// Adaptive: the step that gives the CFL number `cfl`, capped by `max_dt` and the viscous limit.
    Adaptive {
        /// Target CFL number Δt·Σ|u_i|/Δx_i (RK3 with central differences is stable to about 1.7).
        cfl: f64,
        /// Largest step allowed, s.
        max_dt: f64,
    },
}

/// Everything that defines a flow problem.
#[derive(Clone)]
pub struct FlowConfig {
    /// The grid.
    pub grid: Grid,
    /// Conditions on the six faces.
    pub boundaries: Boundaries,
    /// Kinematic viscosity ν, m²/s.
    pub viscosity: f64,
    /// Density ρ, kg/m³ (pressure and forces are reported in Pa and N with it).
    pub density: f64,
    /// Subgrid model (None: no model, a DNS or laminar computation).
    pub smagorinsky: Option<Smagorinsky>,
    /// Time-step control.
    pub time_step: TimeStep,
    /// A velocity magnitude that counts as blow-up, m/s.
    pub blow_up_velocity: f64,
}

/// What one step did: the CFL report.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StepReport {
    /// Steps taken so far.
    pub step: u64,
    /// Time reached, s.
    pub time: f64,
    /// The step used, s.
    pub dt: f64,
    /// CFL number Δt·max Σ|u_i|/Δx_i after the step.
    pub cfl: f64,
    /// Viscous number Δt·(ν + ν_t,max)·Σ 1/Δx_i².
    pub viscous_number: f64,
    /// Largest velocity component magnitude, m/s.
    pub max_velocity: f64,
    /// Largest |∇·u|·Δt after projection (round-off if the projection is exact).
    pub max_divergence: f64,
}

struct Saved {
    u: [Vec<f64>; 3],
    p: Vec<f64>,
    time: f64,
    step: u64,
}

/// The solver: state and all working memory (allocated once).
pub struct FlowSolver {
    pub(crate) cfg: FlowConfig,
    pub(crate) u: [Vec<f64>; 3],
    h_new: [Vec<f64>; 3],
    h_old: [Vec<f64>; 3],
    pub(crate) p: Vec<f64>,
    nut: Vec<f64>,
    wall_distance: Vec<f64>,
    poisson: PoissonSolver,
    solids: Vec<Box<dyn ImmersedSolid>>,
    forcing: [Vec<ForcingPoint>; 3],
    impulse: Vec<[f64; 3]>,
    force: Vec<[f64; 3]>,
    /// Unknown faces per component: padded index ranges per direction.
    ranges: [([usize; 3], [usize; 3]); 3],
    pub(crate) time: f64,
    pub(crate) step: u64,
    last_rate: f64,
    last_nut_max: f64,
    saved: Option<Saved>,
}

impl FlowSolver {
    /// Check the configuration, plan the Poisson solver and allocate all fields (at rest).
    pub fn new(
        cfg: FlowConfig,
        solids: Vec<Box<dyn ImmersedSolid>>,
    ) -> Result<FlowSolver, FlowError> {
        check_positive("flow.viscosity", cfg.viscosity)?;
        check_positive("flow.density", cfg.density)?;
        check_positive("flow.blow_up_velocity", cfg.blow_up_velocity)?;
        match cfg.time_step {
            TimeStep::Fixed(dt) => {
                check_positive("flow.dt", dt)?;
            }
            TimeStep::Adaptive { cfl, max_dt } => {
                check_range("flow.cfl", cfl, 1e-6, 1.7)?;
                check_positive("flow.max_dt", max_dt)?;
            }
        }
        if let Some(s) = cfg.smagorinsky {
            check_range("les.smagorinsky", s.coefficient, 0.0, 0.5)?;
        }
        let g = &cfg.grid;
        let n = [g.nx, g.ny, g.nz];
        for d in 0..3 {
            let [lo, hi] = &cfg.boundaries.faces[d];
            let plo = matches!(lo, Boundary::Periodic);
            let phi = matches!(hi, Boundary::Periodic);
            if plo != phi {
                return Err(FlowError::Inconsistent {
                    field: format!("boundary.{}", ["x", "y", "z"][d]),
                    message: format!("periodic on one face only ({} / {})", lo.name(), hi.name()),
                });
            }
            if !plo && n[d] < 2 {
                return Err(FlowError::OutOfRange {
                    field: format!("grid.n{}", ["x", "y", "z"][d]),
                    value: n[d] as f64,
                    allowed: "at least 2 cells between non-periodic faces".into(),
                });
            }
        }
        // Velocity, two RK3 right-hand sides and the saved state (3 components each), pressure
        // and its saved copy, eddy viscosity, wall distance, and the Poisson solver's
        // transform buffers (about three per cell): 18 f64 per padded cell.
        let bytes = 18.0 * 8.0 * g.padded_len() as f64;
        railnoise_core::check_memory(
            &format!("the flow grid ({} × {} × {} cells)", g.nx, g.ny, g.nz),
            bytes,
            "a coarser grid (les.grid.spacing, or a smaller box)",
        )?;
        let poisson = PoissonSolver::new(g, cfg.boundaries.pressure_bcs())?;
        let len = g.padded_len();
        let ranges = std::array::from_fn(|c| {
            let lo = [1, 1, 1];
            let mut hi = n;
            if !matches!(cfg.boundaries.faces[c][0], Boundary::Periodic) {
                hi[c] -= 1;
            }
            (lo, hi)
        });
        let forcing =
            std::array::from_fn(|c| build_forcing(g, &solids, c, ranges[c].0, ranges[c].1));
        let mut solver = FlowSolver {
            u: std::array::from_fn(|_| vec![0.0; len]),
            h_new: std::array::from_fn(|_| vec![0.0; len]),
            h_old: std::array::from_fn(|_| vec![0.0; len]),
            p: vec![0.0; len],
            nut: if cfg.smagorinsky.is_some() {
                vec![0.0; len]
            } else {
                vec![]
            },
            wall_distance: vec![],
            poisson,
            impulse: vec![[0.0; 3]; solids.len()],
            force: vec![[0.0; 3]; solids.len()],
            solids,
            forcing,
            ranges,
            time: 0.0,
            step: 0,
            last_rate: 0.0,
            last_nut_max: 0.0,
            saved: None,
            cfg,
        };
        if solver.cfg.smagorinsky.is_some_and(|s| s.van_driest) {
            solver.wall_distance = solver.compute_wall_distance();
        }
        solver.set_boundary_normal(0.0);
        solver.apply_ghosts();
        Ok(solver)
    }

    /// The configuration.
    pub fn config(&self) -> &FlowConfig {
        &self.cfg
    }
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.cfg.grid
    }
    /// Time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }
    /// Padded face velocities `[u, v, w]` (see [`Grid`] for the layout).
    pub fn velocity(&self) -> &[Vec<f64>; 3] {
        &self.u
    }
    /// Padded kinematic pressure p/ρ at cell centres, m²/s² (the projection's φ).
    pub fn kinematic_pressure(&self) -> &[f64] {
        &self.p
    }
    /// Number of immersed solids.
    pub fn solids(&self) -> &[Box<dyn ImmersedSolid>] {
        &self.solids
    }
    /// Number of forced points per velocity component.
    pub fn forcing_points(&self) -> [usize; 3] {
        std::array::from_fn(|c| self.forcing[c].len())
    }
    /// Force of the fluid on each solid during the last step, N (from the direct-forcing impulse).
    pub fn solid_forces(&self) -> &[[f64; 3]] {
        &self.force
    }

    /// Set the velocity from a function of position (evaluated at each component's face).
    /// The field is then projected so that it is divergence-free.
    pub fn set_velocity(
        &mut self,
        f: impl Fn([f64; 3]) -> [f64; 3] + Sync,
    ) -> Result<(), FlowError> {
        let g = self.cfg.grid.clone();
        for c in 0..3 {
            let u = &mut self.u[c];
            for k in 0..g.nz + 2 {
                for j in 0..g.ny + 2 {
                    for i in 0..g.nx + 2 {
                        u[g.idx(i, j, k)] = f(g.face_position(c, i, j, k))[c];
                    }
                }
            }
        }
        self.set_boundary_normal(0.0);
        self.apply_forcing(false);
        self.project(1.0);
        self.apply_ghosts();
        self.check_state(0.0)?;
        Ok(())
    }

    /// Take one RK3 step; returns the CFL report. On NaN or blow-up the state
    /// of the previous step is restored (when it was saved by [`FlowSolver::advance`]).
    pub fn step(&mut self) -> Result<StepReport, FlowError> {
        let dt = self.next_dt();
        for (st, &(gamma, zeta)) in RK3.iter().enumerate() {
            self.stage(st, gamma, zeta, dt);
        }
        self.apply_ghosts();
        self.time += dt;
        self.step += 1;
        for (f, imp) in self.force.iter_mut().zip(self.impulse.iter_mut()) {
            for d in 0..3 {
                f[d] = -self.cfg.density * imp[d] / dt;
                imp[d] = 0.0;
            }
        }
        self.check_state(dt)
    }

    /// Take `steps` steps, saving the last good state before each, and call
    /// `each` with every report. On blow-up the last good state is restored
    /// and the error returned.
    pub fn advance(
        &mut self,
        steps: u64,
        mut each: impl FnMut(&FlowSolver, &StepReport) -> Result<(), FlowError>,
    ) -> Result<(), FlowError> {
        for _ in 0..steps {
            self.save_state();
            match self.step() {
                Ok(r) => each(self, &r)?,
                Err(e) => {
                    self.restore_state();
                    return Err(e);
                }
            }
        }
        Ok(())
    }

    fn save_state(&mut self) {
        match &mut self.saved {
            Some(s) => {
                for c in 0..3 {
                    s.u[c].copy_from_slice(&self.u[c]);
                }
                s.p.copy_from_slice(&self.p);
                s.time = self.time;
                s.step = self.step;
            }
            None => {
                self.saved = Some(Saved {
                    u: self.u.clone(),
                    p: self.p.clone(),
                    time: self.time,
                    step: self.step,
                })
            }
        }
    }

    fn restore_state(&mut self) {
        if let Some(s) = &self.saved {
            for c in 0..3 {
                self.u[c].copy_from_slice(&s.u[c]);
            }
            self.p.copy_from_slice(&s.p);
            self.time = s.time;
            self.step = s.step;
        }
    }

    fn next_dt(&mut self) -> f64 {
        match self.cfg.time_step {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Adaptive { cfl, max_dt } => {
                if self.last_rate == 0.0 {
                    self.last_rate = self.max_rate().0;
                }
                let mut dt = if self.last_rate > 0.0 {
                    cfl / self.last_rate
                } else {
                    max_dt
                };
                let nu = self.cfg.viscosity + self.last_nut_max;
                let g = &self.cfg.grid;
                let hmin = g.min_spacing();
                let inv2 = 1.0 / (g.dx * g.dx) + 1.0 / (g.dy * g.dy) + 1.0 / (hmin * hmin);
                // RK3 reaches −2.5 on the real axis; keep a margin.
                dt = dt.min(0.5 / (nu * inv2)).min(max_dt);
                dt
            }
        }
    }

    fn stage(&mut self, st: usize, gamma: f64, zeta: f64, dt: f64) {
        let cdt = (gamma + zeta) * dt;
        self.apply_ghosts();
        if self.cfg.smagorinsky.is_some() {
            self.compute_nut();
        }
        self.compute_rhs();
        // u ← u + Δt(γ H + ζ H_old) on the unknown faces, then H_old ← H.
        let g = &self.cfg.grid;
        let s = g.strides();
        let plane = s[2];
        for c in 0..3 {
            let (lo, hi) = self.ranges[c];
            let h = &self.h_new[c];
            let ho = &self.h_old[c];
            let (gdt, zdt) = (gamma * dt, if st == 0 { 0.0 } else { zeta * dt });
            self.u[c]
                .par_chunks_mut(plane)
                .enumerate()
                .filter(|(k, _)| *k >= lo[2] && *k <= hi[2])
                .for_each(|(k, slab)| {
                    for j in lo[1]..=hi[1] {
                        let b = j * s[1];
                        let q0 = k * plane + b;
                        let (a, e) = (lo[0], hi[0] + 1);
                        let out = &mut slab[b + a..b + e];
                        let hn = &h[q0 + a..q0 + e];
                        let hp = &ho[q0 + a..q0 + e];
                        if zdt == 0.0 {
                            out.iter_mut().zip(hn).for_each(|(u, h)| *u += gdt * h);
                        } else {
                            for ((u, h), o) in out.iter_mut().zip(hn).zip(hp) {
                                *u += gdt * h + zdt * o;
                            }
                        }
                    }
                });
        }
        std::mem::swap(&mut self.h_new, &mut self.h_old);
        self.set_boundary_normal(cdt);
        self.apply_forcing(true);
        self.project(cdt);
    }

    /// Fill the ghost layers of the velocity from the boundary conditions.
    pub(crate) fn apply_ghosts(&mut self) {
        let g = &self.cfg.grid;
        let n = [g.nx, g.ny, g.nz];
        let s = g.strides();
        for d in 0..3 {
            let (d1, d2) = ((d + 1) % 3, (d + 2) % 3);
            for side in 0..2 {
                let bc = &self.cfg.boundaries.faces[d][side];
                let (ghost, inner) = if side == 0 { (0, 1) } else { (n[d] + 1, n[d]) };
                for a in 0..n[d1] + 2 {
                    for b in 0..n[d2] + 2 {
                        let base = a * s[d1] + b * s[d2];
                        let qg = base + ghost * s[d];
                        let qi = base + inner * s[d];
                        for c in 0..3 {
                            let u = &mut self.u[c];
                            match bc {
                                Boundary::Periodic => {
                                    let src = if side == 0 { n[d] } else { 1 };
                                    u[qg] = u[base + src * s[d]];
                                }
                                _ if c == d => {
                                    if side == 1 {
                                        u[qg] = u[qi];
                                    }
                                }
                                Boundary::NoSlip => u[qg] = -u[qi],
                                Boundary::MovingWall(v) => u[qg] = 2.0 * v[c] - u[qi],
                                Boundary::Inlet(inlet) => {
                                    let mut ijk = [0; 3];
                                    ijk[d] = inner;
                                    ijk[d1] = a;
                                    ijk[d2] = b;
                                    let mut x = g.face_position(c, ijk[0], ijk[1], ijk[2]);
                                    x[d] = if side == 0 {
                                        g.origin[d]
                                    } else {
                                        g.origin[d] + g.length()[d]
                                    };
                                    u[qg] = 2.0 * inlet.velocity(x)[c] - u[qi];
                                }
                                Boundary::Slip
                                | Boundary::ConvectiveOutlet
                                | Boundary::PressureOutlet => u[qg] = u[qi],
                            }
                        }
                    }
                }
            }
        }
    }

    /// Set the normal velocity on non-periodic boundary faces. `cdt` is the
    /// stage step for the convective outlet (0: leave outlets as they are).
    fn set_boundary_normal(&mut self, cdt: f64) {
        let g = self.cfg.grid.clone();
        let n = [g.nx, g.ny, g.nz];
        let s = g.strides();
        let mut conv_area = 0.0;
        for d in 0..3 {
            let (d1, d2) = ((d + 1) % 3, (d + 2) % 3);
            for side in 0..2 {
                let bc = self.cfg.boundaries.faces[d][side].clone();
                if matches!(bc, Boundary::Periodic) {
                    continue;
                }
                let (face, adj) = if side == 0 { (0, 1) } else { (n[d], n[d] - 1) };
                // Mean outward normal velocity for the convective condition.
                let uc = if bc.is_outlet() && cdt > 0.0 {
                    let (q, a) = self.face_flux(d, side);
                    (q / a).max(0.0)
                } else {
                    0.0
                };
                if matches!(bc, Boundary::ConvectiveOutlet) {
                    conv_area += self.face_flux(d, side).1;
                }
                let h = [g.dx, g.dy, 0.0];
                for a in 1..=n[d1] {
                    for b in 1..=n[d2] {
                        let base = a * s[d1] + b * s[d2];
                        let q = base + face * s[d];
                        let mut ijk = [0; 3];
                        ijk[d] = face;
                        ijk[d1] = a;
                        ijk[d2] = b;
                        let u = &mut self.u[d];
                        match &bc {
                            Boundary::NoSlip | Boundary::Slip => u[q] = 0.0,
                            Boundary::MovingWall(v) => u[q] = v[d],
                            Boundary::Inlet(inlet) => {
                                u[q] = inlet.velocity(g.face_position(d, ijk[0], ijk[1], ijk[2]))[d]
                            }
                            Boundary::ConvectiveOutlet | Boundary::PressureOutlet => {
                                if cdt > 0.0 {
                                    let hn = if d == 2 {
                                        g.dz[if side == 0 { 1 } else { n[2] }]
                                    } else {
                                        h[d]
                                    };
                                    let qa = base + adj * s[d];
                                    u[q] -= cdt * uc * (u[q] - u[qa]) / hn;
                                }
                            }
                            Boundary::Periodic => {}
                        }
                    }
                }
            }
        }
        // Mass conservation: with Neumann pressure everywhere the net outflow must vanish exactly.
        if conv_area > 0.0 && self.poisson.is_singular() {
            let mut net = 0.0;
            for d in 0..3 {
                for side in 0..2 {
                    if !matches!(self.cfg.boundaries.faces[d][side], Boundary::Periodic) {
                        net += self.face_flux(d, side).0;
                    }
                }
            }
            let shift = net / conv_area;
            for d in 0..3 {
                let (d1, d2) = ((d + 1) % 3, (d + 2) % 3);
                for side in 0..2 {
                    if !matches!(
                        self.cfg.boundaries.faces[d][side],
                        Boundary::ConvectiveOutlet
                    ) {
                        continue;
                    }
                    let face = if side == 0 { 0 } else { n[d] };
                    let sign = if side == 0 { -1.0 } else { 1.0 };
                    for a in 1..=n[d1] {
                        for b in 1..=n[d2] {
                            self.u[d][a * s[d1] + b * s[d2] + face * s[d]] -= sign * shift;
                        }
                    }
                }
            }
        }
    }

    /// Outward volume flux and area of a boundary face.
    fn face_flux(&self, d: usize, side: usize) -> (f64, f64) {
        let g = &self.cfg.grid;
        let n = [g.nx, g.ny, g.nz];
        let s = g.strides();
        let (d1, d2) = ((d + 1) % 3, (d + 2) % 3);
        let face = if side == 0 { 0 } else { n[d] };
        let sign = if side == 0 { -1.0 } else { 1.0 };
        let (mut q, mut area) = (0.0, 0.0);
        for a in 1..=n[d1] {
            for b in 1..=n[d2] {
                let mut ijk = [0; 3];
                ijk[d1] = a;
                ijk[d2] = b;
                let hz = g.dz[ijk[2].max(1)];
                let da = match d {
                    0 => g.dy * hz,
                    1 => g.dx * hz,
                    _ => g.dx * g.dy,
                };
                q += sign * self.u[d][a * s[d1] + b * s[d2] + face * s[d]] * da;
                area += da;
            }
        }
        (q, area)
    }

    /// Direct forcing on the unknown faces; accumulates the impulse on each solid.
    fn apply_forcing(&mut self, record: bool) {
        let g = &self.cfg.grid;
        for c in 0..3 {
            let u = &mut self.u[c];
            for fp in &self.forcing[c] {
                let target = fp.surface_velocity + (u[fp.nbr] - fp.surface_velocity) * fp.weight;
                if record {
                    let k = fp.idx / g.strides()[2];
                    let vol = g.dx * g.dy * if c == 2 { g.dzc[k.min(g.nz)] } else { g.dz[k] };
                    self.impulse[fp.solid][c] += (target - u[fp.idx]) * vol;
                }
                u[fp.idx] = target;
            }
        }
    }

    /// Project onto divergence-free fields: solve L φ = D u / (cΔt), u ← u − cΔt G φ.
    fn project(&mut self, cdt: f64) {
        let g = &self.cfg.grid;
        let (nx, ny, nz) = (g.nx, g.ny, g.nz);
        let s = g.strides();
        let inv = [1.0 / g.dx, 1.0 / g.dy];
        let buf = self.poisson.buffer_mut();
        let [u, v, w] = &self.u;
        let dz = &g.dz;
        buf.par_chunks_mut(nx * ny)
            .enumerate()
            .for_each(|(k0, slab)| {
                let k = k0 + 1;
                let idz = 1.0 / dz[k];
                for j in 1..=ny {
                    for i in 1..=nx {
                        let q = i + s[1] * j + s[2] * k;
                        slab[(j - 1) * nx + i - 1] = ((u[q] - u[q - 1]) * inv[0]
                            + (v[q] - v[q - s[1]]) * inv[1]
                            + (w[q] - w[q - s[2]]) * idz)
                            / cdt;
                    }
                }
            });
        self.poisson.solve_in_place();
        // φ into the padded pressure array, ghosts from the pressure conditions.
        let sol = self.poisson.buffer_mut();
        let p = &mut self.p;
        p.par_chunks_mut(s[2]).enumerate().for_each(|(k, slab)| {
            if k == 0 || k > nz {
                return;
            }
            for j in 1..=ny {
                let src = &sol[(k - 1) * nx * ny + (j - 1) * nx..(k - 1) * nx * ny + j * nx];
                slab[j * s[1] + 1..j * s[1] + 1 + nx].copy_from_slice(src);
            }
        });
        let bcs = self.cfg.boundaries.pressure_bcs();
        fill_scalar_ghosts(g, &bcs, p);
        // Correct the unknown faces, and the outlet faces where p is prescribed.
        for c in 0..3 {
            let (lo, mut hi) = self.ranges[c];
            let mut lo = lo;
            if bcs[c][1] == PressureBc::Dirichlet {
                hi[c] += 1;
            }
            if bcs[c][0] == PressureBc::Dirichlet {
                lo[c] = 0;
            }
            let dzc = &g.dzc;
            let sc = s[c];
            let p = &self.p;
            let h = [g.dx, g.dy];
            self.u[c]
                .par_chunks_mut(s[2])
                .enumerate()
                .filter(|(k, _)| *k >= lo[2] && *k <= hi[2])
                .for_each(|(k, slab)| {
                    let f = cdt / if c == 2 { dzc[k] } else { h[c] };
                    for j in lo[1]..=hi[1] {
                        for i in lo[0]..=hi[0] {
                            let q = i + s[1] * j;
                            let qq = q + s[2] * k;
                            slab[q] -= f * (p[qq + sc] - p[qq]);
                        }
                    }
                });
        }
    }

    fn compute_rhs(&mut self) {
        let g = &self.cfg.grid;
        let s = g.strides();
        let nu = self.cfg.viscosity;
        let les = self.cfg.smagorinsky.is_some();
        let vel = [&self.u[0][..], &self.u[1][..], &self.u[2][..]];
        let nut = &self.nut[..];
        let [h0, h1, h2] = &mut self.h_new;
        let ranges = self.ranges;
        macro_rules! run {
            ($c:expr, $h:expr) => {{
                let (lo, hi) = ranges[$c];
                $h.par_chunks_mut(s[2])
                    .enumerate()
                    .filter(|(k, _)| *k >= lo[2] && *k <= hi[2])
                    .for_each(|(k, out)| {
                        let m = metrics::<{ $c }>(g, k);
                        for j in lo[1]..=hi[1] {
                            let row = j * s[1];
                            let base = k * s[2] + row;
                            if les {
                                stress_row::<{ $c }>(
                                    &vel,
                                    nut,
                                    base,
                                    lo[0],
                                    hi[0],
                                    s,
                                    &m,
                                    nu,
                                    &mut out[row..row + hi[0] + 1],
                                );
                            } else {
                                laplace_row::<{ $c }>(
                                    &vel,
                                    base,
                                    lo[0],
                                    hi[0],
                                    s,
                                    &m,
                                    nu,
                                    &mut out[row..row + hi[0] + 1],
                                );
                            }
                        }
                    });
            }};
        }
        run!(0, h0);
        run!(1, h1);
        run!(2, h2);
    }

    fn compute_nut(&mut self) {
        let g = &self.cfg.grid;
        let s = g.strides();
        let smag = self.cfg.smagorinsky.expect("called with LES only");
        let vel = [&self.u[0][..], &self.u[1][..], &self.u[2][..]];
        let (nx, ny, nz) = (g.nx, g.ny, g.nz);
        let nu = self.cfg.viscosity;
        let wd = &self.wall_distance;
        let max = self
            .nut
            .par_chunks_mut(s[2])
            .enumerate()
            .map(|(k, out)| {
                if k == 0 || k > nz {
                    return 0.0f64;
                }
                let h = [g.dx, g.dy, g.dz[k]];
                let zc_up = g.dzc[k];
                let zc_dn = g.dzc[k - 1];
                let delta = (g.dx * g.dy * g.dz[k]).cbrt() * smag.coefficient;
                let mut mx = 0.0f64;
                for j in 1..=ny {
                    for i in 1..=nx {
                        let q = k * s[2] + j * s[1] + i;
                        let mut sii = 0.0;
                        for d in 0..3 {
                            let e = (vel[d][q] - vel[d][q - s[d]]) / h[d];
                            sii += e * e;
                        }
                        let mut sij = 0.0;
                        for (c, d) in [(0usize, 1usize), (0, 2), (1, 2)] {
                            let (dc, dd_up, dd_dn) = (
                                h[c],
                                if d == 2 { zc_up } else { h[d] },
                                if d == 2 { zc_dn } else { h[d] },
                            );
                            let e = |b: usize, dd: f64| {
                                (vel[c][b + s[d]] - vel[c][b]) / dd
                                    + (vel[d][b + s[c]] - vel[d][b]) / dc
                            };
                            let m = 0.125
                                * (e(q, dd_up)
                                    + e(q - s[c], dd_up)
                                    + e(q - s[d], dd_dn)
                                    + e(q - s[c] - s[d], dd_dn));
                            sij += m * m;
                        }
                        let smag_s = (2.0 * sii + 4.0 * sij).sqrt();
                        let mut l = delta;
                        if smag.van_driest {
                            let yplus = wd[q] * (nu * smag_s).sqrt() / nu;
                            l *= 1.0 - (-yplus / 26.0).exp();
                        }
                        let v = l * l * smag_s;
                        out[j * s[1] + i] = v;
                        mx = mx.max(v);
                    }
                }
                mx
            })
            .reduce(|| 0.0, f64::max);
        self.last_nut_max = max;
        // Ghosts: zero gradient (periodic wrap where periodic).
        let bcs = self.cfg.boundaries.pressure_bcs().map(|b| {
            b.map(|x| {
                if x == PressureBc::Periodic {
                    x
                } else {
                    PressureBc::Neumann
                }
            })
        });
        fill_scalar_ghosts(g, &bcs, &mut self.nut);
    }

    fn compute_wall_distance(&self) -> Vec<f64> {
        let g = &self.cfg.grid;
        let mut out = vec![f64::INFINITY; g.padded_len()];
        let len = g.length();
        for k in 0..g.nz + 2 {
            for j in 0..g.ny + 2 {
                for i in 0..g.nx + 2 {
                    let x = g.cell_centre(i, j, k);
                    let mut d = f64::INFINITY;
                    for dir in 0..3 {
                        for side in 0..2 {
                            if self.cfg.boundaries.faces[dir][side].is_no_slip_wall() {
                                let wall = g.origin[dir] + if side == 1 { len[dir] } else { 0.0 };
                                d = d.min((x[dir] - wall).abs());
                            }
                        }
                    }
                    for s in &self.solids {
                        d = d.min(s.signed_distance(x).max(0.0));
                    }
                    out[g.idx(i, j, k)] = d;
                }
            }
        }
        out
    }

    /// Largest Σ|u_i|/Δx_i and largest component magnitude over the unknowns, NaN-aware.
    fn max_rate(&self) -> (f64, f64, bool, f64) {
        let g = &self.cfg.grid;
        let s = g.strides();
        let [u, v, w] = &self.u;
        let (nx, ny, nz) = (g.nx, g.ny, g.nz);
        (1..=nz)
            .into_par_iter()
            .map(|k| {
                let inv = [1.0 / g.dx, 1.0 / g.dy, 1.0 / g.dz[k]];
                let (mut r, mut m, mut bad, mut dv) = (0.0f64, 0.0f64, false, 0.0f64);
                for j in 1..=ny {
                    for i in 1..=nx {
                        let q = k * s[2] + j * s[1] + i;
                        let (a, b, c) = (u[q].abs(), v[q].abs(), w[q].abs());
                        bad |= !(a + b + c).is_finite();
                        r = r.max(a * inv[0] + b * inv[1] + c * inv[2]);
                        m = m.max(a.max(b).max(c));
                        let d = (u[q] - u[q - 1]) * inv[0]
                            + (v[q] - v[q - s[1]]) * inv[1]
                            + (w[q] - w[q - s[2]]) * inv[2];
                        dv = dv.max(d.abs());
                    }
                }
                (r, m, bad, dv)
            })
            .reduce(
                || (0.0, 0.0, false, 0.0),
                |x, y| (x.0.max(y.0), x.1.max(y.1), x.2 | y.2, x.3.max(y.3)),
            )
    }

    /// Largest |D u| over the cells, 1/s.
    pub fn max_divergence(&self) -> f64 {
        let g = &self.cfg.grid;
        let s = g.strides();
        let [u, v, w] = &self.u;
        (1..=g.nz)
            .into_par_iter()
            .map(|k| {
                let mut m = 0.0f64;
                for j in 1..=g.ny {
                    for i in 1..=g.nx {
                        let q = k * s[2] + j * s[1] + i;
                        let d = (u[q] - u[q - 1]) / g.dx
                            + (v[q] - v[q - s[1]]) / g.dy
                            + (w[q] - w[q - s[2]]) / g.dz[k];
                        m = m.max(d.abs());
                    }
                }
                m
            })
            .reduce(|| 0.0, f64::max)
    }

    fn check_state(&mut self, dt: f64) -> Result<StepReport, FlowError> {
        let (rate, vmax, bad, div) = self.max_rate();
        self.last_rate = rate;
        let g = &self.cfg.grid;
        let hmin = g.min_spacing();
        let inv2 = 1.0 / (g.dx * g.dx) + 1.0 / (g.dy * g.dy) + 1.0 / (hmin * hmin);
        let report = StepReport {
            step: self.step,
            time: self.time,
            dt,
            cfl: rate * dt,
            viscous_number: dt * (self.cfg.viscosity + self.last_nut_max) * inv2,
            max_velocity: if bad { f64::NAN } else { vmax },
            max_divergence: div * dt,
        };
        let reason = if bad {
            Some("NaN or infinite velocity".to_string())
        } else if vmax > self.cfg.blow_up_velocity {
            Some(format!(
                "velocity exceeds flow.blow_up_velocity = {} m/s",
                self.cfg.blow_up_velocity
            ))
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(FlowError::BlowUp {
                step: self.step,
                time: self.time,
                reason,
                max_velocity: report.max_velocity,
                cfl: report.cfl,
                last_good_step: self.saved.as_ref().map_or(0, |s| s.step),
            });
        }
        Ok(report)
    }

    /// Cell-centred velocity of interior cells (x fastest), m/s.
    pub fn cell_velocity_into(&self, out: &mut Vec<[f64; 3]>) {
        let g = &self.cfg.grid;
        let s = g.strides();
        out.clear();
        let [u, v, w] = &self.u;
        for k in 1..=g.nz {
            for j in 1..=g.ny {
                for i in 1..=g.nx {
                    let q = g.idx(i, j, k);
                    out.push([
                        0.5 * (u[q] + u[q - 1]),
                        0.5 * (v[q] + v[q - s[1]]),
                        0.5 * (w[q] + w[q - s[2]]),
                    ]);
                }
            }
        }
    }

    /// Pressure of interior cells (x fastest), Pa.
    pub fn cell_pressure_into(&self, out: &mut Vec<f64>) {
        let g = &self.cfg.grid;
        out.clear();
        for k in 1..=g.nz {
            for j in 1..=g.ny {
                for i in 1..=g.nx {
                    out.push(self.cfg.density * self.p[g.idx(i, j, k)]);
                }
            }
        }
    }

    /// Mean kinetic energy per unit mass and volume, ½⟨|u|²⟩, from the face values, m²/s².
    pub fn kinetic_energy(&self) -> f64 {
        let g = &self.cfg.grid;
        let mut e = 0.0;
        for c in 0..3 {
            let (lo, hi) = self.ranges[c];
            let u = &self.u[c];
            e += (lo[2]..=hi[2])
                .into_par_iter()
                .map(|k| {
                    let hz = if c == 2 { g.dzc[k] } else { g.dz[k] };
                    let mut acc = 0.0;
                    for j in lo[1]..=hi[1] {
                        for i in lo[0]..=hi[0] {
                            acc += u[g.idx(i, j, k)].powi(2);
                        }
                    }
                    acc * hz
                })
                .sum::<f64>();
        }
        let l = g.length();
        0.5 * e * g.dx * g.dy / (l[0] * l[1] * l[2])
    }

    /// Enstrophy ½⟨|ω|²⟩ from the edge vorticity (all edges counted once on periodic boxes), 1/s².
    pub fn enstrophy(&mut self) -> f64 {
        self.apply_ghosts();
        let g = &self.cfg.grid;
        let s = g.strides();
        let [u, v, w] = &self.u;
        let l = g.length();
        let total = (1..=g.nz)
            .into_par_iter()
            .map(|k| {
                let mut acc = 0.0;
                let hz = g.dzc[k];
                for j in 1..=g.ny {
                    for i in 1..=g.nx {
                        let q = k * s[2] + j * s[1] + i;
                        let oz = (v[q + 1] - v[q]) / g.dx - (u[q + s[1]] - u[q]) / g.dy;
                        let ox = (w[q + s[1]] - w[q]) / g.dy - (v[q + s[2]] - v[q]) / hz;
                        let oy = (u[q + s[2]] - u[q]) / hz - (w[q + 1] - w[q]) / g.dx;
                        acc += oz * oz * g.dz[k] + (ox * ox + oy * oy) * hz;
                    }
                }
                acc
            })
            .sum::<f64>();
        0.5 * total * g.dx * g.dy / (l[0] * l[1] * l[2])
    }
}

/// Fill the ghost layer of a cell-centred scalar: periodic, Neumann (copy) or Dirichlet (odd mirror).
pub(crate) fn fill_scalar_ghosts(g: &Grid, bcs: &[[PressureBc; 2]; 3], p: &mut [f64]) {
    let n = [g.nx, g.ny, g.nz];
    let s = g.strides();
    for d in 0..3 {
        let (d1, d2) = ((d + 1) % 3, (d + 2) % 3);
        for a in 0..n[d1] + 2 {
            for b in 0..n[d2] + 2 {
                let base = a * s[d1] + b * s[d2];
                for side in 0..2 {
                    let (ghost, inner, wrap) = if side == 0 {
                        (0, 1, n[d])
                    } else {
                        (n[d] + 1, n[d], 1)
                    };
                    let v = match bcs[d][side] {
                        PressureBc::Periodic => p[base + wrap * s[d]],
                        PressureBc::Neumann => p[base + inner * s[d]],
                        PressureBc::Dirichlet => -p[base + inner * s[d]],
                    };
                    p[base + ghost * s[d]] = v;
                }
            }
        }
    }
}

/// Inverse metric factors of the control volume of component C at level k.
struct Metrics {
    /// 1 / control-volume size per direction.
    inv_h: [f64; 3],
    /// 1 / distance to the next point up, per direction.
    inv_up: [f64; 3],
    /// 1 / distance to the next point down, per direction.
    inv_dn: [f64; 3],
}

#[inline]
fn metrics<const C: usize>(g: &Grid, k: usize) -> Metrics {
    let (ix, iy) = (1.0 / g.dx, 1.0 / g.dy);
    let (h, up, dn) = if C == 2 {
        (g.dzc[k], g.dz[k + 1], g.dz[k])
    } else {
        (g.dz[k], g.dzc[k], g.dzc[k - 1])
    };
    Metrics {
        inv_h: [ix, iy, 1.0 / h],
        inv_up: [ix, iy, 1.0 / up],
        inv_dn: [ix, iy, 1.0 / dn],
    }
}

/// `len` values of `a` from `start`: row slices, so that the bounds checks vanish.
#[inline(always)]
fn row_slice(a: &[f64], start: usize, len: usize) -> &[f64] {
    &a[start..start + len]
}

/// The velocity rows a face-C momentum stencil reads along one grid row from padded index
/// `base`: u_C at the face and its ±d neighbours, and the advecting u_d at the four edge
/// corners (d ≠ C), interpolated there by the kernels.
struct VelocityRows<'a> {
    c0: &'a [f64],
    up: [&'a [f64]; 3],
    dn: [&'a [f64]; 3],
    a0: [&'a [f64]; 3],
    ac: [&'a [f64]; 3],
    am: [&'a [f64]; 3],
    amc: [&'a [f64]; 3],
}

impl<'a> VelocityRows<'a> {
    #[inline(always)]
    fn new<const C: usize>(vel: &[&'a [f64]; 3], base: usize, len: usize, s: [usize; 3]) -> Self {
        let row = |a: &'a [f64], plus: usize, minus: usize| row_slice(a, base + plus - minus, len);
        let (uc, sc) = (vel[C], s[C]);
        VelocityRows {
            c0: row(uc, 0, 0),
            up: std::array::from_fn(|d| row(uc, s[d], 0)),
            dn: std::array::from_fn(|d| row(uc, 0, s[d])),
            a0: std::array::from_fn(|d| row(vel[d], 0, 0)),
            ac: std::array::from_fn(|d| row(vel[d], sc, 0)),
            am: std::array::from_fn(|d| row(vel[d], 0, s[d])),
            amc: std::array::from_fn(|d| row(vel[d], sc, s[d])),
        }
    }
}

/// [`laplace_rhs`] along one grid row `lo..=hi` starting at padded index `base`:
/// the same arithmetic on row slices, so that the bounds checks vanish and the loop vectorises.
#[inline(always)]
fn laplace_row<const C: usize>(
    vel: &[&[f64]; 3],
    base: usize,
    lo: usize,
    hi: usize,
    s: [usize; 3],
    m: &Metrics,
    nu: f64,
    out: &mut [f64],
) {
    let len = hi + 1;
    let VelocityRows {
        c0,
        up,
        dn,
        a0,
        ac,
        am,
        amc,
    } = VelocityRows::new::<C>(vel, base, len, s);
    let out = &mut out[..len];
    for i in lo..len {
        let c = c0[i];
        let mut conv = 0.0;
        let mut diff = 0.0;
        for d in 0..3 {
            let (u, w) = (up[d][i], dn[d][i]);
            let flux = if d == C {
                let a = c + u;
                let b = w + c;
                0.25 * (a * a - b * b)
            } else {
                0.25 * ((a0[d][i] + ac[d][i]) * (c + u) - (am[d][i] + amc[d][i]) * (w + c))
            };
            conv += flux * m.inv_h[d];
            diff += ((u - c) * m.inv_up[d] - (c - w) * m.inv_dn[d]) * m.inv_h[d];
        }
        out[i] = nu * diff - conv;
    }
}

/// −∇·(u u_C) + ν∇²u_C at one face: divergence form with midpoint interpolation
/// (energy-conserving for a divergence-free field on a uniform grid).
#[cfg(test)]
#[inline(always)]
fn laplace_rhs<const C: usize>(
    vel: &[&[f64]; 3],
    q: usize,
    s: [usize; 3],
    m: &Metrics,
    nu: f64,
) -> f64 {
    let uc = vel[C];
    let sc = s[C];
    let c0 = uc[q];
    let mut conv = 0.0;
    let mut diff = 0.0;
    for d in 0..3 {
        let sd = s[d];
        let (up, dn) = (uc[q + sd], uc[q - sd]);
        let flux = if d == C {
            let a = c0 + up;
            let b = dn + c0;
            0.25 * (a * a - b * b)
        } else {
            let ud = vel[d];
            0.25 * ((ud[q] + ud[q + sc]) * (c0 + up) - (ud[q - sd] + ud[q - sd + sc]) * (dn + c0))
        };
        conv += flux * m.inv_h[d];
        diff += ((up - c0) * m.inv_up[d] - (c0 - dn) * m.inv_dn[d]) * m.inv_h[d];
    }
    nu * diff - conv
}

/// [`stress_rhs`] along one grid row, on row slices (see [`laplace_row`]).
#[inline(always)]
fn stress_row<const C: usize>(
    vel: &[&[f64]; 3],
    nut: &[f64],
    base: usize,
    lo: usize,
    hi: usize,
    s: [usize; 3],
    m: &Metrics,
    nu: f64,
    out: &mut [f64],
) {
    let len = hi + 1;
    let VelocityRows {
        c0,
        up,
        dn,
        a0,
        ac,
        am,
        amc,
    } = VelocityRows::new::<C>(vel, base, len, s);
    let sc = s[C];
    let nut_row = |plus: usize, minus: usize| row_slice(nut, base + plus - minus, len);
    let n0 = nut_row(0, 0);
    let nc = nut_row(sc, 0);
    let nd: [&[f64]; 3] = std::array::from_fn(|d| nut_row(s[d], 0));
    let ncd: [&[f64]; 3] = std::array::from_fn(|d| nut_row(sc + s[d], 0));
    let nmd: [&[f64]; 3] = std::array::from_fn(|d| nut_row(0, s[d]));
    let nmdc: [&[f64]; 3] = std::array::from_fn(|d| nut_row(sc, s[d]));
    let out = &mut out[..len];
    for i in lo..len {
        let c = c0[i];
        let mut conv = 0.0;
        let mut diff = 0.0;
        for d in 0..3 {
            let (u, w) = (up[d][i], dn[d][i]);
            let (flux, tp, tm) = if d == C {
                let a = c + u;
                let b = w + c;
                (
                    0.25 * (a * a - b * b),
                    2.0 * (nu + nc[i]) * (u - c) * m.inv_up[d],
                    2.0 * (nu + n0[i]) * (c - w) * m.inv_dn[d],
                )
            } else {
                let nup = nu + 0.25 * (n0[i] + nc[i] + nd[d][i] + ncd[d][i]);
                let num = nu + 0.25 * (nmd[d][i] + nmdc[d][i] + n0[i] + nc[i]);
                (
                    0.25 * ((a0[d][i] + ac[d][i]) * (c + u) - (am[d][i] + amc[d][i]) * (w + c)),
                    nup * ((u - c) * m.inv_up[d] + (ac[d][i] - a0[d][i]) * m.inv_h[C]),
                    num * ((c - w) * m.inv_dn[d] + (amc[d][i] - am[d][i]) * m.inv_h[C]),
                )
            };
            conv += flux * m.inv_h[d];
            diff += (tp - tm) * m.inv_h[d];
        }
        out[i] = diff - conv;
    }
}

/// As [`laplace_rhs`] with the full stress ∂_d[ν_eff(∂_d u_C + ∂_C u_d)], ν_eff = ν + ν_t.
#[cfg(test)]
#[inline(always)]
fn stress_rhs<const C: usize>(
    vel: &[&[f64]; 3],
    nut: &[f64],
    q: usize,
    s: [usize; 3],
    m: &Metrics,
    nu: f64,
) -> f64 {
    let uc = vel[C];
    let sc = s[C];
    let c0 = uc[q];
    let mut conv = 0.0;
    let mut diff = 0.0;
    for d in 0..3 {
        let sd = s[d];
        let (up, dn) = (uc[q + sd], uc[q - sd]);
        let (flux, tp, tm) = if d == C {
            let a = c0 + up;
            let b = dn + c0;
            (
                0.25 * (a * a - b * b),
                2.0 * (nu + nut[q + sc]) * (up - c0) * m.inv_up[d],
                2.0 * (nu + nut[q]) * (c0 - dn) * m.inv_dn[d],
            )
        } else {
            let ud = vel[d];
            let nup = nu + 0.25 * (nut[q] + nut[q + sc] + nut[q + sd] + nut[q + sc + sd]);
            let num = nu + 0.25 * (nut[q - sd] + nut[q - sd + sc] + nut[q] + nut[q + sc]);
            (
                0.25 * ((ud[q] + ud[q + sc]) * (c0 + up)
                    - (ud[q - sd] + ud[q - sd + sc]) * (dn + c0)),
                nup * ((up - c0) * m.inv_up[d] + (ud[q + sc] - ud[q]) * m.inv_h[C]),
                num * ((c0 - dn) * m.inv_dn[d] + (ud[q - sd + sc] - ud[q - sd]) * m.inv_h[C]),
            )
        };
        conv += flux * m.inv_h[d];
        diff += (tp - tm) * m.inv_h[d];
    }
    diff - conv
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The row kernels do the same arithmetic as the pointwise reference kernels.
    #[test]
    fn row_kernels_match_the_pointwise_stencils() {
        let z = Grid::geometric_z(0.0, 1.0, 6, 1.3).unwrap();
        let g = Grid::stretched(5, 4, [0.0; 3], [1.0, 0.8], z).unwrap();
        let s = g.strides();
        let len = g.padded_len();
        let f = |a: f64| (0..len).map(|q| (q as f64 * a).sin()).collect::<Vec<f64>>();
        let (u, v, w, nut) = (
            f(0.31),
            f(0.57),
            f(0.83),
            f(0.19).iter().map(|x| x.abs()).collect::<Vec<_>>(),
        );
        let vel = [&u[..], &v[..], &w[..]];
        let (j, k) = (2, 3);
        let base = k * s[2] + j * s[1];
        macro_rules! check {
            ($c:expr) => {{
                let m = metrics::<{ $c }>(&g, k);
                let mut a = vec![0.0; g.nx + 1];
                let mut b = vec![0.0; g.nx + 1];
                laplace_row::<{ $c }>(&vel, base, 1, g.nx, s, &m, 0.3, &mut a);
                stress_row::<{ $c }>(&vel, &nut, base, 1, g.nx, s, &m, 0.3, &mut b);
                for i in 1..=g.nx {
                    assert_eq!(a[i], laplace_rhs::<{ $c }>(&vel, base + i, s, &m, 0.3));
                    assert_eq!(b[i], stress_rhs::<{ $c }>(&vel, &nut, base + i, s, &m, 0.3));
                }
            }};
        }
        check!(0);
        check!(1);
        check!(2);
    }
}
