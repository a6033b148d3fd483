//! The config sections of the hardware mode (issue 12): a digital controller, the actuator, the sensors,
//! and the two LQR choices they bring (`lqr.design`, `lqr.measurement`). Every default is the ideal
//! controller of the paper, so a scenario with all defaults is exactly what it was before.
//!
//! **Sensor noise, from datasheets** (the defaults of [`Sensors`], used by the "Realistic hardware"
//! preset). Both intensities are two-sided: white noise v with E[v(t)v(t + τ)] = V·δ(τ), whose
//! one-sided PSD in Hz is 2V. A datasheet's noise density n (per √Hz) is one-sided, so V = n²/2.
//! - Body accelerometer: a MEMS accelerometer of the ADXL335 class, 300 µg/√Hz on its z axis (150 µg/√Hz
//!   on x and y; the range of common MEMS parts is about 100–400 µg/√Hz). n = 300e-6 · 9.80665 m/s² =
//!   2.94e-3 (m/s²)/√Hz, so V = n²/2 = 4.33e-6 (m/s²)²/Hz.
//! - Suspension-travel sensor: an LVDT of ±100 mm stroke (the default stroke is ±0.1 m) with an
//!   AD598-class demodulator, noise 0.01 % of full scale (10 µm RMS) in a 250 Hz output bandwidth:
//!   n = 10e-6 m / √250 Hz = 6.3e-7 m/√Hz, so V = n²/2 = 2.0e-13 m²/Hz.

use serde::{Deserialize, Serialize};

/// The digital controller: `sample_time` 0 is the continuous controller of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Controller {
    /// Ts, s: 0 (continuous) or an integer multiple of `dt`.
    pub sample_time: f64,
    /// The command computed at t_k applies from t_(k+1) (one sample of computation delay).
    pub delay: bool,
}

impl Default for Controller {
    fn default() -> Self {
        Controller {
            sample_time: 0.0,
            delay: false,
        }
    }
}

/// The actuator between body and wheel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Actuator {
    /// The command is clipped to ±max_force, N; `null` (None) is unlimited.
    pub max_force: Option<f64>,
    /// τ of the lag Fa' = (Fa_cmd − Fa)/τ, s; 0 is an ideal actuator.
    pub time_constant: f64,
}

impl Default for Actuator {
    fn default() -> Self {
        Actuator {
            max_force: None,
            time_constant: 0.0,
        }
    }
}

/// The one-sided datasheet density n (per √Hz) of the accelerometer: 300 µg/√Hz (see the module docs).
pub const ACCEL_DENSITY: f64 = 300e-6 * 9.806_65;
/// The one-sided datasheet density n of the LVDT: 10 µm RMS in 250 Hz (see the module docs).
pub const TRAVEL_DENSITY: f64 = 10e-6 / 15.811_388_300_841_896;

/// The sensors of `lqr.measurement = "sensors"`: two-sided white-noise intensities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sensors {
    /// Body accelerometer (zs''), (m/s²)²/Hz.
    pub body_accel_noise: f64,
    /// Suspension-travel sensor (x1), m²/Hz.
    pub travel_noise: f64,
}

impl Default for Sensors {
    /// The datasheet values of the module docs, n²/2 rounded to 3 digits.
    fn default() -> Self {
        Sensors {
            body_accel_noise: 4.33e-6,
            travel_noise: 2.0e-13,
        }
    }
}

/// How the LQR gain is designed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// K from the continuous CARE (the paper's; a sampled controller emulates it).
    #[default]
    Continuous,
    /// K from the DARE on the plant discretised by zero-order hold at `controller.sample_time`.
    Discrete,
}

/// What the LQR reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measurement {
    /// Every state, exactly (the paper's).
    #[default]
    FullState,
    /// A body accelerometer and a travel sensor, through a steady-state Kalman filter (LQG).
    Sensors,
}

deserialize_keys! {
    Design: ["continuous" => Design::Continuous, "discrete" => Design::Discrete];
    Measurement: ["full_state" => Measurement::FullState, "sensors" => Measurement::Sensors];
}

impl Design {
    pub fn key(self) -> &'static str {
        match self {
            Design::Continuous => "continuous",
            Design::Discrete => "discrete",
        }
    }
}

impl Measurement {
    pub fn key(self) -> &'static str {
        match self {
            Measurement::FullState => "full_state",
            Measurement::Sensors => "sensors",
        }
    }
}

use super::{LqrConfig, Noise, PidConfig, Road, Scenario, Vehicle};

/// [`Vehicle`] with the stroke, as the config's `vehicle` object holds them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleRepr {
    pub sprung_mass: f64,
    pub unsprung_mass: f64,
    pub suspension_stiffness: f64,
    pub suspension_damping: f64,
    pub tyre_stiffness: f64,
    pub tyre_damping: f64,
    pub max_travel: f64,
}

impl Default for VehicleRepr {
    fn default() -> Self {
        let s = Scenario::default();
        VehicleRepr::of(&s.vehicle, s.max_travel)
    }
}

impl VehicleRepr {
    /// The vehicle and the stroke.
    pub(super) fn split(self) -> (Vehicle, f64) {
        let vehicle = Vehicle {
            sprung_mass: self.sprung_mass,
            unsprung_mass: self.unsprung_mass,
            suspension_stiffness: self.suspension_stiffness,
            suspension_damping: self.suspension_damping,
            tyre_stiffness: self.tyre_stiffness,
            tyre_damping: self.tyre_damping,
        };
        (vehicle, self.max_travel)
    }

    fn of(v: &Vehicle, max_travel: f64) -> VehicleRepr {
        VehicleRepr {
            sprung_mass: v.sprung_mass,
            unsprung_mass: v.unsprung_mass,
            suspension_stiffness: v.suspension_stiffness,
            suspension_damping: v.suspension_damping,
            tyre_stiffness: v.tyre_stiffness,
            tyre_damping: v.tyre_damping,
            max_travel,
        }
    }
}

/// The config's form of a [`Scenario`] (its JSON schema, key for key): the same fields in the same
/// order, with the stroke in `vehicle`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScenarioRepr {
    pub version: u32,
    pub vehicle: VehicleRepr,
    pub sprung_mass_error: f64,
    pub lqr: LqrConfig,
    pub pid: PidConfig,
    pub road: Road,
    pub noise: Option<Noise>,
    pub duration: f64,
    pub dt: f64,
    pub settling_band: f64,
    pub controller: Controller,
    pub actuator: Actuator,
    pub sensors: Sensors,
}

impl Default for ScenarioRepr {
    fn default() -> Self {
        ScenarioRepr::from(Scenario::default())
    }
}

impl From<Scenario> for ScenarioRepr {
    fn from(s: Scenario) -> ScenarioRepr {
        ScenarioRepr {
            version: s.version,
            vehicle: VehicleRepr::of(&s.vehicle, s.max_travel),
            sprung_mass_error: s.sprung_mass_error,
            lqr: s.lqr,
            pid: s.pid,
            road: s.road,
            noise: s.noise,
            duration: s.duration,
            dt: s.dt,
            settling_band: s.settling_band,
            controller: s.controller,
            actuator: s.actuator,
            sensors: s.sensors,
        }
    }
}

impl From<ScenarioRepr> for Scenario {
    fn from(r: ScenarioRepr) -> Scenario {
        let (vehicle, max_travel) = r.vehicle.split();
        Scenario {
            version: r.version,
            vehicle,
            sprung_mass_error: r.sprung_mass_error,
            lqr: r.lqr,
            pid: r.pid,
            road: r.road,
            noise: r.noise,
            duration: r.duration,
            dt: r.dt,
            settling_band: r.settling_band,
            controller: r.controller,
            actuator: r.actuator,
            sensors: r.sensors,
            max_travel,
        }
    }
}
use super::validate::{finite, non_negative, positive};
use crate::error::{Error, Result};

/// The largest time constant accepted, s (a slower actuator does nothing in any window we simulate).
pub const MAX_TIME_CONSTANT: f64 = 1e3;
/// The smallest non-zero time constant accepted, s (faster is an ideal actuator to working precision).
pub const MIN_TIME_CONSTANT: f64 = 1e-9;
/// The range of a sensor noise intensity with sensors on (V must be positive definite and finite).
pub const NOISE_RANGE: (f64, f64) = (1e-30, 1e6);

impl Scenario {
    /// Whether any key of the hardware mode differs from its default (the ideal controller). Only then
    /// do the outputs carry the hardware figures (time at the limit, beyond the stroke, off the road),
    /// so that a scenario with all defaults gives every output exactly as before.
    pub fn hardware_on(&self) -> bool {
        self.controller != Controller::default()
            || self.actuator != Actuator::default()
            || self.sensors != Sensors::default()
            || self.lqr.design != Design::Continuous
            || self.lqr.measurement != Measurement::FullState
            || self.max_travel != 0.1
    }

    /// Whether the controllers run sampled: a sample time, a delay or a force limit (a limit makes the
    /// loop nonlinear, so it runs at `dt` when the sample time is 0).
    pub fn sampled(&self) -> bool {
        self.controller.sample_time > 0.0
            || self.controller.delay
            || self.actuator.max_force.is_some()
    }

    /// The controller's period: `controller.sample_time`, or `dt` when that is 0.
    pub fn controller_period(&self) -> f64 {
        if self.controller.sample_time > 0.0 {
            self.controller.sample_time
        } else {
            self.dt
        }
    }

    /// Simulation steps per controller sample (at least 1).
    pub fn steps_per_sample(&self) -> usize {
        ((self.controller_period() / self.dt).round() as usize).max(1)
    }

    /// Checks the hardware keys (called by [`Scenario::validate`] after `dt` and `duration`).
    pub(super) fn validate_hardware(&self) -> Result<()> {
        positive("vehicle.max_travel", self.max_travel)?;
        let ts = non_negative("controller.sample_time", self.controller.sample_time)?;
        if ts > 0.0 {
            let m = ts / self.dt;
            let whole = m.round();
            if whole < 1.0 || (m - whole).abs() > 1e-9 * m || ts > self.duration {
                return Err(Error::OutOfRange {
                    field: "controller.sample_time".into(),
                    value: ts,
                    range: format!(
                        "0 (continuous) or a whole multiple of dt = {} s, at most the duration ({} s)",
                        self.dt, self.duration
                    ),
                });
            }
        }
        if let Some(f) = self.actuator.max_force {
            positive("actuator.max_force", f)?;
        }
        let tau = finite("actuator.time_constant", self.actuator.time_constant)?;
        if tau != 0.0 && !(MIN_TIME_CONSTANT..=MAX_TIME_CONSTANT).contains(&tau) {
            return Err(Error::OutOfRange {
                field: "actuator.time_constant".into(),
                value: tau,
                range: format!(
                    "0 (an ideal actuator) or between {MIN_TIME_CONSTANT:e} and {MAX_TIME_CONSTANT:e} s"
                ),
            });
        }
        if self.lqr.design == Design::Discrete && ts == 0.0 {
            return Err(Error::Parse {
                field: "lqr.design".into(),
                message: "\"discrete\" designs the gain at the sample time, so it needs \
                          controller.sample_time > 0"
                    .into(),
            });
        }
        let sensors_on = self.lqr.measurement == Measurement::Sensors;
        if sensors_on && self.vehicle.suspension_stiffness == 0.0 {
            // The free travel (a pole at 0) is not excited by the road, the filter's only process
            // noise: the dual Riccati equation has no stabilising solution.
            return Err(Error::Parse {
                field: "lqr.measurement".into(),
                message: "\"sensors\" needs a suspension spring (vehicle.suspension_stiffness > 0): \
                          without one the travel is a free integrator that the road does not excite, \
                          and the Kalman filter has no stabilising solution"
                    .into(),
            });
        }
        let speed = self.road.speed_kmh;
        if sensors_on && !(speed.is_finite() && speed > 0.0) {
            // The Kalman filter's process noise is the road at this speed (its intensity ∝ speed).
            return Err(Error::OutOfRange {
                field: "road.speed_kmh".into(),
                value: speed,
                range: "greater than 0 with lqr.measurement = \"sensors\" (the Kalman filter's process \
                        noise is the road velocity at that speed)"
                    .into(),
            });
        }
        for (key, v) in [
            ("sensors.body_accel_noise", self.sensors.body_accel_noise),
            ("sensors.travel_noise", self.sensors.travel_noise),
        ] {
            non_negative(key, v)?;
            let (lo, hi) = NOISE_RANGE;
            if v > hi || (sensors_on && v < lo) {
                return Err(Error::OutOfRange {
                    field: key.into(),
                    value: v,
                    range: if sensors_on {
                        format!(
                            "between {lo:e} and {hi:e} with lqr.measurement = \"sensors\" (a zero \
                             noise makes the Kalman filter's V singular)"
                        )
                    } else {
                        format!("between 0 and {hi:e}")
                    },
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_noises_are_the_datasheet_densities_halved_and_squared() {
        let s = Sensors::default();
        let va = ACCEL_DENSITY * ACCEL_DENSITY / 2.0;
        let vt = TRAVEL_DENSITY * TRAVEL_DENSITY / 2.0;
        assert!((s.body_accel_noise - va).abs() <= 1e-3 * va, "{va}");
        assert!((s.travel_noise - vt).abs() <= 1e-2 * vt, "{vt}");
        assert!((TRAVEL_DENSITY * 250f64.sqrt() - 10e-6).abs() < 1e-15);
    }
}
