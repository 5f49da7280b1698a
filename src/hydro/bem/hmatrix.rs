//! Hierarchical (H-) matrix of the single-layer operator: the blocks between
//! well-separated clusters of panels are stored as low-rank products
//! `U Vᵀ` found by adaptive cross approximation, the others densely
//! (Bebendorf, *Numer. Math.* 86, 565, 2000; Hackbusch, *Hierarchical
//! Matrices*, 2015, ch. 5 and 9). Memory and assembly grow like
//! `N log N` instead of `N²`; the matrix is applied, not factored, inside
//! GMRES ([`super::gmres`]).
//!
//! * Clusters: [`ClusterTree`] on the collocation points.
//! * Admissibility: `min(diam t, diam s) ≤ η dist(t, s)` (standard, η = 1).
//! * Entries: exactly those of the dense assembly ([`super::panel_integral`],
//!   the same distance-adapted quadrature and singular rule, `1/(8π)`
//!   included), so that with a tight tolerance the H-matrix reproduces the
//!   dense one (tested to 1e-10).
//! * Cross approximation in 3×3 panel blocks ([`super::lowrank::aca`]): each step takes the three
//!   rows of a pivot panel and the three columns of the panel where their
//!   residual is largest, and adds their cross `C P⁺ R` (rank ≤ 3, the 3×3
//!   pivot block `P` pseudo-inverted by SVD); it stops when the new term's
//!   Frobenius norm falls below `tol` times the running estimate of the
//!   block's norm (Bebendorf's stopping rule). A block whose rank would
//!   make it dearer than dense is assembled densely instead.
//!
//! Hand-written: no Rust crate provides H-matrices for a user kernel.

use super::Kernel;
use super::cluster::ClusterTree;
use super::plan::human_bytes;
use crate::error::{Error, Result};
use crate::geometry::mesh::Panel;
use faer::{Mat, MatMut, MatRef};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// How the H-matrix is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HOptions {
    /// Panels per leaf cluster.
    pub leaf: usize,
    /// Admissibility parameter η.
    pub eta: f64,
    /// Relative accuracy of each low-rank block.
    pub tol: f64,
    /// Store in single precision (half the memory and memory traffic; its
    /// rounding, 6e-8 relative, is far below a `tol` of 1e-4 or more).
    pub single: bool,
    /// Recompress each cross approximation to its minimal rank at `tol`
    /// (Gram-matrix orthogonalisation and an SVD of the core): a smaller
    /// H-matrix (E. coli minicell at tol 1e-4: 178 → 112 MB) and faster
    /// products for a slightly longer build (the timings:
    /// `docs/numerics/performance-notes.md`).
    pub recompress: bool,
}

impl Default for HOptions {
    fn default() -> Self {
        HOptions {
            leaf: 32,
            eta: 1.0,
            tol: 1e-6,
            single: false,
            recompress: false,
        }
    }
}

/// A stored matrix, in double or single precision.
enum Store {
    F64(Mat<f64>),
    F32(Mat<f32>),
}

impl Store {
    fn new(a: Mat<f64>, single: bool) -> Self {
        if single {
            Store::F32(Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] as f32))
        } else {
            Store::F64(a)
        }
    }
    fn len(&self) -> usize {
        match self {
            Store::F64(a) => a.nrows() * a.ncols(),
            Store::F32(a) => a.nrows() * a.ncols(),
        }
    }
    fn bytes(&self) -> u64 {
        match self {
            Store::F64(_) => 8 * self.len() as u64,
            Store::F32(_) => 4 * self.len() as u64,
        }
    }
    fn ncols(&self) -> usize {
        match self {
            Store::F64(a) => a.ncols(),
            Store::F32(a) => a.ncols(),
        }
    }
}

/// One block's part of [`HMatrix::coarse`] on the aggregates its rows and
/// columns meet: dense, or the factors `(R U, Pᵀ V)` of a low-rank block's
/// `R U Vᵀ P`.
enum Piece {
    Dense(Mat<f32>),
    LowRank { ru: Mat<f32>, pv: Mat<f32> },
}

enum Data {
    Dense(Store),
    LowRank { u: Store, v: Store },
}

impl Data {
    fn len(&self) -> usize {
        match self {
            Data::Dense(a) => a.len(),
            Data::LowRank { u, v } => u.len() + v.len(),
        }
    }
    fn bytes(&self) -> u64 {
        match self {
            Data::Dense(a) => a.bytes(),
            Data::LowRank { u, v } => u.bytes() + v.bytes(),
        }
    }
    /// `out += A x` (`x32`: `x` rounded to single precision, for single
    /// blocks). `scratch` holds a single block's intermediate products: it
    /// is grown as needed and reused from block to block (a fresh matrix per
    /// block costs more than the product itself for the small blocks of the
    /// near field: E. coli minicell, 12 columns, 70 → 41 ms per product).
    fn mul_add(
        &self,
        out: MatMut<'_, f64>,
        x: MatRef<'_, f64>,
        x32: MatRef<'_, f32>,
        scratch: &mut Vec<f32>,
    ) {
        use faer::linalg::matmul::matmul;
        use faer::{Accum, Par};
        let k = x.ncols();
        // Single-precision blocks: the block's product in single
        // precision (faer), added to the double-precision accumulator.
        let add32 = |mut out: MatMut<'_, f64>, t: MatRef<'_, f32>| {
            crate::zeroupper();
            for c in 0..t.ncols() {
                let o = out
                    .as_mut()
                    .col_mut(c)
                    .try_as_col_major_mut()
                    .expect("accumulator columns are contiguous")
                    .as_slice_mut();
                let t = t
                    .col(c)
                    .try_as_col_major()
                    .expect("scratch columns are contiguous")
                    .as_slice();
                for (a, b) in o.iter_mut().zip(t) {
                    *a += *b as f64;
                }
            }
        };
        match self {
            Data::Dense(Store::F64(a)) => matmul(out, Accum::Add, a.as_ref(), x, 1.0, Par::Seq),
            Data::Dense(Store::F32(a)) => {
                let m = a.nrows();
                if scratch.len() < m * k {
                    scratch.resize(m * k, 0.0);
                }
                let mut t = MatMut::from_column_major_slice_mut(&mut scratch[..m * k], m, k);
                matmul(
                    t.as_mut(),
                    Accum::Replace,
                    a.as_ref(),
                    x32,
                    1.0f32,
                    Par::Seq,
                );
                add32(out, t.as_ref());
            }
            Data::LowRank {
                u: Store::F64(u),
                v: Store::F64(v),
            } => {
                let t = v.transpose() * x;
                matmul(out, Accum::Add, u.as_ref(), t.as_ref(), 1.0, Par::Seq);
            }
            Data::LowRank {
                u: Store::F32(u),
                v: Store::F32(v),
            } => {
                let (m, r) = (u.nrows(), u.ncols());
                if scratch.len() < (m + r) * k {
                    scratch.resize((m + r) * k, 0.0);
                }
                let (a, b) = scratch.split_at_mut(r * k);
                let mut vx = MatMut::from_column_major_slice_mut(a, r, k);
                matmul(
                    vx.as_mut(),
                    Accum::Replace,
                    v.transpose(),
                    x32,
                    1.0f32,
                    Par::Seq,
                );
                let mut t = MatMut::from_column_major_slice_mut(&mut b[..m * k], m, k);
                matmul(
                    t.as_mut(),
                    Accum::Replace,
                    u.as_ref(),
                    vx.as_ref(),
                    1.0f32,
                    Par::Seq,
                );
                add32(out, t.as_ref());
            }
            Data::LowRank { .. } => unreachable!("both factors share a precision"),
        }
    }
}

struct Block {
    /// Panel positions (in tree order) of the rows.
    rows: (usize, usize),
    /// Panel positions of the columns.
    cols: (usize, usize),
    admissible: bool,
    data: Data,
}

/// The H-matrix, in the original panel order for its users.
pub struct HMatrix {
    n: usize,
    /// `perm[k]` = original panel index at tree position `k`.
    perm: Vec<usize>,
    /// Inverse of `perm`.
    pos: Vec<usize>,
    blocks: Vec<Block>,
    /// `cost[i]`: the work of blocks `0..i` (stored numbers and rows).
    cost: Vec<u64>,
    /// Runs `blocks[a..e]` of blocks with the same rows.
    row_runs: Vec<(usize, usize)>,
}

/// Sizes of an H-matrix.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HStats {
    /// Scalar unknowns.
    pub unknowns: usize,
    /// Stored numbers (dense entries plus low-rank factors).
    pub stored: usize,
    /// Of which in dense blocks.
    pub dense: usize,
    /// Low-rank blocks.
    pub low_rank_blocks: usize,
    /// Admissible blocks (low-rank, or dense where that was cheaper).
    pub admissible_blocks: usize,
    /// Numbers stored in the admissible blocks.
    pub admissible_stored: usize,
    /// Largest rank found.
    pub max_rank: usize,
    /// Bytes of the stored numbers.
    pub bytes: u64,
    /// Stored numbers / `unknowns²`.
    pub compression: f64,
}

/// One 3×3 entry block: velocity at target panel `ti` due to source panel
/// `sj` (the single-layer matrix's [`super::entry`]).
pub(super) fn entry<K: Kernel>(k: &K, panels: &[&Panel], ti: usize, sj: usize) -> Matrix3<f64> {
    super::entry(k, panels[ti], panels[sj], ti == sj)
}

fn dense_block<K: Kernel>(
    k: &K,
    panels: &[&Panel],
    perm: &[usize],
    rows: (usize, usize),
    cols: (usize, usize),
) -> Mat<f64> {
    let (m, n) = (rows.1 - rows.0, cols.1 - cols.0);
    let mut a = Mat::<f64>::zeros(3 * m, 3 * n);
    for j in 0..n {
        for i in 0..m {
            let e = entry(k, panels, perm[rows.0 + i], perm[cols.0 + j]);
            for r in 0..3 {
                for c in 0..3 {
                    a[(3 * i + r, 3 * j + c)] = e[(r, c)];
                }
            }
        }
    }
    a
}

fn admissible(t: &super::cluster::Cluster, s: &super::cluster::Cluster, eta: f64) -> bool {
    let d = t.distance(s);
    d > 0.0 && t.diameter().min(s.diameter()) <= eta * d
}

impl HMatrix {
    /// Build the H-matrix of `panels` (all surfaces, in the dense
    /// assembly's order) for `kernel`, with no memory limit.
    pub fn new<K: Kernel>(kernel: &K, panels: &[&Panel], opts: &HOptions) -> Self {
        Self::with_budget(kernel, panels, opts, u64::MAX).expect("no memory limit")
    }

    /// [`HMatrix::new`] within `budget` bytes of stored numbers: the dense
    /// near field is known from the block tree and checked before any entry
    /// is computed; the low-rank blocks are counted as they are made and the
    /// build stops with [`Error::TooLarge`] once they would exceed it.
    pub fn with_budget<K: Kernel>(
        kernel: &K,
        panels: &[&Panel],
        opts: &HOptions,
        budget: u64,
    ) -> Result<Self> {
        let points: Vec<Vector3<f64>> = panels.iter().map(|p| p.point).collect();
        let tree = ClusterTree::new(&points, opts.leaf);
        // Block tree: (row node, column node, admissible?).
        let mut todo = vec![(0usize, 0usize)];
        let mut leaves = Vec::new();
        while let Some((t, s)) = todo.pop() {
            let (ct, cs) = (&tree.nodes[t], &tree.nodes[s]);
            if admissible(ct, cs, opts.eta) {
                leaves.push((t, s, true));
                continue;
            }
            match (ct.children, cs.children) {
                (Some([a, b]), Some([c, d])) => {
                    todo.extend([(a, c), (a, d), (b, c), (b, d)]);
                }
                (Some([a, b]), None) => todo.extend([(a, s), (b, s)]),
                (None, Some([c, d])) => todo.extend([(t, c), (t, d)]),
                (None, None) => leaves.push((t, s, false)),
            }
        }
        let perm = &tree.perm;
        let per = if opts.single { 36 } else { 72 };
        let bytes =
            |t: usize, s: usize| per * (tree.nodes[t].len() as u64) * tree.nodes[s].len() as u64;
        let near: u64 = leaves
            .iter()
            .filter(|l| !l.2)
            .map(|&(t, s, _)| bytes(t, s))
            .sum();
        let too_large = |what: &str, b: u64| {
            Error::TooLarge(format!(
                "the hierarchical matrix needs more than {} ({what}), above the limit of {}; coarsen the mesh (mesh.refine) or raise --max-memory",
                human_bytes(b),
                human_bytes(budget)
            ))
        };
        if near > budget {
            return Err(too_large("its dense near field", near));
        }
        let used = AtomicU64::new(near);
        let blocks: Vec<Block> = leaves
            .par_iter()
            .map(|&(t, s, adm)| {
                crate::zeroupper();
                let rows = (tree.nodes[t].start, tree.nodes[t].end);
                let cols = (tree.nodes[s].start, tree.nodes[s].end);
                if used.load(Ordering::Relaxed) > budget {
                    return Err(too_large("so far", used.load(Ordering::Relaxed)));
                }
                let st = |a: Mat<f64>| Store::new(a, opts.single);
                let data = if adm {
                    let d = match super::lowrank::aca(
                        |i, j| entry(kernel, panels, perm[rows.0 + i], perm[cols.0 + j]),
                        rows.1 - rows.0,
                        cols.1 - cols.0,
                        opts.tol,
                        opts.recompress,
                    ) {
                        Some((u, v)) => Data::LowRank { u: st(u), v: st(v) },
                        None => Data::Dense(st(dense_block(kernel, panels, perm, rows, cols))),
                    };
                    used.fetch_add(d.bytes(), Ordering::Relaxed);
                    d
                } else {
                    Data::Dense(st(dense_block(kernel, panels, perm, rows, cols)))
                };
                Ok(Block {
                    rows,
                    cols,
                    admissible: adm,
                    data,
                })
            })
            .collect::<Result<_>>()?;
        let total = used.load(Ordering::Relaxed);
        if total > budget {
            return Err(too_large("in all", total));
        }
        let mut pos = vec![0; panels.len()];
        for (k, &i) in tree.perm.iter().enumerate() {
            pos[i] = k;
        }
        // By first row: a run of blocks then touches a narrow band of rows
        // (see `apply`).
        let mut blocks = blocks;
        blocks.sort_by_key(|b| (b.rows.0, b.rows.1, b.cols.0));
        let mut cost = Vec::with_capacity(blocks.len() + 1);
        cost.push(0u64);
        for b in &blocks {
            // Stored numbers, plus the rows each product adds to.
            let c = b.data.len() as u64 + 3 * (b.rows.1 - b.rows.0) as u64;
            cost.push(cost.last().unwrap() + c);
        }
        let mut row_runs = Vec::new();
        let mut a = 0;
        for e in 1..=blocks.len() {
            if e == blocks.len() || blocks[e].rows != blocks[a].rows {
                row_runs.push((a, e));
                a = e;
            }
        }
        Ok(HMatrix {
            cost,
            row_runs,
            n: 3 * panels.len(),
            perm: tree.perm.clone(),
            pos,
            blocks,
        })
    }

    /// Its sizes.
    pub fn stats(&self) -> HStats {
        let (mut stored, mut dense, mut lr, mut max_rank) = (0usize, 0usize, 0usize, 0usize);
        let (mut adm, mut adm_stored, mut bytes) = (0usize, 0usize, 0u64);
        for b in &self.blocks {
            if b.admissible {
                adm += 1;
                adm_stored += b.data.len();
            }
            stored += b.data.len();
            bytes += b.data.bytes();
            match &b.data {
                Data::Dense(a) => dense += a.len(),
                Data::LowRank { u, .. } => {
                    lr += 1;
                    max_rank = max_rank.max(u.ncols());
                }
            }
        }
        HStats {
            unknowns: self.n,
            stored,
            dense,
            low_rank_blocks: lr,
            admissible_blocks: adm,
            admissible_stored: adm_stored,
            max_rank,
            bytes,
            compression: stored as f64 / (self.n as f64 * self.n as f64),
        }
    }

    /// The entries `A[set, set]` (3×3 per panel pair, `set` in original
    /// panel indices, in its order), in single precision, from the stored
    /// blocks (low-rank ones to their tolerance): a preconditioner's local
    /// matrices without integrating again.
    pub fn submatrix(&self, set: &[usize]) -> Mat<f32> {
        let m = set.len();
        let mut out = Mat::<f32>::zeros(3 * m, 3 * m);
        // (tree position, local index), by position.
        let mut at: Vec<(usize, usize)> = set
            .iter()
            .enumerate()
            .map(|(l, &i)| (self.pos[i], l))
            .collect();
        at.sort_unstable();
        let within = |r: (usize, usize)| {
            let a = at.partition_point(|x| x.0 < r.0);
            let b = at.partition_point(|x| x.0 < r.1);
            &at[a..b]
        };
        // Only the runs of blocks whose rows meet the set (the blocks are
        // sorted by rows, a run shares its rows): a local set meets a few
        // of them, so this costs the set's blocks, not all of them.
        let meets = self.row_runs.iter().filter(|&&(a, _)| {
            let rows = self.blocks[a].rows;
            !within(rows).is_empty()
        });
        for b in meets.flat_map(|&(a, e)| &self.blocks[a..e]) {
            let (rs, cs) = (within(b.rows), within(b.cols));
            if rs.is_empty() || cs.is_empty() {
                continue;
            }
            // The block's rows and columns that are in the set, as a dense sub-block.
            let sub: Mat<f32> = match &b.data {
                Data::Dense(a) => Mat::from_fn(3 * rs.len(), 3 * cs.len(), |i, j| {
                    let (p, q) = (rs[i / 3].0 - b.rows.0, cs[j / 3].0 - b.cols.0);
                    let (i, j) = (3 * p + i % 3, 3 * q + j % 3);
                    match a {
                        Store::F64(a) => a[(i, j)] as f32,
                        Store::F32(a) => a[(i, j)],
                    }
                }),
                Data::LowRank { u, v } => {
                    let pick = |m: &Store, sel: &[(usize, usize)], o: usize| {
                        Mat::from_fn(3 * sel.len(), m.ncols(), |i, q| {
                            let i = 3 * (sel[i / 3].0 - o) + i % 3;
                            match m {
                                Store::F64(m) => m[(i, q)] as f32,
                                Store::F32(m) => m[(i, q)],
                            }
                        })
                    };
                    pick(u, rs, b.rows.0) * pick(v, cs, b.cols.0).transpose()
                }
            };
            for (jc, &(_, lc)) in cs.iter().enumerate() {
                for (ir, &(_, lr)) in rs.iter().enumerate() {
                    for r in 0..3 {
                        for c in 0..3 {
                            out[(3 * lr + r, 3 * lc + c)] = sub[(3 * ir + r, 3 * jc + c)];
                        }
                    }
                }
            }
        }
        out
    }

    /// The coarse (aggregated) operator `R A P` of a partition of the
    /// panels into `n_agg` aggregates: `agg[i]` is the aggregate of panel
    /// `i` (original order), `weight[i]` its share of its aggregate's area.
    /// `P` spreads one force density per aggregate over its panels, `R`
    /// averages a velocity over an aggregate by area; entry
    /// `(3I + r, 3J + c) = Σ_{i∈I} w_i Σ_{j∈J} A[3i + r, 3j + c]`, computed
    /// from the stored blocks (low-rank ones through their factors) in one
    /// pass over them: the work and the memory traffic of one product,
    /// not the `N²` of summing entries (aggregation coarse spaces: Vaněk,
    /// Mandel & Brezina, *Computing* 56, 179, 1996).
    ///
    /// In single precision (the coarse level's LU is; its entries are
    /// summed in double precision block by block, each aggregate pair
    /// taking its sum from one block when the aggregates are within the
    /// H-matrix's leaves). Fastest when the aggregates are numbered along the H-matrix's
    /// cluster order (as [`super::fast::Coarse`] numbers them): a block then
    /// meets a contiguous range of aggregates, and its part is one dense
    /// piece added in place (a low-rank block's as the product of its
    /// aggregated factors, never formed apart: the pieces' pages were most
    /// of the assembly's time, `docs/numerics/performance-notes.md`).
    pub fn coarse(&self, agg: &[usize], weight: &[f64], n_agg: usize) -> Mat<f32> {
        let m = 3 * n_agg;
        let mut out = Mat::<f32>::zeros(m, m);
        // In chunks of blocks, the blocks' pieces in parallel, added in a
        // fixed order (the same matrix whatever the scheduling).
        let par = crate::parallel::dense();
        for chunk in self.blocks.chunks(1024) {
            let pieces: Vec<(usize, usize, Piece)> = chunk
                .par_iter()
                .map(|b| {
                    crate::zeroupper();
                    self.coarse_piece(b, agg, weight)
                })
                .collect();
            crate::zeroupper();
            for (r0, c0, piece) in pieces {
                match piece {
                    Piece::Dense(a) => {
                        let mut dst =
                            out.as_mut()
                                .submatrix_mut(3 * r0, 3 * c0, a.nrows(), a.ncols());
                        dst += a.as_ref();
                    }
                    // Added as the product of its factors, in place: a far
                    // block's piece is large (up to a quarter of the
                    // coarse matrix), and made apart it would be memory
                    // the kernel zeroes page by page for one addition.
                    Piece::LowRank { ru, pv } => faer::linalg::matmul::matmul(
                        out.as_mut()
                            .submatrix_mut(3 * r0, 3 * c0, ru.nrows(), pv.nrows()),
                        faer::Accum::Add,
                        ru.as_ref(),
                        pv.transpose(),
                        1.0f32,
                        par,
                    ),
                }
            }
            crate::zeroupper();
        }
        out
    }

    /// One block's part of [`HMatrix::coarse`] ([`Piece`]): the first aggregate its
    /// rows and its columns meet, and `R_b A_b P_b` on the ranges of
    /// aggregates from there to the last they meet.
    fn coarse_piece(&self, b: &Block, agg: &[usize], weight: &[f64]) -> (usize, usize, Piece) {
        let ids = |range: (usize, usize)| -> (usize, Vec<usize>) {
            let a: Vec<usize> = (range.0..range.1).map(|p| agg[self.perm[p]]).collect();
            let lo = a.iter().copied().min().unwrap_or(0);
            (lo, a.into_iter().map(|x| x - lo).collect())
        };
        let (r0, rat) = ids(b.rows);
        let (c0, cat) = ids(b.cols);
        let (nr, nc) = (
            rat.iter().max().map_or(0, |x| x + 1),
            cat.iter().max().map_or(0, |x| x + 1),
        );
        let w = |p: usize| weight[self.perm[b.rows.0 + p]];
        let get = |s: &Store, i: usize, j: usize| match s {
            Store::F64(a) => a[(i, j)],
            Store::F32(a) => a[(i, j)] as f64,
        };
        let piece = match &b.data {
            Data::Dense(a) => {
                let mut piece = Mat::<f64>::zeros(3 * nr, 3 * nc);
                for (q, &cq) in cat.iter().enumerate() {
                    for c in 0..3 {
                        for (p, &rp) in rat.iter().enumerate() {
                            let wp = w(p);
                            for r in 0..3 {
                                piece[(3 * rp + r, 3 * cq + c)] +=
                                    wp * get(a, 3 * p + r, 3 * q + c);
                            }
                        }
                    }
                }
                Piece::Dense(Mat::from_fn(piece.nrows(), piece.ncols(), |i, j| {
                    piece[(i, j)] as f32
                }))
            }
            Data::LowRank { u, v } => {
                let k = u.ncols();
                let mut ru = Mat::<f64>::zeros(3 * nr, k);
                let mut pv = Mat::<f64>::zeros(3 * nc, k);
                for l in 0..k {
                    for (p, &rp) in rat.iter().enumerate() {
                        let wp = w(p);
                        for r in 0..3 {
                            ru[(3 * rp + r, l)] += wp * get(u, 3 * p + r, l);
                        }
                    }
                    for (q, &cq) in cat.iter().enumerate() {
                        for c in 0..3 {
                            pv[(3 * cq + c, l)] += get(v, 3 * q + c, l);
                        }
                    }
                }
                // The factors; their product (the large part) is added in
                // single precision, as the matrix is kept.
                let round = |m: &Mat<f64>| Mat::from_fn(m.nrows(), k, |i, j| m[(i, j)] as f32);
                Piece::LowRank {
                    ru: round(&ru),
                    pv: round(&pv),
                }
            }
        };
        (r0, c0, piece)
    }

    /// Scalar index (original order) of tree-order scalar position `k`.
    fn original(&self, k: usize) -> usize {
        3 * self.perm[k / 3] + k % 3
    }
}

impl super::gmres::Operator for HMatrix {
    fn dim(&self) -> usize {
        self.n
    }

    fn apply(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let k = x.ncols();
        let n = self.n;
        // To tree order.
        let xp = Mat::from_fn(n, k, |i, c| x[(self.original(i), c)]);
        let xp32 = Mat::from_fn(n, k, |i, c| xp[(i, c)] as f32);
        // Runs of blocks of equal work, a few per thread (the blocks are
        // sorted by first row, so each run's accumulator covers only the
        // band of rows its blocks touch, not all n rows). Measured on the
        // E. coli minicell, 12 columns: equal block counts with whole-length
        // accumulators 41 ms per product, runs of equal work in bands 29 ms.
        let runs = 8 * rayon::current_num_threads();
        let total = *self.cost.last().unwrap_or(&0);
        let mut cuts: Vec<usize> = (0..=runs)
            .map(|r| {
                let target = (total as u128 * r as u128 / runs as u128) as u64;
                self.cost
                    .partition_point(|&c| c < target)
                    .min(self.blocks.len())
            })
            .collect();
        cuts.dedup();
        let parts: Vec<(usize, Mat<f64>)> = cuts
            .par_windows(2)
            .map(|w| {
                let bs = &self.blocks[w[0]..w[1]];
                let lo = bs.first().map_or(0, |b| b.rows.0);
                let hi = bs.iter().map(|b| b.rows.1).max().unwrap_or(lo);
                let mut acc = Mat::<f64>::zeros(3 * (hi - lo), k);
                let mut scratch = Vec::new();
                for b in bs {
                    crate::zeroupper();
                    let (r0, r1) = (3 * (b.rows.0 - lo), 3 * (b.rows.1 - lo));
                    let (c0, c1) = (3 * b.cols.0, 3 * b.cols.1);
                    b.data.mul_add(
                        acc.as_mut().subrows_mut(r0, r1 - r0),
                        xp.as_ref().subrows(c0, c1 - c0),
                        xp32.as_ref().subrows(c0, c1 - c0),
                        &mut scratch,
                    );
                }
                (3 * lo, acc)
            })
            .collect();
        crate::zeroupper();
        // Summed in a fixed order: the same input gives the same output
        // to the last bit, whatever the scheduling.
        let mut yp = Mat::<f64>::zeros(n, k);
        for (lo, acc) in parts {
            let mut dst = yp.as_mut().subrows_mut(lo, acc.nrows());
            dst += acc.as_ref();
        }
        for i in 0..n {
            let o = self.original(i);
            for c in 0..k {
                y[(o, c)] = yp[(i, c)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::bem::gmres::Operator;
    use crate::hydro::bem::{Oseen, assemble, swimmer};

    /// The E. coli minicell (a long tail: a well-compressible scene) in
    /// free space on a coarse mesh (6,786 unknowns) at tail phase 0.3.
    fn minicell_scene() -> crate::hydro::bem::Scene {
        let (sw, _, mut mesh, _) = swimmer::preset_swimmer("e-coli-minicell-cfd");
        mesh.refine = 0.75;
        swimmer::scene(&sw, &mesh, None, 0.3).unwrap()
    }

    /// The aggregated operator `R A P` from the H-matrix's blocks equals
    /// the sums of the dense matrix's entries, for aggregates that are not
    /// the H-matrix's clusters (every fifth panel in turn, so each
    /// aggregate meets many blocks, dense and low-rank): to 5e-6 relative
    /// with blocks to 1e-11 in double precision (the coarse matrix is kept
    /// in single precision, 6e-8 per rounding, and here every entry sums
    /// one piece from each of the matrix's blocks, a few thousand: √B ×
    /// 6e-8 as a random walk; measured 1.0e-6), to 1e-4 with the fast solve's 1e-4
    /// in single precision (the blocks' own error).
    #[test]
    fn aggregates_its_blocks_into_the_coarse_operator() {
        let s = minicell_scene();
        let panels: Vec<&Panel> = s.surfaces.iter().flat_map(|x| x.panels.iter()).collect();
        let a = assemble(&Oseen, &s.surfaces.iter().collect::<Vec<_>>());
        let (n, n_agg) = (panels.len(), 5);
        let agg: Vec<usize> = (0..n).map(|i| i % n_agg).collect();
        let mut area = vec![0.0; n_agg];
        for (i, p) in panels.iter().enumerate() {
            area[agg[i]] += p.area;
        }
        let weight: Vec<f64> = (0..n).map(|i| panels[i].area / area[agg[i]]).collect();
        let mut exact = Mat::<f64>::zeros(3 * n_agg, 3 * n_agg);
        for i in 0..3 * n {
            for j in 0..3 * n {
                exact[(3 * agg[i / 3] + i % 3, 3 * agg[j / 3] + j % 3)] +=
                    weight[i / 3] * a[(i, j)];
            }
        }
        for (tol, single, within) in [(1e-11, false, 5e-6), (1e-4, true, 1e-4)] {
            let opts = HOptions {
                tol,
                single,
                ..HOptions::default()
            };
            let h = HMatrix::new(&Oseen, &panels, &opts);
            assert!(h.stats().low_rank_blocks > 0);
            let c32 = h.coarse(&agg, &weight, n_agg);
            let c = Mat::from_fn(c32.nrows(), c32.ncols(), |i, j| c32[(i, j)] as f64);
            let err = (&c - &exact).norm_l2() / exact.norm_l2();
            assert!(err < within, "tol {tol:e}: error {err:e}");
        }
    }

    /// The H-matrix applied to vectors equals the dense matrix to its
    /// tolerance (each block is within `tol` of its own norm, so the whole
    /// is too; measured 0.38, 0.10 and 0.10 × tol at 1e-4, 1e-8, 1e-11, the
    /// same in single precision at 1e-4), and compresses (18 % of the
    /// dense entries at 1e-4 for this 6,786-unknown swimmer).
    #[test]
    fn reproduces_the_dense_operator_to_its_tolerance() {
        let s = minicell_scene();
        let panels: Vec<&Panel> = s.surfaces.iter().flat_map(|x| x.panels.iter()).collect();
        let a = assemble(&Oseen, &s.surfaces.iter().collect::<Vec<_>>());
        let n = a.nrows();
        let x = Mat::from_fn(n, 3, |i, c| ((i * 7 + c * 13) as f64 * 0.61).sin());
        let yd = &a * &x;
        for (tol, single) in [(1e-4, true), (1e-4, false), (1e-8, false), (1e-11, false)] {
            let h = HMatrix::new(
                &Oseen,
                &panels,
                &HOptions {
                    tol,
                    single,
                    ..HOptions::default()
                },
            );
            let mut y = Mat::<f64>::zeros(n, 3);
            h.apply(x.as_ref(), y.as_mut());
            let err = (&y - &yd).norm_l2() / yd.norm_l2();
            let st = h.stats();
            assert!(err < tol, "tol {tol:e}: error {err:e} ({st:?})");
            if tol >= 1e-4 {
                assert!(st.compression < 0.5, "{st:?}");
            }
        }
    }
}
