//! Angles as scenery3d.ini writes them (Stellarium's `StelUtils::getDecAngle`).

use crate::number::parse_f64_str;

/// Parses an angle in degrees: a decimal number (`48.1466`), or degrees–minutes–seconds in the
/// forms Stellarium accepts: `+48d31'30.4"`, `48°31'30.4"`, `48d31m30.4s`, with an optional
/// sign or a hemisphere letter before or after (`N`/`E` positive, `S`/`W` negative).
/// Returns degrees, or a message naming the accepted forms.
pub fn parse_degrees(text: &str) -> Result<f64, String> {
    let s = text.trim();
    if s.is_empty() {
        return Err("empty angle; expected degrees like `48.1466` or `+48d31'30.4\"`".into());
    }
    if let Ok(v) = parse_f64_str(s) {
        return Ok(v);
    }
    let mut sign = 1.0;
    let mut body = s;
    for (letter, sgn) in [('N', 1.0), ('E', 1.0), ('S', -1.0), ('W', -1.0)] {
        let lower = letter.to_ascii_lowercase();
        if let Some(rest) = body.strip_prefix(letter).or_else(|| body.strip_prefix(lower)) {
            body = rest.trim_start();
            sign = sgn;
            break;
        }
        if let Some(rest) = body.strip_suffix(letter).or_else(|| body.strip_suffix(lower)) {
            body = rest.trim_end();
            sign = sgn;
            break;
        }
    }
    if let Some(rest) = body.strip_prefix('-') {
        sign = -sign;
        body = rest;
    } else if let Some(rest) = body.strip_prefix('+') {
        body = rest;
    }
    let mut parts = [0.0f64; 3];
    let mut idx = 0usize;
    let mut num = String::new();
    for c in body.chars() {
        let unit = match c {
            'd' | 'D' | '°' | 'h' => Some(0),
            '\'' | 'm' | 'M' | '′' => Some(1),
            '"' | 's' | 'S' | '″' => Some(2),
            c if c.is_ascii_digit() || c == '.' => {
                num.push(c);
                None
            }
            ' ' => None,
            _ => {
                return Err(format!(
                    "`{}` is not an angle; expected degrees like `48.1466` or `+48d31'30.4\"`",
                    crate::diag::quote(text)
                ))
            }
        };
        if let Some(u) = unit {
            if u < idx || num.is_empty() {
                return Err(format!(
                    "`{}` is not an angle; expected degrees like `48.1466` or `+48d31'30.4\"`",
                    crate::diag::quote(text)
                ));
            }
            parts[u] = parse_f64_str(&num).map_err(|e| e.describe(num.as_bytes()))?;
            num.clear();
            idx = u + 1;
        }
    }
    if !num.is_empty() {
        // A trailing number without unit: the next unit after the last one seen.
        if idx > 2 {
            return Err(format!("`{}` is not an angle", crate::diag::quote(text)));
        }
        parts[idx] = parse_f64_str(&num).map_err(|e| e.describe(num.as_bytes()))?;
    }
    if parts[1] >= 60.0 || parts[2] >= 60.0 {
        return Err(format!("`{}`: minutes and seconds must be below 60", crate::diag::quote(text)));
    }
    Ok(sign * (parts[0] + parts[1] / 60.0 + parts[2] / 3600.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(parse_degrees("48.1466388905744").unwrap(), 48.1466388905744));
        assert!(close(parse_degrees("+48d31'30.4\"").unwrap(), 48.0 + 31.0 / 60.0 + 30.4 / 3600.0));
        assert!(close(parse_degrees("-16d15'08\"").unwrap(), -(16.0 + 15.0 / 60.0 + 8.0 / 3600.0)));
        assert!(close(parse_degrees("48°31'30.4\"N").unwrap(), 48.0 + 31.0 / 60.0 + 30.4 / 3600.0));
        assert!(close(parse_degrees("W 11d30m").unwrap(), -11.5));
        assert!(close(parse_degrees("11d30").unwrap(), 11.5));
        assert!(parse_degrees("north").is_err());
        assert!(parse_degrees("12d70'").is_err());
        assert!(parse_degrees("").is_err());
    }
}
