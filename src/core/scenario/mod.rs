//! The one configuration type, [`Scenario`], that drives the CLI, the page, the presets, permalinks and the
//! tests. Its `Default` is the paper's nominal case (Table 1, Table 2, eq. 12–13 and the reference road);
//! every other default in the project is derived from it.
//!
//! The JSON schema is exactly `sprung --config`: every key is optional (a missing key takes the paper's
//! value), unknown keys are errors, and [`Scenario::from_json`] names the key path of any error.

use serde::{Deserialize, Serialize};

/// The largest number of time steps one simulation may take.
pub const MAX_STEPS: usize = 1_000_000;

/// The current version of the config schema. Version 1 is the first one; a missing `version` means 1.
pub const CONFIG_VERSION: u32 = 1;

/// Quarter-car parameters of Table 1 (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Vehicle {
    /// ms, kg.
    pub sprung_mass: f64,
    /// mus, kg.
    pub unsprung_mass: f64,
    /// ks, N/m.
    pub suspension_stiffness: f64,
    /// bs, N·s/m.
    pub suspension_damping: f64,
    /// kus, N/m.
    pub tyre_stiffness: f64,
    /// bus, N·s/m.
    pub tyre_damping: f64,
}

impl Default for Vehicle {
    fn default() -> Self {
        Vehicle {
            sprung_mass: 234.0,
            unsprung_mass: 43.0,
            suspension_stiffness: 26_000.0,
            suspension_damping: 1_544.0,
            tyre_stiffness: 100_000.0,
            tyre_damping: 0.0,
        }
    }
}

/// The enums of the config are read from their key strings only: serde's derived reader answers a
/// number, `null` or an array with just "expected value" on serde_json; this one says what it found
/// and what it expects ("invalid type: integer `3`, expected one of ["state", "output"]") and keeps
/// the derived message for an unknown string.
macro_rules! deserialize_keys {
    ($($t:ty: [$($k:literal => $v:expr),+];)+) => {$(
        impl<'de> Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
                struct Key;
                impl serde::de::Visitor<'_> for Key {
                    type Value = $t;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        write!(f, "one of {:?}", [$($k),+])
                    }
                    fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<$t, E> {
                        match v {
                            $($k => Ok($v),)+
                            _ => Err(E::unknown_variant(v, &[$($k),+])),
                        }
                    }
                }
                d.deserialize_str(Key)
            }
        }
    )+};
}

deserialize_keys! {
    Weighting: ["state" => Weighting::State, "output" => Weighting::Output];
    RoadKind: ["bump" => RoadKind::Bump, "step" => RoadKind::Step, "iso8608" => RoadKind::Iso8608];
    RoadClass: ["A" => RoadClass::A, "B" => RoadClass::B, "C" => RoadClass::C, "D" => RoadClass::D,
        "E" => RoadClass::E, "F" => RoadClass::F, "G" => RoadClass::G, "H" => RoadClass::H];
}

/// How the LQR's cost is weighted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Weighting {
    /// The paper's: J = ∫ xᵀ diag(q) x + r·Fa² dt over the plant states.
    #[default]
    State,
    /// Bryson's rule on what an engineer specifies: J = ∫ (a/a_max)² + (x1/t_max)² + (x3/d_max)² +
    /// (Fa/F_max)² dt, with a = zs'' the body acceleration and the maxima in [`Limits`].
    Output,
}

impl Weighting {
    pub fn key(self) -> &'static str {
        match self {
            Weighting::State => "state",
            Weighting::Output => "output",
        }
    }
}

/// The largest values one accepts, for output weighting (Bryson's rule).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// Body acceleration, m/s².
    pub body_accel: f64,
    /// Suspension travel, m.
    pub travel: f64,
    /// Tyre deflection, m.
    pub tyre_defl: f64,
    /// Actuator force, N.
    pub force: f64,
}

impl Default for Limits {
    /// Limits that beat the passive car on both comfort (aw) and road holding (tyre load) on an
    /// ISO 8608 class C road at 72 km/h, for the paper's vehicle (see the README, "Tuning Q").
    fn default() -> Self {
        Limits {
            body_accel: 1.0,
            travel: 0.05,
            tyre_defl: 0.003,
            force: 2000.0,
        }
    }
}

impl Limits {
    /// The config keys (`lqr.limits.…`) and values, in order.
    pub fn entries(&self) -> [(&'static str, f64); 4] {
        [
            ("lqr.limits.body_accel", self.body_accel),
            ("lqr.limits.travel", self.travel),
            ("lqr.limits.tyre_defl", self.tyre_defl),
            ("lqr.limits.force", self.force),
        ]
    }
}

/// LQR weights: Q = diag(q), R = r (eq. 12–13), or output weighting by [`Limits`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LqrConfig {
    /// `state` (q and r, the paper's) or `output` (limits).
    pub weighting: Weighting,
    /// The diagonal of Q, one weight per state [x1, x2, x3, x4]; exactly 4 numbers.
    pub q: Vec<f64>,
    /// The control weight R.
    pub r: f64,
    /// The largest accepted values, for `weighting = "output"`.
    pub limits: Limits,
    /// `continuous` (CARE, the paper's) or `discrete` (DARE at `controller.sample_time`).
    pub design: Design,
    /// `full_state` (the paper's) or `sensors` (LQG: a Kalman filter on two sensors).
    pub measurement: Measurement,
}

impl Default for LqrConfig {
    fn default() -> Self {
        LqrConfig {
            weighting: Weighting::State,
            q: vec![1e10, 1e8, 1.0, 1.0],
            r: 1.0,
            limits: Limits::default(),
            design: Design::Continuous,
            measurement: Measurement::FullState,
        }
    }
}

/// One PID loop, C(s) = Kp + Ki/s + Kd·N·s/(s + N) (Simulink's parallel form). N = 0 is an ideal derivative.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidLoop {
    pub enabled: bool,
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Derivative filter coefficient N, rad/s; 0 means an ideal derivative.
    pub n: f64,
}

impl Default for PidLoop {
    fn default() -> Self {
        PidLoop {
            enabled: true,
            kp: 0.0,
            ki: 0.0,
            kd: 0.0,
            n: 100.0,
        }
    }
}

/// The two PID loops of Table 2: one on body displacement zs, one on suspension travel x1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidConfig {
    pub body: PidLoop,
    pub travel: PidLoop,
}

impl Default for PidConfig {
    fn default() -> Self {
        PidConfig {
            body: PidLoop {
                kp: 3.2e5,
                ki: 5.24e3,
                kd: 3.8e6,
                ..PidLoop::default()
            },
            travel: PidLoop {
                kp: 160.0,
                ki: 1.27e4,
                kd: 0.0,
                ..PidLoop::default()
            },
        }
    }
}

/// The shape of the road disturbance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RoadKind {
    /// zr = h/2·(1 − cos(2π(t − t0)/T)) for t0 ≤ t ≤ t0 + T, T = length / speed.
    Bump,
    /// zr = h for t ≥ t0.
    Step,
    /// A random road of ISO 8608 class `class` driven at `speed_kmh`, seeded by `seed` (see
    /// [`crate::core::road::iso8608_components`]); zero before t0. `height` and `length` are not used.
    Iso8608,
}

/// ISO 8608 road class: Gd(n0) = 16·4^k × 10⁻⁶ m³ at n0 = 0.1 cycles/m, k = 0 for A … 7 for H.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
pub enum RoadClass {
    A,
    B,
    #[default]
    C,
    D,
    E,
    F,
    G,
    H,
}

impl RoadClass {
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// k = 0 for A … 7 for H.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The class letter ("A" … "H").
    pub fn key(self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][self.index()]
    }

    /// Gd(n0) = 16·4^k × 10⁻⁶ m³, the class's displacement PSD at n0 = 0.1 cycles/m.
    pub fn gd_n0(self) -> f64 {
        16e-6 * 4f64.powi(self.index() as i32)
    }
}

/// The road profile. A step uses only `height` and `start`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Road {
    pub kind: RoadKind,
    /// m.
    pub height: f64,
    /// Bump length along the road, m. The paper gives none; 5 m is our choice.
    pub length: f64,
    /// Vehicle speed, km/h.
    pub speed_kmh: f64,
    /// Time the disturbance starts, s.
    pub start: f64,
    /// ISO 8608 class (only for `kind = "iso8608"`).
    pub class: RoadClass,
    /// Seed of the ISO 8608 road's random phases (only for `kind = "iso8608"`).
    pub seed: u64,
}

impl Default for Road {
    fn default() -> Self {
        Road {
            kind: RoadKind::Bump,
            height: 0.08,
            length: 5.0,
            speed_kmh: 72.0,
            start: 1.0,
            class: RoadClass::C,
            seed: 1,
        }
    }
}

/// Band-limited white noise added to the road, as Simulink's block makes it: Gaussian values of variance
/// `power / sample_time`, each held for `sample_time`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Noise {
    /// Noise power (the height of the PSD), m²·s.
    pub power: f64,
    /// Hold time of each value, s.
    pub sample_time: f64,
    /// Seed of the generator; the same seed gives the same sequence on every platform.
    pub seed: u64,
}

impl Default for Noise {
    fn default() -> Self {
        Noise {
            power: 1e-5,
            sample_time: 0.1,
            seed: 1,
        }
    }
}

/// A complete experiment: vehicle, controllers, road and simulation window.
///
/// Read and written through [`hardware::ScenarioRepr`], which is this struct with the stroke inside the
/// `vehicle` object (`vehicle.max_travel`), so that [`Vehicle`] stays the six parameters of Table 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "hardware::ScenarioRepr", into = "hardware::ScenarioRepr")]
pub struct Scenario {
    /// Schema version ([`CONFIG_VERSION`]).
    pub version: u32,
    /// The vehicle the controllers are designed for.
    pub vehicle: Vehicle,
    /// The plant's sprung mass is `(1 + e)·vehicle.sprung_mass`; controllers stay designed on the nominal one.
    pub sprung_mass_error: f64,
    pub lqr: LqrConfig,
    pub pid: PidConfig,
    pub road: Road,
    pub noise: Option<Noise>,
    /// Simulated time, s (the window is 0 … duration, both ends sampled).
    pub duration: f64,
    /// Time step, s.
    pub dt: f64,
    /// Settling band as a fraction of the response's scale (0.02 = 2 %).
    pub settling_band: f64,
    /// The digital controller (issue 12; the default is the continuous one).
    pub controller: Controller,
    /// The actuator's limit and lag (the default is ideal).
    pub actuator: Actuator,
    /// The sensors' noise, for `lqr.measurement = "sensors"`.
    pub sensors: Sensors,
    /// The stroke, m (config key `vehicle.max_travel`): |x1| beyond it is "beyond the stroke" (a
    /// figure and a flag; the model stays linear).
    pub max_travel: f64,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            version: CONFIG_VERSION,
            vehicle: Vehicle::default(),
            sprung_mass_error: 0.0,
            lqr: LqrConfig::default(),
            pid: PidConfig::default(),
            road: Road::default(),
            noise: None,
            duration: 5.0,
            dt: 0.001,
            settling_band: 0.02,
            controller: Controller::default(),
            actuator: Actuator::default(),
            sensors: Sensors::default(),
            max_travel: 0.1,
        }
    }
}

pub mod hardware;
mod json_path;
mod preset;
mod validate;

pub use hardware::{
    Actuator, Controller, Design, Measurement, Sensors, ACCEL_DENSITY, TRAVEL_DENSITY,
};
pub use preset::Preset;
pub use validate::config_slot;

#[cfg(test)]
mod tests;
