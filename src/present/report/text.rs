//! The report as aligned text for a terminal (`sprung report`).

use std::fmt::Write as _;

use super::*;

impl Report {
    /// The report as aligned text for a terminal.
    pub fn to_text(&self) -> String {
        let mut o = String::new();
        let _ = writeln!(o, "Sprung — our figures beside Karahan's Tables 3–11");
        let _ = writeln!(
            o,
            "Times are absolute (s); rise = first reach of 90 % of the response's scale; peak = signed extreme; \
             \"—\" = undefined; \"unsettled\" = not settled within the window."
        );
        for sc in &self.scenarios {
            write_scenario(&mut o, sc);
        }
        write_differences(&mut o, self);
        o.lines()
            .map(str::trim_end)
            .fold(String::new(), |mut acc, l| {
                acc.push_str(l);
                acc.push('\n');
                acc
            })
    }
}

/// `x` to at most 6 significant digits, trailing zeros dropped.
pub(super) fn short(x: f64) -> String {
    let v = crate::numeric::decimal::parse(&sig(x, 6)).unwrap_or(x);
    format!("{v}")
}

pub(super) fn opt_time(t: Option<f64>) -> String {
    t.map_or("—".into(), |t| format!("{t:.3}"))
}

pub(super) fn settle_cell(f: &OurFigures) -> String {
    if f.not_settled {
        "unsettled".into()
    } else {
        opt_time(f.settling_time)
    }
}

pub(super) fn name(s: Option<Suspension>) -> &'static str {
    match s {
        Some(Suspension::Passive) => "passive",
        Some(Suspension::Pid) => "PID",
        Some(Suspension::Lqr) => "LQR",
        None => "—",
    }
}

pub(super) fn yes_no(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "agree",
        Some(false) => "DIFFER",
        None => "—",
    }
}

pub(super) fn write_scenario(o: &mut String, sc: &ScenarioReport) {
    let _ = writeln!(o);
    let _ = writeln!(o, "{}", "=".repeat(100));
    let _ = writeln!(o, "{} [{}]", sc.title, sc.key);
    let _ = writeln!(
        o,
        "sprung mass error {}{} %, road noise {}, settling band {} %, window 0–{} s at dt = {} s, bump at {} s",
        if sc.sprung_mass_error > 0.0 { "+" } else { "" },
        short(sc.sprung_mass_error * 100.0),
        if sc.noise { "on" } else { "off" },
        short(sc.settling_band * 100.0),
        sc.duration,
        sc.dt,
        sc.start
    );
    for t in &sc.tables {
        let _ = writeln!(o);
        let table = t.table.map_or(String::new(), |n| format!("Table {n} — "));
        let _ = writeln!(o, "{table}{} ({})", t.output.label(), t.unit);
        let _ = writeln!(
            o,
            "{:<12}  {:^19}   {:^34}   {:^19}",
            "",
            "rise time (s)",
            format!("peak ({})", t.unit),
            "settling time (s)"
        );
        let _ = writeln!(
            o,
            "{:<12}  {:>9} {:>9}   {:>12} {:>12} {:>8}   {:>9} {:>9}",
            "suspension", "ours", "paper", "ours", "paper", "ratio", "ours", "paper"
        );
        for r in &t.rows {
            let p = r.paper;
            let _ = writeln!(
                o,
                "{:<12}  {:>9} {:>9}   {:>12} {:>12} {:>8}   {:>9} {:>9}",
                if r.stable {
                    r.suspension.label().to_string()
                } else {
                    format!("{} †", r.suspension.label())
                },
                opt_time(r.ours.rise_time),
                p.map_or("—".into(), |p| format!("{}", p.rise_time)),
                sig(r.ours.peak, 4),
                p.map_or("—".into(), |p| format!("{}", p.overshoot)),
                r.peak_ratio.map_or("—".into(), |x| format!("{x:.3}")),
                settle_cell(&r.ours),
                p.map_or("—".into(), |p| format!("{}", p.settling_time)),
            );
        }
        if t.rows.iter().any(|r| !r.stable) {
            let _ = writeln!(
                o,
                "† unstable (a pole on or right of the axis): never named best"
            );
        }
        let pb = t.paper_best;
        let _ = writeln!(
            o,
            "best: |peak| {} (paper {}), rise {} (paper {}), settling {} (paper {})",
            name(t.best.peak),
            name(pb.and_then(|b| b.peak)),
            name(t.best.rise_time),
            name(pb.and_then(|b| b.rise_time)),
            name(t.best.settling_time),
            name(pb.and_then(|b| b.settling_time)),
        );
    }
    let _ = writeln!(o);
    let _ = writeln!(o, "Whole window");
    let _ = writeln!(
        o,
        "{:<12}  {:>14} {:>12} {:>14} {:>10}   stability (least-damped mode)",
        "suspension", "RMS zs'' m/s²", "max|x1| m", "max|tyre| m", "max|Fa| N"
    );
    for s in &sc.suspensions {
        let _ = writeln!(
            o,
            "{:<12}  {:>14} {:>12} {:>14} {:>10}   {}",
            s.suspension.label(),
            sig(s.rms_body_accel, 4),
            sig(s.max_travel, 4),
            sig(s.max_tyre_defl, 4),
            sig(s.max_force, 4),
            s.stability_text
        );
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "Comfort and road holding (ISO 2631-1 Wk-weighted RMS body acceleration aw from the disturbance on)"
    );
    let _ = writeln!(
        o,
        "{:<12}  {:>10}  {:<24} {:>10} {:>10}   {:>15} {:>16}",
        "suspension",
        "aw m/s²",
        "comfort (ISO 2631-1)",
        "VDV",
        "crest",
        "dyn. tyre load",
        "working space m"
    );
    for s in &sc.suspensions {
        let c = &s.comfort;
        let _ = writeln!(
            o,
            "{:<12}  {:>10}  {:<24} {:>10} {:>10}   {:>15} {:>16}",
            s.suspension.label(),
            sig(c.weighted_rms_accel, 4),
            c.label.text(),
            sig(c.vdv, 4),
            sig(c.crest_factor, 3),
            sig(c.dynamic_tyre_load, 4),
            sig(c.working_space, 4),
        );
    }
    if sc.suspensions.iter().any(|s| s.hardware.is_some()) {
        let _ = writeln!(o);
        let _ = writeln!(
            o,
            "Hardware (seconds of the window): the command at the force limit, |x1| beyond the stroke, the tyre off the road"
        );
        let _ = writeln!(
            o,
            "{:<12}  {:>12} {:>18} {:>14}",
            "suspension", "at limit s", "beyond stroke s", "off road s"
        );
        for s in &sc.suspensions {
            let h = s.hardware.clone().unwrap_or_default();
            let _ = writeln!(
                o,
                "{:<12}  {:>12} {:>18} {:>14}",
                s.suspension.label(),
                sig(h.at_limit, 4),
                sig(h.beyond_stroke, 4),
                sig(h.off_road, 4),
            );
        }
    }
}

pub(super) fn write_differences(o: &mut String, r: &Report) {
    let d = &r.differences;
    let _ = writeln!(o);
    let _ = writeln!(o, "{}", "=".repeat(100));
    let _ = writeln!(o, "Differences from the paper");
    let _ = writeln!(
        o,
        "{:<7} {:<20} {:<18} {:>7} {:>7} {:>9}   {:>8} {:>8} {:>8}",
        "table", "scenario", "output", "|peak|", "rise", "settling", "passive", "PID", "LQR"
    );
    let _ = writeln!(
        o,
        "{:<7} {:<20} {:<18} {:>7} {:>7} {:>9}   {:>26}",
        "", "", "", "best?", "best?", "best?", "peak ours / paper"
    );
    for t in &d.tables {
        let ratios: Vec<String> = t
            .peak_ratios
            .iter()
            .map(|x| x.map_or("—".into(), |x| format!("{x:.3}")))
            .collect();
        let _ = writeln!(
            o,
            "{:<7} {:<20} {:<18} {:>7} {:>7} {:>9}   {:>8} {:>8} {:>8}",
            t.table.map_or("—".into(), |n| n.to_string()),
            t.preset.key(),
            t.output.key(),
            yes_no(t.peak_verdict_agrees),
            yes_no(t.rise_verdict_agrees),
            yes_no(t.settling_verdict_agrees),
            ratios.first().cloned().unwrap_or_default(),
            ratios.get(1).cloned().unwrap_or_default(),
            ratios.get(2).cloned().unwrap_or_default(),
        );
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "Best-suspension verdicts agreeing with the paper: {} of {}.",
        d.verdicts_agreeing, d.verdicts_compared
    );
    for ((s, range), (_, rise, settle)) in
        d.peak_ratio_range.iter().zip(&d.largest_time_differences)
    {
        let _ = writeln!(
            o,
            "{:<12} peak ratio {}; largest |Δ rise| {}; largest |Δ settling| {}",
            s.label(),
            range.map_or("—".into(), |[lo, hi]| format!("{lo:.3} … {hi:.3}")),
            rise.map_or("—".into(), |x| format!("{x:.3} s")),
            settle.map_or("—".into(), |x| format!("{x:.3} s")),
        );
    }
    for n in &d.notes {
        let _ = writeln!(o);
        let _ = writeln!(o, "Note: {n}");
    }
}
