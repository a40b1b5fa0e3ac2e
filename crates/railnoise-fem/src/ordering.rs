//! Fill-reducing orderings for the sparse direct solvers: faer's own
//! (COLAMD for the LU, AMD for Cholesky/LBLᵀ), a pure-Rust nested
//! dissection on the graph of A + Aᵀ, and METIS's `METIS_NodeND` behind the
//! off-by-default `metis` feature.
//!
//! Nested dissection ([`nested_dissection`]): recursive bisection of each
//! connected piece by a vertex separator taken from the rooted level
//! structure of a pseudo-peripheral vertex (the level with the smallest
//! |S| / (|A|·|B|), then thinned: separator vertices with no neighbour on
//! one side move to the other side); the two parts are ordered first, the
//! separator last; pieces of at most [`ND_LEAF_SIZE`] vertices (or with no
//! interior level) are ordered by faer's AMD. The result is postordered
//! along the elimination tree so the supernodal factorisations find their
//! supernodes. Work O(nnz · log n); never panics, any symmetric or
//! unsymmetric pattern (symmetrised), disconnected graphs included.

use faer::dyn_stack::{MemBuffer, MemStack};

use crate::error::FemError;
use crate::sparse::SparsityPattern;

/// Which fill-reducing ordering a solver's `analyse` computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum FillOrdering {
    /// faer's built-in ordering: COLAMD for [`crate::SparseLu`], AMD for
    /// [`crate::SparseCholesky`] and [`crate::SparseLblt`].
    Faer,
    /// railnoise's pure-Rust nested dissection ([`nested_dissection`]).
    #[default]
    NestedDissection,
    /// METIS's nested dissection (`METIS_NodeND`); needs the `metis` cargo
    /// feature, otherwise `analyse` fails with [`FemError::Backend`].
    Metis,
}

impl FillOrdering {
    /// Short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            FillOrdering::Faer => "faer (COLAMD/AMD)",
            FillOrdering::NestedDissection => "nested dissection",
            FillOrdering::Metis => "METIS",
        }
    }
}

/// Pieces of the recursion at or below this size are ordered by AMD.
pub const ND_LEAF_SIZE: usize = 256;

/// The undirected graph of A + Aᵀ without self loops, as adjacency lists.
struct Graph {
    ptr: Vec<usize>,
    adj: Vec<usize>,
}

impl Graph {
    fn from_pattern(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<Graph, FemError> {
        if col_ptr.len() != n + 1 {
            return Err(FemError::SizeMismatch {
                what: "column pointers of the pattern".into(),
                expected: n + 1,
                got: col_ptr.len(),
            });
        }
        let nnz = col_ptr[n];
        if row_idx.len() < nnz || col_ptr.windows(2).any(|w| w[0] > w[1]) {
            return Err(FemError::Backend(
                "malformed CSC pattern (decreasing column pointers or short row index array)"
                    .into(),
            ));
        }
        let mut deg = vec![0usize; n];
        for j in 0..n {
            for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
                if i >= n {
                    return Err(FemError::IndexOutOfRange {
                        what: "pattern row".into(),
                        index: i,
                        len: n,
                    });
                }
                if i != j {
                    deg[i] += 1;
                    deg[j] += 1;
                }
            }
        }
        let mut ptr = vec![0usize; n + 1];
        for v in 0..n {
            ptr[v + 1] = ptr[v] + deg[v];
        }
        let mut fill = ptr[..n].to_vec();
        let mut adj = vec![0usize; ptr[n]];
        for j in 0..n {
            for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
                if i != j {
                    adj[fill[i]] = j;
                    fill[i] += 1;
                    adj[fill[j]] = i;
                    fill[j] += 1;
                }
            }
        }
        // drop the duplicates of structurally symmetric input
        let mut out_ptr = vec![0usize; n + 1];
        let mut out = Vec::with_capacity(adj.len() / 2 + 1);
        for v in 0..n {
            let s = &mut adj[ptr[v]..ptr[v + 1]];
            s.sort_unstable();
            for (k, &w) in s.iter().enumerate() {
                if k == 0 || s[k - 1] != w {
                    out.push(w);
                }
            }
            out_ptr[v + 1] = out.len();
        }
        Ok(Graph {
            ptr: out_ptr,
            adj: out,
        })
    }
    fn n(&self) -> usize {
        self.ptr.len() - 1
    }
    fn nbrs(&self, v: usize) -> &[usize] {
        &self.adj[self.ptr[v]..self.ptr[v + 1]]
    }
}

/// Scratch shared by the recursion: membership stamps and BFS levels.
struct Work {
    stamp: Vec<u32>,
    cur: u32,
    level: Vec<usize>,
    side: Vec<u8>,
}

impl Work {
    /// Mark `set` as the current piece.
    fn enter(&mut self, set: &[usize]) {
        self.cur = self.cur.wrapping_add(1);
        if self.cur == 0 {
            self.stamp.iter_mut().for_each(|s| *s = u32::MAX);
            self.cur = 1;
        }
        for &v in set {
            self.stamp[v] = self.cur;
        }
    }
    fn inside(&self, v: usize) -> bool {
        self.stamp[v] == self.cur
    }
}

/// BFS from `root` inside the current piece: returns the visit order and
/// the level offsets into it (`offs[l]..offs[l + 1]` is level l).
fn bfs(g: &Graph, w: &mut Work, root: usize, order: &mut Vec<usize>, offs: &mut Vec<usize>) {
    // level[] of unvisited vertices in the piece is usize::MAX
    order.clear();
    offs.clear();
    order.push(root);
    w.level[root] = 0;
    offs.push(0);
    let mut head = 0;
    let mut level = 0;
    loop {
        let end = order.len();
        offs.push(end);
        for k in head..end {
            let v = order[k];
            for &u in g.nbrs(v) {
                if w.inside(u) && w.level[u] == usize::MAX {
                    w.level[u] = level + 1;
                    order.push(u);
                }
            }
        }
        if order.len() == end {
            break;
        }
        head = end;
        level += 1;
    }
}

fn reset_levels(w: &mut Work, vs: &[usize]) {
    for &v in vs {
        w.level[v] = usize::MAX;
    }
}

/// Order a small (or clique-like) piece by faer's AMD on its induced
/// subgraph; natural order if AMD fails.
fn amd_leaf(g: &Graph, w: &mut Work, set: &[usize], out: &mut [usize]) {
    let m = set.len();
    if m <= 2 {
        out.copy_from_slice(set);
        return;
    }
    // local numbering through level[] (reset afterwards)
    for (k, &v) in set.iter().enumerate() {
        w.level[v] = k;
    }
    let mut cp = Vec::with_capacity(m + 1);
    let mut ri = Vec::new();
    cp.push(0usize);
    for &v in set {
        let start = ri.len();
        for &u in g.nbrs(v) {
            if w.inside(u) {
                ri.push(w.level[u]);
            }
        }
        ri[start..].sort_unstable();
        cp.push(ri.len());
    }
    reset_levels(w, set);
    let mut perm = vec![0usize; m];
    let mut inv = vec![0usize; m];
    let ok = (|| {
        let a = faer::sparse::SymbolicSparseColMatRef::new_checked(m, m, &cp, None, &ri);
        let req = faer::sparse::linalg::amd::order_scratch::<usize>(m, ri.len());
        let mut mem = MemBuffer::try_new(req).ok()?;
        faer::sparse::linalg::amd::order(
            &mut perm,
            &mut inv,
            a,
            Default::default(),
            MemStack::new(&mut mem),
        )
        .ok()
    })()
    .is_some();
    if ok {
        for (k, &p) in perm.iter().enumerate() {
            out[k] = set[p];
        }
    } else {
        out.copy_from_slice(set);
    }
}

/// One piece of the recursion: its vertices and where its block of the
/// ordering starts.
struct Task {
    set: Vec<usize>,
    at: usize,
}

fn dissect(g: &Graph, leaf: usize) -> Vec<usize> {
    let n = g.n();
    let mut result = vec![usize::MAX; n];
    let mut w = Work {
        stamp: vec![0; n],
        cur: 0,
        level: vec![usize::MAX; n],
        side: vec![0; n],
    };
    let mut stack = vec![Task {
        set: (0..n).collect(),
        at: 0,
    }];
    let mut order = Vec::new();
    let mut offs = Vec::new();
    while let Some(Task { set, at }) = stack.pop() {
        let m = set.len();
        if m == 0 {
            continue;
        }
        w.enter(&set);
        if m <= leaf {
            amd_leaf(g, &mut w, &set, &mut result[at..at + m]);
            continue;
        }
        // connected component of the first vertex
        bfs(g, &mut w, set[0], &mut order, &mut offs);
        if order.len() < m {
            let comp = order.clone();
            reset_levels(&mut w, &comp);
            for &v in &comp {
                w.side[v] = 1;
            }
            let rest: Vec<usize> = set.iter().copied().filter(|&v| w.side[v] == 0).collect();
            for &v in &comp {
                w.side[v] = 0;
            }
            let len = comp.len();
            stack.push(Task {
                set: rest,
                at: at + len,
            });
            stack.push(Task { set: comp, at });
            continue;
        }
        // pseudo-peripheral root: restart from a minimum-degree vertex of
        // the last level while the eccentricity grows
        let mut ecc = offs.len() - 2;
        for _ in 0..6 {
            let last = &order[offs[offs.len() - 2]..offs[offs.len() - 1]];
            let cand = *last
                .iter()
                .min_by_key(|&&v| g.nbrs(v).len())
                .unwrap_or(&order[0]);
            reset_levels(&mut w, &order);
            bfs(g, &mut w, cand, &mut order, &mut offs);
            let e = offs.len() - 2;
            if e <= ecc {
                break;
            }
            ecc = e;
        }
        let n_levels = offs.len() - 1;
        if n_levels < 3 {
            reset_levels(&mut w, &order);
            amd_leaf(g, &mut w, &set, &mut result[at..at + m]);
            continue;
        }
        // separator level: smallest |S| / (|A| |B|)
        let mut best = (f64::INFINITY, 1usize);
        for l in 1..n_levels - 1 {
            let a = offs[l] as f64;
            let s = (offs[l + 1] - offs[l]) as f64;
            let b = m as f64 - a - s;
            if b <= 0.0 {
                continue;
            }
            let score = s / (a * b);
            if score < best.0 {
                best = (score, l);
            }
        }
        let l = best.1;
        // side: 1 = A (levels < l), 2 = separator, 3 = B
        for &v in &order {
            let lv = w.level[v];
            w.side[v] = match lv.cmp(&l) {
                std::cmp::Ordering::Less => 1,
                std::cmp::Ordering::Equal => 2,
                std::cmp::Ordering::Greater => 3,
            };
        }
        reset_levels(&mut w, &order);
        // thin the separator: no B neighbour -> A; then no A neighbour -> B
        let sep: Vec<usize> = order[offs[l]..offs[l + 1]].to_vec();
        for &v in &sep {
            if !g.nbrs(v).iter().any(|&u| w.inside(u) && w.side[u] == 3) {
                w.side[v] = 1;
            }
        }
        for &v in &sep {
            if w.side[v] == 2 && !g.nbrs(v).iter().any(|&u| w.inside(u) && w.side[u] == 1) {
                w.side[v] = 3;
            }
        }
        let mut a = Vec::new();
        let mut b = Vec::new();
        let mut s = Vec::new();
        for &v in &set {
            match w.side[v] {
                1 => a.push(v),
                3 => b.push(v),
                _ => s.push(v),
            }
            w.side[v] = 0;
        }
        if a.is_empty() || b.is_empty() {
            // no progress possible: finish this piece by AMD
            amd_leaf(g, &mut w, &set, &mut result[at..at + m]);
            continue;
        }
        let (na, nb) = (a.len(), b.len());
        result[at + na + nb..at + m].copy_from_slice(&s);
        stack.push(Task {
            set: b,
            at: at + na,
        });
        stack.push(Task { set: a, at });
    }
    result
}

/// Postorder `perm` (perm[k] = old index eliminated k-th) along the
/// elimination tree of the permuted graph, keeping each subtree contiguous.
fn postorder(g: &Graph, perm: &[usize]) -> Vec<usize> {
    let n = perm.len();
    let mut inv = vec![0usize; n];
    for (k, &p) in perm.iter().enumerate() {
        inv[p] = k;
    }
    // Liu's algorithm with path compression, on the permuted numbering
    const NONE: usize = usize::MAX;
    let mut parent = vec![NONE; n];
    let mut ancestor = vec![NONE; n];
    for k in 0..n {
        for &u in g.nbrs(perm[k]) {
            let mut i = inv[u];
            if i >= k {
                continue;
            }
            while ancestor[i] != NONE && ancestor[i] != k {
                let next = ancestor[i];
                ancestor[i] = k;
                i = next;
            }
            if ancestor[i] == NONE {
                ancestor[i] = k;
                parent[i] = k;
            }
        }
    }
    // children lists, then an iterative DFS from each root in order
    let mut head = vec![NONE; n];
    let mut next = vec![NONE; n];
    for k in (0..n).rev() {
        if parent[k] != NONE {
            next[k] = head[parent[k]];
            head[parent[k]] = k;
        }
    }
    let mut out = Vec::with_capacity(n);
    let mut stack = Vec::new();
    for root in 0..n {
        if parent[root] != NONE {
            continue;
        }
        stack.push(root);
        while let Some(&top) = stack.last() {
            let c = head[top];
            if c == NONE {
                stack.pop();
                out.push(perm[top]);
            } else {
                head[top] = next[c];
                stack.push(c);
            }
        }
    }
    out
}

/// Nested-dissection ordering of the graph of `pattern` (+ its transpose):
/// `perm[k]` is the index eliminated k-th. See the module documentation.
pub fn nested_dissection(pattern: &SparsityPattern) -> Result<Vec<usize>, FemError> {
    nested_dissection_csc(pattern.n(), pattern.col_ptr(), pattern.row_idx())
}

/// [`nested_dissection`] of a raw CSC pattern (`col_ptr.len() == n + 1`).
pub fn nested_dissection_csc(
    n: usize,
    col_ptr: &[usize],
    row_idx: &[usize],
) -> Result<Vec<usize>, FemError> {
    let g = Graph::from_pattern(n, col_ptr, row_idx)?;
    let perm = dissect(&g, ND_LEAF_SIZE);
    let perm = postorder(&g, &perm);
    check_permutation(&perm, n)?;
    Ok(perm)
}

/// METIS's nested dissection (`METIS_NodeND`, default options) of the
/// graph of `pattern`; `perm[k]` is the index eliminated k-th. Without the
/// `metis` feature: always [`FemError::Backend`].
pub fn metis_ordering(pattern: &SparsityPattern) -> Result<Vec<usize>, FemError> {
    metis_csc(pattern.n(), pattern.col_ptr(), pattern.row_idx())
}

#[cfg(feature = "metis")]
fn metis_csc(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<Vec<usize>, FemError> {
    use metis_sys::idx_t;
    let g = Graph::from_pattern(n, col_ptr, row_idx)?;
    if n < 2 || g.adj.is_empty() {
        return Ok((0..n).collect());
    }
    let to_idx = |v: usize| {
        idx_t::try_from(v).map_err(|_| FemError::OutOfRange {
            field: "graph size for METIS".into(),
            value: v as f64,
            allowed: format!("at most {}", idx_t::MAX),
        })
    };
    let mut nv = to_idx(n)?;
    let mut xadj = g
        .ptr
        .iter()
        .map(|&v| to_idx(v))
        .collect::<Result<Vec<_>, _>>()?;
    let mut adjncy = g
        .adj
        .iter()
        .map(|&v| to_idx(v))
        .collect::<Result<Vec<_>, _>>()?;
    let mut perm = vec![0 as idx_t; n];
    let mut iperm = vec![0 as idx_t; n];
    // SAFETY: the arrays have the lengths METIS_NodeND reads and writes
    // (n + 1, xadj[n], n, n); null weights and options mean defaults.
    #[allow(unsafe_code)]
    let status = unsafe {
        metis_sys::METIS_NodeND(
            &mut nv,
            xadj.as_mut_ptr(),
            adjncy.as_mut_ptr(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            perm.as_mut_ptr(),
            iperm.as_mut_ptr(),
        )
    };
    if status != metis_sys::rstatus_et_METIS_OK {
        return Err(FemError::Backend(format!(
            "METIS_NodeND failed with status {status}"
        )));
    }
    // METIS's perm lists the original vertex eliminated k-th (iperm is its
    // inverse; checked by the fill, which the other one multiplies by ~10)
    let order: Vec<usize> = perm.iter().map(|&p| p as usize).collect();
    check_permutation(&order, n)?;
    Ok(order)
}

#[cfg(not(feature = "metis"))]
fn metis_csc(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<Vec<usize>, FemError> {
    let _ = (n, col_ptr, row_idx);
    Err(FemError::Backend(
        "FillOrdering::Metis needs railnoise-fem built with the `metis` cargo feature".into(),
    ))
}

/// Is `perm` a permutation of 0..n?
pub fn check_permutation(perm: &[usize], n: usize) -> Result<(), FemError> {
    if perm.len() != n {
        return Err(FemError::SizeMismatch {
            what: "permutation".into(),
            expected: n,
            got: perm.len(),
        });
    }
    let mut seen = vec![false; n];
    for &p in perm {
        if p >= n || seen[p] {
            return Err(FemError::Backend(format!(
                "the ordering is not a permutation (entry {p} repeated or out of range)"
            )));
        }
        seen[p] = true;
    }
    Ok(())
}

/// The pattern of AᵀA (the column-intersection graph the partial-pivoting
/// LU's fill follows).
pub(crate) fn ata_pattern(pattern: &SparsityPattern) -> (Vec<usize>, Vec<usize>) {
    let n = pattern.n();
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    // rows -> columns (the transpose)
    let mut rp = vec![0usize; n + 1];
    for &i in ri {
        rp[i + 1] += 1;
    }
    for i in 0..n {
        rp[i + 1] += rp[i];
    }
    let mut next = rp[..n].to_vec();
    let mut rc = vec![0usize; ri.len()];
    for j in 0..n {
        for &i in &ri[cp[j]..cp[j + 1]] {
            rc[next[i]] = j;
            next[i] += 1;
        }
    }
    let mut mark = vec![usize::MAX; n];
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::new();
    col_ptr.push(0);
    for j in 0..n {
        let start = row_idx.len();
        for &r in &ri[cp[j]..cp[j + 1]] {
            for &c in &rc[rp[r]..rp[r + 1]] {
                if mark[c] != j {
                    mark[c] = j;
                    row_idx.push(c);
                }
            }
        }
        row_idx[start..].sort_unstable();
        col_ptr.push(row_idx.len());
    }
    (col_ptr, row_idx)
}

/// The custom permutation of `ordering` for `pattern` (`None` for faer's
/// own); `for_lu` orders the graph of AᵀA instead of A + Aᵀ.
pub(crate) fn compute(
    ordering: FillOrdering,
    pattern: &SparsityPattern,
    for_lu: bool,
) -> Result<Option<Vec<usize>>, FemError> {
    if ordering == FillOrdering::Faer {
        return Ok(None);
    }
    let n = pattern.n();
    let ata;
    let (cp, ri) = if for_lu {
        ata = ata_pattern(pattern);
        (&ata.0[..], &ata.1[..])
    } else {
        (pattern.col_ptr(), pattern.row_idx())
    };
    match ordering {
        FillOrdering::Faer => Ok(None),
        FillOrdering::NestedDissection => nested_dissection_csc(n, cp, ri).map(Some),
        FillOrdering::Metis => metis_csc(n, cp, ri).map(Some),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn postorder_keeps_a_permutation() {
        // path 0-1-2-3 ordered 3,1,0,2
        let cp = [0, 2, 5, 8, 10];
        let ri = [0, 1, 0, 1, 2, 1, 2, 3, 2, 3];
        let g = Graph::from_pattern(4, &cp, &ri).unwrap();
        let p = postorder(&g, &[3, 1, 0, 2]);
        check_permutation(&p, 4).unwrap();
    }
}
