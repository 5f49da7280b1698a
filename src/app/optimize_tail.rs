//! `heliswim optimize-tail`: the helical tail that swims fastest per motor
//! turn, or most efficiently, for a given body.
//!
//! **Objectives** (maximised; the swimming speed `U = |net_velocity_lab|`,
//! the motor rate `f_m = motor_rate_hz` and the power `P = motor_power_mean`
//! as `heliswim rft --json` reports them):
//! * `speed`: `U / f_m`, the distance swum per motor turn (length);
//! * `efficiency`: Purcell's (1997, PNAS 94, 11307) `η = D_x U² / P`, with
//!   `D_x` the axial resistance of the body alone (so `D_x U` is the drag
//!   the body would feel towed at the swimming speed): the fraction of the
//!   motor's power that goes into moving the body.
//!
//! **Search**: Nelder–Mead (argmin) in the logarithms of the varied tail
//! parameters (`amplitude` B, `wavelength` λ, axial `length` L), from the
//! config's tail. The model is the config's RFT (classic or improved) or the
//! boundary integral's one-solve free-space model (one dense solve per
//! evaluation: the tail at phase 0 turned to every phase); a config's
//! `[channel]` or `[wall]` is dropped (free space). A tail the
//! problem's validation refuses — a tube that folds onto or intersects
//! itself (`Helix::check_tube`), a tail outside its bounds — is not a
//! candidate (its cost is worse than any swimmer's). Bounds, in units of the
//! body's equatorial diameter `D` and the tube radius `r_t`:
//! `B ∈ [2 r_t, 2 D]`, `λ ∈ [4 r_t, 10 D]`, `L ∈ [4 r_t, 20 D]`. The tail
//! begins beyond the body's pole (`tail.gap ≥ 0`), so it cannot touch the
//! body. With `fix = "arc-length"` the filament's length
//! `L √(1 + (2πB/λ)²)` (the pure helix's; the amplitude ramp neglected) is
//! held at the config's, and `L` follows from `B` and `λ`.

use super::{Loaded, Progress};
use crate::error::{Error, Result};
use crate::problem::ModelSpec;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What the search maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum TailObjective {
    /// Distance swum per motor turn, `U / f_m`.
    #[default]
    Speed,
    /// Purcell's efficiency `D_x U² / P`.
    Efficiency,
}

/// A tail parameter the search may vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum TailParameter {
    /// Helix amplitude `B` (`tail.amplitude`).
    Amplitude,
    /// Axial wavelength `λ` (`tail.wavelength`).
    Wavelength,
    /// Axial length `L` (`tail.length`).
    Length,
}

impl TailParameter {
    /// The name in configs and reports.
    pub fn name(self) -> &'static str {
        match self {
            TailParameter::Amplitude => "amplitude",
            TailParameter::Wavelength => "wavelength",
            TailParameter::Length => "length",
        }
    }
}

/// What is held while the others vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum TailFix {
    /// The tail's axial length `L` (unless varied).
    #[default]
    TailLength,
    /// The filament's arc length (the pure helix's), `L` derived.
    ArcLength,
}

/// What to run.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeTailRequest {
    /// What to maximise.
    pub objective: TailObjective,
    /// Model: `rft` (the config's classic or improved RFT) or `bem`.
    pub model: String,
    /// Parameters varied.
    pub vary: Vec<TailParameter>,
    /// What is held.
    pub fix: TailFix,
    /// Objective evaluations at most.
    pub max_evaluations: u64,
    /// Stop when the simplex's relative objectives differ by less than this.
    pub tolerance: f64,
    /// Start of the search (the varied parameters, in order; default the config's).
    pub start: Option<Vec<f64>>,
    /// Grid points per axis of the map over the first two varied parameters.
    pub map_points: usize,
    /// Plot of the map (`.svg`/`.png`): needs two varied parameters.
    #[serde(skip)]
    pub plot: Option<PathBuf>,
}

impl Default for OptimizeTailRequest {
    fn default() -> Self {
        OptimizeTailRequest {
            objective: TailObjective::Speed,
            model: "rft".into(),
            vary: vec![TailParameter::Amplitude, TailParameter::Wavelength],
            fix: TailFix::TailLength,
            max_evaluations: 400,
            tolerance: 1e-9,
            start: None,
            map_points: 21,
            plot: None,
        }
    }
}

/// One evaluated tail.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TailPoint {
    /// `B`, `λ`, `L` (the config's length unit).
    pub amplitude: f64,
    /// Axial wavelength.
    pub wavelength: f64,
    /// Axial length.
    pub length: f64,
    /// The objective.
    pub objective: f64,
    /// `|net_velocity_lab|`.
    pub speed: f64,
    /// Mean motor rate (Hz).
    pub motor_rate_hz: f64,
    /// Mean motor power.
    pub motor_power: f64,
    /// `U / f_m`.
    pub speed_per_turn: f64,
    /// `D_x U² / P`.
    pub efficiency: f64,
    /// `atan(2πB/λ)` (degrees): the filament's angle with the axis.
    pub pitch_angle_deg: f64,
}

/// The objective over two parameters around the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct TailMap {
    /// Parameter on the first axis.
    pub x_name: String,
    /// Parameter on the second axis.
    pub y_name: String,
    /// Values of the first (log-spaced).
    pub x: Vec<f64>,
    /// Values of the second.
    pub y: Vec<f64>,
    /// Objective `values[j][i]` at `(x[i], y[j])`; `null` where the tail is invalid.
    pub values: Vec<Vec<Option<f64>>>,
}

/// The JSON of `heliswim optimize-tail`.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeTailReport {
    /// Origin of the configuration.
    pub source: String,
    /// Units of the configuration.
    pub units: String,
    /// The settings.
    pub request: OptimizeTailRequest,
    /// The model's name.
    pub model: String,
    /// The varied parameters at the optimum, by name.
    pub optimum: std::collections::BTreeMap<String, f64>,
    /// The objective at the optimum.
    pub objective: f64,
    /// Its filament angle (degrees).
    pub pitch_angle_deg: f64,
    /// Everything at the optimum.
    pub best: TailPoint,
    /// The config's tail.
    pub start: TailPoint,
    /// Varied parameters at a bound at the optimum (the bound, not the physics, stops it there).
    pub at_bound: Vec<String>,
    /// Objective evaluations (the map's included).
    pub evaluations: u64,
    /// Boundary-integral solves (0 with RFT).
    pub solves: u64,
    /// Seconds per evaluation (mean).
    pub seconds_per_evaluation: f64,
    /// The map over the first two varied parameters (when two or more vary and a plot or map is asked).
    pub map: Option<TailMap>,
    /// Seconds.
    pub seconds: f64,
    /// Plot written.
    pub plot: Option<PathBuf>,
}

/// Bounds `(lo, hi)` of a parameter (see the module docs).
fn bounds(p: TailParameter, d: f64, rt: f64) -> (f64, f64) {
    match p {
        TailParameter::Amplitude => (2.0 * rt, 2.0 * d),
        TailParameter::Wavelength => (4.0 * rt, 10.0 * d),
        TailParameter::Length => (4.0 * rt, 20.0 * d),
    }
}

/// The evaluator of one configuration's tails.
struct Evaluator<'a> {
    input: &'a Loaded,
    /// The config's `[tail]` (checked present).
    base: crate::config::TailConfig,
    spec: ModelSpec,
    vary: Vec<TailParameter>,
    fix: TailFix,
    arc: f64,
    body_drag: f64,
    objective: TailObjective,
    count: std::sync::atomic::AtomicU64,
}

impl Evaluator<'_> {
    /// The tail `(B, λ, L)` of the varied values `v`.
    fn tail(&self, v: &[f64]) -> (f64, f64, f64) {
        let t = &self.base;
        let (mut b, mut l, mut len) = (t.amplitude, t.wavelength, t.length);
        for (p, x) in self.vary.iter().zip(v) {
            match p {
                TailParameter::Amplitude => b = *x,
                TailParameter::Wavelength => l = *x,
                TailParameter::Length => len = *x,
            }
        }
        if self.fix == TailFix::ArcLength {
            len = self.arc / (1.0 + (2.0 * std::f64::consts::PI * b / l).powi(2)).sqrt();
        }
        (b, l, len)
    }

    /// Evaluate; `Err` only for a failure that is not the tail's (a tail the
    /// validation refuses is `Ok(None)`).
    fn eval(&self, v: &[f64]) -> Result<Option<TailPoint>> {
        self.count
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let (b, l, len) = self.tail(v);
        let mut config = self.input.config.clone();
        let tail = config.tail_mut()?;
        tail.amplitude = b;
        tail.wavelength = l;
        tail.length = len;
        let rt = tail.radius;
        // The one-solve free-space model: no channel, no wall (RFT ignores
        // both anyway).
        config.channel = None;
        config.wall = None;
        let d = self.input_diameter();
        for (p, x) in [
            (TailParameter::Amplitude, b),
            (TailParameter::Wavelength, l),
            (TailParameter::Length, len),
        ] {
            let (lo, hi) = bounds(p, d, rt);
            if !(x >= lo * (1.0 - 1e-12) && x <= hi * (1.0 + 1e-12)) {
                return Ok(None);
            }
        }
        let p = match super::problem(&config) {
            Ok(p) => p,
            Err(Error::Input { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        let model = p.model(self.spec)?;
        let (avg, net) = super::rft::averages(model.as_ref(), &p, 64)?;
        let speed = net.net_speed;
        let motor_rate_hz = avg.motor_rate / (2.0 * std::f64::consts::PI);
        let power = avg.motor_power;
        let speed_per_turn = speed / motor_rate_hz;
        let efficiency = self.body_drag * speed * speed / power;
        let objective = match self.objective {
            TailObjective::Speed => speed_per_turn,
            TailObjective::Efficiency => efficiency,
        };
        crate::error::all_finite("optimize-tail objective", &[objective, speed, power])?;
        Ok(Some(TailPoint {
            amplitude: b,
            wavelength: l,
            length: len,
            objective,
            speed,
            motor_rate_hz,
            motor_power: power,
            speed_per_turn,
            efficiency,
            pitch_angle_deg: (2.0 * std::f64::consts::PI * b / l).atan().to_degrees(),
        }))
    }

    fn input_diameter(&self) -> f64 {
        let b = &self.input.config.body;
        b.diameter
            .or_else(|| {
                b.profile
                    .as_ref()
                    .map(|p| 2.0 * p.iter().map(|q| q[1]).fold(0.0, f64::max))
            })
            .unwrap_or(1.0)
    }
}

/// The request's own checks, before any work (a plot's format, the varied
/// parameters, the budgets).
fn check_request(req: &OptimizeTailRequest) -> Result<()> {
    if let Some(p) = &req.plot {
        crate::output::plot::check_format(p)?;
    }
    if req.vary.is_empty() {
        return Err(Error::input(
            "--vary",
            "name at least one of amplitude, wavelength, length",
        ));
    }
    for (i, p) in req.vary.iter().enumerate() {
        if req.vary[..i].contains(p) {
            return Err(Error::input(
                "--vary",
                format!("{} is named twice", p.name()),
            ));
        }
    }
    if req.fix == TailFix::ArcLength && req.vary.contains(&TailParameter::Length) {
        return Err(Error::input(
            "--fix",
            "arc-length fixes the length through the amplitude and wavelength: do not also vary length",
        ));
    }
    if req.max_evaluations < 2 {
        return Err(Error::input("--max-evaluations", "must be at least 2"));
    }
    if !(req.tolerance > 0.0 && req.tolerance < 0.1) {
        return Err(Error::input("--tolerance", "must be in (0, 0.1)"));
    }
    if req.plot.is_some() && req.vary.len() < 2 {
        return Err(Error::input(
            "--plot",
            "the map needs two varied parameters",
        ));
    }
    if !(3..=101).contains(&req.map_points) {
        return Err(Error::input("--map-points", "must be 3 to 101"));
    }
    Ok(())
}

/// Run the search.
pub fn optimize_tail(
    input: &Loaded,
    req: &OptimizeTailRequest,
    progress: &dyn Progress,
) -> Result<OptimizeTailReport> {
    use argmin::core::{CostFunction, Executor, State};
    use argmin::solver::neldermead::NelderMead;
    let t0 = std::time::Instant::now();
    check_request(req)?;
    let spec = ModelSpec::parse("--model", &req.model)?;
    let p0 = super::problem(&input.config)?;
    let body = crate::hydro::body::body_resistance(&p0.swimmer.body, p0.viscosity)?;
    let t = input.config.tail()?;
    let ev = Evaluator {
        input,
        base: t.clone(),
        spec,
        vary: req.vary.clone(),
        fix: req.fix,
        arc: t.length
            * (1.0 + (2.0 * std::f64::consts::PI * t.amplitude / t.wavelength).powi(2)).sqrt(),
        body_drag: body.translation.x,
        objective: req.objective,
        count: Default::default(),
    };
    let config_values: Vec<f64> = req
        .vary
        .iter()
        .map(|p| match p {
            TailParameter::Amplitude => t.amplitude,
            TailParameter::Wavelength => t.wavelength,
            TailParameter::Length => t.length,
        })
        .collect();
    let start_values = match &req.start {
        Some(s) if s.len() != req.vary.len() => {
            return Err(Error::input(
                "--start",
                format!(
                    "needs {} values (one per varied parameter), got {}",
                    req.vary.len(),
                    s.len()
                ),
            ));
        }
        Some(s) => s.clone(),
        None => config_values.clone(),
    };
    let start = ev.eval(&start_values)?.ok_or_else(|| {
        Error::input(
            "--start",
            "the starting tail is not valid (see `heliswim rft` on it)",
        )
    })?;
    let scale = start.objective;
    progress.begin(req.max_evaluations, "tail search: objective evaluations");
    struct Cost<'a, 'b> {
        ev: &'a Evaluator<'b>,
        scale: f64,
        progress: &'a dyn Progress,
    }
    impl CostFunction for Cost<'_, '_> {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, x: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
            if self.progress.cancelled() {
                return Err(argmin::core::Error::msg("cancelled"));
            }
            let v: Vec<f64> = x.iter().map(|l| l.exp()).collect();
            let r = self
                .ev
                .eval(&v)
                .map_err(|e| argmin::core::Error::msg(e.to_string()))?;
            self.progress
                .set(self.ev.count.load(std::sync::atomic::Ordering::Relaxed));
            // Not a candidate: worse than any swimmer (whose cost is −U/U₀ < 0).
            Ok(r.map_or(1.0, |p| -p.objective / self.scale))
        }
    }
    let x0: Vec<f64> = start_values.iter().map(|v| v.ln()).collect();
    let mut simplex = vec![x0.clone()];
    for k in 0..x0.len() {
        let mut v = x0.clone();
        v[k] += 0.2; // 22 % steps
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(req.tolerance)
        .map_err(|e| Error::Output(format!("optimizer: {e}")))?;
    let res = Executor::new(
        Cost {
            ev: &ev,
            scale,
            progress,
        },
        solver,
    )
    .configure(|s| s.max_iters(req.max_evaluations))
    .run();
    progress.finish();
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }
    let res = res.map_err(|e| Error::Output(format!("optimize-tail: {e}")))?;
    let xb: Vec<f64> = res
        .state()
        .get_best_param()
        .cloned()
        .ok_or_else(|| Error::Output("optimize-tail: no best point".into()))?
        .iter()
        .map(|l| l.exp())
        .collect();
    let best = ev
        .eval(&xb)?
        .ok_or_else(|| Error::Output("optimize-tail: the optimum is not a valid tail".into()))?;
    let d = ev.input_diameter();
    let rt = ev.base.radius;
    let at_bound = req
        .vary
        .iter()
        .zip(&xb)
        .filter(|(p, x)| {
            let (lo, hi) = bounds(**p, d, rt);
            **x < lo * 1.001 || **x > hi / 1.001
        })
        .map(|(p, _)| p.name().to_string())
        .collect();
    let search_evaluations = ev.count.load(std::sync::atomic::Ordering::Relaxed);
    let search_seconds = t0.elapsed().as_secs_f64();
    let map = if req.plot.is_some() {
        Some(map(&ev, &req.vary, &xb, req.map_points, progress)?)
    } else {
        None
    };
    let evaluations = ev.count.load(std::sync::atomic::Ordering::Relaxed);
    let optimum = req
        .vary
        .iter()
        .zip(&xb)
        .map(|(p, x)| (p.name().to_string(), *x))
        .collect();
    let report = OptimizeTailReport {
        source: input.source.clone(),
        units: input.units.clone(),
        request: req.clone(),
        model: p0.model(spec).map(|m| m.name())?,
        optimum,
        objective: best.objective,
        pitch_angle_deg: best.pitch_angle_deg,
        best,
        start,
        at_bound,
        evaluations,
        solves: if spec == ModelSpec::Bem {
            evaluations
        } else {
            0
        },
        seconds_per_evaluation: search_seconds / search_evaluations.max(1) as f64,
        map,
        seconds: t0.elapsed().as_secs_f64(),
        plot: req.plot.clone(),
    };
    if let (Some(path), Some(m)) = (&req.plot, &report.map) {
        crate::output::plot::map::plot_map(
            path,
            &format!(
                "{} of the tail ({}; {})",
                match req.objective {
                    TailObjective::Speed => "distance per motor turn",
                    TailObjective::Efficiency => "efficiency D_x U²/P",
                },
                report.model,
                input.source
            ),
            crate::output::units::System::from_label(&input.units),
            &crate::output::plot::map::Map {
                x_name: &m.x_name,
                y_name: &m.y_name,
                x: &m.x,
                y: &m.y,
                values: &m.values,
                optimum: (xb[0], xb[1]),
            },
        )?;
    }
    Ok(report)
}

/// The objective on a log-spaced grid of the first two varied parameters,
/// from half to twice the optimum (clipped to the bounds).
fn map(
    ev: &Evaluator<'_>,
    vary: &[TailParameter],
    xb: &[f64],
    n: usize,
    progress: &dyn Progress,
) -> Result<TailMap> {
    use rayon::prelude::*;
    let d = ev.input_diameter();
    let rt = ev.base.radius;
    let axis = |k: usize| -> Vec<f64> {
        let (lo, hi) = bounds(vary[k], d, rt);
        let (a, b) = ((0.5 * xb[k]).max(lo).ln(), (2.0 * xb[k]).min(hi).ln());
        (0..n)
            .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
            .collect()
    };
    let (x, y) = (axis(0), axis(1));
    progress.begin((n * n) as u64, "map of the objective");
    let done = std::sync::atomic::AtomicU64::new(0);
    let values: Vec<Vec<Option<f64>>> = y
        .par_iter()
        .map(|yv| {
            x.iter()
                .map(|xv| {
                    let mut v = xb.to_vec();
                    v[0] = *xv;
                    v[1] = *yv;
                    let r = ev.eval(&v).map(|p| p.map(|p| p.objective));
                    progress.set(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
                    r
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<_>>()?;
    progress.finish();
    Ok(TailMap {
        x_name: vary[0].name().into(),
        y_name: vary[1].name().into(),
        x,
        y,
        values,
    })
}

impl OptimizeTailReport {
    /// Human-readable summary.
    pub fn human(&self) -> String {
        use crate::output::units::{Quantity as Q, System, readable};
        let sys = System::from_label(&self.units);
        let row = |name: &str, p: &TailPoint| {
            format!(
                "  {name:<8} B {}  λ {}  L {}  pitch {:.2}°  speed {}  motor {}  power {}  per turn {}  η {:.4e}\n",
                readable(sys, Q::Length, p.amplitude),
                readable(sys, Q::Length, p.wavelength),
                readable(sys, Q::Length, p.length),
                p.pitch_angle_deg,
                readable(sys, Q::Speed, p.speed),
                readable(sys, Q::Frequency, p.motor_rate_hz),
                readable(sys, Q::Power, p.motor_power),
                readable(sys, Q::Length, p.speed_per_turn),
                p.efficiency
            )
        };
        let vary: Vec<&str> = self.request.vary.iter().map(|p| p.name()).collect();
        let mut s = format!(
            "heliswim optimize-tail — {}; objective {} ({}); varied: {}; {} held\n\
             \x20 {} evaluations ({} boundary-integral solves), {:.3} ms each, {:.2} s in all\n\n",
            self.source,
            match self.request.objective {
                TailObjective::Speed => "distance per motor turn U/f_m",
                TailObjective::Efficiency => "Purcell's efficiency D_x U²/P",
            },
            self.model,
            vary.join(", "),
            match self.request.fix {
                TailFix::TailLength => "the tail's axial length",
                TailFix::ArcLength => "the filament's arc length",
            },
            self.evaluations,
            self.solves,
            1e3 * self.seconds_per_evaluation,
            self.seconds
        );
        s += &row("start", &self.start);
        s += &row("optimum", &self.best);
        let obj = |v: f64| match self.request.objective {
            TailObjective::Speed => format!("{} per turn", readable(sys, Q::Length, v)),
            TailObjective::Efficiency => format!("η = {v:.6e}"),
        };
        s += &format!(
            "  objective {} → {} ({:+.2} %)\n",
            obj(self.start.objective),
            obj(self.best.objective),
            100.0 * (self.best.objective / self.start.objective - 1.0)
        );
        if !self.at_bound.is_empty() {
            s += &format!(
                "  at a bound of the search: {} (the bound, not the physics, stops it)\n",
                self.at_bound.join(", ")
            );
        }
        s
    }
}
