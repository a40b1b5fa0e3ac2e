//! A structural model: an FE space with materials, discrete springs and
//! dashpots, point masses, fixed DOFs and rigid ties; assembled into the
//! reduced matrices of [`StructuralMatrices`].
//!
//! Constraints are eliminated, not penalised: a fixed DOF (clamped boundary,
//! symmetry plane `u·n = 0` on an axis-aligned plane) is dropped, and a tied
//! DOF (rigid link `u_s = u_m`) shares its master's unknown. Both are fem's
//! [`Constraints`] lines; the reduced matrices are fem's elimination
//! `Tᵀ A T` with the 0/1 map `T` from reduced to full DOFs, so
//! eigenvalue, Newmark and harmonic solvers all see a regular system with no
//! spurious constrained modes.

use std::collections::BTreeMap;

use railnoise_fem::{Assembler, Constraints, FeSpace, SparseMatrix};

use crate::elasticity::{ElasticKernel, ElasticMaterial, ElasticMatrix};
use crate::error::{check_non_negative, check_positive};
use crate::harmonic::StructuralMatrices;
use crate::linalg::{from_triplets, linear_combination};
use crate::StructureError;

/// A linear spring and a viscous dashpot in parallel between two DOFs, or from one DOF to ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// First DOF.
    pub a: usize,
    /// Second DOF, or `None` for ground.
    pub b: Option<usize>,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Viscous damping, N·s/m.
    pub damping: f64,
}

/// How full DOFs map to the reduced unknowns: fem's constraint
/// elimination `u = T ū` ([`railnoise_fem::Elimination`]).
pub type Reduction = railnoise_fem::Elimination;

/// Rayleigh damping C = α M + β K.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Rayleigh {
    /// Mass-proportional coefficient α, 1/s.
    pub alpha: f64,
    /// Stiffness-proportional coefficient β, s.
    pub beta: f64,
}

/// The model builder.
pub struct StructuralModel {
    /// The FE space (3 displacement components per node).
    pub space: FeSpace,
    /// Material per region name.
    pub materials: Vec<(String, ElasticMaterial)>,
    /// Rayleigh damping of the solid elements.
    pub rayleigh: Rayleigh,
    springs: Vec<Spring>,
    point_masses: Vec<(usize, f64)>,
    fixed: Vec<bool>,
    ties: BTreeMap<usize, usize>,
}

/// The reduced matrices with their DOF map.
pub struct AssembledModel {
    /// K, K_η, C, M on the reduced unknowns.
    pub matrices: StructuralMatrices,
    /// Full ↔ reduced DOFs.
    pub reduction: Reduction,
}

impl StructuralModel {
    /// A model on `space`, which must carry 3 components per node.
    pub fn new(
        space: FeSpace,
        materials: Vec<(String, ElasticMaterial)>,
    ) -> Result<Self, StructureError> {
        if space.components() != 3 {
            return Err(StructureError::DimensionMismatch {
                what: "displacement components per node".into(),
                expected: 3,
                got: space.components(),
            });
        }
        for (r, m) in &materials {
            m.validate(r)?;
        }
        let n = space.n_dofs();
        Ok(Self {
            space,
            materials,
            rayleigh: Rayleigh::default(),
            springs: Vec::new(),
            point_masses: Vec::new(),
            fixed: vec![false; n],
            ties: BTreeMap::new(),
        })
    }

    fn check_dof(&self, d: usize) -> Result<(), StructureError> {
        if d >= self.space.n_dofs() {
            return Err(StructureError::BadIndex {
                what: "DOF".into(),
                index: d,
                count: self.space.n_dofs(),
            });
        }
        Ok(())
    }

    fn check_node(&self, n: usize) -> Result<(), StructureError> {
        if n >= self.space.n_nodes() {
            return Err(StructureError::BadIndex {
                what: "node".into(),
                index: n,
                count: self.space.n_nodes(),
            });
        }
        Ok(())
    }

    /// DOF of `component` (0 = x, 1 = y, 2 = z) at `node`.
    pub fn dof(&self, node: usize, component: usize) -> usize {
        self.space.dof(node, component)
    }

    /// Add a spring–dashpot.
    pub fn add_spring(&mut self, s: Spring) -> Result<(), StructureError> {
        self.check_dof(s.a)?;
        if let Some(b) = s.b {
            self.check_dof(b)?;
        }
        check_non_negative("spring.stiffness", s.stiffness)?;
        check_non_negative("spring.damping", s.damping)?;
        self.springs.push(s);
        Ok(())
    }

    /// Spread a spring of total `stiffness` and `damping` in `component` over
    /// several parallel springs, one per `(node, weight)` pair (weights are
    /// normalised to sum 1), each to `targets[k]` (same node count) or to ground.
    pub fn add_distributed_spring(
        &mut self,
        nodes: &[(usize, f64)],
        targets: Option<&[usize]>,
        component: usize,
        stiffness: f64,
        damping: f64,
    ) -> Result<(), StructureError> {
        check_positive("distributed spring node count", nodes.len() as f64)?;
        let total: f64 = nodes.iter().map(|(_, w)| *w).sum();
        check_positive("distributed spring weight sum", total)?;
        if let Some(t) = targets {
            crate::error::check_len("spring targets", nodes.len(), t.len())?;
        }
        for (k, &(n, w)) in nodes.iter().enumerate() {
            self.check_node(n)?;
            let b = match targets {
                Some(t) => {
                    self.check_node(t[k])?;
                    Some(self.dof(t[k], component))
                }
                None => None,
            };
            self.add_spring(Spring {
                a: self.dof(n, component),
                b,
                stiffness: stiffness * w / total,
                damping: damping * w / total,
            })?;
        }
        Ok(())
    }

    /// Add a point mass (all three translations) at `node`, kg.
    pub fn add_point_mass(&mut self, node: usize, mass: f64) -> Result<(), StructureError> {
        self.check_node(node)?;
        check_positive("point mass", mass)?;
        self.point_masses.push((node, mass));
        Ok(())
    }

    /// Fix DOF `d` (u_d = 0).
    pub fn fix_dof(&mut self, d: usize) -> Result<(), StructureError> {
        self.check_dof(d)?;
        self.fixed[d] = true;
        Ok(())
    }

    /// Fix the listed components of every node in `nodes`.
    pub fn fix_nodes(
        &mut self,
        nodes: &[usize],
        components: &[usize],
    ) -> Result<(), StructureError> {
        for &n in nodes {
            self.check_node(n)?;
            for &c in components {
                let d = self.dof(n, c);
                self.fixed[d] = true;
            }
        }
        Ok(())
    }

    /// Rigid link in translation: every node of `slaves` moves with `master`
    /// in the listed components.
    pub fn tie_nodes(
        &mut self,
        master: usize,
        slaves: &[usize],
        components: &[usize],
    ) -> Result<(), StructureError> {
        self.check_node(master)?;
        for &s in slaves {
            self.check_node(s)?;
            if s == master {
                continue;
            }
            for &c in components {
                self.ties.insert(self.dof(s, c), self.dof(master, c));
            }
        }
        Ok(())
    }

    /// The fixed DOFs (u = 0) and ties (u_s = u_m) as fem constraint lines,
    /// closed (a chain of ties resolves to its last master; a slave that is
    /// also fixed stays fixed).
    pub fn constraints(&self) -> Result<Constraints<f64>, StructureError> {
        let mut c = Constraints::new();
        for (d, _) in self.fixed.iter().enumerate().filter(|(_, f)| **f) {
            c.add_dirichlet(d, 0.0)?;
        }
        for (&s, &m) in &self.ties {
            if !self.fixed[s] {
                c.add_line(s, &[(m, 1.0)], 0.0)?;
            }
        }
        c.close(self.space.n_dofs())?;
        Ok(c)
    }

    /// The DOF map after fixing and tying: fem's elimination of
    /// [`Self::constraints`].
    pub fn reduction(&self) -> Result<Reduction, StructureError> {
        Ok(self.constraints()?.elimination(self.space.n_dofs())?)
    }

    /// Assemble K, K_η, M (in parallel, fem's assembler), add springs,
    /// dashpots, point masses and Rayleigh damping, and reduce.
    pub fn assemble(&self) -> Result<AssembledModel, StructureError> {
        let asm = Assembler::new(&self.space)?;
        let kernel = |m| ElasticKernel {
            materials: &self.materials,
            matrix: m,
        };
        let k = asm.matrix(&self.space, &kernel(ElasticMatrix::Stiffness))?;
        let kh = asm.matrix(&self.space, &kernel(ElasticMatrix::LossStiffness))?;
        let m = asm.matrix(&self.space, &kernel(ElasticMatrix::Mass))?;
        let red = self.reduction()?;
        let n = self.space.n_dofs();
        // Tᵀ (A + extra) T, the discrete springs and masses on a pattern of their own
        let reduce = |a: &SparseMatrix<f64>,
                      extra: &[(usize, usize, f64)]|
         -> Result<SparseMatrix<f64>, StructureError> {
            if extra.is_empty() {
                return Ok(red.eliminate(a)?);
            }
            let e = from_triplets(n, extra)?;
            Ok(red.eliminate(&linear_combination(&[(1.0, a), (1.0, &e)])?)?)
        };
        let mut ks = Vec::new();
        let mut cs = Vec::new();
        for s in &self.springs {
            let push = |v: f64, out: &mut Vec<(usize, usize, f64)>| {
                out.push((s.a, s.a, v));
                if let Some(b) = s.b {
                    out.extend([(b, b, v), (s.a, b, -v), (b, s.a, -v)]);
                }
            };
            push(s.stiffness, &mut ks);
            push(s.damping, &mut cs);
        }
        let ms: Vec<(usize, usize, f64)> = self
            .point_masses
            .iter()
            .flat_map(|&(n, mass)| (0..3).map(move |c| (3 * n + c, 3 * n + c, mass)))
            .collect();
        let stiffness = reduce(&k, &ks)?;
        let hysteretic = reduce(&kh, &[])?;
        let mass = reduce(&m, &ms)?;
        let dashpots = red.eliminate(&from_triplets(n, &cs)?)?;
        let damping = linear_combination(&[
            (1.0, &dashpots),
            (self.rayleigh.alpha, &mass),
            (self.rayleigh.beta, &stiffness),
        ])?;
        Ok(AssembledModel {
            matrices: StructuralMatrices {
                stiffness,
                hysteretic,
                damping,
                mass,
            },
            reduction: red,
        })
    }
}
