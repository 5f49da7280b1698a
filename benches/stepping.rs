//! Channel time-stepping benchmark (criterion median, 2 cores, 10 samples):
//! `base_case_channel_1_period` time-steps the `base-case` preset (Table V,
//! 10 × 10 open channel, 2,916 unknowns of which the wall's 600 are factored
//! once) over one period of the relative tail rotation with the default
//! mixed-precision solve at each integrator stage (`hydro::bem::stepping`).
//! Issue #11 target 3 asks ≤ 5 s per period; the double-precision LU at
//! every stage took 43–46 s.

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::app::bem::{BemRequest, bem_time_stepping};
use heliswim::app::{Overrides, Silent, Source, load};
use std::hint::black_box;

/// As the CLI: large matrices on huge pages (`heliswim::alloc`).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("stepping");
    g.sample_size(10);
    let l = load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
    let req = BemRequest {
        periods: 1,
        ..Default::default()
    };
    g.bench_function("base_case_channel_1_period", |b| {
        b.iter(|| black_box(bem_time_stepping(&l, &req, &Silent).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = stepping;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(stepping);
