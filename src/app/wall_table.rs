//! `heliswim wall-table build | merge`: the wall table of a swimmer
//! ([`crate::hydro::wall_table`]), solved as a resumable, shardable sweep
//! ([`crate::analysis::wall_table`]), and the reading of a table for
//! `model.kind = "wall-table"`.

use super::{Loaded, Progress, check_cancel};
use crate::analysis::sweep::{CaseResult, Shard, write_atomic};
use crate::analysis::wall_table::{
    TablePlan, TableSettings, assemble, difference, plan, run, solve_task, swimmer_signature,
};
use crate::config::{Config, ModelKind};
use crate::error::{Error, Result};
use crate::hydro::wall_table::{WallTable, file};
use crate::problem::Problem;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest table file read (bytes): 2 GB, beyond any grid the settings allow
/// at a useful size (the default grid is 2 MB).
pub const MAX_TABLE_BYTES: u64 = 2_000_000_000;

/// Read a wall table for `config` (`model.table`), refusing one built for
/// another swimmer or mesh (naming the first key that differs).
pub fn read_for(path: &str, config: &Config) -> Result<WallTable> {
    let (table, _) = read(Path::new(path))?;
    let (mine, fp) = swimmer_signature(config);
    if table.fingerprint != fp {
        return Err(Error::input(
            "model.table",
            format!(
                "{path} was built for another swimmer or mesh ({}); build one for this config with `heliswim wall-table build`",
                difference(&table.metadata["swimmer"], &mine)
            ),
        ));
    }
    Ok(table)
}

/// Read a table file (size-checked before it is read).
pub fn read(path: &Path) -> Result<(WallTable, file::HeldOut)> {
    let name = path.display().to_string();
    let len = std::fs::metadata(path)
        .map_err(|e| Error::input("model.table", format!("{name}: {e}")))?
        .len();
    if len > MAX_TABLE_BYTES {
        return Err(Error::input(
            "model.table",
            format!("{name}: {len} bytes, more than a wall table holds ({MAX_TABLE_BYTES})"),
        ));
    }
    let bytes =
        std::fs::read(path).map_err(|e| Error::input("model.table", format!("{name}: {e}")))?;
    file::from_bytes(&bytes, &name)
}

/// Options of `wall-table build`.
#[derive(Debug, Clone, Serialize, Default)]
pub struct BuildRequest {
    /// Grid and error-estimate settings.
    #[serde(flatten)]
    pub settings: TableSettings,
    /// The table (`.npz`), or with `shard` the part file (JSON) for `merge`.
    #[serde(skip)]
    pub out: PathBuf,
    /// Solve only this part of the tasks (`K/N`: tasks `i` with `i mod N = K`).
    #[serde(skip)]
    pub shard: Option<Shard>,
    /// Print the plan (solves, memory, a time estimate from one timed solve) and stop.
    pub dry_run: bool,
}

/// What a build (or its dry run) did.
#[derive(Debug, Clone, Serialize)]
pub struct BuildReport {
    /// Config source.
    pub source: String,
    /// Written file (table or part), if any.
    pub out: Option<PathBuf>,
    /// `"table"`, `"part K/N"` or `"plan"`.
    pub kind: String,
    /// Grid: heights, pitches, rolls, reference height, admissible pairs.
    pub grid: GridSummary,
    /// Boundary-integral solves in the whole build (nodes + held-out).
    pub solves: usize,
    /// Of which grid nodes.
    pub node_solves: usize,
    /// Solves this run did (not counting those found in the journal).
    pub solved_now: usize,
    /// Unknowns per solve.
    pub unknowns: usize,
    /// Memory of one solve (bytes); as many run at once as there are
    /// threads, and no more than fit under the memory limit together.
    pub memory_bytes: u64,
    /// Threads solving at once.
    pub threads: usize,
    /// Seconds per solve (one thread): measured by the dry run's one
    /// solve, or the run's wall time × threads / solves.
    pub seconds_per_solve: Option<f64>,
    /// Wall-clock seconds: the estimate (dry run) or the run.
    pub seconds: f64,
    /// The table's error estimate: the largest relative error of the
    /// interpolated force-free `U` and `Ω` at the held-out points (of the
    /// mobility for a rigid swimmer: its `basis` says which;
    /// [`crate::analysis::wall_table::velocity_errors`]).
    pub error_estimate: Option<serde_json::Value>,
    /// The swimmer fingerprint.
    pub fingerprint: String,
    /// Config sections the build does not use, stated rather than silently
    /// ignored: the loads (`[magnet]`, `[field]`, `[gravity]`), which enter
    /// the force balance where the table is used, not the table.
    pub unused: Vec<String>,
}

/// [`BuildReport::unused`] of a config: its load sections, which enter the
/// force balance where the table is used, not the table.
fn unused_loads(c: &Config) -> Vec<String> {
    [
        ("[magnet]", c.magnet.is_some()),
        ("[field]", c.field.is_some()),
        ("[gravity]", c.gravity.is_some()),
    ]
    .into_iter()
    .filter(|(_, given)| *given)
    .map(|(k, _)| k.to_string())
    .collect()
}

/// The grid of a plan.
#[derive(Debug, Clone, Serialize)]
pub struct GridSummary {
    /// Heights of the body centre (length).
    pub heights: Vec<f64>,
    /// Pitches (rad).
    pub pitches: Vec<f64>,
    /// Rolls per turn.
    pub rolls: usize,
    /// `h_ref`: heights are uniform in `ln(h − h_ref)`.
    pub height_reference: f64,
    /// Admissible (height, pitch) pairs of `n_h n_θ`.
    pub admissible: usize,
}

impl BuildReport {
    /// The report of a plan before anything ran (nothing written, no timings).
    fn of_plan(source: String, kind: &str, pl: &TablePlan, threads: usize) -> Self {
        BuildReport {
            source,
            out: None,
            kind: kind.into(),
            grid: summary(pl),
            solves: pl.tasks.len(),
            node_solves: pl.node_tasks,
            solved_now: 0,
            unknowns: pl.unknowns,
            memory_bytes: pl.memory_bytes,
            threads,
            seconds_per_solve: None,
            seconds: 0.0,
            error_estimate: None,
            fingerprint: pl.fingerprint.clone(),
            unused: Vec::new(),
        }
    }

    /// Human-readable summary.
    pub fn human(&self) -> String {
        let g = &self.grid;
        let mut s = format!(
            "heliswim wall-table {} — {}\n  grid: {} heights {:.4e}…{:.4e} (uniform in ln(h − {:.4e})) × {} pitches {:+.3}…{:+.3} rad × {} rolls; {} of {} (height, pitch) pairs clear the wall\n  solves: {} ({} nodes + {} held out), {} unknowns each, {} per solve × {}\n",
            self.kind,
            self.source,
            g.heights.len(),
            g.heights[0],
            g.heights[g.heights.len() - 1],
            g.height_reference,
            g.pitches.len(),
            g.pitches[0],
            g.pitches[g.pitches.len() - 1],
            g.rolls,
            g.admissible,
            g.heights.len() * g.pitches.len(),
            self.solves,
            self.node_solves,
            self.solves - self.node_solves,
            self.unknowns,
            crate::hydro::bem::plan::human_bytes(self.memory_bytes),
            crate::output::units::count(self.threads, "thread", "threads"),
        );
        match (self.kind.as_str(), self.seconds_per_solve) {
            ("plan", Some(t)) => s.push_str(&format!(
                "  time: {t:.2} s per solve (one timed now) → about {:.1} min on {}\n",
                self.seconds / 60.0,
                crate::output::units::count(self.threads, "thread", "threads")
            )),
            (_, t) => s.push_str(&format!(
                "  ran {} solves in {:.1} s{}\n",
                self.solved_now,
                self.seconds,
                t.map(|t| format!(" ({t:.2} s per solve per thread)"))
                    .unwrap_or_default()
            )),
        }
        if let Some(e) = &self.error_estimate {
            s.push_str(&format!(
                "  error estimate ({} held-out points): U {:.2e}, Ω {:.2e} (largest relative error of the interpolated {})\n",
                e["points"], e["velocity"].as_f64().unwrap_or(f64::NAN), e["angular_velocity"].as_f64().unwrap_or(f64::NAN),
                e["basis"].as_str().unwrap_or("force-free velocities")
            ));
        }
        if !self.unused.is_empty() {
            s.push_str(&format!(
                "  not used by this build: {} (loads: they act where the table is used — trajectory, the simulator — not in its solves)\n",
                self.unused.join(", ")
            ));
        }
        if let Some(o) = &self.out {
            s.push_str(&format!("  wrote {}\n", o.display()));
        }
        s
    }
}

/// The build's config: the model kind set to RFT and `model.table`
/// dropped (a config that *uses* a table can build it), so that the
/// problem is valid without the table.
fn build_config(config: &Config) -> Config {
    let mut c = config.clone();
    c.model.kind = ModelKind::Rft;
    c.model.table = None;
    c.model.phase_angle_pi = None;
    c.model.hi_table = None;
    c
}

fn problem_and_plan(config: &Config, s: &TableSettings) -> Result<(Config, Problem, TablePlan)> {
    let c = build_config(config);
    // The swimmer with its loads' sections: a magnetically turned swimmer
    // (`[magnet]`, `[field]`, `[gravity]`) is a rigid one whose table is the
    // same geometry's; the loads enter where the table is used (the force
    // balance of `trajectory`, the simulator), not the table itself.
    let p = super::problem_with_loads(&c)?;
    let pl = plan(&c, &p, s)?;
    Ok((c, p, pl))
}

fn summary(pl: &TablePlan) -> GridSummary {
    GridSummary {
        heights: pl.heights.clone(),
        pitches: pl.pitches.clone(),
        rolls: pl.rolls,
        height_reference: pl.height_reference,
        admissible: pl.admissible.iter().filter(|a| **a).count(),
    }
}

const PART_FORMAT: &str = "heliswim-wall-table-part";

fn journal_of(out: &Path) -> PathBuf {
    let mut j = out.as_os_str().to_owned();
    j.push(".journal");
    PathBuf::from(j)
}

/// `heliswim wall-table build`: plan, solve (resuming from `OUT.journal`),
/// and write the table — or, with a shard, the part file.
pub fn build(input: &Loaded, req: &BuildRequest, progress: &dyn Progress) -> Result<BuildReport> {
    let t = std::time::Instant::now();
    if input.config.channel.is_some() {
        return Err(Error::input(
            "channel",
            "a wall table is built above a plane wall; remove [channel] (or --channel-diameter)",
        ));
    }
    progress.begin(1, "planning the grid");
    let planned = problem_and_plan(&input.config, &req.settings);
    progress.finish();
    let (config, p, pl) = planned?;
    // As many solves at once as fit under the memory limit together.
    let pool = super::pool_for(pl.memory_bytes)?;
    let threads = pool.current_num_threads().max(1);
    let mut report = BuildReport::of_plan(input.source.clone(), "plan", &pl, threads);
    report.unused = unused_loads(&config);
    if req.dry_run {
        // One solve timed on one thread, as the build runs them.
        progress.begin(1, "timing one solve");
        let t1 = std::time::Instant::now();
        let st = crate::parallel::sequential(|| {
            crate::hydro::bem::stepping::Stepper::with(
                &p.swimmer,
                p.viscosity,
                &p.mesh,
                None,
                Some(&crate::hydro::bem::swimmer::WallSpec {
                    normal: [0.0, 0.0, 1.0],
                    distance: *pl.heights.last().unwrap_or(&1.0),
                }),
            )
            .and_then(|st| solve_task(&p, &pl, &st, 0))
        });
        progress.finish();
        st?;
        let one = t1.elapsed().as_secs_f64();
        report.seconds_per_solve = Some(one);
        report.seconds = one * pl.tasks.len() as f64 / threads as f64;
        return Ok(report);
    }
    if req.out.as_os_str().is_empty() {
        return Err(Error::input(
            "--out",
            "give the table file to write (e.g. --out T.npz)",
        ));
    }
    let journal = journal_of(&req.out);
    let before = crate::analysis::sweep::read_journal(&journal, &pl.signature)?.len();
    progress.begin(pl.tasks.len() as u64, "boundary-integral solves");
    progress.set(before as u64);
    let results = pool.install(|| {
        run(&p, &pl, Some(&journal), req.shard, &|| {
            progress.inc();
            check_cancel(progress)
        })
    });
    progress.finish();
    let results = results?;
    report.solved_now = results.len().saturating_sub(before);
    report.seconds = t.elapsed().as_secs_f64();
    if report.solved_now > 0 {
        report.seconds_per_solve = Some(report.seconds * threads as f64 / report.solved_now as f64);
    }
    match req.shard {
        Some(sh) => {
            let part = serde_json::json!({
                "format": PART_FORMAT,
                "signature": pl.signature,
                "shard": [sh.index(), sh.count()],
                "tasks": pl.tasks.len(),
                "settings": req.settings,
                "config": config,
                "results": results.iter().map(|(i, r)| serde_json::json!([i, outcome_json(r)])).collect::<Vec<_>>(),
            });
            write_atomic(&req.out, part.to_string())?;
            report.kind = format!("part {}/{}", sh.index(), sh.count());
        }
        None => {
            let (table, held) = assemble(&p, &pl, &results)?;
            write_atomic(&req.out, file::to_bytes(&table, &held)?)?;
            report.error_estimate = Some(table.metadata["error_estimate"].clone());
            report.kind = "table".into();
        }
    }
    let _ = std::fs::remove_file(&journal);
    report.out = Some(req.out.clone());
    Ok(report)
}

fn outcome_json(r: &CaseResult) -> serde_json::Value {
    match r {
        Ok(v) => serde_json::json!({ "result": v }),
        Err(m) => serde_json::json!({ "error": m }),
    }
}

/// `heliswim wall-table merge`: the parts of a sharded build into the table,
/// byte-identical to a one-machine build. Parts of other builds, repeated
/// shards and missing shards are refused by name.
pub fn merge(parts: &[PathBuf], out: &Path, progress: &dyn Progress) -> Result<BuildReport> {
    let t = std::time::Instant::now();
    if parts.is_empty() {
        return Err(Error::input("merge", "give the part files to merge"));
    }
    let mut first: Option<(String, usize, usize, serde_json::Value, serde_json::Value)> = None;
    let mut seen: BTreeMap<usize, PathBuf> = BTreeMap::new();
    let mut results: BTreeMap<usize, CaseResult> = BTreeMap::new();
    for path in parts {
        let bad = |m: String| Error::input("merge", format!("{}: {m}", path.display()));
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|_| {
            bad("not a wall-table part (made with `heliswim wall-table build --shard K/N`)".into())
        })?;
        if v["format"].as_str() != Some(PART_FORMAT) {
            return Err(bad(
                "not a wall-table part (made with `heliswim wall-table build --shard K/N`)".into(),
            ));
        }
        let sig = v["signature"].as_str().unwrap_or("").to_string();
        let (k, n) = (
            v["shard"][0].as_u64().unwrap_or(u64::MAX) as usize,
            v["shard"][1].as_u64().unwrap_or(0) as usize,
        );
        let tasks = v["tasks"].as_u64().unwrap_or(0) as usize;
        if n == 0 || k >= n {
            return Err(bad("damaged part: its shard is not K/N".into()));
        }
        match &first {
            None => first = Some((sig, n, tasks, v["config"].clone(), v["settings"].clone())),
            Some((s0, n0, _, _, _)) => {
                if *s0 != sig || *n0 != n {
                    return Err(bad(format!(
                        "belongs to another build than {} (other swimmer, mesh, grid or shard count)",
                        parts[0].display()
                    )));
                }
            }
        }
        if let Some(p0) = seen.insert(k, path.clone()) {
            return Err(bad(format!(
                "shard {k}/{n} given twice (also {})",
                p0.display()
            )));
        }
        for r in v["results"].as_array().into_iter().flatten() {
            let i = r[0].as_u64().ok_or_else(|| bad("damaged result".into()))? as usize;
            let o = match r[1]["error"].as_str() {
                Some(m) => Err(m.to_string()),
                None => Ok(r[1]["result"].clone()),
            };
            results.insert(i, o);
        }
    }
    let (sig, n, _, config, settings) = first.expect("at least one part");
    let missing: Vec<String> = (0..n)
        .filter(|k| !seen.contains_key(k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(Error::input(
            "merge",
            format!(
                "missing parts: shard {} (run `heliswim wall-table build --shard K/N` for each)",
                missing.join(", ")
            ),
        ));
    }
    let config: Config = serde_json::from_value(config)
        .map_err(|e| Error::input("merge", format!("the parts' config: {e}")))?;
    let settings = settings_of(&settings)?;
    progress.begin(1, "re-planning the grid");
    let planned = problem_and_plan(&config, &settings);
    progress.finish();
    let (_, p, pl) = planned?;
    if pl.signature != sig {
        return Err(Error::input(
            "merge",
            "the parts were built by another heliswim (their grid does not re-plan identically): rebuild them with this one",
        ));
    }
    let (table, held) = assemble(&p, &pl, &results)?;
    write_atomic(out, file::to_bytes(&table, &held)?)?;
    let mut r = BuildReport::of_plan(format!("{} parts", parts.len()), "table (merged)", &pl, 1);
    r.out = Some(out.to_path_buf());
    r.seconds = t.elapsed().as_secs_f64();
    r.error_estimate = Some(table.metadata["error_estimate"].clone());
    r.unused = unused_loads(&config);
    Ok(r)
}

fn settings_of(v: &serde_json::Value) -> Result<TableSettings> {
    let bad = || Error::input("merge", "the parts' settings are damaged");
    let n = |k: &str| v[k].as_u64().map(|x| x as usize).ok_or_else(bad);
    Ok(TableSettings {
        heights: n("heights")?,
        top: v["top"].as_f64(),
        pitch_max: v["pitch_max"].as_f64().ok_or_else(bad)?,
        pitches: n("pitches")?,
        rolls: n("rolls")?,
        held_out: n("held_out")?,
        seed: v["seed"].as_u64().ok_or_else(bad)?,
    })
}

/// Options of `wall-table validate`.
#[derive(Debug, Clone, Serialize)]
pub struct ValidateRequest {
    /// The table to check.
    #[serde(skip)]
    pub table: PathBuf,
    /// Periods of each comparison.
    pub periods: usize,
    /// Starts `(height factor, pitch)`: the body centre at `factor ×` the
    /// config's `wall.distance`, pitched by `pitch` rad (`> 0`: `+x` toward
    /// the wall). Default: the config's placement, 15 % lower pitched toward
    /// the wall, 20 % higher pitched away, 60 % higher slightly toward.
    #[serde(skip)]
    pub starts: Vec<(f64, f64)>,
    /// Relative tolerance of both integrations.
    pub rtol: f64,
}

impl Default for ValidateRequest {
    /// Two periods from each start.
    fn default() -> Self {
        ValidateRequest {
            table: PathBuf::new(),
            periods: 2,
            starts: vec![(1.0, 0.0), (0.85, 0.1), (1.2, -0.1), (1.6, 0.05)],
            rtol: super::bem::BemRequest::default().rtol,
        }
    }
}

/// One start of a validation.
#[derive(Debug, Clone, Serialize)]
pub struct StartComparison {
    /// Initial height of the body centre (length).
    pub height: f64,
    /// Initial pitch (rad).
    pub pitch: f64,
    /// The wall block of the table model's run.
    pub table: crate::analysis::wall::WallMotion,
    /// The wall block of direct time stepping (boundary integral re-solved at every stage).
    pub direct: crate::analysis::wall::WallMotion,
    /// `|Δ turning rate| / |direct|`.
    pub turning_rate_error: Option<f64>,
    /// `|Δ drift| / |direct|`.
    pub drift_error: f64,
    /// `|Δ speed along the wall| / direct`.
    pub speed_error: f64,
    /// Distance between the final positions, in body lengths.
    pub position_error: f64,
    /// Seconds per period: table model, direct stepping (same run).
    pub seconds_per_period: [f64; 2],
}

/// `wall-table validate`: the table model against direct time stepping.
#[derive(Debug, Clone, Serialize)]
pub struct ValidateReport {
    /// Config source.
    pub source: String,
    /// The table file.
    pub table: PathBuf,
    /// Periods per comparison.
    pub periods: usize,
    /// Per start.
    pub starts: Vec<StartComparison>,
    /// At the table's top height (θ = 0), the largest relative difference
    /// over the tabulated rolls between the table's force-free `[U, Ω]`
    /// and the free-space boundary-integral model's: the wall's effect
    /// left where the table ends.
    pub top_height: f64,
    /// `[|ΔU|/|U|, |ΔΩ|/|Ω|]` there.
    pub free_space_difference: [f64; 2],
}

impl ValidateReport {
    /// The comparison as a Markdown table (what the README shows).
    pub fn human(&self) -> String {
        let mut s = format!(
            "heliswim wall-table validate — {} with {} ({} periods each; table model vs direct boundary-integral time stepping, same mesh)\n\n| start h, θ | turning rate: table / direct | drift: table / direct | speed along wall: table / direct | Δ position after {} periods | s per period: table / direct |\n|---|---|---|---|---|---|\n",
            self.source,
            self.table.display(),
            self.periods,
            self.periods
        );
        for c in &self.starts {
            let pct = |x: Option<f64>| {
                x.map(|v| format!("{:.2} %", 100.0 * v))
                    .unwrap_or("—".into())
            };
            s.push_str(&format!(
                "| {:.3}, {:+.2} | {} / {} ({}) | {:.4e} / {:.4e} ({}) | {:.5} / {:.5} ({}) | {:.1e} | {:.4} / {:.2} |\n",
                c.height,
                c.pitch,
                c.table.turning_rate.map(|v| format!("{v:.4e}")).unwrap_or("—".into()),
                c.direct.turning_rate.map(|v| format!("{v:.4e}")).unwrap_or("—".into()),
                pct(c.turning_rate_error),
                c.table.drift_velocity,
                c.direct.drift_velocity,
                pct(Some(c.drift_error)),
                c.table.speed_along_wall,
                c.direct.speed_along_wall,
                pct(Some(c.speed_error)),
                c.position_error,
                c.seconds_per_period[0],
                c.seconds_per_period[1],
            ));
        }
        s.push_str(&format!(
            "\nAt the top height {:.4} (θ = 0): table vs free-space boundary integral, largest over the rolls: |ΔU|/|U| = {:.2e}, |ΔΩ|/|Ω| = {:.2e}\n",
            self.top_height, self.free_space_difference[0], self.free_space_difference[1]
        ));
        s
    }
}

/// `heliswim wall-table validate`: from each start, the table model and
/// direct boundary-integral time stepping over the same duration (periods
/// of the relative rotation at the start) with the same integrator
/// settings and samples; then the free-space limit at the top height.
pub fn validate(
    input: &Loaded,
    req: &ValidateRequest,
    progress: &dyn Progress,
) -> Result<ValidateReport> {
    use crate::hydro::Configuration;
    use crate::hydro::bem::stepping::Stepper;
    use crate::kinematics::{Sampling, Tolerances, TrajectoryOptions};
    super::count("--periods", req.periods, 1, 1000, "at most 1000 periods")?;
    crate::error::positive("--rtol", req.rtol)?;
    let base = build_config(&input.config);
    let w0 = base.wall.ok_or_else(|| {
        Error::input(
            "wall",
            "validation needs a [wall] table (the placement to start from)",
        )
    })?;
    let table_path = req.table.display().to_string();
    let samples = 16;
    let mut starts = Vec::new();
    for &(factor, pitch) in &req.starts {
        crate::error::positive("starts.height", factor)?;
        // Pitch θ > 0 (+x toward the wall) with the swimmer at the lab
        // origin along +x: the normal turned by θ about y, n = (−sin θ, 0, cos θ).
        let mut c = base.clone();
        c.wall = Some(crate::config::WallSpec {
            normal: [-pitch.sin(), 0.0, pitch.cos()],
            distance: factor * w0.distance,
        });
        let p = super::problem_with_loads(&c)?;
        let mut ct = c.clone();
        ct.model.kind = ModelKind::WallTable;
        ct.model.table = Some(table_path.clone());
        let pt = super::problem_with_loads(&ct)?;
        let tm = pt.wall_table_model()?;
        let wall = c.wall.as_ref().expect("set above");
        progress.begin(1, "meshing the swimmer");
        let st = Stepper::with(&p.swimmer, p.viscosity, &p.mesh, None, Some(wall));
        progress.finish();
        let st = st?;
        let period = super::bem::stepping_period(&p, &st)?;
        let opts = TrajectoryOptions {
            duration: period * req.periods as f64,
            intervals: super::rft::intervals(req.periods, samples)?,
            tolerances: Tolerances {
                rtol: req.rtol,
                atol: req.rtol * 1e-3,
            },
            length_scale: p.swimmer.body.axial_length(),
            sampling: Sampling::Interpolated,
        };
        let t0 = std::time::Instant::now();
        let tt = super::rft::run_trajectory(&tm, &pt, &opts, progress)?;
        let t_table = t0.elapsed().as_secs_f64();
        let t0 = std::time::Instant::now();
        let td = super::rft::run_trajectory(&st, &p, &opts, progress)?;
        let t_direct = t0.elapsed().as_secs_f64();
        for (name, t) in [("table model", &tt), ("direct stepping", &td)] {
            if let Some(m) = &t.stopped {
                return Err(Error::Contact(format!(
                    "start h = {:.4e}, θ = {pitch}: the {name} run stopped: {m}",
                    wall.distance
                )));
            }
        }
        let motion = |t: &crate::kinematics::Trajectory| {
            crate::analysis::wall::wall_motion(t, &tm.wall, samples)
                .ok_or_else(|| Error::NoConvergence("fewer than one period computed".into()))
        };
        let (a, b) = (motion(&tt)?, motion(&td)?);
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(f64::MIN_POSITIVE);
        let end = |t: &crate::kinematics::Trajectory| t.samples.last().map(|s| s.position);
        let dpos = match (end(&tt), end(&td)) {
            (Some(x), Some(y)) => (x - y).norm() / p.swimmer.body.axial_length(),
            _ => f64::NAN,
        };
        starts.push(StartComparison {
            height: wall.distance,
            pitch,
            turning_rate_error: match (a.turning_rate, b.turning_rate) {
                (Some(x), Some(y)) => Some(rel(x, y)),
                _ => None,
            },
            drift_error: rel(a.drift_velocity, b.drift_velocity),
            speed_error: rel(a.speed_along_wall, b.speed_along_wall),
            position_error: dpos,
            seconds_per_period: [t_table / req.periods as f64, t_direct / req.periods as f64],
            table: a,
            direct: b,
        });
    }
    // The free-space limit at the top height.
    let mut cf = base.clone();
    cf.wall = None;
    let pf = super::problem_with_loads(&cf)?;
    progress.begin(1, "free-space boundary-integral solve");
    let free = pf.bem_model();
    progress.finish();
    let free = free?;
    let (table, _) = read(&req.table)?;
    let top = *table.grid.heights.last().expect("grid has heights");
    let mut diff = [0.0f64; 2];
    for k in 0..table.grid.rolls {
        let chi = table.grid.roll(k);
        let rt = table.interpolate(top, 0.0, chi)? * pf.viscosity;
        let rf = crate::hydro::Hydrodynamics::resistance(&free, &Configuration::at_phase(chi))?.0;
        let e = crate::analysis::wall_table::velocity_errors(&pf, &rf, &rt)?;
        diff = [diff[0].max(e[0]), diff[1].max(e[1])];
    }
    Ok(ValidateReport {
        source: input.source.clone(),
        table: req.table.clone(),
        periods: req.periods,
        starts,
        top_height: top,
        free_space_difference: diff,
    })
}
