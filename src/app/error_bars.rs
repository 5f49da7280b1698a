//! Error bars on boundary-integral results (`--estimate-error`, `--tol`):
//! the commands `bem`, `resistance`, `hi`, `table3` and `flow` solved on a sequence of meshes
//! by [`crate::analysis::refinement::refine`], which estimates the error of
//! every reported quantity (Richardson with the observed order, guarded
//! where the sequence is not monotone).
//!
//! - `--estimate-error`: the answer at the requested mesh `r` and its error,
//!   from two coarser solves at `r/1.25²` and `r/1.25` (each ~1/3.8 and
//!   1/14 the cost of the requested one, dense; the two add ~0.33 of it).
//! - `--tol T`: the same, then refined by 1.25 while the largest estimated
//!   relative error exceeds `T`; a mesh that would not fit in the memory
//!   limit stops the sequence at the finest that did (`converged: false`).
//!
//! The JSON is the command's report (at the finest mesh) with
//! `error_estimate` (absolute errors, the report's keys and shapes),
//! `error_basis`, `relative_error`, `worst`, `mesh_refine`, `tol`,
//! `converged`, `stopped` and `solves`.

use super::bem::{BemRequest, Part, ResistanceReport};
use super::hi::{HiReport, HiRequest};
use super::{AverageReport, BemOverrides, Loaded, Progress};
use crate::analysis::refinement::{
    self, Goal, Level, RATIO, Refined, Scale, plus_minus, quantities,
};
use crate::error::{Error, Result};
use crate::hydro::bem::plan::human_bytes;
use serde::Serialize;

/// What error control a command is asked for (`--tol`, `--estimate-error`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ErrorControl {
    /// Refine until every reported quantity's estimated relative error is
    /// at most this.
    pub tol: Option<f64>,
    /// Report the error of the answer at the requested mesh.
    pub estimate_error: bool,
}

impl ErrorControl {
    /// The goal, if any error control was asked for (`--tol` implies the
    /// estimate).
    pub fn goal(&self) -> Option<Goal> {
        match (self.tol, self.estimate_error) {
            (Some(t), _) => Some(Goal::Tolerance(t)),
            (None, true) => Some(Goal::Estimate),
            (None, false) => None,
        }
    }
}

/// The quantities of `heliswim bem` that carry error bars (the period
/// averages; the tail's force and torque are minus the body's, the
/// constraint wrenches zero or set by the frozen DOFs' symmetry).
pub const BEM_KEYS: &[&str] = &[
    "mean_velocity",
    "mean_angular_velocity",
    "mean_body_rotation_hz",
    "motor_rate_hz",
    "body_force_mean",
    "body_torque_mean",
    "motor_torque_mean",
    "motor_power_mean",
    "max_lateral_speed",
    "net_velocity_lab",
    "net_speed",
];

/// The quantity of `heliswim resistance` that carries error bars (its
/// relative error measured entry by entry against the diagonal,
/// [`Scale::SpdDiagonal`]).
pub const RESISTANCE_KEYS: &[&str] = &["matrix"];

/// The quantities of `heliswim hi` that carry error bars (eq. 19's
/// coefficients; the fit residual and the eq. 15 ratios are diagnostics).
pub const HI_KEYS: &[&str] = &[
    "upsilon_t_x",
    "upsilon_t_lateral",
    "upsilon_r_x",
    "phase_angle",
];

/// The requested mesh refinement and the coarsest admissible one.
fn base_refine(input: &Loaded, o: &BemOverrides) -> Result<(f64, f64)> {
    let mut c = input.config.clone();
    o.apply(&mut c)?;
    let m = super::problem(&c)?.mesh;
    Ok((m.refine, m.min_refine()))
}

fn at(o: &BemOverrides, r: f64) -> BemOverrides {
    BemOverrides {
        mesh: Some(r),
        ..*o
    }
}

/// Whether the solve of `part` (`None`: the whole swimmer's model) at
/// refinement `r` fits in the memory limit (a mesh whose grading toward a
/// gap would not fit is refused while planned: it does not fit either).
fn fits(input: &Loaded, o: &BemOverrides, r: f64, part: Option<Part>) -> Result<bool> {
    match part_plan(input, o, r, part) {
        Ok(plan) => Ok(plan.memory_bytes <= crate::hydro::bem::plan::limit().0),
        Err(crate::error::Error::TooLarge(_)) => Ok(false),
        Err(e) => Err(e),
    }
}

fn part_plan(
    input: &Loaded,
    o: &BemOverrides,
    r: f64,
    part: Option<Part>,
) -> Result<crate::hydro::bem::plan::ResourcePlan> {
    let mut c = input.config.clone();
    at(o, r).apply(&mut c)?;
    let p = super::problem(&c)?;
    match part {
        Some(part) => super::bem::part_plan(&p, part),
        None => crate::hydro::bem::swimmer::plan(&p.swimmer, &p.mesh, p.channel.as_ref()),
    }
}

/// A solve's report and its quantities at `keys` as the driver's level (a
/// `matrix` key measured by [`Scale::SpdDiagonal`]).
pub(crate) fn level<T: Serialize>(report: T, keys: &[&str], unknowns: usize) -> Result<Level<T>> {
    let v = serde_json::to_value(&report).map_err(|e| Error::Output(e.to_string()))?;
    let mut q = quantities(&v, keys)?;
    for x in &mut q {
        if x.key == "matrix" {
            x.scale = Scale::SpdDiagonal;
        }
    }
    Ok(Level {
        quantities: q,
        report,
        unknowns,
    })
}

/// Tell the progress observer which mesh is being solved.
fn announce(progress: &dyn Progress, r: f64) {
    progress.begin(1, &format!("mesh refine {r:.4} (error control)"));
}

/// Refuse a goal on a command run without the boundary integral.
pub(crate) fn goal_of(ctl: &ErrorControl) -> Result<Goal> {
    ctl.goal().ok_or_else(|| {
        Error::input(
            "--tol",
            "error control needs --tol or --estimate-error (a bug: the front called it without)",
        )
    })
}

/// `heliswim bem --estimate-error | --tol T`: period averages with error
/// bars.
pub fn bem(
    input: &Loaded,
    req: &BemRequest,
    ctl: &ErrorControl,
    progress: &dyn Progress,
) -> Result<Refined<AverageReport>> {
    let goal = goal_of(ctl)?;
    if req.out.is_some() {
        return Err(Error::input(
            "--out",
            "not with --tol/--estimate-error (write the series from a run at the mesh they choose)",
        ));
    }
    let o = req.overrides;
    let (base, min) = base_refine(input, &o)?;
    refinement::refine(
        base,
        min,
        goal,
        |r| fits(input, &o, r, None),
        |r| {
            announce(progress, r);
            let sub = BemRequest {
                overrides: at(&o, r),
                ..req.clone()
            };
            let rep = super::bem::bem(input, &sub, &super::Silent)?;
            progress.finish();
            let n = rep.unknowns.unwrap_or(0);
            level(rep, BEM_KEYS, n)
        },
    )
}

/// `heliswim resistance --model bem --estimate-error | --tol T`.
pub fn resistance(
    input: &Loaded,
    overrides: &BemOverrides,
    part: Part,
    psi: f64,
    ctl: &ErrorControl,
    progress: &dyn Progress,
) -> Result<Refined<ResistanceReport>> {
    let goal = goal_of(ctl)?;
    let (base, min) = base_refine(input, overrides)?;
    refinement::refine(
        base,
        min,
        goal,
        |r| fits(input, overrides, r, Some(part)),
        |r| {
            announce(progress, r);
            let rep = super::bem::resistance(input, &at(overrides, r), part, psi, &super::Silent)?;
            progress.finish();
            let n = rep.unknowns;
            level(rep, RESISTANCE_KEYS, n)
        },
    )
}

/// `heliswim hi --estimate-error | --tol T`: the coefficients at each mesh
/// (the quick run: no refined, free-space or ramp side runs).
pub fn hi(
    input: &Loaded,
    req: &HiRequest,
    ctl: &ErrorControl,
    progress: &dyn Progress,
) -> Result<Refined<HiReport>> {
    let goal = goal_of(ctl)?;
    let o = req.overrides;
    let (base, min) = base_refine(input, &o)?;
    refinement::refine(
        base,
        min,
        goal,
        |r| fits(input, &o, r, None),
        |r| {
            announce(progress, r);
            let sub = HiRequest {
                overrides: at(&o, r),
                quick: true,
                ..req.clone()
            };
            let rep = super::hi::hi(input, &sub, &super::Silent)?;
            progress.finish();
            let n = rep.main.unknowns;
            level(rep, HI_KEYS, n)
        },
    )
}

/// One mesh of a planned sequence (`--dry-run` with `--tol` or
/// `--estimate-error`).
#[derive(Debug, Clone, Serialize)]
pub struct PlannedSolve {
    /// Mesh refinement factor.
    pub mesh_refine: f64,
    /// Unknowns.
    pub unknowns: usize,
    /// Memory of the solve (bytes).
    pub memory_bytes: u64,
    /// Whether it fits under the limit.
    pub fits: bool,
    /// `always` (the estimate needs it) or `if-needed` (solved only while
    /// the estimated error exceeds the tolerance).
    pub when: &'static str,
}

/// The plan of an error-controlled run.
#[derive(Debug, Clone, Serialize)]
pub struct SequencePlan {
    /// Input source.
    pub source: String,
    /// The goal.
    pub goal: Goal,
    /// How the first three meshes were chosen, when not `r/1.25², r/1.25, r`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sequence: Option<String>,
    /// Refinement ratio between successive meshes.
    pub ratio: f64,
    /// The meshes, coarsest first: three always, then (with `--tol`) the
    /// finer ones up to the first that does not fit or
    /// [`refinement::MAX_STEPS`].
    pub solves: Vec<PlannedSolve>,
    /// The memory limit (bytes).
    pub limit_bytes: u64,
}

impl SequencePlan {
    /// Human-readable plan.
    pub fn human(&self) -> String {
        use std::fmt::Write as _;
        let mut s = format!(
            "heliswim error-control plan — {} — {} (meshes refined by {} each step)\n",
            self.source,
            match self.goal {
                Goal::Estimate => "error estimate at the requested mesh".to_string(),
                Goal::Tolerance(t) => format!("refine until every relative error ≤ {t:e}"),
            },
            self.ratio
        );
        if let Some(n) = &self.sequence {
            let _ = writeln!(s, "  note: {n}");
        }
        for p in &self.solves {
            let _ = writeln!(
                s,
                "  mesh {:>8.4}  {:>8} unknowns  {:>10}  {}{}",
                p.mesh_refine,
                p.unknowns,
                human_bytes(p.memory_bytes),
                p.when,
                if p.fits {
                    ""
                } else {
                    "  — does not fit: the sequence stops before it"
                }
            );
        }
        let _ = writeln!(s, "  limit: {}", human_bytes(self.limit_bytes));
        s
    }
}

/// `--dry-run` with error control: the meshes the sequence would solve
/// (of `part` for `resistance`, of the whole swimmer's model otherwise).
pub fn plan(
    input: &Loaded,
    overrides: &BemOverrides,
    part: Option<Part>,
    ctl: &ErrorControl,
) -> Result<SequencePlan> {
    let goal = goal_of(ctl)?;
    let (base, min) = base_refine(input, overrides)?;
    let (first, note) = refinement::start(base, min);
    let mut solves = Vec::new();
    let mut push = |r: f64, when| -> Result<bool> {
        let p = part_plan(input, overrides, r, part)?;
        let fits = p.memory_bytes <= crate::hydro::bem::plan::limit().0;
        solves.push(PlannedSolve {
            mesh_refine: r,
            unknowns: p.unknowns,
            memory_bytes: p.memory_bytes,
            fits,
            when,
        });
        Ok(fits)
    };
    for r in first {
        push(r, "always")?;
    }
    if matches!(goal, Goal::Tolerance(_)) {
        let mut r = first[2];
        for _ in 0..refinement::MAX_STEPS {
            r *= RATIO;
            if !push(r, "if-needed")? {
                break;
            }
        }
    }
    Ok(SequencePlan {
        source: input.source.clone(),
        sequence: note,
        goal,
        ratio: RATIO,
        solves,
        limit_bytes: crate::hydro::bem::plan::limit().0,
    })
}

/// The error bars of a refined report as text: each quantity's value ±
/// its error (two significant digits), then the sequence.
pub fn human<T: Serialize>(r: &Refined<T>) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let v = serde_json::to_value(&r.answer).unwrap_or_default();
    let key_refs: Vec<&str> = r.keys.iter().map(String::as_str).collect();
    let (Ok(values), Ok(errors)) = (
        quantities(&v, &key_refs),
        quantities(&r.error_estimate, &key_refs),
    ) else {
        return "error bars: (the report's quantities could not be read back)\n".into();
    };
    let _ = writeln!(
        s,
        "error bars (absolute; Richardson with the observed order from meshes {}, guarded where not monotone):",
        r.mesh_refine[r.mesh_refine.len() - 3..]
            .iter()
            .map(|x| format!("{x:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (q, e) in values.iter().zip(&errors) {
        let cells: Vec<String> = q
            .values
            .iter()
            .zip(&e.values)
            .map(|(x, d)| plus_minus(*x, *d))
            .collect();
        let cols = q.shape.last().copied().unwrap_or(1).max(1);
        if q.values.len() > 36 {
            let at = refinement::relative_error(q, &e.values);
            let _ = writeln!(
                s,
                "  {:<28} {} values: relative error {at:.2e} (each in --json)",
                q.key,
                q.values.len()
            );
        } else if q.shape.len() == 2 {
            let _ = writeln!(s, "  {}:", q.key);
            for row in cells.chunks(cols) {
                let _ = writeln!(s, "    {}", row.join("  "));
            }
        } else if q.shape.is_empty() {
            let _ = writeln!(s, "  {:<28} {}", q.key, cells[0]);
        } else {
            let _ = writeln!(s, "  {:<28} [{}]", q.key, cells.join(", "));
        }
    }
    let _ = writeln!(
        s,
        "largest relative error {:.2e} ({}){}",
        r.relative_error,
        r.worst,
        match (r.tol, r.converged) {
            (Some(t), Some(true)) => format!("; tolerance {t:e} met"),
            (Some(t), _) => format!("; tolerance {t:e} NOT met"),
            _ => String::new(),
        }
    );
    if let Some(n) = &r.sequence {
        let _ = writeln!(s, "note: {n}");
    }
    if let Some(why) = &r.stopped {
        let _ = writeln!(s, "stopped: {why}");
    }
    let _ = writeln!(
        s,
        "solves: {}",
        r.solves
            .iter()
            .map(|x| format!(
                "mesh {:.4} ({} unknowns, {:.2} s)",
                x.mesh_refine, x.unknowns, x.seconds
            ))
            .collect::<Vec<_>>()
            .join("; ")
    );
    s
}

/// The quantities of a Table III row that carry error bars: the boundary
/// integral's speed and body rotation (no fitted factor) and the
/// coefficients extracted from it.
pub const TABLE3_KEYS: &[&str] = &[
    "bem.speed",
    "bem.rotation_hz",
    "bem_extracted.upsilon_t_x",
    "bem_extracted.upsilon_r_x",
];

/// `heliswim table3 --estimate-error | --tol T`: each species' row with
/// error bars on its boundary-integral columns.
#[derive(Debug, Clone, Serialize)]
pub struct Table3Refined {
    /// One refined row per species.
    pub rows: Vec<Refined<super::table3::Table3Row>>,
    /// Sources and conventions (as `table3`).
    pub notes: &'static str,
}

impl Table3Refined {
    /// The table (its rows at the finest meshes), then each species' bars.
    pub fn human(&self) -> String {
        let t = super::table3::Table3Report {
            rows: self.rows.iter().map(|r| r.answer.clone()).collect(),
            notes: self.notes,
        };
        let mut s = t.human();
        for r in &self.rows {
            s.push_str(&format!("\n{}: ", r.answer.species));
            s.push_str(&human(r));
        }
        s
    }
}

/// Table III's rows for `species`, each with error bars (free space, the
/// preset's mesh as the requested one).
pub fn table3(
    species: &[&str],
    ctl: &ErrorControl,
    progress: &dyn Progress,
) -> Result<Table3Refined> {
    let goal = goal_of(ctl)?;
    let free = BemOverrides {
        free_space: true,
        ..Default::default()
    };
    let mut rows = Vec::new();
    for name in species {
        let input = super::table3::species_input(name)?;
        let (base, min) = base_refine(&input, &free)?;
        rows.push(refinement::refine(
            base,
            min,
            goal,
            |r| fits(&input, &free, r, None),
            |r| {
                announce(progress, r);
                let row = super::table3::row(name, false, Some(r), &super::Silent)?;
                progress.finish();
                let n = row.unknowns[0];
                level(row, TABLE3_KEYS, n)
            },
        )?);
    }
    Ok(Table3Refined {
        rows,
        notes: super::table3::NOTES,
    })
}

/// The quantities of `heliswim flow` that carry error bars: the field and
/// the parts' motion (entries inside a part, `null`, carry none).
pub const FLOW_KEYS: &[&str] = &[
    "velocity",
    "body_velocity",
    "body_angular_velocity",
    "tail_angular_velocity",
];

/// `heliswim flow --estimate-error | --tol T`: the field with error bars
/// (no plot or VTK file: write those from a run at the mesh chosen).
pub fn flow(
    input: &Loaded,
    req: &super::flow::FlowRequest,
    ctl: &ErrorControl,
    progress: &dyn Progress,
) -> Result<Refined<super::flow::FlowReport>> {
    let goal = goal_of(ctl)?;
    for (flag, set) in [("--plot", req.plot.is_some()), ("--vtk", req.vtk.is_some())] {
        if set {
            return Err(Error::input(
                flag,
                "not with --tol/--estimate-error (write it from a run at the mesh they choose)",
            ));
        }
    }
    let o = req.overrides;
    let (base, min) = base_refine(input, &o)?;
    refinement::refine(
        base,
        min,
        goal,
        |r| fits(input, &o, r, None),
        |r| {
            announce(progress, r);
            let sub = super::flow::FlowRequest {
                overrides: at(&o, r),
                ..req.clone()
            };
            let rep = super::flow::flow(input, &sub, &super::Silent)?;
            progress.finish();
            let n = rep.unknowns;
            level(rep, FLOW_KEYS, n)
        },
    )
}
