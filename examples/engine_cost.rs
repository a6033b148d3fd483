//! The cost of one page-like engine update, for instruction counts that do not depend on the machine's
//! load: a warm `Engine` on the paper's case alternates between it and the same scenario with one
//! slider moved (`q`: `lqr.q.0` × 2, `pid`: `pid.body.kp` × 1.1, `road`: `road.height` × 1.1, `mass`:
//! `vehicle.sprung_mass` × 1.1, `band`: `settling_band` × 1.1), N updates:
//! `cargo build --release --example engine_cost &&
//!  valgrind --tool=callgrind target/release/examples/engine_cost mass 20` (instructions ÷ 21).

use sprung::core::analysis::Engine;
use sprung::Scenario;

fn main() {
    let mut args = std::env::args().skip(1);
    let slider = args.next().unwrap_or_else(|| "road".into());
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20);
    let base = Scenario::default();
    let mut moved = base.clone();
    match slider.as_str() {
        "q" => moved.lqr.q[0] *= 2.0,
        "pid" => moved.pid.body.kp *= 1.1,
        "road" => moved.road.height *= 1.1,
        "mass" => moved.vehicle.sprung_mass *= 1.1,
        "band" => moved.settling_band *= 1.1,
        other => {
            eprintln!("engine_cost: unknown slider {other:?} (q, pid, road, mass or band)");
            std::process::exit(2);
        }
    }
    let mut engine = Engine::default();
    let pair = [base, moved];
    let mut samples = 0;
    for k in 0..=n {
        match engine.update(&pair[k % 2]) {
            Ok(a) => samples += a.t.len(),
            Err(e) => {
                eprintln!("engine_cost: {e}");
                std::process::exit(1);
            }
        }
    }
    println!("{samples} samples over {} updates", n + 1);
}
