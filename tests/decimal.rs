//! `numeric::decimal::through_json`, the page's reading of a number, against `str::parse::<f64>`, which
//! it stands for: the same inputs accepted and the same bits, on hand-picked cases (signs, the
//! infinities and NaN in any case, dots and exponents, leading zeros, halfway and subnormal numbers,
//! the ends of the range, long mantissas and exponents) and on random strings and numbers.

use sprung::numeric::decimal::through_json;

fn same(s: &str) {
    let want = s.parse::<f64>().ok();
    let got = through_json(s);
    assert_eq!(
        got.map(f64::to_bits),
        want.map(f64::to_bits),
        "{s:?}: {got:?} against {want:?}"
    );
}

#[test]
fn hand_picked_cases_read_as_str_parse_reads_them() {
    let cases = [
        "", "+", "-", ".", "+.", "e", "e5", ".e5", "1e", "1e+", "1e-", "1e+-5", "--1", "+-1", " 1", "1 ",
        "1_000", "0x10", "1,5", "١", "0", "-0", "+0", "00", "-00.000", "0e0", "0e999999999999999999",
        "-0e-99999999999999", "0.", ".0", "5.", ".5", "-.5", "+5.", "1.2.3", "1e5.0", "1E5", "1e05",
        "1e+005", "007", "-007.25", "000000000000000000000000001", "inf", "-inf", "+inf", "INF", "Inf",
        "infinity", "-Infinity", "INFINITY", "infin", "nan", "NaN", "-nan", "+NAN", "nana", "in", "n",
        "1.7976931348623157e308", "1.7976931348623158e308", "1.7976931348623159e308", "1e308",
        "1e309", "-1e309", "179769313486231580793728971405303415079934132710037826936173778980444968292764750946649017977587207096330286416692887910946555547851940402630657488671505820681908902000708383676273854845817711531764475730270069855571366959622842914819860834936475292719074168444365510704342711559699508093042880177904174497791", "2.2250738585072014e-308",
        "2.2250738585072011e-308", "4.9406564584124654e-324", "2.4703282292062327e-324",
        "2.4703282292062328e-324", "1e-324", "1e-400", "-1e-400", "1e-99999999999999999999",
        "1e99999999999999999999", "123456789012345678901234567890e-10", "9007199254740993",
        "9007199254740992.5", "0.1", "0.30000000000000004", "1e22", "1e23", "8.589973e9",
        "2.2204460492503131e-16", "0.000000000000000000000000000000000000000001e42",
        "1.00000000000000011102230246251565404236316680908203125",
        "1.00000000000000011102230246251565404236316680908203124",
        "1.00000000000000011102230246251565404236316680908203126", "1e6", "100000", "5240", "3.8e6",
        "1e-5", "-999e-3", "٣", "1\u{0}", "1e5\n",
    ];
    for s in cases {
        same(s);
    }
    // Past 768 digits: a halfway case whose remaining digits are zeros, in the integer or the
    // fraction (serde_json would take an integer's trailing zeros for digits that are not); and
    // exponents that core stops reading at 0x10000.
    let zeros = |n: usize| "0".repeat(n);
    let long = [
        format!("9007199254740993{}e-753", zeros(753)),
        format!("9007199254740993{}.000e-753", zeros(753)),
        format!("9007199254740993{}1e-754", zeros(753)),
        format!("9007199254740993.{}", zeros(1000)),
        format!("0.{}9007199254740993{}e1017", zeros(1000), zeros(800)),
        format!("1{}e-1500", zeros(1500)),
        format!("1{}e-1501", zeros(1500)),
        format!("0.{}1e700001", zeros(700_000)),
        format!("0.{}1e70001", zeros(70_000)),
        format!("1{}e-70000", zeros(70_000)),
        "1e65535".to_string(),
        "1e65536".to_string(),
        "1e-65536".to_string(),
        "1e655360".to_string(),
        format!("{}1e-70000", zeros(70_000)),
        format!("1e{}1", zeros(30)),
        format!("1e-{}1", zeros(30)),
    ];
    for s in &long {
        same(s);
    }
}

#[test]
fn random_strings_and_numbers_read_as_str_parse_reads_them() {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = move |n: u64| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x % n
    };
    // Strings of the characters the grammar uses, and a few it does not.
    let alphabet: Vec<char> = "0123456789..eE+-nafity0 x".chars().collect();
    let mut accepted = 0;
    for _ in 0..200_000 {
        let len = 1 + next(12) as usize;
        let s: String = (0..len)
            .map(|_| alphabet[next(alphabet.len() as u64) as usize])
            .collect();
        same(&s);
        accepted += usize::from(s.parse::<f64>().is_ok());
    }
    assert!(
        accepted > 10_000,
        "{accepted} of the random strings are numbers"
    );
    // Numbers: any bit pattern, written shortest, in exponent form, with 17 and 25 digits, with
    // leading zeros, a leading plus or a trailing dot.
    for _ in 0..200_000 {
        let v = f64::from_bits(next(u64::MAX));
        for s in [
            format!("{v}"),
            format!("{v:e}"),
            format!("{v:.17e}"),
            format!("{v:.25e}"),
            format!("+{v:E}"),
            format!("000{}", v.abs()),
            format!("{}.", v.abs().trunc()),
        ] {
            same(&s);
        }
    }
    // Decimal strings of random digits, near halfway cases and across the range.
    for _ in 0..100_000 {
        let digits: String = (0..1 + next(40))
            .map(|_| char::from(b'0' + next(10) as u8))
            .collect();
        let exp = next(700) as i64 - 350;
        same(&format!("{digits}e{exp}"));
        same(&format!("0.{digits}e{exp}"));
    }
}
