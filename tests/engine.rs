//! The cached pipeline redoes only what a change needs (checked through `Engine::recomputed`), keeps the
//! last good analysis on error, and always equals a fresh `Analysis::run` of the same scenario.

use sprung::core::analysis::Recomputed;
use sprung::{Analysis, Engine, Scenario};

fn warmed() -> Engine {
    let mut e = Engine::default();
    e.update(&Scenario::default()).unwrap();
    e
}

/// Updates `e` to `s` and checks the result against a fresh run, and its comfort figures (which the
/// simulation's pass computes on the way, natively) against those of its traces.
fn update(e: &mut Engine, s: &Scenario) -> Recomputed {
    let cached = e.update(s).unwrap().clone();
    assert_eq!(
        cached,
        Analysis::run(s).unwrap(),
        "cache differs from a fresh run"
    );
    let wk = sprung::core::comfort::WkFilter::new(s.dt).unwrap();
    for r in &cached.suspensions {
        let want = sprung::core::comfort::assess(
            &cached.t,
            &r.trace,
            &s.plant_vehicle(),
            s.road.start,
            &wk,
        );
        assert_eq!(format!("{:?}", r.comfort), format!("{want:?}"));
    }
    e.recomputed
}

#[test]
fn first_update_computes_everything() {
    let mut e = Engine::default();
    let r = update(&mut e, &Scenario::default());
    assert!(r.lqr && r.road);
    assert_eq!(r.discretised, [true; 3]);
    assert_eq!(r.simulated, [true; 3]);
}

#[test]
fn the_same_scenario_recomputes_nothing() {
    let mut e = warmed();
    assert_eq!(update(&mut e, &Scenario::default()), Recomputed::default());
}

#[test]
fn a_road_slider_resimulates_but_neither_solves_nor_discretises() {
    let mut e = warmed();
    let mut s = Scenario::default();
    s.road.height = 0.1;
    let r = update(&mut e, &s);
    assert!(!r.lqr);
    assert!(r.road);
    assert_eq!(r.discretised, [false; 3]);
    assert_eq!(r.simulated, [true; 3]);
    s.road.speed_kmh = 50.0;
    s.road.start = 0.5;
    let r = update(&mut e, &s);
    assert!(!r.lqr && r.road);
    assert_eq!(r.discretised, [false; 3]);
}

#[test]
fn a_pid_gain_redoes_only_the_pid_suspension() {
    let mut e = warmed();
    let mut s = Scenario::default();
    s.pid.body.kp *= 1.5;
    let r = update(&mut e, &s);
    assert!(!r.lqr && !r.road);
    assert_eq!(r.discretised, [false, true, false]);
    assert_eq!(r.simulated, [false, true, false]);
    s.pid.travel.ki = 0.0; // one controller state fewer
    let r = update(&mut e, &s);
    assert_eq!(r.discretised, [false, true, false]);
}

#[test]
fn a_q_weight_resolves_the_lqr_and_redoes_only_the_lqr_suspension() {
    let mut e = warmed();
    let mut s = Scenario::default();
    s.lqr.q[0] = 2e10;
    let r = update(&mut e, &s);
    assert!(r.lqr && !r.road);
    assert_eq!(r.discretised, [false, false, true]);
    assert_eq!(r.simulated, [false, false, true]);
    s.lqr.r = 2.0;
    let r = update(&mut e, &s);
    assert!(r.lqr);
    assert_eq!(r.discretised, [false, false, true]);
}

#[test]
fn the_settling_band_recomputes_no_simulation() {
    let mut e = warmed();
    let before = e.last().unwrap().clone();
    let s = Scenario {
        settling_band: 0.05,
        ..Scenario::default()
    };
    let r = update(&mut e, &s);
    assert_eq!(r, Recomputed::default());
    let after = e.last().unwrap();
    for (a, b) in after.suspensions.iter().zip(&before.suspensions) {
        assert_eq!(a.trace, b.trace);
    }
    // The figures did change: a wider band settles no later, and sooner for some output.
    let settle = |a: &Analysis| -> Vec<f64> {
        a.suspensions
            .iter()
            .flat_map(|r| {
                r.metrics
                    .iter()
                    .map(|m| m.settling_time.unwrap_or(f64::INFINITY))
            })
            .collect()
    };
    let (wide, narrow) = (settle(after), settle(&before));
    assert!(wide.iter().zip(&narrow).all(|(w, n)| w <= n));
    assert!(wide.iter().zip(&narrow).any(|(w, n)| w < n));
}

#[test]
fn the_sprung_mass_redoes_everything_but_the_road() {
    let mut e = warmed();
    let mut s = Scenario::default();
    s.vehicle.sprung_mass = 250.0;
    let r = update(&mut e, &s);
    assert!(r.lqr && !r.road);
    assert_eq!(r.discretised, [true; 3]);
    assert_eq!(r.simulated, [true; 3]);
    // A plant error keeps the controllers (designed on the nominal vehicle) but not the loops.
    s.sprung_mass_error = 0.2;
    let r = update(&mut e, &s);
    assert!(!r.lqr && !r.road);
    assert_eq!(r.discretised, [true; 3]);
}

#[test]
fn an_invalid_scenario_is_an_error_and_keeps_the_last_analysis() {
    let mut e = warmed();
    let mut good = Scenario::default();
    good.pid.body.kd = 1e6;
    e.update(&good).unwrap();
    let kept = e.last().unwrap().clone();
    let kept_rec = e.recomputed;
    let mut bad = Vec::new();
    let mut s = good.clone();
    s.dt = -1.0;
    bad.push(s);
    let mut s = good.clone();
    s.lqr.q = vec![1.0; 3];
    bad.push(s);
    let mut s = good.clone();
    s.vehicle.sprung_mass = f64::NAN;
    bad.push(s);
    let mut s = good.clone();
    s.settling_band = 1.5;
    bad.push(s);
    for s in &bad {
        assert!(e.update(s).is_err(), "{s:?}");
        assert_eq!(e.last(), Some(&kept));
        assert_eq!(e.recomputed, kept_rec);
    }
    // And the caches still hold the good scenario: updating to it again recomputes nothing.
    assert_eq!(update(&mut e, &good), Recomputed::default());
}

#[test]
fn the_cache_equals_a_fresh_run_after_mixed_changes() {
    let mut e = Engine::default();
    let mut s = Scenario::default();
    update(&mut e, &s);
    let steps: Vec<fn(&mut Scenario)> = vec![
        |s| s.road.height = 0.05,
        |s| s.pid.travel.kp = 500.0,
        |s| s.lqr.q[1] = 5e7,
        |s| s.settling_band = 0.05,
        |s| s.sprung_mass_error = -0.1,
        |s| s.dt = 2e-3,
        |s| s.duration = 3.0,
        |s| s.pid.body.enabled = false,
        |s| s.road.kind = sprung::core::scenario::RoadKind::Step,
        |s| s.vehicle.tyre_stiffness = 150_000.0,
        |s| s.pid.body.enabled = true,
        |s| s.lqr.q[1] = 1e8,
        |s| s.dt = 1e-3,
        |s| *s = Scenario::default(),
    ];
    for (i, change) in steps.iter().enumerate() {
        change(&mut s);
        update(&mut e, &s);
        // An invalid scenario in between changes nothing.
        if i % 3 == 0 {
            let mut bad = s.clone();
            bad.duration = 0.0;
            assert!(e.update(&bad).is_err());
            assert_eq!(e.last().unwrap(), &Analysis::run(&s).unwrap());
        }
    }
    assert_eq!(
        e.last().unwrap(),
        &Analysis::run(&Scenario::default()).unwrap()
    );
}

/// The staged update (begin / step / finish) gives exactly what `update` gives, reports progress
/// from 0 to 1 in `Job::STAGES` steps, and leaves the last analysis alone until it is finished.
#[test]
fn a_staged_update_equals_a_whole_one_and_commits_only_at_the_end() {
    use sprung::Job;
    let base = Scenario::default();
    let mut engine = Engine::default();
    engine.update(&base).unwrap();
    let before = engine.last().unwrap().clone();

    let mut changed = base.clone();
    changed.road.height = 0.05;
    let mut job = engine.begin(&changed).unwrap();
    let mut seen = vec![job.progress()];
    while !engine.step(&mut job) {
        seen.push(job.progress());
        assert_eq!(engine.last().unwrap(), &before, "committed before finish");
    }
    seen.push(job.progress());
    assert_eq!(seen.len(), Job::STAGES + 1);
    assert!(seen.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(seen[0], 0.0);
    assert_eq!(*seen.last().unwrap(), 1.0);
    let staged = engine.finish(job).clone();
    assert_eq!(staged, Analysis::run(&changed).unwrap());

    // A job that is dropped half-way changes nothing.
    let mut other = changed.clone();
    other.vehicle.sprung_mass = 300.0;
    let mut job = engine.begin(&other).unwrap();
    engine.step(&mut job);
    drop(job);
    assert_eq!(engine.last().unwrap(), &staged);
}

/// `Analysis::figures` (what `sprung metrics` prints, without traces) gives the figures of
/// `Analysis::run` to the bit, for every preset, step, bump and random roads, a sampled loop with a
/// clipped actuator, a PID loop with more controller states, a disturbance near or after the last
/// sample, a flat road, a road so high that the weighted moments overflow, other bands and steps,
/// and 60 s.
#[test]
fn the_figures_without_traces_equal_those_of_a_whole_run() {
    use sprung::core::figures::Figures;
    use sprung::core::scenario::{Preset, RoadKind};
    let mut cases: Vec<Scenario> = Preset::ALL.iter().map(|p| p.scenario()).collect();
    for kind in [RoadKind::Step, RoadKind::Bump, RoadKind::Iso8608] {
        let mut s = Scenario::default();
        s.road.kind = kind;
        cases.push(s);
    }
    let mut hardware = Scenario::default();
    hardware.controller.sample_time = 0.005;
    hardware.actuator.max_force = Some(500.0);
    cases.push(hardware);
    let mut pid = Scenario::default();
    pid.pid.travel.kd = 1e3;
    pid.pid.travel.ki = 1.27e4;
    cases.push(pid);
    for start in [0.0, 4.999, 5.0, 7.0] {
        let mut s = Scenario::default();
        s.road.start = start;
        cases.push(s);
    }
    for height in [0.0, 1e150, -1e-300] {
        let mut s = Scenario::default();
        s.road.height = height;
        cases.push(s);
    }
    for band in [0.001, 0.3] {
        cases.push(Scenario {
            settling_band: band,
            ..Scenario::default()
        });
    }
    for (dt, duration) in [(1e-4, 1.3), (1e-2, 5.0), (1e-3, 60.0)] {
        cases.push(Scenario {
            dt,
            duration,
            ..Scenario::default()
        });
    }
    let mut compared = 0;
    for s in &cases {
        let Ok(whole) = Analysis::run(s) else {
            assert!(Analysis::figures(s).is_err(), "{s:?}");
            continue;
        };
        compared += 1;
        let figures = Analysis::figures(s).unwrap();
        let want = Figures::of(&whole);
        assert_eq!(format!("{figures:?}"), format!("{want:?}"), "{s:?}");
        assert_eq!(figures, want, "{s:?}");
    }
    assert_eq!(compared, cases.len(), "every case is a valid scenario");
}

/// The comfort figures that the simulation's pass computes on the way (the weighted moments) are those
/// of `comfort::assess` on the stored trace, bit for bit.
#[test]
fn the_comfort_figures_of_the_pass_equal_those_of_the_trace() {
    use sprung::core::comfort::{assess, WkFilter};
    use sprung::core::scenario::Preset;
    for p in Preset::ALL {
        let s = p.scenario();
        let a = Analysis::run(&s).unwrap();
        let wk = WkFilter::new(s.dt).unwrap();
        for r in &a.suspensions {
            let want = assess(&a.t, &r.trace, &s.plant_vehicle(), s.road.start, &wk);
            assert_eq!(format!("{:?}", r.comfort), format!("{want:?}"), "{p:?}");
            assert_eq!(
                r.comfort.weighted_rms_accel.to_bits(),
                want.weighted_rms_accel.to_bits()
            );
            assert_eq!(r.comfort.vdv.to_bits(), want.vdv.to_bits());
        }
    }
}
