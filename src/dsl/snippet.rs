//! The part of a source file a rendered diagnostic shows: the lines of its labels with a line of
//! context, each line clipped to a window around the labels when it is very long.
//!
//! miette reads a whole source text for every label (scanning it from the start, and treating a
//! lone `\r` as part of a line), draws whole lines however long, and shows every line between two
//! labels. On a file of 16 000 errors, a 70 000-character line or 2000 errors on one line that is
//! quadratic time, gigabytes of output or a panic in its renderer. So each diagnostic is rendered
//! against an [`Excerpt`]: a small text made of only the lines it shows (`\n`-terminated, whatever
//! the file's line endings), with the labels moved into it, which tells miette the original line
//! and column of each piece. Building it costs the length of the lines shown, given a
//! [`LineIndex`] built once per file.

use std::ops::Range;

use miette::{MietteError, MietteSpanContents, SourceCode, SourceSpan, SpanContents};

/// Lines of context shown above and below a label (miette's default).
const CONTEXT: usize = 1;
/// Two labels whose context lines are at most this many lines apart are shown in one snippet
/// with the lines between them; farther apart, in two snippets.
const GAP: usize = 3;
/// A label over more lines than this is shortened to its first line.
const MAX_LABEL_LINES: usize = 8;
/// Lines up to this many characters are shown whole.
pub const MAX_LINE_CHARS: usize = 200;
/// On a longer line, characters kept before and after each label's start (and end).
const BEFORE: usize = 40;
const AFTER: usize = 60;
/// What stands for the cut parts of a clipped line.
const ELLIPSIS: &str = "…";

/// Where each line of a text starts and ends. A line ends at `\n`, `\r\n` or a lone `\r`: the
/// three line endings the grammar accepts.
#[derive(Clone, Debug)]
pub struct LineIndex {
    /// Byte offset of each line's first character.
    starts: Vec<usize>,
    /// Byte offset of each line's end (its line ending excluded).
    ends: Vec<usize>,
}

impl LineIndex {
    pub fn new(source: &str) -> Self {
        let bytes = source.as_bytes();
        let mut starts = vec![0];
        let mut ends = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            match bytes[i] {
                b'\n' => {
                    ends.push(i);
                    starts.push(i + 1);
                }
                b'\r' => {
                    ends.push(i);
                    if bytes.get(i + 1) == Some(&b'\n') {
                        i += 1;
                    }
                    starts.push(i + 1);
                }
                _ => {}
            }
            i += 1;
        }
        ends.push(bytes.len());
        LineIndex { starts, ends }
    }

    /// Number of lines (a text ending with a line ending has an empty last line).
    pub fn len(&self) -> usize {
        self.starts.len()
    }

    /// Always false: even an empty text has one (empty) line.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The 0-based line holding byte `offset` (a line ending belongs to the line it ends; an
    /// offset past the end is on the last line).
    pub fn line_of(&self, offset: usize) -> usize {
        self.starts.partition_point(|&s| s <= offset).saturating_sub(1)
    }

    /// The bytes of line `line`, without its line ending.
    pub fn range(&self, line: usize) -> Range<usize> {
        self.starts[line]..self.ends[line]
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, source: &str, offset: usize) -> (usize, usize) {
        let offset = floor_char_boundary(source, offset.min(source.len()));
        let line = self.line_of(offset);
        let start = self.starts[line].min(offset);
        (line + 1, source[start..offset].chars().count() + 1)
    }
}

/// The largest char boundary at or below `i`.
pub fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A kept piece of an original line.
#[derive(Clone, Debug)]
struct Piece {
    /// Its bytes in the source.
    orig: Range<usize>,
    /// Where it starts in the excerpt's text.
    at: usize,
}

/// One line of an excerpt.
#[derive(Clone, Debug)]
struct Line {
    /// 0-based line in the source.
    number: usize,
    /// Lines of one group are consecutive in the source; groups are shown as separate snippets.
    group: usize,
    /// Byte offset of the line's start in the source.
    orig_start: usize,
    /// The line's bytes in the excerpt's text, without the `\n` that ends it there.
    text: Range<usize>,
    /// The pieces of the source line it shows, in order (one piece unless clipped).
    pieces: Vec<Piece>,
}

/// The lines one diagnostic shows, with its labels' spans moved into them. It is miette's
/// [`SourceCode`] for that diagnostic.
#[derive(Debug)]
pub struct Excerpt<'s> {
    name: String,
    source: &'s str,
    text: String,
    lines: Vec<Line>,
    /// The labels' spans in `text`, in the order given.
    pub labels: Vec<Range<usize>>,
}

impl<'s> Excerpt<'s> {
    /// The excerpt of `source` (named `name`) showing `spans`, which are byte ranges of the
    /// source (clamped to it).
    pub fn new(name: &str, source: &'s str, index: &LineIndex, spans: &[Range<usize>]) -> Self {
        // The empty "line" after a final line ending is no context line (miette shows none).
        let mut last_line = index.len() - 1;
        if last_line > 0 && index.range(last_line).is_empty() {
            last_line -= 1;
        }
        // Each label, clamped to the text and to char boundaries, and shortened to its first line
        // if it runs over many.
        let spans: Vec<Range<usize>> = spans
            .iter()
            .map(|s| {
                let start = floor_char_boundary(source, s.start);
                let mut end = floor_char_boundary(source, s.end.max(start));
                let first = index.line_of(start);
                let last = index.line_of(end.saturating_sub(1).max(start));
                if last > first + MAX_LABEL_LINES {
                    end = index.range(first).end.max(start);
                }
                start..end
            })
            .collect();
        // The line intervals to show, merged when close.
        let mut intervals: Vec<(usize, usize)> = spans
            .iter()
            .map(|s| {
                let first = index.line_of(s.start);
                let last = index.line_of(s.end.saturating_sub(1).max(s.start));
                (first.saturating_sub(CONTEXT), (last + CONTEXT).min(last_line).max(last))
            })
            .collect();
        intervals.sort_unstable();
        let mut groups: Vec<(usize, usize)> = Vec::new();
        for (a, b) in intervals {
            match groups.last_mut() {
                Some(g) if a <= g.1 + 1 + GAP => g.1 = g.1.max(b),
                _ => groups.push((a, b)),
            }
        }
        // The points each line must keep in view: the labels' ends.
        let points: Vec<usize> = spans.iter().flat_map(|s| [s.start, s.end]).collect();
        let mut text = String::new();
        let mut lines = Vec::new();
        for (g, &(a, b)) in groups.iter().enumerate() {
            for number in a..=b {
                let range = index.range(number);
                let here: Vec<usize> = points
                    .iter()
                    .copied()
                    .filter(|&p| p >= range.start && p <= range.end)
                    .collect();
                let start = text.len();
                let pieces = clip(source, range.clone(), &here, &mut text);
                lines.push(Line {
                    number,
                    group: g,
                    orig_start: range.start,
                    text: start..text.len(),
                    pieces,
                });
                text.push('\n');
            }
        }
        let mut excerpt = Excerpt {
            name: name.to_string(),
            source,
            text,
            lines,
            labels: Vec::new(),
        };
        excerpt.labels = spans
            .iter()
            .map(|s| {
                let start = excerpt.to_text(index, s.start, false);
                let end = if s.end == s.start {
                    start
                } else {
                    excerpt.to_text(index, s.end, true).max(start)
                };
                start..end
            })
            .collect();
        excerpt
    }

    /// Where a source offset is in the text; an offset in a cut part goes to the nearest kept
    /// piece's edge (the end of the previous piece for the end of a label, else the start of
    /// the next).
    fn to_text(&self, index: &LineIndex, offset: usize, is_end: bool) -> usize {
        let number = index.line_of(offset);
        let Some(line) = self.lines.iter().find(|l| l.number == number) else {
            return 0;
        };
        let mut best = line.text.end;
        for (i, p) in line.pieces.iter().enumerate() {
            if offset < p.orig.start {
                best = if is_end && i > 0 {
                    let q = &line.pieces[i - 1];
                    q.at + q.orig.len()
                } else {
                    p.at
                };
                break;
            }
            if offset <= p.orig.end {
                best = p.at + (offset - p.orig.start);
                break;
            }
        }
        best.min(line.text.end)
    }

    /// The line of the excerpt holding text offset `at`.
    fn line_at(&self, at: usize) -> Option<usize> {
        let i = self.lines.partition_point(|l| l.text.start <= at).checked_sub(1)?;
        (at <= self.lines[i].text.end).then_some(i)
    }

    /// The 0-based column in the source of text offset `at` (in characters).
    fn source_column(&self, line: &Line, at: usize) -> usize {
        let mut orig = line.orig_start;
        for p in &line.pieces {
            if at < p.at {
                break;
            }
            orig = p.orig.start + (at - p.at).min(p.orig.len());
        }
        let orig = floor_char_boundary(self.source, orig);
        self.source[line.orig_start.min(orig)..orig].chars().count()
    }
}

/// Appends the shown part of the source line `range` to `text` and returns its pieces: the whole
/// line if it is short, else windows around `points` joined by an ellipsis (the first characters
/// if there is no point on the line).
fn clip(source: &str, range: Range<usize>, points: &[usize], text: &mut String) -> Vec<Piece> {
    let line = &source[range.clone()];
    // Only lines of more than MAX_LINE_CHARS characters are clipped: count no further.
    if line.len() <= MAX_LINE_CHARS || line.chars().nth(MAX_LINE_CHARS).is_none() {
        let at = text.len();
        text.push_str(line);
        return vec![Piece { orig: range, at }];
    }
    // The byte offset (in the line) `n` characters before or after byte `p`.
    let back = |p: usize, n: usize| line[..p].char_indices().rev().nth(n - 1).map_or(0, |(i, _)| i);
    let ahead = |p: usize, n: usize| line[p..].char_indices().nth(n).map_or(line.len(), |(i, _)| p + i);
    let mut windows: Vec<(usize, usize)> = if points.is_empty() {
        vec![(0, ahead(0, BEFORE + AFTER))]
    } else {
        points
            .iter()
            .map(|&p| {
                let p = floor_char_boundary(line, p - range.start);
                (back(p, BEFORE), ahead(p, AFTER))
            })
            .collect()
    };
    windows.sort_unstable();
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for (a, b) in windows {
        match merged.last_mut() {
            Some(m) if a <= m.1 => m.1 = m.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    let mut pieces = Vec::new();
    for (i, &(a, b)) in merged.iter().enumerate() {
        // Windows that were not merged have a gap between them.
        if i > 0 {
            text.push_str(" … ");
        } else if a > 0 {
            text.push_str(ELLIPSIS);
        }
        pieces.push(Piece {
            orig: range.start + a..range.start + b,
            at: text.len(),
        });
        text.push_str(&line[a..b]);
    }
    if merged.last().is_some_and(|&(_, b)| b < line.len()) {
        text.push_str(ELLIPSIS);
    }
    pieces
}

impl SourceCode for Excerpt<'_> {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let start = span.offset();
        let end = start + span.len();
        let first = self.line_at(start).ok_or(MietteError::OutOfBounds)?;
        let last = self
            .line_at(end.saturating_sub(1).max(start))
            .ok_or(MietteError::OutOfBounds)?;
        let group = self.lines[first].group;
        // A span across two groups cannot be shown in one snippet: miette then draws two.
        if self.lines[last].group != group {
            return Err(MietteError::OutOfBounds);
        }
        let mut a = first;
        while a > 0 && a + before > first && self.lines[a - 1].group == group {
            a -= 1;
        }
        let mut b = last;
        while b + 1 < self.lines.len() && b < last + after && self.lines[b + 1].group == group {
            b += 1;
        }
        let from = self.lines[a].text.start;
        let to = self.lines[b].text.end + 1;
        let column = if before == 0 {
            self.source_column(&self.lines[first], start)
        } else {
            0
        };
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            &self.text.as_bytes()[from..to],
            (from, to - from).into(),
            self.lines[a].number,
            column,
            // miette merges a label into the snippet before it when this count reaches it; the
            // merge is then refused above for labels of different groups.
            usize::MAX / 4,
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_line_endings_end_lines() {
        for (text, eol) in [("ab\ncd\nef", 1), ("ab\r\ncd\r\nef", 2), ("ab\rcd\ref", 1)] {
            let index = LineIndex::new(text);
            assert_eq!(index.len(), 3, "{text:?}");
            assert_eq!(index.line_col(text, 0), (1, 1));
            assert_eq!(index.line_col(text, 2 + eol + 1), (2, 2), "{text:?}");
            assert_eq!(index.line_col(text, 100), (3, 3));
            assert_eq!(&text[index.range(1)], "cd");
        }
    }

    #[test]
    fn short_lines_are_kept_whole() {
        let src = "a = 1\nbb = 2\nc = 3\n";
        let index = LineIndex::new(src);
        let bb = 6..8;
        let e = Excerpt::new("f", src, &index, std::slice::from_ref(&bb));
        assert_eq!(e.text, "a = 1\nbb = 2\nc = 3\n");
        assert_eq!(&e.text[e.labels[0].clone()], "bb");
    }

    #[test]
    fn long_lines_are_clipped_around_each_label() {
        let src = format!("{}key{}other{}", "x ".repeat(5000), " ".repeat(3000), "y".repeat(9000));
        let index = LineIndex::new(&src);
        let key = 10_000..10_003;
        let other = 13_003..13_008;
        let e = Excerpt::new("f", &src, &index, &[key, other]);
        // Two windows, each widened by its label's length (the end is kept in view too).
        assert!(e.text.chars().count() < 2 * (BEFORE + AFTER + 5) + 10, "{}", e.text);
        assert!(e.text.starts_with(ELLIPSIS) && e.text.trim_end().ends_with(ELLIPSIS));
        assert_eq!(&e.text[e.labels[0].clone()], "key");
        assert_eq!(&e.text[e.labels[1].clone()], "other");
        let line = &e.lines[0];
        assert_eq!(e.source_column(line, e.labels[1].start), 13_003);
    }

    #[test]
    fn far_apart_labels_are_separate_groups() {
        let src: String = (0..100).map(|i| format!("k{i} = 1\n")).collect();
        let index = LineIndex::new(&src);
        let a = index.range(2).start;
        let b = index.range(80).start;
        let e = Excerpt::new("f", &src, &index, &[a..a + 2, b..b + 3]);
        assert_eq!(e.lines.len(), 6);
        assert_eq!(e.lines[2].group, 0);
        assert_eq!(e.lines[3].group, 1);
        assert_eq!(&e.text[e.labels[1].clone()], "k80");
    }
}
