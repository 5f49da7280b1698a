//! Panel integrals `∫_panel G(x, y) dS_y` with a controlled error at any
//! distance of the target `x` from the panel: one implementation for every
//! kernel ([`Kernel`]) and every route (assembly, the fast solver's
//! entries, the time stepper, flow evaluation).
//!
//! **Far and near panels: tensor Gauss rules chosen by an error model.**
//! For a target at distance `d` from the centre of a cell of half width
//! `w` (half its longest extent, [`Panel::half_width`]), the `n`-point
//! Gauss–Legendre rule's error on an integrand with a singularity at the
//! real parameter `q = d/w` (the worst case: the target in line with the
//! chord, beyond an edge) falls like `ρ^{−2n}`, `ρ = q + √(q² − 1)` (the
//! Bernstein ellipse through the singularity; Trefethen, *Approximation
//! Theory and Approximation Practice*, 2013, Thm. 19.3), the same in each
//! direction of the tensor rule. The `n × n` rule meets a relative error
//! `ε` from the ratio `q_n = (ρ_n + 1/ρ_n)/2`, `ρ_n = ε^{−1/(2n)}`:
//! [`thresholds`] for the panels' rules (`n` = 2, 3, 4, 8;
//! [`RULE_ORDERS`]) at [`QUAD_TOL`]. A far target's integrand is as smooth
//! as the panel itself, so no rule below the panel's own geometric minimum
//! is used ([`Panel::min_rule`]).
//!
//! **Closer than the 8 × 8 rule's threshold: adaptive subdivision.** The
//! panel's parameter rectangle is cut (in two or four, nearest to square;
//! [`crate::geometry::mesh::Outline::cut`]) until every piece lies beyond
//! the threshold of some rule for its own size, and each piece is
//! integrated by that rule through the exact parametrisation of its
//! surface. A target at `10⁻³` of a panel's size needs about ten levels;
//! the error per piece is the rule's, so the whole integral meets the same
//! tolerance at every distance (measured in the tests below against
//! integrals converged by uniform subdivision). Chosen over quadrature by
//! expansion and singularity subtraction because it needs nothing of the
//! kernel but its values, so that Blake's image system and any later kernel
//! get it unchanged, and its error is set by one tolerance rather than by
//! an expansion order and a radius per kernel.
//!
//! **A panel's own integral** is its Duffy rule ([`Panel::singular`]: four
//! triangles from the collocation point, whose Jacobian cancels the `1/r`
//! singularity) for the free-space Stokeslet. A kernel with an image
//! ([`Kernel::image_point`]: Blake's wall) adds the image part over the
//! same panel by adaptive subdivision about the target's mirror point, which
//! lies at twice the panel's height: a panel close to the wall sees its own
//! image nearly singular.
//!
//! Because the error per integral is fixed at [`QUAD_TOL`] rather than by
//! fixed distance/size tiers, it stays below the discretisation's at every
//! resolution, and the mesh-refinement error bars
//! ([`crate::analysis::refinement`]) see only errors that shrink with the
//! panels.

use super::Kernel;
use crate::geometry::mesh::{Panel, RULE_ORDERS, Rect};
use nalgebra::{Matrix3, Vector3};

/// The relative error per panel integral that the rules are chosen for
/// (the error model's `ε`; see the module docs).
pub const QUAD_TOL: f64 = 1e-7;

/// Pieces smaller than this fraction of their panel are integrated by the
/// 8 × 8 rule without further cutting (a target on the surface itself: the
/// piece's share of the integral is below `1e-9` of the panel's).
const MIN_PIECE: f64 = 1e-9;

/// Cuts after which a piece is integrated as it is, whatever its size: a
/// piece halves at least every other cut, so a target 1e-9 of a panel away
/// needs about 60; only a surface that does not shrink when cut (a jump in
/// its parametrisation) would go on.
const MAX_CUTS: u32 = 80;

/// The smallest ratio `distance / half-width` at which each rule of
/// [`RULE_ORDERS`] meets [`QUAD_TOL`] (see the module docs), descending
/// with the order: `[r₂, r₃, r₄, r₈]`.
pub fn thresholds() -> &'static [f64; 4] {
    static T: std::sync::OnceLock<[f64; 4]> = std::sync::OnceLock::new();
    T.get_or_init(|| RULE_ORDERS.map(|n| threshold(n, QUAD_TOL)))
}

/// The ratio from which the `n × n` Gauss rule meets the relative error `tol`.
pub fn threshold(n: usize, tol: f64) -> f64 {
    let rho = tol.powf(-1.0 / (2.0 * n as f64));
    0.5 * (rho + 1.0 / rho)
}

/// The cheapest of the panels' rules (index into [`RULE_ORDERS`]) that is
/// accurate at ratio `r`, or `None` when `r` is below the 8 × 8 rule's
/// threshold (the piece must be cut).
#[inline]
fn tier(r: f64) -> Option<usize> {
    let t = thresholds();
    (0..4).find(|&k| r >= t[k])
}

/// Which part of the kernel an adaptive integral sums.
#[derive(Clone, Copy)]
enum Part {
    /// The whole Green's function ([`Kernel::rule_sum`]).
    Whole,
    /// Its image part only ([`Kernel::image_rule_sum`]).
    Image,
}

/// `∫_panel G(x, y) dS_y` (without `1/(8πμ)`), to [`QUAD_TOL`]; `is_self`
/// when `x` is the panel's own collocation point.
pub fn panel_integral<K: Kernel>(
    kernel: &K,
    x: &Vector3<f64>,
    p: &Panel,
    is_self: bool,
) -> Matrix3<f64> {
    if is_self {
        debug_assert!(
            !p.singular.is_empty(),
            "a panel moved without its singular rule"
        );
        let own = super::kernel::oseen_rule_sum(x, &p.singular);
        return match kernel.image_point(x) {
            Some(mirror) => own + adaptive(kernel, x, &mirror, p, Part::Image),
            None => own,
        };
    }
    let r = kernel.near_distance(x, &p.point) / p.half_width.max(1e-300);
    match tier(r) {
        Some(k) => kernel.rule_sum(x, &p.rules[k.max(p.min_rule)]),
        None => adaptive(kernel, x, x, p, Part::Whole),
    }
}

/// The integral of `part` of the kernel at target `x` over panel `p`, its
/// rectangle cut until every piece is beyond a rule's threshold as seen
/// from `near` (the point where that part is singular: `x` itself, or its
/// mirror image for the image part).
fn adaptive<K: Kernel>(
    kernel: &K,
    x: &Vector3<f64>,
    near: &Vector3<f64>,
    p: &Panel,
    part: Part,
) -> Matrix3<f64> {
    let sum = |rule: &[(Vector3<f64>, f64)]| match part {
        Part::Whole => kernel.rule_sum(x, rule),
        Part::Image => kernel.image_rule_sum(x, rule),
    };
    // The panel itself first: its rules are already built. No piece gets
    // a rule below the panel's own geometric minimum (pieces are smaller,
    // so at least as smooth).
    if let Some(k) = tier((near - p.point).norm() / p.half_width.max(1e-300)) {
        return sum(&p.rules[k.max(p.min_rule)]);
    }
    let floor = MIN_PIECE * p.size;
    let mut total = Matrix3::zeros();
    let mut rule = Vec::with_capacity(64);
    let rect = p.cell.rect();
    let first = p.cell.outline(&rect);
    let mut stack: Vec<(Rect, crate::geometry::mesh::Outline, u32)> = Vec::with_capacity(64);
    let (pieces, n) = first.cut(&rect);
    for r in &pieces[..n] {
        stack.push((*r, p.cell.outline(r), 1));
    }
    while let Some((r, o, cuts)) = stack.pop() {
        let ratio = (near - o.centre).norm() / o.half_width.max(1e-300);
        let k = match tier(ratio) {
            Some(k) => k.max(p.min_rule),
            None if o.size <= floor || cuts >= MAX_CUTS => 3,
            None => {
                let (pieces, n) = o.cut(&r);
                for q in &pieces[..n] {
                    stack.push((*q, p.cell.outline(q), cuts + 1));
                }
                continue;
            }
        };
        rule.clear();
        p.cell.gauss(&r, RULE_ORDERS[k], &mut rule);
        total += sum(&rule);
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mesh::{CylinderPatch, Panel, panels};
    use crate::geometry::{Body, mesh::body_surface};
    use crate::hydro::bem::{Oseen, PlaneWall};
    use crate::quadrature::GaussLegendre;

    /// An independent reference for `∫_p G(x, ·)`: the panel's parameter
    /// rectangle cut into four triangles from the parameter point nearest
    /// to `x` (found on a 400 × 400 grid and polished), each integrated in
    /// Duffy coordinates with the radial coordinate graded geometrically
    /// toward that point (ratio 4 down to 1e-6 of the panel, 20 Gauss
    /// points per interval and 20 across): a different splitting from the
    /// quadtree under test, exact to ~1e-12 at any distance.
    fn reference<K: Kernel>(kernel: &K, x: &Vector3<f64>, p: &Panel) -> Matrix3<f64> {
        let [ua, ub, va, vb] = p.cell.rect();
        let mut best = (f64::INFINITY, 0.5 * (ua + ub), 0.5 * (va + vb));
        let m = 400;
        for i in 0..=m {
            for j in 0..=m {
                let u = ua + (ub - ua) * i as f64 / m as f64;
                let v = va + (vb - va) * j as f64 / m as f64;
                let d = (p.cell.point(u, v) - x).norm();
                if d < best.0 {
                    best = (d, u, v);
                }
            }
        }
        // Polish by pattern search (steps halving down to 1e-12 of the rectangle).
        let (mut uc, mut vc) = (best.1, best.2);
        let (mut su, mut sv) = ((ub - ua) / m as f64, (vb - va) / m as f64);
        while su > 1e-12 * (ub - ua) {
            let mut moved = false;
            for (du, dv) in [(su, 0.0), (-su, 0.0), (0.0, sv), (0.0, -sv)] {
                let (u, v) = ((uc + du).clamp(ua, ub), (vc + dv).clamp(va, vb));
                let d = (p.cell.point(u, v) - x).norm();
                if d < best.0 {
                    (best.0, uc, vc, moved) = (d, u, v, true);
                }
            }
            if !moved {
                su *= 0.5;
                sv *= 0.5;
            }
        }
        let g = GaussLegendre::new(20);
        let corners = [(ua, va), (ub, va), (ub, vb), (ua, vb)];
        let mut total = Matrix3::zeros();
        // Radial breakpoints 0, 1e-6, 4e-6, ..., 1 (geometric, ratio 4).
        let mut breaks = vec![0.0];
        let mut s = 1e-6;
        while s < 1.0 {
            breaks.push(s);
            s *= 4.0;
        }
        breaks.push(1.0);
        for k in 0..4 {
            let a = corners[k];
            let b = corners[(k + 1) % 4];
            let (e1, e2) = ((a.0 - uc, a.1 - vc), (b.0 - a.0, b.1 - a.1));
            let det = (e1.0 * e2.1 - e1.1 * e2.0).abs();
            if det == 0.0 {
                continue;
            }
            for w in breaks.windows(2) {
                for (s, ws) in g.on_interval(w[0], w[1]) {
                    for (t, wt) in g.on_interval(0.0, 1.0) {
                        let u = uc + s * (e1.0 + t * e2.0);
                        let v = vc + s * (e1.1 + t * e2.1);
                        let (y, jac) = p.cell.point_and_jacobian(u, v);
                        total += kernel.green(x, &y) * (ws * wt * s * det * jac);
                    }
                }
            }
        }
        total
    }

    /// Targets around panel `p`: above its centre, beyond an edge in its
    /// tangent plane, and off a corner, at `distance × size`.
    fn targets(p: &Panel, distance: f64) -> Vec<Vector3<f64>> {
        let [ua, ub, va, vb] = p.cell.rect();
        let (uc, vc) = (0.5 * (ua + ub), 0.5 * (va + vb));
        let du = 1e-6 * (ub - ua);
        let xu = (p.cell.point(uc + du, vc) - p.cell.point(uc - du, vc)).normalize();
        let xv0 = p.cell.point(uc, vc + 1e-6) - p.cell.point(uc, vc - 1e-6);
        let n = xu.cross(&xv0).normalize();
        let d = distance * p.size;
        // The edge of the longer chord (a polar panel's other edge is the pole).
        let chord = |u: f64| (p.cell.point(u, vb) - p.cell.point(u, va)).norm();
        let edge = p
            .cell
            .point(if chord(ub) >= chord(ua) { ub } else { ua }, vc);
        // A corner off the pole: the one farthest from the centre.
        let corner = *p
            .corners
            .iter()
            .max_by(|a, b| (*a - p.point).norm().total_cmp(&(*b - p.point).norm()))
            .expect("four corners");
        vec![
            p.point + n * d,
            p.point - n * d,
            edge + (edge - p.point).normalize() * d,
            corner + ((corner - p.point).normalize() + n) * (d / 2f64.sqrt()),
        ]
    }

    fn check<K: Kernel>(kernel: &K, p: &Panel, fluid: &dyn Fn(&Vector3<f64>) -> bool, bar: f64) {
        for distance in [1e-3, 1e-2, 0.1, 0.3, 0.7, 1.0, 1.5, 3.0, 8.0, 25.0] {
            for x in targets(p, distance).into_iter().filter(|x| fluid(x)) {
                let got = panel_integral(kernel, &x, p, false);
                let want = reference(kernel, &x, p);
                // Relative to the free Stokeslet's integral: a wall kernel
                // vanishes at the wall, where its terms cancel.
                let err = (got - want).norm() / reference(&Oseen, &x, p).norm();
                assert!(
                    err < bar,
                    "distance {distance} × size: relative error {err:e} ({got} vs {want})"
                );
            }
        }
    }

    #[test]
    fn thresholds_follow_the_error_model() {
        // ρ^{−2n} = ε at q = (ρ + 1/ρ)/2: for ε = 1e-7, the 8 × 8 rule
        // from q = 1.55, the 2 × 2 rule from q = 28.1.
        let t = thresholds();
        for (k, n) in RULE_ORDERS.iter().enumerate() {
            let rho = t[k] + (t[k] * t[k] - 1.0).sqrt();
            assert!((rho.powf(-2.0 * *n as f64) / QUAD_TOL - 1.0).abs() < 1e-9);
        }
        assert!(t[0] > t[1] && t[1] > t[2] && t[2] > t[3]);
        assert!(
            (t[3] - 1.5518).abs() < 1e-3 && (t[0] - 28.13).abs() < 0.01,
            "{t:?}"
        );
    }

    #[test]
    fn curved_panels_meet_the_tolerance_at_every_distance() {
        // A sphere's panel (curved both ways), a polar one (a triangle: its
        // outer edge a 120° arc), and a cylinder's (curved one way). Bar
        // 1e-5 = 100 ε: the model leaves out its constant (the measured
        // worst, 4.4e-6 beside an equatorial panel's corner at 0.1 × size,
        // is a 2 × 2 piece's; with ε = 1e-12 the same targets are within
        // 1e-10 of the reference, so the reference is not what limits).
        let sphere = body_surface(&Body::sphere(1.0).unwrap(), 0.15);
        let cylinder = panels(
            CylinderPatch {
                radius: 0.5,
                offset: (0.0, 0.0),
                range: (0.0, 1.0),
                focus: (0.0, 1.0),
                growth: 0.0,
                max_grading: 1.0,
            },
            0.2,
        );
        let polar = sphere
            .iter()
            .min_by(|a, b| a.point.x.total_cmp(&b.point.x))
            .unwrap();
        for p in [&sphere[sphere.len() / 2], polar, &cylinder[7]] {
            check(&Oseen, p, &|_| true, 1e-5);
        }
    }

    #[test]
    fn blake_panels_meet_the_tolerance_near_the_wall() {
        // A sphere panel 0.01 of its size above the wall: the image part is
        // nearly singular too, for other panels' targets and the panel's own.
        let sphere = body_surface(&Body::sphere(1.0).unwrap(), 0.15);
        let p = sphere
            .iter()
            .min_by(|a, b| a.point.z.total_cmp(&b.point.z))
            .unwrap();
        let wall = PlaneWall::new(
            Vector3::new(0.0, 0.0, p.point.z - 0.01 * p.size),
            Vector3::z(),
        );
        // Targets on the fluid side only (behind the wall the kernel is not a flow).
        check(&wall, p, &|x| wall.height(x) > 0.0, 1e-5);
        // The panel's own integral, at heights 1e-3 to 1 of its size:
        // Duffy for the Stokeslet, the image part cut about the mirror point.
        for h in [1e-3, 1e-2, 0.1, 1.0] {
            let wall = PlaneWall::new(Vector3::new(0.0, 0.0, p.point.z - h * p.size), Vector3::z());
            let got = panel_integral(&wall, &p.point, p, true);
            let want = reference(&wall, &p.point, p);
            let err = (got - want).norm() / reference(&Oseen, &p.point, p).norm();
            // Measured 9.9e-7 at every height: the Duffy rule's own error on
            // this curved panel (the same without the wall), not the image's.
            assert!(err < 3e-6, "own panel at {h} × size: {err:e}");
        }
    }
}
