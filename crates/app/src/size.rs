//! Image and window sizes on the command line (`--size WxH`).

use anyhow::{anyhow, bail, Context, Result};

/// An image or window size `WxH` in pixels.
pub fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| anyhow!("--size `{s}`: expected WxH, e.g. 1280x720"))?;
    let (w, h): (u32, u32) = (w.trim().parse().context("--size width")?, h.trim().parse().context("--size height")?);
    if w == 0 || h == 0 {
        bail!("--size `{s}`: both sides must be at least 1 pixel");
    }
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_their_edges() {
        assert_eq!(parse_size("1280x720").ok(), Some((1280, 720)));
        assert_eq!(parse_size(" 64 X 36 ").ok(), Some((64, 36)));
        assert_eq!(parse_size("1x1").ok(), Some((1, 1)));
        for bad in ["", "1280", "0x720", "1280x0", "x", "-1x5", "1.5x2", "99999999999x1", "axb"] {
            assert!(parse_size(bad).is_err(), "`{bad}` is refused");
        }
        let e = parse_size("1280").map(|_| ()).expect_err("no x");
        assert!(e.to_string().contains("`1280`") && e.to_string().contains("WxH"), "{e}");
    }
}
