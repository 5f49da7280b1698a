//! Bodies given by their profile: a spheroid given as points reproduces the
//! exact spheroid (resistance for RFT, the swimmer in the BEM), configs
//! parse and bad profiles are refused naming the field.

use crate::common;

use heliswim::geometry::Body;
use heliswim::geometry::body::Profile;
use heliswim::hydro::body::body_resistance;
use heliswim::problem::Problem;
use std::sync::Arc;

/// A prolate spheroid of semi-axes `a` (along x), `b`, sampled at `n + 1`
/// points equally spaced in the polar angle, from the −x pole.
fn spheroid_points(n: usize, a: f64, b: f64) -> Vec<[f64; 2]> {
    (0..=n)
        .map(|i| {
            let th = std::f64::consts::PI * (1.0 - i as f64 / n as f64);
            [a * th.cos(), b * th.sin()]
        })
        .collect()
}

#[test]
fn a_spheroid_given_as_a_profile_has_the_exact_spheroid_resistance() {
    let (a, b) = (1.2, 0.5);
    let prof = Body::Profile(Arc::new(Profile::new(&spheroid_points(80, a, b)).unwrap()));
    let exact = body_resistance(&Body::spheroid(2.0 * a, 2.0 * b).unwrap(), 1.3).unwrap();
    let got = body_resistance(&prof, 1.3).unwrap();
    for k in 0..3 {
        let (t, r) = (
            common::rel(got.translation[k], exact.translation[k], 0.0),
            common::rel(got.rotation[k], exact.rotation[k], 0.0),
        );
        println!("k={k}: translation {t:.2e}, rotation {r:.2e}");
        // Issue #9's bar was 0.5 %. Measured 3.4e-6 to 1.1e-4 with the
        // axisymmetric solver (its own error ~1e-9: what remains is the
        // 81-point interpolant's departure from the ellipse); bar 3e-4.
        assert!(t < 3e-4 && r < 3e-4, "k={k}: {t:.2e} {r:.2e}");
    }
    let v = 4.0 / 3.0 * std::f64::consts::PI * a * b * b;
    assert!((prof.volume() - v).abs() < 1e-4 * v);
}

#[test]
fn the_base_case_with_its_sphere_given_as_a_profile_swims_the_same() {
    let mut cfg = heliswim::config::presets::get("base-case").unwrap().config;
    let sphere = Problem::from_config(&cfg, None).unwrap();
    cfg.body.shape = heliswim::config::ShapeName::Profile;
    cfg.body.profile = Some(spheroid_points(80, 0.5, 0.5));
    cfg.body.length = None;
    let prof = Problem::from_config(&cfg, None).unwrap();
    let run = common::bem_state_at_phase_0;
    let (s, q) = (run(&sphere), run(&prof));
    let du = (s.velocity - q.velocity).norm() / s.velocity.norm();
    let dw = (s.angular_velocity - q.angular_velocity).norm() / s.angular_velocity.norm();
    println!("velocity {du:.2e}, angular velocity {dw:.2e}");
    // Same surface, meshed through the interpolant: bar 0.5 % (issue #9);
    // measured 1.8e-4 for both.
    assert!(du < 5e-3 && dw < 5e-3, "{du:.2e} {dw:.2e}");
}

#[test]
fn profile_configs_parse_and_bad_ones_name_the_field() {
    let toml_body = |body: &str| -> String {
        let mut cfg = heliswim::config::presets::get("base-case").unwrap().config;
        cfg.body.diameter = None;
        cfg.body.length = None;
        let mut t = toml::to_string(&cfg).unwrap();
        let start = t.find("[body]").unwrap();
        let end = t[start + 1..]
            .find("\n[")
            .map(|e| e + start + 1)
            .unwrap_or(t.len());
        t.replace_range(start..end, &format!("[body]\n{body}\n"));
        t
    };
    let parse = |body: &str| {
        heliswim::config::Config::from_toml(&toml_body(body), "test")
            .and_then(|c| Problem::from_config(&c, None))
    };
    let ok = parse("shape = \"profile\"\nprofile = [[-0.5, 0.0], [-0.3, 0.35], [0.0, 0.45], [0.4, 0.3], [0.6, 0.0]]").unwrap();
    assert_eq!(ok.swimmer.body.shape_name(), "profile");
    assert!((ok.swimmer.body.axial_length() - 1.1).abs() < 1e-12);
    assert!((ok.swimmer.body.equatorial_diameter() - 0.9).abs() < 1e-12);
    let err = |body: &str| parse(body).unwrap_err().to_string();
    assert!(err("shape = \"profile\"").contains("body.profile"));
    assert!(
        err("shape = \"profile\"\nlength = 2.0\nprofile = [[-0.5, 0.0], [0.0, 0.45], [0.6, 0.0]]")
            .contains("body.length")
    );
    assert!(
        err(
            "shape = \"profile\"\ndiameter = 1.0\nprofile = [[-0.5, 0.0], [0.0, 0.45], [0.6, 0.0]]"
        )
        .contains("body.diameter")
    );
    assert!(err("shape = \"sphere\"").contains("body.diameter"));
    assert!(
        err("shape = \"sphere\"\ndiameter = 1.0\nprofile = [[-0.5, 0.0], [0.0, 0.45], [0.6, 0.0]]")
            .contains("body.profile")
    );
    assert!(
        err("shape = \"profile\"\nprofile = [[-0.5, 0.0], [0.0, 0.45], [-0.6, 0.0]]")
            .contains("body.profile[2]")
    );
}
