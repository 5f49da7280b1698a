//! Brownian ensembles of the E. coli minicell (medians by criterion).
//!
//! * `minicell_1000x1s/{rft,bem}`: 1,000 trajectories over 1 s at
//!   Δt = 1/16 of the tail's period relative to the body (the default
//!   step; 1.69·10⁶ steps), with the RFT mobility or the boundary-integral
//!   free-space one (one solve before the timing, then turned to each
//!   phase: the per-step cost is the same). The figure, 10⁴
//!   trajectories over 10 s (100× these steps), is measured by the CLI
//!   (`heliswim brownian --preset e-coli-minicell --trajectories 10000
//!   --duration 10`), which prints the steps per second.
//! * `statistics_1000x200`: MSD and correlation of 1,000 trajectories × 201
//!   samples (100 lags, all time origins).

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::app::brownian::{BrownianRequest, brownian};
use heliswim::app::{self, Overrides, Silent, Source};

/// As the CLI: large matrices on huge pages (`heliswim::alloc`).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

fn benches(c: &mut Criterion) {
    let l = app::load(
        &Source::Preset("e-coli-minicell".into()),
        &Overrides::default(),
    )
    .unwrap();
    let mut g = c.benchmark_group("minicell_1000x1s");
    g.sample_size(10);
    for model in ["rft", "bem"] {
        let req = BrownianRequest {
            model: model.into(),
            trajectories: 1000,
            duration: Some(1.0),
            samples: 100,
            ..Default::default()
        };
        // The model (and the boundary-integral solve) is built inside the
        // call: 0.1–1 s of the bem figure is that one solve.
        g.bench_function(model, |b| b.iter(|| brownian(&l, &req, &Silent).unwrap()));
    }
    g.finish();
    let r = brownian(
        &l,
        &BrownianRequest {
            trajectories: 1000,
            duration: Some(20.0),
            ..Default::default()
        },
        &Silent,
    )
    .unwrap();
    let e = r.ensemble;
    c.bench_function("statistics_1000x200", |b| {
        b.iter(|| {
            heliswim::analysis::diffusion::statistics(
                &e.time,
                &e.position,
                &e.quaternion,
                e.trajectories,
            )
            .unwrap()
        })
    });
}

criterion_group! {
    name = group;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(group);
