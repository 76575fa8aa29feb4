//! One case's study as the workbench knows it ([`CaseView`]): its plan, samples, running
//! statistics, completed levels and where it stands ([`CaseState`]); and the rows of the
//! artery tree ([`TreeArtery`], [`Row`]).

use super::data::{LevelStats, PerQoi, RunId, SampleResult, SurrogateFit};
use super::keys;
use super::running::{RateMeter, Running, RunningWave};
use std::collections::BTreeMap;
use std::time::Duration;

/// One artery as the tree shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeArtery {
    pub id: u32,
    pub name: String,
    pub group: usize,
}

/// A visible row of the artery tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Row {
    Group(usize),
    Artery(usize),
}

/// Where a study stands.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum CaseState {
    /// Not started yet (waiting for its plan).
    #[default]
    Waiting,
    Running,
    Paused,
    Finished,
    /// Following a directory that another process fills.
    Watching,
    Error(String),
}

impl CaseState {
    /// The mark of the state in the case's tab.
    pub fn mark(&self) -> &'static str {
        match self {
            CaseState::Running => "▶",
            CaseState::Finished => "✓",
            CaseState::Paused => "❚❚",
            CaseState::Watching => "◉",
            CaseState::Error(_) => "✗",
            CaseState::Waiting => "·",
        }
    }
}

/// One case's study as the workbench knows it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaseView {
    pub name: String,
    /// The study run whose events are accepted; anything else is dropped.
    pub id: Option<RunId>,
    /// The id of the look at a hidden case's store ([`super::Effect::PeekStudy`]): its
    /// `Finished` marks the case complete before its study is started.
    pub peek: Option<RunId>,
    pub state: CaseState,
    /// Whether the user paused it (a hidden case is paused too, but resumes when shown).
    pub user_paused: bool,
    pub inputs: Vec<String>,
    /// Cumulative runs after each level.
    pub level_runs: Vec<usize>,
    /// An adaptive study's current generation: the index sets it adds (empty on a level grid).
    pub adding: String,
    /// Per sample index, every artery's quantities (None: not done, or failed).
    pub samples: Vec<Option<Vec<PerQoi<f64>>>>,
    pub failures: BTreeMap<usize, String>,
    pub done: usize,
    /// Per artery, per shown quantity ([`keys::shown`]), over the samples so far.
    pub running: Vec<PerQoi<Running>>,
    /// Per artery: p, Q, A.
    pub waves: Vec<[RunningWave; 3]>,
    /// Statistics of each completed level, in order.
    pub levels: Vec<LevelStats>,
    pub rate: RateMeter,
    /// The surrogate of the last complete level (from the engine).
    pub surrogate: Option<SurrogateFit>,
    /// The engine's last notice about this case ([`super::data::StudyMsg::Notice`]), or why a
    /// key could not act on it, shown in the status bar.
    pub notice: Option<String>,
    /// For a watched study: whether the records on disk have all been read (the rate then
    /// counts only records that arrive while watching).
    pub caught_up: bool,
    /// Whether the last level's indices are converged (from the engine; `None` before two
    /// levels are complete).
    pub convergence: Option<super::convergence::LevelConvergence>,
    /// The case's inputs with their distributions (from the case itself; empty when the
    /// workbench was not given it, e.g. a fixture).
    pub input_info: Vec<super::inputs::InputInfo>,
    /// The case's inputs the scan can nudge besides T, Qmean, Qmax (`None` without the case).
    pub knobs: Option<std::sync::Arc<crate::study::scan::CaseKnobs>>,
}

impl CaseView {
    pub(super) fn new(name: &str) -> Self {
        CaseView {
            name: name.to_string(),
            ..CaseView::default()
        }
    }

    /// The text of the case's tab (`i` is its position, shown 1-based).
    pub fn tab_label(&self, i: usize) -> String {
        format!(" {} {} {} ", i + 1, self.name, self.state.mark())
    }

    /// Planned runs (of the target level).
    pub fn total(&self) -> usize {
        self.level_runs.last().copied().unwrap_or(0)
    }

    /// The level being run (1-based): the first whose runs are not all done or failed.
    pub fn current_level(&self) -> usize {
        let finished = self.done + self.failures.len();
        self.level_runs
            .iter()
            .position(|&n| finished < n)
            .map_or(self.level_runs.len(), |i| i + 1)
    }

    /// Whether the sample rate means something now: a study run here, or one followed since
    /// its records on disk were read.
    pub fn counting(&self) -> bool {
        match self.state {
            CaseState::Running => true,
            CaseState::Watching => self.caught_up,
            CaseState::Waiting | CaseState::Paused | CaseState::Finished | CaseState::Error(_) => {
                false
            }
        }
    }

    /// Seconds left at the current rate.
    pub fn eta(&self) -> Option<Duration> {
        let left = self.total().saturating_sub(self.done + self.failures.len());
        if left == 0 {
            return Some(Duration::ZERO);
        }
        let r = self.rate.rate()?;
        (r > 0.0).then(|| Duration::from_secs_f64(left as f64 / r))
    }

    /// The latest level's statistics and the one before (for the change since the last level).
    pub fn last_levels(&self) -> (Option<&LevelStats>, Option<&LevelStats>) {
        let n = self.levels.len();
        (
            self.levels.last(),
            n.checked_sub(2).and_then(|i| self.levels.get(i)),
        )
    }

    pub(super) fn store(&mut self, index: usize, r: SampleResult) {
        if self.samples.len() <= index {
            self.samples.resize(index + 1, None);
        }
        if self.samples[index].is_some() {
            return; // replayed twice (resume): first wins
        }
        if self.running.len() < r.values.len() {
            self.running.resize(r.values.len(), Default::default());
        }
        for (acc, v) in self.running.iter_mut().zip(&r.values) {
            for q in keys::shown() {
                acc[q].push(v[q]);
            }
        }
        if let Some(w) = &r.waveforms {
            if self.waves.len() < w.len() {
                self.waves.resize(w.len(), Default::default());
            }
            for (acc, w) in self.waves.iter_mut().zip(w) {
                for (a, s) in acc.iter_mut().zip(w.series()) {
                    a.push(s);
                }
            }
        }
        self.failures.remove(&index);
        self.samples[index] = Some(r.values);
        self.done += 1;
    }
}
