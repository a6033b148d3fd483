//! Random-road figures, exact and instant: the stationary statistics of each suspension on an ISO 8608
//! road, from one Lyapunov equation instead of a long simulation.
//!
//! **The road** of class `road.class` at `road.speed_kmh` (whatever `road.kind` the time charts use) is
//! filtered white noise, zr' = −ωc·zr + w, with ωc = 2π·n_c·v (n_c = 0.011 cycles/m, v in m/s) and w
//! white with two-sided intensity W = 2π²·Gd(n0)·n0²·v (n0 = 0.1 cycles/m). Its two-sided PSD in ω is
//! W/(ω² + ωc²); in spatial frequency (one-sided, m³) that is 2v·W/(ω² + ωc²), which equals
//! Gd(n) = Gd(n0)·(n0/n)² for n ≫ n_c.
//!
//! **The system** is the closed loop (z' = A z + b_rate·zr' + b_disp·zr) with the road filter, p = [z; zr]:
//!
//! ```text
//! p' = Fp p + gp w,   Fp = [[A, b_disp − ωc·b_rate], [0, −ωc]],   gp = [b_rate; 1]
//! ```
//!
//! followed by the ISO 2631-1 Wk filter of [`crate::core::comfort`] on the body acceleration a = Ca p
//! (state xw, xw' = Aw xw + bw a, aw = cw xw + dw a). The covariance is found block by block, since the
//! cascade is block-triangular (Bartels–Stewart, [`crate::numeric::sylvester`]), on the loop's balanced
//! real Schur form (which Fp, block-triangular too, borders) and only as the forms the figures need:
//!
//! ```text
//! Fp Xpp + Xpp Fpᵀ + W gp gpᵀ = 0
//! Aw Xwp + Xwp Fpᵀ + bw Ca Xpp = 0
//! Aw Xww + Xww Awᵀ + bw vᵀ + v bwᵀ = 0,   v = Xwp Caᵀ
//! ```
//!
//! **The figures** ([`RoadFigures`]): aw, the RMS of the Wk-weighted body acceleration (m/s²); the RMS
//! suspension travel (m); the RMS of the tyre spring force kus·x3 over the static load (ms + mus)·g
//! (tyre damping is left out: white road velocity through it has no finite RMS); the RMS actuator
//! force (N); and the LQR's cost E[xᵀQx + R·Fa²] over the plant states (or the output weighting's
//! cost, see [`CostWeights`]). A loop that is not asymptotically stable has no stationary figures: it
//! gets [`Error::NotStable`], never a NaN.

use std::sync::OnceLock;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::core::closed_loop;
use crate::core::closed_loop::ClosedLoop;
use crate::core::comfort::{wk_state_space, G};
use crate::core::lqr::LqrDesign;
use crate::core::road::ISO8608_N0;
use crate::core::scenario::{LqrConfig, Road, Scenario, Vehicle, Weighting};
use crate::core::Output;
use crate::core::Suspension;
use crate::error::{Error, Result};
use crate::numeric::eigen::{balanced_schur, eigenvalues};
use crate::numeric::sylvester::{lyapunov_in_basis, lyapunov_schur, rank_one_forms, RealSchur};

/// The road filter's corner, cycles/m.
pub const N_C: f64 = 0.011;

/// The filtered-white-noise road of a [`Road`]'s class and speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoadModel {
    /// ωc = 2π·n_c·v, rad/s.
    pub omega_c: f64,
    /// W = 2π²·Gd(n0)·n0²·v, two-sided intensity of w, m²/s.
    pub intensity: f64,
}

impl RoadModel {
    /// The model of `road`'s class at its speed.
    pub fn of(road: &Road) -> RoadModel {
        let v = road.speed_kmh / 3.6;
        RoadModel {
            omega_c: 2.0 * std::f64::consts::PI * N_C * v,
            intensity: 2.0
                * std::f64::consts::PI.powi(2)
                * road.class.gd_n0()
                * ISO8608_N0
                * ISO8608_N0
                * v,
        }
    }
}

/// The weights of a quadratic cost J = E[Σ state_i·x_i² + Σ output_o·y_o²] over the plant states
/// x1…x4 and the closed loop's outputs (indexed by [`Output::index`]). State weighting (the paper's):
/// state = q, output[force] = R. Output weighting (Bryson's rule): output = 1/limit² for body
/// acceleration, travel, tyre deflection and force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostWeights {
    pub state: [f64; 4],
    pub output: [f64; 5],
}

impl CostWeights {
    /// The cost of a scenario's LQR weighting (state or output).
    pub fn of(cfg: &LqrConfig) -> CostWeights {
        match cfg.weighting {
            Weighting::State => {
                let q = std::array::from_fn(|i| cfg.q.get(i).copied().unwrap_or(0.0));
                CostWeights::state(q, cfg.r)
            }
            Weighting::Output => {
                let l = &cfg.limits;
                let mut output = [0.0; 5];
                output[Output::BodyAccel.index()] = 1.0 / (l.body_accel * l.body_accel);
                output[Output::Travel.index()] = 1.0 / (l.travel * l.travel);
                output[Output::TyreDefl.index()] = 1.0 / (l.tyre_defl * l.tyre_defl);
                output[Output::Force.index()] = 1.0 / (l.force * l.force);
                CostWeights {
                    state: [0.0; 4],
                    output,
                }
            }
        }
    }

    /// The paper's state weighting: E[xᵀ diag(q) x + r·Fa²].
    pub fn state(q: [f64; 4], r: f64) -> CostWeights {
        let mut output = [0.0; 5];
        output[Output::Force.index()] = r;
        CostWeights { state: q, output }
    }
}

/// The stationary random-road figures of one suspension (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoadFigures {
    /// RMS of the Wk-weighted body acceleration, m/s².
    pub aw: f64,
    /// RMS suspension travel, m.
    pub travel: f64,
    /// RMS tyre spring force kus·x3 over the static wheel load (ms + mus)·g.
    pub tyre_load: f64,
    /// RMS actuator force, N.
    pub force: f64,
    /// The cost E[...] of the [`CostWeights`].
    pub lqr_cost: f64,
}

/// The Wk filter (A, b, c, d) and the real Schur form of its A, computed once.
///
/// With it the Wk term costs no Lyapunov solve per design: the weighted variance cᵀX_ww c, where
/// A_w X_ww + X_ww A_wᵀ + M = 0 and M = b vᵀ + v bᵀ, equals tr(M Y) = 2 (Y b)·v for the adjoint
/// (observability) Gramian Y of the filter, A_wᵀ Y + Y A_w + c cᵀ = 0, which is the filter's own.
///
/// The cross term's Sylvester solve needs only two bilinear forms of its solution
/// ([`rank_one_forms`]), so b, c and Y·b are kept in the Schur basis of A_w.
struct Wk {
    d: f64,
    schur: RealSchur,
    /// Uᵀb, Uᵀc and Uᵀ(Y·b): U the Schur vectors of A_w, Y the adjoint Gramian above.
    ub: DVector<f64>,
    uc: DVector<f64>,
    uyb: DVector<f64>,
}

fn wk() -> Result<&'static Wk> {
    static WK: OnceLock<std::result::Result<Wk, Error>> = OnceLock::new();
    WK.get_or_init(|| {
        let (a, b, c, d) = wk_state_space();
        let y = lyapunov_schur(&RealSchur::new(&a.transpose())?, &(&c * c.transpose()))?;
        let schur = RealSchur::new(&a)?;
        Ok(Wk {
            ub: schur.u.tr_mul(&b),
            uc: schur.u.tr_mul(&c),
            uyb: schur.u.tr_mul(&(&y * &b)),
            d,
            schur,
        })
    })
    .as_ref()
    .map_err(Clone::clone)
}

/// Checks that every pole of `cl` has a negative real part, beyond rounding: a pole within
/// 1e-9 × the largest pole modulus (at least 1) of the axis counts as on it, as in
/// [`crate::core::poles::analyse`] (a structurally marginal loop, such as integrators on both PID
/// loops, has an exact eigenvalue at 0 that rounding puts on either side).
pub fn check_stable(cl: &ClosedLoop, what: &str) -> Result<()> {
    let poles = eigenvalues(&cl.a)?;
    let scale = poles.iter().map(|p| p.norm()).fold(1.0, f64::max);
    match poles.iter().max_by(|a, b| a.re.total_cmp(&b.re)) {
        Some(p) if p.re >= -1e-9 * scale => Err(Error::NotStable {
            what: what.to_string(),
            re: p.re,
            im: p.im.abs(),
        }),
        _ => Ok(()),
    }
}

/// The stationary covariance of p = [z; zr] and the figures of one closed loop. `plant` is the vehicle
/// the loop was built on (its masses and tyre stiffness give the static load and the tyre force).
pub fn figures(
    cl: &ClosedLoop,
    plant: &Vehicle,
    road: &RoadModel,
    cost: &CostWeights,
    what: &str,
) -> Result<RoadFigures> {
    figures_with_noise(cl, plant, road, cost, what, None)
}

/// [`figures`] with a second white noise driving the loop: `noise = (Gv, V)` adds Gv V Gvᵀ to the
/// intensity of the loop's states (the sensor noise of an LQG through its Kalman gain, with Gv over the
/// closed loop's states and V its two-sided intensity).
pub fn figures_with_noise(
    cl: &ClosedLoop,
    plant: &Vehicle,
    road: &RoadModel,
    cost: &CostWeights,
    what: &str,
    noise: Option<&(DMatrix<f64>, DMatrix<f64>)>,
) -> Result<RoadFigures> {
    let road_ok = road.omega_c > 0.0 && road.omega_c.is_finite() && road.intensity.is_finite();
    if !road_ok {
        check_stable(cl, what)?;
        return Err(Error::NotPositive {
            field: "road.speed_kmh".into(),
            value: road.omega_c,
        });
    }
    let n = cl.order();
    let np = n + 1;
    // The loop's balanced real Schur form D⁻¹AD = U T Uᵀ (D a diagonal of powers of 2). When the
    // figures follow the design of this very loop (a trade-off map's point, Tune PID's LQR), the
    // design's acceptance test has just found it and `balanced_schur` remembers it; otherwise (another
    // loop's eigenvalues came between, or the plant is not the vehicle designed on) it is computed.
    let balanced = match balanced_schur(&cl.a) {
        Ok(b) => b,
        Err(e) => {
            check_stable(cl, what)?;
            return Err(e);
        }
    };
    // In the coordinates p = S p_b, S = diag(D, 1), Fp_b = S⁻¹ Fp S = [[D⁻¹AD, D⁻¹f], [0, −ωc]]
    // (f = b_disp − ωc·b_rate) is block upper triangular, so its real Schur form is the loop's,
    // bordered ([`RealSchur::bordered`]): no Schur form of Fp is computed. Then Xpp = S X_b S, and a
    // form rᵀ Xpp s is (S r)ᵀ X_b (S s). S scales by powers of 2 only, without rounding.
    let sd = DVector::from_fn(np, |i, _| if i < n { balanced.d[i] } else { 1.0 });
    let f = DVector::from_fn(n, |i, _| {
        (cl.b_disp[i] - road.omega_c * cl.b_rate[i]) / sd[i]
    });
    let fp_schur =
        RealSchur::from_parts(balanced.u.clone(), balanced.t.clone()).bordered(&f, -road.omega_c);
    // The poles of the loop are those of Fp but −ωc, as its Schur form shows them. Only a loop whose
    // rightmost pole is near the axis by that reading is tested by `check_stable` (whose verdict and
    // message decide).
    let (rightmost, largest) = fp_schur.spectrum_extent();
    let clearly_stable = rightmost < -1e-6 * largest.max(1.0);
    if !clearly_stable {
        check_stable(cl, what)?;
    }
    // Everything below is a form of X_b = U Y Uᵀ, so it is evaluated in Fp_b's Schur basis:
    // rᵀ X_b s = (Uᵀr)ᵀ Y (Uᵀs), with Y from the intensity UᵀW_bU, of rank one without noise
    // (W g̃ g̃ᵀ, g̃ = Uᵀ S⁻¹ gp, gp = [b_rate; 1]).
    let u = &fp_schur.u;
    let gp = DVector::from_fn(np, |i, _| if i < n { cl.b_rate[i] / sd[i] } else { 1.0 });
    let g = u.tr_mul(&gp);
    let mut d = &g * g.transpose() * road.intensity;
    if let Some((gv, v)) = noise {
        if gv.nrows() != n || !v.is_square() || v.nrows() != gv.ncols() {
            return Err(Error::Numerical {
                what: format!("{what}: random-road figures"),
                reason: "the sensor noise's matrices do not fit the loop".into(),
            });
        }
        let extra = gv * v * gv.transpose();
        let extra = DMatrix::from_fn(np, np, |i, j| {
            if i < n && j < n {
                extra[(i, j)] / sd[i] / sd[j]
            } else {
                0.0
            }
        });
        d += u.transpose() * extra * u;
    }
    let y = lyapunov_in_basis(&fp_schur, &d)?;
    // The vectors of the forms, S-scaled, in columns: the output rows over p, [C_o, d_o], in the
    // columns of their `Output::index`, then the unit vectors of the plant's four states (for the
    // state cost); and Uᵀ and Y·Uᵀ of them.
    let mut r = DMatrix::<f64>::zeros(np, 9);
    for o in Output::ALL.map(Output::index) {
        for j in 0..n {
            r[(j, o)] = cl.c[(o, j)] * sd[j];
        }
        r[(n, o)] = cl.d_disp[o];
    }
    for i in 0..4 {
        r[(i, 5 + i)] = sd[i];
    }
    let rt = u.tr_mul(&r);
    let yrt = &y * &rt;
    let form = |k: usize| rt.column(k).dot(&yrt.column(k));
    let variances: [f64; 5] = std::array::from_fn(|o| form(o).max(0.0));
    let state_cost: f64 = (0..4).map(|i| cost.state[i] * form(5 + i)).sum();
    // The Wk filter on the body acceleration.
    let wk = wk()?;
    let accel = Output::BodyAccel.index();
    // v = X_wp·c_a, X_wp the filter/loop cross covariance: A_w X_wp + X_wp Fpᵀ + b (X_pp c_a)ᵀ = 0.
    // In the coordinates above Z = X_wp S⁻¹ solves it with Fp_b and S⁻¹ X_pp c_a = X_b (S c_a), and
    // v = Z (S c_a): in the Schur basis the two vectors are Y·(Uᵀ S c_a) and Uᵀ S c_a.
    let [ybv, cv] = rank_one_forms(
        &wk.schur,
        &fp_schur,
        &wk.ub,
        &yrt.column(accel).clone_owned(),
        [&wk.uyb, &wk.uc],
        &rt.column(accel).clone_owned(),
    )?;
    let aw2 = 2.0 * ybv + 2.0 * wk.d * cv + wk.d * wk.d * variances[accel];
    let output_cost: f64 = (0..5).map(|i| cost.output[i] * variances[i]).sum();
    let static_load = (plant.sprung_mass + plant.unsprung_mass) * G;
    let figures = RoadFigures {
        aw: aw2.max(0.0).sqrt(),
        travel: variances[Output::Travel.index()].sqrt(),
        tyre_load: plant.tyre_stiffness * variances[Output::TyreDefl.index()].sqrt() / static_load,
        force: variances[Output::Force.index()].sqrt(),
        lqr_cost: state_cost + output_cost,
    };
    let all = [
        figures.aw,
        figures.travel,
        figures.tyre_load,
        figures.force,
        figures.lqr_cost,
    ];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical {
            what: format!("{what}: random-road figures"),
            reason: "the covariance is not finite".into(),
        });
    }
    Ok(figures)
}

/// The figures of the three suspensions of `s` (in [`Suspension::ALL`] order), with the LQR gain of
/// `design`, on the random road of `s.road`'s class and speed, costed by `s.lqr`'s weighting.
pub fn assess(s: &Scenario, design: &LqrDesign) -> [Result<RoadFigures>; 3] {
    let road = RoadModel::of(&s.road);
    let cost = CostWeights::of(&s.lqr);
    let plant = s.plant_vehicle();
    Suspension::ALL.map(|w| {
        let cl = closed_loop::build(s, w, &design.k);
        figures(&cl, &plant, &road, &cost, w.key())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::closed_loop;

    #[test]
    fn the_sensor_noise_term_equals_that_of_the_unscaled_covariance() {
        // The LQR loop of the paper's case (its balancing is not the identity) with a second noise of
        // intensity V through Gv: the figures' increase in force² and in the cost against a plain
        // Lyapunov solve of Fp Xn + Xn Fpᵀ + S Gv V Gvᵀ Sᵀ = 0 on the unscaled Fp (the increase is
        // linear in the intensity, so the road's part cancels).
        let s = Scenario::default();
        let d = crate::core::lqr::design(&s.vehicle, &s.lqr).unwrap();
        let cl = closed_loop::build(&s, Suspension::Lqr, &d.k);
        assert!(balanced_schur(&cl.a).unwrap().d.iter().any(|&v| v != 1.0));
        let (road, cost, plant) = (
            RoadModel::of(&s.road),
            CostWeights::of(&s.lqr),
            s.plant_vehicle(),
        );
        let n = cl.order();
        let gv = DMatrix::from_fn(n, 2, |i, j| [0.3, -2.0, 0.05, 7.0][i] * (1.0 + j as f64));
        let v = DMatrix::from_row_slice(2, 2, &[2e-6, 1e-7, 1e-7, 5e-7]);
        let quiet = figures(&cl, &plant, &road, &cost, "lqr").unwrap();
        let noisy = figures_with_noise(
            &cl,
            &plant,
            &road,
            &cost,
            "lqr",
            Some(&(gv.clone(), v.clone())),
        )
        .unwrap();
        let xn = lyapunov_schur(
            &RealSchur::new(&cl.a).unwrap(),
            &(&gv * &v * gv.transpose()),
        )
        .unwrap();
        let force_row = cl.c.row(Output::Force.index()).transpose();
        let force2 = force_row.dot(&(&xn * &force_row));
        let got = noisy.force.powi(2) - quiet.force.powi(2);
        assert!((got - force2).abs() <= 1e-9 * force2, "{got} vs {force2}");
        let cost2: f64 = (0..4).map(|i| cost.state[i] * xn[(i, i)]).sum::<f64>()
            + cost.output[Output::Force.index()] * force2;
        let got = noisy.lqr_cost - quiet.lqr_cost;
        assert!((got - cost2).abs() <= 1e-9 * cost2, "{got} vs {cost2}");
        // Matrices that do not fit the loop: an error that says so, not a panic or a silent cut.
        for (gv, v) in [
            (DMatrix::zeros(n + 1, 2), v.clone()),
            (DMatrix::zeros(n - 1, 2), v.clone()),
            (gv.clone(), DMatrix::zeros(3, 3)),
            (gv.clone(), DMatrix::zeros(2, 3)),
        ] {
            let e =
                figures_with_noise(&cl, &plant, &road, &cost, "lqr", Some(&(gv, v))).unwrap_err();
            assert!(e.to_string().contains("noise"), "{e}");
        }
    }
}
