//! `heliswim brownian`: ensembles of Brownian trajectories of a swimmer or a
//! passive body ([`crate::kinematics::brownian`] for the equations,
//! [`crate::analysis::diffusion`] for the statistics).
//!
//! The noise strength is the config's `[thermal]` (`temperature` or `kT`);
//! the mobility comes from any model that gives a resistance: RFT, improved
//! RFT, or the boundary integral in free space (one solve, then turned to
//! each tail phase). Beside the ensemble's fitted diffusion coefficients
//! the report gives the model's own prediction from its mobility `M`
//! (phase-averaged): `D_t = kT tr M_UU / 3`, `D_r = kT (M_ΩΩ,yy + M_ΩΩ,zz)/2`
//! (the swimmer axis is `x`), and for a swimmer of axial speed `v` the
//! long-time effective diffusion `D_t + v²/(6 D_r)`. Next to a `[wall]`
//! the wall table model runs instead ([`wall`]).

pub mod wall;

use super::{Loaded, Progress, check_cancel};
use crate::analysis::diffusion::{self, Statistics};
use crate::error::{Error, Result};
use crate::hydro::{Configuration, Hydrodynamics, Matrix6};
use crate::kinematics::brownian::{self, Drive, Ensemble, EnsembleOptions, Local};
use crate::problem::{ModelSpec, Problem, Thermal};
use serde::Serialize;
use std::path::PathBuf;

/// What moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum BrownianPart {
    /// The swimmer, motor running (the tail turns at its rate relative to the body).
    Swimmer,
    /// Body and tail as one rigid body, motor stopped (tail phase 0).
    Locked,
    /// The body alone in the fluid.
    Body,
    /// The tail alone in the fluid (a rigid helix, phase 0).
    Tail,
}

impl BrownianPart {
    /// The name (`swimmer`, `locked`, `body`, `tail`).
    pub fn name(self) -> &'static str {
        match self {
            BrownianPart::Swimmer => "swimmer",
            BrownianPart::Locked => "locked",
            BrownianPart::Body => "body",
            BrownianPart::Tail => "tail",
        }
    }

    /// Parse a name.
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        [
            BrownianPart::Swimmer,
            BrownianPart::Locked,
            BrownianPart::Body,
            BrownianPart::Tail,
        ]
        .into_iter()
        .find(|p| p.name() == s)
        .ok_or_else(|| {
            Error::input(
                field,
                format!("unknown part `{s}`; use swimmer, locked, body or tail"),
            )
        })
    }
}

/// Options of `heliswim brownian`.
#[derive(Debug, Clone, Serialize)]
pub struct BrownianRequest {
    /// What moves: `swimmer`, `locked`, `body` or `tail`.
    pub part: BrownianPart,
    /// Which model gives the resistance: `rft`, `improved-rft` or `bem`.
    pub model: String,
    /// Number of trajectories `N`.
    pub trajectories: usize,
    /// Duration (time units); `None`: 20 decorrelation times `1/(2 D_r + 2λ/3)`
    /// of the model's mobility and the tumble rate `λ`, so that the
    /// MSD fit over `[T/4, T/2]` is in the long-time regime.
    pub duration: Option<f64>,
    /// Time step; `None`: the smallest of 1/16 of the tail's period relative
    /// to the body, `0.01/(kT tr M_ΩΩ)`, `0.01/λ` and the sample interval.
    pub dt: Option<f64>,
    /// Output intervals per trajectory (samples = intervals + 1).
    pub samples: usize,
    /// Seed (default: the config's `thermal.seed`).
    pub seed: Option<u64>,
    /// Mesh refinement of the boundary-integral model (`mesh.refine`).
    pub mesh: Option<f64>,
    /// CSV of every sample (`trajectory, t, x, y, z, qw, qx, qy, qz`).
    #[serde(skip)]
    pub out: Option<PathBuf>,
    /// Plot of MSD and orientation correlation against lag (`.svg`/`.png`).
    #[serde(skip)]
    pub plot: Option<PathBuf>,
}

impl Default for BrownianRequest {
    fn default() -> Self {
        BrownianRequest {
            part: BrownianPart::Swimmer,
            model: "rft".into(),
            trajectories: 1000,
            duration: None,
            dt: None,
            samples: 200,
            seed: None,
            mesh: None,
            out: None,
            plot: None,
        }
    }
}

/// Most trajectories one run takes.
pub const MAX_TRAJECTORIES: usize = 100_000_000;
/// Most output intervals per trajectory.
pub const MAX_SAMPLES: usize = 10_000_000;

/// What the model's mobility predicts (phase-averaged; the swimmer axis is `x`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prediction {
    /// `kT M` at tail phase 0 (6×6, `[U; Ω]` about the body centre, swimmer frame).
    pub diffusion_tensor: Vec<Vec<f64>>,
    /// `D_t = kT tr M_UU / 3` (length²/time): the short-time diffusion of
    /// the body centre.
    pub translational_diffusion: f64,
    /// `kT tr M_UU / 3` at the centre of mobility (length²/time): the
    /// long-time translational diffusion of a passive body, whatever point
    /// is tracked ([`brownian::centre_of_mobility`]).
    pub long_time_translational_diffusion: f64,
    /// Centre of mobility at phase 0 (swimmer frame, from the body centre).
    pub centre_of_mobility: [f64; 3],
    /// `D_r = kT (M_ΩΩ,yy + M_ΩΩ,zz)/2` (rad²/time): tumbling of the axis.
    pub rotational_diffusion: f64,
    /// `kT M_ΩΩ,xx` (rad²/time): spin about the axis.
    pub spin_diffusion: f64,
    /// Deterministic speed along the axis `⟨U_x⟩` (length/time; negative:
    /// body first, toward `−x`; 0 passive).
    pub speed: f64,
    /// `D_∞ + v²/(6 D_r)` with `D_∞` the long-time translational diffusion
    /// (length²/time; `D_∞` for a passive body): the active Brownian
    /// particle's long-time diffusion (e.g. Howse et al. 2007). `None`
    /// for a swimmer whose axis cannot turn (no rotational diffusion).
    pub effective_diffusion: Option<f64>,
    /// `1/(2 D_r)`: the decay time of `⟨e(t)·e(0)⟩` (`None` without
    /// rotational diffusion).
    pub reorientation_time: Option<f64>,
    /// Motor rate `ω_m / 2π` (Hz in SI; 0 when passive).
    pub motor_rate_hz: f64,
    /// `‖R − Rᵀ‖/‖R‖` of the rigid resistance (0 for RFT; the
    /// discretisation error's share for the boundary integral).
    pub resistance_asymmetry: f64,
}

/// The report of `heliswim brownian`. The JSON carries the statistics and
/// settings; the samples themselves go to `--out` (CSV) or, from Python, to
/// numpy arrays.
#[derive(Debug, Clone, Serialize)]
pub struct BrownianReport {
    /// Input.
    pub source: String,
    /// Unit system in words.
    pub units: String,
    /// What moved.
    pub part: BrownianPart,
    /// Model name.
    pub model: String,
    /// Thermal settings (kT, seed, tumble rate) as used.
    pub thermal: Thermal,
    /// Trajectories.
    pub trajectories: usize,
    /// Duration.
    pub duration: f64,
    /// Time step used.
    pub dt: f64,
    /// Steps per output interval.
    pub steps_per_sample: usize,
    /// Output intervals.
    pub samples: usize,
    /// Steps over the ensemble.
    pub steps: u64,
    /// Tumbles over the ensemble.
    pub tumbles: u64,
    /// Bytes the samples take.
    pub memory_bytes: u64,
    /// Whether each step turned the phase-0 dynamics (`true`) or solved the
    /// model anew.
    pub turned: bool,
    /// The model's prediction.
    pub prediction: Prediction,
    /// The ensemble's statistics (MSD, correlation, fits); `None` near a
    /// wall when walkers left the table before the end.
    #[serde(flatten)]
    pub statistics: Option<Statistics>,
    /// Near a wall: fates, escape probability, histograms, circle radii.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub near_wall: Option<wall::NearWall>,
    /// Seconds for the trajectories.
    pub seconds: f64,
    /// Steps per second (all threads).
    pub steps_per_second: f64,
    /// Threads.
    pub threads: usize,
    /// Remarks (ignored inputs, unreached regimes).
    pub notes: Vec<String>,
    /// Files written `[csv, plot]`.
    pub written: [Option<PathBuf>; 2],
    /// The samples.
    #[serde(skip)]
    pub ensemble: Ensemble,
}

/// The model's local dynamics at phase 0 and whether they may be turned.
struct Dynamics {
    problem: Problem,
    model: Option<Box<dyn Hydrodynamics + Send + Sync>>,
    local: Local,
    turned: bool,
    asymmetry: f64,
    name: String,
}

fn dynamics(input: &Loaded, req: &BrownianRequest, progress: &dyn Progress) -> Result<Dynamics> {
    let spec = ModelSpec::parse("model", &req.model)?;
    let mut config = input.config.clone();
    match req.model.as_str() {
        "rft" => config.model.kind = crate::config::ModelKind::Rft,
        "improved-rft" => config.model.kind = crate::config::ModelKind::ImprovedRft,
        _ => {}
    }
    if let Some(r) = req.mesh {
        let mut m = config.mesh.unwrap_or_default();
        m.refine = r;
        config.mesh = Some(m);
    }
    let problem = super::problem(&config)?;
    if problem.thermal.is_none() {
        return Err(Error::input(
            "thermal",
            "the brownian command needs a [thermal] table: temperature = 293.15 (K, units = \"si\") or kT = … (the config's units)",
        ));
    }
    if spec == ModelSpec::Bem && problem.channel.is_some() {
        return Err(Error::input(
            "channel",
            "in a channel the mobility depends on the position (the drift kT ∇·M is not modelled); Brownian ensembles are free-space only (remove [channel])",
        ));
    }
    let dofs = problem.dofs;
    let mu = problem.viscosity;
    progress.begin(1, "resistance of the model");
    let phase0 = Configuration::at_phase(0.0);
    let out = match (req.part, spec) {
        (BrownianPart::Body, ModelSpec::Rft) => {
            let b = crate::hydro::body::body_resistance(&problem.swimmer.body, mu)?;
            let r = b.matrix();
            (
                None,
                Local::passive(&r, &dofs)?,
                true,
                0.0,
                "exact/isolated body".to_string(),
            )
        }
        (BrownianPart::Body | BrownianPart::Tail, ModelSpec::Bem) => {
            let role = if req.part == BrownianPart::Body {
                crate::hydro::bem::Role::Body
            } else {
                crate::hydro::bem::Role::Tail
            };
            let (m, _) = crate::hydro::bem::swimmer::BemModel::single_part(
                &problem.swimmer,
                mu,
                &problem.mesh,
                None,
                role,
                0.0,
            )?;
            let r = Matrix6::from_fn(|i, j| m[(i, j)]);
            let a = brownian::asymmetry(&r);
            (None, Local::passive(&r, &dofs)?, true, a, "bem".to_string())
        }
        (BrownianPart::Tail, ModelSpec::Rft) => {
            let model = problem.model(spec)?;
            let r = model.resistance(&phase0)?.block(1, 1);
            let name = model.name();
            (
                None,
                Local::passive(&r, &dofs)?,
                true,
                brownian::asymmetry(&r),
                name,
            )
        }
        (BrownianPart::Locked | BrownianPart::Swimmer, _) => {
            let model = problem.model(spec)?;
            let r = model.resistance(&phase0)?;
            let rig = brownian::rigid_resistance(&r);
            let a = brownian::asymmetry(&rig);
            let name = model.name();
            if req.part == BrownianPart::Locked {
                (None, Local::passive(&rig, &dofs)?, true, a, name)
            } else {
                let local = Local::swimming(&r, &problem.actuation, &dofs)?;
                let turned = model.axial_symmetry() && dofs.invariant_under_x_turns();
                (Some(model), local, turned, a, name)
            }
        }
    };
    progress.finish();
    let (model, local, turned, asymmetry, name) = out;
    Ok(Dynamics {
        problem,
        model,
        local,
        turned,
        asymmetry,
        name,
    })
}

/// Phase-averaged prediction of the mobility (32 phases when the dynamics
/// are not turned; the turned ones are invariant: traces and the lateral
/// sum do not change under turns about `x`).
fn prediction(d: &Dynamics, drive: &Drive<'_>, kt: f64) -> Result<Prediction> {
    let phases: Vec<f64> = if d.turned {
        vec![0.0]
    } else {
        (0..32)
            .map(|k| std::f64::consts::TAU * k as f64 / 32.0)
            .collect()
    };
    let (mut dt, mut dr, mut spin, mut v, mut rate) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut long = 0.0;
    for &p in &phases {
        let l = drive.at(p)?;
        let m = &l.mobility;
        dt += kt * (m[(0, 0)] + m[(1, 1)] + m[(2, 2)]) / 3.0;
        long += kt * brownian::centre_of_mobility(m).1 / 3.0;
        dr += kt * 0.5 * (m[(4, 4)] + m[(5, 5)]);
        spin += kt * m[(3, 3)];
        v += l.velocity[0];
        rate += l.motor_rate;
    }
    let n = phases.len() as f64;
    let (dt, dr, spin, v, rate) = (dt / n, dr / n, spin / n, v / n, rate / n);
    let long = long / n;
    let m0 = d.local.mobility * kt;
    let c = brownian::centre_of_mobility(&d.local.mobility).0;
    Ok(Prediction {
        diffusion_tensor: (0..6)
            .map(|i| (0..6).map(|j| m0[(i, j)]).collect())
            .collect(),
        translational_diffusion: dt,
        long_time_translational_diffusion: long,
        centre_of_mobility: [c.x, c.y, c.z],
        rotational_diffusion: dr,
        spin_diffusion: spin,
        speed: v,
        effective_diffusion: if dr > 0.0 {
            Some(long + v * v / (6.0 * dr))
        } else if v == 0.0 {
            Some(long)
        } else {
            None
        },
        reorientation_time: (dr > 0.0).then(|| 0.5 / dr),
        motor_rate_hz: rate / std::f64::consts::TAU,
        resistance_asymmetry: d.asymmetry,
    })
}

/// Run `heliswim brownian`.
pub fn brownian(
    input: &Loaded,
    req: &BrownianRequest,
    progress: &dyn Progress,
) -> Result<BrownianReport> {
    super::count(
        "trajectories",
        req.trajectories,
        1,
        MAX_TRAJECTORIES,
        "split the ensemble",
    )?;
    super::count("samples", req.samples, 2, MAX_SAMPLES, "sample less often")?;
    if let Some(p) = &req.plot {
        crate::output::plot::check_format(p)?;
    }
    if let Some(p) = &req.out {
        crate::output::check_writable(p, "--out")?;
    }
    if input.config.wall.is_some() || req.model == "wall-table" {
        if input.config.wall.is_none() {
            return Err(Error::input(
                "model",
                "the wall table model needs the config's [wall]",
            ));
        }
        return wall::brownian(input, req, progress);
    }
    let d = dynamics(input, req, progress)?;
    let thermal = d.problem.thermal.expect("checked in dynamics");
    let thermal = Thermal {
        seed: req.seed.unwrap_or(thermal.seed),
        ..thermal
    };
    let kt = thermal.kt;
    let drive = match (&d.model, d.turned) {
        (Some(m), false) => Drive::Direct {
            model: m.as_ref(),
            actuation: d.problem.actuation,
            dofs: d.problem.dofs,
        },
        _ => Drive::Turned(d.local),
    };
    let pred = prediction(&d, &drive, kt)?;
    let mut notes = Vec::new();
    if d.problem.channel.is_some() {
        notes.push("RFT is a free-space model: the config's [channel] is ignored".to_string());
    }
    let Schedule {
        duration,
        dt,
        steps_per_sample,
        memory,
    } = schedule(
        req,
        &thermal,
        &d.local.mobility,
        pred.motor_rate_hz,
        pred.rotational_diffusion,
    )?;
    let opts = EnsembleOptions {
        trajectories: req.trajectories,
        samples: req.samples,
        steps_per_sample,
        dt,
        kt,
        seed: thermal.seed,
        tumble_rate: thermal.tumble_rate,
    };
    progress.begin(req.trajectories as u64, "Brownian trajectories");
    let t0 = std::time::Instant::now();
    let ens = brownian::run(&drive, &opts, &|| {
        progress.inc();
        !progress.cancelled()
    });
    progress.finish();
    check_cancel(progress)?;
    let ens = ens?;
    let seconds = t0.elapsed().as_secs_f64();
    let stats = diffusion::statistics(&ens.time, &ens.position, &ens.quaternion, ens.trajectories)?;
    if !stats.long_time_reached && pred.speed != 0.0 {
        notes.push(format!(
            "the MSD fit starts at lag {:.4e}, before 4 reorientation times: translational_diffusion is not yet the long-time value (give a longer duration)",
            stats.translational_fit_lags[0]
        ));
    }
    let mut report = BrownianReport {
        source: input.source.clone(),
        units: input.units.clone(),
        part: req.part,
        model: d.name.clone(),
        thermal,
        trajectories: req.trajectories,
        duration,
        dt,
        steps_per_sample,
        samples: req.samples,
        steps: ens.steps,
        tumbles: ens.tumbles,
        memory_bytes: memory,
        turned: matches!(drive, Drive::Turned(_)),
        prediction: pred,
        statistics: Some(stats),
        near_wall: None,
        seconds,
        steps_per_second: ens.steps as f64 / seconds.max(1e-9),
        threads: rayon::current_num_threads(),
        notes,
        written: [None, None],
        ensemble: ens,
    };
    write_outputs(&mut report, req)?;
    Ok(report)
}

/// A run's duration, step and steps per output interval, and the samples' memory.
struct Schedule {
    duration: f64,
    dt: f64,
    steps_per_sample: usize,
    memory: u64,
}

/// The request's duration and step, or the defaults from the mobility `m`
/// (swimmer frame), the motor rate (Hz) and the axis' rotational
/// diffusion `dr`: 20 decorrelation times `1/(2 D_r + 2λ/3)`, and a step
/// the smallest of 1/16 of the motor's period, `0.01/(kT tr M_ΩΩ)`,
/// `0.01/λ` and the sample interval (rounded down to divide it). The
/// samples' memory is checked against the limit before anything is allocated.
fn schedule(
    req: &BrownianRequest,
    thermal: &Thermal,
    m: &Matrix6,
    rate_hz: f64,
    dr: f64,
) -> Result<Schedule> {
    let kt = thermal.kt;
    // Decorrelation rate of the axis: thermal 2 D_r plus tumbles 2λ/3.
    let gamma = 2.0 * dr + 2.0 / 3.0 * thermal.tumble_rate;
    let duration = match req.duration {
        Some(t) => crate::error::positive("duration", t)?,
        None if gamma > 0.0 && gamma.is_finite() => 20.0 / gamma,
        None => {
            return Err(Error::input(
                "duration",
                "no default: the axis does not decorrelate (no rotational diffusion, no tumbles); give a duration",
            ));
        }
    };
    let interval = duration / req.samples as f64;
    let mut dt = interval;
    if rate_hz != 0.0 {
        dt = dt.min(1.0 / (16.0 * rate_hz.abs()));
    }
    let rot_trace = kt * (m[(3, 3)] + m[(4, 4)] + m[(5, 5)]);
    if rot_trace > 0.0 {
        dt = dt.min(0.01 / rot_trace);
    }
    if thermal.tumble_rate > 0.0 {
        dt = dt.min(0.01 / thermal.tumble_rate);
    }
    if let Some(u) = req.dt {
        crate::error::positive("dt", u)?;
        if u >= duration {
            return Err(Error::input(
                "dt",
                format!("must be shorter than the duration {duration:e} (got {u:e})"),
            ));
        }
        dt = u;
    }
    let per = (interval / dt).ceil();
    if !(1.0..1e15).contains(&per) {
        let whose = if req.dt.is_some() {
            ""
        } else {
            "the default step "
        };
        return Err(Error::input(
            "dt",
            format!(
                "{whose}{dt:e} gives {per:e} steps per sample interval {interval:e}: give a larger dt, more samples or a shorter duration"
            ),
        ));
    }
    let steps_per_sample = per as usize;
    let memory = brownian::storage_bytes(req.trajectories, req.samples)
        .ok_or_else(|| Error::input("trajectories", "trajectories × samples overflows"))?;
    let (limit, how) = crate::hydro::bem::plan::limit();
    if memory > limit {
        return Err(Error::TooLarge(format!(
            "trajectories × (samples + 1) = {} × {} samples of 7 numbers need {}, above the limit of {} ({how}); fewer trajectories or samples",
            req.trajectories,
            req.samples + 1,
            crate::hydro::bem::plan::human_bytes(memory),
            crate::hydro::bem::plan::human_bytes(limit)
        )));
    }
    Ok(Schedule {
        duration,
        dt: interval / steps_per_sample as f64,
        steps_per_sample,
        memory,
    })
}

/// Write the CSV and the plot the request asks for.
fn write_outputs(report: &mut BrownianReport, req: &BrownianRequest) -> Result<()> {
    if let Some(path) = &req.out {
        write_csv(&report.ensemble, path)?;
        report.written[0] = Some(path.clone());
    }
    if let Some(path) = &req.plot {
        plot(report, path)?;
        report.written[1] = Some(path.clone());
    }
    Ok(())
}

/// Every sample as CSV: `trajectory, t, x, y, z, qw, qx, qy, qz` (lab
/// frame); a walker that stopped near a wall has no rows after it stopped.
pub fn write_csv(e: &Ensemble, path: &std::path::Path) -> Result<()> {
    let oerr = |err: csv::Error| Error::Output(format!("{}: {err}", path.display()));
    let mut w = csv::Writer::from_path(path).map_err(oerr)?;
    w.write_record(["trajectory", "t", "x", "y", "z", "qw", "qx", "qy", "qz"])
        .map_err(oerr)?;
    let n_t = e.time.len();
    for i in 0..e.trajectories {
        for (k, t) in e.time.iter().enumerate() {
            let p = &e.position[(i * n_t + k) * 3..][..3];
            let q = &e.quaternion[(i * n_t + k) * 4..][..4];
            if !p[0].is_finite() {
                break;
            }
            let mut rec = vec![i.to_string(), format!("{t:e}")];
            rec.extend(p.iter().chain(q).map(|v| format!("{v:e}")));
            w.write_record(&rec).map_err(oerr)?;
        }
    }
    w.flush()
        .map_err(|err| Error::Output(format!("{}: {err}", path.display())))
}

/// The ensemble's figure: near a wall its height, pitch and circle-radius
/// distributions (the walkers may leave the table, so there may be no MSD);
/// in free space the MSD and orientation correlation.
fn plot(r: &BrownianReport, path: &std::path::Path) -> Result<()> {
    let title = format!(
        "heliswim brownian — {} ({}, {})",
        r.source,
        r.model,
        crate::output::units::count(r.trajectories, "trajectory", "trajectories")
    );
    let system = crate::output::units::System::from_label(&r.units);
    if let Some(w) = &r.near_wall {
        let title = format!(
            "{title}: {} in the table, {} escaped, {} reached the wall, {} left the pitch range",
            w.running, w.escaped, w.reached_wall, w.pitch_range
        );
        return crate::output::plot::plot_near_wall(
            path,
            &title,
            system,
            &crate::output::plot::NearWallSeries {
                height_edges: &w.height.edges,
                height_fraction: &w.height.fraction,
                pitch_edges: &w.pitch.edges,
                pitch_fraction: &w.pitch.fraction,
                radii: &w.radii,
            },
        );
    }
    let s = r
        .statistics
        .as_ref()
        .ok_or_else(|| Error::input("plot", "no MSD statistics to plot"))?;
    crate::output::plot::plot_diffusion(
        path,
        &title,
        system,
        &crate::output::plot::DiffusionSeries {
            lag: &s.lag,
            msd: &s.msd,
            correlation: &s.orientation_correlation,
            translational_diffusion: s.translational_diffusion,
            rotational_diffusion: s.rotational_diffusion,
            speed: r.prediction.speed,
        },
    )
}

impl BrownianReport {
    /// Human-readable summary.
    pub fn human(&self) -> String {
        use crate::output::units::{Quantity as Q, System, readable};
        use std::fmt::Write as _;
        let sys = System::from_label(&self.units);
        let p = &self.prediction;
        let part = self.part.name();
        let r = |q: Q, x: f64| readable(sys, q, x);
        let opt = |q: Q, v: Option<f64>| v.map_or("—".to_string(), |x| r(q, x));
        let kt = match sys {
            System::Si => format!("{:.4e} J", self.thermal.kt),
            _ => format!("{:.4e}", self.thermal.kt),
        };
        let mut o = format!(
            "heliswim brownian — {} — {part}, model {}\nunits: {}\n",
            self.source, self.model, self.units
        );
        let _ = writeln!(
            o,
            "  kT {kt}, seed {}, {} × {} samples, duration {}, dt {} ({} steps per sample){}",
            self.thermal.seed,
            crate::output::units::count(self.trajectories, "trajectory", "trajectories"),
            self.samples,
            r(Q::Time, self.duration),
            r(Q::Time, self.dt),
            self.steps_per_sample,
            if self.thermal.tumble_rate > 0.0 {
                format!(
                    ", tumble rate {} ({} tumbles)",
                    r(Q::Frequency, self.thermal.tumble_rate),
                    self.tumbles
                )
            } else {
                String::new()
            }
        );
        if let Some(s) = &self.statistics {
            diffusion_table(&mut o, s, p, &r, &opt);
        }
        if let Some(w) = &self.near_wall {
            o.push_str(&w.human(sys, self.trajectories));
        }
        let _ = writeln!(
            o,
            "  {} steps in {:.2} s on {} ({:.3e} steps/s){}",
            self.steps,
            self.seconds,
            crate::output::units::count(self.threads, "thread", "threads"),
            self.steps_per_second,
            if self.turned {
                ""
            } else {
                "; the model was solved at every step"
            }
        );
        for n in &self.notes {
            let _ = writeln!(o, "  note: {n}");
        }
        for w in self.written.iter().flatten() {
            let _ = writeln!(o, "  wrote {}", w.display());
        }
        o
    }
}

/// The ensemble's diffusion against the model's mobility.
fn diffusion_table(
    o: &mut String,
    s: &Statistics,
    p: &Prediction,
    r: &dyn Fn(crate::output::units::Quantity, f64) -> String,
    opt: &dyn Fn(crate::output::units::Quantity, Option<f64>) -> String,
) {
    use crate::output::units::Quantity as Q;
    use std::fmt::Write as _;
    let _ = writeln!(
        o,
        "\n                                   ensemble      model (mobility)"
    );
    let _ = writeln!(
        o,
        "  long-time diffusion D           {:>14}  {} (= {} at the centre of mobility + v²/(6 D_r))",
        opt(Q::Diffusivity, s.translational_diffusion),
        opt(Q::Diffusivity, p.effective_diffusion),
        r(Q::Diffusivity, p.long_time_translational_diffusion)
    );
    let _ = writeln!(
        o,
        "  short-time diffusion (centre)                   {}",
        r(Q::Diffusivity, p.translational_diffusion)
    );
    let _ = writeln!(
        o,
        "  rotational diffusion D_r        {:>14}  {}  (reorientation time 1/(2 D_r) = {})",
        opt(Q::RotationalDiffusivity, s.rotational_diffusion),
        r(Q::RotationalDiffusivity, p.rotational_diffusion),
        opt(Q::Time, p.reorientation_time)
    );
    let _ = writeln!(
        o,
        "  speed along the axis            {:>14}  {}",
        r(Q::Speed, s.mean_speed),
        r(Q::Speed, p.speed)
    );
    let _ = writeln!(
        o,
        "  spin diffusion about the axis                   {}",
        r(Q::RotationalDiffusivity, p.spin_diffusion)
    );
    let _ = writeln!(
        o,
        "\n  fits: MSD slope over lags {}–{}; ln C over {}–{}; long-time regime reached: {}",
        r(Q::Time, s.translational_fit_lags[0]),
        r(Q::Time, s.translational_fit_lags[1]),
        r(Q::Time, s.rotational_fit_lags[0]),
        r(Q::Time, s.rotational_fit_lags[1]),
        if s.long_time_reached { "yes" } else { "no" }
    );
}
