//! A body of revolution translating along the axis of a sealed circular
//! tube, by the axisymmetric boundary-integral solver: the independent
//! reference for the three-dimensional solver's confined cases.
//!
//! The fluid fills the tube (radius `R`, length `L`, flat ends) around the
//! body; the body moves along the axis with `U`, the tube is at rest. Both
//! boundaries are meridians of the same ring kernels ([`super::ring`]):
//! the body's, and the tube's closed contour — the end disk at `x = −L/2`
//! from the axis to the wall, the wall, the other end disk back to the
//! axis, with the panels graded toward its two corners. Only the `m = 0`
//! meridional mode is excited; one `2N × 2N` solve.
//!
//! **The container's null vector.** On the boundary of a bounded fluid
//! domain the single layer maps the normal field `f = n` to zero velocity
//! (`∫ G n dS = ∫ ∇·G dV = 0`; Pozrikidis 1992, §4.4), so the first-kind
//! system is singular up to its discretisation. Adding the rank-one term
//! `c n(x) ∫_tube n·f dS` on the tube's rows (a deflation: Pozrikidis
//! 1992, §6.4) makes it regular without changing the solution of a
//! compatible problem (a rigid body in a tube at rest displaces no net
//! volume): the added term is zero on it, and `∫_tube n·f = 0` fixes the
//! pressure's constant, which exerts no force on a closed body.
//!
//! The drag is reported as the factor `K = F / (6πμaU)` against a sphere
//! of the body's equatorial radius `a` in free space: Haberman & Sayre's
//! wall-correction factor for a sphere.

use super::meridian::{Meridian, of_body};
use super::{Discretisation, Resolution};
use crate::error::{Error, Result};
use crate::geometry::Body;
use faer::Mat;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

/// The body's meridian and the sealed tube's contour as one curve: piece 0
/// (or the body's pieces) then disk, wall, disk.
struct InTube<'a> {
    body: &'a dyn Meridian,
    radius: f64,
    half: f64,
}

impl Meridian for InTube<'_> {
    fn pieces(&self) -> usize {
        self.body.pieces() + 3
    }
    fn eval(&self, p: usize, t: f64) -> [f64; 4] {
        let nb = self.body.pieces();
        let (r, h) = (self.radius, self.half);
        match p.checked_sub(nb) {
            None => self.body.eval(p, t),
            // The disk at −L/2, from the axis out to the wall.
            Some(0) => [-h, r * t, 0.0, r],
            // The wall, from −L/2 to +L/2.
            Some(1) => [-h + 2.0 * h * t, r, 2.0 * h, 0.0],
            // The disk at +L/2, from the wall back to the axis.
            _ => [h, r * (1.0 - t), 0.0, -r],
        }
    }
    fn corners(&self, p: usize) -> (bool, bool) {
        let nb = self.body.pieces();
        match p.checked_sub(nb) {
            None => self.body.corners(p),
            Some(0) => (false, true),
            Some(1) => (true, true),
            _ => (true, false),
        }
    }
}

/// The drag of a body in a sealed tube.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SealedTube {
    /// `R_{F_x U_x}` (force/velocity).
    pub axial_translation: f64,
    /// `K = R_{F_x U_x} / (6πμa)`, `a` the body's equatorial radius.
    pub factor: f64,
    /// `R_{F_y U_y}`: translation across the axis (the `m = 1` mode; the
    /// body's rotation held zero).
    pub lateral_translation: f64,
    /// Collocation nodes (body and tube).
    pub nodes: usize,
}

/// The axial translation resistance of `body` (centred at the origin) on
/// the axis of a sealed tube of radius `radius` and length `length`
/// (centred on it), in viscosity `mu` (see the module docs).
pub fn sealed_tube(
    body: &Body,
    radius: f64,
    length: f64,
    mu: f64,
    res: &Resolution,
) -> Result<SealedTube> {
    crate::error::positive("fluid.viscosity", mu)?;
    crate::error::positive("channel.diameter", radius)?;
    crate::error::positive("channel.length", length)?;
    if 0.5 * body.equatorial_diameter() >= radius || body.half_length() >= 0.5 * length {
        return Err(Error::input(
            "channel.diameter",
            "the body does not fit inside the tube",
        ));
    }
    res.validate()?;
    let body_curve = of_body(body);
    let curve = InTube {
        body: body_curve.as_ref(),
        radius,
        half: 0.5 * length,
    };
    let disc = Discretisation::new(&curve, res)?;
    let n = disc.nodes.len();
    let bytes = 9 * (n as u64) * (n as u64) * 8;
    if bytes > 2u64 << 30 {
        return Err(Error::TooLarge(format!(
            "the sealed tube needs {n} nodes ({}): coarsen the resolution",
            crate::hydro::bem::plan::human_bytes(bytes)
        )));
    }
    let body_pieces = body_curve.pieces();
    let on_body: Vec<bool> = (0..n).map(|j| disc.piece_of(j) < body_pieces).collect();
    let rows: Vec<[[Vec<f64>; 3]; 2]> = (0..n)
        .into_par_iter()
        .map(|i| disc.rows(&curve, i))
        .collect();
    let scale = 1.0 / (8.0 * PI * mu);
    // Unknowns (F_x, F_σ) at every node; the tube's outward normal at its
    // nodes (−x, +x on the disks, +σ on the wall).
    let normal = |j: usize| -> (f64, f64) {
        match disc.piece_of(j).checked_sub(body_pieces) {
            None => (0.0, 0.0),
            Some(0) => (-1.0, 0.0),
            Some(1) => (0.0, 1.0),
            _ => (1.0, 0.0),
        }
    };
    let area: f64 = (0..n)
        .filter(|&j| !on_body[j])
        .map(|j| 2.0 * PI * disc.nodes[j].weight)
        .sum();
    // Deflation weight: of the size of the operator's diagonal over the tube.
    let c = radius / (8.0 * PI * mu * area);
    let mut a0 = Mat::<f64>::from_fn(2 * n, 2 * n, |r, col| {
        let (a, i, b, j) = (r / n, r % n, col / n, col % n);
        let mut v = rows[i][0][a][b * n + j] * scale;
        if !on_body[i] && !on_body[j] {
            let (ni, nj) = (normal(i), normal(j));
            let ni = if a == 0 { ni.0 } else { ni.1 };
            let nj = if b == 0 { nj.0 } else { nj.1 };
            v += c * ni * nj * 2.0 * PI * disc.nodes[j].weight;
        }
        v
    });
    // m = 1: unknowns (F_x, F_σ, F_φ); lateral translation U_y = 1 is
    // (U_x, U_σ, U_φ) = (0, 1, −1) on the body, the tube at rest (no null
    // vector in this mode: the normal field is m = 0).
    let mut a1 = Mat::<f64>::from_fn(3 * n, 3 * n, |r, col| {
        rows[r % n][1][r / n][(col / n) * n + col % n] * scale
    });
    drop(rows);
    let mut u1 = Mat::<f64>::from_fn(3 * n, 1, |r, _| {
        let (a, i) = (r / n, r % n);
        match (a, on_body[i]) {
            (1, true) => 1.0,
            (2, true) => -1.0,
            _ => 0.0,
        }
    });
    crate::hydro::bem::solve_in_place(&mut a1, &mut u1)?;
    drop(a1);
    let lateral: f64 = PI
        * (0..n)
            .filter(|&j| on_body[j])
            .map(|j| disc.nodes[j].weight * (u1[(n + j, 0)] - u1[(2 * n + j, 0)]))
            .sum::<f64>();
    let mut u = Mat::<f64>::from_fn(2 * n, 1, |r, _| if r < n && on_body[r] { 1.0 } else { 0.0 });
    crate::hydro::bem::solve_in_place(&mut a0, &mut u)?;
    let force: f64 = 2.0
        * PI
        * (0..n)
            .filter(|&j| on_body[j])
            .map(|j| disc.nodes[j].weight * u[(j, 0)])
            .sum::<f64>();
    crate::error::all_finite("sealed-tube resistance", &[force, lateral])?;
    let a = 0.5 * body.equatorial_diameter();
    Ok(SealedTube {
        axial_translation: force,
        factor: force / (6.0 * PI * mu * a),
        lateral_translation: lateral,
        nodes: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Haberman & Sayre (1958) wall-correction factor for a sphere on the
    /// axis of a long tube (their eq. 4-41, the series of the method of
    /// reflections summed by a rational fit).
    fn haberman(l: f64) -> f64 {
        (1.0 - 0.75857 * l.powi(5))
            / (1.0 - 2.1050 * l + 2.0865 * l.powi(3) - 1.7068 * l.powi(5) + 0.72603 * l.powi(6))
    }

    #[test]
    fn a_sphere_in_a_sealed_tube_converges_and_matches_haberman_sayre_where_it_holds() {
        let sphere = Body::sphere(1.0).unwrap();
        for (lam, hs_bar) in [
            (0.1, 1e-4),
            (0.2, 2e-4),
            (0.3, 2e-4),
            (0.5, 0.02),
            (0.7, 0.2),
        ] {
            let r = 0.5 / lam;
            let len = 2.0 * (0.5 + 4.0 * r);
            let at =
                |k| sealed_tube(&sphere, r, len, 1.0, &Resolution::default().refined(k)).unwrap();
            let (fine, finer) = (at(2), at(3));
            // Converged: one more halving of every panel moves it by < 1e-7
            // (measured ≤ 6e-10 up to a/R = 0.5, 2e-8 at 0.7).
            assert!(
                (fine.factor / finer.factor - 1.0).abs() < 1e-7,
                "{fine:?} {finer:?}"
            );
            // Haberman & Sayre's formula: within 1.4e-4 of it up to a/R =
            // 0.3 (measured 7e-5, 1.4e-4, 1.7e-4 low … high); at 0.5 and 0.7
            // its truncated reflection series is 1.3 % and 13 % low.
            let hs = haberman(lam);
            assert!(
                (hs / fine.factor - 1.0).abs() < hs_bar,
                "a/R {lam}: K {} vs HS {hs}",
                fine.factor
            );
            // Drag symmetric in the tube's direction; lateral drag exceeds free space.
            assert!(fine.lateral_translation > 3.0 * PI && fine.factor > 1.0);
        }
        // The ends: a tube 4 radii beyond the sphere and one 8 radii beyond
        // agree (the fluid is at rest between; measured 1e-9 axial, 2e-8
        // lateral at a/R = 0.5).
        let (r, res) = (1.0, Resolution::default().refined(2));
        let short = sealed_tube(&sphere, r, 9.0, 1.0, &res).unwrap();
        let long = sealed_tube(&sphere, r, 17.0, 1.0, &res).unwrap();
        assert!((short.factor / long.factor - 1.0).abs() < 1e-7);
        assert!((short.lateral_translation / long.lateral_translation - 1.0).abs() < 1e-7);
    }

    #[test]
    fn a_body_that_does_not_fit_is_refused() {
        let sphere = Body::sphere(1.0).unwrap();
        assert!(sealed_tube(&sphere, 0.5, 10.0, 1.0, &Resolution::default()).is_err());
        assert!(sealed_tube(&sphere, 1.0, 0.9, 1.0, &Resolution::default()).is_err());
        assert!(sealed_tube(&sphere, 1.0, 10.0, f64::NAN, &Resolution::default()).is_err());
    }
}
