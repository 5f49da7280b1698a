//! Cluster tree of panels: recursive bisection of the collocation points
//! along the longest side of their bounding box (the geometric clustering
//! of hierarchical matrices; Hackbusch, *Hierarchical Matrices*, 2015,
//! §5.4). A cluster is a contiguous range of a permutation of the panels,
//! so a block of the matrix between two clusters is a dense sub-block once
//! the unknowns are permuted.

use nalgebra::Vector3;

/// One cluster: panels `perm[start..end]`, their bounding box, children.
#[derive(Debug, Clone)]
pub struct Cluster {
    /// First position in the permutation.
    pub start: usize,
    /// One past the last.
    pub end: usize,
    /// Lower corner of the bounding box of the collocation points.
    pub lo: Vector3<f64>,
    /// Upper corner.
    pub hi: Vector3<f64>,
    /// The two halves (indices into [`ClusterTree::nodes`]), if split.
    pub children: Option<[usize; 2]>,
}

impl Cluster {
    /// Panels in the cluster.
    pub fn len(&self) -> usize {
        self.end - self.start
    }

    /// Whether the cluster is empty (never, for a built tree).
    pub fn is_empty(&self) -> bool {
        self.end == self.start
    }

    /// Diagonal of the bounding box.
    pub fn diameter(&self) -> f64 {
        (self.hi - self.lo).norm()
    }

    /// Distance between two bounding boxes (0 when they overlap).
    pub fn distance(&self, o: &Cluster) -> f64 {
        let mut d2 = 0.0;
        for k in 0..3 {
            let gap = (o.lo[k] - self.hi[k]).max(self.lo[k] - o.hi[k]).max(0.0);
            d2 += gap * gap;
        }
        d2.sqrt()
    }
}

/// The tree: node 0 is the root.
#[derive(Debug, Clone)]
pub struct ClusterTree {
    /// All nodes, parents before children.
    pub nodes: Vec<Cluster>,
    /// `perm[k]` = original index of the panel at position `k`.
    pub perm: Vec<usize>,
}

impl ClusterTree {
    /// Bisect `points` until clusters hold at most `leaf` points.
    pub fn new(points: &[Vector3<f64>], leaf: usize) -> Self {
        let leaf = leaf.max(1);
        let mut perm: Vec<usize> = (0..points.len()).collect();
        let mut nodes = Vec::new();
        build(points, &mut perm, 0, points.len(), leaf, &mut nodes);
        ClusterTree { nodes, perm }
    }

    /// Indices of the leaves, in permutation order.
    pub fn leaves(&self) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            match self.nodes[i].children {
                Some([a, b]) => {
                    stack.push(b);
                    stack.push(a);
                }
                None => out.push(i),
            }
        }
        out
    }
}

impl ClusterTree {
    /// Call `visit` with every point (original index) of the leaves whose
    /// bounding box meets the box `[lo, hi]`: the candidates near a region,
    /// found in `O(log N + k)` instead of a scan of all the points (the
    /// caller applies its exact test to them).
    pub fn visit_box(&self, lo: &Vector3<f64>, hi: &Vector3<f64>, mut visit: impl FnMut(usize)) {
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let c = &self.nodes[i];
            if (0..3).any(|k| c.hi[k] < lo[k] || c.lo[k] > hi[k]) {
                continue;
            }
            match c.children {
                Some([a, b]) => stack.extend([a, b]),
                None => self.perm[c.start..c.end].iter().for_each(|&j| visit(j)),
            }
        }
    }
}

fn bbox(points: &[Vector3<f64>], idx: &[usize]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for &i in idx {
        lo = lo.inf(&points[i]);
        hi = hi.sup(&points[i]);
    }
    (lo, hi)
}

fn build(
    points: &[Vector3<f64>],
    perm: &mut [usize],
    start: usize,
    end: usize,
    leaf: usize,
    nodes: &mut Vec<Cluster>,
) -> usize {
    let (lo, hi) = bbox(points, &perm[start..end]);
    let me = nodes.len();
    nodes.push(Cluster {
        start,
        end,
        lo,
        hi,
        children: None,
    });
    if end - start > leaf {
        let ext = hi - lo;
        let axis = ext.imax();
        // Median split along the longest side: balanced halves.
        let mid = start + (end - start) / 2;
        perm[start..end].select_nth_unstable_by(mid - start, |a, b| {
            points[*a][axis].total_cmp(&points[*b][axis])
        });
        let a = build(points, perm, start, mid, leaf, nodes);
        let b = build(points, perm, mid, end, leaf, nodes);
        nodes[me].children = Some([a, b]);
    }
    me
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The candidates of a box query hold every point inside the box (the
    /// brute-force answer) and come from its neighbourhood only.
    #[test]
    fn a_box_query_finds_every_point_inside() {
        let points: Vec<Vector3<f64>> = (0..2000)
            .map(|i| {
                let t = i as f64;
                Vector3::new((t * 0.37).sin(), (t * 0.71).cos(), (t * 0.13).sin() * 2.0)
            })
            .collect();
        let tree = ClusterTree::new(&points, 16);
        let (lo, hi) = (Vector3::new(-0.2, -0.1, -0.5), Vector3::new(0.3, 0.4, 0.1));
        let inside = |p: &Vector3<f64>| (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k]);
        let mut found = Vec::new();
        tree.visit_box(&lo, &hi, |j| found.push(j));
        let exact: Vec<usize> = (0..points.len()).filter(|&j| inside(&points[j])).collect();
        assert!(!exact.is_empty());
        assert!(exact.iter().all(|j| found.contains(j)));
        assert!(found.len() < points.len() / 2, "{} candidates", found.len());
    }

    #[test]
    fn tree_partitions_points_into_leaves_of_bounded_size() {
        let pts: Vec<Vector3<f64>> = (0..1000)
            .map(|i| {
                let t = i as f64 * 0.37;
                Vector3::new(t.sin(), (2.0 * t).cos(), 0.01 * i as f64)
            })
            .collect();
        let t = ClusterTree::new(&pts, 30);
        let mut seen = vec![false; pts.len()];
        for &p in &t.perm {
            assert!(!seen[p]);
            seen[p] = true;
        }
        let leaves = t.leaves();
        let mut next = 0;
        for l in leaves {
            let c = &t.nodes[l];
            assert_eq!(c.start, next, "leaves cover the permutation in order");
            assert!(c.len() <= 30 && !c.is_empty());
            for &p in &t.perm[c.start..c.end] {
                let q = pts[p];
                assert!(
                    q.iter()
                        .zip(c.lo.iter().zip(c.hi.iter()))
                        .all(|(x, (a, b))| x >= a && x <= b)
                );
            }
            next = c.end;
        }
        assert_eq!(next, pts.len());
    }
}
