//! A map of a scalar over two parameters (the tail search's objective):
//! cells coloured by value (viridis), invalid cells grey, the optimum
//! marked; the grid log-spaced, the axes in readable length units.

#![cfg_attr(not(feature = "plot"), allow(unused_imports))]

#[cfg(feature = "plot")]
use super::{Figure, oerr, register_font, render, tick};
use crate::error::{Error, Result};
use crate::output::units::{Quantity, System, scale};
#[cfg(feature = "plot")]
use plotters::coord::Shift;
#[cfg(feature = "plot")]
use plotters::prelude::*;
#[cfg(feature = "plot")]
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;

/// The data of [`plot_map`].
#[derive(Debug, Clone, Copy)]
pub struct Map<'a> {
    /// Name of the first parameter (a length).
    pub x_name: &'a str,
    /// Name of the second parameter (a length).
    pub y_name: &'a str,
    /// Grid of the first parameter (increasing).
    pub x: &'a [f64],
    /// Grid of the second.
    pub y: &'a [f64],
    /// `values[j][i]` at `(x[i], y[j])`; `None` where undefined.
    pub values: &'a [Vec<Option<f64>>],
    /// The optimum `(x, y)`, marked.
    pub optimum: (f64, f64),
}

#[cfg(feature = "plot")]
struct MapFigure<'a> {
    title: &'a str,
    system: System,
    map: &'a Map<'a>,
}

#[cfg(feature = "plot")]
/// Cell edges: geometric midpoints between grid values.
fn edges(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(v[0] * (v[0] / v[1]).sqrt());
    for w in v.windows(2) {
        e.push((w[0] * w[1]).sqrt());
    }
    e.push(v[n - 1] * (v[n - 1] / v[n - 2]).sqrt());
    e
}

#[cfg(feature = "plot")]
impl Figure for MapFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        let m = self.map;
        root.fill(&WHITE).map_err(oerr)?;
        let root = root.titled(self.title, ("sans-serif", 18)).map_err(oerr)?;
        let sx = scale(
            self.system,
            Quantity::Length,
            m.x.iter().fold(0.0, |a, b| a.max(*b)),
        );
        let sy = scale(
            self.system,
            Quantity::Length,
            m.y.iter().fold(0.0, |a, b| a.max(*b)),
        );
        let (ex, ey) = (edges(m.x), edges(m.y));
        let (kx, ky) = (sx.factor, sy.factor);
        let (x0, x1) = (ex[0] * kx, ex[ex.len() - 1] * kx);
        let (y0, y1) = (ey[0] * ky, ey[ey.len() - 1] * ky);
        let vals = m.values.iter().flatten().flatten();
        let lo = vals.clone().fold(f64::INFINITY, |a, b| a.min(*b));
        let hi = vals.fold(f64::NEG_INFINITY, |a, b| a.max(*b));
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(oerr)?;
        let (spx, spy) = (x1 - x0, y1 - y0);
        chart
            .configure_mesh()
            .x_desc(sx.label(m.x_name))
            .y_desc(sy.label(m.y_name))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .x_label_formatter(&|v| tick(*v, spx))
            .y_label_formatter(&|v| tick(*v, spy))
            .draw()
            .map_err(oerr)?;
        let mut cells = Vec::new();
        for (j, row) in m.values.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                let colour = match v {
                    Some(v) if hi > lo => ViridisRGB::get_color_normalized(*v, lo, hi).filled(),
                    Some(_) => ViridisRGB::get_color_normalized(0.5, 0.0, 1.0).filled(),
                    None => RGBColor(200, 200, 200).filled(),
                };
                cells.push(Rectangle::new(
                    [(ex[i] * kx, ey[j] * ky), (ex[i + 1] * kx, ey[j + 1] * ky)],
                    colour,
                ));
            }
        }
        chart.draw_series(cells).map_err(oerr)?;
        let (ox, oy) = (m.optimum.0 * kx, m.optimum.1 * ky);
        chart
            .draw_series(std::iter::once(Cross::new(
                (ox, oy),
                8,
                RED.stroke_width(3),
            )))
            .map_err(oerr)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!(
                    "optimum; colour {} (dark) to {} (bright); grey: invalid tube",
                    tick(lo, hi - lo),
                    tick(hi, hi - lo)
                ),
                (x0 * (x1 / x0).powf(0.02), y1 * (y0 / y1).powf(0.06)),
                ("sans-serif", 14).into_font().color(&WHITE),
            )))
            .map_err(oerr)?;
        root.present().map_err(oerr)?;
        Ok(())
    }
}

/// Plot `map` to `path` (`.svg` or `.png`).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_map(path: &Path, title: &str, system: System, map: &Map<'_>) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(super::disabled());
    #[cfg(feature = "plot")]
    {
        register_font();
        if map.x.len() < 2 || map.y.len() < 2 || map.values.len() != map.y.len() {
            return Err(Error::Output(
                "plot: a map needs a grid of at least 2×2".into(),
            ));
        }
        render(path, (900, 720), &MapFigure { title, system, map })
    }
}
