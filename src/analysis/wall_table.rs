//! Building the wall table ([`crate::hydro::wall_table`]): the grid, the
//! admissible nodes, the boundary-integral solves as a journaled sweep
//! (shards, resume), the held-out error estimate, and the fingerprint of
//! the swimmer and mesh a table belongs to.

use super::sweep::{self, CaseResult, Shard};
use crate::config::Config;
use crate::error::{Error, Result};
use crate::hydro::bem::stepping::Stepper;
use crate::hydro::bem::swimmer::WallSpec;
use crate::hydro::wall_table::{ENTRIES, TableGrid, WallTable, node_configuration};
use crate::hydro::{GrandResistance, Hydrodynamics, Matrix12};
use crate::problem::Problem;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The grid and error-estimate settings of a build (one source: the CLI
/// flags and the Python keywords derive from [`TableSettings::default`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableSettings {
    /// Heights `n_h`, uniform in `ln(h − h_ref)` from the closest
    /// admissible height to the top.
    pub heights: usize,
    /// Top height of the body centre (length); default `h_ref` plus
    /// [`TOP_LENGTHS`] swimmer lengths.
    pub top: Option<f64>,
    /// Largest pitch `|θ|` (rad).
    pub pitch_max: f64,
    /// Pitches `n_θ` over `[−pitch_max, pitch_max]` (odd: `θ = 0` is a node).
    pub pitches: usize,
    /// Rolls `n_χ` over one turn.
    pub rolls: usize,
    /// Held-out points for the error estimate.
    pub held_out: usize,
    /// Seed of the held-out points.
    pub seed: u64,
}

impl Default for TableSettings {
    /// 16 heights × 9 pitches over ±0.35 rad × 16 rolls, 24 held-out points:
    /// the base case's interpolated velocities within the 0.5 %
    /// (see the README's wall-table section for the measured estimate).
    fn default() -> Self {
        TableSettings {
            heights: 16,
            top: None,
            pitch_max: 0.35,
            pitches: 9,
            rolls: 16,
            held_out: 24,
            seed: 2026,
        }
    }
}

impl TableSettings {
    /// Check the counts and ranges (names the flag).
    pub fn check(&self) -> Result<()> {
        let count = |flag: &str, v: usize, lo: usize, hi: usize| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(Error::input(
                    flag,
                    format!("must be from {lo} to {hi} (got {v})"),
                ))
            }
        };
        count("--heights", self.heights, 5, 200)?;
        count("--pitches", self.pitches, 5, 201)?;
        count("--rolls", self.rolls, 3, 256)?;
        count("--held-out", self.held_out, 0, 10_000)?;
        if !(self.pitch_max > 0.0 && self.pitch_max <= 1.2) {
            return Err(Error::input(
                "--pitch-max",
                format!(
                    "must be in (0, 1.2] rad (got {})",
                    crate::error::num(self.pitch_max)
                ),
            ));
        }
        if let Some(t) = self.top {
            crate::error::positive("--top", t)?;
        }
        Ok(())
    }
}

/// The default top height in swimmer lengths above `h_ref`. The wall's
/// effect on the force-free speed decays like `1/h²` far from it (base case,
/// boundary integral, measured: 0.56 % at 6.8 D, 0.17 % at 13.6 D, 0.045 %
/// at 27.2 D, 0.012 % at 54.4 D); at 12 lengths (37 D for the base case) it
/// is ~0.03 %, the size of the table's own interpolation error, so a
/// swimmer above the top has escaped the wall to the table's accuracy.
pub const TOP_LENGTHS: f64 = 12.0;

/// What a table depends on: the body, the tail and the mesh (not the
/// fluid's viscosity, which scales `R`; not the actuation, DOFs or wall
/// placement). The JSON and its fingerprint.
pub fn swimmer_signature(config: &Config) -> (serde_json::Value, String) {
    let v = serde_json::json!({
        "body": config.body,
        "tail": config.tail,
        "mesh": config.mesh.unwrap_or_default(),
    });
    let fp = sweep::fingerprint(&v.to_string());
    (v, fp)
}

/// Names the first differing key of two signatures (`tail.amplitude: table
/// 0.1, config 0.12`).
pub fn difference(table: &serde_json::Value, config: &serde_json::Value) -> String {
    fn walk(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> Option<String> {
        match (a, b) {
            (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
                let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
                keys.into_iter().find_map(|k| {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    let n = serde_json::Value::Null;
                    walk(x.get(k).unwrap_or(&n), y.get(k).unwrap_or(&n), &p)
                })
            }
            _ if a == b => None,
            _ => Some(format!("{path}: table {a}, config {b}")),
        }
    }
    walk(table, config, "").unwrap_or_else(|| "the fingerprints differ".into())
}

/// One task of a build: a node or a held-out point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Task {
    /// Height `h` (length).
    pub height: f64,
    /// Pitch `θ` (rad).
    pub pitch: f64,
    /// Roll `χ` (rad).
    pub roll: f64,
    /// `(i, j, k)` for a node, `None` for a held-out point.
    #[serde(skip)]
    pub node: Option<(usize, usize, usize)>,
}

/// The plan of a build: grid, admissible nodes, held-out points, cost.
#[derive(Debug, Clone, Serialize)]
pub struct TablePlan {
    /// Settings.
    pub settings: TableSettings,
    /// Heights (length).
    pub heights: Vec<f64>,
    /// Pitches (rad).
    pub pitches: Vec<f64>,
    /// Rolls.
    pub rolls: usize,
    /// `h_ref` (length): the swimmer's radial reach (body or tail).
    pub height_reference: f64,
    /// Admissible `(height, pitch)` pairs, row-major.
    pub admissible: Vec<bool>,
    /// Tasks: the admissible nodes (height, pitch, roll order), then the held-out points.
    pub tasks: Vec<Task>,
    /// Of which nodes.
    pub node_tasks: usize,
    /// Unknowns of each solve.
    pub unknowns: usize,
    /// Memory of one solve (bytes).
    pub memory_bytes: u64,
    /// Distance of the canonical wall below the lab origin during the build.
    #[serde(skip)]
    pub distance: f64,
    /// The swimmer signature and fingerprint.
    pub fingerprint: String,
    /// The signature (JSON).
    pub swimmer: serde_json::Value,
    /// The journal signature (fingerprint, settings, grid).
    pub signature: String,
}

fn stepper(p: &Problem, distance: f64) -> Result<Stepper> {
    let wall = WallSpec {
        normal: [0.0, 0.0, 1.0],
        distance,
    };
    Stepper::with(&p.swimmer, p.viscosity, &p.mesh, None, Some(&wall))
}

/// Plan a build for the problem's swimmer and mesh: the lowest admissible
/// height at `θ = 0`, the grid, which `(h, θ)` clear the wall at every roll
/// (and at the rolls halfway between), and the held-out points (uniformly
/// random in the grid's coordinates, where the table will serve them).
pub fn plan(config: &Config, p: &Problem, s: &TableSettings) -> Result<TablePlan> {
    s.check()?;
    let sw = &p.swimmer;
    let href = sw.radial_reach();
    let (x0, x1) = sw.axial_extent();
    let top = s.top.unwrap_or(href + TOP_LENGTHS * (x1 - x0));
    if top <= href {
        return Err(Error::input(
            "--top",
            format!("must be above the swimmer's reach {href:.4e}"),
        ));
    }
    let st = stepper(p, top)?;
    let fine_rolls = 2 * s.rolls;
    let clears = |h: f64, theta: f64| {
        (0..fine_rolls).all(|k| {
            let chi = 2.0 * std::f64::consts::PI * k as f64 / fine_rolls as f64;
            st.admissible(&node_configuration(h, theta, chi, top))
        })
    };
    if !clears(top, 0.0) {
        return Err(Error::input(
            "--top",
            format!("{top:.4e}: the swimmer does not clear the wall there"),
        ));
    }
    // Bisection for the lowest height clear at θ = 0 (to 1e-6 of the span).
    let (mut lo, mut hi) = (href, top);
    while hi - lo > 1e-6 * (top - href) {
        let mid = 0.5 * (lo + hi);
        if clears(mid, 0.0) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // A margin of 1 % of the gap, so that rounding never puts node 0 inside.
    let lowest = hi + 0.01 * (hi - href);
    if lowest >= top {
        return Err(Error::input(
            "--top",
            "is below the closest admissible height",
        ));
    }
    let grid = TableGrid::new(
        href,
        lowest,
        top,
        s.heights,
        s.pitch_max,
        s.pitches,
        s.rolls,
    );
    let (nh, nt) = (grid.heights.len(), grid.pitches.len());
    let mut admissible = vec![false; nh * nt];
    for i in 0..nh {
        for j in 0..nt {
            admissible[i * nt + j] = clears(grid.heights[i], grid.pitches[j]);
        }
    }
    let mut tasks = Vec::new();
    for i in 0..nh {
        for j in 0..nt {
            if admissible[i * nt + j] {
                for k in 0..s.rolls {
                    tasks.push(Task {
                        height: grid.heights[i],
                        pitch: grid.pitches[j],
                        roll: grid.roll(k),
                        node: Some((i, j, k)),
                    });
                }
            }
        }
    }
    let node_tasks = tasks.len();
    // Held-out points where a table with this mask serves (zeros stand in
    // for the values: only the mask decides).
    let mask = WallTable::new(
        grid.clone(),
        vec![0.0; grid.nodes() * ENTRIES],
        admissible.clone(),
        String::new(),
        serde_json::Value::Null,
    )?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(s.seed);
    let (u0, u1) = ((grid.heights[0] - href).ln(), (top - href).ln());
    let mut tries = 0usize;
    while tasks.len() - node_tasks < s.held_out && tries < 1000 * s.held_out.max(1) {
        tries += 1;
        let h = href + rng.random_range(u0..u1).exp();
        let theta = rng.random_range(-s.pitch_max..s.pitch_max);
        let chi = rng.random_range(0.0..2.0 * std::f64::consts::PI);
        if mask.interpolate(h, theta, chi).is_ok()
            && st.admissible(&node_configuration(h, theta, chi, top))
        {
            tasks.push(Task {
                height: h,
                pitch: theta,
                roll: chi,
                node: None,
            });
        }
    }
    if node_tasks == 0 {
        return Err(Error::input(
            "--pitch-max",
            "no (height, pitch) of the grid clears the wall",
        ));
    }
    let counts = crate::hydro::bem::swimmer::plan(sw, &p.mesh, None)?.panels;
    let rp = crate::hydro::bem::plan::ResourcePlan::stepping(counts, 1);
    let (swimmer, fingerprint) = swimmer_signature(config);
    let signature = sweep::fingerprint(
        &serde_json::json!({
            "fingerprint": fingerprint,
            "settings": s,
            "heights": grid.heights,
            "pitches": grid.pitches,
            "held_out": tasks[node_tasks..],
        })
        .to_string(),
    );
    Ok(TablePlan {
        settings: s.clone(),
        heights: grid.heights.clone(),
        pitches: grid.pitches.clone(),
        rolls: s.rolls,
        height_reference: href,
        admissible,
        tasks,
        node_tasks,
        unknowns: st.unknowns,
        memory_bytes: rp.memory_bytes,
        distance: top,
        fingerprint,
        swimmer,
        signature,
    })
}

/// `R_W/μ` at a task (row-major, 144 entries): one boundary-integral solve.
pub fn solve_task(p: &Problem, plan: &TablePlan, st: &Stepper, i: usize) -> Result<Vec<f64>> {
    let t = plan.tasks[i];
    let r = st.resistance(&node_configuration(
        t.height,
        t.pitch,
        t.roll,
        plan.distance,
    ))?;
    let v: Vec<f64> = (0..12)
        .flat_map(|a| (0..12).map(move |b| (a, b)))
        .map(|(a, b)| r.0[(a, b)] / p.viscosity)
        .collect();
    crate::error::all_finite("wall-table node resistance", &v)?;
    Ok(v)
}

/// Run the plan's tasks (or a shard's), journaling to `journal`.
pub fn run(
    p: &Problem,
    plan: &TablePlan,
    journal: Option<&Path>,
    shard: Option<Shard>,
    progress: &(dyn Fn() -> Result<()> + Sync),
) -> Result<BTreeMap<usize, CaseResult>> {
    let compute = |i: usize| -> Result<serde_json::Value> {
        // A stepper per task: meshing is ~1 % of a solve, and each task's
        // solve then owns its caches.
        let st = stepper(p, plan.distance)?;
        Ok(serde_json::json!(solve_task(p, plan, &st, i)?))
    };
    let label = |i: usize| {
        let t = plan.tasks[i];
        serde_json::json!([t.height, t.pitch, t.roll])
    };
    sweep::run_indexed(
        plan.tasks.len(),
        &plan.signature,
        journal,
        shard,
        None,
        &compute,
        &label,
        progress,
    )
}

/// Relative errors `[velocity, angular velocity]` of the motion `approx`
/// gives against `exact` (grand resistances, swimmer frame):
/// - a swimmer with a motor: of its force-free `U` and `Ω` (the problem's
///   actuation and DOFs), `|ΔU|/|U|` and `|ΔΩ|/|Ω|`;
/// - a rigid one ([`crate::swim::MotorLaw::Rigid`]: a magnetically turned
///   or passive swimmer, which swims only under loads): of its mobility,
///   [`mobility_errors`].
pub fn velocity_errors(p: &Problem, exact: &Matrix12, approx: &Matrix12) -> Result<[f64; 2]> {
    if p.actuation.law == crate::swim::MotorLaw::Rigid {
        return mobility_errors(p, exact, approx);
    }
    let e = crate::swim::solve(&GrandResistance(*exact), &p.actuation, &p.dofs)?;
    let a = crate::swim::solve(&GrandResistance(*approx), &p.actuation, &p.dofs)?;
    let rel = |x: nalgebra::Vector3<f64>, y: nalgebra::Vector3<f64>| {
        (x - y).norm() / x.norm().max(f64::MIN_POSITIVE)
    };
    Ok([
        rel(e.velocity, a.velocity),
        rel(e.angular_velocity, a.angular_velocity),
    ])
}

/// What [`velocity_errors`] measures for `p`'s swimmer, in words (the
/// table's `error_estimate.basis`).
pub fn error_basis(p: &Problem) -> &'static str {
    if p.actuation.law == crate::swim::MotorLaw::Rigid {
        "mobility: the motion under unit forces and torques, block by block"
    } else {
        "force-free velocities"
    }
}

/// Relative errors `[velocity, angular velocity]` of a rigid swimmer's
/// mobility: the motions `(U, Ω)` under a unit force along each axis and a
/// unit torque about each axis (on the body, about its centre; the
/// problem's DOFs, [`crate::swim::solve_loaded`]) form the four 3×3 blocks
/// `M_UF, M_UT, M_ΩF, M_ΩT`; the velocity error is the larger of
/// `‖ΔM_UF‖/‖M_UF‖` and `‖ΔM_UT‖/‖M_UT‖` (Frobenius norms; each block in
/// one unit, whatever the config's), the angular one likewise with the `Ω`
/// blocks. A magnet's torque and a weight are such loads, so these bound
/// the error of the motion under any of them relative to its block's size.
pub fn mobility_errors(p: &Problem, exact: &Matrix12, approx: &Matrix12) -> Result<[f64; 2]> {
    // blocks[i][k]: rows of U (i = 0) or Ω (i = 1) under the unit loads
    // of kind k (0: forces, 1: torques), of the exact and approximate
    // resistance.
    let responses = |r: &Matrix12| -> Result<[[nalgebra::Matrix3<f64>; 2]; 2]> {
        let mut b = [[nalgebra::Matrix3::zeros(); 2]; 2];
        for j in 0..6 {
            let mut loads = crate::swim::Loads::NONE;
            loads.body[j] = 1.0;
            let s = crate::swim::solve_loaded(&GrandResistance(*r), &p.actuation, &p.dofs, &loads)?;
            b[0][j / 3].set_column(j % 3, &s.velocity);
            b[1][j / 3].set_column(j % 3, &s.angular_velocity);
        }
        Ok(b)
    };
    let (e, a) = (responses(exact)?, responses(approx)?);
    let mut out = [0.0f64; 2];
    for (i, o) in out.iter_mut().enumerate() {
        for k in 0..2 {
            let n = e[i][k].norm();
            if n > 0.0 {
                *o = o.max((e[i][k] - a[i][k]).norm() / n);
            }
        }
    }
    Ok(out)
}

/// The table from a complete set of task results: the nodes' matrices, the
/// held-out errors, and the metadata. A missing task is named.
pub fn assemble(
    p: &Problem,
    plan: &TablePlan,
    results: &BTreeMap<usize, CaseResult>,
) -> Result<(WallTable, crate::hydro::wall_table::file::HeldOut)> {
    let missing: Vec<usize> = (0..plan.tasks.len())
        .filter(|i| !results.contains_key(i))
        .collect();
    if !missing.is_empty() {
        return Err(Error::input(
            "merge",
            format!(
                "{} of {} solves missing (tasks {}…)",
                missing.len(),
                plan.tasks.len(),
                missing
                    .iter()
                    .take(8)
                    .map(|i| i.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    let matrix = |i: usize| -> Result<Vec<f64>> {
        match &results[&i] {
            Ok(v) => {
                let m: Vec<f64> = serde_json::from_value(v.clone())
                    .map_err(|e| Error::input("merge", format!("task {i}: {e}")))?;
                if m.len() != ENTRIES {
                    return Err(Error::input(
                        "merge",
                        format!("task {i}: {} entries, expected {ENTRIES}", m.len()),
                    ));
                }
                Ok(m)
            }
            Err(msg) => Err(Error::NoConvergence(format!(
                "the solve at h = {:.4e}, θ = {:.4e}, χ = {:.4e} failed: {msg}",
                plan.tasks[i].height, plan.tasks[i].pitch, plan.tasks[i].roll
            ))),
        }
    };
    let grid = TableGrid {
        height_reference: plan.height_reference,
        heights: plan.heights.clone(),
        pitches: plan.pitches.clone(),
        rolls: plan.rolls,
    };
    let mut values = vec![f64::NAN; grid.nodes() * ENTRIES];
    for (i, t) in plan.tasks[..plan.node_tasks].iter().enumerate() {
        let (a, b, c) = t.node.expect("node task");
        let s = grid.index(a, b, c) * ENTRIES;
        values[s..s + ENTRIES].copy_from_slice(&matrix(i)?);
    }
    let mut table = WallTable::new(
        grid,
        values,
        plan.admissible.clone(),
        plan.fingerprint.clone(),
        serde_json::Value::Null,
    )?;
    let mut held_out = Vec::new();
    let (mut worst_u, mut worst_w) = (0.0f64, 0.0f64);
    for i in plan.node_tasks..plan.tasks.len() {
        let t = plan.tasks[i];
        let exact = Matrix12::from_row_slice(&matrix(i)?) * p.viscosity;
        let approx = table.interpolate(t.height, t.pitch, t.roll)? * p.viscosity;
        let e = velocity_errors(p, &exact, &approx)?;
        worst_u = worst_u.max(e[0]);
        worst_w = worst_w.max(e[1]);
        held_out.push(([t.height, t.pitch, t.roll], e));
    }
    table.metadata = serde_json::json!({
        "format": crate::hydro::wall_table::file::FORMAT,
        "format_version": crate::hydro::wall_table::file::FORMAT_VERSION,
        "heliswim_version": env!("CARGO_PKG_VERSION"),
        "fingerprint": plan.fingerprint,
        "swimmer": plan.swimmer,
        "height_reference": plan.height_reference,
        "settings": plan.settings,
        "solver": "boundary integral above a no-slip plane (Blake's kernel), time-stepping solve",
        "unknowns": plan.unknowns,
        "solves": plan.tasks.len(),
        "conventions": "resistance = R_W/μ in the wall frame (e1 the swimmer axis, e3 the part of the wall normal normal to it); ordering [body U, body Ω, tail U, tail Ω]; fluid wrench = −μ R·motion about the body centre; heights of the body centre above the wall; pitch θ > 0 turns the swimmer's +x (tail) end toward the wall; roll χ of the tail's y axis from e2, right-handed about e1",
        "error_estimate": {
            "velocity": worst_u,
            "angular_velocity": worst_w,
            "points": held_out.len(),
            "basis": error_basis(p),
            "actuation": format!("{:?}", p.actuation),
            "dofs": format!("{:?}", p.dofs),
        },
    });
    Ok((table, held_out))
}
