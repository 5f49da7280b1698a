//! `heliswim flow`: the fluid velocity around the swimmer at given points
//! or on a plane grid, with plots and VTK output.
//!
//! The swimmer is placed at tail phase `ψ` with its force-free velocities
//! from the boundary-integral model (swimmer frame: origin at the body
//! centre, `x` along the body axis, tail on `+x`); the fluid is at rest at
//! infinity, in the channel if the config has one, or above its plane wall
//! (the swimmer at its initial placement, Blake's kernel; points on or
//! behind the wall are reported as `wall`). The velocity at a
//! point `x` is the single-layer potential of the solved surface densities,
//! `u(x) = 1/(8πμ) Σ_p ∫_p G(x, y) dS_y f_p` ([`crate::hydro::bem::velocity_at`]),
//! accurate to about a tenth of a panel from a surface. A point inside the
//! body or the tail is reported as inside, with no velocity.
//!
//! With `tail_rotating = false` the swimming velocities are imposed on body
//! and tail with the tail not spinning relative to the body: the swimmer is
//! dragged and carries a net force (the paper's Fig. 5(a)). In the
//! `swimmer` frame the body's translation is subtracted (the co-moving view
//! of the paper's figures); in the `lab` frame the velocities are the fluid's.

use super::{BemOverrides, Loaded, Progress, check_cancel};
use crate::error::{Error, Result};
use crate::hydro::bem::Role;
use crate::hydro::bem::swimmer::flow_solution;
use crate::hydro::{Configuration, Hydrodynamics};
use nalgebra::Vector3;
use serde::Serialize;
use std::fmt::Write as _;

/// Frame of the reported velocities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum FlowFrame {
    /// The fluid's velocity (at rest far away).
    #[default]
    Lab,
    /// The body's translation subtracted.
    Swimmer,
}

/// A coordinate plane of the swimmer frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Plane {
    /// `z = offset`; in-plane components `(u, v)`.
    Xy,
    /// `y = offset`; in-plane components `(u, w)`.
    Xz,
    /// `x = offset`; in-plane components `(v, w)`.
    Yz,
}

impl Plane {
    /// Indices of the two in-plane coordinates and of the normal one.
    pub fn axes(self) -> (usize, usize, usize) {
        match self {
            Plane::Xy => (0, 1, 2),
            Plane::Xz => (0, 2, 1),
            Plane::Yz => (1, 2, 0),
        }
    }

    /// Names of the in-plane coordinates.
    pub fn names(self) -> (&'static str, &'static str) {
        match self {
            Plane::Xy => ("x", "y"),
            Plane::Xz => ("x", "z"),
            Plane::Yz => ("y", "z"),
        }
    }
}

/// Largest number of grid points along one side of a plane.
pub const MAX_RESOLUTION: usize = 1000;
/// Largest number of grid points of a plane (each costs one sum over the
/// panels: 250,000 points of a 2,316-panel swimmer take about a minute).
pub const MAX_GRID_POINTS: usize = 250_000;

/// A rectangular grid on a coordinate plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneGrid {
    /// Which plane.
    pub plane: Plane,
    /// `[a0, a1, b0, b1]` of the in-plane coordinates (swimmer frame);
    /// `None`: the swimmer's bounding box with half a body length around it.
    pub extent: Option<[f64; 4]>,
    /// Points along the longer side (the other side in proportion, ≥ 2).
    pub resolution: usize,
    /// Value of the third coordinate.
    pub offset: f64,
}

/// The grid of a plane request as reported.
#[derive(Debug, Clone, Serialize)]
pub struct GridReport {
    /// Which plane.
    pub plane: Plane,
    /// `[a0, a1, b0, b1]` of the in-plane coordinates.
    pub extent: [f64; 4],
    /// The third coordinate.
    pub offset: f64,
    /// Points along the first in-plane coordinate (fastest in `points`).
    pub na: usize,
    /// Points along the second.
    pub nb: usize,
}

/// One surface panel as solved (for VTK output): its corners, the density
/// (force per area the surface exerts on the fluid) and its rigid velocity.
#[derive(Debug, Clone)]
pub struct PanelSample {
    /// `body`, `tail` or `channel`.
    pub role: &'static str,
    /// The quadrilateral's corners (swimmer frame).
    pub corners: [[f64; 3]; 4],
    /// Single-layer density `f` (force per area on the fluid).
    pub density: [f64; 3],
    /// The curved panel's area (the quadrilateral of `corners` is smaller).
    pub area: f64,
    /// Rigid velocity of the surface at the panel's centre (reported frame).
    pub velocity: [f64; 3],
}

/// What to compute.
#[derive(Debug, Clone, Serialize)]
pub struct FlowRequest {
    /// Points in the swimmer frame (origin at the body centre); not with `plane`.
    #[serde(skip)]
    pub points: Vec<[f64; 3]>,
    /// A grid on this coordinate plane instead of the points.
    #[serde(skip)]
    pub plane: Option<Plane>,
    /// `[a0, a1, b0, b1]` of the plane's in-plane coordinates (swimmer
    /// frame); `None`: the swimmer's bounding box with half a body length around it.
    #[serde(skip)]
    pub extent: Option<[f64; 4]>,
    /// Grid points along the plane's longer side (the other in proportion, ≥ 2).
    pub resolution: usize,
    /// Value of the plane's third coordinate (z for xy, y for xz, x for yz).
    pub offset: f64,
    /// The tail spins (the swimming case) or not (dragged, Fig. 5(a)).
    pub tail_rotating: bool,
    /// Tail phase `ψ` (rad).
    pub phase: f64,
    /// Frame of the velocities.
    pub flow_frame: FlowFrame,
    /// Mesh, channel and solver overrides.
    #[serde(flatten)]
    pub overrides: BemOverrides,
    /// Plot of the plane (`.svg`/`.png`; needs `plane`).
    #[serde(skip)]
    pub plot: Option<std::path::PathBuf>,
    /// VTK output: the field (`F.vtu`) and the surfaces (`F.surface.vtu`).
    #[serde(skip)]
    pub vtk: Option<std::path::PathBuf>,
}

impl Default for FlowRequest {
    fn default() -> Self {
        FlowRequest {
            points: Vec::new(),
            plane: None,
            extent: None,
            resolution: 120,
            offset: 0.0,
            tail_rotating: true,
            phase: 0.0,
            flow_frame: FlowFrame::Lab,
            overrides: BemOverrides::default(),
            plot: None,
            vtk: None,
        }
    }
}

impl FlowRequest {
    /// The plane grid asked for, if any.
    pub fn grid(&self) -> Option<PlaneGrid> {
        self.plane.map(|plane| PlaneGrid {
            plane,
            extent: self.extent,
            resolution: self.resolution,
            offset: self.offset,
        })
    }
}

/// The flow at the points (JSON of `heliswim flow`).
#[derive(Debug, Clone, Serialize)]
pub struct FlowReport {
    /// Input source.
    pub source: String,
    /// Unit system in words.
    pub units: String,
    /// Tail phase (rad).
    pub phase: f64,
    /// Whether the tail spins.
    pub tail_rotating: bool,
    /// Frame of `velocity`.
    pub frame: FlowFrame,
    /// The body's velocity and angular velocity (swimmer frame).
    pub body_velocity: [f64; 3],
    /// The body's angular velocity (rad per time unit).
    pub body_angular_velocity: [f64; 3],
    /// The tail's angular velocity (rad per time unit).
    pub tail_angular_velocity: [f64; 3],
    /// Net force the fluid exerts on the swimmer (zero when it swims freely).
    pub net_force: [f64; 3],
    /// The points, as given.
    pub points: Vec<[f64; 3]>,
    /// Fluid velocity at each point, `null` inside a part.
    pub velocity: Vec<Option<[f64; 3]>>,
    /// `body` or `tail` for a point inside that part, `wall` for one on or
    /// behind a plane wall, `null` in the fluid.
    pub inside: Vec<Option<&'static str>>,
    /// The plane grid, when the points are one (`points` row by row, the
    /// first in-plane coordinate fastest).
    pub grid: Option<GridReport>,
    /// Unknowns of the boundary-integral solve.
    pub unknowns: usize,
    /// Seconds.
    pub seconds: f64,
    /// Files written (plot, VTK field, VTK surfaces).
    pub written: Vec<std::path::PathBuf>,
    /// The solved surfaces (for VTK), not serialised.
    #[serde(skip)]
    pub surfaces: Vec<PanelSample>,
}

/// The default extent of a plane: the swimmer's bounding box (body and the
/// tail's swept envelope) with half a body length added on every side.
fn default_extent(p: &crate::problem::Problem, plane: Plane) -> [f64; 4] {
    let b = &p.swimmer.body;
    let half = b.half_length();
    let reach = p.swimmer.radial_reach();
    let tail_end = p.swimmer.axial_extent().1;
    let lo = [-half, -reach, -reach];
    let hi = [half.max(tail_end), reach, reach];
    let m = 0.5 * b.axial_length();
    let (a, c, _) = plane.axes();
    [lo[a] - m, hi[a] + m, lo[c] - m, hi[c] + m]
}

/// Points of a plane grid, the first in-plane coordinate fastest.
fn grid_points(g: &PlaneGrid, extent: [f64; 4]) -> Result<(Vec<[f64; 3]>, usize, usize)> {
    for (i, v) in extent.iter().enumerate() {
        crate::error::finite(&format!("--extent[{i}]"), *v)?;
    }
    if !(extent[1] > extent[0] && extent[3] > extent[2]) {
        return Err(Error::input(
            "--extent",
            "must be a0,a1,b0,b1 with a1 > a0 and b1 > b0",
        ));
    }
    crate::error::finite("--offset", g.offset)?;
    if !(2..=MAX_RESOLUTION).contains(&g.resolution) {
        return Err(Error::input(
            "--resolution",
            format!("must be 2 to {MAX_RESOLUTION} points along the longer side"),
        ));
    }
    let (wa, wb) = (extent[1] - extent[0], extent[3] - extent[2]);
    let n = g.resolution as f64;
    let (na, nb) = if wa >= wb {
        (g.resolution, ((n - 1.0) * wb / wa).round() as usize + 1)
    } else {
        (((n - 1.0) * wa / wb).round() as usize + 1, g.resolution)
    };
    let (na, nb) = (na.max(2), nb.max(2));
    match na.checked_mul(nb) {
        Some(t) if t <= MAX_GRID_POINTS => {}
        _ => {
            return Err(Error::input(
                "--resolution",
                format!("{na} × {nb} points exceed {MAX_GRID_POINTS}"),
            ));
        }
    }
    let (a, b, c) = g.plane.axes();
    let mut pts = Vec::with_capacity(na * nb);
    for j in 0..nb {
        for i in 0..na {
            let mut x = [0.0; 3];
            x[a] = extent[0] + wa * i as f64 / (na - 1) as f64;
            x[b] = extent[2] + wb * j as f64 / (nb - 1) as f64;
            x[c] = g.offset;
            pts.push(x);
        }
    }
    Ok((pts, na, nb))
}

/// A checked flow request: the problem, the evaluation points and the
/// plane grid they form (if any).
type Prepared = (crate::problem::Problem, Vec<[f64; 3]>, Option<GridReport>);

/// Check a flow request without solving anything (what `flow --dry-run`
/// runs before its resource plan, so a plan that "fits" is one that runs).
pub fn check(input: &Loaded, req: &FlowRequest) -> Result<()> {
    prepared(input, req).map(|_| ())
}

/// The flow around the swimmer at `req.points`.
pub fn flow(input: &Loaded, req: &FlowRequest, progress: &dyn Progress) -> Result<FlowReport> {
    let t = std::time::Instant::now();
    let (p, points, grid) = prepared(input, req)?;
    flow_at(input, req, progress, t, p, points, grid)
}

/// Every check of a flow request, and its points.
fn prepared(input: &Loaded, req: &FlowRequest) -> Result<Prepared> {
    crate::error::finite("--phase", req.phase)?;
    let grid_request = req.grid();
    if grid_request.is_some() && !req.points.is_empty() {
        return Err(Error::input(
            "--plane",
            "give either points or a plane, not both",
        ));
    }
    if grid_request.is_none() && req.points.is_empty() {
        return Err(Error::input(
            "--points",
            "no points given (give --points P.csv or --plane xy|xz|yz)",
        ));
    }
    if let Some(path) = &req.plot {
        if grid_request.is_none() {
            return Err(Error::input(
                "--plot",
                "needs a plane (--plane xy|xz|yz): scattered points are not plotted",
            ));
        }
        crate::output::plot::check_format(path)?;
    }
    if let Some(path) = &req.vtk {
        crate::output::vtk::check_extension(path, "vtu", "--vtk")?;
    }
    if req.points.len() > MAX_GRID_POINTS {
        return Err(Error::input(
            "--points",
            format!(
                "{} points exceed {MAX_GRID_POINTS} (the plane cap: each point is one sum over the panels); split the file",
                req.points.len()
            ),
        ));
    }
    for (i, p) in req.points.iter().enumerate() {
        if p.iter().any(|v| !v.is_finite()) {
            return Err(Error::input(
                format!("--points (row {})", i + 1),
                "coordinates must be finite",
            ));
        }
    }
    let mut config = input.config.clone();
    req.overrides.apply(&mut config)?;
    let p = super::problem(&config)?;
    let (points, grid) = match &grid_request {
        None => (req.points.clone(), None),
        Some(g) => {
            let extent = match g.extent {
                Some(e) => e,
                None => default_extent(&p, g.plane),
            };
            let (pts, na, nb) = grid_points(g, extent)?;
            let gr = GridReport {
                plane: g.plane,
                extent,
                offset: g.offset,
                na,
                nb,
            };
            (pts, Some(gr))
        }
    };
    Ok((p, points, grid))
}

/// [`flow`] after its checks: solve the swimmer's motion, then the field.
fn flow_at(
    input: &Loaded,
    req: &FlowRequest,
    progress: &dyn Progress,
    t: std::time::Instant,
    p: crate::problem::Problem,
    points: Vec<[f64; 3]>,
    grid: Option<GridReport>,
) -> Result<FlowReport> {
    progress.begin(2, "solving the swimmer's motion");
    // Above a plane wall the swimmer's resistance has no axial symmetry:
    // the time stepper's model at the initial placement (lab = swimmer frame).
    let solved = match &p.wall {
        None => p.bem_model().and_then(|m| {
            let r = m.resistance(&Configuration::at_phase(req.phase))?;
            Ok((r, m.unknowns))
        }),
        Some(w) => crate::hydro::bem::stepping::Stepper::with(
            &p.swimmer,
            p.viscosity,
            &p.mesh,
            None,
            Some(w),
        )
        .and_then(|s| {
            Ok((
                s.resistance(&Configuration::at_phase(req.phase))?,
                s.unknowns,
            ))
        }),
    };
    progress.finish();
    let (r, unknowns) = solved?;
    let st = crate::swim::solve(&r, &p.actuation, &p.dofs)?;
    let body = (st.velocity, st.angular_velocity);
    let tail = if req.tail_rotating {
        (st.velocity, st.tail_angular_velocity)
    } else {
        body
    };
    // The fluid's force on the parts for these motions: −R · motion.
    let mut m = nalgebra::SVector::<f64, 12>::zeros();
    for k in 0..3 {
        m[k] = body.0[k];
        m[3 + k] = body.1[k];
        m[6 + k] = tail.0[k];
        m[9 + k] = tail.1[k];
    }
    let w = -(r.0 * m);
    let net_force = [w[0] + w[6], w[1] + w[7], w[2] + w[8]];
    let pts: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p)).collect();
    let wall = p
        .wall
        .as_ref()
        .map(|w| crate::hydro::bem::swimmer::check_wall(&p.swimmer, w))
        .transpose()?;
    let tube = p.swimmer.tail.as_ref().map(|t| t.polyline(req.phase));
    let inside: Vec<Option<&'static str>> = pts
        .iter()
        .map(|x| {
            if wall.as_ref().is_some_and(|k| k.height(x) <= 0.0) {
                Some("wall")
            } else if p.swimmer.body.contains(x) {
                Some("body")
            } else if tube.as_ref().is_some_and(|t| t.contains(x)) {
                Some("tail")
            } else {
                None
            }
        })
        .collect();
    let fluid: Vec<Vector3<f64>> = pts
        .iter()
        .zip(&inside)
        .filter(|(_, i)| i.is_none())
        .map(|(x, _)| *x)
        .collect();
    progress.finish();
    progress.begin(1, "solving for the surface densities of this motion");
    let sol = flow_solution(
        &p.swimmer,
        p.viscosity,
        &p.mesh,
        p.channel.as_ref(),
        p.wall.as_ref(),
        req.phase,
        body,
        tail,
    );
    progress.finish();
    let sol = sol?;
    // The points in chunks (each evaluated in parallel), so that the bar
    // moves and Ctrl-C is heard between them.
    progress.begin(fluid.len() as u64, "evaluating the flow at the points");
    let chunk = (fluid.len() / 100).max(256);
    let mut u = Vec::with_capacity(fluid.len());
    for part in fluid.chunks(chunk) {
        check_cancel(progress)?;
        u.extend(sol.velocity_at(p.viscosity, part));
        progress.set(u.len() as u64);
    }
    let f = &sol.densities;
    progress.finish();
    let shift = match req.flow_frame {
        FlowFrame::Lab => Vector3::zeros(),
        FlowFrame::Swimmer => st.velocity,
    };
    let mut surfaces = Vec::new();
    let mut k = 0;
    for s in &sol.surfaces {
        let (v, w) = match s.role {
            Role::Body => body,
            Role::Tail => tail,
            _ => (Vector3::zeros(), Vector3::zeros()),
        };
        for panel in &s.panels {
            let x = panel.point;
            let rigid = v + w.cross(&x) - shift;
            surfaces.push(PanelSample {
                role: s.role.name(),
                corners: panel.corners.map(|c| [c.x, c.y, c.z]),
                density: [f[k].x, f[k].y, f[k].z],
                area: panel.area,
                velocity: [rigid.x, rigid.y, rigid.z],
            });
            k += 1;
        }
    }
    let mut it = u.into_iter();
    let velocity: Vec<Option<[f64; 3]>> = inside
        .iter()
        .map(|i| match i {
            Some(_) => None,
            None => it.next().map(|v| {
                let v = v - shift;
                [v.x, v.y, v.z]
            }),
        })
        .collect();
    let all: Vec<f64> = velocity.iter().flatten().flatten().copied().collect();
    crate::error::all_finite("flow velocity", &all)?;
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let mut report = FlowReport {
        source: input.source.clone(),
        units: input.units.clone(),
        phase: req.phase,
        tail_rotating: req.tail_rotating,
        frame: req.flow_frame,
        body_velocity: v3(&st.velocity),
        body_angular_velocity: v3(&st.angular_velocity),
        tail_angular_velocity: v3(&tail.1),
        net_force,
        points,
        velocity,
        inside,
        grid,
        unknowns,
        seconds: 0.0,
        written: Vec::new(),
        surfaces,
    };
    if let Some(path) = &req.plot {
        plot(&report, &p.swimmer.body, p.swimmer.tail.as_ref(), path)?;
        report.written.push(path.clone());
    }
    if let Some(path) = &req.vtk {
        report.written.extend(write_vtk(&report, path)?);
    }
    report.seconds = t.elapsed().as_secs_f64();
    Ok(report)
}

/// The body's outline where a plane through or parallel to its axis cuts it
/// (`xy` at `z = c`, `xz` at `y = c`): `(x, ±√(ρ(x)² − c²))` along the
/// meridian. `None` for the `yz` plane or a plane missing the body.
fn body_outline(body: &crate::geometry::Body, plane: Plane, c: f64) -> Option<Vec<(f64, f64)>> {
    if plane == Plane::Yz {
        return None;
    }
    let n = 400;
    let pts: Vec<(f64, f64)> = (0..=n)
        .map(|i| body.profile(std::f64::consts::PI * i as f64 / n as f64))
        .filter(|(_, r)| *r > c.abs())
        .map(|(x, r)| (x, (r * r - c * c).sqrt()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let mut o: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x, y)).collect();
    o.extend(pts.iter().rev().map(|&(x, y)| (x, -y)));
    o.push(o[0]);
    Some(o)
}

fn plot(
    r: &FlowReport,
    body: &crate::geometry::Body,
    tail: Option<&crate::geometry::Helix>,
    path: &std::path::Path,
) -> Result<()> {
    let g = r
        .grid
        .as_ref()
        .ok_or_else(|| Error::input("--plot", "needs a plane"))?;
    let (a, b, _) = g.plane.axes();
    let vel: Vec<Option<[f64; 2]>> = r.velocity.iter().map(|v| v.map(|v| [v[a], v[b]])).collect();
    let speed: Vec<Option<f64>> = r
        .velocity
        .iter()
        .map(|v| v.map(|v| Vector3::from(v).norm()))
        .collect();
    let outlines: Vec<Vec<(f64, f64)>> =
        body_outline(body, g.plane, g.offset).into_iter().collect();
    let (ia, ib, _) = g.plane.axes();
    let centreline: Vec<(f64, f64)> = tail.map_or_else(Vec::new, |tail| {
        (0..=400)
            .map(|i| {
                let x = tail.position(tail.length * i as f64 / 400.0, r.phase);
                (x[ia], x[ib])
            })
            .collect()
    });
    let field = crate::output::plot::flow::PlaneField {
        extent: g.extent,
        na: g.na,
        nb: g.nb,
        names: g.plane.names(),
        velocity: &vel,
        speed: &speed,
        outlines: &outlines,
        tail: &centreline,
        tail_radius: tail.map_or(0.0, |t| t.radius),
    };
    let title = format!(
        "{} — flow on the {} plane, tail {}, {} frame, ψ = {:.3}",
        r.source,
        match g.plane {
            Plane::Xy => "xy",
            Plane::Xz => "xz",
            Plane::Yz => "yz",
        },
        if r.tail_rotating {
            "rotating"
        } else {
            "not rotating"
        },
        match r.frame {
            FlowFrame::Lab => "lab",
            FlowFrame::Swimmer => "swimmer",
        },
        r.phase
    );
    crate::output::plot::flow::plot_flow(
        path,
        &title,
        crate::output::units::System::from_label(&r.units),
        &field,
    )
}

/// Write the field (`path`) and the surfaces (`path` with `.surface.vtu`).
fn write_vtk(r: &FlowReport, path: &std::path::Path) -> Result<Vec<std::path::PathBuf>> {
    use crate::output::vtk::{Attach, Cells, DataArray, write_unstructured};
    let nan = [f64::NAN; 3];
    let vel: Vec<f64> = r.velocity.iter().flat_map(|v| v.unwrap_or(nan)).collect();
    let speed: Vec<f64> = r
        .velocity
        .iter()
        .map(|v| v.map_or(f64::NAN, |v| Vector3::from(v).norm()))
        .collect();
    let inside: Vec<f64> = r
        .inside
        .iter()
        .map(|i| match i {
            None => 0.0,
            Some("body") => 1.0,
            Some(_) => 2.0,
        })
        .collect();
    let quads: Vec<[usize; 4]>;
    let cells = match &r.grid {
        Some(g) => {
            quads = (0..g.nb - 1)
                .flat_map(|j| {
                    (0..g.na - 1).map(move |i| {
                        let k = j * g.na + i;
                        [k, k + 1, k + 1 + g.na, k + g.na]
                    })
                })
                .collect();
            Cells::Quads(&quads)
        }
        None => Cells::Vertices,
    };
    write_unstructured(
        path,
        &r.points,
        cells,
        &[
            DataArray {
                name: "velocity",
                components: 3,
                values: &vel,
            },
            DataArray {
                name: "speed",
                components: 1,
                values: &speed,
            },
            DataArray {
                name: "inside",
                components: 1,
                values: &inside,
            },
        ],
        Attach::Points,
    )?;
    let surf = path.with_extension("surface.vtu");
    let mut pts = Vec::with_capacity(4 * r.surfaces.len());
    let mut quads = Vec::with_capacity(r.surfaces.len());
    let (mut dens, mut vel, mut role) = (Vec::new(), Vec::new(), Vec::new());
    let area: Vec<f64> = r.surfaces.iter().map(|s| s.area).collect();
    for (k, s) in r.surfaces.iter().enumerate() {
        pts.extend(s.corners);
        quads.push([4 * k, 4 * k + 1, 4 * k + 2, 4 * k + 3]);
        dens.extend(s.density);
        vel.extend(s.velocity);
        role.push(match s.role {
            "body" => 1.0,
            "tail" => 2.0,
            _ => 3.0,
        });
    }
    write_unstructured(
        &surf,
        &pts,
        Cells::Quads(&quads),
        &[
            DataArray {
                name: "density",
                components: 3,
                values: &dens,
            },
            DataArray {
                name: "rigid_velocity",
                components: 3,
                values: &vel,
            },
            DataArray {
                name: "part",
                components: 1,
                values: &role,
            },
            DataArray {
                name: "area",
                components: 1,
                values: &area,
            },
        ],
        Attach::Cells,
    )?;
    Ok(vec![path.to_path_buf(), surf])
}

impl FlowReport {
    /// The human output: the table of points and velocities, or, when the
    /// field went to a plot or a VTK file, a summary naming them (a
    /// 10,000-row table is not what a plot's user wants on the terminal).
    pub fn human(&self) -> String {
        if self.written.is_empty() {
            return self.table();
        }
        let fluid = self.velocity.iter().filter(|v| v.is_some()).count();
        let mut s = format!(
            "heliswim flow — {} — {} points ({} in the fluid), {} unknowns, {:.2} s\n",
            self.source,
            self.points.len(),
            fluid,
            self.unknowns,
            self.seconds
        );
        for w in &self.written {
            let _ = writeln!(s, "  wrote {}", w.display());
        }
        s.push_str("  (the velocities: --json, or without --plot/--vtk as a table)\n");
        s
    }

    /// The table of every point's velocity.
    pub fn table(&self) -> String {
        let mut s = format!(
            "heliswim flow — {} — phase {:.4} rad, tail {}, {} frame ({} unknowns, {:.2} s)\n  units: {}\n  body velocity {:.6e} {:.6e} {:.6e}; net force on the swimmer {:.3e} {:.3e} {:.3e}\n\n  {:>13} {:>13} {:>13}   {:>13} {:>13} {:>13}\n",
            self.source,
            self.phase,
            if self.tail_rotating {
                "rotating"
            } else {
                "not rotating (dragged)"
            },
            match self.frame {
                FlowFrame::Lab => "lab",
                FlowFrame::Swimmer => "swimmer",
            },
            self.unknowns,
            self.seconds,
            self.units,
            self.body_velocity[0],
            self.body_velocity[1],
            self.body_velocity[2],
            self.net_force[0],
            self.net_force[1],
            self.net_force[2],
            "x",
            "y",
            "z",
            "u",
            "v",
            "w"
        );
        for ((p, v), i) in self.points.iter().zip(&self.velocity).zip(&self.inside) {
            let _ = write!(s, "  {:>13.5e} {:>13.5e} {:>13.5e}   ", p[0], p[1], p[2]);
            let _ = match (v, i) {
                (Some(v), _) => writeln!(s, "{:>13.5e} {:>13.5e} {:>13.5e}", v[0], v[1], v[2]),
                (None, Some(part)) => writeln!(s, "(inside the {part})"),
                (None, None) => writeln!(s, "—"),
            };
        }
        s
    }
}

/// Points from a CSV file with header `x,y,z` (swimmer frame).
pub fn read_points(path: &std::path::Path) -> Result<Vec<[f64; 3]>> {
    let field = format!("--points {}", path.display());
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| Error::input(&field, e.to_string()))?;
    let h = r
        .headers()
        .map_err(|e| Error::input(&field, e.to_string()))?
        .clone();
    let cols: Vec<&str> = h.iter().collect();
    if cols != ["x", "y", "z"] {
        return Err(Error::input(
            &field,
            format!("the header must be `x,y,z` (got `{}`)", cols.join(",")),
        ));
    }
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| Error::input(&field, e.to_string()))?;
        let mut p = [0.0; 3];
        for (k, v) in p.iter_mut().enumerate() {
            let s = rec.get(k).unwrap_or("");
            *v = s.parse().map_err(|_| {
                Error::input(&field, format!("row {}: `{s}` is not a number", i + 2))
            })?;
        }
        if out.len() == MAX_GRID_POINTS {
            return Err(Error::input(
                &field,
                format!(
                    "more than {MAX_GRID_POINTS} points (the plane cap: each point is one sum over the panels); split the file"
                ),
            ));
        }
        out.push(p);
    }
    Ok(out)
}
