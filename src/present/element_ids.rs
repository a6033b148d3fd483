//! The page's elements that the code finds by id, in one table (the canvases have theirs,
//! [`crate::present::chart_ids`]; the controls are named by their config path,
//! [`crate::present::controls`]). The markup ([`crate::present::markup`]) writes each id from
//! [`ElementId::id`] and the page finds the element with [`ElementId::selector`], so that an id is
//! spelt once.

/// An element of the page shell with an id the code uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ElementId {
    /// The hidden file chooser of "Import config".
    ImportFile,
    /// The line that reports on links, imports and downloads.
    Share,
    /// The status line, with the timings of the last update in its `data-*` attributes.
    Status,
    /// The summary of the messages.
    Error,
    /// The output select of the pole-zero map.
    PzOutput,
    /// The view select of the pole-zero map.
    PzView,
    /// The output select of the frequency response.
    FreqOutput,
    /// The progress of the robustness sweep.
    RobustProgress,
    /// The animation's play/pause button.
    Play,
    /// The animation's speed select.
    Speed,
    /// The animation's time slider.
    Scrubber,
    /// The animation's time.
    AnimTime,
    /// The x-axis weight select of the trade-off map.
    TradeoffX,
    /// The y-axis weight select of the trade-off map.
    TradeoffY,
    /// The progress of the trade-off map.
    TradeoffProgress,
    /// The tooltip of the hovered design of the trade-off map.
    TradeoffTip,
    /// The readout of the hovered pole of the pole-zero map.
    PoleReadout,
    /// The stability badges.
    Badges,
    /// The comfort and road-holding row.
    Comfort,
    /// The random-road figures table.
    RandomRoad,
    /// The hardware row: time at the force limit, beyond the stroke, off the road (issue 12).
    Hardware,
    /// The figures table.
    Metrics,
    /// The "Cost on a random road" panel.
    CostPanel,
    /// The Tune PID button, its Cancel button and its progress line.
    TunePid,
    TuneCancel,
    TuneProgress,
    Lessons,
    LessonsList,
    LessonsToggle,
    PresentToggle,
    Benchmark,
    ViewPanel,
}

impl ElementId {
    /// Every element of the table, in page order.
    pub const ALL: [ElementId; 32] = [
        ElementId::ImportFile,
        ElementId::Share,
        ElementId::Status,
        ElementId::Error,
        ElementId::PzOutput,
        ElementId::PzView,
        ElementId::FreqOutput,
        ElementId::RobustProgress,
        ElementId::Play,
        ElementId::Speed,
        ElementId::Scrubber,
        ElementId::AnimTime,
        ElementId::TradeoffX,
        ElementId::TradeoffY,
        ElementId::TradeoffProgress,
        ElementId::TradeoffTip,
        ElementId::PoleReadout,
        ElementId::Badges,
        ElementId::Comfort,
        ElementId::RandomRoad,
        ElementId::Hardware,
        ElementId::Metrics,
        ElementId::CostPanel,
        ElementId::TunePid,
        ElementId::TuneCancel,
        ElementId::TuneProgress,
        ElementId::Lessons,
        ElementId::LessonsList,
        ElementId::LessonsToggle,
        ElementId::PresentToggle,
        ElementId::Benchmark,
        ElementId::ViewPanel,
    ];

    /// The element id.
    pub fn id(self) -> &'static str {
        match self {
            ElementId::ImportFile => "import-file",
            ElementId::Share => "share",
            ElementId::Status => "status",
            ElementId::Error => "error",
            ElementId::PzOutput => "pz-output",
            ElementId::PzView => "pz-view",
            ElementId::FreqOutput => "freq-output",
            ElementId::RobustProgress => "robust-progress",
            ElementId::Play => "play",
            ElementId::Speed => "speed",
            ElementId::Scrubber => "scrubber",
            ElementId::AnimTime => "anim-time",
            ElementId::TradeoffX => "tradeoff-x",
            ElementId::TradeoffY => "tradeoff-y",
            ElementId::TradeoffProgress => "tradeoff-progress",
            ElementId::TradeoffTip => "tradeoff-tip",
            ElementId::PoleReadout => "pole-readout",
            ElementId::Badges => "badges",
            ElementId::Comfort => "comfort",
            ElementId::RandomRoad => "random-road",
            ElementId::Hardware => "hardware",
            ElementId::Metrics => "metrics",
            ElementId::CostPanel => "cost-panel",
            ElementId::TunePid => "tune-pid",
            ElementId::TuneCancel => "tune-cancel",
            ElementId::TuneProgress => "tune-progress",
            ElementId::Lessons => "lessons",
            ElementId::LessonsList => "lessons-list",
            ElementId::LessonsToggle => "lessons-toggle",
            ElementId::PresentToggle => "present-toggle",
            ElementId::Benchmark => "benchmark",
            ElementId::ViewPanel => "view-panel",
        }
    }

    /// The CSS selector of the element (`#status`).
    pub fn selector(self) -> String {
        format!("#{}", self.id())
    }

    /// The element with id `id`.
    pub fn from_id(id: &str) -> Option<ElementId> {
        ElementId::ALL.into_iter().find(|e| e.id() == id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::present::chart_ids::CanvasId;
    use std::collections::HashSet;

    #[test]
    fn ids_are_unique_read_back_and_need_no_quoting() {
        let ids: HashSet<&str> = ElementId::ALL.iter().map(|e| e.id()).collect();
        assert_eq!(ids.len(), ElementId::ALL.len());
        for e in ElementId::ALL {
            assert_eq!(ElementId::from_id(e.id()), Some(e));
            assert_eq!(e.selector(), format!("#{}", e.id()));
            assert!(
                e.id().chars().all(|c| c.is_ascii_lowercase() || c == '-'),
                "{e:?}"
            );
            assert_eq!(CanvasId::from_id(e.id()), None, "{e:?} is also a canvas");
        }
        assert_eq!(ElementId::from_id("app"), None);
    }
}
