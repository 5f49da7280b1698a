//! The hot loop of every wall-table query: a cell's rows (one per power
//! pair of the local coordinates and roll) summed with separable weights
//! ([`weighted`]), in a block layout ([`blocked`]) that keeps each block's
//! sums in registers.

/// Entries per block of a cell's `D_{pqm}` ([`weighted`]: 6 blocks of 24).
pub(super) const D_BLOCK: usize = 24;
/// Entries per block of a cell's swimmer columns (3 blocks of 28: seven
/// four-wide sums in registers).
pub(super) const COLS_BLOCK: usize = 28;
/// Entries per block of a cell's symmetric rigid data (3 blocks of 7,
/// each entry's four weight sets one four-wide sum).
pub(super) const SYM_BLOCK: usize = 7;

/// Rows of `N` entries (`rows[r N + k]`) laid out block by block,
/// `out[(b R + r) B + l] = rows[r N + b B + l]` for `R` rows: what
/// [`weighted`] reads, each block's rows one contiguous run.
pub(super) fn blocked<const N: usize, const B: usize>(rows: &[f64]) -> Vec<f64> {
    assert!(
        N.is_multiple_of(B) && rows.len().is_multiple_of(N),
        "rows of N entries"
    );
    let r = rows.len() / N;
    let mut out = vec![0.0; rows.len()];
    for (i, row) in rows.chunks_exact(N).enumerate() {
        for (b, block) in row.chunks_exact(B).enumerate() {
            out[(b * r + i) * B..(b * r + i + 1) * B].copy_from_slice(block);
        }
    }
    out
}

/// `out[k][s] = Σ_{pq < 16} Σ_{m < n_χ} outer[pq][s] inner[m][s] A[pq n_χ +
/// m][k]`: the weighted sum of a cell's rows (`16 n_χ` rows `A[r]` of `N`
/// entries, [`super::CellEntry`], laid out in blocks of `B` by [`blocked`]) for `W` sets of separable weights at once
/// (power pair × roll), the hot loop of every table query. Written by
/// hand in blocks of `B` entries whose `B × W` sums stay in registers, so
/// that each datum is read once (the plain row-by-row loop re-read and
/// re-stored the `N` sums at every row), and compiled twice: for the
/// baseline x86-64 (SSE2: separate products and sums) and, chosen at run
/// time when the processor has them, with AVX2 and fused multiply–adds
/// (four doubles per instruction; the baseline target cannot assume
/// them, and no crate fits one loop better than the standard library's
/// feature detection). The fused sums round once per term instead of
/// twice: the two versions agree to rounding, not bit for bit; on one
/// machine the same version always runs. Costs in `docs/guide/brownian.md`
/// (`benches/brownian_wall.rs`).
pub(super) fn weighted<const N: usize, const W: usize, const B: usize>(
    a: &[f64],
    outer: &[[f64; W]; 16],
    inner: &[[f64; W]],
) -> [[f64; W]; N] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the processor has AVX2 and FMA, checked just above.
        return unsafe { weighted_fma::<N, W, B>(a, outer, inner) };
    }
    weighted_in::<N, W, B, false>(a, outer, inner)
}

/// [`weighted`] compiled with AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn weighted_fma<const N: usize, const W: usize, const B: usize>(
    a: &[f64],
    outer: &[[f64; W]; 16],
    inner: &[[f64; W]],
) -> [[f64; W]; N] {
    weighted_in::<N, W, B, true>(a, outer, inner)
}

/// The loop of [`weighted`]; `FUSED`: by `mul_add` (one instruction only
/// where FMA is enabled).
#[inline(always)]
fn weighted_in<const N: usize, const W: usize, const B: usize, const FUSED: bool>(
    a: &[f64],
    outer: &[[f64; W]; 16],
    inner: &[[f64; W]],
) -> [[f64; W]; N] {
    let nr = inner.len();
    assert!(
        N.is_multiple_of(B) && a.len() == 16 * nr * N,
        "cell data shape"
    );
    let mut out = [[0.0; W]; N];
    for (k0, blocks) in (0..N).step_by(B).zip(a.chunks_exact(16 * nr * B)) {
        let mut acc = [[0.0; W]; B];
        for (o, rows) in outer.iter().zip(blocks.chunks_exact(nr * B)) {
            for (row, i) in rows.chunks_exact(B).zip(inner) {
                let w: [f64; W] = std::array::from_fn(|s| o[s] * i[s]);
                let block: &[f64; B] = row.try_into().expect("B entries");
                for (sums, v) in acc.iter_mut().zip(block) {
                    for (x, ws) in sums.iter_mut().zip(&w) {
                        *x = if FUSED {
                            ws.mul_add(*v, *x)
                        } else {
                            *x + ws * v
                        };
                    }
                }
            }
        }
        out[k0..k0 + B].copy_from_slice(&acc);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both compiled loops (the baseline one, which this machine's
    /// processor never runs through [`weighted`], and the fused one)
    /// against the plain triple sum over the row-major rows, on data and
    /// weights of mixed signs and sizes: the same sums in another order,
    /// so they agree to rounding (1e-13 of the sum of the terms' sizes,
    /// far above the ~200 terms' 1e-16 each).
    #[test]
    fn the_blocked_sums_equal_the_plain_sums() {
        const N: usize = 21;
        let nr = 5;
        let mut x = 0.3f64;
        let mut next = || {
            x = (x * 3.7 + 0.11).fract();
            (x - 0.5) * 10f64.powi((x * 6.0) as i32 - 3)
        };
        let rows: Vec<f64> = (0..16 * nr * N).map(|_| next()).collect();
        let outer: [[f64; 2]; 16] = std::array::from_fn(|_| [next(), next()]);
        let inner: Vec<[f64; 2]> = (0..nr).map(|_| [next(), next()]).collect();
        let data = blocked::<N, 7>(&rows);
        let plain = weighted_in::<N, 2, 7, false>(&data, &outer, &inner);
        let fused = weighted_in::<N, 2, 7, true>(&data, &outer, &inner);
        let chosen = weighted::<N, 2, 7>(&data, &outer, &inner);
        for k in 0..N {
            for s in 0..2 {
                let (mut sum, mut size) = (0.0, 0.0);
                for (pq, o) in outer.iter().enumerate() {
                    for (m, i) in inner.iter().enumerate() {
                        let t = o[s] * i[s] * rows[(pq * nr + m) * N + k];
                        sum += t;
                        size += t.abs();
                    }
                }
                for got in [plain[k][s], fused[k][s], chosen[k][s]] {
                    assert!((got - sum).abs() <= 1e-13 * size, "{k} {s}: {got} vs {sum}");
                }
            }
        }
    }
}
