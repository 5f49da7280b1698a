//! Flow on a plane: speed as colour, in-plane streamlines, the parts'
//! cross-sections (the paper's Figs. 5–6).
//!
//! Streamlines follow the in-plane velocity, bilinearly interpolated on the
//! grid, with classical RK4 on the unit direction field (step a quarter of
//! a grid cell), seeded evenly and kept apart by the rule of Jobard & Lefer
//! (1997, "Creating evenly-spaced streamlines of arbitrary density"): a line
//! stops where it comes within half the separation of another line. A line
//! stops at a part (a grid cell with a corner inside a part), at the edge of
//! the plane, at a stagnation point (speed below 1e-6 of the largest) or
//! when it closes on itself.

#![cfg_attr(not(feature = "plot"), allow(unused_imports))]

#[cfg(feature = "plot")]
use super::{Figure, oerr, render, tick};
use crate::error::{Error, Result};
use crate::output::units::{Quantity, System, scale};
#[cfg(feature = "plot")]
use plotters::coord::Shift;
#[cfg(feature = "plot")]
use plotters::prelude::*;
#[cfg(feature = "plot")]
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;

/// The flow on a plane grid, as plotted.
#[derive(Debug, Clone)]
pub struct PlaneField<'a> {
    /// `[a0, a1, b0, b1]` of the in-plane coordinates.
    pub extent: [f64; 4],
    /// Points along `a` (fastest).
    pub na: usize,
    /// Points along `b`.
    pub nb: usize,
    /// Names of the in-plane coordinates (`x`, `y`).
    pub names: (&'a str, &'a str),
    /// In-plane velocity components at each point, `None` inside a part.
    pub velocity: &'a [Option<[f64; 2]>],
    /// Speed (all three components) at each point.
    pub speed: &'a [Option<f64>],
    /// Closed outlines of parts cut by the plane (drawn as lines).
    pub outlines: &'a [Vec<(f64, f64)>],
    /// The tail's centreline projected onto the plane, drawn as a band of
    /// its diameter but at least 3 pixels wide (a 12 nm tail would
    /// otherwise be invisible); empty for none.
    pub tail: &'a [(f64, f64)],
    /// The tail's radius `r_t` (plane units).
    pub tail_radius: f64,
}

impl PlaneField<'_> {
    fn check(&self) -> Result<()> {
        let n = self.na.saturating_mul(self.nb);
        if self.na < 2 || self.nb < 2 || self.velocity.len() != n || self.speed.len() != n {
            return Err(Error::Output(
                "plot: the field does not match its grid".into(),
            ));
        }
        Ok(())
    }

    fn cell(&self) -> (f64, f64) {
        (
            (self.extent[1] - self.extent[0]) / (self.na - 1) as f64,
            (self.extent[3] - self.extent[2]) / (self.nb - 1) as f64,
        )
    }

    /// Bilinear interpolation of the in-plane velocity at `(a, b)`; `None`
    /// outside the grid or in a cell touching a part.
    pub fn at(&self, a: f64, b: f64) -> Option<[f64; 2]> {
        let (da, db) = self.cell();
        let (fa, fb) = ((a - self.extent[0]) / da, (b - self.extent[2]) / db);
        if !(fa >= 0.0 && fb >= 0.0 && fa <= (self.na - 1) as f64 && fb <= (self.nb - 1) as f64) {
            return None;
        }
        let i = (fa.floor() as usize).min(self.na - 2);
        let j = (fb.floor() as usize).min(self.nb - 2);
        let (s, t) = (fa - i as f64, fb - j as f64);
        let g = |i: usize, j: usize| self.velocity[j * self.na + i];
        let (v00, v10, v01, v11) = (g(i, j)?, g(i + 1, j)?, g(i, j + 1)?, g(i + 1, j + 1)?);
        let mut out = [0.0; 2];
        for (k, o) in out.iter_mut().enumerate() {
            *o = (1.0 - s) * (1.0 - t) * v00[k]
                + s * (1.0 - t) * v10[k]
                + (1.0 - s) * t * v01[k]
                + s * t * v11[k];
        }
        Some(out)
    }
}

/// Evenly spaced streamlines `separation` apart (in the plane's length units).
pub fn streamlines(field: &PlaneField<'_>, separation: f64) -> Result<Vec<Vec<(f64, f64)>>> {
    field.check()?;
    let [a0, a1, b0, b1] = field.extent;
    if !(separation.is_finite() && separation > 0.0) {
        return Err(Error::Output(
            "plot: streamline separation must be > 0".into(),
        ));
    }
    let vmax = field
        .velocity
        .iter()
        .flatten()
        .map(|v| v[0].hypot(v[1]))
        .fold(0.0, f64::max);
    if vmax == 0.0 {
        return Ok(Vec::new());
    }
    let (da, db) = field.cell();
    let h = 0.25 * da.min(db);
    let test = 0.5 * separation;
    // Buckets of side `separation` holding the accepted lines' points.
    let (ka, kb) = (
        ((a1 - a0) / separation).ceil() as usize + 1,
        ((b1 - b0) / separation).ceil() as usize + 1,
    );
    let mut buckets: Vec<Vec<(f64, f64)>> = vec![Vec::new(); ka * kb];
    let bucket = |p: (f64, f64)| {
        let i = (((p.0 - a0) / separation).floor().max(0.0) as usize).min(ka - 1);
        let j = (((p.1 - b0) / separation).floor().max(0.0) as usize).min(kb - 1);
        (i, j)
    };
    let near = |buckets: &[Vec<(f64, f64)>], p: (f64, f64), d: f64| {
        let (i, j) = bucket(p);
        for jj in j.saturating_sub(1)..=(j + 1).min(kb - 1) {
            for ii in i.saturating_sub(1)..=(i + 1).min(ka - 1) {
                if buckets[jj * ka + ii]
                    .iter()
                    .any(|q| (q.0 - p.0).hypot(q.1 - p.1) < d)
                {
                    return true;
                }
            }
        }
        false
    };
    let dir = |p: (f64, f64), sign: f64| -> Option<(f64, f64)> {
        let v = field.at(p.0, p.1)?;
        let s = v[0].hypot(v[1]);
        if s < 1e-6 * vmax {
            return None;
        }
        Some((sign * v[0] / s, sign * v[1] / s))
    };
    let max_steps = 8 * (field.na + field.nb) * 4;
    // A line may not come back within a quarter separation of its own
    // earlier points (those more than two separations of arc back): the
    // in-plane projection of a 3-D flow has foci, around which a line
    // would otherwise wind into a knot. A closed orbit still closes: its
    // return to the start is tested first.
    let own_gap = 0.25 * separation;
    let own_lag = (2.0 * separation / h).ceil() as usize + 2;
    let trace = |buckets: &[Vec<(f64, f64)>], start: (f64, f64), sign: f64| {
        let mut pts: Vec<(f64, f64)> = Vec::new();
        let mut mine: Vec<Vec<usize>> = vec![Vec::new(); ka * kb];
        let mut p = start;
        for step in 0..max_steps {
            let k1 = match dir(p, sign) {
                Some(k) => k,
                None => break,
            };
            let q = |k: (f64, f64), c: f64| (p.0 + c * h * k.0, p.1 + c * h * k.1);
            let Some(k2) = dir(q(k1, 0.5), sign) else {
                break;
            };
            let Some(k3) = dir(q(k2, 0.5), sign) else {
                break;
            };
            let Some(k4) = dir(q(k3, 1.0), sign) else {
                break;
            };
            let next = (
                p.0 + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                p.1 + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
            );
            if field.at(next.0, next.1).is_none() || near(buckets, next, test) {
                break;
            }
            // Closed on itself: back within a step of the start.
            if step > 8 && (next.0 - start.0).hypot(next.1 - start.1) < h {
                pts.push(start);
                break;
            }
            let near_start = (next.0 - start.0).hypot(next.1 - start.1) < 2.0 * own_gap;
            if !near_start && pts.len() > own_lag {
                let (i, j) = bucket(next);
                let recent = pts.len() - own_lag;
                let knot = (j.saturating_sub(1)..=(j + 1).min(kb - 1)).any(|jj| {
                    (i.saturating_sub(1)..=(i + 1).min(ka - 1)).any(|ii| {
                        mine[jj * ka + ii].iter().any(|&k| {
                            k < recent && (pts[k].0 - next.0).hypot(pts[k].1 - next.1) < own_gap
                        })
                    })
                });
                if knot {
                    break;
                }
            }
            let (i, j) = bucket(next);
            mine[j * ka + i].push(pts.len());
            pts.push(next);
            p = next;
        }
        pts
    };
    let mut lines = Vec::new();
    let (sa, sb) = (
        ((a1 - a0) / separation).floor() as usize,
        ((b1 - b0) / separation).floor() as usize,
    );
    for j in 0..sb.max(1) {
        for i in 0..sa.max(1) {
            let seed = (
                a0 + separation * (i as f64 + 0.5),
                b0 + separation * (j as f64 + 0.5),
            );
            if dir(seed, 1.0).is_none() || near(&buckets, seed, separation) {
                continue;
            }
            let back = trace(&buckets, seed, -1.0);
            let fwd = trace(&buckets, seed, 1.0);
            let mut line: Vec<(f64, f64)> = back.into_iter().rev().collect();
            line.push(seed);
            line.extend(fwd);
            if line.len() < 4 {
                continue;
            }
            for p in &line {
                let (i, j) = bucket(*p);
                buckets[j * ka + i].push(*p);
            }
            lines.push(line);
        }
    }
    Ok(lines)
}

/// Stroke width (pixels) of the tail's band: its diameter at `per_unit`
/// pixels per plane unit, at least 3 pixels, at most 40.
pub fn tail_width(radius: f64, per_unit: f64) -> u32 {
    let d = 2.0 * radius * per_unit;
    if d.is_finite() {
        d.round().clamp(3.0, 40.0) as u32
    } else {
        3
    }
}

/// Axis ranges holding `extent = [a0, a1, b0, b1]` with the same length
/// per pixel on both axes for a plotting area of `px = (width, height)`
/// pixels: the axis with more pixels per unit is widened about its middle.
pub fn equal_scale(extent: [f64; 4], px: (f64, f64)) -> [f64; 4] {
    let [a0, a1, b0, b1] = extent;
    let (w, h) = px;
    let per = ((a1 - a0) / w).max((b1 - b0) / h);
    let (ac, bc) = (0.5 * (a0 + a1), 0.5 * (b0 + b1));
    [
        ac - 0.5 * per * w,
        ac + 0.5 * per * w,
        bc - 0.5 * per * h,
        bc + 0.5 * per * h,
    ]
}

#[cfg(feature = "plot")]
struct FlowFigure<'a> {
    title: &'a str,
    system: System,
    field: &'a PlaneField<'a>,
    lines: Vec<Vec<(f64, f64)>>,
}

#[cfg(feature = "plot")]
impl Figure for FlowFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        let f = self.field;
        let [a0, a1, b0, b1] = f.extent;
        root.fill(&WHITE).map_err(oerr)?;
        let root = root.titled(self.title, ("sans-serif", 20)).map_err(oerr)?;
        let (w, _) = root.dim_in_pixel();
        let (main, bar) = root.split_horizontally(w.saturating_sub(130));
        let sl = scale(
            self.system,
            Quantity::Length,
            [a0, a1, b0, b1]
                .iter()
                .fold(0.0, |m: f64, v| m.max(v.abs())),
        );
        let smax = f.speed.iter().flatten().fold(0.0, |m: f64, v| m.max(*v));
        let sv = scale(self.system, Quantity::Speed, smax);
        let k = sl.factor;
        // Equal scales on both spatial axes (a sphere stays round): the
        // plotting area's pixels (the area less margins and label areas)
        // decide the ranges, the shorter-per-pixel axis padded.
        let (mw, mh) = main.dim_in_pixel();
        let px = (
            f64::from(mw.saturating_sub(2 * 10 + 70)).max(1.0),
            f64::from(mh.saturating_sub(2 * 10 + 45)).max(1.0),
        );
        let [ra0, ra1, rb0, rb1] = equal_scale([a0, a1, b0, b1], px);
        let mut chart = ChartBuilder::on(&main)
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(ra0 * k..ra1 * k, rb0 * k..rb1 * k)
            .map_err(oerr)?;
        let (spa, spb) = ((a1 - a0) * k, (b1 - b0) * k);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(sl.label(f.names.0))
            .y_desc(sl.label(f.names.1))
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .x_label_formatter(&|v| tick(*v, spa))
            .y_label_formatter(&|v| tick(*v, spb))
            .draw()
            .map_err(oerr)?;
        let (da, db) = f.cell();
        let cells = (0..f.nb).flat_map(|j| (0..f.na).map(move |i| (i, j)));
        chart
            .draw_series(cells.map(|(i, j)| {
                let (a, b) = (a0 + da * i as f64, b0 + db * j as f64);
                let c = match f.speed[j * f.na + i] {
                    Some(s) if smax > 0.0 => ViridisRGB::get_color_normalized(s, 0.0, smax),
                    Some(_) => ViridisRGB::get_color_normalized(0.0, 0.0, 1.0),
                    None => RGBColor(150, 150, 150),
                };
                Rectangle::new(
                    [
                        ((a - 0.5 * da) * k, (b - 0.5 * db) * k),
                        ((a + 0.5 * da) * k, (b + 0.5 * db) * k),
                    ],
                    c.filled(),
                )
            }))
            .map_err(oerr)?;
        for line in &self.lines {
            chart
                .draw_series(LineSeries::new(
                    line.iter().map(|p| (p.0 * k, p.1 * k)),
                    WHITE.mix(0.9).stroke_width(1),
                ))
                .map_err(oerr)?;
            // An arrowhead at the middle shows the direction.
            let m = line.len() / 2;
            if m >= 1 && m + 1 < line.len() {
                let (p, q) = (line[m - 1], line[m + 1]);
                let (dx, dy) = (q.0 - p.0, q.1 - p.1);
                let n = dx.hypot(dy).max(1e-300);
                let (ux, uy) = (dx / n, dy / n);
                let s = 0.012 * (a1 - a0).max(b1 - b0);
                let tip = line[m];
                let wing = |sg: f64| {
                    (
                        (tip.0 - s * ux + sg * 0.5 * s * uy) * k,
                        (tip.1 - s * uy - sg * 0.5 * s * ux) * k,
                    )
                };
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        vec![(tip.0 * k, tip.1 * k), wing(1.0), wing(-1.0)],
                        WHITE.filled(),
                    )))
                    .map_err(oerr)?;
            }
        }
        for o in f.outlines {
            chart
                .draw_series(LineSeries::new(
                    o.iter().map(|p| (p.0 * k, p.1 * k)),
                    BLACK.stroke_width(2),
                ))
                .map_err(oerr)?;
        }
        if f.tail.len() > 1 {
            let per_unit = px.0 / (ra1 - ra0);
            let width = tail_width(f.tail_radius, per_unit);
            chart
                .draw_series(LineSeries::new(
                    f.tail.iter().map(|p| (p.0 * k, p.1 * k)),
                    RGBColor(60, 60, 60).stroke_width(width),
                ))
                .map_err(oerr)?;
        }
        // Colour bar.
        let top = smax * sv.factor;
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(20)
            .margin_bottom(55)
            .margin_right(10)
            .y_label_area_size(70)
            .caption(sv.label("speed"), ("sans-serif", 15))
            .build_cartesian_2d(0.0..1.0, 0.0..top.max(1e-300))
            .map_err(oerr)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style(("sans-serif", 14))
            .y_label_formatter(&|v| tick(*v, top))
            .draw()
            .map_err(oerr)?;
        let nbar = 100;
        cb.draw_series((0..nbar).map(|i| {
            let (lo, hi) = (
                top * i as f64 / nbar as f64,
                top * (i + 1) as f64 / nbar as f64,
            );
            Rectangle::new(
                [(0.0, lo), (1.0, hi)],
                ViridisRGB::get_color_normalized(0.5 * (lo + hi), 0.0, top.max(1e-300)).filled(),
            )
        }))
        .map_err(oerr)?;
        root.present().map_err(oerr)?;
        Ok(())
    }
}

/// Plot the flow on a plane to `path` (`.svg` or `.png`): speed as colour,
/// streamlines 1/24 of the plane's longer side apart, grey inside parts.
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_flow(path: &Path, title: &str, system: System, field: &PlaneField<'_>) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(super::disabled());
    #[cfg(feature = "plot")]
    {
        field.check()?;
        let [a0, a1, b0, b1] = field.extent;
        let sep = (a1 - a0).max(b1 - b0) / 24.0;
        let lines = streamlines(field, sep)?;
        let ratio = ((b1 - b0) / (a1 - a0)).clamp(0.2, 3.0);
        let w = 1100u32;
        let h = ((w - 210) as f64 * ratio) as u32 + 110;
        render(
            path,
            (w, h.clamp(300, 1400)),
            &FlowFigure {
                title,
                system,
                field,
                lines,
            },
        )
    }
}

#[cfg(all(test, feature = "plot"))]
mod tests {
    use super::*;

    fn grid(
        n: usize,
        f: impl Fn(f64, f64) -> Option<[f64; 2]>,
    ) -> (Vec<Option<[f64; 2]>>, Vec<Option<f64>>) {
        let mut v = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (a, b) = (
                    -1.0 + 2.0 * i as f64 / (n - 1) as f64,
                    -1.0 + 2.0 * j as f64 / (n - 1) as f64,
                );
                v.push(f(a, b));
            }
        }
        let s = v.iter().map(|x| x.map(|x| x[0].hypot(x[1]))).collect();
        (v, s)
    }

    #[test]
    fn lines_do_not_wind_into_knots_at_a_focus() {
        // A spiral into the origin, u = (−b − 0.1 a, a − 0.1 b): without
        // the self-approach stop a line winds dozens of times (issue #32's
        // white knots). No line comes within a quarter separation of its own
        // points more than two separations of arc back.
        let (v, s) = grid(41, |a, b| Some([-b - 0.1 * a, a - 0.1 * b]));
        let f = PlaneField {
            extent: [-1.0, 1.0, -1.0, 1.0],
            na: 41,
            nb: 41,
            names: ("x", "y"),
            velocity: &v,
            speed: &s,
            outlines: &[],
            tail: &[],
            tail_radius: 0.0,
        };
        let sep: f64 = 0.1;
        let h: f64 = 0.25 * 0.05;
        let lag = (2.0 * sep / h).ceil() as usize + 2;
        for l in streamlines(&f, sep).unwrap() {
            for (k, p) in l.iter().enumerate() {
                let near_start = (p.0 - l[0].0).hypot(p.1 - l[0].1) < 0.5 * sep;
                for q in l.iter().take(k.saturating_sub(lag)) {
                    assert!(near_start || (p.0 - q.0).hypot(p.1 - q.1) >= 0.25 * sep - 1e-12);
                }
            }
        }
    }

    #[test]
    fn thin_tails_stay_visible() {
        // 12 nm on a 12 µm-wide plot of 800 px: 0.8 px, drawn as 3.
        assert_eq!(tail_width(12e-9, 800.0 / 12e-6), 3);
        // The base case's r_t = 0.05 D at 200 px/D: its 20 px diameter.
        assert_eq!(tail_width(0.05, 200.0), 20);
    }

    #[test]
    fn equal_scales_keep_the_extent_and_the_aspect() {
        // Issue #32: a sphere was drawn as an ellipse. Units per pixel
        // equal on both axes, the extent inside the ranges.
        for (extent, px) in [
            ([-1.0, 3.2, -1.0, 1.0], (800.0, 445.0)),
            ([0.0, 1.0, -5.0, 5.0], (900.0, 300.0)),
        ] {
            let r = equal_scale(extent, px);
            let (ua, ub) = ((r[1] - r[0]) / px.0, (r[3] - r[2]) / px.1);
            assert!((ua - ub).abs() < 1e-12 * ua, "{ua} vs {ub}");
            assert!(
                r[0] <= extent[0] && r[1] >= extent[1] && r[2] <= extent[2] && r[3] >= extent[3]
            );
            // One axis is exactly its extent (no waste on both).
            assert!(
                ((r[1] - r[0]) - (extent[1] - extent[0])).abs() < 1e-12
                    || ((r[3] - r[2]) - (extent[3] - extent[2])).abs() < 1e-12
            );
        }
    }

    #[test]
    fn streamlines_of_a_rigid_rotation_are_circles() {
        // u = (−b, a): the streamlines are circles about the origin; RK4 with
        // a quarter-cell step on a bilinear field (exact for a linear field)
        // keeps the radius to round-off over a turn.
        let (v, s) = grid(41, |a, b| Some([-b, a]));
        let f = PlaneField {
            extent: [-1.0, 1.0, -1.0, 1.0],
            na: 41,
            nb: 41,
            names: ("x", "y"),
            velocity: &v,
            speed: &s,
            outlines: &[],
            tail: &[],
            tail_radius: 0.0,
        };
        let lines = streamlines(&f, 0.1).unwrap();
        assert!(lines.len() >= 6, "{} lines", lines.len());
        for l in &lines {
            let r0 = l[0].0.hypot(l[0].1);
            for p in l {
                let r = p.0.hypot(p.1);
                assert!((r - r0).abs() < 1e-6 * r0.max(1.0), "radius {r0} -> {r}");
            }
        }
        // Lines are kept at least half a separation apart (Jobard–Lefer).
        for (i, a) in lines.iter().enumerate() {
            for b in &lines[i + 1..] {
                let d = a
                    .iter()
                    .flat_map(|p| b.iter().map(move |q| (p.0 - q.0).hypot(p.1 - q.1)))
                    .fold(f64::INFINITY, f64::min);
                assert!(d >= 0.05 - 1e-9, "lines {d} apart");
            }
        }
    }

    #[test]
    fn streamlines_stop_at_parts_and_run_straight_in_a_uniform_flow() {
        // Uniform flow along a, a disc of radius 0.3 inside a part.
        let (v, s) = grid(41, |a, b| {
            if a.hypot(b) < 0.3 {
                None
            } else {
                Some([1.0, 0.0])
            }
        });
        let f = PlaneField {
            extent: [-1.0, 1.0, -1.0, 1.0],
            na: 41,
            nb: 41,
            names: ("x", "y"),
            velocity: &v,
            speed: &s,
            outlines: &[],
            tail: &[],
            tail_radius: 0.0,
        };
        let lines = streamlines(&f, 0.2).unwrap();
        assert!(!lines.is_empty());
        for l in &lines {
            let b = l[0].1;
            for p in l {
                assert!((p.1 - b).abs() < 1e-12, "a uniform flow bends");
                // Never closer to the part than one grid cell (0.05).
                assert!(p.0.hypot(p.1) > 0.3 - 1e-9);
            }
        }
    }
}
