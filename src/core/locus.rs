//! Pole loci: the closed-loop poles of each suspension a parameter affects, as that one parameter (a
//! config key path) goes over a range. Branches are followed from one value to the next by matching
//! each pole to the nearest pole of the next value, so that a branch is one continuous line.
//!
//! Which suspensions a key affects: `lqr.*` the LQR; `pid.*` the PID; anything else (the vehicle,
//! the plant's mass error) all three.

use nalgebra::Complex;
use serde::Serialize;

use crate::core::closed_loop;
use crate::core::lqr;
use crate::core::scenario::Scenario;
use crate::core::Suspension;
use crate::error::{Error, Result};
use crate::numeric::eigen::eigenvalues;

/// Largest number of values.
pub const MAX_N: usize = 2000;

/// The suspensions whose poles `key` moves.
pub fn affected(key: &str) -> Vec<Suspension> {
    if key.starts_with("lqr.") {
        vec![Suspension::Lqr]
    } else if key.starts_with("pid.") {
        vec![Suspension::Pid]
    } else {
        Suspension::ALL.to_vec()
    }
}

/// `n` values from `from` to `to`, log-spaced when `log` (then 0 < from) and linear otherwise.
pub fn values(key: &str, from: f64, to: f64, n: usize, log: bool) -> Result<Vec<f64>> {
    if !(from.is_finite() && to.is_finite()) || (log && !(from > 0.0 && to > 0.0)) {
        return Err(Error::OutOfRange {
            field: key.into(),
            value: from,
            range: format!(
                "a finite range{} for its locus, got {from} … {to}",
                if log {
                    " of positive values (log-spaced)"
                } else {
                    ""
                }
            ),
        });
    }
    if !(2..=MAX_N).contains(&n) {
        return Err(Error::OutOfRange {
            field: "--n".into(),
            value: n as f64,
            range: format!("between 2 and {MAX_N}"),
        });
    }
    let (a, b) = if log {
        (from.log10(), to.log10())
    } else {
        (from, to)
    };
    Ok((0..n)
        .map(|i| {
            let u = a + (b - a) * i as f64 / (n - 1) as f64;
            match i {
                0 => from,
                _ if i == n - 1 => to,
                _ if log => crate::numeric::pow10(u),
                _ => u,
            }
        })
        .collect())
}

/// The closed-loop poles of `which` for scenario `s` (the LQR designed on its nominal vehicle).
pub fn poles_of(s: &Scenario, which: Suspension) -> Result<Vec<Complex<f64>>> {
    let k = if which == Suspension::Lqr {
        lqr::design(&s.vehicle, &s.lqr)?.k
    } else {
        [0.0; 4]
    };
    eigenvalues(&closed_loop::build(s, which, &k).a)
}

/// The locus of one suspension: per value, its poles (`None` where the scenario is invalid or the
/// design fails: a gap), each branch in the same position from one value to the next.
#[derive(Debug, Clone, PartialEq)]
pub struct Locus {
    pub which: Suspension,
    pub values: Vec<f64>,
    pub poles: Vec<Option<Vec<Complex<f64>>>>,
}

/// Orders `next` so that its i-th pole is the nearest (greedily, closest pairs first) to `prev[i]`.
pub fn follow(prev: &[Complex<f64>], next: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    if prev.len() != next.len() {
        return next;
    }
    let n = prev.len();
    // Repeatedly the closest free pair (ties to the first in (i, j) order), without a sort: the same
    // pairing as sorting all pairs stably by distance, and no sort code in the page's wasm.
    let mut out: Vec<Option<usize>> = vec![None; n];
    let mut used = vec![false; n];
    for _ in 0..n {
        let mut best: Option<(f64, usize, usize)> = None;
        for (i, p) in prev.iter().enumerate() {
            if out[i].is_some() {
                continue;
            }
            for (j, q) in next.iter().enumerate() {
                let d = (p - q).norm();
                let better = match best {
                    None => true,
                    Some((b, _, _)) => d.total_cmp(&b).is_lt(),
                };
                if !used[j] && better {
                    best = Some((d, i, j));
                }
            }
        }
        let Some((_, i, j)) = best else {
            break;
        };
        out[i] = Some(j);
        used[j] = true;
    }
    out.into_iter().map(|j| next[j.unwrap_or(0)]).collect()
}

/// The loci of every suspension `key` affects, over `values`.
pub fn locus(s: &Scenario, key: &str, values: &[f64]) -> Result<Vec<Locus>> {
    s.validate()?;
    // The key itself must be numeric.
    s.with_number(key, values.first().copied().unwrap_or(0.0))
        .or_else(|e| match e {
            Error::Parse { .. } => Err(e),
            _ => Ok(s.clone()),
        })?;
    let mut out = Vec::new();
    // A range where no value has poles at all (say all negative values of lqr.r, or a weighting whose
    // every design fails) is the first value's error, naming the key, not a locus of gaps only.
    let (mut any_poles, mut first_error) = (false, None);
    for which in affected(key) {
        let mut poles: Vec<Option<Vec<Complex<f64>>>> = Vec::with_capacity(values.len());
        let mut last: Option<Vec<Complex<f64>>> = None;
        for &v in values {
            let p = match s.with_number(key, v).and_then(|sv| poles_of(&sv, which)) {
                Ok(p) => {
                    any_poles = true;
                    Some(p)
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                    None
                }
            }
            .map(|p| match &last {
                Some(prev) => follow(prev, p),
                None => p,
            });
            if let Some(p) = &p {
                last = Some(p.clone());
            }
            poles.push(p);
        }
        out.push(Locus {
            which,
            values: values.to_vec(),
            poles,
        });
    }
    match first_error {
        Some(e) if !any_poles => Err(e),
        _ => Ok(out),
    }
}

/// One CSV row of `sprung locus`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Row {
    pub value: f64,
    pub suspension: Suspension,
    pub index: usize,
    pub re: f64,
    pub im: f64,
}

/// The loci as rows: value, suspension, branch index, re, im (values without poles are left out).
pub fn rows(loci: &[Locus]) -> Vec<Row> {
    let mut out = Vec::new();
    for l in loci {
        for (v, p) in l.values.iter().zip(&l.poles) {
            for (index, z) in p.iter().flatten().enumerate() {
                out.push(Row {
                    value: *v,
                    suspension: l.which,
                    index,
                    re: z.re,
                    im: z.im,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follow_keeps_branches_in_place() {
        let prev = vec![Complex::new(-1.0, 0.0), Complex::new(-10.0, 5.0)];
        let next = vec![Complex::new(-9.5, 5.2), Complex::new(-1.1, 0.0)];
        let f = follow(&prev, next);
        assert_eq!(f[0], Complex::new(-1.1, 0.0));
        assert_eq!(f[1], Complex::new(-9.5, 5.2));
    }

    #[test]
    fn keys_affect_their_suspensions() {
        assert_eq!(affected("lqr.q.0"), vec![Suspension::Lqr]);
        assert_eq!(affected("lqr.limits.force"), vec![Suspension::Lqr]);
        assert_eq!(affected("pid.body.kp"), vec![Suspension::Pid]);
        assert_eq!(affected("vehicle.sprung_mass").len(), 3);
    }

    #[test]
    fn the_passive_locus_over_the_spring_matches_a_direct_evaluation() {
        let s = Scenario::default();
        let v = values("vehicle.suspension_stiffness", 1e4, 1e5, 5, true).unwrap();
        let l = locus(&s, "vehicle.suspension_stiffness", &v).unwrap();
        let passive = l.iter().find(|l| l.which == Suspension::Passive).unwrap();
        for (x, p) in v.iter().zip(&passive.poles) {
            let mut direct = poles_of(
                &s.with_number("vehicle.suspension_stiffness", *x).unwrap(),
                Suspension::Passive,
            )
            .unwrap();
            let mut got = p.clone().unwrap();
            let key = |a: &Complex<f64>, b: &Complex<f64>| {
                a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im))
            };
            direct.sort_by(key);
            got.sort_by(key);
            assert_eq!(direct, got);
        }
    }
}
