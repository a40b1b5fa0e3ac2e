//! The seam between the bodies and the rolling model: what the force and the radiation need
//! from a wheel and from a track, beyond the point receptance.
//!
//! [`RollingModel`](crate::RollingModel) holds `Box<dyn WheelResponse>` and
//! `Box<dyn TrackResponse>`. Both traits extend [`Receptance`] (the contact force
//! `p = R/(a_w + a_r + a_c)` needs only that) with the per-unit-force quantities the sound
//! power needs: the wheel's radiated power, the rail's vibration along the track, the slab's
//! transmissibility and the decay rate. The analytic models ([`ModalWheel`],
//! [`ContinuousTrack`], [`DiscreteTrack`]) implement them here; a user or FE model that
//! supplies the same quantities plugs in alike.

use railnoise_core::{c64, Air, Receptance};

use crate::error::Result;
use crate::radiation::wheel_radiation_efficiency;
use crate::track::{
    en15461_decay_rate, en15461_positions, ContinuousTrack, DiscreteTrack, LoadPosition,
};
use crate::wheel::{ModalWheel, ModeFamily};

/// Sound power of the wheel per unit mean-square contact force, W/N², by mode family.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelPower {
    /// The radial (in-plane) modes, radiating from the tread.
    pub radial: f64,
    /// The axial (out-of-plane) modes, radiating from the web and rim faces.
    pub axial: f64,
}

/// A wheel as the rolling model sees it: its point receptance a_w at the contact
/// ([`Receptance`]) and the sound power it radiates per unit contact force.
pub trait WheelResponse: Receptance {
    /// Wheel radius, m: the wheel radiates as a point source at its centre, with the
    /// receiver distance floored at this radius.
    fn radius(&self) -> f64;

    /// Sound power radiated per unit mean-square vertical contact force at `frequency_hz`
    /// in `air`, W/N², by mode family. Evaluated at every coupling frequency (2048 per band
    /// by default), so it should be cheap.
    fn radiated_power(&self, frequency_hz: f64, air: &Air) -> Result<WheelPower>;
}

/// The rail's response to a unit vertical force at the contact, at one frequency and one
/// load position: what the rail and slab radiation and the reported decay rate need.
#[derive(Debug, Clone, PartialEq)]
pub struct RailResponse {
    /// Point receptance a_r at the load, m/N.
    pub point: c64,
    /// |w(x)/F|² at the rail grid's nodes x ≥ 0 (the response is taken symmetric in x), m²/N².
    pub shape: Vec<f64>,
    /// ∫|w(x)/F|² dx over the whole rail, m³/N².
    pub square_integral: f64,
    /// Slab displacement over rail displacement T(ω) below the load.
    pub transmissibility: c64,
    /// Track decay rate, dB/m.
    pub decay_rate: f64,
}

/// A track as the rolling model sees it: the rail's point receptance a_r at the contact
/// ([`Receptance`]) and its vibration along the rail.
pub trait TrackResponse: Receptance {
    /// The rail's response at `frequency_hz` for each load position the model averages by
    /// energy (one for a continuously supported rail, above a support and at mid-span for a
    /// discretely supported one). `x` are the nodes (x ≥ 0) at which `shape` is wanted and
    /// `weights` their trapezoid weights (as many), for tracks that integrate |w|² numerically.
    /// Evaluated at `frequencies_per_band` frequencies per band.
    fn rail_response(
        &self,
        frequency_hz: f64,
        x: &[f64],
        weights: &[f64],
    ) -> Result<Vec<RailResponse>>;

    /// The point receptance at a coupling frequency (2048 per band by default) when it is
    /// cheap to evaluate exactly; then it replaces, for every load position, the
    /// interpolation in ln f of the [`RailResponse::point`] values. `None` (the default):
    /// interpolate.
    fn coupling_receptance(&self, _frequency_hz: f64) -> Result<Option<c64>> {
        Ok(None)
    }
}

impl WheelResponse for ModalWheel {
    fn radius(&self) -> f64 {
        self.radius
    }

    /// W = Σ_n ρc σ_n S_n β_n (m_n/m_rad,n) ω² |a_n|², with σ_n of
    /// [`wheel_radiation_efficiency`], S_n the family's radiating area and β_n = ½ for
    /// n ≥ 1 nodal diameters.
    fn radiated_power(&self, frequency_hz: f64, air: &Air) -> Result<WheelPower> {
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let w2 = omega * omega;
        let k = air.wavenumber(frequency_hz);
        let rho_c = air.impedance();
        let mut power = WheelPower::default();
        for m in &self.modes {
            let an = ModalWheel::mode_receptance(m, omega).norm_sqr();
            let sigma = wheel_radiation_efficiency(m.family, m.nodal_diameters, k * self.radius);
            let beta = if m.nodal_diameters == 0 { 1.0 } else { 0.5 };
            let ratio = m.modal_mass / m.radiating_modal_mass;
            let w = rho_c * sigma * self.radiating_area(m.family) * beta * ratio * w2 * an;
            match m.family {
                ModeFamily::Radial => power.radial += w,
                ModeFamily::Axial => power.axial += w,
            }
        }
        Ok(power)
    }
}

impl TrackResponse for ContinuousTrack {
    /// One load position; the closed-form waves give the shape and ∫|w|² dx exactly.
    fn rail_response(
        &self,
        frequency_hz: f64,
        x: &[f64],
        _weights: &[f64],
    ) -> Result<Vec<RailResponse>> {
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let waves = self.waves(frequency_hz)?;
        Ok(vec![RailResponse {
            point: waves.at(0.0),
            shape: x.iter().map(|&x| waves.at(x).norm_sqr()).collect(),
            square_integral: waves.square_integral(),
            transmissibility: self.support.transmissibility(omega),
            decay_rate: waves.decay_rate(),
        }])
    }

    fn coupling_receptance(&self, frequency_hz: f64) -> Result<Option<c64>> {
        Ok(Some(self.waves(frequency_hz)?.at(0.0)))
    }
}

impl TrackResponse for DiscreteTrack {
    /// The load above a support and at mid-span (the moving load's energy average); ∫|w|² dx
    /// by the trapezoid rule on x ≥ 0, doubled; the EN 15461 decay rate.
    fn rail_response(
        &self,
        frequency_hz: f64,
        x: &[f64],
        weights: &[f64],
    ) -> Result<Vec<RailResponse>> {
        let mut out = Vec::with_capacity(2);
        for load in [LoadPosition::AboveSupport, LoadPosition::MidSpan] {
            let mut at_load = self.clone();
            at_load.load = load;
            let sol = at_load.solve(frequency_hz)?;
            let shape: Vec<f64> = x.iter().map(|&x| sol.at(x).norm_sqr()).collect();
            // The response is nearly symmetric; integrate x ≥ 0 and double.
            let integral = 2.0 * shape.iter().zip(weights).map(|(s, w)| s * w).sum::<f64>();
            let points = en15461_positions(self.spacing);
            let a: Vec<c64> = points.iter().map(|&x| sol.at(x)).collect();
            out.push(RailResponse {
                point: sol.at(0.0),
                shape,
                square_integral: integral,
                transmissibility: sol.transmissibility,
                decay_rate: en15461_decay_rate(&points, &a),
            });
        }
        Ok(out)
    }
}
