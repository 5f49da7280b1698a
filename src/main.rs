//! `heliswim` command-line tool: a thin front over [`heliswim::app`]. Each
//! command parses its flags, calls one library function, and prints the
//! report as a table or as JSON. Nothing here computes.

use clap::{Args, Parser, Subcommand, ValueEnum};
use heliswim::app::{self, BemOverrides, Loaded, Overrides, Progress, Source};
use heliswim::hydro::rft::CoefficientSet;
use heliswim::swim::ActuationFrame;
use heliswim::{Error, Result};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;

#[derive(Parser)]
#[command(
    name = "heliswim",
    version,
    about = "Kinematics of two-link helical micro/nano-swimmers: RFT, improved RFT and a boundary-integral Stokes solver"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Period-averaged swimming velocities from resistive force theory.
    Rft {
        #[command(flatten)]
        input: Input,
        /// Phase samples per period for the averages.
        #[arg(long, default_value_t = 64)]
        phases: usize,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Time series of the 6-DOF (or constrained) trajectory.
    Trajectory {
        #[command(flatten)]
        input: Input,
        /// Whole periods (of the tail's rotation relative to the body) to simulate.
        #[arg(long, default_value_t = 3)]
        periods: usize,
        /// Output samples per period.
        #[arg(long, default_value_t = 64)]
        samples_per_period: usize,
        /// Relative tolerance of the integrator.
        #[arg(long, default_value_t = 1e-9)]
        rtol: f64,
        /// Absolute tolerance (positions in units of the body length; quaternion and phase as is).
        #[arg(long, default_value_t = 1e-12)]
        atol: f64,
        /// Write the time series to this CSV file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Plot trajectory and velocities to this .svg or .png file.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print a JSON summary instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Find Υ_T,x and Υ_R,x that reproduce an observed speed and body rotation (Table III).
    Calibrate {
        #[command(flatten)]
        input: Input,
        /// Observed forward speed (length unit per time unit, e.g. m/s). Default: the preset's observation.
        #[arg(long, allow_negative_numbers = true)]
        observed_speed: Option<f64>,
        /// Observed body rotation rate in Hz (revolutions per time unit). Default: the preset's observation.
        #[arg(long, allow_negative_numbers = true)]
        observed_rotation_hz: Option<f64>,
        /// Relative tolerance on both targets.
        #[arg(long, default_value_t = 1e-10)]
        tol: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Period-averaged velocities and forces from the boundary-integral Stokes solver.
    Bem {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// Phase samples per period for the averages.
        #[arg(long, default_value_t = 64)]
        phases: usize,
        /// Write a time series over whole periods to this CSV file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Periods of the time series written with --out (and of --time-stepping).
        #[arg(long, default_value_t = 1)]
        periods: usize,
        /// Move the swimmer through the channel in time (the paper's moving-mesh
        /// run): re-solve at every stage with the wall factored once.
        #[arg(long)]
        time_stepping: bool,
        /// Relative tolerance of the time stepping.
        #[arg(long, default_value_t = 1e-5)]
        rtol: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Resistance matrix of the body, the tail, or both (boundary-integral solver).
    Resistance {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// Which part: body, tail (alone in the fluid), or swimmer (12×12).
        #[arg(long, value_enum, default_value_t = PartArg::Swimmer)]
        part: PartArg,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Hydrodynamic-interaction coefficients (eqs. 15–19, Table VI) from the boundary-integral solver.
    Hi {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// Samples per period.
        #[arg(long, default_value_t = 64)]
        samples: usize,
        /// Skip the mesh-convergence and free-space/ramp comparisons (one solve).
        #[arg(long)]
        quick: bool,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The paper's parametric studies (Figs. 8–10): HI coefficients against N_λ and B₀, CSV and plots.
    HiStudy {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// Directory for hi_waves.csv, hi_amplitude.csv and the plots.
        #[arg(long, default_value = "hi-study")]
        out_dir: PathBuf,
        /// Plot format: svg or png.
        #[arg(long, default_value = "svg")]
        format: String,
        /// Samples per period.
        #[arg(long, default_value_t = 32)]
        samples: usize,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Sweep any config keys (grid of --vary axes), cases in parallel, resumable.
    Sweep {
        #[command(flatten)]
        input: Input,
        /// Axis `key=a:b:n` (n values from a to b) or `key=v1,v2,…`; repeat for a grid.
        #[arg(long, required = true)]
        vary: Vec<String>,
        /// What to compute per case.
        #[arg(long, value_enum, default_value_t = SweepModel::Rft)]
        model: SweepModel,
        /// Result table (CSV), written atomically when the sweep completes.
        #[arg(long)]
        out: PathBuf,
        /// Journal of finished cases (default: OUT.journal.jsonl); a restarted
        /// sweep resumes from it.
        #[arg(long)]
        journal: Option<PathBuf>,
        /// Compute at most this many new cases, then stop (run a sweep in chunks).
        #[arg(long)]
        max_cases: Option<usize>,
    },
    /// 6-DOF trajectories of classic RFT, improved RFT (HI coefficients from the
    /// boundary-integral solver) and the boundary-integral model, in free space.
    Compare {
        #[command(flatten)]
        input: Input,
        /// Periods (of the boundary-integral model's relative rotation).
        #[arg(long, default_value_t = 10)]
        periods: usize,
        /// Plot the three lab paths together (.svg or .png).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The paper's validation cases (sections III.B–D) with the boundary-integral solver.
    Validate {
        /// Mesh refinement factor.
        #[arg(long, default_value_t = 1.0)]
        mesh: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// List or show the presets (every case of the paper).
    Presets {
        #[command(subcommand)]
        action: PresetAction,
    },
}

#[derive(Subcommand)]
enum PresetAction {
    /// One line per preset.
    List {
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Print a preset as a TOML config (a starting point for your own).
    Show {
        /// Preset name.
        name: String,
    },
}

#[derive(Clone, Copy, ValueEnum, Debug)]
enum SweepModel {
    /// Period averages from RFT.
    Rft,
    /// Period averages from the boundary-integral solver.
    Bem,
    /// HI coefficients from the boundary-integral solver.
    Hi,
}

#[derive(Clone, Copy, ValueEnum)]
enum PartArg {
    Body,
    Tail,
    Swimmer,
}

#[derive(Args)]
struct BemArgs {
    /// Mesh refinement factor (overrides mesh.refine; 2 = panels half as large).
    #[arg(long)]
    mesh: Option<f64>,
    /// Put the swimmer in a coaxial channel of this diameter (overrides [channel]).
    #[arg(long)]
    channel_diameter: Option<f64>,
    /// Channel length (default: the config's, or 10 × the diameter).
    #[arg(long)]
    channel_length: Option<f64>,
    /// Ignore any [channel]: unbounded fluid.
    #[arg(long, conflicts_with_all = ["channel_diameter", "channel_length"])]
    free_space: bool,
}

impl BemArgs {
    fn overrides(&self) -> BemOverrides {
        BemOverrides {
            mesh: self.mesh,
            channel_diameter: self.channel_diameter,
            channel_length: self.channel_length,
            free_space: self.free_space,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum FrameArg {
    Lab,
    Body,
}

#[derive(Clone, Copy, ValueEnum)]
enum CoeffArg {
    Lighthill,
    GrayHancock,
}

#[derive(Args)]
struct Input {
    /// Use a built-in preset (see `heliswim presets list`).
    #[arg(long, conflicts_with = "config")]
    preset: Option<String>,
    /// Read a TOML config file.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Override actuation.frame.
    #[arg(long, value_enum)]
    frame: Option<FrameArg>,
    /// Override model.dofs ("6", "4", or e.g. "tx,ty,tz,rx").
    #[arg(long)]
    dofs: Option<String>,
    /// Override model.coefficients.
    #[arg(long, value_enum)]
    coefficients: Option<CoeffArg>,
}

impl Input {
    fn load(&self) -> Result<Loaded> {
        let source = match (&self.preset, &self.config) {
            (Some(name), None) => Source::Preset(name.clone()),
            (None, Some(path)) => Source::File(path.clone()),
            _ => {
                return Err(Error::input(
                    "--preset/--config",
                    "give exactly one of --preset NAME or --config FILE",
                ));
            }
        };
        let overrides = Overrides {
            frame: self.frame.map(|f| match f {
                FrameArg::Lab => ActuationFrame::Lab,
                FrameArg::Body => ActuationFrame::Body,
            }),
            dofs: self.dofs.clone(),
            coefficients: self.coefficients.map(|c| match c {
                CoeffArg::Lighthill => CoefficientSet::Lighthill,
                CoeffArg::GrayHancock => CoefficientSet::GrayHancock,
            }),
        };
        app::load(&source, &overrides)
    }
}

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

impl Progress for Bar {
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

fn run(cmd: &Command) -> Result<()> {
    let bar = Bar::new();
    match cmd {
        Command::Rft {
            input,
            phases,
            json,
        } => {
            let l = input.load()?;
            let r = app::rft::rft(&l, *phases)?;
            emit(&r, *json, |r| r.human(l.preset.as_ref()))
        }
        Command::Trajectory {
            input,
            periods,
            samples_per_period,
            rtol,
            atol,
            out,
            plot,
            json,
        } => {
            let req = app::rft::TrajectoryRequest {
                periods: *periods,
                samples_per_period: *samples_per_period,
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
            let r =
                app::rft::calibrate(&input.load()?, *observed_speed, *observed_rotation_hz, *tol)?;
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
            json,
        } => {
            let l = input.load()?;
            let req = app::bem::BemRequest {
                overrides: bem.overrides(),
                phases: *phases,
                out: out.clone(),
                periods: *periods,
                rtol: *rtol,
            };
            if *time_stepping {
                let r = app::bem::bem_time_stepping(&l, &req, &bar)?;
                emit(&r, *json, |r| r.human())
            } else {
                let r = app::bem::bem(&l, &req, &bar)?;
                emit(&r, *json, |r| r.human(l.preset.as_ref()))
            }
        }
        Command::Resistance {
            input,
            bem,
            part,
            json,
        } => {
            let part = match part {
                PartArg::Body => app::bem::Part::Body,
                PartArg::Tail => app::bem::Part::Tail,
                PartArg::Swimmer => app::bem::Part::Swimmer,
            };
            let r = app::bem::resistance(&input.load()?, &bem.overrides(), part, &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Hi {
            input,
            bem,
            samples,
            quick,
            json,
        } => {
            let r = app::hi::hi(&input.load()?, &bem.overrides(), *samples, *quick, &bar)?;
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
            input,
            vary,
            model,
            out,
            journal,
            max_cases,
        } => {
            let req = app::sweep::SweepRequest {
                axes: vary
                    .iter()
                    .map(|v| heliswim::analysis::sweep::Axis::parse(v))
                    .collect::<Result<_>>()?,
                model: match model {
                    SweepModel::Rft => app::sweep::SweepModel::Rft,
                    SweepModel::Bem => app::sweep::SweepModel::Bem,
                    SweepModel::Hi => app::sweep::SweepModel::Hi,
                },
                out: Some(out.clone()),
                journal: journal.clone(),
                max_cases: *max_cases,
            };
            let r = app::sweep::sweep(&input.load()?.config, &req, &bar)?;
            print!("{}", r.human());
            Ok(())
        }
        Command::Compare {
            input,
            periods,
            plot,
            json,
        } => {
            let r = app::compare::compare(&input.load()?, *periods, plot.clone(), &bar)?;
            emit(&r, *json, |r| r.human())
        }
        Command::Validate { mesh, json } => {
            let r = app::validate::validate(*mesh, &bar)?;
            emit(&r, *json, |r| r.human())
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
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
