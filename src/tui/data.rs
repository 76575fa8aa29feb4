//! What the workbench shows, whatever it comes from: a live study, a watched study directory,
//! a parameter scan, or a test fixture. The study engine's own types are turned into these by
//! [`super::engine`]; everything else in the TUI only knows these.
//!
//! Units are SI (Pa, m^3/s, m^2) everywhere; [`Quantity::display`] converts for the screen.

use crate::units::pa_to_mmhg;

/// The per-artery quantities the workbench can show (SPEC §5), in the order of the `p`/`a`/`r`
/// keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Quantity {
    /// Pulse pressure PP = P_sys - P_dia [Pa].
    #[default]
    Pp,
    /// Area distensibility AD = (A_sys - A_dia) / A_dia.
    Ad,
    /// Reflection magnitude RM = P_b / P_f.
    Rm,
}

impl Quantity {
    pub const ALL: [Quantity; 3] = [Quantity::Pp, Quantity::Ad, Quantity::Rm];

    /// Position in a `[f64; 3]` of values.
    pub fn index(self) -> usize {
        match self {
            Quantity::Pp => 0,
            Quantity::Ad => 1,
            Quantity::Rm => 2,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Quantity::Pp => "PP",
            Quantity::Ad => "AD",
            Quantity::Rm => "RM",
        }
    }

    /// The unit of [`Quantity::display`].
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Pp => "mmHg",
            Quantity::Ad => "%",
            Quantity::Rm => "",
        }
    }

    /// An SI value (or a standard deviation) in display units: mmHg, percent, plain ratio.
    pub fn display(self, si: f64) -> f64 {
        match self {
            Quantity::Pp => pa_to_mmhg(si),
            Quantity::Ad => 100.0 * si,
            Quantity::Rm => si,
        }
    }

    /// A value in display units, with a precision that suits the quantity.
    pub fn format(self, si: f64) -> String {
        let v = self.display(si);
        if !v.is_finite() {
            return "–".into();
        }
        match self {
            Quantity::Pp => format!("{v:.1}"),
            Quantity::Ad => format!("{v:.1}"),
            Quantity::Rm => format!("{v:.2}"),
        }
    }
}

/// Last-cycle waveforms of one artery at its midpoint, on a uniform phase grid (SI: Pa, m^3/s,
/// m^2).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Waveforms {
    pub p: Vec<f64>,
    pub q: Vec<f64>,
    pub a: Vec<f64>,
}

impl Waveforms {
    /// The three series in the order they are drawn (pressure, flow, area).
    pub fn series(&self) -> [&[f64]; 3] {
        [&self.p, &self.q, &self.a]
    }
}

/// One finished sample of a study: every artery's `[PP, AD, RM]` and, when the study records
/// them, every artery's waveforms.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SampleResult {
    pub values: Vec<[f64; 3]>,
    pub waveforms: Option<Vec<Waveforms>>,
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
/// quantity (indexed by [`Quantity::index`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArteryStats {
    pub mean: [f64; 3],
    pub std: [f64; 3],
    pub sobol: [Sobol; 3],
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
}

/// Identifies one study run (one start or resume of one case). Events carry it, so events of a
/// study that is no longer shown are recognised and dropped.
pub type StudyId = u64;
