//! What the workbench receives ([`Event`]) and what it asks the run loop to do ([`Effect`]):
//! the App's whole interface to the outside, below every other module of the workbench.

use super::data::{RunId, StudyMsg};
use crate::study::scan::{ScanParams, ScanResult};
use crossterm::event::Event as TermEvent;
use std::time::Instant;

/// Everything the run loop receives, from the input thread, the ticker, the study workers and
/// the scan job, over one channel.
#[derive(Debug)]
pub enum Event {
    /// Time to redraw (at most once per tick); carries the time, so rates need no clock here.
    Tick(Instant),
    Input(TermEvent),
    /// A message of the study run `RunId`.
    Study(RunId, StudyMsg),
    /// The result of scan job `generation`.
    Scan(u64, Result<Box<ScanResult>, String>),
    /// Ctrl-C outside raw mode, SIGTERM, SIGHUP: quit cleanly.
    Terminate,
}

/// Work the run loop must start or stop after an update.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Start (or resume from its directory) the study of case `case`, tagging its events `id`.
    RunStudy {
        case: usize,
        id: RunId,
    },
    /// Pause the study of `case` (it keeps what it has; [`Effect::ResumeStudy`] goes on).
    PauseStudy {
        case: usize,
    },
    ResumeStudy {
        case: usize,
    },
    /// Hand the study of `case` to a detached `pulsescope study` process (it outlives the
    /// workbench and the terminal) and follow its directory as `id`.
    DetachStudy {
        case: usize,
        id: RunId,
    },
    /// Look (read only, no lock, nothing run) whether the study of hidden case `case` is
    /// complete on disk at the level the workbench runs it to; if it is, the engine sends
    /// `StudyMsg::Finished` tagged `id`, so that its tab says so before it is visited.
    PeekStudy {
        case: usize,
        id: RunId,
    },
    /// Run the model for `params` and the case's `inputs` (values of `knobs`), superseding
    /// any scan job that runs.
    StartScan {
        generation: u64,
        params: ScanParams,
        inputs: Vec<f64>,
        knobs: Option<std::sync::Arc<crate::study::scan::CaseKnobs>>,
    },
    /// Stop the scan job that runs, if any.
    CancelScan,
}
