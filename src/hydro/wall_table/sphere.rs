//! A wall table of a sphere alone, from the exact sphere–wall resistances
//! of [`crate::hydro::exact`]: the passive body whose Brownian motion above
//! a wall has a known equilibrium (the Gibbs–Boltzmann height law), through
//! the same table type, interpolation and derivatives as a swimmer's.
//!
//! A sphere of radius `a` at height `h` above the plane `z = 0` (normal
//! `+z`), lab frame, torques about its centre (module docs of
//! [`crate::hydro::exact`], with `μ` and `a` restored):
//! `R_FU = μ a diag(f∥, f∥, f⊥)`, `R_TΩ = μ a³ diag(t∥, t∥, t_z)`,
//! `R_{T_y U_x} = −R_{T_x U_y} = μ a² c` and `R_FΩ = R_TUᵀ`. The table
//! holds it in each node's wall frame `W = R_y(θ)` ([`node_configuration`]):
//! `R_W = 𝒲ᵀ R_lab 𝒲`, `𝒲 = diag(W, W)`. A body alone has no tail: the
//! tail's rows and columns of the grand resistance are zero, so the rigid
//! resistance ([`crate::kinematics::brownian::rigid_resistance`]) is the
//! sphere's. The entries do not depend on the roll (3 rolls, the fewest a
//! table takes, represent them exactly); they depend on the pitch only
//! through the frame (`cos θ`, `sin θ`), which the pitch axis's cubic
//! Hermite interpolant resolves to ~`Δθ⁴/384` of their anisotropy.

use super::{ENTRIES, TableGrid, WallTable, node_configuration};
use crate::error::{Error, Result};
use crate::hydro::exact::sphere_wall;
use nalgebra::{Matrix3, Matrix6};

/// Lab-frame 6×6 resistance of a sphere of radius `a` at centre height `h`
/// above the plane (normal `+z`) in a fluid of viscosity `mu`, or `None`
/// at or below contact.
pub fn lab_resistance(a: f64, h: f64, mu: f64) -> Option<Matrix6<f64>> {
    let w = sphere_wall(h / a)?;
    let mut r = Matrix6::zeros();
    let (fu, tw, c) = (mu * a, mu * a.powi(3), mu * a * a);
    r[(0, 0)] = fu * w.parallel;
    r[(1, 1)] = fu * w.parallel;
    r[(2, 2)] = fu * w.perpendicular;
    r[(3, 3)] = tw * w.rotation;
    r[(4, 4)] = tw * w.rotation;
    r[(5, 5)] = tw * w.spin;
    // R_{T_y U_x} = c, R_{T_x U_y} = −c (a quarter turn about z), and the
    // transposed coupling R_FΩ.
    let k = c * w.coupling;
    r[(4, 0)] = k;
    r[(3, 1)] = -k;
    r[(0, 4)] = k;
    r[(1, 3)] = -k;
    Some(r)
}

/// The table of a sphere of radius `a` (`R/μ`): `heights` from a gap
/// `gap_min` to a centre height `top` (uniform in `ln(h − a)`), `pitches`
/// over `±pitch_max`, 3 rolls.
pub fn exact_sphere_table(
    a: f64,
    gap_min: f64,
    top: f64,
    heights: usize,
    pitch_max: f64,
    pitches: usize,
) -> Result<WallTable> {
    crate::error::positive("sphere radius", a)?;
    crate::error::positive("gap_min", gap_min)?;
    if top.is_nan() || top <= a + gap_min {
        return Err(Error::input(
            "top",
            format!("must be above the lowest height {:e}", a + gap_min),
        ));
    }
    let grid = TableGrid::new(a, a + gap_min, top, heights, pitch_max, pitches, 3);
    grid.check()?;
    let mut values = vec![0.0; grid.nodes() * ENTRIES];
    for (i, &h) in grid.heights.iter().enumerate() {
        let lab = lab_resistance(a, h, 1.0).ok_or_else(|| {
            Error::input(
                "gap_min",
                format!("the exact series fails at h/a = {}", h / a),
            )
        })?;
        for (j, &theta) in grid.pitches.iter().enumerate() {
            let w: Matrix3<f64> = node_configuration(h, theta, 0.0, 0.0)
                .orientation
                .to_rotation_matrix()
                .into_inner();
            let mut big = Matrix6::zeros();
            big.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
            big.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
            let rw = big.transpose() * lab * big;
            for k in 0..3 {
                let s = grid.index(i, j, k) * ENTRIES;
                for r in 0..6 {
                    for c in 0..6 {
                        values[s + 12 * r + c] = rw[(r, c)];
                    }
                }
            }
        }
    }
    let admissible = vec![true; grid.heights.len() * grid.pitches.len()];
    let fingerprint = format!("exact sphere a = {a:e}");
    let metadata = serde_json::json!({
        "body": "sphere alone (no tail)",
        "radius": a,
        "source": "exact series: Brenner 1961, O'Neill 1964, Dean & O'Neill 1963, Jeffery 1915",
    });
    WallTable::new(grid, values, admissible, fingerprint, metadata)
}
