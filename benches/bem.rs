//! Boundary-integral benchmarks (criterion medians, 2 cores).
//!
//! * `base_case_channel`: the paper's base case (Table V) in its 10 × 10
//!   channel at the default mesh (one refinement ×1.5 changes V_x by 0.2 %):
//!   mesh, assembly, in-place LU, 12 right-hand sides, plus the period average.
//!   `mesh.solver = "auto"` picks the mixed-precision dense solve
//!   (single-precision LU, GMRES on the double-precision matrix);
//!   `base_case_channel_dense`: the same by the double-precision LU.
//! * `base_case_channel_refined`: the same at mesh refinement 1.5.
//! * `hi_studies_figs_8_to_10`: the N_λ and B₀ HI studies (23 cases).
//! * `e_coli_minicell_channel`: Table IV's minicell in its 10-diameter
//!   channel (12,636 unknowns) by the solver `mesh.solver = "auto"` picks
//!   (H-matrix + GMRES), plus the period average; `..._dense`: the same by
//!   the dense LU (before the fast solve existed).

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::analysis::period_average;
use heliswim::config::presets;
use heliswim::problem::Problem;
use std::hint::black_box;

/// As the CLI: large matrices on huge pages (`heliswim::alloc`).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("bem");
    g.sample_size(10);
    use heliswim::hydro::bem::fast::Solver;
    for (name, refine, solver) in [
        ("base_case_channel", 1.0, Solver::Auto),
        ("base_case_channel_dense", 1.0, Solver::Dense),
        ("base_case_channel_refined", 1.5, Solver::Auto),
    ] {
        let mut p = Problem::from_config(&presets::get("base-case").unwrap().config, None).unwrap();
        p.mesh.refine = refine;
        p.mesh.solver = solver;
        g.bench_function(name, |b| {
            b.iter(|| {
                let m = p.bem_model().unwrap();
                period_average(&m, &p.actuation, &p.dofs, black_box(32)).unwrap()
            })
        });
    }
    // Figs. 8–10: both parametric HI studies (16 + 7 boundary-integral cases).
    let base = presets::get("base-case").unwrap().config;
    g.bench_function("hi_studies_figs_8_to_10", |b| {
        b.iter(|| {
            use heliswim::analysis::study::{StudyParameter, paper_grid, run};
            for p in [StudyParameter::Waves, StudyParameter::Amplitude] {
                black_box(run(&base, p, &paper_grid(p), 32, &|| {}).unwrap());
            }
        })
    });
    for (name, solver) in [
        (
            "e_coli_minicell_channel",
            heliswim::hydro::bem::fast::Solver::Auto,
        ),
        (
            "e_coli_minicell_channel_dense",
            heliswim::hydro::bem::fast::Solver::Dense,
        ),
    ] {
        let mut p =
            Problem::from_config(&presets::get("e-coli-minicell-cfd").unwrap().config, None)
                .unwrap();
        p.mesh.solver = solver;
        g.bench_function(name, |b| {
            b.iter(|| {
                let m = p.bem_model().unwrap();
                period_average(&m, &p.actuation, &p.dofs, black_box(32)).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = bem;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(bem);
