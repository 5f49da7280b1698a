//! `heliswim u-turn`: a magnetotactic swimmer's U-turn when its static
//! field reverses, against the alignment law ([`crate::analysis::u_turn`]).

use super::report::Conventions;
use super::{Loaded, Progress, count};
use crate::analysis::u_turn::{UTurn, u_turn as run};
use crate::error::{Result, positive};
use crate::problem::ModelSpec;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of the `u-turn` command.
#[derive(Debug, Clone, Serialize)]
pub struct UTurnRequest {
    /// Model: `"rft"` or `"bem"`.
    pub model: String,
    /// Initial tilt `δ` of the moment from the field before it reverses
    /// (degrees): the seed of the turn, and where it counts as done.
    pub initial_angle: f64,
    /// Output intervals over three predicted U-turn times.
    pub samples: usize,
    /// Plot the path (.svg or .png).
    #[serde(skip)]
    pub plot: Option<PathBuf>,
}

impl Default for UTurnRequest {
    fn default() -> Self {
        UTurnRequest {
            model: "rft".into(),
            initial_angle: 5.0,
            samples: 3000,
            plot: None,
        }
    }
}

/// The `u-turn` report (JSON).
#[derive(Debug, Clone, Serialize)]
pub struct UTurnReport {
    /// Input source.
    pub source: String,
    /// Conventions.
    pub conventions: Conventions,
    /// The measured and predicted turn.
    #[serde(flatten)]
    pub turn: UTurn,
    /// `time / predicted_time − 1`.
    pub time_error: f64,
    /// `diameter / predicted_diameter − 1` (absent without a swimming speed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diameter_error: Option<f64>,
    /// The plot written, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub written: Option<PathBuf>,
}

/// `heliswim u-turn`.
pub fn u_turn(input: &Loaded, req: &UTurnRequest, progress: &dyn Progress) -> Result<UTurnReport> {
    let spec = ModelSpec::parse("--model", &req.model)?;
    positive("--initial-angle", req.initial_angle)?;
    count(
        "--samples",
        req.samples,
        16,
        super::rft::MAX_SAMPLES,
        "too many samples to keep",
    )?;
    if let Some(path) = &req.plot {
        crate::output::plot::check_format(path)?;
    }
    let p = super::problem_with_loads(&input.config)?;
    let model = p.model(spec)?;
    progress.begin(0, "U-turn");
    let turn = run(
        model.as_ref(),
        &p,
        req.initial_angle.to_radians(),
        req.samples,
    )?;
    progress.finish();
    if let Some(path) = &req.plot {
        let system = crate::output::units::System::from_label(&input.units);
        // The path in the plane of the field (its direction, lab) and the turn.
        let pts: Vec<(f64, f64)> = {
            let p0 = turn.path[0];
            let end = turn.path[turn.path.len() - 1];
            let disp = nalgebra::Vector3::new(end[0] - p0[0], end[1] - p0[1], end[2] - p0[2]);
            let field = match &p.loads.field {
                Some(crate::external::Field::Static(b)) => b.normalize(),
                _ => nalgebra::Vector3::x(),
            };
            let side = disp - field * disp.dot(&field);
            let side = if side.norm() > 0.0 {
                side.normalize()
            } else {
                nalgebra::Vector3::y()
            };
            turn.path
                .iter()
                .map(|q| {
                    let r = nalgebra::Vector3::new(q[0] - p0[0], q[1] - p0[1], q[2] - p0[2]);
                    (r.dot(&field), r.dot(&side))
                })
                .collect()
        };
        crate::output::plot::plot_outlines(
            path,
            &format!("{} — U-turn after the field reverses", input.source),
            system,
            &[("path (along the field, across it)", pts)],
        )?;
    }
    Ok(UTurnReport {
        source: input.source.clone(),
        conventions: Conventions::of(&p, &model.name(), &input.units),
        time_error: turn.time / turn.predicted_time - 1.0,
        diameter_error: (turn.predicted_diameter > 0.0)
            .then(|| turn.diameter / turn.predicted_diameter - 1.0),
        turn,
        written: req.plot.clone(),
    })
}

impl UTurnReport {
    /// Human-readable summary.
    pub fn human(&self) -> String {
        use crate::output::units::{Quantity as Q, System, readable};
        let sys = System::from_label(&self.conventions.units);
        let t = &self.turn;
        let mut s = String::new();
        let _ = writeln!(s, "heliswim u-turn — {}", self.source);
        s.push_str(&self.conventions.unused_line());
        let _ = writeln!(
            s,
            "  time     {}  (alignment law {}: {:+.2} %)",
            readable(sys, Q::Time, t.time),
            readable(sys, Q::Time, t.predicted_time),
            100.0 * self.time_error
        );
        let _ = writeln!(
            s,
            "  diameter {}  (π v ζ_r/(m B) law {}{})",
            readable(sys, Q::Length, t.diameter),
            readable(sys, Q::Length, t.predicted_diameter),
            self.diameter_error
                .map_or(String::new(), |e| format!(": {:+.2} %", 100.0 * e))
        );
        let _ = writeln!(
            s,
            "  τ = ζ_r/(m B) = {}, v = {}, wobble {:.2} % of v, δ = {}°",
            readable(sys, Q::Time, t.alignment_time),
            readable(sys, Q::Speed, t.speed),
            100.0 * t.wobble,
            t.initial_angle_deg
        );
        if let Some(p) = &self.written {
            let _ = writeln!(s, "  wrote {}", p.display());
        }
        s
    }
}
