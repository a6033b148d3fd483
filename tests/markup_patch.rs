//! `markup_patch`: the replacements that turn a figures panel's markup into the next one's. Applied to
//! the old markup they give the new markup exactly, for the page's own panels over a walk of slider
//! moves; and they replace only what changed.

use sprung::core::scenario::Preset;
use sprung::present::markup_patch::{apply, patches, worth_patching, Patch, MAX_PATCHES};
use sprung::present::{benchmarks, cost_panel, figures, hardware_figures};
use sprung::{Analysis, Scenario};

/// The markup of the page's figures panels for `a`.
fn panels(a: &Analysis) -> Vec<String> {
    vec![
        figures::metrics_table(a),
        figures::badges(a),
        figures::comfort_row(a),
        figures::random_road_row(a),
        hardware_figures::hardware_row(a),
        cost_panel::panel(a, None),
        benchmarks::panel(a),
    ]
}

fn check(old: &str, new: &str, depth: usize) -> usize {
    let p = patches(old, new, depth);
    assert_eq!(
        apply(old, &p).as_deref(),
        Some(new),
        "the patches turn the old markup into the new\nold: {old}\nnew: {new}\n{p:?}"
    );
    if old == new {
        assert!(p.is_empty());
    }
    p.iter().map(|p| p.parts().1.len()).sum()
}

#[test]
fn the_patches_turn_each_panel_into_the_next_over_slider_moves() {
    for preset in Preset::ALL {
        let base = preset.scenario();
        let mut steps: Vec<Scenario> = vec![base.clone()];
        for (path, v) in [
            ("lqr.q.0", 3.0e4),
            ("lqr.q.0", 9.0e5),
            ("vehicle.sprung_mass", 310.0),
            ("pid.body.kp", 2.5e3),
            ("lqr.r", 1e-3),
            ("road.height", 0.02),
        ] {
            if let Ok(s) = steps.last().unwrap().with_number(path, v) {
                steps.push(s);
            }
        }
        let runs: Vec<Vec<String>> = steps
            .iter()
            .filter_map(|s| Analysis::run(s).ok())
            .map(|a| panels(&a))
            .collect();
        assert!(runs.len() >= 4, "{}: most moves run", preset.key());
        for pair in runs.windows(2) {
            for (old, new) in pair[0].iter().zip(&pair[1]) {
                for depth in 0..4 {
                    let n = check(old, new, depth);
                    let _ = n;
                }
            }
        }
        // From nothing, and back to nothing.
        for h in &runs[0] {
            check("", h, 2);
            check(h, "", 2);
        }
    }
}

#[test]
fn a_small_move_of_the_lqr_weight_replaces_little() {
    // The LQR's first weight 2 % up, then 2 % more (the first move leaves the paper's case, so the
    // paper's values leave the table): the LQR's figures change, the passive suspension's and the
    // PID's do not, so much less markup is parsed again than the panels hold.
    let base = Scenario::default();
    let q0 = base.lqr.q[0];
    let run = |f: f64| Analysis::run(&base.with_number("lqr.q.0", q0 * f).unwrap()).unwrap();
    let (a, b) = (run(1.02), run(1.04));
    let (mut replaced, mut whole) = (0, 0);
    for (old, new) in panels(&a).iter().zip(&panels(&b)) {
        replaced += check(old, new, 2);
        whole += new.len();
    }
    assert!(replaced * 2 < whole, "{replaced} of {whole} bytes replaced");
    // The table: the LQR's three rows, worth patching.
    let (old, new) = (figures::metrics_table(&a), figures::metrics_table(&b));
    let p = patches(&old, &new, 2);
    assert_eq!(p.len(), 3, "{p:?}");
    assert!(worth_patching(&p, &new));
}

#[test]
fn many_patches_or_most_of_the_markup_are_not_worth_it() {
    let row = |i: usize, v: usize| format!("<p data-i=\"{i}\">{v}</p>");
    let old: String = (0..20).map(|i| row(i, 0)).collect();
    // One element of twenty: worth it. Most of them: not.
    let one: String = (0..20).map(|i| row(i, usize::from(i == 7))).collect();
    let p = patches(&old, &one, 2);
    assert_eq!(p.len(), 1);
    assert!(worth_patching(&p, &one));
    let most: String = (0..20).map(|i| row(i, usize::from(i > 2))).collect();
    let p = patches(&old, &most, 2);
    assert!(p.len() > MAX_PATCHES && !worth_patching(&p, &most));
    // Few patches that parse most of the markup: not worth it either.
    let big = format!("<div>{}</div><i>x</i>", "y".repeat(100));
    let bigger = format!("<div>{}</div><i>x</i>", "z".repeat(100));
    let p = patches(&big, &bigger, 2);
    assert_eq!(p.len(), 1);
    assert!(!worth_patching(&p, &bigger));
    assert!(worth_patching(&[], ""));
}

#[test]
fn only_the_changed_elements_are_replaced() {
    let old = "<div class=\"a\"><span>1</span><span>2</span></div><div class=\"b\">x</div>";
    let new = "<div class=\"a\"><span>1</span><span>3</span></div><div class=\"c\">x</div>";
    assert_eq!(
        patches(old, new, 2),
        vec![
            Patch::Inner(vec![0, 1], "3"),
            Patch::Outer(vec![1], "<div class=\"c\">x</div>"),
        ]
    );
    // Depth 1 stops at the first level; depth 0 replaces everything.
    assert_eq!(
        patches(old, new, 1)[0],
        Patch::Inner(vec![0], "<span>1</span><span>3</span>")
    );
    assert_eq!(patches(old, new, 0), vec![Patch::Inner(vec![], new)]);
    // Text inside an element: its content is replaced.
    assert_eq!(
        patches(
            "<td>1.2<span>x</span></td>",
            "<td>1.3<span>x</span></td>",
            3
        ),
        vec![Patch::Inner(vec![0], "1.3<span>x</span>")]
    );
}

#[test]
fn void_and_self_closing_elements_and_nesting_scan() {
    let old =
        "<p>a<br>b</p><svg><rect width=\"1\"/><rect width=\"2\"/></svg><div><div>x</div></div>";
    let new =
        "<p>a<br>b</p><svg><rect width=\"1\"/><rect width=\"3\"/></svg><div><div>y</div></div>";
    let p = patches(old, new, 3);
    assert_eq!(
        p,
        vec![
            Patch::Outer(vec![1, 1], "<rect width=\"3\"/>"),
            Patch::Inner(vec![2, 0], "y"),
        ]
    );
    assert_eq!(apply(old, &p).as_deref(), Some(new));
    // A `>` or `<` inside a quoted attribute value is not the end of the tag.
    let old = "<div><span title=\"a>b\" data-x='<'>1</span></div>";
    let new = "<div><span title=\"a>b\" data-x='<'>2</span></div>";
    assert_eq!(patches(old, new, 3), vec![Patch::Inner(vec![0, 0], "2")]);
}

#[test]
fn markup_that_does_not_scan_is_replaced_whole() {
    for (old, new) in [
        ("text<b>x</b>", "text<b>y</b>"),
        ("<b>x</b>tail", "<b>y</b>tail"),
        ("<b>x", "<b>y"),
        ("<b>x</b></i>", "<b>y</b></i>"),
        ("<!-- c --><b>x</b>", "<!-- c --><b>y</b>"),
        ("<b>x</b>", "<b>x</b><b>y</b>"),
        ("<b x=\"1\">x", "<b x=\"1\">y"),
        ("<1>x</1>", "<1>y</1>"),
    ] {
        assert_eq!(
            patches(old, new, 3),
            vec![Patch::Inner(vec![], new)],
            "{old}"
        );
        assert_eq!(apply(old, &patches(old, new, 3)).as_deref(), Some(new));
    }
    // A path that leads nowhere.
    assert_eq!(apply("<b>x</b>", &[Patch::Outer(vec![3], "<i></i>")]), None);
}
