//! The page's "Hardware" group of controls (issue 12), each named by its config key path like every
//! other control ([`crate::present::controls`]).
//!
//! The sample time is a linear slider in steps of 1 ms so that its stops are whole multiples of the
//! default time step; its 0 is the continuous controller. The force limit is a log slider whose lowest
//! stop, 0, means no limit (`actuator.max_force = null`, see [`crate::present::controls::NULL_AT_ZERO`]).

use crate::present::controls::{check, lin, log, Kind, Spec};

/// How the LQR gain is designed (`lqr.design`).
pub const DESIGNS: &[(&str, &str)] = &[
    ("continuous", "continuous (CARE, emulated)"),
    ("discrete", "discrete (DARE at Ts)"),
];

/// What the LQR reads (`lqr.measurement`).
pub const MEASUREMENTS: &[(&str, &str)] = &[
    ("full_state", "every state (ideal)"),
    ("sensors", "accelerometer + travel sensor (LQG)"),
];

/// The group, in page order.
pub static SPECS: &[Spec] = &[
    lin(
        "controller.sample_time",
        "sample time Ts (0: continuous)",
        "s",
        0.0,
        0.02,
        0.001,
    ),
    check("controller.delay", "one-sample delay"),
    log(
        "actuator.max_force",
        "max force (0: none)",
        "N",
        2.0,
        4.5,
        true,
    ),
    log(
        "actuator.time_constant",
        "actuator lag τ",
        "s",
        -4.0,
        -0.5,
        true,
    ),
    lin("vehicle.max_travel", "stroke ±", "m", 0.01, 0.3, 0.005),
    Spec {
        path: "lqr.design",
        label: "LQR design",
        unit: "",
        kind: Kind::Select(DESIGNS),
    },
    Spec {
        path: "lqr.measurement",
        label: "LQR reads",
        unit: "",
        kind: Kind::Select(MEASUREMENTS),
    },
    log(
        "sensors.body_accel_noise",
        "accelerometer noise",
        "(m/s²)²/Hz",
        -10.0,
        -2.0,
        false,
    ),
    log(
        "sensors.travel_noise",
        "travel sensor noise",
        "m²/Hz",
        -16.0,
        -8.0,
        false,
    ),
];
