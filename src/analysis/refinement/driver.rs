//! The refinement driver: the meshes of an estimate, the estimate of
//! every quantity, and refinement toward a tolerance within the memory
//! limit.

use super::quantity::{Quantity, insert, relative_error, shaped};
use super::{RATIO, estimate};
use serde::Serialize;

/// What the refinement is asked for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Goal {
    /// The answer at the requested mesh and its error estimate (from the
    /// two coarser solves at `r/RATIO²` and `r/RATIO`).
    Estimate,
    /// Refine by [`RATIO`] from the requested mesh until every quantity's
    /// estimated relative error (the norm of its error over the norm of its
    /// value) is at most this tolerance.
    Tolerance(f64),
}

/// One solve of a refinement sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solve {
    /// Mesh refinement factor (`mesh.refine`).
    pub mesh_refine: f64,
    /// Unknowns of the boundary-integral system.
    pub unknowns: usize,
    /// Wall-clock seconds of this solve.
    pub seconds: f64,
}

/// The answer of one solve, as the driver needs it.
#[derive(Debug, Clone)]
pub struct Level<T> {
    /// The command's report at this mesh.
    pub report: T,
    /// Its reported quantities (see [`super::quantities`]).
    pub quantities: Vec<Quantity>,
    /// Unknowns of its solve.
    pub unknowns: usize,
}

/// A refinement sequence's result: the finest answer and its error bars.
#[derive(Debug, Clone, Serialize)]
pub struct Refined<T> {
    /// The finest answer (the command's report).
    #[serde(flatten)]
    pub answer: T,
    /// Absolute error of every reported quantity, with the report's keys
    /// and shapes.
    pub error_estimate: serde_json::Value,
    /// How each quantity's error was estimated (keyed like the report):
    /// `basis` and the observed `order`.
    pub error_basis: serde_json::Value,
    /// The largest estimated relative error over the quantities (norm of
    /// the error over norm of the value, per quantity).
    pub relative_error: f64,
    /// The quantity with that error.
    pub worst: String,
    /// Mesh refinement factors solved, coarsest first (ratio [`RATIO`]).
    pub mesh_refine: Vec<f64>,
    /// How the first three meshes were chosen, when not `r/RATIO²,
    /// r/RATIO, r` (see [`start`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sequence: Option<String>,
    /// The tolerance asked for (`None` with [`Goal::Estimate`]).
    pub tol: Option<f64>,
    /// Whether the tolerance was met (`None` with [`Goal::Estimate`]).
    pub converged: Option<bool>,
    /// Why the refinement stopped short of the tolerance, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
    /// Every solve, coarsest first.
    pub solves: Vec<Solve>,
    /// The quantities' keys in the report's order (the JSON objects above
    /// are keyed alphabetically).
    #[serde(skip)]
    pub keys: Vec<String>,
}

/// Most refinements past the requested mesh (`RATIO²⁰ ≈ 87`: 7,500 times
/// the unknowns; the memory limit stops long before).
pub const MAX_STEPS: usize = 20;

/// The smallest coarse-level ratio an estimate uses when the requested
/// mesh is too close to the coarsest admissible one for [`RATIO`]: below
/// it the differences between levels approach the solver's round-off and
/// the panel counts' rounding.
pub const MIN_RATIO: f64 = 1.1;

/// The three meshes an estimate at `base` starts from, coarsest first, and
/// a note when they are not `base/RATIO², base/RATIO, base`:
/// - `base/RATIO²` admissible (`≥ min_refine`): those three;
/// - else, if `base/MIN_RATIO² ≥ min_refine`: the ratio shrunk to
///   `√(base/min_refine)`, the coarsest at `min_refine`;
/// - else the sequence starts at `base` and goes up (`base`, `base·RATIO`,
///   `base·RATIO²`): the answer is then the finest, not the requested one.
pub fn start(base: f64, min_refine: f64) -> ([f64; 3], Option<String>) {
    if base / (RATIO * RATIO) >= min_refine {
        return ([base / (RATIO * RATIO), base / RATIO, base], None);
    }
    if base / (MIN_RATIO * MIN_RATIO) >= min_refine {
        // A hair above the limit, so that the validation's `≥` holds
        // after rounding.
        let rho = (base / min_refine).sqrt() * (1.0 - 1e-9);
        return (
            [base / (rho * rho), base / rho, base],
            Some(format!(
                "the requested mesh is within {RATIO}² of the coarsest admissible ({min_refine:.4}): coarse levels at ratio {rho:.4}"
            )),
        );
    }
    (
        [base, base * RATIO, base * RATIO * RATIO],
        Some(format!(
            "the requested mesh is within {MIN_RATIO}² of the coarsest admissible ({min_refine:.4}): the sequence starts there and goes finer; the answer is the finest mesh's"
        )),
    )
}

/// Refine from `base` (the requested `mesh.refine`) toward `goal`.
/// `min_refine` is the coarsest admissible mesh ([`start`]).
/// `solve(r)` solves at refinement factor `r`; `fits(r)` says whether a
/// solve at `r` fits in the memory limit (asked before every solve beyond
/// the first three; a tolerance out of reach stops at the finest mesh that
/// fits, `converged: false`). Each mesh is a new discretisation: the
/// coarser solves are reused as levels of the estimate, nothing else.
///
/// The estimate takes each level's panel size from its unknowns (`h ∝
/// N^{-1/2}`), not from `r`: the mesher rounds panel counts (six or seven
/// around a tail), so the sizes differ from the nominal ratio.
pub fn refine<T>(
    base: f64,
    min_refine: f64,
    goal: Goal,
    mut fits: impl FnMut(f64) -> crate::error::Result<bool>,
    mut solve: impl FnMut(f64) -> crate::error::Result<Level<T>>,
) -> crate::error::Result<Refined<T>> {
    let base = crate::error::positive("mesh.refine", base)?;
    let tol = match goal {
        Goal::Estimate => None,
        Goal::Tolerance(t) => {
            if !(t.is_finite() && t > 0.0 && t < 1.0) {
                return Err(crate::error::Error::input(
                    "--tol",
                    format!("a relative tolerance in (0, 1), got {t}"),
                ));
            }
            Some(t)
        }
    };
    let (first, note) = start(base, min_refine);
    let mut meshes = first.to_vec();
    let mut levels: Vec<Level<T>> = Vec::new();
    let mut solves = Vec::new();
    for &r in &first[1..] {
        if !fits(r)? {
            return Err(crate::error::Error::TooLarge(format!(
                "the error estimate's mesh refine {r:.4} does not fit in the memory limit or the fast solve's range (see --dry-run)"
            )));
        }
    }
    for &r in &meshes {
        let t = std::time::Instant::now();
        let l = solve(r)?;
        solves.push(Solve {
            mesh_refine: r,
            unknowns: l.unknowns,
            seconds: t.elapsed().as_secs_f64(),
        });
        levels.push(l);
    }
    let mut stopped = None;
    loop {
        let n = levels.len();
        let three = [&levels[n - 3], &levels[n - 2], &levels[n - 1]];
        let sizes = if three.iter().all(|l| l.unknowns > 0) {
            three.map(|l| (l.unknowns as f64).sqrt())
        } else {
            [meshes[n - 3], meshes[n - 2], meshes[n - 1]]
        };
        let (est, rel, worst) = estimate_levels(sizes, three)?;
        let done = match tol {
            None => true,
            Some(t) if rel <= t => true,
            Some(_) if n - 3 >= MAX_STEPS => {
                stopped = Some(format!(
                    "{MAX_STEPS} refinements past the first three meshes"
                ));
                true
            }
            Some(_) => {
                let next = meshes[n - 1] * RATIO;
                if fits(next)? {
                    let t = std::time::Instant::now();
                    let l = solve(next)?;
                    solves.push(Solve {
                        mesh_refine: next,
                        unknowns: l.unknowns,
                        seconds: t.elapsed().as_secs_f64(),
                    });
                    levels.push(l);
                    meshes.push(next);
                    false
                } else {
                    stopped = Some(format!(
                        "the next mesh (refine {next:.4}) does not fit in the memory limit or the fast solve's range (see --dry-run)"
                    ));
                    true
                }
            }
        };
        if done {
            let (error_estimate, error_basis) = est;
            let last = levels.pop().expect("three levels at least");
            let keys = last.quantities.iter().map(|q| q.key.clone()).collect();
            return Ok(Refined {
                keys,
                answer: last.report,
                error_estimate,
                error_basis,
                relative_error: rel,
                worst,
                mesh_refine: meshes,
                sequence: note,
                tol,
                converged: tol.map(|t| rel <= t),
                stopped,
                solves,
            });
        }
    }
}

type Estimates = (serde_json::Value, serde_json::Value);

/// Estimate every quantity of the finest of three levels; the JSON of the
/// errors and bases, the largest relative error and its quantity.
fn estimate_levels<T>(
    r: [f64; 3],
    l: [&Level<T>; 3],
) -> crate::error::Result<(Estimates, f64, String)> {
    let mut err = serde_json::Map::new();
    let mut basis = serde_json::Map::new();
    let (mut rel, mut worst) = (0.0_f64, String::new());
    for (i, q) in l[2].quantities.iter().enumerate() {
        fn same<'a, T>(x: &'a Level<T>, i: usize, q: &Quantity) -> Option<&'a Quantity> {
            x.quantities
                .get(i)
                .filter(|p| p.key == q.key && p.shape == q.shape)
        }
        let (Some(a), Some(b)) = (same(l[0], i, q), same(l[1], i, q)) else {
            return Err(crate::error::Error::Output(format!(
                "error estimate: `{}` changed its shape between meshes",
                q.key
            )));
        };
        if q.values
            .iter()
            .chain(&a.values)
            .chain(&b.values)
            .any(|x| x.is_infinite())
        {
            return Err(crate::error::Error::NonFinite(format!(
                "error estimate: `{}` is infinite on one of the meshes",
                q.key
            )));
        }
        // Entries missing (NaN: `null` in the report) on any mesh carry no
        // estimate; the others are estimated together.
        let keep: Vec<usize> = (0..q.values.len())
            .filter(|&i| [a, b, q].iter().all(|x| x.values[i].is_finite()))
            .collect();
        let pick = |x: &Quantity| keep.iter().map(|&i| x.values[i]).collect::<Vec<f64>>();
        let mut e = estimate(r, [&pick(a), &pick(b), &pick(q)]);
        if keep.len() < q.values.len() {
            let mut full = vec![f64::NAN; q.values.len()];
            for (k, &i) in keep.iter().enumerate() {
                full[i] = e.error[k];
            }
            e.error = full;
        }
        let qrel = relative_error(q, &e.error);
        if qrel > rel || worst.is_empty() {
            rel = rel.max(qrel);
            worst = q.key.clone();
        }
        insert(&mut err, &q.key, shaped(&e.error, &q.shape));
        insert(
            &mut basis,
            &q.key,
            serde_json::json!({"basis": e.basis, "order": e.order}),
        );
    }
    Ok((
        (
            serde_json::Value::Object(err),
            serde_json::Value::Object(basis),
        ),
        rel,
        worst,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::refinement::{Quantity, RATIO, Scale};

    fn level(r: f64, p: f64) -> Level<f64> {
        // q(h) = 2 + 0.5 h^p, h = 1/r; unknowns ∝ r² (so √N ∝ r).
        let v = 2.0 + 0.5 * (1.0 / r).powf(p);
        Level {
            report: v,
            quantities: vec![Quantity {
                key: "q".into(),
                values: vec![v],
                shape: vec![],
                scale: Scale::Norm,
            }],
            unknowns: (1e4 * r * r).round() as usize,
        }
    }

    /// The driver on a power-law sequence: it stops at the first mesh whose
    /// estimated error is below the tolerance, and that estimate is the
    /// exact error (to the unknowns' rounding).
    #[test]
    fn the_driver_refines_until_the_tolerance_and_no_further() {
        let r = refine(
            1.0,
            0.1,
            Goal::Tolerance(1e-3),
            |_| Ok(true),
            |r| Ok(level(r, 2.0)),
        )
        .unwrap();
        // Relative error 0.25 h²/(2 + …) ≤ 1e-3 first at r = 1.25^k with
        // 0.25/1.5625^k ≤ 2e-3·(1+…): k = 13 (r = 18.2).
        let last = *r.mesh_refine.last().unwrap();
        let exact = 0.5 * (1.0 / last).powi(2);
        let want_k = (0..)
            .find(|k| 0.5 * 1.25f64.powi(-2 * k) / (2.0 + 0.5 * 1.25f64.powi(-2 * k)) <= 1e-3)
            .unwrap();
        assert!(
            (last - 1.25f64.powi(want_k)).abs() < 1e-9,
            "{:?}",
            r.mesh_refine
        );
        let est = r.error_estimate["q"].as_f64().unwrap();
        // √N from rounded unknowns: a relative perturbation ≲ 1e-4 of h.
        assert!((est - exact).abs() < 1e-3 * exact, "{est} vs {exact}");
        assert_eq!(r.converged, Some(true));
        assert_eq!(r.solves.len(), r.mesh_refine.len());
    }

    /// A mesh that does not fit stops the sequence with `converged: false`.
    #[test]
    fn the_memory_limit_stops_the_sequence() {
        let r = refine(
            1.0,
            0.1,
            Goal::Tolerance(1e-6),
            |r| Ok(r < 2.0),
            |r| Ok(level(r, 2.0)),
        )
        .unwrap();
        assert_eq!(r.converged, Some(false));
        assert!(
            r.stopped.as_deref().unwrap().contains("memory"),
            "{:?}",
            r.stopped
        );
        assert!(*r.mesh_refine.last().unwrap() < 2.0);
        assert!(r.mesh_refine.last().unwrap() * RATIO >= 2.0);
    }

    /// The first three meshes near the coarsest admissible one.
    #[test]
    fn the_start_respects_the_coarsest_mesh() {
        assert_eq!(start(1.0, 0.5).0, [0.64, 0.8, 1.0]);
        let (m, note) = start(1.0, 0.75);
        assert!(m[0] >= 0.75 && m[0] < 0.75 * (1.0 + 1e-8), "{m:?}");
        assert!((m[1] - 0.75f64.sqrt()).abs() < 1e-8 && m[2] == 1.0 && note.is_some());
        let (m, note) = start(1.0, 0.95);
        assert_eq!(m, [1.0, 1.25, 1.5625]);
        assert!(note.unwrap().contains("finer"));
    }
}
