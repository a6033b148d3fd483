//! What the page knows of its controls between updates, so that an update reads only the controls
//! that an event touched and applies only the values the scenario does not hold yet.
//!
//! A slider move used to read all ~60 controls from the DOM (a call across the wasm boundary each,
//! and a string for a select) and apply all of them to the scenario (a path lookup each), to change
//! one value. Now each control has a slot: its last read, whether an event touched it since
//! (`stale`), and whether the scenario the next update starts from holds that read (`applied`). A
//! value that the scenario already holds changes nothing when applied, so leaving it out gives the
//! same scenario; a box that is not a number is remembered, so it is reported on every update, as
//! when every box was read.

use super::Raw;

/// A control's value as read from its element.
#[derive(Debug, Clone, PartialEq)]
pub enum Read {
    Value(Raw),
    /// A number box whose text is not a finite number.
    NotANumber,
}

#[derive(Debug)]
struct Slot {
    path: &'static str,
    read: Option<Read>,
    stale: bool,
    applied: bool,
}

/// The slots of the page's controls, in a fixed order (the page's list of value elements).
#[derive(Debug)]
pub struct Reads {
    slots: Vec<Slot>,
}

/// Whether two reads are the same value to the bit (a number's sign of zero included).
fn same(a: &Read, b: &Read) -> bool {
    match (a, b) {
        (Read::Value(Raw::Number(x)), Read::Value(Raw::Number(y))) => x.to_bits() == y.to_bits(),
        _ => a == b,
    }
}

impl Reads {
    /// The controls `paths`, every one still to be read.
    pub fn new(paths: impl IntoIterator<Item = &'static str>) -> Reads {
        Reads {
            slots: paths
                .into_iter()
                .map(|path| Slot {
                    path,
                    read: None,
                    stale: true,
                    applied: false,
                })
                .collect(),
        }
    }

    /// An event touched control `path` (a slider and its number box share it): read it again. The
    /// noise's switch also makes its settings pending: while the noise is off the scenario holds none
    /// of them (it has no noise), so switching it on applies them again, as the boxes show them.
    pub fn touch(&mut self, path: &str) {
        for s in &mut self.slots {
            if s.path == path {
                s.stale = true;
            } else if path == "noise" && s.path.starts_with("noise.") {
                s.applied = false;
            }
        }
    }

    /// The controls were written from a scenario (a preset, a link, an import, or the settings put
    /// back): read every one again, and apply every one to the next update's base.
    pub fn forget(&mut self) {
        for s in &mut self.slots {
            s.stale = true;
            s.applied = false;
        }
    }

    /// The controls to read from the DOM, by index; reading them is `record`'s.
    pub fn stale(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.slots.len()).filter(|&i| self.slots[i].stale)
    }

    /// Control `i` reads `read`. A read the same to the bit as the last stays applied.
    pub fn record(&mut self, i: usize, read: Read) {
        let Some(s) = self.slots.get_mut(i) else {
            return;
        };
        s.stale = false;
        if !s.read.as_ref().is_some_and(|r| same(r, &read)) {
            s.read = Some(read);
            s.applied = false;
        }
    }

    /// What the next update applies: the values that the base may not hold, as (path, value), and
    /// the controls whose text is not a number, both in the slots' order.
    pub fn pending(&self) -> (Vec<(String, Raw)>, Vec<String>) {
        let mut values = Vec::new();
        let mut bad = Vec::new();
        for s in &self.slots {
            match &s.read {
                Some(Read::Value(v)) if !s.applied => values.push((s.path.to_string(), v.clone())),
                Some(Read::NotANumber) => bad.push(s.path.to_string()),
                _ => {}
            }
        }
        (values, bad)
    }

    /// The base of the next update holds `kept` (the values an update applied and did not drop).
    pub fn settle(&mut self, kept: &[(String, Raw)]) {
        for s in &mut self.slots {
            if !s.stale && kept.iter().any(|(p, _)| p == s.path) {
                s.applied = true;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(x: f64) -> Read {
        Read::Value(Raw::Number(x))
    }

    fn reads() -> Reads {
        let mut r = Reads::new(["a", "b", "c"]);
        for (i, v) in [1.0, 2.0, 3.0].into_iter().enumerate() {
            r.record(i, num(v));
        }
        r
    }

    #[test]
    fn the_first_update_reads_and_applies_every_control() {
        let mut r = Reads::new(["a", "b", "c"]);
        assert_eq!(r.stale().collect::<Vec<_>>(), [0, 1, 2]);
        r.record(0, num(1.0));
        r.record(1, Read::NotANumber);
        r.record(2, Read::Value(Raw::Text("x".into())));
        assert_eq!(r.stale().count(), 0);
        let (values, bad) = r.pending();
        assert_eq!(
            values,
            [
                ("a".to_string(), Raw::Number(1.0)),
                ("c".to_string(), Raw::Text("x".into()))
            ]
        );
        assert_eq!(bad, ["b"]);
    }

    #[test]
    fn a_settled_value_is_applied_once_and_a_touched_one_read_again() {
        let mut r = reads();
        let (values, _) = r.pending();
        r.settle(&values);
        assert_eq!(r.pending(), (vec![], vec![]));
        r.touch("b");
        assert_eq!(r.stale().collect::<Vec<_>>(), [1]);
        // Read again with the same value: still applied.
        r.record(1, num(2.0));
        assert_eq!(r.pending(), (vec![], vec![]));
        r.touch("b");
        r.record(1, num(5.0));
        assert_eq!(r.pending().0, [("b".to_string(), Raw::Number(5.0))]);
        // Dropped by the update (not kept): still pending at the next.
        r.settle(&[]);
        assert_eq!(r.pending().0, [("b".to_string(), Raw::Number(5.0))]);
    }

    #[test]
    fn a_sign_of_zero_is_a_change() {
        let mut r = Reads::new(["a"]);
        r.record(0, num(0.0));
        r.settle(&[("a".into(), Raw::Number(0.0))]);
        r.touch("a");
        r.record(0, num(-0.0));
        assert_eq!(r.pending().0.len(), 1);
    }

    #[test]
    fn a_box_that_is_not_a_number_is_reported_until_it_is_one() {
        let mut r = reads();
        let (values, _) = r.pending();
        r.settle(&values);
        r.touch("c");
        r.record(2, Read::NotANumber);
        assert_eq!(r.pending(), (vec![], vec!["c".to_string()]));
        // Another control moves: the bad box is still reported.
        r.touch("a");
        r.record(0, num(7.0));
        assert_eq!(
            r.pending(),
            (
                vec![("a".to_string(), Raw::Number(7.0))],
                vec!["c".to_string()]
            )
        );
        r.touch("c");
        r.record(2, num(3.0));
        // 3 was applied before the box went bad, but the bad read replaced it: applied again.
        assert_eq!(r.pending().1, Vec::<String>::new());
        assert!(r.pending().0.contains(&("c".to_string(), Raw::Number(3.0))));
    }

    #[test]
    fn forgetting_reads_and_applies_everything_again() {
        let mut r = reads();
        let (values, _) = r.pending();
        r.settle(&values);
        r.forget();
        assert_eq!(r.stale().count(), 3);
        for (i, v) in [1.0, 2.0, 3.0].into_iter().enumerate() {
            r.record(i, num(v));
        }
        assert_eq!(r.pending().0.len(), 3);
    }

    #[test]
    fn a_value_touched_again_before_it_settles_stays_pending() {
        // Read, sent to an update, then touched before the update settles (an event in between):
        // it is read again before it counts as applied.
        let mut r = reads();
        let (values, _) = r.pending();
        r.touch("a");
        r.settle(&values);
        assert_eq!(r.pending().0.len(), 1);
        assert_eq!(r.stale().collect::<Vec<_>>(), [0]);
    }

    /// The page's update, natively: the pending values resolved on `base` (every run succeeds), and
    /// the kept ones settled.
    fn update(
        r: &mut Reads,
        base: &crate::core::scenario::Scenario,
    ) -> crate::core::scenario::Scenario {
        let (values, _) = r.pending();
        let out = crate::present::resolve::resolve(
            base,
            values,
            Vec::new(),
            None,
            |c| c == base,
            |_| Ok(()),
        );
        r.settle(&out.kept);
        match out.resolution {
            crate::present::resolve::Resolution::Ran { scenario, .. } => *scenario,
            _ => base.clone(),
        }
    }

    #[test]
    fn the_noise_switched_off_and_on_again_takes_the_settings_its_boxes_show() {
        // Noise on at a power of 1e-4; off; the power moved while off; on again: the scenario has
        // the power the box shows, not the default's (the scenario held no noise in between).
        let mut r = Reads::new(["noise", "noise.power"]);
        let mut s = crate::core::scenario::Scenario::default();
        r.record(0, Read::Value(Raw::Bool(true)));
        r.record(1, num(1e-4));
        s = update(&mut r, &s);
        assert_eq!(s.noise.map(|n| n.power), Some(1e-4));
        r.touch("noise");
        r.record(0, Read::Value(Raw::Bool(false)));
        s = update(&mut r, &s);
        assert!(s.noise.is_none());
        r.touch("noise.power");
        r.record(1, num(3e-4));
        s = update(&mut r, &s);
        assert!(s.noise.is_none());
        r.touch("noise");
        r.record(0, Read::Value(Raw::Bool(true)));
        s = update(&mut r, &s);
        assert_eq!(s.noise.map(|n| n.power), Some(3e-4));
        // And back on without a move while off.
        r.touch("noise");
        r.record(0, Read::Value(Raw::Bool(false)));
        s = update(&mut r, &s);
        r.touch("noise");
        r.record(0, Read::Value(Raw::Bool(true)));
        s = update(&mut r, &s);
        assert_eq!(s.noise.map(|n| n.power), Some(3e-4));
    }

    #[test]
    fn an_unknown_index_or_path_is_ignored() {
        let mut r = reads();
        r.record(9, num(1.0));
        r.touch("z");
        assert_eq!(r.stale().count(), 0);
    }
}
