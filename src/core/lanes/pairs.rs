//! The scalar loops in lanes of two, for the page: wasm's simd128 has two f64 lanes, and at the page's
//! opt-level "z" LLVM neither unrolls nor vectorises a loop, so the scalar loops run one row at a time
//! with a loop's overhead on every term.
//!
//! Each lane does what the scalar loop does for its row, term after term in the same order, a multiply
//! and then an add (simd128 has no fused multiply-add), so every result has the scalar loop's bits.
//! Rows beyond a loop's order are padded with zero coefficients; their lanes are never read. Natively
//! the lanes are a pair of scalars, which the tests run against the scalar loops.

use crate::core::comfort::{CASCADE_C_START, CASCADE_N};
use crate::core::simulate::{Discrete, Trace, REST_BELOW, TINY};

/// Two f64 lanes. Every operation is lane-wise IEEE arithmetic.
#[derive(Clone, Copy)]
struct F2(Lanes);

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
type Lanes = core::arch::wasm32::v128;
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
type Lanes = [f64; 2];

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl F2 {
    #[inline(always)]
    fn new(lo: f64, hi: f64) -> F2 {
        F2(core::arch::wasm32::f64x2(lo, hi))
    }
    #[inline(always)]
    fn splat(v: f64) -> F2 {
        F2(core::arch::wasm32::f64x2_splat(v))
    }
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        F2(core::arch::wasm32::f64x2_mul(self.0, o.0))
    }
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        F2(core::arch::wasm32::f64x2_add(self.0, o.0))
    }
    /// +0.0 in a lane whose magnitude is below `t`, as `if v.abs() < t { 0.0 } else { v }`.
    #[inline(always)]
    fn flush_below(self, t: f64) -> F2 {
        use core::arch::wasm32::{f64x2_abs, f64x2_lt, f64x2_splat, v128_andnot};
        F2(v128_andnot(
            self.0,
            f64x2_lt(f64x2_abs(self.0), f64x2_splat(t)),
        ))
    }
    #[inline(always)]
    fn lo(self) -> f64 {
        core::arch::wasm32::f64x2_extract_lane::<0>(self.0)
    }
    #[inline(always)]
    fn hi(self) -> f64 {
        core::arch::wasm32::f64x2_extract_lane::<1>(self.0)
    }
    #[inline(always)]
    fn both(self) -> [f64; 2] {
        [self.lo(), self.hi()]
    }
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
impl F2 {
    #[inline(always)]
    fn new(lo: f64, hi: f64) -> F2 {
        F2([lo, hi])
    }
    #[inline(always)]
    fn splat(v: f64) -> F2 {
        F2([v, v])
    }
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        F2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
    }
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        F2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
    #[inline(always)]
    fn flush_below(self, t: f64) -> F2 {
        let f = |v: f64| if v.abs() < t { 0.0 } else { v };
        F2([f(self.0[0]), f(self.0[1])])
    }
    #[inline(always)]
    fn lo(self) -> f64 {
        self.0[0]
    }
    #[inline(always)]
    fn hi(self) -> f64 {
        self.0[1]
    }
    #[inline(always)]
    fn both(self) -> [f64; 2] {
        self.0
    }
}

/// The largest order [`simulate`] takes: five pairs of rows.
pub(crate) const MAX_ORDER: usize = 10;

/// [`Discrete::run`], with every bit of the scalar loops' trace, for orders 2 to [`MAX_ORDER`] with
/// consistent lengths; `None` for anything else.
///
/// A step is one pass over the state: term j of every row of Φ but the road's and of the five output
/// rows, in pairs (rows 0–1, 2–3, …; outputs 0–1, 2–3 and 4). The rows and outputs start from −0.0,
/// as in `Iterator::sum`, and the next state adds Γ·v to its row, as the scalar loops do. The road's
/// row (the last) is not computed: the next road sample replaces it, as in the scalar loops. Orders up
/// to 5 (the passive and LQR loops) take two pairs of state rows, the others five.
pub(crate) fn simulate(d: &Discrete, zr: &[f64]) -> Option<Trace> {
    let n = d.n;
    if !(2..=MAX_ORDER).contains(&n)
        || d.phi.len() != n * n
        || d.gamma.len() != n
        || d.c.len() != 5 * n
    {
        return None;
    }
    Some(match n {
        ..=5 => simulate_in::<2>(d, zr),
        _ => simulate_in::<5>(d, zr),
    })
}

#[allow(clippy::needless_range_loop)] // indexed: an iterator's `next` is a call at opt-level "z"
/// [`simulate`] with `P` pairs of state rows (rows 0 … 2P − 1, which must hold rows 0 … n − 2), then
/// the outputs' three pairs: eight pairs at most.
fn simulate_in<const P: usize>(d: &Discrete, zr: &[f64]) -> Trace {
    let n = d.n;
    // Column j of Φ's pairs of rows, then of the outputs' (the sixth output row is zero).
    let entry = |m: &[f64], rows: usize, i: usize, j: usize| match i < rows {
        true => m[i * n + j],
        false => 0.0,
    };
    let mut cols = [[F2::splat(0.0); 8]; MAX_ORDER];
    for (j, col) in cols.iter_mut().enumerate().take(n) {
        for (p, pair) in col.iter_mut().enumerate().take(P + 3) {
            *pair = match p < P {
                true => F2::new(entry(&d.phi, n, 2 * p, j), entry(&d.phi, n, 2 * p + 1, j)),
                false => {
                    let q = 2 * (p - P);
                    F2::new(entry(&d.c, 5, q, j), entry(&d.c, 5, q + 1, j))
                }
            };
        }
    }
    let gamma = |i: usize| d.gamma.get(i).copied().unwrap_or(0.0);
    let g: [F2; 5] = std::array::from_fn(|p| F2::new(gamma(2 * p), gamma(2 * p + 1)));
    let len = zr.len();
    let [mut o0, mut o1, mut o2, mut o3, mut o4]: [Vec<f64>; 5] =
        std::array::from_fn(|_| vec![0.0; len]);
    let mut x = [0.0; MAX_ORDER];
    if let Some(&z0) = zr.first() {
        x[n - 1] = z0;
    }
    let inv_dt = 1.0 / d.dt;
    {
        let (o0, o1, o2, o3, o4) = (
            &mut o0[..len],
            &mut o1[..len],
            &mut o2[..len],
            &mut o3[..len],
            &mut o4[..len],
        );
        for k in 0..len {
            // Written out: at opt-level "z" a loop over the pairs stays a loop. The pairs beyond
            // P + 3 are left out when the function is compiled for its P.
            let mut a = [F2::splat(-0.0); 8];
            for j in 0..n {
                // Indexed: slicing an array is a call at opt-level "z".
                let (xj, c) = (F2::splat(x[j]), &cols[j]);
                a[0] = a[0].add(c[0].mul(xj));
                a[1] = a[1].add(c[1].mul(xj));
                a[2] = a[2].add(c[2].mul(xj));
                a[3] = a[3].add(c[3].mul(xj));
                a[4] = a[4].add(c[4].mul(xj));
                if P + 3 > 5 {
                    a[5] = a[5].add(c[5].mul(xj));
                    a[6] = a[6].add(c[6].mul(xj));
                    a[7] = a[7].add(c[7].mul(xj));
                }
            }
            o0[k] = a[P].lo();
            o1[k] = a[P].hi();
            o2[k] = a[P + 1].lo();
            o3[k] = a[P + 1].hi();
            o4[k] = a[P + 2].lo();
            let Some(&z_next) = zr.get(k + 1) else {
                break;
            };
            // `at_rest` and `flush` on x[..n − 1], written over indices: slicing the array is a
            // call at opt-level "z", and its result comes back through memory.
            let mut rest = zr[k] == 0.0 && z_next == 0.0;
            if rest {
                for i in 0..n - 1 {
                    // A NaN is not at rest.
                    if x[i].abs() < REST_BELOW {
                        continue;
                    }
                    rest = false;
                    break;
                }
            }
            let v = F2::splat((z_next - zr[k]) * inv_dt);
            // Written out, as the terms above (at opt-level "z" a closure is a call).
            [x[0], x[1]] = a[0].add(g[0].mul(v)).both();
            [x[2], x[3]] = a[1].add(g[1].mul(v)).both();
            if P > 2 {
                [x[4], x[5]] = a[2].add(g[2].mul(v)).both();
                [x[6], x[7]] = a[3].add(g[3].mul(v)).both();
                [x[8], x[9]] = a[4].add(g[4].mul(v)).both();
            }
            for i in 0..n - 1 {
                if rest || x[i].abs() < TINY {
                    x[i] = 0.0;
                }
            }
            x[n - 1] = z_next;
        }
    }
    Trace {
        signals: [o0, o1, o2, o3, o4],
    }
}

/// The Wk filter's cascade ([`crate::core::comfort::cascade`], with its arguments) in pairs of rows:
/// rows 0–1 are summed over the first 2 states, 2–3 over 4, 4–5 over 6 and 6–7 over 8, each from
/// +0.0, then the input state's term and the input's slope, and flushed below 1e-285. The output row
/// is summed as the scalar loop sums it. Every value passed to `f` has the scalar loop's bits.
pub(crate) fn cascade(
    phi: &[[f64; CASCADE_N]; CASCADE_N - 1],
    gamma: &[f64; CASCADE_N - 1],
    c: &[f64; CASCADE_N],
    dt: f64,
    u: &[f64],
    mut f: impl FnMut(usize, f64),
) {
    const M: usize = CASCADE_N - 1;
    const _: () = assert!(CASCADE_C_START == 4 && M == 8);
    // Column j of the pair of rows 2p, 2p + 1; column 8 is the input state's.
    let pair = |p: usize, j: usize| F2::new(phi[2 * p][j], phi[2 * p + 1][j]);
    let p0 = [pair(0, 0), pair(0, 1)];
    let p1 = [pair(1, 0), pair(1, 1), pair(1, 2), pair(1, 3)];
    let p2: [F2; 6] = std::array::from_fn(|j| pair(2, j));
    let p3: [F2; 8] = std::array::from_fn(|j| pair(3, j));
    let input: [F2; 4] = std::array::from_fn(|p| pair(p, M));
    let g: [F2; 4] = std::array::from_fn(|p| F2::new(gamma[2 * p], gamma[2 * p + 1]));
    let mut x = [0.0; CASCADE_N];
    let Some(&u0) = u.first() else {
        return;
    };
    x[M] = u0;
    let inv_dt = 1.0 / dt;
    let last = u.len() - 1;
    let zero = F2::splat(0.0);
    for k in 0..u.len() {
        let y = 0.0 + c[4] * x[4];
        let y = y + c[5] * x[5];
        let y = y + c[6] * x[6];
        let y = y + c[7] * x[7];
        f(k, y + c[M] * x[M]);
        if k == last {
            break;
        }
        let v = F2::splat((u[k + 1] - u[k]) * inv_dt);
        // Written out: at opt-level "z" a loop over the terms stays a loop.
        let s: [F2; CASCADE_N] = std::array::from_fn(|j| F2::splat(x[j]));
        let r0 = zero.add(p0[0].mul(s[0])).add(p0[1].mul(s[1]));
        let r1 = zero.add(p1[0].mul(s[0])).add(p1[1].mul(s[1]));
        let r1 = r1.add(p1[2].mul(s[2])).add(p1[3].mul(s[3]));
        let r2 = zero.add(p2[0].mul(s[0])).add(p2[1].mul(s[1]));
        let r2 = r2.add(p2[2].mul(s[2])).add(p2[3].mul(s[3]));
        let r2 = r2.add(p2[4].mul(s[4])).add(p2[5].mul(s[5]));
        let r3 = zero.add(p3[0].mul(s[0])).add(p3[1].mul(s[1]));
        let r3 = r3.add(p3[2].mul(s[2])).add(p3[3].mul(s[3]));
        let r3 = r3.add(p3[4].mul(s[4])).add(p3[5].mul(s[5]));
        let r3 = r3.add(p3[6].mul(s[6])).add(p3[7].mul(s[7]));
        // The input state's term and the slope's, then the flush (a function: at opt-level "z" a
        // closure is a call).
        #[inline(always)]
        fn end(r: F2, input: F2, x_in: F2, g: F2, v: F2) -> F2 {
            r.add(input.mul(x_in)).add(g.mul(v)).flush_below(TINY)
        }
        let r0 = end(r0, input[0], s[M], g[0], v);
        let r1 = end(r1, input[1], s[M], g[1], v);
        let r2 = end(r2, input[2], s[M], g[2], v);
        let r3 = end(r3, input[3], s[M], g[3], v);
        x = [
            r0.lo(),
            r0.hi(),
            r1.lo(),
            r1.hi(),
            r2.lo(),
            r2.hi(),
            r3.lo(),
            r3.hi(),
            u[k + 1],
        ];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::{Preset, RoadKind, Scenario};
    use crate::core::simulate::tests::{bits, discretes};
    use crate::core::{road, Suspension};
    use crate::numeric::rng::Rng;

    /// The pairs against the scalar loops: every bit of every signal.
    fn check(d: &Discrete, zr: &[f64], what: &str) {
        let pairs = simulate(d, zr).unwrap_or_else(|| panic!("{what}: the pairs apply"));
        assert_eq!(bits(&pairs), bits(&d.run_scalar(zr)), "{what}");
    }

    #[test]
    fn the_pairs_give_the_bits_of_the_scalar_loops_for_every_preset_and_road() {
        for p in Preset::ALL {
            let s = p.scenario();
            let zr = road::samples(&s);
            for d in discretes(&s) {
                check(&d, &zr, &format!("{p:?}, order {}", d.n));
            }
        }
        // Steps, ISO roads and other sample times; PID loops of orders 6 to 10.
        for (kind, dt, body_kd, travel_kd, travel_ki) in [
            (RoadKind::Step, 2e-3, 0.0, 0.0, 0.0),
            (RoadKind::Iso8608, 1e-3, 3.8e6, 0.0, 0.0),
            (RoadKind::Bump, 1e-4, 3.8e6, 0.0, 1.27e4),
            (RoadKind::Bump, 1e-2, 3.8e6, 1e3, 1.27e4),
        ] {
            let mut s = Scenario {
                dt,
                duration: 2.0,
                ..Scenario::default()
            };
            s.road.kind = kind;
            s.pid.body.kd = body_kd;
            s.pid.travel.kd = travel_kd;
            s.pid.travel.ki = travel_ki;
            let zr = road::samples(&s);
            for d in discretes(&s) {
                check(&d, &zr, &format!("{kind:?} at {dt}, order {}", d.n));
            }
        }
    }

    /// Orders 2 to 10 with random coefficients, roads through ±0.0, subnormals and values about the
    /// flush's thresholds, and a long flat end (rest, and the flush to rest).
    #[test]
    fn the_pairs_give_the_bits_of_the_scalar_loops_for_every_order_and_odd_values() {
        let mut rng = Rng::new(11);
        let odd = |rng: &mut Rng| {
            let u = rng.uniform_open0();
            let v = [
                0.0,
                -0.0,
                1e-300,
                -3e-290,
                1e-282,
                5e-324,
                -1e-310,
                1e-285,
                f64::MAX / 8.0,
            ];
            match (u * 20.0) as usize {
                k if k < v.len() => v[k],
                _ => (rng.uniform_open0() - 0.5) * 4.0,
            }
        };
        for n in 2..=MAX_ORDER {
            for case in 0..6 {
                // Contracting Φ (or not, in the last case) so that long runs reach rest or grow.
                let scale = if case == 5 { 0.7 } else { 0.3 / n as f64 };
                let phi: Vec<f64> = (0..n * n).map(|_| odd(&mut rng) * scale).collect();
                let gamma: Vec<f64> = (0..n).map(|_| odd(&mut rng)).collect();
                let c: Vec<f64> = (0..5 * n).map(|_| odd(&mut rng)).collect();
                let d = Discrete {
                    n,
                    phi,
                    gamma,
                    c,
                    dt: [1e-3, 0.01, 0.5][case % 3],
                };
                let mut zr: Vec<f64> = (0..300).map(|_| odd(&mut rng) * 0.1).collect();
                zr.extend(std::iter::repeat_n(0.0, 400));
                zr.extend([-0.0, 0.0, -0.0]);
                check(&d, &zr, &format!("order {n}, case {case}"));
                check(&d, &zr[..1], &format!("order {n}, case {case}, one sample"));
                check(&d, &[], &format!("order {n}, case {case}, no sample"));
            }
        }
    }

    /// The cascade in pairs against the scalar loop, every bit of every output: the filter at several
    /// steps over a signal through Wk's band, through ±0.0, subnormals and values about the flush's
    /// 1e-285, and huge values; no sample and one.
    #[test]
    fn the_cascade_in_pairs_gives_the_bits_of_the_scalar_loop() {
        use crate::core::comfort::{cascade as scalar, WkFilter};
        let mut rng = Rng::new(5);
        let mut checked = 0;
        for dt in [1e-4, 1e-3, 2e-3, 1e-2] {
            let wk = WkFilter::new(dt).expect("a valid dt");
            let (phi, gamma, c) = wk.cascade().expect("the cascade's pattern");
            let rows: [[f64; CASCADE_N]; CASCADE_N - 1] =
                std::array::from_fn(|i| std::array::from_fn(|j| phi[i * CASCADE_N + j]));
            let gamma: [f64; CASCADE_N - 1] = std::array::from_fn(|i| gamma[i]);
            let c: [f64; CASCADE_N] = std::array::from_fn(|j| c[j]);
            let odd = [
                0.0, -0.0, 1e-300, -1e-284, 1e-286, 5e-324, -1e-310, 1e150, -3e200,
            ];
            let band: Vec<f64> = (0..3000)
                .map(|k| libm::sin(k as f64 * 0.37) * 2.0 + libm::sin(k as f64 * 0.011))
                .chain(std::iter::repeat_n(0.0, 2000))
                .collect();
            let odds: Vec<f64> = (0..2000)
                .map(|_| odd[(rng.uniform_open0() * 9.0) as usize % 9])
                .chain(std::iter::repeat_n(-0.0, 500))
                .collect();
            // Through the flush's threshold slowly: 1e-275 down to 1e-300, alternating in sign.
            let tiny: Vec<f64> = (0..2500)
                .map(|k| libm::pow(10.0, -275.0 - k as f64 / 100.0) * [1.0, -1.0][k % 2])
                .collect();
            let all = [&band[..], &odds, &tiny].concat();
            for u in [&band[..], &odds, &tiny, &all, &band[..1], &[][..]] {
                let mut want = Vec::new();
                scalar(&rows, &gamma, &c, dt, u, |k, y| want.push((k, y.to_bits())));
                let mut got = Vec::new();
                cascade(&rows, &gamma, &c, dt, u, |k, y| got.push((k, y.to_bits())));
                assert_eq!(got.len(), want.len(), "dt {dt}");
                let first = got.iter().zip(&want).position(|(a, b)| a != b);
                assert_eq!(
                    first,
                    None,
                    "dt {dt}, {} samples: first difference",
                    u.len()
                );
                checked += got.len();
            }
        }
        assert_eq!(checked, 4 * (2 * 10_000 + 1));
    }

    /// Two cases the random ones may miss: outputs whose every term is −0.0 (a sum from −0.0 keeps
    /// the sign, as the scalar loops' do), and a state that halves every step over a flat road,
    /// which must come exactly to rest.
    #[test]
    fn the_pairs_keep_a_negative_zero_and_come_to_rest() {
        let zeros = Discrete {
            n: 3,
            phi: vec![0.5; 9],
            gamma: vec![0.0; 3],
            c: vec![-1.0; 15],
            dt: 1e-3,
        };
        let zr = [0.0; 4];
        check(&zeros, &zr, "all terms -0.0");
        let t = simulate(&zeros, &zr).expect("the pairs apply");
        assert!(t
            .signals
            .iter()
            .flatten()
            .all(|y| y.to_bits() == (-0.0f64).to_bits()));
        let halving = Discrete {
            n: 3,
            phi: vec![0.5, 0.0, 0.1, 0.0, 0.5, 0.2, 0.0, 0.0, 1.0],
            gamma: vec![0.01, -0.02, 1e-3],
            c: (0..15).map(|k| 1.0 + k as f64).collect(),
            dt: 1e-3,
        };
        let zr: Vec<f64> = (0..1200).map(|k| if k < 10 { 1.0 } else { 0.0 }).collect();
        check(&halving, &zr, "halving");
        let t = simulate(&halving, &zr).expect("the pairs apply");
        // 0.5^k passes 1e-280 (the rest test's bound) after about 930 steps.
        assert!(t
            .signals
            .iter()
            .all(|o| o[1000..].iter().all(|y| y.to_bits() == 0)));
        assert!(t.signals.iter().all(|o| o[900] != 0.0));
    }

    #[test]
    fn the_pairs_decline_what_they_do_not_take() {
        let lqr = discretes(&Scenario::default())[Suspension::Lqr.index()].clone();
        let mut bad = lqr.clone();
        bad.phi.pop();
        assert!(simulate(&bad, &[0.0, 1.0]).is_none());
        let mut bad = lqr.clone();
        bad.c.push(0.0);
        assert!(simulate(&bad, &[0.0, 1.0]).is_none());
        let mut bad = lqr.clone();
        bad.gamma.pop();
        assert!(simulate(&bad, &[0.0, 1.0]).is_none());
        let n = MAX_ORDER + 1;
        let big = Discrete {
            n,
            phi: vec![0.0; n * n],
            gamma: vec![0.0; n],
            c: vec![0.0; 5 * n],
            dt: 1e-3,
        };
        assert!(simulate(&big, &[0.0, 1.0]).is_none());
        let one = Discrete {
            n: 1,
            phi: vec![1.0],
            gamma: vec![0.0],
            c: vec![0.0; 5],
            dt: 1e-3,
        };
        assert!(simulate(&one, &[0.0, 1.0]).is_none());
    }
}
