//! j_bound (the LQR of the plant with the road filter) and `tune-pid`:
//!
//! - a seeded property over vehicles, mass errors, roads and both weightings: every stable controller
//!   (passive, LQR, random PIDs) has J ≥ j_bound (the Ok/Err counts are printed);
//! - the bound is attained: the full-information controller Fa = −K x − kr·zr of a CARE on the
//!   augmented plant built here costs exactly j_bound by the frequency-domain quadrature;
//! - `tune-pid` on the paper's case (road class C): every pole (eigenvalues here) at real part
//!   ≤ −0.1, its J equal to the quadrature's, within 1.05 × j_lqr and above j_bound; no small change
//!   of a gain lowers J; the same result on every run and through the CLI; both loops off is a clear
//!   error naming `pid`.

use std::process::Command;

use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngAlgorithm, RngSeed, TestRunner};
use sprung::core::bound::j_bound;
use sprung::core::random_road::{self, CostWeights, RoadModel};
use sprung::core::scenario::{Limits, PidConfig, PidLoop, RoadClass, Weighting};
use sprung::core::{closed_loop, lqr, tune};
use sprung::numeric::riccati::care_cross;
use sprung::present::export::tune_report;
use sprung::{Error, Scenario, Suspension};

mod quad;
use quad::Control;

const BIN: &str = env!("CARGO_BIN_EXE_sprung");

/// The seed of the property (unless `PROPTEST_RNG_SEED` is set).
const SEED: u64 = 0x0007_B00D;

fn config(cases: u32) -> Config {
    let mut c = Config {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(SEED),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/tuning.proptest-regressions",
        ))),
        ..Config::default()
    };
    if let Ok(n) = std::env::var("PROPTEST_CASES") {
        c.cases = n.parse().unwrap_or(cases);
    }
    if std::env::var("PROPTEST_RNG_SEED").is_ok() {
        c.rng_seed = Config::default().rng_seed;
    }
    c
}

/// J of one suspension of `s` by the crate's figures (`Err` when the loop is not stable).
fn j_of(s: &Scenario, which: Suspension, k: &[f64; 4]) -> sprung::Result<f64> {
    let cl = closed_loop::build(s, which, k);
    random_road::figures(
        &cl,
        &s.plant_vehicle(),
        &RoadModel::of(&s.road),
        &CostWeights::of(&s.lqr),
        "pid",
    )
    .map(|f| f.lqr_cost)
}

/// J by the quadrature of `tests/quad`.
fn j_quad(s: &Scenario, ctl: &Control) -> f64 {
    let (wc, w) = quad::road(s.road.speed_kmh, s.road.class.index() as u32);
    quad::cost(s, &quad::variances(&s.plant_vehicle(), ctl, wc, w))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[derive(Debug, Default)]
struct Tally {
    scenarios: usize,
    bound_err: usize,
    ok: [usize; 3],
    err: [usize; 3],
    lowest_efficiency: f64,
    highest_efficiency: f64,
}

fn pid_loop() -> impl Strategy<Value = PidLoop> {
    (
        prop::bool::weighted(0.85),
        prop::option::weighted(0.8, 1.0f64..4.5),
        prop::option::weighted(0.4, 0.0f64..3.0),
        prop::option::weighted(0.7, 1.0f64..4.0),
        prop::sample::select(vec![0.0, 30.0, 100.0, 300.0]),
    )
        .prop_map(|(enabled, kp, ki, kd, n)| PidLoop {
            enabled,
            kp: kp.map_or(0.0, |e| 10f64.powf(e)),
            ki: ki.map_or(0.0, |e| 10f64.powf(e)),
            kd: kd.map_or(0.0, |e| 10f64.powf(e)),
            n,
        })
}

#[test]
fn every_stable_controller_costs_at_least_j_bound() {
    let tally = std::cell::RefCell::new(Tally {
        lowest_efficiency: f64::INFINITY,
        ..Tally::default()
    });
    let vehicle = (
        150.0f64..450.0,
        25.0f64..70.0,
        1e4f64..6e4,
        300.0f64..4000.0,
        5e4f64..3e5,
        prop::sample::select(vec![0.0, 0.0, 100.0, 500.0]),
    );
    let road = (0usize..8, 10.0f64..150.0, -0.3f64..0.5);
    let weights = (
        any::<bool>(),
        prop::array::uniform4(-1.5f64..1.5),
        -2.0f64..2.0,
    );
    let pids = prop::collection::vec((pid_loop(), pid_loop()), 3);
    let strategy = (vehicle, road, weights, pids);
    let result = TestRunner::new(config(40)).run(
        &strategy,
        |((ms, mus, ks, bs, kus, bus), (class, speed, err), (output, e, r_exp), pids)| {
            let mut s = Scenario::default();
            s.vehicle.sprung_mass = ms;
            s.vehicle.unsprung_mass = mus;
            s.vehicle.suspension_stiffness = ks;
            s.vehicle.suspension_damping = bs;
            s.vehicle.tyre_stiffness = kus;
            s.vehicle.tyre_damping = bus;
            s.sprung_mass_error = err;
            s.road.class = RoadClass::ALL[class];
            s.road.speed_kmh = speed;
            if output {
                let d = Limits::default();
                s.lqr.weighting = Weighting::Output;
                s.lqr.limits = Limits {
                    body_accel: d.body_accel * 10f64.powf(e[0]),
                    travel: d.travel * 10f64.powf(e[1]),
                    tyre_defl: d.tyre_defl * 10f64.powf(e[2]),
                    force: d.force * 10f64.powf(e[3]),
                };
            } else {
                s.lqr.q = vec![
                    1e10 * 10f64.powf(e[0]),
                    1e8 * 10f64.powf(e[1]),
                    10f64.powf(e[2]),
                    10f64.powf(e[3]),
                ];
                s.lqr.r = 10f64.powf(r_exp);
            }
            s.validate()
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut t = tally.borrow_mut();
            t.scenarios += 1;
            let jb = match j_bound(&s) {
                Ok(j) => j,
                Err(_) => {
                    t.bound_err += 1;
                    return Ok(());
                }
            };
            prop_assert!(jb > 0.0 && jb.is_finite(), "j_bound {jb}");
            let mut check = |i: usize,
                             j: sprung::Result<f64>,
                             what: &str|
             -> Result<(), TestCaseError> {
                match j {
                    Ok(j) => {
                        t.ok[i] += 1;
                        prop_assert!(j >= jb * (1.0 - 1e-9), "{what}: J = {j} < j_bound = {jb}");
                        t.lowest_efficiency = t.lowest_efficiency.min(jb / j);
                        t.highest_efficiency = t.highest_efficiency.max(jb / j);
                    }
                    Err(_) => t.err[i] += 1,
                }
                Ok(())
            };
            check(0, j_of(&s, Suspension::Passive, &[0.0; 4]), "passive")?;
            let lqr_j =
                lqr::design(&s.vehicle, &s.lqr).and_then(|d| j_of(&s, Suspension::Lqr, &d.k));
            check(2, lqr_j, "lqr")?;
            for (body, travel) in pids {
                let mut p = s.clone();
                p.pid = PidConfig { body, travel };
                check(
                    1,
                    j_of(&p, Suspension::Pid, &[0.0; 4]),
                    &format!("pid {:?}", p.pid),
                )?;
            }
            Ok(())
        },
    );
    let t = tally.into_inner();
    println!(
        "j_bound ≤ J: {} scenarios ({} without a bound); Ok/Err passive {}/{}, LQR {}/{}, PID {}/{}; \
         efficiency j_bound/J from {:.3} to {:.6}",
        t.scenarios,
        t.bound_err,
        t.ok[0],
        t.err[0],
        t.ok[2],
        t.err[2],
        t.ok[1],
        t.err[1],
        t.lowest_efficiency,
        t.highest_efficiency
    );
    if let Err(e) = result {
        panic!("{e}");
    }
    assert_eq!(t.bound_err, 0, "{t:?}");
    assert!(t.ok[1] >= 10, "too few stable PIDs to mean anything: {t:?}");
}

/// K and kr of the LQR on the augmented plant ξ = [x; zr], built here: ξ' = Aa ξ + Ba Fa + g w.
fn full_information(s: &Scenario) -> ([f64; 4], f64) {
    let v = s.plant_vehicle();
    let (a, b) = quad::plant(&v);
    let br = quad::b_road(&v);
    let (q, n, r) = quad::weights(&v, &s.lqr);
    let wc = quad::road(s.road.speed_kmh, s.road.class.index() as u32).0;
    let mut aa = DMatrix::<f64>::zeros(5, 5);
    aa.view_mut((0, 0), (4, 4)).copy_from(&a);
    // zr' = −ωc zr + w enters the plant through b_road.
    for i in 0..4 {
        aa[(i, 4)] = -wc * br[i];
    }
    aa[(4, 4)] = -wc;
    let mut ba = DMatrix::<f64>::zeros(5, 1);
    ba.view_mut((0, 0), (4, 1)).copy_from(&b);
    let mut qa = DMatrix::<f64>::zeros(5, 5);
    qa.view_mut((0, 0), (4, 4)).copy_from(&q);
    let mut na = DMatrix::<f64>::zeros(5, 1);
    na.view_mut((0, 0), (4, 1)).copy_from(&n);
    let sol = care_cross(&aa, &ba, &qa, &r, &na).unwrap();
    let k = sol.k;
    ([k[(0, 0)], k[(0, 1)], k[(0, 2)], k[(0, 3)]], k[(0, 4)])
}

#[test]
fn j_bound_is_attained_by_the_full_information_controller() {
    let mut cases = Vec::new();
    for w in [Weighting::State, Weighting::Output] {
        for (class, speed, err) in [
            (RoadClass::C, 72.0, 0.0),
            (RoadClass::A, 36.0, 0.2),
            (RoadClass::E, 108.0, -0.2),
        ] {
            let mut s = Scenario::default();
            s.lqr.weighting = w;
            s.road.class = class;
            s.road.speed_kmh = speed;
            s.sprung_mass_error = err;
            cases.push(s);
        }
    }
    let mut s = Scenario::default();
    s.vehicle.tyre_damping = 200.0;
    s.lqr.weighting = Weighting::Output;
    cases.push(s);
    let mut worst = 0.0f64;
    for s in &cases {
        let jb = j_bound(s).unwrap();
        let (k, kr) = full_information(s);
        let jq = j_quad(s, &Control::FullInformation(k, kr));
        let e = rel(jb, jq);
        worst = worst.max(e);
        assert!(
            e <= 1e-6,
            "{:?} {:?}: j_bound {jb} vs {jq}",
            s.lqr.weighting,
            s.road
        );
        // Without the road feedforward (kr = 0) the same gains cost more.
        let j0 = j_quad(s, &Control::FullInformation(k, 0.0));
        assert!(j0 > jq, "kr = 0: {j0} vs {jq}");
    }
    println!("j_bound vs quadrature of the full-information LQR: worst relative {worst:.1e}");
}

#[test]
fn tune_pid_on_the_paper_case() {
    let s = Scenario::default();
    assert_eq!(s.road.class, RoadClass::C);
    let r = tune::tune(&s).unwrap();
    println!(
        "tune-pid: J {:.6e} (LQR {:.6e}, bound {:.6e}, passive {:.6e}), {} evaluations, gains {:?}",
        r.j_pid_tuned,
        r.j_lqr,
        r.j_bound,
        r.j_passive,
        r.evaluations,
        tune::gains_of(&r.pid)
    );
    // Every pole at real part ≤ −0.1.
    let mut t = s.clone();
    t.pid = r.pid;
    let cl = closed_loop::build(&t, Suspension::Pid, &[0.0; 4]);
    let max_re =
        cl.a.complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max);
    assert!(max_re <= -tune::MARGIN + 1e-9, "max Re {max_re}");
    // N and the enabled flags are kept.
    assert_eq!(r.pid.body.n, s.pid.body.n);
    assert_eq!(r.pid.travel.n, s.pid.travel.n);
    assert!(r.pid.body.enabled && r.pid.travel.enabled);
    // The costs against the quadrature.
    let design = lqr::design(&s.vehicle, &s.lqr).unwrap();
    for (what, j, ctl) in [
        ("tuned PID", r.j_pid_tuned, Control::Pid(r.pid)),
        ("LQR", r.j_lqr, Control::StateFeedback(design.k)),
        ("passive", r.j_passive, Control::Passive),
    ] {
        let jq = j_quad(&t, &ctl);
        assert!(rel(j, jq) <= 1e-6, "{what}: {j} vs quadrature {jq}");
    }
    assert!(
        r.j_pid_tuned <= 1.05 * r.j_lqr,
        "{} vs LQR {}",
        r.j_pid_tuned,
        r.j_lqr
    );
    assert!(r.j_bound <= r.j_pid_tuned && r.j_bound <= r.j_lqr);
    assert_eq!(r.j_bound, j_bound(&s).unwrap());
    // The paper's PID is unstable, so it has no current cost.
    assert_eq!(r.j_pid_current, None);
    let rep = tune_report(&r);
    assert_eq!(rep.efficiency.pid_tuned, r.j_bound / r.j_pid_tuned);
    assert!(rep.efficiency.pid_tuned <= 1.0 && rep.efficiency.lqr <= 1.0);
    // A local minimum: no 1 % change of an active gain lowers J (or it leaves the margin).
    let g = tune::gains_of(&r.pid);
    for i in (0..6).filter(|&i| g[i] > 0.0) {
        for f in [0.99, 1.01] {
            let mut h = g;
            h[i] *= f;
            if let Some(j) = tune::pid_cost(&s, &tune::with_gains(&r.pid, &h)) {
                assert!(
                    j >= r.j_pid_tuned * (1.0 - 1e-6),
                    "gain {i} × {f}: {j} < {}",
                    r.j_pid_tuned
                );
            }
        }
    }
    // The same result through the CLI, twice, byte for byte.
    let cli = || {
        let out = Command::new(BIN).arg("tune-pid").output().unwrap();
        assert_eq!(out.status.code(), Some(0));
        assert!(out.stderr.is_empty());
        String::from_utf8(out.stdout).unwrap()
    };
    let (a, b) = (cli(), cli());
    assert_eq!(a, b, "two runs differ");
    assert_eq!(
        a,
        format!("{}\n", serde_json::to_string_pretty(&rep).unwrap())
    );
}

#[test]
fn tune_pid_with_both_loops_off_is_a_clear_error() {
    let mut s = Scenario::default();
    s.pid.body.enabled = false;
    s.pid.travel.enabled = false;
    match tune::Tuner::new(&s) {
        Err(e @ Error::Parse { .. }) => assert_eq!(e.field().as_deref(), Some("pid")),
        other => panic!("{:?}", other.map(|_| ())),
    }
    let path = std::env::temp_dir().join(format!("sprung-tuning-{}.json", std::process::id()));
    std::fs::write(
        &path,
        r#"{"pid": {"body": {"enabled": false}, "travel": {"enabled": false}}}"#,
    )
    .unwrap();
    let out = Command::new(BIN)
        .args(["tune-pid", "--config", path.to_str().unwrap()])
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&path);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert_eq!(err.lines().count(), 1, "{err:?}");
    assert!(
        err.starts_with("sprung: pid") && err.contains("nothing to tune"),
        "{err:?}"
    );
}

#[test]
fn tune_pid_with_one_loop_tunes_only_that_loop() {
    let mut s = Scenario::default();
    s.pid.travel.enabled = false;
    s.lqr.weighting = Weighting::Output;
    let r = tune::tune(&s).unwrap();
    let g = tune::gains_of(&r.pid);
    assert_eq!(&g[3..], &[0.0; 3], "the disabled loop's terms stay off");
    assert!(!r.pid.travel.enabled);
    let mut t = s.clone();
    t.pid = r.pid;
    let jq = j_quad(&t, &Control::Pid(r.pid));
    assert!(rel(r.j_pid_tuned, jq) <= 1e-6, "{} vs {jq}", r.j_pid_tuned);
    assert!(r.j_bound <= r.j_pid_tuned);
}

#[test]
fn the_pages_schedule_of_slices_and_prune_steps_gives_the_clis_result_bit_for_bit() {
    // The page runs a few cost evaluations per frame (`step_within`, cutting iterations short and
    // replaying them), then one prune term per frame (each at most one cost evaluation), then
    // `tuned`; `tune` runs everything at once. Frames of 1, 2 and 3 evaluations cut every kind of
    // iteration (a new simplex of up to 8 evaluations, a shrink) at every point.
    let s = Scenario::default();
    let whole = tune::tune(&s).unwrap();
    let mut t = tune::Tuner::new(&s).unwrap();
    let mut frames = 0usize;
    loop {
        let (before, allowed) = (t.computed, 1 + frames % 3);
        let mut asked = 0;
        let done = t.step_within(|| {
            asked += 1;
            asked < allowed
        });
        let computed = t.computed - before;
        assert!(
            computed <= allowed,
            "a frame allowed {allowed} evaluations computed {computed}"
        );
        assert!(done || computed >= 1, "a frame makes progress");
        frames += 1;
        if done {
            break;
        }
    }
    assert!(
        t.computed <= t.evaluations,
        "replayed evaluations are not computed again"
    );
    let mut prune_calls = 0;
    loop {
        let before = t.evaluations;
        let done = t.prune_step();
        assert!(
            t.evaluations - before <= 1,
            "a prune step evaluates at most once"
        );
        prune_calls += 1;
        if done {
            break;
        }
    }
    assert!(prune_calls <= 6, "{prune_calls} prune steps for 6 terms");
    let (pid, j) = t.tuned().unwrap();
    assert_eq!(j.to_bits(), whole.j_pid_tuned.to_bits());
    let bits = |g: [f64; 6]| g.map(f64::to_bits);
    assert_eq!(bits(tune::gains_of(&pid)), bits(tune::gains_of(&whole.pid)));
    assert_eq!(t.evaluations, whole.evaluations);
}
