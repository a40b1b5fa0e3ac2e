//! # railnoise-rolling: the TWINS-style analytic rolling-noise path
//!
//! Roughness excites the wheel–rail contact; the force
//! `p = R / (a_w + a_r + a_c)` (the seed's eq. 1) drives the wheel, the rail and (through the
//! rail pads) the slab, whose vibration radiates sound. This crate computes every step in
//! closed form, per 1/3-octave band, in milliseconds. It depends only on `railnoise-core`.
//!
//! ## Conventions
//!
//! * Time dependence **e^{+iωt}**; a harmonic quantity is `Re{X e^{iωt}}`; receptance
//!   a = u/F (m/N), mobility iωa. Hysteretic damping E(1 + iη); viscous damping adds iωc.
//!   Waves on the rail go as e^{λx} with Re λ < 0 away from the load (a propagating wave
//!   e^{−ikx}, Re k > 0, Im k < 0).
//! * SI units; speeds in m/s inside the crate (the scenario converts from km/h).
//! * Levels: roughness dB re 1 µm, sound power dB re 1 pW, pressure dB re 20 µPa, velocity
//!   dB re 1e-9 m/s (see `railnoise-core`).
//!
//! ## 1. Roughness ([`roughness`])
//!
//! Spectra are tables on base-10 1/3-octave wavelength bands λ_w = 10^{w/10} m. Built in:
//! the CNOSSOS-EU tables (Directive (EU) 2015/996 Annex II as amended by (EU) 2021/1226;
//! transcribed from NoiseModelling and phonometry, see `crates/railnoise-rolling/data/cnossos/README.md`): rail
//! `iso3095-limit`, `average-network`, `sncf-lgv`; wheel `cast-iron-tread`, `composite-tread`,
//! `disc-braked`; contact filters A3. User spectra come from a CSV `wavelength_m,level_db`
//! (errors name the file and line) or from (wavelength, level) pairs. Wheel and rail add by
//! energy, [`roughness::energy_sum`]; where one table ends, its end value is held.
//!
//! **Wavelength → frequency** at speed v by f = v/λ ([`roughness::to_frequency_bands`]):
//! the default [`BandConversion::BandOverlap`] spreads each wavelength band's mean square
//! uniformly over its band in lg λ and gives each frequency band the overlapping share,
//! which conserves roughness energy exactly (tested). The alternatives are the rules of the
//! open CNOSSOS implementations: [`BandConversion::EnergyLogInterpolation`] (NoiseModelling:
//! energy linear in lg f) and [`BandConversion::LevelLinearInterpolation`] (phonometry: dB
//! linear in λ). All agree exactly when v/1000 m/s is a power of 10^{1/10}. On base-10
//! 1/3-octave grids the band overlap and NoiseModelling's rule are the same formula,
//! (1 − t)E_w + tE_{w+1} with t the fractional band offset (so NoiseModelling's rule conserves
//! energy too); phonometry's differs by up to ~1 dB per band on the CNOSSOS roughness (more where
//! a contact filter falls steeply). Bands beyond the table hold the end value with a
//! `tracing::warn!`; v ≤ 0 is [`RollingError::NonPositiveSpeed`].
//!
//! **Long-wave track irregularity** ([`irregularity`]): the German low- and high-disturbance
//! vertical profile spectra S_v(Ω) = A_v Ω_c²/((Ω² + Ω_r²)(Ω² + Ω_c²)) (A_v = 4.032e-7 /
//! 1.080e-6 m·rad, Ω_c = 0.8246 rad/m, Ω_r = 0.0206 rad/m; Zhai, *Vehicle–Track Coupled
//! Dynamics*, 2020; ORE/ERRI B176; `shared/reference/irregularity/`), read as **one-sided**
//! (two-sided would be +3 dB), integrated exactly over each base-10 wavelength band and given
//! in dB re 1 µm on the bands 5.01 m … 0.316 m; [`irregularity::with_irregularity`] adds them by
//! energy to an acoustic table (which holds its 2 m end value above 2 m; the irregularity adds
//! nothing below 0.316 m). At 350 km/h the 5 m band reaches 20 Hz.
//!
//! ## 2. Contact ([`contact`])
//!
//! Hertz theory after Johnson, *Contact Mechanics* (1985) §4.2: relative curvatures
//! A = ½(1/R_wheel) along x, B = ½(1/R'_wheel + 1/R'_rail) across; the eccentricity e solves
//! B/A = [(a/b)²E(e) − K(e)]/[K(e) − E(e)]; then a³ = 3P[K − E]/(2πE*e²A), b = a√(1 − e²),
//! approach δ = 3PK/(2πaE*), linearised stiffness k_H = 3P/(2δ) and contact receptance
//! a_c = 1/k_H. The seed's fixed a_c = 1e-9 m/N is [`ContactReceptance::Fixed`].
//!
//! The **contact filter** either comes from the CNOSSOS A3 tables or is computed from the
//! patch semi-axis a along x: roughness fully correlated across the patch, averaged with
//! the chord weight √(1 − x²/a²), gives |H(ka)|² = [2J₁(ka)/(ka)]² (Remington, JASA 81,
//! 1987; Thompson, *Railway Noise and Vibration*, 2009, §5.6), averaged over each
//! wavelength band.
//!
//! ## 3. Track and wheel receptances ([`track`], [`wheel`])
//!
//! * Euler–Bernoulli rail on a continuous support of dynamic stiffness s(ω) per metre:
//!   EI* w'''' − mω²w + s w = Fδ(x), k⁴ = (mω² − s)/EI*, and
//!   w(x) = −i/(4EI*k³)·(e^{−ik|x|} − i e^{−k|x|}) F.
//! * Timoshenko rail: `κGA*(w'' − ψ') + (mω² − s)w + Fδ = 0`, `EI*ψ'' + κGA*(w' − ψ) + ρIω²ψ = 0`,
//!   so λ⁴ + [ρIω²/EI* + (mω² − s)/κGA*]λ² − (mω² − s)(κGA* − ρIω²)/(κGA* EI*) = 0; the two
//!   decaying roots satisfy ψ(0) = 0 and the shear jump κGA*(w' − ψ)(0⁺) = −F/2.
//! * Supports: one layer s = k_p(1 + iη_p) + iωc_p; two layers
//!   s = k_p(k_f − m_sω²)/(k_p + k_f − m_sω²). Continuous values per metre, discrete per support.
//! * Discrete supports: the free Timoshenko rail's Green's function G(x) superposed over
//!   N supports, (I + G K) w_s = G_F, an N×N complex solve per frequency (O(N³); N ≈ 100 takes
//!   about a millisecond). Beyond the supported length the rail continues free.
//! * Decay rate: 20 lg(e)·min(−Re λ) for continuous models, and the EN 15461 estimator
//!   DR = 10 lg(e)/Σ(|A(x_n)|²/|A(x_0)|²)Δx_n over a 29-point grid ([`track::en15461_decay_rate`]).
//! * Pinned–pinned frequency: the simply supported Timoshenko span ([`track::pinned_pinned_frequency`]).
//! * Wheel: a_w = −1/(Mω²) + Σ_n 1/(m_n(ω_n²(1 + iη_n) − ω²)) with the rigid unsprung mass M
//!   and modes of modal mass m_n at the contact ([`wheel::ModalWheel`]). Named sets
//!   ([`wheel::WheelModalSet`]): `fe-seed` (default), the seed's FE wheel's modes below 6 kHz
//!   with m_n = 1/φ_n(c)² of the mass-normalised shapes (degenerate pairs merged), radiating
//!   modal masses m_rad = β_n S_family/∫ψ_n² dS from the FE surface, family and nodal
//!   diameters from the shapes (`railnoise::wheel_modes`; the table
//!   `crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv` is committed, so no FE solve is needed);
//!   `illustrative-920mm`, [`wheel::ModalWheel::default_920mm`], a literature-pattern set, not
//!   CRH3 data.
//!
//! ## 4. Force, response and radiation ([`model`], [`radiation`])
//!
//! Per frequency p/R = 1/(a_w + a_r + a_c), v_w = iωa_w p, v_r = iωa_r p, slab
//! v_s = iω T(ω) w_r with T = k_p/(k_p + k_f − m_sω²). Band values are means, uniform in
//! ln f, of mean squares **per unit mean-square roughness**: the coupling 1/|a_w + a_r + a_c|²
//! and the wheel's modal terms on `coupling_frequencies_per_band` (2048) frequencies, which
//! resolves wheel modes with loss factors down to ~1e-4 (tested for convergence), and the
//! smooth track and radiation factors on `frequencies_per_band` frequencies, interpolated
//! linearly in ln f between them, so a roughness level L_R (dB re 1 µm) gives L_X = L_R + 10 lg(T_X·10⁻¹²/X₀²):
//! the transfer functions can be reused with any roughness.
//!
//! Sound power (TWINS-style, W = ρc σ S ⟨v²⟩):
//! * rail: W = ρc σ_r πa ∫ v_rms²(x) dx, σ_r of a transversely oscillating cylinder of
//!   equivalent radius a, 2/(πka|H₁′(ka)|²) (Junger & Feit; Thompson 2009 §6.4); ∫|w|²dx in
//!   closed form for continuous tracks;
//! * slab: W = ρc σ_s b ∫ v_s,rms² dx with σ_s of a baffled piston of the slab area per support
//!   (TWINS's sleeper model applied to the slab);
//! * wheel: W = Σ_n ρc σ_n S_n β_n (m_n/m_rad,n) |v_c,n|²/2, per nodal-diameter family:
//!   σ_n = x^p/(1 + x^p), x = kR/n_t, p = 2n + 4 (axial, unbaffled disc, Thompson & Jones
//!   JSV 253, 2002) or 2n + 1 (radial), S_n the faces or the tread, β_n = ½ for n ≥ 1.
//!
//! Sound pressure at receivers: rail and slab as incoherent line sources with the
//! computed |v(x)|² distribution, the wheel as a point source at its centre (distance
//! floored at the wheel radius), all with hemispherical spreading p² = ρcW/(2πr²) over a
//! rigid ground. The ISO 3095 pass-by L_pAeq,Tp: axles spread uniformly over the train
//! length L, both rails, averaged over T_p = L/v in closed form ([`radiation::passby_geometry`]).
//!
//! ## The wheel and track seam ([`response`])
//!
//! [`RollingModel`] holds `wheel: Box<dyn WheelResponse>` and `track: Box<dyn TrackResponse>`.
//! Both traits extend `railnoise_core::Receptance` (a(f), m/N, e^{+iωt}: all the contact force
//! [`contact_force`] needs) with exactly what the radiation above uses:
//! * [`WheelResponse`]: `radius()` (the point source's distance floor) and
//!   `radiated_power(f, air)`, the sound power per unit mean-square contact force, W/N², by
//!   mode family ([`WheelPower`]), evaluated at every coupling frequency;
//! * [`TrackResponse`]: `rail_response(f, x, weights)`, per load position a [`RailResponse`]
//!   (point receptance, |w(x)/F|² on the rail grid x ≥ 0, ∫|w/F|² dx, slab transmissibility T,
//!   decay rate), evaluated at `frequencies_per_band` frequencies; and
//!   `coupling_receptance(f)`, the point receptance at the coupling frequencies where it is
//!   cheap (the continuous tracks' closed form), else `None` and the model interpolates.
//!
//! [`ModalWheel`], [`ContinuousTrack`] and [`DiscreteTrack`] implement them; a user type (an
//! FE wheel with its own radiation, a measured track) implements the same two traits and
//! drives the model unchanged (tested with a wrapper that scales the wheel receptance). The
//! model checks what a user track returns (at least one load position, the same number at
//! every frequency, one shape value per grid node) and reports
//! [`RollingError::OutOfRange`] naming the track otherwise. [`RollingModel::contact_pair`]
//! lends the two bodies as a [`ContactPair`] (the receptance half alone, as FE tables give it).
//!
//! ## 5. CNOSSOS-EU emission mode ([`cnossos`])
//!
//! L_R,TOT = 10 lg(10^{L_r,TR/10} + 10^{L_r,VEH/10}) + A₃ on wavelength bands, converted to
//! frequency bands, then L_W,tr = L_R,TOT + L_H,TR + 10 lg N_a and L_W,veh = L_R,TOT + L_H,VEH
//! + 10 lg N_a with Tables G-3a/G-3b, exactly as tabulated (tested).
//!
//! ## Cost
//!
//! Continuous tracks: O(bands × frequencies_per_band × (modes + grid nodes × receivers)),
//! bands in parallel (rayon); the seed (18 bands × 8 track frequencies × 2048 coupling
//! frequencies, 36 receivers, pass-by) takes about 0.2 s of CPU in the dev profile. Discrete
//! tracks add one O(N³) solve per
//! frequency and load position and O(N) per grid node (~1400 nodes): with N = 101 about 10 ms
//! per frequency, so use few `frequencies_per_band` with them. Benchmarks:
//! `cargo bench -p railnoise-benches --bench rolling`.
//!
//! ## Current limitations
//!
//! * Vertical dynamics only: no lateral wheel/rail receptances or cross terms, so the
//!   wheel's axial modes are excited only through their (assumed) vertical modal mass; TWINS
//!   also uses the lateral force, so the wheel component is likely underestimated.
//! * The default wheel modes come from the seed's FE wheel (40 mm hex20, bore tied to the
//!   axle point mass; its own mesh convergence is not checked here), with one loss factor (the
//!   wheel material's) for every mode; mode families and nodal diameters are identified
//!   automatically (dominant surface motion, dominant rim harmonic), nodal circles not at all.
//!   With it the rail carries 48 % of the A-weighted rolling sound power at 350 km/h against the
//!   seed's 73–74 % (the illustrative set: 37 %). The set ends at 6 kHz and has no residual
//!   term: against the FE point receptance (`railnoise receptance wheel`) it misses an almost
//!   frequency-independent compliance of 2.65e-10 m/N (100 Hz–5 kHz), the modes above 6 kHz
//!   and the local compliance of the FE's nodal point load, so between modes its |a_w| is
//!   lower than the FE's. No rotating-wheel (split mode) or axle
//!   coupling; the rigid-body wheel motion does not radiate.
//! * The track irregularity spectra are literature classes (German low/high disturbance), not
//!   measurements of a Chinese slab line; their one-sided reading is an assumption (±3 dB).
//! * Radiation efficiencies are analytic approximations (cylinder, piston, multipole
//!   interpolation), not BEM; no ground reflection effect on the rail's dipole, no
//!   directivity, no shielding by the vehicle body, no air absorption.
//! * The EN 15461 response grid ([`track::en15461_positions`]) follows the standard's
//!   pattern but could not be checked against the standard's table here.
//! * The slab is a rigid mass on the CA-mortar spring (two-layer model), not a plate.
//! * Discrete tracks are O(N³) per frequency (no Toeplitz/periodic-structure solver), and
//!   the moving load is approximated by the energy average of two load positions.
//! * Band averages assume a roughness spectrum flat in ln f within each band; wheel modes
//!   with loss factors well below 1e-4 need a larger `coupling_frequencies_per_band`.
//!   For discrete tracks the rail receptance between coarse frequencies is interpolated.
//! * The wheel and track seam is vertical and per unit force: a [`TrackResponse`]'s rail
//!   vibration is taken symmetric about the load (nodes x ≥ 0 only), and the wheel's radiation
//!   is a power per unit mean-square force, so a user model cannot add coherence between the
//!   wheel and the rail or a directivity.
//! * Only rolling noise: no traction, aerodynamic or impact noise in the pass-by level.

pub mod cnossos;
pub mod contact;
mod error;
pub mod irregularity;
mod linalg;
pub mod model;
pub mod radiation;
pub mod response;
pub mod roughness;
pub mod track;
pub mod wheel;

pub use contact::{contact_force, hertz, ContactPair, ContactReceptance, HertzContact, HertzInput};
pub use error::{Result, RollingError};
pub use irregularity::TrackIrregularity;
pub use model::{BandTransfer, RollingModel};
pub use radiation::{PassBy, SourceGeometry};
pub use response::{RailResponse, TrackResponse, WheelPower, WheelResponse};
pub use roughness::{BandConversion, FrequencyRoughness, TableRoughness};
pub use track::{
    BeamTheory, ContinuousTrack, DiscreteTrack, Elastic, LoadPosition, RailBeam, Support,
};
pub use wheel::{ModalWheel, ModeFamily, WheelModalSet, WheelMode};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
