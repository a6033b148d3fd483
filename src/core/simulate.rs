//! Exact simulation of a closed loop over a sampled road.
//!
//! The road is linear between samples, so zr' is constant over each step. We add zr to the state,
//! X = [z; zr], giving X' = [[A, b_disp], [0, 0]] X + [b_rate; 1]·zr', and discretise exactly with one
//! matrix exponential (zero-order hold on zr'). This is exact for any stiffness: no step-size limit,
//! no explicit integrator. After each step the zr entry is set to the road sample itself, so rounding
//! cannot drift the road.

use nalgebra::DMatrix;

use crate::core::closed_loop::ClosedLoop;
use crate::core::Output;
use crate::error::Result;
use crate::numeric::discretise::discretise;

/// A closed loop discretised at one time step, stored flat for a tight loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Discrete {
    /// States including the road state (the last one).
    pub n: usize,
    /// Φ, row-major n×n.
    pub phi: Vec<f64>,
    /// Γ, length n.
    pub gamma: Vec<f64>,
    /// Output rows over X, row-major 5×n.
    pub c: Vec<f64>,
    pub dt: f64,
}

/// The five output signals of one suspension, one value per sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    pub signals: [Vec<f64>; 5],
}

impl Trace {
    pub fn get(&self, o: Output) -> &[f64] {
        &self.signals[o.index()]
    }
}

impl Discrete {
    /// Discretises `cl` at step `dt`.
    pub fn new(cl: &ClosedLoop, dt: f64) -> Result<Discrete> {
        let nz = cl.order();
        let n = nz + 1;
        let mut a = DMatrix::<f64>::zeros(n, n);
        a.view_mut((0, 0), (nz, nz)).copy_from(&cl.a);
        a.view_mut((0, nz), (nz, 1)).copy_from(&cl.b_disp);
        let mut b = DMatrix::<f64>::zeros(n, 1);
        b.view_mut((0, 0), (nz, 1)).copy_from(&cl.b_rate);
        b[(nz, 0)] = 1.0;
        let (phi, gamma) = discretise(&a, &b, dt)?;
        let mut phi_flat = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                phi_flat.push(phi[(i, j)]);
            }
        }
        let mut c = Vec::with_capacity(5 * n);
        for o in Output::ALL {
            for j in 0..nz {
                c.push(cl.c[(o.index(), j)]);
            }
            c.push(cl.d_disp[o.index()]);
        }
        Ok(Discrete {
            n,
            phi: phi_flat,
            gamma: gamma.column(0).iter().cloned().collect(),
            c,
            dt,
        })
    }

    /// Simulates from rest over the road samples `zr` (one per time sample).
    ///
    /// Orders 5 to 9 (every suspension of the
    /// paper, and PID loops with up to five controller states) take a loop specialised on the order, with
    /// the coefficients in fixed-size arrays and no heap allocation but the five output signals; any
    /// other order takes the generic loop (which allocates two scratch vectors once). Both sum each row
    /// in the same order, so they give the same bits.
    ///
    /// Subnormal numbers cost about 100× a normal operation on x86, and a response decaying to rest goes
    /// through them (after about 40 s for the paper's LQR). So, after each step: once the road is flat at
    /// zero and every state entry is below 1e-280, the state is set to exactly zero (rest is a fixed
    /// point); otherwise any entry below 1e-285 is set to zero (e.g. the velocities of a car settling
    /// on a step). Either changes the response by less than 1e-270 in absolute value, and only once it
    /// has decayed by some 270 orders of magnitude.
    ///
    /// On x86-64 with AVX2, orders 5 to 9 take the same loop in lanes of four rows
    /// ([`crate::core::lanes`]); the wasm build takes orders 2 to 10 in pairs of rows
    /// ([`crate::core::lanes::pairs`], simd128) and any other in the generic loop. Every way gives the
    /// same bits.
    pub fn run(&self, zr: &[f64]) -> Trace {
        if let Some((trace, _)) = crate::core::lanes::run(self, None, zr, 0) {
            return trace;
        }
        // The page's wasm takes the same loop in pairs of rows (simd128), with the same bits.
        #[cfg(target_arch = "wasm32")]
        if let Some(trace) = crate::core::lanes::pairs::simulate(self, zr) {
            return trace;
        }
        self.run_scalar(zr)
    }

    /// [`Discrete::run`] without the lanes: in the wasm build, the generic loop only.
    pub(crate) fn run_scalar(&self, zr: &[f64]) -> Trace {
        // The wasm reaches this only for what the pairs decline: orders the fixed loops do not take.
        #[cfg(target_arch = "wasm32")]
        return self.run_generic(zr);
        #[cfg(not(target_arch = "wasm32"))]
        match self.n {
            5 => self.run_fixed::<5>(zr),
            6 => self.run_fixed::<6>(zr),
            7 => self.run_fixed::<7>(zr),
            8 => self.run_fixed::<8>(zr),
            9 => self.run_fixed::<9>(zr),
            _ => self.run_generic(zr),
        }
    }

    /// The loop for any order (and the fallback when the stored lengths do not match `n`).
    fn run_generic(&self, zr: &[f64]) -> Trace {
        let n = self.n;
        let len = zr.len();
        let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; len]);
        if n == 0 || self.phi.len() != n * n || self.gamma.len() != n || self.c.len() != 5 * n {
            return Trace { signals: out };
        }
        // Scratch allocated once, not per step.
        let mut x = vec![0.0; n];
        let mut next = vec![0.0; n];
        if let Some(&z0) = zr.first() {
            x[n - 1] = z0;
        }
        let inv_dt = 1.0 / self.dt;
        for k in 0..len {
            for (sig, row) in out.iter_mut().zip(self.c.chunks_exact(n)) {
                sig[k] = row.iter().zip(&x).map(|(c, x)| c * x).sum();
            }
            if k + 1 == len {
                break;
            }
            let at_rest = at_rest(&x[..n - 1], zr[k], zr[k + 1]);
            let v = (zr[k + 1] - zr[k]) * inv_dt;
            for ((nx, row), g) in next
                .iter_mut()
                .zip(self.phi.chunks_exact(n))
                .zip(&self.gamma)
            {
                *nx = row.iter().zip(&x).map(|(p, x)| p * x).sum::<f64>() + g * v;
            }
            std::mem::swap(&mut x, &mut next);
            flush(&mut x[..n - 1], at_rest);
            x[n - 1] = zr[k + 1];
        }
        Trace { signals: out }
    }

    /// The loop for order `N`: Φ and C stored by column, so that one pass over x computes the next state
    /// and the five outputs together, every row summed over j = 0, 1, … as in [`Discrete::run_generic`].
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    fn run_fixed<const N: usize>(&self, zr: &[f64]) -> Trace {
        if self.phi.len() != N * N || self.gamma.len() != N || self.c.len() != 5 * N {
            return self.run_generic(zr);
        }
        let len = zr.len();
        let [mut o0, mut o1, mut o2, mut o3, mut o4]: [Vec<f64>; 5] =
            std::array::from_fn(|_| vec![0.0; len]);
        // Column j of Φ (all N rows; the road row's result is replaced by the sample) and of C.
        let mut phi_t = [[0.0; N]; N];
        let mut c_t = [[0.0; 5]; N];
        for (j, (pt, ct)) in phi_t.iter_mut().zip(c_t.iter_mut()).enumerate() {
            for (i, p) in pt.iter_mut().enumerate() {
                *p = self.phi[i * N + j];
            }
            for (o, c) in ct.iter_mut().enumerate() {
                *c = self.c[o * N + j];
            }
        }
        let mut gamma = [0.0; N];
        gamma.copy_from_slice(&self.gamma);
        let mut x = [0.0; N];
        if let Some(&z0) = zr.first() {
            x[N - 1] = z0;
        }
        let inv_dt = 1.0 / self.dt;
        {
            let (o0, o1, o2, o3, o4) = (
                &mut o0[..len],
                &mut o1[..len],
                &mut o2[..len],
                &mut o3[..len],
                &mut o4[..len],
            );
            for k in 0..len {
                // -0.0 is the identity of addition, as in `Iterator::sum`.
                let mut s = [-0.0; N];
                let mut y = [-0.0; 5];
                for (xj, (pt, ct)) in x.iter().zip(phi_t.iter().zip(&c_t)) {
                    for (si, p) in s.iter_mut().zip(pt) {
                        *si += p * xj;
                    }
                    for (yo, c) in y.iter_mut().zip(ct) {
                        *yo += c * xj;
                    }
                }
                o0[k] = y[0];
                o1[k] = y[1];
                o2[k] = y[2];
                o3[k] = y[3];
                o4[k] = y[4];
                let Some(&z_next) = zr.get(k + 1) else {
                    break;
                };
                let at_rest = at_rest(&x[..N - 1], zr[k], z_next);
                let v = (z_next - zr[k]) * inv_dt;
                for ((xi, si), g) in x.iter_mut().zip(&s).zip(&gamma) {
                    *xi = si + g * v;
                }
                flush(&mut x[..N - 1], at_rest);
                x[N - 1] = z_next;
            }
        }
        Trace {
            signals: [o0, o1, o2, o3, o4],
        }
    }
}

/// Below this magnitude in every entry, over a road flat at zero, the car is at rest (see `Discrete::run`).
/// Far below any physical value (the response is centimetres), and large enough that its products with
/// the coefficients of Φ and C (the smallest are about 1e-18) are normal numbers.
pub(crate) const REST_BELOW: f64 = 1e-280;

/// Whether the state `x` (without the road state) is at rest over a step from road sample `z0` to `z1`.
/// A plain loop: at the page's opt-level "z", `Iterator::all` and its closure are two calls a step.
#[inline(always)]
pub(crate) fn at_rest(x: &[f64], z0: f64, z1: f64) -> bool {
    if z0 != 0.0 || z1 != 0.0 {
        return false;
    }
    for v in x {
        // A NaN is not at rest.
        if v.abs() < REST_BELOW {
            continue;
        }
        return false;
    }
    true
}

/// Below this magnitude one state entry is set to zero (see `Discrete::run`): 1e5 below [`REST_BELOW`],
/// so that it does not act on a state decaying to rest as a whole, whose entries stay within a few orders
/// of magnitude of each other.
pub(crate) const TINY: f64 = 1e-285;

/// Sets the state to zero at rest, and otherwise any entry below [`TINY`] (see `Discrete::run`).
#[inline(always)]
pub(crate) fn flush(x: &mut [f64], at_rest: bool) {
    if at_rest {
        x.fill(0.0);
    } else {
        for v in x {
            if v.abs() < TINY {
                *v = 0.0;
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::core::closed_loop;
    use crate::core::scenario::{Preset, RoadKind, Scenario};
    use crate::core::Suspension;
    use crate::core::{lqr, road};

    /// `run` as it was before the specialised loops and the flush, kept verbatim as the reference.
    fn original_run(d: &Discrete, zr: &[f64]) -> Trace {
        let n = d.n;
        let len = zr.len();
        let mut out: [Vec<f64>; 5] = Default::default();
        for s in out.iter_mut() {
            s.resize(len, 0.0);
        }
        let mut x = vec![0.0; n];
        let mut next = vec![0.0; n];
        if let Some(&z0) = zr.first() {
            x[n - 1] = z0;
        }
        let inv_dt = 1.0 / d.dt;
        for k in 0..len {
            for (o, sig) in out.iter_mut().enumerate() {
                let row = &d.c[o * n..(o + 1) * n];
                sig[k] = row.iter().zip(&x).map(|(c, x)| c * x).sum();
            }
            if k + 1 == len {
                break;
            }
            let v = (zr[k + 1] - zr[k]) * inv_dt;
            for (i, nx) in next.iter_mut().enumerate() {
                let row = &d.phi[i * n..(i + 1) * n];
                *nx = row.iter().zip(&x).map(|(p, x)| p * x).sum::<f64>() + d.gamma[i] * v;
            }
            std::mem::swap(&mut x, &mut next);
            x[n - 1] = zr[k + 1];
        }
        Trace { signals: out }
    }

    /// The three suspensions' loops of `s`, discretised at its dt (also for `lanes`' tests).
    pub(crate) fn discretes(s: &Scenario) -> Vec<Discrete> {
        let k = lqr::design(&s.vehicle, &s.lqr).unwrap().k;
        Suspension::ALL
            .iter()
            .map(|&w| Discrete::new(&closed_loop::build(s, w, &k), s.dt).unwrap())
            .collect()
    }

    /// Every bit of every signal of `t`.
    pub(crate) fn bits(t: &Trace) -> Vec<Vec<u64>> {
        t.signals
            .iter()
            .map(|s| s.iter().map(|v| v.to_bits()).collect())
            .collect()
    }

    #[test]
    fn specialised_loop_gives_the_bits_of_the_generic_and_original_loops() {
        for p in Preset::ALL {
            let s = p.scenario();
            let zr = road::samples(&s);
            for d in discretes(&s) {
                assert!((5..=9).contains(&d.n), "order {}", d.n);
                let fast = d.run(&zr);
                assert_eq!(fast.signals[0].len(), zr.len());
                assert_eq!(bits(&fast), bits(&d.run_generic(&zr)), "{p:?} n = {}", d.n);
                assert_eq!(
                    bits(&fast),
                    bits(&original_run(&d, &zr)),
                    "{p:?} n = {}",
                    d.n
                );
            }
        }
    }

    #[test]
    fn every_specialised_order_matches_the_generic_loop() {
        // PID loops with 0 to 5 controller states: orders 5 to 9 and the generic order 10 (two filtered
        // derivatives and two integrators give 4; the order-10 case is the generic loop on its own).
        let mut s = Scenario::default();
        let zr = road::samples(&s);
        let mut seen = Vec::new();
        for (body_kd, travel_kd, travel_ki) in [
            (0.0, 0.0, 0.0),
            (3.8e6, 0.0, 0.0),
            (3.8e6, 0.0, 1.27e4),
            (3.8e6, 1e3, 1.27e4),
        ] {
            s.pid.body.kd = body_kd;
            s.pid.travel.kd = travel_kd;
            s.pid.travel.ki = travel_ki;
            let d = &discretes(&s)[Suspension::Pid.index()];
            seen.push(d.n);
            assert_eq!(bits(&d.run(&zr)), bits(&d.run_generic(&zr)), "n = {}", d.n);
            assert_eq!(
                bits(&d.run(&zr)),
                bits(&original_run(d, &zr)),
                "n = {}",
                d.n
            );
        }
        assert_eq!(seen, vec![6, 7, 8, 9]);
    }

    #[test]
    fn the_flush_changes_a_decaying_response_only_below_1e_minus_270() {
        // The LQR response decays by about 1e-69 a second: by 60 s it has gone through the subnormal range
        // (over the bump it comes to rest; on a step its velocities decay while it holds the step).
        let subnormal = |t: &Trace| t.signals.iter().flatten().any(|v| v.is_subnormal());
        for kind in [RoadKind::Bump, RoadKind::Step] {
            let mut s = Scenario {
                duration: 60.0,
                dt: 0.01,
                ..Scenario::default()
            };
            s.road.kind = kind;
            let zr = road::samples(&s);
            for d in discretes(&s) {
                let fast = d.run(&zr);
                let reference = original_run(&d, &zr);
                assert_eq!(bits(&fast), bits(&d.run_generic(&zr)));
                assert!(!subnormal(&fast));
                for (a, b) in fast.signals.iter().zip(&reference.signals) {
                    let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                    for (x, y) in a.iter().zip(b) {
                        assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
                        assert!((x - y).abs() < 1e-270, "{x} vs {y}");
                    }
                }
            }
            if kind == RoadKind::Bump {
                // The case exercises the flush: without it the LQR outputs reach subnormal numbers, with
                // it the car is exactly at rest at the end.
                let lqr = &discretes(&s)[Suspension::Lqr.index()];
                assert!(subnormal(&original_run(lqr, &zr)));
                assert!(lqr.run(&zr).signals.iter().all(|o| o.last() == Some(&0.0)));
            }
        }
    }

    #[test]
    fn inconsistent_lengths_give_zeros_not_a_panic() {
        let d = Discrete {
            n: 5,
            phi: vec![1.0; 3],
            gamma: vec![0.0; 5],
            c: vec![0.0; 25],
            dt: 0.001,
        };
        let t = d.run(&[0.0, 1.0, 2.0]);
        assert!(t.signals.iter().all(|s| s == &[0.0; 3]));
        assert_eq!(d.run(&[]).signals[0].len(), 0);
    }
}
