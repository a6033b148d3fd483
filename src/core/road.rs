//! Road profiles zr(t), sampled at t = 0, dt, …, duration (both ends), linear between samples.
//!
//! The ISO 8608 random road is a sum of sinusoids in space (see [`iso8608_components`]).

use crate::core::scenario::{Noise, Road, RoadKind, Scenario};
use crate::numeric::rng::Rng;

/// Lower end of the ISO 8608 road's spatial band, cycles/m (the standard's 0.011 cycles/m).
pub const ISO8608_N_LO: f64 = 0.011;
/// Upper end of the ISO 8608 road's spatial band, cycles/m (the standard's 2.83 cycles/m).
pub const ISO8608_N_HI: f64 = 2.83;
/// Number of equal-width bins the band is cut into (bin width ≈ 0.002 cycles/m).
pub const ISO8608_BINS: usize = 1410;
/// The reference spatial frequency n0 of ISO 8608, cycles/m.
pub const ISO8608_N0: f64 = 0.1;

/// One sinusoid of the ISO 8608 road: `amplitude·cos(2π·n·x + phase)` at distance x (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Component {
    /// Spatial frequency n, cycles/m.
    pub n: f64,
    /// m.
    pub amplitude: f64,
    /// rad.
    pub phase: f64,
}

/// ISO 8608 displacement PSD (one-sided) of the road's class, Gd(n) = Gd(n0)·(n/n0)^−2, m³.
pub fn iso8608_psd(road: &Road, n: f64) -> f64 {
    let r = n / ISO8608_N0;
    road.class.gd_n0() / (r * r)
}

/// The sinusoids of the ISO 8608 road, one per bin of [`ISO8608_N_LO`, `ISO8608_N_HI`] cut into
/// [`ISO8608_BINS`] equal bins [a, b]. Each carries exactly the bin's share of the variance,
/// amplitude²/2 = ∫ₐᵇ Gd(n) dn = Gd(n0)·n0²·(1/a − 1/b), at a frequency drawn uniformly within the
/// middle half of the bin, [a + w/4, b − w/4], and a phase uniform in [0, 2π) (both from `road.seed`,
/// the same on every platform). The random frequencies keep the road from repeating (a grid of equal
/// steps w would repeat every 1/w = 500 m); keeping them in the middle half keeps neighbours at least
/// w/2 apart, so a record longer than about 4/w = 2 km resolves every line and its periodogram shows
/// Gd. The road has the variance of Gd over the band exactly (in the ensemble over phases).
pub fn iso8608_components(road: &Road) -> Vec<Component> {
    let mut rng = Rng::new(road.seed);
    let width = (ISO8608_N_HI - ISO8608_N_LO) / ISO8608_BINS as f64;
    let c = road.class.gd_n0() * ISO8608_N0 * ISO8608_N0;
    (0..ISO8608_BINS)
        .map(|i| {
            let a = ISO8608_N_LO + width * i as f64;
            let b = a + width;
            let n = a + width * (0.25 + 0.5 * (1.0 - rng.uniform_open0()));
            let phase = 2.0 * std::f64::consts::PI * (1.0 - rng.uniform_open0());
            Component {
                n,
                amplitude: (2.0 * c * (1.0 / a - 1.0 / b)).sqrt(),
                phase,
            }
        })
        .collect()
}

/// The ISO 8608 road at time t: zero before `road.start`, then h(x) − h(0) at distance
/// x = v·(t − start), h the sum of [`iso8608_components`]; subtracting h(0) makes the road continuous
/// where it starts. Costs one sum over all components; [`samples`] is the fast path.
fn iso8608_profile(road: &Road, t: f64) -> f64 {
    let tau = t - road.start;
    if tau < 0.0 {
        return 0.0;
    }
    let x = road.speed_kmh / 3.6 * tau;
    let two_pi = 2.0 * std::f64::consts::PI;
    iso8608_components(road)
        .iter()
        .map(|c| c.amplitude * (libm::cos(two_pi * c.n * x + c.phase) - libm::cos(c.phase)))
        .sum()
}

/// The ISO 8608 road on the time grid (`samples` samples at step dt), as [`iso8608_profile`] but
/// leaving out components above the grid's Nyquist frequency (v·n > 1/(2·dt)), which the samples
/// cannot carry. Each phasor advances by one complex rotation per step and is re-seeded from `libm`'s
/// sin/cos every [`RESEED`] steps, so rounding cannot drift; components are processed [`LANES`] at a
/// time (independent rotations, a fixed summation order, so every platform gives the same bits).
pub fn iso8608_samples(road: &Road, dt: f64, samples: usize) -> Vec<f64> {
    let mut out = vec![0.0; samples];
    let v = road.speed_kmh / 3.6;
    let two_pi = 2.0 * std::f64::consts::PI;
    let Some(k0) = (0..samples).find(|&k| sample_time(k, dt) >= road.start) else {
        return out;
    };
    let nyquist = 0.5 / dt;
    let comps: Vec<Component> = iso8608_components(road)
        .into_iter()
        .filter(|c| v * c.n <= nyquist)
        .collect();
    let offset: f64 = comps.iter().map(|c| c.amplitude * libm::cos(c.phase)).sum();
    for chunk in comps.chunks(LANES) {
        let mut amp = [0.0; LANES];
        let mut n = [0.0; LANES];
        let mut phase = [0.0; LANES];
        let mut step_cos = [1.0; LANES];
        let mut step_sin = [0.0; LANES];
        for (l, c) in chunk.iter().enumerate() {
            amp[l] = c.amplitude;
            n[l] = c.n;
            phase[l] = c.phase;
            step_cos[l] = libm::cos(two_pi * c.n * v * dt);
            step_sin[l] = libm::sin(two_pi * c.n * v * dt);
        }
        let mut re = [0.0; LANES];
        let mut im = [0.0; LANES];
        for (block, zs) in out[k0..].chunks_mut(RESEED).enumerate() {
            let k = k0 + block * RESEED;
            let x = v * (sample_time(k, dt) - road.start);
            for l in 0..LANES {
                let angle = two_pi * n[l] * x + phase[l];
                re[l] = amp[l] * libm::cos(angle);
                im[l] = amp[l] * libm::sin(angle);
            }
            for z in zs.iter_mut() {
                let mut sum = 0.0;
                for l in 0..LANES {
                    sum += re[l];
                    let r = re[l] * step_cos[l] - im[l] * step_sin[l];
                    im[l] = re[l] * step_sin[l] + im[l] * step_cos[l];
                    re[l] = r;
                }
                *z += sum;
            }
        }
    }
    for z in out[k0..].iter_mut() {
        *z -= offset;
    }
    out
}

/// Components summed together by [`iso8608_samples`].
pub const LANES: usize = 8;
/// Steps between exact re-seeds of the phasors in [`iso8608_samples`].
pub const RESEED: usize = 1024;

/// The deterministic part of the road at time t.
pub fn profile(road: &Road, t: f64) -> f64 {
    match road.kind {
        RoadKind::Bump => bump(road, bump_period(road), t),
        RoadKind::Step => {
            if t >= road.start {
                road.height
            } else {
                0.0
            }
        }
        RoadKind::Iso8608 => iso8608_profile(road, t),
    }
}

/// The bump's duration, s.
#[inline(always)]
fn bump_period(road: &Road) -> f64 {
    road.length / (road.speed_kmh / 3.6)
}

/// The bump of duration `period` at time `t`.
#[inline]
fn bump(road: &Road, period: f64, t: f64) -> f64 {
    let tau = t - road.start;
    // A bump so short that its period underflows to 0 is no bump (and 0/0 would be NaN).
    if period > 0.0 && (0.0..=period).contains(&tau) {
        0.5 * road.height * (1.0 - libm::cos(2.0 * std::f64::consts::PI * tau / period))
    } else {
        0.0
    }
}

/// Time of the sample k.
#[inline]
pub fn sample_time(k: usize, dt: f64) -> f64 {
    k as f64 * dt
}

/// Band-limited white noise as Simulink makes it, sampled on the time grid: value j (Gaussian, variance
/// power / sample_time) is held for t in [j·Ts, (j+1)·Ts).
pub fn noise_samples(noise: &Noise, dt: f64, samples: usize) -> Vec<f64> {
    let mut rng = Rng::new(noise.seed);
    let sd = (noise.power / noise.sample_time).sqrt();
    let mut out = Vec::with_capacity(samples);
    let mut current_index: Option<u64> = None;
    let mut value = 0.0;
    for k in 0..samples {
        // A small guard so that t = j·Ts lands in hold interval j despite rounding.
        let j = ((sample_time(k, dt) / noise.sample_time) + 1e-9).floor() as u64;
        while current_index != Some(j) {
            value = sd * rng.gaussian();
            current_index = Some(current_index.map_or(0, |c| c + 1));
        }
        out.push(value);
    }
    out
}

/// The road of a scenario at every sample (profile plus noise, if any).
pub fn samples(s: &Scenario) -> Vec<f64> {
    let n = s.steps() + 1;
    let mut zr: Vec<f64> = match s.road.kind {
        RoadKind::Iso8608 => iso8608_samples(&s.road, s.dt, n),
        _ => profile_samples(s).collect(),
    };
    if let Some(noise) = &s.noise {
        for (z, w) in zr.iter_mut().zip(noise_samples(noise, s.dt, n)) {
            *z += w;
        }
    }
    zr
}

/// The samples of a bump or step profile, one per time sample.
fn profile_samples(s: &Scenario) -> impl Iterator<Item = f64> + '_ {
    // The bump's period once, not per sample (the same value).
    let period = bump_period(&s.road);
    (0..s.steps() + 1).map(move |k| {
        let t = sample_time(k, s.dt);
        match s.road.kind {
            RoadKind::Bump => bump(&s.road, period, t),
            _ => profile(&s.road, t),
        }
    })
}

/// [`samples`] in one shared allocation, never copied (a copy of a long run's samples costs as much
/// as computing them, in first-touch page faults). Natively, a bump without noise writes only the
/// samples around it ([`bump_samples`]); the wasm build, whose size is budgeted and whose memory is
/// reused, writes every sample.
pub fn shared_samples(s: &Scenario) -> Samples {
    #[cfg(not(target_arch = "wasm32"))]
    if let (RoadKind::Bump, None) = (s.road.kind, &s.noise) {
        if let Some((values, flat_from)) = bump_samples(s) {
            return std::sync::Arc::new(RoadSamples { values, flat_from });
        }
    }
    std::sync::Arc::new(samples(s).into())
}

/// Road samples shared between the engine, its jobs and the analyses, never copied.
pub type Samples = std::sync::Arc<RoadSamples>;

/// The road at every sample (a slice through `Deref`), and the index from which every sample is
/// +0.0, so that a pass can leave that stretch of memory unread.
#[derive(Clone, Default)]
pub struct RoadSamples {
    values: Vec<f64>,
    flat_from: usize,
}

impl RoadSamples {
    /// Every sample from this index on is +0.0 (the length where that is not known).
    pub fn flat_from(&self) -> usize {
        self.flat_from
    }
}

impl PartialEq for RoadSamples {
    /// The samples alone (where their flat end is known is not part of them).
    fn eq(&self, other: &Self) -> bool {
        self.values == other.values
    }
}

impl std::fmt::Debug for RoadSamples {
    /// As the samples' slice.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.values.fmt(f)
    }
}

impl From<Vec<f64>> for RoadSamples {
    /// Samples whose flat end is not known.
    fn from(values: Vec<f64>) -> RoadSamples {
        let flat_from = values.len();
        RoadSamples { values, flat_from }
    }
}

impl std::ops::Deref for RoadSamples {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.values
    }
}

/// A bump's samples written into zeroed memory, only around the bump, and the end of that window:
/// every other sample is +0.0, as [`bump`] gives it, and a long run's flat stretches are never
/// written (a fresh page that is only read costs far less than one written). `None` where the
/// window around the bump is not found safely: a start before 0 (which validation rejects) or not
/// finite, a period not finite, or times beyond 2^50 samples, where rounding could move a sample
/// across the window's ends.
#[cfg(not(target_arch = "wasm32"))]
fn bump_samples(s: &Scenario) -> Option<(Vec<f64>, usize)> {
    let n = s.steps() + 1;
    let period = bump_period(&s.road);
    // Two samples' margin on each side: below 2^50 samples, k·dt, start/dt and (start + period)/dt
    // are each within far less than a sample of their exact values.
    let first = s.road.start / s.dt - 2.0;
    let end = (s.road.start + period) / s.dt + 2.0;
    let limit = (1u64 << 50) as f64;
    let start_ok = s.road.start >= 0.0;
    if !(start_ok && first.is_finite() && end.is_finite() && period >= 0.0 && end < limit) {
        return None;
    }
    let window = (first.max(0.0) as usize).min(n)..(end.ceil() as usize).min(n);
    // Zeroed memory, whose pages are not touched until used (`vec!` of 0.0 allocates it zeroed).
    let mut zr = vec![0.0; n];
    let flat_from = window.end;
    for k in window {
        zr[k] = bump(&s.road, period, sample_time(k, s.dt));
    }
    Some((zr, flat_from))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::Noise;

    /// The samples of a bump or a step are `profile` at each sample time, bit for bit (the samples
    /// take the bump's period once), for short, long and vanishing bumps.
    #[test]
    fn the_samples_are_the_profile_at_each_time() {
        for kind in [RoadKind::Bump, RoadKind::Step] {
            for (length, speed_kmh) in [(5.0, 36.0), (0.3, 120.0), (80.0, 5.0), (1e-320, 200.0)] {
                let mut s = Scenario::default();
                s.road.kind = kind;
                s.road.length = length;
                s.road.speed_kmh = speed_kmh;
                let got = samples(&s);
                assert_eq!(got.len(), s.steps() + 1);
                for (k, z) in got.iter().enumerate() {
                    let want = profile(&s.road, sample_time(k, s.dt));
                    assert_eq!(
                        z.to_bits(),
                        want.to_bits(),
                        "{kind:?} {length} {speed_kmh} at {k}"
                    );
                }
            }
        }
    }

    /// A bump written only around its window gives every bit of the samples, wherever the bump lies:
    /// before the run, across its start or end, after it, vanishing, at odd steps and far starts.
    #[test]
    fn a_bump_written_around_its_window_gives_the_samples() {
        let mut seen = 0;
        for dt in [1e-3, 1e-4, 0.0137, 0.25] {
            for start in [
                -0.3,
                0.0,
                1e-3,
                0.5 + 1e-9,
                1.0,
                4.99,
                5.0,
                7.0,
                1e9,
                1e12,
                -1e12,
            ] {
                for (length, speed, height) in [
                    (5.0, 54.0, 0.1),
                    (5.0, 54.0, -0.1),
                    (1e-300, 54.0, 0.1),
                    (0.0, 54.0, 0.1),
                    (80.0, 10.0, -0.1),
                ] {
                    let mut s = Scenario {
                        dt,
                        ..Scenario::default()
                    };
                    s.road.start = start;
                    s.road.length = length;
                    s.road.speed_kmh = speed;
                    s.road.height = height;
                    let want: Vec<u64> = samples(&s).iter().map(|z| z.to_bits()).collect();
                    let shared = shared_samples(&s);
                    let got: Vec<u64> = shared.iter().map(|z| z.to_bits()).collect();
                    assert_eq!(got, want, "dt {dt}, start {start}, length {length}");
                    // Every sample from `flat_from` on is +0.0.
                    assert!(shared.flat_from() <= got.len());
                    assert!(got[shared.flat_from()..].iter().all(|b| *b == 0));
                    seen += bump_samples(&s).is_some() as usize;
                }
            }
        }
        // The window is found for all but the starts before 0 and those beyond 2^50 samples.
        assert!(seen >= 4 * 8 * 4, "{seen}");
    }

    #[test]
    fn the_shared_samples_are_the_samples() {
        for kind in [RoadKind::Bump, RoadKind::Step, RoadKind::Iso8608] {
            for noise in [
                None,
                Some(Noise {
                    power: 1e-6,
                    sample_time: 0.01,
                    seed: 3,
                }),
            ] {
                let mut s = Scenario {
                    noise,
                    ..Scenario::default()
                };
                s.road.kind = kind;
                let want: Vec<u64> = samples(&s).iter().map(|z| z.to_bits()).collect();
                let got: Vec<u64> = shared_samples(&s).iter().map(|z| z.to_bits()).collect();
                assert_eq!(got, want, "{kind:?}, noise {noise:?}");
                assert_eq!(got.len(), s.steps() + 1);
            }
        }
    }
}
