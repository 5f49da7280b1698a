//! Validation of the swimmer's drive and loads: `[tail]` with
//! `[actuation]` (or neither: a passive body), and `[magnet]`, `[field]`,
//! `[gravity]` with the parts' densities.

use crate::config::{ActuationKind, Config, FieldConfig, FieldKind, ModelKind};
use crate::error::{Error, Result, num, positive};
use crate::external::{ExternalLoads, Field, Gravity, Magnet, PartMass};
use crate::geometry::{Body, Helix, Swimmer};
use crate::swim::{Actuation, ActuationFrame, MotorLaw, TorqueSpeed};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// A finite, non-zero 3-vector named `field`.
fn direction(field: &str, v: [f64; 3]) -> Result<Vector3<f64>> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(Error::input(format!("{field}[{i}]"), "must be finite"));
        }
    }
    let v = Vector3::from(v);
    if v.norm() == 0.0 {
        return Err(Error::input(field, "must be a non-zero vector"));
    }
    Ok(v)
}

/// A finite 3-vector named `field`.
fn vector(field: &str, v: [f64; 3]) -> Result<Vector3<f64>> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(Error::input(format!("{field}[{i}]"), "must be finite"));
        }
    }
    Ok(Vector3::from(v))
}

/// The swimmer (body with its tail, or the passive body), its actuation
/// and the drive's frequency ([`crate::problem::Problem::frequency`]).
pub(super) fn swimmer_and_actuation(
    config: &Config,
    body: Body,
    attachment: super::Attachment,
) -> Result<(Swimmer, Actuation, f64)> {
    let field_frequency = || {
        config
            .field
            .as_ref()
            .filter(|f| f.kind == FieldKind::Rotating)
            .and_then(|f| f.frequency)
            .unwrap_or(0.0)
    };
    let (t, a) = match (&config.tail, &config.actuation) {
        (Some(t), Some(a)) => (t, a),
        (Some(_), None) => {
            return Err(Error::input(
                "actuation",
                "a [tail] needs an [actuation] table: a motor (frequency, torque or torque_speed) or kind = \"magnetic\"",
            ));
        }
        (None, Some(_)) => {
            return Err(Error::input(
                "actuation",
                "a passive body (no [tail]) has nothing to actuate: remove [actuation] or add a [tail]",
            ));
        }
        (None, None) => {
            if config.model.kind != ModelKind::Rft {
                return Err(Error::input(
                    "model.kind",
                    "a passive body (no [tail]) takes kind = \"rft\" (its closed-form or boundary-integral body resistance); the improved RFT and the wall table describe a body with its tail",
                ));
            }
            let f = field_frequency();
            return Ok((
                Swimmer::passive(body),
                Actuation {
                    omega: 2.0 * PI * f,
                    frame: ActuationFrame::Body,
                    law: MotorLaw::Rigid,
                },
                f,
            ));
        }
    };
    let tail = Helix::of_tail(t)?;
    let gap = t.gap.unwrap_or(t.radius);
    if gap == 0.0 {
        return Err(Error::input(
            "tail.gap",
            "is 0: the tail tube would touch the body it turns against (a sliding contact, whose friction is not modelled and where the Stokes stresses diverge); give a clearance > 0 (default: the tail radius)",
        ));
    }
    // Only a tail that a motor turns on the axis must start on the axis: a
    // magnetic swimmer's tail is rigidly joined to its body (a straight
    // connector, its moment turning both), and a part alone in the fluid
    // has no shaft to meet.
    let motor_driven = a.kind == ActuationKind::Motor && attachment == super::Attachment::Motor;
    if t.ramp == 0.0 && t.amplitude > 0.0 && motor_driven {
        return Err(Error::input(
            "tail.ramp",
            format!(
                "is 0: the tail's centreline would start {} off the axis, detached from the motor shaft there; give ramp > 0 (the paper's 0.1: the amplitude grows from 0 over ramp × length, eq. 4)",
                t.amplitude
            ),
        ));
    }
    let swimmer = Swimmer::new(body, tail, gap)?;
    let given = [
        ("actuation.frequency", a.frequency.is_some()),
        ("actuation.torque", a.torque.is_some()),
        ("actuation.torque_speed", a.torque_speed.is_some()),
    ];
    let (actuation, f) = match a.kind {
        ActuationKind::Magnetic => {
            if let Some((key, _)) = given.iter().find(|(_, g)| *g) {
                return Err(Error::input(
                    *key,
                    "not with kind = \"magnetic\": body and tail are joined and the [field] turns them (its frequency is the drive's)",
                ));
            }
            if config.magnet.is_none() {
                return Err(Error::input(
                    "magnet",
                    "actuation.kind = \"magnetic\" needs a [magnet] (moment = [mx, my, mz])",
                ));
            }
            if config.field.is_none() {
                return Err(Error::input(
                    "field",
                    "actuation.kind = \"magnetic\" needs a [field] to turn the magnet",
                ));
            }
            let f = field_frequency();
            (
                Actuation {
                    omega: 2.0 * PI * f,
                    frame: ActuationFrame::Body,
                    law: MotorLaw::Rigid,
                },
                f,
            )
        }
        ActuationKind::Motor => {
            match given.iter().filter(|(_, g)| *g).count() {
                0 => {
                    return Err(Error::input(
                        "actuation.frequency",
                        "a motor needs one of frequency (a fixed rate, Hz), torque (a fixed torque) or torque_speed (a curve [[rate_hz, torque], ...])",
                    ));
                }
                1 => {}
                _ => {
                    return Err(Error::input(
                        given
                            .iter()
                            .filter(|(_, g)| *g)
                            .nth(1)
                            .map_or("actuation", |g| g.0),
                        "give one of actuation.frequency, actuation.torque, actuation.torque_speed",
                    ));
                }
            }
            if let Some(f) = a.frequency {
                if !f.is_finite() || f == 0.0 {
                    return Err(Error::input(
                        "actuation.frequency",
                        format!("must be finite and non-zero (got {})", num(f)),
                    ));
                }
                (Actuation::rate(2.0 * PI * f, a.frame), f)
            } else if let Some(tau) = a.torque {
                if !tau.is_finite() || tau == 0.0 {
                    return Err(Error::input(
                        "actuation.torque",
                        format!("must be finite and non-zero (got {})", num(tau)),
                    ));
                }
                (
                    Actuation {
                        omega: 0.0,
                        frame: ActuationFrame::Body,
                        law: MotorLaw::Torque(tau),
                    },
                    0.0,
                )
            } else {
                let pts: Vec<(f64, f64)> = a
                    .torque_speed
                    .as_deref()
                    .unwrap_or_default()
                    .iter()
                    .map(|p| (2.0 * PI * p[0], p[1]))
                    .collect();
                (
                    Actuation {
                        omega: 0.0,
                        frame: ActuationFrame::Body,
                        law: MotorLaw::Curve(TorqueSpeed::new("actuation.torque_speed", &pts)?),
                    },
                    0.0,
                )
            }
        }
    };
    Ok((swimmer, actuation, f))
}

/// The field of a `[field]` table (`None` for a table, read later).
fn field(c: &FieldConfig) -> Result<Option<Field>> {
    let only = |key: &str, present: bool, kinds: &str| -> Result<()> {
        if present {
            Err(Error::input(
                format!("field.{key}"),
                format!("only with kind = {kinds}"),
            ))
        } else {
            Ok(())
        }
    };
    let strength = || -> Result<f64> {
        let s = c
            .strength
            .ok_or_else(|| Error::input("field.strength", "required: |B| (T in an SI config)"))?;
        positive("field.strength", s)
    };
    Ok(match c.kind {
        FieldKind::Static => {
            only("frequency", c.frequency.is_some(), "\"rotating\"")?;
            only("axis", c.axis.is_some(), "\"rotating\"")?;
            only("cone_angle", c.cone_angle.is_some(), "\"rotating\"")?;
            only("table", c.table.is_some(), "\"table\"")?;
            let d = c.direction.ok_or_else(|| {
                Error::input(
                    "field.direction",
                    "required for kind = \"static\" (lab frame)",
                )
            })?;
            Some(Field::Static(
                direction("field.direction", d)?.normalize() * strength()?,
            ))
        }
        FieldKind::Rotating => {
            only("direction", c.direction.is_some(), "\"static\"")?;
            only("table", c.table.is_some(), "\"table\"")?;
            let f = c.frequency.ok_or_else(|| {
                Error::input(
                    "field.frequency",
                    "required for kind = \"rotating\" (Hz; positive turns right-handed about field.axis)",
                )
            })?;
            if !f.is_finite() || f == 0.0 {
                return Err(Error::input(
                    "field.frequency",
                    format!("must be finite and non-zero (got {})", num(f)),
                ));
            }
            let axis = c.axis.ok_or_else(|| {
                Error::input("field.axis", "required for kind = \"rotating\" (lab frame)")
            })?;
            let cone = c.cone_angle.unwrap_or(90.0);
            if !(cone > 0.0 && cone <= 180.0) {
                return Err(Error::input(
                    "field.cone_angle",
                    format!(
                        "must be in (0, 180] degrees (got {}): 90 turns the field in the plane normal to the axis",
                        num(cone)
                    ),
                ));
            }
            Some(Field::rotating(
                strength()?,
                f,
                direction("field.axis", axis)?,
                cone.to_radians(),
            ))
        }
        FieldKind::Table => {
            for (key, present) in [
                ("strength", c.strength.is_some()),
                ("direction", c.direction.is_some()),
                ("frequency", c.frequency.is_some()),
                ("axis", c.axis.is_some()),
                ("cone_angle", c.cone_angle.is_some()),
            ] {
                if present {
                    return Err(Error::input(
                        format!("field.{key}"),
                        "not with kind = \"table\": the table gives B(t)",
                    ));
                }
            }
            if c.table.is_none() {
                return Err(Error::input(
                    "field.table",
                    "required for kind = \"table\": a CSV t,Bx,By,Bz",
                ));
            }
            None
        }
    })
}

/// The external loads of a config: magnet, field, gravity with the parts'
/// masses (volumes and centroids from the geometry).
pub(super) fn loads(config: &Config, swimmer: &Swimmer) -> Result<ExternalLoads> {
    let magnet = match &config.magnet {
        None => None,
        Some(m) => {
            let on_tail = m.part == crate::config::Part::Tail;
            if on_tail && swimmer.tail.is_none() {
                return Err(Error::input(
                    "magnet.part",
                    "is \"tail\" but the config has no [tail]",
                ));
            }
            Some(Magnet {
                moment: vector("magnet.moment", m.moment)?,
                on_tail,
            })
        }
    };
    let field = match &config.field {
        None => None,
        Some(f) => field(f)?,
    };
    if config.field.is_some() != config.magnet.is_some() {
        return Err(if config.magnet.is_some() {
            Error::input(
                "field",
                "a [magnet] needs a [field] to act on it (or remove the [magnet])",
            )
        } else {
            Error::input(
                "magnet",
                "a [field] acts only on a [magnet]: give magnet.moment (or remove the [field])",
            )
        });
    }
    let tail_cfg = config.tail.as_ref();
    let gravity = match &config.gravity {
        None => {
            for (key, given) in [
                ("body.density", config.body.density.is_some()),
                (
                    "body.centre_of_mass_offset",
                    config.body.centre_of_mass_offset.is_some(),
                ),
                (
                    "tail.density",
                    tail_cfg.is_some_and(|t| t.density.is_some()),
                ),
            ] {
                if given {
                    return Err(Error::input(
                        key,
                        "only used with [gravity] (acceleration = [gx, gy, gz])",
                    ));
                }
            }
            None
        }
        Some(g) => {
            let acceleration = vector("gravity.acceleration", g.acceleration)?;
            let rho_f = config.fluid.density.ok_or_else(|| {
                Error::input("fluid.density", "required with [gravity] (the buoyancy)")
            })?;
            let rho_b = config
                .body
                .density
                .ok_or_else(|| Error::input("body.density", "required with [gravity]"))?;
            positive("body.density", rho_b)?;
            let vb = swimmer.body.volume();
            let cb = Vector3::new(swimmer.body.centroid_x(), 0.0, 0.0);
            let offset = vector(
                "body.centre_of_mass_offset",
                config.body.centre_of_mass_offset.unwrap_or([0.0; 3]),
            )?;
            let body = PartMass {
                mass: rho_b * vb,
                displaced: rho_f * vb,
                centroid: cb,
                centre_of_mass: cb + offset,
            };
            let tail = match (&swimmer.tail, tail_cfg) {
                (Some(h), Some(t)) => {
                    let rho_t = t.density.ok_or_else(|| {
                        Error::input(
                            "tail.density",
                            "required with [gravity] (give the fluid's density for a neutrally buoyant tail)",
                        )
                    })?;
                    positive("tail.density", rho_t)?;
                    let (vt, ct) = h.volume_and_centroid(0.0);
                    Some(PartMass {
                        mass: rho_t * vt,
                        displaced: rho_f * vt,
                        centroid: ct,
                        centre_of_mass: ct,
                    })
                }
                _ => None,
            };
            Some(Gravity {
                acceleration,
                body,
                tail,
            })
        }
    };
    Ok(ExternalLoads {
        magnet,
        field,
        gravity,
    })
}
