//! `markup_patch`: the replacements that turn a figures panel's markup into the next one's. Applied to
//! the old markup they give the new markup exactly, for the page's own panels over a walk of slider
//! moves; and they replace only what changed.

use sprung::core::scenario::Preset;
use sprung::present::markup_patch::{
    apply, encode, patches, plain, worth_patching, Patch, PANEL_DEPTH,
};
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

/// A patch as numbers and owned strings: its kind (0 inner, 1 outer, 2 attribute, 3 text), its path,
/// a text's node index and its strings.
type Wire = (u32, Vec<usize>, Option<usize>, Vec<String>);

fn wire(p: &Patch<'_>) -> Wire {
    let path = p.path().to_vec();
    match p {
        Patch::Inner(_, html) => (0, path, None, vec![html.to_string()]),
        Patch::Outer(_, html) => (1, path, None, vec![html.to_string()]),
        Patch::Attribute(_, name, value) => {
            (2, path, None, vec![name.to_string(), value.to_string()])
        }
        Patch::Text(_, k, text) => (3, path, Some(*k), vec![text.to_string()]),
    }
}

/// What `sprungPatch` in `www/patch.js` reads of `encode`'s numbers and text, step by step as it does:
/// the strings sliced in UTF-16 units, as JavaScript's `slice`.
fn decode(ops: &[u32], text: &str) -> Vec<Wire> {
    let units: Vec<u16> = text.encode_utf16().collect();
    let (mut i, mut at, mut out) = (0, 0, Vec::new());
    let mut take = |i: &mut usize| {
        let n = ops[*i] as usize;
        *i += 1;
        at += n;
        String::from_utf16(&units[at - n..at]).expect("whole characters")
    };
    while i < ops.len() {
        let kind = ops[i];
        let n = ops[i + 1] as usize;
        let path = ops[i + 2..i + 2 + n].iter().map(|&v| v as usize).collect();
        i += 2 + n;
        let k = (kind == 3).then(|| {
            i += 1;
            ops[i - 1] as usize
        });
        let strings = (0..1 + usize::from(kind == 2))
            .map(|_| take(&mut i))
            .collect();
        out.push((kind, path, k, strings));
    }
    assert_eq!(at, units.len(), "every unit of the text read");
    out
}

/// The page's one call reads the patches as they are.
fn assert_encoded(p: &[Patch<'_>]) {
    let (ops, text) = encode(p);
    assert_eq!(decode(&ops, &text), p.iter().map(wire).collect::<Vec<_>>());
}

fn check(old: &str, new: &str, depth: usize) -> usize {
    let p = patches(old, new, depth);
    assert_encoded(&p);
    assert_eq!(
        apply(old, &p).as_deref(),
        Some(new),
        "the patches turn the old markup into the new\nold: {old}\nnew: {new}\n{p:?}"
    );
    if old == new {
        assert!(p.is_empty());
    }
    p.iter().map(|p| p.parsed().len()).sum()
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
                for depth in 0..8 {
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

/// Whether `html` is in the subset of HTML whose patched DOM is what a parse of it gives (see
/// `markup_patch`'s module doc); the first thing found outside it.
fn outside_the_subset(html: &str) -> Option<String> {
    if html.contains('\r') {
        return Some("a carriage return".into());
    }
    for tag in ["<pre", "<textarea", "<script", "<style"] {
        if html.contains(tag) {
            return Some(tag.into());
        }
    }
    // Every tag: `<name` and then ` attr="value"` pieces, each name once and as the parser keeps it.
    let mut svg = 0usize;
    let mut section: Vec<&str> = Vec::new();
    for piece in html.split('<').skip(1) {
        let tag = &piece[..piece.find('>')? + 1];
        if let Some(closing) = tag.strip_prefix('/') {
            let name = closing.trim_end_matches('>');
            if name == "svg" {
                svg -= 1;
            }
            if ["table", "thead", "tbody"].contains(&name) {
                section.pop();
            }
            continue;
        }
        let body = tag.trim_end_matches('>');
        let (body, closes) = match body.strip_suffix('/') {
            Some(b) => (b, true),
            None => (body, false),
        };
        let name_len = body.find(' ').unwrap_or(body.len());
        let name = &body[..name_len];
        if name == "svg" {
            svg += 1;
        }
        if closes && svg == 0 {
            return Some(format!("`/>` outside SVG: {tag}"));
        }
        if name == "tr" && !matches!(section.last(), Some(&"thead") | Some(&"tbody")) {
            return Some(format!("a row outside <thead> and <tbody>: {tag}"));
        }
        if ["table", "thead", "tbody"].contains(&name) {
            section.push(name);
        }
        let mut rest = &body[name_len..];
        let mut names: Vec<&str> = Vec::new();
        while !rest.is_empty() {
            let Some(after) = rest.strip_prefix(' ') else {
                return Some(format!("attributes not one space apart: {tag}"));
            };
            let Some((a, value)) = after.split_once("=\"") else {
                return Some(format!("an attribute without a quoted value: {tag}"));
            };
            let known_case = ["viewBox", "preserveAspectRatio"].contains(&a);
            let named = !a.is_empty()
                && a.bytes()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == b'-');
            // SVG's attributes in lower case, which the parser would write in camel case.
            let renamed = ["viewbox", "preserveaspectratio"].contains(&a);
            if !(named || known_case) || renamed || names.contains(&a) {
                return Some(format!("attribute `{a}`: {tag}"));
            }
            names.push(a);
            let Some(end) = value.find('"') else {
                return Some(format!("an unclosed value: {tag}"));
            };
            rest = &value[end + 1..];
        }
    }
    None
}

#[test]
fn every_panel_is_in_the_subset_the_patches_keep() {
    for preset in Preset::ALL {
        let base = preset.scenario();
        for s in [
            Some(base.clone()),
            base.with_number("lqr.q.0", 9.0e5).ok(),
            base.with_number("vehicle.sprung_mass", 310.0).ok(),
            base.with_number("pid.body.kp", 2.5e3).ok(),
        ]
        .into_iter()
        .flatten()
        {
            let Ok(a) = Analysis::run(&s) else { continue };
            for html in panels(&a) {
                assert_eq!(outside_the_subset(&html), None, "{}: {html}", preset.key());
            }
        }
    }
    // The check itself finds what it looks for.
    for bad in [
        "<pre>x</pre>",
        "<table><tr><td>1</td></tr></table>",
        "<div/>",
        "<td a=\"1\" a=\"2\">x</td>",
        "<td a='1'>x</td>",
        "<svg viewbox=\"0 0 1 1\"></svg>",
        "<td hidden>x</td>",
        "<p>a\r\nb</p>",
    ] {
        assert!(outside_the_subset(bad).is_some(), "{bad}");
    }
    assert_eq!(
        outside_the_subset("<table><tbody><tr><td a=\"1\">x</td></tr></tbody></table><svg viewBox=\"0\"><rect width=\"1\"/></svg>"),
        None
    );
}

#[test]
fn a_small_move_of_the_lqr_weight_parses_nothing() {
    // The LQR's first weight 2 % up, then 2 % more (the first move leaves the paper's case, so the
    // paper's values leave the table): the LQR's figures change, the passive suspension's and the
    // PID's do not, and no panel changes its structure, so the page sets attributes and texts only.
    let base = Scenario::default();
    let q0 = base.lqr.q[0];
    let run = |f: f64| Analysis::run(&base.with_number("lqr.q.0", q0 * f).unwrap()).unwrap();
    let (a, b) = (run(1.02), run(1.04));
    let mut changed = 0;
    for (old, new) in panels(&a).iter().zip(&panels(&b)) {
        assert_eq!(
            check(old, new, PANEL_DEPTH),
            0,
            "no markup parsed:\n{old}\n{new}"
        );
        let p = patches(old, new, PANEL_DEPTH);
        assert!(worth_patching(&p, new), "{p:?}");
        changed += usize::from(!p.is_empty());
    }
    assert!(
        changed >= 3,
        "the table, the comfort row and the cost panel change"
    );
    // The table: only the LQR's cells change (each holds its suspension in `data-suspension`).
    let (old, new) = (figures::metrics_table(&a), figures::metrics_table(&b));
    let p = patches(&old, &new, PANEL_DEPTH);
    assert!(!p.is_empty());
    for patch in &p {
        // The path's cell in the new markup: the table's third element (caption, head, body), a row
        // of the body, and the row's element there (its header cells counted, as the path counts).
        let path = patch.path();
        assert!(path.len() >= 3 && path[0] == 2, "{patch:?}");
        let row = new
            .split("<tbody>")
            .nth(1)
            .unwrap()
            .split("<tr")
            .nth(path[1] + 1)
            .unwrap();
        let cells: Vec<&str> = row
            .match_indices('<')
            .map(|(i, _)| &row[i..])
            .filter(|c| c.starts_with("<td") || c.starts_with("<th"))
            .collect();
        let cell = cells[path[2]];
        let open = &cell[..cell.find('>').unwrap()];
        assert!(
            open.contains("data-suspension=\"lqr\""),
            "{patch:?} in {open}"
        );
    }
}

#[test]
fn many_patches_or_most_of_the_markup_are_not_worth_it() {
    let row = |i: usize, v: usize| format!("<p data-i=\"{i}\">{v}</p>");
    let old: String = (0..200).map(|i| row(i, 0)).collect();
    // One text of two hundred: worth it; all of them, each far down the list: not.
    let one: String = (0..200).map(|i| row(i, usize::from(i == 7))).collect();
    let p = patches(&old, &one, 2);
    assert_eq!(p, vec![Patch::Text(vec![7], 0, "1")]);
    assert!(worth_patching(&p, &one));
    let all: String = (0..200).map(|i| row(i, 1)).collect();
    let p = patches(&old, &all, 2);
    assert_eq!(p.len(), 200);
    assert!(!worth_patching(&p, &all));
    // Patches that parse most of the markup anyway, in more than one parse: not worth it either.
    let half = |extra: &str| format!("<div><b>{}</b>{extra}</div>", "y".repeat(100));
    let big = format!("{}{}", half(""), half(""));
    let bigger = format!("{}{}", half("<b>z</b>"), half("<b>z</b>"));
    let p = patches(&big, &bigger, 2);
    assert_eq!(p.len(), 2);
    assert!(p.iter().all(|p| p.parsed().len() > 100));
    assert!(!worth_patching(&p, &bigger));
    assert!(worth_patching(&[], ""));
}

#[test]
fn only_the_changed_attributes_and_texts_are_set() {
    let old = "<div class=\"a\"><span>1</span><span>2</span></div><div class=\"b\">x</div>";
    let new = "<div class=\"a\"><span>1</span><span>3</span></div><div class=\"c\">x</div>";
    assert_eq!(
        patches(old, new, 3),
        vec![
            Patch::Text(vec![0, 1], 0, "3"),
            Patch::Attribute(vec![1], "class", "c"),
        ]
    );
    // Depth 2 replaces the span's content, depth 1 the div's; depth 0 replaces everything.
    assert_eq!(patches(old, new, 2)[0], Patch::Inner(vec![0, 1], "3"));
    // Depth 1 stops at the first level; depth 0 replaces everything.
    assert_eq!(
        patches(old, new, 1)[0],
        Patch::Inner(vec![0], "<span>1</span><span>3</span>")
    );
    assert_eq!(patches(old, new, 0), vec![Patch::Inner(vec![], new)]);
    // Text beside an element, and around elements at the top: node k of the element's children.
    assert_eq!(
        patches(
            "<td>1.2<span>x</span></td>",
            "<td>1.3<span>x</span></td>",
            3
        ),
        vec![Patch::Text(vec![0], 0, "1.3")]
    );
    assert_eq!(
        patches("a<b>x</b>c<i>y</i>", "a<b>x</b>d<i>z</i>", 2),
        vec![Patch::Text(vec![], 2, "d"), Patch::Text(vec![1], 0, "z")]
    );
}

#[test]
fn attribute_values_that_change_are_set() {
    let cases: [(&str, &str, Vec<Patch<'static>>); 4] = [
        (
            "<td class=\"best\" data-value=\"1\">1</td>",
            "<td class=\"best\" data-value=\"2\">1</td>",
            vec![Patch::Attribute(vec![0], "data-value", "2")],
        ),
        (
            "<td hidden class=\"a\" data-value=\"1\">1</td>",
            "<td hidden class=\"b\" data-value=\"1\">2</td>",
            vec![
                Patch::Attribute(vec![0], "class", "b"),
                Patch::Text(vec![0], 0, "2"),
            ],
        ),
        (
            "<span title=\"a > b\" class=\"\">x</span>",
            "<span title=\"a < b\" class=\"c d\">x</span>",
            vec![
                Patch::Attribute(vec![0], "title", "a < b"),
                Patch::Attribute(vec![0], "class", "c d"),
            ],
        ),
        (
            "<svg><rect class=\"bar\" width=\"75.83\" height=\"10\"/></svg>",
            "<svg><rect class=\"bar\" width=\"74.28\" height=\"10\"/></svg>",
            vec![Patch::Attribute(vec![0, 0], "width", "74.28")],
        ),
    ];
    for (old, new, want) in cases {
        let p = patches(old, new, 4);
        assert_eq!(p, want, "{old} → {new}");
        assert_eq!(apply(old, &p).as_deref(), Some(new), "{old} → {new}");
    }
    // Tags that differ in more than values (an attribute added, removed, renamed or moved, another
    // tag), or whose new value holds a character reference or whose quotes the page cannot follow:
    // the element is replaced whole.
    for (old, new) in [
        ("<td a=\"1\">x</td>", "<td a=\"1\" b=\"2\">x</td>"),
        ("<td a=\"1\" b=\"2\">x</td>", "<td b=\"2\">x</td>"),
        ("<td a=\"1\" b=\"2\">x</td>", "<td b=\"2\" a=\"1\">x</td>"),
        ("<td a=\"1\">x</td>", "<td b=\"2\">x</td>"),
        ("<td>x</td>", "<td hidden>x</td>"),
        ("<td a=\"1\">x</td>", "<th a=\"1\">x</th>"),
        ("<td a=\"1\">x</td>", "<td a=\"&quot;\">x</td>"),
        ("<td a='1' b=\"1\">x</td>", "<td a='1' b=\"2\">x</td>"),
        (
            "<td a=\"1\" c='\"' b=\"1\">x</td>",
            "<td a=\"1\" c='\"' b=\"2\">x</td>",
        ),
        ("<rect a=\"1\"/>", "<rect a=\"2\" />"),
        ("<td a =\"1\">x</td>", "<td a =\"2\">x</td>"),
    ] {
        assert_eq!(
            patches(old, new, 4),
            vec![Patch::Outer(vec![0], new)],
            "{old} → {new}"
        );
        assert_eq!(apply(old, &patches(old, new, 4)).as_deref(), Some(new));
    }
}

#[test]
fn a_text_with_a_character_reference_is_parsed() {
    assert!(plain("1.2 m/s² <x> \"y\""));
    for reference in ["&nbsp;", "a &amp; b", "&#39;", "&"] {
        assert!(!plain(reference), "{reference}");
    }
    // The page could not set it as text: its element's content is replaced.
    assert_eq!(
        patches("<p><b>1</b>a</p>", "<p><b>1</b>&lt;</p>", 3),
        vec![Patch::Inner(vec![0], "<b>1</b>&lt;")]
    );
    // The same text with a reference on both sides is kept.
    assert_eq!(
        patches("<p>&lt;<b>1</b></p>", "<p>&lt;<b>2</b></p>", 3),
        vec![Patch::Text(vec![0, 0], 0, "2")]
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
            Patch::Attribute(vec![1, 1], "width", "3"),
            Patch::Text(vec![2, 0], 0, "y"),
        ]
    );
    assert_eq!(apply(old, &p).as_deref(), Some(new));
    // A `>` or `<` inside a quoted attribute value is not the end of the tag.
    let old = "<div><span title=\"a>b\" data-x='<'>1</span></div>";
    let new = "<div><span title=\"a>b\" data-x='<'>2</span></div>";
    assert_eq!(patches(old, new, 3), vec![Patch::Text(vec![0, 0], 0, "2")]);
}

#[test]
fn a_text_after_an_element_is_the_node_after_it() {
    // Each element ends just past its closing tag's `>` (or its own, for a void or self-closing
    // one): the text after it is the next node, by its place among all the nodes.
    for (old, new, want) in [
        ("<b>x</b>t", "<b>x</b>u", Patch::Text(vec![], 1, "u")),
        (
            "<p><b>x</b>t<br>v</p>",
            "<p><b>x</b>t<br>w</p>",
            Patch::Text(vec![0], 3, "w"),
        ),
        (
            "<i><b x=\"1\"/>s</i>",
            "<i><b x=\"1\"/>r</i>",
            Patch::Text(vec![0], 1, "r"),
        ),
        (
            "<i><b></b>s</i>",
            "<i><b></b>r</i>",
            Patch::Text(vec![0], 1, "r"),
        ),
        (
            "<td b='>'>1</td>2",
            "<td b='>'>1</td>3",
            Patch::Text(vec![], 1, "3"),
        ),
    ] {
        assert_eq!(patches(old, new, 3), vec![want], "{old}");
    }
}

#[test]
fn markup_that_does_not_scan_is_replaced_whole() {
    for (old, new) in [
        ("<b>x", "<b>y"),
        ("<b>x</b></i>", "<b>y</b></i>"),
        ("<!-- c --><b>x</b>", "<!-- c --><b>y</b>"),
        ("<b>x</b>", "<b>x</b><b>y</b>"),
        ("<b>x</b>tail", "<b>x</b><i>tail</i>"),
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
    // A closing tag that changes: the element is replaced whole.
    for (old, new) in [
        ("<b></b>", "<b></i>"),
        ("<p><b>1</b></p >", "<p><b>1</b></p>"),
        ("<i><b x=\"1\"/></i>", "<i><b x=\"1\"></b></i>"),
    ] {
        let p = patches(old, new, 3);
        assert!(
            matches!(p.last(), Some(Patch::Outer(..))),
            "{old} → {new}: {p:?}"
        );
        assert_eq!(apply(old, &p).as_deref(), Some(new));
    }
    // The model sets the attribute named so, not text inside another value that looks like it.
    let old = "<td title=\" x=\" x=\"1\">y</td>";
    let new = "<td title=\" x=\" x=\"2\">y</td>";
    let p = patches(old, new, 3);
    assert_eq!(p, vec![Patch::Attribute(vec![0], "x", "2")]);
    assert_eq!(apply(old, &p).as_deref(), Some(new));
    // A path that leads nowhere, or a text patch to an element.
    assert_eq!(apply("<b>x</b>", &[Patch::Outer(vec![3], "<i></i>")]), None);
    assert_eq!(apply("<b>x</b>", &[Patch::Text(vec![], 0, "y")]), None);
}

#[test]
fn random_markup_well_formed_or_not_patches_to_the_new_markup() {
    // Elements (opening and closing tag), void and self-closing tags, texts, a character
    // reference, quoted values holding `<`, `>` and quotes; and the broken pieces.
    const ELEMENTS: [(&str, &str); 5] = [
        ("<b>", "</b>"),
        ("<i x=\"1\">", "</i>"),
        ("<td a=\"x\" b='>'>", "</td>"),
        ("<p title=\"a<b\">", "</p>"),
        ("<span title=\"é>\">", "</span>"),
    ];
    const LEAVES: [&str; 9] = [
        "<br>",
        "<rect w=\"1\"/>",
        "t",
        "u",
        "12.5",
        "&amp;",
        "é",
        "日本",
        // Beyond the BMP: two UTF-16 units (the page's call slices its text in those).
        "𝑥ζ",
    ];
    const BROKEN: [&str; 8] = ["<1>", "</", "<", ">", "\"", "'", "</b>", "<b>"];
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = |n: usize| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % n as u64) as usize
    };
    let mut below = 0;
    for case in 0..3000 {
        // A random tree of elements and leaves.
        let mut old = String::new();
        let mut open = Vec::new();
        for _ in 0..next(40) {
            match next(4) {
                0 => {
                    let (start, end) = ELEMENTS[next(ELEMENTS.len())];
                    old.push_str(start);
                    open.push(end);
                }
                1 if !open.is_empty() => old.push_str(open.pop().unwrap_or_default()),
                _ => old.push_str(LEAVES[next(LEAVES.len())]),
            }
        }
        while let Some(end) = open.pop() {
            old.push_str(end);
        }
        // An edit: a leaf or a broken piece put in, a value or a number changed, an element's
        // closing tag dropped.
        let at = old
            .char_indices()
            .map(|(i, _)| i)
            .nth(next(old.chars().count() + 1));
        let at = at.unwrap_or(old.len());
        let new = match case % 4 {
            0 => format!("{}{}{}", &old[..at], LEAVES[next(LEAVES.len())], &old[at..]),
            1 => format!("{}{}{}", &old[..at], BROKEN[next(BROKEN.len())], &old[at..]),
            2 => old.replacen('1', "2", 1 + next(3)),
            _ => old.replacen(ELEMENTS[next(ELEMENTS.len())].1, "", 1),
        };
        // Whole pieces: a leaf put in between tags, or a value changed.
        let tidy = case % 7 != 0
            && match case % 4 {
                0 => at_a_boundary(&old, at),
                2 => true,
                _ => false,
            };
        // The old markup broken too, now and then.
        let old = match case % 7 {
            0 => format!("{old}{}", BROKEN[next(BROKEN.len())]),
            _ => old,
        };
        for depth in 0..5 {
            let p = patches(&old, &new, depth);
            assert_eq!(
                apply(&old, &p).as_deref(),
                Some(new.as_str()),
                "{old:?} → {new:?} at depth {depth}: {p:?}"
            );
            assert_encoded(&p);
            // Between markup built of whole pieces, each patch carries whole nodes, by a count of
            // the tags apart from the crate's scan: a text holds no tag's `<` or `>`, and markup
            // set is one element or a list of nodes, each closed.
            if tidy {
                for q in &p {
                    let whole = match q {
                        Patch::Text(_, _, text) => !text.contains(['<', '>']),
                        Patch::Outer(_, html) => {
                            html.starts_with('<') && html.ends_with('>') && balanced(html)
                        }
                        Patch::Inner(_, html) => balanced(html),
                        Patch::Attribute(..) => true,
                    };
                    assert!(whole, "{old:?} → {new:?} at depth {depth}: {q:?}");
                }
            }
            below +=
                usize::from(!matches!(p.as_slice(), [Patch::Inner(path, _)] if path.is_empty()));
        }
        assert!(patches(&old, &old, 4).is_empty());
    }
    // Many of the cases are patched below the container, not only replaced whole.
    assert!(below > 3000, "{below}");
}

/// Whether offset `at` of `markup` is outside every tag (so that an edit there leaves the tags
/// whole): a count of the `<` and `>` before it, which the random markup holds only in tags and
/// in the quoted values `'>'`, `"a<b"` and `"é>"`.
fn at_a_boundary(markup: &str, at: usize) -> bool {
    let before = markup[..at]
        .replace("'>'", "")
        .replace("\"a<b\"", "")
        .replace("\"é>\"", "");
    before.matches('<').count() == before.matches('>').count()
}

/// Whether `html` is a list of nodes whose elements all close, counted tag by tag: a tag ends at
/// the first `>` outside quotes, a closing tag closes the last element open, and `<br>` and a tag
/// ending `/>` close themselves.
fn balanced(html: &str) -> bool {
    let mut open = 0usize;
    let mut rest = html;
    while let Some(lt) = rest.find('<') {
        rest = &rest[lt + 1..];
        let mut quote = None;
        let Some(end) = rest.char_indices().find_map(|(i, c)| {
            match (quote, c) {
                (None, '"' | '\'') => quote = Some(c),
                (Some(q), c) if c == q => quote = None,
                (None, '>') => return Some(i),
                _ => {}
            }
            None
        }) else {
            return false;
        };
        let tag = &rest[..end];
        rest = &rest[end + 1..];
        if let Some(_name) = tag.strip_prefix('/') {
            let Some(o) = open.checked_sub(1) else {
                return false;
            };
            open = o;
        } else if !(tag == "br" || tag.ends_with('/')) {
            open += 1;
        }
    }
    open == 0 && !rest.contains('>')
}
