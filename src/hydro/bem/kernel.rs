//! Green's functions of Stokes flow behind one trait, apart from assembly
//! (after bempp's green-kernels): the assembly asks a [`Kernel`] for 3×3
//! blocks and for the distance that sets the quadrature order; it knows
//! nothing of walls or roles.
//!
//! * [`Oseen`]: the free-space Stokeslet (Oseen tensor), Pozrikidis 1992 eq. 2.2.8,
//!   `G(x, y) = I/r + (x−y)(x−y)ᵀ/r³`, `r = |x − y|`; the velocity at `x` due to
//!   a point force `F` at `y` is `G F / (8πμ)`.
//! * A plane wall's image system (Blake 1971) fits the same trait: its image
//!   part is smooth on the surface, and its [`Kernel::near_distance`] is the
//!   distance to the source or to its image, whichever is smaller.

use nalgebra::{Matrix3, Vector3};

/// A Green's function of Stokes flow (unit viscosity, without `1/(8π)`).
pub trait Kernel: Sync {
    /// `G(x, y)`: velocity at `x` (times `8πμ`) due to a unit point force at `y`.
    fn green(&self, x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64>;

    /// Distance from `x` to the nearest singularity of `G(x, ·)` around a
    /// source point `y`, used to choose the panel quadrature (the source itself
    /// for free space; the source or its wall image for a wall).
    fn near_distance(&self, x: &Vector3<f64>, y: &Vector3<f64>) -> f64 {
        (x - y).norm()
    }

    /// Short name for messages and reports.
    fn name(&self) -> &'static str;
}

/// The free-space Oseen tensor.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Oseen;

impl Kernel for Oseen {
    #[inline]
    fn green(&self, x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
        stokeslet(&(x - y))
    }

    fn name(&self) -> &'static str {
        "free-space Oseen tensor"
    }
}

/// The Oseen tensor `I/r + d dᵀ/r³` of `d = x − y` (without `1/(8πμ)`).
#[inline]
pub fn stokeslet(d: &Vector3<f64>) -> Matrix3<f64> {
    let r2 = d.norm_squared();
    let inv = 1.0 / (r2 * r2.sqrt());
    let a = r2 * inv;
    let mut m = d * d.transpose() * inv;
    m[(0, 0)] += a;
    m[(1, 1)] += a;
    m[(2, 2)] += a;
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_the_oseen_tensor() {
        let d: Vector3<f64> = Vector3::new(0.3, -0.4, 1.2);
        let r: f64 = d.norm();
        let oseen = Matrix3::identity() / r + d * d.transpose() / r.powi(3);
        let s = stokeslet(&d);
        assert!((s - oseen).norm() < 1e-14 * oseen.norm());
        assert!((s - s.transpose()).norm() == 0.0);
        let y = Vector3::new(0.1, 0.2, -0.3);
        let g = Oseen.green(&(y + d), &y);
        assert!((g - oseen).norm() < 1e-14 * oseen.norm());
        assert_eq!(Oseen.near_distance(&(y + d), &y), r);
    }
}
