//! Native performance budgets of the core (`cargo bench`; see BENCHMARKS.md for the figures).
//!
//! Groups: the CARE/LQR solve, the discretisation of each closed loop, the simulation of each suspension
//! (5 s at 1 ms, 60 s at 0.1 ms, over precomputed road samples), the metrics, the comfort figures, poles
//! and zeros, and one
//! warmed-up [`Engine::update`] per slider group, as the page does it; then the random-road work: an
//! LQR design with its stationary figures (state and output weighting; budget 20 µs), the trade-off
//! grid (24 × 24), a pole locus (80 values) and `tune-pid` on the paper's case (budget 1 s); and the
//! hardware mode's sampled simulations and updates against the continuous ones (budget 2×). Sample
//! sizes and measurement times are small so that the whole run takes a few minutes on a loaded 2-core
//! machine.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use sprung::core::closed_loop::{self, ClosedLoop};
use sprung::core::metrics::{extremes, step_metrics};
use sprung::core::random_road::{self, CostWeights, RoadModel};
use sprung::core::scenario::Weighting;
use sprung::core::simulate::Discrete;
use sprung::core::tradeoff::{self, GridAxis};
use sprung::core::{locus, lqr, poles, road, tune};
use sprung::{Engine, Output, Scenario, Suspension};

/// The three closed loops of a scenario, in [`Suspension::ALL`] order.
fn loops(s: &Scenario) -> Vec<(Suspension, ClosedLoop)> {
    let design = lqr::design(&s.vehicle, &s.lqr).expect("LQR design of the defaults");
    Suspension::ALL
        .iter()
        .map(|&w| (w, closed_loop::build(s, w, &design.k)))
        .collect()
}

fn bench_lqr(c: &mut Criterion) {
    let s = Scenario::default();
    let mut g = c.benchmark_group("lqr");
    g.bench_function("design", |b| {
        b.iter(|| lqr::design(black_box(&s.vehicle), black_box(&s.lqr)))
    });
    g.bench_function("care", |b| {
        let plant = sprung::core::plant::Plant::new(&s.vehicle);
        let a = nalgebra::DMatrix::from_iterator(4, 4, plant.a.iter().cloned());
        let bb = nalgebra::DMatrix::from_column_slice(4, 1, plant.b_force.as_slice());
        let q = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&s.lqr.q));
        let r = nalgebra::DMatrix::from_element(1, 1, s.lqr.r);
        b.iter(|| sprung::numeric::riccati::care(black_box(&a), &bb, &q, &r))
    });
    g.finish();
}

fn bench_discretise(c: &mut Criterion) {
    let s = Scenario::default();
    let mut g = c.benchmark_group("discretise");
    for (w, cl) in loops(&s) {
        g.bench_function(w.key(), |b| b.iter(|| Discrete::new(black_box(&cl), s.dt)));
    }
    g.finish();
}

fn bench_simulate(c: &mut Criterion) {
    for (name, duration, dt, secs) in [
        ("simulate_5s_1ms", 5.0, 1e-3, 2),
        ("simulate_60s_0.1ms", 60.0, 1e-4, 4),
    ] {
        let s = Scenario {
            duration,
            dt,
            ..Scenario::default()
        };
        let zr = road::samples(&s);
        let mut g = c.benchmark_group(name);
        g.measurement_time(Duration::from_secs(secs));
        // One element = one time step (the last sample takes only the output rows).
        g.throughput(Throughput::Elements(s.steps() as u64));
        for (w, cl) in loops(&s) {
            let d = Discrete::new(&cl, s.dt).expect("discretisation");
            g.bench_with_input(BenchmarkId::new("run", w.key()), &zr, |b, zr| {
                b.iter(|| d.run(black_box(zr)))
            });
        }
        g.finish();
    }
}

fn bench_metrics(c: &mut Criterion) {
    let s = Scenario::default();
    let zr = road::samples(&s);
    let t: Vec<f64> = (0..zr.len()).map(|k| road::sample_time(k, s.dt)).collect();
    let mut g = c.benchmark_group("metrics");
    for (w, cl) in loops(&s) {
        let trace = Discrete::new(&cl, s.dt).expect("discretisation").run(&zr);
        // What the engine computes per suspension: five step responses and the window extremes.
        g.bench_function(w.key(), |b| {
            b.iter(|| {
                let m: Vec<_> = Output::ALL
                    .iter()
                    .map(|o| {
                        step_metrics(&t, black_box(trace.get(*o)), s.road.start, s.settling_band)
                    })
                    .collect();
                (m, extremes(black_box(&trace)))
            })
        });
    }
    g.finish();
}

/// ISO 2631 comfort of one trace (what the engine adds per re-simulated suspension), for the breakdown
/// of the engine figures.
fn bench_comfort(c: &mut Criterion) {
    let s = Scenario::default();
    let zr = road::samples(&s);
    let t: Vec<f64> = (0..zr.len()).map(|k| road::sample_time(k, s.dt)).collect();
    let plant = s.plant_vehicle();
    let mut g = c.benchmark_group("comfort");
    g.bench_function("wk_filter_new", |b| {
        b.iter(|| sprung::core::comfort::WkFilter::new(black_box(s.dt)))
    });
    let filter = sprung::core::comfort::WkFilter::new(s.dt).expect("Wk filter");
    for (w, cl) in loops(&s) {
        let trace = Discrete::new(&cl, s.dt).expect("discretisation").run(&zr);
        g.bench_function(w.key(), |b| {
            b.iter(|| {
                sprung::core::comfort::assess(&t, black_box(&trace), &plant, s.road.start, &filter)
            })
        });
    }
    g.finish();
}

fn bench_poles(c: &mut Criterion) {
    let s = Scenario::default();
    let mut g = c.benchmark_group("poles");
    for (w, cl) in loops(&s) {
        g.bench_function(w.key(), |b| b.iter(|| poles::analyse(black_box(&cl))));
    }
    g.finish();
}

/// One slider move on a warmed-up engine. Each iteration alternates between two values of the slider, so
/// that every update really changes the scenario (as dragging a slider does).
fn bench_engine(c: &mut Criterion) {
    let base = Scenario::default();
    let moves: [(&str, Scenario); 4] = [
        ("q_weight", {
            let mut s = base.clone();
            s.lqr.q[0] *= 2.0;
            s
        }),
        ("pid_gain", {
            let mut s = base.clone();
            s.pid.body.kp *= 1.1;
            s
        }),
        ("road", {
            let mut s = base.clone();
            s.road.height *= 1.1;
            s
        }),
        ("sprung_mass", {
            let mut s = base.clone();
            s.vehicle.sprung_mass *= 1.1;
            s
        }),
    ];
    let mut g = c.benchmark_group("engine_update");
    g.measurement_time(Duration::from_secs(3));
    for (name, moved) in &moves {
        let mut engine = Engine::default();
        engine.update(&base).expect("defaults are valid");
        let pair = [base.clone(), moved.clone()];
        let mut k = 0usize;
        g.bench_function(*name, |b| {
            b.iter(|| {
                k += 1;
                engine.update(black_box(&pair[k % 2])).map(|a| a.t.len())
            })
        });
    }
    g.bench_function("analysis_run_cold", |b| {
        b.iter(|| sprung::Analysis::run(black_box(&base)).map(|a| a.t.len()))
    });
    g.finish();
}

/// One LQR design and its random-road figures (what a trade-off point or a weight slider costs).
fn bench_random_road(c: &mut Criterion) {
    let mut g = c.benchmark_group("random_road");
    for w in [Weighting::State, Weighting::Output] {
        let mut s = Scenario::default();
        s.lqr.weighting = w;
        let (road, cost, plant) = (
            RoadModel::of(&s.road),
            CostWeights::of(&s.lqr),
            s.plant_vehicle(),
        );
        g.bench_function(format!("lqr_design_and_figures/{}", w.key()), |b| {
            b.iter(|| {
                let d = lqr::design(black_box(&s.vehicle), black_box(&s.lqr)).expect("design");
                let cl = closed_loop::build(&s, Suspension::Lqr, &d.k);
                random_road::figures(&cl, &plant, &road, &cost, "lqr").expect("figures")
            })
        });
        // The breakdown: the figures alone (the loop's balanced Schur form is remembered from the
        // iteration before, as it is from the design's acceptance test in a map).
        let d = lqr::design(&s.vehicle, &s.lqr).expect("design");
        let cl = closed_loop::build(&s, Suspension::Lqr, &d.k);
        g.bench_function(format!("figures_only/{}", w.key()), |b| {
            b.iter(|| random_road::figures(black_box(&cl), &plant, &road, &cost, "lqr"))
        });
    }
    g.finish();
}

/// `sprung tradeoff`'s default grid in output weighting, 24 × 24 designs with their figures.
fn bench_tradeoff(c: &mut Criterion) {
    let mut s = Scenario::default();
    s.lqr.weighting = Weighting::Output;
    let axis = |key: &str| {
        let (lo, hi, _) = sprung::present::controls::slider_range(key).expect("a slider");
        GridAxis {
            key: key.into(),
            lo,
            hi,
        }
    };
    let (x, y) = (axis("lqr.limits.body_accel"), axis("lqr.limits.tyre_defl"));
    let mut g = c.benchmark_group("tradeoff");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(5));
    g.bench_function("24x24", |b| {
        b.iter(|| {
            tradeoff::Run::new(black_box(&s), x.clone(), y.clone(), 24)
                .expect("grid")
                .run_all()
                .points
                .len()
        })
    });
    g.finish();
}

/// `sprung locus --param lqr.r` at its default 80 values.
fn bench_locus(c: &mut Criterion) {
    let s = Scenario::default();
    let values = locus::values("lqr.r", 1e-6, 1e6, 80, true).expect("values");
    let mut g = c.benchmark_group("locus");
    g.bench_function("80_values_lqr.r", |b| {
        b.iter(|| locus::locus(black_box(&s), "lqr.r", &values).map(|l| l.len()))
    });
    let values = locus::values("vehicle.sprung_mass", 150.0, 400.0, 80, false).expect("values");
    g.bench_function("80_values_vehicle.sprung_mass", |b| {
        b.iter(|| locus::locus(black_box(&s), "vehicle.sprung_mass", &values).map(|l| l.len()))
    });
    g.finish();
}

/// `sprung tune-pid` on the paper's case (road class C, state weighting).
fn bench_tune(c: &mut Criterion) {
    let s = Scenario::default();
    let mut g = c.benchmark_group("tune_pid");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(10));
    g.bench_function("paper_class_c", |b| {
        b.iter(|| tune::tune(black_box(&s)).map(|r| r.evaluations))
    });
    g.finish();
}

/// The hardware mode (issue 12): one 5 s simulation at 1 ms of each active suspension, continuous
/// (the paper's) against sampled at 1 ms with the Realistic hardware preset (delay, ±2.5 kN, 10 Hz lag,
/// LQG) and against a limit alone (sampled at dt); and a warmed-up `Engine::update` of a PID gain move
/// on each of these bases. Budget: the sampled or saturated update at most 2× the continuous one.
fn bench_hardware(c: &mut Criterion) {
    use sprung::core::hardware;
    let realistic = sprung::Preset::RealisticHardware.scenario();
    let mut limited = Scenario::default();
    limited.actuator.max_force = Some(2500.0);
    let base = Scenario::default();
    let zr = road::samples(&base);
    let mut g = c.benchmark_group("hardware_simulate");
    g.throughput(Throughput::Elements(zr.len() as u64));
    for (w, cl) in loops(&base) {
        if w == Suspension::Passive {
            continue;
        }
        let d = Discrete::new(&cl, base.dt).expect("discretise");
        g.bench_function(format!("continuous/{}", w.key()), |b| {
            b.iter(|| d.run(black_box(&zr)))
        });
        for (name, s) in [("realistic", &realistic), ("limit", &limited)] {
            let design = lqr::design(&s.vehicle, &s.lqr).expect("design");
            let gains = hardware::gains(s, &design).expect("gains");
            let h = hardware::build(s, w, &gains).expect("build");
            let sm = h.sampled.expect("a sampled loop");
            g.bench_function(format!("{name}/{}", w.key()), |b| {
                b.iter(|| sm.run(black_box(&zr)))
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("hardware_update");
    g.measurement_time(Duration::from_secs(3));
    for (name, s) in [
        ("continuous", &base),
        ("realistic", &realistic),
        ("limit", &limited),
    ] {
        let mut moved = s.clone();
        moved.pid.body.kp *= 1.1;
        let mut engine = Engine::default();
        engine.update(s).expect("valid");
        let pair = [s.clone(), moved];
        let mut k = 0usize;
        g.bench_function(format!("pid_gain/{name}"), |b| {
            b.iter(|| {
                k += 1;
                engine.update(black_box(&pair[k % 2])).map(|a| a.t.len())
            })
        });
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_lqr, bench_discretise, bench_simulate, bench_metrics, bench_comfort, bench_poles, bench_engine,
        bench_random_road, bench_tradeoff, bench_locus, bench_tune, bench_hardware
}
criterion_main!(benches);
