//! Road profiles zr(t), sampled at t = 0, dt, …, duration (both ends), linear between samples.

use crate::rng::Rng;
use crate::scenario::{Noise, Road, RoadKind, Scenario};

/// The deterministic part of the road at time t.
pub fn profile(road: &Road, t: f64) -> f64 {
    match road.kind {
        RoadKind::Bump => {
            let period = road.length / (road.speed_kmh / 3.6);
            let tau = t - road.start;
            if (0.0..=period).contains(&tau) {
                0.5 * road.height * (1.0 - (2.0 * std::f64::consts::PI * tau / period).cos())
            } else {
                0.0
            }
        }
        RoadKind::Step => {
            if t >= road.start {
                road.height
            } else {
                0.0
            }
        }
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
    let mut zr: Vec<f64> = (0..n).map(|k| profile(&s.road, sample_time(k, s.dt))).collect();
    if let Some(noise) = &s.noise {
        for (z, w) in zr.iter_mut().zip(noise_samples(noise, s.dt, n)) {
            *z += w;
        }
    }
    zr
}
