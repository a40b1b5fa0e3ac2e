//! MUMPS (MUltifrontal Massively Parallel sparse direct Solver) as a
//! [`LinearSolver`], behind the off-by-default `mumps` feature: Debian's
//! `libmumps-dev` 5.5 (the MPI build, on Open MPI), complex double `zmumps` and
//! real double `dmumps` through a C shim (`src/mumps/shim.c`).
//! See the crate manual, section "MUMPS backend".

mod ffi;

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use ffi::Instance;
pub use ffi::MumpsScalar;

use crate::error::FemError;
use crate::solver::{
    check_pattern, check_rhs, finite_solution, LinearSolver, MumpsRanks, SolverStats,
};
use crate::sparse::{SparseMatrix, SparsityPattern};

/// Options of [`MumpsLu`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MumpsOptions {
    /// Out-of-core factorisation (ICNTL(22) = 1): the factors go to files in
    /// [`MumpsOptions::ooc_tmpdir`], so the factorisation can exceed the RAM.
    pub out_of_core: bool,
    /// Directory of the out-of-core files (OOC_TMPDIR; < 256 bytes). `None`: MUMPS's
    /// default, the environment variable `MUMPS_OOC_TMPDIR`, else `/tmp`.
    pub ooc_tmpdir: Option<PathBuf>,
    /// One system per rank, or one system shared by all MPI ranks.
    pub ranks: MumpsRanks,
    /// Complex-symmetric (or real symmetric) matrix: SYM = 2, only the lower
    /// triangle is passed, LDLᵀ factorisation. `factorise` checks Aᵀ = A.
    pub symmetric: bool,
    /// Percentage increase of the estimated working space (ICNTL(14)); `None` keeps
    /// MUMPS's default. A too-small workspace is retried once with a larger one.
    pub workspace_percent: Option<u32>,
}

/// MUMPS's sparse LU (or LDLᵀ with [`MumpsOptions::symmetric`]): analysis (JOB = 1)
/// once per pattern, factorisation (JOB = 2) per matrix, solves (JOB = 3) with many
/// right-hand sides.
///
/// With [`MumpsRanks::All`] on more than one MPI rank every rank must make the same
/// calls in the same order (they are collective) with the same matrix; each rank
/// passes its share of the entries (distributed assembled input, ICNTL(18) = 3), the
/// right-hand side is read on rank 0 and the solution is broadcast to all ranks.
pub struct MumpsLu<T: MumpsScalar> {
    options: MumpsOptions,
    instance: Mutex<Option<Instance<T>>>,
    pattern: Option<Arc<SparsityPattern>>,
    /// This rank's entries: value positions of the CSC pattern (lower triangle only
    /// when symmetric).
    share: Vec<usize>,
    /// For the symmetric check: (lower position, its transpose's position).
    mirror: Vec<(usize, usize)>,
    world: bool,
    rank: usize,
    size: usize,
    factorised: bool,
    stats: SolverStats,
}

impl<T: MumpsScalar> Default for MumpsLu<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: MumpsScalar> std::fmt::Debug for MumpsLu<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MumpsLu")
            .field("options", &self.options)
            .field("rank", &self.rank)
            .field("size", &self.size)
            .field("stats", &self.stats)
            .finish()
    }
}

/// MUMPS's meaning of a negative INFOG(1) (user's guide 5.5, section 8).
pub fn mumps_error_meaning(code: i32) -> &'static str {
    match code {
        -1 => "an error occurred on another MPI rank (INFOG(2) names it)",
        -2 => "the number of entries (NNZ) is out of range",
        -3 => "invalid JOB sequence (e.g. factorisation without analysis)",
        -4 => "error in the user-given pivot order",
        -5 | -7 => "allocation of the analysis workspace failed (out of memory)",
        -6 => "the matrix is structurally singular (INFOG(2) = structural rank)",
        -8 | -9 | -17 | -20 => {
            "an internal workspace is too small (ICNTL(14) relaxation exhausted)"
        }
        -10 => "the matrix is numerically singular",
        -11 | -12 | -14 | -15 => "a workspace of the solve phase is too small",
        -13 => "a memory allocation failed (out of memory; INFOG(2) = size asked)",
        -16 => "N is out of range",
        -21 => "PAR = 0 needs more than one MPI rank",
        -22 => "an input array is missing or too small (INFOG(2) names it)",
        -40 => "SYM = 1 but the matrix is not positive definite",
        -44 => "the factors were discarded before the solve",
        -90 => "out-of-core file management failed (OOC_TMPDIR missing, not writable or full)",
        _ => "see the MUMPS user's guide, section 'Error diagnostics'",
    }
}

fn mumps_error(phase: &str, code: i32, detail: i32) -> FemError {
    FemError::Mumps {
        phase: phase.into(),
        code,
        detail,
        meaning: mumps_error_meaning(code).into(),
    }
}

/// INFOG counts of entries are negative when in millions.
fn entries(v: i32) -> usize {
    if v < 0 {
        (-(v as i64)) as usize * 1_000_000
    } else {
        v as usize
    }
}

impl<T: MumpsScalar> MumpsLu<T> {
    /// In-core, one system per rank, unsymmetric LU.
    pub fn new() -> MumpsLu<T> {
        Self::with_options(MumpsOptions::default())
    }

    /// With the given options.
    pub fn with_options(options: MumpsOptions) -> MumpsLu<T> {
        MumpsLu {
            options,
            instance: Mutex::new(None),
            pattern: None,
            share: Vec::new(),
            mirror: Vec::new(),
            world: false,
            rank: 0,
            size: 1,
            factorised: false,
            stats: SolverStats::default(),
        }
    }

    /// The options.
    pub fn options(&self) -> &MumpsOptions {
        &self.options
    }

    /// This process's rank and the number of ranks sharing the system (1 with
    /// [`MumpsRanks::This`]); (0, 1) before `analyse`.
    pub fn ranks(&self) -> (usize, usize) {
        (self.rank, self.size)
    }

    /// The MPI world as seen by MUMPS (MPI is initialised on first use):
    /// (rank, number of ranks).
    pub fn mpi_world() -> Result<(usize, usize), FemError> {
        let w = ffi::mpi_world().map_err(|c| mumps_error("MPI initialisation", c, 0))?;
        Ok((w.rank, w.size))
    }

    /// INFOG(i) of the last MUMPS call (0 before `analyse`): e.g. INFOG(16)/(26)
    /// estimated MB per rank in-core / out-of-core, INFOG(29) factor entries.
    pub fn infog(&self, i: i32) -> i32 {
        self.with_instance(|inst| inst.infog(i)).unwrap_or(0)
    }

    /// RINFOG(i) of the last MUMPS call (e.g. RINFOG(3): flops of the elimination).
    pub fn rinfog(&self, i: i32) -> f64 {
        self.with_instance(|inst| inst.rinfog(i)).unwrap_or(0.0)
    }

    fn with_instance<R>(&self, f: impl FnOnce(&mut Instance<T>) -> R) -> Option<R> {
        let mut g = self.instance.lock().unwrap_or_else(|e| e.into_inner());
        g.as_mut().map(f)
    }

    fn create(&mut self) -> Result<Instance<T>, FemError> {
        let w = ffi::mpi_world().map_err(|c| mumps_error("MPI initialisation", c, 0))?;
        self.world = self.options.ranks == MumpsRanks::All;
        (self.rank, self.size) = if self.world { (w.rank, w.size) } else { (0, 1) };
        let sym = if self.options.symmetric { 2 } else { 0 };
        let mut inst =
            Instance::<T>::new(sym, self.world).map_err(|c| mumps_error("JOB = -1", c, 0))?;
        // no printing: errors come back through INFOG
        for (i, v) in [(1, -1), (2, -1), (3, -1), (4, 0)] {
            inst.set_icntl(i, v);
        }
        inst.set_icntl(5, 0); // assembled input
        inst.set_icntl(18, if self.size > 1 { 3 } else { 0 });
        inst.set_icntl(22, i32::from(self.options.out_of_core));
        if let Some(p) = self.options.workspace_percent {
            inst.set_icntl(14, p.min(i32::MAX as u32) as i32);
        }
        if let Some(dir) = &self.options.ooc_tmpdir {
            let s = dir.to_string_lossy();
            inst.set_ooc_tmpdir(&s)
                .map_err(|max| FemError::OutOfRange {
                    field: "MUMPS out-of-core directory (ooc_tmpdir) length in bytes".into(),
                    value: s.len() as f64,
                    allowed: format!("< {max}, without NUL bytes"),
                })?;
        }
        Ok(inst)
    }

    /// This rank's share of the entries: CSC columns split in contiguous blocks
    /// of about equal entry counts over the ranks.
    fn split(&self, pattern: &SparsityPattern) -> (usize, usize) {
        let cp = pattern.col_ptr();
        let n = pattern.n();
        let nnz = cp.get(n).copied().unwrap_or(0);
        let first = |r: usize| cp.partition_point(|&p| p < nnz * r / self.size).min(n);
        (first(self.rank), first(self.rank + 1))
    }

    fn factorise_job(&mut self) -> Result<(), FemError> {
        let n = self.stats.n;
        let mut g = self.instance.lock().unwrap_or_else(|e| e.into_inner());
        let inst = g.as_mut().ok_or(FemError::NotFactorised)?;
        let mut info = inst.run(2);
        if matches!(info, -8 | -9 | -17 | -20) {
            // retry once with a larger relaxation of the estimated workspace
            let cur = inst.icntl(14).max(20);
            inst.set_icntl(14, cur.saturating_mul(2).max(cur.saturating_add(40)));
            info = inst.run(2);
        }
        match info {
            i if i >= 0 => Ok(()),
            -10 | -6 => Err(FemError::SingularSystem {
                n,
                detail: format!(
                    "MUMPS INFOG(1) = {info}, INFOG(2) = {}: {}",
                    inst.infog(2),
                    mumps_error_meaning(info)
                ),
            }),
            _ => Err(mumps_error("factorisation (JOB = 2)", info, inst.infog(2))),
        }
    }
}

impl<T: MumpsScalar> LinearSolver<T> for MumpsLu<T> {
    fn analyse(&mut self, pattern: &SparsityPattern) -> Result<(), FemError> {
        let t = Instant::now();
        let n = pattern.n();
        let n32 = i32::try_from(n).map_err(|_| FemError::OutOfRange {
            field: "MUMPS matrix dimension".into(),
            value: n as f64,
            allowed: format!("≤ {} (32-bit MUMPS_INT)", i32::MAX),
        })?;
        // one new instance per analysis: MUMPS keeps the options of JOB = -1
        {
            let mut g = self.instance.lock().unwrap_or_else(|e| e.into_inner());
            *g = None;
        }
        self.factorised = false;
        let mut inst = self.create()?;
        let (c0, c1) = self.split(pattern);
        let cp = pattern.col_ptr();
        let ri = pattern.row_idx();
        let (mut irn, mut jcn, mut share) = (Vec::new(), Vec::new(), Vec::new());
        self.mirror.clear();
        {
            let lo = cp.get(c0).copied().unwrap_or(0);
            let hi = cp.get(c1).copied().unwrap_or(lo);
            railnoise_core::check_memory(
                "the MUMPS coordinate input (row, column, value per entry)",
                (hi - lo) as f64 * (8.0 + std::mem::size_of::<T>() as f64 + 8.0),
                "a coarser mesh (fewer DOFs)",
            )?;
            irn.reserve(hi - lo);
            jcn.reserve(hi - lo);
            share.reserve(hi - lo);
            for j in c0..c1 {
                for k in cp[j]..cp[j + 1] {
                    let i = ri[k];
                    if self.options.symmetric && i < j {
                        continue;
                    }
                    if self.options.symmetric && i > j {
                        // position of (j, i): row j in column i
                        let col = &ri[cp[i]..cp[i + 1]];
                        match col.binary_search(&j) {
                            Ok(q) => self.mirror.push((k, cp[i] + q)),
                            Err(_) => {
                                return Err(FemError::PatternMismatch {
                                    reason: format!(
                                        "MUMPS symmetric mode needs a structurally symmetric \
                                         pattern; entry ({i}, {j}) has no ({j}, {i})"
                                    ),
                                })
                            }
                        }
                    }
                    // indices < n ≤ i32::MAX, checked above
                    irn.push(i as i32 + 1);
                    jcn.push(j as i32 + 1);
                    share.push(k);
                }
            }
        }
        inst.set_structure(n32, irn, jcn, self.size > 1);
        let info = inst.run(1);
        if info < 0 {
            let e = if info == -6 {
                FemError::SingularSystem {
                    n,
                    detail: format!(
                        "MUMPS analysis: structurally singular, structural rank {}",
                        inst.infog(2)
                    ),
                }
            } else {
                mumps_error("analysis (JOB = 1)", info, inst.infog(2))
            };
            return Err(e);
        }
        // INFOG(16) / INFOG(26): estimated MB (10⁶ bytes) per rank, in-core / out-of-core
        let mb = inst.infog(if self.options.out_of_core { 26 } else { 16 });
        railnoise_core::check_memory(
            &format!(
                "the MUMPS {} factorisation of {n} unknowns",
                if self.options.out_of_core {
                    "out-of-core"
                } else {
                    "in-core"
                }
            ),
            mb.max(0) as f64 * 1e6,
            "out_of_core = true, more MPI ranks (on more nodes) or a coarser mesh",
        )?;
        self.stats = SolverStats {
            n,
            nnz_a: pattern.nnz(),
            nnz_factor: Some(entries(inst.infog(20))),
            analyse_s: t.elapsed().as_secs_f64(),
            factorise_s: 0.0,
        };
        self.share = share;
        self.pattern = Some(Arc::new(pattern.clone()));
        *self.instance.lock().unwrap_or_else(|e| e.into_inner()) = Some(inst);
        Ok(())
    }

    fn factorise(&mut self, a: &SparseMatrix<T>) -> Result<(), FemError> {
        check_pattern(&self.pattern, a)?;
        let t = Instant::now();
        self.factorised = false;
        let v = a.values();
        if self.options.symmetric {
            let scale = v.iter().fold(0.0f64, |m, x| m.max(x.modulus()));
            for &(k, q) in &self.mirror {
                if (v[k] - v[q]).modulus() > 1e-12 * scale {
                    return Err(FemError::OutOfRange {
                        field: "MumpsOptions::symmetric (|A_ij − A_ji| / max|A|)".into(),
                        value: (v[k] - v[q]).modulus() / scale,
                        allowed: "≤ 1e-12 (use symmetric = false for this matrix)".into(),
                    });
                }
            }
        }
        let local: Vec<T> = self.share.iter().map(|&k| v[k]).collect();
        self.with_instance(|inst| inst.set_values(&local))
            .ok_or(FemError::NotFactorised)?;
        self.factorise_job()?;
        self.stats.factorise_s = t.elapsed().as_secs_f64();
        self.stats.nnz_factor = Some(entries(self.infog(29)));
        self.factorised = true;
        Ok(())
    }

    fn solve_many_in_place(&self, b: &mut [T], n_rhs: usize) -> Result<(), FemError> {
        if !self.factorised {
            return Err(FemError::NotFactorised);
        }
        let n = self.stats.n;
        check_rhs(n, b.len(), n_rhs)?;
        let nrhs = i32::try_from(n_rhs).map_err(|_| FemError::OutOfRange {
            field: "number of right-hand sides".into(),
            value: n_rhs as f64,
            allowed: format!("≤ {}", i32::MAX),
        })?;
        let (info, info2) = self
            .with_instance(|inst| (inst.solve(b, n as i32, nrhs), inst.infog(2)))
            .ok_or(FemError::NotFactorised)?;
        if info < 0 {
            return Err(mumps_error("solve (JOB = 3)", info, info2));
        }
        if self.world && self.size > 1 {
            ffi::bcast(b).map_err(|c| mumps_error("MPI broadcast of the solution", c, 0))?;
        }
        finite_solution(b, n)
    }

    fn n(&self) -> usize {
        self.pattern.as_ref().map_or(0, |p| p.n())
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }

    fn name(&self) -> &'static str {
        match (self.options.symmetric, self.options.out_of_core) {
            (false, false) => "MUMPS LU",
            (false, true) => "MUMPS LU (out-of-core)",
            (true, false) => "MUMPS LDLT",
            (true, true) => "MUMPS LDLT (out-of-core)",
        }
    }
}
