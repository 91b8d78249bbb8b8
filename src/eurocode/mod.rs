//! The EN 1991-2 dynamic check's rules (shared/references.md §2): the damping lower bounds of
//! Table 6.6 and the additional damping Δζ of moving-force models on short spans (Figure 6.15),
//! the deck acceleration limits of EN 1990 A2.4.4.2.1, the frequency up to which modes count,
//! the speeds of a check, the simplified methods for simply supported spans (DER and LIR, ERRI
//! D214) in [`simplified`], and a simply supported span described by its span, mass, stiffness
//! and damping with its modal moving-force solution in [`beam`].
//!
//! Damping ratios are fractions here (0.015 for 1.5 %), like everywhere else inside hst.

pub mod beam;
pub mod fe_beam;
pub mod simplified;

// The case's data types, used by the rules below.
pub use crate::case::{DeckType, TrackType};

/// The lower bound of the critical damping ratio of EN 1991-2 Table 6.6 for a span `span` (m),
/// as a fraction: ζ = ζ₀ + c(20 − L) % below 20 m, ζ₀ from 20 m on, with (ζ₀, c) = (0.5, 0.125)
/// for steel and composite, (1.0, 0.07) for prestressed and (1.5, 0.07) for reinforced concrete.
pub fn table_6_6(deck: DeckType, span: f64) -> f64 {
    let (base, slope) = match deck {
        DeckType::SteelComposite => (0.5, 0.125),
        DeckType::PrestressedConcrete => (1.0, 0.07),
        DeckType::ReinforcedConcrete => (1.5, 0.07),
    };
    (base + slope * (20.0 - span).max(0.0)) / 100.0
}

/// The additional damping Δζ of EN 1991-2 (6.13), Figure 6.15, for moving-force models of spans
/// under 30 m (it stands in for the vehicle-bridge interaction they leave out), as a fraction;
/// zero from 30 m on:
/// Δζ = (0.0187 L − 0.00064 L²)/(1 − 0.0441 L − 0.0044 L² + 0.000255 L³) %.
pub fn additional_damping(span: f64) -> f64 {
    if !(span > 0.0) || span >= 30.0 {
        return 0.0;
    }
    let l = span;
    ((0.0187 * l - 0.00064 * l * l) / (1.0 - 0.0441 * l - 0.0044 * l * l + 0.000255 * l * l * l)).max(0.0) / 100.0
}

/// The peak deck acceleration limit of EN 1990 A2.4.4.2.1, m/s²: 3.5 on ballasted track, 5 on
/// direct fastening.
pub fn acceleration_limit(track: TrackType) -> f64 {
    match track {
        TrackType::Ballasted => 3.5,
        TrackType::DirectFastening => 5.0,
    }
}

/// The frequency up to which modes count in the dynamic analysis (EN 1991-2 §6.4.6.3, EN 1990
/// A2.4.4.2.1): the largest of 30 Hz, 1.5 f1 and f3, Hz.
pub fn counted_frequency(f1: f64, f3: f64) -> f64 {
    30.0f64.max(1.5 * f1).max(f3)
}

/// The speeds of a dynamic check, m/s: every `step` from `from` to 1.2 × `line_speed`
/// (EN 1991-2 §6.4.6.2), and `refined` steps of `step / refine` around each resonance speed
/// v = f·D/i (i = 1, 2, 3, 4, for each frequency in `frequencies` and each length in
/// `lengths`) inside that range; sorted, duplicates removed.
pub fn check_speeds(
    from: f64,
    line_speed: f64,
    step: f64,
    refine: usize,
    frequencies: &[f64],
    lengths: &[f64],
) -> Vec<f64> {
    let to = 1.2 * line_speed;
    let mut speeds = Vec::new();
    if !(step > 0.0) || !(to >= from) {
        return speeds;
    }
    let count = ((to - from) / step + 1e-9).floor() as usize;
    speeds.extend((0..=count).map(|k| from + k as f64 * step));
    if speeds.last().is_some_and(|&v| v < to - 1e-9) {
        speeds.push(to);
    }
    let fine = step / refine.max(1) as f64;
    for &f in frequencies {
        for &d in lengths {
            for i in 1..=4 {
                let v = f * d / i as f64;
                if v < from || v > to {
                    continue;
                }
                for k in -(refine as i64)..=(refine as i64) {
                    let s = v + k as f64 * fine;
                    if (from..=to).contains(&s) {
                        speeds.push(s);
                    }
                }
            }
        }
    }
    speeds.sort_by(f64::total_cmp);
    speeds.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * b.abs().max(1.0));
    speeds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_cover_the_range_and_refine_at_resonance() {
        let s = check_speeds(40.0, 100.0, 5.0, 4, &[5.0], &[18.0]);
        assert_eq!(s.first(), Some(&40.0));
        assert_eq!(s.last(), Some(&120.0));
        assert!(s.windows(2).all(|w| w[1] > w[0]));
        // v = 5 × 18 / 1 = 90 m/s, refined to 1.25 m/s steps on each side.
        for v in [87.5, 88.75, 90.0, 91.25, 92.5] {
            assert!(s.iter().any(|x| (x - v).abs() < 1e-9), "{v} missing from {s:?}");
        }
        // 45 m/s (i = 2) too; 30 m/s (i = 3) and 22.5 (i = 4) are below the range.
        assert!(s.iter().any(|x| (x - 43.75).abs() < 1e-9));
        assert!(!s.iter().any(|&x| x < 40.0));
    }

    #[test]
    fn limits_and_counted_frequency() {
        assert_eq!(acceleration_limit(TrackType::Ballasted), 3.5);
        assert_eq!(acceleration_limit(TrackType::DirectFastening), 5.0);
        assert_eq!(counted_frequency(5.0, 25.0), 30.0);
        assert_eq!(counted_frequency(25.0, 60.0), 60.0);
        assert_eq!(counted_frequency(25.0, 35.0), 37.5);
    }
}
