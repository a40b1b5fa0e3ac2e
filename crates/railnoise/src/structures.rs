//! The seed's FE structures built from a scenario: the 920 mm wheel with its unsprung mass and
//! the CHN60 rail on fasteners on the CRTS II slab track (or on rigid ground).
//!
//! One place for the scenario → `railnoise_structure::SeedStructure` mapping, shared by
//! `railnoise receptance|modes` and the axle-box validation.

use railnoise_structure::{
    ElasticMaterial, FastenerLayout, Foundation, PeriodicTrack, SeedStructure, SlabLayer,
    StructureError, TrackParameters,
};

use crate::Scenario;

/// Default wheel element size in the profile, m.
pub const WHEEL_ELEMENT_SIZE: f64 = 0.04;
/// Default rail element size along x, m.
pub const RAIL_ELEMENT_SIZE: f64 = 0.1;

/// What the rail's fasteners stand on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TrackFoundation {
    /// The scenario's slab, CA mortar and base plate.
    Slab,
    /// Rigid ground (for comparison with analytic discretely supported rails).
    Rigid,
}

/// An elastic material of the scenario (`name` is the scenario key, for errors).
pub fn material(
    m: &crate::scenario::Material,
    name: &str,
) -> Result<ElasticMaterial, StructureError> {
    ElasticMaterial::new(
        name,
        m.youngs_modulus,
        m.poisson_ratio,
        m.density,
        m.loss_factor,
    )
}

fn layer(l: &crate::scenario::Layer, name: &str) -> Result<SlabLayer, StructureError> {
    Ok(SlabLayer {
        material: material(&l.material, name)?,
        width: l.width,
        thickness: l.thickness,
    })
}

/// The FE wheel: element size `h` in the profile (default [`WHEEL_ELEMENT_SIZE`]) and about
/// two elements of that size around the circumference per `h` (24 to 360 cells).
pub fn seed_wheel(s: &Scenario, h: Option<f64>) -> Result<SeedStructure, StructureError> {
    let w = &s.wheel;
    let h = h.unwrap_or(WHEEL_ELEMENT_SIZE);
    let n_theta = ((2.0 * std::f64::consts::PI * 0.46 / (2.0 * h)).ceil() as usize).clamp(24, 360);
    SeedStructure::wheel(
        material(&w.material, "wheel.material")?,
        w.unsprung_mass,
        h,
        n_theta,
    )
}

/// The scenario's track parameters and pad layout; rail element size `h`
/// along x (default [`RAIL_ELEMENT_SIZE`]).
pub fn track_parameters(
    s: &Scenario,
    h: Option<f64>,
    foundation: TrackFoundation,
) -> Result<(TrackParameters, FastenerLayout), StructureError> {
    let st = &s.slab_track;
    let foundation = match foundation {
        TrackFoundation::Rigid => Foundation::Rigid,
        TrackFoundation::Slab => Foundation::Slab {
            slab: layer(&st.slab, "slab_track.slab")?,
            mortar: layer(&st.mortar, "slab_track.mortar")?,
            base_plate: layer(&st.base_plate, "slab_track.base_plate")?,
        },
    };
    let p = TrackParameters {
        rail: material(&s.rail.material, "rail.material")?,
        fastener_stiffness: s.fastener.stiffness,
        fastener_damping: s.fastener.damping,
        spacing: s.fastener.spacing,
        spans: st.spans as usize,
        foundation,
        element_size: h.unwrap_or(RAIL_ELEMENT_SIZE),
        section_element_size: 0.03,
        slab_element_size: 0.3,
    };
    // the pad spread over the scenario's `fastener.springs` parallel springs
    let layout = FastenerLayout::Springs(s.fastener.springs as usize);
    Ok((p, layout))
}

/// The FE track: rail element size `h` along x (default [`RAIL_ELEMENT_SIZE`]).
pub fn seed_track(
    s: &Scenario,
    h: Option<f64>,
    foundation: TrackFoundation,
) -> Result<SeedStructure, StructureError> {
    let (p, layout) = track_parameters(s, h, foundation)?;
    SeedStructure::track_with_layout(&p, layout)
}

/// The infinite periodic track: one fastener span of [`seed_track`]'s model
/// as a Floquet–Bloch cell.
pub fn periodic_track(
    s: &Scenario,
    h: Option<f64>,
    foundation: TrackFoundation,
) -> Result<PeriodicTrack, StructureError> {
    let (p, layout) = track_parameters(s, h, foundation)?;
    PeriodicTrack::seed(&p, layout)
}

/// The key of an FE structure built by [`seed_wheel`] or [`seed_track`]: every scenario field
/// they read, the element size and the foundation, so a stored sweep of one structure never
/// answers for another (a 100× stiffer fastener gives another key).
pub fn structure_key(
    s: &Scenario,
    which: StructureKind,
    h: Option<f64>,
) -> Result<crate::store::StageKey, crate::store::StoreError> {
    match which {
        StructureKind::Wheel => crate::store::StageKey::new(
            "fe-wheel",
            1,
            &(&s.wheel, h.unwrap_or(WHEEL_ELEMENT_SIZE)),
            &[],
        ),
        StructureKind::Track(foundation) => crate::store::StageKey::new(
            "fe-track",
            1,
            &(
                &s.rail,
                &s.fastener,
                &s.slab_track,
                matches!(foundation, TrackFoundation::Slab),
                h.unwrap_or(RAIL_ELEMENT_SIZE),
            ),
            &[],
        ),
    }
}

/// Which FE structure of the seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StructureKind {
    /// The wheel with its unsprung mass.
    Wheel,
    /// The track on the given foundation.
    Track(TrackFoundation),
}
