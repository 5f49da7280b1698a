//! Boundary-integral solver: exact solutions, wall corrections, refinement,
//! the paper's CFD validation, and bad input.

use crate::common;

use heliswim::analysis::period_average;
use heliswim::app::{self, Overrides, Silent, Source};
use heliswim::geometry::Body;
use heliswim::geometry::mesh::{CylinderPatch, DiskPatch, body_surface, panels};
use heliswim::hydro::bem::swimmer::{BemModel, ChannelSpec, MeshOptions, surfaces};
use heliswim::hydro::bem::{Role, Surface, resistance};
use heliswim::hydro::body::body_resistance;
use heliswim::hydro::{Configuration, Hydrodynamics};
use heliswim::problem::Problem;
use std::f64::consts::PI;
use std::process::Command;

fn body_errors(body: &Body, spacing: f64) -> [f64; 6] {
    let s = Surface::new(Role::Body, body_surface(body, spacing));
    let (r, _) = resistance(&[&s], &[0], 1.0).unwrap();
    let ex = body_resistance(body, 1.0).unwrap();
    let mut e = [0.0; 6];
    for k in 0..6 {
        let exact = if k < 3 {
            ex.translation[k]
        } else {
            ex.rotation[k - 3]
        };
        e[k] = (r[(k, k)] - exact).abs() / exact;
    }
    e
}

#[test]
fn sphere_translation_and_rotation() {
    // Default body mesh (spacing 0.1 D, 320 panels). A translating
    // sphere's density is uniform (3μU/2a, Stokes), which piecewise-constant
    // panels hold exactly: only the curved panels' quadrature errs (measured
    // 1.6e-8–7.0e-8; bar 1e-6). A rotating one's varies as n × Ω across each
    // panel: second order in the panel size (measured 2.0e-4–2.9e-4; bar 1e-3).
    let e = body_errors(&Body::sphere(1.0).unwrap(), 0.1);
    for (k, v) in e.iter().enumerate() {
        let bar = if k < 3 { 1e-6 } else { 1e-3 };
        assert!(*v < bar, "component {k}: relative error {v}");
    }
}

#[test]
fn prolate_spheroids_match_exact_coefficients() {
    for ar in [2.0, 5.0] {
        let e = body_errors(&Body::spheroid(ar, 1.0).unwrap(), 0.1);
        // Bar 0.2 %; measured < 2e-4.
        for (k, v) in e.iter().enumerate() {
            assert!(*v < 2e-3, "AR {ar} component {k}: {v}");
        }
    }
}

#[test]
fn refinement_study_second_order() {
    // Axial rotation of a 2:1 spheroid: errors at spacings 0.2, 0.1, 0.05.
    let body = Body::spheroid(2.0, 1.0).unwrap();
    let e: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|h| body_errors(&body, *h)[3])
        .collect();
    // Piecewise-constant densities: O(h²) until the quadrature floor (~1e-4).
    assert!(e[1] < e[0] / 4.0, "{e:?}");
    assert!(e[2] < e[1], "{e:?}");
    assert!(e[2] < 2e-4, "{e:?}");
}

/// Haberman & Sayre (1958) wall-correction factor for a sphere on the axis of a long tube.
fn haberman(l: f64) -> f64 {
    (1.0 - 0.75857 * l.powi(5))
        / (1.0 - 2.1050 * l + 2.0865 * l.powi(3) - 1.7068 * l.powi(5) + 0.72603 * l.powi(6))
}

#[test]
fn sphere_in_tube_matches_haberman_sayre() {
    for lam in [0.1, 0.2, 0.3] {
        let a = 0.5;
        let r = a / lam;
        let len = 8.0 * r;
        let sphere = Surface::new(Role::Body, body_surface(&Body::sphere(1.0).unwrap(), 0.1));
        // A sealed tube of 8 radii: end effects decay like exp(−4.2 x/R).
        let cyl = CylinderPatch {
            radius: r,
            offset: (0.0, 0.0),
            range: (-len / 2.0, len / 2.0),
            focus: (-a, a),
            growth: 0.0,
            max_grading: 1.0,
        };
        let mut wall = panels(cyl, 0.25 * r);
        for x in [-len / 2.0, len / 2.0] {
            wall.extend(panels(
                DiskPatch {
                    x,
                    radius: r,
                    offset: (0.0, 0.0),
                },
                0.25 * r,
            ));
        }
        let wall = Surface::new(Role::ChannelWall, wall);
        let (res, _) = resistance(&[&sphere, &wall], &[0], 1.0).unwrap();
        let k = res[(0, 0)] / (3.0 * PI);
        let err = (k - haberman(lam)).abs() / haberman(lam);
        // Bar 1 %; measured 0.12 %, 0.31 %, 0.55 %.
        assert!(
            err < 0.01,
            "λ = {lam}: K = {k}, Haberman–Sayre {}",
            haberman(lam)
        );
    }
}

#[test]
fn grand_resistance_is_symmetric_positive_definite_and_rotates() {
    let p = common::preset_problem("base-case");
    let m = BemModel::new(&p.swimmer, p.viscosity, &MeshOptions::default(), None).unwrap();
    let r = m.r0;
    let asym = (r - r.transpose()).norm() / r.norm();
    // Reciprocal theorem: exact R is symmetric; the discretisation keeps it to ~1e-3.
    assert!(asym < 5e-3, "asymmetry {asym}");
    let sym = (r + r.transpose()) * 0.5;
    assert!(sym.symmetric_eigenvalues().min() > 0.0);
    // One solve per period: the rotated matrix equals a direct solve at ψ = 0.9
    // to discretisation accuracy (the body mesh itself is not rotated).
    let psi = 0.9;
    let s = surfaces(&p.swimmer, &MeshOptions::default(), None, psi).unwrap();
    let (direct, _) = resistance(&[&s[0], &s[1]], &[0, 1], p.viscosity).unwrap();
    let rot = m.resistance(&Configuration::at_phase(psi)).unwrap().0;
    let mut diff = 0.0f64;
    for i in 0..12 {
        for j in 0..12 {
            diff = diff.max((direct[(i, j)] - rot[(i, j)]).abs());
        }
    }
    assert!(
        diff < 5e-3 * rot.amax(),
        "max diff {diff} of {}",
        rot.amax()
    );
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): heavy boundary-integral work"]
fn e_coli_minicell_matches_paper_cfd() {
    // Table IV: the paper's CFD gives V_x = 0.194 D f, Ω_x = 0.3647 f in a
    // channel ten body diameters wide. Measured: 0.1922 and 0.3691.
    let p = common::preset_problem("e-coli-minicell-cfd");
    let m = p.bem_model().unwrap();
    let a = period_average(&m, &p.actuation, &p.dofs, 32).unwrap();
    let v = a.velocity.x.abs();
    let w = a.angular_velocity.x.abs() / (2.0 * PI);
    assert!((v / 0.194 - 1.0).abs() < 0.02, "V_x = {v}");
    assert!((w / 0.3647 - 1.0).abs() < 0.02, "Ω_x = {w}");
    // Force-free: body and tail forces cancel.
    assert!((a.body_force + a.tail_force).norm() < 1e-9 * a.body_force.norm());
    assert!(
        a.body_force.x > 0.0,
        "drag on the body opposes its motion toward −x"
    );
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): three solves up to 29,304 unknowns, ~40 s"]
fn the_first_robot_in_its_sealed_tube_has_an_error_bar_within_two_percent() {
    // Issue #44: `bem --preset robot-tail-1 --estimate-error` in the
    // robot's sealed tube at the preset's mesh (1.5× the default panels):
    // the period-average speed's bar ≤ 2 % (measured 0.45 %, 1.43 % when the
    // fast solve compressed the tube to 1e-4 only; 19 % at the default
    // mesh, 5.0 % in the open tube), the body rotation's ≤ 0.1 % (0.042 %). The bar is Richardson's from three meshes at ratio 1.25
    // (analysis::refinement), guarded where the sequence is not monotone.
    use heliswim::app::robots::{Ends, row};
    let r = row("robot-tail-1", Ends::Sealed, &heliswim::app::Silent).unwrap();
    assert!(r.velocity.relative() <= 0.02, "{r:?}");
    assert!(r.rotation.relative() <= 1e-3, "{r:?}");
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): dense reference of 12,636 unknowns, ~12 s, 1.9 GB"]
fn fast_solve_of_the_minicell_in_its_channel_matches_the_dense_lu() {
    // Issue #11 target 2: the E. coli minicell of Table IV in its channel
    // (12,636 unknowns) by the H-matrix + GMRES solve that `mesh.solver =
    // "auto"` picks, against the dense solve: V_x and Ω_x within 0.3 %
    // (measured 1.8e-4 and 8e-6 relative), the stored matrices under a
    // third of the dense double-precision matrix (measured 24 %). The
    // dense reference is the mixed-precision one (single-precision LU,
    // GMRES on the double-precision matrix to a residual of 1e-12): the
    // double-precision LU's answer to 1e-10
    // (`the_mixed_dense_solve_gives_the_double_precision_resistance`), in
    // about half its time.
    use heliswim::hydro::bem::fast::Solver;
    let mut p = common::preset_problem("e-coli-minicell-cfd");
    let fast = p.bem_model().unwrap();
    let st = fast
        .fast
        .expect("auto picks the fast solve above 6,000 unknowns");
    p.mesh.solver = Solver::Mixed;
    let dense = p.bem_model().unwrap();
    assert!(dense.fast.is_none());
    assert_eq!(dense.unknowns, fast.unknowns);
    let avg = |m: &BemModel| period_average(m, &p.actuation, &p.dofs, 32).unwrap();
    let (a, b) = (avg(&fast), avg(&dense));
    let dv = (a.velocity.x / b.velocity.x - 1.0).abs();
    let dw = (a.angular_velocity.x / b.angular_velocity.x - 1.0).abs();
    assert!(dv < 3e-3 && dw < 3e-3, "V_x {dv:e}, Ω_x {dw:e} ({st:?})");
    let dense_bytes = 8.0 * (dense.unknowns as f64).powi(2);
    assert!(
        (fast.memory_bytes as f64) < dense_bytes / 3.0,
        "{} vs {dense_bytes}",
        fast.memory_bytes
    );
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): fast solves of 12,213 and 49,086 unknowns, ~35 s"]
fn the_coarse_level_keeps_gmres_iterations_from_growing_with_the_mesh() {
    // Issue #43's first line: the E. coli minicell in free space at mesh 1
    // and mesh 2 (12,213 and 49,086 unknowns, 12 unit motions, GMRES to
    // 1e-5): iterations within 1.5× of each other with the two-level
    // preconditioner (measured 7 and 10), where the Schwarz blocks alone
    // take more than twice as many at the finer mesh (measured 14 and 32).
    use heliswim::hydro::bem::fast::Solver;
    let p = common::preset_problem("e-coli-minicell");
    let iterations = |refine: f64, coarse: bool| {
        let mut mesh = p.mesh;
        mesh.refine = refine;
        let mut s = heliswim::hydro::bem::swimmer::scene(&p.swimmer, &mesh, None, 0.0).unwrap();
        s.solver = Solver::Hmatrix;
        if !coarse {
            s.fast.coarse.max_aggregates = 0;
        }
        let st = s
            .resistance_stats(&[Role::Body, Role::Tail], p.viscosity)
            .unwrap()
            .fast
            .expect("the fast solve ran");
        assert_eq!(st.aggregates > 0, coarse, "{st:?}");
        st.gmres.iterations as f64
    };
    let (a, b) = (iterations(1.0, true), iterations(2.0, true));
    assert!(b <= 1.5 * a, "two-level: {a} and {b} iterations");
    let (c, d) = (iterations(1.0, false), iterations(2.0, false));
    assert!(d > 2.0 * c, "blocks alone: {c} and {d} iterations");
    assert!(a < c && b < d, "{a} < {c}, {b} < {d}");
}

#[test]
fn bad_meshes_and_channels_are_clear_errors() {
    let p = common::preset_problem("base-case");
    let coarse = MeshOptions {
        tail_around: 4,
        ..MeshOptions::default()
    };
    let e = BemModel::new(&p.swimmer, p.viscosity, &coarse, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("mesh.tail_around"), "{e}");
    let e = BemModel::new(
        &p.swimmer,
        p.viscosity,
        &MeshOptions {
            body_spacing: 0.9,
            ..MeshOptions::default()
        },
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("mesh.body_spacing"), "{e}");
    let narrow = ChannelSpec {
        diameter: 0.9,
        length: 10.0,
        center: None,
        offset: [0.0, 0.0],
        capped: false,
    };
    let e = BemModel::new(
        &p.swimmer,
        p.viscosity,
        &MeshOptions::default(),
        Some(&narrow),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("channel.diameter") && e.contains("touches"),
        "{e}"
    );
    let short = ChannelSpec {
        diameter: 10.0,
        length: 2.0,
        ..narrow
    };
    let e = BemModel::new(
        &p.swimmer,
        p.viscosity,
        &MeshOptions::default(),
        Some(&short),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("channel.length"), "{e}");
    // Two coincident spheres: duplicated rows make the system singular.
    let s = Surface::new(Role::Body, body_surface(&Body::sphere(1.0).unwrap(), 0.2));
    let e = resistance(&[&s, &s.clone()], &[0], 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("singular"), "{e}");
}

#[test]
fn cli_bem_and_resistance_json() {
    let exe = env!("CARGO_BIN_EXE_heliswim");
    let out = Command::new(exe)
        .args(["bem", "--preset", "base-case", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "mean_velocity",
        "mean_angular_velocity",
        "body_force_mean",
        "tail_force_mean",
        "unknowns",
        "seconds",
    ] {
        assert!(!v[key].is_null(), "missing {key}");
    }
    assert!(v["unknowns"].as_u64().unwrap() > 1000);
    let out = Command::new(exe)
        .args([
            "resistance",
            "--preset",
            "base-case",
            "--part",
            "swimmer",
            "--json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let m = v["matrix"].as_array().unwrap();
    assert_eq!(m.len(), 12);
    assert_eq!(m[0].as_array().unwrap().len(), 12);
    let out = Command::new(exe)
        .args([
            "resistance",
            "--preset",
            "base-case",
            "--part",
            "body",
            "--free-space",
            "--json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let m = v["matrix"].as_array().unwrap();
    assert_eq!(m.len(), 6);
    // The isolated sphere: 3πμD with μ = 100, D = 1 (0.5 % bar).
    let fx = m[0][0].as_f64().unwrap();
    assert!((fx / (300.0 * PI) - 1.0).abs() < 5e-3, "{fx}");
    // Time series over a whole period (forces on body and tail, velocities, power).
    let csv_path = std::env::temp_dir().join(format!("heliswim-bem-{}.csv", std::process::id()));
    let out = Command::new(exe)
        .args([
            "bem",
            "--preset",
            "base-case",
            "--out",
            csv_path.to_str().unwrap(),
            "--periods",
            "1",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let mut rd = csv::Reader::from_path(&csv_path).unwrap();
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 65);
    let col = |name: &str| {
        heliswim::output::csv::CSV_HEADER
            .iter()
            .position(|h| *h == name)
            .unwrap()
    };
    for r in &rows {
        // Force-free at every instant: body and tail x-forces cancel.
        let fb: f64 = r[col("f_body_x")].parse().unwrap();
        let ft: f64 = r[col("f_tail_x")].parse().unwrap();
        assert!((fb + ft).abs() < 1e-8 * fb.abs());
        assert!(r[col("motor_power")].parse::<f64>().unwrap() > 0.0);
    }
    let out = Command::new(exe)
        .args(["bem", "--preset", "base-case", "--channel-diameter", "1.0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("channel.diameter"));
}

#[test]
fn slender_rotating_helix_agrees_with_slender_body_theory() {
    use heliswim::geometry::mesh::tail_surface;
    use heliswim::geometry::{Handedness, Helix};
    use heliswim::hydro::sbt::tail_resistance_sbt;
    // Four turns, r_t/λ = 0.01, B₀/λ = 0.2: thrust (F_x per Ω_x), drag and torque.
    let h = Helix::new(0.2, 1.0, 4.0, 0.01, Handedness::Left, 0.0, 0.0).unwrap();
    let s = Surface::new(
        Role::Tail,
        tail_surface(&h, 0.0, 2.0 * PI * 0.01 / 8.0, 4.0),
    );
    let (bem, _) = resistance(&[&s], &[0], 1.0).unwrap();
    let sbt = tail_resistance_sbt(&h, 1.0, 200).unwrap();
    // Measured: drag +0.8 %, thrust coupling +1.7 %, axial torque −1.1 % (SBT
    // omits the filament's own spin torque 4πμa²ℓ, 1.3 % here), lateral +0.2 %.
    for (i, j) in [(0, 0), (0, 3), (3, 3), (1, 1), (4, 4)] {
        let rel = (sbt[(i, j)] - bem[(i, j)]).abs() / bem[(i, j)].abs();
        assert!(
            rel < 0.03,
            "R[{i}{j}]: SBT {} vs BEM {}",
            sbt[(i, j)],
            bem[(i, j)]
        );
    }
}

#[test]
fn flow_around_translating_and_rotating_sphere_is_exact() {
    use heliswim::hydro::bem::{densities, velocity_at};
    use nalgebra::Vector3;
    let a = 0.5;
    let s = Surface::new(Role::Body, body_surface(&Body::sphere(1.0).unwrap(), 0.1));
    let u = Vector3::new(0.3, -0.2, 1.0);
    let w = Vector3::new(0.0, 0.7, 0.2);
    let f = densities(&[&s], &[Some((u, w))], 2.0).unwrap();
    let pts: Vec<Vector3<f64>> = [1.5, 2.0, 4.0]
        .iter()
        .flat_map(|r| {
            [
                Vector3::new(r * a, 0.0, 0.0),
                Vector3::new(0.3, r * a, -0.2).normalize() * (r * a),
            ]
        })
        .chain([Vector3::new(0.1, -0.1, 0.05)])
        .collect();
    let v = velocity_at(&[&s], &f, 2.0, &pts);
    for (x, got) in pts.iter().zip(&v) {
        let r = x.norm();
        let exact = if r < a {
            // Inside the rigid sphere the single layer reproduces its motion.
            u + w.cross(x)
        } else {
            // Stokes (1851): translating sphere; rotlet field of a rotating sphere.
            (u / r + x * (u.dot(x) / r.powi(3))) * (0.75 * a)
                + (u / r.powi(3) - x * (3.0 * u.dot(x) / r.powi(5))) * (0.25 * a.powi(3))
                + w.cross(x) * (a / r).powi(3)
        };
        // Discretisation error of the default mesh: ~3e-4 of |U| (bar 3e-3, ten times that).
        assert!(
            (got - exact).norm() < 3e-3 * u.norm(),
            "x = {x}: {got} vs {exact}"
        );
    }
}

#[test]
fn channel_time_stepping_reuses_the_wall_and_matches_the_rotation_model() {
    use heliswim::hydro::bem::stepping::ChannelStepper;
    use nalgebra::{UnitQuaternion, Vector3};
    let p = common::preset_problem("base-case");
    let ch = p.channel.unwrap();
    let stepper = ChannelStepper::new(&p.swimmer, p.viscosity, &p.mesh, &ch).unwrap();
    let full = p.bem_model().unwrap();
    // At the start the Schur-complement solve equals the full solve (same
    // panels, the same quadrature, so the same matrix: the mixed solve's
    // residual 1e-11 bounds the difference).
    let start = Configuration::at_phase(0.0);
    let r = stepper.resistance(&start).unwrap().0;
    let same = (r - full.r0).norm() / full.r0.norm();
    // Measured 1.1e-11 (with the one-solve model's tiers, before the one quadrature).
    assert!(same < 1e-9, "the Schur-complement solve: {same:e}");
    // Swimmer moved 0.4 along the axis = channel moved −0.4 (same panels, shifted).
    let shifted = ChannelSpec {
        center: Some(
            ch.center
                .unwrap_or(0.5 * (p.swimmer.axial_extent().0 + p.swimmer.axial_extent().1))
                - 0.4,
        ),
        ..ch
    };
    let moved = BemModel::new(&p.swimmer, p.viscosity, &p.mesh, Some(&shifted)).unwrap();
    let cfg = Configuration {
        tail_phase: 0.0,
        position: Vector3::new(0.4, 0.0, 0.0),
        orientation: UnitQuaternion::identity(),
    };
    let r = stepper.resistance(&cfg).unwrap().0;
    assert!(
        (r - moved.r0).norm() < 1e-6 * moved.r0.norm(),
        "{}",
        (r - moved.r0).norm() / moved.r0.norm()
    );
    // Rolled by θ with the tail at phase 0 = tail at phase θ in a coaxial channel
    // (up to the wall mesh, which is not rotation invariant).
    let th = 0.7;
    let cfg = Configuration {
        tail_phase: 0.0,
        position: Vector3::zeros(),
        orientation: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), th),
    };
    let r = stepper.resistance(&cfg).unwrap().0;
    let expect = full.r0; // swimmer frame: the tail sits at phase 0 in both
    assert!((r - expect).norm() < 5e-3 * expect.norm());
    // Touching the wall is an error, not a NaN.
    let cfg = Configuration {
        tail_phase: 0.0,
        position: Vector3::new(0.0, 4.9, 0.0),
        orientation: UnitQuaternion::identity(),
    };
    let e = stepper.resistance(&cfg).unwrap_err().to_string();
    assert!(
        e.contains("contact") && e.contains("channel") && e.contains("touch or cross"),
        "{e}"
    );
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): heavy boundary-integral work"]
fn hi_coefficients_of_the_base_case() {
    use heliswim::analysis::hi::{extract, series};
    let p = common::preset_problem("base-case");
    // The full report (refined, free space, ramps, joint table), shared
    // with the joint table's test; its main run is the preset's mesh at 64
    // samples per period.
    let report = common::base_case_hi();
    let h = report.main.hi;
    // Table VI: Υ_T,x = 2.24, Υ_R,x = 1.09 (paper, CFD). Measured 2.09 and 1.073.
    assert!((h.upsilon_t_x / 2.24 - 1.0).abs() < 0.1, "{h:?}");
    assert!((h.upsilon_r_x / 1.09 - 1.0).abs() < 0.03, "{h:?}");
    // Fig. 7's claim (eq. 19 predicts the lateral body force, classic RFT
    // does not) is tested out of sample in tests/hi_prediction.rs.
    // Classic RFT's own series gives back the isolated body exactly.
    let rft = p.rft_model().unwrap();
    let iso = heliswim::hydro::body::body_resistance(&p.swimmer.body, p.viscosity).unwrap();
    let r = extract(&series(&rft, &p.actuation, &p.dofs, 32).unwrap(), &iso).unwrap();
    assert!((r.upsilon_t_x - 1.0).abs() < 1e-12 && (r.upsilon_t_lateral - 1.0).abs() < 1e-12);
    assert!((r.upsilon_r_x - 1.0).abs() < 1e-12);
    assert!(r.phase_angle.min(2.0 * PI - r.phase_angle) < 1e-12);
    // Table VI in the channel and in free space, each coefficient converged
    // under one refinement (bar 2 %; measured ≤ 0.73 %).
    let free = report
        .free_space
        .expect("free-space comparison of a channel case");
    for mc in [report.mesh_change.expect("refined"), free.mesh_change] {
        for (key, c) in [
            ("upsilon_t_x", mc.upsilon_t_x),
            ("upsilon_t_lateral", mc.upsilon_t_lateral),
            ("upsilon_r_x", mc.upsilon_r_x),
            ("phase_angle", mc.phase_angle),
        ] {
            assert!(c < 0.02, "{key}: mesh change {c}");
        }
    }
    // CLI keys.
    let out = Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(["hi", "--preset", "base-case", "--quick", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "upsilon_t_x",
        "upsilon_t_lateral",
        "upsilon_r_x",
        "phase_angle",
        "phase_angle_over_pi",
        "fit_residual",
    ] {
        assert!(v[key].is_number(), "missing {key}");
    }
}

#[test]
fn improved_rft_trajectory_is_closer_to_the_boundary_integral_than_classic() {
    let input = app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
    let v = app::compare::compare(
        &input,
        &app::compare::CompareRequest {
            periods: 3,
            plot: None,
        },
        &Silent,
    )
    .unwrap();
    let d = |i: usize| v.runs[i].distance_from_boundary_integral;
    // Measured over 3 periods: classic 0.087 D, improved 0.038 D from the BEM end point.
    assert!(d(1) < 0.6 * d(0), "improved {} vs classic {}", d(1), d(0));
    // The three runs cover the same duration with the same sampling.
    let n = v.runs[0].trajectory.samples.len();
    assert!(v.runs.iter().all(|r| r.trajectory.samples.len() == n));
}

/// `mesh.solver = "auto"` below the fast solve's threshold is the
/// mixed-precision dense solve (single-precision LU, GMRES on the
/// double-precision matrix to a residual of 1e-12): the base case in its
/// channel (2,916 unknowns) against the double-precision LU. Bar 1e-10
/// relative: ≲ κ·1e-12 with κ ≈ 10²–10³ (measured 4e-14 in the period
/// averages through the CLI).
#[test]
fn the_mixed_dense_solve_gives_the_double_precision_resistance() {
    use heliswim::hydro::bem::fast::Solver;
    let mut p = common::preset_problem("base-case");
    assert_eq!(p.mesh.solver, Solver::Auto);
    let mixed = p.bem_model().unwrap();
    assert!(mixed.fast.is_none());
    p.mesh.solver = Solver::Dense;
    let dense = p.bem_model().unwrap();
    let d = (mixed.r0 - dense.r0).norm() / dense.r0.norm();
    eprintln!("mixed vs double-precision LU: {d:.2e}");
    assert!(d < 1e-10, "{d:e}");
}

#[test]
fn resource_plan_counts_the_mesh_exactly_before_meshing() {
    use heliswim::hydro::bem::swimmer::plan;
    for name in [
        "base-case",
        "e-coli-minicell",
        "c-crescentus",
        "robot-tail-2",
        "robot-tail-2 open",
    ] {
        let mut p = common::preset_problem(name.trim_end_matches(" open"));
        if name.ends_with(" open") {
            p.channel.as_mut().unwrap().capped = false;
        }
        for refine in [0.8, 1.0, 1.3] {
            let mesh = MeshOptions { refine, ..p.mesh };
            let planned = plan(&p.swimmer, &mesh, p.channel.as_ref()).unwrap();
            let s = surfaces(&p.swimmer, &mesh, p.channel.as_ref(), 0.0).unwrap();
            let counts = [
                s[0].panels.len(),
                s[1].panels.len(),
                s.get(2).map_or(0, |w| w.panels.len()),
            ];
            assert_eq!(planned.panels, counts, "{name} refine {refine}");
            assert_eq!(planned.unknowns, 3 * counts.iter().sum::<usize>());
            // The solver `mesh.solver = "auto"` picks, as documented: the
            // fast one above 6,000 unknowns for the bacteria in free space
            // (7,263 to 27,117 unknowns here) and for the robot in its sealed
            // tube (a sealed wall does not count), the mixed-precision dense
            // solve for the base case (1,887 to 4,974) and for the robot in
            // its open tube, whose wall holds 37–40 % of the panels (above
            // the 25 % share) although it has 9,369 to 25,245.
            let fast = matches!(name, "e-coli-minicell" | "c-crescentus" | "robot-tail-2");
            assert_eq!(
                planned.solver,
                if fast {
                    "H-matrix + GMRES"
                } else {
                    "mixed-precision dense LU"
                },
                "{name} refine {refine}"
            );
        }
    }
    // Far too fine: refused from the counts, with the estimate, the solver
    // and the limit — for the dense LU and for the fast solve (whose
    // memory grows like N, so it needs a far finer mesh to be refused).
    let p = common::preset_problem("base-case");
    for (refine, solver, name) in [
        (12.0, heliswim::hydro::bem::fast::Solver::Dense, "dense LU"),
        (
            45.0,
            heliswim::hydro::bem::fast::Solver::Auto,
            "H-matrix + GMRES",
        ),
    ] {
        let mesh = MeshOptions {
            refine,
            solver,
            ..p.mesh
        };
        let e = surfaces(&p.swimmer, &mesh, p.channel.as_ref(), 0.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("needs about") && e.contains("above the limit") && e.contains(name),
            "{e}"
        );
    }
}

#[test]
fn swimmer_flow_field_is_rigid_inside_the_body_and_force_free_far_away() {
    use heliswim::hydro::bem::swimmer::flow_field;
    use nalgebra::Vector3;
    let p = common::preset_problem("e-coli-minicell");
    let mesh = MeshOptions {
        refine: 0.75,
        ..p.mesh
    };
    let m = BemModel::new(&p.swimmer, p.viscosity, &mesh, None).unwrap();
    let st = heliswim::swim::solve(
        &m.resistance(&Configuration::at_phase(0.0)).unwrap(),
        &p.actuation,
        &p.dofs,
    )
    .unwrap();
    let l = p.swimmer.body.axial_length();
    let far = 40.0 * (p.swimmer.axial_extent().1 - p.swimmer.axial_extent().0);
    let pts = vec![
        Vector3::zeros(),
        Vector3::new(0.2 * l, 0.1 * l, 0.0),
        Vector3::new(0.0, far, 0.0),
        Vector3::new(0.0, 2.0 * far, 0.0),
    ];
    let u = flow_field(
        &p.swimmer,
        p.viscosity,
        &mesh,
        None,
        0.0,
        (st.velocity, st.angular_velocity),
        (st.velocity, st.tail_angular_velocity),
        &pts,
    )
    .unwrap();
    // Inside the rigid body the single-layer flow is the body's rigid motion
    // U + Ω × x (exact for the continuous problem; the panel discretisation
    // is second order, ~1e-3 at this mesh: bar 1 %).
    for (x, v) in pts.iter().zip(&u).take(2) {
        let rigid = st.velocity + st.angular_velocity.cross(x);
        let err = (v - rigid).norm() / st.velocity.norm();
        assert!(err < 0.01, "at {x:?}: {v:?} vs rigid {rigid:?} ({err:.2e})");
    }
    // Force-free swimming: no Stokeslet far away, the flow decays like a
    // force dipole (1/r², ratio 1/4 per doubling; a net force would give 1/2).
    let ratio = u[3].norm() / u[2].norm();
    assert!(ratio < 0.3, "decay ratio {ratio}");
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): channel time stepping, ~35 s"]
fn time_stepping_stops_at_the_channel_end_and_keeps_what_it_computed() {
    use heliswim::geometry::mesh::body_surface;
    // The base case swims body-first (−x) at about 0.034 D per period; put
    // the channel's −x end 0.005 D ahead of the body's front panels (the
    // run stops when a panel's ball leaves the channel).
    let mut config = heliswim::config::presets::get("base-case").unwrap().config;
    let p = Problem::from_config(&config, None).unwrap();
    let ch = p.channel.unwrap();
    let hb = p.mesh.body_spacing * p.swimmer.body.equatorial_diameter() / p.mesh.refine;
    let lo = body_surface(&p.swimmer.body, hb)
        .iter()
        .map(|q| q.point.x - q.size)
        .fold(f64::INFINITY, f64::min);
    let a = lo - 0.005;
    config.channel.as_mut().unwrap().center = Some(a + 0.5 * ch.length);
    let input = app::load(
        &Source::Config(Box::new(config), "test".into()),
        &Overrides::default(),
    )
    .unwrap();
    let out = std::env::temp_dir().join(format!("heliswim-stop-{}.csv", std::process::id()));
    let req = app::bem::BemRequest {
        periods: 1,
        out: Some(out.clone()),
        ..Default::default()
    };
    let r = app::bem::bem_time_stepping(&input, &req, &Silent).unwrap();
    let why = r.stopped.clone().expect("the run stops at the end");
    assert!(why.contains("−x end"), "{why}");
    // What was computed is kept: a few samples, moving toward −x, in the CSV too.
    let n = r.trajectory.samples.len();
    assert!((2..17).contains(&n), "{n} samples");
    assert!(r.final_position[0] < 0.0);
    let rows = std::fs::read_to_string(&out).unwrap().lines().count();
    assert_eq!(rows, n + 1);
}
