//! Structure → air, one way: the FE structure's nodal surface motion on a radiating face set
//! (rail, wheel, slab) becomes a normal-velocity source on the air's face set of the same
//! surface. The meshes do not conform (the air is a coarse Gmsh mesh refined per band, the
//! structure its own), so the map is `railnoise-coupling`'s [`OneWayTransfer`], built once
//! per refinement level:
//!
//! 1. closest-point interpolation: every quadrature point of the air face set takes the
//!    structure's velocity *vector* at the closest point of the structure surface
//!    (railnoise-mesh's `Transfer`), dotted with the air face's own normal;
//! 2. a per-face-set conservative correction: the volume velocity Q = ∫ v·n dS of the
//!    structure set, integrated on the structure's own faces over the part the air covers
//!    (the track is longer than the air: its quadrature points with |x| > length/2 are left
//!    out, [`Window`]), is restored on the air side by the uniform normal velocity of least
//!    L2 norm. After it the air side's volume velocity equals the structure's to round-off
//!    *relative to ∫|v_n| dS* (the rail and the wheel are closed bodies: their net Q is a small
//!    residual of their flux), which [`SurfaceMap::source`] checks and each band records
//!    ([`super::BandChecks::volume_velocity_defect`]).
//!
//! Not a mortar projection: where the two surfaces' geometry differ (the fixture's wheel sits
//! 1 mm lower than the structure's, its faceted rail a few mm off the profile) the local v_n
//! carries that geometric error; the net flux does not. The transfer is also measured per
//! component and band: ∮|v_n|² dS on the air side against the structure's own over the same
//! stretch of track ([`structure_normal_velocity_energy`]).

use railnoise_core::c64;
use railnoise_coupling::{
    OneWayTransfer, SurfaceMotion, SurfaceVelocitySource, TransferOptions, Window,
};
use railnoise_fem::FeSpace;
use railnoise_mesh::Mesh;
use railnoise_structure::SeedStructure;

use super::FeChainError;

/// The conservative map from one structure face set to one air face set.
pub struct SurfaceMap {
    /// The air face set.
    pub air_set: String,
    /// The map.
    pub transfer: OneWayTransfer,
    /// Largest distance between the two surfaces (both ways, within the window), m.
    pub max_gap: f64,
}

/// One component's transferred source and its conservation figures.
pub struct ChainSource {
    /// The acoustic source (an `AcousticSource`).
    pub source: SurfaceVelocitySource,
    /// |Q_air − Q_structure| / ∫|v_n| dS (0 for a surface at rest): round-off.
    pub volume_velocity_defect: f64,
}

impl ChainSource {
    /// Volume velocity the air side carries, ∮ v·n dS with n out of the structure, m³/s.
    pub fn air_volume_velocity(&self) -> c64 {
        self.source.air_volume_velocity()
    }

    /// ∮ |v_n|² dS on the air side, m⁴/s².
    pub fn normal_velocity_energy(&self) -> f64 {
        self.source.normal_velocity_energy()
    }
}

/// The largest gap between the two surfaces, in structure or air face sizes: the coarse air
/// levels facet the wheel by chords of up to 0.18 m (level 0: 11.6 mm from the structure's
/// wheel, 0.26 of its 45 mm faces); a wrong face set is metres away.
pub const MAX_GAP_RATIO: f64 = 1.0;

/// The transfer options of the chain: the structure's quadrature points within `window`.
fn options(window: Option<Window>) -> TransferOptions {
    TransferOptions {
        structure_window: window,
        max_gap_ratio: MAX_GAP_RATIO,
        ..TransferOptions::default()
    }
}

impl SurfaceMap {
    /// The map from `structure`'s face set `set` to the air set `air_set` of `air` (air
    /// density `density`, kg/m³), over the structure's points inside `window`.
    pub fn new(
        structure: &SeedStructure,
        set: &str,
        air: &FeSpace,
        air_set: &str,
        density: f64,
        window: Option<Window>,
    ) -> Result<Self, FeChainError> {
        Self::from_space(&structure.model.space, set, air, air_set, density, window)
    }

    /// The map from face set `set` of the surface mesh `source` (its displacement: 3 values
    /// per node, node-major) to the air set `air_set` of `air`.
    pub fn from_surface(
        source: &Mesh,
        set: &str,
        air: &FeSpace,
        air_set: &str,
        density: f64,
        window: Option<Window>,
    ) -> Result<Self, FeChainError> {
        let mut space = FeSpace::new(source.nodes.clone(), 3)?;
        for b in &source.face_set(set)?.blocks {
            if b.cell_type.dim() == 2 {
                space.add_faces(set, b.cell_type, b.connectivity.clone())?;
            }
        }
        Self::from_space(&space, set, air, air_set, density, window)
    }

    fn from_space(
        structure: &FeSpace,
        set: &str,
        air: &FeSpace,
        air_set: &str,
        density: f64,
        window: Option<Window>,
    ) -> Result<Self, FeChainError> {
        let transfer =
            OneWayTransfer::with_options(structure, set, air, air_set, density, &options(window))?;
        Ok(SurfaceMap {
            air_set: air_set.into(),
            max_gap: transfer.max_gap(),
            transfer,
        })
    }

    /// The source of the full structural displacement `full` (the structure space's DOFs,
    /// m) at angular frequency `omega`: v = iωu, volume velocity conserved.
    pub fn source(&self, full: &[c64], omega: f64) -> Result<ChainSource, FeChainError> {
        let source = self
            .transfer
            .source(omega, SurfaceMotion::Displacement(full))?;
        let scale = source.absolute_volume_velocity();
        let dq = (source.air_volume_velocity() - source.volume_velocity()).norm();
        let volume_velocity_defect = if scale > 0.0 { dq / scale } else { 0.0 };
        Ok(ChainSource {
            source,
            volume_velocity_defect,
        })
    }
}

/// The structure's own ∫ |v_n|² dS over the faces of `set` whose centroid lies within
/// |x| ≤ `half_length`, m⁴/s² (the air side's [`ChainSource::normal_velocity_energy`]
/// should match it: wheel and rail are closed bodies, so their net volume velocity nearly
/// cancels and is no measure of the transfer).
pub fn structure_normal_velocity_energy(
    s: &SeedStructure,
    set: &str,
    frequency_hz: f64,
    full: &[c64],
    half_length: f64,
) -> Result<f64, FeChainError> {
    Ok(s.face_normal_velocities(set, frequency_hz, full)?
        .iter()
        .filter(|f| f.centroid[0].abs() <= half_length)
        .map(|f| f.normal_velocity.norm_sqr() * f.area)
        .sum())
}
