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

use crate::config::Config;
use crate::error::{Error, Result};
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
                // Each grid value rounded to 12 significant digits: the
                // range's arithmetic leaves 0.17500000000000004 where the
                // user means 0.175 (a change below 5e-13 relative), and the
                // table and the cases carry the value the user would type.
                (0..n)
                    .map(|i| tidy(a + (b - a) * i as f64 / (n - 1) as f64))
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

/// `v` rounded to 12 significant digits (exact for every value a user
/// types with fewer).
fn tidy(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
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
    // The case's TOML is written here, not by the user: a key it does not
    // take is the `--vary` axis's fault, told without a line of a file the
    // user never saw.
    Config::from_toml(&text, "sweep case").map_err(|e| match e {
        Error::ConfigFile { message, .. } => {
            let message = match message.strip_prefix("line ") {
                Some(rest) => rest.split_once(", ").map_or(rest, |(_, m)| m).to_string(),
                None => message,
            };
            let keys: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
            Error::input(
                "--vary",
                format!("the case with {} = {values:?}: {message}", keys.join(", ")),
            )
        }
        other => other,
    })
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

/// Outcome of one case: its result object, or the message of the error
/// that stopped it (recorded, never dropped).
pub type CaseResult = std::result::Result<serde_json::Value, String>;

/// One of `count` disjoint parts of a grid: the cases `i` with
/// `i mod count = index` (interleaved, so that costly regions of the grid
/// are spread over the parts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `K`, from 0.
    index: usize,
    /// `N ≥ 1`.
    count: usize,
}

impl Shard {
    /// Part `index` of `count` (`0 ≤ index < count`); anything else is an
    /// input error naming `--shard`, so that `contains` never divides by 0.
    pub fn new(index: usize, count: usize) -> Result<Self> {
        if count == 0 || index >= count {
            return Err(Error::input(
                "--shard",
                format!("`{index}/{count}`: expected K/N with 0 ≤ K < N"),
            ));
        }
        Ok(Shard { index, count })
    }

    /// `K`, from 0.
    pub fn index(&self) -> usize {
        self.index
    }

    /// `N`.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Parse `K/N` with `0 ≤ K < N`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || Error::input("--shard", format!("`{s}`: expected K/N with 0 ≤ K < N"));
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Self::new(index, count)
    }

    /// Whether case `i` belongs to this part.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

/// A stable fingerprint of a sweep's signature (config, grid, model):
/// the first 16 hex digits of its SHA-256.
pub fn fingerprint(signature: &str) -> String {
    use sha2::{Digest, Sha256};
    let d = Sha256::digest(signature.as_bytes());
    d.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// Run the sweep (or one shard of it), journaling to `journal`; `compute`
/// maps a config to a JSON result. A case whose computation fails is
/// recorded with its message (an interruption, [`Error::Cancelled`], is not
/// a failure and stops the run). At most `max_new` new cases are computed
/// (None: all). Returns the outcomes by case index (complete or not).
#[allow(clippy::too_many_arguments)]
pub fn run(
    base: &Config,
    axes: &[Axis],
    signature: &str,
    journal: Option<&Path>,
    shard: Option<Shard>,
    max_new: Option<usize>,
    compute: &(dyn Fn(&Config) -> Result<serde_json::Value> + Sync),
    progress: &(dyn Fn() -> Result<()> + Sync),
) -> Result<BTreeMap<usize, CaseResult>> {
    let all = cases(axes);
    // Every case's keys must exist (a misspelled key is the whole sweep's
    // error, before any work); a case whose values make an impossible
    // swimmer fails on its own, recorded as a failed row, and the sweep
    // goes on.
    for (i, values) in all.iter().enumerate() {
        if shard.is_none_or(|s| s.contains(i)) {
            apply(base, axes, values)?;
        }
    }
    let task = |i: usize| compute(&apply(base, axes, &all[i])?);
    run_indexed(
        all.len(),
        signature,
        journal,
        shard,
        max_new,
        &task,
        &|i| serde_json::json!(all[i]),
        progress,
    )
}

/// Run tasks `0..count` (or one shard's of them) in parallel, each with
/// sequential linear algebra inside, journaling each outcome as it ends:
/// the engine of [`run`] and of the wall table's build. `label(i)` is
/// recorded beside each outcome (the sweep's axis values). A journal of
/// another signature is refused; its completed tasks are not recomputed.
#[allow(clippy::too_many_arguments)]
pub fn run_indexed(
    count: usize,
    signature: &str,
    journal: Option<&Path>,
    shard: Option<Shard>,
    max_new: Option<usize>,
    compute: &(dyn Fn(usize) -> Result<serde_json::Value> + Sync),
    label: &(dyn Fn(usize) -> serde_json::Value + Sync),
    progress: &(dyn Fn() -> Result<()> + Sync),
) -> Result<BTreeMap<usize, CaseResult>> {
    let mine: Vec<usize> = (0..count)
        .filter(|i| shard.is_none_or(|s| s.contains(*i)))
        .collect();
    // One run per journal: a second run on the same output would compute
    // every case again beside the first. Held until this function returns.
    let _lock = journal.map(lock_journal).transpose()?;
    let mut done = match journal {
        Some(j) => read_journal(j, signature)?,
        None => BTreeMap::new(),
    };
    if let Some(&i) = done.keys().find(|&&i| i >= count) {
        return Err(Error::input(
            "--journal",
            format!(
                "the journal records case {i}, outside this grid of {count} cases: remove it or choose another --journal"
            ),
        ));
    }
    let todo: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|i| !done.contains_key(i))
        .take(max_new.unwrap_or(usize::MAX))
        .collect();
    let file = match journal {
        Some(j) => Some(Mutex::new(open_journal(j, signature, done.is_empty())?)),
        None => None,
    };
    // Each case's dense algebra on its own worker thread (the cases run side
    // by side): `parallel::sequential`, scoped to the task.
    let results: Vec<Result<(usize, CaseResult)>> = todo
        .par_iter()
        .map(|&i| {
            let outcome = match crate::parallel::sequential(|| compute(i)) {
                Ok(v) => Ok(v),
                Err(Error::Cancelled) => return Err(Error::Cancelled),
                Err(e) => Err(e.to_string()),
            };
            if let Some(file) = &file {
                let line = match &outcome {
                    Ok(v) => serde_json::json!({"index": i, "values": label(i), "result": v}),
                    Err(m) => serde_json::json!({"index": i, "values": label(i), "error": m}),
                };
                let mut text =
                    serde_json::to_string(&line).map_err(|e| Error::Output(e.to_string()))?;
                text.push('\n');
                let mut f = file
                    .lock()
                    .map_err(|_| Error::Output("journal lock poisoned".into()))?;
                f.write_all(text.as_bytes())
                    .and_then(|_| f.sync_data())
                    .map_err(|e| Error::Output(e.to_string()))?;
            }
            progress()?;
            Ok((i, outcome))
        })
        .collect();
    for r in results {
        let (i, v) = r?;
        done.insert(i, v);
    }
    Ok(done)
}

/// Take the journal's exclusive lock (an advisory file lock, released by
/// the system when the process ends, so a killed run leaves none behind),
/// or refuse: another run is writing it.
fn lock_journal(journal: &Path) -> Result<std::fs::File> {
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(journal)
        .map_err(|e| Error::Output(format!("{}: {e}", journal.display())))?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::input(
            "--out",
            format!(
                "another run is writing the journal {} (it holds its lock): wait for it to finish, or give this run another --out",
                journal.display()
            ),
        )),
        Err(std::fs::TryLockError::Error(e)) => Err(Error::Output(format!(
            "{}: cannot lock: {e}",
            journal.display()
        ))),
    }
}

/// Open a journal for appending: a line torn by a kill is closed off, and a
/// new journal starts with the sweep's signature.
fn open_journal(journal: &Path, signature: &str, empty: bool) -> Result<std::fs::File> {
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(journal)
        .map_err(|e| Error::Output(format!("{}: {e}", journal.display())))?;
    let torn = std::fs::read(journal)
        .map(|b| !b.is_empty() && b.last() != Some(&b'\n'))
        .unwrap_or(false);
    if torn {
        (&file)
            .write_all(b"\n")
            .map_err(|e| Error::Output(e.to_string()))?;
    }
    if empty && file.metadata().map(|m| m.len()).unwrap_or(0) == 0 {
        let mut f = &file;
        let head = serde_json::json!({ "signature": signature });
        f.write_all(format!("{head}\n").as_bytes())
            .and_then(|_| f.sync_data())
            .map_err(|e| Error::Output(e.to_string()))?;
    }
    Ok(file)
}

/// A sweep table as columns: numeric columns by name, then the `status`
/// and `error` text columns.
pub type Columns = (Vec<(String, Vec<f64>)>, Vec<String>, Vec<String>);

/// The table as columns, in case order: the axis keys and the numeric
/// results (NaN for a failed case), then `status` (`ok`/`failed`) and
/// `error` (the message, empty when ok) as text. The same columns as
/// [`table_text`].
pub fn columns(axes: &[Axis], results: &BTreeMap<usize, CaseResult>) -> Result<Columns> {
    let all = cases(axes);
    let names = result_columns(results);
    let mut cols: Vec<(String, Vec<f64>)> = axes
        .iter()
        .map(|a| a.key.clone())
        .chain(names.iter().cloned())
        .map(|k| (k, Vec::new()))
        .collect();
    let (mut status, mut errors) = (Vec::new(), Vec::new());
    for (i, v) in results {
        let (values, map) = case_cells(&all, *i, v)?;
        for (k, x) in values.iter().enumerate() {
            cols[k].1.push(*x);
        }
        for (k, n) in names.iter().enumerate() {
            let x = map
                .get(n)
                .and_then(|t| t.parse::<f64>().ok())
                .unwrap_or(f64::NAN);
            cols[axes.len() + k].1.push(x);
        }
        status.push(if v.is_ok() { "ok" } else { "failed" }.to_string());
        errors.push(v.as_ref().err().cloned().unwrap_or_default());
    }
    Ok((cols, status, errors))
}

/// Completed cases recorded in a journal (a torn last line is ignored). The
/// journal's first line holds the sweep's signature (base config, axes,
/// model); a journal of another sweep is an error, not silently reused.
pub fn read_journal(journal: &Path, signature: &str) -> Result<BTreeMap<usize, CaseResult>> {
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
                            "{} belongs to a different sweep (other config, axes, model or shard): remove it or choose another --journal",
                            journal.display()
                        ),
                    ));
                }
                continue;
            }
            if let Ok(v) = serde_json::from_str::<serde_json::Value>(&line)
                && let Some(i) = v["index"].as_u64()
            {
                let outcome = match v["error"].as_str() {
                    Some(m) => Err(m.to_string()),
                    None => Ok(v["result"].clone()),
                };
                done.insert(i as usize, outcome);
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

/// The axis values of case `i` and its flattened result (empty when it failed).
fn case_cells<'a>(
    all: &'a [Vec<f64>],
    i: usize,
    v: &CaseResult,
) -> Result<(&'a [f64], BTreeMap<String, String>)> {
    let values = all
        .get(i)
        .ok_or_else(|| Error::Output(format!("sweep result for unknown case {i}")))?;
    let map = v
        .as_ref()
        .map(flatten)
        .unwrap_or_default()
        .into_iter()
        .collect();
    Ok((values, map))
}

/// Result columns: those of the first successful case (every case of one
/// model has the same keys).
fn result_columns(results: &BTreeMap<usize, CaseResult>) -> Vec<String> {
    results
        .values()
        .find_map(|v| v.as_ref().ok())
        .map(|v| flatten(v).into_iter().map(|(k, _)| k).collect())
        .unwrap_or_default()
}

/// CSV text of a header and rows (quoted where needed: error messages may
/// hold commas). One writer for whole tables, parts and merges, so that a
/// merge is byte-identical to the one-machine table.
fn csv_text(header: &[String], rows: &[Vec<String>]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let err = |e: csv::Error| Error::Output(e.to_string());
    w.write_record(header).map_err(err)?;
    for r in rows {
        w.write_record(r).map_err(err)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::Output(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| Error::Output(e.to_string()))
}

/// The table (CSV text): `case`, the axis keys, the flattened results,
/// `status`, `error`; one row per case in `results`, in case order.
pub fn table_text(axes: &[Axis], results: &BTreeMap<usize, CaseResult>) -> Result<String> {
    let all = cases(axes);
    let names = result_columns(results);
    let mut header: Vec<String> = vec!["case".into()];
    header.extend(axes.iter().map(|a| a.key.clone()));
    header.extend(names.iter().cloned());
    header.extend(["status".to_string(), "error".to_string()]);
    let mut rows = Vec::new();
    for (i, v) in results {
        let mut row = vec![i.to_string()];
        let (values, map) = case_cells(&all, *i, v)?;
        row.extend(values.iter().map(|x| x.to_string()));
        row.extend(
            names
                .iter()
                .map(|c| map.get(c).cloned().unwrap_or_default()),
        );
        match v {
            Ok(_) => row.extend(["ok".to_string(), String::new()]),
            Err(m) => row.extend(["failed".to_string(), m.replace(['\n', '\r'], " ")]),
        }
        rows.push(row);
    }
    csv_text(&header, &rows)
}

/// Write `text` (or bytes) atomically: a temporary file, then rename.
pub fn write_atomic(path: &Path, text: impl AsRef<[u8]>) -> Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, text).map_err(|e| Error::Output(format!("{}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::Output(format!("{}: {e}", path.display())))
}

/// Write the table (CSV) atomically.
pub fn write_table(
    path: &Path,
    axes: &[Axis],
    results: &BTreeMap<usize, CaseResult>,
) -> Result<()> {
    write_atomic(path, &table_text(axes, results)?)
}

const PART_MARK: &str = "# heliswim sweep part";

/// Write one shard's partial table: a first line recording the shard, the
/// sweep's fingerprint and its case count, then the table of its cases.
pub fn write_part(
    path: &Path,
    axes: &[Axis],
    results: &BTreeMap<usize, CaseResult>,
    shard: Shard,
    fingerprint: &str,
) -> Result<()> {
    let total = cases(axes).len();
    let text = format!(
        "{PART_MARK} {}/{}; fingerprint {fingerprint}; cases {total}\n{}",
        shard.index,
        shard.count,
        table_text(axes, results)?
    );
    write_atomic(path, &text)
}

/// Summary of a merge.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MergeSummary {
    /// Parts merged.
    pub parts: usize,
    /// Cases in the table.
    pub cases: usize,
    /// Cases recorded as failed.
    pub failed: usize,
    /// The sweep's fingerprint.
    pub fingerprint: String,
}

/// `a, b-c, …` for sorted indices.
fn ranges(v: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut k = 0;
    while k < v.len() {
        let mut j = k;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        out.push(if j > k {
            format!("{}-{}", v[k], v[j])
        } else {
            v[k].to_string()
        });
        k = j + 1;
    }
    out.join(", ")
}

/// Merge shard tables into the one-machine table (byte-identical to it).
/// Refuses parts of different sweeps, duplicated cases and missing cases,
/// naming them.
pub fn merge(parts: &[std::path::PathBuf], out: &Path) -> Result<MergeSummary> {
    if parts.is_empty() {
        return Err(Error::input("merge", "give the part tables to merge"));
    }
    let mut meta: Option<(String, usize, usize, std::path::PathBuf)> = None;
    let mut header: Vec<String> = Vec::new();
    let mut rows: BTreeMap<usize, (BTreeMap<String, String>, std::path::PathBuf)> = BTreeMap::new();
    for path in parts {
        let bad = |m: String| Error::input("merge", format!("{}: {m}", path.display()));
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        let (first, body) = text.split_once('\n').unwrap_or((&text, ""));
        let rest = first.strip_prefix(PART_MARK).ok_or_else(|| {
            bad("not a sweep part (made with `heliswim sweep --shard K/N`)".into())
        })?;
        let fields: Vec<&str> = rest.split(';').map(str::trim).collect();
        let parse = || -> Option<(usize, String, usize)> {
            let n = fields.first()?.split_once('/')?.1.parse().ok()?;
            let fp = fields.get(1)?.strip_prefix("fingerprint ")?.to_string();
            let total = fields.get(2)?.strip_prefix("cases ")?.parse().ok()?;
            Some((n, fp, total))
        };
        let (n, fp, total) = parse().ok_or_else(|| bad("damaged part header".into()))?;
        if n == 0 {
            return Err(bad(format!(
                "damaged part header: `{}` names 0 shards (expected K/N with N ≥ 1)",
                fields.first().copied().unwrap_or("")
            )));
        }
        match &meta {
            None => meta = Some((fp, n, total, path.clone())),
            Some((f0, n0, t0, p0)) => {
                if *f0 != fp || *n0 != n || *t0 != total {
                    return Err(bad(format!(
                        "belongs to a different sweep than {} (fingerprint {fp} vs {f0}, {n} vs {n0} shards)",
                        p0.display()
                    )));
                }
            }
        }
        let mut rd = csv::Reader::from_reader(body.as_bytes());
        let h: Vec<String> = rd
            .headers()
            .map_err(|e| bad(e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        if h.len() > header.len() {
            header = h.clone();
        }
        for rec in rd.records() {
            let rec = rec.map_err(|e| bad(e.to_string()))?;
            let map: BTreeMap<String, String> = h
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect();
            let i: usize = map
                .get("case")
                .and_then(|c| c.parse().ok())
                .ok_or_else(|| bad("a row without a case index".into()))?;
            if let Some((_, other)) = rows.get(&i) {
                return Err(bad(format!(
                    "case {i} is also in {} (duplicated cases)",
                    other.display()
                )));
            }
            rows.insert(i, (map, path.clone()));
        }
    }
    let (fp, n, total, _) = meta.expect("at least one part");
    let missing: Vec<usize> = (0..total).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        let mut shards: Vec<usize> = missing.iter().map(|i| i % n).collect();
        shards.sort_unstable();
        shards.dedup();
        return Err(Error::input(
            "merge",
            format!(
                "{} of {total} cases missing: {} (shards {} of {n})",
                missing.len(),
                ranges(&missing),
                shards
                    .iter()
                    .map(|s| s.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    if let Some(&extra) = rows.keys().find(|&&i| i >= total) {
        return Err(Error::input(
            "merge",
            format!("case {extra} is outside the grid of {total}"),
        ));
    }
    let failed = rows
        .values()
        .filter(|(m, _)| m.get("status").map(String::as_str) == Some("failed"))
        .count();
    let table: Vec<Vec<String>> = rows
        .values()
        .map(|(m, _)| {
            header
                .iter()
                .map(|c| m.get(c).cloned().unwrap_or_default())
                .collect()
        })
        .collect();
    write_atomic(out, &csv_text(&header, &table)?)?;
    Ok(MergeSummary {
        parts: parts.len(),
        cases: total,
        failed,
        fingerprint: fp,
    })
}
