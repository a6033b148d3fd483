//! The hardware mode (issue 12): a digital controller, the actuator's limit and lag, the stroke and tyre
//! contact figures, the DARE and the LQG. Every expected number is computed here, independently of the
//! crate's simulation: analytic cases, the difference equations evaluated step by step in the test, the
//! Riccati equations' residuals and the separation principle.

use nalgebra::{Complex, DMatrix, DVector};
use sprung::core::estimator;
use sprung::core::hardware::{discrete_design, gains, regulator_poles};
use sprung::core::lqr;
use sprung::core::plant::Plant;
use sprung::core::scenario::{Design, Measurement};
use sprung::{Analysis, Output, Preset, Scenario, Suspension};

fn short(dt: f64) -> Scenario {
    Scenario {
        duration: 2.0,
        dt,
        ..Scenario::default()
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// The largest difference between the sampled and the continuous loop of `which` over `o`, relative to
/// the continuous response's peak.
fn sampling_error(dt: f64, which: Suspension, o: Output, tune: impl Fn(&mut Scenario)) -> f64 {
    let mut cont = short(dt);
    tune(&mut cont);
    let mut sampled = cont.clone();
    sampled.controller.sample_time = dt;
    let a = Analysis::run(&cont).unwrap();
    let b = Analysis::run(&sampled).unwrap();
    let (yc, ys) = (a.get(which).trace.get(o), b.get(which).trace.get(o));
    max_diff(yc, ys) / max_abs(yc)
}

/// With Ts = dt (no delay, limit or lag) the zero-order hold holds the command over each step, so the
/// sampled loop differs from the continuous one by O(dt): the first-order error of the hold (the
/// command lags the continuous one by dt/2 on average; for the PID, forward Euler is also first order).
/// Halving dt halves the error: the ratio of successive errors tends to 2.
#[test]
fn sampling_at_dt_converges_to_the_continuous_loop_at_first_order() {
    let stable_pid = |s: &mut Scenario| {
        let p = Preset::PidTuned.scenario();
        s.pid = p.pid;
        s.pid.body.ki = 2000.0;
    };
    type Tune<'a> = &'a dyn Fn(&mut Scenario);
    let cases: [(Suspension, Output, Tune); 4] = [
        (Suspension::Lqr, Output::BodyDisp, &|_| {}),
        (Suspension::Lqr, Output::Force, &|_| {}),
        (Suspension::Pid, Output::BodyDisp, &stable_pid),
        (Suspension::Pid, Output::Travel, &stable_pid),
    ];
    for (which, o, tune) in cases {
        let errors: Vec<f64> = [2e-3, 1e-3, 5e-4, 2.5e-4]
            .iter()
            .map(|&dt| sampling_error(dt, which, o, tune))
            .collect();
        for w in errors.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                (1.8..2.2).contains(&ratio),
                "{which:?} {o:?}: errors {errors:?}, ratio {ratio}"
            );
        }
        // And it is small: the error at 0.25 ms is below 1 % of the peak.
        assert!(errors[3] < 1e-2, "{which:?} {o:?}: {errors:?}");
    }
    // The passive car has no controller: it is exactly the continuous one.
    let mut s = short(1e-3);
    s.controller.sample_time = 1e-3;
    let (a, b) = (
        Analysis::run(&short(1e-3)).unwrap(),
        Analysis::run(&s).unwrap(),
    );
    assert_eq!(
        a.get(Suspension::Passive).trace,
        b.get(Suspension::Passive).trace
    );
}

#[test]
fn a_limited_force_never_exceeds_the_limit_and_the_time_at_it_is_counted() {
    for (tau, delay, ts) in [(0.0, false, 0.0), (0.01, true, 0.002), (0.0, true, 0.001)] {
        let mut s = Scenario::default();
        s.actuator.max_force = Some(500.0);
        s.actuator.time_constant = tau;
        s.controller.delay = delay;
        s.controller.sample_time = ts;
        let a = Analysis::run(&s).unwrap();
        for which in [Suspension::Pid, Suspension::Lqr] {
            let f = a.get(which).trace.get(Output::Force);
            let peak = max_abs(f);
            assert!(peak <= 500.0 * (1.0 + 1e-12), "{which:?} τ = {tau}: {peak}");
            // Unlimited, both ask for more than 500 N on the bump, so they reach the limit.
            let h = a.get(which).hardware.clone().unwrap();
            assert!(h.at_limit > 0.0, "{which:?}: {h:?}");
            if tau == 0.0 {
                // Without lag the force is the clipped command: exactly ±500 N for as long as it is
                // counted at the limit.
                let at = f.iter().filter(|v| v.abs() == 500.0).count();
                let counted = (h.at_limit / s.dt).round() as usize;
                assert!(at.abs_diff(counted) <= 1, "{which:?}: {at} vs {counted}");
            }
        }
    }
}

/// Simulink's Discrete PID (parallel, forward Euler), clipped and with a clamping integrator,
/// evaluated step by step on the measured signals of the simulation: the command at each sample.
#[allow(clippy::too_many_arguments)]
fn discrete_pid_commands(s: &Scenario, zs: &[f64], x1: &[f64], every: usize) -> Vec<(usize, f64)> {
    let ts = s.controller.sample_time;
    let limit = s.actuator.max_force.unwrap_or(f64::INFINITY);
    let (b, t) = (s.pid.body, s.pid.travel);
    let (mut ib, mut it) = (0.0, 0.0); // integrator outputs
    let (mut wb, mut wt) = (0.0, 0.0); // derivative filter states
    let mut out = Vec::new();
    for k in (0..zs.len()).step_by(every) {
        let (eb, et) = (-zs[k], -x1[k]);
        // D = Kd·N/(1 + N·Ts/(z − 1))·e: d_k = Kd·N·e_k − N·w_k, w_(k+1) = w_k + Ts·d_k.
        let db = b.kd * b.n * eb - b.n * wb;
        let dt_ = t.kd * t.n * et - t.n * wt;
        let raw = b.kp * eb + ib + db + t.kp * et + it + dt_;
        let u = raw.clamp(-limit, limit);
        let saturated = u != raw;
        out.push((k, u));
        wb += ts * db;
        wt += ts * dt_;
        // I = Ki·Ts/(z − 1)·e, not integrating while saturated and pushing further.
        if !(saturated && b.ki * eb * raw > 0.0) {
            ib += b.ki * ts * eb;
        }
        if !(saturated && t.ki * et * raw > 0.0) {
            it += t.ki * ts * et;
        }
    }
    out
}

#[test]
fn the_discrete_pid_is_simulinks_difference_equation() {
    for (limit, delay) in [(None, false), (None, true), (Some(300.0), false)] {
        let mut s = Scenario::default();
        let tuned = Preset::PidTuned.scenario();
        s.pid = tuned.pid;
        s.pid.body.ki = 4000.0;
        s.pid.travel.kd = 500.0;
        s.pid.travel.ki = 1000.0;
        s.controller.sample_time = 0.005;
        s.controller.delay = delay;
        s.actuator.max_force = limit;
        let a = Analysis::run(&s).unwrap();
        let tr = &a.get(Suspension::Pid).trace;
        let force = tr.get(Output::Force);
        let every = 5;
        let commands =
            discrete_pid_commands(&s, tr.get(Output::BodyDisp), tr.get(Output::Travel), every);
        let peak = max_abs(force);
        assert!(peak > 50.0, "{peak}");
        let mut worst: f64 = 0.0;
        for (i, &(k, u)) in commands.iter().enumerate() {
            // Without delay the command holds from its own sample; with it, from the next one.
            let (from, want) = if delay { (k + every, u) } else { (k, u) };
            if from >= force.len() {
                continue;
            }
            for held in force.iter().skip(from).take(every) {
                worst = worst.max((held - want).abs());
            }
            if delay && i == 0 {
                // Before the first command applies, the force is 0.
                assert!(force[..every].iter().all(|f| *f == 0.0));
            }
        }
        assert!(
            worst <= 1e-9 * peak,
            "limit {limit:?} delay {delay}: worst {worst} of peak {peak}"
        );
        if let Some(l) = limit {
            assert!(force.iter().any(|f| f.abs() == l));
        }
    }
}

fn paper_ab() -> (DMatrix<f64>, DMatrix<f64>) {
    let p = Plant::new(&Scenario::default().vehicle);
    (
        DMatrix::from_iterator(4, 4, p.a.iter().cloned()),
        DMatrix::from_column_slice(4, 1, p.b_force.as_slice()),
    )
}

/// ZOH discretisation by the series Σ (A·Ts)^k/(k+1)!, independent of the crate's expm (fine for the
/// short sample times used here, ‖A·Ts‖ < 0.2).
fn zoh_series(a: &DMatrix<f64>, b: &DMatrix<f64>, ts: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let mut term = DMatrix::<f64>::identity(n, n) * ts; // A^k Ts^(k+1)/(k+1)!
    let mut integral = term.clone();
    for k in 1..40 {
        term = &term * a * (ts / (k as f64 + 1.0));
        integral += &term;
    }
    let phi = DMatrix::<f64>::identity(n, n) + a * &integral;
    (phi, integral * b)
}

#[test]
fn the_dare_solves_its_equation_and_tends_to_the_care_as_ts_shrinks() {
    let s = Scenario::default();
    let care_k = lqr::design(&s.vehicle, &s.lqr).unwrap().k;
    let (a, b) = paper_ab();
    let q = DMatrix::from_diagonal(&DVector::from_column_slice(&s.lqr.q));
    let r = s.lqr.r;
    let mut gaps = Vec::new();
    for ts in [4e-3, 2e-3, 1e-3, 5e-4] {
        let d = discrete_design(&s, ts).unwrap();
        let (phi, gamma) = zoh_series(&a, &b, ts);
        let p = DMatrix::from_fn(4, 4, |i, j| d.p[i][j]);
        // Residual of ΦᵀPΦ − P − ΦᵀPΓ(R + ΓᵀPΓ)⁻¹ΓᵀPΦ + Q, relative to its terms.
        let s_ = r + (gamma.transpose() * &p * &gamma)[(0, 0)];
        let g = gamma.transpose() * &p * &phi;
        let ptp = phi.transpose() * &p * &phi;
        let cross = g.transpose() * &g / s_;
        let res = &ptp - &p - &cross + &q;
        let scale = ptp.norm() + p.norm() + cross.norm() + q.norm();
        assert!(
            res.norm() <= 1e-9 * scale,
            "Ts {ts}: {}",
            res.norm() / scale
        );
        // K = (R + ΓᵀPΓ)⁻¹ΓᵀPΦ.
        for j in 0..4 {
            let k = g[(0, j)] / s_;
            assert!((d.k[j] - k).abs() <= 1e-7 * k.abs().max(1e-3 * d.k[0].abs()));
        }
        // Stable in the z-plane.
        assert!(d.closed_loop_poles.iter().all(|z| z[0].hypot(z[1]) < 1.0));
        let gap = (0..4)
            .map(|j| (d.k[j] - care_k[j]).abs())
            .fold(0.0, f64::max)
            / care_k.iter().fold(0.0_f64, |m, k| m.max(k.abs()));
        gaps.push(gap);
    }
    // The DARE's gain differs from the CARE's by O(Ts).
    for w in gaps.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.7..2.3).contains(&ratio), "{gaps:?}");
    }
}

fn union_matches(got: &[Complex<f64>], want: &[[f64; 2]], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    let mut used = vec![false; got.len()];
    for w in want {
        let target = Complex::new(w[0], w[1]);
        let tol = 1e-6 * target.norm().max(1.0);
        let hit = got
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, g)| (i, (g - target).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!(hit.1 <= tol, "{what}: {target} not among {got:?}");
        used[hit.0] = true;
    }
}

#[test]
fn the_kalman_gain_solves_the_dual_riccati_equation_and_the_poles_separate() {
    let mut s = Scenario::default();
    s.lqr.measurement = Measurement::Sensors;
    let kf = estimator::design(&s.vehicle, &s.road, &s.sensors).unwrap();
    let (a, gwg, c, v) = estimator::data(&s.vehicle, &s.road, &s.sensors);
    let p = DMatrix::from_fn(4, 4, |i, j| kf.p[i][j]);
    assert_eq!(v[(0, 0)], s.sensors.body_accel_noise);
    assert_eq!(v[(1, 1)], s.sensors.travel_noise);
    let v_inv = DMatrix::from_diagonal(&DVector::from_column_slice(&[
        1.0 / s.sensors.body_accel_noise,
        1.0 / s.sensors.travel_noise,
    ]));
    // A P + P Aᵀ − P Cᵀ V⁻¹ C P + G W Gᵀ = 0.
    let ap = &a * &p;
    let pcvcp = &p * c.transpose() * &v_inv * &c * &p;
    let res = &ap + ap.transpose() - &pcvcp + &gwg;
    let scale = 2.0 * ap.norm() + pcvcp.norm() + gwg.norm();
    assert!(res.norm() <= 1e-9 * scale, "{}", res.norm() / scale);
    // L = P Cᵀ V⁻¹, columns body_accel then travel.
    let l = &p * c.transpose() * &v_inv;
    for i in 0..4 {
        for j in 0..2 {
            assert!((kf.l[i][j] - l[(i, j)]).abs() <= 1e-9 * l.column(j).amax());
        }
    }
    // P is symmetric positive semi-definite and the filter is stable.
    assert!(p.clone().symmetric_eigenvalues().min() >= -1e-9 * p.amax());
    assert!(kf.poles.iter().all(|z| z[0] < 0.0));

    // Separation: the LQG loop (continuous, ideal actuator, nominal car) has exactly the regulator's
    // and the estimator's poles.
    let an = Analysis::run(&s).unwrap();
    let got: Vec<Complex<f64>> = an
        .get(Suspension::Lqr)
        .pole_zero
        .poles
        .iter()
        .map(|p| Complex::new(p.re, p.im))
        .collect();
    let k = an.lqr.k;
    let mut want = regulator_poles(&s, &k).unwrap();
    want.extend(kf.poles.iter().cloned());
    union_matches(&got, &want, "LQG poles");
    // The regulator poles are the LQR's own.
    union_matches(
        &want[..4]
            .iter()
            .map(|p| Complex::new(p[0], p[1]))
            .collect::<Vec<_>>(),
        &an.lqr.closed_loop_poles,
        "regulator",
    );
    // The time response with noiseless sensors: the estimator starts at rest with the plant and the
    // road is a disturbance it does not know, so the LQG is not the LQR, but stays close on the bump.
    let full = Analysis::run(&Scenario::default()).unwrap();
    let (yl, yf) = (
        an.get(Suspension::Lqr).trace.get(Output::BodyDisp),
        full.get(Suspension::Lqr).trace.get(Output::BodyDisp),
    );
    assert!(max_diff(yl, yf) > 0.0);
    assert!(max_diff(yl, yf) < 0.5 * max_abs(yf));
}

#[test]
fn the_random_road_figures_of_the_lqg_include_the_sensor_noise() {
    let mut s = Scenario::default();
    s.lqr.measurement = Measurement::Sensors;
    let quiet = Analysis::run(&s).unwrap();
    s.sensors.body_accel_noise *= 1e4;
    s.sensors.travel_noise *= 1e4;
    let noisy = Analysis::run(&s).unwrap();
    let f = |a: &Analysis| a.get(Suspension::Lqr).random_road.clone().unwrap();
    // Noisier sensors: the filter trusts them less, and what noise passes moves the actuator.
    assert_ne!(f(&quiet).force, f(&noisy).force);
    // The passive car has no sensors.
    assert_eq!(
        quiet.get(Suspension::Passive).random_road,
        noisy.get(Suspension::Passive).random_road
    );
}

#[test]
fn the_discrete_design_uses_the_dares_gain() {
    let mut s = Scenario::default();
    s.controller.sample_time = 0.002;
    s.lqr.design = Design::Discrete;
    let d = discrete_design(&s, 0.002).unwrap();
    let g = gains(&s, &lqr::design(&s.vehicle, &s.lqr).unwrap()).unwrap();
    assert_eq!(g.k, d.k);
    let a = Analysis::run(&s).unwrap();
    assert_eq!(a.hardware.as_ref().unwrap().k, d.k);
    // The emulated design (the CARE's K at the same sample time) gives another response.
    s.lqr.design = Design::Continuous;
    let b = Analysis::run(&s).unwrap();
    assert_ne!(
        a.get(Suspension::Lqr).trace.get(Output::Force),
        b.get(Suspension::Lqr).trace.get(Output::Force)
    );
}

#[test]
fn stroke_and_tyre_contact_are_timed() {
    // A 0.3 m step lifts every wheel off the road for a while and, with a 2 cm stroke, takes every
    // suspension beyond it.
    let mut s = Scenario::default();
    s.road.kind = sprung::core::scenario::RoadKind::Step;
    s.road.height = 0.3;
    s.max_travel = 0.02;
    let a = Analysis::run(&s).unwrap();
    let v = s.plant_vehicle();
    let load = (v.sprung_mass + v.unsprung_mass) * 9.806_65;
    for which in Suspension::ALL {
        let r = a.get(which);
        let h = r.hardware.clone().unwrap();
        let x1 = r.trace.get(Output::Travel);
        let x3 = r.trace.get(Output::TyreDefl);
        let beyond = x1.iter().filter(|x| x.abs() > 0.02).count() as f64 * s.dt;
        // bus = 0: the contact force is load − kus·x3.
        let off = x3
            .iter()
            .filter(|x| load - v.tyre_stiffness * **x < 0.0)
            .count() as f64
            * s.dt;
        assert!((h.beyond_stroke - beyond).abs() < 1e-9, "{which:?}");
        assert!((h.off_road - off).abs() < 1e-9, "{which:?}");
        assert!(
            h.off_road > 0.0 && h.beyond_stroke > 0.0,
            "{which:?}: {h:?}"
        );
    }
    // Without the hardware keys nothing is timed (the outputs stay as they were).
    let plain = Analysis::run(&Scenario::default()).unwrap();
    assert!(Suspension::ALL
        .iter()
        .all(|w| plain.get(*w).hardware.is_none()));
    assert!(plain.hardware.is_none());
}

#[test]
fn tyre_damping_enters_the_contact_force() {
    // With bus ≠ 0 the contact force is load − kus·x3 − bus·x3'. Independently of the crate's wheel
    // velocity, x3' here is the central difference of the tyre deflection (error O(dt²) on the smooth
    // bump): the times agree to a few samples at the crossings, and differ from the count without the
    // damping term.
    for sample_time in [0.0, 0.001] {
        let mut s = Scenario::default();
        s.vehicle.tyre_damping = 2000.0;
        s.road.height = 0.15;
        s.controller.sample_time = sample_time;
        // A stroke other than the default turns the hardware figures on.
        s.max_travel = 0.2;
        let a = Analysis::run(&s).unwrap();
        let v = s.plant_vehicle();
        let load = (v.sprung_mass + v.unsprung_mass) * 9.806_65;
        for w in Suspension::ALL {
            let r = a.get(w);
            let x3 = r.trace.get(Output::TyreDefl);
            let rate = |k: usize| (x3[k + 1] - x3[k - 1]) / (2.0 * s.dt);
            let count = |bus: f64| {
                (1..x3.len() - 1)
                    .filter(|&k| load - v.tyre_stiffness * x3[k] - bus * rate(k) < 0.0)
                    .count()
            };
            let got = (r.hardware.as_ref().unwrap().off_road / s.dt).round() as usize;
            let (with, without) = (count(v.tyre_damping), count(0.0));
            if w == Suspension::Passive {
                assert!(with > 0 && with != without, "{w:?}: {with} {without}");
            }
            assert!(
                got.abs_diff(with) <= 4,
                "{w:?} Ts {sample_time}: {got} vs {with}"
            );
            assert!(
                with == without || got.abs_diff(with) < got.abs_diff(without),
                "{w:?}: {got} vs {with} (without bus {without})"
            );
        }
    }
}

#[test]
fn the_realistic_hardware_preset_is_what_the_issue_asks_for() {
    let s = Preset::RealisticHardware.scenario();
    assert_eq!(s.controller.sample_time, 0.001);
    assert!(s.controller.delay);
    assert_eq!(s.actuator.max_force, Some(2500.0));
    let f = 1.0 / (2.0 * std::f64::consts::PI * s.actuator.time_constant);
    assert!((f - 10.0).abs() < 1e-12);
    assert_eq!(s.lqr.measurement, Measurement::Sensors);
    let a = Analysis::run(&s).unwrap();
    for w in [Suspension::Pid, Suspension::Lqr] {
        assert!(max_abs(a.get(w).trace.get(Output::Force)) <= 2500.0);
    }
    // It changes the active suspensions' figures and not the passive car's.
    let n = Analysis::run(&Scenario::default()).unwrap();
    assert_eq!(
        a.get(Suspension::Passive).trace,
        n.get(Suspension::Passive).trace
    );
    assert_ne!(a.get(Suspension::Lqr).trace, n.get(Suspension::Lqr).trace);
}

#[test]
fn a_sampled_loop_has_the_poles_it_runs_with() {
    use sprung::core::poles::Stability;
    // Sampled fast, the LQR's poles are the continuous ones, to O(Ts): z = e^(sT) maps back exactly.
    let mut s = Scenario {
        dt: 1e-4,
        ..Scenario::default()
    };
    s.controller.sample_time = 1e-4;
    let a = Analysis::run(&s).unwrap();
    let got: Vec<Complex<f64>> = a
        .get(Suspension::Lqr)
        .pole_zero
        .poles
        .iter()
        .map(|p| Complex::new(p.re, p.im))
        .collect();
    assert_eq!(got.len(), 4, "{got:?}");
    for w in &a.lqr.closed_loop_poles {
        let target = Complex::new(w[0], w[1]);
        let near = got
            .iter()
            .map(|g| (g - target).norm())
            .fold(f64::INFINITY, f64::min);
        // The hold delays the command by Ts/2 on average: a shift of about |s|²·Ts/2.
        assert!(
            near <= 2.0 * target.norm_sqr() * s.dt,
            "{target}: {near} in {got:?}"
        );
    }
    assert_eq!(
        a.get(Suspension::Lqr).pole_zero.stability,
        Stability::Stable
    );
    // Sampled too slowly, the same gain is unstable (|z| > 1): the badge says so, the random-road
    // figures are refused, and the response grows.
    s.dt = 1e-3;
    s.controller.sample_time = 0.05;
    let a = Analysis::run(&s).unwrap();
    let r = a.get(Suspension::Lqr);
    assert_eq!(r.pole_zero.stability, Stability::Unstable);
    assert!(r.random_road.is_err());
    let y = r.trace.get(Output::Travel);
    let (early, late) = y.split_at(y.len() / 2);
    assert!(
        max_abs(late) > 10.0 * max_abs(early),
        "{} {}",
        max_abs(early),
        max_abs(late)
    );
    // With a one-sample delay the loop has one more state.
    let mut d = Scenario::default();
    d.controller.sample_time = 0.001;
    let n0 = Analysis::run(&d)
        .unwrap()
        .get(Suspension::Lqr)
        .pole_zero
        .poles
        .len();
    d.controller.delay = true;
    let n1 = Analysis::run(&d)
        .unwrap()
        .get(Suspension::Lqr)
        .pole_zero
        .poles
        .len();
    assert!(n1 >= n0, "{n0} {n1}");
}
