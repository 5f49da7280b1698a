//! Velocity control and the magnetotactic U-turn: `steer`'s field reaches
//! its target, a path through waypoints, a refusal beyond step-out, the
//! U-turn against the alignment law.

use crate::common;

use common::loads::*;
use nalgebra::Vector3;

/// `steer`'s field, put in the config and run by `heliswim trajectory`
/// from the swimmer at rest along x (an independent path: its own start,
/// its own settling), moves the swimmer at the target: the mean lab
/// velocity over the last 20 of 120 field periods within 1 %.
#[test]
fn the_steered_field_moves_the_swimmer_at_the_target_velocity() {
    use heliswim::app::rft::{TrajectoryRequest, trajectory};
    use heliswim::app::steer::{SteerRequest, steer};
    let target = [0.01, 0.02, 0.0];
    for gravity in [false, true] {
        let text = abf(gravity);
        let s = steer(
            &loaded(&text),
            &SteerRequest {
                target_velocity: target,
                ..Default::default()
            },
            &heliswim::app::Silent,
        )
        .unwrap();
        let a = s.steering.axis;
        let steered = text
            .replace(
                "frequency = 0.1",
                &format!("frequency = {}", s.steering.frequency),
            )
            .replace(
                "axis = [1.0, 0.0, 0.0]",
                &format!("axis = [{}, {}, {}]", a[0], a[1], a[2]),
            );
        let req = TrajectoryRequest {
            periods: 120,
            samples_per_period: 8,
            ..Default::default()
        };
        let r = trajectory(&loaded(&steered), &req, &heliswim::app::Silent).unwrap();
        let smp = &r.trajectory.samples;
        let (s0, s1) = (&smp[smp.len() - 1 - 20 * 8], &smp[smp.len() - 1]);
        let v = (s1.position - s0.position) / (s1.time - s0.time);
        let t = Vector3::from(target);
        let e = (v - t).norm() / t.norm();
        assert!(e < 1e-2, "gravity {gravity}: velocity {v} vs {t}: {e:.2e}");
        if gravity {
            // The axis tilts out of the target's plane to cancel the sinking.
            assert!(a[2].abs() > 0.05, "axis {a:?}");
        }
    }
}

/// A target beyond the step-out frequency is refused, naming the flag.
#[test]
fn steering_beyond_step_out_is_refused() {
    use heliswim::app::steer::{SteerRequest, steer};
    let e = steer(
        &loaded(&abf(false)),
        &SteerRequest {
            target_velocity: [1.0, 0.0, 0.0],
            ..Default::default()
        },
        &heliswim::app::Silent,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("--target-velocity") && e.contains("step-out"),
        "{e}"
    );
}

/// `steer --path`: two legs at right angles (4 D along y in 200 time
/// units, then 4 D along z); the field table plays each leg's field, and
/// over the second half of each leg (after the turn to its axis) the
/// simulated swimmer moves at the leg's velocity within 1 % (measured
/// 7.6e-3 on the first leg, still settling from the turn off lab x, and
/// 1.4e-3 on the second: the steering's own 1e-3 plus the table's linear
/// interpolation, 32 rows per period).
/// Open loop: the turns at the start and the corner are not corrected for,
/// so the arrival points are off by their drift (measured ~1.9 D here).
#[test]
fn steer_path_plays_a_field_per_leg_through_the_waypoints() {
    use heliswim::app::steer::{SteerPathRequest, steer_path};
    let dir = std::env::temp_dir().join(format!("heliswim-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("path.csv");
    std::fs::write(&path, "t,x,y,z\n200,0,4,0\n400,0,4,4\n").unwrap();
    let table = dir.join("b.csv");
    let r = steer_path(
        &loaded(&abf(false)),
        &SteerPathRequest {
            path: path.clone(),
            table_out: Some(table.clone()),
            ..Default::default()
        },
        &heliswim::app::Silent,
    )
    .unwrap();
    assert_eq!(r.legs.len(), 2);
    for (l, e) in r.legs.iter().zip(&r.leg_velocity_error) {
        assert!(l.steering.relative_error < 1e-3);
        assert!(*e < 1e-2, "leg velocity errors {:?}", r.leg_velocity_error);
    }
    // The table written is the one played: it reads back with its rows.
    let text = std::fs::read_to_string(&table).unwrap();
    let t = heliswim::external::FieldTable::parse(&text, "b.csv").unwrap();
    assert_eq!(t.times.len(), r.table_rows);
    // A waypoint out of order is refused, naming the flag.
    std::fs::write(&path, "t,x,y,z\n200,0,4,0\n100,0,4,4\n").unwrap();
    let e = steer_path(
        &loaded(&abf(false)),
        &SteerPathRequest {
            path: path.clone(),
            ..Default::default()
        },
        &heliswim::app::Silent,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`--path`"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The magnetotactic preset's U-turn against the alignment law: the time
/// `2τ ln cot(δ/2)` and the diameter `v τ (π − 2δ)`. The law treats the
/// swimmer as a rod turning at its mean speed; the real one wobbles (its
/// lateral speed reaches 19 % of v within a tail period) and couples
/// translation and rotation, which average over the ~590 tail periods of
/// the turn: measured −0.40 % (time) and +0.09 % (diameter); bar 1 %.
#[test]
fn the_magnetotactic_u_turn_follows_the_alignment_law() {
    use heliswim::app::u_turn::{UTurnRequest, u_turn};
    let input = heliswim::app::load(
        &heliswim::app::Source::Preset("magnetotactic".into()),
        &Default::default(),
    )
    .unwrap();
    let r = u_turn(&input, &UTurnRequest::default(), &heliswim::app::Silent).unwrap();
    assert!(r.time_error.abs() < 1e-2, "time {:.3e}", r.time_error);
    let de = r.diameter_error.unwrap();
    assert!(de.abs() < 1e-2, "diameter {de:.3e}");
    // The law's inputs: τ = ζ_r/(m B) with m = 2e-16 A·m², B = 1 mT.
    assert!(
        (r.turn.alignment_time * 2e-16 * 1e-3 - r.turn.tumbling_resistance).abs()
            < 1e-12 * r.turn.tumbling_resistance
    );
}
