//! The `heliswim` command line: contract keys, outputs, and bad input.

use std::path::PathBuf;
use std::process::Output;

use crate::common;
use common::cli::heliswim;

fn tmp(name: &str) -> PathBuf {
    common::cli::scratch("cli", name)
}

const CONTRACT: &str = r#"
[fluid]
viscosity = 1.0e-3

[body]
shape = "sphere"
length = 0.82e-6
diameter = 0.82e-6

[tail]
amplitude = 190e-9
wavelength = 2.3e-6
length = 6.2e-6
radius = 12e-9
handedness = "left"
ramp = 0.1
gap = 12e-9

[actuation]
frequency = 78.0
frame = "lab"

[model]
coefficients = "lighthill"
dofs = "6"
upsilon_t = [1.0, 1.0, 1.0]
upsilon_r = [1.0, 1.0, 1.0]
"#;

fn write_config(name: &str, text: &str) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

#[test]
fn contract_config_gives_rft_json() {
    let cfg = write_config("contract.toml", CONTRACT);
    let v = json(&heliswim(&[
        "rft",
        "--config",
        cfg.to_str().unwrap(),
        "--json",
    ]));
    let u = v["mean_velocity"].as_array().unwrap();
    let w = v["mean_angular_velocity"].as_array().unwrap();
    assert_eq!(u.len(), 3);
    assert_eq!(w.len(), 3);
    // The contract config is the E. coli minicell preset: same numbers.
    let p = json(&heliswim(&["rft", "--preset", "e-coli-minicell", "--json"]));
    assert_eq!(u[0], p["mean_velocity"][0]);
    let ux = u[0].as_f64().unwrap();
    assert!(ux < 0.0 && ux.abs() > 1e-6 && ux.abs() < 1e-4, "{ux}");
    assert_eq!(v["conventions"]["actuation_frame"], "lab");
}

#[test]
fn calibrate_json_reproduces_observation() {
    let cfg = write_config("contract-cal.toml", CONTRACT);
    let v = json(&heliswim(&[
        "calibrate",
        "--config",
        cfg.to_str().unwrap(),
        "--observed-speed",
        "14e-6",
        "--observed-rotation-hz",
        "31",
        "--json",
    ]));
    assert!(v["upsilon_t_x"].as_f64().unwrap() > 1.0);
    assert!(v["upsilon_r_x"].as_f64().unwrap() > 0.0);
    // The solver stops within its relative tolerance (`--tol`, default
    // 1e-10) of both targets; measured 2e-16 (4 Newton iterations).
    assert!(v["residual"].as_f64().unwrap() < 1e-10);
    assert!((v["speed"].as_f64().unwrap() / 14e-6 - 1.0).abs() < 1e-10);
    assert!((v["rotation_hz"].as_f64().unwrap() / 31.0 - 1.0).abs() < 1e-10);
    // Presets supply their own observations and the paper's factors.
    let v = json(&heliswim(&[
        "calibrate",
        "--preset",
        "v-alginolyticus",
        "--json",
    ]));
    assert!(v["paper_upsilon_t_x"].is_number(), "contract key");
    // Measured 5e-16 of the observed 26 Hz (tolerance 1e-10).
    assert!((v["rotation_hz"].as_f64().unwrap() / 26.0 - 1.0).abs() < 1e-10);
}

#[test]
fn human_output_shows_table_iii() {
    let out = heliswim(&["rft", "--preset", "c-crescentus"]);
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(
        s.contains("Table III") && s.contains("observed") && s.contains("paper's RFT"),
        "{s}"
    );
    assert!(s.contains("actuation frame = lab"));
}

#[test]
fn trajectory_writes_csv_and_plots() {
    let csv_path = tmp("traj.csv");
    let svg = tmp("traj.svg");
    let png = tmp("traj.png");
    let v = json(&heliswim(&[
        "trajectory",
        "--preset",
        "base-case",
        "--periods",
        "2",
        "--samples-per-period",
        "16",
        "--out",
        csv_path.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["samples"], 33);
    let mut rd = csv::Reader::from_path(&csv_path).unwrap();
    assert_eq!(
        rd.headers().unwrap().len(),
        heliswim::output::csv::CSV_HEADER.len()
    );
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 33);
    let t_end: f64 = rows[32][0].parse().unwrap();
    let x_end: f64 = rows[32][1].parse().unwrap();
    assert!(t_end > 0.0 && x_end < 0.0);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("velocity"));
    let out = heliswim(&[
        "trajectory",
        "--preset",
        "e-coli-minicell",
        "--periods",
        "1",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn presets_list_and_show_round_trip() {
    let out = heliswim(&["presets", "list"]);
    let s = String::from_utf8(out.stdout).unwrap();
    for name in [
        "v-alginolyticus",
        "c-crescentus",
        "e-coli-minicell",
        "e-coli-minicell-cfd",
        "base-case",
        "robot-tail-1",
        "robot-tail-4",
    ] {
        assert!(s.contains(name), "{name}");
        // `presets show` prints a valid config that reproduces the preset.
        let shown = heliswim(&["presets", "show", name]);
        let cfg = write_config(
            &format!("{name}.toml"),
            &String::from_utf8(shown.stdout).unwrap(),
        );
        let a = json(&heliswim(&[
            "rft",
            "--config",
            cfg.to_str().unwrap(),
            "--json",
        ]));
        let b = json(&heliswim(&["rft", "--preset", name, "--json"]));
        assert_eq!(a["mean_velocity"], b["mean_velocity"], "{name}");
    }
}

/// Run with a modified contract config; expect failure naming `field`.
fn expect_error(args_before: &[&str], toml: &str, field: &str) {
    let cfg = write_config(
        &format!("bad-{}.toml", field.replace(['.', '[', ']', '-'], "_")),
        toml,
    );
    let mut args: Vec<&str> = args_before.to_vec();
    let c = cfg.to_str().unwrap().to_string();
    args.push("--config");
    args.push(&c);
    let out = heliswim(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{field}: {err}");
    assert!(err.contains(field), "expected `{field}` in: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "one clear message: {err}");
}

#[test]
fn bem_solver_choice_and_its_errors() {
    // `--solver hmatrix` on the base case in its channel (2,916 unknowns)
    // agrees with the dense LU to 1e-3 (measured 3e-5 on V_x);
    // the JSON names the solver.
    let run = |s: &str| {
        json(&heliswim(&[
            "bem",
            "--preset",
            "base-case",
            "--solver",
            s,
            "--json",
        ]))
    };
    let (d, h) = (run("dense"), run("hmatrix"));
    assert_eq!(d["solver"], "dense LU");
    assert_eq!(h["solver"], "H-matrix + GMRES");
    // `auto` at this size is the mixed-precision dense solve: the dense LU's
    // answer to ≲ κ·1e-12 (bar 1e-10; measured 4e-14 on V_x).
    let (a, m) = (run("auto"), run("mixed"));
    for j in [&a, &m] {
        assert_eq!(j["solver"], "single-precision LU + GMRES (mixed)");
        let (x, y) = (
            j["mean_velocity"][0].as_f64().unwrap(),
            d["mean_velocity"][0].as_f64().unwrap(),
        );
        assert!((x / y - 1.0).abs() < 1e-10, "{x} vs {y}");
    }
    assert!(h["fast_solve"]["gmres"]["iterations"].as_u64().unwrap() > 0);
    let v = |j: &serde_json::Value| j["mean_velocity"][0].as_f64().unwrap();
    assert!((v(&h) / v(&d) - 1.0).abs() < 1e-3, "{} vs {}", v(&h), v(&d));
    let out = heliswim(&["bem", "--preset", "base-case", "--solver", "magic"]);
    assert_eq!(out.status.code(), Some(2));
    expect_error(
        &["bem"],
        &format!("{CONTRACT}\n[mesh]\nsolver = \"magic\"\n"),
        "mesh.solver",
    );
}

#[test]
fn bad_input_gives_one_clear_message() {
    let rft = ["rft"];
    let sub = |from: &str, to: &str| -> String {
        assert!(CONTRACT.contains(from), "{from}");
        CONTRACT.replacen(from, to, 1)
    };
    expect_error(
        &rft,
        &sub("diameter = 0.82e-6", "diameter = -0.82e-6"),
        "body.diameter",
    );
    expect_error(&rft, &sub("length = 6.2e-6", "length = 0.0"), "tail.length");
    expect_error(
        &rft,
        &sub("amplitude = 190e-9", "amplitude = nan"),
        "tail.amplitude",
    );
    expect_error(
        &rft,
        &sub("viscosity = 1.0e-3", "viscosity = inf"),
        "fluid.viscosity",
    );
    expect_error(
        &rft,
        &sub("wavelength = 2.3e-6", "wavelength = -inf"),
        "tail.wavelength",
    );
    expect_error(&rft, &sub("ramp = 0.1", "ramp = 1.5"), "tail.ramp");
    expect_error(&rft, &sub("ramp = 0.1", "ramp = -0.1"), "tail.ramp");
    expect_error(
        &rft,
        &sub(
            "handedness = \"left\"",
            "handedness = \"left\"\ncolour = \"red\"",
        ),
        "colour",
    );
    expect_error(&rft, &format!("{CONTRACT}\n[extra]\nx = 1\n"), "extra");
    expect_error(&rft, &sub("shape = \"sphere\"", "shape = \"cube\""), "cube");
    // Self-intersecting tube: a pitch of 20 nm with a 24 nm thick filament.
    expect_error(
        &rft,
        &sub("wavelength = 2.3e-6", "wavelength = 0.02e-6"),
        "tail.radius",
    );
    // Tube through the body.
    expect_error(&rft, &sub("gap = 12e-9", "gap = -0.2e-6"), "tail.gap");
    expect_error(
        &rft,
        &sub("frequency = 78.0", "frequency = 0.0"),
        "actuation.frequency",
    );
    expect_error(&rft, &sub("dofs = \"6\"", "dofs = \"5\""), "model.dofs");
    expect_error(
        &rft,
        &sub("upsilon_t = [1.0, 1.0, 1.0]", "upsilon_t = [0.0, 1.0, 1.0]"),
        "model.upsilon_t[0]",
    );
    expect_error(
        &rft,
        &sub("shape = \"sphere\"", "shape = \"spheroid\"\n")
            .replace("length = 0.82e-6", "length = 0.5e-6"),
        "body.length",
    );
    expect_error(
        &rft,
        &sub("[model]", "[model]\nphase_angle_pi = 1.17"),
        "model.phase_angle_pi",
    );
    expect_error(&["trajectory", "--plot", "x.gif"], CONTRACT, "--plot");
    expect_error(
        &[
            "calibrate",
            "--observed-speed",
            "-1",
            "--observed-rotation-hz",
            "31",
        ],
        CONTRACT,
        "observed-speed",
    );
    expect_error(&["calibrate"], CONTRACT, "--observed-speed");
}

#[test]
fn unknown_preset_and_missing_file() {
    let out = heliswim(&["rft", "--preset", "no-such-bug"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no-such-bug") && err.contains("e-coli-minicell"),
        "{err}"
    );
    let out = heliswim(&["rft", "--config", "/nonexistent/heliswim.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/heliswim.toml"));
    let out = heliswim(&["rft"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--preset"));
}

#[test]
fn dry_run_gives_the_plan_of_the_solve_asked_for() {
    // The one-solve plan and, with --time-stepping, the stepper's own (the
    // one it checks before meshing): the same panels, different memory.
    let one = json(&heliswim(&[
        "bem",
        "--preset",
        "base-case",
        "--dry-run",
        "--json",
    ]));
    let step = json(&heliswim(&[
        "bem",
        "--preset",
        "base-case",
        "--time-stepping",
        "--dry-run",
        "--json",
    ]));
    // 1029 panels: the uniform 972 with the body and the tail graded
    // toward the joint (body 368, tail 461, wall 200).
    assert_eq!(one["unknowns"], 3087);
    assert_eq!(step["unknowns"], 3087);
    assert!(step["solver"].as_str().unwrap().contains("time stepping"));
    let bytes = |v: &serde_json::Value| v["memory_bytes"].as_u64().unwrap();
    assert!(
        bytes(&step) > bytes(&one),
        "{} vs {}",
        bytes(&step),
        bytes(&one)
    );
}

#[test]
fn brownian_json_csv_plot_and_errors() {
    let cfg = format!("units = \"si\"\n{CONTRACT}\n[thermal]\ntemperature = 293.15\n");
    let path = write_config("brownian.toml", &cfg);
    let (csv, png) = (tmp("brownian.csv"), tmp("brownian.png"));
    let j = json(&heliswim(&[
        "brownian",
        "--config",
        path.to_str().unwrap(),
        "--trajectories",
        "12",
        "--samples",
        "10",
        "--duration",
        "2.0",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
        "--json",
    ]));
    for key in [
        "lag",
        "msd",
        "orientation_correlation",
        "translational_diffusion",
        "rotational_diffusion",
        "mean_speed",
        "prediction",
        "dt",
        "steps_per_second",
    ] {
        assert!(j.get(key).is_some(), "missing `{key}`");
    }
    // k_B T at 293.15 K.
    let kt = j["thermal"]["kT"].as_f64().unwrap();
    assert!((kt - 1.380_649e-23 * 293.15).abs() < 1e-30);
    // 12 trajectories × 11 samples + the header.
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 12 * 11);
    assert!(text.starts_with("trajectory,t,x,y,z,qw,qx,qy,qz"));
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    expect_error(
        &["brownian"],
        &format!("{CONTRACT}\n[thermal]\ntemperature = 300.0\nkT = 4e-21\n"),
        "thermal.kT",
    );
    expect_error(
        &["brownian", "--trajectories", "0"],
        &format!("{CONTRACT}\n[thermal]\nkT = 4e-21\n"),
        "trajectories",
    );
    expect_error(&["brownian"], CONTRACT, "thermal");
}

#[test]
fn touching_or_detached_tails_and_ignored_options_are_refused() {
    // Issue #32: gap = 0 (the tail touching the counter-rotating body) and
    // ramp = 0 (the tail's start off the axis) ran without a word;
    // `bem --coefficients` was accepted and ignored.
    let gap0 = CONTRACT.replace("gap = 12e-9", "gap = 0.0");
    expect_error(&["rft"], &gap0, "tail.gap");
    let ramp0 = CONTRACT.replace("ramp = 0.1", "ramp = 0.0");
    expect_error(&["rft"], &ramp0, "tail.ramp");
    expect_error(
        &["bem", "--coefficients", "gray-hancock"],
        CONTRACT,
        "--coefficients",
    );
    expect_error(
        &["resistance", "--coefficients", "gray-hancock"],
        CONTRACT,
        "--coefficients",
    );
    // With RFT the option is the model's and still works.
    let o = heliswim(&[
        "resistance",
        "--model",
        "rft",
        "--coefficients",
        "gray-hancock",
        "--config",
        write_config("gh.toml", CONTRACT).to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn config_messages_name_the_right_table_and_suggest() {
    // Issue #32: `[tial]` was reported "in [body]"; types were Rust words.
    let tial = CONTRACT.replace("[tail]", "[tial]");
    expect_error(&["rft"], &tial, "table `[tial]`");
    let out = heliswim(&[
        "rft",
        "--config",
        write_config("tial.toml", &tial).to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("did you mean `tail`?") && !err.contains("[body]"),
        "{err}"
    );
    let key = CONTRACT.replace("amplitude = 190e-9", "amplitud = 190e-9");
    expect_error(&["rft"], &key, "tail.amplitud");
    let out = heliswim(&[
        "rft",
        "--config",
        write_config("amplitud.toml", &key).to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean `amplitude`?"));
    let ty = CONTRACT.replace("viscosity = 1.0e-3", "viscosity = \"thick\"");
    let out = heliswim(&[
        "rft",
        "--config",
        write_config("thick.toml", &ty).to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`fluid.viscosity`")
            && err.contains("expected a number")
            && !err.contains("f64"),
        "{err}"
    );
}

#[test]
fn headline_shows_speed_rotation_motor_and_power_with_the_frame() {
    // Issue #32: the motor rate in Hz and the power beside the speed, in
    // readable units, and what the actuation frame means, in one place.
    let cfg = write_config("headline.toml", &format!("units = \"si\"\n{CONTRACT}"));
    let out = heliswim(&["rft", "--config", cfg.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("swims"))
        .unwrap();
    assert!(
        line.contains("µm/s body first") && line.contains(" Hz") && line.contains("aW"),
        "{line}"
    );
    assert!(
        text.contains("actuation frame \"lab\": the tail's spin is held at f = 78.00 Hz"),
        "{text}"
    );
    assert!(text.contains("with frame \"body\" instead"), "{text}");
    let j = json(&heliswim(&[
        "rft",
        "--config",
        cfg.to_str().unwrap(),
        "--json",
    ]));
    let (w, hz) = (
        j["motor_rate"].as_f64().unwrap(),
        j["motor_rate_hz"].as_f64().unwrap(),
    );
    assert!((hz - w / (2.0 * std::f64::consts::PI)).abs() < 1e-12 * hz.abs());
    // Under the body frame the motor runs at f exactly.
    let body = j["other_frame"]["motor_rate_hz"].as_f64().unwrap();
    assert!((body - 78.0).abs() < 1e-9, "{body}");
    // `bem` reports the other frame too (it had none).
    let b = json(&heliswim(&[
        "bem",
        "--preset",
        "base-case",
        "--free-space",
        "--mesh",
        "0.75",
        "--json",
    ]));
    assert_eq!(b["other_frame"]["actuation_frame"], "body");
    assert!((b["other_frame"]["motor_rate_hz"].as_f64().unwrap() - 1.0).abs() < 1e-9);
}

#[test]
fn integers_are_numbers_and_a_wrong_type_names_its_own_key() {
    // Issue #32: `tail.length = 8` (an integer) was blamed on the next key.
    let int = CONTRACT.replace("frequency = 78.0", "frequency = 78");
    let a = json(&heliswim(&[
        "rft",
        "--config",
        write_config("int.toml", &int).to_str().unwrap(),
        "--json",
    ]));
    let b = json(&heliswim(&[
        "rft",
        "--config",
        write_config("float.toml", CONTRACT).to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(a["mean_velocity"], b["mean_velocity"]);
    let text = CONTRACT.replace("length = 6.2e-6", "length = \"long\"");
    expect_error(&["rft"], &text, "`tail.length`");
}

#[test]
fn wall_table_commands_refuse_bad_input_in_one_line() {
    let one_line = |args: &[&str], needle: &str| {
        let out = heliswim(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    };
    one_line(
        &[
            "wall-table",
            "build",
            "--preset",
            "base-case-near-wall",
            "--pitch-max",
            "2",
            "--dry-run",
        ],
        "--pitch-max",
    );
    one_line(
        &[
            "wall-table",
            "build",
            "--preset",
            "base-case-near-wall",
            "--heights",
            "3",
            "--dry-run",
        ],
        "--heights",
    );
    one_line(
        &["wall-table", "build", "--preset", "base-case-near-wall"],
        "--out",
    );
    one_line(
        &[
            "wall-table",
            "build",
            "--preset",
            "base-case-near-wall",
            "--shard",
            "2/2",
            "--out",
            "x",
        ],
        "--shard",
    );
    one_line(
        &["wall-orbit", "--preset", "base-case-near-wall"],
        "--table",
    );
    let missing = tmp("missing.npz");
    one_line(
        &[
            "wall-orbit",
            "--preset",
            "base-case-near-wall",
            "--table",
            missing.to_str().unwrap(),
        ],
        "model.table",
    );
    let part = tmp("not-a-part.json");
    std::fs::write(&part, "{}").unwrap();
    one_line(
        &[
            "wall-table",
            "merge",
            part.to_str().unwrap(),
            "--out",
            tmp("m.npz").to_str().unwrap(),
        ],
        "not a wall-table part",
    );
}

#[test]
fn wall_table_dry_run_plans_in_json() {
    let out = heliswim(&[
        "wall-table",
        "build",
        "--preset",
        "base-case-near-wall",
        "--dry-run",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&out);
    // 16 heights × 9 pitches × 16 rolls, of which the admissible pairs are solved.
    assert_eq!(v["grid"]["heights"].as_array().unwrap().len(), 16);
    let adm = v["grid"]["admissible"].as_u64().unwrap();
    assert_eq!(v["node_solves"].as_u64().unwrap(), adm * 16);
    assert_eq!(v["solves"].as_u64().unwrap(), adm * 16 + 24);
    assert_eq!(v["kind"], "plan");
}
