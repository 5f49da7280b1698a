//! Mixed-precision dense solves: the LU in single precision, the answer in
//! double.
//!
//! A dense LU in `f32` costs about half the `f64` one (twice the SIMD lanes;
//! the timings: `docs/numerics/performance-notes.md`). Used as the preconditioner of flexible GMRES on the `f64`
//! operator ([`super::gmres`]), the residual that is driven down is the
//! `f64` one, so the solution is the double-precision solution to the GMRES
//! tolerance, not a single-precision one: GMRES-based iterative refinement
//! (Carson & Higham, *SIAM J. Sci. Comput.* 40, A817, 2018). Each step gains
//! roughly a factor κ(A)·u₃₂ (u₃₂ = 6e-8), so a single-layer system with
//! κ ≈ 10³ reaches 1e-11 in three or four steps.
//!
//! A single-precision factorisation with a tiny pivot (relative to the
//! largest, [`PIVOT_RATIO`]) is refused ([`Error::Singular`]) so that the
//! caller can fall back to the double-precision LU.
//!
//! Two helpers for preconditioners that need not be exact: a randomised
//! low-rank factorisation with a computed error estimate
//! ([`low_rank_rows`]), and a factorisation built for one placement of two
//! rigid parts applied at another, the parts' densities turned
//! ([`Turned`]).

use super::gmres::Preconditioner;
use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, MatMut, MatRef};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

/// Smallest `|u_ii| / max |u_jj|` accepted in a single-precision LU: below
/// it the factors carry too few correct digits to precondition reliably
/// (1e-5 leaves κ(U)·u₃₂ ≲ 1e-2).
pub const PIVOT_RATIO: f32 = 1e-5;

/// Relative residual `‖b − A x‖/‖b‖` of every column that
/// [`solve_dense`] reaches: the double-precision LU's own is ~1e-15, and
/// the answers differ from it by ≲ κ·1e-12 ≈ 1e-9 at worst (κ ≈ 10³ for
/// these single-layer systems).
pub const DENSE_TOL: f64 = 1e-12;

/// GMRES steps [`solve_dense`] allows before it falls back to the
/// double-precision LU (2–4 are typical with the factorisation of the same
/// matrix: each gains κ·u₃₂ ≈ 1e-4).
pub const DENSE_MAX_ITERATIONS: usize = 10;

/// Solve `A X = B` in place (`b` becomes `X`) in mixed precision: `A`
/// rounded to single precision and LU-factored (half the double-precision
/// LU's cost), then flexible GMRES on the double-precision `A`
/// preconditioned by that LU, from its solution, to [`DENSE_TOL`] in
/// every column. When the single-precision LU is refused or GMRES does not
/// converge in [`DENSE_MAX_ITERATIONS`] steps, `A` is LU-factored in double
/// precision in place ([`super::solve_in_place`]). Returns the GMRES steps
/// taken (`None`: the double-precision LU answered).
pub fn solve_dense(a: Mat<f64>, b: &mut Mat<f64>) -> Result<Option<usize>> {
    let a32 = to_f32(a.as_ref());
    solve_dense_with(a, a32, b)
}

/// [`solve_dense`] with the matrix's single-precision copy `a32` already
/// made (e.g. by [`super::assemble_with_single`]).
pub fn solve_dense_with(mut a: Mat<f64>, a32: Mat<f32>, b: &mut Mat<f64>) -> Result<Option<usize>> {
    use super::gmres::{GmresOptions, gmres};
    if let Ok(pre) = Lu32::factor(a32) {
        let mut x = b.clone();
        Preconditioner::solve(&pre, x.as_mut());
        let opts = GmresOptions {
            tol: DENSE_TOL,
            restart: DENSE_MAX_ITERATIONS,
            max_iterations: DENSE_MAX_ITERATIONS,
            trust_estimate: false,
        };
        match gmres(&a, &pre, b.as_ref(), x.as_mut(), &opts) {
            Ok(st) => {
                *b = x;
                return Ok(Some(st.iterations));
            }
            Err(Error::NoConvergence(_) | Error::NonFinite(_)) => {}
            Err(e) => return Err(e),
        }
    }
    super::solve_in_place(&mut a, b)?;
    Ok(None)
}

/// Round a double-precision matrix to single precision (in parallel by columns).
pub fn to_f32(a: MatRef<'_, f64>) -> Mat<f32> {
    let mut out = Mat::<f32>::zeros(a.nrows(), a.ncols());
    round_into(out.as_mut(), a);
    out
}

/// `dst ← src` rounded to single precision (same shape), in parallel by
/// columns.
pub fn round_into(dst: MatMut<'_, f32>, src: MatRef<'_, f64>) {
    assert_eq!((dst.nrows(), dst.ncols()), (src.nrows(), src.ncols()));
    dst.par_col_chunks_mut(1)
        .enumerate()
        .for_each(|(j, mut c)| {
            for i in 0..src.nrows() {
                c[(i, 0)] = src[(i, j)] as f32;
            }
        });
}

/// `dst ← dst − a b` in the precision of the arguments (faer's product at
/// the global parallelism).
pub fn subtract_product<T: faer::traits::ComplexField>(
    dst: MatMut<'_, T>,
    a: MatRef<'_, T>,
    b: MatRef<'_, T>,
) {
    faer::linalg::matmul::matmul(
        dst,
        faer::Accum::Add,
        a,
        b,
        T::from_f64_impl(-1.0),
        crate::parallel::dense(),
    );
    crate::zeroupper();
}

/// An LU with partial pivoting, factored in place, in `f32` or `f64`.
pub struct Lu<T> {
    lu: Mat<T>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
}

/// The single-precision LU of the preconditioners.
pub type Lu32 = Lu<f32>;

impl<T: faer::traits::ComplexField + Copy + Into<f64>> Lu<T> {
    /// Factor `a` in place; refuses ([`Error::Singular`]) a factorisation
    /// whose smallest pivot is not above `pivot_ratio` of the largest.
    pub fn factor_with(mut a: Mat<T>, pivot_ratio: f64) -> Result<Self> {
        let n = a.nrows();
        let par = crate::parallel::dense();
        let mut perm = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        let mut mem = MemBuffer::new(factor::lu_in_place_scratch::<usize, T>(
            n,
            n,
            par,
            Default::default(),
        ));
        factor::lu_in_place(
            a.as_mut(),
            &mut perm,
            &mut perm_inv,
            par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        crate::zeroupper();
        let d = (0..n).map(|i| Into::<f64>::into(a[(i, i)]).abs());
        let (dmin, dmax) = d.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if n > 0 && dmin.partial_cmp(&(pivot_ratio * dmax)) != Some(std::cmp::Ordering::Greater) {
            return Err(Error::Singular(format!(
                "LU has a pivot ratio {:.2e}",
                dmin / dmax
            )));
        }
        Ok(Lu {
            lu: a,
            perm,
            perm_inv,
        })
    }

    /// Order of the matrix.
    pub fn dim(&self) -> usize {
        self.lu.nrows()
    }

    /// `x ← A⁻¹ x` in the factorisation's precision.
    pub fn solve_in_place(&self, x: MatMut<'_, T>) {
        let n = self.lu.nrows();
        // Sequential: the triangular solves of a dozen right-hand sides are
        // bound by reading the factors, and faer's parallel split of them
        // costs more than it gains (measured: docs/numerics/performance-notes.md).
        let par = faer::Par::Seq;
        let mut mem = MemBuffer::new(solve::solve_in_place_scratch::<usize, T>(n, x.ncols(), par));
        let p = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, n);
        let lu = self.lu.as_ref();
        solve::solve_in_place_with_conj(lu, lu, p, faer::Conj::No, x, par, MemStack::new(&mut mem));
        crate::zeroupper();
    }
}

impl Lu<f32> {
    /// Factor in single precision, refusing pivots below [`PIVOT_RATIO`].
    pub fn factor(a: Mat<f32>) -> Result<Self> {
        Self::factor_with(a, PIVOT_RATIO as f64)
    }
}

impl<T> Lu<T> {
    /// The storage of the factors, for reuse.
    pub fn into_matrix(self) -> Mat<T> {
        self.lu
    }
}

impl Lu<f32> {
    /// `x ← A⁻¹ x` for one column, by a column sweep of the factors
    /// ([`sweep`]).
    fn solve_column(&self, x: &mut [f32]) {
        let y: Vec<f32> = self.perm.iter().map(|&p| x[p]).collect();
        x.copy_from_slice(&y);
        sweep(&self.lu, x);
    }
}

/// `x ← U⁻¹ L⁻¹ x` with the unit-lower `L` and upper `U` stored together in
/// `lu` (column-major), column by column: each column of a factor is one
/// contiguous `axpy`, so one pass reads each factor once. Hand-written
/// because faer's triangular solve of a single right-hand side was slower
/// (measured: `docs/numerics/performance-notes.md`); the runs of several right-hand sides stay
/// with faer, whose blocked solve reads the factors once for all of them.
/// AVX2 + FMA when the CPU has them (detected at run time), plain `f32`
/// arithmetic otherwise.
fn sweep(lu: &Mat<f32>, x: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the features the function is compiled for were detected.
            return unsafe { sweep_fma(lu, x) };
        }
    }
    sweep_with(lu, x, |a, l, y| a - l * y);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn sweep_fma(lu: &Mat<f32>, x: &mut [f32]) {
    sweep_with(lu, x, |a, l, y| l.mul_add(-y, a));
}

/// The two sweeps with the update `a ← axpy(a, l, y)` (`a − l y`).
#[inline(always)]
fn sweep_with(lu: &Mat<f32>, x: &mut [f32], axpy: impl Fn(f32, f32, f32) -> f32) {
    let n = x.len();
    for j in 0..n {
        let (head, tail) = x.split_at_mut(j + 1);
        let y = head[j];
        for (a, l) in tail.iter_mut().zip(&lu.col_as_slice(j)[j + 1..]) {
            *a = axpy(*a, *l, y);
        }
    }
    for j in (0..n).rev() {
        let col = lu.col_as_slice(j);
        let (head, tail) = x.split_at_mut(j);
        tail[0] /= col[j];
        let y = tail[0];
        for (a, u) in head.iter_mut().zip(&col[..j]) {
            *a = axpy(*a, *u, y);
        }
    }
}

impl Lu<f64> {
    /// The same factors rounded to single precision (same permutation).
    pub fn rounded(&self) -> Lu<f32> {
        Lu {
            lu: to_f32(self.lu.as_ref()),
            perm: self.perm.clone(),
            perm_inv: self.perm_inv.clone(),
        }
    }
}

impl Preconditioner for Lu32 {
    fn solve(&self, mut x: MatMut<'_, f64>) {
        let mut y = to_f32(x.as_ref());
        if y.ncols() == 1 {
            self.solve_column(y.col_as_slice_mut(0));
        } else {
            self.solve_in_place(y.as_mut());
        }
        for j in 0..x.ncols() {
            for i in 0..x.nrows() {
                x[(i, j)] = y[(i, j)] as f64;
            }
        }
    }
}

/// `a ≈ Q P` with orthonormal `Q` (`m × k`) by a randomised range finder
/// (Halko, Martinsson & Tropp, *SIAM Rev.* 53, 217, 2011, Alg. 4.1), in
/// double precision (in single precision the directions below ~1e-4 of the
/// largest were lost: measured 2.4e-4 against 2e-7 here), returned rounded
/// to single precision. The error is estimated from [`PROBES`] further
/// random vectors (ibid. §4.3: `‖(I − QQᵀ) a ω‖ / ‖a ω‖`); `None` when `k`
/// is not well below the matrix's size or the estimate exceeds `tol`. The
/// test matrix has a fixed seed, so runs repeat exactly.
pub fn low_rank_rows(a: &Mat<f64>, k: usize, tol: f64) -> Option<(Mat<f32>, Mat<f32>)> {
    low_rank_rows_from(a, None, k, tol).map(|(q, p, _)| (q, p))
}

/// Uniform entries in [−1, 1) from a fixed seed (xorshift64*): the test
/// matrices of the range finder, the same in every run.
fn test_matrix(n: usize, k: usize, seed: u64) -> Mat<f64> {
    let mut state = seed;
    Mat::<f64>::from_fn(n, k, |_, _| {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let v = state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        v as f64 / (1u64 << 52) as f64 - 1.0
    })
}

/// [`low_rank_rows`], first trying a basis `q` found before (for a nearby
/// matrix): kept if [`PROBES`] random vectors find its error within `tol`,
/// which saves the range finder's product and QR; otherwise a new one. The
/// basis used is returned (`f64`) with the factors.
pub fn low_rank_rows_from(
    a: &Mat<f64>,
    q: Option<&Mat<f64>>,
    k: usize,
    tol: f64,
) -> Option<(Mat<f32>, Mat<f32>, Mat<f64>)> {
    let (m, n) = (a.nrows(), a.ncols());
    if k >= m.min(n) / 2 {
        return None;
    }
    let par = crate::parallel::dense();
    let mul = |a: MatRef<'_, f64>, b: MatRef<'_, f64>| crate::parallel::product(a, b, par);
    let error = |q: &Mat<f64>, probes: MatRef<'_, f64>| {
        let rest = probes - mul(q.as_ref(), mul(q.transpose(), probes).as_ref());
        crate::zeroupper();
        rest.norm_l2() / probes.norm_l2()
    };
    if let Some(q) = q.filter(|q| q.nrows() == m && q.ncols() == k) {
        let probes = mul(
            a.as_ref(),
            test_matrix(n, PROBES, 0x3c6e_f372_fe94_f82b).as_ref(),
        );
        let err = error(q, probes.as_ref());
        if err.is_finite() && err <= tol {
            let p = mul(q.transpose(), a.as_ref());
            return Some((to_f32(q.as_ref()), to_f32(p.as_ref()), q.clone()));
        }
    }
    let z = mul(
        a.as_ref(),
        test_matrix(n, k + PROBES, 0x9e37_79b9_7f4a_7c15).as_ref(),
    );
    let q = thin_q(z.as_ref().subcols(0, k), par);
    let err = error(&q, z.as_ref().subcols(k, PROBES));
    if !(err.is_finite() && err <= tol) {
        return None;
    }
    let p = mul(q.transpose(), a.as_ref());
    Some((to_f32(q.as_ref()), to_f32(p.as_ref()), q))
}

/// The thin `Q` (`m × k`, orthonormal columns) of the Householder QR of
/// `z` (`m × k`, `m ≥ k`), with the given parallelism (faer's `Qr` reads
/// the process-wide setting).
fn thin_q(z: MatRef<'_, f64>, par: faer::Par) -> Mat<f64> {
    use faer::linalg::householder as hh;
    use faer::linalg::qr::no_pivoting::factor;
    let (m, k) = z.shape();
    let mut qr = z.to_owned();
    let block = factor::recommended_block_size::<f64>(m, k);
    let mut coeff = Mat::<f64>::zeros(block, k);
    let scratch = factor::qr_in_place_scratch::<f64>(m, k, block, par, Default::default());
    factor::qr_in_place(
        qr.as_mut(),
        coeff.as_mut(),
        par,
        MemStack::new(&mut MemBuffer::new(scratch)),
        Default::default(),
    );
    let mut q = Mat::<f64>::identity(m, k);
    let scratch =
        hh::apply_block_householder_sequence_on_the_left_in_place_scratch::<f64>(m, block, k);
    hh::apply_block_householder_sequence_on_the_left_in_place_with_conj(
        qr.as_ref(),
        coeff.as_ref(),
        faer::Conj::No,
        q.as_mut(),
        par,
        MemStack::new(&mut MemBuffer::new(scratch)),
    );
    crate::zeroupper();
    q
}

/// Random vectors that estimate the error of [`low_rank_rows`].
pub const PROBES: usize = 8;

/// A single-precision LU built at another placement, turned to this one:
/// `M⁻¹ = R A₀⁻¹ Rᵀ` with `R` the rotation of each part (body panels first,
/// `nb` of them, then the tail's) from that placement to this one.
pub struct Turned<'a> {
    /// The factorisation at the other placement.
    pub lu: &'a Lu32,
    /// Panels of the first part (3 unknowns each); the rest are the second's.
    pub nb: usize,
    /// Rotation of the first part from that placement to this one.
    pub body: Matrix3<f64>,
    /// Rotation of the second part.
    pub tail: Matrix3<f64>,
}

impl Turned<'_> {
    /// Turn every 3-vector of the first part by `body` and of the second by
    /// `tail` (`transpose`: by their transposes).
    pub fn turn(&self, x: faer::MatMut<'_, f64>, transpose: bool) {
        turn_parts(x, self.nb, &self.body, &self.tail, transpose);
    }
}

/// Turn every 3-vector (rows `3i..3i+3`, every column) of the first `nb`
/// panels by `body` and of the rest by `tail` (`transpose`: by their
/// transposes).
pub fn turn_parts(
    mut x: faer::MatMut<'_, f64>,
    nb: usize,
    body: &Matrix3<f64>,
    tail: &Matrix3<f64>,
    transpose: bool,
) {
    let ns = x.nrows() / 3;
    for c in 0..x.ncols() {
        for i in 0..ns {
            let r = if i < nb { body } else { tail };
            let v = Vector3::new(x[(3 * i, c)], x[(3 * i + 1, c)], x[(3 * i + 2, c)]);
            let w = if transpose { r.tr_mul(&v) } else { r * v };
            for k in 0..3 {
                x[(3 * i + k, c)] = w[k];
            }
        }
    }
}

impl Preconditioner for Turned<'_> {
    fn solve(&self, mut x: faer::MatMut<'_, f64>) {
        self.turn(x.as_mut(), true);
        Preconditioner::solve(self.lu, x.as_mut());
        self.turn(x.as_mut(), false);
    }
}

#[cfg(test)]
mod tests {
    use super::super::gmres::{GmresOptions, gmres};
    use super::*;

    /// A non-symmetric, moderately conditioned matrix (a smooth kernel plus
    /// a varying diagonal), like a collocation matrix.
    fn matrix(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            let d = (i as f64 - j as f64) / n as f64;
            let diag = if i == j {
                1.0 + 0.5 * (i as f64 * 0.37).sin()
            } else {
                0.0
            };
            diag + 0.8 / (1.0 + 40.0 * d * d) * (1.0 + 0.3 * d)
        })
    }

    #[test]
    fn refinement_reaches_double_precision_accuracy() {
        let n = 300;
        let a = matrix(n);
        let xs = Mat::from_fn(n, 4, |i, c| ((i * (c + 2)) as f64 * 0.05).cos());
        let b = &a * &xs;
        let pre = Lu32::factor(to_f32(a.as_ref())).unwrap();
        // The single-precision solve alone is good to ~κ·6e-8 only.
        let mut x32 = b.clone();
        pre.solve(x32.as_mut());
        let err32 = (&x32 - &xs).norm_l2() / xs.norm_l2();
        assert!(err32 > 1e-10 && err32 < 1e-4, "single {err32:e}");
        let mut x = Mat::<f64>::zeros(n, 4);
        let opts = GmresOptions {
            tol: 1e-13,
            restart: 20,
            max_iterations: 20,
            trust_estimate: false,
        };
        let st = gmres(&a, &pre, b.as_ref(), x.as_mut(), &opts).unwrap();
        // Error ≤ κ(A) × residual; κ of this matrix is O(10), so 1e-11 is
        // two orders above the bar's source and far below the f32 error.
        let err = (&x - &xs).norm_l2() / xs.norm_l2();
        assert!(err < 1e-11, "refined {err:e}");
        assert!(st.iterations <= 6, "{} iterations", st.iterations);
    }

    /// The mixed dense solve against the double-precision LU: the same
    /// answer to κ·DENSE_TOL (κ of this matrix is O(10): bar 1e-10), in a
    /// few GMRES steps; a matrix whose single-precision LU is refused (pivot
    /// ratio 1e-7 < PIVOT_RATIO, fine in double precision) is solved by the
    /// double-precision LU instead, exactly as `solve_in_place` does.
    #[test]
    fn the_mixed_dense_solve_gives_the_double_precision_lu_answer() {
        let n = 240;
        let a = matrix(n);
        let b = Mat::from_fn(n, 3, |i, c| ((i + 7 * c) as f64 * 0.11).sin());
        let mut x = b.clone();
        let steps = solve_dense(a.clone(), &mut x).unwrap();
        let mut lu = a.clone();
        let mut y = b.clone();
        crate::hydro::bem::solve_in_place(&mut lu, &mut y).unwrap();
        let d = (&x - &y).norm_l2() / y.norm_l2();
        assert!(d < 1e-10, "{d:e}");
        let steps = steps.expect("the single-precision LU is accepted");
        assert!((1..=4).contains(&steps), "{steps} steps");
        // Refused in single precision: the double-precision LU answers.
        let mut g = Mat::<f64>::identity(n, n);
        g[(n - 1, n - 1)] = 1e-7;
        g[(0, n - 1)] = 0.5;
        let mut x = b.clone();
        assert_eq!(solve_dense(g.clone(), &mut x).unwrap(), None);
        let mut y = b.clone();
        crate::hydro::bem::solve_in_place(&mut g, &mut y).unwrap();
        assert_eq!(x, y);
    }

    /// The one-column sweep against faer's solve of the same factors: equal
    /// to single-precision rounding (κ·u₃₂, κ = O(10) here: bar 1e-5).
    #[test]
    fn the_one_column_sweep_equals_the_blocked_solve() {
        let n = 300;
        let lu = Lu32::factor(to_f32(matrix(n).as_ref())).unwrap();
        let b = Mat::<f32>::from_fn(n, 1, |i, _| (i as f32 * 0.3).cos());
        let mut x = b.clone();
        lu.solve_in_place(x.as_mut());
        let mut y = b.clone();
        lu.solve_column(y.col_as_slice_mut(0));
        let d = (0..n)
            .map(|i| (x[(i, 0)] - y[(i, 0)]).abs())
            .fold(0.0f32, f32::max);
        let s = (0..n).map(|i| x[(i, 0)].abs()).fold(0.0f32, f32::max);
        assert!(d <= 1e-5 * s, "{d:e} of {s:e}");
        // And it solves: A y ≈ b to the same bar.
        let a = matrix(n);
        let r = (0..n)
            .map(|i| {
                let ay: f64 = (0..n).map(|j| a[(i, j)] * y[(j, 0)] as f64).sum();
                (ay - b[(i, 0)] as f64).abs()
            })
            .fold(0.0, f64::max);
        assert!(r <= 1e-5, "{r:e}");
    }

    #[test]
    fn a_singular_matrix_is_refused() {
        let mut a = matrix(50);
        for j in 0..50 {
            let v = a[(0, j)];
            a[(1, j)] = v;
        }
        assert!(matches!(
            Lu32::factor(to_f32(a.as_ref())),
            Err(Error::Singular(_))
        ));
    }

    #[test]
    fn low_rank_rows_finds_an_exact_low_rank_and_refuses_too_small_a_rank() {
        // Rank 7 exactly: (40 × 7)(7 × 90).
        let u = Mat::from_fn(40, 7, |i, j| ((i * (j + 3)) as f64 * 0.13).sin());
        let v = Mat::from_fn(7, 90, |i, j| ((j * (i + 1)) as f64 * 0.07).cos());
        let a = &u * &v;
        let (q, p) = low_rank_rows(&a, 12, 1e-6).expect("rank 7 within 12");
        let back = Mat::from_fn(40, 90, |i, j| {
            (0..12)
                .map(|k| q[(i, k)] as f64 * p[(k, j)] as f64)
                .sum::<f64>()
        });
        // Rounded to f32 on return: 1e-6 relative is the rounding's scale.
        let err = (&back - &a).norm_l2() / a.norm_l2();
        assert!(err < 1e-6, "{err:e}");
        // Rank 4 cannot hold a rank-7 matrix to 1e-6.
        assert!(low_rank_rows(&a, 4, 1e-6).is_none());
        // A rank at half the size or more is no saving: refused.
        assert!(low_rank_rows(&a, 20, 1e-6).is_none());
    }

    #[test]
    fn a_kept_basis_is_reused_only_while_it_holds_the_range() {
        let u = Mat::from_fn(40, 7, |i, j| ((i * (j + 3)) as f64 * 0.13).sin());
        let v = Mat::from_fn(7, 90, |i, j| ((j * (i + 1)) as f64 * 0.07).cos());
        let a = &u * &v;
        let (_, _, q) = low_rank_rows_from(&a, None, 12, 1e-6).unwrap();
        // The same matrix scaled: the kept basis is returned as it was.
        let a2 = &a * faer::Scale(3.0);
        let (_, p, q2) = low_rank_rows_from(&a2, Some(&q), 12, 1e-6).unwrap();
        assert_eq!(q2, q);
        let back = &q * Mat::from_fn(12, 90, |i, j| p[(i, j)] as f64);
        assert!((&back - &a2).norm_l2() / a2.norm_l2() < 1e-6);
        // A basis of another range is refused and a new one found.
        let w = Mat::from_fn(40, 7, |i, j| ((i * (j + 5)) as f64 * 0.29).cos());
        let b = &w * &v;
        let (_, p, q3) = low_rank_rows_from(&b, Some(&q), 12, 1e-6).unwrap();
        assert!(q3 != q);
        let back = &q3 * Mat::from_fn(12, 90, |i, j| p[(i, j)] as f64);
        assert!((&back - &b).norm_l2() / b.norm_l2() < 1e-6);
    }

    #[test]
    fn a_turned_factorisation_inverts_the_turned_system() {
        // Two parts of 5 and 4 panels; the new system is the old one with
        // each part's densities and velocities turned: A₁ = R A₀ Rᵀ.
        let (nb, n) = (5, 9);
        let a0 = matrix(3 * n);
        let rb = *nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 1.1).matrix();
        let rt = *nalgebra::Rotation3::from_euler_angles(-0.7, 0.4, 0.2).matrix();
        let rot = |i: usize| if i < nb { rb } else { rt };
        let a1 = Mat::from_fn(3 * n, 3 * n, |i, j| {
            let (pi, pj) = (i / 3, j / 3);
            let block = Matrix3::from_fn(|r, c| a0[(3 * pi + r, 3 * pj + c)]);
            (rot(pi) * block * rot(pj).transpose())[(i % 3, j % 3)]
        });
        let lu = Lu32::factor(to_f32(a0.as_ref())).unwrap();
        let m = Turned {
            lu: &lu,
            nb,
            body: rb,
            tail: rt,
        };
        let xs = Mat::from_fn(3 * n, 2, |i, c| ((i + 5 * c) as f64 * 0.3).cos());
        let mut x = &a1 * &xs;
        m.solve(x.as_mut());
        // Exact up to the single-precision LU (κ of this matrix is O(10)).
        let err = (&x - &xs).norm_l2() / xs.norm_l2();
        assert!(err < 1e-5, "{err:e}");
        // Not turned, the same factorisation is a poor inverse of A₁.
        let mut y = &a1 * &xs;
        lu.solve(y.as_mut());
        assert!((&y - &xs).norm_l2() / xs.norm_l2() > 1e-2);
    }
}
