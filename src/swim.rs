//! Force-free swimming, eqs. (1), (2) and (8), for any subset of the six
//! rigid-body degrees of freedom and both actuation conventions.
//!
//! Unknowns: the swimmer's translational velocity `U` and the body's angular
//! velocity `Ω_b` (swimmer frame, about the body centre). The tail shares
//! `U` and turns about the swimmer axis (through the origin) at the motor
//! rate `ω_m` relative to the body, so its angular velocity is
//! `Ω_t = Ω_b + ω_m e_x`.
//!
//! * [`ActuationFrame::Body`]: `ω_m = ω` is prescribed (motor rate), as in
//!   eq. (8): the tail moves with the swimmer plus `Ω_t = [ω 0 0]`.
//! * [`ActuationFrame::Lab`]: the tail's spin about `x` is prescribed in the
//!   lab frame, `e_x·Ω_t = ω` (the paper's CFD boundary condition, eq. 12);
//!   the body's counter-rotation `Ω_{b,x}` is free and `ω_m = ω − Ω_{b,x}`.
//!
//! Writing the parts' motions as `m = M q + e ω` (12-vector, `q = [U; Ω_b]`)
//! the total fluid wrench about the origin is `W = −Pᵀ R (M q + e ω)`, `P = [I; I]`.
//! Force-free swimming sets the free components of `W` to zero (eq. 1); a
//! frozen degree of freedom has zero velocity and an external constraint
//! force or torque equal to `−W` in that component.

pub use crate::config::ActuationFrame;
use crate::error::{Error, Result, all_finite};
use crate::hydro::{Configuration, ForceFree, GrandResistance, Hydrodynamics, Motion};
use nalgebra::{SMatrix, SVector, Vector3, Vector6};

/// Actuation of the tail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    /// `ω = 2πf` (rad/s), positive = right-handed about `+x`: the motor's
    /// prescribed rate under [`MotorLaw::Rate`]; under the other laws only
    /// the nominal drive frequency that sets a period (a rotating field's).
    pub omega: f64,
    /// Convention of a prescribed rate ([`MotorLaw::Rate`] only).
    pub frame: ActuationFrame,
    /// What the motor holds fixed.
    pub law: MotorLaw,
}

impl Actuation {
    /// A motor at the prescribed rate `omega` in `frame` (the paper's actuation).
    pub fn rate(omega: f64, frame: ActuationFrame) -> Self {
        Actuation {
            omega,
            frame,
            law: MotorLaw::Rate,
        }
    }
}

/// Most points a [`TorqueSpeed`] curve holds (a fixed size keeps
/// [`Actuation`] `Copy`; a motor curve is a handful of points).
pub const MAX_CURVE_POINTS: usize = 16;

/// A motor's torque–speed curve `τ(ω_m)`: torque on the tail about `+x`
/// (force × length) against the motor rate `ω_m` (rad/s), linear between
/// points and continued along the end segments beyond them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueSpeed {
    points: [(f64, f64); MAX_CURVE_POINTS],
    len: usize,
}

impl TorqueSpeed {
    /// A curve through `points` `(ω_m rad/s, τ)`: at least two, at most
    /// [`MAX_CURVE_POINTS`], rates strictly increasing, all finite.
    /// `field` names the config key in messages.
    pub fn new(field: &str, points: &[(f64, f64)]) -> Result<Self> {
        if points.len() < 2 || points.len() > MAX_CURVE_POINTS {
            return Err(Error::input(
                field,
                format!(
                    "needs 2 to {MAX_CURVE_POINTS} points [rate_hz, torque] (got {})",
                    points.len()
                ),
            ));
        }
        for (i, &(w, t)) in points.iter().enumerate() {
            if !w.is_finite() || !t.is_finite() {
                return Err(Error::input(field, format!("point {i} is not finite")));
            }
            if i > 0 && w <= points[i - 1].0 {
                return Err(Error::input(
                    field,
                    format!("rates must increase strictly (point {i})"),
                ));
            }
        }
        let mut p = [(0.0, 0.0); MAX_CURVE_POINTS];
        p[..points.len()].copy_from_slice(points);
        Ok(TorqueSpeed {
            points: p,
            len: points.len(),
        })
    }

    /// The points `(ω_m, τ)`.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points[..self.len]
    }

    /// `τ(ω_m)`, linear between points and along the end segments beyond.
    pub fn torque(&self, rate: f64) -> f64 {
        let p = self.points();
        let k = p
            .windows(2)
            .position(|w| rate <= w[1].0)
            .unwrap_or(p.len() - 2);
        let ((w0, t0), (w1, t1)) = (p[k], p[k + 1]);
        t0 + (t1 - t0) * (rate - w0) / (w1 - w0)
    }
}

/// What holds the tail's spin relative to the body.
// The curve's inline points (264 bytes) keep `Actuation` `Copy`; it is
// passed by reference and copied a few times per run, never per step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotorLaw {
    /// The rate `ω` is prescribed ([`Actuation::frame`] says in which frame).
    Rate,
    /// The motor's torque on the tail about `+x` is prescribed (the body
    /// feels its negative); the rate follows from the balance.
    Torque(f64),
    /// The torque follows the motor's curve at the rate it turns.
    Curve(TorqueSpeed),
    /// No motor: body and tail are one rigid body (a magnetically turned
    /// swimmer, or a passive one).
    Rigid,
}

/// External loads on the swimmer's parts: the wrench `[F; T]` exerted on
/// each part by everything but the fluid and the motor (a magnet in a
/// field, weight minus buoyancy, a user's wrench), swimmer frame, torques
/// about the body centre.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// On the body.
    pub body: Vector6<f64>,
    /// On the tail.
    pub tail: Vector6<f64>,
}

impl Loads {
    /// No external load (force-free, torque-free swimming).
    pub const NONE: Loads = Loads {
        body: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        tail: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// The wrench on the whole swimmer.
    pub fn total(&self) -> Vector6<f64> {
        self.body + self.tail
    }

    /// Whether every component is zero.
    pub fn is_none(&self) -> bool {
        self.body.iter().chain(self.tail.iter()).all(|v| *v == 0.0)
    }
}

/// Which rigid-body degrees of freedom are free: `[U_x, U_y, U_z, Ω_x, Ω_y, Ω_z]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DofMask(pub [bool; 6]);

impl DofMask {
    /// All six free.
    pub const ALL: DofMask = DofMask([true; 6]);
    /// Three translations and roll about `x` (the paper's CFD, section II.B).
    pub const FOUR: DofMask = DofMask([true, true, true, true, false, false]);

    /// Whether turns about `x` map the mask to itself: `ty`, `tz` both free
    /// or both frozen, and `ry`, `rz` likewise.
    pub fn invariant_under_x_turns(&self) -> bool {
        let d = self.0;
        d[1] == d[2] && d[4] == d[5]
    }

    /// Parse `"6"`, `"4"`, or a comma list of `tx, ty, tz, rx, ry, rz`.
    pub fn parse(s: &str) -> Result<Self> {
        match s.trim() {
            "6" => return Ok(Self::ALL),
            "4" => return Ok(Self::FOUR),
            _ => {}
        }
        let names = ["tx", "ty", "tz", "rx", "ry", "rz"];
        let mut m = [false; 6];
        for tok in s.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            match names.iter().position(|n| *n == tok) {
                Some(i) => m[i] = true,
                None => {
                    return Err(Error::input(
                        "model.dofs",
                        format!(
                            "unknown degree of freedom `{tok}`: use \"6\", \"4\" or a comma list of tx, ty, tz, rx, ry, rz"
                        ),
                    ));
                }
            }
        }
        if !m.iter().any(|&b| b) {
            return Err(Error::input("model.dofs", "no degree of freedom is free"));
        }
        Ok(DofMask(m))
    }

    /// Canonical text form.
    pub fn label(&self) -> String {
        if *self == Self::ALL {
            return "6".into();
        }
        if *self == Self::FOUR {
            return "4".into();
        }
        let names = ["tx", "ty", "tz", "rx", "ry", "rz"];
        names
            .iter()
            .zip(self.0)
            .filter(|(_, b)| *b)
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// Result of one force-free solve (swimmer frame, about the body centre).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwimState {
    /// Translational velocity `U` of swimmer (body and tail).
    pub velocity: Vector3<f64>,
    /// Body angular velocity `Ω_b` (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Tail angular velocity `Ω_t = Ω_b + ω_m e_x` (rad/s).
    pub tail_angular_velocity: Vector3<f64>,
    /// Motor rate `ω_m`: tail spin relative to the body (rad/s).
    pub motor_rate: f64,
    /// Force the fluid exerts on the body.
    pub body_force: Vector3<f64>,
    /// Torque the fluid exerts on the body (about the origin).
    pub body_torque: Vector3<f64>,
    /// Force the fluid exerts on the tail.
    pub tail_force: Vector3<f64>,
    /// Torque the fluid exerts on the tail (about the origin).
    pub tail_torque: Vector3<f64>,
    /// External constraint force holding the frozen translations (zero if all free).
    pub constraint_force: Vector3<f64>,
    /// External constraint torque holding the frozen rotations.
    pub constraint_torque: Vector3<f64>,
    /// Torque the motor exerts on the tail about `+x` (the body feels `−`): `−T_{t,x}`.
    pub motor_torque: f64,
    /// Mechanical power delivered by the motor, `motor_torque · ω_m`.
    pub motor_power: f64,
}

impl SwimState {
    /// This state turned by `psi` about `+x`: every vector rotated by
    /// `R_x(psi)`, the scalars (motor rate, torque, power) kept.
    ///
    /// For a model with the axial rotation symmetry (`R(ψ) = Q R(0) Qᵀ`,
    /// [`crate::hydro::Hydrodynamics::axial_symmetry`]) and a DOF mask
    /// invariant under it ([`DofMask::invariant_under_x_turns`]), the
    /// force-free problem at phase `ψ` is the one at 0 turned by `Q`, and the
    /// actuation is along `x`, so its solution is the phase-0 solution turned
    /// by `ψ` (exact; tested against the direct solve).
    pub fn turned_about_x(&self, psi: f64) -> SwimState {
        let q = crate::hydro::rot_x(psi);
        SwimState {
            velocity: q * self.velocity,
            angular_velocity: q * self.angular_velocity,
            tail_angular_velocity: q * self.tail_angular_velocity,
            body_force: q * self.body_force,
            body_torque: q * self.body_torque,
            tail_force: q * self.tail_force,
            tail_torque: q * self.tail_torque,
            constraint_force: q * self.constraint_force,
            constraint_torque: q * self.constraint_torque,
            ..*self
        }
    }
}

/// The force-free problem of an actuation and a DOF mask: `M`, `e` and the
/// free components (see the module docs). Under [`MotorLaw::Rigid`] the
/// tail moves with the body (`M` maps `q` to both parts, `e = 0`); under
/// the torque laws `M` is the body-frame basis and `ω` is the unknown motor
/// rate (set to 0 here; [`solve_loaded`] finds it).
pub fn force_free_problem(act: &Actuation, dofs: &DofMask) -> Result<ForceFree> {
    if !act.omega.is_finite() {
        return Err(Error::input("actuation.frequency", "must be finite"));
    }
    // M (12×6) and e (12): m = M q + e ω.
    let mut mm = SMatrix::<f64, 12, 6>::zeros();
    let mut e = SVector::<f64, 12>::zeros();
    for i in 0..6 {
        mm[(i, i)] = 1.0;
    }
    for i in 0..3 {
        mm[(6 + i, i)] = 1.0;
    }
    let lab = act.law == MotorLaw::Rate && act.frame == ActuationFrame::Lab;
    if lab {
        // Tail rotation: x-spin prescribed; lateral rotations follow the body.
        mm[(10, 4)] = 1.0;
        mm[(11, 5)] = 1.0;
    } else {
        for i in 0..3 {
            mm[(9 + i, 3 + i)] = 1.0;
        }
    }
    let omega = match act.law {
        MotorLaw::Rate => {
            e[9] = 1.0;
            act.omega
        }
        MotorLaw::Torque(_) | MotorLaw::Curve(_) => {
            e[9] = 1.0;
            0.0
        }
        MotorLaw::Rigid => 0.0,
    };
    Ok(ForceFree {
        basis: mm,
        drive: e,
        omega,
        free: dofs.0,
        external: Vector6::zeros(),
    })
}

/// Solve the force-free problem for one grand resistance.
///
/// ```
/// use heliswim::hydro::{Configuration, Hydrodynamics};
/// use heliswim::problem::Problem;
/// use heliswim::swim::solve;
///
/// let p = Problem::from_config(&heliswim::config::presets::get("base-case")?.config, None)?;
/// let r = p.rft_model()?.resistance(&Configuration::at_phase(0.0))?;
/// let s = solve(&r, &p.actuation, &p.dofs)?;
/// // Force-free: the fluid's forces on body and tail cancel.
/// assert!((s.body_force + s.tail_force).norm() < 1e-12 * s.body_force.norm());
/// // A left-handed tail turning at f > 0 drives the swimmer body-first (−x).
/// assert!(s.velocity.x < 0.0);
/// # Ok::<(), heliswim::Error>(())
/// ```
pub fn solve(r: &GrandResistance, act: &Actuation, dofs: &DofMask) -> Result<SwimState> {
    solve_loaded(r, act, dofs, &Loads::NONE)
}

/// Solve the swimmer's balance for one grand resistance under external
/// `loads`: the fluid's wrench on the whole swimmer plus the loads' vanishes
/// in the free components, `−Pᵀ R m + L = 0` (a frozen component is held
/// by a constraint, reported); the motor acts between body and tail as its
/// law says:
///
/// * [`MotorLaw::Rate`], [`MotorLaw::Rigid`]: `Pᵀ R M q = −Pᵀ R e ω + L`;
/// * [`MotorLaw::Torque`] `τ`: the rate `ω_m` is a seventh unknown and the
///   tail's spin balance `(R m)_{t,x} = τ + L_{t,x}` (fluid, motor and load
///   torques on the tail about `x`) its equation;
/// * [`MotorLaw::Curve`]: the balance is linear in `τ`, so the rate it gives
///   is affine, `ω_m(τ) = a + b τ` (two solves); the operating point is
///   where that load line meets the piecewise-linear curve, found exactly
///   segment by segment.
pub fn solve_loaded(
    r: &GrandResistance,
    act: &Actuation,
    dofs: &DofMask,
    loads: &Loads,
) -> Result<SwimState> {
    all_finite("external loads on the body", loads.body.as_slice())?;
    all_finite("external loads on the tail", loads.tail.as_slice())?;
    let mut p = force_free_problem(act, dofs)?;
    p.external = loads.total();
    match act.law {
        MotorLaw::Rate | MotorLaw::Rigid => {
            let q = balance(r, &p, dofs, None, loads)?.0;
            let m = p.basis * q + p.drive * p.omega;
            state(&p, &Motion { q, wrench: r.0 * m }, loads)
        }
        MotorLaw::Torque(tau) => torque_state(r, p, dofs, tau, loads),
        MotorLaw::Curve(curve) => {
            // Load line: ω_m = a + b τ.
            let a = balance(r, &p, dofs, Some(0.0), loads)?.1;
            let b = balance(r, &p, dofs, Some(1.0), loads)?.1 - a;
            let tau = operating_torque(&curve, a, b).ok_or_else(|| {
                Error::Singular(format!(
                    "the motor's torque–speed curve does not meet the swimmer's load line (rate = {a:.6e} + {b:.6e} × torque)"
                ))
            })?;
            torque_state(r, p, dofs, tau, loads)
        }
    }
}

/// The state under a prescribed motor torque `tau`.
fn torque_state(
    r: &GrandResistance,
    mut p: ForceFree,
    dofs: &DofMask,
    tau: f64,
    loads: &Loads,
) -> Result<SwimState> {
    let (q, rate) = balance(r, &p, dofs, Some(tau), loads)?;
    p.omega = rate;
    let m = p.basis * q + p.drive * rate;
    state(&p, &Motion { q, wrench: r.0 * m }, loads)
}

/// The torque where the load line `ω = a + b τ` meets `curve`: on each
/// segment `g(ω) = ω − a − b τ(ω)` is linear; the first segment (end
/// segments extended) holding its root.
fn operating_torque(curve: &TorqueSpeed, a: f64, b: f64) -> Option<f64> {
    let pts = curve.points();
    let n = pts.len();
    let g = |w: f64| w - a - b * curve.torque(w);
    for k in 0..n - 1 {
        let (w0, w1) = (pts[k].0, pts[k + 1].0);
        let (g0, g1) = (g(w0), g(w1));
        if g1 == g0 {
            continue;
        }
        let w = w0 - g0 * (w1 - w0) / (g1 - g0);
        let below = k == 0 && w < w0;
        let above = k == n - 2 && w > w1;
        if (w0..=w1).contains(&w) || below || above {
            return Some(curve.torque(w));
        }
    }
    None
}

/// The linear balance: the free components `q` (frozen ones 0) and the
/// motor rate (`p.omega` for a prescribed rate, the seventh unknown under a
/// prescribed torque `Some(τ)`).
fn balance(
    r: &GrandResistance,
    p: &ForceFree,
    dofs: &DofMask,
    torque: Option<f64>,
    loads: &Loads,
) -> Result<(Vector6<f64>, f64)> {
    let (mm, e) = (p.basis, p.drive);
    // Pᵀ R: sum of the body and tail wrench rows.
    let rm = &r.0;
    let ptr: SMatrix<f64, 6, 12> = rm.fixed_rows::<6>(0) + rm.fixed_rows::<6>(6);
    let mut a = SMatrix::<f64, 7, 7>::zeros();
    let mut b = SVector::<f64, 7>::zeros();
    a.fixed_view_mut::<6, 6>(0, 0).copy_from(&(ptr * mm));
    b.fixed_rows_mut::<6>(0)
        .copy_from(&(loads.total() - (ptr * e) * p.omega));
    match torque {
        Some(tau) => {
            // Unknown ω_m: column P^T R e; tail spin row (R M, R e)_9.
            a.fixed_view_mut::<6, 1>(0, 6).copy_from(&(ptr * e));
            let row9 = rm.row(9);
            a.fixed_view_mut::<1, 6>(6, 0).copy_from(&(row9 * mm));
            a[(6, 6)] = (row9 * e)[0];
            b.fixed_rows_mut::<6>(0).copy_from(&loads.total());
            b[6] = tau + loads.tail[3];
        }
        None => {
            a[(6, 6)] = 1.0;
            b[6] = p.omega;
        }
    }
    // Frozen DOFs: q_i = 0 (replace row and column by the identity).
    let scale = a
        .fixed_view::<6, 6>(0, 0)
        .diagonal()
        .abs()
        .max()
        .max(f64::MIN_POSITIVE);
    if torque.is_none() {
        a[(6, 6)] = scale;
        b[6] = p.omega * scale;
    }
    for i in 0..6 {
        if !dofs.0[i] {
            for j in 0..7 {
                a[(i, j)] = 0.0;
                a[(j, i)] = 0.0;
            }
            a[(i, i)] = scale;
            b[i] = 0.0;
        }
    }
    let x = solve_conditioned(&a, &b)?;
    Ok((x.fixed_rows::<6>(0).into_owned(), x[6]))
}

/// Largest condition number [`solve_conditioned`] accepts: the solution's
/// relative error is bounded by about `κ ε` (Golub & Van Loan, *Matrix
/// Computations*, 4th ed., §2.6.2; ε = 2.2e-16), ≈ 2e-6 here.
pub const MAX_CONDITION: f64 = 1e10;

/// Solve the balance `a x = b`, refusing ([`Error::Singular`]) a system
/// whose solution cannot be trusted. The system mixes forces and torques
/// (rows) and velocities and rates (columns), so its condition number is
/// measured unit-free: of `D a D` with `D = diag(|a_ii|^{-1/2})` (Jacobi
/// equilibration, which removes the choice of length and time units), in
/// the 1-norm, `κ₁ = ‖DaD‖₁ ‖(DaD)⁻¹‖₁`, from the LU's exact inverse (a
/// 7×7). A residual check cannot do this: the LU is backward stable, so the
/// residual of a nearly singular system is as small as a regular one's.
pub fn solve_conditioned(a: &SMatrix<f64, 7, 7>, b: &SVector<f64, 7>) -> Result<SVector<f64, 7>> {
    let singular = || {
        Error::Singular(
            "the swimmer's mobility problem has no unique solution (zero resistance in a free degree of freedom?)"
                .into(),
        )
    };
    let d = SVector::<f64, 7>::from_fn(|i, _| {
        let v = a[(i, i)].abs();
        if v > 0.0 && v.is_finite() {
            1.0 / v.sqrt()
        } else {
            1.0
        }
    });
    let scaled = SMatrix::<f64, 7, 7>::from_fn(|i, j| d[i] * a[(i, j)] * d[j]);
    let lu = scaled.lu();
    let inv = lu.try_inverse().ok_or_else(singular)?;
    let norm1 = |m: &SMatrix<f64, 7, 7>| {
        (0..7)
            .map(|j| m.column(j).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let kappa = norm1(&scaled) * norm1(&inv);
    if !kappa.is_finite() || kappa > MAX_CONDITION {
        return Err(Error::Singular(format!(
            "the swimmer's mobility problem is ill-conditioned (condition number {kappa:.2e} after equilibration, above {MAX_CONDITION:.0e}): two of its free motions are nearly indistinguishable to the fluid; freeze one (model.dofs) or check the resistance"
        )));
    }
    // x = D (DaD)⁻¹ D b.
    let y = lu.solve(&b.component_mul(&d)).ok_or_else(singular)?;
    let x = y.component_mul(&d);
    all_finite("swimming velocities", x.as_slice())?;
    Ok(x)
}

/// The force-free state at a configuration: the model's own force-free
/// solve ([`Hydrodynamics::force_free`]) where it has one, else [`solve`] of
/// its resistance.
pub fn solve_at(
    model: &dyn Hydrodynamics,
    config: &Configuration,
    act: &Actuation,
    dofs: &DofMask,
) -> Result<SwimState> {
    solve_loaded_at(model, config, act, dofs, &Loads::NONE)
}

/// [`solve_loaded`] at a configuration: the model's own solve
/// ([`Hydrodynamics::force_free`], which sees the total load in
/// [`ForceFree::external`]) for a prescribed rate or a rigid swimmer where
/// the model has one, else the model's resistance and [`solve_loaded`].
pub fn solve_loaded_at(
    model: &dyn Hydrodynamics,
    config: &Configuration,
    act: &Actuation,
    dofs: &DofMask,
    loads: &Loads,
) -> Result<SwimState> {
    let mut p = force_free_problem(act, dofs)?;
    p.external = loads.total();
    let direct = matches!(act.law, MotorLaw::Rate | MotorLaw::Rigid);
    match direct
        .then(|| model.force_free(config, &p))
        .transpose()?
        .flatten()
    {
        Some(motion) => {
            all_finite("swimming velocities", motion.q.as_slice())?;
            state(&p, &motion, loads)
        }
        None => solve_loaded(&model.resistance(config)?, act, dofs, loads),
    }
}

/// The swimming state of a solved motion: the parts' motions
/// `m = M q + e ω`, the fluid's wrenches `−R m`, at a frozen component the
/// constraint `−(W + L)` of the total fluid wrench `W` and load `L`, and the
/// motor's torque from the tail's spin balance, `−T_{t,x} − L_{t,x}`.
fn state(p: &ForceFree, motion: &Motion, loads: &Loads) -> Result<SwimState> {
    let q = motion.q;
    let m = p.basis * q + p.drive * p.omega;
    let w = -motion.wrench;
    let total: Vector6<f64> = w.fixed_rows::<6>(0) + w.fixed_rows::<6>(6) + loads.total();
    let mut constraint = Vector6::zeros();
    for i in 0..6 {
        if !p.free[i] {
            constraint[i] = -total[i];
        }
    }
    let velocity = Vector3::new(q[0], q[1], q[2]);
    let angular_velocity = Vector3::new(q[3], q[4], q[5]);
    let tail_angular_velocity = Vector3::new(m[9], m[10], m[11]);
    let motor_rate = m[9] - q[3];
    let tail_torque = Vector3::new(w[9], w[10], w[11]);
    let motor_torque = -tail_torque.x - loads.tail[3];
    let st = SwimState {
        velocity,
        angular_velocity,
        tail_angular_velocity,
        motor_rate,
        body_force: Vector3::new(w[0], w[1], w[2]),
        body_torque: Vector3::new(w[3], w[4], w[5]),
        tail_force: Vector3::new(w[6], w[7], w[8]),
        tail_torque,
        constraint_force: Vector3::new(constraint[0], constraint[1], constraint[2]),
        constraint_torque: Vector3::new(constraint[3], constraint[4], constraint[5]),
        motor_torque,
        motor_power: motor_torque * motor_rate,
    };
    all_finite("forces and torques", w.as_slice())?;
    Ok(st)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dof_parsing() {
        assert_eq!(DofMask::parse("6").unwrap(), DofMask::ALL);
        assert_eq!(DofMask::parse("tx,ty,tz,rx").unwrap(), DofMask::FOUR);
        assert_eq!(DofMask::FOUR.label(), "4");
        assert_eq!(DofMask::parse("tx, rx").unwrap().label(), "tx,rx");
        let e = DofMask::parse("tx,bogus").unwrap_err().to_string();
        assert!(e.contains("model.dofs") && e.contains("bogus"), "{e}");
        assert!(DofMask::parse("").is_err());
    }

    /// Two free motions the fluid can barely tell apart: the equilibrated
    /// condition number is ~4e13 (the 2×2 block [[1, 1−δ], [1−δ, 1]] has
    /// eigenvalues 2 and δ = 1e-13, κ ≈ 2/δ), so the solve is refused,
    /// while its residual is at rounding level (what the old check read).
    /// The same system with δ = 1e-3 (κ ≈ 2e3) solves to the exact answer.
    #[test]
    fn a_nearly_singular_balance_is_refused_and_a_regular_one_solved() {
        let build = |delta: f64| {
            let mut a = SMatrix::<f64, 7, 7>::identity();
            // Units apart, as force and torque rows are (1e6 and 1e-6).
            for (i, s) in [(0, 1e6), (3, 1e-6)] {
                a[(i, i)] = s;
            }
            a[(1, 2)] = 1.0 - delta;
            a[(2, 1)] = 1.0 - delta;
            a
        };
        let b = SVector::<f64, 7>::from_fn(|i, _| 1.0 + i as f64);
        let near = build(1e-13);
        let x = near.lu().solve(&b).unwrap();
        let resid = (near * x - b).norm();
        assert!(
            resid <= 1e-8 * (b.norm() + near.norm() * x.norm()),
            "the residual passes"
        );
        let e = solve_conditioned(&near, &b).unwrap_err().to_string();
        assert!(e.contains("ill-conditioned"), "{e}");
        let ok = build(1e-3);
        let x = solve_conditioned(&ok, &b).unwrap();
        // Exact: the 2×2 block by Cramer's rule; the scaled rows directly.
        let c = 1.0 - 1e-3;
        let det = 1.0 - c * c;
        let (x1, x2) = ((b[1] - c * b[2]) / det, (b[2] - c * b[1]) / det);
        assert!((x[1] - x1).abs() <= 1e-12 * x1.abs() && (x[2] - x2).abs() <= 1e-12 * x2.abs());
        assert!((x[0] - 1e-6).abs() <= 1e-20 && (x[3] - 4e6).abs() <= 1e-6);
    }
}
