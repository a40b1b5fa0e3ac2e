//! Immersed solids: geometry, prescribed motion and Fadlun-type direct forcing.
//!
//! A solid is anything that answers [`ImmersedSolid`]: signed distance
//! (negative inside), closest surface point and the velocity of its material.
//! The forcing is built once from the geometry (the geometries here are
//! invariant under their own motion: a wheel spinning about its axle, a ground
//! or rail sliding along itself).

use crate::grid::Grid;
use serde::{Deserialize, Serialize};

/// Prescribed rigid motion of a solid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[non_exhaustive]
pub enum SolidMotion {
    /// At rest (the seed holds wheel, rail and slab fixed).
    #[default]
    Fixed,
    /// Translating with a uniform velocity, m/s (a moving ground).
    Translating([f64; 3]),
    /// Rotating with angular velocity ω (rad/s, vector) about an axis through `centre`.
    Rotating {
        /// A point on the axis, m.
        centre: [f64; 3],
        /// Angular velocity vector, rad/s.
        omega: [f64; 3],
    },
}

impl SolidMotion {
    /// Velocity of the material point at `p`, m/s.
    pub fn velocity(&self, p: [f64; 3]) -> [f64; 3] {
        match *self {
            SolidMotion::Fixed => [0.0; 3],
            SolidMotion::Translating(v) => v,
            SolidMotion::Rotating { centre, omega } => {
                let r = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
                [
                    omega[1] * r[2] - omega[2] * r[1],
                    omega[2] * r[0] - omega[0] * r[2],
                    omega[0] * r[1] - omega[1] * r[0],
                ]
            }
        }
    }
}

/// Geometry and motion of an immersed solid.
pub trait ImmersedSolid: Send + Sync {
    /// Signed distance to the surface, m: negative inside the solid.
    fn signed_distance(&self, p: [f64; 3]) -> f64;
    /// The closest point of the surface to `p`.
    fn closest_point(&self, p: [f64; 3]) -> [f64; 3];
    /// Velocity of the solid's material at `p`, m/s.
    fn velocity(&self, p: [f64; 3]) -> [f64; 3];
    /// An axis-aligned box containing the solid (None: unbounded), to skip far points.
    fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        None
    }
    /// Name for reports.
    fn name(&self) -> &str;
}

/// An axis-aligned box.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxSolid {
    /// Lower corner, m.
    pub min: [f64; 3],
    /// Upper corner, m.
    pub max: [f64; 3],
    /// Motion.
    pub motion: SolidMotion,
    /// Name.
    pub name: String,
}

impl ImmersedSolid for BoxSolid {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let mut q = [0.0; 3];
        for d in 0..3 {
            let c = 0.5 * (self.min[d] + self.max[d]);
            let h = 0.5 * (self.max[d] - self.min[d]);
            q[d] = (p[d] - c).abs() - h;
        }
        let outside = q.iter().map(|v| v.max(0.0).powi(2)).sum::<f64>().sqrt();
        let inside = q[0].max(q[1]).max(q[2]).min(0.0);
        outside + inside
    }
    fn closest_point(&self, p: [f64; 3]) -> [f64; 3] {
        let mut c = [0.0; 3];
        for d in 0..3 {
            c[d] = p[d].clamp(self.min[d], self.max[d]);
        }
        if self.signed_distance(p) < 0.0 {
            // Inside: project onto the nearest face.
            let mut best = (f64::INFINITY, 0, 0.0);
            for d in 0..3 {
                for f in [self.min[d], self.max[d]] {
                    if (p[d] - f).abs() < best.0 {
                        best = ((p[d] - f).abs(), d, f);
                    }
                }
            }
            c = p;
            c[best.1] = best.2;
        }
        c
    }
    fn velocity(&self, p: [f64; 3]) -> [f64; 3] {
        self.motion.velocity(p)
    }
    fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        Some((self.min, self.max))
    }
    fn name(&self) -> &str {
        &self.name
    }
}

/// A circular cylinder, infinite along one coordinate axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Cylinder {
    /// A point on the axis, m.
    pub centre: [f64; 3],
    /// The axis direction: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// Radius, m.
    pub radius: f64,
    /// Motion.
    pub motion: SolidMotion,
}

impl Cylinder {
    fn radial(&self, p: [f64; 3]) -> ([f64; 3], f64) {
        let mut r = [
            p[0] - self.centre[0],
            p[1] - self.centre[1],
            p[2] - self.centre[2],
        ];
        r[self.axis] = 0.0;
        let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        (r, n)
    }
}

impl ImmersedSolid for Cylinder {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        self.radial(p).1 - self.radius
    }
    fn closest_point(&self, p: [f64; 3]) -> [f64; 3] {
        let (r, n) = self.radial(p);
        let mut q = p;
        let e = if n > 0.0 {
            [r[0] / n, r[1] / n, r[2] / n]
        } else {
            unit_normal_to(self.axis)
        };
        for d in 0..3 {
            if d != self.axis {
                q[d] = self.centre[d] + self.radius * e[d];
            }
        }
        q
    }
    fn velocity(&self, p: [f64; 3]) -> [f64; 3] {
        self.motion.velocity(p)
    }
    fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        let mut lo = [f64::NEG_INFINITY; 3];
        let mut hi = [f64::INFINITY; 3];
        for d in 0..3 {
            if d != self.axis {
                lo[d] = self.centre[d] - self.radius;
                hi[d] = self.centre[d] + self.radius;
            }
        }
        Some((lo, hi))
    }
    fn name(&self) -> &str {
        "cylinder"
    }
}

fn unit_normal_to(axis: usize) -> [f64; 3] {
    let mut e = [0.0; 3];
    e[(axis + 1) % 3] = 1.0;
    e
}

/// A closed polygon in a plane (no repeated closing vertex needed).
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    /// Vertices in order (either orientation).
    pub vertices: Vec<[f64; 2]>,
}

impl Polygon {
    /// Signed distance (negative inside) and the closest boundary point.
    pub fn distance(&self, p: [f64; 2]) -> (f64, [f64; 2]) {
        let v = &self.vertices;
        let n = v.len();
        let mut best = (f64::INFINITY, p);
        let mut inside = false;
        for a in 0..n {
            let (p0, p1) = (v[a], v[(a + 1) % n]);
            let e = [p1[0] - p0[0], p1[1] - p0[1]];
            let len2 = e[0] * e[0] + e[1] * e[1];
            let t = if len2 > 0.0 {
                (((p[0] - p0[0]) * e[0] + (p[1] - p0[1]) * e[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = [p0[0] + t * e[0], p0[1] + t * e[1]];
            let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
            if d2 < best.0 {
                best = (d2, q);
            }
            // Crossing number for the inside test.
            if (p0[1] > p[1]) != (p1[1] > p[1]) {
                let x = p0[0] + (p[1] - p0[1]) / (p1[1] - p0[1]) * (p1[0] - p0[0]);
                if p[0] < x {
                    inside = !inside;
                }
            }
        }
        let d = best.0.sqrt();
        (if inside { -d } else { d }, best.1)
    }

    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for v in &self.vertices {
            for d in 0..2 {
                lo[d] = lo[d].min(v[d]);
                hi[d] = hi[d].max(v[d]);
            }
        }
        (lo, hi)
    }
}

/// A polygon profile in the (y, z) plane extruded along x (the rail).
#[derive(Debug, Clone, PartialEq)]
pub struct ExtrudedProfile {
    /// The profile, vertices (y, z) in m.
    pub profile: Polygon,
    /// Extent along x, m (use ±∞ for a rail through the whole box).
    pub x_range: [f64; 2],
    /// Motion.
    pub motion: SolidMotion,
    /// Name.
    pub name: String,
}

impl ExtrudedProfile {
    /// An extrusion of `vertices` (y, z) over `x_range`.
    pub fn new(
        name: &str,
        vertices: Vec<[f64; 2]>,
        x_range: [f64; 2],
        motion: SolidMotion,
    ) -> ExtrudedProfile {
        ExtrudedProfile {
            profile: Polygon { vertices },
            x_range,
            motion,
            name: name.into(),
        }
    }
}

impl ImmersedSolid for ExtrudedProfile {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let (d2, _) = self.profile.distance([p[1], p[2]]);
        let c = 0.5 * (self.x_range[0] + self.x_range[1]);
        let dx = if self.x_range[0].is_finite() && self.x_range[1].is_finite() {
            (p[0] - c).abs() - 0.5 * (self.x_range[1] - self.x_range[0])
        } else {
            (self.x_range[0] - p[0]).max(p[0] - self.x_range[1])
        };
        combine(d2, dx)
    }
    fn closest_point(&self, p: [f64; 3]) -> [f64; 3] {
        let (d2, q) = self.profile.distance([p[1], p[2]]);
        let dx = (self.x_range[0] - p[0]).max(p[0] - self.x_range[1]);
        let x = p[0].clamp(self.x_range[0], self.x_range[1]);
        if d2 <= 0.0 && dx > d2 {
            // Nearest to an end cap.
            let cap = if p[0] - self.x_range[0] < self.x_range[1] - p[0] {
                self.x_range[0]
            } else {
                self.x_range[1]
            };
            [cap, p[1], p[2]]
        } else if d2 > 0.0 {
            [x, q[0], q[1]]
        } else {
            [p[0], q[0], q[1]]
        }
    }
    fn velocity(&self, p: [f64; 3]) -> [f64; 3] {
        self.motion.velocity(p)
    }
    fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        let (lo, hi) = self.profile.bounds();
        Some((
            [self.x_range[0], lo[0], lo[1]],
            [self.x_range[1], hi[0], hi[1]],
        ))
    }
    fn name(&self) -> &str {
        &self.name
    }
}

/// A polygon profile in the (radius, axial) half-plane revolved about an axis (the wheel).
#[derive(Debug, Clone, PartialEq)]
pub struct RevolvedProfile {
    /// The profile, vertices (r, a): distance from the axis and axial position, m (r ≥ 0).
    pub profile: Polygon,
    /// A point on the axis (a = 0 there), m.
    pub centre: [f64; 3],
    /// The axis direction: 0 = x, 1 = y (an axle across the track), 2 = z.
    pub axis: usize,
    /// Motion (a wheel spins with `SolidMotion::Rotating` about the same axis).
    pub motion: SolidMotion,
    /// Name.
    pub name: String,
}

impl RevolvedProfile {
    /// A revolution of `vertices` (r, a) about the coordinate axis `axis` through `centre`.
    pub fn new(
        name: &str,
        vertices: Vec<[f64; 2]>,
        centre: [f64; 3],
        axis: usize,
        motion: SolidMotion,
    ) -> RevolvedProfile {
        RevolvedProfile {
            profile: Polygon { vertices },
            centre,
            axis,
            motion,
            name: name.into(),
        }
    }

    fn local(&self, p: [f64; 3]) -> ([f64; 3], f64, f64) {
        let mut r = [
            p[0] - self.centre[0],
            p[1] - self.centre[1],
            p[2] - self.centre[2],
        ];
        let a = r[self.axis];
        r[self.axis] = 0.0;
        let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        (r, n, a)
    }
}

impl ImmersedSolid for RevolvedProfile {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let (_, r, a) = self.local(p);
        self.profile.distance([r, a]).0
    }
    fn closest_point(&self, p: [f64; 3]) -> [f64; 3] {
        let (rv, r, _) = self.local(p);
        let (_, q) = self.profile.distance([r, self.local(p).2]);
        let e = if r > 0.0 {
            [rv[0] / r, rv[1] / r, rv[2] / r]
        } else {
            unit_normal_to(self.axis)
        };
        let mut out = [0.0; 3];
        for d in 0..3 {
            out[d] = self.centre[d] + q[0] * e[d];
        }
        out[self.axis] = self.centre[self.axis] + q[1];
        out
    }
    fn velocity(&self, p: [f64; 3]) -> [f64; 3] {
        self.motion.velocity(p)
    }
    fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        let (lo, hi) = self.profile.bounds();
        let rmax = hi[0];
        let mut bl = [0.0; 3];
        let mut bh = [0.0; 3];
        for d in 0..3 {
            bl[d] = self.centre[d] - rmax;
            bh[d] = self.centre[d] + rmax;
        }
        bl[self.axis] = self.centre[self.axis] + lo[1];
        bh[self.axis] = self.centre[self.axis] + hi[1];
        Some((bl, bh))
    }
    fn name(&self) -> &str {
        &self.name
    }
}

/// Signed distance of the intersection of a 2-D solid (distance `a`) and a slab (distance `b`).
fn combine(a: f64, b: f64) -> f64 {
    if a > 0.0 && b > 0.0 {
        (a * a + b * b).sqrt()
    } else {
        a.max(b)
    }
}

/// One forced velocity point: `u[idx] = u_s + (u[nbr] − u_s)·weight` (weight 0 inside the solid).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ForcingPoint {
    pub idx: usize,
    pub nbr: usize,
    pub weight: f64,
    pub surface_velocity: f64,
    pub solid: usize,
}

/// Build the direct-forcing list of velocity component `c` on the unknown faces
/// `lo..=hi` (padded indices per direction).
pub(crate) fn build_forcing(
    grid: &Grid,
    solids: &[Box<dyn ImmersedSolid>],
    c: usize,
    lo: [usize; 3],
    hi: [usize; 3],
) -> Vec<ForcingPoint> {
    if solids.is_empty() {
        return vec![];
    }
    let s = grid.strides();
    let len = grid.padded_len();
    let margin = 3.0
        * grid
            .dx
            .max(grid.dy)
            .max(grid.dz[1..=grid.nz].iter().cloned().fold(0.0, f64::max));
    // Signed distance and owning solid at every face of component c (ghosts included, for neighbours).
    let mut phi = vec![f64::INFINITY; len];
    let mut owner = vec![0usize; len];
    for k in 0..grid.nz + 2 {
        for j in 0..grid.ny + 2 {
            for i in 0..grid.nx + 2 {
                let x = grid.face_position(c, i, j, k);
                let q = grid.idx(i, j, k);
                for (n, solid) in solids.iter().enumerate() {
                    if let Some((bl, bh)) = solid.bounds() {
                        if (0..3).any(|d| x[d] < bl[d] - margin || x[d] > bh[d] + margin) {
                            continue;
                        }
                    }
                    let d = solid.signed_distance(x);
                    if d < phi[q] {
                        phi[q] = d;
                        owner[q] = n;
                    }
                }
            }
        }
    }
    let spacing = |d: usize, k: usize, up: bool| -> f64 {
        match d {
            0 => grid.dx,
            1 => grid.dy,
            _ => {
                // Distance between neighbouring component-c points along z.
                if c == 2 {
                    if up {
                        grid.dz[(k + 1).min(grid.nz + 1)]
                    } else {
                        grid.dz[k]
                    }
                } else if up {
                    grid.dzc[k.min(grid.nz)]
                } else {
                    grid.dzc[k.saturating_sub(1)]
                }
            }
        }
    };
    let mut out = vec![];
    for k in lo[2]..=hi[2] {
        for j in lo[1]..=hi[1] {
            for i in lo[0]..=hi[0] {
                let q = grid.idx(i, j, k);
                let x = grid.face_position(c, i, j, k);
                let n = owner[q];
                if phi[q] < 0.0 {
                    out.push(ForcingPoint {
                        idx: q,
                        nbr: q,
                        weight: 0.0,
                        surface_velocity: solids[n].velocity(x)[c],
                        solid: n,
                    });
                    continue;
                }
                if !phi[q].is_finite() {
                    continue;
                }
                // Interface point: a grid-line neighbour lies inside. Pick the line
                // most aligned with the surface normal.
                let xs = solids[n].closest_point(x);
                let nrm: Vec<f64> = (0..3).map(|d| x[d] - xs[d]).collect();
                let mut best: Option<(f64, usize, bool)> = None;
                for d in 0..3 {
                    for up in [false, true] {
                        let qn = if up { q + s[d] } else { q - s[d] };
                        if phi[qn] < 0.0 {
                            // Solid on the `up` side: the outward normal points the other way.
                            let align = if up { -nrm[d] } else { nrm[d] };
                            if best.is_none_or(|b| align > b.0) {
                                best = Some((align, d, up));
                            }
                        }
                    }
                }
                let Some((_, d, up)) = best else { continue };
                let qs = if up { q + s[d] } else { q - s[d] };
                let qf = if up { q - s[d] } else { q + s[d] };
                let h_solid = spacing(d, k, up);
                let h_fluid = spacing(d, k, !up);
                // Distance from the point to the surface along the line, from the distance field.
                let a = h_solid * phi[q] / (phi[q] - phi[qs]);
                if phi[qf] < 0.0 {
                    // A body thinner than two cells: hold the point at the solid velocity.
                    out.push(ForcingPoint {
                        idx: q,
                        nbr: q,
                        weight: 0.0,
                        surface_velocity: solids[n].velocity(x)[c],
                        solid: n,
                    });
                    continue;
                }
                let mut xsurf = x;
                xsurf[d] += if up { a } else { -a };
                out.push(ForcingPoint {
                    idx: q,
                    nbr: qf,
                    weight: a / (a + h_fluid),
                    surface_velocity: solids[n].velocity(xsurf)[c],
                    solid: n,
                });
            }
        }
    }
    out
}
