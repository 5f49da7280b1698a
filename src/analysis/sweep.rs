//! Parameter sweeps over any config keys, run in parallel and resumable.
//!
//! A sweep is the Cartesian product of `--vary key=spec` axes, where `key`
//! is a dotted config path (`tail.wavelength`, `body.diameter`,
//! `actuation.frequency`, ...) and `spec` is `a:b:n` (n values from a to b)
//! or a comma list. Every case is applied to the base config through its
//! TOML tree, so any key is accepted and validated like a config file.
//!
//! **Resumable.** Each finished case is appended as one JSON line
//! (`{"index":…,"values":…,"result":…}`) to a journal, written with a single
//! `write_all` under a lock and flushed to disk; a restart reads the journal,
//! ignores a torn last line, and computes only the missing cases. The final
//! table is written to a temporary file and renamed into place, so it is
//! never half-written. Output is ordered by case index whatever the order
//! of completion.

use crate::error::{Error, Result};
use crate::io::config::Config;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::path::Path;
use std::sync::Mutex;

/// One axis of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted config key.
    pub key: String,
    /// Values.
    pub values: Vec<f64>,
}

/// Largest number of cases in one sweep (the grid is held in memory, and
/// a million cases is weeks of boundary-integral work).
pub const MAX_CASES: usize = 1_000_000;

/// Number of cases of a grid, overflow-checked and at most [`MAX_CASES`].
pub fn case_count(axes: &[Axis]) -> Result<usize> {
    axes.iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|n| *n <= MAX_CASES)
        .ok_or_else(|| {
            Error::input(
                "--vary",
                format!("the grid has more than {MAX_CASES} cases"),
            )
        })
}

impl Axis {
    /// An axis from a key and its values (finite, at least one).
    pub fn new(key: &str, values: Vec<f64>) -> Result<Self> {
        let field = format!("vary[{key}]");
        if key.trim().is_empty() {
            return Err(Error::input("vary", "empty config key"));
        }
        if values.is_empty() {
            return Err(Error::input(field, "give at least one value"));
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(Error::input(field, "values must be finite"));
        }
        Ok(Axis {
            key: key.trim().to_string(),
            values,
        })
    }

    /// Parse `key=a:b:n` or `key=v1,v2,...`.
    pub fn parse(spec: &str) -> Result<Self> {
        let (key, vals) = spec.split_once('=').ok_or_else(|| {
            Error::input(
                "--vary",
                format!("`{spec}`: expected key=a:b:n or key=v1,v2,…"),
            )
        })?;
        let bad = |m: &str| Error::input("--vary", format!("`{spec}`: {m}"));
        let num = |t: &str| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{t}` is not a number")))
        };
        let values = if vals.contains(':') {
            let p: Vec<&str> = vals.split(':').collect();
            if p.len() != 3 {
                return Err(bad("a range is a:b:n"));
            }
            let (a, b) = (num(p[0])?, num(p[1])?);
            let n: usize = p[2]
                .trim()
                .parse()
                .map_err(|_| bad("n must be a whole number"))?;
            if n == 0 {
                return Err(bad("n must be at least 1"));
            }
            if n > MAX_CASES {
                return Err(bad(&format!("n must be at most {MAX_CASES}")));
            }
            if n == 1 {
                vec![a]
            } else {
                (0..n)
                    .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
                    .collect()
            }
        } else {
            vals.split(',').map(num).collect::<Result<Vec<_>>>()?
        };
        if values.iter().any(|v| !v.is_finite()) {
            return Err(bad("values must be finite"));
        }
        Ok(Axis {
            key: key.trim().to_string(),
            values,
        })
    }
}

/// All cases (Cartesian product, last axis fastest).
pub fn cases(axes: &[Axis]) -> Vec<Vec<f64>> {
    let mut out = vec![vec![]];
    for a in axes {
        let mut next = Vec::new();
        for c in &out {
            for v in &a.values {
                let mut c = c.clone();
                c.push(*v);
                next.push(c);
            }
        }
        out = next;
    }
    out
}

/// Apply one case to the base config through its TOML tree.
pub fn apply(base: &Config, axes: &[Axis], values: &[f64]) -> Result<Config> {
    let mut tree = toml::Value::try_from(base).map_err(|e| Error::Output(e.to_string()))?;
    for (a, v) in axes.iter().zip(values) {
        set_key(&mut tree, &a.key, toml::Value::Float(*v))?;
    }
    let text = toml::to_string(&tree).map_err(|e| Error::Output(e.to_string()))?;
    Config::from_toml(&text, "sweep case")
}

fn set_key(tree: &mut toml::Value, key: &str, value: toml::Value) -> Result<()> {
    let (head, rest) = match key.split_once('.') {
        Some((h, r)) => (h, Some(r)),
        None => (key, None),
    };
    let table = tree
        .as_table_mut()
        .ok_or_else(|| Error::input("--vary", format!("`{key}` is not a config table path")))?;
    match rest {
        None => {
            table.insert(head.to_string(), value);
            Ok(())
        }
        Some(r) => {
            let child = table
                .entry(head.to_string())
                .or_insert_with(|| toml::Value::Table(Default::default()));
            set_key(child, r, value)
        }
    }
}

/// Run the sweep, journaling to `journal`; `compute` maps a config to a JSON
/// result. At most `max_new` new cases are computed (None: all). Returns the
/// results by case index (complete or not).
#[allow(clippy::too_many_arguments)]
pub fn run(
    base: &Config,
    axes: &[Axis],
    signature: &str,
    journal: Option<&Path>,
    max_new: Option<usize>,
    check: &(dyn Fn(&Config) -> Result<()> + Sync),
    compute: &(dyn Fn(&Config) -> Result<serde_json::Value> + Sync),
    progress: &(dyn Fn() -> Result<()> + Sync),
) -> Result<BTreeMap<usize, serde_json::Value>> {
    let all = cases(axes);
    // Validate every case up front: a bad value fails before any work.
    for c in &all {
        check(&apply(base, axes, c)?)?;
    }
    let Some(journal) = journal else {
        return run_in_memory(base, axes, &all, compute, progress);
    };
    let mut done = read_journal(journal, signature)?;
    let todo: Vec<usize> = (0..all.len())
        .filter(|i| !done.contains_key(i))
        .take(max_new.unwrap_or(usize::MAX))
        .collect();
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(journal)
        .map_err(|e| Error::Output(format!("{}: {e}", journal.display())))?;
    // A line torn by a kill is closed off so that new lines start clean.
    let torn = std::fs::read(journal)
        .map(|b| !b.is_empty() && b.last() != Some(&b'\n'))
        .unwrap_or(false);
    if torn {
        (&file)
            .write_all(b"\n")
            .map_err(|e| Error::Output(e.to_string()))?;
    }
    if done.is_empty() && file.metadata().map(|m| m.len()).unwrap_or(0) == 0 {
        let mut f = &file;
        let head = serde_json::json!({ "signature": signature });
        f.write_all(format!("{head}\n").as_bytes())
            .and_then(|_| f.sync_data())
            .map_err(|e| Error::Output(e.to_string()))?;
    }
    let file = Mutex::new(file);
    let prev = faer::get_global_parallelism();
    faer::set_global_parallelism(faer::Par::Seq);
    let results: Vec<Result<(usize, serde_json::Value)>> = todo
        .par_iter()
        .map(|&i| {
            let cfg = apply(base, axes, &all[i])?;
            let result = compute(&cfg)?;
            let line = serde_json::json!({"index": i, "values": all[i], "result": result});
            let mut text =
                serde_json::to_string(&line).map_err(|e| Error::Output(e.to_string()))?;
            text.push('\n');
            let mut f = file
                .lock()
                .map_err(|_| Error::Output("journal lock poisoned".into()))?;
            f.write_all(text.as_bytes())
                .and_then(|_| f.sync_data())
                .map_err(|e| Error::Output(e.to_string()))?;
            drop(f);
            progress()?;
            Ok((i, result))
        })
        .collect();
    faer::set_global_parallelism(prev);
    for r in results {
        let (i, v) = r?;
        done.insert(i, v);
    }
    Ok(done)
}

/// All cases in parallel without a journal (the Python front's sweep).
fn run_in_memory(
    base: &Config,
    axes: &[Axis],
    all: &[Vec<f64>],
    compute: &(dyn Fn(&Config) -> Result<serde_json::Value> + Sync),
    progress: &(dyn Fn() -> Result<()> + Sync),
) -> Result<BTreeMap<usize, serde_json::Value>> {
    let prev = faer::get_global_parallelism();
    faer::set_global_parallelism(faer::Par::Seq);
    let results: Vec<Result<(usize, serde_json::Value)>> = (0..all.len())
        .into_par_iter()
        .map(|i| {
            let result = compute(&apply(base, axes, &all[i])?)?;
            progress()?;
            Ok((i, result))
        })
        .collect();
    faer::set_global_parallelism(prev);
    results.into_iter().collect()
}

/// The table as numeric columns: the axis keys, then the flattened results
/// (the same columns as [`write_table`]).
pub fn columns(
    axes: &[Axis],
    results: &BTreeMap<usize, serde_json::Value>,
) -> Result<Vec<(String, Vec<f64>)>> {
    let all = cases(axes);
    let mut cols: Vec<(String, Vec<f64>)> =
        axes.iter().map(|a| (a.key.clone(), Vec::new())).collect();
    let names: Vec<String> = results
        .values()
        .next()
        .map(|v| flatten(v).into_iter().map(|(k, _)| k).collect())
        .unwrap_or_default();
    cols.extend(names.iter().map(|n| (n.clone(), Vec::new())));
    for (i, v) in results {
        let values = all
            .get(*i)
            .ok_or_else(|| Error::Output(format!("sweep result for unknown case {i}")))?;
        for (k, x) in values.iter().enumerate() {
            cols[k].1.push(*x);
        }
        let map: BTreeMap<String, String> = flatten(v).into_iter().collect();
        for (k, n) in names.iter().enumerate() {
            let x = map
                .get(n)
                .and_then(|t| t.parse::<f64>().ok())
                .unwrap_or(f64::NAN);
            cols[axes.len() + k].1.push(x);
        }
    }
    Ok(cols)
}

/// Completed cases recorded in a journal (a torn last line is ignored). The
/// journal's first line holds the sweep's signature (base config, axes,
/// model); a journal of another sweep is an error, not silently reused.
pub fn read_journal(journal: &Path, signature: &str) -> Result<BTreeMap<usize, serde_json::Value>> {
    let mut done = BTreeMap::new();
    if let Ok(f) = std::fs::File::open(journal) {
        for (n, line) in std::io::BufReader::new(f).lines().enumerate() {
            let line = line.map_err(|e| Error::Output(e.to_string()))?;
            if n == 0 {
                let v: serde_json::Value = serde_json::from_str(&line).unwrap_or_default();
                if v["signature"].as_str() != Some(signature) {
                    return Err(Error::input(
                        "--journal",
                        format!(
                            "{} belongs to a different sweep (other config, axes or model): remove it or choose another --journal",
                            journal.display()
                        ),
                    ));
                }
                continue;
            }
            if let Ok(v) = serde_json::from_str::<serde_json::Value>(&line)
                && let Some(i) = v["index"].as_u64()
            {
                done.insert(i as usize, v["result"].clone());
            }
        }
    }
    Ok(done)
}

/// Flatten a JSON result into `(column, value)` pairs (numbers and arrays of numbers).
pub fn flatten(v: &serde_json::Value) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Some(o) = v.as_object() {
        for (k, x) in o {
            match x {
                serde_json::Value::Number(n) => out.push((k.clone(), n.to_string())),
                serde_json::Value::Array(a) if a.iter().all(|e| e.is_number()) => {
                    for (j, e) in a.iter().enumerate() {
                        out.push((
                            format!("{k}_{}", ["x", "y", "z"].get(j).copied().unwrap_or("?")),
                            e.to_string(),
                        ));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Write the table (CSV) atomically: temporary file, then rename.
pub fn write_table(
    path: &Path,
    axes: &[Axis],
    results: &BTreeMap<usize, serde_json::Value>,
) -> Result<()> {
    let all = cases(axes);
    let mut text = String::new();
    let mut header: Vec<String> = vec!["case".into()];
    header.extend(axes.iter().map(|a| a.key.clone()));
    let cols: Vec<String> = results
        .values()
        .next()
        .map(|v| flatten(v).into_iter().map(|(k, _)| k).collect())
        .unwrap_or_default();
    header.extend(cols.iter().cloned());
    text.push_str(&header.join(","));
    text.push('\n');
    for (i, v) in results {
        let mut row = vec![i.to_string()];
        let values = all
            .get(*i)
            .ok_or_else(|| Error::Output(format!("sweep result for unknown case {i}")))?;
        row.extend(values.iter().map(|x| x.to_string()));
        let map: BTreeMap<String, String> = flatten(v).into_iter().collect();
        row.extend(cols.iter().map(|c| map.get(c).cloned().unwrap_or_default()));
        text.push_str(&row.join(","));
        text.push('\n');
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(|e| Error::Output(format!("{}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::Output(format!("{}: {e}", path.display())))?;
    Ok(())
}
