//! Brownian dynamics next to a plane wall with the wall table model: the
//! mobility depends on the height and the tilt, so the overdamped Langevin
//! equation gains the Itô drift `kT ∇·M`.
//!
//! # The equation
//! Generalised coordinates `x = [r; φ]`: the body centre's lab position and
//! a lab-frame rotation vector (an increment `Δφ` turns the swimmer as
//! `Q ← exp(Δφ) Q`). With the lab-frame rigid mobility `M(x)` (6×6, about
//! the body centre), the deterministic velocity `v(x)` (the force balance
//! with the external loads, [`crate::swim::solve_loaded`]; `M F` for a
//! rigid body) and `k_B T`, the Itô equation is (Delong, Balboa Usabiaga &
//! Donev 2015, J. Chem. Phys. 143, 144107, eq. 11; derivatives along
//! rotations are the Lie derivatives `d/dε M(exp(ε e_j) Q)`)
//!
//! ```text
//! dx = v dt + kT (∇·M) dt + √(2 kT) M^½ dW,    (∇·M)_i = Σ_j ∂_j M_ij .
//! ```
//! Its equilibrium, without a motor, is the Gibbs–Boltzmann density
//! `∝ exp(−U/kT)`. Without the drift the equation's equilibrium differs:
//! for a sphere's height `∝ exp(−U/kT)/M⊥(h)` (zero flux of its
//! Fokker–Planck equation), the walkers piling up next to the wall where
//! `M⊥ → 0` (shown in `tests/brownian_wall.rs`).
//!
//! # The drift: the table's own derivatives
//! `M = R⁻¹` on the free coordinates, so `∂_j M = −M (∂_j R) M`. The lab
//! rigid resistance is `R = 𝒲 R̃(h, θ, χ) 𝒲ᵀ` ([`crate::hydro::wall_table`]:
//! `W` the wall frame, `𝒲 = diag(W, W)`, `R̃` the table's rigid block sum
//! in that frame, `χ = β + ψ`), and the table's interpolant is
//! differentiated exactly ([`WallTable::interpolate_with_derivatives`]):
//!
//! * translation `r_j`: `∂_j R = n_j 𝒲 ∂_h R̃ 𝒲ᵀ` (only the height changes);
//! * rotation `φ_j`: `∂_j R = 𝒲' R̃ 𝒲ᵀ + 𝒲 R̃ 𝒲'ᵀ + 𝒲 (θ' ∂_θ R̃ + β' ∂_χ R̃) 𝒲ᵀ`,
//!   where `W'`, `θ'`, `β'` are the pose's rates under the turn, found by
//!   central differences of the pose geometry alone (step 1e-6 rad; error
//!   ~1e-12, no table evaluation).
//!
//! One interpolation per step gives the mobility, the noise and the drift
//! (no random finite differences: their variance would need millions of
//! samples to prove the drift to 1e-3; the analytic derivative is checked
//! against central differences of `M` itself in the tests). It reads only
//! the swimmer's columns `R Q` and the symmetric part of the rigid data
//! ([`crate::hydro::wall_table::resistance_on_swimmer_motions`]). The tail phase
//! `ψ` is held fixed in the derivatives: it advances deterministically.
//!
//! # The step
//! Euler–Maruyama (weak order 1) with the phase at the midpoint, as the
//! free-space scheme ([`crate::kinematics::brownian`]):
//!
//! ```text
//! ψ½ = ψ + ½ ω_m Δt,   evaluated at (r, Q, ψ½) and t + ½Δt:
//! Δx = v Δt + kT (∇·M) Δt + √(2 kT Δt) L ξ,   L Lᵀ = M,  ξ ~ N(0, I)
//! r ← r + Δr,  Q ← exp(Δφ) Q,  ψ ← ψ + ω_m Δt
//! ```
//! with `ω_m` the motor rate of the last evaluation.
//!
//! # Degrees of freedom
//! All six free, or every rotation frozen (then `Q` never changes, and the
//! frozen translations are fixed lab directions): masks under which the
//! free coordinates do not turn with the swimmer, so that `∂_j M = −M ∂_j R M`
//! holds on them. Others are refused.
//!
//! # Where the table ends
//! A walker whose state the table cannot serve stops there, with its fate —
//! [`Fate::Escaped`] above the table's top (out of the wall's influence to
//! its accuracy), [`Fate::ReachedWall`] closer than the table resolves (the
//! rule of the deterministic wall model, [`crate::error::Error::Contact`]),
//! [`Fate::PitchRange`] at a pitch outside the table's range — except that
//! a table whose floor is the body's own contact with the wall (a sphere's
//! exact table, [`Floor::Reflect`]) reflects the height at the floor
//! (a hard wall: the Gibbs–Boltzmann law then holds above it).

use crate::error::{Error, Result, all_finite};
use crate::external::ExternalLoads;
use crate::hydro::bem::PlaneWall;
use crate::hydro::bem::swimmer::rotate12;
use crate::hydro::wall_table::{
    Cell, Derivatives, WallPose, WallTable, resistance_on_swimmer_motions,
};
use crate::hydro::{Configuration, GrandResistance, Matrix6, Matrix12, rot_x};
use crate::kinematics::brownian::{mobility, noise_factor, rigid_resistance, tumble};
use crate::swim::{Actuation, DofMask, solve_loaded};
use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp, StandardNormal};
use std::sync::Arc;

/// Whether the swimmer's motor runs.
// One value per ensemble: boxing the actuation would only add an
// indirection to every step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// The swimmer: body and tail under the motor's law.
    Swimmer(Actuation),
    /// One rigid body (motor stopped, or a body alone): `v = M F`.
    Rigid,
}

/// What happens below the table's lowest height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Floor {
    /// The walker stops ([`Fate::ReachedWall`]): the floor is where the
    /// mesh stops resolving the gap, not a contact.
    Stop,
    /// The height is reflected at the floor: the floor is the body's
    /// contact with the wall (a hard wall).
    Reflect,
}

/// A swimmer or body above a wall, with everything its Brownian steps need.
#[derive(Debug, Clone)]
pub struct WallBrownian {
    /// The table (`R/μ` in the wall frame).
    pub table: Arc<WallTable>,
    /// The wall (lab frame).
    pub wall: PlaneWall,
    /// Viscosity.
    pub mu: f64,
    /// Motor running or rigid.
    pub motion: Motion,
    /// Free degrees of freedom (swimmer frame).
    pub dofs: DofMask,
    /// External loads (gravity, a magnet in a field).
    pub loads: ExternalLoads,
    /// The rule at the table's floor.
    pub floor: Floor,
}

/// The local dynamics at a configuration (lab frame, about the body centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Deterministic `v = [U; Ω]`.
    pub velocity: Vector6<f64>,
    /// Motor rate `ω_m` (rad per time unit; 0 rigid).
    pub motor_rate: f64,
    /// Mobility `M` (zero rows and columns where frozen).
    pub mobility: Matrix6,
    /// `L` with `L Lᵀ = M`.
    pub noise: Matrix6,
    /// `∇·M` (per unit length for the translations, per radian for the rotations).
    pub divergence: Vector6<f64>,
}

/// Step of the pose differences along rotations (rad).
const TURN: f64 = 1e-6;

fn big6(w: &Matrix3<f64>) -> Matrix6 {
    let mut b = Matrix6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0).copy_from(w);
    b.fixed_view_mut::<3, 3>(3, 3).copy_from(w);
    b
}

fn rigid(m: &Matrix12, mu: f64) -> Matrix6 {
    rigid_resistance(&GrandResistance(*m)) * mu
}

fn turned(c: &Configuration, axis: usize, angle: f64) -> Configuration {
    let v = Vector3::ith(axis, angle);
    Configuration {
        orientation: UnitQuaternion::from_scaled_axis(v) * c.orientation,
        ..*c
    }
}

impl WallBrownian {
    /// Refuse degrees of freedom the scheme cannot take (module docs).
    pub fn check(&self) -> Result<()> {
        let d = self.dofs.0;
        let rotations_frozen = !d[3] && !d[4] && !d[5];
        if !(d.iter().all(|&f| f) || rotations_frozen) {
            return Err(Error::input(
                "model.dofs",
                format!(
                    "Brownian motion near a wall takes all six degrees of freedom (\"6\") or translations only (rotations frozen); got {}",
                    self.dofs.label()
                ),
            ));
        }
        crate::error::positive("fluid.viscosity", self.mu)?;
        Ok(())
    }

    /// The lab-frame rigid resistance at `c` (for tests and references).
    pub fn lab_resistance(&self, cell: &mut Cell, c: &Configuration) -> Result<Matrix6> {
        let pose = WallPose::of(c, &self.wall);
        let chi = pose.body_roll + c.tail_phase;
        let r = self
            .table
            .interpolate_in(cell, pose.height, pose.pitch, chi)?;
        let w = big6(&pose.frame);
        let rl = w * rigid(&r, self.mu) * w.transpose();
        Ok(0.5 * (rl + rl.transpose()))
    }

    /// The lab-frame mobility at `c` (masked as [`mobility`]).
    pub fn lab_mobility(&self, cell: &mut Cell, c: &Configuration) -> Result<Matrix6> {
        let rl = self.lab_resistance(cell, c)?;
        let q6 = big6(&c.orientation.to_rotation_matrix().into_inner());
        Ok(q6 * mobility(&(q6.transpose() * rl * q6), &self.dofs)? * q6.transpose())
    }

    /// The local dynamics at `c` and time `t` (module docs).
    pub fn evaluate(&self, cell: &mut Cell, t: f64, c: &Configuration) -> Result<Evaluation> {
        let pose = WallPose::of(c, &self.wall);
        let chi = pose.body_roll + c.tail_phase;
        let swimmer = matches!(self.motion, Motion::Swimmer(_));
        let d =
            self.table
                .interpolate_with_derivatives(cell, pose.height, pose.pitch, chi, swimmer)?;
        let rt = d.rigid * self.mu;
        let w = big6(&pose.frame);
        let rl = w * rt * w.transpose();
        let rl = 0.5 * (rl + rl.transpose());
        let q = c.orientation.to_rotation_matrix().into_inner();
        let q6 = big6(&q);
        let (ms, ls) = mobility_and_factor(&(q6.transpose() * rl * q6), &self.dofs)?;
        let m = q6 * ms * q6.transpose();
        let noise = q6 * ls;
        let div = self.drift_divergence(c, &w, &d, &rt, &m);
        // The deterministic motion (swimmer frame, then lab).
        let loads = self.loads.at(t, c);
        let (qs, rate) = match self.motion {
            Motion::Swimmer(act) => {
                // The table's columns on the swimmer's motions: the same
                // balance as the full R (resistance_on_swimmer_motions).
                let r = resistance_on_swimmer_motions(&d.columns) * self.mu;
                let r12 = rotate12(&r, &rot_x(-pose.body_roll));
                let s = solve_loaded(&GrandResistance(r12), &act, &self.dofs, &loads)?;
                let (u, o) = (s.velocity, s.angular_velocity);
                (Vector6::new(u.x, u.y, u.z, o.x, o.y, o.z), s.motor_rate)
            }
            Motion::Rigid => (ms * loads.total(), 0.0),
        };
        let ev = Evaluation {
            velocity: q6 * qs,
            motor_rate: rate,
            mobility: m,
            noise,
            divergence: div,
        };
        all_finite("near-wall mobility", ev.mobility.as_slice())?;
        all_finite("near-wall drift", ev.divergence.as_slice())?;
        all_finite("near-wall velocity", ev.velocity.as_slice())?;
        Ok(ev)
    }

    /// `(∇·M)_i = Σ_j ∂_j M_ij` from the table's derivatives (module docs):
    /// with `∂_j M = −M (∂_j R) M`, `∇·M = −M Σ_j (∂_j R) m_j`, `m_j` the
    /// `j`-th column of `M`, so only products of matrices with vectors are
    /// formed, from the symmetric parts the table returns (`M` is
    /// symmetric, so only `sym ∂_j R` counts). `w` is `𝒲` at `c`, `rt` the
    /// rigid `μ sym R̃`. Along translations `∂_j R = n_j 𝒲 ∂_h R̃ 𝒲ᵀ`; along
    /// rotations, with `S = sym R̃`,
    /// `sym ∂_j R = 𝒲' S 𝒲ᵀ + 𝒲 S 𝒲'ᵀ + 𝒲 sym(θ' ∂_θ R̃ + β' ∂_χ R̃) 𝒲ᵀ`.
    fn drift_divergence(
        &self,
        c: &Configuration,
        w: &Matrix6,
        d: &Derivatives,
        rt: &Matrix6,
        m: &Matrix6,
    ) -> Vector6<f64> {
        let wt = w.transpose();
        let n = self.wall.normal;
        // Translations: Σ_j n_j (𝒲 ∂_h R̃ 𝒲ᵀ) m_j = 𝒲 ∂_h R̃ 𝒲ᵀ (M[:, 0..3] n).
        let mn: Vector6<f64> = m.fixed_columns::<3>(0) * n;
        let mut sum = w * (d.height * (wt * mn)) * self.mu;
        // With the rotations frozen their columns of M vanish: skip them.
        if self.dofs.0[3] {
            let s = rt;
            let (rp, rc) = (d.pitch * self.mu, d.roll * self.mu);
            for j in 3..6 {
                let (p, m_) = (
                    WallPose::of(&turned(c, j - 3, TURN), &self.wall),
                    WallPose::of(&turned(c, j - 3, -TURN), &self.wall),
                );
                let dw = (big6(&p.frame) - big6(&m_.frame)) / (2.0 * TURN);
                let dtheta = (p.pitch - m_.pitch) / (2.0 * TURN);
                let dbeta = wrap(p.body_roll - m_.body_roll) / (2.0 * TURN);
                let v = m.column(j).into_owned();
                let wv = wt * v;
                sum += dw * (s * wv)
                    + w * (s * (dw.transpose() * v))
                    + w * ((rp * dtheta + rc * dbeta) * wv);
            }
        }
        -(m * sum)
    }

    /// `∇·M` by central differences of [`WallBrownian::lab_mobility`] along
    /// the six lab coordinates (steps `length · step` and `step` rad): the
    /// independent reference of the drift ([`Evaluation::divergence`]).
    pub fn divergence_by_differences(
        &self,
        c: &Configuration,
        length: f64,
        step: f64,
    ) -> Result<Vector6<f64>> {
        let mut cell = Cell::default();
        let mut div = Vector6::zeros();
        for j in 0..6 {
            let at = |s: f64| -> Configuration {
                if j < 3 {
                    let mut p = *c;
                    p.position[j] += s * length;
                    p
                } else {
                    turned(c, j - 3, s)
                }
            };
            let h = if j < 3 { step * length } else { step };
            let mp = self.lab_mobility(&mut cell, &at(step))?;
            let mm = self.lab_mobility(&mut cell, &at(-step))?;
            for i in 0..6 {
                div[i] += (mp[(i, j)] - mm[(i, j)]) / (2.0 * h);
            }
        }
        Ok(div)
    }

    /// Why the table cannot serve `c`: its fate.
    /// One Euler–Maruyama step of `dt` from `c` at time `t` (the scheme of
    /// the module docs): the dynamics evaluated with the tail phase at
    /// mid-step (`ψ + ω_m Δt/2`, `rate` the motor rate of the last step),
    /// the displacement `v Δt + √(2kTΔt) L ξ + kT ∇·M Δt` (`ξ` six standard
    /// normals from `rng`; the drift with `noise.drift_kt`), the rotation
    /// applied as a rotation vector on the left; the floor's rule
    /// ([`Floor`]) after. On an error (a contact: the table cannot serve
    /// the mid-step configuration) `c` and `rate` are left as they were.
    /// The one step of [`run`]'s walkers and of the near-wall noisy
    /// [`crate::control::Simulator`].
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        cell: &mut Cell,
        rng: &mut ChaCha8Rng,
        c: &mut Configuration,
        rate: &mut f64,
        t: f64,
        dt: f64,
        noise: Noise,
    ) -> Result<()> {
        let mid = Configuration {
            tail_phase: c.tail_phase + 0.5 * *rate * dt,
            ..*c
        };
        let ev = self.evaluate(cell, t + 0.5 * dt, &mid)?;
        let xi: Vector6<f64> = Vector6::from_fn(|_, _| StandardNormal.sample(rng));
        let sigma = (2.0 * noise.kt * dt).sqrt();
        let mut dx = ev.velocity * dt + ev.noise * xi * sigma;
        if noise.drift_kt != 0.0 {
            dx += ev.divergence * (noise.drift_kt * dt);
        }
        c.position += Vector3::new(dx[0], dx[1], dx[2]);
        c.orientation =
            UnitQuaternion::from_scaled_axis(Vector3::new(dx[3], dx[4], dx[5])) * c.orientation;
        c.tail_phase += ev.motor_rate * dt;
        *rate = ev.motor_rate;
        if self.floor == Floor::Reflect {
            let floor = self.table.grid.heights[0];
            let h = self.wall.height(&c.position);
            if h < floor {
                c.position += self.wall.normal * (2.0 * (floor - h));
            }
        }
        Ok(())
    }

    fn fate_at(&self, c: &Configuration) -> Fate {
        let pose = WallPose::of(c, &self.wall);
        let g = &self.table.grid;
        if pose.height > g.heights[g.heights.len() - 1] {
            Fate::Escaped
        } else if pose.pitch < g.pitches[0] || pose.pitch > g.pitches[g.pitches.len() - 1] {
            Fate::PitchRange
        } else {
            Fate::ReachedWall
        }
    }
}

/// `M` (as [`mobility`]) and a factor `L Lᵀ = M`. With every coordinate
/// free (or every translation, rotations frozen) on the stack from one
/// Cholesky factor `R = C Cᵀ`: `M = C⁻ᵀ C⁻¹`, `L = C⁻ᵀ`; other masks by
/// the general routines.
fn mobility_and_factor(r: &Matrix6, dofs: &DofMask) -> Result<(Matrix6, Matrix6)> {
    let singular = || {
        Error::Singular(
            "the near-wall rigid resistance is not positive definite on the free degrees of freedom".into(),
        )
    };
    if dofs.0 == [true; 6] {
        let c = r.cholesky().ok_or_else(singular)?;
        let l = c.l().try_inverse().ok_or_else(singular)?.transpose();
        return Ok((l * l.transpose(), l));
    }
    if dofs.0 == [true, true, true, false, false, false] {
        let c = r
            .fixed_view::<3, 3>(0, 0)
            .into_owned()
            .cholesky()
            .ok_or_else(singular)?;
        let l3 = c.l().try_inverse().ok_or_else(singular)?.transpose();
        let (mut m, mut l) = (Matrix6::zeros(), Matrix6::zeros());
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(l3 * l3.transpose()));
        l.fixed_view_mut::<3, 3>(0, 0).copy_from(&l3);
        return Ok((m, l));
    }
    let m = mobility(r, dofs)?;
    Ok((m, noise_factor(&m)?))
}

/// An angle difference wrapped to `(−π, π]`.
fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    a - TAU * ((a + PI) / TAU).floor()
}

/// How a walker's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fate {
    /// Still inside the table at the end of the run.
    Running,
    /// Rose above the table's top.
    Escaped,
    /// Came closer to the wall than the table resolves.
    ReachedWall,
    /// Its pitch left the table's range.
    PitchRange,
}

impl Fate {
    /// The name (`running`, `escaped`, `reached-wall`, `pitch-range`).
    pub fn name(self) -> &'static str {
        match self {
            Fate::Running => "running",
            Fate::Escaped => "escaped",
            Fate::ReachedWall => "reached-wall",
            Fate::PitchRange => "pitch-range",
        }
    }
}

/// Settings of a near-wall ensemble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallEnsembleOptions {
    /// Number of walkers.
    pub trajectories: usize,
    /// Output intervals (`samples + 1` samples per walker).
    pub samples: usize,
    /// Steps per output interval.
    pub steps_per_sample: usize,
    /// Step `Δt`.
    pub dt: f64,
    /// `k_B T`.
    pub kt: f64,
    /// Seed (walker `i` draws from ChaCha8 stream `i`).
    pub seed: u64,
    /// Tumbles per unit time (0: none).
    pub tumble_rate: f64,
    /// Include the drift `kT ∇·M` (`false` only to show that it is needed:
    /// the equilibrium is then wrong).
    pub drift: bool,
    /// Where every walker starts (tail phase included).
    pub start: Configuration,
}

/// A near-wall ensemble. Samples after a walker stopped are NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct WallEnsemble {
    /// Sample times.
    pub time: Vec<f64>,
    /// Lab positions `[walker][sample][xyz]`.
    pub position: Vec<f64>,
    /// Orientations (`w, x, y, z`) `[walker][sample][wxyz]`.
    pub quaternion: Vec<f64>,
    /// Walkers.
    pub trajectories: usize,
    /// Each walker's fate.
    pub fates: Vec<Fate>,
    /// When each walker stopped (the run's end for the running ones).
    pub end_times: Vec<f64>,
    /// Steps taken over the ensemble.
    pub steps: u64,
    /// Tumbles over the ensemble.
    pub tumbles: u64,
}

/// The thermal energy of a step ([`WallBrownian::step`]): `kT` of the
/// noise, and `kT` of the drift `kT ∇·M` (the same, or 0 to leave the
/// drift out: the test that shows it is needed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// `kT` of the noise `√(2kTΔt) L ξ` (energy).
    pub kt: f64,
    /// `kT` of the drift term.
    pub drift_kt: f64,
}

/// Run a near-wall ensemble in parallel (rayon; one cell cache per walker).
/// `go` is called after each walker and stops the run when it returns
/// `false` ([`Error::Cancelled`]).
pub fn run(
    model: &WallBrownian,
    o: &WallEnsembleOptions,
    go: &(dyn Fn() -> bool + Sync),
) -> Result<WallEnsemble> {
    use rayon::prelude::*;
    model.check()?;
    if o.trajectories == 0 {
        return Err(Error::input("trajectories", "must be at least 1"));
    }
    if o.steps_per_sample == 0 || o.samples == 0 {
        return Err(Error::input(
            "samples",
            "need at least one output interval of one step",
        ));
    }
    crate::error::positive("dt", o.dt)?;
    crate::error::non_negative("thermal.kT", o.kt)?;
    crate::error::non_negative("thermal.tumble_rate", o.tumble_rate)?;
    if o.tumble_rate > 0.0 && !model.dofs.0[3] {
        return Err(Error::input(
            "thermal.tumble_rate",
            "tumbles turn the swimmer, whose rotations are frozen here",
        ));
    }
    let n_t = o
        .samples
        .checked_add(1)
        .ok_or_else(|| Error::input("samples", "too many"))?;
    let overflow = || Error::input("trajectories", "trajectories × samples overflows");
    let pos_len = o
        .trajectories
        .checked_mul(n_t)
        .and_then(|v| v.checked_mul(3))
        .ok_or_else(overflow)?;
    let quat_len = pos_len / 3 * 4;
    // The start must be servable (else every walker stops at once).
    model
        .evaluate(&mut Cell::default(), 0.0, &o.start)
        .map_err(|e| match e {
            Error::Contact(m) => Error::input("start", format!("the table cannot serve it: {m}")),
            e => e,
        })?;
    let mut position = vec![f64::NAN; pos_len];
    let mut quaternion = vec![f64::NAN; quat_len];
    let out: Result<Vec<(Fate, f64, u64, u64)>> = position
        .par_chunks_mut(n_t * 3)
        .zip(quaternion.par_chunks_mut(n_t * 4))
        .enumerate()
        .map(|(i, (p, q))| {
            let r = walk(model, o, i as u64, p, q)?;
            if go() { Ok(r) } else { Err(Error::Cancelled) }
        })
        .collect();
    let out = out?;
    let h = o.dt * o.steps_per_sample as f64;
    Ok(WallEnsemble {
        time: (0..n_t).map(|k| h * k as f64).collect(),
        position,
        quaternion,
        trajectories: o.trajectories,
        fates: out.iter().map(|r| r.0).collect(),
        end_times: out.iter().map(|r| r.1).collect(),
        steps: out.iter().map(|r| r.2).sum(),
        tumbles: out.iter().map(|r| r.3).sum(),
    })
}

/// One walker: `(fate, end time, steps, tumbles)`.
fn walk(
    model: &WallBrownian,
    o: &WallEnsembleOptions,
    index: u64,
    pos: &mut [f64],
    quat: &mut [f64],
) -> Result<(Fate, f64, u64, u64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    rng.set_stream(index);
    let clock = if o.tumble_rate > 0.0 {
        Some(
            Exp::new(o.tumble_rate)
                .map_err(|e| Error::input("thermal.tumble_rate", e.to_string()))?,
        )
    } else {
        None
    };
    let mut next_tumble = clock.map_or(f64::INFINITY, |c| c.sample(&mut rng));
    let mut cell = Cell::default();
    let mut c = o.start;
    let mut rate = model.evaluate(&mut cell, 0.0, &c)?.motor_rate;
    let kt = if o.drift { o.kt } else { 0.0 };
    let store = |k: usize, c: &Configuration, pos: &mut [f64], quat: &mut [f64]| {
        pos[3 * k..3 * k + 3].copy_from_slice(c.position.as_slice());
        let v = c.orientation.as_ref().coords; // (i, j, k, w)
        quat[4 * k..4 * k + 4].copy_from_slice(&[v[3], v[0], v[1], v[2]]);
    };
    store(0, &c, pos, quat);
    let (mut steps, mut tumbles) = (0u64, 0u64);
    for k in 1..=o.samples {
        for _ in 0..o.steps_per_sample {
            let t = steps as f64 * o.dt;
            let noise = Noise {
                kt: o.kt,
                drift_kt: kt,
            };
            match model.step(&mut cell, &mut rng, &mut c, &mut rate, t, o.dt, noise) {
                Ok(()) => {}
                Err(Error::Contact(_)) => {
                    let mid = Configuration {
                        tail_phase: c.tail_phase + 0.5 * rate * o.dt,
                        ..c
                    };
                    return Ok((model.fate_at(&mid), t, steps, tumbles));
                }
                Err(e) => return Err(e),
            }
            steps += 1;
            if let Some(clk) = &clock {
                let now = steps as f64 * o.dt;
                while next_tumble <= now {
                    c.orientation *= tumble(&mut rng);
                    tumbles += 1;
                    next_tumble += clk.sample(&mut rng);
                }
            }
        }
        c.orientation.renormalize_fast();
        store(k, &c, pos, quat);
    }
    Ok((Fate::Running, steps as f64 * o.dt, steps, tumbles))
}
