//! The presets: the paper's three scenarios and ours, each derived from the defaults.

use serde::{Deserialize, Serialize};

use super::{Noise, Road, RoadKind, Scenario, Vehicle};

/// The paper's three scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Section 3.2: the road bump on the nominal vehicle.
    Nominal,
    /// Section 3.3: the plant's sprung mass +20 % (about 281 kg), controllers designed for 234 kg.
    SprungMassPlus20,
    /// Section 3.4: the bump plus band-limited white noise (power 1e-5, sample time 0.1 s), 5 % band.
    WhiteNoise,
    /// Not the paper's: its vehicle, Q and R, with the PID tuned for the LQR's own cost on the random
    /// road (class C at 72 km/h) by `sprung tune-pid` (gains rounded to 4 digits).
    PidTuned,
    /// Not the paper's: its car with real hardware (issue 12). A digital controller sampling at 1 ms
    /// with one sample of computation delay; an actuator limited to ±2.5 kN with a first-order lag of
    /// τ = 1/(2π·10 Hz) (a 10 Hz bandwidth); the LQR reading a MEMS body accelerometer and an LVDT
    /// travel sensor through a Kalman filter, with the datasheet noise levels of
    /// [`super::Sensors::default`] (300 µg/√Hz and 10 µm RMS in 250 Hz).
    RealisticHardware,
    /// Not the paper's: the bus suspension of the Control Tutorials for MATLAB and Simulink (CTMS,
    /// "Suspension: System Modeling"): m1 = 2500 kg, m2 = 320 kg, k1 = 80 kN/m, b1 = 350 N·s/m,
    /// k2 = 500 kN/m, b2 = 15020 N·s/m, over the tutorial's 10 cm road step (here at t = 1 s, 10 s
    /// after it simulated). Controllers as the paper's.
    CtmsBus,
    /// Not the paper's: the quarter car of MathWorks' "Robust Control of an Active Suspension" example:
    /// 300 kg, 60 kg, 16 kN/m, 1000 N·s/m, 190 kN/m, no tyre damping, over the paper's bump.
    /// Controllers as the paper's.
    MathworksQuarterCar,
}

impl Preset {
    /// The paper's three scenarios, in its order (Tables 3–11; `sprung report` runs these).
    pub const PAPER: [Preset; 3] = [
        Preset::Nominal,
        Preset::SprungMassPlus20,
        Preset::WhiteNoise,
    ];

    /// Every preset, the paper's first (the page's preset buttons).
    pub const ALL: [Preset; 7] = [
        Preset::Nominal,
        Preset::SprungMassPlus20,
        Preset::WhiteNoise,
        Preset::PidTuned,
        Preset::RealisticHardware,
        Preset::CtmsBus,
        Preset::MathworksQuarterCar,
    ];

    /// The textbook benchmarks, shown with their published values (`present::benchmarks`).
    pub const BENCHMARKS: [Preset; 2] = [Preset::CtmsBus, Preset::MathworksQuarterCar];

    /// The key used in `paper_tables.json`, the CLI and the page.
    pub fn key(self) -> &'static str {
        match self {
            Preset::Nominal => "nominal",
            Preset::SprungMassPlus20 => "sprung_mass_plus_20",
            Preset::WhiteNoise => "white_noise",
            Preset::PidTuned => "pid_tuned",
            Preset::RealisticHardware => "realistic_hardware",
            Preset::CtmsBus => "ctms_bus",
            Preset::MathworksQuarterCar => "mathworks_quarter_car",
        }
    }

    /// A human title.
    pub fn title(self) -> &'static str {
        match self {
            Preset::Nominal => "Paper — nominal",
            Preset::SprungMassPlus20 => "Paper — sprung mass +20 %",
            Preset::WhiteNoise => "Paper — white noise",
            Preset::PidTuned => "PID — tuned",
            Preset::RealisticHardware => "Realistic hardware",
            Preset::CtmsBus => "CTMS bus",
            Preset::MathworksQuarterCar => "MathWorks quarter car",
        }
    }

    /// The preset named `key`, if any.
    pub fn from_key(key: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.key() == key)
    }

    /// The scenario of this preset, derived from the defaults.
    pub fn scenario(self) -> Scenario {
        let base = Scenario::default();
        match self {
            Preset::Nominal => base,
            Preset::SprungMassPlus20 => Scenario {
                sprung_mass_error: 0.2,
                ..base
            },
            Preset::WhiteNoise => Scenario {
                noise: Some(Noise::default()),
                settling_band: 0.05,
                ..base
            },
            Preset::PidTuned => {
                let mut s = base;
                (s.pid.body.kp, s.pid.body.ki, s.pid.body.kd) = (4518.0, 0.0, 3833.0);
                (s.pid.travel.kp, s.pid.travel.ki, s.pid.travel.kd) = (8865.0, 0.0, 0.0);
                s
            }
            Preset::RealisticHardware => {
                let mut s = base;
                s.controller.sample_time = 0.001;
                s.controller.delay = true;
                s.actuator.max_force = Some(2500.0);
                s.actuator.time_constant = 1.0 / (2.0 * std::f64::consts::PI * 10.0);
                s.lqr.measurement = super::Measurement::Sensors;
                s
            }
            Preset::CtmsBus => Scenario {
                vehicle: Vehicle {
                    sprung_mass: 2500.0,
                    unsprung_mass: 320.0,
                    suspension_stiffness: 80_000.0,
                    suspension_damping: 350.0,
                    tyre_stiffness: 500_000.0,
                    tyre_damping: 15_020.0,
                },
                road: Road {
                    kind: RoadKind::Step,
                    height: 0.1,
                    ..base.road
                },
                duration: 11.0,
                ..base
            },
            Preset::MathworksQuarterCar => Scenario {
                vehicle: Vehicle {
                    sprung_mass: 300.0,
                    unsprung_mass: 60.0,
                    suspension_stiffness: 16_000.0,
                    suspension_damping: 1_000.0,
                    tyre_stiffness: 190_000.0,
                    tyre_damping: 0.0,
                },
                ..base
            },
        }
    }

    /// The scenario of this preset built on `base`: every key in which the preset differs from the
    /// default scenario is set to the preset's value, and every other key keeps `base`'s value. On the
    /// default base this is exactly [`Preset::scenario`]. The keys are found by comparing the two
    /// scenarios' JSON, so a preset that sets any key (now or later) is applied whole.
    pub fn apply_to(self, base: &Scenario) -> Scenario {
        let (Ok(mut target), Ok(preset), Ok(default)) = (
            serde_json::to_value(base),
            serde_json::to_value(self.scenario()),
            serde_json::to_value(Scenario::default()),
        ) else {
            return self.scenario();
        };
        overlay_differences(&mut target, &preset, &default);
        // Every value came from a valid scenario of the same schema, so this reads back.
        serde_json::from_value(target).unwrap_or_else(|_| self.scenario())
    }

    /// The preset whose scenario equals `s`, if any.
    pub fn matching(s: &Scenario) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| &p.scenario() == s)
    }
}

/// Sets in `target` every leaf where `preset` differs from `default` (objects are walked key by key;
/// anything else, arrays and `null` included, is one leaf).
pub(super) fn overlay_differences(
    target: &mut serde_json::Value,
    preset: &serde_json::Value,
    default: &serde_json::Value,
) {
    use serde_json::Value;
    match (preset, default, &mut *target) {
        (Value::Object(p), Value::Object(d), Value::Object(t)) => {
            for (key, pv) in p {
                match (d.get(key), t.get_mut(key)) {
                    (Some(dv), Some(tv)) => overlay_differences(tv, pv, dv),
                    (None, _) | (_, None) => {
                        t.insert(key.clone(), pv.clone());
                    }
                }
            }
        }
        _ if preset != default => *target = preset.clone(),
        _ => {}
    }
}
