//! The hardware mode's loops: which gain, which estimator and which law each suspension runs, the
//! continuous closed loop (for the poles and the random-road figures) and the sampled simulation.
//!
//! - **Gains.** The LQR's K is the CARE's ([`crate::core::lqr`]), or with `lqr.design = "discrete"` the
//!   DARE's ([`crate::numeric::dare`]) on the design vehicle's plant discretised by zero-order hold at
//!   `controller.sample_time`, with the same weights (state or output weighting, its cross term
//!   included). With `lqr.measurement = "sensors"` the Kalman filter of [`crate::core::estimator`].
//! - **The continuous closed loop** ([`crate::core::digital::close`]) has the actuator lag and the
//!   estimator as states, and the continuous law (a sampled PID's continuous counterpart). Its poles are
//!   what the pole-zero map shows and its covariance gives the random-road figures, with the sensor
//!   noise driving the estimator (intensity V through L). For a sampled loop these describe the
//!   controller as if it ran continuously (Ts → 0), unclipped; the time responses are the sampled ones.
//! - **The simulation** is the continuous closed loop's exact one ([`crate::core::simulate`]) when the
//!   loop is linear and continuous (a lag or sensors only), else [`crate::core::sampled`].

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::core::closed_loop::{self, ClosedLoop};
use crate::core::digital::{self, Law};
use crate::core::estimator::{self, Kalman};
use crate::core::lqr::{self, pairs, LqrDesign};
use crate::core::plant::Plant;
use crate::core::poles::{self, Pole, PoleZero, Stability};
use crate::core::sampled::{Limits, Sampled};
use crate::core::scenario::{Design, Measurement, Scenario, Weighting};
use crate::core::Suspension;
use crate::error::Result;
use crate::numeric::dare::{dare, dare_cross};
use crate::numeric::discretise::discretise;
use crate::numeric::eigen::eigenvalues;

/// The LQR designed by the DARE at the sample time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiscreteDesign {
    pub sample_time: f64,
    pub k: [f64; 4],
    pub p: [[f64; 4]; 4],
    /// Eigenvalues of Φ − ΓK (z-plane), as [re, im].
    pub closed_loop_poles: Vec<[f64; 2]>,
    pub relative_residual: f64,
}

/// The gains the hardware mode uses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gains {
    /// The LQR gain in use (the CARE's or the DARE's).
    pub k: [f64; 4],
    pub discrete: Option<DiscreteDesign>,
    pub kalman: Option<Kalman>,
}

impl Scenario {
    /// Whether the PID and LQR loops differ from the ideal continuous ones of the paper.
    pub fn hardware_loops(&self) -> bool {
        self.sampled()
            || self.actuator.time_constant > 0.0
            || self.lqr.measurement == Measurement::Sensors
            || self.lqr.design == Design::Discrete
    }
}

/// The DARE design at `ts` for the weights of `s.lqr` on the design vehicle.
pub fn discrete_design(s: &Scenario, ts: f64) -> Result<DiscreteDesign> {
    let plant = Plant::new(&s.vehicle);
    let a = DMatrix::from_iterator(4, 4, plant.a.iter().cloned());
    let b = DMatrix::from_column_slice(4, 1, plant.b_force.as_slice());
    let (phi, gamma) = discretise(&a, &b, ts)?;
    let sol = match s.lqr.weighting {
        Weighting::State => {
            let q = DMatrix::from_diagonal(&DVector::from_column_slice(&s.lqr.q));
            dare(&phi, &gamma, &q, &DMatrix::from_element(1, 1, s.lqr.r))?
        }
        Weighting::Output => {
            let (q, r, n) = lqr::output_weights(&plant, &s.lqr)?;
            dare_cross(&phi, &gamma, &q, &r, &n)?
        }
    };
    let closed = &phi - &gamma * &sol.k;
    Ok(DiscreteDesign {
        sample_time: ts,
        k: std::array::from_fn(|i| sol.k[(0, i)]),
        p: std::array::from_fn(|i| std::array::from_fn(|j| sol.p[(i, j)])),
        closed_loop_poles: pairs(&eigenvalues(&closed)?),
        relative_residual: sol.relative_residual,
    })
}

/// The gains of `s`, given its CARE design.
pub fn gains(s: &Scenario, design: &LqrDesign) -> Result<Gains> {
    let discrete = match s.lqr.design {
        Design::Discrete => Some(discrete_design(s, s.controller.sample_time)?),
        Design::Continuous => None,
    };
    let kalman = match s.lqr.measurement {
        Measurement::Sensors => Some(estimator::design(&s.vehicle, &s.road, &s.sensors)?),
        Measurement::FullState => None,
    };
    Ok(Gains {
        k: discrete.as_ref().map_or(design.k, |d| d.k),
        discrete,
        kalman,
    })
}

/// One suspension of the hardware mode.
#[derive(Debug, Clone, PartialEq)]
pub struct HardwareLoop {
    /// The continuous closed loop (see the module docs).
    pub closed_loop: ClosedLoop,
    /// The sampled simulation, for a sampled or clipped loop.
    pub sampled: Option<Sampled>,
    /// The estimator's noise input over the closed loop's states and V, for the random-road figures.
    pub sensor_noise: Option<(DMatrix<f64>, DMatrix<f64>)>,
}

/// The continuous law of `which`.
fn continuous_law(s: &Scenario, which: Suspension, g: &Gains) -> Option<Law> {
    match which {
        Suspension::Passive => None,
        Suspension::Pid => Some(Law::pid_continuous(s)),
        Suspension::Lqr => Some(match &g.kalman {
            Some(kalman) => Law::lqg(
                &Plant::new(&s.vehicle),
                &Plant::new(&s.plant_vehicle()),
                &g.k,
                kalman,
            ),
            None => Law::state_feedback(&g.k),
        }),
    }
}

/// Builds suspension `which` of `s` with gains `g` (for [`Scenario::hardware_loops`]; the passive car
/// is the paper's).
pub fn build(s: &Scenario, which: Suspension, g: &Gains) -> Result<HardwareLoop> {
    let plant = Plant::new(&s.plant_vehicle());
    let Some(law) = continuous_law(s, which, g) else {
        return Ok(HardwareLoop {
            closed_loop: closed_loop::passive(&plant),
            sampled: None,
            sensor_noise: None,
        });
    };
    let tau = s.actuator.time_constant;
    let cl = digital::close(&plant, tau, &law);
    let sensor_noise = match (&g.kalman, which) {
        (Some(kalman), Suspension::Lqr) => {
            let first = if tau > 0.0 { 5 } else { 4 };
            let mut gv = DMatrix::zeros(cl.order(), 2);
            gv.view_mut((first, 0), (4, 2)).copy_from(&kalman.gain());
            let v = DMatrix::from_diagonal(&DVector::from_column_slice(&[
                s.sensors.body_accel_noise,
                s.sensors.travel_noise,
            ]));
            Some((gv, v))
        }
        _ => None,
    };
    let sampled = if s.sampled() {
        let period = s.controller_period();
        let discrete_law = match which {
            Suspension::Pid if s.controller.sample_time > 0.0 => Law::pid_discrete(s, period),
            _ => law.discretised(period)?,
        };
        Some(Sampled::new(
            &plant,
            tau,
            discrete_law,
            s.steps_per_sample(),
            s.controller.delay,
            s.actuator.max_force,
            s.dt,
            Limits::of(s),
        )?)
    } else {
        None
    };
    Ok(HardwareLoop {
        closed_loop: cl,
        sampled,
        sensor_noise,
    })
}

/// eig(A − BK) on the design vehicle for the gain `k` (the regulator poles of the separation).
pub fn regulator_poles(s: &Scenario, k: &[f64; 4]) -> Result<Vec<[f64; 2]>> {
    let plant = Plant::new(&s.vehicle);
    let a = DMatrix::from_iterator(4, 4, plant.a.iter().cloned());
    let b = DVector::from_column_slice(plant.b_force.as_slice());
    let kr = nalgebra::RowDVector::from_row_slice(k);
    Ok(pairs(&eigenvalues(&(&a - &b * &kr))?))
}

/// The pole-zero data of a sampled loop: the zeros of its continuous closed loop `cl`, and the poles
/// and stability of the sampled loop as it runs ([`Sampled::discrete_poles`]: stable when every
/// |z| < 1 − 1e-9, unstable when one is beyond 1 + 1e-9).
pub fn sampled_pole_zero(cl: &ClosedLoop, sampled: &Sampled) -> Result<PoleZero> {
    let mut pz = poles::analyse(cl)?;
    let (s, radius) = sampled.discrete_poles()?;
    pz.poles = s.iter().map(|p| Pole::at(*p)).collect();
    pz.stability = if radius > 1.0 + 1e-9 {
        Stability::Unstable
    } else if radius >= 1.0 - 1e-9 {
        Stability::Marginal
    } else {
        Stability::Stable
    };
    pz.least_damped = pz
        .poles
        .iter()
        .filter(|p| p.natural_frequency > 1e-9)
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
        .copied();
    Ok(pz)
}
