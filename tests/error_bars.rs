//! Error bars on boundary-integral results (`--estimate-error`, `--tol`):
//! the zoo against exact and independent answers, and the command line's
//! keys, plan and refusals.

use heliswim::app::error_zoo::ZooRows;
use heliswim::app::{self, Silent};
use std::process::{Command, Output};

fn heliswim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args)
        .output()
        .expect("runs")
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The bars on every row of a zoo run: actual ≤ 2 × estimate, estimate ≤
/// 10 × actual (the issue's), and every `--tol` run meets its tolerance
/// against the reference.
fn check_rows(z: &app::error_zoo::ZooReport) {
    eprintln!("{}", z.human());
    for r in &z.rows {
        assert!(r.pass, "{r:?}");
        // `pass` is the bars; restated so a change to it cannot hide one.
        assert!(
            r.actual <= 2.0 * r.estimate && r.estimate <= 10.0 * r.actual,
            "{r:?}"
        );
        if let Some(t) = r.goal.strip_prefix("tol ") {
            assert!(r.actual <= t.parse::<f64>().unwrap(), "{r:?}");
        }
    }
}

/// The resistance cases against their exact resistances (the sphere, the
/// 2:1 and 5:1 prolate spheroids, the sphere beside a wall, the sphere at
/// gaps 0.1, 0.03 and 0.01 of its radius from a wall). ~15 s.
#[test]
fn the_zoo_estimates_are_honest_and_the_tolerances_are_met() {
    let z = crate::common::quick_zoo();
    assert_eq!(z.rows.len(), 15);
    check_rows(z);
    // The 1e-4 runs had to refine (errors 2e-5 … 3e-4 at the requested mesh).
    assert!(
        z.rows
            .iter()
            .filter(|r| r.goal == "tol 1e-4" && r.case.starts_with("sphere"))
            .all(|r| r.solves > 3)
    );
}

/// The rest of the zoo (its quick rows are the test above's): the closest
/// gap's `--tol 1e-3` runs (both wall normals), the sphere in a sealed
/// tube against the axisymmetric solver, and the base case's flow and HI
/// coefficients against mesh ×3 solves.
#[test]
#[ignore = "slow tier (scripts/test-all runs it): close-gap --tol runs and two mesh x3 reference solves, ~2 min"]
fn the_whole_zoo_with_its_fine_references() {
    let z = app::error_zoo::error_zoo(ZooRows::Fine, &Silent).unwrap();
    assert_eq!(z.rows.len(), 8);
    check_rows(&z);
}

#[test]
fn cli_estimate_error_and_tol_report_the_keys() {
    let v = json(&heliswim(&[
        "bem",
        "--preset",
        "base-case",
        "--free-space",
        "--estimate-error",
        "--json",
    ]));
    for k in [
        "error_estimate",
        "error_basis",
        "mesh_refine",
        "converged",
        "solves",
        "relative_error",
    ] {
        assert!(v.get(k).is_some(), "{k} missing");
    }
    // The estimate has the report's shapes.
    assert_eq!(
        v["error_estimate"]["mean_velocity"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert!(v["error_estimate"]["motor_torque_mean"].is_number());
    assert!(v["converged"].is_null() && v["tol"].is_null());
    assert_eq!(v["solves"].as_array().unwrap().len(), 3);
    // The answer is the requested mesh's: the plain run's numbers.
    let plain = json(&heliswim(&[
        "bem",
        "--preset",
        "base-case",
        "--free-space",
        "--json",
    ]));
    assert_eq!(v["mean_velocity"], plain["mean_velocity"]);
    // Its speed error is small but not zero, and under 1 % (the
    // refinement study's size at this mesh).
    let e = v["error_estimate"]["mean_velocity"][0].as_f64().unwrap();
    let u = v["mean_velocity"][0].as_f64().unwrap();
    assert!(e > 0.0 && e < 1e-2 * u.abs(), "{e} vs {u}");

    let r = json(&heliswim(&[
        "resistance",
        "--preset",
        "base-case",
        "--free-space",
        "--part",
        "body",
        "--tol",
        "1e-4",
        "--json",
    ]));
    assert_eq!(r["converged"], true);
    assert!(r["relative_error"].as_f64().unwrap() <= 1e-4);
    assert_eq!(r["error_estimate"]["matrix"].as_array().unwrap().len(), 6);
    assert!(
        r["solves"].as_array().unwrap().len() > 3,
        "1e-4 needs refinement"
    );
}

#[test]
fn human_output_prints_the_error_bars() {
    let o = heliswim(&["hi", "--preset", "base-case", "--estimate-error"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = String::from_utf8_lossy(&o.stdout);
    let line = s
        .lines()
        .find(|l| l.trim_start().starts_with("upsilon_r_x"))
        .unwrap_or_else(|| panic!("{s}"));
    assert!(line.contains(" ± "), "{line}");
}

#[test]
fn dry_run_prints_the_plan_and_a_limit_stops_the_sequence() {
    let v = json(&heliswim(&[
        "bem",
        "--preset",
        "base-case",
        "--tol",
        "1e-5",
        "--dry-run",
        "--json",
    ]));
    let solves = v["solves"].as_array().unwrap();
    assert!(solves.len() > 3);
    assert!(solves.iter().take(3).all(|s| s["when"] == "always"));
    // Unknowns grow along the plan.
    let n: Vec<u64> = solves
        .iter()
        .map(|s| s["unknowns"].as_u64().unwrap())
        .collect();
    assert!(n.windows(2).all(|w| w[1] > w[0]), "{n:?}");

    // A limit that holds the first three meshes but not a fourth: the
    // sequence stops, says so on stderr, and reports converged: false.
    let o = heliswim(&[
        "resistance",
        "--preset",
        "base-case",
        "--free-space",
        "--part",
        "body",
        "--tol",
        "1e-7",
        "--max-memory",
        "60M",
        "--json",
    ]);
    let v = json(&o);
    assert_eq!(v["converged"], false);
    assert!(v["stopped"].as_str().unwrap().contains("memory"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--tol 1e-7 not met"), "{err}");
}

#[test]
fn bad_error_control_is_a_clear_error() {
    for (args, field) in [
        (vec!["bem", "--preset", "base-case", "--tol", "0"], "--tol"),
        (vec!["bem", "--preset", "base-case", "--tol", "2"], "--tol"),
        (
            vec!["hi-study", "--preset", "base-case", "--tol", "1e-3"],
            "--tol",
        ),
        (
            vec![
                "bem",
                "--preset",
                "base-case",
                "--time-stepping",
                "--estimate-error",
            ],
            "--estimate-error",
        ),
        (
            vec![
                "resistance",
                "--preset",
                "base-case",
                "--model",
                "rft",
                "--tol",
                "1e-3",
            ],
            "--tol",
        ),
    ] {
        let o = heliswim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "{args:?}: {err}");
    }
}

#[test]
fn table3_reports_error_bars_on_its_boundary_integral_columns() {
    let v = json(&heliswim(&[
        "table3",
        "--species",
        "e-coli-minicell",
        "--estimate-error",
        "--json",
    ]));
    let row = &v["rows"][0];
    assert_eq!(row["species"], "e-coli-minicell");
    let e = &row["error_estimate"];
    for (k, q) in [
        ("bem", "speed"),
        ("bem", "rotation_hz"),
        ("bem_extracted", "upsilon_t_x"),
    ] {
        let err = e[k][q].as_f64().unwrap();
        let val = row[k][q].as_f64().unwrap();
        // Positive, and small against the value (the minicell's default
        // mesh: ~1e-3 relative at most).
        assert!(
            err > 0.0 && err < 1e-2 * val.abs(),
            "{k}.{q}: {err} vs {val}"
        );
    }
    // The row's answer is the plain command's (the requested mesh).
    let plain = json(&heliswim(&[
        "table3",
        "--species",
        "e-coli-minicell",
        "--quick",
        "--json",
    ]));
    assert_eq!(row["bem"], plain["rows"][0]["bem"]);
}

#[test]
fn sweep_cases_carry_the_error_columns_of_the_bem_command() {
    let dir = std::env::temp_dir().join(format!("heliswim-eb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("sweep.csv");
    let o = heliswim(&[
        "sweep",
        "--preset",
        "base-case",
        "--vary",
        "tail.amplitude=0.1",
        "--model",
        "bem",
        "--estimate-error",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(&out).unwrap();
    let h = r.headers().unwrap().clone();
    let row = r.records().next().unwrap().unwrap();
    let col = |k: &str| -> f64 {
        let i = h
            .iter()
            .position(|x| x == k)
            .unwrap_or_else(|| panic!("no {k} in {h:?}"));
        row[i].parse().unwrap()
    };
    // The case is the preset itself: its error bar is `bem --estimate-error`'s.
    let b = json(&heliswim(&[
        "bem",
        "--preset",
        "base-case",
        "--estimate-error",
        "--json",
    ]));
    let want = b["error_estimate"]["mean_velocity"][0].as_f64().unwrap();
    assert!((col("mean_velocity_error_x") - want).abs() <= 1e-12 * want.abs());
    assert_eq!(col("solves"), 3.0);
    // A model without a mesh is refused.
    let o = heliswim(&[
        "sweep",
        "--preset",
        "base-case",
        "--vary",
        "tail.amplitude=0.1",
        "--model",
        "rft",
        "--tol",
        "1e-3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--tol"));
}
