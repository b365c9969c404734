//! The syntax layer: lrc's text languages parsed into plain values.
//!
//! A key design decision is that the pest parse tree never leaves this
//! module: each language returns its own small AST of owned strings with
//! byte offsets into the source, and a syntax error is already a located
//! [`Diagnostic`]. The passes after it (the
//! demonstration checker, the rule tables) know nothing of pest, so
//! a grammar can change without touching them.

pub mod demo;
pub mod rules;

use crate::diag::{Diagnostic, Source};

/// A word of the source and the byte offset where it starts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Word {
    pub text: String,
    pub offset: usize,
}

/// A pest error as a diagnostic at its position, the expected items named
/// by `describe` (rules it gives no name are left out).
pub(crate) fn pest_diagnostic<R: pest::RuleType>(
    source: &Source,
    error: pest::error::Error<R>,
    describe: impl Fn(R) -> Option<&'static str>,
) -> Diagnostic {
    let offset = match error.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let message = match &error.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => {
            let mut names: Vec<&str> = positives.iter().filter_map(|r| describe(*r)).collect();
            names.sort_unstable();
            names.dedup();
            match names.as_slice() {
                [] => "syntax error".to_string(),
                [one] => format!("syntax error: expected {one}"),
                [init @ .., last] => {
                    format!("syntax error: expected {} or {last}", init.join(", "))
                }
            }
        }
        pest::error::ErrorVariant::CustomError { message } => format!("syntax error: {message}"),
    };
    let found = match source.text[offset.min(source.text.len())..].chars().next() {
        None => "the end of the file".to_string(),
        Some('\n') | Some('\r') => "the end of the line".to_string(),
        Some('\u{feff}') => "a byte-order mark (U+FEFF)".to_string(),
        // A character that shows as nothing (or moves the text around) is
        // named by its code point.
        Some(c) if invisible(c) => format!("the invisible character U+{:04X}", c as u32),
        Some(c) => format!("`{c}`"),
    };
    Diagnostic::at(source, offset, format!("{message}, found {found}"))
}

/// Whether `c` shows as nothing, or changes how the text around it shows:
/// control characters, the bidirectional controls, zero-width characters,
/// line and paragraph separators.
fn invisible(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061c}'
                | '\u{200b}'..='\u{200f}'
                | '\u{2028}'..='\u{202e}'
                | '\u{2060}'..='\u{2069}'
                | '\u{feff}'
        )
}
