//! The orbit search's settled branch: a swimmer that settles into a
//! circling orbit, its fixed point found by Newton's method on the section
//! map, and the map's eigenvalues against the observed contraction of the
//! long run's section points (two independent computations).
//!
//! Neither preset settles where its table can follow it (both reach the
//! closest height their mesh resolves; README), so the settling swimmer is
//! built here: the base case's free-space RFT resistance plus a wall-frame
//! coupling in the body block that turns the swimmer's pitch toward a
//! height `h*` — a restoring law, as a wall-following swimmer's
//! hydrodynamics would give, with its strength chosen so the orbit settles
//! in a few hundred tail turns. It is a test problem for the orbit search
//! (the search knows nothing of it), not a model of any swimmer.

use heliswim::analysis::wall_orbit::{Fate, OrbitOptions, OrbitProblem, follow, settled_motion};
use heliswim::app::{Overrides, Source, load, problem};
use heliswim::error::Result;
use heliswim::hydro::bem::PlaneWall;
use heliswim::hydro::wall_table::WallPose;
use heliswim::hydro::{Configuration, GrandResistance, Hydrodynamics};
use nalgebra::{Matrix3, Vector3};

/// Free-space RFT with a pitch-restoring coupling above `wall`.
struct Restoring<M: Hydrodynamics> {
    inner: M,
    wall: PlaneWall,
    /// Height the coupling vanishes at (θ = 0).
    h_star: f64,
    /// Coupling per unit height offset, relative to the body's pitch
    /// resistance (1/length).
    kappa: f64,
    /// Coupling per unit pitch, relative to the same (1/rad).
    gamma: f64,
    /// A constant yaw coupling (torque about the wall normal from the
    /// axial velocity, relative to the same): the orbit circles.
    yaw: f64,
}

impl<M: Hydrodynamics> Hydrodynamics for Restoring<M> {
    fn resistance(&self, c: &Configuration) -> Result<GrandResistance> {
        let mut r = self.inner.resistance(c)?;
        let pose = WallPose::of(c, &self.wall);
        // The wall frame's axes in the swimmer frame (the resistance's frame).
        let q: Matrix3<f64> = c.orientation.to_rotation_matrix().into_inner();
        let w = q.transpose() * pose.frame;
        let (e1, e2): (Vector3<f64>, Vector3<f64>) = (w.column(0).into(), w.column(1).into());
        let zeta = r.0[(4, 4)];
        let b = zeta * (self.kappa * (pose.height - self.h_star) + self.gamma * pose.pitch);
        // Torque about e₂ from the axial velocity, and its transpose (the
        // resistance stays symmetric; |b| ≪ √(ζ_t ζ_r) keeps it positive).
        let nz: Vector3<f64> = q.transpose() * self.wall.normal;
        let k = e2 * e1.transpose() * b + nz * e1.transpose() * (zeta * self.yaw);
        let mut tr = r.0.fixed_view_mut::<3, 3>(3, 0);
        tr += k;
        let mut rt = r.0.fixed_view_mut::<3, 3>(0, 3);
        rt += k.transpose();
        Ok(r)
    }

    fn name(&self) -> String {
        "restoring test model".into()
    }
}

#[test]
fn a_settling_swimmer_is_found_at_its_fixed_point_with_the_observed_contraction() {
    let l = load(
        &Source::Preset("base-case-near-wall".into()),
        &Overrides::default(),
    )
    .unwrap();
    let p = problem(&l.config).unwrap();
    let spec = p.wall.unwrap();
    let n = Vector3::from(spec.normal).normalize();
    let wall = PlaneWall::new(-n * spec.distance, n);
    let model = Restoring {
        // The free-space RFT model under the test's restoring wall force
        // (RFT itself refuses a [wall]).
        inner: heliswim::problem::Problem {
            wall: None,
            ..p.clone()
        }
        .rft_model()
        .unwrap(),
        wall,
        h_star: 0.9,
        kappa: -2.1,
        gamma: -3.2,
        yaw: 0.2,
    };
    let period = heliswim::analysis::period_average(&model, &p.actuation, &p.dofs, 64)
        .unwrap()
        .period;
    let length = p.swimmer.body.axial_length();
    let o = OrbitOptions {
        max_periods: 3000,
        ..OrbitOptions::default()
    };
    let q = OrbitProblem {
        model: &model,
        wall: &wall,
        act: &p.actuation,
        dofs: &p.dofs,
        period,
        length,
    };
    let orbit = follow(&q, &o, &mut |_, _| {}).unwrap();
    assert_eq!(orbit.fate, Fate::Settles, "{:?}", orbit.stopped);
    let fp = orbit.fixed_point.clone().expect("a fixed point");
    assert!(fp.stable && fp.residual < 1e-9, "{fp:?}");

    // Independently, from the long run alone (integrated at rtol 1e-7;
    // Newton's returns at 1e-11): the affine map x_{n+1} = A x_n + c
    // fitted by least squares to the section points after the first 100
    // returns (the transient from the start gone), its fixed point
    // (I − A)⁻¹ c and the eigenvalues of A.
    let s = &orbit.section[100..];
    let (x0, y0) = (fp.height, fp.pitch);
    let mut m = nalgebra::DMatrix::<f64>::zeros(s.len() - 1, 3);
    let mut rhs = nalgebra::DMatrix::<f64>::zeros(s.len() - 1, 2);
    for (k, w) in s.windows(2).enumerate() {
        m[(k, 0)] = w[0].height - x0;
        m[(k, 1)] = w[0].pitch - y0;
        m[(k, 2)] = 1.0;
        rhs[(k, 0)] = w[1].height - x0;
        rhs[(k, 1)] = w[1].pitch - y0;
    }
    let sol = m.svd(true, true).solve(&rhs, 1e-14).unwrap();
    let a = nalgebra::Matrix2::new(sol[(0, 0)], sol[(1, 0)], sol[(0, 1)], sol[(1, 1)]);
    let c = nalgebra::Vector2::new(sol[(2, 0)], sol[(2, 1)]);
    let star = (nalgebra::Matrix2::identity() - a).try_inverse().unwrap() * c;
    let eig = a.complex_eigenvalues();
    // Measured: the two fixed points 1.6e-7 apart, the eigenvalues 5e-6
    // apart. Bounds: the fixed point to 1e-6 (the run's own settle
    // threshold, below which its section points are not trusted), the
    // eigenvalues to 2e-5 (the fit divides errors of ~1e-8 in the section
    // points by deviations from the fixed point of ~1e-3..1e-5).
    assert!(
        (star[0]).abs() < 1e-6 * length && star[1].abs() < 1e-6,
        "fixed point of the fit {star:?} against Newton's {fp:?}"
    );
    let mut newton = fp.eigenvalues;
    let mut fitted = [[eig[0].re, eig[0].im], [eig[1].re, eig[1].im]];
    newton.sort_by(|a, b| a[1].total_cmp(&b[1]));
    fitted.sort_by(|a, b| a[1].total_cmp(&b[1]));
    for (a, b) in newton.iter().zip(&fitted) {
        assert!(
            (a[0] - b[0]).abs() < 2e-5 && (a[1] - b[1]).abs() < 2e-5,
            "eigenvalues: Newton {newton:?}, fit {fitted:?}"
        );
    }

    // The settled circle: 20 returns from the fixed point
    // (`settled_motion`, the report's numbers) against a least-squares
    // circle (Kåsa 1976) through the long run's last 200 periods, strobed
    // once per period on the wall plane.
    let m = settled_motion(&q, &fp, &o).unwrap().expect("20 returns");
    let tr = &orbit.trajectory.samples;
    let (e1, e2) = heliswim::analysis::wall::in_plane_axes(&wall);
    let pts: Vec<(f64, f64)> = tr[tr.len() - 200 * o.samples_per_period..]
        .iter()
        .step_by(o.samples_per_period)
        .map(|s| (s.position.dot(&e1), s.position.dot(&e2)))
        .collect();
    let mut a = nalgebra::DMatrix::<f64>::zeros(pts.len(), 3);
    let mut b = nalgebra::DVector::<f64>::zeros(pts.len());
    for (k, (x, y)) in pts.iter().enumerate() {
        a[(k, 0)] = *x;
        a[(k, 1)] = *y;
        a[(k, 2)] = 1.0;
        b[k] = x * x + y * y;
    }
    let c = a.svd(true, true).solve(&b, 1e-14).unwrap();
    let (cx, cy) = (c[0] / 2.0, c[1] / 2.0);
    let radius = (c[2] + cx * cx + cy * cy).sqrt();
    let arc: f64 = pts
        .windows(2)
        .map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt())
        .sum();
    let speed = arc / (tr[tr.len() - 1].time - tr[tr.len() - 1 - 199 * o.samples_per_period].time);
    // Measured: radius 41.0068 against 41.0012 (1.4e-4), speed
    // 0.0650205 against 0.0650177 (4.4e-5). The long run's last 200 periods
    // sit ~1e-5 from the fixed point and the settled run's per-period
    // heading changes beat by ~0.5 % over its 20 periods: bounds 1e-3 on
    // the radius and 2e-4 on the speed.
    let r = m.radius_of_curvature.expect("a circle");
    assert!(
        (r - radius).abs() < 1e-3 * radius,
        "radius {r} against the fit {radius}"
    );
    assert!(
        (m.speed_along_wall - speed).abs() < 2e-4 * speed,
        "speed {} against {speed}",
        m.speed_along_wall
    );
    // The sense: counter-clockwise seen from the fluid (turning rate > 0)
    // in the report, and the long run's chords turning left about the normal.
    let turn: f64 = pts
        .windows(3)
        .map(|w| {
            let (u, v) = (
                (w[1].0 - w[0].0, w[1].1 - w[0].1),
                (w[2].0 - w[1].0, w[2].1 - w[1].1),
            );
            u.0 * v.1 - u.1 * v.0
        })
        .sum();
    assert!(
        m.circling == "counter-clockwise" && m.turning_rate.unwrap() > 0.0 && turn > 0.0,
        "{} {:?} {turn}",
        m.circling,
        m.turning_rate
    );
}
