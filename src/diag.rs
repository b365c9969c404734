//! Diagnostics: what lrc says about bad input, as data.
//!
//! Passes make [`Diagnostic`]s (a place in a source file, a message, notes
//! such as the world drawn around a rejected move); only the binary renders
//! them. The rendering is plain text in the `file:line:col: error: …` form
//! that editors and CI logs understand, and it is stable, because the
//! bad-input corpus pins it with snapshots. [`Error`] tells bad input
//! (exit 2) from failures of lrc itself (solver, exit 3; internal, exit 4).

use std::fmt;

/// A place in a source file: 1-based line and column (in characters).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Location {
    pub path: String,
    pub line: usize,
    pub col: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.path, self.line, self.col)
    }
}

/// One complaint about an input file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Where; `None` for a whole-file complaint (the path alone is shown).
    pub location: Option<Location>,
    /// The file, always known.
    pub path: String,
    /// What is wrong, in one line.
    pub message: String,
    /// The offending source line, shown under the message with a caret.
    pub source_line: Option<String>,
    /// Further lines: a drawn world, a hint.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// A complaint about the file as a whole.
    pub fn file(path: impl Into<String>, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            location: None,
            path: path.into(),
            message: message.into(),
            source_line: None,
            notes: Vec::new(),
        }
    }

    /// A complaint at a byte offset of `source`.
    pub fn at(source: &Source, offset: usize, message: impl Into<String>) -> Diagnostic {
        let (line, col) = source.line_col(offset);
        Diagnostic {
            location: Some(Location {
                path: source.path.clone(),
                line,
                col,
            }),
            path: source.path.clone(),
            message: message.into(),
            source_line: lines(&source.text)
                .nth(line - 1)
                .map(|(_, l)| l.to_string()),
            notes: Vec::new(),
        }
    }

    /// Adds a note line (or block).
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Some(loc) => write!(f, "{loc}: error: {}", self.message)?,
            None => write!(f, "{}: error: {}", self.path, self.message)?,
        }
        if let (Some(src), Some(loc)) = (&self.source_line, &self.location) {
            let n = loc.line.to_string();
            let pad = " ".repeat(n.len());
            write!(f, "\n{pad} |\n{n} | {src}\n{pad} | ")?;
            write!(f, "{}^", " ".repeat(loc.col.saturating_sub(1)))?;
        }
        for note in &self.notes {
            for line in note.lines() {
                write!(f, "\n  = {line}")?;
            }
        }
        Ok(())
    }
}

/// The text of an input file and the name it is shown by.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Source {
    /// The path as the user gave it (or as found in a folder they gave).
    pub path: String,
    /// The text, without the byte-order mark (U+FEFF) a file may start
    /// with: offsets, lines and columns count from after it.
    pub text: String,
    /// Whether the file started with a byte-order mark, skipped in `text`.
    pub byte_order_mark: bool,
}

impl Source {
    pub fn new(path: impl Into<String>, text: impl Into<String>) -> Source {
        Source {
            path: path.into(),
            text: text.into(),
            byte_order_mark: false,
        }
    }

    /// A source read from a file's text: a leading byte-order mark is
    /// skipped (and remembered, so [`Source::file_text`] is the file).
    pub fn from_file_text(path: impl Into<String>, text: impl Into<String>) -> Source {
        let text: String = text.into();
        match text.strip_prefix('\u{feff}') {
            Some(rest) => Source {
                path: path.into(),
                text: rest.to_string(),
                byte_order_mark: true,
            },
            None => Source::new(path, text),
        }
    }

    /// The file's text as it was, byte-order mark included: what a hash of
    /// the input (provenance) covers.
    pub fn file_text(&self) -> std::borrow::Cow<'_, str> {
        if self.byte_order_mark {
            format!("\u{feff}{}", self.text).into()
        } else {
            self.text.as_str().into()
        }
    }

    /// The 1-based line and column (counted in characters) of a byte offset.
    /// Lines end as the readers' grammars end them: at `\n`, `\r\n` or a
    /// lone `\r` ([`lines`]).
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let bytes = self.text.as_bytes();
        let (mut line, mut line_start) = (1, 0);
        for (i, &b) in bytes[..offset].iter().enumerate() {
            let ends = b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
            if ends {
                line += 1;
                line_start = i + 1;
            }
        }
        let col = self.text[line_start..offset].chars().count() + 1;
        (line, col)
    }
}

/// The lines of `text` with the byte offset where each starts, without
/// their ends: a line ends at `\n`, `\r\n` or a lone `\r`, as in both of
/// lrc's grammars (pest's `NEWLINE`), so that a file with old Mac line ends
/// is counted as its reader reads it. A last line without an end is a line;
/// an empty text has none.
pub fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let bytes = text.as_bytes();
    let mut start = 0;
    std::iter::from_fn(move || {
        if start >= bytes.len() {
            return None;
        }
        let from = start;
        let mut i = from;
        while i < bytes.len() && bytes[i] != b'\n' && bytes[i] != b'\r' {
            i += 1;
        }
        let line = &text[from..i];
        start = match bytes.get(i) {
            Some(b'\r') if bytes.get(i + 1) == Some(&b'\n') => i + 2,
            Some(_) => i + 1,
            None => i,
        };
        Some((from, line))
    })
}

/// Why a command could not finish: bad input or usage (exit 2), or a
/// failure of lrc itself (exit 3 or 4). A command that ran and found a
/// failure (a failed episode, a difference) returns a value, not an error.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// One or more complaints about input files.
    #[error("{}", render_all(.0))]
    Input(Vec<Diagnostic>),
    /// A file that cannot be read or written.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// A bad flag or parameter, not tied to a file.
    #[error("{0}")]
    Usage(String),
    /// The command ran and found that it cannot do what it was asked on
    /// valid input (the planner: a start whose goal no sequence of legal
    /// moves reaches within its bounds). Exit 1, as a found failure.
    #[error("{0}")]
    Infeasible(String),
    /// A numerical solver gave up on valid input (clarabel did not solve a
    /// dual, faer found a system not positive definite).
    #[error("solver failure: {0}")]
    Solver(String),
    /// A broken invariant of lrc itself: a bug, never the input's fault.
    #[error("internal error (a bug in lrc): {0}")]
    Internal(String),
}

impl From<Diagnostic> for Error {
    fn from(d: Diagnostic) -> Error {
        Error::Input(vec![d])
    }
}

/// The exit code of a command that ran and found a failure.
pub const EXIT_FAILURE: u8 = 1;
/// The exit code of bad input or usage.
pub const EXIT_BAD_INPUT: u8 = 2;
/// The exit code of a numerical solver failure.
pub const EXIT_SOLVER: u8 = 3;
/// The exit code of an internal error.
pub const EXIT_INTERNAL: u8 = 4;

impl Error {
    pub fn usage(message: impl Into<String>) -> Error {
        Error::Usage(message.into())
    }

    pub fn solver(message: impl Into<String>) -> Error {
        Error::Solver(message.into())
    }

    pub fn internal(message: impl Into<String>) -> Error {
        Error::Internal(message.into())
    }

    /// The process exit code for this error: 1 for an infeasible task; 2
    /// for bad input, usage and files that cannot be read or written; 3 for
    /// a solver failure; 4 for an internal error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) | Error::Io { .. } | Error::Usage(_) => EXIT_BAD_INPUT,
            Error::Infeasible(_) => EXIT_FAILURE,
            Error::Solver(_) => EXIT_SOLVER,
            Error::Internal(_) => EXIT_INTERNAL,
        }
    }
}

fn render_all(ds: &[Diagnostic]) -> String {
    ds.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join("\n\n")
}

/// lrc's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_tell_bad_input_from_failures_of_lrc() {
        assert_eq!(Error::usage("x").exit_code(), 2);
        assert_eq!(Error::from(Diagnostic::file("a", "b")).exit_code(), 2);
        assert_eq!(Error::solver("no").exit_code(), 3);
        assert_eq!(Error::internal("bug").exit_code(), 4);
        assert_eq!(
            Error::solver("the dual did not solve").to_string(),
            "solver failure: the dual did not solve"
        );
    }

    #[test]
    fn line_and_column_count_characters() {
        let s = Source::new("a.demo", "ab\nçd x\n");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(3), (2, 1));
        // 'ç' is two bytes but one column.
        assert_eq!(s.line_col(7), (2, 4));
    }

    #[test]
    fn lines_end_at_lf_crlf_and_a_lone_cr() {
        // The same place, 2:5, whatever the line ends.
        for text in ["ab\nçd xy\n", "ab\r\nçd xy\r\n", "ab\rçd xy\r"] {
            let s = Source::new("a.demo", text);
            let at = text.find('y').unwrap();
            assert_eq!(s.line_col(at), (2, 5), "{text:?}");
            let d = Diagnostic::at(&s, at, "here");
            assert_eq!(d.source_line.as_deref(), Some("çd xy"), "{text:?}");
        }
        let split: Vec<_> = lines("a\rb\r\nc\n\nd").collect();
        assert_eq!(split, [(0, "a"), (2, "b"), (5, "c"), (7, ""), (8, "d")]);
        assert_eq!(lines("").count(), 0);
        assert_eq!(lines("x\n").collect::<Vec<_>>(), [(0, "x")]);
        // A CR right before the offset of its LF ends nothing yet.
        let s = Source::new("a", "ab\r\ncd");
        assert_eq!(s.line_col(3), (1, 4));
        assert_eq!(s.line_col(4), (2, 1));
    }

    #[test]
    fn rendering_points_at_the_column() {
        let s = Source::new("a.demo", "move A NNE\n");
        let d = Diagnostic::at(&s, 7, "unknown direction `NNE`").with_note("expected N, NE, …");
        assert_eq!(
            d.to_string(),
            "a.demo:1:8: error: unknown direction `NNE`\n  |\n1 | move A NNE\n  |        ^\n  = expected N, NE, …"
        );
    }
}
