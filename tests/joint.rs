//! Tube ends and the joint (issue #9 §4): flat ends are swept disks whose
//! centreline starts at the clearance, round ends swept spheres; the
//! joint-sensitivity table of `heliswim hi`.

use crate::common;

use heliswim::geometry::TubeEnd;
use heliswim::geometry::mesh::{tail_surface, total_area};
use heliswim::problem::Problem;
use std::f64::consts::PI;

fn base_with(end: TubeEnd) -> heliswim::problem::Problem {
    let mut c = heliswim::config::presets::get("base-case").unwrap().config;
    c.tail_mut().unwrap().end = Some(end);
    Problem::from_config(&c, None).unwrap()
}

#[test]
fn flat_ends_are_disks_and_move_the_centreline_to_the_clearance() {
    let (r, f) = (base_with(TubeEnd::Round), base_with(TubeEnd::Flat));
    let (tr, tf) = (r.swimmer.tail().unwrap(), f.swimmer.tail().unwrap());
    let rt = tr.radius;
    // x₀ = D/2 + gap + r_t (round), D/2 + gap (flat); gap = r_t here.
    assert!((tr.x_start - (0.5 + 2.0 * rt)).abs() < 1e-15);
    assert!((tf.x_start - (0.5 + rt)).abs() < 1e-15);
    // Same centreline shape, so the lateral surfaces agree and the ends
    // differ by two hemispheres (4π r²) minus two disks (2π r²) = 2π r².
    let (ar, af) = (
        total_area(&tail_surface(tr, 0.3, 0.5 * rt, 2.0)),
        total_area(&tail_surface(tf, 0.3, 0.5 * rt, 2.0)),
    );
    let d = ar - af;
    println!(
        "area difference {d:.6e}, 2π r² = {:.6e}",
        2.0 * PI * rt * rt
    );
    // The panels' 8×8 rules integrate the curved cells to ~1e-9; the bar
    // (1e-6 of the whole tube) is the area's own accuracy.
    assert!((d - 2.0 * PI * rt * rt).abs() < 1e-6 * ar, "{d}");
    // The swimmer ends at the disk: the axial extent loses r_t.
    assert!((r.swimmer.axial_extent().1 - f.swimmer.axial_extent().1 - 2.0 * rt).abs() < 1e-12);
}

#[test]
fn flat_ends_swim_and_bad_ends_are_refused() {
    // Same clearance, different ends: the flat-ended tail sits r_t nearer
    // the body and ends r_t shorter; the speed changes by a few per cent
    // (measured 3.5 %).
    let run = common::bem_state_at_phase_0;
    let (a, b) = (
        run(&base_with(TubeEnd::Round)),
        run(&base_with(TubeEnd::Flat)),
    );
    let dv = (a.velocity.x - b.velocity.x).abs() / a.velocity.x.abs();
    println!(
        "V_x round {:.6e}, flat {:.6e} ({dv:.2e})",
        a.velocity.x, b.velocity.x
    );
    assert!(dv > 1e-4 && dv < 0.05, "{dv}");
    let mut c = heliswim::config::presets::get("base-case").unwrap().config;
    let mut t = toml::to_string(&c).unwrap();
    t = t.replace("[tail]\n", "[tail]\nend = \"square\"\n");
    let e = heliswim::config::Config::from_toml(&t, "test")
        .unwrap_err()
        .to_string();
    assert!(e.contains("end") && e.contains("flat"), "{e}");
    // The amplitude ramp tilts the tube's start (dB/ds = B₀/(ramp L) = 0.5
    // here), so a flat end's disk leans toward the body: at a clearance of
    // r_t/10 on a capsule its rim cuts the body, which the round end clears.
    c.body.shape = heliswim::config::ShapeName::Capsule;
    c.body.length = Some(2.0);
    c.body.diameter = Some(1.0);
    c.tail_mut().unwrap().gap = Some(0.005);
    c.tail_mut().unwrap().end = Some(TubeEnd::Round);
    let ok = Problem::from_config(&c, None);
    assert!(ok.is_ok(), "{:?}", ok.err());
    c.tail_mut().unwrap().end = Some(TubeEnd::Flat);
    let e = Problem::from_config(&c, None).unwrap_err().to_string();
    assert!(e.contains("tail.gap"), "{e}");
    c.tail_mut().unwrap().gap = Some(0.05);
    assert!(Problem::from_config(&c, None).is_ok());
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): 24 HI extractions, ~17 s (shared with bem::hi_coefficients_of_the_base_case)"]
fn the_joint_table_is_in_hi_with_its_mesh_changes() {
    let r = common::base_case_hi();
    let j = r.joint.as_ref().unwrap();
    assert_eq!(j.rows.len(), 6);
    // The r_t / round row is the main run's geometry: the same numbers.
    let same = &j.rows[1];
    assert_eq!((same.clearance_over_rt, same.end), (1.0, TubeEnd::Round));
    assert!((same.run.hi.upsilon_t_lateral - r.main.hi.upsilon_t_lateral).abs() < 1e-12);
    for row in &j.rows {
        println!(
            "{} {:?}: Υ_T,yz {:.4} φ/π {:.4} changes {:.1e} {:.1e}",
            row.clearance_over_rt,
            row.end,
            row.refined.hi.upsilon_t_lateral,
            row.refined.hi.phase_angle_over_pi,
            row.mesh_change.upsilon_t_lateral,
            row.mesh_change.phase_angle
        );
        // The axial coefficients converge everywhere (measured ≤ 1.1e-2,
        // the flat end at r_t/2 where the disk is 0.025 D from the body).
        assert!(row.mesh_change.upsilon_t_x < 2e-2 && row.mesh_change.upsilon_r_x < 1e-3);
        // Round ends: the lateral pair to 3 % (measured ≤ 1.6 % before the
        // far one-point rule left the quadrature, 2026-12-18; since then
        // ≤ 2.4 %, at clearance 2 r_t where Υ_T,yz is smallest, 0.083: its
        // error had offset part of the mesh change).
        if row.end == TubeEnd::Round {
            assert!(row.mesh_change.upsilon_t_lateral < 3e-2);
            assert!(row.mesh_change.phase_angle < 2e-2);
        }
    }
    // The lateral pair moves with the joint far more than with the mesh:
    // Υ_T,yz spans 0.08 to 0.56 over the table.
    let (lo, hi) = j.rows.iter().fold((f64::INFINITY, 0.0f64), |(a, b), r| {
        (
            a.min(r.refined.hi.upsilon_t_lateral),
            b.max(r.refined.hi.upsilon_t_lateral),
        )
    });
    assert!(hi / lo > 3.0);
    assert!(j.closest.is_some());
}
