//! Reading, editing and validating a [`Scenario`]: every error names its key path.

use super::{RoadKind, Scenario, Vehicle, CONFIG_VERSION, MAX_STEPS};
use crate::error::{Error, Result};

/// `value`, or the error naming `field` when it is not finite (as [`positive`] and [`non_negative`]:
/// the one set of checks every section of the config is validated with).
pub(super) fn finite(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NotFinite {
            field: field.into(),
            value,
        })
    }
}

pub(super) fn positive(field: &str, value: f64) -> Result<f64> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NotPositive {
            field: field.into(),
            value,
        })
    }
}

pub(super) fn non_negative(field: &str, value: f64) -> Result<f64> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::Negative {
            field: field.into(),
            value,
        })
    }
}

/// The value at a config key path (`vehicle.sprung_mass`, `lqr.q.0`) in a config's JSON, as the JSON
/// pointer `/vehicle/sprung_mass` finds it (a `/` separates keys too, as it did when the path was
/// made that pointer), without a pointer's per-key unescaping (which allocates: most of the time a
/// page update spent reading its controls; no key holds `~` or `/`). An array index is a JSON
/// pointer's: digits without a leading 0 or sign.
pub fn config_slot<'v>(
    v: &'v mut serde_json::Value,
    path: &str,
) -> Option<&'v mut serde_json::Value> {
    use serde_json::Value;
    if path.contains('/') {
        return config_slot(v, &path.replace('/', "."));
    }
    path.split('.').try_fold(v, |v, key| match v {
        Value::Object(m) => m.get_mut(key),
        Value::Array(a) if !key.starts_with('+') && (key.len() == 1 || !key.starts_with('0')) => {
            a.get_mut(key.parse::<usize>().ok()?)
        }
        _ => None,
    })
}

impl Scenario {
    /// Reads a config from JSON, fills missing keys with the paper's defaults and validates it.
    pub fn from_json(text: &str) -> Result<Scenario> {
        let scenario = Self::from_json_unchecked(text)?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Reads a config from JSON without validating the numbers (types, keys and lengths are still checked).
    pub fn from_json_unchecked(text: &str) -> Result<Scenario> {
        let mut de = serde_json::Deserializer::from_str(text);
        let scenario =
            <Scenario as serde::Deserialize>::deserialize(&mut de).map_err(|e| Error::Parse {
                field: path_name(&super::json_path::error_path(text, &e)),
                message: e.to_string(),
            })?;
        de.end().map_err(|e| Error::Parse {
            field: "config".into(),
            message: e.to_string(),
        })?;
        Ok(scenario)
    }

    /// A copy with the config's top-level keys `keys` (`vehicle`, `lqr`, `dt`, …) read from the
    /// config JSON `text`, which need hold only those: read by [`Scenario::from_json_unchecked`] (one
    /// deserializer, the same errors and key paths), the other keys kept.
    pub fn with_keys_json(&self, text: &str, keys: &[&str]) -> Result<Scenario> {
        let read = Self::from_json_unchecked(text)?;
        let mut s = self.clone();
        for key in keys {
            // Every key of the config (a test reads each one; see `ScenarioRepr`).
            match *key {
                "version" => s.version = read.version,
                "vehicle" => (s.vehicle, s.max_travel) = (read.vehicle, read.max_travel),
                "sprung_mass_error" => s.sprung_mass_error = read.sprung_mass_error,
                "lqr" => s.lqr = read.lqr.clone(),
                "pid" => s.pid = read.pid,
                "road" => s.road = read.road,
                "noise" => s.noise = read.noise,
                "duration" => s.duration = read.duration,
                "dt" => s.dt = read.dt,
                "settling_band" => s.settling_band = read.settling_band,
                "controller" => s.controller = read.controller,
                "actuator" => s.actuator = read.actuator,
                "sensors" => s.sensors = read.sensors,
                _ => {
                    return Err(Error::Parse {
                        field: (*key).into(),
                        message: "is not a config key".into(),
                    })
                }
            }
        }
        Ok(s)
    }

    /// The config as pretty JSON, every key written out (what "Export config" saves).
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The plant's sprung mass, `(1 + sprung_mass_error)·vehicle.sprung_mass`.
    pub fn plant_vehicle(&self) -> Vehicle {
        Vehicle {
            sprung_mass: self.vehicle.sprung_mass * (1.0 + self.sprung_mass_error),
            ..self.vehicle
        }
    }

    /// A copy with the number at config key path `path` (for example `lqr.q.0`,
    /// `lqr.limits.body_accel`, `vehicle.sprung_mass`) set to `value`, validated. The error names
    /// the key.
    pub fn with_number(&self, path: &str, value: f64) -> Result<Scenario> {
        match self.with_slot(path, value) {
            Some(result) => result,
            None => self.with_number_by_json(path, value),
        }
    }

    /// [`Scenario::with_number`] for the keys of [`Scenario::number_slot`] (every slider's but the
    /// noise's, the keys the trade-off map and the pole loci sweep): set in place and validated. The
    /// JSON round trip of [`Scenario::with_number_by_json`] gives the same scenario (a float reads
    /// back to the bit) and the same errors, at about a hundredth of the cost. `None` for any other
    /// key.
    pub(super) fn with_slot(&self, path: &str, value: f64) -> Option<Result<Scenario>> {
        let mut s = self.clone();
        let slot = s.number_slot(path)?;
        if !value.is_finite() {
            return Some(Err(Error::NotFinite {
                field: path.into(),
                value,
            }));
        }
        *slot = value;
        Some(s.validate().map(|()| s))
    }

    /// The float at config key `path`, for the keys of a plain float: the vehicle's, the LQR's
    /// weights and limits, the PID gains and filters, the bump's, the hardware's and the times'. `None`
    /// for any other key (an integer, an option such as the noise's or the force limit, a word, or no
    /// key).
    pub(crate) fn number_slot(&mut self, path: &str) -> Option<&mut f64> {
        Some(match path {
            "lqr.q.0" => self.lqr.q.get_mut(0)?,
            "lqr.q.1" => self.lqr.q.get_mut(1)?,
            "lqr.q.2" => self.lqr.q.get_mut(2)?,
            "lqr.q.3" => self.lqr.q.get_mut(3)?,
            "lqr.r" => &mut self.lqr.r,
            "lqr.limits.body_accel" => &mut self.lqr.limits.body_accel,
            "lqr.limits.travel" => &mut self.lqr.limits.travel,
            "lqr.limits.tyre_defl" => &mut self.lqr.limits.tyre_defl,
            "lqr.limits.force" => &mut self.lqr.limits.force,
            "vehicle.sprung_mass" => &mut self.vehicle.sprung_mass,
            "vehicle.unsprung_mass" => &mut self.vehicle.unsprung_mass,
            "vehicle.suspension_stiffness" => &mut self.vehicle.suspension_stiffness,
            "vehicle.suspension_damping" => &mut self.vehicle.suspension_damping,
            "vehicle.tyre_stiffness" => &mut self.vehicle.tyre_stiffness,
            "vehicle.tyre_damping" => &mut self.vehicle.tyre_damping,
            "vehicle.max_travel" => &mut self.max_travel,
            "sprung_mass_error" => &mut self.sprung_mass_error,
            "pid.body.kp" => &mut self.pid.body.kp,
            "pid.body.ki" => &mut self.pid.body.ki,
            "pid.body.kd" => &mut self.pid.body.kd,
            "pid.body.n" => &mut self.pid.body.n,
            "pid.travel.kp" => &mut self.pid.travel.kp,
            "pid.travel.ki" => &mut self.pid.travel.ki,
            "pid.travel.kd" => &mut self.pid.travel.kd,
            "pid.travel.n" => &mut self.pid.travel.n,
            "road.height" => &mut self.road.height,
            "road.length" => &mut self.road.length,
            "road.speed_kmh" => &mut self.road.speed_kmh,
            "road.start" => &mut self.road.start,
            "controller.sample_time" => &mut self.controller.sample_time,
            "actuator.time_constant" => &mut self.actuator.time_constant,
            "sensors.body_accel_noise" => &mut self.sensors.body_accel_noise,
            "sensors.travel_noise" => &mut self.sensors.travel_noise,
            "duration" => &mut self.duration,
            "dt" => &mut self.dt,
            "settling_band" => &mut self.settling_band,
            _ => return None,
        })
    }

    /// [`Scenario::with_number`] for any key: through the config's JSON, so that every numeric key
    /// (and only those) can be set.
    pub(super) fn with_number_by_json(&self, path: &str, value: f64) -> Result<Scenario> {
        let mut v = serde_json::to_value(self).map_err(|e| Error::Parse {
            field: path.into(),
            message: e.to_string(),
        })?;
        match config_slot(&mut v, path) {
            Some(slot)
                if slot.is_u64() && value >= 0.0 && value.fract() == 0.0 && value < 9.0e15 =>
            {
                *slot = serde_json::Value::from(value as u64);
            }
            Some(slot) if slot.is_number() => {
                *slot = serde_json::Number::from_f64(value)
                    .map(serde_json::Value::Number)
                    .ok_or_else(|| Error::NotFinite {
                        field: path.into(),
                        value,
                    })?;
            }
            _ => {
                return Err(Error::Parse {
                    field: path.into(),
                    message: "is not a numeric config key".into(),
                })
            }
        }
        // Read back through the text reader of `from_json_unchecked`, not from the `Value`: one
        // deserializer for every way in keeps the page's wasm small (a second one is ~90 KB).
        let s = Scenario::from_json_unchecked(&v.to_string()).map_err(|e| match e {
            Error::Parse { message, .. } => {
                let message = match message.rfind(" at line ") {
                    Some(i) => message[..i].to_string(),
                    None => message,
                };
                Error::Parse {
                    field: path.into(),
                    message,
                }
            }
            other => other,
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Number of time steps, `round(duration / dt)`; the window has one more sample than steps.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt).round() as usize
    }

    /// Checks every number; the error names the offending key.
    pub fn validate(&self) -> Result<()> {
        if self.version == 0 || self.version > CONFIG_VERSION {
            return Err(Error::OutOfRange {
                field: "version".into(),
                value: self.version as f64,
                range: format!("between 1 and {CONFIG_VERSION}"),
            });
        }
        let v = &self.vehicle;
        positive("vehicle.sprung_mass", v.sprung_mass)?;
        positive("vehicle.unsprung_mass", v.unsprung_mass)?;
        non_negative("vehicle.suspension_stiffness", v.suspension_stiffness)?;
        non_negative("vehicle.suspension_damping", v.suspension_damping)?;
        positive("vehicle.tyre_stiffness", v.tyre_stiffness)?;
        non_negative("vehicle.tyre_damping", v.tyre_damping)?;
        let e = finite("sprung_mass_error", self.sprung_mass_error)?;
        if e <= -1.0 || e > 10.0 {
            return Err(Error::OutOfRange {
                field: "sprung_mass_error".into(),
                value: e,
                range: "greater than -1 (−100 %) and at most 10 (+1000 %)".into(),
            });
        }
        if self.lqr.q.len() != 4 {
            return Err(Error::Parse {
                field: "lqr.q".into(),
                message: format!(
                    "needs exactly 4 weights (one per state), got {}",
                    self.lqr.q.len()
                ),
            });
        }
        // The keys as constants: validation runs once per design of a sweep, and formatting them
        // cost more than the checks.
        const Q_KEYS: [&str; 4] = ["lqr.q.0", "lqr.q.1", "lqr.q.2", "lqr.q.3"];
        for (i, (&q, key)) in self.lqr.q.iter().zip(Q_KEYS).enumerate() {
            finite(key, q)?;
            if q < 0.0 {
                return Err(Error::QNotPsd { index: i, value: q });
            }
        }
        positive("lqr.r", self.lqr.r)?;
        for (key, value) in self.lqr.limits.entries() {
            positive(key, value)?;
        }
        const PID_KEYS: [[&str; 4]; 2] = [
            ["pid.body.kp", "pid.body.ki", "pid.body.kd", "pid.body.n"],
            [
                "pid.travel.kp",
                "pid.travel.ki",
                "pid.travel.kd",
                "pid.travel.n",
            ],
        ];
        for (l, [kp, ki, kd, n]) in [&self.pid.body, &self.pid.travel].into_iter().zip(PID_KEYS) {
            finite(kp, l.kp)?;
            finite(ki, l.ki)?;
            finite(kd, l.kd)?;
            non_negative(n, l.n)?;
        }
        let r = &self.road;
        finite("road.height", r.height)?;
        non_negative("road.start", r.start)?;
        if r.kind == RoadKind::Bump {
            positive("road.length", r.length)?;
            positive("road.speed_kmh", r.speed_kmh)?;
        } else if r.kind == RoadKind::Iso8608 {
            finite("road.length", r.length)?;
            positive("road.speed_kmh", r.speed_kmh)?;
        } else {
            finite("road.length", r.length)?;
            finite("road.speed_kmh", r.speed_kmh)?;
        }
        if let Some(n) = &self.noise {
            non_negative("noise.power", n.power)?;
            let ts = positive("noise.sample_time", n.sample_time)?;
            // The generator draws values of variance power / sample_time: it must be a finite number.
            let variance = n.power / ts;
            if !variance.is_finite() {
                return Err(Error::OutOfRange {
                    field: "noise.power".into(),
                    value: n.power,
                    range: format!(
                        "such that noise.power / noise.sample_time (the variance) is finite, with noise.sample_time = {ts:e} s"
                    ),
                });
            }
            // One Gaussian is drawn per hold interval, so bound their number as the steps are bounded.
            if self.duration / ts > MAX_STEPS as f64 {
                return Err(Error::OutOfRange {
                    field: "noise.sample_time".into(),
                    value: ts,
                    range: format!(
                        "at least duration / {MAX_STEPS} = {:e} s",
                        self.duration / MAX_STEPS as f64
                    ),
                });
            }
        }
        let duration = positive("duration", self.duration)?;
        let dt = positive("dt", self.dt)?;
        if dt > duration {
            return Err(Error::OutOfRange {
                field: "dt".into(),
                value: dt,
                range: format!("at most the duration ({duration} s)"),
            });
        }
        let steps = duration / dt;
        if steps > MAX_STEPS as f64 {
            return Err(Error::TooManySteps {
                duration,
                dt,
                steps: steps.round(),
                max: MAX_STEPS,
            });
        }
        let band = finite("settling_band", self.settling_band)?;
        if band <= 0.0 || band >= 1.0 {
            return Err(Error::OutOfRange {
                field: "settling_band".into(),
                value: band,
                range: "between 0 and 1 (exclusive)".into(),
            });
        }
        self.validate_hardware()
    }
}

/// serde_path_to_error's way of writing a path ([`super::json_path`] writes it so) as the config's
/// errors name keys: `.` for the root becomes `config`, and `lqr.q[3]` becomes `lqr.q.3`.
fn path_name(path: &str) -> String {
    if path.is_empty() || path == "." {
        return "config".into();
    }
    path.replace('[', ".").replace(']', "")
}
