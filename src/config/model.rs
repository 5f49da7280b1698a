//! The RFT model's choices: local coefficients and the tail quadrature.

use serde::{Deserialize, Serialize};

/// Which local resistance coefficients to use for the tail.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default,
)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum CoefficientSet {
    /// Lighthill (1976), eqs. (5)–(6) of the paper:
    /// `c_t = 2πμ / ln(0.18 λ/(α r_t))`, `c_{n,b} = 4πμ / (ln(0.18 λ/(α r_t)) + 1/2)`.
    /// `λ/α` is the wavelength measured along the filament.
    #[default]
    Lighthill,
    /// Gray & Hancock (1955, J. Exp. Biol. 32, 802):
    /// `c_t = 2πμ / (ln(2λ/r_t) − 1/2)`, `c_{n,b} = 4πμ / (ln(2λ/r_t) + 1/2)`,
    /// with `λ` the axial wavelength.
    GrayHancock,
}

/// Composite Gauss–Legendre quadrature along the tail.
///
/// The interval is split at the end of the amplitude ramp (`s = ramp·L`,
/// where `dB/ds` jumps); each piece is cut into panels no longer than
/// `λ / panels_per_wavelength` axially, each integrated with
/// `nodes_per_panel` Gauss points. The integrand is analytic on each piece,
/// so the error falls exponentially with `nodes_per_panel`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TailQuadrature {
    /// Gauss points per panel.
    #[schemars(extend("x-unit" = "count"))]
    pub nodes_per_panel: usize,
    /// Panels per axial wavelength.
    #[schemars(extend("x-unit" = "count"))]
    pub panels_per_wavelength: usize,
}

impl Default for TailQuadrature {
    /// 8 points × 4 panels per wavelength: converged to ~1e-13 relative for the
    /// paper's geometries (see the convergence test).
    fn default() -> Self {
        TailQuadrature {
            nodes_per_panel: 8,
            panels_per_wavelength: 4,
        }
    }
}
