//! The bytes of a case file before the grammar sees them: the UTF-8 check and the line endings.
//!
//! A case file is UTF-8 text whose lines end with `\n`, `\r\n` or a lone `\r` (old Mac files);
//! the three may even be mixed. Positions in messages count lines with all three. `hst fmt`
//! writes the line ending the file uses first, so a file keeps its style.

use std::borrow::Cow;

use super::diagnostic::{Diagnostic, Kind};

/// A file that is not UTF-8: where the first bad byte is, and the text to show it in.
#[derive(Clone, Debug)]
pub struct NotUtf8 {
    /// The file with every invalid sequence replaced by `�`, for rendering.
    pub lossy: String,
    /// An [`Kind::Encoding`] error at the first invalid byte.
    pub diagnostic: Diagnostic,
}

/// The text of a file's bytes, or where they stop being UTF-8.
///
/// # Errors
/// [`NotUtf8`] at the first byte that does not belong to a UTF-8 sequence. The text before it is
/// valid, so its offset, line and column are the same in [`NotUtf8::lossy`] as in the file.
pub fn decode(bytes: Vec<u8>) -> Result<String, NotUtf8> {
    match String::from_utf8(bytes) {
        Ok(s) => Ok(s),
        Err(e) => {
            let bytes = e.as_bytes();
            let at = e.utf8_error().valid_up_to();
            let bad = e.utf8_error().error_len().unwrap_or(bytes.len() - at);
            let shown: Vec<String> = bytes[at..at + bad].iter().map(|b| format!("0x{b:02X}")).collect();
            let lossy = String::from_utf8_lossy(bytes).into_owned();
            // In the lossy text the bad bytes are one `�` (3 bytes).
            let width = lossy[at..].chars().next().map_or(0, char::len_utf8);
            let diagnostic = Diagnostic::new(
                Kind::Encoding,
                format!("the file is not UTF-8 text: byte {} here", shown.join(" ")),
                at..at + width,
                "not UTF-8",
            )
            .with_help(
                "case files are UTF-8; convert it, e.g. `iconv -f latin1 -t utf-8 FILE`, or remove the character",
            );
            Err(NotUtf8 { lossy, diagnostic })
        }
    }
}

/// How a file's lines end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineEnding {
    /// `\n` (Unix, and what `hst fmt` writes for a file with no line ending).
    Lf,
    /// `\r\n` (Windows).
    CrLf,
    /// A lone `\r` (classic Mac OS).
    Cr,
}

impl LineEnding {
    /// The line ending of a text: that of its first line (LF if it has a single line).
    pub fn of(text: &str) -> LineEnding {
        let bytes = text.as_bytes();
        match bytes.iter().position(|&b| b == b'\n' || b == b'\r') {
            Some(i) if bytes[i] == b'\n' => LineEnding::Lf,
            Some(i) if bytes.get(i + 1) == Some(&b'\n') => LineEnding::CrLf,
            Some(_) => LineEnding::Cr,
            None => LineEnding::Lf,
        }
    }

    /// The characters that end a line.
    pub fn as_str(self) -> &'static str {
        match self {
            LineEnding::Lf => "\n",
            LineEnding::CrLf => "\r\n",
            LineEnding::Cr => "\r",
        }
    }

    /// `text`, whose lines end with `\n` (as the formatter writes), with this line ending.
    pub fn apply(self, text: &str) -> Cow<'_, str> {
        match self {
            LineEnding::Lf => Cow::Borrowed(text),
            _ => Cow::Owned(text.replace('\n', self.as_str())),
        }
    }
}

/// `source` with every lone `\r` turned into `\n`. The bytes keep their offsets, so spans into
/// the result are spans into `source`; the parser then needs to know only `\n` (a `\r` before a
/// `\n` is blank space to it).
pub fn lone_cr_to_lf(source: &str) -> Cow<'_, str> {
    let bytes = source.as_bytes();
    let lone = |i: usize| bytes[i] == b'\r' && bytes.get(i + 1) != Some(&b'\n');
    if !(0..bytes.len()).any(lone) {
        return Cow::Borrowed(source);
    }
    let out: Vec<u8> = (0..bytes.len())
        .map(|i| if lone(i) { b'\n' } else { bytes[i] })
        .collect();
    // Only an ASCII byte was replaced by another.
    Cow::Owned(String::from_utf8(out).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_utf8_is_located_at_its_first_bad_byte() {
        let e = decode(b"case \"x\"\nspan = 12 m \xff\xfe\n".to_vec()).unwrap_err();
        assert_eq!(e.diagnostic.kind, Kind::Encoding);
        let at = e.diagnostic.offset();
        assert_eq!(crate::dsl::diagnostic::line_col(&e.lossy, at), (2, 13));
        assert!(e.diagnostic.message.contains("0xFF"), "{}", e.diagnostic.message);
        assert_eq!(decode(b"ok \xc3\xa9".to_vec()).unwrap(), "ok é");
    }

    #[test]
    fn a_truncated_sequence_at_the_end_is_reported() {
        let e = decode(b"a = 1 \xc3".to_vec()).unwrap_err();
        assert_eq!(e.diagnostic.offset(), 6);
    }

    #[test]
    fn line_endings_are_detected_and_applied() {
        assert_eq!(LineEnding::of("a\nb\r\n"), LineEnding::Lf);
        assert_eq!(LineEnding::of("a\r\nb\n"), LineEnding::CrLf);
        assert_eq!(LineEnding::of("a\rb"), LineEnding::Cr);
        assert_eq!(LineEnding::of("a"), LineEnding::Lf);
        assert_eq!(LineEnding::CrLf.apply("a\nb\n"), "a\r\nb\r\n");
        assert_eq!(LineEnding::Cr.apply("a\nb\n"), "a\rb\r");
    }

    #[test]
    fn lone_carriage_returns_become_newlines_in_place() {
        assert_eq!(lone_cr_to_lf("a\rb\r\nc\r"), "a\nb\r\nc\n");
        assert!(matches!(lone_cr_to_lf("a\r\nb"), Cow::Borrowed(_)));
    }
}
