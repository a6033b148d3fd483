//! The pictures a chart lets a front-end keep (`present::charts::frames`): which keys a time chart
//! gives its frame and layers, that they change with exactly the inputs of what they stand for, and
//! that a chart draws only what the store did not put back, on the same data-to-pixel mapping.
//! (The page check compares the canvas of the page's store, pixel for pixel, with a whole draw.)

use std::cell::RefCell;
use std::sync::Arc;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, SVGBackend};

use sprung::core::analysis::Analysis;
use sprung::core::scenario::Scenario;
use sprung::core::{Output, Suspension};
use sprung::present::charts::frames::{set_store, FrameStore, Rect};
use sprung::present::charts::{
    draw_pole_zero_with, draw_time, to_svg, ChartError, ChartLayout, LocusOverlay, PzView, Style,
    COLOUR_HEX, ROAD_HEX,
};

/// One call to the store: its name, the keys and the count drawn.
type Call = (&'static str, Vec<u64>, usize);

/// A store that keeps nothing but says it has the first `put` keys' worth, and records every call.
struct Recorder {
    knows: bool,
    put: usize,
    calls: RefCell<Vec<Call>>,
}

impl FrameStore for Recorder {
    fn knows(&self, _: u64) -> bool {
        self.knows
    }
    fn restore(&self, keys: &[u64], _: Rect) -> usize {
        self.calls.borrow_mut().push(("restore", keys.to_vec(), 0));
        self.put.min(keys.len())
    }
    fn drawn(&self, keys: &[u64], n: usize, _: Rect) {
        self.calls.borrow_mut().push(("drawn", keys.to_vec(), n));
    }
}

/// Draws output `o` of `a` with a recorder that puts back `put` keys' worth: the SVG, the layout and
/// the calls.
fn draw(
    a: &Analysis,
    o: Output,
    style: &Style,
    knows: bool,
    put: usize,
) -> (String, ChartLayout, Vec<Call>) {
    draw_at(900, a, o, style, knows, put)
}

/// [`draw`] on an SVG `width` pixels wide.
fn draw_at(
    width: u32,
    a: &Analysis,
    o: Output,
    style: &Style,
    knows: bool,
    put: usize,
) -> (String, ChartLayout, Vec<Call>) {
    recorded(width, 420, knows, put, |area| {
        draw_time(area, a, o, style, None)
    })
}

/// Draws with `f` on an SVG of `width` × `height` with a recorder that puts back `put` keys' worth:
/// the SVG, the layout and the calls.
fn recorded(
    width: u32,
    height: u32,
    knows: bool,
    put: usize,
    f: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<ChartLayout, ChartError>,
) -> (String, ChartLayout, Vec<Call>) {
    let rec: &'static Recorder = Box::leak(Box::new(Recorder {
        knows,
        put,
        calls: RefCell::new(Vec::new()),
    }));
    set_store(Some(rec));
    let mut layout = ChartLayout::default();
    let svg = to_svg(width, height, |area| {
        layout = f(area)?;
        Ok(())
    });
    set_store(None);
    (svg.expect("draws"), layout, rec.calls.take())
}

fn page_style() -> Style {
    Style {
        legend: false,
        ..Style::default()
    }
}

fn paper() -> Analysis {
    Analysis::run(&Scenario::default()).expect("the paper's scenario runs")
}

/// The keys of a whole draw of output `o`.
fn keys(a: &Analysis, o: Output, style: &Style) -> Vec<u64> {
    let (_, _, calls) = draw(a, o, style, true, 0);
    calls[0].1.clone()
}

fn lines_of(svg: &str, hex: &str) -> usize {
    svg.matches(&format!("stroke=\"{hex}\"")).count()
}

#[test]
fn a_time_chart_reports_its_frame_and_each_layer_in_turn() {
    let a = paper();
    let st = page_style();
    for o in Output::PAPER {
        let (_, _, calls) = draw(&a, o, &st, true, 0);
        let keys = &calls[0].1;
        // The frame, the road, and the three suspensions' lines.
        assert_eq!(keys.len(), 5, "{o:?}");
        assert_eq!(calls[0].0, "restore");
        let drawn: Vec<usize> = calls[1..].iter().map(|c| c.2).collect();
        assert_eq!(drawn, [1, 2, 3, 4, 5], "{o:?}");
        assert!(calls[1..].iter().all(|c| c.0 == "drawn" && &c.1 == keys));
        // A store that has seen no such frame is asked with the frame's key alone.
        let (_, _, calls) = draw(&a, o, &st, false, 0);
        assert_eq!(calls[0].1, keys[..1], "{o:?}");
        // With a legend (placed clear of every point drawn), no layers are offered.
        let (_, _, calls) = draw(&a, o, &Style::default(), true, 0);
        assert_eq!(calls[0].1.len(), 1, "{o:?}");
    }
}

#[test]
fn the_keys_change_with_the_inputs_of_what_they_stand_for() {
    let a = paper();
    let st = page_style();
    let o = Output::Travel;
    let base = keys(&a, o, &st);
    assert_eq!(keys(&paper(), o, &st), base, "the same data, the same keys");
    // One sample of one line, inside its range (the axes stay): that line's key and those after it.
    for (i, which) in [Suspension::Passive, Suspension::Pid, Suspension::Lqr]
        .iter()
        .enumerate()
    {
        let mut b = a.clone();
        let s = b
            .suspensions
            .iter_mut()
            .find(|s| s.which == *which)
            .unwrap();
        let y = &mut Arc::make_mut(&mut s.trace).signals[o.index()];
        let k = y.len() / 2;
        y[k] = y[k] * (1.0 - 1e-12) + 1e-300;
        let changed = keys(&b, o, &st);
        let layer = 2 + i;
        assert_eq!(changed[..layer], base[..layer], "{which:?}");
        assert!(
            changed[layer..]
                .iter()
                .zip(&base[layer..])
                .all(|(x, y)| x != y),
            "{which:?}"
        );
        // Another output's chart does not read it.
        assert_eq!(
            keys(&b, Output::BodyDisp, &st),
            keys(&a, Output::BodyDisp, &st)
        );
    }
    // The style or the size: the frame's key, and so every key.
    let big = Style { scale: 2.0, ..st };
    assert!(keys(&a, o, &big).iter().zip(&base).all(|(x, y)| x != y));
    let (_, _, calls) = draw_at(901, &a, o, &st, true, 0);
    assert!(calls[0].1.iter().zip(&base).all(|(x, y)| x != y));
}

#[test]
fn a_chart_draws_only_what_was_not_put_back_on_the_same_mapping() {
    let a = paper();
    let st = page_style();
    for o in Output::PAPER {
        let (whole, layout, _) = draw(&a, o, &st, true, 0);
        let texts = |svg: &str| svg.matches("<text").count();
        let whole_texts = texts(&whole);
        assert!(whole_texts > 8, "{o:?}: {whole_texts} labels");
        for put in 1..=5 {
            let (svg, l, calls) = draw(&a, o, &st, true, put);
            assert_eq!(l, layout, "{o:?}, {put} put back: the same mapping");
            // The caption is drawn (under the picture put back); no tick label, grid or axis.
            assert_eq!(texts(&svg), 1, "{o:?}, {put} put back");
            assert_eq!(
                lines_of(&svg, ROAD_HEX),
                usize::from(put < 2),
                "{o:?}, {put}"
            );
            for (i, hex) in COLOUR_HEX.iter().enumerate() {
                assert_eq!(
                    lines_of(&svg, hex),
                    usize::from(put < 3 + i),
                    "{o:?}, {put}, line {i}"
                );
            }
            // Only what is drawn after the picture is reported.
            let drawn: Vec<usize> = calls[1..].iter().map(|c| c.2).collect();
            assert_eq!(drawn, (put + 1..=5).collect::<Vec<_>>(), "{o:?}, {put}");
        }
        // Without a store, everything is drawn, as with a store that puts nothing back.
        let plain = to_svg(900, 420, |area| {
            draw_time(area, &a, o, &st, None).map(|_| ())
        })
        .unwrap();
        assert_eq!(plain, whole, "{o:?}");
    }
}

/// A locus through each pole of the paper's suspensions (each pole moved along a line), with the
/// poles themselves as its current value.
fn locus_of(a: &Analysis) -> LocusOverlay {
    let mut branches = Vec::new();
    let mut current = Vec::new();
    for s in &a.suspensions {
        let poles: Vec<(f64, f64)> = s.pole_zero.poles.iter().map(|p| (p.re, p.im)).collect();
        for &(re, im) in &poles {
            let branch = (0..40)
                .map(|k| (k != 17).then(|| (re * (0.5 + k as f64 / 40.0), im)))
                .collect();
            branches.push((s.which, branch));
        }
        current.push((s.which, poles));
    }
    LocusOverlay {
        label: "locus of lqr.q.0".into(),
        branches,
        current,
    }
}

/// Draws the pole-zero map of `a` (travel's zeros) with `locus`, as [`draw`] does a time chart.
fn draw_poles(
    a: &Analysis,
    locus: Option<&LocusOverlay>,
    put: usize,
) -> (String, ChartLayout, Vec<Call>) {
    recorded(600, 500, true, put, |area| {
        draw_pole_zero_with(
            area,
            a,
            Output::Travel,
            &Style::default(),
            PzView::SymLog,
            locus,
        )
    })
}

#[test]
fn the_pole_map_offers_its_locus_branches_as_a_layer_and_draws_the_rings_after_them() {
    let a = paper();
    let l = locus_of(&a);
    // Without a locus: the frame alone, as every other chart.
    let (_, _, calls) = draw_poles(&a, None, 0);
    assert_eq!(calls[0].1.len(), 1);
    let (whole, layout, calls) = draw_poles(&a, Some(&l), 0);
    assert_eq!(
        calls[0].1.len(),
        2,
        "the frame, then the half-plane, axes and branches"
    );
    let drawn: Vec<usize> = calls[1..].iter().map(|c| c.2).collect();
    assert_eq!(drawn, [1, 2]);
    let rings: usize = l.current.iter().map(|(_, p)| p.len()).sum();
    let circles = |svg: &str| svg.matches("<circle").count();
    // The current poles move: the rings change, the branches' key does not.
    let mut moved = l.clone();
    for (_, p) in &mut moved.current {
        for q in p.iter_mut() {
            q.0 *= 0.75;
        }
    }
    let (_, _, moved_calls) = draw_poles(&a, Some(&moved), 0);
    assert_eq!(moved_calls[0].1, calls[0].1);
    // A point of a branch moves: the branches' key changes, the frame's does not.
    let mut bent = l.clone();
    if let Some(Some(p)) = bent.branches[0].1.get_mut(3) {
        p.0 *= 1.0 + 1e-9;
    }
    let (_, _, bent_calls) = draw_poles(&a, Some(&bent), 0);
    assert_eq!(bent_calls[0].1[0], calls[0].1[0]);
    assert_ne!(bent_calls[0].1[1], calls[0].1[1]);
    // With both put back: no branch, half-plane or axis is drawn, the rings and markers are, on the
    // same mapping.
    let (kept, kept_layout, kept_calls) = draw_poles(&a, Some(&l), 2);
    assert_eq!(kept_layout, layout);
    assert_eq!(kept_calls.len(), 1, "nothing drawn is reported");
    let branch_strokes = |svg: &str| svg.matches("opacity=\"0.75\"").count();
    assert!(branch_strokes(&whole) > 0);
    assert_eq!(branch_strokes(&kept), 0);
    assert_eq!(circles(&kept), circles(&whole));
    assert!(circles(&kept) >= rings);
    assert!(kept.len() < whole.len());
}
