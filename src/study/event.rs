//! The typed events a running study emits, tagged with its [`StudyId`].
//!
//! A consumer (the CLI's progress bar, the workbench) receives them over one
//! `std::sync::mpsc::Receiver<StudyEvent>`. The order for one study is:
//!
//! ```text
//! Planned
//! ( SampleFinished | SampleFailed )*  LevelCompleted      for each level 1..=target
//! Finished                                                 (also after a cancel)
//! ```
//!
//! Samples found in the store (resumed) are not re-announced one by one: `Planned` counts
//! them, and the `LevelCompleted` of a level that was already complete comes right away.
//! A consumer showing several studies (a case switch) must drop events whose `study` is not
//! the one it shows.

use super::id::{FailedPoint, StudyId};
use super::record::SampleRecord;
use super::stats::{ArteryInfo, LevelStatistics};
use crate::analysis::Qoi;
use serde::Serialize;

/// One uncertain input as shown to users.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputInfo {
    /// Short name (`T`, `Qmean`, `xi1`, ...).
    pub name: String,
    /// Unit of `low`, `high` and of the sample inputs (`s`, `ml/s`, `m/s`, `1`).
    pub unit: String,
    /// Lower and upper bound of the uniform distribution, in `unit`.
    pub low: f64,
    pub high: f64,
}

/// What a study is about to do.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    pub study: StudyId,
    /// Case name (`inflow`, `proximal`, `proximal-distal`, or the file's `name`).
    pub case: String,
    pub inputs: Vec<InputInfo>,
    /// Quantities of interest the case keeps, in its order.
    pub quantities: Vec<Qoi>,
    /// The arteries (network order) with their path distance and generation.
    pub arteries: Vec<ArteryInfo>,
    /// Report groups, in network order.
    pub groups: Vec<String>,
    /// Level the study runs up to.
    pub target_level: usize,
    /// Cumulative number of grid points at levels 1..=target (`points_per_level[l-1]`).
    pub points_per_level: Vec<usize>,
    /// Total points at the target level.
    pub total: usize,
    /// Samples already in the store (finished or failed), not run again.
    pub resumed: usize,
    /// Of those, failed ones.
    pub resumed_failed: usize,
    /// Worker threads.
    pub threads: usize,
    /// An adaptive study's index sets being added (the pending generation's, 1-based levels
    /// per input); empty for a level-by-level study. An adaptive study sends a new plan at
    /// every generation (its grid grows: `target_level` is the generations so far).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub adding: Vec<Vec<u8>>,
}

/// Counters after an event.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Progress {
    /// Level being run.
    pub level: usize,
    /// Finished samples (ok or failed, resumed included) of the target grid.
    pub done: usize,
    /// Failed samples among `done`.
    pub failed: usize,
    /// Points of the target grid.
    pub total: usize,
    /// Samples resumed from the store (included in `done`).
    pub resumed: usize,
    /// Seconds since the runner started.
    pub elapsed_s: f64,
}

/// How a study ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every point of the target level finished and none failed.
    Complete,
    /// Every point finished but some failed: statistics are those of the last complete level.
    CompleteWithFailures,
    /// Stopped by the cancel flag; finished samples are kept.
    Cancelled,
}

/// The end of a study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub outcome: Outcome,
    pub target_level: usize,
    /// Last level whose every point finished without failure (its statistics are the study's).
    pub last_complete_level: Option<usize>,
    /// Samples run by this runner (not resumed).
    pub ran: usize,
    /// Samples resumed from the store.
    pub resumed: usize,
    /// Failed samples in the target grid (resumed or not).
    pub failed: usize,
    /// Points of the target grid.
    pub total: usize,
    /// Wall time of this runner [s].
    pub wall_s: f64,
    /// Cycles computed by the samples this runner ran (ok ones), and how many of those
    /// samples started warm (from a donor's state).
    pub cycles: usize,
    pub warm_started: usize,
}

/// An event of a running study.
#[derive(Clone, Debug, Serialize)]
pub enum StudyEvent {
    /// The study is planned: grid, inputs, what the store already holds.
    Planned(Box<Plan>),
    /// A sample finished; the record is what was written to the store.
    SampleFinished {
        study: StudyId,
        sample: Box<SampleRecord>,
        progress: Progress,
    },
    /// A sample failed (recorded in the store with its reason).
    SampleFailed {
        study: StudyId,
        failure: FailedPoint,
        progress: Progress,
    },
    /// Every point of `level` has finished. `statistics` are those of the last complete
    /// level (`statistics.level`, equal to `level` unless a point failed: then the failures
    /// are listed and the earlier level is used); `None` if no level is complete.
    LevelCompleted {
        study: StudyId,
        level: usize,
        /// Failed points of the grid of `level` (all levels up to it).
        failures: Vec<FailedPoint>,
        statistics: Option<Box<LevelStatistics>>,
    },
    /// The runner stopped (complete, or cancelled).
    Finished { study: StudyId, summary: Summary },
}

impl StudyEvent {
    /// The event of one sample taken in: failed with `failure`, else finished with `rec`.
    pub fn of_sample(
        study: StudyId,
        failure: Option<FailedPoint>,
        rec: SampleRecord,
        progress: Progress,
    ) -> Self {
        match failure {
            Some(failure) => StudyEvent::SampleFailed {
                study,
                failure,
                progress,
            },
            None => StudyEvent::SampleFinished {
                study,
                sample: Box::new(rec),
                progress,
            },
        }
    }

    /// The study this event belongs to.
    pub fn study(&self) -> StudyId {
        match self {
            StudyEvent::Planned(p) => p.study,
            StudyEvent::SampleFinished { study, .. }
            | StudyEvent::SampleFailed { study, .. }
            | StudyEvent::LevelCompleted { study, .. }
            | StudyEvent::Finished { study, .. } => *study,
        }
    }
}
