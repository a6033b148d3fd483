//! Helpers shared by the native tests that read the reference data in `tests/data/`.
#![allow(dead_code)] // each test file uses its own subset

use serde_json::Value;

/// The text of a file of the repository (`path` relative to its root).
pub fn data(path: &str) -> String {
    let p = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// A JSON file of the repository. Python's json writes NaN, which is not JSON: it is read as null.
pub fn json(path: &str) -> Value {
    serde_json::from_str(&data(path).replace("NaN", "null")).unwrap()
}

/// A reference file of `tests/data/`.
pub fn load(name: &str) -> Value {
    json(&format!("tests/data/{name}"))
}

/// A JSON array of numbers.
pub fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A JSON array of [re, im] pairs.
pub fn pairs(v: &Value) -> Vec<(f64, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

/// Sets the value at key path `path` (object keys and array indices), creating objects on the way;
/// an index past the end of an array changes nothing. An empty path replaces the root.
pub fn set_path<S: AsRef<str>>(root: &mut Value, path: &[S], value: Value) {
    let Some((last, init)) = path.split_last() else {
        *root = value;
        return;
    };
    let last = last.as_ref();
    let mut cur = root;
    for seg in init {
        let seg = seg.as_ref();
        if !cur.is_object() && !cur.is_array() {
            *cur = Value::Object(serde_json::Map::new());
        }
        cur = match cur {
            Value::Array(a) => match seg.parse::<usize>() {
                Ok(i) if i < a.len() => &mut a[i],
                _ => return,
            },
            Value::Object(m) => m
                .entry(seg.to_string())
                .or_insert(Value::Object(serde_json::Map::new())),
            _ => return,
        };
    }
    match cur {
        Value::Object(m) => {
            m.insert(last.to_string(), value);
        }
        Value::Array(a) => {
            if let Ok(i) = last.parse::<usize>() {
                if i < a.len() {
                    a[i] = value;
                }
            }
        }
        other => *other = serde_json::json!({ last: value }),
    }
}

/// [`set_path`] with a dotted key path (`lqr.q.0`).
pub fn set_dotted(root: &mut Value, path: &str, value: Value) {
    set_path(root, &path.split('.').collect::<Vec<_>>(), value)
}

/// splitmix64: small, fast and the same everywhere, for reproducible random cases without a framework.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.uniform(lo.log10(), hi.log10()))
    }
    pub fn pick<T: Clone>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())].clone()
    }
}

/// The name of the numerical reason of an error that a *valid* scenario may legitimately end with (the
/// design or a decomposition failed for a named numerical cause), or `None` for an error that only an
/// invalid input may give (a parse or range error, which would mean that `validate` and the pipeline
/// disagree). See `src/error.rs`: these are the variants raised after validation, by the Riccati solver
/// (`NotStabilisable`, `NoStabilisingSolution`, `NotConverged`), the eigenvalue, Lyapunov and
/// discretisation routines (`Numerical`, `NotConverged`) and the random-road figures (`NotStable`).
/// Any other variant, including one added later, counts as not numerical until it is listed here.
pub fn numerical_reason(e: &sprung::Error) -> Option<&'static str> {
    use sprung::Error;
    match e {
        Error::NotConverged { .. } => Some("NotConverged"),
        Error::Numerical { .. } => Some("Numerical"),
        Error::NoStabilisingSolution { .. } => Some("NoStabilisingSolution"),
        Error::NotStabilisable { .. } => Some("NotStabilisable"),
        Error::NotStable { .. } => Some("NotStable"),
        _ => None,
    }
}

/// Why a valid scenario has no result the model can give. `Scenario::validate` accepts each field of
/// such a scenario on its own (a vehicle with no spring, a zero weight, a large PID gain), but together
/// they ask for something that does not exist (a stabilising optimal gain, a response within f64), so
/// the pipeline ends with the named error of [`NoResult::is_its_error`] (for `BeyondF64` it may also
/// run, see there). The campaigns count these apart from the scenarios that have a result, check that
/// a scenario with no LQR fails with exactly its error, and bound the failures of the others. Decided
/// here, in the test, rather than by rejecting them in `validate`: the reasons are mathematical facts
/// about eq. (4) and its exact discretisation, stated below independently of the solver, and the
/// pipeline's own messages already name them (`lqr.q.0` for a free travel; the time step `dt` for the
/// overflow).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoResult {
    /// No stabilising LQR gain exists. Eq. (4) has modes on the imaginary axis only with no suspension
    /// spring (ks = 0: the travel x1 is a free integrator, a pole at 0 whose eigenvector is x1 alone)
    /// or with no damping at all (bs = bus = 0: two undamped oscillations, each moving every state). A
    /// mode on the axis that Q does not weight (q1 = 0 for the first, Q = 0 for the second) makes the
    /// pair (Q, A) undetectable, and then the Riccati equation has no stabilising solution. Every
    /// other mode of eq. (4) is asymptotically stable and every mode can be moved by the actuator, so
    /// these are the only such weights.
    NoLqr,
    /// A closed loop has a pole with Re λ·dt > ln 1e300 ≈ 690.8, so one step of the exact (zero-order
    /// hold) discretisation e^{A·dt} multiplies some state by more than 1e300 (its spectral radius is
    /// e^{Re λ·dt}): the response leaves f64 within a step or two, and e^{A·dt} itself may already be
    /// beyond f64::MAX ≈ e^709.8 (the named discretisation overflow). An `Ok` analysis is right too
    /// (an unstable loop may have non-finite traces), and so is an earlier named error of another
    /// loop (counted as an error).
    BeyondF64,
}

impl NoResult {
    pub fn name(self) -> &'static str {
        match self {
            NoResult::NoLqr => "no stabilising LQR",
            NoResult::BeyondF64 => "response beyond f64 in one step",
        }
    }
    /// Whether `e` is the error the pipeline must end with for such a scenario.
    pub fn is_its_error(self, e: &sprung::Error) -> bool {
        match (self, e) {
            (NoResult::NoLqr, sprung::Error::NoStabilisingSolution { .. }) => true,
            (NoResult::BeyondF64, sprung::Error::Numerical { what, .. }) => {
                what == "discretisation"
            }
            _ => false,
        }
    }
    /// Whether the pipeline may also run such a scenario to an `Ok`.
    pub fn may_succeed(self) -> bool {
        self == NoResult::BeyondF64
    }
}

/// The reason a valid scenario has no result ([`NoResult`]), or `None` if it has one.
pub fn no_result(s: &sprung::Scenario) -> Option<NoResult> {
    let v = &s.vehicle;
    let q = &s.lqr.q;
    let free_travel = v.suspension_stiffness == 0.0 && q.first() == Some(&0.0);
    let undamped =
        v.suspension_damping == 0.0 && v.tyre_damping == 0.0 && q.iter().all(|&w| w == 0.0);
    if free_travel || undamped {
        return Some(NoResult::NoLqr);
    }
    let design = sprung::core::lqr::design(&s.vehicle, &s.lqr).ok()?;
    let k = design.k;
    // The hardware mode's continuous loops (lag, estimator) are the ones discretised when they are not
    // sampled; a sampled loop is simulated by its own, from the open-loop plant (issue 12).
    let gains = s
        .hardware_loops()
        .then(|| sprung::core::hardware::gains(s, &design).ok())
        .flatten();
    let beyond = sprung::Suspension::ALL.iter().any(|&which| {
        let cl = match &gains {
            Some(g) if which != sprung::Suspension::Passive => {
                match sprung::core::hardware::build(s, which, g) {
                    Ok(h) if h.sampled.is_none() => h.closed_loop,
                    _ => return false,
                }
            }
            _ => sprung::core::closed_loop::build(s, which, &k),
        };
        sprung::numeric::eigen::eigenvalues(&cl.a)
            .is_ok_and(|poles| poles.iter().any(|p| p.re * s.dt > 1e300f64.ln()))
    });
    beyond.then_some(NoResult::BeyondF64)
}

/// Counts of what valid scenarios did in the pipeline: how many ran to an `Ok`, how many ended with a
/// named numerical reason (by reason), how many have no result ([`NoResult`], by reason) and ended with
/// its error, how many had to be shortened first, and how many could not be run at all (which the
/// campaigns require to be none). The bound on errors is over the scenarios that have a result.
#[derive(Default)]
pub struct Tally {
    pub ok: std::sync::atomic::AtomicUsize,
    pub err: std::sync::atomic::AtomicUsize,
    pub shortened: std::sync::atomic::AtomicUsize,
    pub skipped: std::sync::atomic::AtomicUsize,
    pub reasons: std::sync::Mutex<std::collections::BTreeMap<&'static str, usize>>,
    /// Scenarios with no result that ended with its error, by [`NoResult::name`].
    pub no_results: std::sync::Mutex<std::collections::BTreeMap<&'static str, usize>>,
    /// Some of the failing inputs (the first few in sorted order are shown).
    pub examples: std::sync::Mutex<Vec<String>>,
}

impl Tally {
    fn get(a: &std::sync::atomic::AtomicUsize) -> usize {
        a.load(std::sync::atomic::Ordering::Relaxed)
    }
    fn bump(a: &std::sync::atomic::AtomicUsize) {
        a.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
    pub fn ok(&self) {
        Self::bump(&self.ok);
    }
    pub fn shortened(&self) {
        Self::bump(&self.shortened);
    }
    pub fn skipped(&self) {
        Self::bump(&self.skipped);
    }
    /// Counts an error of a valid scenario; `false` if it has no numerical reason.
    pub fn err(&self, e: &sprung::Error) -> bool {
        Self::bump(&self.err);
        let reason = numerical_reason(e).unwrap_or("not numerical");
        *self.reasons.lock().unwrap().entry(reason).or_default() += 1;
        numerical_reason(e).is_some()
    }
    /// Counts a scenario with no result that ended with its error.
    pub fn no_result(&self, why: NoResult) {
        *self
            .no_results
            .lock()
            .unwrap()
            .entry(why.name())
            .or_default() += 1;
    }
    pub fn no_result_count(&self) -> usize {
        self.no_results.lock().unwrap().values().sum()
    }
    /// Keeps the text of a failing valid input (at most 10,000 are kept).
    pub fn example(&self, text: String) {
        let mut all = self.examples.lock().unwrap();
        if all.len() < 10_000 {
            all.push(text);
        }
    }
    /// The first `n` kept failing inputs, in sorted order (the same on every run).
    pub fn first_examples(&self, n: usize) -> Vec<String> {
        let mut all = self.examples.lock().unwrap().clone();
        all.sort();
        all.truncate(n);
        all
    }
    pub fn oks(&self) -> usize {
        Self::get(&self.ok)
    }
    pub fn errs(&self) -> usize {
        Self::get(&self.err)
    }
    pub fn skips(&self) -> usize {
        Self::get(&self.skipped)
    }
    pub fn valid(&self) -> usize {
        self.oks() + self.errs()
    }
    pub fn add(&self, other: &Tally) {
        use std::sync::atomic::Ordering::Relaxed;
        self.ok.fetch_add(other.oks(), Relaxed);
        self.err.fetch_add(other.errs(), Relaxed);
        self.shortened
            .fetch_add(Self::get(&other.shortened), Relaxed);
        self.skipped.fetch_add(other.skips(), Relaxed);
        let mut mine = self.reasons.lock().unwrap();
        for (k, v) in other.reasons.lock().unwrap().iter() {
            *mine.entry(k).or_default() += v;
        }
        let mut mine = self.no_results.lock().unwrap();
        for (k, v) in other.no_results.lock().unwrap().iter() {
            *mine.entry(k).or_default() += v;
        }
    }
    /// One line: `ok 123, err 1 {Numerical: 1}, no result 2 {...}, shortened 4, skipped 0`.
    pub fn summary(&self) -> String {
        format!(
            "valid scenarios run: ok {}, err {} {:?} ({:.3} % of the {} with a result), \
             no result {} {:?}, shortened {}, skipped {}",
            self.oks(),
            self.errs(),
            self.reasons.lock().unwrap(),
            100.0 * self.errs() as f64 / self.valid().max(1) as f64,
            self.valid(),
            self.no_result_count(),
            self.no_results.lock().unwrap(),
            Self::get(&self.shortened),
            self.skips()
        )
    }
    /// Errors are fewer than 0.1 % of the valid scenarios run that have a result (so none below 1000).
    pub fn errors_below_a_thousandth(&self) -> bool {
        self.errs() * 1000 < self.valid().max(1)
    }
}
