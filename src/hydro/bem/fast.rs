//! The fast solve of a large boundary-integral system: the single-layer
//! matrix as an H-matrix ([`super::hmatrix`]), GMRES ([`super::gmres`]) and a
//! two-level preconditioner ([`TwoLevel`]): restricted additive Schwarz
//! (Cai & Sarkis, *SIAM J. Sci. Comput.* 21, 792, 1999) on clusters of
//! panels grown by an overlap of a few panel sizes, then a coarse
//! correction on aggregates of a few panels ([`Coarse`]).
//!
//! Why overlap: a first-kind single-layer system couples each panel most
//! strongly to its neighbours, and a cluster's edge panels feel the panels
//! across the edge as much as their own cluster. Measured on the E. coli
//! minicell in its channel (12,636 unknowns, GMRES to 1e-5): block-Jacobi on
//! disjoint clusters needs 97 iterations; overlapping by 4 panel sizes, 20–23.
//!
//! Why a coarse level: the blocks alone leave the densities that vary on
//! scales larger than a block to the Krylov method, and their share grows
//! with the mesh. The E. coli minicell in free space (GMRES to 1e-5) took
//! 14, 32 and 60 iterations at 12,213, 49,086 and 110,073 unknowns with the
//! blocks alone, 7, 10 and 11 with the coarse level (its aggregated
//! operator taken from the H-matrix's own blocks, [`HMatrix::coarse`]).
//! The coarse level is capped ([`super::plan::COARSE_MAX_AGGREGATES`]):
//! past ~50,000 unknowns its aggregates grow and the iterations with them
//! (25 at 196,377, 60 at 248,256 unknowns): a multilevel coarse space is
//! what would bound them there (`docs/numerics/performance-notes.md`).
//!
//! Memory grows like the near field (a fixed number of neighbours per
//! panel) plus the compressed far field (`N log N`), instead of `N²`; time
//! likewise, instead of `N³`. The dense LU ([`super::solve_in_place`])
//! stays the reference and the default below [`AUTO_THRESHOLD`] unknowns,
//! where it is faster.

use super::Kernel;
use super::cluster::ClusterTree;
use super::gmres::{GmresOptions, GmresStats, Preconditioner, gmres};
use super::hmatrix::{HMatrix, HOptions, HStats};
use super::plan::human_bytes;
pub use crate::config::Solver;
use crate::error::{Error, Result};
use crate::geometry::mesh::Panel;
use faer::{Mat, MatMut, MatRef};
use rayon::prelude::*;
use serde::Serialize;

/// Unknowns above which [`Solver::Auto`] uses the fast solve. Below it
/// the dense LU is faster: the fast solve's fixed costs do not pay (the
/// timings: `docs/numerics/performance-notes.md`).
pub const AUTO_THRESHOLD: usize = 6000;

/// Largest share of the panels on an open channel's wall for which
/// [`Solver::Auto`] uses the fast solve. A swimmer in a tight open channel
/// whose wall dominates the mesh preconditions badly: the robot tails of
/// section III.B in their 35 mm channel (40 % of the panels on the wall)
/// needed 155 GMRES iterations and their V_x came within 0.4 % of the
/// dense LU's, against 20 iterations and 2e-4 for the E. coli minicell (5 %
/// on the wall) and the base case refined ×1.5 (22 %). A sealed channel's
/// wall, without the open rim and its edge singularity, does not count: a
/// sphere on the axis of sealed tubes at `a/R` = 0.5 and 0.7 (over 80 % of
/// the panels on the wall) converged in 33 and 48 iterations at 15,222 and
/// 28,767 unknowns (timings in `docs/numerics/performance-notes.md`).
pub const AUTO_WALL_SHARE: f64 = 0.25;

impl Solver {
    /// Whether a scene of `panels` panels, `wall` of them on a channel
    /// wall, is solved the fast way.
    pub fn is_fast(self, panels: usize, wall: usize) -> bool {
        match self {
            Solver::Auto => {
                panels.saturating_mul(3) > AUTO_THRESHOLD
                    && (wall as f64) <= AUTO_WALL_SHARE * panels as f64
            }
            Solver::Dense | Solver::Mixed => false,
            Solver::Hmatrix => true,
        }
    }

    /// Whether a dense solve of this choice is the mixed-precision one.
    pub fn is_mixed(self) -> bool {
        matches!(self, Solver::Auto | Solver::Mixed)
    }
}

/// Settings of the fast solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastOptions {
    /// The H-matrix.
    pub h: HOptions,
    /// GMRES.
    pub gmres: GmresOptions,
    /// Panels per Schwarz cluster before the overlap is added.
    pub schwarz_leaf: usize,
    /// Overlap: a panel joins a cluster's block if it lies within this
    /// many panel sizes (of the cluster's panel) of one of its panels.
    pub overlap: f64,
    /// The coarse level of the two-level preconditioner ([`TwoLevel`]).
    pub coarse: CoarseOptions,
}

/// The coarse level: aggregates of panels, one constant force density each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoarseOptions {
    /// Most aggregates (the coarse matrix has `3 ×` as many rows); 0: no
    /// coarse level (the Schwarz blocks alone).
    pub max_aggregates: usize,
    /// Fewest panels per aggregate.
    pub min_panels: usize,
}

/// The H-matrix's compression tolerance in a scene with a channel wall
/// (tighter than the default 1e-4, [`FastOptions::default`]). In a
/// channel, and most in a sealed one, a swimmer's speed is a small
/// difference of large thrust and drag, and the compression error of the
/// wall's blocks comes back amplified: the robot of tail 2 in its sealed
/// tube (32,826 unknowns) swims at V_x = −8.15e-4 m/s with 1e-4 and
/// −8.04e-4 with 1e-6, 1.35 % apart, where the dense LU agrees with the
/// second (`scripts/solver-agreement`, docs/numerics/performance-notes.md);
/// 1e-6 cost 41 s against 31 s and 2.13 GB against 1.79 GB resident there.
/// In free space the presets' answers agree with the dense LU's to
/// 2e-6–1e-4 at the default.
pub const CHANNEL_H_TOL: f64 = 1e-6;

impl Default for FastOptions {
    fn default() -> Self {
        FastOptions {
            h: HOptions {
                leaf: 32,
                eta: 2.0,
                tol: 1e-4,
                single: true,
                recompress: true,
            },
            gmres: GmresOptions {
                tol: 1e-5,
                restart: 60,
                max_iterations: 300,
                trust_estimate: false,
            },
            schwarz_leaf: 256,
            overlap: 4.0,
            coarse: CoarseOptions {
                max_aggregates: super::plan::COARSE_MAX_AGGREGATES,
                min_panels: super::plan::COARSE_MIN_PANELS,
            },
        }
    }
}

/// What the fast solve did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FastStats {
    /// The H-matrix.
    pub hmatrix: HStats,
    /// GMRES.
    pub gmres: GmresStats,
    /// Schwarz blocks.
    pub schwarz_blocks: usize,
    /// Bytes of their LU factors (single precision).
    pub schwarz_bytes: u64,
    /// Aggregates of the coarse level (0 without one).
    pub aggregates: usize,
    /// Bytes of its LU factors (single precision).
    pub coarse_bytes: u64,
    /// Seconds building the H-matrix.
    pub seconds_hmatrix: f64,
    /// Seconds assembling and factoring the Schwarz blocks.
    pub seconds_preconditioner: f64,
    /// Seconds in GMRES.
    pub seconds_gmres: f64,
}

/// One line on how a system was solved: the fast solve's compression,
/// iterations and residual, or the dense solve `dense` (its name); with the
/// memory, if known.
pub fn describe(fast: Option<&FastStats>, dense: &str, memory_bytes: Option<u64>) -> String {
    let solver = match fast {
        Some(f) => format!(
            "H-matrix ({:.0} % of the dense entries) + GMRES ({} iterations, residual {:.1e})",
            100.0 * f.hmatrix.compression,
            f.gmres.iterations,
            f.gmres.residual
        ),
        None => dense.into(),
    };
    match memory_bytes {
        Some(m) => format!("{solver}, {}", human_bytes(m)),
        None => solver,
    }
}

/// Restricted additive Schwarz: each block is a cluster of panels and its
/// overlap, its matrix taken from the H-matrix and LU-factored in place in
/// single precision (a preconditioner needs no more; flexible GMRES keeps
/// the solution's accuracy), of which only the cluster's own unknowns are
/// written back.
pub struct Schwarz {
    blocks: Vec<LocalBlock>,
}

struct LocalBlock {
    /// Scalar indices, owned first.
    idx: Vec<usize>,
    /// How many of them are owned.
    own: usize,
    /// LU factors.
    lu: super::mixed::Lu32,
}

impl Schwarz {
    /// Blocks of `panels`: clusters of at most `leaf` panels, each grown by
    /// the panels within `overlap` panel sizes of one of its panels, with
    /// their entries from `h`.
    pub fn new(h: &HMatrix, panels: &[&Panel], leaf: usize, overlap: f64) -> Result<Self> {
        let points: Vec<_> = panels.iter().map(|p| p.point).collect();
        let tree = ClusterTree::new(&points, leaf);
        let largest = panels.iter().map(|p| p.size).fold(0.0, f64::max);
        let blocks = tree
            .leaves()
            .par_iter()
            .map(|&l| {
                crate::zeroupper();
                let c = &tree.nodes[l];
                let own = &tree.perm[c.start..c.end];
                let reach = overlap * largest;
                let mut set: Vec<usize> = own.to_vec();
                let mine: std::collections::HashSet<usize> = own.iter().copied().collect();
                // The candidates from the tree (a scan of every point for
                // every block was `N²/256`), in index order as before.
                let r = nalgebra::Vector3::repeat(reach);
                let mut near = Vec::new();
                tree.visit_box(&(c.lo - r), &(c.hi + r), |j| near.push(j));
                near.sort_unstable();
                for j in near {
                    let q = &points[j];
                    if mine.contains(&j) {
                        continue;
                    }
                    if own.iter().any(|&i| {
                        (points[i] - q).norm() <= overlap * panels[i].size.max(panels[j].size)
                    }) {
                        set.push(j);
                    }
                }
                // Only an exactly singular block (a zero pivot: coincident
                // panels, which `check_overlap` refuses before) is refused;
                // a preconditioner's block needs no more. Sequential
                // inside: the blocks are factored in parallel.
                let a = h.submatrix(&set);
                let lu = crate::parallel::sequential(|| super::mixed::Lu32::factor_with(a, 0.0))?;
                Ok(LocalBlock {
                    idx: set
                        .iter()
                        .flat_map(|&i| [3 * i, 3 * i + 1, 3 * i + 2])
                        .collect(),
                    own: 3 * own.len(),
                    lu,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Schwarz { blocks })
    }

    /// Blocks and the bytes of their factors.
    pub fn size(&self) -> (usize, u64) {
        let b = self
            .blocks
            .iter()
            .map(|b| 4 * (b.idx.len() as u64) * b.idx.len() as u64)
            .sum();
        (self.blocks.len(), b)
    }
}

impl Preconditioner for Schwarz {
    fn solve(&self, mut x: MatMut<'_, f64>) {
        let k = x.ncols();
        let xr = x.as_ref();
        let parts: Vec<Mat<f32>> = self
            .blocks
            .par_iter()
            .map(|b| {
                let n = b.idx.len();
                let mut r = Mat::from_fn(n, k, |i, c| xr[(b.idx[i], c)] as f32);
                b.lu.solve_in_place(r.as_mut());
                r
            })
            .collect();
        crate::zeroupper();
        for (b, r) in self.blocks.iter().zip(parts) {
            for c in 0..k {
                for (i, &row) in b.idx.iter().enumerate().take(b.own) {
                    x[(row, c)] = r[(i, c)] as f64;
                }
            }
        }
    }
}

/// The coarse level of [`TwoLevel`]: the aggregates, the area weights and
/// the factors of the aggregated operator `A_c = R A P`
/// ([`HMatrix::coarse`]; the factors: the private `CoarseFactor`).
pub struct Coarse {
    agg: Vec<usize>,
    weight: Vec<f64>,
    n_agg: usize,
    factor: CoarseFactor,
}

/// How the coarse level applies `A_c⁻¹`, in single precision.
///
/// `R` averages over an aggregate (weights `a_i / a_I`), so `D A_c` with
/// `D = diag(a_I)` (the aggregate's area on its three rows) is
/// `Σ_{i∈I} Σ_{j∈J} a_i ∫_j G(x_i, y) dS_y`: a collocation approximation of
/// the Galerkin matrix `∫_I ∫_J G`, which is symmetric (the Stokeslet is,
/// `G_rc(x, y) = G_cr(y, x)`) and positive semi-definite (the single-layer
/// operator dissipates `∫ f · S[f] ≥ 0`; its null space, the normal
/// density of a closed surface, is not a piecewise-constant aggregate
/// field; Pozrikidis 1992, *Boundary Integral and Singularity Methods for
/// Linearized Viscous Flow*). The Cholesky factor of its symmetric part
/// (`(D A_c + (D A_c)ᵀ)/2`) then stands in for the LU of `A_c`, at
/// half the flops and with the same GMRES iterations on the presets
/// measured (`docs/numerics/performance-notes.md`, "The coarse factor").
/// Where Cholesky meets a pivot that is not positive (a discretisation
/// far from the Galerkin one: strongly graded aggregates), the LU of `A_c`
/// itself is used, as before.
enum CoarseFactor {
    /// The Cholesky factor (lower triangle) of `sym(D A_c)` and `D`'s
    /// diagonal: `A_c⁻¹ r ≈ (L Lᵀ)⁻¹ D r`.
    Cholesky { l: Mat<f32>, area: Vec<f32> },
    /// The LU of `A_c`.
    Lu(super::mixed::Lu32),
}

impl CoarseFactor {
    /// Factor the coarse operator `a` (`3 n_agg` rows) with the aggregates'
    /// areas `area`, by Cholesky of its symmetric part when it is positive
    /// definite; otherwise the LU of `rebuild()` (the same `a`, assembled
    /// again: the symmetrisation overwrote its lower triangle).
    fn new(mut a: Mat<f32>, area: &[f64], rebuild: impl FnOnce() -> Mat<f32>) -> Result<Self> {
        let d: Vec<f32> = (0..a.nrows()).map(|i| area[i / 3] as f32).collect();
        symmetrise_lower(a.as_mut(), &d);
        let par = crate::parallel::dense();
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::linalg::cholesky::llt::factor;
        let mut mem = MemBuffer::new(factor::cholesky_in_place_scratch::<f32>(
            a.nrows(),
            par,
            Default::default(),
        ));
        let ok = factor::cholesky_in_place(
            a.as_mut(),
            Default::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .is_ok();
        crate::zeroupper();
        if ok {
            return Ok(CoarseFactor::Cholesky { l: a, area: d });
        }
        drop(a);
        super::mixed::Lu32::factor_with(rebuild(), 0.0)
            .map(CoarseFactor::Lu)
            .map_err(|e| Error::Singular(format!("the coarse level of the fast solve: {e}")))
    }

    /// `r ← A_c⁻¹ r`.
    fn solve_in_place(&self, mut r: MatMut<'_, f32>) {
        match self {
            CoarseFactor::Lu(lu) => lu.solve_in_place(r),
            CoarseFactor::Cholesky { l, area } => {
                for c in 0..r.ncols() {
                    for (i, &a) in area.iter().enumerate() {
                        r[(i, c)] *= a;
                    }
                }
                use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
                // Sequential, as the LU's triangular solves (bound by
                // reading the factor).
                faer::linalg::cholesky::llt::solve::solve_in_place_with_conj(
                    l.as_ref(),
                    faer::Conj::No,
                    r,
                    faer::Par::Seq,
                    MemStack::new(&mut MemBuffer::new(StackReq::EMPTY)),
                );
                crate::zeroupper();
            }
        }
    }
}

/// Overwrite the lower triangle of the square `a` with that of
/// `(D a + (D a)ᵀ) / 2`, `D = diag(d)`; the upper triangle is left as it
/// was. By tiles, so that the transposed reads stay in cache.
fn symmetrise_lower(mut a: MatMut<'_, f32>, d: &[f32]) {
    const TILE: usize = 64;
    let n = a.nrows();
    for j0 in (0..n).step_by(TILE) {
        for i0 in (j0..n).step_by(TILE) {
            for j in j0..(j0 + TILE).min(n) {
                for i in i0.max(j)..(i0 + TILE).min(n) {
                    a[(i, j)] = 0.5 * (d[i] * a[(i, j)] + d[j] * a[(j, i)]);
                }
            }
        }
    }
}

impl Coarse {
    /// Aggregates of `panels` (`group[i]`: the surface of panel `i`; an
    /// aggregate never spans two surfaces): the leaves of a cluster tree
    /// of at least `min_panels` panels and at most about `max_aggregates`
    /// leaves, split by surface; their operator from `h`, factored in
    /// single precision (Cholesky or LU, the private `CoarseFactor`). Only an exactly singular coarse matrix is refused
    /// (a zero pivot): on a graded mesh the aggregates' sizes, and with them
    /// the pivots, span orders of magnitude, and GMRES corrects what a
    /// rough preconditioner leaves.
    pub fn new(
        h: &HMatrix,
        panels: &[&Panel],
        group: &[usize],
        opts: &CoarseOptions,
    ) -> Result<Self> {
        let n = panels.len();
        let leaf = super::plan::coarse_leaf(n, opts.max_aggregates, opts.min_panels);
        let points: Vec<_> = panels.iter().map(|p| p.point).collect();
        let tree = ClusterTree::new(&points, leaf);
        // Numbered along the tree (the H-matrix's cluster order: the same
        // bisection), so that an H-matrix block meets a contiguous range of
        // them ([`HMatrix::coarse`]).
        let mut agg = vec![0usize; n];
        let mut n_agg = 0;
        for l in tree.leaves() {
            let c = &tree.nodes[l];
            let mut ids: Vec<(usize, usize)> = Vec::new();
            for &i in &tree.perm[c.start..c.end] {
                agg[i] = match ids.iter().find(|x| x.0 == group[i]) {
                    Some(x) => x.1,
                    None => {
                        ids.push((group[i], n_agg));
                        n_agg += 1;
                        n_agg - 1
                    }
                };
            }
        }
        let mut area = vec![0.0; n_agg];
        for (i, p) in panels.iter().enumerate() {
            area[agg[i]] += p.area;
        }
        let weight: Vec<f64> = panels
            .iter()
            .enumerate()
            .map(|(i, p)| p.area / area[agg[i]])
            .collect();
        let factor = CoarseFactor::new(h.coarse(&agg, &weight, n_agg), &area, || {
            h.coarse(&agg, &weight, n_agg)
        })?;
        Ok(Coarse {
            agg,
            weight,
            n_agg,
            factor,
        })
    }

    /// Aggregates.
    pub fn aggregates(&self) -> usize {
        self.n_agg
    }

    /// `x += P A_c⁻¹ R r`.
    fn correct(&self, r: MatRef<'_, f64>, mut x: MatMut<'_, f64>) {
        let k = r.ncols();
        let mut rc = Mat::<f64>::zeros(3 * self.n_agg, k);
        for c in 0..k {
            for (i, (&a, &w)) in self.agg.iter().zip(&self.weight).enumerate() {
                for d in 0..3 {
                    rc[(3 * a + d, c)] += w * r[(3 * i + d, c)];
                }
            }
        }
        let mut rc = super::mixed::to_f32(rc.as_ref());
        self.factor.solve_in_place(rc.as_mut());
        for c in 0..k {
            for (i, &a) in self.agg.iter().enumerate() {
                for d in 0..3 {
                    x[(3 * i + d, c)] += rc[(3 * a + d, c)] as f64;
                }
            }
        }
    }
}

/// The two-level preconditioner: the Schwarz blocks ([`Schwarz`]) for what
/// varies on the scale of a few panels, and a coarse level of aggregated
/// panels ([`Coarse`]) for what varies on the scale of the bodies. The
/// Schwarz blocks alone mis-scale smooth densities by the ratio of the
/// body to a block (a first-kind operator's local inverse is not its global
/// one), so their iterations grow with the mesh; the coarse correction
/// removes that part (two-level Schwarz for first-kind integral
/// equations: Hiptmair & Stephan; Tran & Stephan, *Appl. Anal.* 1996).
pub struct TwoLevel<'a> {
    op: &'a HMatrix,
    local: Schwarz,
    coarse: Option<Coarse>,
}

impl<'a> TwoLevel<'a> {
    /// The preconditioner of `op` from its parts (`coarse`: `None` for
    /// the Schwarz blocks alone).
    pub fn new(op: &'a HMatrix, local: Schwarz, coarse: Option<Coarse>) -> Self {
        TwoLevel { op, local, coarse }
    }
}

impl Preconditioner for TwoLevel<'_> {
    /// The local solves, then the coarse correction of the residual they
    /// leave: `x₁ = S r`, `x = x₁ + P A_c⁻¹ R (r − A x₁)` — one more
    /// product with `A` per application. Measured on the E. coli minicell
    /// in free space at 49,086 unknowns (GMRES to 1e-5): 14 iterations, against 16
    /// with the coarse correction first and 22 with the two added
    /// (`S + P A_c⁻¹ R`, no extra product), 33 with the blocks alone.
    fn solve(&self, mut x: MatMut<'_, f64>) {
        use super::gmres::Operator;
        let Some(coarse) = self.coarse.as_ref() else {
            return self.local.solve(x);
        };
        let r = x.to_owned();
        self.local.solve(x.as_mut());
        let mut left = Mat::<f64>::zeros(x.nrows(), x.ncols());
        self.op.apply(x.as_ref(), left.as_mut());
        crate::zeroupper();
        for c in 0..left.ncols() {
            for i in 0..left.nrows() {
                left[(i, c)] = r[(i, c)] - left[(i, c)];
            }
        }
        coarse.correct(left.as_ref(), x);
    }
}

/// Solve `A X = B` for the single-layer matrix `A` of `panels` (unit
/// viscosity, the dense assembly's entries) the fast way, within `budget`
/// bytes for the H-matrix and the preconditioner.
pub fn solve<K: Kernel>(
    kernel: &K,
    panels: &[&Panel],
    group: &[usize],
    b: MatRef<'_, f64>,
    opts: &FastOptions,
    budget: u64,
) -> Result<(Mat<f64>, FastStats)> {
    // The work is parallel over blocks (rayon); faer's kernels inside each
    // block are called with `Par::Seq` explicitly.
    let t = std::time::Instant::now();
    let h = HMatrix::with_budget(kernel, panels, &opts.h, budget)?;
    let seconds_hmatrix = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let local = Schwarz::new(&h, panels, opts.schwarz_leaf, opts.overlap)?;
    let (schwarz_blocks, schwarz_bytes) = local.size();
    let coarse = match opts.coarse.max_aggregates {
        0 => None,
        _ => Some(Coarse::new(&h, panels, group, &opts.coarse)?),
    };
    let aggregates = coarse.as_ref().map_or(0, Coarse::aggregates);
    let pre = TwoLevel::new(&h, local, coarse);
    let hb = h.stats().bytes;
    let pre_bytes = schwarz_bytes + 4 * (3 * aggregates as u64).pow(2);
    if hb.saturating_add(pre_bytes) > budget {
        return Err(Error::TooLarge(format!(
            "the fast boundary-integral solve needs {} (H-matrix {}, preconditioner {}), above the limit of {}",
            human_bytes(hb + pre_bytes),
            human_bytes(hb),
            human_bytes(pre_bytes),
            human_bytes(budget)
        )));
    }
    let seconds_preconditioner = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let mut x = Mat::<f64>::zeros(b.nrows(), b.ncols());
    let st = gmres(&h, &pre, b, x.as_mut(), &opts.gmres).map_err(|e| match e {
        Error::NoConvergence(m) => Error::NoConvergence(format!(
            "{m} in the fast boundary-integral solve; use the dense LU (--solver dense, mesh.solver = \"dense\")"
        )),
        e => e,
    })?;
    if (0..x.ncols()).any(|c| (0..x.nrows()).any(|i| !x[(i, c)].is_finite())) {
        return Err(Error::NonFinite("fast boundary-integral solve".into()));
    }
    Ok((
        x,
        FastStats {
            hmatrix: h.stats(),
            gmres: st,
            schwarz_blocks,
            schwarz_bytes,
            aggregates,
            coarse_bytes: 4 * (3 * aggregates as u64).pow(2),
            seconds_hmatrix,
            seconds_preconditioner,
            seconds_gmres: t.elapsed().as_secs_f64(),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::bem::{Role, swimmer};

    /// The base case in its channel at tail phase 0.4, and its viscosity.
    fn base_case_scene() -> (f64, crate::hydro::bem::Scene) {
        let (sw, mu, mesh, channel) = swimmer::preset_swimmer("base-case");
        let s = swimmer::scene(&sw, &mesh, channel.as_ref(), 0.4).unwrap();
        (mu, s)
    }

    /// With tight tolerances (H-matrix blocks to 1e-12 in double
    /// precision, GMRES to 1e-12) the fast solve is the dense LU: the 12×12
    /// grand resistance of the base case in its channel (2,916 unknowns)
    /// agrees to 1e-8 relative (measured 1.2e-13). The H-matrix is then
    /// barely compressed; what is tested is that nothing else (clustering,
    /// permutations, Schwarz blocks, GMRES) changes the answer.
    #[test]
    fn fast_solve_equals_the_dense_lu_at_tight_tolerances() {
        let (mu, mut s) = base_case_scene();
        let parts = [Role::Body, Role::Tail];
        s.solver = Solver::Dense;
        let r = s.resistance_stats(&parts, mu).unwrap();
        let (dense, n, none) = (r.matrix, r.unknowns, r.fast);
        assert!(none.is_none());
        s.solver = Solver::Hmatrix;
        s.fast.h.tol = 1e-12;
        s.fast.h.single = false;
        s.fast.gmres.tol = 1e-12;
        let r = s.resistance_stats(&parts, mu).unwrap();
        let (fast, n2, st) = (r.matrix, r.unknowns, r.fast);
        assert_eq!(n, n2);
        let st = st.expect("the fast solve ran");
        let err = (&fast - &dense).norm() / dense.norm();
        assert!(err < 1e-8, "relative difference {err:e} ({st:?})");
        assert!(st.gmres.residual <= 1e-12);
    }

    /// At the default settings (H-matrix blocks to 1e-4 in single
    /// precision, GMRES to 1e-5) the grand resistance of the same case is
    /// within 1e-4 of the dense one (measured 4.8e-6), and the H-matrix
    /// stores fewer numbers than the dense matrix.
    #[test]
    fn default_fast_solve_is_close_to_the_dense_lu() {
        let (mu, mut s) = base_case_scene();
        let parts = [Role::Body, Role::Tail];
        s.solver = Solver::Dense;
        let dense = s.resistance_stats(&parts, mu).unwrap().matrix;
        s.solver = Solver::Hmatrix;
        let r = s.resistance_stats(&parts, mu).unwrap();
        let (fast, st) = (r.matrix, r.fast);
        let st = st.unwrap();
        let err = (&fast - &dense).norm() / dense.norm();
        assert!(err < 1e-4, "relative difference {err:e} ({st:?})");
        assert!(st.hmatrix.compression < 1.0, "{st:?}");
    }

    #[test]
    fn auto_picks_the_dense_lu_for_small_systems() {
        let n = AUTO_THRESHOLD / 3;
        assert!(!Solver::Auto.is_fast(n, 0));
        assert!(Solver::Auto.is_fast(n + 1, 0));
        assert!(Solver::Auto.is_fast(4 * n, n) && !Solver::Auto.is_fast(4 * n, n + 1));
        assert!(Solver::Hmatrix.is_fast(30, 30) && !Solver::Dense.is_fast(1 << 30, 0));
    }

    /// The coarse factor solves `A_c x = r`: exactly (to single precision)
    /// by Cholesky when `D A_c` is symmetric positive definite, and by the
    /// LU when it is not (Cholesky's fallback). `A = D⁻¹ S` with `S` built
    /// from a random `B` with entries in ±1/2 (`B Bᵀ` has eigenvalues in
    /// about [0, n/3]): `S = B Bᵀ + n I` is positive definite, `B Bᵀ − 2n I`
    /// negative definite. Bar 1e-4 relative: single-precision factors
    /// (ε = 6e-8) of matrices whose condition numbers are ≲ 20.
    #[test]
    fn the_coarse_factor_is_cholesky_when_it_can_be_and_lu_otherwise() {
        use rand::{RngExt, SeedableRng};
        let n = 3 * 40;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let b = Mat::<f64>::from_fn(n, n, |_, _| rng.random::<f64>() - 0.5);
        let area: Vec<f64> = (0..n / 3).map(|i| 0.5 + (i % 7) as f64).collect();
        for (shift, cholesky) in [(1.0, true), (-2.0, false)] {
            let s = Mat::<f64>::from_fn(n, n, |i, j| {
                let bb: f64 = (0..n).map(|k| b[(i, k)] * b[(j, k)]).sum();
                bb + if i == j { shift * n as f64 } else { 0.0 }
            });
            let a = Mat::<f64>::from_fn(n, n, |i, j| s[(i, j)] / area[i / 3]);
            let a32 = Mat::<f32>::from_fn(n, n, |i, j| a[(i, j)] as f32);
            let f = CoarseFactor::new(a32.clone(), &area, || a32.clone()).unwrap();
            assert_eq!(matches!(f, CoarseFactor::Cholesky { .. }), cholesky);
            let x = Mat::<f64>::from_fn(n, 2, |i, c| ((i + 3 * c) % 5) as f64 - 2.0);
            let r = &a * &x;
            let mut y = Mat::<f32>::from_fn(n, 2, |i, c| r[(i, c)] as f32);
            f.solve_in_place(y.as_mut());
            let y = Mat::<f64>::from_fn(n, 2, |i, c| y[(i, c)] as f64);
            let err = (&y - &x).norm_l2() / x.norm_l2();
            assert!(err < 1e-4, "shift {shift}: relative error {err:e}");
        }
    }
}
