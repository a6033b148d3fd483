//! The per-step cost of each stage of one whole analysis (BENCHMARKS.md, "Fifth pass"), in process:
//! `cargo build --release --example stage_cost && target/release/examples/stage_cost 60 20` (the
//! paper's case over 60 s, best of 20 rounds). Prints ns per sample and suspension for the simulation
//! alone, the comfort figures alone, the step figures of the five outputs, the whole
//! `Analysis::run` (which fuses the first two where it can) and `Analysis::figures` (what `sprung
//! metrics` runs: no traces); `STAGE_EACH=1` adds each loop alone.
//! glibc gives freed memory back to the kernel, so that each round faults its pages in again (about
//! 2.5 µs a page on this guest); to leave that out, run with
//! `GLIBC_TUNABLES=glibc.malloc.trim_threshold=1000000000:glibc.malloc.mmap_threshold=1000000000`.

use std::hint::black_box;
use std::time::Instant;

use sprung::core::analysis::Analysis;
use sprung::core::comfort::{self, WkFilter};
use sprung::core::metrics::step_metrics;
use sprung::core::simulate::Discrete;
use sprung::core::{closed_loop, lqr, road, Output, Suspension};
use sprung::Scenario;

fn best(rounds: usize, mut f: impl FnMut()) -> f64 {
    (0..rounds)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let duration: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(5.0);
    let rounds: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(20);
    let s = Scenario {
        duration,
        ..Scenario::default()
    };
    let design = lqr::design(&s.vehicle, &s.lqr).expect("the paper's design");
    let zr = road::samples(&s);
    let t: Vec<f64> = (0..zr.len()).map(|k| road::sample_time(k, s.dt)).collect();
    let wk = WkFilter::new(s.dt).expect("dt");
    let loops: Vec<Discrete> = Suspension::ALL
        .iter()
        .map(|w| Discrete::new(&closed_loop::build(&s, *w, &design.k), s.dt).expect("loop"))
        .collect();
    let traces: Vec<_> = loops.iter().map(|d| d.run(&zr)).collect();
    let per = |secs: f64| secs * 1e9 / (3 * zr.len()) as f64;
    let sim = best(rounds, || {
        for d in &loops {
            black_box(d.run(black_box(&zr)));
        }
    });
    if std::env::var_os("STAGE_EACH").is_some() {
        for d in &loops {
            let one = best(rounds, || {
                black_box(d.run(black_box(&zr)));
            });
            println!(
                "order {}: {:.1} ns per sample",
                d.n,
                one * 1e9 / zr.len() as f64
            );
        }
    }
    let plant = s.plant_vehicle();
    let comfort = best(rounds, || {
        for tr in &traces {
            black_box(comfort::assess(&t, tr, &plant, s.road.start, &wk));
        }
    });
    let figures = best(rounds, || {
        for tr in &traces {
            for o in Output::ALL {
                black_box(step_metrics(&t, tr.get(o), s.road.start, s.settling_band));
            }
        }
    });
    let whole = best(rounds, || {
        black_box(Analysis::run(black_box(&s)).expect("analysis"));
    });
    let lean = best(rounds, || {
        black_box(Analysis::figures(black_box(&s)).expect("figures"));
    });
    println!(
        "{} samples: simulate {:.1}, comfort {:.1}, step figures (5 outputs) {:.1}, whole analysis {:.1} ns per sample and suspension ({:.3} ms), without traces {:.1} ({:.3} ms)",
        zr.len(),
        per(sim),
        per(comfort),
        per(figures),
        per(whole),
        whole * 1e3,
        per(lean),
        lean * 1e3
    );
}
