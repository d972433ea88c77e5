//! The numbers of the loader's fast path (`v`, `vt`, `vn` and `f` lines as exporters write
//! them): decimals in Clinger's exact range and face indices, read in place from the file's
//! bytes, eight digits at a time. Anything else returns None and the line goes to the general
//! path ([`crate::number`]), which reads every form and reports errors.

use super::parse::{is_sep, skip_blanks};

const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// The run of ASCII digits at `d[i..]`, up to eight, read eight bytes at a time (the SWAR
/// technique of Lemire's fast_float, "Number Parsing at a Gigabyte per Second", 2021, §6):
/// `(value, count)`, or None where fewer than eight bytes remain (the caller reads bytewise).
///
/// The bytes are loaded little-endian, so the first character is the lowest byte. A byte is a
/// digit when `b − '0'` is below 10; the first non-digit's high bit gives the count `n`.
/// Shifting the word left by the other `8 − n` bytes leaves the digits in the top bytes and
/// zeros (leading zero digits) below them, which the three multiply-and-shift steps then
/// combine into one number.
#[inline(always)]
pub(super) fn digits8(d: &[u8], i: usize) -> Option<(u64, usize)> {
    let bytes: [u8; 8] = d.get(i..i + 8)?.try_into().ok()?;
    let w = u64::from_le_bytes(bytes);
    let x = w.wrapping_sub(0x3030_3030_3030_3030);
    // High bit set in the first byte that is not a digit: below '0' (b − 0x30 wraps to 0xD0
    // or more) or above '9' (b − 0x30 ≥ 10, and adding 0x76 reaches 0x80). Bytes below it are
    // digits (0 … 9, no borrow out of them, and + 0x76 ≤ 0x7F, no carry), so it is exact; bytes
    // above it may be garbled by a borrow or carry, and do not matter.
    let non_digit = (x | x.wrapping_add(0x7676_7676_7676_7676)) & 0x8080_8080_8080_8080;
    let n = (non_digit.trailing_zeros() / 8) as usize;
    if n == 0 {
        return Some((0, 0));
    }
    let mut v = (x << (8 * (8 - n) as u32)) & 0x0F0F_0F0F_0F0F_0F0F;
    v = (v.wrapping_mul(2561)) >> 8;
    v = ((v & 0x00FF_00FF_00FF_00FF).wrapping_mul(6_553_601)) >> 16;
    v = ((v & 0x0000_FFFF_0000_FFFF).wrapping_mul(42_949_672_960_001)) >> 32;
    Some((v, n))
}

/// Appends the digits at `d[*i..]` to `m` (wrapping; the caller checks the count), advancing
/// `*i`; the number of digits read.
#[inline(always)]
fn read_digits(d: &[u8], i: &mut usize, m: &mut u64) -> u32 {
    let mut count = 0u32;
    loop {
        match digits8(d, *i) {
            Some((v, n)) => {
                *m = m.wrapping_mul(POW10_U64[n]).wrapping_add(v);
                *i += n;
                count += n as u32;
                if n < 8 {
                    return count;
                }
            }
            None => {
                while *i < d.len() && d[*i].is_ascii_digit() {
                    *m = m.wrapping_mul(10).wrapping_add((d[*i] - b'0') as u64);
                    *i += 1;
                    count += 1;
                }
                return count;
            }
        }
    }
}

const POW10_U64: [u64; 9] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000, 100_000_000];

/// One decimal in Clinger's exact range (see [`crate::number`]), read in place; None for
/// anything else (the general path then parses the line and reports errors).
#[inline(always)]
pub(super) fn fast_float(d: &[u8], k: &mut usize) -> Option<f64> {
    let mut i = skip_blanks(d, *k);
    let neg = i < d.len() && d[i] == b'-';
    if i < d.len() && (d[i] == b'-' || d[i] == b'+') {
        i += 1;
    }
    // The integer part bytewise (one to four digits in most files: a word costs more than it
    // saves there), the fraction eight digits at a time.
    let mut m: u64 = 0;
    let mut nd = 0u32;
    while i < d.len() && d[i].is_ascii_digit() {
        m = m.wrapping_mul(10).wrapping_add((d[i] - b'0') as u64);
        nd += 1;
        i += 1;
    }
    let mut e: i32 = 0;
    if i < d.len() && d[i] == b'.' {
        i += 1;
        let nf = read_digits(d, &mut i, &mut m);
        nd += nf;
        e = -(nf.min(1000) as i32);
    }
    if nd == 0 || nd > 19 {
        return None;
    }
    // A separator (most numbers) or an exponent, then a separator.
    match d.get(i) {
        None | Some(b' ' | b'\t' | b'\n' | b'\r') => {}
        Some(b'e' | b'E') => {
            i += 1;
            let eneg = i < d.len() && d[i] == b'-';
            if i < d.len() && (d[i] == b'-' || d[i] == b'+') {
                i += 1;
            }
            let mut x = 0i32;
            let mut ne = 0;
            while i < d.len() && d[i].is_ascii_digit() && ne < 4 {
                x = x * 10 + (d[i] - b'0') as i32;
                ne += 1;
                i += 1;
            }
            if ne == 0 || !is_sep(d, i) {
                return None;
            }
            e += if eneg { -x } else { x };
        }
        _ => return None,
    }
    if m >= (1u64 << 53) || !(-22..=22).contains(&e) {
        return None;
    }
    let v = if e >= 0 { m as f64 * POW10[e as usize] } else { m as f64 / POW10[(-e) as usize] };
    *k = i;
    Some(if neg { -v } else { v })
}

/// A signed index of at most 10 digits, read in place.
#[inline(always)]
pub(super) fn fast_index(d: &[u8], k: &mut usize) -> Option<i64> {
    let mut i = *k;
    let neg = i < d.len() && d[i] == b'-';
    if neg {
        i += 1;
    }
    let mut v: u64 = 0;
    let n = read_digits(d, &mut i, &mut v);
    if n == 0 || n > 10 {
        return None;
    }
    *k = i;
    let v = v as i64;
    Some(if neg { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast path against the standard library's correctly rounded parser (an independent
    /// implementation: Eisel–Lemire with a big-number fallback), for every length of integer
    /// and fraction part around the eight-byte words, signs, exponents and the end of the data.
    #[test]
    fn decimals_read_as_the_standard_parser_reads_them() {
        let mut next = crate::test_rng::xorshift64(0x9E37_79B9_7F4A_7C15);
        let mut checked = 0;
        for int_len in 0..=12usize {
            for frac_len in 0..=12usize {
                for _ in 0..20 {
                    let digits = |n: usize, r: u64| -> String {
                        (0..n).map(|k| char::from(b'0' + ((r >> (k * 5)) % 10) as u8)).collect()
                    };
                    let (ri, rf, rs) = (next(), next(), next());
                    let mut t = String::new();
                    match rs % 3 {
                        0 => t.push('-'),
                        1 => t.push('+'),
                        _ => {}
                    }
                    t.push_str(&digits(int_len, ri));
                    if frac_len > 0 || rs % 5 == 0 {
                        t.push('.');
                        t.push_str(&digits(frac_len, rf));
                    }
                    if rs % 7 == 0 {
                        t.push_str(&format!("e{}", (rs >> 8) % 9));
                    }
                    if t.is_empty() {
                        continue; // no token: the blank before the next number is skipped
                    }
                    let expected = t.trim_start_matches('+').parse::<f64>();
                    // Followed by a blank and more text, and at the very end of the data.
                    for tail in [" 1.5 2.5\n", ""] {
                        let data = format!("{t}{tail}");
                        let mut k = 0;
                        let got = fast_float(data.as_bytes(), &mut k);
                        match (&expected, got) {
                            (Ok(e), Some(g)) => {
                                assert_eq!(e.to_bits(), g.to_bits(), "{t:?}: {g} against {e}");
                                assert_eq!(k, t.len(), "{t:?}");
                                checked += 1;
                            }
                            // The fast path may decline (more than 19 digits, no digits): the
                            // general path reads the line then.
                            (_, None) => {}
                            (Err(_), Some(g)) => panic!("{t:?} is not a number but read as {g}"),
                        }
                    }
                }
            }
        }
        assert!(checked > 4000, "only {checked} numbers took the fast path");
    }

    #[test]
    fn digit_runs_in_one_word() {
        assert_eq!(digits8(b"12345678", 0), Some((12_345_678, 8)));
        assert_eq!(digits8(b"1234 678", 0), Some((1234, 4)));
        assert_eq!(digits8(b"0000001/", 0), Some((1, 7)));
        assert_eq!(digits8(b".2345678", 0), Some((0, 0)));
        assert_eq!(digits8(b"9:;<=>?@", 0), Some((9, 1)));
        assert_eq!(digits8(b"9\xff\x80\x00abcd", 0), Some((9, 1)));
        assert_eq!(digits8(b"1234567", 0), None, "fewer than eight bytes");
        let mut k = 0;
        assert_eq!(fast_index(b"12345678901/2", &mut k), None, "eleven digits");
        k = 0;
        assert_eq!(fast_index(b"-1234567890/2", &mut k), Some(-1_234_567_890));
        assert_eq!(k, 11);
        k = 0;
        assert_eq!(fast_index(b"7", &mut k), Some(7));
    }
}
