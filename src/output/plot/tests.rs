use super::axis::{Axis, Label};
use super::*;
use crate::output::svg::xml::{Element, parse};

fn number(element: &Element, name: &str) -> f64 {
    element.attribute(name).unwrap().parse().unwrap()
}

/// The plot area read back from the frame.
fn frame(svg: &Element) -> Area {
    let rect = svg
        .descendants("rect")
        .into_iter()
        .find(|r| r.attribute("class") == Some("frame"))
        .unwrap();
    let (left, top) = (number(rect, "x"), number(rect, "y"));
    Area {
        left,
        top,
        right: left + number(rect, "width"),
        bottom: top + number(rect, "height"),
    }
}

fn texts<'a>(svg: &'a Element, class: &str) -> Vec<&'a Element> {
    svg.descendants("text")
        .into_iter()
        .filter(|t| t.attribute("class") == Some(class))
        .collect()
}

fn polyline_points(svg: &Element) -> Vec<Vec<(f64, f64)>> {
    svg.descendants("polyline")
        .iter()
        .map(|line| {
            line.attribute("points")
                .unwrap()
                .split(' ')
                .map(|pair| {
                    let (x, y) = pair.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// Is `step` 1, 2 or 5 times a power of ten (to round-off)?
fn is_nice(step: f64) -> bool {
    let mantissa = step / 10f64.powf(step.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().any(|nice| (mantissa - nice).abs() < 1e-6)
}

#[test]
fn polyline_points_map_to_the_pixels_of_the_axis_ranges() {
    let mut plot = Plot::new("deck midspan", "time (s)", "displacement (mm)");
    plot.series
        .push(Series::line("w", vec![0.0, 1.0, 2.0, 4.0], vec![-1.0, 1.0, 0.0, 0.5]));
    plot.x_range = Some((0.0, 4.0));
    plot.y_range = Some((-1.0, 1.0));
    let svg = parse(&render(&plot)).unwrap();
    let area = frame(&svg);
    let lines = polyline_points(&svg);
    assert_eq!(lines.len(), 1);
    let expected = [(0.0, -1.0), (1.0, 1.0), (2.0, 0.0), (4.0, 0.5)].map(|(x, y)| {
        (
            area.left + x / 4.0 * area.width(),
            area.bottom - (y + 1.0) / 2.0 * area.height(),
        )
    });
    assert_eq!(lines[0].len(), expected.len());
    // Coordinates are written with two decimals.
    for (point, expected) in lines[0].iter().zip(expected) {
        assert!(
            (point.0 - expected.0).abs() <= 0.005 && (point.1 - expected.1).abs() <= 0.005,
            "{point:?} vs {expected:?}"
        );
    }
    assert_eq!(texts(&svg, "title")[0].all_text(), "deck midspan");
}

#[test]
fn ticks_are_nice_numbers_covering_the_data() {
    let cases = [
        (-0.0123, 0.0456),
        (0.0, 1.0),
        (3.5, 3.5),
        (-7.3e5, 2.2e6),
        (1.0e-7, 3.3e-7),
        (99.0, 101.0),
        (-1e300, 1e300),
        (0.0, 0.0),
    ];
    for (lo, hi) in cases {
        let mut plot = Plot::new("", "x", "y");
        plot.series.push(Series::line("", vec![0.0, 1.0], vec![lo, hi]));
        let text = render(&plot);
        let svg = parse(&text).unwrap();
        let values: Vec<f64> = texts(&svg, "y-tick")
            .iter()
            .map(|t| t.all_text().parse().unwrap())
            .collect();
        assert!(values.len() >= 3 && values.len() <= 12, "{lo}..{hi}: {values:?}");
        assert!(
            values[0] <= lo && *values.last().unwrap() >= hi,
            "{lo}..{hi}: {values:?}"
        );
        let step = values[1] - values[0];
        assert!(is_nice(step), "{lo}..{hi}: step {step}");
        for pair in values.windows(2) {
            assert!(
                ((pair[1] - pair[0]) / step - 1.0).abs() < 1e-6,
                "{lo}..{hi}: {values:?}"
            );
        }
        // The ends of the axis are the outer ticks, at the frame's edges.
        let area = frame(&svg);
        let positions: Vec<f64> = texts(&svg, "y-tick").iter().map(|t| number(t, "y") - 4.0).collect();
        assert!((positions[0] - area.bottom).abs() < 0.01 && (positions.last().unwrap() - area.top).abs() < 0.01);
    }
}

/// The tick labels of an axis, powers of ten written `m x10^e`.
fn labels(axis: &Axis) -> Vec<String> {
    axis.ticks
        .iter()
        .map(|(_, label)| match label {
            Label::Text(text) => text.clone(),
            Label::Power { mantissa, exponent } => format!("{mantissa}x10^{exponent}"),
        })
        .collect()
}

#[test]
fn tick_labels_of_a_linear_axis() {
    let linear = |lo: f64, hi: f64| labels(&Axis::new(Some((lo, hi)), None, false, 6));
    assert_eq!(linear(0.0, 0.3), ["0", "0.05", "0.10", "0.15", "0.20", "0.25", "0.30"]);
    assert_eq!(linear(0.0, 2e-5), ["0", "5e-6", "1e-5", "1.5e-5", "2e-5"]);
    assert_eq!(linear(-3e6, 3e6), ["-3e6", "-2e6", "-1e6", "0", "1e6", "2e6", "3e6"]);
    assert_eq!(linear(-0.25, 0.25), ["-0.3", "-0.2", "-0.1", "0", "0.1", "0.2", "0.3"]);
}

#[test]
fn log_axis_places_decades_evenly() {
    let mut plot = Plot::new("receptance", "frequency (Hz)", "|H| (m/N)");
    let f: Vec<f64> = (0..=300).map(|k| 10f64.powf(k as f64 / 100.0)).collect();
    let h: Vec<f64> = f.iter().map(|f| 1e-9 / (1.0 + f * f)).collect();
    plot.series.push(Series::line("H", f, h));
    plot.x_log = true;
    plot.y_log = true;
    let svg = parse(&render(&plot)).unwrap();
    let x_ticks = texts(&svg, "x-tick");
    let labels: Vec<String> = x_ticks.iter().map(|t| t.all_text()).collect();
    assert_eq!(labels, ["1", "10", "100", "1000"]);
    let xs: Vec<f64> = x_ticks.iter().map(|t| number(t, "x")).collect();
    let area = frame(&svg);
    assert!((xs[0] - area.left).abs() < 0.01 && (xs[3] - area.right).abs() < 0.01);
    for pair in xs.windows(2) {
        assert!(((pair[1] - pair[0]) - area.width() / 3.0).abs() < 0.02, "{xs:?}");
    }
    // y from just below 10⁻¹⁵ to 0.5·10⁻⁹: decades 10⁻¹⁶ … 10⁻⁹ as powers, evenly spaced.
    let y_ticks = texts(&svg, "y-tick");
    let ys: Vec<f64> = y_ticks.iter().map(|t| number(t, "y")).collect();
    assert!(
        y_ticks.iter().all(|t| t.all_text().starts_with("10-")),
        "{:?}",
        y_ticks.iter().map(|t| t.all_text()).collect::<Vec<_>>()
    );
    let gap = ys[0] - ys[1];
    for pair in ys.windows(2) {
        assert!(((pair[0] - pair[1]) - gap).abs() < 0.02, "{ys:?}");
    }
}

#[test]
fn log_axis_labels_by_span() {
    let log = |lo: f64, hi: f64| labels(&Axis::new(Some((lo, hi)), None, true, 6));
    assert_eq!(log(1.0, 90.0), ["1", "2", "5", "10", "20", "50", "100"]);
    assert_eq!(
        log(2e-6, 3e-2),
        ["1x10^-6", "1x10^-5", "1x10^-4", "0.001", "0.01", "0.1"]
    );
    assert_eq!(
        log(1e-30, 1e30),
        ["1x10^-30", "1x10^-20", "1x10^-10", "1", "1x10^10", "1x10^20", "1x10^30"]
    );
    // Less than a decade between awkward ends: plain ticks, placed logarithmically.
    let narrow = Axis::new(None, Some((2.1, 2.9)), true, 6);
    assert_eq!(labels(&narrow), ["2.2", "2.4", "2.6", "2.8"]);
    assert!((narrow.ticks[0].0 - 2.2f64.log10()).abs() < 1e-12);
}

#[test]
fn decimation_keeps_the_peaks_of_a_long_series() {
    let n = 100_000;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let mut y: Vec<f64> = x
        .iter()
        .map(|t| 0.3 * (2.0 * std::f64::consts::PI * 7.0 * t).sin())
        .collect();
    y[54_321] = 5.0;
    y[77_777] = -3.0;
    let mut plot = Plot::new("long", "time (s)", "acceleration (m/s²)");
    plot.series.push(Series::line("a", x.clone(), y));
    plot.x_range = Some((0.0, x[n - 1]));
    plot.y_range = Some((-4.0, 6.0));
    let text = render(&plot);
    let svg = parse(&text).unwrap();
    let area = frame(&svg);
    let points: Vec<(f64, f64)> = polyline_points(&svg).concat();
    assert!(
        points.len() <= 4 * area.width().ceil() as usize + 8,
        "{} points",
        points.len()
    );
    assert!(text.len() < 200_000, "{} bytes", text.len());
    let pixel = |t: f64, a: f64| {
        (
            area.left + t / x[n - 1] * area.width(),
            area.bottom - (a + 4.0) / 10.0 * area.height(),
        )
    };
    for (t, a) in [(x[54_321], 5.0), (x[77_777], -3.0)] {
        let (px, py) = pixel(t, a);
        assert!(
            points
                .iter()
                .any(|p| (p.0 - px).abs() <= 0.005 && (p.1 - py).abs() <= 0.005),
            "peak {a} at {t} s lost"
        );
    }
}

#[test]
fn decimation_keeps_first_low_high_last_of_each_column() {
    let run: Vec<(f64, f64)> = vec![(0.1, 5.0), (0.2, 1.0), (0.3, 9.0), (0.4, 4.0), (0.5, 3.0), (1.2, 0.0)];
    assert_eq!(
        decimate(&run),
        [(0.1, 5.0), (0.2, 1.0), (0.3, 9.0), (0.5, 3.0), (1.2, 0.0)]
    );
}

#[test]
fn lines_leaving_the_area_are_clipped_at_its_edge() {
    let area = Area {
        left: 0.0,
        top: 0.0,
        right: 10.0,
        bottom: 10.0,
    };
    let (lines, dots) = polylines(
        &[
            (5.0, 5.0),
            (15.0, 5.0),
            (15.0, 8.0),
            (5.0, 8.0),
            (f64::NAN, f64::NAN),
            (2.0, 2.0),
        ],
        &area,
    );
    assert_eq!(lines, [vec![(5.0, 5.0), (10.0, 5.0)], vec![(10.0, 8.0), (5.0, 8.0)]]);
    assert_eq!(dots, [(2.0, 2.0)]);
}

#[test]
fn legend_reference_lines_and_escaping() {
    let mut plot = Plot::new("a < b & \"c\"", "speed (km/h)", "acceleration (m/s²)");
    let speeds: Vec<f64> = (0..=100).map(|k| 200.0 + k as f64).collect();
    plot.series.push(Series::line(
        "ballast <deck>",
        speeds.clone(),
        speeds.iter().map(|v| (v - 200.0) / 29.0).collect(),
    ));
    plot.series.push(Series {
        label: "slab & rail".into(),
        x: speeds.clone(),
        y: speeds.iter().map(|v| (300.0 - v) / 40.0).collect(),
        style: Style::Dashed,
    });
    plot.series.push(Series {
        label: "measured".into(),
        x: vec![220.0, 260.0],
        y: vec![1.0, 2.0],
        style: Style::Points,
    });
    plot.hlines.push((3.5, "limit 3.5 m/s²".into()));
    plot.vlines.push((250.0, "v = f·λ".into()));
    let text = render(&plot);
    assert!(text.contains("a &lt; b &amp; &quot;c&quot;") && text.contains("ballast &lt;deck&gt;"));
    let svg = parse(&text).unwrap();
    let legend = svg
        .descendants("g")
        .into_iter()
        .find(|g| g.attribute("class") == Some("legend"))
        .unwrap();
    let entries: Vec<String> = legend.descendants("text").iter().map(|t| t.all_text()).collect();
    assert_eq!(entries, ["ballast <deck>", "slab & rail", "measured"]);
    // One line rises into the top right corner: the legend goes top left.
    let area = frame(&svg);
    let box_x = number(legend.descendants("rect")[0], "x");
    assert!(box_x < area.centre().0, "legend at {box_x}");
    // The limit is inside the fitted range, and drawn.
    assert_eq!(texts(&svg, "hline-label")[0].all_text(), "limit 3.5 m/s²");
    assert_eq!(texts(&svg, "vline-label")[0].all_text(), "v = f·λ");
    assert_eq!(svg.descendants("circle").len(), 2 + 1, "two markers and the legend's");
    assert!(
        svg.descendants("path")
            .iter()
            .any(|p| p.attribute("stroke-dasharray") == Some("6 4"))
    );
}

#[test]
fn degenerate_inputs_still_give_well_formed_pictures() {
    let nasty = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        0.0,
        1e308,
        -1e308,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
    ];
    let mut plots = Vec::new();
    for x_log in [false, true] {
        for y_log in [false, true] {
            for range in [
                None,
                Some((1.0, 1.0)),
                Some((5.0, -5.0)),
                Some((f64::NAN, 1.0)),
                Some((1e-300, 1e300)),
            ] {
                let mut plot = Plot::new("\u{1}ctrl\u{7} &", "", "");
                plot.x_log = x_log;
                plot.y_log = y_log;
                plot.x_range = range;
                plot.y_range = range;
                plot.series.push(Series::line(
                    "nasty",
                    nasty.to_vec(),
                    nasty.iter().rev().copied().collect(),
                ));
                plot.series.push(Series::line("empty", vec![], vec![]));
                plot.series.push(Series {
                    label: "one".into(),
                    x: vec![2.0, 3.0],
                    y: vec![7.0],
                    style: Style::Points,
                });
                plot.series
                    .push(Series::line("flat", vec![1.0, 2.0, 3.0], vec![4.0; 3]));
                plot.series
                    .push(Series::line("tiny", vec![1e20, 1e20 + 1e5], vec![1.0, 1.0 + 1e-14]));
                plot.hlines.push((f64::NAN, "nan".into()));
                plot.vlines.push((-1e308, "far".into()));
                plots.push(plot);
            }
        }
    }
    plots.push(Plot::default());
    for plot in &plots {
        let text = render(plot);
        parse(&text).unwrap_or_else(|error| panic!("{error}\n{text}"));
        assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    }
    let empty = parse(&render(&Plot::default())).unwrap();
    assert_eq!(texts(&empty, "no-data").len(), 1);
}
