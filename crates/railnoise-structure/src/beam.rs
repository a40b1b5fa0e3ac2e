//! Verification: a solid-element beam's lowest bending modes against
//! Timoshenko theory.
//!
//! A steel bar `L × b × h` (x along the bar, bending in the x–z plane, `b ≠ h`
//! so the two bending planes do not share frequencies) is meshed with
//! structured serendipity hexahedra (hex8 → hex20 by fem's `to_quadratic`).
//! Supports: free–free (nothing fixed; the six rigid-body modes are dropped),
//! cantilever (every DOF of the x = 0 face fixed) and pinned–pinned
//! (`u_y = u_z = 0` on both end faces, `u_x` free, so the sections rotate
//! freely and carry no moment). Modes come from shift-invert Lanczos; a mode
//! is a z-bending mode when more than 70 % of its kinetic energy is in `u_z`.
//! Theory: [`TimoshenkoBeam::rectangular`] (Cowper's κ).

use railnoise_fem::{CellType, FeSpace};
use serde::Serialize;

use crate::eigen::{lowest_modes, LanczosOptions};
use crate::elasticity::ElasticMaterial;
use crate::error::check_positive;
use crate::model::StructuralModel;
use crate::timoshenko::{BeamSupport, TimoshenkoBeam};
use crate::StructureError;

/// A structured hexahedral box `[0, lx] × [−ly/2, ly/2] × [−lz/2, lz/2]`
/// with `n = [nx, ny, nz]` cells, region `region`; hex20 when `quadratic`.
pub fn box_space(
    size: [f64; 3],
    n: [usize; 3],
    region: &str,
    quadratic: bool,
) -> Result<FeSpace, StructureError> {
    for (i, s) in size.iter().enumerate() {
        check_positive(&format!("box size[{i}]"), *s)?;
    }
    if n.iter().any(|&k| k == 0 || k > 2000) {
        return Err(StructureError::OutOfRange {
            field: "box cells per direction".into(),
            value: n.iter().copied().max().unwrap_or(0) as f64,
            allowed: "[1, 2000]".into(),
        });
    }
    let [nx, ny, nz] = n;
    let id = |i: usize, j: usize, k: usize| (k * (ny + 1) + j) * (nx + 1) + i;
    let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1) * (nz + 1));
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                nodes.push([
                    size[0] * i as f64 / nx as f64,
                    size[1] * (j as f64 / ny as f64 - 0.5),
                    size[2] * (k as f64 / nz as f64 - 0.5),
                ]);
            }
        }
    }
    let mut conn = Vec::with_capacity(nx * ny * nz * 8);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                conn.extend([
                    id(i, j, k),
                    id(i + 1, j, k),
                    id(i + 1, j + 1, k),
                    id(i, j + 1, k),
                    id(i, j, k + 1),
                    id(i + 1, j, k + 1),
                    id(i + 1, j + 1, k + 1),
                    id(i, j + 1, k + 1),
                ]);
            }
        }
    }
    let mut space = FeSpace::new(nodes, 3)?;
    space.add_cells(region, CellType::Hex8, conn)?;
    if quadratic {
        space = space.to_quadratic(false)?;
    }
    Ok(space)
}

/// One compared mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BeamMode {
    /// FE frequency, Hz.
    pub fe_hz: f64,
    /// Timoshenko frequency, Hz.
    pub theory_hz: f64,
}

/// The comparison of `railnoise verify beam`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BeamVerification {
    /// Modes in order.
    pub modes: Vec<BeamMode>,
    /// max |fe/theory − 1|.
    pub max_rel_error: f64,
    /// Unknowns of the FE model.
    pub dofs: usize,
}

/// The verification beam: steel (E 2.1e11 Pa, ν 0.3, ρ 7850 kg/m³), 1 m long,
/// 25 mm wide, 20 mm deep, `cells_along` hex20 cells along it and 2 × 2 across.
pub fn verify_beam(
    support: BeamSupport,
    count: usize,
    cells_along: usize,
) -> Result<BeamVerification, StructureError> {
    if count == 0 || count > 10 {
        return Err(StructureError::OutOfRange {
            field: "mode count".into(),
            value: count as f64,
            allowed: "[1, 10]".into(),
        });
    }
    let (l, b, h) = (1.0, 0.025, 0.02);
    let steel = ElasticMaterial::new("steel", 2.1e11, 0.3, 7850.0, 0.0)?;
    let space = box_space([l, b, h], [cells_along, 2, 2], "beam", true)?;
    let mut model = StructuralModel::new(space, vec![("beam".into(), steel)])?;
    let tol = 1e-9 * l;
    let end0 = model.space.nodes_where(|x| x[0].abs() < tol);
    let end1 = model.space.nodes_where(|x| (x[0] - l).abs() < tol);
    match support {
        BeamSupport::FreeFree => {}
        BeamSupport::Cantilever => model.fix_nodes(&end0, &[0, 1, 2])?,
        BeamSupport::PinnedPinned => {
            model.fix_nodes(&end0, &[1, 2])?;
            model.fix_nodes(&end1, &[1, 2])?;
            // u_x = 0 at the centre of one end removes the rigid axial
            // motion; on the neutral axis it does not couple to bending
            let centre = model
                .space
                .nodes_where(|x| x[0].abs() < tol && x[1].abs() < tol && x[2].abs() < tol);
            let Some(&c) = centre.first() else {
                return Err(StructureError::MissingName {
                    what: "node".into(),
                    name: "centre of the x = 0 face".into(),
                    available: "none on the axis (use an even number of cells across)".into(),
                });
            };
            model.fix_dof(model.dof(c, 0))?;
        }
        BeamSupport::ClampedClamped => {
            model.fix_nodes(&end0, &[0, 1, 2])?;
            model.fix_nodes(&end1, &[0, 1, 2])?;
        }
    }
    let asm = model.assemble()?;
    let theory_beam = TimoshenkoBeam::rectangular(2.1e11, 0.3, 7850.0, b, h, l)?;
    let theory = theory_beam.natural_frequencies_hz(support, count)?;
    let red = &asm.reduction;
    let m = &asm.matrices;
    let mut wanted = 3 * count + 8;
    loop {
        let modes = lowest_modes(
            &m.stiffness,
            &m.mass,
            wanted.min(red.n_reduced()),
            LanczosOptions {
                shift: -(2.0 * std::f64::consts::PI * 0.1 * theory[0]).powi(2),
                ..Default::default()
            },
        )?;
        let mut fe = Vec::new();
        for mode in &modes {
            if mode.frequency_hz < 0.2 * theory[0] {
                continue; // rigid-body mode
            }
            let (mut ez, mut et) = (0.0, 0.0);
            for d in 0..red.n_full() {
                if let Some(r) = red.reduced(d) {
                    let v = mode.shape[r] * mode.shape[r];
                    et += v;
                    if d % 3 == 2 {
                        ez += v;
                    }
                }
            }
            if ez > 0.7 * et {
                fe.push(mode.frequency_hz);
            }
        }
        if fe.len() >= count {
            let modes: Vec<BeamMode> = fe
                .iter()
                .zip(&theory)
                .map(|(&fe_hz, &theory_hz)| BeamMode { fe_hz, theory_hz })
                .collect();
            let max_rel_error = modes
                .iter()
                .map(|m| (m.fe_hz / m.theory_hz - 1.0).abs())
                .fold(0.0, f64::max);
            return Ok(BeamVerification {
                modes,
                max_rel_error,
                dofs: red.n_reduced(),
            });
        }
        if wanted >= red.n_reduced() || wanted > 200 {
            return Err(StructureError::NotConverged {
                what: "bending-mode search".into(),
                iterations: wanted,
                detail: format!("found {} of {count} z-bending modes", fe.len()),
            });
        }
        wanted *= 2;
    }
}
