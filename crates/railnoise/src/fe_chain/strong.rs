//! One-way against strong coupling on the seed structure (`acoustic_domain.coupling =
//! "strong"`, `run --model fe --coupling strong`; issue #12).
//!
//! The seed's structure and air meshes do not conform, so the monolithic u–p system of
//! `railnoise_coupling::strong` does not apply; the band is solved by the partitioned fixed
//! point of eq. 2 instead (`railnoise_coupling::partitioned`): from the one-way solution,
//! per iteration
//!
//! - the total pressure p = p_rail + p_wheel + p_slab of the last air solve loads the wheel
//!   and the track with the fluid traction f = Gᵀp, the adjoint of each face set's
//!   conservative transfer ([`railnoise_coupling::OneWayTransfer::traction`]; n out of the
//!   air in the transfer, so f = −∫ N p n_s dS with n_s out of the steel: the air pushes on
//!   the steel);
//! - u = u_one-way + D⁻¹ f per structure: the wheel's and the finite track's dynamic
//!   stiffness, factorised once per band ([`railnoise_structure::HarmonicSystem::factorise`]),
//!   so the one-way part keeps the chain's Krylov response and only the fluid loading goes
//!   through the direct solve;
//! - the air solves the three components' sources of the new u with the band's factorisation
//!   (new right-hand sides only, [`super::domain::AirDomain::solve_again`]);
//!
//! until the relative change of the receiver pressures and of the surface displacement is
//! below 1e-8 ([`railnoise_coupling::partitioned::DEFAULT_TOLERANCE`]; at most
//! [`railnoise_coupling::partitioned::DEFAULT_MAX_ITERATIONS`] iterations, else
//! `CouplingError::PartitionedNotConverged`). e^{+iωt}, SI.
//!
//! The contact force stays the one-way chain's: the fluid loading changes the receptances by
//! far less than 1e-3. Measured on the seed (coarse test options) at 100 and 125 Hz, it moves
//! the vertical contact displacement by 9e-6 and 5e-6 (wheel), 1.1e-4 and 1.7e-4 (track)
//! relative ([`CouplingBand::contact_displacement_change`]), so R/|a_w + a_r + a_c| by less
//! than 2e-4 (under 0.002 dB), against level changes of up to 0.03 dB from the radiated
//! field itself (the fixed point's first change: 5e-4 and 1.2e-3). The band's result carries
//! the strong pressures as its `pressures` and the one-way ones beside them
//! ([`CouplingBand`]). The band key covers the scenario, so `acoustic_domain.coupling` too: a
//! stored one-way band never answers for a strong run. The 2.5D path and the periodic track
//! have no general-load harmonic solve: strong coupling with either is an error.

use railnoise_core::{c64, Receiver};
use railnoise_coupling::partitioned::{fixed_point, AirState, Body, PartitionedOptions};
use railnoise_fem::Par;
use railnoise_helmholtz::model::Solution;
use railnoise_structure::{HarmonicFactor, SeedStructure};
use serde::{Deserialize, Serialize};

use super::domain::AirDomain;
use super::transfer::SurfaceMap;
use super::{complex, phasor, FeChainError, Phasor};
use crate::band_solver::BandRhs;

/// A band's strong-coupling record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CouplingBand {
    /// Fixed-point iterations after the one-way solution.
    pub iterations: usize,
    /// The relative change of each iteration (receiver pressures and surface displacement).
    pub changes: Vec<f64>,
    /// The one-way receiver pressures, rms phasors (Pa): per receiver [rail, wheel, slab].
    pub one_way_pressures: Vec<[Phasor; 3]>,
    /// Largest |L_strong − L_one-way| over every receiver and rail, wheel, slab and total, dB.
    pub max_delta_db: f64,
    /// |u_strong − u_one-way| / |u_one-way| of the vertical contact displacement: wheel,
    /// track (the size of what the fluid loading would change in the contact force, which
    /// stays the one-way chain's).
    #[serde(default)]
    pub contact_displacement_change: [f64; 2],
}

fn factor(s: &SeedStructure, f: f64) -> Result<HarmonicFactor, FeChainError> {
    Ok(s.system.factorise(f, Par::rayon(0))?)
}

fn respond(s: &SeedStructure, h: &HarmonicFactor, load: &[c64]) -> Result<Vec<c64>, FeChainError> {
    let red = &s.assembled.reduction;
    let mut x = red.restrict(load);
    h.solve_in_place(&mut x)?;
    Ok(red.expand(&x))
}

fn db(p: c64) -> f64 {
    10.0 * p.norm_sqr().max(1e-300).log10()
}

/// The strong band: the partitioned fixed point from the one-way displacements `uw` (wheel)
/// and `ut` (track), whose solutions `one_way` (rail, wheel, slab) `domain` has just solved
/// (its factorisation is the band's). Returns the strong solutions (rail, wheel, slab) and
/// the record (its `max_delta_db` still 0: [`finish`] sets it from the strong pressures).
#[allow(clippy::too_many_arguments)]
pub fn solve(
    f: f64,
    omega: f64,
    wheel: &SeedStructure,
    track: &SeedStructure,
    uw: &[c64],
    ut: &[c64],
    maps: &[SurfaceMap; 3],
    domain: &AirDomain,
    receivers: &[Receiver],
    one_way: &[Solution],
) -> Result<(Vec<Solution>, CouplingBand), FeChainError> {
    let mut one_way_pressures = Vec::with_capacity(receivers.len());
    for r in receivers {
        let mut p = [[0.0; 2]; 3];
        for (k, sol) in one_way.iter().enumerate().take(3) {
            p[k] = phasor(domain.pressure_at(sol, r)?);
        }
        one_way_pressures.push(p);
    }
    let hw = factor(wheel, f)?;
    let ht = factor(track, f)?;
    let air = |u: &[Vec<c64>]| -> Result<AirState<Vec<Solution>>, FeChainError> {
        let [uw, ut] = u else {
            return Err(FeChainError::AirMesh {
                message: format!(
                    "strong coupling: {} bodies, the wheel and the track expected",
                    u.len()
                ),
            });
        };
        let sources = [
            maps[0].source(ut, omega)?,
            maps[1].source(uw, omega)?,
            maps[2].source(ut, omega)?,
        ];
        let rhs: Vec<BandRhs<'_>> = sources
            .iter()
            .map(|s| BandRhs {
                omega,
                source: &s.source,
            })
            .collect();
        let sols = domain.solve_again(f, &rhs)?;
        let n = sols.first().map_or(0, |s| s.p.len());
        let mut total = vec![c64::new(0.0, 0.0); n];
        for s in &sols {
            total.iter_mut().zip(&s.p).for_each(|(a, b)| *a += *b);
        }
        let at = receivers
            .iter()
            .map(|r| {
                sols.iter()
                    .map(|s| domain.pressure_at(s, r))
                    .sum::<Result<c64, FeChainError>>()
            })
            .collect::<Result<Vec<c64>, FeChainError>>()?;
        Ok(AirState {
            pressure: total,
            receivers: at,
            extra: sols,
        })
    };
    let bodies = [
        Body {
            one_way: uw.to_vec(),
            transfers: vec![&maps[1].transfer],
        },
        Body {
            one_way: ut.to_vec(),
            transfers: vec![&maps[0].transfer, &maps[2].transfer],
        },
    ];
    let part = fixed_point(
        &PartitionedOptions::default(),
        &bodies,
        air,
        |b, load| match b {
            0 => respond(wheel, &hw, load),
            _ => respond(track, &ht, load),
        },
    )?;
    let rel = |u: &[c64], u0: &[c64], d: usize| -> f64 {
        match (u.get(d), u0.get(d)) {
            (Some(a), Some(b)) if b.norm() > 0.0 => (*a - *b).norm() / b.norm(),
            _ => f64::NAN,
        }
    };
    let moved = |b: usize| part.displacements.get(b).map_or(&[][..], Vec::as_slice);
    let contact_displacement_change = [
        rel(moved(0), uw, wheel.contact_dof),
        rel(moved(1), ut, track.contact_dof),
    ];
    Ok((
        part.air.extra,
        CouplingBand {
            iterations: part.iterations,
            changes: part.changes,
            one_way_pressures,
            max_delta_db: 0.0,
            contact_displacement_change,
        },
    ))
}

/// Set `band.max_delta_db` from the strong receiver pressures `strong` (per receiver [rail,
/// wheel, slab]).
pub fn finish(band: &mut CouplingBand, strong: &[[Phasor; 3]]) {
    let mut m: f64 = 0.0;
    for (s, o) in strong.iter().zip(&band.one_way_pressures) {
        for k in 0..3 {
            m = m.max((db(complex(s[k])) - db(complex(o[k]))).abs());
        }
        m = m.max((db(total(s)) - db(total(o))).abs());
    }
    band.max_delta_db = m;
}

/// One band of `summary.json`'s `coupling`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CouplingRow {
    /// Nominal centre, Hz.
    pub band_hz: f64,
    /// Largest |L_strong − L_one-way| over every receiver and component, dB.
    pub max_delta_db: f64,
    /// Largest |L_strong − L_one-way| of the total (rail + wheel + slab) over every receiver, dB.
    pub max_delta_total_db: f64,
    /// Whether the band's air mesh resolves it (the FE chain's `resolved`): where it does
    /// not, the surface pressure that loads the structure is itself inaccurate.
    pub resolved: bool,
    /// Fixed-point iterations.
    pub iterations: usize,
}

/// Largest |L_strong − L_one-way| of the total over the receivers of band `b`, dB.
fn max_delta_total(b: &super::BandResult, c: &CouplingBand) -> f64 {
    b.pressures
        .iter()
        .zip(&c.one_way_pressures)
        .map(|(s, o)| (db(total(s)) - db(total(o))).abs())
        .fold(0.0, f64::max)
}

/// The total (rail + wheel + slab) of one receiver's component phasors.
fn total(p: &[Phasor; 3]) -> c64 {
    p.iter().map(|x| complex(*x)).sum()
}

/// `summary.json`'s `coupling`: `{"bands": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CouplingSummary {
    /// Per strong band.
    pub bands: Vec<CouplingRow>,
}

/// The summary of a strong run (`None` when no band was coupled strongly).
pub fn summary(r: &super::FeResults) -> Option<CouplingSummary> {
    let bands: Vec<CouplingRow> = r
        .bands
        .iter()
        .filter_map(|b| {
            b.coupling.as_ref().map(|c| CouplingRow {
                band_hz: b.band_hz,
                max_delta_db: c.max_delta_db,
                max_delta_total_db: max_delta_total(b, c),
                resolved: b.resolved,
                iterations: c.iterations,
            })
        })
        .collect();
    (!bands.is_empty()).then_some(CouplingSummary { bands })
}

const COMPONENTS: [&str; 4] = ["rail", "wheel", "slab", "total"];

/// Per band, receiver and component: the levels of both couplings, dB re 20 µPa.
fn levels(r: &super::FeResults) -> Vec<(f64, String, String, &'static str, f64, f64)> {
    let lp = |p: c64| db(p) - 20.0 * 20e-6f64.log10();
    let mut out = Vec::new();
    for b in &r.bands {
        let Some(cb) = &b.coupling else { continue };
        for (i, (s, o)) in b.pressures.iter().zip(&cb.one_way_pressures).enumerate() {
            let (set, name) = r
                .receivers
                .get(i)
                .map_or((String::new(), format!("{i}")), |x| {
                    (x.set.clone(), x.name.clone())
                });
            let (ts, to) = (total(s), total(o));
            for (k, comp) in COMPONENTS.iter().enumerate() {
                let (ps, po) = if k < 3 {
                    (complex(s[k]), complex(o[k]))
                } else {
                    (ts, to)
                };
                out.push((b.band_hz, set.clone(), name.clone(), *comp, lp(po), lp(ps)));
            }
        }
    }
    out
}

/// `coupling.csv`: band, receiver, component, L one-way, L strong, ΔL.
pub fn csv(r: &super::FeResults) -> String {
    let mut t = String::from("band_hz,set,receiver,component,one_way_db,strong_db,delta_db\n");
    for (b, set, name, comp, lo, ls) in levels(r) {
        t.push_str(&format!(
            "{b},{set},{name},{comp},{lo:.6},{ls:.6},{:.3e}\n",
            ls - lo
        ));
    }
    t
}

/// The `report.md` section.
pub fn markdown(r: &super::FeResults) -> String {
    let Some(s) = summary(r) else {
        return String::new();
    };
    let mut m = String::from(
        "## One-way against strong coupling\n\n\
         Strong coupling by the partitioned fixed point of eq. 2 (the fluid traction on the \
         wheel and the track through the adjoint of each surface transfer, iterated to a \
         relative change of 1e-8 from the one-way solution; contact force from the one-way \
         receptances). Largest |L_strong − L_one-way| over every receiver and rail, wheel, \
         slab and total, and of the total alone; every level in `coupling.csv`. In a band the \
         air mesh does not resolve, the surface pressure that loads the structure is itself \
         inaccurate, so ΔL there is no measure of the fluid loading.\n\n\
         | band Hz | air resolved | iterations | max abs ΔL dB, any component | max abs ΔL dB, total |\n\
         |---|---|---|---|---|\n",
    );
    for b in &s.bands {
        m.push_str(&format!(
            "| {} | {} | {} | {:.2e} | {:.2e} |\n",
            b.band_hz,
            if b.resolved { "yes" } else { "no" },
            b.iterations,
            b.max_delta_db,
            b.max_delta_total_db
        ));
    }
    let resolved: Vec<&CouplingRow> = s.bands.iter().filter(|b| b.resolved).collect();
    if !resolved.is_empty() {
        let worst = resolved.iter().map(|b| b.max_delta_db).fold(0.0, f64::max);
        m.push_str(&format!(
            "\nIn the {} resolved band(s) the largest |ΔL| of any component at any receiver is \
             {worst:.3} dB.\n",
            resolved.len()
        ));
    }
    m.push('\n');
    m
}
