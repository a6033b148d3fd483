//! Cross-check scripts: the scenario as a self-contained Python (python-control) or MATLAB program that
//! rebuilds eq. 4's plant, designs the LQR with `ct.lqr` / `lqr`, closes the PID and passive loops,
//! simulates the same road samples and prints the step figures with the keys of `sprung metrics`.
//! `sprung export --format python|matlab` and the page's two buttons write them;
//! `scripts/export-check.sh` runs the Python one and compares it with `sprung metrics`.
//!
//! The templates (`template.py`, `template.m`) are compiled into the CLI; the page fetches them at run
//! time (Trunk copies them next to the page) and never calls [`script`], so the wasm does not carry
//! them.
//!
//! The scenario goes into the script as its config JSON (every key written out), so the script reads
//! the same values the crate does. A deterministic road (bump, step) is rebuilt from its formula; a
//! random one (ISO 8608, or white noise on) is written out sample by sample.

mod matlab;
mod python;

use crate::core::road;
use crate::core::scenario::{RoadKind, Scenario};
use crate::error::{Error, Result};

/// The language of a cross-check script.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScriptFormat {
    Python,
    Matlab,
}

impl ScriptFormat {
    pub const ALL: [ScriptFormat; 2] = [ScriptFormat::Python, ScriptFormat::Matlab];

    /// `python` or `matlab` (the CLI's `--format` value and the page's `data-script`).
    pub fn key(self) -> &'static str {
        match self {
            ScriptFormat::Python => "python",
            ScriptFormat::Matlab => "matlab",
        }
    }

    pub fn from_key(key: &str) -> Option<ScriptFormat> {
        ScriptFormat::ALL.into_iter().find(|f| f.key() == key)
    }

    /// The download's file name (a MATLAB function file is named after its function).
    pub fn file_name(self) -> &'static str {
        match self {
            ScriptFormat::Python => "sprung_crosscheck.py",
            ScriptFormat::Matlab => "sprung_crosscheck.m",
        }
    }

    /// The template's file name (next to the page; in this folder for the CLI).
    pub fn template_name(self) -> &'static str {
        match self {
            ScriptFormat::Python => "template.py",
            ScriptFormat::Matlab => "template.m",
        }
    }

    /// The template compiled in (the CLI and the tests use it; the page fetches the file instead, so
    /// the linker leaves it out of the wasm).
    pub fn template(self) -> &'static str {
        match self {
            ScriptFormat::Python => include_str!("template.py"),
            ScriptFormat::Matlab => include_str!("template.m"),
        }
    }

    /// The download's MIME type.
    pub fn mime(self) -> &'static str {
        match self {
            ScriptFormat::Python => "text/x-python",
            ScriptFormat::Matlab => "text/plain",
        }
    }
}

/// The placeholder of the config JSON in a template.
const SCENARIO_SLOT: &str = "@@SCENARIO@@";
/// The placeholder of the road samples.
const ROAD_SLOT: &str = "@@ROAD_SAMPLES@@";

/// The first position of `needle` in `hay` (a plain byte scan: the page's wasm then needs no
/// two-way string searcher for two placeholders).
fn find(hay: &str, needle: &str) -> Option<usize> {
    hay.as_bytes()
        .windows(needle.len())
        .position(|w| w == needle.as_bytes())
}

/// `template` with its first `slot` replaced by `value`.
fn fill(template: &str, slot: &str, value: &str) -> String {
    match find(template, slot) {
        Some(i) => [&template[..i], value, &template[i + slot.len()..]].concat(),
        None => template.to_string(),
    }
}

/// `values` in brackets at full precision, `separator` between them and `line_break` after every
/// eighth (the road samples of both scripts).
fn number_list(values: &[f64], separator: &str, line_break: &str) -> String {
    let mut out = String::with_capacity(values.len() * 24 + 2);
    out.push('[');
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            out.push_str(if k % 8 == 0 { line_break } else { separator });
        }
        out.push_str(&crate::present::format::round_trip(*v));
    }
    out.push(']');
    out
}

/// The template with both placeholders filled.
fn fill_both(template: &str, scenario: &str, road: &str) -> String {
    fill(&fill(template, SCENARIO_SLOT, scenario), ROAD_SLOT, road)
}

/// The road samples the script must carry: `None` for a road its formula rebuilds.
fn random_road(s: &Scenario) -> Option<Vec<f64>> {
    (s.road.kind == RoadKind::Iso8608 || s.noise.is_some()).then(|| road::samples(s))
}

/// The cross-check script of `s` in format `f` from the compiled-in template (the CLI's).
pub fn script(s: &Scenario, f: ScriptFormat) -> Result<String> {
    script_from(f.template(), s, f)
}

/// The cross-check script of `s` in format `f` from `template`. The scenario is validated first (an
/// error names the key), so a script is only written for a scenario `sprung metrics` accepts; a
/// template without its two placeholders is an error too.
pub fn script_from(template: &str, s: &Scenario, f: ScriptFormat) -> Result<String> {
    if find(template, SCENARIO_SLOT).is_none() || find(template, ROAD_SLOT).is_none() {
        return Err(Error::Parse {
            field: f.template_name().into(),
            message: "is not a cross-check template (a placeholder is missing)".into(),
        });
    }
    s.validate()?;
    if s.steps() > crate::core::scenario::MAX_STEPS {
        return Err(Error::Parse {
            field: "duration".into(),
            message: "too many steps for a script".into(),
        });
    }
    let json = s.to_json_pretty();
    let samples = random_road(s);
    Ok(match f {
        ScriptFormat::Python => python::script(template, &json, samples.as_deref()),
        ScriptFormat::Matlab => matlab::script(template, &json, samples.as_deref()),
    })
}

#[cfg(test)]
mod tests;
