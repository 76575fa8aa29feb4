//! What the workbench shows, whatever it comes from: a live study, a watched study directory,
//! a parameter scan, or a test fixture. The study engine's own types are turned into these by
//! [`super::engine`]; everything else in the TUI only knows these.
//!
//! Units are SI (Pa, m^3/s, m^2) everywhere; [`Qoi::format`] and [`Qoi::to_display`] convert
//! for the screen, and [`super::keys`] says which quantities the workbench shows.

pub use crate::analysis::qoi::PerQoi;
use crate::analysis::qoi::Unit;
pub use crate::study::Qoi;

/// The unit after a label or a number on screen: ` mmHg`, ` %`, and nothing for a plain ratio.
pub fn unit_suffix(q: Qoi) -> String {
    match q.unit() {
        Unit::One => String::new(),
        u => format!(" {}", u.symbol()),
    }
}

/// Last-cycle waveforms of one artery at its midpoint (the scan's and the study's alike).
pub use crate::study::scan::MidpointWaveforms;

/// One finished sample of a study: every artery's quantities (NaN for those the case does not
/// keep) and, when the study records them, every artery's waveforms.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SampleResult {
    pub values: Vec<PerQoi<f64>>,
    pub waveforms: Option<Vec<MidpointWaveforms>>,
}

/// Sobol' indices of one quantity at one artery.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sobol {
    /// First-order index of each input.
    pub first: Vec<f64>,
    /// Second-order indices of input pairs `(i, j)`, `i < j`.
    pub second: Vec<((usize, usize), f64)>,
    /// Total index of each input.
    pub total: Vec<f64>,
}

/// Statistics of one artery after a level: mean, standard deviation and Sobol' indices of each
/// quantity (NaN and empty for those the case does not keep).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArteryStats {
    pub mean: PerQoi<f64>,
    pub std: PerQoi<f64>,
    pub sobol: PerQoi<Sobol>,
    /// Correlation of each quantity with each input (the study's order of inputs).
    pub corr: PerQoi<Vec<f64>>,
}

/// The statistics a study has after completing a level.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LevelStats {
    pub level: usize,
    /// Runs the level's estimate uses.
    pub runs: usize,
    /// Per artery, in network order.
    pub arteries: Vec<ArteryStats>,
}

/// What a study tells the workbench, in the order it happens.
#[derive(Clone, Debug, PartialEq)]
pub enum StudyMsg {
    /// The study's plan: case, input names, runs per level (cumulative), target level.
    Planned {
        case: String,
        inputs: Vec<String>,
        /// Cumulative number of runs after each level (level 1 first).
        level_runs: Vec<usize>,
        /// Runs already in the store when the study was (re)started.
        resumed: usize,
        /// On an adaptive grid, the index sets the current generation adds
        /// (`adding (2,1,1) +2 more`); empty on a level grid.
        adding: String,
    },
    /// A sample finished (possibly replayed from the store on resume).
    SampleDone { index: usize, result: SampleResult },
    /// A sample failed; the reason is the solver's message.
    SampleFailed { index: usize, reason: String },
    /// A level is complete and its statistics are ready.
    LevelDone(LevelStats),
    /// The study stopped before finishing (paused or cancelled); it can be resumed.
    Stopped,
    /// Every planned run is done.
    Finished,
    /// The study cannot go on (bad directory, corrupt store, ...).
    Error(String),
    /// Something the user should know that does not stop the study (a second detach
    /// refused: another process already writes the directory, and it is followed).
    Notice(String),
    /// The polynomial-chaos surrogate of the last complete level (fitted once per level by
    /// the engine, right after its `LevelDone`).
    Surrogate(SurrogateFit),
    /// Another process writes the study (its lock holder, as the store names it): the
    /// workbench follows its directory instead of running it.
    Following(String),
    /// Every record already on disk has been sent; what follows arrives while watching (the
    /// rate counts only that).
    CaughtUp,
    /// Whether the last level's indices are converged ([`super::convergence`]).
    Convergence(super::convergence::LevelConvergence),
}

/// A shared, fitted surrogate ([`crate::study::surrogate::Surrogate`]). Two handles are equal
/// when they are the same fit (the surrogate itself has no meaningful equality).
#[derive(Clone, Debug)]
pub struct SurrogateFit(pub std::sync::Arc<crate::study::surrogate::Surrogate>);

impl PartialEq for SurrogateFit {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The workbench's id of one study run (one start or resume of one case; not the engine's
/// [`crate::study::StudyId`] of the study itself). Events carry it, so events of a run that is
/// no longer shown are recognised and dropped.
pub type RunId = u64;
