//! Error bars from mesh refinement: Richardson extrapolation with the
//! observed order, guarded where the sequence is not in its asymptotic
//! range.
//!
//! A boundary-integral answer `q(h)` on panels of size `h ∝ 1/r` (`r` the
//! mesh refinement factor, `mesh.refine`) behaves as `q(h) = q* + C hᵖ`
//! once the mesh resolves the geometry (Richardson 1911; Roache 1998,
//! *Verification and Validation in Computational Science and Engineering*,
//! §5.4 — the "grid convergence index" uses the same three-mesh order).
//! Three solves at `r₁ < r₂ < r₃` give the differences `d₁ = q₂ − q₁`,
//! `d₂ = q₃ − q₂`, the observed order `p` from
//! `|d₁|/|d₂| = (h₁ᵖ − h₂ᵖ)/(h₂ᵖ − h₃ᵖ)` (solved by bisection; with equal
//! ratios `ρ` it is `ln(|d₁|/|d₂|)/ln ρ`), and the error of the finest
//! answer `|q₃ − q*| ≈ |d₂| h₃ᵖ/(h₂ᵖ − h₃ᵖ)`.
//!
//! A quantity is a group of numbers (a vector, a matrix, a scalar); the
//! order is taken from the group's Euclidean norms, so that components
//! that vanish by symmetry (round-off noise) do not spoil it, and applied
//! to every component's last difference.
//!
//! **The guard.** Richardson's estimate holds only when the differences
//! shrink in a fixed direction. A group is *guarded* when
//! - the last change is not smaller than the one before (`|d₂| ≥ |d₁|`), or
//! - the change reversed (`d₁·d₂ ≤ 0`: the sequence crosses its limit), or
//! - the observed order lies outside [`ORDER_RANGE`] (a ratio of
//!   differences that large or small is an accident of one mesh, not an
//!   asymptotic rate);
//!
//! then the estimate is `max(|d₁|, |d₂|)/(ρ₃₂^{p₀} − 1)` per component,
//! `ρ₃₂ = h₂/h₃` and `p₀` = [`NOMINAL_ORDER`] — the error a sequence
//! converging at the method's nominal order would leave after changes as
//! large as the larger of the two seen. A group whose changes are all at
//! the solver's round-off ([`FLOOR`], [`Basis::Floor`]) has that floor as its error.

//!
//! **What it sees, and what it does not (measured 2026-12-18).** The
//! estimate sees only the error that shrinks under refinement. Panel
//! integrals choose their Gauss rule by fixed ratios of distance to panel
//! size ([`crate::hydro::bem::NEAR`]), so their error does not shrink; it
//! must stay well below the discretisation's. With the one-point far rule
//! the solver used before, it did not (the sphere's translation error grew
//! from 1.3e-8 to 3.8e-5 between meshes 1.5625 and 2; the 5:1 spheroid's
//! stayed at 6–9e-5), and the estimate missed it by up to 12×; without it
//! the zoo of `heliswim validate --error-bars` (sphere, prolate spheroids
//! 2:1 and 5:1, sphere beside a wall, the base case's HI coefficients
//! against a mesh ×3 solve) has actual errors 0.43–1.64 times the
//! estimate. An answer that depends on the quadrature tiers themselves is
//! outside what refinement measures: the robots in their narrow open
//! channel move 11 % between tier ratios — their estimate flags them
//! anyway (a 26 % bar on the speed; see the README).
//!
//! The driver ([`refine`]) solves the three meshes of [`start`], estimates,
//! and (with a tolerance) refines by [`RATIO`] until every quantity's
//! estimated relative error ([`Scale`]) is below it or the next mesh would
//! not fit in memory.

use serde::Serialize;

/// Refinement ratio between successive meshes (`r_{k+1} = RATIO · r_k`):
/// unknowns grow by `RATIO² ≈ 1.56` per step, so a dense solve's cost
/// (`∝ N³`) by `RATIO⁶ ≈ 3.8` and the two coarser solves an estimate needs
/// add `1/3.8 + 1/3.8² ≈ 0.33` of the finest one.
pub const RATIO: f64 = 1.25;

/// The nominal order of the boundary-integral solver's error in the panel
/// size (flat panels, collocation at centroids: second order, measured by
/// `tests/bem.rs`'s refinement study).
pub const NOMINAL_ORDER: f64 = 2.0;

/// Observed orders outside this range are not trusted (see the guard).
pub const ORDER_RANGE: (f64, f64) = (0.5, 6.0);

/// Relative size of solver round-off: changes below `FLOOR · |q|` are
/// noise, not discretisation error (the dense and mixed solves reach
/// `1e-12` relative residual, GMRES on the H-matrix `1e-10`; see
/// [`crate::hydro::bem::mixed::DENSE_TOL`]).
pub const FLOOR: f64 = 1e-9;

/// How a group's error was estimated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Basis {
    /// Richardson with the observed order.
    Richardson,
    /// The guard (see the module docs).
    Guarded,
    /// Every change at the solver's round-off.
    Floor,
}

/// The error estimate of one group of numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupEstimate {
    /// Absolute error of each component of the finest answer.
    pub error: Vec<f64>,
    /// The observed order (`None` when guarded or at the floor).
    pub order: Option<f64>,
    /// How it was estimated.
    pub basis: Basis,
}

impl GroupEstimate {
    /// Euclidean norm of the error.
    pub fn norm(&self) -> f64 {
        norm(&self.error)
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solve `(h₁ᵖ − h₂ᵖ)/(h₂ᵖ − h₃ᵖ) = ratio` for `p` in [`ORDER_RANGE`] by
/// bisection (the left side increases with `p` for `h₁ > h₂ > h₃`);
/// `None` if the root lies outside.
fn observed_order(h: [f64; 3], ratio: f64) -> Option<f64> {
    let f = |p: f64| (h[0].powf(p) - h[1].powf(p)) / (h[1].powf(p) - h[2].powf(p)) - ratio;
    let (mut lo, mut hi) = ORDER_RANGE;
    if f(lo) > 0.0 || f(hi) < 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The error of `q[2]` (the finest of three solves at refinement factors
/// `r[0] < r[1] < r[2]`, panel sizes `∝ 1/r`), per component.
pub fn estimate(r: [f64; 3], q: [&[f64]; 3]) -> GroupEstimate {
    let n = q[2].len();
    debug_assert!(q.iter().all(|x| x.len() == n));
    let h = [1.0 / r[0], 1.0 / r[1], 1.0 / r[2]];
    let d1: Vec<f64> = (0..n).map(|i| q[1][i] - q[0][i]).collect();
    let d2: Vec<f64> = (0..n).map(|i| q[2][i] - q[1][i]).collect();
    let (n1, n2) = (norm(&d1), norm(&d2));
    let floor = FLOOR * norm(q[2]);
    if n1.max(n2) <= floor {
        let share = floor / (n as f64).sqrt().max(1.0);
        return GroupEstimate {
            error: vec![share; n],
            order: None,
            basis: Basis::Floor,
        };
    }
    let dot: f64 = d1.iter().zip(&d2).map(|(a, b)| a * b).sum();
    let order = if dot > 0.0 && n2 > floor {
        observed_order(h, n1 / n2)
    } else {
        None
    };
    match order {
        Some(p) => {
            let factor = h[2].powf(p) / (h[1].powf(p) - h[2].powf(p));
            GroupEstimate {
                error: d2.iter().map(|d| d.abs() * factor).collect(),
                order: Some(p),
                basis: Basis::Richardson,
            }
        }
        None => {
            let rho = h[1] / h[2];
            let factor = 1.0 / (rho.powf(NOMINAL_ORDER) - 1.0);
            GroupEstimate {
                error: d1
                    .iter()
                    .zip(&d2)
                    .map(|(a, b)| a.abs().max(b.abs()) * factor)
                    .collect(),
                order: None,
                basis: Basis::Guarded,
            }
        }
    }
}

/// One reported quantity, flattened: the dotted path of its key in the
/// report's JSON (`mean_velocity`, `main.hi.upsilon_t_x`), its numbers in
/// row-major order and its shape (`[]` a scalar, `[3]` a vector, `[12, 12]`
/// a matrix).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// Dotted path of the key.
    pub key: String,
    /// The numbers, row-major.
    pub values: Vec<f64>,
    /// The shape.
    pub shape: Vec<usize>,
    /// How its relative error is measured.
    pub scale: Scale,
}

/// How a quantity's relative error is measured (what `--tol` bounds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    /// The norm of the error over the norm of the value (a vector's
    /// components share a unit).
    #[default]
    Norm,
    /// A symmetric positive-definite matrix whose entries mix units (a
    /// resistance: force per velocity, torque per rate, …): the largest
    /// `|δR_ij| / √(R_ii R_jj)` — invariant under the choice of units, and
    /// `√(R_ii R_jj)` bounds `|R_ij|` (Cauchy–Schwarz for an SPD matrix),
    /// so couplings that vanish by symmetry are measured against the size
    /// they could have, not against their own round-off.
    SpdDiagonal,
}

/// The relative error of `q` with absolute errors `e` (see [`Scale`]).
pub fn relative_error(q: &Quantity, e: &[f64]) -> f64 {
    match q.scale {
        Scale::Norm => {
            let finite = |v: &[f64]| {
                v.iter()
                    .filter(|x| x.is_finite())
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
            };
            let s = finite(&q.values);
            if s > 0.0 { finite(e) / s } else { 0.0 }
        }
        Scale::SpdDiagonal => {
            let n = q.shape.first().copied().unwrap_or(0);
            let d = |i: usize| q.values[i * n + i].abs();
            let mut worst = 0.0_f64;
            for i in 0..n {
                for j in 0..n {
                    let s = (d(i) * d(j)).sqrt();
                    if s > 0.0 {
                        worst = worst.max(e[i * n + j] / s);
                    }
                }
            }
            worst
        }
    }
}

/// Flatten a JSON number, array of numbers or array of such arrays
/// (rectangular); `None` for anything else. A `null` row of the others'
/// shape (a flow velocity inside a part) flattens to NaNs: such entries
/// carry no error bar (`null` in `error_estimate`).
fn flatten(v: &serde_json::Value) -> Option<(Vec<f64>, Vec<usize>)> {
    match v {
        serde_json::Value::Number(n) => Some((vec![n.as_f64()?], vec![])),
        serde_json::Value::Null => Some((vec![f64::NAN], vec![])),
        serde_json::Value::Array(a) => {
            let mut values = Vec::new();
            let mut inner: Option<Vec<usize>> = None;
            // Rows first, so that a null row takes the others' shape.
            let rows: Vec<(Vec<f64>, Vec<usize>)> = a.iter().map(flatten).collect::<Option<_>>()?;
            let full = rows
                .iter()
                .find(|(v, s)| !(s.is_empty() && v[0].is_nan()))
                .map(|(_, s)| s.clone());
            for (vals, shape) in rows {
                let (vals, shape) = match &full {
                    Some(f) if shape.is_empty() && vals[0].is_nan() && !f.is_empty() => {
                        (vec![f64::NAN; f.iter().product()], f.clone())
                    }
                    _ => (vals, shape),
                };
                if inner.get_or_insert_with(|| shape.clone()) != &shape {
                    return None;
                }
                values.extend(vals);
            }
            let mut shape = vec![a.len()];
            shape.extend(inner.unwrap_or_default());
            Some((values, shape))
        }
        _ => None,
    }
}

/// The quantities at the dotted `keys` of a report's JSON. A key that is
/// missing or not numeric is an error naming it (a report type lists the
/// keys it reports; a mismatch is a bug, said so rather than skipped).
pub fn quantities(
    report: &serde_json::Value,
    keys: &[&str],
) -> crate::error::Result<Vec<Quantity>> {
    keys.iter()
        .map(|key| {
            let v = key
                .split('.')
                .try_fold(report, |v, k| v.get(k))
                .ok_or_else(|| {
                    crate::error::Error::Output(format!(
                        "error estimate: the report has no `{key}`"
                    ))
                })?;
            let (values, shape) = flatten(v).ok_or_else(|| {
                crate::error::Error::Output(format!("error estimate: `{key}` is not numeric"))
            })?;
            Ok(Quantity {
                key: (*key).to_string(),
                values,
                shape,
                scale: Scale::Norm,
            })
        })
        .collect()
}

/// Rebuild a JSON array of `shape` from row-major `values`.
fn shaped(values: &[f64], shape: &[usize]) -> serde_json::Value {
    if !shape.is_empty() && values.iter().all(|x| x.is_nan()) {
        // A row without an estimate (a point inside a part): `null`, as
        // the report has it.
        return serde_json::Value::Null;
    }
    match shape.split_first() {
        None => serde_json::json!(values[0]),
        Some((&n, rest)) => {
            let step = rest.iter().product::<usize>().max(1);
            serde_json::Value::Array(
                (0..n)
                    .map(|i| shaped(&values[i * step..(i + 1) * step], rest))
                    .collect(),
            )
        }
    }
}

/// Insert `value` at the dotted `key` of the object `into`.
fn insert(
    into: &mut serde_json::Map<String, serde_json::Value>,
    key: &str,
    value: serde_json::Value,
) {
    match key.split_once('.') {
        None => {
            into.insert(key.to_string(), value);
        }
        Some((head, tail)) => {
            let e = into
                .entry(head.to_string())
                .or_insert_with(|| serde_json::Value::Object(Default::default()));
            if let serde_json::Value::Object(m) = e {
                insert(m, tail, value);
            }
        }
    }
}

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
    /// Its reported quantities (see [`quantities`]).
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
                "the error estimate's mesh refine {r:.4} does not fit in the memory limit (see --dry-run)"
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
                        "the next mesh (refine {next:.4}) does not fit in the memory limit"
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

/// `value ± error` with the digits the error warrants (two significant
/// digits of the error): `-0.059923 ± 0.000020`, `1.2346e-7 ± 3.1e-10`.
pub fn plus_minus(value: f64, error: f64) -> String {
    if error == 0.0 && value.is_finite() {
        return format!("{} ± 0", crate::error::num(value));
    }
    if !(error.is_finite() && error > 0.0 && value.is_finite()) {
        return format!("{value:.6e} ± {error:.1e}");
    }
    let e_exp = error.log10().floor() as i32;
    let magnitude = value.abs();
    if magnitude == 0.0 || (1e-3..1e6).contains(&magnitude) {
        let decimals = (1 - e_exp).clamp(0, 15) as usize;
        format!("{value:.decimals$} ± {error:.decimals$}")
    } else {
        let v_exp = magnitude.log10().floor() as i32;
        let digits = (v_exp - e_exp + 1).clamp(1, 15) as usize;
        let scale = 10f64.powi(v_exp);
        format!(
            "({:.digits$} ± {:.digits$})e{v_exp}",
            value / scale,
            error / scale
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `q(h) = q* + C hᵖ` exactly: the estimate is the exact error, and the
    /// order the exact order, for equal and unequal ratios.
    #[test]
    fn a_power_law_sequence_is_estimated_exactly() {
        for (r, p) in [
            ([1.0, 1.25, 1.5625], 2.0),
            ([0.8, 1.0, 1.5], 1.3),
            ([1.0, 1.7, 2.0], 3.0),
        ] {
            let q = |rr: f64| {
                [
                    1.0 + 0.3 * (1.0 / rr).powf(p),
                    -2.0 - 0.1 * (1.0 / rr).powf(p),
                ]
            };
            let (a, b, c) = (q(r[0]), q(r[1]), q(r[2]));
            let e = estimate(r, [&a, &b, &c]);
            assert_eq!(e.basis, Basis::Richardson);
            // Bisection to 2⁻¹⁰⁰ of the range: the order to round-off.
            assert!((e.order.unwrap() - p).abs() < 1e-9, "{e:?}");
            let exact = [0.3 * (1.0 / r[2]).powf(p), 0.1 * (1.0 / r[2]).powf(p)];
            for (x, y) in e.error.iter().zip(exact) {
                assert!((x - y).abs() < 1e-9 * y, "{e:?} against {exact:?}");
            }
        }
    }

    /// A sequence crossing its limit (`+a, −b, +c`) is guarded: the
    /// estimate covers the finest answer's actual error.
    #[test]
    fn a_sequence_crossing_its_limit_is_guarded_and_covers_the_error() {
        let (a, b, c) = ([1.0 + 4e-4], [1.0 - 1e-4], [1.0 + 2e-5]);
        let e = estimate([1.0, 1.25, 1.5625], [&a, &b, &c]);
        assert_eq!(e.basis, Basis::Guarded);
        assert!(e.error[0] >= 2e-5, "{e:?}");
        // max(|d₁|, |d₂|)/(1.25² − 1) = 5e-4/0.5625.
        assert!((e.error[0] - 5e-4 / 0.5625).abs() < 1e-15, "{e:?}");
    }

    /// Changes that grow, and changes at round-off.
    #[test]
    fn growing_changes_are_guarded_and_round_off_is_the_floor() {
        let e = estimate([1.0, 1.25, 1.5625], [&[1.0], &[1.001], &[1.003]]);
        assert_eq!(e.basis, Basis::Guarded);
        let e = estimate([1.0, 1.25, 1.5625], [&[1.0], &[1.0 + 1e-14], &[1.0]]);
        assert_eq!(e.basis, Basis::Floor);
        assert!((e.error[0] - FLOOR).abs() < 1e-20);
    }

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

    /// A resistance's entries are measured against `√(R_ii R_jj)`: the
    /// same relative error whatever the units of the rotation block.
    #[test]
    fn a_resistance_error_is_unit_invariant() {
        let q = |rot: f64| Quantity {
            key: "matrix".into(),
            values: vec![10.0, 0.0, 0.0, rot],
            shape: vec![2, 2],
            scale: Scale::SpdDiagonal,
        };
        for rot in [1e-6_f64, 1.0, 1e6] {
            // Errors 1e-3 of the diagonal, and a coupling error of 1e-3 of
            // √(R₀₀ R₁₁).
            let e = [
                1e-2,
                1e-3 * (10.0 * rot).sqrt(),
                1e-3 * (10.0 * rot).sqrt(),
                1e-3 * rot,
            ];
            assert!((relative_error(&q(rot), &e) - 1e-3).abs() < 1e-15);
        }
    }

    /// Digits matched to the error.
    #[test]
    fn plus_minus_shows_the_digits_the_error_warrants() {
        assert_eq!(plus_minus(-0.0599231, 0.0000204), "-0.059923 ± 0.000020");
        assert_eq!(plus_minus(1039.75, 3.04), "1039.8 ± 3.0");
        assert_eq!(plus_minus(1.23456e-7, 3.1e-10), "(1.2346 ± 0.0031)e-7");
        assert_eq!(plus_minus(0.0, 0.0), "0 ± 0");
    }
}
