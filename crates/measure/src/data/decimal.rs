//! Numbers as the tables write them: up to 9 decimals, trailing zeros trimmed (nm, n°, nN
//! resolution), `-0` written `0`, nothing for a non-finite value.
//!
//! A table of 10⁴ states holds about 10⁶ numbers, so the common case is written without
//! the formatting machinery: a value below [`FAST_BELOW`] in magnitude is scaled to an
//! integer count of 10⁻⁹ and written as digits. The scaled value is off the exact one by at
//! most 2⁻¹⁰ there, so its rounding agrees with `format!("{x:.9}")` unless it lies within
//! [`TIE_WINDOW`] of a half; those values, and larger ones, go through `format!`. The two
//! paths are checked against each other in the tests.

/// Magnitude below which the integer path is taken (x·10⁹ < 2⁴³, one unit in the last
/// place ≤ 2⁻⁹).
const FAST_BELOW: f64 = 8.0e3;
/// Distance from a half within which the rounding of the scaled value is not trusted.
const TIE_WINDOW: f64 = 1.0e-2;

/// Append `x` to `out` with up to 9 decimals, trailing zeros trimmed; nothing when `x` is
/// not finite.
pub fn push_num(out: &mut String, x: f64) {
    if !x.is_finite() {
        return;
    }
    if x.abs() < FAST_BELOW {
        // Truncation and the remainder are exact below 2⁵³ (no library calls: `round` and
        // `trunc` are calls on the baseline x86-64 target).
        let scaled = x * 1e9;
        let whole = scaled as i64;
        let frac = scaled - whole as f64;
        if (frac.abs() - 0.5).abs() > TIE_WINDOW {
            let n = if frac > 0.5 {
                whole + 1
            } else if frac < -0.5 {
                whole - 1
            } else {
                whole
            };
            push_nanos(out, n);
            return;
        }
    }
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    out.push_str(if s == "-0" { "0" } else { s });
}

/// A number with up to 9 decimals, trailing zeros trimmed; empty for a non-finite value.
pub fn num(x: f64) -> String {
    let mut s = String::new();
    push_num(&mut s, x);
    s
}

/// Write `n` × 10⁻⁹ with trailing zeros trimmed.
fn push_nanos(out: &mut String, n: i64) {
    // Digits from the right: the fraction's (trailing zeros dropped), the point, the
    // whole part's, the sign.
    let mut buf = [0u8; 32];
    let mut i = buf.len();
    let mut put = |b: u8| {
        i -= 1;
        buf[i] = b;
    };
    let negative = n < 0;
    let n = n.unsigned_abs();
    let (mut whole, mut frac) = (n / 1_000_000_000, n % 1_000_000_000);
    if frac != 0 {
        let mut width = 9;
        while frac % 10 == 0 {
            frac /= 10;
            width -= 1;
        }
        for _ in 0..width {
            put(b'0' + (frac % 10) as u8);
            frac /= 10;
        }
        put(b'.');
    }
    loop {
        put(b'0' + (whole % 10) as u8);
        whole /= 10;
        if whole == 0 {
            break;
        }
    }
    if negative && n != 0 {
        put(b'-');
    }
    // ASCII digits, a point and a sign only.
    out.push_str(std::str::from_utf8(&buf[i..]).unwrap_or_default());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The formatting machinery's answer, as the tables wrote it before the integer path.
    fn reference(x: f64) -> String {
        if !x.is_finite() {
            return String::new();
        }
        let s = format!("{x:.9}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.into() }
    }

    #[test]
    fn known_values() {
        for (x, s) in [
            (0.0, "0"),
            (-0.0, "0"),
            (-1e-12, "0"),
            (1.5, "1.5"),
            (-2.25, "-2.25"),
            (165.4, "165.4"),
            (1e-9, "0.000000001"),
            (0.1 + 0.2, "0.3"),
            (7_999.999_999_999_9, "8000"),
            (12345.678, "12345.678"),
            (f64::NAN, ""),
            (f64::INFINITY, ""),
        ] {
            assert_eq!(num(x), s, "{x:e}");
        }
    }

    #[test]
    fn the_integer_path_writes_what_format_writes() {
        // Decimal ties, values near them and a spread of magnitudes of both signs.
        let mut xs = vec![
            0.000_000_000_5,
            0.000_000_001_5,
            2.000_000_000_5,
            0.125,
            7999.5,
        ];
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            let exp = (state % 23) as i32 - 12;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            xs.push(sign * unit * 10f64.powi(exp));
            // Values a few units of 10⁻⁹ from a tie.
            xs.push(sign * ((unit * 1e6).round() + 0.5) * 1e-9);
        }
        for x in xs {
            assert_eq!(num(x), reference(x), "{x:e}");
        }
    }
}
