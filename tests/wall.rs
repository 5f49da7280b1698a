//! A plane wall in the boundary-integral model (Blake's image system behind
//! the kernel trait): a sphere against the exact sphere–wall solutions.

use heliswim::geometry::Body;
use heliswim::geometry::mesh::body_surface;
use heliswim::hydro::bem::{Oseen, PlaneWall, Role, Surface, resistance_with};
use heliswim::hydro::exact::sphere_wall;
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::f64::consts::PI;

/// A unit-radius sphere at the origin, panels 0.07 D (657 panels).
fn sphere() -> Surface {
    Surface::new(Role::Body, body_surface(&Body::sphere(2.0).unwrap(), 0.14))
}

/// The sphere's 6×6 resistance with the wall at distance `h` along `−n`,
/// expressed in the wall's frame `(t₁, t₂, n)` (so that `z` is the normal).
fn in_wall_frame(s: &Surface, n: Vector3<f64>, h: f64) -> DMatrix<f64> {
    let n = n.normalize();
    let wall = PlaneWall::new(-n * h, n);
    let (r, _) = resistance_with(&wall, &[s], &[0], 1.0).unwrap();
    let t1 = n.cross(&Vector3::new(0.31, 0.72, 0.13)).normalize();
    let t2 = n.cross(&t1);
    let q = Matrix3::from_columns(&[t1, t2, n]);
    let mut big = DMatrix::zeros(6, 6);
    big.view_mut((0, 0), (3, 3)).copy_from(&q);
    big.view_mut((3, 3), (3, 3)).copy_from(&q);
    big.transpose() * r * big
}

#[test]
fn sphere_near_a_wall_matches_the_exact_solutions() {
    let s = sphere();
    // Measured errors at this mesh (0.07 D): ≤ 1.2 % at h/a = 1.1 (the gap
    // 0.1 a is one panel: the lubrication layer is barely resolved), ≤ 0.1 %
    // from h/a = 1.25 on; bars 2 % and 0.3 %. The coupling is 1e-3 of the
    // diagonal at h/a = 5: its relative error grows with h (5 % bar up to
    // h/a = 5, the sign beyond).
    for (k, n) in [
        Vector3::z(),
        Vector3::new(0.0, -1.0, 0.0),
        Vector3::new(1.0, 1.0, 1.0),
    ]
    .into_iter()
    .enumerate()
    {
        let heights: &[f64] = if k == 0 {
            &[1.1, 1.25, 1.5, 2.0, 3.0, 5.0, 10.0]
        } else {
            &[1.1, 2.0]
        };
        for &ha in heights {
            let r = in_wall_frame(&s, n, ha);
            let e = sphere_wall(ha).unwrap();
            let err = |got: f64, want: f64| (got / want - 1.0).abs();
            // Parallel: x and y are equivalent (both tangent).
            for (i, j, want, what) in [
                (0, 0, e.parallel, "parallel translation"),
                (1, 1, e.parallel, "parallel translation (y)"),
                (2, 2, e.perpendicular, "perpendicular translation (Brenner)"),
                (3, 3, e.rotation, "rotation parallel"),
                (4, 4, e.rotation, "rotation parallel (y)"),
                (5, 5, e.spin, "rotation about the normal (Jeffery)"),
            ] {
                // 2 % where the gap is one panel (h/a = 1.1), 0.3 % from
                // h/a = 1.25 on (measured ≤ 0.1 %, see above).
                let bar = if ha < 1.2 { 0.02 } else { 3e-3 };
                assert!(
                    err(r[(i, j)], want) < bar,
                    "normal {n:?} h/a {ha} {what}: {} vs {want}",
                    r[(i, j)]
                );
            }
            // Coupling T_y ← U_x and its mirror T_x ← U_y (opposite sign),
            // and the reciprocal F_x ← Ω_y.
            for (got, want) in [
                (r[(4, 0)], e.coupling),
                (r[(0, 4)], e.coupling),
                (-r[(3, 1)], e.coupling),
            ] {
                assert!(
                    got * want > 0.0,
                    "coupling sign at h/a {ha}: {got} vs {want}"
                );
                if ha <= 5.0 {
                    assert!(
                        err(got, want) < 0.05,
                        "coupling at h/a {ha}: {got} vs {want}"
                    );
                }
            }
        }
    }
}

#[test]
fn far_from_the_wall_is_free_space() {
    let s = sphere();
    let r = in_wall_frame(&s, Vector3::z(), 100.0);
    let (free, _) = resistance_with(&Oseen, &[&s], &[0], 1.0).unwrap();
    // Exact: 6π and 8π corrected by 9/16·(a/h) = 0.56 % (parallel), 9/8·(a/h)
    // = 1.1 % (normal), 5/16·(a/h)³ = 3e-7 (rotation); both numbers carry the
    // same 1e-4 discretisation error.
    let e = sphere_wall(100.0).unwrap();
    for (i, want) in [
        (0, e.parallel),
        (2, e.perpendicular),
        (3, e.rotation),
        (5, e.spin),
    ] {
        assert!(
            (r[(i, i)] / want - 1.0).abs() < 2e-4,
            "{i}: {} vs {want}",
            r[(i, i)]
        );
    }
    assert!((r[(0, 0)] / free[(0, 0)] - 1.0 - 9.0 / 1600.0).abs() < 1e-4);
    assert!((r[(3, 3)] / free[(3, 3)] - 1.0).abs() < 1e-5);
    assert!((free[(0, 0)] / (6.0 * PI) - 1.0).abs() < 1e-3);
    assert!(r[(4, 0)].abs() < 1e-7 * r[(0, 0)]);
}

use heliswim::app::bem::{BemRequest, Part, bem, resistance};
use heliswim::app::{BemOverrides, Loaded, Overrides, Silent, Source, load};
use heliswim::hydro::bem::swimmer::WallSpec;

fn preset(name: &str) -> Loaded {
    load(&Source::Preset(name.into()), &Overrides::default()).unwrap()
}

fn with_wall(mut l: Loaded, normal: [f64; 3], distance: f64) -> Loaded {
    l.config.channel = None;
    l.config.wall = Some(WallSpec { normal, distance });
    l
}

/// The field named by an input error.
fn field_of(e: heliswim::error::Error) -> String {
    match e {
        heliswim::error::Error::Input { field, .. } => field,
        other => panic!("expected an input error, got {other}"),
    }
}

#[test]
fn bad_walls_are_refused_naming_the_field() {
    let base = preset("base-case-near-wall");
    let cases: Vec<(Loaded, &str)> = vec![
        (with_wall(base.clone(), [0.0, 0.0, 0.0], 1.0), "wall.normal"),
        (
            with_wall(base.clone(), [0.0, f64::NAN, 1.0], 1.0),
            "wall.normal[1]",
        ),
        (
            with_wall(base.clone(), [0.0, 0.0, 1.0], -1.0),
            "wall.distance",
        ),
        // Body radius 0.5, tail reach 0.15: the body crosses the plane.
        (
            with_wall(base.clone(), [0.0, 0.0, 1.0], 0.3),
            "wall.distance",
        ),
        // In front of the body along the axis (body front at x = −0.5).
        (
            with_wall(base.clone(), [1.0, 0.0, 0.0], 0.45),
            "wall.distance",
        ),
    ];
    for (l, field) in cases {
        let e = heliswim::app::problem(&l.config).unwrap_err();
        assert_eq!(field_of(e), field);
    }
    let mut both = base.clone();
    both.config.channel = preset("base-case").config.channel;
    assert_eq!(
        field_of(heliswim::app::problem(&both.config).unwrap_err()),
        "wall"
    );
    // The one-solve-per-period model says why it cannot serve a wall.
    let e = bem(&base, &BemRequest::default(), &Silent).unwrap_err();
    assert!(e.to_string().contains("--time-stepping"), "{e}");
    assert_eq!(field_of(e), "wall");
}

#[test]
fn body_resistance_above_a_wall_is_the_exact_sphere_wall_one() {
    // The base case's unit-diameter sphere (μ = 100) one diameter above the
    // wall: h/a = 2. Default mesh (0.1 D): the sphere test's 0.03 % error at
    // h/a = 2, so 0.5 % bars every entry.
    let l = preset("base-case-near-wall");
    let r = resistance(&l, &BemOverrides::default(), Part::Body, 0.0, &Silent).unwrap();
    let m = &r.matrix;
    let e = sphere_wall(2.0).unwrap();
    let (mu, a) = (100.0, 0.5);
    for (i, want) in [
        (0, e.parallel * mu * a),
        (1, e.parallel * mu * a),
        (2, e.perpendicular * mu * a),
        (3, e.rotation * mu * a.powi(3)),
        (4, e.rotation * mu * a.powi(3)),
        (5, e.spin * mu * a.powi(3)),
    ] {
        assert!(
            (m[i][i] / want - 1.0).abs() < 5e-3,
            "{i}: {} vs {want}",
            m[i][i]
        );
    }
    // Coupling T_y ← U_x (wall below, normal +z), within 2 % and signed.
    let c = e.coupling * mu * a * a;
    assert!((m[4][0] / c - 1.0).abs() < 0.02, "{} vs {c}", m[4][0]);
    assert!(r.wall.is_some() && r.unknowns == 3 * 320);
    // The whole swimmer: 12×12, symmetric (reciprocal theorem) to the
    // discretisation's 1e-3.
    let s = resistance(&l, &BemOverrides::default(), Part::Swimmer, 0.0, &Silent).unwrap();
    let m = nalgebra::DMatrix::from_fn(12, 12, |i, j| s.matrix[i][j]);
    assert!((&m - m.transpose()).norm() < 1e-3 * m.norm());
}

/// The base case above its wall for two periods, the same swimmer in free
/// space against the same plane, and the wall run on a coarser mesh (one
/// refinement step, ×1.25 in panel size, below the preset's). Slow tier:
/// ~3.5 min on 2 cores.
#[test]
#[ignore = "slow: time-stepped near-wall, free-space and coarse-mesh runs (~3.5 min)"]
fn swimmer_circles_clockwise_near_a_wall_and_not_in_free_space() {
    use heliswim::app::bem::bem_time_stepping;
    let l = preset("base-case-near-wall");
    let req = BemRequest {
        periods: 2,
        free_space_reference: true,
        ..Default::default()
    };
    let r = bem_time_stepping(&l, &req, &Silent).unwrap();
    let (w, f) = (r.wall.unwrap(), r.wall_free_space.unwrap());
    eprintln!("near wall: {w:?}\nfree space: {f:?}");
    // A left-handed tail pushing the body first (as E. coli) circles
    // clockwise seen from the fluid side (Lauga et al. 2006).
    assert_eq!(w.circling, "clockwise");
    let rate = w.turning_rate.unwrap();
    // Free space: the screw axis of every period is the same (the body-frame
    // motion is periodic); what is left is the integrator's error at rtol
    // 1e-5, measured 3e-5 rad per period = 4 % of the wall's turning.
    assert!(
        f.turning_rate.unwrap().abs() < 0.1 * rate.abs(),
        "{:?}",
        f.turning_rate
    );
    // A pusher is drawn toward the wall (Berke et al. 2008; Shum et al. 2010):
    // here at 15 % of its speed, 4.5 times the free-space swimmer's drift
    // against the same plane (its helical path is tilted by 0.03 rad).
    assert!(w.drift_velocity < 0.0 && w.drift_velocity.abs() > 3.0 * f.drift_velocity.abs());
    assert!(r.stopped.is_none() && r.min_clearance.unwrap() > 0.0);
    // Mesh change: measured 0.33 % (rate) from refine 0.8 to 1.0 and 0.10 %
    // from 1.0 to 1.25; the bar is 2 %.
    let coarse = bem_time_stepping(
        &l,
        &BemRequest {
            periods: 2,
            overrides: BemOverrides {
                mesh: Some(0.8),
                ..Default::default()
            },
            ..Default::default()
        },
        &Silent,
    )
    .unwrap();
    let rc = coarse.wall.unwrap().turning_rate.unwrap();
    assert!((rc / rate - 1.0).abs() < 0.02, "{rc} vs {rate}");
}

/// A wall across the swimming direction, 0.2 D ahead of the body, with a
/// coarse mesh (its front panels resolve gaps down to ~0.17 D): the run
/// stops where the gap closes below that, with a clear message, and keeps
/// the samples computed until then. (From 0.25 D the approach took three
/// times as long for the same checks.)
#[test]
#[ignore = "slow: time-stepped approach to a wall (~8 s)"]
fn swimming_into_a_wall_stops_cleanly() {
    use heliswim::app::bem::bem_time_stepping;
    let mut l = with_wall(preset("base-case-near-wall"), [1.0, 0.0, 0.0], 0.7);
    l.config.mesh = Some(heliswim::hydro::bem::swimmer::MeshOptions {
        refine: 0.75,
        ..Default::default()
    });
    let req = BemRequest {
        periods: 12,
        ..Default::default()
    };
    let r = bem_time_stepping(&l, &req, &Silent).unwrap();
    let msg = r.stopped.clone().expect("the run should stop at the wall");
    assert!(
        msg.contains("plane wall") && msg.contains("closed below what the mesh resolves"),
        "{msg}"
    );
    let w = r.wall.unwrap();
    assert!(r.samples > 2 && w.distance_final < w.distance_initial);
    // The body's front (radius 0.5) stopped short of the plane.
    assert!(w.distance_min > 0.5, "{}", w.distance_min);
}

/// Close approach, as a user calls it: the default `resistance --part body
/// --estimate-error` of a unit-diameter sphere at gaps 0.1, 0.03 and 0.01
/// of its radius from a plane wall — across the sphere's mesh axis (its
/// equator faces the wall) and along it (a pole does) — against Brenner's
/// series. The bar: within 1 % or an honest error bar (actual ≤
/// 2 × estimate); measured 0.26–0.70 % with actual/estimate 0.21–0.87.
/// Every diagonal entry positive. The wall normal `z` (across the mesh
/// axis) is the error zoo's quick rows (computed once for both tests:
/// `common::quick_zoo`; a non-positive diagonal is refused by the solve
/// itself, `hydro::bem::check_positive`), the other normal here. ~6 s.
#[test]
fn a_sphere_close_to_a_wall_is_right_or_carries_its_error() {
    use heliswim::app::error_bars::{ErrorControl, resistance as with_bars};
    use heliswim::app::error_zoo::sphere_at_wall;
    let ctl = ErrorControl {
        tol: None,
        estimate_error: true,
    };
    let honest = |gap: f64, err: f64, est: f64| {
        assert!(
            err < 0.01 || err <= 2.0 * est,
            "gap {gap}: {err:e} vs estimate {est:e}"
        );
        assert!(
            err <= 2.0 * est.max(1e-4),
            "overconfident at gap {gap}: {err:e} vs {est:e}"
        );
    };
    for gap in [0.1, 0.03, 0.01] {
        let case = format!("sphere {gap} a from a wall, normal z");
        let r = crate::common::quick_zoo()
            .rows
            .iter()
            .find(|r| r.case == case && r.goal == "estimate")
            .unwrap_or_else(|| panic!("the zoo has no row {case}"));
        eprintln!(
            "normal z gap {gap}: error {:.2e}, estimate {:.2e}",
            r.actual, r.estimate
        );
        honest(gap, r.actual, r.estimate);
    }
    let normal = [1.0, 0.0, 0.0];
    for gap in [0.1, 0.03, 0.01] {
        let (l, checks) = sphere_at_wall(gap, normal).unwrap();
        let r = with_bars(&l, &BemOverrides::default(), Part::Body, 0.0, &ctl, &Silent).unwrap();
        let k = checks[0].entries[0];
        let m = &r.answer.matrix;
        let got = m[k / 6][k % 6];
        let err = (got / checks[0].reference[0] - 1.0).abs();
        let est = r.error_estimate["matrix"][k / 6][k % 6].as_f64().unwrap() / got;
        eprintln!("normal x gap {gap}: error {err:.2e}, estimate {est:.2e}");
        honest(gap, err, est);
        for (i, row) in m.iter().enumerate().take(6) {
            assert!(row[i] > 0.0, "diagonal {i} at gap {gap}: {}", row[i]);
        }
    }
}

/// A gap below what the default mesh can resolve (0.001 radii: more panels
/// than the fast solve is known to converge on) is refused before anything
/// is solved, naming the gap — exit 2 — with the wall normal across the
/// mesh axis and along it; so is its dry run.
#[test]
fn an_unresolvable_gap_is_refused_with_exit_2() {
    let dir = std::env::temp_dir().join("heliswim-close-gap");
    std::fs::create_dir_all(&dir).unwrap();
    for (k, normal) in ["[0.0, 0.0, 1.0]", "[1.0, 0.0, 0.0]"].iter().enumerate() {
        let path = dir.join(format!("sphere-{k}.toml"));
        std::fs::write(
            &path,
            format!(
                "units = \"dimensionless\"\n[fluid]\nviscosity = 1.0\n[body]\nshape = \"sphere\"\ndiameter = 1.0\n[wall]\ndistance = 0.5005\nnormal = {normal}\n"
            ),
        )
        .unwrap();
        for extra in [&[][..], &["--dry-run"][..]] {
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_heliswim"))
                .args([
                    "resistance",
                    "--config",
                    path.to_str().unwrap(),
                    "--part",
                    "body",
                ])
                .args(extra)
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{err}");
            assert!(
                err.contains("resolving the gap between the body and the plane wall")
                    && err.contains("mesh.gap_ratio"),
                "{err}"
            );
        }
    }
}
