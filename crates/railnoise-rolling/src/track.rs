//! Analytic track receptances: Euler–Bernoulli and Timoshenko rails on continuous one- or
//! two-layer supports, the Timoshenko rail on discrete periodic supports (Green's-function
//! superposition), and the track decay rate.

use railnoise_core::{c64, CoreError, Receptance};
use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, Result, RollingError};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
/// 20 lg(e): dB per neper of amplitude.
pub const DB_PER_NEPER: f64 = 8.685_889_638_065_035;

/// The rail as a beam (vertical bending).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RailBeam {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Density ρ, kg/m³ (rotatory inertia ρI).
    pub density: f64,
    /// Cross-section area A, m².
    pub area: f64,
    /// Second moment of area I, m⁴.
    pub second_moment: f64,
    /// Timoshenko shear coefficient κ.
    pub shear_coefficient: f64,
    /// Loss factor η of the rail (E(1+iη), G(1+iη)).
    pub loss_factor: f64,
    /// Mass per unit length m, kg/m (translational inertia).
    pub mass_per_length: f64,
}

impl RailBeam {
    /// Check every field.
    pub fn validate(&self) -> Result<()> {
        positive("rail.youngs_modulus", self.youngs_modulus)?;
        positive("rail.shear_modulus", self.shear_modulus)?;
        positive("rail.density", self.density)?;
        positive("rail.area", self.area)?;
        positive("rail.second_moment", self.second_moment)?;
        positive("rail.shear_coefficient", self.shear_coefficient)?;
        non_negative("rail.loss_factor", self.loss_factor)?;
        positive("rail.mass_per_length", self.mass_per_length)?;
        Ok(())
    }
    fn ei(&self) -> c64 {
        c64::new(1.0, self.loss_factor) * (self.youngs_modulus * self.second_moment)
    }
    fn kga(&self) -> c64 {
        c64::new(1.0, self.loss_factor) * (self.shear_coefficient * self.shear_modulus * self.area)
    }
}

/// A resilient layer: k(ω) = k(1 + iη) + iωc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Elastic {
    /// Stiffness (N/m² per metre of rail for continuous models; N/m per support for discrete).
    pub stiffness: f64,
    /// Viscous damping (N·s/m² or N·s/m).
    pub damping: f64,
    /// Hysteretic loss factor.
    pub loss_factor: f64,
}

impl Elastic {
    /// Dynamic stiffness at angular frequency ω.
    pub fn dynamic(&self, omega: f64) -> c64 {
        c64::new(
            self.stiffness,
            self.stiffness * self.loss_factor + omega * self.damping,
        )
    }
    fn validate(&self, name: &str) -> Result<()> {
        positive(&format!("{name}.stiffness"), self.stiffness)?;
        non_negative(&format!("{name}.damping"), self.damping)?;
        non_negative(&format!("{name}.loss_factor"), self.loss_factor)?;
        Ok(())
    }
}

/// One- or two-layer support: rail pad, and optionally a support mass (sleeper, slab) on a
/// foundation layer. Per metre (continuous) or per support (discrete).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Support {
    /// The rail pad (fastener) layer.
    pub pad: Elastic,
    /// Support mass (kg/m or kg) and foundation layer; `None` for one layer.
    pub lower: Option<(f64, Elastic)>,
}

impl Support {
    /// Dynamic stiffness seen by the rail: k_p for one layer,
    /// k_p (k_f − m ω²)/(k_p + k_f − m ω²) for two.
    pub fn dynamic(&self, omega: f64) -> c64 {
        let kp = self.pad.dynamic(omega);
        match self.lower {
            None => kp,
            Some((m, f)) => {
                let kf = f.dynamic(omega) - m * omega * omega;
                kp * kf / (kp + kf)
            }
        }
    }
    /// Support-mass displacement over rail displacement k_p/(k_p + k_f − m ω²) (0 for one layer).
    pub fn transmissibility(&self, omega: f64) -> c64 {
        match self.lower {
            None => c64::new(0.0, 0.0),
            Some((m, f)) => {
                let kp = self.pad.dynamic(omega);
                kp / (kp + f.dynamic(omega) - m * omega * omega)
            }
        }
    }
    /// Check every field.
    pub fn validate(&self) -> Result<()> {
        self.pad.validate("pad")?;
        if let Some((m, f)) = self.lower {
            positive("support.mass", m)?;
            f.validate("foundation")?;
        }
        Ok(())
    }
}

/// Beam theory of a continuous track.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum BeamTheory {
    /// Euler–Bernoulli: EI w'''' − mω² w + s w = F δ(x).
    EulerBernoulli,
    /// Timoshenko: shear deformation and rotatory inertia.
    Timoshenko,
}

/// Free waves of a beam for x > 0: w(x) = Σ_j A_j e^{λ_j x} per unit force at x = 0
/// (symmetric about x = 0, so w(−x) = w(x)). Re λ_j < 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waves {
    /// Exponents λ_j, 1/m.
    pub lambda: [c64; 2],
    /// Amplitudes A_j, m/N.
    pub amplitude: [c64; 2],
}

impl Waves {
    /// w(x)/F, m/N.
    pub fn at(&self, x: f64) -> c64 {
        let x = x.abs();
        self.amplitude[0] * (self.lambda[0] * x).exp()
            + self.amplitude[1] * (self.lambda[1] * x).exp()
    }
    /// ∫_{−∞}^{∞} |w(x)/F|² dx, m³/N², in closed form.
    pub fn square_integral(&self) -> f64 {
        let mut s = c64::new(0.0, 0.0);
        for j in 0..2 {
            for l in 0..2 {
                s += self.amplitude[j]
                    * self.amplitude[l].conj()
                    * (-1.0 / (self.lambda[j] + self.lambda[l].conj()));
            }
        }
        2.0 * s.re
    }
    /// Decay rate of the least attenuated wave, 20 lg(e)·min_j(−Re λ_j), dB/m.
    pub fn decay_rate(&self) -> f64 {
        DB_PER_NEPER
            * self
                .lambda
                .iter()
                .map(|l| -l.re)
                .fold(f64::INFINITY, f64::min)
    }
}

/// Root of z with non-positive real part (a wave decaying away from the load), choosing
/// the outgoing (Im < 0 under e^{+iωt}) branch when the real part vanishes.
fn decaying_root(mu: c64) -> c64 {
    let s = mu.sqrt();
    let mut l = -s;
    if l.re.abs() <= 1e-14 * l.norm() && l.im > 0.0 {
        l = -l;
    }
    l
}

/// Waves of a beam on a support of dynamic stiffness `s` per metre (s = 0: free rail).
pub fn beam_waves(rail: &RailBeam, theory: BeamTheory, omega: f64, s: c64) -> Waves {
    let ei = rail.ei();
    let m = rail.mass_per_length;
    match theory {
        BeamTheory::EulerBernoulli => {
            // k⁴ = (mω² − s)/EI; take the root in the fourth quadrant (Re > 0, Im < 0).
            let k4 = (m * omega * omega - s) / ei;
            let mut k = k4.powf(0.25);
            for _ in 0..4 {
                if k.re > 0.0 && k.im <= 0.0 {
                    break;
                }
                k *= c64::new(0.0, -1.0);
            }
            let k3 = k * k * k;
            let i = c64::new(0.0, 1.0);
            Waves {
                lambda: [-i * k, -k],
                amplitude: [-i / (4.0 * ei * k3), -1.0 / (4.0 * ei * k3)],
            }
        }
        BeamTheory::Timoshenko => {
            let kga = rail.kga();
            let rho_i = rail.density * rail.second_moment;
            let q = m * omega * omega - s;
            // λ⁴ + bλ² + c = 0 with μ = λ².
            let b = rho_i * omega * omega / ei + q / kga;
            let c = -q * (kga - rho_i * omega * omega) / (kga * ei);
            let disc = (b * b - 4.0 * c).sqrt();
            let mu = [0.5 * (-b + disc), 0.5 * (-b - disc)];
            let lambda = [decaying_root(mu[0]), decaying_root(mu[1])];
            // ψ = r w, shear Q = κGA(w' − ψ) = qₛ w per wave.
            let r: Vec<c64> = lambda
                .iter()
                .map(|&l| kga * l / (kga - ei * l * l - rho_i * omega * omega))
                .collect();
            let qs: Vec<c64> = lambda
                .iter()
                .zip(&r)
                .map(|(&l, &rj)| kga * (l - rj))
                .collect();
            // ψ(0) = 0 and Q(0+) = −F/2.
            let det = r[0] * qs[1] - r[1] * qs[0];
            Waves {
                lambda,
                amplitude: [r[1] / (2.0 * det), -r[0] / (2.0 * det)],
            }
        }
    }
}

/// A model's error as the [`Receptance`] trait's: a bad frequency keeps its own range (not
/// the whole message pasted into another one).
fn receptance_error(e: RollingError, f: f64) -> CoreError {
    match e {
        RollingError::BadFrequency { model, allowed, .. } => CoreError::OutOfRange {
            field: format!("frequency for {model}"),
            value: f,
            allowed,
        },
        RollingError::Core(c) => c,
        other => CoreError::OutOfRange {
            field: "frequency".into(),
            value: f,
            allowed: format!("a frequency the model can evaluate ({other})"),
        },
    }
}

fn check_frequency(model: &str, f: f64) -> std::result::Result<f64, RollingError> {
    if !(f.is_finite() && f > 0.0 && f <= 1e5) {
        return Err(RollingError::BadFrequency {
            model: model.into(),
            frequency_hz: f,
            allowed: "(0, 100000] Hz".into(),
        });
    }
    Ok(f)
}

/// A rail on a continuous (one- or two-layer) support; support values per metre of rail.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContinuousTrack {
    /// The rail.
    pub rail: RailBeam,
    /// The support per metre (pad N/m², support mass kg/m, foundation N/m²).
    pub support: Support,
    /// Euler–Bernoulli or Timoshenko.
    pub theory: BeamTheory,
}

impl ContinuousTrack {
    /// A validated track.
    pub fn new(rail: RailBeam, support: Support, theory: BeamTheory) -> Result<Self> {
        rail.validate()?;
        support.validate()?;
        Ok(ContinuousTrack {
            rail,
            support,
            theory,
        })
    }
    /// The free waves per unit force at `f` Hz.
    pub fn waves(&self, f: f64) -> Result<Waves> {
        let f = check_frequency("continuous track", f)?;
        let omega = TWO_PI * f;
        Ok(beam_waves(
            &self.rail,
            self.theory,
            omega,
            self.support.dynamic(omega),
        ))
    }
    /// Decay rate from the wavenumber of the least attenuated wave, dB/m.
    pub fn decay_rate(&self, f: f64) -> Result<f64> {
        Ok(self.waves(f)?.decay_rate())
    }
}

impl Receptance for ContinuousTrack {
    fn receptance(&self, f: f64) -> std::result::Result<c64, CoreError> {
        self.waves(f)
            .map(|w| w.at(0.0))
            .map_err(|e| receptance_error(e, f))
    }
    fn name(&self) -> String {
        match self.theory {
            BeamTheory::EulerBernoulli => "euler-bernoulli-continuous".into(),
            BeamTheory::Timoshenko => "timoshenko-continuous".into(),
        }
    }
}

/// Where the load sits on a discretely supported rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadPosition {
    /// Directly above a support.
    AboveSupport,
    /// Mid-way between two supports.
    MidSpan,
}

/// A Timoshenko rail on N discrete supports at spacing d; support values per support.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscreteTrack {
    /// The rail.
    pub rail: RailBeam,
    /// One support (pad N/m, mass kg, foundation N/m).
    pub support: Support,
    /// Support spacing d, m.
    pub spacing: f64,
    /// Number of supports N (the rail extends free beyond them).
    pub supports: usize,
    /// Load position.
    pub load: LoadPosition,
}

/// The solved discretely supported track at one frequency: the free-rail Green's function
/// and the support forces for a unit load at x = 0.
#[derive(Debug, Clone)]
pub struct DiscreteSolution {
    free: Waves,
    positions: Vec<f64>,
    /// Support reaction force on the rail per unit load, −k_n w(x_n).
    reactions: Vec<c64>,
    /// Support-mass displacement over rail displacement at the supports.
    pub transmissibility: c64,
    /// Rail displacement at the supports per unit load.
    pub support_displacement: Vec<c64>,
}

impl DiscreteSolution {
    /// Rail displacement per unit load at x (m/N): G(x) + Σ_n R_n G(x − x_n).
    pub fn at(&self, x: f64) -> c64 {
        let mut w = self.free.at(x);
        for (xn, rn) in self.positions.iter().zip(&self.reactions) {
            w += *rn * self.free.at(x - xn);
        }
        w
    }
    /// Support positions, m.
    pub fn positions(&self) -> &[f64] {
        &self.positions
    }
}

impl DiscreteTrack {
    /// A validated track.
    pub fn new(
        rail: RailBeam,
        support: Support,
        spacing: f64,
        supports: usize,
        load: LoadPosition,
    ) -> Result<Self> {
        rail.validate()?;
        support.validate()?;
        positive("support.spacing", spacing)?;
        if !(2..=2000).contains(&supports) {
            return Err(RollingError::OutOfRange {
                field: "supports".into(),
                value: supports as f64,
                allowed: "[2, 2000]".into(),
            });
        }
        Ok(DiscreteTrack {
            rail,
            support,
            spacing,
            supports,
            load,
        })
    }

    /// Support positions relative to the load at x = 0.
    pub fn support_positions(&self) -> Vec<f64> {
        let half = (self.supports / 2) as f64;
        let x0 = match self.load {
            LoadPosition::AboveSupport => -half * self.spacing,
            LoadPosition::MidSpan => -(half - 0.5) * self.spacing,
        };
        (0..self.supports)
            .map(|n| x0 + n as f64 * self.spacing)
            .collect()
    }

    /// Solve for the support forces at `f` Hz: (I + G K) w_s = G_F, an N×N complex system.
    /// Cost O(N³) per frequency.
    pub fn solve(&self, f: f64) -> Result<DiscreteSolution> {
        let f = check_frequency("timoshenko-discrete", f)?;
        let omega = TWO_PI * f;
        let free = beam_waves(
            &self.rail,
            BeamTheory::Timoshenko,
            omega,
            c64::new(0.0, 0.0),
        );
        let xs = self.support_positions();
        let n = xs.len();
        let k = self.support.dynamic(omega);
        // G depends only on |x_i − x_n| = |i − n| d: tabulate once.
        let g: Vec<c64> = (0..n).map(|d| free.at(d as f64 * self.spacing)).collect();
        let mut a = vec![c64::new(0.0, 0.0); n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = g[i.abs_diff(j)] * k;
            }
            a[i * n + i] += 1.0;
        }
        let mut b: Vec<c64> = xs.iter().map(|&x| free.at(x)).collect();
        crate::linalg::solve_in_place(&mut a, &mut b, n).map_err(|p| {
            RollingError::SingularSupports {
                frequency_hz: f,
                support: p,
            }
        })?;
        let reactions = b.iter().map(|w| -k * w).collect();
        Ok(DiscreteSolution {
            free,
            positions: xs,
            reactions,
            transmissibility: self.support.transmissibility(omega),
            support_displacement: b,
        })
    }

    /// EN 15461 decay rate from the model's transfer receptances at the standard grid
    /// (see [`en15461_decay_rate`]).
    pub fn decay_rate_en15461(&self, f: f64) -> Result<f64> {
        let sol = self.solve(f)?;
        let points = en15461_positions(self.spacing);
        let a: Vec<c64> = points.iter().map(|&x| sol.at(x)).collect();
        Ok(en15461_decay_rate(&points, &a))
    }
}

impl Receptance for DiscreteTrack {
    fn receptance(&self, f: f64) -> std::result::Result<c64, CoreError> {
        self.solve(f)
            .map(|s| s.at(0.0))
            .map_err(|e| receptance_error(e, f))
    }
    fn name(&self) -> String {
        "timoshenko-discrete".into()
    }
}

/// The 29 response positions of the track-decay-rate grid, in metres from the excitation,
/// for support spacing `d`: 0 to 2 spans in quarter spans, to 4 in half spans, then
/// 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32, 40, 48, 56 and 66 spans.
///
/// The grid follows the pattern of EN 15461:2008+A1:2010 (dense near the load, sparse far
/// away, out to about 40 m); the standard's own table was not available when this was
/// written, so check it before claiming conformance (see the crate's limitations).
pub fn en15461_positions(d: f64) -> Vec<f64> {
    const SPANS: [f64; 29] = [
        0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0,
        10.0, 12.0, 14.0, 16.0, 20.0, 24.0, 28.0, 32.0, 40.0, 48.0, 56.0, 66.0,
    ];
    SPANS.iter().map(|s| s * d).collect()
}

/// The EN 15461 decay-rate estimator
/// DR = 10 lg(e) / Σ_{n=0}^{n_max} (|A(x_n)|²/|A(x_0)|²) Δx_n, dB/m,
/// with Δx_n the width of the interval around x_n (half the distance to each neighbour;
/// half the first and last interval at the ends). For a single wave e^{−βx} it returns
/// 20 lg(e)·β when the grid is long enough.
pub fn en15461_decay_rate(points: &[f64], transfer: &[c64]) -> f64 {
    let n = points.len();
    let a0 = transfer[0].norm_sqr();
    let mut sum = 0.0;
    for i in 0..n {
        let left = if i == 0 {
            0.0
        } else {
            0.5 * (points[i] - points[i - 1])
        };
        let right = if i + 1 == n {
            0.0
        } else {
            0.5 * (points[i + 1] - points[i])
        };
        sum += transfer[i].norm_sqr() / a0 * (left + right);
    }
    10.0 * std::f64::consts::E.log10() / sum
}

/// The pinned–pinned frequency: the first bending mode of a simply supported Timoshenko
/// span of length d (lower root of ρAρI ω⁴ − (κGA ρA + k²(ρIκGA + ρA EI)) ω² + κGA EI k⁴ = 0
/// with k = π/d; no damping), Hz.
pub fn pinned_pinned_frequency(rail: &RailBeam, d: f64) -> f64 {
    let k = std::f64::consts::PI / d;
    let ei = rail.youngs_modulus * rail.second_moment;
    let kga = rail.shear_coefficient * rail.shear_modulus * rail.area;
    let rho_a = rail.mass_per_length;
    let rho_i = rail.density * rail.second_moment;
    let a = rho_a * rho_i;
    let b = -(kga * rho_a + k * k * (rho_i * kga + rho_a * ei));
    let c = kga * ei * k.powi(4);
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / TWO_PI
}
