//! Readable units for plots: SI quantities get the SI prefix that puts the
//! largest magnitude on the axis between 1 and 1000 (µm, µm/s, pN, fN·m, ms),
//! dimensionless presets the units of the scaling (body diameter `D`, tail
//! frequency `f`, viscosity `μ`), and a config of unstated units plain
//! numbers.
//!
//! The unit system is read from the loaded input's description
//! ([`crate::app::Loaded::units`]): presets state `SI: …` or
//! `dimensionless: …` (see [`crate::config::presets`]); a config's units are
//! whatever consistent system its author used, so its axes carry no unit.

/// The unit system of an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum System {
    /// m, s, kg (Pa·s), Hz.
    Si,
    /// Lengths in body diameters `D`, times in `1/f`, viscosity `μ`.
    Dimensionless,
    /// Any consistent system (a user's config): numbers without units.
    Unstated,
}

impl System {
    /// The system named by an input's unit description.
    pub fn from_label(units: &str) -> Self {
        if units.starts_with("SI") {
            System::Si
        } else if units.starts_with("dimensionless") {
            System::Dimensionless
        } else {
            System::Unstated
        }
    }
}

/// A physical quantity on an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// m.
    Length,
    /// m² (mean-squared displacements): the prefix of the length whose
    /// square it is (µm²).
    Area,
    /// s.
    Time,
    /// m/s.
    Speed,
    /// rad/s (not prefixed: rates of a few to thousands of rad/s).
    AngularVelocity,
    /// Hz.
    Frequency,
    /// N.
    Force,
    /// N·m.
    Torque,
    /// W (power: fW, aW for bacteria).
    Power,
    /// A pure number (HI coefficients, ratios): never scaled.
    Number,
    /// T (magnetic flux density: mT for the fields that steer bacteria).
    MagneticField,
    /// m²/s (translational diffusion): the largest length prefix that
    /// leaves the value at least 0.01 (µm²/s for bacteria and colloids).
    Diffusivity,
    /// rad²/s (rotational diffusion): never prefixed.
    RotationalDiffusivity,
}

/// A scale factor and the unit it produces: plotted value = SI value × `factor`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scaled {
    /// Multiply the value in the input's units by this.
    pub factor: f64,
    /// Unit after scaling (empty: none).
    pub unit: String,
}

impl Scaled {
    /// `name (unit)`, or `name` when there is no unit.
    pub fn label(&self, name: &str) -> String {
        if self.unit.is_empty() {
            name.to_string()
        } else {
            format!("{name} ({})", self.unit)
        }
    }
}

const PREFIXES: [(i32, &str); 9] = [
    (-18, "a"),
    (-15, "f"),
    (-12, "p"),
    (-9, "n"),
    (-6, "µ"),
    (-3, "m"),
    (0, ""),
    (3, "k"),
    (6, "M"),
];

/// The prefix exponent (multiple of 3, −18…6) that puts `max_abs` in [1, 1000).
fn prefix_exponent(max_abs: f64) -> i32 {
    if !(max_abs.is_finite() && max_abs > 0.0) {
        return 0;
    }
    let e = (max_abs.log10() / 3.0).floor() as i32 * 3;
    e.clamp(-18, 6)
}

/// The scale for `q` whose largest magnitude in the data is `max_abs`.
pub fn scale(system: System, q: Quantity, max_abs: f64) -> Scaled {
    let s = |factor: f64, unit: &str| Scaled {
        factor,
        unit: unit.to_string(),
    };
    match system {
        System::Unstated => s(1.0, ""),
        System::Dimensionless => match q {
            Quantity::Length => s(1.0, "D"),
            Quantity::Area => s(1.0, "D²"),
            Quantity::Time => s(1.0, "1/f"),
            Quantity::Speed => s(1.0, "D·f"),
            Quantity::AngularVelocity => s(1.0, "rad·f"),
            Quantity::Frequency => s(1.0, "f"),
            Quantity::Force => s(1.0, "μD²f"),
            Quantity::Torque => s(1.0, "μD³f"),
            Quantity::Power => s(1.0, "μD³f²"),
            Quantity::Number => s(1.0, ""),
            // A dimensionless config's field is in its own scaling (the
            // field times the moment over μ D³ f): no unit to give.
            Quantity::MagneticField => s(1.0, ""),
            Quantity::Diffusivity => s(1.0, "D²f"),
            Quantity::RotationalDiffusivity => s(1.0, "rad²·f"),
        },
        System::Si => {
            if q == Quantity::Diffusivity {
                if !(max_abs.is_finite() && max_abs > 0.0) {
                    return s(1.0, "m²/s");
                }
                let (e, p) = PREFIXES
                    .iter()
                    .rev()
                    .find(|(k, _)| max_abs * 10f64.powi(-2 * k) >= 0.01)
                    .copied()
                    .unwrap_or(PREFIXES[0]);
                return s(10f64.powi(-2 * e), &format!("{p}m²/s"));
            }
            if q == Quantity::Area {
                let e = prefix_exponent(max_abs.sqrt());
                let p = PREFIXES
                    .iter()
                    .find(|(k, _)| *k == e)
                    .map_or("", |(_, p)| *p);
                return s(10f64.powi(-2 * e), &format!("{p}m²"));
            }
            let base = match q {
                Quantity::Length => "m",
                Quantity::Area => "m²",
                Quantity::Time => "s",
                Quantity::Speed => "m/s",
                Quantity::Frequency => "Hz",
                Quantity::Force => "N",
                Quantity::Torque => "N·m",
                Quantity::Power => "W",
                Quantity::MagneticField => "T",
                Quantity::Diffusivity => "m²/s",
                Quantity::RotationalDiffusivity => return s(1.0, "rad²/s"),
                Quantity::AngularVelocity => return s(1.0, "rad/s"),
                Quantity::Number => return s(1.0, ""),
            };
            // Times: no prefix above the second (minutes read better as s).
            let mut e = prefix_exponent(max_abs);
            if q == Quantity::Time {
                e = e.min(0);
            }
            let p = PREFIXES
                .iter()
                .find(|(k, _)| *k == e)
                .map(|(_, p)| *p)
                .unwrap_or("");
            s(10f64.powi(-e), &format!("{p}{base}"))
        }
    }
}

/// `value` in readable units: the prefix of [`scale`] and four significant
/// digits (`14.88 µm/s`, `105.8 Hz`, `201.5 aW`); a config of unstated
/// units gets the number alone (`1.488e-5`).
pub fn readable(system: System, q: Quantity, value: f64) -> String {
    let sc = scale(system, q, value.abs());
    let x = value * sc.factor;
    let text = if !(1e-3..1e4).contains(&x.abs()) {
        if x == 0.0 {
            "0".to_string()
        } else {
            format!("{x:.3e}")
        }
    } else {
        let digits = x.abs().log10().floor() as i32;
        let decimals = (3 - digits).clamp(0, 6) as usize;
        format!("{x:.decimals$}")
    };
    if sc.unit.is_empty() {
        text
    } else {
        format!("{text} {}", sc.unit)
    }
}

/// `n` and the noun for it: `1 period`, `3 periods`, `1 trajectory`.
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// One line of a text table of a 3-vector: `  name [unit]` padded to
/// `width`, then the three components in the prefixed unit of the largest
/// ([`scale`]), six significant digits (exponent form for unstated units or
/// values outside [1e-3, 1e4) after scaling); a component below 5e-7 of
/// the largest is the round-off of a zero and printed as 0.
pub fn row(system: System, name: &str, q: Quantity, v: [f64; 3], width: usize) -> String {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let sc = scale(system, q, m);
    let label = if sc.unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{}]", sc.unit)
    };
    let cell = |x: f64| {
        let y = x * sc.factor;
        if y == 0.0 {
            format!("{:>13}", "0")
        } else if system == System::Unstated || !(1e-3..1e4).contains(&(m * sc.factor)) {
            format!("{y:>13.6e}")
        } else if y.abs() < 5e-7 * m * sc.factor {
            format!("{:>13}", "0")
        } else {
            let d = (5 - y.abs().log10().floor() as i32).clamp(0, 9) as usize;
            format!("{y:>13.d$}")
        }
    };
    format!(
        "  {label:<width$} {} {} {}",
        cell(v[0]),
        cell(v[1]),
        cell(v[2])
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_prefixes_put_the_largest_value_between_1_and_1000() {
        // Diffusion coefficients in µm²/s (a bacterium's 0.2 µm²/s), and
        // counts with their nouns (issue #48: "1 periods").
        let d = scale(System::Si, Quantity::Diffusivity, 2e-13);
        assert_eq!(d.unit, "µm²/s");
        assert!((d.factor * 2e-13 - 0.2).abs() < 1e-12);
        assert_eq!(scale(System::Si, Quantity::Diffusivity, 3e-7).unit, "mm²/s");
        assert_eq!(
            (count(1, "period", "periods"), count(2, "period", "periods")),
            ("1 period".into(), "2 periods".into())
        );
        let l = scale(System::Si, Quantity::Length, 3.2e-6);
        assert_eq!(l.unit, "µm");
        assert!((l.factor * 3.2e-6 - 3.2).abs() < 1e-12);
        assert_eq!(scale(System::Si, Quantity::Speed, 3.6e-5).unit, "µm/s");
        // 4e-10 m² = 400 µm²: the prefix of its square root (20 µm).
        let a = scale(System::Si, Quantity::Area, 4e-10);
        assert_eq!(a.unit, "µm²");
        assert!((a.factor * 4e-10 - 400.0).abs() < 1e-9);
        assert_eq!(scale(System::Si, Quantity::Force, 4e-13).unit, "fN");
        assert_eq!(scale(System::Si, Quantity::Torque, 1.2e-18).unit, "aN·m");
        assert_eq!(scale(System::Si, Quantity::Frequency, 130.0).unit, "Hz");
        assert_eq!(scale(System::Si, Quantity::Time, 12.0).unit, "s");
        assert_eq!(scale(System::Si, Quantity::Time, 0.04).unit, "ms");
        // A value exactly at a prefix boundary takes the larger prefix.
        assert_eq!(scale(System::Si, Quantity::Length, 1e-3).unit, "mm");
        // Zero or no data: the base unit.
        assert_eq!(scale(System::Si, Quantity::Length, 0.0).unit, "m");
    }

    #[test]
    fn readable_values_carry_four_digits_and_a_prefix() {
        assert_eq!(
            readable(System::Si, Quantity::Speed, -1.488128e-5),
            "-14.88 µm/s"
        );
        assert_eq!(
            readable(System::Si, Quantity::Frequency, 105.840618),
            "105.8 Hz"
        );
        assert_eq!(
            readable(System::Si, Quantity::Power, 2.015034e-16),
            "201.5 aW"
        );
        assert_eq!(
            readable(System::Dimensionless, Quantity::Speed, -0.0653058),
            "-0.06531 D·f"
        );
        assert_eq!(
            readable(System::Unstated, Quantity::Speed, -1.488128e-5),
            "-1.488e-5"
        );
    }

    #[test]
    fn systems_from_the_preset_labels() {
        assert_eq!(System::from_label("SI: m, Pa·s, Hz"), System::Si);
        assert_eq!(
            System::from_label("dimensionless: body diameter = 1"),
            System::Dimensionless
        );
        assert_eq!(
            System::from_label("as given in the config"),
            System::Unstated
        );
        assert_eq!(
            scale(System::Dimensionless, Quantity::Speed, 0.03).label("U_x"),
            "U_x (D·f)"
        );
        assert_eq!(
            scale(System::Unstated, Quantity::Speed, 0.03).label("U_x"),
            "U_x"
        );
    }
}
