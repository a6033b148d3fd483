//! Browser tests of what the page does below its controls: the figures' patches applied by its own
//! JavaScript (`www/patch.js`), and its reading of a number through serde_json. Run by
//! `wasm-bindgen-test-runner` in headless Chromium (see scripts/test.sh).
#![cfg(target_arch = "wasm32")]

use sprung::{Analysis, Scenario};
use wasm_bindgen_test::*;
use web_sys::Element;

mod browser;
use browser::*;

wasm_bindgen_test_configure!(run_in_browser);

/// The page's reading of a number (`numeric::decimal::parse`, through serde_json in the wasm) gives
/// `str::parse`'s bits, which `tests/decimal.rs` compares natively on random inputs.
#[wasm_bindgen_test]
fn the_wasm_reads_numbers_as_str_parse_does() {
    use sprung::numeric::decimal::parse;
    let bits = |s: &str| parse(s).map(f64::to_bits);
    assert_eq!(bits("0.1"), Some(0x3FB9_9999_9999_999A));
    assert_eq!(bits("-0"), Some(0x8000_0000_0000_0000));
    assert_eq!(bits("2.4703282292062328e-324"), Some(1));
    assert_eq!(bits("2.4703282292062327e-324"), Some(0));
    assert_eq!(bits("1.7976931348623158e308"), Some(0x7FEF_FFFF_FFFF_FFFF));
    assert_eq!(bits("1e309"), Some(f64::INFINITY.to_bits()));
    assert_eq!(bits("-Infinity"), Some(f64::NEG_INFINITY.to_bits()));
    assert_eq!(bits("+5."), Some(5f64.to_bits()));
    assert_eq!(bits(".5e1"), Some(5f64.to_bits()));
    assert_eq!(bits("007.25"), Some(7.25f64.to_bits()));
    assert!(parse("NaN").is_some_and(f64::is_nan));
    for bad in ["", "1 ", " 1", "1e", ".", "0x10", "1_0", "--1", "infin"] {
        assert_eq!(parse(bad), None, "{bad:?}");
    }
}

#[wasm_bindgen::prelude::wasm_bindgen]
extern "C" {
    /// `www/patch.js`'s applier (loaded by `fresh_app`).
    #[wasm_bindgen(js_name = sprungPatch)]
    fn sprung_patch(root: &Element, ops: &[u32], text: &str) -> bool;
}

/// The page's applier (`sprungPatch`) turns a panel into what parsing the new markup gives, for
/// every kind of patch: the figures panels over slider moves, and markup that sets a whole content,
/// replaces an element, sets a text after an element and one beyond the BMP.
#[wasm_bindgen_test]
fn the_page_applies_every_kind_of_patch_as_a_parse_would() {
    use sprung::present::markup_patch::{encode, patches, Patch, PANEL_DEPTH};
    use sprung::present::{cost_panel, figures};
    let _ = fresh_app(Scenario::default());
    let runs: Vec<Vec<String>> = [("lqr.q.0", 3.0e4), ("vehicle.sprung_mass", 310.0)]
        .iter()
        .scan(Scenario::default(), |s, (path, v)| {
            *s = s.with_number(path, *v).unwrap();
            Some(s.clone())
        })
        .chain([Scenario::default()])
        .map(|s| {
            let a = Analysis::run(&s).unwrap();
            vec![
                figures::metrics_table(&a),
                figures::comfort_row(&a),
                figures::random_road_row(&a),
                cost_panel::panel(&a, None),
            ]
        })
        .collect();
    // Each panel in the element the page holds it in (a table's rows parse only in a table).
    let containers = ["table", "div", "div", "section"];
    let mut pairs: Vec<(&str, String, String)> = runs
        .windows(2)
        .flat_map(|w| {
            containers
                .into_iter()
                .zip(w[0].clone().into_iter().zip(w[1].clone()))
                .map(|(c, (old, new))| (c, old, new))
        })
        .collect();
    for (old, new) in [
        ("<p>a<b>x</b>c</p><i>1</i>", "<p>a<b>x</b>d</p><i>1</i>"),
        (
            "<p>𝑥1</p><p title=\"ζ𝑥\">2</p>",
            "<p>𝑥3</p><p title=\"𝑥ζ\">2</p>",
        ),
        ("<ul><li>1</li></ul>", "<ul><li>1</li><li>2</li></ul>"),
        ("<p>1</p><b>2</b>", "<p>1</p><b class=\"x\">2</b>"),
    ] {
        pairs.push(("div", old.into(), new.into()));
    }
    let doc = document();
    let mut kinds = [0; 4];
    for (container, old, new) in &pairs {
        let at = doc.create_element(container).unwrap();
        let fresh = doc.create_element(container).unwrap();
        let p = patches(old, new, PANEL_DEPTH);
        for q in &p {
            kinds[match q {
                Patch::Inner(..) => 0,
                Patch::Outer(..) => 1,
                Patch::Attribute(..) => 2,
                Patch::Text(..) => 3,
            }] += 1;
        }
        at.set_inner_html(old);
        fresh.set_inner_html(new);
        let (ops, text) = encode(&p);
        assert!(sprung_patch(&at, &ops, &text), "{old} → {new}: {p:?}");
        assert_eq!(at.inner_html(), fresh.inner_html(), "{old} → {new}: {p:?}");
    }
    assert!(
        kinds.iter().all(|&n| n > 0),
        "every kind applied: {kinds:?}"
    );
}
