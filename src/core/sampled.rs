//! Exact simulation of a sampled (digital) controller, with the actuator's limit and lag.
//!
//! Between samples the plant, the road and the actuator are one linear system with two held inputs, the
//! road rate zr' (constant over each time step, as in [`crate::core::simulate`]) and the command u (held
//! by the zero-order hold): X = [x1..x4, (Fa if τ > 0), zr], X' = F X + G [zr'; u], discretised once at
//! `dt` by one matrix exponential. So the response is exact between samples for any stiffness; no
//! integrator is used.
//!
//! Every `steps_per_sample` steps (t_k = k·Ts) the controller reads m = [x, zr, Fa] (Fa: the force the
//! actuator applies just before the sample), computes u_raw = c·ξ + d·m, clips it to ±max_force and
//! holds it, from t_k, or with `controller.delay` from t_(k+1) (the command computed one sample
//! earlier applies until then; 0 before the first). Its state steps ξ_(k+1) = A ξ + B m + e·u with u
//! the command applied over the coming sample. Anti-windup: an integrator keeps its value when the
//! command is clipped and its increment would push the command further the way it is clipped
//! (c_i·Δξ_i·u_raw > 0).
//!
//! The figures of [`HardwareFigures`] are counted per time step of the trace.

use nalgebra::DMatrix;
use serde::Serialize;

use crate::core::comfort::G;
use crate::core::digital::{Law, M, M_FORCE, M_ROAD};
use crate::core::plant::Plant;
use crate::core::simulate::Trace;
use crate::core::Output;
use crate::error::Result;
use crate::numeric::discretise::discretise;

/// What a shaded span of a time chart marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Flag {
    /// |x1| beyond vehicle.max_travel.
    BeyondStroke,
    /// The tyre's contact force below 0.
    OffRoad,
}

/// A run of samples with a flag: from the time of its first sample to one step after its last.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Span {
    pub flag: Flag,
    pub from: f64,
    pub to: f64,
}

/// Collects the runs of flagged samples.
#[derive(Debug, Default)]
struct Spans {
    open: [Option<usize>; 2],
    spans: Vec<Span>,
}

impl Spans {
    const FLAGS: [Flag; 2] = [Flag::BeyondStroke, Flag::OffRoad];

    #[inline]
    fn mark(&mut self, k: usize, i: usize, on: bool, dt: f64) {
        match (self.open[i], on) {
            (None, true) => self.open[i] = Some(k),
            (Some(k0), false) => {
                self.spans.push(Span {
                    flag: Self::FLAGS[i],
                    from: k0 as f64 * dt,
                    to: k as f64 * dt,
                });
                self.open[i] = None;
            }
            _ => {}
        }
    }

    fn finish(mut self, len: usize, dt: f64) -> Vec<Span> {
        for i in 0..2 {
            self.mark(len, i, false, dt);
        }
        self.spans
    }
}

/// The hardware figures of one response, in seconds of the window.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct HardwareFigures {
    /// Time the command is clipped at ±max_force.
    pub at_limit: f64,
    /// Time with |x1| > vehicle.max_travel ("beyond the stroke").
    pub beyond_stroke: f64,
    /// Time the tyre's contact force (ms + mus)·g − kus·x3 − bus·x3' is negative ("off the road").
    /// (The issue writes kus·x3 + bus·x3' + (ms + mus)·g; with x3 = zus − zr a positive x3 stretches the
    /// tyre, so the force that holds the wheel on the road falls with it: the signs here.)
    pub off_road: f64,
    /// The runs of samples beyond the stroke and off the road (the time charts shade them).
    #[serde(skip)]
    pub spans: Vec<Span>,
}

/// What the figures need of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub max_travel: f64,
    pub tyre_stiffness: f64,
    pub tyre_damping: f64,
    /// (ms + mus)·g, N.
    pub static_load: f64,
}

impl Limits {
    /// The limits of the plant vehicle of `s`.
    pub fn of(s: &crate::core::scenario::Scenario) -> Limits {
        let v = s.plant_vehicle();
        Limits {
            max_travel: s.max_travel,
            tyre_stiffness: v.tyre_stiffness,
            tyre_damping: v.tyre_damping,
            static_load: (v.sprung_mass + v.unsprung_mass) * G,
        }
    }

    /// The contact force for tyre deflection x3 and its rate x3'.
    #[inline]
    pub fn contact(&self, x3: f64, x3_rate: f64) -> f64 {
        self.static_load - self.tyre_stiffness * x3 - self.tyre_damping * x3_rate
    }
}

/// A sampled loop, ready to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampled {
    /// Plant states with the road (5 or 6).
    np: usize,
    lag: bool,
    phi: Vec<f64>,
    gamma_rate: Vec<f64>,
    gamma_u: Vec<f64>,
    law: Law,
    steps_per_sample: usize,
    delay: bool,
    max_force: Option<f64>,
    accel_row: [f64; 4],
    accel_force: f64,
    dt: f64,
    limits: Limits,
}

impl Sampled {
    /// `law` is the discrete law at period `steps_per_sample·dt`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        plant: &Plant,
        tau: f64,
        law: Law,
        steps_per_sample: usize,
        delay: bool,
        max_force: Option<f64>,
        dt: f64,
        limits: Limits,
    ) -> Result<Sampled> {
        let lag = tau > 0.0;
        let nx = if lag { 5 } else { 4 };
        let np = nx + 1;
        let mut f = DMatrix::<f64>::zeros(np, np);
        let mut g = DMatrix::<f64>::zeros(np, 2);
        for i in 0..4 {
            for j in 0..4 {
                f[(i, j)] = plant.a[(i, j)];
            }
            g[(i, 0)] = plant.b_road[i];
            if lag {
                f[(i, 4)] = plant.b_force[i];
            } else {
                g[(i, 1)] = plant.b_force[i];
            }
        }
        if lag {
            f[(4, 4)] = -1.0 / tau;
            g[(4, 1)] = 1.0 / tau;
        }
        g[(nx, 0)] = 1.0;
        let (phi, gamma) = discretise(&f, &g, dt)?;
        let flat = |m: &DMatrix<f64>| -> Vec<f64> {
            (0..m.nrows())
                .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, j)])
                .collect()
        };
        Ok(Sampled {
            np,
            lag,
            phi: flat(&phi),
            gamma_rate: gamma.column(0).iter().cloned().collect(),
            gamma_u: gamma.column(1).iter().cloned().collect(),
            law,
            steps_per_sample: steps_per_sample.max(1),
            delay,
            max_force,
            accel_row: [
                plant.a[(1, 0)],
                plant.a[(1, 1)],
                plant.a[(1, 2)],
                plant.a[(1, 3)],
            ],
            accel_force: plant.b_force[1],
            dt,
            limits,
        })
    }

    /// The poles of the loop as it runs, unclipped: the eigenvalues z of its transition over one
    /// controller period T (plant and actuator over T, the law, the held command and, with the delay,
    /// the pending one), as s = ln(z)/T, and the spectral radius max |z|. A z at 0 (a state the next
    /// sample forgets, such as the pending command of a delay with no dynamics) has no s and is left
    /// out of the poles, not of the radius, and so is any |z| below 1e-10 (rounding of such a zero, or
    /// a mode that decays by 1e10 within one sample, s < −23/T).
    pub fn discrete_poles(&self) -> Result<(Vec<nalgebra::Complex<f64>>, f64)> {
        let nx = self.np - 1;
        let nc = self.law.order();
        let m = self.steps_per_sample;
        // Plant over T: Φ_T = Φ^M, Γ_T = Σ Φ^j Γ_u (the road state does not feed the plant).
        let phi = DMatrix::from_fn(nx, nx, |i, j| self.phi[i * self.np + j]);
        let gu = nalgebra::DVector::from_fn(nx, |i, _| self.gamma_u[i]);
        let mut phi_t = DMatrix::<f64>::identity(nx, nx);
        let mut gamma_t = nalgebra::DVector::<f64>::zeros(nx);
        for _ in 0..m {
            gamma_t = &phi * &gamma_t + &gu;
            phi_t = &phi * &phi_t;
        }
        // w = [X (nx), ξ (nc), h (held), p (pending, with the delay)].
        let delay = usize::from(self.delay);
        let n = nx + nc + 1 + delay;
        let (ih, ip) = (nx + nc, nx + nc + 1);
        // The measurement m over w, and u_raw = c·ξ + d·m over w.
        let mut mrows = DMatrix::<f64>::zeros(M, n);
        for j in 0..4 {
            mrows[(j, j)] = 1.0;
        }
        mrows[(M_FORCE, if self.lag { 4 } else { ih })] = 1.0;
        let mut raw = nalgebra::RowDVector::<f64>::zeros(n);
        for (j, d) in self.law.d.iter().enumerate() {
            raw += mrows.row(j) * *d;
        }
        for i in 0..nc {
            raw[nx + i] += self.law.c[i];
        }
        let applied = if self.delay {
            let mut r = nalgebra::RowDVector::<f64>::zeros(n);
            r[ip] = 1.0;
            r
        } else {
            raw.clone()
        };
        let mut l = DMatrix::<f64>::zeros(n, n);
        // X⁺ = Φ_T X + Γ_T·applied.
        for i in 0..nx {
            for j in 0..nx {
                l[(i, j)] = phi_t[(i, j)];
            }
            let row = l.row(i) + &applied * gamma_t[i];
            l.set_row(i, &row);
        }
        // ξ⁺ = A ξ + B m + e·applied.
        let bm = &self.law.b * &mrows;
        for i in 0..nc {
            let mut row = bm.row(i) + &applied * self.law.e[i];
            for j in 0..nc {
                row[nx + j] += self.law.a[(i, j)];
            }
            l.set_row(nx + i, &row);
        }
        l.set_row(ih, &applied);
        if self.delay {
            l.set_row(ip, &raw);
        }
        let z = crate::numeric::eigen::eigenvalues(&l)?;
        let radius = z.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let t = m as f64 * self.dt;
        let s = z
            .iter()
            .filter(|z| z.norm() > 1e-10)
            .map(|z| z.ln() / t)
            .collect();
        Ok((s, radius))
    }

    /// Simulates from rest over the road samples `zr` (one per time sample).
    pub fn run(&self, zr: &[f64]) -> (Trace, HardwareFigures) {
        let len = zr.len();
        let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; len]);
        let mut figures = HardwareFigures::default();
        if len == 0 {
            return (Trace { signals: out }, figures);
        }
        let np = self.np;
        let nr = np - 1;
        let nc = self.law.order();
        let mut x = vec![0.0; np];
        let mut next = vec![0.0; np];
        x[nr] = zr[0];
        let mut xi = vec![0.0; nc];
        let mut xi_next = vec![0.0; nc];
        let mut m = [0.0; M];
        let (mut held, mut held_sat) = (0.0, false);
        let (mut pending, mut pending_sat) = (0.0, false);
        let inv_dt = 1.0 / self.dt;
        let (mut at_limit, mut beyond, mut off) = (0usize, 0usize, 0usize);
        let mut v = 0.0;
        let mut spans = Spans::default();
        for k in 0..len {
            if k % self.steps_per_sample == 0 {
                let fa_now = if self.lag { x[4] } else { held };
                m[..4].copy_from_slice(&x[..4]);
                m[M_ROAD] = zr[k];
                m[M_FORCE] = fa_now;
                let mut raw: f64 = self.law.d.iter().zip(&m).map(|(d, m)| d * m).sum();
                raw += self.law.c.iter().zip(&xi).map(|(c, x)| c * x).sum::<f64>();
                let (u, sat) = match self.max_force {
                    Some(f) if raw > f => (f, true),
                    Some(f) if raw < -f => (-f, true),
                    _ => (raw, false),
                };
                let (applied, applied_sat) = if self.delay {
                    let was = (pending, pending_sat);
                    (pending, pending_sat) = (u, sat);
                    was
                } else {
                    (u, sat)
                };
                for (i, nx) in xi_next.iter_mut().enumerate() {
                    let mut s = self.law.e[i] * applied;
                    for (j, xj) in xi.iter().enumerate() {
                        s += self.law.a[(i, j)] * xj;
                    }
                    for (j, mj) in m.iter().enumerate() {
                        s += self.law.b[(i, j)] * mj;
                    }
                    *nx = s;
                }
                if sat {
                    for &i in &self.law.integrators {
                        if self.law.c[i] * (xi_next[i] - xi[i]) * raw > 0.0 {
                            xi_next[i] = xi[i];
                        }
                    }
                }
                std::mem::swap(&mut xi, &mut xi_next);
                (held, held_sat) = (applied, applied_sat);
            }
            let force = if self.lag { x[4] } else { held };
            let accel: f64 = self
                .accel_row
                .iter()
                .zip(&x[..4])
                .map(|(a, x)| a * x)
                .sum::<f64>()
                + self.accel_force * force;
            let sample = [x[0], accel, x[0] + x[2] + zr[k], x[2], force];
            for (o, value) in Output::ALL.iter().zip(sample) {
                out[o.index()][k] = value;
            }
            let v_before = v;
            if k + 1 < len {
                v = (zr[k + 1] - zr[k]) * inv_dt;
            }
            let is_beyond = x[0].abs() > self.limits.max_travel;
            let is_off = self
                .limits
                .contact(x[2], x[3] - road_rate_at(k, len, v_before, v))
                < 0.0;
            beyond += usize::from(is_beyond);
            off += usize::from(is_off);
            spans.mark(k, 0, is_beyond, self.dt);
            spans.mark(k, 1, is_off, self.dt);
            if k + 1 == len {
                break;
            }
            at_limit += usize::from(held_sat);
            for (i, nx) in next.iter_mut().enumerate() {
                let row = &self.phi[i * np..(i + 1) * np];
                *nx = row.iter().zip(&x).map(|(p, x)| p * x).sum::<f64>()
                    + self.gamma_rate[i] * v
                    + self.gamma_u[i] * held;
            }
            std::mem::swap(&mut x, &mut next);
            x[nr] = zr[k + 1];
        }
        figures.at_limit = at_limit as f64 * self.dt;
        figures.beyond_stroke = beyond as f64 * self.dt;
        figures.off_road = off as f64 * self.dt;
        figures.spans = spans.finish(len, self.dt);
        (Trace { signals: out }, figures)
    }
}

/// The road rate zr' at sample `k` of `len`, for the contact force: the road is linear between samples,
/// so at a sample its slope jumps from `before` (the step ending there) to `after` (the step starting
/// there); the mean of the two is taken (the first sample has only `after`, the last only `before`).
/// For a smooth road this is the central difference, within O(dt²) of its derivative.
#[inline]
fn road_rate_at(k: usize, len: usize, before: f64, after: f64) -> f64 {
    if k == 0 {
        after
    } else if k + 1 >= len {
        before
    } else {
        0.5 * (before + after)
    }
}

/// The stroke and contact figures of a continuous loop's trace. The contact force needs x3' = x4 − zr',
/// which the trace does not hold: with tyre damping (bus ≠ 0) it comes from `states`, the plant states
/// at each sample (from [`plant_states`]); with bus = 0 the tyre deflection alone gives it.
pub fn trace_figures(
    trace: &Trace,
    zr: &[f64],
    dt: f64,
    limits: &Limits,
    x4: Option<&[f64]>,
) -> HardwareFigures {
    let travel = trace.get(Output::Travel);
    let tyre = trace.get(Output::TyreDefl);
    let mut spans = Spans::default();
    let mut beyond = 0usize;
    for (k, x1) in travel.iter().enumerate() {
        let on = x1.abs() > limits.max_travel;
        beyond += usize::from(on);
        spans.mark(k, 0, on, dt);
    }
    let mut off = 0usize;
    let mut v = 0.0;
    for (k, x3) in tyre.iter().enumerate() {
        let v_before = v;
        if k + 1 < zr.len() {
            v = (zr[k + 1] - zr[k]) / dt;
        }
        let zr_rate = road_rate_at(k, zr.len(), v_before, v);
        let rate = x4.map_or(0.0, |x4| x4.get(k).copied().unwrap_or(0.0) - zr_rate);
        let on = limits.contact(*x3, rate) < 0.0;
        off += usize::from(on);
        spans.mark(k, 1, on, dt);
    }
    HardwareFigures {
        at_limit: 0.0,
        beyond_stroke: beyond as f64 * dt,
        off_road: off as f64 * dt,
        spans: spans.finish(tyre.len().max(travel.len()), dt),
    }
}

/// The wheel velocity x4 at each sample of a continuous loop discretised as `d`.
pub fn wheel_velocity(d: &crate::core::simulate::Discrete, zr: &[f64]) -> Vec<f64> {
    let n = d.n;
    let mut x = vec![0.0; n];
    let mut next = vec![0.0; n];
    let mut out = Vec::with_capacity(zr.len());
    if n < 5 || d.phi.len() != n * n {
        return vec![0.0; zr.len()];
    }
    x[n - 1] = zr.first().copied().unwrap_or(0.0);
    for k in 0..zr.len() {
        out.push(x[3]);
        if k + 1 == zr.len() {
            break;
        }
        let v = (zr[k + 1] - zr[k]) / d.dt;
        for (i, nx) in next.iter_mut().enumerate() {
            let row = &d.phi[i * n..(i + 1) * n];
            *nx = row.iter().zip(&x).map(|(p, x)| p * x).sum::<f64>() + d.gamma[i] * v;
        }
        std::mem::swap(&mut x, &mut next);
        x[n - 1] = zr[k + 1];
    }
    out
}
