//! The generators of `tests/fuzz_campaign.rs`: payload strings, extreme numbers, hostile JSON values,
//! configs and fragments, control values, and valid-range scenarios.

use crate::common::{set_dotted, Rng};
use crate::MAX_CASE_STEPS;
use serde_json::{json, Map, Value};
use sprung::core::scenario::{Noise, RoadClass, RoadKind};
use sprung::present::controls::Raw;
use sprung::present::permalink;
use sprung::Scenario;

/// Payloads for every string field and key name.
pub const PAYLOADS: &[&str] = &[
    "<img src=x onerror=alert(1)>",
    "<script>window.__pwned=1</script>",
    "\"><svg onload=alert(1)>",
    "javascript:alert(1)",
    "';alert(1);//",
    "&lt;b&gt;",
    "%3Cscript%3E",
    "\u{0}",
    "\n",
    "\u{202e}",
    "\u{1F600}",
    "",
    "bump",
    "step",
    "iso8608",
    "BUMP",
    "A",
    "H",
    "I",
    "c",
    "on",
    "off",
    "true",
    "NaN",
    "inf",
    "-inf",
    "1e400",
    "__proto__",
    "constructor",
];

impl Rng {
    /// Numbers that break naive code.
    pub fn hostile_number(&mut self) -> f64 {
        match self.below(20) {
            0 => 0.0,
            1 => -0.0,
            2 => f64::MAX,
            3 => -f64::MAX,
            4 => f64::MIN_POSITIVE,
            5 => 5e-324,
            6 => 1e300,
            7 => 1e-300,
            8 => 1e-160,
            9 => 1e160,
            10 => 9007199254740993.0,
            11 => -1.0,
            12 => f64::from_bits(self.next()),
            13 | 14 => self.log_uniform(1e-30, 1e30),
            15 => -self.log_uniform(1e-30, 1e30),
            16 => self.uniform(-2.0, 2.0),
            17 => (self.below(2001) as f64) - 1000.0,
            _ => self.log_uniform(1e-4, 1e4),
        }
    }
    pub fn hostile_value(&mut self, depth: u32) -> Value {
        match self.below(if depth > 2 { 7 } else { 9 }) {
            0..=2 => {
                let x = self.hostile_number();
                serde_json::Number::from_f64(x)
                    .map(Value::Number)
                    .unwrap_or(Value::Null)
            }
            3 => json!(self.next()),
            4 => json!(self.next() as i64),
            5 => Value::String(self.pick(PAYLOADS).to_string()),
            6 => match self.below(3) {
                0 => Value::Null,
                1 => Value::Bool(self.chance(0.5)),
                _ => json!({}),
            },
            7 => Value::Array(
                (0..self.below(6))
                    .map(|_| self.hostile_value(depth + 1))
                    .collect(),
            ),
            _ => {
                let mut m = Map::new();
                for _ in 0..self.below(4) {
                    m.insert(
                        self.pick(PAYLOADS).to_string(),
                        self.hostile_value(depth + 1),
                    );
                }
                Value::Object(m)
            }
        }
    }
}

/// Every key path of the schema (objects and leaves), from the white-noise preset where noise is set.
pub fn schema_paths() -> Vec<String> {
    fn walk(v: &Value, prefix: &str, out: &mut Vec<String>) {
        let children: Vec<(String, &Value)> = match v {
            Value::Object(m) => m.iter().map(|(k, c)| (k.clone(), c)).collect(),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .map(|(i, c)| (i.to_string(), c))
                .collect(),
            _ => return,
        };
        for (k, c) in children {
            let p = if prefix.is_empty() {
                k
            } else {
                format!("{prefix}.{k}")
            };
            out.push(p.clone());
            walk(c, &p, out);
        }
    }
    let mut out = Vec::new();
    walk(
        &serde_json::to_value(sprung::Preset::WhiteNoise.scenario()).unwrap(),
        "",
        &mut out,
    );
    out
}

pub fn remove_path(root: &mut Value, path: &str) {
    let (parent, last) = path.rsplit_once('.').unwrap_or(("", path));
    let target = if parent.is_empty() {
        Some(root)
    } else {
        root.pointer_mut(&format!("/{}", parent.replace('.', "/")))
    };
    if let Some(Value::Object(m)) = target {
        m.remove(last);
    }
}

/// A scenario inside the ranges the page offers (and beyond them where the model allows), simulating
/// at most `MAX_CASE_STEPS` steps.
pub fn valid_scenario(r: &mut Rng) -> Scenario {
    let mut s = Scenario::default();
    let v = &mut s.vehicle;
    v.sprung_mass = r.log_uniform(5.0, 5000.0);
    v.unsprung_mass = r.log_uniform(1.0, 1000.0);
    v.suspension_stiffness = if r.chance(0.1) {
        0.0
    } else {
        r.log_uniform(1e2, 1e7)
    };
    v.suspension_damping = if r.chance(0.1) {
        0.0
    } else {
        r.log_uniform(1.0, 1e5)
    };
    v.tyre_stiffness = r.log_uniform(1e3, 1e7);
    v.tyre_damping = if r.chance(0.5) {
        0.0
    } else {
        r.log_uniform(1.0, 1e4)
    };
    s.sprung_mass_error = if r.chance(0.3) {
        0.0
    } else {
        r.uniform(-0.9, 2.0)
    };
    for q in s.lqr.q.iter_mut() {
        *q = if r.chance(0.15) {
            0.0
        } else {
            r.log_uniform(1e-3, 1e12)
        };
    }
    s.lqr.r = r.log_uniform(1e-6, 1e6);
    for l in [&mut s.pid.body, &mut s.pid.travel] {
        l.enabled = r.chance(0.7);
        for g in [&mut l.kp, &mut l.ki, &mut l.kd] {
            *g = match r.below(6) {
                0 => 0.0,
                1 => -r.log_uniform(1e-2, 1e9),
                _ => r.log_uniform(1e-2, 1e9),
            };
        }
        l.n = if r.chance(0.2) {
            0.0
        } else {
            r.log_uniform(1e-1, 1e5)
        };
    }
    s.duration = r.log_uniform(0.05, 20.0);
    let steps = 1 + r.below(MAX_CASE_STEPS);
    s.dt = s.duration / steps as f64;
    s.settling_band = r.uniform(0.001, 0.5);
    let road = &mut s.road;
    road.kind = r.pick(&[RoadKind::Bump, RoadKind::Step, RoadKind::Iso8608]);
    road.height = r.uniform(-0.3, 0.3);
    road.length = r.log_uniform(0.1, 100.0);
    road.speed_kmh = r.log_uniform(1.0, 300.0);
    road.start = r.uniform(0.0, s.duration);
    road.class = r.pick(&RoadClass::ALL);
    road.seed = if r.chance(0.5) {
        r.next()
    } else {
        r.below(100) as u64
    };
    if r.chance(0.3) {
        s.noise = Some(Noise {
            power: if r.chance(0.1) {
                0.0
            } else {
                r.log_uniform(1e-9, 1e-2)
            },
            sample_time: r.log_uniform(s.duration / 1e4, 1.0),
            seed: if r.chance(0.5) {
                r.next()
            } else {
                r.below(100) as u64
            },
        });
    }
    if r.chance(0.3) {
        hardware(r, &mut s, steps);
    }
    s
}

/// The hardware keys (issue 12) inside their valid ranges: a sample time a whole multiple of dt, a
/// delay, a force limit, a lag, a stroke, the LQR's discrete design and its sensors.
fn hardware(r: &mut Rng, s: &mut Scenario, steps: usize) {
    use sprung::core::scenario::{Design, Measurement};
    if r.chance(0.6) {
        s.controller.sample_time = s.dt * (1 + r.below(steps.min(20))) as f64;
    }
    s.controller.delay = r.chance(0.3);
    if r.chance(0.5) {
        s.actuator.max_force = Some(r.log_uniform(1.0, 1e6));
    }
    if r.chance(0.5) {
        s.actuator.time_constant = r.log_uniform(1e-6, 10.0);
    }
    s.max_travel = r.log_uniform(1e-3, 10.0);
    if s.controller.sample_time > 0.0 && r.chance(0.3) {
        s.lqr.design = Design::Discrete;
    }
    // Sensors need a suspension spring (without one the free travel has no Kalman filter) and a road
    // speed; their noise over the page's ranges.
    if s.vehicle.suspension_stiffness > 0.0 && r.chance(0.4) {
        s.lqr.measurement = Measurement::Sensors;
        s.sensors.body_accel_noise = r.log_uniform(1e-10, 1e-2);
        s.sensors.travel_noise = r.log_uniform(1e-16, 1e-8);
    }
}

pub fn hostile_config(r: &mut Rng, paths: &[String]) -> String {
    let mut v = if r.chance(0.6) {
        serde_json::to_value(valid_scenario(r)).unwrap()
    } else {
        json!({})
    };
    if r.chance(0.3) {
        v["duration"] = json!(0.5);
        v["dt"] = json!(0.001);
    }
    for _ in 0..1 + r.below(4) {
        match r.below(10) {
            0 => {
                let p = r.pick(paths).clone();
                remove_path(&mut v, &p);
            }
            1 => {
                // An unknown key with a payload name, somewhere.
                let parent = r.pick(paths).clone();
                let name = r.pick(PAYLOADS).to_string();
                let val = r.hostile_value(1);
                if r.chance(0.5) {
                    if let Some(m) = v.as_object_mut() {
                        m.insert(name, val);
                    }
                } else {
                    set_dotted(&mut v, &format!("{parent}.{name}"), val);
                }
            }
            2 => {
                let p = r.pick(&["road.kind", "road.class"]);
                set_dotted(&mut v, p, Value::String(r.pick(PAYLOADS).to_string()));
            }
            3 => {
                let p = r.pick(paths).clone();
                let x = r.hostile_number();
                set_dotted(&mut v, &p, json!(x));
            }
            _ => {
                let p = r.pick(paths).clone();
                let val = r.hostile_value(0);
                set_dotted(&mut v, &p, val);
            }
        }
    }
    let mut text = if r.chance(0.5) {
        serde_json::to_string_pretty(&v).unwrap()
    } else {
        v.to_string()
    };
    // Text-level damage: numbers JSON cannot carry, truncation, stray bytes.
    match r.below(8) {
        0 => {
            let raw = r.pick(&[
                "NaN",
                "Infinity",
                "-Infinity",
                "1e400",
                "-1e400",
                "1e-400",
                "18446744073709551616",
                "-0",
                "0x10",
                "1.",
                ".5",
                "+1",
            ]);
            if let Some(i) = text.find(": ") {
                let end = text[i + 2..]
                    .find([',', '\n', '}'])
                    .map_or(text.len(), |e| i + 2 + e);
                text.replace_range(i + 2..end, raw);
            }
        }
        1 => {
            let mut cut = r.below(text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text.truncate(cut);
        }
        2 => {
            let mut at = r.below(text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            let junk = r.pick(&[
                "{", "}", "[", "]", ",", ":", "\"", "\\", "\u{0}", "\u{FEFF}", "//", "/*",
            ]);
            text.insert_str(at, junk);
        }
        3 => text.push_str(r.pick(&[" ", "x", "{}", "\n\n", "null"])),
        _ => {}
    }
    text
}

pub fn hostile_fragment(r: &mut Rng, keys: &[String]) -> String {
    if r.chance(0.2) {
        // A valid link, then damaged.
        let mut f = permalink::encode(&valid_scenario(r));
        let mut cut = r.below(f.len() + 1);
        while !f.is_char_boundary(cut) {
            cut -= 1;
        }
        if r.chance(0.5) {
            f.truncate(cut);
        } else {
            f.insert_str(
                cut,
                r.pick(&["&", "=", "%", "%2", "%zz", "&x=1", "&dt=1e9", "#", "+"]),
            );
        }
        return f;
    }
    let mut parts = Vec::new();
    if r.chance(0.5) {
        parts.push(format!(
            "v={}",
            r.pick(&["1", "0", "2", "x", "", "-1", "1.0"])
        ));
    }
    for _ in 0..r.below(7) {
        let key = match r.below(6) {
            0 => escape(r.pick(PAYLOADS)),
            1 => r
                .pick(&[
                    "noise",
                    "v",
                    "version",
                    "road",
                    "lqr.q",
                    "lqr.q.4",
                    "pid",
                    "",
                    "road.kind.x",
                ])
                .to_string(),
            _ => r.pick(keys).clone(),
        };
        let value = match r.below(8) {
            0 | 1 => sprung::present::format::round_trip(r.hostile_number()),
            2 => escape(r.pick(PAYLOADS)),
            3 => r.pick(PAYLOADS).to_string(),
            4 => r.next().to_string(),
            5 => r
                .pick(&[
                    "on", "off", "true", "false", "1", "0", "", "%", "%%41", "%C3%28", "bump",
                    "step", "iso8608", "C",
                ])
                .to_string(),
            _ => sprung::present::format::round_trip(r.log_uniform(1e-3, 1e3)),
        };
        parts.push(if r.chance(0.05) {
            key
        } else {
            format!("{key}={value}")
        });
    }
    let mut f = parts.join("&");
    if r.chance(0.3) {
        f.insert(0, '#');
    }
    f
}

pub fn escape(s: &str) -> String {
    s.bytes()
        .map(|b| {
            if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
                (b as char).to_string()
            } else {
                format!("%{b:02X}")
            }
        })
        .collect()
}

pub fn hostile_raw(r: &mut Rng) -> Raw {
    match r.below(5) {
        0 | 1 => Raw::Number(r.hostile_number()),
        2 => Raw::Number(r.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1.5, 9.1e15])),
        3 => Raw::Bool(r.chance(0.5)),
        _ => Raw::Text(r.pick(PAYLOADS).to_string()),
    }
}
