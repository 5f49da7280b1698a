//! Force-free swimming, eqs. (1), (2) and (8), for any subset of the six
//! rigid-body degrees of freedom and both actuation conventions.
//!
//! Unknowns: the swimmer's translational velocity `U` and the body's angular
//! velocity `Ω_b` (swimmer frame, about the body centre). The tail shares
//! `U` and turns about the swimmer axis (through the origin) at the motor
//! rate `ω_m` relative to the body, so its angular velocity is
//! `Ω_t = Ω_b + ω_m e_x`.
//!
//! * [`ActuationFrame::Body`]: `ω_m = ω` is prescribed (motor rate), as in
//!   eq. (8): the tail moves with the swimmer plus `Ω_t = [ω 0 0]`.
//! * [`ActuationFrame::Lab`]: the tail's spin about `x` is prescribed in the
//!   lab frame, `e_x·Ω_t = ω` (the paper's CFD boundary condition, eq. 12);
//!   the body's counter-rotation `Ω_{b,x}` is free and `ω_m = ω − Ω_{b,x}`.
//!
//! Writing the parts' motions as `m = M q + e ω` (12-vector, `q = [U; Ω_b]`)
//! the total fluid wrench about the origin is `W = −Pᵀ R (M q + e ω)`, `P = [I; I]`.
//! Force-free swimming sets the free components of `W` to zero (eq. 1); a
//! frozen degree of freedom has zero velocity and an external constraint
//! force or torque equal to `−W` in that component.

pub use crate::config::ActuationFrame;
use crate::error::{Error, Result, all_finite};
use crate::hydro::{Configuration, ForceFree, GrandResistance, Hydrodynamics, Matrix6, Motion};
use nalgebra::{SMatrix, SVector, Vector3, Vector6};

/// Actuation of the tail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    /// `ω = 2πf` (rad/s), positive = right-handed about `+x`.
    pub omega: f64,
    /// Convention.
    pub frame: ActuationFrame,
}

/// Which rigid-body degrees of freedom are free: `[U_x, U_y, U_z, Ω_x, Ω_y, Ω_z]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DofMask(pub [bool; 6]);

impl DofMask {
    /// All six free.
    pub const ALL: DofMask = DofMask([true; 6]);
    /// Three translations and roll about `x` (the paper's CFD, section II.B).
    pub const FOUR: DofMask = DofMask([true, true, true, true, false, false]);

    /// Whether turns about `x` map the mask to itself: `ty`, `tz` both free
    /// or both frozen, and `ry`, `rz` likewise.
    pub fn invariant_under_x_turns(&self) -> bool {
        let d = self.0;
        d[1] == d[2] && d[4] == d[5]
    }

    /// Parse `"6"`, `"4"`, or a comma list of `tx, ty, tz, rx, ry, rz`.
    pub fn parse(s: &str) -> Result<Self> {
        match s.trim() {
            "6" => return Ok(Self::ALL),
            "4" => return Ok(Self::FOUR),
            _ => {}
        }
        let names = ["tx", "ty", "tz", "rx", "ry", "rz"];
        let mut m = [false; 6];
        for tok in s.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            match names.iter().position(|n| *n == tok) {
                Some(i) => m[i] = true,
                None => {
                    return Err(Error::input(
                        "model.dofs",
                        format!(
                            "unknown degree of freedom `{tok}`: use \"6\", \"4\" or a comma list of tx, ty, tz, rx, ry, rz"
                        ),
                    ));
                }
            }
        }
        if !m.iter().any(|&b| b) {
            return Err(Error::input("model.dofs", "no degree of freedom is free"));
        }
        Ok(DofMask(m))
    }

    /// Canonical text form.
    pub fn label(&self) -> String {
        if *self == Self::ALL {
            return "6".into();
        }
        if *self == Self::FOUR {
            return "4".into();
        }
        let names = ["tx", "ty", "tz", "rx", "ry", "rz"];
        names
            .iter()
            .zip(self.0)
            .filter(|(_, b)| *b)
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// Result of one force-free solve (swimmer frame, about the body centre).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwimState {
    /// Translational velocity `U` of swimmer (body and tail).
    pub velocity: Vector3<f64>,
    /// Body angular velocity `Ω_b` (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Tail angular velocity `Ω_t = Ω_b + ω_m e_x` (rad/s).
    pub tail_angular_velocity: Vector3<f64>,
    /// Motor rate `ω_m`: tail spin relative to the body (rad/s).
    pub motor_rate: f64,
    /// Force the fluid exerts on the body.
    pub body_force: Vector3<f64>,
    /// Torque the fluid exerts on the body (about the origin).
    pub body_torque: Vector3<f64>,
    /// Force the fluid exerts on the tail.
    pub tail_force: Vector3<f64>,
    /// Torque the fluid exerts on the tail (about the origin).
    pub tail_torque: Vector3<f64>,
    /// External constraint force holding the frozen translations (zero if all free).
    pub constraint_force: Vector3<f64>,
    /// External constraint torque holding the frozen rotations.
    pub constraint_torque: Vector3<f64>,
    /// Torque the motor exerts on the tail about `+x` (the body feels `−`): `−T_{t,x}`.
    pub motor_torque: f64,
    /// Mechanical power delivered by the motor, `motor_torque · ω_m`.
    pub motor_power: f64,
}

impl SwimState {
    /// This state turned by `psi` about `+x`: every vector rotated by
    /// `R_x(psi)`, the scalars (motor rate, torque, power) kept.
    ///
    /// For a model with the axial rotation symmetry (`R(ψ) = Q R(0) Qᵀ`,
    /// [`crate::hydro::Hydrodynamics::axial_symmetry`]) and a DOF mask
    /// invariant under it ([`DofMask::invariant_under_x_turns`]), the
    /// force-free problem at phase `ψ` is the one at 0 turned by `Q`, and the
    /// actuation is along `x`, so its solution is the phase-0 solution turned
    /// by `ψ` (exact; tested against the direct solve).
    pub fn turned_about_x(&self, psi: f64) -> SwimState {
        let q = crate::hydro::rot_x(psi);
        SwimState {
            velocity: q * self.velocity,
            angular_velocity: q * self.angular_velocity,
            tail_angular_velocity: q * self.tail_angular_velocity,
            body_force: q * self.body_force,
            body_torque: q * self.body_torque,
            tail_force: q * self.tail_force,
            tail_torque: q * self.tail_torque,
            constraint_force: q * self.constraint_force,
            constraint_torque: q * self.constraint_torque,
            ..*self
        }
    }
}

/// The force-free problem of an actuation and a DOF mask: `M`, `e` and the
/// free components (see the module docs).
pub fn force_free_problem(act: &Actuation, dofs: &DofMask) -> Result<ForceFree> {
    if !act.omega.is_finite() {
        return Err(Error::input("actuation.frequency", "must be finite"));
    }
    // M (12×6) and e (12): m = M q + e ω.
    let mut mm = SMatrix::<f64, 12, 6>::zeros();
    let mut e = SVector::<f64, 12>::zeros();
    for i in 0..6 {
        mm[(i, i)] = 1.0;
    }
    for i in 0..3 {
        mm[(6 + i, i)] = 1.0;
    }
    match act.frame {
        ActuationFrame::Body => {
            for i in 0..3 {
                mm[(9 + i, 3 + i)] = 1.0;
            }
        }
        ActuationFrame::Lab => {
            // Tail rotation: x-spin prescribed; lateral rotations follow the body.
            mm[(10, 4)] = 1.0;
            mm[(11, 5)] = 1.0;
        }
    }
    e[9] = 1.0;
    Ok(ForceFree {
        basis: mm,
        drive: e,
        omega: act.omega,
        free: dofs.0,
    })
}

/// Solve the force-free problem for one grand resistance.
pub fn solve(r: &GrandResistance, act: &Actuation, dofs: &DofMask) -> Result<SwimState> {
    let p = force_free_problem(act, dofs)?;
    let (mm, e) = (p.basis, p.drive);
    // Pᵀ R: sum of the body and tail wrench rows.
    let rm = &r.0;
    let ptr: SMatrix<f64, 6, 12> = rm.fixed_rows::<6>(0) + rm.fixed_rows::<6>(6);
    let mut a: Matrix6 = ptr * mm;
    let mut b: Vector6<f64> = -(ptr * e) * act.omega;
    // Frozen DOFs: q_i = 0 (replace row and column by the identity).
    let scale = a.diagonal().abs().max().max(f64::MIN_POSITIVE);
    for i in 0..6 {
        if !dofs.0[i] {
            for j in 0..6 {
                a[(i, j)] = 0.0;
                a[(j, i)] = 0.0;
            }
            a[(i, i)] = scale;
            b[i] = 0.0;
        }
    }
    let lu = a.lu();
    let q = lu
        .solve(&b)
        .ok_or_else(|| Error::Singular("the swimmer's mobility problem has no unique solution (zero resistance in a free degree of freedom?)".into()))?;
    all_finite("swimming velocities", q.as_slice())?;
    // Condition check: a nearly singular system gives garbage, not an answer.
    let resid = (a * q - b).norm();
    if resid > 1e-8 * (b.norm() + (a.norm() * q.norm())).max(f64::MIN_POSITIVE) {
        return Err(Error::Singular(format!(
            "ill-conditioned mobility problem (residual {resid:.3e})"
        )));
    }
    let m = mm * q + e * act.omega;
    state(&p, &Motion { q, wrench: rm * m })
}

/// The force-free state at a configuration: the model's own force-free
/// solve ([`Hydrodynamics::force_free`]) where it has one, else [`solve`] of
/// its resistance.
pub fn solve_at(
    model: &dyn Hydrodynamics,
    config: &Configuration,
    act: &Actuation,
    dofs: &DofMask,
) -> Result<SwimState> {
    let p = force_free_problem(act, dofs)?;
    match model.force_free(config, &p)? {
        Some(motion) => {
            all_finite("swimming velocities", motion.q.as_slice())?;
            state(&p, &motion)
        }
        None => solve(&model.resistance(config)?, act, dofs),
    }
}

/// The swimming state of a solved motion: the parts' motions
/// `m = M q + e ω`, the fluid's wrenches `−R m`, and at a frozen component
/// the constraint `−W` of the total wrench `W`.
fn state(p: &ForceFree, motion: &Motion) -> Result<SwimState> {
    let q = motion.q;
    let m = p.basis * q + p.drive * p.omega;
    let w = -motion.wrench;
    let total: Vector6<f64> = w.fixed_rows::<6>(0) + w.fixed_rows::<6>(6);
    let mut constraint = Vector6::zeros();
    for i in 0..6 {
        if !p.free[i] {
            constraint[i] = -total[i];
        }
    }
    let velocity = Vector3::new(q[0], q[1], q[2]);
    let angular_velocity = Vector3::new(q[3], q[4], q[5]);
    let tail_angular_velocity = Vector3::new(m[9], m[10], m[11]);
    let motor_rate = m[9] - q[3];
    let tail_torque = Vector3::new(w[9], w[10], w[11]);
    let motor_torque = -tail_torque.x;
    let st = SwimState {
        velocity,
        angular_velocity,
        tail_angular_velocity,
        motor_rate,
        body_force: Vector3::new(w[0], w[1], w[2]),
        body_torque: Vector3::new(w[3], w[4], w[5]),
        tail_force: Vector3::new(w[6], w[7], w[8]),
        tail_torque,
        constraint_force: Vector3::new(constraint[0], constraint[1], constraint[2]),
        constraint_torque: Vector3::new(constraint[3], constraint[4], constraint[5]),
        motor_torque,
        motor_power: motor_torque * motor_rate,
    };
    all_finite("forces and torques", w.as_slice())?;
    Ok(st)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dof_parsing() {
        assert_eq!(DofMask::parse("6").unwrap(), DofMask::ALL);
        assert_eq!(DofMask::parse("tx,ty,tz,rx").unwrap(), DofMask::FOUR);
        assert_eq!(DofMask::FOUR.label(), "4");
        assert_eq!(DofMask::parse("tx, rx").unwrap().label(), "tx,rx");
        let e = DofMask::parse("tx,bogus").unwrap_err().to_string();
        assert!(e.contains("model.dofs") && e.contains("bogus"), "{e}");
        assert!(DofMask::parse("").is_err());
    }
}
