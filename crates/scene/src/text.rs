//! Line handling shared by the small text formats (MTL): LF, CRLF and CR line ends and `\`
//! continuation lines.

use std::borrow::Cow;

/// Iterates logical lines as (1-based number of the first physical line, text). A line ending
/// in `\` is joined with the next one (the backslash replaced by a space).
pub fn logical_lines(text: &str) -> impl Iterator<Item = (u32, Cow<'_, str>)> {
    let mut rest = text;
    let mut line_no = 0u32;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let first = line_no + 1;
        let mut joined: Option<String> = None;
        loop {
            let (line, next) = match rest.find(['\n', '\r']) {
                Some(i) => {
                    let skip = if rest[i..].starts_with("\r\n") { 2 } else { 1 };
                    (&rest[..i], &rest[i + skip..])
                }
                None => (rest, ""),
            };
            rest = next;
            line_no += 1;
            let trimmed = line.trim_end();
            match (trimmed.strip_suffix('\\'), &mut joined) {
                (Some(body), j) if !rest.is_empty() => {
                    let j = j.get_or_insert_with(String::new);
                    j.push_str(body);
                    j.push(' ');
                }
                (_, Some(j)) => {
                    j.push_str(line);
                    return Some((first, Cow::Owned(std::mem::take(j))));
                }
                (_, None) => return Some((first, Cow::Borrowed(line))),
            }
        }
    })
}

/// Whether `bytes` look like UTF-16 text, and which kind ("UTF-16 little-endian with a
/// byte-order mark", ...): a byte-order mark, or, without one, text whose every other byte is
/// NUL (ASCII written as UTF-16). Scene files must be ASCII or UTF-8; this lets the loaders say
/// so instead of stumbling on the NULs.
pub fn utf16_kind(bytes: &[u8]) -> Option<&'static str> {
    match bytes {
        [0xFF, 0xFE, ..] => return Some("UTF-16 little-endian text (with a byte-order mark)"),
        [0xFE, 0xFF, ..] => return Some("UTF-16 big-endian text (with a byte-order mark)"),
        _ => {}
    }
    let head = &bytes[..bytes.len().min(4096) & !1];
    let pairs = head.len() / 2;
    if pairs < 2 {
        return None;
    }
    let zeros = |parity: usize| head.iter().skip(parity).step_by(2).filter(|b| **b == 0).count();
    let (even, odd) = (zeros(0), zeros(1));
    if odd * 10 >= pairs * 9 && even * 10 < pairs {
        Some("UTF-16 little-endian text (without a byte-order mark)")
    } else if even * 10 >= pairs * 9 && odd * 10 < pairs {
        Some("UTF-16 big-endian text (without a byte-order mark)")
    } else {
        None
    }
}

/// The message for a file that is UTF-16 text (see [`utf16_kind`]).
pub fn utf16_message(kind: &str) -> String {
    format!("the file is {kind}; scene files must be ASCII or UTF-8 (convert it, e.g. `iconv -f UTF-16 -t UTF-8`)")
}

/// The readable text of a scene's HTML description (description.<lang>.utf8, viewpoints'
/// descriptions): line breaks for `<br>`, `</p>`, `</li>` and `</h1…6>`, other tags dropped, the
/// common entities decoded, runs of blank lines collapsed. Not an HTML parser: enough for the
/// simple markup Stellarium's scenes use.
pub fn html_to_text(html: &str) -> String {
    let mut out = String::with_capacity(html.len());
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        out.push_str(&rest[..i]);
        let Some(j) = rest[i..].find('>') else {
            out.push_str(&rest[i..]);
            rest = "";
            break;
        };
        let tag = rest[i + 1..i + j].trim().to_ascii_lowercase();
        let name = tag.trim_start_matches('/').split(|c: char| c.is_whitespace() || c == '/').next().unwrap_or("");
        if matches!(name, "br" | "p" | "li" | "tr" | "div" | "h1" | "h2" | "h3" | "h4" | "h5" | "h6")
            && (name == "br" || tag.starts_with('/'))
        {
            out.push('\n');
        }
        rest = &rest[i + j + 1..];
    }
    out.push_str(rest);
    let decoded = out
        .replace("&nbsp;", " ")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&deg;", "°")
        .replace("&amp;", "&");
    let mut text = String::new();
    let mut blank = 0;
    for line in decoded.lines().map(str::trim) {
        if line.is_empty() {
            blank += 1;
            continue;
        }
        if !text.is_empty() {
            text.push_str(if blank > 0 { "\n\n" } else { "\n" });
        }
        text.push_str(line);
        blank = 0;
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_ends_and_continuations() {
        let v: Vec<(u32, String)> = logical_lines("a\r\nb \\\r\nc\rd\n\ne").map(|(n, l)| (n, l.into_owned())).collect();
        assert_eq!(v, vec![(1, "a".into()), (2, "b  c".into()), (4, "d".into()), (5, "".into()), (6, "e".into())]);
    }

    #[test]
    fn utf16_is_recognised_with_and_without_a_mark() {
        let le: Vec<u8> = "v 1 2 3\n".encode_utf16().flat_map(|u| u.to_le_bytes()).collect();
        let be: Vec<u8> = "v 1 2 3\n".encode_utf16().flat_map(|u| u.to_be_bytes()).collect();
        assert_eq!(utf16_kind(&le), Some("UTF-16 little-endian text (without a byte-order mark)"));
        assert_eq!(utf16_kind(&be), Some("UTF-16 big-endian text (without a byte-order mark)"));
        assert!(utf16_kind(&[&[0xFF, 0xFE][..], &le].concat()).is_some_and(|k| k.contains("with a byte-order")));
        assert_eq!(utf16_kind(b"v 1 2 3\n"), None);
        assert_eq!(utf16_kind(&[0u8; 64]), None, "all NULs is not text");
    }

    #[test]
    fn html_descriptions_become_readable_text() {
        let t = super::html_to_text("<p>From the centre toward the <b>south-east</b> gate &amp; the sunrise (129.4&deg;).</p><p>Grid: 1<br/>2</p>");
        assert_eq!(t, "From the centre toward the south-east gate & the sunrise (129.4°).\nGrid: 1\n2");
    }
}
