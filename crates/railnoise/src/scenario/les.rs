//! Grid and run settings of the wheel–rail LES (`[les.grid]`), used by `railnoise flow`.

use serde::{Deserialize, Serialize};

use super::choices::GridFrame;
use super::validate::{positive, range};
use crate::ScenarioError;

/// The box, grid and outputs of the wheel–rail LES. Every field has a default, so a
/// scenario without `[les.grid]` runs the coarse default grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LesGrid {
    /// Cell size in x and y (and z where not stretched), m. Default 0.02: it runs on a laptop
    /// but resolves eddies only up to about U/(4Δx) ≈ 1.2 kHz at 350 km/h.
    pub spacing: f64,
    /// Growth ratio of the z cells above the slab–rail layer (1 = uniform), dimensionless.
    pub z_stretch: f64,
    /// Box extent upstream of the wheel centre, m.
    pub upstream: f64,
    /// Box extent downstream of the wheel centre, m.
    pub downstream: f64,
    /// Half-width of the box about the rail centre line, m.
    pub half_width: f64,
    /// Box top above the rail top, m.
    pub height: f64,
    /// Slab top below the rail top (rail height 176 mm plus fastening), m.
    pub slab_depth: f64,
    /// "seed" (wheel, rail, slab at rest, as the paper) or "train" (rolling wheel, moving ground).
    pub frame: GridFrame,
    /// Van Driest damping of the Smagorinsky length near walls.
    pub van_driest: bool,
    /// Probe (CSV) row every this many steps.
    pub probe_every: u32,
    /// VTK (.vtr) snapshot every this many steps (0: none).
    pub vtk_every: u32,
    /// Checkpoint every this many steps (a rerun resumes from the last one).
    pub checkpoint_every: u32,
}

impl Default for LesGrid {
    fn default() -> Self {
        LesGrid {
            spacing: 0.02,
            z_stretch: 1.0,
            upstream: 0.8,
            downstream: 1.6,
            half_width: 0.35,
            height: 1.1,
            slab_depth: 0.21,
            frame: GridFrame::Seed,
            van_driest: false,
            probe_every: 1,
            vtk_every: 500,
            checkpoint_every: 500,
        }
    }
}

impl LesGrid {
    /// Range checks; errors name the `les.grid.*` key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        range("les.grid.spacing", self.spacing, 1e-4, 0.2)?;
        range("les.grid.z_stretch", self.z_stretch, 1.0, 1.2)?;
        range("les.grid.upstream", self.upstream, 0.5, 20.0)?;
        range("les.grid.downstream", self.downstream, 0.5, 50.0)?;
        range("les.grid.half_width", self.half_width, 0.1, 10.0)?;
        range("les.grid.height", self.height, 0.95, 20.0)?;
        range("les.grid.slab_depth", self.slab_depth, 0.18, 1.0)?;
        positive("les.grid.probe_every", self.probe_every as f64, 1e9)?;
        range("les.grid.vtk_every", self.vtk_every as f64, 0.0, 1e9)?;
        range(
            "les.grid.checkpoint_every",
            self.checkpoint_every as f64,
            0.0,
            1e9,
        )
    }
}

impl crate::Scenario {
    /// The wheel–rail LES of this scenario (`[les]`, `[les.grid]`, the air), as
    /// `railnoise flow` runs it.
    pub fn les_case(&self) -> railnoise_flow::WheelRailCase {
        let l = &self.les;
        let g = &l.grid;
        railnoise_flow::WheelRailCase {
            speed: l.inlet_speed_kmh / 3.6,
            spacing: g.spacing,
            z_stretch: g.z_stretch,
            upstream: g.upstream,
            downstream: g.downstream,
            half_width: g.half_width,
            height: g.height,
            slab_depth: g.slab_depth,
            rail_y: railnoise_flow::WheelRailCase::seed().rail_y,
            frame: match g.frame {
                GridFrame::Train => railnoise_flow::Frame::Train,
                GridFrame::Seed => railnoise_flow::Frame::Seed,
            },
            smagorinsky: l.smagorinsky,
            van_driest: g.van_driest,
            dt: l.dt,
            viscosity: self.air.kinematic_viscosity(),
            density: self.air.density,
        }
    }
}
