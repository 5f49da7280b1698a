//! Plane-wall benchmark (criterion median, 2 cores, 10 samples):
//! `base_case_near_wall_2_periods` time-steps the `base-case-near-wall`
//! preset (the base case one body diameter above a plane wall, 6 DOF,
//! Blake's kernel, 2316 unknowns re-assembled and re-factored at every
//! integrator stage) over two periods of the relative tail rotation: the
//! issue's bar is 2 minutes on 2 cores.

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::app::bem::{BemRequest, bem_time_stepping};
use heliswim::app::{Overrides, Silent, Source, load};
use std::hint::black_box;

/// As the CLI: large matrices on huge pages (`heliswim::alloc`).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("wall");
    g.sample_size(10);
    let l = load(
        &Source::Preset("base-case-near-wall".into()),
        &Overrides::default(),
    )
    .unwrap();
    let req = BemRequest {
        periods: 2,
        ..Default::default()
    };
    g.bench_function("base_case_near_wall_2_periods", |b| {
        b.iter(|| black_box(bem_time_stepping(&l, &req, &Silent).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = wall;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(wall);
