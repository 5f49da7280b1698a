//! `heliswim validate --close-approach`: the boundary-integral solver where
//! surfaces come close, against exact and independent answers — a sphere
//! at gaps 0.1, 0.03 and 0.01 of its radius from a plane wall (Brenner's
//! series), with the wall across the sphere's mesh axis and along it, and a
//! sphere on the axis of a sealed tube 20 diameters long at `a/R` = 0.3,
//! 0.5 and 0.7 (the axisymmetric solver, converged; Haberman & Sayre's
//! reflection formula beside it). Each case is solved as a user would:
//! the default call with its error estimate (`--estimate-error`), then
//! `--tol` (1e-3 at the wall, 3e-3 in the tube); a gap too small for the
//! mesh to resolve must be refused.

use super::bem::Part;
use super::error_bars::{self, ErrorControl};
use super::error_zoo::{Check, sphere_at_wall, sphere_in_sealed_tube};
use super::{BemOverrides, Progress};
use crate::analysis::refinement::{Refined, quantities};
use crate::error::{Error, Result};
use serde::Serialize;

/// The tolerance of the wall cases' `--tol` runs.
pub const WALL_TOL: f64 = 1e-3;

pub use super::error_zoo::TUBE_TOL;

/// One solve of a case: its value, error and estimate, size and time.
#[derive(Debug, Clone, Serialize)]
pub struct Solved {
    /// The checked entry.
    pub value: f64,
    /// `value / reference − 1`.
    pub error: f64,
    /// Its estimated relative error.
    pub estimate: f64,
    /// Unknowns of the finest mesh.
    pub unknowns: usize,
    /// Seconds of the whole sequence.
    pub seconds: f64,
    /// Whether a `--tol` run met its tolerance (`None` for the estimate).
    pub converged: Option<bool>,
}

/// One case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseRow {
    /// The case.
    pub case: String,
    /// The reference's value.
    pub reference: f64,
    /// What the reference is.
    pub source: &'static str,
    /// Haberman & Sayre's factor times the sphere's Stokes drag, for the tube cases.
    pub haberman_sayre: Option<f64>,
    /// The default call with `--estimate-error`.
    pub default: std::result::Result<Solved, String>,
    /// The `--tol` run (`None` with `--quick`).
    pub tol: Option<std::result::Result<Solved, String>>,
}

/// The table.
#[derive(Debug, Clone, Serialize)]
pub struct CloseApproachReport {
    /// The rows.
    pub rows: Vec<CaseRow>,
    /// The wall cases' tolerance.
    pub wall_tol: f64,
    /// The tube cases' tolerance.
    pub tube_tol: f64,
}

fn cell(s: &Option<std::result::Result<Solved, String>>) -> String {
    match s {
        None => "| – | – | – | – |".into(),
        Some(Err(e)) => format!("| refused: {} | – | – | – |", e.replace('|', "/")),
        Some(Ok(s)) => format!(
            "| {:+.3} % | {:.3} %{} | {} | {:.1} |",
            100.0 * s.error,
            100.0 * s.estimate,
            match s.converged {
                Some(false) => " (not met)",
                _ => "",
            },
            s.unknowns,
            s.seconds
        ),
    }
}

impl CloseApproachReport {
    /// A title line and a Markdown table.
    pub fn human(&self) -> String {
        use std::fmt::Write as _;
        let mut s = format!(
            "Close approach: the default call with its error estimate, then --tol ({} at the wall, {} in the tube), against exact or independent answers (error = value/reference − 1; seconds of the whole sequence)\n\n| case | reference | default: error | estimate | unknowns | s | --tol: error | estimate | unknowns | s |\n|---|---|---|---|---|---|---|---|---|---|\n",
            self.wall_tol, self.tube_tol
        );
        for r in &self.rows {
            let reference = match r.haberman_sayre {
                Some(h) => format!(
                    "{:.6} ({}; Haberman–Sayre {:+.2} %)",
                    r.reference,
                    r.source,
                    100.0 * (h / r.reference - 1.0)
                ),
                None => format!("{:.6} ({})", r.reference, r.source),
            };
            let d = cell(&Some(r.default.clone()));
            let t = cell(&r.tol);
            let _ = writeln!(
                s,
                "| {} | {} {} {}",
                r.case,
                reference,
                d,
                t.trim_start_matches('|')
            );
        }
        s
    }
}

/// Haberman & Sayre (1958) wall-correction factor for a sphere on the axis
/// of a long tube, `λ = a/R` (their reflection series summed by a rational
/// fit).
pub fn haberman_sayre(l: f64) -> f64 {
    (1.0 - 0.75857 * l.powi(5))
        / (1.0 - 2.1050 * l + 2.0865 * l.powi(3) - 1.7068 * l.powi(5) + 0.72603 * l.powi(6))
}

fn solved<T: Serialize>(r: &Refined<T>, check: &Check) -> Result<Solved> {
    let answer = serde_json::to_value(&r.answer).map_err(|e| Error::Output(e.to_string()))?;
    let q = &quantities(&answer, &[check.key])?[0];
    let e = &quantities(&r.error_estimate, &[check.key])?[0];
    let i = check.entries[0];
    let value = q.values[i];
    Ok(Solved {
        value,
        error: value / check.reference[0] - 1.0,
        estimate: (e.values[i] / value).abs(),
        unknowns: r.solves.last().map_or(0, |s| s.unknowns),
        seconds: r.solves.iter().map(|s| s.seconds).sum(),
        converged: r.converged,
    })
}

/// Solve a case with `ctl`: its row's cell, a refusal as its message.
fn run(
    l: &super::Loaded,
    check: &Check,
    ctl: &ErrorControl,
    progress: &dyn Progress,
) -> Result<std::result::Result<Solved, String>> {
    match error_bars::resistance(l, &BemOverrides::default(), Part::Body, 0.0, ctl, progress) {
        Ok(r) => Ok(Ok(solved(&r, check)?)),
        Err(e @ (Error::TooLarge(_) | Error::Contact(_))) => Ok(Err(e.to_string())),
        Err(e) => Err(e),
    }
}

/// The table (`quick`: the default calls only, ~20 s on two cores; the
/// `--tol` runs add about three minutes).
pub fn close_approach(quick: bool, progress: &dyn Progress) -> Result<CloseApproachReport> {
    let estimate = ErrorControl {
        tol: None,
        estimate_error: true,
    };
    let tol = |t| ErrorControl {
        tol: Some(t),
        estimate_error: false,
    };
    let mut rows = Vec::new();
    for (normal, name) in [([0.0, 0.0, 1.0], "z"), ([1.0, 0.0, 0.0], "x")] {
        for gap in [0.1, 0.03, 0.01, 0.001] {
            let (l, checks) = sphere_at_wall(gap, normal)?;
            let c = &checks[0];
            let default = run(&l, c, &estimate, progress)?;
            let refused = default.is_err();
            rows.push(CaseRow {
                case: format!("sphere {gap} a from a wall, normal {name}"),
                reference: c.reference[0],
                source: "Brenner 1961",
                haberman_sayre: None,
                default,
                tol: (!quick && !refused)
                    .then(|| run(&l, c, &tol(WALL_TOL), progress))
                    .transpose()?,
            });
        }
    }
    for lambda in [0.3, 0.5, 0.7] {
        let (l, checks) = sphere_in_sealed_tube(lambda)?;
        let c = &checks[0];
        rows.push(CaseRow {
            case: format!("sphere in a sealed tube, a/R = {lambda}"),
            reference: c.reference[0],
            source: "axisymmetric solver",
            haberman_sayre: Some(haberman_sayre(lambda) * 3.0 * std::f64::consts::PI),
            default: run(&l, c, &estimate, progress)?,
            tol: (!quick)
                .then(|| run(&l, c, &tol(TUBE_TOL), progress))
                .transpose()?,
        });
    }
    Ok(CloseApproachReport {
        rows,
        wall_tol: WALL_TOL,
        tube_tol: TUBE_TOL,
    })
}
