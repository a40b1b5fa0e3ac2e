//! Axisymmetric radiation of the FE wheel: its surface normal velocity, decomposed into
//! circumferential Fourier orders n about the axle, drives one meridian problem per order
//! ([`railnoise_helmholtz::reduced`] with [`Reduction::Axisymmetric`], spherical infinite
//! elements on a semicircle about the wheel centre).
//!
//! Per band (one frequency):
//!
//! 1. the wheel's harmonic displacement for the contact force gives v_n on every face of
//!    `wheel_surface` (the bore, tied to the axle, is left out); each face is a profile in
//!    the angle φ about the axle (Lagrange through its node layers, as the track's faces
//!    are in x: [`crate::radiation_2p5d::face_profiles_by`]), placed at the projection of
//!    its centroid (r, a) on the nearest wall edge of the meridian;
//! 2. order n's loads are the Fourier coefficients
//!    f_i = iωρ (1/c_n) Σ_faces N_i ∫ v_n w {cos, sin} nφ dφ, c_0 = 2π, c_n = π (w = r dl,
//!    the face's area per radian), from the 3-D weak form integrated over φ;
//! 3. one LU per order for the cos and sin right-hand sides; p = Σ_n p_n^c cos nφ + p_n^s
//!    sin nφ at the receivers (FE field inside the semicircle, the radial IE expansion
//!    beyond).
//!
//! **Truncation in n** (stated energy criterion): orders are added until the surface
//! energy of the orders left out, E_n = c_n Σ_rings (|C_n|² + |S_n|²)/w (Parseval over each
//! ring of faces), is below [`WheelRadiationOptions::energy_tolerance`] of the total over
//! all orders the FE wheel resolves (n up to its cells around: two node layers per cell).
//!
//! **Surroundings.** The meridian model is the wheel alone in free field: the rail below it
//! is **ignored** (neither a rigid baffle nor a scatterer), the axle is a rigid stub that
//! closes the bore over the hub's length. Two images are added, as the track's 2.5D model
//! does: the second wheel of the axle (mirror in y = 0, in phase: p(x, −y, z)) and the
//! slab-top plane as a rigid reflector (p at (x, y, 2z_slab − z) for both wheels). The
//! wheel and its images do not scatter each other's sound.
//!
//! Coordinates: the axle runs along y through (x, z) = (0, 0.46); the meridian point of
//! (x, y, z) is (r, a) = (√(x² + (z − 0.46)²), y − y₀) with y₀ the profile's origin (the
//! rim's back face), and φ = atan2(x, 0.46 − z) (0 at the contact, as the FE wheel's mesh).
//!
//! # Current limitations
//!
//! * The rail below the wheel is ignored, and the wheel and its images do not scatter each
//!   other's sound (the 3-D chain has both).
//! * The infinite elements' radial order is at most
//!   [`railnoise_helmholtz::infinite::MAX_RADIAL_ORDER`]; orders n above it are carried
//!   approximately beyond the 0.6 m semicircle (h_n needs order n + 1 to be exact).
//! * Orders beyond the FE wheel's cells around are not represented (its mesh's Nyquist).

use std::time::Instant;

use railnoise_core::c64;
use railnoise_fem::Par;
use railnoise_helmholtz::infinite::MAX_RADIAL_ORDER;
use railnoise_helmholtz::reduced::{
    meridian_polygon, plane_mesh, PlaneInfiniteBoundary, ReducedModel, ReducedSpec, Reduction,
};
use railnoise_helmholtz::HelmholtzError;
use railnoise_mesh::profile::wheel_dims;
use railnoise_mesh::{crh3_wheel_profile, Mesh, TrackSpec};
use railnoise_structure::SeedStructure;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::radiation_2p5d::{
    face_profiles_by, place_on_profile, wall_edges, FaceProfile, Radiation2p5dError,
};

/// Farthest a wheel face's meridian point may lie from the meridian's wall, m.
const MERIDIAN_TOLERANCE: f64 = 0.02;

/// Options of the axisymmetric wheel radiation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelRadiationOptions {
    /// P2 elements per wavelength in the meridian.
    pub elements_per_wavelength: f64,
    /// Envelope radius about the wheel centre, m (the wheel reaches 0.49 m).
    pub radius: f64,
    /// Element size on the wheel, m (capped by the wavelength size).
    pub h_wheel: f64,
    /// Radial order of the infinite elements.
    pub ie_order: usize,
    /// Fraction of the surface energy the orders left out may carry.
    pub energy_tolerance: f64,
    /// The slab-top plane as a rigid reflector (an image of each wheel).
    pub ground_image: bool,
}

impl Default for WheelRadiationOptions {
    fn default() -> Self {
        WheelRadiationOptions {
            elements_per_wavelength: 8.0,
            radius: 0.6,
            h_wheel: 0.01,
            ie_order: MAX_RADIAL_ORDER,
            energy_tolerance: 1e-3,
            ground_image: true,
        }
    }
}

/// The wheel's pressure at the receivers in one band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelRadiationBand {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Unknowns of the meridian problem.
    pub ndof: usize,
    /// Orders solved (n = 0..n_orders − 1).
    pub n_orders: usize,
    /// Surface energy of the orders left out over the total.
    pub energy_left_out: f64,
    /// Surface energy per order (m⁴/s², ∫|v_n|² dS), n = 0 to the FE wheel's cells around.
    pub order_energy: Vec<f64>,
    /// Pressure at each receiver, Pa.
    pub pressures: Vec<c64>,
    /// Fraction of ∫|v_n|² dS on faces that found no meridian wall (the bore excluded).
    pub dropped_fraction: f64,
    /// Seconds (structure response excluded).
    pub solve_s: f64,
}

/// y of the profile's origin (a = 0, the rim's back face) for the rail at `rail_y`.
pub fn wheel_y0(rail_y: f64) -> f64 {
    rail_y - wheel_dims::TAPING_LINE
}

/// Meridian pole (r, a) of the infinite elements: on the axle, mid-hub.
const POLE_A: f64 = 0.07;

/// The meridian air of the wheel: the semicircle of radius `radius` about (0, 0.07) on
/// the axle, minus the wheel profile with its bore closed by the axle stub; face sets `arc`
/// and `walls` (the axis carries no load).
pub fn wheel_meridian(radius: f64, h: f64, h_wheel: f64) -> Result<Mesh, HelmholtzError> {
    let prof = crh3_wheel_profile();
    let reach = prof
        .iter()
        .map(|p| p[1].hypot(p[0] - POLE_A))
        .fold(0.0, f64::max);
    if !(radius >= reach + 0.05 && radius <= 20.0) {
        return Err(HelmholtzError::OutOfRange {
            field: "wheel envelope radius".into(),
            value: radius,
            allowed: format!("[{:.3}, 20] m (5 cm clear of the wheel)", reach + 0.05),
        });
    }
    // the profile (a, r) as meridian points (r, a − 0.07), from the hub's field-side face
    // on the axis round the wheel to its back face on the axis
    let bore = wheel_dims::BORE_RADIUS;
    let (a_lo, a_hi) = prof
        .iter()
        .filter(|p| (p[1] - bore).abs() < 1e-9)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| {
            (m.0.min(p[0]), m.1.max(p[0]))
        });
    let start = prof
        .iter()
        .position(|p| (p[0] - a_hi).abs() < 1e-9 && (p[1] - bore).abs() < 1e-9)
        .unwrap_or(0);
    let n = prof.len();
    let mut ring: Vec<[f64; 2]> = (0..n).map(|i| prof[(start + i) % n]).collect();
    // the walk from (a_hi, bore) must leave along the hub's face, not the bore
    if (ring[1][1] - bore).abs() < 1e-9 {
        ring[1..].reverse();
    }
    let mut body = vec![[0.0, a_hi - POLE_A]];
    for p in ring.iter().skip(1) {
        if (p[1] - bore).abs() < 1e-9 {
            continue;
        }
        body.push([p[1], p[0] - POLE_A]);
    }
    body.push([0.0, a_lo - POLE_A]);
    let step = |a: [f64; 2], b: [f64; 2]| -> Vec<[f64; 2]> {
        let l = (b[0] - a[0]).hypot(b[1] - a[1]);
        let m = (l / h_wheel.min(h)).ceil().max(1.0) as usize;
        (0..m)
            .map(|i| {
                let t = i as f64 / m as f64;
                [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
            })
            .collect()
    };
    let mut fine = Vec::new();
    for w in body.windows(2) {
        fine.extend(step(w[0], w[1]));
    }
    if let Some(l) = body.last() {
        fine.push(*l);
    }
    let poly = meridian_polygon(radius, &fine, h);
    plane_mesh(&poly, &[], h, [0.0, 0.0], radius, &[])
}

/// The wheel's pressure at `receivers` (x, y, z) in one band, from its full nodal
/// displacement `full` at `frequency_hz`. `track` gives the rail position and the slab top.
pub fn wheel_pressure_from(
    wheel: &SeedStructure,
    track: &TrackSpec,
    frequency_hz: f64,
    full: &[c64],
    receivers: &[[f64; 3]],
    o: &WheelRadiationOptions,
) -> Result<WheelRadiationBand, Radiation2p5dError> {
    let t0 = Instant::now();
    let air = railnoise_core::Air::default();
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let k = omega / air.speed_of_sound;
    let h = (2.0 * std::f64::consts::PI / k / o.elements_per_wavelength).min(o.radius / 6.0);
    let model = ReducedModel::new(
        wheel_meridian(o.radius, h, o.h_wheel)?,
        ReducedSpec {
            air,
            reduction: Reduction::Axisymmetric,
            infinite: PlaneInfiniteBoundary {
                face_set: "arc".into(),
                pole: [0.0, 0.0],
                order: o.ie_order,
            },
        },
    )?;
    let y0 = wheel_y0(track.rail_y);
    let za = wheel_dims::ROLLING_RADIUS;
    let meridian = move |p: [f64; 3]| [p[0].hypot(p[2] - za), p[1] - y0 - POLE_A];
    let angle = move |p: [f64; 3]| p[0].atan2(za - p[2]);
    let tau = 2.0 * std::f64::consts::PI;
    let profiles = face_profiles_by(
        &wheel.model.space,
        "wheel_surface",
        frequency_hz,
        full,
        angle,
        Some(tau),
        meridian,
    )?;
    // walls of the meridian, without the axis (r = 0)
    let mut edges = wall_edges(&model, "walls")?;
    edges.retain(|e| !e.coords.iter().all(|c| c[0].abs() < 1e-9));
    // project faces; the bore (r = bore radius, tied to the axle) is inside the stub
    let bore = wheel_dims::BORE_RADIUS;
    let mut placed: Vec<(FaceProfile, Vec<(usize, f64)>)> = Vec::new();
    let (mut kept, mut lost) = (0.0, 0.0);
    for f in profiles {
        if (f.yz[0] - bore).abs() < 2e-3 {
            continue;
        }
        let span = f.x[f.x.len() - 1] - f.x[0];
        let e2 = f.v.iter().map(|v| v.norm_sqr()).sum::<f64>() / f.v.len() as f64 * f.width * span;
        let Some(w) = place_on_profile(&f, &edges, MERIDIAN_TOLERANCE) else {
            lost += e2;
            continue;
        };
        kept += e2;
        placed.push((f, w));
    }
    // per face and order: ∫ v w e^{inφ} dφ for n = −n_max..=n_max, n_max = the FE wheel's
    // cells around (two node layers per cell: its Nyquist order)
    let longest = placed
        .iter()
        .map(|(f, _)| f.x[f.x.len() - 1] - f.x[0])
        .fold(0.0, f64::max);
    let n_max = if longest > 0.0 {
        ((tau / longest).round() as usize).clamp(1, 720)
    } else {
        1
    };
    let gl = railnoise_fem::gauss_legendre(
        ((n_max as f64 * longest / 2.0).ceil() as usize + 6).clamp(6, 64),
    );
    let coef: Vec<Vec<[c64; 2]>> = placed
        .iter()
        .map(|(f, _)| {
            (0..=n_max)
                .map(|n| {
                    let (tp, tm) = (f.transform(n as f64, &gl), f.transform(-(n as f64), &gl));
                    // ∫ v w cos nφ, ∫ v w sin nφ
                    [(tp + tm) * 0.5, (tp - tm) * c64::new(0.0, -0.5)]
                })
                .collect()
        })
        .collect();
    // surface energy per order: rings of faces at one meridian position
    let mut rings: Vec<([f64; 2], f64, Vec<usize>)> = Vec::new();
    for (i, (f, _)) in placed.iter().enumerate() {
        match rings
            .iter_mut()
            .find(|r| (r.0[0] - f.yz[0]).abs() + (r.0[1] - f.yz[1]).abs() < 1e-6)
        {
            Some(r) => r.2.push(i),
            None => rings.push((f.yz, f.width, vec![i])),
        }
    }
    let cn = |n: usize| if n == 0 { tau } else { std::f64::consts::PI };
    let order_energy: Vec<f64> = (0..=n_max)
        .map(|n| {
            rings
                .iter()
                .map(|(_, w, idx)| {
                    let (mut c, mut s) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
                    for &i in idx {
                        c += coef[i][n][0];
                        s += coef[i][n][1];
                    }
                    (c.norm_sqr() + s.norm_sqr()) / (cn(n) * w)
                })
                .sum()
        })
        .collect();
    let total: f64 = order_energy.iter().sum();
    let mut n_orders = 0;
    let mut acc = 0.0;
    while n_orders <= n_max {
        acc += order_energy[n_orders];
        n_orders += 1;
        if total <= 0.0 || total - acc <= o.energy_tolerance * total {
            break;
        }
    }
    // evaluation points: the receiver, the mirror wheel, and their images in the slab top
    let zt = track.slab_top();
    let mut points: Vec<Vec<([f64; 2], f64)>> = Vec::with_capacity(receivers.len());
    for r in receivers {
        let mut v = Vec::new();
        for y in [r[1], -r[1]] {
            let mut zs = vec![r[2]];
            if o.ground_image {
                zs.push(2.0 * zt - r[2]);
            }
            for z in zs {
                let p = [r[0], y, z];
                v.push((meridian(p), angle(p)));
            }
        }
        points.push(v);
    }
    let factor = c64::new(0.0, omega * air.density);
    let n = model.n_dofs();
    let kc = c64::new(k, 0.0);
    // the evaluation points located once: (functional, angle φ) per receiver
    let functionals: Vec<Vec<(railnoise_helmholtz::reduced::PointFunctional, f64)>> = points
        .iter()
        .map(|pts| {
            pts.iter()
                .map(|&(x, phi)| Ok((model.point_functional(x)?, phi)))
                .collect::<Result<_, HelmholtzError>>()
        })
        .collect::<Result<_, _>>()?;
    let solver0 = model.analysed_solver(Par::Seq)?;
    // the orders in parallel (rayon), one solver and workspace per thread
    let per_order: Vec<Vec<c64>> = (0..n_orders)
        .into_par_iter()
        .map_init(
            || {
                (
                    solver0.clone(),
                    vec![c64::new(0.0, 0.0); 2 * n],
                    model.system_workspace(),
                )
            },
            |(solver, rhs, a), order| -> Result<Vec<c64>, HelmholtzError> {
                rhs.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
                for ((_, w), cf) in placed.iter().zip(&coef) {
                    for part in 0..2 {
                        let v = factor * cf[order][part] / cn(order);
                        for &(d, s) in w {
                            rhs[part * n + d] += v * s;
                        }
                    }
                }
                model.solve_many_in(kc, order, rhs, 2, solver, a)?;
                Ok(functionals
                    .iter()
                    .map(|pts| {
                        pts.iter()
                            .map(|(fx, phi)| {
                                let t = order as f64 * phi;
                                fx.apply(&rhs[..n], kc) * t.cos()
                                    + fx.apply(&rhs[n..], kc) * t.sin()
                            })
                            .sum()
                    })
                    .collect())
            },
        )
        .collect::<Result<_, _>>()?;
    let mut pressures = vec![c64::new(0.0, 0.0); receivers.len()];
    for po in &per_order {
        for (p, v) in pressures.iter_mut().zip(po) {
            *p += *v;
        }
    }
    Ok(WheelRadiationBand {
        frequency_hz,
        ndof: n,
        n_orders,
        energy_left_out: if total > 0.0 {
            (total - acc).max(0.0) / total
        } else {
            0.0
        },
        order_energy,
        pressures,
        dropped_fraction: if kept + lost > 0.0 {
            lost / (kept + lost)
        } else {
            0.0
        },
        solve_s: t0.elapsed().as_secs_f64(),
    })
}
