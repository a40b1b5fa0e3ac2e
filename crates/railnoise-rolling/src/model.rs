//! The coupled analytic rolling-noise model: force, responses, sound power and sound
//! pressure per band, all per unit roughness.

use railnoise_core::{c64, Air, Band, BandSet, Receiver, Receptance};
use serde::{Deserialize, Serialize};

use crate::contact::{contact_force, ContactPair};
use crate::error::{positive, Result, RollingError};
use crate::radiation::{
    passby_geometry, rail_radiation_efficiency, slab_radiation_efficiency, PassBy, SourceGeometry,
};
use crate::response::{RailResponse, TrackResponse, WheelResponse};

/// Everything the analytic rolling path needs besides the roughness. The wheel and the
/// track sit behind the [`WheelResponse`] and [`TrackResponse`] seams: the analytic models
/// ([`crate::ModalWheel`], [`crate::ContinuousTrack`], [`crate::DiscreteTrack`]) or any
/// type that supplies the same quantities.
pub struct RollingModel {
    /// The track.
    pub track: Box<dyn TrackResponse>,
    /// The wheel.
    pub wheel: Box<dyn WheelResponse>,
    /// Contact receptance a_c, m/N.
    pub contact_receptance: f64,
    /// Equivalent radius of the rail as a radiating cylinder, m.
    pub rail_radius: f64,
    /// Radiating width of the slab per rail, m.
    pub slab_width: f64,
    /// Support spacing (slab area per support = width × spacing), m.
    pub support_spacing: f64,
    /// Air.
    pub air: Air,
    /// Source positions.
    pub geometry: SourceGeometry,
    /// Frequencies per band (uniform in lg f) at which the smooth track and radiation factors
    /// are evaluated (and interpolated between).
    pub frequencies_per_band: usize,
    /// Frequencies per band at which the wheel–rail coupling 1/|a_w + a_r + a_c|² and the
    /// wheel's modal terms are evaluated; [`FINE_FREQUENCIES_PER_BAND`] resolves modal loss
    /// factors down to about 1e-4.
    pub coupling_frequencies_per_band: usize,
}

/// Response of one rail–wheel contact in one band, per unit mean-square roughness
/// (1 m² of roughness; a roughness level L_R gives the mean square 10^{L_R/10}·(1 µm)²).
/// Every field is a band average of a mean-square or power quantity.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BandTransfer {
    /// Band nominal centre, Hz.
    pub nominal_hz: f64,
    /// Exact band centre, Hz.
    pub centre_hz: f64,
    /// |a_w| at the band centre, m/N.
    pub wheel_receptance: f64,
    /// |a_r| at the band centre, m/N.
    pub rail_receptance: f64,
    /// a_c, m/N.
    pub contact_receptance: f64,
    /// Track decay rate at the band centre, dB/m.
    pub decay_rate: f64,
    /// Mean-square force per unit mean-square roughness, N²/m².
    pub force: f64,
    /// Mean-square wheel velocity at the contact, (m/s)²/m².
    pub wheel_velocity: f64,
    /// Mean-square rail velocity at the contact, (m/s)²/m².
    pub rail_velocity: f64,
    /// Mean-square slab velocity below the contact, (m/s)²/m².
    pub slab_velocity: f64,
    /// Sound power of the rail, W/m².
    pub rail_power: f64,
    /// Sound power of the wheel, W/m².
    pub wheel_power: f64,
    /// Sound power of the wheel's radial modes, W/m².
    pub wheel_power_radial: f64,
    /// Sound power of the wheel's axial modes, W/m².
    pub wheel_power_axial: f64,
    /// Sound power of the slab, W/m².
    pub slab_power: f64,
    /// Mean-square pressure at each receiver [rail, wheel, slab], Pa²/m².
    pub receivers: Vec<[f64; 3]>,
    /// Mean-square pressure at the ISO 3095 position during the pass-by [rail, wheel, slab],
    /// Pa²/m², for the whole train (both rails), when a pass-by was asked for.
    pub passby: Option<[f64; 3]>,
}

/// Spatial quadrature along the rail for x ≥ 0: nodes and trapezoid weights.
fn rail_grid() -> (Vec<f64>, Vec<f64>) {
    let mut x = Vec::new();
    let step = |from: f64, to: f64, h: f64, x: &mut Vec<f64>| {
        let n = ((to - from) / h).round() as usize;
        for i in 0..n {
            x.push(from + i as f64 * h);
        }
    };
    step(0.0, 4.0, 0.01, &mut x);
    step(4.0, 20.0, 0.05, &mut x);
    step(20.0, 120.0, 0.25, &mut x);
    x.push(120.0);
    let n = x.len();
    let w = (0..n)
        .map(|i| {
            let l = if i == 0 { 0.0 } else { 0.5 * (x[i] - x[i - 1]) };
            let r = if i + 1 == n {
                0.0
            } else {
                0.5 * (x[i + 1] - x[i])
            };
            l + r
        })
        .collect();
    (x, w)
}

/// The models' names and the scalar settings (the wheel and track are trait objects).
impl std::fmt::Debug for RollingModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RollingModel")
            .field("track", &self.track.name())
            .field("wheel", &self.wheel.name())
            .field("contact_receptance", &self.contact_receptance)
            .field("rail_radius", &self.rail_radius)
            .field("slab_width", &self.slab_width)
            .field("support_spacing", &self.support_spacing)
            .field("air", &self.air)
            .field("geometry", &self.geometry)
            .field("frequencies_per_band", &self.frequencies_per_band)
            .field(
                "coupling_frequencies_per_band",
                &self.coupling_frequencies_per_band,
            )
            .finish()
    }
}

impl RollingModel {
    /// This model's wheel and track behind the [`railnoise_core::Receptance`] seam, with its
    /// contact receptance: the half of the model that [`ContactPair`] describes (FE
    /// receptance tables make such a pair one for one).
    pub fn contact_pair(&self) -> Result<ContactPair<'_>> {
        let wheel: &dyn Receptance = &*self.wheel;
        let track: &dyn Receptance = &*self.track;
        ContactPair::new(Box::new(wheel), Box::new(track), self.contact_receptance)
    }

    /// a_w at `frequency_hz`, m/N.
    fn wheel_receptance(&self, frequency_hz: f64) -> Result<c64> {
        self.wheel
            .receptance(frequency_hz)
            .map_err(RollingError::from_core)
    }

    /// The track's [`TrackResponse::rail_response`], checked: at least one load position,
    /// `loads` of them if given, and one shape value per node.
    fn rail_response(
        &self,
        f: f64,
        x: &[f64],
        weights: &[f64],
        loads: Option<usize>,
    ) -> Result<Vec<RailResponse>> {
        let r = self.track.rail_response(f, x, weights)?;
        let bad = |value: usize, allowed: String| RollingError::OutOfRange {
            field: format!(
                "{}: rail_response load positions at {} Hz",
                self.track.name(),
                railnoise_core::Short(f)
            ),
            value: value as f64,
            allowed,
        };
        match loads {
            Some(n) if r.len() != n => {
                return Err(bad(r.len(), format!("{n} (as at the other frequencies)")))
            }
            None if r.is_empty() => return Err(bad(0, "at least 1".into())),
            _ => {}
        }
        if let Some(t) = r.iter().find(|t| t.shape.len() != x.len()) {
            return Err(RollingError::OutOfRange {
                field: format!(
                    "{}: rail_response shape values at {} Hz",
                    self.track.name(),
                    railnoise_core::Short(f)
                ),
                value: t.shape.len() as f64,
                allowed: format!("{} (one per rail grid node)", x.len()),
            });
        }
        Ok(r)
    }

    fn validate(&self) -> Result<()> {
        positive("contact_receptance", self.contact_receptance)?;
        positive("rail_radius", self.rail_radius)?;
        positive("slab_width", self.slab_width)?;
        positive("support_spacing", self.support_spacing)?;
        if !(1..=512).contains(&self.frequencies_per_band) {
            return Err(RollingError::OutOfRange {
                field: "frequencies_per_band".into(),
                value: self.frequencies_per_band as f64,
                allowed: "[1, 512]".into(),
            });
        }
        if !(1..=1_000_000).contains(&self.coupling_frequencies_per_band) {
            return Err(RollingError::OutOfRange {
                field: "coupling_frequencies_per_band".into(),
                value: self.coupling_frequencies_per_band as f64,
                allowed: "[1, 1000000]".into(),
            });
        }
        Ok(())
    }

    /// Band transfers for `bands`, with the sound pressure at `receivers` and, if given, the
    /// ISO 3095 pass-by. Cost: `frequencies_per_band` × bands track evaluations (closed form
    /// for continuous tracks, one N×N solve each for discrete ones) plus a line integral of
    /// ~1400 nodes per receiver. Bands run in parallel (rayon).
    pub fn band_transfers(
        &self,
        bands: &BandSet,
        receivers: &[Receiver],
        passby: Option<&PassBy>,
    ) -> Result<Vec<BandTransfer>> {
        self.validate()?;
        let (grid, weights) = rail_grid();
        let rho_c = self.air.impedance();
        let g = self.geometry;
        // Bands are independent: evaluate them in parallel (order kept by `collect`).
        use rayon::prelude::*;
        bands
            .bands()
            .par_iter()
            .map(|band| self.one_band(band, &grid, &weights, rho_c, &g, receivers, passby))
            .collect()
    }

    fn one_band(
        &self,
        band: &Band,
        grid: &[f64],
        weights: &[f64],
        rho_c: f64,
        g: &SourceGeometry,
        receivers: &[Receiver],
        passby: Option<&PassBy>,
    ) -> Result<BandTransfer> {
        let nf = self.frequencies_per_band;
        let (l0, l1) = (band.lower_hz.ln(), band.upper_hz.ln());
        let nr = receivers.len();
        let mut acc = BandTransfer {
            nominal_hz: band.nominal_hz,
            centre_hz: band.centre_hz,
            wheel_receptance: 0.0,
            rail_receptance: 0.0,
            contact_receptance: self.contact_receptance,
            decay_rate: 0.0,
            force: 0.0,
            wheel_velocity: 0.0,
            rail_velocity: 0.0,
            slab_velocity: 0.0,
            rail_power: 0.0,
            wheel_power: 0.0,
            wheel_power_radial: 0.0,
            wheel_power_axial: 0.0,
            slab_power: 0.0,
            receivers: vec![[0.0; 3]; nr],
            passby: passby.map(|_| [0.0; 3]),
        };
        // Receptances and decay rate reported at the band centre.
        {
            let f = band.centre_hz;
            let tr = self.rail_response(f, &grid[..1], &weights[..1], None)?;
            acc.rail_receptance = tr.iter().map(|t| t.point.norm_sqr()).sum::<f64>().sqrt()
                / (tr.len() as f64).sqrt();
            acc.decay_rate = tr.iter().map(|t| t.decay_rate).sum::<f64>() / tr.len() as f64;
            acc.wheel_receptance = self.wheel_receptance(f)?.norm();
        }
        let slab_area = self.slab_width * self.support_spacing;
        let spread = rho_c / (2.0 * std::f64::consts::PI);
        // Coarse nodes (uniform in ln f, band midpoints): the smooth track and radiation
        // factors, per unit |p|² and per load position.
        let u_coarse: Vec<f64> = (0..nf)
            .map(|i| l0 + (l1 - l0) * (i as f64 + 0.5) / nf as f64)
            .collect();
        let mut coarse: Vec<Vec<Smooth>> = Vec::with_capacity(nf);
        for &u in &u_coarse {
            let f = u.exp();
            let omega = 2.0 * std::f64::consts::PI * f;
            let w2 = omega * omega;
            let k = self.air.wavenumber(f);
            let sigma_r = rail_radiation_efficiency(k * self.rail_radius)?;
            let sigma_s = slab_radiation_efficiency(k, slab_area);
            let mut per_load = Vec::new();
            let loads = coarse.first().map(Vec::len);
            for t in self.rail_response(f, grid, weights, loads)? {
                let ts2 = t.transmissibility.norm_sqr();
                let rail_w_per_x = rho_c * sigma_r * std::f64::consts::PI * self.rail_radius * w2;
                let slab_w_per_x = rho_c * sigma_s * self.slab_width * w2 * ts2;
                let mut rec = Vec::with_capacity(nr);
                for r in receivers {
                    let dy = r.y - g.rail_y;
                    let d2_rail = dy * dy + (r.z - g.rail_z).powi(2);
                    let d2_slab = dy * dy + (r.z - g.slab_z).powi(2);
                    let (mut ir, mut is) = (0.0, 0.0);
                    for ((&x, &wt), &sh) in grid.iter().zip(weights).zip(&t.shape) {
                        for xs in [x, -x] {
                            let dx2 = (r.x - xs).powi(2);
                            ir += wt * sh / (dx2 + d2_rail);
                            is += wt * sh / (dx2 + d2_slab);
                        }
                    }
                    rec.push([spread * rail_w_per_x * ir, spread * slab_w_per_x * is]);
                }
                per_load.push(Smooth {
                    point: t.point,
                    ts2,
                    rail_power: rail_w_per_x * t.square_integral,
                    slab_power: slab_w_per_x * t.square_integral,
                    receivers: rec,
                });
            }
            coarse.push(per_load);
        }
        let loads = coarse.first().map_or(0, Vec::len);
        // Fine nodes: the coupling 1/|a_w + a_r + a_c|² and the wheel's modal terms vary on the
        // scale of the (lightly damped) wheel modes, so they are evaluated on FINE nodes per band;
        // the smooth factors are interpolated linearly in ln f between the coarse nodes (held
        // beyond the first and last). The track's a_r is evaluated exactly where it offers
        // that (`coupling_receptance`: the continuous tracks' closed form).
        let n_fine = self.coupling_frequencies_per_band;
        let mut samples = 0.0;
        let lerp = |u: f64| -> (usize, usize, f64) {
            if nf == 1 || u <= u_coarse[0] {
                return (0, 0, 0.0);
            }
            if u >= u_coarse[nf - 1] {
                return (nf - 1, nf - 1, 0.0);
            }
            let pos = (u - u_coarse[0]) / (u_coarse[1] - u_coarse[0]);
            let i = (pos.floor() as usize).min(nf - 2);
            (i, i + 1, pos - i as f64)
        };
        for q in 0..n_fine {
            let u = l0 + (l1 - l0) * (q as f64 + 0.5) / n_fine as f64;
            let f = u.exp();
            let omega = 2.0 * std::f64::consts::PI * f;
            let w2 = omega * omega;
            let aw = self.wheel_receptance(f)?;
            let (i0, i1, t) = lerp(u);
            let exact_point = self.track.coupling_receptance(f)?;
            let power = self.wheel.radiated_power(f, &self.air)?;
            let (wr, wa) = (power.radial, power.axial);
            for l in 0..loads {
                samples += 1.0;
                let (c0, c1) = (&coarse[i0][l], &coarse[i1][l]);
                let mix = |a: f64, b: f64| a + t * (b - a);
                let ar = exact_point.unwrap_or(c0.point + (c1.point - c0.point) * t);
                let p2 = contact_force(aw, ar, self.contact_receptance).norm_sqr();
                acc.force += p2;
                acc.wheel_velocity += w2 * aw.norm_sqr() * p2;
                acc.rail_velocity += w2 * ar.norm_sqr() * p2;
                acc.slab_velocity += w2 * mix(c0.ts2, c1.ts2) * ar.norm_sqr() * p2;
                let rail_power = mix(c0.rail_power, c1.rail_power) * p2;
                let slab_power = mix(c0.slab_power, c1.slab_power) * p2;
                acc.rail_power += rail_power;
                acc.slab_power += slab_power;
                acc.wheel_power_radial += wr * p2;
                acc.wheel_power_axial += wa * p2;
                acc.wheel_power += (wr + wa) * p2;
                for (ri, (r, out)) in receivers.iter().zip(acc.receivers.iter_mut()).enumerate() {
                    out[0] += mix(c0.receivers[ri][0], c1.receivers[ri][0]) * p2;
                    out[2] += mix(c0.receivers[ri][1], c1.receivers[ri][1]) * p2;
                    // The wheel as a point source at its centre, distance floored at its radius.
                    let dy = r.y - g.rail_y;
                    let dw2 = dy * dy + r.x * r.x + (r.z - g.wheel_z).powi(2);
                    out[1] += spread * (wr + wa) * p2 / dw2.max(self.wheel.radius().powi(2));
                }
                if let (Some(pb), Some(acc_pb)) = (passby, acc.passby.as_mut()) {
                    let density = pb.axles as f64 / pb.length;
                    let w_contact = [rail_power, (wr + wa) * p2, slab_power];
                    let heights = [g.rail_z, g.wheel_z, g.slab_z];
                    for side in [1.0, -1.0] {
                        let dy = pb.distance - side * g.rail_y;
                        for c in 0..3 {
                            let d = (dy * dy + (pb.height - heights[c]).powi(2)).sqrt();
                            acc_pb[c] +=
                                rho_c * density * w_contact[c] * passby_geometry(pb.length, d);
                        }
                    }
                }
            }
        }
        let inv = 1.0 / samples;
        for v in [
            &mut acc.force,
            &mut acc.wheel_velocity,
            &mut acc.rail_velocity,
            &mut acc.slab_velocity,
            &mut acc.rail_power,
            &mut acc.wheel_power,
            &mut acc.wheel_power_radial,
            &mut acc.wheel_power_axial,
            &mut acc.slab_power,
        ] {
            *v *= inv;
        }
        for r in acc.receivers.iter_mut() {
            for c in r.iter_mut() {
                *c *= inv;
            }
        }
        if let Some(pb) = acc.passby.as_mut() {
            for c in pb.iter_mut() {
                *c *= inv;
            }
        }
        Ok(acc)
    }
}

/// Frequency-smooth factors of one load position at one coarse frequency, per unit |p|².
struct Smooth {
    point: c64,
    ts2: f64,
    rail_power: f64,
    slab_power: f64,
    /// Per receiver: rail and slab mean-square pressure.
    receivers: Vec<[f64; 2]>,
}

/// Frequencies per band at which the wheel–rail coupling and the wheel's modal terms are
/// evaluated (uniform in ln f): fine enough for modal loss factors down to about 1e-4.
pub const FINE_FREQUENCIES_PER_BAND: usize = 2048;
