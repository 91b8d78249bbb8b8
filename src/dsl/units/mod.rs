//! Units and physical dimensions of the case language.
//!
//! A quantity in a case file is written as a number followed by a unit text, e.g. `31 GPa`,
//! `50.4 kN*s/m`, `2500 kg/m3` or `300 km/h`. [`parse_unit`] turns the unit text into a
//! [`Unit`]: a factor to SI and a [`Dim`] (exponents of mass, length and time). All values inside
//! the program are SI (kg, m, s, N, Pa, Hz, rad); [`format_si`] prints them back.
//!
//! # Grammar of a unit text
//!
//! No spaces are allowed inside a unit text.
//!
//! ```text
//! unit     = ["1/"] term { ("*" | "/") term }
//! term     = symbol [exponent] | "%"
//! exponent = ["^"] ["-"] digit          (nonzero, |e| <= 9; "m3", "m^3", "s^-2", "s-2")
//!          | ["⁻"] superscript-digit    ("m³", "s⁻²")
//! symbol   = base | prefix base         (exact match of a base symbol is tried first)
//! ```
//!
//! `*` and `/` are applied strictly left to right, as in ordinary algebra and in unit libraries
//! such as pint and udunits: `N*s/m` = N·s/m, `kg/m/s` = kg/(m·s), but `kg/m*s` = kg·s/m (the
//! `*s` is **not** in the denominator). An exponent belongs to its own term only and also powers
//! the prefix: `km2` = (10³ m)² = 10⁶ m².
//!
//! Base symbols are listed by [`symbols`], prefixes by [`prefixes`]. Prefixes apply to `m`, `g`,
//! `s`, `N`, `Pa`, `Hz`, `rad`, `J` and `W` only (so `kg` = kilo·gram, `hPa` = hecto·pascal), never
//! to `%`, `deg`, `h` (hour), `min` or `t` (tonne). An exact match of a base symbol wins over a
//! prefix reading: `min` is the minute, `mm` the millimetre, `ms` the millisecond, `ns` the
//! nanosecond, `Mg` the megagram.

use std::fmt;

mod parse;
mod table;

pub use parse::{Unit, UnitError, parse_unit};
pub use table::{prefixes, symbols};

/// Exponents of mass, length, time (angle is dimensionless, SI convention).
///
/// A quantity of dimension `Dim { mass: a, length: b, time: c }` is measured in kg^a·m^b·s^c.
/// Radians and degrees are dimensionless, so a wavenumber in rad/m has dimension 1/m.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dim {
    /// Exponent of mass (kg).
    pub mass: i8,
    /// Exponent of length (m).
    pub length: i8,
    /// Exponent of time (s).
    pub time: i8,
}

impl Dim {
    /// Dimensionless (ratios, damping ratios, angles in rad), SI unit: none.
    pub const NONE: Dim = Dim::new(0, 0, 0);
    /// Length, SI unit m.
    pub const LENGTH: Dim = Dim::new(0, 1, 0);
    /// Area, SI unit m².
    pub const AREA: Dim = Dim::new(0, 2, 0);
    /// Volume, SI unit m³ (same dimension as [`Dim::PSD_WAVENUMBER`]).
    pub const VOLUME: Dim = Dim::new(0, 3, 0);
    /// Second moment of area, SI unit m⁴.
    pub const SECOND_MOMENT: Dim = Dim::new(0, 4, 0);
    /// Mass, SI unit kg.
    pub const MASS: Dim = Dim::new(1, 0, 0);
    /// Time, SI unit s.
    pub const TIME: Dim = Dim::new(0, 0, 1);
    /// Force, SI unit N = kg·m/s².
    pub const FORCE: Dim = Dim::new(1, 1, -2);
    /// Pressure, stress or elastic modulus, SI unit Pa = N/m² = kg/(m·s²).
    pub const PRESSURE: Dim = Dim::new(1, -1, -2);
    /// Stiffness of a spring (or force per length), SI unit N/m = kg/s².
    pub const STIFFNESS: Dim = Dim::new(1, 0, -2);
    /// Viscous damping coefficient, SI unit N·s/m = kg/s.
    pub const DAMPING: Dim = Dim::new(1, 0, -1);
    /// Mass density, SI unit kg/m³.
    pub const DENSITY: Dim = Dim::new(1, -3, 0);
    /// Velocity, SI unit m/s.
    pub const VELOCITY: Dim = Dim::new(0, 1, -1);
    /// Acceleration, SI unit m/s².
    pub const ACCELERATION: Dim = Dim::new(0, 1, -2);
    /// Frequency, SI unit Hz = 1/s.
    pub const FREQUENCY: Dim = Dim::new(0, 0, -1);
    /// Mass per unit length, SI unit kg/m.
    pub const MASS_PER_LENGTH: Dim = Dim::new(1, -1, 0);
    /// Mass moment of inertia, SI unit kg·m².
    pub const INERTIA: Dim = Dim::new(1, 2, 0);
    /// Bending stiffness EI, SI unit N·m² = kg·m³/s².
    pub const BENDING_STIFFNESS: Dim = Dim::new(1, 3, -2);
    /// Wavenumber, SI unit 1/m (rad/m, the radian being dimensionless).
    pub const WAVENUMBER: Dim = Dim::new(0, -1, 0);
    /// Power spectral density of a profile over wavenumber, SI unit m³ = m²/(rad/m)
    /// (same dimension as [`Dim::VOLUME`]).
    pub const PSD_WAVENUMBER: Dim = Dim::new(0, 3, 0);
    /// Energy or work, SI unit J = N·m.
    pub const ENERGY: Dim = Dim::new(1, 2, -2);
    /// Power, SI unit W = J/s.
    pub const POWER: Dim = Dim::new(1, 2, -3);

    /// The dimension kg^mass · m^length · s^time.
    pub const fn new(mass: i8, length: i8, time: i8) -> Dim {
        Dim { mass, length, time }
    }

    /// Dimension of a product: exponents add.
    ///
    /// # Panics
    /// If an exponent leaves the range of `i8`.
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, o: Dim) -> Dim {
        self.checked_mul(o).expect("dimension exponent overflow")
    }

    /// Dimension of a quotient: exponents subtract.
    ///
    /// # Panics
    /// If an exponent leaves the range of `i8`.
    #[allow(clippy::should_implement_trait)]
    pub fn div(self, o: Dim) -> Dim {
        self.checked_div(o).expect("dimension exponent overflow")
    }

    /// Dimension of the `n`-th power: exponents are multiplied by `n`.
    ///
    /// # Panics
    /// If an exponent leaves the range of `i8`.
    pub fn powi(self, n: i8) -> Dim {
        self.checked_powi(n).expect("dimension exponent overflow")
    }

    /// [`Dim::mul`] returning `None` on exponent overflow.
    pub fn checked_mul(self, o: Dim) -> Option<Dim> {
        Some(Dim {
            mass: self.mass.checked_add(o.mass)?,
            length: self.length.checked_add(o.length)?,
            time: self.time.checked_add(o.time)?,
        })
    }

    /// [`Dim::div`] returning `None` on exponent overflow.
    pub fn checked_div(self, o: Dim) -> Option<Dim> {
        Some(Dim {
            mass: self.mass.checked_sub(o.mass)?,
            length: self.length.checked_sub(o.length)?,
            time: self.time.checked_sub(o.time)?,
        })
    }

    /// [`Dim::powi`] returning `None` on exponent overflow.
    pub fn checked_powi(self, n: i8) -> Option<Dim> {
        Some(Dim {
            mass: self.mass.checked_mul(n)?,
            length: self.length.checked_mul(n)?,
            time: self.time.checked_mul(n)?,
        })
    }

    /// A name an engineer reads, with the SI unit in Unicode, e.g. `"stiffness (N/m)"`,
    /// `"density (kg/m³)"`, `"length (m)"`, `"dimensionless"`.
    ///
    /// A dimension without a name is given by its SI unit alone, in the form
    /// `"kg/(m·s³)"`: base units kg, m, s in that order, products joined by `·`, powers as
    /// superscripts, negative powers after one `/` (parenthesised when there are several),
    /// e.g. `"1/s²"`, `"kg·m/s"`.
    pub fn describe(self) -> String {
        if self == Dim::NONE {
            return "dimensionless".to_string();
        }
        match named(self) {
            Some(n) => format!("{} ({})", n.name, n.pretty),
            None => self.generic_pretty(),
        }
    }

    /// The SI unit symbol in the form the case language accepts back, e.g. `"m"`, `"N/m"`,
    /// `"N*s/m"`, `"kg/m3"`, `"Pa"`, `"Hz"` (for 1/s), `"m/s2"`, `"kg*m2"`, `"N*m2"`, `"1/m"`,
    /// `"m3"`, and `""` for dimensionless.
    ///
    /// Dimensions without a conventional unit are written in kg, m and s, e.g. `"kg/m/s3"`
    /// (= kg/(m·s³) by left-to-right reading) or `"1/s2"`.
    /// For every non-dimensionless `d`, `parse_unit(&d.si_unit())` gives factor 1 and `d`.
    /// (The empty string for [`Dim::NONE`] is not a unit text; a quantity without a unit is
    /// dimensionless.)
    pub fn si_unit(self) -> String {
        if self == Dim::NONE {
            return String::new();
        }
        match named(self) {
            Some(n) => n.ascii.to_string(),
            None => self.generic_ascii(),
        }
    }

    /// The (symbol, exponent) pairs kg, m, s with nonzero exponents.
    fn parts(self) -> impl Iterator<Item = (&'static str, i8)> {
        [("kg", self.mass), ("m", self.length), ("s", self.time)]
            .into_iter()
            .filter(|&(_, e)| e != 0)
    }

    /// Generic case-language form, e.g. "kg*m2/s3", "1/m/s".
    fn generic_ascii(self) -> String {
        let pow = |s: &str, e: i8| {
            if e == 1 { s.to_string() } else { format!("{s}{e}") }
        };
        let num: Vec<String> = self.parts().filter(|&(_, e)| e > 0).map(|(s, e)| pow(s, e)).collect();
        let den: Vec<String> = self.parts().filter(|&(_, e)| e < 0).map(|(s, e)| pow(s, -e)).collect();
        let mut out = if num.is_empty() { "1".to_string() } else { num.join("*") };
        for d in den {
            out.push('/');
            out.push_str(&d);
        }
        out
    }

    /// Generic Unicode form, e.g. "kg·m²/s³", "kg/(m·s³)", "1/s²".
    fn generic_pretty(self) -> String {
        let pow = |s: &str, e: i8| {
            if e == 1 {
                s.to_string()
            } else {
                format!("{s}{}", superscript(e))
            }
        };
        let num: Vec<String> = self.parts().filter(|&(_, e)| e > 0).map(|(s, e)| pow(s, e)).collect();
        let den: Vec<String> = self.parts().filter(|&(_, e)| e < 0).map(|(s, e)| pow(s, -e)).collect();
        let num = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("·")
        };
        match den.len() {
            0 => num,
            1 => format!("{num}/{}", den[0]),
            _ => format!("{num}/({})", den.join("·")),
        }
    }
}

impl fmt::Display for Dim {
    /// Same text as [`Dim::describe`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe())
    }
}

impl std::ops::Mul for Dim {
    type Output = Dim;
    /// Same as [`Dim::mul`].
    fn mul(self, o: Dim) -> Dim {
        Dim::mul(self, o)
    }
}

impl std::ops::Div for Dim {
    type Output = Dim;
    /// Same as [`Dim::div`].
    fn div(self, o: Dim) -> Dim {
        Dim::div(self, o)
    }
}

/// A named dimension: engineer's name, Unicode unit, case-language unit.
struct Named {
    dim: Dim,
    name: &'static str,
    pretty: &'static str,
    ascii: &'static str,
}

/// Names of the dimensions an engineer meets in a case file. The first entry for a dimension wins.
const NAMED: &[Named] = &[
    Named {
        dim: Dim::LENGTH,
        name: "length",
        pretty: "m",
        ascii: "m",
    },
    Named {
        dim: Dim::AREA,
        name: "area",
        pretty: "m²",
        ascii: "m2",
    },
    Named {
        dim: Dim::VOLUME,
        name: "volume or wavenumber PSD",
        pretty: "m³",
        ascii: "m3",
    },
    Named {
        dim: Dim::SECOND_MOMENT,
        name: "second moment of area",
        pretty: "m⁴",
        ascii: "m4",
    },
    Named {
        dim: Dim::MASS,
        name: "mass",
        pretty: "kg",
        ascii: "kg",
    },
    Named {
        dim: Dim::TIME,
        name: "time",
        pretty: "s",
        ascii: "s",
    },
    Named {
        dim: Dim::FORCE,
        name: "force",
        pretty: "N",
        ascii: "N",
    },
    Named {
        dim: Dim::PRESSURE,
        name: "pressure or stress",
        pretty: "Pa",
        ascii: "Pa",
    },
    Named {
        dim: Dim::STIFFNESS,
        name: "stiffness",
        pretty: "N/m",
        ascii: "N/m",
    },
    Named {
        dim: Dim::DAMPING,
        name: "damping",
        pretty: "N·s/m",
        ascii: "N*s/m",
    },
    Named {
        dim: Dim::DENSITY,
        name: "density",
        pretty: "kg/m³",
        ascii: "kg/m3",
    },
    Named {
        dim: Dim::VELOCITY,
        name: "velocity",
        pretty: "m/s",
        ascii: "m/s",
    },
    Named {
        dim: Dim::ACCELERATION,
        name: "acceleration",
        pretty: "m/s²",
        ascii: "m/s2",
    },
    Named {
        dim: Dim::FREQUENCY,
        name: "frequency",
        pretty: "Hz",
        ascii: "Hz",
    },
    Named {
        dim: Dim::MASS_PER_LENGTH,
        name: "mass per length",
        pretty: "kg/m",
        ascii: "kg/m",
    },
    Named {
        dim: Dim::INERTIA,
        name: "mass moment of inertia",
        pretty: "kg·m²",
        ascii: "kg*m2",
    },
    Named {
        dim: Dim::BENDING_STIFFNESS,
        name: "bending stiffness",
        pretty: "N·m²",
        ascii: "N*m2",
    },
    Named {
        dim: Dim::WAVENUMBER,
        name: "wavenumber",
        pretty: "1/m",
        ascii: "1/m",
    },
    Named {
        dim: Dim::ENERGY,
        name: "energy",
        pretty: "J",
        ascii: "J",
    },
    Named {
        dim: Dim::POWER,
        name: "power",
        pretty: "W",
        ascii: "W",
    },
];

fn named(d: Dim) -> Option<&'static Named> {
    NAMED.iter().find(|n| n.dim == d)
}

/// Unicode superscript of an integer, e.g. -3 → "⁻³".
fn superscript(e: i8) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        s.push(DIGITS[c as usize - '0' as usize]);
    }
    s
}

/// Format an SI value with its SI unit for display: "12 m", "3.1e10 Pa", "0.02" (dimensionless),
/// "5.6e8 N/m".
///
/// The number is rounded to six significant digits (a value for people to read, not to
/// round-trip), then written in the shortest form: Rust's `{}` when 1e-3 <= |v| < 1e7 or v == 0,
/// otherwise scientific `{:e}`. The unit is [`Dim::si_unit`] after one space (nothing for
/// dimensionless), so the result can be pasted back into a case file.
pub fn format_si(value: f64, dim: Dim) -> String {
    let value = if value.is_finite() && value != 0.0 {
        format!("{value:.5e}").parse::<f64>().unwrap_or(value)
    } else {
        value
    };
    let a = value.abs();
    let number = if value == 0.0 || (1e-3..1e7).contains(&a) {
        format!("{value}")
    } else {
        format!("{value:e}")
    };
    let unit = dim.si_unit();
    if unit.is_empty() {
        number
    } else {
        format!("{number} {unit}")
    }
}

#[cfg(test)]
mod tests;
