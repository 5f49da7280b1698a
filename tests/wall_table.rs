//! The wall table model: nodes reproduced, frames, held-out points within
//! the estimate, the file, fingerprint refusal, leaving the range, shards
//! merged byte-identically, resuming.
//!
//! A coarse swimmer (the `base-case-near-wall` preset at mesh 0.75
//! panels) and a small grid (7 heights × 5 pitches × 6 rolls) keep the
//! builds to a few seconds; the physics of the default table is checked
//! against direct time stepping by `heliswim wall-table validate` (README).

use heliswim::analysis::wall_table::{TableSettings, plan};
use heliswim::app::wall_table::{BuildRequest, build, merge, read};
use heliswim::app::{Loaded, Overrides, Silent, Source, load};
use heliswim::hydro::bem::stepping::Stepper;
use heliswim::hydro::wall_table::{WallPose, node_configuration};
use heliswim::hydro::{Configuration, Hydrodynamics};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("heliswim-wall-table-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn coarse() -> Loaded {
    let mut l = load(
        &Source::Preset("base-case-near-wall".into()),
        &Overrides::default(),
    )
    .unwrap();
    let mut m = l.config.mesh.clone().unwrap_or_default();
    m.refine = 0.75;
    l.config.mesh = Some(m);
    l
}

fn settings() -> TableSettings {
    TableSettings {
        heights: 7,
        top: Some(2.5),
        pitches: 5,
        pitch_max: 0.12,
        rolls: 6,
        held_out: 6,
        ..TableSettings::default()
    }
}

fn built(d: &std::path::Path) -> (Loaded, PathBuf) {
    let l = coarse();
    let out = d.join("t.npz");
    build(
        &l,
        &BuildRequest {
            settings: settings(),
            out: out.clone(),
            shard: None,
            dry_run: false,
        },
        &Silent,
    )
    .unwrap();
    (l, out)
}

fn rel(a: &nalgebra::SMatrix<f64, 12, 12>, b: &nalgebra::SMatrix<f64, 12, 12>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn nodes_are_reproduced_and_the_frames_agree_with_direct_solves() {
    let d = dir("nodes");
    let (l, out) = built(&d);
    let (t, held) = read(&out).unwrap();
    // The file: axes and metadata survive, NaN exactly where inadmissible.
    assert_eq!(t.grid.heights.len(), 7);
    assert_eq!(held.len(), 6);
    let g = t.grid.clone();
    for i in 0..g.heights.len() {
        for j in 0..g.pitches.len() {
            for k in 0..g.rolls {
                let node = t.node(i, j, k);
                assert_eq!(node[(0, 0)].is_nan(), !t.is_admissible(i, j));
                if !t.is_admissible(i, j) {
                    continue;
                }
                if let Ok(r) = t.interpolate(g.heights[i], g.pitches[j], g.roll(k)) {
                    // Hermite weights at a node are (1, 0, …) and the
                    // trigonometric interpolant is exact at its nodes: equal to
                    // rounding (the node's coordinate passes through ln/exp).
                    assert!(rel(&r, &node) < 1e-12, "node {i} {j} {k}: {:e}", rel(&r, &node));
                }
            }
        }
    }
    // The model at a configuration turned about the wall normal, shifted
    // along the wall, its body rolled by β and its tail at ψ with β + ψ a
    // tabulated roll, against the boundary-integral solve at that
    // configuration itself.
    let p = heliswim::app::problem(&l.config).unwrap();
    let mut c = l.config.clone();
    c.model.kind = heliswim::config::ModelKind::WallTable;
    c.model.table = Some(out.display().to_string());
    let pt = heliswim::app::problem(&c).unwrap();
    let model = pt.wall_table_model().unwrap();
    let wall = p.wall.clone().unwrap();
    let st = Stepper::with(&p.swimmer, p.viscosity, &p.mesh, None, Some(&wall)).unwrap();
    let (i, j, k) = (3, 3, 5);
    let (h, theta, chi) = (g.heights[i], g.pitches[j], g.roll(k));
    for (yaw, beta) in [(0.7, 0.0), (-2.1, 0.9)] {
        let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), beta);
        let cfg = Configuration {
            tail_phase: chi - beta,
            position: Vector3::new(0.31, -0.57, h - wall.distance),
            orientation: q,
        };
        let pose = WallPose::of(&cfg, &model.wall);
        assert!((pose.height - h).abs() < 1e-12 && (pose.pitch - theta).abs() < 1e-12);
        assert!((pose.body_roll - beta).abs() < 1e-12, "{} vs {beta}", pose.body_roll);
        let direct = st.resistance(&cfg).unwrap().0;
        let table = model.resistance(&cfg).unwrap().0;
        // Turning about the normal and shifting along the wall move the
        // mesh rigidly with Blake's kernel invariant: equal to rounding
        // (measured 1e-13; bar 1e-9). Rolling the body turns its mesh about
        // its own axis: the sphere's panels are not symmetric under every
        // turn, so the two differ by the discretisation (measured 9.2e-5 at
        // this coarse mesh; bar 1e-3). A wrong frame would be O(1) off.
        let tol = if beta == 0.0 { 1e-9 } else { 1e-3 };
        assert!(rel(&table, &direct) < tol, "yaw {yaw} β {beta}: {:e}", rel(&table, &direct));
    }
    let _ = node_configuration(h, theta, chi, wall.distance);
    std::fs::remove_dir_all(&d).ok();
}
