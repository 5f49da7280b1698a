//! A validated model held between calls (the Python `heliswim.Model`):
//! instantaneous swimming velocities and resistances at any tail phase,
//! and `resistance` by part for any model kind.

use super::bem::{Part, ResistanceReport};
use super::{BemOverrides, Loaded, Progress};
use crate::error::{Result, all_finite};
use crate::hydro::{Configuration, Hydrodynamics, Matrix12};
use crate::problem::{ModelSpec, Problem};
use crate::swim::{SwimState, solve};

/// A problem and its hydrodynamic model, built once.
pub struct ModelHandle {
    /// The validated problem.
    pub problem: Problem,
    /// Which model.
    pub spec: ModelSpec,
    /// The model.
    pub model: Box<dyn Hydrodynamics + Send + Sync>,
}

impl ModelHandle {
    /// Validate `input` and build the model `kind` (`None`: the config's
    /// `model.kind`, i.e. RFT, classic or improved; `"bem"`: boundary integral).
    pub fn new(input: &Loaded, kind: Option<&str>) -> Result<Self> {
        let spec = match kind {
            None => ModelSpec::Rft,
            Some(k) => ModelSpec::parse("kind", k)?,
        };
        let mut config = input.config.clone();
        if let Some(k @ ("rft" | "improved-rft")) = kind {
            config.model.kind = match k {
                "rft" => crate::io::config::ModelKind::Rft,
                _ => crate::io::config::ModelKind::ImprovedRft,
            };
        }
        let problem = super::problem(&config)?;
        super::prepare(&problem, &super::Silent)?;
        let model = problem.model(spec)?;
        Ok(ModelHandle {
            problem,
            spec,
            model,
        })
    }

    /// Force-free solve at tail phase `phase` (rad), swimmer at the lab origin.
    pub fn state(&self, phase: f64) -> Result<SwimState> {
        crate::error::finite("phase", phase)?;
        let r = self.model.resistance(&Configuration::at_phase(phase))?;
        solve(&r, &self.problem.actuation, &self.problem.dofs)
    }

    /// `[U_x, U_y, U_z, Ω_x, Ω_y, Ω_z]` of the body at tail phase `phase`:
    /// swimmer frame, about the body centre (length/time, rad/time).
    pub fn velocity(&self, phase: f64) -> Result<[f64; 6]> {
        let s = self.state(phase)?;
        let (u, w) = (s.velocity, s.angular_velocity);
        Ok([u.x, u.y, u.z, w.x, w.y, w.z])
    }

    /// The 12×12 grand resistance at tail phase `phase` (ordering
    /// `[body U, body Ω, tail U, tail Ω]`, fluid wrench = −R·motion).
    pub fn resistance(&self, phase: f64) -> Result<Matrix12> {
        crate::error::finite("phase", phase)?;
        let r = self.model.resistance(&Configuration::at_phase(phase))?.0;
        all_finite("resistance matrix", r.as_slice())?;
        Ok(r)
    }
}

/// Resistance of a part at tail phase 0 from any model: RFT gives the
/// blocks of eqs. (3) and (7)/(19) (no body–tail coupling); the boundary
/// integral solves the part alone ([`super::bem::resistance`]).
pub fn resistance(
    input: &Loaded,
    part: Part,
    kind: &str,
    overrides: &BemOverrides,
    progress: &dyn Progress,
) -> Result<ResistanceReport> {
    let spec = ModelSpec::parse("model", kind)?;
    if spec == ModelSpec::Bem {
        return super::bem::resistance(input, overrides, part, progress);
    }
    let t = std::time::Instant::now();
    let m = ModelHandle::new(input, Some(kind))?;
    let r = m.resistance(0.0)?;
    let (range, ordering) = match part {
        Part::Body => (0..6, "[U, Ω]"),
        Part::Tail => (6..12, "[U, Ω]"),
        Part::Swimmer => (0..12, "[body U, body Ω, tail U, tail Ω]"),
    };
    Ok(ResistanceReport {
        source: input.source.clone(),
        part,
        ordering,
        convention: super::bem::CONVENTION,
        matrix: range
            .clone()
            .map(|i| range.clone().map(|j| r[(i, j)]).collect())
            .collect(),
        unknowns: 0,
        seconds: t.elapsed().as_secs_f64(),
        channel: None,
    })
}
