//! Charts, checked on the SVG they emit: marker counts against the pole/zero data, pixel positions
//! against each chart's own [`ChartLayout`], decimation against a brute-force scan, and robustness on
//! degenerate areas and data.

use std::collections::HashMap;

use sprung::present::charts::*;
use sprung::{Analysis, Output, Scenario, Suspension};

// ----- A minimal SVG reader: the self-closing elements plotters emits, and their attributes.

type Attrs = HashMap<String, String>;

fn elements(svg: &str, tag: &str) -> Vec<Attrs> {
    let open = format!("<{tag} ");
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find(&open) {
        rest = &rest[i + open.len()..];
        let end = rest.find('>').expect("unterminated element");
        let body = &rest[..end];
        let mut attrs = Attrs::new();
        let mut s = body;
        while let Some(eq) = s.find("=\"") {
            let key = s[..eq].trim().to_string();
            let v = &s[eq + 2..];
            let close = v.find('"').expect("unterminated attribute");
            attrs.insert(key, v[..close].to_string());
            s = &v[close + 1..];
        }
        out.push(attrs);
    }
    out
}

fn num(a: &Attrs, k: &str) -> f64 {
    a[k].parse()
        .unwrap_or_else(|_| panic!("{k} = {:?} is not a number", a[k]))
}

fn points(a: &Attrs) -> Vec<(f64, f64)> {
    a["points"]
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').expect("x,y");
            (x.parse().expect("x"), y.parse().expect("y"))
        })
        .collect()
}

fn is(a: &Attrs, key: &str, hex: &str) -> bool {
    a.get(key).is_some_and(|v| v.eq_ignore_ascii_case(hex))
}

fn opacity(a: &Attrs) -> f64 {
    a.get("opacity")
        .map_or(1.0, |v| v.parse().expect("opacity"))
}

/// Texts of all `<text>` elements.
fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text ") {
        rest = &rest[i..];
        let start = rest.find('>').expect(">") + 1;
        let end = rest.find("</text>").expect("</text>");
        out.push(rest[start..end].trim().to_string());
        rest = &rest[end..];
    }
    out
}

fn paper() -> Analysis {
    Analysis::run(&Scenario::default()).expect("the paper's scenario runs")
}

fn svg_with<T>(
    w: u32,
    h: u32,
    f: impl FnOnce(
        &plotters::prelude::DrawingArea<plotters::prelude::SVGBackend<'_>, plotters::coord::Shift>,
    ) -> Result<T, ChartError>,
) -> (String, T) {
    let mut out = None;
    let svg = to_svg(w, h, |area| {
        out = Some(f(area)?);
        Ok(())
    })
    .expect("draws");
    (svg, out.expect("closure ran"))
}

// ----- Colours.

#[test]
fn colour_hex_matches_colours_and_is_okabe_ito() {
    for (c, hex) in COLOURS.iter().zip(COLOUR_HEX) {
        assert_eq!(format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2), hex);
    }
    assert_eq!(COLOUR_HEX, ["#0072B2", "#E69F00", "#009E73"]);
    let r = ROAD_COLOUR;
    assert_eq!(format!("#{:02X}{:02X}{:02X}", r.0, r.1, r.2), ROAD_HEX);
    assert!(r.0 == r.1 && r.1 == r.2, "the road is grey");
    for s in Suspension::ALL {
        assert_eq!(colour(s), COLOURS[s.index()]);
    }
}

// ----- Decimation.

/// A deterministic wiggly series with spikes.
fn series(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut state = seed;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    };
    let xs: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let ys: Vec<f64> = xs
        .iter()
        .map(|x| (7.0 * x).sin() + 0.3 * next() + if next() > 0.49 { 20.0 * next() } else { 0.0 })
        .collect();
    (xs, ys)
}

/// Asserts that `d` is a subsequence of the points of (xs, ys), in order.
fn assert_subsequence(d: &[(f64, f64)], xs: &[f64], ys: &[f64]) {
    let mut j = 0;
    for p in d {
        while j < xs.len() && (xs[j], ys[j]) != *p {
            j += 1;
        }
        assert!(
            j < xs.len(),
            "decimated point {p:?} is an input point, in order"
        );
        j += 1;
    }
}

/// The column of x among `cols` equal bins of `range`, brute force.
fn column_of(x: f64, range: (f64, f64), cols: usize) -> usize {
    (((x - range.0) / (range.1 - range.0) * cols as f64).floor() as usize).min(cols - 1)
}

#[test]
fn decimate_keeps_each_columns_envelope_first_and_last_exactly() {
    for (n, cols, seed) in [
        (5001, 700, 1),
        (10_000, 37, 2),
        (5001, 1, 3),
        (60_001, 1250, 4),
        (1000, 0, 5),
        (2001, 500, 6),
    ] {
        let (xs, ys) = series(n, seed);
        let range = (xs[0], xs[n - 1]);
        let d = decimate(&xs, &ys, range, cols);
        let c = cols.max(1);
        assert!(n > PASS_THROUGH_PER_COLUMN * c, "the case decimates");
        assert_subsequence(&d, &xs, &ys);
        assert!(d.len() <= 4 * c, "{} points for {c} columns", d.len());
        assert!(d.len() < n, "decimation drops points (n={n}, cols={cols})");
        assert_eq!(d.first(), Some(&(xs[0], ys[0])));
        assert_eq!(d.last(), Some(&(xs[n - 1], ys[n - 1])));
        // Per column, brute force: its first and last points are kept, and the kept points span
        // exactly its y interval (so the drawn line covers the same pixels).
        for b in 0..c {
            let col: Vec<(f64, f64)> = (0..n)
                .filter(|&i| column_of(xs[i], range, c) == b)
                .map(|i| (xs[i], ys[i]))
                .collect();
            let kept: Vec<(f64, f64)> = d
                .iter()
                .copied()
                .filter(|p| column_of(p.0, range, c) == b)
                .collect();
            let (Some(first), Some(last)) = (col.first(), col.last()) else {
                assert!(kept.is_empty(), "nothing kept in empty column {b}");
                continue;
            };
            assert!(kept.len() <= 4, "column {b} keeps {} points", kept.len());
            assert_eq!(
                kept.first(),
                Some(first),
                "column {b} keeps its first point"
            );
            assert_eq!(kept.last(), Some(last), "column {b} keeps its last point");
            let lo = |v: &[(f64, f64)]| v.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let hi = |v: &[(f64, f64)]| v.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(lo(&kept), lo(&col), "column {b} keeps its minimum");
            assert_eq!(hi(&kept), hi(&col), "column {b} keeps its maximum");
        }
    }
}

#[test]
fn decimate_passes_a_series_of_few_points_per_column_through() {
    for (n, cols) in [(100, 500), (2000, 500), (2, 1), (4, 1), (1, 1)] {
        let (xs, ys) = series(n, 7);
        let d = decimate(&xs, &ys, (xs[0], xs[n - 1]), cols);
        let all: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
        assert_eq!(d, all, "n={n}, cols={cols}: drawn whole");
    }
    // One point more than the threshold decimates: at most four per column.
    let (xs, ys) = series(4 * 50 + 1, 8);
    let d = decimate(&xs, &ys, (xs[0], xs[200]), 50);
    assert!(d.len() <= 200);
    assert_subsequence(&d, &xs, &ys);
}

#[test]
fn decimate_skips_non_finite_and_out_of_range_points() {
    let xs = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN];
    let ys = [1.0, f64::INFINITY, -2.0, f64::NAN, 7.0, 3.0, 100.0];
    let d = decimate(&xs, &ys, (0.5, 4.5), 100);
    assert_eq!(d, vec![(2.0, -2.0), (4.0, 7.0)]);
    // Decimating too: NaN and infinite samples never come through, the finite extremes do.
    let (xs, mut ys) = series(5001, 9);
    for i in (0..5001).step_by(7) {
        ys[i] = if i % 2 == 0 { f64::NAN } else { f64::INFINITY };
    }
    let d = decimate(&xs, &ys, (0.0, 50.0), 100);
    assert!(d.iter().all(|p| p.0.is_finite() && p.1.is_finite()));
    let finite = || ys.iter().copied().filter(|y| y.is_finite());
    let max = finite().fold(f64::NEG_INFINITY, f64::max);
    let min = finite().fold(f64::INFINITY, f64::min);
    assert!(d.iter().any(|p| p.1 == max) && d.iter().any(|p| p.1 == min));
}

#[test]
fn decimate_survives_hostile_input() {
    let (xs, ys) = series(3000, 10);
    let range = (xs[0], xs[2999]);
    assert!(decimate(&[], &[], (0.0, 1.0), 10).is_empty());
    assert!(decimate(&xs, &ys, (f64::NAN, 1.0), 10).is_empty());
    assert!(decimate(&xs, &ys, (0.0, f64::INFINITY), 10).is_empty());
    assert_eq!(decimate(&[0.5], &[2.0], (0.0, 1.0), 10), vec![(0.5, 2.0)]);
    assert!(decimate(&[f64::NAN; 50], &[1.0; 50], (0.0, 1.0), 3).is_empty());
    assert!(decimate(&xs, &[f64::NAN; 3000], range, 3).is_empty());
    // Reversed range and mismatched lengths are fine.
    let short = [0.0, 1.0, 2.0, f64::NAN];
    assert_eq!(
        decimate(&short, &ys[..2], (4.5, -0.5), 10),
        vec![(0.0, ys[0]), (1.0, ys[1])]
    );
    // Zero columns count as one; a zero-width range puts every point in one column.
    for d in [
        decimate(&xs, &ys, range, 0),
        decimate(&[3.0; 3000], &ys, (3.0, 3.0), 100),
    ] {
        assert!(d.len() <= 4 && d.len() >= 2, "{} points", d.len());
        let max = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(d.iter().any(|p| p.1 == max));
        assert_eq!(d.first().map(|p| p.1), Some(ys[0]));
        assert_eq!(d.last().map(|p| p.1), Some(ys[2999]));
    }
    // A range too wide for f64 arithmetic, and extreme values: no panic, the ends are kept.
    let wide: Vec<f64> = (0..3000).map(|i| -1e308 + i as f64 * 5e304).collect();
    let d = decimate(&wide, &ys, (-f64::MAX, f64::MAX), 5);
    assert_eq!(d.first(), Some(&(wide[0], ys[0])));
    assert_eq!(d.last(), Some(&(wide[2999], ys[2999])));
    let huge: Vec<f64> = ys.iter().map(|y| y * 1e300).collect();
    let d = decimate(&xs, &huge, range, 10);
    assert!(d
        .iter()
        .any(|p| p.1 == huge.iter().copied().fold(f64::MIN, f64::max)));
    // Unsorted x: still a subsequence, and the global extremes survive.
    let shuffled: Vec<f64> = (0..3000).map(|i| xs[(i * 1237) % 3000]).collect();
    let d = decimate(&shuffled, &ys, range, 20);
    assert_subsequence(&d, &shuffled, &ys);
    let max = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = ys.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(d.iter().any(|p| p.1 == max) && d.iter().any(|p| p.1 == min));
}

// ----- Layout.

#[test]
fn axis_mapping_round_trips_for_every_scale() {
    for scale in [Scale::Linear, Scale::Log10, Scale::SymLog { s0: 1.0 }] {
        let range = match scale {
            Scale::Log10 => (0.1, 1000.0),
            _ => (-500.0, 20.0),
        };
        let a = Axis {
            scale,
            range,
            pixels: (400, 20),
        };
        assert!((a.to_pixel(range.0) - 400.0).abs() < 1e-9);
        assert!((a.to_pixel(range.1) - 20.0).abs() < 1e-9);
        for v in [range.0, 1.0, 3.0, range.1] {
            let back = a.from_pixel(a.to_pixel(v));
            assert!(
                (back - v).abs() <= 1e-9 * v.abs().max(1.0),
                "{scale:?}: {v} → {back}"
            );
        }
    }
    // Symmetric log: asinh(x), so ±x are mirror images about 0.
    let a = Axis {
        scale: Scale::SymLog { s0: 1.0 },
        range: (-100.0, 100.0),
        pixels: (0, 200),
    };
    assert!((a.to_pixel(0.0) - 100.0).abs() < 1e-9);
    assert!((a.to_pixel(10.0) - 100.0 - (100.0 - a.to_pixel(-10.0))).abs() < 1e-9);
    assert!((a.to_pixel(100.0_f64.sinh().asinh()) - 200.0).abs() < 1e-9);
}

// ----- Pole-zero map.

/// 5-point polylines: our × markers. Returns (stroke, centre).
fn crosses(svg: &str) -> Vec<(String, (f64, f64))> {
    elements(svg, "polyline")
        .into_iter()
        .filter_map(|p| {
            let pts = points(&p);
            (pts.len() == 5
                && pts[0].0 < pts[1].0
                && pts[2] == ((pts[0].0 + pts[1].0) / 2.0, (pts[0].1 + pts[1].1) / 2.0))
                .then(|| (p["stroke"].to_uppercase(), pts[2]))
        })
        .collect()
}

#[test]
fn pole_zero_map_has_one_marker_per_pole_and_zero() {
    let a = paper();
    for o in Output::PAPER {
        let (svg, layout) = svg_with(900, 560, |area| {
            draw_pole_zero(area, &a, o, &Style::default(), PzView::SymLog)
        });
        let xs = crosses(&svg);
        let n_poles: usize = a.suspensions.iter().map(|s| s.pole_zero.poles.len()).sum();
        assert_eq!(xs.len(), n_poles, "{o:?}: one × per pole");
        for s in &a.suspensions {
            let hex = COLOUR_HEX[s.which.index()];
            let mine: Vec<_> = xs.iter().filter(|(c, _)| c == hex).collect();
            assert_eq!(
                mine.len(),
                s.pole_zero.poles.len(),
                "{:?} × in its colour",
                s.which
            );
            // Each pole's × is centred on its own mapped position (within a pixel of rounding).
            for p in &s.pole_zero.poles {
                let (px, py) = layout.to_pixel(p.re, p.im);
                assert!(
                    mine.iter()
                        .any(|(_, c)| (c.0 - px).abs() <= 1.0 && (c.1 - py).abs() <= 1.0),
                    "{:?} pole {} {} at ({px}, {py})",
                    s.which,
                    p.re,
                    p.im
                );
            }
            let circles: Vec<Attrs> = elements(&svg, "circle")
                .into_iter()
                .filter(|c| is(c, "stroke", hex))
                .collect();
            let zeros = s.pole_zero.zeros_of(o);
            assert_eq!(
                circles.len(),
                zeros.len(),
                "{:?} {o:?}: one ○ per zero",
                s.which
            );
            let faint = circles.iter().filter(|c| opacity(c) < 1.0).count();
            assert_eq!(
                faint,
                zeros.iter().filter(|z| z.cancels_pole).count(),
                "cancelling zeros are faint"
            );
        }
    }
}

#[test]
fn right_half_plane_is_shaded_right_of_the_imaginary_axis() {
    let a = paper();
    for view in [
        PzView::SymLog,
        PzView::Linear {
            re: (-80.0, 20.0),
            im: (-60.0, 60.0),
        },
    ] {
        let (svg, layout) = svg_with(800, 500, |area| {
            draw_pole_zero(area, &a, Output::BodyDisp, &Style::default(), view)
        });
        let rhp_hex = format!(
            "#{:02X}{:02X}{:02X}",
            RHP_COLOUR.0, RHP_COLOUR.1, RHP_COLOUR.2
        );
        let shades: Vec<Attrs> = elements(&svg, "rect")
            .into_iter()
            .filter(|r| is(r, "fill", &rhp_hex))
            .collect();
        assert_eq!(shades.len(), 1, "{view:?}: one RHP rectangle");
        let r = &shades[0];
        assert!((opacity(r) - RHP_ALPHA).abs() < 1e-6);
        // The imaginary axis: the vertical 2-point polyline at Re = 0.
        let x0 = layout.x.to_pixel(0.0);
        let (l, t, rt, b) = layout.plot;
        let axis: Vec<Vec<(f64, f64)>> = elements(&svg, "polyline")
            .iter()
            .map(points)
            .filter(|p| p.len() == 2 && p[0].0 == p[1].0 && (p[0].0 - x0).abs() <= 0.5)
            .filter(|p| (p[0].1 - p[1].1).abs() >= (b - t) as f64)
            .collect();
        assert_eq!(axis.len(), 1, "{view:?}: the imaginary axis spans the plot");
        let axis_x = axis[0][0].0;
        let (rx, rw) = (num(r, "x"), num(r, "width"));
        assert_eq!(rx, axis_x, "the shading starts at the imaginary axis");
        assert!(rw > 0.0 && rx + rw <= rt as f64 && rx > l as f64);
        assert_eq!(num(r, "y"), t as f64);
        assert_eq!(num(r, "y") + num(r, "height"), b as f64);
    }
}

#[test]
fn linear_view_counts_what_it_leaves_out() {
    let a = paper();
    let view = PzView::Linear {
        re: (10.0, -40.0),
        im: (60.0, -60.0),
    }; // reversed on purpose
    let (svg, layout) = svg_with(800, 500, |area| {
        draw_pole_zero(area, &a, Output::BodyDisp, &Style::default(), view)
    });
    assert_eq!(layout.x.range, (-40.0, 10.0));
    let inside = |re: f64, im: f64| (-40.0..=10.0).contains(&re) && (-60.0..=60.0).contains(&im);
    let poles_in: usize = a
        .suspensions
        .iter()
        .flat_map(|s| &s.pole_zero.poles)
        .filter(|p| inside(p.re, p.im))
        .count();
    let all: usize = a
        .suspensions
        .iter()
        .map(|s| s.pole_zero.poles.len() + s.pole_zero.zeros_of(Output::BodyDisp).len())
        .sum();
    let zeros_in: usize = a
        .suspensions
        .iter()
        .flat_map(|s| s.pole_zero.zeros_of(Output::BodyDisp))
        .filter(|z| inside(z.re, z.im))
        .count();
    assert_eq!(crosses(&svg).len(), poles_in);
    let note = format!("{} outside the view", all - poles_in - zeros_in);
    assert!(texts(&svg).contains(&note), "legend says {note:?}");
    let bad = PzView::Linear {
        re: (f64::NAN, 1.0),
        im: (-1.0, 1.0),
    };
    assert!(to_svg(100, 100, |area| draw_pole_zero(
        area,
        &a,
        Output::Travel,
        &Style::default(),
        bad
    )
    .map(|_| ()))
    .is_err());
}

#[test]
fn symlog_ticks_are_labelled_in_real_units() {
    let a = paper();
    let (svg, _) = svg_with(900, 560, |area| {
        draw_pole_zero(
            area,
            &a,
            Output::BodyDisp,
            &Style::default(),
            PzView::SymLog,
        )
    });
    let t = texts(&svg);
    // The LQR zero at −1117 rad/s makes the real axis reach past −1000.
    for label in ["−1000", "0"] {
        assert!(t.iter().any(|s| s == label), "tick {label} in {t:?}");
    }
}

// ----- Time chart.

/// Polylines of a colour with more than 2 points (series, not legend swatches or lines).
fn series_lines(svg: &str, hex: &str) -> Vec<Vec<(f64, f64)>> {
    elements(svg, "polyline")
        .iter()
        .filter(|p| is(p, "stroke", hex))
        .map(points)
        .filter(|p| p.len() > 2)
        .collect()
}

#[test]
fn time_chart_peaks_land_on_the_mapped_peak() {
    let a = paper();
    for o in Output::PAPER {
        let (svg, layout) = svg_with(900, 420, |area| {
            draw_time(area, &a, o, &Style::default(), None)
        });
        for s in &a.suspensions {
            let lines = series_lines(&svg, COLOUR_HEX[s.which.index()]);
            assert_eq!(lines.len(), 1, "{o:?} {:?}: one line", s.which);
            let top = lines[0].iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let bottom = lines[0]
                .iter()
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            let y = s.trace.get(o);
            let max = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let min = y.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(
                (top - layout.y.to_pixel(max)).abs() <= 0.5,
                "{o:?} {:?}: top",
                s.which
            );
            assert!(
                (bottom - layout.y.to_pixel(min)).abs() <= 0.5,
                "{o:?} {:?}: bottom",
                s.which
            );
            // The core's signed peak is one of the two extremes, at its time.
            let m = a.metric(s.which, o);
            let (tp, peak) = (m.peak_time.expect("a peak"), m.peak);
            let (px, py) = layout.to_pixel(tp, peak);
            assert!(
                lines[0]
                    .iter()
                    .any(|p| (p.0 - px).abs() <= 0.5 && (p.1 - py).abs() <= 0.5),
                "{o:?} {:?}: the peak ({tp}, {peak}) is a vertex",
                s.which
            );
        }
        // The road, in grey, peaks at the bump height on its own axis.
        let road = series_lines(&svg, ROAD_HEX);
        assert_eq!(road.len(), 1);
        let top = road[0].iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let axis = if o == Output::BodyDisp {
            layout.y
        } else {
            layout.y2.expect("road axis")
        };
        assert_eq!(layout.y2.is_some(), o != Output::BodyDisp);
        assert!((top - axis.to_pixel(a.scenario.road.height)).abs() <= 1.0);
    }
}

#[test]
fn time_chart_cursor_and_axes() {
    let a = paper();
    let (svg, layout) = svg_with(800, 400, |area| {
        draw_time(area, &a, Output::BodyDisp, &Style::default(), Some(2.5))
    });
    assert_eq!(layout.x.range, (0.0, a.scenario.duration));
    let cx = layout.x.to_pixel(2.5);
    let (_, t, _, b) = layout.plot;
    let cursor = elements(&svg, "polyline")
        .iter()
        .map(points)
        .filter(|p| {
            p.len() == 2
                && p[0].0 == p[1].0
                && (p[0].0 - cx).abs() <= 0.5
                && p[0].1 == b as f64
                && p[1].1 == t as f64
        })
        .count();
    assert_eq!(cursor, 1, "one cursor line at t = 2.5 s");
    let (mx, _) = layout.from_pixel(cx, 0.0);
    assert!((mx - 2.5).abs() < 1e-9);
    assert!(layout.contains(cx, (t + b) as f64 / 2.0));
    assert!(!layout.contains(0.0, 0.0));
    let tx = texts(&svg);
    assert!(tx.iter().any(|s| s == "Body displacement (m)"));
    assert!(tx.iter().any(|s| s == "Time (s)"));
    // Outside the window: no cursor.
    let (svg, _) = svg_with(800, 400, |area| {
        draw_time(area, &a, Output::BodyDisp, &Style::default(), Some(99.0))
    });
    let full_height = elements(&svg, "polyline")
        .iter()
        .map(points)
        .filter(|p| p.len() == 2 && p[0].0 == p[1].0 && p[0].1 == b as f64 && p[1].1 == t as f64)
        .count();
    assert_eq!(full_height, 0);
}

#[test]
fn a_diverging_suspension_does_not_take_over_the_axes() {
    let mut a = paper();
    let o = Output::BodyDisp;
    let pid = Suspension::Pid.index();
    // Exponential growth to ~1e200, then infinity and NaN.
    let t = a.t.clone();
    let y = &mut std::sync::Arc::make_mut(&mut a.suspensions[pid].trace).signals[o.index()];
    for (v, t) in y.iter_mut().zip(t.iter()) {
        *v = (92.0 * t).exp() * 1e-3;
    }
    let n = y.len();
    y[n - 2] = f64::INFINITY;
    y[n - 1] = f64::NAN;
    let (svg, layout) = svg_with(800, 400, |area| {
        draw_time(area, &a, o, &Style::default(), None)
    });
    // Range: the others and the road, padded by 5 %.
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in [Suspension::Passive, Suspension::Lqr] {
        for v in a.get(s).trace.get(o) {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    for v in a.road.iter() {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let span = hi - lo;
    let (ylo, yhi) = layout.y.range;
    assert!(ylo <= lo && yhi >= hi);
    assert!(
        yhi - ylo <= 1.2 * span,
        "range {ylo}…{yhi} set by the stable ones ({lo}…{hi})"
    );
    assert!(texts(&svg).iter().any(|s| s.contains("diverges")));
    // Every pixel drawn is finite and the divergent line stays on the frame.
    let (_, top, _, bottom) = layout.plot;
    for line in series_lines(&svg, COLOUR_HEX[pid]) {
        for p in line {
            assert!(p.1 >= top as f64 && p.1 <= bottom as f64);
        }
    }
}

// ----- Line chart.

#[test]
fn log_log_chart_skips_non_positive_values_and_maps_exactly() {
    // y = x² on log–log axes is a straight line; zeros and negatives must be skipped.
    let pts: Vec<(f64, f64)> = (-20..=400)
        .map(|i| {
            let x = i as f64 * 0.05;
            (x, if i % 37 == 0 { -1.0 } else { x * x })
        })
        .collect();
    let chart = LineChart {
        title: "Transmissibility".into(),
        x_label: "Frequency (Hz)".into(),
        y_label: "|H|".into(),
        x_log: true,
        y_log: true,
        series: vec![Series {
            label: "y = x²".into(),
            colour: COLOURS[0],
            points: pts,
            dashed: false,
        }],
        vlines: vec![(1.0, "f*".into()), (-3.0, "never".into())],
        hline: Some(0.0),
        cursor: Some(2.0),
    };
    let (svg, layout) = svg_with(700, 400, |area| draw_lines(area, &chart, &Style::default()));
    assert_eq!(layout.x.scale, Scale::Log10);
    assert!((layout.x.range.0 - 0.05).abs() < 1e-12 && (layout.x.range.1 - 20.0).abs() < 1e-12);
    let lines = series_lines(&svg, COLOUR_HEX[0]);
    assert!(lines.len() >= 2, "the line breaks at skipped points");
    for line in &lines {
        for &(px, py) in line {
            let (x, _) = layout.from_pixel(px, py);
            let expect = layout.y.to_pixel(x * x);
            assert!((py - expect).abs() <= 1.5, "({px}, {py}) lies on y = x²");
        }
    }
    let t = texts(&svg);
    assert!(t.iter().any(|s| s == "f*") && !t.iter().any(|s| s == "never"));
}

#[test]
fn line_chart_ticks_are_few() {
    let chart = LineChart {
        x_label: String::new(),
        y_label: String::new(),
        series: vec![Series {
            label: String::new(),
            colour: COLOURS[2],
            points: (0..1000)
                .map(|i| (i as f64 * 0.137, (i as f64 * 0.01).sin() * 3e6))
                .collect(),
            dashed: true,
        }],
        ..LineChart::default()
    };
    let (svg, _) = svg_with(700, 400, |area| draw_lines(area, &chart, &Style::default()));
    let t: Vec<String> = texts(&svg).into_iter().filter(|s| !s.is_empty()).collect();
    assert!(t.len() <= 12, "at most 6 labels per axis: {t:?}");
    assert!(t.len() >= 6, "both axes labelled: {t:?}");
    // Dashed: many short segments.
    assert!(
        elements(&svg, "polyline")
            .iter()
            .filter(|p| is(p, "stroke", COLOUR_HEX[2]))
            .count()
            > 20
    );
}

// ----- Quarter car.

/// The y of the body block (a rect filled in the suspension's colour).
fn body_top(svg: &str, which: Suspension) -> f64 {
    let rects: Vec<Attrs> = elements(svg, "rect")
        .into_iter()
        .filter(|r| is(r, "fill", COLOUR_HEX[which.index()]))
        .collect();
    assert_eq!(rects.len(), 1, "one body block for {which:?}");
    num(&rects[0], "y")
}

#[test]
fn quarter_car_body_moves_by_exaggerated_displacement() {
    let frame = |zs: f64| {
        Suspension::ALL
            .map(|s| {
                (
                    s,
                    CarFrame {
                        zs,
                        zus: 0.01,
                        zr: 0.02,
                        force: 300.0,
                        force_scale: 1000.0,
                    },
                )
            })
            .to_vec()
    };
    let ex = 2.5;
    let (zs_a, zs_b) = (0.0, 0.08);
    let (svg_a, la) = svg_with(600, 320, |area| {
        draw_quarter_car(area, &frame(zs_a), &Style::default(), ex)
    });
    let (svg_b, lb) = svg_with(600, 320, |area| {
        draw_quarter_car(area, &frame(zs_b), &Style::default(), ex)
    });
    assert_eq!(la, lb, "the layout does not depend on the motion");
    let expect = la.y.to_pixel(0.0) - la.y.to_pixel(ex * (zs_b - zs_a));
    assert!(expect > 20.0, "0.08 m is visible: {expect} px");
    for s in Suspension::ALL {
        let moved = body_top(&svg_a, s) - body_top(&svg_b, s);
        assert!(
            (moved - expect).abs() <= 1.0,
            "{s:?}: moved {moved} px, expected {expect}"
        );
    }
    let t = texts(&svg_a);
    for s in Suspension::ALL {
        assert!(t.iter().any(|x| x == s.label()));
    }
    // Passive has no actuator: arrows (3-point polylines) only in the PID and LQR colours.
    let heads = |hex: &str| {
        elements(&svg_a, "polyline")
            .iter()
            .filter(|p| is(p, "stroke", hex) && points(p).len() == 3)
            .count()
    };
    assert_eq!(heads(COLOUR_HEX[0]), 0);
    assert_eq!(heads(COLOUR_HEX[1]), 1);
    assert_eq!(heads(COLOUR_HEX[2]), 1);
    // Few primitives.
    let primitives = ["polyline", "rect", "circle", "line", "text"]
        .iter()
        .map(|tag| elements(&svg_a, tag).len())
        .sum::<usize>();
    assert!(primitives <= 60, "{primitives} primitives");
}

// ----- Robustness.

fn zeroed(mut a: Analysis) -> Analysis {
    for s in &mut a.suspensions {
        for sig in std::sync::Arc::make_mut(&mut s.trace).signals.iter_mut() {
            sig.iter_mut().for_each(|v| *v = 0.0);
        }
    }
    a.road = std::sync::Arc::new(vec![0.0; a.road.len()].into());
    a
}

#[test]
fn every_chart_survives_tiny_areas_and_flat_data() {
    let a = paper();
    let z = zeroed(a.clone());
    let frames: Vec<(Suspension, CarFrame)> = Suspension::ALL
        .map(|s| {
            (
                s,
                CarFrame {
                    zs: f64::NAN,
                    zus: 1e300,
                    zr: f64::NEG_INFINITY,
                    force: f64::INFINITY,
                    force_scale: 0.0,
                },
            )
        })
        .to_vec();
    let empty = LineChart::default();
    let styles = [
        Style::default(),
        Style {
            scale: 2.0,
            font_px: 14.0,
            dark: true,
            legend: true,
        },
        Style {
            scale: f64::NAN,
            font_px: -3.0,
            dark: false,
            legend: false,
        },
    ];
    for (w, h) in [
        (0, 0),
        (1, 1),
        (0, 300),
        (12, 12),
        (40, 30),
        (120, 90),
        (640, 360),
    ] {
        for style in &styles {
            for data in [&a, &z] {
                for o in Output::ALL {
                    to_svg(w, h, |area| {
                        draw_time(area, data, o, style, Some(f64::NAN)).map(|_| ())
                    })
                    .expect("time");
                }
                for o in Output::PAPER {
                    to_svg(w, h, |area| {
                        draw_pole_zero(area, data, o, style, PzView::SymLog).map(|_| ())
                    })
                    .expect("pz");
                }
            }
            to_svg(w, h, |area| draw_lines(area, &empty, style).map(|_| ())).expect("lines");
            to_svg(w, h, |area| {
                draw_quarter_car(area, &frames, style, f64::INFINITY).map(|_| ())
            })
            .expect("car");
            to_svg(w, h, |area| {
                draw_quarter_car(area, &[], style, 1.0).map(|_| ())
            })
            .expect("no cars");
        }
    }
    // An all-zero trace gives a finite, non-degenerate y range that contains 0.
    let (_, layout) = svg_with(640, 360, |area| {
        draw_time(area, &z, Output::BodyAccel, &Style::default(), None)
    });
    let (lo, hi) = layout.y.range;
    assert!(lo.is_finite() && hi.is_finite() && lo < 0.0 && hi > 0.0);
}

#[test]
fn an_empty_analysis_draws_empty_axes() {
    let mut a = paper();
    a.t = Vec::new().into();
    a.road = std::sync::Arc::new(Vec::new().into());
    for s in &mut a.suspensions {
        s.trace = Default::default();
        s.pole_zero.poles.clear();
        s.pole_zero.zeros.clear();
    }
    to_svg(500, 300, |area| {
        draw_time(area, &a, Output::Travel, &Style::default(), Some(0.0)).map(|_| ())
    })
    .expect("time");
    let (svg, _) = svg_with(500, 300, |area| {
        draw_pole_zero(area, &a, Output::Travel, &Style::default(), PzView::SymLog)
    });
    assert!(crosses(&svg).is_empty());
}

#[test]
fn linear_ticks_are_round_numbers_over_the_range() {
    // x spans exactly 0…10 (no padding): steps of 2. y spans 0…1, padded 5 % to −0.05…1.05: steps of 0.2.
    let chart = LineChart {
        series: vec![Series {
            label: String::new(),
            colour: COLOURS[1],
            points: (0..=100)
                .map(|i| (i as f64 * 0.1, (i as f64 * 0.01).powi(2)))
                .collect(),
            dashed: false,
        }],
        ..LineChart::default()
    };
    let (svg, layout) = svg_with(700, 400, |area| draw_lines(area, &chart, &Style::default()));
    assert_eq!(layout.x.range, (0.0, 10.0));
    assert!((layout.y.range.0 + 0.05).abs() < 1e-12 && (layout.y.range.1 - 1.05).abs() < 1e-12);
    let mut t: Vec<String> = texts(&svg).into_iter().filter(|s| !s.is_empty()).collect();
    t.sort();
    let mut expect: Vec<String> = [
        "0", "2", "4", "6", "8", "10", "0", "0.2", "0.4", "0.6", "0.8", "1.0",
    ]
    .map(String::from)
    .to_vec();
    expect.sort();
    assert_eq!(t, expect);
}
