//! Fuzzing the input path: TOML configs generated and mutated (wrong types,
//! missing keys, extreme and non-finite numbers, unknown tables, garbage,
//! truncation) through parse → validation → resource plan → a cheap model
//! solve. Nothing may panic; every failure must be an error.
//!
//! CI runs a bounded slice (`HELISWIM_FUZZ_CASES`, default 400 cases,
//! seconds); the long run is on demand:
//! `HELISWIM_FUZZ_CASES=20000 cargo test --release --test fuzz -- --nocapture`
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
