//! What the CLI prints of the hardware mode: `sprung lqr` with the DARE's design and the Kalman filter.

use serde::Serialize;

use crate::core::hardware::{self, DiscreteDesign};
use crate::core::lqr::LqrDesign;
use crate::core::scenario::Scenario;
use crate::error::Result;

/// `sprung lqr` in the hardware mode: the CARE's design (as without it), then what the mode adds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LqrReport {
    #[serde(flatten)]
    pub design: LqrDesign,
    /// The DARE's design at the sample time (`lqr.design = "discrete"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub discrete: Option<DiscreteDesign>,
    /// L, 4 × 2: columns body_accel then travel (`lqr.measurement = "sensors"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kalman_gain: Option<[[f64; 2]; 4]>,
    /// eig(A − LC), as [re, im].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimator_poles: Option<Vec<[f64; 2]>>,
    /// eig(A − BK) of the gain in use (continuous time), as [re, im].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regulator_poles: Option<Vec<[f64; 2]>>,
}

/// The report of `s`, given its CARE design.
pub fn lqr_report(s: &Scenario, design: LqrDesign) -> Result<LqrReport> {
    let g = hardware::gains(s, &design)?;
    let regulator_poles = match &g.kalman {
        Some(_) => Some(hardware::regulator_poles(s, &g.k)?),
        None => None,
    };
    Ok(LqrReport {
        design,
        discrete: g.discrete,
        kalman_gain: g.kalman.as_ref().map(|k| k.l),
        estimator_poles: g.kalman.map(|k| k.poles),
        regulator_poles,
    })
}
