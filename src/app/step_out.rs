//! `heliswim step-out`: the step-out frequency of a magnetically turned
//! swimmer in its rotating field, and the speed, spin and wobble from well
//! below to twice it ([`crate::analysis::step_out`]).

use super::report::Conventions;
use super::{Loaded, Progress, count};
use crate::analysis::step_out::{StepOutOptions, StepOutPoint, step_out as find};
use crate::error::{Error, Result, positive};
use crate::output::plot::{Panel, axis, plot_grid};
use crate::output::units::{Quantity, System};
use crate::problem::ModelSpec;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of the `step-out` command.
#[derive(Debug, Clone, Serialize)]
pub struct StepOutRequest {
    /// Model: `"rft"` (the config's RFT) or `"bem"` (the boundary integral).
    pub model: String,
    /// Points on the curve from 0.1 to 2 × the step-out frequency.
    pub points: usize,
    /// Relative width of the final bisection bracket.
    pub rtol: f64,
    /// Field periods integrated per curve point (means over the second half).
    pub periods: usize,
    /// Plot speed, spin and wobble against frequency to this .svg or .png.
    #[serde(skip)]
    pub plot: Option<PathBuf>,
}

impl Default for StepOutRequest {
    fn default() -> Self {
        let o = StepOutOptions::default();
        StepOutRequest {
            model: "rft".into(),
            points: o.points,
            rtol: o.rtol,
            periods: o.periods,
            plot: None,
        }
    }
}

/// The `step-out` report (JSON).
#[derive(Debug, Clone, Serialize)]
pub struct StepOutReport {
    /// Input source.
    pub source: String,
    /// Conventions.
    pub conventions: Conventions,
    /// Step-out frequency (Hz in SI: turns per time unit).
    pub step_out_frequency: f64,
    /// Its uncertainty from the bisection (half the final bracket).
    pub bracket_half_width: f64,
    /// The linear estimate `m_⊥ B_⊥ / (2π ζ_a)` (exact for a body of
    /// revolution spinning about its axis).
    pub estimate: f64,
    /// Per point: `frequency`, `speed` (along the field's axis),
    /// `rotation_hz` (mean spin about it), `synchronous`, `wobble_angle`
    /// (degrees), `periods`.
    pub curve: Vec<StepOutPoint>,
    /// Trajectory runs made.
    pub runs: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// The plot written, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub written: Option<PathBuf>,
}

/// `heliswim step-out`.
pub fn step_out(
    input: &Loaded,
    req: &StepOutRequest,
    progress: &dyn Progress,
) -> Result<StepOutReport> {
    let spec = ModelSpec::parse("--model", &req.model)?;
    count("--points", req.points, 2, 10_000, "a curve needs no more")?;
    count("--periods", req.periods, 8, 1_000_000, "too long a run")?;
    positive("--rtol", req.rtol)?;
    if let Some(path) = &req.plot {
        crate::output::plot::check_format(path)?;
    }
    let p = super::problem_with_loads(&input.config)?;
    let model = p.model(spec)?;
    let start = std::time::Instant::now();
    let started = std::cell::Cell::new(false);
    let opts = StepOutOptions {
        points: req.points,
        rtol: req.rtol,
        periods: req.periods,
    };
    let s = find(model.as_ref(), &p, &opts, &mut |i, n| {
        if !started.replace(true) {
            progress.begin(n as u64, "trajectory runs");
        }
        progress.set(i as u64);
    })?;
    progress.finish();
    let report = StepOutReport {
        source: input.source.clone(),
        conventions: Conventions::of(&p, &model.name(), &input.units),
        step_out_frequency: s.step_out_frequency,
        bracket_half_width: s.bracket_half_width,
        estimate: s.estimate,
        curve: s.curve,
        runs: s.runs,
        seconds: start.elapsed().as_secs_f64(),
        written: req.plot.clone(),
    };
    if let Some(path) = &req.plot {
        let system = System::from_label(&input.units);
        let pts = |f: &dyn Fn(&StepOutPoint) -> f64| -> Vec<(f64, f64)> {
            report.curve.iter().map(|c| (c.frequency, f(c))).collect()
        };
        // The step-out frequency as a vertical line over each panel's data.
        let marker = |f: &dyn Fn(&StepOutPoint) -> f64| -> Vec<(f64, f64)> {
            let (lo, hi) = report
                .curve
                .iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                    (a.min(y), b.max(y))
                });
            vec![
                (report.step_out_frequency, lo),
                (report.step_out_frequency, hi),
            ]
        };
        let fx = axis("field frequency", Quantity::Frequency);
        let panels: Vec<Panel<'_>> = vec![
            (
                "speed along the field's axis",
                fx,
                axis("speed", Quantity::Speed),
                vec![
                    ("speed", pts(&|c| c.speed)),
                    ("step-out", marker(&|c| c.speed)),
                ],
            ),
            (
                "mean spin",
                fx,
                axis("spin", Quantity::Frequency),
                vec![
                    ("swimmer", pts(&|c| c.rotation_hz)),
                    ("field", pts(&|c| c.frequency)),
                    ("step-out", marker(&|c| c.frequency.max(c.rotation_hz))),
                ],
            ),
            (
                "wobble",
                fx,
                axis("axis to field axis (deg)", Quantity::Number),
                vec![
                    ("wobble", pts(&|c| c.wobble_angle)),
                    ("step-out", marker(&|c| c.wobble_angle)),
                ],
            ),
        ];
        plot_grid(
            path,
            &format!(
                "{} — step-out at {} ({})",
                input.source,
                crate::output::units::readable(
                    system,
                    Quantity::Frequency,
                    report.step_out_frequency
                ),
                model.name()
            ),
            system,
            &panels,
        )?;
    }
    if !report.step_out_frequency.is_finite() {
        return Err(Error::NonFinite("step-out frequency".into()));
    }
    Ok(report)
}

impl StepOutReport {
    /// Human-readable table.
    pub fn human(&self) -> String {
        use crate::output::units::{Quantity as Q, System, readable, scale};
        let sys = System::from_label(&self.conventions.units);
        let mut s = String::new();
        let _ = writeln!(s, "heliswim step-out — {}", self.source);
        s.push_str(&self.conventions.unused_line());
        let _ = writeln!(
            s,
            "  step-out frequency {} ± {} (linear estimate {}), model {}",
            readable(sys, Q::Frequency, self.step_out_frequency),
            readable(sys, Q::Frequency, self.bracket_half_width),
            readable(sys, Q::Frequency, self.estimate),
            self.conventions.model
        );
        // Each column in the prefixed unit of its largest entry.
        let most = |f: &dyn Fn(&StepOutPoint) -> f64| {
            self.curve.iter().fold(0.0f64, |m, c| m.max(f(c).abs()))
        };
        let fq = scale(sys, Q::Frequency, most(&|c| c.frequency));
        let sp = scale(sys, Q::Speed, most(&|c| c.speed));
        let spin = scale(sys, Q::Frequency, most(&|c| c.rotation_hz));
        let head = |name: &str, u: &str| {
            if u.is_empty() {
                name.to_string()
            } else {
                format!("{name} [{u}]")
            }
        };
        let _ = writeln!(
            s,
            "  {:>16} {:>16} {:>16} {:>6} {:>8}",
            head("frequency", &fq.unit),
            head("speed", &sp.unit),
            head("spin", &spin.unit),
            "sync",
            "wobble°"
        );
        for c in &self.curve {
            let _ = writeln!(
                s,
                "  {:>16.6} {:>16.6} {:>16.6} {:>6} {:>8.2}",
                c.frequency * fq.factor,
                c.speed * sp.factor,
                c.rotation_hz * spin.factor,
                if c.synchronous { "yes" } else { "no" },
                c.wobble_angle
            );
        }
        let _ = writeln!(s, "  {} runs, {:.2} s", self.runs, self.seconds);
        if let Some(p) = &self.written {
            let _ = writeln!(s, "  wrote {}", p.display());
        }
        s
    }
}
