//! Command-line arguments (clap) and their conversion into the library's
//! inputs. No computation.

use clap::{Args, Parser, Subcommand};
use heliswim::app::{self, BemOverrides, Loaded, Overrides, Source};
use heliswim::hydro::bem::fast::Solver;
use heliswim::hydro::rft::CoefficientSet;
use heliswim::swim::ActuationFrame;
use heliswim::{Error, Result};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "heliswim",
    version,
    about = "Kinematics of two-link helical micro/nano-swimmers: RFT, improved RFT and a boundary-integral Stokes solver"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
    /// Threads for the parallel work (sweep cases, ensembles, phases, the
    /// dense linear algebra); default: every core (or RAYON_NUM_THREADS).
    #[arg(long, global = true)]
    pub(crate) threads: Option<usize>,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Period-averaged swimming velocities from resistive force theory.
    Rft {
        #[command(flatten)]
        input: Input,
        /// Phase samples per period for the averages.
        #[arg(long, default_value_t = app::rft::RftRequest::default().phases)]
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
        #[arg(long, default_value_t = app::rft::TrajectoryRequest::default().periods)]
        periods: usize,
        /// Output samples per period.
        #[arg(long, default_value_t = app::rft::TrajectoryRequest::default().samples_per_period)]
        samples_per_period: usize,
        /// Run for this long instead of --periods (the config's time unit, e.g. s): a passive body, a static field, or part of a period.
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// Output intervals of a --duration run (default: --samples-per-period per period, or 512 without a period).
        #[arg(long)]
        samples: Option<usize>,
        /// Relative tolerance of the integrator.
        #[arg(long, default_value_t = app::rft::TrajectoryRequest::default().rtol, allow_negative_numbers = true)]
        rtol: f64,
        /// Absolute tolerance (positions in units of the body length; quaternion and phase as is).
        #[arg(long, default_value_t = app::rft::TrajectoryRequest::default().atol, allow_negative_numbers = true)]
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
        #[arg(long, default_value_t = app::rft::CalibrateRequest::default().tol, allow_negative_numbers = true)]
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
        #[arg(long, default_value_t = app::bem::BemRequest::default().phases)]
        phases: usize,
        /// Write a time series over whole periods to this CSV file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Periods of the time series written with --out (and of --time-stepping).
        #[arg(long, default_value_t = app::bem::BemRequest::default().periods)]
        periods: usize,
        /// Move the swimmer in time relative to its surroundings (the paper's
        /// moving-mesh run): free space, a channel (its wall factored once) or
        /// a plane wall ([wall]; then the JSON adds distance, circling, drift).
        #[arg(long)]
        time_stepping: bool,
        /// Relative tolerance of the time stepping.
        #[arg(long, default_value_t = app::bem::BemRequest::default().rtol, allow_negative_numbers = true)]
        rtol: f64,
        /// With --time-stepping above a wall: plot (.svg/.png) the path seen
        /// from the fluid side, the direction of travel and the wall distance.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// With --time-stepping above a wall: also run the same swimmer in
        /// free space and report its turning against the same plane.
        #[arg(long)]
        compare_free_space: bool,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Resistance matrix of the body, the tail, or both at a tail phase (boundary integral by default, or RFT).
    Resistance {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// Which part: body, tail (alone in the fluid), or swimmer (12×12).
        #[arg(long, value_enum, default_value_t = app::model::ResistanceRequest::default().part)]
        part: app::bem::Part,
        /// Which model: rft, improved-rft or bem (boundary integral).
        #[arg(long, default_value_t = app::model::ResistanceRequest::default().model)]
        model: String,
        /// Tail phase ψ (rad).
        #[arg(long, default_value_t = app::model::ResistanceRequest::default().phase, allow_negative_numbers = true)]
        phase: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Brownian ensembles: thermal noise (the config's [thermal]) on a swimmer or a passive body; MSD, orientation correlation and fitted diffusion coefficients.
    Brownian {
        #[command(flatten)]
        input: Input,
        /// What moves: swimmer (motor running), locked (motor stopped), body or tail alone.
        #[arg(long, value_enum, default_value_t = app::brownian::BrownianRequest::default().part)]
        part: app::brownian::BrownianPart,
        /// Which model gives the resistance: rft, improved-rft, bem (boundary integral, free space) or wall-table (next to the config's [wall], with the drift kT ∇·M from the table's derivatives).
        #[arg(long, default_value_t = app::brownian::BrownianRequest::default().model)]
        model: String,
        /// Number of trajectories.
        #[arg(long, default_value_t = app::brownian::BrownianRequest::default().trajectories)]
        trajectories: usize,
        /// Duration (time units; default: 20 decorrelation times of the swimmer axis).
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// Time step (default: the smallest of 1/16 tail period, 0.01/(kT tr M_ΩΩ), 0.01/tumble rate, the sample interval).
        #[arg(long, allow_negative_numbers = true)]
        dt: Option<f64>,
        /// Output intervals per trajectory.
        #[arg(long, default_value_t = app::brownian::BrownianRequest::default().samples)]
        samples: usize,
        /// Random seed (default: the config's thermal.seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Mesh refinement of the boundary-integral model (mesh.refine).
        #[arg(long, allow_negative_numbers = true)]
        mesh: Option<f64>,
        /// Write every sample to this CSV file (trajectory, t, x, y, z, qw, qx, qy, qz).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Plot MSD and orientation correlation against lag to this .svg or .png file.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Fluid velocity around the swimmer at given points (boundary-integral solver).
    Flow {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// CSV file with header `x,y,z`: points in the swimmer frame (origin at the body centre).
        #[arg(long, conflicts_with = "plane")]
        points: Option<std::path::PathBuf>,
        /// A grid on a coordinate plane of the swimmer frame instead of points.
        #[arg(long, value_enum)]
        plane: Option<app::flow::Plane>,
        /// Extent of the plane a0,a1,b0,b1 in its two coordinates (default: the swimmer with half a body length around it).
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            requires = "plane"
        )]
        extent: Option<Vec<f64>>,
        /// Grid points along the plane's longer side (the other in proportion).
        #[arg(long, default_value_t = app::flow::FlowRequest::default().resolution, requires = "plane")]
        resolution: usize,
        /// Value of the plane's third coordinate (z for xy, y for xz, x for yz).
        #[arg(
            long,
            default_value_t = app::flow::FlowRequest::default().offset,
            allow_negative_numbers = true,
            requires = "plane"
        )]
        offset: f64,
        /// Plot of the plane: speed as colour and streamlines (.svg or .png).
        #[arg(long, requires = "plane")]
        plot: Option<std::path::PathBuf>,
        /// VTK output F.vtu (the field) and F.surface.vtu (the solved surfaces) for ParaView.
        #[arg(long)]
        vtk: Option<std::path::PathBuf>,
        /// Whether the tail spins (false: swimming velocities imposed with the tail not rotating, a dragged swimmer as in the paper's Fig. 5(a)).
        #[arg(long, default_value_t = app::flow::FlowRequest::default().tail_rotating, action = clap::ArgAction::Set)]
        tail_rotating: bool,
        /// Tail phase ψ (rad).
        #[arg(long, default_value_t = app::flow::FlowRequest::default().phase, allow_negative_numbers = true)]
        phase: f64,
        /// Frame of the velocities: lab (the fluid's) or swimmer (the body's translation subtracted). Named so because `--frame` sets the actuation frame.
        #[arg(long, value_enum, default_value_t = app::flow::FlowRequest::default().flow_frame)]
        flow_frame: app::flow::FlowFrame,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The helical tail that swims farthest per motor turn or most efficiently (Purcell's D_x U²/P) for the config's body: Nelder–Mead over the tail's amplitude, wavelength and length.
    OptimizeTail {
        #[command(flatten)]
        input: Input,
        /// What to maximise.
        #[arg(long, value_enum, default_value_t = app::optimize_tail::OptimizeTailRequest::default().objective)]
        objective: app::optimize_tail::TailObjective,
        /// Model: rft (the config's classic or improved RFT) or bem (one boundary-integral solve per evaluation).
        #[arg(long, default_value_t = app::optimize_tail::OptimizeTailRequest::default().model)]
        model: String,
        /// Tail parameters varied, comma-separated.
        #[arg(long, value_enum, value_delimiter = ',', default_values_t = app::optimize_tail::OptimizeTailRequest::default().vary)]
        vary: Vec<app::optimize_tail::TailParameter>,
        /// What is held: the tail's axial length or the filament's arc length.
        #[arg(long, value_enum, default_value_t = app::optimize_tail::OptimizeTailRequest::default().fix)]
        fix: app::optimize_tail::TailFix,
        /// Starting values of the varied parameters, comma-separated (default: the config's tail).
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        start: Option<Vec<f64>>,
        /// Objective evaluations at most.
        #[arg(long, default_value_t = app::optimize_tail::OptimizeTailRequest::default().max_evaluations)]
        max_evaluations: u64,
        /// Stop when the simplex's relative objectives differ by less than this.
        #[arg(long, default_value_t = app::optimize_tail::OptimizeTailRequest::default().tolerance, allow_negative_numbers = true)]
        tolerance: f64,
        /// Grid points per axis of the map (with --plot).
        #[arg(long, default_value_t = app::optimize_tail::OptimizeTailRequest::default().map_points)]
        map_points: usize,
        /// Map of the objective over the first two varied parameters: .svg or .png.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The axisymmetric body of least axial Stokes drag at the volume of a unit-diameter sphere (Pironneau 1973), by the axisymmetric boundary-integral solver and Nelder–Mead.
    OptimizeBody {
        /// Legendre modes of the meridian's tangent angle.
        #[arg(long, default_value_t = app::optimize::OptimizeRequest::default().options.modes)]
        modes: usize,
        /// Gauss–Legendre nodes per panel of the axisymmetric boundary-integral solver (4 to 20).
        #[arg(long, default_value_t = app::optimize::OptimizeRequest::default().options.nodes)]
        nodes: usize,
        /// Nelder–Mead iterations at most.
        #[arg(long, default_value_t = app::optimize::OptimizeRequest::default().options.max_iterations)]
        max_iterations: u64,
        /// Stop when the simplex's drag ratios differ by less than this.
        #[arg(long, default_value_t = app::optimize::OptimizeRequest::default().options.tolerance, allow_negative_numbers = true)]
        tolerance: f64,
        /// Plot of the meridians (optimum, best spheroid, sphere): .svg or .png.
        #[arg(long)]
        plot: Option<std::path::PathBuf>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Reproduce the paper: every covered table and figure, the paper's values beside heliswim's, into a folder (index.html, figures, report.json).
    Report {
        /// Output folder.
        #[arg(long, default_value_os_t = app::paper::PaperRequest::default().out_dir)]
        out_dir: std::path::PathBuf,
        /// No mesh refinements, no joint table, robot tails in free space (about a minute on two cores).
        #[arg(long)]
        quick: bool,
        /// Print the JSON (also written to report.json) instead of a summary.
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
        #[arg(long, default_value_t = app::hi::HiRequest::default().samples)]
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
        #[arg(long, default_value_os_t = app::hi::HiStudyRequest::default().out_dir)]
        out_dir: PathBuf,
        /// Plot format: svg or png.
        #[arg(long, default_value_t = app::hi::HiStudyRequest::default().format)]
        format: String,
        /// Samples per period.
        #[arg(long, default_value_t = app::hi::HiStudyRequest::default().samples)]
        samples: usize,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Sweep any config keys (grid of --vary axes), cases in parallel, resumable.
    #[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Sweep {
        /// `merge`: join the shard tables of a job array.
        #[command(subcommand)]
        action: Option<SweepAction>,
        #[command(flatten)]
        input: Input,
        /// Axis `key=a:b:n` (n values from a to b) or `key=v1,v2,…`; repeat for a grid.
        #[arg(long, required = true)]
        vary: Vec<String>,
        /// What to compute per case.
        #[arg(long, value_enum, default_value_t = app::sweep::SweepRequest::default().model)]
        model: app::sweep::SweepModel,
        /// Result table (CSV), written atomically when the sweep completes
        /// (with --shard: the part's table, to merge).
        #[arg(long, required = true)]
        out: Option<PathBuf>,
        /// Journal of finished cases (default: OUT.journal.jsonl); a restarted
        /// sweep resumes from it.
        #[arg(long)]
        journal: Option<PathBuf>,
        /// Compute at most this many new cases, then stop (run a sweep in chunks).
        #[arg(long)]
        max_cases: Option<usize>,
        /// Compute only the K-th of N disjoint parts of the grid (0 ≤ K < N),
        /// e.g. `--shard $SLURM_ARRAY_TASK_ID/N` in a job array.
        #[arg(long)]
        shard: Option<String>,
        /// Memory limit of the cases in flight together, e.g. 8G (default: 80 %
        /// of the available memory); fewer cases run at once to stay under it.
        #[arg(long)]
        max_memory: Option<String>,
        /// Refine each case's mesh (×1.25 a step) until its estimated relative errors are ≤ TOL (--model bem or hi; adds KEY_error, relative_error, mesh_refine, solves, converged columns; one case at a time).
        #[arg(long, allow_negative_numbers = true)]
        tol: Option<f64>,
        /// Each case's error estimate at the requested mesh (two coarser solves; the KEY_error columns).
        #[arg(long)]
        estimate_error: bool,
    },
    /// 6-DOF trajectories of classic RFT, improved RFT (HI coefficients from the
    /// boundary-integral solver) and the boundary-integral model, in free space.
    Compare {
        #[command(flatten)]
        input: Input,
        /// Periods (of the boundary-integral model's relative rotation).
        #[arg(long, default_value_t = app::compare::CompareRequest::default().periods)]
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
        /// Mesh refinement factor, times each preset's own (the validation cases only).
        #[arg(long, default_value_t = app::validate::ValidateRequest::default().mesh, allow_negative_numbers = true, conflicts_with_all = ["refinement", "error_bars", "close_approach", "robots"])]
        mesh: f64,
        /// Instead: the refinement study on isolated bodies with exact resistances.
        #[arg(long)]
        refinement: bool,
        /// Instead: the error bars (--estimate-error, --tol) against exact or independent answers.
        #[arg(long, conflicts_with = "refinement")]
        error_bars: bool,
        /// Instead: surfaces close together (a sphere near a wall, in a sealed tube) against exact and independent answers.
        #[arg(long, conflicts_with_all = ["refinement", "error_bars"])]
        close_approach: bool,
        /// Instead: the four cm-scale robots in their sealed tube and in the open one, with error bars.
        #[arg(long, conflicts_with_all = ["refinement", "error_bars", "close_approach"])]
        robots: bool,
        /// Alone: the cases that take seconds (not the robots in their sealed tube: --robots has them, with error bars); with --error-bars: the resistance cases only (skip the base case's HI coefficients and their mesh ×3 reference); with --close-approach: the default calls only (no --tol runs); with --robots: the sealed tube only.
        #[arg(long)]
        quick: bool,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Table III: the three bacteria observed, the paper's RFT, heliswim's RFT
    /// and the boundary-integral prediction without fitted factors.
    Table3 {
        /// Species (presets) to compute (default: all three).
        #[arg(long)]
        species: Vec<String>,
        /// Skip the mesh-refinement check (one boundary-integral solve per species).
        #[arg(long)]
        quick: bool,
        /// Refine each species' mesh (×1.25 a step) until the boundary integral's speed, rotation and extracted factors have estimated relative errors ≤ TOL (replaces the ×1.5 check).
        #[arg(long, conflicts_with = "quick", allow_negative_numbers = true)]
        tol: Option<f64>,
        /// Each species' boundary-integral columns with their error estimate (two coarser solves; replaces the ×1.5 check).
        #[arg(long, conflicts_with = "quick")]
        estimate_error: bool,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The swimmer's boundary-integral resistance above a plane wall, tabulated over height, pitch and tail roll (`build`, sharded with `--shard K/N` and joined by `merge`), for `[model] kind = "wall-table"`.
    WallTable {
        #[command(subcommand)]
        action: WallTableAction,
    },
    /// The swimmer's long-time fate above a plane wall with the wall table model: integrate until height and pitch settle (a circling orbit, with its radius and the stability of the section map), or it reaches the wall, or escapes.
    WallOrbit {
        #[command(flatten)]
        input: Input,
        /// The wall table (.npz; default: the config's model.table).
        #[arg(long)]
        table: Option<PathBuf>,
        /// Most periods to integrate.
        #[arg(long, default_value_t = app::wall_orbit::OrbitRequest::default().max_periods)]
        max_periods: usize,
        /// Output samples per period.
        #[arg(long, default_value_t = app::wall_orbit::OrbitRequest::default().samples_per_period)]
        samples_per_period: usize,
        /// Relative tolerance of the integrator.
        #[arg(long, default_value_t = app::wall_orbit::OrbitRequest::default().rtol, allow_negative_numbers = true)]
        rtol: f64,
        /// Settled when successive section points differ by less than this (height in body lengths, pitch in rad).
        #[arg(long, default_value_t = app::wall_orbit::OrbitRequest::default().settle, allow_negative_numbers = true)]
        settle: f64,
        /// Plot height and pitch against time and the path seen from the fluid side (.svg or .png).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Write the whole run as CSV.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// Step-out of a magnetically turned swimmer in its rotating [field]: the frequency above which the moment slips behind the field, and speed, mean spin and wobble from 0.1 to 2 × it.
    StepOut {
        #[command(flatten)]
        input: Input,
        /// Model: rft (the config's resistive force theory) or bem (the boundary integral).
        #[arg(long, default_value_t = app::step_out::StepOutRequest::default().model)]
        model: String,
        /// Points on the curve from 0.1 to 2 × the step-out frequency.
        #[arg(long, default_value_t = app::step_out::StepOutRequest::default().points)]
        points: usize,
        /// Relative width of the final bisection bracket on the step-out frequency.
        #[arg(long, default_value_t = app::step_out::StepOutRequest::default().rtol, allow_negative_numbers = true)]
        rtol: f64,
        /// Field periods integrated per curve point (means over the second half, or over whole slip cycles).
        #[arg(long, default_value_t = app::step_out::StepOutRequest::default().periods)]
        periods: usize,
        /// Plot speed, spin and wobble against the field frequency (.svg or .png).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The rotating field (axis, frequency, strength) that moves a magnetically turned swimmer at a target lab velocity, gravity compensated (open loop, Mahoney et al. 2011).
    Steer {
        #[command(flatten)]
        input: Input,
        /// Target lab velocity vx,vy,vz (length per time unit, e.g. m/s).
        #[arg(
            long,
            value_delimiter = ',',
            allow_negative_numbers = true,
            required_unless_present = "path",
            conflicts_with = "path"
        )]
        target_velocity: Option<Vec<f64>>,
        /// Instead: follow waypoints, a CSV t,x,y,z (lab; the swimmer starts at the origin at t = 0): a field per leg, a field table, and the simulated path.
        #[arg(long)]
        path: Option<PathBuf>,
        /// With --path: write the field table (CSV t,Bx,By,Bz, for [field] kind = "table").
        #[arg(long, requires = "path")]
        table_out: Option<PathBuf>,
        /// With --path: write the simulated trajectory (CSV).
        #[arg(long, requires = "path")]
        out: Option<PathBuf>,
        /// With --path: plot the simulated trajectory (.svg or .png).
        #[arg(long, requires = "path")]
        plot: Option<PathBuf>,
        /// Model: rft or bem.
        #[arg(long, default_value_t = app::steer::SteerRequest::default().model)]
        model: String,
        /// Relative velocity error at which the iteration stops.
        #[arg(long, default_value_t = app::steer::SteerRequest::default().tol, allow_negative_numbers = true)]
        tol: f64,
        /// Field periods averaged over after the swimmer settles.
        #[arg(long, default_value_t = app::steer::SteerRequest::default().periods)]
        periods: usize,
        /// Print JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// A magnetotactic swimmer's U-turn when its static [field] reverses: time and diameter against the alignment law tan(θ/2) = tan(θ₀/2) e^(−mBt/ζ_r) and π v ζ_r/(m B).
    UTurn {
        #[command(flatten)]
        input: Input,
        /// Model: rft or bem.
        #[arg(long, default_value_t = app::u_turn::UTurnRequest::default().model)]
        model: String,
        /// Initial tilt of the moment from the field before it reverses (degrees): the turn's seed, and where it counts as done.
        #[arg(long, default_value_t = app::u_turn::UTurnRequest::default().initial_angle, allow_negative_numbers = true)]
        initial_angle: f64,
        /// Output intervals over three predicted U-turn times.
        #[arg(long, default_value_t = app::u_turn::UTurnRequest::default().samples)]
        samples: usize,
        /// Plot the path (.svg or .png).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// List or show the presets (every case of the paper).
    Presets {
        #[command(subcommand)]
        action: PresetAction,
    },
    /// Print the config's JSON Schema: every table and key with its type,
    /// unit (`x-unit`), default and doc (editors such as taplo validate and
    /// complete TOML with it); with --cli, every command and flag as JSON.
    Schema {
        /// Describe the command-line interface instead of the config.
        #[arg(long)]
        cli: bool,
    },
}

#[derive(Subcommand)]
pub(crate) enum PresetAction {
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

#[derive(Subcommand)]
pub(crate) enum WallTableAction {
    /// Solve the table's grid (resumable from OUT.journal) and write OUT (.npz; with --shard a part file for `merge`).
    Build {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// Heights, uniform in ln(h − h_ref) from the closest admissible one to --top.
        #[arg(long, default_value_t = heliswim::analysis::wall_table::TableSettings::default().heights)]
        heights: usize,
        /// Top height of the body centre (length; default h_ref plus twice the swimmer's length).
        #[arg(long, allow_negative_numbers = true)]
        top: Option<f64>,
        /// Largest pitch |θ| of the table (rad).
        #[arg(long, default_value_t = heliswim::analysis::wall_table::TableSettings::default().pitch_max, allow_negative_numbers = true)]
        pitch_max: f64,
        /// Pitches over [−pitch-max, pitch-max].
        #[arg(long, default_value_t = heliswim::analysis::wall_table::TableSettings::default().pitches)]
        pitches: usize,
        /// Tail rolls over one turn (Fourier interpolation).
        #[arg(long, default_value_t = heliswim::analysis::wall_table::TableSettings::default().rolls)]
        rolls: usize,
        /// Held-out points solved for the error estimate.
        #[arg(long, default_value_t = heliswim::analysis::wall_table::TableSettings::default().held_out)]
        held_out: usize,
        /// Seed of the held-out points.
        #[arg(long, default_value_t = heliswim::analysis::wall_table::TableSettings::default().seed)]
        seed: u64,
        /// The table (.npz), or with --shard the part file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Solve only the K-th of N disjoint parts of the tasks (0 ≤ K < N).
        #[arg(long)]
        shard: Option<String>,
        /// Print JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// The table model against direct boundary-integral time stepping from several starts (heights between nodes, pitched toward and away from the wall), and its free-space limit at the top height.
    Validate {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        bem: BemArgs,
        /// The table (.npz) built for this config's swimmer and mesh.
        #[arg(long)]
        table: PathBuf,
        /// Periods per comparison.
        #[arg(long, default_value_t = app::wall_table::ValidateRequest::default().periods)]
        periods: usize,
        /// Relative tolerance of both integrations.
        #[arg(long, default_value_t = app::wall_table::ValidateRequest::default().rtol, allow_negative_numbers = true)]
        rtol: f64,
        /// Print JSON instead of the Markdown table.
        #[arg(long)]
        json: bool,
    },
    /// Join the parts of a sharded build into the table one machine would write (byte-identical); refuses foreign, repeated or missing parts.
    Merge {
        /// The part files.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// The table (.npz).
        #[arg(long)]
        out: PathBuf,
        /// Print JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
pub(crate) enum SweepAction {
    /// Merge shard tables (`sweep --shard K/N --out part-K.csv`) into the
    /// table one machine would write; refuses foreign, duplicated or missing parts.
    Merge {
        /// The part tables.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// The merged table.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Args)]
pub(crate) struct BemArgs {
    /// Mesh refinement factor (overrides mesh.refine; 2 = panels half as large).
    #[arg(long, allow_negative_numbers = true)]
    mesh: Option<f64>,
    /// Linear solver (overrides mesh.solver): auto (mixed-precision dense solve up to 6,000 unknowns, H-matrix + GMRES above), dense (double-precision LU, the reference), mixed, hmatrix.
    #[arg(long, value_enum)]
    solver: Option<Solver>,
    /// Put the swimmer in a coaxial channel of this diameter (overrides [channel]).
    #[arg(long, allow_negative_numbers = true)]
    channel_diameter: Option<f64>,
    /// Channel length (default: the config's, or 10 × the diameter).
    #[arg(long, allow_negative_numbers = true)]
    channel_length: Option<f64>,
    /// Ignore any [channel]: unbounded fluid.
    #[arg(long, conflicts_with_all = ["channel_diameter", "channel_length"])]
    free_space: bool,
    /// Print the resource plan (panels, unknowns, memory) and stop.
    #[arg(long)]
    pub(crate) dry_run: bool,
    /// Memory limit of a solve, e.g. 8G, 500M, 2GiB (default: 80 % of the available memory).
    #[arg(long)]
    pub(crate) max_memory: Option<String>,
    /// Refine the mesh (×1.25 a step, from --mesh) until every reported quantity's estimated relative error is at most TOL; reports the finest answer with its error bars (bem, hi, resistance --model bem).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) tol: Option<f64>,
    /// Report every quantity's error estimate at the requested mesh, from two coarser solves (mesh/1.25², mesh/1.25; together ~1/3 of the requested solve's cost).
    #[arg(long)]
    pub(crate) estimate_error: bool,
}

impl BemArgs {
    pub(crate) fn overrides(&self) -> BemOverrides {
        BemOverrides {
            mesh: self.mesh,
            channel_diameter: self.channel_diameter,
            channel_length: self.channel_length,
            free_space: self.free_space,
            solver: self.solver,
        }
    }

    pub(crate) fn error_control(&self) -> app::error_bars::ErrorControl {
        app::error_bars::ErrorControl {
            tol: self.tol,
            estimate_error: self.estimate_error,
        }
    }
}

#[derive(Args)]
pub(crate) struct Input {
    /// Use a built-in preset (see `heliswim presets list`).
    #[arg(long, conflicts_with = "config")]
    preset: Option<String>,
    /// Read a TOML config file.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Override actuation.frame.
    #[arg(long, value_enum)]
    frame: Option<ActuationFrame>,
    /// Override model.dofs ("6", "4", or e.g. "tx,ty,tz,rx").
    #[arg(long)]
    dofs: Option<String>,
    /// Override model.coefficients.
    #[arg(long, value_enum)]
    coefficients: Option<CoefficientSet>,
}

impl Input {
    /// Refuse `--coefficients` where the boundary-integral model runs: it
    /// has no local drag coefficients (RFT's eq. 3 only), and an option
    /// accepted and ignored would mislead.
    pub(crate) fn refuse_coefficients(&self, why: &str) -> Result<()> {
        match self.coefficients {
            Some(_) => Err(Error::input(
                "--coefficients",
                format!(
                    "the boundary-integral model has no RFT drag coefficients ({why}); leave it out"
                ),
            )),
            None => Ok(()),
        }
    }

    pub(crate) fn load(&self) -> Result<Loaded> {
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
            frame: self.frame,
            dofs: self.dofs.clone(),
            coefficients: self.coefficients,
        };
        let l = app::load(&source, &overrides)?;
        if let Some(w) = l.config.unit_slip() {
            eprintln!("warning: {w}");
        }
        Ok(l)
    }
}

impl Command {
    /// The request of a `flow` command (its points file read), `None` for
    /// the other commands.
    pub(crate) fn flow_request(&self) -> Option<Result<app::flow::FlowRequest>> {
        let Command::Flow {
            bem,
            points,
            plane,
            extent,
            resolution,
            offset,
            plot,
            vtk,
            tail_rotating,
            phase,
            flow_frame,
            ..
        } = self
        else {
            return None;
        };
        if let Some(e) = extent.as_ref().filter(|e| e.len() != 4) {
            return Some(Err(Error::input(
                "--extent",
                format!("expected a0,a1,b0,b1 (4 numbers), got {}", e.len()),
            )));
        }
        let points = match points {
            Some(p) => match app::flow::read_points(p) {
                Ok(v) => v,
                Err(e) => return Some(Err(e)),
            },
            None => Vec::new(),
        };
        Some(Ok(app::flow::FlowRequest {
            points,
            plane: *plane,
            extent: extent.as_ref().map(|e| [e[0], e[1], e[2], e[3]]),
            resolution: *resolution,
            offset: *offset,
            plot: plot.clone(),
            vtk: vtk.clone(),
            tail_rotating: *tail_rotating,
            phase: *phase,
            flow_frame: *flow_frame,
            overrides: bem.overrides(),
        }))
    }

    /// The boundary-integral options of the commands that have them.
    pub(crate) fn bem_args(&self) -> Option<&BemArgs> {
        match self {
            Command::Bem { bem, .. }
            | Command::Resistance { bem, .. }
            | Command::Flow { bem, .. }
            | Command::Hi { bem, .. }
            | Command::HiStudy { bem, .. } => Some(bem),
            _ => None,
        }
    }

    /// The input of the commands that take one.
    pub(crate) fn input(&self) -> Option<&Input> {
        match self {
            Command::Rft { input, .. }
            | Command::Trajectory { input, .. }
            | Command::Calibrate { input, .. }
            | Command::Bem { input, .. }
            | Command::Resistance { input, .. }
            | Command::Brownian { input, .. }
            | Command::Flow { input, .. }
            | Command::Hi { input, .. }
            | Command::HiStudy { input, .. }
            | Command::Sweep { input, .. }
            | Command::Compare { input, .. }
            | Command::StepOut { input, .. }
            | Command::Steer { input, .. }
            | Command::UTurn { input, .. } => Some(input),
            _ => None,
        }
    }

    /// Whether `--json` was given.
    pub(crate) fn json(&self) -> bool {
        match self {
            Command::Rft { json, .. }
            | Command::Trajectory { json, .. }
            | Command::Calibrate { json, .. }
            | Command::Bem { json, .. }
            | Command::Resistance { json, .. }
            | Command::Brownian { json, .. }
            | Command::Flow { json, .. }
            | Command::Hi { json, .. }
            | Command::HiStudy { json, .. }
            | Command::Compare { json, .. }
            | Command::Validate { json, .. }
            | Command::OptimizeBody { json, .. }
            | Command::Report { json, .. }
            | Command::Table3 { json, .. } => *json,
            _ => false,
        }
    }
}
