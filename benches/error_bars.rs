//! The cost of error bars (criterion medians, 2 cores): one `bem` solve at
//! the requested mesh against `--estimate-error` (the same solve and two
//! coarser ones) and against `--tol`, for the paper's base case in its
//! channel and the E. coli minicell (Table III's, free space). After
//! criterion, an interleaved measurement (plain, estimate, plain, …) prints
//! the ratio on this noisy machine, and the `--tol` run's total seconds over
//! its finest solve's.

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::app::bem::BemRequest;
use heliswim::app::error_bars::{self, ErrorControl};
use heliswim::app::{Loaded, Silent, Source, load};
use std::hint::black_box;
use std::time::Instant;

/// As the CLI: large matrices on huge pages (`heliswim::alloc`).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

fn preset(name: &str) -> Loaded {
    load(&Source::Preset(name.into()), &Default::default()).unwrap()
}

const ESTIMATE: ErrorControl = ErrorControl {
    tol: None,
    estimate_error: true,
};

fn plain(l: &Loaded) {
    black_box(heliswim::app::bem::bem(l, &BemRequest::default(), &Silent).unwrap());
}

fn estimate(l: &Loaded) {
    black_box(error_bars::bem(l, &BemRequest::default(), &ESTIMATE, &Silent).unwrap());
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("error_bars");
    g.sample_size(10);
    for name in ["base-case", "e-coli-minicell"] {
        let l = preset(name);
        g.bench_function(format!("{name}_plain"), |b| b.iter(|| plain(&l)));
        g.bench_function(format!("{name}_estimate"), |b| b.iter(|| estimate(&l)));
    }
    g.finish();
    for name in ["base-case", "e-coli-minicell"] {
        let l = preset(name);
        let (mut a, mut e) = (Vec::new(), Vec::new());
        for _ in 0..5 {
            let t = Instant::now();
            plain(&l);
            a.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            estimate(&l);
            e.push(t.elapsed().as_secs_f64());
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (ma, me) = (median(&mut a), median(&mut e));
        println!(
            "{name}: interleaved medians plain {ma:.3} s, --estimate-error {me:.3} s: ratio {:.2}",
            me / ma
        );
    }
    // --tol: the whole sequence over one solve at the mesh it ends on.
    let l = preset("base-case");
    let ctl = ErrorControl {
        tol: Some(1e-3),
        estimate_error: false,
    };
    let t = Instant::now();
    let r = error_bars::bem(&l, &BemRequest::default(), &ctl, &Silent).unwrap();
    let total = t.elapsed().as_secs_f64();
    let last = *r.mesh_refine.last().unwrap();
    let mut finest = l.clone();
    let mut m = finest.config.mesh.unwrap_or_default();
    m.refine = last;
    finest.config.mesh = Some(m);
    let t = Instant::now();
    plain(&finest);
    let one = t.elapsed().as_secs_f64();
    println!(
        "base-case --tol 1e-3: {} solves up to mesh {last:.4} ({} unknowns), {total:.1} s; one solve there {one:.1} s: ratio {:.2}",
        r.solves.len(),
        r.solves.last().unwrap().unknowns,
        total / one
    );
}

criterion_group! {
    name = error_bars;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(error_bars);
