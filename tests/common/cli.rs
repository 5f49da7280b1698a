//! Running the `heliswim` binary from integration tests.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Run the binary under test with `args`.
pub fn heliswim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(args)
        .output()
        .expect("runs")
}

/// A file path in this test binary's scratch folder `heliswim-GROUP-PID`.
pub fn scratch(group: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heliswim-{group}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}
