//! A number read from text exactly as `str::parse::<f64>` reads it: the same inputs accepted, the same
//! bits. In the page's wasm it goes through serde_json's float parser, which the wasm carries anyway
//! (the configs are JSON), instead of a second, core's own with its tables: about 13 KB gzipped less
//! (BENCHMARKS.md, "Sixteenth pass"). Both round correctly given the same digits and power of ten;
//! here the syntax, the infinities, NaN, zero, the exponent's digits as core reads them (it stops
//! at 0x10000) and the mantissa's trailing zeros are handled before serde_json sees the number.
//! Natively it is `str::parse`, as before.

/// `s.parse::<f64>().ok()`.
#[inline]
pub fn parse(s: &str) -> Option<f64> {
    #[cfg(target_arch = "wasm32")]
    {
        through_json(s)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        s.parse().ok()
    }
}

/// [`parse`] through serde_json (public for the test that compares it with `str::parse` natively).
///
/// `str::parse::<f64>` reads an optional sign, then `inf`, `infinity` or `nan` in any case, or digits
/// with at most one `.` (at least one digit, on either side) and an optional exponent (`e` or `E`,
/// an optional sign, at least one digit); nothing else, not even a space. JSON has no `+`, no leading
/// zeros, no `.` without digits on both sides and no infinities, so the number is rewritten for it.
/// A number beyond f64's range, which JSON refuses, is an infinity of its sign (a number too small
/// is 0 in both).
#[doc(hidden)]
pub fn through_json(s: &str) -> Option<f64> {
    let (negative, body) = split_sign(s);
    let signed = |v: f64| if negative { -v } else { v };
    if ["inf", "infinity"]
        .iter()
        .any(|w| body.eq_ignore_ascii_case(w))
    {
        return Some(signed(f64::INFINITY));
    }
    if body.eq_ignore_ascii_case("nan") {
        return Some(signed(f64::NAN));
    }
    let (mantissa, exponent) = match body.find(['e', 'E']) {
        Some(at) => (&body[..at], Some(&body[at + 1..])),
        None => (body, None),
    };
    let (int, frac) = match mantissa.find('.') {
        Some(at) => (&mantissa[..at], &mantissa[at + 1..]),
        None => (mantissa, ""),
    };
    let (negative_e, e_digits) = exponent.map_or((false, ""), split_sign);
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    let exponent_ok = exponent.is_none() || !e_digits.is_empty() && digits(e_digits);
    if int.len() + frac.len() == 0 || !digits(int) || !digits(frac) || !exponent_ok {
        return None;
    }
    if int.bytes().chain(frac.bytes()).all(|b| b == b'0') {
        // Zero at any exponent (JSON's reading of a long exponent may refuse it).
        return Some(signed(0.0));
    }
    // The exponent as core reads it: its digits until the value reaches 0x10000, the rest dropped.
    let mut e: i64 = 0;
    for d in e_digits.bytes() {
        if e < 0x10000 {
            e = 10 * e + i64::from(d - b'0');
        }
    }
    // The digits as one integer without leading or trailing zeros, and its power of ten: serde_json
    // trims a fraction's trailing zeros but not an integer's, and past 768 digits it would take
    // them for digits that are not zero.
    let mut digits_all = String::with_capacity(int.len() + frac.len());
    digits_all.push_str(int);
    digits_all.push_str(frac);
    let without_trailing = digits_all.trim_end_matches('0');
    let trailing = digits_all.len() - without_trailing.len();
    let significant = without_trailing.trim_start_matches('0');
    let power = if negative_e { -e } else { e } - frac.len() as i64 + trailing as i64;
    let json = format!("{significant}e{power}");
    // The digits are valid JSON: an error can only be a number out of range.
    Some(signed(
        serde_json::from_str::<f64>(&json).unwrap_or(f64::INFINITY),
    ))
}

/// Whether `s` starts with `-`, and `s` without its sign (`+` or `-`), as core reads the sign of a
/// number and of its exponent.
fn split_sign(s: &str) -> (bool, &str) {
    match s.as_bytes().first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    }
}
