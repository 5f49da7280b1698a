//! Calibration of the body's amplitude corrections against observations
//! (section III.A, Table III of the paper).
//!
//! Find `Υ_{T,x}` and `Υ_{R,x}` (multiplying the body's axial translational
//! and rotational resistance, eq. 7) such that the RFT model reproduces an
//! observed mean forward speed `|Ū_x|` and body rotation rate `|Ω̄_x|/2π`.
//! Newton's method on `(ln Υ_{T,x}, ln Υ_{R,x})` (which keeps both factors
//! positive) with a central-difference Jacobian and backtracking.

use super::averages::period_average;
use crate::error::{Error, Result, positive};
use crate::geometry::Swimmer;
use crate::hydro::rft::{RftModel, RftOptions};
use crate::swim::{Actuation, DofMask};
use nalgebra::{Matrix2, Vector2};
use std::f64::consts::PI;

/// Calibration result.
#[derive(Debug, Clone, Copy)]
pub struct Calibration {
    /// `Υ_{T,x}`.
    pub upsilon_t_x: f64,
    /// `Υ_{R,x}`.
    pub upsilon_r_x: f64,
    /// Largest relative mismatch of speed and rotation rate at the solution.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Model forward speed `|Ū_x|` at the solution (length/time).
    pub speed: f64,
    /// Model body rotation rate `|Ω̄_x|/2π` at the solution (Hz).
    pub rotation_hz: f64,
    /// Speed with the starting corrections (those of the config; 1 = uncorrected body).
    pub speed_uncorrected: f64,
    /// Rotation rate with the starting corrections (Hz).
    pub rotation_hz_uncorrected: f64,
}

/// Phase samples used for the period averages inside the calibration: the
/// trapezoidal rule is exact to round-off for these trigonometric integrands.
const PHASES: usize = 16;

fn predict(
    swimmer: &Swimmer,
    mu: f64,
    base: &RftOptions,
    act: &Actuation,
    dofs: &DofMask,
    ut: f64,
    ur: f64,
) -> Result<(f64, f64)> {
    let mut o = *base;
    o.upsilon_t[0] = ut;
    o.upsilon_r[0] = ur;
    let m = RftModel::new(swimmer, mu, o)?;
    let a = period_average(&m, act, dofs, PHASES)?;
    Ok((a.velocity.x.abs(), a.angular_velocity.x.abs() / (2.0 * PI)))
}

/// An observation of a swimming cell or robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Mean forward speed (length/time, positive).
    pub speed: f64,
    /// Body rotation rate (Hz, positive).
    pub rotation_hz: f64,
}

/// Calibrate `Υ_{T,x}`, `Υ_{R,x}` to an observed speed (length/time) and body
/// rotation rate (Hz), to relative tolerance `tol` (e.g. 1e-10; the paper
/// asks for 0.1 %).
pub fn calibrate(
    swimmer: &Swimmer,
    mu: f64,
    base: &RftOptions,
    act: &Actuation,
    dofs: &DofMask,
    observed: Observation,
    tol: f64,
) -> Result<Calibration> {
    let Observation {
        speed: observed_speed,
        rotation_hz: observed_rotation_hz,
    } = observed;
    positive("observed-speed", observed_speed)?;
    positive("observed-rotation-hz", observed_rotation_hz)?;
    let target = Vector2::new(observed_speed, observed_rotation_hz);
    let resid = |x: &Vector2<f64>| -> Result<Vector2<f64>> {
        let (u, w) = predict(swimmer, mu, base, act, dofs, x[0].exp(), x[1].exp())?;
        Ok(Vector2::new(u / target[0] - 1.0, w / target[1] - 1.0))
    };
    let (u1, w1) = predict(
        swimmer,
        mu,
        base,
        act,
        dofs,
        base.upsilon_t[0],
        base.upsilon_r[0],
    )?;
    let mut x = Vector2::new(base.upsilon_t[0].ln(), base.upsilon_r[0].ln());
    let mut r = resid(&x)?;
    // |ln Υ| ≤ 20: Υ between 2e-9 and 5e8, far beyond any physical correction
    // (the paper's are 0.5 to 3); beyond it the balance's condition number
    // (∝ 1/Υ) passes `swim::MAX_CONDITION` and its solve is refused.
    let bound = 20.0;
    let mut iterations = 0;
    while r.amax() > tol {
        iterations += 1;
        if iterations > 100 {
            return Err(Error::NoConvergence(format!(
                "calibration did not converge in 100 Newton iterations (residual {:.3e})",
                r.amax()
            )));
        }
        let h = 1e-6;
        let mut j = Matrix2::zeros();
        for c in 0..2 {
            let mut xp = x;
            let mut xm = x;
            xp[c] += h;
            xm[c] -= h;
            let d = (resid(&xp)? - resid(&xm)?) / (2.0 * h);
            j.set_column(c, &d);
        }
        let mut accepted = false;
        if let Some(step) = j
            .lu()
            .solve(&(-r))
            .filter(|s| s.iter().all(|v| v.is_finite()))
        {
            let mut lam = 1.0;
            for _ in 0..30 {
                let xn = x + step * lam;
                if xn.amax() > bound {
                    lam *= 0.5;
                    continue;
                }
                let rn = match resid(&xn) {
                    Ok(v) => v,
                    // A trial point the balance cannot be trusted at: shorter step.
                    Err(Error::Singular(_)) => {
                        lam *= 0.5;
                        continue;
                    }
                    Err(e) => return Err(e),
                };
                if rn.norm() < r.norm() * (1.0 - 1e-4 * lam) {
                    x = xn;
                    r = rn;
                    accepted = true;
                    break;
                }
                lam *= 0.5;
            }
        }
        if !accepted {
            // Newton stalled (singular Jacobian or no descent): the observation
            // is outside what positive factors reach. Show the reachable range.
            let (umax, _) = predict(swimmer, mu, base, act, dofs, (-bound).exp(), x[1].exp())?;
            let (_, wmax) = predict(swimmer, mu, base, act, dofs, x[0].exp(), (-bound).exp())?;
            return Err(Error::NoConvergence(format!(
                "no positive correction factors reproduce the observation (speed {observed_speed:.6e}, rotation {observed_rotation_hz:.6} Hz): \
                 Newton stalled at Υ_T,x = {:.4e}, Υ_R,x = {:.4e} with residual {:.3e}; there, Υ_T,x → 0 gives at most speed {umax:.6e} \
                 and Υ_R,x → 0 gives at most rotation {wmax:.6} Hz (try the other actuation frame)",
                x[0].exp(),
                x[1].exp(),
                r.amax()
            )));
        }
    }
    let (u, w) = predict(swimmer, mu, base, act, dofs, x[0].exp(), x[1].exp())?;
    Ok(Calibration {
        upsilon_t_x: x[0].exp(),
        upsilon_r_x: x[1].exp(),
        residual: r.amax(),
        iterations,
        speed: u,
        rotation_hz: w,
        speed_uncorrected: u1,
        rotation_hz_uncorrected: w1,
    })
}
