//! The `validate` command: the paper's validation cases (sections III.B–D)
//! with the boundary-integral solver and RFT beside it.

use super::{Progress, check_cancel};
use crate::analysis::validation::{self, ValidationRow};
use crate::error::{Result, positive};
use serde::Serialize;
use std::fmt::Write as _;

/// The `validate` report (JSON: the array of rows).
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct ValidationReport {
    /// One row per case.
    pub rows: Vec<ValidationRow>,
}

/// Options of the `validate` command.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ValidateRequest {
    /// Mesh refinement factor.
    pub mesh: f64,
    /// Only the cases that take seconds: not the robots in their sealed
    /// tube ([`validation::cases`]).
    pub quick: bool,
}

impl Default for ValidateRequest {
    fn default() -> Self {
        ValidateRequest {
            mesh: 1.0,
            quick: false,
        }
    }
}

/// `heliswim validate`: every validation case at mesh refinement `req.mesh`.
pub fn validate(req: &ValidateRequest, progress: &dyn Progress) -> Result<ValidationReport> {
    let refine = req.mesh;
    positive("--mesh", refine)?;
    let cases = validation::cases(req.quick);
    progress.begin(cases.len() as u64, "validation cases");
    let mut cancelled = Ok(());
    let rows = validation::run_cases(&cases, refine, &mut |i, _, _name| {
        progress.set(i as u64);
        if cancelled.is_ok() {
            cancelled = check_cancel(progress);
        }
    });
    progress.finish();
    cancelled?;
    Ok(ValidationReport { rows: rows? })
}

impl ValidationReport {
    /// Human-readable table.
    pub fn human(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "heliswim validate — boundary-integral solver vs the paper (magnitudes; Ω_x/ω = body turns per tail turn)"
        );
        let _ = writeln!(
            s,
            "| case | fluid | scale | BEM V_x | BEM Ω_x/ω | RFT V_x | RFT Ω_x/ω | paper CFD V_x, Ω_x/ω | unknowns | s |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
        for r in &self.rows {
            let paper = r
                .paper
                .map(|(v, w)| format!("{v}, {w}"))
                .unwrap_or_else(|| "—".into());
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {} | {} | {:.1} |",
                r.case,
                r.domain,
                r.velocity_scale,
                r.bem_velocity,
                r.bem_rotation,
                r.rft_velocity,
                r.rft_rotation,
                paper,
                r.unknowns,
                r.seconds
            );
        }
        s
    }
}

/// The refinement study's report (JSON: the array of rows).
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct RefinementReport {
    /// One row per body and spacing.
    pub rows: Vec<validation::RefinementRow>,
}

/// `heliswim validate --refinement`: the boundary-integral refinement study
/// on isolated bodies with exact resistances (the README's table).
pub fn refinement(progress: &dyn Progress) -> Result<RefinementReport> {
    progress.begin(9, "refinement study");
    let rows = validation::refinement(&mut |i, _| progress.set(i as u64));
    progress.finish();
    Ok(RefinementReport { rows: rows? })
}

impl RefinementReport {
    /// The table as the README shows it.
    pub fn human(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "| body | spacing / D | unknowns | F_x | F_y | T_x | T_y | s |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
        for r in &self.rows {
            let spacing = if r.spacing == 0.1 {
                "0.1 (default)".to_string()
            } else {
                format!("{}", r.spacing)
            };
            let _ = writeln!(
                s,
                "| {} | {spacing} | {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.2} |",
                r.body, r.unknowns, r.errors[0], r.errors[1], r.errors[2], r.errors[3], r.seconds
            );
        }
        s
    }
}
