//! Section types of the scenario, with the seed paper's values as defaults.

use railnoise_core::BandFraction;
use serde::{Deserialize, Serialize};

use super::choices::{AcousticSolverChoice, ContactModel, RailProfile};

/// Operating condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operation {
    /// Train speed, km/h (converted to m/s internally). Seed: 350.
    pub speed_kmh: f64,
}

impl Operation {
    /// Speed in m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }
}

/// An isotropic linear-elastic material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Poisson's ratio ν, dimensionless.
    pub poisson_ratio: f64,
    /// Hysteretic loss factor η (complex modulus E(1+iη)), dimensionless.
    pub loss_factor: f64,
}

/// The wheel and its unsprung mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wheel {
    /// Wheelset type, for reports. Seed: "CRH3".
    pub kind: String,
    /// Nominal rolling diameter, m. Seed: 0.92.
    pub diameter: f64,
    /// Unsprung mass per wheel (half the wheelset's), kg. Seed: 2000 as the paper states it.
    pub unsprung_mass: f64,
    /// Static wheel load, N (for Hertz contact).
    pub static_load: f64,
    /// Wheel steel.
    pub material: Material,
}

/// The rail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rail {
    /// Profile name. Seed: "chn60".
    pub profile: RailProfile,
    /// Cross-section area, m². Seed: 7.745e-3.
    pub area: f64,
    /// Second moment of area for vertical bending, I_y, m⁴. Seed: 3.217e-5.
    pub second_moment: f64,
    /// Mass per unit length, kg/m. Seed: 60.64.
    pub mass_per_length: f64,
    /// Timoshenko shear coefficient κ, dimensionless.
    pub shear_coefficient: f64,
    /// Rail steel.
    pub material: Material,
}

/// Rail fastener (pad) parameters, per fastener.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fastener {
    /// Vertical stiffness, N/m. Seed: 6e7.
    pub stiffness: f64,
    /// Vertical viscous damping, N·s/m. Seed: 1e4 (10 kN·s/m).
    pub damping: f64,
    /// Fastener spacing, m. Seed: 0.65.
    pub spacing: f64,
    /// Number of parallel springs a fastener is spread over in the FE model.
    pub springs: u32,
}

/// One layer of the slab track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    /// Thickness, m.
    pub thickness: f64,
    /// Width across the track, m.
    pub width: f64,
    /// Material.
    pub material: Material,
}

/// The CRTS II slab track below the fasteners.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlabTrack {
    /// Number of fastener spans in the model. Seed: 8.
    pub spans: u32,
    /// Track slab. Seed: 0.20 m × 2.55 m, E 3.57e10 Pa.
    pub slab: Layer,
    /// CA mortar. Seed: 0.03 m, E 7e9 Pa.
    pub mortar: Layer,
    /// Base plate. Seed: 0.30 m × 2.95 m, E 3.65e10 Pa.
    pub base_plate: Layer,
}

/// Wheel–rail contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Contact receptance a_c, m/N, used when `model = "fixed"`. Seed: 1e-9.
    pub receptance: f64,
    /// "fixed" (the seed's constant a_c) or "hertz" (linearised Hertz stiffness).
    pub model: ContactModel,
}

/// Combined wheel–rail roughness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Roughness {
    /// Rail roughness: "iso3095-limit", "average-network", "sncf-lgv", or a CSV path.
    pub rail: String,
    /// Wheel roughness: "disc-braked", "composite-tread", "cast-iron-tread", or a CSV path.
    pub wheel: String,
}

/// The acoustic FE domain and its infinite elements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AcousticDomain {
    /// Radius of the quarter cylinder about the track centre line, m. Seed: 4.25.
    pub radius: f64,
    /// Radial order of the infinite elements on the arc. Seed: 10.
    pub infinite_element_order: u32,
    /// Element size near the wheel–rail region, m. Seed: 0.005.
    pub min_element_size: f64,
    /// Element size far from it, m. Seed: 0.05.
    pub max_element_size: f64,
    /// Target elements per wavelength at each band's upper edge. Seed: 10.
    pub elements_per_wavelength: f64,
    /// Sparse direct solver of the FE chain's air systems: "faer" (default), "mumps" or
    /// "mumps-out-of-core" (both need a build with `--features mumps`).
    #[serde(default, skip_serializing_if = "AcousticSolverChoice::is_default")]
    pub solver: AcousticSolverChoice,
    /// The FE chain's radiation model: "3d" (default) or "2.5d".
    #[serde(default, skip_serializing_if = "super::RadiationChoice::is_three_d")]
    pub radiation: super::RadiationChoice,
    /// The FE chain's structure–air coupling: "one-way" (default) or "strong" (the
    /// partitioned fixed point of eq. 2, with the one-way levels beside it; the 3-D air and
    /// the finite track only).
    #[serde(default, skip_serializing_if = "super::CouplingChoice::is_one_way")]
    pub coupling: super::CouplingChoice,
}

/// Large-eddy simulation of the near-field flow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Les {
    /// Inlet velocity, km/h. Seed: 350.
    pub inlet_speed_kmh: f64,
    /// Smagorinsky coefficient C_s, dimensionless. Seed: 0.1.
    pub smagorinsky: f64,
    /// Time step, s. Seed: 1e-4.
    pub dt: f64,
    /// Start-up steps discarded before recording. Seed: 500.
    pub startup_steps: u32,
    /// Recorded steps. Seed: 10 000.
    pub recorded_steps: u32,
    /// Highest frequency of the aerodynamic source, Hz. Seed: 5000.
    pub top_frequency: f64,
    /// Box, grid and outputs of the LES (`[les.grid]`; all fields have defaults).
    #[serde(default)]
    pub grid: super::LesGrid,
}

/// Frequency bands of the results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bands {
    /// Lowest band's nominal centre, Hz. Seed: 100.
    pub from_hz: f64,
    /// Highest band's nominal centre, Hz. Seed: 5000.
    pub to_hz: f64,
    /// "third" or "octave".
    pub fraction: BandFraction,
}

impl Bands {
    /// The band set these settings select.
    pub fn band_set(&self) -> Result<railnoise_core::BandSet, railnoise_core::CoreError> {
        railnoise_core::BandSet::from_range(self.fraction, self.from_hz, self.to_hz)
    }
}

fn steel(e: f64, rho: f64, eta: f64) -> Material {
    Material {
        youngs_modulus: e,
        density: rho,
        poisson_ratio: 0.3,
        loss_factor: eta,
    }
}

fn concrete(e: f64, rho: f64, eta: f64) -> Material {
    Material {
        youngs_modulus: e,
        density: rho,
        poisson_ratio: 0.2,
        loss_factor: eta,
    }
}

impl crate::Scenario {
    /// The seed scenario: the paper's 350 km/h case on a CRTS II slab track.
    ///
    /// Loss factors are not given by the paper; typical values are used
    /// (steel 1e-4 for the wheel, 0.02 for the rail including its damping
    /// treatment, concrete 0.02, mortar 0.1).
    pub fn seed() -> crate::Scenario {
        crate::Scenario {
            title: "Seed: CRH3 wheel on CHN60 / CRTS II slab track, 350 km/h".into(),
            operation: Operation { speed_kmh: 350.0 },
            wheel: Wheel {
                kind: "CRH3".into(),
                diameter: 0.92,
                unsprung_mass: 2000.0,
                static_load: 70e3,
                material: steel(2.06e11, 7830.0, 1e-4),
            },
            rail: Rail {
                profile: RailProfile::Chn60,
                area: 7.745e-3,
                second_moment: 3.217e-5,
                mass_per_length: 60.64,
                shear_coefficient: 0.4,
                material: steel(2.1e11, 7850.0, 0.02),
            },
            fastener: Fastener {
                stiffness: 6e7,
                damping: 1e4,
                spacing: 0.65,
                springs: 4,
            },
            slab_track: SlabTrack {
                spans: 8,
                slab: Layer {
                    thickness: 0.20,
                    width: 2.55,
                    material: concrete(3.57e10, 2500.0, 0.02),
                },
                mortar: Layer {
                    thickness: 0.03,
                    width: 2.55,
                    material: concrete(7e9, 1800.0, 0.1),
                },
                base_plate: Layer {
                    thickness: 0.30,
                    width: 2.95,
                    material: concrete(3.65e10, 2500.0, 0.02),
                },
            },
            contact: Contact {
                receptance: 1e-9,
                model: ContactModel::Fixed,
            },
            roughness: Roughness {
                rail: "iso3095-limit".into(),
                wheel: "disc-braked".into(),
            },
            air: railnoise_core::Air::default(),
            acoustic_domain: AcousticDomain {
                radius: 4.25,
                infinite_element_order: 10,
                min_element_size: 0.005,
                max_element_size: 0.05,
                elements_per_wavelength: 10.0,
                solver: AcousticSolverChoice::Faer,
                radiation: Default::default(),
                coupling: Default::default(),
            },
            les: Les {
                inlet_speed_kmh: 350.0,
                smagorinsky: 0.1,
                dt: 1e-4,
                startup_steps: 500,
                recorded_steps: 10_000,
                top_frequency: 5000.0,
                grid: super::LesGrid::default(),
            },
            bands: Bands {
                from_hz: 100.0,
                to_hz: 5000.0,
                fraction: BandFraction::Third,
            },
            receivers: railnoise_core::ReceiverSet::seed(),
            rolling: super::Rolling::seed(),
            model: super::ModelChoice::default(),
            track: super::Track::default(),
            aero: super::Aero::default(),
        }
    }

    /// The seed's full chain, `railnoise run`'s default on the built-in scenario (no scenario
    /// file, no `--model`): the FE rolling chain with the 2.5D track and axisymmetric wheel
    /// radiation to 5 kHz (`model = "fe"`, `acoustic_domain.radiation = "2.5d"`) and the
    /// aerodynamic stage (`aero.enabled`: LES → Lighthill, propagated by the image integral,
    /// `aero.acoustics = "image-integral"`: free along the track like the 2.5D radiation),
    /// summed by energy at the receivers.
    pub fn with_full_chain(mut self) -> crate::Scenario {
        self.model = super::ModelChoice::Fe;
        self.acoustic_domain.radiation = super::RadiationChoice::TwoPointFiveD;
        self.aero.enabled = true;
        self.aero.acoustics = super::AeroAcousticsChoice::ImageIntegral;
        self
    }
}
