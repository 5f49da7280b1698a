//! `heliswim flow`: the fluid velocity around the swimmer — far-field decay
//! of the free and the dragged swimmer, no-slip on the body, points inside
//! the parts, frames, bad input.

use heliswim::app::flow::{FlowFrame, FlowReport, FlowRequest, Plane, flow, read_points};
use heliswim::app::{self, BemOverrides, Overrides, Silent, Source};

fn run(points: Vec<[f64; 3]>, tail_not_rotating: bool, frame: FlowFrame) -> FlowReport {
    let l = app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
    let req = FlowRequest {
        points,
        tail_rotating: !tail_not_rotating,
        phase: 0.3,
        flow_frame: frame,
        overrides: BemOverrides {
            free_space: true,
            ..Default::default()
        },
        ..Default::default()
    };
    flow(&l, &req, &Silent).unwrap()
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[test]
fn far_field_decays_like_a_force_dipole_when_free_and_a_stokeslet_when_dragged() {
    // The base case in free space. A force-free
    // swimmer's far field is a force dipole, |u| ∝ r⁻²; a dragged one
    // (tail not rotating, net force ≠ 0) is a Stokeslet, |u| ∝ r⁻¹. The
    // exponent from r = 200 and 400 body diameters (far beyond the swimmer) along
    // three directions;
    // the next terms are r⁻³ and r⁻², so the exponents are
    // within a few hundredths of the leading ones (measured: −1.991, −2.010,
    // −2.022 and −1.003, −1.005, −1.003).
    let dirs = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.577, 0.577, 0.577]];
    let r = [200.0, 400.0];
    let pts: Vec<[f64; 3]> = r
        .iter()
        .flat_map(|r| dirs.iter().map(move |d| [d[0] * r, d[1] * r, d[2] * r]))
        .collect();
    for (dragged, expected) in [(false, -2.0), (true, -1.0)] {
        let f = run(pts.clone(), dragged, FlowFrame::Lab);
        let nf = norm(&f.net_force);
        if dragged {
            assert!(nf > 1e-3, "the dragged swimmer carries a force: {nf}");
        } else {
            assert!(nf < 1e-9, "the free swimmer is force-free: {nf}");
        }
        for k in 0..dirs.len() {
            let (a, b) = (
                norm(&f.velocity[k].unwrap()),
                norm(&f.velocity[k + dirs.len()].unwrap()),
            );
            let exponent = (b / a).ln() / (r[1] / r[0]).ln();
            assert!(
                (exponent - expected).abs() < 0.05,
                "dragged {dragged}, direction {k}: exponent {exponent}"
            );
        }
    }
}

#[test]
fn flow_meets_the_body_without_slip() {
    // Approaching the body's surface from the fluid the velocity tends to
    // the body's rigid motion U + Ω × x_s at the surface point; the
    // difference falls like the distance δ (the shear across the gap; the
    // quadrature stays accurate down to an eighth of a panel). Measured at
    // δ = 0.1, 0.05, 0.025, 0.0125 D: 0.32, 0.18, 0.096, 0.050 of |U + Ω × x_s|.
    let deltas = [0.1, 0.05, 0.025, 0.0125];
    let pts: Vec<[f64; 3]> = deltas.iter().map(|d| [0.0, 0.5 + d, 0.0]).collect();
    let f = run(pts, false, FlowFrame::Lab);
    let (u, w) = (f.body_velocity, f.body_angular_velocity);
    let xs = [0.0, 0.5, 0.0];
    let rigid = [
        u[0] + w[1] * xs[2] - w[2] * xs[1],
        u[1] + w[2] * xs[0] - w[0] * xs[2],
        u[2] + w[0] * xs[1] - w[1] * xs[0],
    ];
    let errs: Vec<f64> = f
        .velocity
        .iter()
        .map(|v| {
            let v = v.unwrap();
            norm(&[v[0] - rigid[0], v[1] - rigid[1], v[2] - rigid[2]]) / norm(&rigid)
        })
        .collect();
    for k in 1..errs.len() {
        let ratio = errs[k - 1] / errs[k];
        assert!(ratio > 1.6 && ratio < 2.2, "errors {errs:?}");
    }
    assert!(errs[3] < 0.06, "errors {errs:?}");
}

#[test]
fn points_inside_the_parts_are_reported_not_computed_and_frames_differ_by_u() {
    let pts = vec![[0.0, 0.0, 0.0], [0.6, 0.0, 0.0], [0.0, 3.0, 0.0]];
    let lab = run(pts.clone(), false, FlowFrame::Lab);
    assert_eq!(lab.inside, vec![Some("body"), Some("tail"), None]);
    assert!(lab.velocity[0].is_none() && lab.velocity[1].is_none());
    let sw = run(pts, false, FlowFrame::Swimmer);
    let (a, b) = (lab.velocity[2].unwrap(), sw.velocity[2].unwrap());
    for k in 0..3 {
        assert!((a[k] - b[k] - lab.body_velocity[k]).abs() < 1e-15);
    }
}

#[test]
fn bad_points_are_clear_errors() {
    let dir = std::env::temp_dir().join(format!("heliswim-flow-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (text, needle) in [
        ("a,b,c\n1,2,3\n", "header must be `x,y,z`"),
        ("x,y,z\n1,two,3\n", "row 2"),
    ] {
        let p = dir.join("p.csv");
        std::fs::write(&p, text).unwrap();
        let e = read_points(&p).unwrap_err().to_string();
        assert!(e.contains("--points") && e.contains(needle), "{e}");
    }
    let l = app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
    for (pts, field) in [
        (vec![], "--points"),
        (vec![[0.0, f64::NAN, 0.0]], "--points (row 1)"),
    ] {
        let req = FlowRequest {
            points: pts,
            ..Default::default()
        };
        let e = flow(&l, &req, &Silent).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
}

fn base() -> app::Loaded {
    app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap()
}

fn plane_request(plane: Plane, extent: Option<[f64; 4]>, resolution: usize) -> FlowRequest {
    FlowRequest {
        plane: Some(plane),
        extent,
        resolution,
        offset: 0.2,
        phase: 0.3,
        overrides: BemOverrides {
            free_space: true,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn a_plane_grid_is_laid_out_row_by_row_and_agrees_with_the_same_points() {
    // xz plane at y = 0.2 over [−1, 3] × [−1, 1], 21 points along x → 11 along z.
    let r = flow(
        &base(),
        &plane_request(Plane::Xz, Some([-1.0, 3.0, -1.0, 1.0]), 21),
        &Silent,
    )
    .unwrap();
    let g = r.grid.as_ref().unwrap();
    assert_eq!((g.na, g.nb), (21, 11));
    assert_eq!(r.points.len(), 231);
    // First coordinate (x) fastest, the offset in y.
    assert_eq!(r.points[1], [-0.8, 0.2, -1.0]);
    assert_eq!(r.points[21], [-1.0, 0.2, -0.8]);
    assert!(r.points.iter().all(|p| p[1] == 0.2));
    // Some grid points fall inside the body (radius 0.5 at y = 0.2).
    assert!(r.inside.contains(&Some("body")));
    // The same points given as a list give the same velocities (1e-12: one
    // code path, the layout is what is checked).
    let picks = [0usize, 57, 230];
    let pts: Vec<[f64; 3]> = picks.iter().map(|&k| r.points[k]).collect();
    let q = run(pts, false, FlowFrame::Lab);
    for (i, &k) in picks.iter().enumerate() {
        let (a, b) = (r.velocity[k].unwrap(), q.velocity[i].unwrap());
        for c in 0..3 {
            assert!((a[c] - b[c]).abs() <= 1e-12 * norm(&a), "{a:?} vs {b:?}");
        }
    }
    // Surfaces for VTK: every body and tail panel (3 unknowns each).
    assert_eq!(r.surfaces.len() * 3, r.unknowns);
}

#[test]
fn the_default_extent_holds_the_swimmer_and_plots_and_vtk_are_written() {
    let dir = std::env::temp_dir().join(format!("heliswim-flow-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut req = plane_request(Plane::Xy, None, 40);
    req.plot = Some(dir.join("xy.svg"));
    req.vtk = Some(dir.join("xy.vtu"));
    let r = flow(&base(), &req, &Silent).unwrap();
    let e = r.grid.as_ref().unwrap().extent;
    // Body from −0.5 to 0.5, tail to ≈ 2.65 (base case), half a body length around.
    assert!(
        e[0] <= -0.99 && e[1] >= 3.0 && e[2] <= -0.99 && e[3] >= 0.99,
        "{e:?}"
    );
    let svg = std::fs::read_to_string(dir.join("xy.svg")).unwrap();
    // Dimensionless preset: axes in body diameters, speeds in D·f.
    assert!(svg.contains("x (D)") && svg.contains("speed (D·f)"));
    assert_eq!(r.written.len(), 3);
    let field = std::fs::read_to_string(dir.join("xy.vtu")).unwrap();
    assert!(field.contains(&format!("NumberOfPoints=\"{}\"", r.points.len())));
    let surf = std::fs::read_to_string(dir.join("xy.surface.vtu")).unwrap();
    assert!(surf.contains(&format!("NumberOfCells=\"{}\"", r.surfaces.len())));
}

#[test]
fn bad_planes_are_clear_errors() {
    let l = base();
    let err = |req: FlowRequest| flow(&l, &req, &Silent).unwrap_err().to_string();
    assert!(err(plane_request(Plane::Xy, None, 1)).contains("--resolution"));
    assert!(err(plane_request(Plane::Xy, None, 100_000)).contains("--resolution"));
    assert!(err(plane_request(Plane::Xy, Some([1.0, 0.0, 0.0, 1.0]), 10)).contains("--extent"));
    assert!(
        err(plane_request(
            Plane::Xy,
            Some([0.0, f64::NAN, 0.0, 1.0]),
            10
        ))
        .contains("--extent[1]")
    );
    let mut r = plane_request(Plane::Xy, None, 10);
    r.vtk = Some("x.vtk".into());
    assert!(err(r).contains("--vtk"));
    let mut r = plane_request(Plane::Xy, None, 10);
    r.plane = None;
    r.points = vec![[5.0, 0.0, 0.0]];
    r.plot = Some("x.png".into());
    assert!(err(r).contains("--plot"));
    // Grids beyond the cap are refused before any work (1000 × 1000).
    assert!(
        err(plane_request(Plane::Xy, Some([0.0, 1.0, 0.0, 1.0]), 1000)).contains("--resolution")
    );
}

#[test]
fn above_a_plane_wall_the_flow_vanishes_on_the_wall() {
    // base-case-near-wall: wall z = −1 below the body centre. Blake's
    // kernel is exactly zero on the plane, so u → 0 linearly in the height
    // h above it (no-slip); points on or behind it are reported as `wall`.
    let l = app::load(
        &Source::Preset("base-case-near-wall".into()),
        &Overrides::default(),
    )
    .unwrap();
    let pts: Vec<[f64; 3]> = [2e-2, 1e-2, 5e-3]
        .iter()
        .map(|h| [0.3, 0.1, -1.0 + h])
        .chain([[0.3, 0.1, -1.0], [0.3, 0.1, -1.5], [0.3, 0.1, -0.6]])
        .collect();
    let r = flow(
        &l,
        &FlowRequest {
            points: pts,
            phase: 0.4,
            ..Default::default()
        },
        &Silent,
    )
    .unwrap();
    assert_eq!(&r.inside[3..5], &[Some("wall"), Some("wall")]);
    let u: Vec<f64> = (0..3).map(|k| norm(&r.velocity[k].unwrap())).collect();
    let far = norm(&r.velocity[5].unwrap());
    println!("|u| at h = 0.02, 0.01, 0.005: {u:?}; at 0.4: {far}");
    // Linear in h: halving h halves |u| (within 10 %: the O(h²) term).
    for k in 0..2 {
        let ratio = u[k] / u[k + 1];
        assert!((ratio - 2.0).abs() < 0.2, "ratio {ratio}");
    }
    assert!(u[2] < 0.05 * far);
    // The swimmer is force-free above the wall too (the parts' forces are
    // O(50) here; measured net 1.5e-14).
    assert!(norm(&r.net_force) < 1e-9);
}
