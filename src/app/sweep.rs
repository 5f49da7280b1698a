//! The `sweep` command: a grid over any config keys, cases in parallel,
//! resumable through a journal (see [`crate::analysis::sweep`]).

use super::{Progress, check_cancel};
use crate::analysis::hi::hi_of_problem;
use crate::analysis::period_average;
use crate::analysis::sweep::{
    self, Axis, MergeSummary, Shard, columns, fingerprint, read_journal, write_part, write_table,
};
use crate::config::Config;
use crate::error::{Error, Result};
use serde::Serialize;
use std::path::PathBuf;

/// What each case computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum SweepModel {
    /// Period averages from RFT.
    Rft,
    /// Period averages from the boundary-integral solver.
    Bem,
    /// HI coefficients from the boundary-integral solver.
    Hi,
    /// A Brownian ensemble per case (RFT mobility, the `brownian`
    /// command's defaults: 1,000 trajectories over 20 reorientation times;
    /// the config's `[thermal]`, so thermal keys can be varied).
    Brownian,
}

impl SweepModel {
    /// Parse `rft`, `bem`, `hi` or `brownian`.
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "rft" => Ok(SweepModel::Rft),
            "bem" => Ok(SweepModel::Bem),
            "hi" => Ok(SweepModel::Hi),
            "brownian" => Ok(SweepModel::Brownian),
            other => Err(Error::input(
                field,
                format!("unknown sweep model `{other}`; use rft, bem, hi or brownian"),
            )),
        }
    }
}

/// Options of a sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRequest {
    /// Axes of the grid (`key=a:b:n` or `key=v1,v2,…` each).
    #[serde(skip)]
    pub axes: Vec<Axis>,
    /// What to compute per case.
    pub model: SweepModel,
    /// Result table (CSV), written atomically when the sweep completes; no
    /// table and no journal when `None`.
    #[serde(skip)]
    pub out: Option<PathBuf>,
    /// Journal of finished cases (default `OUT.journal.jsonl`).
    #[serde(skip)]
    pub journal: Option<PathBuf>,
    /// Compute at most this many new cases, then stop.
    pub max_cases: Option<usize>,
    /// Compute only this part of the grid (a job-array task); `out` is then
    /// a partial table for [`merge`].
    #[serde(skip)]
    pub shard: Option<Shard>,
    /// Error bars on every case (`--tol`, `--estimate-error`; boundary
    /// integral models only): see [`case_with_error_bars`].
    #[serde(flatten)]
    pub error: super::error_bars::ErrorControl,
}

impl Default for SweepRequest {
    fn default() -> Self {
        SweepRequest {
            axes: Vec::new(),
            model: SweepModel::Rft,
            out: None,
            journal: None,
            max_cases: None,
            shard: None,
            error: Default::default(),
        }
    }
}

/// The result of a sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport {
    /// Cases in the grid.
    pub cases: usize,
    /// Cases done (this run and earlier ones).
    pub done: usize,
    /// Of them, the cases read from the journal of an earlier run.
    pub resumed: usize,
    /// Table written (when complete and `out` was given).
    pub table: Option<PathBuf>,
    /// Journal used.
    pub journal: Option<PathBuf>,
    /// Cases that failed (recorded with their messages).
    pub failed: usize,
    /// The sweep's fingerprint (config, grid and model).
    pub fingerprint: String,
    /// The shard computed, as `K/N`.
    pub shard: Option<String>,
    /// The table as numeric columns, in case order: the axis keys, then the
    /// results (NaN where a case failed).
    #[serde(skip)]
    pub columns: Vec<(String, Vec<f64>)>,
    /// `ok` or `failed`, per case.
    #[serde(skip)]
    pub status: Vec<String>,
    /// The error of each failed case (empty when ok).
    #[serde(skip)]
    pub errors: Vec<String>,
}

impl SweepReport {
    /// One line for the terminal.
    pub fn human(&self) -> String {
        let journal = self
            .journal
            .as_ref()
            .map(|j| j.display().to_string())
            .unwrap_or_else(|| "none".into());
        let resumed = if self.resumed > 0 {
            format!(
                " ({} from the journal of an earlier run, {} computed now)",
                self.resumed,
                self.done - self.resumed
            )
        } else {
            String::new()
        };
        let failed = if self.failed > 0 {
            format!(
                ", {} failed (see the table's status and error columns)",
                self.failed
            )
        } else {
            String::new()
        };
        match (&self.table, self.done == self.cases) {
            (Some(t), true) => match &self.shard {
                Some(k) => format!(
                    "sweep shard {k} complete: {} cases{resumed}{failed} → {} (journal {journal}); merge the parts with `heliswim sweep merge`\n",
                    self.cases,
                    t.display()
                ),
                None => format!(
                    "sweep complete: {} cases{resumed}{failed} → {} (journal {journal})\n",
                    self.cases,
                    t.display()
                ),
            },
            (None, true) => format!("sweep complete: {} cases{resumed}{failed}\n", self.cases),
            _ => format!(
                "sweep paused: {}/{} cases done{resumed} (journal {journal}); run the same command again to continue\n",
                self.done, self.cases
            ),
        }
    }
}

/// Result of one case as the JSON object journaled and tabulated.
pub fn case_result(model: SweepModel, cfg: &Config) -> Result<serde_json::Value> {
    let p = super::problem(cfg)?;
    Ok(match model {
        SweepModel::Rft | SweepModel::Bem => {
            let (a, unknowns) = if model == SweepModel::Rft {
                (
                    period_average(&p.rft_model()?, &p.actuation, &p.dofs, 64)?,
                    None,
                )
            } else {
                let m = p.bem_model()?;
                (
                    period_average(&m, &p.actuation, &p.dofs, 64)?,
                    Some(m.unknowns),
                )
            };
            let mut v = serde_json::json!({
                "mean_velocity": [a.velocity.x, a.velocity.y, a.velocity.z],
                "mean_angular_velocity": [a.angular_velocity.x, a.angular_velocity.y, a.angular_velocity.z],
                "mean_body_rotation_hz": a.angular_velocity.x / (2.0 * std::f64::consts::PI),
                "motor_power_mean": a.motor_power,
            });
            if let Some(n) = unknowns {
                v["unknowns"] = n.into();
            }
            v
        }
        SweepModel::Hi => {
            let (h, n, _) = hi_of_problem(&p, 32)?;
            let mut v = serde_json::to_value(h).map_err(|e| Error::Output(e.to_string()))?;
            v["unknowns"] = n.into();
            v
        }
        SweepModel::Brownian => {
            let l = super::load(
                &super::Source::Config(Box::new(cfg.clone()), "sweep case".into()),
                &super::Overrides::default(),
            )?;
            let b = super::brownian::brownian(&l, &Default::default(), &super::Silent)?;
            let (s, m) = (&b.statistics, &b.prediction);
            serde_json::json!({
                "translational_diffusion": s.as_ref().and_then(|s| s.translational_diffusion),
                "rotational_diffusion": s.as_ref().and_then(|s| s.rotational_diffusion),
                "mean_speed": s.as_ref().map(|s| s.mean_speed),
                "predicted_effective_diffusion": m.effective_diffusion,
                "predicted_rotational_diffusion": m.rotational_diffusion,
                "kT": b.thermal.kt,
            })
        }
    })
}

/// A sweep's journal path (beside `--out`, unless `--journal` names one),
/// its whole-grid signature and the signature its journal records (the
/// whole one, or with the shard).
fn identity(base: &Config, req: &SweepRequest) -> (Option<PathBuf>, String, String) {
    let journal = req.out.as_ref().map(|out| {
        req.journal.clone().unwrap_or_else(|| {
            let mut s = out.as_os_str().to_owned();
            s.push(".journal.jsonl");
            PathBuf::from(s)
        })
    });
    // The same signature as earlier versions wrote, so their journals resume;
    // a shard's journal also records the shard.
    let whole = format!(
        "{}|{:?}|{}",
        match req.model {
            SweepModel::Rft => "Rft",
            SweepModel::Bem => "Bem",
            SweepModel::Hi => "Hi",
            SweepModel::Brownian => "Brownian",
        },
        req.axes,
        base.to_toml()
    );
    // Error control changes every result: its journal is another sweep's
    // (the signature without it is the one earlier versions wrote).
    let whole = match req.error.goal() {
        Some(g) => format!("{whole}|error bars {g:?}"),
        None => whole,
    };
    let signature = match req.shard {
        Some(k) => format!("{whole}|shard {}/{}", k.index(), k.count()),
        None => whole.clone(),
    };
    (journal, whole, signature)
}

/// What an interrupted sweep kept: `(cases saved, cases of the grid or
/// shard, journal)`, read from its journal; `None` without one (no `--out`).
pub fn saved(base: &Config, req: &SweepRequest) -> Result<Option<(usize, usize, PathBuf)>> {
    let (journal, _, signature) = identity(base, req);
    let Some(j) = journal else { return Ok(None) };
    let grid = sweep::case_count(&req.axes)?;
    let total = match req.shard {
        Some(k) => (0..grid).filter(|i| k.contains(*i)).count(),
        None => grid,
    };
    Ok(Some((read_journal(&j, &signature)?.len(), total, j)))
}

/// `heliswim sweep`: run the grid (resuming from the journal), write the table
/// when every case is done.
pub fn sweep(base: &Config, req: &SweepRequest, progress: &dyn Progress) -> Result<SweepReport> {
    if req.axes.is_empty() {
        return Err(Error::input("--vary", "give at least one axis"));
    }
    let (journal, whole, signature) = identity(base, req);
    if req.error.goal().is_some() && matches!(req.model, SweepModel::Rft | SweepModel::Brownian) {
        return Err(Error::input(
            if req.error.tol.is_some() {
                "--tol"
            } else {
                "--estimate-error"
            },
            "error bars need a boundary-integral sweep (--model bem or hi)",
        ));
    }
    let grid = sweep::case_count(&req.axes)?;
    let total = match req.shard {
        Some(k) => (0..grid).filter(|i| k.contains(*i)).count(),
        None => grid,
    };
    let already = match &journal {
        Some(j) => read_journal(j, &signature)?.len(),
        None => 0,
    };
    progress.begin(total as u64, "cases");
    progress.set(already as u64);
    let model = req.model;
    // Boundary-integral cases in flight together must fit in memory.
    let pool = match model {
        SweepModel::Rft | SweepModel::Brownian => None,
        SweepModel::Bem | SweepModel::Hi => {
            let configs: Vec<Config> = sweep::cases(&req.axes)
                .iter()
                .enumerate()
                .filter(|(i, _)| req.shard.is_none_or(|k| k.contains(*i)))
                .map(|(_, v)| sweep::apply(base, &req.axes, v))
                .collect::<Result<_>>()?;
            if req.error.goal().is_some() {
                // Each case refines as far as the memory limit allows: one
                // case at a time (its solves use every core).
                Some(
                    rayon::ThreadPoolBuilder::new()
                        .num_threads(1)
                        .build()
                        .map_err(|e| Error::Output(e.to_string()))?,
                )
            } else {
                Some(super::pool_for(super::largest_plan(&configs)?)?)
            }
        }
    };
    let run = || {
        sweep::run(
            base,
            &req.axes,
            &signature,
            journal.as_deref(),
            req.shard,
            req.max_cases,
            &|c| {
                check_cancel(progress)?;
                case_result_controlled(model, c, &req.error)
            },
            &|| {
                progress.inc();
                check_cancel(progress)
            },
        )
    };
    let results = match &pool {
        Some(p) => p.install(run),
        None => run(),
    };
    progress.finish();
    let results = results?;
    let complete = results.len() == total;
    let fp = fingerprint(&whole);
    let table = match (&req.out, complete) {
        (Some(out), true) => {
            match req.shard {
                Some(k) => write_part(out, &req.axes, &results, k, &fp)?,
                None => write_table(out, &req.axes, &results)?,
            }
            Some(out.clone())
        }
        _ => None,
    };
    let (columns, status, errors) = columns(&req.axes, &results)?;
    Ok(SweepReport {
        cases: total,
        done: results.len(),
        resumed: already,
        table,
        journal,
        failed: status.iter().filter(|s| *s == "failed").count(),
        fingerprint: fp,
        shard: req.shard.map(|k| format!("{}/{}", k.index(), k.count())),
        columns,
        status,
        errors,
    })
}

/// `heliswim sweep merge`: shard tables → the one-machine table.
pub fn merge(parts: &[PathBuf], out: &std::path::Path) -> Result<MergeSummary> {
    sweep::merge(parts, out)
}

impl MergeSummary {
    /// One line for the terminal.
    pub fn human(&self, out: &std::path::Path) -> String {
        format!(
            "merged {} parts: {} cases ({} failed) → {}\n",
            self.parts,
            self.cases,
            self.failed,
            out.display()
        )
    }
}

/// The grid's cases as configs, in case order (for running them elsewhere,
/// e.g. one task per case on a dask cluster). The keys are checked; a case
/// whose values make an impossible swimmer fails on its own
/// ([`run_case`] returns its message), as in [`sweep()`].
pub fn plan(base: &Config, axes: &[Axis]) -> Result<Vec<Config>> {
    sweep::case_count(axes)?;
    sweep::cases(axes)
        .iter()
        .map(|v| sweep::apply(base, axes, v))
        .collect()
}

/// [`case_result`], or with error control [`case_with_error_bars`].
pub fn case_result_controlled(
    model: SweepModel,
    cfg: &Config,
    error: &super::error_bars::ErrorControl,
) -> Result<serde_json::Value> {
    if error.goal().is_some() {
        case_with_error_bars(model, cfg, error)
    } else {
        case_result(model, cfg)
    }
}

/// One sweep case with error bars (`heliswim sweep --model bem|hi --tol T`
/// or `--estimate-error`): the case's result (its numbers at the finest
/// mesh) plus, per quantity `k`, `k_error` (absolute, the same shape), and
/// `relative_error`, `mesh_refine` (the finest), `solves` and, with a
/// tolerance, `converged` (1 or 0) — flat keys, so that each is a column.
pub fn case_with_error_bars(
    model: SweepModel,
    cfg: &Config,
    ctl: &super::error_bars::ErrorControl,
) -> Result<serde_json::Value> {
    use super::error_bars::{goal_of, level};
    use crate::analysis::refinement;
    let goal = goal_of(ctl)?;
    if !matches!(model, SweepModel::Bem | SweepModel::Hi) {
        return Err(Error::input(
            if ctl.tol.is_some() {
                "--tol"
            } else {
                "--estimate-error"
            },
            "error bars need a boundary-integral sweep (--model bem or hi)",
        ));
    }
    let at_mesh = |r: f64| -> Result<Config> {
        let mut c = cfg.clone();
        let mut m = c.mesh.unwrap_or_default();
        m.refine = r;
        c.mesh = Some(m);
        Ok(c)
    };
    let m = super::problem(cfg)?.mesh;
    let r = refinement::refine(
        m.refine,
        m.min_refine(),
        goal,
        |r| {
            let p = super::problem(&at_mesh(r)?)?;
            let plan = crate::hydro::bem::swimmer::plan(&p.swimmer, &p.mesh, p.channel.as_ref())?;
            Ok(plan.memory_bytes <= crate::hydro::bem::plan::limit().0)
        },
        |r| {
            let v = case_result(model, &at_mesh(r)?)?;
            let keys: Vec<String> = v
                .as_object()
                .map(|o| {
                    o.iter()
                        .filter(|(k, x)| *k != "unknowns" && (x.is_number() || x.is_array()))
                        .map(|(k, _)| k.clone())
                        .collect()
                })
                .unwrap_or_default();
            let key_refs: Vec<&str> = keys.iter().map(String::as_str).collect();
            let n = v["unknowns"].as_u64().unwrap_or(0) as usize;
            level(v, &key_refs, n)
        },
    )?;
    let mut v = r.answer;
    if let (Some(o), Some(e)) = (v.as_object_mut(), r.error_estimate.as_object()) {
        for (k, x) in e {
            o.insert(format!("{k}_error"), x.clone());
        }
        o.insert("relative_error".into(), r.relative_error.into());
        o.insert(
            "mesh_refine".into(),
            r.mesh_refine.last().copied().unwrap_or(f64::NAN).into(),
        );
        o.insert("solves".into(), r.solves.len().into());
        if let Some(c) = r.converged {
            o.insert("converged".into(), u8::from(c).into());
        }
    }
    Ok(v)
}

/// One case computed on its own (a cluster task): its outcome, with the
/// case's dense algebra on one thread so that workers do not oversubscribe cores.
pub fn run_case(
    model: SweepModel,
    cfg: &Config,
    error: &super::error_bars::ErrorControl,
) -> Result<sweep::CaseResult> {
    let r = crate::parallel::sequential(|| case_result_controlled(model, cfg, error));
    match r {
        Ok(v) => Ok(Ok(v)),
        Err(crate::Error::Cancelled) => Err(crate::Error::Cancelled),
        Err(e) => Ok(Err(e.to_string())),
    }
}

/// Columns of outcomes gathered elsewhere (same layout as [`SweepReport::columns`]).
pub fn assemble(axes: &[Axis], outcomes: Vec<sweep::CaseResult>) -> Result<sweep::Columns> {
    if outcomes.len() != sweep::case_count(axes)? {
        return Err(crate::Error::input(
            "results",
            format!(
                "{} outcomes for a grid of {} cases",
                outcomes.len(),
                sweep::case_count(axes)?
            ),
        ));
    }
    columns(axes, &outcomes.into_iter().enumerate().collect())
}
