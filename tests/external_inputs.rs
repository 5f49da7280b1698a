//! Bad inputs of the external-load keys and commands: one line naming the
//! field, exit 2; the example configs validate.

use crate::common;

use common::loads::*;
use heliswim::config::Config;
use heliswim::problem::Problem;
use std::f64::consts::PI;

/// Bad inputs: one message naming the field.
#[test]
fn bad_external_inputs_name_their_field() {
    let base = spinning_spheroid(1.0);
    let cases: Vec<(String, &str)> = vec![
        (
            base.replace("strength = 1e-3", "strength = 0.0"),
            "field.strength",
        ),
        (base.replace("frequency = 1\n", "\n"), "field.frequency"),
        (
            base.replace("[magnet]\nmoment = [0.0, 1e-15, 0.0]\n", ""),
            "magnet",
        ),
        (
            base.replace("diameter = 1e-6\n", "diameter = 1e-6\ndensity = 2000.0\n"),
            "body.density",
        ),
        (
            sinking_sphere(1e-6, 2000.0).replace("density = 1000.0\n", ""),
            "fluid.density",
        ),
        (
            base.replace(
                "[magnet]\nmoment = [0.0, 1e-15, 0.0]\n",
                "[magnet]\nmoment = [0.0, 1e-15, 0.0]\npart = \"tail\"\n",
            ),
            "magnet.part",
        ),
        (
            abf(false).replace("[actuation]\nkind = \"magnetic\"\n", ""),
            "actuation",
        ),
        (
            abf(false).replace(
                "kind = \"magnetic\"",
                "kind = \"magnetic\"\nfrequency = 3.0",
            ),
            "actuation.frequency",
        ),
        (
            abf(false).replace(
                "kind = \"magnetic\"",
                "kind = \"motor\"\ntorque_speed = [[10.0, 1.0], [5.0, 0.5]]",
            ),
            "actuation.torque_speed",
        ),
        (
            abf(false).replace(
                "kind = \"rotating\"",
                "kind = \"static\"\ndirection = [1.0, 0.0, 0.0]",
            ),
            "field.frequency",
        ),
    ];
    for (text, field) in cases {
        let c = Config::from_toml(&text, "test").unwrap();
        let e = Problem::from_config(&c, None).unwrap_err().to_string();
        assert!(e.contains(&format!("`{field}`")), "{field}: {e}");
    }
}

/// The CLI: exit 2 with the field named, for the force-free commands given
/// loads, a run without a period, and a bad field table.
#[test]
fn the_cli_refuses_what_it_cannot_do_with_exit_2() {
    let dir = std::env::temp_dir().join(format!("heliswim-external-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sink = dir.join("sink.toml");
    std::fs::write(&sink, sinking_sphere(1e-6, 2650.0)).unwrap();
    let table = dir.join("table.toml");
    let csv = dir.join("b.csv");
    std::fs::write(&csv, "time,Bx,By,Bz\n0,0,1e-3,0\n").unwrap();
    std::fs::write(
        &table,
        spinning_spheroid(1.0).replace(
            "kind = \"rotating\"\nstrength = 1e-3\nfrequency = 1\naxis = [1.0, 0.0, 0.0]",
            &format!("kind = \"table\"\ntable = \"{}\"", csv.display()),
        ),
    )
    .unwrap();
    let run = |args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_heliswim"))
            .args(args)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).to_string(),
        )
    };
    let s = sink.to_str().unwrap();
    let (code, err) = run(&["rft", "--config", s]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("`gravity`"), "{err}");
    let (code, err) = run(&["trajectory", "--config", s]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("`--duration`"), "{err}");
    let (code, err) = run(&[
        "trajectory",
        "--config",
        table.to_str().unwrap(),
        "--duration",
        "1",
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("`field.table`") && err.contains("t,Bx,By,Bz"),
        "{err}"
    );
    // A table sampling the rotating field every 1/2000 s turns the
    // spheroid as the rotating field does: linear interpolation shortens
    // B by at most (ω Δt)²/8 = 1.2e-6 between rows, so the mean spin over
    // the run (both on the same 1000 samples) agrees to 1e-4.
    let mut rows = String::from("t,Bx,By,Bz\n");
    for i in 0..=2000 {
        let t = i as f64 / 2000.0;
        let w = 2.0 * PI * t;
        rows.push_str(&format!("{t},0,{},{}\n", 1e-3 * w.cos(), 1e-3 * w.sin()));
    }
    std::fs::write(&csv, rows).unwrap();
    let rotating = dir.join("rotating.toml");
    std::fs::write(&rotating, spinning_spheroid(1.0)).unwrap();
    let spin = |path: &std::path::Path| -> f64 {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_heliswim"))
            .args([
                "trajectory",
                "--config",
                path.to_str().unwrap(),
                "--duration",
                "1",
                "--samples",
                "1000",
                "--json",
            ])
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["mean_angular_velocity"][0].as_f64().unwrap()
    };
    let (a, b) = (spin(&table), spin(&rotating));
    assert!(((a - b) / b).abs() < 1e-4, "table {a} vs rotating {b}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The example configs the README runs load and validate.
#[test]
fn the_example_configs_validate() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/configs");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let c = Config::from_file(&path).unwrap();
            heliswim::app::problem_with_loads(&c)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    // sphere-sinking.toml (magnetic-helix.toml became a preset).
    assert!(n >= 1);
}
