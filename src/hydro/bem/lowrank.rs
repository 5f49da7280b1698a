//! Low-rank blocks of the H-matrix ([`super::hmatrix`]): their cross
//! approximation ([`aca`]), and its recompression to the minimal rank at a
//! tolerance ([`recompress`]) — the cross approximation builds its terms
//! one pivot at a time, not orthogonal, so its rank is not minimal.

use faer::Mat;
use nalgebra::Matrix3;

/// The cross approximation's rank is not minimal (its terms are not
/// orthogonal): orthogonalise both factors, SVD the small core, truncate
/// where the dropped singular values' root sum of squares falls below `tol`
/// times the whole (Bebendorf 2008, §2.6).
///
/// The orthogonalisation goes through the Gram matrices: `UᵀU = E Λ Eᵀ`
/// gives `U = Q R` with `Q = U E Λ^{−1/2}`, `R = Λ^{1/2} Eᵀ` (likewise for
/// `V`): GEMMs on the tall factors instead of Householder QRs, and `Q` is
/// never formed (`U' = U (B W Σ)`). Squaring the condition number costs
/// accuracy only below `√ε ≈ 1e-8` of the largest singular value, far
/// under the truncation tolerance (1e-4); directions with eigenvalues
/// below 1e-14 of the largest are dropped as null. The same `Q R` comes
/// cheaper from a Cholesky factor of the Jacobi-scaled Gram matrix, used
/// first; the eigen-decomposition decides only when that matrix is
/// nearly singular.
pub fn recompress(u: Mat<f64>, v: Mat<f64>, tol: f64) -> (Mat<f64>, Mat<f64>) {
    let k = u.ncols();
    if k <= 3 || u.nrows() < k || v.nrows() < k {
        return (u, v);
    }
    let seq = faer::Par::Seq;
    // The Gram matrix XᵀX of a factor (symmetrised), for nalgebra.
    let gram = |x: &Mat<f64>| -> nalgebra::DMatrix<f64> {
        let mut g = Mat::<f64>::zeros(k, k);
        faer::linalg::matmul::matmul(
            g.as_mut(),
            faer::Accum::Replace,
            x.transpose(),
            x.as_ref(),
            1.0,
            seq,
        );
        // faer's AVX kernels just ran on this thread: clear the upper
        // register state before nalgebra's baseline-SSE code (see
        // [`crate::zeroupper`]).
        crate::zeroupper();
        nalgebra::DMatrix::from_fn(k, k, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]))
    };
    // Q-basis of a factor: (B = E_kept Λ_kept^{−1/2}, R = Λ^{1/2} Eᵀ) with Q = X B.
    // The k × k eigen- and singular-value problems (k ≤ 93 here) go to
    // nalgebra, whose small decompositions cost less than faer's set-up:
    // measured on the minicell, the H-matrix build with recompression took
    // 1.4 s with faer's, 1.0 s with nalgebra's (0.8 s without recompression).
    let eigen = |g: nalgebra::DMatrix<f64>| -> Option<(Mat<f64>, Mat<f64>)> {
        let eig = nalgebra::SymmetricEigen::try_new(g, 1e-15, 200)?;
        let (lam, e) = (&eig.eigenvalues, &eig.eigenvectors);
        let top = lam.iter().copied().fold(0.0, f64::max);
        let keep: Vec<usize> = (0..k).filter(|&i| lam[i] > 1e-14 * top).collect();
        let b = Mat::from_fn(k, keep.len(), |i, j| e[(i, keep[j])] / lam[keep[j]].sqrt());
        let r = Mat::from_fn(keep.len(), k, |i, j| e[(j, keep[i])] * lam[keep[i]].sqrt());
        Some((b, r))
    };
    // The same basis through a Cholesky factor of the Jacobi-scaled Gram
    // matrix, `D⁻¹ XᵀX D⁻¹ = L Lᵀ` with `D = diag(‖xᵢ‖)`: `R = Lᵀ D`,
    // `B = R⁻¹`, a k³/3 factorisation in place of the k × k eigenproblem
    // (E. coli minicell, H-matrix build in interleaved runs: 1.07–1.21 →
    // 0.88–0.95 s; 51 of its 14,122 bases fell back to the eigenproblem).
    // When the scaled Gram matrix is close to singular (a pivot below
    // 1e-8: terms that nearly repeat one another, whose orthogonalisation
    // would lose more than 8 digits) the eigen-decomposition decides which
    // directions are null.
    let cholesky = |g: &nalgebra::DMatrix<f64>| -> Option<(Mat<f64>, Mat<f64>)> {
        let d: Vec<f64> = (0..k).map(|i| g[(i, i)].sqrt()).collect();
        if d.iter().any(|&v| !(v > 0.0 && v.is_finite())) {
            return None;
        }
        let sn = nalgebra::DMatrix::from_fn(k, k, |i, j| g[(i, j)] / (d[i] * d[j]));
        let l = nalgebra::Cholesky::new(sn)?.unpack();
        if (0..k).any(|i| !l[(i, i)].is_finite() || l[(i, i)] * l[(i, i)] < 1e-8) {
            return None;
        }
        let li = l.solve_lower_triangular(&nalgebra::DMatrix::identity(k, k))?;
        let b = Mat::from_fn(k, k, |i, j| li[(j, i)] / d[i]);
        let r = Mat::from_fn(k, k, |i, j| l[(j, i)] * d[j]);
        Some((b, r))
    };
    let basis = |x: &Mat<f64>| {
        let g = gram(x);
        cholesky(&g).or_else(|| eigen(g))
    };
    let (Some((bu, ru)), Some((bv, rv))) = (basis(&u), basis(&v)) else {
        return (u, v);
    };
    let core = &ru * rv.transpose();
    let (s, w, z) = {
        crate::zeroupper();
        let cn = nalgebra::DMatrix::from_fn(core.nrows(), core.ncols(), |i, j| core[(i, j)]);
        let Some(svd) = nalgebra::SVD::try_new(cn, true, true, 1e-15, 200) else {
            return (u, v);
        };
        let (Some(su), Some(svt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
            return (u, v);
        };
        // nalgebra does not sort the singular values: order them.
        let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        let s: Vec<f64> = order.iter().map(|&i| svd.singular_values[i]).collect();
        let w = Mat::from_fn(su.nrows(), s.len(), |i, q| su[(i, order[q])]);
        let z = Mat::from_fn(svt.ncols(), s.len(), |j, q| svt[(order[q], j)]);
        (s, w, z)
    };
    let m = s.len();
    let total: f64 = s.iter().map(|v| v * v).sum();
    let mut tail = 0.0;
    let mut r = m;
    while r > 1 {
        let t = tail + s[r - 1] * s[r - 1];
        if t > tol * tol * total {
            break;
        }
        tail = t;
        r -= 1;
    }
    if r >= k {
        return (u, v);
    }
    let ws = Mat::from_fn(w.nrows(), r, |i, q| w[(i, q)] * s[q]);
    let z = z.get(.., ..r).to_owned();
    // U' = U (B_u W Σ), V' = V (B_v Z): small products first.
    let cu = &bu * &ws;
    let cv = &bv * &z;
    let mut nu = Mat::<f64>::zeros(u.nrows(), r);
    let mut nv = Mat::<f64>::zeros(v.nrows(), r);
    faer::linalg::matmul::matmul(
        nu.as_mut(),
        faer::Accum::Replace,
        u.as_ref(),
        cu.as_ref(),
        1.0,
        seq,
    );
    faer::linalg::matmul::matmul(
        nv.as_mut(),
        faer::Accum::Replace,
        v.as_ref(),
        cv.as_ref(),
        1.0,
        seq,
    );
    crate::zeroupper();
    (nu, nv)
}

/// A residual strip of the cross approximation: `dst` (`3 len × 3`) ←
/// the 3×3 blocks `entry(l)` stacked, minus the terms so far `x yᵀ` (`x`:
/// their factor along the strip, `y`: the other factor's three rows at the
/// pivot; no terms yet when they have no columns).
fn residual_strip(
    dst: &mut Mat<f64>,
    entry: impl Fn(usize) -> Matrix3<f64>,
    x: faer::MatRef<'_, f64>,
    y: faer::MatRef<'_, f64>,
) {
    for l in 0..dst.nrows() / 3 {
        let e = entry(l);
        for p in 0..3 {
            for q in 0..3 {
                dst[(3 * l + p, q)] = e[(p, q)];
            }
        }
    }
    if x.ncols() > 0 {
        faer::linalg::matmul::matmul(
            dst.as_mut(),
            faer::Accum::Add,
            x,
            y.transpose(),
            -1.0,
            faer::Par::Seq,
        );
    }
}

/// Cross approximation of an `m × n` array of 3×3 blocks, `block(i, j)`
/// the velocity at target panel `i` due to source panel `j` (an admissible
/// block of [`super::hmatrix`]), to a relative accuracy `tol`, recompressed
/// ([`recompress`]) when `recompress_ranks`: `Some((U, V))` with the block
/// `≈ U Vᵀ`, `None` when it would not pay (dense is then cheaper).
///
/// Partially pivoted ACA (Bebendorf 2008, §3.4) with 3×3 pivots: each step
/// takes the residual rows of one target panel, the residual columns of the
/// source panel where those rows are largest, and adds the (up to three)
/// terms of their pivot block's SVD. The terms are kept as the columns of
/// two contiguous factors so that every residual is one matrix product
/// (faer) instead of a loop over the terms: E. coli minicell, 8,082
/// admissible blocks: 1.8 → 0.66 thread-seconds, the same ranks.
pub fn aca(
    block: impl Fn(usize, usize) -> Matrix3<f64>,
    m: usize,
    n: usize,
    tol: f64,
    recompress_ranks: bool,
) -> Option<(Mat<f64>, Mat<f64>)> {
    use faer::linalg::matmul::matmul;
    use faer::{Accum, Par};
    let (mr, nc) = (3 * m, 3 * n);
    // Dearer than dense beyond this rank.
    let max_rank = (mr * nc) / (mr + nc);
    // Terms so far: the first `rank` columns of `uf` (length mr) and `vf`
    // (length nc); the storage grows as terms come (a step adds at most 3,
    // and the rank never passes max_rank + 3).
    let mut cap = (max_rank + 3).min(24);
    let mut uf = Mat::<f64>::zeros(mr, cap);
    let mut vf = Mat::<f64>::zeros(nc, cap);
    let mut rank = 0usize;
    let mut used = vec![false; m];
    let mut norm2 = 0.0f64;
    let mut pivot = 0usize;
    // Residual rows of the pivot panel, transposed (nc × 3), and residual
    // columns of the chosen source panel (mr × 3).
    let mut r = Mat::<f64>::zeros(nc, 3);
    let mut cm = Mat::<f64>::zeros(mr, 3);
    let mut dots = Mat::<f64>::zeros(max_rank + 3, 2);
    loop {
        used[pivot] = true;
        // R = (the pivot panel's rows)ᵀ − V U[pivot rows]ᵀ.
        residual_strip(
            &mut r,
            |j| block(pivot, j).transpose(),
            vf.get(.., ..rank),
            uf.get(3 * pivot..3 * pivot + 3, ..rank),
        );
        // Source panel where the residual rows are largest.
        let (jbest, best) = (0..n)
            .map(|j| {
                let mut s = 0.0;
                for c in 0..3 {
                    for a in 0..3 {
                        s += r[(3 * j + c, a)] * r[(3 * j + c, a)];
                    }
                }
                (j, s)
            })
            .fold((0, -1.0), |a, b| if b.1 > a.1 { b } else { a });
        let next_unused = |used: &[bool]| used.iter().position(|u| !u);
        if best <= 0.0 || !best.is_finite() {
            // These rows are already reproduced; try a row not yet seen.
            match next_unused(&used) {
                Some(p) if rank < max_rank => {
                    pivot = p;
                    continue;
                }
                _ => break,
            }
        }
        // Residual columns of that panel.
        // C = (the source panel's columns) − U V[source columns]ᵀ.
        residual_strip(
            &mut cm,
            |i| block(i, jbest),
            uf.get(.., ..rank),
            vf.get(3 * jbest..3 * jbest + 3, ..rank),
        );
        // Pivot block P = R[:, jbest] (3×3), P = W Σ Zᵀ.
        let mut p = Matrix3::zeros();
        for a in 0..3 {
            for c in 0..3 {
                p[(a, c)] = r[(3 * jbest + c, a)];
            }
        }
        crate::zeroupper();
        let svd = p.svd(true, true);
        let (w, zt) = (svd.u.unwrap(), svd.v_t.unwrap());
        let smax = svd.singular_values.max();
        let mut added = 0;
        let mut term2 = 0.0;
        let first = rank;
        for q in 0..3 {
            let s = svd.singular_values[q];
            if s <= 1e-12 * smax || s <= 0.0 {
                continue;
            }
            if rank == cap {
                cap = (2 * cap).min(max_rank + 3);
                uf.resize_with(mr, cap, |_, _| 0.0);
                vf.resize_with(nc, cap, |_, _| 0.0);
            }
            // u = C z_q / s, v = R w_q.
            for i in 0..mr {
                uf[(i, rank)] = (0..3).map(|c| cm[(i, c)] * zt[(q, c)]).sum::<f64>() / s;
            }
            for j in 0..nc {
                vf[(j, rank)] = (0..3).map(|a| r[(j, a)] * w[(a, q)]).sum::<f64>();
            }
            let (nu, nv) = (
                uf.col(rank).squared_norm_l2(),
                vf.col(rank).squared_norm_l2(),
            );
            // ‖S + u vᵀ‖² = ‖S‖² + 2 Σ (uᵢᵀu)(vᵢᵀv) + ‖u‖²‖v‖².
            let cross = if rank > 0 {
                matmul(
                    dots.get_mut(..rank, 0).as_mat_mut(),
                    Accum::Replace,
                    uf.get(.., ..rank).transpose(),
                    uf.get(.., rank..rank + 1),
                    1.0,
                    Par::Seq,
                );
                matmul(
                    dots.get_mut(..rank, 1).as_mat_mut(),
                    Accum::Replace,
                    vf.get(.., ..rank).transpose(),
                    vf.get(.., rank..rank + 1),
                    1.0,
                    Par::Seq,
                );
                (0..rank).map(|i| dots[(i, 0)] * dots[(i, 1)]).sum::<f64>()
            } else {
                0.0
            };
            norm2 += 2.0 * cross + nu * nv;
            term2 += nu * nv;
            rank += 1;
            added += 1;
        }
        if rank > max_rank {
            return None;
        }
        if added == 0 || term2.sqrt() <= tol * norm2.max(0.0).sqrt() {
            break;
        }
        // Next pivot: the unused panel row where the new columns are largest.
        let next = (0..m)
            .filter(|i| !used[*i])
            .map(|i| {
                let mut s = 0.0;
                for q in first..rank {
                    for a in 0..3 {
                        s += uf[(3 * i + a, q)] * uf[(3 * i + a, q)];
                    }
                }
                (i, s)
            })
            .fold((usize::MAX, -1.0), |a, b| if b.1 > a.1 { b } else { a });
        if next.0 == usize::MAX {
            break;
        }
        pivot = next.0;
    }
    let u = uf.get(.., ..rank).to_owned();
    let v = vf.get(.., ..rank).to_owned();
    Some(if recompress_ranks {
        recompress(u, v, tol)
    } else {
        (u, v)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Recompression keeps the block and finds its true rank: a rank-4
    /// block written with 12 redundant terms comes back with 4, the same
    /// product to round-off (1e-12 of its norm; Gram-matrix
    /// orthogonalisation loses digits only below 1e-8 of the largest
    /// singular value, none here), and a tolerance of 1e-3 drops a term
    /// of relative size 1e-4.
    #[test]
    fn recompression_finds_the_rank_and_keeps_the_block() {
        let (m, n, k, t) = (90, 70, 12, 4);
        // Columns of different frequencies: independent (rank t).
        let a = Mat::<f64>::from_fn(m, t, |i, j| (0.37 * ((j + 1) * i) as f64 + j as f64).sin());
        let b = Mat::<f64>::from_fn(n, t, |i, j| (0.23 * ((j + 2) * i) as f64 - j as f64).cos());
        let c = Mat::<f64>::from_fn(t, k, |i, j| (0.91 * ((i + 1) * (j + 1)) as f64).sin());
        let d = Mat::<f64>::from_fn(t, k, |i, j| (0.53 * ((i + 1) * (j + 2)) as f64).cos());
        let (u, v) = (&a * &c, &b * &d);
        let full = &u * v.transpose();
        let (u2, v2) = recompress(u, v, 1e-10);
        assert_eq!(u2.ncols(), t);
        let err = (&u2 * v2.transpose() - &full).norm_l2() / full.norm_l2();
        assert!(err < 1e-12, "{err}");
        // A small extra term is dropped at a looser tolerance.
        let extra = Mat::<f64>::from_fn(m, 1, |i, _| (i as f64 * 1.3).sin());
        let extra_v = Mat::<f64>::from_fn(n, 1, |i, _| (i as f64 * 0.7).cos());
        let scale = 1e-4 * full.norm_l2() / (&extra * extra_v.transpose()).norm_l2();
        let mut u3 = Mat::<f64>::zeros(m, t + 1);
        let mut v3 = Mat::<f64>::zeros(n, t + 1);
        for i in 0..m {
            for j in 0..t {
                u3[(i, j)] = a[(i, j)];
            }
            u3[(i, t)] = extra[(i, 0)] * scale;
        }
        for i in 0..n {
            for j in 0..t {
                v3[(i, j)] = b[(i, j)];
            }
            v3[(i, t)] = extra_v[(i, 0)];
        }
        let (u4, _) = recompress(u3, v3, 1e-3);
        assert_eq!(u4.ncols(), t);
    }

    /// The Cholesky route (independent terms: the Jacobi-scaled Gram
    /// matrices are well conditioned whatever the terms' sizes) truncates
    /// correctly: 8 independent terms, two of them 1e-9 of the others,
    /// come back as 6 at a tolerance of 1e-6, and the product moves by the
    /// dropped terms only (their size, 1e-9 relative, within a factor 3 for
    /// the overlap of the terms and round-off).
    #[test]
    fn recompression_by_cholesky_drops_only_the_small_terms() {
        let (m, n, k) = (120, 80, 8);
        let scale = |j: usize| if j >= 6 { 1e-9 } else { 1.0 };
        let u = Mat::<f64>::from_fn(m, k, |i, j| {
            scale(j) * (0.31 * ((j + 1) * i) as f64 + 0.5 * j as f64).sin()
        });
        let v = Mat::<f64>::from_fn(n, k, |i, j| (0.17 * ((j + 3) * i) as f64 - j as f64).cos());
        let full = &u * v.transpose();
        let (u2, v2) = recompress(u.clone(), v.clone(), 1e-6);
        assert_eq!(u2.ncols(), 6);
        let err = (&u2 * v2.transpose() - &full).norm_l2() / full.norm_l2();
        assert!(err > 1e-11 && err < 3e-9, "{err}");
        // At a tolerance under the small terms, nothing is dropped.
        let (u3, _) = recompress(u, v, 1e-12);
        assert_eq!(u3.ncols(), k);
    }
}
