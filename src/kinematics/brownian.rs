//! Overdamped Langevin (Brownian) dynamics of the swimmer as a rigid
//! assembly, and ensembles of such trajectories.
//!
//! # The equations
//! The motor keeps the tail's rate relative to the body, so thermal forces
//! move the swimmer's six rigid degrees of freedom `q = [U; Ω]` (swimmer
//! frame, about the body centre). Their mobility is the inverse of the
//! rigid resistance `R_rig = Pᵀ R P`, `P = [I; I]` (12×6: body and tail
//! share the motion), restricted to the free degrees of freedom (a frozen
//! one has zero mobility): `M = R_rig,ff⁻¹`. The fluctuation–dissipation
//! theorem (Einstein; Brenner 1967, J. Colloid Interface Sci. 23, 407) gives
//! body-frame displacements over `Δt` with covariance `2 kT M Δt`. `M`
//! depends on the tail phase `ψ` only: in free space the resistance in the
//! swimmer frame does not depend on the position or orientation, and `ψ`
//! advances deterministically at the motor rate. The noise is therefore
//! additive in the body frame and needs no drift term (a position-dependent
//! mobility, as near a wall, adds `kT ∇·M`; see the module's last section).
//!
//! A step `n → n+1` (body-frame `d = [d_U; d_Ω]`, lab position `r`, unit
//! quaternion `Q` of the swimmer frame, tail phase `ψ`):
//!
//! ```text
//! ψ½      = ψ_n + ½ ω_m(ψ_n) Δt
//! d       = q(ψ½) Δt + √(2 kT Δt) L(ψ½) ξ,     ξ ~ N(0, I₆),  L Lᵀ = M(ψ½)
//! r_{n+1} = r_n + Q_n exp(½ d_Ω) d_U
//! Q_{n+1} = Q_n exp(d_Ω)
//! ψ_{n+1} = ψ_n + ω_m(ψ½) Δt
//! ```
//! with `q(ψ)`, `ω_m(ψ)` the deterministic force-free solution ([`crate::swim`]) and
//! `exp` the rotation by a rotation vector (body frame: right multiplication).
//!
//! * The orientation update is a Gaussian random rotation: its generator is
//!   `Σ D_ij J_i J_j` with `D = kT M_ΩΩ`, the rotational diffusion operator
//!   on SO(3) (Favro 1960, Phys. Rev. 119, 53), so the orientation needs no
//!   drift; the scheme is weakly first order (Höfling & Straube 2024,
//!   arXiv:2403.04501, for the isotropic case). For an isotropic body the
//!   one-step correlation is `(1 + 2(1 − s²) e^{−s²/2})/3` with
//!   `s² = 2 D Δt` against the exact `e^{−s²}`: a relative bias of the
//!   decay rate of `D Δt / 6`.
//! * The translation is turned by the half rotation (the geodesic
//!   midpoint), not by `Q_n`: the translational noise of a tracking point
//!   off the centre of mobility is correlated with the rotational noise, and
//!   the midpoint reproduces the exact mean drift `kT (D_ΩΩ − tr D_ΩΩ) d` of
//!   such a point (`d` its offset), to first order in `Δt`; `Q_n` alone
//!   would give none.
//! * Without noise the step is the explicit midpoint rule on the rotation
//!   group: second order for the deterministic swimming.
//!
//! Weak order 1 overall (Euler–Maruyama in the body frame).
//!
//! # Run-and-tumble
//! Tumbles form a Poisson process of rate `λ` (exponential waiting times,
//! applied at the end of the step they fall in). A tumble turns the swimmer
//! by `θ` about a body-frame axis `(0, cos φ, sin φ)` perpendicular to its
//! own, `φ` uniform, `θ` with density `(1 + cos θ) sin θ / 2` (so
//! `cos θ = 2√u − 1` for uniform `u`; mean `3π/8` = 67.5°, Berg & Brown
//! 1972's 68°, and `⟨cos θ⟩ = 1/3`).
//!
//! # Random streams
//! Trajectory `i` draws from ChaCha8 with the ensemble's seed and stream `i`
//! (counter-based: the same numbers whatever the thread that runs it), so an
//! ensemble is bit-identical for any thread count.
//!
//! # Walls: [`crate::kinematics::brownian_wall`]
//! Near a wall `M` depends on the height and the tilt; the Itô equation
//! then has the drift `kT ∇·M`, which the wall table model supplies by
//! differentiating its interpolant (Delong et al. 2015, J. Chem. Phys.
//! 143, 144107, for the equation).

use crate::error::{Error, Result, all_finite};
use crate::hydro::{GrandResistance, Hydrodynamics, Matrix6};
use crate::swim::{Actuation, DofMask, solve};
use nalgebra::{DMatrix, UnitQuaternion, Vector3, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp, StandardNormal};

/// `R_rig = Pᵀ R P` (6×6, `P = [I; I]`): the resistance of body and tail
/// moving together as one rigid body, about the body centre.
pub fn rigid_resistance(r: &GrandResistance) -> Matrix6 {
    let m = &r.0;
    let mut out = Matrix6::zeros();
    for i in 0..6 {
        for j in 0..6 {
            out[(i, j)] = m[(i, j)] + m[(i, j + 6)] + m[(i + 6, j)] + m[(i + 6, j + 6)];
        }
    }
    out
}

/// Relative asymmetry `‖R − Rᵀ‖ / ‖R‖` (Frobenius) of a resistance: zero
/// in exact Stokes flow (Lorentz reciprocity), the discretisation error's
/// share for a boundary-integral matrix.
pub fn asymmetry(r: &Matrix6) -> f64 {
    (r - r.transpose()).norm() / r.norm().max(f64::MIN_POSITIVE)
}

/// Mobility `M` of the free degrees of freedom: the inverse of the
/// symmetric part of `r` on the free rows and columns, zero elsewhere.
/// The symmetric part, because the fluctuation–dissipation theorem needs a
/// symmetric positive definite resistance; a boundary-integral matrix is
/// symmetric up to its discretisation error ([`asymmetry`]).
pub fn mobility(r: &Matrix6, dofs: &DofMask) -> Result<Matrix6> {
    let free: Vec<usize> = (0..6).filter(|&i| dofs.0[i]).collect();
    let sym = 0.5 * (r + r.transpose());
    let sub = DMatrix::from_fn(free.len(), free.len(), |i, j| sym[(free[i], free[j])]);
    let chol = sub.cholesky().ok_or_else(|| {
        Error::Singular(
            "the rigid resistance is not positive definite on the free degrees of freedom".into(),
        )
    })?;
    let inv = chol.inverse();
    let mut m = Matrix6::zeros();
    for (a, &i) in free.iter().enumerate() {
        for (b, &j) in free.iter().enumerate() {
            m[(i, j)] = inv[(a, b)];
        }
    }
    all_finite("mobility", m.as_slice())?;
    Ok(m)
}

/// Lower-triangular `L` with `L Lᵀ = m` for a symmetric positive
/// semi-definite `m` whose zero rows are frozen degrees of freedom (they
/// get zero rows in `L`).
pub fn noise_factor(m: &Matrix6) -> Result<Matrix6> {
    let free: Vec<usize> = (0..6).filter(|&i| m[(i, i)] != 0.0).collect();
    let sub = DMatrix::from_fn(free.len(), free.len(), |i, j| m[(free[i], free[j])]);
    let l = sub
        .cholesky()
        .ok_or_else(|| Error::Singular("the mobility is not positive definite".into()))?
        .l();
    let mut out = Matrix6::zeros();
    for (a, &i) in free.iter().enumerate() {
        for (b, &j) in free.iter().enumerate() {
            out[(i, j)] = l[(a, b)];
        }
    }
    Ok(out)
}

/// The centre of mobility and the translational mobility there.
///
/// Moving the reference point from the body centre `O` to `P = O + d`
/// (swimmer frame): `U_O = U_P + [d]× Ω` and `T_P = T_O − [d]× F`, so
/// `M_P = A M Aᵀ` with `A = [[I, −[d]×], [0, I]]`, and
/// `tr M_P,UU = tr M_UU − 2 w·d + dᵀ (tr C · I − C) d` with `C = M_ΩΩ` and
/// `w_k = tr([e_k]× M_ΩU)`. Its minimum, at `d* = (tr C · I − C)⁻¹ w`, is
/// the centre of mobility (Harvey & García de la Torre 1980,
/// Macromolecules 13, 960: the point where the coupling is symmetric),
/// whose translational diffusion `kT tr M_P,UU / 3` is the long-time one of
/// every tracking point of a passive body: a point off the centre adds the
/// bounded `|Q(t) d − Q(0) d|²` to its MSD (Delong et al. 2015). Returns
/// `(d*, tr M_P,UU)`; `d* = 0` when the rotations are frozen.
pub fn centre_of_mobility(m: &Matrix6) -> (Vector3<f64>, f64) {
    let c = m.fixed_view::<3, 3>(3, 3).into_owned();
    let b = m.fixed_view::<3, 3>(3, 0).into_owned();
    let tr_uu = m[(0, 0)] + m[(1, 1)] + m[(2, 2)];
    let w = Vector3::from_fn(|k, _| (crate::hydro::skew(&Vector3::ith(k, 1.0)) * b).trace());
    let a = nalgebra::Matrix3::identity() * c.trace() - c;
    match a.try_inverse() {
        Some(inv) if c.trace() > 0.0 => {
            let d = inv * w;
            (d, tr_uu - w.dot(&d))
        }
        _ => (Vector3::zeros(), tr_uu),
    }
}

/// The swimmer's local dynamics at a tail phase: deterministic velocity,
/// motor rate and mobility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Local {
    /// Deterministic `q = [U; Ω_b]` (swimmer frame, about the body centre).
    pub velocity: Vector6<f64>,
    /// Motor rate `ω_m` (rad per time unit).
    pub motor_rate: f64,
    /// Mobility `M` of the rigid motions (zero rows and columns where frozen).
    pub mobility: Matrix6,
}

impl Local {
    /// A passive rigid body of resistance `r` (6×6 about the body centre):
    /// no motion of its own, no motor.
    pub fn passive(r: &Matrix6, dofs: &DofMask) -> Result<Local> {
        Ok(Local {
            velocity: Vector6::zeros(),
            motor_rate: 0.0,
            mobility: mobility(r, dofs)?,
        })
    }

    /// The swimmer of grand resistance `r`: the force-free solution and the
    /// rigid mobility.
    pub fn swimming(r: &GrandResistance, act: &Actuation, dofs: &DofMask) -> Result<Local> {
        let s = solve(r, act, dofs)?;
        let (u, w) = (s.velocity, s.angular_velocity);
        Ok(Local {
            velocity: Vector6::new(u.x, u.y, u.z, w.x, w.y, w.z),
            motor_rate: s.motor_rate,
            mobility: mobility(&rigid_resistance(r), dofs)?,
        })
    }
}

/// Where a step gets its [`Local`] dynamics.
// One value per ensemble, on the stack: boxing the larger variant would
// only add an indirection to every step.
#[allow(clippy::large_enum_variant)]
pub enum Drive<'a> {
    /// The phase-0 dynamics turned to the phase: `q(ψ) = Q q(0)`,
    /// `M(ψ) = Q M(0) Qᵀ`, `Q = diag(R_x(ψ), R_x(ψ))`, the motor rate
    /// constant. Exact for a model with the axial rotation symmetry and a
    /// DOF mask invariant under it ([`Hydrodynamics::axial_symmetry`],
    /// [`DofMask::invariant_under_x_turns`]), and for a passive body (motor
    /// rate 0: the phase stays 0).
    Turned(Local),
    /// A resistance and a force-free solve at every step.
    Direct {
        /// The model.
        model: &'a (dyn Hydrodynamics + Sync),
        /// Actuation.
        actuation: Actuation,
        /// Free degrees of freedom.
        dofs: DofMask,
    },
}

impl Drive<'_> {
    /// The local dynamics at phase `psi`.
    pub fn at(&self, psi: f64) -> Result<Local> {
        match self {
            Drive::Turned(l) => Ok(turned(l, psi)),
            Drive::Direct {
                model,
                actuation,
                dofs,
            } => {
                let r = model.resistance(&crate::hydro::Configuration::at_phase(psi))?;
                Local::swimming(&r, actuation, dofs)
            }
        }
    }
}

fn turned(l: &Local, psi: f64) -> Local {
    let q = crate::hydro::rot_x(psi);
    let mut big = Matrix6::zeros();
    big.fixed_view_mut::<3, 3>(0, 0).copy_from(&q);
    big.fixed_view_mut::<3, 3>(3, 3).copy_from(&q);
    Local {
        velocity: big * l.velocity,
        motor_rate: l.motor_rate,
        mobility: big * l.mobility * big.transpose(),
    }
}

/// Settings of an ensemble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnsembleOptions {
    /// Number of trajectories `N`.
    pub trajectories: usize,
    /// Output intervals: samples at `t_k = k · steps_per_sample · Δt`,
    /// `k = 0 … samples`.
    pub samples: usize,
    /// Integration steps per output interval.
    pub steps_per_sample: usize,
    /// Step `Δt` (time units).
    pub dt: f64,
    /// `k_B T` (force × length).
    pub kt: f64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Tumbles per unit time (0: none).
    pub tumble_rate: f64,
}

/// Bytes an ensemble's samples take (`N (samples + 1)` × 7 doubles), or
/// `None` on overflow.
pub fn storage_bytes(trajectories: usize, samples: usize) -> Option<u64> {
    (trajectories as u64)
        .checked_mul((samples as u64).checked_add(1)?)?
        .checked_mul(7 * 8)
}

/// An ensemble of trajectories, all from the lab origin, aligned with the
/// lab axes, tail phase 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Ensemble {
    /// Sample times (`samples + 1`).
    pub time: Vec<f64>,
    /// Lab positions of the body centre, `[trajectory][sample][xyz]` flat.
    pub position: Vec<f64>,
    /// Orientations (unit quaternions `w, x, y, z` of the swimmer frame in
    /// the lab), `[trajectory][sample][wxyz]` flat.
    pub quaternion: Vec<f64>,
    /// Number of trajectories.
    pub trajectories: usize,
    /// Tumbles over the whole ensemble.
    pub tumbles: u64,
    /// Integration steps over the whole ensemble.
    pub steps: u64,
}

/// Run an ensemble in parallel (rayon). `go` is called after each
/// trajectory and stops the run when it returns `false`
/// ([`Error::Cancelled`]).
pub fn run(
    drive: &Drive<'_>,
    opts: &EnsembleOptions,
    go: &(dyn Fn() -> bool + Sync),
) -> Result<Ensemble> {
    use rayon::prelude::*;
    let n_t = opts
        .samples
        .checked_add(1)
        .ok_or_else(|| Error::input("samples", "too many"))?;
    if opts.trajectories == 0 {
        return Err(Error::input("trajectories", "must be at least 1"));
    }
    if opts.steps_per_sample == 0 || opts.samples == 0 {
        return Err(Error::input(
            "samples",
            "need at least one output interval of one step",
        ));
    }
    crate::error::positive("dt", opts.dt)?;
    crate::error::non_negative("thermal.kT", opts.kt)?;
    crate::error::non_negative("thermal.tumble_rate", opts.tumble_rate)?;
    let total_steps = (opts.trajectories as u64)
        .checked_mul(opts.samples as u64)
        .and_then(|s| s.checked_mul(opts.steps_per_sample as u64))
        .ok_or_else(|| Error::input("trajectories", "trajectories × steps overflows"))?;
    let (pos_len, quat_len) = (
        opts.trajectories.checked_mul(n_t * 3),
        opts.trajectories.checked_mul(n_t * 4),
    );
    let (Some(pos_len), Some(quat_len)) = (pos_len, quat_len) else {
        return Err(Error::input(
            "trajectories",
            "trajectories × samples overflows",
        ));
    };
    let mut position = vec![0.0; pos_len];
    let mut quaternion = vec![0.0; quat_len];
    let tumbles: Result<Vec<u64>> = position
        .par_chunks_mut(n_t * 3)
        .zip(quaternion.par_chunks_mut(n_t * 4))
        .enumerate()
        .map(|(i, (p, q))| {
            let t = walk(drive, opts, i as u64, p, q)?;
            if go() { Ok(t) } else { Err(Error::Cancelled) }
        })
        .collect();
    let tumbles = tumbles?.iter().sum();
    all_finite("Brownian positions", &position)?;
    all_finite("Brownian orientations", &quaternion)?;
    let h = opts.dt * opts.steps_per_sample as f64;
    Ok(Ensemble {
        time: (0..n_t).map(|k| h * k as f64).collect(),
        position,
        quaternion,
        trajectories: opts.trajectories,
        tumbles,
        steps: total_steps,
    })
}

/// One trajectory into its sample slices; returns its tumble count.
fn walk(
    drive: &Drive<'_>,
    o: &EnsembleOptions,
    index: u64,
    pos: &mut [f64],
    quat: &mut [f64],
) -> Result<u64> {
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    rng.set_stream(index);
    let sigma = (2.0 * o.kt * o.dt).sqrt();
    // Noise factor at phase 0 (the turned drive rotates it: L(ψ) = Q L(0)).
    let turned0 = match drive {
        Drive::Turned(l) => Some((l.velocity, l.motor_rate, noise_factor(&l.mobility)?)),
        Drive::Direct { .. } => None,
    };
    let tumble_clock = if o.tumble_rate > 0.0 {
        Some(
            Exp::new(o.tumble_rate)
                .map_err(|e| Error::input("thermal.tumble_rate", e.to_string()))?,
        )
    } else {
        None
    };
    let mut next_tumble = tumble_clock.map_or(f64::INFINITY, |c| c.sample(&mut rng));
    let mut tumbles = 0u64;
    let mut r = Vector3::zeros();
    let mut q = UnitQuaternion::identity();
    let mut psi = 0.0f64;
    let store =
        |k: usize, r: &Vector3<f64>, q: &UnitQuaternion<f64>, pos: &mut [f64], quat: &mut [f64]| {
            pos[3 * k..3 * k + 3].copy_from_slice(r.as_slice());
            let c = q.as_ref().coords; // (i, j, k, w)
            quat[4 * k..4 * k + 4].copy_from_slice(&[c[3], c[0], c[1], c[2]]);
        };
    store(0, &r, &q, pos, quat);
    let mut step_index: u64 = 0;
    for k in 1..=o.samples {
        for _ in 0..o.steps_per_sample {
            let xi: Vector6<f64> = if sigma > 0.0 {
                Vector6::from_fn(|_, _| StandardNormal.sample(&mut rng))
            } else {
                Vector6::zeros()
            };
            let d = match &turned0 {
                Some((v0, rate, l0)) => {
                    let mid = psi + 0.5 * rate * o.dt;
                    psi += rate * o.dt;
                    let w = v0 * o.dt + l0 * xi * sigma;
                    let (s, c) = mid.sin_cos();
                    Vector6::new(
                        w[0],
                        c * w[1] - s * w[2],
                        s * w[1] + c * w[2],
                        w[3],
                        c * w[4] - s * w[5],
                        s * w[4] + c * w[5],
                    )
                }
                None => {
                    let rate0 = drive.at(psi)?.motor_rate;
                    let mid = drive.at(psi + 0.5 * rate0 * o.dt)?;
                    psi += mid.motor_rate * o.dt;
                    mid.velocity * o.dt + noise_factor(&mid.mobility)? * xi * sigma
                }
            };
            let rot = Vector3::new(d[3], d[4], d[5]);
            let half = UnitQuaternion::from_scaled_axis(0.5 * rot);
            r += q * (half * Vector3::new(d[0], d[1], d[2]));
            q = q * half * half;
            step_index += 1;
            if let Some(clock) = &tumble_clock {
                let now = step_index as f64 * o.dt;
                while next_tumble <= now {
                    q *= tumble(&mut rng);
                    tumbles += 1;
                    next_tumble += clock.sample(&mut rng);
                }
            }
        }
        q.renormalize_fast();
        store(k, &r, &q, pos, quat);
    }
    Ok(tumbles)
}

/// A tumble's rotation (body frame): angle `θ` with density
/// `(1 + cos θ) sin θ / 2` about `(0, cos φ, sin φ)`, `φ` uniform.
pub fn tumble(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let u: f64 = rng.random();
    let cos_theta = (2.0 * u.sqrt() - 1.0).clamp(-1.0, 1.0);
    let phi: f64 = rng.random::<f64>() * std::f64::consts::TAU;
    let axis = Vector3::new(0.0, phi.cos(), phi.sin());
    UnitQuaternion::from_scaled_axis(axis * cos_theta.acos())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tumble_angles_have_the_stated_moments() {
        // ⟨cos θ⟩ = 1/3 and ⟨θ⟩ = 3π/8 for the density (1 + cos θ) sin θ / 2.
        // 200,000 samples: standard errors 0.0013 (cos θ, variance 2/9) and
        // 0.0015 rad (θ); 5 σ tolerances.
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let (mut c, mut th) = (0.0, 0.0);
        for _ in 0..n {
            let e = tumble(&mut rng) * Vector3::x();
            c += e.x;
            th += e.x.clamp(-1.0, 1.0).acos();
        }
        let (c, th) = (c / n as f64, th / n as f64);
        assert!((c - 1.0 / 3.0).abs() < 0.0066, "⟨cos θ⟩ = {c}");
        assert!(
            (th - 3.0 * std::f64::consts::PI / 8.0).abs() < 0.0075,
            "⟨θ⟩ = {th}"
        );
    }

    #[test]
    fn centre_of_mobility_of_a_shifted_sphere() {
        // A sphere of mobility m_t I, m_r I centred at c = (0, 0.3, −0.2)
        // from the reference point: M_O = A(−c) M_c A(−c)ᵀ. The centre found
        // is c and the trace there 3 m_t.
        let (mt, mr) = (0.7, 2.0);
        let mut mc = Matrix6::zeros();
        for i in 0..3 {
            mc[(i, i)] = mt;
            mc[(i + 3, i + 3)] = mr;
        }
        let c = Vector3::new(0.0, 0.3, -0.2);
        let mut a = Matrix6::identity();
        // From the centre to O = c + (−c): A = [[I, −[−c]×], [0, I]].
        a.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&crate::hydro::skew(&c));
        let mo = a * mc * a.transpose();
        let (d, tr) = centre_of_mobility(&mo);
        assert!((d - c).norm() < 1e-12, "{d:?}");
        assert!((tr - 3.0 * mt).abs() < 1e-12);
        assert!(mo[(0, 0)] + mo[(1, 1)] + mo[(2, 2)] > tr + 0.1);
    }

    #[test]
    fn mobility_inverts_the_free_block() {
        let mut r = Matrix6::identity() * 2.0;
        r[(0, 3)] = 0.5;
        r[(3, 0)] = 0.5;
        let m = mobility(&r, &DofMask::ALL).unwrap();
        assert!((m * r - Matrix6::identity()).norm() < 1e-14);
        let frozen = mobility(&r, &DofMask([true, true, true, false, true, true])).unwrap();
        assert_eq!(frozen[(3, 3)], 0.0);
        assert!((frozen[(0, 0)] - 0.5).abs() < 1e-15);
        let l = noise_factor(&m).unwrap();
        assert!((l * l.transpose() - m).norm() < 1e-14);
    }
}
