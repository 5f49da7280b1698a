//! Force-free swimming: symmetries, scaling, conventions, power balance.

use crate::common;

use heliswim::analysis::period_average;
use heliswim::hydro::rft::{RftModel, RftOptions};
use heliswim::hydro::{Configuration, Hydrodynamics};
use heliswim::problem::Problem;
use heliswim::swim::{Actuation, ActuationFrame, DofMask, SwimState, solve};
use nalgebra::Vector3;

const ALL_CASES: [&str; 9] = [
    "v-alginolyticus",
    "c-crescentus",
    "e-coli-minicell",
    "e-coli-minicell-cfd",
    "base-case",
    "robot-tail-1",
    "robot-tail-2",
    "robot-tail-3",
    "robot-tail-4",
];

fn state(p: &Problem, psi: f64, act: &Actuation, dofs: &DofMask) -> SwimState {
    let m = p.rft_model().unwrap();
    solve(
        &m.resistance(&Configuration::at_phase(psi)).unwrap(),
        act,
        dofs,
    )
    .unwrap()
}

fn close3(a: &Vector3<f64>, b: &Vector3<f64>, scale: f64, tol: f64) -> bool {
    (a - b).norm() <= tol * scale
}

#[test]
fn mirror_image_swims_as_mirror_image() {
    // Reflection z → −z turns a left-handed tail at phase ψ into a right-handed
    // one at phase −ψ and reverses the spin. Velocities (vectors) reflect,
    // angular velocities (pseudovectors) reflect and change sign.
    for name in ALL_CASES {
        let p = common::preset_problem(name);
        let mut q = p.clone();
        q.swimmer = p.swimmer.mirrored();
        for frame in [ActuationFrame::Lab, ActuationFrame::Body] {
            for dofs in [DofMask::ALL, DofMask::FOUR] {
                let act = Actuation {
                    frame,
                    ..p.actuation
                };
                let rev = Actuation {
                    omega: -act.omega,
                    ..act
                };
                let psi = 0.8;
                let a = state(&p, psi, &act, &dofs);
                let b = state(&q, -psi, &rev, &dofs);
                let u = a.velocity.norm();
                let w = a.angular_velocity.norm();
                let mirror_v = Vector3::new(a.velocity.x, a.velocity.y, -a.velocity.z);
                let mirror_w = -Vector3::new(
                    a.angular_velocity.x,
                    a.angular_velocity.y,
                    -a.angular_velocity.z,
                );
                // Exact symmetry; tolerance is round-off of the 6×6 solve.
                assert!(close3(&b.velocity, &mirror_v, u, 1e-10), "{name} {frame:?}");
                assert!(
                    close3(&b.angular_velocity, &mirror_w, w, 1e-10),
                    "{name} {frame:?}"
                );
                // Same spin, opposite handedness: the forward velocity reverses,
                // the body still counter-rotates (Ω_x keeps its sign).
                let c = state(&q, -psi, &act, &dofs);
                assert!((c.velocity.x + a.velocity.x).abs() < 1e-10 * u, "{name}");
                assert!(
                    (c.angular_velocity.x - a.angular_velocity.x).abs() < 1e-10 * w,
                    "{name}"
                );
            }
        }
    }
}

#[test]
fn left_handed_tail_pushes_body_first() {
    for name in ALL_CASES {
        let p = common::preset_problem(name);
        let a = period_average(&p.rft_model().unwrap(), &p.actuation, &p.dofs, 32).unwrap();
        assert!(a.velocity.x < 0.0, "{name}: swims toward −x (body first)");
        assert!(a.angular_velocity.x < 0.0, "{name}: body counter-rotates");
        assert!(a.motor_power > 0.0, "{name}: the motor delivers power");
    }
}

#[test]
fn scaling_lengths_scales_velocities() {
    for name in ["e-coli-minicell", "base-case", "v-alginolyticus"] {
        let p = common::preset_problem(name);
        let a = period_average(&p.rft_model().unwrap(), &p.actuation, &p.dofs, 32).unwrap();
        for s in [1e-3, 7.5, 1e4] {
            let mut q = p.clone();
            q.swimmer = p.swimmer.scaled(s).unwrap();
            let b = period_average(&q.rft_model().unwrap(), &q.actuation, &q.dofs, 32).unwrap();
            // Stokes flow has no length scale: exact up to round-off.
            assert!(
                close3(&b.velocity, &(a.velocity * s), a.velocity.norm() * s, 1e-11),
                "{name} s={s}"
            );
            assert!(close3(
                &b.angular_velocity,
                &a.angular_velocity,
                a.angular_velocity.norm(),
                1e-11
            ));
            assert!(common::rel(b.period, a.period, 0.0) < 1e-11);
        }
    }
}

#[test]
fn viscosity_does_not_change_velocities() {
    let p = common::preset_problem("c-crescentus");
    let a = period_average(&p.rft_model().unwrap(), &p.actuation, &p.dofs, 32).unwrap();
    for mu in [1e-6, 3.5, 1e5] {
        let q = Problem {
            viscosity: mu,
            ..p.clone()
        };
        let b = period_average(&q.rft_model().unwrap(), &q.actuation, &q.dofs, 32).unwrap();
        assert!(close3(&b.velocity, &a.velocity, a.velocity.norm(), 1e-12));
        assert!(close3(
            &b.angular_velocity,
            &a.angular_velocity,
            a.angular_velocity.norm(),
            1e-12
        ));
        // Forces scale with μ.
        assert!(common::rel(b.motor_torque, a.motor_torque * mu / p.viscosity, 0.0) < 1e-12);
    }
}

#[test]
fn zero_amplitude_does_not_swim() {
    for name in ["e-coli-minicell", "base-case"] {
        let mut c = heliswim::config::presets::get(name).unwrap().config;
        c.tail_mut().unwrap().amplitude = 0.0;
        let p = Problem::from_config(&c, None).unwrap();
        for frame in [ActuationFrame::Lab, ActuationFrame::Body] {
            let act = Actuation {
                frame,
                ..p.actuation
            };
            let s = state(&p, 0.3, &act, &DofMask::ALL);
            let scale = p.actuation.omega.abs() * p.swimmer.tail().unwrap().length;
            // A straight rod spinning about its axis exerts no RFT force: U = 0 to round-off.
            assert!(
                s.velocity.norm() < 1e-14 * scale,
                "{name}: {:?}",
                s.velocity
            );
            assert!(s.angular_velocity.norm() < 1e-12 * p.actuation.omega.abs());
        }
    }
}

#[test]
fn four_dof_lateral_means_vanish() {
    for name in ALL_CASES {
        let p = common::preset_problem(name);
        let m = p.rft_model().unwrap();
        let a = period_average(&m, &p.actuation, &DofMask::FOUR, 64).unwrap();
        let ux = a.velocity.x.abs();
        // The lateral velocity oscillates with a sizeable amplitude...
        assert!(
            a.max_lateral_speed > 1e-3 * ux,
            "{name}: lateral amplitude {}",
            a.max_lateral_speed
        );
        // ...but averages to zero over a period (trapezoid rule exact for these trig integrands).
        assert!(
            a.velocity.y.abs() < 1e-12 * ux && a.velocity.z.abs() < 1e-12 * ux,
            "{name}: {:?}",
            a.velocity
        );
        assert_eq!(a.angular_velocity.y, 0.0);
        assert_eq!(a.angular_velocity.z, 0.0);
    }
}

#[test]
fn motor_power_equals_dissipation_and_wrench_balances() {
    for name in ["e-coli-minicell", "base-case", "robot-tail-1"] {
        let p = common::preset_problem(name);
        let m = p.rft_model().unwrap();
        for frame in [ActuationFrame::Lab, ActuationFrame::Body] {
            for dofs in [
                DofMask::ALL,
                DofMask::FOUR,
                DofMask::parse("tx,rx").unwrap(),
            ] {
                let act = Actuation {
                    frame,
                    ..p.actuation
                };
                let r = m.resistance(&Configuration::at_phase(1.1)).unwrap();
                let s = solve(&r, &act, &dofs).unwrap();
                // Motions of body and tail, and the dissipation mᵀ R m.
                let mut mv = nalgebra::SVector::<f64, 12>::zeros();
                mv.fixed_rows_mut::<3>(0).copy_from(&s.velocity);
                mv.fixed_rows_mut::<3>(3).copy_from(&s.angular_velocity);
                mv.fixed_rows_mut::<3>(6).copy_from(&s.velocity);
                mv.fixed_rows_mut::<3>(9)
                    .copy_from(&s.tail_angular_velocity);
                let dissipation = (mv.transpose() * r.0 * mv)[(0, 0)];
                assert!(
                    common::rel(s.motor_power, dissipation, 0.0) < 1e-10,
                    "{name} {frame:?}"
                );
                // Fluid + constraint wrench vanishes in every component.
                let f = s.body_force + s.tail_force + s.constraint_force;
                let t = s.body_torque + s.tail_torque + s.constraint_torque;
                let fs = s.body_force.norm().max(s.tail_force.norm());
                let ts = s.body_torque.norm().max(s.tail_torque.norm());
                assert!(
                    f.norm() < 1e-10 * fs && t.norm() < 1e-10 * ts,
                    "{name} {frame:?} {}",
                    dofs.label()
                );
                // Frozen DOFs do not move; free ones carry no constraint.
                for i in 0..6 {
                    let v = if i < 3 {
                        s.velocity[i]
                    } else {
                        s.angular_velocity[i - 3]
                    };
                    let c = if i < 3 {
                        s.constraint_force[i]
                    } else {
                        s.constraint_torque[i - 3]
                    };
                    if dofs.0[i] {
                        assert_eq!(c, 0.0);
                    } else {
                        assert_eq!(v, 0.0);
                    }
                }
            }
        }
    }
}

#[test]
fn lab_actuation_equals_body_actuation_at_the_same_motor_rate() {
    // Linearity: prescribing the tail's lab spin ω is the same as prescribing
    // the motor rate ω_m = ω − Ω_{b,x} that results from it.
    let p = common::preset_problem("v-alginolyticus");
    let lab = Actuation {
        frame: ActuationFrame::Lab,
        ..p.actuation
    };
    let a = state(&p, 0.5, &lab, &DofMask::ALL);
    let body = Actuation::rate(a.motor_rate, ActuationFrame::Body);
    let b = state(&p, 0.5, &body, &DofMask::ALL);
    assert!(close3(&a.velocity, &b.velocity, a.velocity.norm(), 1e-12));
    assert!(close3(
        &a.angular_velocity,
        &b.angular_velocity,
        a.angular_velocity.norm(),
        1e-12
    ));
    assert!(common::rel(a.tail_angular_velocity.x, p.actuation.omega, 0.0) < 1e-15);
    assert!(common::rel(b.motor_rate, a.motor_rate, 0.0) < 1e-15);
}

#[test]
fn improved_rft_body_block_follows_eq_19() {
    let p = common::preset_problem("base-case");
    let base = RftModel::new(
        &p.swimmer,
        p.viscosity,
        RftOptions {
            upsilon_t: [2.24, 0.51, 0.51],
            upsilon_r: [1.09, 1.0, 1.0],
            ..RftOptions::default()
        },
    )
    .unwrap();
    let zero = RftModel::new(
        &p.swimmer,
        p.viscosity,
        RftOptions {
            phase_angle: Some(0.0),
            ..base.options
        },
    )
    .unwrap();
    assert_eq!(base.body_block, zero.body_block);
    let phi = 1.17 * std::f64::consts::PI;
    let hi = RftModel::new(
        &p.swimmer,
        p.viscosity,
        RftOptions {
            phase_angle: Some(phi),
            ..base.options
        },
    )
    .unwrap();
    let d = base.isolated_body.translation;
    let b = hi.body_block;
    assert!(common::rel(b[(0, 0)], d.x * 2.24, 0.0) < 1e-15);
    assert!(common::rel(b[(1, 1)], d.y * 0.51 * phi.cos(), 0.0) < 1e-15);
    assert!(common::rel(b[(1, 2)], d.y * 0.51 * phi.sin(), 0.0) < 1e-15);
    assert!(common::rel(b[(2, 1)], -d.z * 0.51 * phi.sin(), 0.0) < 1e-15);
    assert!(common::rel(b[(3, 3)], base.isolated_body.rotation.x * 1.09, 0.0) < 1e-15);
    assert_eq!(hi.name(), "improved-rft");
    // With the HI body block the swimmer still swims body-first.
    let a = period_average(&hi, &p.actuation, &DofMask::FOUR, 32).unwrap();
    assert!(a.velocity.x < 0.0);
}
