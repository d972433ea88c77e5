//! glTF URIs (glTF 2.0 §3.6.1.1 "URIs"): `data:` URIs with base64 payloads (RFC 2397,
//! RFC 4648 §4) and relative references with percent-encoding (RFC 3986 §2.1).

/// The payload of a `data:` URI, or `None` when `uri` is not one. Errors say what is wrong.
pub(crate) fn data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    let rest = uri.strip_prefix("data:")?;
    let Some((head, payload)) = rest.split_once(',') else {
        return Some(Err("data URI without a `,` before its data".to_string()));
    };
    if !head.ends_with(";base64") {
        return Some(Ok(percent_decode(payload).into_bytes()));
    }
    Some(base64(payload.as_bytes()))
}

/// Decodes standard base64 (RFC 4648 §4; padding optional, whitespace skipped).
pub(crate) fn base64(text: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 3);
    let mut acc = 0u32;
    let mut bits = 0u32;
    for (i, &c) in text.iter().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => return Err(format!("invalid base64 character {:?} at byte {i} of the data URI", c as char)),
        };
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

/// `%XX` escapes decoded (invalid ones kept as written); the result as UTF-8 (lossy).
pub(crate) fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            let hex = |c: u8| (c as char).to_digit(16);
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc4648_test_vectors() {
        // RFC 4648 §10.
        for (plain, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(enc.as_bytes()).ok(), Some(plain.as_bytes().to_vec()), "{enc}");
        }
        assert!(base64(b"Zm9v*").is_err());
        assert_eq!(data_uri("data:application/octet-stream;base64,Zm9v").and_then(|r| r.ok()), Some(b"foo".to_vec()));
        assert!(data_uri("model.bin").is_none());
        assert!(data_uri("data:nocomma").is_some_and(|r| r.is_err()));
    }

    #[test]
    fn percent_escapes() {
        assert_eq!(percent_decode("my%20texture.png"), "my texture.png");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("a%2"), "a%2");
        assert_eq!(percent_decode("%C3%A9t%C3%A9.png"), "été.png");
    }
}
