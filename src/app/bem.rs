//! Commands on the boundary-integral model: `bem` (period averages, or time
//! stepping through the channel) and `resistance` (matrices of the parts).

use super::report::reference_json;
use super::report::{AverageReport, BemInfo, Conventions, TailReport, TrajectoryReport};
use super::rft::{check_phases, intervals, run_trajectory};
use super::{BemOverrides, Loaded, Progress};
use crate::config::Config;
use crate::error::{Error, Result, all_finite, positive};
use crate::hydro::bem::Role;
use crate::hydro::bem::plan::{ResourcePlan, human_bytes};
use crate::hydro::bem::stepping::Stepper;
use crate::hydro::bem::swimmer::{BemModel, ChannelSpec, WallSpec};
use crate::hydro::{Configuration, Hydrodynamics};
use crate::kinematics::{Sampling, Tolerances, TrajectoryOptions, simulate};
use crate::output::csv::write_csv_file;
use serde::Serialize;
use std::path::PathBuf;

/// Options of the `bem` command.
#[derive(Debug, Clone, Serialize)]
pub struct BemRequest {
    /// Mesh and channel overrides.
    #[serde(flatten)]
    pub overrides: BemOverrides,
    /// Phase samples per period for the averages.
    pub phases: usize,
    /// Write a time series over whole periods to this CSV file.
    #[serde(skip)]
    pub out: Option<PathBuf>,
    /// Periods of the time series (and of the time stepping).
    pub periods: usize,
    /// Relative tolerance of the time stepping.
    pub rtol: f64,
    /// Time stepping: plot the trajectory (above a wall: the path seen from
    /// the fluid side, the heading and the distance).
    #[serde(skip)]
    pub plot: Option<PathBuf>,
    /// Time stepping above a wall: also run the same swimmer in free space
    /// and report its motion relative to the same plane.
    #[serde(rename = "compare_free_space")]
    pub free_space_reference: bool,
}

impl Default for BemRequest {
    fn default() -> Self {
        BemRequest {
            overrides: BemOverrides::default(),
            phases: 64,
            out: None,
            periods: 1,
            rtol: 1e-5,
            plot: None,
            free_space_reference: false,
        }
    }
}

impl BemRequest {
    /// The first wall-only option set (`--compare-free-space`), if any.
    fn wall_flag(&self) -> Option<&'static str> {
        if self.free_space_reference {
            Some("--compare-free-space")
        } else {
            None
        }
    }
}

fn configured(input: &Loaded, o: &BemOverrides) -> Result<Config> {
    let mut c = input.config.clone();
    o.apply(&mut c)?;
    Ok(c)
}

/// `heliswim bem`: period averages from the boundary-integral model (one
/// solve per period by the axial rotation symmetry), optionally a time series
/// over `periods` written as CSV.
pub fn bem(input: &Loaded, req: &BemRequest, progress: &dyn Progress) -> Result<AverageReport> {
    check_phases("--phases", req.phases)?;
    if req.plot.is_some() {
        return Err(Error::input("--plot", "only with --time-stepping"));
    }
    if req.free_space_reference {
        return Err(Error::input(
            "--compare-free-space",
            "only with --time-stepping above a plane wall",
        ));
    }
    let n = req
        .out
        .as_ref()
        .map(|_| intervals(req.periods, 64))
        .transpose()?;
    if let Some(path) = &req.out {
        crate::output::check_writable(path, "--out")?;
    }
    let config = configured(input, &req.overrides)?;
    let p = super::problem(&config)?;
    progress.begin(1, "assembling and solving the boundary-integral problem");
    let model = p.bem_model();
    progress.finish();
    let model = model?;
    let (avg, net) = super::rft::averages(&model, &p, req.phases)?;
    let other = super::rft::other_frame(&model, &p, req.phases)?;
    let info = BemInfo {
        unknowns: model.unknowns,
        seconds: model.seconds,
        panels: model.panels,
        channel: model.channel,
        memory_bytes: model.memory_bytes,
        fast: model.fast,
        solver: model.solver,
    };
    let mut report = AverageReport::new(
        input.source.clone(),
        Conventions::of(&p, &model.name(), &input.units),
        &avg,
        &net,
        TailReport::of(&p, None),
        input.preset.as_ref().and_then(reference_json),
        Some(other),
        Some(info),
    )?;
    report.reynolds_number = p.reynolds_number(avg.velocity.norm());
    if let (Some(path), Some(n)) = (&req.out, n) {
        let opts = TrajectoryOptions {
            duration: avg.period * req.periods as f64,
            intervals: n,
            tolerances: Tolerances::default(),
            length_scale: p.swimmer.body.axial_length(),
            sampling: Sampling::OnSteps,
        };
        let traj = simulate(&model, &p.actuation, &p.dofs, &opts, &mut |_, _| {})?;
        write_csv_file(&traj, path)?;
    }
    Ok(report)
}

/// The period a time-stepped run counts in: of the relative rotation of
/// tail and body at the start (`model` at tail phase 0); for a swimmer
/// without a motor (magnetic, or passive), its rotating field's. Without
/// either (a static field, gravity alone) there is none: refused.
pub(crate) fn stepping_period(
    p: &crate::problem::Problem,
    model: &dyn crate::hydro::Hydrodynamics,
) -> Result<f64> {
    if p.actuation.law == crate::swim::MotorLaw::Rigid {
        if p.frequency == 0.0 || !p.frequency.is_finite() {
            return Err(Error::input(
                "--periods",
                "this swimmer has no period (no motor and no rotating field): use `heliswim trajectory --duration` with an RFT or wall-table model",
            ));
        }
        return Ok(1.0 / p.frequency.abs());
    }
    let s = crate::swim::solve_at(model, &Configuration::at_phase(0.0), &p.actuation, &p.dofs)?;
    Ok(2.0 * std::f64::consts::PI / s.motor_rate.abs())
}

/// `heliswim bem --time-stepping`: the swimmer moved in time relative to its
/// surroundings (the paper's moving-mesh run) — free space, its channel
/// (re-solved at every stage with the channel's wall factored once) or a
/// plane wall (Blake's kernel) — re-solved at every integrator stage. With a
/// wall, the report adds the wall distance, circling and drift.
pub fn bem_time_stepping(
    input: &Loaded,
    req: &BemRequest,
    progress: &dyn Progress,
) -> Result<TrajectoryReport> {
    let samples = 16;
    let n = intervals(req.periods, samples)?;
    positive("--rtol", req.rtol)?;
    if let Some(path) = &req.plot {
        crate::output::plot::check_format(path)?;
    }
    if let Some(path) = &req.out {
        crate::output::check_writable(path, "--out")?;
    }
    let config = configured(input, &req.overrides)?;
    let p = super::problem_with_loads(&config)?;
    if let (None, Some(flag)) = (&p.wall, req.wall_flag()) {
        return Err(Error::input(
            flag,
            "needs a plane wall ([wall]) in the config",
        ));
    }
    let t = std::time::Instant::now();
    progress.begin(
        1,
        if p.channel.is_some() {
            "factoring the channel wall"
        } else {
            "meshing the swimmer"
        },
    );
    let stepper = Stepper::with(
        &p.swimmer,
        p.viscosity,
        &p.mesh,
        p.channel.as_ref(),
        p.wall.as_ref(),
    );
    progress.finish();
    let stepper = stepper?;
    // (The force-free solve the trajectory's first evaluation repeats: solved once.)
    let period = stepping_period(&p, &stepper)?;
    let opts = TrajectoryOptions {
        duration: period * req.periods as f64,
        intervals: n,
        tolerances: Tolerances {
            rtol: req.rtol,
            atol: req.rtol * 1e-3,
        },
        length_scale: p.swimmer.body.axial_length(),
        // Each evaluation is a boundary-integral solve: steps as long as the
        // tolerance allows (8 per period for the base case at 1e-5 instead
        // of 19 landing on the 16 samples), the samples interpolated.
        sampling: Sampling::Interpolated,
    };
    let traj = run_trajectory(&stepper, &p, &opts, progress)?;
    if let Some(path) = &req.out {
        write_csv_file(&traj, path)?;
    }
    let stats = traj.stats;
    let mut report = TrajectoryReport::new(
        input.source.clone(),
        Conventions::of(&p, &stepper.name(), &input.units),
        req.periods,
        traj,
        stats,
    )?;
    report.unknowns = Some(stepper.unknowns);
    report.seconds = Some(t.elapsed().as_secs_f64());
    report.linear_solves = Some(stepper.summary());
    if let Some(w) = stepper.wall() {
        report.wall = crate::analysis::wall::wall_motion(&report.trajectory, w, samples);
        report.min_clearance = Some(stepper.min_clearance);
        let free = if req.free_space_reference {
            progress.begin(1, "the same swimmer in free space");
            let free = Stepper::with(&p.swimmer, p.viscosity, &p.mesh, None, None);
            progress.finish();
            let traj = run_trajectory(&free?, &p, &opts, progress)?;
            let m = crate::analysis::wall::wall_motion(&traj, w, samples);
            report.wall_free_space = m.clone();
            m.map(|m| (traj, m))
        } else {
            None
        };
        if let (Some(path), Some(m)) = (&req.plot, &report.wall) {
            use crate::analysis::wall::wall_series;
            let mut series = vec![("above the wall", wall_series(&report.trajectory, m, w))];
            if let Some((t, m)) = &free {
                series.push(("free space", wall_series(t, m, w)));
            }
            let runs: Vec<crate::output::plot::WallRun<'_>> = series
                .iter()
                .map(|(l, [a, b, c])| (*l, [a.as_slice(), b.as_slice(), c.as_slice()]))
                .collect();
            crate::output::plot::plot_wall(
                path,
                &format!("{} — swimming near a plane wall", input.source),
                crate::output::units::System::from_label(&input.units),
                &runs,
            )?;
            report.written[1] = Some(path.clone());
        }
    } else if let Some(path) = &req.plot {
        crate::output::plot::plot_trajectory(
            &report.trajectory,
            path,
            &format!(
                "heliswim bem --time-stepping ({}) — {}",
                stepper.name(),
                input.source
            ),
            crate::output::units::System::from_label(&input.units),
        )?;
        report.written[1] = Some(path.clone());
    }
    report.written[0] = req.out.clone();
    Ok(report)
}

/// Which part's resistance to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Part {
    /// The body alone (6×6).
    Body,
    /// The tail alone (6×6).
    Tail,
    /// Body and tail together (12×12 grand resistance).
    Swimmer,
}

impl Part {
    /// Parse `body`, `tail` or `swimmer`.
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "body" => Ok(Part::Body),
            "tail" => Ok(Part::Tail),
            "swimmer" => Ok(Part::Swimmer),
            other => Err(Error::input(
                field,
                format!("unknown part `{other}`; use body, tail or swimmer"),
            )),
        }
    }
}

/// Sign convention of a resistance report.
pub const CONVENTION: &str = "fluid force and torque on the part(s) = −matrix · motion; torques and rotations about the swimmer-frame origin (body centre)";

/// The `resistance` command's report.
#[derive(Debug, Clone, Serialize)]
pub struct ResistanceReport {
    /// Input source.
    pub source: String,
    /// Part.
    pub part: Part,
    /// Order of rows and columns.
    pub ordering: &'static str,
    /// Sign convention.
    pub convention: &'static str,
    /// The matrix, row by row (6×6 or 12×12).
    pub matrix: Vec<Vec<f64>>,
    /// Unknowns of the solve.
    pub unknowns: usize,
    /// Seconds spent.
    pub seconds: f64,
    /// The channel, if any.
    pub channel: Option<ChannelSpec>,
    /// The plane wall, if any (held fixed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<WallSpec>,
    /// Estimated memory of the boundary-integral solve (bytes; none for RFT).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub memory_bytes: Option<u64>,
}

impl ResistanceReport {
    /// Human-readable matrix.
    pub fn human(&self) -> String {
        use std::fmt::Write as _;
        let part = serde_json::to_value(self.part)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        let mut s = format!(
            "heliswim resistance — {} — part {part} ({} unknowns, {:.2} s)\n",
            self.source, self.unknowns, self.seconds
        );
        let _ = writeln!(
            s,
            "fluid wrench = −R · motion, about the body centre; ordering {}",
            self.ordering
        );
        for r in &self.matrix {
            let _ = writeln!(
                s,
                "{}",
                r.iter()
                    .map(|v| format!("{v:>12.4e}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
        }
        s
    }
}

/// The resource plan of the `resistance` command's solve of `part`: its
/// parts' mesh graded toward the channel's wall or the plane wall, if any.
pub fn part_plan(p: &crate::problem::Problem, part: Part) -> Result<ResourcePlan> {
    let plane = p.wall.as_ref().map(|w| w.kernel());
    let (roles, rhs): (&[Role], usize) = match part {
        Part::Swimmer => (&[Role::Body, Role::Tail], 12),
        Part::Body => (&[Role::Body], 6),
        Part::Tail => (&[Role::Tail], 6),
    };
    crate::hydro::bem::swimmer::plan_near(
        &p.swimmer,
        &p.mesh,
        p.channel.as_ref(),
        plane.as_ref(),
        roles,
        rhs,
    )
}

/// `heliswim resistance --model bem`: the boundary-integral resistance of
/// the body, the tail, or both at tail phase `psi` (rad), about the body
/// centre (the channel or wall, if any, held fixed).
pub fn resistance(
    input: &Loaded,
    overrides: &BemOverrides,
    part: Part,
    psi: f64,
    progress: &dyn Progress,
) -> Result<ResistanceReport> {
    crate::error::finite("--phase", psi)?;
    let config = configured(input, overrides)?;
    let attachment = match part {
        Part::Swimmer => crate::problem::Attachment::Motor,
        Part::Body | Part::Tail => crate::problem::Attachment::None,
    };
    let p = super::problem_with_loads_for(&config, attachment)?;
    progress.begin(1, "assembling and solving the boundary-integral problem");
    let t = std::time::Instant::now();
    let roles: &[Role] = match part {
        Part::Swimmer => &[Role::Body, Role::Tail],
        Part::Body => &[Role::Body],
        Part::Tail => &[Role::Tail],
    };
    let res = match (part, &p.wall) {
        (_, Some(w)) => crate::hydro::bem::swimmer::wall_resistance(
            &p.swimmer,
            p.viscosity,
            &p.mesh,
            w,
            roles,
            psi,
        ),
        // The model's one solve at phase 0, turned to `psi` by its rotation
        // symmetry (free space or a coaxial channel).
        (Part::Swimmer, None) => p.bem_model().and_then(|m| {
            let r = crate::hydro::Hydrodynamics::resistance(
                &m,
                &crate::hydro::Configuration::at_phase(psi),
            )?;
            let mut d = nalgebra::DMatrix::zeros(12, 12);
            d.copy_from(&r.0);
            Ok((d, m.unknowns))
        }),
        (Part::Body, None) => BemModel::single_part(
            &p.swimmer,
            p.viscosity,
            &p.mesh,
            p.channel.as_ref(),
            Role::Body,
            psi,
        ),
        (Part::Tail, None) => BemModel::single_part(
            &p.swimmer,
            p.viscosity,
            &p.mesh,
            p.channel.as_ref(),
            Role::Tail,
            psi,
        ),
    };
    progress.finish();
    let (m, unknowns) = res?;
    all_finite("resistance matrix", m.as_slice())?;
    let memory = part_plan(&p, part)?.memory_bytes;
    Ok(ResistanceReport {
        source: input.source.clone(),
        part,
        ordering: if m.nrows() == 12 {
            "[body U, body Ω, tail U, tail Ω]"
        } else {
            "[U, Ω]"
        },
        convention: CONVENTION,
        matrix: (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
            .collect(),
        unknowns,
        seconds: t.elapsed().as_secs_f64(),
        channel: p.channel,
        wall: p.wall,
        memory_bytes: Some(memory),
    })
}

/// The resource plan of a command's boundary-integral solve (`--dry-run`).
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    /// Input source.
    pub source: String,
    /// The estimate.
    #[serde(flatten)]
    pub plan: ResourcePlan,
    /// The memory limit (bytes).
    pub limit_bytes: u64,
    /// How the limit was chosen.
    pub limit_source: &'static str,
    /// Whether the solve fits under the limit.
    pub fits: bool,
}

impl PlanReport {
    /// Human-readable plan.
    pub fn human(&self) -> String {
        let p = &self.plan;
        format!(
            "heliswim resource plan — {}\n  panels: body {}, tail {}, wall {} → {} unknowns, {}\n  memory: matrix {}, panels {}, right-hand sides {} → {} in all\n  limit: {} ({}) → {}\n",
            self.source,
            p.panels[0],
            p.panels[1],
            p.panels[2],
            p.unknowns,
            p.solver,
            human_bytes(p.matrix_bytes),
            human_bytes(p.panel_bytes),
            human_bytes(p.rhs_bytes),
            human_bytes(p.memory_bytes),
            human_bytes(self.limit_bytes),
            self.limit_source,
            if self.fits {
                "fits"
            } else {
                "would be refused"
            }
        )
    }
}

/// The resource plan of the boundary-integral solve of `input` (with the
/// overrides), without meshing or solving: `--dry-run`; with
/// `time_stepping`, the time stepper's plan (the one it checks before it
/// meshes: [`crate::hydro::bem::plan::ResourcePlan::stepping`]); with a
/// `part`, the `resistance` command's solve of it ([`part_plan`]).
pub fn plan_report(
    input: &Loaded,
    overrides: &BemOverrides,
    time_stepping: bool,
    part: Option<Part>,
) -> Result<PlanReport> {
    let config = configured(input, overrides)?;
    let p = super::problem(&config)?;
    let mut plan = match part {
        Some(part) => part_plan(&p, part)?,
        None => crate::hydro::bem::swimmer::plan(&p.swimmer, &p.mesh, p.channel.as_ref())?,
    };
    if time_stepping {
        plan = crate::hydro::bem::plan::ResourcePlan::stepping(
            crate::hydro::bem::swimmer::moving_counts(&p.swimmer, &p.mesh, p.channel.as_ref())?,
            crate::hydro::bem::stepping::KEPT,
        );
    }
    let (limit_bytes, limit_source) = crate::hydro::bem::plan::limit();
    Ok(PlanReport {
        source: input.source.clone(),
        plan,
        limit_bytes,
        limit_source,
        fits: plan.memory_bytes <= limit_bytes,
    })
}

/// Set the memory limit of boundary-integral solves from `--max-memory`
/// (`8G`, `500M`, `2GiB`, bytes); `None` restores the automatic limit.
pub fn set_max_memory(spec: Option<&str>) -> Result<()> {
    let b = spec
        .map(|s| crate::hydro::bem::plan::parse_bytes("--max-memory", s))
        .transpose()?;
    crate::hydro::bem::plan::set_limit(b);
    Ok(())
}
