//! Statistics of a Brownian ensemble ([`crate::kinematics::brownian`]):
//! mean-squared displacement, orientation correlation of the swimmer axis,
//! and the diffusion coefficients fitted to them.
//!
//! With `r_i(t)` the body centre and `e_i(t)` the swimmer axis (the
//! swimmer frame's `+x`, lab components) of trajectory `i`, at lag
//! `τ = k h` (`h` the sample interval, `k = 1 … K`, `K = ⌊(n_t − 1)/2⌋` so
//! that every lag has at least half the time origins):
//!
//! ```text
//! MSD(τ) = ⟨|r_i(t + τ) − r_i(t)|²⟩,    C(τ) = ⟨e_i(t + τ) · e_i(t)⟩,
//! ```
//! averaged over the trajectories and every time origin `t` on the sample
//! grid (origins at all tail phases, so a swimmer's periodic wobble is
//! averaged too). Up to 128 lags, log-spaced when `K` is larger.
//!
//! Fits (least squares):
//! * `translational_diffusion` `D = slope / 6` of `MSD(τ)` over the upper
//!   half of the lags, `τ ∈ [τ_K / 2, τ_K]`. For a passive body without
//!   translation–rotation coupling `MSD = 6 D τ` at every lag (the trace is
//!   orientation-invariant); for a swimmer of speed `v` and rotational
//!   diffusion `D_r`, `MSD = 6 D_t τ + (v²/D_r) [τ − (1 − e^{−2 D_r τ})/(2 D_r)]`
//!   (e.g. Howse et al. 2007, PRL 99, 048102, in 3-D), whose slope tends to
//!   `6 (D_t + v²/(6 D_r))` once `τ ≫ 1/(2 D_r)`. The slope, unlike
//!   `MSD/6τ`, is free of the ballistic offset `−v²/(2 D_r²)`.
//!   `long_time_reached` says whether `τ_K / 2 ≥ 4/(2 D_r)` (the
//!   correlation is below e⁻⁴ ≈ 2 % over the whole fit range, and with it
//!   the slope's shortfall).
//! * `rotational_diffusion` `D_r = −slope / 2` of `ln C(τ)` (with an
//!   intercept, which absorbs a swimmer's wobble cone) over the lags where
//!   `C ≥ 0.05`, weighted by `C²` (the variance of `ln C` is that of `C`
//!   over `C²`): `C = e^{−2 D_r τ}` for the symmetry axis of an
//!   axisymmetric body (Perrin 1934).
//! * `mean_speed`: `⟨(r(t + h) − r(t)) · (e(t) + e(t + h))/2⟩ / h`, the
//!   speed along the axis over one sample interval, divided by
//!   `(1 − e^{−2 D_r h})/(2 D_r h)` with the fitted `D_r`: for an axis
//!   decorrelating as `e^{−2 D_r s}` the displacement over `h` along the
//!   mean of the end axes is `v ∫₀ʰ e^{−2 D_r s} ds` (signed: negative for
//!   a swimmer going body first, toward `−x`).

use crate::error::{Error, Result};
use rayon::prelude::*;
use serde::Serialize;

/// Most lags evaluated.
pub const MAX_LAGS: usize = 128;
/// Smallest correlation `C` the `D_r` fit uses.
pub const MIN_CORRELATION: f64 = 0.05;

/// The statistics of an ensemble.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Statistics {
    /// Lags `τ` (time units).
    pub lag: Vec<f64>,
    /// `MSD(τ)` (length²).
    pub msd: Vec<f64>,
    /// `C(τ) = ⟨e(t + τ)·e(t)⟩`.
    pub orientation_correlation: Vec<f64>,
    /// `D` from the long-lag slope of the MSD (length²/time); `None` with
    /// fewer than two lags in the fit range.
    pub translational_diffusion: Option<f64>,
    /// `D_r` from the decay of `C` (rad²/time); `None` when fewer than two
    /// lags have `C ≥ 0.05` (the decay is faster than the sampling).
    pub rotational_diffusion: Option<f64>,
    /// Speed along the swimmer axis (length/time).
    pub mean_speed: f64,
    /// Lags of the MSD fit `[from, to]`.
    pub translational_fit_lags: [f64; 2],
    /// Lags of the correlation fit `[from, to]` (zeros without a fit).
    pub rotational_fit_lags: [f64; 2],
    /// Whether the MSD fit starts beyond four reorientation times `4/(2 D_r)`.
    pub long_time_reached: bool,
    /// Trajectories.
    pub trajectories: usize,
    /// Time origins per trajectory at the shortest lag.
    pub origins: usize,
}

/// Body axis `e = Q x̂` of a unit quaternion `[w, x, y, z]`.
fn axis(q: &[f64]) -> [f64; 3] {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let n = w * w + x * x + y * y + z * z;
    [
        (w * w + x * x - y * y - z * z) / n,
        2.0 * (x * y + w * z) / n,
        2.0 * (x * z - w * y) / n,
    ]
}

/// The lags (in samples): all of `1 … k_max` up to [`MAX_LAGS`], else
/// log-spaced distinct integers.
pub fn lag_indices(k_max: usize) -> Vec<usize> {
    if k_max <= MAX_LAGS {
        return (1..=k_max).collect();
    }
    let mut v: Vec<usize> = (0..MAX_LAGS)
        .map(|j| ((k_max as f64).powf(j as f64 / (MAX_LAGS - 1) as f64)).round() as usize)
        .collect();
    v.dedup();
    v
}

/// Weighted least-squares line `y = slope x + intercept`.
fn fit_line(x: &[f64], y: &[f64], w: &[f64]) -> Option<(f64, f64)> {
    if x.len() < 2 {
        return None;
    }
    let sw: f64 = w.iter().sum();
    let mx = x.iter().zip(w).map(|(a, c)| a * c).sum::<f64>() / sw;
    let my = y.iter().zip(w).map(|(a, c)| a * c).sum::<f64>() / sw;
    let sxx: f64 = x.iter().zip(w).map(|(a, c)| c * (a - mx).powi(2)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = x
        .iter()
        .zip(y)
        .zip(w)
        .map(|((a, b), c)| c * (a - mx) * (b - my))
        .sum();
    let slope = sxy / sxx;
    Some((slope, my - slope * mx))
}

/// Statistics of `trajectories` trajectories sampled at the uniform times
/// `time` (`n_t`), positions `[i][k][xyz]` and quaternions `[i][k][wxyz]`
/// flat.
pub fn statistics(
    time: &[f64],
    position: &[f64],
    quaternion: &[f64],
    trajectories: usize,
) -> Result<Statistics> {
    let n_t = time.len();
    if n_t < 3 {
        return Err(Error::input(
            "t",
            format!("need at least 3 sample times (got {n_t})"),
        ));
    }
    if trajectories == 0 {
        return Err(Error::input("position", "no trajectories"));
    }
    let expect = |name: &str, len: usize, per: usize| -> Result<()> {
        if Some(len)
            != trajectories
                .checked_mul(n_t)
                .and_then(|m| m.checked_mul(per))
        {
            return Err(Error::input(
                name,
                format!(
                    "has {len} numbers; {trajectories} trajectories × {n_t} times × {per} expected"
                ),
            ));
        }
        Ok(())
    };
    expect("position", position.len(), 3)?;
    expect("quaternion", quaternion.len(), 4)?;
    let h = time[1] - time[0];
    if !(h > 0.0 && h.is_finite()) {
        return Err(Error::input("t", "sample times must increase"));
    }
    for (k, w) in time.windows(2).enumerate() {
        let d = w[1] - w[0];
        if !d.is_finite() || (d - h).abs() > 1e-9 * h.max(time[k + 1].abs()) {
            return Err(Error::input(
                "t",
                format!("sample times must be uniform (step {d} at index {k}, first {h})"),
            ));
        }
    }
    crate::error::all_finite("position", position)?;
    crate::error::all_finite("quaternion", quaternion)?;
    let k_max = (n_t - 1) / 2;
    let lags = lag_indices(k_max);
    // Per trajectory: sums over origins of |Δr|², e·e per lag, and the
    // axial displacement over one interval; summed in trajectory order
    // afterwards, so the result does not depend on the thread count.
    let per: Vec<(Vec<f64>, Vec<f64>, f64)> = (0..trajectories)
        .into_par_iter()
        .map(|i| {
            let p = &position[i * n_t * 3..(i + 1) * n_t * 3];
            let e: Vec<[f64; 3]> = quaternion[i * n_t * 4..(i + 1) * n_t * 4]
                .chunks_exact(4)
                .map(axis)
                .collect();
            let mut msd = vec![0.0; lags.len()];
            let mut cor = vec![0.0; lags.len()];
            for (l, &k) in lags.iter().enumerate() {
                let (mut sm, mut sc) = (0.0, 0.0);
                for j in 0..n_t - k {
                    let a = &p[3 * j..3 * j + 3];
                    let b = &p[3 * (j + k)..3 * (j + k) + 3];
                    sm += (b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2);
                    let (u, v) = (e[j], e[j + k]);
                    sc += u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
                }
                msd[l] = sm;
                cor[l] = sc;
            }
            let mut axial = 0.0;
            for j in 0..n_t - 1 {
                let (u, v) = (e[j], e[j + 1]);
                for c in 0..3 {
                    axial += (p[3 * (j + 1) + c] - p[3 * j + c]) * 0.5 * (u[c] + v[c]);
                }
            }
            (msd, cor, axial)
        })
        .collect();
    let mut msd = vec![0.0; lags.len()];
    let mut cor = vec![0.0; lags.len()];
    let mut axial = 0.0;
    for (m, c, a) in &per {
        for l in 0..lags.len() {
            msd[l] += m[l];
            cor[l] += c[l];
        }
        axial += a;
    }
    for (l, &k) in lags.iter().enumerate() {
        let count = (trajectories * (n_t - k)) as f64;
        msd[l] /= count;
        cor[l] /= count;
    }
    let raw_speed = axial / (trajectories * (n_t - 1)) as f64 / h;
    let lag: Vec<f64> = lags.iter().map(|&k| k as f64 * h).collect();
    let tau_max = *lag.last().unwrap_or(&h);
    let (tx, ty): (Vec<f64>, Vec<f64>) = lag
        .iter()
        .zip(&msd)
        .filter(|(t, _)| **t >= 0.5 * tau_max)
        .map(|(t, m)| (*t, *m))
        .unzip();
    let translational_diffusion = fit_line(&tx, &ty, &vec![1.0; tx.len()]).map(|(s, _)| s / 6.0);
    let kept: Vec<(f64, f64)> = lag
        .iter()
        .zip(&cor)
        .filter(|(_, c)| **c >= MIN_CORRELATION)
        .map(|(t, c)| (*t, *c))
        .collect();
    let rx: Vec<f64> = kept.iter().map(|p| p.0).collect();
    let ry: Vec<f64> = kept.iter().map(|p| p.1.ln()).collect();
    let rw: Vec<f64> = kept.iter().map(|p| p.1 * p.1).collect();
    let rotational_diffusion = fit_line(&rx, &ry, &rw).map(|(s, _)| -0.5 * s);
    let mean_speed = match rotational_diffusion {
        Some(d) if d * h > 1e-12 => raw_speed * 2.0 * d * h / (1.0 - (-2.0 * d * h).exp()),
        _ => raw_speed,
    };
    let long_time_reached = match rotational_diffusion {
        Some(d) if d > 0.0 => tx.first().is_some_and(|&t0| t0 >= 2.0 / d),
        _ => false,
    };
    Ok(Statistics {
        translational_fit_lags: [
            tx.first().copied().unwrap_or(0.0),
            tx.last().copied().unwrap_or(0.0),
        ],
        rotational_fit_lags: [
            rx.first().copied().unwrap_or(0.0),
            rx.last().copied().unwrap_or(0.0),
        ],
        lag,
        msd,
        orientation_correlation: cor,
        translational_diffusion,
        rotational_diffusion,
        mean_speed,
        long_time_reached,
        trajectories,
        origins: n_t - 1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_lines_give_their_speed_and_no_diffusion() {
        // Two trajectories moving at speed 2 along their (fixed) axis x:
        // MSD = 4 τ² exactly, C = 1 (no rotational diffusion), mean speed 2.
        let n_t = 11;
        let time: Vec<f64> = (0..n_t).map(|k| 0.1 * k as f64).collect();
        let mut pos = Vec::new();
        let mut quat = Vec::new();
        for _ in 0..2 {
            for t in &time {
                pos.extend([2.0 * t, 0.0, 0.0]);
                quat.extend([1.0, 0.0, 0.0, 0.0]);
            }
        }
        let s = statistics(&time, &pos, &quat, 2).unwrap();
        assert_eq!(s.lag.len(), 5);
        for (t, m) in s.lag.iter().zip(&s.msd) {
            assert!((m - 4.0 * t * t).abs() < 1e-12);
        }
        assert!(
            s.orientation_correlation
                .iter()
                .all(|c| (c - 1.0).abs() < 1e-15)
        );
        assert!((s.mean_speed - 2.0).abs() < 1e-12);
        assert_eq!(s.rotational_diffusion, Some(0.0));
    }

    #[test]
    fn shapes_are_checked() {
        let e = statistics(&[0.0, 1.0, 2.0], &[0.0; 9], &[1.0; 11], 1).unwrap_err();
        assert!(e.to_string().contains("quaternion"), "{e}");
        let e = statistics(&[0.0, 1.0, 3.0], &[0.0; 9], &[1.0; 12], 1).unwrap_err();
        assert!(e.to_string().contains("uniform"), "{e}");
    }

    #[test]
    fn log_spaced_lags_are_distinct_and_end_at_k_max() {
        let v = lag_indices(10_000);
        assert!(v.len() <= MAX_LAGS && v.len() > 60);
        assert_eq!((v[0], *v.last().unwrap()), (1, 10_000));
        assert!(v.windows(2).all(|w| w[1] > w[0]));
    }
}
