//! The `presets` command: every case of the paper as a named configuration.

use crate::config::presets;
use crate::error::Result;
use serde::Serialize;

/// One preset in the list.
#[derive(Debug, Clone, Serialize)]
pub struct PresetInfo {
    /// Name used on the command line and in Python.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Where its numbers come from.
    pub source: &'static str,
    /// Its unit system.
    pub units: &'static str,
}

/// `heliswim presets list`.
pub fn list() -> Vec<PresetInfo> {
    presets::all()
        .iter()
        .map(|p| PresetInfo {
            name: p.name,
            description: p.description,
            source: p.source,
            units: p.units,
        })
        .collect()
}

/// `heliswim presets show NAME`: the preset's file (a commented TOML config).
pub fn show(name: &str) -> Result<String> {
    Ok(presets::get(name)?.text.to_string())
}
