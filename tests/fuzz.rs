//! Fuzzing every input path. TOML configs generated and mutated (wrong
//! types, missing keys, extreme and non-finite numbers, unknown tables,
//! garbage, truncation) through parse → validation → resource plan → a
//! cheap RFT solve, and through the boundary-integral model on coarse
//! meshes; `flow --points` files; damaged `sweep merge` parts and sweep
//! journals; HI surrogate tables. Nothing may panic; every failure must be
//! an error with a message, every answer finite. (Python dict inputs are
//! fuzzed in `python/tests/test_fuzz.py`.)
//!
//! CI runs a bounded slice (`HELISWIM_FUZZ_CASES`, default 400 cases of the
//! cheap targets and proportionally fewer of the costly ones, seconds); the
//! long run is on demand:
//! `HELISWIM_FUZZ_CASES=20000 cargo test --release --test suite fuzz:: -- --nocapture`
//! (seed `HELISWIM_FUZZ_SEED`, default 20261214).

use heliswim::app::{self, Overrides, Silent, Source};
use heliswim::config::Config;
use proptest::prelude::*;
use proptest::test_runner::{
    Config as RunnerConfig, FileFailurePersistence, RngAlgorithm, TestRng, TestRunner,
};

/// A value of any TOML type, biased to the troublesome ones.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0.0".to_string()),
        Just("-0.0".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e-320".to_string()),
        Just("9223372036854775807".to_string()),
        Just("-1".to_string()),
        Just("true".to_string()),
        Just("\"left\"".to_string()),
        Just("\"\"".to_string()),
        Just("[]".to_string()),
        Just("[1.0, 2.0]".to_string()),
        Just("{ a = 1 }".to_string()),
        (-1e3f64..1e3).prop_map(|x| format!("{x:?}")),
        (-30i32..30).prop_map(|e| format!("{}e{e}", 1.0 + (e as f64).abs() / 7.0)),
        "[a-z0-9 ,.:-]{0,12}".prop_map(|s| format!("\"{s}\"")),
    ]
}

/// One mutation of a config's TOML text.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the value on line `line` (mod the line count).
    Replace(usize, String),
    /// Delete line `line`.
    Delete(usize),
    /// Add `key = value` after line `line`.
    Insert(usize, String, String),
    /// Add an unknown table.
    Table(String),
    /// Cut the text at a fraction of its length.
    Truncate(f64),
    /// Replace everything with garbage.
    Garbage(String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<usize>(), value()).prop_map(|(l, v)| Mutation::Replace(l, v)),
        2 => any::<usize>().prop_map(Mutation::Delete),
        2 => (any::<usize>(), "[a-z_]{1,10}", value()).prop_map(|(l, k, v)| Mutation::Insert(l, k, v)),
        1 => "[a-z_.]{1,10}".prop_map(Mutation::Table),
        1 => (0.0f64..1.0).prop_map(Mutation::Truncate),
        1 => "(?s).{0,80}".prop_map(Mutation::Garbage),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let n = lines.len();
    match m {
        Mutation::Replace(l, v) => {
            let i = l % n;
            if let Some((k, _)) = lines[i].split_once('=') {
                lines[i] = format!("{k}= {v}");
            }
        }
        Mutation::Delete(l) => {
            lines.remove(l % n);
        }

        Mutation::Insert(l, k, v) => lines.insert(l % n + 1, format!("{k} = {v}")),
        Mutation::Table(t) => lines.push(format!("[{t}]\nx = 1")),
        Mutation::Truncate(f) => {
            let s = lines.join("\n");
            let mut cut = (s.len() as f64 * f) as usize;
            while !s.is_char_boundary(cut) {
                cut -= 1;
            }
            return s[..cut].to_string();
        }
        Mutation::Garbage(g) => return g.clone(),
    }
    lines.join("\n")
}

/// Parse, validate, plan and (cheaply) solve: returns whether it got as far
/// as a finite answer; must never panic.
fn exercise(text: &str) -> bool {
    let Ok(config) = Config::from_toml(text, "fuzz") else {
        return false;
    };
    let Ok(problem) = app::problem(&config) else {
        return false;
    };
    // The resource plan works from counts alone (any mesh options).
    let _ = heliswim::hydro::bem::swimmer::plan(
        &problem.swimmer,
        &problem.mesh,
        problem.channel.as_ref(),
    );
    // A capsule's RFT needs a boundary-integral solve (seconds): plan only.
    if matches!(
        problem.swimmer.body,
        heliswim::geometry::Body::Capsule { .. }
    ) {
        return true;
    }
    let input = app::load(
        &Source::Config(Box::new(config), "fuzz".into()),
        &Overrides::default(),
    )
    .unwrap();
    match app::rft::rft(&input, &app::rft::RftRequest { phases: 16 }, &Silent) {
        Ok(r) => {
            assert!(
                r.mean_velocity.iter().all(|v| v.is_finite()),
                "non-finite result reported: {text}"
            );
            true
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            false
        }
    }
}

#[test]
fn mutated_configs_never_panic() {
    let cases: u32 = std::env::var("HELISWIM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(400);
    let presets: Vec<String> = heliswim::config::presets::all()
        .iter()
        .map(|p| p.config.to_toml())
        .collect();
    // A fixed seed by default (reproducible CI); HELISWIM_FUZZ_SEED picks another.
    let seed: u64 = std::env::var("HELISWIM_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20261214);
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        RunnerConfig {
            cases,
            failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
            ..RunnerConfig::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &key),
    );
    let solved = std::sync::atomic::AtomicUsize::new(0);
    let strategy = (
        0..presets.len(),
        proptest::collection::vec(mutation(), 1..4),
    );
    runner
        .run(&strategy, |(p, muts)| {
            let mut text = presets[p].clone();
            for m in &muts {
                text = apply(&text, m);
            }
            if exercise(&text) {
                solved.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap();
    // The mutations are not all fatal: some configs stay valid and are solved.
    let solved = solved.into_inner();
    eprintln!("fuzz: {cases} cases (seed {seed}), {solved} valid and solved");
    assert!(solved > 0 && (solved as u32) < cases, "{solved} of {cases}");
}

/// The number of cases of a fuzz target: `HELISWIM_FUZZ_CASES` scaled by
/// `per_400` / 400 (targets differ in cost), at least 1.
fn cases_for(per_400: u32) -> u32 {
    let all: u32 = std::env::var("HELISWIM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(400);
    (all as u64 * per_400 as u64 / 400).max(1) as u32
}

/// A seeded runner (`HELISWIM_FUZZ_SEED`, default 20261214, plus `salt`
/// so that the targets draw different streams).
fn runner(cases: u32, salt: u64) -> TestRunner {
    let seed: u64 = std::env::var("HELISWIM_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20261214);
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.wrapping_add(salt).to_le_bytes());
    TestRunner::new_with_rng(
        RunnerConfig {
            cases,
            failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
            ..RunnerConfig::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &key),
    )
}

fn fuzz_dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("heliswim-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Mutated configs through the boundary-integral model on coarse meshes:
/// every config the plan keeps small (≤ 2,500 unknowns) is solved; nothing
/// panics, every answer is finite or an error.
#[test]
fn mutated_configs_through_the_boundary_integral_model() {
    let base: Vec<String> = ["base-case", "base-case-near-wall", "base-case-streamlined"]
        .iter()
        .map(|n| {
            let mut c = heliswim::config::presets::get(n).unwrap().config;
            c.mesh = Some(heliswim::config::MeshOptions {
                refine: 0.6,
                tail_around: 10,
                ..Default::default()
            });
            c.to_toml()
        })
        .collect();
    let solved = std::sync::atomic::AtomicUsize::new(0);
    let mut r = runner(cases_for(32), 1);
    r.run(
        &(0..base.len(), proptest::collection::vec(mutation(), 1..2)),
        |(p, muts)| {
            let mut text = base[p].clone();
            for m in &muts {
                text = apply(&text, m);
            }
            let Ok(config) = Config::from_toml(&text, "fuzz") else {
                return Ok(());
            };
            let Ok(problem) = app::problem(&config) else {
                return Ok(());
            };
            let Ok(plan) = heliswim::hydro::bem::swimmer::plan(
                &problem.swimmer,
                &problem.mesh,
                problem.channel.as_ref(),
            ) else {
                return Ok(());
            };
            if plan.unknowns > 2500 {
                return Ok(());
            }
            let input = app::load(
                &Source::Config(Box::new(config), "fuzz".into()),
                &Overrides::default(),
            )
            .unwrap();
            let req = app::model::ResistanceRequest {
                phase: 0.7,
                ..Default::default()
            };
            if let Ok(rep) = app::model::resistance(&input, &req, &Silent) {
                assert!(rep.matrix.iter().flatten().all(|v| v.is_finite()), "{text}");
                solved.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        },
    )
    .unwrap();
    let solved = solved.into_inner();
    eprintln!("fuzz bem: {} cases, {solved} solved", cases_for(32));
    // Single mutations leave some configs valid: the solver itself is reached.
    assert!(solved > 0);
}

/// `flow --points` files: mutated CSV text read back; a point file is
/// refused with a message or read, never a panic.
#[test]
fn mutated_point_files_never_panic() {
    let d = fuzz_dir();
    let good = "x,y,z\n0,5,0\n1.5,-2,0.25\n3e-1,0,7\n";
    let mut r = runner(cases_for(400), 2);
    let k = std::sync::atomic::AtomicUsize::new(0);
    r.run(&proptest::collection::vec(mutation(), 1..4), |muts| {
        let mut text = good.to_string();
        for m in &muts {
            text = apply(&text, m);
        }
        let i = k.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let path = d.join(format!("points-{i}.csv"));
        std::fs::write(&path, &text).unwrap();
        if let Ok(pts) = app::flow::read_points(&path) {
            assert!(pts.len() <= app::flow::MAX_GRID_POINTS);
        }
        let _ = std::fs::remove_file(&path);
        Ok(())
    })
    .unwrap();
}

/// Damaged sweep parts (`sweep merge`) and journals (a resumed sweep): a
/// real part and a real journal of a small RFT sweep, mutated; each is
/// refused with a message or accepted, never a panic.
#[test]
fn damaged_sweep_parts_and_journals_never_panic() {
    use heliswim::analysis::sweep::{Axis, Shard};
    let d = fuzz_dir();
    let base = heliswim::config::presets::get("e-coli-minicell")
        .unwrap()
        .config;
    let axes = vec![Axis::new("tail.amplitude", vec![1e-7, 1.5e-7, 2e-7, 2.5e-7]).unwrap()];
    let mut parts = Vec::new();
    for k in 0..2 {
        let out = d.join(format!("part-{k}.csv"));
        let req = app::sweep::SweepRequest {
            axes: axes.clone(),
            out: Some(out.clone()),
            shard: Some(Shard::new(k, 2).unwrap()),
            ..Default::default()
        };
        app::sweep::sweep(&base, &req, &Silent).unwrap();
        parts.push(std::fs::read_to_string(&out).unwrap());
    }
    let journal = std::fs::read_to_string(d.join("part-0.csv.journal.jsonl")).unwrap();
    let k = std::sync::atomic::AtomicUsize::new(0);
    let mut r = runner(cases_for(200), 3);
    r.run(
        &(any::<bool>(), proptest::collection::vec(mutation(), 1..3)),
        |(damage_journal, muts)| {
            let i = k.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let mut text = if damage_journal {
                journal.clone()
            } else {
                parts[i % 2].clone()
            };
            for m in &muts {
                text = apply(&text, m);
            }
            if damage_journal {
                let out = d.join(format!("resumed-{i}.csv"));
                let j = d.join(format!("resumed-{i}.csv.journal.jsonl"));
                std::fs::write(&j, &text).unwrap();
                let req = app::sweep::SweepRequest {
                    axes: axes.clone(),
                    out: Some(out.clone()),
                    shard: Some(Shard::new(0, 2).unwrap()),
                    ..Default::default()
                };
                let _ = app::sweep::sweep(&base, &req, &Silent);
                let _ = std::fs::remove_file(&j);
                let _ = std::fs::remove_file(&out);
            } else {
                let damaged = d.join(format!("damaged-{i}.csv"));
                let other = d.join(format!("other-{i}.csv"));
                std::fs::write(&damaged, &text).unwrap();
                std::fs::write(&other, &parts[(i + 1) % 2]).unwrap();
                let merged = d.join(format!("merged-{i}.csv"));
                let _ = app::sweep::merge(&[damaged.clone(), other.clone()], &merged);
                for f in [damaged, other, merged] {
                    let _ = std::fs::remove_file(f);
                }
            }
            Ok(())
        },
    )
    .unwrap();
}

/// HI surrogate tables (`model.hi_table`): mutated tables and the point
/// asked for; refused with a message naming `model.hi_table` or
/// interpolated to finite coefficients, never a panic.
#[test]
fn mutated_hi_tables_never_panic() {
    let d = fuzz_dir();
    let good = "case,tail.amplitude,status,error,upsilon_t_x,upsilon_t_lateral,upsilon_r_x,phase_angle\n\
                0,0.05,ok,,2.0,0.4,1.05,3.4\n1,0.1,ok,,2.1,0.5,1.07,3.6\n2,0.15,ok,,2.2,0.6,1.09,3.8\n";
    let mut config = heliswim::config::presets::get("base-case").unwrap().config;
    config.model.kind = heliswim::config::ModelKind::ImprovedRft;
    let k = std::sync::atomic::AtomicUsize::new(0);
    let mut r = runner(cases_for(400), 4);
    r.run(
        &(proptest::collection::vec(mutation(), 1..4), -1.0f64..1.0),
        |(muts, amp)| {
            let mut text = good.to_string();
            for m in &muts {
                text = apply(&text, m);
            }
            let i = k.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let path = d.join(format!("hi-{i}.csv"));
            std::fs::write(&path, &text).unwrap();
            let mut c = config.clone();
            c.model.hi_table = Some(path.to_str().unwrap().into());
            c.tail_mut().unwrap().amplitude = 0.1 + 0.2 * amp;
            match app::problem(&c) {
                Ok(p) => assert!(p.rft.upsilon_t.iter().all(|v| v.is_finite())),
                Err(e) => assert!(!e.to_string().is_empty()),
            }
            let _ = std::fs::remove_file(&path);
            Ok(())
        },
    )
    .unwrap();
}
