//! VTK XML files for ParaView: UnstructuredGrid (`.vtu`) for both the solved
//! surfaces (one quadrilateral per panel, cell data) and the flow on a plane
//! (the grid's quadrilaterals, point data) or at scattered points (vertex
//! cells). ASCII encoding, `Float64` data, `nan` where a point is inside a
//! part.
//!
//! Written by hand: the format is a few tags around number lists, and the
//! Rust VTK crate (vtkio 0.6) is no longer maintained. `.vtu` rather than
//! `.vtp`/`.vts` because it is the XML format meshio (5.3) reads, so the
//! files are read back in the Python tests.

use crate::error::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// A named data array: `components` values per point or cell, interleaved.
#[derive(Debug, Clone)]
pub struct DataArray<'a> {
    /// Name shown in ParaView.
    pub name: &'a str,
    /// Values per entry (1 scalar, 3 vector).
    pub components: usize,
    /// `components × entries` values.
    pub values: &'a [f64],
}

fn write_array(s: &mut String, a: &DataArray<'_>) {
    let _ = writeln!(
        s,
        "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">",
        a.name, a.components
    );
    for chunk in a.values.chunks(a.components.max(1) * 4) {
        s.push_str("          ");
        for v in chunk {
            // VTK's ASCII reader takes `nan`; keep the full precision.
            if v.is_finite() {
                let _ = write!(s, "{v:e} ");
            } else {
                s.push_str("nan ");
            }
        }
        s.push('\n');
    }
    s.push_str("        </DataArray>\n");
}

fn check(arrays: &[DataArray<'_>], n: usize, what: &str) -> Result<()> {
    for a in arrays {
        if a.components == 0 || a.values.len() != a.components * n {
            return Err(Error::Output(format!(
                "vtk: array `{}` has {} values for {n} {what} × {} components",
                a.name,
                a.values.len(),
                a.components
            )));
        }
    }
    Ok(())
}

fn save(path: &Path, s: &str) -> Result<()> {
    std::fs::write(path, s).map_err(|e| Error::Output(format!("{}: {e}", path.display())))
}

/// Check a VTK output path's extension before any work is done.
pub fn check_extension(path: &Path, ext: &str, flag: &str) -> Result<()> {
    let ok = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case(ext));
    if ok {
        crate::output::check_writable(path, flag)
    } else {
        Err(Error::input(
            flag,
            format!("`{}` must end in .{ext}", path.display()),
        ))
    }
}

/// Cells of an unstructured grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cells<'a> {
    /// One vertex cell per point (scattered points).
    Vertices,
    /// Quadrilaterals, four point indices each.
    Quads(&'a [[usize; 4]]),
}

/// Point or cell data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attach {
    /// One entry per point.
    Points,
    /// One entry per cell.
    Cells,
}

/// A VTK XML UnstructuredGrid (`.vtu`: ParaView and meshio read it).
pub fn write_unstructured(
    path: &Path,
    points: &[[f64; 3]],
    cells: Cells<'_>,
    data: &[DataArray<'_>],
    attach: Attach,
) -> Result<()> {
    let np = points.len();
    let (conn, vtk_type, per): (Vec<usize>, u8, usize) = match cells {
        Cells::Vertices => ((0..np).collect(), 1, 1),
        Cells::Quads(q) => {
            if q.iter().flatten().any(|&i| i >= np) {
                return Err(Error::Output("vtk: a quad names a missing point".into()));
            }
            (q.iter().flatten().copied().collect(), 9, 4)
        }
    };
    let nc = conn.len() / per;
    match attach {
        Attach::Points => check(data, np, "points")?,
        Attach::Cells => check(data, nc, "cells")?,
    }
    let mut s = String::with_capacity(100 * np + 60 * nc + 1000);
    let _ = writeln!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"{np}\" NumberOfCells=\"{nc}\">"
    );
    s.push_str("      <Points>\n");
    let pts: Vec<f64> = points.iter().flatten().copied().collect();
    write_array(
        &mut s,
        &DataArray {
            name: "Points",
            components: 3,
            values: &pts,
        },
    );
    s.push_str("      </Points>\n      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for c in conn.chunks(per) {
        s.push_str("         ");
        for i in c {
            let _ = write!(s, " {i}");
        }
        s.push('\n');
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for k in 0..nc {
        let _ = writeln!(s, "          {}", per * (k + 1));
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for _ in 0..nc {
        let _ = writeln!(s, "          {vtk_type}");
    }
    s.push_str("        </DataArray>\n      </Cells>\n");
    let tag = match attach {
        Attach::Points => "PointData",
        Attach::Cells => "CellData",
    };
    let _ = writeln!(s, "      <{tag}>");
    for a in data {
        write_array(&mut s, a);
    }
    let _ = writeln!(s, "      </{tag}>");
    s.push_str("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    save(path, &s)
}
