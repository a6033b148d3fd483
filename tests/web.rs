//! Browser tests: the app mounted in the test page, driven as a user drives it (input events on the
//! named controls, clicks on preset buttons), checked against the core's own numbers for the same
//! scenario. Run by `wasm-bindgen-test-runner` in headless Chromium (see scripts/test.sh).
#![cfg(target_arch = "wasm32")]

use sprung::closed_loop::{Output, Suspension};
use sprung::web::{mount, App};
use sprung::{Analysis, Scenario};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{
    CanvasRenderingContext2d, Element, Event, EventInit, HtmlCanvasElement, HtmlElement,
    HtmlInputElement,
};

wasm_bindgen_test_configure!(run_in_browser);

fn document() -> web_sys::Document {
    web_sys::window().unwrap().document().unwrap()
}

/// Mounts a fresh app (with the page's stylesheet) in a 1280×800 box.
fn fresh_app(initial: Scenario) -> (Element, App) {
    let doc = document();
    if doc.get_element_by_id("sprung-test-style").is_none() {
        let style = doc.create_element("style").unwrap();
        style.set_id("sprung-test-style");
        style.set_text_content(Some(include_str!("../www/style.css")));
        doc.head().unwrap().append_child(&style).unwrap();
    }
    let root = doc.create_element("div").unwrap();
    root.set_attribute("style", "width:1280px;height:800px;position:relative")
        .unwrap();
    doc.body().unwrap().append_child(&root).unwrap();
    let app = mount(&root, initial).unwrap();
    (root, app)
}

fn q(root: &Element, sel: &str) -> Element {
    root.query_selector(sel)
        .unwrap()
        .unwrap_or_else(|| panic!("no element {sel}"))
}

fn number_box(root: &Element, path: &str) -> HtmlInputElement {
    q(root, &format!("input[name=\"{path}\"][data-role=number]"))
        .dyn_into()
        .unwrap()
}

fn slider(root: &Element, path: &str) -> HtmlInputElement {
    q(root, &format!("input[name=\"{path}\"][data-role=slider]"))
        .dyn_into()
        .unwrap()
}

fn fire(el: &Element, kind: &str) {
    let init = EventInit::new();
    init.set_bubbles(true);
    let ev = Event::new_with_event_init_dict(kind, &init).unwrap();
    el.dispatch_event(&ev).unwrap();
}

/// Types a value into a number box as a user does (input event, then change).
fn type_into(root: &Element, path: &str, text: &str) {
    let b = number_box(root, path);
    b.set_value(text);
    fire(&b, "input");
    fire(&b, "change");
}

/// Waits for the next animation frame (the app's own rAF runs first, as it was requested earlier).
async fn next_frame() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .unwrap()
            .request_animation_frame(&resolve)
            .unwrap();
    });
    wasm_bindgen_futures::JsFuture::from(promise).await.unwrap();
}

fn status_updates(root: &Element) -> u32 {
    q(root, "#status")
        .get_attribute("data-updates")
        .unwrap()
        .parse()
        .unwrap()
}

/// The text of the figures-table cell (row of suspension `s` in output block `o`, column 0..3).
fn cell(root: &Element, o: Output, s: Suspension, col: usize) -> String {
    let rows = root.query_selector_all("#metrics tbody tr").unwrap();
    let row_index = Output::PAPER.iter().position(|x| *x == o).unwrap() * 3 + s.index();
    let row: Element = rows.item(row_index as u32).unwrap().dyn_into().unwrap();
    let tds = row.query_selector_all("td").unwrap();
    let td: Element = tds.item(col as u32).unwrap().dyn_into().unwrap();
    // Our value is the cell's first text node; the paper's value sits in a span after it.
    td.first_child()
        .and_then(|n| n.text_content())
        .unwrap_or_default()
}

fn peak_text(a: &Analysis, o: Output, s: Suspension) -> f64 {
    a.metric(s, o).peak
}

fn pixels(root: &Element, id: &str) -> Vec<u8> {
    let c: HtmlCanvasElement = q(root, &format!("#{id}")).dyn_into().unwrap();
    let ctx: CanvasRenderingContext2d = c.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    ctx.get_image_data(0.0, 0.0, c.width() as f64, c.height() as f64)
        .unwrap()
        .data()
        .0
}

fn assert_peak_cell(root: &Element, a: &Analysis, o: Output, s: Suspension) {
    let shown: f64 = cell(root, o, s, 1)
        .parse()
        .unwrap_or_else(|_| panic!("peak cell {:?}", cell(root, o, s, 1)));
    let want = peak_text(a, o, s);
    assert!(
        (shown - want).abs() <= 5e-3 * want.abs().max(1e-12),
        "{o:?} {s:?}: table {shown} vs core {want}"
    );
}

#[wasm_bindgen_test]
fn mounts_with_every_named_control_and_the_four_charts() {
    let (root, app) = fresh_app(Scenario::default());
    for name in [
        "vehicle.sprung_mass",
        "sprung_mass_error",
        "lqr.q.0",
        "lqr.q.3",
        "lqr.r",
        "pid.body.kp",
        "pid.travel.enabled",
        "road.kind",
        "road.height",
        "noise.power",
        "duration",
    ] {
        assert!(
            root.query_selector(&format!("[name=\"{name}\"]"))
                .unwrap()
                .is_some(),
            "{name}"
        );
    }
    for id in ["chart-travel", "chart-accel", "chart-disp", "chart-poles"] {
        let px = pixels(&root, id);
        assert!(px.chunks(4).any(|p| p[3] != 0), "{id} is blank");
    }
    let core = Analysis::run(&Scenario::default()).unwrap();
    for o in Output::PAPER {
        for s in Suspension::ALL {
            assert_peak_cell(&root, &core, o, s);
        }
    }
    assert!(app.updates() >= 1);
    // The PID with the paper's gains is unstable, and its badge says so.
    let badge = q(&root, ".badge[data-suspension=pid]");
    assert_eq!(
        badge.get_attribute("data-stability").as_deref(),
        Some("unstable")
    );
}

#[wasm_bindgen_test]
async fn moving_a_q_weight_re_solves_the_lqr_and_redraws() {
    let (root, _app) = fresh_app(Scenario::default());
    let before = pixels(&root, "chart-travel");
    let before_updates = status_updates(&root);
    // Drag the q1 slider to 10^6 (its value is log10 of the weight).
    let s = slider(&root, "lqr.q.0");
    s.set_value("6");
    fire(&s, "input");
    next_frame().await;
    assert_eq!(number_box(&root, "lqr.q.0").value(), "1e6");
    let mut want = Scenario::default();
    want.lqr.q[0] = 1e6;
    let core = Analysis::run(&want).unwrap();
    assert_peak_cell(&root, &core, Output::Travel, Suspension::Lqr);
    assert_peak_cell(&root, &core, Output::BodyAccel, Suspension::Lqr);
    assert!(status_updates(&root) == before_updates + 1);
    assert_ne!(
        before,
        pixels(&root, "chart-travel"),
        "the travel chart did not change"
    );
}

#[wasm_bindgen_test]
async fn sprung_mass_and_pid_gain_changes_match_the_core() {
    let (root, _app) = fresh_app(Scenario::default());
    type_into(&root, "vehicle.sprung_mass", "300");
    type_into(&root, "pid.travel.kp", "2000");
    next_frame().await;
    let mut want = Scenario::default();
    want.vehicle.sprung_mass = 300.0;
    want.pid.travel.kp = 2000.0;
    let core = Analysis::run(&want).unwrap();
    for s in Suspension::ALL {
        assert_peak_cell(&root, &core, Output::BodyDisp, s);
        assert_peak_cell(&root, &core, Output::Travel, s);
    }
    // The slider followed the box.
    assert!((slider(&root, "vehicle.sprung_mass").value_as_number() - 300.0).abs() < 1e-9);
}

#[wasm_bindgen_test]
async fn events_are_coalesced_into_one_update_per_frame() {
    let (root, _app) = fresh_app(Scenario::default());
    let before = status_updates(&root);
    let s = slider(&root, "lqr.q.1");
    for i in 0..20 {
        s.set_value(&format!("{}", 5.0 + i as f64 * 0.1));
        fire(&s, "input");
    }
    next_frame().await;
    assert_eq!(status_updates(&root), before + 1);
    let compute: f64 = q(&root, "#status")
        .get_attribute("data-compute-ms")
        .unwrap()
        .parse()
        .unwrap();
    let draw: f64 = q(&root, "#status")
        .get_attribute("data-draw-ms")
        .unwrap()
        .parse()
        .unwrap();
    assert!(compute >= 0.0 && draw >= 0.0);
}

#[wasm_bindgen_test]
async fn a_preset_shows_the_papers_values() {
    let (root, _app) = fresh_app(Scenario::default());
    let button: HtmlElement = q(&root, "button[data-preset=sprung_mass_plus_20]")
        .dyn_into()
        .unwrap();
    button.click();
    next_frame().await;
    assert_eq!(number_box(&root, "sprung_mass_error").value(), "0.2");
    let caption = q(&root, "#metrics caption").text_content().unwrap();
    assert!(caption.contains("+20"), "{caption}");
    // Table 6: passive travel overshoot 0.0365 m, rise 1.323 s.
    let papers: Vec<String> = (0..root.query_selector_all("#metrics .paper").unwrap().length())
        .map(|i| {
            root.query_selector_all("#metrics .paper")
                .unwrap()
                .item(i)
                .unwrap()
                .text_content()
                .unwrap()
        })
        .collect();
    let tables: serde_json::Value =
        serde_json::from_str(include_str!("../data/paper_tables.json")).unwrap();
    let t6 = &tables["scenarios"]["sprung_mass_plus_20"]["travel"]["passive"];
    let rise = format!("{:.3}", t6["rise_time"].as_f64().unwrap());
    assert!(
        papers.iter().any(|p| p == &rise),
        "{rise} not in {papers:?}"
    );
    let want = Scenario {
        sprung_mass_error: 0.2,
        ..Scenario::default()
    };
    let core = Analysis::run(&want).unwrap();
    assert_peak_cell(&root, &core, Output::Travel, Suspension::Passive);
}

#[wasm_bindgen_test]
async fn bad_values_show_a_message_and_keep_the_last_good_result() {
    let (root, app) = fresh_app(Scenario::default());
    // A good change first, so "last good" is not just the default.
    type_into(&root, "lqr.q.2", "1000");
    next_frame().await;
    let good = app.analysis().unwrap();
    let good_table = q(&root, "#metrics").inner_html();
    let updates = status_updates(&root);

    type_into(&root, "lqr.r", "0");
    next_frame().await;
    let msg = q(&root, ".field-error[data-error-for=\"lqr.r\"]")
        .text_content()
        .unwrap();
    assert!(msg.contains("lqr.r"), "{msg}");
    assert!(q(&root, "#error").text_content().unwrap().contains("lqr.r"));
    assert_eq!(q(&root, "#metrics").inner_html(), good_table);
    assert_eq!(app.analysis().unwrap(), good);
    assert_eq!(status_updates(&root), updates);
    // The user's value stays in the box, and the other settings stay.
    assert_eq!(number_box(&root, "lqr.r").value(), "0");
    assert_eq!(number_box(&root, "lqr.q.2").value(), "1000");

    // A non-number typed into a box.
    type_into(&root, "vehicle.unsprung_mass", "abc");
    next_frame().await;
    let msg = q(
        &root,
        ".field-error[data-error-for=\"vehicle.unsprung_mass\"]",
    )
    .text_content()
    .unwrap();
    assert!(msg.contains("finite"), "{msg}");

    // Another control still works while the bad boxes are there.
    type_into(&root, "road.height", "0.05");
    next_frame().await;
    assert_eq!(app.scenario().road.height, 0.05);
    assert_eq!(app.scenario().lqr.r, 1.0);

    // Fixing the box clears its message.
    type_into(&root, "lqr.r", "2");
    type_into(&root, "vehicle.unsprung_mass", "43");
    next_frame().await;
    assert_eq!(
        q(&root, ".field-error[data-error-for=\"lqr.r\"]")
            .text_content()
            .unwrap(),
        ""
    );
    assert_eq!(app.scenario().lqr.r, 2.0);
}
