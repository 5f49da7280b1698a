//! Reported quantities read from a report's JSON and written back with
//! its keys and shapes, their relative errors, and `value ± error` text.

use serde::Serialize;

/// One reported quantity, flattened: the dotted path of its key in the
/// report's JSON (`mean_velocity`, `main.hi.upsilon_t_x`), its numbers in
/// row-major order and its shape (`[]` a scalar, `[3]` a vector, `[12, 12]`
/// a matrix).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// Dotted path of the key.
    pub key: String,
    /// The numbers, row-major.
    pub values: Vec<f64>,
    /// The shape.
    pub shape: Vec<usize>,
    /// How its relative error is measured.
    pub scale: Scale,
}

/// How a quantity's relative error is measured (what `--tol` bounds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    /// The norm of the error over the norm of the value (a vector's
    /// components share a unit).
    #[default]
    Norm,
    /// A symmetric positive-definite matrix whose entries mix units (a
    /// resistance: force per velocity, torque per rate, …): the largest
    /// `|δR_ij| / √(R_ii R_jj)` — invariant under the choice of units, and
    /// `√(R_ii R_jj)` bounds `|R_ij|` (Cauchy–Schwarz for an SPD matrix),
    /// so couplings that vanish by symmetry are measured against the size
    /// they could have, not against their own round-off.
    SpdDiagonal,
}

/// The relative error of `q` with absolute errors `e` (see [`Scale`]).
pub fn relative_error(q: &Quantity, e: &[f64]) -> f64 {
    match q.scale {
        Scale::Norm => {
            let finite = |v: &[f64]| {
                v.iter()
                    .filter(|x| x.is_finite())
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
            };
            let s = finite(&q.values);
            if s > 0.0 { finite(e) / s } else { 0.0 }
        }
        Scale::SpdDiagonal => {
            let n = q.shape.first().copied().unwrap_or(0);
            let d = |i: usize| q.values[i * n + i].abs();
            let mut worst = 0.0_f64;
            for i in 0..n {
                for j in 0..n {
                    let s = (d(i) * d(j)).sqrt();
                    if s > 0.0 {
                        worst = worst.max(e[i * n + j] / s);
                    }
                }
            }
            worst
        }
    }
}

/// Flatten a JSON number, array of numbers or array of such arrays
/// (rectangular); `None` for anything else. A `null` row of the others'
/// shape (a flow velocity inside a part) flattens to NaNs: such entries
/// carry no error bar (`null` in `error_estimate`).
fn flatten(v: &serde_json::Value) -> Option<(Vec<f64>, Vec<usize>)> {
    match v {
        serde_json::Value::Number(n) => Some((vec![n.as_f64()?], vec![])),
        serde_json::Value::Null => Some((vec![f64::NAN], vec![])),
        serde_json::Value::Array(a) => {
            let mut values = Vec::new();
            let mut inner: Option<Vec<usize>> = None;
            // Rows first, so that a null row takes the others' shape.
            let rows: Vec<(Vec<f64>, Vec<usize>)> = a.iter().map(flatten).collect::<Option<_>>()?;
            let full = rows
                .iter()
                .find(|(v, s)| !(s.is_empty() && v[0].is_nan()))
                .map(|(_, s)| s.clone());
            for (vals, shape) in rows {
                let (vals, shape) = match &full {
                    Some(f) if shape.is_empty() && vals[0].is_nan() && !f.is_empty() => {
                        (vec![f64::NAN; f.iter().product()], f.clone())
                    }
                    _ => (vals, shape),
                };
                if inner.get_or_insert_with(|| shape.clone()) != &shape {
                    return None;
                }
                values.extend(vals);
            }
            let mut shape = vec![a.len()];
            shape.extend(inner.unwrap_or_default());
            Some((values, shape))
        }
        _ => None,
    }
}

/// The quantities at the dotted `keys` of a report's JSON. A key that is
/// missing or not numeric is an error naming it (a report type lists the
/// keys it reports; a mismatch is a bug, said so rather than skipped).
pub fn quantities(
    report: &serde_json::Value,
    keys: &[&str],
) -> crate::error::Result<Vec<Quantity>> {
    keys.iter()
        .map(|key| {
            let v = key
                .split('.')
                .try_fold(report, |v, k| v.get(k))
                .ok_or_else(|| {
                    crate::error::Error::Output(format!(
                        "error estimate: the report has no `{key}`"
                    ))
                })?;
            let (values, shape) = flatten(v).ok_or_else(|| {
                crate::error::Error::Output(format!("error estimate: `{key}` is not numeric"))
            })?;
            Ok(Quantity {
                key: (*key).to_string(),
                values,
                shape,
                scale: Scale::Norm,
            })
        })
        .collect()
}

/// Rebuild a JSON array of `shape` from row-major `values`.
pub(super) fn shaped(values: &[f64], shape: &[usize]) -> serde_json::Value {
    if !shape.is_empty() && values.iter().all(|x| x.is_nan()) {
        // A row without an estimate (a point inside a part): `null`, as
        // the report has it.
        return serde_json::Value::Null;
    }
    match shape.split_first() {
        None => serde_json::json!(values[0]),
        Some((&n, rest)) => {
            let step = rest.iter().product::<usize>().max(1);
            serde_json::Value::Array(
                (0..n)
                    .map(|i| shaped(&values[i * step..(i + 1) * step], rest))
                    .collect(),
            )
        }
    }
}

/// Insert `value` at the dotted `key` of the object `into`.
pub(super) fn insert(
    into: &mut serde_json::Map<String, serde_json::Value>,
    key: &str,
    value: serde_json::Value,
) {
    match key.split_once('.') {
        None => {
            into.insert(key.to_string(), value);
        }
        Some((head, tail)) => {
            let e = into
                .entry(head.to_string())
                .or_insert_with(|| serde_json::Value::Object(Default::default()));
            if let serde_json::Value::Object(m) = e {
                insert(m, tail, value);
            }
        }
    }
}

/// `value ± error` with the digits the error warrants (two significant
/// digits of the error): `-0.059923 ± 0.000020`, `1.2346e-7 ± 3.1e-10`.
pub fn plus_minus(value: f64, error: f64) -> String {
    if error == 0.0 && value.is_finite() {
        return format!("{} ± 0", crate::error::num(value));
    }
    if !(error.is_finite() && error > 0.0 && value.is_finite()) {
        return format!("{value:.6e} ± {error:.1e}");
    }
    let e_exp = error.log10().floor() as i32;
    let magnitude = value.abs();
    if magnitude == 0.0 || (1e-3..1e6).contains(&magnitude) {
        let decimals = (1 - e_exp).clamp(0, 15) as usize;
        format!("{value:.decimals$} ± {error:.decimals$}")
    } else {
        let v_exp = magnitude.log10().floor() as i32;
        let digits = (v_exp - e_exp + 1).clamp(1, 15) as usize;
        let scale = 10f64.powi(v_exp);
        format!(
            "({:.digits$} ± {:.digits$})e{v_exp}",
            value / scale,
            error / scale
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A resistance's entries are measured against `√(R_ii R_jj)`: the
    /// same relative error whatever the units of the rotation block.
    #[test]
    fn a_resistance_error_is_unit_invariant() {
        let q = |rot: f64| Quantity {
            key: "matrix".into(),
            values: vec![10.0, 0.0, 0.0, rot],
            shape: vec![2, 2],
            scale: Scale::SpdDiagonal,
        };
        for rot in [1e-6_f64, 1.0, 1e6] {
            // Errors 1e-3 of the diagonal, and a coupling error of 1e-3 of
            // √(R₀₀ R₁₁).
            let e = [
                1e-2,
                1e-3 * (10.0 * rot).sqrt(),
                1e-3 * (10.0 * rot).sqrt(),
                1e-3 * rot,
            ];
            assert!((relative_error(&q(rot), &e) - 1e-3).abs() < 1e-15);
        }
    }

    /// Digits matched to the error.
    #[test]
    fn plus_minus_shows_the_digits_the_error_warrants() {
        assert_eq!(plus_minus(-0.0599231, 0.0000204), "-0.059923 ± 0.000020");
        assert_eq!(plus_minus(1039.75, 3.04), "1039.8 ± 3.0");
        assert_eq!(plus_minus(1.23456e-7, 3.1e-10), "(1.2346 ± 0.0031)e-7");
        assert_eq!(plus_minus(0.0, 0.0), "0 ± 0");
    }
}
