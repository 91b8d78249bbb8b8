//! hst: vibration of railway bridges under high-speed trains (multibody train, finite-element
//! track and bridge, boundary-element soil). See ARCHITECTURE.md for the pipeline.

// Negated comparisons are deliberate: `!(x > 0.0)` is true for NaN, which must be rejected too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod bem;
pub mod bridge;
pub mod case;
pub mod cli;
pub mod dsl;
pub mod eurocode;
pub mod excitation;
pub mod fem;
pub mod foundation;
pub mod interaction;
pub mod output;
pub mod signal;
pub mod train;
pub mod vec3;
pub mod verify;

/// The test of an error's message: a sentence for users, no Debug output.
#[cfg(test)]
pub(crate) mod error_text {
    /// Asserts that `text`, an error's `Display`, reads as a sentence and shows nothing of its
    /// `Debug` text `debug`: not empty, no braces or double quotes, no CamelCase word, and not
    /// the variant name that `debug` starts with (a number written `NaN` is no CamelCase).
    pub fn assert_sentence(text: &str, debug: &str) {
        assert!(!text.trim().is_empty(), "the message of {debug} is empty");
        assert!(!text.contains(['{', '}', '"']), "Debug artefacts in `{text}` ({debug})");
        let words = || text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'));
        for word in words().filter(|w| *w != "NaN") {
            let camel = word
                .as_bytes()
                .windows(2)
                .any(|w| w[0].is_ascii_lowercase() && w[1].is_ascii_uppercase());
            assert!(!camel, "CamelCase `{word}` in `{text}` ({debug})");
        }
        let variant: String = debug.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        assert!(
            !words().any(|w| w == variant),
            "the variant name `{variant}` in `{text}`"
        );
    }
}
