//! The `compare` command: 6-DOF trajectories of classic RFT, improved RFT
//! (eq. 19 with HI coefficients extracted from the boundary-integral model)
//! and the boundary-integral model itself, in free space.

use super::{Loaded, Progress, check_cancel};
use crate::analysis::hi::{HiCoefficients, hi_of_problem};
use crate::analysis::period_average;
use crate::error::{Error, Result};
use crate::hydro::Hydrodynamics;
use crate::hydro::rft::{RftModel, RftOptions};
use crate::kinematics::{Sampling, Tolerances, Trajectory, TrajectoryOptions, simulate};
use crate::output::csv::check_json_finite;
use crate::swim::DofMask;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// One model's run.
#[derive(Debug, Clone, Serialize)]
pub struct CompareRun {
    /// Model name.
    pub model: &'static str,
    /// Final lab position of the body centre.
    pub final_position: [f64; 3],
    /// Displacement / duration.
    pub mean_lab_velocity: [f64; 3],
    /// Distance of the final position from the boundary-integral one.
    pub distance_from_boundary_integral: f64,
    /// The time series (not in the JSON).
    #[serde(skip)]
    pub trajectory: Trajectory,
}

/// The `compare` report.
#[derive(Debug, Clone, Serialize)]
pub struct CompareReport {
    /// Input source.
    pub source: String,
    /// Periods of the boundary-integral model's relative rotation.
    pub periods: usize,
    /// Duration.
    pub duration: f64,
    /// HI coefficients used by improved RFT.
    pub hi: HiCoefficients,
    /// Classic RFT, improved RFT, boundary integral.
    pub runs: Vec<CompareRun>,
    /// Plot written.
    #[serde(skip)]
    pub plot: Option<PathBuf>,
}

/// Options of the `compare` command.
#[derive(Debug, Clone, Serialize)]
pub struct CompareRequest {
    /// Periods (of the boundary-integral model's relative rotation).
    pub periods: usize,
    /// Plot the three lab paths together (.svg or .png).
    #[serde(skip)]
    pub plot: Option<PathBuf>,
}

impl Default for CompareRequest {
    fn default() -> Self {
        CompareRequest {
            periods: 10,
            plot: None,
        }
    }
}

/// `heliswim compare`: the three models' 6-DOF trajectories over `req.periods`.
pub fn compare(
    input: &Loaded,
    req: &CompareRequest,
    progress: &dyn Progress,
) -> Result<CompareReport> {
    let (periods, plot) = (req.periods, req.plot.clone());
    let n = super::rft::intervals(periods, 64)?;
    if let Some(path) = &plot {
        crate::output::plot::check_format(path)?;
    }
    let mut p = super::problem(&input.config)?;
    p.channel = None;
    p.dofs = DofMask::ALL;
    progress.begin(4, "boundary-integral solve, HI extraction, trajectories");
    let bem = p.bem_model()?;
    progress.inc();
    check_cancel(progress)?;
    let (h, _, _) = hi_of_problem(&p, 64)?;
    progress.inc();
    let classic = p.rft_model()?;
    let improved = RftModel::new(
        &p.swimmer,
        p.viscosity,
        RftOptions {
            upsilon_t: [h.upsilon_t_x, h.upsilon_t_lateral, h.upsilon_t_lateral],
            upsilon_r: [h.upsilon_r_x, p.rft.upsilon_r[1], p.rft.upsilon_r[2]],
            phase_angle: Some(h.phase_angle),
            ..p.rft
        },
    )?;
    let period = period_average(&bem, &p.actuation, &p.dofs, 32)?.period;
    let opts = TrajectoryOptions {
        duration: period * periods as f64,
        intervals: n,
        tolerances: Tolerances::default(),
        length_scale: p.swimmer.body.axial_length(),
        sampling: Sampling::OnSteps,
    };
    let models: [(&'static str, &dyn Hydrodynamics); 3] = [
        ("classic RFT", &classic),
        ("improved RFT (eq. 19)", &improved),
        ("boundary integral", &bem),
    ];
    let mut trajs = Vec::new();
    for (name, m) in models {
        check_cancel(progress)?;
        trajs.push((
            name,
            simulate(m, &p.actuation, &p.dofs, &opts, &mut |_, _| {})?,
        ));
    }
    progress.finish();
    if let Some(path) = &plot {
        let runs: Vec<(&str, &Trajectory)> = trajs.iter().map(|(n, t)| (*n, t)).collect();
        crate::output::plot::plot_compare(
            path,
            &format!(
                "6-DOF trajectories over {periods} periods — {}",
                input.source
            ),
            crate::output::units::System::from_label(&input.units),
            &runs,
        )?;
    }
    let end = |t: &Trajectory| {
        t.samples
            .last()
            .map_or_else(nalgebra::Vector3::zeros, |s| s.position)
    };
    let reference = end(&trajs[2].1);
    let d = opts.duration;
    let runs: Vec<CompareRun> = trajs
        .into_iter()
        .map(|(model, t)| {
            let e = end(&t);
            CompareRun {
                model,
                final_position: [e.x, e.y, e.z],
                mean_lab_velocity: [e.x / d, e.y / d, e.z / d],
                distance_from_boundary_integral: (e - reference).norm(),
                trajectory: t,
            }
        })
        .collect();
    let report = CompareReport {
        source: input.source.clone(),
        periods,
        duration: d,
        hi: h,
        runs,
        plot,
    };
    check_json_finite(&serde_json::to_value(&report).map_err(|e| Error::Output(e.to_string()))?)?;
    Ok(report)
}

impl CompareReport {
    /// Human-readable table.
    pub fn human(&self) -> String {
        let mut s = String::new();
        let h = &self.hi;
        let _ = writeln!(
            s,
            "heliswim compare — {} — 6 DOF, free space, {} (t = {:.4e})",
            self.source,
            crate::output::units::count(self.periods, "period", "periods"),
            self.duration
        );
        let _ = writeln!(
            s,
            "HI coefficients used by improved RFT: Υ_T,x {:.4}, Υ_T,yz {:.4}, Υ_R,x {:.4}, φ = {:.4}π",
            h.upsilon_t_x, h.upsilon_t_lateral, h.upsilon_r_x, h.phase_angle_over_pi
        );
        let _ = writeln!(
            s,
            "| model | final position (lab) | mean lab velocity x | distance from boundary integral |"
        );
        let _ = writeln!(s, "|---|---|---|---|");
        for r in &self.runs {
            let fp = r.final_position;
            let _ = writeln!(
                s,
                "| {} | ({:.4e}, {:.4e}, {:.4e}) | {:.4e} | {:.4e} |",
                r.model,
                fp[0],
                fp[1],
                fp[2],
                r.mean_lab_velocity[0],
                r.distance_from_boundary_integral
            );
        }
        if let Some(path) = &self.plot {
            let _ = writeln!(s, "plot written to {}", path.display());
        }
        s
    }
}
