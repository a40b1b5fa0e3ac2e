//! The FE chain's track (`track.model`, `run --track`): per band, the track's point
//! receptance a_r at the contact and its displacement on the rail and slab surfaces that
//! face the air, from one of two models of the same CHN60 rail on fasteners on the CRTS II
//! slab (one mesh recipe, [`crate::structures::track_parameters`]):
//!
//! - **`fe-8-span`** ([`ChainTrack::Finite`]): the finite model of `slab_track.spans` spans
//!   (the seed's 8) with symmetric ends, contact at mid-span x = 0; one Krylov solve per
//!   band gives the full nodal displacement u, a_r = u at the contact DOF;
//! - **`periodic`** ([`ChainTrack::Periodic`]): the infinite track from one fastener span
//!   ([`railnoise_structure::PeriodicTrack`], exact semi-infinite condensation). The contact
//!   sits at x = 0 of the chain at mid-span (cell x = −L/2) or above a fastener (cell x = 0),
//!   as `track.contact` says; span n of the cell lies at chain x = x_cell + nL − x_load. The
//!   inverse Floquet transform gives each span's full nodal displacement; the spans that
//!   cover the air's length (two spans today: n = −1, 0 at mid-span, −1..1 above a support)
//!   are laid end to end as one surface mesh ([`periodic_surface`]), and the air's face sets
//!   take it through the same conservative transfer as the finite model
//!   ([`super::transfer::SurfaceMap::from_surface`]), over the stretch under the air.
//!
//! A periodic run also evaluates the finite model's a_r and both models' decay rates (EN 15461
//! estimator on the rail-top transfer receptances; the finite model's sum stops at its end,
//! `slab_track.spans`/2 spans from the contact) per band, for the report's comparison
//! ([`TrackModels`]); the finite model costs one Krylov model, little beside the acoustics.
//!
//! Surface quantities per unit force (the chain scales them by the contact force): the
//! structure-side normal velocities of the rail and slab faces, centroids in chain
//! coordinates, over the finite model's length (`slab_track.spans` spans) for both models, so
//! the surface-averaged velocities compare like with like.

use std::ops::RangeInclusive;

use railnoise_core::c64;
use railnoise_coupling::Window;
use railnoise_fem::FeSpace;
use railnoise_mesh::{CellBlock, Mesh};
use railnoise_structure::{FaceVelocity, FloquetMethod, PeriodicTrack, SeedStructure};
use serde::{Deserialize, Serialize};

use super::transfer::SurfaceMap;
use super::{phasor, FeChainError, Phasor};
use crate::scenario::{ContactPosition, FeTrackModel};
use crate::structures::{periodic_track, seed_track, TrackFoundation};
use crate::Scenario;

/// The track's radiating face set on the rail.
pub const RAIL_FACES: &str = "rail_surface";
/// The track's radiating face set on the slab.
pub const SLAB_FACES: &str = "track_surface";

/// The two track models' receptances and decay rates at one band (periodic runs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackModels {
    /// Periodic (infinite) track point receptance at the contact, m/N.
    pub periodic_receptance: Phasor,
    /// The finite model's (`slab_track.spans` spans) at its mid-span contact, m/N.
    pub finite_receptance: Phasor,
    /// Periodic track decay rate, EN 15461 estimator out to 66 spans, dB/m.
    pub periodic_decay_rate_db_per_m: f64,
    /// The finite model's, the estimator's sum stopped at the model's end, dB/m.
    pub finite_decay_rate_db_per_m: f64,
}

/// The infinite periodic track as the chain uses it.
pub struct PeriodicChainTrack {
    /// The cell.
    pub track: PeriodicTrack,
    /// The load's place in the cell: −L/2 (mid-span) or 0 (above the fastener), m.
    pub x_load: f64,
    load_dof: usize,
    /// Spans laid under the air (the transfer's source).
    pub air_spans: RangeInclusive<i64>,
    /// Spans over the finite model's length (surface averages).
    pub model_spans: RangeInclusive<i64>,
    /// Half the finite model's length, m.
    half_length: f64,
    /// The finite model beside it (comparison only; `None`: not compared).
    pub finite: Option<FiniteTrack>,
}

/// The finite model and its rail-top DOFs for the decay rate.
pub struct FiniteTrack {
    /// The model.
    pub structure: SeedStructure,
    /// (distance from the contact m, full DOF of u_z at the rail top) within the model.
    rail_top: Vec<(f64, usize)>,
    /// Half the model's length, m.
    pub half_length: f64,
}

/// The chain's track model.
pub enum ChainTrack {
    /// `fe-8-span`: the finite model.
    Finite(Box<FiniteTrack>),
    /// `periodic`: the infinite track from one span (with the finite model for comparison).
    Periodic(Box<PeriodicChainTrack>),
}

/// Spans n whose cell [nL − x_load − L/2, nL − x_load + L/2] overlaps [−half, half].
fn covering_spans(length: f64, x_load: f64, half: f64) -> RangeInclusive<i64> {
    let lo = ((x_load - 0.5 * length - half) / length + 1e-9).floor() as i64 + 1;
    let hi = ((x_load + 0.5 * length + half) / length - 1e-9).ceil() as i64 - 1;
    lo..=hi
}

impl FiniteTrack {
    fn new(s: &Scenario, h: Option<f64>) -> Result<Self, FeChainError> {
        let structure = seed_track(s, h, TrackFoundation::Slab)?;
        let half_length = 0.5 * f64::from(s.slab_track.spans) * s.fastener.spacing;
        let nodes = structure.model.space.nodes();
        let contact =
            *nodes
                .get(structure.contact_dof / 3)
                .ok_or_else(|| FeChainError::AirMesh {
                    message: "the track's contact node is not in its mesh".into(),
                })?;
        let tol = 1e-9 * half_length.max(1.0);
        let line: Vec<usize> = (0..nodes.len())
            .filter(|&n| {
                (nodes[n][1] - contact[1]).abs() <= tol && (nodes[n][2] - contact[2]).abs() <= tol
            })
            .collect();
        let rail_top = railnoise_rolling::track::en15461_positions(s.fastener.spacing)
            .into_iter()
            .filter(|&x| x <= half_length + tol)
            .filter_map(|x| {
                line.iter()
                    .min_by(|&&a, &&b| (nodes[a][0] - x).abs().total_cmp(&(nodes[b][0] - x).abs()))
                    .map(|&n| (x, 3 * n + 2))
            })
            .collect();
        Ok(FiniteTrack {
            structure,
            rail_top,
            half_length,
        })
    }

    /// Full displacement per unit upward contact force.
    fn unit(&self, f: f64) -> Result<Vec<c64>, FeChainError> {
        Ok(self
            .structure
            .harmonic_displacement(f, c64::new(1.0, 0.0))?)
    }

    /// a_r and the decay rate from the unit displacement.
    fn receptance_and_decay(&self, u: &[c64]) -> (c64, f64) {
        let at = |d: usize| u.get(d).copied().unwrap_or_default();
        let a_r = at(self.structure.contact_dof);
        let (x, a): (Vec<f64>, Vec<c64>) = self.rail_top.iter().map(|&(x, d)| (x, at(d))).unzip();
        let decay = if a.len() >= 2 && a[0].norm() > 0.0 {
            railnoise_rolling::track::en15461_decay_rate(&x, &a)
        } else {
            f64::NAN
        };
        (a_r, decay)
    }
}

/// The surface mesh of the cell's face sets `sets` repeated over `spans`, span n shifted by
/// nL + `shift` along x; node k of span index j (from the range's start) is j·n_cell + k.
pub fn periodic_surface(
    track: &PeriodicTrack,
    sets: &[&str],
    spans: RangeInclusive<i64>,
    shift: f64,
) -> Result<Mesh, FeChainError> {
    let space = &track.model.space;
    let cell = space.nodes();
    let n_cell = cell.len();
    let mut m = Mesh::new();
    let spans: Vec<i64> = spans.collect();
    m.nodes = spans
        .iter()
        .flat_map(|&n| {
            let dx = n as f64 * track.length() + shift;
            cell.iter().map(move |p| [p[0] + dx, p[1], p[2]])
        })
        .collect();
    for set in sets {
        let mut blocks = Vec::new();
        for fb in space.face_set(set)? {
            let ct = fb.element();
            if ct.dim() != 2 {
                continue;
            }
            let conn: Vec<usize> = (0..spans.len())
                .flat_map(|j| {
                    (0..fb.len())
                        .flat_map(move |k| fb.nodes(k).iter().map(move |&x| x + j * n_cell))
                })
                .collect();
            blocks.push(CellBlock::new(ct, conn));
        }
        m.add_face_set(set, blocks)?;
    }
    Ok(m)
}

/// One band of the track, per unit upward contact force.
pub struct TrackBand {
    /// The chain model's point receptance at the contact, m/N.
    pub receptance: c64,
    /// Displacement on the maps' source nodes, m/N.
    unit: Vec<c64>,
    /// Rail and slab faces (chain coordinates), normal velocity per newton.
    faces: [Vec<FaceVelocity>; 2],
    /// Both models side by side (periodic runs).
    pub models: Option<TrackModels>,
}

impl TrackBand {
    /// The displacement on the maps' source nodes for a contact force `force` (N, up).
    pub fn displacement(&self, force: c64) -> Vec<c64> {
        self.unit.iter().map(|u| *u * force).collect()
    }

    /// The structure-side faces of set `k` (0 rail, 1 slab) per unit force, chain
    /// coordinates (x from the contact).
    pub fn faces(&self, k: usize) -> &[FaceVelocity] {
        self.faces.get(k).map_or(&[], Vec::as_slice)
    }

    /// The structure-side faces of face set `k` (0 rail, 1 slab) with |x| ≤ `half`.
    fn within(&self, k: usize, half: f64) -> impl Iterator<Item = &FaceVelocity> {
        self.faces
            .get(k)
            .into_iter()
            .flatten()
            .filter(move |f| f.centroid[0].abs() <= half)
    }

    /// Surface mean-square normal velocity of set `k` (0 rail, 1 slab) over the finite
    /// model's length for an rms force `force` (N), (m/s)².
    pub fn mean_square_velocity(&self, k: usize, force: f64) -> f64 {
        let (e, a) = self.within(k, f64::INFINITY).fold((0.0, 0.0), |(e, a), f| {
            (e + f.normal_velocity.norm_sqr() * f.area, a + f.area)
        });
        if a > 0.0 {
            force * force * e / a
        } else {
            0.0
        }
    }

    /// ∫|v_n|² dS of set `k` over |x| ≤ `half` for an rms force `force`, m⁴/s².
    pub fn normal_velocity_energy(&self, k: usize, force: f64, half: f64) -> f64 {
        force
            * force
            * self
                .within(k, half)
                .map(|f| f.normal_velocity.norm_sqr() * f.area)
                .sum::<f64>()
    }

    /// Volume velocity ∫ v_n dS of set `k` over |x| ≤ `half` (n out of the structure) for a
    /// force `force`, m³/s.
    pub fn volume_velocity(&self, k: usize, force: c64, half: f64) -> c64 {
        force
            * self
                .within(k, half)
                .map(|f| f.normal_velocity * f.area)
                .sum::<c64>()
    }
}

impl PeriodicChainTrack {
    /// The periodic track of `s` (whatever its `track.model`): the contact as
    /// `track.contact` says, rail element size `h` along x, `air_length` the 3-D air's
    /// length (the spans laid under it; 0 for none), the finite model beside it when
    /// `compare`.
    pub fn new(
        s: &Scenario,
        h: Option<f64>,
        air_length: f64,
        compare: bool,
    ) -> Result<Self, FeChainError> {
        let track = periodic_track(s, h, TrackFoundation::Slab)?;
        let l = track.length();
        let x_load = match s.track.contact {
            ContactPosition::MidSpan => -0.5 * l,
            ContactPosition::Support => 0.0,
        };
        for set in [RAIL_FACES, SLAB_FACES] {
            if !track.radiating.iter().any(|r| r == set) {
                return Err(railnoise_structure::StructureError::MissingName {
                    what: "radiating face set of the periodic cell".into(),
                    name: set.into(),
                    available: track.radiating.join(", "),
                }
                .into());
            }
        }
        let load_dof = track.rail_top_dof(x_load)?;
        let half_length = 0.5 * f64::from(s.slab_track.spans) * s.fastener.spacing;
        let air_spans = covering_spans(l, x_load, 0.5 * air_length);
        let model_spans = covering_spans(l, x_load, half_length);
        let finite = if compare {
            Some(FiniteTrack::new(s, h)?)
        } else {
            None
        };
        Ok(PeriodicChainTrack {
            track,
            x_load,
            load_dof,
            air_spans,
            model_spans,
            half_length,
            finite,
        })
    }

    /// The full DOF of the contact (the rail top at `x_load` in the cell).
    pub fn load_dof(&self) -> usize {
        self.load_dof
    }

    /// Half the finite model's length (`slab_track.spans` spans), m: the stretch the
    /// surface averages are taken over.
    pub fn half_length(&self) -> f64 {
        self.half_length
    }

    /// Where span n's cell coordinate x lands in the chain: x + `shift(n)`, shift(n) =
    /// nL − x_load (the contact at chain x = 0).
    pub fn shift(&self, n: i64) -> f64 {
        n as f64 * self.track.length() - self.x_load
    }

    /// The infinite track at `f` Hz under a unit upward force at the contact, exact
    /// semi-infinite condensation: (the solution, the point receptance a_r m/N, span 0's
    /// full nodal displacement m/N).
    pub fn unit_solution(
        &self,
        f: f64,
    ) -> Result<(railnoise_structure::PeriodicSolution, c64, Vec<c64>), FeChainError> {
        let sol = self
            .track
            .solve(f, &[self.load_dof], FloquetMethod::Exact)?;
        let u0 = self.track.span_displacement(&sol, 0, 0)?;
        let a_r = u0.get(self.load_dof).copied().ok_or(
            railnoise_structure::StructureError::BadIndex {
                what: "contact DOF of the periodic cell".into(),
                index: self.load_dof,
                count: u0.len(),
            },
        )?;
        Ok((sol, a_r, u0))
    }
}

impl ChainTrack {
    /// The scenario's track model: rail element size `h` along x (default
    /// [`crate::structures::RAIL_ELEMENT_SIZE`]); `air_length`: the air's length along x, m.
    /// A periodic run builds the finite model too, for the comparison.
    pub fn build(s: &Scenario, h: Option<f64>, air_length: f64) -> Result<Self, FeChainError> {
        match s.track.model {
            FeTrackModel::Fe8Span => Ok(ChainTrack::Finite(Box::new(FiniteTrack::new(s, h)?))),
            FeTrackModel::Periodic => Self::periodic(s, h, air_length, true),
        }
    }

    /// The periodic track of `s` (whatever its `track.model`), with the finite model beside
    /// it when `compare`.
    pub fn periodic(
        s: &Scenario,
        h: Option<f64>,
        air_length: f64,
        compare: bool,
    ) -> Result<Self, FeChainError> {
        Ok(ChainTrack::Periodic(Box::new(PeriodicChainTrack::new(
            s, h, air_length, compare,
        )?)))
    }

    /// The model's scenario name.
    pub fn model(&self) -> FeTrackModel {
        match self {
            ChainTrack::Finite(_) => FeTrackModel::Fe8Span,
            ChainTrack::Periodic(_) => FeTrackModel::Periodic,
        }
    }

    /// The conservative maps of the rail and the slab onto the air's face sets `air_sets`
    /// (rail, slab) of `air` (air density `density`), over the track's stretch |x| ≤
    /// `half_length` under the air.
    pub fn maps(
        &self,
        air: &FeSpace,
        air_sets: [&str; 2],
        density: f64,
        half_length: f64,
    ) -> Result<[SurfaceMap; 2], FeChainError> {
        let w = Some(Window::x_range(-half_length, half_length));
        match self {
            ChainTrack::Finite(t) => Ok([
                SurfaceMap::new(&t.structure, RAIL_FACES, air, air_sets[0], density, w)?,
                SurfaceMap::new(&t.structure, SLAB_FACES, air, air_sets[1], density, w)?,
            ]),
            ChainTrack::Periodic(p) => {
                let m = periodic_surface(
                    &p.track,
                    &[RAIL_FACES, SLAB_FACES],
                    p.air_spans.clone(),
                    -p.x_load,
                )?;
                Ok([
                    SurfaceMap::from_surface(&m, RAIL_FACES, air, air_sets[0], density, w)?,
                    SurfaceMap::from_surface(&m, SLAB_FACES, air, air_sets[1], density, w)?,
                ])
            }
        }
    }

    /// The track at `f` Hz per unit upward contact force.
    pub fn band(&self, f: f64) -> Result<TrackBand, FeChainError> {
        match self {
            ChainTrack::Finite(t) => {
                let unit = t.unit(f)?;
                let (receptance, _) = t.receptance_and_decay(&unit);
                let faces = [
                    t.structure.face_normal_velocities(RAIL_FACES, f, &unit)?,
                    t.structure.face_normal_velocities(SLAB_FACES, f, &unit)?,
                ];
                Ok(TrackBand {
                    receptance,
                    unit,
                    faces,
                    models: None,
                })
            }
            ChainTrack::Periodic(p) => {
                let t = &p.track;
                let sol = t.solve(f, &[p.load_dof], FloquetMethod::Exact)?;
                let positions = railnoise_rolling::track::en15461_positions(t.length());
                let a = t.transfer_in(&sol, 0, p.x_load, &positions)?;
                let receptance = a.first().copied().unwrap_or_default();
                let periodic_decay = railnoise_rolling::track::en15461_decay_rate(&positions, &a);
                let mut unit = Vec::new();
                for n in p.air_spans.clone() {
                    unit.extend(t.span_displacement(&sol, 0, n)?);
                }
                let shifted = |set: &str| -> Result<Vec<FaceVelocity>, FeChainError> {
                    let mut v = t.surface_normal_velocity(
                        &sol,
                        0,
                        set,
                        p.model_spans.clone(),
                        c64::new(1.0, 0.0),
                    )?;
                    v.iter_mut().for_each(|x| x.centroid[0] -= p.x_load);
                    Ok(v.into_iter()
                        .filter(|x| x.centroid[0].abs() <= p.half_length + 1e-9)
                        .collect())
                };
                let faces = [shifted(RAIL_FACES)?, shifted(SLAB_FACES)?];
                let models = match &p.finite {
                    Some(fin) => {
                        let (a8, d8) = fin.receptance_and_decay(&fin.unit(f)?);
                        Some(TrackModels {
                            periodic_receptance: phasor(receptance),
                            finite_receptance: phasor(a8),
                            periodic_decay_rate_db_per_m: periodic_decay,
                            finite_decay_rate_db_per_m: d8,
                        })
                    }
                    None => None,
                };
                Ok(TrackBand {
                    receptance,
                    unit,
                    faces,
                    models,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::covering_spans;
    use crate::scenario::FeTrackModel;

    #[test]
    fn the_band_key_names_the_track_model() {
        // a periodic band's artifact must not answer for an 8-span run
        let o = super::super::FeOptions::default();
        let x = railnoise_mesh::Axis::uniform(0.0, 1.0, 1).unwrap();
        let mesh =
            railnoise_mesh::box_mesh(&x, &x, &x, railnoise_mesh::CellType::Hex8, "air").unwrap();
        let mut s = crate::Scenario::seed();
        let bands = s.bands.band_set().unwrap();
        let levels = vec![1; bands.len()];
        let r_ms = vec![1e-12; bands.len()];
        let key = |s: &crate::Scenario| {
            super::super::band_keys(s, &o, &mesh, &bands, &levels, &r_ms).unwrap()[0].clone()
        };
        let k8 = key(&s);
        s.track.model = FeTrackModel::Periodic;
        let kp = key(&s);
        assert_ne!(k8.hash(), kp.hash());
        s.track.contact = crate::scenario::ContactPosition::Support;
        assert_ne!(kp.hash(), key(&s).hash());
    }

    #[test]
    fn the_spans_under_the_air_cover_its_length_and_no_more() {
        let l = 0.65;
        // mid-span load (cell x = −L/2): cells at [nL, (n+1)L]
        assert_eq!(covering_spans(l, -0.5 * l, l), -1..=0);
        assert_eq!(covering_spans(l, -0.5 * l, 4.0 * l), -4..=3);
        // above a support: cells at [nL − L/2, nL + L/2]
        assert_eq!(covering_spans(l, 0.0, l), -1..=1);
        assert_eq!(covering_spans(l, 0.0, 0.2 * l), 0..=0);
    }
}
