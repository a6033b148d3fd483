//! The model and its analysis: the scenario, the plant, the closed loops, the LQR design, roads,
//! exact simulation and every figure computed from it. Nothing here formats or draws.

pub mod analysis;
pub mod bound;
pub mod closed_loop;
pub mod comfort;
pub mod digital;
pub mod estimator;
pub mod figures;
pub mod freq;
pub mod hardware;
pub(crate) mod lanes;
pub mod locus;
pub mod lqr;
pub mod metrics;
pub mod plant;
pub mod poles;
pub mod random_road;
pub mod road;
pub mod sampled;
pub mod scenario;
pub mod simulate;
pub mod sweep;
pub mod tradeoff;
pub mod tune;

use serde::Serialize;

/// The three suspensions, in the order used everywhere (columns, colours, tables).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Suspension {
    Passive,
    Pid,
    Lqr,
}

impl Suspension {
    pub const ALL: [Suspension; 3] = [Suspension::Passive, Suspension::Pid, Suspension::Lqr];

    /// The key used in CSV columns and JSON (`passive`, `pid`, `lqr`).
    pub fn key(self) -> &'static str {
        match self {
            Suspension::Passive => "passive",
            Suspension::Pid => "pid",
            Suspension::Lqr => "lqr",
        }
    }

    /// A human label.
    pub fn label(self) -> &'static str {
        match self {
            Suspension::Passive => "Passive",
            Suspension::Pid => "PID active",
            Suspension::Lqr => "LQR active",
        }
    }

    pub fn index(self) -> usize {
        self as usize
    }
}

/// The five simulated outputs, in column order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Output {
    Travel,
    BodyAccel,
    BodyDisp,
    TyreDefl,
    Force,
}

impl Output {
    pub const ALL: [Output; 5] = [
        Output::Travel,
        Output::BodyAccel,
        Output::BodyDisp,
        Output::TyreDefl,
        Output::Force,
    ];

    /// The three outputs of the paper's tables and pole-zero maps.
    pub const PAPER: [Output; 3] = [Output::Travel, Output::BodyAccel, Output::BodyDisp];

    /// Column key (`travel`, `body_accel`, `body_disp`, `tyre_defl`, `force`).
    pub fn key(self) -> &'static str {
        match self {
            Output::Travel => "travel",
            Output::BodyAccel => "body_accel",
            Output::BodyDisp => "body_disp",
            Output::TyreDefl => "tyre_defl",
            Output::Force => "force",
        }
    }

    pub fn from_key(key: &str) -> Option<Output> {
        Output::ALL.into_iter().find(|o| o.key() == key)
    }

    pub fn label(self) -> &'static str {
        match self {
            Output::Travel => "Suspension travel",
            Output::BodyAccel => "Body acceleration",
            Output::BodyDisp => "Body displacement",
            Output::TyreDefl => "Tyre deflection",
            Output::Force => "Actuator force",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Output::BodyAccel => "m/s²",
            Output::Force => "N",
            _ => "m",
        }
    }

    pub fn index(self) -> usize {
        self as usize
    }
}
