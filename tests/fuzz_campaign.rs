//! A bounded fuzz campaign over every way text from outside reaches the core: config JSON
//! (`Scenario::from_json` → `Analysis::run`: parse → LQR → simulate → metrics), permalink fragments
//! (`permalink::decode` → `Analysis::run`) and control values (`controls::apply`), with hostile
//! generators (payload strings, extreme numbers, wrong types, broken text) and valid-range ones.
//!
//! Invariants, for every case:
//! - nothing panics;
//! - an `Err` from reading a config (or applying controls) has a field, `Error::field()` is `Some` and the
//!   one-line message names it; an `Err` from the pipeline that has a field names it;
//! - an `Ok` analysis has finite traces and figures for every suspension whose closed loop is stable
//!   (on a road below 1e100 m);
//! - `decode` always returns a valid scenario, every message it gives names a key, and
//!   `decode(encode(s)) == s` with no message for every valid `s`; `from_json(to_json_pretty(s)) == s`.
//!
//! Every scenario that reaches the pipeline is valid (read by `from_json`, decoded, or generated valid),
//! and is counted: an `Err` from it must be a named numerical reason (`common::numerical_reason`), and
//! such errors must be fewer than 0.1 % of the valid scenarios run that have a result. A valid scenario
//! that has none (`common::NoResult`: no stabilising LQR exists for its vehicle and weights, or a
//! closed loop leaves f64 within one step) must end with exactly the error that says so; it is counted
//! apart (`no result` in the counts), and an analysis of one that has no LQR is a finding. A scenario with more than
//! `MAX_CASE_STEPS` steps (a decoded fragment has the default 5000) is re-gridded to `SHORT_STEPS`
//! steps over the same window (still valid, the disturbance still in it), so none is skipped.
//!
//! Deterministic and the same on every machine: case i of a generator draws from its own generator,
//! seeded by (seed, generator name, i), whatever the number of threads; the findings are reported in
//! case order. `FUZZ_SEED` changes the seed, `FUZZ_SCALE` multiplies the case counts. Run it in
//! release: `cargo test --release --test fuzz_campaign -- --nocapture` runs at least 10⁵ cases and
//! prints `fuzz campaign: N cases, M corpus files` and the counts; a debug `cargo test` runs 0.5 % of
//! them as a smoke test. The regression corpus `tests/fuzz-corpus/` (`*.json` configs, `*.frag`
//! fragments) is replayed first.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

mod common;
mod fuzz_gen;
use common::{NoResult, Rng, Tally};
use fuzz_gen::{
    hostile_config, hostile_fragment, hostile_raw, schema_paths, valid_scenario, PAYLOADS,
};
use sprung::core::poles::Stability;
use sprung::present::controls::{self, Raw};
use sprung::present::permalink;
use sprung::{Analysis, Error, Output, Scenario};

/// Cases that simulate are kept at or below this many steps, so 10⁵ cases fit in about a minute.
const MAX_CASE_STEPS: usize = 2000;
/// A valid scenario with more steps than [`MAX_CASE_STEPS`] is run with this many, over its window.
const SHORT_STEPS: usize = 500;

/// What one property found wrong, with the input that shows it.
type Finding = String;

fn check_error(e: &Error, must_have_field: bool, input: &str) -> Result<(), Finding> {
    let msg = e.to_string();
    // A key name or value with a line break is quoted in the message as it is (the CLI collapses
    // messages to one line; the page shows them as text), so only emptiness is a fault.
    if msg.trim().is_empty() {
        return Err(format!("bad message {msg:?} for {input}"));
    }
    match e.field() {
        Some(field) => {
            let parent = field.rsplit_once('.').map_or(field.as_str(), |(p, _)| p);
            if !(msg.contains(&field) || (field.starts_with("lqr.q.") && msg.contains(parent))) {
                return Err(format!(
                    "message {msg:?} does not name {field:?}; input {input}"
                ));
            }
        }
        None if must_have_field => {
            return Err(format!("error without a field: {e:?}; input {input}"))
        }
        None => {}
    }
    Ok(())
}

fn check_analysis(s: &Scenario, a: &Analysis, input: &str) -> Result<(), Finding> {
    let n = s.steps() + 1;
    if a.t.len() != n || a.road.len() != n || a.suspensions.len() != 3 {
        return Err(format!("wrong lengths for {input}"));
    }
    let moderate_road = a.road.iter().all(|z| z.abs() <= 1e100);
    if s.road.height.abs() <= 1e100
        && s.noise.is_none_or(|n| n.power / n.sample_time <= 1e200)
        && !moderate_road
    {
        return Err(format!("non-finite or huge road for {input}"));
    }
    for r in &a.suspensions {
        if r.pole_zero.poles.iter().any(|p| p.re > 0.0)
            && r.pole_zero.stability == Stability::Stable
        {
            return Err(format!(
                "{:?} has a pole with Re > 0 but is called stable: {input}",
                r.which
            ));
        }
        if !(moderate_road && r.pole_zero.stability == Stability::Stable) {
            continue;
        }
        for (o, sig) in Output::ALL.iter().zip(&r.trace.signals) {
            if !sig.iter().all(|v| v.is_finite()) {
                return Err(format!(
                    "{:?} {o:?} trace not finite although stable: {input}",
                    r.which
                ));
            }
        }
        for (o, m) in Output::ALL.iter().zip(&r.metrics) {
            let opt = [m.rise_time, m.settling_time, m.peak_time];
            if !m.peak.is_finite() || opt.iter().flatten().any(|x| !x.is_finite()) {
                return Err(format!(
                    "{:?} {o:?} figures not finite although stable: {m:?}; {input}",
                    r.which
                ));
            }
        }
        let c = &r.comfort;
        if ![
            c.weighted_rms_accel,
            c.crest_factor,
            c.vdv,
            c.dynamic_tyre_load,
            c.working_space,
        ]
        .iter()
        .all(|x| x.is_finite())
        {
            return Err(format!(
                "{:?} comfort not finite although stable: {c:?}; {input}",
                r.which
            ));
        }
    }
    Ok(())
}

/// `s` on a coarser grid of [`SHORT_STEPS`] steps over the same window if it has more than
/// [`MAX_CASE_STEPS`]; `None` if that is not a valid scenario of at most `MAX_CASE_STEPS` steps.
fn shortened(s: &Scenario) -> Option<Scenario> {
    let mut t = s.clone();
    t.dt = s.duration / SHORT_STEPS as f64;
    // A sampled controller keeps a sample time that is a whole multiple of the new step (issue 12).
    if s.controller.sample_time > 0.0 {
        t.controller.sample_time = (s.controller.sample_time / t.dt).floor().max(1.0) * t.dt;
    }
    (t.validate().is_ok() && t.steps() <= MAX_CASE_STEPS).then_some(t)
}

/// Runs a valid scenario through the whole pipeline (on a shorter grid if it is long) and checks the
/// result; counts it in `tally`.
fn run_checked(s: &Scenario, input: &str, tally: &Tally) -> Result<(), Finding> {
    let short;
    let s = if s.steps() > MAX_CASE_STEPS {
        let Some(t) = shortened(s) else {
            tally.skipped();
            return Err(format!("could not shorten to {SHORT_STEPS} steps: {input}"));
        };
        tally.shortened();
        short = t;
        &short
    } else {
        s
    };
    match (Analysis::run(s), common::no_result(s)) {
        (Ok(_), Some(why)) if !why.may_succeed() => Err(format!(
            "an analysis although the scenario has no result ({why:?}): {input}"
        )),
        (Ok(a), _) => {
            tally.ok();
            check_analysis(s, &a, input)
        }
        (Err(e), Some(why)) if why.is_its_error(&e) => {
            tally.no_result(why);
            check_error(&e, false, input)
        }
        (Err(e), Some(NoResult::NoLqr)) => Err(format!(
            "a scenario with no stabilising LQR failed with another error: {e:?}; {input}"
        )),
        (Err(e), _) => {
            tally.example(format!("{e}; {input}"));
            if !tally.err(&e) {
                return Err(format!(
                    "a valid scenario failed without a numerical reason: {e:?}; {input}"
                ));
            }
            check_error(&e, false, input)
        }
    }
}

/// Config text → `from_json` → the pipeline.
fn check_config_text(text: &str, tally: &Tally) -> Result<(), Finding> {
    let input = format!("config {text:?}");
    match Scenario::from_json(text) {
        Err(e) => check_error(&e, true, &input),
        Ok(s) => {
            if Scenario::from_json(&s.to_json_pretty()).as_ref() != Ok(&s) {
                return Err(format!("to_json_pretty does not round-trip: {input}"));
            }
            run_checked(&s, &input, tally)
        }
    }
}

/// Fragment → `decode` → the pipeline.
fn check_fragment(fragment: &str, tally: &Tally) -> Result<(), Finding> {
    let input = format!("fragment {fragment:?}");
    let d = permalink::decode(fragment);
    if let Err(e) = d.scenario.validate() {
        return Err(format!("decode gave an invalid scenario ({e}): {input}"));
    }
    for e in &d.errors {
        if e.field.is_empty() || e.message.trim().is_empty() {
            return Err(format!("message without a key: {e:?}; {input}"));
        }
    }
    let again = permalink::decode(&permalink::encode(&d.scenario));
    if again.scenario != d.scenario || !again.errors.is_empty() {
        return Err(format!(
            "the decoded scenario does not round-trip ({:?}): {input}",
            again.errors
        ));
    }
    run_checked(&d.scenario, &input, tally)
}

/// A valid scenario: JSON and permalink round trips, then the pipeline.
fn check_valid(s: &Scenario, tally: &Tally) -> Result<(), Finding> {
    let input = format!("scenario {}", serde_json::to_string(s).unwrap_or_default());
    if let Err(e) = s.validate() {
        return Err(format!("generator made an invalid scenario ({e}): {input}"));
    }
    if Scenario::from_json(&s.to_json_pretty()).as_ref() != Ok(s) {
        return Err(format!("to_json_pretty does not round-trip: {input}"));
    }
    let f = permalink::encode(s);
    let d = permalink::decode(&f);
    if &d.scenario != s || !d.errors.is_empty() {
        return Err(format!(
            "decode(encode(s)) != s for {f:?} ({:?}): {input}",
            d.errors
        ));
    }
    run_checked(s, &input, tally)
}

/// Control values → `controls::apply` → `validate`.
fn check_apply(base: &Scenario, values: &[(String, Raw)]) -> Result<(), Finding> {
    let input = format!("apply {values:?}");
    match controls::apply(base, values) {
        Err(e) => {
            // An empty path (never a control's) is named as it was given: "".
            let empty_path_given = values.iter().any(|(p, _)| p.is_empty());
            if (e.field.is_empty() && !empty_path_given) || e.message.trim().is_empty() {
                return Err(format!("apply error without a key: {e:?}; {input}"));
            }
            Ok(())
        }
        Ok(s) => match s.validate() {
            Err(e) => check_error(&e, true, &input),
            Ok(()) => Ok(()),
        },
    }
}

/// A 64-bit FNV-1a hash of a generator's name (a stream id that does not depend on anything else).
fn stream_id(name: &str) -> u64 {
    name.bytes().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// The generator of case `i` of stream `stream`: its own sequence, whichever thread runs it.
fn case_rng(seed: u64, stream: u64, i: usize) -> Rng {
    let mut mix = Rng(seed ^ stream);
    let base = mix.next();
    let mut r = Rng(base.wrapping_add((i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03)));
    r.next(); // decorrelate neighbouring cases
    r
}

/// Runs `f` on cases `0..n` of generator `name`, over up to 4 threads that take case numbers in turn;
/// each case has its own generator ([`case_rng`]), so the cases, their results and the counts do not
/// depend on the number of threads. Returns the findings in case order (at most 20 kept).
fn campaign(
    name: &str,
    n: usize,
    seed: u64,
    count: &AtomicUsize,
    tally: &Tally,
    f: impl Fn(&mut Rng, &Tally) -> Result<(), Finding> + Sync,
) -> Vec<Finding> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .clamp(1, 4);
    let stream = stream_id(name);
    let next = AtomicUsize::new(0);
    let found: Mutex<Vec<(usize, Finding)>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            let (f, next, found) = (&f, &next, &found);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                let mut r = case_rng(seed, stream, i);
                let result =
                    catch_unwind(AssertUnwindSafe(|| f(&mut r, tally))).unwrap_or_else(|p| {
                        let msg = p
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                            .unwrap_or_default();
                        Err(format!("panic {msg:?}"))
                    });
                count.fetch_add(1, Ordering::Relaxed);
                if let Err(e) = result {
                    let mut all = found.lock().unwrap();
                    all.push((i, format!("{name} case {i}: {e}")));
                    if all.len() > 200 {
                        all.sort();
                        all.truncate(20);
                    }
                }
            });
        }
    });
    let mut all = found.into_inner().unwrap();
    all.sort();
    all.truncate(20);
    all.into_iter().map(|(_, e)| e).collect()
}

/// The corpus files, sorted by name.
fn corpus() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz-corpus");
    let mut files: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "frag"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
            (name, text)
        })
        .collect();
    files.sort();
    files
}

fn replay(name: &str, text: &str, tally: &Tally) -> Result<(), Finding> {
    catch_unwind(AssertUnwindSafe(|| {
        if name.ends_with(".json") {
            check_config_text(text, tally)
        } else {
            check_fragment(text.trim_end_matches('\n'), tally)
        }
    }))
    .unwrap_or_else(|_| Err("panic".into()))
    .map_err(|e| format!("corpus {name}: {e}"))
}

#[test]
fn corpus_replays_clean() {
    let files = corpus();
    assert!(files.len() >= 10, "only {} corpus files", files.len());
    let tally = Tally::default();
    let findings: Vec<Finding> = files
        .iter()
        .filter_map(|(name, text)| replay(name, text, &tally).err())
        .collect();
    println!("corpus: {} files, {}", files.len(), tally.summary());
    assert!(findings.is_empty(), "{findings:#?}");
    assert_eq!(tally.skips(), 0, "{}", tally.summary());
}

#[test]
fn case_sets_do_not_depend_on_threads() {
    // The same (seed, stream, i) always gives the same case, and neighbouring cases differ.
    let a: Vec<u64> = (0..4)
        .map(|i| case_rng(7, stream_id("x"), i).next())
        .collect();
    let b: Vec<u64> = (0..4)
        .map(|i| case_rng(7, stream_id("x"), i).next())
        .collect();
    assert_eq!(a, b);
    assert!(a.windows(2).all(|w| w[0] != w[1]), "{a:?}");
    assert_ne!(
        case_rng(7, stream_id("x"), 0).next(),
        case_rng(7, stream_id("y"), 0).next()
    );
}

#[test]
fn fuzz_campaign() {
    let started = std::time::Instant::now();
    let scale: f64 = std::env::var("FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) { 0.005 } else { 1.0 });
    let seed: u64 = std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5EED_2024);
    let n = |base: usize| ((base as f64 * scale).round() as usize).max(1);
    let paths = schema_paths();
    let mut keys: Vec<String> = controls::all_specs().map(|s| s.path.to_string()).collect();
    keys.extend(paths.iter().cloned());
    let files = corpus();
    let count = AtomicUsize::new(0);
    let mut findings = Vec::new();
    let corpus_tally = Tally::default();
    for (name, text) in &files {
        count.fetch_add(1, Ordering::Relaxed);
        if let Err(e) = replay(name, text, &corpus_tally) {
            findings.push(e);
        }
    }
    let total_tally = Tally::default();
    total_tally.add(&corpus_tally);
    let mut per = vec![format!(
        "corpus: {} files, {}",
        files.len(),
        corpus_tally.summary()
    )];
    let mut rare_errors = Vec::new();
    // `bounded`: the generator draws inside the valid ranges, so numerical errors must be rare there
    // (fewer than 0.1 % of its scenarios). The hostile generators put extreme magnitudes (1e±300,
    // f64::MAX, subnormals) at numeric keys on purpose; `validate` accepts many of them (a sprung mass
    // of 1e-160 kg, a PID gain of 1e100), and for those a named numerical error is the right answer:
    // they are counted and printed, and each error must be named, but their rate is not bounded.
    let mut run = |name: &str,
                   cases: usize,
                   bounded: bool,
                   f: &(dyn Fn(&mut Rng, &Tally) -> Result<(), Finding> + Sync)| {
        let before = count.load(Ordering::Relaxed);
        let t = std::time::Instant::now();
        let tally = Tally::default();
        findings.extend(campaign(name, cases, seed, &count, &tally, f));
        per.push(format!(
            "{name}: {} cases in {:.1} s; {}",
            count.load(Ordering::Relaxed) - before,
            t.elapsed().as_secs_f64(),
            tally.summary()
        ));
        if bounded && !tally.errors_below_a_thousandth() {
            rare_errors.push(format!(
                "{name}: {}; first of them:\n    {}",
                tally.summary(),
                tally.first_examples(5).join("\n    ")
            ));
        }
        total_tally.add(&tally);
    };
    run(
        "valid scenarios (round trips + pipeline)",
        n(50_000),
        true,
        &|r, t| check_valid(&valid_scenario(r), t),
    );
    run("hostile config text", n(30_000), false, &|r, t| {
        check_config_text(&hostile_config(r, &paths), t)
    });
    run("hostile fragments", n(30_000), false, &|r, t| {
        check_fragment(&hostile_fragment(r, &keys), t)
    });
    run("controls::apply", n(40_000), false, &|r, _| {
        let base = if r.chance(0.5) {
            Scenario::default()
        } else {
            valid_scenario(r)
        };
        let values: Vec<(String, Raw)> = (0..1 + r.below(5))
            .map(|_| {
                let path = if r.chance(0.15) {
                    r.pick(PAYLOADS).to_string()
                } else {
                    r.pick(&keys).clone()
                };
                (path, hostile_raw(r))
            })
            .collect();
        check_apply(&base, &values)
    });
    let total = count.load(Ordering::Relaxed);
    for line in &per {
        println!("  {line}");
    }
    println!(
        "fuzz campaign: {total} cases, {} corpus files, {:.1} s (seed {seed}, scale {scale}); {}",
        files.len(),
        started.elapsed().as_secs_f64(),
        total_tally.summary()
    );
    assert!(
        findings.is_empty(),
        "{} findings:\n{}",
        findings.len(),
        findings.join("\n")
    );
    assert_eq!(total_tally.skips(), 0, "{}", total_tally.summary());
    assert!(
        rare_errors.is_empty(),
        "numerical errors on 0.1 % or more of the valid-range scenarios run:\n{}",
        rare_errors.join("\n")
    );
    if !cfg!(debug_assertions) && scale >= 1.0 {
        assert!(total >= 100_000, "only {total} cases");
    }
}
