//! Pole loci on the pole-zero map, and the pole readout, pure and tested natively (the page only wires
//! them to the DOM):
//! - which sliders have a locus ([`has_locus`]: the Q and R weights, the limits, the PID gains and the
//!   vehicle parameters) and its values ([`locus_values`]: [`LOCUS_N`] values over the slider's whole
//!   range, log-spaced for a log slider);
//! - the locus computed a time-boxed slice per frame ([`IncrementalLocus`], equal to
//!   [`crate::core::locus::locus`] when complete) and kept per (scenario minus that key, key) in a
//!   small cache ([`LocusCache`]);
//! - what the chart draws ([`overlay`]) and the readout of a hovered pole ([`nearest_pole`],
//!   [`pole_readout`]).

use nalgebra::Complex;

use crate::core::analysis::Analysis;
use crate::core::locus::{self, Locus};
use crate::core::poles::Pole;
use crate::core::scenario::Scenario;
use crate::core::Suspension;
use crate::error::{Error, Result};
use crate::present::charts::{ChartLayout, LocusOverlay};
use crate::present::controls;
use crate::present::format::sig;

/// Values per locus.
pub const LOCUS_N: usize = 64;

/// Milliseconds of locus computation per animation frame.
pub const SLICE_MS: f64 = 6.0;

/// Loci kept (the most recently used).
pub const CACHE_SIZE: usize = 6;

/// Whether the slider of `path` draws a locus while it is dragged or has focus: the Q and R weights,
/// the output limits, the PID gains (Kp, Ki, Kd) and the vehicle parameters (with the plant's mass
/// error), not the stroke (a flag's threshold, which moves no pole).
pub fn has_locus(path: &str) -> bool {
    let slider = controls::slider_range(path).is_some();
    let pid_gain = path.starts_with("pid.")
        && (path.ends_with(".kp") || path.ends_with(".ki") || path.ends_with(".kd"));
    let which = path.starts_with("lqr.q.")
        || path == "lqr.r"
        || path.starts_with("lqr.limits.")
        || pid_gain
        || (path.starts_with("vehicle.") && path != "vehicle.max_travel")
        || path == "sprung_mass_error";
    slider && which
}

/// The values of the locus of `path`: [`LOCUS_N`] over its slider's range.
pub fn locus_values(path: &str) -> Result<Vec<f64>> {
    match controls::slider_range(path) {
        Some((lo, hi, log)) if has_locus(path) => locus::values(path, lo, hi, LOCUS_N, log),
        _ => Err(Error::Parse {
            field: path.into(),
            message: "has no pole locus".into(),
        }),
    }
}

/// What the locus of `key` depends on: the scenario with `key` at a fixed value (its range's lower
/// end), so that moving that slider does not make its own locus stale.
pub fn locus_key(s: &Scenario, key: &str) -> Scenario {
    controls::slider_range(key)
        .and_then(|(lo, _, _)| s.with_number(key, lo).ok())
        .unwrap_or_else(|| s.clone())
}

/// The locus of one key, computed a few values at a time. Each value is
/// [`crate::core::locus::poles_of`] with the branches followed by [`crate::core::locus::follow`],
/// exactly as [`crate::core::locus::locus`].
#[derive(Debug, Clone)]
pub struct IncrementalLocus {
    pub key: String,
    scenario_key: Scenario,
    base: Scenario,
    pub values: Vec<f64>,
    /// Per affected suspension ([`crate::core::locus::affected`]), the poles computed so far.
    pub loci: Vec<Locus>,
    last: Vec<Option<Vec<Complex<f64>>>>,
    /// Milliseconds spent computing so far.
    pub compute_ms: f64,
}

impl IncrementalLocus {
    /// The locus of `key` around scenario `s`; nothing computed yet.
    pub fn new(s: &Scenario, key: &str) -> Result<IncrementalLocus> {
        s.validate()?;
        let values = locus_values(key)?;
        let loci: Vec<Locus> = locus::affected(key)
            .into_iter()
            .map(|which| Locus {
                which,
                values: values.clone(),
                poles: Vec::with_capacity(values.len()),
            })
            .collect();
        Ok(IncrementalLocus {
            key: key.into(),
            scenario_key: locus_key(s, key),
            base: s.clone(),
            last: vec![None; loci.len()],
            values,
            loci,
            compute_ms: 0.0,
        })
    }

    /// Whether this is the locus of `key` around `s` (whatever the value of `key` in `s`).
    pub fn is_for(&self, s: &Scenario, key: &str) -> bool {
        self.key == key && self.scenario_key == locus_key(s, key)
    }

    pub fn done(&self) -> usize {
        self.loci
            .first()
            .map_or(self.values.len(), |l| l.poles.len())
    }

    pub fn total(&self) -> usize {
        self.values.len()
    }

    pub fn is_complete(&self) -> bool {
        self.done() >= self.total()
    }

    /// Computes at least one more value (for every affected suspension), then more until `budget_ms`
    /// has passed by the clock `now`; returns how many values it computed.
    pub fn step_for(&mut self, now: &mut dyn FnMut() -> f64, budget_ms: f64) -> usize {
        let start = now();
        let mut n = 0;
        while !self.is_complete() {
            let v = self.values[self.done()];
            let at = self.base.with_number(&self.key, v);
            for (l, last) in self.loci.iter_mut().zip(self.last.iter_mut()) {
                let p = at
                    .as_ref()
                    .ok()
                    .and_then(|sv| locus::poles_of(sv, l.which).ok())
                    .map(|p| match last {
                        Some(prev) => locus::follow(prev, p),
                        None => p,
                    });
                if let Some(p) = &p {
                    *last = Some(p.clone());
                }
                l.poles.push(p);
            }
            n += 1;
            if now() - start >= budget_ms {
                break;
            }
        }
        self.compute_ms += now() - start;
        n
    }
}

/// The loci last used, at most [`CACHE_SIZE`].
#[derive(Debug, Clone, Default)]
pub struct LocusCache {
    entries: Vec<IncrementalLocus>,
}

impl LocusCache {
    /// The locus of `key` around `s`: the cached one, or a new one (nothing computed yet) that
    /// replaces the least recently used.
    pub fn get(&mut self, s: &Scenario, key: &str) -> Result<&mut IncrementalLocus> {
        let entry = match self.entries.iter().position(|l| l.is_for(s, key)) {
            Some(i) => self.entries.remove(i),
            None => IncrementalLocus::new(s, key)?,
        };
        if self.entries.len() >= CACHE_SIZE {
            self.entries.remove(0);
        }
        self.entries.push(entry);
        let last = self.entries.len() - 1;
        Ok(&mut self.entries[last])
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// What the pole-zero map draws of a locus: every branch of every affected suspension over the values
/// computed so far, and, ringed, the poles of those suspensions at the current value.
pub fn overlay(l: &IncrementalLocus, a: &Analysis) -> LocusOverlay {
    let mut branches = Vec::new();
    for lc in &l.loci {
        let width = lc.poles.iter().flatten().map(Vec::len).max().unwrap_or(0);
        for b in 0..width {
            let pts = lc
                .poles
                .iter()
                .map(|p| p.as_ref().and_then(|p| p.get(b)).map(|z| (z.re, z.im)))
                .collect();
            branches.push((lc.which, pts));
        }
    }
    let current = l
        .loci
        .iter()
        .map(|lc| {
            let poles = a.get(lc.which).pole_zero.poles.iter();
            (lc.which, poles.map(|p| (p.re, p.im)).collect())
        })
        .collect();
    let (lo, hi) = (
        l.values.first().copied().unwrap_or(0.0),
        l.values.last().copied().unwrap_or(0.0),
    );
    let label = controls::spec(&l.key).map_or(l.key.as_str(), |s| s.label);
    let progress = if l.is_complete() {
        String::new()
    } else {
        format!(", {}/{}", l.done(), l.total())
    };
    LocusOverlay {
        // Short, so that the legend still fits a small map; the range is the slider's.
        label: format!(
            "locus of {label} ▸ {}{progress}",
            if lo < hi { "up" } else { "down" }
        ),
        branches,
        current,
    }
}

/// The pole of any suspension nearest to pixel (`px`, `py`) of the drawn map, within `radius` pixels.
pub fn nearest_pole(
    a: &Analysis,
    layout: &ChartLayout,
    px: f64,
    py: f64,
    radius: f64,
) -> Option<(Suspension, Pole)> {
    if !layout.contains(px, py) {
        return None;
    }
    a.suspensions
        .iter()
        .flat_map(|s| s.pole_zero.poles.iter().map(move |p| (s.which, *p)))
        .filter_map(|(w, p)| {
            let (x, y) = layout.to_pixel(p.re, p.im);
            let d = crate::numeric::hypot(x - px, y - py);
            (d.is_finite() && d <= radius).then_some((w, p, d))
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(w, p, _)| (w, p))
}

fn minus(s: String) -> String {
    s.replace('-', "−")
}

/// The readout of a pole: s, its natural frequency in Hz and its damping ratio ζ.
pub fn pole_readout(which: Suspension, p: &Pole) -> String {
    let s = if p.im == 0.0 {
        sig(p.re, 3)
    } else {
        format!(
            "{} {} {}j",
            sig(p.re, 3),
            if p.im < 0.0 { "−" } else { "+" },
            sig(p.im.abs(), 3)
        )
    };
    let hz = p.natural_frequency / (2.0 * std::f64::consts::PI);
    minus(format!(
        "{} pole: s = {s} s⁻¹ · fn = {} Hz · ζ = {}",
        which.label(),
        sig(hz, 3),
        sig(p.damping_ratio, 3)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clock(step: f64) -> impl FnMut() -> f64 {
        let mut t = 0.0;
        move || {
            t += step;
            t
        }
    }

    #[test]
    fn the_sliders_with_a_locus() {
        for p in [
            "lqr.q.0",
            "lqr.q.3",
            "lqr.r",
            "lqr.limits.travel",
            "pid.body.kp",
            "pid.travel.kd",
            "vehicle.sprung_mass",
            "vehicle.tyre_stiffness",
            "sprung_mass_error",
        ] {
            assert!(has_locus(p), "{p}");
            let v = locus_values(p).unwrap();
            assert!(v.len() >= 60);
            let (lo, hi, log) = controls::slider_range(p).unwrap();
            assert_eq!((v[0], v[v.len() - 1]), (lo, hi));
            if log {
                let r = v[1] / v[0];
                assert!(
                    (v[40] / v[39] - r).abs() < 1e-9 * r,
                    "{p} is not log-spaced"
                );
            } else {
                let d = v[1] - v[0];
                assert!(
                    (v[40] - v[39] - d).abs() < 1e-9 * d.abs(),
                    "{p} is not linear"
                );
            }
        }
        for p in [
            "pid.body.n",
            "pid.body.enabled",
            "road.height",
            "duration",
            "dt",
            "lqr.weighting",
            "noise.power",
        ] {
            assert!(!has_locus(p), "{p}");
            assert!(locus_values(p).is_err());
        }
    }

    #[test]
    fn the_incremental_locus_equals_the_core_and_is_cached_per_key() {
        let s = Scenario::default();
        for key in ["lqr.q.0", "vehicle.sprung_mass", "pid.travel.kp"] {
            let mut l = IncrementalLocus::new(&s, key).unwrap();
            let mut c = clock(1.0);
            let mut slices = 0;
            while !l.is_complete() {
                let n = l.step_for(&mut c, 3.0);
                assert!((1..=3).contains(&n));
                slices += 1;
            }
            assert!(slices >= LOCUS_N / 3);
            let want = locus::locus(&s, key, &l.values).unwrap();
            assert_eq!(l.loci, want, "{key}");
            assert_eq!(l.loci.len(), locus::affected(key).len());
            let a = Analysis::run(&s).unwrap();
            let o = overlay(&l, &a);
            let poles: usize = want
                .iter()
                .map(|lc| lc.poles[0].as_ref().unwrap().len())
                .sum();
            assert_eq!(o.branches.len(), poles);
            assert!(o
                .branches
                .iter()
                .all(|(_, b)| b.len() == LOCUS_N && b.iter().all(Option::is_some)));
            assert_eq!(o.current.len(), want.len());
            for (w, cur) in &o.current {
                assert_eq!(cur.len(), a.get(*w).pole_zero.poles.len());
            }
            assert!(
                o.label.starts_with("locus of ") && o.label.ends_with(" ▸ up"),
                "{}",
                o.label
            );
        }
        // Stale only when something but the key changes.
        let l = IncrementalLocus::new(&s, "lqr.r").unwrap();
        assert!(l.is_for(&s.with_number("lqr.r", 3.0).unwrap(), "lqr.r"));
        assert!(!l.is_for(&s.with_number("lqr.q.0", 3.0).unwrap(), "lqr.r"));
        assert!(!l.is_for(&s, "lqr.q.0"));

        let mut cache = LocusCache::default();
        assert!(cache.is_empty());
        let mut c = clock(100.0);
        cache.get(&s, "lqr.r").unwrap().step_for(&mut c, 1.0);
        let moved = s.with_number("lqr.r", 0.01).unwrap();
        assert_eq!(
            cache.get(&moved, "lqr.r").unwrap().done(),
            1,
            "a cache miss"
        );
        for k in [
            "lqr.q.0",
            "lqr.q.1",
            "lqr.q.2",
            "lqr.q.3",
            "pid.body.kp",
            "pid.body.ki",
        ] {
            cache.get(&s, k).unwrap();
        }
        assert_eq!(cache.len(), CACHE_SIZE);
        assert_eq!(
            cache.get(&s, "lqr.r").unwrap().done(),
            0,
            "the oldest was evicted"
        );
        assert!(cache.get(&s, "road.height").is_err());
    }

    #[test]
    fn a_pole_readout_has_s_its_frequency_and_damping() {
        let p = Pole {
            re: -3.0,
            im: -4.0,
            damping_ratio: 0.6,
            natural_frequency: 5.0,
        };
        assert_eq!(
            pole_readout(Suspension::Lqr, &p),
            format!(
                "{} pole: s = −3.00 − 4.00j s⁻¹ · fn = 0.796 Hz · ζ = 0.600",
                Suspension::Lqr.label()
            )
        );
        let real = Pole {
            re: -12.5,
            im: 0.0,
            damping_ratio: 1.0,
            natural_frequency: 12.5,
        };
        let r = pole_readout(Suspension::Passive, &real);
        assert!(r.contains("s = −12.5 s⁻¹") && r.contains("ζ = 1.00"), "{r}");
        let unstable = Pole {
            re: 0.0067,
            im: 48.2,
            damping_ratio: -0.000139,
            natural_frequency: 48.2,
        };
        let r = pole_readout(Suspension::Pid, &unstable);
        assert!(r.contains("+ 48.2j") && r.contains("ζ = −0.000139"), "{r}");
    }

    #[test]
    fn the_nearest_pole_is_found_on_the_drawn_map() {
        use crate::present::charts::{Axis, Scale};
        let a = Analysis::run(&Scenario::default()).unwrap();
        let layout = ChartLayout {
            x: Axis {
                scale: Scale::SymLog { s0: 1.0 },
                range: (-1e7, 10.0),
                pixels: (0, 500),
            },
            y: Axis {
                scale: Scale::SymLog { s0: 1.0 },
                range: (-1e7, 1e7),
                pixels: (500, 0),
            },
            y2: None,
            plot: (0, 0, 500, 500),
        };
        for s in &a.suspensions {
            for p in &s.pole_zero.poles {
                let (x, y) = layout.to_pixel(p.re, p.im);
                assert!(layout.contains(x, y), "{p:?} is off the test map");
                let (w, q) = nearest_pole(&a, &layout, x + 1.0, y, 8.0).unwrap();
                let (qx, qy) = layout.to_pixel(q.re, q.im);
                // No pole is nearer to the pointer than the one returned.
                assert!(
                    crate::numeric::hypot(qx - x - 1.0, qy - y) <= 1.0 + 1e-9,
                    "{w:?} {q:?} for {p:?}"
                );
            }
        }
        assert!(nearest_pole(&a, &layout, 700.0, 10.0, 8.0).is_none());
    }
}
