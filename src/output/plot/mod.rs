//! SVG/PNG plots: trajectories, comparisons, HI studies, runs near a wall
//! and (in [`flow`]) flow fields.
//!
//! Axes carry readable units ([`crate::output::units`]): SI presets in prefixed
//! units chosen from the data (µm, µm/s, ms), dimensionless presets in `D`
//! and `f`, a config of unstated units plain numbers. Text uses the embedded
//! DejaVu Sans font (assets/, Bitstream Vera licence) through plotters'
//! `ab_glyph` backend, so no system font libraries are needed.

#![cfg_attr(not(feature = "plot"), allow(unused_imports))]

pub mod diffusion;
pub mod flow;
pub mod map;
pub mod near_wall;

pub use diffusion::{DiffusionSeries, plot_diffusion};
pub use near_wall::{NearWallSeries, plot_near_wall};

use crate::error::{Error, Result};
use crate::kinematics::Trajectory;
use crate::output::units::{Quantity, System, scale};
#[cfg(feature = "plot")]
use plotters::coord::Shift;
#[cfg(feature = "plot")]
use plotters::prelude::*;
use std::path::Path;
#[cfg(feature = "plot")]
use std::sync::Once;

#[cfg(feature = "plot")]
static FONT: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");
#[cfg(feature = "plot")]
static REGISTER: Once = Once::new();

#[cfg(feature = "plot")]
fn register_font() {
    REGISTER.call_once(|| {
        // The embedded font is a valid TTF; failure would only mean no text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

#[cfg(feature = "plot")]
fn oerr<E: std::fmt::Display>(e: E) -> Error {
    Error::Output(format!("plot: {e}"))
}

#[cfg(feature = "plot")]
fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    // A flat curve (a constant up to round-off) gets a range of ±2 % of its
    // value, so its ticks do not print the round-off.
    let m = hi.abs().max(lo.abs());
    let pad = if hi - lo <= 1e-6 * m {
        if m > 0.0 { 0.02 * m } else { 1.0 }
    } else {
        (hi - lo) * 0.05
    };
    (lo - pad, hi + pad)
}

#[cfg(feature = "plot")]
const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

#[cfg(feature = "plot")]
/// A figure drawn on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()>;
}

#[cfg(feature = "plot")]
/// Render `fig` to `path` (`.svg` or `.png`, checked by [`check_format`]).
fn render(path: &Path, size: (u32, u32), fig: &impl Figure) -> Result<()> {
    register_font();
    check_format(path)?;
    let svg = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if svg {
        return fig.draw(SVGBackend::new(path, size).into_drawing_area());
    }
    // Drawn into an RGB buffer and encoded by the `png` crate: plotters'
    // own file output goes through `image` (with JPEG and BMP codecs, ~20 s
    // of the build for one format).
    let (w, h) = size;
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    fig.draw(BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area())?;
    write_png(path, size, &rgb)
}

#[cfg(feature = "plot")]
/// Write an 8-bit RGB image of `size` (width, height) to `path` as PNG.
fn write_png(path: &Path, size: (u32, u32), rgb: &[u8]) -> Result<()> {
    let file = std::fs::File::create(path)
        .map_err(|e| Error::Output(format!("plot: cannot create {}: {e}", path.display())))?;
    let mut png = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
    png.set_color(png::ColorType::Rgb);
    png.set_depth(png::BitDepth::Eight);
    let mut writer = png.write_header().map_err(oerr)?;
    writer.write_image_data(rgb).map_err(oerr)?;
    writer.finish().map_err(oerr)
}

#[cfg(feature = "plot")]
/// Tick label: a fixed number of decimals for the span, `0` for a tick at
/// round-off distance from zero (no `3.4e-21` labels).
fn tick(v: f64, span: f64) -> String {
    if v.abs() < span.abs() * 1e-9 {
        return "0".into();
    }
    let m = v.abs().max(span.abs());
    if !(1e-3..1e5).contains(&m) {
        return format!("{v:.2e}");
    }
    let decimals = (1 - span.abs().max(1e-300).log10().floor() as i32).clamp(0, 6) as usize;
    format!("{v:.decimals$}")
}

/// An axis: the quantity's name and what it measures.
#[derive(Debug, Clone, Copy)]
pub struct Axis<'a> {
    /// Name shown before the unit, e.g. `x (lab)`.
    pub name: &'a str,
    /// Physical quantity (sets the unit).
    pub quantity: Quantity,
}

/// Shorthand for an [`Axis`].
pub fn axis(name: &str, quantity: Quantity) -> Axis<'_> {
    Axis { name, quantity }
}

#[cfg(feature = "plot")]
fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.filter(|x| x.is_finite()).fold(0.0, |m, x| m.max(x.abs()))
}

#[cfg(feature = "plot")]
/// Curves `y(x)` in one chart, both axes scaled to readable units.
fn multi_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    system: System,
    title: &str,
    x: Axis<'_>,
    y: Axis<'_>,
    curves: &[(&str, Vec<(f64, f64)>)],
) -> Result<()> {
    let sx = scale(
        system,
        x.quantity,
        max_abs(curves.iter().flat_map(|(_, v)| v.iter().map(|p| p.0))),
    );
    let sy = scale(
        system,
        y.quantity,
        max_abs(curves.iter().flat_map(|(_, v)| v.iter().map(|p| p.1))),
    );
    let curves: Vec<(&str, Vec<(f64, f64)>)> = curves
        .iter()
        .map(|(n, v)| {
            (
                *n,
                v.iter()
                    .map(|(a, b)| (a * sx.factor, b * sy.factor))
                    .collect(),
            )
        })
        .collect();
    let (x0, x1) = range(curves.iter().flat_map(|(_, v)| v.iter().map(|p| p.0)));
    let (y0, mut y1) = range(curves.iter().flat_map(|(_, v)| v.iter().map(|p| p.1)));
    // Head room for the legend above the data (legend off the curves).
    let several = curves.len() > 1;
    if several {
        y1 += 0.3 * (y1 - y0);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(oerr)?;
    let (spx, spy) = (x1 - x0, y1 - y0);
    chart
        .configure_mesh()
        .x_desc(sx.label(x.name))
        .y_desc(sy.label(y.name))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .x_label_formatter(&|v| tick(*v, spx))
        .y_label_formatter(&|v| tick(*v, spy))
        .draw()
        .map_err(oerr)?;
    for (i, (name, v)) in curves.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        // Earlier curves drawn wider, so a later one lying on top of an
        // earlier one (a model matching the reference) leaves it visible.
        let w = if several {
            4u32.saturating_sub(i as u32).max(2)
        } else {
            2
        };
        chart
            .draw_series(LineSeries::new(v.iter().copied(), c.stroke_width(w)))
            .map_err(oerr)?
            .label(*name)
            .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], c.stroke_width(w)));
        // The first curve (the reference) also gets open circles, at most
        // 32 of them: a model lying exactly on it leaves them visible.
        if several && i == 0 && v.len() > 2 {
            let every = v.len().div_ceil(32);
            chart
                .draw_series(
                    v.iter()
                        .step_by(every)
                        .map(|&p| Circle::new(p, 4, c.stroke_width(2))),
                )
                .map_err(oerr)?;
        }
    }
    if several {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(oerr)?;
    }
    Ok(())
}

/// The refusal of a plot by a build without the `plot` feature.
#[cfg_attr(feature = "plot", allow(dead_code))]
fn disabled() -> Error {
    Error::input(
        "--plot",
        "this heliswim was built without plots (cargo feature `plot`): rebuild with default features, or leave the plot out",
    )
}

/// Check that a plot path ends in `.svg` or `.png` and can be written
/// (before any work is done); a build without plots refuses every plot.
pub fn check_format(path: &Path) -> Result<()> {
    if cfg!(not(feature = "plot")) {
        return Err(disabled());
    }
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
    {
        Some(e) if e == "svg" || e == "png" => crate::output::check_writable(path, "--plot"),
        _ => Err(Error::input(
            "--plot",
            format!(
                "unsupported plot format `{}`: use a .svg or .png file name",
                path.display()
            ),
        )),
    }
}

#[cfg(feature = "plot")]
struct TrajectoryFigure<'a> {
    traj: &'a Trajectory,
    title: &'a str,
    system: System,
}

#[cfg(feature = "plot")]
impl Figure for TrajectoryFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(oerr)?;
        let root = root.titled(self.title, ("sans-serif", 22)).map_err(oerr)?;
        let panels = root.split_evenly((2, 2));
        let s = &self.traj.samples;
        let sys = self.system;
        let series = |f: &dyn Fn(&crate::kinematics::Sample) -> f64| -> Vec<(f64, f64)> {
            s.iter().map(|p| (p.time, f(p))).collect()
        };
        let path = |f: &dyn Fn(&crate::kinematics::Sample) -> f64| -> Vec<(f64, f64)> {
            s.iter().map(|p| (p.position.x, f(p))).collect()
        };
        let len = Quantity::Length;
        multi_panel(
            &panels[0],
            sys,
            "lab path: y and z against x",
            axis("x (lab)", len),
            axis("y, z (lab)", len),
            &[
                ("y", path(&|p| p.position.y)),
                ("z", path(&|p| p.position.z)),
            ],
        )?;
        multi_panel(
            &panels[1],
            sys,
            "lateral path: z against y (lab)",
            axis("y (lab)", len),
            axis("z (lab)", len),
            &[(
                "path",
                s.iter().map(|p| (p.position.y, p.position.z)).collect(),
            )],
        )?;
        multi_panel(
            &panels[2],
            sys,
            "velocity U (swimmer frame)",
            axis("t", Quantity::Time),
            axis("U", Quantity::Speed),
            &[
                ("U_x", series(&|p| p.state.velocity.x)),
                ("U_y", series(&|p| p.state.velocity.y)),
                ("U_z", series(&|p| p.state.velocity.z)),
            ],
        )?;
        multi_panel(
            &panels[3],
            sys,
            "body angular velocity Ω (swimmer frame)",
            axis("t", Quantity::Time),
            axis("Ω", Quantity::AngularVelocity),
            &[
                ("Ω_x", series(&|p| p.state.angular_velocity.x)),
                ("Ω_y", series(&|p| p.state.angular_velocity.y)),
                ("Ω_z", series(&|p| p.state.angular_velocity.z)),
            ],
        )?;
        root.present().map_err(oerr)?;
        Ok(())
    }
}

/// Plot a trajectory to `path` (`.svg` or `.png`): the lab path (two
/// projections) and the swimmer-frame velocities over time.
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_trajectory(traj: &Trajectory, path: &Path, title: &str, system: System) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(disabled());
    #[cfg(feature = "plot")]
    {
        if traj.samples.len() < 2 {
            return Err(Error::Output("plot: need at least two samples".into()));
        }
        render(
            path,
            (1200, 900),
            &TrajectoryFigure {
                traj,
                title,
                system,
            },
        )
    }
}

/// Time series of the swimmer-frame velocities V_x, V_y, V_z and Ω_x in four
/// panels (the paper's Fig. 4).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_velocities(traj: &Trajectory, path: &Path, title: &str, system: System) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(disabled());
    #[cfg(feature = "plot")]
    {
        let s = &traj.samples;
        if s.len() < 2 {
            return Err(Error::Output("plot: need at least two samples".into()));
        }
        let series = |f: &dyn Fn(&crate::kinematics::Sample) -> f64| -> Vec<(f64, f64)> {
            s.iter().map(|p| (p.time, f(p))).collect()
        };
        let t = axis("t", Quantity::Time);
        plot_grid(
            path,
            title,
            system,
            &[
                (
                    "V_x",
                    t,
                    axis("V_x", Quantity::Speed),
                    vec![("V_x", series(&|p| p.state.velocity.x))],
                ),
                (
                    "V_y",
                    t,
                    axis("V_y", Quantity::Speed),
                    vec![("V_y", series(&|p| p.state.velocity.y))],
                ),
                (
                    "V_z",
                    t,
                    axis("V_z", Quantity::Speed),
                    vec![("V_z", series(&|p| p.state.velocity.z))],
                ),
                (
                    "Ω_x",
                    t,
                    axis("Ω_x", Quantity::AngularVelocity),
                    vec![("Ω_x", series(&|p| p.state.angular_velocity.x))],
                ),
            ],
        )
    }
}

/// One panel of [`plot_grid`]: title, axes, curves.
pub type Panel<'a> = (&'a str, Axis<'a>, Axis<'a>, Vec<(&'a str, Vec<(f64, f64)>)>);

#[cfg(feature = "plot")]
struct GridFigure<'a> {
    title: &'a str,
    system: System,
    panels: &'a [Panel<'a>],
}

#[cfg(feature = "plot")]
impl Figure for GridFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(oerr)?;
        let root = root.titled(self.title, ("sans-serif", 22)).map_err(oerr)?;
        let n = self.panels.len();
        let cols = if n <= 3 { n } else { 2 };
        let rows = n.div_ceil(cols.max(1));
        let areas = root.split_evenly((rows, cols));
        for (area, (t, x, y, curves)) in areas.iter().zip(self.panels) {
            multi_panel(area, self.system, t, *x, *y, curves)?;
        }
        root.present().map_err(oerr)?;
        Ok(())
    }
}

/// Panels of curves, two per row (one row for up to three panels).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_grid(path: &Path, title: &str, system: System, panels: &[Panel<'_>]) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(disabled());
    #[cfg(feature = "plot")]
    {
        if panels.is_empty() || panels.iter().any(|p| p.3.iter().any(|c| c.1.len() < 2)) {
            return Err(Error::Output("plot: need at least two points".into()));
        }
        let rows = if panels.len() <= 3 {
            1
        } else {
            panels.len().div_ceil(2)
        };
        let size = if rows == 1 {
            (500 * panels.len() as u32, 500)
        } else {
            (1200, 450 * rows as u32)
        };
        render(
            path,
            size,
            &GridFigure {
                title,
                system,
                panels,
            },
        )
    }
}

#[cfg(feature = "plot")]
struct OutlineFigure<'a> {
    title: &'a str,
    system: System,
    curves: &'a [(&'a str, Vec<(f64, f64)>)],
}

#[cfg(feature = "plot")]
impl Figure for OutlineFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(oerr)?;
        let root = root.titled(self.title, ("sans-serif", 20)).map_err(oerr)?;
        let all = || self.curves.iter().flat_map(|(_, v)| v.iter());
        let sl = scale(
            self.system,
            Quantity::Length,
            max_abs(all().flat_map(|p| [p.0, p.1])),
        );
        let k = sl.factor;
        let (x0, x1) = range(all().map(|p| p.0 * k));
        let (y0, y1) = range(all().map(|p| p.1 * k));
        // Equal scales on both axes: widen the narrower range to the
        // plotting area's aspect (margins and label areas subtracted).
        let (w, h) = root.dim_in_pixel();
        let (pw, ph) = (w as f64 - 110.0, h as f64 - 75.0);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let s = ((x1 - x0) / pw).max((y1 - y0) / ph) * 1.12;
        let (x0, x1, y0, y1) = (
            cx - 0.5 * s * pw,
            cx + 0.5 * s * pw,
            cy - 0.5 * s * ph,
            cy + 0.5 * s * ph,
        );
        let mut chart = ChartBuilder::on(&root)
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(oerr)?;
        let (spx, spy) = (x1 - x0, y1 - y0);
        chart
            .configure_mesh()
            .x_desc(sl.label("x"))
            .y_desc(sl.label("r"))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .x_label_formatter(&|v| tick(*v, spx))
            .y_label_formatter(&|v| tick(*v, spy))
            .draw()
            .map_err(oerr)?;
        for (i, (name, v)) in self.curves.iter().enumerate() {
            let c = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    v.iter().map(|p| (p.0 * k, p.1 * k)),
                    c.stroke_width(2),
                ))
                .map_err(oerr)?
                .label(*name)
                .legend(move |(a, b)| {
                    PathElement::new(vec![(a, b), (a + 20, b)], c.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(oerr)?;
        root.present().map_err(oerr)?;
        Ok(())
    }
}

/// Closed outlines (body meridians) drawn at equal scales on both axes.
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_outlines(
    path: &Path,
    title: &str,
    system: System,
    curves: &[(&str, Vec<(f64, f64)>)],
) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(disabled());
    #[cfg(feature = "plot")]
    {
        if curves.is_empty() || curves.iter().any(|c| c.1.len() < 2) {
            return Err(Error::Output("plot: need at least two points".into()));
        }
        render(
            path,
            (1000, 560),
            &OutlineFigure {
                title,
                system,
                curves,
            },
        )
    }
}

/// Several trajectories together (lab x(t), y(x), z(x), z(y)).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_compare(
    path: &Path,
    title: &str,
    system: System,
    runs: &[(&str, &Trajectory)],
) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(disabled());
    #[cfg(feature = "plot")]
    {
        let get =
            |f: &dyn Fn(&crate::kinematics::Sample) -> (f64, f64)| -> Vec<(&str, Vec<(f64, f64)>)> {
                runs.iter()
                    .map(|(n, t)| (*n, t.samples.iter().map(f).collect()))
                    .collect()
            };
        let len = Quantity::Length;
        plot_grid(
            path,
            title,
            system,
            &[
                (
                    "lab x against time",
                    axis("t", Quantity::Time),
                    axis("x (lab)", len),
                    get(&|s| (s.time, s.position.x)),
                ),
                (
                    "lab y against x",
                    axis("x (lab)", len),
                    axis("y (lab)", len),
                    get(&|s| (s.position.x, s.position.y)),
                ),
                (
                    "lab z against x",
                    axis("x (lab)", len),
                    axis("z (lab)", len),
                    get(&|s| (s.position.x, s.position.z)),
                ),
                (
                    "lateral path: z against y",
                    axis("y (lab)", len),
                    axis("z (lab)", len),
                    get(&|s| (s.position.y, s.position.z)),
                ),
            ],
        )
    }
}

/// One run for [`plot_wall`]: a label and its three series, as
/// `(x, y)` points: the path projected on the wall (in-plane axes e₁, e₂
/// seen from the fluid side), the direction of travel per period (time,
/// mrad) and the body-centre distance to the wall (time, length).
pub type WallRun<'a> = (&'a str, [&'a [(f64, f64)]; 3]);

/// Plot runs above a plane wall: the path seen from the fluid side, the
/// direction of travel per period, and the distance to the wall.
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_wall(path: &Path, title: &str, system: System, runs: &[WallRun<'_>]) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(disabled());
    #[cfg(feature = "plot")]
    {
        let series = |k: usize| -> Vec<(&str, Vec<(f64, f64)>)> {
            runs.iter().map(|(l, s)| (*l, s[k].to_vec())).collect()
        };
        let len = Quantity::Length;
        plot_grid(
            path,
            title,
            system,
            &[
                (
                    "path on the wall, seen from the fluid side",
                    axis("along e₁", len),
                    axis("along e₂", len),
                    series(0),
                ),
                (
                    "direction of travel about the normal (< 0 clockwise)",
                    axis("t", Quantity::Time),
                    axis("heading (mrad)", Quantity::Number),
                    series(1),
                ),
                (
                    "body-centre distance to the wall",
                    axis("t", Quantity::Time),
                    axis("distance", len),
                    series(2),
                ),
            ],
        )
    }
}

/// Plot a long run above a plane wall: the path seen from the fluid side
/// (`[path, height, pitch]`: in-plane `(e₁, e₂)` points, then the section
/// points' height and pitch in degrees against time).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_wall_orbit(
    path: &Path,
    title: &str,
    system: System,
    series: [&[(f64, f64)]; 3],
) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(disabled());
    #[cfg(feature = "plot")]
    {
        let len = Quantity::Length;
        let one = |k: usize| vec![("wall table", series[k].to_vec())];
        plot_grid(
            path,
            title,
            system,
            &[
                (
                    "path on the wall, seen from the fluid side",
                    axis("along e₁", len),
                    axis("along e₂", len),
                    one(0),
                ),
                (
                    "height of the body centre, once per tail turn",
                    axis("t", Quantity::Time),
                    axis("height", len),
                    one(1),
                ),
                (
                    "pitch toward the wall, once per tail turn",
                    axis("t", Quantity::Time),
                    axis("pitch (deg)", Quantity::Number),
                    one(2),
                ),
            ],
        )
    }
}

#[cfg(all(test, feature = "plot"))]
mod tests {
    use super::tick;

    #[test]
    fn a_flat_curve_gets_a_readable_range() {
        let (lo, hi) = super::range([-0.033776, -0.033776 + 1e-12].into_iter());
        assert!((hi - lo - 0.02 * 0.033776 * 2.0).abs() < 1e-6);
        assert_eq!(super::range([0.0, 0.0].into_iter()), (-1.0, 1.0));
    }

    #[test]
    fn ticks_are_readable() {
        assert_eq!(tick(3.4e-21, 2.0), "0");
        assert_eq!(tick(0.5, 1.0), "0.5");
        assert_eq!(tick(0.25, 0.82), "0.25");
        assert_eq!(tick(12.0, 40.0), "12");
        assert_eq!(tick(250.0, 600.0), "250");
        assert_eq!(tick(2.5e-7, 1e-6), "2.50e-7");
    }
}
