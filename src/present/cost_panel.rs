//! The "Cost on a random road" panel: the cost J that the LQR minimises, for the passive car, the
//! current PID, the tuned PID (when a tuning of this scenario exists) and the LQR, beside the bound
//! j_bound that no controller can beat, as bars on a log scale with their numbers and efficiencies
//! (j_bound / J ≤ 1), and one sentence saying what the gap means.
//!
//! The bars are inline SVG rectangles (attributes, not inline styles, so the page's CSP holds).

use crate::core::analysis::Analysis;
use crate::core::scenario::Weighting;
use crate::core::Suspension;
use crate::present::format::{html_escape, round_trip, sig};

/// One bar of the panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// `passive`, `pid`, `pid_tuned`, `lqr` or `bound`.
    pub key: &'static str,
    pub label: &'static str,
    /// The cost, or why there is none.
    pub cost: Result<f64, String>,
}

impl Bar {
    /// j_bound / J, at most 1 (up to rounding).
    pub fn efficiency(&self, bound: Option<f64>) -> Option<f64> {
        match (&self.cost, bound) {
            (Ok(j), Some(b)) if *j > 0.0 && b.is_finite() => Some(b / j),
            _ => None,
        }
    }
}

/// The bars of `a`, with the tuned PID's cost `tuned` when a tuning of this scenario exists.
pub fn bars(a: &Analysis, tuned: Option<f64>) -> Vec<Bar> {
    let cost = |s: Suspension| {
        a.get(s)
            .random_road
            .as_ref()
            .map(|f| f.lqr_cost)
            .map_err(|_| "unstable: no stationary cost".to_string())
    };
    vec![
        Bar {
            key: "passive",
            label: "Passive",
            cost: cost(Suspension::Passive),
        },
        Bar {
            key: "pid",
            label: "PID (current)",
            cost: cost(Suspension::Pid),
        },
        Bar {
            key: "pid_tuned",
            label: "PID (tuned)",
            cost: tuned.ok_or_else(|| "not tuned yet: press Tune PID".to_string()),
        },
        Bar {
            key: "lqr",
            label: "LQR",
            cost: cost(Suspension::Lqr),
        },
        Bar {
            key: "bound",
            label: "Bound (full information)",
            cost: a.bound.clone().map_err(|e| e.to_string()),
        },
    ]
}

/// The sentence under the bars.
pub fn gap_text(bars: &[Bar]) -> String {
    let bound = bars
        .iter()
        .find(|b| b.key == "bound")
        .and_then(|b| b.cost.clone().ok());
    let eff = |key: &str| {
        bars.iter()
            .find(|b| b.key == key)
            .and_then(|b| b.efficiency(bound))
    };
    let pct = |e: f64| format!("{:.1} %", 100.0 * e);
    let mut parts = Vec::new();
    if let Some(e) = eff("lqr") {
        parts.push(format!("the LQR reaches {} of the bound", pct(e)));
    }
    if let Some(e) = eff("pid_tuned") {
        parts.push(format!("the tuned PID {}", pct(e)));
    }
    if let Some(e) = eff("pid") {
        parts.push(format!("the current PID {}", pct(e)));
    } else {
        parts.push("the current PID has no cost (it is not stable)".to_string());
    }
    format!(
        "The bound is the least cost any controller can reach when it measures the whole car and the road \
         filter's state; {}. A gap is what better measurements or a better structure could still win — \
         “LQR beats PID” depends on the tuning.",
        parts.join(", ")
    )
}

/// The panel's markup for `a`.
pub fn panel(a: &Analysis, tuned: Option<f64>) -> String {
    let bars = bars(a, tuned);
    let bound = bars
        .iter()
        .find(|b| b.key == "bound")
        .and_then(|b| b.cost.clone().ok());
    // A log scale from a decade below the smallest cost to the largest.
    let finite: Vec<f64> = bars
        .iter()
        .filter_map(|b| b.cost.clone().ok())
        .filter(|j| *j > 0.0 && j.is_finite())
        .collect();
    let hi = finite.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let lo = finite.iter().cloned().fold(f64::INFINITY, f64::min);
    let (l0, l1) = (libm::log10(lo) - 1.0, libm::log10(hi));
    let width = |j: f64| {
        if l1 > l0 {
            (100.0 * (libm::log10(j) - l0) / (l1 - l0)).clamp(1.0, 100.0)
        } else {
            100.0
        }
    };
    let weighting = match a.scenario.lqr.weighting {
        Weighting::State => "the LQR's state weights q, r",
        Weighting::Output => "the LQR's output limits",
    };
    let mut h = format!(
        "<h2>Cost on a random road — class {} at {} km/h, J in {weighting} (log scale)</h2><table class=\"cost-bars\"><tbody>",
        a.scenario.road.class.key(),
        sig(a.scenario.road.speed_kmh, 3)
    );
    for b in &bars {
        let (bar, value, eff) = match &b.cost {
            Ok(j) => (
                format!(
                    "<svg class=\"bar\" viewBox=\"0 0 100 10\" preserveAspectRatio=\"none\" aria-hidden=\"true\"><rect class=\"bar-{key}\" width=\"{w:.2}\" height=\"10\"/></svg>",
                    key = b.key,
                    w = width(*j)
                ),
                format!("<td class=\"num\" data-value=\"{}\">{}</td>", round_trip(*j), sig(*j, 4)),
                b.efficiency(bound)
                    .map(|e| format!("<td class=\"num\" data-efficiency=\"{}\">{:.1} %</td>", round_trip(e), 100.0 * e))
                    .unwrap_or_else(|| "<td></td>".into()),
            ),
            Err(why) => (
                String::new(),
                format!("<td class=\"na\" colspan=\"2\">{}</td>", html_escape(why)),
                String::new(),
            ),
        };
        h.push_str(&format!(
            "<tr data-controller=\"{}\"{}><th scope=\"row\">{}</th><td class=\"bar-cell\">{bar}</td>{value}{eff}</tr>",
            b.key,
            if b.cost.is_err() { " class=\"unstable\"" } else { "" },
            b.label
        ));
    }
    h.push_str("</tbody></table>");
    h.push_str(&format!(
        "<p class=\"cost-note\">{}</p>",
        html_escape(&gap_text(&bars))
    ));
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    #[test]
    fn the_bars_carry_the_analysis_costs_and_the_bound_is_least() {
        let a = Analysis::run(&Scenario::default()).unwrap();
        let bars = bars(&a, None);
        let bound = a.bound.clone().unwrap();
        let lqr = a
            .get(Suspension::Lqr)
            .random_road
            .as_ref()
            .unwrap()
            .lqr_cost;
        assert_eq!(bars[3].cost, Ok(lqr));
        assert_eq!(bars[4].cost, Ok(bound));
        let e = bars[3].efficiency(Some(bound)).unwrap();
        assert!(e > 0.0 && e <= 1.0, "{e}");
        // The paper's PID is unstable: no cost, no efficiency, and the text says so.
        assert!(bars[1].cost.is_err());
        assert!(gap_text(&bars).contains("not stable"));
        let h = panel(&a, Some(lqr * 0.97));
        assert!(
            h.contains("data-controller=\"pid\" class=\"unstable\""),
            "{h}"
        );
        assert!(h.contains(&format!("data-value=\"{}\"", round_trip(lqr))));
        assert!(!h.contains("style="), "inline styles break the CSP");
    }
}
