//! `[mesh]`: the boundary-integral resolution and linear solver. Plain
//! validated data: the boundary-integral model takes it as it is.

use crate::error::{Error, Result, positive};
use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}

fn body_spacing() -> f64 {
    0.1
}

fn tail_around() -> usize {
    8
}

fn tail_aspect() -> f64 {
    2.0
}

fn wall_spacing() -> f64 {
    0.25
}

fn gap_ratio() -> f64 {
    0.5
}

/// Mesh resolution (`[mesh]` table). Panel sizes are relative to the part
/// they cover, then divided by `refine`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeshOptions {
    /// Global refinement factor (2 = panels half as large).
    #[serde(default = "one")]
    #[schemars(extend("x-unit" = "1"))]
    pub refine: f64,
    /// Body panel size / body diameter `D_{y,z}` (default 0.1: 320 panels on a sphere).
    #[serde(default = "body_spacing")]
    #[schemars(extend("x-unit" = "1"))]
    pub body_spacing: f64,
    /// Panels around the tail's circumference (default 8; at least 6).
    #[serde(default = "tail_around")]
    #[schemars(extend("x-unit" = "count"))]
    pub tail_around: usize,
    /// Tail panel length along the tube / width around it (default 2).
    #[serde(default = "tail_aspect")]
    #[schemars(extend("x-unit" = "1"))]
    pub tail_aspect: f64,
    /// Wall panel size near the swimmer / channel radius (default 0.25).
    #[serde(default = "wall_spacing")]
    #[schemars(extend("x-unit" = "1"))]
    pub wall_spacing: f64,
    /// Growth of wall panels with axial distance from the swimmer, per radius
    /// (default 0: uniform; coarse far panels let flux leak through the wall).
    #[serde(default)]
    #[schemars(extend("x-unit" = "1"))]
    pub wall_growth: f64,
    /// Largest panel size per unit gap where surfaces come close (body and
    /// tail, a channel's wall, a plane wall), divided by `refine`: panels
    /// are cut toward every gap until they meet it, and a gap a mesh does
    /// not resolve is refused (default 0.5: a sphere's drag at 0.01–0.1 of
    /// its radius from a wall within 0.7 %; at most 1).
    #[serde(default = "gap_ratio")]
    #[schemars(extend("x-unit" = "1"))]
    pub gap_ratio: f64,
    /// Linear solver: `"auto"` (default: the fast H-matrix solve for large
    /// systems, unless a channel wall holds a large share of the panels, the
    /// mixed-precision dense solve otherwise; `heliswim bem --help` states
    /// the thresholds), `"dense"` (the double-precision LU, the reference),
    /// `"mixed"` or `"hmatrix"`.
    #[serde(default)]
    pub solver: Solver,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            refine: 1.0,
            body_spacing: body_spacing(),
            tail_around: tail_around(),
            tail_aspect: tail_aspect(),
            wall_spacing: wall_spacing(),
            wall_growth: 0.0,
            gap_ratio: gap_ratio(),
            solver: Default::default(),
        }
    }
}

/// Coarsest body panels [`MeshOptions::validate`] accepts (`body_spacing /
/// refine`, in body diameters).
pub const MAX_BODY_SPACING: f64 = 0.35;
/// Fewest panels around the tail (`tail_around × refine`).
pub const MIN_TAIL_AROUND: f64 = 6.0;
/// Coarsest wall panels (`wall_spacing / refine`, in channel radii).
pub const MAX_WALL_SPACING: f64 = 1.0;
/// Largest `mesh.gap_ratio` accepted.
pub const MAX_GAP_RATIO: f64 = 1.0;

impl MeshOptions {
    /// The smallest `refine` that [`Self::validate`] accepts with these
    /// spacings (the coarsest mesh an error estimate may solve).
    pub fn min_refine(&self) -> f64 {
        (self.body_spacing / MAX_BODY_SPACING)
            .max(MIN_TAIL_AROUND / self.tail_around as f64)
            .max(self.wall_spacing / MAX_WALL_SPACING)
    }

    /// Validate (a mesh too coarse to resolve the parts is an error).
    pub fn validate(&self) -> Result<()> {
        positive("mesh.refine", self.refine)?;
        positive("mesh.body_spacing", self.body_spacing)?;
        positive("mesh.tail_aspect", self.tail_aspect)?;
        positive("mesh.wall_spacing", self.wall_spacing)?;
        crate::error::non_negative("mesh.wall_growth", self.wall_growth)?;
        positive("mesh.gap_ratio", self.gap_ratio)?;
        if self.gap_ratio > MAX_GAP_RATIO {
            return Err(Error::input(
                "mesh.gap_ratio",
                format!(
                    "must be at most {MAX_GAP_RATIO}: panels larger than the gap they face do not resolve it"
                ),
            ));
        }
        if self.body_spacing / self.refine > MAX_BODY_SPACING {
            return Err(Error::input(
                "mesh.body_spacing",
                "too coarse to resolve the body: body_spacing/refine must be ≤ 0.35",
            ));
        }
        if (self.tail_around as f64 * self.refine) < MIN_TAIL_AROUND {
            return Err(Error::input(
                "mesh.tail_around",
                "too coarse to resolve the tube: need tail_around × refine ≥ 6 panels around the filament",
            ));
        }
        if self.tail_aspect > 6.0 {
            return Err(Error::input(
                "mesh.tail_aspect",
                "panels longer than 6 × their width do not resolve the tube",
            ));
        }
        if self.wall_spacing / self.refine > MAX_WALL_SPACING {
            return Err(Error::input(
                "mesh.wall_spacing",
                "too coarse: wall_spacing/refine must be ≤ 1",
            ));
        }
        Ok(())
    }
}

/// Linear solver of the boundary-integral system (`mesh.solver`): `auto`,
/// `dense`, `mixed` or `hmatrix`.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum Solver {
    /// The fast solve for large systems unless a channel wall holds a large
    /// share of the panels; the mixed-precision dense solve otherwise.
    #[default]
    Auto,
    /// Dense LU in double precision (the reference).
    Dense,
    /// H-matrix, GMRES and overlapping Schwarz.
    Hmatrix,
    /// Dense LU in single precision preconditioning GMRES on the
    /// double-precision matrix; the double-precision LU when that fails.
    Mixed,
}

impl Solver {
    /// Every solver, in the order `--help` lists them.
    pub const ALL: [Solver; 4] = [Solver::Auto, Solver::Dense, Solver::Hmatrix, Solver::Mixed];
}

impl Solver {
    /// The name as the config spells it.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Auto => "auto",
            Solver::Dense => "dense",
            Solver::Hmatrix => "hmatrix",
            Solver::Mixed => "mixed",
        }
    }

    /// Parse `auto`, `dense`, `mixed` or `hmatrix` (the field is named in the error).
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "auto" => Ok(Solver::Auto),
            "dense" => Ok(Solver::Dense),
            "hmatrix" => Ok(Solver::Hmatrix),
            "mixed" => Ok(Solver::Mixed),
            _ => Err(Error::input(
                field,
                format!("`{s}`: expected auto, dense, mixed or hmatrix"),
            )),
        }
    }
}
