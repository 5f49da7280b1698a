//! How a swimmer moves relative to a plane wall: its distance over time,
//! its turning about the wall normal (circling), the radius of its path
//! projected on the wall, and its drift toward or away from the wall.
//!
//! Everything periodic in the tail phase is removed by looking at the
//! trajectory stroboscopically, once per period `T` of the relative tail
//! rotation (the samples at `t_k = k T`; the trajectory is sampled at whole
//! fractions of `T`). Over one period the swimmer's lab motion is a screw:
//! in free space the same screw every period, so the path is a helix about a
//! fixed axis (the body axis precesses about it at the body's rotation rate).
//! The direction of travel of period `k` is that screw's axis, and near a
//! wall it turns slowly about the wall normal: that turning is the circling.
//!
//! Conventions: the angle `θ` of the direction of travel about the wall
//! normal `n` (from the wall into the fluid) is measured in the plane,
//! positive counter-clockwise seen from the fluid side (looking at the wall
//! against `n`): the right-hand rule about `n`. E. coli near a glass slide circles clockwise seen from above (Lauga,
//! DiLuzio, Whitesides & Stone, *Biophys. J.* 90, 400, 2006): `θ` decreasing.

use crate::hydro::bem::PlaneWall;
use crate::kinematics::Trajectory;
use nalgebra::Vector3;
use serde::Serialize;

/// The swimmer's motion relative to a plane wall (lab frame).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallMotion {
    /// Wall normal (unit, into the fluid).
    pub normal: [f64; 3],
    /// Body-centre distance to the wall at the start.
    pub distance_initial: f64,
    /// Smallest body-centre distance over the run.
    pub distance_min: f64,
    /// Largest body-centre distance over the run.
    pub distance_max: f64,
    /// Body-centre distance at the end.
    pub distance_final: f64,
    /// Mean rate of change of the distance between the first and the last
    /// whole period (`> 0`: drifting away from the wall).
    pub drift_velocity: f64,
    /// Whole periods seen stroboscopically.
    pub periods: usize,
    /// Turning rate of the direction of travel about the wall normal:
    /// least-squares slope of its angle over the periods (rad per time unit;
    /// `> 0` counter-clockwise seen from the fluid side); `null` with fewer
    /// than two whole periods.
    pub turning_rate: Option<f64>,
    /// `"clockwise"` or `"counter-clockwise"` seen from the fluid side,
    /// `"straight"` when it turns by less than 1e-9 rad per period, or
    /// `"undetermined …"` with fewer than two periods.
    pub circling: &'static str,
    /// Mean speed of the stroboscopic path projected on the wall (time units).
    pub speed_along_wall: f64,
    /// Radius of curvature of the projected path, `speed_along_wall /
    /// |turning_rate|` (exact for steady circling: `V = Ω R`); `null` when
    /// the path is straight.
    pub radius_of_curvature: Option<f64>,
    /// Angle `θ` of each period's direction of travel about the normal (rad,
    /// unwrapped, `θ₀ = 0`).
    pub heading_per_period: Vec<f64>,
}

/// Analyse `traj` above `wall`; `per_period` samples make one period (the
/// trajectory must start at `t = 0` at a period boundary). `None` if fewer
/// than one whole period was computed (a run stopped early).
pub fn wall_motion(traj: &Trajectory, wall: &PlaneWall, per_period: usize) -> Option<WallMotion> {
    let s = &traj.samples;
    if per_period == 0 || s.len() <= per_period {
        return None;
    }
    let n = wall.normal;
    let heights: Vec<f64> = s.iter().map(|x| wall.height(&x.position)).collect();
    let strobe: Vec<usize> = (0..s.len()).step_by(per_period).collect();
    let periods = strobe.len() - 1;
    // The direction of travel of each period: the axis of the period's lab
    // rotation q_{k+1} q_k⁻¹ (the screw axis of the helical path), oriented
    // along the period's displacement. The body axis itself precesses about
    // it at the body's rotation rate, so it is not a heading to follow.
    let project = |v: &Vector3<f64>| v - n * v.dot(&n);
    let axes: Vec<Vector3<f64>> = strobe
        .windows(2)
        .map(|w| {
            let rot = s[w[1]].orientation * s[w[0]].orientation.inverse();
            let d = s[w[1]].position - s[w[0]].position;
            let a = rot.axis().map_or(d, |a| a.into_inner());
            if a.dot(&d) < 0.0 { -a } else { a }
        })
        .collect();
    let mut e1 = project(&axes[0]);
    if e1.norm() < 1e-9 {
        e1 = project(&Vector3::new(n.y.abs() + 0.5, n.z.abs(), n.x.abs()));
    }
    let e1 = e1.normalize();
    let e2 = n.cross(&e1);
    let mut theta = Vec::with_capacity(axes.len());
    let mut prev = 0.0;
    for a in &axes {
        let h = project(a);
        let raw = h.dot(&e2).atan2(h.dot(&e1));
        // Unwrap: the heading turns far less than π per period.
        let mut t = raw;
        while t - prev > std::f64::consts::PI {
            t -= 2.0 * std::f64::consts::PI;
        }
        while t - prev < -std::f64::consts::PI {
            t += 2.0 * std::f64::consts::PI;
        }
        theta.push(t);
        prev = t;
    }
    let (i0, i1) = (strobe[0], *strobe.last().unwrap());
    let dur = s[i1].time - s[i0].time;
    // Least-squares slope of θ over the periods' mid-times: the steady
    // turning rate (needs two periods).
    let ts: Vec<f64> = strobe
        .windows(2)
        .map(|w| 0.5 * (s[w[0]].time + s[w[1]].time))
        .collect();
    let turning_rate = (ts.len() >= 2).then(|| {
        let tm = ts.iter().sum::<f64>() / ts.len() as f64;
        let thm = theta.iter().sum::<f64>() / theta.len() as f64;
        let sxy: f64 = ts
            .iter()
            .zip(&theta)
            .map(|(t, th)| (t - tm) * (th - thm))
            .sum();
        let sxx: f64 = ts.iter().map(|t| (t - tm).powi(2)).sum();
        sxy / sxx
    });
    let path: f64 = strobe
        .windows(2)
        .map(|w| project(&(s[w[1]].position - s[w[0]].position)).norm())
        .sum();
    let speed = path / dur;
    let period = dur / periods as f64;
    let straight = turning_rate.map(|w| (w * period).abs() < 1e-9);
    Some(WallMotion {
        normal: [n.x, n.y, n.z],
        distance_initial: heights[0],
        distance_min: heights.iter().copied().fold(f64::INFINITY, f64::min),
        distance_max: heights.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        distance_final: *heights.last().unwrap(),
        drift_velocity: (heights[i1] - heights[i0]) / dur,
        periods,
        turning_rate,
        circling: match (straight, turning_rate) {
            (Some(true), _) => "straight",
            (Some(false), Some(w)) if w < 0.0 => "clockwise",
            (Some(false), Some(_)) => "counter-clockwise",
            _ => "undetermined (fewer than two whole periods)",
        },
        speed_along_wall: speed,
        radius_of_curvature: match (straight, turning_rate) {
            (Some(false), Some(w)) => Some(speed / w.abs()),
            _ => None,
        },
        heading_per_period: theta,
    })
}

/// The in-plane axes of a wall's pictures: `e₁` along the lab `x`
/// projected on the wall (or `y` if `x` is nearly normal), `e₂ = n × e₁`
/// (so counter-clockwise in the picture is the right-hand turn about `n`).
pub fn in_plane_axes(wall: &PlaneWall) -> (Vector3<f64>, Vector3<f64>) {
    let n = wall.normal;
    let mut e1 = Vector3::x() - n * n.x;
    if e1.norm() < 1e-6 {
        e1 = Vector3::y() - n * n.y;
    }
    let e1 = e1.normalize();
    (e1, n.cross(&e1))
}

/// The three series of a wall plot of one run (`(x, y)` points): the path
/// projected on the wall, seen from the fluid side (in-plane axes `e₁`
/// along the lab `x` projected on the wall, or `y` if `x` is nearly normal,
/// and `e₂ = n × e₁`, so counter-clockwise in the picture is the right-hand
/// turn about `n`); the direction of travel per whole period
/// (`heading_per_period`, mrad, at the period's middle time); and the
/// body-centre distance to the wall over time.
pub fn wall_series(
    traj: &Trajectory,
    motion: &WallMotion,
    wall: &PlaneWall,
) -> [Vec<(f64, f64)>; 3] {
    let (e1, e2) = in_plane_axes(wall);
    let on_wall = traj
        .samples
        .iter()
        .map(|s| (s.position.dot(&e1), s.position.dot(&e2)))
        .collect();
    let per = (traj.samples.len() - 1) / motion.periods.max(1);
    // The turning per period is one number per period: drawn as a step over
    // the period it belongs to, so a one-period run has a line (two points)
    // rather than a lone point the plot cannot draw.
    let heading = motion
        .heading_per_period
        .iter()
        .enumerate()
        .flat_map(|(k, th)| {
            [
                (traj.samples[k * per].time, th * 1e3),
                (traj.samples[(k + 1) * per].time, th * 1e3),
            ]
        })
        .collect();
    let distance = traj
        .samples
        .iter()
        .map(|s| (s.time, wall.height(&s.position)))
        .collect();
    [on_wall, heading, distance]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Sample;
    use nalgebra::UnitQuaternion;

    /// A synthetic run: the heading turning at rate `w` about the normal of
    /// a wall below (`n = +z`) while the body spins about it at 7 rad per
    /// time unit (the precession the analysis must see through), on a circle
    /// of radius `r`, drifting away at 0.1, with a wobble at the period.
    fn circling(r: f64, w: f64, per_period: usize, periods: usize) -> Trajectory {
        let period = 0.5;
        let mut samples = Vec::new();
        for k in 0..=per_period * periods {
            let t = k as f64 * period / per_period as f64;
            let wobble = 0.05 * (2.0 * std::f64::consts::PI * t / period).sin();
            let th = w * t;
            let pos = Vector3::new(r * th.sin(), r * (1.0 - th.cos()), 2.0 + 0.1 * t + wobble);
            let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), th)
                * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 7.0 * t);
            samples.push(Sample {
                time: t,
                position: pos,
                orientation: q,
                tail_phase: 0.0,
                state: Default::default(),
                velocity_lab: Vector3::zeros(),
                angular_velocity_lab: Vector3::zeros(),
            });
        }
        Trajectory {
            samples,
            stats: Default::default(),
            stopped: None,
        }
    }

    #[test]
    fn recovers_rate_radius_direction_and_drift() {
        let wall = PlaneWall::new(Vector3::zeros(), Vector3::z());
        for w in [-0.3, 0.2] {
            let m = wall_motion(&circling(4.0, w, 16, 8), &wall, 16).unwrap();
            // The screw axes of successive periods are the heading turned
            // by w·T each (conjugated rotations): the rate is exact; the
            // chord/arc ratio of 0.15 rad steps biases the radius by
            // Δθ²/24 ≈ 1e-3.
            assert!(
                (m.turning_rate.unwrap() - w).abs() < 1e-9,
                "{:?}",
                m.turning_rate
            );
            assert!((m.radius_of_curvature.unwrap() / 4.0 - 1.0).abs() < 2e-3);
            assert_eq!(
                m.circling,
                if w < 0.0 {
                    "clockwise"
                } else {
                    "counter-clockwise"
                }
            );
            assert!((m.drift_velocity - 0.1).abs() < 1e-12);
            assert_eq!(m.periods, 8);
            assert!((m.distance_initial - 2.0).abs() < 1e-12);
        }
        // Seen from the other side (the wall above, n = −z) the same path
        // turns the other way.
        let above = PlaneWall::new(Vector3::new(0.0, 0.0, 10.0), -Vector3::z());
        let m = wall_motion(&circling(4.0, -0.3, 16, 8), &above, 16).unwrap();
        assert!((m.turning_rate.unwrap() - 0.3).abs() < 1e-9);
        assert!(wall_motion(&circling(4.0, 0.1, 16, 0), &wall, 16).is_none());
        let one = wall_motion(&circling(4.0, 0.1, 16, 1), &wall, 16).unwrap();
        assert!(one.turning_rate.is_none() && one.circling.starts_with("undetermined"));
        // Issue #48: a one-period run's plot series each have a line to draw
        // (the heading panel had one point, and the plot refused the run).
        let t = circling(4.0, 0.1, 16, 1);
        for s in wall_series(&t, &one, &wall) {
            assert!(s.len() >= 2, "{s:?}");
        }
        // A straight run along x spinning about it: no turning.
        let m = wall_motion(&circling(1e9, 0.0, 16, 4), &wall, 16).unwrap();
        assert_eq!((m.circling, m.radius_of_curvature), ("straight", None));
    }
}
