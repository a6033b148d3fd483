//! The core against the independent reference data in `tests/data/` (SciPy; see `tests/data/REFERENCE.md`):
//! the nominal case and the paper's second scenario (plant sprung mass +20 %, LQR still designed on the
//! nominal car). Every tightened check prints its worst error as a fraction of its tolerance
//! (`cargo test --test oracle -- --nocapture`).
#![allow(clippy::needless_range_loop)] // indices pair our arrays with the reference JSON

mod common;
use common::{load, nums, pairs};
use nalgebra::DMatrix;
use sprung::core::closed_loop::ClosedLoop;
use sprung::core::metrics::StepMetrics;
use sprung::{Analysis, Output, Scenario, Suspension};

/// Every root is compared within `ROOT_REL·|root| + ROOT_ABS` of the reference root (or, for a multiple
/// root, the centroid of its cluster within that of the reference centroid): relative to its own modulus,
/// with an absolute floor for roots at the origin (which the reference and we both compute as rounding
/// noise, e.g. 6e-16 or −2e-17).
const ROOT_REL: f64 = 1e-9;
const ROOT_ABS: f64 = 1e-9;

/// The paper's second scenario: the plant's sprung mass 20 % above nominal, the controllers unchanged.
fn plus20() -> Scenario {
    Scenario {
        sprung_mass_error: 0.2,
        ..Scenario::default()
    }
}

/// The worst error/tolerance ratio of a group of checks, and where it was.
#[derive(Default)]
struct Worst {
    ratio: f64,
    at: String,
}

impl Worst {
    fn note(&mut self, err: f64, tol: f64, at: impl FnOnce() -> String) {
        let r = err / tol;
        if r >= self.ratio {
            self.ratio = r;
            self.at = at();
        }
    }
    fn report(&self, what: &str) {
        println!(
            "{what}: worst error / tolerance = {:.3e} ({})",
            self.ratio, self.at
        );
    }
}

#[test]
fn lqr_gain_matches_reference_to_1e9() {
    let r = load("lqr_paper.json");
    let design =
        sprung::core::lqr::design(&Scenario::default().vehicle, &Scenario::default().lqr).unwrap();
    let k_ref = nums(&r["K"]);
    for i in 0..4 {
        let rel = (design.k[i] - k_ref[i]).abs() / k_ref[i].abs();
        assert!(
            rel < 1e-9,
            "K[{i}] = {} vs {} (rel {rel:e})",
            design.k[i],
            k_ref[i]
        );
    }
    let p_ref = &r["P"];
    let p_scale = (0..4)
        .flat_map(|i| (0..4).map(move |j| (i, j)))
        .map(|(i, j)| p_ref[i][j].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    for i in 0..4 {
        for j in 0..4 {
            let want = p_ref[i][j].as_f64().unwrap();
            assert!(
                (design.p[i][j] - want).abs() <= 1e-9 * p_scale,
                "P[{i}][{j}] = {} vs {want}",
                design.p[i][j]
            );
        }
    }
    let tol = |z: (f64, f64)| ROOT_REL * z.0.hypot(z.1) + ROOT_ABS;
    let mut worst = Worst::default();
    for (key, ours) in [
        ("closed_loop_poles", &design.closed_loop_poles),
        ("open_loop_poles", &design.open_loop_poles),
    ] {
        let ours: Vec<(f64, f64)> = ours.iter().map(|p| (p[0], p[1])).collect();
        assert_close_sets(&ours, &pairs(&r[key]), &tol, key, &mut worst);
    }
    worst.report("LQR design poles");
}

#[test]
fn plant_matrices_match_reference() {
    let r = load("lqr_paper.json");
    let plant = sprung::core::plant::Plant::new(&Scenario::default().vehicle);
    for i in 0..4 {
        for j in 0..4 {
            let want = r["A"][i][j].as_f64().unwrap();
            assert!((plant.a[(i, j)] - want).abs() <= 1e-12 * want.abs().max(1.0));
        }
        assert!((plant.b_road[i] - r["B_road_rate"][i].as_f64().unwrap()).abs() < 1e-15);
        assert!((plant.b_force[i] - r["B_force"][i].as_f64().unwrap()).abs() < 1e-15);
    }
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

fn centroid(roots: &[(f64, f64)], members: &[usize]) -> (f64, f64) {
    let (x, y) = members
        .iter()
        .fold((0.0, 0.0), |(x, y), &i| (x + roots[i].0, y + roots[i].1));
    (x / members.len() as f64, y / members.len() as f64)
}

/// Greedy nearest matching of two root sets. Roots of one cluster in the reference (a multiple root,
/// which rounding splits by about (u·‖pencil‖)^(1/m): 3e-4 for the PID's triple zero at the origin,
/// 1e-7 for the LQR's double one) are compared by their centroid, which is as well conditioned as a
/// simple root. `tol(z)` is the tolerance at reference root (or centroid) z. The cluster radius only
/// groups roots; it is never a tolerance on a value.
fn assert_close_sets(
    ours: &[(f64, f64)],
    want: &[(f64, f64)],
    tol: &dyn Fn((f64, f64)) -> f64,
    what: &str,
    worst: &mut Worst,
) {
    assert_eq!(ours.len(), want.len(), "{what}: {ours:?} vs {want:?}");
    let scale = want
        .iter()
        .chain(ours)
        .map(|(a, b)| a.hypot(*b))
        .fold(1.0, f64::max);
    let cluster_radius = 1e-3 * scale.cbrt();
    let mut used = vec![false; want.len()];
    let mut clusters: Vec<Vec<usize>> = Vec::new();
    for i in 0..want.len() {
        if used[i] {
            continue;
        }
        let mut c = vec![i];
        used[i] = true;
        for j in i + 1..want.len() {
            if !used[j] && dist(want[i], want[j]) < cluster_radius {
                c.push(j);
                used[j] = true;
            }
        }
        clusters.push(c);
    }
    // Distinct reference roots must be far apart compared with the tolerance, or the greedy matching
    // could pair a root with its neighbour's partner.
    let centres: Vec<(f64, f64)> = clusters.iter().map(|c| centroid(want, c)).collect();
    for (i, a) in centres.iter().enumerate() {
        for b in &centres[i + 1..] {
            assert!(
                dist(*a, *b) > 100.0 * tol(*a).max(tol(*b)),
                "{what}: reference roots {a:?} and {b:?} too close to match"
            );
        }
    }
    let mut taken = vec![false; ours.len()];
    for (c, centre) in clusters.iter().zip(centres) {
        // Take the c.len() unused roots of ours nearest to the centre.
        let mut idx: Vec<usize> = (0..ours.len()).filter(|&k| !taken[k]).collect();
        idx.sort_by(|&a, &b| dist(ours[a], centre).total_cmp(&dist(ours[b], centre)));
        let pick = &idx[..c.len()];
        let ocentre = centroid(ours, pick);
        let d = dist(ocentre, centre);
        let t = tol(centre);
        assert!(
            d <= t,
            "{what}: cluster of {} at {centre:?}: ours {ocentre:?} (distance {d:e} > {t:e})\nours {ours:?}\nwant {want:?}",
            c.len()
        );
        worst.note(d, t, || format!("{what}, root {centre:?}"));
        for &k in pick {
            taken[k] = true;
            if c.len() > 1 {
                // Members of a multiple root must lie in the cluster too.
                assert!(
                    dist(ours[k], centre) < cluster_radius,
                    "{what}: root {:?} is not near the multiple root {centre:?}",
                    ours[k]
                );
            }
        }
    }
}

/// u·‖P‖_F of the Rosenbrock matrix P = [[A, b], [c, d]] of the map zr → `o` (in the coordinates
/// in which zr is the input: b = A·b_rate + b_disp, d = c·b_rate + d_disp): the backward error of any
/// backward-stable method for the zeros of that pencil, ours and SciPy's alike.
fn pencil_rounding(cl: &ClosedLoop, o: Output) -> f64 {
    let n = cl.a.nrows();
    let b = &cl.a * &cl.b_rate + &cl.b_disp;
    let c = cl.c.row(o.index()).transpose();
    let mut p = DMatrix::<f64>::zeros(n + 1, n + 1);
    p.view_mut((0, 0), (n, n)).copy_from(&cl.a);
    for i in 0..n {
        p[(i, n)] = b[i];
        p[(n, i)] = c[i];
    }
    p[(n, n)] = c.dot(&cl.b_rate) + cl.d_disp[o.index()];
    f64::EPSILON * p.norm()
}

/// The tolerance on the zeros of the map zr → `o` of `cl`.
///
/// Body acceleration is the one map where 1e-9 relative cannot hold. The PID's closed-loop A has
/// entries up to 9e8 (its derivative filter, Kd·N²/ms); for travel and body displacement, whose output
/// rows are O(1), balancing A removes that scale and their zeros come out to 1e-13. The accel output
/// row carries the same large terms (‖c‖ = 1.6e8), which balancing A does not scale, so the accel
/// zeros are only found to about u·‖P‖ ≈ 2e-7 absolute (P the unbalanced Rosenbrock matrix, ‖P‖ ≈
/// 9e8), against |z| from 0.5 to 100; SciPy's pencil method does no better. Both sit within about one
/// u·‖P‖ of the exact zeros (known here: zs'' = s²·zs, so they are the body-displacement zeros plus a
/// double zero at 0): ours up to 0.9·u‖P‖ (at −16.44, 1.1e-8 relative, 12 times the plain 1e-9
/// rule), SciPy's up to 0.3·u‖P‖ (at −100; its −0.50 is 9e-8 relative from its own displacement
/// value). The floor is therefore 4·u·‖P‖ on the accel maps (a backward error of a few u‖P‖, condition
/// ≈ 1): 8e-7 for the PID, and below 1e-9 (so 1e-9) for the passive car and the LQR (‖P‖ ≈ 4e3).
fn zero_tolerance(cl: &ClosedLoop, o: Output) -> impl Fn((f64, f64)) -> f64 {
    let floor = if o == Output::BodyAccel {
        ROOT_ABS.max(4.0 * pencil_rounding(cl, o))
    } else {
        ROOT_ABS
    };
    move |z: (f64, f64)| ROOT_REL * z.0.hypot(z.1) + floor
}

#[test]
fn poles_and_zeros_match_reference() {
    let r = load("poles_zeros_paper.json");
    let a = Analysis::run(&Scenario::default()).unwrap();
    let pole_tol = |z: (f64, f64)| ROOT_REL * z.0.hypot(z.1) + ROOT_ABS;
    let mut worst_poles = Worst::default();
    let mut worst_zeros = Worst::default();
    let mut worst_accel = Worst::default();
    for s in Suspension::ALL {
        let res = a.get(s);
        let pz = &res.pole_zero;
        let poles: Vec<(f64, f64)> = pz.poles.iter().map(|p| (p.re, p.im)).collect();
        for o in Output::PAPER {
            let entry = &r[s.key()][o.key()];
            let what = format!("{} {} poles", s.key(), o.key());
            assert_close_sets(
                &poles,
                &pairs(&entry["poles"]),
                &pole_tol,
                &what,
                &mut worst_poles,
            );
            let zeros: Vec<(f64, f64)> = pz.zeros_of(o).iter().map(|z| (z.re, z.im)).collect();
            let tol = zero_tolerance(&res.closed_loop, o);
            let what = format!("{} {} zeros", s.key(), o.key());
            let worst = if o == Output::BodyAccel {
                &mut worst_accel
            } else {
                &mut worst_zeros
            };
            assert_close_sets(&zeros, &pairs(&entry["zeros"]), &tol, &what, worst);
            if o == Output::BodyAccel {
                // The exact relation: the body-displacement zeros of the reference plus two at 0.
                let mut exact = pairs(&r[s.key()]["body_disp"]["zeros"]);
                exact.extend([(0.0, 0.0), (0.0, 0.0)]);
                let what = format!("{} body_accel zeros vs body_disp zeros + [0, 0]", s.key());
                assert_close_sets(&zeros, &exact, &tol, &what, worst);
            }
        }
        println!(
            "{} body_accel zero floor: {:.3e} (4·u·‖P‖ = {:.3e})",
            s.key(),
            zero_tolerance(&res.closed_loop, Output::BodyAccel)((0.0, 0.0)),
            4.0 * pencil_rounding(&res.closed_loop, Output::BodyAccel)
        );
    }
    worst_poles.report("poles (1e-9·|p| + 1e-9)");
    worst_zeros.report("travel and body_disp zeros (1e-9·|z| + 1e-9)");
    worst_accel.report("body_accel zeros (1e-9·|z| + max(1e-9, 4·u·‖P‖))");
}

/// The columns of a reference CSV (`t,road,passive_travel,…`).
fn read_csv(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = common::data(&format!("tests/data/{name}"));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Every column within 1e-6 of its own peak (the CSV carries 11 significant digits).
fn check_trajectories(s: &Scenario, csv: &str) {
    let (header, rows) = read_csv(csv);
    let a = Analysis::run(s).unwrap();
    assert_eq!(rows.len(), a.t.len());
    let mut worst = Worst::default();
    for (col, name) in header.iter().enumerate() {
        let ours: Vec<f64> = match name.as_str() {
            "t" => a.t.to_vec(),
            "road" => a.road.to_vec(),
            _ => {
                let (s, o) = name.split_once('_').unwrap();
                let s = Suspension::ALL.into_iter().find(|x| x.key() == s).unwrap();
                a.get(s).trace.get(Output::from_key(o).unwrap()).to_vec()
            }
        };
        let peak = rows.iter().map(|r| r[col].abs()).fold(0.0, f64::max);
        let worst_here = rows
            .iter()
            .zip(&ours)
            .map(|(r, v)| (r[col] - v).abs())
            .fold(0.0, f64::max);
        assert!(
            worst_here <= 1e-6 * peak,
            "{csv} {name}: worst difference {worst_here:e} > 1e-6 × peak {peak:e}"
        );
        worst.note(worst_here, 1e-6 * peak, || name.clone());
    }
    worst.report(&format!("{csv} trajectories (1e-6 × peak)"));
}

#[test]
fn trajectories_match_reference_csv() {
    check_trajectories(&Scenario::default(), "bump_paper.csv");
}

#[test]
fn plus20_trajectories_match_reference_csv() {
    check_trajectories(&plus20(), "bump_plus20.csv");
}

/// How far the sample that decides a metric is from flipping, as a fraction of the response's scale:
/// the smallest |distance to the threshold| of the deciding sample and its neighbour on the other
/// side. Sample-exact times are meaningful when this is far above the trajectories' error.
fn decision_margin(t: &[f64], y: &[f64], t0: f64, band: f64, m: &StepMetrics) -> f64 {
    let dt = t[1] - t[0];
    let i0 = t.iter().rposition(|&x| x < t0 - 0.5 * dt).unwrap_or(0);
    let y0 = y[i0];
    let yf = *y.last().unwrap();
    let max_dev = y[i0..].iter().map(|v| (v - y0).abs()).fold(0.0, f64::max);
    let (reference, scale) = if m.step_like {
        (yf, (yf - y0).abs())
    } else {
        (y0, max_dev)
    };
    let index = |time: f64| ((time / dt).round()) as usize;
    let mut margin = f64::INFINITY;
    if let Some(tr) = m.rise_time {
        let k = index(tr);
        let thr = 0.9 * scale;
        margin = margin.min(((y[k] - y0).abs() - thr).abs() / scale);
        if k > i0 {
            margin = margin.min(((y[k - 1] - y0).abs() - thr).abs() / scale);
        }
    }
    if let Some(ts) = m.settling_time {
        let k = index(ts);
        let thr = band * scale;
        if k > i0 {
            margin = margin.min(((y[k - 1] - reference).abs() - thr).abs() / scale);
        }
        margin = margin.min(((y[k] - reference).abs() - thr).abs() / scale);
    }
    if let Some(tp) = m.peak_time {
        // The gap between the largest |y − y0| and the next largest.
        let k = index(tp);
        let top = (y[k] - y0).abs();
        let next = y[i0..]
            .iter()
            .enumerate()
            .filter(|(j, _)| j + i0 != k)
            .map(|(_, v)| (v - y0).abs())
            .fold(0.0, f64::max);
        margin = margin.min((top - next) / scale);
    }
    margin
}

/// Peaks within 1e-8 of the peak itself and every time on the same sample as the reference's (the
/// reference is on the same grid; the deciding samples are at least 3e-6 of the scale from their
/// thresholds, far above the trajectories' 2e-8, so an off-by-one in a rule cannot hide).
fn check_metrics(s: &Scenario, json: &str) {
    let r = load(json);
    assert_eq!(r["dt"].as_f64(), Some(s.dt));
    assert_eq!(r["duration"].as_f64(), Some(s.duration));
    assert_eq!(r["settling_band"].as_f64(), Some(s.settling_band));
    assert_eq!(
        r["sprung_mass_error"].as_f64().unwrap_or(0.0),
        s.sprung_mass_error
    );
    let a = Analysis::run(s).unwrap();
    let dt = s.dt;
    let time_tol = dt / 1000.0;
    // The PID's peaks are the least accurate (2e-9 relative for the +20 % body acceleration: the loop
    // is unstable and stiff); 1e-8 keeps a margin of 5.
    let peak_rel = 1e-8;
    let mut worst_peak = Worst::default();
    let mut worst_time = Worst::default();
    let mut min_margin = (f64::INFINITY, String::new());
    for sus in Suspension::ALL {
        for o in [
            Output::Travel,
            Output::BodyAccel,
            Output::BodyDisp,
            Output::TyreDefl,
        ] {
            let want = &r["metrics"][sus.key()][o.key()];
            let m = a.metric(sus, o);
            let what = format!("{json} {} {}", sus.key(), o.key());
            let peak = want["peak"].as_f64().unwrap();
            let err = (m.peak - peak).abs();
            assert!(
                err <= peak_rel * peak.abs(),
                "{what}: peak {} vs {peak} (rel {:e})",
                m.peak,
                err / peak.abs()
            );
            worst_peak.note(err, peak_rel * peak.abs(), || what.clone());
            for (name, ours) in [
                ("peak_time", m.peak_time),
                ("rise_time", m.rise_time),
                ("settling_time", m.settling_time),
            ] {
                match (want[name].as_f64(), ours) {
                    (None, None) => {}
                    (Some(w), Some(v)) => {
                        let e = (w - v).abs();
                        assert!(
                            e < time_tol,
                            "{what}: {name} {v} vs {w}: not the same sample"
                        );
                        worst_time.note(e, time_tol, || format!("{what} {name}"));
                    }
                    (w, v) => panic!("{what}: {name} {v:?} vs {w:?}"),
                }
            }
            let y = a.get(sus).trace.get(o);
            let margin = decision_margin(&a.t, y, s.road.start, s.settling_band, m);
            if margin < min_margin.0 {
                min_margin = (margin, what.clone());
            }
        }
    }
    worst_peak.report(&format!("{json} peaks ({peak_rel:e} relative)"));
    worst_time.report(&format!("{json} times (dt/1000)"));
    println!(
        "{json}: smallest decision margin {:.3e} of the scale ({})",
        min_margin.0, min_margin.1
    );
}

#[test]
fn metrics_match_reference() {
    check_metrics(&Scenario::default(), "metrics_bump_paper.json");
}

#[test]
fn plus20_metrics_match_reference() {
    check_metrics(&plus20(), "metrics_bump_plus20.json");
}

/// The +20 % plant changes the loops but not the LQR design, which stays on the nominal car.
#[test]
fn plus20_keeps_the_nominal_lqr_design() {
    let nominal = Analysis::run(&Scenario::default()).unwrap();
    let heavy = Analysis::run(&plus20()).unwrap();
    assert_eq!(nominal.lqr, heavy.lqr);
    assert!((heavy.scenario.plant_vehicle().sprung_mass - 280.8).abs() < 1e-12);
}
