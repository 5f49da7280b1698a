//! Close-approach benchmarks (criterion medians, 2 cores): the panel
//! integral (`hydro::bem::quadrature`) at targets from 25 to 10⁻³ panel
//! sizes away — tensor rules far away, adaptive cutting close in — and a
//! panel's own integral above a plane wall (Duffy plus the image part cut
//! about the mirror point); the grading of a unit sphere's mesh toward a
//! wall 0.01 radii away (cells cut, no quadrature); and the assembly of
//! that graded mesh's Blake single-layer matrix against a uniform mesh of
//! about as many panels far from the wall (the near-singular share of the
//! cost).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use heliswim::geometry::Body;
use heliswim::geometry::mesh::grading::{Grading, toward_gaps};
use heliswim::geometry::mesh::{Panel, body_cells, body_surface, build};
use heliswim::hydro::bem::{Oseen, PlaneWall, Role, Surface, assemble, panel_integral};
use nalgebra::Vector3;
use std::hint::black_box;

/// An equatorial panel of a unit-diameter sphere (spacing 0.1) and its outward normal.
fn panel() -> (Panel, Vector3<f64>) {
    let p = body_surface(&Body::sphere(1.0).unwrap(), 0.1)
        .into_iter()
        .min_by(|a, b| a.point.z.total_cmp(&b.point.z))
        .unwrap();
    (p, -Vector3::z())
}

/// The unit-diameter sphere's cells cut toward a wall `gap` radii below it.
fn graded(gap: f64) -> (Vec<heliswim::geometry::mesh::Cell>, PlaneWall) {
    let wall = PlaneWall::new(Vector3::new(0.0, 0.0, -0.5 * (1.0 + gap)), Vector3::z());
    let mut cells = vec![body_cells(&Body::sphere(1.0).unwrap(), 0.1)];
    let g = Grading {
        ratio: 0.5,
        min_size: 1e-9,
        max_cells: 1_000_000,
    };
    toward_gaps(&mut cells, &[None], &|x: &Vector3<f64>| wall.height(x), &g).unwrap();
    (cells.pop().unwrap(), wall)
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("close_approach");
    let (p, n) = panel();
    for d in [25.0, 3.0, 1.0, 0.1, 1e-3] {
        let x = p.point + n * (d * p.size);
        g.bench_with_input(BenchmarkId::new("panel_integral", d), &x, |b, x| {
            b.iter(|| black_box(panel_integral(&Oseen, x, &p, false)))
        });
    }
    for h in [1.0, 1e-2] {
        let wall = PlaneWall::new(p.point + n * (h * p.size), -n);
        g.bench_with_input(
            BenchmarkId::new("own_panel_above_wall", h),
            &wall,
            |b, w| b.iter(|| black_box(panel_integral(w, &p.point, &p, true))),
        );
    }
    g.sample_size(10);
    g.bench_function("grade_sphere_gap_0.01", |b| {
        b.iter(|| black_box(graded(0.01)))
    });
    let (cells, wall) = graded(0.01);
    let close = Surface::new(Role::Body, build(cells));
    let n_close = close.panels.len();
    // A uniform mesh of about as many panels, 2 radii from the wall.
    let h = 0.1 * (320.0 / n_close as f64).sqrt();
    let uniform = Surface::new(Role::Body, body_surface(&Body::sphere(1.0).unwrap(), h));
    let far = PlaneWall::new(Vector3::new(0.0, 0.0, -1.5), Vector3::z());
    eprintln!(
        "graded: {n_close} panels; uniform: {} panels",
        uniform.panels.len()
    );
    g.bench_function("assemble_graded_gap_0.01", |b| {
        b.iter(|| black_box(assemble(&wall, &[&close])))
    });
    g.bench_function("assemble_uniform_far", |b| {
        b.iter(|| black_box(assemble(&far, &[&uniform])))
    });
    g.finish();
}

criterion_group! {
    name = close_approach;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(close_approach);
