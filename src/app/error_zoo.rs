//! `heliswim validate --error-bars`: the error bars of
//! [`super::error_bars`] against exact or independent answers.
//!
//! Each case is solved twice: with `--estimate-error` at its requested mesh
//! (is the estimate honest?) and with `--tol 1e-3` (is the tolerance met?).
//! For each, the case's checked quantities give an estimated and an actual
//! relative error (the norm of the estimated / actual error of the checked
//! entries over the norm of the reference); the row reports the largest
//! over the case's quantities. The bars: actual ≤ 2 × estimate
//! (never overconfident by more) and estimate ≤ 10 × actual (not uselessly
//! pessimistic); with `--tol`, actual ≤ tol.
//!
//! References: the sphere's and prolate spheroids' exact resistances
//! (Stokes; Oberbeck and Edwardes via [`crate::hydro::body::body_resistance`]),
//! the sphere beside a plane wall (Brenner 1961, Goldman, Cox & Brenner
//! 1967, O'Neill 1964 via [`crate::hydro::exact::sphere_wall`]), and the
//! base case's HI coefficients of Table VI and its flow field at five
//! points at the requested mesh against solves at three times its
//! refinement (an independent, finer
//! discretisation: its own error, ~1e-4 by the sequence's order, is below
//! the bars' resolution).

use super::bem::Part;
use super::error_bars::{self, ErrorControl};
use super::hi::HiRequest;
use super::{BemOverrides, Loaded, Progress};
use crate::analysis::refinement::{Refined, quantities};
use crate::config::ShapeName;
use crate::error::{Error, Result};
use serde::Serialize;

/// The tolerance of the zoo's `--tol` runs.
pub const ZOO_TOL: f64 = 1e-3;

/// The tighter tolerance of the resistance cases' second `--tol` run.
pub const ZOO_TIGHT_TOL: f64 = 1e-4;

/// The tolerance of the HI case's `--tol` run (see there).
pub const HI_TOL: f64 = 1e-2;

/// The tolerance of the sealed-tube cases' `--tol` runs (here and in
/// `validate --close-approach`).
pub const TUBE_TOL: f64 = 3e-3;

/// Wall normals of the close-approach rows: across the sphere's mesh axis
/// (its equator faces the wall) and along it (a pole does).
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const X: [f64; 3] = [1.0, 0.0, 0.0];

fn axis_name(n: [f64; 3]) -> &'static str {
    if n == X { "x" } else { "z" }
}

/// A unit-diameter sphere (viscosity 1) `gap` radii from a plane wall of
/// normal `normal`, and the check of its drag normal to the wall against
/// Brenner's series ([`crate::hydro::exact::brenner`]).
pub fn sphere_at_wall(gap: f64, normal: [f64; 3]) -> Result<(Loaded, Vec<Check>)> {
    let mut l = body_case(1.0)?;
    l.config.fluid.viscosity = 1.0;
    l.config.tail = None;
    l.config.actuation = None;
    l.config.wall = Some(crate::hydro::bem::swimmer::WallSpec {
        normal,
        distance: 0.5 * (1.0 + gap),
    });
    l.source = format!("sphere {gap} radii from a wall");
    let k = if normal == X { 0 } else { 2 };
    let exact = 6.0 * std::f64::consts::PI * 0.5 * crate::hydro::exact::brenner(1.0 + gap);
    Ok((
        l,
        vec![Check {
            name: "normal translation",
            key: "matrix",
            entries: vec![7 * k],
            reference: vec![exact],
        }],
    ))
}

/// A unit-diameter sphere (viscosity 1) on the axis of a sealed tube of
/// radius `0.5/lambda`, 20 diameters long, and the check of its axial drag
/// against the axisymmetric solver ([`crate::hydro::revolution::tube`],
/// converged: its resolution refined twice).
pub fn sphere_in_sealed_tube(lambda: f64) -> Result<(Loaded, Vec<Check>)> {
    let mut l = body_case(1.0)?;
    l.config.fluid.viscosity = 1.0;
    l.config.tail = None;
    l.config.actuation = None;
    let r = 0.5 / lambda;
    l.config.channel = Some(crate::hydro::bem::swimmer::ChannelSpec {
        diameter: 2.0 * r,
        length: 20.0,
        center: Some(0.0),
        offset: [0.0, 0.0],
        capped: true,
    });
    l.source = format!("sphere in a sealed tube, a/R = {lambda}");
    let body = crate::geometry::Body::sphere(1.0)?;
    let exact = crate::hydro::revolution::tube::sealed_tube(
        &body,
        r,
        20.0,
        1.0,
        &crate::hydro::revolution::Resolution::default().refined(2),
    )?;
    Ok((
        l,
        vec![Check {
            name: "axial translation",
            key: "matrix",
            entries: vec![0],
            reference: vec![exact.axial_translation],
        }],
    ))
}

/// Never overconfident by more than this (actual / estimate).
pub const MAX_OVERCONFIDENCE: f64 = 2.0;

/// Never more pessimistic than this (estimate / actual).
pub const MAX_PESSIMISM: f64 = 10.0;

/// One checked quantity: entries of a reported quantity and their reference.
pub struct Check {
    /// What it is.
    pub name: &'static str,
    /// The report's key.
    pub key: &'static str,
    /// Row-major indices into the quantity.
    pub entries: Vec<usize>,
    /// The reference values of the entries.
    pub reference: Vec<f64>,
}

/// One row of the zoo.
#[derive(Debug, Clone, Serialize)]
pub struct ZooRow {
    /// The case.
    pub case: String,
    /// What its reference is.
    pub reference: &'static str,
    /// `estimate` (at the requested mesh) or `tol 1e-3`.
    pub goal: String,
    /// The finest mesh solved (the reported answer's).
    pub mesh_refine: f64,
    /// Its unknowns.
    pub unknowns: usize,
    /// The largest estimated relative error over the checked quantities.
    pub estimate: f64,
    /// The largest actual relative error.
    pub actual: f64,
    /// The quantity with the largest actual error.
    pub worst: &'static str,
    /// `actual / estimate`.
    pub ratio: f64,
    /// Within both bars (and, with a tolerance, actual ≤ tol).
    pub pass: bool,
    /// Solves of the sequence.
    pub solves: usize,
    /// Seconds of the sequence.
    pub seconds: f64,
}

/// The zoo's table.
#[derive(Debug, Clone, Serialize)]
pub struct ZooReport {
    /// The rows.
    pub rows: Vec<ZooRow>,
    /// The tolerance of the `--tol` rows.
    pub tol: f64,
    /// The bars.
    pub max_overconfidence: f64,
    /// The bars.
    pub max_pessimism: f64,
}

impl ZooReport {
    /// Markdown table.
    pub fn human(&self) -> String {
        use std::fmt::Write as _;
        let mut s = format!(
            "Error bars against exact or independent answers (bars: actual ≤ {} × estimate, estimate ≤ {} × actual; with --tol, actual ≤ tol)\n\n| case | reference | goal | mesh | unknowns | estimate | actual | actual/estimate | pass | solves | seconds |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
            self.max_overconfidence, self.max_pessimism
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4} | {} | {:.2e} | {:.2e} ({}) | {:.2} | {} | {} | {:.1} |",
                r.case,
                r.reference,
                r.goal,
                r.mesh_refine,
                r.unknowns,
                r.estimate,
                r.actual,
                r.worst,
                r.ratio,
                if r.pass { "yes" } else { "NO" },
                r.solves,
                r.seconds
            );
        }
        s
    }
}

fn row<T: Serialize>(
    case: &str,
    reference: &'static str,
    r: &Refined<T>,
    checks: &[Check],
) -> Result<ZooRow> {
    let answer = serde_json::to_value(&r.answer).map_err(|e| Error::Output(e.to_string()))?;
    let (mut estimate, mut actual, mut worst) = (0.0_f64, 0.0_f64, checks[0].name);
    for c in checks {
        let q = &quantities(&answer, &[c.key])?[0];
        let e = &quantities(&r.error_estimate, &[c.key])?[0];
        let scale = c.reference.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (mut de, mut da) = (0.0, 0.0);
        for (&i, want) in c.entries.iter().zip(&c.reference) {
            de += e.values[i] * e.values[i];
            da += (q.values[i] - want).powi(2);
        }
        let (de, da) = (de.sqrt() / scale, da.sqrt() / scale);
        estimate = estimate.max(de);
        if da > actual {
            actual = da;
            worst = c.name;
        }
    }
    let ratio = actual / estimate;
    let honest = (1.0 / MAX_PESSIMISM..=MAX_OVERCONFIDENCE).contains(&ratio);
    let met = r.tol.is_none_or(|t| actual <= t);
    let last = r.solves.last().expect("three solves at least");
    Ok(ZooRow {
        case: case.to_string(),
        reference,
        goal: r.tol.map_or("estimate".into(), |t| format!("tol {t:e}")),
        mesh_refine: last.mesh_refine,
        unknowns: last.unknowns,
        estimate,
        actual,
        worst,
        ratio,
        pass: honest && met,
        solves: r.solves.len(),
        seconds: r.solves.iter().map(|s| s.seconds).sum(),
    })
}

fn base_case() -> Result<Loaded> {
    super::load(
        &super::Source::Preset("base-case".into()),
        &Default::default(),
    )
}

/// The base case's body made a sphere or a prolate spheroid of aspect
/// `aspect`, in free space.
fn body_case(aspect: f64) -> Result<Loaded> {
    let mut l = base_case()?;
    l.config.channel = None;
    if aspect != 1.0 {
        l.config.body.shape = ShapeName::Spheroid;
        l.config.body.length = Some(aspect);
    }
    l.source = format!("base case body, aspect {aspect}");
    Ok(l)
}

/// Diagonal checks of a 6×6 body matrix.
fn diagonal(translation: [f64; 3], rotation: [f64; 3]) -> Vec<Check> {
    vec![
        Check {
            name: "translation",
            key: "matrix",
            entries: vec![0, 7, 14],
            reference: translation.to_vec(),
        },
        Check {
            name: "rotation",
            key: "matrix",
            entries: vec![21, 28, 35],
            reference: rotation.to_vec(),
        },
    ]
}

/// The zoo's flow row: the base case's flow at five points in the fluid
/// (0.8 to 3.5 body diameters from the body centre) against a mesh ×3
/// solve.
fn flow_row(o: &BemOverrides, estimate: &ErrorControl, progress: &dyn Progress) -> Result<ZooRow> {
    let o = *o;
    let l = base_case()?;
    let points = vec![
        [0.0, 1.5, 0.0],
        [2.0, 0.8, 0.0],
        [-1.0, 0.0, 1.2],
        [3.5, 0.0, 0.6],
        [1.0, 2.0, 2.0],
    ];
    let req = super::flow::FlowRequest {
        points: points.clone(),
        ..Default::default()
    };
    let fine = super::flow::flow(
        &l,
        &super::flow::FlowRequest {
            overrides: BemOverrides {
                mesh: Some(3.0),
                ..o
            },
            ..req.clone()
        },
        progress,
    )?;
    let reference: Vec<f64> = fine
        .velocity
        .iter()
        .map(|v| v.ok_or_else(|| Error::Output("a zoo flow point lies inside a part".into())))
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .flatten()
        .collect();
    let checks = [Check {
        name: "velocity",
        key: "velocity",
        entries: (0..reference.len()).collect(),
        reference,
    }];
    let r = error_bars::flow(&l, &req, estimate, progress)?;
    row(
        "base case flow at 5 points, channel",
        "mesh ×3 solve",
        &r,
        &checks,
    )
}

/// Which of the zoo's rows to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZooRows {
    /// The resistance cases at the requested meshes (15 rows, ~10 s): the
    /// sphere, the spheroids, the sphere beside a wall, the close gaps'
    /// estimates (`validate --error-bars --quick`).
    Quick,
    /// The rows only the whole zoo has (8): the closest gap's `--tol`
    /// runs and its other wall normal, the sphere in a sealed tube, the
    /// base case's flow and HI coefficients against mesh ×3 solves.
    Fine,
    /// Both (23 rows, `validate --error-bars`).
    All,
}

/// Run the zoo's `which` rows, in the whole zoo's order.
pub fn error_zoo(which: ZooRows, progress: &dyn Progress) -> Result<ZooReport> {
    let (quick_rows, fine_rows) = (which != ZooRows::Fine, which != ZooRows::Quick);
    let mut rows = Vec::new();
    let tol = |t| ErrorControl {
        tol: Some(t),
        estimate_error: false,
    };
    let estimate = ErrorControl {
        tol: None,
        estimate_error: true,
    };
    // 1e-4 makes the resistance cases refine (their errors at the
    // requested mesh are 2e-5 … 3e-4).
    let goals = [estimate, tol(ZOO_TOL), tol(ZOO_TIGHT_TOL)];
    let o = BemOverrides::default();
    for (name, aspect) in quick_rows
        .then_some([
            ("sphere", 1.0),
            ("prolate spheroid 2:1", 2.0),
            ("prolate spheroid 5:1", 5.0),
        ])
        .into_iter()
        .flatten()
    {
        let l = body_case(aspect)?;
        let p = super::problem(&l.config)?;
        let exact = crate::hydro::body::body_resistance(&p.swimmer.body, p.viscosity)?;
        let checks = diagonal(exact.translation.into(), exact.rotation.into());
        for g in &goals {
            let r = error_bars::resistance(&l, &o, Part::Body, 0.0, g, progress)?;
            rows.push(row(
                name,
                "exact (Stokes; Oberbeck, Edwardes)",
                &r,
                &checks,
            )?);
        }
    }
    if quick_rows {
        let l = super::load(
            &super::Source::Preset("base-case-near-wall".into()),
            &Default::default(),
        )?;
        let p = super::problem(&l.config)?;
        let a = 0.5 * p.swimmer.body.equatorial_diameter();
        let h = p.wall.map(|w| w.distance).unwrap_or(f64::NAN) / a;
        let e = crate::hydro::exact::sphere_wall(h)
            .ok_or_else(|| Error::input("wall.distance", "the sphere touches the wall"))?;
        let mu = p.viscosity;
        let checks = diagonal(
            [
                e.parallel * mu * a,
                e.parallel * mu * a,
                e.perpendicular * mu * a,
            ],
            [
                e.rotation * mu * a.powi(3),
                e.rotation * mu * a.powi(3),
                e.spin * mu * a.powi(3),
            ],
        );
        for g in &goals {
            let r = error_bars::resistance(&l, &o, Part::Body, 0.0, g, progress)?;
            rows.push(row(
                &format!("sphere beside a wall, h/a = {h}"),
                "exact (Brenner; Goldman, Cox & Brenner; O'Neill)",
                &r,
                &checks,
            )?);
        }
    }
    // Close approach: a sphere at gaps 0.1, 0.03 and 0.01 of its radius
    // from a plane wall (its mesh cut toward the gap), the drag normal to
    // the wall against Brenner's series; the error estimate at the
    // requested mesh for each, `--tol 1e-3` at the closest (slow tier).
    for (gap, normal) in [(0.1, Z), (0.03, Z), (0.01, Z), (0.01, X)] {
        // The estimate normal to the wall is a quick row, the other
        // normal's and the closest gap's `--tol` run are fine rows.
        let estimate_row = if normal == Z { quick_rows } else { fine_rows };
        let goals: Vec<ErrorControl> = [
            (estimate_row, estimate),
            (fine_rows && gap <= 0.01, tol(ZOO_TOL)),
        ]
        .into_iter()
        .filter_map(|(run, g)| run.then_some(g))
        .collect();
        if goals.is_empty() {
            continue;
        }
        let (l, checks) = sphere_at_wall(gap, normal)?;
        for g in &goals {
            let r = error_bars::resistance(&l, &o, Part::Body, 0.0, g, progress)?;
            rows.push(row(
                &format!("sphere {gap} a from a wall, normal {}", axis_name(normal)),
                "exact (Brenner 1961)",
                &r,
                &checks,
            )?);
        }
    }
    if fine_rows {
        // A sphere on the axis of a sealed tube, a/R = 0.5 (the paper's
        // robots fill half of theirs), 20 sphere diameters long: against
        // the axisymmetric solver's converged drag (an independent
        // discretisation; Haberman & Sayre's reflection formula is 1.3 %
        // low at this a/R).
        let (l, checks) = sphere_in_sealed_tube(0.5)?;
        for g in [estimate, tol(TUBE_TOL)] {
            let r = error_bars::resistance(&l, &o, Part::Body, 0.0, &g, progress)?;
            rows.push(row(
                "sphere in a sealed tube, a/R = 0.5",
                "axisymmetric solver",
                &r,
                &checks,
            )?);
        }
        rows.push(flow_row(&o, &estimate, progress)?);
        let l = base_case()?;
        let fine = super::hi::hi(
            &l,
            &HiRequest {
                overrides: BemOverrides {
                    mesh: Some(3.0),
                    ..o
                },
                quick: true,
                ..Default::default()
            },
            progress,
        )?;
        let c = |name, key, v: f64| Check {
            name,
            key,
            entries: vec![0],
            reference: vec![v],
        };
        let h = &fine.main.hi;
        let checks = [
            c("Υ_T,x", "upsilon_t_x", h.upsilon_t_x),
            c("Υ_T,yz", "upsilon_t_lateral", h.upsilon_t_lateral),
            c("Υ_R,x", "upsilon_r_x", h.upsilon_r_x),
            c("φ", "phase_angle", h.phase_angle),
        ];
        // φ, the phase of the small lateral coefficient, has a relative
        // error of ~3e-2 at the requested mesh: 1e-3 would need ~5× the
        // refinement (70,000 unknowns, ~15 GB); the HI row asks 1e-2.
        let hi_goals = [estimate, tol(HI_TOL)];
        for g in &hi_goals {
            let r = error_bars::hi(
                &l,
                &HiRequest {
                    quick: true,
                    ..Default::default()
                },
                g,
                progress,
            )?;
            rows.push(row(
                "base case HI coefficients (Table VI), channel",
                "mesh ×3 solve",
                &r,
                &checks,
            )?);
        }
    }
    Ok(ZooReport {
        rows,
        tol: ZOO_TOL,
        max_overconfidence: MAX_OVERCONFIDENCE,
        max_pessimism: MAX_PESSIMISM,
    })
}
