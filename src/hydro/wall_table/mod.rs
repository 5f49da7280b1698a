//! The wall table model: the swimmer's grand resistance above a no-slip
//! plane, tabulated once by the boundary-integral solver and interpolated,
//! behind the same [`Hydrodynamics`] seam as every other model.
//!
//! # Why three numbers suffice
//! Above a plane wall the 12×12 grand resistance (body and tail, about the
//! body centre) is unchanged by translations along the wall and by turns
//! about its normal `n`, and the body is axisymmetric. In the *wall frame*
//! `W` of a configuration — `e₁` the swimmer axis (swimmer-frame `+x`),
//! `e₃` the part of `n` normal to it, `e₂ = e₃ × e₁` — the resistance is a
//! function `R_W(h, θ, χ)` of
//! - `h`: the body centre's height above the wall (length);
//! - `θ`: the pitch, `sin θ = −e₁·n` (rad; `θ > 0`: the swimmer's `+x`
//!   end — the tail's end — points toward the wall, the body end away; a
//!   body-first swimmer with `θ < 0` heads into the wall; `θ = 0`: the axis
//!   parallel to it);
//! - `χ`: the tail's roll about the axis from the plane of `e₁` and `n`
//!   (rad, `2π`-periodic): the angle from `e₂` to the tail frame's `y` axis,
//!   right-handed about `e₁`.
//!
//! For a configuration whose swimmer frame is the wall frame turned by the
//! body roll `β` about `e₁` (`Q = W R_x(β)`) and whose tail has turned by
//! `ψ` relative to the body, the geometry is that of the tabulated
//! configuration `(h, θ, χ = β + ψ)` (the body is axisymmetric), so the
//! swimmer-frame resistance is `R = Pᵀ R_W(h, θ, β + ψ) P`,
//! `P = diag(R_x(β) ×4)` ([`WallTableModel::resistance`]).
//!
//! # Interpolation
//! In `χ` by the trigonometric interpolant of the table's equispaced rolls
//! (spectral for the smooth, periodic `R_W`); in `h` and `θ` by the `C¹`
//! piecewise-cubic Hermite interpolant with fourth-order node derivatives
//! ([`interp::hermite_weights`]) on axes uniform in `ln(h − h_ref)` (so
//! that the nodes crowd toward the wall, where `R` varies fastest) and in
//! `θ`. A single helix has no rotation symmetry about its axis, so the
//! whole turn of `χ` is tabulated (a double helix would repeat after `π`).
//! Nodes where the swimmer would come closer to the wall than the
//! boundary-integral mesh resolves (every panel one of its own sizes from
//! the plane, as in time stepping) are not solved; each `θ` line is
//! interpolated over its admissible heights only (at lower order where
//! fewer than 5 remain, at the edge of the admissible region), and a configuration the
//! table cannot serve stops a trajectory with [`Error::Contact`] (never an
//! extrapolation).
//!
//! The table holds `R/μ`, so one table serves any viscosity.

pub mod columns;
pub mod file;
pub mod interp;
pub mod sphere;
mod weighted;

use crate::error::{Error, Result};
use crate::hydro::bem::PlaneWall;
use crate::hydro::bem::swimmer::rotate12;
use crate::hydro::{Configuration, GrandResistance, Hydrodynamics, Matrix6, Matrix12, rot_x};
use columns::{COLS, SYM, from_upper, rigid_upper};
pub use columns::{SPIN_BASIS, resistance_on_swimmer_motions, spin_basis};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::sync::Arc;
use weighted::{COLS_BLOCK, D_BLOCK, SYM_BLOCK, blocked, weighted};

/// Entries of one grand resistance.
pub const ENTRIES: usize = 144;

/// Most rolls a table may have (a file with more is refused).
pub const MAX_ROLLS: usize = 256;

/// The table's grid.
#[derive(Debug, Clone, PartialEq)]
pub struct TableGrid {
    /// `h_ref`: heights are `h = h_ref + e^u` with `u` uniform (length).
    pub height_reference: f64,
    /// Heights `h_i`, ascending (length).
    pub heights: Vec<f64>,
    /// Pitches `θ_j`, ascending and uniform (rad).
    pub pitches: Vec<f64>,
    /// Number of rolls `χ_k = 2πk/n`.
    pub rolls: usize,
}

impl TableGrid {
    /// A grid of `nh` heights from `lo` to `hi` (uniform in `ln(h − href)`),
    /// `nt` pitches over `[−pitch_max, pitch_max]` and `nr` rolls.
    pub fn new(
        href: f64,
        lo: f64,
        hi: f64,
        nh: usize,
        pitch_max: f64,
        nt: usize,
        nr: usize,
    ) -> Self {
        let (u0, u1) = ((lo - href).ln(), (hi - href).ln());
        let heights = (0..nh)
            .map(|i| {
                if i + 1 == nh {
                    hi
                } else {
                    href + (u0 + (u1 - u0) * i as f64 / (nh - 1) as f64).exp()
                }
            })
            .collect();
        let pitches = (0..nt)
            .map(|j| -pitch_max + 2.0 * pitch_max * j as f64 / (nt - 1) as f64)
            .collect();
        TableGrid {
            height_reference: href,
            heights,
            pitches,
            rolls: nr,
        }
    }

    /// Roll `χ_k` (rad).
    pub fn roll(&self, k: usize) -> f64 {
        2.0 * std::f64::consts::PI * k as f64 / self.rolls as f64
    }

    /// Node count `n_h · n_θ · n_χ`.
    pub fn nodes(&self) -> usize {
        self.heights.len() * self.pitches.len() * self.rolls
    }

    /// Flat index of node `(i, j, k)` (height, pitch, roll).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * self.pitches.len() + j) * self.rolls + k
    }

    /// Check the grid read from a file: at least 5 heights and pitches,
    /// 3 rolls, finite ascending values, heights uniform in `ln(h − h_ref)`
    /// and pitches uniform (to 1e-9 of the spacing).
    pub fn check(&self) -> Result<()> {
        let bad = |f: &str, m: String| Error::input(format!("wall table `{f}`"), m);
        let (nh, nt) = (self.heights.len(), self.pitches.len());
        if self.rolls > MAX_ROLLS {
            return Err(bad(
                "grid",
                format!(
                    "has {} rolls, more than the {MAX_ROLLS} a table may have",
                    self.rolls
                ),
            ));
        }
        if nh < 5 || nt < 5 || self.rolls < 3 {
            return Err(bad(
                "grid",
                format!(
                    "needs ≥ 5 heights, ≥ 5 pitches and ≥ 3 rolls (has {nh}, {nt}, {})",
                    self.rolls
                ),
            ));
        }
        let href = self.height_reference;
        if !href.is_finite() {
            return Err(bad("height_reference", "must be finite".into()));
        }
        let u: Vec<f64> = self.heights.iter().map(|h| (h - href).ln()).collect();
        uniform(&u).map_err(|m| bad("heights", format!("{m} (in ln(h − h_ref))")))?;
        uniform(&self.pitches).map_err(|m| bad("pitches", m))?;
        if self.pitches[nt - 1] >= 1.5 || self.pitches[0] <= -1.5 {
            return Err(bad("pitches", "must stay within ±1.5 rad".into()));
        }
        Ok(())
    }
}

fn uniform(x: &[f64]) -> std::result::Result<(), String> {
    if x.iter().any(|v| !v.is_finite()) {
        return Err("must be finite".into());
    }
    let d = (x[x.len() - 1] - x[0]) / (x.len() - 1) as f64;
    if d <= 0.0 {
        return Err("must be ascending".into());
    }
    for (i, v) in x.iter().enumerate() {
        if (v - (x[0] + d * i as f64)).abs() > 1e-9 * d {
            return Err(format!("must be uniformly spaced (node {i} is off)"));
        }
    }
    Ok(())
}

/// A configuration seen from the wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallPose {
    /// Height `h` of the body centre (length).
    pub height: f64,
    /// Pitch `θ` (rad; `> 0`: the `+x` (tail) end toward the wall).
    pub pitch: f64,
    /// Body roll `β` about the axis from the wall frame (rad).
    pub body_roll: f64,
    /// `W`: the wall frame's axes (columns) in the lab frame.
    pub frame: Matrix3<f64>,
}

impl WallPose {
    /// Decompose a configuration's placement above `wall`.
    pub fn of(config: &Configuration, wall: &PlaneWall) -> Self {
        let q: Matrix3<f64> = config.orientation.to_rotation_matrix().into_inner();
        let n = wall.normal;
        let a: Vector3<f64> = q.column(0).into_owned();
        let an = a.dot(&n).clamp(-1.0, 1.0);
        let pitch = (-an).asin();
        // e₃: the part of n normal to the axis (n itself when the axis is
        // parallel to the wall). The axis along n is a pitch of ±π/2,
        // outside any table: a frame is still returned (roll 0).
        let perp = n - a * an;
        let e3 = if perp.norm() > 1e-12 {
            perp.normalize()
        } else {
            q.column(2).into_owned()
        };
        let e2 = e3.cross(&a);
        let frame = Matrix3::from_columns(&[a, e2, e3]);
        let m = frame.transpose() * q;
        WallPose {
            height: wall.height(&config.position),
            pitch,
            body_roll: m[(2, 1)].atan2(m[(1, 1)]),
            frame,
        }
    }
}

/// The configuration at which node `(h, θ, χ)` is solved above the plane
/// `z = 0` with normal `+z` placed `distance` below the lab origin: the
/// swimmer frame is the wall frame (body roll 0, `W = R_y(θ)`), the tail
/// at phase `χ`, the body centre at height `h`.
pub fn node_configuration(h: f64, theta: f64, chi: f64, distance: f64) -> Configuration {
    Configuration {
        tail_phase: chi,
        position: Vector3::new(0.0, 0.0, h - distance),
        orientation: UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta),
    }
}

/// A built table: grid, `R/μ` at the admissible nodes, and what it was built for.
#[derive(Debug)]
pub struct WallTable {
    /// The grid.
    pub grid: TableGrid,
    /// `R_W/μ` at every node, `[i][j][k][144]` (row-major 12×12), NaN at
    /// inadmissible `(i, j)`.
    pub values: Vec<f64>,
    /// Whether `(i, j)` (height, pitch) was solved: the swimmer clears the
    /// wall at every roll.
    pub admissible: Vec<bool>,
    /// Fingerprint of the swimmer and mesh it was built for.
    pub fingerprint: String,
    /// The file's metadata (JSON): swimmer, mesh, settings, version, error estimate.
    pub metadata: serde_json::Value,
    /// Trigonometric coefficients per `(i, j)`: `[i][j][m][144]`.
    coefficients: Vec<f64>,
    /// Lowest admissible height index of each pitch line (`n_h` if none).
    lowest: Vec<usize>,
    /// The last cell's combined data (`[height cell, first and last pitch
    /// line of the run, pitch cell]` and `D_{pqm}`), for the next query.
    cell: CellCache,
    /// Every caller's built cells, shared ([`Built`]).
    built: Built,
}

/// The cells built so far, shared by every caller of one table (the
/// walkers of an ensemble start together and cross the same cells: each
/// is combined once, not once per walker: for 64 walkers × 1,000 steps
/// of the E. coli minicell the walkers' own builds were ~10 % of a
/// profile, `docs/guide/brownian.md`), the
/// oldest dropped first beyond [`BUILT_BYTES`] (a caller holding one keeps
/// it alive).
#[derive(Debug, Default)]
struct Built(std::sync::RwLock<Vec<Arc<CellEntry>>>);

/// Bytes of built cells a table keeps for its callers: 64 MB, 170 cells
/// of a 12-roll table.
const BUILT_BYTES: usize = 64 << 20;

/// See [`WallTable::interpolate`].
type CellCache = std::sync::Mutex<Cell>;

/// One caller's cache of the cells it last queried: each cell's nodes
/// combined per power of the local coordinates (`D_{pqm}`, and its rigid
/// block sums for the derivatives), kept while the swimmer stays nearby
/// (the last [`CELLS`] cells, so that a walker going back and forth over a
/// cell boundary does not look again at each crossing). Each Brownian
/// walker or simulator owns one, so parallel callers do not evict each
/// other's; the cells themselves are built once per table and shared.
#[derive(Debug, Clone, Default)]
pub struct Cell {
    /// The cells and the query count at their last use (least recently
    /// used goes first).
    entries: Vec<(Arc<CellEntry>, u64)>,
    /// Index of the entry the last query used.
    current: usize,
}

/// Cells one [`Cell`] keeps.
pub const CELLS: usize = 8;

#[derive(Debug, Clone)]
struct CellEntry {
    key: [usize; 4],
    /// `D_{pqm}`, rows `(p 4 + q) n_χ + m` of 144 entries, in blocks of
    /// [`D_BLOCK`] ([`blocked`]).
    d: Vec<f64>,
    /// The swimmer's columns `D Q` of `d` (12×7 row-major, [`SPIN_BASIS`]),
    /// rows of 84 in blocks of [`COLS_BLOCK`].
    cols: Vec<f64>,
    /// The symmetric parts of the rigid sums `Pᵀ D P` of `d` (upper
    /// triangles, [`SYM`] entries), rows of 21 in blocks of [`SYM_BLOCK`].
    rigid: Vec<f64>,
}

impl CellEntry {
    fn bytes(&self) -> usize {
        8 * (self.d.len() + self.cols.len() + self.rigid.len())
    }
}

impl Cell {
    fn entry(&self) -> &CellEntry {
        &self.entries[self.current].0
    }

    /// Make `entry` the current one, in place of the least recently used
    /// when full.
    fn hold(&mut self, entry: Arc<CellEntry>, tick: u64) {
        if self.entries.len() < CELLS {
            self.entries.push((entry, tick));
            self.current = self.entries.len() - 1;
        } else {
            let k = (0..CELLS)
                .min_by_key(|&k| self.entries[k].1)
                .expect("CELLS > 0");
            self.entries[k] = (entry, tick);
            self.current = k;
        }
    }
}

impl Built {
    fn find(&self, key: &[usize; 4]) -> Option<Arc<CellEntry>> {
        let list = self.0.read().ok()?;
        list.iter().find(|e| &e.key == key).cloned()
    }

    /// Keep `entry` (or the same cell another caller kept meanwhile).
    fn keep(&self, entry: CellEntry) -> Arc<CellEntry> {
        let Ok(mut list) = self.0.write() else {
            return Arc::new(entry);
        };
        if let Some(e) = list.iter().find(|e| e.key == entry.key) {
            return e.clone();
        }
        let entry = Arc::new(entry);
        list.push(entry.clone());
        let mut bytes: usize = list.iter().map(|e| e.bytes()).sum();
        while bytes > BUILT_BYTES && list.len() > 1 {
            bytes -= list.remove(0).bytes();
        }
        entry
    }
}

/// Where a query falls in its cell, and the chain-rule factors to `h`, `θ`.
struct Local {
    tu: f64,
    tt: f64,
    per_height: f64,
    per_pitch: f64,
}

/// The symmetric part of the interpolated rigid block sum `R̃ = Pᵀ R_W P/μ`
/// (`P = [I; I]`: body and tail moving together; wall frame) and of its
/// partial derivatives (per unit height, per radian of pitch, per radian of
/// roll) and, when asked, the swimmer's columns `R_W Q/μ` ([`SPIN_BASIS`]):
/// what Brownian motion near a wall needs
/// ([`crate::kinematics::brownian_wall`]: its mobility is the inverse of
/// the symmetric part, so the antisymmetric part, the solver's error, is
/// never used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivatives {
    /// `sym R̃` (6×6).
    pub rigid: Matrix6,
    /// `R_W Q/μ` (12×7; with `columns` asked for, else zero).
    pub columns: nalgebra::SMatrix<f64, 12, SPIN_BASIS>,
    /// `sym ∂R̃/∂h` (6×6).
    pub height: Matrix6,
    /// `sym ∂R̃/∂θ`.
    pub pitch: Matrix6,
    /// `sym ∂R̃/∂χ`.
    pub roll: Matrix6,
}

impl WallTable {
    /// Assemble a table (checks shapes and finiteness; precomputes the
    /// Fourier coefficients).
    pub fn new(
        grid: TableGrid,
        values: Vec<f64>,
        admissible: Vec<bool>,
        fingerprint: String,
        metadata: serde_json::Value,
    ) -> Result<Self> {
        grid.check()?;
        let (nh, nt, nr) = (grid.heights.len(), grid.pitches.len(), grid.rolls);
        let expect = grid.nodes().checked_mul(ENTRIES);
        if expect != Some(values.len()) || admissible.len() != nh * nt {
            return Err(Error::input(
                "wall table `resistance`",
                format!(
                    "has {} values and {} admissibility flags for a {nh} × {nt} × {nr} grid",
                    values.len(),
                    admissible.len()
                ),
            ));
        }
        let mut lowest = vec![nh; nt];
        for (j, low) in lowest.iter_mut().enumerate() {
            // Each line is used from its highest inadmissible node up.
            let mut i = nh;
            while i > 0 && admissible[(i - 1) * nt + j] {
                i -= 1;
            }
            *low = i;
        }
        let mut coefficients = vec![0.0; values.len()];
        for i in 0..nh {
            for j in 0..nt {
                let start = grid.index(i, j, 0) * ENTRIES;
                let block = &values[start..start + nr * ENTRIES];
                if admissible[i * nt + j] {
                    if let Some(p) = block.iter().position(|v| !v.is_finite()) {
                        return Err(Error::input(
                            "wall table `resistance`",
                            format!(
                                "non-finite entry at height {i}, pitch {j}, roll {}",
                                p / ENTRIES
                            ),
                        ));
                    }
                    interp::fourier_coefficients(
                        block,
                        nr,
                        ENTRIES,
                        &mut coefficients[start..start + nr * ENTRIES],
                    );
                }
            }
        }
        Ok(WallTable {
            grid,
            values,
            admissible,
            fingerprint,
            metadata,
            coefficients,
            lowest,
            cell: std::sync::Mutex::new(Cell::default()),
            built: Built::default(),
        })
    }

    /// `R_W/μ` at `(h, θ, χ)` (wall frame), or why the table cannot serve it
    /// ([`Error::Contact`]: below the lowest admissible height at this pitch,
    /// above the top, or a pitch outside the range). Keeps the last cell's
    /// data in the table (shared by every caller: one swimmer at a time;
    /// [`WallTable::interpolate_in`] gives each caller its own).
    pub fn interpolate(&self, h: f64, theta: f64, chi: f64) -> Result<Matrix12> {
        let mut guard = self.cell.lock().ok();
        let mut local = Cell::default();
        let cell = guard.as_deref_mut().unwrap_or(&mut local);
        self.interpolate_in(cell, h, theta, chi)
    }

    /// [`WallTable::interpolate`] with the caller's own cell cache.
    pub fn interpolate_in(
        &self,
        cell: &mut Cell,
        h: f64,
        theta: f64,
        chi: f64,
    ) -> Result<Matrix12> {
        let l = self.locate(cell, h, theta, chi)?;
        let nr = self.grid.rolls;
        let mut basis = [0.0; MAX_ROLLS];
        interp::fourier_basis(chi, nr, &mut basis[..nr]);
        Ok(Self::combine(&cell.entry().d, l.tu, l.tt, &basis[..nr]))
    }

    /// The interpolant's rigid block sum and its exact partial derivatives
    /// in `h`, `θ` and `χ` (the derivatives of the piecewise polynomial and
    /// trigonometric interpolant itself, continuous in `h` and `θ`: it is
    /// `C¹`), with the swimmer's columns `R_W Q/μ` if `columns` (the same
    /// interpolant as [`WallTable::interpolate_in`], restricted to them).
    pub fn interpolate_with_derivatives(
        &self,
        cell: &mut Cell,
        h: f64,
        theta: f64,
        chi: f64,
        columns: bool,
    ) -> Result<Derivatives> {
        let l = self.locate(cell, h, theta, chi)?;
        let nr = self.grid.rolls;
        let (mut basis, mut slope) = ([0.0; MAX_ROLLS], [0.0; MAX_ROLLS]);
        interp::fourier_basis(chi, nr, &mut basis[..nr]);
        interp::fourier_slope(chi, nr, &mut slope[..nr]);
        let e = cell.entry();
        let cols = columns.then_some(e.cols.as_slice());
        Ok(Self::combine_derivatives(
            cols,
            &e.rigid,
            &l,
            &basis[..nr],
            &slope[..nr],
        ))
    }

    /// Check the query, find its cell and fill `cell` with the cell's
    /// combined data `D_{pqm}` unless it holds them already.
    fn locate(&self, cell: &mut Cell, h: f64, theta: f64, chi: f64) -> Result<Local> {
        let g = &self.grid;
        let (nh, nt, nr) = (g.heights.len(), g.pitches.len(), g.rolls);
        let href = g.height_reference;
        let u0 = (g.heights[0] - href).ln();
        let du = ((g.heights[nh - 1] - href).ln() - u0) / (nh - 1) as f64;
        let su = if h > href {
            ((h - href).ln() - u0) / du
        } else {
            f64::NEG_INFINITY
        };
        let top = g.heights[nh - 1];
        if !(su.is_finite() || su == f64::NEG_INFINITY) || !theta.is_finite() || !chi.is_finite() {
            return Err(Error::NonFinite(format!(
                "wall-table query h = {h}, θ = {theta}, χ = {chi}"
            )));
        }
        if su > (nh - 1) as f64 + 1e-12 {
            return Err(Error::Contact(format!(
                "the swimmer rose above the wall table's top height {top:.4e} (height {h:.4e}): it escapes the wall's influence to the table's accuracy"
            )));
        }
        let su = su.min((nh - 1) as f64);
        let (t0, t1) = (g.pitches[0], g.pitches[nt - 1]);
        let dt = (t1 - t0) / (nt - 1) as f64;
        let st = (theta - t0) / dt;
        if !(-1e-12..=(nt - 1) as f64 + 1e-12).contains(&st) {
            return Err(Error::Contact(format!(
                "the swimmer's pitch {theta:.4e} rad left the wall table's range [{t0:.4e}, {t1:.4e}] (build a table with a larger --pitch-max)"
            )));
        }
        let st = st.clamp(0.0, (nt - 1) as f64);
        // The pitch lines that serve this height: admissible from `lowest`
        // up (≥ 2 nodes); the contiguous run around the query's cell (the
        // interpolant's order drops on runs shorter than 5: see
        // [`interp::hermite_weights`]).
        let serves = |j: usize| {
            let lo = self.lowest[j];
            nh - lo.min(nh) >= 2 && su >= lo as f64
        };
        let j_cell = (st.floor() as usize).min(nt - 2);
        // The lowest node height the table serves at this pitch (for the
        // message): both lines of the cell admissible there.
        let servable = |i: usize| {
            let ok = |j: usize| nh - self.lowest[j].min(nh) >= 2 && i >= self.lowest[j];
            if !(ok(j_cell) && ok(j_cell + 1)) {
                return false;
            }
            let (mut a, mut b) = (j_cell, j_cell + 1);
            while a > 0 && ok(a - 1) {
                a -= 1;
            }
            while b + 1 < nt && ok(b + 1) {
                b += 1;
            }
            b - a + 1 >= 2
        };
        let too_close = || {
            let lowest = (0..nh)
                .find(|&i| servable(i))
                .map_or("none".to_string(), |i| format!("{:.4e}", g.heights[i]));
            Error::Contact(format!(
                "the swimmer came closer to the wall than the table resolves at pitch {theta:.4e} rad: height {h:.4e}, lowest served at this pitch {lowest} (each boundary-integral panel one of its sizes from the wall, on both pitch lines around; refine the mesh to go closer)"
            ))
        };
        if !(serves(j_cell) && serves(j_cell + 1)) {
            return Err(too_close());
        }
        let (mut ja, mut jb) = (j_cell, j_cell + 1);
        while ja > 0 && serves(ja - 1) {
            ja -= 1;
        }
        while jb + 1 < nt && serves(jb + 1) {
            jb += 1;
        }
        let ct = interp::hermite_cell(st - ja as f64, jb - ja + 1).ok_or_else(too_close)?;
        let iu = (su.floor() as usize).min(nh - 2);
        let key = [iu, ja, jb, ct.cell];
        let tick = cell.entries.iter().map(|e| e.1).max().unwrap_or(0) + 1;
        if let Some(k) = cell.entries.iter().position(|e| e.0.key == key) {
            cell.current = k;
            cell.entries[k].1 = tick;
        } else if let Some(e) = self.built.find(&key) {
            cell.hold(e, tick);
        } else {
            // Separably: per pitch line G_p = Σ_i a_{p,i} C_i over its
            // height stencil, then D_pq = Σ_j a_{q,j} G_{p,j} (2.4× fewer
            // products than all 16 powers per node).
            let width = nr * ENTRIES;
            let mut d = vec![0.0; 16 * width];
            let mut gp = vec![0.0; 4 * width];
            for &(jj, aq) in ct.pairs() {
                let j = ja + jj;
                let lo = self.lowest[j];
                let cu = interp::hermite_cell(su - lo as f64, nh - lo).ok_or_else(too_close)?;
                gp.iter_mut().for_each(|x| *x = 0.0);
                for &(ii, ap) in cu.pairs() {
                    let start = g.index(lo + ii, j, 0) * ENTRIES;
                    let c = &self.coefficients[start..start + width];
                    for (p, &w) in ap.iter().enumerate() {
                        if w != 0.0 {
                            for (x, v) in gp[p * width..(p + 1) * width].iter_mut().zip(c) {
                                *x += w * v;
                            }
                        }
                    }
                }
                for p in 0..4 {
                    for (q, &w) in aq.iter().enumerate() {
                        if w != 0.0 {
                            let o = &mut d[(p * 4 + q) * width..(p * 4 + q + 1) * width];
                            for (x, v) in o.iter_mut().zip(&gp[p * width..(p + 1) * width]) {
                                *x += w * v;
                            }
                        }
                    }
                }
            }
            // R Q: columns j < 6 are R (e_j + e_{j+6}), the seventh R e₉.
            let cols: Vec<f64> = d
                .chunks_exact(ENTRIES)
                .flat_map(|m| {
                    (0..COLS).map(move |e| {
                        let (r, c) = (e / SPIN_BASIS, e % SPIN_BASIS);
                        if c < 6 {
                            m[12 * r + c] + m[12 * r + c + 6]
                        } else {
                            m[12 * r + 9]
                        }
                    })
                })
                .collect();
            let rigid: Vec<f64> = cols
                .chunks_exact(COLS)
                .flat_map(|m| rigid_upper(m.try_into().expect("COLS entries")))
                .collect();
            let entry = self.built.keep(CellEntry {
                key,
                d: blocked::<ENTRIES, D_BLOCK>(&d),
                cols: blocked::<COLS, COLS_BLOCK>(&cols),
                rigid: blocked::<SYM, SYM_BLOCK>(&rigid),
            });
            cell.hold(entry, tick);
        }
        Ok(Local {
            tu: su - iu as f64,
            tt: ct.t,
            // d t_u/dh = 1/(Δu (h − h_ref)), d t_θ/dθ = 1/Δθ.
            per_height: 1.0 / (du * (h - href)),
            per_pitch: 1.0 / dt,
        })
    }

    /// `Σ_{p,q,m} t_u^p t_θ^q b_m D_{pqm}` as a 12×12 matrix (row-major entries).
    fn combine(d: &[f64], tu: f64, tt: f64, basis: &[f64]) -> Matrix12 {
        let (pu, pt) = (powers(tu), powers(tt));
        let outer: [[f64; 1]; 16] = std::array::from_fn(|pq| [pu[pq / 4] * pt[pq % 4]]);
        let inner: Vec<[f64; 1]> = basis.iter().map(|&b| [b]).collect();
        let acc = weighted::<ENTRIES, 1, D_BLOCK>(d, &outer, &inner);
        Matrix12::from_row_slice(&acc.map(|a| a[0]))
    }

    /// The symmetric rigid block sum, its three partial derivatives and
    /// (with `cols`) the swimmer's columns from the cell's data, each a sum
    /// over the power pairs `(p, q)` and the rolls `m` ([`weighted`]): the
    /// value's weights `t_u^p t_θ^q b_m(χ)`, the height's `p t_u^{p−1} t_θ^q
    /// b_m` (`∂_u t_u^p = p t_u^{p−1}`), the pitch's `t_u^p q t_θ^{q−1} b_m`
    /// and the roll's `t_u^p t_θ^q b_m'(χ)`; the chain-rule factors to `h`
    /// and `θ` applied at the end ([`Local`]).
    fn combine_derivatives(
        cols: Option<&[f64]>,
        rigid: &[f64],
        l: &Local,
        basis: &[f64],
        slope: &[f64],
    ) -> Derivatives {
        let (pu, pt) = (powers(l.tu), powers(l.tt));
        let dpow = |t: f64| [0.0, 1.0, 2.0 * t, 3.0 * t * t];
        let (du, dt) = (dpow(l.tu), dpow(l.tt));
        let outer: [[f64; 4]; 16] = std::array::from_fn(|pq| {
            let (p, q) = (pq / 4, pq % 4);
            let v = pu[p] * pt[q];
            [v, du[p] * pt[q], pu[p] * dt[q], v]
        });
        let inner: Vec<[f64; 4]> = basis
            .iter()
            .zip(slope)
            .map(|(&b, &s)| [b, b, b, s])
            .collect();
        // Sets: value, ∂_u, ∂_θ, ∂_χ of the symmetric rigid part.
        let acc = weighted::<SYM, 4, SYM_BLOCK>(rigid, &outer, &inner);
        let set = |s: usize| from_upper(&acc.map(|a| a[s]));
        let mut columns = nalgebra::SMatrix::<f64, 12, SPIN_BASIS>::zeros();
        if let Some(cols) = cols {
            let outer: [[f64; 1]; 16] = std::array::from_fn(|pq| [outer[pq][0]]);
            let inner: Vec<[f64; 1]> = basis.iter().map(|&b| [b]).collect();
            let value = weighted::<COLS, 1, COLS_BLOCK>(cols, &outer, &inner);
            columns = nalgebra::SMatrix::from_row_slice(&value.map(|a| a[0]));
        }
        Derivatives {
            rigid: set(0),
            columns,
            height: set(1) * l.per_height,
            pitch: set(2) * l.per_pitch,
            roll: set(3),
        }
    }

    /// Whether `(i, j)` (height, pitch) was solved.
    pub fn is_admissible(&self, i: usize, j: usize) -> bool {
        self.admissible[i * self.grid.pitches.len() + j]
    }

    /// `R_W/μ` stored at node `(i, j, k)` (NaN where inadmissible).
    pub fn node(&self, i: usize, j: usize, k: usize) -> Matrix12 {
        let s = self.grid.index(i, j, k) * ENTRIES;
        Matrix12::from_row_slice(&self.values[s..s + ENTRIES])
    }
}

/// The wall table behind the seam: a swimmer above the plane `wall` (lab
/// frame) in a fluid of viscosity `mu`.
#[derive(Debug, Clone)]
pub struct WallTableModel {
    /// The table.
    pub table: Arc<WallTable>,
    /// The wall (lab frame).
    pub wall: PlaneWall,
    /// Viscosity.
    pub mu: f64,
    /// This model's own cell cache: models of one table in parallel (a
    /// batch of simulators) do not evict each other's cells.
    cell: CellSlot,
}

/// A [`Cell`] behind a mutex (the seam takes `&self`); a clone starts empty.
#[derive(Debug, Default)]
struct CellSlot(std::sync::Mutex<Cell>);

impl Clone for CellSlot {
    fn clone(&self) -> Self {
        CellSlot::default()
    }
}

impl WallTableModel {
    /// The table's model above `wall` in a fluid of viscosity `mu`.
    pub fn new(table: Arc<WallTable>, wall: PlaneWall, mu: f64) -> Self {
        WallTableModel {
            table,
            wall,
            mu,
            cell: CellSlot::default(),
        }
    }
}

impl Hydrodynamics for WallTableModel {
    /// `R = μ Pᵀ R_W(h, θ, β + ψ) P`, `P = diag(R_x(β) ×4)` (see the module docs).
    fn resistance(&self, config: &Configuration) -> Result<GrandResistance> {
        let pose = WallPose::of(config, &self.wall);
        let chi = pose.body_roll + config.tail_phase;
        let mut guard = self.cell.0.lock().ok();
        let mut local = Cell::default();
        let cell = guard.as_deref_mut().unwrap_or(&mut local);
        let rw = self
            .table
            .interpolate_in(cell, pose.height, pose.pitch, chi)?
            * self.mu;
        Ok(GrandResistance(rotate12(&rw, &rot_x(-pose.body_roll))))
    }

    fn name(&self) -> String {
        "wall-table".into()
    }
}

/// `[1, t, t², t³]`: the powers of a local coordinate in a cell.
fn powers(t: f64) -> [f64; 4] {
    [1.0, t, t * t, t * t * t]
}
