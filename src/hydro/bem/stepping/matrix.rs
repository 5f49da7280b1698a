//! The swimmer's own single-layer matrix `A_ss` at one placement, kept in
//! parts where it can be: with a kernel invariant under rigid motions (free
//! space, the channel's Oseen tensor) the body's and the tail's own blocks
//! are the reference blocks turned (`G(Qd) = Q G(d) Qᵀ`), so only the
//! body–tail blocks are stored per placement and the own blocks are applied
//! as `Q (A₀ (Qᵀ x))` — no turned copy is written. Above a plane wall the
//! whole matrix is assembled ([`SwimmerMatrix::Full`]).

use crate::hydro::bem::mixed::round_into;
use faer::{Accum, Mat, MatMut, MatRef};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

/// `A_ss` of one placement (one per solve, moved, never copied: the size
/// difference of the variants costs nothing).
#[allow(clippy::large_enum_variant)]
pub(super) enum SwimmerMatrix<'a> {
    /// Assembled whole.
    Full(Mat<f64>),
    /// The own blocks as references turned by the parts' rotations, the
    /// body–tail blocks assembled (`nb3` body unknowns first).
    Parts {
        own: &'a [Mat<f64>; 2],
        q: Matrix3<f64>,
        qt: Matrix3<f64>,
        bt: Mat<f64>,
        tb: Mat<f64>,
    },
}

impl SwimmerMatrix<'_> {
    /// Order of the matrix.
    pub(super) fn dim(&self) -> usize {
        match self {
            SwimmerMatrix::Full(s) => s.nrows(),
            SwimmerMatrix::Parts { bt, tb, .. } => bt.nrows() + tb.nrows(),
        }
    }

    /// The whole matrix in double precision (the LU fallback).
    pub(super) fn full(self) -> Mat<f64> {
        match self {
            SwimmerMatrix::Full(s) => s,
            SwimmerMatrix::Parts { own, q, qt, bt, tb } => {
                let (nb3, n) = (bt.nrows(), bt.nrows() + tb.nrows());
                let mut s = Mat::<f64>::zeros(n, n);
                turned_into(s.as_mut().submatrix_mut(0, 0, nb3, nb3), &own[0], &q, |v| v);
                turned_into(
                    s.as_mut().submatrix_mut(nb3, nb3, n - nb3, n - nb3),
                    &own[1],
                    &qt,
                    |v| v,
                );
                s.as_mut()
                    .submatrix_mut(0, nb3, nb3, n - nb3)
                    .copy_from(&bt);
                s.as_mut()
                    .submatrix_mut(nb3, 0, n - nb3, nb3)
                    .copy_from(&tb);
                s
            }
        }
    }

    /// The whole matrix rounded to single precision (the preconditioners),
    /// written into `spare` when it has the right shape (every entry is
    /// overwritten).
    pub(super) fn to_f32_in(&self, spare: Option<Mat<f32>>) -> Mat<f32> {
        let n = self.dim();
        let mut s = match spare {
            Some(m) if (m.nrows(), m.ncols()) == (n, n) => m,
            _ => Mat::<f32>::zeros(n, n),
        };
        match self {
            SwimmerMatrix::Full(a) => round_into(s.as_mut(), a.as_ref()),
            SwimmerMatrix::Parts { own, q, qt, bt, tb } => {
                let nb3 = bt.nrows();
                let r = |v: f64| v as f32;
                turned_into(s.as_mut().submatrix_mut(0, 0, nb3, nb3), &own[0], q, r);
                turned_into(
                    s.as_mut().submatrix_mut(nb3, nb3, n - nb3, n - nb3),
                    &own[1],
                    qt,
                    r,
                );
                round_into(s.as_mut().submatrix_mut(0, nb3, nb3, n - nb3), bt.as_ref());
                round_into(s.as_mut().submatrix_mut(nb3, 0, n - nb3, nb3), tb.as_ref());
            }
        }
        s
    }

    /// `y ← A_ss x` in double precision.
    pub(super) fn apply(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let par = crate::parallel::dense();
        let mm = |dst: MatMut<'_, f64>, acc: Accum, a: MatRef<'_, f64>, b: MatRef<'_, f64>| {
            faer::linalg::matmul::matmul(dst, acc, a, b, 1.0, par)
        };
        match self {
            SwimmerMatrix::Full(s) => mm(y.as_mut(), Accum::Replace, s.as_ref(), x),
            SwimmerMatrix::Parts { own, q, qt, bt, tb } => {
                let nb3 = bt.nrows();
                let (xb, xt) = x.split_at_row(nb3);
                for (k, (rot, xp)) in [(q, xb), (qt, xt)].into_iter().enumerate() {
                    // Q (A₀ (Qᵀ x)) for the part's own block.
                    let mut u = xp.to_owned();
                    turn_vectors(u.as_mut(), &rot.transpose());
                    let (r0, rows) = if k == 0 { (0, nb3) } else { (nb3, tb.nrows()) };
                    let mut yp = y.as_mut().subrows_mut(r0, rows);
                    mm(yp.as_mut(), Accum::Replace, own[k].as_ref(), u.as_ref());
                    turn_vectors(yp.as_mut(), rot);
                }
                let (yb, yt) = y.as_mut().split_at_row_mut(nb3);
                mm(yb, Accum::Add, bt.as_ref(), xt);
                mm(yt, Accum::Add, tb.as_ref(), xb);
            }
        }
        crate::zeroupper();
    }
}

/// Every 3-vector (rows `3i..3i+3`) of every column turned by `q`.
fn turn_vectors(mut x: MatMut<'_, f64>, q: &Matrix3<f64>) {
    for c in 0..x.ncols() {
        for i in 0..x.nrows() / 3 {
            let v = q * Vector3::new(x[(3 * i, c)], x[(3 * i + 1, c)], x[(3 * i + 2, c)]);
            for k in 0..3 {
                x[(3 * i + k, c)] = v[k];
            }
        }
    }
}

/// `dst[i, j] = round(Q src[i, j] Qᵀ)` for every 3×3 block (a part's own
/// block moved rigidly by the rotation `Q`), in parallel by block columns.
pub(super) fn turned_into<T: Copy + Send + Sync + 'static>(
    dst: MatMut<'_, T>,
    src: &Mat<f64>,
    q: &Matrix3<f64>,
    round: impl Fn(f64) -> T + Sync,
) {
    let n = src.nrows() / 3;
    dst.par_col_chunks_mut(3)
        .enumerate()
        .for_each(|(j, mut cols)| {
            crate::zeroupper();
            for i in 0..n {
                let m = Matrix3::from_fn(|r, c| src[(3 * i + r, 3 * j + c)]);
                let t = q * m * q.transpose();
                for r in 0..3 {
                    for c in 0..3 {
                        cols[(3 * i + r, c)] = round(t[(r, c)]);
                    }
                }
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parts_act_as_the_whole_matrix() {
        // Body of 4 panels, tail of 5: arbitrary own and coupling blocks.
        let (nb3, nt3) = (12, 15);
        let f = |i: usize, j: usize, s: f64| ((i * 7 + j * 3) as f64 * s).sin();
        let own = [
            Mat::from_fn(nb3, nb3, |i, j| f(i, j, 0.11)),
            Mat::from_fn(nt3, nt3, |i, j| f(i, j, 0.07)),
        ];
        let q = *nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 1.1).matrix();
        let qt = *nalgebra::Rotation3::from_euler_angles(-0.7, 0.4, 0.2).matrix();
        let parts = SwimmerMatrix::Parts {
            own: &own,
            q,
            qt,
            bt: Mat::from_fn(nb3, nt3, |i, j| f(i, j, 0.05)),
            tb: Mat::from_fn(nt3, nb3, |i, j| f(i, j, 0.13)),
        };
        let x = Mat::from_fn(nb3 + nt3, 3, |i, c| ((i + 4 * c) as f64 * 0.3).cos());
        let mut y = Mat::zeros(nb3 + nt3, 3);
        parts.apply(x.as_ref(), y.as_mut());
        let s32 = parts.to_f32_in(None);
        // Into a spare matrix of the right shape: every entry overwritten.
        let n = nb3 + nt3;
        let reused = parts.to_f32_in(Some(Mat::from_fn(n, n, |_, _| f32::NAN)));
        assert_eq!(reused, s32);
        let full = parts.full();
        // The whole matrix's own blocks are the turned references: block (0, 1)
        // of the body is Q A₀[0, 1] Qᵀ.
        let b01 = Matrix3::from_fn(|r, c| own[0][(r, 3 + c)]);
        let t = q * b01 * q.transpose();
        for (r, c) in [(0, 0), (1, 2), (2, 1)] {
            assert!((full[(r, 3 + c)] - t[(r, c)]).abs() < 1e-15);
        }
        let yf = &full * &x;
        assert!((&y - &yf).norm_l2() < 1e-14 * yf.norm_l2());
        let r32 = crate::hydro::bem::mixed::to_f32(full.as_ref());
        assert_eq!(s32, r32);
    }
}
