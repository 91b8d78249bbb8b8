//! The axes of a plot: ranges, 1-2-5 and decade ticks, tick labels, and the fixed number
//! formatting of every coordinate and label written.

use std::fmt::Write;

use super::{CHAR_WIDTH, TICK_FONT, VALUE_LIMIT, escape, valid};

/// A tick label: plain text, or `mantissa`·10^`exponent` with the exponent raised.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Label {
    Text(String),
    Power { mantissa: u32, exponent: i32 },
}

impl Label {
    /// Estimated width at a font size, px.
    pub(super) fn width(&self, font: f64) -> f64 {
        let characters = match self {
            Label::Text(text) => text.chars().count() as f64,
            Label::Power { mantissa, exponent } => {
                let base = if *mantissa == 1 { 2.0 } else { 4.0 };
                base + 0.75 * exponent.to_string().len() as f64
            }
        };
        characters * CHAR_WIDTH * font
    }

    pub(super) fn write(&self, svg: &mut String, font: f64) {
        match self {
            Label::Text(text) => svg.push_str(&escape(text)),
            Label::Power { mantissa, exponent } => {
                if *mantissa != 1 {
                    let _ = write!(svg, "{mantissa}×");
                }
                let _ = write!(
                    svg,
                    r#"10<tspan dy="{}" font-size="{}">{exponent}</tspan>"#,
                    fixed(-0.4 * font, 1),
                    fixed(0.75 * font, 1)
                );
            }
        }
    }
}

/// An axis in axis coordinates (the value, or its log10 on a log axis): the range shown and the
/// ticks, labelled ones with grid lines and minor ones with fainter grid lines.
#[derive(Clone, Debug)]
pub(super) struct Axis {
    pub(super) log: bool,
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) ticks: Vec<(f64, Label)>,
    pub(super) minor: Vec<f64>,
}

impl Axis {
    /// An axis over `fixed`, or else over the data `extent` rounded out to whole ticks, with about
    /// `target` labelled ticks.
    pub(super) fn new(extent: Option<(f64, f64)>, fixed: Option<(f64, f64)>, log: bool, target: usize) -> Axis {
        if log {
            Self::logarithmic(extent, fixed, target)
        } else {
            Self::linear(extent, fixed, target)
        }
    }

    fn linear(extent: Option<(f64, f64)>, fixed: Option<(f64, f64)>, target: usize) -> Axis {
        let clamp = |(lo, hi): (f64, f64)| (lo.clamp(-VALUE_LIMIT, VALUE_LIMIT), hi.clamp(-VALUE_LIMIT, VALUE_LIMIT));
        let (lo, hi) = match fixed.map(clamp) {
            Some((lo, hi)) if lo < hi => (lo, hi),
            _ => widened(clamp(extent.unwrap_or((0.0, 1.0)))),
        };
        let ticks_between = |lo: f64, hi: f64, fixed: bool| -> Option<Axis> {
            let step = nice_step((hi - lo) / target.max(1) as f64)?;
            let magnitude = lo.abs().max(hi.abs());
            if step < magnitude * 1e-12 {
                return None;
            }
            let (first, last) = if fixed {
                ((lo / step - 1e-9).ceil(), (hi / step + 1e-9).floor())
            } else {
                ((lo / step + 1e-9).floor(), (hi / step - 1e-9).ceil())
            };
            if !(last >= first && last - first <= 1000.0) {
                return None;
            }
            let values: Vec<f64> = (0..=(last - first) as usize)
                .map(|k| {
                    let value = (first + k as f64) * step;
                    if value.abs() < step * 1e-9 { 0.0 } else { value }
                })
                .collect();
            let (lo, hi) = if fixed { (lo, hi) } else { (first * step, last * step) };
            let labels = linear_labels(&values, step);
            (lo.is_finite() && hi.is_finite() && lo < hi).then(|| Axis {
                log: false,
                lo,
                hi,
                ticks: values.into_iter().zip(labels).collect(),
                minor: Vec::new(),
            })
        };
        ticks_between(lo, hi, fixed.is_some()).unwrap_or_else(|| Axis::ends_only(lo, hi))
    }

    fn logarithmic(extent: Option<(f64, f64)>, fixed: Option<(f64, f64)>, target: usize) -> Axis {
        let (lo, hi) = match fixed {
            Some((lo, hi)) => (lo.log10().max(-320.0), hi.log10().min(308.0)),
            None => {
                let (lo, hi) = extent.unwrap_or((1.0, 10.0));
                let lo = (lo.log10() + 1e-9).floor().clamp(-320.0, 307.0);
                let hi = (hi.log10() - 1e-9).ceil().clamp(lo + 1.0, 308.0);
                (lo, hi)
            }
        };
        if !(lo < hi) {
            return Axis::ends_only(0.0, 1.0);
        }
        let within = |t: f64| t >= lo - 1e-9 && t <= hi + 1e-9;
        let (first_decade, last_decade) = (lo.floor() as i32, hi.ceil() as i32);
        let at = |mantissas: &[u32], every: i32| -> Vec<(f64, u32, i32)> {
            let mut ticks = Vec::new();
            for exponent in first_decade..=last_decade {
                if exponent.rem_euclid(every) != 0 {
                    continue;
                }
                for &mantissa in mantissas {
                    let t = exponent as f64 + (mantissa as f64).log10();
                    if within(t) {
                        ticks.push((t, mantissa, exponent));
                    }
                }
            }
            ticks
        };
        let span = hi - lo;
        let all: Vec<u32> = (1..=9).collect();
        let enough = |count: usize| (2..=target + 2).contains(&count);
        let (labelled, minor) = if span < 1.0 + 1e-9 && enough(at(&all, 1).len()) {
            (at(&all, 1), Vec::new())
        } else if span <= 3.0 && enough(at(&[1, 2, 5], 1).len()) {
            (at(&[1, 2, 5], 1), at(&[3, 4, 6, 7, 8, 9], 1))
        } else if let Some(every) = [1, 2, 5, 10, 20, 50, 100, 200, 500]
            .into_iter()
            .find(|&every| at(&[1], every).len() <= target + 2)
            .filter(|&every| at(&[1], every).len() >= 2)
        {
            let minor = if every == 1 && span <= 6.0 {
                at(&[2, 3, 4, 5, 6, 7, 8, 9], 1)
            } else if every > 1 && span <= 100.0 {
                at(&[1], 1)
                    .into_iter()
                    .filter(|&(_, _, e)| e.rem_euclid(every) != 0)
                    .collect()
            } else {
                Vec::new()
            };
            (at(&[1], every), minor)
        } else {
            // Less than a decade between awkward ends (2.1 to 2.9, say): plain 1-2-5 ticks.
            let linear = Axis::linear(None, Some((10f64.powf(lo), 10f64.powf(hi))), target);
            let ticks: Vec<(f64, Label)> = linear
                .ticks
                .into_iter()
                .filter(|(value, _)| *value > 0.0)
                .map(|(value, label)| (value.log10(), label))
                .collect();
            return Axis {
                log: true,
                lo,
                hi,
                ticks,
                minor: Vec::new(),
            };
        };
        let label = |mantissa: u32, exponent: i32| {
            if (-3..=4).contains(&exponent) {
                let decimals = (-exponent).max(0) as usize;
                Label::Text(format!("{:.*}", decimals, mantissa as f64 * 10f64.powi(exponent)))
            } else {
                Label::Power { mantissa, exponent }
            }
        };
        Axis {
            log: true,
            lo,
            hi,
            ticks: labelled.into_iter().map(|(t, m, e)| (t, label(m, e))).collect(),
            minor: minor.into_iter().map(|(t, _, _)| t).collect(),
        }
    }

    /// An axis over [lo, hi] with only its ends labelled: the fallback where no 1-2-5 step works
    /// (a span below 10⁻¹² of the values, say).
    fn ends_only(lo: f64, hi: f64) -> Axis {
        let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo < hi {
            (lo, hi)
        } else {
            (0.0, 1.0)
        };
        Axis {
            log: false,
            lo,
            hi,
            ticks: vec![(lo, Label::Text(general(lo))), (hi, Label::Text(general(hi)))],
            minor: Vec::new(),
        }
    }

    /// The axis coordinate of a value, if it can be placed.
    fn coordinate(&self, value: f64) -> Option<f64> {
        valid(value, self.log).then(|| if self.log { value.log10() } else { value })
    }

    /// Where a value lies along the axis: 0 at `lo`, 1 at `hi`.
    pub(super) fn fraction(&self, value: f64) -> Option<f64> {
        self.coordinate(value).map(|t| self.fraction_of_coordinate(t))
    }

    pub(super) fn fraction_of_coordinate(&self, t: f64) -> f64 {
        // Halving first keeps the differences finite for values near f64::MAX.
        (t / 2.0 - self.lo / 2.0) / (self.hi / 2.0 - self.lo / 2.0)
    }

    /// Whether the tick labels, centred under their ticks along `length` px, leave a gap.
    pub(super) fn labels_fit(&self, length: f64) -> bool {
        self.ticks.windows(2).all(|pair| {
            let gap = (self.fraction_of_coordinate(pair[1].0) - self.fraction_of_coordinate(pair[0].0)) * length;
            gap >= (pair[0].1.width(TICK_FONT) + pair[1].1.width(TICK_FONT)) / 2.0 + 8.0
        })
    }
}

/// A range of nonzero width around [lo, hi]: a single value v gets v ± 10 % (±1 for zero).
fn widened((lo, hi): (f64, f64)) -> (f64, f64) {
    let magnitude = lo.abs().max(hi.abs());
    if hi - lo > magnitude * 1e-9 {
        (lo, hi)
    } else if magnitude == 0.0 {
        (-1.0, 1.0)
    } else {
        let centre = lo / 2.0 + hi / 2.0;
        (centre - 0.1 * magnitude, centre + 0.1 * magnitude)
    }
}

/// The smallest 1, 2 or 5 × 10ⁿ at least `raw`.
fn nice_step(raw: f64) -> Option<f64> {
    if !(raw > 0.0 && raw.is_finite()) {
        return None;
    }
    let exponent = (raw.log10().floor() as i32).clamp(-320, 307);
    let power = 10f64.powi(exponent);
    let fraction = raw / power;
    let nice = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|&nice| fraction <= nice * (1.0 + 1e-9))
        .unwrap_or(10.0);
    let step = nice * power;
    (step > 0.0 && step.is_finite()).then_some(step)
}

/// Labels of ticks `step` apart, all with the same number of decimals; with an exponent where
/// the values are large (≥ 10⁶) or small (< 10⁻³).
fn linear_labels(values: &[f64], step: f64) -> Vec<Label> {
    let largest = values.iter().map(|value| value.abs()).fold(0.0, f64::max);
    let step_exponent = (step.log10() + 1e-9).floor() as i32;
    let plain = largest == 0.0 || ((1e-3..1e6).contains(&largest) && step_exponent >= -9);
    values
        .iter()
        .map(|&value| {
            let text = if value == 0.0 {
                "0".to_string()
            } else if plain {
                format!("{:.*}", (-step_exponent).max(0) as usize, value)
            } else {
                let digits = (largest.log10().floor() as i32 - step_exponent).clamp(0, 16) as usize;
                trim_exponent(&format!("{value:.digits$e}"))
            };
            Label::Text(text)
        })
        .collect()
}

/// `1.50e-5` → `1.5e-5`, `2.0e6` → `2e6`.
fn trim_exponent(text: &str) -> String {
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
        }
        _ => text.to_string(),
    }
}

/// A value to four significant digits, plain between 10⁻³ and 10⁶, otherwise with an exponent.
pub(crate) fn general(value: f64) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    if value == 0.0 {
        return "0".to_string();
    }
    let exponent = value.abs().log10().floor() as i32;
    if (-3..6).contains(&exponent) {
        let text = format!("{:.*}", (3 - exponent).max(0) as usize, value);
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        trim_exponent(&format!("{value:.3e}"))
    }
}

/// A number with at most `decimals` decimals, trailing zeros dropped.
pub(crate) fn fixed(value: f64, decimals: usize) -> String {
    let mut text = format!("{value:.decimals$}");
    if text.contains('.') {
        let trimmed = text.trim_end_matches('0').trim_end_matches('.').len();
        text.truncate(trimmed);
    }
    if text == "-0" { "0".to_string() } else { text }
}
