//! Brownian dynamics next to a wall (criterion medians; divide by the
//! walker-steps for the cost per swimmer-step, all threads):
//!
//! * `sphere/256x1000`: a heavy sphere on its exact table (40 heights ×
//!   5 pitches × 3 rolls, translations only, gravity), 256 walkers ×
//!   1,000 steps of 0.05 — the Gibbs–Boltzmann test's walker.
//! * `swimmer/64x1000`: the E. coli minicell on its wall table (6 DOF,
//!   the motor running, kT at 293.15 K), 64 walkers × 1,000 steps of
//!   1/16 of the tail's relative period, from 4 µm above the glass. The
//!   table is `HELISWIM_WALL_TABLE_ECOLI` (built by `heliswim wall-table
//!   build --preset e-coli-near-wall --out T.npz`, ~20–40 min); without
//!   it this case is skipped.

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::app::{Overrides, Source, load};
use heliswim::external::{ExternalLoads, Gravity, PartMass};
use heliswim::hydro::Configuration;
use heliswim::hydro::bem::PlaneWall;
use heliswim::hydro::wall_table::sphere::exact_sphere_table;
use heliswim::kinematics::brownian_wall::{Floor, Motion, WallBrownian, WallEnsembleOptions, run};
use heliswim::swim::DofMask;
use nalgebra::Vector3;
use std::sync::Arc;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("near_wall");
    g.sample_size(10);
    let sphere = WallBrownian {
        table: Arc::new(exact_sphere_table(1.0, 0.01, 12.0, 40, 0.2, 5).unwrap()),
        wall: PlaneWall::new(Vector3::zeros(), Vector3::z()),
        mu: 1.0,
        motion: Motion::Rigid,
        dofs: DofMask([true, true, true, false, false, false]),
        loads: ExternalLoads {
            gravity: Some(Gravity {
                acceleration: Vector3::new(0.0, 0.0, -2.0),
                body: PartMass {
                    mass: 1.0,
                    displaced: 0.0,
                    centroid: Vector3::zeros(),
                    centre_of_mass: Vector3::zeros(),
                },
                tail: None,
            }),
            ..ExternalLoads::default()
        },
        floor: Floor::Reflect,
    };
    let opts = WallEnsembleOptions {
        trajectories: 256,
        samples: 10,
        steps_per_sample: 100,
        dt: 0.05,
        kt: 1.0,
        seed: 1,
        tumble_rate: 0.0,
        drift: true,
        start: Configuration {
            position: Vector3::new(0.0, 0.0, 1.5),
            ..Configuration::at_phase(0.0)
        },
    };
    g.bench_function("sphere/256x1000", |b| {
        b.iter(|| run(&sphere, &opts, &|| true).unwrap())
    });
    if let Ok(path) = std::env::var("HELISWIM_WALL_TABLE_ECOLI") {
        let mut l = load(
            &Source::Preset("e-coli-near-wall".into()),
            &Overrides::default(),
        )
        .unwrap();
        l.config.model.kind = heliswim::config::ModelKind::WallTable;
        l.config.model.table = Some(path);
        let p = heliswim::app::problem(&l.config).unwrap();
        let t = p.wall_table_model().unwrap();
        let swimmer = WallBrownian {
            table: t.table.clone(),
            wall: t.wall,
            mu: t.mu,
            motion: Motion::Swimmer(p.actuation),
            dofs: DofMask::ALL,
            loads: p.loads.clone(),
            floor: Floor::Stop,
        };
        let period = 1.0 / p.frequency;
        let opts = WallEnsembleOptions {
            trajectories: 64,
            samples: 10,
            steps_per_sample: 100,
            dt: period / 16.0,
            kt: 1.380649e-23 * 293.15,
            seed: 1,
            tumble_rate: 0.0,
            drift: true,
            // 4 µm above the glass: served by the guide's table (down to
            // 1.15 µm at zero pitch) and by a coarse 5 × 5 × 12 one (down
            // to 3.07 µm), so that either measures the same walk.
            start: Configuration {
                position: Vector3::new(0.0, 0.0, 4e-6 - t.wall.height(&Vector3::zeros())),
                ..Configuration::at_phase(0.0)
            },
        };
        g.bench_function("swimmer/64x1000", |b| {
            b.iter(|| run(&swimmer, &opts, &|| true).unwrap())
        });
    } else {
        eprintln!(
            "near_wall/swimmer skipped: set HELISWIM_WALL_TABLE_ECOLI to an e-coli-near-wall table"
        );
    }
    g.finish();
}

criterion_group!(near_wall, benches);
criterion_main!(near_wall);
