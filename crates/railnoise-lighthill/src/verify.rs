//! The verification cases behind `railnoise verify quadrupole|vortex-pair`, and the
//! U⁸ and taper checks of the tests. Each runs the whole chain — velocities on a grid →
//! [`LighthillAccumulator`] (or T̂ directly) → [`SourceMapping`] → FE with infinite
//! elements — and compares with the closed forms of [`crate::exact`].

use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Instant;

use railnoise_core::{c64, Air};
use railnoise_flow::Grid;
use railnoise_helmholtz::infinite::Envelope;
use serde::Serialize;

use crate::accumulator::{LighthillAccumulator, Tensor6};
use crate::domain::{ball_octant, disk_slab, graded_points, AcousticDomain};
use crate::error::{check_range, LighthillError};
use crate::exact::{corotating_pair, gaussian_quadrupole, lamb_oseen};
use crate::images::{ImageIntegral, RigidPlane};
use crate::mapping::SourceMapping;
use crate::region::SourceRegion;
use crate::welch::WelchPlan;

const MEMORY: u64 = 2 << 30;

/// Options of the Gaussian-quadrupole case.
#[derive(Debug, Clone, Serialize)]
pub struct QuadrupoleOptions {
    /// Gaussian width σ, m.
    pub sigma: f64,
    /// kσ.
    pub k_sigma: f64,
    /// Radius of the FE ball (the infinite elements' base), in σ.
    pub radius_sigmas: f64,
    /// FE cells per σ (Q2) at the centre.
    pub cells_per_sigma: f64,
    /// Source-grid cells per σ.
    pub grid_cells_per_sigma: f64,
    /// Radial order of the infinite elements.
    pub ie_order: usize,
}

impl Default for QuadrupoleOptions {
    fn default() -> Self {
        QuadrupoleOptions {
            sigma: 0.1,
            k_sigma: 1.0,
            radius_sigmas: 3.5,
            cells_per_sigma: 3.0,
            grid_cells_per_sigma: 8.0,
            ie_order: 4,
        }
    }
}

/// Result of the Gaussian-quadrupole case.
#[derive(Debug, Clone, Serialize)]
pub struct QuadrupoleReport {
    /// max over far-field receivers (r = 50σ) of |p − p_exact| / max |p_exact|.
    pub rel_error_far_field: f64,
    /// max |20 log10(|p|/|p_exact|)| over the far-field receivers within 20 dB of the maximum.
    pub directivity_max_error_db: f64,
    /// max relative error at r = 5σ (near field, radial expansion of the infinite elements).
    pub rel_error_near: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Acoustic DOFs.
    pub ndof: usize,
    /// Quadrature points carrying the source.
    pub source_points: usize,
    /// Seconds to build the source mapping.
    pub mapping_s: f64,
    /// Seconds to evaluate the source's right-hand side.
    pub rhs_s: f64,
    /// Seconds to factorise and solve.
    pub solve_s: f64,
}

/// The quadrupole's tensor A_ij, Pa: a general diagonal (longitudinal and lateral parts,
/// non-zero trace), even in x, y, z so the octant with rigid symmetry planes holds it.
pub const QUADRUPOLE_A: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, -0.5, 0.0], [0.0, 0.0, 0.25]];

fn far_directions() -> Vec<[f64; 3]> {
    let mut d = vec![];
    for it in 0..=4 {
        for ip in 0..=4 {
            let (th, ph) = (PI / 2.0 * it as f64 / 4.0, PI / 2.0 * ip as f64 / 4.0);
            if it == 0 && ip > 0 {
                continue;
            }
            d.push([th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()]);
        }
    }
    d
}

/// T̂_ij = A_ij exp(−|x − centre|²/σ²) ([`QUADRUPOLE_A`]) at the cell centres of `r`.
fn gaussian_tensor(r: &SourceRegion, sigma: f64, centre: [f64; 3]) -> Vec<Tensor6<c64>> {
    let zero = c64::new(0.0, 0.0);
    let mut t = vec![[zero; 6]; r.len()];
    for c in 0..r.n[2] {
        for b in 0..r.n[1] {
            for a in 0..r.n[0] {
                let x = r.centre(a, b, c);
                let d2: f64 = (0..3).map(|k| (x[k] - centre[k]).powi(2)).sum();
                let g = (-d2 / (sigma * sigma)).exp();
                t[r.index(a, b, c)] = [
                    c64::new(QUADRUPOLE_A[0][0] * g, 0.0),
                    c64::new(QUADRUPOLE_A[1][1] * g, 0.0),
                    c64::new(QUADRUPOLE_A[2][2] * g, 0.0),
                    zero,
                    zero,
                    zero,
                ];
            }
        }
    }
    t
}

/// max |p − e| / max |e|, and max |20 log10(|p|/|e|)| over the receivers within 20 dB of
/// the maximum: the far-field and directivity errors of a computed field `p` against the
/// exact `e`.
fn far_field_errors(p: &[c64], e: &[c64]) -> (f64, f64) {
    let emax = e.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let rel = p
        .iter()
        .zip(e)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max)
        / emax;
    let db = p
        .iter()
        .zip(e)
        .filter(|(_, b)| b.norm() >= 0.1 * emax)
        .map(|(a, b)| (20.0 * (a.norm() / b.norm()).log10()).abs())
        .fold(0.0, f64::max);
    (rel, db)
}

fn ball_points(radius: f64, h0: f64) -> Vec<f64> {
    graded_points(radius, 0.6 * radius, h0, 1.25, 2.0 * h0, false)
}

/// A grid of `per` cells per `unit` covering [−2h, r_max + h] in every direction.
fn octant_grid(r_max: f64, h: f64) -> Result<Grid, LighthillError> {
    let n = ((r_max + 3.0 * h) / h).ceil() as usize;
    Ok(Grid::uniform([n; 3], [-2.0 * h; 3], [n as f64 * h; 3])?)
}

/// Gaussian quadrupole T̂_ij = A_ij e^{−r²/σ²} on a Cartesian source grid, mapped onto an FE
/// ball octant with infinite elements; far field against [`gaussian_quadrupole`].
pub fn quadrupole(o: &QuadrupoleOptions) -> Result<QuadrupoleReport, LighthillError> {
    check_range("sigma", o.sigma, 1e-4, 1e3)?;
    check_range("k_sigma", o.k_sigma, 1e-3, 4.0)?;
    check_range("radius_sigmas", o.radius_sigmas, 2.0, 10.0)?;
    check_range("cells_per_sigma", o.cells_per_sigma, 1.0, 12.0)?;
    check_range("grid_cells_per_sigma", o.grid_cells_per_sigma, 2.0, 32.0)?;
    let air = Air::default();
    let s = o.sigma;
    let k = o.k_sigma / s;
    let f = k * air.speed_of_sound / (2.0 * PI);
    let radius = o.radius_sigmas * s;
    let mesh = ball_octant(radius, &ball_points(radius, s / o.cells_per_sigma))?;
    let mut dom = AcousticDomain::new(
        &mesh,
        air,
        Envelope::Spherical { centre: [0.0; 3] },
        o.ie_order,
    )?;
    let h = s / o.grid_cells_per_sigma;
    let grid = octant_grid(radius, h)?;
    let region = SourceRegion::from_box(&grid, [-2.0 * h; 3], [radius + 2.0 * h; 3], 0.0)?;
    let t0 = Instant::now();
    let mapping = Arc::new(SourceMapping::new(dom.model().space(), region, None)?);
    let mapping_s = t0.elapsed().as_secs_f64();
    let r = mapping.region();
    let t = gaussian_tensor(r, s, [0.0; 3]);
    let t1 = Instant::now();
    let src = mapping.source(&t)?;
    let rhs_s = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    dom.factorise(f)?;
    let sol = dom.solve(2.0 * PI * f, &src)?;
    let solve_s = t2.elapsed().as_secs_f64();
    let dirs = far_directions();
    let err = |rr: f64| -> Result<(Vec<c64>, Vec<c64>), LighthillError> {
        let xs: Vec<[f64; 3]> = dirs
            .iter()
            .map(|d| [d[0] * rr, d[1] * rr, d[2] * rr])
            .collect();
        let p = dom.evaluate(&sol, &xs)?;
        let e = xs
            .iter()
            .map(|x| gaussian_quadrupole(QUADRUPOLE_A, s, k, *x))
            .collect();
        Ok((p, e))
    };
    let (p, e) = err(50.0 * s)?;
    let (rel_error_far_field, directivity_max_error_db) = far_field_errors(&p, &e);
    let (pn, en) = err(5.0 * s)?;
    let rel_error_near = far_field_errors(&pn, &en).0;
    Ok(QuadrupoleReport {
        rel_error_far_field,
        directivity_max_error_db,
        rel_error_near,
        frequency_hz: f,
        ndof: dom.model().n_dofs(),
        source_points: mapping.n_points(),
        mapping_s,
        rhs_s,
        solve_s,
    })
}

/// Result of the image-integral check ([`quadrupole_images`]).
#[derive(Debug, Clone, Serialize)]
pub struct ImageQuadrupoleReport {
    /// Source-grid cells per σ.
    pub grid_cells_per_sigma: f64,
    /// max |p − p_exact| / max |p_exact| over the far-field receivers (50σ).
    pub rel_error_far_field: f64,
    /// max |20 log10(|p|/|p_exact|)| over the receivers within 20 dB of the maximum.
    pub directivity_max_error_db: f64,
    /// Region cells.
    pub cells: usize,
}

/// The Gaussian quadrupole T̂_ij = A_ij e^{−|y − h e_z|²/σ²} at height h = `height_sigmas`·σ
/// above a rigid plane z = 0, by [`ImageIntegral`] over the region z ≥ 0 with the plane's
/// image, against the exact field of the source and its mirror image
/// ([`gaussian_quadrupole`] twice; A is diagonal, so the image tensor is A itself), at 50σ
/// in the directions of the upper half space.
pub fn quadrupole_images(
    k_sigma: f64,
    grid_cells_per_sigma: f64,
    height_sigmas: f64,
) -> Result<ImageQuadrupoleReport, LighthillError> {
    check_range("k_sigma", k_sigma, 1e-3, 4.0)?;
    check_range("grid_cells_per_sigma", grid_cells_per_sigma, 1.0, 16.0)?;
    check_range("height_sigmas", height_sigmas, 3.0, 20.0)?;
    let s = 0.1;
    let k = k_sigma / s;
    let z0 = height_sigmas * s;
    let half = 4.0 * s;
    let h = s / grid_cells_per_sigma;
    let n = (2.0 * half / h).round() as usize;
    let nz = ((z0 + half) / h).round() as usize;
    let grid = Grid::uniform(
        [n, n, nz],
        [-half, -half, 0.0],
        [2.0 * half, 2.0 * half, nz as f64 * h],
    )?;
    let region =
        SourceRegion::from_box(&grid, [-half, -half, 0.0], [half, half, nz as f64 * h], 0.0)?;
    let t = gaussian_tensor(&region, s, [0.0, 0.0, z0]);
    let integral = ImageIntegral::new(&region, &[RigidPlane { axis: 2, at: 0.0 }])?;
    let xs: Vec<[f64; 3]> = far_directions()
        .into_iter()
        .flat_map(|d| {
            // the upper half space: every octant's copy of the direction with z ≥ 0
            [[1.0, 1.0], [-1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]].map(|m| {
                [
                    m[0] * d[0] * 50.0 * s,
                    m[1] * d[1] * 50.0 * s,
                    d[2] * 50.0 * s,
                ]
            })
        })
        .collect();
    let p = integral.pressures(&t, k, &xs)?;
    let e: Vec<c64> = xs
        .iter()
        .map(|x| {
            gaussian_quadrupole(QUADRUPOLE_A, s, k, [x[0], x[1], x[2] - z0])
                + gaussian_quadrupole(QUADRUPOLE_A, s, k, [x[0], x[1], x[2] + z0])
        })
        .collect();
    let (rel_error_far_field, directivity_max_error_db) = far_field_errors(&p, &e);
    Ok(ImageQuadrupoleReport {
        grid_cells_per_sigma,
        rel_error_far_field,
        directivity_max_error_db,
        cells: region.len(),
    })
}

/// Options of the co-rotating vortex pair.
#[derive(Debug, Clone, Serialize)]
pub struct VortexPairOptions {
    /// Half-separation r₀ of the vortices, m.
    pub r0: f64,
    /// kr₀ of the radiated wave (sets Γ = kr₀·2πr₀c).
    pub k_r0: f64,
    /// Lamb–Oseen core radius over r₀.
    pub core_ratio: f64,
    /// Source-grid cells per r₀.
    pub grid_cells_per_r0: f64,
    /// Half-width of the source box, in r₀.
    pub source_half_width: f64,
    /// Tapered fraction of the source box at each end.
    pub taper: f64,
    /// Radius of the FE disk, in r₀.
    pub acoustic_radius: f64,
    /// FE cells (Q2) per r₀ at the centre.
    pub cells_per_r0: f64,
    /// Samples per acoustic period.
    pub samples_per_period: usize,
    /// Acoustic periods per Welch block.
    pub periods_per_block: usize,
    /// Welch blocks (50 % overlap).
    pub blocks: usize,
    /// Radial order of the infinite elements.
    pub ie_order: usize,
}

impl Default for VortexPairOptions {
    fn default() -> Self {
        VortexPairOptions {
            r0: 0.05,
            k_r0: 0.1,
            core_ratio: 0.3,
            grid_cells_per_r0: 8.0,
            source_half_width: 12.0,
            taper: 0.25,
            acoustic_radius: 14.0,
            cells_per_r0: 3.0,
            samples_per_period: 16,
            periods_per_block: 4,
            blocks: 3,
            ie_order: 8,
        }
    }
}

/// Result of the vortex-pair case.
#[derive(Debug, Clone, Serialize)]
pub struct VortexPairReport {
    /// max over receivers and Welch blocks of |p̂ − p̂_exact|/|p̂_exact| at the tone's bin
    /// (amplitude and phase, so the e^{−2iθ} pattern too).
    pub rel_error: f64,
    /// max |level error| over receivers of the Welch mean square over the kept bins, dB.
    pub level_error_db: f64,
    /// The same with one factorisation at the tone for all three bins (the band
    /// approximation), minus the per-bin result, max over receivers, dB.
    pub band_approximation_db: f64,
    /// Tone frequency 2Ω/2π, Hz.
    pub frequency_hz: f64,
    /// Circulation Γ, m²/s.
    pub circulation: f64,
    /// Mach number of the vortices' rotation, Ωr₀/c.
    pub mach: f64,
    /// Acoustic DOFs.
    pub ndof: usize,
    /// Source-grid cells.
    pub source_cells: usize,
    /// Seconds accumulating the samples.
    pub accumulate_s: f64,
    /// Seconds solving.
    pub solve_s: f64,
}

/// The 2-D acoustic setup in the y–z plane shared by the vortex cases.
struct SlabCase {
    dom: AcousticDomain,
    grid: Grid,
    thickness: f64,
}

fn slab_case(o: &VortexPairOptions, air: Air) -> Result<SlabCase, LighthillError> {
    // checked before the mesh is built
    check_range("source_region.taper", o.taper, 0.0, 0.5)?;
    check_range("r0", o.r0, 1e-4, 10.0)?;
    check_range("grid_cells_per_r0", o.grid_cells_per_r0, 2.0, 32.0)?;
    check_range("source_half_width", o.source_half_width, 2.0, 100.0)?;
    check_range(
        "acoustic_radius",
        o.acoustic_radius,
        o.source_half_width * 1.05,
        200.0,
    )?;
    let r0 = o.r0;
    let rad = o.acoustic_radius * r0;
    check_range("cells_per_r0", o.cells_per_r0, 0.5, 12.0)?;
    let h0 = r0 / o.cells_per_r0;
    let pts = graded_points(rad, 2.0 * r0, h0, 1.25, r0, true);
    let thickness = h0;
    let mesh = disk_slab(rad, &pts, thickness)?;
    let dom = AcousticDomain::new(&mesh, air, Envelope::cylinder_along_x(0.0, 0.0), o.ie_order)?;
    let h = r0 / o.grid_cells_per_r0;
    let l = o.source_half_width * r0;
    let n = (2.0 * l / h).round() as usize;
    let grid = Grid::uniform([1, n, n], [0.0, -l, -l], [thickness, 2.0 * l, 2.0 * l])?;
    Ok(SlabCase {
        dom,
        grid,
        thickness,
    })
}

fn plan_for(o: &VortexPairOptions, omega: f64) -> Result<(WelchPlan, usize), LighthillError> {
    check_range(
        "samples_per_period",
        o.samples_per_period as f64,
        4.0,
        256.0,
    )?;
    check_range("periods_per_block", o.periods_per_block as f64, 2.0, 64.0)?;
    check_range("blocks", o.blocks as f64, 1.0, 64.0)?;
    let period = 2.0 * PI / omega;
    let dt = period / o.samples_per_period as f64;
    let n = o.samples_per_period * o.periods_per_block;
    let k = o.periods_per_block;
    Ok((
        WelchPlan::new(n, 0.5, dt, vec![k - 1, k, k + 1], o.blocks)?,
        k,
    ))
}

/// Sample the 2-D velocity field `vel(t, y, z)` on the slab grid into the accumulator.
fn accumulate(
    acc: &mut LighthillAccumulator,
    grid: &Grid,
    samples: usize,
    dt: f64,
    density: f64,
    vel: impl Fn(f64, f64, f64) -> [f64; 2] + Sync,
) -> Result<(), LighthillError> {
    use rayon::prelude::*;
    let mut u = vec![[0.0; 3]; grid.cells()];
    for s in 0..samples {
        let t = s as f64 * dt;
        u.par_iter_mut().enumerate().for_each(|(q, v)| {
            let (j, k) = (q % grid.ny, q / grid.ny);
            let w = vel(t, grid.yc(j + 1), grid.zc(k + 1));
            *v = [0.0, w[0], w[1]];
        });
        acc.record(t, &u, density)?;
    }
    Ok(())
}

/// Receivers in the y–z plane at radius r and angle θ from +y towards +z.
fn slab_receivers(thickness: f64, radii: &[f64], angles_deg: &[f64]) -> Vec<([f64; 3], f64, f64)> {
    let mut v = vec![];
    for &r in radii {
        for &a in angles_deg {
            let th = a.to_radians();
            v.push(([0.5 * thickness, r * th.cos(), r * th.sin()], r, th));
        }
    }
    v
}

/// Per block and bin, the receiver pressures, factorising per bin (`per_bin`) or once at
/// `band_hz`.
fn solve_spectra(
    dom: &mut AcousticDomain,
    mapping: &Arc<SourceMapping>,
    acc: &LighthillAccumulator,
    xs: &[[f64; 3]],
    band_hz: Option<f64>,
) -> Result<Vec<Vec<Vec<c64>>>, LighthillError> {
    let plan = acc.plan();
    let blocks = acc.blocks();
    let mut out = vec![vec![vec![]; plan.bins.len()]; blocks.len()];
    for (b, &k) in plan.bins.iter().enumerate() {
        let f = plan.frequency(k);
        dom.factorise(band_hz.unwrap_or(f))?;
        for (i, blk) in blocks.iter().enumerate() {
            let src = mapping.source(&blk.spectra[b])?;
            let sol = dom.solve(2.0 * PI * f, &src)?;
            out[i][b] = dom.evaluate(&sol, xs)?;
        }
    }
    Ok(out)
}

/// Welch mean square per receiver: mean over blocks of Σ_bins |p̂|²/2.
pub fn mean_square(spectra: &[Vec<Vec<c64>>]) -> Vec<f64> {
    let nr = spectra
        .first()
        .and_then(|b| b.first())
        .map_or(0, |v| v.len());
    crate::welch::band_mean_square(
        spectra.iter().flatten().map(Vec::as_slice),
        nr,
        spectra.len(),
    )
}

/// The co-rotating Lamb–Oseen pair sampled on a grid, through the accumulator, the mapping
/// and the 2-D FE slab with cylindrical infinite elements, against [`corotating_pair`].
pub fn vortex_pair(o: &VortexPairOptions) -> Result<VortexPairReport, LighthillError> {
    check_range("k_r0", o.k_r0, 1e-3, 0.5)?;
    check_range("core_ratio", o.core_ratio, 0.05, 0.6)?;
    let air = Air::default();
    let (rho, c) = (air.density, air.speed_of_sound);
    let r0 = o.r0;
    let gamma = o.k_r0 * 2.0 * PI * r0 * c;
    let big_omega = gamma / (4.0 * PI * r0 * r0);
    let omega = 2.0 * big_omega;
    let mut case = slab_case(o, air)?;
    let (plan, k_tone) = plan_for(o, omega)?;
    let region = SourceRegion::from_box(
        &case.grid,
        [0.0, -o.source_half_width * r0, -o.source_half_width * r0],
        [
            case.thickness,
            o.source_half_width * r0,
            o.source_half_width * r0,
        ],
        o.taper,
    )?;
    let source_cells = region.len();
    let mapping = Arc::new(SourceMapping::new(
        case.dom.model().space(),
        region.clone(),
        None,
    )?);
    let samples = plan.samples_for(o.blocks);
    let dt = plan.sample_dt;
    let mut acc = LighthillAccumulator::new(plan, region, 0, MEMORY)?;
    let rc = o.core_ratio * r0;
    let t0 = Instant::now();
    accumulate(&mut acc, &case.grid, samples, dt, rho, |t, y, z| {
        let (s, co) = (big_omega * t).sin_cos();
        let a = lamb_oseen(gamma, rc, [r0 * co, r0 * s], y, z);
        let b = lamb_oseen(gamma, rc, [-r0 * co, -r0 * s], y, z);
        [a[0] + b[0], a[1] + b[1]]
    })?;
    let accumulate_s = t0.elapsed().as_secs_f64();
    let recv = slab_receivers(
        case.thickness,
        &[40.0 * r0, 100.0 * r0],
        &[0.0, 30.0, 75.0, 135.0, 200.0, 290.0],
    );
    let xs: Vec<[f64; 3]> = recv.iter().map(|r| r.0).collect();
    let t1 = Instant::now();
    let spectra = solve_spectra(&mut case.dom, &mapping, &acc, &xs, None)?;
    let solve_s = t1.elapsed().as_secs_f64();
    let band = solve_spectra(&mut case.dom, &mapping, &acc, &xs, Some(omega / (2.0 * PI)))?;
    let plan = acc.plan();
    let n = plan.block_len as f64;
    let scale = plan.power_scale();
    let b_tone = plan.bins.iter().position(|&k| k == k_tone).unwrap_or(1);
    let exact: Vec<c64> = recv
        .iter()
        .map(|(_, r, th)| corotating_pair(rho, c, gamma, r0, *r, *th))
        .collect::<Result<_, _>>()?;
    let mut rel_error: f64 = 0.0;
    for (blk, sp) in acc.blocks().iter().zip(&spectra) {
        let phase = c64::from_polar(4.0 / (n * scale), -omega * blk.start_time);
        for (p, e) in sp[b_tone].iter().zip(&exact) {
            rel_error = rel_error.max((p * phase - e).norm() / e.norm());
        }
    }
    let ms = mean_square(&spectra);
    let ms_band = mean_square(&band);
    let level_error_db = ms
        .iter()
        .zip(&exact)
        .map(|(m, e)| (10.0 * (m / (0.5 * e.norm_sqr())).log10()).abs())
        .fold(0.0, f64::max);
    let band_approximation_db = ms
        .iter()
        .zip(&ms_band)
        .map(|(a, b)| 10.0 * (b / a).log10())
        .fold(0.0, |m: f64, v| if v.abs() > m.abs() { v } else { m });
    Ok(VortexPairReport {
        rel_error,
        level_error_db,
        band_approximation_db,
        frequency_hz: omega / (2.0 * PI),
        circulation: gamma,
        mach: big_omega * r0 / c,
        ndof: case.dom.model().n_dofs(),
        source_cells,
        accumulate_s,
        solve_s,
    })
}

/// Result of the U⁸ sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedSweepReport {
    /// Speeds, m/s.
    pub speeds: Vec<f64>,
    /// Mean square over the far-field receivers (r = 50σ'), Pa², per speed.
    pub mean_square: Vec<f64>,
    /// Least-squares exponent n of mean square ∝ Uⁿ.
    pub exponent: f64,
    /// The same for the closed form (8 minus the Gaussian's e^{−k²σ²/4} roll-off).
    pub exact_exponent: f64,
    /// max |level error| against the closed form over speeds and receivers, dB.
    pub level_error_db: f64,
}

/// U⁸: the flapping Gaussian jet u = U e^{−r²/σ²} cos(Ωt) x̂, Ω = 3U/σ (so every time scale
/// is ∝ σ/U), sampled on a grid through the accumulator and the FE octant at each speed
/// (one factorisation per speed at the tone, every bin and block solved against it).
/// Its unsteady T_xx = ρU²/2 e^{−2r²/σ²} cos 2Ωt is a Gaussian quadrupole of width σ/√2 at
/// ω = 2Ω, so p ∝ k²U² ∝ U⁴ and the mean square ∝ U⁸ e^{−k²σ²/4} (→ U⁸ while kσ ≪ 1).
/// `exact_exponent` is the closed form's fitted exponent over the same speeds.
pub fn speed_sweep(speeds: &[f64], sigma: f64) -> Result<SpeedSweepReport, LighthillError> {
    check_range("sigma", sigma, 1e-3, 10.0)?;
    if speeds.len() < 2 {
        return Err(LighthillError::OutOfRange {
            field: "speeds".into(),
            value: speeds.len() as f64,
            allowed: "at least 2 speeds".into(),
        });
    }
    let air = Air::default();
    let rho = air.density;
    let s1 = sigma / 2f64.sqrt();
    let radius = 3.0 * s1;
    let mesh = ball_octant(radius, &ball_points(radius, s1 / 2.0))?;
    let mut dom = AcousticDomain::new(&mesh, air, Envelope::Spherical { centre: [0.0; 3] }, 4)?;
    let h = s1 / 6.0;
    let grid = octant_grid(radius, h)?;
    let region = SourceRegion::from_box(&grid, [-2.0 * h; 3], [radius + 2.0 * h; 3], 0.0)?;
    let mapping = Arc::new(SourceMapping::new(
        dom.model().space(),
        region.clone(),
        None,
    )?);
    let xs: Vec<[f64; 3]> = far_directions()
        .iter()
        .map(|d| [d[0] * 50.0 * s1, d[1] * 50.0 * s1, d[2] * 50.0 * s1])
        .collect();
    let mut ms_all = vec![];
    let mut ms_exact = vec![];
    let mut level_error_db: f64 = 0.0;
    for &u0 in speeds {
        check_range("speed", u0, 0.1, 200.0)?;
        let big_omega = 3.0 * u0 / sigma;
        let omega = 2.0 * big_omega;
        let o = VortexPairOptions {
            blocks: 2,
            ..Default::default()
        };
        let (plan, _) = plan_for(&o, omega)?;
        let samples = plan.samples_for(2);
        let dt = plan.sample_dt;
        let mut acc = LighthillAccumulator::new(plan, region.clone(), 0, MEMORY)?;
        let mut u = vec![[0.0; 3]; grid.cells()];
        for s in 0..samples {
            let t = s as f64 * dt;
            let a = u0 * (big_omega * t).cos();
            for (q, v) in u.iter_mut().enumerate() {
                let (i, j, k) = (
                    q % grid.nx,
                    (q / grid.nx) % grid.ny,
                    q / (grid.nx * grid.ny),
                );
                let x = grid.cell_centre(i + 1, j + 1, k + 1);
                let g = (-(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / (sigma * sigma)).exp();
                *v = [a * g, 0.0, 0.0];
            }
            acc.record(t, &u, rho)?;
        }
        let spectra = solve_spectra(&mut dom, &mapping, &acc, &xs, Some(omega / (2.0 * PI)))?;
        let ms = mean_square(&spectra);
        let k = omega / air.speed_of_sound;
        let mut ex = 0.0;
        let a = [[0.5 * rho * u0 * u0, 0.0, 0.0], [0.0; 3], [0.0; 3]];
        let emax = xs
            .iter()
            .map(|x| gaussian_quadrupole(a, s1, k, *x).norm())
            .fold(0.0, f64::max);
        for (m, x) in ms.iter().zip(&xs) {
            let e = gaussian_quadrupole(a, s1, k, *x).norm();
            ex += 0.5 * e * e / xs.len() as f64;
            if e >= 0.1 * emax {
                level_error_db = level_error_db.max((10.0 * (m / (0.5 * e * e)).log10()).abs());
            }
        }
        ms_all.push(ms.iter().sum::<f64>() / ms.len() as f64);
        ms_exact.push(ex);
    }
    Ok(SpeedSweepReport {
        speeds: speeds.to_vec(),
        exponent: power_law_exponent(speeds, &ms_all),
        exact_exponent: power_law_exponent(speeds, &ms_exact),
        mean_square: ms_all,
        level_error_db,
    })
}

/// Result of the taper check.
#[derive(Debug, Clone, Serialize)]
pub struct TaperReport {
    /// Largest receiver level of the convected vortex with the taper, dB re the co-rotating
    /// pair's exact level at the same receiver (the stream taken out: the accumulator's
    /// reference velocity is the stream's).
    pub tapered_db: f64,
    /// The same without taper.
    pub untapered_db: f64,
    /// With the taper, but the stream left in the velocity (reference velocity zero): the
    /// linear terms ρ0(U_i v_j + v_i U_j) radiate through the taper's gradient.
    pub stream_left_in_db: f64,
}

/// A steady Lamb–Oseen vortex (the pair's Γ and core) carried by a uniform stream of
/// `speed` along +y across the source box's +y face during the record. In free space it
/// radiates nothing at this order; what the truncated box radiates is the truncation's
/// spurious sound: with the taper `o.taper` and without, the stream taken out of the velocity
/// by the accumulator's reference velocity; and with the taper and the stream left in.
/// Bins and receivers are the vortex pair's.
pub fn taper_leak(o: &VortexPairOptions, speed: f64) -> Result<TaperReport, LighthillError> {
    check_range("speed", speed, 0.1, 200.0)?;
    let air = Air::default();
    let (rho, c) = (air.density, air.speed_of_sound);
    let r0 = o.r0;
    let gamma = o.k_r0 * 2.0 * PI * r0 * c;
    let omega = 2.0 * gamma / (4.0 * PI * r0 * r0);
    let mut case = slab_case(o, air)?;
    let (plan, _) = plan_for(o, omega)?;
    let samples = plan.samples_for(o.blocks);
    let dt = plan.sample_dt;
    let l = o.source_half_width * r0;
    let t_mid = 0.5 * samples as f64 * dt;
    let rc = o.core_ratio * r0;
    let recv = slab_receivers(
        case.thickness,
        &[40.0 * r0],
        &[0.0, 45.0, 90.0, 180.0, 270.0],
    );
    let xs: Vec<[f64; 3]> = recv.iter().map(|r| r.0).collect();
    let mut levels = vec![];
    // (taper, stream taken out by the reference velocity)
    for (taper, subtract) in [(o.taper, true), (0.0, true), (o.taper, false)] {
        let region =
            SourceRegion::from_box(&case.grid, [0.0, -l, -l], [case.thickness, l, l], taper)?;
        let mapping = Arc::new(SourceMapping::new(
            case.dom.model().space(),
            region.clone(),
            None,
        )?);
        let reference = if subtract { speed } else { 0.0 };
        let mut acc = LighthillAccumulator::new(plan.clone(), region, 0, MEMORY)?
            .with_reference_velocity([0.0, reference, 0.0]);
        accumulate(&mut acc, &case.grid, samples, dt, rho, |t, y, z| {
            let w = lamb_oseen(gamma, rc, [l + speed * (t - t_mid), 0.0], y, z);
            [w[0] + speed, w[1]]
        })?;
        let spectra = solve_spectra(&mut case.dom, &mapping, &acc, &xs, Some(omega / (2.0 * PI)))?;
        let ms = mean_square(&spectra);
        let mut worst = f64::NEG_INFINITY;
        for (m, (_, r, th)) in ms.iter().zip(&recv) {
            let e = corotating_pair(rho, c, gamma, r0, *r, *th)?.norm();
            worst = worst.max(10.0 * (m / (0.5 * e * e)).log10());
        }
        levels.push(worst);
    }
    Ok(TaperReport {
        tapered_db: levels[0],
        untapered_db: levels[1],
        stream_left_in_db: levels[2],
    })
}

/// Least-squares slope of ln y against ln x.
pub fn power_law_exponent(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}
