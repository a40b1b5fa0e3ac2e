//! Range checks on every scenario field; errors name the TOML key.

use super::{Layer, Material};
use crate::{Scenario, ScenarioError};

pub(super) fn range(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), ScenarioError> {
    railnoise_core::check_range(key, value, lo, hi).map_err(ScenarioError::from_core)?;
    Ok(())
}

pub(super) fn positive(key: &str, value: f64, hi: f64) -> Result<(), ScenarioError> {
    railnoise_core::check_positive_max(key, value, hi).map_err(ScenarioError::from_core)?;
    Ok(())
}

/// A name used in tables, file names and reports: 1–64 characters, no control characters.
pub(super) fn name(key: &str, value: &str) -> Result<(), ScenarioError> {
    let reason = if value.trim().is_empty() {
        Some("a name must not be empty")
    } else if value.chars().count() > 64 {
        Some("at most 64 characters")
    } else if value.chars().any(char::is_control) {
        Some("control characters are not allowed")
    } else {
        None
    };
    match reason {
        Some(r) => Err(ScenarioError::BadText {
            key: key.into(),
            value: railnoise_core::fmt::quote_input(value),
            reason: r.into(),
        }),
        None => Ok(()),
    }
}

/// Check the kinds of the parsed TOML tree against the seed scenario's before
/// deserialising: where the seed has a table, the file must have a table (serde's derived
/// structs would also take an array there), and where it has an array of tables, an array
/// of tables. Keys the seed does not have are left to serde (`deny_unknown_fields`).
pub(crate) fn check_kinds(file: &str, doc: &toml::Table) -> Result<(), ScenarioError> {
    let seed = toml::Table::try_from(Scenario::seed()).map_err(|e| ScenarioError::Parse {
        file: file.into(),
        message: e.to_string(),
    })?;
    kinds(file, "", doc, &seed)
}

fn kind(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

fn kinds(file: &str, at: &str, doc: &toml::Table, seed: &toml::Table) -> Result<(), ScenarioError> {
    for (k, v) in doc {
        let key = if at.is_empty() {
            k.clone()
        } else {
            format!("{at}.{k}")
        };
        let Some(template) = seed.get(k) else {
            continue;
        };
        let wrong = |expected: &str| ScenarioError::WrongKind {
            file: file.into(),
            key: key.clone(),
            expected: expected.into(),
            found: kind(v).into(),
        };
        match (template, v) {
            (toml::Value::Table(t), toml::Value::Table(d)) => kinds(file, &key, d, t)?,
            (toml::Value::Table(_), _) => return Err(wrong("a table")),
            (toml::Value::Array(t), toml::Value::Array(d)) => {
                if let Some(toml::Value::Table(t0)) = t.first() {
                    for (i, e) in d.iter().enumerate() {
                        match e {
                            toml::Value::Table(e) => kinds(file, &format!("{key}[{i}]"), e, t0)?,
                            _ => return Err(wrong("an array of tables")),
                        }
                    }
                }
            }
            (toml::Value::Array(t), _) if matches!(t.first(), Some(toml::Value::Table(_))) => {
                return Err(wrong("an array of tables"))
            }
            _ => {}
        }
    }
    Ok(())
}

fn material(key: &str, m: &Material) -> Result<(), ScenarioError> {
    positive(&format!("{key}.youngs_modulus"), m.youngs_modulus, 1e13)?;
    positive(&format!("{key}.density"), m.density, 3e4)?;
    range(&format!("{key}.poisson_ratio"), m.poisson_ratio, 0.0, 0.499)?;
    range(&format!("{key}.loss_factor"), m.loss_factor, 0.0, 2.0)
}

fn layer(key: &str, l: &Layer) -> Result<(), ScenarioError> {
    positive(&format!("{key}.thickness"), l.thickness, 5.0)?;
    positive(&format!("{key}.width"), l.width, 20.0)?;
    material(&format!("{key}.material"), &l.material)
}

impl Scenario {
    /// Check every field; the first violation is returned, naming its key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        positive("operation.speed_kmh", self.operation.speed_kmh, 600.0)?;

        let w = &self.wheel;
        positive("wheel.diameter", w.diameter, 2.0)?;
        positive("wheel.unsprung_mass", w.unsprung_mass, 1e5)?;
        positive("wheel.static_load", w.static_load, 1e6)?;
        material("wheel.material", &w.material)?;

        let r = &self.rail;
        positive("rail.area", r.area, 0.1)?;
        positive("rail.second_moment", r.second_moment, 1e-2)?;
        positive("rail.mass_per_length", r.mass_per_length, 1000.0)?;
        positive("rail.shear_coefficient", r.shear_coefficient, 1.0)?;
        material("rail.material", &r.material)?;

        let f = &self.fastener;
        positive("fastener.stiffness", f.stiffness, 1e11)?;
        range("fastener.damping", f.damping, 0.0, 1e8)?;
        positive("fastener.spacing", f.spacing, 5.0)?;
        range("fastener.springs", f.springs as f64, 1.0, 64.0)?;

        let s = &self.slab_track;
        range("slab_track.spans", s.spans as f64, 1.0, 200.0)?;
        layer("slab_track.slab", &s.slab)?;
        layer("slab_track.mortar", &s.mortar)?;
        layer("slab_track.base_plate", &s.base_plate)?;
        self.track.check()?;

        self.rolling.check(self)?;
        positive("contact.receptance", self.contact.receptance, 1e-3)?;

        self.air.validate().map_err(ScenarioError::from)?;

        let a = &self.acoustic_domain;
        positive("acoustic_domain.radius", a.radius, 1000.0)?;
        range(
            "acoustic_domain.infinite_element_order",
            a.infinite_element_order as f64,
            1.0,
            10.0,
        )?;
        positive("acoustic_domain.min_element_size", a.min_element_size, 10.0)?;
        range(
            "acoustic_domain.max_element_size",
            a.max_element_size,
            a.min_element_size,
            10.0,
        )?;
        range(
            "acoustic_domain.elements_per_wavelength",
            a.elements_per_wavelength,
            2.0,
            100.0,
        )?;
        if !a.solver.backend().available() {
            return Err(ScenarioError::UnknownChoice {
                key: "acoustic_domain.solver".into(),
                value: a.solver.name().into(),
                allowed: "faer (this railnoise was built without the `mumps` feature: install \
                          Debian's libmumps-dev and libopenmpi-dev, then build with \
                          `cargo build --release --features mumps`)"
                    .into(),
            });
        }

        let l = &self.les;
        positive("les.inlet_speed_kmh", l.inlet_speed_kmh, 600.0)?;
        range("les.smagorinsky", l.smagorinsky, 0.0, 0.5)?;
        positive("les.dt", l.dt, 1.0)?;
        range("les.recorded_steps", l.recorded_steps as f64, 2.0, 1e8)?;
        positive("les.top_frequency", l.top_frequency, 1e5)?;
        l.grid.validate()?;
        self.aero.validate()?;

        positive("bands.from_hz", self.bands.from_hz, 1e5)?;
        range("bands.to_hz", self.bands.to_hz, self.bands.from_hz, 1e5)?;
        self.bands.band_set().map_err(ScenarioError::from)?;

        for (i, set) in self.receivers.iter().enumerate() {
            if set.receivers.is_empty() {
                return Err(ScenarioError::OutOfRange {
                    key: format!("receivers[{i}].receivers"),
                    value: 0.0,
                    allowed: "at least one receiver".into(),
                });
            }
            name(&format!("receivers[{i}].name"), &set.name)?;
            if self.receivers[..i].iter().any(|o| o.name == set.name) {
                return Err(ScenarioError::DuplicateName {
                    key: format!("receivers[{i}].name"),
                    name: railnoise_core::fmt::quote_input(&set.name),
                });
            }
            for (j, r) in set.receivers.iter().enumerate() {
                name(&format!("receivers[{i}].receivers[{j}].name"), &r.name)?;
                if set.receivers[..j].iter().any(|o| o.name == r.name) {
                    return Err(ScenarioError::DuplicateName {
                        key: format!("receivers[{i}].receivers[{j}].name"),
                        name: railnoise_core::fmt::quote_input(&r.name),
                    });
                }
                for (c, v) in [("x", r.x), ("y", r.y), ("z", r.z)] {
                    range(&format!("receivers[{i}].receivers[{j}].{c}"), v, -1e4, 1e4)?;
                }
            }
        }
        Ok(())
    }
}
