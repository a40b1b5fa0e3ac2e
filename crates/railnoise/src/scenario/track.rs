//! `[track]`: which FE track model the FE chain (`railnoise run --model fe`) takes a_r and
//! the rail and slab surface vibration from, and where the contact sits in the span.

use serde::{Deserialize, Serialize};

use super::choices::{ContactPosition, FeTrackModel};
use crate::ScenarioError;

/// The FE chain's track. Every field has a default, so a scenario without `[track]` runs
/// the finite model of `slab_track.spans` spans with the contact at mid-span (the seed).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Track {
    /// "fe-8-span" (the finite model of `slab_track.spans` spans, symmetric ends; the seed's
    /// 8) or "periodic" (the infinite track from one fastener span, Floquet–Bloch).
    pub model: FeTrackModel,
    /// "mid-span" (between two fasteners) or "support" (above a fastener; periodic only).
    pub contact: ContactPosition,
}

impl Track {
    /// The finite model has its contact at mid-span (an even number of spans about x = 0).
    pub(super) fn check(&self) -> Result<(), ScenarioError> {
        match (self.model, self.contact) {
            (FeTrackModel::Fe8Span, ContactPosition::Support) => {
                Err(ScenarioError::UnknownChoice {
                    key: "track.contact".into(),
                    value: "support".into(),
                    allowed: "mid-span (track.model = \"fe-8-span\" has its contact between two \
                              fasteners; \"support\" needs track.model = \"periodic\")"
                        .into(),
                })
            }
            _ => Ok(()),
        }
    }
}
