//! Lessons: short guided exercises kept as data files under `www/lessons/` (JSON, one lesson a file,
//! listed in `www/lessons/index.json`), so that a teacher adds one without touching Rust. A lesson has
//! a title, a few sentences, a permalink fragment that sets its scenario, a question, and the keys of
//! the live figures that answer it ([`crate::present::figure_keys`]): "Show the answer" reads them from
//! the current analysis, never from the file.
//!
//! The markup here is pure; the page (`web::lessons`) fetches the files and wires the buttons.

use serde::Deserialize;

use crate::core::analysis::Analysis;
use crate::present::figure_keys;
use crate::present::format::html_escape;
use crate::present::permalink;
use crate::present::view_model::View;

/// One lesson file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    pub title: String,
    /// A few sentences, one paragraph each.
    pub text: Vec<String>,
    /// The permalink fragment (without `#`) that sets the lesson's scenario, e.g. `v=1&road.kind=step`.
    pub fragment: String,
    /// The view to show, a tab key (`time`, `freq`, `robust`, `anim`, `tradeoff`); default: unchanged.
    #[serde(default)]
    pub view: Option<String>,
    pub question: String,
    /// The figures that answer the question, as figure keys.
    pub figures: Vec<String>,
    /// What to look for in those figures (words, no numbers: the numbers are live).
    #[serde(default)]
    pub hint: String,
}

/// The list file: the lesson files in their order.
pub const INDEX: &str = "lessons/index.json";

/// Reads the index (a JSON array of file names relative to `lessons/`).
pub fn parse_index(text: &str) -> Result<Vec<String>, String> {
    let names: Vec<String> =
        serde_json::from_str(text).map_err(|e| format!("lessons/index.json: {e}"))?;
    for n in &names {
        let ok = n.ends_with(".json")
            && !n.contains('/')
            && !n.as_bytes().windows(2).any(|w| w == b"..")
            && n.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
        if !ok {
            return Err(format!(
                "lessons/index.json: '{n}' is not a plain .json file name"
            ));
        }
    }
    Ok(names)
}

/// Reads one lesson file; the message names the file and the key.
pub fn parse(name: &str, text: &str) -> Result<Lesson, String> {
    // serde_json's own messages name an unknown or missing key, and the line and column of a bad
    // value (serde_path_to_error would name its path too, at a cost in the wasm).
    let lesson: Lesson = serde_json::from_str(text).map_err(|e| format!("lessons/{name}: {e}"))?;
    let problems = check(&lesson);
    if problems.is_empty() {
        Ok(lesson)
    } else {
        Err(format!("lessons/{name}: {}", problems.join("; ")))
    }
}

/// What is wrong with a lesson: a fragment that does not decode without messages, an unknown figure
/// key or view, nothing to show.
pub fn check(l: &Lesson) -> Vec<String> {
    let mut problems = Vec::new();
    if l.title.trim().is_empty() || l.question.trim().is_empty() || l.text.is_empty() {
        problems.push("title, text and question must not be empty".to_string());
    }
    let d = permalink::decode(&l.fragment);
    for e in d.errors {
        problems.push(format!("fragment: {}", e.message));
    }
    if l.figures.is_empty() {
        problems.push("figures: name at least one figure key".to_string());
    }
    for k in &l.figures {
        if !figure_keys::exists(k) {
            problems.push(format!("figures: unknown figure key '{k}'"));
        }
    }
    if let Some(v) = &l.view {
        if View::from_key(v).is_none() {
            problems.push(format!("view: unknown view '{v}'"));
        }
    }
    problems
}

/// The lessons panel's list: each lesson with its text, its "Set up" button, its question, its
/// "Show the answer" button and the (empty) answer region. Every text is escaped (a lesson file is
/// text from outside the crate).
pub fn list_markup(lessons: &[Lesson]) -> String {
    let mut out = String::new();
    for (i, l) in lessons.iter().enumerate() {
        let paras: String = l
            .text
            .iter()
            .map(|p| format!("<p>{}</p>", html_escape(p)))
            .collect();
        out.push_str(&format!(
            "<article class=\"lesson\" data-lesson=\"{i}\" aria-labelledby=\"lesson-title-{i}\">\
<h3 id=\"lesson-title-{i}\">{n}. {title}</h3>{paras}\
<p><button type=\"button\" data-lesson-setup=\"{i}\">Set up this lesson</button></p>\
<p class=\"lesson-question\"><strong>Question.</strong> {q}</p>\
<p><button type=\"button\" data-lesson-answer=\"{i}\" aria-expanded=\"false\" aria-controls=\"lesson-answer-{i}\">Show the answer</button></p>\
<div class=\"lesson-answer\" id=\"lesson-answer-{i}\" aria-live=\"polite\" hidden></div></article>",
            n = i + 1,
            title = html_escape(&l.title),
            q = html_escape(&l.question),
        ));
    }
    out
}

/// The answer of lesson `l`: its figures read from `a`, and its hint.
pub fn answer_markup(l: &Lesson, a: &Analysis) -> String {
    let rows: String = l
        .figures
        .iter()
        .filter_map(|k| figure_keys::figure(a, k))
        .map(|f| {
            let value = match f.value {
                Ok(v) => format!(" data-value=\"{v}\""),
                Err(_) => String::new(),
            };
            format!(
                "<li data-figure=\"{}\"{value}>{}: <b>{}</b></li>",
                html_escape(&f.key),
                html_escape(&f.label),
                html_escape(&f.text())
            )
        })
        .collect();
    let hint = if l.hint.is_empty() {
        String::new()
    } else {
        format!("<p>{}</p>", html_escape(&l.hint))
    };
    format!("<p>Live figures of the current analysis:</p><ul>{rows}</ul>{hint}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::Scenario;

    fn lesson() -> Lesson {
        Lesson {
            title: "T <b>".into(),
            text: vec!["a & b".into()],
            fragment: "v=1&road.kind=step".into(),
            view: Some("freq".into()),
            question: "Why?".into(),
            figures: vec!["poles.pid.max_real".into()],
            hint: String::new(),
        }
    }

    #[test]
    fn a_good_lesson_checks_and_its_text_is_escaped() {
        assert!(check(&lesson()).is_empty());
        let html = list_markup(&[lesson()]);
        assert!(html.contains("T &lt;b&gt;") && html.contains("a &amp; b"));
        assert!(!html.contains("<b>"));
    }

    #[test]
    fn hostile_lessons_are_refused_with_the_key() {
        let mut l = lesson();
        l.fragment = "v=1&vehicle.sprung_mass=-3&frob=1".into();
        l.figures.push("rms.car.aw".into());
        l.view = Some("cinema".into());
        let p = check(&l).join("; ");
        assert!(p.contains("vehicle.sprung_mass"), "{p}");
        assert!(p.contains("frob"), "{p}");
        assert!(p.contains("rms.car.aw"), "{p}");
        assert!(p.contains("cinema"), "{p}");
        let e = parse("x.json", r#"{"title": "t", "text": [], "fragment": 3}"#).unwrap_err();
        assert!(
            e.contains("lessons/x.json") && e.contains("line 1 column"),
            "{e}"
        );
        let e = parse("x.json", r#"{"title": "t", "text": []}"#).unwrap_err();
        assert!(e.contains("fragment"), "{e}");
        let e = parse("x.json", r#"{"title": "t", "bogus": 1}"#).unwrap_err();
        assert!(e.contains("bogus"), "{e}");
        assert!(parse("x.json", "not json").is_err());
        assert!(parse_index(r#"["../etc/passwd.json"]"#).is_err());
        assert!(parse_index(r#"["a/b.json"]"#).is_err());
        assert!(parse_index(r#"["a.html"]"#).is_err());
        assert!(parse_index(r#"{"a": 1}"#).is_err());
        assert_eq!(
            parse_index(r#"["a-b_1.json"]"#).unwrap(),
            vec!["a-b_1.json"]
        );
    }

    #[test]
    fn the_answer_reads_live_figures() {
        let a = Analysis::run(&Scenario::default()).unwrap();
        let html = answer_markup(&lesson(), &a);
        let re = crate::present::figure_keys::figure(&a, "poles.pid.max_real")
            .unwrap()
            .value
            .unwrap();
        assert!(html.contains(&format!("data-value=\"{re}\"")), "{html}");
    }
}
