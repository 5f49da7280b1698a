//! The paper's parametric studies of the HI coefficients (Figs. 8–10):
//! against the number of waves `N_λ` (tail length fixed, `λ = L/N_λ`) and
//! against the wave amplitude `B₀`.

use super::hi::{HiCoefficients, hi_of_problem};
use crate::config::Config;
use crate::error::Result;
use crate::problem::Problem;
use rayon::prelude::*;
use serde::Serialize;

/// One case of a study.
#[derive(Debug, Clone, Serialize)]
pub struct StudyRow {
    /// Swept parameter value (`N_λ` or `B₀`).
    pub value: f64,
    /// Coefficients.
    #[serde(flatten)]
    pub hi: HiCoefficients,
    /// Unknowns.
    pub unknowns: usize,
}

/// Which parameter a study varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyParameter {
    /// Number of waves `N_λ = L/λ`.
    Waves,
    /// Amplitude `B₀`.
    Amplitude,
}

/// The paper's grids: `N_λ` = 0.25, 0.5, …, 4 and `B₀` = 0.05, 0.075, …, 0.2.
pub fn paper_grid(param: StudyParameter) -> Vec<f64> {
    match param {
        StudyParameter::Waves => (1..=16).map(|k| 0.25 * k as f64).collect(),
        // Rounded to 12 decimals so that the grid prints as written (0.15, not 0.15000000000000002).
        StudyParameter::Amplitude => (0..7)
            .map(|k| ((0.05 + 0.025 * k as f64) * 1e12).round() / 1e12)
            .collect(),
    }
}

/// The grids `heliswim hi-study` computes and plots: `N_λ` = 0.25, 0.375,
/// …, 4 (step 1/8, twice the paper's density: `Υ_T,yz` and `φ` change by
/// up to 1.7 between the paper's neighbouring points, issue #32) and the
/// paper's `B₀` grid. The paper's points are among them.
pub fn plot_grid(param: StudyParameter) -> Vec<f64> {
    match param {
        StudyParameter::Waves => (2..=32).map(|k| 0.125 * k as f64).collect(),
        StudyParameter::Amplitude => paper_grid(param),
    }
}

/// The config of one study case: `N_λ = v` at fixed tail length, or `B₀ = v`.
pub fn case(base: &Config, param: StudyParameter, v: f64) -> Result<Config> {
    let mut c = base.clone();
    let t = c.tail_mut()?;
    match param {
        StudyParameter::Waves => t.wavelength = t.length / v,
        StudyParameter::Amplitude => t.amplitude = v,
    }
    Ok(c)
}

/// Run a study on `base` (its channel and mesh), cases in parallel (each
/// case's dense algebra sequential, so the cores are not oversubscribed).
/// `progress` is called as cases finish.
pub fn run(
    base: &Config,
    param: StudyParameter,
    values: &[f64],
    samples: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<StudyRow>> {
    let rows: Result<Vec<StudyRow>> = values
        .par_iter()
        .map(|&v| {
            let p = Problem::from_config(&case(base, param, v)?, None)?;
            // The values run side by side: each one's dense algebra on its thread.
            let (hi, unknowns, _) = crate::parallel::sequential(|| hi_of_problem(&p, samples))?;
            progress();
            Ok(StudyRow {
                value: v,
                hi,
                unknowns,
            })
        })
        .collect();
    rows
}

/// Rows as CSV text (deterministic order: as given).
pub fn to_csv(name: &str, rows: &[StudyRow]) -> String {
    let mut s = format!(
        "{name},upsilon_t_x,upsilon_t_lateral,upsilon_r_x,phase_angle,phase_angle_over_pi,fit_residual,unknowns\n"
    );
    for r in rows {
        s.push_str(&format!(
            "{},{:.10e},{:.10e},{:.10e},{:.10e},{:.10e},{:.3e},{}\n",
            r.value,
            r.hi.upsilon_t_x,
            r.hi.upsilon_t_lateral,
            r.hi.upsilon_r_x,
            r.hi.phase_angle,
            r.hi.phase_angle_over_pi,
            r.hi.fit_residual,
            r.unknowns
        ));
    }
    s
}

#[cfg(test)]
mod grid_tests {
    use super::*;

    #[test]
    fn the_plot_grid_holds_the_papers_points() {
        for p in [StudyParameter::Waves, StudyParameter::Amplitude] {
            let fine = plot_grid(p);
            for v in paper_grid(p) {
                assert!(fine.iter().any(|f| (f - v).abs() < 1e-15), "{v}");
            }
        }
        assert_eq!(plot_grid(StudyParameter::Waves).len(), 31);
    }
}
