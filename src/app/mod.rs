//! The application layer: one library function per command, each returning a
//! typed, serialisable report. The CLI (`src/main.rs`) and the Python package
//! (`python/`) are thin fronts over these functions: they parse their inputs,
//! call one function here, and print or convert the report.
//!
//! | command | function | report |
//! |---|---|---|
//! | `rft` | [`rft::rft`] | [`AverageReport`] |
//! | `trajectory` | [`rft::trajectory`] | [`TrajectoryReport`] |
//! | `calibrate` | [`rft::calibrate`] | [`CalibrationReport`] |
//! | `bem` | [`bem::bem`], [`bem::bem_time_stepping`] | [`AverageReport`], [`TrajectoryReport`] |
//! | `brownian` | [`brownian::brownian`] | [`brownian::BrownianReport`] |
//! | `resistance` | [`bem::resistance`] | [`bem::ResistanceReport`] |
//! | `bem`, `resistance`, `hi` with `--tol`/`--estimate-error` | [`error_bars::bem`], [`error_bars::resistance`], [`error_bars::hi`] | [`crate::analysis::refinement::Refined`] |
//! | `hi` | [`hi::hi`] | [`hi::HiReport`] |
//! | `hi-study` | [`hi::hi_study`] | [`hi::HiStudyReport`] |
//! | `sweep` | [`sweep::sweep`] | [`sweep::SweepReport`] |
//! | `compare` | [`compare::compare`] | [`compare::CompareReport`] |
//! | `validate` | [`validate::validate`] | [`validate::ValidationReport`] |
//! | `validate --error-bars` | [`error_zoo::error_zoo`] | [`error_zoo::ZooReport`] |
//! | `table3` | [`table3::table3`] | [`table3::Table3Report`] |
//! | `presets` | [`presets::list`], [`presets::show`] | [`presets::PresetInfo`] |
//!
//! Long work reports to a [`Progress`] observer, which may also cancel it
//! between solves (the Python front uses this for Ctrl-C).

pub mod bem;
pub mod brownian;
pub mod cli_values;
pub mod close_approach;
pub mod compare;
pub mod control;
pub mod conventions;
pub mod error_bars;
pub mod error_zoo;
pub mod flow;
pub mod hi;
pub mod model;
pub mod optimize;
pub mod optimize_tail;
pub mod paper;
pub mod presets;
pub mod report;
pub mod rft;
pub mod robots;
pub mod steer;
pub mod step_out;
pub mod sweep;
pub mod table3;
pub mod u_turn;
pub mod validate;
pub mod wall_orbit;
pub mod wall_table;

pub use report::{AverageReport, CalibrationReport, Conventions, TrajectoryReport};

use crate::analysis::surrogate::HiTable;
use crate::config::Config;
use crate::config::presets::{self as preset_table, Preset};
use crate::error::{Error, Result};
use crate::hydro::bem::swimmer::ChannelSpec;
use crate::hydro::rft::CoefficientSet;
use crate::problem::Problem;
use crate::swim::ActuationFrame;
use std::path::PathBuf;

/// Observer of long work (argmin-style): told how much there is and how far
/// it got; asked between units of work whether to stop.
pub trait Progress: Sync {
    /// A new stage of `total` units named `what` begins.
    fn begin(&self, _total: u64, _what: &str) {}
    /// `done` units of the current stage are finished.
    fn set(&self, _done: u64) {}
    /// One more unit is finished.
    fn inc(&self) {}
    /// The stage is over.
    fn finish(&self) {}
    /// `true` asks the work to stop at the next check (e.g. Ctrl-C).
    fn cancelled(&self) -> bool {
        false
    }
}

/// A [`Progress`] that shows nothing and never cancels.
pub struct Silent;
impl Progress for Silent {}

/// Error if the observer asks to stop.
pub fn check_cancel(progress: &dyn Progress) -> Result<()> {
    if progress.cancelled() {
        Err(Error::Cancelled)
    } else {
        Ok(())
    }
}

/// Where a configuration comes from.
#[derive(Debug, Clone)]
pub enum Source {
    /// A built-in preset by name.
    Preset(String),
    /// A TOML file.
    File(PathBuf),
    /// A configuration already in memory (e.g. a Python dict), with a label.
    Config(Box<Config>, String),
}

/// Command-line style overrides of a configuration.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// `actuation.frame`.
    pub frame: Option<ActuationFrame>,
    /// `model.dofs`.
    pub dofs: Option<String>,
    /// `model.coefficients`.
    pub coefficients: Option<CoefficientSet>,
}

/// A loaded configuration with what is known about its origin.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The configuration (overrides applied).
    pub config: Config,
    /// The preset it came from, if any (reference values of the paper).
    pub preset: Option<Preset>,
    /// Origin in words (`preset base-case`, `config f.toml`).
    pub source: String,
    /// Unit system in words.
    pub units: String,
}

/// Load a configuration and apply overrides (no validation yet).
pub fn load(source: &Source, overrides: &Overrides) -> Result<Loaded> {
    let mut l = match source {
        Source::Preset(name) => {
            let p = preset_table::get(name)?;
            Loaded {
                config: p.config.clone(),
                source: format!("preset {name}"),
                units: String::new(),
                preset: Some(p),
            }
        }
        Source::File(path) => Loaded {
            config: Config::from_file(path)?,
            preset: None,
            source: format!("config {}", path.display()),
            units: String::new(),
        },
        Source::Config(c, label) => Loaded {
            config: (**c).clone(),
            preset: None,
            source: label.clone(),
            units: String::new(),
        },
    };
    // The unit system is the config's own `units` key (presets state theirs).
    l.units = l.config.units_label().to_string();
    if let Some(f) = overrides.frame {
        let a = l.config.actuation.as_mut().ok_or_else(|| {
            Error::input(
                "--frame",
                "the config has no [actuation] (a passive body) to set the frame of",
            )
        })?;
        a.frame = f;
    }
    if let Some(d) = &overrides.dofs {
        l.config.model.dofs = d.clone();
    }
    if let Some(c) = overrides.coefficients {
        l.config.model.coefficients = c;
    }
    Ok(l)
}

/// Validate a configuration into a [`Problem`], loading its HI surrogate
/// table (`model.hi_table`) first if it names one: the one place where that
/// file is read.
pub fn problem(config: &Config) -> Result<Problem> {
    let p = problem_with_loads(config)?;
    for (key, given) in [
        ("magnet", config.magnet.is_some()),
        ("field", config.field.is_some()),
        ("gravity", config.gravity.is_some()),
    ] {
        if given {
            return Err(Error::input(
                key,
                "this command computes force- and torque-free swimming; external loads ([magnet] with [field], [gravity]) are handled by `heliswim trajectory`, `resistance`, `step-out`, `steer` and `u-turn`: remove the table or use one of those",
            ));
        }
    }
    Ok(p)
}

/// [`problem`] keeping the config's external loads (`[magnet]`,
/// `[field]`, `[gravity]`), for the commands that balance them; a
/// `"table"` field's CSV is read here.
pub fn problem_with_loads(config: &Config) -> Result<Problem> {
    problem_with_loads_for(config, crate::problem::Attachment::Motor)
}

/// [`problem_with_loads`] for a use with the given [`crate::problem::Attachment`]
/// (a part alone in the fluid needs no tail on the motor's axis).
pub fn problem_with_loads_for(
    config: &Config,
    attachment: crate::problem::Attachment,
) -> Result<Problem> {
    let mut p = match &config.model.hi_table {
        Some(path) => {
            let table = HiTable::read(path)?;
            let h = table.interpolate(&table.point_of(config)?)?;
            Problem::from_config_with(config, Some(&h), attachment)
        }
        None => Problem::from_config_with(config, None, attachment),
    }?;
    if let (crate::config::ModelKind::WallTable, Some(path)) = (p.kind, &config.model.table) {
        p.wall_table = Some(std::sync::Arc::new(wall_table::read_for(path, config)?));
    }
    if let Some(path) = p.field_table.clone() {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| Error::input("field.table", format!("cannot read {path}: {e}")))?;
        let table = crate::external::FieldTable::parse(&text, &path)?;
        p.set_field(crate::external::Field::Table(std::sync::Arc::new(table)))?;
    }
    Ok(p)
}

/// A thread pool for cases run in parallel whose boundary-integral solves
/// each need up to `per_case` bytes: as many threads as the machine has, but
/// no more than fit under the memory limit together; a case that alone is
/// above the limit is refused.
pub fn pool_for(per_case: u64) -> Result<rayon::ThreadPool> {
    let (limit, how) = crate::hydro::bem::plan::limit();
    let fit = limit / per_case.max(1);
    if fit == 0 {
        return Err(Error::TooLarge(format!(
            "one case needs about {}, above the limit of {} ({how}); coarsen the mesh or raise --max-memory",
            crate::hydro::bem::plan::human_bytes(per_case),
            crate::hydro::bem::plan::human_bytes(limit)
        )));
    }
    let threads = rayon::current_num_threads().min(fit.min(usize::MAX as u64) as usize);
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| Error::Output(format!("thread pool: {e}")))
}

/// The largest resource plan over `configs` (boundary-integral cases); a
/// case that is not a valid problem is skipped (it fails on its own).
pub fn largest_plan(configs: &[Config]) -> Result<u64> {
    let mut most = 0u64;
    for c in configs {
        let Ok(p) = problem(c) else { continue };
        let plan = crate::hydro::bem::swimmer::plan(&p.swimmer, &p.mesh, p.channel.as_ref())?;
        most = most.max(plan.memory_bytes);
    }
    Ok(most)
}

/// Boundary-integral overrides of a configuration (`--mesh`,
/// `--channel-diameter`, `--channel-length`, `--free-space`, `--solver`).
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct BemOverrides {
    /// `mesh.refine`.
    pub mesh: Option<f64>,
    /// Channel diameter (adds a channel if the config has none).
    pub channel_diameter: Option<f64>,
    /// Channel length (default: the config's, or 10 × the diameter).
    pub channel_length: Option<f64>,
    /// Drop any channel: unbounded fluid.
    pub free_space: bool,
    /// `mesh.solver`.
    pub solver: Option<crate::hydro::bem::fast::Solver>,
}

impl BemOverrides {
    /// Apply to a configuration.
    pub fn apply(&self, config: &mut Config) -> Result<()> {
        if self.free_space && (self.channel_diameter.is_some() || self.channel_length.is_some()) {
            return Err(Error::input(
                "--free-space",
                "cannot be combined with --channel-diameter/--channel-length",
            ));
        }
        if let Some(r) = self.mesh {
            let mut m = config.mesh.unwrap_or_default();
            m.refine = r;
            config.mesh = Some(m);
        }
        if let Some(s) = self.solver {
            let mut m = config.mesh.unwrap_or_default();
            m.solver = s;
            config.mesh = Some(m);
        }
        if self.free_space {
            config.channel = None;
        }
        if self.channel_diameter.is_some() || self.channel_length.is_some() {
            let diameter = self
                .channel_diameter
                .or(config.channel.map(|c| c.diameter))
                .ok_or_else(|| {
                    Error::input(
                        "--channel-diameter",
                        "required with --channel-length when the config has no [channel]",
                    )
                })?;
            let base = config.channel.unwrap_or(ChannelSpec {
                diameter,
                length: 10.0 * diameter,
                center: None,
                offset: [0.0, 0.0],
                capped: false,
            });
            config.channel = Some(ChannelSpec {
                diameter,
                length: self.channel_length.unwrap_or(base.length),
                ..base
            });
        }
        Ok(())
    }
}

/// Check that a count is at least `min` and at most `max` (why is said in `why`).
pub fn count(field: &str, value: usize, min: usize, max: usize, why: &str) -> Result<usize> {
    if value < min {
        return Err(Error::input(
            field,
            format!("must be at least {min} (got {value})"),
        ));
    }
    if value > max {
        return Err(Error::input(
            field,
            format!("must be at most {max} (got {value}): {why}"),
        ));
    }
    Ok(value)
}

/// Every command's option defaults, as `{command: {option: value}}`, read
/// from the request structs' `Default`s: the one place a default lives. The
/// CLI's flags (`default_value_t = …::default().field`) and the Python
/// keyword arguments take theirs from the same structs; the names are the
/// CLI flags with `_` for `-` and the Python keywords (`heliswim.defaults()`
/// returns this; a test compares it with `heliswim CMD --help`).
pub fn defaults() -> serde_json::Value {
    fn of<T: serde::Serialize>(v: T) -> serde_json::Value {
        serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
    }
    serde_json::json!({
        "rft": of(rft::RftRequest::default()),
        "trajectory": of(rft::TrajectoryRequest::default()),
        "calibrate": of(rft::CalibrateRequest::default()),
        "bem": of(bem::BemRequest::default()),
        "brownian": of(brownian::BrownianRequest::default()),
        "resistance": of(model::ResistanceRequest::default()),
        "flow": of(flow::FlowRequest::default()),
        "optimize_body": of(optimize::OptimizeRequest::default()),
        "optimize_tail": of(optimize_tail::OptimizeTailRequest::default()),
        "report": of(paper::PaperRequest::default()),
        "hi": of(hi::HiRequest::default()),
        "hi_study": of(hi::HiStudyRequest::default()),
        "sweep": of(sweep::SweepRequest::default()),
        "compare": of(compare::CompareRequest::default()),
        "validate": of(validate::ValidateRequest::default()),
        "table3": of(table3::Table3Request::default()),
        "wall_table": of(wall_table::BuildRequest::default()),
        "wall_table_validate": of(wall_table::ValidateRequest::default()),
        "wall_orbit": of(wall_orbit::OrbitRequest::default()),
        "step_out": of(step_out::StepOutRequest::default()),
        "steer": of(steer::SteerRequest::default()),
        "u_turn": of(u_turn::UTurnRequest::default()),
    })
}
