//! Trajectory integration against the exact screw motion of an axisymmetric
//! swimmer, and time-series averages against phase averages.

use crate::common;

use heliswim::analysis::{net_motion, period_average};
use heliswim::hydro::{Configuration, Hydrodynamics, rot_x, skew};
use heliswim::kinematics::{Sampling, Tolerances, TrajectoryOptions, simulate};
use heliswim::swim::{Actuation, ActuationFrame, DofMask, solve};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Exact motion: in the frame turning with the tail, an axisymmetric body
/// and a rigid tail have constant velocities (U', Ω'), so the tail frame
/// moves on a screw: R(t) = exp(t[Ω']×), r(t) = J(t) U' with
/// J(t) = t I + (1 − cos wt)/w² W + (wt − sin wt)/w³ W², W = [Ω']×, w = |Ω'|.
fn exact(
    u: Vector3<f64>,
    om: Vector3<f64>,
    motor: f64,
    t: f64,
) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let w = om.norm();
    let wm = skew(&om);
    let j = Matrix3::identity() * t
        + wm * ((1.0 - (w * t).cos()) / (w * w))
        + wm * wm * ((w * t - (w * t).sin()) / (w * w * w));
    let tail = UnitQuaternion::from_scaled_axis(om * t);
    let body = tail * UnitQuaternion::from_scaled_axis(Vector3::x() * (-motor * t));
    (j * u, body)
}

#[test]
fn six_dof_trajectory_matches_exact_screw_motion() {
    for name in ["e-coli-minicell", "v-alginolyticus", "base-case"] {
        let p = common::preset_problem(name);
        let m = p.rft_model().unwrap();
        for frame in [ActuationFrame::Lab, ActuationFrame::Body] {
            for dofs in [DofMask::ALL, DofMask::FOUR] {
                let act = Actuation {
                    frame,
                    ..p.actuation
                };
                let s0 = solve(
                    &m.resistance(&Configuration::at_phase(0.0)).unwrap(),
                    &act,
                    &dofs,
                )
                .unwrap();
                let avg = period_average(&m, &act, &dofs, 16).unwrap();
                let opts = TrajectoryOptions {
                    duration: 3.0 * avg.period,
                    intervals: 12,
                    tolerances: Tolerances {
                        rtol: 1e-11,
                        atol: 1e-13,
                    },
                    length_scale: p.swimmer.body.axial_length(),
                    sampling: Sampling::OnSteps,
                };
                let traj = simulate(&m, &act, &dofs, &opts, &mut |_, _| {}).unwrap();
                let omega_tail = s0.angular_velocity + Vector3::x() * s0.motor_rate;
                let scale = s0.velocity.norm() * opts.duration;
                for smp in &traj.samples {
                    let (r, q) = exact(s0.velocity, omega_tail, s0.motor_rate, smp.time);
                    // Global error of DP5(4) at rtol 1e-11 over ~3 periods.
                    assert!(
                        (smp.position - r).norm() < 1e-8 * scale,
                        "{name} {frame:?} t={}: {} vs {}",
                        smp.time,
                        smp.position,
                        r
                    );
                    assert!(smp.orientation.angle_to(&q) < 1e-8, "{name} orientation");
                    assert!((smp.orientation.quaternion().norm() - 1.0).abs() < 1e-14);
                    // Equivariance: swimmer-frame velocity is the phase-0 one turned by ψ.
                    let v = rot_x(smp.tail_phase) * s0.velocity;
                    assert!((smp.state.velocity - v).norm() < 1e-8 * s0.velocity.norm());
                }
            }
        }
    }
}

#[test]
fn time_series_average_matches_phase_average() {
    let p = common::preset_problem("c-crescentus");
    let m = p.rft_model().unwrap();
    let avg = period_average(&m, &p.actuation, &p.dofs, 64).unwrap();
    let n = 64;
    let opts = TrajectoryOptions {
        duration: 2.0 * avg.period,
        intervals: 2 * n,
        tolerances: Tolerances::default(),
        length_scale: p.swimmer.body.axial_length(),
        sampling: Sampling::OnSteps,
    };
    let traj = simulate(&m, &p.actuation, &p.dofs, &opts, &mut |_, _| {}).unwrap();
    let s = &traj.samples;
    let mut mean = Vector3::zeros();
    for i in 1..s.len() {
        mean += (s[i].state.velocity + s[i - 1].state.velocity) * 0.5 / (2 * n) as f64;
    }
    // Trapezoid over whole periods of a trigonometric signal: spectrally exact.
    assert!(
        (mean - avg.velocity).norm() < 1e-8 * avg.velocity.norm(),
        "{mean} vs {}",
        avg.velocity
    );
    // Tail phase advances 2π per period.
    let last = s.last().unwrap();
    assert!((last.tail_phase - 4.0 * std::f64::consts::PI).abs() < 1e-7);
}

#[test]
fn net_motion_is_along_screw_axis() {
    let p = common::preset_problem("e-coli-minicell");
    let m = p.rft_model().unwrap();
    let act = p.actuation;
    let s0 = solve(
        &m.resistance(&Configuration::at_phase(0.0)).unwrap(),
        &act,
        &DofMask::ALL,
    )
    .unwrap();
    let avg = period_average(&m, &act, &DofMask::ALL, 16).unwrap();
    let net = net_motion(
        &m,
        &act,
        &DofMask::ALL,
        avg.period,
        Tolerances {
            rtol: 1e-11,
            atol: 1e-13,
        },
        1e-6,
    )
    .unwrap();
    // Chasles: the net speed is the projection of U' on the screw axis Ω'.
    let om = s0.angular_velocity + Vector3::x() * s0.motor_rate;
    let expected = s0.velocity.dot(&om).abs() / om.norm();
    assert!(
        common::rel(net.net_speed, expected, 0.0) < 1e-7,
        "{} vs {expected}",
        net.net_speed
    );
    // In 4 DOF the body only rolls: net velocity = mean U_x along x.
    let a4 = period_average(&m, &act, &DofMask::FOUR, 64).unwrap();
    let n4 = net_motion(
        &m,
        &act,
        &DofMask::FOUR,
        a4.period,
        Tolerances {
            rtol: 1e-11,
            atol: 1e-13,
        },
        1e-6,
    )
    .unwrap();
    assert!(common::rel(n4.net_velocity.x, a4.velocity.x, 0.0) < 1e-7);
}

/// A model that hides its axial symmetry: the trajectory then solves at
/// every evaluation (the path before the symmetric shortcut).
struct NoSymmetry<'a>(&'a dyn Hydrodynamics);

impl Hydrodynamics for NoSymmetry<'_> {
    fn resistance(
        &self,
        c: &Configuration,
    ) -> heliswim::error::Result<heliswim::hydro::GrandResistance> {
        self.0.resistance(c)
    }
    fn name(&self) -> String {
        "no-symmetry".into()
    }
}

#[test]
fn symmetric_shortcut_equals_the_solve_at_every_phase_and_along_a_trajectory() {
    for (preset, frame) in [
        ("e-coli-minicell", ActuationFrame::Lab),
        ("base-case", ActuationFrame::Body),
    ] {
        let p = common::preset_problem(preset);
        let m = p.rft_model().unwrap();
        assert!(m.axial_symmetry());
        let act = Actuation {
            frame,
            ..p.actuation
        };
        for dofs in [DofMask::ALL, DofMask::FOUR] {
            let s0 = solve(
                &m.resistance(&Configuration::at_phase(0.0)).unwrap(),
                &act,
                &dofs,
            )
            .unwrap();
            // Pseudo-random phases (fixed), including several turns.
            for psi in [0.37, 1.9, 3.3, 5.1, 11.7, -2.2] {
                let direct = solve(
                    &m.resistance(&Configuration::at_phase(psi)).unwrap(),
                    &act,
                    &dofs,
                )
                .unwrap();
                let turned = s0.turned_about_x(psi);
                let scale = direct.velocity.norm().max(direct.angular_velocity.norm());
                for (a, b) in [
                    (direct.velocity, turned.velocity),
                    (direct.angular_velocity, turned.angular_velocity),
                ] {
                    assert!(
                        (a - b).norm() < 1e-12 * scale,
                        "{preset} ψ {psi}: {a:?} vs {b:?}"
                    );
                }
                let fscale = direct.body_force.norm().max(direct.tail_torque.norm());
                assert!((direct.body_force - turned.body_force).norm() < 1e-12 * fscale);
                assert!((direct.tail_torque - turned.tail_torque).norm() < 1e-12 * fscale);
                assert!(
                    (direct.motor_power - turned.motor_power).abs()
                        < 1e-12 * direct.motor_power.abs()
                );
            }
            // Along a trajectory: the same path as solving at every step. The
            // two right-hand sides differ by round-off, which may change an
            // accepted step; the paths then agree to the integration error
            // (rtol 1e-9): 1e-8 of the travelled distance.
            let avg = period_average(&m, &act, &dofs, 16).unwrap();
            let opts = TrajectoryOptions {
                duration: 2.0 * avg.period,
                intervals: 8,
                tolerances: Tolerances::default(),
                length_scale: p.swimmer.body.axial_length(),
                sampling: Sampling::OnSteps,
            };
            let fast = simulate(&m, &act, &dofs, &opts, &mut |_, _| {}).unwrap();
            let slow = simulate(&NoSymmetry(&m), &act, &dofs, &opts, &mut |_, _| {}).unwrap();
            let span = fast.samples.last().unwrap().position.norm();
            for (a, b) in fast.samples.iter().zip(&slow.samples) {
                assert!((a.position - b.position).norm() < 1e-8 * span);
                assert!(a.orientation.angle_to(&b.orientation) < 1e-8);
            }
        }
    }
}
