//! The conventions a result was computed with (frames, signs, units, the
//! fluid domain the model saw, the config's sections the run left out):
//! one block in every report, written once here.

use crate::problem::Problem;
use serde::Serialize;

/// The conventions a result was computed with.
#[derive(Debug, Clone, Serialize)]
pub struct Conventions {
    /// Model name.
    pub model: String,
    /// Actuation frame (`lab` or `body`).
    pub actuation_frame: String,
    /// Free DOFs.
    pub dofs: String,
    /// Local coefficient set.
    pub coefficients: String,
    /// Tail handedness.
    pub handedness: String,
    /// Frames and signs, in words.
    pub frames: &'static str,
    /// Unit system.
    pub units: String,
    /// The fluid domain the model saw, in words (`unbounded fluid`, a
    /// channel, a plane wall). An RFT model of a config with a `[channel]`
    /// says that it did not see it (the boundary-integral model does).
    pub domain: String,
    /// Config sections this run does not use, each with what uses it
    /// (`[thermal]` outside `brownian`, `[mesh]` outside the
    /// boundary-integral model): stated rather than silently ignored.
    pub unused: Vec<String>,
}

impl Conventions {
    /// `not used by this run: …` as a line of the human output ("" when
    /// every section is used).
    pub fn unused_line(&self) -> String {
        if self.unused.is_empty() {
            String::new()
        } else {
            format!("not used by this run: {}\n", self.unused.join("; "))
        }
    }
}

const FRAMES: &str = "swimmer frame: origin at body centre, x along the body axis, tail on +x; torques about the body centre; forces are those the fluid exerts; angular velocities in rad per time unit";

impl Conventions {
    /// Conventions of a problem.
    pub fn of(problem: &Problem, model: &str, units: &str) -> Self {
        Conventions {
            model: model.to_string(),
            actuation_frame: match problem.actuation.law {
                crate::swim::MotorLaw::Rate => {
                    format!("{:?}", problem.actuation.frame).to_lowercase()
                }
                crate::swim::MotorLaw::Torque(_) => "motor torque".into(),
                crate::swim::MotorLaw::Curve(_) => "motor torque-speed curve".into(),
                crate::swim::MotorLaw::Rigid => "none: body and tail rigid".into(),
            },
            dofs: problem.dofs.label(),
            coefficients: format!("{:?}", problem.rft.coefficients),
            handedness: problem
                .swimmer
                .tail
                .as_ref()
                .map_or("none (no tail)".into(), |t| {
                    format!("{:?}", t.handedness).to_lowercase()
                }),
            frames: FRAMES,
            units: units.to_string(),
            domain: domain(problem, model),
            unused: unused(problem, model),
        }
    }
}

/// [`Conventions::unused`]: the sections of the problem that the model
/// `model` and a deterministic command leave out.
fn unused(p: &Problem, model: &str) -> Vec<String> {
    let mut out = Vec::new();
    if p.thermal.is_some() {
        out.push(
            "[thermal] (thermal noise is used by `heliswim brownian`; this run is deterministic)"
                .to_string(),
        );
    }
    // The wall table checks the config's mesh against the one it was built
    // with: used there.
    if p.mesh != crate::config::MeshOptions::default()
        && !model.starts_with("bem")
        && model != "wall-table"
    {
        out.push(format!(
            "[mesh] (the boundary-integral resolution; the {model} model has no mesh)"
        ));
    }
    out
}

/// [`Conventions::domain`]: the channel or wall the model `model` (its
/// [`crate::hydro::Hydrodynamics::name`]) solves with, or a plain statement
/// that an RFT model leaves the config's channel out.
fn domain(p: &Problem, model: &str) -> String {
    let sees_walls = model.starts_with("bem") || model == "wall-table";
    match (&p.channel, &p.wall) {
        (Some(c), _) if sees_walls => format!(
            "channel {} × {} ({} ends)",
            crate::error::num(c.diameter),
            crate::error::num(c.length),
            if c.capped { "sealed" } else { "open" }
        ),
        (Some(_), _) => "unbounded fluid: RFT has no walls, so the config's [channel] is left out (it is used by `heliswim bem`; improved-RFT factors fitted in a channel carry its effect)".into(),
        (None, Some(w)) if sees_walls => format!(
            "plane wall {} from the body centre at the start",
            crate::error::num(w.distance)
        ),
        _ => "unbounded fluid".into(),
    }
}
