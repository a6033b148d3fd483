//! The controllers of the hardware mode as state-space laws over what they measure, and the continuous
//! closed loop they make with the plant and the actuator lag.
//!
//! A [`Law`] reads the measurement vector m = [x1, x2, x3, x4, zr, Fa] (the plant states, the road and
//! the force the actuator applies, from which every sensor signal is a linear combination: zs = x1 + x3
//! + zr, a = zs'' = A₂·x + Fa/ms) and the command u it applies itself (which the LQG's estimator needs):
//!
//! ```text
//! continuous:  ξ' = A ξ + B m + e·u        discrete (period T):  ξ_(k+1) = A ξ_k + B m_k + e·u_k
//!              u  = c·ξ + d·m                                     u_k      = c·ξ_k + d·m_k
//! ```
//!
//! - LQR with full state: u = −K x (no state).
//! - LQG: ξ = x̂, the Kalman filter of [`crate::core::estimator`]: A = A₀ − L C, B = L·[rows of a and x1
//!   over m], e = B₀ − L D, c = −K. (A₀, B₀, C, D are the design vehicle's; the sensors measure the
//!   real plant.)
//! - PID, continuous: exactly the controller of [`crate::core::closed_loop::pid`] (integrators, filtered
//!   or ideal derivatives), with the same states in the same order.
//! - PID, discrete: Simulink's Discrete PID Controller, parallel form, forward Euler for the integrator
//!   and the derivative filter: u = Kp·e + Ki·Ts/(z − 1)·e + Kd·N/(1 + N·Ts/(z − 1))·e. Realised as
//!   s_(k+1) = s_k + Ki·Ts·e_k (u += s_k) and w_(k+1) = (1 − N·Ts)·w_k + Ts·Kd·N·e_k
//!   (u += Kd·N·e_k − N·w_k). With N = 0 (our ideal derivative) the derivative is the backward
//!   difference Kd·(e_k − e_(k−1))/Ts.
//! - A continuous law run sampled at period T (the LQG's filter always; a PID when the sample time is
//!   0 and a limit or delay makes it run at dt) is discretised exactly by zero-order hold on m and u.

use nalgebra::{DMatrix, DVector, RowVector4};

use crate::core::closed_loop::ClosedLoop;
use crate::core::estimator::{sensor_rows, Kalman};
use crate::core::plant::{Plant, BODY_DISP, TRAVEL, TYRE};
use crate::core::scenario::{PidLoop, Scenario};
use crate::core::Output;
use crate::error::Result;
use crate::numeric::discretise::discretise;

/// Entries of the measurement vector m.
pub const M: usize = 6;
/// Index of zr in m.
pub const M_ROAD: usize = 4;
/// Index of Fa in m.
pub const M_FORCE: usize = 5;

/// A controller law (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Law {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub e: DVector<f64>,
    pub c: DVector<f64>,
    pub d: [f64; M],
    /// The states that are PID integrators (clamped for anti-windup).
    pub integrators: Vec<usize>,
}

impl Law {
    fn empty() -> Law {
        Law {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, M),
            e: DVector::zeros(0),
            c: DVector::zeros(0),
            d: [0.0; M],
            integrators: Vec::new(),
        }
    }

    /// Number of controller states.
    pub fn order(&self) -> usize {
        self.c.len()
    }

    /// Appends a state ξ_new with self-coefficient `pole`, input row `b` over m and weight `c` in u.
    fn push(&mut self, pole: f64, b: [f64; M], c: f64, integrator: bool) {
        let n = self.order();
        let mut a = DMatrix::zeros(n + 1, n + 1);
        a.view_mut((0, 0), (n, n)).copy_from(&self.a);
        a[(n, n)] = pole;
        let mut bm = DMatrix::zeros(n + 1, M);
        bm.view_mut((0, 0), (n, M)).copy_from(&self.b);
        for (j, v) in b.iter().enumerate() {
            bm[(n, j)] = *v;
        }
        self.a = a;
        self.b = bm;
        self.e = self.e.clone().insert_row(n, 0.0);
        self.c = self.c.clone().insert_row(n, c);
        if integrator {
            self.integrators.push(n);
        }
    }

    /// u = −K x.
    pub fn state_feedback(k: &[f64; 4]) -> Law {
        let mut law = Law::empty();
        for (d, k) in law.d.iter_mut().zip(k) {
            *d = -k;
        }
        law
    }

    /// The LQG law on the design plant `design` (model) measuring the real plant `real`.
    pub fn lqg(design: &Plant, real: &Plant, k: &[f64; 4], kalman: &Kalman) -> Law {
        let l = kalman.gain();
        let (c, d) = sensor_rows(design);
        let (c_real, d_real) = sensor_rows(real);
        // The sensors over m: [C_real, 0, D_real].
        let mut cm = DMatrix::<f64>::zeros(2, M);
        for i in 0..2 {
            for j in 0..4 {
                cm[(i, j)] = c_real[(i, j)];
            }
            cm[(i, M_FORCE)] = d_real[i];
        }
        let a0 = DMatrix::from_iterator(4, 4, design.a.iter().cloned());
        let b0 = DVector::from_column_slice(design.b_force.as_slice());
        Law {
            a: &a0 - &l * &c,
            b: &l * cm,
            e: &b0 - &l * d,
            c: DVector::from_iterator(4, k.iter().map(|k| -k)),
            d: [0.0; M],
            integrators: Vec::new(),
        }
    }

    /// The continuous PID of [`crate::core::closed_loop::pid`].
    pub fn pid_continuous(s: &Scenario) -> Law {
        let mut law = Law::empty();
        for (pid, c_s, c_dot) in loops() {
            let pid = pid(s);
            if !pid.enabled {
                continue;
            }
            let neg = c_s.map(|v| -v);
            let mut gain = pid.kp;
            let mut states = Vec::new();
            if pid.ki != 0.0 {
                states.push((0.0, pid.ki, true));
            }
            if pid.kd != 0.0 {
                if pid.n > 0.0 {
                    gain += pid.kd * pid.n;
                    states.push((-pid.n, -pid.kd * pid.n * pid.n, false));
                } else {
                    for (d, v) in law.d.iter_mut().zip(c_dot) {
                        *d -= pid.kd * v;
                    }
                }
            }
            for (d, v) in law.d.iter_mut().zip(c_s) {
                *d -= gain * v;
            }
            for (pole, c, integrator) in states {
                law.push(pole, neg, c, integrator);
            }
        }
        law
    }

    /// Simulink's Discrete PID at period `ts` (forward Euler; see the module docs).
    pub fn pid_discrete(s: &Scenario, ts: f64) -> Law {
        let mut law = Law::empty();
        for (pid, c_s, _) in loops() {
            let pid = pid(s);
            if !pid.enabled {
                continue;
            }
            let neg = c_s.map(|v| -v);
            let scaled = |g: f64| neg.map(|v| g * v);
            let mut gain = pid.kp;
            if pid.ki != 0.0 {
                law.push(1.0, scaled(pid.ki * ts), 1.0, true);
            }
            if pid.kd != 0.0 {
                if pid.n > 0.0 {
                    gain += pid.kd * pid.n;
                    law.push(1.0 - pid.n * ts, scaled(ts * pid.kd * pid.n), -pid.n, false);
                } else {
                    gain += pid.kd / ts;
                    law.push(0.0, neg, -pid.kd / ts, false);
                }
            }
            for (d, v) in law.d.iter_mut().zip(c_s) {
                *d -= gain * v;
            }
        }
        law
    }

    /// This continuous law discretised by zero-order hold at period `t`.
    pub fn discretised(&self, t: f64) -> Result<Law> {
        let n = self.order();
        if n == 0 {
            return Ok(self.clone());
        }
        let mut inputs = DMatrix::zeros(n, M + 1);
        inputs.view_mut((0, 0), (n, M)).copy_from(&self.b);
        inputs.set_column(M, &self.e);
        let (phi, gamma) = discretise(&self.a, &inputs, t)?;
        Ok(Law {
            a: phi,
            b: gamma.columns(0, M).into_owned(),
            e: gamma.column(M).into_owned(),
            c: self.c.clone(),
            d: self.d,
            integrators: self.integrators.clone(),
        })
    }
}

type PidOf = fn(&Scenario) -> &PidLoop;

/// The two PID loops: the loop, its measured signal s over m (e = −s) and ṡ over m.
fn loops() -> [(PidOf, [f64; M], [f64; M]); 2] {
    [
        (
            |s| &s.pid.body,
            [1.0, 0.0, 1.0, 0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        ),
        (
            |s| &s.pid.travel,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, -1.0, 0.0, 0.0],
        ),
    ]
}

/// The continuous closed loop of `plant`, an actuator of time constant `tau` (0: ideal) and the
/// continuous law `law`, in the form of [`ClosedLoop`]: states [x1..x4, (Fa if τ > 0), ξ]. With τ = 0
/// the force is the command, Fa = u (the law must not read Fa directly then: `d[M_FORCE] = 0`).
pub fn close(plant: &Plant, tau: f64, law: &Law) -> ClosedLoop {
    let lag = tau > 0.0;
    let nx = if lag { 5 } else { 4 };
    let nc = law.order();
    let n = nx + nc;
    // m over z and zr: rows 0..4 the states, row 4 zr, row 5 Fa.
    let mut mz = DMatrix::<f64>::zeros(M, n);
    let mut mr = DVector::<f64>::zeros(M);
    for j in 0..4 {
        mz[(j, j)] = 1.0;
    }
    mr[M_ROAD] = 1.0;
    // u over z and zr (without the Fa column when τ = 0, where Fa = u).
    let mut uz = DVector::<f64>::zeros(n);
    for j in 0..nc {
        uz[nx + j] = law.c[j];
    }
    if lag {
        mz[(M_FORCE, 4)] = 1.0;
    }
    let drow = nalgebra::RowSVector::<f64, M>::from_row_slice(&law.d);
    uz += (drow * &mz).transpose();
    let ur = (drow * &mr)[0];
    if !lag {
        // Fa = u.
        mz.set_row(M_FORCE, &uz.transpose());
        mr[M_FORCE] = ur;
    }
    // Fa over z and zr.
    let (fz, fr) = if lag {
        let mut f = DVector::zeros(n);
        f[4] = 1.0;
        (f, 0.0)
    } else {
        (uz.clone(), ur)
    };
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b_rate = DVector::<f64>::zeros(n);
    let mut b_disp = DVector::<f64>::zeros(n);
    for i in 0..4 {
        for j in 0..4 {
            a[(i, j)] = plant.a[(i, j)];
        }
        for j in 0..n {
            a[(i, j)] += plant.b_force[i] * fz[j];
        }
        b_rate[i] = plant.b_road[i];
        b_disp[i] = plant.b_force[i] * fr;
    }
    if lag {
        for j in 0..n {
            a[(4, j)] = uz[j] / tau;
        }
        a[(4, 4)] -= 1.0 / tau;
        b_disp[4] = ur / tau;
    }
    // ξ' = A ξ + B m + e u.
    let bm = &law.b * &mz;
    let br = &law.b * &mr;
    for i in 0..nc {
        for j in 0..nc {
            a[(nx + i, nx + j)] += law.a[(i, j)];
        }
        for j in 0..n {
            a[(nx + i, j)] += bm[(i, j)] + law.e[i] * uz[j];
        }
        b_disp[nx + i] = br[i] + law.e[i] * ur;
    }
    let mut c = DMatrix::zeros(Output::ALL.len(), n);
    let mut d_disp = DVector::zeros(Output::ALL.len());
    let rows: [(Output, RowVector4<f64>); 3] = [
        (Output::Travel, TRAVEL),
        (Output::TyreDefl, TYRE),
        (Output::BodyDisp, BODY_DISP),
    ];
    for (o, row) in rows {
        for j in 0..4 {
            c[(o.index(), j)] = row[j];
        }
    }
    d_disp[Output::BodyDisp.index()] = 1.0;
    for j in 0..n {
        c[(Output::BodyAccel.index(), j)] = a[(1, j)];
        c[(Output::Force.index(), j)] = fz[j];
    }
    d_disp[Output::BodyAccel.index()] = b_disp[1];
    d_disp[Output::Force.index()] = fr;
    ClosedLoop {
        a,
        b_rate,
        b_disp,
        c,
        d_disp,
    }
}
