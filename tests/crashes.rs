//! Inputs that once crashed heliswim (panics, aborts, silent garbage): each
//! is now one clear message naming the field and exit code 2.

use std::process::Command;

fn run(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("heliswim-crashes-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// Exit 2 and one stderr line (no panic message, no backtrace) naming `field`.
fn refused(args: &[&str], field: &str) {
    let (code, err) = run(args);
    assert_eq!(code, Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(
        err.starts_with("error: ") && err.contains(field),
        "{args:?}: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn counts_and_sizes() {
    refused(
        &[
            "rft",
            "--preset",
            "base-case",
            "--phases",
            "1000000000000000000",
        ],
        "--phases",
    );
    refused(
        &["rft", "--preset", "base-case", "--phases", "0"],
        "--phases",
    );
    refused(
        &[
            "trajectory",
            "--preset",
            "base-case",
            "--periods",
            "1000000000",
            "--samples-per-period",
            "1000000000",
        ],
        "--periods",
    );
    // Refused from the panel counts, before any meshing (the estimate and the limit named).
    refused(
        &["bem", "--preset", "base-case", "--mesh", "12"],
        "above the limit",
    );
    refused(&["bem", "--preset", "base-case", "--mesh", "1e9"], "panels");
    refused(
        &["bem", "--preset", "base-case", "--max-memory", "lots"],
        "--max-memory",
    );
    refused(
        &[
            "sweep",
            "--preset",
            "base-case",
            "--vary",
            "tail.amplitude=0:1:99999999999",
            "--out",
            "x.csv",
        ],
        "--vary",
    );
}

#[test]
fn not_a_number_is_not_a_marker() {
    refused(
        &[
            "bem",
            "--preset",
            "e-coli-minicell",
            "--channel-diameter",
            "nan",
        ],
        "channel.diameter",
    );
    refused(
        &["bem", "--preset", "e-coli-minicell", "--mesh", "nan"],
        "mesh.refine",
    );
}

#[test]
fn damaged_tables_and_journals() {
    // An HI table whose first column is a coefficient.
    let table = tmp("bad-hi.csv");
    std::fs::write(
        &table,
        "upsilon_t_x,upsilon_t_lateral,upsilon_r_x,phase_angle\n1,2,3,4\n1,2,3,4\n",
    )
    .unwrap();
    let cfg = tmp("with-table.toml");
    let mut c = heliswim::config::presets::get("base-case").unwrap().config;
    c.model.kind = heliswim::config::ModelKind::ImprovedRft;
    c.model.hi_table = Some(table.to_str().unwrap().into());
    std::fs::write(&cfg, c.to_toml()).unwrap();
    refused(
        &["rft", "--config", cfg.to_str().unwrap()],
        "model.hi_table",
    );
    // A journal naming a case outside the grid.
    let out = tmp("journal.csv");
    let journal = tmp("journal.csv.journal.jsonl");
    let args = [
        "sweep",
        "--preset",
        "e-coli-minicell",
        "--vary",
        "tail.amplitude=1e-7,2e-7",
        "--out",
    ];
    let mut a: Vec<&str> = args.to_vec();
    a.push(out.to_str().unwrap());
    let (code, err) = run(&a);
    assert_eq!(code, Some(0), "{err}");
    let mut text = std::fs::read_to_string(&journal).unwrap();
    text.push_str("{\"index\":999,\"values\":[1.0],\"result\":{\"x\":1}}\n");
    std::fs::write(&journal, text).unwrap();
    refused(&a, "case 999");
}

#[test]
fn absurd_flags_give_one_line_and_exit_2() {
    let cases: &[&[&str]] = &[
        &["rft", "--preset", "base-case", "--phases", "-1"],
        &["rft", "--preset", "base-case", "--phases", "abc"],
        &["rft", "--preset", "base-case", "--bogus"],
        &["rft", "--preset", "base-case", "--frame", "sideways"],
        &["rft", "--preset", "base-case", "--dofs", ",,,"],
        &["rft", "--preset", "base-case", "--coefficients", "magic"],
        &["rft", "--preset", "base-case", "--config", "x.toml"],
        &["rft"],
        &["trajectory", "--preset", "base-case", "--rtol", "nan"],
        &["trajectory", "--preset", "base-case", "--atol", "-1"],
        &["trajectory", "--preset", "base-case", "--periods", "1e400"],
        &["trajectory", "--preset", "base-case", "--plot", "x.gif"],
        &[
            "calibrate",
            "--preset",
            "base-case",
            "--observed-speed",
            "inf",
            "--observed-rotation-hz",
            "1",
        ],
        &["bem", "--preset", "base-case", "--mesh", "-0"],
        &["bem", "--preset", "base-case", "--channel-diameter", "inf"],
        &["bem", "--preset", "base-case", "--channel-diameter", "0.01"],
        &[
            "bem",
            "--preset",
            "base-case",
            "--free-space",
            "--channel-diameter",
            "3",
        ],
        &[
            "bem",
            "--preset",
            "base-case",
            "--periods",
            "0",
            "--time-stepping",
        ],
        &["resistance", "--preset", "base-case", "--part", "wing"],
        &["hi", "--preset", "base-case", "--samples", "3"],
        &["hi-study", "--preset", "base-case", "--format", "gif"],
        &[
            "sweep",
            "--preset",
            "base-case",
            "--vary",
            "tail.amplitude",
            "--out",
            "x.csv",
        ],
        &[
            "sweep",
            "--preset",
            "base-case",
            "--vary",
            "a=1",
            "--out",
            "x.csv",
            "--shard",
            "9/3",
        ],
        &["sweep", "merge", "--out", "x.csv"],
        &["sweep", "merge", "/nonexistent/part.csv", "--out", "x.csv"],
        &["compare", "--preset", "base-case", "--periods", "0"],
        &["validate", "--mesh", "nan"],
        &["presets", "show", "nope"],
    ];
    for args in cases {
        let (code, err) = run(args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn bad_walls_and_wall_only_flags() {
    let base = String::from_utf8(
        Command::new(env!("CARGO_BIN_EXE_heliswim"))
            .args(["presets", "show", "base-case-near-wall"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    for (from, to, field) in [
        (
            "normal = [0.0, 0.0, 1.0]",
            "normal = [0.0, 0.0, 0.0]",
            "`wall.normal`",
        ),
        (
            "normal = [0.0, 0.0, 1.0]",
            "normal = [0.0, nan, 1.0]",
            "`wall.normal[1]`",
        ),
        ("distance = 1.0", "distance = 0.2", "`wall.distance`"),
        ("distance = 1.0", "distance = -1.0", "`wall.distance`"),
        (
            "distance = 1.0",
            "distance = 1.0\n\n[channel]\ndiameter = 10.0\nlength = 10.0",
            "`wall`",
        ),
    ] {
        assert!(base.contains(from));
        let f = tmp("wall.toml");
        std::fs::write(&f, base.replace(from, to)).unwrap();
        let f = f.to_str().unwrap();
        refused(&["resistance", "--config", f, "--part", "body"], field);
        refused(&["bem", "--config", f, "--time-stepping"], field);
    }
    // The one-solve model, and the wall-only flags elsewhere.
    refused(&["bem", "--preset", "base-case-near-wall"], "`wall`");
    refused(
        &["bem", "--preset", "base-case", "--plot", "x.svg"],
        "--plot",
    );
    refused(
        &[
            "bem",
            "--preset",
            "base-case",
            "--time-stepping",
            "--compare-free-space",
        ],
        "--compare-free-space",
    );
    refused(
        &[
            "bem",
            "--preset",
            "base-case-near-wall",
            "--time-stepping",
            "--plot",
            "x.pdf",
        ],
        "--plot",
    );
}

#[test]
fn a_part_header_naming_zero_shards_is_refused() {
    // Once a division by zero (exit 101) in `sweep merge`.
    let part = tmp("zero-shards.csv");
    std::fs::write(
        &part,
        "# heliswim sweep part 0/0; fingerprint 0123456789abcdef; cases 2\ncase,status\n0,ok\n",
    )
    .unwrap();
    let out = tmp("zero-merged.csv");
    refused(
        &[
            "sweep",
            "merge",
            part.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        "0 shards",
    );
    // The library refuses such a shard too.
    assert!(heliswim::analysis::sweep::Shard::new(0, 0).is_err());
    assert!(heliswim::analysis::sweep::Shard::new(2, 2).is_err());
}

#[test]
fn more_points_than_the_plane_cap_are_refused() {
    // One more point than a plane may have: refused while reading, before
    // any solve (the cap of `flow --plane` holds for `--points` too).
    let n = heliswim::app::flow::MAX_GRID_POINTS + 1;
    let mut text = String::with_capacity(12 * n + 8);
    text.push_str("x,y,z\n");
    for i in 0..n {
        text.push_str(&format!("{},0,5\n", i % 7));
    }
    let points = tmp("too-many-points.csv");
    std::fs::write(&points, text).unwrap();
    refused(
        &[
            "flow",
            "--preset",
            "base-case",
            "--points",
            points.to_str().unwrap(),
        ],
        "250000 points",
    );
}
