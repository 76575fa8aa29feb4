//! What the scorer reads: per study the artery rows of the report (source R of
//! PAPER_FINDINGS.md) at one or more levels, the surrogate (source P), the stored runs' cycle
//! counts, and the deterministic runs of source X. Values are in the paper's units: PP and
//! p_mean in mmHg, AD a fraction, RM and AF ratios (`crate::paper::load` converts from SI).
//!
//! The scorer never opens a file: [`crate::paper::load`] fills these from study stores, and the
//! tests fill them with synthetic numbers.

use crate::analysis::Qoi;
use crate::study::case::Parameter;
use crate::validation::{LocationReport, StentPeaks};
use serde::Serialize;

/// The paper's three studies (PAPER_FINDINGS.md, "Studies").
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Tag {
    #[serde(rename = "ref")]
    Ref,
    C1,
    C2,
}

impl Tag {
    pub const ALL: [Tag; 3] = [Tag::Ref, Tag::C1, Tag::C2];

    /// `ref`, `C1`, `C2`.
    pub fn name(self) -> &'static str {
        match self {
            Tag::Ref => "ref",
            Tag::C1 => "C1",
            Tag::C2 => "C2",
        }
    }

    /// The project's case of the study.
    pub fn case(self) -> &'static str {
        match self {
            Tag::Ref => "inflow",
            Tag::C1 => "proximal",
            Tag::C2 => "proximal-distal",
        }
    }

    /// The level of the paper's design: ref and C1 at 5 (351, 769 runs), C2 at 4 (545).
    pub fn paper_level(self) -> usize {
        match self {
            Tag::Ref | Tag::C1 => 5,
            Tag::C2 => 4,
        }
    }
}

/// The report's change fields: |this level - the previous complete level|, paper units
/// (`change_mean`, `change_std`; `change_first`, `change_total` the largest over the inputs).
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    pub mean: f64,
    pub std: f64,
    pub first: f64,
    pub total: f64,
}

/// One quantity at one artery: the report row's statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct Stat {
    pub mean: f64,
    pub std: f64,
    /// First-order, total Sobol' indices and correlations, in the study's input order.
    pub first: Vec<f64>,
    pub total: Vec<f64>,
    pub correlation: Vec<f64>,
    /// `None` at the first complete level.
    pub change: Option<Change>,
    /// Hold-out error of the step into this level: the previous complete level's chaos at the
    /// runs this level adds, RMS residual / this level's std
    /// ([`crate::study::convergence::OutputConvergence::holdout`]); `None` at the first
    /// complete level.
    pub holdout: Option<f64>,
}

/// One artery of a level: where it sits and its statistics per kept quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Artery {
    pub id: u32,
    pub name: String,
    pub group: String,
    pub path_distance_m: f64,
    pub generation: usize,
    pub stats: Vec<(Qoi, Stat)>,
}

impl Artery {
    pub fn stat(&self, q: Qoi) -> Option<&Stat> {
        self.stats.iter().find(|(k, _)| *k == q).map(|(_, s)| s)
    }
}

/// The statistics of one complete level.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub level: usize,
    pub points: usize,
    /// Chaos order at this level.
    pub order: usize,
    /// The previous complete level and its order, which the change fields compare with.
    pub previous: Option<(usize, usize)>,
    pub arteries: Vec<Artery>,
}

impl Level {
    pub fn artery(&self, id: u32) -> Option<&Artery> {
        self.arteries.iter().find(|a| a.id == id)
    }
}

/// One input of a study (its uniform support and mean, in the input's unit).
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    pub name: String,
    pub parameter: Parameter,
    pub low: f64,
    pub high: f64,
    pub mean: f64,
}

impl Input {
    /// std / mean of a uniform input: (high - low) / (sqrt 3 (high + low)).
    pub fn cv(&self) -> f64 {
        (self.high - self.low) / (3f64.sqrt() * (self.high + self.low))
    }
}

/// The surrogate of the scoring level (source P): values per quantity at every artery of the
/// level (its order), paper units, at inputs in the study's order and units.
pub trait Predictor {
    fn predict(&self, x: &[f64]) -> Result<Vec<(Qoi, Vec<f64>)>, String>;
}

/// The stored runs of a study (for F1 (b)).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Runs {
    /// Cycles of every record without a warm-start donor (`warm_from`), in index order.
    pub cold_cycles: Vec<usize>,
    /// Records in the store.
    pub records: usize,
}

/// One study as the scorer sees it.
pub struct Study {
    pub tag: Tag,
    pub case_name: String,
    pub network: String,
    pub inputs: Vec<Input>,
    /// The c0 field's pointwise sigma/mu at its two ends, when the field is applied (C2).
    pub field_cv: Option<(f64, f64)>,
    /// Levels read: the scoring level first, then any other (a level 5 for F6, the highest).
    pub levels: Vec<Level>,
    /// The surrogate of the scoring level.
    pub predictor: Option<Box<dyn Predictor>>,
    pub runs: Runs,
}

impl Study {
    /// The level the findings are scored at (the paper's, or the store's last complete one
    /// below it).
    pub fn scoring(&self) -> &Level {
        &self.levels[0]
    }

    /// The highest level read ("ours").
    pub fn highest(&self) -> &Level {
        self.levels
            .iter()
            .max_by_key(|l| l.level)
            .unwrap_or(&self.levels[0])
    }

    /// The level `l`, if read.
    pub fn at(&self, l: usize) -> Option<&Level> {
        self.levels.iter().find(|x| x.level == l)
    }
}

/// A deterministic run's cycle count (F1).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CycleRun {
    /// Cycles run; a run stopped at `max_cycles` counts as `max_cycles`, and so does a run
    /// that failed (it never reached the periodic state either: PAPER_FINDINGS.md's rule for a
    /// run stopped at the cap, extended to a run that stopped earlier; `failure` says why).
    pub cycles: usize,
    pub converged: bool,
    pub max_cycles: usize,
    /// The solver's error, when the run failed.
    pub failure: Option<String>,
}

impl CycleRun {
    /// How the run ended, for a check's label: empty when it reached the periodic state.
    pub fn note(&self) -> String {
        match (&self.failure, self.converged) {
            (Some(e), _) => format!(" (failed, counted as max_cycles: {e})"),
            (None, false) => " (stopped at max_cycles)".into(),
            (None, true) => String::new(),
        }
    }
}

/// The nominal runs of a network (F1 (a), (c)): the default initialisation and `--init plain`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NominalRuns {
    pub network: String,
    pub default_init: String,
    pub default: CycleRun,
    pub plain: CycleRun,
}

/// Everything a score reads. A missing part makes the findings that need it "not scorable".
#[derive(Default)]
pub struct Studies {
    pub reference: Option<Study>,
    pub c1: Option<Study>,
    pub c2: Option<Study>,
    pub nominal_runs: Option<NominalRuns>,
    /// `validate --case boileau-aortic-bifurcation` (F2).
    pub validation: Option<Vec<LocationReport>>,
    /// The stent probe (F3 (b)).
    pub stent: Option<StentPeaks>,
}

impl Studies {
    pub fn get(&self, t: Tag) -> Option<&Study> {
        match t {
            Tag::Ref => self.reference.as_ref(),
            Tag::C1 => self.c1.as_ref(),
            Tag::C2 => self.c2.as_ref(),
        }
    }
}
