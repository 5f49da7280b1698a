//! Wall table benchmark (criterion median, 2 cores): the table model's
//! cost per period of integration (the `base-case-near-wall` preset's
//! swimmer above the wall, 6 DOF, the integrator settings of `wall-orbit`:
//! rtol 1e-7, 16 samples per period), and one interpolated 12×12
//! resistance. The table is `HELISWIM_WALL_TABLE` (e.g. the default table
//! of `heliswim wall-table build --preset base-case-near-wall`) or, without
//! it, a small one built here (mesh 0.75, 6 heights × 9 pitches × 16 rolls:
//! the same interpolation stencils and roll count as the default, ~3 min).
//! Direct time stepping of the same swimmer: `benches/wall.rs` (~7.5 s per
//! period); both in one run: `heliswim wall-table validate`.

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::analysis::wall_table::TableSettings;
use heliswim::app::wall_table::{BuildRequest, build};
use heliswim::app::{Overrides, Silent, Source, load};
use heliswim::hydro::Hydrodynamics;
use heliswim::kinematics::{Sampling, Tolerances, TrajectoryOptions, simulate};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let mut l = load(
        &Source::Preset("base-case-near-wall".into()),
        &Overrides::default(),
    )
    .unwrap();
    let path = match std::env::var("HELISWIM_WALL_TABLE") {
        Ok(p) => std::path::PathBuf::from(p),
        Err(_) => {
            let mut m = l.config.mesh.unwrap_or_default();
            m.refine = 0.75;
            l.config.mesh = Some(m);
            let out =
                std::env::temp_dir().join(format!("heliswim-bench-{}.npz", std::process::id()));
            let req = BuildRequest {
                settings: TableSettings {
                    heights: 6,
                    top: Some(3.0),
                    held_out: 0,
                    ..TableSettings::default()
                },
                out: out.clone(),
                shard: None,
                dry_run: false,
            };
            build(&l, &req, &Silent).unwrap();
            out
        }
    };
    l.config.model.kind = heliswim::config::ModelKind::WallTable;
    l.config.model.table = Some(path.display().to_string());
    let p = heliswim::app::problem(&l.config).unwrap();
    let model = p.wall_table_model().unwrap();
    let period = heliswim::analysis::period_average(&model, &p.actuation, &p.dofs, 64)
        .unwrap()
        .period;
    let periods = 10;
    let opts = TrajectoryOptions {
        duration: period * periods as f64,
        intervals: 16 * periods,
        tolerances: Tolerances {
            rtol: 1e-7,
            atol: 1e-10,
        },
        length_scale: p.swimmer.body.axial_length(),
        sampling: Sampling::OnSteps,
    };
    let mut g = c.benchmark_group("wall_table");
    g.bench_function("ten_periods", |b| {
        b.iter(|| {
            let t = simulate(&model, &p.actuation, &p.dofs, &opts, &mut |_, _| {}).unwrap();
            assert!(t.stopped.is_none());
            black_box(t)
        })
    });
    let cfg = heliswim::hydro::Configuration::at_phase(0.3);
    g.bench_function("one_resistance", |b| {
        b.iter(|| black_box(model.resistance(black_box(&cfg)).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = wall_table;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(wall_table);
