//! Grid lines of the structured meshes: every part of the bridge model (deck, ballast,
//! abutments) is a set of hexahedra on lines that contain the part's edges, so that parts that
//! touch share nodes; the soil's surface mesh keeps the footings' lines the same way.

/// Points from a to b, at most `h` apart, including both ends.
pub fn divide(a: f64, b: f64, h: f64) -> Vec<f64> {
    let n = ((b - a) / h - 1e-9).ceil().max(1.0) as usize;
    // The last point is b itself, not a + (b − a) with its round-off.
    (0..=n)
        .map(|i| if i == n { b } else { a + (b - a) * i as f64 / n as f64 })
        .collect()
}

/// Sorted breakpoints (duplicates within 1e-9 m merged), each gap divided to at most `h`.
pub fn grid(mut breaks: Vec<f64>, h: f64) -> Vec<f64> {
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut out = vec![breaks[0]];
    for w in breaks.windows(2) {
        out.extend(divide(w[0], w[1], h).into_iter().skip(1));
    }
    out
}

/// Index of the line at `x` (within 1e-9 m).
pub fn position(lines: &[f64], x: f64) -> Option<usize> {
    lines.iter().position(|v| (v - x).abs() < 1e-9)
}

/// Index of the line nearest to `x`.
pub fn nearest(lines: &[f64], x: f64) -> usize {
    let mut best = 0;
    for (i, v) in lines.iter().enumerate() {
        if (v - x).abs() < (lines[best] - x).abs() {
            best = i;
        }
    }
    best
}

/// Adds `x` to `breaks` unless a breakpoint is already within `snap` of it.
pub fn add_soft(breaks: &mut Vec<f64>, x: f64, snap: f64) {
    if breaks.iter().all(|b| (b - x).abs() > snap) {
        breaks.push(x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_keep_breakpoints_and_sizes() {
        let g = grid(vec![0.0, 1.0, 0.3, 0.3], 0.25);
        assert!(g.contains(&0.3));
        assert!(g.windows(2).all(|w| w[1] > w[0] && w[1] - w[0] <= 0.25 + 1e-12));
        assert_eq!(g.first(), Some(&0.0));
        assert_eq!(g.last(), Some(&1.0));
        // A gap equal to h up to round-off is one element, not two.
        assert_eq!(divide(0.0, 0.6, 0.6 * (1.0 - 1e-12)).len(), 2);
    }

    #[test]
    fn soft_breaks_snap() {
        let mut b = vec![0.0, 1.0];
        add_soft(&mut b, 0.98, 0.05);
        add_soft(&mut b, 0.5, 0.05);
        assert_eq!(b, vec![0.0, 1.0, 0.5]);
        assert_eq!(nearest(&[0.0, 0.4, 1.0], 0.3), 1);
        assert_eq!(position(&[0.0, 0.4], 0.4), Some(1));
    }
}
