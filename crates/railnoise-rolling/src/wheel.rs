//! Analytic wheel receptance: the rigid unsprung mass plus a modal sum.

use railnoise_core::{c64, CoreError, Receptance};
use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, Result, RollingError};

/// Mode family of a wheel, for the radiation efficiency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeFamily {
    /// In-plane radial modes (radiate mainly from the tread).
    Radial,
    /// Out-of-plane (axial) modes (radiate from the web and rim faces).
    Axial,
}

/// One wheel mode as seen at the contact point (vertical direction).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelMode {
    /// Mode family.
    pub family: ModeFamily,
    /// Number of nodal diameters n.
    pub nodal_diameters: u32,
    /// Number of nodal circles (informative).
    #[serde(default)]
    pub nodal_circles: u32,
    /// Natural frequency f_n, Hz.
    pub frequency_hz: f64,
    /// Modal mass at the contact point in the vertical direction, m_n = 1/φ_n(c)², kg.
    pub modal_mass: f64,
    /// Modal mass in the mode's radiating direction (radial at the tread, axial at the rim),
    /// kg; the radiating velocity is √(m_n / m_rad) times the contact velocity.
    pub radiating_modal_mass: f64,
    /// Modal loss factor η_n.
    pub loss_factor: f64,
}

/// A wheel: rigid unsprung mass M plus flexible modes,
/// a_w(ω) = −1/(Mω²) + Σ_n 1/(m_n (ω_n²(1 + iη_n) − ω²)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModalWheel {
    /// Unsprung mass carried by the contact, kg.
    pub unsprung_mass: f64,
    /// Wheel radius, m (radiation).
    pub radius: f64,
    /// Tread width, m (radiating area of radial modes 2πR·w).
    pub tread_width: f64,
    /// Hub radius, m (the axial faces radiate over 2π(R² − r_hub²)).
    pub hub_radius: f64,
    /// The modes.
    pub modes: Vec<WheelMode>,
}

impl ModalWheel {
    /// A validated wheel.
    pub fn new(
        unsprung_mass: f64,
        radius: f64,
        tread_width: f64,
        hub_radius: f64,
        modes: Vec<WheelMode>,
    ) -> Result<Self> {
        positive("wheel.unsprung_mass", unsprung_mass)?;
        positive("wheel.radius", radius)?;
        positive("wheel.tread_width", tread_width)?;
        non_negative("wheel.hub_radius", hub_radius)?;
        if hub_radius >= radius {
            return Err(RollingError::OutOfRange {
                field: "wheel.hub_radius".into(),
                value: hub_radius,
                allowed: format!("[0, {radius}) (below the wheel radius)"),
            });
        }
        for (i, m) in modes.iter().enumerate() {
            positive(&format!("wheel.modes[{i}].frequency_hz"), m.frequency_hz)?;
            positive(&format!("wheel.modes[{i}].modal_mass"), m.modal_mass)?;
            positive(
                &format!("wheel.modes[{i}].radiating_modal_mass"),
                m.radiating_modal_mass,
            )?;
            non_negative(&format!("wheel.modes[{i}].loss_factor"), m.loss_factor)?;
        }
        Ok(ModalWheel {
            unsprung_mass,
            radius,
            tread_width,
            hub_radius,
            modes,
        })
    }

    /// Modal receptance of mode n alone at ω, m/N.
    pub fn mode_receptance(mode: &WheelMode, omega: f64) -> c64 {
        let wn = 2.0 * std::f64::consts::PI * mode.frequency_hz;
        1.0 / (mode.modal_mass * (c64::new(wn * wn, wn * wn * mode.loss_factor) - omega * omega))
    }

    /// Receptance at ω, m/N.
    pub fn receptance_omega(&self, omega: f64) -> c64 {
        let mut a = c64::new(-1.0 / (self.unsprung_mass * omega * omega), 0.0);
        for m in &self.modes {
            a += Self::mode_receptance(m, omega);
        }
        a
    }

    /// Radiating area of a mode family, m².
    pub fn radiating_area(&self, family: ModeFamily) -> f64 {
        match family {
            ModeFamily::Radial => 2.0 * std::f64::consts::PI * self.radius * self.tread_width,
            ModeFamily::Axial => {
                2.0 * std::f64::consts::PI * (self.radius.powi(2) - self.hub_radius.powi(2))
            }
        }
    }

    /// **Illustrative default** modal set of a 920 mm solid wheel, *from the literature's
    /// mode families, not from a model of the CRH3 wheel*: frequencies rounded from the
    /// pattern reported for 920 mm wheels (axial modes with 0 nodal circles near 360, 1000,
    /// 1800, 2700, 3600 Hz for n = 2…6; the n = 0 one-nodal-circle axial mode near 1.2 kHz;
    /// radial modes near 2.2, 2.8, 3.4, 4.1, 4.8 kHz for n = 2…6 — Thompson, *Railway Noise and
    /// Vibration*, 2009, ch. 5; Thompson & Jones, JSV 231, 2000). Modal masses are assumed:
    /// 80 kg in the mode's own direction at the rim; axial modes couple to the vertical
    /// contact force weakly (vertical modal mass 2000 kg). Loss factors 1e-4 (n ≥ 2) and
    /// 1e-3 (n = 0), as for an undamped wheel. Replace by the FE wheel's modes when available.
    pub fn default_920mm(unsprung_mass: f64) -> ModalWheel {
        let axial = [
            (2, 360.0),
            (3, 1000.0),
            (4, 1800.0),
            (5, 2700.0),
            (6, 3600.0),
        ];
        let radial = [
            (2, 2200.0),
            (3, 2800.0),
            (4, 3400.0),
            (5, 4100.0),
            (6, 4800.0),
        ];
        let mut modes = Vec::new();
        modes.push(WheelMode {
            family: ModeFamily::Axial,
            nodal_diameters: 0,
            nodal_circles: 1,
            frequency_hz: 1200.0,
            modal_mass: 400.0,
            radiating_modal_mass: 80.0,
            loss_factor: 1e-3,
        });
        for (n, f) in axial {
            modes.push(WheelMode {
                family: ModeFamily::Axial,
                nodal_diameters: n,
                nodal_circles: 0,
                frequency_hz: f,
                modal_mass: 2000.0,
                radiating_modal_mass: 80.0,
                loss_factor: 1e-4,
            });
        }
        for (n, f) in radial {
            modes.push(WheelMode {
                family: ModeFamily::Radial,
                nodal_diameters: n,
                nodal_circles: 0,
                frequency_hz: f,
                modal_mass: 80.0,
                radiating_modal_mass: 80.0,
                loss_factor: 1e-4,
            });
        }
        ModalWheel {
            unsprung_mass,
            radius: 0.46,
            tread_width: 0.135,
            hub_radius: 0.12,
            modes,
        }
    }
}

/// The FE-derived modal set of the seed's 920 mm wheel (see [`WheelModalSet::FeSeed`]).
pub const FE_SEED_WHEEL_MODES_CSV: &str = include_str!("../data/wheel/fe_seed_wheel_modes.csv");

/// A named wheel modal set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum WheelModalSet {
    /// The seed's FE wheel (920 mm, hex20, 40 mm elements, bore on the 2000 kg axle node):
    /// natural frequencies, modal masses at the contact and radiating modal masses from the
    /// FE mode shapes, committed as `crates/railnoise-rolling/data/wheel/fe_seed_wheel_modes.csv` (made by
    /// `railnoise wheel-modes`, see that file's header).
    #[default]
    FeSeed,
    /// The illustrative literature-pattern set of [`ModalWheel::default_920mm`].
    #[serde(rename = "illustrative-920mm")]
    Illustrative920mm,
}

impl WheelModalSet {
    /// Every set, for option lists.
    pub const ALL: [WheelModalSet; 2] = [WheelModalSet::FeSeed, WheelModalSet::Illustrative920mm];

    /// Name used in options.
    pub fn name(self) -> &'static str {
        match self {
            WheelModalSet::FeSeed => "fe-seed",
            WheelModalSet::Illustrative920mm => "illustrative-920mm",
        }
    }

    /// The modes of the set.
    pub fn modes(self) -> Result<Vec<WheelMode>> {
        match self {
            WheelModalSet::FeSeed => {
                parse_modes_csv("fe_seed_wheel_modes.csv", FE_SEED_WHEEL_MODES_CSV)
            }
            WheelModalSet::Illustrative920mm => Ok(ModalWheel::default_920mm(1.0).modes),
        }
    }
}

/// The CSV header of a wheel mode table.
pub const WHEEL_MODES_HEADER: &str =
    "family,nodal_diameters,nodal_circles,frequency_hz,modal_mass_kg,radiating_modal_mass_kg,loss_factor";

/// Write `modes` as a wheel mode table (lines starting with `#` before it are comments).
pub fn modes_csv(comment: &str, modes: &[WheelMode]) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        s.push_str("# ");
        s.push_str(line);
        s.push('\n');
    }
    s.push_str(WHEEL_MODES_HEADER);
    s.push('\n');
    for m in modes {
        let family = match m.family {
            ModeFamily::Radial => "radial",
            ModeFamily::Axial => "axial",
        };
        s.push_str(&format!(
            "{family},{},{},{:.3},{:.6e},{:.6e},{:e}\n",
            m.nodal_diameters,
            m.nodal_circles,
            m.frequency_hz,
            m.modal_mass,
            m.radiating_modal_mass,
            m.loss_factor
        ));
    }
    s
}

/// Read a wheel mode table written by [`modes_csv`]. Errors name the file and line.
pub fn parse_modes_csv(file: &str, text: &str) -> Result<Vec<WheelMode>> {
    let err = |line: usize, message: String| RollingError::ModeTable {
        file: file.into(),
        line,
        message,
    };
    let mut modes = Vec::new();
    let mut header = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if !header {
            if line != WHEEL_MODES_HEADER {
                return Err(err(
                    i + 1,
                    format!("expected the header `{WHEEL_MODES_HEADER}`"),
                ));
            }
            header = true;
            continue;
        }
        let c: Vec<&str> = line.split(',').map(str::trim).collect();
        if c.len() != 7 {
            return Err(err(i + 1, format!("expected 7 columns, found {}", c.len())));
        }
        let num = |k: usize| -> Result<f64> {
            c[k].parse::<f64>()
                .map_err(|_| err(i + 1, format!("`{}` is not a number", c[k])))
        };
        let int = |k: usize| -> Result<u32> {
            c[k].parse::<u32>()
                .map_err(|_| err(i + 1, format!("`{}` is not a count", c[k])))
        };
        let family = match c[0] {
            "radial" => ModeFamily::Radial,
            "axial" => ModeFamily::Axial,
            other => {
                return Err(err(
                    i + 1,
                    format!("family `{other}` is not radial or axial"),
                ))
            }
        };
        modes.push(WheelMode {
            family,
            nodal_diameters: int(1)?,
            nodal_circles: int(2)?,
            frequency_hz: num(3)?,
            modal_mass: num(4)?,
            radiating_modal_mass: num(5)?,
            loss_factor: num(6)?,
        });
    }
    if !header {
        return Err(err(
            1,
            format!("empty file; expected the header `{WHEEL_MODES_HEADER}`"),
        ));
    }
    // the same checks as ModalWheel::new
    ModalWheel::new(1.0, 1.0, 0.1, 0.0, modes).map(|w| w.modes)
}

impl Receptance for ModalWheel {
    fn receptance(&self, f: f64) -> std::result::Result<c64, CoreError> {
        let f = railnoise_core::check_positive("frequency_hz", f)?;
        Ok(self.receptance_omega(2.0 * std::f64::consts::PI * f))
    }
    fn name(&self) -> String {
        "modal-wheel".into()
    }
}
