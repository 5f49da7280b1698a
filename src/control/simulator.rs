//! One swimmer stepped under commands (see the module docs of
//! [`crate::control`]).

use super::response::{Drive, Response, Velocities};
use super::{Command, FieldFrame, MotorCommand};
use crate::error::{Error, Result, all_finite, num};
use crate::external::{ExternalLoads, Field};
use crate::hydro::wall_table::Cell;
use crate::hydro::{Configuration, Hydrodynamics};
use crate::kinematics::brownian::tumble;
use crate::kinematics::brownian_wall::{Floor, Motion, Noise, WallBrownian};
use crate::kinematics::{DormandPrince, Tolerances};
use crate::problem::{ModelSpec, Problem};
use crate::swim::{Actuation, MotorLaw, solve_loaded_at};
use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp, StandardNormal};
use std::f64::consts::TAU;
use std::sync::Arc;

/// Integration state `[r (3), q (w, i, j, k), ψ]`, as the trajectory's.
type Y = SVector<f64, 8>;

/// Most sub-steps one noisy step may take (a `dt` this many times the
/// sub-step is refused: step more often).
pub const MAX_SUBSTEPS: f64 = 1e7;

/// How a simulator steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Tolerances of the deterministic integration (the trajectory's by
    /// default, so that steps reproduce `heliswim trajectory`).
    pub tolerances: Tolerances,
    /// Thermal noise from the config's `[thermal]` (when it has one).
    pub noise: bool,
    /// Longest noisy sub-step (time units); `None`: the rule of
    /// [`Simulator::noise_substep`].
    pub noise_substep: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerances: Tolerances::default(),
            noise: true,
            noise_substep: None,
        }
    }
}

/// The swimmer's state between steps (lab frame unless said otherwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Position of the body centre (length).
    pub position: Vector3<f64>,
    /// Orientation of the swimmer frame (swimmer → lab).
    pub orientation: UnitQuaternion<f64>,
    /// Tail phase relative to the body (rad, unwrapped).
    pub phase: f64,
    /// Time (time units).
    pub time: f64,
    /// The field's plane now: its rotation axis and in-plane direction
    /// (see [`crate::control`]).
    pub field: FieldFrame,
    /// Deterministic velocity of the body centre at this state under the
    /// last command (length/time).
    pub velocity: Vector3<f64>,
    /// Deterministic body angular velocity at this state (rad/time).
    pub angular_velocity: Vector3<f64>,
    /// Motor rate `ω_m` (rad/time).
    pub motor_rate: f64,
}

/// Where an episode starts: defaults are `heliswim trajectory`'s start
/// (lab origin, swimmer axes along the lab's, tail phase 0, time 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    /// Position of the body centre (lab frame).
    pub position: [f64; 3],
    /// Orientation quaternion `[w, x, y, z]` (normalised here; not zero).
    pub quaternion: [f64; 4],
    /// Tail phase (rad).
    pub phase: f64,
    /// Time.
    pub time: f64,
}

impl Default for Start {
    fn default() -> Self {
        Start {
            position: [0.0; 3],
            quaternion: [1.0, 0.0, 0.0, 0.0],
            phase: 0.0,
            time: 0.0,
        }
    }
}

impl Start {
    fn check(&self) -> Result<Y> {
        for (name, v) in [
            ("state.position", &self.position[..]),
            ("state.quaternion", &self.quaternion[..]),
            ("state.phase", &[self.phase][..]),
            ("state.t", &[self.time][..]),
        ] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::input(
                    name,
                    format!("must be finite (got {} at {i})", num(v[i])),
                ));
            }
        }
        let q = self.quaternion;
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n == 0.0 || !n.is_finite() {
            return Err(Error::input(
                "state.quaternion",
                "must be a non-zero quaternion [w, x, y, z]",
            ));
        }
        let [x, y, z] = self.position;
        Ok(Y::from_column_slice(&[
            x,
            y,
            z,
            q[0] / n,
            q[1] / n,
            q[2] / n,
            q[3] / n,
            self.phase,
        ]))
    }
}

/// What every swimmer of a batch shares.
pub(super) struct Shared {
    pub(super) problem: Problem,
    model: Box<dyn Hydrodynamics + Send + Sync>,
    response: Option<Response>,
    options: Options,
    /// `kT` and the tumble rate when the noise is on.
    noise: Option<(f64, f64)>,
    /// Next to a wall with the wall table, the noise's table (its steps are
    /// the `brownian` command's, [`WallBrownian::step`]).
    wall: Option<WallNoise>,
}

/// The wall table a noisy near-wall step reads (the problem's).
struct WallNoise {
    table: Arc<crate::hydro::wall_table::WallTable>,
    wall: crate::hydro::bem::PlaneWall,
    mu: f64,
}

/// One step's resolved command.
struct Setup {
    loads: ExternalLoads,
    force: Vector3<f64>,
    torque: Vector3<f64>,
    drive: Drive,
    actuation: Actuation,
    /// The field's plane at the step's start.
    frame: FieldFrame,
    /// Rate of the field's in-plane angle (rad/time).
    field_omega: f64,
}

/// A swimmer stepped under commands (see [`crate::control`]).
pub struct Simulator {
    shared: Arc<Shared>,
    state: State,
    /// The integrator, carried between steps (its step-size proposal, and
    /// its last derivative while the command stays the same).
    dp: DormandPrince<8>,
    /// The command of the last deterministic step.
    last: Option<Command>,
    rng: ChaCha8Rng,
    seed: u64,
    stream: u64,
    next_tumble: f64,
    ended: Option<String>,
    /// The table cells this swimmer last queried (near a wall).
    cell: Cell,
    /// Next to a wall, under the command of the last noisy step: the
    /// motor rate of its last sub-step (the next one's mid-phase
    /// predictor) and the sub-step length, chosen when the command began
    /// (not at each step from the state reached: the walk keeps one step
    /// length, as the `brownian` command does).
    wall_rate: Option<(Command, f64, f64)>,
}

fn unpack(y: &Y) -> (Vector3<f64>, UnitQuaternion<f64>, f64) {
    let r = Vector3::new(y[0], y[1], y[2]);
    let q = UnitQuaternion::from_quaternion(Quaternion::new(y[3], y[4], y[5], y[6]));
    (r, q, y[7])
}

/// The configuration of the integration state `y`.
fn configuration(y: &Y) -> Configuration {
    let (r, q, psi) = unpack(y);
    Configuration {
        tail_phase: psi,
        position: r,
        orientation: q,
    }
}

/// The integration state of the configuration `c`.
fn state_of(c: &Configuration) -> Y {
    let (p, q) = (c.position, c.orientation.quaternion());
    Y::from_column_slice(&[p.x, p.y, p.z, q.w, q.i, q.j, q.k, c.tail_phase])
}

fn normalise(y: &mut Y) {
    let n = (y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6]).sqrt();
    for i in 3..7 {
        y[i] /= n;
    }
}

/// `dr/dt = q U q*`, `dq/dt = ½ q ⊗ (0, Ω)`, `dψ/dt = ω_m` (the module
/// docs of [`crate::kinematics`]).
fn rhs(v: &Velocities, y: &Y) -> Y {
    let q = Quaternion::new(y[3], y[4], y[5], y[6]);
    let u = UnitQuaternion::from_quaternion(q) * v.velocity;
    let w = v.angular_velocity;
    let dq = q * Quaternion::new(0.0, w.x, w.y, w.z) * 0.5;
    Y::from_column_slice(&[u.x, u.y, u.z, dq.w, dq.i, dq.j, dq.k, v.motor_rate])
}

/// Whether the model's mobility is position-independent (free space):
/// the noise needs no drift term only there. RFT leaves a `[channel]` out.
fn free_space(p: &Problem, spec: ModelSpec) -> bool {
    p.kind != crate::config::ModelKind::WallTable
        && p.wall.is_none()
        && (p.channel.is_none() || spec == ModelSpec::Rft)
}

impl Shared {
    pub(super) fn new(problem: Problem, spec: ModelSpec, options: Options) -> Result<Shared> {
        crate::error::positive("rtol", options.tolerances.rtol)?;
        crate::error::positive("atol", options.tolerances.atol)?;
        if let Some(h) = options.noise_substep {
            crate::error::positive("noise_substep", h)?;
        }
        let wanted = match (options.noise, problem.thermal) {
            (true, Some(t)) if t.kt > 0.0 || t.tumble_rate > 0.0 => Some((t.kt, t.tumble_rate)),
            _ => None,
        };
        let refused = |name: &str| {
            Error::input(
                "thermal",
                format!(
                    "thermal noise is stepped in free space with an axisymmetric model, or above a plane wall with the wall table ({name}: in a channel, or with the boundary integral next to a wall, the mobility depends on the position and its drift kT ∇·M is not modelled); remove [thermal] or turn the noise off"
                ),
            )
        };
        let table_noise = problem.kind == crate::config::ModelKind::WallTable
            && spec == ModelSpec::Rft
            && problem.channel.is_none();
        // Refused before the model is built (a boundary-integral build is
        // the expensive part).
        if wanted.is_some() && !free_space(&problem, spec) && !table_noise {
            return Err(refused(match spec {
                ModelSpec::Bem => "the boundary integral",
                ModelSpec::Rft => "the wall table in a channel",
            }));
        }
        let model = problem.model(spec)?;
        let response = Response::new(model.as_ref(), &problem.actuation, &problem.dofs)?;
        let wall = match (wanted, table_noise) {
            (Some(_), true) => {
                let t = problem.wall_table_model()?;
                Some(WallNoise {
                    table: t.table.clone(),
                    wall: t.wall,
                    mu: t.mu,
                })
            }
            _ => None,
        };
        if wanted.is_some() && response.is_none() && wall.is_none() {
            return Err(refused(&model.name()));
        }
        let noise = wanted;
        Ok(Shared {
            problem,
            model,
            response,
            options,
            noise,
            wall,
        })
    }

    fn setup(&self, c: &Command, state: &State) -> Result<Setup> {
        c.check()?;
        let p = &self.problem;
        let mut loads = p.loads.clone();
        // The config's own field has its plane at the time; a commanded
        // one starts from where the field is now.
        let (mut frame, mut field_omega) = self.config_frame(state.time, &state.field);
        if let Some(f) = &c.field {
            frame = state.field;
            if p.loads.magnet.is_none() {
                return Err(Error::input(
                    "field",
                    "the config has no [magnet]: a field exerts no torque on this swimmer",
                ));
            }
            let config_strength = p.loads.field.as_ref().map(Field::max_strength);
            let (field, start) = f.field(state.time, &frame, config_strength)?;
            loads.field = Some(field);
            frame = start;
            field_omega = f.omega();
        }
        let motor = p.actuation.law != MotorLaw::Rigid;
        let (drive, actuation) = match c.motor {
            Some(_) if !motor => {
                return Err(Error::input(
                    "motor",
                    "this swimmer has no motor (actuation.kind = \"magnetic\", or a passive body): command the field instead",
                ));
            }
            Some(MotorCommand::Rate(f)) => (
                Drive::Rate(TAU * f),
                Actuation::rate(TAU * f, p.actuation.frame),
            ),
            Some(MotorCommand::Torque(t)) => (
                Drive::Torque(t),
                Actuation {
                    law: MotorLaw::Torque(t),
                    ..p.actuation
                },
            ),
            None => (
                match p.actuation.law {
                    MotorLaw::Rate => Drive::Rate(p.actuation.omega),
                    MotorLaw::Torque(t) => Drive::Torque(t),
                    // A curve has no response shortcut: the direct solve
                    // takes the actuation itself.
                    MotorLaw::Rigid | MotorLaw::Curve(_) => Drive::Rigid,
                },
                p.actuation,
            ),
        };
        Ok(Setup {
            loads,
            force: c.force,
            torque: c.torque,
            drive,
            actuation,
            frame,
            field_omega,
        })
    }

    /// The field's plane at time `t` under the config's own field (a
    /// rotating one: its axis, its direction at `t`) and its rate; `now`
    /// (kept, rate 0) under a static field or none.
    fn config_frame(&self, t: f64, now: &FieldFrame) -> (FieldFrame, f64) {
        match &self.problem.loads.field {
            Some(Field::Rotating {
                omega,
                axis,
                e1,
                e2,
                ..
            }) => {
                let (s, c) = (omega * t).sin_cos();
                (
                    FieldFrame {
                        axis: *axis,
                        direction: e1 * c + e2 * s,
                    },
                    *omega,
                )
            }
            _ => (*now, 0.0),
        }
    }

    /// Velocities (swimmer frame) at time `t` and state `y` under `s`.
    fn velocities(&self, s: &Setup, t: f64, y: &Y) -> Result<Velocities> {
        let (r, q, psi) = unpack(y);
        let cfg = Configuration {
            tail_phase: psi,
            position: r,
            orientation: q,
        };
        let mut l = if s.loads.is_empty() {
            crate::swim::Loads::NONE
        } else {
            s.loads.at(t, &cfg)
        };
        if s.force != Vector3::zeros() || s.torque != Vector3::zeros() {
            let qi = q.inverse();
            let (f, tq) = (qi * s.force, qi * s.torque);
            l.body += Vector6::new(f.x, f.y, f.z, tq.x, tq.y, tq.z);
        }
        let v = match &self.response {
            Some(resp) => resp.at(psi, &l, s.drive).ok_or_else(|| {
                Error::input("motor", "this swimmer cannot take that motor command")
            })?,
            None => {
                let st = solve_loaded_at(
                    self.model.as_ref(),
                    &cfg,
                    &s.actuation,
                    &self.problem.dofs,
                    &l,
                )?;
                Velocities {
                    velocity: st.velocity,
                    angular_velocity: st.angular_velocity,
                    motor_rate: st.motor_rate,
                }
            }
        };
        all_finite("swimming velocities", v.velocity.as_slice())?;
        all_finite("swimming velocities", v.angular_velocity.as_slice())?;
        Ok(v)
    }

    /// The longest noisy sub-step under `s` (see
    /// [`Simulator::noise_substep`]).
    fn substep(&self, s: &Setup) -> f64 {
        let Some(resp) = &self.response else {
            return self.options.noise_substep.unwrap_or(f64::INFINITY);
        };
        let m = &resp.mobility;
        let rate = resp
            .at(0.0, &crate::swim::Loads::NONE, s.drive)
            .map_or(0.0, |v| v.motor_rate);
        let rot = m[(3, 3)] + m[(4, 4)] + m[(5, 5)];
        self.substep_with(s, rate, rot, m[(3, 3)].max(m[(4, 4)]).max(m[(5, 5)]))
    }

    /// [`Self::substep`] from the motor rate `rate`, the trace `rot` of
    /// the rotational mobility and its largest diagonal entry `rot_max`.
    fn substep_with(&self, s: &Setup, rate: f64, rot: f64, rot_max: f64) -> f64 {
        if let Some(h) = self.options.noise_substep {
            return h;
        }
        let Some((kt, tumble_rate)) = self.noise else {
            return f64::INFINITY;
        };
        let mut h = f64::INFINITY;
        let mut bound = |rate: f64, fraction: f64| {
            if rate > 0.0 && rate.is_finite() {
                h = h.min(fraction / rate);
            }
        };
        bound(rate.abs() / TAU, 1.0 / 16.0);
        bound(s.field_omega.abs() / TAU, 1.0 / 16.0);
        bound(kt * rot, 0.01);
        bound(tumble_rate, 0.01);
        // Magnetic relaxation: |m| |B| times the largest rotational mobility.
        if let (Some(mag), Some(f)) = (&s.loads.magnet, &s.loads.field) {
            bound(mag.moment.norm() * f.max_strength() * rot_max, 0.1);
        }
        h
    }

    /// Next to a wall: the noisy walk's model under `s`.
    fn wall_walk(&self, s: &Setup) -> WallBrownian {
        let w = self.wall.as_ref().expect("a wall walk has a wall");
        WallBrownian {
            table: w.table.clone(),
            wall: w.wall,
            mu: w.mu,
            motion: Motion::Swimmer(s.actuation),
            dofs: self.problem.dofs,
            loads: s.loads.clone(),
            floor: Floor::Stop,
        }
    }

    /// The longest sub-step of the walk `model` under `s` from the table's
    /// mobility at `c` (its rotational trace bounds the largest entry too:
    /// the lab frame's diagonal is not the swimmer frame's), with the
    /// motor rate there.
    fn wall_substep(
        &self,
        model: &WallBrownian,
        s: &Setup,
        cell: &mut Cell,
        t: f64,
        c: &Configuration,
    ) -> Result<(f64, f64)> {
        let ev = model.evaluate(cell, t, c)?;
        let m = &ev.mobility;
        let rot = m[(3, 3)] + m[(4, 4)] + m[(5, 5)];
        Ok((self.substep_with(s, ev.motor_rate, rot, rot), ev.motor_rate))
    }
}

impl Simulator {
    /// A simulator of `problem` with the model `spec` builds from it
    /// ([`Problem::model`]: RFT, classic or improved, or the wall table as
    /// the problem's `model.kind` says; or the boundary integral), at the
    /// start of an episode ([`Start::default`]); the noise draws from
    /// ChaCha8 with `seed` (`None`: `thermal.seed`, else 0), stream 0.
    pub fn new(
        problem: Problem,
        spec: ModelSpec,
        options: Options,
        seed: Option<u64>,
    ) -> Result<Simulator> {
        let shared = Arc::new(Shared::new(problem, spec, options)?);
        Simulator::with_shared(shared, seed, 0)
    }

    pub(super) fn with_shared(shared: Arc<Shared>, seed: Option<u64>, stream: u64) -> Result<Self> {
        let seed = seed.unwrap_or_else(|| shared.problem.thermal.map_or(0, |t| t.seed));
        let l = shared.problem.swimmer.body.axial_length();
        let scale = Y::from_column_slice(&[l, l, l, 1.0, 1.0, 1.0, 1.0, 1.0]);
        let mut s = Simulator {
            dp: DormandPrince::new(shared.options.tolerances, scale),
            shared,
            state: State {
                position: Vector3::zeros(),
                orientation: UnitQuaternion::identity(),
                phase: 0.0,
                time: 0.0,
                field: FieldFrame::of_axis(Vector3::x()),
                velocity: Vector3::zeros(),
                angular_velocity: Vector3::zeros(),
                motor_rate: 0.0,
            },
            last: None,
            rng: ChaCha8Rng::seed_from_u64(seed),
            seed,
            stream,
            next_tumble: f64::INFINITY,
            ended: None,
            cell: Cell::default(),
            wall_rate: None,
        };
        s.reset(&Start::default(), Some(seed))?;
        Ok(s)
    }

    /// The validated problem.
    pub fn problem(&self) -> &Problem {
        &self.shared.problem
    }

    /// The model's name.
    pub fn model_name(&self) -> String {
        self.shared.model.name()
    }

    /// Whether the steps carry thermal noise.
    pub fn noisy(&self) -> bool {
        self.shared.noise.is_some()
    }

    /// The state now.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Why the episode ended (a contact), if it did.
    pub fn ended(&self) -> Option<&str> {
        self.ended.as_deref()
    }

    /// The seed of the random stream now in use.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Start a new episode at `start`, re-seeding the noise with `seed`
    /// (`None`: keep drawing from the current stream). The velocities of
    /// the new state are those under the config's own command.
    pub fn reset(&mut self, start: &Start, seed: Option<u64>) -> Result<()> {
        let y = start.check()?;
        if let Some(s) = seed {
            self.seed = s;
            self.rng = ChaCha8Rng::seed_from_u64(s);
            self.rng.set_stream(self.stream);
        }
        self.dp.h = 0.0;
        self.dp.forget();
        self.last = None;
        self.ended = None;
        self.wall_rate = None;
        self.state.time = start.time;
        self.state.field = FieldFrame::of_axis(Vector3::x());
        self.state.field = self.shared.config_frame(start.time, &self.state.field).0;
        let setup = self.shared.setup(&Command::default(), &self.state)?;
        self.land(&setup, &y).map_err(|e| match e {
            Error::Contact(m) => Error::input("state.position", format!("cannot start here: {m}")),
            e => e,
        })?;
        self.next_tumble = match self.shared.noise {
            Some((_, rate)) if rate > 0.0 => {
                start.time
                    + Exp::new(rate)
                        .map_err(|e| Error::input("thermal.tumble_rate", e.to_string()))?
                        .sample(&mut self.rng)
            }
            _ => f64::INFINITY,
        };
        Ok(())
    }

    /// The longest sub-step a noisy step takes under `command` (`None`
    /// without noise): `Options::noise_substep` if given, else the
    /// smallest of 1/16 of a motor turn and of a field turn, `0.01 /
    /// (kT tr M_ΩΩ)` and `0.01 / λ` (the `brownian` command's rules), and
    /// `0.1 / (|m| |B| max M_ΩΩ)` (a magnet's relaxation time).
    pub fn noise_substep(&self, command: &Command) -> Result<Option<f64>> {
        if self.shared.noise.is_none() {
            return Ok(None);
        }
        let s = self.shared.setup(command, &self.state)?;
        if self.shared.wall.is_some() {
            let model = self.shared.wall_walk(&s);
            let c = configuration(&self.y());
            let (h, _) =
                self.shared
                    .wall_substep(&model, &s, &mut Cell::default(), self.state.time, &c)?;
            return Ok(Some(h));
        }
        Ok(Some(self.shared.substep(&s)))
    }

    /// Set the state to `y` (already normalised) at `self.state.time`,
    /// with its velocities under `s`.
    fn land(&mut self, s: &Setup, y: &Y) -> Result<()> {
        all_finite("simulator state", y.as_slice())?;
        let v = self.shared.velocities(s, self.state.time, y)?;
        let (r, q, psi) = unpack(y);
        self.state.position = r;
        self.state.orientation = q;
        self.state.phase = psi;
        self.state.velocity = q * v.velocity;
        self.state.angular_velocity = q * v.angular_velocity;
        self.state.motor_rate = v.motor_rate;
        Ok(())
    }

    fn y(&self) -> Y {
        let (r, q) = (self.state.position, self.state.orientation.quaternion());
        Y::from_column_slice(&[r.x, r.y, r.z, q.w, q.i, q.j, q.k, self.state.phase])
    }

    /// Whether [`Self::step`] would take `dt` and `command` (the same
    /// checks, nothing moves): a batch checks every swimmer's command
    /// before it steps any.
    pub fn check(&self, dt: f64, command: &Command) -> Result<()> {
        self.checked(dt, command).map(|_| ())
    }

    fn checked(&self, dt: f64, command: &Command) -> Result<Setup> {
        if let Some(m) = &self.ended {
            return Err(Error::input(
                "step",
                format!("the episode has ended ({m}): call reset first"),
            ));
        }
        if !dt.is_finite() || dt <= 0.0 {
            return Err(Error::input(
                "dt",
                format!("must be a finite number > 0 (got {})", num(dt)),
            ));
        }
        self.shared.setup(command, &self.state)
    }

    /// Advance by exactly `dt` under `command`. `Ok(None)`: the step is
    /// done; `Ok(Some(reason))`: the episode ended within it (a contact),
    /// the state is the last one reached. A bad command or `dt` is refused
    /// before anything moves.
    pub fn step(&mut self, dt: f64, command: &Command) -> Result<Option<String>> {
        let s = self.checked(dt, command)?;
        let out = if self.shared.wall.is_some() {
            self.wall_step(&s, dt, command)
        } else if self.shared.noise.is_some() {
            self.noisy_step(&s, dt)
        } else {
            self.smooth_step(&s, dt, command)
        };
        match out {
            Ok(()) => Ok(None),
            Err(Error::Contact(m)) => {
                self.ended = Some(m.clone());
                Ok(Some(m))
            }
            Err(e) => Err(e),
        }
    }

    /// The deterministic step: Dormand–Prince to the tolerances.
    fn smooth_step(&mut self, s: &Setup, dt: f64, command: &Command) -> Result<()> {
        if self.last.as_ref() != Some(command) {
            self.dp.forget();
            self.last = Some(*command);
        }
        let (t0, t1) = (self.state.time, self.state.time + dt);
        let mut y = self.y();
        let mut reached = t0;
        let shared = &self.shared;
        let out = self.dp.integrate_dense(
            &mut |t, y| Ok(rhs(&shared.velocities(s, t, y)?, y)),
            t0,
            &mut y,
            t1,
            &mut normalise,
            &mut |st| {
                reached = st.end();
                Ok(())
            },
        );
        match out {
            Ok(()) => {
                self.state.time = t1;
                self.state.field = s.frame.advanced(s.field_omega * dt);
                self.land(s, &y)
            }
            Err(Error::Contact(m)) => {
                self.dp.forget();
                // `y` is the last accepted state, at `reached`.
                self.state.field = s.frame.advanced(s.field_omega * (reached - t0));
                self.state.time = reached;
                let _ = self.land(s, &y);
                Err(Error::Contact(m))
            }
            Err(e) => Err(e),
        }
    }

    /// The noisy step: sub-steps of the stochastic midpoint scheme.
    fn noisy_step(&mut self, s: &Setup, dt: f64) -> Result<()> {
        let (kt, tumble_rate) = self.shared.noise.unwrap_or((0.0, 0.0));
        let n = substeps(dt, self.shared.substep(s))?;
        let h = dt / n;
        let sigma = (2.0 * kt * h).sqrt();
        let t0 = self.state.time;
        let resp = self
            .shared
            .response
            .as_ref()
            .ok_or_else(|| Error::input("thermal", "noise needs the response shortcut"))?;
        let mut y = self.y();
        for k in 0..n as u64 {
            let t = t0 + h * k as f64;
            let v0 = self.shared.velocities(s, t, &y);
            let v0 = match v0 {
                Ok(v) => v,
                Err(e) => return self.stop_at(s, t, t0, &y, e),
            };
            let mid = advance(&y, &v0, 0.5 * h);
            let vm = match self.shared.velocities(s, t + 0.5 * h, &mid) {
                Ok(v) => v,
                Err(e) => return self.stop_at(s, t, t0, &y, e),
            };
            let xi: Vector6<f64> = if sigma > 0.0 {
                Vector6::from_fn(|_, _| StandardNormal.sample(&mut self.rng))
            } else {
                Vector6::zeros()
            };
            let q6 = Vector6::new(
                vm.velocity.x,
                vm.velocity.y,
                vm.velocity.z,
                vm.angular_velocity.x,
                vm.angular_velocity.y,
                vm.angular_velocity.z,
            );
            let d = q6 * h + resp.noise_at(mid[7]) * xi * sigma;
            let (r, q, psi) = unpack(&y);
            let rot = Vector3::new(d[3], d[4], d[5]);
            let half = UnitQuaternion::from_scaled_axis(0.5 * rot);
            let r = r + q * (half * Vector3::new(d[0], d[1], d[2]));
            let mut q = q * half * half;
            let end = t + h;
            if tumble_rate > 0.0 {
                let clock = Exp::new(tumble_rate)
                    .map_err(|e| Error::input("thermal.tumble_rate", e.to_string()))?;
                while self.next_tumble <= end {
                    q *= tumble(&mut self.rng);
                    self.next_tumble += clock.sample(&mut self.rng);
                }
            }
            let c = q.quaternion();
            y = Y::from_column_slice(&[r.x, r.y, r.z, c.w, c.i, c.j, c.k, psi + vm.motor_rate * h]);
            normalise(&mut y);
        }
        self.state.time = t0 + dt;
        self.state.field = s.frame.advanced(s.field_omega * dt);
        self.land(s, &y)
    }

    /// The noisy step next to a wall: sub-steps of the `brownian`
    /// command's scheme ([`WallBrownian::step`]: the wall table's mobility,
    /// its noise and the drift `kT ∇·M`), tumbles as in free space.
    fn wall_step(&mut self, s: &Setup, dt: f64, command: &Command) -> Result<()> {
        let shared = self.shared.clone();
        if s.force != Vector3::zeros() || s.torque != Vector3::zeros() {
            return Err(Error::input(
                "force",
                "a commanded force or torque is not modelled with thermal noise next to a wall (the wall table's walk takes the config's loads and the commanded field and motor); turn the noise off or leave them out",
            ));
        }
        let (kt, tumble_rate) = shared.noise.unwrap_or((0.0, 0.0));
        let mut c = configuration(&self.y());
        let t0 = self.state.time;
        let model = shared.wall_walk(s);
        // The table is read for the sub-step only where a command begins.
        let (mut rate, longest) = match self.wall_rate {
            Some((last, rate, h)) if last == *command => (rate, h),
            _ => {
                let (h, rate) = shared.wall_substep(&model, s, &mut self.cell, t0, &c)?;
                (rate, h)
            }
        };
        let n = substeps(dt, longest)?;
        let h = dt / n;
        let noise = Noise { kt, drift_kt: kt };
        for k in 0..n as u64 {
            let t = t0 + h * k as f64;
            let stepped = model.step(
                &mut self.cell,
                &mut self.rng,
                &mut c,
                &mut rate,
                t,
                h,
                noise,
            );
            if let Err(e) = stepped {
                self.wall_rate = None;
                return self.stop_at(s, t, t0, &state_of(&c), e);
            }
            if tumble_rate > 0.0 {
                let clock = Exp::new(tumble_rate)
                    .map_err(|e| Error::input("thermal.tumble_rate", e.to_string()))?;
                while self.next_tumble <= t + h {
                    c.orientation *= tumble(&mut self.rng);
                    self.next_tumble += clock.sample(&mut self.rng);
                }
            }
        }
        self.wall_rate = Some((*command, rate, longest));
        let mut y = state_of(&c);
        normalise(&mut y);
        self.state.time = t0 + dt;
        self.state.field = s.frame.advanced(s.field_omega * dt);
        self.land(s, &y)
    }

    /// End a noisy step at sub-step time `t` with the state `y` reached
    /// there and the error `e` (a contact ends the episode).
    fn stop_at(&mut self, s: &Setup, t: f64, t0: f64, y: &Y, e: Error) -> Result<()> {
        if matches!(e, Error::Contact(_)) {
            self.state.field = s.frame.advanced(s.field_omega * (t - t0));
            self.state.time = t;
            let _ = self.land(s, y);
        }
        Err(e)
    }
}

/// How many sub-steps of at most `longest` a noisy step of `dt` takes (a
/// `dt` that is k sub-steps to rounding takes k, not k + 1), refused
/// beyond [`MAX_SUBSTEPS`].
fn substeps(dt: f64, longest: f64) -> Result<f64> {
    let n = ((dt / longest) * (1.0 - 1e-12)).ceil().max(1.0);
    if n > MAX_SUBSTEPS {
        return Err(Error::input(
            "dt",
            format!(
                "{dt:e} needs {n:e} noisy sub-steps (more than {MAX_SUBSTEPS:e}): step more often"
            ),
        ));
    }
    Ok(n)
}

/// `y` moved deterministically by `h` at velocities `v` (the rotation
/// exactly, the translation along the start orientation).
fn advance(y: &Y, v: &Velocities, h: f64) -> Y {
    let (r, q, psi) = unpack(y);
    let r = r + q * v.velocity * h;
    let q = q * UnitQuaternion::from_scaled_axis(v.angular_velocity * h);
    let c = q.quaternion();
    Y::from_column_slice(&[r.x, r.y, r.z, c.w, c.i, c.j, c.k, psi + v.motor_rate * h])
}
