//! Closed-loop control: a swimmer advanced one step at a time under a
//! command chosen from its current state.
//!
//! A [`Simulator`] holds a validated problem, its hydrodynamic model and
//! the swimmer's state (lab position of the body centre, orientation
//! quaternion, tail phase, time, the commanded field's phase, and the
//! velocities at that state). [`Simulator::step`] advances it by exactly
//! `dt` under a [`Command`]; [`Simulators`] steps many independent
//! swimmers in parallel (reinforcement learning, Monte-Carlo control
//! studies).
//!
//! # Commands
//! A command replaces, for one step, what the config prescribes; a part
//! left `None` is the config's own, so a run of steps with
//! [`Command::default`] is `heliswim trajectory` of the config.
//!
//! * **Field** (lab frame; needs a `[magnet]`): [`FieldCommand::Rotating`]
//!   `B = |B| [cos c · a + sin c (cos φ · e₁ + sin φ · e₂)]` with the
//!   basis `(e₁, e₂, a)` of [`Field::rotating`] for the axis `a`, cone `c`
//!   (π/2: a planar field) and the in-plane direction `cos φ · e₁ + sin φ ·
//!   e₂` turning at `2π f` (`f ≥ 0`: the axis carries the sense). The
//!   field's plane — its axis and in-plane direction, a [`FieldFrame`] —
//!   is part of the state and carries over from step to step: a steady
//!   command is a steady field (the config's rotating field, when it is the
//!   same), and a new axis turns the plane by the smallest rotation taking
//!   the old axis to the new one, so that the field's direction changes as
//!   little as the axis does (a coil system turning its field, not
//!   jumping). Before any rotating field the plane is the config's field's
//!   (or, without one, that of a field about lab `x`).
//!   [`FieldCommand::Static`] `B = |B| d̂`. A strength left `None` is the
//!   config's `field.strength`.
//! * **Motor** (a motor-driven swimmer only): [`MotorCommand::Rate`] the
//!   rate `f` (turns per time unit, signed: negative reverses the motor)
//!   in the config's `actuation.frame`, or [`MotorCommand::Torque`] its
//!   torque on the tail about `+x` (force × length).
//! * **Force, torque**: a wrench on the body (lab frame; the force at the
//!   body centre, the torque about it), added to the config's loads (an
//!   optical trap, a field gradient, a tether).
//!
//! # Stepping
//! Without noise a step integrates the kinematics of
//! [`crate::kinematics`] with the trajectory's Dormand–Prince 5(4) to the
//! simulator's tolerances, landing exactly on `t + dt` (the step-size
//! proposal carries over between steps). With thermal noise (`[thermal]`
//! in the config) in free space the step is `n` sub-steps of the
//! stochastic scheme of [`crate::kinematics::brownian`] (its noise, its
//! tumbles), with the deterministic part at the sub-step's midpoint (the
//! explicit midpoint rule, second order without noise) so that external
//! loads and commanded fields are followed within the sub-step; above a
//! plane wall with the wall table, sub-steps of the near-wall walk
//! ([`crate::kinematics::brownian_wall::WallBrownian::step`], with its
//! drift `kT ∇·M`); the sub-step is at most [`Simulator::noise_substep`].
//!
//! A contact (a wall, or a wall table's range left) ends the episode: the
//! step returns the reason and keeps the last state reached; the next step
//! is refused until [`Simulator::reset`].

mod batch;
pub mod response;
mod simulator;

pub use batch::Simulators;
pub use response::{Drive, Response, Velocities};
pub use simulator::{Options, Simulator, Start, State};

use crate::error::{Error, Result, num};
use crate::external::Field;
use nalgebra::Vector3;

/// A magnetic field commanded for one step (lab frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldCommand {
    /// A field turning about `axis` at `frequency` (see the module docs).
    Rotating {
        /// Rotation axis `a` (lab frame; any non-zero length).
        axis: Vector3<f64>,
        /// `f ≥ 0` (turns per time unit).
        frequency: f64,
        /// `|B|`; `None`: the config's `field.strength`.
        strength: Option<f64>,
        /// Angle `c` between `B` and the axis (rad, `0 < c ≤ π/2`);
        /// `None`: π/2.
        cone: Option<f64>,
    },
    /// A constant field `|B| d̂`.
    Static {
        /// Direction `d` (lab frame; any non-zero length).
        direction: Vector3<f64>,
        /// `|B|`; `None`: the config's `field.strength`.
        strength: Option<f64>,
    },
}

/// A motor command for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotorCommand {
    /// Prescribed rate `f` (turns per time unit, signed), in the config's
    /// actuation frame.
    Rate(f64),
    /// Prescribed torque on the tail about `+x` (force × length, signed).
    Torque(f64),
}

/// What a controller sets for one step (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// The field; `None`: the config's `[field]` (or none).
    pub field: Option<FieldCommand>,
    /// The motor; `None`: the config's `[actuation]`.
    pub motor: Option<MotorCommand>,
    /// Force on the body at its centre (lab frame).
    pub force: Vector3<f64>,
    /// Torque on the body about its centre (lab frame).
    pub torque: Vector3<f64>,
}

fn finite3(field: &str, v: &Vector3<f64>) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(Error::input(
                format!("{field}[{i}]"),
                format!("must be finite (got {})", num(*x)),
            ));
        }
    }
    Ok(())
}

fn unit(field: &str, v: &Vector3<f64>) -> Result<Vector3<f64>> {
    finite3(field, v)?;
    let n = v.norm();
    if n == 0.0 || !n.is_finite() {
        return Err(Error::input(field, "must be a non-zero vector"));
    }
    Ok(v / n)
}

fn strength(given: Option<f64>, config: Option<f64>) -> Result<f64> {
    let s = match (given, config) {
        (Some(s), _) => s,
        (None, Some(s)) => s,
        (None, None) => {
            return Err(Error::input(
                "field.strength",
                "the config has no field to take the strength from: give one",
            ));
        }
    };
    if !s.is_finite() || s < 0.0 {
        return Err(Error::input(
            "field.strength",
            format!("must be a finite number ≥ 0 (got {})", num(s)),
        ));
    }
    Ok(s)
}

/// The commanded field's plane carried from step to step (lab frame): its
/// rotation axis `a` and its in-plane direction `u` now (unit, `u ⟂ a`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldFrame {
    /// Rotation axis `a`.
    pub axis: Vector3<f64>,
    /// In-plane direction `u` of the field now.
    pub direction: Vector3<f64>,
}

impl FieldFrame {
    /// The frame of a field about `axis` at its start: `u = e₁` of
    /// [`Field::rotating`].
    pub fn of_axis(axis: Vector3<f64>) -> FieldFrame {
        match Field::rotating(1.0, 0.0, axis, std::f64::consts::FRAC_PI_2) {
            Field::Rotating { axis, e1, .. } => FieldFrame {
                axis,
                direction: e1,
            },
            _ => unreachable!("Field::rotating builds a rotating field"),
        }
    }

    /// This frame turned by the smallest rotation taking its axis to `new`
    /// (unit): the field's direction turns with its plane (a half turn
    /// about `u` when `new` is the opposite axis).
    pub fn turned_to(&self, new: &Vector3<f64>) -> FieldFrame {
        let r = nalgebra::UnitQuaternion::rotation_between(&self.axis, new).unwrap_or_else(|| {
            nalgebra::UnitQuaternion::from_axis_angle(
                &nalgebra::Unit::new_normalize(self.direction),
                std::f64::consts::PI,
            )
        });
        let u = r * self.direction;
        // Re-orthonormalise against the new axis (rounding).
        let u = (u - new * u.dot(new)).normalize();
        FieldFrame {
            axis: *new,
            direction: u,
        }
    }

    /// The frame after the field has turned by `angle` about its axis.
    pub fn advanced(&self, angle: f64) -> FieldFrame {
        let (s, c) = angle.sin_cos();
        FieldFrame {
            axis: self.axis,
            direction: self.direction * c + self.axis.cross(&self.direction) * s,
        }
    }
}

impl FieldCommand {
    /// The field over a step starting at `t0` with the field's plane at
    /// `frame` (see the module docs), checked, and the plane it starts the
    /// step in; `config_strength` is the config's `|B|` for a strength left
    /// out.
    pub fn field(
        &self,
        t0: f64,
        frame: &FieldFrame,
        config_strength: Option<f64>,
    ) -> Result<(Field, FieldFrame)> {
        match *self {
            FieldCommand::Static {
                direction,
                strength: s,
            } => {
                let d = unit("field.direction", &direction)?;
                let b = Field::Static(d * strength(s, config_strength)?);
                // The plane keeps its axis; its direction is the static
                // field's where that is not along the axis.
                let inplane = d - frame.axis * d.dot(&frame.axis);
                let next = if inplane.norm() > 1e-9 {
                    FieldFrame {
                        axis: frame.axis,
                        direction: inplane.normalize(),
                    }
                } else {
                    *frame
                };
                Ok((b, next))
            }
            FieldCommand::Rotating {
                axis,
                frequency,
                strength: s,
                cone,
            } => {
                let a = unit("field.axis", &axis)?;
                if !frequency.is_finite() || frequency < 0.0 {
                    return Err(Error::input(
                        "field.frequency",
                        format!(
                            "must be a finite number ≥ 0 (got {}); the axis carries the sense: turn it to −axis to reverse",
                            num(frequency)
                        ),
                    ));
                }
                let c = cone.unwrap_or(std::f64::consts::FRAC_PI_2);
                if !(c > 0.0 && c <= std::f64::consts::FRAC_PI_2) {
                    return Err(Error::input(
                        "field.cone",
                        format!("must be in (0, π/2] rad (got {})", num(c)),
                    ));
                }
                let s = strength(s, config_strength)?;
                let start = if (frame.axis - a).norm() == 0.0 {
                    *frame
                } else {
                    frame.turned_to(&a)
                };
                let omega = 2.0 * std::f64::consts::PI * frequency;
                // `Field::at(t)` turns from `e₁` at t = 0: put the step's
                // start direction at t₀.
                let e1 = start.advanced(-omega * t0).direction;
                Ok((
                    Field::Rotating {
                        strength: s,
                        omega,
                        axis: a,
                        e1,
                        e2: a.cross(&e1),
                        cone: c,
                    },
                    start,
                ))
            }
        }
    }

    /// `2π f` (rad per time unit) of a rotating field; 0 for a static one.
    pub fn omega(&self) -> f64 {
        match self {
            FieldCommand::Rotating { frequency, .. } => 2.0 * std::f64::consts::PI * frequency,
            FieldCommand::Static { .. } => 0.0,
        }
    }
}

impl Command {
    /// Check the parts that need no problem: finite force and torque, a
    /// finite motor command.
    pub fn check(&self) -> Result<()> {
        finite3("force", &self.force)?;
        finite3("torque", &self.torque)?;
        match self.motor {
            Some(MotorCommand::Rate(f)) if !f.is_finite() => Err(Error::input(
                "motor.frequency",
                format!("must be finite (got {})", num(f)),
            )),
            Some(MotorCommand::Torque(t)) if !t.is_finite() => Err(Error::input(
                "motor.torque",
                format!("must be finite (got {})", num(t)),
            )),
            _ => Ok(()),
        }
    }
}
