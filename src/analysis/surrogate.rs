//! HI surrogate: interpolate the HI coefficients of a sweep table (from
//! `heliswim sweep --model hi`) at a new geometry, so improved RFT runs at
//! RFT cost with coefficients from the boundary-integral solver.
//!
//! The table's axes are config keys (the sweep's `--vary` keys); 1-D tables
//! are interpolated linearly, 2-D grids bilinearly. `φ` is interpolated on
//! the circle (each neighbour unwrapped to within π of the first).

use crate::config::Config;
use crate::error::{Error, Result};
use std::f64::consts::PI;

/// Interpolated coefficients (the problem's HI values).
pub use crate::problem::HiValues as HiInterpolated;

/// A parsed HI table.
#[derive(Debug, Clone)]
pub struct HiTable {
    /// Axis keys.
    pub keys: Vec<String>,
    /// Rows: axis values and the four coefficients.
    pub rows: Vec<(Vec<f64>, [f64; 4])>,
}

const COLS: [&str; 4] = [
    "upsilon_t_x",
    "upsilon_t_lateral",
    "upsilon_r_x",
    "phase_angle",
];

impl HiTable {
    /// Read a sweep CSV (columns `case`, the axis keys, then results).
    pub fn read(path: &str) -> Result<Self> {
        let err = |m: String| Error::input("model.hi_table", format!("{path}: {m}"));
        let mut rd = csv::Reader::from_path(path).map_err(|e| err(e.to_string()))?;
        let header: Vec<String> = rd
            .headers()
            .map_err(|e| err(e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        let idx: Vec<usize> = COLS
            .iter()
            .map(|c| {
                header.iter().position(|h| h == c).ok_or_else(|| {
                    err(format!(
                        "no column `{c}` (make the table with `heliswim sweep --model hi`)"
                    ))
                })
            })
            .collect::<Result<_>>()?;
        let first = idx.iter().min().copied().unwrap_or(0);
        // Axis keys sit between `case` and the first coefficient column.
        let keys: Vec<String> = header
            .get(1..first)
            .unwrap_or(&[])
            .iter()
            .filter(|k| k.contains('.'))
            .cloned()
            .collect();
        if keys.is_empty() || keys.len() > 2 {
            return Err(err("need one or two config-key axes".into()));
        }
        let status = header.iter().position(|h| h == "status");
        let mut rows = Vec::new();
        for rec in rd.records() {
            let rec = rec.map_err(|e| err(e.to_string()))?;
            // Cases the sweep recorded as failed carry no coefficients.
            if let Some(k) = status
                && rec.get(k) != Some("ok")
            {
                continue;
            }
            let num = |i: usize| {
                rec.get(i)
                    .and_then(|t| t.parse::<f64>().ok())
                    .ok_or_else(|| err(format!("bad number in column {i}")))
            };
            let axes: Vec<f64> = (1..=keys.len()).map(num).collect::<Result<_>>()?;
            rows.push((
                axes,
                [num(idx[0])?, num(idx[1])?, num(idx[2])?, num(idx[3])?],
            ));
        }
        if rows.len() < 2 {
            return Err(err("need at least two rows".into()));
        }
        Ok(HiTable { keys, rows })
    }

    fn axis_values(&self, k: usize) -> Vec<f64> {
        let mut v: Vec<f64> = self.rows.iter().map(|r| r.0[k]).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    fn at(&self, point: &[f64]) -> Option<[f64; 4]> {
        self.rows
            .iter()
            .find(|r| r.0.iter().zip(point).all(|(a, b)| a == b))
            .map(|r| r.1)
    }

    /// Interpolate at `point` (one value per key).
    pub fn interpolate(&self, point: &[f64]) -> Result<HiInterpolated> {
        let bracket = |k: usize, x: f64| -> Result<(f64, f64, f64)> {
            let v = self.axis_values(k);
            let (lo, hi) = (v[0], v[v.len() - 1]);
            if !(lo..=hi).contains(&x) {
                return Err(Error::input(
                    self.keys[k].clone(),
                    format!("{x} is outside the HI table's range [{lo}, {hi}]"),
                ));
            }
            let j = v.iter().position(|&a| a >= x).unwrap_or(v.len() - 1).max(1);
            let (a, b) = (v[j - 1], v[j]);
            Ok((a, b, if b > a { (x - a) / (b - a) } else { 0.0 }))
        };
        let mut corners: Vec<(f64, [f64; 4])> = Vec::new();
        match self.keys.len() {
            1 => {
                let (a, b, t) = bracket(0, point[0])?;
                for (w, x) in [(1.0 - t, a), (t, b)] {
                    corners.push((
                        w,
                        self.at(&[x])
                            .ok_or_else(|| Error::input("model.hi_table", "missing row"))?,
                    ));
                }
            }
            _ => {
                let (a0, b0, t0) = bracket(0, point[0])?;
                let (a1, b1, t1) = bracket(1, point[1])?;
                for (w0, x0) in [(1.0 - t0, a0), (t0, b0)] {
                    for (w1, x1) in [(1.0 - t1, a1), (t1, b1)] {
                        let c = self
                            .at(&[x0, x1])
                            .ok_or_else(|| Error::input("model.hi_table", "not a full grid"))?;
                        corners.push((w0 * w1, c));
                    }
                }
            }
        }
        let ref_phi = corners[0].1[3];
        let mut out = [0.0; 4];
        for (w, c) in &corners {
            for k in 0..3 {
                out[k] += w * c[k];
            }
            let mut phi = c[3];
            while phi - ref_phi > PI {
                phi -= 2.0 * PI;
            }
            while ref_phi - phi > PI {
                phi += 2.0 * PI;
            }
            out[3] += w * phi;
        }
        Ok(HiInterpolated {
            upsilon_t_x: out[0],
            upsilon_t_lateral: out[1],
            upsilon_r_x: out[2],
            phase_angle: out[3].rem_euclid(2.0 * PI),
        })
    }

    /// The table's keys read from a config.
    pub fn point_of(&self, config: &Config) -> Result<Vec<f64>> {
        let tree = toml::Value::try_from(config).map_err(|e| Error::Output(e.to_string()))?;
        self.keys
            .iter()
            .map(|k| {
                let mut node = &tree;
                for p in k.split('.') {
                    node = node.get(p).ok_or_else(|| {
                        Error::input("model.hi_table", format!("config has no key `{k}`"))
                    })?;
                }
                node.as_float()
                    .or_else(|| node.as_integer().map(|i| i as f64))
                    .ok_or_else(|| Error::input("model.hi_table", format!("`{k}` is not a number")))
            })
            .collect()
    }
}
