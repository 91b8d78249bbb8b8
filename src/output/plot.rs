//! Line and scatter plots ([`Plot`], [`Series`]) and their SVG writer ([`render`]): layout,
//! grid, M4 decimation, clipping, reference lines and legend; the axes and their ticks are in
//! `axis`. Also the document pieces the mesh pictures share.

use std::collections::HashSet;
use std::fmt::Write;

mod axis;
#[cfg(test)]
mod tests;

use axis::Axis;
pub(super) use axis::{fixed, general};

/// Width of every picture, px.
pub const WIDTH: f64 = 800.0;
/// Height of every picture, px.
pub const HEIGHT: f64 = 500.0;

/// Series colours: Okabe & Ito's colour-blind-safe set (without its yellow, unreadable on
/// white), then brown. Series past the eighth reuse them in order.
pub(super) const PALETTE: [&str; 8] = [
    "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000", "#8c564b",
];
pub(super) const TICK_FONT: f64 = 11.0;
const LABEL_FONT: f64 = 13.0;
pub(super) const TITLE_FONT: f64 = 15.0;
/// Mean advance of a sans-serif character per unit of font size, for layout estimates only.
const CHAR_WIDTH: f64 = 0.6;
/// Pixel coordinates are clamped to this, so that absurd values still give finite numbers.
const PIXEL_LIMIT: f64 = 1e9;
/// Linear axes are clamped to ±this, so that spans and steps stay finite.
const VALUE_LIMIT: f64 = f64::MAX / 16.0;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Style {
    /// A solid line through the points.
    #[default]
    Line,
    /// A dashed line through the points.
    Dashed,
    /// A marker (dot) at every point, no line.
    Points,
}

/// One curve of a plot: y against x, in the units of the plot's axis labels. Points are paired
/// by index (the longer of `x` and `y` is cut to the shorter); a point with a non-finite value,
/// or a nonpositive one on a log axis, is left out and breaks the line there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Text of the legend entry; a series with an empty label has none.
    pub label: String,
    /// Abscissae, in the unit of the plot's x label.
    pub x: Vec<f64>,
    /// Ordinates, in the unit of the plot's y label.
    pub y: Vec<f64>,
    /// Line, dashed line or markers.
    pub style: Style,
}

impl Series {
    /// A series drawn as a solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: Style::Line,
        }
    }
}

/// A line plot: axes with 1-2-5 ticks (decades on log axes), light grey grid lines, axis labels,
/// a title, a legend when more than one series is labelled, and labelled reference lines.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plot {
    /// Centred above the plot; none if empty.
    pub title: String,
    /// Quantity and unit, e.g. `speed (km/h)`.
    pub x_label: String,
    /// Quantity and unit, e.g. `deck acceleration (m/s²)`.
    pub y_label: String,
    /// The curves, coloured in order from a colour-blind-safe palette.
    pub series: Vec<Series>,
    /// Logarithmic x axis (decades evenly spaced); nonpositive x values are left out.
    pub x_log: bool,
    /// Logarithmic y axis; nonpositive y values are left out.
    pub y_log: bool,
    /// Fixed x range (either order); `None` fits the data (and the reference lines) and rounds
    /// out to whole ticks. An unusable range (non-finite, empty, nonpositive on a log axis) is
    /// ignored. With a fixed x range, the y range fits only the points inside it.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range, as `x_range`.
    pub y_range: Option<(f64, f64)>,
    /// Horizontal reference lines with their labels, e.g. `(3.5, "limit 3.5 m/s²")` (EN 1990
    /// A2.4.4.2.1 for a ballasted deck).
    pub hlines: Vec<(f64, String)>,
    /// Vertical reference lines with their labels, e.g. resonance speeds.
    pub vlines: Vec<(f64, String)>,
}

impl Plot {
    /// An empty plot with a title and axis labels; linear axes fitted to the data.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }
}

/// `text` with `&`, `<`, `>`, `"` and `'` escaped and the characters XML 1.0 forbids (control
/// characters other than tab and line breaks) dropped: safe in element content and in attribute
/// values.
pub fn escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for character in text.chars() {
        match character {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&apos;"),
            '\t' | '\n' | '\r' => escaped.push(character),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => escaped.push(c),
        }
    }
    escaped
}

/// The SVG document of `plot`.
///
/// Long series are reduced per pixel column to the first, lowest, highest and last point of each
/// column (the M4 aggregation of Jugel et al., VLDB 2014), which draws the same picture, peaks
/// included, with at most four points per column. Lines are clipped to the plot area.
pub fn render(plot: &Plot) -> String {
    let (x_log, y_log) = (plot.x_log, plot.y_log);
    let x_fixed = usable_range(plot.x_range, x_log);
    let y_fixed = usable_range(plot.y_range, y_log);
    let mut x_extent = Extent::default();
    let mut y_extent = Extent::default();
    for series in &plot.series {
        for (&x, &y) in series.x.iter().zip(&series.y) {
            if valid(x, x_log) && valid(y, y_log) {
                x_extent.include(x);
                if x_fixed.is_none_or(|(lo, hi)| (lo..=hi).contains(&x)) {
                    y_extent.include(y);
                }
            }
        }
    }
    for &(x, _) in &plot.vlines {
        if valid(x, x_log) {
            x_extent.include(x);
        }
    }
    for &(y, _) in &plot.hlines {
        if valid(y, y_log) {
            y_extent.include(y);
        }
    }

    let y_axis = Axis::new(y_extent.0, y_fixed, y_log, 6);
    let y_label_width = y_axis
        .ticks
        .iter()
        .map(|(_, label)| label.width(TICK_FONT))
        .fold(0.0, f64::max);
    let left = 10.0 + if plot.y_label.is_empty() { 0.0 } else { 20.0 } + y_label_width + 9.0;
    let top = if plot.title.is_empty() { 15.0 } else { 40.0 };
    let bottom = HEIGHT - if plot.x_label.is_empty() { 30.0 } else { 48.0 };
    // The x ticks: as many as fit without their labels touching.
    let mut x_axis = Axis::new(x_extent.0, x_fixed, x_log, 7);
    for target in (2..7).rev() {
        if x_axis.labels_fit(WIDTH - left - 25.0) {
            break;
        }
        x_axis = Axis::new(x_extent.0, x_fixed, x_log, target);
    }
    let last_label_width = x_axis.ticks.last().map_or(0.0, |(_, label)| label.width(TICK_FONT));
    let right = WIDTH - (last_label_width / 2.0 + 4.0).max(20.0);
    let area = Area {
        left,
        top,
        right,
        bottom,
    };

    let mut svg = String::with_capacity(16 * 1024);
    open_document(&mut svg);
    draw_grid(&mut svg, &x_axis, &y_axis, &area);

    let mut drawn = Vec::new();
    for (index, series) in plot.series.iter().enumerate() {
        draw_series(
            &mut svg,
            series,
            PALETTE[index % PALETTE.len()],
            &x_axis,
            &y_axis,
            &area,
            &mut drawn,
        );
    }
    if drawn.is_empty() {
        let _ = writeln!(
            svg,
            r##"<text class="no-data" x="{}" y="{}" font-size="{LABEL_FONT}" fill="#888888" text-anchor="middle">no data</text>"##,
            fixed(area.centre().0, 1),
            fixed(area.centre().1, 1),
        );
    }
    draw_reference_lines(&mut svg, plot, &x_axis, &y_axis, &area);
    draw_frame_and_labels(&mut svg, plot, &x_axis, &y_axis, &area);
    draw_legend(&mut svg, &plot.series, &area, &drawn);
    svg.push_str("</svg>\n");
    svg
}

pub(super) fn open_document(svg: &mut String) {
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif">"#
    );
    let _ = writeln!(svg, r#"<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#);
}

/// The plot area, px from the top left corner of the picture.
#[derive(Clone, Copy, Debug)]
pub(super) struct Area {
    pub(super) left: f64,
    pub(super) top: f64,
    pub(super) right: f64,
    pub(super) bottom: f64,
}

impl Area {
    pub(super) fn width(&self) -> f64 {
        self.right - self.left
    }
    pub(super) fn height(&self) -> f64 {
        self.bottom - self.top
    }
    pub(super) fn centre(&self) -> (f64, f64) {
        ((self.left + self.right) / 2.0, (self.top + self.bottom) / 2.0)
    }
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        (self.left..=self.right).contains(&x) && (self.top..=self.bottom).contains(&y)
    }
}

/// Whether a value can be placed on an axis.
fn valid(value: f64, log: bool) -> bool {
    value.is_finite() && (!log || value > 0.0)
}

/// The smallest and largest of the values included.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Extent(pub(super) Option<(f64, f64)>);

impl Extent {
    pub(super) fn include(&mut self, value: f64) {
        self.0 = Some(match self.0 {
            None => (value, value),
            Some((lo, hi)) => (lo.min(value), hi.max(value)),
        });
    }
}

/// A fixed range put in order, or `None` if it cannot be an axis.
fn usable_range(range: Option<(f64, f64)>, log: bool) -> Option<(f64, f64)> {
    let (a, b) = range?;
    (valid(a, log) && valid(b, log) && a != b).then(|| (a.min(b), a.max(b)))
}

fn draw_grid(svg: &mut String, x_axis: &Axis, y_axis: &Axis, area: &Area) {
    let x_pixel = |t: f64| area.left + x_axis.fraction_of_coordinate(t) * area.width();
    let y_pixel = |t: f64| area.bottom - y_axis.fraction_of_coordinate(t) * area.height();
    let path = |svg: &mut String, class: &str, colour: &str, xs: &mut dyn Iterator<Item = f64>, vertical: bool| {
        let mut d = String::new();
        for t in xs {
            if vertical {
                let x = x_pixel(t);
                let _ = write!(d, "M{} {}V{}", fixed(x, 2), fixed(area.top, 2), fixed(area.bottom, 2));
            } else {
                let y = y_pixel(t);
                let _ = write!(d, "M{} {}H{}", fixed(area.left, 2), fixed(y, 2), fixed(area.right, 2));
            }
        }
        if !d.is_empty() {
            let _ = writeln!(
                svg,
                r#"<path class="{class}" d="{d}" stroke="{colour}" stroke-width="1" fill="none"/>"#
            );
        }
    };
    path(svg, "minor-grid", "#f0f0f0", &mut x_axis.minor.iter().copied(), true);
    path(svg, "minor-grid", "#f0f0f0", &mut y_axis.minor.iter().copied(), false);
    path(
        svg,
        "grid",
        "#dcdcdc",
        &mut x_axis.ticks.iter().map(|tick| tick.0),
        true,
    );
    path(
        svg,
        "grid",
        "#dcdcdc",
        &mut y_axis.ticks.iter().map(|tick| tick.0),
        false,
    );
    // The zero line of a linear axis that crosses zero, a shade darker.
    let zero = |axis: &Axis| !axis.log && axis.lo < 0.0 && axis.hi > 0.0;
    if zero(x_axis) {
        path(svg, "zero", "#a0a0a0", &mut std::iter::once(0.0), true);
    }
    if zero(y_axis) {
        path(svg, "zero", "#a0a0a0", &mut std::iter::once(0.0), false);
    }
}

/// Pixel positions of a series' points, NaN where a point cannot be placed.
fn pixels(series: &Series, x_axis: &Axis, y_axis: &Axis, area: &Area) -> Vec<(f64, f64)> {
    series
        .x
        .iter()
        .zip(&series.y)
        .map(|(&x, &y)| match (x_axis.fraction(x), y_axis.fraction(y)) {
            (Some(fx), Some(fy)) => {
                let px = area.left + fx * area.width();
                let py = area.bottom - fy * area.height();
                (px.clamp(-PIXEL_LIMIT, PIXEL_LIMIT), py.clamp(-PIXEL_LIMIT, PIXEL_LIMIT))
            }
            _ => (f64::NAN, f64::NAN),
        })
        .collect()
}

/// M4 aggregation: of each run of consecutive points in one pixel column, the first, the lowest,
/// the highest and the last, in their order.
fn decimate(run: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut kept = Vec::with_capacity(run.len().min(4 * WIDTH as usize));
    let mut start = 0;
    while start < run.len() {
        let column = run[start].0.floor();
        let end = start
            + run[start..]
                .iter()
                .take_while(|point| point.0.floor() == column)
                .count();
        let group = &run[start..end];
        if group.len() <= 4 {
            kept.extend_from_slice(group);
        } else {
            let (mut low, mut high) = (0, 0);
            for (index, point) in group.iter().enumerate() {
                if point.1 < group[low].1 {
                    low = index;
                }
                if point.1 > group[high].1 {
                    high = index;
                }
            }
            let mut picks = [0, low, high, group.len() - 1];
            picks.sort_unstable();
            for (k, &pick) in picks.iter().enumerate() {
                if k == 0 || pick != picks[k - 1] {
                    kept.push(group[pick]);
                }
            }
        }
        start = end;
    }
    kept
}

/// The part of segment a-b inside the area (Liang & Barsky 1984), if any.
fn clip(a: (f64, f64), b: (f64, f64), area: &Area) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut enter, mut leave) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - area.left),
        (dx, area.right - a.0),
        (-dy, a.1 - area.top),
        (dy, area.bottom - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                enter = enter.max(r);
            } else {
                leave = leave.min(r);
            }
        }
    }
    if !(enter <= leave) {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((
        if enter > 0.0 { at(enter) } else { a },
        if leave < 1.0 { at(leave) } else { b },
    ))
}

/// Points in pixels, in drawing order.
type Polyline = Vec<(f64, f64)>;

/// The visible polylines of a line series (decimated, clipped, split where the data breaks or
/// leaves the area) and its isolated visible points.
fn polylines(pixels: &[(f64, f64)], area: &Area) -> (Vec<Polyline>, Polyline) {
    let mut lines = Vec::new();
    let mut dots = Vec::new();
    for run in pixels.split(|point| point.0.is_nan()) {
        match run {
            [] => continue,
            [point] => {
                if area.contains(*point) {
                    dots.push(*point);
                }
                continue;
            }
            _ => {}
        }
        let kept = decimate(run);
        let mut current: Vec<(f64, f64)> = Vec::new();
        for pair in kept.windows(2) {
            match clip(pair[0], pair[1], area) {
                None => {
                    if current.len() > 1 {
                        lines.push(std::mem::take(&mut current));
                    }
                    current.clear();
                }
                Some((start, end)) => {
                    if current.last() != Some(&start) {
                        if current.len() > 1 {
                            lines.push(std::mem::take(&mut current));
                        }
                        current.clear();
                        current.push(start);
                    }
                    if current.last() != Some(&end) {
                        current.push(end);
                    }
                    if end != pair[1] {
                        if current.len() > 1 {
                            lines.push(std::mem::take(&mut current));
                        }
                        current.clear();
                    }
                }
            }
        }
        if current.len() > 1 {
            lines.push(current);
        } else if let [point] = current[..] {
            dots.push(point);
        }
    }
    (lines, dots)
}

/// Draws a series and adds sample points of what it drew to `drawn` (to place the legend).
fn draw_series(
    svg: &mut String,
    series: &Series,
    colour: &str,
    x_axis: &Axis,
    y_axis: &Axis,
    area: &Area,
    drawn: &mut Vec<(f64, f64)>,
) {
    let pixels = pixels(series, x_axis, y_axis, area);
    let mut markers = Vec::new();
    let mut lines = Vec::new();
    match series.style {
        Style::Points => {
            let mut seen = HashSet::new();
            for &point in &pixels {
                // Inside the area, so the casts cannot saturate.
                if area.contains(point) && seen.insert(((point.0 * 2.0).round() as i64, (point.1 * 2.0).round() as i64))
                {
                    markers.push(point);
                }
            }
        }
        Style::Line | Style::Dashed => (lines, markers) = polylines(&pixels, area),
    }
    if lines.is_empty() && markers.is_empty() {
        return;
    }
    let dash = if series.style == Style::Dashed {
        r#" stroke-dasharray="6 4""#
    } else {
        ""
    };
    let _ = writeln!(
        svg,
        r#"<g class="series" fill="none" stroke="{colour}" stroke-width="1.5" stroke-linejoin="round" stroke-linecap="round"{dash}>"#
    );
    for line in &lines {
        svg.push_str(r#"<polyline points=""#);
        for (k, &(x, y)) in line.iter().enumerate() {
            if k > 0 {
                svg.push(' ');
            }
            let _ = write!(svg, "{},{}", fixed(x, 2), fixed(y, 2));
        }
        svg.push_str("\"/>\n");
        for pair in line.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let samples = (((b.0 - a.0).hypot(b.1 - a.1) / 10.0).ceil() as usize).clamp(1, 100);
            drawn.extend((0..samples).map(|k| {
                let t = k as f64 / samples as f64;
                (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            }));
        }
        drawn.extend(line.last().copied());
    }
    let radius = if series.style == Style::Points { 2.5 } else { 1.5 };
    for &(x, y) in &markers {
        let _ = writeln!(
            svg,
            r#"<circle cx="{}" cy="{}" r="{radius}" fill="{colour}" stroke="none"/>"#,
            fixed(x, 2),
            fixed(y, 2)
        );
    }
    drawn.extend_from_slice(&markers);
    svg.push_str("</g>\n");
}

fn draw_reference_lines(svg: &mut String, plot: &Plot, x_axis: &Axis, y_axis: &Axis, area: &Area) {
    const COLOUR: &str = "#404040";
    for (value, label) in &plot.hlines {
        let Some(fraction) = y_axis.fraction(*value).filter(|f| (-1e-9..=1.0 + 1e-9).contains(f)) else {
            continue;
        };
        let y = fixed(area.bottom - fraction * area.height(), 2);
        let _ = writeln!(
            svg,
            r#"<path class="hline" d="M{} {y}H{}" stroke="{COLOUR}" stroke-width="1.2" stroke-dasharray="8 3 2 3" fill="none"/>"#,
            fixed(area.left, 2),
            fixed(area.right, 2)
        );
        if !label.is_empty() {
            let placement = format!(
                r#"x="{}" y="{}""#,
                fixed(area.right - 4.0, 2),
                fixed(area.bottom - fraction * area.height() - 4.0, 2)
            );
            haloed_text(svg, "hline-label", &placement, COLOUR, label);
        }
    }
    for (value, label) in &plot.vlines {
        let Some(fraction) = x_axis.fraction(*value).filter(|f| (-1e-9..=1.0 + 1e-9).contains(f)) else {
            continue;
        };
        let x = area.left + fraction * area.width();
        let _ = writeln!(
            svg,
            r#"<path class="vline" d="M{} {}V{}" stroke="{COLOUR}" stroke-width="1.2" stroke-dasharray="8 3 2 3" fill="none"/>"#,
            fixed(x, 2),
            fixed(area.top, 2),
            fixed(area.bottom, 2)
        );
        if !label.is_empty() {
            let placement = format!(
                r#"transform="translate({} {}) rotate(-90)""#,
                fixed(x - 4.0, 2),
                fixed(area.top + 4.0, 2)
            );
            haloed_text(svg, "vline-label", &placement, COLOUR, label);
        }
    }
}

/// A label of a reference line, end-anchored at `placement` (its position attributes), over a
/// white halo so that it stays readable where it crosses a curve. The halo is a second, stroked
/// copy underneath rather than `paint-order`, which not every renderer knows.
fn haloed_text(svg: &mut String, class: &str, placement: &str, colour: &str, text: &str) {
    let text = escape(text);
    let common = format!(r#"{placement} font-size="{TICK_FONT}" text-anchor="end""#);
    let _ = writeln!(
        svg,
        r#"<text class="halo" {common} fill="white" stroke="white" stroke-width="3" stroke-linejoin="round">{text}</text>"#
    );
    let _ = writeln!(svg, r#"<text class="{class}" {common} fill="{colour}">{text}</text>"#);
}

fn draw_frame_and_labels(svg: &mut String, plot: &Plot, x_axis: &Axis, y_axis: &Axis, area: &Area) {
    let _ = writeln!(
        svg,
        r#"<rect class="frame" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black" stroke-width="1"/>"#,
        fixed(area.left, 2),
        fixed(area.top, 2),
        fixed(area.width(), 2),
        fixed(area.height(), 2)
    );
    let mut marks = String::new();
    for (t, label) in &x_axis.ticks {
        let x = area.left + x_axis.fraction_of_coordinate(*t) * area.width();
        let _ = write!(marks, "M{} {}v5", fixed(x, 2), fixed(area.bottom, 2));
        let _ = write!(
            svg,
            r#"<text class="x-tick" x="{}" y="{}" font-size="{TICK_FONT}" text-anchor="middle">"#,
            fixed(x, 2),
            fixed(area.bottom + 17.0, 2)
        );
        label.write(svg, TICK_FONT);
        svg.push_str("</text>\n");
    }
    for (t, label) in &y_axis.ticks {
        let y = area.bottom - y_axis.fraction_of_coordinate(*t) * area.height();
        let _ = write!(marks, "M{} {}h-5", fixed(area.left, 2), fixed(y, 2));
        let _ = write!(
            svg,
            r#"<text class="y-tick" x="{}" y="{}" font-size="{TICK_FONT}" text-anchor="end">"#,
            fixed(area.left - 8.0, 2),
            fixed(y + 4.0, 2)
        );
        label.write(svg, TICK_FONT);
        svg.push_str("</text>\n");
    }
    if !marks.is_empty() {
        let _ = writeln!(
            svg,
            r#"<path class="ticks" d="{marks}" stroke="black" stroke-width="1" fill="none"/>"#
        );
    }
    let (centre_x, centre_y) = area.centre();
    if !plot.x_label.is_empty() {
        let _ = writeln!(
            svg,
            r#"<text class="x-label" x="{}" y="{}" font-size="{LABEL_FONT}" text-anchor="middle">{}</text>"#,
            fixed(centre_x, 2),
            fixed(HEIGHT - 10.0, 2),
            escape(&plot.x_label)
        );
    }
    if !plot.y_label.is_empty() {
        let _ = writeln!(
            svg,
            r#"<text class="y-label" transform="translate(20 {}) rotate(-90)" font-size="{LABEL_FONT}" text-anchor="middle">{}</text>"#,
            fixed(centre_y, 2),
            escape(&plot.y_label)
        );
    }
    if !plot.title.is_empty() {
        let _ = writeln!(
            svg,
            r#"<text class="title" x="{}" y="26" font-size="{TITLE_FONT}" font-weight="bold" text-anchor="middle">{}</text>"#,
            fixed(WIDTH / 2.0, 2),
            escape(&plot.title)
        );
    }
}

/// The legend of the labelled series, in the corner of the plot area where it hides the fewest
/// drawn points; only when more than one series is labelled.
fn draw_legend(svg: &mut String, series: &[Series], area: &Area, drawn: &[(f64, f64)]) {
    const ROW: f64 = 16.0;
    let entries: Vec<(usize, &Series)> = series.iter().enumerate().filter(|(_, s)| !s.label.is_empty()).collect();
    if entries.len() < 2 {
        return;
    }
    let room = (((area.height() - 16.0) / ROW).floor() as usize).max(1);
    let (shown, hidden) = if entries.len() > room {
        (room - 1, entries.len() + 1 - room)
    } else {
        (entries.len(), 0)
    };
    let more = format!("+ {hidden} more");
    let text_width = entries[..shown]
        .iter()
        .map(|(_, s)| s.label.chars().count())
        .chain((hidden > 0).then(|| more.chars().count()))
        .max()
        .unwrap_or(0) as f64
        * CHAR_WIDTH
        * TICK_FONT;
    let rows = shown + usize::from(hidden > 0);
    let (width, height) = ((text_width + 44.0).min(area.width()), rows as f64 * ROW + 8.0);
    let inset = 8.0;
    let corners = [
        (area.right - inset - width, area.top + inset),
        (area.left + inset, area.top + inset),
        (area.right - inset - width, area.bottom - inset - height),
        (area.left + inset, area.bottom - inset - height),
    ];
    let hidden_points = |&(x, y): &(f64, f64)| {
        drawn
            .iter()
            .filter(|p| (x..=x + width).contains(&p.0) && (y..=y + height).contains(&p.1))
            .count()
    };
    // The first corner with fewest hidden points: top right, top left, bottom right, bottom left.
    let (x, y) = corners
        .iter()
        .min_by_key(|corner| hidden_points(corner))
        .copied()
        .unwrap_or(corners[0]);
    let _ = writeln!(svg, r#"<g class="legend" font-size="{TICK_FONT}">"#);
    let _ = writeln!(
        svg,
        r##"<rect x="{}" y="{}" width="{}" height="{}" fill="white" fill-opacity="0.85" stroke="#b0b0b0" stroke-width="1"/>"##,
        fixed(x, 2),
        fixed(y, 2),
        fixed(width, 2),
        fixed(height, 2)
    );
    for (row, (index, entry)) in entries[..shown].iter().enumerate() {
        let colour = PALETTE[index % PALETTE.len()];
        let middle = y + 4.0 + (row as f64 + 0.5) * ROW;
        match entry.style {
            Style::Points => {
                let _ = writeln!(
                    svg,
                    r#"<circle cx="{}" cy="{}" r="2.5" fill="{colour}"/>"#,
                    fixed(x + 20.0, 2),
                    fixed(middle, 2)
                );
            }
            Style::Line | Style::Dashed => {
                let dash = if entry.style == Style::Dashed {
                    r#" stroke-dasharray="6 4""#
                } else {
                    ""
                };
                let _ = writeln!(
                    svg,
                    r#"<path d="M{} {}h24" stroke="{colour}" stroke-width="1.5"{dash} fill="none"/>"#,
                    fixed(x + 8.0, 2),
                    fixed(middle, 2)
                );
            }
        }
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}">{}</text>"#,
            fixed(x + 38.0, 2),
            fixed(middle + 4.0, 2),
            escape(&entry.label)
        );
    }
    if hidden > 0 {
        let middle = y + 4.0 + (shown as f64 + 0.5) * ROW;
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}">{more}</text>"#,
            fixed(x + 38.0, 2),
            fixed(middle + 4.0, 2)
        );
    }
    svg.push_str("</g>\n");
}
