//! The run's clock and its result (what the stages and the plug-ins share with the pipeline).

use crate::SimError;
use crate::foot_loads::FootLoadsResult;
use crate::history::HistoryRow;

use super::summary::Summary;

/// A run's result; with `error`, the summary and history stop where the run went wrong.
#[derive(Debug)]
pub struct RunResult {
    pub summary: Summary,
    pub history: Vec<HistoryRow>,
    pub error: Option<SimError>,
    /// With `output.foot_loads = true`: the loads on the foot.
    pub foot_loads: Option<FootLoadsResult>,
}

/// The run's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    pub t_s: f64,
    pub step: u64,
}
