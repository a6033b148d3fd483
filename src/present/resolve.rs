//! How the page applies its controls when some of them are bad: apply what is valid, drop a field that
//! fails (it keeps its last good value) and report it, so that one bad box never blocks the other
//! controls. Pure, so that native tests reach it; the page supplies the two decisions that need its
//! state (whether a candidate is what is already shown, and running it).

use crate::core::scenario::Scenario;
use crate::error::{FieldError, Result};
use crate::present::controls::{self, Raw};

/// What came of one set of control values.
#[derive(Debug)]
pub enum Resolution<T> {
    /// The valid values make the scenario already shown: nothing to run.
    Unchanged,
    /// `scenario` (the valid values applied to the base) ran, giving `value`.
    Ran { scenario: Box<Scenario>, value: T },
    /// No candidate could be run.
    Failed,
}

/// The outcome and every message, in the order they arose.
#[derive(Debug)]
pub struct Resolved<T> {
    pub resolution: Resolution<T>,
    pub errors: Vec<FieldError>,
    /// The values not dropped: those applied to the scenario run (or found unchanged). It holds them
    /// all but the noise's settings while its noise is off ([`controls::reads::Reads::touch`]).
    pub kept: Vec<(String, Raw)>,
}

/// Applies `values` to `base`; a value that [`controls::apply`] or `run` rejects is dropped and the
/// next candidate tried. `errors` are messages found before (for example a box that is not a number).
/// A numerical failure that names no field among `values` (a group such as `lqr`, or none) drops
/// `last_edited`, the control the user changed last. Every retry drops at least one value, so there
/// are at most `values.len() + 1` candidates.
pub fn resolve<T>(
    base: &Scenario,
    mut values: Vec<(String, Raw)>,
    mut errors: Vec<FieldError>,
    last_edited: Option<&str>,
    mut unchanged: impl FnMut(&Scenario) -> bool,
    mut run: impl FnMut(&Scenario) -> Result<T>,
) -> Resolved<T> {
    let resolution = loop {
        let before = values.len();
        let candidate = match controls::apply(base, &values) {
            Ok(c) if unchanged(&c) => break Resolution::Unchanged,
            Ok(c) => c,
            Err(e) => {
                values.retain(|(p, _)| *p != e.field);
                errors.push(e);
                if values.len() == before {
                    break Resolution::Failed;
                }
                continue;
            }
        };
        match run(&candidate) {
            Ok(value) => {
                break Resolution::Ran {
                    scenario: Box::new(candidate),
                    value,
                }
            }
            Err(e) => {
                let is_ours = |f: &str| {
                    values
                        .iter()
                        .any(|(p, _)| p == f || p.starts_with(&format!("{f}.")))
                };
                let field = e
                    .field()
                    .filter(|f| is_ours(f))
                    .or_else(|| last_edited.map(str::to_string))
                    .unwrap_or_else(|| "config".into());
                errors.push(FieldError::new(field.clone(), e.to_string()));
                // Drop the field (or, for a group error like "lqr", the control edited last).
                let drop = if values.iter().any(|(p, _)| *p == field) {
                    field
                } else {
                    last_edited.unwrap_or_default().to_string()
                };
                values.retain(|(p, _)| *p != drop);
                if values.len() == before {
                    break Resolution::Failed;
                }
            }
        }
    };
    Resolved {
        resolution,
        errors,
        kept: values,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::analysis::Analysis;

    fn num(p: &str, v: f64) -> (String, Raw) {
        (p.to_string(), Raw::Number(v))
    }

    fn run(s: &Scenario) -> Result<f64> {
        Analysis::run(s).map(|a| a.scenario.vehicle.sprung_mass)
    }

    #[test]
    fn a_bad_box_is_dropped_and_the_rest_applied() {
        let base = Scenario::default();
        let values = vec![num("vehicle.sprung_mass", 300.0), num("lqr.r", -1.0)];
        let r = resolve(&base, values, Vec::new(), Some("lqr.r"), |_| false, run);
        match r.resolution {
            Resolution::Ran { scenario, value } => {
                assert_eq!(value, 300.0);
                assert_eq!(scenario.lqr.r, base.lqr.r);
            }
            other => panic!("expected a run, got {other:?}"),
        }
        assert_eq!(r.errors.len(), 1);
        assert_eq!(r.errors[0].field, "lqr.r");
        assert_eq!(r.kept, [num("vehicle.sprung_mass", 300.0)]);
        assert!(r.errors[0].message.contains("lqr.r"));
    }

    #[test]
    fn a_group_failure_drops_the_control_edited_last() {
        // q1 < 0 is named; a Q that is PSD but makes no stabilising solution names the group "lqr".
        let base = Scenario::default();
        let values = vec![num("vehicle.sprung_mass", 250.0), num("lqr.q.0", -5.0)];
        let r = resolve(&base, values, Vec::new(), Some("lqr.q.0"), |_| false, run);
        assert!(matches!(r.resolution, Resolution::Ran { value, .. } if value == 250.0));
        assert_eq!(r.errors[0].field, "lqr.q.0");
    }

    #[test]
    fn unchanged_and_failed_are_told_apart() {
        let base = Scenario::default();
        let same = resolve(
            &base,
            vec![num("vehicle.sprung_mass", base.vehicle.sprung_mass)],
            Vec::new(),
            None,
            |c| *c == base,
            run,
        );
        assert!(matches!(same.resolution, Resolution::Unchanged));
        assert!(same.errors.is_empty());
        // A failure that no value can be blamed for, with nothing edited: no candidate runs.
        let failed = resolve(
            &base,
            vec![num("vehicle.sprung_mass", 300.0)],
            Vec::new(),
            None,
            |_| false,
            |_| -> Result<()> { Err(crate::Error::NoStabilisingSolution { reason: "x".into() }) },
        );
        assert!(matches!(failed.resolution, Resolution::Failed));
        assert_eq!(failed.errors[0].field, "config");
    }

    #[test]
    fn every_retry_drops_a_value_so_it_ends() {
        // Every run fails and names the field of the first value left: n values dropped one by one,
        // then the base itself fails and nothing is left to drop (n + 1 candidates).
        let base = Scenario::default();
        let values: Vec<_> = (0..4).map(|i| num(&format!("lqr.q.{i}"), 2.0)).collect();
        let mut calls = 0;
        let r = resolve(
            &base,
            values,
            Vec::new(),
            None,
            |_| false,
            |s| -> Result<()> {
                calls += 1;
                let i = (0..4).find(|&i| s.lqr.q[i] == 2.0).unwrap_or(0);
                Err(crate::Error::QNotPsd {
                    index: i,
                    value: 2.0,
                })
            },
        );
        assert!(matches!(r.resolution, Resolution::Failed));
        assert_eq!(calls, 5);
        assert_eq!(r.errors.len(), 5);
        assert_eq!(r.errors[4].field, "config");
    }
}
