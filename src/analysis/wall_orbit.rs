//! Long-time behaviour above a plane wall: does the swimmer settle into a
//! circling orbit at a height and pitch, reach the wall, or escape?
//!
//! With a wall model whose resistance depends only on the height `h`, the
//! pitch `θ` and the tail's roll `χ` relative to the wall frame
//! ([`crate::hydro::wall_table`]), the motion of `(h, θ, χ)` is autonomous
//! (translations along the wall and turns about its normal are
//! symmetries), and `χ` advances monotonically at about the tail's spin.
//! The Poincaré section `χ ≡ 0 (mod 2π)` turns it into a map
//! `P: (h, θ) ↦ (h, θ)` one tail turn later (Guckenheimer & Holmes 1983,
//! §1.5). A circling orbit is a fixed point of `P`; it is stable when both
//! eigenvalues of `DP` lie inside the unit circle. The run integrates until
//! the section points settle (or the swimmer leaves the model's range:
//! toward the wall or above it), then refines the fixed point by Newton's
//! method on `P(x) − x` with a finite-difference `DP`, whose eigenvalues
//! it reports.

use crate::error::{Error, Result};
use crate::hydro::Hydrodynamics;
use crate::hydro::bem::PlaneWall;
use crate::hydro::wall_table::WallPose;
use crate::kinematics::{
    Sampling, State, Tolerances, Trajectory, TrajectoryOptions, simulate_from,
};
use crate::swim::{Actuation, DofMask};
use nalgebra::{Matrix2, Matrix3, UnitQuaternion, Vector2, Vector3};
use serde::Serialize;

/// Options of an orbit search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitOptions {
    /// Most periods (of the relative rotation at the start) to integrate.
    pub max_periods: usize,
    /// Periods per integration chunk (the settling test runs between chunks).
    pub chunk: usize,
    /// Output samples per period (the section crossings are interpolated between them).
    pub samples_per_period: usize,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Settled when successive section points differ by less than this
    /// (height in body lengths, pitch in rad).
    pub settle: f64,
}

impl OrbitOptions {
    /// The integrator settings of `periods` periods of length `period`
    /// (samples on the steps, `atol = 1e-3 rtol` in units of `length`).
    pub fn trajectory(&self, periods: usize, period: f64, length: f64) -> TrajectoryOptions {
        TrajectoryOptions {
            duration: period * periods as f64,
            intervals: periods * self.samples_per_period,
            tolerances: Tolerances {
                rtol: self.rtol,
                atol: self.rtol * 1e-3,
            },
            length_scale: length,
            sampling: Sampling::OnSteps,
        }
    }
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            max_periods: 5000,
            chunk: 50,
            samples_per_period: 16,
            rtol: 1e-7,
            settle: 1e-6,
        }
    }
}

/// A point of the section `χ ≡ 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionPoint {
    /// Time of the crossing.
    pub time: f64,
    /// Height of the body centre.
    pub height: f64,
    /// Pitch (rad).
    pub pitch: f64,
}

/// How a long run ends.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fate {
    /// The section points converged: a stable circling orbit.
    Settles,
    /// The swimmer came to the closest distance the model resolves.
    ReachesWall,
    /// The swimmer rose above the model's top height.
    Escapes,
    /// The pitch left the model's range.
    PitchOutOfRange,
    /// Neither within the periods allowed.
    Undecided,
}

/// A fixed point of the section map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FixedPoint {
    /// Height (length).
    pub height: f64,
    /// Pitch (rad).
    pub pitch: f64,
    /// `|P(x) − x|` at the answer (height in body lengths and pitch in rad).
    pub residual: f64,
    /// Eigenvalues of `DP` (re, im).
    pub eigenvalues: [[f64; 2]; 2],
    /// Both inside the unit circle.
    pub stable: bool,
    /// Time of one return (one tail turn relative to the wall frame).
    pub return_time: f64,
}

/// The outcome.
#[derive(Debug, Clone)]
pub struct Orbit {
    /// How it ended.
    pub fate: Fate,
    /// Why the integration stopped early, if it did.
    pub stopped: Option<String>,
    /// Every section point, in order.
    pub section: Vec<SectionPoint>,
    /// The fixed point (when found).
    pub fixed_point: Option<FixedPoint>,
    /// The whole run.
    pub trajectory: Trajectory,
    /// Whole periods integrated (before the stop, if the run stopped).
    pub periods: usize,
}

/// A sample seen from the wall: time, roll `χ` (unwrapped), height, pitch.
type WallCoordinates = (f64, f64, f64, f64);

/// The roll `χ = β + ψ` of every sample (unwrapped), and `(h, θ)`.
fn section_coordinates(t: &Trajectory, wall: &PlaneWall) -> Vec<WallCoordinates> {
    let mut out: Vec<WallCoordinates> = Vec::with_capacity(t.samples.len());
    for s in &t.samples {
        let cfg = crate::hydro::Configuration {
            tail_phase: s.tail_phase,
            position: s.position,
            orientation: s.orientation,
        };
        let p = WallPose::of(&cfg, wall);
        let mut chi = p.body_roll + s.tail_phase;
        if let Some(prev) = out.last() {
            let tau = 2.0 * std::f64::consts::PI;
            chi += tau * ((prev.1 - chi) / tau).round();
        }
        out.push((s.time, chi, p.height, p.pitch));
    }
    out
}

/// Crossings of `χ = 2πk`, after time `after`.
///
/// Each crossing is located on the Lagrange polynomial through (up to) six
/// samples around it, and `h`, `θ` are read off the same polynomials:
/// error `O(Δt⁶)` in the sample interval `Δt`. Linear interpolation
/// (error `Δt² h''/8`) leaves a jitter of ~1e-5 D at 16 samples per period
/// (the wobble's `h''`), which moves with the crossing's place in its
/// sample interval and would hide a settled orbit from the `1e-6` test
/// (measured on `tests/wall_orbit.rs`'s settling swimmer).
fn crossings(t: &Trajectory, wall: &PlaneWall, after: f64) -> Vec<SectionPoint> {
    let c = section_coordinates(t, wall);
    let tau = 2.0 * std::f64::consts::PI;
    let mut out = Vec::new();
    for i in 0..c.len().saturating_sub(1) {
        let (a, b) = (c[i], c[i + 1]);
        let (ka, kb) = ((a.1 / tau).floor(), (b.1 / tau).floor());
        if kb > ka && b.1 != a.1 {
            let target = kb * tau;
            // The window: samples i−2 ..= i+3, shifted to fit.
            let lo = i.saturating_sub(2).min(c.len().saturating_sub(6));
            let hi = (lo + 6).min(c.len());
            let w = &c[lo..hi];
            let eval =
                |t: f64, f: &dyn Fn(&WallCoordinates) -> f64| -> (f64, f64) { lagrange(w, t, f) };
            // Newton on χ(t) = 2πk from the linear estimate, kept inside
            // the sample interval (χ increases through it).
            let mut time = a.0 + (target - a.1) / (b.1 - a.1) * (b.0 - a.0);
            for _ in 0..20 {
                let (chi, dchi) = eval(time, &|s| s.1);
                if dchi <= 0.0 {
                    break;
                }
                let next = (time - (chi - target) / dchi).clamp(a.0, b.0);
                let done = (next - time).abs() <= 1e-15 * b.0.abs().max(1.0);
                time = next;
                if done {
                    break;
                }
            }
            let (mut height, mut pitch) = (eval(time, &|s| s.2).0, eval(time, &|s| s.3).0);
            if !(time.is_finite() && height.is_finite() && pitch.is_finite()) {
                // Coincident sample times in the window (a run stopped just
                // after a sample): linear between the pair instead.
                let f = (target - a.1) / (b.1 - a.1);
                time = a.0 + f * (b.0 - a.0);
                height = a.2 + f * (b.2 - a.2);
                pitch = a.3 + f * (b.3 - a.3);
            }
            if time > after {
                out.push(SectionPoint {
                    time,
                    height,
                    pitch,
                });
            }
        }
    }
    out
}

/// The Lagrange polynomial through the points `(s.0, f(s))` of `w` and its
/// derivative, at `t` (barycentric-free direct form: `w` holds ≤ 6 points).
fn lagrange(w: &[WallCoordinates], t: f64, f: &dyn Fn(&WallCoordinates) -> f64) -> (f64, f64) {
    let (mut p, mut dp) = (0.0, 0.0);
    for (j, sj) in w.iter().enumerate() {
        let (mut l, mut dl) = (1.0, 0.0);
        for (m, sm) in w.iter().enumerate() {
            if m != j {
                let d = sj.0 - sm.0;
                dl = (dl * (t - sm.0) + l) / d;
                l *= (t - sm.0) / d;
            }
        }
        let y = f(sj);
        p += y * l;
        dp += y * dl;
    }
    (p, dp)
}

/// The state at height `h`, pitch `θ`, roll 0 above `wall` (body frame =
/// wall frame, tail phase 0).
pub fn state_at(wall: &PlaneWall, h: f64, theta: f64) -> State {
    let n = wall.normal;
    let mut t1 = Vector3::x() - n * n.x;
    if t1.norm() < 1e-6 {
        t1 = Vector3::y() - n * n.y;
    }
    let t1 = t1.normalize();
    let t2 = n.cross(&t1);
    let w = Matrix3::from_columns(&[t1, t2, n])
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta)
            .to_rotation_matrix()
            .into_inner();
    let q = UnitQuaternion::from_matrix(&w);
    let r = wall.origin + n * h;
    State::from_column_slice(&[r.x, r.y, r.z, q.w, q.i, q.j, q.k, 0.0])
}

fn end_state(t: &Trajectory) -> Option<State> {
    t.samples.last().map(|s| {
        let (r, q) = (s.position, s.orientation);
        State::from_column_slice(&[r.x, r.y, r.z, q.w, q.i, q.j, q.k, s.tail_phase])
    })
}

fn fate_of(stop: &str) -> Fate {
    if stop.contains("rose above") {
        Fate::Escapes
    } else if stop.contains("pitch") && stop.contains("left") {
        Fate::PitchOutOfRange
    } else {
        Fate::ReachesWall
    }
}

/// The swimmer whose orbit above a wall is followed: the model, the wall,
/// the actuation and free DOFs, the period of the tail's rotation relative
/// to the body (time units) and the length that scales heights (the
/// swimmer's axial length; tolerances and settle tests are relative to it).
#[derive(Clone, Copy)]
pub struct OrbitProblem<'a> {
    /// The hydrodynamic model (the wall table, or any model placing the wall).
    pub model: &'a dyn Hydrodynamics,
    /// The wall.
    pub wall: &'a PlaneWall,
    /// The actuation.
    pub act: &'a Actuation,
    /// The free degrees of freedom.
    pub dofs: &'a DofMask,
    /// One tail period (time units).
    pub period: f64,
    /// The length scale of heights (the swimmer's axial length).
    pub length: f64,
}

/// Follow the swimmer from the lab origin (the model's placement) until
/// it settles, leaves the model's range, or `max_periods` pass; then look
/// for the section map's fixed point near the last section point.
pub fn follow(
    q: &OrbitProblem<'_>,
    o: &OrbitOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Orbit> {
    let OrbitProblem {
        model,
        wall,
        act,
        dofs,
        period,
        length,
    } = *q;
    crate::error::positive("period", period)?;
    let opts = |periods: usize| o.trajectory(periods, period, length);
    let mut y = crate::kinematics::trajectory::initial_state();
    let mut all: Option<Trajectory> = None;
    let mut section: Vec<SectionPoint> = Vec::new();
    let (mut done, mut fate, mut stopped) = (0usize, Fate::Undecided, None);
    while done < o.max_periods {
        let n = o.chunk.min(o.max_periods - done);
        let t0 = done as f64 * period;
        let part = simulate_from(model, act, dofs, &opts(n), y, t0, &mut |i, _| {
            progress(
                done * o.samples_per_period + i,
                o.max_periods * o.samples_per_period,
            )
        })?;
        let after = section
            .last()
            .map_or(f64::NEG_INFINITY, |s| s.time + 1e-12 * period);
        // Crossings inside this chunk (its first sample is the last of the previous).
        section.extend(crossings(&part, wall, after));
        let next = end_state(&part);
        stopped = part.stopped.clone();
        all = Some(match all {
            None => part,
            Some(mut a) => {
                a.samples.extend(part.samples.into_iter().skip(1));
                a.stats.accepted += part.stats.accepted;
                a.stats.rejected += part.stats.rejected;
                a.stats.evaluations += part.stats.evaluations;
                a.stopped = part.stopped;
                a
            }
        });
        done += n;
        if let Some(m) = &stopped {
            // The whole periods integrated before the stop (not the chunk's).
            let end = all
                .as_ref()
                .and_then(|a| a.samples.last())
                .map_or(0.0, |s| s.time);
            done = ((end / period).floor() as usize).min(done);
            fate = fate_of(m);
            break;
        }
        if let [.., a, b] = section.as_slice()
            && (b.height - a.height).abs() < o.settle * length
            && (b.pitch - a.pitch).abs() < o.settle
        {
            fate = Fate::Settles;
            break;
        }
        y = next.ok_or_else(|| Error::NoConvergence("empty trajectory".into()))?;
    }
    let trajectory = all.ok_or_else(|| Error::NoConvergence("no periods integrated".into()))?;
    let fixed_point = if fate == Fate::Settles || fate == Fate::Undecided {
        match section.as_slice() {
            [.., a, b] => fixed_point(q, b, b.time - a.time, o).ok(),
            _ => None,
        }
    } else {
        None
    };
    Ok(Orbit {
        fate,
        stopped,
        section,
        fixed_point,
        trajectory,
        periods: done,
    })
}

/// The settled orbit's motion along the wall: 20 returns integrated from
/// the fixed point `f` (with `o`'s integrator settings), analysed by
/// [`crate::analysis::wall::wall_motion`] (turning rate, radius, speed).
pub fn settled_motion(
    q: &OrbitProblem<'_>,
    f: &FixedPoint,
    o: &OrbitOptions,
) -> Result<Option<crate::analysis::wall::WallMotion>> {
    let wall = q.wall;
    let tr = simulate_from(
        q.model,
        q.act,
        q.dofs,
        &o.trajectory(20, q.period, q.length),
        state_at(wall, f.height, f.pitch),
        0.0,
        &mut |_, _| {},
    )?;
    Ok(crate::analysis::wall::wall_motion(
        &tr,
        wall,
        o.samples_per_period,
    ))
}

/// `P(x)`: one return from `(h, θ, χ = 0)`.
fn section_map(
    q: &OrbitProblem<'_>,
    x: Vector2<f64>,
    ret: f64,
    o: &OrbitOptions,
) -> Result<(Vector2<f64>, f64)> {
    let OrbitProblem {
        model,
        wall,
        act,
        dofs,
        length,
        ..
    } = *q;
    let opts = TrajectoryOptions {
        duration: 1.5 * ret,
        intervals: 3 * o.samples_per_period,
        tolerances: Tolerances {
            rtol: 1e-11,
            atol: 1e-14,
        },
        length_scale: length,
        sampling: Sampling::OnSteps,
    };
    let t = simulate_from(
        model,
        act,
        dofs,
        &opts,
        state_at(wall, x[0], x[1]),
        0.0,
        &mut |_, _| {},
    )?;
    if let Some(m) = &t.stopped {
        return Err(Error::Contact(m.clone()));
    }
    let c = crossings(&t, wall, 1e-9 * ret);
    let p = c.first().ok_or_else(|| {
        Error::NoConvergence("no return to the section within 1.5 returns".into())
    })?;
    Ok((Vector2::new(p.height, p.pitch), p.time))
}

/// Newton's method on `P(x) − x` from the section point `s`.
fn fixed_point(
    q: &OrbitProblem<'_>,
    s: &SectionPoint,
    ret: f64,
    o: &OrbitOptions,
) -> Result<FixedPoint> {
    let length = q.length;
    let mut x = Vector2::new(s.height, s.pitch);
    let scale = Vector2::new(length, 1.0);
    let d = 1e-5;
    for _ in 0..10 {
        let (px, rt) = section_map(q, x, ret, o)?;
        let mut j = Matrix2::zeros();
        for k in 0..2 {
            let mut xk = x;
            xk[k] += d * scale[k];
            let (pk, _) = section_map(q, xk, ret, o)?;
            j.set_column(k, &((pk - px) / (d * scale[k])));
        }
        let f = px - x;
        let res = (f[0] / length).abs().max(f[1].abs());
        let eig = j.complex_eigenvalues();
        let eigenvalues = [[eig[0].re, eig[0].im], [eig[1].re, eig[1].im]];
        if res < 1e-9 {
            return Ok(FixedPoint {
                height: x[0],
                pitch: x[1],
                residual: res,
                stable: eig.iter().all(|e| e.norm() < 1.0),
                eigenvalues,
                return_time: rt,
            });
        }
        let step = (j - Matrix2::identity())
            .try_inverse()
            .ok_or_else(|| Error::Singular("DP − I at the orbit".into()))?
            * f;
        x -= step;
    }
    Err(Error::NoConvergence(
        "Newton's method on the section map did not converge".into(),
    ))
}
