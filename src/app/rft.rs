//! Commands on resistive force theory: `rft` (period averages),
//! `trajectory` (6-DOF time series) and `calibrate` (Table III factors).

use super::report::{AverageReport, CalibrationReport, Conventions, OtherFrame, TailReport};
use super::report::{TrajectoryReport, reference_json};
use super::{Loaded, Progress, count};
use crate::analysis::{Observation, net_motion, period_average};
use crate::error::{Error, Result, positive};
use crate::hydro::Hydrodynamics;
use crate::kinematics::{Sampling, Tolerances, TrajectoryOptions};
use crate::output::csv::write_csv_file;
use crate::output::plot::plot_trajectory;
use crate::problem::Problem;
use crate::swim::{Actuation, ActuationFrame};
use serde::Serialize;
use std::path::PathBuf;

/// Largest number of phase samples per period: the phase quadrature
/// converges spectrally (64 samples reach 1e-12), so more only costs time
/// and memory.
pub const MAX_PHASES: usize = 1 << 20;

/// Largest number of trajectory samples kept in memory (each ~300 bytes: 300 MB).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Check a phase-sample count (`--phases`).
pub fn check_phases(field: &str, phases: usize) -> Result<usize> {
    count(
        field,
        phases,
        4,
        MAX_PHASES,
        "the phase quadrature is spectrally accurate long before that",
    )
}

/// Period averages over `phases` samples and the long-time lab-frame motion
/// (screw axis) of `model` for problem `p`: the two halves of an [`AverageReport`].
pub fn averages(
    model: &dyn Hydrodynamics,
    p: &Problem,
    phases: usize,
) -> Result<(crate::analysis::PeriodAverage, crate::analysis::NetMotion)> {
    let avg = period_average(model, &p.actuation, &p.dofs, phases)?;
    let net = net_motion(
        model,
        &p.actuation,
        &p.dofs,
        avg.period,
        Tolerances::default(),
        p.swimmer.body.axial_length(),
    )?;
    Ok((avg, net))
}

/// Options of the `rft` command.
#[derive(Debug, Clone, Serialize)]
pub struct RftRequest {
    /// Phase samples per period for the averages.
    pub phases: usize,
}

impl Default for RftRequest {
    fn default() -> Self {
        RftRequest { phases: 64 }
    }
}

/// `heliswim rft`: period averages, net lab-frame motion and the same
/// averages under the other actuation convention, from RFT. `_progress` is
/// unused (an RFT answer takes milliseconds) and kept for the commands'
/// common signature.
pub fn rft(input: &Loaded, req: &RftRequest, _progress: &dyn Progress) -> Result<AverageReport> {
    let phases = check_phases("--phases", req.phases)?;
    let p = super::problem(&input.config)?;
    let model = p.rft_model()?;
    let (avg, net) = averages(&model, &p, phases)?;
    let other = other_frame(&model, &p, phases)?;
    let mut r = AverageReport::new(
        input.source.clone(),
        Conventions::of(&p, &model.name(), &input.units),
        &avg,
        &net,
        TailReport::of(&p, Some(&model)),
        input.preset.as_ref().and_then(reference_json),
        Some(other),
        None,
    )?;
    r.reynolds_number = p.reynolds_number(avg.velocity.norm());
    Ok(r)
}

/// The period averages under the other actuation convention (`lab` ↔
/// `body`) from the same model: the speed, motor rate and power a design
/// would show under it.
pub fn other_frame(
    model: &dyn crate::hydro::Hydrodynamics,
    p: &crate::problem::Problem,
    phases: usize,
) -> Result<OtherFrame> {
    let other = match p.actuation.frame {
        ActuationFrame::Lab => ActuationFrame::Body,
        ActuationFrame::Body => ActuationFrame::Lab,
    };
    let a = period_average(
        model,
        &Actuation {
            frame: other,
            ..p.actuation
        },
        &p.dofs,
        phases,
    )?;
    let v = |x: nalgebra::Vector3<f64>| [x.x, x.y, x.z];
    Ok(OtherFrame {
        actuation_frame: format!("{other:?}").to_lowercase(),
        mean_velocity: v(a.velocity),
        mean_angular_velocity: v(a.angular_velocity),
        motor_rate_hz: a.motor_rate / (2.0 * std::f64::consts::PI),
        motor_power_mean: a.motor_power,
    })
}

/// Options of the `trajectory` command.
#[derive(Debug, Clone, Serialize)]
pub struct TrajectoryRequest {
    /// Whole periods of the tail's rotation relative to the body (of the
    /// rotating field for a magnetically turned swimmer).
    pub periods: usize,
    /// Output samples per period.
    pub samples_per_period: usize,
    /// Run for this long instead (the config's time unit): for a run
    /// without a period (a passive body, a static field) or a part of one.
    pub duration: Option<f64>,
    /// Output intervals of a `duration` run (default: `samples_per_period`
    /// per period, or [`DURATION_SAMPLES`] without a period).
    pub samples: Option<usize>,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerance (positions in body lengths).
    pub atol: f64,
    /// Write the time series to this CSV file.
    #[serde(skip)]
    pub out: Option<PathBuf>,
    /// Plot to this .svg or .png file.
    #[serde(skip)]
    pub plot: Option<PathBuf>,
}

impl Default for TrajectoryRequest {
    fn default() -> Self {
        TrajectoryRequest {
            periods: 3,
            samples_per_period: 64,
            duration: None,
            samples: None,
            rtol: 1e-9,
            atol: 1e-12,
            out: None,
            plot: None,
        }
    }
}

/// Output intervals of a `--duration` run without a period.
pub const DURATION_SAMPLES: usize = 512;

/// The period of a run (time units), if it has one: the load-free tail
/// period (period averages) for a motor-driven swimmer, the field's for a
/// magnetically turned or passive one in a rotating field; `None` for a
/// passive or magnetic swimmer in a static or tabulated field.
pub fn run_period(model: &dyn Hydrodynamics, p: &Problem) -> Result<Option<f64>> {
    use crate::swim::MotorLaw;
    Ok(match p.actuation.law {
        MotorLaw::Rigid => (p.frequency != 0.0).then(|| 1.0 / p.frequency.abs()),
        _ => Some(period_average(model, &p.actuation, &p.dofs, 64)?.period),
    })
}

/// Duration and output intervals of a trajectory request for a run of
/// period `period`.
pub fn run_length(req: &TrajectoryRequest, period: Option<f64>) -> Result<(f64, usize)> {
    match (req.duration, period) {
        (Some(t), _) => {
            positive("--duration", t)?;
            let n = match (req.samples, period) {
                (Some(n), _) => n,
                (None, Some(per)) => {
                    let n = (t / per * req.samples_per_period as f64).ceil();
                    if n > MAX_SAMPLES as f64 {
                        return Err(Error::input(
                            "--duration",
                            format!(
                                "{} periods × {} samples per period exceed {MAX_SAMPLES} samples: give --samples",
                                crate::error::num(t / per),
                                req.samples_per_period
                            ),
                        ));
                    }
                    (n as usize).max(1)
                }
                (None, None) => DURATION_SAMPLES,
            };
            Ok((
                t,
                count("--samples", n, 1, MAX_SAMPLES, "too many samples to keep")?,
            ))
        }
        (None, Some(per)) => {
            if req.samples.is_some() {
                return Err(Error::input(
                    "--samples",
                    "only with --duration (with --periods, give --samples-per-period)",
                ));
            }
            let n = intervals(req.periods, req.samples_per_period)?;
            Ok((per * req.periods as f64, n))
        }
        (None, None) => Err(Error::input(
            "--duration",
            "required: this swimmer has no period (a passive body, or a static or tabulated field); give --duration in the config's time unit",
        )),
    }
}

/// Number of output intervals of a run, overflow- and size-checked.
pub fn intervals(periods: usize, per_period: usize) -> Result<usize> {
    count(
        "--periods",
        periods,
        1,
        MAX_SAMPLES,
        "too many samples to keep",
    )?;
    count(
        "--samples-per-period",
        per_period,
        2,
        MAX_SAMPLES,
        "too many samples to keep",
    )?;
    periods
        .checked_mul(per_period)
        .filter(|n| *n <= MAX_SAMPLES)
        .ok_or_else(|| {
            Error::input(
                "--periods",
                format!(
                    "periods × samples per period must be at most {MAX_SAMPLES} samples (about 300 MB)"
                ),
            )
        })
}

/// A model that stops (with [`crate::Error::Cancelled`]) at its next
/// evaluation once the observer asks: long time stepping answers Ctrl-C
/// between solves.
struct Cancellable<'a> {
    inner: &'a dyn Hydrodynamics,
    progress: &'a dyn Progress,
}

impl Hydrodynamics for Cancellable<'_> {
    fn resistance(
        &self,
        config: &crate::hydro::Configuration,
    ) -> Result<crate::hydro::GrandResistance> {
        super::check_cancel(self.progress)?;
        self.inner.resistance(config)
    }

    fn force_free(
        &self,
        config: &crate::hydro::Configuration,
        p: &crate::hydro::ForceFree,
    ) -> Result<Option<crate::hydro::Motion>> {
        super::check_cancel(self.progress)?;
        self.inner.force_free(config, p)
    }

    fn name(&self) -> String {
        self.inner.name()
    }
}

/// Integrate a trajectory of `model`, reporting each output sample.
pub fn run_trajectory(
    model: &dyn Hydrodynamics,
    p: &Problem,
    opts: &TrajectoryOptions,
    progress: &dyn Progress,
) -> Result<crate::kinematics::Trajectory> {
    progress.begin(opts.intervals as u64, "samples");
    let model = Cancellable {
        inner: model,
        progress,
    };
    let t = crate::kinematics::simulate_loaded(
        &model,
        &p.actuation,
        &p.dofs,
        &p.loads,
        opts,
        crate::kinematics::trajectory::initial_state(),
        0.0,
        &mut |i, _| progress.set(i as u64),
    );
    progress.finish();
    t
}

/// `heliswim trajectory`: the 6-DOF (or constrained) RFT trajectory over
/// whole periods, optionally written as CSV and plotted.
pub fn trajectory(
    input: &Loaded,
    req: &TrajectoryRequest,
    progress: &dyn Progress,
) -> Result<TrajectoryReport> {
    positive("--rtol", req.rtol)?;
    positive("--atol", req.atol)?;
    if let Some(path) = &req.plot {
        crate::output::plot::check_format(path)?;
    }
    if let Some(path) = &req.out {
        crate::output::check_writable(path, "--out")?;
    }
    let p = super::problem_with_loads(&input.config)?;
    // The config's model: RFT (classic or improved) or the wall table.
    let model = p.model(crate::problem::ModelSpec::Rft)?;
    let model = model.as_ref();
    let (duration, n) = run_length(req, run_period(model, &p)?)?;
    let wall = match p.kind {
        crate::config::ModelKind::WallTable => Some(p.wall_table_model()?.wall),
        _ => None,
    };
    let opts = TrajectoryOptions {
        duration,
        intervals: n,
        tolerances: Tolerances {
            rtol: req.rtol,
            atol: req.atol,
        },
        length_scale: p.swimmer.body.axial_length(),
        sampling: Sampling::OnSteps,
    };
    let traj = run_trajectory(model, &p, &opts, progress)?;
    if let Some(path) = &req.out {
        write_csv_file(&traj, path)?;
    }
    let units = crate::output::units::System::from_label(&input.units);
    let stats = traj.stats;
    let mut r = TrajectoryReport::new(
        input.source.clone(),
        Conventions::of(&p, &model.name(), &input.units),
        if req.duration.is_some() {
            0
        } else {
            req.periods
        },
        traj,
        stats,
    )?;
    if let Some(w) = &wall {
        r.wall = crate::analysis::wall::wall_motion(&r.trajectory, w, req.samples_per_period);
    }
    match (&wall, &r.wall, &req.plot) {
        (Some(w), Some(m), Some(path)) => {
            let [a, b, c] = crate::analysis::wall::wall_series(&r.trajectory, m, w);
            crate::output::plot::plot_wall(
                path,
                &format!(
                    "{} — swimming near a plane wall ({})",
                    input.source,
                    model.name()
                ),
                units,
                &[("above the wall", [a.as_slice(), b.as_slice(), c.as_slice()])],
            )?;
        }
        // No wall, or not one whole period above it (a run stopped early):
        // the plain trajectory plot.
        (_, _, Some(path)) => plot_trajectory(
            &r.trajectory,
            path,
            &format!("heliswim trajectory ({}) — {}", model.name(), input.source),
            units,
        )?,
        (_, _, None) => {}
    }
    r.written = [req.out.clone(), req.plot.clone()];
    Ok(r)
}

/// Options of the `calibrate` command.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CalibrateRequest {
    /// Observed forward speed (length/time); default the preset's observation.
    pub observed_speed: Option<f64>,
    /// Observed body rotation rate (Hz); default the preset's observation.
    pub observed_rotation_hz: Option<f64>,
    /// Relative tolerance on both targets.
    pub tol: f64,
}

impl Default for CalibrateRequest {
    fn default() -> Self {
        CalibrateRequest {
            observed_speed: None,
            observed_rotation_hz: None,
            tol: 1e-10,
        }
    }
}

/// `heliswim calibrate`: the `Υ_T,x`, `Υ_R,x` that make RFT reproduce an
/// observed speed and body rotation (Table III); the observation defaults to
/// the preset's.
pub fn calibrate(
    input: &Loaded,
    req: &CalibrateRequest,
    _progress: &dyn Progress,
) -> Result<CalibrationReport> {
    let CalibrateRequest {
        observed_speed,
        observed_rotation_hz,
        tol,
    } = *req;
    positive("--tol", tol)?;
    let p = super::problem(&input.config)?;
    let t3 = input.preset.as_ref().and_then(|p| p.table3);
    let u = observed_speed
        .or(t3.map(|t| t.observed_speed))
        .ok_or_else(|| {
            Error::input(
                "--observed-speed",
                "required (this input carries no observation)",
            )
        })?;
    let w = observed_rotation_hz
        .or(t3.map(|t| t.observed_rotation_hz))
        .ok_or_else(|| {
            Error::input(
                "--observed-rotation-hz",
                "required (this input carries no observation)",
            )
        })?;
    let model_name = p.rft_model()?.name();
    let c = crate::analysis::calibrate(
        &p.swimmer,
        p.viscosity,
        &p.rft,
        &p.actuation,
        &p.dofs,
        Observation {
            speed: u,
            rotation_hz: w,
        },
        tol,
    )?;
    CalibrationReport::new(
        input.source.clone(),
        Conventions::of(&p, &model_name, &input.units),
        u,
        w,
        &c,
        input.preset.as_ref(),
    )
}
