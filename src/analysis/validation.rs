//! The validation cases of the paper's sections III.B–D, computed with the
//! boundary-integral model (and RFT beside it).

use super::averages::period_average;
use crate::config::presets;
use crate::error::Result;
use crate::problem::Problem;
use serde::Serialize;
use std::f64::consts::PI;

/// One validation case.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationRow {
    /// Preset.
    pub case: String,
    /// Fluid domain in words.
    pub domain: String,
    /// Velocity scale used: `"D f"` or `"λ f"`.
    pub velocity_scale: String,
    /// Boundary-integral `|V_x|` / scale.
    pub bem_velocity: f64,
    /// Boundary-integral `|Ω_x|/ω`.
    pub bem_rotation: f64,
    /// RFT `|V_x|` / scale (free space).
    pub rft_velocity: f64,
    /// RFT `|Ω_x|/ω`.
    pub rft_rotation: f64,
    /// The paper's CFD values, where it gives numbers (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper: Option<(f64, f64)>,
    /// Unknowns.
    pub unknowns: usize,
    /// Seconds.
    pub seconds: f64,
}

/// The validation cases: preset and whether in its channel.
pub const CASES: [(&str, bool); 9] = [
    ("e-coli-minicell-cfd", true),
    ("e-coli-minicell-cfd", false),
    ("base-case", true),
    ("base-case", false),
    ("robot-tail-1", true),
    ("robot-tail-1", false),
    ("robot-tail-2", true),
    ("robot-tail-3", true),
    ("robot-tail-4", true),
];

/// The validation cases to run: every one of [`CASES`], or with `quick`
/// those that take seconds — all but the robots in their sealed tube
/// (~30,000 unknowns, 15–20 s each on 2 cores), whose speeds `heliswim
/// validate --robots` gives with error bars.
pub fn cases(quick: bool) -> Vec<(&'static str, bool)> {
    CASES
        .iter()
        .copied()
        .filter(|&(name, in_channel)| !(quick && in_channel && name.starts_with("robot")))
        .collect()
}

/// Run the given `(preset, in its channel)` cases ([`cases`]) with each
/// preset's mesh refined by `refine` (1: the preset's own mesh; the robots'
/// presets ask 1.5× the default panels); `progress(i, n, name)` is called
/// before each case.
pub fn run_cases(
    cases: &[(&str, bool)],
    refine: f64,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Vec<ValidationRow>> {
    let mut rows = Vec::new();
    for (i, (name, in_channel)) in cases.iter().enumerate() {
        progress(i, cases.len(), name);
        let preset = presets::get(name)?;
        let mut problem = Problem::from_config(&preset.config, None)?;
        problem.mesh.refine *= refine;
        if !in_channel {
            problem.channel = None;
        }
        let domain = match &problem.channel {
            Some(c) => format!(
                "channel {} × {} ({} ends)",
                tidy(c.diameter),
                tidy(c.length),
                if c.capped { "sealed" } else { "open" }
            ),
            None => "unbounded".to_string(),
        };
        let bem = problem.bem_model()?;
        let a = period_average(&bem, &problem.actuation, &problem.dofs, 32)?;
        let r = period_average(&problem.rft_model()?, &problem.actuation, &problem.dofs, 32)?;
        let robot = name.starts_with("robot");
        let (scale, label) = if robot {
            (
                problem.swimmer.tail()?.wavelength * problem.frequency,
                "λ f",
            )
        } else {
            (
                problem.swimmer.body.axial_length() * problem.frequency,
                "D f",
            )
        };
        let omega = 2.0 * PI * problem.frequency;
        rows.push(ValidationRow {
            case: name.to_string(),
            domain,
            velocity_scale: label.to_string(),
            bem_velocity: a.velocity.x.abs() / scale,
            bem_rotation: a.angular_velocity.x.abs() / omega,
            rft_velocity: r.velocity.x.abs() / scale,
            rft_rotation: r.angular_velocity.x.abs() / omega,
            paper: if *in_channel {
                preset.cfd.map(|c| (c.velocity, c.rotation))
            } else {
                None
            },
            unknowns: bem.unknowns,
            seconds: bem.seconds,
        });
    }
    Ok(rows)
}

/// Round to 9 significant digits for display (0.35000000000000003 → 0.35).
fn tidy(x: f64) -> String {
    format!("{}", format!("{x:.9e}").parse::<f64>().unwrap_or(x))
}

/// One row of the boundary-integral refinement study: an isolated body's
/// diagonal resistances against the exact formulas (sphere: Stokes;
/// spheroid: Oberbeck/Edwardes, [`crate::hydro::body::body_resistance`]).
#[derive(Debug, Clone, Serialize)]
pub struct RefinementRow {
    /// `sphere`, `spheroid 2:1`, `spheroid 5:1`.
    pub body: String,
    /// Panel spacing / equatorial diameter.
    pub spacing: f64,
    /// Unknowns, `3 × panels`.
    pub unknowns: usize,
    /// Relative errors of `F_x`, `F_y` (translation) and `T_x`, `T_y` (rotation).
    pub errors: [f64; 4],
    /// Seconds of the solve.
    pub seconds: f64,
}

/// The refinement study: sphere and prolate spheroids (2:1, 5:1) of unit
/// diameter at spacings 0.2, 0.1 (the default) and 0.05; `progress(i, n)`
/// before each case. Solved by the mixed-precision dense solve
/// ([`crate::hydro::bem::mixed::solve_dense`]: residual 1e-12, else the
/// double-precision LU): the double-precision LU's errors to every printed
/// digit (compared on all nine rows), in less time
/// (`docs/validation/paper.md`).
pub fn refinement(progress: &mut dyn FnMut(usize, usize)) -> Result<Vec<RefinementRow>> {
    use crate::geometry::Body;
    let bodies = [
        ("sphere", Body::sphere(1.0)?),
        ("spheroid 2:1", Body::spheroid(2.0, 1.0)?),
        ("spheroid 5:1", Body::spheroid(5.0, 1.0)?),
    ];
    let spacings = [0.2, 0.1, 0.05];
    let mut rows = Vec::new();
    for (b, (name, body)) in bodies.iter().enumerate() {
        for (k, &h) in spacings.iter().enumerate() {
            progress(3 * b + k, 9);
            let t = std::time::Instant::now();
            let s = crate::hydro::bem::Surface::new(
                crate::hydro::bem::Role::Body,
                crate::geometry::mesh::body_surface(body, h),
            );
            let solved = crate::hydro::bem::resistance_solved(
                &crate::hydro::bem::Oseen,
                &[&s],
                &[0],
                1.0,
                crate::hydro::bem::fast::Solver::Mixed,
                &Default::default(),
            )?;
            let (r, unknowns) = (solved.matrix, solved.unknowns);
            let ex = crate::hydro::body::body_resistance(body, 1.0)?;
            let e = |i: usize, exact: f64| (r[(i, i)] - exact).abs() / exact;
            rows.push(RefinementRow {
                body: name.to_string(),
                spacing: h,
                unknowns,
                errors: [
                    e(0, ex.translation.x),
                    e(1, ex.translation.y),
                    e(3, ex.rotation.x),
                    e(4, ex.rotation.y),
                ],
                seconds: t.elapsed().as_secs_f64(),
            });
        }
    }
    Ok(rows)
}
