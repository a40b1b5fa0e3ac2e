//! Newmark-β time integration of `M ü + C u̇ + K u = f(t)`.
//!
//! With step `Δt`, the displacement and velocity updates
//! `u₁ = u₀ + Δt v₀ + Δt²[(½ − β) a₀ + β a₁]`, `v₁ = v₀ + Δt[(1 − γ) a₀ + γ a₁]`
//! and the equation of motion at `t₁` give one linear solve per step with the
//! effective stiffness `K̂ = K + γ/(βΔt) C + 1/(βΔt²) M`, factorised once.
//! The default is the average-acceleration (trapezoidal) rule `β = 1/4`,
//! `γ = 1/2` — the seed paper's "α = 0.25, β = 0.5" in ANSYS's naming — which
//! is unconditionally stable, second order and, undamped, conserves
//! `E = ½ vᵀMv + ½ uᵀKu` exactly.
//!
//! The energy history records kinetic and strain energy, the external work
//! `Σ Δuᵀ (f₀ + f₁)/2` and the damping dissipation `Σ Δuᵀ C (v₀ + v₁)/2`; for
//! the average-acceleration rule `E − E(0) − W_ext + W_damp` vanishes to
//! round-off, which the tests assert.

use railnoise_fem::SparseMatrix;

use crate::error::{check_len, check_positive};
use crate::linalg::{check_square, linear_combination, mul_add, quad_form, spd_factor, SpdFactor};
use crate::StructureError;

/// The Newmark parameters β and γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkScheme {
    /// β (weight of the new acceleration in the displacement update).
    pub beta: f64,
    /// γ (weight of the new acceleration in the velocity update).
    pub gamma: f64,
}

impl Default for NewmarkScheme {
    fn default() -> Self {
        Self::AVERAGE_ACCELERATION
    }
}

impl NewmarkScheme {
    /// Average (constant) acceleration, β = 1/4, γ = 1/2 (ANSYS: α = 0.25, δ/β = 0.5).
    pub const AVERAGE_ACCELERATION: NewmarkScheme = NewmarkScheme {
        beta: 0.25,
        gamma: 0.5,
    };
    /// Linear acceleration, β = 1/6, γ = 1/2 (conditionally stable, Ω = ωΔt < 2√3).
    pub const LINEAR_ACCELERATION: NewmarkScheme = NewmarkScheme {
        beta: 1.0 / 6.0,
        gamma: 0.5,
    };

    /// A general scheme; β in (0, 1], γ in [0, 1]. (β = 0, explicit central
    /// difference, needs a lumped mass and is not offered.)
    pub fn new(beta: f64, gamma: f64) -> Result<Self, StructureError> {
        if !beta.is_finite() || beta <= 0.0 || beta > 1.0 {
            return Err(StructureError::OutOfRange {
                field: "newmark.beta".into(),
                value: beta,
                allowed: "(0, 1]".into(),
            });
        }
        crate::error::check_range("newmark.gamma", gamma, 0.0, 1.0)?;
        Ok(Self { beta, gamma })
    }

    /// True when the scheme is stable for any step: γ ≥ ½ and β ≥ (γ + ½)²/4.
    pub fn is_unconditionally_stable(&self) -> bool {
        self.gamma >= 0.5 && self.beta >= 0.25 * (self.gamma + 0.5).powi(2) - 1e-15
    }
}

/// Displacement, velocity and acceleration at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct NewmarkState {
    /// Time, s.
    pub t: f64,
    /// Displacement, m.
    pub u: Vec<f64>,
    /// Velocity, m/s.
    pub v: Vec<f64>,
    /// Acceleration, m/s².
    pub a: Vec<f64>,
}

/// Energies after one step, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyRecord {
    /// Time, s.
    pub t: f64,
    /// ½ vᵀ M v.
    pub kinetic: f64,
    /// ½ uᵀ K u.
    pub strain: f64,
    /// Work done by the external force since t = 0.
    pub external_work: f64,
    /// Energy dissipated by C since t = 0.
    pub dissipated: f64,
    /// E − E(0) − W_ext + W_damp: zero for an exact energy balance.
    pub balance_residual: f64,
}

/// A Newmark integrator bound to `M`, `C`, `K` and a fixed step.
pub struct NewmarkSolver<'a> {
    m: &'a SparseMatrix<f64>,
    c: &'a SparseMatrix<f64>,
    k: &'a SparseMatrix<f64>,
    scheme: NewmarkScheme,
    dt: f64,
    factor: SpdFactor,
    state: NewmarkState,
    f_now: Vec<f64>,
    rhs: Vec<f64>,
    tmp: Vec<f64>,
    e0: f64,
    history: Vec<EnergyRecord>,
}

impl<'a> NewmarkSolver<'a> {
    /// Set up from the initial displacement `u0`, velocity `v0` and force
    /// `f0 = f(0)`. The initial acceleration is the consistent one,
    /// `M a₀ = f₀ − C v₀ − K u₀` (so `M` must be positive definite).
    pub fn new(
        m: &'a SparseMatrix<f64>,
        c: &'a SparseMatrix<f64>,
        k: &'a SparseMatrix<f64>,
        scheme: NewmarkScheme,
        dt: f64,
        u0: Vec<f64>,
        v0: Vec<f64>,
        f0: &[f64],
    ) -> Result<Self, StructureError> {
        let scheme = NewmarkScheme::new(scheme.beta, scheme.gamma)?;
        check_positive("newmark.dt", dt)?;
        let n = m.n();
        check_square("mass matrix", m, n)?;
        check_square("damping matrix", c, n)?;
        check_square("stiffness matrix", k, n)?;
        check_len("initial displacement", n, u0.len())?;
        check_len("initial velocity", n, v0.len())?;
        check_len("initial force", n, f0.len())?;
        for (what, x) in [("initial displacement", &u0), ("initial velocity", &v0)] {
            if let Some(i) = x.iter().position(|v| !v.is_finite()) {
                return Err(StructureError::OutOfRange {
                    field: format!("{what}[{i}]"),
                    value: x[i],
                    allowed: "finite".into(),
                });
            }
        }
        // consistent initial acceleration
        let mut a0 = f0.to_vec();
        mul_add(c, &v0, -1.0, &mut a0);
        mul_add(k, &u0, -1.0, &mut a0);
        spd_factor(m, "mass matrix (initial acceleration)")?.solve_in_place(&mut a0)?;
        let (b, g) = (scheme.beta, scheme.gamma);
        let k_eff = linear_combination(&[(1.0, k), (g / (b * dt), c), (1.0 / (b * dt * dt), m)])?;
        let factor = spd_factor(&k_eff, "Newmark effective stiffness")?;
        let e0 = 0.5 * quad_form(m, &v0, &v0) + 0.5 * quad_form(k, &u0, &u0);
        let state = NewmarkState {
            t: 0.0,
            u: u0,
            v: v0,
            a: a0,
        };
        let mut s = Self {
            m,
            c,
            k,
            scheme,
            dt,
            factor,
            state,
            f_now: f0.to_vec(),
            rhs: vec![0.0; n],
            tmp: vec![0.0; n],
            e0,
            history: Vec::new(),
        };
        s.history.push(s.record(0.0, 0.0));
        Ok(s)
    }

    fn record(&self, external_work: f64, dissipated: f64) -> EnergyRecord {
        let kinetic = 0.5 * quad_form(self.m, &self.state.v, &self.state.v);
        let strain = 0.5 * quad_form(self.k, &self.state.u, &self.state.u);
        EnergyRecord {
            t: self.state.t,
            kinetic,
            strain,
            external_work,
            dissipated,
            balance_residual: kinetic + strain - self.e0 - external_work + dissipated,
        }
    }

    /// Advance one step to `t + Δt` under the force `f_next = f(t + Δt)`.
    pub fn step(&mut self, f_next: &[f64]) -> Result<(), StructureError> {
        let n = self.state.u.len();
        check_len("force", n, f_next.len())?;
        let (b, g, dt) = (self.scheme.beta, self.scheme.gamma, self.dt);
        let NewmarkState { u, v, a, .. } = &self.state;
        // rhs = f1 + M[u/(βΔt²) + v/(βΔt) + (1/(2β) − 1)a] + C[γ/(βΔt)u + (γ/β − 1)v + Δt(γ/(2β) − 1)a]
        self.rhs.copy_from_slice(f_next);
        for i in 0..n {
            self.tmp[i] = u[i] / (b * dt * dt) + v[i] / (b * dt) + (0.5 / b - 1.0) * a[i];
        }
        mul_add(self.m, &self.tmp, 1.0, &mut self.rhs);
        for i in 0..n {
            self.tmp[i] =
                g / (b * dt) * u[i] + (g / b - 1.0) * v[i] + dt * (0.5 * g / b - 1.0) * a[i];
        }
        mul_add(self.c, &self.tmp, 1.0, &mut self.rhs);
        self.factor.solve_in_place(&mut self.rhs)?;
        // rhs now holds u1; tmp gets the mean velocity for the energy balance
        let last = *self.history.last().expect("history starts with t = 0");
        let mut w_ext = 0.0;
        let s = &mut self.state;
        for i in 0..n {
            let u1 = self.rhs[i];
            let a1 = (u1 - s.u[i]) / (b * dt * dt) - s.v[i] / (b * dt) - (0.5 / b - 1.0) * s.a[i];
            let v1 = s.v[i] + dt * ((1.0 - g) * s.a[i] + g * a1);
            let du = u1 - s.u[i];
            w_ext += du * 0.5 * (self.f_now[i] + f_next[i]);
            self.tmp[i] = 0.5 * (s.v[i] + v1);
            s.u[i] = u1;
            s.v[i] = v1;
            s.a[i] = a1;
            // keep du for the dissipation term
            self.rhs[i] = du;
        }
        let w_damp = quad_form(self.c, &self.rhs, &self.tmp);
        s.t += dt;
        self.f_now.copy_from_slice(f_next);
        let rec = self.record(last.external_work + w_ext, last.dissipated + w_damp);
        self.history.push(rec);
        Ok(())
    }

    /// Run `steps` steps with the force `f(t, out)` written into `out`.
    pub fn run(
        &mut self,
        steps: usize,
        mut force: impl FnMut(f64, &mut [f64]),
        mut observe: impl FnMut(&NewmarkState),
    ) -> Result<(), StructureError> {
        let mut f = vec![0.0; self.state.u.len()];
        for _ in 0..steps {
            force(self.state.t + self.dt, &mut f);
            self.step(&f)?;
            observe(&self.state);
        }
        Ok(())
    }

    /// The current state.
    pub fn state(&self) -> &NewmarkState {
        &self.state
    }

    /// Energy after every step so far, starting with t = 0.
    pub fn energy_history(&self) -> &[EnergyRecord] {
        &self.history
    }

    /// The time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

/// Summary of a Newmark run on the closed-form SDOF case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdofVerification {
    /// max_n |x_n − x(t_n)| / max_t |x(t)|.
    pub max_rel_error: f64,
    /// max_n |E_n − E₀ − W_ext + W_damp| / E₀.
    pub max_energy_residual: f64,
    /// Steps taken.
    pub steps: usize,
}

/// Integrate `sdof` for `duration` seconds with step `dt` and compare with its closed form.
pub fn verify_sdof(
    sdof: &crate::Sdof,
    scheme: NewmarkScheme,
    dt: f64,
    duration: f64,
) -> Result<SdofVerification, StructureError> {
    check_positive("duration", duration)?;
    check_positive("dt", dt)?;
    let steps = (duration / dt).round() as usize;
    if steps == 0 || steps > 50_000_000 {
        return Err(StructureError::OutOfRange {
            field: "dt".into(),
            value: dt,
            allowed: format!("[{:e}, {duration}] for a {duration} s run", duration / 5e7),
        });
    }
    let one = |v: f64| crate::linalg::from_triplets(1, &[(0, 0, v)]);
    let (m, c, k) = (one(sdof.mass)?, one(sdof.damping)?, one(sdof.stiffness)?);
    let mut solver = NewmarkSolver::new(
        &m,
        &c,
        &k,
        scheme,
        dt,
        vec![sdof.x0],
        vec![sdof.v0],
        &[sdof.force(0.0)],
    )?;
    let mut max_err: f64 = 0.0;
    let mut max_x: f64 = sdof.x0.abs();
    solver.run(
        steps,
        |t, f| f[0] = sdof.force(t),
        |s| {
            let (x, _) = sdof.exact(s.t);
            max_err = max_err.max((s.u[0] - x).abs());
            max_x = max_x.max(x.abs());
        },
    )?;
    let e_scale = solver
        .energy_history()
        .iter()
        .map(|e| e.kinetic + e.strain)
        .fold(0.0, f64::max);
    let max_energy_residual = solver
        .energy_history()
        .iter()
        .map(|e| e.balance_residual.abs())
        .fold(0.0, f64::max)
        / e_scale.max(f64::MIN_POSITIVE);
    Ok(SdofVerification {
        max_rel_error: max_err / max_x,
        max_energy_residual,
        steps,
    })
}

/// The standard SDOF case of `railnoise verify newmark-sdof`: m = 1 kg,
/// f₀ = 1 Hz, x₀ = 1 mm, v₀ = 0, and a force 0.5·k·1 mm·cos(2π·0.7 Hz·t), so
/// the response mixes the free (transient) and forced parts; 10 s long.
pub fn standard_sdof(damping_ratio: f64) -> Result<crate::Sdof, StructureError> {
    let mut s = crate::Sdof::new(1.0, (2.0 * std::f64::consts::PI).powi(2), damping_ratio)?;
    s.x0 = 1e-3;
    s.force_amplitude = 0.5 * s.stiffness * 1e-3;
    s.force_omega = 2.0 * std::f64::consts::PI * 0.7;
    Ok(s)
}
