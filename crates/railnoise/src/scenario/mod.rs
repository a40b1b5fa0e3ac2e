//! The scenario: every input of a railnoise run, read from TOML.
//!
//! The built-in seed scenario ([`Scenario::seed`]) holds the parameters of the
//! seed paper (Table 1 and §3) as listed on the architecture page. Every field
//! names its SI unit. Unknown keys are rejected with the key's name, and
//! [`Scenario::validate`] checks every number against a physical range.
//!
//! Each stage adds its own section in its own file of this module.

mod aero;
mod choices;
mod les;
mod rolling;
mod seed;
mod track;
mod validate;

use serde::{Deserialize, Serialize};

pub use aero::{Aero, AeroAcousticsChoice};
pub use choices::{
    AcousticSolverChoice, CnossosContactFilter, CnossosTrack, CnossosWheel, ContactFilterChoice,
    ContactModel, ContactPosition, CouplingChoice, FeTrackModel, GridFrame, ModelChoice,
    RadiationChoice, RailProfile, TrackModelChoice,
};
pub use les::LesGrid;
pub use rolling::{PassBySettings, Rolling, RoughnessTable};
pub use seed::*;
pub use track::Track;

use crate::ScenarioError;

/// Every input of a railnoise run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Free-text title used in reports.
    pub title: String,
    /// Operating condition.
    pub operation: Operation,
    /// The wheel (wheelset) and unsprung mass.
    pub wheel: Wheel,
    /// The rail.
    pub rail: Rail,
    /// Rail fasteners (rail pads).
    pub fastener: Fastener,
    /// The slab track layers (slab, CA mortar, base plate).
    pub slab_track: SlabTrack,
    /// Wheel–rail contact.
    pub contact: Contact,
    /// Combined wheel–rail roughness.
    pub roughness: Roughness,
    /// The acoustic medium.
    pub air: railnoise_core::Air,
    /// The acoustic (FE + infinite element) domain.
    pub acoustic_domain: AcousticDomain,
    /// The large-eddy simulation of the near-field flow.
    pub les: Les,
    /// Frequency bands of the results.
    pub bands: Bands,
    /// Receiver sets.
    pub receivers: Vec<railnoise_core::ReceiverSet>,
    /// The analytic rolling-noise path.
    pub rolling: Rolling,
    /// Which rolling-noise chain `railnoise run` runs (`--model` overrides it).
    #[serde(default)]
    pub model: ModelChoice,
    /// The FE chain's track model and contact position (`[track]`; `--track` overrides the
    /// model).
    #[serde(default)]
    pub track: Track,
    /// The aerodynamic-noise stage of `railnoise run` (`--aero` sets `enabled`).
    #[serde(default, skip_serializing_if = "Aero::is_default")]
    pub aero: Aero,
}

/// The dotted key (`contact.model`) of the `key = value` line at byte `at`, from the last
/// table header above it; `None` when the line is no such line (a header, a multi-line value).
fn dotted_key_at(text: &str, at: usize) -> Option<String> {
    let head = text.get(..at.min(text.len()))?;
    let line_start = head.rfind('\n').map_or(0, |i| i + 1);
    let line = text.get(line_start..)?.lines().next()?;
    let (key, _) = line.split_once('=')?;
    let key = key.trim();
    let valid = |k: &str| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
    };
    if !valid(key) {
        return None;
    }
    let section = head
        .get(..line_start)?
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match section {
        Some(s) if valid(&s) => format!("{s}.{key}"),
        _ => key.to_string(),
    })
}

impl Scenario {
    /// Every receiver of every set, in file order, each with its set's name (the order of
    /// the receiver tables and of every per-receiver result).
    pub fn named_receivers(&self) -> Vec<(String, railnoise_core::Receiver)> {
        self.receivers
            .iter()
            .flat_map(|set| {
                set.receivers
                    .iter()
                    .map(move |r| (set.name.clone(), r.clone()))
            })
            .collect()
    }

    /// Parse a scenario from TOML text; `origin` (a file name) appears in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        // Kinds first (a table must be a table), in one place for every section.
        if let Ok(doc) = text.parse::<toml::Table>() {
            validate::check_kinds(origin, &doc)?;
        }
        let scenario: Scenario = toml::from_str(text).map_err(|e| {
            // One line: "line L, column C: message" (toml's own text spans several lines).
            let at = e
                .span()
                .map(|span| {
                    let before = &text[..span.start.min(text.len())];
                    let line = before.matches('\n').count() + 1;
                    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
                    match dotted_key_at(text, span.start) {
                        Some(key) => format!("line {line}, column {col} ({key}): "),
                        None => format!("line {line}, column {col}: "),
                    }
                })
                .unwrap_or_default();
            ScenarioError::Parse {
                file: origin.to_string(),
                message: railnoise_core::fmt::shorten_numbers(&format!(
                    "{at}{}",
                    e.message().trim().replace('\n', "; ")
                )),
            }
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Read and validate a scenario file.
    pub fn from_file(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            file: path.display().to_string(),
            source,
        })?;
        Scenario::from_toml_str(&text, &path.display().to_string())
    }

    /// The scenario as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("a scenario always serialises to TOML")
    }
}
