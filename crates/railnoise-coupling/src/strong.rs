//! Strong u–p coupling (the seed's eq. 2) in the frequency domain, on a
//! conforming interface.
//!
//! Derivation (e^{+iωt}; n the unit normal *out of the fluid*, into the
//! structure, as helmholtz orients its face sets). The fluid pressure loads
//! the wetted structure with the traction −p n_s = +p n, so the structure's
//! equation gains f_i = ∮ N_s,i n p dS = (Rᵀ p)_i with
//!
//! R = ∮_Γ N_f n N_sᵀ dΓ   (fluid nodes × structure DOFs).
//!
//! On the fluid side the wall condition is ∂p/∂n = −iωρ_f v·n =
//! ω²ρ_f u·n, and the boundary term −∮ N_f ∂p/∂n of the acoustic weak form
//! (helmholtz's, in Pa·m, not divided by ρ) becomes −ω²ρ_f R u. Hence
//!
//! ⎡K_s + iK_η + iωC_s − ω²M_s      −Rᵀ          ⎤ ⎡u⎤   ⎡f_s⎤
//! ⎣−ω²ρ_f R             K_f + ikC_f − k²M_f (+IE)⎦ ⎣p⎦ = ⎣f_f⎦,
//!
//! the signs of the block matrix. The structure block is the
//! structure crate's assembled (reduced: fixed DOFs eliminated, ties merged)
//! matrices, the fluid block helmholtz's `AcousticModel::fill_system` with its
//! infinite elements; R is assembled on the air faces with the fluid face's
//! shape functions for both sides (conforming: every air interface node has a
//! structure node at the same position, and the reverse). The monolithic
//! pattern and the position maps are built once; per frequency the values are
//! refilled and fem's `SparseLu` (symbolic analysis reused) factorises.
//!
//! The fluid density ρ_f enters only the coupling block (the acoustic
//! operator does not depend on it), so it is given here, not taken from the
//! acoustic model's `Air` (whose range is that of air).

use std::sync::Arc;

use railnoise_core::c64;
use railnoise_fem::{
    FaceValues, FeSpace, LinearSolver, Par, QuadratureRule, SolverBackend, SparseLu, SparseMatrix,
    SparsityPattern, MAX_NODES,
};
use railnoise_helmholtz::model::{AcousticModel, Solution};
use railnoise_structure::AssembledModel;

use crate::error::{check_range, CouplingError};

/// The monolithic u–p system on a conforming interface.
pub struct StrongCoupling {
    n_s: usize,
    n: usize,
    density: f64,
    pattern: Arc<SparsityPattern>,
    /// Structure entries: (position, K, K_η, C, M).
    structure: Vec<(usize, f64, f64, f64, f64)>,
    /// Position of each entry of the acoustic pattern (its value order).
    fluid_pos: Vec<usize>,
    /// Coupling entries: (position of −Rᵀ, position of −ω²ρR, R value).
    coupling: Vec<(usize, usize, f64)>,
    n_interface_nodes: usize,
}

/// The solution of a coupled solve.
#[derive(Debug, Clone)]
pub struct CoupledSolution {
    /// Full structural displacement (the structure space's DOFs), m.
    pub displacement: Vec<c64>,
    /// The acoustic solution (nodal pressures, then infinite-element DOFs).
    pub pressure: Solution,
}

fn partners(
    from: &FeSpace,
    from_nodes: &[usize],
    to: &FeSpace,
    to_nodes: &[usize],
    tol: f64,
    sets: (&str, &str),
    side: &'static str,
) -> Result<Vec<(usize, usize)>, CouplingError> {
    // sort the target nodes by x for a sweep; interface sizes are modest
    let mut sorted: Vec<(f64, usize)> = to_nodes.iter().map(|&n| (to.nodes()[n][0], n)).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::with_capacity(from_nodes.len());
    for &n in from_nodes {
        let p = from.nodes()[n];
        let lo = sorted.partition_point(|e| e.0 < p[0] - tol);
        let hit = sorted[lo..]
            .iter()
            .take_while(|e| e.0 <= p[0] + tol)
            .find(|e| {
                let q = to.nodes()[e.1];
                (p[1] - q[1]).abs() <= tol && (p[2] - q[2]).abs() <= tol
            });
        match hit {
            Some(e) => out.push((n, e.1)),
            None => {
                return Err(CouplingError::NonConformingInterface {
                    structure_set: sets.0.into(),
                    air_set: sets.1.into(),
                    side,
                    node: n,
                    x: p[0],
                    y: p[1],
                    z: p[2],
                    tolerance: tol,
                })
            }
        }
    }
    Ok(out)
}

impl StrongCoupling {
    /// Build the monolithic pattern of the structure `assembled` on
    /// `structure` (3 components per node) and the acoustic `model`, coupled
    /// on face set `structure_set` of the structure and `air_set` of the air
    /// (conforming), for a fluid of density `fluid_density` (kg/m³).
    pub fn new(
        structure: &FeSpace,
        assembled: &AssembledModel,
        structure_set: &str,
        model: &AcousticModel,
        air_set: &str,
        fluid_density: f64,
    ) -> Result<Self, CouplingError> {
        check_range("fluid_density", fluid_density, 1e-6, 1e5)?;
        if structure.components() != 3 {
            return Err(CouplingError::FieldLength {
                what: "components per node of the structure space".into(),
                expected: 3,
                got: structure.components(),
            });
        }
        let air = model.space();
        for (space, side, set) in [
            (structure, "structure", structure_set),
            (air, "air", air_set),
        ] {
            if !space
                .face_blocks()
                .iter()
                .any(|b| b.name() == set && !b.is_empty())
            {
                return Err(CouplingError::MissingFaceSet {
                    side,
                    name: set.into(),
                    available: space.face_set_names().join(", "),
                });
            }
        }
        let red = &assembled.reduction;
        if red.n_full() != structure.n_dofs() {
            return Err(CouplingError::FieldLength {
                what: "full DOFs of the assembled structure".into(),
                expected: structure.n_dofs(),
                got: red.n_full(),
            });
        }
        let n_s = red.n_reduced();
        let n_f = model.n_dofs();
        let n = n_s + n_f;
        // node partners, both ways (a non-closing interface is an error)
        let s_nodes = structure.face_set_nodes(structure_set)?;
        let a_nodes = air.face_set_nodes(air_set)?;
        let (lo, hi) = bbox(air.nodes(), &a_nodes);
        let tol = 1e-7 * (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max).max(1e-12);
        let sets = (structure_set, air_set);
        let a2s = partners(air, &a_nodes, structure, &s_nodes, tol, sets, "air")?;
        partners(structure, &s_nodes, air, &a_nodes, tol, sets, "structure")?;
        let mut partner = vec![usize::MAX; air.n_nodes()];
        for &(a, s) in &a2s {
            partner[a] = s;
        }
        // R on the air faces: (air DOF, full structure DOF) → value
        let mut r_entries: Vec<((usize, usize), f64)> = Vec::new();
        for fb in air.face_set(air_set)? {
            let et = fb.element();
            let nn = et.n_nodes();
            let mut fv = FaceValues::new(et, QuadratureRule::for_element(et, 1)?)?;
            let mut xs = [[0.0; 3]; MAX_NODES];
            let mut local: Vec<((usize, usize), f64)> = Vec::with_capacity(nn * nn * 3);
            for f in 0..fb.len() {
                let nodes = fb.nodes(f);
                air.gather_coords(nodes, &mut xs[..nn]);
                fv.reinit(f, &xs[..nn])?;
                local.clear();
                for q in 0..fv.n_points() {
                    let nrm = fv.normal(q);
                    let w = fv.jxw(q);
                    for (i, &ni) in nodes.iter().enumerate() {
                        for (j, &nj) in nodes.iter().enumerate() {
                            let v = fv.shape(q, i) * fv.shape(q, j) * w;
                            for d in 0..3 {
                                local.push((
                                    (air.dof(ni, 0), structure.dof(partner[nj], d)),
                                    v * nrm[d],
                                ));
                            }
                        }
                    }
                }
                r_entries.extend_from_slice(&local);
            }
        }
        r_entries.sort_by_key(|e| e.0);
        let mut merged: Vec<((usize, usize), f64)> = Vec::with_capacity(r_entries.len() / 4);
        for (k, v) in r_entries {
            match merged.last_mut() {
                Some(last) if last.0 == k => last.1 += v,
                _ => merged.push((k, v)),
            }
        }
        // reduce the structure DOFs (fixed ones drop out, tied ones merge)
        let mut reduced: Vec<((usize, usize), f64)> = merged
            .into_iter()
            .filter_map(|((a, s), v)| red.reduced(s).map(|r| ((a, r), v)))
            .collect();
        reduced.sort_by_key(|e| e.0);
        let mut r_red: Vec<((usize, usize), f64)> = Vec::with_capacity(reduced.len());
        for (k, v) in reduced {
            match r_red.last_mut() {
                Some(last) if last.0 == k => last.1 += v,
                _ => r_red.push((k, v)),
            }
        }
        // the monolithic pattern
        let m = &assembled.matrices;
        let parts = [
            m.stiffness.as_faer(),
            m.hysteretic.as_faer(),
            m.damping.as_faer(),
            m.mass.as_faer(),
        ];
        let mut entries: Vec<(usize, usize)> = Vec::new();
        for a in parts {
            let (cp, ri) = (a.col_ptr(), a.row_idx());
            for j in 0..a.ncols() {
                for p in cp[j]..cp[j + 1] {
                    entries.push((ri[p], j));
                }
            }
        }
        let fp = model.pattern();
        for j in 0..fp.n() {
            for &i in fp.column(j) {
                entries.push((n_s + i, n_s + j));
            }
        }
        for &((a, s), _) in &r_red {
            entries.push((s, n_s + a));
            entries.push((n_s + a, s));
        }
        let pattern = Arc::new(SparsityPattern::from_entries(n, &entries)?);
        let pos = |i: usize, j: usize| {
            pattern.position(i, j).ok_or(CouplingError::FieldLength {
                what: format!("entry ({i}, {j}) of the monolithic pattern"),
                expected: 1,
                got: 0,
            })
        };
        let mut structure_vals: Vec<(usize, f64, f64, f64, f64)> = Vec::new();
        for (which, a) in parts.iter().enumerate() {
            let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.val());
            for j in 0..a.ncols() {
                for p in cp[j]..cp[j + 1] {
                    let mut e = (pos(ri[p], j)?, 0.0, 0.0, 0.0, 0.0);
                    match which {
                        0 => e.1 = v[p],
                        1 => e.2 = v[p],
                        2 => e.3 = v[p],
                        _ => e.4 = v[p],
                    }
                    structure_vals.push(e);
                }
            }
        }
        let mut fluid_pos = Vec::with_capacity(fp.nnz());
        for j in 0..fp.n() {
            for &i in fp.column(j) {
                fluid_pos.push(pos(n_s + i, n_s + j)?);
            }
        }
        let coupling = r_red
            .iter()
            .map(|&((a, s), v)| Ok((pos(s, n_s + a)?, pos(n_s + a, s)?, v)))
            .collect::<Result<Vec<_>, CouplingError>>()?;
        Ok(StrongCoupling {
            n_s,
            n,
            density: fluid_density,
            pattern,
            structure: structure_vals,
            fluid_pos,
            coupling,
            n_interface_nodes: a2s.len(),
        })
    }

    /// Unknowns of the monolithic system (reduced structure + acoustic).
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Nodes on the interface (air side).
    pub fn n_interface_nodes(&self) -> usize {
        self.n_interface_nodes
    }

    /// A sparse LU with the monolithic pattern analysed (reuse it across frequencies).
    pub fn analysed_solver(&self, par: Par) -> Result<SparseLu<c64>, CouplingError> {
        Ok(SolverBackend::analysed_faer_lu(par, &self.pattern)?)
    }

    /// A solver of the configured `backend` (faer's LU by default, MUMPS with
    /// railnoise-fem's `mumps` feature) with the symbolic analysis of the pattern done;
    /// pass it to the solves like the faer one.
    pub fn analysed_solver_with(
        &self,
        par: Par,
        backend: &SolverBackend,
    ) -> Result<Box<dyn LinearSolver<c64>>, CouplingError> {
        Ok(backend.analysed(par, &self.pattern)?)
    }

    /// The monolithic matrix at `frequency_hz`.
    pub fn matrix(
        &self,
        model: &AcousticModel,
        frequency_hz: f64,
    ) -> Result<SparseMatrix<c64>, CouplingError> {
        let h = model.harmonic(frequency_hz)?;
        let w = h.omega;
        let mut af = SparseMatrix::<c64>::zeros(model.pattern().clone());
        model.fill_system(&h, &mut af)?;
        let mut a = SparseMatrix::<c64>::zeros(self.pattern.clone());
        let vals = a.values_mut();
        for &(p, k, kh, c, m) in &self.structure {
            vals[p] += c64::new(k - w * w * m, kh + w * c);
        }
        for (q, &p) in self.fluid_pos.iter().enumerate() {
            vals[p] += af.values()[q];
        }
        let low = -w * w * self.density;
        for &(up, lo, r) in &self.coupling {
            vals[up] -= c64::new(r, 0.0);
            vals[lo] += c64::new(low * r, 0.0);
        }
        Ok(a)
    }

    /// Solve at `frequency_hz` for the structural load `structure_load` (full
    /// DOFs of the structure space, N) and the acoustic right-hand side
    /// `fluid_rhs` (the model's DOFs, e.g. `AcousticModel::rhs` of sources;
    /// empty for none), reusing `solver`'s analysis.
    pub fn solve(
        &self,
        model: &AcousticModel,
        assembled: &AssembledModel,
        frequency_hz: f64,
        structure_load: &[c64],
        fluid_rhs: &[c64],
        solver: &mut (impl LinearSolver<c64> + ?Sized),
    ) -> Result<CoupledSolution, CouplingError> {
        let red = &assembled.reduction;
        if structure_load.len() != red.n_full() {
            return Err(CouplingError::FieldLength {
                what: "structural load (full DOFs)".into(),
                expected: red.n_full(),
                got: structure_load.len(),
            });
        }
        let n_f = self.n - self.n_s;
        if !fluid_rhs.is_empty() && fluid_rhs.len() != n_f {
            return Err(CouplingError::FieldLength {
                what: "acoustic right-hand side".into(),
                expected: n_f,
                got: fluid_rhs.len(),
            });
        }
        let a = self.matrix(model, frequency_hz)?;
        let mut x = red.restrict(structure_load);
        x.resize(self.n, c64::new(0.0, 0.0));
        for (i, v) in fluid_rhs.iter().enumerate() {
            x[self.n_s + i] += *v;
        }
        solver.factorise(&a)?;
        solver.solve_in_place(&mut x)?;
        let displacement = red.expand(&x[..self.n_s]);
        Ok(CoupledSolution {
            displacement,
            pressure: Solution {
                p: x[self.n_s..].to_vec(),
                medium: model.harmonic(frequency_hz)?,
                solve_s: 0.0,
            },
        })
    }
}

fn bbox(nodes: &[[f64; 3]], which: &[usize]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &n in which {
        for k in 0..3 {
            lo[k] = lo[k].min(nodes[n][k]);
            hi[k] = hi[k].max(nodes[n][k]);
        }
    }
    if which.is_empty() {
        ([0.0; 3], [0.0; 3])
    } else {
        (lo, hi)
    }
}
