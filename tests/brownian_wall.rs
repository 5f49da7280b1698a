//! Brownian dynamics next to a wall: the drift `kT ∇·M` from the table's
//! derivatives against central differences of the mobility, the
//! Gibbs–Boltzmann height law of a heavy sphere (and its failure without
//! the drift), and free-space diffusion far from the wall.
//!
//! The sphere's table is built from the exact sphere–wall series
//! (`hydro::wall_table::sphere`), in units `μ = a = kT = 1`.

use heliswim::config::ActuationFrame;
use heliswim::external::{ExternalLoads, Gravity, PartMass};
use heliswim::hydro::Configuration;
use heliswim::hydro::bem::PlaneWall;
use heliswim::hydro::bem::swimmer::rotate12;
use heliswim::hydro::wall_table::sphere::exact_sphere_table;
use heliswim::hydro::wall_table::{Cell, WallTable};
use heliswim::hydro::wall_table::{resistance_on_swimmer_motions, spin_basis};
use heliswim::hydro::{GrandResistance, Hydrodynamics, Matrix12, rot_x};
use heliswim::kinematics::brownian_wall::{
    Fate, Floor, Motion, WallBrownian, WallEnsembleOptions, run,
};
use heliswim::swim::{Actuation, DofMask, Loads, MotorLaw, SwimState, solve_loaded};
use nalgebra::{UnitQuaternion, Vector3, Vector6};
use std::sync::Arc;

fn wall() -> PlaneWall {
    PlaneWall::new(Vector3::zeros(), Vector3::z())
}

fn sphere(table: WallTable, dofs: DofMask, weight: f64) -> WallBrownian {
    let loads = ExternalLoads {
        gravity: (weight > 0.0).then(|| Gravity {
            acceleration: Vector3::new(0.0, 0.0, -weight),
            body: PartMass {
                mass: 1.0,
                displaced: 0.0,
                centroid: Vector3::zeros(),
                centre_of_mass: Vector3::zeros(),
            },
            tail: None,
        }),
        ..ExternalLoads::default()
    };
    WallBrownian {
        table: Arc::new(table),
        wall: wall(),
        mu: 1.0,
        motion: Motion::Rigid,
        dofs,
        loads,
        floor: Floor::Reflect,
    }
}

fn at(h: f64, pitch: f64, roll: f64) -> Configuration {
    Configuration {
        tail_phase: 0.0,
        position: Vector3::new(0.3, -0.2, h),
        orientation: UnitQuaternion::from_euler_angles(roll, pitch, 0.4),
    }
}

#[test]
fn the_drift_is_the_divergence_of_the_mobility() {
    // The exact sphere table over ±1.2 rad of pitch: its wall-frame entries
    // depend on the pitch and the lab mobility on the height, so all six
    // columns of ∇·M are exercised (the rotations through the frame's
    // turn). Central differences of M with steps 1e-5 (truncation ~1e-10
    // of the C¹ interpolant's smooth pieces, ~1e-5 where a step straddles
    // a node; round-off ~1e-16/1e-5): 1e-3 relative to |∇·M| is the
    // issue's bar, met with two orders to spare here.
    let table = exact_sphere_table(1.0, 0.02, 30.0, 24, 1.2, 9).unwrap();
    let m = sphere(table, DofMask::ALL, 0.0);
    let mut worst = 0.0f64;
    for (h, pitch, roll) in [
        (1.05, 0.1, 0.2),
        (1.3, -0.7, 1.0),
        (2.0, 0.4, -2.0),
        (4.0, 0.9, 0.5),
    ] {
        let c = at(h, pitch, roll);
        let ev = m.evaluate(&mut Cell::default(), 0.0, &c).unwrap();
        let fd = m.divergence_by_differences(&c, 1.0, 1e-5).unwrap();
        let rel = (ev.divergence - fd).norm() / fd.norm();
        worst = worst.max(rel);
        assert!(rel < 1e-3, "h = {h}: {rel:e}\n{}\n{}", ev.divergence, fd);
        // The sphere's drift points away from the wall (M⊥ grows with h).
        assert!(ev.divergence[2] > 0.0);
    }
    eprintln!("sphere drift against differences: worst relative {worst:.2e}");
}

/// Mean gap and KS distance of `gaps` against `p(g) ∝ exp(−(g − g0)/ℓ)`.
fn gb_statistics(gaps: &mut [f64], g0: f64, ell: f64) -> (f64, f64) {
    gaps.sort_by(|a, b| a.total_cmp(b));
    let n = gaps.len() as f64;
    let mean = gaps.iter().sum::<f64>() / n;
    let mut ks = 0.0f64;
    for (i, g) in gaps.iter().enumerate() {
        let f = 1.0 - (-(g - g0) / ell).exp();
        ks = ks
            .max((f - i as f64 / n).abs())
            .max((f - (i + 1) as f64 / n).abs());
    }
    (mean, ks)
}

/// Gaps of `walkers` heavy spheres sampled every 1.5 time units after a
/// burn-in of 60 (~3 autocorrelation times), and the standard error of their mean (from the walkers' own
/// means: the walkers are independent, their samples are not).
fn heavy_sphere_gaps(drift: bool, walkers: usize, samples: usize) -> (Vec<f64>, f64) {
    let (g0, ell) = (0.01, 0.5);
    let table = exact_sphere_table(1.0, g0, 12.0, 40, 0.2, 5).unwrap();
    // ℓ_g = kT/(Δm g) with kT = 1: a weight of 1/ℓ.
    let m = sphere(
        table,
        DofMask([true, true, true, false, false, false]),
        1.0 / ell,
    );
    let dt = 0.05;
    let per = 30;
    let o = WallEnsembleOptions {
        trajectories: walkers,
        samples,
        steps_per_sample: per,
        dt,
        kt: 1.0,
        seed: 11,
        tumble_rate: 0.0,
        drift,
        start: at(1.0 + ell, 0.0, 0.0),
    };
    let e = run(&m, &o, &|| true).unwrap();
    assert!(e.fates.iter().all(|f| *f == Fate::Running));
    let n_t = o.samples + 1;
    let (mut gaps, mut means) = (Vec::new(), Vec::new());
    for w in 0..walkers {
        let own: Vec<f64> = (40..n_t)
            .map(|k| e.position[(w * n_t + k) * 3 + 2] - 1.0)
            .collect();
        means.push(own.iter().sum::<f64>() / own.len() as f64);
        gaps.extend(own);
    }
    let n = walkers as f64;
    let mu = means.iter().sum::<f64>() / n;
    let var = means.iter().map(|m| (m - mu).powi(2)).sum::<f64>() / (n - 1.0);
    (gaps, (var / n).sqrt())
}

#[test]
fn a_heavy_sphere_samples_the_gibbs_boltzmann_height_law() {
    // ℓ_g = 0.5 a above a hard floor at a gap of 0.01 a: p(g) ∝
    // exp(−(g − 0.01)/ℓ_g). 400 walkers × 960 samples 1.5 time units
    // apart (the mean gap's integrated autocorrelation time is ~23, from
    // the walkers' means: ~12,000 effective samples): the mean's standard
    // error (printed, 0.0042) is 0.8 % of ℓ_g, so the 3 % bar is 3.6
    // standard errors, and the KS distance's sampling noise ~0.8/√12000 =
    // 0.007 is well under the 0.03 bar (0.001 seen). The step 0.05 keeps a
    // step's rms displacement (2 kT M⊥ Δt)^½ ≤ 1/3 of the gap down to
    // 0.05 a (90 % of the law's mass lies above); at 0.02 the mean moves
    // by 0.6 % of ℓ_g (0.5140 ± 0.0044 against 0.5110 ± 0.0042: within
    // the noise).
    let (g0, ell) = (0.01, 0.5);
    let (mut gaps, se) = heavy_sphere_gaps(true, 400, 1000);
    let (mean, ks) = gb_statistics(&mut gaps, g0, ell);
    eprintln!(
        "with drift: mean gap {mean:.4} ± {se:.4} (law {:.4}), KS {ks:.4}",
        g0 + ell
    );
    assert!(((mean - g0) / ell - 1.0).abs() < 0.03, "mean {mean}");
    assert!(ks < 0.03, "KS {ks}");
    // Without the drift the walkers pile up at the wall, where M⊥ → 0:
    // the Itô equation's equilibrium is exp(−U/kT)/M⊥(g), whose mean gap
    // is ~0.2 a (0.204 seen). 32 walkers suffice to see it fail both bars
    // by far.
    let (mut gaps, _) = heavy_sphere_gaps(false, 32, 100);
    let (mean, ks) = gb_statistics(&mut gaps, g0, ell);
    eprintln!("without drift: mean gap {mean:.4}, KS {ks:.4}");
    assert!(((mean - g0) / ell - 1.0).abs() > 0.1 && ks > 0.1);
}

#[test]
fn far_from_the_wall_the_free_space_diffusion_is_recovered() {
    // A sphere 200 radii up (the wall changes D_t by ~0.4 %, Faxén) with
    // all six degrees of freedom: D_t = kT/(6πμa), D_r = kT/(8πμa³), what
    // free-space `brownian` gives for a sphere. Non-overlapping increments
    // of 0.5 time units (4 per walker, 1,000 walkers): D_t from ⟨|Δr|²⟩/6Δ,
    // D_r from −ln⟨e(Δ)·e(0)⟩/2Δ; each within 3 standard errors, which are
    // themselves ≤ 3 % (so the test can fail).
    let table = exact_sphere_table(1.0, 0.05, 400.0, 16, 1.4, 9).unwrap();
    let m = sphere(table, DofMask::ALL, 0.0);
    let o = WallEnsembleOptions {
        trajectories: 1000,
        samples: 4,
        steps_per_sample: 50,
        dt: 0.01,
        kt: 1.0,
        seed: 5,
        tumble_rate: 0.0,
        drift: true,
        start: at(200.0, 0.0, 0.0),
    };
    let e = run(&m, &o, &|| true).unwrap();
    let running = e.fates.iter().filter(|f| **f == Fate::Running).count();
    assert!(running >= 990, "{running} of 1000 stayed in the table");
    let lag = o.dt * o.steps_per_sample as f64;
    let (mut dt_s, mut dot) = (Vec::new(), Vec::new());
    for w in 0..o.trajectories {
        if e.fates[w] != Fate::Running {
            continue;
        }
        for k in 0..o.samples {
            let p = |k: usize| Vector3::from_column_slice(&e.position[(w * 5 + k) * 3..][..3]);
            let axis = |k: usize| {
                let q = &e.quaternion[(w * 5 + k) * 4..][..4];
                let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    q[0], q[1], q[2], q[3],
                ));
                q * Vector3::x()
            };
            dt_s.push((p(k + 1) - p(k)).norm_squared() / (6.0 * lag));
            dot.push(axis(k + 1).dot(&axis(k)));
        }
    }
    let stats = |v: &[f64]| {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
        (m, (var / n).sqrt())
    };
    let pi = std::f64::consts::PI;
    let (d_t, se_t) = stats(&dt_s);
    let (c, se_c) = stats(&dot);
    let d_r = -c.ln() / (2.0 * lag);
    let se_r = se_c / (c * 2.0 * lag);
    let (exact_t, exact_r) = (1.0 / (6.0 * pi), 1.0 / (8.0 * pi));
    eprintln!(
        "D_t {d_t:.5} ± {se_t:.5} (exact {exact_t:.5}), D_r {d_r:.5} ± {se_r:.5} (exact {exact_r:.5})"
    );
    assert!(se_t < 0.03 * exact_t && se_r < 0.03 * exact_r);
    assert!((d_t - exact_t).abs() < 3.0 * se_t, "D_t {d_t}");
    assert!((d_r - exact_r).abs() < 3.0 * se_r, "D_r {d_r}");
}

fn flat(s: &SwimState) -> Vec<f64> {
    [
        s.velocity,
        s.angular_velocity,
        s.tail_angular_velocity,
        s.body_force,
        s.body_torque,
        s.tail_force,
        s.tail_torque,
        s.constraint_force,
        s.constraint_torque,
    ]
    .iter()
    .flat_map(|v| v.iter().copied())
    .chain([s.motor_rate, s.motor_torque, s.motor_power])
    .collect()
}

/// The balance from the swimmer's columns `R Q` alone equals the full
/// `R`'s, state for state (velocities, rates, every wrench), for every
/// motor law, both frames, a masked set of freedoms and external loads,
/// before and after a turn about the axis — the identity
/// `R̂ Q a = R Q a` the near-wall Brownian step relies on. `R`: the base
/// case's RFT resistance with a non-symmetric perturbation (no symmetry
/// the reduction could lean on). Bar 1e-9 of each quantity's scale: two
/// 7×7 solves of a system whose condition number is ~1e4, in double
/// precision.
#[test]
fn the_swimmer_columns_give_the_full_resistances_balance() {
    let cfg = heliswim::config::presets::get("base-case").unwrap().config;
    let p = heliswim::problem::Problem::from_config(&cfg, None).unwrap();
    let r0 = p
        .rft_model()
        .unwrap()
        .resistance(&Configuration::at_phase(0.7))
        .unwrap()
        .0;
    let scale = r0.abs().max();
    let r = r0 + Matrix12::from_fn(|i, j| 1e-3 * scale * (((7 * i + 3 * j) % 11) as f64 - 5.0));
    let cols = r * spin_basis();
    let laws = [
        MotorLaw::Rate,
        MotorLaw::Torque(0.3 * scale),
        MotorLaw::Rigid,
    ];
    let loads = Loads {
        body: Vector6::new(0.1, -0.2, 0.05, 0.01, 0.02, -0.03) * scale,
        tail: Vector6::new(-0.04, 0.03, 0.02, 0.015, -0.01, 0.02) * scale,
    };
    let mut cases = 0;
    for law in laws {
        for frame in [ActuationFrame::Lab, ActuationFrame::Body] {
            for dofs in [DofMask::ALL, DofMask([true, true, true, true, false, true])] {
                for turn in [0.0, 1.1] {
                    let act = Actuation {
                        omega: 2.0,
                        frame,
                        law,
                    };
                    let rot = rot_x(turn);
                    let full = GrandResistance(rotate12(&r, &rot));
                    let reduced =
                        GrandResistance(rotate12(&resistance_on_swimmer_motions(&cols), &rot));
                    let a = flat(&solve_loaded(&full, &act, &dofs, &loads).unwrap());
                    let b = flat(&solve_loaded(&reduced, &act, &dofs, &loads).unwrap());
                    let size = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    for (x, y) in a.iter().zip(&b) {
                        assert!(
                            (x - y).abs() <= 1e-9 * size,
                            "{law:?} {frame:?}: {x} vs {y}"
                        );
                    }
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 24);
}
