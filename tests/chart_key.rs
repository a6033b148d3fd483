//! The charts' keys ([`sprung::present::chart_key`]): the page redraws a chart only when its key
//! changes, so a key must change with every input its chart draws and, to save the draw, stay the same
//! when only other things change.

use sprung::core::poles::Stability;
use sprung::present::chart_key::{pole_chart, time_chart, Fingerprint};
use sprung::present::charts::PzView;
use sprung::{Analysis, Output, Scenario, Suspension};
use std::sync::Arc;

const TIME_OUTPUTS: [Output; 3] = Output::PAPER;

fn paper() -> Analysis {
    Analysis::run(&Scenario::default()).unwrap()
}

fn keys(a: &Analysis) -> ([u64; 3], u64) {
    (
        TIME_OUTPUTS.map(|o| time_chart(a, o).finish()),
        pole_chart(a, Output::Travel, PzView::SymLog).finish(),
    )
}

#[test]
fn equal_data_gives_equal_keys_and_outputs_differ() {
    let a = paper();
    assert_eq!(keys(&a), keys(&a.clone()));
    let (t, _) = keys(&a);
    assert!(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], "{t:?}");
    let outputs: Vec<u64> = Output::ALL
        .iter()
        .map(|&o| pole_chart(&a, o, PzView::SymLog).finish())
        .collect();
    // The zeros differ by output (the poles do not).
    for (i, k) in outputs.iter().enumerate() {
        assert!(!outputs[..i].contains(k), "pole keys by output {outputs:?}");
    }
    let linear = PzView::Linear {
        re: (-60.0, 5.0),
        im: (-60.0, 60.0),
    };
    assert_ne!(pole_chart(&a, Output::Travel, linear).finish(), keys(&a).1);
}

#[test]
fn one_sample_of_one_trace_changes_only_its_chart() {
    let a = paper();
    let (t0, p0) = keys(&a);
    for (k, o) in TIME_OUTPUTS.into_iter().enumerate() {
        for which in Suspension::ALL {
            let mut b = a.clone();
            let s = &mut b.suspensions[which.index()];
            let n = s.trace.signals[o.index()].len();
            Arc::make_mut(&mut s.trace).signals[o.index()][n / 2] += 1e-12;
            let (t1, p1) = keys(&b);
            for j in 0..3 {
                assert_eq!(t1[j] != t0[j], j == k, "{which:?} {o:?}: chart {j}");
            }
            assert_eq!(p1, p0, "the pole-zero map draws no trace");
        }
    }
    // A NaN sample changes the key, and two equal NaN traces share it.
    let mut b = a.clone();
    Arc::make_mut(&mut b.suspensions[2].trace).signals[Output::Travel.index()][10] = f64::NAN;
    assert_ne!(keys(&b).0[0], t0[0]);
    assert_eq!(keys(&b), keys(&b.clone()));
}

#[test]
fn road_time_poles_and_stability_change_the_charts_that_draw_them() {
    let a = paper();
    let (t0, p0) = keys(&a);
    let mut b = a.clone();
    let mut road = b.road.to_vec();
    road[100] += 1e-9;
    b.road = Arc::new(road.into());
    let (t1, p1) = keys(&b);
    assert!(
        t1.iter().zip(&t0).all(|(x, y)| x != y),
        "every time chart draws the road"
    );
    assert_eq!(p1, p0);

    let mut b = a.clone();
    let mut t = b.t.to_vec();
    t.push(t.last().unwrap() + 0.001);
    b.t = t.into();
    assert!(keys(&b).0.iter().zip(&t0).all(|(x, y)| x != y));

    let mut b = a.clone();
    b.suspensions[1].pole_zero.poles[0].re += 1e-9;
    let (t1, p1) = keys(&b);
    assert_eq!(t1, t0, "the time charts draw no pole");
    assert_ne!(p1, p0);

    // Stability decides the time charts' y range and the pole map's legend.
    let mut b = a.clone();
    let s = &mut b.suspensions[2].pole_zero.stability;
    *s = if *s == Stability::Unstable {
        Stability::Stable
    } else {
        Stability::Unstable
    };
    let (t1, p1) = keys(&b);
    assert!(t1.iter().zip(&t0).all(|(x, y)| x != y));
    assert_ne!(p1, p0);
}

#[test]
fn a_figures_only_setting_keeps_every_chart_and_a_road_setting_keeps_the_pole_map() {
    let s = Scenario::default();
    let a = paper();
    let band = Analysis::run(&s.with_number("settling_band", 0.05).unwrap()).unwrap();
    assert_eq!(
        keys(&band),
        keys(&a),
        "the settling band changes figures only"
    );
    let road = Analysis::run(&s.with_number("road.height", 0.05).unwrap()).unwrap();
    let (t1, p1) = keys(&road);
    assert!(t1.iter().zip(&keys(&a).0).all(|(x, y)| x != y));
    assert_eq!(p1, keys(&a).1, "the road does not move a pole");
    let mass = Analysis::run(&s.with_number("vehicle.sprung_mass", 300.0).unwrap()).unwrap();
    assert_ne!(keys(&mass).1, keys(&a).1);
}

#[test]
fn the_canvas_size_and_scale_are_part_of_the_key() {
    let a = paper();
    let key = |w, h, scale| time_chart(&a, Output::Travel).size(w, h, scale).finish();
    let k = key(640, 300, 1.0);
    assert_eq!(k, key(640, 300, 1.0));
    assert_ne!(k, key(641, 300, 1.0));
    assert_ne!(k, key(640, 301, 1.0));
    assert_ne!(k, key(300, 640, 1.0));
    assert_ne!(k, key(640, 300, 2.0));
    // Text: the length counts, so a shorter text is not a prefix of a longer one's key.
    let t = |s: &str| Fingerprint::default().text(s).finish();
    assert_ne!(t("abc"), t("abc\0"));
    assert_ne!(t("<td>1</td>"), t("<td>2</td>"));
    assert_eq!(t("<td>1</td>"), t("<td>1</td>"));
}
