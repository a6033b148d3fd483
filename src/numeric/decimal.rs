//! A number read from text exactly as `str::parse::<f64>` reads it: the same inputs accepted, the same
//! bits. In the page's wasm it goes through serde_json's float parser, which the wasm carries anyway
//! (the configs are JSON), instead of a second, core's own: about 2 KB gzipped less (BENCHMARKS.md,
//! "Sixteenth pass"). Both round correctly, so a number in range gives the same bits either way; the
//! syntax, the infinities, NaN and the numbers out of range are handled here. Natively it is
//! `str::parse`, as before.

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
    let (negative, body) = match s.as_bytes().first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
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
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    let exponent_ok = exponent.is_none_or(|e| {
        let e = e.strip_prefix(['+', '-']).unwrap_or(e);
        !e.is_empty() && digits(e)
    });
    if int.len() + frac.len() == 0 || !digits(int) || !digits(frac) || !exponent_ok {
        return None;
    }
    if int.bytes().chain(frac.bytes()).all(|b| b == b'0') {
        // Zero at any exponent (JSON's reading of a long exponent may refuse it).
        return Some(signed(0.0));
    }
    let mut json = String::with_capacity(s.len() + 2);
    let int = int.trim_start_matches('0');
    json.push_str(if int.is_empty() { "0" } else { int });
    if !frac.is_empty() {
        json.push('.');
        json.push_str(frac);
    }
    if let Some(e) = exponent {
        json.push('e');
        json.push_str(e);
    }
    // The digits are valid JSON now: an error can only be a number out of range.
    Some(signed(
        serde_json::from_str::<f64>(&json).unwrap_or(f64::INFINITY),
    ))
}
