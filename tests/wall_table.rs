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
    let mut m = l.config.mesh.unwrap_or_default();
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

/// The table every test reads, built once per test binary.
fn shared() -> &'static (Loaded, PathBuf) {
    static T: std::sync::OnceLock<(Loaded, PathBuf)> = std::sync::OnceLock::new();
    T.get_or_init(|| built(&dir("shared")))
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
    let (l, out) = shared();
    let (t, held) = read(out).unwrap();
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
                    assert!(
                        rel(&r, &node) < 1e-12,
                        "node {i} {j} {k}: {:e}",
                        rel(&r, &node)
                    );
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
    let wall = p.wall.unwrap();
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
        assert!(
            (pose.body_roll - beta).abs() < 1e-12,
            "{} vs {beta}",
            pose.body_roll
        );
        let direct = st.resistance(&cfg).unwrap().0;
        let table = model.resistance(&cfg).unwrap().0;
        // Turning about the normal and shifting along the wall move the
        // mesh rigidly with Blake's kernel invariant: equal to rounding
        // (measured 1e-13; bar 1e-9). Rolling the body turns its mesh about
        // its own axis: the sphere's panels are not symmetric under every
        // turn, so the two differ by the discretisation (measured 9.2e-5 at
        // this coarse mesh; bar 1e-3). A wrong frame would be O(1) off.
        let tol = if beta == 0.0 { 1e-9 } else { 1e-3 };
        assert!(
            rel(&table, &direct) < tol,
            "yaw {yaw} β {beta}: {:e}",
            rel(&table, &direct)
        );
    }
}

/// The coarse table's config with thermal noise: kT 1e-3 (μ D³ f), D_r ~
/// 1e-3 rad² per turn.
fn noisy_input() -> Loaded {
    let (l, out) = shared();
    let mut cfg = table_config(l, out);
    cfg.thermal = Some(heliswim::config::ThermalConfig {
        kt: Some(1e-3),
        ..Default::default()
    });
    Loaded {
        config: cfg,
        ..l.clone()
    }
}

fn table_config(l: &Loaded, out: &std::path::Path) -> heliswim::config::Config {
    let mut c = l.config.clone();
    c.model.kind = heliswim::config::ModelKind::WallTable;
    c.model.table = Some(out.display().to_string());
    c
}

#[test]
fn fresh_points_are_within_the_estimate() {
    // The estimate is the largest relative error of the force-free U and Ω
    // over the build's 6 held-out points; 12 fresh points (another seed)
    // solved directly must stay within 3× it (a max over 6 samples of a
    // smooth error field is a reliable bound to that factor; an estimate
    // that sampled the wrong places would be off by orders of magnitude).
    let (l, out) = shared();
    let (t, _) = read(out).unwrap();
    let est = &t.metadata["error_estimate"];
    let (eu, ew) = (
        est["velocity"].as_f64().unwrap(),
        est["angular_velocity"].as_f64().unwrap(),
    );
    assert!(eu > 0.0 && eu < 0.05 && ew > 0.0, "{est}");
    let p = heliswim::app::problem(&l.config).unwrap();
    let s = TableSettings {
        seed: 7,
        held_out: 12,
        ..settings()
    };
    let pl = plan(&l.config, &p, &s).unwrap();
    let st = Stepper::with(
        &p.swimmer,
        p.viscosity,
        &p.mesh,
        None,
        Some(&heliswim::hydro::bem::swimmer::WallSpec {
            normal: [0.0, 0.0, 1.0],
            distance: pl.distance,
        }),
    )
    .unwrap();
    let mut worst = [0.0f64; 2];
    for task in &pl.tasks[pl.node_tasks..] {
        let exact = st
            .resistance(&node_configuration(
                task.height,
                task.pitch,
                task.roll,
                pl.distance,
            ))
            .unwrap()
            .0;
        let approx = t.interpolate(task.height, task.pitch, task.roll).unwrap() * p.viscosity;
        let e = heliswim::analysis::wall_table::velocity_errors(&p, &exact, &approx).unwrap();
        worst = [worst[0].max(e[0]), worst[1].max(e[1])];
    }
    assert!(
        worst[0] <= 3.0 * eu && worst[1] <= 3.0 * ew,
        "{worst:?} vs {eu:e}, {ew:e}"
    );
}

#[test]
fn a_table_of_another_swimmer_is_refused_by_name() {
    let (l, out) = shared();
    let mut c = table_config(l, out);
    c.tail_mut().unwrap().amplitude = 0.11;
    let e = heliswim::app::problem(&c).unwrap_err().to_string();
    assert!(
        e.contains("model.table") && e.contains("tail.amplitude"),
        "{e}"
    );
    let mut c = table_config(l, out);
    c.mesh.as_mut().unwrap().refine = 1.0;
    let e = heliswim::app::problem(&c).unwrap_err().to_string();
    assert!(e.contains("mesh.refine"), "{e}");
    // Not a table at all; a config without [wall].
    let bad = dir("bad").join("x.npz");
    std::fs::write(&bad, b"not a zip").unwrap();
    let e = heliswim::app::problem(&table_config(l, &bad))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("model.table") && e.contains("not an .npz"),
        "{e}"
    );
    let mut c = table_config(l, out);
    c.wall = None;
    let e = heliswim::app::problem(&c).unwrap_err().to_string();
    assert!(e.contains("`wall`"), "{e}");
}

#[test]
fn leaving_the_table_stops_the_trajectory_with_its_samples() {
    // The base case drifts toward the wall (README: −4.8e-3 D f); started
    // just above the table's lowest admissible heights it reaches them
    // and the run stops there with a message, keeping what it computed.
    let (l, out) = shared();
    let mut c = table_config(l, out);
    let (t, _) = read(out).unwrap();
    c.wall.as_mut().unwrap().distance = t.grid.heights[2];
    let input = Loaded {
        config: c,
        ..l.clone()
    };
    let req = heliswim::app::rft::TrajectoryRequest {
        periods: 40,
        samples_per_period: 8,
        rtol: 1e-7,
        atol: 1e-10,
        ..Default::default()
    };
    let r = heliswim::app::rft::trajectory(&input, &req, &Silent).unwrap();
    let stop = r
        .stopped
        .expect("the swimmer reaches the table's lowest heights");
    assert!(
        stop.contains("closer to the wall than the table resolves"),
        "{stop}"
    );
    assert!(r.samples > 8, "{}", r.samples);
    let w = r.wall.expect("wall block");
    assert!(
        w.distance_min < t.grid.heights[2] && w.drift_velocity < 0.0,
        "{w:?}"
    );
}

/// The smallest grid the builder takes (5 heights, 5 pitches, 3 rolls):
/// what shards, merges and resumes do to the bytes
/// does not depend on the grid's size, and this test builds it three times.
fn small_settings() -> TableSettings {
    TableSettings {
        heights: 5,
        pitches: 5,
        rolls: 3,
        held_out: 2,
        ..settings()
    }
}

#[test]
fn shards_merge_byte_identically_and_a_missing_part_is_named() {
    let l = &coarse();
    let d = dir("shards");
    let out = d.join("one.npz");
    build(
        l,
        &BuildRequest {
            settings: small_settings(),
            out: out.clone(),
            shard: None,
            dry_run: false,
        },
        &Silent,
    )
    .unwrap();
    let one = std::fs::read(&out).unwrap();
    let parts: Vec<PathBuf> = (0..2).map(|k| d.join(format!("part-{k}.json"))).collect();
    for (k, part) in parts.iter().enumerate() {
        build(
            l,
            &BuildRequest {
                settings: small_settings(),
                out: part.clone(),
                shard: Some(heliswim::analysis::sweep::Shard::new(k, 2).unwrap()),
                dry_run: false,
            },
            &Silent,
        )
        .unwrap();
    }
    let merged = d.join("merged.npz");
    merge(&parts, &merged, &Silent).unwrap();
    assert!(
        std::fs::read(&merged).unwrap() == one,
        "merged bytes differ"
    );
    let e = merge(&parts[..1], &merged, &Silent)
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing parts: shard 1/2"), "{e}");
    let e = merge(&[parts[0].clone(), parts[0].clone()], &merged, &Silent)
        .unwrap_err()
        .to_string();
    assert!(e.contains("given twice"), "{e}");
    // Resuming: the journal of a killed build holds shard 0's solves; the
    // restarted build solves only the rest and writes the same bytes.
    let again = d.join("again.npz");
    let journal = d.join("again.npz.journal");
    let p = heliswim::app::problem(&l.config).unwrap();
    let pl = plan(&l.config, &p, &small_settings()).unwrap();
    heliswim::analysis::wall_table::run(
        &p,
        &pl,
        Some(&journal),
        Some(heliswim::analysis::sweep::Shard::new(0, 2).unwrap()),
        &|| Ok(()),
    )
    .unwrap();
    let r = build(
        l,
        &BuildRequest {
            settings: small_settings(),
            out: again.clone(),
            shard: None,
            dry_run: false,
        },
        &Silent,
    )
    .unwrap();
    assert_eq!(r.solved_now, pl.tasks.len() - pl.tasks.len().div_ceil(2));
    assert!(
        std::fs::read(&again).unwrap() == one,
        "resumed bytes differ"
    );
    assert!(!journal.exists());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_orbit_search_follows_the_drift_to_the_wall() {
    // The coarse base case sinks toward the wall (drift < 0 in every
    // comparison with direct stepping): the long run ends at the table's
    // closest served height, the section heights falling once per tail turn.
    let (l, out) = shared();
    let req = heliswim::app::wall_orbit::OrbitRequest {
        table: Some(out.clone()),
        max_periods: 400,
        ..Default::default()
    };
    let r = heliswim::app::wall_orbit::wall_orbit(l, &req, &Silent).unwrap();
    assert_eq!(
        r.fate,
        heliswim::analysis::wall_orbit::Fate::ReachesWall,
        "{:?}",
        r.stopped
    );
    let h = &r.section_height;
    assert!(h.len() > 10 && h.windows(2).all(|w| w[1] < w[0]), "{h:?}");
    // One section point per tail turn: the returns take about one period
    // of the tail's spin in the lab (1/f = 1 here, the body counter-rotating
    // slowly), within 10 %.
    let dt: Vec<f64> = r.section_time.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(dt.iter().all(|d| (d - 1.0).abs() < 0.1), "{dt:?}");
    assert!(r.stopped.unwrap().contains("closer to the wall"));
    // A config without a table is refused, naming the flag.
    let e = heliswim::app::wall_orbit::wall_orbit(
        l,
        &heliswim::app::wall_orbit::OrbitRequest::default(),
        &Silent,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("--table"), "{e}");
}

#[test]
fn a_one_period_run_near_the_wall_is_plotted_not_lost() {
    // Issue #48, item 3: a one-period run's wall plot ("need at least two
    // points") threw the finished run away; now the heading panel draws
    // the period's turning as a step and the run returns with its plot.
    let (l, out) = shared();
    let input = Loaded {
        config: table_config(l, out),
        ..l.clone()
    };
    let plot = dir("one-period").join("wall.svg");
    let req = heliswim::app::rft::TrajectoryRequest {
        periods: 1,
        plot: Some(plot.clone()),
        ..Default::default()
    };
    let r = heliswim::app::rft::trajectory(&input, &req, &Silent).unwrap();
    assert_eq!(r.written[1].as_ref(), Some(&plot));
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("<svg") && svg.len() > 1000);
}

#[test]
fn the_simulator_steps_the_wall_table_model_as_the_trajectory() {
    // Steps of one sample interval under the config's command against
    // `heliswim trajectory` with the table (both at rtol 1e-9): within the
    // issue's 1e-6 (body lengths, radians; measured 1.1e-15, the same
    // solves in the same steps); then, started just above the
    // lowest served heights, the episode ends with the table's reason and
    // the next step is refused until a reset.
    use heliswim::control::{Command, Options};
    let (l, out) = shared();
    let input = Loaded {
        config: table_config(l, out),
        ..l.clone()
    };
    let req = heliswim::app::rft::TrajectoryRequest {
        periods: 2,
        samples_per_period: 16,
        ..Default::default()
    };
    let r = heliswim::app::rft::trajectory(&input, &req, &Silent).unwrap();
    let s = &r.trajectory.samples;
    let dt = s[1].time - s[0].time;
    let mut sim =
        heliswim::app::control::simulator(&input, None, Options::default(), None).unwrap();
    let mut worst: f64 = 0.0;
    for want in &s[1..] {
        assert!(sim.step(dt, &Command::default()).unwrap().is_none());
        let st = sim.state();
        worst = worst
            .max((st.position - want.position).norm())
            .max(st.orientation.angle_to(&want.orientation));
    }
    assert!(worst < 1e-6, "{worst:e}");

    let (t, _) = read(out).unwrap();
    let mut low = input.clone();
    low.config.wall.as_mut().unwrap().distance = t.grid.heights[2];
    let mut sim =
        heliswim::app::control::simulator(&low, Some("wall-table"), Options::default(), None)
            .unwrap();
    let mut reason = None;
    for _ in 0..400 {
        if let Some(m) = sim.step(0.125, &Command::default()).unwrap() {
            reason = Some(m);
            break;
        }
    }
    let reason = reason.expect("the swimmer reaches the table's lowest heights");
    assert!(
        reason.contains("closer to the wall than the table resolves"),
        "{reason}"
    );
    assert!(sim.state().time > 0.125, "it swam before it stopped");
    let again = sim
        .step(0.125, &Command::default())
        .unwrap_err()
        .to_string();
    assert!(again.contains("call reset"), "{again}");
    sim.reset(&heliswim::control::Start::default(), None)
        .unwrap();
    assert!(sim.step(0.125, &Command::default()).unwrap().is_none());
}

#[test]
fn the_near_wall_drift_of_the_swimmer_is_the_divergence_of_its_mobility() {
    // The swimmer's table (pitch-, roll- and height-dependent in every
    // entry): the drift from the interpolant's derivatives against central
    // differences of the lab mobility along the six coordinates (steps
    // 1e-5 of the body length and 1e-5 rad: truncation ~1e-10 on a smooth
    // piece, round-off ~1e-11 of |∇·M|), at heights across the table and
    // pitches and rolls between nodes; the bar 1e-3 relative.
    use heliswim::hydro::wall_table::Cell;
    use heliswim::kinematics::brownian_wall::{Floor, Motion, WallBrownian};
    let (l, out) = shared();
    let p = heliswim::app::problem(&table_config(l, out)).unwrap();
    let model = p.wall_table_model().unwrap();
    let wb = WallBrownian {
        table: model.table.clone(),
        wall: model.wall,
        mu: model.mu,
        motion: Motion::Swimmer(p.actuation),
        dofs: heliswim::swim::DofMask::ALL,
        loads: p.loads.clone(),
        floor: Floor::Stop,
    };
    let length = p.swimmer.body.axial_length();
    let d = wb.wall.height(&Vector3::zeros());
    let mut worst = 0.0f64;
    for (h, pitch, roll, phase) in [
        (1.05, 0.03, 0.4, 0.0),
        (1.4, -0.07, 2.0, 1.0),
        (2.2, 0.05, -1.0, 4.0),
    ] {
        let c = Configuration {
            tail_phase: phase,
            position: Vector3::new(0.1, 0.2, h - d),
            orientation: UnitQuaternion::from_euler_angles(roll, pitch, 0.3),
        };
        let ev = wb.evaluate(&mut Cell::default(), 0.0, &c).unwrap();
        let fd = wb.divergence_by_differences(&c, length, 1e-5).unwrap();
        let rel = (ev.divergence - fd).norm() / fd.norm();
        worst = worst.max(rel);
        assert!(rel < 1e-3, "h = {h}: {rel:e}\n{}\n{}", ev.divergence, fd);
    }
    eprintln!("swimmer drift against differences: worst relative {worst:.2e}");
}

#[test]
fn brownian_near_the_wall_runs_through_the_table_and_refuses_what_it_cannot_do() {
    // `heliswim brownian --model wall-table` on the coarse table: every
    // walker's fate is accounted for, the samples are finite until a walker
    // stops and NaN after, the run is reproducible by seed; the inputs the
    // near-wall path cannot use are refused by name.
    use heliswim::app::brownian::{BrownianPart, BrownianRequest, brownian};
    use heliswim::kinematics::brownian_wall::Fate;
    let input = noisy_input();
    let req = BrownianRequest {
        model: "wall-table".into(),
        trajectories: 24,
        duration: Some(40.0),
        samples: 40,
        ..BrownianRequest::default()
    };
    let r = brownian(&input, &req, &Silent).unwrap();
    let w = r.near_wall.as_ref().unwrap();
    assert_eq!(
        w.running + w.escaped + w.reached_wall + w.pitch_range,
        24,
        "{w:?}"
    );
    let n_t = r.ensemble.time.len();
    for (i, f) in w.fates.iter().enumerate() {
        let z = |k: usize| r.ensemble.position[(i * n_t + k) * 3 + 2];
        let last = (w.end_times[i] / (40.0 / 40.0)).floor() as usize;
        assert!(z(last.min(n_t - 1)).is_finite());
        if *f != Fate::Running {
            assert!(z(n_t - 1).is_nan());
        }
    }
    let again = brownian(&input, &req, &Silent).unwrap();
    assert_eq!(again.ensemble.position.len(), r.ensemble.position.len());
    assert!(
        again
            .ensemble
            .position
            .iter()
            .zip(&r.ensemble.position)
            .all(|(a, b)| a == b || (a.is_nan() && b.is_nan()))
    );
    assert!(r.human().contains("near the wall"));
    let bad = |req: BrownianRequest, field: &str| {
        let e = brownian(&input, &req, &Silent).unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    };
    bad(
        BrownianRequest {
            model: "rft".into(),
            ..req.clone()
        },
        "model",
    );
    bad(
        BrownianRequest {
            part: BrownianPart::Body,
            ..req.clone()
        },
        "part",
    );
    bad(
        BrownianRequest {
            plot: Some("x.txt".into()),
            ..req.clone()
        },
        "--plot",
    );
    // The radii the figure draws are those the statistics count: sorted,
    // as many as the turning walkers of the whole ensemble.
    assert!(w.radii.windows(2).all(|r| r[0] <= r[1]), "{:?}", w.radii);
    let turning = w.radius_convergence.last().map_or(0, |row| row.turning);
    assert_eq!(w.radii.len(), turning);
    // The near-wall figure: height and pitch histograms, the radii.
    let svg = dir("near-wall-brownian").join("near.svg");
    let plotted = brownian(
        &input,
        &BrownianRequest {
            plot: Some(svg.clone()),
            ..req.clone()
        },
        &Silent,
    )
    .unwrap();
    assert_eq!(plotted.written[1].as_deref(), Some(svg.as_path()));
    let text = std::fs::read_to_string(&svg).unwrap();
    for label in ["height of the body centre", "pitch", "escaped"] {
        assert!(text.contains(label), "{label} missing from the figure");
    }
    assert!(text.contains("circle radii") || text.contains("no circle radii"));
}

#[test]
fn the_simulators_noise_next_to_the_wall_is_the_brownian_commands() {
    // `control::Simulator` with the wall table and [thermal]: a noisy step
    // is the near-wall `brownian` command's step (`WallBrownian::step`:
    // the table's mobility, noise and drift kT ∇·M) on the same random
    // stream (swimmer i ↔ walker i of the seed), so the simulators'
    // positions are the ensemble's to rounding (they renormalise their
    // quaternions at other times; measured 6.6e-17 of the body length:
    // bound 1e-9, far above rounding and far below the noise's spread,
    // asserted too).
    use heliswim::app::brownian::{BrownianRequest, brownian};
    use heliswim::control::{Command, Options};
    let input = noisy_input();
    let req = BrownianRequest {
        model: "wall-table".into(),
        trajectories: 4,
        duration: Some(6.0),
        samples: 12,
        seed: Some(5),
        ..BrownianRequest::default()
    };
    let r = brownian(&input, &req, &Silent).unwrap();
    let e = &r.ensemble;
    let w = r.near_wall.as_ref().unwrap();
    assert!(w.running == 4, "every walker stays in the table: {w:?}");
    let interval = e.time[1] - e.time[0];
    let o = Options {
        noise_substep: Some(r.dt),
        ..Options::default()
    };
    let mut sims =
        heliswim::app::control::simulators(&input, Some("wall-table"), o, 4, Some(5)).unwrap();
    let length = input.config.body.length.unwrap_or(1.0);
    let (mut worst, mut spread): (f64, f64) = (0.0, 0.0);
    for k in 1..e.time.len() {
        let ended = sims.step(interval, &[Command::default()]).unwrap();
        assert!(ended.iter().all(Option::is_none), "{ended:?}");
        for (i, st) in sims.states().enumerate() {
            let at = (i * e.time.len() + k) * 3;
            let want = Vector3::new(e.position[at], e.position[at + 1], e.position[at + 2]);
            worst = worst.max((st.position - want).norm() / length);
            spread = spread.max(want.y.abs() / length);
        }
    }
    eprintln!("simulator against the walk: {worst:.1e} of the length (spread {spread:.1e})");
    assert!(worst < 1e-9, "{worst:e}");
    assert!(spread > 1e-3, "the noise moved them sideways: {spread:e}");
    // Another seed, another walk.
    let mut other =
        heliswim::app::control::simulators(&input, Some("wall-table"), o, 4, Some(6)).unwrap();
    other.step(interval, &[Command::default()]).unwrap();
    let first = other.states().next().unwrap().position;
    let at = 3;
    let same = Vector3::new(e.position[at], e.position[at + 1], e.position[at + 2]);
    assert!((first - same).norm() > 1e-6 * length);
}

/// A magnetically turned helix (rigid: no motor; a magnet in the rotating
/// field, heavier than the fluid) gets a wall table: the loads do not enter
/// the table (they enter the force balance where it is used), and the
/// held-out error is its mobility's (`mobility_errors`: the motion under
/// any load, relative to the size of its block). The table model steps it
/// under the config's field for 50 time units (five field turns):
/// - at 40 D above the wall (the grid reaches 50 D; the wall's effect
///   there is ~1e-3) it goes where the free-space boundary integral takes
///   it, within twice the table's error estimate (measured 1.1 % of the
///   distance covered, estimate 1.5 %: this grid has three rolls);
/// - at 3 D it sinks more slowly than in free space (measured 0.79 of the
///   free-space fall; the bar is one less twice the estimate): the wall
///   hinders motion toward it (for a sphere, Brenner 1961).
///
/// Mesh 0.75, the smallest grid the builder takes: 62 solves, ~10 s.
#[test]
fn a_magnetic_helix_has_a_wall_table_and_swims_by_it() {
    use heliswim::config::{ModelKind, WallSpec};
    use heliswim::control::{Command, Options};
    let mut l = load(
        &Source::Preset("magnetic-helix".into()),
        &Overrides::default(),
    )
    .unwrap();
    let mut m = l.config.mesh.unwrap_or_default();
    m.refine = 0.75;
    l.config.mesh = Some(m);
    let at = |h: Option<f64>| {
        let mut c = l.clone();
        c.config.wall = h.map(|distance| WallSpec {
            normal: [0.0, 0.0, 1.0],
            distance,
        });
        c
    };
    let out = dir("magnetic").join("m.npz");
    let settings = TableSettings {
        heights: 5,
        pitches: 5,
        pitch_max: 0.2,
        rolls: 3,
        held_out: 2,
        ..TableSettings::default()
    };
    let req = BuildRequest {
        settings,
        out: out.clone(),
        shard: None,
        dry_run: false,
    };
    let r = build(&at(Some(40.0)), &req, &Silent).unwrap();
    // The loads are stated as not used by the build, not ignored silently.
    assert_eq!(r.unused.len(), 3, "{:?}", r.unused);
    assert!(
        r.human()
            .contains("not used by this build: [magnet], [field], [gravity]")
    );
    let e = r.error_estimate.unwrap();
    let err = e["velocity"]
        .as_f64()
        .unwrap()
        .max(e["angular_velocity"].as_f64().unwrap());
    assert!(err > 0.0 && err < 0.05, "{e}");
    let end = |c: &Loaded, model: &str| {
        let mut s =
            heliswim::app::control::simulator(c, Some(model), Options::default(), None).unwrap();
        for _ in 0..5 {
            assert!(s.step(10.0, &Command::default()).unwrap().is_none());
        }
        s.state().position
    };
    let table = |h: f64| {
        let mut c = at(Some(h));
        c.config.model.kind = ModelKind::WallTable;
        c.config.model.table = Some(out.to_string_lossy().into_owned());
        end(&c, "wall-table")
    };
    let free = end(&at(None), "bem");
    let top = table(40.0);
    let d = (top - free).norm() / free.norm();
    eprintln!("40 D up: {top:?} against free space {free:?} ({d:.2e}; estimate {err:.2e})");
    assert!(d < 2.0 * err, "{d} vs {err}");
    let low = table(3.0);
    eprintln!(
        "3 D up: fell {:.4} against {:.4} in free space",
        low.z, free.z
    );
    assert!(low.z < 0.0 && low.z.abs() < (1.0 - 2.0 * err) * free.z.abs());
}
