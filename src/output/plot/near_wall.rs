//! The near-wall Brownian ensemble's figure: the body centre's height and
//! the pitch over every walker's samples while it was in the table
//! (histograms, fraction of the samples per bin), and the distribution of
//! the radii of the circles the walkers swam along the wall (empirical
//! cumulative distribution), with the walkers' fates in the title.

#![cfg_attr(not(feature = "plot"), allow(unused_imports))]

#[cfg(feature = "plot")]
use super::{COLORS, Figure, oerr, render, tick};
use crate::error::{Error, Result};
use crate::output::units::{Quantity, System, scale};
#[cfg(feature = "plot")]
use plotters::coord::Shift;
#[cfg(feature = "plot")]
use plotters::prelude::*;
use std::path::Path;

/// What the figure shows (plain series; [`crate::app::brownian`] fills it).
#[derive(Debug, Clone, Copy)]
pub struct NearWallSeries<'a> {
    /// Height bin edges (length, the config's units).
    pub height_edges: &'a [f64],
    /// Fraction of the samples per height bin.
    pub height_fraction: &'a [f64],
    /// Pitch bin edges (rad; `> 0`: the tail end toward the wall).
    pub pitch_edges: &'a [f64],
    /// Fraction of the samples per pitch bin.
    pub pitch_fraction: &'a [f64],
    /// The circles' radii (length), sorted ascending; may be empty.
    pub radii: &'a [f64],
}

#[cfg(feature = "plot")]
struct NearWallFigure<'a> {
    title: &'a str,
    system: System,
    s: NearWallSeries<'a>,
}

/// One histogram panel: bars of `fraction` over `edges` (scaled by `factor`).
#[cfg(feature = "plot")]
fn histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    x_label: &str,
    edges: &[f64],
    fraction: &[f64],
    factor: f64,
) -> Result<()> {
    let (x0, x1) = (edges[0] * factor, edges[edges.len() - 1] * factor);
    let top = fraction.iter().fold(0.0f64, |m, v| m.max(*v)).max(1e-3) * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, 0.0..top)
        .map_err(oerr)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("fraction of samples")
        .label_style(("sans-serif", 13))
        .x_label_formatter(&|v| tick(*v, x1 - x0))
        .y_label_formatter(&|v| tick(*v, top))
        .draw()
        .map_err(oerr)?;
    chart
        .draw_series(fraction.iter().zip(edges.windows(2)).map(|(f, e)| {
            Rectangle::new(
                [(e[0] * factor, 0.0), (e[1] * factor, *f)],
                COLORS[0].mix(0.75).filled(),
            )
        }))
        .map_err(oerr)?;
    Ok(())
}

#[cfg(feature = "plot")]
impl Figure for NearWallFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(oerr)?;
        let root = root.titled(self.title, ("sans-serif", 20)).map_err(oerr)?;
        let panels = root.split_evenly((1, 3));
        let s = &self.s;
        let top = s.height_edges[s.height_edges.len() - 1];
        let sh = scale(self.system, Quantity::Length, top);
        histogram(
            &panels[0],
            "height of the body centre",
            &sh.label("height above the wall"),
            s.height_edges,
            s.height_fraction,
            sh.factor,
        )?;
        histogram(
            &panels[1],
            "pitch",
            "pitch (rad; > 0: tail toward the wall)",
            s.pitch_edges,
            s.pitch_fraction,
            1.0,
        )?;
        let area = &panels[2];
        if s.radii.is_empty() {
            area.draw(&Text::new(
                "no walker turned by 0.5 rad: no circle radii",
                (20, 200),
                ("sans-serif", 15),
            ))
            .map_err(oerr)?;
        } else {
            let last = s.radii[s.radii.len() - 1];
            let sr = scale(self.system, Quantity::Length, last);
            let (r0, r1) = (s.radii[0] * sr.factor, last * sr.factor);
            let pad = ((r1 - r0) * 0.05).max(r1.abs() * 1e-3).max(1e-12);
            let n = s.radii.len() as f64;
            let mut chart = ChartBuilder::on(area)
                .caption(
                    format!("circle radii ({} walkers)", s.radii.len()),
                    ("sans-serif", 17),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d((r0 - pad)..(r1 + pad), 0.0..1.02)
                .map_err(oerr)?;
            chart
                .configure_mesh()
                .x_desc(sr.label("radius of the circle along the wall"))
                .y_desc("fraction of those walkers ≤ radius")
                .label_style(("sans-serif", 13))
                .x_label_formatter(&|v| tick(*v, r1 - r0 + 2.0 * pad))
                .draw()
                .map_err(oerr)?;
            // The empirical distribution: a step up by 1/n at each radius.
            let mut steps = vec![(r0 - pad, 0.0)];
            for (k, r) in s.radii.iter().enumerate() {
                let x = r * sr.factor;
                steps.push((x, k as f64 / n));
                steps.push((x, (k + 1) as f64 / n));
            }
            steps.push((r1 + pad, 1.0));
            chart
                .draw_series(LineSeries::new(steps, COLORS[1].stroke_width(2)))
                .map_err(oerr)?;
        }
        root.present().map_err(oerr)?;
        Ok(())
    }
}

/// Plot a near-wall ensemble's height and pitch histograms and its circle
/// radii to `path` (`.svg`/`.png`).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_near_wall(
    path: &Path,
    title: &str,
    system: System,
    s: &NearWallSeries<'_>,
) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(super::disabled());
    #[cfg(feature = "plot")]
    {
        let shape = |edges: &[f64], fraction: &[f64]| {
            edges.len() >= 2
                && edges.len() == fraction.len() + 1
                && edges.windows(2).all(|e| e[0] < e[1])
                && edges.iter().chain(fraction).all(|v| v.is_finite())
        };
        if !shape(s.height_edges, s.height_fraction) || !shape(s.pitch_edges, s.pitch_fraction) {
            return Err(Error::Output(
                "plot: the near-wall histograms need increasing finite edges, one more than their bins".into(),
            ));
        }
        if !s.radii.windows(2).all(|r| r[0] <= r[1]) || !s.radii.iter().all(|r| r.is_finite()) {
            return Err(Error::Output(
                "plot: the circle radii must be finite and sorted".into(),
            ));
        }
        render(
            path,
            (1500, 520),
            &NearWallFigure {
                title,
                system,
                s: *s,
            },
        )
    }
}
