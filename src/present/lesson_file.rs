//! The reader of lesson files: a JSON object whose values are strings, arrays of strings or `null`
//! (all a lesson has). A small reader of its own, so that every message names the key it is about
//! and the page's wasm carries no second serde_json deserializer.

/// A value of a lesson file.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Null,
    Text(String),
    List(Vec<String>),
}

struct Reader<'a> {
    s: &'a [u8],
    i: usize,
}

impl Reader<'_> {
    fn skip_ws(&mut self) {
        while self.i < self.s.len() && matches!(self.s[self.i], b' ' | b'\n' | b'\r' | b'\t') {
            self.i += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_ws();
        self.s.get(self.i).copied()
    }

    fn expect(&mut self, c: u8, what: &str) -> Result<(), String> {
        if self.peek() == Some(c) {
            self.i += 1;
            Ok(())
        } else {
            Err(format!("expected {what} at byte {}", self.i))
        }
    }

    fn hex4(&mut self) -> Result<u32, String> {
        let h = self
            .s
            .get(self.i..self.i + 4)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u32::from_str_radix(h, 16).ok())
            .ok_or_else(|| format!("a bad \\u escape at byte {}", self.i))?;
        self.i += 4;
        Ok(h)
    }

    fn string(&mut self) -> Result<String, String> {
        self.expect(b'"', "a string")?;
        let mut out: Vec<u8> = Vec::new();
        loop {
            let Some(&c) = self.s.get(self.i) else {
                return Err("an unterminated string".into());
            };
            self.i += 1;
            match c {
                b'"' => break,
                b'\\' => {
                    let Some(&e) = self.s.get(self.i) else {
                        return Err("an unterminated string".into());
                    };
                    self.i += 1;
                    let ch = match e {
                        b'"' => '"',
                        b'\\' => '\\',
                        b'/' => '/',
                        b'b' => '\u{8}',
                        b'f' => '\u{c}',
                        b'n' => '\n',
                        b'r' => '\r',
                        b't' => '\t',
                        b'u' => {
                            let hi = self.hex4()?;
                            let code = if (0xD800..0xDC00).contains(&hi)
                                && self.s.get(self.i..self.i + 2) == Some(b"\\u")
                            {
                                self.i += 2;
                                let lo = self.hex4()?;
                                0x10000 + ((hi - 0xD800) << 10) + (lo.wrapping_sub(0xDC00) & 0x3FF)
                            } else {
                                hi
                            };
                            char::from_u32(code).unwrap_or('\u{FFFD}')
                        }
                        _ => return Err(format!("a bad escape at byte {}", self.i - 1)),
                    };
                    let mut buf = [0u8; 4];
                    out.extend_from_slice(ch.encode_utf8(&mut buf).as_bytes());
                }
                c if c < 0x20 => return Err("a control character in a string".into()),
                c => out.push(c),
            }
        }
        String::from_utf8(out).map_err(|_| "a string that is not UTF-8".into())
    }

    fn value(&mut self) -> Result<Value, &'static str> {
        match self.peek() {
            Some(b'"') => self.string().map(Value::Text).map_err(|_| "a bad string"),
            Some(b'[') => {
                self.i += 1;
                let mut items = Vec::new();
                if self.peek() == Some(b']') {
                    self.i += 1;
                    return Ok(Value::List(items));
                }
                loop {
                    if self.peek() != Some(b'"') {
                        return Err("a list of strings");
                    }
                    items.push(self.string().map_err(|_| "a bad string")?);
                    match self.peek() {
                        Some(b',') => self.i += 1,
                        Some(b']') => {
                            self.i += 1;
                            return Ok(Value::List(items));
                        }
                        _ => return Err("a list of strings"),
                    }
                }
            }
            Some(b'n') if self.s.get(self.i..self.i + 4) == Some(b"null") => {
                self.i += 4;
                Ok(Value::Null)
            }
            _ => Err("a string, a list of strings or null"),
        }
    }
}

/// Reads a JSON object of strings, lists of strings and nulls, in file order. A message names the key
/// whose value is bad.
pub fn read_object(text: &str) -> Result<Vec<(String, Value)>, String> {
    let mut r = Reader {
        s: text.as_bytes(),
        i: 0,
    };
    r.expect(b'{', "an object")?;
    let mut out: Vec<(String, Value)> = Vec::new();
    if r.peek() == Some(b'}') {
        r.i += 1;
    } else {
        loop {
            let key = r.string()?;
            r.expect(b':', "':'")?;
            let value = r
                .value()
                .map_err(|what| format!("{key}: expected {what}"))?;
            if out.iter().any(|(k, _)| *k == key) {
                return Err(format!("{key}: given twice"));
            }
            out.push((key, value));
            match r.peek() {
                Some(b',') => r.i += 1,
                Some(b'}') => {
                    r.i += 1;
                    break;
                }
                _ => return Err(format!("expected ',' or '}}' at byte {}", r.i)),
            }
        }
    }
    if r.peek().is_some() {
        return Err(format!("text after the object at byte {}", r.i));
    }
    Ok(out)
}

/// Reads a JSON array of strings (the lessons' index).
pub fn read_list(text: &str) -> Result<Vec<String>, String> {
    let mut r = Reader {
        s: text.as_bytes(),
        i: 0,
    };
    match r.value() {
        Ok(Value::List(items)) if r.peek().is_none() => Ok(items),
        _ => Err("expected a list of file names".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_serde_json_reads() {
        let text = r#" { "a": "x \"q\" \\ \/ \n \u00e9 \ud83d\ude00 é", "b": ["1", "2"], "c": null, "d": [] } "#;
        let got = read_object(text).unwrap();
        let want: serde_json::Value = serde_json::from_str(text).unwrap();
        assert_eq!(
            got[0].1,
            Value::Text(want["a"].as_str().unwrap().to_string())
        );
        assert_eq!(got[1].1, Value::List(vec!["1".into(), "2".into()]));
        assert_eq!(got[2].1, Value::Null);
        assert_eq!(got[3].1, Value::List(vec![]));
        assert_eq!(
            read_list(r#"["a.json", "b.json"]"#).unwrap(),
            ["a.json", "b.json"]
        );
    }

    #[test]
    fn hostile_text_is_an_error_naming_the_key() {
        for (text, needle) in [
            (r#"{"fragment": 3}"#, "fragment"),
            (r#"{"text": ["a", 2]}"#, "text"),
            (r#"{"a": "x", "a": "y"}"#, "given twice"),
            (r#"{"a": "x""#, "expected"),
            (r#"{"a": "x"} trailing"#, "after"),
            (r#"{"a": "\q"}"#, "a"),
            (r#"{"a": "\u12"}"#, "a"),
            ("[", "object"),
            ("", "object"),
            ("{\"a\": \"x\u{1}\"}", "a"),
        ] {
            let e = read_object(text).unwrap_err();
            assert!(e.contains(needle), "{text}: {e}");
        }
        assert!(read_list("{}").is_err());
        assert!(read_list(r#"["a", 1]"#).is_err());
        assert!(read_list(r#"["a"] x"#).is_err());
    }
}
