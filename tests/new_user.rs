//! Issue #48: what a new user meets (second pass). Each test here failed on
//! main before the fix it names.

use std::path::PathBuf;
use std::process::{Command, Output};

use crate::common;
use common::cli::heliswim;

fn tmp(name: &str) -> PathBuf {
    common::cli::scratch("new-user", name)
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
    // The sections a run leaves out are stated: the preset's [thermal]
    // (for `brownian`) in a deterministic RFT run.
    let unused = v["conventions"]["unused"].as_array().unwrap();
    assert!(
        unused.len() == 1 && unused[0].as_str().unwrap().starts_with("[thermal]"),
        "{unused:?}"
    );
    let o = heliswim(&["rft", "--preset", "e-coli-minicell"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("not used by this run: [thermal]"));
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

#[test]
fn a_range_gives_the_values_a_user_would_type() {
    // Item 8: a sweep's CSV had 0.17500000000000004 where 0.175 was meant.
    let a = heliswim::analysis::sweep::Axis::parse("tail.amplitude=0.1:0.25:7").unwrap();
    assert_eq!(a.values, [0.1, 0.125, 0.15, 0.175, 0.2, 0.225, 0.25]);
    let a = heliswim::analysis::sweep::Axis::parse("x=0:1:4").unwrap();
    // Thirds keep 12 significant digits (within 5e-13 of the exact grid).
    for (i, v) in a.values.iter().enumerate() {
        assert!((v - i as f64 / 3.0).abs() < 5e-13, "{v}");
    }
}

#[test]
fn a_negative_number_reaches_the_check_that_names_it() {
    // Item 8: `--mesh -1` gave "unexpected argument '-1'".
    let err = refused(
        &heliswim(&["bem", "--preset", "base-case", "--mesh", "-1"]),
        "mesh",
    );
    assert!(err.contains("must be positive"), "{err}");
}

#[test]
fn a_flow_dry_run_checks_the_request_before_saying_it_fits() {
    // Item 8: `flow --dry-run --resolution 100000` said "fits", the run refused.
    let args = [
        "flow",
        "--preset",
        "base-case",
        "--plane",
        "xz",
        "--dry-run",
    ];
    let mut bad = args.to_vec();
    bad.extend(["--resolution", "100000"]);
    refused(&heliswim(&bad), "--resolution");
    let o = heliswim(&args);
    assert!(String::from_utf8_lossy(&o.stdout).contains("fits"));
}

#[test]
fn outputs_are_checked_before_the_work_naming_the_path() {
    // Item 3: `flow` and `step-out` into a missing (or read-only) folder
    // computed first, then failed naming no path; results lost.
    let missing = tmp("no-such-folder").join("f.png");
    let m = missing.to_str().unwrap();
    for args in [
        vec![
            "flow",
            "--preset",
            "base-case",
            "--plane",
            "xz",
            "--plot",
            m,
        ],
        vec!["trajectory", "--preset", "e-coli-minicell", "--out", m],
        vec!["bem", "--preset", "base-case", "--out", m],
        vec!["step-out", "--preset", "magnetic-helix", "--plot", m],
    ] {
        let err = refused(&heliswim(&args), "no-such-folder");
        assert!(err.contains("does not exist"), "{err}");
    }
    // A probe leaves no file behind.
    let ok = tmp("probe.svg");
    let _ = std::fs::remove_file(&ok);
    heliswim::output::check_writable(&ok, "--plot").unwrap();
    assert!(!ok.exists());
}

#[test]
fn threads_are_a_flag() {
    // Item 8: only an undocumented RAYON_NUM_THREADS set the thread count.
    let o = heliswim(&[
        "brownian",
        "--preset",
        "e-coli-minicell",
        "--trajectories",
        "20",
        "--threads",
        "1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["threads"], 1);
    refused(
        &heliswim(&["rft", "--preset", "base-case", "--threads", "0"]),
        "--threads",
    );
}

#[test]
fn a_sweep_holds_its_journal_and_says_what_ctrl_c_kept() {
    // Item 8: two sweeps on one --out both computed everything (no lock);
    // Ctrl-C said nothing of the cases saved; a resumed run did not say how
    // many came from the journal.
    let out = tmp("locked.csv");
    let journal = tmp("locked.csv.journal.jsonl");
    let _ = std::fs::remove_file(&journal);
    // Boundary-integral cases on a coarse mesh: long enough to interrupt
    // (an RFT case takes microseconds), short enough for the fast tier.
    let mut c = heliswim::config::presets::get("e-coli-minicell")
        .unwrap()
        .config;
    c.mesh = Some(heliswim::config::MeshOptions {
        // ~3 s a case with sequential algebra (tail_around × refine ≥ 6): 40 cases outlast the
        // checks below by far.
        refine: 0.8,
        ..Default::default()
    });
    let cfg = tmp("locked.toml");
    std::fs::write(&cfg, toml::to_string(&c).unwrap()).unwrap();
    let args = [
        "sweep",
        "--config",
        cfg.to_str().unwrap(),
        "--vary",
        "tail.amplitude=1e-7:2e-7:40",
        "--model",
        "bem",
        "--out",
        out.to_str().unwrap(),
    ];
    let child = Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first case in the journal (a line after the header).
    let start = std::time::Instant::now();
    while std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count()) < 2 {
        assert!(start.elapsed().as_secs() < 300, "no case journaled");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let err = refused(&heliswim(&args), "--out");
    assert!(err.contains("another run is writing the journal"), "{err}");
    // SAFETY: signalling our own child process.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    let line = err
        .split(['\n', '\r'])
        .find(|l| l.starts_with("sweep interrupted: "))
        .unwrap_or_else(|| panic!("{err}"));
    let kept: usize = line["sweep interrupted: ".len()..]
        .split('/')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(kept >= 1 && line.contains("/40 cases saved in"), "{line}");
    let mut more = args.to_vec();
    more.extend(["--max-cases", "1"]);
    let o = heliswim(&more);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains(&format!(
            "({kept} from the journal of an earlier run, 1 computed now)"
        )),
        "{text}"
    );
}

#[test]
fn the_step_out_plot_marks_the_step_out_and_a_reference_stays_visible() {
    // Item 8: the step-out plot had no marker at the step-out frequency;
    // in the report's Fig. 7 the boundary-integral curve hid under the
    // improved one (the same numbers, drawn on top).
    let svg = tmp("step-out.svg");
    let o = heliswim(&[
        "step-out",
        "--preset",
        "magnetic-helix",
        "--points",
        "6",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(
        text.matches("\nstep-out\n").count(),
        3,
        "one marker per panel"
    );
    use heliswim::output::plot::{axis, plot_grid};
    use heliswim::output::units::{Quantity, System};
    let curve: Vec<(f64, f64)> = (0..64).map(|k| (k as f64, (k as f64).sin())).collect();
    let fig = tmp("overlap.svg");
    plot_grid(
        &fig,
        "two equal curves",
        System::Unstated,
        &[(
            "overlap",
            axis("t", Quantity::Time),
            axis("F", Quantity::Force),
            vec![("reference", curve.clone()), ("model", curve)],
        )],
    )
    .unwrap();
    let text = std::fs::read_to_string(&fig).unwrap();
    assert_eq!(
        text.matches("<circle").count(),
        32,
        "the reference's markers"
    );
}

#[test]
fn the_text_points_at_pages_that_exist() {
    // Item 6: `rft` referred to a README section "Reproducing Table III"
    // that no longer existed. Every "docs/…md, 'Section'" a report names is
    // a page with that heading.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = heliswim(&["rft", "--preset", "e-coli-minicell"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("README"), "{text}");
    let mut seen = 0;
    for part in text.split("docs/").skip(1) {
        let (page, rest) = part.split_once(".md").unwrap();
        let heading = rest.split('\'').nth(1).unwrap();
        let body = std::fs::read_to_string(root.join(format!("docs/{page}.md"))).unwrap();
        assert!(
            body.lines()
                .any(|l| l.starts_with('#') && l.ends_with(heading)),
            "docs/{page}.md has no heading {heading}"
        );
        seen += 1;
    }
    assert!(seen >= 1, "{text}");
}

// Issue #47: a uniform helix and the keys a message names.

/// The base case with a slender uniform tail (`ramp = 0`: the Rodenborn et
/// al. 2013 geometry), in free space.
fn uniform_helix() -> heliswim::config::Config {
    let mut c = heliswim::config::presets::get("base-case").unwrap().config;
    c.channel = None;
    let t = c.tail.as_mut().unwrap();
    (t.amplitude, t.wavelength, t.length, t.radius) = (0.2, 1.0, 2.0, 0.01);
    t.ramp = 0.0;
    t.gap = Some(0.05);
    c
}

#[test]
fn a_uniform_helix_alone_runs_and_a_motor_driven_one_is_refused() {
    use heliswim::problem::{Attachment, Problem};
    let c = uniform_helix();
    let path = tmp("uniform.toml");
    std::fs::write(&path, toml::to_string(&c).unwrap()).unwrap();
    let cfg = path.to_str().unwrap();
    // Alone in the fluid: runs. Its resistance against slender-body theory
    // for the same helix (r_t/λ = 0.01, two turns), SBT − BEM measured:
    // drag +0.9 %, thrust coupling +2.6 %, axial torque −1.2 % (SBT omits
    // the filament's spin torque), lateral +0.4 % and +0.3 %; four turns
    // (tests/bem.rs) gave +0.8, +1.7, −1.1, +0.2 %: the ends weigh more on
    // two. The 3 % bar is the one of tests/bem.rs (deterministic numbers).
    let o = heliswim(&[
        "resistance",
        "--config",
        cfg,
        "--part",
        "tail",
        "--model",
        "bem",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let r = &j["matrix"];
    let bem = |i: usize, k: usize| r[i][k].as_f64().unwrap();
    let tail = Problem::from_config_with(&c, None, Attachment::None)
        .unwrap()
        .swimmer
        .tail
        .clone()
        .expect("a tail");
    let sbt = heliswim::hydro::sbt::tail_resistance_sbt(&tail, c.fluid.viscosity, 200).unwrap();
    for (i, k) in [(0, 0), (0, 3), (3, 3), (1, 1), (2, 2)] {
        let rel = (sbt[(i, k)] - bem(i, k)).abs() / bem(i, k).abs();
        assert!(
            rel < 0.03,
            "R[{i}{k}]: SBT {} vs BEM {}",
            sbt[(i, k)],
            bem(i, k)
        );
    }
    // The whole swimmer, its tail turned by the motor on the axis: refused,
    // naming the ramp.
    let o = heliswim(&["resistance", "--config", cfg, "--model", "bem"]);
    let err = refused(&o, "tail.ramp");
    assert!(err.contains("motor"), "{err}");
    // A magnetic swimmer (body and tail rigidly joined): runs.
    let mut m = heliswim::config::presets::get("magnetic-helix")
        .unwrap()
        .config;
    m.tail.as_mut().unwrap().ramp = 0.0;
    let path = tmp("uniform-magnetic.toml");
    std::fs::write(&path, toml::to_string(&m).unwrap()).unwrap();
    let o = heliswim(&["resistance", "--config", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_changed_key_is_the_key_the_message_names() {
    // `tail.length = 8` typed in an SI config (metres meant as mm, say): the
    // unit warning names it, and so does the channel that no longer holds
    // the swimmer (beside the channel's own key).
    let mut c = heliswim::config::presets::get("robot-tail-1")
        .unwrap()
        .config;
    c.tail.as_mut().unwrap().length = 8.0;
    let w = c.unit_slip().expect("a warning");
    assert!(w.contains("`tail.length` = 8"), "{w}");
    let path = tmp("length8.toml");
    std::fs::write(&path, toml::to_string(&c).unwrap()).unwrap();
    let o = heliswim(&["bem", "--config", path.to_str().unwrap()]);
    let err = refused(&o, "channel.length");
    assert!(err.contains("tail.length"), "{err}");
}

#[test]
fn validate_refuses_a_mesh_its_tables_would_ignore() {
    // `validate --mesh` scales the validation cases' meshes; the other
    // tables choose their own meshes, so a `--mesh` there was silently
    // ignored. Now it is refused by name (exit 2), as is `--quick` on the
    // refinement study (it has no quick form).
    for table in [
        "--refinement",
        "--error-bars",
        "--close-approach",
        "--robots",
    ] {
        let err = refused(&heliswim(&["validate", table, "--mesh", "2"]), "--mesh");
        assert!(err.contains(table), "{err}");
    }
    refused(
        &heliswim(&["validate", "--refinement", "--quick"]),
        "--quick",
    );
}
