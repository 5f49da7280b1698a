//! The actuation convention.

use serde::{Deserialize, Serialize};

/// Where the tail's spin rate `ω` is prescribed.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default,
)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum ActuationFrame {
    /// Tail spins at `ω` about `x` in the lab frame; body counter-rotation free (default).
    #[default]
    Lab,
    /// Tail spins at `ω` relative to the body (motor rate).
    Body,
}
