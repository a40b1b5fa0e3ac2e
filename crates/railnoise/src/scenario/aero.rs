//! The aerodynamic-noise stage of `railnoise run` (`[aero]`; `railnoise::aero`).

use serde::{Deserialize, Serialize};

use super::validate::range;
use crate::ScenarioError;

/// Settings of the aero stage: the record and the source region (inside the acoustic
/// domain). Every field has a default, so `[aero] enabled = true` suffices. The LES is
/// `[les]` (box, grid, time step, Smagorinsky, frame, start-up steps, checkpoint interval),
/// run at the train speed `operation.speed_kmh`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Aero {
    /// Run the aero stage (also `railnoise run --aero`).
    pub enabled: bool,
    /// LES steps recorded after `les.startup_steps`. Default 1536: five 50 %-overlapping
    /// blocks of 256 samples taken every 2 steps (the seed records 10 000).
    pub recorded_steps: u32,
    /// A sample (snapshot) every this many LES steps (Nyquist 1/(2·sample_every·dt)).
    pub sample_every: u32,
    /// Samples per Welch block, N (bin spacing 1/(N·sample_every·dt): 19.5 Hz by default).
    pub block_len: u32,
    /// Fraction of a block shared with the next, in [0, 0.75].
    pub overlap: f64,
    /// Source region along x, m: the part of the LES box whose T_ij becomes the Lighthill
    /// source. It must lie inside the acoustic domain (the FE air is two spans long,
    /// |x| ≤ 0.65 m); the LES box itself (`[les.grid]`) may be larger (its outlet must lie
    /// well behind the wheel, or the LES blows up).
    pub region_x: [f64; 2],
    /// Source region along y (from the track centre line), m; clipped to the LES box.
    pub region_y: [f64; 2],
    /// Source region along z (above the rail top), m; clipped to the LES box (the default
    /// top keeps the region's outer corner inside the 2.0 m arc).
    pub region_z: [f64; 2],
    /// LES cells per source-region cell and axis (a box filter of T_ij; 1 = none).
    pub coarsen: u32,
    /// LES cells left out of the source region at each face of the box.
    pub margin_cells: u32,
    /// Tukey taper fraction of the source region along x and y, at each end.
    pub taper: f64,
    /// Tukey taper fraction along z (the floor is the no-slip slab, where T_ij → 0 anyway).
    pub taper_z: f64,
    /// Memory limit of the Welch-block spectra, MB.
    pub memory_limit_mb: f64,
    /// Take the free stream (the inlet velocity, `operation.speed_kmh` along x) out of the
    /// LES velocity before T_ij = ρ0 u_i u_j is formed. The dropped linear terms
    /// ρ0(U_i v_j + v_i U_j) are divergence-free and radiate nothing, except through the
    /// source region's taper where the wake leaves it (`false`: the seed's T_ij of the full
    /// velocity, a sensitivity case).
    pub subtract_free_stream: bool,
    /// How the sources reach the receivers: `auto` (the acoustic FE domain where its mesh
    /// resolves the band, the image integral elsewhere) or `image-integral` (every band:
    /// Lighthill's integral with the slab-top and y = 0 images, free along the track — the
    /// 3-D air's rigid ends at |x| = 0.65 m image a compact source every 1.3 m; the full
    /// chain's choice, beside the 2.5D rolling radiation, which has no such ends either).
    pub acoustics: AeroAcousticsChoice,
}

/// `aero.acoustics`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum AeroAcousticsChoice {
    /// The FE domain where it resolves the band, else the image integral.
    #[default]
    Auto,
    /// The image integral in every band.
    ImageIntegral,
}

impl Default for Aero {
    fn default() -> Self {
        Aero {
            enabled: false,
            recorded_steps: 1536,
            sample_every: 2,
            block_len: 256,
            overlap: 0.5,
            region_x: [-0.6, 0.6],
            region_y: [0.0, 1.05],
            region_z: [-1.0, 0.95],
            coarsen: 2,
            margin_cells: 1,
            taper: 0.2,
            taper_z: 0.1,
            memory_limit_mb: 3000.0,
            subtract_free_stream: true,
            acoustics: AeroAcousticsChoice::Auto,
        }
    }
}

impl Aero {
    /// True when every field has its default (the section is then not written).
    pub fn is_default(&self) -> bool {
        *self == Aero::default()
    }

    /// Range checks; errors name the `aero.*` key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        range("aero.recorded_steps", self.recorded_steps as f64, 8.0, 1e7)?;
        range("aero.sample_every", self.sample_every as f64, 1.0, 1000.0)?;
        range("aero.block_len", self.block_len as f64, 8.0, 65536.0)?;
        range("aero.overlap", self.overlap, 0.0, 0.75)?;
        for (key, r) in [
            ("aero.region_x", self.region_x),
            ("aero.region_y", self.region_y),
            ("aero.region_z", self.region_z),
        ] {
            range(&format!("{key}[0]"), r[0], -100.0, 100.0)?;
            range(&format!("{key}[1]"), r[1], r[0], 100.0)?;
        }
        range("aero.coarsen", self.coarsen as f64, 1.0, 8.0)?;
        range("aero.margin_cells", self.margin_cells as f64, 0.0, 100.0)?;
        range("aero.taper", self.taper, 0.0, 0.5)?;
        range("aero.taper_z", self.taper_z, 0.0, 0.5)?;
        range("aero.memory_limit_mb", self.memory_limit_mb, 1.0, 1e6)
    }
}
