//! Typed reports of the commands (serialisable to the JSON contract) and
//! their human-readable tables.

use crate::analysis::{Calibration, NetMotion, PeriodAverage};
use crate::config::presets::Preset;
use crate::error::{Error, Result, all_finite};
use crate::kinematics::{Stats, Trajectory};
use crate::output::csv::check_json_finite;
use crate::problem::Problem;
use nalgebra::Vector3;
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

pub use super::conventions::Conventions;

/// Period-averaged result of a model (the `rft` command's JSON).
#[derive(Debug, Clone, Serialize)]
pub struct AverageReport {
    /// Where the input came from.
    pub source: String,
    /// Conventions used.
    pub conventions: Conventions,
    /// Mean swimmer-frame velocity `[U_x, U_y, U_z]` (length/time).
    pub mean_velocity: [f64; 3],
    /// Mean body angular velocity `[Ω_x, Ω_y, Ω_z]` (rad/time).
    pub mean_angular_velocity: [f64; 3],
    /// `Ω_x/2π` (Hz when time is in s).
    pub mean_body_rotation_hz: f64,
    /// Period of the tail's rotation relative to the body.
    pub period: f64,
    /// Mean motor rate (rad/time): the tail's spin relative to the body.
    pub motor_rate: f64,
    /// `motor_rate / 2π` (Hz when time is in s).
    pub motor_rate_hz: f64,
    /// Mean fluid force on the body.
    pub body_force_mean: [f64; 3],
    /// Mean fluid force on the tail.
    pub tail_force_mean: [f64; 3],
    /// Mean fluid torque on the body.
    pub body_torque_mean: [f64; 3],
    /// Mean fluid torque on the tail.
    pub tail_torque_mean: [f64; 3],
    /// Mean constraint force of frozen DOFs.
    pub constraint_force_mean: [f64; 3],
    /// Mean constraint torque of frozen DOFs.
    pub constraint_torque_mean: [f64; 3],
    /// Mean motor torque on the tail.
    pub motor_torque_mean: f64,
    /// Mean motor power (= dissipation).
    pub motor_power_mean: f64,
    /// Largest lateral speed over the period.
    pub max_lateral_speed: f64,
    /// Long-time lab-frame swimming velocity (screw axis).
    pub net_velocity_lab: [f64; 3],
    /// Its magnitude.
    pub net_speed: f64,
    /// Tail arc length, `α`, number of waves.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tail: Option<TailReport>,
    /// Reference values of the paper for this preset.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<serde_json::Value>,
    /// The same averages with the other actuation convention.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub other_frame: Option<OtherFrame>,
    /// Number of unknowns of the boundary-integral solve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unknowns: Option<usize>,
    /// Seconds spent in assembly and solve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
    /// Panels on body, tail and wall.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub panels: Option<[usize; 3]>,
    /// The channel, if the model has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub channel: Option<crate::hydro::bem::swimmer::ChannelSpec>,
    /// Memory of the boundary-integral solve (bytes): the dense plan's
    /// estimate, or what the fast solve stored.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub memory_bytes: Option<u64>,
    /// Linear solver of the boundary-integral system (`dense LU` or `H-matrix + GMRES`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solver: Option<crate::hydro::bem::Solved>,
    /// What the fast solve did (H-matrix sizes, GMRES iterations, seconds per stage).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fast_solve: Option<crate::hydro::bem::fast::FastStats>,
    /// Reynolds number `ρ |U| L / μ` with `|U|` the mean speed and `L` the
    /// swimmer's axial length (body and tail), when `fluid.density` is given:
    /// how well the Stokes (zero-inertia) assumption holds (≪ 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reynolds_number: Option<f64>,
}

/// Boundary-integral details for a report.
#[derive(Debug, Clone, Copy)]
pub struct BemInfo {
    /// Unknowns.
    pub unknowns: usize,
    /// Seconds.
    pub seconds: f64,
    /// Panels on body, tail, wall.
    pub panels: [usize; 3],
    /// Channel.
    pub channel: Option<crate::hydro::bem::swimmer::ChannelSpec>,
    /// Memory of the solve (bytes).
    pub memory_bytes: u64,
    /// What the fast solve did, if it was used.
    pub fast: Option<crate::hydro::bem::fast::FastStats>,
    /// The solve that answered.
    pub solver: crate::hydro::bem::Solved,
}

/// Result under the other actuation convention.
#[derive(Debug, Clone, Serialize)]
pub struct OtherFrame {
    /// Its actuation frame.
    pub actuation_frame: String,
    /// Mean velocity.
    pub mean_velocity: [f64; 3],
    /// Mean angular velocity.
    pub mean_angular_velocity: [f64; 3],
    /// Its motor rate / 2π.
    pub motor_rate_hz: f64,
    /// Its mean motor power.
    pub motor_power_mean: f64,
}

/// Derived tail geometry.
#[derive(Debug, Clone, Serialize)]
pub struct TailReport {
    /// Chord (arc) length `ℓ`.
    pub arc_length: f64,
    /// `α = L/ℓ`.
    pub alpha: f64,
    /// `N_λ = L/λ`.
    pub waves: f64,
    /// RFT tangential coefficient `c_t` (RFT models only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c_t: Option<f64>,
    /// RFT normal coefficient `c_n` (RFT models only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c_n: Option<f64>,
}

impl TailReport {
    /// Derived tail geometry of a problem, with the RFT coefficients of `rft` if given.
    /// `None` for a passive body.
    pub fn of(p: &Problem, rft: Option<&crate::hydro::rft::RftModel>) -> Option<Self> {
        let t = p.swimmer.tail.as_ref()?;
        Some(TailReport {
            arc_length: t.arc_length(),
            alpha: t.alpha(),
            waves: t.waves(),
            c_t: rft.and_then(|m| m.coefficients.map(|c| c.tangential)),
            c_n: rft.and_then(|m| m.coefficients.map(|c| c.normal)),
        })
    }
}

/// The paper's values for a preset, as JSON.
pub fn reference_json(preset: &Preset) -> Option<serde_json::Value> {
    let mut m = serde_json::Map::new();
    if let Some(t) = preset.table3 {
        m.insert(
            "table3".into(),
            serde_json::json!({
                "observed_speed": t.observed_speed, "observed_rotation_hz": t.observed_rotation_hz,
                "rft_speed": t.rft_speed, "rft_rotation_hz": t.rft_rotation_hz,
                "upsilon_t_x": t.upsilon_t_x, "upsilon_r_x": t.upsilon_r_x,
            }),
        );
    }
    if let Some(t) = preset.table6 {
        m.insert(
            "table6".into(),
            serde_json::json!({
                "upsilon_t_x": t.upsilon_t_x, "upsilon_t_lateral": t.upsilon_t_lateral,
                "upsilon_r_x": t.upsilon_r_x, "phase_angle_pi": t.phase_angle_pi,
            }),
        );
    }
    if let Some(c) = preset.cfd {
        m.insert(
            "cfd".into(),
            serde_json::json!({"velocity": c.velocity, "rotation": c.rotation,
                "channel_diameter": c.channel_diameter, "channel_length": c.channel_length}),
        );
    }
    if m.is_empty() {
        None
    } else {
        Some(serde_json::Value::Object(m))
    }
}

impl AverageReport {
    /// Assemble the report; fails on any non-finite number.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        source: String,
        conventions: Conventions,
        avg: &PeriodAverage,
        net: &NetMotion,
        tail: Option<TailReport>,
        reference: Option<serde_json::Value>,
        other_frame: Option<OtherFrame>,
        bem: Option<BemInfo>,
    ) -> Result<Self> {
        let r = AverageReport {
            source,
            conventions,
            mean_velocity: v3(&avg.velocity),
            mean_angular_velocity: v3(&avg.angular_velocity),
            mean_body_rotation_hz: avg.angular_velocity.x / (2.0 * PI),
            period: avg.period,
            motor_rate: avg.motor_rate,
            motor_rate_hz: avg.motor_rate / (2.0 * PI),
            body_force_mean: v3(&avg.body_force),
            tail_force_mean: v3(&avg.tail_force),
            body_torque_mean: v3(&avg.body_torque),
            tail_torque_mean: v3(&avg.tail_torque),
            constraint_force_mean: v3(&avg.constraint_force),
            constraint_torque_mean: v3(&avg.constraint_torque),
            motor_torque_mean: avg.motor_torque,
            motor_power_mean: avg.motor_power,
            max_lateral_speed: avg.max_lateral_speed,
            net_velocity_lab: v3(&net.net_velocity),
            net_speed: net.net_speed,
            tail,
            reference,
            other_frame,
            unknowns: bem.map(|b| b.unknowns),
            seconds: bem.map(|b| b.seconds),
            panels: bem.map(|b| b.panels),
            channel: bem.and_then(|b| b.channel),
            memory_bytes: bem.map(|b| b.memory_bytes),
            solver: bem.map(|b| b.solver),
            fast_solve: bem.and_then(|b| b.fast),
            reynolds_number: None,
        };
        let json = serde_json::to_value(&r).map_err(|e| Error::Output(e.to_string()))?;
        check_json_finite(&json)?;
        Ok(r)
    }

    /// The lines a newcomer reads first: speed, body rotation, motor rate
    /// and power together in readable units, what the actuation frame
    /// means, and the same under the other frame.
    pub fn headline(&self) -> String {
        use crate::output::units::{Quantity as Q, System, readable};
        let sys = System::from_label(&self.conventions.units);
        let u = self.mean_velocity[0];
        let way = if u < 0.0 {
            "body first (−x)"
        } else {
            "tail first (+x)"
        };
        let mut s = format!(
            "  swims {} {way}; body turns {}; motor {}; motor power {}\n",
            readable(sys, Q::Speed, u.abs()),
            readable(sys, Q::Frequency, self.mean_body_rotation_hz),
            readable(sys, Q::Frequency, self.motor_rate_hz),
            readable(sys, Q::Power, self.motor_power_mean),
        );
        let f = self.motor_rate_hz + self.mean_body_rotation_hz;
        s.push_str(&match self.conventions.actuation_frame.as_str() {
            "lab" => format!(
                "  actuation frame \"lab\": the tail's spin is held at f = {} in the lab (the paper's CFD condition); the motor turns at f minus the body's rotation\n",
                readable(sys, Q::Frequency, f)
            ),
            _ => format!(
                "  actuation frame \"body\": the motor turns the tail at f = {} relative to the body\n",
                readable(sys, Q::Frequency, self.motor_rate_hz)
            ),
        });
        if let Some(o) = &self.other_frame {
            s.push_str(&format!(
                "  with frame \"{}\" instead: swims {}, motor {}, motor power {}\n",
                o.actuation_frame,
                readable(sys, Q::Speed, o.mean_velocity[0].abs()),
                readable(sys, Q::Frequency, o.motor_rate_hz),
                readable(sys, Q::Power, o.motor_power_mean),
            ));
        }
        s
    }

    /// The paper's own numbers for a preset (Table III, Table VI, its CFD)
    /// beside this run's, labelled as the paper's.
    fn papers_numbers(&self, p: &Preset) -> String {
        let mut s = String::new();
        let c = &self.conventions;
        if let Some(t) = p.table3 {
            let _ = writeln!(s);
            let _ = writeln!(s, "Table III of the paper ({}):", p.name);
            let _ = writeln!(s, "                     U_x [µm/s]   Ω_x [Hz]");
            let _ = writeln!(
                s,
                "  observed [50]      {:>10.3} {:>10.3}",
                t.observed_speed * 1e6,
                t.observed_rotation_hz
            );
            let _ = writeln!(
                s,
                "  paper's RFT        {:>10.3} {:>10.3}",
                t.rft_speed * 1e6,
                t.rft_rotation_hz
            );
            let _ = writeln!(
                s,
                "  heliswim ({:<5})   {:>10.3} {:>10.3}   (magnitudes; swimming is body-first, toward −x)",
                c.actuation_frame,
                self.mean_velocity[0].abs() * 1e6,
                self.mean_body_rotation_hz.abs()
            );
            if let Some(o) = &self.other_frame {
                let _ = writeln!(
                    s,
                    "  heliswim ({:<5})   {:>10.3} {:>10.3}",
                    o.actuation_frame,
                    o.mean_velocity[0].abs() * 1e6,
                    (o.mean_angular_velocity[0] / (2.0 * PI)).abs()
                );
            }
            let _ = writeln!(
                s,
                "  (the first two rows are the paper's numbers, not computed here; the differences: docs/guide/table3.md, 'Reproducing Table III')"
            );
        }
        if let Some(t) = p.table6 {
            let _ = writeln!(s);
            let _ = writeln!(
                s,
                "the paper's Table VI HI coefficients (quoted from the paper, not computed by this run; heliswim's own: `heliswim hi`): Υ_T,x = {}, Υ_T,yz = {}, Υ_R,x = {}, φ = {}π",
                t.upsilon_t_x, t.upsilon_t_lateral, t.upsilon_r_x, t.phase_angle_pi
            );
        }
        if let Some(cf) = p.cfd {
            let _ = writeln!(s);
            let _ = writeln!(
                s,
                "paper's CFD (channel {} × {}): V_x = {} D f, Ω_x = {} f;  heliswim {}: |U_x| = {:.4}, |Ω_x|/2π = {:.4}",
                cf.channel_diameter,
                cf.channel_length,
                cf.velocity,
                cf.rotation,
                c.model,
                self.mean_velocity[0].abs(),
                self.mean_body_rotation_hz.abs()
            );
        }
        s
    }

    /// Human-readable table.
    pub fn human(&self, preset: Option<&Preset>) -> String {
        let mut s = String::new();
        let c = &self.conventions;
        let _ = writeln!(s, "heliswim {} — {}", c.model, self.source);
        let _ = writeln!(
            s,
            "conventions: actuation frame = {}, dofs = {}, coefficients = {}, {}-handed tail; units: {}",
            c.actuation_frame, c.dofs, c.coefficients, c.handedness, c.units
        );
        let _ = writeln!(s, "domain: {}", c.domain);
        s.push_str(&c.unused_line());
        let _ = writeln!(s, "  ({})", c.frames);
        let _ = writeln!(s);
        s.push_str(&self.headline());
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "period-averaged (swimmer frame)           x             y             z"
        );
        // Each row in the prefixed unit of its largest entry (SI configs),
        // the scaling's units (dimensionless) or none (unstated units).
        use crate::output::units::{Quantity as Q, System};
        let sys = System::from_label(&c.units);
        let row = |s: &mut String, name: &str, q: Q, v: [f64; 3]| {
            let _ = writeln!(s, "{}", crate::output::units::row(sys, name, q, v, 37));
        };
        row(&mut s, "velocity U", Q::Speed, self.mean_velocity);
        row(
            &mut s,
            "body angular velocity Ω",
            Q::AngularVelocity,
            self.mean_angular_velocity,
        );
        row(
            &mut s,
            "fluid force on body",
            Q::Force,
            self.body_force_mean,
        );
        row(
            &mut s,
            "fluid force on tail",
            Q::Force,
            self.tail_force_mean,
        );
        row(
            &mut s,
            "constraint force",
            Q::Force,
            self.constraint_force_mean,
        );
        row(
            &mut s,
            "constraint torque",
            Q::Torque,
            self.constraint_torque_mean,
        );
        row(
            &mut s,
            "net lab velocity (screw axis)",
            Q::Speed,
            self.net_velocity_lab,
        );
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "  body rotation Ω_x/2π             {:>13.6}",
            self.mean_body_rotation_hz
        );
        let _ = writeln!(
            s,
            "  motor rate / 2π                  {:>13.6}",
            self.motor_rate / (2.0 * PI)
        );
        let _ = writeln!(
            s,
            "  period (relative rotation)       {:>13.6e}",
            self.period
        );
        let _ = writeln!(
            s,
            "  max lateral speed                {:>13.6e}",
            self.max_lateral_speed
        );
        let _ = writeln!(
            s,
            "  motor torque, power              {:>13.6e} {:>13.6e}",
            self.motor_torque_mean, self.motor_power_mean
        );
        if let Some(re) = self.reynolds_number {
            let _ = writeln!(
                s,
                "  Reynolds number ρ|U|L/μ          {re:>13.3e} (Stokes flow assumed: ≪ 1)"
            );
        }
        match &self.tail {
            Some(tail) => {
                let _ = writeln!(
                    s,
                    "  tail: arc length {:.6e}, α = {:.6}, N_λ = {:.4}",
                    tail.arc_length, tail.alpha, tail.waves
                );
                if let (Some(ct), Some(cn)) = (tail.c_t, tail.c_n) {
                    let _ = writeln!(s, "  RFT coefficients: c_t = {ct:.6e}, c_n = {cn:.6e}");
                }
            }
            None => {
                let _ = writeln!(s, "  no tail: a passive body");
            }
        }
        if let (Some(n), Some(t), Some(p)) = (self.unknowns, self.seconds, self.panels) {
            let _ = writeln!(
                s,
                "  boundary integral: {n} unknowns ({} body, {} tail, {} wall panels), {}, {t:.2} s",
                p[0],
                p[1],
                p[2],
                crate::hydro::bem::fast::describe(
                    self.fast_solve.as_ref(),
                    self.solver
                        .unwrap_or(crate::hydro::bem::Solved::Dense)
                        .name(),
                    self.memory_bytes
                )
            );
            match &self.channel {
                Some(c) => {
                    let _ = writeln!(
                        s,
                        "  channel: diameter {}, length {}, {} ends",
                        c.diameter,
                        c.length,
                        if c.capped { "capped" } else { "open" }
                    );
                }
                None => {
                    let _ = writeln!(s, "  unbounded fluid (no channel)");
                }
            }
        }
        if let Some(o) = &self.other_frame {
            let _ = writeln!(
                s,
                "  with actuation frame = {}: U_x = {:.6e}, Ω_x/2π = {:.6}",
                o.actuation_frame,
                o.mean_velocity[0],
                o.mean_angular_velocity[0] / (2.0 * PI)
            );
        }
        if let Some(p) = preset {
            s.push_str(&self.papers_numbers(p));
        }
        s
    }
}

/// Calibration report (the `calibrate` command's JSON).
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationReport {
    /// Input source.
    pub source: String,
    /// Conventions.
    pub conventions: Conventions,
    /// Observed speed.
    pub observed_speed: f64,
    /// Observed body rotation (Hz).
    pub observed_rotation_hz: f64,
    /// `Υ_{T,x}`.
    pub upsilon_t_x: f64,
    /// `Υ_{R,x}`.
    pub upsilon_r_x: f64,
    /// Largest relative mismatch at the solution.
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Model speed at the solution.
    pub speed: f64,
    /// Model rotation (Hz) at the solution.
    pub rotation_hz: f64,
    /// Model speed before calibration.
    pub speed_uncorrected: f64,
    /// Model rotation (Hz) before calibration.
    pub rotation_hz_uncorrected: f64,
    /// The paper's factors, when the preset has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper_upsilon_t_x: Option<f64>,
    /// The paper's `Υ_{R,x}`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper_upsilon_r_x: Option<f64>,
}

impl CalibrationReport {
    /// Build from a calibration.
    pub fn new(
        source: String,
        conventions: Conventions,
        u: f64,
        w: f64,
        c: &Calibration,
        preset: Option<&Preset>,
    ) -> Result<Self> {
        all_finite(
            "calibration",
            &[
                c.upsilon_t_x,
                c.upsilon_r_x,
                c.residual,
                c.speed,
                c.rotation_hz,
            ],
        )?;
        let t3 = preset.and_then(|p| p.table3);
        Ok(CalibrationReport {
            source,
            conventions,
            observed_speed: u,
            observed_rotation_hz: w,
            upsilon_t_x: c.upsilon_t_x,
            upsilon_r_x: c.upsilon_r_x,
            residual: c.residual,
            iterations: c.iterations,
            speed: c.speed,
            rotation_hz: c.rotation_hz,
            speed_uncorrected: c.speed_uncorrected,
            rotation_hz_uncorrected: c.rotation_hz_uncorrected,
            paper_upsilon_t_x: t3.map(|t| t.upsilon_t_x),
            paper_upsilon_r_x: t3.map(|t| t.upsilon_r_x),
        })
    }

    /// Human-readable table.
    pub fn human(&self) -> String {
        let mut s = String::new();
        let c = &self.conventions;
        let _ = writeln!(s, "heliswim calibrate — {}", self.source);
        let _ = writeln!(
            s,
            "conventions: actuation frame = {}, dofs = {}, coefficients = {}",
            c.actuation_frame, c.dofs, c.coefficients
        );
        let _ = writeln!(s);
        let _ = writeln!(s, "                       speed            rotation [Hz]");
        let _ = writeln!(
            s,
            "  observed             {:>14.6e}   {:>12.6}",
            self.observed_speed, self.observed_rotation_hz
        );
        let _ = writeln!(
            s,
            "  model, uncorrected   {:>14.6e}   {:>12.6}",
            self.speed_uncorrected, self.rotation_hz_uncorrected
        );
        let _ = writeln!(
            s,
            "  model, calibrated    {:>14.6e}   {:>12.6}",
            self.speed, self.rotation_hz
        );
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "  Υ_T,x = {:.6}{}",
            self.upsilon_t_x,
            self.paper_upsilon_t_x
                .map(|p| format!("   (paper: {p})"))
                .unwrap_or_default()
        );
        let _ = writeln!(
            s,
            "  Υ_R,x = {:.6}{}",
            self.upsilon_r_x,
            self.paper_upsilon_r_x
                .map(|p| format!("   (paper: {p})"))
                .unwrap_or_default()
        );
        let _ = writeln!(
            s,
            "  residual (max relative error) {:.3e} after {} Newton iterations",
            self.residual, self.iterations
        );
        s
    }
}

/// Summary of a trajectory run (the `trajectory` command's JSON).
#[derive(Debug, Clone, Serialize)]
pub struct TrajectoryReport {
    /// Input source.
    pub source: String,
    /// Conventions.
    pub conventions: Conventions,
    /// Duration.
    pub duration: f64,
    /// Whole periods simulated.
    pub periods: usize,
    /// Number of samples.
    pub samples: usize,
    /// Mean swimmer-frame velocity over the whole periods (trapezoid on the samples).
    pub mean_velocity: [f64; 3],
    /// Mean body angular velocity over the whole periods.
    pub mean_angular_velocity: [f64; 3],
    /// Mean lab velocity: end displacement / duration.
    pub mean_lab_velocity: [f64; 3],
    /// Final lab position.
    pub final_position: [f64; 3],
    /// Mean motor power over the run.
    pub motor_power_mean: f64,
    /// Accepted integrator steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// Mean fluid force on the body over the run.
    pub body_force_mean: [f64; 3],
    /// Mean fluid force on the tail over the run.
    pub tail_force_mean: [f64; 3],
    /// Unknowns (boundary-integral runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unknowns: Option<usize>,
    /// Wall-clock seconds (boundary-integral runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
    /// Why the run stopped before its end (a contact), if it did: the
    /// numbers above and the CSV cover the computed part.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
    /// Motion relative to a plane wall (time stepping above a wall).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<crate::analysis::wall::WallMotion>,
    /// The same swimmer in free space, its motion relative to the same plane
    /// (`--compare-free-space`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_free_space: Option<crate::analysis::wall::WallMotion>,
    /// Smallest distance kept between the swimmer and a wall (time stepping).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_clearance: Option<f64>,
    /// How the stepper's linear systems were solved (time stepping).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear_solves: Option<crate::hydro::bem::stepping::SolveSummary>,
    /// The time series itself (not in the JSON summary; see the CSV).
    #[serde(skip)]
    pub trajectory: Trajectory,
    /// Files written: the CSV time series and the plot.
    #[serde(skip)]
    pub written: [Option<std::path::PathBuf>; 2],
}

impl TrajectoryReport {
    /// Summarise a trajectory.
    pub fn new(
        source: String,
        conventions: Conventions,
        periods: usize,
        traj: Trajectory,
        stats: Stats,
    ) -> Result<Self> {
        let s = &traj.samples;
        let n = s.len();
        if n < 2 {
            return Err(match &traj.stopped {
                Some(m) => Error::Contact(format!("{m}, before the first output sample")),
                None => Error::Output("a trajectory needs at least two samples".into()),
            });
        }
        let dur = s[n - 1].time - s[0].time;
        let trap3 = |f: &dyn Fn(usize) -> Vector3<f64>| -> Vector3<f64> {
            let mut acc = Vector3::zeros();
            for i in 1..n {
                acc += (f(i) + f(i - 1)) * (0.5 * (s[i].time - s[i - 1].time));
            }
            acc / dur
        };
        let mv = trap3(&|i| s[i].state.velocity);
        let mw = trap3(&|i| s[i].state.angular_velocity);
        let mp = trap3(&|i| Vector3::new(s[i].state.motor_power, 0.0, 0.0)).x;
        let fb = trap3(&|i| s[i].state.body_force);
        let ft = trap3(&|i| s[i].state.tail_force);
        let r = TrajectoryReport {
            source,
            conventions,
            duration: dur,
            periods,
            samples: n,
            mean_velocity: v3(&mv),
            mean_angular_velocity: v3(&mw),
            mean_lab_velocity: v3(&(s[n - 1].position / dur)),
            final_position: v3(&s[n - 1].position),
            motor_power_mean: mp,
            steps: stats.accepted,
            rejected_steps: stats.rejected,
            evaluations: stats.evaluations,
            body_force_mean: v3(&fb),
            tail_force_mean: v3(&ft),
            unknowns: None,
            seconds: None,
            stopped: traj.stopped.clone(),
            wall: None,
            wall_free_space: None,
            min_clearance: None,
            linear_solves: None,
            trajectory: traj,
            written: [None, None],
        };
        let json = serde_json::to_value(&r).map_err(|e| Error::Output(e.to_string()))?;
        check_json_finite(&json)?;
        Ok(r)
    }

    /// Human-readable summary.
    pub fn human(&self) -> String {
        let mut s = String::new();
        let c = &self.conventions;
        let _ = writeln!(
            s,
            "heliswim trajectory — {} ({}, {} samples)",
            self.source,
            if self.periods > 0 {
                crate::output::units::count(self.periods, "period", "periods")
            } else {
                format!("duration {:.6e}", self.duration)
            },
            self.samples
        );
        let _ = writeln!(
            s,
            "conventions: actuation frame = {}, dofs = {}, model = {}",
            c.actuation_frame, c.dofs, c.model
        );
        let _ = writeln!(s, "domain: {}", c.domain);
        s.push_str(&c.unused_line());
        use crate::output::units::{Quantity as Q, System, readable};
        let sys = System::from_label(&c.units);
        let row = |s: &mut String, name: &str, q: Q, v: [f64; 3]| {
            let _ = writeln!(s, "{}", crate::output::units::row(sys, name, q, v, 40));
        };
        row(
            &mut s,
            "mean velocity (swimmer frame)",
            Q::Speed,
            self.mean_velocity,
        );
        row(
            &mut s,
            "mean angular velocity (swimmer)",
            Q::AngularVelocity,
            self.mean_angular_velocity,
        );
        row(
            &mut s,
            "mean lab velocity (displacement/t)",
            Q::Speed,
            self.mean_lab_velocity,
        );
        row(&mut s, "final lab position", Q::Length, self.final_position);
        let _ = writeln!(
            s,
            "  mean motor power {}",
            readable(sys, Q::Power, self.motor_power_mean)
        );
        let _ = writeln!(
            s,
            "  integrator: {} steps ({} rejected), {} evaluations",
            self.steps, self.rejected_steps, self.evaluations
        );
        if let (Some(n), Some(t)) = (self.unknowns, self.seconds) {
            let _ = writeln!(
                s,
                "  boundary integral with the swimmer moving relative to its surroundings: {n} unknowns, {t:.1} s"
            );
        }
        if let Some(l) = &self.linear_solves {
            let _ = writeln!(s, "  linear solves: {l}");
        }
        if let Some(w) = &self.wall {
            let len = |x: f64| readable(sys, Q::Length, x);
            let _ = writeln!(
                s,
                "  wall (normal {:?}): distance {} → {} (min {}, max {}), drift {}",
                w.normal,
                len(w.distance_initial),
                len(w.distance_final),
                len(w.distance_min),
                len(w.distance_max),
                readable(sys, Q::Speed, w.drift_velocity)
            );
            let radius = w
                .radius_of_curvature
                .map_or("none (straight)".to_string(), len);
            let _ = writeln!(
                s,
                "  circling {} seen from the fluid side over {}: turning rate {}, radius of curvature {radius}",
                w.circling,
                crate::output::units::count(w.periods, "period", "periods"),
                w.turning_rate
                    .map_or("none".into(), |v| readable(sys, Q::AngularVelocity, v))
            );
        }
        if let Some(w) = &self.wall_free_space {
            let _ = writeln!(
                s,
                "  the same swimmer in free space, against the same plane: {}, turning rate {}, drift {}",
                w.circling,
                w.turning_rate
                    .map_or("none".into(), |v| readable(sys, Q::AngularVelocity, v)),
                readable(sys, Q::Speed, w.drift_velocity)
            );
        }
        if let Some(m) = &self.stopped {
            let _ = writeln!(s, "  stopped early: {m}");
        }
        let [csv, plot] = &self.written;
        if let Some(p) = csv {
            let _ = writeln!(s, "  time series written to {}", p.display());
        }
        if let Some(p) = plot {
            let _ = writeln!(s, "  plot written to {}", p.display());
        }
        s
    }
}
