//! `heliswim validate --robots`: the paper's four cm-scale robots (section
//! III.B, Table I) in their glass tube (35 mm wide, 350 mm long; the body
//! 18 mm wide, `a/R ≈ 0.51`), each with the error bar of
//! `bem --estimate-error`:
//!
//! - **sealed** — the experiment's container, closed at both ends (the
//!   presets): the tube is meshed within a few radii of the swimmer
//!   ([`crate::hydro::bem::swimmer`]; the ends' effect beyond is below
//!   1e-8, measured by the axisymmetric sealed-tube solver), so the answer
//!   does not depend on the tube's length; no net flux passes the robot;
//! - **open** — the paper's CFD boundary condition (zero normal stress at
//!   the ends): the whole 350 mm tube is meshed as an open zero-thickness
//!   single layer, at the default mesh (`mesh.refine = 1`: its wall holds
//!   over a third of the panels, so the solve is the dense LU, and the
//!   sealed tube's 1.5× mesh would need 12.6 GB and minutes per solve).
//!
//! Speeds are reported as the paper's Fig. 3 does: `|V_x|/(λ f)` and the
//! body's turns per tail turn `|Ω_x|/ω`. The paper gives the measured and
//! CFD values only as a plot (its text states the CFD's forward-speed
//! error against the experiments as 8.8–13.6 %), so no measured column is
//! printed.

use super::bem::BemRequest;
use super::error_bars::{self, ErrorControl};
use super::report::AverageReport;
use super::{Loaded, Overrides, Progress, Source, check_cancel, load};
use crate::analysis::refinement::{Refined, quantities};
use crate::error::{Error, Result};
use serde::Serialize;
use std::fmt::Write as _;

/// The robots' presets.
pub const ROBOTS: [&str; 4] = [
    "robot-tail-1",
    "robot-tail-2",
    "robot-tail-3",
    "robot-tail-4",
];

/// The tube's ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Ends {
    /// Closed by flat disks (the presets).
    Sealed,
    /// Open, zero normal stress (the paper's CFD).
    Open,
}

impl Ends {
    /// The name in tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Ends::Sealed => "sealed",
            Ends::Open => "open",
        }
    }
}

/// A reported value with its estimated absolute error.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Barred {
    /// The value.
    pub value: f64,
    /// Its estimated absolute error (`--estimate-error`).
    pub error: f64,
}

impl Barred {
    /// The bar relative to the value.
    pub fn relative(&self) -> f64 {
        (self.error / self.value).abs()
    }
}

/// One robot in one tube.
#[derive(Debug, Clone, Serialize)]
pub struct RobotRow {
    /// Preset.
    pub robot: String,
    /// The tube's ends.
    pub ends: Ends,
    /// `|V_x| / (λ f)`.
    pub velocity: Barred,
    /// `|Ω_x| / ω` (body turns per tail turn).
    pub rotation: Barred,
    /// `V_x` in m/s (signed, lab frame).
    pub velocity_si: Barred,
    /// Mesh refinement factors solved, coarsest first.
    pub mesh_refine: Vec<f64>,
    /// Unknowns of the finest mesh.
    pub unknowns: usize,
    /// Seconds of the three solves.
    pub seconds: f64,
}

/// The table.
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct RobotsReport {
    /// Sealed, then open, for each robot.
    pub rows: Vec<RobotRow>,
}

/// The robot `name` with the tube's `ends` (open: at the default mesh).
fn robot(name: &str, ends: Ends) -> Result<Loaded> {
    let mut l = load(&Source::Preset(name.into()), &Overrides::default())?;
    let channel = l
        .config
        .channel
        .as_mut()
        .ok_or_else(|| Error::input("preset", format!("{name} has no channel")))?;
    if ends == Ends::Open {
        channel.capped = false;
        if let Some(m) = l.config.mesh.as_mut() {
            m.refine = 1.0;
        }
    }
    Ok(l)
}

/// The absolute error of entry `i` of `key` in the estimate (a scalar is
/// entry 0), read as the refinement driver reports it.
fn estimate(r: &Refined<AverageReport>, key: &str, i: usize) -> Result<f64> {
    let e = quantities(&r.error_estimate, &[key])?[0].values[i];
    if e.is_finite() {
        Ok(e)
    } else {
        Err(Error::Output(format!("no finite error estimate of {key}")))
    }
}

/// Solve one robot in one tube with its error estimate.
pub fn row(name: &str, ends: Ends, progress: &dyn Progress) -> Result<RobotRow> {
    let l = robot(name, ends)?;
    let ctl = ErrorControl {
        tol: None,
        estimate_error: true,
    };
    let r = error_bars::bem(&l, &BemRequest::default(), &ctl, progress)?;
    let problem = crate::problem::Problem::from_config(&l.config, None)?;
    let f = problem.frequency;
    let wavelength = problem.swimmer.tail()?.wavelength;
    let v = Barred {
        value: r.answer.mean_velocity[0],
        error: estimate(&r, "mean_velocity", 0)?,
    };
    let rot = Barred {
        value: r.answer.mean_body_rotation_hz,
        error: estimate(&r, "mean_body_rotation_hz", 0)?,
    };
    let scale = |b: Barred, s: f64| Barred {
        value: b.value.abs() / s,
        error: b.error / s,
    };
    Ok(RobotRow {
        robot: name.into(),
        ends,
        velocity: scale(v, wavelength * f),
        rotation: scale(rot, f),
        velocity_si: v,
        mesh_refine: r.mesh_refine.clone(),
        unknowns: r.solves.last().map_or(0, |s| s.unknowns),
        seconds: r.solves.iter().map(|s| s.seconds).sum(),
    })
}

/// The table: every robot sealed, then open (`sealed_only`: skip the open
/// tube, whose dense solves take most of the time).
pub fn robots(sealed_only: bool, progress: &dyn Progress) -> Result<RobotsReport> {
    let mut rows = Vec::new();
    for name in ROBOTS {
        for ends in [Ends::Sealed, Ends::Open] {
            if ends == Ends::Open && sealed_only {
                continue;
            }
            check_cancel(progress)?;
            rows.push(row(name, ends, progress)?);
        }
    }
    Ok(RobotsReport { rows })
}

impl RobotsReport {
    /// A title line and a Markdown table.
    pub fn human(&self) -> String {
        let mut s = String::from(
            "The cm-scale robots in their tube (35 × 350 mm), period averages with --estimate-error bars (Fig. 3's ratios; V_x in mm/s beside; seconds of the three solves)\n\n| robot | ends | V_x/(λf) | bar | Ω_x/ω | bar | V_x (mm/s) | meshes | unknowns | s |\n|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for r in &self.rows {
            let meshes: Vec<String> = r.mesh_refine.iter().map(|m| format!("{m:.3}")).collect();
            let _ = writeln!(
                s,
                "| {} | {} | {:.4} | {:.2} % | {:.4} | {:.3} % | {:.4} ± {:.4} | {} | {} | {:.1} |",
                r.robot,
                r.ends.name(),
                r.velocity.value,
                100.0 * r.velocity.relative(),
                r.rotation.value,
                100.0 * r.rotation.relative(),
                1e3 * r.velocity_si.value,
                1e3 * r.velocity_si.error,
                meshes.join(", "),
                r.unknowns,
                r.seconds
            );
        }
        s
    }
}
