//! The key path (`vehicle.sprung_mass`, `lqr.q.3`) at which serde_json gave up reading a config,
//! found from the error's position in the text: a second reading of the text up to there, by a JSON
//! scanner of its own, instead of a deserializer that tracks its path on every value (that one costs
//! the page about 8 KB of wasm gzipped, being generic over every type of the config).
//!
//! The paths are the ones a path-tracking deserializer (serde_path_to_error, a dev-dependency that the
//! tests compare with on every kind of error) gives:
//! - an error about a value (its type, its value, an unknown variant): the value's path, where the
//!   value stops before the error's position (a value serde_json rejects on its first byte, an object
//!   where a number belongs, ends after the position: the path is then the slot it was to fill);
//! - an unknown key: the key's path; a duplicate key: the object's;
//! - an error about the text itself (a syntax error, the end of the text): where a reader of the text
//!   is at its first invalid byte, which this module finds by checking the grammar itself. In a value:
//!   the value's path; where an object expects a key or its end: the object's path and `?`; where an
//!   array expects an element or its end: the element's path, or the array's at its end.

use serde_json::error::Category;

/// One step of a path: a key, an element, or a key not read (`?`).
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
    Unknown,
}

/// Where the scanner is in an object or an array.
#[derive(Debug, Clone, Copy, PartialEq)]
enum At {
    /// After `{` or `,` in an object, or after `[` or `,` in an array: a key, a value or the end next.
    Start,
    /// After an object's key (`:` next).
    Key,
    /// After `:`.
    Colon,
    /// After a value (`,` or the end next).
    Value,
}

struct Level {
    array: bool,
    at: At,
    /// The key or element being read.
    step: Step,
}

/// The path of serde_json's error `e` in reading `text`, as serde_path_to_error writes it
/// (`lqr.q[3]`, `.` for the whole config).
pub(super) fn error_path(text: &str, e: &serde_json::Error) -> String {
    let b = text.as_bytes();
    let pos = offset(text, e.line(), e.column());
    let data = e.classify() == Category::Data;
    // An array read into a struct with fewer fields: serde_json stops at the first byte of the first
    // element left over (peeked, one byte before `pos`), and the error is the array's.
    let extra = !data && e.to_string().starts_with("trailing characters");
    // A syntax error (or the end of the text) is at the first byte that is not JSON; an error that is
    // not (a number out of range, a value of the wrong type) comes after the text read so far.
    let syntax = (!data && !extra)
        .then(|| scan(text, b.len()))
        .filter(|s| s.invalid_at.is_some_and(|k| k <= pos));
    let syntax_error = syntax.is_some();
    let Scan {
        levels,
        in_token,
        invalid_at,
    } = syntax.unwrap_or_else(|| scan(text, if extra { pos.saturating_sub(1) } else { pos }));
    let Some(top) = levels.last() else {
        return ".".into();
    };
    let mut path: Vec<&Step> = levels[..levels.len() - 1].iter().map(|l| &l.step).collect();
    let own = match (syntax_error, top.at, top.array) {
        _ if extra => None,
        // In a token: a key cut short is no key; a scalar is its slot's.
        _ if in_token && top.at == At::Start && !top.array => Some(&Step::Unknown),
        _ if in_token => Some(&top.step),
        (false, At::Key, _) if e.to_string().starts_with("duplicate field") => None,
        // About a value (just read, or rejected at its first byte) or a key just read.
        (false, _, _) => Some(&top.step),
        (true, At::Colon, _) => Some(&top.step),
        (true, At::Key, _) => None,
        (true, At::Start | At::Value, false) => Some(&Step::Unknown),
        (true, At::Start, true) if next_is_end(b, invalid_at.unwrap_or(pos)) => None,
        (true, At::Start, true) => Some(&top.step),
        (true, At::Value, true) => None,
    };
    path.extend(own);
    if path.is_empty() {
        return ".".into();
    }
    // Written as serde_path_to_error writes a path: keys joined by `.`, an element as `[3]`, a key
    // not read as `?`, the whole config as `.`.
    let mut out = String::new();
    for (i, s) in path.iter().enumerate() {
        match s {
            Step::Index(k) => out.push_str(&format!("[{k}]")),
            Step::Key(k) => {
                if i > 0 {
                    out.push('.');
                }
                out.push_str(k);
            }
            Step::Unknown => out.push_str(if i > 0 { ".?" } else { "?" }),
        }
    }
    out
}

/// The byte offset of serde_json's (line, column): lines count from 1, columns are bytes from 0.
fn offset(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (start + column).min(text.len())
}

/// JSON's whitespace (not the form feed that `u8::is_ascii_whitespace` also takes).
fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | b'\r')
}

/// Whether the byte at `at`, or after whitespace, closes an array (or the text ends there).
fn next_is_end(b: &[u8], at: usize) -> bool {
    b.get(at..)
        .and_then(|r| r.iter().find(|&&c| !is_space(c)))
        .is_none_or(|&c| c == b']')
}

/// What a scan of the text found.
struct Scan {
    /// The objects and arrays open where the scan stopped.
    levels: Vec<Level>,
    /// It stopped inside a key or a scalar.
    in_token: bool,
    /// It stopped at this byte, where the text is not JSON (a token's first byte for a bad token; the
    /// text's length where it ended before its value did).
    invalid_at: Option<usize>,
}

/// Reads the text up to `end` or up to its first byte that is not JSON, whichever comes first.
fn scan(text: &str, end: usize) -> Scan {
    let b = text.as_bytes();
    let mut levels: Vec<Level> = Vec::new();
    let mut i = 0;
    let mut root_done = false;
    let stop = |levels: Vec<Level>, in_token: bool, invalid: bool, at: usize| Scan {
        levels,
        in_token,
        invalid_at: invalid.then_some(at),
    };
    loop {
        while i < end && is_space(b[i]) {
            i += 1;
        }
        if i >= end {
            let incomplete = end >= b.len() && !root_done;
            return stop(levels, false, incomplete, b.len());
        }
        let c = b[i];
        let top = levels.last().map(|l| (l.array, l.at));
        // What may come here: a value, a key, a `:`, a `,` or a closing bracket.
        let value_ok = match top {
            None => !root_done,
            Some((true, At::Start)) | Some((false, At::Colon)) => true,
            _ => false,
        };
        let key_ok = top == Some((false, At::Start));
        let mut value_read = false;
        match c {
            b'{' | b'[' if value_ok => {
                let array = c == b'[';
                levels.push(Level {
                    array,
                    at: At::Start,
                    step: if array { Step::Index(0) } else { Step::Unknown },
                });
                i += 1;
            }
            b'}' | b']' => {
                let array = c == b']';
                let fits = match top {
                    Some((a, At::Value)) => a == array,
                    // Empty (a comma before the end is not JSON).
                    Some((a, At::Start)) => a == array && !after_comma(b, i),
                    _ => false,
                };
                if !fits {
                    return stop(levels, false, true, i);
                }
                levels.pop();
                value_read = true;
                i += 1;
            }
            b':' if top == Some((false, At::Key)) => {
                if let Some(l) = levels.last_mut() {
                    l.at = At::Colon;
                }
                i += 1;
            }
            b',' if matches!(top, Some((_, At::Value))) => {
                if let Some(l) = levels.last_mut() {
                    l.at = At::Start;
                    l.step = match l.step {
                        Step::Index(k) => Step::Index(k + 1),
                        _ => Step::Unknown,
                    };
                }
                i += 1;
            }
            b'"' if value_ok || key_ok => {
                // The string as serde_json reads it (its escapes, a lone surrogate).
                let read = string_end(b, i)
                    .map(|close| (close, serde_json::from_str::<String>(&text[i..=close]).ok()));
                let (close, text) = match read {
                    Some((close, Some(text))) if close < end => (close, text),
                    Some((close, _)) if close >= end => return stop(levels, true, false, i),
                    _ => return stop(levels, true, true, i),
                };
                if key_ok {
                    if let Some(l) = levels.last_mut() {
                        l.step = Step::Key(text);
                        l.at = At::Key;
                    }
                } else {
                    value_read = true;
                }
                i = close + 1;
            }
            _ if value_ok => match scalar(b, i) {
                Some(to) if to <= end => {
                    value_read = true;
                    i = to;
                }
                token => return stop(levels, true, token.is_none(), i),
            },
            _ => return stop(levels, false, true, i),
        }
        if value_read {
            match levels.last_mut() {
                Some(l) => l.at = At::Value,
                None => root_done = true,
            }
        }
    }
}

/// Whether the last byte before `i`, past whitespace, is a comma.
fn after_comma(b: &[u8], i: usize) -> bool {
    b[..i]
        .iter()
        .rev()
        .find(|&&c| !is_space(c))
        .is_some_and(|&c| c == b',')
}

/// The index of the quote that closes the string opening at `i`, if it is a valid JSON string.
fn string_end(b: &[u8], i: usize) -> Option<usize> {
    let mut j = i + 1;
    while j < b.len() {
        match b[j] {
            b'"' => return Some(j),
            b'\\' => {
                match b.get(j + 1)? {
                    b'"' | b'\\' | b'/' | b'b' | b'f' | b'n' | b'r' | b't' => j += 2,
                    b'u' if b.get(j + 2..j + 6)?.iter().all(u8::is_ascii_hexdigit) => j += 6,
                    _ => return None,
                }
                continue;
            }
            c if c < 0x20 => return None,
            _ => {}
        }
        j += 1;
    }
    None
}

/// The end of the number or literal at `i`, as serde_json reads it; `None` if it stops inside (a
/// number is read as far as it goes, so `1.5.3` is `1.5` and then a `.` out of place).
fn scalar(b: &[u8], i: usize) -> Option<usize> {
    for word in [&b"true"[..], b"false", b"null"] {
        if b[i] == word[0] {
            return (b.get(i..i + word.len()) == Some(word)).then_some(i + word.len());
        }
    }
    let digits = |j: &mut usize| {
        let from = *j;
        while b.get(*j).is_some_and(u8::is_ascii_digit) {
            *j += 1;
        }
        *j > from
    };
    let mut j = i + usize::from(b[i] == b'-');
    if b.get(j) == Some(&b'0') {
        j += 1;
        if b.get(j).is_some_and(u8::is_ascii_digit) {
            return None;
        }
    } else if !digits(&mut j) {
        return None;
    }
    if b.get(j) == Some(&b'.') {
        j += 1;
        if !digits(&mut j) {
            return None;
        }
    }
    if matches!(b.get(j), Some(b'e' | b'E')) {
        j += 1;
        if matches!(b.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if !digits(&mut j) {
            return None;
        }
    }
    Some(j)
}

// The path-tracking reader is a dev-dependency of the native build only.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::core::scenario::{Preset, Scenario};
    use serde_json::Value;

    /// The path and message of the error in reading `text`, as serde_path_to_error names it.
    fn tracked(text: &str) -> Option<(String, String)> {
        let mut de = serde_json::Deserializer::from_str(text);
        let e = serde_path_to_error::deserialize::<_, Scenario>(&mut de).err()?;
        Some((e.path().to_string(), e.inner().to_string()))
    }

    fn ours(text: &str) -> Option<(String, String)> {
        let mut de = serde_json::Deserializer::from_str(text);
        let e = <Scenario as serde::Deserialize>::deserialize(&mut de).err()?;
        Some((error_path(text, &e), e.to_string()))
    }

    fn same(text: &str, seen: &mut usize) {
        let (a, b) = (tracked(text), ours(text));
        assert_eq!(a, b, "{text:?}");
        *seen += usize::from(a.is_some());
    }

    /// Every value of `v` (depth first), as the pointer that reaches it.
    fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    pointers(x, format!("{at}/{k}"), out);
                }
            }
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    pointers(x, format!("{at}/{i}"), out);
                }
            }
            _ => {}
        }
        out.push(at);
    }

    /// The configs: every preset's, written pretty (several lines) and compact.
    fn configs() -> Vec<Value> {
        Preset::ALL
            .iter()
            .map(|p| serde_json::from_str(&p.scenario().to_json_pretty()).unwrap())
            .collect()
    }

    const MARK: &str = "\"@@here@@\"";

    fn texts(v: &Value) -> [String; 2] {
        [
            serde_json::to_string_pretty(v).unwrap(),
            serde_json::to_string(v).unwrap(),
        ]
    }

    #[test]
    fn a_wrong_value_anywhere_is_named_as_the_tracking_reader_names_it() {
        let fragments = [
            "\"x\"",
            "1",
            "-1",
            "1.5",
            "1e400",
            "-1e400",
            "null",
            "true",
            "[]",
            "{}",
            "[1, 2]",
            "{\"a\": 1}",
            "[\"x\"]",
            "{\"x\": [}",
            "01",
            "1.",
            "-",
            "1e",
            "tru",
            "nul",
            "\"\\q\"",
            "\"abc",
            "[1,]",
            "{\"a\":1,}",
            "x",
            "1.5.3",
            "truex",
            "[1 2]",
            "{\"a\" 1}",
            "18446744073709551616",
            "\"bump\"",
            "\"A\"",
            "\"output\"",
            "[1e10, 1e8, 1, 1, 5]",
            "[1e10, 1e8, 1]",
        ];
        let mut seen = 0;
        for base in configs() {
            let mut at = Vec::new();
            pointers(&base, String::new(), &mut at);
            for p in &at {
                let mut v = base.clone();
                *v.pointer_mut(p).unwrap() = Value::String("@@here@@".into());
                for text in texts(&v) {
                    for f in fragments {
                        same(&text.replacen(MARK, f, 1), &mut seen);
                    }
                }
            }
        }
        assert!(seen > 5_000, "{seen}");
    }

    #[test]
    fn keys_unknown_repeated_or_misplaced_are_named_as_the_tracking_reader_names_them() {
        let mut seen = 0;
        for base in configs() {
            let mut at = Vec::new();
            pointers(&base, String::new(), &mut at);
            for p in &at {
                let Some(Value::Object(m)) = base.pointer(p) else {
                    continue;
                };
                let first = m.keys().next().cloned();
                for text in texts(&base) {
                    // The object's own text: its first key's line, where to add another.
                    let Some(first) = &first else { continue };
                    let needle = format!("\"{first}\":");
                    for (i, _) in text.match_indices(&needle) {
                        for extra in [
                            "\"no_such_key\": 1, ".to_string(),
                            format!("\"{first}\": null, "),
                            "1: 2, ".into(),
                            ", ".into(),
                            "\"x\" ".into(),
                        ] {
                            let mut t = text.clone();
                            t.insert_str(i, &extra);
                            same(&t, &mut seen);
                        }
                    }
                }
            }
        }
        assert!(seen > 200, "{seen}");
    }

    #[test]
    fn a_text_cut_short_or_broken_anywhere_is_named_as_the_tracking_reader_names_it() {
        let mut seen = 0;
        let base = &configs()[0];
        for text in texts(base) {
            for end in 0..=text.len() {
                if text.is_char_boundary(end) {
                    same(&text[..end], &mut seen);
                }
            }
            for at in (0..text.len()).filter(|&i| text.is_char_boundary(i)) {
                for c in [
                    ",", "}", "]", ":", "x", "\"", "{", "[", "0", "-", "\n", "\x0c", "\t",
                ] {
                    let mut t = text.clone();
                    t.insert_str(at, c);
                    same(&t, &mut seen);
                }
            }
        }
        for text in [
            "",
            " ",
            "[]",
            "3",
            "\"x\"",
            "{",
            "[",
            "{\"vehicle\": ",
            "{\"lqr\": {\"q\": [1,",
        ] {
            same(text, &mut seen);
        }
        assert!(seen > 20_000, "{seen}");
    }

    #[test]
    fn the_fuzz_corpus_is_named_as_the_tracking_reader_names_it() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz-corpus");
        let mut seen = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
            same(&text, &mut seen);
        }
    }

    #[test]
    fn positions_become_byte_offsets() {
        let text = "ab\ncdé\n\nf";
        assert_eq!(offset(text, 1, 0), 0);
        assert_eq!(offset(text, 1, 2), 2);
        assert_eq!(offset(text, 2, 0), 3);
        assert_eq!(offset(text, 2, 4), 7);
        assert_eq!(offset(text, 3, 0), 8);
        assert_eq!(offset(text, 4, 1), 10);
        assert_eq!(offset(text, 9, 9), text.len());
    }
}
