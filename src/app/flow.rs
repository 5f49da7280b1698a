//! `heliswim flow`: the fluid velocity around the swimmer at given points.
//!
//! The swimmer is placed at tail phase `ψ` with its force-free velocities
//! from the boundary-integral model (swimmer frame: origin at the body
//! centre, `x` along the body axis, tail on `+x`); the fluid is at rest at
//! infinity, or in the channel if the config has one. The velocity at a
//! point `x` is the single-layer potential of the solved surface densities,
//! `u(x) = 1/(8πμ) Σ_p ∫_p G(x, y) dS_y f_p` ([`crate::hydro::bem::velocity_at`]),
//! accurate to about a tenth of a panel from a surface. A point inside the
//! body or the tail is reported as inside, with no velocity.
//!
//! With `tail_rotating = false` the swimming velocities are imposed on body
//! and tail with the tail not spinning relative to the body: the swimmer is
//! dragged and carries a net force (the paper's Fig. 5(a)). In the
//! `swimmer` frame the body's translation is subtracted (the co-moving view
//! of the paper's figures); in the `lab` frame the velocities are the fluid's.

use super::{BemOverrides, Loaded, Progress};
use crate::error::{Error, Result};
use crate::hydro::bem::swimmer::flow_field;
use crate::hydro::{Configuration, Hydrodynamics};
use nalgebra::Vector3;
use serde::Serialize;
use std::fmt::Write as _;

/// Frame of the reported velocities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FlowFrame {
    /// The fluid's velocity (at rest far away).
    #[default]
    Lab,
    /// The body's translation subtracted.
    Swimmer,
}

/// What to compute.
#[derive(Debug, Clone, Default)]
pub struct FlowRequest {
    /// Points in the swimmer frame (origin at the body centre).
    pub points: Vec<[f64; 3]>,
    /// The tail spins (the swimming case) or not (dragged, Fig. 5(a)).
    pub tail_not_rotating: bool,
    /// Tail phase `ψ` (rad).
    pub phase: f64,
    /// Frame of the velocities.
    pub frame: FlowFrame,
    /// Mesh, channel and solver overrides.
    pub overrides: BemOverrides,
}

/// The flow at the points (JSON of `heliswim flow`).
#[derive(Debug, Clone, Serialize)]
pub struct FlowReport {
    /// Input source.
    pub source: String,
    /// Unit system in words.
    pub units: String,
    /// Tail phase (rad).
    pub phase: f64,
    /// Whether the tail spins.
    pub tail_rotating: bool,
    /// Frame of `velocity`.
    pub frame: FlowFrame,
    /// The body's velocity and angular velocity (swimmer frame).
    pub body_velocity: [f64; 3],
    /// The body's angular velocity (rad per time unit).
    pub body_angular_velocity: [f64; 3],
    /// The tail's angular velocity (rad per time unit).
    pub tail_angular_velocity: [f64; 3],
    /// Net force the fluid exerts on the swimmer (zero when it swims freely).
    pub net_force: [f64; 3],
    /// The points, as given.
    pub points: Vec<[f64; 3]>,
    /// Fluid velocity at each point, `null` inside a part.
    pub velocity: Vec<Option<[f64; 3]>>,
    /// `body` or `tail` for a point inside that part, `null` in the fluid.
    pub inside: Vec<Option<&'static str>>,
    /// Unknowns of the boundary-integral solve.
    pub unknowns: usize,
    /// Seconds.
    pub seconds: f64,
}

/// Whether `x` lies inside the tail's tube (hemispherical ends) at phase `psi`:
/// its distance to the centreline, sampled at 4,000 points per axial length
/// plus the segments between them, is below the tube radius.
fn inside_tail(h: &crate::geometry::Helix, psi: f64, x: &Vector3<f64>) -> bool {
    let n = 4000;
    let mut prev = h.position(0.0, psi);
    for i in 1..=n {
        let next = h.position(h.length * i as f64 / n as f64, psi);
        let d = next - prev;
        let t = ((x - prev).dot(&d) / d.norm_squared().max(1e-300)).clamp(0.0, 1.0);
        if (x - (prev + d * t)).norm() < h.radius {
            return true;
        }
        prev = next;
    }
    false
}

/// The flow around the swimmer at `req.points`.
pub fn flow(input: &Loaded, req: &FlowRequest, progress: &dyn Progress) -> Result<FlowReport> {
    let t = std::time::Instant::now();
    crate::error::finite("--phase", req.phase)?;
    if req.points.is_empty() {
        return Err(Error::input("--points", "no points given"));
    }
    for (i, p) in req.points.iter().enumerate() {
        if p.iter().any(|v| !v.is_finite()) {
            return Err(Error::input(
                format!("--points (row {})", i + 1),
                "coordinates must be finite",
            ));
        }
    }
    let mut config = input.config.clone();
    req.overrides.apply(&mut config)?;
    let p = super::problem(&config)?;
    if p.wall.is_some() {
        return Err(Error::input(
            "wall",
            "flow fields above a plane wall are not supported yet: remove [wall]",
        ));
    }
    progress.begin(2, "solving the swimmer's motion");
    let model = p.bem_model();
    progress.finish();
    let model = model?;
    let r = model.resistance(&Configuration::at_phase(req.phase))?;
    let st = crate::swim::solve(&r, &p.actuation, &p.dofs)?;
    let body = (st.velocity, st.angular_velocity);
    let tail = if req.tail_not_rotating {
        body
    } else {
        (st.velocity, st.tail_angular_velocity)
    };
    // The fluid's force on the parts for these motions: −R · motion.
    let mut m = nalgebra::SVector::<f64, 12>::zeros();
    for k in 0..3 {
        m[k] = body.0[k];
        m[3 + k] = body.1[k];
        m[6 + k] = tail.0[k];
        m[9 + k] = tail.1[k];
    }
    let w = -(r.0 * m);
    let net_force = [w[0] + w[6], w[1] + w[7], w[2] + w[8]];
    progress.begin(req.points.len() as u64, "evaluating the flow");
    let pts: Vec<Vector3<f64>> = req.points.iter().map(|p| Vector3::from(*p)).collect();
    let inside: Vec<Option<&'static str>> = pts
        .iter()
        .map(|x| {
            if p.swimmer.body.contains(x) {
                Some("body")
            } else if inside_tail(&p.swimmer.tail, req.phase, x) {
                Some("tail")
            } else {
                None
            }
        })
        .collect();
    let fluid: Vec<Vector3<f64>> = pts
        .iter()
        .zip(&inside)
        .filter(|(_, i)| i.is_none())
        .map(|(x, _)| *x)
        .collect();
    let u = flow_field(
        &p.swimmer,
        p.viscosity,
        &p.mesh,
        p.channel.as_ref(),
        req.phase,
        body,
        tail,
        &fluid,
    )?;
    progress.finish();
    let shift = match req.frame {
        FlowFrame::Lab => Vector3::zeros(),
        FlowFrame::Swimmer => st.velocity,
    };
    let mut it = u.into_iter();
    let velocity: Vec<Option<[f64; 3]>> = inside
        .iter()
        .map(|i| match i {
            Some(_) => None,
            None => it.next().map(|v| {
                let v = v - shift;
                [v.x, v.y, v.z]
            }),
        })
        .collect();
    let all: Vec<f64> = velocity.iter().flatten().flatten().copied().collect();
    crate::error::all_finite("flow velocity", &all)?;
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    Ok(FlowReport {
        source: input.source.clone(),
        units: input.units.clone(),
        phase: req.phase,
        tail_rotating: !req.tail_not_rotating,
        frame: req.frame,
        body_velocity: v3(&st.velocity),
        body_angular_velocity: v3(&st.angular_velocity),
        tail_angular_velocity: v3(&tail.1),
        net_force,
        points: req.points.clone(),
        velocity,
        inside,
        unknowns: model.unknowns,
        seconds: t.elapsed().as_secs_f64(),
    })
}

impl FlowReport {
    /// Human-readable table.
    pub fn human(&self) -> String {
        let mut s = format!(
            "heliswim flow — {} — phase {:.4} rad, tail {}, {} frame ({} unknowns, {:.2} s)\n  units: {}\n  body velocity {:.6e} {:.6e} {:.6e}; net force on the swimmer {:.3e} {:.3e} {:.3e}\n\n  {:>13} {:>13} {:>13}   {:>13} {:>13} {:>13}\n",
            self.source,
            self.phase,
            if self.tail_rotating {
                "rotating"
            } else {
                "not rotating (dragged)"
            },
            match self.frame {
                FlowFrame::Lab => "lab",
                FlowFrame::Swimmer => "swimmer",
            },
            self.unknowns,
            self.seconds,
            self.units,
            self.body_velocity[0],
            self.body_velocity[1],
            self.body_velocity[2],
            self.net_force[0],
            self.net_force[1],
            self.net_force[2],
            "x",
            "y",
            "z",
            "u",
            "v",
            "w"
        );
        for ((p, v), i) in self.points.iter().zip(&self.velocity).zip(&self.inside) {
            let _ = write!(s, "  {:>13.5e} {:>13.5e} {:>13.5e}   ", p[0], p[1], p[2]);
            let _ = match (v, i) {
                (Some(v), _) => writeln!(s, "{:>13.5e} {:>13.5e} {:>13.5e}", v[0], v[1], v[2]),
                (None, Some(part)) => writeln!(s, "(inside the {part})"),
                (None, None) => writeln!(s, "—"),
            };
        }
        s
    }
}

/// Points from a CSV file with header `x,y,z` (swimmer frame).
pub fn read_points(path: &std::path::Path) -> Result<Vec<[f64; 3]>> {
    let field = format!("--points {}", path.display());
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| Error::input(&field, e.to_string()))?;
    let h = r
        .headers()
        .map_err(|e| Error::input(&field, e.to_string()))?
        .clone();
    let cols: Vec<&str> = h.iter().collect();
    if cols != ["x", "y", "z"] {
        return Err(Error::input(
            &field,
            format!("the header must be `x,y,z` (got `{}`)", cols.join(",")),
        ));
    }
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| Error::input(&field, e.to_string()))?;
        let mut p = [0.0; 3];
        for (k, v) in p.iter_mut().enumerate() {
            let s = rec.get(k).unwrap_or("");
            *v = s.parse().map_err(|_| {
                Error::input(&field, format!("row {}: `{s}` is not a number", i + 2))
            })?;
        }
        out.push(p);
    }
    Ok(out)
}
