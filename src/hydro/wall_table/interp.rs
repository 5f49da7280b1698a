//! Interpolation on the wall table's axes: piecewise-cubic Hermite weights
//! on a uniform axis (with fourth-order derivative estimates) and the
//! trigonometric interpolant on a periodic one.
//!
//! Hand-written: the table needs the interpolant as *weights on nodes*
//! (a resistance matrix of 144 entries is combined per node, and nodes the
//! swimmer cannot occupy are excluded per query), which spline crates that
//! fit one scalar series at a time do not offer.

/// Most nodes one [`hermite_weights`] call touches.
pub const STENCIL: usize = 6;

/// Weights on up to [`STENCIL`] nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// `(node, weight)`; the first `len` are used.
    pub w: [(usize, f64); STENCIL],
    /// How many are used.
    pub len: usize,
}

impl Weights {
    fn new() -> Self {
        Weights {
            w: [(0, 0.0); STENCIL],
            len: 0,
        }
    }

    fn add(&mut self, node: usize, weight: f64) {
        if weight == 0.0 {
            return;
        }
        if let Some(e) = self.w[..self.len].iter_mut().find(|e| e.0 == node) {
            e.1 += weight;
            return;
        }
        self.w[self.len] = (node, weight);
        self.len += 1;
    }

    /// The used pairs.
    pub fn pairs(&self) -> &[(usize, f64)] {
        &self.w[..self.len]
    }
}

/// Weights `d_j` of the derivative at node `i` (index units: `f'(i) ≈ Σ
/// d_j f_j`) on `n ≥ 5` nodes `0..n`: the centred fourth-order difference
/// `(f_{i−2} − 8 f_{i−1} + 8 f_{i+1} − f_{i+2})/12` inside, the one-sided
/// fourth-order five-point formulas at the two nodes next to each end
/// (Fornberg 1988, *Math. Comp.* 51, table 1).
fn derivative(i: usize, n: usize, out: &mut Weights, scale: f64) {
    const END0: [f64; 5] = [-25.0, 48.0, -36.0, 16.0, -3.0];
    const END1: [f64; 5] = [-3.0, -10.0, 18.0, -6.0, 1.0];
    const MID: [f64; 5] = [1.0, -8.0, 0.0, 8.0, -1.0];
    let (start, c, sign) = if i == 0 {
        (0, END0, 1.0)
    } else if i == 1 {
        (0, END1, 1.0)
    } else if i + 1 == n {
        (n - 5, END0, -1.0)
    } else if i + 2 == n {
        (n - 5, END1, -1.0)
    } else {
        (i - 2, MID, 1.0)
    };
    for (k, ck) in c.iter().enumerate() {
        // The right end's formulas are the left end's mirrored: the node
        // order reversed and the sign flipped.
        let node = if sign > 0.0 { start + k } else { start + 4 - k };
        out.add(node, scale * sign * ck / 12.0);
    }
}

/// Weights `d_j` of the second-order derivative estimate at node `i` on
/// `n ≥ 3` nodes: `(f_{i+1} − f_{i−1})/2` inside, `∓(3f₀ − 4f₁ + f₂)/2` at
/// the ends (for axes of 3 or 4 admissible nodes).
fn derivative2(i: usize, n: usize, out: &mut Weights, scale: f64) {
    if i == 0 {
        for (k, c) in [-1.5, 2.0, -0.5].iter().enumerate() {
            out.add(k, scale * c);
        }
    } else if i + 1 == n {
        for (k, c) in [1.5, -2.0, 0.5].iter().enumerate() {
            out.add(n - 1 - k, scale * c);
        }
    } else {
        out.add(i - 1, -0.5 * scale);
        out.add(i + 1, 0.5 * scale);
    }
}

/// Weights of the piecewise-cubic Hermite interpolant at `s` (index units,
/// `0 ≤ s ≤ n − 1`) on `n` uniform nodes: with `n ≥ 5` the node
/// derivatives from `derivative` (`C¹`, exact at the nodes, error `O(Δ⁴)`
/// for a smooth function); with 3 or 4 nodes from `derivative2` (error
/// `O(Δ³)`); with 2 nodes linear (`O(Δ²)`). The short axes serve the edge
/// of a table's admissible region, where few nodes clear the wall. `None`
/// outside `[0, n − 1]` or with fewer than 2 nodes.
pub fn hermite_weights(s: f64, n: usize) -> Option<Weights> {
    if n < 2 || !(0.0..=(n - 1) as f64).contains(&s) {
        return None;
    }
    if n == 2 {
        let mut w = Weights::new();
        w.add(0, 1.0 - s);
        w.add(1, s);
        return Some(w);
    }
    let i = (s.floor() as usize).min(n - 2);
    let t = s - i as f64;
    let (t2, t3) = (t * t, t * t * t);
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let mut w = Weights::new();
    w.add(i, h00);
    w.add(i + 1, h01);
    if n >= 5 {
        derivative(i, n, &mut w, h10);
        derivative(i + 1, n, &mut w, h11);
    } else {
        derivative2(i, n, &mut w, h10);
        derivative2(i + 1, n, &mut w, h11);
    }
    Some(w)
}

/// The real trigonometric basis of `n` equispaced nodes `χ_j = 2πj/n` at
/// `chi`: `[1, cos χ, sin χ, cos 2χ, sin 2χ, …]`, ending with `cos(n/2 χ)`
/// alone for even `n` (the Nyquist term, so that the interpolant is real
/// and exact at the nodes).
pub fn fourier_basis(chi: f64, n: usize, out: &mut [f64]) {
    out[0] = 1.0;
    let mut k = 1;
    let mut m = 1;
    while m < n {
        let (s, c) = (k as f64 * chi).sin_cos();
        out[m] = c;
        if m + 1 < n {
            out[m + 1] = s;
        }
        m += 2;
        k += 1;
    }
}

/// The derivative of [`fourier_basis`] in `chi`: `[0, −sin χ, cos χ,
/// −2 sin 2χ, 2 cos 2χ, …]`, ending with `−(n/2) sin(n/2 χ)` for even `n`.
pub fn fourier_slope(chi: f64, n: usize, out: &mut [f64]) {
    out[0] = 0.0;
    let mut k = 1;
    let mut m = 1;
    while m < n {
        let kf = k as f64;
        let (s, c) = (kf * chi).sin_cos();
        out[m] = -kf * s;
        if m + 1 < n {
            out[m + 1] = kf * c;
        }
        m += 2;
        k += 1;
    }
}

/// Coefficients of the trigonometric interpolant of `values` (`n` samples
/// at `χ_j = 2πj/n`, `stride` apart, `width` interleaved series), in the
/// order of [`fourier_basis`]: `A₀ = Σf/n`, `A_k = 2Σ f cos(kχ_j)/n`,
/// `B_k = 2Σ f sin(kχ_j)/n`, and for even `n` `A_{n/2} = Σ f (−1)^j / n`.
/// A direct DFT (`n` is tens): `out[m * width + e]`.
pub fn fourier_coefficients(values: &[f64], n: usize, width: usize, out: &mut [f64]) {
    out.iter_mut().for_each(|x| *x = 0.0);
    let mut basis = vec![0.0; n];
    for j in 0..n {
        let chi = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
        fourier_basis(chi, n, &mut basis);
        for (m, b) in basis.iter().enumerate() {
            let scale = if m == 0 || (n.is_multiple_of(2) && m == n - 1) {
                1.0 / n as f64
            } else {
                2.0 / n as f64
            };
            let row = &values[j * width..(j + 1) * width];
            let o = &mut out[m * width..(m + 1) * width];
            for (oe, v) in o.iter_mut().zip(row) {
                *oe += scale * b * v;
            }
        }
    }
}

/// The weights of [`hermite_weights`] as cubic polynomials in the cell's
/// local coordinate `t ∈ [0, 1]`: `w_node(t) = Σ_p a_p t^p`. Within a cell
/// the stencil is fixed, so a caller that evaluates many points of one cell
/// can combine the nodes' data once per power of `t` (the wall table does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellWeights {
    /// The cell `[i, i + 1]`.
    pub cell: usize,
    /// `t = s − i`.
    pub t: f64,
    /// `(node, [a₀, a₁, a₂, a₃])`; the first `len` are used.
    pub w: [(usize, [f64; 4]); STENCIL],
    /// How many are used.
    pub len: usize,
}

impl CellWeights {
    fn add(&mut self, node: usize, poly: [f64; 4], scale: f64) {
        if scale == 0.0 {
            return;
        }
        let e = match self.w[..self.len].iter().position(|e| e.0 == node) {
            Some(k) => k,
            None => {
                self.w[self.len] = (node, [0.0; 4]);
                self.len += 1;
                self.len - 1
            }
        };
        for (a, p) in self.w[e].1.iter_mut().zip(poly) {
            *a += scale * p;
        }
    }

    /// The used pairs.
    pub fn pairs(&self) -> &[(usize, [f64; 4])] {
        &self.w[..self.len]
    }
}

/// [`hermite_weights`] in polynomial form ([`CellWeights`]).
pub fn hermite_cell(s: f64, n: usize) -> Option<CellWeights> {
    if n < 2 || !(0.0..=(n - 1) as f64).contains(&s) {
        return None;
    }
    let i = (s.floor() as usize).min(n - 2);
    let mut c = CellWeights {
        cell: i,
        t: s - i as f64,
        w: [(0, [0.0; 4]); STENCIL],
        len: 0,
    };
    if n == 2 {
        c.add(0, [1.0, -1.0, 0.0, 0.0], 1.0);
        c.add(1, [0.0, 1.0, 0.0, 0.0], 1.0);
        return Some(c);
    }
    // h₀₀ = 1 − 3t² + 2t³, h₀₁ = 3t² − 2t³, h₁₀ = t − 2t² + t³, h₁₁ = t³ − t².
    c.add(i, [1.0, 0.0, -3.0, 2.0], 1.0);
    c.add(i + 1, [0.0, 0.0, 3.0, -2.0], 1.0);
    for (node, poly) in [(i, [0.0, 1.0, -2.0, 1.0]), (i + 1, [0.0, 0.0, -1.0, 1.0])] {
        let mut d = Weights::new();
        if n >= 5 {
            derivative(node, n, &mut d, 1.0);
        } else {
            derivative2(node, n, &mut d, 1.0);
        }
        for &(k, dk) in d.pairs() {
            c.add(k, poly, dk);
        }
    }
    Some(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(w: &Weights, f: impl Fn(f64) -> f64) -> f64 {
        w.pairs().iter().map(|(i, c)| c * f(*i as f64)).sum()
    }

    #[test]
    fn hermite_reproduces_cubics_and_nodes() {
        // The derivative formulas are exact for quartics, the Hermite
        // cubic for cubics: a cubic is reproduced everywhere (to rounding).
        let f = |x: f64| 0.3 * x * x * x - 2.0 * x * x + x - 5.0;
        for k in 0..=70 {
            let s = k as f64 * 0.1;
            let w = hermite_weights(s, 8).unwrap();
            assert!((eval(&w, f) - f(s)).abs() < 1e-11, "s = {s}");
        }
        for i in 0..8 {
            let w = hermite_weights(i as f64, 8).unwrap();
            assert!((eval(&w, |x| (x * 1.3).sin()) - (i as f64 * 1.3).sin()).abs() < 1e-15);
        }
        assert!(hermite_weights(-0.1, 8).is_none());
        assert!(hermite_weights(7.01, 8).is_none());
        assert!(hermite_weights(1.0, 1).is_none());
        // Short axes: 3 and 4 nodes reproduce quadratics, 2 nodes lines.
        let q = |x: f64| 0.5 * x * x - x + 2.0;
        for n in [3usize, 4] {
            for k in 0..=30 {
                let s = k as f64 * (n - 1) as f64 / 30.0;
                let w = hermite_weights(s, n).unwrap();
                assert!((eval(&w, q) - q(s)).abs() < 1e-12, "n = {n}, s = {s}");
            }
        }
        let w = hermite_weights(0.25, 2).unwrap();
        assert!((eval(&w, |x| 3.0 * x - 1.0) + 0.25).abs() < 1e-15);
    }

    #[test]
    fn the_polynomial_form_is_the_same_interpolant() {
        for n in [2usize, 3, 4, 5, 9] {
            for k in 0..=50 {
                let s = k as f64 * (n - 1) as f64 / 50.0;
                let w = hermite_weights(s, n).unwrap();
                let c = hermite_cell(s, n).unwrap();
                let t = c.t;
                for &(node, a) in c.pairs() {
                    let v = a[0] + t * (a[1] + t * (a[2] + t * a[3]));
                    let u = w.pairs().iter().find(|e| e.0 == node).map_or(0.0, |e| e.1);
                    assert!((u - v).abs() < 1e-13, "n {n} s {s} node {node}: {u} vs {v}");
                }
            }
        }
    }

    #[test]
    fn hermite_converges_at_fourth_order() {
        // sin on [0, 2]: halving the spacing divides the worst error by
        // ~16 (O(Δ⁴)); asserted > 12 (between 8 = third and 16 = fourth).
        let err = |n: usize| {
            let d = 2.0 / (n - 1) as f64;
            (0..=400)
                .map(|k| {
                    let x = 2.0 * k as f64 / 400.0;
                    let w = hermite_weights(x / d, n).unwrap();
                    (eval(&w, |i| (i * d).sin()) - x.sin()).abs()
                })
                .fold(0.0, f64::max)
        };
        let (a, b) = (err(11), err(21));
        assert!(a / b > 12.0, "{a:e} / {b:e}");
    }

    #[test]
    fn fourier_interpolant_is_exact_at_nodes_and_for_band_limited() {
        for n in [7usize, 8] {
            let f = |x: f64| 1.0 + 0.5 * x.cos() - 0.25 * (2.0 * x).sin() + 0.125 * (3.0 * x).cos();
            let vals: Vec<f64> = (0..n)
                .map(|j| f(2.0 * std::f64::consts::PI * j as f64 / n as f64))
                .collect();
            let mut c = vec![0.0; n];
            fourier_coefficients(&vals, n, 1, &mut c);
            let mut b = vec![0.0; n];
            for k in 0..50 {
                let x = k as f64 * 0.137;
                fourier_basis(x, n, &mut b);
                let p: f64 = b.iter().zip(&c).map(|(u, v)| u * v).sum();
                assert!((p - f(x)).abs() < 1e-13, "n = {n}, x = {x}");
            }
        }
    }
}
