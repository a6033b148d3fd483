//! The bit-identity fixture `tests/data/wasm_fixture.json`: numbers the core computes, written once
//! natively as f64 bit patterns (16 hex digits each), that the native build (`tests/bit_identity.rs`)
//! and the wasm build in the browser (`tests/web.rs`) must both reproduce to the last bit.
//!
//! Regenerate (only when a change of the numbers is intended, and say so in the commit):
//! `cargo test --test bit_identity -- --ignored write_wasm_fixture`.
//!
//! The committed fixture was written on an x86-64 CPU with AVX2 and FMA. nalgebra hands products of
//! dynamic matrices larger than 5×5 (the discretisation's augmented matrices are) to `matrixmultiply`,
//! which picks FMA kernels at run time; the wasm build has none, and neither has an older CPU. The
//! cases are ordered from the road generators (pure `libm`) to the full pipeline, so a failure shows
//! where the builds part.
#![allow(dead_code)] // each test file uses its own subset

use serde_json::{json, Value};
use sprung::core::comfort::WkFilter;
use sprung::core::road;
use sprung::core::scenario::{Noise, RoadClass, RoadKind};
use sprung::core::simulate::Discrete;
use sprung::{Analysis, Output, Scenario, Suspension};

/// The fixture's cases: a name, what it is, and the values.
pub fn cases() -> Vec<(&'static str, &'static str, Vec<f64>)> {
    // White noise alone (a flat road): Gaussian draws (libm log, sqrt, sin, cos) held over 3 ms.
    let mut noise = Scenario::default();
    noise.road.height = 0.0;
    noise.noise = Some(Noise {
        power: 1e-4,
        sample_time: 0.003,
        seed: 42,
    });
    noise.duration = 0.4;
    // An ISO 8608 class-D road at 72 km/h from t = 0.05 s (1410 phasors, libm sin/cos).
    let mut iso = Scenario::default();
    iso.road.kind = RoadKind::Iso8608;
    iso.road.class = RoadClass::D;
    iso.road.seed = 7;
    iso.road.start = 0.05;
    iso.duration = 0.4;
    // The paper's bump road (zr = h/2·(1 − cos(2π(t − t0)/T)) over the bump, 1.0 to 1.25 s).
    let bump = road::samples(&Scenario::default())[995..1256].to_vec();
    // The paper's case: LQR design, exact discretisation, simulation, figures.
    let paper = Analysis::run(&Scenario::default()).expect("the paper's case runs");
    // The LQR loop discretised at 1 ms (Φ, Γ and the output rows): the matrix exponential.
    let cl = sprung::core::closed_loop::build(&Scenario::default(), Suspension::Lqr, &paper.lqr.k);
    let d = sprung::core::simulate::Discrete::new(&cl, 1e-3).expect("discretises");
    let discrete: Vec<f64> = [d.phi, d.gamma, d.c].concat();
    let comfort: Vec<f64> = Suspension::ALL
        .iter()
        .flat_map(|&s| {
            let c = paper.get(s).comfort;
            [
                c.weighted_rms_accel,
                c.crest_factor,
                c.vdv,
                c.dynamic_tyre_load,
            ]
        })
        .collect();
    // Made-up loops of the orders no preset has (2, 3, 4 and 10), whose wasm loop is the pairs' only
    // here, over a road that ends flat; one output coefficient in seven is −0.0.
    let made_up = |n: usize| {
        let seed = n as f64;
        Discrete {
            n,
            phi: (0..n * n)
                .map(|k| 0.4 / n as f64 * libm::sin(seed + 1.3 * k as f64))
                .collect(),
            gamma: (0..n).map(|i| libm::cos(seed + i as f64)).collect(),
            c: (0..5 * n)
                .map(|k| match k % 7 {
                    3 => -0.0,
                    _ => libm::sin(2.0 * seed + 0.7 * k as f64),
                })
                .collect(),
            dt: 1e-3,
        }
    };
    let flat_end: Vec<f64> = (0..100)
        .map(|k| match k < 40 {
            true => 0.05 * libm::sin(0.2 * k as f64),
            false => 0.0,
        })
        .collect();
    let orders: Vec<f64> = [2, 3, 4, 10]
        .iter()
        .flat_map(|&n| made_up(n).run(&flat_end).signals.concat())
        .collect();
    // A loop that comes to rest (its state halves every step): each output's sum and last sample.
    let halving = Discrete {
        n: 3,
        phi: vec![0.5, 0.0, 0.1, 0.0, 0.5, 0.2, 0.0, 0.0, 1.0],
        gamma: vec![0.01, -0.02, 1e-3],
        c: (0..15).map(|k| 1.0 + k as f64).collect(),
        dt: 1e-3,
    };
    let road: Vec<f64> = (0..1200).map(|k| if k < 10 { 1.0 } else { 0.0 }).collect();
    let rest = halving.run(&road);
    let at_rest: Vec<f64> = rest
        .signals
        .iter()
        .flat_map(|o| [o.iter().sum::<f64>(), o[o.len() - 1]])
        .collect();
    // The Wk filter through its flush's threshold (1e-285), alternating in sign, then through ±0.0
    // and subnormal inputs.
    let odd = [0.0, -0.0, 5e-324, -1e-310, 1e-286, -1e-284, 1.0];
    let tiny: Vec<f64> = (0..2000)
        .map(|k| libm::pow(10.0, -279.0 - k as f64 / 100.0) * [1.0, -1.0][k % 2])
        .chain((0..100).map(|k| odd[(k * 5) % odd.len()]))
        .collect();
    let wk_tiny = WkFilter::new(1e-3).expect("dt").run(&tiny);
    vec![
        (
            "white_noise",
            "road::samples, flat road + noise {power 1e-4, sample_time 0.003, seed 42}, dt 1 ms, 401 samples",
            road::samples(&noise),
        ),
        (
            "iso8608",
            "road::samples, ISO 8608 class D, 72 km/h, seed 7, start 0.05 s, dt 1 ms, 401 samples",
            road::samples(&iso),
        ),
        (
            "bump_road",
            "road::samples(paper case)[995..1256]: the bump, t = 0.995 to 1.255 s",
            bump,
        ),
        (
            "lqr_gain",
            "the LQR gain K of the paper's case",
            paper.lqr.k.to_vec(),
        ),
        (
            "lqr_discrete",
            "simulate::Discrete::new(LQR loop of the paper's case, 1 ms): phi, gamma, c (row-major)",
            discrete,
        ),
        (
            "lqr_body_accel",
            "Analysis::run(paper case): LQR body acceleration, every sample (0-5 s at 1 ms)",
            paper.get(Suspension::Lqr).trace.get(Output::BodyAccel).to_vec(),
        ),
        (
            "comfort",
            "paper case: aw, crest factor, VDV, dynamic tyre load of passive, PID, LQR",
            comfort,
        ),
        (
            "made_up_orders",
            "Discrete::run of made-up loops of orders 2, 3, 4 and 10 over a road that ends flat: the five outputs of each",
            orders,
        ),
        (
            "at_rest",
            "Discrete::run of an order-3 loop whose state halves each step, 1200 samples: each output's sum and last sample",
            at_rest,
        ),
        (
            "wk_flush",
            "WkFilter::run at 1 ms of inputs from 1e-279 to 1e-299 (alternating in sign), then ±0.0 and subnormals",
            wk_tiny,
        ),
    ]
}

/// The fixture's JSON text for the current build.
pub fn fixture_json() -> String {
    let mut all = serde_json::Map::new();
    for (name, what, values) in cases() {
        let bits: Vec<String> = values
            .iter()
            .map(|v| format!("{:016x}", v.to_bits()))
            .collect();
        all.insert(name.into(), json!({"what": what, "bits": bits}));
    }
    let root = json!({
        "about": "f64 bit patterns (hex) computed natively by tests/bits/mod.rs; native and wasm must match them bit for bit. Regenerate: cargo test --test bit_identity -- --ignored write_wasm_fixture",
        "cases": all,
    });
    serde_json::to_string_pretty(&root).unwrap() + "\n"
}

/// Compares the current build with the fixture text: every case present, the same number of values,
/// every value the same bits. Returns the number of values compared, or, per case that differs, how
/// many values differ and the first few.
pub fn compare(fixture: &str) -> Result<usize, String> {
    let root: Value = serde_json::from_str(fixture).map_err(|e| e.to_string())?;
    let mut compared = 0;
    let mut report = Vec::new();
    for (name, _, values) in cases() {
        let Some(want) = root["cases"][name]["bits"].as_array() else {
            return Err(format!("{name}: missing from the fixture"));
        };
        if want.len() != values.len() {
            return Err(format!(
                "{name}: {} values, the fixture has {}",
                values.len(),
                want.len()
            ));
        }
        let mut differ = Vec::new();
        for (i, (w, v)) in want.iter().zip(&values).enumerate() {
            let w = u64::from_str_radix(w.as_str().unwrap_or(""), 16).map_err(|e| e.to_string())?;
            compared += 1;
            if w != v.to_bits() {
                differ.push((i, *v, f64::from_bits(w)));
            }
        }
        if !differ.is_empty() {
            let worst = differ
                .iter()
                .map(|(_, v, w)| ((v - w) / w).abs())
                .fold(0.0, f64::max);
            report.push(format!(
                "{name}: {} of {} values differ (worst relative {worst:.1e}); first: {}",
                differ.len(),
                values.len(),
                differ
                    .iter()
                    .take(3)
                    .map(|(i, v, w)| format!("[{i}] {v:e} vs {w:e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
    }
    if report.is_empty() {
        Ok(compared)
    } else {
        Err(report.join("\n"))
    }
}
