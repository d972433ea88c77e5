//! A reader for the INI files of Stellarium's Scenery3d (`scenery3d.ini`, `viewpoints.ini`).
//!
//! Stellarium reads them with its own `StelIniFormat` parser, which is close to Qt's INI format:
//! `[section]` headers, `key = value` lines, keys case-sensitive as written, the last of
//! duplicate keys winning. This reader accepts what both accept:
//! - whole-line comments starting with `;` or `#`, and inline comments that start with ` ;` or
//!   ` #` (a `;` or `#` after white space) in unquoted values, so HTML entities such as `&deg;`
//!   in descriptions survive as they do in Stellarium;
//! - values in double quotes, with the escapes `\"`, `\\`, `\n`, `\t`, `\r`, `\0`; an unquoted
//!   value keeps its backslashes (Windows paths), as Stellarium's parser does;
//! - LF, CRLF and CR line ends and a UTF-8 byte-order mark; invalid UTF-8 is replaced.
//!
//! Lines that are neither give a warning naming the line.

use crate::diag::{Diagnostic, Warnings};

/// One `key = value` line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// The key as written (case kept).
    pub key: String,
    /// The value after unquoting.
    pub value: String,
    /// 1-based line of the entry.
    pub line: u32,
    /// 1-based column where the value starts.
    pub value_col: u32,
}

/// One `[section]` (the entries before the first header are in a section named "").
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Section {
    /// The name between the brackets.
    pub name: String,
    /// 1-based line of the header (0 for the implicit first section).
    pub line: u32,
    /// The entries in file order (duplicates included; lookups take the last).
    pub entries: Vec<Entry>,
}

/// A parsed INI document.
#[derive(Debug, Clone, Default)]
pub struct Ini {
    /// The file as the user would name it, for messages.
    pub file: String,
    /// Sections in file order; a section that appears twice is merged into the first.
    pub sections: Vec<Section>,
}

impl Ini {
    /// Parses `bytes` (the content of `file`); problems become warnings, never errors.
    pub fn parse(file: &str, bytes: &[u8], warnings: &mut Warnings) -> Ini {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let text = String::from_utf8_lossy(bytes);
        let mut ini = Ini { file: file.to_string(), sections: vec![Section::default()] };
        let mut current = 0usize;
        for (idx, raw) in split_lines(&text).enumerate() {
            let line_no = (idx + 1) as u32;
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed.starts_with(';') || trimmed.starts_with('#') {
                continue;
            }
            if trimmed.starts_with('[') {
                match trimmed.find(']') {
                    Some(end) => {
                        let name = trimmed[1..end].trim().to_string();
                        current = match ini.sections.iter().position(|s| s.name == name) {
                            Some(i) => i,
                            None => {
                                ini.sections.push(Section { name, line: line_no, entries: Vec::new() });
                                ini.sections.len() - 1
                            }
                        };
                    }
                    None => warnings.push(Diagnostic::warning(
                        file,
                        Some(line_no),
                        Some(1),
                        format!("section header `{}` has no closing `]`; line ignored", shorten(trimmed)),
                    )),
                }
                continue;
            }
            let Some(eq) = raw.find('=') else {
                warnings.push(Diagnostic::warning(
                    file,
                    Some(line_no),
                    Some(1),
                    format!("line `{}` is not `key = value`; ignored", shorten(trimmed)),
                ));
                continue;
            };
            let key = raw[..eq].trim().to_string();
            if key.is_empty() {
                warnings.push(Diagnostic::warning(file, Some(line_no), Some(1), "entry without a key; ignored"));
                continue;
            }
            let after = &raw[eq + 1..];
            let lead = after.len() - after.trim_start().len();
            let value_col = (eq + 1 + lead + 1) as u32;
            let value = match unquote(after.trim()) {
                Ok(v) => v,
                Err(msg) => {
                    warnings.push(Diagnostic::warning(file, Some(line_no), Some(value_col), msg));
                    after.trim().to_string()
                }
            };
            ini.sections[current].entries.push(Entry { key, value, line: line_no, value_col });
        }
        ini
    }

    /// The section named `name`, if present.
    pub fn section(&self, name: &str) -> Option<&Section> {
        self.sections.iter().find(|s| s.name == name)
    }

    /// The last entry `key` in section `section`.
    pub fn get(&self, section: &str, key: &str) -> Option<&Entry> {
        self.section(section)?.get(key)
    }
}

impl Section {
    /// The last entry named `key` (case-sensitive, as Stellarium).
    pub fn get(&self, key: &str) -> Option<&Entry> {
        self.entries.iter().rev().find(|e| e.key == key)
    }
}

/// Splits on LF, CRLF and lone CR.
fn split_lines(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = text;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        match rest.find(['\n', '\r']) {
            Some(i) => {
                let line = &rest[..i];
                let skip = if rest[i..].starts_with("\r\n") { 2 } else { 1 };
                rest = &rest[i + skip..];
                Some(line)
            }
            None => {
                let line = rest;
                rest = "";
                Some(line)
            }
        }
    })
}

/// Removes quotes and escapes from a quoted value, or an inline comment from an unquoted one.
fn unquote(v: &str) -> Result<String, String> {
    if let Some(inner) = v.strip_prefix('"') {
        let mut out = String::with_capacity(inner.len());
        let mut chars = inner.chars();
        while let Some(c) = chars.next() {
            match c {
                '"' => {
                    let rest: String = chars.collect();
                    let rest = rest.trim();
                    if !rest.is_empty() && !rest.starts_with(';') && !rest.starts_with('#') {
                        return Err(format!("text `{}` after the closing quote ignored", shorten(rest)));
                    }
                    return Ok(out);
                }
                '\\' => match chars.next() {
                    Some('n') => out.push('\n'),
                    Some('t') => out.push('\t'),
                    Some('r') => out.push('\r'),
                    Some('0') => out.push('\0'),
                    Some(other) => out.push(other),
                    None => return Err("value ends inside an escape".to_string()),
                },
                c => out.push(c),
            }
        }
        Err(format!("quoted value `{}` has no closing quote; taken as written", shorten(v)))
    } else {
        // An inline comment starts at ` ;` or ` #` (white space before it).
        let bytes = v.as_bytes();
        for i in 1..bytes.len() {
            if (bytes[i] == b';' || bytes[i] == b'#') && (bytes[i - 1] == b' ' || bytes[i - 1] == b'\t') {
                return Ok(v[..i].trim_end().to_string());
            }
        }
        Ok(v.to_string())
    }
}

/// The first 60 characters of `s`, for messages.
pub(crate) fn shorten(s: &str) -> String {
    let mut out: String = s.chars().take(60).collect();
    if s.chars().count() > 60 {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> (Ini, Warnings) {
        let mut w = Warnings::default();
        (Ini::parse("t.ini", s.as_bytes(), &mut w), w)
    }

    #[test]
    fn sections_keys_comments() {
        let (ini, w) = parse(
            "\u{feff}; comment\r\n[model]\r\nname = Test scene ; inline\r\n# another\r\nscenery=a.obj\r\nscenery=b.obj\r[coord]\rorig_E=12.5\n",
        );
        assert!(w.is_empty(), "{:?}", w.to_strings());
        assert_eq!(ini.get("model", "name").map(|e| e.value.as_str()), Some("Test scene"));
        assert_eq!(ini.get("model", "scenery").map(|e| e.value.as_str()), Some("b.obj"));
        assert_eq!(ini.get("coord", "orig_E").map(|e| e.line), Some(8));
        assert_eq!(ini.get("model", "Name"), None, "keys are case-sensitive");
    }

    #[test]
    fn quotes_escapes_and_html() {
        let (ini, _) =
            parse("[a]\nq=\"x \\\"y\\\" \\\\ z\"\nhtml=10&deg; and &amp;\npath=C:\\models\\tex.png\nk=\"a;b\"\n");
        assert_eq!(ini.get("a", "q").map(|e| e.value.as_str()), Some("x \"y\" \\ z"));
        assert_eq!(ini.get("a", "html").map(|e| e.value.as_str()), Some("10&deg; and &amp;"));
        assert_eq!(ini.get("a", "path").map(|e| e.value.as_str()), Some("C:\\models\\tex.png"));
        assert_eq!(ini.get("a", "k").map(|e| e.value.as_str()), Some("a;b"));
    }

    #[test]
    fn bad_lines_are_warnings_with_places() {
        let (_, w) = parse("[a\nnot an entry\n=x\nq=\"open\n");
        let s = w.to_strings();
        assert_eq!(s.len(), 4, "{s:?}");
        assert!(s[0].starts_with("t.ini:1:1: "), "{}", s[0]);
        assert!(s[1].starts_with("t.ini:2:1: "), "{}", s[1]);
        assert!(s[3].starts_with("t.ini:4:3: "), "{}", s[3]);
    }
}
