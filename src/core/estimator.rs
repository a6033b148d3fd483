//! The steady-state Kalman filter of `lqr.measurement = "sensors"` (LQG), from the dual CARE.
//!
//! The model is the design vehicle's plant x' = A x + B Fa + G w with G = b_road: the process noise w is
//! the road velocity zr', white with the two-sided intensity W of the random-road model
//! ([`crate::core::random_road::RoadModel`], from `road.class` and `road.speed_kmh`). The sensors read
//!
//! ```text
//! y = [a; x1] = C x + D Fa + v,   a = zs'' = A₂·x + Fa/ms,   V = diag(sensors.body_accel_noise, sensors.travel_noise)
//! ```
//!
//! (two-sided intensities). The filter x̂' = A x̂ + B Fa + L (y − C x̂ − D Fa) has L = P Cᵀ V⁻¹, where P
//! is the stabilising solution of the dual CARE A P + P Aᵀ − P Cᵀ V⁻¹ C P + G W Gᵀ = 0, i.e. the CARE of
//! [`crate::numeric::riccati::care`] on (Aᵀ, Cᵀ, G W Gᵀ, V). Its poles, eig(A − L C), are the estimator
//! poles; with the control law Fa = −K x̂ the closed loop on the design vehicle has exactly the
//! regulator's poles eig(A − BK) and these (separation).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::core::lqr::pairs;
use crate::core::plant::Plant;
use crate::core::random_road::RoadModel;
use crate::core::scenario::{Road, Sensors, Vehicle};
use crate::error::{Error, Result};
use crate::numeric::eigen::eigenvalues;
use crate::numeric::riccati::care;

/// A steady-state Kalman filter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Kalman {
    /// L (4×2), columns body_accel then travel.
    pub l: [[f64; 2]; 4],
    /// The error covariance P (4×4).
    pub p: [[f64; 4]; 4],
    /// Eigenvalues of A − L C, as [re, im].
    pub poles: Vec<[f64; 2]>,
    /// Relative residual of the dual Riccati equation.
    pub relative_residual: f64,
}

/// The sensors' rows over [x1..x4] and their Fa column: y = [a; x1] = C x + D Fa.
pub fn sensor_rows(plant: &Plant) -> (DMatrix<f64>, DVector<f64>) {
    let mut c = DMatrix::<f64>::zeros(2, 4);
    for j in 0..4 {
        c[(0, j)] = plant.a[(1, j)];
    }
    c[(1, 0)] = 1.0;
    (c, DVector::from_column_slice(&[plant.b_force[1], 0.0]))
}

/// The dual CARE's data: (A, G W Gᵀ, C, V).
pub fn data(
    vehicle: &Vehicle,
    road: &Road,
    sensors: &Sensors,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let plant = Plant::new(vehicle);
    let a = DMatrix::from_iterator(4, 4, plant.a.iter().cloned());
    let g = DVector::from_column_slice(plant.b_road.as_slice());
    let w = RoadModel::of(road).intensity;
    let (c, _) = sensor_rows(&plant);
    let v = DMatrix::from_diagonal(&DVector::from_column_slice(&[
        sensors.body_accel_noise,
        sensors.travel_noise,
    ]));
    (a, &g * g.transpose() * w, c, v)
}

/// Designs the filter for the design vehicle `vehicle` on `road` with `sensors`. A failure of the dual
/// CARE is a numerical error whose message names `lqr.measurement`.
pub fn design(vehicle: &Vehicle, road: &Road, sensors: &Sensors) -> Result<Kalman> {
    let named = |e: Error| Error::Numerical {
        what: "lqr.measurement = \"sensors\": the Kalman filter".into(),
        reason: e.to_string(),
    };
    for (key, v) in [
        ("sensors.body_accel_noise", sensors.body_accel_noise),
        ("sensors.travel_noise", sensors.travel_noise),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::NotPositive {
                field: key.into(),
                value: v,
            });
        }
    }
    let (a, gwg, c, v) = data(vehicle, road, sensors);
    let sol = care(&a.transpose(), &c.transpose(), &gwg, &v).map_err(named)?;
    let l = sol.k.transpose();
    let poles = eigenvalues(&(&a - &l * &c)).map_err(named)?;
    if !l.iter().all(|x| x.is_finite()) {
        return Err(named(Error::Numerical {
            what: "Kalman gain".into(),
            reason: "not finite".into(),
        }));
    }
    Ok(Kalman {
        l: std::array::from_fn(|i| std::array::from_fn(|j| l[(i, j)])),
        p: std::array::from_fn(|i| std::array::from_fn(|j| sol.p[(i, j)])),
        poles: pairs(&poles),
        relative_residual: sol.relative_residual,
    })
}

impl Kalman {
    /// L as a 4×2 matrix.
    pub fn gain(&self) -> DMatrix<f64> {
        DMatrix::from_fn(4, 2, |i, j| self.l[i][j])
    }
}
