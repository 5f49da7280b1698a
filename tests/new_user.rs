//! Issue #48: what a new user meets (second pass). Each test here failed on
//! main before the fix it names.

use std::path::PathBuf;
use std::process::{Command, Output};

fn heliswim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args)
        .output()
        .expect("runs")
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heliswim-new-user-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Exit code 2 and one message naming `field`.
fn refused(out: &Output, field: &str) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(field), "message should name {field}: {err}");
    err
}

#[test]
fn rft_refuses_the_wall_and_states_the_channel() {
    // Item 1: `rft --preset e-coli-near-wall` printed the free-space speed
    // with no word that [wall] was ignored; `trajectory` the same. The
    // robots' and the base case's [channel] (the paper runs RFT beside its
    // channel CFD) is kept for `bem`, and RFT's reports now say so.
    for cmd in ["rft", "trajectory"] {
        let err = refused(&heliswim(&[cmd, "--preset", "e-coli-near-wall"]), "wall");
        assert!(err.contains("wall-table"), "{err}");
        let o = heliswim(&[cmd, "--preset", "robot-tail-1"]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(
            text.contains(
                "domain: unbounded fluid: RFT has no walls, so the config's [channel] is left out"
            ),
            "{text}"
        );
    }
    let o = heliswim(&["rft", "--preset", "e-coli-minicell", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["conventions"]["domain"], "unbounded fluid");
}

#[test]
fn the_papers_numbers_are_labelled_as_the_papers() {
    // Item 4: `bem --preset base-case` printed "Table VI HI coefficients
    // (for model.kind = …): Υ_T,yz = 0.51, φ = 1.17π" beside its results,
    // as if computed; heliswim's own `hi` gives 0.22 and 1.00π.
    let o = heliswim(&["bem", "--preset", "base-case"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = text
        .lines()
        .find(|l| l.contains("Table VI"))
        .expect("the preset's Table VI line");
    assert!(
        line.starts_with("the paper's Table VI") && line.contains("not computed by this run"),
        "{line}"
    );
    assert!(
        text.contains("domain: channel 10 × 10 (open ends)"),
        "{text}"
    );
}

#[test]
fn a_unit_slip_is_warned_and_no_preset_looks_like_one() {
    // Item 7: a 0.82 m body with a 6 µm tail ran with exit 0 and "swims
    // 41.92 pm/s", without a word.
    for p in heliswim::config::presets::all() {
        assert_eq!(p.config.unit_slip(), None, "{}", p.name);
    }
    let mut c = heliswim::config::presets::get("e-coli-minicell")
        .unwrap()
        .config;
    c.body.length = Some(0.82);
    c.body.diameter = Some(0.82);
    let w = c.unit_slip().expect("a warning");
    assert!(w.contains("tail.radius") && w.contains("0.82"), "{w}");
    let path = tmp("slip.toml");
    std::fs::write(&path, toml::to_string(&c).unwrap()).unwrap();
    let o = heliswim(&["rft", "--config", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && err.starts_with("warning: "), "{err}");
}

#[test]
fn text_tables_carry_readable_units() {
    // Item 7: `trajectory` printed bare SI numbers (-1.488128e-5) where
    // `rft` prints µm/s.
    let o = heliswim(&[
        "trajectory",
        "--preset",
        "e-coli-minicell",
        "--periods",
        "1",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = text
        .lines()
        .find(|l| l.contains("mean velocity (swimmer frame)"))
        .unwrap();
    assert!(v.contains("[µm/s]"), "{v}");
    // The same speed as `rft` to the 4 digits both print (the trajectory's
    // mean over one period of 65 samples against RFT's 64-phase average:
    // equal to ~1e-5 relative for this swimmer).
    assert!(v.contains("-14.88"), "{v}");
    assert!(text.contains("(1 period, "), "{text}");
    assert!(text.contains("final lab position [nm]"), "{text}");
}
