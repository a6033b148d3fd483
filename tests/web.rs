//! Browser tests: the app mounted in the test page, driven as a user drives it (input events on the
//! named controls, clicks on preset buttons), checked against the core's own numbers for the same
//! scenario. Run by `wasm-bindgen-test-runner` in headless Chromium (see scripts/test.sh).
#![cfg(target_arch = "wasm32")]

use sprung::core::{Output, Suspension};
use sprung::{Analysis, Scenario};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{
    CanvasRenderingContext2d, Element, HtmlCanvasElement, HtmlElement, HtmlInputElement,
};

mod bits;
mod browser;
use browser::*;

wasm_bindgen_test_configure!(run_in_browser);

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
    // Drag the q1 slider to 10^5.5, then to 10^6 (its value is log10 of the weight).
    let s = slider(&root, "lqr.q.0");
    s.set_value("5.5");
    fire(&s, "input");
    next_frame().await;
    // Off the paper's case, the table has no paper's values: the next move patches it.
    let peak_cell = "#metrics td[data-suspension=lqr][data-output=travel][data-metric=peak]";
    let cell_before = q(&root, peak_cell);
    let value_before = cell_before.get_attribute("data-value");
    s.set_value("6");
    fire(&s, "input");
    next_frame().await;
    assert_eq!(number_box(&root, "lqr.q.0").value(), "1e6");
    let mut want = Scenario::default();
    want.lqr.q[0] = 1e6;
    let core = Analysis::run(&want).unwrap();
    assert_peak_cell(&root, &core, Output::Travel, Suspension::Lqr);
    assert_peak_cell(&root, &core, Output::BodyAccel, Suspension::Lqr);
    // The table was patched in place (www/patch.js), not parsed again: its cell is the same node,
    // and shows the new value.
    assert!(
        cell_before.is_same_node(Some(&q(&root, peak_cell))),
        "the LQR's cell was replaced"
    );
    assert_ne!(cell_before.get_attribute("data-value"), value_before);
    assert!(status_updates(&root) == before_updates + 2);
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

// ------------------------------------------------------------------------------- the extra views

fn click(root: &Element, sel: &str) {
    let el: HtmlElement = q(root, sel).dyn_into().unwrap();
    el.click();
}

async fn frames(n: usize) {
    for _ in 0..n {
        next_frame().await;
    }
}

fn attr_f64(root: &Element, sel: &str, name: &str) -> f64 {
    q(root, sel)
        .get_attribute(name)
        .unwrap_or_else(|| panic!("{sel} has no {name}"))
        .parse()
        .unwrap_or_else(|_| panic!("{sel} {name} is not a number"))
}

fn assert_close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs().max(1e-300),
        "{what}: page {got} vs core {want}"
    );
}

fn inked(px: &[u8]) -> usize {
    px.chunks(4)
        .filter(|p| p[3] != 0 && !(p[0] > 250 && p[1] > 250 && p[2] > 250))
        .count()
}

#[wasm_bindgen_test]
async fn the_frequency_view_shows_the_invariant_point_and_follows_the_vehicle() {
    let (root, _app) = fresh_app(Scenario::default());
    let time_before = pixels(&root, "chart-travel");
    click(&root, ".view-tabs [data-view=freq]");
    frames(2).await;
    assert_eq!(
        q(&root, ".charts").get_attribute("data-view").as_deref(),
        Some("freq")
    );
    let first = pixels(&root, "chart-freq");
    assert!(inked(&first) > 500, "chart-freq is blank");
    let v = Scenario::default().plant_vehicle();
    let ip = (v.tyre_stiffness / v.unsprung_mass).sqrt() / (2.0 * std::f64::consts::PI);
    assert_close(
        attr_f64(&root, "#chart-freq", "data-invariant-hz"),
        ip,
        1e-12,
        "invariant Hz",
    );
    // Every suspension's body acceleration has the gain kus/ms there.
    let check_gains = |root: &Element, kus_over_ms: f64| {
        let gains = q(root, "#chart-freq")
            .get_attribute("data-invariant-gains")
            .unwrap();
        let gains: Vec<f64> = gains.split(',').map(|g| g.parse().unwrap()).collect();
        assert_eq!(gains.len(), 3);
        for g in gains {
            assert_close(g, kus_over_ms, 1e-6, "gain at the invariant point");
        }
    };
    check_gains(&root, v.tyre_stiffness / v.sprung_mass);
    let modes = sprung::core::freq::passive_modes(&v).unwrap();
    assert_close(
        attr_f64(&root, "#chart-freq", "data-wheel-hop-hz"),
        modes.wheel_hop.unwrap().natural_hz,
        1e-12,
        "wheel hop",
    );
    assert_close(
        attr_f64(&root, "#chart-freq", "data-body-hz"),
        modes.body.unwrap().natural_hz,
        1e-12,
        "body mode",
    );

    // A heavier wheel moves the invariant point; the hidden time charts are not redrawn meanwhile.
    let s = slider(&root, "vehicle.unsprung_mass");
    s.set_value("60");
    fire(&s, "input");
    frames(2).await;
    let moved = pixels(&root, "chart-freq");
    assert_ne!(first, moved, "chart-freq did not redraw");
    let ip60 = (1e5f64 / 60.0).sqrt() / (2.0 * std::f64::consts::PI);
    assert_close(
        attr_f64(&root, "#chart-freq", "data-invariant-hz"),
        ip60,
        1e-12,
        "invariant Hz, mus = 60",
    );
    check_gains(&root, 1e5 / 234.0);
    assert_eq!(
        time_before,
        pixels(&root, "chart-travel"),
        "a hidden chart was redrawn"
    );

    // Another output, then small multiples: the chart redraws each time.
    let sel: web_sys::HtmlSelectElement = q(&root, "#freq-output").dyn_into().unwrap();
    sel.set_value("travel");
    fire(&sel, "input");
    frames(1).await;
    let travel = pixels(&root, "chart-freq");
    assert_ne!(travel, moved);
    assert_eq!(
        q(&root, "#chart-freq")
            .get_attribute("data-output")
            .as_deref(),
        Some("travel")
    );
    sel.set_value("all");
    fire(&sel, "input");
    frames(1).await;
    assert_ne!(travel, pixels(&root, "chart-freq"));

    // Back to the time charts: drawn at once, for the new vehicle.
    click(&root, ".view-tabs [data-view=time]");
    frames(1).await;
    assert_ne!(time_before, pixels(&root, "chart-travel"));
}

#[wasm_bindgen_test]
async fn the_robustness_sweep_runs_incrementally_matches_the_core_and_goes_stale() {
    let (root, app) = fresh_app(Scenario::default());
    click(&root, ".view-tabs [data-view=robust]");
    let total = 81.0;
    let mut seen_partial = false;
    let wait_done = |root: Element| async move {
        let mut partial = false;
        for _ in 0..600 {
            next_frame().await;
            let done = attr_f64(&root, "#chart-robust", "data-done");
            if done < total && done > 0.0 {
                partial = true;
            }
            if done == total {
                return partial;
            }
        }
        panic!("the sweep did not finish");
    };
    seen_partial |= wait_done(root.clone()).await;
    assert!(seen_partial, "the sweep never showed progress");
    assert_eq!(
        attr_f64(&root, "#chart-robust", "data-total"),
        total,
        "points"
    );
    let check = |root: &Element, a: &Analysis| {
        let want =
            sprung::core::sweep::from_analysis(a, &sprung::core::sweep::SweepGrid::default())
                .unwrap();
        for s in Suspension::ALL {
            let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert_close(
                attr_f64(root, "#chart-robust", &format!("data-max-re-{}", s.key())),
                max(&want.max_real_part[s.index()]),
                1e-12,
                "max Re",
            );
            assert_close(
                attr_f64(root, "#chart-robust", &format!("data-peak-max-{}", s.key())),
                max(&want.peak_body_disp[s.index()]),
                1e-12,
                "peak body displacement",
            );
        }
    };
    check(&root, &app.analysis().unwrap());
    let drawn = pixels(&root, "chart-robust");
    assert!(inked(&drawn) > 500);

    // A new road makes the sweep stale: it restarts and ends on the new numbers.
    type_into(&root, "road.height", "0.05");
    next_frame().await;
    assert!(attr_f64(&root, "#chart-robust", "data-done") < total);
    wait_done(root.clone()).await;
    let mut want = Scenario::default();
    want.road.height = 0.05;
    assert_eq!(app.scenario(), want);
    check(&root, &Analysis::run(&want).unwrap());
    assert_ne!(drawn, pixels(&root, "chart-robust"));

    // The plant's mass error only moves the marker: the sweep stays complete.
    type_into(&root, "sprung_mass_error", "0.2");
    next_frame().await;
    assert_eq!(attr_f64(&root, "#chart-robust", "data-done"), total);
}

#[wasm_bindgen_test]
async fn the_animation_plays_scrubs_and_pauses() {
    let (root, _app) = fresh_app(Scenario::default());
    click(&root, ".view-tabs [data-view=anim]");
    frames(2).await;
    let car0 = pixels(&root, "chart-car");
    assert!(inked(&car0) > 500, "chart-car is blank");
    let scrubber: HtmlInputElement = q(&root, "#scrubber").dyn_into().unwrap();
    assert_eq!(scrubber.max(), "5");

    // Scrub into the bump: the schematic and the cursor overlays redraw, the time charts do not.
    let chart = pixels(&root, "chart-travel");
    let cursor0 = pixels(&root, "cursor-travel");
    scrubber.set_value("1.2");
    fire(&scrubber, "input");
    frames(1).await;
    assert_eq!(
        q(&root, "#chart-car")
            .get_attribute("data-sample")
            .as_deref(),
        Some("1200")
    );
    let car1 = pixels(&root, "chart-car");
    assert_ne!(car0, car1, "the schematic did not move");
    let cursor1 = pixels(&root, "cursor-travel");
    assert_ne!(cursor0, cursor1, "the cursor did not move");
    assert!(inked(&cursor1) > 20, "no cursor drawn");
    assert_eq!(
        chart,
        pixels(&root, "chart-travel"),
        "the chart was redrawn"
    );
    let text = q(&root, "#anim-time").text_content().unwrap();
    assert!(text.contains("1.200"), "{text}");

    // Play: the scrubber advances over a few frames.
    click(&root, "#play");
    assert_eq!(
        q(&root, "#play").get_attribute("aria-pressed").as_deref(),
        Some("true")
    );
    frames(12).await;
    let t1 = scrubber.value_as_number();
    assert!(t1 > 1.2, "the scrubber did not advance: {t1}");
    assert_ne!(car1, pixels(&root, "chart-car"));
    assert_ne!(cursor1, pixels(&root, "cursor-travel"));
    assert_eq!(
        chart,
        pixels(&root, "chart-travel"),
        "playing redrew a chart"
    );

    // Pause: it stops.
    click(&root, "#play");
    let t2 = scrubber.value_as_number();
    frames(6).await;
    assert_eq!(scrubber.value_as_number(), t2, "the playback did not stop");
    assert_eq!(
        q(&root, "#play").get_attribute("aria-pressed").as_deref(),
        Some("false")
    );
}

#[wasm_bindgen_test]
async fn an_iso_8608_road_shows_the_comfort_and_road_holding_figures_of_the_core() {
    let (root, app) = fresh_app(Scenario::default());
    // The bump first: figures are there for every road.
    let core = Analysis::run(&Scenario::default()).unwrap();
    let check = |root: &Element, core: &Analysis| {
        for s in Suspension::ALL {
            let c = core.get(s).comfort;
            let sel = format!("#comfort .comfort[data-suspension={}]", s.key());
            assert_close(
                attr_f64(root, &sel, "data-aw"),
                c.weighted_rms_accel,
                1e-12,
                "aw",
            );
            assert_close(
                attr_f64(root, &sel, "data-tyre-load"),
                c.dynamic_tyre_load,
                1e-12,
                "tyre load",
            );
            assert_close(
                attr_f64(root, &sel, "data-working-space"),
                c.working_space,
                1e-12,
                "working space",
            );
            assert_eq!(
                q(root, &sel).get_attribute("data-label").as_deref(),
                Some(c.label.text())
            );
            assert!(q(root, &sel)
                .text_content()
                .unwrap()
                .contains(c.label.text()));
        }
    };
    check(&root, &core);
    for (name, value) in [("road.kind", "iso8608"), ("road.class", "E")] {
        let sel: web_sys::HtmlSelectElement = q(&root, &format!("select[name=\"{name}\"]"))
            .dyn_into()
            .unwrap();
        sel.set_value(value);
        fire(&sel, "input");
        fire(&sel, "change");
    }
    type_into(&root, "road.seed", "7");
    next_frame().await;
    let mut want = Scenario::default();
    want.road.kind = sprung::core::scenario::RoadKind::Iso8608;
    want.road.class = sprung::core::scenario::RoadClass::E;
    want.road.seed = 7;
    assert_eq!(app.scenario(), want);
    check(&root, &Analysis::run(&want).unwrap());
}

// ------------------------------------------------------------------ trade-off map, loci, weighting

/// The drawn layout of a chart, read back from its canvas's `data-plot`, `data-x-range` and
/// `data-y-range` (both axes of scale `scale`).
fn layout_of(
    c: &Element,
    scale: sprung::present::charts::Scale,
) -> sprung::present::charts::ChartLayout {
    use sprung::present::charts::{Axis, ChartLayout};
    let nums = |name: &str| -> Vec<f64> {
        c.get_attribute(name)
            .unwrap_or_else(|| panic!("no {name}"))
            .split(' ')
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let (p, x, y) = (
        nums("data-plot"),
        nums("data-x-range"),
        nums("data-y-range"),
    );
    ChartLayout {
        x: Axis {
            scale,
            range: (x[0], x[1]),
            pixels: (p[0] as i32, p[2] as i32),
        },
        y: Axis {
            scale,
            range: (y[0], y[1]),
            pixels: (p[3] as i32, p[1] as i32),
        },
        y2: None,
        plot: (p[0] as i32, p[1] as i32, p[2] as i32, p[3] as i32),
    }
}

fn output_weighting() -> Scenario {
    let mut s = Scenario::default();
    s.lqr.weighting = sprung::core::scenario::Weighting::Output;
    s
}

/// The random-road cell of suspension `s` and figure `f`: its data-value.
fn road_value(root: &Element, s: Suspension, f: &str) -> f64 {
    attr_f64(
        root,
        &format!(
            "#random-road [data-suspension={}][data-figure={f}]",
            s.key()
        ),
        "data-value",
    )
}

/// The page's random-road cells are exactly `sprung rms` for `s` (the same code as the CLI).
fn assert_rms_figures(root: &Element, s: &Scenario) {
    use sprung::present::export::{rms_report, RmsEntry};
    let r = rms_report(s).unwrap();
    for (w, e) in [
        (Suspension::Passive, &r.passive),
        (Suspension::Pid, &r.pid),
        (Suspension::Lqr, &r.lqr),
    ] {
        match e {
            RmsEntry::Figures(f) => {
                for (k, v) in [
                    ("aw", f.aw),
                    ("travel", f.travel),
                    ("tyre_load", f.tyre_load),
                    ("force", f.force),
                    ("lqr_cost", f.lqr_cost),
                ] {
                    assert_eq!(road_value(root, w, k), v, "{w:?} {k}");
                }
            }
            RmsEntry::Error { .. } => {
                let cell = q(
                    root,
                    &format!(
                        "#random-road [data-suspension={}][data-figure=none]",
                        w.key()
                    ),
                );
                assert_eq!(
                    cell.text_content().as_deref(),
                    Some("unstable — no stationary figures")
                );
                assert!(!cell.has_attribute("data-value"));
            }
        }
    }
}

#[wasm_bindgen_test]
async fn the_tradeoff_map_completes_and_a_click_loads_that_design_as_one_history_entry() {
    use sprung::present::tradeoff_map::{self as map, IncrementalTradeoff};
    let s0 = output_weighting();
    let doc = document();
    let root = doc.create_element("div").unwrap();
    root.set_attribute("style", "width:1280px;height:800px;position:relative")
        .unwrap();
    doc.body().unwrap().append_child(&root).unwrap();
    let _ = fresh_app(Scenario::default()); // loads the stylesheet
    let options = sprung::web::MountOptions {
        sync_url: true,
        storage: false,
    };
    let app = sprung::web::mount_with(&root, s0.clone(), options).unwrap();
    next_frame().await;
    assert_rms_figures(&root, &s0);
    click(&root, ".view-tabs [data-view=tradeoff]");
    let sel = "#chart-tradeoff";
    let mut partial = false;
    for _ in 0..2000 {
        next_frame().await;
        let done = attr_f64(&root, sel, "data-done");
        partial |= done > 0.0 && done < 576.0;
        if done == 576.0 {
            break;
        }
    }
    assert_eq!(
        attr_f64(&root, sel, "data-done"),
        576.0,
        "the map did not complete"
    );
    assert!(partial, "the map was not computed over several frames");
    assert_eq!(attr_f64(&root, sel, "data-total"), 576.0);
    let c: HtmlCanvasElement = q(&root, sel).dyn_into().unwrap();
    assert_eq!(
        c.get_attribute("data-x-key").as_deref(),
        Some("lqr.limits.body_accel")
    );
    assert_eq!(
        c.get_attribute("data-y-key").as_deref(),
        Some("lqr.limits.tyre_defl")
    );
    assert!(
        inked(&pixels(&root, "chart-tradeoff")) > 5000,
        "the map is blank"
    );
    let progress = q(&root, "#tradeoff-progress").text_content().unwrap();
    assert!(progress.starts_with("576 designs"), "{progress}");

    // The same grid, computed here by the core; the most isolated design on the map is clicked.
    let (x, y) = map::default_axes(s0.lqr.weighting);
    let mut grid = IncrementalTradeoff::new(&s0, x, y).unwrap();
    grid.step_for(&mut || 0.0, 1.0);
    while !grid.is_complete() {
        grid.run.step(64);
    }
    let layout = layout_of(&c, sprung::present::charts::Scale::Log10);
    let px: Vec<Option<(f64, f64)>> = grid
        .run
        .points
        .iter()
        .map(|p| {
            p.figures
                .as_ref()
                .ok()
                .map(|f| layout.to_pixel(f.tyre_load, f.aw))
        })
        .collect();
    let isolated = |i: usize| {
        px.iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .filter_map(|(_, q)| *q)
            .map(|q| {
                let p = px[i].unwrap();
                (q.0 - p.0).hypot(q.1 - p.1)
            })
            .fold(f64::INFINITY, f64::min)
    };
    let i = (0..px.len())
        .filter(|i| px[*i].is_some_and(|(a, b)| layout.contains(a, b)))
        .max_by(|a, b| isolated(*a).total_cmp(&isolated(*b)))
        .unwrap();
    assert!(isolated(i) > 3.0, "no isolated design: {}", isolated(i));
    let want = grid.scenario_at(i).unwrap();
    let (p, figures) = (
        &grid.run.points[i],
        grid.run.points[i].figures.clone().unwrap(),
    );
    let history = web_sys::window().unwrap().history().unwrap();
    let entries = history.length().unwrap();
    let (cx, cy) = client_of(&c, px[i].unwrap().0, px[i].unwrap().1);
    mouse(&c, "mousemove", cx, cy);
    let tip = q(&root, "#tradeoff-tip");
    assert!(!tip.has_attribute("hidden"), "no tooltip");
    assert_eq!(tip.text_content().unwrap(), map::tooltip(&grid, i));
    mouse(&c, "click", cx, cy);
    frames(2).await;

    // The two weights, in the sliders and number boxes, in the scenario and the link; one entry.
    assert_eq!(app.scenario(), want);
    for (key, v) in [(x, p.x), (y, p.y)] {
        assert_eq!(
            number_box(&root, key).value(),
            sprung::present::format::exact_text(v)
        );
        // The slider shows the position, to its step of 0.01.
        let kind = sprung::present::controls::spec(key).unwrap().kind;
        let at = sprung::present::controls::slider_position(&kind, v);
        assert!(
            (slider(&root, key).value_as_number() - at).abs() <= 0.005 + 1e-12,
            "{key}: slider at {}, the design at {at}",
            slider(&root, key).value_as_number()
        );
    }
    let decoded = sprung::present::permalink::decode(&app.permalink());
    assert_eq!(decoded.scenario, want);
    let hash = web_sys::window().unwrap().location().hash().unwrap();
    assert_eq!(hash.trim_start_matches('#'), app.permalink());
    assert_eq!(history.length().unwrap(), entries + 1, "one history entry");
    // The random-road figures shown are `sprung rms` for that scenario: the clicked design's.
    assert_rms_figures(&root, &want);
    assert_eq!(road_value(&root, Suspension::Lqr, "aw"), figures.aw);
    assert_eq!(
        road_value(&root, Suspension::Lqr, "tyre_load"),
        figures.tyre_load
    );
    // Moving the swept weights keeps the map: still complete.
    assert_eq!(attr_f64(&root, sel, "data-done"), 576.0);
    // Anything else restarts it.
    type_into(&root, "road.speed_kmh", "90");
    frames(2).await;
    assert!(attr_f64(&root, sel, "data-done") < 576.0);
    drop(app);
    let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some("#"));
}

#[wasm_bindgen_test]
async fn a_slider_shows_its_pole_locus_while_focused_or_dragged() {
    let (root, _app) = fresh_app(Scenario::default());
    next_frame().await;
    let sel = "#chart-poles";
    let plain = pixels(&root, "chart-poles");
    assert!(!q(&root, sel).has_attribute("data-locus"));
    let s = slider(&root, "lqr.q.0");
    s.focus().unwrap();
    fire(&s, "focusin");
    for _ in 0..200 {
        next_frame().await;
        if q(&root, sel).get_attribute("data-locus-values").as_deref() == Some("64") {
            break;
        }
    }
    assert_eq!(
        q(&root, sel).get_attribute("data-locus").as_deref(),
        Some("lqr.q.0")
    );
    assert_eq!(attr_f64(&root, sel, "data-locus-values"), 64.0);
    let with = pixels(&root, "chart-poles");
    assert_ne!(with, plain, "no locus drawn");
    let ms = q(&root, sel).get_attribute("data-locus-ms");
    // Dragging that slider moves the current poles along the cached locus: nothing recomputed.
    s.set_value("9");
    fire(&s, "input");
    frames(2).await;
    assert_eq!(q(&root, sel).get_attribute("data-locus-ms"), ms);
    assert_ne!(pixels(&root, "chart-poles"), with);
    fire(&s, "change");
    // The locus goes away with the focus.
    s.blur().unwrap();
    fire(&s, "focusout");
    frames(2).await;
    assert!(!q(&root, sel).has_attribute("data-locus"));
    assert_ne!(pixels(&root, "chart-poles"), with);

    // A drag without focus (some browsers do not focus a range input) shows it until released.
    let m = slider(&root, "vehicle.sprung_mass");
    m.set_value("300");
    fire(&m, "input");
    for _ in 0..200 {
        next_frame().await;
        if q(&root, sel).get_attribute("data-locus-values").as_deref() == Some("64") {
            break;
        }
    }
    assert_eq!(
        q(&root, sel).get_attribute("data-locus").as_deref(),
        Some("vehicle.sprung_mass")
    );
    fire(&m, "change");
    frames(2).await;
    assert!(!q(&root, sel).has_attribute("data-locus"));

    // Hovering a pole shows its s, fn and ζ.
    let c: HtmlCanvasElement = q(&root, sel).dyn_into().unwrap();
    let layout = layout_of(
        &c,
        sprung::present::charts::Scale::SymLog {
            s0: sprung::present::charts::SYMLOG_S0,
        },
    );
    let a = Analysis::run(&_app.scenario()).unwrap();
    let p = a.get(Suspension::Passive).pole_zero.poles[0];
    let (px, py) = layout.to_pixel(p.re, p.im);
    let (cx, cy) = client_of(&c, px, py);
    mouse(&c, "mousemove", cx, cy);
    let text = q(&root, "#pole-readout").text_content().unwrap();
    assert!(
        text.contains("pole: s = ") && text.contains("Hz") && text.contains("ζ = "),
        "{text}"
    );
}

#[wasm_bindgen_test]
async fn the_weighting_shows_its_own_sliders_and_the_random_road_follows_every_move() {
    let (root, app) = fresh_app(Scenario::default());
    next_frame().await;
    let hidden =
        |path: &str| q(&root, &format!(".ctl[data-path=\"{path}\"]")).has_attribute("hidden");
    assert!(!hidden("lqr.q.0") && !hidden("lqr.r") && hidden("lqr.limits.travel"));
    assert_rms_figures(&root, &Scenario::default());
    let w: web_sys::HtmlSelectElement = q(&root, "select[name=\"lqr.weighting\"]")
        .dyn_into()
        .unwrap();
    w.set_value("output");
    fire(&w, "input");
    fire(&w, "change");
    next_frame().await;
    assert!(hidden("lqr.q.0") && hidden("lqr.q.3") && hidden("lqr.r"));
    for k in ["body_accel", "travel", "tyre_defl", "force"] {
        assert!(!hidden(&format!("lqr.limits.{k}")), "{k}");
    }
    assert!(!hidden("lqr.weighting") && !hidden("vehicle.sprung_mass"));
    assert_eq!(app.scenario(), output_weighting());
    assert_rms_figures(&root, &output_weighting());
    // Every slider move updates the random-road figures.
    let s = slider(&root, "lqr.limits.travel");
    for v in ["-1.5", "-2", "-0.5"] {
        s.set_value(v);
        fire(&s, "input");
        next_frame().await;
        assert_rms_figures(&root, &app.scenario());
    }
    // The number box holds the slider's value to six digits, and that is the config value.
    assert_eq!(app.scenario().lqr.limits.travel, 0.316228);
    // Back to state weighting: the q and r sliders return.
    w.set_value("state");
    fire(&w, "input");
    next_frame().await;
    assert!(!hidden("lqr.q.0") && hidden("lqr.limits.force"));
}

// ------------------------------------------------------------------- native = wasm, bit for bit

/// The wasm build computes the fixture's numbers (white noise, an ISO 8608 road, the LQR gain, the
/// paper's LQR body acceleration at every sample, the comfort figures), written natively by
/// `tests/bits/mod.rs`, to the last bit.
#[wasm_bindgen_test]
fn the_wasm_build_matches_the_native_fixture_bit_for_bit() {
    match bits::compare(include_str!("data/wasm_fixture.json")) {
        Ok(n) => assert!(n > 5000, "only {n} values compared"),
        Err(e) => panic!("wasm differs from the native fixture:\n{e}"),
    }
}

// ------------------------------------------------------------------- tuning and the cost panel

/// The cost the panel shows for `key` (`None` when it shows none).
fn panel_value(root: &Element, key: &str) -> Option<f64> {
    root.query_selector(&format!(
        "#cost-panel tr[data-controller={key}] td[data-value]"
    ))
    .unwrap()
    .map(|e| e.get_attribute("data-value").unwrap().parse().unwrap())
}

const GAINS: [&str; 6] = [
    "pid.body.kp",
    "pid.body.ki",
    "pid.body.kd",
    "pid.travel.kp",
    "pid.travel.ki",
    "pid.travel.kd",
];

fn shown_gains(root: &Element) -> Vec<String> {
    GAINS.iter().map(|k| number_box(root, k).value()).collect()
}

#[wasm_bindgen_test]
async fn tune_pid_loads_the_tuned_gains_as_one_history_entry_and_the_cost_panel_follows() {
    use sprung::present::export::{rms_report, RmsEntry};
    let s0 = Scenario::default();
    let doc = document();
    let root = doc.create_element("div").unwrap();
    doc.body().unwrap().append_child(&root).unwrap();
    let _ = fresh_app(Scenario::default()); // loads the stylesheet
    let options = sprung::web::MountOptions {
        sync_url: true,
        storage: false,
    };
    let app = sprung::web::mount_with(&root, s0.clone(), options).unwrap();
    next_frame().await;

    // The paper's PID is unstable: none of its figures is marked best, and it says so.
    for sel in [
        "#metrics td.best[data-suspension=pid]",
        "#random-road .best[data-suspension=pid]",
        ".comfort[data-suspension=pid] .best",
    ] {
        assert!(root.query_selector(sel).unwrap().is_none(), "{sel}");
    }
    assert!(root.query_selector("#metrics td.best").unwrap().is_some());
    assert!(root
        .query_selector(".comfort.unstable[data-suspension=pid] .tag")
        .unwrap()
        .is_some());

    // The panel's costs are `sprung rms`'s and the analysis' bound; no tuned PID yet.
    let report = rms_report(&s0).unwrap();
    for (key, entry) in [
        ("passive", &report.passive),
        ("pid", &report.pid),
        ("lqr", &report.lqr),
    ] {
        let want = match entry {
            RmsEntry::Figures(f) => Some(f.lqr_cost),
            RmsEntry::Error { .. } => None,
        };
        assert_eq!(panel_value(&root, key), want, "{key}");
    }
    assert_eq!(
        panel_value(&root, "pid"),
        None,
        "the paper's PID is unstable"
    );
    let bound = app.analysis().unwrap().bound.clone().ok();
    assert!(bound.is_some());
    assert_eq!(panel_value(&root, "bound"), bound);
    assert_eq!(panel_value(&root, "pid_tuned"), None);

    // Tune PID: over several frames, then the tuned gains as one history entry.
    let want = sprung::core::tune::tune(&s0).unwrap();
    let before = shown_gains(&root);
    let history = web_sys::window().unwrap().history().unwrap();
    let entries = history.length().unwrap();
    click(&root, "#tune-pid");
    let mut progressed = false;
    for _ in 0..5000 {
        next_frame().await;
        let p = q(&root, "#tune-progress");
        progressed |= p.text_content().unwrap().starts_with("tuning PID… ");
        if app.scenario().pid == want.pid {
            break;
        }
    }
    // The update that loads the gains is staged (a stage, a chart or the figures per frame): the
    // figures, with the cost panel, come last.
    for _ in 0..240 {
        if panel_value(&root, "pid_tuned").is_some() {
            break;
        }
        next_frame().await;
    }
    frames(2).await;
    assert!(progressed, "no progress shown");
    assert_eq!(app.scenario().pid, want.pid);
    let mut tuned = s0.clone();
    tuned.pid = want.pid;
    assert_eq!(app.scenario(), tuned);
    for (k, v) in GAINS.iter().zip([
        want.pid.body.kp,
        want.pid.body.ki,
        want.pid.body.kd,
        want.pid.travel.kp,
        want.pid.travel.ki,
        want.pid.travel.kd,
    ]) {
        assert_eq!(
            number_box(&root, k).value(),
            sprung::present::format::exact_text(v),
            "{k}"
        );
    }
    assert_eq!(history.length().unwrap(), entries + 1, "one history entry");
    assert_eq!(q(&root, "#tune-progress").text_content().unwrap(), "");
    // The tuned bar is the tuner's J, and the PID is now stable and can be costed.
    assert_eq!(panel_value(&root, "pid_tuned"), Some(want.j_pid_tuned));
    assert!(panel_value(&root, "pid").is_some());

    // Back restores the previous gains (and the tuned bar goes: it is another scenario).
    history.back().unwrap();
    for _ in 0..500 {
        next_frame().await;
        if app.scenario().pid == s0.pid {
            break;
        }
    }
    frames(2).await;
    assert_eq!(app.scenario().pid, s0.pid);
    assert_eq!(shown_gains(&root), before);
    assert_eq!(panel_value(&root, "pid_tuned"), None);
    drop(app);
    // Drop the forward entry that back left, so that later tests count their own entries.
    let _ = history.push_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some("#"));
}

#[wasm_bindgen_test]
async fn the_realistic_hardware_preset_changes_the_figures_and_the_link_carries_it() {
    use sprung::Preset;
    let (root, app) = fresh_app(Scenario::default());
    next_frame().await;
    // Without hardware the hardware row is empty and the figures are the paper's case.
    assert_eq!(q(&root, "#hardware").inner_html(), "");
    let before = cell(&root, Output::BodyAccel, Suspension::Lqr, 1);
    click(&root, "button[data-preset=realistic_hardware]");
    frames(2).await;
    let want = Preset::RealisticHardware.scenario();
    assert_eq!(app.scenario(), want);
    // The Hardware group shows the preset's values.
    assert_eq!(number_box(&root, "controller.sample_time").value(), "0.001");
    assert_eq!(number_box(&root, "actuator.max_force").value(), "2500");
    let delay: HtmlInputElement = q(&root, "input[name=\"controller.delay\"]")
        .dyn_into()
        .unwrap();
    assert!(delay.checked());
    // The figures are the core's for that scenario, and they changed.
    let core = Analysis::run(&want).unwrap();
    for s in [Suspension::Pid, Suspension::Lqr] {
        assert_peak_cell(&root, &core, Output::BodyAccel, s);
        assert_peak_cell(&root, &core, Output::Travel, s);
    }
    assert_ne!(cell(&root, Output::BodyAccel, Suspension::Lqr, 1), before);
    // The hardware row carries the core's times, to the bit.
    for s in Suspension::ALL {
        let f = core.get(s).hardware.clone().unwrap();
        for (key, v) in [
            ("at_limit", f.at_limit),
            ("beyond_stroke", f.beyond_stroke),
            ("off_road", f.off_road),
        ] {
            let sel = format!("#hardware [data-suspension={}][data-figure={key}]", s.key());
            let shown: f64 = q(&root, &sel)
                .get_attribute("data-value")
                .unwrap()
                .parse()
                .unwrap();
            assert_eq!(shown, v, "{sel}");
        }
    }
    // The link carries it: it decodes to the preset's scenario (this app does not write the address;
    // `tests/web_share.rs` checks that the address is the permalink).
    let link = app.permalink();
    assert!(link.contains("preset=realistic_hardware"), "{link}");
    let decoded = sprung::present::permalink::decode(&link);
    assert!(decoded.errors.is_empty(), "{:?}", decoded.errors);
    assert_eq!(decoded.scenario, want);
    // A hardware key moved from the preset travels in the link too.
    type_into(&root, "actuator.max_force", "1500");
    frames(2).await;
    assert_eq!(app.scenario().actuator.max_force, Some(1500.0));
    let decoded = sprung::present::permalink::decode(&app.permalink());
    assert_eq!(decoded.scenario.actuator.max_force, Some(1500.0));
    // 0 in the force box is no limit.
    type_into(&root, "actuator.max_force", "0");
    frames(2).await;
    assert_eq!(app.scenario().actuator.max_force, None);
}
