//! A structural model: an FE space with materials, discrete springs and
//! dashpots, point masses, fixed DOFs and rigid ties; assembled into the
//! reduced matrices of [`StructuralMatrices`].
//!
//! Constraints are eliminated, not penalised: a fixed DOF (clamped boundary,
//! symmetry plane `u·n = 0` on an axis-aligned plane) is dropped, and a tied
//! DOF (rigid link `u_s = u_m`) shares its master's unknown. The reduced
//! matrices are `Tᵀ A T` with the 0/1 map `T` from reduced to full DOFs, so
//! eigenvalue, Newmark and harmonic solvers all see a regular system with no
//! spurious constrained modes.

use std::collections::BTreeMap;

use railnoise_core::c64;
use railnoise_fem::{Assembler, FeSpace};

use crate::elasticity::{ElasticKernel, ElasticMaterial, ElasticMatrix};
use crate::error::{check_non_negative, check_positive};
use crate::harmonic::StructuralMatrices;
use crate::linalg::{from_triplets, linear_combination, SparseMatrix};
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

/// How full DOFs map to the reduced unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduction {
    map: Vec<Option<usize>>,
    n_reduced: usize,
}

impl Reduction {
    /// The identity map on `n` DOFs (nothing fixed or tied).
    pub fn identity(n: usize) -> Self {
        Self {
            map: (0..n).map(Some).collect(),
            n_reduced: n,
        }
    }
    /// Reduced index of full DOF `d` (`None` if fixed).
    pub fn reduced(&self, d: usize) -> Option<usize> {
        self.map.get(d).copied().flatten()
    }
    /// Number of reduced unknowns.
    pub fn n_reduced(&self) -> usize {
        self.n_reduced
    }
    /// Number of full DOFs.
    pub fn n_full(&self) -> usize {
        self.map.len()
    }
    /// Full vector from a reduced one (fixed DOFs zero, tied DOFs copied).
    pub fn expand(&self, u: &[c64]) -> Vec<c64> {
        self.map
            .iter()
            .map(|r| r.map_or(c64::new(0.0, 0.0), |r| u[r]))
            .collect()
    }
    /// Reduced load `Tᵀ f` from a full one.
    pub fn restrict(&self, f: &[c64]) -> Vec<c64> {
        let mut out = vec![c64::new(0.0, 0.0); self.n_reduced];
        for (d, r) in self.map.iter().enumerate() {
            if let Some(r) = r {
                out[*r] += f[d];
            }
        }
        out
    }
}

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

    /// The DOF map after fixing and tying.
    pub fn reduction(&self) -> Reduction {
        let n = self.space.n_dofs();
        let mut map = vec![None; n];
        let mut next = 0;
        for d in 0..n {
            if self.fixed[d] || self.ties.contains_key(&d) {
                continue;
            }
            map[d] = Some(next);
            next += 1;
        }
        for (&s, &m) in &self.ties {
            if !self.fixed[s] {
                map[s] = map[m];
            }
        }
        Reduction {
            map,
            n_reduced: next,
        }
    }

    /// Assemble K, K_η, M (in parallel, fem's assembler), add springs,
    /// dashpots, point masses and Rayleigh damping, and reduce.
    pub fn assemble(&self) -> Result<AssembledModel, StructureError> {
        let asm = Assembler::new(&self.space).map_err(fem)?;
        let kernel = |m| ElasticKernel {
            materials: &self.materials,
            matrix: m,
        };
        let k = asm
            .matrix(&self.space, &kernel(ElasticMatrix::Stiffness))
            .map_err(fem)?;
        let kh = asm
            .matrix(&self.space, &kernel(ElasticMatrix::LossStiffness))
            .map_err(fem)?;
        let m = asm
            .matrix(&self.space, &kernel(ElasticMatrix::Mass))
            .map_err(fem)?;
        let red = self.reduction();
        let reduce = |a: &railnoise_fem::SparseMatrix<f64>,
                      extra: &[(usize, usize, f64)]|
         -> Result<SparseMatrix, StructureError> {
            let f = a.as_faer();
            let (cp, ri, v) = (f.col_ptr(), f.row_idx(), f.val());
            let mut t = Vec::with_capacity(v.len() + extra.len());
            for j in 0..f.ncols() {
                let Some(rj) = red.reduced(j) else { continue };
                for p in cp[j]..cp[j + 1] {
                    if let Some(ri) = red.reduced(ri[p]) {
                        t.push((ri, rj, v[p]));
                    }
                }
            }
            for &(i, j, x) in extra {
                if let (Some(ri), Some(rj)) = (red.reduced(i), red.reduced(j)) {
                    t.push((ri, rj, x));
                }
            }
            from_triplets(red.n_reduced(), &t)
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
        let dashpots = reduce(&asm.zero_matrix::<f64>(), &cs)?;
        let damping = linear_combination(&[
            (1.0, dashpots.as_ref()),
            (self.rayleigh.alpha, mass.as_ref()),
            (self.rayleigh.beta, stiffness.as_ref()),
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

pub(crate) fn fem(e: railnoise_fem::FemError) -> StructureError {
    use railnoise_fem::FemError as F;
    match e {
        F::InvertedElement { element, det, .. } => StructureError::InvertedElement {
            element,
            det_j: det,
        },
        F::UnknownName {
            kind,
            name,
            available,
        } => StructureError::MissingName {
            what: kind,
            name,
            available,
        },
        other => StructureError::Fem(other),
    }
}
