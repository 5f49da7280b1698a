//! Resource plans: the memory a boundary-integral solve will need, worked
//! out from the panel counts before anything is meshed or allocated, and
//! checked against a limit (by default 80 % of the memory the machine has
//! available), so that a problem too large for the machine is refused with
//! its estimate instead of dying in the allocator.
//!
//! The estimate counts what dominates. For the dense LU: the `3N × 3N`
//! collocation matrix (factored in place, 8 bytes per entry), the panels'
//! quadrature data ([`PANEL_BYTES`] each), and the right-hand sides (12
//! columns: unit motions of body and tail). For the fast solve
//! ([`super::fast`]), memory grows with the panel count `N`, not its
//! square: the H-matrix's near field and the Schwarz blocks hold a fixed
//! number of neighbours per panel, the compressed far field grows like
//! `N log N`, the Krylov basis like `N` ([`ResourcePlan::hierarchical`]).

use crate::error::{Error, Result};
use crate::geometry::mesh::PANEL_BYTES;
use serde::Serialize;
use std::sync::atomic::{AtomicU64, Ordering};

/// Most panels a plan accepts at all (beyond, the counts are not even formed).
pub const MAX_PANELS: usize = 2_000_000;

/// Memory limit in bytes; 0 = automatic (see [`limit`]).
static LIMIT: AtomicU64 = AtomicU64::new(0);

/// Set the memory limit for boundary-integral solves (`None`: automatic).
pub fn set_limit(bytes: Option<u64>) {
    LIMIT.store(bytes.unwrap_or(0), Ordering::SeqCst);
}

/// Memory the machine has available (Linux `MemAvailable`), if known.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// The memory limit and how it was chosen.
pub fn limit() -> (u64, &'static str) {
    match LIMIT.load(Ordering::SeqCst) {
        0 => match available_memory() {
            Some(a) => (a / 5 * 4, "80 % of the memory available"),
            None => (8 << 30, "8 GiB (available memory unknown)"),
        },
        b => (b, "--max-memory"),
    }
}

/// `12.3 GB` style (decimal units).
pub fn human_bytes(b: u64) -> String {
    let b = b as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", b / 1e3)
    }
}

/// Parse a byte count: `4000000000`, `4G`, `500M`, `1.5GB`, `2GiB` (decimal
/// G/M/k; GiB/MiB/KiB binary).
pub fn parse_bytes(field: &str, s: &str) -> Result<u64> {
    let t = s.trim();
    let bad = || {
        Error::input(
            field,
            format!("`{s}`: expected a size such as 8G, 500M or 2GiB"),
        )
    };
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let x: f64 = num.parse().map_err(|_| bad())?;
    let mult = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kb" => 1e3,
        "m" | "mb" => 1e6,
        "g" | "gb" => 1e9,
        "t" | "tb" => 1e12,
        "kib" => 1024.0,
        "mib" => 1024.0 * 1024.0,
        "gib" => 1024.0 * 1024.0 * 1024.0,
        _ => return Err(bad()),
    };
    let b = x * mult;
    if !b.is_finite() || b < 1.0 || b > u64::MAX as f64 {
        return Err(bad());
    }
    Ok(b as u64)
}

/// The resources of one dense boundary-integral solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResourcePlan {
    /// Panels on body, tail and wall.
    pub panels: [usize; 3],
    /// Unknowns, `3 × panels`.
    pub unknowns: usize,
    /// The dense matrix (factored in place).
    pub matrix_bytes: u64,
    /// Quadrature data of the panels.
    pub panel_bytes: u64,
    /// Right-hand sides and solutions.
    pub rhs_bytes: u64,
    /// The total estimate.
    pub memory_bytes: u64,
    /// The linear solver the plan is for: `dense LU` or `H-matrix + GMRES`.
    pub solver: &'static str,
}

/// Bytes per panel of the fast solve's H-matrix near field, its far field
/// (at 4,212 panels; times `log₂(N/32)/log₂(4212/32)` for `N` panels), and
/// its Schwarz blocks, in single precision: rounded up from the largest
/// measured on the presets of Tables III–IV (E. coli minicell in its
/// channel, 4,212 panels: 12.3 kB near, 30.0 kB far, 30.1 kB Schwarz;
/// C. crescentus, 5,547 panels: 5.6, 12.4, 11.3 kB).
pub const FAST_BYTES_PER_PANEL: [u64; 3] = [14_000, 34_000, 32_000];

/// Most aggregates of the fast solve's coarse level
/// ([`super::fast::Coarse`]): its single-precision factor holds
/// `4 (3 × 4096)²` bytes = 604 MB at most (its time:
/// `docs/numerics/performance-notes.md`). Fewer aggregates take more GMRES
/// iterations: the E. coli minicell in free space at 49,086 unknowns
/// needs 10, 14, 18 and 20 with 4,109, 2,064, 1,042 and 528 aggregates
/// (`docs/numerics/performance-notes.md`).
pub const COARSE_MAX_AGGREGATES: usize = 4096;

/// Fewest panels per aggregate of the coarse level: four, a 2 × 2 patch
/// of a structured mesh (measured as above: 7 and 10 iterations at 12,213
/// and 49,086 unknowns with four, 8 and 14 with eight).
pub const COARSE_MIN_PANELS: usize = 4;

/// Panels per leaf of the cluster tree whose leaves are the coarse
/// level's aggregates for `panels` panels: at least `min_panels`, and
/// enough that the median bisection stops at no more than `max_aggregates`
/// leaves (the largest power of two not above it; a leaf split by surface
/// adds one aggregate per extra surface it meets).
pub fn coarse_leaf(panels: usize, max_aggregates: usize, min_panels: usize) -> usize {
    let levels = max_aggregates.max(1).ilog2();
    panels.div_ceil(1usize << levels).max(min_panels).max(1)
}

/// Bytes of the coarse level of the fast solve of `panels` panels with the
/// default [`COARSE_MAX_AGGREGATES`] and [`COARSE_MIN_PANELS`]: its
/// single-precision matrix (factored in place) and, while it is summed,
/// the blocks' pieces (at most as much again): `8 (3 a)²` for `a`
/// aggregates.
pub fn coarse_bytes(panels: usize) -> u64 {
    let leaf = coarse_leaf(panels, COARSE_MAX_AGGREGATES, COARSE_MIN_PANELS);
    // A median bisection to leaves of at most `leaf` panels makes at most
    // the next power of two of `panels / leaf` leaves.
    let a = panels.div_ceil(leaf).next_power_of_two() as u64;
    8u64.saturating_mul(3 * a).saturating_mul(3 * a)
}

#[cfg(test)]
mod coarse_tests {
    use super::*;

    /// The leaf size keeps the aggregates at or below the cap and at or
    /// above the floor: 4,071 panels (the minicell at mesh 1) in leaves of
    /// 4 (1,024 leaves), 16,362 (mesh 2) of 4 (4,096), 82,752 (mesh 4.5)
    /// of 21 (4,096 leaves of 20–21).
    #[test]
    fn aggregates_stay_between_their_floor_and_cap() {
        assert_eq!(coarse_leaf(4071, 4096, 4), 4);
        assert_eq!(coarse_leaf(16362, 4096, 4), 4);
        assert_eq!(coarse_leaf(82752, 4096, 4), 21);
        assert_eq!(coarse_leaf(82752, 5000, 4), 21);
        assert_eq!(coarse_leaf(10, 0, 0), 10);
        // The plan counts 4,096 aggregates at most: 8 (3 × 4096)² bytes.
        assert_eq!(coarse_bytes(82752), 8 * 12288 * 12288);
        assert_eq!(coarse_bytes(4071), 8 * 3072 * 3072);
    }
}

/// Krylov vectors the fast solve's GMRES keeps per right-hand side and
/// unknown at most (basis, preconditioned basis and work vectors at its
/// restart length).
pub const FAST_KRYLOV_VECTORS: u64 = 2 * 60 + 6;

impl ResourcePlan {
    /// The plan of one dense solve of `panels` (body, tail, wall) with `rhs` right-hand sides.
    pub fn dense(panels: [usize; 3], rhs: usize) -> Self {
        let unknowns = Self::unknowns_of(&panels);
        let matrix_bytes = unknowns.saturating_mul(unknowns).saturating_mul(8);
        let rhs_bytes = unknowns.saturating_mul(rhs as u64 + 2).saturating_mul(8);
        Self::with(panels, matrix_bytes, rhs_bytes, "dense LU")
    }

    /// The plan of one solve of `panels` (body, tail, wall) with `rhs`
    /// right-hand sides by the solver `solver` picks for them.
    pub fn for_solver(solver: crate::config::Solver, panels: [usize; 3], rhs: usize) -> Self {
        Self::for_solver_with(solver, panels, rhs, panels[2])
    }

    /// [`Self::for_solver`] with `open_wall` of the wall's panels on an
    /// open channel (a sealed channel's wall does not turn the automatic
    /// solver to the dense one; [`super::Surface::sealed`]).
    pub fn for_solver_with(
        solver: crate::config::Solver,
        panels: [usize; 3],
        rhs: usize,
        open_wall: usize,
    ) -> Self {
        let total = panels.iter().fold(0usize, |a, b| a.saturating_add(*b));
        if solver.is_fast(total, open_wall) {
            Self::hierarchical(panels, rhs)
        } else if solver.is_mixed() {
            Self::dense_mixed(panels, rhs)
        } else {
            Self::dense(panels, rhs)
        }
    }

    /// The plan of one mixed-precision dense solve ([`super::mixed::solve_dense`]):
    /// the double-precision matrix and its single-precision LU (`12 n²`
    /// bytes), the right-hand sides, their preconditioned copies and the
    /// GMRES basis ([`super::mixed::DENSE_MAX_ITERATIONS`] + 1 vectors each,
    /// twice).
    pub fn dense_mixed(panels: [usize; 3], rhs: usize) -> Self {
        let unknowns = Self::unknowns_of(&panels);
        let matrix_bytes = unknowns.saturating_mul(unknowns).saturating_mul(12);
        let vectors = 2 * (super::mixed::DENSE_MAX_ITERATIONS as u64 + 1) + 3;
        let rhs_bytes = unknowns
            .saturating_mul(rhs as u64)
            .saturating_mul(vectors)
            .saturating_mul(8);
        Self::with(panels, matrix_bytes, rhs_bytes, "mixed-precision dense LU")
    }

    /// The plan of the fast solve ([`super::fast`]) of `panels` with `rhs`
    /// right-hand sides: `matrix_bytes` is the H-matrix and the Schwarz
    /// blocks ([`FAST_BYTES_PER_PANEL`]), `rhs_bytes` the right-hand sides
    /// and the Krylov basis at its largest ([`FAST_KRYLOV_VECTORS`]). An
    /// estimate: the build counts what it stores and stops at the limit.
    pub fn hierarchical(panels: [usize; 3], rhs: usize) -> Self {
        let unknowns = Self::unknowns_of(&panels);
        let n = unknowns / 3;
        let [near, far, schwarz] = FAST_BYTES_PER_PANEL;
        let growth = ((n.max(64) as f64 / 32.0).log2() / (4212.0f64 / 32.0).log2()).max(1.0);
        let per = near as f64 + far as f64 * growth + schwarz as f64;
        let matrix_bytes =
            ((n as f64 * per).min(u64::MAX as f64) as u64).saturating_add(coarse_bytes(n as usize));
        let rhs_bytes = unknowns
            .saturating_mul(rhs as u64)
            .saturating_mul(FAST_KRYLOV_VECTORS)
            .saturating_mul(8);
        Self::with(panels, matrix_bytes, rhs_bytes, "H-matrix + GMRES")
    }

    /// The plan of the time stepper ([`super::stepping`]) with `panels` on
    /// body, tail and wall and `kept` single-precision factorisations kept
    /// for reuse: per stage the swimmer's matrix in double precision (whole
    /// above a plane wall, and in a channel or free space when a stage falls
    /// back to the double-precision LU; otherwise only its body–tail blocks),
    /// its single-precision copy, and the kept factorisations (`(12 + 4 kept)
    /// n_s²` bytes for `n_s = 3(N_b + N_t)` unknowns), the parts' own blocks
    /// kept from the start (`8 (n_b² + n_t²)`), and with a channel the wall's
    /// factors in both precisions (`12 n_w²`) and the swimmer–wall blocks in
    /// both (`24 n_s n_w`), the body–tail blocks while they are assembled
    /// (`16 n_b n_t`); right-hand sides and the GMRES basis (12 columns, 2 ×
    /// 16 vectors). For the base case in its channel with 4 kept: 249 MB
    /// planned, 285–314 MB peak resident measured (the binary and transient
    /// copies make the rest).
    pub fn stepping(panels: [usize; 3], kept: usize) -> Self {
        let [b, t, w] = panels.map(|p| (p as u64).saturating_mul(3));
        let s = b.saturating_add(t);
        let sq = |x: u64| x.saturating_mul(x);
        let per_entry = (kept as u64).saturating_mul(4).saturating_add(12);
        let matrix_bytes = sq(s)
            .saturating_mul(per_entry)
            .saturating_add(sq(b).saturating_add(sq(t)).saturating_mul(8))
            .saturating_add(sq(w).saturating_mul(12))
            .saturating_add(s.saturating_mul(w).saturating_mul(24))
            .saturating_add(b.saturating_mul(t).saturating_mul(16));
        let rhs_bytes = s.saturating_mul(12 * 34).saturating_mul(8);
        Self::with(
            panels,
            matrix_bytes,
            rhs_bytes,
            "time stepping (mixed precision)",
        )
    }

    /// `3 × Σ panels`, saturating.
    fn unknowns_of(panels: &[usize; 3]) -> u64 {
        panels
            .iter()
            .fold(0u64, |a, p| a.saturating_add(*p as u64))
            .saturating_mul(3)
    }

    /// A plan from its matrix and right-hand-side bytes (panels counted here).
    fn with(panels: [usize; 3], matrix_bytes: u64, rhs_bytes: u64, solver: &'static str) -> Self {
        let unknowns = Self::unknowns_of(&panels);
        let panel_bytes = (unknowns / 3).saturating_mul(PANEL_BYTES as u64);
        ResourcePlan {
            panels,
            unknowns: unknowns.min(usize::MAX as u64) as usize,
            matrix_bytes,
            panel_bytes,
            rhs_bytes,
            memory_bytes: matrix_bytes
                .saturating_add(panel_bytes)
                .saturating_add(rhs_bytes),
            solver,
        }
    }

    /// Refuse a plan above the memory limit, naming the estimate and the limit.
    pub fn check(&self) -> Result<()> {
        let (lim, how) = limit();
        if self.memory_bytes > lim {
            return Err(Error::TooLarge(format!(
                "the boundary-integral problem needs about {} ({} unknowns, {}: matrix {}, panels {}), above the limit of {} ({how}); coarsen the mesh (mesh.refine) or raise --max-memory",
                human_bytes(self.memory_bytes),
                self.unknowns,
                self.solver,
                human_bytes(self.matrix_bytes),
                human_bytes(self.panel_bytes),
                human_bytes(lim)
            )));
        }
        Ok(())
    }

    /// A plan with too many panels to even count.
    pub fn too_many(what: &str) -> Error {
        Error::TooLarge(format!(
            "the {what} mesh would have more than {MAX_PANELS} panels; coarsen the mesh (mesh.refine)"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_plans_add_up() {
        assert_eq!(parse_bytes("x", "4G").unwrap(), 4_000_000_000);
        assert_eq!(parse_bytes("x", "2GiB").unwrap(), 2 << 30);
        assert_eq!(parse_bytes("x", "1.5 GB").unwrap(), 1_500_000_000);
        assert_eq!(parse_bytes("x", "123").unwrap(), 123);
        for bad in ["", "G", "-1G", "nanG", "4Q", "1e400"] {
            assert!(parse_bytes("--max-memory", bad).is_err(), "{bad}");
        }
        let p = ResourcePlan::dense([100, 200, 0], 12);
        assert_eq!(p.unknowns, 900);
        assert_eq!(p.matrix_bytes, 900 * 900 * 8);
        assert_eq!(p.memory_bytes, p.matrix_bytes + p.panel_bytes + p.rhs_bytes);
        // Saturates instead of overflowing.
        let huge = ResourcePlan::dense([usize::MAX, usize::MAX, 1], 12);
        assert_eq!(huge.memory_bytes, u64::MAX);
        let huge = ResourcePlan::hierarchical([usize::MAX, usize::MAX, 1], 12);
        assert_eq!(huge.memory_bytes, u64::MAX);
        // The fast plan's H-matrix and blocks grow like N (log N), the
        // dense one like N²; its coarse level like N² up to its cap (4 ×
        // 4,096 panels), then not at all.
        let (a, b) = (
            ResourcePlan::hierarchical([1000, 3000, 200], 12),
            ResourcePlan::hierarchical([2000, 6000, 400], 12),
        );
        assert_eq!(coarse_bytes(8400), 4 * coarse_bytes(4200));
        assert_eq!(coarse_bytes(40_000), coarse_bytes(80_000));
        let ratio = (b.matrix_bytes - coarse_bytes(8400)) as f64
            / (a.matrix_bytes - coarse_bytes(4200)) as f64;
        assert!(ratio > 2.0 && ratio < 2.3, "{ratio}");
    }
}
