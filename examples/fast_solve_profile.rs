//! Where the fast boundary-integral solve spends its time and memory, and
//! how far its swimming velocities are from the dense LU's, on a preset
//! (default: the E. coli minicell in its 10-diameter channel, Table IV):
//!
//! ```text
//! cargo run --release --example fast_solve_profile -- [preset] [h_tol] [gmres_tol] [--dense]
//! ```
//! `--dense` also solves densely (the reference; 18 s and 1.3 GB for the
//! minicell) and prints the relative differences. Settings from the
//! environment: `ETA`, `LEAF`, `SCHWARZ`, `OVERLAP`, `COARSE` (most
//! aggregates of the coarse level, 0 for none), `MESH` (refinement),
//! `DOUBLE`, `NO_RECOMPRESS`, `PARTS`, `REPS`.
use heliswim::analysis::period_average;
use heliswim::config::presets;
use heliswim::hydro::Matrix12;
use heliswim::hydro::bem::fast::Solver;
use heliswim::hydro::bem::swimmer::{self, BemModel};
use heliswim::hydro::bem::{Role, Scene};
use heliswim::problem::Problem;

fn velocities(p: &Problem, s: &Scene) -> heliswim::Result<(f64, f64, f64)> {
    let t = std::time::Instant::now();
    let heliswim::hydro::bem::SolvedResistance {
        matrix: r,
        unknowns,
        fast,
        solver,
    } = s.resistance_stats(&[Role::Body, Role::Tail], p.viscosity)?;
    let seconds = t.elapsed().as_secs_f64();
    if let Some(f) = fast {
        println!("{f:#?}");
    }
    let mut r0 = Matrix12::zeros();
    r0.copy_from(&r.fixed_view::<12, 12>(0, 0));
    let m = BemModel {
        r0,
        unknowns,
        panels: [0; 3],
        seconds,
        channel: p.channel,
        memory_bytes: 0,
        fast: None,
        solver,
    };
    let a = period_average(&m, &p.actuation, &p.dofs, 64)?;
    Ok((
        a.velocity.x,
        a.angular_velocity.x / std::f64::consts::TAU,
        seconds,
    ))
}

fn main() -> heliswim::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dense = args.iter().any(|a| a == "--dense");
    let mut pos = args.iter().filter(|a| !a.starts_with("--"));
    let name = pos
        .next()
        .cloned()
        .unwrap_or_else(|| "e-coli-minicell-cfd".into());
    let p = Problem::from_config(&presets::get(&name)?.config, None)?;
    let mut s = swimmer::scene(&p.swimmer, &p.mesh, p.channel.as_ref(), 0.0)?;
    if let Some(t) = pos.next() {
        s.fast.h.tol = t.parse().expect("h_tol");
    }
    if let Some(t) = pos.next() {
        s.fast.gmres.tol = t.parse().expect("gmres_tol");
    }
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(v) = env("ETA") {
        s.fast.h.eta = v;
    }
    if let Some(v) = env("LEAF") {
        s.fast.h.leaf = v as usize;
    }
    if let Some(v) = env("SCHWARZ") {
        s.fast.schwarz_leaf = v as usize;
    }
    if std::env::var("DOUBLE").is_ok() {
        s.fast.h.single = false;
    }
    if std::env::var("NO_RECOMPRESS").is_ok() {
        s.fast.h.recompress = false;
    }
    if let Some(v) = env("OVERLAP") {
        s.fast.overlap = v;
    }
    // COARSE=0: the Schwarz blocks alone (no coarse level); COARSE=n: at
    // most n aggregates.
    if let Some(v) = env("COARSE") {
        s.fast.coarse.max_aggregates = v as usize;
    }
    if let Some(v) = env("MESH") {
        s = swimmer::scene(
            &p.swimmer,
            &heliswim::hydro::bem::swimmer::MeshOptions {
                refine: v,
                ..p.mesh
            },
            p.channel.as_ref(),
            0.0,
        )
        .map(|mut t| {
            t.fast = s.fast;
            t
        })?;
    }
    s.solver = Solver::Hmatrix;
    if std::env::var("PARTS").is_ok() {
        use heliswim::hydro::bem::gmres::{Operator, Preconditioner};
        let panels: Vec<_> = s.surfaces.iter().flat_map(|x| x.panels.iter()).collect();
        let h = heliswim::hydro::bem::hmatrix::HMatrix::new(&s.kernel, &panels, &s.fast.h);
        let pre = heliswim::hydro::bem::fast::Schwarz::new(
            &h,
            &panels,
            s.fast.schwarz_leaf,
            s.fast.overlap,
        )?;
        let n = 3 * panels.len();
        let x = faer::Mat::from_fn(n, 12, |i, c| ((i + 7 * c) as f64).sin());
        let mut y = faer::Mat::<f64>::zeros(n, 12);
        let t = std::time::Instant::now();
        let reps = env("REPS").unwrap_or(10.0) as usize;
        for _ in 0..reps {
            h.apply(x.as_ref(), y.as_mut());
        }
        println!(
            "H matvec (12 columns): {:.1} ms",
            t.elapsed().as_secs_f64() * 1e3 / reps as f64
        );
        if std::env::var("ONLY_PARTS").is_ok() {
            return Ok(());
        }
        let t = std::time::Instant::now();
        for _ in 0..10 {
            pre.solve(y.as_mut());
        }
        println!(
            "Schwarz apply (12 columns): {:.1} ms",
            t.elapsed().as_secs_f64() * 100.0
        );
    }
    let (vf, wf, tf) = velocities(&p, &s)?;
    println!("{name} fast: V_x {vf:.6}, Ω_x/2π {wf:.6}, {tf:.2} s");
    if dense {
        s.solver = Solver::Dense;
        let (vd, wd, td) = velocities(&p, &s)?;
        println!("{name} dense: V_x {vd:.6}, Ω_x/2π {wd:.6}, {td:.2} s");
        println!(
            "relative difference: V_x {:.2e}, Ω_x {:.2e}",
            (vf - vd).abs() / vd.abs(),
            (wf - wd).abs() / wd.abs()
        );
    }
    Ok(())
}
