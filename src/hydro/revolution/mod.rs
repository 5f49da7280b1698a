//! Boundary-integral solver for rigid bodies of revolution: the resistance
//! of a sphere, spheroid (prolate or oblate), capsule or profile body in
//! milliseconds.
//!
//! **Formulation.** The exterior Stokes flow of a rigid body is represented
//! by a single layer, `u(x) = (1/8πμ) ∫ G(x, y) f(y) dS(y)` (Pozrikidis 1992,
//! *Boundary Integral and Singularity Methods*, eq. 4.6.2 with the double
//! layer dropped for a rigid body), `f` the force per area the body exerts
//! on the fluid, and `u = U + Ω × x` on the surface. On a surface of
//! revolution every rigid motion excites one azimuthal Fourier mode of `f`
//! (Pozrikidis 1992, §7.3): `m = 0` for axial translation (meridional) and
//! axial rotation (swirl, decoupled from the meridional components), `m = 1`
//! for lateral translation and lateral rotation. The surface integral then
//! reduces to a line integral over the meridian with the ring kernels of
//! [`ring`] (complete elliptic integrals).
//!
//! **Discretisation** (Nyström with product integration): the meridian's
//! smooth pieces ([`meridian::Meridian`]) are split into panels — bisected
//! until each is shorter than [`Resolution::max_length`] of the meridian and
//! turns by less than [`Resolution::max_turn`], and graded toward the
//! junctions where the curvature jumps — and the density is collocated at
//! each panel's Gauss–Legendre nodes. A target node's integral over a
//! distant panel is the panel's Gauss–Legendre rule; over its own or a nearby
//! panel (closer than the panel's length) it is the exact integral of the
//! kernel times the density's Lagrange interpolant, split at the point
//! nearest the target and graded there (`s = L u⁴`, 32 points each side), so
//! the logarithmic singularity of the ring kernel is integrated to round-off.
//!
//! **Resistance** (swimmer frame, about the origin, "fluid wrench on the body
//! `= −R · [U; Ω]`", as [`crate::hydro`]): from the densities,
//! `R_{F_x U_x} = 2π ∫ F_x σ dl`, `R_{T_x Ω_x} = 2π ∫ F_φ σ² dl`,
//! `R_{F_y U_y} = π ∫ (F_σ − F_φ) σ dl`,
//! `R_{T_z Ω_z} = π ∫ [x (F_σ − F_φ) − σ F_x] σ dl`, and the coupling
//! `R_{F_y Ω_z} = R_{T_z U_y}` (zero for a body fore-aft symmetric about the
//! origin; both are computed, their difference is a check of the solve).

pub mod meridian;
pub mod ring;
pub mod tube;

use crate::error::{Error, Result};
use crate::hydro::Matrix6;
use crate::quadrature::GaussLegendre;
use faer::Mat;
use meridian::Meridian;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

/// How finely the meridian is discretised.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Resolution {
    /// Gauss–Legendre nodes per panel.
    pub nodes: usize,
    /// Longest panel, as a fraction of the meridian's arc length.
    pub max_length: f64,
    /// Largest turn of the tangent across one panel (rad).
    pub max_turn: f64,
    /// Bisections of the panels that end at a curvature jump.
    pub grading: usize,
}

impl Default for Resolution {
    /// The resolution behind RFT's body resistances: relative error below
    /// 1e-8 for spheres and spheroids of aspect 0.2–10 and below 1e-6 for
    /// capsules (the convergence tests in `tests/revolution.rs`).
    fn default() -> Self {
        Resolution {
            nodes: 8,
            max_length: 0.25,
            max_turn: 0.8,
            grading: 3,
        }
    }
}

impl Resolution {
    /// Every panel halved `levels` times (one more grading level each): the
    /// refinement sequence of the convergence studies.
    pub fn refined(&self, levels: u32) -> Self {
        let f = 0.5f64.powi(levels as i32);
        Resolution {
            nodes: self.nodes,
            max_length: self.max_length * f,
            max_turn: self.max_turn * f,
            grading: self.grading + levels as usize,
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        if !(2..=40).contains(&self.nodes) {
            return Err(Error::input("nodes", "must be 2 to 40 per panel"));
        }
        if !(self.max_length > 1e-4 && self.max_length <= 1.0) {
            return Err(Error::input("max_length", "must be in (1e-4, 1]"));
        }
        if !(self.max_turn > 1e-3 && self.max_turn <= PI) {
            return Err(Error::input("max_turn", "must be in (0.001, π] rad"));
        }
        if self.grading > 30 {
            return Err(Error::input("grading", "must be at most 30"));
        }
        Ok(())
    }
}

/// The resistance of an isolated body of revolution (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisymmetricResistance {
    /// `R_{F_x U_x}`: translation along the axis (force/velocity).
    pub axial_translation: f64,
    /// `R_{T_x Ω_x}`: rotation about the axis (torque/(rad/s)).
    pub axial_rotation: f64,
    /// `R_{F_y U_y} = R_{F_z U_z}`: translation across the axis.
    pub lateral_translation: f64,
    /// `R_{T_z Ω_z} = R_{T_y Ω_y}`: rotation about a lateral axis through the origin.
    pub lateral_rotation: f64,
    /// `R_{F_y Ω_z} = −R_{F_z Ω_y}` from the rotation problem (force/(rad/s)).
    pub coupling: f64,
    /// `R_{T_z U_y}` from the translation problem; equals [`Self::coupling`]
    /// by the reciprocal theorem up to the discretisation error.
    pub coupling_reciprocal: f64,
    /// Collocation nodes on the meridian.
    pub nodes: usize,
    /// Panels on the meridian.
    pub panels: usize,
}

impl AxisymmetricResistance {
    /// The 6×6 resistance `[F; T] = −R [U; Ω]` (the coupling as the mean of
    /// its two reciprocal values).
    pub fn matrix(&self) -> Matrix6 {
        let mut r = Matrix6::zeros();
        r[(0, 0)] = self.axial_translation;
        r[(1, 1)] = self.lateral_translation;
        r[(2, 2)] = self.lateral_translation;
        r[(3, 3)] = self.axial_rotation;
        r[(4, 4)] = self.lateral_rotation;
        r[(5, 5)] = self.lateral_rotation;
        let c = 0.5 * (self.coupling + self.coupling_reciprocal);
        r[(1, 5)] = c;
        r[(5, 1)] = c;
        r[(2, 4)] = -c;
        r[(4, 2)] = -c;
        r
    }
}

/// One panel: a parameter interval of a piece and its nodes.
#[derive(Debug, Clone)]
struct Panel {
    piece: usize,
    t0: f64,
    t1: f64,
    /// Index of the panel's first node.
    first: usize,
    /// Arc length.
    length: f64,
}

/// A collocation node.
#[derive(Debug, Clone, Copy)]
struct Node {
    x: f64,
    sigma: f64,
    /// Parameter on its piece.
    t: f64,
    /// Quadrature weight of `σ dl` at the node.
    weight: f64,
}

/// Arc length and tangent turn of `[t0, t1]` on piece `p` (sampled).
fn measure(curve: &dyn Meridian, p: usize, t0: f64, t1: f64) -> (f64, f64) {
    static RULE: std::sync::OnceLock<GaussLegendre> = std::sync::OnceLock::new();
    let g = RULE.get_or_init(|| GaussLegendre::new(8));
    let mut len = 0.0;
    let mut angles = Vec::with_capacity(10);
    for (t, w) in g.on_interval(t0, t1) {
        let [_, _, dx, ds] = curve.eval(p, t);
        len += w * dx.hypot(ds);
        angles.push(ds.atan2(dx));
    }
    for t in [t0, t1] {
        let [_, _, dx, ds] = curve.eval(p, t);
        if dx.hypot(ds) > 0.0 {
            angles.push(ds.atan2(dx));
        }
    }
    // Angles of a smooth piece vary by less than π: unwrap against the first.
    let a0 = angles[0];
    let unwrap = |a: f64| {
        let mut d = a - a0;
        while d > PI {
            d -= 2.0 * PI;
        }
        while d < -PI {
            d += 2.0 * PI;
        }
        d
    };
    let (lo, hi) = angles
        .iter()
        .map(|&a| unwrap(a))
        .fold((0.0f64, 0.0f64), |(l, h), d| (l.min(d), h.max(d)));
    (len, hi - lo)
}

/// The panels of `curve` at `res` (see the module docs).
fn panels(curve: &dyn Meridian, res: &Resolution) -> Result<Vec<Panel>> {
    let total: f64 = (0..curve.pieces())
        .map(|p| measure(curve, p, 0.0, 1.0).0)
        .sum();
    if !(total.is_finite() && total > 0.0) {
        return Err(Error::input("body", "the meridian has no length"));
    }
    let hmax = res.max_length * total;
    let mut out = Vec::new();
    for p in 0..curve.pieces() {
        let mut intervals = vec![(0.0f64, 1.0f64)];
        let mut done = Vec::new();
        while let Some((a, b)) = intervals.pop() {
            let (len, turn) = measure(curve, p, a, b);
            if (len > hmax || turn > res.max_turn) && b - a > 1e-9 {
                let m = 0.5 * (a + b);
                intervals.push((m, b));
                intervals.push((a, m));
            } else {
                done.push((a, b));
            }
            if done.len() + intervals.len() > 100_000 {
                return Err(Error::input("body", "the meridian needs too many panels"));
            }
        }
        done.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (c0, c1) = curve.corners(p);
        for _ in 0..res.grading {
            if c0 {
                let (a, b) = done[0];
                let m = 0.5 * (a + b);
                done[0] = (m, b);
                done.insert(0, (a, m));
            }
            if c1 {
                let k = done.len() - 1;
                let (a, b) = done[k];
                let m = 0.5 * (a + b);
                done[k] = (a, m);
                done.push((m, b));
            }
        }
        for (a, b) in done {
            out.push(Panel {
                piece: p,
                t0: a,
                t1: b,
                first: 0,
                length: measure(curve, p, a, b).0,
            });
        }
    }
    Ok(out)
}

/// Barycentric weights of the nodes `t` (Berrut & Trefethen 2004, SIAM Rev.
/// 46, 501, eq. 3.2).
fn barycentric(t: &[f64]) -> Vec<f64> {
    (0..t.len())
        .map(|j| {
            1.0 / (0..t.len())
                .filter(|&k| k != j)
                .map(|k| t[j] - t[k])
                .product::<f64>()
        })
        .collect()
}

/// Lagrange basis values `ℓ_j(s)` of the nodes `t` (barycentric formula).
fn lagrange(t: &[f64], lam: &[f64], s: f64, out: &mut [f64]) {
    if let Some(j) = t.iter().position(|&tj| tj == s) {
        out.fill(0.0);
        out[j] = 1.0;
        return;
    }
    let mut sum = 0.0;
    for j in 0..t.len() {
        out[j] = lam[j] / (s - t[j]);
        sum += out[j];
    }
    for v in out.iter_mut() {
        *v /= sum;
    }
}

/// The discretised meridian.
pub(crate) struct Discretisation {
    panels: Vec<Panel>,
    nodes: Vec<Node>,
    q: usize,
    gl: GaussLegendre,
    /// The rule of each side of a split, on `[0, 1]`.
    sub: Vec<(f64, f64)>,
    lam: Vec<f64>,
}

/// Points of the graded rule on each side of a split.
const SUB_POINTS: usize = 20;
/// Grading power of the split rule, `s = L u^p`.
const SUB_GRADING: i32 = 4;

impl Discretisation {
    /// The piece node `j` lies on.
    pub(crate) fn piece_of(&self, j: usize) -> usize {
        self.panels[j / self.q].piece
    }

    pub(crate) fn new(curve: &dyn Meridian, res: &Resolution) -> Result<Self> {
        let mut panels = panels(curve, res)?;
        let q = res.nodes;
        let gl = GaussLegendre::new(q);
        let lam = barycentric(&gl.nodes);
        let mut nodes = Vec::with_capacity(panels.len() * q);
        for pan in panels.iter_mut() {
            pan.first = nodes.len();
            for (t, w) in gl.on_interval(pan.t0, pan.t1) {
                let [x, sigma, dx, ds] = curve.eval(pan.piece, t);
                nodes.push(Node {
                    x,
                    sigma,
                    t,
                    weight: w * dx.hypot(ds) * sigma,
                });
            }
        }
        let sub = GaussLegendre::new(SUB_POINTS)
            .on_interval(0.0, 1.0)
            .collect();
        Ok(Discretisation {
            panels,
            nodes,
            q,
            gl,
            sub,
            lam,
        })
    }

    /// Rows `(a, i)` of the mode-0 and mode-1 matrices for target node `i`:
    /// `rows[m][a][b·N + j]` (without the factor `1/8πμ`).
    pub(crate) fn rows(&self, curve: &dyn Meridian, i: usize) -> [[Vec<f64>; 3]; 2] {
        let n = self.nodes.len();
        let mut rows: [[Vec<f64>; 3]; 2] =
            std::array::from_fn(|_| std::array::from_fn(|_| vec![0.0; 3 * n]));
        let tgt = self.nodes[i];
        let mut basis = vec![0.0; self.q];
        let mut local = vec![0.0; self.q];
        // Add the source point (x, s) with weight w, spread over the nodes
        // `first..first+len` with the factors `basis` (or onto node `first`).
        let mut add = |x: f64, s: f64, w: f64, first: usize, basis: &[f64]| {
            let [k0, k1] = ring::kernels(tgt.x, tgt.sigma, x, s);
            for (c, l) in basis.iter().enumerate() {
                let j = first + c;
                let wl = w * l;
                for a in 0..3 {
                    for b in 0..3 {
                        rows[0][a][b * n + j] += k0[a][b] * wl;
                        rows[1][a][b * n + j] += k1[a][b] * wl;
                    }
                }
            }
        };
        for pan in &self.panels {
            let range = pan.first..pan.first + self.q;
            let dmin = self.nodes[range.clone()]
                .iter()
                .map(|nd| (nd.x - tgt.x).hypot(nd.sigma - tgt.sigma))
                .fold(f64::INFINITY, f64::min);
            if dmin >= pan.length {
                for j in range {
                    let nd = self.nodes[j];
                    add(nd.x, nd.sigma, nd.weight, j, &[1.0]);
                }
                continue;
            }
            // Near: the exact integral of kernel × interpolant, split at the
            // parameter nearest the target.
            let tstar = if range.contains(&i) {
                tgt.t
            } else {
                let mut best = (f64::INFINITY, pan.t0);
                for k in 0..=64 {
                    let t = pan.t0 + (pan.t1 - pan.t0) * k as f64 / 64.0;
                    let [x, s, _, _] = curve.eval(pan.piece, t);
                    let d = (x - tgt.x).hypot(s - tgt.sigma);
                    if d < best.0 {
                        best = (d, t);
                    }
                }
                best.1
            };
            let (half, mid) = (0.5 * (pan.t1 - pan.t0), 0.5 * (pan.t0 + pan.t1));
            for (l, u) in local.iter_mut().zip(&self.gl.nodes) {
                *l = mid + half * u;
            }
            for (len, dir) in [(tstar - pan.t0, -1.0), (pan.t1 - tstar, 1.0)] {
                if len <= 0.0 {
                    continue;
                }
                for &(u, wu) in &self.sub {
                    let up = u.powi(SUB_GRADING - 1);
                    let t = tstar + dir * len * up * u;
                    let dt = wu * len * SUB_GRADING as f64 * up;
                    let [x, s, dx, ds] = curve.eval(pan.piece, t);
                    // The first graded points lie within ~1e-15 of the target
                    // in parameter, where the coordinates no longer resolve
                    // the distance: such a point's weight (∝ u³ ≈ 1e-9 of
                    // the rule's) times the kernel's ln d is below 1e-12 of
                    // the panel's integral, and it is left out rather than
                    // evaluated at a rounded-off zero distance.
                    if (x - tgt.x).hypot(s - tgt.sigma)
                        < 1e-12 * (tgt.x.abs() + tgt.sigma + pan.length)
                    {
                        continue;
                    }
                    lagrange(&local, &self.lam, t, &mut basis);
                    add(x, s, dt * dx.hypot(ds) * s, pan.first, &basis);
                }
            }
        }
        rows
    }
}

/// Resistance of the body of revolution with meridian `curve` in a fluid of
/// viscosity `mu` (see the module docs).
pub fn resistance(
    curve: &dyn Meridian,
    mu: f64,
    res: &Resolution,
) -> Result<AxisymmetricResistance> {
    crate::error::positive("fluid.viscosity", mu)?;
    res.validate()?;
    let disc = Discretisation::new(curve, res)?;
    let n = disc.nodes.len();
    // Memory: two 3N×3N matrices of f64 (and the row buffers while built).
    let bytes = 2 * 9 * (n as u64) * (n as u64) * 8;
    if bytes > 2u64 << 30 {
        return Err(Error::TooLarge(format!(
            "the body of revolution needs {n} nodes ({}): coarsen the resolution",
            crate::hydro::bem::plan::human_bytes(bytes)
        )));
    }
    let rows: Vec<[[Vec<f64>; 3]; 2]> = (0..n)
        .into_par_iter()
        .map(|i| disc.rows(curve, i))
        .collect();
    let scale = 1.0 / (8.0 * PI * mu);
    let entry = |m: usize, a: usize, i: usize, b: usize, j: usize| rows[i][m][a][b * n + j] * scale;
    // m = 0, meridional: unknowns (F_x, F_σ), axial translation U = 1.
    let mut a0 = Mat::<f64>::from_fn(2 * n, 2 * n, |r, c| entry(0, r / n, r % n, c / n, c % n));
    let mut u0 = Mat::<f64>::from_fn(2 * n, 1, |r, _| if r < n { 1.0 } else { 0.0 });
    crate::hydro::bem::solve_in_place(&mut a0, &mut u0)?;
    // m = 0, swirl: unknown F_φ, axial rotation Ω = 1 (u_φ = σ).
    let mut as_ = Mat::<f64>::from_fn(n, n, |r, c| entry(0, 2, r, 2, c));
    let mut us = Mat::<f64>::from_fn(n, 1, |r, _| disc.nodes[r].sigma);
    crate::hydro::bem::solve_in_place(&mut as_, &mut us)?;
    // m = 1: unknowns (F_x, F_σ, F_φ); lateral translation U_y = 1
    // (U_x, U_σ, U_φ) = (0, 1, −1), rotation Ω_z = 1: (−σ, x, −x).
    let mut a1 = Mat::<f64>::from_fn(3 * n, 3 * n, |r, c| entry(1, r / n, r % n, c / n, c % n));
    drop(rows);
    let mut u1 = Mat::<f64>::from_fn(3 * n, 2, |r, c| {
        let (a, i) = (r / n, r % n);
        let nd = disc.nodes[i];
        match (c, a) {
            (0, 0) => 0.0,
            (0, 1) => 1.0,
            (0, _) => -1.0,
            (_, 0) => -nd.sigma,
            (_, 1) => nd.x,
            _ => -nd.x,
        }
    });
    crate::hydro::bem::solve_in_place(&mut a1, &mut u1)?;
    let nodes = &disc.nodes;
    let sum = |f: &dyn Fn(usize) -> f64| (0..n).map(|j| nodes[j].weight * f(j)).sum::<f64>();
    let lateral = |c: usize| {
        let force = PI * sum(&|j| u1[(n + j, c)] - u1[(2 * n + j, c)]);
        let torque = PI
            * sum(&|j| {
                nodes[j].x * (u1[(n + j, c)] - u1[(2 * n + j, c)]) - nodes[j].sigma * u1[(j, c)]
            });
        (force, torque)
    };
    let (ft, tt) = lateral(0);
    let (fr, tr) = lateral(1);
    let r = AxisymmetricResistance {
        axial_translation: 2.0 * PI * sum(&|j| u0[(j, 0)]),
        axial_rotation: 2.0 * PI * sum(&|j| nodes[j].sigma * us[(j, 0)]),
        lateral_translation: ft,
        lateral_rotation: tr,
        coupling: fr,
        coupling_reciprocal: tt,
        nodes: n,
        panels: disc.panels.len(),
    };
    crate::error::all_finite(
        "body-of-revolution resistance",
        &[
            r.axial_translation,
            r.axial_rotation,
            r.lateral_translation,
            r.lateral_rotation,
            r.coupling,
            r.coupling_reciprocal,
        ],
    )?;
    Ok(r)
}
