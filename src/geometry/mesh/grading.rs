//! Meshes that follow the gaps: cells cut toward the closest points of
//! other surfaces.
//!
//! Where two surfaces come close (a body and a plane wall, a sphere and its
//! tube, the tail's end and the body), the force density varies on the
//! scale of the gap between them, not on the scale of the parts. Each cell
//! is cut into two or four (in its parameter rectangle: across `u`, across
//! `v`, or both, whichever keeps it nearest to square) until its size is
//! at most `ratio` times its distance to the nearest other surface
//! ([`Grading`]). The piecewise-constant collocation needs no conforming
//! mesh: a cut cell beside an uncut one is a valid mesh.
//!
//! Distances between surfaces are bounded from below by the cells
//! themselves: a point `x` is at least `|x − c_j| − size_j` from any point
//! of cell `j` (centre `c_j`, size = its largest centre–corner distance).
//! Both surfaces are cut in turns, so the bound tightens where they are
//! close until no cell needs cutting. A fixed surface that is not meshed
//! (the plane wall of Blake's kernel) is given by its distance function.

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
    /// The smallest cell size after cutting.
    pub min_size: f64,
    /// The smallest distance from a cell centre to another surface.
    pub min_gap: f64,
}

/// The cutting needed more than [`Grading::max_cells`] cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TooManyCells {
    /// Cells when cutting stopped.
    pub cells: usize,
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

/// Lower bound on the distance from `x` to the cells `others`
/// (`|x − c_j| − size_j`, at least 0).
fn distance_to(x: &Vector3<f64>, others: &[&Drafted]) -> f64 {
    others
        .iter()
        .map(|d| (x - d.outline.centre).norm() - d.outline.size)
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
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
    let mut stats = Graded::default();
    loop {
        stats.passes += 1;
        let mut cut_any = false;
        for k in 0..drafts.len() {
            let others: Vec<&Drafted> = drafts
                .iter()
                .enumerate()
                .filter(|(l, _)| *l != k)
                .flat_map(|(_, s)| s.iter())
                .collect();
            let gaps: Vec<f64> = drafts[k]
                .par_iter()
                .map(|d| {
                    let c = &d.outline.centre;
                    fixed(c).max(0.0).min(distance_to(c, &others))
                })
                .collect();
            let cut: Vec<bool> = drafts[k]
                .iter()
                .zip(&gaps)
                .map(|(d, gap)| d.outline.size > g.ratio * gap && d.outline.size > g.min_size)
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
                return Err(TooManyCells { cells: total });
            }
        }
        if !cut_any {
            break;
        }
    }
    stats.min_size = f64::INFINITY;
    stats.min_gap = f64::INFINITY;
    for k in 0..drafts.len() {
        let others: Vec<&Drafted> = drafts
            .iter()
            .enumerate()
            .filter(|(l, _)| *l != k)
            .flat_map(|(_, s)| s.iter())
            .collect();
        for d in &drafts[k] {
            stats.min_size = stats.min_size.min(d.outline.size);
            let c = &d.outline.centre;
            stats.min_gap = stats
                .min_gap
                .min(fixed(c).max(0.0).min(distance_to(c, &others)));
        }
    }
    for (s, d) in surfaces.iter_mut().zip(drafts) {
        *s = d.into_iter().map(|d| d.cell).collect();
    }
    Ok(stats)
}
