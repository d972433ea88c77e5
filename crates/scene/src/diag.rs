//! Diagnostics (warnings and errors that name a place in a file) and the crate's error type.
//!
//! Every message about input data says where it came from: `FILE:LINE:COL: message`, with the
//! line and column 1-based (the column counts bytes of the line), or less where less is known.

use std::fmt;

/// How serious a [`Diagnostic`] is. Warnings never stop a load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The input was accepted, perhaps with a repair (a skipped face, a default value).
    Warning,
    /// The input cannot be used.
    Error,
}

/// A message about a place in an input file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// Warning or error.
    pub severity: Severity,
    /// The file as the user would name it (a path, or `builtin:ID/FILE` for built-in scenes).
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<u32>,
    /// 1-based byte column within the line, when known.
    pub col: Option<u32>,
    /// What is wrong, naming the offending value.
    pub message: String,
}

impl Diagnostic {
    /// A warning at `file:line:col`.
    pub fn warning(file: impl Into<String>, line: Option<u32>, col: Option<u32>, message: impl Into<String>) -> Self {
        Diagnostic { severity: Severity::Warning, file: file.into(), line, col, message: message.into() }
    }

    /// An error at `file:line:col`.
    pub fn error(file: impl Into<String>, line: Option<u32>, col: Option<u32>, message: impl Into<String>) -> Self {
        Diagnostic { severity: Severity::Error, file: file.into(), line, col, message: message.into() }
    }
}

impl fmt::Display for Diagnostic {
    /// `FILE:LINE:COL: message`, dropping the parts that are unknown.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.col {
                write!(f, ":{col}")?;
            }
        }
        write!(f, ": {}", self.message)
    }
}

/// The most characters of a token or a line a message quotes ([`quote`]).
pub const QUOTE_CHARS: usize = 80;

/// `text` as a message quotes it: at most [`QUOTE_CHARS`] characters, then `…`.
pub fn quote(text: &str) -> String {
    match text.char_indices().nth(QUOTE_CHARS) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_string(),
    }
}

/// Bytes as a message quotes them: invalid UTF-8 replaced, at most [`QUOTE_CHARS`] characters.
pub fn quote_bytes(bytes: &[u8]) -> String {
    // Four bytes per character at most: no need to decode more.
    quote(&String::from_utf8_lossy(&bytes[..bytes.len().min(QUOTE_CHARS * 4 + 4)]))
}

/// Errors of the scene crate. Each one names the file (and the place in it where known).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Input data that cannot be used, at a known place.
    #[error("{0}")]
    At(Diagnostic),
    /// A file could not be read. The operating system's error is part of the message and not
    /// also a `source`, so that printing the error with its causes does not say it twice.
    #[error("{path}: {error}")]
    Io {
        /// The file as the user would name it.
        path: String,
        /// The operating system's error.
        error: std::io::Error,
    },
}

impl Error {
    /// An error at `file:line:col`.
    pub fn at(file: impl Into<String>, line: Option<u32>, col: Option<u32>, message: impl Into<String>) -> Self {
        Error::At(Diagnostic::error(file, line, col, message))
    }

    /// What is wrong, without the file's name (for messages that name the file already).
    pub fn message(&self) -> String {
        match self {
            Error::At(d) => d.message.clone(),
            Error::Io { error, .. } => error.to_string(),
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A bounded list of warnings: the first [`Warnings::KEEP`] are kept in full, the rest counted,
/// so a file with a million bad lines cannot exhaust memory through its warnings.
#[derive(Debug, Clone, Default)]
pub struct Warnings {
    kept: Vec<Diagnostic>,
    suppressed: usize,
}

impl Warnings {
    /// How many warnings are kept in full.
    pub const KEEP: usize = 200;

    /// Adds a warning (or counts it once the list is full).
    pub fn push(&mut self, d: Diagnostic) {
        if self.kept.len() < Self::KEEP {
            self.kept.push(d);
        } else {
            self.suppressed += 1;
        }
    }

    /// Counts one warning that was dropped before it reached this list.
    pub fn count_suppressed(&mut self) {
        self.suppressed += 1;
    }

    /// Moves all warnings of `other` into `self`.
    pub fn extend(&mut self, other: Warnings) {
        for d in other.kept {
            self.push(d);
        }
        self.suppressed += other.suppressed;
    }

    /// The warnings kept in full, in the order they were found.
    pub fn kept(&self) -> &[Diagnostic] {
        &self.kept
    }

    /// How many further warnings were counted but not kept.
    pub fn suppressed(&self) -> usize {
        self.suppressed
    }

    /// True when there are no warnings at all.
    pub fn is_empty(&self) -> bool {
        self.kept.is_empty() && self.suppressed == 0
    }

    /// Every warning as the user reads it (`FILE:LINE:COL: message`), with a last line saying
    /// how many more were suppressed.
    pub fn to_strings(&self) -> Vec<String> {
        let mut v: Vec<String> = self.kept.iter().map(|d| d.to_string()).collect();
        if self.suppressed > 0 {
            v.push(format!("... and {} more warnings not shown", self.suppressed));
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn io_errors_say_the_os_error_once() {
        let e = Error::Io { path: "scene/big.png".into(), error: std::io::Error::from_raw_os_error(13) };
        // As `anyhow` prints it with `{:#}`: the message, then each source.
        let mut full = e.to_string();
        let mut src = std::error::Error::source(&e);
        while let Some(s) = src {
            full = format!("{full}: {s}");
            src = s.source();
        }
        assert_eq!(full.matches("os error 13").count(), 1, "{full}");
        assert!(full.starts_with("scene/big.png: "), "{full}");
        assert!(!e.message().contains("big.png"), "{}", e.message());
    }

    #[test]
    fn quotes_are_capped() {
        let long = "x".repeat(500);
        assert_eq!(quote(&long).chars().count(), QUOTE_CHARS + 1);
        assert_eq!(quote("short"), "short");
        assert_eq!(quote_bytes(&[b'a'; 1000]).chars().count(), QUOTE_CHARS + 1);
    }
}
