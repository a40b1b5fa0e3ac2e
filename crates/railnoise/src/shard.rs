//! Band shards: which part of a run one process computes (`railnoise run --shard I/N`, a
//! Slurm array task, an MPI rank).
//!
//! A shard is `I/N`, **0-based**: `0 ≤ I < N`, the same numbering as `SLURM_ARRAY_TASK_ID`
//! of `--array=0-(N-1)` and as MPI ranks. Every shard computes its share of the bands into
//! the one artifact store (`OUT/store`) and writes no final tables; a run without a shard on
//! the same store then assembles the results and computes only what is missing.
//!
//! # Cost balancing
//!
//! The bands are not dealt out by count: the FE chain's band cost grows steeply with
//! frequency (the refinement level that resolves a band has 8× the DOFs of the level below,
//! DOFs ∝ f³). Each band's expected cost is `N_dofs²` ([`band_cost`]), with `N_dofs` the FE
//! chain's own estimate for the band's level (`fe_chain::plan_levels`). The exponent 2 is the
//! nested-dissection bound of the sparse factorisation of a 3-D mesh (flops ∝ N²), which the
//! project measured for LBLᵀ (N^2.0) and close to it for LU (N^2.3, `docs/performance.md`);
//! the three solves (∝ N^1.5) and the structure (flat per band) are smaller. The bands go to
//! the shards by greedy longest-processing-time ([`assign`]): the most expensive band first,
//! each to the least-loaded shard, ties to the lower band index and the lower shard, so every
//! shard computes the same assignment from the same plan, with no communication. LPT is
//! within 4/3 of the best makespan. The assignment is over **all** bands, cached or not: a
//! killed shard that reruns gets the same bands back.
//!
//! The analytic path's stages are whole-spectrum and take milliseconds: shard 0 computes
//! them all, the other shards have nothing to do (trivially balanced, and correct).
//!
//! # Inside Slurm
//!
//! `--shard auto` reads the array task from the environment: index
//! `(SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP` of
//! `SLURM_ARRAY_TASK_COUNT`. Only `--shard auto` does: a plain `railnoise run` inside some
//! other Slurm job (which may well be an array job) never shards by surprise.

use std::fmt;
use std::str::FromStr;

use thiserror::Error;

/// The largest number of shards accepted.
pub const MAX_SHARDS: usize = 100_000;

/// The exponent of the band cost model ([`band_cost`]).
pub const COST_EXPONENT: f64 = 2.0;

/// Errors of a shard specification.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum ShardError {
    /// `--shard` is not `I/N` with `0 ≤ I < N ≤ MAX_SHARDS`, nor `auto`.
    #[error(
        "--shard = `{value}` is not allowed: give I/N with 0 ≤ I < N and 1 ≤ N ≤ {MAX_SHARDS} \
         (0-based, like SLURM_ARRAY_TASK_ID and MPI ranks: 0/3, 1/3, 2/3), or `auto` inside a \
         Slurm array job"
    )]
    Invalid {
        /// The value given.
        value: String,
    },
    /// `--shard auto` outside a Slurm array job.
    #[error(
        "--shard auto: {variable} is not set, so this is not a Slurm array task; give --shard I/N \
         (0 ≤ I < N) or run inside `sbatch --array=0-(N-1)`"
    )]
    NotInSlurmArray {
        /// The variable missing.
        variable: &'static str,
    },
    /// A Slurm array variable does not give a shard.
    #[error("--shard auto: {variable} = `{value}` is not usable: {allowed}")]
    SlurmVariable {
        /// The variable.
        variable: &'static str,
        /// Its value.
        value: String,
        /// What is needed.
        allowed: String,
    },
}

/// One shard: index `index` (0-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Shard `index` of `count` (0-based); `None` unless `index < count ≤ MAX_SHARDS`.
    pub fn new(index: usize, count: usize) -> Option<Shard> {
        (index < count && count <= MAX_SHARDS).then_some(Shard { index, count })
    }

    /// The index, 0-based.
    pub fn index(self) -> usize {
        self.index
    }

    /// The number of shards.
    pub fn count(self) -> usize {
        self.count
    }

    /// The shard of this Slurm array task, from the variables `var` returns
    /// (`std::env::var` in the CLI).
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Shard, ShardError> {
        let read = |name: &'static str, required: bool| -> Result<Option<usize>, ShardError> {
            match var(name) {
                None if required => Err(ShardError::NotInSlurmArray { variable: name }),
                None => Ok(None),
                Some(v) => {
                    v.trim()
                        .parse::<usize>()
                        .map(Some)
                        .map_err(|_| ShardError::SlurmVariable {
                            variable: name,
                            value: v.clone(),
                            allowed: "a non-negative integer".into(),
                        })
                }
            }
        };
        let id = read("SLURM_ARRAY_TASK_ID", true)?.unwrap_or_default();
        let count = read("SLURM_ARRAY_TASK_COUNT", true)?.unwrap_or_default();
        let min = read("SLURM_ARRAY_TASK_MIN", false)?.unwrap_or(0);
        let step = read("SLURM_ARRAY_TASK_STEP", false)?.unwrap_or(1).max(1);
        if id < min || (id - min) % step != 0 {
            return Err(ShardError::SlurmVariable {
                variable: "SLURM_ARRAY_TASK_ID",
                value: id.to_string(),
                allowed: format!(
                    "a task of the array from SLURM_ARRAY_TASK_MIN = {min} in steps of {step}"
                ),
            });
        }
        let index = (id - min) / step;
        Shard::new(index, count).ok_or_else(|| ShardError::SlurmVariable {
            variable: "SLURM_ARRAY_TASK_ID",
            value: id.to_string(),
            allowed: format!(
                "task index (ID − MIN)/STEP = {index} must be below SLURM_ARRAY_TASK_COUNT = \
                 {count} (≤ {MAX_SHARDS}): use a contiguous array such as --array=0-{}",
                count.saturating_sub(1)
            ),
        })
    }

    /// Whether this shard computes item `i` of an [`assign`]ment.
    pub fn owns(self, owners: &[usize], i: usize) -> bool {
        owners.get(i) == Some(&self.index)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    /// `I/N`, 0-based. (`auto` is the CLI's, see [`ShardSpec`].)
    fn from_str(text: &str) -> Result<Shard, ShardError> {
        let invalid = || ShardError::Invalid {
            value: text.to_string(),
        };
        let (i, n) = text.trim().split_once('/').ok_or_else(invalid)?;
        let i: usize = i.trim().parse().map_err(|_| invalid())?;
        let n: usize = n.trim().parse().map_err(|_| invalid())?;
        Shard::new(i, n).ok_or_else(invalid)
    }
}

/// What `--shard` says: a fixed shard, or the Slurm array task's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardSpec {
    /// `I/N`.
    Fixed(Shard),
    /// `auto`: from the Slurm array variables ([`Shard::from_slurm`]).
    Auto,
}

impl FromStr for ShardSpec {
    type Err = ShardError;

    fn from_str(text: &str) -> Result<ShardSpec, ShardError> {
        if text.trim() == "auto" {
            Ok(ShardSpec::Auto)
        } else {
            text.parse().map(ShardSpec::Fixed)
        }
    }
}

impl ShardSpec {
    /// The shard, reading the Slurm variables through `var` for `auto`.
    pub fn resolve(self, var: impl Fn(&str) -> Option<String>) -> Result<Shard, ShardError> {
        match self {
            ShardSpec::Fixed(s) => Ok(s),
            ShardSpec::Auto => Shard::from_slurm(var),
        }
    }
}

/// The expected cost of one band solved with `dofs` unknowns: `dofs^COST_EXPONENT` (see the
/// module documentation).
pub fn band_cost(dofs: usize) -> f64 {
    (dofs as f64).powf(COST_EXPONENT)
}

/// Greedy longest-processing-time assignment of items of cost `costs` to `shards` shards:
/// the owner shard of each item. Deterministic: items by decreasing cost (ties: lower index
/// first), each to the least-loaded shard (ties: lower shard). A non-finite or negative cost
/// counts as zero.
pub fn assign(costs: &[f64], shards: usize) -> Vec<usize> {
    let shards = shards.max(1);
    let cost = |i: usize| {
        costs
            .get(i)
            .copied()
            .filter(|c| c.is_finite() && *c > 0.0)
            .unwrap_or(0.0)
    };
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| cost(b).total_cmp(&cost(a)).then(a.cmp(&b)));
    let mut load = vec![0.0_f64; shards];
    let mut owner = vec![0usize; costs.len()];
    for i in order {
        let mut best = 0;
        for (s, l) in load.iter().enumerate() {
            if *l < load[best] {
                best = s;
            }
        }
        load[best] += cost(i);
        owner[i] = best;
    }
    owner
}

/// The load of each shard under `owners` (for reports and tests).
pub fn loads(costs: &[f64], owners: &[usize], shards: usize) -> Vec<f64> {
    let mut load = vec![0.0; shards.max(1)];
    for (c, &o) in costs.iter().zip(owners) {
        if let Some(l) = load.get_mut(o) {
            *l += c;
        }
    }
    load
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_text_is_zero_based_and_validated() {
        assert_eq!("0/3".parse::<Shard>().unwrap(), Shard::new(0, 3).unwrap());
        assert_eq!(" 2 / 3 ".parse::<Shard>().unwrap().index(), 2);
        assert_eq!("0/1".parse::<Shard>().unwrap().count(), 1);
        for bad in [
            "3/3", "1/0", "0/0", "-1/3", "1", "a/b", "1/3/4", "", "/3", "1/", "0/100001",
        ] {
            assert!(
                matches!(bad.parse::<Shard>(), Err(ShardError::Invalid { ref value }) if value == bad),
                "{bad}"
            );
        }
        assert_eq!("auto".parse::<ShardSpec>().unwrap(), ShardSpec::Auto);
        let e = "3/3".parse::<ShardSpec>().unwrap_err().to_string();
        assert!(
            e.contains("--shard") && e.contains("3/3") && e.contains("0 ≤ I < N"),
            "{e}"
        );
    }

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let v: Vec<(String, String)> = pairs
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        move |k| v.iter().find(|(a, _)| a == k).map(|(_, b)| b.clone())
    }

    #[test]
    fn slurm_array_variables_give_the_shard() {
        let s = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]))
        .unwrap();
        assert_eq!(s, Shard::new(2, 3).unwrap());
        // --array=1-3: MIN is respected
        let s = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]))
        .unwrap();
        assert_eq!(s, Shard::new(2, 3).unwrap());
        // --array=10-14:2 → tasks 10, 12, 14
        let s = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "14"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ]))
        .unwrap();
        assert_eq!(s, Shard::new(2, 3).unwrap());
    }

    #[test]
    fn bad_slurm_variables_are_errors_naming_the_variable() {
        assert_eq!(
            Shard::from_slurm(env(&[])),
            Err(ShardError::NotInSlurmArray {
                variable: "SLURM_ARRAY_TASK_ID"
            })
        );
        assert_eq!(
            Shard::from_slurm(env(&[("SLURM_ARRAY_TASK_ID", "0")])),
            Err(ShardError::NotInSlurmArray {
                variable: "SLURM_ARRAY_TASK_COUNT"
            })
        );
        let e = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "x"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]));
        assert!(matches!(
            e,
            Err(ShardError::SlurmVariable {
                variable: "SLURM_ARRAY_TASK_ID",
                ..
            })
        ));
        // a non-contiguous array (--array=1,5,7) does not map onto 0..COUNT
        let e = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]))
        .unwrap_err();
        assert!(matches!(e, ShardError::SlurmVariable { .. }));
        assert!(e.to_string().contains("--array=0-2"), "{e}");
        assert!(matches!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
            ])),
            Err(ShardError::SlurmVariable { .. })
        ));
    }

    #[test]
    fn lpt_balances_by_cost_not_by_count() {
        // The FE chain's shape: many cheap low bands at level 0, a few at level 1 (8× DOFs,
        // 64× cost) and one at level 2 (4096×).
        let dofs = [
            17_000, 17_000, 17_000, 17_000, 17_000, 17_000, 136_000, 136_000, 136_000, 1_088_000,
        ];
        let costs: Vec<f64> = dofs.iter().map(|&n| band_cost(n)).collect();
        let owners = assign(&costs, 3);
        let load = loads(&costs, &owners, 3);
        // the level-2 band is alone on its shard; the others share the rest
        let top = owners[9];
        assert!(owners.iter().enumerate().all(|(i, &o)| i == 9 || o != top));
        let total: f64 = costs.iter().sum();
        assert!((load.iter().sum::<f64>() - total).abs() <= 1e-9 * total);
        // the level-1 bands go to the two other shards (2 and 1), then the six level-0 bands
        // fill the lighter one
        let mut rest: Vec<f64> = load
            .iter()
            .enumerate()
            .filter(|&(s, _)| s != top)
            .map(|(_, l)| l / costs[0])
            .collect();
        rest.sort_by(f64::total_cmp);
        assert_eq!(rest, vec![64.0 + 6.0, 128.0], "{load:?}");
        // by count, the three shards would hold 4, 3, 3 bands, one with two level-1 bands
        // and the level-2 band: worse makespan than LPT's
        let by_count: Vec<usize> = (0..dofs.len()).map(|i| i % 3).collect();
        let lc = loads(&costs, &by_count, 3);
        let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        assert!(max(&load) < max(&lc));
        // deterministic
        assert_eq!(assign(&costs, 3), owners);
    }

    #[test]
    fn lpt_of_equal_costs_deals_round_robin_and_more_shards_than_items_leaves_some_idle() {
        assert_eq!(assign(&[1.0; 7], 3), vec![0, 1, 2, 0, 1, 2, 0]);
        assert_eq!(assign(&[5.0, 1.0], 4), vec![0, 1]);
        assert_eq!(assign(&[], 3), Vec::<usize>::new());
        assert_eq!(assign(&[1.0, f64::NAN, -1.0], 2), vec![0, 1, 1]);
        let s = Shard::new(1, 2).unwrap();
        assert!(s.owns(&[0, 1], 1) && !s.owns(&[0, 1], 0) && !s.owns(&[0, 1], 2));
    }
}
