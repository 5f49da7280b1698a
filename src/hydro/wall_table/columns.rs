//! The columns of a grand resistance that a swimmer's motions need, and
//! the symmetric 6×6 blocks the near-wall Brownian step reads: what lets
//! the wall table's walkers read 84 + 21 of the 144 + 36 numbers per
//! power pair and roll ([`super::WallTable::interpolate_with_derivatives`]).

use crate::hydro::{Matrix6, Matrix12};

/// Columns of `R` a swimmer's motions need: `Q = [P | e₉]` (12×7), `P =
/// [I; I]` the rigid motions of body and tail together and `e₉` the tail's
/// spin about its axis `x` relative to the body. Every motion of the force
/// balance ([`crate::swim::force_free_problem`]: rigid, either actuation
/// frame, any mask, the motor's rate) lies in their span, so `R Q` (84 of
/// the 144 entries' worth) determines the swimmer's velocities and wrenches.
pub const SPIN_BASIS: usize = 7;

/// Entries of `R Q` (12 × [`SPIN_BASIS`]).
pub(super) const COLS: usize = 12 * SPIN_BASIS;

/// Entries of a symmetric 6×6's upper triangle, row by row.
pub(super) const SYM: usize = 21;

/// `(row, column)` of each upper-triangle entry, row by row.
const SYM_INDEX: [(usize, usize); SYM] = {
    let mut out = [(0, 0); SYM];
    let (mut r, mut k) = (0, 0);
    while r < 6 {
        let mut c = r;
        while c < 6 {
            out[k] = (r, c);
            k += 1;
            c += 1;
        }
        r += 1;
    }
    out
};

/// The upper triangle of the symmetric part of `Pᵀ C_{:,0..6}` for the
/// swimmer's columns `C = R Q` (12×7 row-major): `Pᵀ R P`'s entry `(r, c)`
/// is `C[r][c] + C[r + 6][c]`.
pub(super) fn rigid_upper(c: &[f64; COLS]) -> [f64; SYM] {
    let at = |r: usize, k: usize| c[SPIN_BASIS * r + k] + c[SPIN_BASIS * (r + 6) + k];
    let mut u = [0.0; SYM];
    for (k, &(r, col)) in SYM_INDEX.iter().enumerate() {
        u[k] = 0.5 * (at(r, col) + at(col, r));
    }
    u
}

/// The symmetric 6×6 whose upper triangle is `u` ([`SYM_INDEX`]).
pub(super) fn from_upper(u: &[f64; SYM]) -> Matrix6 {
    let mut m = Matrix6::zeros();
    for (k, &(r, c)) in SYM_INDEX.iter().enumerate() {
        m[(r, c)] = u[k];
        m[(c, r)] = u[k];
    }
    m
}

/// `Q` of [`SPIN_BASIS`] (12×7): columns `j < 6` are `e_j + e_{j+6}`, the
/// seventh `e₉`.
pub fn spin_basis() -> nalgebra::SMatrix<f64, 12, SPIN_BASIS> {
    let mut q = nalgebra::SMatrix::<f64, 12, SPIN_BASIS>::zeros();
    for j in 0..6 {
        q[(j, j)] = 1.0;
        q[(j + 6, j)] = 1.0;
    }
    q[(9, 6)] = 1.0;
    q
}

/// A grand resistance acting as `R` on the swimmer's motions, from its
/// columns `C = R Q` ([`SPIN_BASIS`]): `R̂ = C Q⁺`, `Q⁺ = (QᵀQ)⁻¹Qᵀ`. For a
/// motion `m = Q a` (every motion of the force balance), `R̂ m = C a = R m`
/// exactly, so the balance's velocities, rates and wrenches from `R̂` are
/// those from `R`; `R̂` differs from `R` only on motions no swimmer makes.
/// Rotations about the tail's axis `x` (body and tail alike) keep the span,
/// so `R̂` may be turned as `R` is ([`crate::hydro::bem::swimmer::rotate12`]).
pub fn resistance_on_swimmer_motions(c: &nalgebra::SMatrix<f64, 12, SPIN_BASIS>) -> Matrix12 {
    static PINV: std::sync::LazyLock<nalgebra::SMatrix<f64, SPIN_BASIS, 12>> =
        std::sync::LazyLock::new(|| {
            let q = spin_basis();
            // QᵀQ = [[2I₆ + e₃e₃ᵀ-terms, e₃], [e₃ᵀ, 1]]: positive definite.
            let g = (q.transpose() * q)
                .try_inverse()
                .expect("QᵀQ is positive definite");
            g * q.transpose()
        });
    c * *PINV
}
