//! Resource plans and the memory limit (one test: the limit is process-wide).

use heliswim::app::{self, Overrides, Silent, Source};
use heliswim::hydro::bem::plan::{ResourcePlan, limit, set_limit};

#[test]
fn the_memory_limit_refuses_and_throttles() {
    let input = app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
    let plan = app::bem::plan_report(&input, &Default::default(), false, None).unwrap();
    // The base case in its channel: 1029 panels (body 368, tail 461, wall
    // 200: the uniform 320 + 452 + 200 with the body and the tail cut
    // toward the joint's gap), by the mixed-precision dense solve `auto`
    // picks: the 76 MB matrix and its 38 MB single-precision LU.
    assert_eq!(plan.plan.unknowns, 3087);
    assert_eq!(plan.plan.matrix_bytes, 3087 * 3087 * 12);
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
    // The dry run counts the graded mesh past the limit and says it does
    // not fit.
    let over = app::bem::plan_report(&input, &Default::default(), false, None).unwrap();
    assert!(!over.fits && over.plan.unknowns == 3087, "{:?}", over.plan);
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
    // the kept factorisations, the wall's blocks; `--dry-run --time-stepping`
    // reports it), checked against the peak resident memory of a real run
    // (below).
    // (At a limit the uniform mesh fits in: a plan does not cut a mesh
    // whose uniform cells are already over.)
    set_limit(Some(100 * need));
    let step = ResourcePlan::stepping(plan.plan.panels, heliswim::hydro::bem::stepping::KEPT);
    let dry = app::bem::plan_report(&input, &Default::default(), true, None).unwrap();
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

/// The peak resident memory of a child process (`getrusage` of the children
/// waited for: the largest one's), in bytes.
#[cfg(target_os = "linux")]
fn peak_rss_of_children() -> u64 {
    // SAFETY: getrusage writes into the zeroed struct it is given.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    let rc = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut u) };
    assert_eq!(rc, 0);
    u.ru_maxrss as u64 * 1024 // kilobytes on Linux
}

/// The stepper's plan against what a run really holds: one period of the
/// base case in its channel by the CLI (a child process of its own, so its
/// peak is its own). The plan must not be below the peak (it is what the
/// memory limit refuses by) beyond the process's own baseline (binary,
/// allocator, the panels' small vectors: 64 MB allowed; measured peak
/// 209–228 MB against a 249 MB plan on 2026-12-18), nor more than twice it
/// (a plan that refuses work it could do).
#[cfg(target_os = "linux")]
#[test]
fn the_stepping_plan_bounds_the_peak_memory_of_a_run() {
    let input = app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
    let dry = app::bem::plan_report(&input, &Default::default(), true, None).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args([
            "bem",
            "--preset",
            "base-case",
            "--time-stepping",
            "--periods",
            "1",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let peak = peak_rss_of_children();
    let plan = dry.plan.memory_bytes;
    eprintln!("stepping: plan {plan} B, peak {peak} B");
    assert!(
        peak <= plan + (64 << 20),
        "peak {peak} B above the plan {plan} B"
    );
    assert!(
        plan <= 2 * peak,
        "plan {plan} B more than twice the peak {peak} B"
    );
}
