//! The seed track as an infinite periodic structure: one fastener span of
//! rail, pads and slab strip ([`PeriodicTrack::seed`]) as a
//! [`PeriodicCell`], its point and transfer receptances, decay rates and
//! span-by-span displacement and surface velocity fields.
//!
//! The cell runs from x = −L/2 to L/2 with the fastener at x = 0, so a load
//! at x = 0 is above a support and one at x = −L/2 (the left face) is at
//! mid-span. Its end faces carry no constraint; the slab base stays fixed
//! and y = 0 stays a symmetry plane, as in the 8-span model.

use railnoise_core::{c64, CoreError, Receptance};

use crate::model::StructuralModel;
use crate::periodic::{BlochWave, Condensed, FaceResponse, PeriodicCell};
use crate::receptance::ReceptanceTable;
use crate::seed::{track_model, FaceVelocity, FastenerLayout, TrackParameters};
use crate::StructureError;

/// How the infinite-structure response is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FloquetMethod {
    /// Semi-infinite condensation by cyclic reduction: exact to round-off.
    Exact,
    /// Inverse Floquet transform by the trapezoid rule with this many κ points.
    Trapezoid(usize),
}

/// One fastener span of the seed track as a periodic cell.
pub struct PeriodicTrack {
    /// "rail" (rigid foundation) or "track" (on the slab).
    pub name: String,
    /// The cell model (space, materials, springs, constraints).
    pub model: StructuralModel,
    /// The periodic cell.
    pub cell: PeriodicCell,
    /// Lateral position of the rail centre line, m.
    pub rail_y: f64,
    /// Face sets that radiate.
    pub radiating: Vec<String>,
}

/// One frequency of the infinite track for a set of loads.
pub struct PeriodicSolution {
    /// The cell condensed to its faces.
    pub condensed: Condensed,
    /// Face response per load.
    pub fields: Vec<FaceResponse>,
}

impl PeriodicTrack {
    /// One span (`params.spacing`) of the track of `params` (its `spans` is
    /// ignored), pads spread as `layout` says.
    pub fn seed(params: &TrackParameters, layout: FastenerLayout) -> Result<Self, StructureError> {
        let mut p = params.clone();
        p.spans = 1;
        let t = track_model(&p, layout)?;
        let name = if t.slab { "track" } else { "rail" };
        Self::from_model(name, t.model, t.length, t.rail_y, t.radiating)
    }

    /// A periodic track from a cell model spanning x ∈ [−length/2, length/2]:
    /// the nodes of the two end faces are paired by (y, z); every node of
    /// one face needs a partner on the other, with the same constraints.
    pub fn from_model(
        name: &str,
        model: StructuralModel,
        length: f64,
        rail_y: f64,
        radiating: Vec<String>,
    ) -> Result<Self, StructureError> {
        crate::error::check_positive("periodic cell length", length)?;
        let nodes = model.space.nodes();
        let tol = 1e-9 * length.max(1.0);
        let half = 0.5 * length;
        let lefts = model.space.nodes_where(|x| (x[0] + half).abs() <= tol);
        let rights = model.space.nodes_where(|x| (x[0] - half).abs() <= tol);
        let key = |n: usize| {
            let p = nodes[n];
            ((p[1] / tol).round() as i64, (p[2] / tol).round() as i64)
        };
        let mut by_yz: std::collections::HashMap<(i64, i64), usize> = Default::default();
        for &n in &lefts {
            by_yz.insert(key(n), n);
        }
        let red = model.reduction()?;
        let (mut left, mut right) = (Vec::new(), Vec::new());
        let mismatch = |n: usize, reason: String| StructureError::PeriodicFaces {
            node: n,
            position: nodes[n],
            reason,
        };
        for &r in &rights {
            // round-off in y, z may straddle a rounding boundary: look at the neighbours
            let (ky, kz) = key(r);
            let l = (-1..=1)
                .flat_map(|dy| (-1..=1).map(move |dz| (ky + dy, kz + dz)))
                .find_map(|k| by_yz.remove(&k))
                .ok_or_else(|| {
                    mismatch(
                        r,
                        format!("no node at the same (y, z) on the face x = {}", -half),
                    )
                })?;
            for c in 0..3 {
                match (red.reduced(model.dof(l, c)), red.reduced(model.dof(r, c))) {
                    (Some(a), Some(b)) => {
                        left.push(a);
                        right.push(b);
                    }
                    (None, None) => {}
                    _ => {
                        return Err(mismatch(
                            r,
                            format!(
                            "component {c} is constrained on one end face only (partner node {l})"
                        ),
                        ))
                    }
                }
            }
        }
        if let Some((_, &n)) = by_yz.iter().next() {
            return Err(mismatch(
                n,
                format!("no node at the same (y, z) on the face x = {half}"),
            ));
        }
        let assembled = model.assemble()?;
        let cell = PeriodicCell::new(assembled.matrices, assembled.reduction, length, left, right)?;
        Ok(Self {
            name: name.into(),
            model,
            cell,
            rail_y,
            radiating,
        })
    }

    /// Span (fastener spacing) L, m.
    pub fn length(&self) -> f64 {
        self.cell.length
    }

    /// The full DOF of the vertical displacement of the rail-top node
    /// nearest (x, rail_y, 0), x in [−L/2, L/2] (0: above the fastener;
    /// −L/2: mid-span).
    pub fn rail_top_dof(&self, x: f64) -> Result<usize, StructureError> {
        let half = 0.5 * self.length();
        crate::error::check_range("load position x in the span", x, -half, half)?;
        let nodes = self.model.space.nodes();
        let d = |n: usize| {
            let p = nodes[n];
            (p[0] - x).powi(2) + (p[1] - self.rail_y).powi(2) + p[2] * p[2]
        };
        let n = (0..nodes.len())
            .min_by(|&a, &b| d(a).total_cmp(&d(b)))
            .ok_or_else(|| StructureError::BadIndex {
                what: "node".into(),
                index: 0,
                count: 0,
            })?;
        Ok(self.model.dof(n, 2))
    }

    /// A unit load on full DOF `dof` as a cell load (reduced DOFs).
    pub fn unit_load(&self, dof: usize) -> Result<Vec<c64>, StructureError> {
        let red = &self.cell.reduction;
        let r = red.reduced(dof).ok_or_else(|| StructureError::BadIndex {
            what: "load DOF (it is constrained or does not exist)".into(),
            index: dof,
            count: red.n_full(),
        })?;
        let mut f = vec![c64::new(0.0, 0.0); red.n_reduced()];
        f[r] = c64::new(1.0, 0.0);
        Ok(f)
    }

    /// The infinite track at `frequency_hz` under unit loads on the full
    /// DOFs `load_dofs` (each in span 0), each solved alone.
    pub fn solve(
        &self,
        frequency_hz: f64,
        load_dofs: &[usize],
        method: FloquetMethod,
    ) -> Result<PeriodicSolution, StructureError> {
        let loads = load_dofs
            .iter()
            .map(|&d| self.unit_load(d))
            .collect::<Result<Vec<_>, _>>()?;
        let condensed = self.cell.condense(frequency_hz, &loads)?;
        let fields = (0..loads.len())
            .map(|l| match method {
                FloquetMethod::Exact => self.cell.infinite(&condensed, l),
                FloquetMethod::Trapezoid(n) => self.cell.floquet(&condensed, l, n),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PeriodicSolution { condensed, fields })
    }

    /// Displacement at full DOF `dof` of span `n` (span 0 holds the load),
    /// for load `load` of `sol`, m/N.
    pub fn displacement(
        &self,
        sol: &PeriodicSolution,
        load: usize,
        dof: usize,
        n: i64,
    ) -> Result<c64, StructureError> {
        let u = self.span_displacement(sol, load, n)?;
        u.get(dof).copied().ok_or_else(|| StructureError::BadIndex {
            what: "output DOF".into(),
            index: dof,
            count: u.len(),
        })
    }

    /// Full nodal displacements (3 per node of the cell, m/N) of span `n`.
    pub fn span_displacement(
        &self,
        sol: &PeriodicSolution,
        load: usize,
        n: i64,
    ) -> Result<Vec<c64>, StructureError> {
        let field = sol
            .fields
            .get(load)
            .ok_or_else(|| StructureError::BadIndex {
                what: "periodic load".into(),
                index: load,
                count: sol.fields.len(),
            })?;
        let r = self.cell.span_response(&sol.condensed, field, load, n)?;
        Ok(self.cell.reduction.expand(&r))
    }

    /// Normal velocity of the faces of `set` in spans `spans` for a force
    /// `force` (N) of load `load`, centroids shifted to each span's place.
    pub fn surface_normal_velocity(
        &self,
        sol: &PeriodicSolution,
        load: usize,
        set: &str,
        spans: std::ops::RangeInclusive<i64>,
        force: c64,
    ) -> Result<Vec<FaceVelocity>, StructureError> {
        if !self.radiating.iter().any(|s| s == set) {
            return Err(StructureError::MissingName {
                what: "radiating face set".into(),
                name: set.into(),
                available: self.radiating.join(", "),
            });
        }
        let mut out = Vec::new();
        for n in spans {
            let mut u = self.span_displacement(sol, load, n)?;
            u.iter_mut().for_each(|v| *v *= force);
            let mut faces = crate::seed::face_normal_velocities(
                &self.model.space,
                set,
                sol.condensed.frequency_hz,
                &u,
            )?;
            faces
                .iter_mut()
                .for_each(|f| f.centroid[0] += n as f64 * self.length());
            out.extend(faces);
        }
        Ok(out)
    }

    /// Vertical receptance at distances `distances` (m, ≥ 0 or < 0) along the
    /// rail top from a unit vertical force at x_load in the span, per
    /// frequency (distance 0: the point receptance).
    pub fn transfer(
        &self,
        frequencies_hz: &[f64],
        x_load: f64,
        distances: &[f64],
        method: FloquetMethod,
    ) -> Result<Vec<Vec<c64>>, StructureError> {
        use rayon::prelude::*;
        let load = self.rail_top_dof(x_load)?;
        // the output positions are checked once, before any frequency is solved
        let at = self.rail_top_outputs(x_load, distances)?;
        frequencies_hz
            .par_iter()
            .map(|&f| {
                let sol = self.solve(f, &[load], method)?;
                self.transfer_at(&sol, 0, &at)
            })
            .collect()
    }

    /// The same as [`Self::transfer`] for one solved frequency: the rail-top
    /// responses of load `load` of `sol` (loaded at x_load, as
    /// [`Self::rail_top_dof`]`(x_load)` was) at `distances`, m/N.
    pub fn transfer_in(
        &self,
        sol: &PeriodicSolution,
        load: usize,
        x_load: f64,
        distances: &[f64],
    ) -> Result<Vec<c64>, StructureError> {
        let at = self.rail_top_outputs(x_load, distances)?;
        self.transfer_at(sol, load, &at)
    }

    /// (span, reduced rail-top DOF) of each distance from x_load.
    fn rail_top_outputs(
        &self,
        x_load: f64,
        distances: &[f64],
    ) -> Result<Vec<(i64, usize)>, StructureError> {
        let half = 0.5 * self.length();
        let red = &self.cell.reduction;
        distances
            .iter()
            .map(|&d| {
                let x = x_load + d;
                let n = ((x + half) / self.length()).floor();
                let local = (x - n * self.length()).clamp(-half, half);
                let dof = self.rail_top_dof(local)?;
                red.reduced(dof)
                    .map(|r| (n as i64, r))
                    .ok_or_else(|| StructureError::BadIndex {
                        what: "output DOF (constrained)".into(),
                        index: dof,
                        count: red.n_full(),
                    })
            })
            .collect()
    }

    fn transfer_at(
        &self,
        sol: &PeriodicSolution,
        load: usize,
        at: &[(i64, usize)],
    ) -> Result<Vec<c64>, StructureError> {
        let field = sol
            .fields
            .get(load)
            .ok_or_else(|| StructureError::BadIndex {
                what: "periodic load".into(),
                index: load,
                count: sol.fields.len(),
            })?;
        let lo = at.iter().map(|a| a.0).min().unwrap_or(0);
        let hi = at.iter().map(|a| a.0).max().unwrap_or(0) + 1;
        let faces = field.faces(lo, hi);
        at.iter()
            .map(|&(n, r)| {
                let k = (n - lo) as usize;
                self.cell
                    .dof_response(&sol.condensed, load, n, &faces[k], &faces[k + 1], r)
            })
            .collect()
    }

    /// Point receptance at the rail top at x_load in the span, per frequency.
    pub fn point_receptance(
        &self,
        frequencies_hz: &[f64],
        x_load: f64,
        method: FloquetMethod,
    ) -> Result<ReceptanceTable, StructureError> {
        let a = self.transfer(frequencies_hz, x_load, &[0.0], method)?;
        let pts: Vec<(f64, c64)> = frequencies_hz
            .iter()
            .zip(&a)
            .map(|(&f, r)| (f, r[0]))
            .collect();
        ReceptanceTable::new(&format!("{} periodic FE", self.name), &pts)
    }

    /// The pinned–pinned frequency, Hz: of the undamped antiperiodic
    /// (κ = π/L) modes found about `near_hz`, the vertical rail bending
    /// mode that keeps the rail still above the fastener, i.e. the largest
    /// |u_z| at mid-span (the end face) over |u_z| above the fastener plus
    /// |u_y| at mid-span, all at the rail top.
    pub fn pinned_pinned_frequency(&self, near_hz: f64) -> Result<f64, StructureError> {
        let modes = self.cell.real_bloch_modes(true, 12, near_hz)?;
        let half = 0.5 * self.length();
        let (mid_z, sup_z) = (self.rail_top_dof(-half)?, self.rail_top_dof(0.0)?);
        let mid_y = mid_z - 1;
        let red = &self.cell.reduction;
        let at = |shape: &[f64], d: usize| red.reduced(d).map_or(0.0, |r| shape[r].abs());
        modes
            .iter()
            .map(|m| {
                let score = at(&m.shape, mid_z)
                    / (at(&m.shape, sup_z) + at(&m.shape, mid_y) + f64::MIN_POSITIVE);
                (score, m.frequency_hz)
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|x| x.1)
            .ok_or_else(|| StructureError::NotConverged {
                what: "antiperiodic Bloch modes".into(),
                iterations: 0,
                detail: "no mode found".into(),
            })
    }

    /// The Bloch waves decaying towards +x at `frequency_hz`, least decaying first.
    pub fn bloch_waves(&self, frequency_hz: f64) -> Result<Vec<BlochWave>, StructureError> {
        self.cell.condense(frequency_hz, &[])?.bloch_waves()
    }
}

/// The infinite periodic track's point receptance as core's [`Receptance`]:
/// each frequency solved on demand (exact semi-infinite condensation), so the
/// FE chain can take it in place of the 8-span model's table.
pub struct PeriodicReceptance {
    track: std::sync::Arc<PeriodicTrack>,
    load_dof: usize,
}

impl PeriodicReceptance {
    /// The receptance of `track` at the rail top at x_load in the span.
    pub fn new(track: std::sync::Arc<PeriodicTrack>, x_load: f64) -> Result<Self, StructureError> {
        let load_dof = track.rail_top_dof(x_load)?;
        Ok(Self { track, load_dof })
    }
}

impl Receptance for PeriodicReceptance {
    fn receptance(&self, frequency_hz: f64) -> Result<c64, CoreError> {
        let err = |e: StructureError| CoreError::OutOfRange {
            field: "frequency_hz".into(),
            value: frequency_hz,
            allowed: format!("a frequency the periodic track can solve ({e})"),
        };
        let sol = self
            .track
            .solve(frequency_hz, &[self.load_dof], FloquetMethod::Exact)
            .map_err(err)?;
        self.track
            .displacement(&sol, 0, self.load_dof, 0)
            .map_err(err)
    }
    fn name(&self) -> String {
        format!("{} periodic FE", self.track.name)
    }
}
