//! Resumable sweeps: a sweep stopped midway and restarted gives identical
//! results; torn journal lines and foreign journals are handled.

use std::path::PathBuf;
use std::process::Command;

fn heliswim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args)
        .output()
        .unwrap()
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("heliswim-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const VARY: [&str; 4] = [
    "--vary",
    "tail.wavelength=1.5e-6:3e-6:4",
    "--vary",
    "tail.amplitude=0.1e-6,0.15e-6,0.2e-6",
];

fn sweep(out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "sweep",
        "--preset",
        "e-coli-minicell",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(&VARY);
    args.extend_from_slice(extra);
    heliswim(&args)
}

#[test]
fn interrupted_sweep_resumes_to_identical_results() {
    let d = dir();
    let fresh = d.join("fresh.csv");
    assert!(sweep(&fresh, &[]).status.success());
    let resumed = d.join("resumed.csv");
    let o = sweep(&resumed, &["--max-cases", "5"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("paused: 5/12"));
    assert!(!resumed.exists(), "no table before the sweep completes");
    // Simulate a kill in the middle of writing a line: a torn last line.
    let journal = d.join("resumed.csv.journal.jsonl");
    let mut j = std::fs::read_to_string(&journal).unwrap();
    let lines_before = j.lines().count();
    j.push_str("{\"index\": 7, \"values\": [2.5e-6");
    std::fs::write(&journal, j).unwrap();
    assert!(sweep(&resumed, &[]).status.success());
    let a = std::fs::read_to_string(&fresh).unwrap();
    let b = std::fs::read_to_string(&resumed).unwrap();
    assert_eq!(a, b, "identical tables");
    assert_eq!(a.lines().count(), 13);
    // No case computed twice: 1 signature line + 12 cases + the torn fragment.
    let lines: Vec<String> = std::fs::read_to_string(&journal)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let valid = lines
        .iter()
        .filter(|l| {
            serde_json::from_str::<serde_json::Value>(l)
                .map(|v| v["index"].is_u64())
                .unwrap_or(false)
        })
        .count();
    assert_eq!(valid, 12);
    assert!(lines_before == 6);
    // A journal of another sweep is refused.
    let o = heliswim(&[
        "sweep",
        "--preset",
        "c-crescentus",
        "--out",
        resumed.to_str().unwrap(),
        "--vary",
        "tail.wavelength=1e-6:2e-6:2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different sweep"));
}

#[test]
fn bad_sweep_axes_are_clear_errors() {
    let d = dir();
    let out = d.join("bad.csv");
    // An impossible value (ramp 1.5 > 1) is not the sweep's error but its
    // case's: a failed row naming the key (issue #32), exit 0.
    let o = heliswim(&[
        "sweep",
        "--preset",
        "e-coli-minicell",
        "--out",
        out.to_str().unwrap(),
        "--vary",
        "tail.ramp=0.5:1.5:3",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("1 failed"));
    let table = std::fs::read_to_string(&out).unwrap();
    let failed: Vec<&str> = table.lines().filter(|l| l.contains(",failed,")).collect();
    assert_eq!(failed.len(), 1, "{table}");
    assert!(
        failed[0].starts_with("2,1.5,") && failed[0].contains("tail.ramp"),
        "{table}"
    );
    let _ = std::fs::remove_file(&out);
    let mut journal = out.clone().into_os_string();
    journal.push(".journal.jsonl");
    let _ = std::fs::remove_file(journal);
    for (vary, field) in [
        ("tail.wavelenth=1:2:3", "wavelenth"),
        ("tail.length=1:2:x", "--vary"),
    ] {
        let o = heliswim(&[
            "sweep",
            "--preset",
            "e-coli-minicell",
            "--out",
            out.to_str().unwrap(),
            "--vary",
            vary,
        ]);
        assert_eq!(o.status.code(), Some(2), "{vary}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(field),
            "{vary}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): heavy boundary-integral work"]
fn sweep_killed_with_sigkill_resumes_to_identical_results() {
    // A real kill: a boundary-integral sweep (about 0.3 s per case) is killed
    // once its journal holds two cases, then restarted.
    let d = dir();
    let args = |out: &std::path::Path| -> Vec<String> {
        [
            "sweep",
            "--preset",
            "base-case",
            "--model",
            "bem",
            "--vary",
            "tail.amplitude=0.06:0.14:6",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([out.to_str().unwrap().to_string()])
        .collect()
    };
    let killed = d.join("killed.csv");
    let journal = d.join("killed.csv.journal.jsonl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args(&killed))
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    loop {
        let n = std::fs::read_to_string(&journal)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if n >= 3 || start.elapsed().as_secs() > 120 {
            break;
        }
        if let Ok(Some(_)) = child.try_wait() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // The kill must land while the sweep runs: it had not finished by
    // itself, SIGKILL ended it, and its journal holds some of the 6 cases
    // but not all (its first line is the sweep's header), with no table.
    let finished_alone = child.try_wait().unwrap().is_some();
    assert!(!finished_alone, "the sweep ended before the kill");
    child.kill().unwrap();
    let status = child.wait().unwrap();
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(status.signal(), Some(9), "{status:?}");
    let journaled = std::fs::read_to_string(&journal).unwrap().lines().count() - 1;
    assert!(
        (1..6).contains(&journaled),
        "{journaled} cases journaled at the kill"
    );
    assert!(!killed.exists(), "a killed sweep wrote its table");
    let o = Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args(&killed))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fresh = d.join("fresh-bem.csv");
    assert!(
        Command::new(env!("CARGO_BIN_EXE_heliswim"))
            .args(args(&fresh))
            .output()
            .unwrap()
            .status
            .success()
    );
    assert_eq!(
        std::fs::read_to_string(&killed).unwrap(),
        std::fs::read_to_string(&fresh).unwrap()
    );
}

fn shard_sweep(out: &std::path::Path, shard: &str) -> std::process::Output {
    sweep(out, &["--shard", shard])
}

#[test]
fn four_shards_merge_to_the_one_machine_table_byte_for_byte() {
    let d = dir().join("shards");
    std::fs::create_dir_all(&d).unwrap();
    let whole = d.join("whole.csv");
    assert!(sweep(&whole, &[]).status.success());
    let parts: Vec<PathBuf> = (0..4).map(|k| d.join(format!("part-{k}.csv"))).collect();
    for (k, p) in parts.iter().enumerate() {
        let o = shard_sweep(p, &format!("{k}/4"));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        // Each part holds its own cases only (12 cases: 3 per shard) and its header line.
        let text = std::fs::read_to_string(p).unwrap();
        assert!(text.starts_with(&format!("# heliswim sweep part {k}/4; fingerprint ")));
        assert_eq!(text.lines().count(), 1 + 1 + 3);
    }
    let merged = d.join("merged.csv");
    let mut args = vec!["sweep", "merge"];
    let names: Vec<String> = parts
        .iter()
        .rev()
        .map(|p| p.to_str().unwrap().to_string())
        .collect();
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = heliswim(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(&whole).unwrap(),
        std::fs::read(&merged).unwrap(),
        "merged table differs from the one-machine table"
    );
    // Two of four parts: refused, naming the missing cases and shards.
    let o = heliswim(&[
        "sweep",
        "merge",
        parts[0].to_str().unwrap(),
        parts[2].to_str().unwrap(),
        "--out",
        d.join("half.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("6 of 12 cases missing: 1, 3, 5, 7, 9, 11 (shards 1, 3 of 4)"),
        "{e}"
    );
    // The same part twice: duplicated cases, named.
    let o = heliswim(&[
        "sweep",
        "merge",
        parts[0].to_str().unwrap(),
        parts[0].to_str().unwrap(),
        "--out",
        d.join("dup.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("case 0 is also in"));
    // A part of another sweep (other preset): refused by its fingerprint.
    let foreign = d.join("foreign.csv");
    let o = heliswim(&[
        "sweep",
        "--preset",
        "c-crescentus",
        "--out",
        foreign.to_str().unwrap(),
        "--vary",
        VARY[1],
        "--vary",
        VARY[3],
        "--shard",
        "1/4",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = heliswim(&[
        "sweep",
        "merge",
        parts[0].to_str().unwrap(),
        foreign.to_str().unwrap(),
        parts[2].to_str().unwrap(),
        parts[3].to_str().unwrap(),
        "--out",
        d.join("mixed.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different sweep"));
    // Bad shard specifications.
    for bad in ["4/4", "1/0", "x/2", "3"] {
        let o = shard_sweep(&d.join("bad.csv"), bad);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--shard"));
    }
}

#[test]
fn failed_cases_are_recorded_and_survive_shards_and_merge() {
    use heliswim::analysis::sweep::{
        Axis, Shard, fingerprint, merge, run, write_part, write_table,
    };
    use heliswim::error::Error;
    let d = dir().join("failures");
    std::fs::create_dir_all(&d).unwrap();
    let base = heliswim::config::presets::get("e-coli-minicell")
        .unwrap()
        .config;
    let axes = vec![Axis::parse("tail.amplitude=1e-7,1.5e-7,2e-7,2.5e-7,3e-7").unwrap()];
    // A computation that fails for one case, with a message holding a comma.
    let compute = |c: &heliswim::config::Config| -> heliswim::Result<serde_json::Value> {
        if c.tail().unwrap().amplitude == 2e-7 {
            return Err(Error::Singular("no unique solution, by design".into()));
        }
        Ok(serde_json::json!({"amplitude_twice": 2.0 * c.tail().unwrap().amplitude}))
    };
    let tick = || Ok(());
    let sig = "test-failures";
    let journal = d.join("whole.journal");
    let all = run(
        &base,
        &axes,
        sig,
        Some(&journal),
        None,
        None,
        &compute,
        &tick,
    )
    .unwrap();
    assert_eq!(all.len(), 5);
    assert_eq!(
        all[&2].as_ref().unwrap_err(),
        "singular system: no unique solution, by design"
    );
    // Resumed from the journal, the failure is still there (not recomputed, not lost).
    let again = run(
        &base,
        &axes,
        sig,
        Some(&journal),
        None,
        None,
        &|_| unreachable!(),
        &tick,
    )
    .unwrap();
    assert_eq!(again, all);
    let whole = d.join("whole.csv");
    write_table(&whole, &axes, &all).unwrap();
    let text = std::fs::read_to_string(&whole).unwrap();
    assert!(
        text.contains("2,0.0000002,,failed,\"singular system: no unique solution, by design\"\n"),
        "{text}"
    );
    let mut parts = Vec::new();
    for k in 0..2 {
        let shard = Shard::new(k, 2).unwrap();
        let r = run(&base, &axes, sig, None, Some(shard), None, &compute, &tick).unwrap();
        let p = d.join(format!("part-{k}.csv"));
        write_part(&p, &axes, &r, shard, &fingerprint(sig)).unwrap();
        parts.push(p);
    }
    let merged = d.join("merged.csv");
    let s = merge(&parts, &merged).unwrap();
    assert_eq!((s.cases, s.failed), (5, 1));
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), text);
    // An interruption is not a failure: it stops the run.
    let stop = |_: &heliswim::config::Config| -> heliswim::Result<serde_json::Value> {
        Err(Error::Cancelled)
    };
    assert!(matches!(
        run(&base, &axes, sig, None, None, None, &stop, &tick),
        Err(Error::Cancelled)
    ));
}

#[test]
fn slurm_script_is_valid_bash() {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/slurm/sweep.sbatch");
    let o = Command::new("bash").args(["-n", script]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(script).unwrap();
    assert!(text.contains("#SBATCH --array=0-7") && text.contains("--shard \"$K/$N\""));
    assert!(text.contains("heliswim sweep merge"));
}

#[test]
fn an_impossible_case_is_a_failed_row_and_the_sweep_goes_on() {
    // Issue #32: a negative amplitude among good ones (the whole grid used
    // to be refused). Its row names the key; the others are computed; a
    // misspelled key is still the whole sweep's error.
    use heliswim::analysis::sweep::Axis;
    let base = heliswim::config::presets::get("e-coli-minicell")
        .unwrap()
        .config;
    let req = heliswim::app::sweep::SweepRequest {
        axes: vec![Axis::parse("tail.amplitude=1e-7,-1e-7,2e-7").unwrap()],
        ..Default::default()
    };
    let r = heliswim::app::sweep::sweep(&base, &req, &heliswim::app::Silent).unwrap();
    assert_eq!(r.status, ["ok", "failed", "ok"]);
    assert!(r.errors[1].contains("tail.amplitude"), "{}", r.errors[1]);
    assert_eq!(r.failed, 1);
    let u = &r
        .columns
        .iter()
        .find(|(n, _)| n == "mean_velocity_x")
        .unwrap()
        .1;
    assert!(u[0] < 0.0 && u[1].is_nan() && u[2] < 0.0, "{u:?}");
    let bad = heliswim::app::sweep::SweepRequest {
        axes: vec![Axis::parse("tail.amplitud=1e-7").unwrap()],
        ..Default::default()
    };
    let e = heliswim::app::sweep::sweep(&base, &bad, &heliswim::app::Silent).unwrap_err();
    assert!(e.to_string().contains("amplitud"), "{e}");
}

/// Two calls at once do not change each other's dense parallelism: a
/// sweep's cases run their linear algebra sequentially on their worker
/// threads, while a call beside it (another thread, as a second Python
/// call with the GIL released) keeps the pool's width, during the sweep and
/// after it, and faer's process-wide setting is never touched. The old
/// toggle (`faer::set_global_parallelism(Seq)` for the sweep's duration)
/// fails this test.
#[test]
fn a_sweep_beside_another_call_leaves_its_parallelism_alone() {
    use heliswim::parallel::dense_threads;
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    // The process's pool (the one a Python call or the CLI runs in).
    let width = dense_threads();
    let sweeping = AtomicBool::new(true);
    let inside_max = AtomicUsize::new(0);
    let beside_min = AtomicUsize::new(usize::MAX);
    let beside_seen = AtomicUsize::new(0);
    let global_moved = AtomicBool::new(false);
    let global_before = faer::get_global_parallelism();
    std::thread::scope(|s| {
        s.spawn(|| {
            let compute = |_i: usize| {
                inside_max.fetch_max(dense_threads(), Ordering::SeqCst);
                // Long enough for the other call to look meanwhile.
                std::thread::sleep(std::time::Duration::from_millis(20));
                Ok(serde_json::json!(null))
            };
            let r = heliswim::analysis::sweep::run_indexed(
                16,
                "concurrency",
                None,
                None,
                None,
                &compute,
                &|i| serde_json::json!(i),
                &|| Ok(()),
            );
            sweeping.store(false, Ordering::SeqCst);
            assert_eq!(r.unwrap().len(), 16);
        });
        // A plain thread, not a pool worker: a worker looping here could be
        // handed the sweep's own tasks' wait and deadlock.
        s.spawn(|| {
            while sweeping.load(Ordering::SeqCst) {
                beside_min.fetch_min(dense_threads(), Ordering::SeqCst);
                beside_seen.fetch_add(1, Ordering::SeqCst);
                if faer::get_global_parallelism() != global_before {
                    global_moved.store(true, Ordering::SeqCst);
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        });
    });
    assert_eq!(
        inside_max.load(Ordering::SeqCst),
        1,
        "cases run sequential algebra"
    );
    assert!(beside_seen.load(Ordering::SeqCst) > 0);
    assert_eq!(
        beside_min.load(Ordering::SeqCst),
        width,
        "the call beside kept the pool's width"
    );
    assert_eq!(dense_threads(), width, "and after");
    assert!(
        !global_moved.load(Ordering::SeqCst),
        "faer's global setting untouched"
    );
    assert_eq!(faer::get_global_parallelism(), global_before);
}
