//! Closed-form fields of the verification cases (e^{+iωt}, outgoing e^{−ikr}).

use std::f64::consts::PI;

use railnoise_core::c64;

use crate::error::LighthillError;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// Pressure (Pa) at `x` of the Gaussian quadrupole T̂_ij = A_ij exp(−|y|²/σ²) (Pa) at
/// wavenumber k, the solution of ∇²p + k²p = −∂_i∂_jT̂_ij.
///
/// p = A_ij ∂_i∂_j (G ∗ g) with G = e^{−ikr}/(4πr). A radially symmetric g radiates, outside
/// its support, exactly ĝ(k) G(r) with ĝ(k) = ∫ g j₀(k|y|) dy = π^{3/2}σ³ e^{−k²σ²/4} (the
/// Gaussian tail beyond r is below e^{−r²/σ²}), so
/// p = ĝ(k) G [a_rr (−k² + 2ik/r + 2/r²) + (tr A − a_rr)(−ik/r − 1/r²)], a_rr = x̂·A·x̂;
/// in the far field −k² ĝ(k) a_rr e^{−ikr}/(4πr).
pub fn gaussian_quadrupole(a: [[f64; 3]; 3], sigma: f64, k: f64, x: [f64; 3]) -> c64 {
    let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    let e = [x[0] / r, x[1] / r, x[2] / r];
    let mut arr = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            arr += e[i] * a[i][j] * e[j];
        }
    }
    let tr = a[0][0] + a[1][1] + a[2][2];
    let ghat = PI.powf(1.5) * sigma.powi(3) * (-(k * sigma).powi(2) / 4.0).exp();
    let g = c64::from_polar(1.0 / (4.0 * PI * r), -k * r);
    let f2 = c64::new(-k * k + 2.0 / (r * r), 2.0 * k / r);
    let f1r = c64::new(-1.0 / (r * r), -k / r);
    g * ghat * (f2 * arr + f1r * (tr - arr))
}

/// The co-rotating vortex pair (Müller & Obermeier 1967): two vortices of circulation Γ
/// (m²/s, counter-clockwise) at ±r₀ e^{iΩt} rotate at Ω = Γ/(4πr₀²) and radiate, at
/// ω = 2Ω, k = ω/c, the rotating quadrupole
///
/// p̂(r, θ) = −i ρΓ⁴/(64π³ r₀⁴ c²) H₂⁽²⁾(kr) e^{−2iθ},
///
/// θ measured from the line of the vortices at t = 0 in their sense of rotation. (Matched
/// to the incompressible near field p = −ρ∂φ/∂t = ρΓΩr₀² cos 2(Ωt − θ)/(πr²) through
/// H₂⁽²⁾(x) ≈ 4i/(πx²); leading order in the Mach number.)
pub fn corotating_pair(
    density: f64,
    c: f64,
    gamma: f64,
    r0: f64,
    r: f64,
    theta: f64,
) -> Result<c64, LighthillError> {
    let omega = 2.0 * gamma / (4.0 * PI * r0 * r0);
    let k = omega / c;
    let b = density * gamma.powi(4) / (64.0 * PI.powi(3) * r0.powi(4) * c * c);
    let h = railnoise_helmholtz::exact::hankel2(2.0, c64::new(k * r, 0.0))?;
    Ok(-I * b * h * c64::from_polar(1.0, -2.0 * theta))
}

/// Velocity (m/s) at (y, z) of a Lamb–Oseen vortex of circulation Γ and core radius r_c
/// centred at (y_c, z_c): u_θ = Γ/(2πr)(1 − e^{−r²/r_c²}).
pub fn lamb_oseen(gamma: f64, core: f64, centre: [f64; 2], y: f64, z: f64) -> [f64; 2] {
    let (dy, dz) = (y - centre[0], z - centre[1]);
    let r2 = dy * dy + dz * dz;
    if r2 == 0.0 {
        return [0.0, 0.0];
    }
    let f = gamma / (2.0 * PI * r2) * (1.0 - (-r2 / (core * core)).exp());
    [-f * dz, f * dy]
}
