//! The time stepper's mixed-precision solve (single-precision LU of the
//! Schur complement as the preconditioner of double-precision GMRES) against
//! the double-precision LU it replaced: the same resistance at arbitrary
//! placements in a channel, in free space and above a plane wall, and the
//! same trajectory over a period.

use crate::common;

use heliswim::hydro::bem::stepping::{StepSolve, Stepper};
use heliswim::hydro::{Configuration, Hydrodynamics};
use heliswim::kinematics::integrator::Tolerances;
use heliswim::kinematics::trajectory::{Sampling, Trajectory, TrajectoryOptions, simulate};
use heliswim::problem::Problem;
use nalgebra::{UnitQuaternion, Vector3};
use std::sync::atomic::Ordering;

fn stepper(p: &Problem) -> Stepper {
    Stepper::with(
        &p.swimmer,
        p.viscosity,
        &p.mesh,
        p.channel.as_ref(),
        p.wall.as_ref(),
    )
    .unwrap()
}

/// Placements away from the reference one: every part of the assembly
/// (turned own blocks, body–tail and swimmer–wall couplings) is exercised.
fn placements() -> Vec<Configuration> {
    vec![
        Configuration {
            tail_phase: 2.0,
            position: Vector3::new(-0.01, 0.001, 0.0005),
            orientation: UnitQuaternion::from_euler_angles(0.3, 0.02, -0.01),
        },
        Configuration {
            tail_phase: -4.3,
            position: Vector3::new(0.05, -0.002, 0.003),
            orientation: UnitQuaternion::from_euler_angles(-1.1, -0.03, 0.015),
        },
    ]
}

/// The two solves give the same 12×12 resistance: the mixed one stops at a
/// relative residual of 1e-11 (`MIXED_TOL`), so with κ ≈ 10³ the resistance
/// may differ by up to ~1e-8 (the bar); measured 1.3e-13–1.7e-13 on the
/// base case in its channel.
fn same_resistance(p: &Problem, what: &str) {
    // Two steppers: each keeps its last configuration's answer.
    let mut d = stepper(p);
    d.solve = StepSolve::Double;
    let s = stepper(p);
    assert_eq!(s.solve, StepSolve::Mixed, "the default");
    for cfg in placements() {
        let dense = d.resistance(&cfg).unwrap().0;
        let mixed = s.resistance(&cfg).unwrap().0;
        let d = (mixed - dense).norm() / dense.norm();
        eprintln!("{what}: mixed vs double {d:.2e}");
        assert!(d < 1e-8, "{what}: mixed vs double {d:e}");
    }
    // Both mixed solves converged without falling back. The second
    // placement's tail phase is 0.017 rad from the first's, so it reuses the
    // first's preconditioner turned; above a plane wall the pose is not a
    // symmetry and GMRES may need up to `REUSE_MAX_ITERATIONS` steps (13 in
    // all measured there, 3–4 in free space and the channel).
    let c = &s.counters;
    assert_eq!(c.fallbacks.load(Ordering::Relaxed), 0, "{what}");
    let it = c.iterations.load(Ordering::Relaxed);
    let most = heliswim::hydro::bem::stepping::MIXED_MAX_ITERATIONS
        + heliswim::hydro::bem::stepping::REUSE_MAX_ITERATIONS;
    assert!(
        (1..=most).contains(&it),
        "{what}: {it} GMRES steps for 2 solves"
    );
}

#[test]
fn mixed_precision_resistance_equals_the_double_precision_lu_in_a_channel() {
    let p = common::preset_problem("base-case");
    assert!(p.channel.is_some());
    same_resistance(&p, "channel");
}

#[test]
fn mixed_precision_resistance_equals_the_double_precision_lu_in_free_space_and_above_a_wall() {
    let mut p = common::preset_problem("base-case");
    p.channel = None;
    same_resistance(&p, "free space");
    let p = common::preset_problem("base-case-near-wall");
    assert!(p.wall.is_some());
    same_resistance(&p, "plane wall");
}

#[test]
fn a_repeated_configuration_is_solved_once() {
    let mut p = common::preset_problem("base-case");
    p.channel = None;
    let s = stepper(&p);
    let cfg = placements()[0];
    let a = s.resistance(&cfg).unwrap().0;
    // The same placement up to a renormalised quaternion (1e-16 changes).
    let mut again = cfg;
    again.orientation = UnitQuaternion::new_normalize(*cfg.orientation.quaternion() * 1.0);
    let b = s.resistance(&again).unwrap().0;
    assert_eq!(a, b);
    assert_eq!(s.counters.solves.load(Ordering::Relaxed), 1);
    // A different phase is a new solve.
    let mut other = cfg;
    other.tail_phase += 1e-6;
    s.resistance(&other).unwrap();
    assert_eq!(s.counters.solves.load(Ordering::Relaxed), 2);
}

/// Coarse mesh: the equality of the two linear solves does not depend on
/// the resolution, and a period of channel stepping then takes seconds.
fn coarse_channel_case() -> Problem {
    let mut config = heliswim::config::presets::get("base-case").unwrap().config;
    let mesh = config.mesh.get_or_insert_with(Default::default);
    mesh.body_spacing = 0.2;
    mesh.tail_around = 6;
    mesh.tail_aspect = 3.0;
    mesh.wall_spacing = 0.5;
    Problem::from_config(&config, None).unwrap()
}

/// One period of the relative rotation (the base case turns its tail at
/// about 1.07 f relative to the body; 0.93 time units) in the CLI's 16
/// samples, at the CLI's tolerance.
fn one_period(p: &Problem, sampling: Sampling) -> TrajectoryOptions {
    TrajectoryOptions {
        duration: 0.9321523039471663,
        intervals: 16,
        tolerances: Tolerances {
            rtol: 1e-5,
            atol: 1e-8,
        },
        length_scale: p.swimmer.body.axial_length(),
        sampling,
    }
}

/// Largest difference between two trajectories' samples: positions
/// relative to the body length, orientation and phase absolute (rad),
/// velocity relative.
fn largest_difference(a: &Trajectory, b: &Trajectory, l: f64) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    let mut worst: f64 = 0.0;
    for (a, b) in a.samples.iter().zip(&b.samples) {
        assert_eq!(a.time, b.time);
        worst = worst
            .max((a.position - b.position).norm() / l)
            .max(a.orientation.angle_to(&b.orientation))
            .max((a.tail_phase - b.tail_phase).abs())
            .max((a.state.velocity - b.state.velocity).norm() / a.state.velocity.norm());
    }
    worst
}

#[test]
fn the_new_stepper_follows_the_old_trajectory_over_a_period() {
    let p = coarse_channel_case();
    // The old stepper: double-precision LU at every stage, steps landing on
    // each of the CLI's 16 samples per period.
    let mut d = stepper(&p);
    d.solve = StepSolve::Double;
    let s = stepper(&p);
    let mut opts = one_period(&p, Sampling::OnSteps);
    let l = opts.length_scale;
    let run = |s: &Stepper, o: &TrajectoryOptions| {
        simulate(s, &p.actuation, &p.dofs, o, &mut |_, _| {}).unwrap()
    };
    let old = run(&d, &opts);
    // 1. The mixed-precision solve on the same steps.
    let mixed = run(&s, &opts);
    assert!(s.counters.iterations.load(Ordering::Relaxed) > 0);
    // Stages close in phase reuse a kept preconditioner, turned.
    assert!(s.counters.reused.load(Ordering::Relaxed) > 0);
    assert!(s.counters.built.load(Ordering::Relaxed) < s.counters.solves.load(Ordering::Relaxed));
    assert_eq!(s.counters.fallbacks.load(Ordering::Relaxed), 0);
    assert_eq!(old.stats, mixed.stats, "the integrator took the same steps");
    let solve_only = largest_difference(&old, &mixed, l);
    eprintln!("mixed solve, same steps: largest relative difference {solve_only:.2e}");
    // The solves agree to ~1e-12 at a residual of 1e-11 and ~1e-10 at the
    // motion's 1e-9 (`MOTION_TOL`; tests below); both use the one panel
    // quadrature (`bem::quadrature`). Measured 1.45e-8 before it replaced
    // the stepper's own wall tiers (the solve's share, not the
    // quadrature's). Bar 5e-8: the motion's 1e-9 tolerance with the growth
    // one period gives it, well under the 1e-6.
    assert!(solve_only < 5e-8, "{solve_only:e}");
    // 2. The new stepper: the steps the tolerance allows, the samples from
    // the integrator's continuous extension. The bar: the same
    // trajectory to 1e-6 relative.
    opts.sampling = Sampling::Interpolated;
    let n = stepper(&p);
    let new = run(&n, &opts);
    let worst = largest_difference(&old, &new, l);
    eprintln!(
        "new stepper: {} evaluations ({} solves) against {} ({}); largest relative difference {worst:.2e}",
        new.stats.evaluations,
        n.counters.solves.load(Ordering::Relaxed),
        old.stats.evaluations,
        d.counters.solves.load(Ordering::Relaxed)
    );
    assert!(worst < 1e-6, "largest relative difference {worst:e}");
    assert!(new.stats.evaluations < old.stats.evaluations / 2);
    assert!(n.counters.solves.load(Ordering::Relaxed) < d.counters.solves.load(Ordering::Relaxed));
    // The swimmer did move: the comparison is not between two rest states.
    let end = new.samples.last().unwrap();
    assert!(end.position.norm() > 0.01 * l, "{}", end.position);
}

#[test]
fn a_mixed_solve_that_does_not_converge_falls_back_to_the_double_precision_lu() {
    let p = common::preset_problem("base-case");
    let mut d = stepper(&p);
    d.solve = StepSolve::Double;
    // No GMRES step allowed and no reuse: every mixed solve gives up.
    let mut s = stepper(&p);
    s.mixed.max_iterations = 0;
    s.mixed.reuse_phase = -1.0;
    let cfg = placements()[0];
    let dense = d.resistance(&cfg).unwrap().0;
    let fell = s.resistance(&cfg).unwrap().0;
    // The fallback is the same double-precision LU on the same blocks.
    let diff = (fell - dense).norm() / dense.norm();
    assert!(diff < 1e-14, "{diff:e}");
    let c = s.summary();
    assert_eq!((c.solves, c.fallbacks, c.preconditioners_built), (1, 1, 1));
    assert!(c.to_string().contains("1 fell back"), "{c}");
}

#[test]
fn without_reuse_every_configuration_builds_its_preconditioner() {
    let mut p = common::preset_problem("base-case");
    p.channel = None;
    let mut s = stepper(&p);
    s.mixed.reuse_phase = -1.0;
    let mut cfg = placements()[0];
    for _ in 0..3 {
        cfg.tail_phase += 0.01;
        s.resistance(&cfg).unwrap();
    }
    let c = s.summary();
    assert_eq!((c.solves, c.preconditioners_built, c.fallbacks), (3, 3, 0));
    // With the default reuse, phases 0.01 rad apart share one.
    let s = stepper(&p);
    for _ in 0..3 {
        cfg.tail_phase += 0.01;
        s.resistance(&cfg).unwrap();
    }
    assert_eq!(s.summary().preconditioners_built, 1);
}

/// The motion from one system ([`Hydrodynamics::force_free`]: densities and
/// free velocities together, one right-hand side) against the resistance's
/// route (twelve unit motions by the double-precision LU, then the 6×6
/// force balance of `swim::solve`): both actuation frames, all six degrees
/// of freedom and four of them. With GMRES stopped at a relative residual
/// of 1e-11 of the whole system (κ ≈ 10³: ≲ 1e-8 in the answer; measured
/// ≤ 1e-11 in the velocities on the base case) the bar is 1e-9 relative to
/// each vector's size: the method gives the resistance route's answer. At
/// the default `MOTION_TOL` (1e-9: ≲ κ·1e-9 ≈ 1e-6) the bar is 1e-6, the
/// issue's bar for trajectories (measured 1e-10–2.4e-9, the most above the
/// plane wall).
fn same_motion(p: &Problem, what: &str) {
    same_motion_to(p, what, 1e-11, 1e-9);
    same_motion_to(p, what, heliswim::hydro::bem::stepping::MOTION_TOL, 1e-6);
}

fn same_motion_to(p: &Problem, what: &str, tol: f64, bar: f64) {
    use heliswim::swim::{Actuation, ActuationFrame, DofMask, solve, solve_at};
    let mut d = stepper(p);
    d.solve = StepSolve::Double;
    let mut s = stepper(p);
    s.mixed.motion_tol = tol;
    for frame in [ActuationFrame::Lab, ActuationFrame::Body] {
        let act = Actuation::rate(p.actuation.omega, frame);
        for dofs in [DofMask::ALL, DofMask::FOUR] {
            for cfg in placements() {
                let want = solve(&d.resistance(&cfg).unwrap(), &act, &dofs).unwrap();
                let before = s.counters.solves.load(Ordering::Relaxed);
                let got = solve_at(&s, &cfg, &act, &dofs).unwrap();
                // It was the motion's own solve, not the resistance's.
                assert_eq!(s.counters.solves.load(Ordering::Relaxed), before + 1);
                let rel = |a: Vector3<f64>, b: Vector3<f64>, scale: f64| (a - b).norm() / scale;
                let v = want
                    .velocity
                    .norm()
                    .max(1e-3 * want.angular_velocity.norm());
                let t = want.tail_torque.norm();
                let worst = [
                    rel(got.velocity, want.velocity, v),
                    rel(
                        got.angular_velocity,
                        want.angular_velocity,
                        want.angular_velocity.norm(),
                    ),
                    (got.motor_rate - want.motor_rate).abs() / want.motor_rate.abs(),
                    rel(got.body_force, want.body_force, want.body_force.norm()),
                    rel(got.tail_torque, want.tail_torque, t),
                    rel(got.constraint_torque, want.constraint_torque, t),
                    (got.motor_power - want.motor_power).abs() / want.motor_power.abs(),
                ]
                .into_iter()
                .fold(0.0, f64::max);
                eprintln!(
                    "{what}, {frame:?}, {}, tolerance {tol:.0e}: motion vs resistance {worst:.2e}",
                    dofs.label()
                );
                assert!(worst < bar, "{what} {frame:?} {}: {worst:e}", dofs.label());
            }
        }
    }
    assert_eq!(s.counters.fallbacks.load(Ordering::Relaxed), 0, "{what}");
}

#[test]
fn the_motion_from_one_system_equals_the_resistance_route_in_a_channel() {
    let p = common::preset_problem("base-case");
    same_motion(&p, "channel");
}

#[test]
fn the_motion_from_one_system_equals_the_resistance_route_in_free_space_and_above_a_wall() {
    let mut p = common::preset_problem("base-case");
    p.channel = None;
    same_motion(&p, "free space");
    let p = common::preset_problem("base-case-near-wall");
    same_motion(&p, "plane wall");
}

#[test]
fn a_motion_solve_that_does_not_converge_falls_back_to_the_resistance() {
    use heliswim::swim::{solve, solve_at};
    let mut p = common::preset_problem("base-case");
    p.channel = None;
    let mut d = stepper(&p);
    d.solve = StepSolve::Double;
    let mut s = stepper(&p);
    s.mixed.max_iterations = 0;
    s.mixed.reuse_phase = -1.0;
    let cfg = placements()[1];
    let want = solve(&d.resistance(&cfg).unwrap(), &p.actuation, &p.dofs).unwrap();
    let got = solve_at(&s, &cfg, &p.actuation, &p.dofs).unwrap();
    // The motion's solve gave up, then the resistance's mixed solve did, and
    // the double-precision LU answered.
    let c = s.summary();
    assert_eq!((c.solves, c.fallbacks), (2, 2), "{c}");
    let diff = (got.velocity - want.velocity).norm() / want.velocity.norm();
    assert!(diff < 1e-13, "{diff:e}");
}

/// The interpolated start of the motion solves (`mixed.guess_points`)
/// changes where GMRES starts, not where it stops: over a period of the
/// coarse channel case the trajectory equals the one started from the
/// preconditioned right-hand side to the solves' tolerance (both stop at a
/// relative residual of 1e-9, κ ≈ 10³: ≲ 1e-6; measured 3.9e-9; bar 1e-7),
/// on the same integrator steps, in fewer GMRES steps.
#[test]
fn the_interpolated_start_changes_the_steps_not_the_trajectory() {
    let p = coarse_channel_case();
    let opts = one_period(&p, Sampling::Interpolated);
    let run = |s: &Stepper| simulate(s, &p.actuation, &p.dofs, &opts, &mut |_, _| {}).unwrap();
    let mut plain = stepper(&p);
    plain.mixed.guess_points = 0;
    let a = run(&plain);
    let guessed = stepper(&p);
    assert_eq!(
        guessed.mixed.guess_points,
        heliswim::hydro::bem::stepping::GUESS_POINTS
    );
    let b = run(&guessed);
    assert_eq!(a.stats, b.stats, "the integrator took the same steps");
    let worst = largest_difference(&a, &b, opts.length_scale);
    let (sa, sb) = (plain.summary(), guessed.summary());
    eprintln!(
        "GMRES steps {} -> {} ({} and {} solves); largest relative difference {worst:.2e}",
        sa.gmres_steps, sb.gmres_steps, sa.solves, sb.solves
    );
    assert_eq!(sa.solves, sb.solves);
    assert!(worst < 1e-7, "{worst:e}");
    assert!(
        sb.gmres_steps < sa.gmres_steps,
        "{} vs {}",
        sb.gmres_steps,
        sa.gmres_steps
    );
}

/// Under external loads the one system's force rows carry the load
/// (`H f = L`), so it gives `swim::solve_loaded`'s answer on the resistance
/// route: a motor swimmer pushed by a force and a torque on its body, and a
/// rigid swimmer (no motor, no drive) moved by the load alone, in free space
/// and above a wall. GMRES to 1e-11 of the whole system: bar 1e-9 of each
/// vector's size, as for the force-free motion above.
#[test]
fn the_motion_from_one_system_balances_external_loads() {
    use heliswim::swim::{
        Actuation, ActuationFrame, DofMask, Loads, MotorLaw, solve_loaded, solve_loaded_at,
    };
    use nalgebra::Vector6;
    let mut free = common::preset_problem("base-case");
    free.channel = None;
    for (p, what) in [
        (free, "free space"),
        (common::preset_problem("base-case-near-wall"), "plane wall"),
    ] {
        let mut d = stepper(&p);
        d.solve = StepSolve::Double;
        let mut s = stepper(&p);
        s.mixed.motion_tol = 1e-11;
        // A force and torque of the size the fluid's own are at the swimming
        // state (body drag ~ 6πμa U, a = 0.5, U ~ 0.03; torque ~ 8πμa³ Ω).
        let loads = Loads {
            body: Vector6::new(0.2, -0.1, 0.15, 0.3, 0.2, -0.1),
            tail: Vector6::new(0.0, 0.05, 0.0, 0.0, 0.0, 0.1),
        };
        let motor = Actuation::rate(p.actuation.omega, ActuationFrame::Lab);
        let rigid = Actuation {
            law: MotorLaw::Rigid,
            ..motor
        };
        for act in [motor, rigid] {
            for cfg in placements() {
                let want = solve_loaded(&d.resistance(&cfg).unwrap(), &act, &DofMask::ALL, &loads)
                    .unwrap();
                let before = s.counters.solves.load(Ordering::Relaxed);
                let got = solve_loaded_at(&s, &cfg, &act, &DofMask::ALL, &loads).unwrap();
                assert_eq!(
                    s.counters.solves.load(Ordering::Relaxed),
                    before + 1,
                    "the motion's own solve"
                );
                let rel = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() / b.norm();
                let worst = [
                    rel(got.velocity, want.velocity),
                    rel(got.angular_velocity, want.angular_velocity),
                    rel(got.body_force, want.body_force),
                    rel(got.tail_torque, want.tail_torque),
                ]
                .into_iter()
                .fold(0.0, f64::max);
                eprintln!(
                    "{what}, {:?}: loaded motion vs resistance {worst:.2e}",
                    act.law
                );
                assert!(worst < 1e-9, "{what} {:?}: {worst:e}", act.law);
            }
        }
        assert_eq!(s.counters.fallbacks.load(Ordering::Relaxed), 0, "{what}");
    }
}
