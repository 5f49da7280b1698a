//! Meshes that follow the gaps: cells cut toward the closest points of
//! other surfaces, and the measure of how well a mesh resolves its gaps.
//!
//! Where two surfaces come close (a body and a plane wall, a sphere and its
//! tube, the tail's end and the body), the force density and the kernel
//! vary on the scale of the gap between them, not on the scale of the parts.
//! Each cell is cut into two or four (in its parameter rectangle: across
//! `u`, across `v`, or both, whichever keeps it nearest to square) until its
//! size is at most `ratio` times its distance to the nearest other surface
//! ([`Grading`]). The piecewise-constant collocation needs no conforming
//! mesh: a cut cell beside an uncut one is a valid mesh.
//!
//! Why the gap and not its square root (the width of a lubrication layer,
//! `√(a δ)` for a sphere of radius `a` at gap `δ`): a sphere's drag
//! normal to a wall at gaps `δ/a` = 0.1, 0.03 and 0.01 (Blake's kernel,
//! dense solve) was within 0.29 %, 0.62 % and 0.70 % of
//! Brenner's series with cells at most `0.5 δ_local` (1,359, 1,941 and
//! 3,663 panels), and within 0.12 %, 0.76 % and 4.7 % with cells at most
//! `0.15 √(a δ_local)` (1,509, 1,830, 2,115 panels): the kernel's image
//! varies over twice the gap, and the cells must resolve it. With cells
//! `α δ_local` the error is nearly the same at every gap (it falls like
//! `α^{2.7–2.9}`: 4.7e-3, 7.0e-3 and 2.5e-3 at `α` = 1, 0.5, 0.35 for
//! `δ/a` = 0.01), and the count grows like `2πa/(α² δ)`.
//!
//! Distances to other surfaces are exact where the surface says how far it
//! is (a distance function: the body's profile, the tail's centreline, a
//! channel's cylinder and ends, the plane wall of Blake's kernel), so each
//! surface is cut against the others' true shape and not against their
//! coarse cells. Otherwise they are bounded from below by the other
//! surface's cells: a point `x` is at least `|x − c_j| − size_j` from any
//! point of cell `j` (centre `c_j`, size its largest centre–corner
//! distance), a bound that tightens as both are cut (in turns, one level a
//! pass) but cuts more than needed while the other's cells are coarse.

use super::{Cell, Outline};
use nalgebra::Vector3;
use rayon::prelude::*;

/// How finely cells are cut toward close surfaces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grading {
    /// Largest cell size (centre-to-corner distance) per unit distance from
    /// the cell's centre to the nearest other surface.
    pub ratio: f64,
    /// Cells this small (absolute length) are not cut again.
    pub min_size: f64,
    /// The most cells of all surfaces together; cutting beyond is refused.
    pub max_cells: usize,
}

/// What [`toward_gaps`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Graded {
    /// Cells added by cutting (over all surfaces).
    pub added: usize,
    /// Passes over the surfaces.
    pub passes: usize,
    /// The smallest gap between two surfaces, as the cells bound it
    /// ([`Gap`]), if there are two.
    pub gap: Option<Gap>,
}

/// The closest approach of a surface to another, as seen by its cells: the
/// cell with the largest size over its distance to the nearest other
/// surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    /// Index of the surface the cell belongs to.
    pub surface: usize,
    /// Index of the other surface, `None` for the fixed one.
    pub other: Option<usize>,
    /// Distance from the cell's centre to the other surface (lower bound).
    pub distance: f64,
    /// The cell's size.
    pub size: f64,
}

impl Gap {
    /// `size / distance` (infinite at contact).
    pub fn ratio(&self) -> f64 {
        if self.distance > 0.0 {
            self.size / self.distance
        } else {
            f64::INFINITY
        }
    }
}

/// The cutting needed more than [`Grading::max_cells`] cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TooManyCells {
    /// Cells when cutting stopped.
    pub cells: usize,
    /// The closest approach before cutting.
    pub gap: Option<Gap>,
}

/// A cell and where it lies.
#[derive(Debug, Clone)]
struct Drafted {
    cell: Cell,
    outline: Outline,
}

impl Drafted {
    fn new(cell: Cell) -> Self {
        let outline = cell.outline(&cell.rect());
        Drafted { cell, outline }
    }

    /// The two or four cells this one is cut into ([`Outline::cut`]).
    fn cut(&self) -> Vec<Drafted> {
        let (rects, n) = self.outline.cut(&self.cell.rect());
        rects[..n]
            .iter()
            .map(|r| Drafted::new(self.cell.with_rect(*r)))
            .collect()
    }
}

/// Balls (a cell's centre and size) in a bounding-volume tree, for the
/// lower bound `min_j |x − c_j| − r_j` on the distance from `x` to the
/// cells: each node keeps the box of its centres and its largest radius,
/// and a node whose box is farther than the best bound found plus that
/// radius is skipped. Hand-written (some sixty lines): the cluster tree of
/// the H-matrices lives above this module, and the crates that index
/// points (kiddo, rstar) answer nearest-point queries, not this
/// radius-corrected bound.
pub struct Balls {
    /// `(centre, radius)`, reordered so that every node is a range.
    balls: Vec<(Vector3<f64>, f64)>,
    nodes: Vec<Node>,
}

struct Node {
    range: (usize, usize),
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    radius: f64,
    children: Option<(usize, usize)>,
}

/// Balls per leaf of [`Balls`].
const LEAF: usize = 16;

impl Balls {
    /// The tree of `balls` (`(centre, radius)`).
    pub fn new(mut balls: Vec<(Vector3<f64>, f64)>) -> Self {
        let mut nodes = Vec::new();
        if !balls.is_empty() {
            let n = balls.len();
            Self::build(&mut balls, 0, n, &mut nodes);
        }
        Balls { balls, nodes }
    }

    fn build(
        b: &mut [(Vector3<f64>, f64)],
        start: usize,
        end: usize,
        nodes: &mut Vec<Node>,
    ) -> usize {
        let part = &mut b[start..end];
        let (mut lo, mut hi) = (part[0].0, part[0].0);
        let mut radius = 0.0f64;
        for (c, r) in part.iter() {
            lo = lo.inf(c);
            hi = hi.sup(c);
            radius = radius.max(*r);
        }
        let me = nodes.len();
        nodes.push(Node {
            range: (start, end),
            lo,
            hi,
            radius,
            children: None,
        });
        if end - start > LEAF {
            let axis = (hi - lo).imax();
            let mid = (end - start) / 2;
            part.select_nth_unstable_by(mid, |x, y| x.0[axis].total_cmp(&y.0[axis]));
            let left = Self::build(b, start, start + mid, nodes);
            let right = Self::build(b, start + mid, end, nodes);
            nodes[me].children = Some((left, right));
        }
        me
    }

    /// `min_j |x − c_j| − r_j` (`∞` without balls; may be negative inside one).
    pub fn distance(&self, x: &Vector3<f64>) -> f64 {
        let mut best = f64::INFINITY;
        let mut stack = vec![0usize];
        while let Some(k) = stack.pop() {
            let Some(node) = self.nodes.get(k) else { break };
            let outside = (node.lo - x).sup(&(x - node.hi)).sup(&Vector3::zeros());
            if outside.norm() - node.radius >= best {
                continue;
            }
            match node.children {
                Some((l, r)) => stack.extend([l, r]),
                None => {
                    for (c, r) in &self.balls[node.range.0..node.range.1] {
                        best = best.min((x - c).norm() - r);
                    }
                }
            }
        }
        best
    }
}

/// The closest approach among `surfaces` (each a list of balls: centre and
/// size of its panels or cells) and to the fixed surface `fixed` (a
/// distance function, `∞` where there is none): the ball with the largest
/// size over distance to the nearest other surface (see [`Gap`]), `None`
/// when no surface has another to approach. A surface with an entry in
/// `exact` is measured by that distance function, the others by their
/// balls; surfaces are not measured against themselves.
pub fn closest(
    surfaces: &[Vec<(Vector3<f64>, f64)>],
    exact: &[Option<Distance<'_>>],
    fixed: Distance<'_>,
) -> Option<Gap> {
    let mut worst: Option<Gap> = None;
    for (k, s) in surfaces.iter().enumerate() {
        let others: Vec<(usize, Measure<'_>)> = surfaces
            .iter()
            .enumerate()
            .filter(|(l, o)| *l != k && !o.is_empty())
            .map(|(l, o)| match exact.get(l).copied().flatten() {
                Some(e) => (l, Measure::Exact(e)),
                None => (l, Measure::Balls(Balls::new(o.clone()))),
            })
            .collect();
        let here = s
            .par_iter()
            .map(|(c, size)| {
                let mut g = Gap {
                    surface: k,
                    other: None,
                    distance: fixed(c).max(0.0),
                    size: *size,
                };
                for (l, m) in &others {
                    let d = m.distance(c).max(0.0);
                    if d < g.distance {
                        (g.distance, g.other) = (d, Some(*l));
                    }
                }
                g
            })
            .filter(|g| g.distance.is_finite())
            .max_by(|a, b| a.ratio().total_cmp(&b.ratio()));
        if let Some(h) = here
            && worst.is_none_or(|w| h.ratio() > w.ratio())
        {
            worst = Some(h);
        }
    }
    worst
}

/// How a surface's distance is measured: exactly, or bounded by its balls.
enum Measure<'a> {
    Exact(Distance<'a>),
    Balls(Balls),
}

impl Measure<'_> {
    fn distance(&self, x: &Vector3<f64>) -> f64 {
        match self {
            Measure::Exact(e) => e(x),
            Measure::Balls(b) => b.distance(x),
        }
    }
}

/// A surface's distance function: how far a point (outside it, in the
/// fluid) is from it.
pub type Distance<'a> = &'a (dyn Fn(&Vector3<f64>) -> f64 + Sync);

/// Cut the cells of every surface in `surfaces` until each cell's size is
/// at most `g.ratio` times the distance from its centre to the nearest
/// other surface — another entry of `surfaces` (through its distance
/// function in `exact`, when it has one, else bounded by its cells), or
/// the fixed surface whose distance function is `fixed` (`f64::INFINITY`
/// where there is none) — or at most `g.min_size`. Surfaces are not
/// graded toward themselves.
pub fn toward_gaps(
    surfaces: &mut [Vec<Cell>],
    exact: &[Option<Distance<'_>>],
    fixed: Distance<'_>,
    g: &Grading,
) -> Result<Graded, TooManyCells> {
    let mut drafts: Vec<Vec<Drafted>> = surfaces
        .iter()
        .map(|s| s.par_iter().cloned().map(Drafted::new).collect())
        .collect();
    let balls = |drafts: &[Vec<Drafted>]| -> Vec<Vec<(Vector3<f64>, f64)>> {
        drafts
            .iter()
            .map(|s| {
                s.iter()
                    .map(|d| (d.outline.centre, d.outline.size))
                    .collect()
            })
            .collect()
    };
    let before = closest(&balls(&drafts), exact, fixed);
    let mut stats = Graded::default();
    loop {
        stats.passes += 1;
        let mut cut_any = false;
        for k in 0..drafts.len() {
            let meshed = |l: usize| l != k && exact.get(l).is_none_or(|e| e.is_none());
            let others = Balls::new(
                drafts
                    .iter()
                    .enumerate()
                    .filter(|(l, _)| meshed(*l))
                    .flat_map(|(_, s)| s.iter().map(|d| (d.outline.centre, d.outline.size)))
                    .collect(),
            );
            let exact_others: Vec<Distance<'_>> = exact
                .iter()
                .enumerate()
                .filter(|(l, _)| *l != k)
                .filter_map(|(_, e)| *e)
                .collect();
            let cut: Vec<bool> = drafts[k]
                .par_iter()
                .map(|d| {
                    let c = &d.outline.centre;
                    let gap = exact_others
                        .iter()
                        .fold(fixed(c).min(others.distance(c)), |m, e| m.min(e(c)))
                        .max(0.0);
                    d.outline.size > g.ratio * gap && d.outline.size > g.min_size
                })
                .collect();
            if !cut.iter().any(|c| *c) {
                continue;
            }
            cut_any = true;
            let old = std::mem::take(&mut drafts[k]);
            let mut next = Vec::with_capacity(old.len());
            for (d, c) in old.into_iter().zip(cut) {
                if c {
                    let children = d.cut();
                    stats.added += children.len() - 1;
                    next.extend(children);
                } else {
                    next.push(d);
                }
            }
            drafts[k] = next;
            let total: usize = drafts.iter().map(|s| s.len()).sum();
            if total > g.max_cells {
                return Err(TooManyCells {
                    cells: total,
                    gap: closest(&balls(&drafts), exact, fixed).or(before),
                });
            }
        }
        if !cut_any {
            break;
        }
    }
    stats.gap = closest(&balls(&drafts), exact, fixed);
    for (s, d) in surfaces.iter_mut().zip(drafts) {
        *s = d.into_iter().map(|d| d.cell).collect();
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Body;
    use crate::geometry::mesh::body_cells;

    const G: Grading = Grading {
        ratio: 0.5,
        min_size: 1e-9,
        max_cells: 100_000,
    };

    #[test]
    fn cells_near_a_plane_come_within_the_ratio() {
        // A unit sphere 0.01 above the plane z = −1.01: every cell ends at
        // most 0.5 × its distance to the plane, and their count near
        // 2πa/(α²δ) ≈ 2,513 (the contact zone's estimate, counting cells of
        // size α times the local gap δ + r²/2a over the sphere).
        let mut cells = vec![body_cells(&Body::sphere(2.0).unwrap(), 0.1)];
        let before = cells[0].len();
        let plane = |x: &Vector3<f64>| x.z + 1.01;
        let st = toward_gaps(&mut cells, &[None], &plane, &G).unwrap();
        assert_eq!(cells[0].len(), before + st.added);
        assert!(st.gap.unwrap().ratio() <= 0.5, "{:?}", st.gap);
        let mut lowest = f64::INFINITY;
        for c in &cells[0] {
            let o = c.outline(&c.rect());
            assert!(o.size <= 0.5 * plane(&o.centre), "{o:?}");
            lowest = lowest.min(plane(&o.centre));
        }
        // The cell at the contact point: its centre within its own size of the gap.
        assert!((0.01..0.015).contains(&lowest), "{lowest}");
        assert!((1800..3500).contains(&st.added), "{} cells added", st.added);
        // Too few cells allowed: refused with the gap it met.
        let mut cells = vec![body_cells(&Body::sphere(2.0).unwrap(), 0.1)];
        let small = Grading {
            max_cells: 2000,
            ..G
        };
        let e = toward_gaps(&mut cells, &[None], &plane, &small).unwrap_err();
        assert!(e.cells > 2000);
        // The closest approach when it stopped: within two cells of the gap.
        let gap = e.gap.unwrap();
        assert!(
            gap.distance >= 0.01 && gap.distance < 0.01 + 2.0 * gap.size,
            "{gap:?}"
        );
    }

    #[test]
    fn two_close_surfaces_grade_each_other() {
        // Two unit spheres 0.02 apart along y: both cut toward the gap,
        // neither toward itself.
        let sphere = |y: f64| {
            body_cells(&Body::sphere(2.0).unwrap(), 0.2)
                .iter()
                .map(|c| c.moved_for_tests(&Vector3::new(0.0, y, 0.0)))
                .collect::<Vec<_>>()
        };
        let far = |_: &Vector3<f64>| f64::INFINITY;
        // Their distance functions (|x − centre| − 1): the exact gap.
        let d0 = |x: &Vector3<f64>| (x - Vector3::new(0.0, -1.01, 0.0)).norm() - 1.0;
        let d1 = |x: &Vector3<f64>| (x - Vector3::new(0.0, 1.01, 0.0)).norm() - 1.0;
        let mut exact = vec![sphere(-1.01), sphere(1.01)];
        let n0 = exact[0].len();
        let st = toward_gaps(&mut exact, &[Some(&d0), Some(&d1)], &far, &G).unwrap();
        // Mirror images: the same cuts on both.
        let (a, b) = (exact[0].len(), exact[1].len());
        assert!(a > n0 && a == b, "{a} vs {b}");
        assert!(st.gap.unwrap().ratio() <= 0.5);
        for (k, s) in exact.iter().enumerate() {
            let other: &dyn Fn(&Vector3<f64>) -> f64 = if k == 0 { &d1 } else { &d0 };
            for c in s {
                let o = c.outline(&c.rect());
                assert!(o.size <= 0.5 * other(&o.centre) + 1e-12, "{o:?}");
            }
        }
        // Bounded by cells instead: at least as finely graded (the bound is
        // loose while the other's cells are coarse, so it cuts more).
        let mut bounded = vec![sphere(-1.01), sphere(1.01)];
        toward_gaps(&mut bounded, &[None, None], &far, &G).unwrap();
        assert!(bounded[0].len() >= a && bounded[1].len() >= b);
    }
}
