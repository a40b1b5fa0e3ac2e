//! # railnoise-fem: elements, quadrature, assembly and sparse solvers
//!
//! The finite-element machinery the structure and Helmholtz solvers stand
//! on — written once, here: Lagrange reference elements, quadrature, the
//! nodal DOF map, parallel assembly into faer sparse matrices on a pattern
//! built once, Dirichlet and multipoint constraints, Matrix Market export,
//! and the [`LinearSolver`] layer (symbolic factorisation once, numeric per
//! frequency). The [`AcousticSource`] stage-boundary trait lives here because
//! it needs the DOF map; its errors are [`SourceError`] (FE failures kept as the
//! source), and a face-integrated source (a vibrating surface) hands its integrand,
//! a [`FaceLoad`], to [`add_face_vector`], the face loop that
//! [`Assembler::add_face_vector`] runs too.
//!
//! ## Elements and conventions
//!
//! * [`CellType`]: line2/3, tri3/6, quad4/8/9, tet4/10, hex8/20/27,
//!   wedge6/15 (quad8, hex20 and wedge15 are serendipity; quad9, hex27 full
//!   Lagrange): the mesh crate's `railnoise_mesh::CellType`, re-exported, so
//!   geometry and solution share one reference element and one Lagrange basis
//!   (node order VTK's, wedges Gmsh-oriented). Reference domains: unit simplex for
//!   triangles/tetrahedra, [−1, 1]^d for tensor cells, unit triangle × [−1, 1]
//!   for wedges. Shape functions and reference gradients:
//!   [`CellType::shape_values`], [`CellType::shape_gradients`].
//! * Isoparametric map x(ξ) = Σ x_i N_i(ξ), Jacobian J_ab = ∂x_a/∂ξ_b
//!   ([`Jacobian`]); physical gradients ∇N = J⁻ᵀ ∇_ξ N. det J ≤ 0 (or NaN) at
//!   any quadrature point is [`FemError::InvertedElement`] naming the global
//!   cell index, the type and det J.
//! * [`FeValues`] / [`FaceValues`] tabulate a rule once per element type and
//!   `reinit` per cell without allocating (values, gradients, J×w, points;
//!   for faces the unit normal of the right-hand rule and |∂x/∂ξ × ∂x/∂η|·w).
//! * **DOFs** are nodal: node i carries `components` DOFs numbered
//!   `i·components + c` ([`FeSpace::dof`]). Element matrices use the same
//!   node-major local order and are **column-major**, `ke[i + j·n_local]`.
//! * P2/Q2: use a quadratic mesh (the mesh generators put mid-edge nodes on
//!   curved boundaries), or [`FeSpace::to_quadratic`] on a linear one (mid-edge
//!   nodes on the chords; `full_q2` gives quad9/hex27 instead of quad8/hex20).
//!
//! ## Quadrature ([`QuadratureRule`])
//!
//! Gauss–Legendre by Newton iteration (any n; used for tensor cells, the
//! wedge's ζ direction and radial infinite-element integrals,
//! [`gauss_legendre`]); triangles: Dunavant (1985) symmetric rules of degree
//! 1, 2, 4, 5, 6; tetrahedra: Keast (1986) rules with positive weights only
//! (4-point degree 2, 15-point degree 5, 24-point degree 6 — his negative-weight
//! degree-3 and degree-4 rules are not used); above degree 6, Stroud's collapsed
//! Gauss products (exact for any degree). So 2p + 2 ≤ 6 is covered by
//! tabulated symmetric rules for p ≤ 2. Face rules: [`QuadratureRule::on_face`]
//! maps a face rule into the cell's reference coordinates. Tests integrate
//! every monomial up to each rule's degree to 2e-14.
//!
//! ## Weak forms of the built-in kernels
//!
//! | kernel | form |
//! |---|---|
//! | [`Laplace`] | ∫_Ω c ∇u·∇v dΩ (per component for vector fields) |
//! | [`Mass`] | ∫_Ω c u v dΩ |
//! | [`BodyLoad`] | ∫_Ω f(x) v dΩ |
//! | [`FaceMass`] | ∫_Γ c u v dΓ (Robin / impedance terms) |
//! | [`FaceFluxLoad`] | ∫_Γ g(x, n) v dΓ (Neumann data) |
//!
//! Own kernels implement [`CellKernel`] / [`CellLoad`] / [`FaceKernel`] /
//! [`FaceLoad`]: given a [`Cell`] (index, region, nodes, coordinates) and a
//! re-initialised [`FeValues`], add into the zeroed buffer. Under the project's
//! e^{+iωt} convention a harmonic system is assembled as frequency-independent
//! parts and combined per frequency: A(ω) = K + iωC − ω²M (structure), or
//! K − k²M + ik C_IE (Helmholtz with infinite elements), by
//! [`SparseMatrix::set_linear_combination`] on the shared pattern — no
//! structure is rebuilt in a sweep. The verification problem −Δu − k²u = f
//! gives (K − k²M) u = F.
//!
//! ## Assembly ([`Assembler`])
//!
//! The sparsity pattern (CSC, sorted rows, structurally symmetric) is built
//! once from the cells' DOF lists (plus extra DOF lists, e.g. infinite
//! elements, via [`Assembler::build`], and the master couplings of
//! multipoint constraints via [`Assembler::with_constraints`]). Cells are
//! split into one contiguous range per rayon thread; each thread computes
//! element matrices into its own buffers and sums into its own copy of the
//! value array; the copies are added in parallel. Memory: threads × nnz
//! values. Real (`f64`) and complex ([`c64`]) scalars through [`Scalar`].
//!
//! ## Constraints ([`Constraints`])
//!
//! Lines u_s = Σ w_m u_m + g_s (Dirichlet: no masters; symmetry planes with
//! oblique normals, rigid links, periodicity: with masters; chains are
//! resolved by [`Constraints::close`]). [`Constraints::apply`] performs
//! A ← TᵀAT, b ← Tᵀ(b − Ag) in place on the assembled (combined) matrix, so it
//! is applied per frequency without touching the pattern; slave rows become
//! d·u_s = d·g_s with d the mean diagonal; [`Constraints::distribute`] fills
//! the slaves after the solve. Symmetry planes of a scalar field are natural
//! (nothing to do); for a displacement field on an axis-aligned plane, a
//! Dirichlet zero on the normal component.
//!
//! ## Solvers ([`LinearSolver`])
//!
//! `analyse(pattern)` once (fill-reducing ordering + symbolic factorisation),
//! `factorise(matrix)` per frequency, `solve_in_place` / `solve_many_in_place`
//! (column-major, many right-hand sides). [`SparseLu`]: faer's sparse LU with
//! partial pivoting (supernodal for 3-D FE matrices) — general, unsymmetric
//! and complex-symmetric systems, real or complex. [`SparseCholesky`]:
//! faer's LLᴴ for SPD systems. [`SparseLblt`]: faer's supernodal LBLᵀ with
//! intranode Bunch–Kaufman pivoting, for symmetric systems — real indefinite
//! ones (K − ω²M) directly, complex-symmetric ones (damped Helmholtz K − k²M,
//! impedance boundaries; Aᵀ = A but not Hermitian) through the real
//! equivalent [[B, C], [C, −B]][x; −y] = [f; g] of (B + iC)(x + iy) = f + ig,
//! interleaved per DOF. Its fill follows the pattern of A, whereas the
//! column-pivoted LU's follows AᵀA; on P2-tet Helmholtz matrices it is much
//! faster (numbers below). Unsymmetric systems (infinite elements) need the LU.
//!
//! **Fill-reducing ordering** ([`FillOrdering`], `.with_ordering(..)` on each
//! solver): the default is railnoise's pure-Rust [`nested_dissection`]
//! (recursive level-structure vertex separators of the graph, separators
//! last, AMD on pieces of ≤ [`ND_LEAF_SIZE`] vertices, postordered). The
//! Cholesky and LBLᵀ pass it to faer as `SymmetricOrdering::Custom` (for the
//! complex LBLᵀ, each DOF's real and imaginary rows stay adjacent); the LU
//! orders the graph of AᵀA and goes through faer's lower-level supernodal LU
//! (column etree, postorder, column counts, symbolic and numeric
//! factorisation with our column permutation). [`FillOrdering::Faer`] keeps
//! faer's own (COLAMD for the LU, AMD otherwise); [`FillOrdering::Metis`]
//! calls `METIS_NodeND` when railnoise-fem is built with the off-by-default
//! `metis` feature (vendored METIS C sources; needs a C compiler).
//! After each factorisation a probe solve with a known solution (one product
//! and one solve) turns a singular or numerically singular matrix into
//! [`FemError::SingularSystem`], whose message names the likely cause (a
//! floating body or a missing constraint); Cholesky's non-positive pivot is
//! [`FemError::NotPositiveDefinite`]. For a sweep: analyse once, clone the
//! solver into each rayon worker (the symbolic part is shared through an
//! `Arc`) and build it with `.with_parallelism(Par::Seq)`.
//!
//! ## MUMPS backend (`MumpsLu`, feature `mumps`, off by default)
//!
//! `MumpsLu` is MUMPS 5.5's multifrontal LU (CERFACS/Inria et al.; CeCILL-C
//! licence, LGPL-compatible, linked dynamically) as a [`LinearSolver`] for
//! [`c64`] (`zmumps`) and `f64` (`dmumps`). Build: Debian's `libmumps-dev`
//! (the MPI build, which pulls Open MPI) and `libopenmpi-dev`, then
//! `cargo build --features mumps`; without the feature nothing of it is
//! compiled and the default build needs only Rust. [`SolverBackend`]
//! (`faer_lu` default, `mumps { out_of_core, ranks }`, serde) selects it in
//! the Helmholtz and coupled solves; choosing `mumps` in a build without the
//! feature is [`FemError::FeatureDisabled`], naming the option and the packages.
//!
//! * **FFI**: MUMPS's instance struct (`ZMUMPS_STRUC_C`) changes layout between
//!   versions, so it never crosses into Rust: a C shim (`src/mumps/shim.c`,
//!   compiled by `cc` from the build script, only with the feature) is built
//!   against the installed headers and exposes an opaque pointer and setters
//!   (no bindgen, no libclang; a `_Static_assert` pins 32-bit `MUMPS_INT`). The
//!   `unsafe` code is confined to `src/mumps/ffi.rs`.
//! * **Phases**: `analyse` = JOB −1 (SYM 0, or 2 with
//!   `MumpsOptions::symmetric`: lower triangle, LDLᵀ, checked Aᵀ = A) and
//!   JOB 1 once per pattern; `factorise` = JOB 2 only, so a band's frequencies
//!   reuse the analysis; `solve_many_in_place` = JOB 3 with dense column-major
//!   right-hand sides (NRHS = n_rhs, LRHS = n); Drop = JOB −2. Indices 1-based.
//! * **ICNTLs**: 1–4 silence the output (errors come back through INFOG);
//!   5 = 0 assembled input; 18 = 0 centralised on one rank, 18 = 3 distributed
//!   assembled input on several (each rank passes a contiguous block of CSC
//!   columns of about nnz/ranks entries); 22 = 1 out-of-core with OOC_TMPDIR
//!   (`MumpsOptions::ooc_tmpdir`, else `MUMPS_OOC_TMPDIR` or `/tmp`);
//!   14 the workspace relaxation (MUMPS's default; INFOG(1) −8/−9/−17/−20 retry
//!   the factorisation once with max(2·ICNTL(14), ICNTL(14) + 40)). Ordering,
//!   scaling and pivoting stay MUMPS's defaults (ICNTL(7) automatic).
//! * **Errors**: INFOG(1) < 0 is [`FemError::Mumps`] with the phase, INFOG(1),
//!   INFOG(2) and MUMPS's meaning (`mumps_error_meaning`); −10 (numerically
//!   singular) and −6 (structurally singular) are [`FemError::SingularSystem`].
//!   After the analysis the estimated memory per rank (INFOG(16), out-of-core
//!   INFOG(26)) is checked against `railnoise_core::check_memory`.
//! * **MPI**: the parallel library needs MPI even on one rank. On first use the
//!   shim calls `MPI_Init_thread(MPI_THREAD_SERIALIZED)` unless the application
//!   initialised MPI (e.g. through rsmpi, in which case it also finalises); it
//!   registers `MPI_Finalize` at exit otherwise. A plain run is an Open MPI
//!   singleton. All MUMPS and MPI calls of a process go through one lock.
//!   [`MumpsRanks::This`] (default) factorises on `MPI_COMM_SELF` — each rank
//!   its own system, as when ranks split bands; [`MumpsRanks::All`] on
//!   `MPI_COMM_WORLD` — every rank makes the same calls with the same matrix,
//!   the right-hand sides are read on rank 0 and the solution is broadcast.
//!   The communicator reaches Fortran through `MPI_Comm_c2f`.
//!
//! ## Cost and its growth with the DOFs N
//!
//! * Pattern: O(nnz log) once. nnz(A) ≈ 27 N for P2 tetrahedra (scalar).
//! * Assembly: O(cells · n_q · n_local²), linear in N and parallel over cells;
//!   assembling a 10⁵-DOF P2 system takes seconds, the factorisation dominates.
//! * Direct factorisation of a 3-D P2 system: with nested dissection (the
//!   default ordering, pure Rust) the LBLᵀ fill grows as ≈ N^1.4 and its work
//!   as ≈ N², near the N^{4/3} fill and N² work bounds of nested dissection on
//!   3-D meshes; AMD/COLAMD orderings grow faster (fill ≈ N^1.5–1.65, work
//!   N^2.4–2.9) and ND halves their fill. The LU grows as ≈ N^2.3 with ND.
//!   METIS (feature `metis`) gives the same fill as ND on structured cubes and
//!   ≈ 20 % less on unstructured meshes. All orderings' solutions agree to
//!   round-off. Memory ends the range: on 24 GiB the largest P2 cube that
//!   factorises has ≈ 4·10⁵ DOFs.
//! * A solve costs ≈ N^1.4 (fill-proportional), small beside the factorisation.
//!
//! The measured tables (per ordering, per size, with the commands that
//! reproduce them) are in `docs/performance.md`, section "Sparse direct
//! factorisation".

//! ## Other pieces
//!
//! [`FeSpace::from_mesh`] (regions → cell blocks, face sets → face blocks),
//! [`FeSpace::boundary_faces`] / [`FeSpace::add_boundary_face_set`],
//! [`error_norms`] (L2 and H1-seminorm errors against an
//! [`railnoise_core::ExactSolution`]), [`interpolate`], [`write_matrix_market`]
//! / [`read_matrix_market`] / [`write_vector_market`] / [`read_vector_market`],
//! [`write_system_export`] (a named set of matrices and vectors plus a
//! `manifest.json` with the DOF count, sign convention and the
//! per-frequency composition A(f) = Σ c_i(f) M_i, so peers can re-solve;
//! the solver CLIs' `--export-matrix DIR`), and the
//! [`verification`] module (unit-cube meshes of every 3-D type, a
//! manufactured solution, the model problem used by the tests, `cargo xtask
//! validate` and the benches).
//!
//! ```
//! use railnoise_fem::verification::{unit_cube, Family};
//! use railnoise_fem::{Assembler, BodyLoad, Constraints, Laplace, LinearSolver, SparseCholesky};
//!
//! let space = unit_cube(4, Family::Tet, 1).unwrap();
//! let asm = Assembler::new(&space).unwrap();
//! let mut k = asm.matrix(&space, &Laplace { coefficient: 1.0 }).unwrap();
//! let mut f = asm.vector(&space, &BodyLoad { f: |_x: [f64; 3]| 1.0, extra_degree: 0 }).unwrap();
//! let mut c = Constraints::new();
//! for n in space.face_set_nodes("boundary").unwrap() {
//!     c.add_dirichlet(space.dof(n, 0), 0.0).unwrap();
//! }
//! c.apply(&mut k, &mut [&mut f]).unwrap();
//! let mut solver = SparseCholesky::new();
//! solver.analyse(asm.pattern()).unwrap();
//! solver.factorise(&k).unwrap();
//! solver.solve_in_place(&mut f).unwrap();
//! c.distribute(&mut f).unwrap();
//! assert!(f.iter().all(|u| *u >= 0.0));
//! ```
//!
//! ## Current limitations
//!
//! * Lagrange elements of order 1 and 2 only; no hierarchical/high-order, no
//!   pyramids, no H(curl)/H(div) elements.
//! * Quadratic cells created by [`FeSpace::to_quadratic`] are straight-sided;
//!   curved boundaries need a quadratic mesh or moving the new nodes.
//! * Parallel assembly keeps one value array per thread (threads × nnz
//!   memory); no graph colouring. Scatter positions are found by binary
//!   search per entry, not cached.
//! * [`SparseLblt`] pivots only inside supernodes (faer's intranode
//!   Bunch–Kaufman); a badly scaled indefinite system can lose accuracy
//!   there, which the conditioning probe reports as
//!   [`FemError::SingularSystem`] — fall back to [`SparseLu`] then. The
//!   complex-symmetric path doubles the real dimension (a native complex
//!   LDLᵀ would halve the work; faer only factors Hermitian matrices).
//! * The nested dissection takes its separators from BFS level structures
//!   (no multilevel refinement as in METIS): on unstructured meshes its fill
//!   is ≈ 20 % above METIS's. The LU's dissection orders the graph of AᵀA
//!   (≈ 4× the entries of A for P2), costing 0.5–5 s of analysis at 10⁴–10⁵
//!   DOFs; below ≈ 10⁴ DOFs its chol(AᵀA) fill is 15–25 % above COLAMD's
//!   (`cargo xtask validate`, table fem_orderings; equal at 1.2·10⁴, lower
//!   above), where either takes well under a second.
//!   No iterative solvers or preconditioners, so very large 3-D systems are
//!   limited by direct-solver fill (memory) and pivoting stays faer's.
//! * The LU's fill is reported as the chol(AᵀA) bound (faer does not expose
//!   the supernodal LU's own nnz).
//! * Face-set assembly runs on one thread (surfaces are small next to the
//!   volume).
//! * Multipoint constraint weights are real; inhomogeneities may be complex.
//! * MUMPS (`MumpsLu`): only Debian's 5.5 MPI build is wired (the build
//!   script links `zmumps`, `dmumps`, `mumps_common`, `mpi`; other locations via
//!   `MUMPS_INCLUDE_DIR`/`MUMPS_LIB_DIR`/`MPI_INCLUDE_DIR`/`MPI_LIB_DIR`). With
//!   [`MumpsRanks::All`] every rank still assembles the whole matrix and passes
//!   its share (no distributed assembly), and the right-hand sides and solution
//!   are centralised on rank 0 and broadcast; the analysis is sequential
//!   (ICNTL(28) default, no ParMETIS/PT-Scotch). One MUMPS call at a time per
//!   process (MPI serialised), so rayon workers do not factorise in parallel
//!   through MUMPS; use ranks. The memory check uses MUMPS's per-rank estimate
//!   and does not add up ranks sharing one node.
//! * faer's solvers have no distributed memory (MUMPS has); the conditioning probe costs one extra solve per
//!   factorisation (switch it off with `with_probe(None)` once a model is
//!   known to be well posed).

mod assembly;
mod backend;
mod constraints;
mod element;
mod error;
mod kernels;
mod mtx;
#[cfg(feature = "mumps")]
mod mumps;
mod norms;
mod ordering;
mod quadrature;
mod solver;
mod source;
mod space;
mod sparse;
mod values;
pub mod verification;

pub use assembly::{
    add_face_vector, Assembler, Cell, CellKernel, CellLoad, Face, FaceKernel, FaceLoad,
};
pub use backend::SolverBackend;
pub use constraints::{Constraints, Elimination};
pub use element::{CellType, Shape, MAX_NODES};
pub use error::FemError;
pub use kernels::{BodyLoad, FaceFluxLoad, FaceMass, Laplace, Mass};
pub use mtx::{
    read_matrix_market, read_vector_market, write_matrix_market, write_system_export,
    write_vector_market, ExportData, ExportEntry, ExportFrequency,
};
#[cfg(feature = "mumps")]
pub use mumps::{mumps_error_meaning, MumpsLu, MumpsOptions, MumpsScalar};
pub use norms::{error_norms, interpolate, rate, ErrorNorms};
pub use ordering::{
    check_permutation, metis_ordering, nested_dissection, nested_dissection_csc, FillOrdering,
    ND_LEAF_SIZE,
};
pub use quadrature::{gauss_legendre, QuadratureRule, MAX_DEGREE};
pub use railnoise_core::c64;
pub use solver::{
    LinearSolver, MumpsRanks, Par, SolverStats, SparseCholesky, SparseLblt, SparseLu,
    DEFAULT_PROBE_TOLERANCE,
};
pub use source::{AcousticSource, SourceError, SourceSum};
pub use space::{quadratic_of, CellBlock, FaceBlock, FeSpace};
pub use sparse::{Lift, Scalar, SparseMatrix, SparsityPattern};
pub use values::{map_point, FaceValues, FeValues, Jacobian};

/// The README's code sample, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
