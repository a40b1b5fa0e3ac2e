//! The analytic path's modal wheel derived from the FE wheel's modes.
//!
//! The FE wheel of [`crate::structures::seed_wheel`] (bore tied to the axle node carrying the
//! unsprung mass) gives mass-normalised modes φ_k (φᵀMφ = 1). For the vertical contact
//! force F at the contact DOF c, mode k is driven by φ_k(c) F, so its **modal mass at the
//! contact** is m_k = 1/φ_k(c)² and a_w = −1/(Mω²) + Σ_k 1/(m_k(ω_k²(1 + iη) − ω²)), the form
//! of `railnoise_rolling::ModalWheel`.
//!
//! * **Degenerate pairs** (the cos/sin pair of an n ≥ 1 mode of the axisymmetric wheel, at
//!   the same frequency within 0.1 %) are merged into the one combination the contact
//!   drives, ψ = Σ φ_k(c) φ_k / √(Σ φ_k(c)²): 1/m = Σ φ_k(c)², exact for any split.
//! * **Radiation.** The analytic wheel radiates mode n as
//!   W = ρc σ_n S_f β_n (m_n/m_rad,n) ⟨v_c²⟩ with S_f the area of its family (tread 2πR·b for
//!   radial, both faces 2π(R² − r_hub²) for axial) and β_n = ½ (n ≥ 1) or 1. The FE gives the
//!   mean square normal velocity over the whole radiating surface, ∫|v_n|² dS = ⟨v_c²⟩ m_n
//!   ∫ψ_n² dS, so **m_rad,n = β_n S_f / ∫_S ψ_n² dS** reproduces it (ψ_n the face-averaged
//!   normal component, over the face set `wheel_surface`).
//! * **Family**: axial when more of ∫ψ_n² dS lies on faces whose normal is within 45° of the
//!   axle (|n_y| > 0.707) than on the others, else radial. **Nodal diameters**: the
//!   dominant circumferential harmonic k = 0…20 of ψ_n on the rim faces (radius > 0.8 R).
//!   Nodal circles are not identified (stored as 0).
//! * Loss factor: the scenario's wheel material loss factor for every mode (the FE's η).
//! * Modes with m > [`MAX_MODAL_MASS`] barely couple to the vertical force and are dropped.
//!
//! The result is committed as `crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv`
//! (`railnoise wheel-modes --out crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv`), read by
//! `railnoise_rolling::WheelModalSet::FeSeed`, so the analytic path needs no FE solve.

use railnoise_core::c64;
use railnoise_rolling::{ModeFamily, WheelMode};
use railnoise_structure::{SeedStructure, StructureError};

use crate::pipeline::PipelineError;
use crate::structures::seed_wheel;
use crate::Scenario;

/// Modes with a larger modal mass at the contact (kg) are dropped.
pub const MAX_MODAL_MASS: f64 = 1e7;
/// Modes below this frequency (the rigid translations at 0 Hz) are skipped, Hz.
pub const MIN_FREQUENCY_HZ: f64 = 20.0;

/// What [`fe_wheel_modes`] found.
#[derive(Debug, Clone)]
pub struct FeWheelModes {
    /// The modes at the contact, in frequency order.
    pub modes: Vec<WheelMode>,
    /// Reduced DOFs of the FE wheel.
    pub dofs: usize,
    /// FE modes computed (before merging pairs and dropping weakly coupled ones).
    pub fe_modes: usize,
    /// Element size in the profile, m.
    pub element_size: f64,
}

/// The FE wheel's modes up to `max_hz` as modes at the contact (see the module doc).
pub fn fe_wheel_modes(
    s: &Scenario,
    h: Option<f64>,
    max_hz: f64,
) -> Result<FeWheelModes, PipelineError> {
    railnoise_core::check_range("max_hz", max_hz, 100.0, 20_000.0)?;
    let wheel = seed_wheel(s, h)?;
    let mut count = 60;
    let modes = loop {
        let m = wheel.modes(count.min(wheel.n_dofs()), MIN_FREQUENCY_HZ)?;
        let top = m.last().map_or(0.0, |x| x.frequency_hz);
        if top > max_hz || count >= wheel.n_dofs() {
            break m;
        }
        count *= 2;
    };
    let modes: Vec<_> = modes
        .into_iter()
        .filter(|m| m.frequency_hz <= max_hz)
        .collect();
    let fe_modes = modes.len();
    let r = railnoise_mesh::profile::wheel_dims::ROLLING_RADIUS;
    let radius = s.wheel.diameter / 2.0;
    let tread_area = 2.0 * std::f64::consts::PI * radius * s.rolling.wheel_tread_width;
    let face_area =
        2.0 * std::f64::consts::PI * (radius.powi(2) - s.rolling.wheel_hub_radius.powi(2));
    let eta = s.wheel.material.loss_factor;

    // group degenerate pairs
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, m) in modes.iter().enumerate() {
        match groups.last_mut() {
            Some(g) if (m.frequency_hz / modes[g[0]].frequency_hz - 1.0).abs() < 1e-3 => g.push(i),
            _ => groups.push(vec![i]),
        }
    }
    let mut out = Vec::new();
    for g in groups {
        let fulls: Vec<Vec<c64>> = g
            .iter()
            .map(|&i| {
                let u: Vec<c64> = modes[i].shape.iter().map(|&x| c64::new(x, 0.0)).collect();
                wheel.assembled.reduction.expand(&u)
            })
            .collect();
        let phi_c: Vec<f64> = fulls.iter().map(|u| u[wheel.contact_dof].re).collect();
        let coupling: f64 = phi_c.iter().map(|p| p * p).sum();
        if coupling.is_nan() || coupling <= 1.0 / MAX_MODAL_MASS {
            continue;
        }
        let norm = coupling.sqrt();
        let n_full = fulls[0].len();
        let psi: Vec<c64> = (0..n_full)
            .map(|d| {
                fulls
                    .iter()
                    .zip(&phi_c)
                    .map(|(u, p)| u[d] * (p / norm))
                    .sum()
            })
            .collect();
        let shape = surface_shape(&wheel, &psi, r)?;
        let family = if shape.axial > shape.radial {
            ModeFamily::Axial
        } else {
            ModeFamily::Radial
        };
        let beta = if shape.nodal_diameters == 0 { 1.0 } else { 0.5 };
        let area = match family {
            ModeFamily::Axial => face_area,
            ModeFamily::Radial => tread_area,
        };
        let integral = shape.axial + shape.radial;
        let f: f64 = g.iter().map(|&i| modes[i].frequency_hz).sum::<f64>() / g.len() as f64;
        out.push(WheelMode {
            family,
            nodal_diameters: shape.nodal_diameters,
            nodal_circles: 0,
            frequency_hz: f,
            modal_mass: 1.0 / coupling,
            radiating_modal_mass: if integral > 0.0 {
                beta * area / integral
            } else {
                MAX_MODAL_MASS
            },
            loss_factor: eta,
        });
    }
    Ok(FeWheelModes {
        modes: out,
        dofs: wheel.n_dofs(),
        fe_modes,
        element_size: h.unwrap_or(crate::structures::WHEEL_ELEMENT_SIZE),
    })
}

struct SurfaceShape {
    /// ∫ψ_n² dS over faces facing along the axle, m²/kg.
    axial: f64,
    /// ∫ψ_n² dS over the other faces, m²/kg.
    radial: f64,
    nodal_diameters: u32,
}

fn surface_shape(
    wheel: &SeedStructure,
    full: &[c64],
    centre_z: f64,
) -> Result<SurfaceShape, StructureError> {
    let faces = wheel.face_normal_velocities("wheel_surface", 0.5 / std::f64::consts::PI, full)?;
    let (mut axial, mut radial) = (0.0, 0.0);
    let mut harmonics = [c64::new(0.0, 0.0); 21];
    let r_max = faces
        .iter()
        .map(|f| f.centroid[0].hypot(f.centroid[2] - centre_z))
        .fold(0.0, f64::max);
    for f in &faces {
        // at ω = 1 rad/s the face "velocity" is i·u_n
        let un = f.normal_velocity.im;
        let facing_axle = f.normal[1].abs() > std::f64::consts::FRAC_1_SQRT_2;
        if facing_axle {
            axial += un * un * f.area;
        } else {
            radial += un * un * f.area;
        }
        let (x, z) = (f.centroid[0], f.centroid[2] - centre_z);
        if x.hypot(z) > 0.8 * r_max {
            // one sign around the wheel: axial motion u_y on both faces, radial on the tread
            let q = if facing_axle {
                un * f.normal[1].signum()
            } else {
                un
            };
            let theta = x.atan2(z);
            for (k, hk) in harmonics.iter_mut().enumerate() {
                *hk += c64::from_polar(q * f.area, -(k as f64) * theta);
            }
        }
    }
    let nodal_diameters = harmonics
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
        .map_or(0, |(k, _)| k as u32);
    Ok(SurfaceShape {
        axial,
        radial,
        nodal_diameters,
    })
}
