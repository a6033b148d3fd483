//! # Sprung
//!
//! An active-suspension lab: a passive, a PID-controlled and an LQR-controlled quarter car (Karahan's
//! study) over a road bump, computed exactly.
//!
//! The pure core, in the order data flows through it:
//! - [`scenario`]: the one config type, its defaults (the paper's) and validation;
//! - [`model`]: the quarter car of eq. (4);
//! - [`riccati`] and [`lqr`]: the continuous Riccati equation and the LQR gain;
//! - [`closed_loop`]: each suspension (passive, PID, LQR) as one LTI system driven by the road;
//! - [`lti`]: eigenvalues, exact discretisation, invariant zeros;
//! - [`road`] and [`rng`]: road profiles and seeded band-limited white noise;
//! - [`simulate`]: exact time responses;
//! - [`metrics`]: rise, peak, settling and whole-window figures;
//! - [`poles`]: poles, damping and zeros;
//! - [`analysis`]: the whole pipeline, with a cache that redoes only what a change needs;
//! - [`report`]: our figures beside the paper's Tables 3–11;
//! - [`freq`], [`comfort`], [`sweep`]: frequency response, ISO 2631 comfort and road holding, robustness;
//! - [`charts`]: drawing on any plotters backend (canvas on the page, SVG in tests);
//! - [`views`]: the page's extra views (frequency, robustness, animation) as pure logic;
//! - [`controls`]: the page's controls as config key paths (pure, so it is tested natively);
//! - [`permalink`]: a scenario as a compact URL fragment, and back;
//! - [`cli`]: the `sprung` command line (the binary is a thin wrapper).
//!
//! The `web` module (wasm32 only) wires the page to this core.

pub mod analysis;
pub mod charts;
pub mod cli;
pub mod closed_loop;
pub mod comfort;
pub mod controls;
pub mod error;
pub mod freq;
pub mod lqr;
pub mod lti;
pub mod metrics;
pub mod model;
pub mod permalink;
pub mod poles;
pub mod report;
pub mod riccati;
pub mod rng;
pub mod road;
pub mod scenario;
pub mod simulate;
pub mod sweep;
pub mod views;

#[cfg(target_arch = "wasm32")]
pub mod web;

pub use analysis::{Analysis, Engine, Job};
pub use closed_loop::{Output, Suspension};
pub use error::{Error, Result};
pub use scenario::{Preset, Scenario};
