//! The infinite periodic track: Floquet–Bloch analysis of one fastener span.
//!
//! A periodic structure of cells of length L (one fastener span) whose
//! reduced DOFs split into interior (I), left-face (L) and right-face (R)
//! ones, the right face of cell n being the left face of cell n + 1.
//!
//! * **Bloch waves**: `u(x + L) = λ u(x)`, `λ = e^{−iκL}` (under e^{+iωt} a
//!   wave e^{i(ωt − κx)} travels towards +x for Re κ > 0 and decays towards
//!   +x for Im κ < 0). The complex reduction `T(κ)` maps the independent DOFs
//!   (I, L) to all, `u_R = λ u_L`; the cell operator is `T(κ)ᴴ D(ω) T(κ)`
//!   with `D = K + iK_η + iωC − ω²M` ([`PeriodicCell::bloch_operator`]).
//! * **Condensation** ([`PeriodicCell::condense`]): per frequency one sparse
//!   LU of `D_II` (symbolic analysis once per cell) and its solve for the
//!   `2n_f` columns of `D_IB` and the loads give `X = D_II⁻¹[D_IB, f_I]` and
//!   the face dynamic stiffness `S = D_BB − D_BI D_II⁻¹ D_IB` (dense
//!   `2n_f × 2n_f`, blocks S_LL, S_LR, S_RL, S_RR) with the condensed load
//!   `f̃_B = f_B − D_BI D_II⁻¹ f_I`.
//! * **Face chain**: at face m, `S_RL u_{m−1} + (S_RR + S_LL) u_m + S_LR u_{m+1}`
//!   equals the condensed load there. For a Bloch wave this is
//!   `Â(λ) u = (S_LL + S_RR + λ S_LR + λ⁻¹ S_RL) u = 0` (for real κ,
//!   `Â = T(κ)ᴴ S T(κ)`).
//! * **Inverse Floquet transform** ([`PeriodicCell::floquet`]): a load in cell 0
//!   has the transform `û(κ) = Â(κ)⁻¹ (f̃_L + λ⁻¹ f̃_R)` and the face
//!   displacements `u_m = (L/2π) ∫_{−π/L}^{π/L} û(κ) e^{−iκmL} dκ`. The
//!   trapezoid rule with N points in κ is exactly the response of a ring of N
//!   cells: its error is the sum of the images at distance N·L, geometric in
//!   N with ratio `e^{−|Im κ₁| L}` of the least-decaying wave κ₁. Its even
//!   points are the N/2 rule, whose difference is the error estimate.
//! * **Semi-infinite condensation** ([`PeriodicCell::infinite`]): the exact
//!   response (no quadrature) by cyclic reduction (doubling) of the face
//!   chain: each step doubles the cells condensed into the stiffness `D_R` of
//!   the semi-infinite chain to the right of a face (and `D_L` to the left),
//!   `D_R = S_LL − S_LR (S_RR + D_R)⁻¹ S_RL`; the couplings decay as
//!   `λ₁^{2^k}`, so k ≈ log₂(37/(|Im κ₁| L)) steps reach round-off. Cell 0
//!   then solves `[S_LL + D_L, S_LR; S_RL, S_RR + D_R] [u_0; u_1] = f̃_B` and
//!   the faces beyond follow from the propagators `u_{m+1} = P_R u_m`,
//!   `P_R = −(S_RR + D_R)⁻¹ S_RL` (m ≥ 1) and `u_{m−1} = P_L u_m`,
//!   `P_L = −(S_LL + D_L)⁻¹ S_LR` (m ≤ 0).
//! * **Dispersion** ([`Condensed::bloch_waves`]): the eigenvalues of `P_R` are
//!   the Bloch factors λ of the waves decaying towards +x; `κ = i ln λ / L`
//!   (Re κ folded into (−π/L, π/L]), decay `−20 lg(e) Im κ` dB/m.
//! * **Interior recovery**: the interior of cell n is
//!   `u_I = δ_{n0} D_II⁻¹ f_I − X_B [u_n; u_{n+1}]`, so the full field of any
//!   span costs one dense product ([`PeriodicCell::span_response`]).
//!
//! Cost per frequency: one sparse LU of `D_II` with 2n_f + loads right-hand
//! sides (O(n_I b² + n_I n_f)), a dense product for S (O(nnz(D_BI) n_f)),
//! then either N dense n_f × n_f LUs (Floquet, O(N n_f³)) or ~k = 10–14
//! doubling steps of a few dense n_f³ products (exact).

use std::collections::BTreeMap;
use std::sync::Arc;

use faer::linalg::solvers::Solve;
use faer::Mat;
use railnoise_core::c64;
use railnoise_fem::{LinearSolver, SparseLu, SparsityPattern};
use rayon::prelude::*;

use crate::harmonic::StructuralMatrices;
use crate::linalg::solver_err;
use crate::model::Reduction;
use crate::StructureError;

/// 20 lg(e): dB per neper of amplitude.
pub const DB_PER_NEPER: f64 = 8.685_889_638_065_035;

const Z: c64 = c64 { re: 0.0, im: 0.0 };

/// Where a reduced DOF of the cell sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Interior(usize),
    /// Boundary index: `0..n_f` left face, `n_f..2n_f` right face.
    Boundary(usize),
}

/// The four real matrix values of one entry: K, K_η, C, M.
type Quad = [f64; 4];

fn dynamic(v: &Quad, omega: f64) -> c64 {
    c64::new(v[0] - omega * omega * v[3], v[1] + omega * v[2])
}

/// One periodic cell: its reduced matrices, the face pairing and the
/// frequency-independent blocks prepared for condensation.
pub struct PeriodicCell {
    /// The cell's reduced matrices (fixed DOFs eliminated; no periodicity).
    pub matrices: StructuralMatrices,
    /// Full ↔ reduced DOFs of the cell model (identity for a matrix-only cell).
    pub reduction: Reduction,
    /// Period L, m.
    pub length: f64,
    interior: Vec<usize>,
    left: Vec<usize>,
    right: Vec<usize>,
    slot: Vec<Slot>,
    ii_pattern: Arc<SparsityPattern>,
    ii_vals: [Vec<f64>; 4],
    ib: Vec<(usize, usize, Quad)>,
    bi: Vec<(usize, usize, Quad)>,
    bb: Vec<(usize, usize, Quad)>,
    lu: SparseLu<c64>,
}

/// A cell condensed to its faces at one frequency, with its loads.
pub struct Condensed {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    n_i: usize,
    nf: usize,
    n_loads: usize,
    /// `D_II⁻¹ [D_IB, f_I]`, column-major `n_I × (2n_f + loads)`.
    x: Vec<c64>,
    /// Face dynamic stiffness `2n_f × 2n_f`.
    s: Mat<c64>,
    /// Condensed loads `2n_f × loads`.
    fb: Mat<c64>,
    length: f64,
}

/// A Bloch wave at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlochWave {
    /// Bloch factor λ = e^{−iκL} over one cell (|λ| < 1: decaying towards +x).
    pub lambda: c64,
    /// Bloch wavenumber κ, rad/m (Re κ in (−π/L, π/L], Im κ ≤ 0).
    pub kappa: c64,
    /// Amplitude decay rate −20 lg(e) Im κ, dB/m.
    pub decay_db_per_m: f64,
}

/// Face displacements of the infinite structure for one load in cell 0.
pub enum FaceResponse {
    /// Trapezoid rule of the inverse Floquet transform: κ points and û(κ).
    Floquet {
        /// λ_j = e^{−iκ_j L} of the N quadrature points.
        lambdas: Vec<c64>,
        /// û(κ_j) on the left face, one vector of n_f per point.
        hats: Vec<Vec<c64>>,
    },
    /// Semi-infinite condensation: faces 0 and 1 and the propagators.
    Exact {
        /// Face 0 (left face of cell 0).
        u0: Vec<c64>,
        /// Face 1 (right face of cell 0).
        u1: Vec<c64>,
        /// `u_{m+1} = P_R u_m`, m ≥ 1.
        pr: Mat<c64>,
        /// `u_{m−1} = P_L u_m`, m ≤ 0.
        pl: Mat<c64>,
    },
}

impl FaceResponse {
    /// Displacements of face m (the left face of cell m), n_f values.
    pub fn face(&self, m: i64) -> Vec<c64> {
        match self {
            FaceResponse::Floquet { lambdas, hats } => {
                let n = lambdas.len() as f64;
                let nf = hats.first().map_or(0, Vec::len);
                let mut u = vec![Z; nf];
                for (l, h) in lambdas.iter().zip(hats) {
                    let w = l.powi(m as i32) / n;
                    u.iter_mut().zip(h).for_each(|(a, b)| *a += w * b);
                }
                u
            }
            FaceResponse::Exact { u0, u1, pr, pl } => {
                let (mut u, p, steps) = if m >= 1 {
                    (u1.clone(), pr, (m - 1) as usize)
                } else {
                    (u0.clone(), pl, (-m) as usize)
                };
                for _ in 0..steps {
                    u = mat_vec(p, &u);
                }
                u
            }
        }
    }
}

impl FaceResponse {
    /// Displacements of faces `from..=to` (in order), each propagated from its
    /// neighbour once (the exact response) or summed over κ (Floquet).
    pub fn faces(&self, from: i64, to: i64) -> Vec<Vec<c64>> {
        match self {
            FaceResponse::Exact { pr, pl, .. } => {
                let mut out: Vec<Vec<c64>> = Vec::new();
                let mut m = from;
                while m <= to {
                    let next = match out.last() {
                        Some(prev) if m >= 2 => mat_vec(pr, prev),
                        _ if m <= 0 && to >= m => {
                            // left side: walk from face 0 down to `m`, then reverse
                            let stop = to.min(0);
                            let mut left = vec![self.face(stop)];
                            for _ in m..stop {
                                let u = mat_vec(pl, left.last().map_or(&[][..], |v| v));
                                left.push(u);
                            }
                            left.reverse();
                            m = stop + 1;
                            out.extend(left);
                            continue;
                        }
                        _ => self.face(m),
                    };
                    out.push(next);
                    m += 1;
                }
                out
            }
            FaceResponse::Floquet { .. } => (from..=to).map(|m| self.face(m)).collect(),
        }
    }
}

fn mat_vec(a: &Mat<c64>, x: &[c64]) -> Vec<c64> {
    let mut y = vec![Z; a.nrows()];
    for (j, xj) in x.iter().enumerate() {
        let col = a.col(j);
        for (i, yi) in y.iter_mut().enumerate() {
            *yi += col[i] * xj;
        }
    }
    y
}

fn finite(m: &Mat<c64>) -> bool {
    (0..m.ncols()).all(|j| {
        m.col(j)
            .iter()
            .all(|v| v.re.is_finite() && v.im.is_finite())
    })
}

fn norm_max(m: &Mat<c64>) -> f64 {
    (0..m.ncols())
        .flat_map(|j| m.col(j).iter().map(|v| v.norm()).collect::<Vec<_>>())
        .fold(0.0, f64::max)
}

impl PeriodicCell {
    /// A cell from reduced matrices and the paired face DOFs (`left[k]` and
    /// `right[k]` are the same DOF one period apart); every other reduced
    /// DOF is interior. `reduction` maps the cell model's full DOFs to these.
    pub fn new(
        matrices: StructuralMatrices,
        reduction: Reduction,
        length: f64,
        left: Vec<usize>,
        right: Vec<usize>,
    ) -> Result<Self, StructureError> {
        crate::error::check_positive("periodic cell length", length)?;
        let n = matrices.n_dofs();
        crate::error::check_len("periodic cell right-face DOFs", left.len(), right.len())?;
        if left.is_empty() {
            return Err(StructureError::PeriodicFaces {
                node: 0,
                position: [0.0; 3],
                reason: "the cell has no free DOF on its end faces".into(),
            });
        }
        let mut slot = vec![None; n];
        let nf = left.len();
        for (b, &d) in left.iter().chain(&right).enumerate() {
            let s = slot.get_mut(d).ok_or_else(|| StructureError::BadIndex {
                what: "periodic face DOF".into(),
                index: d,
                count: n,
            })?;
            if s.is_some() {
                return Err(StructureError::PeriodicFaces {
                    node: d,
                    position: [0.0; 3],
                    reason: format!("reduced DOF {d} is listed twice on the end faces"),
                });
            }
            *s = Some(Slot::Boundary(b));
        }
        let mut interior = Vec::with_capacity(n - 2 * nf);
        let slot: Vec<Slot> = slot
            .into_iter()
            .enumerate()
            .map(|(d, s)| {
                s.unwrap_or_else(|| {
                    interior.push(d);
                    Slot::Interior(interior.len() - 1)
                })
            })
            .collect();
        let parts = [
            &matrices.stiffness,
            &matrices.hysteretic,
            &matrices.damping,
            &matrices.mass,
        ];
        let mut ii: BTreeMap<(usize, usize), Quad> = BTreeMap::new();
        let mut ib: BTreeMap<(usize, usize), Quad> = BTreeMap::new();
        let mut bi: BTreeMap<(usize, usize), Quad> = BTreeMap::new();
        let mut bb: BTreeMap<(usize, usize), Quad> = BTreeMap::new();
        for (q, a) in parts.iter().enumerate() {
            crate::linalg::check_square("periodic cell matrix", a, n)?;
            let a = a.as_faer();
            let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.val());
            for j in 0..n {
                for p in cp[j]..cp[j + 1] {
                    let map = match (slot[ri[p]], slot[j]) {
                        (Slot::Interior(r), Slot::Interior(c)) => ii.entry((r, c)),
                        (Slot::Interior(r), Slot::Boundary(c)) => ib.entry((r, c)),
                        (Slot::Boundary(r), Slot::Interior(c)) => bi.entry((r, c)),
                        (Slot::Boundary(r), Slot::Boundary(c)) => bb.entry((r, c)),
                    };
                    map.or_insert([0.0; 4])[q] += v[p];
                }
            }
        }
        let n_i = interior.len();
        let entries: Vec<(usize, usize)> = ii.keys().copied().collect();
        let ii_pattern = Arc::new(SparsityPattern::from_entries(n_i, &entries)?);
        let mut ii_vals = [
            vec![0.0; ii_pattern.nnz()],
            vec![0.0; ii_pattern.nnz()],
            vec![0.0; ii_pattern.nnz()],
            vec![0.0; ii_pattern.nnz()],
        ];
        for (&(r, c), v) in &ii {
            if let Some(p) = ii_pattern.position(r, c) {
                for q in 0..4 {
                    ii_vals[q][p] = v[q];
                }
            }
        }
        let mut lu = SparseLu::new();
        lu.analyse(&ii_pattern)
            .map_err(|e| solver_err("periodic cell interior (symbolic LU)", e))?;
        let flat = |m: BTreeMap<(usize, usize), Quad>| -> Vec<(usize, usize, Quad)> {
            m.into_iter().map(|((r, c), v)| (r, c, v)).collect()
        };
        Ok(Self {
            matrices,
            reduction,
            length,
            interior,
            left,
            right,
            slot,
            ii_pattern,
            ii_vals,
            ib: flat(ib),
            bi: flat(bi),
            bb: flat(bb),
            lu,
        })
    }

    /// Face DOFs n_f (per face).
    pub fn n_face(&self) -> usize {
        self.left.len()
    }

    /// Interior DOFs.
    pub fn n_interior(&self) -> usize {
        self.interior.len()
    }

    /// Reduced DOFs of the cell.
    pub fn n_dofs(&self) -> usize {
        self.slot.len()
    }

    /// The left and right face DOFs (reduced, paired).
    pub fn faces(&self) -> (&[usize], &[usize]) {
        (&self.left, &self.right)
    }

    /// The Bloch reduction `T(κ)`: for each reduced DOF its independent
    /// unknown (interior and left face numbered 0.., interior first) and its
    /// factor (1, or λ = e^{−iκL} on the right face).
    pub fn bloch_reduction(&self, kappa: c64) -> Vec<(usize, c64)> {
        let lambda = (c64::new(0.0, -1.0) * kappa * self.length).exp();
        let n_i = self.interior.len();
        let nf = self.left.len();
        self.slot
            .iter()
            .map(|s| match *s {
                Slot::Interior(k) => (k, c64::new(1.0, 0.0)),
                Slot::Boundary(b) if b < nf => (n_i + b, c64::new(1.0, 0.0)),
                Slot::Boundary(b) => (n_i + b - nf, lambda),
            })
            .collect()
    }

    /// The Bloch cell operator `T(κ)ᴴ D(ω) T(κ)` on the independent DOFs
    /// (interior, then left face) as fem's sparse complex matrix, and the
    /// reduced load `T(κ)ᴴ f` for a cell load `f` (reduced DOFs). Real κ:
    /// the Bloch response of the cell; the direct check of [`Self::condense`].
    pub fn bloch_operator(
        &self,
        frequency_hz: f64,
        kappa: f64,
        load: &[c64],
    ) -> Result<(railnoise_fem::SparseMatrix<c64>, Vec<c64>), StructureError> {
        crate::error::check_len("periodic cell load", self.n_dofs(), load.len())?;
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let t = self.bloch_reduction(c64::new(kappa, 0.0));
        let n = self.interior.len() + self.left.len();
        let m = &self.matrices;
        let mut acc: BTreeMap<(usize, usize), c64> = BTreeMap::new();
        for (q, a) in [
            m.stiffness.as_faer(),
            m.hysteretic.as_faer(),
            m.damping.as_faer(),
            m.mass.as_faer(),
        ]
        .iter()
        .enumerate()
        {
            let mut unit = [0.0; 4];
            unit[q] = 1.0;
            let scale = dynamic(&unit, omega);
            let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.val());
            for j in 0..a.ncols() {
                for p in cp[j]..cp[j + 1] {
                    let (ja, ta) = t[ri[p]];
                    let (jb, tb) = t[j];
                    *acc.entry((ja, jb)).or_insert(Z) += ta.conj() * tb * scale * v[p];
                }
            }
        }
        let entries: Vec<(usize, usize)> = acc.keys().copied().collect();
        let pattern = Arc::new(SparsityPattern::from_entries(n, &entries)?);
        let mut a = railnoise_fem::SparseMatrix::zeros(pattern);
        for (&(r, c), v) in &acc {
            a.add(r, c, *v)?;
        }
        let mut f = vec![Z; n];
        for (d, (j, tj)) in t.iter().enumerate() {
            f[*j] += tj.conj() * load[d];
        }
        Ok((a, f))
    }

    /// Undamped Bloch modes where `T(κ)` is real: κ = 0 (`antiperiodic`
    /// false, u_R = u_L) or κ = π/L (true, u_R = −u_L), the `count` modes
    /// found by shift-invert Lanczos about `near_hz`; shapes on the cell's
    /// reduced DOFs.
    pub fn real_bloch_modes(
        &self,
        antiperiodic: bool,
        count: usize,
        near_hz: f64,
    ) -> Result<Vec<crate::Mode>, StructureError> {
        crate::error::check_non_negative("near_hz", near_hz)?;
        let kappa = if antiperiodic {
            std::f64::consts::PI / self.length
        } else {
            0.0
        };
        let t: Vec<(usize, f64)> = self
            .bloch_reduction(c64::new(kappa, 0.0))
            .into_iter()
            .map(|(j, f)| (j, f.re.round()))
            .collect();
        let n = self.interior.len() + self.left.len();
        let reduce = |a: faer::sparse::SparseColMatRef<'_, usize, f64>| {
            let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.val());
            let mut e = Vec::with_capacity(v.len());
            for j in 0..a.ncols() {
                for p in cp[j]..cp[j + 1] {
                    let (ja, ta) = t[ri[p]];
                    let (jb, tb) = t[j];
                    e.push((ja, jb, ta * tb * v[p]));
                }
            }
            crate::linalg::from_triplets(n, &e)
        };
        let k = reduce(self.matrices.stiffness.as_faer())?;
        let m = reduce(self.matrices.mass.as_faer())?;
        let modes = crate::lowest_modes(
            &k,
            &m,
            count.clamp(1, n),
            crate::LanczosOptions {
                shift: (2.0 * std::f64::consts::PI * near_hz).powi(2),
                ..Default::default()
            },
        )?;
        Ok(modes
            .into_iter()
            .map(|md| crate::Mode {
                shape: t.iter().map(|&(j, f)| f * md.shape[j]).collect(),
                ..md
            })
            .collect())
    }

    /// Condense the cell to its faces at `frequency_hz` for the cell loads
    /// `loads` (each a vector on the reduced DOFs).
    pub fn condense(
        &self,
        frequency_hz: f64,
        loads: &[Vec<c64>],
    ) -> Result<Condensed, StructureError> {
        crate::error::check_non_negative("frequency_hz", frequency_hz)?;
        for l in loads {
            crate::error::check_len("periodic cell load", self.n_dofs(), l.len())?;
        }
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let (n_i, nf, nl) = (self.interior.len(), self.left.len(), loads.len());
        let cols = 2 * nf + nl;
        let bytes = (n_i as f64) * (cols as f64) * 16.0;
        if bytes > 8.0 * (1u64 << 30) as f64 {
            return Err(StructureError::OutOfRange {
                field: "periodic cell condensation memory (interior DOFs × face DOFs × 16 B)"
                    .into(),
                value: bytes,
                allowed: "≤ 8 GiB; coarsen the cell's section mesh".into(),
            });
        }
        let vals: Vec<c64> = (0..self.ii_pattern.nnz())
            .map(|p| {
                dynamic(
                    &[
                        self.ii_vals[0][p],
                        self.ii_vals[1][p],
                        self.ii_vals[2][p],
                        self.ii_vals[3][p],
                    ],
                    omega,
                )
            })
            .collect();
        let a = railnoise_fem::SparseMatrix::from_values(self.ii_pattern.clone(), vals)?;
        let mut lu = self.lu.clone().with_parallelism(faer::Par::Seq);
        let what = format!("periodic cell interior dynamic stiffness at {frequency_hz} Hz");
        lu.factorise(&a).map_err(|e| solver_err(&what, e))?;
        let mut x = vec![Z; n_i * cols];
        for &(r, c, ref v) in &self.ib {
            x[c * n_i + r] += dynamic(v, omega);
        }
        let mut s = Mat::<c64>::zeros(2 * nf, 2 * nf);
        let mut fb = Mat::<c64>::zeros(2 * nf, nl);
        for (l, f) in loads.iter().enumerate() {
            for (d, v) in f.iter().enumerate() {
                match self.slot[d] {
                    Slot::Interior(k) => x[(2 * nf + l) * n_i + k] += v,
                    Slot::Boundary(b) => fb[(b, l)] += v,
                }
            }
        }
        if n_i > 0 {
            lu.solve_many_in_place(&mut x, cols)
                .map_err(|e| solver_err(&what, e))?;
        }
        for &(r, c, ref v) in &self.bb {
            s[(r, c)] += dynamic(v, omega);
        }
        for &(b, i, ref v) in &self.bi {
            let d = dynamic(v, omega);
            for col in 0..2 * nf {
                s[(b, col)] -= d * x[col * n_i + i];
            }
            for l in 0..nl {
                fb[(b, l)] -= d * x[(2 * nf + l) * n_i + i];
            }
        }
        Ok(Condensed {
            frequency_hz,
            n_i,
            nf,
            n_loads: nl,
            x,
            s,
            fb,
            length: self.length,
        })
    }

    /// The cell's reduced DOF vector of span n from the face response
    /// (`load` indexes the loads given to [`Self::condense`]).
    pub fn span_response(
        &self,
        c: &Condensed,
        field: &FaceResponse,
        load: usize,
        n: i64,
    ) -> Result<Vec<c64>, StructureError> {
        let (ul, ur) = (field.face(n), field.face(n + 1));
        self.cell_vector(c, load, n == 0, &ul, &ur)
    }

    /// The response at one reduced cell DOF `dof` of span n, given the
    /// displacements of faces n and n + 1 (O(n_f), no cell vector).
    pub fn dof_response(
        &self,
        c: &Condensed,
        load: usize,
        n: i64,
        ul: &[c64],
        ur: &[c64],
        dof: usize,
    ) -> Result<c64, StructureError> {
        let slot = *self.slot.get(dof).ok_or_else(|| StructureError::BadIndex {
            what: "periodic cell DOF".into(),
            index: dof,
            count: self.slot.len(),
        })?;
        if load >= c.n_loads {
            return Err(StructureError::BadIndex {
                what: "periodic cell load".into(),
                index: load,
                count: c.n_loads,
            });
        }
        let nf = c.nf;
        Ok(match slot {
            Slot::Boundary(b) if b < nf => ul[b],
            Slot::Boundary(b) => ur[b - nf],
            Slot::Interior(k) => {
                let n_i = c.n_i;
                let mut v = if n == 0 {
                    c.x[(2 * nf + load) * n_i + k]
                } else {
                    Z
                };
                for (b, ub) in ul.iter().chain(ur).enumerate() {
                    v -= c.x[b * n_i + k] * ub;
                }
                v
            }
        })
    }

    /// The Bloch response of the cell at real κ for load `load` (the
    /// cell-0 displacements under the loads `f e^{−iκnL}` in every cell n).
    pub fn bloch_response(
        &self,
        c: &Condensed,
        load: usize,
        kappa: f64,
    ) -> Result<Vec<c64>, StructureError> {
        let lambda = c64::new(0.0, -kappa * self.length).exp();
        let u = c.bloch_hat(load, lambda)?;
        let ur: Vec<c64> = u.iter().map(|v| v * lambda).collect();
        self.cell_vector(c, load, true, &u, &ur)
    }

    fn cell_vector(
        &self,
        c: &Condensed,
        load: usize,
        loaded: bool,
        ul: &[c64],
        ur: &[c64],
    ) -> Result<Vec<c64>, StructureError> {
        if load >= c.n_loads {
            return Err(StructureError::BadIndex {
                what: "periodic cell load".into(),
                index: load,
                count: c.n_loads,
            });
        }
        let (n_i, nf) = (c.n_i, c.nf);
        let mut ui: Vec<c64> = if loaded {
            c.x[(2 * nf + load) * n_i..(2 * nf + load + 1) * n_i].to_vec()
        } else {
            vec![Z; n_i]
        };
        for (b, ub) in ul.iter().chain(ur).enumerate() {
            let col = &c.x[b * n_i..(b + 1) * n_i];
            ui.iter_mut().zip(col).for_each(|(a, x)| *a -= x * ub);
        }
        let mut out = vec![Z; self.n_dofs()];
        for (k, &d) in self.interior.iter().enumerate() {
            out[d] = ui[k];
        }
        for k in 0..nf {
            out[self.left[k]] = ul[k];
            out[self.right[k]] = ur[k];
        }
        Ok(out)
    }

    /// The inverse Floquet transform by the N-point trapezoid rule in κ
    /// (κ_j = −π/L + 2πj/(NL)), for load `load`.
    pub fn floquet(
        &self,
        c: &Condensed,
        load: usize,
        points: usize,
    ) -> Result<FaceResponse, StructureError> {
        if !(2..=1 << 16).contains(&points) || !points.is_multiple_of(2) {
            return Err(StructureError::OutOfRange {
                field: "floquet points".into(),
                value: points as f64,
                allowed: "even, [2, 65536]".into(),
            });
        }
        let lambdas: Vec<c64> = (0..points)
            .map(|j| {
                let kappa = (-std::f64::consts::PI
                    + 2.0 * std::f64::consts::PI * j as f64 / points as f64)
                    / self.length;
                c64::new(0.0, -kappa * self.length).exp()
            })
            .collect();
        let hats = lambdas
            .par_iter()
            .map(|&l| c.bloch_hat(load, l))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(FaceResponse::Floquet { lambdas, hats })
    }

    /// The exact infinite-structure face response (semi-infinite
    /// condensation by doubling) for load `load`.
    pub fn infinite(&self, c: &Condensed, load: usize) -> Result<FaceResponse, StructureError> {
        c.infinite(load)
    }
}

impl Condensed {
    /// Face DOFs per face.
    pub fn n_face(&self) -> usize {
        self.nf
    }

    fn block(&self, r: usize, c: usize) -> Mat<c64> {
        let nf = self.nf;
        Mat::from_fn(nf, nf, |i, j| self.s[(r * nf + i, c * nf + j)])
    }

    /// `û = Â(λ)⁻¹ (f̃_L + λ⁻¹ f̃_R)` on the left face.
    fn bloch_hat(&self, load: usize, lambda: c64) -> Result<Vec<c64>, StructureError> {
        let nf = self.nf;
        if load >= self.n_loads {
            return Err(StructureError::BadIndex {
                what: "periodic cell load".into(),
                index: load,
                count: self.n_loads,
            });
        }
        let li = lambda.inv();
        let a = Mat::<c64>::from_fn(nf, nf, |i, j| {
            self.s[(i, j)]
                + self.s[(nf + i, nf + j)]
                + lambda * self.s[(i, nf + j)]
                + li * self.s[(nf + i, j)]
        });
        let mut rhs = Mat::<c64>::from_fn(nf, 1, |i, _| {
            self.fb[(i, load)] + li * self.fb[(nf + i, load)]
        });
        a.partial_piv_lu().solve_in_place(rhs.as_mut());
        if !finite(&rhs) {
            return Err(StructureError::Singular {
                what: format!(
                    "Bloch face operator at {} Hz, λ = {lambda}",
                    self.frequency_hz
                ),
                detail: "solution is not finite (an undamped wave at this κ)".into(),
                source: None,
            });
        }
        Ok((0..nf).map(|i| rhs[(i, 0)]).collect())
    }

    /// The condensed stiffnesses `(D_L, D_R)` of the semi-infinite chains
    /// left of face 0 and right of face 1, by cyclic reduction.
    pub fn semi_infinite(&self) -> Result<(Mat<c64>, Mat<c64>), StructureError> {
        let (sll, slr, srl, srr) = (
            self.block(0, 0),
            self.block(0, 1),
            self.block(1, 0),
            self.block(1, 1),
        );
        let mut alpha = slr;
        let mut beta = srl;
        let mut es_r = sll.clone();
        let mut es_l = srr.clone();
        let mut eps = &sll + &srr;
        const MAX_STEPS: usize = 40;
        for step in 0..MAX_STEPS {
            let lu = eps.partial_piv_lu();
            let ga = lu.solve(&alpha);
            let gb = lu.solve(&beta);
            let agb = &alpha * &gb;
            let bga = &beta * &ga;
            es_r -= &agb;
            es_l -= &bga;
            eps = &eps - &agb - &bga;
            alpha = &alpha * &ga;
            beta = &beta * &gb;
            if !finite(&eps) {
                break;
            }
            let scale = norm_max(&eps).max(f64::MIN_POSITIVE);
            if norm_max(&alpha) * norm_max(&beta) <= 1e-32 * scale * scale {
                tracing::debug!(step, "semi-infinite condensation converged");
                return Ok((es_l, es_r));
            }
        }
        Err(StructureError::NotConverged {
            what: format!(
                "semi-infinite condensation (cyclic reduction) at {} Hz",
                self.frequency_hz
            ),
            iterations: MAX_STEPS,
            detail: "the cell couplings did not decay: a wave without damping?".into(),
        })
    }

    fn infinite(&self, load: usize) -> Result<FaceResponse, StructureError> {
        if load >= self.n_loads {
            return Err(StructureError::BadIndex {
                what: "periodic cell load".into(),
                index: load,
                count: self.n_loads,
            });
        }
        let nf = self.nf;
        let (dl, dr) = self.semi_infinite()?;
        let a = Mat::<c64>::from_fn(2 * nf, 2 * nf, |i, j| {
            let mut v = self.s[(i, j)];
            if i < nf && j < nf {
                v += dl[(i, j)];
            } else if i >= nf && j >= nf {
                v += dr[(i - nf, j - nf)];
            }
            v
        });
        let mut rhs = Mat::<c64>::from_fn(2 * nf, 1, |i, _| self.fb[(i, load)]);
        a.partial_piv_lu().solve_in_place(rhs.as_mut());
        let (pr, pl) = self.propagators(&dl, &dr);
        if !finite(&rhs) || !finite(&pr) || !finite(&pl) {
            return Err(StructureError::Singular {
                what: format!("infinite periodic structure at {} Hz", self.frequency_hz),
                detail: "face solution is not finite".into(),
                source: None,
            });
        }
        Ok(FaceResponse::Exact {
            u0: (0..nf).map(|i| rhs[(i, 0)]).collect(),
            u1: (0..nf).map(|i| rhs[(nf + i, 0)]).collect(),
            pr,
            pl,
        })
    }

    fn propagators(&self, dl: &Mat<c64>, dr: &Mat<c64>) -> (Mat<c64>, Mat<c64>) {
        let srr_dr = &self.block(1, 1) + dr;
        let pr = -(srr_dr.partial_piv_lu().solve(self.block(1, 0)));
        let sll_dl = &self.block(0, 0) + dl;
        let pl = -(sll_dl.partial_piv_lu().solve(self.block(0, 1)));
        (pr, pl)
    }

    /// The Bloch waves decaying towards +x (the eigenvalues of `P_R`),
    /// least decaying first.
    pub fn bloch_waves(&self) -> Result<Vec<BlochWave>, StructureError> {
        let (dl, dr) = self.semi_infinite()?;
        let (pr, _) = self.propagators(&dl, &dr);
        let ev = pr.eigenvalues().map_err(|e| StructureError::NotConverged {
            what: format!("Bloch propagator eigenvalues at {} Hz", self.frequency_hz),
            iterations: 0,
            detail: format!("{e:?}"),
        })?;
        let mut waves: Vec<BlochWave> = ev
            .into_iter()
            .filter(|l| l.norm() > 0.0 && l.norm().is_finite())
            .map(|lambda| {
                let kappa = c64::new(-lambda.arg(), lambda.norm().ln()) / self.length;
                BlochWave {
                    lambda,
                    kappa,
                    decay_db_per_m: -DB_PER_NEPER * kappa.im,
                }
            })
            .collect();
        waves.sort_by(|a, b| a.decay_db_per_m.total_cmp(&b.decay_db_per_m));
        Ok(waves)
    }
}
