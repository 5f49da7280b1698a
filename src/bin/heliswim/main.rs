//! `heliswim` command-line tool: a thin front over [`heliswim::app`]. Each
//! command parses its flags ([`args`]), calls one library function, and
//! prints the report as a table or as JSON. Nothing here computes.

mod args;
mod schema;

use args::{Cli, Command, PresetAction, SweepAction, WallTableAction};
use clap::Parser;
use heliswim::app::{self, Progress};
use heliswim::{Error, Result};
use std::process::ExitCode;
use std::sync::Mutex;

/// Large matrices on huge pages ([`heliswim::alloc`]).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

/// Progress on stderr: a bar for counted work, a spinner for one long step
/// (indicatif hides both when stderr is not a terminal).
struct Bar(Mutex<Option<indicatif::ProgressBar>>);

impl Bar {
    fn new() -> Self {
        Bar(Mutex::new(None))
    }
    fn with(&self, f: impl FnOnce(&indicatif::ProgressBar)) {
        if let Ok(g) = self.0.lock()
            && let Some(b) = g.as_ref()
        {
            f(b)
        }
    }
}

/// Set by the first Ctrl-C while a sweep runs ([`stop_on_ctrl_c`]).
static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

extern "C" fn on_sigint(_: libc::c_int) {
    INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst);
    // A second Ctrl-C ends the process at once (the default action).
    // SAFETY: signal() is async-signal-safe; SIG_DFL has no preconditions.
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_DFL);
    }
}

/// The first Ctrl-C asks the work to stop at its next check (a sweep then
/// keeps its journal and says what it saved); the second ends the process.
/// Only for commands that check (the sweep); elsewhere Ctrl-C stops at once.
fn stop_on_ctrl_c() {
    #[cfg(unix)]
    // SAFETY: the handler only stores an atomic and calls signal().
    unsafe {
        libc::signal(libc::SIGINT, on_sigint as *const () as libc::sighandler_t);
    }
}

impl Progress for Bar {
    fn cancelled(&self) -> bool {
        INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
    }
    fn begin(&self, total: u64, what: &str) {
        let b = if total <= 1 {
            let b = indicatif::ProgressBar::new_spinner();
            b.enable_steady_tick(std::time::Duration::from_millis(120));
            b
        } else {
            let b = indicatif::ProgressBar::new(total);
            if let Ok(s) = indicatif::ProgressStyle::with_template(
                "{msg} {bar:40} {pos}/{len} {elapsed} (eta {eta})",
            ) {
                b.set_style(s);
            }
            b
        };
        b.set_message(what.to_string());
        if let Ok(mut g) = self.0.lock() {
            *g = Some(b);
        }
    }
    fn set(&self, done: u64) {
        self.with(|b| b.set_position(done));
    }
    fn inc(&self) {
        self.with(|b| b.inc(1));
    }
    fn finish(&self) {
        self.with(|b| b.finish_and_clear());
    }
}

/// Print a report as pretty JSON or as its human table.
fn emit<T: serde::Serialize>(
    report: &T,
    json: bool,
    human: impl FnOnce(&T) -> String,
) -> Result<()> {
    if json {
        let s = serde_json::to_string_pretty(report).map_err(|e| Error::Output(e.to_string()))?;
        println!("{s}");
    } else {
        print!("{}", human(report));
    }
    Ok(())
}

/// The one stderr line of a tolerance the sequence did not meet.
fn warn_unconverged<T>(r: &heliswim::analysis::refinement::Refined<T>) {
    if let (Some(t), Some(false)) = (r.tol, r.converged) {
        eprintln!(
            "heliswim: warning: --tol {t:e} not met: estimated relative error {:.2e} ({}) at mesh {:.4}{}",
            r.relative_error,
            r.worst,
            r.mesh_refine.last().copied().unwrap_or(f64::NAN),
            r.stopped
                .as_deref()
                .map(|w| format!(" — stopped: {w}"))
                .unwrap_or_default()
        );
    }
}

/// Run one parsed command: the BEM options' checks and dry runs, then the
/// command itself.
fn run(cmd: &Command) -> Result<()> {
    if bem_checks(cmd)? {
        return Ok(());
    }
    run_solves(cmd)
}

/// The checks of the boundary-integral options every BEM command shares,
/// and their dry runs (`Ok(true)`: answered here).
fn bem_checks(cmd: &Command) -> Result<bool> {
    match cmd {
        Command::Bem { input, .. }
        | Command::Flow { input, .. }
        | Command::Hi { input, .. }
        | Command::HiStudy { input, .. } => {
            input.refuse_coefficients("this command solves Stokes flow on a mesh")?
        }
        Command::Resistance { input, model, .. } | Command::Brownian { input, model, .. }
            if model == "bem" =>
        {
            input.refuse_coefficients("--model bem")?
        }
        _ => {}
    }
    if let Some(b) = cmd.bem_args() {
        app::bem::set_max_memory(b.max_memory.as_deref())?;
        let controlled = b.error_control().goal().is_some();
        let supported = match cmd {
            Command::Bem { time_stepping, .. } => !time_stepping,
            Command::Resistance { model, .. } => model == "bem",
            Command::Hi { .. } | Command::Flow { .. } => true,
            _ => false,
        };
        if controlled && !supported {
            return Err(heliswim::error::Error::input(
                if b.tol.is_some() {
                    "--tol"
                } else {
                    "--estimate-error"
                },
                "error bars are available on bem (period averages), hi, flow, resistance --model bem and table3; not yet on this command",
            ));
        }
        if b.dry_run && controlled {
            let input = cmd.input().expect("BEM commands have an input");
            let part = match cmd {
                Command::Resistance { part, .. } => Some(*part),
                _ => None,
            };
            let l = input.load()?;
            if let Some(req) = cmd.flow_request() {
                app::flow::check(&l, &req?)?;
            }
            let r = app::error_bars::plan(&l, &b.overrides(), part, &b.error_control())?;
            emit(&r, cmd.json(), |r| r.human())?;
            return Ok(true);
        }
        if b.dry_run {
            let input = cmd.input().expect("BEM commands have an input");
            let stepping = matches!(
                cmd,
                Command::Bem {
                    time_stepping: true,
                    ..
                }
            );
            let part = match cmd {
                Command::Resistance { part, .. } => Some(*part),
                _ => None,
            };
            let l = input.load()?;
            // The command's own checks first: a plan that "fits" runs.
            if let Some(req) = cmd.flow_request() {
                app::flow::check(&l, &req?)?;
            }
            let r = app::bem::plan_report(&l, &b.overrides(), stepping, part)?;
            emit(&r, cmd.json(), |r| r.human())?;
            return Ok(true);
        }
    }
    Ok(false)
}

/// The models and solves: `rft` to `flow` (the dispatch runs through four
/// such parts in turn, each a screenful of commands).
fn run_solves(cmd: &Command) -> Result<()> {
    let bar = Bar::new();
    match cmd {
        Command::Rft {
            input,
            phases,
            json,
        } => {
            let l = input.load()?;
            let r = app::rft::rft(&l, &app::rft::RftRequest { phases: *phases }, &bar)?;
            emit(&r, *json, |r| r.human(l.preset.as_ref()))
        }
        Command::Trajectory {
            input,
            periods,
            samples_per_period,
            duration,
            samples,
            rtol,
            atol,
            out,
            plot,
            json,
        } => {
            let req = app::rft::TrajectoryRequest {
                periods: *periods,
                samples_per_period: *samples_per_period,
                duration: *duration,
                samples: *samples,
                rtol: *rtol,
                atol: *atol,
                out: out.clone(),
                plot: plot.clone(),
            };
            let r = app::rft::trajectory(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Calibrate {
            input,
            observed_speed,
            observed_rotation_hz,
            tol,
            json,
        } => {
            let req = app::rft::CalibrateRequest {
                observed_speed: *observed_speed,
                observed_rotation_hz: *observed_rotation_hz,
                tol: *tol,
            };
            let r = app::rft::calibrate(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Bem {
            input,
            bem,
            phases,
            out,
            periods,
            time_stepping,
            rtol,
            plot,
            compare_free_space,
            json,
        } => {
            let l = input.load()?;
            let req = app::bem::BemRequest {
                overrides: bem.overrides(),
                phases: *phases,
                out: out.clone(),
                periods: *periods,
                rtol: *rtol,
                plot: plot.clone(),
                free_space_reference: *compare_free_space,
            };
            if *time_stepping {
                let r = app::bem::bem_time_stepping(&l, &req, &bar)?;
                emit(&r, *json, |r| r.human())
            } else if bem.error_control().goal().is_some() {
                let r = app::error_bars::bem(&l, &req, &bem.error_control(), &bar)?;
                warn_unconverged(&r);
                emit(&r, *json, |r| {
                    format!(
                        "{}{}",
                        r.answer.human(l.preset.as_ref()),
                        app::error_bars::human(r)
                    )
                })
            } else {
                let r = app::bem::bem(&l, &req, &bar)?;
                emit(&r, *json, |r| r.human(l.preset.as_ref()))
            }
        }
        Command::Resistance {
            input,
            bem,
            part,
            model,
            phase,
            json,
        } => {
            let req = app::model::ResistanceRequest {
                overrides: bem.overrides(),
                part: *part,
                model: model.clone(),
                phase: *phase,
            };
            if bem.error_control().goal().is_some() {
                let r = app::error_bars::resistance(
                    &input.load()?,
                    &req.overrides,
                    req.part,
                    req.phase,
                    &bem.error_control(),
                    &bar,
                )?;
                warn_unconverged(&r);
                return emit(&r, *json, |r| {
                    format!("{}{}", r.answer.human(), app::error_bars::human(r))
                });
            }
            let r = app::model::resistance(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Brownian {
            input,
            part,
            model,
            trajectories,
            duration,
            dt,
            samples,
            seed,
            mesh,
            out,
            plot,
            json,
        } => {
            let req = app::brownian::BrownianRequest {
                part: *part,
                model: model.clone(),
                trajectories: *trajectories,
                duration: *duration,
                dt: *dt,
                samples: *samples,
                seed: *seed,
                mesh: *mesh,
                out: out.clone(),
                plot: plot.clone(),
            };
            let r = app::brownian::brownian(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Flow {
            input, bem, json, ..
        } => {
            let req = cmd.flow_request().expect("a flow command")?;
            if bem.error_control().goal().is_some() {
                let r = app::error_bars::flow(&input.load()?, &req, &bem.error_control(), &bar)?;
                warn_unconverged(&r);
                return emit(&r, *json, |r| {
                    format!("{}{}", r.answer.human(), app::error_bars::human(r))
                });
            }
            let r = app::flow::flow(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        _ => run_studies(cmd),
    }
}

/// Reports, optimisations, HI and sweeps: `report` to `sweep`.
fn run_studies(cmd: &Command) -> Result<()> {
    let bar = Bar::new();
    match cmd {
        Command::Report {
            out_dir,
            quick,
            json,
        } => {
            let req = app::paper::PaperRequest {
                out_dir: out_dir.clone(),
                quick: *quick,
            };
            let r = app::paper::report(&req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::OptimizeTail {
            input,
            objective,
            model,
            vary,
            fix,
            start,
            max_evaluations,
            tolerance,
            map_points,
            plot,
            json,
        } => {
            let l = input.load()?;
            let req = app::optimize_tail::OptimizeTailRequest {
                objective: *objective,
                model: model.clone(),
                vary: vary.clone(),
                fix: *fix,
                start: start.clone(),
                max_evaluations: *max_evaluations,
                tolerance: *tolerance,
                map_points: *map_points,
                plot: plot.clone(),
            };
            let r = app::optimize_tail::optimize_tail(&l, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::OptimizeBody {
            modes,
            nodes,
            max_iterations,
            tolerance,
            plot,
            json,
        } => {
            let req = app::optimize::OptimizeRequest {
                options: heliswim::analysis::optimal_body::OptimalBodyOptions {
                    modes: *modes,
                    nodes: *nodes,
                    max_iterations: *max_iterations,
                    tolerance: *tolerance,
                },
                plot: plot.clone(),
            };
            let r = app::optimize::optimize_body(&req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Hi {
            input,
            bem,
            samples,
            quick,
            json,
        } => {
            let req = app::hi::HiRequest {
                overrides: bem.overrides(),
                samples: *samples,
                quick: *quick,
            };
            if bem.error_control().goal().is_some() {
                let r = app::error_bars::hi(&input.load()?, &req, &bem.error_control(), &bar)?;
                warn_unconverged(&r);
                return emit(&r, *json, |r| {
                    format!("{}{}", r.answer.human(), app::error_bars::human(r))
                });
            }
            let r = app::hi::hi(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::HiStudy {
            input,
            bem,
            out_dir,
            format,
            samples,
            json,
        } => {
            let req = app::hi::HiStudyRequest {
                overrides: bem.overrides(),
                out_dir: out_dir.clone(),
                format: format.clone(),
                samples: *samples,
            };
            let r = app::hi::hi_study(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Sweep {
            action: Some(SweepAction::Merge { parts, out }),
            ..
        } => {
            print!("{}", app::sweep::merge(parts, out)?.human(out));
            Ok(())
        }
        Command::Sweep {
            action: None,
            input,
            vary,
            model,
            out,
            journal,
            max_cases,
            shard,
            max_memory,
            tol,
            estimate_error,
        } => {
            app::bem::set_max_memory(max_memory.as_deref())?;
            let req = app::sweep::SweepRequest {
                error: app::error_bars::ErrorControl {
                    tol: *tol,
                    estimate_error: *estimate_error,
                },
                axes: vary
                    .iter()
                    .map(|v| heliswim::analysis::sweep::Axis::parse(v))
                    .collect::<Result<_>>()?,
                model: *model,
                out: out.clone(),
                journal: journal.clone(),
                max_cases: *max_cases,
                shard: shard
                    .as_deref()
                    .map(heliswim::analysis::sweep::Shard::parse)
                    .transpose()?,
            };
            let base = input.load()?.config;
            stop_on_ctrl_c();
            match app::sweep::sweep(&base, &req, &bar) {
                Ok(r) => {
                    print!("{}", r.human());
                    Ok(())
                }
                Err(Error::Cancelled) => {
                    // Say what was kept, and how to go on.
                    if let Ok(Some((kept, total, journal))) = app::sweep::saved(&base, &req) {
                        eprintln!(
                            "sweep interrupted: {kept}/{total} cases saved in {}; run the same command again to continue",
                            journal.display()
                        );
                    }
                    Err(Error::Cancelled)
                }
                Err(e) => Err(e),
            }
        }
        _ => run_validation(cmd),
    }
}

/// `validate` and its tables (`--refinement`, `--error-bars`,
/// `--close-approach`, `--robots`).
fn run_validate(cmd: &Command, bar: &Bar) -> Result<()> {
    match cmd {
        Command::Validate {
            close_approach: true,
            quick,
            json,
            ..
        } => {
            let r = app::close_approach::close_approach(*quick, bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Validate {
            robots: true,
            quick,
            json,
            ..
        } => {
            let r = app::robots::robots(*quick, bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Validate {
            error_bars: true,
            quick,
            json,
            ..
        } => {
            let rows = if *quick {
                app::error_zoo::ZooRows::Quick
            } else {
                app::error_zoo::ZooRows::All
            };
            let r = app::error_zoo::error_zoo(rows, bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Validate {
            refinement: true,
            quick: true,
            ..
        } => Err(heliswim::error::Error::input(
            "--quick",
            "does not apply to --refinement (three meshes of three bodies, seconds)",
        )),
        Command::Validate {
            refinement: true,
            json,
            ..
        } => {
            let r = app::validate::refinement(bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Validate {
            mesh, json, quick, ..
        } => {
            let req = app::validate::ValidateRequest {
                mesh: *mesh,
                quick: *quick,
            };
            let r = app::validate::validate(&req, bar)?;
            emit(&r, *json, |r| r.human())
        }
        _ => Err(heliswim::error::Error::input(
            "command",
            "not a validate command (a bug: please report it)",
        )),
    }
}

/// Comparisons, validation, Table III, wall orbits and steering: `compare` to `steer`.
fn run_validation(cmd: &Command) -> Result<()> {
    let bar = Bar::new();
    match cmd {
        Command::Compare {
            input,
            periods,
            plot,
            json,
        } => {
            let req = app::compare::CompareRequest {
                periods: *periods,
                plot: plot.clone(),
            };
            let r = app::compare::compare(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Validate { .. } => run_validate(cmd, &bar),
        Command::Table3 {
            species,
            quick,
            tol,
            estimate_error,
            json,
        } => {
            let names: Vec<&str> = if species.is_empty() {
                app::table3::SPECIES.to_vec()
            } else {
                species.iter().map(String::as_str).collect()
            };
            let ctl = app::error_bars::ErrorControl {
                tol: *tol,
                estimate_error: *estimate_error,
            };
            if ctl.goal().is_some() {
                let r = app::error_bars::table3(&names, &ctl, &bar)?;
                for row in &r.rows {
                    warn_unconverged(row);
                }
                return emit(&r, *json, |r| r.human());
            }
            let r = app::table3::table3(&names, !quick, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::WallOrbit {
            input,
            table,
            max_periods,
            samples_per_period,
            rtol,
            settle,
            plot,
            out,
            json,
        } => {
            let req = app::wall_orbit::OrbitRequest {
                table: table.clone(),
                max_periods: *max_periods,
                samples_per_period: *samples_per_period,
                rtol: *rtol,
                settle: *settle,
                plot: plot.clone(),
                out: out.clone(),
            };
            let r = app::wall_orbit::wall_orbit(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::StepOut {
            input,
            model,
            points,
            rtol,
            periods,
            plot,
            json,
        } => {
            let req = app::step_out::StepOutRequest {
                model: model.clone(),
                points: *points,
                rtol: *rtol,
                periods: *periods,
                plot: plot.clone(),
            };
            let r = app::step_out::step_out(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Steer {
            input,
            target_velocity,
            path,
            table_out,
            out,
            plot,
            model,
            tol,
            periods,
            json,
        } => {
            let mut req = app::steer::SteerRequest {
                model: model.clone(),
                tol: *tol,
                periods: *periods,
                ..Default::default()
            };
            match (path, target_velocity) {
                (Some(path), _) => {
                    let preq = app::steer::SteerPathRequest {
                        path: path.clone(),
                        table_out: table_out.clone(),
                        out: out.clone(),
                        plot: plot.clone(),
                        leg: req,
                    };
                    let r = app::steer::steer_path(&input.load()?, &preq, &bar)?;
                    emit(&r, *json, |r| r.human())
                }
                (None, v) => {
                    req.target_velocity =
                        v.as_deref().unwrap_or_default().try_into().map_err(|_| {
                            heliswim::Error::input(
                                "--target-velocity",
                                "needs three numbers vx,vy,vz",
                            )
                        })?;
                    let r = app::steer::steer(&input.load()?, &req, &bar)?;
                    emit(&r, *json, |r| r.human())
                }
            }
        }
        _ => run_tables(cmd),
    }
}

/// U-turns, wall tables, the schema and presets: the last part.
fn run_tables(cmd: &Command) -> Result<()> {
    let bar = Bar::new();
    match cmd {
        Command::UTurn {
            input,
            model,
            initial_angle,
            samples,
            plot,
            json,
        } => {
            let req = app::u_turn::UTurnRequest {
                model: model.clone(),
                initial_angle: *initial_angle,
                samples: *samples,
                plot: plot.clone(),
            };
            let r = app::u_turn::u_turn(&input.load()?, &req, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::WallTable { action } => match action {
            WallTableAction::Build {
                input,
                bem,
                heights,
                top,
                pitch_max,
                pitches,
                rolls,
                held_out,
                seed,
                out,
                shard,
                json,
            } => {
                app::bem::set_max_memory(bem.max_memory.as_deref())?;
                let mut l = input.load()?;
                bem.overrides().apply(&mut l.config)?;
                let req = app::wall_table::BuildRequest {
                    settings: heliswim::analysis::wall_table::TableSettings {
                        heights: *heights,
                        top: *top,
                        pitch_max: *pitch_max,
                        pitches: *pitches,
                        rolls: *rolls,
                        held_out: *held_out,
                        seed: *seed,
                    },
                    out: out.clone().unwrap_or_default(),
                    shard: shard
                        .as_deref()
                        .map(heliswim::analysis::sweep::Shard::parse)
                        .transpose()?,
                    dry_run: bem.dry_run,
                };
                let r = app::wall_table::build(&l, &req, &bar)?;
                emit(&r, *json, |r| r.human())
            }
            WallTableAction::Validate {
                input,
                bem,
                table,
                periods,
                rtol,
                json,
            } => {
                let mut l = input.load()?;
                bem.overrides().apply(&mut l.config)?;
                let req = app::wall_table::ValidateRequest {
                    table: table.clone(),
                    periods: *periods,
                    rtol: *rtol,
                    ..Default::default()
                };
                let r = app::wall_table::validate(&l, &req, &bar)?;
                emit(&r, *json, |r| r.human())
            }
            WallTableAction::Merge { parts, out, json } => {
                let r = app::wall_table::merge(parts, out, &bar)?;
                emit(&r, *json, |r| r.human())
            }
        },
        Command::Schema { cli } => {
            let value = if *cli {
                schema::cli(&<Cli as clap::CommandFactory>::command())
            } else {
                heliswim::config::schema()
            };
            emit(&value, true, |_| String::new())
        }
        Command::Presets { action } => match action {
            PresetAction::List { json } => emit(&app::presets::list(), *json, |l| {
                l.iter()
                    .map(|p| format!("{:<22} {}\n", p.name, p.description))
                    .collect()
            }),
            PresetAction::Show { name } => {
                print!("{}", app::presets::show(name)?);
                Ok(())
            }
        },
        _ => Err(heliswim::error::Error::input(
            "command",
            "not handled by this binary (a bug: please report it)",
        )),
    }
}

/// `--threads N`: the process's rayon pool, set once before any work (the
/// one place the binary sets it; dense algebra follows its width).
fn threads(n: Option<usize>) -> heliswim::Result<()> {
    let Some(n) = n else { return Ok(()) };
    if n == 0 || n > 4096 {
        return Err(heliswim::Error::input(
            "--threads",
            format!("must be 1 to 4096 (got {n})"),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global()
        .map_err(|e| heliswim::Error::input("--threads", e.to_string()))?;
    // faer follows: the library passes `parallel::dense()`, the pool's width.
    Ok(())
}

fn main() -> ExitCode {
    // A closed pipe (`heliswim schema | head`) ends the process quietly, as
    // for any Unix filter, instead of a panic in `println!`: restore the
    // default SIGPIPE action that Rust's runtime sets to ignore.
    #[cfg(target_os = "linux")]
    // SAFETY: setting a signal's disposition to SIG_DFL before any thread
    // starts has no preconditions.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Argument errors in one line (clap's first line, without the usage block).
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind::{
                DisplayHelp, DisplayHelpOnMissingArgumentOrSubcommand, DisplayVersion,
            };
            if matches!(
                e.kind(),
                DisplayHelp | DisplayVersion | DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            eprintln!("{} (see heliswim --help)", first.trim_end());
            return ExitCode::from(2);
        }
    };
    // `HELISWIM_CHECK_ARGS=1 heliswim …` stops after parsing: scripts/check-commands
    // uses it to check that every command the guide shows still parses.
    if std::env::var_os("HELISWIM_CHECK_ARGS").is_some() {
        return ExitCode::SUCCESS;
    }
    if let Err(e) = threads(cli.threads) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    match run(&cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
