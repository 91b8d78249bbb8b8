//! The unit parser: a unit text to its factor to SI and its dimension ([`parse_unit`]), and the
//! errors it reports.

use std::fmt;

use super::Dim;
use super::table::{lookup, suggest};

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
