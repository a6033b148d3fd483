//! The cost of one LQR design plus its random-road figures (the unit of a trade-off map), for
//! instruction counts that do not depend on the machine's load:
//! `cargo build --release --example design_cost &&
//!  valgrind --tool=callgrind target/release/examples/design_cost 300` (instructions ÷ 300), or
//! `target/release/examples/design_cost 20000` for a wall-clock figure (µs per design). A second
//! argument `output` designs with output weighting (the trade-off map's default) instead of the
//! paper's state weights.

use sprung::core::random_road::{CostWeights, RoadModel};
use sprung::core::{closed_loop, lqr, random_road, Suspension};
use sprung::Scenario;
use std::hint::black_box;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let mut s = Scenario::default();
    if std::env::args().nth(2).as_deref() == Some("output") {
        s.lqr.weighting = sprung::core::scenario::Weighting::Output;
    }
    let (road, cost, plant) = (
        RoadModel::of(&s.road),
        CostWeights::of(&s.lqr),
        s.plant_vehicle(),
    );
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        let d = lqr::design(black_box(&s.vehicle), black_box(&s.lqr)).expect("design");
        let cl = closed_loop::build(&s, Suspension::Lqr, &d.k);
        let f = random_road::figures(&cl, &plant, &road, &cost, "lqr").expect("figures");
        acc += black_box(&f).aw;
    }
    println!(
        "{:.2} us/iter ({acc})",
        t.elapsed().as_secs_f64() * 1e6 / n as f64
    );
}
