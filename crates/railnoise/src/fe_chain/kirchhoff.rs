//! The Kirchhoff–Helmholtz integral (the seed's eq. 7) beside the infinite elements: the
//! field at a receiver outside the FE domain from p and ∂p/∂n on the arc,
//!
//! p(x) = ∫_arc [p(y) ∂G(x, y)/∂n_y − G(x, y) ∂p(y)/∂n_y] dS(y),
//!
//! n pointing away from the sources (out of the arc). The chain's air is not free space: it
//! has rigid ends at x = ±L/2, a rigid ground z = z_g and the symmetry plane y = 0 (the
//! half model), and the exterior region beyond the arc keeps all three. With the Green
//! function G of that region they drop out of the integral (∂p/∂n = ∂G/∂n = 0 on them) and
//! only the arc remains. G is the rigid-ended duct's modal sum (e^{+iωt}, outgoing
//! e^{−ikr}, (∇² + k²)G = −δ):
//!
//! G(x, y) = Σ_m ψ_m(x₁) ψ_m(y₁)/N_m · Σ_images −(i/4) H₀⁽²⁾(k_m ρ),
//! ψ_m(x) = cos(mπ(x + L/2)/L), N_0 = L, N_m = L/2,
//! k_m = √(k² − (mπ/L)²) with Im k_m ≤ 0 (evanescent modes: H₀⁽²⁾(−is ρ) = (2i/π) K₀(sρ)),
//!
//! ρ the (y, z) distance from x to the four images of y in y = 0 and z = z_g. The sum stops
//! where the slowest evanescent mode has decayed by e^{−23} ≈ 1e-10 over the smallest
//! receiver distance beyond the arc.
//!
//! Where the two disagree: the Astley–Leis elements on the arc expand every mode in the
//! *free* wavenumber k (e^{−iks}/√s times a polynomial in 1/s), while mode m travels
//! radially with k_m < k. The modal G carries each mode at its own k_m, so at the lateral
//! receivers far beyond the arc the infinite elements drift from the integral; near the arc
//! both are the FE field's. [`DuctGreen`] is verified on an exact duct mode in
//! `tests/fe_chain.rs`.

use railnoise_core::c64;
use railnoise_helmholtz::exact::hankel2;
use railnoise_helmholtz::field::surface_samples;
use railnoise_helmholtz::model::{AcousticModel, Solution};
use railnoise_helmholtz::surface::SurfaceSample;
use rayon::prelude::*;

use super::FeChainError;

const I: c64 = c64 { re: 0.0, im: 1.0 };

/// Decay e^{−EVANESCENT_DECAY} at which the mode sum stops.
const EVANESCENT_DECAY: f64 = 23.0;

/// The Green function of the region beyond the arc: rigid ends at x = ±`length`/2, rigid
/// ground z = `ground_z`, symmetry plane y = 0 (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct DuctGreen {
    /// Length between the rigid ends, m.
    pub length: f64,
    /// Height of the rigid ground, m.
    pub ground_z: f64,
    /// Per mode m: k_m, 1/m.
    kms: Vec<c64>,
}

impl DuctGreen {
    /// The modal sum for wavenumber `k` (1/m), its evanescent tail cut for receivers at least
    /// `min_distance` (m) beyond the integration surface.
    pub fn new(
        k: c64,
        length: f64,
        ground_z: f64,
        min_distance: f64,
    ) -> Result<Self, FeChainError> {
        if !(length > 0.0 && length.is_finite()) {
            return Err(FeChainError::Option {
                option: "duct length".into(),
                value: length.to_string(),
                allowed: "a finite length > 0 m".into(),
            });
        }
        if !(min_distance > 0.0 && min_distance.is_finite()) {
            return Err(FeChainError::Option {
                option: "Kirchhoff–Helmholtz receiver distance beyond the arc".into(),
                value: min_distance.to_string(),
                allowed: "a finite distance > 0 m".into(),
            });
        }
        let s_max = EVANESCENT_DECAY / min_distance;
        let q_max = (k.norm_sqr() + s_max * s_max).sqrt();
        let n = (q_max * length / std::f64::consts::PI).ceil() as usize + 1;
        let kms = (0..n)
            .map(|m| {
                let q = m as f64 * std::f64::consts::PI / length;
                let km = (k * k - q * q).sqrt();
                if km.im > 0.0 {
                    -km
                } else {
                    km
                }
            })
            .collect();
        Ok(DuctGreen {
            length,
            ground_z,
            kms,
        })
    }

    /// Modes in the sum.
    pub fn n_modes(&self) -> usize {
        self.kms.len()
    }

    /// G(x, y) and ∇_y G(x, y).
    pub fn value_and_gradient(
        &self,
        x: [f64; 3],
        y: [f64; 3],
    ) -> Result<(c64, [c64; 3]), FeChainError> {
        let l = self.length;
        let zg = self.ground_z;
        // the images of y in y = 0 and z = z_g, with the signs of ∂(image)/∂y
        let images = [
            ([y[1], y[2]], [1.0, 1.0]),
            ([-y[1], y[2]], [-1.0, 1.0]),
            ([y[1], 2.0 * zg - y[2]], [1.0, -1.0]),
            ([-y[1], 2.0 * zg - y[2]], [-1.0, -1.0]),
        ];
        let (mut g, mut grad) = (c64::new(0.0, 0.0), [c64::new(0.0, 0.0); 3]);
        for (m, &km) in self.kms.iter().enumerate() {
            if km.norm() < 1e-9 {
                continue; // exactly at a cut-on: a measure-zero frequency, skipped
            }
            let a = m as f64 * std::f64::consts::PI / l;
            let norm = if m == 0 { l } else { 0.5 * l };
            let px = (a * (x[0] + 0.5 * l)).cos();
            let py = (a * (y[0] + 0.5 * l)).cos();
            let dpy = -a * (a * (y[0] + 0.5 * l)).sin();
            let (mut g2, mut dg2) = (c64::new(0.0, 0.0), [c64::new(0.0, 0.0); 2]);
            for (img, sign) in &images {
                let dy = x[1] - img[0];
                let dz = x[2] - img[1];
                let rho = dy.hypot(dz);
                if rho < 1e-12 {
                    return Err(FeChainError::Option {
                        option: "Kirchhoff–Helmholtz receiver".into(),
                        value: format!("{x:?}"),
                        allowed: "a point off the integration surface".into(),
                    });
                }
                let z = km * rho;
                let h0 = hankel2(0.0, z)?;
                let h1 = hankel2(1.0, z)?;
                g2 += -0.25 * I * h0;
                // d/dρ H₀⁽²⁾(k_m ρ) = −k_m H₁⁽²⁾(k_m ρ); ∂ρ/∂(image) = −(x − image)/ρ
                let dr = -0.25 * I * (-km * h1);
                dg2[0] += dr * (-dy / rho) * sign[0];
                dg2[1] += dr * (-dz / rho) * sign[1];
            }
            let c = px / norm;
            g += c * py * g2;
            grad[0] += c * dpy * g2;
            grad[1] += c * py * dg2[0];
            grad[2] += c * py * dg2[1];
        }
        Ok((g, grad))
    }

    /// The integral over `samples` (normals away from the sources) at the exterior point `x`.
    pub fn integrate(&self, samples: &[SurfaceSample], x: [f64; 3]) -> Result<c64, FeChainError> {
        let parts: Result<Vec<c64>, FeChainError> = samples
            .par_iter()
            .map(|s| {
                let (g, dg) = self.value_and_gradient(x, s.x)?;
                let dgdn = dg[0] * s.normal[0] + dg[1] * s.normal[1] + dg[2] * s.normal[2];
                Ok((s.p * dgdn - g * s.dpdn) * s.weight)
            })
            .collect();
        Ok(parts?.into_iter().sum())
    }
}

/// One receiver's pressure from the infinite elements and from the integral (total of rail,
/// wheel and slab), rms phasors, Pa.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KirchhoffReceiver {
    /// Index into the run's receivers.
    pub receiver: usize,
    /// The infinite elements' p.
    pub infinite_elements: super::Phasor,
    /// The Kirchhoff–Helmholtz integral's p.
    pub kirchhoff: super::Phasor,
}

/// The receivers the integral is evaluated at: those at least `margin` m beyond the arc
/// (radius `radius` about y = 0, z = `ground_z`); of the seed's lateral line only 2.5, 7.5
/// and 30 m, of its 2.5 m arc only 30° and 90°; at most `max` (the first ones); with their
/// distance beyond the arc.
pub fn chosen_receivers(
    receivers: &[(String, railnoise_core::Receiver)],
    radius: f64,
    ground_z: f64,
    margin: f64,
    max: usize,
) -> Vec<(usize, f64)> {
    receivers
        .iter()
        .enumerate()
        .filter_map(|(i, (set, r))| {
            let d = r.y.hypot(r.z - ground_z) - radius;
            let angle = r.z.atan2(r.y).to_degrees().round();
            let wanted = match set.as_str() {
                "arc-2.5m" => [30.0, 90.0].contains(&angle),
                "lateral-rail-top" => [2.5, 7.5, 30.0].iter().any(|d| (r.y - d).abs() < 1e-9),
                _ => true,
            };
            (d >= margin && wanted).then_some((i, d))
        })
        .take(max)
        .collect()
}

/// The integral of the summed solution `sols` over the arc face set `arc_set` of `model` at
/// the receivers `chosen` (index, distance beyond the arc), beside the infinite elements'
/// pressure `ie[index]`; none (an empty list) where arc samples × modes × receivers exceed
/// `max_work`.
#[allow(clippy::too_many_arguments)] // the band's pieces, which the chain holds apart
pub fn compare(
    model: &AcousticModel,
    sols: &[Solution],
    arc_set: &str,
    length: f64,
    ground_z: f64,
    receivers: &[railnoise_core::Receiver],
    chosen: &[(usize, f64)],
    ie: &[c64],
    max_work: usize,
) -> Result<Vec<KirchhoffReceiver>, FeChainError> {
    let Some(first) = sols.first() else {
        return Ok(Vec::new());
    };
    let min_d = chosen.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    if chosen.is_empty() {
        return Ok(Vec::new());
    }
    let green = DuctGreen::new(first.medium.k, length, ground_z, min_d)?;
    // one set of samples of the summed field (the integral is linear)
    let mut samples = surface_samples(model, first, arc_set, 1.0, None)?;
    let work = samples.len() * green.n_modes() * chosen.len();
    if work > max_work {
        return Ok(Vec::new());
    }
    for s in sols.iter().skip(1) {
        let more = surface_samples(model, s, arc_set, 1.0, None)?;
        for (a, b) in samples.iter_mut().zip(more) {
            a.p += b.p;
            a.dpdn += b.dpdn;
        }
    }
    let mut out = Vec::with_capacity(chosen.len());
    for &(i, _) in chosen {
        let Some(r) = receivers.get(i) else {
            continue;
        };
        let x = [r.x, r.y.abs(), r.z];
        let kh = green.integrate(&samples, x)?;
        out.push(KirchhoffReceiver {
            receiver: i,
            infinite_elements: super::phasor(ie.get(i).copied().unwrap_or_default()),
            kirchhoff: super::phasor(kh),
        });
    }
    Ok(out)
}
