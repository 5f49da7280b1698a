//! The validated domain object ([`Problem`]) and the model factory
//! ([`ModelSpec`] → `Box<dyn Hydrodynamics>`).
//!
//! Data flows one way: [`Config`] (the TOML schema, [`crate::config`]) →
//! [`Problem`] (every field checked, geometry built) → a hydrodynamic model
//! ([`Problem::model`]) → the force-free solve and the analyses. Validation
//! performs no I/O and no boundary-integral solve.

mod external;

use crate::config::{Config, ModelKind, ShapeName};
use crate::error::{Error, Result, positive};
use crate::external::ExternalLoads;
use crate::geometry::{Body, Swimmer};
use crate::hydro::Hydrodynamics;
use crate::hydro::bem::swimmer::{BemModel, ChannelSpec, MeshOptions, WallSpec};
use crate::hydro::rft::{RftModel, RftOptions};
use crate::swim::{Actuation, DofMask};
use serde::Serialize;
use std::f64::consts::PI;

/// HI coefficients (eqs. 15–19) supplied to an improved-RFT problem, e.g.
/// interpolated from a surrogate table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HiValues {
    /// `Υ_{T,x}`.
    pub upsilon_t_x: f64,
    /// `Υ_{T,yz}`.
    pub upsilon_t_lateral: f64,
    /// `Υ_{R,x}`.
    pub upsilon_r_x: f64,
    /// `φ` (rad).
    pub phase_angle: f64,
}

/// Which hydrodynamic model to build from a problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelSpec {
    /// Resistive force theory as the problem's `[model]` says: classic
    /// (eqs. 3, 7) or improved (eq. 19 body block).
    Rft,
    /// The boundary-integral model (assembles and solves once).
    Bem,
}

impl ModelSpec {
    /// Parse `"rft"`, `"improved-rft"` (both RFT, the problem's options decide) or `"bem"`.
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "rft" | "improved-rft" => Ok(ModelSpec::Rft),
            "bem" => Ok(ModelSpec::Bem),
            other => Err(Error::input(
                field,
                format!("unknown model `{other}`; use rft, improved-rft or bem"),
            )),
        }
    }
}

/// A validated problem: geometry, fluid, model options, actuation, DOFs.
#[derive(Debug, Clone)]
pub struct Problem {
    /// Geometry.
    pub swimmer: Swimmer,
    /// Viscosity.
    pub viscosity: f64,
    /// Density, if given.
    pub density: Option<f64>,
    /// RFT options.
    pub rft: RftOptions,
    /// Actuation.
    pub actuation: Actuation,
    /// Free DOFs.
    pub dofs: DofMask,
    /// The drive's frequency `f` (turns per time unit): the motor's
    /// prescribed rate, a rotating field's frequency for a magnetic or
    /// passive swimmer; 0 when no period is known before solving (a motor
    /// at a fixed torque or on a curve, a static field, no field).
    pub frequency: f64,
    /// External loads (`[magnet]` + `[field]`, `[gravity]`); a `"table"`
    /// field is filled in by [`crate::app::problem`], which reads the file.
    pub loads: ExternalLoads,
    /// `field.table` of a table field, until it is read.
    pub field_table: Option<String>,
    /// Channel (boundary-integral model only).
    pub channel: Option<ChannelSpec>,
    /// Plane wall (boundary-integral time stepping only).
    pub wall: Option<WallSpec>,
    /// Boundary-integral mesh.
    pub mesh: MeshOptions,
    /// Thermal noise (`[thermal]`), if the config has it.
    pub thermal: Option<Thermal>,
    /// `model.kind`.
    pub kind: ModelKind,
    /// The wall table of `kind = "wall-table"`, once loaded (by
    /// [`crate::app::problem`], which checks its fingerprint).
    pub wall_table: Option<std::sync::Arc<crate::hydro::wall_table::WallTable>>,
}

/// Validated `[thermal]` ([`crate::config::ThermalConfig`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Thermal {
    /// `k_B T` (force × length in the config's units; J in SI).
    #[serde(rename = "kT")]
    pub kt: f64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Tumbles per unit time (0: none).
    pub tumble_rate: f64,
}

/// Whether a motor-driven tail must be attached to the motor's shaft on
/// the body's axis: its centreline must then start on the axis, which needs
/// an amplitude ramp (`tail.ramp > 0`, eq. 4 of the paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attachment {
    /// The swimmer as a whole, its tail turned by the motor (the default).
    Motor,
    /// A part alone in the fluid (`resistance --part body|tail`): nothing
    /// to attach to, any ramp accepted.
    None,
}

impl Problem {
    /// Put `field` in place of the config's (a table read from its file, a
    /// frequency changed by an analysis): the loads' field, and for a
    /// rigid swimmer the drive frequency that sets its period. A magnetic
    /// actuation refuses a field that is zero at all times.
    pub fn set_field(&mut self, field: crate::external::Field) -> Result<()> {
        let magnetic =
            self.actuation.law == crate::swim::MotorLaw::Rigid && self.swimmer.tail.is_some();
        if magnetic && field.max_strength() == 0.0 {
            return Err(Error::input(
                "field",
                "is zero at all times: a magnetic actuation needs a field to turn the magnet",
            ));
        }
        if self.actuation.law == crate::swim::MotorLaw::Rigid {
            let f = field.frequency().unwrap_or(0.0);
            self.frequency = f;
            self.actuation.omega = 2.0 * PI * f;
        }
        self.loads.field = Some(field);
        self.field_table = None;
        Ok(())
    }

    /// Build the RFT model (classic or improved). RFT is a free-space model:
    /// a `[wall]` is refused (the answer would be the free-space one,
    /// silently). A `[channel]` is kept for the boundary-integral model and
    /// stated in every report (`conventions.domain`): the paper's own RFT
    /// runs beside its channel CFD, and improved-RFT factors fitted in a
    /// channel carry its effect.
    pub fn rft_model(&self) -> Result<RftModel> {
        if self.wall.is_some() {
            return Err(Error::input(
                "wall",
                "resistive force theory has no [wall]: its answer would be the free-space one with the [wall] ignored; near a wall use kind = \"wall-table\" (a table from `heliswim wall-table build`) or `heliswim bem --time-stepping`, or remove [wall] for free-space numbers",
            ));
        }
        if self.kind == ModelKind::WallTable {
            return Err(Error::input(
                "model.kind",
                "\"wall-table\" is a model of the swimmer above a wall for `heliswim trajectory` and `heliswim wall-orbit` (Python hs.trajectory, hs.wall_orbit); this command needs kind = \"rft\" or \"improved-rft\"",
            ));
        }
        RftModel::new(&self.swimmer, self.viscosity, self.rft)
    }

    /// Build the boundary-integral model (assembles and solves; seconds for
    /// thousands of panels).
    pub fn bem_model(&self) -> Result<BemModel> {
        if self.wall.is_some() {
            return Err(Error::input(
                "wall",
                "a plane wall breaks the rotation symmetry that the one-solve-per-period model needs: time-step instead (`heliswim bem --time-stepping`, Python `hs.bem(..., time_stepping=True)`) or compute matrices with `heliswim resistance`",
            ));
        }
        BemModel::new(
            &self.swimmer,
            self.viscosity,
            &self.mesh,
            self.channel.as_ref(),
        )
    }

    /// The wall table model (`kind = "wall-table"`, table loaded, `[wall]`
    /// giving the lab-frame plane).
    pub fn wall_table_model(&self) -> Result<crate::hydro::wall_table::WallTableModel> {
        let table = self.wall_table.clone().ok_or_else(|| {
            Error::input(
                "model.table",
                "the wall table must be loaded first (heliswim::app::problem loads it)",
            )
        })?;
        let wall = self
            .wall
            .as_ref()
            .ok_or_else(|| Error::input("wall", "kind = \"wall-table\" needs a [wall] table"))?;
        Ok(crate::hydro::wall_table::WallTableModel::new(
            table,
            crate::hydro::bem::swimmer::check_wall(&self.swimmer, wall)?,
            self.viscosity,
        ))
    }

    /// Reynolds number `ρ U L / μ` at speed `speed`, with `L` the swimmer's
    /// axial length (body and tail); `None` without a density.
    pub fn reynolds_number(&self, speed: f64) -> Option<f64> {
        let (x0, x1) = self.swimmer.axial_extent();
        self.density
            .map(|rho| rho * speed.abs() * (x1 - x0) / self.viscosity)
    }

    /// Build a model (the factory). The boundary-integral model assembles and
    /// solves (seconds for thousands of panels).
    pub fn model(&self, spec: ModelSpec) -> Result<Box<dyn Hydrodynamics + Send + Sync>> {
        Ok(match spec {
            ModelSpec::Rft if self.kind == ModelKind::WallTable => {
                Box::new(self.wall_table_model()?)
            }
            ModelSpec::Rft => Box::new(self.rft_model()?),
            ModelSpec::Bem => Box::new(self.bem_model()?),
        })
    }

    /// Validate every field of `config` and build the problem. `hi` carries
    /// the HI coefficients of an improved-RFT model read from a surrogate
    /// table (`model.hi_table`); the table is loaded by the caller (see
    /// [`crate::app::problem`]), never here, so that validation does no I/O.
    pub fn from_config(config: &Config, hi: Option<&HiValues>) -> Result<Problem> {
        Self::from_config_with(config, hi, Attachment::Motor)
    }

    /// [`Problem::from_config`] for a use where the tail need not meet a
    /// motor shaft on the axis ([`Attachment::None`]: a body or a tail alone
    /// in the fluid), so a uniform helix (`tail.ramp = 0`) is accepted.
    pub fn from_config_with(
        config: &Config,
        hi: Option<&HiValues>,
        attachment: Attachment,
    ) -> Result<Problem> {
        let this = config;
        let mu = positive("fluid.viscosity", this.fluid.viscosity)?;
        if let Some(rho) = this.fluid.density {
            positive("fluid.density", rho)?;
        }
        let body = body_from_config(&this.body)?;
        let (swimmer, actuation, f) = external::swimmer_and_actuation(this, body, attachment)?;
        let loads = external::loads(this, &swimmer)?;
        let m = &this.model;
        let dofs = DofMask::parse(&m.dofs)?;
        let mut upsilon_t = m.upsilon_t;
        let mut upsilon_r = m.upsilon_r;
        match (m.kind, &m.table, &this.wall) {
            (ModelKind::WallTable, None, _) => {
                return Err(Error::input(
                    "model.table",
                    "required for kind = \"wall-table\": the .npz of `heliswim wall-table build`",
                ));
            }
            (ModelKind::WallTable, Some(_), None) => {
                return Err(Error::input(
                    "wall",
                    "kind = \"wall-table\" needs a [wall] table (the initial placement above the wall)",
                ));
            }
            (ModelKind::Rft | ModelKind::ImprovedRft, Some(_), _) => {
                return Err(Error::input(
                    "model.table",
                    "only used with kind = \"wall-table\"",
                ));
            }
            _ => {}
        }
        let phase_angle = match (m.kind, m.phase_angle_pi, &m.hi_table) {
            (ModelKind::Rft | ModelKind::WallTable, None, None) => None,
            (ModelKind::Rft | ModelKind::WallTable, _, _) => {
                return Err(Error::input(
                    if m.hi_table.is_some() {
                        "model.hi_table"
                    } else {
                        "model.phase_angle_pi"
                    },
                    "only used with kind = \"improved-rft\"",
                ));
            }
            (ModelKind::ImprovedRft, Some(_), Some(_)) => {
                return Err(Error::input(
                    "model.hi_table",
                    "give either phase_angle_pi or hi_table, not both",
                ));
            }
            (ModelKind::ImprovedRft, None, None) => {
                return Err(Error::input(
                    "model.phase_angle_pi",
                    "required for kind = \"improved-rft\" (the HI phase angle φ/π of eq. 19), or give model.hi_table",
                ));
            }
            (ModelKind::ImprovedRft, Some(p), None) => {
                if !p.is_finite() {
                    return Err(Error::input("model.phase_angle_pi", "must be finite"));
                }
                Some(p * PI)
            }
            (ModelKind::ImprovedRft, None, Some(path)) => {
                let h = hi.ok_or_else(|| {
                    Error::input(
                        "model.hi_table",
                        format!("the HI table {path} must be loaded first (heliswim::app::problem loads it)"),
                    )
                })?;
                upsilon_t = [h.upsilon_t_x, h.upsilon_t_lateral, h.upsilon_t_lateral];
                upsilon_r[0] = h.upsilon_r_x;
                Some(h.phase_angle)
            }
        };
        let rft = RftOptions {
            coefficients: m.coefficients,
            upsilon_t,
            upsilon_r,
            phase_angle,
            quadrature: m.quadrature.unwrap_or_default(),
        };
        rft.validate()?;
        let problem = Problem {
            swimmer,
            viscosity: mu,
            density: this.fluid.density,
            rft,
            actuation,
            loads,
            dofs,
            frequency: f,
            channel: this.channel,
            wall: this.wall,
            mesh: this.mesh.unwrap_or_default(),
            thermal: match &this.thermal {
                None => None,
                Some(t) => Some(Thermal {
                    kt: t
                        .thermal_energy(this.units == Some(crate::config::Units::Dimensionless))?,
                    seed: t.seed,
                    tumble_rate: t.tumble_rate()?,
                }),
            },
            kind: m.kind,
            wall_table: None,
            field_table: this.field.as_ref().and_then(|f| f.table.clone()),
        };
        problem.mesh.validate()?;
        if let Some(c) = &problem.channel {
            // Geometry checks of the channel (touching, fitting) without solving.
            crate::hydro::bem::swimmer::check_channel(&problem.swimmer, c)?;
        }
        if let Some(w) = &problem.wall {
            if problem.channel.is_some() {
                return Err(Error::input(
                    "wall",
                    "a plane wall and a channel together are not supported: give [wall] or [channel]",
                ));
            }
            crate::hydro::bem::swimmer::check_wall(&problem.swimmer, w)?;
        }
        // The local coefficients' validity (e.g. Lighthill's log argument),
        // without building the body block: a capsule's needs a boundary-integral
        // solve, which is never done inside validation.
        if let Some(tail) = &problem.swimmer.tail {
            crate::hydro::rft::LocalCoefficients::new(problem.rft.coefficients, tail, mu)?;
        }
        Ok(problem)
    }
}

/// The body of a `[body]` table: `diameter` required for the closed
/// shapes; a profile's `length` and `diameter` derived and, if given, equal
/// to the derived ones within 1e-6 (relative).
fn body_from_config(b: &crate::config::BodyConfig) -> Result<Body> {
    let need_d = || {
        b.diameter.ok_or_else(|| {
            Error::input(
                "body.diameter",
                format!("required for shape = \"{}\"", shape_word(b.shape)),
            )
        })
    };
    if b.profile.is_some() && b.shape != ShapeName::Profile {
        return Err(Error::input(
            "body.profile",
            "only with shape = \"profile\"",
        ));
    }
    Ok(match b.shape {
        ShapeName::Sphere => {
            let d = positive("body.diameter", need_d()?)?;
            if let Some(l) = b.length {
                positive("body.length", l)?;
                if ((l - d) / d).abs() > 1e-12 {
                    return Err(Error::input(
                        "body.length",
                        format!(
                            "a sphere needs length = diameter (got {} and {}); use shape = \"spheroid\"",
                            crate::error::num(l),
                            crate::error::num(d)
                        ),
                    ));
                }
            }
            Body::sphere(d)?
        }
        ShapeName::Spheroid => {
            let l = b
                .length
                .ok_or_else(|| Error::input("body.length", "required for shape = \"spheroid\""))?;
            Body::spheroid(l, need_d()?)?
        }
        ShapeName::Capsule => {
            let l = b
                .length
                .ok_or_else(|| Error::input("body.length", "required for shape = \"capsule\""))?;
            Body::capsule(l, need_d()?)?
        }
        ShapeName::Profile => {
            let pts = b
                .profile
                .as_ref()
                .ok_or_else(|| Error::input("body.profile", "required for shape = \"profile\""))?;
            let p = crate::geometry::body::Profile::new(pts)?;
            for (field, given, derived) in [
                ("body.length", b.length, p.length()),
                ("body.diameter", b.diameter, p.diameter()),
            ] {
                let off = given.filter(|g| {
                    let e = ((g - derived) / derived).abs();
                    e.is_nan() || e > 1e-6
                });
                if let Some(g) = off {
                    return Err(Error::input(
                        field,
                        format!(
                            "{g} disagrees with the profile's {derived} (leave it out to use the profile's)"
                        ),
                    ));
                }
            }
            Body::Profile(std::sync::Arc::new(p))
        }
    })
}

fn shape_word(s: ShapeName) -> &'static str {
    match s {
        ShapeName::Sphere => "sphere",
        ShapeName::Spheroid => "spheroid",
        ShapeName::Capsule => "capsule",
        ShapeName::Profile => "profile",
    }
}
