//! Permalinks: a scenario as a compact URL fragment, and back.
//!
//! The fragment lists only the keys that differ from the defaults, as `key=value` pairs joined by `&`,
//! with the same key paths as the page's controls and the CLI config (`lqr.q.0=1000000&pid.body.kp=4e5`).
//! `v` carries the config version; `noise=on` switches the white noise on. Numbers are written in the
//! shortest form that reads back to the same `f64` ([`crate::present::format::round_trip`]: `0.2`, `1e-7`,
//! `10000000000`), integers (seeds) as integers, so a decoded link reproduces the scenario bit for bit:
//! `decode(encode(s)).scenario == s` for every valid `s`, whatever the order of the pairs.
//!
//! Decoding never fails as a whole: a pair whose key is unknown or whose value cannot be read is dropped
//! with a message naming its key. If the pairs that remain are valid together, they all apply at once;
//! otherwise a pair whose value is out of range (alone or together with the others, such as `dt` larger
//! than `duration`) is dropped too, with the validation message, so that key falls back to its default
//! while the others still apply. Keys and values are only ever treated as text.

use serde_json::Value;

use crate::core::scenario::{Preset, Scenario, CONFIG_VERSION};
use crate::error::FieldError;
use crate::present::controls::{self, Raw};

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
            Some(x) if n.is_f64() => crate::present::format::round_trip(x),
            _ => n.to_string(),
        },
        Value::String(s) => s.clone(),
        Value::Bool(b) => b.to_string(),
        // The one nullable number, actuator.max_force: null (unlimited) is written as the page's 0.
        Value::Null => "0".into(),
        _ => String::new(),
    }
}

/// Percent-encodes what is not safe in a fragment value.
fn percent_encode(s: &str) -> String {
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
///
/// A scenario of the hardware mode ([`Scenario::hardware_on`]) is written relative to the "Realistic
/// hardware" preset when that is shorter: `preset=realistic_hardware`, then only the keys that differ
/// from the preset (so its link stays short). Every other scenario is written as before.
pub fn encode(s: &Scenario) -> String {
    let plain = encode_from(s, &Scenario::default(), None);
    if !s.hardware_on() {
        return plain;
    }
    let p = Preset::RealisticHardware;
    let relative = encode_from(s, &p.scenario(), Some(p.key()));
    if relative.len() < plain.len() {
        relative
    } else {
        plain
    }
}

/// The fragment of `s` relative to `base` (the defaults, or the preset `preset`).
fn encode_from(s: &Scenario, base: &Scenario, preset: Option<&str>) -> String {
    // Noise keys are compared with the base's noise (or the default noise); `noise` itself with the
    // base's on/off.
    let mut defaults = leaves(&Scenario {
        noise: Some(base.noise.unwrap_or_default()),
        ..base.clone()
    });
    for (p, v) in defaults.iter_mut() {
        if p == "noise" {
            *v = Value::String(if base.noise.is_some() { "on" } else { "off" }.into());
        }
    }
    let mut parts = vec![format!("v={CONFIG_VERSION}")];
    if let Some(key) = preset {
        parts.push(format!("preset={key}"));
    }
    for (path, v) in leaves(s) {
        if path == "version" {
            continue;
        }
        let default = defaults.iter().find(|(p, _)| *p == path).map(|(_, d)| d);
        if default != Some(&v) {
            parts.push(format!("{}={}", path, percent_encode(&value_text(&v))));
        }
    }
    parts.join("&")
}

/// The page option for projector mode: `present=1` in a fragment switches it on (it is not a config
/// key, so a link carries it beside the scenario and [`decode`] leaves the scenario alone).
pub const PRESENT_KEY: &str = "present";

/// Whether `fragment` asks for projector mode (`present=1`, `on` or `true`).
pub fn present_flag(fragment: &str) -> bool {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    fragment
        .split('&')
        .filter_map(|p| p.split_once('='))
        .any(|(k, v)| unescape(k) == PRESENT_KEY && switch(&unescape(v)) == Some(true))
}

/// `fragment` with projector mode on or off.
pub fn with_present(fragment: &str, on: bool) -> String {
    let kept: Vec<&str> = fragment
        .split('&')
        .filter(|p| !p.is_empty() && p.split_once('=').map_or(*p, |(k, _)| k) != PRESENT_KEY)
        .collect();
    let mut out = kept.join("&");
    if on {
        out.push_str("&present=1");
    }
    out
}

/// A decoded fragment: the scenario and the pairs that were dropped, each with its message.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    pub scenario: Scenario,
    pub errors: Vec<FieldError>,
}

/// Reads `text` as on/off (`on`, `true`, `1` / `off`, `false`, `0`).
fn switch(text: &str) -> Option<bool> {
    match text {
        "on" | "true" | "1" => Some(true),
        "off" | "false" | "0" => Some(false),
        _ => None,
    }
}

fn raw_value(path: &str, text: &str) -> Raw {
    match controls::spec(path).map(|s| s.kind) {
        Some(controls::Kind::Check) => switch(text)
            .map(Raw::Bool)
            .unwrap_or_else(|| Raw::Text(text.to_string())),
        Some(controls::Kind::Select(_)) => Raw::Text(text.to_string()),
        _ => match crate::numeric::decimal::parse(text) {
            Some(x) => Raw::Number(x),
            None if text == "true" || text == "false" => Raw::Bool(text == "true"),
            None => Raw::Text(text.to_string()),
        },
    }
}

/// Sets the unsigned-integer key `key` (a seed) to `n` exactly (an `f64` would round seeds above 2⁵³).
/// `None` if `key` is not an unsigned-integer key of `s`.
fn set_integer(s: &Scenario, key: &str, n: u64) -> Option<Scenario> {
    let mut v = serde_json::to_value(s).ok()?;
    let slot = crate::core::scenario::config_slot(&mut v, key)?;
    if !slot.is_u64() {
        return None;
    }
    *slot = Value::from(n);
    Scenario::from_json_unchecked(&v.to_string()).ok()
}

/// Applies one pair to `s` (types and keys checked, ranges not).
fn apply_pair(s: &Scenario, key: &str, text: &str) -> Result<Scenario, FieldError> {
    if key == "noise" {
        let on = switch(text).ok_or_else(|| FieldError {
            field: "noise".into(),
            message: format!("noise must be on or off, got {text:?}"),
        })?;
        return controls::apply(s, &[("noise".into(), Raw::Bool(on))]);
    }
    if let Ok(n) = text.parse::<u64>() {
        if let Some(out) = set_integer(s, key, n) {
            return Ok(out);
        }
    }
    controls::apply(s, &[(key.to_string(), raw_value(key, text))])
}

/// Applies `pairs` in order to the defaults, each only if it can be read.
fn apply_all(
    base: &Scenario,
    pairs: &[(String, String)],
    errors: &mut Vec<FieldError>,
) -> (Scenario, Vec<(String, String)>) {
    let mut scenario = base.clone();
    let mut applied = Vec::new();
    for (key, text) in pairs {
        if key.starts_with("noise.") && scenario.noise.is_none() {
            // Settings of a noise that is off: nothing to apply.
            continue;
        }
        match apply_pair(&scenario, key, text) {
            Ok(candidate) => {
                scenario = candidate;
                applied.push((key.clone(), text.clone()));
            }
            Err(e) => errors.push(e),
        }
    }
    (scenario, applied)
}

/// Reads a fragment (with or without the leading `#`). See the module docs. The messages come in the
/// order of their keys in the fragment.
pub fn decode(fragment: &str) -> Decoded {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    let order: Vec<String> = fragment
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let k = unescape(p.split_once('=').map_or(p, |(k, _)| k));
            if k == "v" {
                "version".to_string()
            } else {
                k
            }
        })
        .collect();
    let mut decoded = decode_unordered(fragment);
    let rank = |e: &FieldError| {
        order
            .iter()
            .position(|k| *k == e.field)
            .unwrap_or(order.len())
    };
    crate::numeric::sort_by(&mut decoded.errors, |a, b| rank(a).cmp(&rank(b)));
    decoded
}

fn decode_unordered(fragment: &str) -> Decoded {
    let mut errors = Vec::new();
    let mut base = Scenario::default();
    let mut pairs: Vec<(String, String)> = Vec::new();
    for p in fragment.split('&').filter(|p| !p.is_empty()) {
        let (k, v) = p.split_once('=').unwrap_or((p, ""));
        let (key, text) = (unescape(k), unescape(v));
        if key.is_empty() {
            // "=x" or "=": no key, nothing to apply.
            continue;
        }
        if key == PRESENT_KEY {
            // A page option, not a config key: projector mode (see [`present_flag`]).
            if switch(&text).is_none() {
                errors.push(FieldError {
                    field: PRESENT_KEY.into(),
                    message: format!("{PRESENT_KEY} must be 1 or 0, got {text:?}"),
                });
            }
            continue;
        }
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
        if key == "preset" {
            match Preset::from_key(&text) {
                Some(p) => base = p.scenario(),
                None => errors.push(FieldError {
                    field: "preset".into(),
                    message: format!(
                        "preset: no preset is called {text:?}; reading the link without it"
                    ),
                }),
            }
            continue;
        }
        pairs.push((key, text));
    }
    // Noise switches first, so that noise.* keys apply to the noise they belong to.
    crate::numeric::sort_by(&mut pairs, |a, b| (a.0 != "noise").cmp(&(b.0 != "noise")));

    // Every readable pair at once: a valid link decodes exactly, whatever its order.
    let (scenario, mut pairs) = apply_all(&base, &pairs, &mut errors);
    let mut validation = scenario.validate();
    if validation.is_ok() {
        return Decoded { scenario, errors };
    }
    // Drop the pairs that validation names, one key at a time.
    let mut later = Vec::new();
    while let Err(e) = validation {
        let field = e.field().unwrap_or_default();
        let named =
            |k: &str| !field.is_empty() && (k == field || k.starts_with(&format!("{field}.")));
        if !pairs.iter().any(|(k, _)| named(k)) {
            break;
        }
        let key = pairs
            .iter()
            .rev()
            .find(|(k, _)| named(k))
            .map(|(k, _)| k.clone())
            .unwrap_or_default();
        pairs.retain(|(k, _)| *k != key);
        later.push(FieldError {
            field: key,
            message: e.to_string(),
        });
        let (candidate, remaining) = apply_all(&base, &pairs, &mut Vec::new());
        pairs = remaining;
        validation = candidate.validate();
        if validation.is_ok() {
            errors.extend(later);
            return Decoded {
                scenario: candidate,
                errors,
            };
        }
    }
    // A conflict that names no pair of its own: keep each pair only if the result stays valid.
    errors.extend(later);
    let mut scenario = base;
    for (key, text) in pairs {
        if key.starts_with("noise.") && scenario.noise.is_none() {
            continue;
        }
        match apply_pair(&scenario, &key, &text) {
            Ok(candidate) => match candidate.validate() {
                Ok(()) => scenario = candidate,
                Err(e) => errors.push(FieldError {
                    field: key.clone(),
                    message: e.to_string(),
                }),
            },
            Err(e) => errors.push(e),
        }
    }
    Decoded { scenario, errors }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::{Noise, Preset};

    #[test]
    fn defaults_encode_to_the_version_alone() {
        assert_eq!(encode(&Scenario::default()), "v=1");
        assert_eq!(decode("v=1").scenario, Scenario::default());
        assert_eq!(decode("").scenario, Scenario::default());
    }

    #[test]
    fn the_projector_flag_is_a_page_option_not_a_config_key() {
        let d = decode("v=1&vehicle.sprung_mass=300&present=1");
        assert!(d.errors.is_empty(), "{:?}", d.errors);
        assert_eq!(d.scenario.vehicle.sprung_mass, 300.0);
        assert!(present_flag("#v=1&present=1"));
        assert!(!present_flag("v=1&present=0"));
        assert!(!present_flag("v=1"));
        let d = decode("v=1&present=maybe");
        assert_eq!(d.errors.len(), 1);
        assert!(d.errors[0].message.contains("present"));
        assert_eq!(with_present("v=1&present=1", false), "v=1");
        assert_eq!(with_present("v=1", true), "v=1&present=1");
        assert_eq!(with_present("v=1&present=1", true), "v=1&present=1");
    }

    #[test]
    fn presets_round_trip_compactly() {
        for p in Preset::ALL {
            let s = p.scenario();
            let f = encode(&s);
            // The tuned PID preset carries its four gains, a benchmark its vehicle and road.
            assert!(f.len() < 240, "{f}");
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
        s.road.kind = crate::core::scenario::RoadKind::Step;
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
    fn seeds_classes_and_coupled_keys_round_trip() {
        let mut s = Scenario::default();
        s.road.kind = crate::core::scenario::RoadKind::Iso8608;
        s.road.class = crate::core::scenario::RoadClass::H;
        s.road.seed = (1 << 53) + 1;
        s.noise = Some(Noise {
            seed: u64::MAX,
            ..Noise::default()
        });
        // Valid together, but not one at a time in the order of the link.
        s.duration = 2000.0;
        s.dt = 0.01;
        let f = encode(&s);
        let d = decode(&f);
        assert!(d.errors.is_empty(), "{f}: {:?}", d.errors);
        assert_eq!(d.scenario, s, "{f}");
        let d = decode("v=1&duration=0.0005&dt=0.0001");
        assert!(d.errors.is_empty(), "{:?}", d.errors);
        assert_eq!((d.scenario.duration, d.scenario.dt), (0.0005, 0.0001));
        // Tiny and huge numbers are written compactly.
        s.lqr.r = 1e-300;
        s.lqr.q[0] = 1e300;
        let f = encode(&s);
        assert!(
            f.contains("lqr.r=1e-300") && f.contains("lqr.q.0=1e300"),
            "{f}"
        );
        assert_eq!(decode(&f).scenario, s);
    }

    #[test]
    fn an_out_of_range_pair_falls_back_alone() {
        // dt > duration names dt: dt falls back, duration and the rest apply.
        let d = decode("v=1&duration=2000&dt=0.01&lqr.r=-1&vehicle.sprung_mass=300");
        assert_eq!(d.scenario.duration, 2000.0);
        assert_eq!(d.scenario.dt, 0.01);
        assert_eq!(d.scenario.vehicle.sprung_mass, 300.0);
        assert_eq!(d.scenario.lqr.r, 1.0);
        let fields: Vec<&str> = d.errors.iter().map(|e| e.field.as_str()).collect();
        assert_eq!(fields, ["lqr.r"]);
        let d = decode("duration=1&dt=2&noise=maybe&pid.body.enabled=<b>");
        assert_eq!(d.scenario.duration, 1.0);
        assert_eq!(d.scenario.dt, Scenario::default().dt);
        let fields: Vec<&str> = d.errors.iter().map(|e| e.field.as_str()).collect();
        assert_eq!(fields, ["dt", "noise", "pid.body.enabled"]);
        assert!(d.scenario.pid.body.enabled);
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
