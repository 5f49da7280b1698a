//! The input schema: every key a config file (or a Python dict) may hold,
//! one struct per section with serde defaults and a doc per field (meaning,
//! unit, frame, default), unknown keys rejected. This module depends on
//! nothing but [`crate::error`]: its plain data types (the tail's
//! [`Handedness`] and [`TubeEnd`], the [`ActuationFrame`], the RFT
//! [`CoefficientSet`] and [`TailQuadrature`], [`MeshOptions`] and its
//! [`Solver`], the [`ChannelSpec`] and [`WallSpec`]) are what geometry and
//! hydro take once validated, so adding a key is one field here. Checks that
//! need the built geometry (a tail through the body, a swimmer touching its
//! channel) are made by [`crate::problem::Problem::from_config`], the one
//! entry point from a config to a validated problem. Presets are config
//! files ([`presets`]).
//!
//! ```toml
//! units = "si"                # optional: "si" or "dimensionless" (labels and plot scales)
//!
//! [fluid]
//! viscosity = 1.0e-3          # any consistent unit system
//!
//! [body]
//! shape = "sphere"            # or "spheroid", "capsule", "profile"
//! length = 0.82e-6            # D_x, along the swimming axis
//! diameter = 0.82e-6          # D_yz
//! # profile = [[-0.5, 0.0], [0.0, 0.4], [0.5, 0.0]]  # shape = "profile": [x, r] pole to pole
//!
//! [tail]
//! amplitude = 190e-9          # B_o
//! wavelength = 2.3e-6         # lambda
//! length = 6.2e-6             # L, axial length
//! radius = 12e-9              # r_t
//! handedness = "left"         # or "right"
//! ramp = 0.1                  # fraction of L
//! gap = 12e-9                 # clearance between body surface and tail surface
//! # end = "flat"              # tube ends: "round" (hemispherical caps, default) or "flat"
//!
//! [actuation]
//! frequency = 78.0            # f, Hz; omega = 2 pi f
//! frame = "lab"               # or "body"
//!
//! [model]
//! kind = "rft"                # or "improved-rft" (eq. 19 body block)
//! coefficients = "lighthill"  # or "gray-hancock"
//! dofs = "6"                  # "4", or a list such as "tx,ty,tz,rx"
//! upsilon_t = [1.0, 1.0, 1.0]
//! upsilon_r = [1.0, 1.0, 1.0]
//! # phase_angle_pi = 1.17     # improved-rft only: phi / pi
//! ```

pub mod actuation;
pub mod boundary;
pub mod external;
pub mod mesh;
pub mod model;
pub mod presets;
pub mod tail;
pub mod thermal;

pub use actuation::ActuationFrame;
pub use boundary::{ChannelSpec, WallSpec};
pub use external::{FieldConfig, FieldKind, GravityConfig, MagnetConfig, Part};
pub use mesh::{MeshOptions, Solver};
pub use model::{CoefficientSet, TailQuadrature};
pub use presets::Preset;
pub use tail::{Handedness, TubeEnd};
pub use thermal::ThermalConfig;

/// The message of a tail-only operation asked of a passive body.
pub const NO_TAIL: &str =
    "this needs a helical tail, and the config describes a passive body (no [tail] table)";

impl Config {
    /// `[tail]`, or an error naming it for a passive body.
    pub fn tail(&self) -> Result<&TailConfig> {
        self.tail
            .as_ref()
            .ok_or_else(|| Error::input("tail", NO_TAIL))
    }

    /// `[tail]` to change, or an error naming it for a passive body.
    pub fn tail_mut(&mut self) -> Result<&mut TailConfig> {
        self.tail
            .as_mut()
            .ok_or_else(|| Error::input("tail", NO_TAIL))
    }

    /// `[actuation]` to change, or an error naming it when there is none.
    pub fn actuation_mut(&mut self) -> Result<&mut ActuationConfig> {
        self.actuation
            .as_mut()
            .ok_or_else(|| Error::input("actuation", "this needs an [actuation] table"))
    }

    /// The unit system in words ([`Units::label`], or [`UNSTATED_UNITS`]).
    pub fn units_label(&self) -> &'static str {
        self.units.map_or(UNSTATED_UNITS, Units::label)
    }

    /// A warning when the config's sizes span more than
    /// [`UNIT_SLIP_RATIO`] (body length and diameter, the tail's
    /// amplitude, wavelength, length and radius, a channel's diameter, a
    /// wall's distance; not the tail's gap, which may be tiny): the sign of
    /// a unit slip, e.g. a body of 0.82 (m) with a tail of 6e-6 (m), which
    /// otherwise runs and "swims 41.92 pm/s". The fronts print it; the
    /// computation is not refused (a very slender design can be meant).
    pub fn unit_slip(&self) -> Option<String> {
        let mut sizes: Vec<(&str, f64)> = Vec::new();
        sizes.extend(self.body.length.map(|v| ("body.length", v)));
        sizes.extend(self.body.diameter.map(|v| ("body.diameter", v)));
        if let Some(t) = &self.tail {
            sizes.extend([
                ("tail.amplitude", t.amplitude),
                ("tail.wavelength", t.wavelength),
                ("tail.length", t.length),
                ("tail.radius", t.radius),
            ]);
        }
        sizes.extend(self.channel.map(|c| ("channel.diameter", c.diameter)));
        sizes.extend(self.wall.as_ref().map(|w| ("wall.distance", w.distance)));
        sizes.retain(|(_, v)| v.is_finite() && *v > 0.0);
        let lo = sizes.iter().min_by(|a, b| a.1.total_cmp(&b.1))?;
        let hi = sizes.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
        (hi.1 > UNIT_SLIP_RATIO * lo.1).then(|| {
            format!(
                "`{}` = {} and `{}` = {} differ by a factor {}: are they in the same unit? (a length in µm beside one in m runs, and gives nonsense)",
                hi.0,
                crate::error::num(hi.1),
                lo.0,
                crate::error::num(lo.1),
                match hi.1 / lo.1 {
                    r if r.is_finite() => format!("{r:.0e}"),
                    _ => "beyond 1e308".into(),
                }
            )
        })
    }
}

/// Sizes of one config further apart than this are reported as a possible
/// unit slip ([`Config::unit_slip`]): the presets span at most ~10³ (a
/// bacterium's 12 nm tail radius beside its 6 µm tail; a robot's 0.5 mm
/// tail radius beside its 35 mm channel).
pub const UNIT_SLIP_RATIO: f64 = 1e4;

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The unit system of a config's numbers (`units = "si"` or
/// `"dimensionless"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// m, s, Pa·s, Hz: outputs with SI prefixes (µm, µm/s, pN).
    Si,
    /// Lengths in body diameters `D`, times in periods `1/f`: outputs in `D`, `D·f`.
    Dimensionless,
}

impl Units {
    /// The system in words, as reports and plots label it (plots read it back
    /// with [`crate::output::units::System::from_label`]).
    pub fn label(self) -> &'static str {
        match self {
            Units::Si => "SI: m, Pa·s, Hz (speeds in m/s)",
            Units::Dimensionless => "dimensionless: body diameter = 1, f = 1 (speeds in D·f)",
        }
    }
}

/// Label of a config that states no `units`.
pub const UNSTATED_UNITS: &str = "as given in the config (any consistent system)";

/// The whole configuration file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// `units`: the unit system of every number in the file, `"si"` (m,
    /// Pa·s, Hz) or `"dimensionless"` (lengths in body diameters, times in
    /// periods). Optional: without it the numbers may be in any consistent
    /// system and outputs carry no units. It changes no computed number,
    /// only how reports and plots label and scale them. A top-level key,
    /// so it comes before the first `[table]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
    /// `[fluid]`: the fluid's viscosity (and density, for buoyancy).
    pub fluid: FluidConfig,
    /// `[body]`: the rigid axisymmetric body (the head, or a passive body).
    pub body: BodyConfig,
    /// `[tail]`: the helical tail; without it (and without `[actuation]`)
    /// the config describes a passive body.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tail: Option<TailConfig>,
    /// `[actuation]`: how the tail is turned (required with a `[tail]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuation: Option<ActuationConfig>,
    /// `[model]` (all keys optional).
    #[serde(default)]
    pub model: ModelConfig,
    /// `[channel]`: a cylindrical channel (boundary-integral model only);
    /// without it the fluid is unbounded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub channel: Option<ChannelSpec>,
    /// `[wall]`: a no-slip plane wall (boundary-integral model only; time
    /// stepping, since it breaks the axial symmetry). Not with a channel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<WallSpec>,
    /// `[mesh]`: boundary-integral resolution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshOptions>,
    /// `[thermal]`: thermal noise, for the commands that simulate it
    /// (`brownian`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal: Option<ThermalConfig>,
    /// `[magnet]`: a permanent magnetic moment on the body or the tail.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnet: Option<MagnetConfig>,
    /// `[field]`: a uniform magnetic field (lab frame), static, rotating or tabulated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<FieldConfig>,
    /// `[gravity]`: weight minus buoyancy on each part.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<GravityConfig>,
}

/// `[fluid]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FluidConfig {
    /// Dynamic viscosity `μ` (e.g. Pa·s). Velocities do not depend on it.
    #[schemars(extend("x-unit" = "Pa·s"))]
    pub viscosity: f64,
    /// Density `ρ` (kg/m³ in SI): the buoyancy under `[gravity]`, and the
    /// Reynolds number reports give.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "kg/m³"))]
    pub density: Option<f64>,
}

/// Body shapes accepted in configs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum ShapeName {
    /// Sphere.
    Sphere,
    /// Prolate spheroid.
    Spheroid,
    /// Cylinder with hemispherical caps.
    Capsule,
    /// Any axisymmetric body given by `profile = [[x, r], ...]`.
    Profile,
}

/// `[body]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    /// `"sphere"`, `"spheroid"` (prolate, along `x`), `"capsule"` or `"profile"`.
    pub shape: ShapeName,
    /// `D_x` (required for a spheroid; for a sphere optional and equal to the diameter).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m"))]
    pub length: Option<f64>,
    /// `D_{y,z}` (required except for a profile, where it is derived and,
    /// if given, must agree).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m"))]
    pub diameter: Option<f64>,
    /// Meridian points `[x, r]` from the `−x` pole to the `+x` pole (shape
    /// `"profile"` only): `x` increasing, `r ≥ 0`, `r = 0` at both ends.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "[m, m]"))]
    pub profile: Option<Vec<[f64; 2]>>,
    /// Mean density of the body (kg/m³ in SI; `[gravity]` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "kg/m³"))]
    pub density: Option<f64>,
    /// Centre of mass relative to the body's centroid, body frame (length;
    /// `[gravity]` only; default on the centroid): a bottom-heavy body's
    /// weight and buoyancy then make a restoring torque.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m"))]
    pub centre_of_mass_offset: Option<[f64; 3]>,
}

fn default_ramp() -> f64 {
    0.1
}
fn default_left() -> Handedness {
    Handedness::Left
}

/// `[tail]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TailConfig {
    /// Helix amplitude `B₀`: the radius of the centreline's helix at full
    /// amplitude (eq. 4).
    #[schemars(extend("x-unit" = "m"))]
    pub amplitude: f64,
    /// Helix pitch (wavelength) `λ` along the axis (eq. 4).
    #[schemars(extend("x-unit" = "m"))]
    pub wavelength: f64,
    /// Axial length `L` of the tail, ramp included (eq. 4).
    #[schemars(extend("x-unit" = "m"))]
    pub length: f64,
    /// Tube radius `r_t` of the tail's filament.
    #[schemars(extend("x-unit" = "m"))]
    pub radius: f64,
    /// `"left"` (the paper's, default) or `"right"`: the sign `h` of eq. (4).
    #[serde(default = "default_left")]
    pub handedness: Handedness,
    /// Length of the linear amplitude ramp at the joint, as a fraction of
    /// `L`: the amplitude grows as `B₀ min(1, s/(ramp·L))` from the tail's
    /// start (eq. 4, the paper's `min(1, χ/0.1)`; default 0.1). `0` is a
    /// uniform helix: accepted for a magnetic swimmer (body and tail rigidly
    /// joined) and for a tail alone (`resistance --part tail`), refused for
    /// a tail a motor turns on the axis (it would start off the shaft).
    #[serde(default = "default_ramp")]
    #[schemars(extend("x-unit" = "1"))]
    pub ramp: f64,
    /// Clearance between body and tail surfaces (default `r_t`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m"))]
    pub gap: Option<f64>,
    /// Tube ends: `"round"` (hemispherical caps, the default) or `"flat"`
    /// (end faces perpendicular to the centreline).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end: Option<TubeEnd>,
    /// Mean density of the tail (kg/m³ in SI; `[gravity]` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "kg/m³"))]
    pub density: Option<f64>,
}

/// How the tail is turned.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default,
)]
#[serde(rename_all = "lowercase")]
pub enum ActuationKind {
    /// A motor between body and tail (default): a fixed rate
    /// (`frequency`), a fixed torque (`torque`) or a torque–speed curve
    /// (`torque_speed`).
    #[default]
    Motor,
    /// No motor: body and tail are joined rigidly and the `[field]` turns
    /// the `[magnet]` (an artificial bacterial flagellum).
    Magnetic,
}

impl ActuationKind {
    /// Whether this is the default, a motor (left out when serialised).
    pub fn is_motor(&self) -> bool {
        *self == ActuationKind::Motor
    }
}

/// `[actuation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuationConfig {
    /// `"motor"` (default) or `"magnetic"`.
    #[serde(default, skip_serializing_if = "ActuationKind::is_motor")]
    pub kind: ActuationKind,
    /// Motor at a fixed rate: frequency `f` (Hz in SI); `ω = 2πf`.
    /// Negative reverses the motor. A motor takes exactly one of
    /// `frequency`, `torque`, `torque_speed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "Hz"))]
    pub frequency: Option<f64>,
    /// Where a fixed rate is prescribed (default `lab`).
    #[serde(default)]
    pub frame: ActuationFrame,
    /// Motor at a fixed torque on the tail about `+x` (N·m in SI; the body
    /// feels the opposite torque); the rate follows from the balance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "N·m"))]
    pub torque: Option<f64>,
    /// Motor on a torque–speed curve: `[[rate_hz, torque], ...]`, rates
    /// (Hz, the motor's rate relative to the body) strictly increasing,
    /// linear between points and along the end segments beyond them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "[Hz, N·m]"))]
    pub torque_speed: Option<Vec<[f64; 2]>>,
}

/// Hydrodynamic model kinds.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default,
)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// Classic RFT: eq. (3) tail, eq. (7) body.
    #[default]
    Rft,
    /// RFT with the HI body block of eq. (19).
    ImprovedRft,
    /// The wall table: the boundary-integral
    /// resistance above a plane wall, tabulated by `heliswim wall-table
    /// build` and interpolated (`model.table`; needs `[wall]`).
    WallTable,
}

fn default_dofs() -> String {
    "6".into()
}
fn ones() -> [f64; 3] {
    [1.0; 3]
}

/// `[model]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// `"rft"` (default; eqs. 3 and 7), `"improved-rft"` (the body block of
    /// eq. 19) or `"wall-table"` (needs `[wall]` and `model.table`).
    #[serde(default)]
    pub kind: ModelKind,
    /// RFT local drag coefficients: `"lighthill"` (default) or `"gray-hancock"`.
    #[serde(default)]
    pub coefficients: CoefficientSet,
    /// Free degrees of freedom: `"6"` (default), `"4"` (the paper's
    /// `tx, rx, ty, tz`), or a list such as `"tx,ty,tz,rx"`; frozen ones
    /// are held by a constraint wrench (reported).
    #[serde(default = "default_dofs")]
    pub dofs: String,
    /// Translational HI factors `Υ_T` (x, y, z) multiplying the body's
    /// translational resistance (eq. 19; default 1).
    #[serde(default = "ones")]
    #[schemars(extend("x-unit" = "1"))]
    pub upsilon_t: [f64; 3],
    /// Rotational HI factors `Υ_R` (x, y, z) multiplying the body's
    /// rotational resistance (eq. 19; default 1).
    #[serde(default = "ones")]
    #[schemars(extend("x-unit" = "1"))]
    pub upsilon_r: [f64; 3],
    /// HI phase angle `φ/π` (improved-rft only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "1"))]
    pub phase_angle_pi: Option<f64>,
    /// HI coefficient table (CSV of `heliswim sweep --model hi`) to
    /// interpolate `Υ_{T,x}`, `Υ_{T,yz}`, `Υ_{R,x}`, `φ` from (improved-rft only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hi_table: Option<String>,
    /// Tail quadrature (default 8 nodes × 4 panels per wavelength).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quadrature: Option<TailQuadrature>,
    /// Wall table file (`.npz` of `heliswim wall-table build`) for
    /// `kind = "wall-table"`; it must have been built for this config's
    /// body, tail and mesh (checked by fingerprint). `[wall]` gives the
    /// initial placement.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
}

impl Default for ModelConfig {
    fn default() -> Self {
        ModelConfig {
            kind: ModelKind::Rft,
            coefficients: CoefficientSet::Lighthill,
            dofs: default_dofs(),
            upsilon_t: ones(),
            upsilon_r: ones(),
            phase_angle_pi: None,
            hi_table: None,
            quadrature: None,
            table: None,
        }
    }
}

impl Config {
    /// Parse TOML text. `origin` names the source in messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e: toml::de::Error| {
            // One line: position, enclosing [table], and the parser's message.
            let msg = e.message().replace('\n', " ");
            let message = match e.span() {
                Some(span) => {
                    let before = &text[..span.start.min(text.len())];
                    let line = before.matches('\n').count() + 1;
                    let table = before
                        .lines()
                        .rev()
                        .map(str::trim)
                        .find(|l| l.starts_with('[') && l.ends_with(']'));
                    // The key on the offending line (`key = value`), named
                    // with its table as a dotted field (`fluid.viscosity`).
                    let line_text = text[before.rfind('\n').map_or(0, |i| i + 1)..]
                        .lines()
                        .next()
                        .unwrap_or("")
                        .trim();
                    let key = line_text
                        .split_once('=')
                        .map(|(k, _)| k.trim().trim_matches('"'))
                        .filter(|k| !k.is_empty() && !k.starts_with('['));
                    let field = match (table, key) {
                        (Some(t), Some(k)) => {
                            Some(format!("{}.{k}", t.trim_matches(|c| c == '[' || c == ']')))
                        }
                        (None, Some(k)) => Some(k.to_string()),
                        _ => None,
                    };
                    let msg = explain(&msg);
                    // The offending line is itself a table header (`[tial]`):
                    // name that table, not the one before it.
                    if let Some(header) = line_text
                        .strip_prefix('[')
                        .and_then(|l| l.split(']').next())
                        .map(|h| h.trim_matches(['[', ' ']))
                    {
                        return Error::ConfigFile {
                            path: origin.to_string(),
                            message: format!(
                                "line {line}, table `[{header}]`: {}",
                                msg.replacen("unknown key", "unknown table", 1)
                            ),
                        };
                    }
                    match (field, table) {
                        (Some(f), _) => format!("line {line}, `{f}`: {msg}"),
                        (None, Some(t)) => format!("line {line}, in {t}: {msg}"),
                        (None, None) => format!("line {line}: {msg}"),
                    }
                }
                None => msg,
            };
            Error::ConfigFile {
                path: origin.to_string(),
                message,
            }
        })
    }

    /// A config from a TOML table built in memory (e.g. from a Python
    /// dict): every error names its dotted key (`tail.amplitude`), with no
    /// line numbers of a text the user never saw.
    pub fn from_table(t: toml::Table) -> Result<Self> {
        serde_path_to_error::deserialize(toml::Value::Table(t)).map_err(|e| {
            let path = e.path().to_string();
            let raw = e.inner().message().replace('\n', " ");
            // A missing key is reported at its table: name the key itself.
            let field = match raw
                .strip_prefix("missing field `")
                .and_then(|r| r.split('`').next())
            {
                Some(k) if path == "." || path.is_empty() => k.to_string(),
                Some(k) => format!("{path}.{k}"),
                None if path == "." || path.is_empty() => "config".to_string(),
                None => path,
            };
            Error::input(field, explain(&raw))
        })
    }

    /// Read and parse a TOML file.
    pub fn from_file(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::ConfigFile {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Serialize to TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("config serializes")
    }
}

/// A serde message in plain words (`expected a number`, not `expected
/// f64`; `unknown key`), with the closest allowed name when it names an
/// unknown key, table or value (`did you mean `tail`?`).
pub fn explain(msg: &str) -> String {
    let mut m = msg.to_string();
    for (from, to) in [
        ("expected f64", "expected a number"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected i64", "expected a whole number"),
        ("expected a boolean", "expected true or false"),
        ("expected a sequence", "expected a list"),
        ("expected a map", "expected a table"),
        ("unknown field", "unknown key"),
        ("missing field", "missing key"),
        ("unknown variant", "unknown value"),
    ] {
        m = m.replace(from, to);
    }
    if let Some(s) = suggestion(msg) {
        m.push_str(&format!("; did you mean `{s}`?"));
    }
    m
}

/// The allowed name closest to the unknown one in `unknown field `x`,
/// expected one of `a`, `b`` (or `unknown variant`), if any is close: at
/// most a third of its letters changed (Damerau–Levenshtein, `strsim`),
/// at least one allowed.
fn suggestion(msg: &str) -> Option<String> {
    let rest = msg
        .strip_prefix("unknown field `")
        .or_else(|| msg.strip_prefix("unknown variant `"))?;
    let (bad, rest) = rest.split_once('`')?;
    let allowed: Vec<&str> = rest.split('`').skip(1).step_by(2).collect();
    let best = allowed
        .iter()
        .map(|a| (strsim::damerau_levenshtein(bad, a), *a))
        .min()?;
    let limit = (bad.chars().count() / 3).max(1);
    (best.0 <= limit && best.1 != bad).then(|| best.1.to_string())
}

/// The config's JSON Schema (draft 2020-12), generated from this module's
/// types and their doc comments: every table and key with its type, allowed
/// values, default and description. `heliswim schema` prints it (editors
/// such as taplo validate and complete TOML with it); the guide's config
/// reference is rendered from it, so a key's doc lives only here.
///
/// ```
/// let s = heliswim::config::schema();
/// let fluid = &s["$defs"]["FluidConfig"]["properties"]["viscosity"];
/// assert_eq!(fluid["x-unit"], "Pa·s");
/// assert!(s["required"].as_array().unwrap().iter().any(|k| k == "body"));
/// ```
pub fn schema() -> serde_json::Value {
    serde_json::to_value(schemars::schema_for!(Config)).expect("a JSON Schema serialises")
}

#[cfg(test)]
mod message_tests {
    use super::*;

    #[test]
    fn misspellings_get_a_suggestion_and_plain_words() {
        assert_eq!(
            explain("unknown field `tial`, expected one of `fluid`, `body`, `tail`"),
            "unknown key `tial`, expected one of `fluid`, `body`, `tail`; did you mean `tail`?"
        );
        assert!(
            explain("unknown field `zzzz`, expected one of `fluid`, `tail`").ends_with("`tail`")
        );
        assert_eq!(
            explain("invalid type: string \"x\", expected f64"),
            "invalid type: string \"x\", expected a number"
        );
        assert!(
            explain("unknown variant `lft`, expected `left` or `right`")
                .ends_with("did you mean `left`?")
        );
    }
}
