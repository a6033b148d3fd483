//! The continuous algebraic Riccati equation AᵀP + PA − PGP + Q = 0 (G = BR⁻¹Bᵀ), solved in the crate
//! on nalgebra (no LAPACK, so it runs in wasm as it does natively).
//!
//! Method: the matrix sign function of the Hamiltonian [[A, −G], [−Q, −Aᵀ]] by Newton's iteration with
//! determinant scaling gives a first stabilising P; Newton–Kleinman steps in correction form (ΔP from a
//! Lyapunov equation in the closed loop, driven by the current residual) then refine it to working
//! precision. This is done in up to four attempts, each accepted only by the test below:
//! 1. on the problem as given (each Lyapunov equation solved on its n(n+1)/2 symmetric unknowns by LU,
//!    stopping at the first step that does not lower the relative residual), on column-major buffers
//!    with no allocation inside a loop: the paper's cases, and every problem this solved before the
//!    later attempts were added, are solved here;
//! 2. if attempt 1 gave a P that fails the test, that P refined on an exactly scaled problem: the state
//!    balanced by a diagonal similarity D (powers of 2, from A), and Q, R multiplied by a common power
//!    of 2 α so that ‖αDQD‖ ≈ ‖D⁻¹GD⁻¹/α‖ (which leaves K unchanged and P scaled by α); the refinement
//!    is Newton–Kleinman as iterative refinement, with the residual summed in twice the working
//!    precision and each Lyapunov equation solved by Bartels–Stewart, for up to [`MAX_NEWTON`] steps;
//! 3. the same refinement from the sign function of the scaled Hamiltonian, stopped at its rounding
//!    floor (the refinement needs only a stabilising start);
//! 4. when A is asymptotically stable, the same refinement from P = 0 (K = 0), which needs no sign
//!    function (with Q = 0 it gives P = 0, K = 0 exactly).
//!
//! Acceptance: the closed loop A − BK is asymptotically stable, and the backward error
//! η = ‖R(P)‖₁ / (‖|Aᵀ||P|‖₁ + ‖|P||A|‖₁ + ‖|P||G||P|‖₁ + ‖Q‖₁), R(P) = AᵀP + PA − PGP + Q,
//! is at most [`ACCEPT_RESIDUAL`] (attempt 1 must also meet it with its older measure, the relative
//! residual below). P solves the equation exactly with Q replaced by Q − R(P); the denominator bounds
//! what rounding alone makes of the terms when R(P) is evaluated (|X| is the matrix of absolute values),
//! so η is at the level of the unit roundoff for a P that is exact to working precision however the
//! terms cancel, and it does not depend on the size of P alone: for Q = 0 and a stable A the exact P = 0
//! gives R = 0 and η = 0 (the denominator is floored at the smallest normal number). The relative
//! residual ‖R(P)‖₁ / (‖AᵀP‖₁ + ‖PA‖₁ + ‖PGP‖₁ + ‖Q‖₁), still reported, can stay far above the unit
//! roundoff for an exact P when AᵀP or BᵀP cancel (widely spread weights), and is 0/0 when P → 0.
//! A small η bounds the residual, not the error of K: on an ill-conditioned problem (a lightly damped
//! mode the actuator barely moves, with K = R⁻¹BᵀP cancelling by 1e6) K can be in error by 1e-4 to
//! 1e-3 of its size while η is 1e-17 (measured against 60-digit solutions on the hardest cases of
//! `tests/fuzz_campaign.rs`; the median error there is 5e-11).

use nalgebra::{Complex, DMatrix, DVector};

use crate::error::{Error, Result};
use crate::numeric::all_finite;
use crate::numeric::eigen::{eigenvalues, MAX_ENTRY};
use crate::numeric::memo;
use crate::numeric::sylvester::{lyapunov_schur, RealSchur};
use sign::{hamiltonian, p_from_sign, sign_function};

/// Calls `$f(order, args…)` with the order a constant natively for the quarter car's 4 states (its
/// kernels then unroll), else the run-time `$n`: one body, so the same arithmetic and bits either way.
macro_rules! with_order {
    ($n:expr, $($f:ident)::+($($arg:expr),*)) => {{
        #[cfg(not(target_arch = "wasm32"))]
        let value = if $n == 4 {
            $($f)::+(dense::Fixed::<4>, $($arg),*)
        } else {
            $($f)::+($n, $($arg),*)
        };
        #[cfg(target_arch = "wasm32")]
        let value = $($f)::+($n, $($arg),*);
        value
    }};
}

/// Largest backward error η (see the module docs) of an accepted solution.
const ACCEPT_RESIDUAL: f64 = 1e-9;

/// The solution of a CARE.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// The stabilising solution P (symmetric, positive semi-definite).
    pub p: DMatrix<f64>,
    /// The optimal gain K = R⁻¹BᵀP.
    pub k: DMatrix<f64>,
    /// ‖AᵀP + PA − PGP + Q‖₁ divided by ‖AᵀP‖₁ + ‖PA‖₁ + ‖PGP‖₁ + ‖Q‖₁ (0 when all vanish).
    pub relative_residual: f64,
    /// The backward error η of the module docs, at most `ACCEPT_RESIDUAL` (1e-9).
    pub backward_error: f64,
    /// Sign-function iterations used (0 when attempt 2 or 4 solved it).
    pub sign_iterations: usize,
    /// Newton–Kleinman refinement steps used.
    pub newton_steps: usize,
    /// The eigenvalues of A − BK (all with Re λ < 0), as the acceptance test found them.
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
}

pub(crate) fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Re λ above −`AXIS_TOL`·‖A‖₁ (A balanced) counts as on or right of the imaginary axis: the eigenvalues
/// of a balanced matrix are computed with an error of a small multiple of ε·‖A‖, so a mode further left
/// is stable beyond doubt and needs no control.
const AXIS_TOL: f64 = 1e-12;

/// [A − λI, B] (A balanced, B scaled to ‖A‖₁) with a smallest singular value at or below
/// `PBH_TOL`·‖A‖₁ is taken as rank-deficient: λ cannot be moved by the input.
const PBH_TOL: f64 = 1e-10;

/// Checks stabilisability of (A, B) by the PBH test on every eigenvalue with Re λ ≥ 0.
///
/// The test is made scale-free first, since stabilisability is invariant under a change of state
/// coordinates and of input units while both tolerances are relative to a norm: A is balanced by an
/// exact diagonal similarity A_b = D⁻¹AD (powers of 2), so B becomes D⁻¹B, and B is scaled to
/// ‖B‖₁ = ‖A_b‖₁. Without this, a plant in SI units (stiffness/mass ~1e5 in A, 1/mass ~1e-3 in B)
/// makes a well-controllable mode look uncontrollable. Only modes with Re λ ≥ −`AXIS_TOL`·‖A_b‖₁ are
/// tested: a slightly damped mode (Re λ ≈ −1e-7) is stable and needs no control.
pub fn check_stabilisable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<()> {
    let n = a.nrows();
    let mut a = a.clone();
    let mut b = b.clone();
    if n > 1 && a.iter().all(|v| v.abs() <= MAX_ENTRY) {
        let d = crate::numeric::schur::balance(&mut a);
        for (i, di) in d.iter().enumerate() {
            b.row_mut(i).scale_mut(1.0 / di);
        }
    }
    let a_norm = norm1(&a);
    let b_norm = norm1(&b);
    if a_norm > 0.0 && b_norm > 0.0 && (a_norm / b_norm).is_finite() {
        b *= a_norm / b_norm;
    }
    let scale = a_norm.max(norm1(&b)).max(f64::MIN_POSITIVE);
    let (a, b) = (&a, &b);
    for lambda in eigenvalues(a)? {
        if lambda.re < -AXIS_TOL * scale {
            continue;
        }
        let smallest = pbh_smallest(a, b, lambda);
        if smallest <= PBH_TOL * scale {
            return Err(Error::NotStabilisable {
                re: lambda.re,
                im: lambda.im,
            });
        }
    }
    Ok(())
}

/// [`check_stabilisable`], remembering the verdict for the last few (A, B) ([`memo::last`]).
fn check_stabilisable_cached(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<()> {
    thread_local! {
        static LAST: memo::Slot<Result<()>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    memo::last(&LAST, &[a, b], || check_stabilisable(a, b))
}

/// The smallest singular value of [A − λI, B]. In real arithmetic: X + iY ↦ [[X, −Y], [Y, X]] has the
/// singular values of X + iY, each twice, so its smallest one is the complex matrix's (no complex SVD).
pub(crate) fn pbh_smallest(a: &DMatrix<f64>, b: &DMatrix<f64>, lambda: Complex<f64>) -> f64 {
    let n = a.nrows();
    let m_cols = n + b.ncols();
    let mut m = DMatrix::<f64>::zeros(2 * n, 2 * m_cols);
    for i in 0..n {
        for j in 0..n {
            let x = a[(i, j)] - if i == j { lambda.re } else { 0.0 };
            m[(i, j)] = x;
            m[(n + i, m_cols + j)] = x;
        }
        // Y = [−Im λ·I, 0]
        m[(i, m_cols + i)] = lambda.im;
        m[(n + i, i)] = -lambda.im;
        for j in 0..b.ncols() {
            m[(i, n + j)] = b[(i, j)];
            m[(n + i, m_cols + n + j)] = b[(i, j)];
        }
    }
    m.singular_values()
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min)
}

/// The residual AᵀP + PA − PGP + Q and the size of its terms.
fn residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> (DMatrix<f64>, f64) {
    with_order!(a.nrows(), residual_in(a, g, q, p))
}

fn residual_in<O: dense::Order>(
    order: O,
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> (DMatrix<f64>, f64) {
    let n = order.get();
    let mut work = vec![0.0; 4 * n * n];
    let [atp, pa, pgp] = residual_terms(order, a.as_slice(), g.as_slice(), p.as_slice(), &mut work);
    let q = q.as_slice();
    let scale = dense::norm1(order, atp)
        + dense::norm1(order, pa)
        + dense::norm1(order, pgp)
        + dense::norm1(order, q);
    let at = |k: usize| ((atp[k] + pa[k]) - pgp[k]) + q[k];
    let r = DMatrix::from_fn(n, n, |i, j| (at(i + j * n) + at(j + i * n)) * 0.5);
    (r, scale)
}

/// The products AᵀP, PA and P(GP) of the column-major n×n `a`, `g`, `p`, in `work` (4n²: they and
/// GP): the terms of the residual, and, of |A|, |G|, |P|, those of its size in the backward error.
fn residual_terms<'w, O: dense::Order>(
    order: O,
    a: &[f64],
    g: &[f64],
    p: &[f64],
    work: &'w mut [f64],
) -> [&'w [f64]; 3] {
    let nn = order.get() * order.get();
    let (atp, rest) = work.split_at_mut(nn);
    let (pa, rest) = rest.split_at_mut(nn);
    let (gp, pgp) = rest.split_at_mut(nn);
    dense::mul_tn(order, a, p, atp);
    dense::mul(order, p, a, pa);
    dense::mul(order, g, p, gp);
    dense::mul(order, p, gp, pgp);
    [atp, pa, pgp]
}

/// The backward error η of P (see the module docs): ‖R(P)‖₁ over the size of what rounding makes of
/// the terms of R(P), given the residual `r` = R(P).
fn backward_error(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> f64 {
    with_order!(a.nrows(), backward_error_in(a, g, q, p, r))
}

fn backward_error_in<O: dense::Order>(
    order: O,
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> f64 {
    let nn = order.get() * order.get();
    let abs = |m: &DMatrix<f64>| m.iter().map(|v| v.abs()).collect::<Vec<f64>>();
    let (a_abs, g_abs, p_abs) = (abs(a), abs(g), abs(p));
    let mut work = vec![0.0; 4 * nn];
    let [atp, pa, pgp] = residual_terms(order, &a_abs, &g_abs, &p_abs, &mut work);
    let size = dense::norm1(order, atp)
        + dense::norm1(order, pa)
        + (dense::norm1(order, pgp) + dense::norm1(order, q.as_slice()));
    dense::norm1(order, r.as_slice()) / size.max(f64::MIN_POSITIVE)
}

/// A candidate P and what it took.
struct Attempt {
    p: DMatrix<f64>,
    sign_iterations: usize,
    newton_steps: usize,
    /// [`residual`] of `p`, when the attempt computed it.
    residual: Option<(DMatrix<f64>, f64)>,
}

/// Attempt 1: the sign function and up to 30 refinement steps on the problem as given, stopping at the
/// first step that does not lower the relative residual.
fn unscaled(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r_inv_bt: &DMatrix<f64>,
) -> Result<Attempt> {
    let n = a.nrows();
    let (w, sign_iterations) = sign_function(&hamiltonian(a, g, q), false)?;
    let mut p = p_from_sign(&w, n)?;
    let mut newton_steps = 0;
    let (mut res, mut scale) = residual(a, g, q, &p);
    let mut rel = norm1(&res) / scale.max(f64::MIN_POSITIVE);
    for _ in 0..30 {
        if rel <= 1e-15 {
            break;
        }
        let k = r_inv_bt * &p;
        let f = a - b * &k;
        let Some(dp) = with_order!(n, dense::lyapunov_symmetric(f.as_slice(), res.as_slice()))
        else {
            break;
        };
        let dp = DMatrix::from_vec(n, n, dp);
        let candidate = &p + &dp;
        let (cres, cscale) = residual(a, g, q, &candidate);
        let crel = norm1(&cres) / cscale.max(f64::MIN_POSITIVE);
        // Stop when a step no longer improves (a NaN residual counts as no improvement).
        if crel.is_nan() || crel >= rel {
            break;
        }
        newton_steps += 1;
        p = candidate;
        res = cres;
        scale = cscale;
        rel = crel;
    }
    Ok(Attempt {
        p,
        sign_iterations,
        newton_steps,
        residual: Some((res, scale)),
    })
}

/// Most Newton–Kleinman steps of attempts 2 to 4.
const MAX_NEWTON: usize = 60;

/// The problem after the exact scaling of attempts 2 to 4: Â = D⁻¹AD, Ĝ = D⁻¹GD⁻¹/α, Q̂ = αDQD, with D a
/// diagonal of powers of 2 and α a power of 2, so that P = D⁻¹P̂D⁻¹/α is recovered without rounding.
struct Scaled {
    a: DMatrix<f64>,
    g: DMatrix<f64>,
    q: DMatrix<f64>,
    d: DVector<f64>,
    alpha: f64,
}

/// The largest power of 2 at or below x (x > 0 finite), from its exponent bits (no transcendental
/// function, so the same on every platform).
fn power_of_two_below(x: f64) -> f64 {
    let exponent = (x.to_bits() >> 52) & 0x7ff;
    f64::from_bits(exponent.clamp(1, 0x7fe) << 52)
}

impl Scaled {
    fn new(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Scaled {
        let n = a.nrows();
        let mut ab = a.clone();
        let d = if n > 1 && a.iter().all(|v| v.abs() <= MAX_ENTRY) {
            crate::numeric::schur::balance(&mut ab)
        } else {
            DVector::from_element(n, 1.0)
        };
        let gb = DMatrix::from_fn(n, n, |i, j| g[(i, j)] / d[i] / d[j]);
        let qb = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * d[i] * d[j]);
        let (gn, qn) = (norm1(&gb), norm1(&qb));
        let alpha = if gn > 0.0 && qn > 0.0 && (gn / qn).is_finite() && gn / qn > 0.0 {
            power_of_two_below((gn / qn).sqrt())
        } else {
            1.0
        };
        Scaled {
            a: ab,
            g: gb / alpha,
            q: qb * alpha,
            d,
            alpha,
        }
    }

    /// P of the original problem from P̂.
    fn unscale(&self, p: &DMatrix<f64>) -> DMatrix<f64> {
        let n = p.nrows();
        DMatrix::from_fn(n, n, |i, j| p[(i, j)] / self.d[i] / self.d[j] / self.alpha)
    }
}

/// a + b exactly, as the rounded sum and its error (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// a·b exactly, as the rounded product and its error (Dekker's TwoProduct by splitting, no fused
/// multiply-add, so the same on every platform). For |a|, |b| below 1e290.
fn two_product(a: f64, b: f64) -> (f64, f64) {
    fn split(x: f64) -> (f64, f64) {
        let c = 134_217_729.0 * x; // 2^27 + 1
        let hi = c - (c - x);
        (hi, x - hi)
    }
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// A sum of products carried in twice the working precision (a double-double accumulator).
#[derive(Clone, Copy, Default)]
struct Accurate(f64, f64);

impl Accurate {
    fn add_product(&mut self, a: f64, b: f64) {
        let (p, pe) = two_product(a, b);
        let (s, se) = two_sum(self.0, p);
        self.0 = s;
        self.1 += pe + se;
    }
    fn value(self) -> f64 {
        self.0 + self.1
    }
}

/// R(P) = AᵀP + PA − PGP + Q with every entry summed in twice the working precision (GP too), then
/// rounded once, and symmetrised: the residual that iterative refinement needs, accurate where the
/// terms cancel far below their size (the plain [`residual`] has an error of ε times the terms).
fn accurate_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> DMatrix<f64> {
    let n = a.nrows();
    let mut gp = vec![Accurate::default(); n * n];
    for j in 0..n {
        for k in 0..n {
            for l in 0..n {
                gp[k + n * j].add_product(g[(k, l)], p[(l, j)]);
            }
        }
    }
    let r = DMatrix::from_fn(n, n, |i, j| {
        let mut acc = Accurate(q[(i, j)], 0.0);
        for k in 0..n {
            acc.add_product(a[(k, i)], p[(k, j)]);
            acc.add_product(p[(i, k)], a[(k, j)]);
            let t = gp[k + n * j];
            acc.add_product(-p[(i, k)], t.0);
            acc.add_product(-p[(i, k)], t.1);
        }
        acc.value()
    });
    (&r + r.transpose()) * 0.5
}

/// Newton–Kleinman in correction form on the scaled problem from a stabilising `p`, as iterative
/// refinement: P ← P + ΔP with FᵀΔP + ΔP F + R(P) = 0, F = Â − ĜP, by Bartels–Stewart, R(P) from
/// [`accurate_residual`]. Each step is a Newton step (from a stabilising start every iterate is
/// stabilising and the convergence is quadratic in the end) and, near the solution, a refinement step
/// whose error shrinks by about ε times the condition of the Lyapunov operator, so P converges to
/// working precision even where the terms of R(P) cancel. Stops when ΔP is below ε‖P‖, after
/// [`MAX_NEWTON`] steps, or, once ΔP is below √ε‖P‖ (where rounding, not the Newton error, decides),
/// after three steps without a new smallest ‖R(P)‖; returns the P with the smallest.
fn refine(s: &Scaled, mut p: DMatrix<f64>) -> Result<(DMatrix<f64>, usize)> {
    if let Some(bad) = eigenvalues(&(&s.a - &s.g * &p))?
        .into_iter()
        .find(|l| l.re >= 0.0)
    {
        return Err(Error::NoStabilisingSolution {
            reason: format!(
                "the refinement would start from a gain that leaves a pole at {:.6} {:+.6}j",
                bad.re, bad.im
            ),
        });
    }
    let mut res = accurate_residual(&s.a, &s.g, &s.q, &p);
    let mut best = (norm1(&res), p.clone());
    let (mut steps, mut stalled) = (0, 0);
    while steps < MAX_NEWTON && best.0 > 0.0 {
        let f = &s.a - &s.g * &p;
        let Ok(dp) = RealSchur::new(&f.transpose()).and_then(|t| lyapunov_schur(&t, &res)) else {
            break;
        };
        let step = norm1(&dp);
        let candidate = &p + dp;
        if !all_finite(&candidate) {
            break;
        }
        steps += 1;
        p = candidate;
        res = accurate_residual(&s.a, &s.g, &s.q, &p);
        let size = norm1(&res);
        if size.is_nan() || step <= f64::EPSILON * norm1(&p) {
            if size < best.0 {
                best = (size, p.clone());
            }
            break;
        }
        if size < best.0 {
            best = (size, p.clone());
            stalled = 0;
        } else if step <= f64::EPSILON.sqrt() * norm1(&p) {
            stalled += 1;
            if stalled >= 3 {
                break;
            }
        }
    }
    Ok((best.1, steps))
}

/// Attempt 2: [`refine`] from the P of attempt 1 (when it gave one that is finite but not accepted).
fn refine_first(s: &Scaled, p: &DMatrix<f64>) -> Result<Attempt> {
    let n = p.nrows();
    let pb = DMatrix::from_fn(n, n, |i, j| p[(i, j)] * s.d[i] * s.d[j] * s.alpha);
    let (p, newton_steps) = refine(s, pb)?;
    Ok(Attempt {
        p: s.unscale(&p),
        sign_iterations: 0,
        newton_steps,
        residual: None,
    })
}

/// Attempt 3: the sign function of the scaled Hamiltonian, then [`refine`].
fn scaled_from_sign(s: &Scaled) -> Result<Attempt> {
    let n = s.a.nrows();
    let (w, sign_iterations) = sign_function(&hamiltonian(&s.a, &s.g, &s.q), true)?;
    let (p, newton_steps) = refine(s, p_from_sign(&w, n)?)?;
    Ok(Attempt {
        p: s.unscale(&p),
        sign_iterations,
        newton_steps,
        residual: None,
    })
}

/// Attempt 4: for an asymptotically stable A, [`refine`] from P = 0 (every Newton–Kleinman iterate from
/// the stabilising K = 0 is stabilising in exact arithmetic).
fn scaled_from_zero(s: &Scaled) -> Result<Attempt> {
    let n = s.a.nrows();
    let rightmost = eigenvalues(&s.a)?
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if rightmost.is_nan() || rightmost >= -AXIS_TOL * norm1(&s.a) {
        return Err(Error::NoStabilisingSolution {
            reason: "the Hamiltonian has eigenvalues on or near the imaginary axis".into(),
        });
    }
    let (p, newton_steps) = refine(s, DMatrix::zeros(n, n))?;
    Ok(Attempt {
        p: s.unscale(&p),
        sign_iterations: 0,
        newton_steps,
        residual: None,
    })
}

/// An attempt's P checked against the acceptance test of the module docs; with `legacy` (attempt 1),
/// against the relative residual too, as before the backward error was introduced (η ≤ the relative
/// residual, so every problem solved then is solved here to the same bits, and one that fails goes on
/// to attempt 2, whose refinement is more accurate).
fn accept(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    gain: &Gain,
    attempt: Attempt,
    legacy: bool,
) -> Result<CareSolution> {
    let Attempt {
        p,
        sign_iterations,
        newton_steps,
        residual: computed,
    } = attempt;
    let (res, scale) = computed.unwrap_or_else(|| residual(a, g, q, &p));
    let rel = norm1(&res) / scale.max(f64::MIN_POSITIVE);
    let eta = backward_error(a, g, q, &p, &res);
    let measure = if legacy { rel.max(eta) } else { eta };
    // A subnormal entry is rounding noise of a zero solution (the Newton steps of Q = 0 shrink P
    // towards 0 until it underflows), where neither measure means anything: rejected, so that a later
    // attempt gives the exact P = 0.
    if !all_finite(&p)
        || p.iter().any(|v| v.is_subnormal())
        || measure.is_nan()
        || measure > ACCEPT_RESIDUAL
    {
        return Err(Error::NotConverged {
            what: "Riccati solver".into(),
            iterations: sign_iterations + newton_steps,
            residual: measure,
        });
    }
    let (k, closed) = match gain {
        Gain::Plain { r_inv_bt } => {
            let k = *r_inv_bt * &p;
            let closed = a - b * &k;
            (k, closed)
        }
        Gain::Cross(c) => {
            let k = c.r_chol.solve(&(b.transpose() * &p + c.n.transpose()));
            let closed = c.a - b * &k;
            (k, closed)
        }
    };
    let closed_loop_eigenvalues = eigenvalues(&closed)?;
    if let Some(bad) = closed_loop_eigenvalues.iter().find(|l| l.re >= 0.0) {
        return Err(Error::NoStabilisingSolution {
            reason: format!(
                "the computed gain leaves a closed-loop pole at {:.6} {:+.6}j",
                bad.re, bad.im
            ),
        });
    }
    Ok(CareSolution {
        relative_residual: rel,
        backward_error: eta,
        p,
        k,
        sign_iterations,
        newton_steps,
        closed_loop_eigenvalues,
    })
}

/// An eigenvalue of A on the imaginary axis (|Re λ| ≤ `AXIS_TOL`·‖A‖₁, A balanced) that Q does not see,
/// by the PBH test on [A − λI; Q] (Q scaled to ‖A‖₁): such a mode makes a stabilising solution
/// impossible (the pair (Q, A) is not detectable), whatever the numerics.
fn unweighted_axis_mode(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<Option<Complex<f64>>> {
    let n = a.nrows();
    let s = Scaled::new(a, &DMatrix::zeros(n, n), q);
    let (at, mut qs) = (s.a.transpose(), s.q.clone());
    let (a_norm, q_norm) = (norm1(&s.a), norm1(&qs));
    if a_norm > 0.0 && q_norm > 0.0 && (a_norm / q_norm).is_finite() {
        qs *= a_norm / q_norm;
    }
    let scale = a_norm.max(norm1(&qs)).max(f64::MIN_POSITIVE);
    for lambda in eigenvalues(&s.a)? {
        // [A − λI; Q] has the singular values of its transpose [Aᵀ − λI, Q].
        if lambda.re.abs() <= AXIS_TOL * scale && pbh_smallest(&at, &qs, lambda) <= PBH_TOL * scale
        {
            return Ok(Some(lambda));
        }
    }
    Ok(None)
}

/// Solves the CARE for the stabilising solution. Q must be symmetric positive semi-definite and R
/// symmetric positive definite (checked by the caller for the diagonal weights of a [`crate::Scenario`]).
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution> {
    care_of_stabilisable(a, b, q, r, true, None)
}

/// The cross term of [`care_cross`], for the acceptance test: its original A and N and the Cholesky
/// factor of R, from which the gain is K = R⁻¹(BᵀP + Nᵀ) and the closed loop A − BK.
struct Cross<'a> {
    a: &'a DMatrix<f64>,
    n: &'a DMatrix<f64>,
    r_chol: &'a nalgebra::linalg::Cholesky<f64, nalgebra::Dyn>,
}

/// The gain the acceptance test forms from P, and so the closed loop A − BK it checks.
enum Gain<'a> {
    /// K = R⁻¹BᵀP on the problem's own A.
    Plain { r_inv_bt: &'a DMatrix<f64> },
    /// The cross term's K = R⁻¹(BᵀP + Nᵀ) on its original A.
    Cross(&'a Cross<'a>),
}

/// [`care`], with (A, B)'s stabilisability checked first when `check` says so: [`care_cross`] checks
/// it on its own A (feedback, Ã = A − B R⁻¹Nᵀ, moves no uncontrollable mode), which stays the same
/// across designs that change only the weights, so the check's memo answers it. With `cross`, the
/// gain and the closed loop that the acceptance test checks are those of the cross term's equation.
fn care_of_stabilisable(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    check: bool,
    cross: Option<&Cross>,
) -> Result<CareSolution> {
    for m in [a, b, q, r] {
        if !all_finite(m) {
            return Err(Error::Numerical {
                what: "Riccati equation".into(),
                reason: "non-finite entries in A, B, Q or R".into(),
            });
        }
    }
    let r_chol = r.clone().cholesky().ok_or_else(|| Error::NotPositive {
        field: "lqr.r".into(),
        value: r[(0, 0)],
    })?;
    if check {
        check_stabilisable_cached(a, b)?;
    }
    let r_inv_bt = r_chol.solve(&b.transpose());
    let g = b * &r_inv_bt;

    let gain = match cross {
        Some(c) => Gain::Cross(c),
        None => Gain::Plain {
            r_inv_bt: &r_inv_bt,
        },
    };
    let check = |t: Attempt, legacy: bool| accept(a, b, &g, q, &gain, t, legacy);
    let first = unscaled(a, b, &g, q, &r_inv_bt);
    let first_p = first.as_ref().ok().map(|t| t.p.clone());
    let first_error = match first.and_then(|t| check(t, true)) {
        Ok(sol) => return Ok(sol),
        Err(e) => e,
    };
    let scaled = Scaled::new(a, &g, q);
    let mut errors = vec![first_error];
    if let Some(p) = first_p.filter(all_finite) {
        match refine_first(&scaled, &p).and_then(|t| check(t, false)) {
            Ok(sol) => return Ok(sol),
            Err(e) => errors.push(e),
        }
    }
    for attempt in [scaled_from_sign, scaled_from_zero] {
        match attempt(&scaled).and_then(|t| check(t, false)) {
            Ok(sol) => return Ok(sol),
            Err(e) => errors.push(e),
        }
    }
    // Every attempt failed. A mode that no gain can stabilise at a finite cost is the reason if there
    // is one; otherwise the attempt that came closest (smallest backward error), or the first error.
    if let Some(mode) = unweighted_axis_mode(a, q)? {
        return Err(Error::NoStabilisingSolution {
            reason: format!(
                "the open-loop mode at {:.6} {:+.6}j is on the imaginary axis and Q gives it no \
                 weight, so no gain that minimises the cost makes the loop asymptotically stable",
                mode.re, mode.im
            ),
        });
    }
    let closest = errors
        .iter()
        .filter_map(|e| match e {
            Error::NotConverged { residual, .. } if residual.is_finite() => Some((*residual, e)),
            _ => None,
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map(|(_, e)| e.clone());
    Err(closest.unwrap_or_else(|| errors.swap_remove(0)))
}

/// Solves the CARE with a cross term, for the cost ∫ xᵀQx + 2xᵀN u + uᵀR u dt:
/// AᵀP + PA − (PB + N)R⁻¹(BᵀP + Nᵀ) + Q = 0, K = R⁻¹(BᵀP + Nᵀ). It is reduced to [`care`] on
/// Ã = A − BR⁻¹Nᵀ, Q̃ = Q − NR⁻¹Nᵀ (which must be positive semi-definite: the cost must be a
/// non-negative form in (x, u)); the residual reported is that of the equation with the cross term.
pub fn care_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<CareSolution> {
    if !all_finite(n) {
        return Err(Error::Numerical {
            what: "Riccati equation".into(),
            reason: "non-finite entries in the cross term N".into(),
        });
    }
    let r_chol = r.clone().cholesky().ok_or_else(|| Error::NotPositive {
        field: "lqr.r".into(),
        value: r[(0, 0)],
    })?;
    let r_inv_nt = r_chol.solve(&n.transpose());
    let a_t = a - b * &r_inv_nt;
    let q_t = q - n * &r_inv_nt;
    let q_t = (&q_t + q_t.transpose()) * 0.5;
    // (A, B) rather than (Ã, B), after the checks `care` makes first (so the errors come in its order).
    if [a, b, &a_t, &q_t, r].into_iter().all(all_finite) {
        check_stabilisable_cached(a, b)?;
    }
    // The acceptance test checks A − BK for K = R⁻¹(BᵀP + Nᵀ), the loop the gain makes (in exact
    // arithmetic the same as Ã − B R⁻¹BᵀP), and its eigenvalues are the ones reported.
    let cross = Cross {
        a,
        n,
        r_chol: &r_chol,
    };
    let mut sol = care_of_stabilisable(&a_t, b, &q_t, r, false, Some(&cross))?;
    // The residual of the original equation, relative to the size of its terms.
    let pb_n = &sol.p * b + n;
    let atp = a.transpose() * &sol.p;
    let pa = &sol.p * a;
    let cross = &pb_n * r_chol.solve(&pb_n.transpose());
    let res = &atp + &pa - &cross + q;
    let scale = norm1(&atp) + norm1(&pa) + norm1(&cross) + norm1(q);
    sol.relative_residual = norm1(&res) / scale.max(f64::MIN_POSITIVE);
    Ok(sol)
}

mod dense;
mod sign;
#[cfg(test)]
mod tests;
