//! The least-drag body of fixed volume (issue #9 §3): the search converges
//! under refinement, beats the best prolate spheroid (exact drag), has the
//! theory's tip angle to within the parametrisation's resolution, and the
//! `base-case-streamlined` preset carries that body.

use heliswim::analysis::optimal_body::{
    OptimalBodyOptions, axial_drag, best_spheroid, optimize, profile_of,
};
use heliswim::config::presets::{self, STREAMLINED_MODES};
use heliswim::geometry::Body;
use heliswim::problem::Problem;
use std::f64::consts::PI;
use std::sync::Arc;

#[test]
fn the_streamlined_preset_has_the_spheres_volume_and_less_drag_than_any_spheroid() {
    let p =
        Problem::from_config(&presets::get("base-case-streamlined").unwrap().config, None).unwrap();
    let b = &p.swimmer.body;
    assert_eq!(b.shape_name(), "profile");
    // The base case's sphere has D = 1: volume π/6 (Simpson and Gauss: 1e-9).
    assert!((b.volume() - PI / 6.0).abs() < 1e-9 * PI);
    let ratio = axial_drag(b, 0.06).unwrap() / (3.0 * PI);
    let (k, spheroid) = best_spheroid();
    println!("preset body: drag ratio {ratio:.6}; best spheroid {spheroid:.6} at aspect {k:.4}");
    // The margin is ~1.2e-3; the solver's error at 0.06 D is ~3e-5 (the
    // sphere through it: 1.00003).
    assert!(ratio < spheroid - 5e-4, "{ratio} vs {spheroid}");
    let sphere = axial_drag(&Body::sphere(1.0).unwrap(), 0.06).unwrap() / (3.0 * PI);
    assert!((sphere - 1.0).abs() < 2e-4, "sphere {sphere}");
}

#[test]
#[ignore = "slow: the search (about 75 boundary-integral solves, ~30 s)"]
fn optimize_body_converges_beats_the_best_spheroid_and_matches_the_preset() {
    let r = optimize(&OptimalBodyOptions::default(), &|_, _| true).unwrap();
    println!(
        "drag {:.6} (search mesh {:.6}, change {:.2e}), tip {:.1}°, aspect {:.3}, {} iterations, modes {:?}",
        r.drag_ratio,
        r.drag_ratio_search_mesh,
        r.mesh_change,
        r.tip_angle_deg,
        r.aspect_ratio,
        r.iterations,
        r.modes
    );
    // Issue #9: converged under one refinement to < 0.2 % (measured 1e-5).
    assert!(r.mesh_change < 2e-3);
    // Beats the best equal-volume spheroid (exact drag 0.95551); measured
    // 0.95432, margin 1.2e-3 against a solver error ~3e-5.
    assert!(r.drag_ratio < r.best_spheroid_drag_ratio - 5e-4);
    assert!((r.sphere_check - 1.0).abs() < 2e-4);
    assert!(r.profile.len() >= 100);
    assert!((r.volume - PI / 6.0).abs() < 1e-9);
    // Pironneau's ends are tangent to a cone of full angle 120°. Three modes
    // resolve it to a few degrees (measured 116°); the drag is flat in the
    // tip angle (five modes reach the same drag to 1e-5 with 78°), so the
    // bar is loose: 10°.
    assert!(
        (r.tip_angle_deg - 120.0).abs() < 10.0,
        "{}",
        r.tip_angle_deg
    );
    // The preset's stored modes are this optimum: the same drag to 2e-5.
    let stored = profile_of(&STREAMLINED_MODES, PI / 6.0, 160).unwrap();
    let d = axial_drag(&Body::Profile(Arc::new(stored)), 0.06 / 1.25).unwrap() / (3.0 * PI);
    assert!(
        (d - r.drag_ratio).abs() < 2e-5,
        "stored {d} vs found {}",
        r.drag_ratio
    );
}
