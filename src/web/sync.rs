//! The controls in the DOM and the config values they hold: reading those an event touched
//! ([`read_stale`]), showing a scenario in them ([`write_controls`]) and keeping each slider and its
//! number box in step ([`pair`]). Which controls exist and how a slider maps to a value is in
//! [`crate::present::controls`].

use std::collections::HashMap;

use web_sys::{Element, HtmlInputElement, HtmlSelectElement};

use super::dom::{as_input, as_select, attr_sel, query, query_all};
use crate::core::scenario::{Scenario, Weighting};
use crate::present::controls::reads::{Read, Reads};
use crate::present::controls::{self, Kind, Raw, Spec};
use crate::present::format::{exact_text, six_digits};

/// A control's value element, typed once at mount: a number box, a checkbox, or a select with its
/// options in the markup's order.
pub(super) enum Control {
    Number(HtmlInputElement),
    Check(HtmlInputElement),
    Select(HtmlSelectElement, &'static [(&'static str, &'static str)]),
}

/// The element holding each control's config value: the number box, checkbox or select.
pub(super) fn value_elements(root: &Element) -> Vec<(&'static Spec, Control)> {
    controls::all_specs()
        .filter_map(|spec| {
            let sel = attr_sel("name", spec.path);
            let control = match spec.kind {
                Kind::Check => Control::Check(as_input(&query(root, &format!("input{sel}"))?)?),
                Kind::Select(options) => {
                    Control::Select(as_select(&query(root, &format!("select{sel}"))?)?, options)
                }
                _ => Control::Number(as_input(&query(
                    root,
                    &format!("input{sel}[data-role=number]"),
                )?)?),
            };
            Some((spec, control))
        })
        .collect()
}

/// Reads the controls that `reads` holds stale (an event touched them) from their elements. A
/// select is read by its selected index, a number rather than a string across the boundary.
pub(super) fn read_stale(elements: &[(&'static Spec, Control)], reads: &mut Reads) {
    let stale: Vec<usize> = reads.stale().collect();
    for i in stale {
        let Some((_, control)) = elements.get(i) else {
            continue;
        };
        let read = match control {
            Control::Number(input) => {
                let v = input.value_as_number();
                if v.is_finite() {
                    Read::Value(Raw::Number(v))
                } else {
                    Read::NotANumber
                }
            }
            Control::Check(input) => Read::Value(Raw::Bool(input.checked())),
            Control::Select(select, options) => {
                let option = usize::try_from(select.selected_index())
                    .ok()
                    .and_then(|k| options.get(k));
                Read::Value(Raw::Text(option.map_or("", |o| o.0).to_string()))
            }
        };
        reads.record(i, read);
    }
}

/// Shows only the controls that LQR weighting `w` uses (the others get the `hidden` attribute and stay
/// in the DOM, so that links and exports still carry every key).
pub(super) fn show_relevant(root: &Element, w: Weighting) {
    for el in query_all(root, ".ctl[data-path^=\"lqr.\"]") {
        let Some(path) = el.get_attribute("data-path") else {
            continue;
        };
        let hidden = !controls::relevant(&path, w);
        if hidden != el.has_attribute("hidden") {
            let _ = if hidden {
                el.set_attribute("hidden", "")
            } else {
                el.remove_attribute("hidden")
            };
        }
    }
}

/// Shows `scenario` in every control. The controls are found in one query, and a control that shows
/// its value already is left alone: a number whose box holds its exact text keeps its slider too (a
/// slider's position is rounded to its step, and setting one costs about 0.25 ms in Chromium; loading
/// tuned gains changes 6 of ~70 controls).
pub(super) fn write_controls(root: &Element, scenario: &Scenario) {
    show_relevant(root, scenario.lqr.weighting);
    let mut by_name: HashMap<String, Vec<Element>> = HashMap::new();
    for el in query_all(root, "[name]") {
        if let Some(name) = el.get_attribute("name") {
            by_name.entry(name).or_default().push(el);
        }
    }
    let is_number_box = |el: &Element| el.get_attribute("data-role").as_deref() == Some("number");
    for spec in controls::all_specs() {
        let (Some(value), Some(elements)) =
            (controls::get(scenario, spec.path), by_name.get(spec.path))
        else {
            continue;
        };
        if let Raw::Number(v) = value {
            let text = exact_text(v);
            let mut boxes = elements.iter().filter(|el| is_number_box(el)).peekable();
            if boxes.peek().is_some()
                && boxes.all(|el| as_input(el).is_some_and(|i| i.value() == text))
            {
                continue;
            }
            for el in elements {
                let Some(input) = as_input(el) else { continue };
                if el.get_attribute("data-role").as_deref() == Some("slider") {
                    input.set_value_as_number(controls::slider_position(&spec.kind, v));
                } else {
                    input.set_value(&text);
                }
            }
            continue;
        }
        for el in elements {
            match (&value, as_input(el), as_select(el)) {
                (Raw::Bool(b), Some(input), _) if input.checked() != *b => input.set_checked(*b),
                (Raw::Text(t), _, Some(select)) if select.value() != *t => select.set_value(t),
                _ => {}
            }
        }
    }
}

/// After an edit of `target`, the slider or the number box of control `spec` (config key `path`),
/// sets its twin to the same value.
pub(super) fn pair(root: &Element, target: &Element, path: &str, spec: &Spec) {
    if target.get_attribute("data-role").as_deref() == Some("slider") {
        if let Some(slider) = as_input(target) {
            let value = controls::slider_value(&spec.kind, slider.value_as_number());
            if let Some(number) = query(
                root,
                &format!("input{}[data-role=number]", attr_sel("name", path)),
            )
            .and_then(|e| as_input(&e))
            {
                number.set_value(&six_digits(value));
            }
        }
    } else if target.get_attribute("data-role").as_deref() == Some("number") {
        if let (Some(number), Some(slider)) = (
            as_input(target),
            query(
                root,
                &format!("input{}[data-role=slider]", attr_sel("name", path)),
            )
            .and_then(|e| as_input(&e)),
        ) {
            let v = number.value_as_number();
            if v.is_finite() {
                slider.set_value_as_number(controls::slider_position(&spec.kind, v));
            }
        }
    }
}
