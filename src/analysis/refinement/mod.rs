//! Error bars from mesh refinement: Richardson extrapolation with the
//! observed order, guarded where the sequence is not in its asymptotic
//! range.
//!
//! A boundary-integral answer `q(h)` on panels of size `h ∝ 1/r` (`r` the
//! mesh refinement factor, `mesh.refine`) behaves as `q(h) = q* + C hᵖ`
//! once the mesh resolves the geometry (Richardson 1911; Roache 1998,
//! *Verification and Validation in Computational Science and Engineering*,
//! §5.4 — the "grid convergence index" uses the same three-mesh order).
//! Three solves at `r₁ < r₂ < r₃` give the differences `d₁ = q₂ − q₁`,
//! `d₂ = q₃ − q₂`, the observed order `p` from
//! `|d₁|/|d₂| = (h₁ᵖ − h₂ᵖ)/(h₂ᵖ − h₃ᵖ)` (solved by bisection; with equal
//! ratios `ρ` it is `ln(|d₁|/|d₂|)/ln ρ`), and the error of the finest
//! answer `|q₃ − q*| ≈ |d₂| h₃ᵗ/(h₂ᵗ − h₃ᵗ)` with `t = min(p, p₀)`, `p₀`
//! the method's nominal order ([`NOMINAL_ORDER`]): a sequence that looks
//! faster than the method is not trusted to be (the observed order is
//! limited to the formal one in forming the band: Oberkampf & Roy 2010,
//! *Verification and Validation in Scientific Computing*, ch. 8). Meshes graded toward a gap change by whole cuts from one
//! refinement to the next, and such a sequence can show an order of 4–5
//! by accident: a sphere 0.01 radii from a wall, observed 4.6, was 2.2
//! times its estimate with it and 0.8 times it at `p₀ = 2`.
//!
//! A quantity is a group of numbers (a vector, a matrix, a scalar); the
//! order is taken from the group's Euclidean norms, so that components
//! that vanish by symmetry (round-off noise) do not spoil it, and applied
//! to every component's last difference.
//!
//! **The guard.** Richardson's estimate holds only when the differences
//! shrink in a fixed direction. A group is *guarded* when
//! - the last change is not smaller than the one before (`|d₂| ≥ |d₁|`), or
//! - the change reversed (`d₁·d₂ ≤ 0`: the sequence crosses its limit), or
//! - the observed order lies outside [`ORDER_RANGE`] (a ratio of
//!   differences that large or small is an accident of one mesh, not an
//!   asymptotic rate);
//!
//! then the estimate is `max(|d₁|, |d₂|)/(ρ₃₂^{p₀} − 1)` per component,
//! `ρ₃₂ = h₂/h₃` and `p₀` = [`NOMINAL_ORDER`] — the error a sequence
//! converging at the method's nominal order would leave after changes as
//! large as the larger of the two seen — except where the changes grow in
//! one direction (`|d₂| ≥ |d₁|`, `d₁·d₂ > 0`): the mesh is not yet
//! resolving what the answer depends on, and the band takes the first
//! order ([`GROWING_ORDER`]) instead. Measured: the base case's lateral HI
//! coefficient Υ_T,yz changes by 5e-5, 4.3e-4 and 9.2e-4 from mesh 1 to
//! 1.25, 1.5625 and 1.95 (and 2.3e-3 on to 2.93); at 1.5625 it was 2.7
//! times the nominal-order band away from a mesh ×3 solve, 1.2 times the
//! first-order one. A group whose changes are all at
//! the solver's round-off ([`FLOOR`], [`Basis::Floor`]) has that floor as its error.

//!
//! **What it sees, and what it does not.** The estimate sees only the
//! error that shrinks under refinement. Panel integrals are computed to a
//! fixed tolerance ([`crate::hydro::bem::quadrature`], 1e-7 per integral)
//! whatever the panel size, so their error stays below the
//! discretisation's instead of hiding from it (the fixed distance tiers
//! before 2026-12-23 did not: the zoo's sphere at 0.02 radii from a wall
//! was 62 % off with a 33 % bar). A gap closer than the mesh resolves is
//! not estimated at all: it is refused ([`crate::hydro::bem::clearance`]).
//! The zoo of `heliswim validate --error-bars` measures the estimate
//! against exact and independent answers, row by row.
//!
//! The driver ([`refine`]) solves the three meshes of [`start`], estimates,
//! and (with a tolerance) refines by [`RATIO`] until every quantity's
//! estimated relative error ([`Scale`]) is below it or the next mesh would
//! not fit in memory.

mod driver;
mod quantity;

pub use driver::{Goal, Level, MAX_STEPS, MIN_RATIO, Refined, Solve, refine, start};
pub use quantity::{Quantity, Scale, plus_minus, quantities, relative_error};

use serde::Serialize;

/// Refinement ratio between successive meshes (`r_{k+1} = RATIO · r_k`):
/// unknowns grow by `RATIO² ≈ 1.56` per step, so a dense solve's cost
/// (`∝ N³`) by `RATIO⁶ ≈ 3.8` and the two coarser solves an estimate needs
/// add `1/3.8 + 1/3.8² ≈ 0.33` of the finest one.
pub const RATIO: f64 = 1.25;

/// The nominal order of the boundary-integral solver's error in the panel
/// size (flat panels, collocation at centroids: second order, measured by
/// `tests/bem.rs`'s refinement study).
pub const NOMINAL_ORDER: f64 = 2.0;

/// The order of the guard's band where the changes grow (see the guard):
/// the slowest rate a mesh still resolving its geometry shows.
pub const GROWING_ORDER: f64 = 1.0;

/// Observed orders outside this range are not trusted (see the guard).
pub const ORDER_RANGE: (f64, f64) = (0.5, 6.0);

/// Relative size of solver round-off: changes below `FLOOR · |q|` are
/// noise, not discretisation error (the dense and mixed solves reach
/// `1e-12` relative residual, GMRES on the H-matrix `1e-10`; see
/// [`crate::hydro::bem::mixed::DENSE_TOL`]).
pub const FLOOR: f64 = 1e-9;

/// How a group's error was estimated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Basis {
    /// Richardson with the observed order.
    Richardson,
    /// The guard (see the module docs).
    Guarded,
    /// Every change at the solver's round-off.
    Floor,
}

/// The error estimate of one group of numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupEstimate {
    /// Absolute error of each component of the finest answer.
    pub error: Vec<f64>,
    /// The observed order (`None` when guarded or at the floor).
    pub order: Option<f64>,
    /// How it was estimated.
    pub basis: Basis,
}

impl GroupEstimate {
    /// Euclidean norm of the error.
    pub fn norm(&self) -> f64 {
        norm(&self.error)
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solve `(h₁ᵖ − h₂ᵖ)/(h₂ᵖ − h₃ᵖ) = ratio` for `p` in [`ORDER_RANGE`] by
/// bisection (the left side increases with `p` for `h₁ > h₂ > h₃`);
/// `None` if the root lies outside.
fn observed_order(h: [f64; 3], ratio: f64) -> Option<f64> {
    let f = |p: f64| (h[0].powf(p) - h[1].powf(p)) / (h[1].powf(p) - h[2].powf(p)) - ratio;
    let (mut lo, mut hi) = ORDER_RANGE;
    if f(lo) > 0.0 || f(hi) < 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The error of `q[2]` (the finest of three solves at refinement factors
/// `r[0] < r[1] < r[2]`, panel sizes `∝ 1/r`), per component.
pub fn estimate(r: [f64; 3], q: [&[f64]; 3]) -> GroupEstimate {
    let n = q[2].len();
    debug_assert!(q.iter().all(|x| x.len() == n));
    let h = [1.0 / r[0], 1.0 / r[1], 1.0 / r[2]];
    let d1: Vec<f64> = (0..n).map(|i| q[1][i] - q[0][i]).collect();
    let d2: Vec<f64> = (0..n).map(|i| q[2][i] - q[1][i]).collect();
    let (n1, n2) = (norm(&d1), norm(&d2));
    let floor = FLOOR * norm(q[2]);
    if n1.max(n2) <= floor {
        let share = floor / (n as f64).sqrt().max(1.0);
        return GroupEstimate {
            error: vec![share; n],
            order: None,
            basis: Basis::Floor,
        };
    }
    let dot: f64 = d1.iter().zip(&d2).map(|(a, b)| a * b).sum();
    let order = if dot > 0.0 && n2 > floor {
        observed_order(h, n1 / n2)
    } else {
        None
    };
    match order {
        Some(p) => {
            let t = p.min(NOMINAL_ORDER);
            let factor = h[2].powf(t) / (h[1].powf(t) - h[2].powf(t));
            GroupEstimate {
                error: d2.iter().map(|d| d.abs() * factor).collect(),
                order: Some(p),
                basis: Basis::Richardson,
            }
        }
        None => {
            let rho = h[1] / h[2];
            let growing = dot > 0.0 && n2 >= n1;
            let p0 = if growing {
                GROWING_ORDER
            } else {
                NOMINAL_ORDER
            };
            let factor = 1.0 / (rho.powf(p0) - 1.0);
            GroupEstimate {
                error: d1
                    .iter()
                    .zip(&d2)
                    .map(|(a, b)| a.abs().max(b.abs()) * factor)
                    .collect(),
                order: None,
                basis: Basis::Guarded,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `q(h) = q* + C hᵖ` exactly: the order is the exact order, for equal
    /// and unequal ratios, and the estimate the exact error up to the
    /// nominal order; above it, the nominal order's larger estimate.
    #[test]
    fn a_power_law_sequence_is_estimated_exactly() {
        for (r, p) in [
            ([1.0, 1.25, 1.5625], 2.0),
            ([0.8, 1.0, 1.5], 1.3),
            ([1.0, 1.7, 2.0], 3.0),
        ] {
            let q = |rr: f64| {
                [
                    1.0 + 0.3 * (1.0 / rr).powf(p),
                    -2.0 - 0.1 * (1.0 / rr).powf(p),
                ]
            };
            let (a, b, c) = (q(r[0]), q(r[1]), q(r[2]));
            let e = estimate(r, [&a, &b, &c]);
            assert_eq!(e.basis, Basis::Richardson);
            // Bisection to 2⁻¹⁰⁰ of the range: the order to round-off.
            assert!((e.order.unwrap() - p).abs() < 1e-9, "{e:?}");
            let exact = [0.3 * (1.0 / r[2]).powf(p), 0.1 * (1.0 / r[2]).powf(p)];
            // Above the nominal order: |d₂| h₃²/(h₂² − h₃²).
            let t = p.min(NOMINAL_ORDER);
            let (h2, h3) = (1.0 / r[1], 1.0 / r[2]);
            let band = h3.powf(t) / (h2.powf(t) - h3.powf(t));
            for ((x, y), d2) in e.error.iter().zip(exact).zip([c[0] - b[0], c[1] - b[1]]) {
                let expect = d2.abs() * band;
                assert!((x - expect).abs() < 1e-9 * expect, "{e:?} against {expect}");
                assert!(*x >= y * (1.0 - 1e-9), "{e:?} below the exact {y}");
                if p <= NOMINAL_ORDER {
                    assert!((x - y).abs() < 1e-9 * y, "{e:?} against {exact:?}");
                }
            }
        }
    }

    /// A sequence crossing its limit (`+a, −b, +c`) is guarded: the
    /// estimate covers the finest answer's actual error.
    #[test]
    fn a_sequence_crossing_its_limit_is_guarded_and_covers_the_error() {
        let (a, b, c) = ([1.0 + 4e-4], [1.0 - 1e-4], [1.0 + 2e-5]);
        let e = estimate([1.0, 1.25, 1.5625], [&a, &b, &c]);
        assert_eq!(e.basis, Basis::Guarded);
        assert!(e.error[0] >= 2e-5, "{e:?}");
        // max(|d₁|, |d₂|)/(1.25² − 1) = 5e-4/0.5625.
        assert!((e.error[0] - 5e-4 / 0.5625).abs() < 1e-15, "{e:?}");
    }

    /// Changes that grow (band at the first order: 2e-3/(1.25 − 1)), and
    /// changes at round-off.
    #[test]
    fn growing_changes_are_guarded_and_round_off_is_the_floor() {
        let e = estimate([1.0, 1.25, 1.5625], [&[1.0], &[1.001], &[1.003]]);
        assert_eq!(e.basis, Basis::Guarded);
        assert!((e.error[0] - 2e-3 / 0.25).abs() < 1e-12, "{e:?}");
        let e = estimate([1.0, 1.25, 1.5625], [&[1.0], &[1.0 + 1e-14], &[1.0]]);
        assert_eq!(e.basis, Basis::Floor);
        assert!((e.error[0] - FLOOR).abs() < 1e-20);
    }
}
