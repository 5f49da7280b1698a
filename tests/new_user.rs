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
            text.contains("domain: unbounded fluid: RFT has no walls, so the config's [channel] is left out"),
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
    assert!(text.contains("domain: channel 10 × 10 (open ends)"), "{text}");
}
