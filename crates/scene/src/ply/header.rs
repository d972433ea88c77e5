//! The PLY header (Turk, "The PLY Polygon File Format", 1994; the names of Paul Bourke's
//! summary, paulbourke.net/dataformats/ply): `ply`, `format`, `comment`/`obj_info`,
//! `element NAME COUNT`, `property TYPE NAME`, `property list COUNT_TYPE ITEM_TYPE NAME`,
//! `end_header`.

use crate::diag::{quote, Error, Result};

/// The body's encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    /// Whitespace-separated numbers.
    Ascii,
    /// Binary, little endian.
    LittleEndian,
    /// Binary, big endian.
    BigEndian,
}

/// A scalar type of the header (`char`/`int8` … `double`/`float64`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    /// Bytes in a binary file.
    pub fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// True for integer types.
    pub fn is_int(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

/// A property: a scalar, or a list (count type, item type).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Property {
    pub name: String,
    pub kind: Scalar,
    /// `Some(count type)` for a list.
    pub list_count: Option<Scalar>,
}

/// An element with its declared count.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Element {
    pub name: String,
    pub count: u64,
    pub properties: Vec<Property>,
    /// 1-based header line.
    pub line: u32,
}

/// The header.
#[derive(Debug, Clone)]
pub(crate) struct Header {
    pub format: Format,
    pub elements: Vec<Element>,
    /// `comment TextureFile NAME` (MeshLab): the texture.
    pub texture_file: Option<String>,
    /// Byte offset of the body.
    pub body: usize,
    /// Lines in the header (the body's first line is `lines + 1`).
    pub lines: u32,
}

/// Reads the header of `data` (the file `file`, for messages).
pub(crate) fn parse(file: &str, data: &[u8]) -> Result<Header> {
    if !(data.starts_with(b"ply\n") || data.starts_with(b"ply\r\n") || data.starts_with(b"ply\r")) {
        return Err(Error::at(
            file,
            Some(1),
            Some(1),
            format!(
                "not a PLY file: it must start with `ply`, not `{}`",
                crate::diag::quote_bytes(&data[..data.len().min(16)])
            ),
        ));
    }
    let mut pos = 0usize;
    let mut line_no = 0u32;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut texture_file = None;
    loop {
        if pos >= data.len() || line_no > 100_000 {
            return Err(Error::at(file, Some(line_no.max(1)), None, "the header has no `end_header` line"));
        }
        let end = memchr::memchr(b'\n', &data[pos..]).map_or(data.len(), |i| pos + i);
        let raw = &data[pos..end];
        pos = (end + 1).min(data.len().max(end + 1));
        line_no += 1;
        let text = String::from_utf8_lossy(raw);
        let text = text.trim_end_matches('\r');
        let mut words = text.split_ascii_whitespace();
        let at = |msg: String| Error::at(file, Some(line_no), Some(1), msg);
        match words.next() {
            None | Some("ply") if line_no == 1 => {}
            None => {}
            Some("format") => {
                let f = words.next().unwrap_or("");
                format = Some(match f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::LittleEndian,
                    "binary_big_endian" => Format::BigEndian,
                    _ => return Err(at(format!("unknown PLY format `{}`", quote(f)))),
                });
            }
            Some("comment") => {
                let rest: Vec<&str> = words.collect();
                if rest.first().is_some_and(|w| w.eq_ignore_ascii_case("TextureFile")) && rest.len() > 1 {
                    texture_file = Some(rest[1..].join(" "));
                }
            }
            Some("obj_info") => {}
            Some("element") => {
                let name = words.next().unwrap_or("").to_string();
                let count_s = words.next().unwrap_or("");
                let count: u64 = count_s
                    .parse()
                    .map_err(|_| at(format!("element `{}` has no valid count: `{}`", quote(&name), quote(count_s))))?;
                elements.push(Element { name, count, properties: Vec::new(), line: line_no });
            }
            Some("property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(at("`property` before any `element`".to_string()));
                };
                let t = words.next().unwrap_or("");
                let prop = if t == "list" {
                    let ct = words.next().unwrap_or("");
                    let it = words.next().unwrap_or("");
                    let count = Scalar::parse(ct).filter(|s| s.is_int());
                    let item = Scalar::parse(it);
                    match (count, item) {
                        (Some(c), Some(i)) => {
                            Property { name: words.next().unwrap_or("").to_string(), kind: i, list_count: Some(c) }
                        }
                        _ => return Err(at(format!("bad list types `{}` `{}`", quote(ct), quote(it)))),
                    }
                } else {
                    let kind = Scalar::parse(t).ok_or_else(|| at(format!("unknown property type `{}`", quote(t))))?;
                    Property { name: words.next().unwrap_or("").to_string(), kind, list_count: None }
                };
                el.properties.push(prop);
            }
            Some("end_header") => break,
            Some(other) => return Err(at(format!("unknown header line `{}`", quote(other)))),
        }
    }
    let format = format.ok_or_else(|| Error::at(file, Some(1), None, "the header has no `format` line"))?;
    Ok(Header { format, elements, texture_file, body: pos.min(data.len()), lines: line_no })
}
