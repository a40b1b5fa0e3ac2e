//! Verification helpers: structured unit-cube meshes (hexahedra, Kuhn
//! tetrahedra, wedges), a smooth manufactured solution and the model problem
//! −Δu − k²u = f with Dirichlet data, solved and measured in L2 and H1.
//! Used by the crate's tests, `cargo xtask validate` and the benches.

use railnoise_core::{c64, ExactSolution};

use crate::assembly::Assembler;
use crate::constraints::Constraints;
use crate::error::FemError;
use crate::kernels::{BodyLoad, Laplace, Mass};
use crate::norms::{error_norms, ErrorNorms};
use crate::solver::{LinearSolver, SolverStats, SparseLu};
use crate::space::FeSpace;
use crate::sparse::Scalar;
use crate::{CellType, Jacobian};

/// Linear cell families of [`unit_cube`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Family {
    /// Six Kuhn tetrahedra per cube.
    Tet,
    /// One hexahedron per cube.
    Hex,
    /// Two wedges per cube (split across the xy diagonal).
    Wedge,
}

/// The unit cube \[0,1\]³ cut into n³ cells of `family` (linear), scalar or
/// vector (`components`), with boundary face sets.
pub fn unit_cube(n: usize, family: Family, components: usize) -> Result<FeSpace, FemError> {
    if n == 0 {
        return Err(FemError::OutOfRange {
            field: "cells per side".into(),
            value: 0.0,
            allowed: ">= 1".into(),
        });
    }
    let id = |i: usize, j: usize, k: usize| i + (n + 1) * (j + (n + 1) * k);
    let mut nodes = Vec::new();
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                nodes.push([
                    i as f64 / n as f64,
                    j as f64 / n as f64,
                    k as f64 / n as f64,
                ]);
            }
        }
    }
    let mut conn = Vec::new();
    let et = match family {
        Family::Hex => CellType::Hex8,
        Family::Tet => CellType::Tet4,
        Family::Wedge => CellType::Wedge6,
    };
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let v = |a: usize, b: usize, c: usize| id(i + a, j + b, k + c);
                match family {
                    Family::Hex => conn.extend([
                        v(0, 0, 0),
                        v(1, 0, 0),
                        v(1, 1, 0),
                        v(0, 1, 0),
                        v(0, 0, 1),
                        v(1, 0, 1),
                        v(1, 1, 1),
                        v(0, 1, 1),
                    ]),
                    Family::Wedge => {
                        conn.extend([
                            v(0, 0, 0),
                            v(1, 0, 0),
                            v(1, 1, 0),
                            v(0, 0, 1),
                            v(1, 0, 1),
                            v(1, 1, 1),
                        ]);
                        conn.extend([
                            v(0, 0, 0),
                            v(1, 1, 0),
                            v(0, 1, 0),
                            v(0, 0, 1),
                            v(1, 1, 1),
                            v(0, 1, 1),
                        ]);
                    }
                    Family::Tet => {
                        for perm in [
                            [0, 1, 2],
                            [0, 2, 1],
                            [1, 0, 2],
                            [1, 2, 0],
                            [2, 0, 1],
                            [2, 1, 0],
                        ] {
                            let mut p = [0usize; 3];
                            let mut t = vec![v(0, 0, 0)];
                            for ax in perm {
                                p[ax] = 1;
                                t.push(v(p[0], p[1], p[2]));
                            }
                            conn.extend(t);
                        }
                    }
                }
            }
        }
    }
    // Orient every cell positively.
    let nn = et.n_nodes();
    for c in conn.chunks_mut(nn) {
        let coords: Vec<[f64; 3]> = c.iter().map(|&k| nodes[k]).collect();
        if family == Family::Tet && Jacobian::at(et, &coords, [0.25, 0.25, 0.0]).det < 0.0 {
            c.swap(1, 2);
        }
    }
    let mut s = FeSpace::new(nodes, components)?;
    s.add_cells("cube", et, conn)?;
    add_sides(&mut s)?;
    Ok(s)
}

/// Add the face sets `xmin` … `zmax` (sides of the unit cube) and `boundary`.
pub fn add_sides(s: &mut FeSpace) -> Result<(), FemError> {
    let tol = 1e-12;
    let sides: [(&str, usize, f64); 6] = [
        ("xmin", 0, 0.0),
        ("xmax", 0, 1.0),
        ("ymin", 1, 0.0),
        ("ymax", 1, 1.0),
        ("zmin", 2, 0.0),
        ("zmax", 2, 1.0),
    ];
    for (name, d, v) in sides {
        s.add_boundary_face_set(name, |x| (x[d] - v).abs() < tol)?;
    }
    s.add_boundary_face_set("boundary", |_| true)?;
    Ok(())
}

/// Move the nodes by a smooth map that keeps the cube's faces planar:
/// x_d += a·sin(πx)·sin(πy)·sin(πz)·(a direction-dependent factor).
pub fn distort(s: &mut FeSpace, a: f64) {
    use std::f64::consts::PI;
    for x in s.nodes_mut() {
        let b = (PI * x[0]).sin() * (PI * x[1]).sin() * (PI * x[2]).sin();
        let y = *x;
        x[0] += a * b * (1.0 + 0.5 * y[1]);
        x[1] += a * b * (0.7 - 0.3 * y[2]);
        x[2] += a * b * (0.4 + 0.6 * y[0]);
    }
}

/// u(x) = s · e^{a x} sin(b y + c) cos(d z), with −Δu = (b² + d² − a²) u.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExpSinCos {
    /// Growth rate in x.
    pub a: f64,
    /// Wavenumber in y.
    pub b: f64,
    /// Phase in y.
    pub c: f64,
    /// Wavenumber in z.
    pub d: f64,
    /// Complex amplitude.
    pub scale: c64,
}

impl ExpSinCos {
    /// The factor λ in −Δu = λ u.
    pub fn laplacian_factor(&self) -> f64 {
        self.b * self.b + self.d * self.d - self.a * self.a
    }
}

impl ExactSolution for ExpSinCos {
    fn value(&self, x: [f64; 3]) -> c64 {
        self.scale
            * ((self.a * x[0]).exp() * (self.b * x[1] + self.c).sin() * (self.d * x[2]).cos())
    }
    fn gradient(&self, x: [f64; 3]) -> [c64; 3] {
        let e = (self.a * x[0]).exp();
        let (s, co) = (
            (self.b * x[1] + self.c).sin(),
            (self.b * x[1] + self.c).cos(),
        );
        let (cz, sz) = ((self.d * x[2]).cos(), (self.d * x[2]).sin());
        [
            self.scale * (self.a * e * s * cz),
            self.scale * (self.b * e * co * cz),
            self.scale * (-self.d * e * s * sz),
        ]
    }
}

/// Result of one model-problem solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSolve {
    /// Number of DOFs (including the constrained boundary ones).
    pub n_dofs: usize,
    /// Mesh size: the longest vertex-to-vertex edge.
    pub h: f64,
    /// Errors against the exact solution.
    pub errors: ErrorNorms,
    /// Solver sizes and timings.
    pub stats: SolverStats,
}

/// Solve −Δu − k² u = f on `space` (scalar) with f = (λ − k²) u_exact and
/// u = u_exact on every boundary node, by faer's LU, and measure the error.
/// `k2` must be representable in `T` (real for `f64`).
pub fn solve_model_problem<T: Scalar>(
    space: &FeSpace,
    exact: &ExpSinCos,
    k2: c64,
) -> Result<ModelSolve, FemError> {
    let k2t = T::from_c64(k2).ok_or_else(|| FemError::OutOfRange {
        field: "k² (a real scalar system needs a real k²)".into(),
        value: k2.im,
        allowed: "0 imaginary part".into(),
    })?;
    let lam = exact.laplacian_factor();
    let conv = |z: c64| {
        T::from_c64(z).ok_or_else(|| FemError::OutOfRange {
            field: "manufactured solution amplitude (a real system needs a real one)".into(),
            value: z.im,
            allowed: "0 imaginary part".into(),
        })
    };
    conv(exact.scale)?;
    let asm = Assembler::new(space)?;
    let k = asm.matrix(
        space,
        &Laplace {
            coefficient: T::from_f64(1.0),
        },
    )?;
    let m = asm.matrix(
        space,
        &Mass {
            coefficient: T::from_f64(1.0),
        },
    )?;
    let mut a = asm.zero_matrix::<T>();
    a.set_linear_combination(&[(T::from_f64(1.0), &k), (-k2t, &m)])?;
    let f = asm.vector(
        space,
        &BodyLoad {
            f: |x: [f64; 3]| {
                T::from_c64(exact.value(x) * (c64::new(lam, 0.0) - k2)).unwrap_or_default()
            },
            extra_degree: 3,
        },
    )?;
    let mut b = f;
    let mut c = Constraints::new();
    for (_, nodes) in space.boundary_faces() {
        for n in nodes {
            c.add_dirichlet(space.dof(n, 0), conv(exact.value(space.nodes()[n]))?)?;
        }
    }
    c.apply(&mut a, &mut [&mut b])?;
    let mut lu = SparseLu::<T>::new();
    lu.analyse(asm.pattern())?;
    lu.factorise(&a)?;
    lu.solve_in_place(&mut b)?;
    c.distribute(&mut b)?;
    let errors = error_norms(space, &b, 0, exact, 4)?;
    Ok(ModelSolve {
        n_dofs: space.n_dofs(),
        h: space.max_edge_length(),
        errors,
        stats: lu.stats(),
    })
}

/// The unit-cube space of `element` (any 3-D type) with `n` cells per side
/// (before the Kuhn/wedge split), optionally distorted by [`distort`] with
/// amplitude `distortion` after the quadratic nodes are placed.
pub fn cube_space(element: CellType, n: usize, distortion: f64) -> Result<FeSpace, FemError> {
    let family = match element.shape() {
        crate::Shape::Tetrahedron => Family::Tet,
        crate::Shape::Hexahedron => Family::Hex,
        crate::Shape::Wedge => Family::Wedge,
        _ => {
            return Err(FemError::UnsupportedElement {
                element_type: element.name().into(),
                reason: "the unit-cube generator makes 3-D cells".into(),
            })
        }
    };
    let s = unit_cube(n, family, 1)?;
    let mut s = if element.order() == 2 {
        s.to_quadratic(matches!(element, CellType::Hex27))?
    } else {
        s
    };
    if distortion != 0.0 {
        distort(&mut s, distortion);
    }
    Ok(s)
}

/// The complex Helmholtz system A(k) = K − k²M + ik B of the unit cube with P2
/// tetrahedra and an impedance (ρc) condition on the whole boundary (B: boundary
/// mass): complex-symmetric, non-Hermitian, non-singular for real k > 0. Used to
/// check solver backends against each other.
#[derive(Debug, Clone)]
pub struct ImpedanceCube {
    /// Stiffness ∫∇u·∇v.
    pub k: crate::SparseMatrix<f64>,
    /// Mass ∫uv.
    pub m: crate::SparseMatrix<f64>,
    /// Boundary mass ∫_Γ uv.
    pub b: crate::SparseMatrix<f64>,
}

impl ImpedanceCube {
    /// `n` cube cells per side (6n³ P2 tetrahedra, (2n + 1)³ DOFs).
    pub fn new(n: usize) -> Result<ImpedanceCube, FemError> {
        let space = unit_cube(n, Family::Tet, 1)?.to_quadratic(false)?;
        let asm = Assembler::new(&space)?;
        let k = asm.matrix(&space, &Laplace { coefficient: 1.0 })?;
        let m = asm.matrix(&space, &Mass { coefficient: 1.0 })?;
        let mut b = asm.zero_matrix::<f64>();
        asm.add_face_matrix(
            &space,
            "boundary",
            &crate::FaceMass { coefficient: 1.0 },
            &mut b,
        )?;
        Ok(ImpedanceCube { k, m, b })
    }

    /// Unknowns.
    pub fn n(&self) -> usize {
        self.k.n()
    }

    /// The shared pattern.
    pub fn pattern(&self) -> &std::sync::Arc<crate::SparsityPattern> {
        self.k.pattern()
    }

    /// A(k); with `skew`, plus 0.3i on every strictly upper entry, which makes
    /// it unsymmetric (for the LU paths).
    pub fn system(
        &self,
        wavenumber: f64,
        skew: bool,
    ) -> Result<crate::SparseMatrix<c64>, FemError> {
        let mut a = crate::SparseMatrix::<c64>::zeros(self.k.pattern().clone());
        a.set_linear_combination(&[
            (c64::new(1.0, 0.0), &self.k),
            (c64::new(-wavenumber * wavenumber, 0.0), &self.m),
            (c64::new(0.0, wavenumber), &self.b),
        ])?;
        if skew {
            let p = self.k.pattern().clone();
            let cp = p.col_ptr();
            let v = a.values_mut();
            for j in 0..p.n() {
                for (q, &i) in p.column(j).iter().enumerate() {
                    if i < j {
                        v[cp[j] + q] += c64::new(0.0, 0.3);
                    }
                }
            }
        }
        Ok(a)
    }

    /// A deterministic set of `n_rhs` right-hand sides (column-major).
    pub fn rhs(&self, n_rhs: usize) -> Vec<c64> {
        (0..self.n() * n_rhs)
            .map(|i| c64::new(((i * 37) % 101) as f64 / 101.0 - 0.5, ((i * 11) % 7) as f64))
            .collect()
    }
}

/// Run the calling test binary's test `name` (an `#[ignore]`d worker) under `mpirun -np
/// <ranks>` (Open MPI, as root, oversubscribed) and return its output: `Ok(None)` (with
/// a note on stderr) when `mpirun` is not installed, `Err(output)` when the run fails or
/// the worker did not run. Test support for the MPI cases of the `mumps` feature.
pub fn mpirun_self(name: &str, ranks: usize) -> Result<Option<String>, String> {
    use std::process::Command;
    if Command::new("mpirun").arg("--version").output().is_err() {
        eprintln!("note: mpirun not found; the {ranks}-rank case {name} is skipped");
        return Ok(None);
    }
    let exe = std::env::current_exe().map_err(|e| format!("the test binary's path: {e}"))?;
    let mut cmd = Command::new("mpirun");
    // this process may be an MPI singleton already: its Open MPI/PMIx variables would
    // make mpirun's children join it instead of starting fresh
    for (k, _) in std::env::vars_os() {
        let k = k.to_string_lossy().into_owned();
        if k.starts_with("OMPI_") || k.starts_with("PMIX_") || k.starts_with("OPAL_") {
            cmd.env_remove(k);
        }
    }
    let out = cmd
        .args(["--allow-run-as-root", "--oversubscribe", "-np"])
        .arg(ranks.to_string())
        .arg(&exe)
        .args([
            name,
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        // containers often forbid the cross-memory attach of Open MPI's shared-memory transport
        .env("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
        .output()
        .map_err(|e| format!("mpirun does not start: {e}"))?;
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    if !out.status.success() || !text.contains("1 passed") {
        return Err(format!(
            "mpirun -np {ranks} {name} failed or ran no test:\n{text}"
        ));
    }
    Ok(Some(text))
}
