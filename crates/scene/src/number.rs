//! Number parsing for the text formats (OBJ, MTL, INI).
//!
//! OBJ files are mostly decimal numbers, so their speed decides the loader's. The fast path is
//! Clinger's (1990, "How to read floating point numbers accurately", PLDI): a decimal with at most
//! 19 significant digits whose mantissa is below 2^53 and whose power of ten is within ±22 is
//! converted exactly with one multiplication or division. Everything else falls back to the
//! standard library's correctly rounded parser (Eisel–Lemire), so every result is the correctly
//! rounded `f64` of the text.

/// Why a token is not a usable number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NumberError {
    /// The text is not a decimal number.
    Malformed,
    /// The text is `nan`, `inf`, or a decimal too large for an `f64` (exponent overflow).
    NotFinite,
}

impl NumberError {
    /// A message naming the token.
    pub fn describe(self, token: &[u8]) -> String {
        let t = crate::diag::quote_bytes(token);
        match self {
            NumberError::Malformed => format!("`{t}` is not a number"),
            NumberError::NotFinite => format!("`{t}` is not a finite number (nan, inf or out of range)"),
        }
    }
}

const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// Parses a whole token as a finite `f64` (correctly rounded). Accepts an optional sign, digits
/// with an optional decimal point (`5.`, `.5`), and an optional exponent (`e`/`E`).
pub fn parse_f64(token: &[u8]) -> Result<f64, NumberError> {
    let mut i = 0;
    let n = token.len();
    let mut neg = false;
    if i < n && (token[i] == b'-' || token[i] == b'+') {
        neg = token[i] == b'-';
        i += 1;
    }
    let mut mantissa: u64 = 0;
    let mut digits = 0u32; // significant digits accumulated (leading zeros not counted)
    let mut any_digit = false;
    let mut exp10: i64 = 0;
    while i < n && token[i].is_ascii_digit() {
        any_digit = true;
        let d = (token[i] - b'0') as u64;
        if digits < 19 {
            mantissa = mantissa * 10 + d;
            if mantissa != 0 {
                digits += 1;
            }
        } else {
            return slow(token);
        }
        i += 1;
    }
    if i < n && token[i] == b'.' {
        i += 1;
        while i < n && token[i].is_ascii_digit() {
            any_digit = true;
            let d = (token[i] - b'0') as u64;
            if digits < 19 {
                mantissa = mantissa * 10 + d;
                if mantissa != 0 {
                    digits += 1;
                }
                exp10 -= 1;
            } else if d != 0 {
                return slow(token);
            }
            i += 1;
        }
    }
    if !any_digit {
        return slow(token);
    }
    if i < n && (token[i] == b'e' || token[i] == b'E') {
        i += 1;
        let mut eneg = false;
        if i < n && (token[i] == b'-' || token[i] == b'+') {
            eneg = token[i] == b'-';
            i += 1;
        }
        let start = i;
        let mut e: i64 = 0;
        while i < n && token[i].is_ascii_digit() {
            e = (e * 10 + (token[i] - b'0') as i64).min(1_000_000);
            i += 1;
        }
        if i == start {
            return Err(NumberError::Malformed);
        }
        exp10 += if eneg { -e } else { e };
    }
    if i != n {
        return slow(token);
    }
    let v = if mantissa == 0 {
        0.0
    } else if mantissa < (1u64 << 53) && (-22..=22).contains(&exp10) {
        let m = mantissa as f64;
        if exp10 >= 0 {
            m * POW10[exp10 as usize]
        } else {
            m / POW10[(-exp10) as usize]
        }
    } else {
        return slow(token);
    };
    Ok(if neg { -v } else { v })
}

/// The standard library's parser, restricted to finite decimal numbers.
fn slow(token: &[u8]) -> Result<f64, NumberError> {
    let s = std::str::from_utf8(token).map_err(|_| NumberError::Malformed)?;
    // Rust accepts "inf", "infinity" and "nan" (any case); we name them as not finite.
    let lower = s.trim_start_matches(['+', '-']).to_ascii_lowercase();
    if lower == "inf" || lower == "infinity" || lower == "nan" {
        return Err(NumberError::NotFinite);
    }
    if !s.bytes().all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E')) {
        return Err(NumberError::Malformed);
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(NumberError::NotFinite),
        Err(_) => Err(NumberError::Malformed),
    }
}

/// How [`parse_f64_lenient`] read a token.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lenient {
    /// The whole token is a number.
    Exact(f64),
    /// The token starts with a number followed by other characters (`3.1+e2`, `1.5f`), which
    /// are ignored: what tinyobjloader and assimp read.
    Prefix(f64),
}

impl Lenient {
    /// The value read.
    pub fn value(self) -> f64 {
        match self {
            Lenient::Exact(v) | Lenient::Prefix(v) => v,
        }
    }
}

/// Reads a number as the common OBJ readers do: the whole token when it is one
/// ([`parse_f64`]), else its longest decimal prefix (`3.1+e2` reads 3.1, as in tinyobjloader and
/// assimp). `nan`, `inf`, MSVC's `1.#IND` / `1.#INF` / `1.#QNAN` and decimals past the `f64`
/// range are [`NumberError::NotFinite`]; a token that does not start with a decimal is
/// [`NumberError::Malformed`].
pub fn parse_f64_lenient(token: &[u8]) -> Result<Lenient, NumberError> {
    match parse_f64(token) {
        Ok(v) => return Ok(Lenient::Exact(v)),
        Err(NumberError::NotFinite) => return Err(NumberError::NotFinite),
        Err(NumberError::Malformed) => {}
    }
    let n = token.len();
    let mut i = 0;
    if i < n && (token[i] == b'-' || token[i] == b'+') {
        i += 1;
    }
    let int_start = i;
    while i < n && token[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - int_start;
    if i < n && token[i] == b'.' {
        let f = i + 1;
        let mut j = f;
        while j < n && token[j].is_ascii_digit() {
            j += 1;
        }
        digits += j - f;
        if digits > 0 {
            i = j;
        }
    }
    if digits == 0 {
        return Err(NumberError::Malformed);
    }
    if i < n && (token[i] == b'e' || token[i] == b'E') {
        let mut j = i + 1;
        if j < n && (token[j] == b'-' || token[j] == b'+') {
            j += 1;
        }
        let e = j;
        while j < n && token[j].is_ascii_digit() {
            j += 1;
        }
        if j > e {
            i = j;
        }
    }
    let rest = &token[i..];
    if rest.first() == Some(&b'#') {
        let r = String::from_utf8_lossy(rest).to_ascii_uppercase();
        if ["IND", "INF", "NAN"].iter().any(|k| r.contains(k)) {
            return Err(NumberError::NotFinite);
        }
    }
    parse_f64(&token[..i]).map(Lenient::Prefix)
}

/// Parses a whole token as a signed integer of at most `i64` range; `None` if malformed or
/// out of range.
pub fn parse_i64(token: &[u8]) -> Option<i64> {
    let (neg, digits) = match token.first() {
        Some(b'-') => (true, &token[1..]),
        Some(b'+') => (false, &token[1..]),
        _ => (false, token),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut v: i64 = 0;
    for &b in digits {
        if !b.is_ascii_digit() {
            return None;
        }
        v = v * 10 + (b - b'0') as i64;
    }
    Some(if neg { -v } else { v })
}

/// Parses a number written in an INI or MTL value: like [`parse_f64`] but on a `&str`,
/// with surrounding whitespace ignored.
pub fn parse_f64_str(s: &str) -> Result<f64, NumberError> {
    parse_f64(s.trim().as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_path_agrees_with_std_on_many_decimals() {
        // The reference is Rust's own correctly rounded parser (an independent implementation).
        let samples = [
            "0",
            "-0",
            "1",
            "-1.5",
            "3.14159265",
            "123456.789012",
            ".5",
            "5.",
            "+2.25",
            "1e10",
            "1E-5",
            "-7.0e+3",
            "0.000001",
            "9007199254740991",
            "9007199254740993",
            "1234567890123456789",
            "12345678901234567890123",
            "0.1",
            "0.2",
            "0.3",
            "2.2250738585072014e-308",
            "1e-320",
            "1.7976931348623157e308",
            "4.9e-324",
            "0.1234567890123456789012",
            "593157.546287881",
        ];
        for s in samples {
            let ours = parse_f64(s.as_bytes()).unwrap_or_else(|e| panic!("{s}: {e:?}"));
            let theirs: f64 = s.parse().expect("std parses the sample");
            assert_eq!(ours.to_bits(), theirs.to_bits(), "{s}");
        }
    }

    #[test]
    fn pseudo_random_decimals_round_exactly() {
        let mut next = crate::test_rng::xorshift64(0x9E37_79B9_7F4A_7C15);
        for _ in 0..20_000 {
            let x = next();
            let int = (x % 2_000_000) as i64 - 1_000_000;
            let frac = (x >> 24) % 1_000_000;
            let s = format!("{int}.{frac:06}");
            let ours = parse_f64(s.as_bytes()).expect("valid");
            assert_eq!(ours.to_bits(), s.parse::<f64>().expect("valid").to_bits(), "{s}");
        }
    }

    #[test]
    fn rejects_bad_numbers() {
        assert_eq!(parse_f64(b"nan"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64(b"-inf"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64(b"1e999"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64(b"1e99999999999999999999"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64(b"1e-99999999999999"), Ok(0.0));
        assert_eq!(parse_f64(b"1.2.3"), Err(NumberError::Malformed));
        assert_eq!(parse_f64(b"1e"), Err(NumberError::Malformed));
        assert_eq!(parse_f64(b"abc"), Err(NumberError::Malformed));
        assert_eq!(parse_f64(b"-1.#IND"), Err(NumberError::Malformed));
        assert_eq!(parse_f64(b""), Err(NumberError::Malformed));
        assert_eq!(parse_f64(b"-"), Err(NumberError::Malformed));
        assert_eq!(parse_f64(b"."), Err(NumberError::Malformed));
    }

    #[test]
    fn lenient_reading_takes_the_decimal_prefix() {
        assert_eq!(parse_f64_lenient(b"2.5"), Ok(Lenient::Exact(2.5)));
        // assimp's number_formats.obj: a misplaced exponent sign.
        assert_eq!(parse_f64_lenient(b"3.1+e2"), Ok(Lenient::Prefix(3.1)));
        assert_eq!(parse_f64_lenient(b"-3.1-e2"), Ok(Lenient::Prefix(-3.1)));
        assert_eq!(parse_f64_lenient(b"2.e+1"), Ok(Lenient::Exact(20.0)));
        assert_eq!(parse_f64_lenient(b"1e"), Ok(Lenient::Prefix(1.0)));
        assert_eq!(parse_f64_lenient(b"1.5f"), Ok(Lenient::Prefix(1.5)));
        assert_eq!(parse_f64_lenient(b"1.2.3"), Ok(Lenient::Prefix(1.2)));
        assert_eq!(parse_f64_lenient(b"nan"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64_lenient(b"-1.#IND"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64_lenient(b"1.#QNAN0"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64_lenient(b"1e400"), Err(NumberError::NotFinite));
        assert_eq!(parse_f64_lenient(b"-"), Err(NumberError::Malformed));
        assert_eq!(parse_f64_lenient(b".e5"), Err(NumberError::Malformed));
        assert_eq!(parse_f64_lenient(b"x1"), Err(NumberError::Malformed));
    }

    #[test]
    fn integers() {
        assert_eq!(parse_i64(b"42"), Some(42));
        assert_eq!(parse_i64(b"-3"), Some(-3));
        assert_eq!(parse_i64(b"99999999999999999999999"), None);
        assert_eq!(parse_i64(b"1x"), None);
        assert_eq!(parse_i64(b""), None);
    }
}
