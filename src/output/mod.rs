//! Output: CSV tables, plots, VTK files and the report's HTML page. The top
//! of the crate's data flow (config → problem → model → solve → analyses →
//! output): writers take plain series and reports, compute no physics, and
//! never import the analyses (`scripts/check-modules` checks the graph).

pub mod csv;
pub mod html;
pub mod plot;
pub mod units;
pub mod vtk;

use crate::error::{Error, Result};
use std::path::Path;

/// Check, before any work is done, that `path` (given with `flag`) can be
/// written: its folder exists and the file can be opened for writing. A
/// file this creates is removed again, so a refused run leaves nothing
/// behind; an existing file is opened without truncation, so it is not
/// touched. The message names the flag and the path.
pub fn check_writable(path: &Path, flag: &str) -> Result<()> {
    if path.as_os_str().is_empty() {
        return Err(Error::input(flag, "an empty path"));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(Error::input(
            flag,
            format!(
                "cannot write `{}`: the folder `{}` does not exist",
                path.display(),
                dir.display()
            ),
        ));
    }
    if path.is_dir() {
        return Err(Error::input(
            flag,
            format!("cannot write `{}`: it is a folder", path.display()),
        ));
    }
    let existed = path.exists();
    match std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)
    {
        Ok(_) => {
            if !existed {
                // Best effort: the probe file is empty either way.
                let _ = std::fs::remove_file(path);
            }
            Ok(())
        }
        Err(e) => Err(Error::input(
            flag,
            format!("cannot write `{}`: {e}", path.display()),
        )),
    }
}
