//! The seed case: a box around one wheel and its rail (seed §3.2.1).
//!
//! Track axes (x along the track, y lateral from the track centre line, z up,
//! z = 0 at the rail top). The CHN60 rail profile and the 920 mm CRH3-type wheel
//! profile come from `railnoise-mesh`; the rail is extruded through the whole box
//! along x, the wheel revolved about its axle (along y) and joined by an axle of
//! radius 0.1 m through the hub bore. The slab top is the box floor.

use crate::boundary::{Boundaries, Boundary};
use crate::error::{check_positive, check_range, FlowError};
use crate::grid::Grid;
use crate::immersed::{Cylinder, ExtrudedProfile, ImmersedSolid, RevolvedProfile, SolidMotion};
use crate::solver::{FlowConfig, FlowSolver, Smagorinsky, TimeStep};
use railnoise_mesh::profile::{chn60_profile, crh3_wheel_profile, wheel_dims};
use serde::{Deserialize, Serialize};

/// Reference frame of the wheel–rail flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Frame {
    /// The seed's set-up: air enters at the train speed; wheel, rail and slab at rest.
    Seed,
    /// The physical train frame: air enters at the train speed, rail and slab move
    /// with it (+U along x) and the wheel rolls (ω_y = −U/R, contact point moving with the rail).
    Train,
}

/// Parameters of the wheel–rail box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelRailCase {
    /// Train (and inlet) speed, m/s.
    pub speed: f64,
    /// Cell size in x and y, m (and in z where not stretched).
    pub spacing: f64,
    /// Growth ratio of the z cells from the slab upwards (1 = uniform).
    pub z_stretch: f64,
    /// Box extent upstream of the wheel centre, m.
    pub upstream: f64,
    /// Box extent downstream of the wheel centre, m.
    pub downstream: f64,
    /// Half-width of the box about the rail centre line, m.
    pub half_width: f64,
    /// Box top above the rail top, m.
    pub height: f64,
    /// Depth of the slab top below the rail top (rail 176 mm + fastening), m.
    pub slab_depth: f64,
    /// Lateral position of the rail's centre line from the track centre line, m.
    pub rail_y: f64,
    /// Frame of reference.
    pub frame: Frame,
    /// Smagorinsky coefficient.
    pub smagorinsky: f64,
    /// Van Driest wall damping of the Smagorinsky length.
    pub van_driest: bool,
    /// Time step, s.
    pub dt: f64,
    /// Kinematic viscosity of air, m²/s.
    pub viscosity: f64,
    /// Density of air, kg/m³.
    pub density: f64,
}

impl WheelRailCase {
    /// The seed's LES (350 km/h, C_s 0.1, Δt 1e-4 s) on the coarse default grid (2 cm cells).
    pub fn seed() -> WheelRailCase {
        WheelRailCase {
            speed: 350.0 / 3.6,
            spacing: 0.02,
            z_stretch: 1.0,
            upstream: 0.8,
            downstream: 1.6,
            half_width: 0.35,
            height: 1.1,
            slab_depth: 0.21,
            // Half the 1435 mm gauge plus half the 73 mm head width.
            rail_y: 0.7175 + 0.0365,
            frame: Frame::Seed,
            smagorinsky: 0.1,
            van_driest: false,
            dt: 1e-4,
            viscosity: 1.5e-5,
            density: 1.225,
        }
    }

    fn check(&self) -> Result<(), FlowError> {
        check_range("les.inlet_speed", self.speed, 1e-3, 400.0)?;
        check_range("les.grid.spacing", self.spacing, 1e-4, 0.2)?;
        check_range("les.grid.z_stretch", self.z_stretch, 1.0, 1.2)?;
        check_range("les.grid.upstream", self.upstream, 0.5, 20.0)?;
        check_range("les.grid.downstream", self.downstream, 0.5, 50.0)?;
        check_range("les.grid.half_width", self.half_width, 0.1, 10.0)?;
        check_range("les.grid.height", self.height, 0.95, 20.0)?;
        check_range("les.grid.slab_depth", self.slab_depth, 0.18, 1.0)?;
        check_positive("les.dt", self.dt)?;
        check_positive("air.viscosity", self.viscosity)?;
        check_positive("air.density", self.density)?;
        Ok(())
    }

    /// The grid: uniform in x and y; z uniform or growing upwards from the slab.
    pub fn grid(&self) -> Result<Grid, FlowError> {
        self.check()?;
        let h = self.spacing;
        let lx = self.upstream + self.downstream;
        let ly = 2.0 * self.half_width;
        let nx = (lx / h).round().max(2.0) as usize;
        let ny = (ly / h).round().max(2.0) as usize;
        let (z0, z1) = (-self.slab_depth, self.height);
        let z = if self.z_stretch == 1.0 {
            let nz = ((z1 - z0) / h).round().max(2.0) as usize;
            Grid::geometric_z(z0, z1, nz, 1.0)?
        } else {
            Grid::clustered_z(
                z0,
                z1,
                [z0, z0 + (self.slab_depth + 0.05).min(z1 - z0)],
                h,
                self.z_stretch,
            )?
        };
        Grid::stretched(
            nx,
            ny,
            [-self.upstream, self.rail_y - self.half_width, z0],
            [nx as f64 * h, ny as f64 * h],
            z,
        )
    }

    /// The immersed solids: rail, wheel and axle, with the frame's motion.
    pub fn solids(&self) -> Vec<Box<dyn ImmersedSolid>> {
        let r = wheel_dims::ROLLING_RADIUS;
        let (rail_motion, wheel_motion) = match self.frame {
            Frame::Seed => (SolidMotion::Fixed, SolidMotion::Fixed),
            Frame::Train => (
                SolidMotion::Translating([self.speed, 0.0, 0.0]),
                SolidMotion::Rotating {
                    centre: [0.0, 0.0, r],
                    omega: [0.0, -self.speed / r, 0.0],
                },
            ),
        };
        let rail: Vec<[f64; 2]> = chn60_profile()
            .iter()
            .map(|p| [p[0] + self.rail_y, p[1]])
            .collect();
        // The wheel polygon is (axial a, radial r) with a = 0 at the rim's back face; the
        // taping line (a = 70 mm) stands over the rail centre line.
        let wheel: Vec<[f64; 2]> = crh3_wheel_profile().iter().map(|p| [p[1], p[0]]).collect();
        let hub_y = self.rail_y - wheel_dims::TAPING_LINE;
        vec![
            Box::new(ExtrudedProfile::new(
                "rail",
                rail,
                [f64::NEG_INFINITY, f64::INFINITY],
                rail_motion,
            )),
            Box::new(RevolvedProfile::new(
                "wheel",
                wheel,
                [0.0, hub_y, r],
                1,
                wheel_motion,
            )),
            Box::new(Cylinder {
                centre: [0.0, hub_y, r],
                axis: 1,
                radius: wheel_dims::BORE_RADIUS,
                motion: wheel_motion,
            }),
        ]
    }

    /// The flow configuration: velocity inlet, pressure outlet, slip sides and top,
    /// no-slip slab (moving with the ground in the train frame), Smagorinsky.
    pub fn config(&self) -> Result<FlowConfig, FlowError> {
        let floor = match self.frame {
            Frame::Seed => Boundary::NoSlip,
            Frame::Train => Boundary::MovingWall([self.speed, 0.0, 0.0]),
        };
        Ok(FlowConfig {
            grid: self.grid()?,
            boundaries: Boundaries {
                faces: [
                    [
                        Boundary::uniform_inlet([self.speed, 0.0, 0.0]),
                        Boundary::PressureOutlet,
                    ],
                    [Boundary::Slip, Boundary::Slip],
                    [floor, Boundary::Slip],
                ],
            },
            viscosity: self.viscosity,
            density: self.density,
            smagorinsky: Some(Smagorinsky {
                coefficient: self.smagorinsky,
                van_driest: self.van_driest,
            }),
            time_step: TimeStep::Fixed(self.dt),
            blow_up_velocity: 20.0 * self.speed,
        })
    }

    /// Build the solver, started from the uniform inflow (an impulsive start).
    pub fn build(&self) -> Result<FlowSolver, FlowError> {
        let mut s = FlowSolver::new(self.config()?, self.solids())?;
        let u = self.speed;
        s.set_velocity(|_| [u, 0.0, 0.0])?;
        Ok(s)
    }

    /// Default probe points: in the wheel–rail gap, the wake and beside the rail head.
    pub fn probes(&self) -> Vec<(String, [f64; 3])> {
        let y = self.rail_y;
        vec![
            ("gap_upstream".into(), [-0.25, y, 0.03]),
            ("contact_wake".into(), [0.3, y, 0.03]),
            ("wheel_wake".into(), [0.6, y, 0.3]),
            ("rail_side".into(), [0.0, y + 0.1, -0.05]),
            ("far_wake".into(), [1.2, y, 0.2]),
        ]
    }

    /// What this grid resolves (see [`Resolution`]).
    pub fn resolution(&self) -> Result<Resolution, FlowError> {
        let g = self.grid()?;
        let nu = self.viscosity;
        // Flat-plate turbulent skin friction over one wheel diameter, C_f = 0.0592 Re_x^(−1/5).
        let re_x = self.speed * 2.0 * wheel_dims::ROLLING_RADIUS / nu;
        let cf = 0.0592 * re_x.powf(-0.2);
        let u_tau = self.speed * (0.5 * cf).sqrt();
        let dzmin = g.min_spacing();
        Ok(Resolution {
            cells: g.cells(),
            dims: [g.nx, g.ny, g.nz],
            spacing: self.spacing,
            min_spacing: dzmin,
            friction_velocity: u_tau,
            first_cell_y_plus: 0.5 * dzmin * u_tau / nu,
            cutoff_frequency_4: self.speed / (4.0 * self.spacing),
            cutoff_frequency_8: self.speed / (8.0 * self.spacing),
            spacing_for_5khz: self.speed / (4.0 * 5000.0),
            cfl: self.speed * self.dt / dzmin,
        })
    }
}

/// Near-wall resolution and the resolved source spectrum of a wheel–rail grid.
#[derive(Debug, Clone, Serialize)]
pub struct Resolution {
    /// Cells.
    pub cells: usize,
    /// Cells per direction.
    pub dims: [usize; 3],
    /// Cell size Δx = Δy, m.
    pub spacing: f64,
    /// Smallest cell size, m.
    pub min_spacing: f64,
    /// Friction velocity u_τ = U √(C_f/2) estimated from the flat-plate law over a wheel diameter, m/s.
    pub friction_velocity: f64,
    /// y⁺ of the first cell centre, Δ/2 · u_τ/ν.
    pub first_cell_y_plus: f64,
    /// Cut-off frequency U/(4Δx) of eddies resolved by 4 cells, Hz.
    pub cutoff_frequency_4: f64,
    /// Cut-off frequency U/(8Δx) (8 cells per wavelength), Hz.
    pub cutoff_frequency_8: f64,
    /// Cell size that would resolve 5 kHz with 4 cells per wavelength, m.
    pub spacing_for_5khz: f64,
    /// CFL number U Δt / Δ_min of the inflow.
    pub cfl: f64,
}
