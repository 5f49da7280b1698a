//! Error type shared by the whole library.
//!
//! Every user-facing failure carries the name of the offending input field
//! (for example `tail.radius`) so that the CLI can print one clear message.

use thiserror::Error;

/// Errors reported by heliswim.
#[derive(Debug, Error)]
pub enum Error {
    /// An input value is out of range, non-finite or inconsistent.
    #[error("invalid input `{field}`: {message}")]
    Input {
        /// Dotted name of the field, as it appears in the TOML config.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// The configuration file could not be read or parsed.
    #[error("config file {path}: {message}")]
    ConfigFile {
        /// Path of the file.
        path: String,
        /// Parser message (names the key and line).
        message: String,
    },
    /// A preset name that does not exist.
    #[error("unknown preset `{name}`; available presets: {available}")]
    UnknownPreset {
        /// Name that was asked for.
        name: String,
        /// Comma-separated list of known presets.
        available: String,
    },
    /// A linear system that has no unique solution.
    #[error("singular system: {0}")]
    Singular(String),
    /// A computed quantity is NaN or infinite.
    #[error("non-finite result: {0}")]
    NonFinite(String),
    /// An iterative method (root finder, integrator) failed.
    #[error("{0}")]
    NoConvergence(String),
    /// Writing output failed.
    #[error("output: {0}")]
    Output(String),
    /// The swimmer reached an impossible configuration during a run (it
    /// touched a wall, left the channel): a genuine stop, not a bad input.
    #[error("contact: {0}")]
    Contact(String),
    /// A problem too large for the machine (memory estimate above the limit).
    #[error("too large: {0}")]
    TooLarge(String),
    /// The caller asked the work to stop (e.g. Ctrl-C).
    #[error("interrupted")]
    Cancelled,
}

impl Error {
    /// Shorthand for [`Error::Input`].
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A number as messages quote it: the shortest digits that read back to
/// the same `f64` (Rust's formatting), in exponent form outside
/// `[1e-3, 1e6)` (`1.2e-8`, not `0.000000012`; `78`, not `78.0000000002`
/// unless those digits are in the value).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Result alias used throughout heliswim.
pub type Result<T> = std::result::Result<T, Error>;

/// Check that a scalar input is finite and strictly positive.
pub fn positive(field: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::input(
            field,
            format!("must be finite (got {})", num(value)),
        ));
    }
    if value <= 0.0 {
        return Err(Error::input(
            field,
            format!("must be positive (got {})", num(value)),
        ));
    }
    Ok(value)
}

/// Check that a scalar input is finite.
pub fn finite(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::input(
            field,
            format!("must be finite (got {})", num(value)),
        ))
    }
}

/// Check that a scalar input is finite and non-negative.
pub fn non_negative(field: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::input(
            field,
            format!("must be finite (got {})", num(value)),
        ));
    }
    if value < 0.0 {
        return Err(Error::input(
            field,
            format!("must be non-negative (got {})", num(value)),
        ));
    }
    Ok(value)
}

/// Check that every entry of a computed slice is finite.
pub fn all_finite(what: &str, values: &[f64]) -> Result<()> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite(what.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_read_back_exactly() {
        assert_eq!(num(-1.2e-8), "-1.2e-8");
        assert_eq!(num(0.25), "0.25");
        assert_eq!(num(78.0), "78");
        assert_eq!(num(4.518321e-7), "4.518321e-7");
        assert_eq!(num(2.5e7), "2.5e7");
        for v in [1.0 / 3.0, 8.2e-7 * 1.0000001, -6.02e23] {
            assert_eq!(num(v).parse::<f64>().unwrap(), v);
        }
        let e = positive("tail.radius", -0.000000012)
            .unwrap_err()
            .to_string();
        assert!(e.ends_with("(got -1.2e-8)"), "{e}");
    }
}
