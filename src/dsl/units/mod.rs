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

/// A parsed unit: value_in_SI = number * factor.
///
/// Example: `kN*s/m` is `Unit { factor: 1000.0, dim: Dim::DAMPING }`, so `50.4 kN*s/m` is
/// 50 400 N·s/m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// Multiply a number written in this unit by `factor` to get its SI value.
    pub factor: f64,
    /// Dimension of the unit (its SI unit is `dim.si_unit()`).
    pub dim: Dim,
}

/// Why a unit text could not be parsed. Offsets are byte positions inside the unit text.
#[derive(Clone, Debug, PartialEq)]
pub enum UnitError {
    /// A symbol that is not a unit; offset/len are byte positions inside the unit text.
    ///
    /// `symbol` is the whole term as written (symbol plus any exponent, e.g. `"M3"`), and
    /// `offset`/`len` cover that term. `suggestion`, when present, is a replacement for the
    /// whole term (e.g. `"m3"`, `"GPa"`, `"N*s"`).
    UnknownSymbol {
        /// The unknown term as written, including any exponent (e.g. `"M3"`).
        symbol: String,
        /// Byte offset of the term in the unit text.
        offset: usize,
        /// Byte length of the term.
        len: usize,
        /// A replacement for the whole term, if a plausible one exists.
        suggestion: Option<String>,
    },
    /// Malformed text (e.g. "m//s", "m^", "*m", trailing operator); offset/len locate it.
    Malformed {
        /// What is wrong, in words (e.g. "expected an exponent after `^`").
        message: String,
        /// Byte offset of the offending text in the unit text.
        offset: usize,
        /// Byte length of the offending text (0 for an empty unit text).
        len: usize,
    },
    /// A well-formed unit whose factor to SI is beyond the range of `f64` (prefixes multiply:
    /// `Tm/pm` is 1e24, thirteen of them overflow); the whole text is at fault.
    FactorOutOfRange,
}

impl fmt::Display for UnitError {
    /// `unknown unit `GPA`; did you mean `GPa`?` or the message of a malformed unit.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::UnknownSymbol { symbol, suggestion, .. } => {
                write!(f, "unknown unit `{symbol}`")?;
                if let Some(s) = suggestion {
                    write!(f, "; did you mean `{s}`?")?;
                }
                Ok(())
            }
            UnitError::Malformed { message, .. } => f.write_str(message),
            UnitError::FactorOutOfRange => {
                f.write_str("the unit's factor to SI is beyond the range of numbers (about 1e-308 to 1e308)")
            }
        }
    }
}

impl std::error::Error for UnitError {}

/// A base unit symbol: value in SI = 10^dec · other.
struct Base {
    symbol: &'static str,
    dec: i32,
    other: f64,
    dim: Dim,
    prefixable: bool,
}

const BASES: &[Base] = &[
    Base {
        symbol: "m",
        dec: 0,
        other: 1.0,
        dim: Dim::LENGTH,
        prefixable: true,
    },
    Base {
        symbol: "g",
        dec: -3,
        other: 1.0,
        dim: Dim::MASS,
        prefixable: true,
    },
    Base {
        symbol: "s",
        dec: 0,
        other: 1.0,
        dim: Dim::TIME,
        prefixable: true,
    },
    Base {
        symbol: "N",
        dec: 0,
        other: 1.0,
        dim: Dim::FORCE,
        prefixable: true,
    },
    Base {
        symbol: "Pa",
        dec: 0,
        other: 1.0,
        dim: Dim::PRESSURE,
        prefixable: true,
    },
    Base {
        symbol: "Hz",
        dec: 0,
        other: 1.0,
        dim: Dim::FREQUENCY,
        prefixable: true,
    },
    Base {
        symbol: "rad",
        dec: 0,
        other: 1.0,
        dim: Dim::NONE,
        prefixable: true,
    },
    Base {
        symbol: "deg",
        dec: 0,
        other: std::f64::consts::PI / 180.0,
        dim: Dim::NONE,
        prefixable: false,
    },
    Base {
        symbol: "J",
        dec: 0,
        other: 1.0,
        dim: Dim::ENERGY,
        prefixable: true,
    },
    Base {
        symbol: "W",
        dec: 0,
        other: 1.0,
        dim: Dim::POWER,
        prefixable: true,
    },
    Base {
        symbol: "h",
        dec: 0,
        other: 3600.0,
        dim: Dim::TIME,
        prefixable: false,
    },
    Base {
        symbol: "min",
        dec: 0,
        other: 60.0,
        dim: Dim::TIME,
        prefixable: false,
    },
    Base {
        symbol: "t",
        dec: 3,
        other: 1.0,
        dim: Dim::MASS,
        prefixable: false,
    },
];

/// SI prefixes accepted before a prefixable base symbol: (prefix, power of ten).
/// Must list the same prefixes as [`prefixes`].
const PREFIXES: &[(&str, i32)] = &[
    ("T", 12),
    ("G", 9),
    ("M", 6),
    ("k", 3),
    ("h", 2),
    ("c", -2),
    ("m", -3),
    ("u", -6),
    ("µ", -6),
    ("μ", -6),
    ("n", -9),
    ("p", -12),
];

/// The accepted symbols for the documentation.
const SYMBOLS: &[(&str, &str)] = &[
    ("m", "metre (length)"),
    ("g", "gram = 1e-3 kg (mass; kg = kilogram)"),
    ("s", "second (time)"),
    ("N", "newton = kg*m/s2 (force)"),
    ("Pa", "pascal = N/m2 (pressure, stress, modulus)"),
    ("Hz", "hertz = 1/s (frequency)"),
    ("rad", "radian (angle, dimensionless)"),
    ("deg", "degree = pi/180 rad (angle, dimensionless)"),
    ("J", "joule = N*m (energy)"),
    ("W", "watt = J/s (power)"),
    ("h", "hour = 3600 s (time)"),
    ("min", "minute = 60 s (time)"),
    ("t", "tonne = 1000 kg (mass)"),
    ("%", "percent = 0.01 (dimensionless)"),
];

/// The list of accepted unit symbols (for docs), as (symbol, meaning) pairs.
///
/// These are the base symbols; SI prefixes from [`prefixes`] may stand before `m`, `g`, `s`,
/// `N`, `Pa`, `Hz`, `rad`, `J` and `W` (e.g. `kN`, `MPa`, `mm`, `ms`, `kg`).
pub fn symbols() -> &'static [(&'static str, &'static str)] {
    SYMBOLS
}

/// The accepted SI prefixes (for docs), as (prefix, meaning) pairs, e.g. `("k", "kilo, 1e3")`.
pub fn prefixes() -> &'static [(&'static str, &'static str)] {
    const P: &[(&str, &str)] = &[
        ("T", "tera, 1e12"),
        ("G", "giga, 1e9"),
        ("M", "mega, 1e6"),
        ("k", "kilo, 1e3"),
        ("h", "hecto, 1e2 (only before a unit, e.g. hPa; bare h is the hour)"),
        ("c", "centi, 1e-2"),
        ("m", "milli, 1e-3"),
        ("u", "micro, 1e-6"),
        ("µ", "micro, 1e-6 (micro sign U+00B5)"),
        ("μ", "micro, 1e-6 (Greek mu U+03BC)"),
        ("n", "nano, 1e-9"),
        ("p", "pico, 1e-12"),
    ];
    P
}

/// Common symbols offered as suggestions (besides the base symbols), most common first.
const COMMON: &[&str] = &[
    "kg", "mm", "cm", "km", "kN", "MN", "kPa", "MPa", "GPa", "hPa", "ms", "kHz", "MHz", "mrad", "kJ", "MJ", "kW", "MW",
    "mg", "um", "µm", "nm", "us", "ns", "GN",
];

/// Frequent non-SI spellings and what to write instead.
const ALIASES: &[(&str, &str)] = &[
    ("sec", "s"),
    ("secs", "s"),
    ("hr", "h"),
    ("hrs", "h"),
    ("mins", "min"),
    ("ton", "t"),
    ("tonne", "t"),
    ("tonnes", "t"),
    ("degree", "deg"),
    ("degrees", "deg"),
    ("kph", "km/h"),
    ("kmh", "km/h"),
    ("kmph", "km/h"),
    ("Kg", "kg"),
    ("KG", "kg"),
];

/// Units written out by name (lower case, singular), and their symbols.
const NAMES: &[(&str, &str)] = &[
    ("metre", "m"),
    ("meter", "m"),
    ("gram", "g"),
    ("gramme", "g"),
    ("second", "s"),
    ("newton", "N"),
    ("pascal", "Pa"),
    ("hertz", "Hz"),
    ("radian", "rad"),
    ("joule", "J"),
    ("watt", "W"),
    ("hour", "h"),
    ("minute", "min"),
    ("percent", "%"),
];

/// SI prefixes written out by name, and their symbols.
const PREFIX_NAMES: &[(&str, &str)] = &[
    ("tera", "T"),
    ("giga", "G"),
    ("mega", "M"),
    ("kilo", "k"),
    ("hecto", "h"),
    ("centi", "c"),
    ("milli", "m"),
    ("micro", "u"),
    ("nano", "n"),
    ("pico", "p"),
];

/// The symbol of a unit written out by name, with or without a prefix written out or as a
/// symbol, singular or plural: `pascal` → `Pa`, `GPascal` → `GPa`, `kilonewtons` → `kN`.
fn spelt_out(word: &str) -> Option<String> {
    let lower = word.to_lowercase();
    let name_symbol = |w: &str| {
        let singular = w.strip_suffix('s').filter(|s| !s.is_empty());
        NAMES
            .iter()
            .find(|(n, _)| *n == w || Some(*n) == singular)
            .map(|(_, s)| *s)
    };
    if let Some(s) = name_symbol(&lower) {
        return Some(s.to_string());
    }
    // A prefix by name (`kilo…`) or by symbol (`G…`, case as written).
    let by_name = PREFIX_NAMES
        .iter()
        .filter_map(|(n, p)| Some((*p, lower.strip_prefix(n)?.to_string())));
    let by_symbol = PREFIXES
        .iter()
        .filter_map(|(p, _)| Some((*p, word.strip_prefix(p)?.to_lowercase())));
    by_name.chain(by_symbol).find_map(|(p, rest)| {
        let candidate = format!("{p}{}", name_symbol(&rest)?);
        lookup(&candidate).map(|_| candidate)
    })
}

/// Value in SI of a symbol: (power of ten, other factor, dimension).
fn lookup(symbol: &str) -> Option<(i32, f64, Dim)> {
    if let Some(b) = BASES.iter().find(|b| b.symbol == symbol) {
        return Some((b.dec, b.other, b.dim));
    }
    for &(p, pdec) in PREFIXES {
        if let Some(rest) = symbol.strip_prefix(p)
            && let Some(b) = BASES.iter().find(|b| b.prefixable && b.symbol == rest)
        {
            return Some((pdec + b.dec, b.other, b.dim));
        }
    }
    None
}

/// Levenshtein edit distance (insertions, deletions, substitutions) between two strings,
/// counted in chars.
fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// A replacement for an unknown symbol (without its exponent), if one is plausible:
/// a known alias (`sec` → `s`), two glued units (`Ns` → `N*s`, `kgm` → `kg*m`), a case
/// mistake (`KN` → `kN`, `gpa` → `GPa`), or the closest symbol within a small edit distance
/// (0 edits for one letter, 1 for two or three letters, 2 for longer symbols).
fn suggest(symbol: &str) -> Option<String> {
    // No unit is written with this many letters (`kilonewtons` has 11): a longer word is no
    // slip, and the searches below cost its length times the symbols'.
    if symbol.len() > 32 {
        return None;
    }
    if let Some(&(_, to)) = ALIASES.iter().find(|(from, _)| *from == symbol) {
        return Some(to.to_string());
    }
    if let Some(s) = spelt_out(symbol) {
        return Some(s);
    }
    // Two known units written without `*`.
    for (i, _) in symbol.char_indices().skip(1) {
        let (a, b) = symbol.split_at(i);
        if lookup(a).is_some() && lookup(b).is_some() {
            return Some(format!("{a}*{b}"));
        }
    }
    let candidates = || BASES.iter().map(|b| b.symbol).chain(COMMON.iter().copied());
    let lower = symbol.to_lowercase();
    let best =
        |it: &mut dyn Iterator<Item = &'static str>| it.map(|c| (levenshtein(symbol, c), c)).min_by_key(|&(d, _)| d);
    if let Some((_, c)) = best(&mut candidates().filter(|c| c.to_lowercase() == lower)) {
        return Some(c.to_string());
    }
    let n = symbol.chars().count();
    let limit = match n {
        0 | 1 => 0,
        2 | 3 => 1,
        _ => 2,
    };
    match best(&mut candidates()) {
        Some((d, c)) if d <= limit => Some(c.to_string()),
        _ => None,
    }
}

fn malformed(message: impl Into<String>, offset: usize, len: usize) -> UnitError {
    UnitError::Malformed {
        message: message.into(),
        offset,
        len,
    }
}

/// Value of a Unicode superscript digit.
fn superscript_digit(c: char) -> Option<u32> {
    match c {
        '⁰' => Some(0),
        '¹' => Some(1),
        '²' => Some(2),
        '³' => Some(3),
        '⁴'..='⁹' => Some(c as u32 - '⁴' as u32 + 4),
        _ => None,
    }
}

/// Accumulated unit: SI value = 10^dec · other.
struct Acc {
    dec: i32,
    other: f64,
    dim: Dim,
}

/// Parse a unit expression.
///
/// Returns the factor to SI and the dimension: `parse_unit("kN*s/m")` is
/// `Unit { factor: 1e3, dim: Dim::DAMPING }`, `parse_unit("km/h")` has factor 1/3.6 and
/// dimension velocity, `parse_unit("%")` factor 0.01, dimensionless.
///
/// See the module documentation for the grammar. `*` and `/` apply strictly left to right:
/// `a/b*c` = a·c/b; write `a/b/c` for a/(b·c). Powers of ten (prefixes, gram, tonne) are
/// accumulated as an integer exponent, so purely decimal units such as `mm3` or `kg` have
/// correctly rounded factors (1e-9, exactly 1).
///
/// # Errors
/// [`UnitError::UnknownSymbol`] for a symbol that is not a unit (with a suggestion where one is
/// plausible), [`UnitError::Malformed`] for empty text, a missing term (`*m`, `m*`, `m//s`), a
/// bad exponent (`m^`, `m0`, `m10`) or a stray character. Offsets are bytes into `text`.
pub fn parse_unit(text: &str) -> Result<Unit, UnitError> {
    if text.is_empty() {
        return Err(malformed("empty unit", 0, 0));
    }
    let bytes = text.as_bytes();
    let mut acc = Acc {
        dec: 0,
        other: 1.0,
        dim: Dim::NONE,
    };
    let mut pos = 0;
    let mut sign: i32 = 1;
    if text.starts_with("1/") {
        pos = 2;
        sign = -1;
    } else if bytes[0].is_ascii_digit() || bytes[0] == b'.' {
        let n = text.bytes().take_while(|b| b.is_ascii_digit() || *b == b'.').count();
        return Err(malformed(
            "a unit cannot start with a number (only `1/` is allowed, e.g. `1/s`)",
            0,
            n,
        ));
    }
    loop {
        // A term must start at `pos`.
        let Some(c) = text[pos..].chars().next() else {
            return Err(malformed(
                format!("expected a unit after `{}`", &text[pos - 1..pos]),
                pos - 1,
                1,
            ));
        };
        let end = parse_term(text, pos, c, sign, &mut acc)?;
        pos = end;
        let Some(c) = text[pos..].chars().next() else {
            break;
        };
        match c {
            '*' => sign = 1,
            '/' => sign = -1,
            c if c.is_alphabetic() => {
                let n: usize = text[pos..]
                    .chars()
                    .take_while(|c| c.is_alphabetic())
                    .map(char::len_utf8)
                    .sum();
                return Err(malformed(
                    format!(
                        "`{}` follows an exponent; join units with `*` or `/`",
                        &text[pos..pos + n]
                    ),
                    pos,
                    n,
                ));
            }
            c => {
                return Err(malformed(
                    format!("unexpected `{c}` in unit; join units with `*` or `/`, without spaces"),
                    pos,
                    c.len_utf8(),
                ));
            }
        }
        pos += 1;
    }
    let factor = acc.other * format!("1e{}", acc.dec).parse::<f64>().unwrap_or(f64::NAN);
    // Prefixes multiply: `Tm/pm*Tm/pm…` is 1e24 a pair and soon beyond any f64.
    if !factor.is_finite() || factor == 0.0 {
        return Err(UnitError::FactorOutOfRange);
    }
    Ok(Unit { factor, dim: acc.dim })
}

/// Parse one term starting at `start` (whose first char is `c`), fold it into `acc` with the
/// sign of the preceding operator, and return the byte position after it.
fn parse_term(text: &str, start: usize, c: char, sign: i32, acc: &mut Acc) -> Result<usize, UnitError> {
    if c == '%' {
        let end = start + 1;
        if let Some(n) = text[end..].chars().next()
            && (n == '^' || n == '-' || n == '⁻' || n.is_ascii_digit() || superscript_digit(n).is_some())
        {
            return Err(malformed("`%` takes no exponent", end, n.len_utf8()));
        }
        acc.dec = acc.dec.saturating_sub(2 * sign);
        return Ok(end);
    }
    if !c.is_alphabetic() {
        let what = match c {
            '*' | '/' => format!("expected a unit before `{c}`"),
            _ => format!("expected a unit symbol, found `{c}`"),
        };
        return Err(malformed(what, start, c.len_utf8()));
    }
    let sym_len: usize = text[start..]
        .chars()
        .take_while(|c| c.is_alphabetic())
        .map(char::len_utf8)
        .sum();
    let sym_end = start + sym_len;
    let symbol = &text[start..sym_end];
    let (exp, end) = parse_exponent(text, sym_end)?;
    let Some((dec, other, dim)) = lookup(symbol) else {
        let exp_text = &text[sym_end..end];
        return Err(UnitError::UnknownSymbol {
            symbol: text[start..end].to_string(),
            offset: start,
            len: end - start,
            suggestion: suggest(symbol).map(|s| format!("{s}{exp_text}")),
        });
    };
    let e = sign * exp;
    let too_big = || malformed("dimension exponent too large", start, end - start);
    let term_dim = dim.checked_powi(e as i8).ok_or_else(too_big)?;
    acc.dim = acc.dim.checked_mul(term_dim).ok_or_else(too_big)?;
    acc.dec = acc.dec.saturating_add(dec * e);
    acc.other *= other.powi(e);
    Ok(end)
}

/// Parse an optional exponent at `pos`; returns (exponent, end). No exponent gives (1, pos).
fn parse_exponent(text: &str, pos: usize) -> Result<(i32, usize), UnitError> {
    let rest = &text[pos..];
    let mut i = pos;
    let mut negative = false;
    let digits: String;
    if rest.starts_with(['^', '-']) {
        let caret = rest.starts_with('^');
        if caret {
            i += 1;
        }
        if text[i..].starts_with('-') {
            negative = true;
            i += 1;
        }
        let n = text[i..].bytes().take_while(u8::is_ascii_digit).count();
        if n == 0 {
            let what = if negative {
                "expected exponent digits after `-`"
            } else {
                "expected an exponent after `^`"
            };
            return Err(malformed(what, pos, i - pos));
        }
        digits = text[i..i + n].to_string();
        i += n;
    } else if rest.starts_with(|c: char| c.is_ascii_digit()) {
        let n = rest.bytes().take_while(u8::is_ascii_digit).count();
        digits = rest[..n].to_string();
        i += n;
    } else if rest.starts_with(|c: char| c == '⁻' || superscript_digit(c).is_some()) {
        if rest.starts_with('⁻') {
            negative = true;
            i += '⁻'.len_utf8();
        }
        let mut d = String::new();
        for ch in text[i..].chars() {
            match superscript_digit(ch) {
                Some(v) => {
                    d.push(char::from_digit(v, 10).unwrap_or('0'));
                    i += ch.len_utf8();
                }
                None => break,
            }
        }
        if d.is_empty() {
            return Err(malformed("expected exponent digits after `⁻`", pos, i - pos));
        }
        digits = d;
    } else {
        return Ok((1, pos));
    }
    let value: i32 = digits.parse().unwrap_or(i32::MAX);
    if value == 0 {
        return Err(malformed("exponent must not be zero", pos, i - pos));
    }
    if value > 9 {
        return Err(malformed("exponent must be between -9 and 9", pos, i - pos));
    }
    Ok((if negative { -value } else { value }, i))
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
