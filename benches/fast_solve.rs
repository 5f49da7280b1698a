//! The fast boundary-integral solve's parts, with and without the coarse
//! level of its preconditioner (criterion medians, 2 cores), on the E. coli
//! minicell in free space at tail phase 0 at three meshes (`refine` 0.75,
//! 1 and 1.5: about 6,900, 12,200 and 27,400 unknowns), 12 right-hand
//! sides (the unit motions of body and tail):
//!
//! * `hmatrix/<refine>`: the H-matrix build (the assembly);
//! * `setup_blocks/<refine>`, `setup_two_level/<refine>`: the Schwarz
//!   blocks alone; the blocks and the coarse level;
//! * `matvec/<refine>`: one product with the 12 columns;
//! * `solve_blocks/<refine>`, `solve_two_level/<refine>`: GMRES to the
//!   fast solve's tolerance with each preconditioner (already built).
//!
//! Each size runs both preconditioners one after the other (the machine's
//! speed drifts by tens of per cent over an hour: compare within a size).

use criterion::{Criterion, criterion_group, criterion_main};
use heliswim::config::presets;
use heliswim::hydro::bem::fast::{Coarse, FastOptions, Schwarz, TwoLevel};
use heliswim::hydro::bem::gmres::{Operator, gmres};
use heliswim::hydro::bem::hmatrix::HMatrix;
use heliswim::hydro::bem::{Oseen, Surface, swimmer};
use heliswim::problem::Problem;
use std::hint::black_box;

/// As the CLI: large matrices on huge pages (`heliswim::alloc`).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("fast_solve");
    g.sample_size(10);
    let opts = FastOptions::default();
    for refine in [0.75, 1.0, 1.5] {
        let mut p =
            Problem::from_config(&presets::get("e-coli-minicell").unwrap().config, None).unwrap();
        p.mesh.refine = refine;
        let s = swimmer::scene(&p.swimmer, &p.mesh, None, 0.0).unwrap();
        let refs: Vec<&Surface> = s.surfaces.iter().collect();
        let (panels, group) = Surface::flatten(&refs);
        let n = 3 * panels.len();
        // The unit rigid motions of each surface (its velocity at each
        // collocation point), as the resistance solve's right-hand sides.
        let mut rhs = faer::Mat::<f64>::zeros(n, 6 * refs.len());
        for (i, (p, &k)) in panels.iter().zip(&group).enumerate() {
            for m in 0..6 {
                let mut w = nalgebra::Vector3::zeros();
                let mut u = nalgebra::Vector3::zeros();
                if m < 3 {
                    u[m] = 1.0;
                } else {
                    w[m - 3] = 1.0;
                }
                let v = u + w.cross(&p.point);
                for d in 0..3 {
                    rhs[(3 * i + d, 6 * k + m)] = v[d];
                }
            }
        }
        let h = HMatrix::new(&Oseen, &panels, &opts.h);
        g.bench_function(format!("hmatrix/{refine}"), |b| {
            b.iter(|| black_box(HMatrix::new(&Oseen, &panels, &opts.h)))
        });
        let blocks = || Schwarz::new(&h, &panels, opts.schwarz_leaf, opts.overlap).unwrap();
        g.bench_function(format!("setup_blocks/{refine}"), |b| {
            b.iter(|| black_box(blocks()))
        });
        g.bench_function(format!("setup_two_level/{refine}"), |b| {
            b.iter(|| {
                let coarse = Coarse::new(&h, &panels, &group, &opts.coarse).unwrap();
                black_box((blocks(), coarse))
            })
        });
        g.bench_function(format!("matvec/{refine}"), |b| {
            let mut y = faer::Mat::<f64>::zeros(n, rhs.ncols());
            b.iter(|| h.apply(rhs.as_ref(), y.as_mut()))
        });
        let alone = TwoLevel::new(&h, blocks(), None);
        let two = TwoLevel::new(
            &h,
            blocks(),
            Some(Coarse::new(&h, &panels, &group, &opts.coarse).unwrap()),
        );
        for (name, pre) in [("solve_blocks", &alone), ("solve_two_level", &two)] {
            g.bench_function(format!("{name}/{refine}"), |b| {
                b.iter(|| {
                    let mut x = faer::Mat::<f64>::zeros(n, rhs.ncols());
                    black_box(gmres(&h, pre, rhs.as_ref(), x.as_mut(), &opts.gmres).unwrap())
                })
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = fast_solve;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(fast_solve);
