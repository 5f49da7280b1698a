//! `heliswim steer`: the rotating field (axis, frequency, strength) that
//! moves a magnetically turned swimmer at a target lab velocity, gravity
//! compensated ([`crate::analysis::steer`]).

use super::report::Conventions;
use super::{Loaded, Progress};
use crate::analysis::steer::{SteerOptions, Steering, steer as find};
use crate::error::{Error, Result, positive};
use crate::problem::ModelSpec;
use nalgebra::Vector3;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of the `steer` command.
#[derive(Debug, Clone, Serialize)]
pub struct SteerRequest {
    /// Target lab velocity `[vx, vy, vz]` (length per time unit).
    #[serde(skip)]
    pub target_velocity: [f64; 3],
    /// Model: `"rft"` or `"bem"`.
    pub model: String,
    /// Relative velocity error at which the iteration stops.
    pub tol: f64,
    /// Field periods averaged over after settling.
    pub periods: usize,
}

impl Default for SteerRequest {
    fn default() -> Self {
        let o = SteerOptions::default();
        SteerRequest {
            target_velocity: [0.0; 3],
            model: "rft".into(),
            tol: o.tol,
            periods: o.periods,
        }
    }
}

/// The `steer` report (JSON).
#[derive(Debug, Clone, Serialize)]
pub struct SteerReport {
    /// Input source.
    pub source: String,
    /// Conventions.
    pub conventions: Conventions,
    /// The target lab velocity.
    pub target_velocity: [f64; 3],
    /// Whether `[gravity]` acted (and was compensated).
    pub gravity: bool,
    /// The field and what it achieves.
    #[serde(flatten)]
    pub steering: Steering,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// `heliswim steer`.
pub fn steer(input: &Loaded, req: &SteerRequest, progress: &dyn Progress) -> Result<SteerReport> {
    let spec = ModelSpec::parse("--model", &req.model)?;
    positive("--tol", req.tol)?;
    super::count("--periods", req.periods, 1, 100_000, "too long an average")?;
    let p = super::problem_with_loads(&input.config)?;
    let model = p.model(spec)?;
    let start = std::time::Instant::now();
    progress.begin(0, "steering");
    let target = Vector3::from(req.target_velocity);
    let s = find(
        model.as_ref(),
        &p,
        &target,
        &SteerOptions {
            tol: req.tol,
            periods: req.periods,
            ..Default::default()
        },
    )?;
    progress.finish();
    if !s.frequency.is_finite() {
        return Err(Error::NonFinite("steering frequency".into()));
    }
    Ok(SteerReport {
        source: input.source.clone(),
        conventions: Conventions::of(&p, &model.name(), &input.units),
        target_velocity: req.target_velocity,
        gravity: p.loads.gravity.is_some(),
        steering: s,
        seconds: start.elapsed().as_secs_f64(),
    })
}

impl SteerReport {
    /// Human-readable summary.
    pub fn human(&self) -> String {
        use crate::output::units::{Quantity as Q, System, readable, row};
        let sys = System::from_label(&self.conventions.units);
        let s = &self.steering;
        let mut o = String::new();
        let _ = writeln!(o, "heliswim steer — {}", self.source);
        o.push_str(&self.conventions.unused_line());
        let _ = writeln!(
            o,
            "{}{}",
            row(
                sys,
                "target velocity (lab)",
                Q::Speed,
                self.target_velocity,
                30
            ),
            if self.gravity {
                "  (gravity compensated)"
            } else {
                ""
            }
        );
        let _ = writeln!(o, "{}", row(sys, "field axis (lab)", Q::Number, s.axis, 30));
        let _ = writeln!(
            o,
            "  field frequency {} (step-out {}), strength {} (at least {})",
            readable(sys, Q::Frequency, s.frequency),
            readable(sys, Q::Frequency, s.step_out_frequency),
            readable(sys, Q::MagneticField, s.strength),
            readable(sys, Q::MagneticField, s.minimum_strength)
        );
        let _ = writeln!(
            o,
            "{}  (error {:.2e}, {} iterations)",
            row(
                sys,
                "achieved velocity (lab)",
                Q::Speed,
                s.achieved_velocity,
                30
            ),
            s.relative_error,
            s.iterations
        );
        let _ = writeln!(o, "  {:.2} s", self.seconds);
        o
    }
}

/// Options of `steer --path`.
#[derive(Debug, Clone, Default)]
pub struct SteerPathRequest {
    /// The waypoints: a CSV `t,x,y,z` (lab; the swimmer starts at the
    /// origin at `t = 0`, the rows after it at increasing times).
    pub path: PathBuf,
    /// Write the field table here (CSV `t,Bx,By,Bz`, for `[field] kind = "table"`).
    pub table_out: Option<PathBuf>,
    /// Write the simulated trajectory here (CSV).
    pub out: Option<PathBuf>,
    /// Plot the simulated trajectory (.svg or .png).
    pub plot: Option<PathBuf>,
    /// The per-leg options (model, tolerance, periods).
    pub leg: SteerRequest,
}

/// The `steer --path` report (JSON).
#[derive(Debug, Clone, Serialize)]
pub struct SteerPathReport {
    /// Input source.
    pub source: String,
    /// Conventions.
    pub conventions: Conventions,
    /// The legs and their fields.
    pub legs: Vec<crate::analysis::steer::Leg>,
    /// Rows of the field table.
    pub table_rows: usize,
    /// The waypoints (time, lab position).
    pub waypoints: Vec<[f64; 4]>,
    /// Where the simulated swimmer is at each waypoint's time.
    pub arrived: Vec<[f64; 3]>,
    /// `|arrived − waypoint|` per waypoint: the open-loop drift of the
    /// turns at the start and the corners (the fields are not corrected
    /// for them).
    pub errors: Vec<f64>,
    /// Per leg, the simulated mean velocity over the whole field periods of
    /// its second half (after the corner's turn).
    pub leg_velocity: Vec<[f64; 3]>,
    /// Per leg, `|leg_velocity − target| / |target|`.
    pub leg_velocity_error: Vec<f64>,
    /// Files written (table, trajectory CSV, plot).
    pub written: Vec<PathBuf>,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// Read waypoints `t,x,y,z` (field `--path`).
fn read_waypoints(path: &std::path::Path) -> Result<Vec<(f64, Vector3<f64>)>> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::input("--path", format!("{origin}: {e}")))?;
    Ok(
        crate::external::csv_rows4(&text, &origin, "--path", ["t", "x", "y", "z"])?
            .into_iter()
            .map(|v| (v[0], Vector3::new(v[1], v[2], v[3])))
            .collect(),
    )
}

/// `heliswim steer --path`: steer leg by leg through waypoints, write the
/// field table, and simulate the swimmer under it.
pub fn steer_path(
    input: &Loaded,
    req: &SteerPathRequest,
    progress: &dyn Progress,
) -> Result<SteerPathReport> {
    let spec = ModelSpec::parse("--model", &req.leg.model)?;
    positive("--tol", req.leg.tol)?;
    if let Some(p) = &req.plot {
        crate::output::plot::check_format(p)?;
    }
    for (flag, p) in [("--out", &req.out), ("--table-out", &req.table_out)] {
        if let Some(p) = p {
            crate::output::check_writable(p, flag)?;
        }
    }
    let waypoints = read_waypoints(&req.path)?;
    let p = super::problem_with_loads(&input.config)?;
    let model = p.model(spec)?;
    let start = std::time::Instant::now();
    progress.begin(waypoints.len() as u64 + 1, "legs");
    let (legs, table) = crate::analysis::steer::plan_path(
        model.as_ref(),
        &p,
        &waypoints,
        &SteerOptions {
            tol: req.leg.tol,
            periods: req.leg.periods,
            ..Default::default()
        },
    )?;
    progress.set(waypoints.len() as u64);
    let mut written = Vec::new();
    if let Some(path) = &req.table_out {
        let mut w = csv::Writer::from_path(path)
            .map_err(|e| Error::Output(format!("{}: {e}", path.display())))?;
        let werr = |e: csv::Error| Error::Output(format!("{}: {e}", path.display()));
        w.write_record(["t", "Bx", "By", "Bz"]).map_err(werr)?;
        for (t, b) in table.times.iter().zip(&table.values) {
            w.write_record([t, &b.x, &b.y, &b.z].map(|v| format!("{v:e}")))
                .map_err(werr)?;
        }
        w.flush()
            .map_err(|e| Error::Output(format!("{}: {e}", path.display())))?;
        written.push(path.clone());
    }
    let rows = table.times.len();
    let mut q = p.clone();
    q.set_field(crate::external::Field::Table(std::sync::Arc::new(table)))?;
    let total = waypoints.last().map_or(0.0, |w| w.0);
    let intervals = (rows - 1).clamp(1, super::rft::MAX_SAMPLES);
    let tr = crate::analysis::loaded_run(model.as_ref(), &q, None, total, intervals, 1e-9)?;
    progress.finish();
    let s = &tr.samples;
    let at = |t: f64| -> Vector3<f64> {
        let k = s.partition_point(|x| x.time <= t).clamp(1, s.len() - 1);
        let u = (t - s[k - 1].time) / (s[k].time - s[k - 1].time);
        s[k - 1].position * (1.0 - u) + s[k].position * u
    };
    let arrived: Vec<Vector3<f64>> = waypoints.iter().map(|w| at(w.0)).collect();
    let mut leg_velocity = Vec::with_capacity(legs.len());
    let mut leg_velocity_error = Vec::with_capacity(legs.len());
    for l in &legs {
        // Whole field periods ending at the leg's end, about its second
        // half: the swimmer's motion within a period averages out.
        let f = l.steering.frequency;
        let n = (0.5 * (l.end - l.start) * f).floor().max(1.0);
        let mid = l.end - n / f;
        let v = (at(l.end) - at(mid)) / (l.end - mid);
        let t = Vector3::from(l.target_velocity);
        leg_velocity.push([v.x, v.y, v.z]);
        leg_velocity_error.push((v - t).norm() / t.norm());
    }
    let errors: Vec<f64> = arrived
        .iter()
        .zip(&waypoints)
        .map(|(a, w)| (a - w.1).norm())
        .collect();
    if let Some(path) = &req.out {
        crate::output::csv::write_csv_file(&tr, path)?;
        written.push(path.clone());
    }
    if let Some(path) = &req.plot {
        crate::output::plot::plot_trajectory(
            &tr,
            path,
            &format!(
                "heliswim steer --path ({}) — {}",
                model.name(),
                input.source
            ),
            crate::output::units::System::from_label(&input.units),
        )?;
        written.push(path.clone());
    }
    Ok(SteerPathReport {
        source: input.source.clone(),
        conventions: Conventions::of(&p, &model.name(), &input.units),
        legs,
        table_rows: rows,
        waypoints: waypoints.iter().map(|(t, r)| [*t, r.x, r.y, r.z]).collect(),
        arrived: arrived.iter().map(|a| [a.x, a.y, a.z]).collect(),
        errors,
        leg_velocity,
        leg_velocity_error,
        written,
        seconds: start.elapsed().as_secs_f64(),
    })
}

impl SteerPathReport {
    /// Human-readable summary.
    pub fn human(&self) -> String {
        use crate::output::units::{Quantity as Q, System, readable, scale};
        let sys = System::from_label(&self.conventions.units);
        let mut o = String::new();
        let _ = writeln!(o, "heliswim steer --path — {}", self.source);
        o.push_str(&self.conventions.unused_line());
        let most = |f: &dyn Fn(&crate::analysis::steer::Leg) -> f64| {
            self.legs.iter().fold(0.0f64, |m, l| m.max(f(l).abs()))
        };
        let t = scale(sys, Q::Time, most(&|l| l.end));
        let f = scale(sys, Q::Frequency, most(&|l| l.steering.frequency));
        let head = |name: &str, u: &str| {
            if u.is_empty() {
                name.to_string()
            } else {
                format!("{name} [{u}]")
            }
        };
        let _ = writeln!(
            o,
            "  {:>4} {:>12} {:>12} {:>30} {:>16}",
            "leg",
            head("from", &t.unit),
            head("to", &t.unit),
            "field axis (lab)",
            head("frequency", &f.unit)
        );
        for (i, l) in self.legs.iter().enumerate() {
            let a = l.steering.axis;
            let _ = writeln!(
                o,
                "  {:>4} {:>12.5} {:>12.5} {:>9.5} {:>9.5} {:>9.5} {:>16.6}",
                i + 1,
                l.start * t.factor,
                l.end * t.factor,
                a[0],
                a[1],
                a[2],
                l.steering.frequency * f.factor
            );
        }
        for (i, e) in self.leg_velocity_error.iter().enumerate() {
            let _ = writeln!(
                o,
                "  leg {}: second-half velocity within {:.2e} of its target",
                i + 1,
                e
            );
        }
        for (w, e) in self.waypoints.iter().zip(&self.errors) {
            let _ = writeln!(
                o,
                "  at t = {}: {} from the waypoint ({}, {}, {})",
                readable(sys, Q::Time, w[0]),
                readable(sys, Q::Length, *e),
                readable(sys, Q::Length, w[1]),
                readable(sys, Q::Length, w[2]),
                readable(sys, Q::Length, w[3])
            );
        }
        let _ = writeln!(
            o,
            "  field table: {} rows; {:.2} s",
            self.table_rows, self.seconds
        );
        for p in &self.written {
            let _ = writeln!(o, "  wrote {}", p.display());
        }
        o
    }
}
