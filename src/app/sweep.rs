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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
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
                    "sweep shard {k} complete: {} cases{failed} → {} (journal {journal}); merge the parts with `heliswim sweep merge`\n",
                    self.cases,
                    t.display()
                ),
                None => format!(
                    "sweep complete: {} cases{failed} → {} (journal {journal})\n",
                    self.cases,
                    t.display()
                ),
            },
            (None, true) => format!("sweep complete: {} cases{failed}\n", self.cases),
            _ => format!(
                "sweep paused: {}/{} cases done (journal {journal}); run the same command again to continue\n",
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
                "translational_diffusion": s.translational_diffusion,
                "rotational_diffusion": s.rotational_diffusion,
                "mean_speed": s.mean_speed,
                "predicted_effective_diffusion": m.effective_diffusion,
                "predicted_rotational_diffusion": m.rotational_diffusion,
                "kT": b.thermal.kt,
            })
        }
    })
}

/// `heliswim sweep`: run the grid (resuming from the journal), write the table
/// when every case is done.
pub fn sweep(base: &Config, req: &SweepRequest, progress: &dyn Progress) -> Result<SweepReport> {
    if req.axes.is_empty() {
        return Err(Error::input("--vary", "give at least one axis"));
    }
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
    let signature = match req.shard {
        Some(k) => format!("{whole}|shard {}/{}", k.index(), k.count()),
        None => whole.clone(),
    };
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
            Some(super::pool_for(super::largest_plan(&configs)?)?)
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
                case_result(model, c)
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
/// ([`run_case`] returns its message), as in [`sweep`].
pub fn plan(base: &Config, axes: &[Axis]) -> Result<Vec<Config>> {
    sweep::case_count(axes)?;
    sweep::cases(axes)
        .iter()
        .map(|v| sweep::apply(base, axes, v))
        .collect()
}

/// One case computed on its own (a cluster task): its outcome, with the
/// case's dense algebra on one thread so that workers do not oversubscribe cores.
pub fn run_case(model: SweepModel, cfg: &Config) -> Result<sweep::CaseResult> {
    let prev = faer::get_global_parallelism();
    faer::set_global_parallelism(faer::Par::Seq);
    let r = case_result(model, cfg);
    faer::set_global_parallelism(prev);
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
