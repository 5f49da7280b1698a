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
//! dense solve, 2-core AMD EPYC) was within 0.29 %, 0.62 % and 0.70 % of
//! Brenner's series with cells at most `0.5 δ_local` (1,359, 1,941 and
//! 3,663 panels), and within 0.12 %, 0.76 % and 4.7 % with cells at most
//! `0.15 √(a δ_local)` (1,509, 1,830, 2,115 panels): the kernel's image
//! varies over twice the gap, and the cells must resolve it. With cells
//! `α δ_local` the error is nearly the same at every gap (it falls like
//! `α^{2.7–2.9}`: 4.7e-3, 7.0e-3 and 2.5e-3 at `α` = 1, 0.5, 0.35 for
//! `δ/a` = 0.01), and the count grows like `2πa/(α² δ)`.
//!
//! Distances between surfaces are bounded from below by the cells
//! themselves: a point `x` is at least `|x − c_j| − size_j` from any point
//! of cell `j` (centre `c_j`, size its largest centre–corner distance; a
//! curved cell bulges past its corners by far less than its size). Both
//! surfaces are cut in turns, so the bound tightens where they are close
//! until no cell needs cutting. A fixed surface that is not meshed (the
//! plane wall of Blake's kernel) is given by its distance function.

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
/// when no surface has another to approach. Surfaces are not measured
/// against themselves.
pub fn closest(
    surfaces: &[Vec<(Vector3<f64>, f64)>],
    fixed: &(dyn Fn(&Vector3<f64>) -> f64 + Sync),
) -> Option<Gap> {
    let mut worst: Option<Gap> = None;
    for (k, s) in surfaces.iter().enumerate() {
        let others: Vec<(usize, Balls)> = surfaces
            .iter()
            .enumerate()
            .filter(|(l, o)| *l != k && !o.is_empty())
            .map(|(l, o)| (l, Balls::new(o.clone())))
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
                for (l, b) in &others {
                    let d = b.distance(c).max(0.0);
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

/// Cut the cells of every surface in `surfaces` until each cell's size is
/// at most `g.ratio` times the distance from its centre to the nearest
/// other surface — another entry of `surfaces`, or the fixed surface whose
/// distance function is `fixed` (`f64::INFINITY` where there is none) — or
/// at most `g.min_size`. Surfaces are not graded toward themselves.
pub fn toward_gaps(
    surfaces: &mut [Vec<Cell>],
    fixed: &(dyn Fn(&Vector3<f64>) -> f64 + Sync),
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
    let before = closest(&balls(&drafts), fixed);
    let mut stats = Graded::default();
    loop {
        stats.passes += 1;
        let mut cut_any = false;
        for k in 0..drafts.len() {
            let others = Balls::new(
                drafts
                    .iter()
                    .enumerate()
                    .filter(|(l, _)| *l != k)
                    .flat_map(|(_, s)| s.iter().map(|d| (d.outline.centre, d.outline.size)))
                    .collect(),
            );
            let cut: Vec<bool> = drafts[k]
                .par_iter()
                .map(|d| {
                    let c = &d.outline.centre;
                    let gap = fixed(c).min(others.distance(c)).max(0.0);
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
                    gap: closest(&balls(&drafts), fixed).or(before),
                });
            }
        }
        if !cut_any {
            break;
        }
    }
    stats.gap = closest(&balls(&drafts), fixed);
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

    #[test]
    fn cells_near_a_plane_come_within_the_ratio() {
        // A unit sphere 0.01 above the plane z = −1.01: every cell ends at
        // most 0.5 × its distance to the plane, the finest at about half
        // of 0.5 × 0.01 (a cut halves a cell), and their count near
        // 2πa/(α²δ) ≈ 2,513 (the contact zone's estimate, counting cells of
        // size α times the local gap δ + r²/2a over the sphere).
        let mut cells = vec![body_cells(&Body::sphere(2.0).unwrap(), 0.1)];
        let before = cells[0].len();
        let plane = |x: &Vector3<f64>| x.z + 1.01;
        let g = Grading {
            ratio: 0.5,
            min_size: 1e-9,
            max_cells: 100_000,
        };
        let st = toward_gaps(&mut cells, &plane, &g).unwrap();
        assert_eq!(cells[0].len(), before + st.added);
        let gap = st.gap.unwrap();
        assert!(gap.ratio() <= 0.5, "{gap:?}");
        assert!(
            gap.distance >= 0.01 - 1e-12 && gap.distance < 0.012,
            "{gap:?}"
        );
        for c in &cells[0] {
            let o = c.outline(&c.rect());
            assert!(o.size <= 0.5 * plane(&o.centre), "{o:?}");
        }
        assert!((1800..3500).contains(&st.added), "{} cells added", st.added);
        // Too few cells allowed: refused with the gap it met.
        let mut cells = vec![body_cells(&Body::sphere(2.0).unwrap(), 0.1)];
        let small = Grading {
            max_cells: 2000,
            ..g
        };
        let e = toward_gaps(&mut cells, &plane, &small).unwrap_err();
        assert!(e.cells > 2000);
        let gap = e.gap.unwrap();
        assert!((gap.distance - 0.01).abs() < 0.01, "{gap:?}");
    }

    #[test]
    fn two_close_surfaces_grade_each_other() {
        // Two unit spheres 0.02 apart along y: both cut toward the gap,
        // neither toward itself; the cells' bound on the gap tightens to it.
        let sphere = |y: f64| {
            let cells = body_cells(&Body::sphere(2.0).unwrap(), 0.2);
            cells
                .into_iter()
                .map(|c| {
                    let mut m = c.clone();
                    m = m.moved_for_tests(&Vector3::new(0.0, y, 0.0));
                    m
                })
                .collect::<Vec<_>>()
        };
        let mut cells = vec![sphere(-1.01), sphere(1.01)];
        let n0 = cells[0].len();
        let g = Grading {
            ratio: 0.5,
            min_size: 1e-9,
            max_cells: 100_000,
        };
        let st = toward_gaps(&mut cells, &|_| f64::INFINITY, &g).unwrap();
        assert!(cells[0].len() > n0 && cells[1].len() > n0);
        // Mirror images of each other: the same number of cuts (to one
        // cell's difference in where a cut lands).
        let (a, b) = (cells[0].len() as f64, cells[1].len() as f64);
        assert!((a / b - 1.0).abs() < 0.05, "{a} vs {b}");
        let gap = st.gap.unwrap();
        assert!(gap.ratio() <= 0.5);
        assert!(
            gap.distance > 0.01 && gap.distance <= 0.02 + 1e-12,
            "{gap:?}"
        );
    }
}
