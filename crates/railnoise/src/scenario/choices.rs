//! The scenario's choices as types: an unknown value is a parse error naming the allowed set,
//! and the pipeline matches on variants (no `_ =>` fallback that silently picks a model).
//!
//! Fixed sets are serde enums. Sets whose members are defined by a table of
//! `railnoise-rolling` (the CNOSSOS-EU names) are newtypes checked against that table when the
//! scenario is read, so the names are defined once, where the data is.

use serde::{Deserialize, Serialize};

/// The rolling-noise chain of `railnoise run`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum ModelChoice {
    /// The analytic (TWINS-style) screening path: milliseconds.
    #[default]
    Analytic,
    /// The seed's FE chain: FE receptances, surface vibration, per-band acoustic FE with
    /// infinite elements (minutes).
    Fe,
}

/// `acoustic_domain.radiation` (and `railnoise run --model fe --radiation`): how the FE
/// chain's surface vibration becomes sound.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[non_exhaustive]
pub enum RadiationChoice {
    /// The 3-D air domain with infinite elements (resolves the low bands only).
    #[default]
    #[serde(rename = "3d")]
    #[value(name = "3d")]
    ThreeD,
    /// 2.5D track (one 2-D problem per axial wavenumber) and axisymmetric wheel (one
    /// meridian problem per circumferential order): every band to 5 kHz.
    #[serde(rename = "2.5d")]
    #[value(name = "2.5d")]
    TwoPointFiveD,
}

impl RadiationChoice {
    /// True for the default (the 3-D domain), which the scenario's TOML leaves out.
    pub fn is_three_d(&self) -> bool {
        *self == RadiationChoice::ThreeD
    }
}

/// `acoustic_domain.coupling`: how the FE chain's structure and air are coupled.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[non_exhaustive]
pub enum CouplingChoice {
    /// The structure's motion drives the air; the air's pressure does not act back.
    #[default]
    #[serde(rename = "one-way")]
    #[value(name = "one-way")]
    OneWay,
    /// Strong coupling (eq. 2) by the partitioned fixed point: the fluid traction on the
    /// steel, iterated to 1e-8; each band also records the one-way levels and their largest
    /// difference.
    #[serde(rename = "strong")]
    #[value(name = "strong")]
    Strong,
}

impl CouplingChoice {
    /// True for the default (one-way), which the scenario's TOML leaves out.
    pub fn is_one_way(&self) -> bool {
        *self == CouplingChoice::OneWay
    }
}

/// `rolling.track_model`: the analytic track of the rolling path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum TrackModelChoice {
    /// Euler–Bernoulli rail on a continuous two-layer support.
    EulerBernoulliContinuous,
    /// Timoshenko rail on a continuous two-layer support.
    TimoshenkoContinuous,
    /// Timoshenko rail on discrete supports (`rolling.discrete_supports`), load at mid-span.
    TimoshenkoDiscrete,
}

impl TrackModelChoice {
    /// The TOML name.
    pub fn name(self) -> &'static str {
        match self {
            TrackModelChoice::EulerBernoulliContinuous => "euler-bernoulli-continuous",
            TrackModelChoice::TimoshenkoContinuous => "timoshenko-continuous",
            TrackModelChoice::TimoshenkoDiscrete => "timoshenko-discrete",
        }
    }
}

/// `track.model`: the FE chain's track.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum,
)]
#[non_exhaustive]
pub enum FeTrackModel {
    /// The finite model of `slab_track.spans` fastener spans with symmetric ends (the seed's 8).
    #[default]
    #[serde(rename = "fe-8-span")]
    #[value(name = "fe-8-span")]
    Fe8Span,
    /// The infinite periodic track from one fastener span (Floquet–Bloch cell).
    #[serde(rename = "periodic")]
    #[value(name = "periodic")]
    Periodic,
}

impl FeTrackModel {
    /// The TOML name.
    pub fn name(self) -> &'static str {
        match self {
            FeTrackModel::Fe8Span => "fe-8-span",
            FeTrackModel::Periodic => "periodic",
        }
    }
}

/// `track.contact`: where the wheel–rail contact sits in the fastener span.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum ContactPosition {
    /// Mid-way between two fasteners.
    #[default]
    MidSpan,
    /// Directly above a fastener.
    Support,
}

/// `les.grid.frame`: the frame of the wheel–rail LES.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum GridFrame {
    /// Wheel, rail and slab at rest in a uniform inflow, as the paper.
    Seed,
    /// The train's frame: rolling wheel, moving ground and rail.
    Train,
}

impl From<GridFrame> for railnoise_flow::Frame {
    fn from(f: GridFrame) -> Self {
        match f {
            GridFrame::Seed => railnoise_flow::Frame::Seed,
            GridFrame::Train => railnoise_flow::Frame::Train,
        }
    }
}

/// `contact.model`: the contact receptance a_c.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum ContactModel {
    /// The constant `contact.receptance` (the seed's 1e-9 m/N).
    Fixed,
    /// The linearised Hertz stiffness of the static load.
    Hertz,
}

/// `rail.profile`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum RailProfile {
    /// The Chinese 60 kg/m rail of the seed.
    Chn60,
}

/// Names one of the rows of a `railnoise-rolling` table (`(name, description)` pairs).
macro_rules! table_name {
    ($(#[$doc:meta])* $ty:ident, $what:literal, $table:path) => {
        $(#[$doc])*
        #[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(try_from = "String", into = "String")]
        pub struct $ty(String);

        impl $ty {
            /// The allowed names.
            pub fn allowed() -> Vec<&'static str> {
                $table.iter().map(|(n, _)| *n).collect()
            }
            /// The name.
            pub fn as_str(&self) -> &str {
                &self.0
            }
        }

        impl TryFrom<String> for $ty {
            type Error = String;
            fn try_from(name: String) -> Result<Self, String> {
                if $table.iter().any(|(n, _)| *n == name) {
                    Ok($ty(name))
                } else {
                    Err(format!(
                        "unknown {} `{}`, expected one of {}",
                        $what,
                        name,
                        Self::allowed().join(", ")
                    ))
                }
            }
        }

        impl TryFrom<&str> for $ty {
            type Error = String;
            fn try_from(name: &str) -> Result<Self, String> {
                $ty::try_from(name.to_string())
            }
        }

        impl From<$ty> for String {
            fn from(v: $ty) -> String {
                v.0
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(&self.0)
            }
        }
    };
}

table_name!(
    /// A CNOSSOS-EU contact filter A3 (`rolling.cnossos_contact_filter`).
    CnossosContactFilter,
    "CNOSSOS-EU contact filter",
    railnoise_rolling::roughness::CONTACT_FILTER_NAMES
);
table_name!(
    /// A CNOSSOS-EU track transfer function (`rolling.cnossos_track`).
    CnossosTrack,
    "CNOSSOS-EU track transfer",
    railnoise_rolling::cnossos::TRACK_TRANSFER_NAMES
);
table_name!(
    /// A CNOSSOS-EU wheel transfer function (`rolling.cnossos_wheel`).
    CnossosWheel,
    "CNOSSOS-EU wheel transfer",
    railnoise_rolling::cnossos::WHEEL_TRANSFER_NAMES
);

/// `rolling.contact_filter`: "analytic", "none", or a CNOSSOS-EU A3 table name.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
#[non_exhaustive]
pub enum ContactFilterChoice {
    /// The correlated filter of the Hertz patch (Remington's, from the contact's semi-axis).
    Analytic,
    /// No filter (0 dB).
    None,
    /// A CNOSSOS-EU A3 table.
    Cnossos(CnossosContactFilter),
}

impl TryFrom<String> for ContactFilterChoice {
    type Error = String;
    fn try_from(name: String) -> Result<Self, String> {
        match name.as_str() {
            "analytic" => Ok(ContactFilterChoice::Analytic),
            "none" => Ok(ContactFilterChoice::None),
            _ => CnossosContactFilter::try_from(name.clone())
                .map(ContactFilterChoice::Cnossos)
                .map_err(|_| {
                    format!(
                        "unknown contact filter `{name}`, expected one of analytic, none, {}",
                        CnossosContactFilter::allowed().join(", ")
                    )
                }),
        }
    }
}

impl TryFrom<&str> for ContactFilterChoice {
    type Error = String;
    fn try_from(name: &str) -> Result<Self, String> {
        ContactFilterChoice::try_from(name.to_string())
    }
}

impl From<ContactFilterChoice> for String {
    fn from(v: ContactFilterChoice) -> String {
        match v {
            ContactFilterChoice::Analytic => "analytic".into(),
            ContactFilterChoice::None => "none".into(),
            ContactFilterChoice::Cnossos(t) => t.into(),
        }
    }
}

/// `acoustic_domain.solver`: the sparse direct solver of the acoustic FE systems.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum AcousticSolverChoice {
    /// faer's sparse LU, in RAM (pure Rust): the default.
    #[default]
    Faer,
    /// MUMPS's LU in RAM (a build with `--features mumps`), one system per process.
    Mumps,
    /// MUMPS's LU with the factors on disk (`MUMPS_OOC_TMPDIR`, else `/tmp`).
    MumpsOutOfCore,
}

impl AcousticSolverChoice {
    /// The TOML name.
    pub fn name(self) -> &'static str {
        match self {
            AcousticSolverChoice::Faer => "faer",
            AcousticSolverChoice::Mumps => "mumps",
            AcousticSolverChoice::MumpsOutOfCore => "mumps-out-of-core",
        }
    }

    /// True for the default (the key is then left out of a written scenario, so the
    /// scenario's text and its stage hashes do not change).
    pub fn is_default(&self) -> bool {
        *self == AcousticSolverChoice::Faer
    }

    /// The fem backend. MUMPS factorises each system on its own process
    /// (`MumpsRanks::This`): MPI ranks of a run split the bands between them.
    pub fn backend(self) -> railnoise_fem::SolverBackend {
        use railnoise_fem::{MumpsRanks, SolverBackend};
        match self {
            AcousticSolverChoice::Faer => SolverBackend::FaerLu,
            AcousticSolverChoice::Mumps | AcousticSolverChoice::MumpsOutOfCore => {
                SolverBackend::Mumps {
                    out_of_core: self == AcousticSolverChoice::MumpsOutOfCore,
                    ranks: MumpsRanks::This,
                }
            }
        }
    }
}
