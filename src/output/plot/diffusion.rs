//! The Brownian ensemble's figure: mean-squared displacement and
//! orientation correlation against lag, on log axes, with the ballistic
//! (`∝ τ²`) and diffusive (`∝ τ`) slopes and the fitted exponential.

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
pub struct DiffusionSeries<'a> {
    /// Lags `τ`.
    pub lag: &'a [f64],
    /// `MSD(τ)`.
    pub msd: &'a [f64],
    /// `⟨e(t + τ)·e(t)⟩`.
    pub correlation: &'a [f64],
    /// Fitted long-time `D` (draws `6 D τ`, slope 1).
    pub translational_diffusion: Option<f64>,
    /// Fitted `D_r` (draws `e^{−2 D_r τ}`).
    pub rotational_diffusion: Option<f64>,
    /// Swimming speed `v` (draws the ballistic `v² τ²`, slope 2, if ≠ 0).
    pub speed: f64,
}

#[cfg(feature = "plot")]
struct DiffusionFigure<'a> {
    title: &'a str,
    system: System,
    s: DiffusionSeries<'a>,
}

#[cfg(feature = "plot")]
impl Figure for DiffusionFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(oerr)?;
        let root = root.titled(self.title, ("sans-serif", 20)).map_err(oerr)?;
        let (left, right) = root.split_horizontally(620);
        let s = &self.s;
        let sx = scale(
            self.system,
            Quantity::Time,
            s.lag.iter().fold(0.0, |m: f64, v| m.max(*v)),
        );
        let sa = scale(
            self.system,
            Quantity::Area,
            s.msd.iter().fold(0.0, |m: f64, v| m.max(*v)),
        );
        let pts: Vec<(f64, f64)> = s
            .lag
            .iter()
            .zip(s.msd)
            .filter(|(t, m)| **t > 0.0 && **m > 0.0)
            .map(|(t, m)| (t * sx.factor, m * sa.factor))
            .collect();
        let (x0, x1) = (pts[0].0, pts[pts.len() - 1].0);
        let (lo, hi) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
        let (y0, y1) = (lo / 3.0, hi * 3.0);
        let mut chart = ChartBuilder::on(&left)
            .caption("mean-squared displacement", ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(oerr)?;
        chart
            .configure_mesh()
            .x_desc(sx.label("lag τ"))
            .y_desc(sa.label("MSD"))
            .label_style(("sans-serif", 13))
            .x_label_formatter(&|v| tick(*v, *v))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(oerr)?;
        chart
            .draw_series(LineSeries::new(
                pts.iter().copied(),
                COLORS[0].stroke_width(3),
            ))
            .map_err(oerr)?
            .label("ensemble")
            .legend(|(a, b)| {
                PathElement::new(vec![(a, b), (a + 20, b)], COLORS[0].stroke_width(3))
            });
        let line = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
            (0..=60)
                .map(|k| x0 * (x1 / x0).powf(k as f64 / 60.0))
                .map(|x| (x, f(x / sx.factor) * sa.factor))
                .filter(|p| p.1 >= y0 && p.1 <= y1)
                .collect()
        };
        if let Some(d) = s.translational_diffusion.filter(|d| *d > 0.0) {
            chart
                .draw_series(LineSeries::new(
                    line(&|t| 6.0 * d * t),
                    COLORS[2].stroke_width(2),
                ))
                .map_err(oerr)?
                .label("diffusive 6Dτ (slope 1)")
                .legend(|(a, b)| {
                    PathElement::new(vec![(a, b), (a + 20, b)], COLORS[2].stroke_width(2))
                });
        }
        if s.speed != 0.0 {
            let v = s.speed;
            chart
                .draw_series(LineSeries::new(
                    line(&|t| v * v * t * t),
                    COLORS[1].stroke_width(2),
                ))
                .map_err(oerr)?
                .label("ballistic v²τ² (slope 2)")
                .legend(|(a, b)| {
                    PathElement::new(vec![(a, b), (a + 20, b)], COLORS[1].stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(oerr)?;

        let cpts: Vec<(f64, f64)> = s
            .lag
            .iter()
            .zip(s.correlation)
            .filter(|(t, _)| **t > 0.0)
            .map(|(t, c)| (t * sx.factor, *c))
            .collect();
        let cmin = cpts.iter().fold(0.0f64, |m, p| m.min(p.1));
        let mut chart = ChartBuilder::on(&right)
            .caption("orientation correlation ⟨e(t+τ)·e(t)⟩", ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((x0..x1).log_scale(), (cmin - 0.05)..1.05)
            .map_err(oerr)?;
        chart
            .configure_mesh()
            .x_desc(sx.label("lag τ"))
            .y_desc("C(τ)")
            .label_style(("sans-serif", 13))
            .x_label_formatter(&|v| tick(*v, *v))
            .draw()
            .map_err(oerr)?;
        chart
            .draw_series(LineSeries::new(
                cpts.iter().copied(),
                COLORS[0].stroke_width(3),
            ))
            .map_err(oerr)?
            .label("ensemble")
            .legend(|(a, b)| {
                PathElement::new(vec![(a, b), (a + 20, b)], COLORS[0].stroke_width(3))
            });
        if let Some(d) = s.rotational_diffusion {
            let f: Vec<(f64, f64)> = (0..=60)
                .map(|k| x0 * (x1 / x0).powf(k as f64 / 60.0))
                .map(|x| (x, (-2.0 * d * x / sx.factor).exp()))
                .collect();
            chart
                .draw_series(LineSeries::new(f, COLORS[1].stroke_width(2)))
                .map_err(oerr)?
                .label("fit e^(−2 D_r τ)")
                .legend(|(a, b)| {
                    PathElement::new(vec![(a, b), (a + 20, b)], COLORS[1].stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(oerr)?;
        root.present().map_err(oerr)?;
        Ok(())
    }
}

/// Plot an ensemble's MSD and orientation correlation to `path` (`.svg`/`.png`).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_diffusion(
    path: &Path,
    title: &str,
    system: System,
    s: &DiffusionSeries<'_>,
) -> Result<()> {
    #[cfg(not(feature = "plot"))]
    return Err(super::disabled());
    #[cfg(feature = "plot")]
    {
        let positive = s
            .lag
            .iter()
            .zip(s.msd)
            .filter(|(t, m)| **t > 0.0 && **m > 0.0)
            .count();
        if positive < 2 || s.correlation.len() != s.lag.len() {
            return Err(Error::Output(
                "plot: need at least two lags with a positive MSD".into(),
            ));
        }
        render(
            path,
            (1240, 560),
            &DiffusionFigure {
                title,
                system,
                s: *s,
            },
        )
    }
}
