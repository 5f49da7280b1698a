//! Resource plans and the memory limit (one test: the limit is process-wide).

use heliswim::app::{self, Overrides, Silent, Source};
use heliswim::hydro::bem::plan::{ResourcePlan, limit, set_limit};

#[test]
fn the_memory_limit_refuses_and_throttles() {
    let input = app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
    let plan = app::bem::plan_report(&input, &Default::default(), false).unwrap();
    // The base case in its channel: 972 panels (README: 2916 unknowns), by
    // the mixed-precision dense solve `auto` picks: the 68 MB matrix and its
    // 34 MB single-precision LU.
    assert_eq!(plan.plan.unknowns, 2916);
    assert_eq!(plan.plan.matrix_bytes, 2916 * 2916 * 12);
    let need = plan.plan.memory_bytes;
    // Just below the estimate: refused before any meshing, naming both numbers.
    set_limit(Some(need - 1));
    let e = app::bem::bem(&input, &Default::default(), &Silent)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("needs about") && e.contains("--max-memory"),
        "{e}"
    );
    assert!(
        !app::bem::plan_report(&input, &Default::default(), false)
            .unwrap()
            .fits
    );
    // A sweep of such cases is refused too; with room for one case, it runs one at a time.
    assert!(app::pool_for(need).is_err());
    set_limit(Some(need + need / 2));
    assert_eq!(app::pool_for(need).unwrap().current_num_threads(), 1);
    set_limit(Some(100 * need));
    assert_eq!(
        app::pool_for(need).unwrap().current_num_threads(),
        rayon::current_num_threads().min(100)
    );
    // The dense plan of an explicit surface list is checked as well.
    set_limit(Some(1000));
    let e = heliswim::hydro::bem::resistance(
        &[&heliswim::hydro::bem::Surface::new(
            heliswim::hydro::bem::Role::Body,
            heliswim::geometry::mesh::body_surface(
                &heliswim::geometry::Body::sphere(1.0).unwrap(),
                0.3,
            ),
        )],
        &[0],
        1.0,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("too large"), "{e}");
    // Time stepping has its own plan (the swimmer's matrix in two precisions,
    // the kept factorisations, the wall's blocks): for the base case in its
    // channel 249 MB, within 30 % of the 209–228 MB peak measured with
    // /usr/bin/time (2026-12-18; 285–314 MB before the blocks' storage was
    // kept between configurations). `--dry-run --time-stepping` reports it.
    let step = ResourcePlan::stepping(plan.plan.panels, heliswim::hydro::bem::stepping::KEPT);
    let mb = step.memory_bytes as f64 / 1e6;
    assert!((0.7 * 228.0..1.3 * 209.0).contains(&mb), "{mb} MB");
    let dry = app::bem::plan_report(&input, &Default::default(), true).unwrap();
    assert_eq!(dry.plan.memory_bytes, step.memory_bytes);
    assert!(
        dry.plan.solver.contains("time stepping"),
        "{}",
        dry.plan.solver
    );
    set_limit(Some(step.memory_bytes - 1));
    let req = app::bem::BemRequest {
        periods: 1,
        ..Default::default()
    };
    let e = app::bem::bem_time_stepping(&input, &req, &Silent)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("needs about") && e.contains("time stepping"),
        "{e}"
    );
    set_limit(None);
    assert!(limit().0 > 1000);
    assert!(ResourcePlan::dense([1, 1, 1], 12).memory_bytes < limit().0);
}
