//! The pure logic of the page's extra views (tested natively; the page only wires it to the DOM):
//! - which view is shown ([`View`]), and how the pole-zero map is shown ([`PzChoice`]); the
//!   trade-off view's logic is in [`crate::present::tradeoff_map`];
//! - the frequency-response chart ([`freq_chart`]) with the passive modes and the invariant point
//!   ([`invariant_point`]);
//! - the robustness sweep computed a few points at a time ([`IncrementalSweep`]), and its two panels
//!   ([`robust_charts`]);
//! - the animation: playback time ([`advance`]), the sample shown at a time ([`sample_index`]) and the
//!   quarter-car frames of that sample ([`car_frames`], [`exaggeration`]).

use std::sync::Arc;

use nalgebra::Complex;

use crate::core::analysis::Analysis;
use crate::core::freq::{self, FreqGrid, FreqResponse};
use crate::core::lqr::LqrDesign;
use crate::core::scenario::Scenario;
use crate::core::sweep::{self, Sweep, SweepGrid};
use crate::core::{Output, Suspension};
use crate::error::Result;
use crate::present::charts::{colour, CarFrame, LineChart, PzView, Series};

/// The page's views (tabs over the charts grid).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum View {
    /// The four original charts: travel, acceleration, displacement, pole-zero map.
    #[default]
    Time,
    /// |G(jω)| from the road to one output (or all three as small multiples).
    Freq,
    /// The sprung-mass robustness sweep.
    Robust,
    /// The three time charts and the animated quarter cars in place of the pole-zero map.
    Anim,
    /// The trade-off map of LQR designs (see [`crate::present::tradeoff_map`]).
    Tradeoff,
}

impl View {
    pub const ALL: [View; 5] = [
        View::Time,
        View::Freq,
        View::Robust,
        View::Anim,
        View::Tradeoff,
    ];

    pub fn key(self) -> &'static str {
        match self {
            View::Time => "time",
            View::Freq => "freq",
            View::Robust => "robust",
            View::Anim => "anim",
            View::Tradeoff => "tradeoff",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            View::Time => "Time & poles",
            View::Freq => "Frequency",
            View::Robust => "Robustness",
            View::Anim => "Animation",
            View::Tradeoff => "Trade-off",
        }
    }

    pub fn from_key(k: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.key() == k)
    }

    /// Whether the three time charts are shown.
    pub fn shows_time_charts(self) -> bool {
        matches!(self, View::Time | View::Anim)
    }
}

/// The choices of the pole-zero map's view select (`#pz-view`), in its order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum PzChoice {
    /// Symmetric-log axes fitted to every pole and zero.
    #[default]
    SymLog,
    /// Linear axes over the box [`PZ_ZOOM_RE`] × [`PZ_ZOOM_IM`].
    Zoom,
}

/// The real-axis range of the zoomed pole-zero map, rad/s.
pub const PZ_ZOOM_RE: (f64, f64) = (-60.0, 10.0);
/// The imaginary-axis range of the zoomed pole-zero map, rad/s.
pub const PZ_ZOOM_IM: (f64, f64) = (-60.0, 60.0);

impl PzChoice {
    pub const ALL: [PzChoice; 2] = [PzChoice::SymLog, PzChoice::Zoom];

    /// The option's value.
    pub fn key(self) -> &'static str {
        match self {
            PzChoice::SymLog => "symlog",
            PzChoice::Zoom => "zoom",
        }
    }

    /// The option's text.
    pub fn label(self) -> &'static str {
        match self {
            PzChoice::SymLog => "symmetric-log axes",
            PzChoice::Zoom => "zoom: |s| ≤ 60 rad/s",
        }
    }

    pub fn from_key(k: &str) -> Option<PzChoice> {
        PzChoice::ALL.into_iter().find(|c| c.key() == k)
    }

    /// How the chart draws this choice.
    pub fn view(self) -> PzView {
        match self {
            PzChoice::SymLog => PzView::SymLog,
            PzChoice::Zoom => PzView::Linear {
                re: PZ_ZOOM_RE,
                im: PZ_ZOOM_IM,
            },
        }
    }
}

/// The pole-zero view of the select's value `key`: the zoom for `zoom`, else the symmetric-log axes.
pub fn pz_view(key: &str) -> PzView {
    PzChoice::from_key(key).unwrap_or_default().view()
}

// ---------------------------------------------------------------------------------------------------
// Frequency response.

/// The outputs the frequency view offers, in its select's order.
pub const FREQ_CHOICES: [Output; 3] = [Output::BodyAccel, Output::Travel, Output::TyreDefl];

/// The grid of the frequency view: 0.1–50 Hz, 400 points.
pub fn freq_grid() -> FreqGrid {
    FreqGrid::default()
}

/// The frequencies of the view: the log grid of [`freq_grid`], plus the invariant frequency `f_ip` and
/// points packed around it and around every lightly damped closed-loop pole (|Re p| < 0.1·|p|) in the
/// range, so that a narrow resonance (the paper's PID has a pole pair 0.007 s⁻¹ off the axis, right at
/// the wheel hop) is drawn with its true height and every curve visibly passes through the invariant
/// point. Sorted, without duplicates.
pub fn freq_points(a: &Analysis) -> Vec<f64> {
    let grid = freq_grid();
    let (lo, hi) = (grid.f_min_hz, grid.f_max_hz);
    let mut f = grid.frequencies();
    let tau = 2.0 * std::f64::consts::PI;
    let f_ip = freq::invariant_point_hz(&a.scenario.plant_vehicle());
    let mut centres: Vec<(f64, f64)> = vec![(f_ip, 1e-4 * f_ip)];
    for s in &a.suspensions {
        for p in &s.pole_zero.poles {
            let w = crate::numeric::hypot(p.re, p.im);
            if p.im > 0.0 && p.re.abs() < 0.1 * w {
                centres.push((p.im / tau, (p.re.abs() / tau).max(1e-6 * p.im / tau)));
            }
        }
    }
    for (c, width) in centres {
        if !(c.is_finite() && width.is_finite() && c > lo && c < hi) {
            continue;
        }
        f.push(c);
        let mut d = width / 4.0;
        while d < 0.05 * c {
            f.push(c - d);
            f.push(c + d);
            d *= 1.6;
        }
    }
    f.retain(|x| x.is_finite() && *x >= lo && *x <= hi);
    crate::numeric::sort_by(&mut f, |a, b| a.total_cmp(b));
    f.dedup();
    f
}

/// The frequency response of the view (on [`freq_points`]).
pub fn freq_response(a: &Analysis) -> Result<FreqResponse> {
    let f_hz = freq_points(a);
    let gains = Suspension::ALL.map(|w| freq::gains_of(&a.get(w).closed_loop, &f_hz));
    Ok(FreqResponse {
        gains,
        modes: freq::passive_modes(&a.scenario.plant_vehicle())?,
        f_hz,
    })
}

/// The gains of the three suspensions' body acceleration at the invariant frequency √(kus/mus)/2π of
/// the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InvariantPoint {
    /// Hz.
    pub f_hz: f64,
    /// |G_body_accel(j·2π·f_hz)| per suspension in [`Suspension::ALL`] order, (m/s²)/m (∞ at a pole).
    pub gains: [f64; 3],
    /// kus/ms of the plant, what every gain equals when bus = 0.
    pub predicted: f64,
}

/// The invariant point of an analysis (its plant vehicle and its three closed loops).
pub fn invariant_point(a: &Analysis) -> InvariantPoint {
    let v = a.scenario.plant_vehicle();
    let f_hz = freq::invariant_point_hz(&v);
    let s = Complex::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
    let gains = Suspension::ALL.map(|w| {
        freq::transfer(&a.get(w).closed_loop, s)
            .map(|y| y[Output::BodyAccel.index()].norm())
            .unwrap_or(f64::INFINITY)
    });
    InvariantPoint {
        f_hz,
        gains,
        predicted: v.tyre_stiffness / v.sprung_mass,
    }
}

fn freq_y_label(o: Output) -> String {
    match o {
        Output::BodyAccel => "|zs''/zr| ((m/s²)/m)".into(),
        Output::Travel => "|x1/zr| (m/m)".into(),
        Output::TyreDefl => "|x3/zr| (m/m)".into(),
        Output::BodyDisp => "|zs/zr| (m/m)".into(),
        Output::Force => "|Fa/zr| (N/m)".into(),
    }
}

/// A small diamond around (x, y) on log–log axes (factor `k` either way).
fn diamond(x: f64, y: f64, kx: f64, ky: f64) -> Vec<(f64, f64)> {
    vec![
        (x * kx, y),
        (x, y * ky),
        (x / kx, y),
        (x, y / ky),
        (x * kx, y),
    ]
}

/// The log–log chart of output `o`: one line per suspension, the passive body mode and wheel hop as
/// dashed vertical lines, and, for body acceleration, the invariant point `ip` as a black diamond
/// (every curve passes through it).
pub fn freq_chart(r: &FreqResponse, o: Output, ip: Option<&InvariantPoint>) -> LineChart {
    let mut series: Vec<Series> = Suspension::ALL
        .iter()
        .map(|&s| Series {
            label: s.label().to_string(),
            colour: colour(s),
            points: r
                .f_hz
                .iter()
                .copied()
                .zip(r.gain(s, o).iter().copied())
                .collect(),
            dashed: false,
        })
        .collect();
    let mut vlines = Vec::new();
    if let Some(m) = r.modes.body {
        vlines.push((m.natural_hz, format!(" body {:.2} Hz", m.natural_hz)));
    }
    if let Some(m) = r.modes.wheel_hop {
        vlines.push((m.natural_hz, format!(" wheel hop {:.2} Hz", m.natural_hz)));
    }
    if let (Output::BodyAccel, Some(ip)) = (o, ip) {
        let g = ip.gains[0];
        if g.is_finite() && g > 0.0 {
            series.push(Series {
                label: format!("invariant point {:.2} Hz, {:.0} (m/s²)/m", ip.f_hz, g),
                colour: plotters::style::RGBColor(0x11, 0x11, 0x11),
                points: diamond(ip.f_hz, g, 1.12, 1.6),
                dashed: false,
            });
        }
    }
    LineChart {
        title: format!("{}: road → output gain", o.label()),
        x_label: "Frequency (Hz)".into(),
        y_label: freq_y_label(o),
        x_log: true,
        y_log: true,
        series,
        vlines,
        hline: None,
        cursor: None,
    }
}

// ---------------------------------------------------------------------------------------------------
// Robustness sweep, incrementally.

/// Sweep points computed per animation frame (about 0.4 ms each natively, three suspensions).
pub const SWEEP_POINTS_PER_FRAME: usize = 2;

/// What a sweep depends on: the scenario with its sprung-mass error cleared (the sweep sets the error
/// itself, so moving that slider only moves the chart's "this plant" marker).
pub fn sweep_key(s: &Scenario) -> Scenario {
    Scenario {
        sprung_mass_error: 0.0,
        ..s.clone()
    }
}

/// The robustness sweep of one scenario, computed a few points at a time. Every point is
/// [`crate::core::sweep::point`], as in [`crate::core::sweep::sweep_with`], so a finished sweep equals
/// it to the last bit.
#[derive(Debug, Clone)]
pub struct IncrementalSweep {
    key: Scenario,
    base: Scenario,
    design: LqrDesign,
    /// The analysis' road and sample times (shared, not copied).
    zr: crate::core::road::Samples,
    t: Arc<[f64]>,
    values: Vec<f64>,
    /// The points computed so far.
    pub sweep: Sweep,
    /// The error that stopped the sweep, if any.
    pub error: Option<String>,
}

impl IncrementalSweep {
    /// A sweep of the analysis' scenario over `grid`, reusing its LQR design and road; nothing is
    /// computed yet.
    pub fn new(a: &Analysis, grid: &SweepGrid) -> Result<IncrementalSweep> {
        grid.validate()?;
        let s = &a.scenario;
        let (zr, t) = (a.road.clone(), a.t.clone());
        let values = grid.values();
        let n = values.len();
        let mk = || -> [Vec<f64>; 3] { std::array::from_fn(|_| Vec::with_capacity(n)) };
        Ok(IncrementalSweep {
            key: sweep_key(s),
            base: s.clone(),
            design: a.lqr.clone(),
            zr,
            t,
            values,
            sweep: Sweep {
                mass_error: Vec::with_capacity(n),
                max_real_part: mk(),
                peak_body_disp: mk(),
            },
            error: None,
        })
    }

    /// Whether this sweep is the one of `s` (any sprung-mass error).
    pub fn is_for(&self, s: &Scenario) -> bool {
        self.key == sweep_key(s)
    }

    pub fn done(&self) -> usize {
        self.sweep.mass_error.len()
    }

    pub fn total(&self) -> usize {
        self.values.len()
    }

    /// Finished, or stopped by an error.
    pub fn is_complete(&self) -> bool {
        self.error.is_some() || self.done() >= self.total()
    }

    /// Computes up to `n` more points; returns how many were computed. An error stops the sweep (it is
    /// kept in [`IncrementalSweep::error`]).
    pub fn step(&mut self, n: usize) -> usize {
        let mut computed = 0;
        while computed < n && !self.is_complete() {
            let e = self.values[self.done()];
            match self.point(e) {
                Ok((re, peak)) => {
                    self.sweep.mass_error.push(e);
                    for i in 0..3 {
                        self.sweep.max_real_part[i].push(re[i]);
                        self.sweep.peak_body_disp[i].push(peak[i]);
                    }
                    computed += 1;
                }
                Err(err) => self.error = Some(err.to_string()),
            }
        }
        computed
    }

    fn point(&self, e: f64) -> Result<([f64; 3], [f64; 3])> {
        let p = sweep::point(&self.base, e, &self.design, &self.zr, &self.t)?;
        Ok((p.max_real_part, p.peak_body_disp))
    }
}

/// The two panels of the robustness view, x in % of sprung-mass error: the largest real part of the
/// closed-loop poles (with the y = 0 stability line) and the peak body displacement on the current
/// road; `current` (the plant's error) is marked on both.
pub fn robust_charts(sw: &Sweep, total: usize, current: f64) -> (LineChart, LineChart) {
    let x: Vec<f64> = sw.mass_error.iter().map(|e| 100.0 * e).collect();
    let progress = if sw.mass_error.len() < total {
        format!(" (computing {}/{})", sw.mass_error.len(), total)
    } else {
        String::new()
    };
    let lines = |cols: &[Vec<f64>; 3]| -> Vec<Series> {
        Suspension::ALL
            .iter()
            .map(|&s| Series {
                label: s.label().to_string(),
                colour: colour(s),
                points: x
                    .iter()
                    .copied()
                    .zip(cols[s.index()].iter().copied())
                    .collect(),
                dashed: false,
            })
            .collect()
    };
    let marker = vec![(
        100.0 * current,
        format!(" this plant {:+.0} %", 100.0 * current),
    )];
    let poles = LineChart {
        title: format!("Stability: largest Re(pole){progress}"),
        x_label: "Sprung-mass error (%)".into(),
        y_label: "max Re(p) (1/s)".into(),
        x_log: false,
        y_log: false,
        series: lines(&sw.max_real_part),
        vlines: marker.clone(),
        hline: Some(0.0),
        cursor: None,
    };
    let peaks = LineChart {
        title: format!("Peak body displacement on this road{progress}"),
        x_label: "Sprung-mass error (%)".into(),
        y_label: "|zs| peak (m)".into(),
        x_log: false,
        y_log: false,
        series: lines(&sw.peak_body_disp),
        vlines: marker,
        hline: None,
        cursor: None,
    };
    (poles, peaks)
}

// ---------------------------------------------------------------------------------------------------
// Animation.

/// Playback speeds offered (simulated seconds per wall-clock second).
pub const SPEEDS: [f64; 4] = [1.0, 0.5, 0.25, 0.1];

/// The default playback speed: the 5 m bump passes the wheel in 0.25 s at 72 km/h, so slow motion.
pub const DEFAULT_SPEED: f64 = 0.25;

/// The playback time after `elapsed_s` wall-clock seconds at `speed`, wrapping to 0 past `duration`.
/// Non-finite or negative inputs leave the time where it was (clamped to the window).
pub fn advance(time: f64, elapsed_s: f64, speed: f64, duration: f64) -> f64 {
    if !(duration.is_finite() && duration > 0.0) {
        return 0.0;
    }
    let t = if time.is_finite() {
        time.clamp(0.0, duration)
    } else {
        0.0
    };
    let step = elapsed_s * speed;
    if !(step.is_finite() && step > 0.0) {
        return t;
    }
    let next = t + step;
    if next > duration {
        (next - duration).rem_euclid(duration)
    } else {
        next
    }
}

/// The sample shown at `time`: the nearest sample of the uniform grid `t` (clamped to it).
pub fn sample_index(t: &[f64], time: f64) -> usize {
    let n = t.len();
    if n < 2 || !time.is_finite() {
        return 0;
    }
    let dt = t[1] - t[0];
    if !(dt.is_finite() && dt > 0.0) {
        return 0;
    }
    let k = ((time - t[0]) / dt).round();
    if k <= 0.0 {
        0
    } else {
        (k as usize).min(n - 1)
    }
}

/// How many times its size the schematic draws the motion: the largest finite |zr|, |zs| or |zus| of
/// the run fills 0.22 schematic units (the car is about one unit tall), between 1× and 40×.
pub fn exaggeration(a: &Analysis) -> f64 {
    let mut m = a
        .road
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for s in &a.suspensions {
        let zs = s.trace.get(Output::BodyDisp);
        let x3 = s.trace.get(Output::TyreDefl);
        for (k, (b, d)) in zs.iter().zip(x3).enumerate() {
            let zus = d + a.road.get(k).copied().unwrap_or(0.0);
            for v in [*b, zus] {
                if v.is_finite() && v.abs() < 1e3 {
                    m = m.max(v.abs());
                }
            }
        }
    }
    if m > 0.0 {
        (0.22 / m).clamp(1.0, 40.0)
    } else {
        1.0
    }
}

/// The quarter-car frames of sample `k`: zs, zus = x3 + zr, zr and Fa per suspension; the force scale is
/// the largest finite |Fa| of the active suspensions over the run, so the arrows compare across cars.
pub fn car_frames(a: &Analysis, k: usize) -> Vec<(Suspension, CarFrame)> {
    let force_scale = a
        .suspensions
        .iter()
        .flat_map(|s| s.trace.get(Output::Force).iter().copied())
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let zr = a.road.get(k).copied().unwrap_or(0.0);
    a.suspensions
        .iter()
        .map(|s| {
            let at = |o: Output| s.trace.get(o).get(k).copied().unwrap_or(0.0);
            (
                s.which,
                CarFrame {
                    zs: at(Output::BodyDisp),
                    zus: at(Output::TyreDefl) + zr,
                    zr,
                    force: at(Output::Force),
                    force_scale,
                },
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::sweep::sweep_with;

    #[test]
    fn views_round_trip_their_keys() {
        for v in View::ALL {
            assert_eq!(View::from_key(v.key()), Some(v));
        }
        assert_eq!(View::from_key("nope"), None);
        assert_eq!(View::default(), View::Time);
    }

    #[test]
    fn zoom_is_the_linear_box_and_anything_else_the_symlog_view() {
        assert_eq!(
            pz_view("zoom"),
            PzView::Linear {
                re: (-60.0, 10.0),
                im: (-60.0, 60.0),
            }
        );
        for k in ["symlog", "", "Zoom", "zoom ", "linear"] {
            assert_eq!(pz_view(k), PzView::SymLog, "{k:?}");
        }
        for c in PzChoice::ALL {
            assert_eq!(PzChoice::from_key(c.key()), Some(c));
            assert_eq!(pz_view(c.key()), c.view());
        }
        assert_eq!(PzChoice::default().view(), PzView::default());
        // The zoom's label states the box's reach.
        let reach = [PZ_ZOOM_RE.0, PZ_ZOOM_IM.0, PZ_ZOOM_IM.1].map(f64::abs);
        assert!(reach.iter().all(|r| *r == 60.0) && PZ_ZOOM_RE.1.abs() <= 60.0);
        assert!(PzChoice::Zoom.label().contains("|s| ≤ 60 rad/s"));
    }

    #[test]
    fn advance_moves_and_wraps() {
        assert_eq!(advance(1.0, 2.0, 0.25, 5.0), 1.5);
        assert!((advance(4.9, 1.0, 0.5, 5.0) - 0.4).abs() < 1e-12);
        assert_eq!(advance(2.0, -1.0, 1.0, 5.0), 2.0);
        assert_eq!(advance(f64::NAN, 1.0, 1.0, 5.0), 1.0);
        assert_eq!(advance(7.0, 0.0, 1.0, 5.0), 5.0);
        assert_eq!(advance(1.0, 1.0, 1.0, 0.0), 0.0);
        // A huge jump (a background tab) still lands in the window.
        let t = advance(1.0, 1e6, 1.0, 5.0);
        assert!((0.0..=5.0).contains(&t));
    }

    #[test]
    fn sample_index_is_the_nearest_sample() {
        let t: Vec<f64> = (0..=5000).map(|k| k as f64 * 0.001).collect();
        assert_eq!(sample_index(&t, 0.0), 0);
        assert_eq!(sample_index(&t, 1.2344), 1234);
        assert_eq!(sample_index(&t, 1.2346), 1235);
        assert_eq!(sample_index(&t, -3.0), 0);
        assert_eq!(sample_index(&t, 99.0), 5000);
        assert_eq!(sample_index(&t, f64::NAN), 0);
        assert_eq!(sample_index(&[], 1.0), 0);
    }

    #[test]
    fn car_frames_take_the_traces_of_that_sample() {
        let a = Analysis::run(&Scenario::default()).unwrap();
        let k = 1200;
        let frames = car_frames(&a, k);
        assert_eq!(frames.len(), 3);
        for (which, f) in &frames {
            let tr = &a.get(*which).trace;
            assert_eq!(f.zs, tr.get(Output::BodyDisp)[k]);
            assert_eq!(f.zr, a.road[k]);
            // zs − zus is the travel.
            assert!((f.zs - f.zus - tr.get(Output::Travel)[k]).abs() < 1e-12);
            assert_eq!(f.force, tr.get(Output::Force)[k]);
            assert!(f.force_scale >= f.force.abs());
        }
        let ex = exaggeration(&a);
        assert!((1.0..=40.0).contains(&ex));
        // At least the 8 cm bump fits in 0.22 units (a wheel or body may move further).
        assert!(ex * 0.08 <= 0.22 + 1e-12 && ex > 1.5, "{ex}");
    }

    #[test]
    fn invariant_point_is_kus_over_ms_for_every_suspension() {
        for s in [
            Scenario::default(),
            Scenario {
                sprung_mass_error: 0.2,
                ..Scenario::default()
            },
        ] {
            let a = Analysis::run(&s).unwrap();
            let ip = invariant_point(&a);
            let v = s.plant_vehicle();
            assert!(
                (ip.f_hz
                    - (v.tyre_stiffness / v.unsprung_mass).sqrt() / (2.0 * std::f64::consts::PI))
                    .abs()
                    < 1e-12
            );
            for g in ip.gains {
                assert!(
                    (g - ip.predicted).abs() <= 1e-6 * ip.predicted,
                    "{g} vs {}",
                    ip.predicted
                );
            }
            let r = freq_response(&a).unwrap();
            // The exact invariant frequency is on the grid, and there every curve has the same gain.
            let i = r.f_hz.iter().position(|f| *f == ip.f_hz).unwrap();
            for w in Suspension::ALL {
                let g = r.gain(w, Output::BodyAccel)[i];
                assert!((g - ip.predicted).abs() <= 1e-6 * ip.predicted);
            }
            assert!(r.f_hz.windows(2).all(|p| p[0] < p[1]));
            assert_eq!((r.f_hz[0], *r.f_hz.last().unwrap()), (0.1, 50.0));
            let c = freq_chart(&r, Output::BodyAccel, Some(&ip));
            assert_eq!(c.series.len(), 4);
            assert_eq!(c.vlines.len(), 2);
            assert!(c.x_log && c.y_log);
            let c = freq_chart(&r, Output::Travel, Some(&ip));
            assert_eq!(c.series.len(), 3);
        }
    }

    #[test]
    fn incremental_sweep_equals_the_sweep_and_knows_its_scenario() {
        let s = Scenario::default();
        let a = Analysis::run(&s).unwrap();
        let grid = SweepGrid {
            points: 9,
            ..SweepGrid::default()
        };
        let mut inc = IncrementalSweep::new(&a, &grid).unwrap();
        assert_eq!((inc.done(), inc.total()), (0, 9));
        let mut chunks = 0;
        while !inc.is_complete() {
            let n = inc.step(SWEEP_POINTS_PER_FRAME);
            assert!((1..=SWEEP_POINTS_PER_FRAME).contains(&n));
            chunks += 1;
            let (p, q) = robust_charts(&inc.sweep, inc.total(), 0.0);
            assert_eq!(p.series[0].points.len(), inc.done());
            assert_eq!(q.series[2].points.len(), inc.done());
        }
        assert_eq!(chunks, 5);
        assert_eq!(inc.step(3), 0);
        let want = sweep_with(&s, &grid, &a.lqr, &a.road).unwrap();
        assert_eq!(inc.sweep, want);
        assert!(inc.error.is_none());
        // The mass error does not make it stale; anything else does.
        assert!(inc.is_for(&Scenario {
            sprung_mass_error: 0.3,
            ..s.clone()
        }));
        let mut other = s.clone();
        other.road.height = 0.05;
        assert!(!inc.is_for(&other));
        let (p, _) = robust_charts(&inc.sweep, inc.total(), 0.2);
        assert_eq!(p.hline, Some(0.0));
        assert!((p.vlines[0].0 - 20.0).abs() < 1e-12);
        assert!(!p.title.contains("computing"));
    }
}
