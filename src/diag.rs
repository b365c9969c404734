//! Diagnostics: what lrc says about bad input, as data.
//!
//! Passes make [`Diagnostic`]s (a place in a source file, a message, notes
//! such as the world drawn around a rejected move); only the binary renders
//! them. The rendering is plain text in the `file:line:col: error: …` form
//! that editors and CI logs understand, and it is stable, because the
//! bad-input corpus pins it with snapshots.

use std::fmt;

/// A place in a source file: 1-based line and column (in characters).
#[derive(Clone, Debug, PartialEq, Eq)]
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
            source_line: source.text.lines().nth(line - 1).map(str::to_string),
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
    pub text: String,
}

impl Source {
    pub fn new(path: impl Into<String>, text: impl Into<String>) -> Source {
        Source {
            path: path.into(),
            text: text.into(),
        }
    }

    /// The 1-based line and column (counted in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let col = self.text[line_start..offset].chars().count() + 1;
        (line, col)
    }
}

/// Bad input or usage: everything that makes lrc exit with code 2.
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
}

impl From<Diagnostic> for Error {
    fn from(d: Diagnostic) -> Error {
        Error::Input(vec![d])
    }
}

impl Error {
    pub fn usage(message: impl Into<String>) -> Error {
        Error::Usage(message.into())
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
    fn line_and_column_count_characters() {
        let s = Source::new("a.demo", "ab\nçd x\n");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(3), (2, 1));
        // 'ç' is two bytes but one column.
        assert_eq!(s.line_col(7), (2, 4));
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
