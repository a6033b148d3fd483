//! Every number and text format of the project, in one place:
//! - [`round_trip`]: the shortest text that reads back to the same `f64` (CSV, JSON-like exports,
//!   permalinks, the figures table's `data-value`);
//! - [`six_digits`]: what a number box shows (six significant digits);
//! - [`exact_text`]: what a number box shows for a loaded setting (six digits when they read back
//!   exactly, else the round-trip form);
//! - [`sig`]: a number to a given count of significant digits (the report, the page's figures);
//! - [`html_escape`]: text for HTML markup (percent-encoding of URL fragments is in
//!   [`crate::present::permalink`]).

/// A number in the shortest form that reads back to the same `f64` (fixed-point when short,
/// scientific otherwise); non-finite values as `NaN`, `inf`, `-inf`.
pub fn round_trip(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Shortest readable text for a number in a number box (round-trips to 6 significant digits).
pub fn six_digits(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let s = format!("{:.6}", v);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        // Keep 6 significant digits.
        let digits = 6 - (a.log10().floor() as i32 + 1);
        let s2 = format!("{:.*}", digits.max(0) as usize, v);
        let s2 = if s2.contains('.') {
            s2.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s2
        };
        if s2.len() < s.len() {
            s2
        } else {
            s.to_string()
        }
    } else {
        let s = format!("{:.5e}", v);
        // 1.20000e5 -> 1.2e5
        if let Some((m, e)) = s.split_once('e') {
            let m = if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.')
            } else {
                m
            };
            format!("{m}e{e}")
        } else {
            s
        }
    }
}

/// The short form of a number ([`six_digits`]) when it reads back exactly, else its full round-trip
/// form ([`round_trip`]), so that a link or an imported file is reproduced bit for bit.
pub fn exact_text(v: f64) -> String {
    let short = six_digits(v);
    if crate::numeric::decimal::parse(&short) == Some(v) {
        short
    } else {
        round_trip(v)
    }
}

/// `x` to `digits` significant digits, fixed-point when that is readable, else scientific.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if (-4..6).contains(&mag) {
        let decimals = (digits as i32 - 1 - mag).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.prec$e}", prec = digits.saturating_sub(1))
    }
}

/// Escapes text for HTML element content and attribute values.
pub fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_enough() {
        assert_eq!(six_digits(234.0), "234");
        assert_eq!(six_digits(3.2e5), "320000");
        assert_eq!(six_digits(1e10), "1e10");
        assert_eq!(six_digits(0.001), "0.001");
        assert_eq!(six_digits(1e-5), "1e-5");
        for v in [1.234567e-7, 0.123456, 77324.73, -88.2976, 1e10] {
            let back: f64 = six_digits(v).parse().unwrap();
            assert!(
                (back - v).abs() <= 1e-5 * v.abs(),
                "{v} -> {}",
                six_digits(v)
            );
        }
    }

    #[test]
    fn exact_text_is_short_when_exact_and_reads_back_bit_for_bit() {
        assert_eq!(exact_text(234.0), "234");
        assert_eq!(exact_text(3.2e5), "320000");
        assert_eq!(exact_text(1e10), "1e10");
        assert_eq!(exact_text(0.1), "0.1");
        assert_eq!(exact_text(1.0 / 3.0), round_trip(1.0 / 3.0));
        assert_eq!(exact_text(1234567.0), "1234567");
        let mut x = 1.234e-9_f64;
        while x < 1e12 {
            for v in [x, -x, x / 3.0, 1.0 + x] {
                let text = exact_text(v);
                assert_eq!(text.parse::<f64>(), Ok(v), "{v} -> {text}");
                if six_digits(v).parse::<f64>() == Ok(v) {
                    assert_eq!(text, six_digits(v));
                } else {
                    assert_eq!(text, round_trip(v));
                }
            }
            x *= 1.7;
        }
    }

    #[test]
    fn html_is_escaped() {
        assert_eq!(
            html_escape("<a href=\"x\">&</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;"
        );
    }
}
