//! The figures `sprung metrics` prints, per suspension: the step figures of the paper's three
//! outputs, the comfort figures and, in the hardware mode, the hardware figures. [`Analysis::figures`]
//! computes them without the traces; [`Figures::of`] takes them from a whole analysis.

use crate::core::analysis::Analysis;
use crate::core::comfort::Comfort;
use crate::core::metrics::StepMetrics;
use crate::core::sampled::HardwareFigures;
use crate::core::{Output, Suspension};

/// The figures of every suspension, in [`Suspension::ALL`] order.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    pub suspensions: Vec<SuspensionFigures>,
}

/// The figures of one suspension.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionFigures {
    pub which: Suspension,
    /// Per output of [`Output::PAPER`], in its order.
    pub metrics: [StepMetrics; 3],
    pub comfort: Comfort,
    /// Only in the hardware mode ([`crate::core::scenario::Scenario::hardware_on`]).
    pub hardware: Option<HardwareFigures>,
}

impl Figures {
    /// The figures of a whole analysis.
    pub fn of(a: &Analysis) -> Figures {
        Figures {
            suspensions: a
                .suspensions
                .iter()
                .map(|r| SuspensionFigures {
                    which: r.which,
                    metrics: Output::PAPER.map(|o| r.metrics[o.index()]),
                    comfort: r.comfort,
                    hardware: r.hardware.clone(),
                })
                .collect(),
        }
    }

    pub fn get(&self, which: Suspension) -> &SuspensionFigures {
        &self.suspensions[which.index()]
    }
}
