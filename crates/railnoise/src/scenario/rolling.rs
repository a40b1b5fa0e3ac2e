//! The `[rolling]` section: settings of the analytic (TWINS-style) rolling-noise path that the
//! other sections (`operation`, `wheel`, `rail`, `fastener`, `slab_track`, `contact`,
//! `roughness`, `bands`, `receivers`) do not already hold.

use railnoise_rolling::{BandConversion, WheelModalSet, WheelMode};
use serde::{Deserialize, Serialize};

use super::choices::{
    CnossosContactFilter, CnossosTrack, CnossosWheel, ContactFilterChoice, TrackModelChoice,
};

/// A roughness spectrum given in the scenario; name it in `roughness.rail` or `roughness.wheel`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughnessTable {
    /// The name `roughness.rail` / `roughness.wheel` refer to.
    pub name: String,
    /// 1/3-octave band centre wavelengths, m.
    pub wavelengths_m: Vec<f64>,
    /// Levels, dB re 1 µm.
    pub levels_db: Vec<f64>,
}

/// The ISO 3095 pass-by and the train.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassBySettings {
    /// Microphone distance from the track centre line, m. ISO 3095: 7.5.
    pub distance: f64,
    /// Microphone height above the rail top, m. ISO 3095: 1.2.
    pub height: f64,
    /// Number of axles of the train. Seed: 32 (an 8-car EMU).
    pub axles: u32,
    /// Train length, m. Seed: 200.
    pub train_length: f64,
}

/// Settings of the analytic rolling path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rolling {
    /// Track model: "euler-bernoulli-continuous", "timoshenko-continuous" or "timoshenko-discrete".
    pub track_model: TrackModelChoice,
    /// Number of supports of the discrete model.
    pub discrete_supports: u32,
    /// Frequencies per band (uniform in lg f) at which the track and radiation factors are
    /// evaluated; the wheel–rail coupling is resolved on 2048 frequencies per band regardless.
    pub frequencies_per_band: u32,
    /// Wavelength → frequency rule: "band-overlap", "energy-log-interpolation" or
    /// "level-linear-interpolation".
    pub band_conversion: BandConversion,
    /// Contact filter: "analytic" (from the Hertz patch), "none", or a CNOSSOS A3 table
    /// ("50kN-360mm", "50kN-680mm", "25kN-920mm", "50kN-920mm", "100kN-920mm").
    pub contact_filter: ContactFilterChoice,
    /// Rail head (crown) transverse radius, m. Seed: 0.3 (CHN60).
    pub rail_head_radius: f64,
    /// Wheel tread transverse curvature, 1/m (0 = flat/conical tread, < 0 concave).
    pub wheel_transverse_curvature: f64,
    /// Equivalent radius of the rail as a radiating cylinder, m. Seed: 0.088 (half the 176 mm
    /// CHN60 height).
    pub rail_radiating_radius: f64,
    /// Lateral position of the rail from the track centre line, m. Seed: 0.75.
    pub rail_lateral_position: f64,
    /// Height of the rail's radiating centre above the rail top, m. Seed: −0.09.
    pub rail_radiating_height: f64,
    /// Height of the slab surface above the rail top, m. Seed: −0.2.
    pub slab_surface_height: f64,
    /// Wheel tread width, m. Seed: 0.135.
    pub wheel_tread_width: f64,
    /// Wheel hub radius, m. Seed: 0.12.
    pub wheel_hub_radius: f64,
    /// Named wheel modal set, used when `wheel_modes` is empty: "fe-seed" (the seed's FE
    /// wheel, `crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv`) or "illustrative-920mm" (literature
    /// pattern, not CRH3 data). Seed: "fe-seed".
    #[serde(default)]
    pub wheel_modal_set: WheelModalSet,
    /// Wheel modes at the contact point; when given, they replace `wheel_modal_set`. Seed: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheel_modes: Vec<WheelMode>,
    /// CNOSSOS-EU track transfer for the comparison: "monoblock-soft", "monoblock-medium",
    /// "monoblock-hard", "biblock-soft", "biblock-medium", "biblock-hard", "wood", "direct-fastening".
    pub cnossos_track: CnossosTrack,
    /// CNOSSOS-EU wheel transfer: "920mm", "840mm", "680mm", "1200mm".
    pub cnossos_wheel: CnossosWheel,
    /// CNOSSOS-EU contact filter A3 for the comparison.
    pub cnossos_contact_filter: CnossosContactFilter,
    /// The ISO 3095 pass-by.
    pub passby: PassBySettings,
    /// Roughness spectra given in the scenario.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub roughness_tables: Vec<RoughnessTable>,
}

impl Rolling {
    /// The seed's settings.
    pub fn seed() -> Rolling {
        Rolling {
            track_model: TrackModelChoice::TimoshenkoContinuous,
            discrete_supports: 101,
            frequencies_per_band: 8,
            band_conversion: BandConversion::BandOverlap,
            contact_filter: ContactFilterChoice::Analytic,
            rail_head_radius: 0.3,
            wheel_transverse_curvature: 0.0,
            rail_radiating_radius: 0.088,
            rail_lateral_position: 0.75,
            rail_radiating_height: -0.09,
            slab_surface_height: -0.2,
            wheel_tread_width: 0.135,
            wheel_hub_radius: 0.12,
            wheel_modal_set: WheelModalSet::FeSeed,
            wheel_modes: vec![],
            cnossos_track: CnossosTrack::try_from("monoblock-soft")
                .unwrap_or_else(|e| panic!("{e}")),
            cnossos_wheel: CnossosWheel::try_from("920mm").unwrap_or_else(|e| panic!("{e}")),
            cnossos_contact_filter: CnossosContactFilter::try_from("50kN-920mm")
                .unwrap_or_else(|e| panic!("{e}")),
            passby: PassBySettings {
                distance: 7.5,
                height: 1.2,
                axles: 32,
                train_length: 200.0,
            },
            roughness_tables: vec![],
        }
    }
}

impl Rolling {
    /// The wheel modes used: `wheel_modes` when given, else those of `wheel_modal_set`.
    pub fn resolved_wheel_modes(&self) -> Result<Vec<WheelMode>, railnoise_rolling::RollingError> {
        if self.wheel_modes.is_empty() {
            self.wheel_modal_set.modes()
        } else {
            Ok(self.wheel_modes.clone())
        }
    }
}

impl Rolling {
    /// Range checks; errors name the TOML key.
    pub(super) fn check(&self, s: &crate::Scenario) -> Result<(), crate::ScenarioError> {
        use super::validate::{positive, range};
        use railnoise_rolling::roughness::{RAIL_ROUGHNESS_NAMES, WHEEL_ROUGHNESS_NAMES};
        let names =
            |t: &[(&'static str, &'static str)]| t.iter().map(|(n, _)| *n).collect::<Vec<_>>();
        range(
            "rolling.discrete_supports",
            self.discrete_supports as f64,
            2.0,
            1000.0,
        )?;
        range(
            "rolling.frequencies_per_band",
            self.frequencies_per_band as f64,
            1.0,
            512.0,
        )?;
        positive("rolling.rail_head_radius", self.rail_head_radius, 100.0)?;
        range(
            "rolling.wheel_transverse_curvature",
            self.wheel_transverse_curvature,
            -0.99 / self.rail_head_radius,
            100.0,
        )?;
        positive(
            "rolling.rail_radiating_radius",
            self.rail_radiating_radius,
            1.0,
        )?;
        range(
            "rolling.rail_lateral_position",
            self.rail_lateral_position,
            -10.0,
            10.0,
        )?;
        range(
            "rolling.rail_radiating_height",
            self.rail_radiating_height,
            -2.0,
            0.0,
        )?;
        range(
            "rolling.slab_surface_height",
            self.slab_surface_height,
            -5.0,
            0.0,
        )?;
        positive("rolling.wheel_tread_width", self.wheel_tread_width, 1.0)?;
        range(
            "rolling.wheel_hub_radius",
            self.wheel_hub_radius,
            0.0,
            0.99 * s.wheel.diameter / 2.0,
        )?;
        for (i, m) in self.wheel_modes.iter().enumerate() {
            let k = |f: &str| format!("rolling.wheel_modes[{i}].{f}");
            positive(&k("frequency_hz"), m.frequency_hz, 1e5)?;
            positive(&k("modal_mass"), m.modal_mass, 1e8)?;
            positive(&k("radiating_modal_mass"), m.radiating_modal_mass, 1e8)?;
            range(&k("loss_factor"), m.loss_factor, 0.0, 2.0)?;
            range(&k("nodal_diameters"), m.nodal_diameters as f64, 0.0, 50.0)?;
        }
        let p = &self.passby;
        positive("rolling.passby.distance", p.distance, 1000.0)?;
        range("rolling.passby.height", p.height, -10.0, 100.0)?;
        range("rolling.passby.axles", p.axles as f64, 1.0, 1000.0)?;
        positive("rolling.passby.train_length", p.train_length, 5000.0)?;
        for (i, t) in self.roughness_tables.iter().enumerate() {
            if t.wavelengths_m.len() != t.levels_db.len() || t.levels_db.is_empty() {
                return Err(crate::ScenarioError::OutOfRange {
                    key: format!("rolling.roughness_tables[{i}].levels_db"),
                    value: t.levels_db.len() as f64,
                    allowed: format!(
                        "{} values, one per wavelength (at least one)",
                        t.wavelengths_m.len()
                    ),
                });
            }
        }
        // Roughness names: built-in, a scenario table, or a CSV file.
        for (key, value, builtin) in [
            (
                "roughness.rail",
                &s.roughness.rail,
                names(&RAIL_ROUGHNESS_NAMES),
            ),
            (
                "roughness.wheel",
                &s.roughness.wheel,
                names(&WHEEL_ROUGHNESS_NAMES),
            ),
        ] {
            let known = builtin.contains(&value.as_str())
                || self.roughness_tables.iter().any(|t| &t.name == value)
                || value.ends_with(".csv");
            if !known {
                let mut allowed = builtin.join(", ");
                allowed.push_str(
                    ", the name of a [[rolling.roughness_tables]] entry, or a path to a .csv file",
                );
                return Err(crate::ScenarioError::UnknownChoice {
                    key: key.into(),
                    value: value.clone(),
                    allowed,
                });
            }
        }
        Ok(())
    }
}
