//! Permalinks: a scenario as a compact URL fragment, and back.
//!
//! The fragment lists only the keys that differ from the defaults, as `key=value` pairs joined by `&`,
//! with the same key paths as the page's controls and the CLI config (`lqr.q.0=1000000&pid.body.kp=4e5`).
//! `v` carries the config version; `noise=on` switches the white noise on. Numbers are written in Rust's
//! shortest round-trip form, so a decoded link reproduces the scenario bit for bit.
//!
//! Decoding never fails as a whole: each pair is applied on its own, and a pair whose key is unknown or
//! whose value is invalid is dropped with a message naming its key, so that key falls back to its default
//! while the others still apply.

use serde_json::Value;

use crate::controls::{self, FieldError, Raw};
use crate::scenario::{Scenario, CONFIG_VERSION};

/// Leaf values of a scenario by key path (`noise` appears as `noise` = on/off plus its own keys).
fn leaves(s: &Scenario) -> Vec<(String, Value)> {
    fn walk(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
        match v {
            Value::Object(m) => {
                for (k, v) in m {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&p, v, out);
                }
            }
            Value::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    walk(&format!("{prefix}.{i}"), v, out);
                }
            }
            other => out.push((prefix.to_string(), other.clone())),
        }
    }
    let mut out = Vec::new();
    let mut v = serde_json::to_value(s).unwrap_or(Value::Null);
    let noise = v.as_object_mut().and_then(|m| m.remove("noise"));
    walk("", &v, &mut out);
    match noise {
        Some(n @ Value::Object(_)) => {
            out.push(("noise".into(), Value::String("on".into())));
            walk("noise", &n, &mut out);
        }
        _ => out.push(("noise".into(), Value::String("off".into()))),
    }
    out
}

fn value_text(v: &Value) -> String {
    match v {
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => format!("{x}"),
            _ => n.to_string(),
        },
        Value::String(s) => s.clone(),
        Value::Bool(b) => b.to_string(),
        _ => String::new(),
    }
}

/// Percent-encodes what is not safe in a fragment value.
fn escape(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~+".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

fn unescape(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && s.is_char_boundary(i + 1)
            && s.is_char_boundary(i + 3)
        {
            if let Ok(b) = u8::from_str_radix(&s[i + 1..i + 3], 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The fragment (without `#`) for `s`: the version, then only the keys that differ from the defaults.
pub fn encode(s: &Scenario) -> String {
    // Noise keys are compared with the default noise; `noise` itself with "off".
    let mut defaults = leaves(&Scenario {
        noise: Some(crate::scenario::Noise::default()),
        ..Scenario::default()
    });
    for (p, v) in defaults.iter_mut() {
        if p == "noise" {
            *v = Value::String("off".into());
        }
    }
    let mut parts = vec![format!("v={CONFIG_VERSION}")];
    for (path, v) in leaves(s) {
        if path == "version" {
            continue;
        }
        let default = defaults.iter().find(|(p, _)| *p == path).map(|(_, d)| d);
        if default != Some(&v) {
            parts.push(format!("{}={}", path, escape(&value_text(&v))));
        }
    }
    parts.join("&")
}

/// A decoded fragment: the scenario and the pairs that were dropped, each with its message.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    pub scenario: Scenario,
    pub errors: Vec<FieldError>,
}

fn raw_value(path: &str, text: &str) -> Raw {
    if path == "noise" {
        return Raw::Bool(matches!(text, "on" | "true" | "1"));
    }
    match controls::spec(path).map(|s| s.kind) {
        Some(controls::Kind::Check) => Raw::Bool(matches!(text, "true" | "on" | "1")),
        Some(controls::Kind::Select(_)) => Raw::Text(text.to_string()),
        _ => match text.parse::<f64>() {
            Ok(x) => Raw::Number(x),
            Err(_) if text == "true" || text == "false" => Raw::Bool(text == "true"),
            Err(_) => Raw::Text(text.to_string()),
        },
    }
}

/// Reads a fragment (with or without the leading `#`). See the module docs.
pub fn decode(fragment: &str) -> Decoded {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    let mut scenario = Scenario::default();
    let mut errors = Vec::new();
    // Noise switches first, so that noise.* keys apply to the noise they belong to.
    let mut pairs: Vec<(String, String)> = fragment
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let (k, v) = p.split_once('=').unwrap_or((p, ""));
            (unescape(k), unescape(v))
        })
        .collect();
    pairs.sort_by_key(|(k, _)| if k == "noise" { 0 } else { 1 });
    for (key, text) in pairs {
        if key == "v" || key == "version" {
            match text.parse::<u32>() {
                Ok(v) if (1..=CONFIG_VERSION).contains(&v) => {}
                _ => errors.push(FieldError {
                    field: "version".into(),
                    message: format!("version: this page reads versions 1 to {CONFIG_VERSION}, the link says {text:?}; reading it as version {CONFIG_VERSION}"),
                }),
            }
            continue;
        }
        let raw = raw_value(&key, &text);
        if key.starts_with("noise.") && scenario.noise.is_none() {
            // Settings of a noise that is off: nothing to apply.
            continue;
        }
        match controls::apply(&scenario, &[(key.clone(), raw)]) {
            Ok(candidate) => match candidate.validate() {
                Ok(()) => scenario = candidate,
                Err(e) => errors.push(FieldError {
                    field: key.clone(),
                    message: e.to_string(),
                }),
            },
            Err(e) => errors.push(FieldError {
                field: key.clone(),
                message: e.message,
            }),
        }
    }
    Decoded { scenario, errors }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Noise, Preset};

    #[test]
    fn defaults_encode_to_the_version_alone() {
        assert_eq!(encode(&Scenario::default()), "v=1");
        assert_eq!(decode("v=1").scenario, Scenario::default());
        assert_eq!(decode("").scenario, Scenario::default());
    }

    #[test]
    fn presets_round_trip_compactly() {
        for p in Preset::ALL {
            let s = p.scenario();
            let f = encode(&s);
            assert!(f.len() < 60, "{f}");
            let d = decode(&f);
            assert!(d.errors.is_empty(), "{:?}", d.errors);
            assert_eq!(d.scenario, s, "{f}");
        }
        assert_eq!(
            encode(&Preset::SprungMassPlus20.scenario()),
            "v=1&sprung_mass_error=0.2"
        );
    }

    #[test]
    fn every_kind_of_change_round_trips_exactly() {
        let mut s = Scenario::default();
        s.lqr.q[0] = 1234567.891;
        s.lqr.r = 1e-7;
        s.pid.travel.enabled = false;
        s.pid.body.kd = 0.0;
        s.road.kind = crate::scenario::RoadKind::Step;
        s.noise = Some(Noise {
            power: 3e-6,
            sample_time: 0.05,
            seed: 42,
        });
        s.vehicle.sprung_mass = 1.0 / 3.0;
        let f = encode(&s);
        let d = decode(&f);
        assert!(d.errors.is_empty(), "{:?}", d.errors);
        assert_eq!(d.scenario, s, "{f}");
    }

    #[test]
    fn a_bad_key_falls_back_to_its_default_only() {
        let d = decode(
            "#v=1&lqr.r=0&vehicle.sprung_mass=300&nonsense=4&road.kind=%3Cscript%3E&lqr.q.1=abc",
        );
        assert_eq!(d.scenario.vehicle.sprung_mass, 300.0);
        assert_eq!(d.scenario.lqr.r, 1.0);
        assert_eq!(d.scenario.road.kind, Scenario::default().road.kind);
        assert_eq!(d.scenario.lqr.q[1], 1e8);
        let fields: Vec<&str> = d.errors.iter().map(|e| e.field.as_str()).collect();
        assert_eq!(fields, ["lqr.r", "nonsense", "road.kind", "lqr.q.1"]);
        assert!(d.errors[0].message.contains("lqr.r"));
    }

    #[test]
    fn hostile_fragments_do_not_panic() {
        for f in [
            "%",
            "%%",
            "%zz",
            "=",
            "&&&",
            "v=99",
            "lqr.q.9=1",
            "lqr.q=1",
            "noise.seed=-1",
            "noise=on&noise.seed=1.5",
            "duration=1e9",
            "dt=0",
            "a.b.c.d.e=1",
            "vehicle=1",
            "\u{1F600}=\u{1F600}",
            "v=1&v=x",
        ] {
            let _ = decode(f);
        }
    }
}
