//! The unit table: the base symbols with their value in SI, the SI prefixes, the symbols and
//! prefixes listed for the documentation, and the suggestions for a symbol that is not a unit
//! (aliases, units written out by name, glued units, case mistakes, near misses).

use super::Dim;

/// A base unit symbol: value in SI = 10^dec · other.
pub(super) struct Base {
    symbol: &'static str,
    dec: i32,
    other: f64,
    dim: Dim,
    prefixable: bool,
}

pub(super) const BASES: &[Base] = &[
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
pub(super) const PREFIXES: &[(&str, i32)] = &[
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
pub(super) const COMMON: &[&str] = &[
    "kg", "mm", "cm", "km", "kN", "MN", "kPa", "MPa", "GPa", "hPa", "ms", "kHz", "MHz", "mrad", "kJ", "MJ", "kW", "MW",
    "mg", "um", "µm", "nm", "us", "ns", "GN",
];

/// Frequent non-SI spellings and what to write instead.
pub(super) const ALIASES: &[(&str, &str)] = &[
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
pub(super) fn lookup(symbol: &str) -> Option<(i32, f64, Dim)> {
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
pub(super) fn levenshtein(a: &str, b: &str) -> usize {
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
pub(super) fn suggest(symbol: &str) -> Option<String> {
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
