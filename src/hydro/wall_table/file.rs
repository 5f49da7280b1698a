//! The wall table's file: an `.npz` archive (numpy's `np.load` opens it).
//!
//! Arrays (all little-endian):
//! - `heights` `(n_h,)`, `pitches` `(n_θ,)`, `rolls` `(n_χ,)` — the axes
//!   (length, rad, rad; rolls `2πk/n_χ`);
//! - `resistance` `(n_h, n_θ, n_χ, 12, 12)` — `R_W/μ` in the wall frame
//!   (ordering `[body U, body Ω, tail U, tail Ω]`, fluid wrench `= −R·motion`,
//!   about the body centre), NaN where the node is not admissible;
//! - `admissible` `(n_h, n_θ)` `uint8` — 1 where the swimmer clears the wall
//!   at every roll;
//! - `held_out_points` `(k, 3)` (`h, θ, χ`) and `held_out_errors` `(k, 2)`
//!   (relative errors of the interpolated force-free `U` and `Ω`, or of a
//!   rigid swimmer's mobility: `error_estimate.basis` in the metadata);
//! - `metadata` `uint8` — UTF-8 JSON (`json.loads(bytes(t["metadata"]))`):
//!   format, heliswim version, fingerprint, swimmer and mesh, height
//!   reference, solver settings, the error estimate, build statistics.
//!
//! Entries are stored uncompressed with a fixed timestamp, so that the same
//! table always gives the same bytes (a merge of shards is byte-identical
//! to a one-machine build).

use super::{ENTRIES, TableGrid, WallTable};
use crate::error::{Error, Result};
use npyz::WriterBuilder;
use std::io::{Cursor, Read, Seek};

/// Held-out points: `(h, θ, χ)` and the relative errors of the
/// interpolated force-free `U` and `Ω` there (of the mobility's velocity
/// and angular-velocity blocks for a rigid swimmer: the metadata's
/// `error_estimate.basis`).
pub type HeldOut = Vec<([f64; 3], [f64; 2])>;

/// The `metadata.format` value.
pub const FORMAT: &str = "heliswim-wall-table";
/// The `metadata.format_version` this build writes and reads.
pub const FORMAT_VERSION: u64 = 1;

fn out_err(e: impl std::fmt::Display) -> Error {
    Error::Output(format!("writing the wall table: {e}"))
}

/// The `.npz` container: a zip archive of `.npy` entries, written stored
/// (uncompressed) with fixed timestamps so that a table's bytes depend on
/// its numbers only. Written with `zip` directly (no compression codecs)
/// and `npyz` for each entry's `.npy` encoding.
type Npz = zip::ZipWriter<Cursor<Vec<u8>>>;

fn put<T: npyz::AutoSerialize + Copy>(
    npz: &mut Npz,
    name: &str,
    shape: &[u64],
    data: &[T],
) -> Result<()> {
    let opts = zip::write::FileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .last_modified_time(zip::DateTime::default());
    npz.start_file(format!("{name}.npy"), opts)
        .map_err(out_err)?;
    let mut w = npyz::WriteOptions::new()
        .default_dtype()
        .shape(shape)
        .writer(&mut *npz)
        .begin_nd()
        .map_err(out_err)?;
    w.extend(data.iter().copied()).map_err(out_err)?;
    w.finish().map_err(out_err)
}

/// The table's bytes. `held_out`: `(h, θ, χ)` and the two relative errors.
pub fn to_bytes(t: &WallTable, held_out: &[([f64; 3], [f64; 2])]) -> Result<Vec<u8>> {
    let g = &t.grid;
    let (nh, nt, nr) = (
        g.heights.len() as u64,
        g.pitches.len() as u64,
        g.rolls as u64,
    );
    let mut npz: Npz = zip::ZipWriter::new(Cursor::new(Vec::new()));
    put(&mut npz, "heights", &[nh], &g.heights)?;
    put(&mut npz, "pitches", &[nt], &g.pitches)?;
    let rolls: Vec<f64> = (0..g.rolls).map(|k| g.roll(k)).collect();
    put(&mut npz, "rolls", &[nr], &rolls)?;
    put(&mut npz, "resistance", &[nh, nt, nr, 12, 12], &t.values)?;
    let adm: Vec<u8> = t.admissible.iter().map(|&a| a as u8).collect();
    put(&mut npz, "admissible", &[nh, nt], &adm)?;
    let k = held_out.len() as u64;
    let pts: Vec<f64> = held_out.iter().flat_map(|p| p.0).collect();
    let errs: Vec<f64> = held_out.iter().flat_map(|p| p.1).collect();
    put(&mut npz, "held_out_points", &[k, 3], &pts)?;
    put(&mut npz, "held_out_errors", &[k, 2], &errs)?;
    let meta = serde_json::to_vec(&t.metadata).map_err(out_err)?;
    put(&mut npz, "metadata", &[meta.len() as u64], &meta)?;
    let cursor = npz.finish().map_err(out_err)?;
    Ok(cursor.into_inner())
}

fn read_array<T: npyz::Deserialize, R: Read + Seek>(
    npz: &mut zip::ZipArchive<R>,
    path: &str,
    name: &str,
    shape: Option<&[u64]>,
) -> Result<Vec<T>> {
    let bad = |m: String| Error::input("model.table", format!("{path}: array `{name}`: {m}"));
    let entry = match npz.by_name(&format!("{name}.npy")) {
        Ok(e) => e,
        Err(zip::result::ZipError::FileNotFound) => {
            return Err(bad("missing (not a heliswim wall table?)".into()));
        }
        Err(e) => return Err(bad(e.to_string())),
    };
    let arr = npyz::NpyFile::new(entry).map_err(|e| bad(e.to_string()))?;
    if let Some(s) = shape
        && arr.shape() != s
    {
        return Err(bad(format!(
            "has shape {:?}, expected {:?}",
            arr.shape(),
            s
        )));
    }
    let n: u64 = arr.shape().iter().product();
    if n > (1u64 << 31) {
        return Err(bad(format!("{n} entries are more than a table can hold")));
    }
    arr.into_vec::<T>().map_err(|e| bad(e.to_string()))
}

/// Read a table written by [`to_bytes`] (`path` names it in messages).
/// Every array's shape is checked against the axes before its data is read.
pub fn from_bytes(bytes: &[u8], path: &str) -> Result<(WallTable, HeldOut)> {
    let mut npz = zip::ZipArchive::new(Cursor::new(bytes)).map_err(|e| {
        Error::input(
            "model.table",
            format!(
                "{path}: not an .npz archive ({e}); build one with `heliswim wall-table build`"
            ),
        )
    })?;
    let meta: Vec<u8> = read_array(&mut npz, path, "metadata", None)?;
    let metadata: serde_json::Value = serde_json::from_slice(&meta)
        .map_err(|e| Error::input("model.table", format!("{path}: metadata is not JSON ({e})")))?;
    if metadata["format"].as_str() != Some(FORMAT) {
        return Err(Error::input(
            "model.table",
            format!("{path}: not a heliswim wall table (metadata.format ≠ {FORMAT})"),
        ));
    }
    if metadata["format_version"].as_u64() != Some(FORMAT_VERSION) {
        return Err(Error::input(
            "model.table",
            format!(
                "{path}: format version {} (this heliswim reads {FORMAT_VERSION}): rebuild the table",
                metadata["format_version"]
            ),
        ));
    }
    let heights: Vec<f64> = read_array(&mut npz, path, "heights", None)?;
    let pitches: Vec<f64> = read_array(&mut npz, path, "pitches", None)?;
    let rolls: Vec<f64> = read_array(&mut npz, path, "rolls", None)?;
    let (nh, nt, nr) = (
        heights.len() as u64,
        pitches.len() as u64,
        rolls.len() as u64,
    );
    let values: Vec<f64> = read_array(&mut npz, path, "resistance", Some(&[nh, nt, nr, 12, 12]))?;
    let adm: Vec<u8> = read_array(&mut npz, path, "admissible", Some(&[nh, nt]))?;
    let pts: Vec<f64> = read_array(&mut npz, path, "held_out_points", None)?;
    let errs: Vec<f64> = read_array(&mut npz, path, "held_out_errors", None)?;
    if !pts.len().is_multiple_of(3) || errs.len() * 3 != pts.len() * 2 {
        return Err(Error::input(
            "model.table",
            format!("{path}: held-out arrays of inconsistent sizes"),
        ));
    }
    let held_out = pts
        .chunks(3)
        .zip(errs.chunks(2))
        .map(|(p, e)| ([p[0], p[1], p[2]], [e[0], e[1]]))
        .collect();
    let href = metadata["height_reference"].as_f64().ok_or_else(|| {
        Error::input(
            "model.table",
            format!("{path}: metadata.height_reference missing"),
        )
    })?;
    let fingerprint = metadata["fingerprint"].as_str().unwrap_or("").to_string();
    let grid = TableGrid {
        height_reference: href,
        heights,
        pitches,
        rolls: nr as usize,
    };
    let bad_rolls = rolls
        .iter()
        .enumerate()
        .any(|(k, r)| (r - grid.roll(k)).abs() > 1e-12);
    if bad_rolls {
        return Err(Error::input(
            "model.table",
            format!("{path}: rolls are not 2πk/n"),
        ));
    }
    debug_assert_eq!(ENTRIES, 144);
    let table = WallTable::new(
        grid,
        values,
        adm.iter().map(|&a| a != 0).collect(),
        fingerprint,
        metadata,
    )
    .map_err(|e| Error::input("model.table", format!("{path}: {e}")))?;
    Ok((table, held_out))
}
