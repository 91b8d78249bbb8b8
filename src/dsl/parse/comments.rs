//! The placing of comments onto the items they belong to: trailing, above the next item, on a
//! block's `{` line, or at a block's end.

use super::scan;
use crate::dsl::ast::*;
use crate::dsl::snippet::LineIndex;

/// A comment found in the source: its span (from `#`) and its text after the `#`.
struct Comment {
    start: usize,
    text: String,
}

/// Finds comments, skipping `#` inside strings.
fn scan_comments(source: &str) -> Vec<Comment> {
    let mut out = Vec::new();
    scan(
        source,
        source.len(),
        |_, _| {},
        |start, end| {
            out.push(Comment {
                start,
                text: source[start + 1..end].trim_end().to_string(),
            });
        },
    );
    out
}

fn same_line(lines: &LineIndex, a: usize, b: usize) -> bool {
    lines.line_of(a) == lines.line_of(b)
}

fn has_blank_line(text: &str) -> bool {
    let mut lines = text.split('\n');
    lines.next();
    let mut rest: Vec<&str> = lines.collect();
    rest.pop();
    rest.iter().any(|l| l.trim().is_empty())
}

/// Places each comment on the item it belongs to: a comment on the line where an item ends is
/// its trailing comment; a comment on the line of a block's `{` is the block's open comment; any
/// other comment goes above the next item of the same block, or to the block's end comments.
/// Comments inside a value (a list over several lines) go above its item.
pub(super) fn attach_comments(source: &str, file: &mut File) {
    let comments = scan_comments(source);
    let mut it = comments.into_iter().peekable();
    let mut end = Vec::new();
    let lines = LineIndex::new(source);
    let ctx = Attach { source, lines: &lines };
    attach_in(&ctx, &mut file.items, &mut end, None, 0, source.len(), &mut it);
    file.end_comments = end;
}

/// The text comments are attached in, and its lines.
struct Attach<'a> {
    source: &'a str,
    lines: &'a LineIndex,
}

fn attach_in(
    ctx: &Attach,
    items: &mut [Item],
    end_comments: &mut Vec<String>,
    mut open_comment: Option<&mut Option<String>>,
    container_start: usize,
    container_end: usize,
    comments: &mut std::iter::Peekable<std::vec::IntoIter<Comment>>,
) {
    let source = ctx.source;
    let lines = ctx.lines;
    let mut prev_end = container_start;
    let mut pending: Vec<String> = Vec::new();
    let mut pending_start: Option<usize> = None;
    for item in items.iter_mut() {
        while let Some(c) = comments.peek() {
            if c.start >= item.span.start {
                break;
            }
            let Some(c) = comments.next() else { break };
            if let Some(slot) = open_comment.as_deref_mut()
                && slot.is_none()
                && pending.is_empty()
                && same_line(lines, container_start, c.start)
            {
                *slot = Some(c.text);
                prev_end = c.start;
                continue;
            }
            if pending.is_empty() {
                pending_start = Some(c.start);
            }
            pending.push(c.text);
        }
        let lead_start = pending_start.unwrap_or(item.span.start);
        item.blank_before = has_blank_line(&source[prev_end.min(lead_start)..lead_start]);
        item.comments_before = std::mem::take(&mut pending);
        pending_start = None;
        if let ItemKind::Block(b) = &mut item.kind {
            let inner_start = b.open_span.end;
            let inner_end = item.span.end.saturating_sub(1);
            attach_in(
                ctx,
                &mut b.items,
                &mut b.end_comments,
                Some(&mut b.open_comment),
                inner_start,
                inner_end,
                comments,
            );
        } else {
            // Comments inside a multi-line value stay with the item, above it.
            while let Some(c) = comments.peek() {
                if c.start >= item.span.end {
                    break;
                }
                if let Some(c) = comments.next() {
                    item.comments_before.push(c.text);
                }
            }
        }
        if let Some(c) = comments.peek()
            && c.start < container_end
            && same_line(lines, item.span.end, c.start)
            && let Some(c) = comments.next()
        {
            item.trailing_comment = Some(c.text);
        }
        prev_end = item.span.end;
    }
    // Comments after the last item, up to the end of this container.
    while let Some(c) = comments.peek() {
        if c.start >= container_end {
            break;
        }
        if let Some(c) = comments.next() {
            if let Some(slot) = open_comment.as_deref_mut()
                && items.is_empty()
                && slot.is_none()
                && same_line(lines, container_start, c.start)
            {
                *slot = Some(c.text);
                continue;
            }
            end_comments.push(c.text);
        }
    }
    end_comments.splice(0..0, pending);
}
