//! Study stores -> [`Studies`]: the statistics the report prints (R), the surrogate predict
//! evaluates (P), the stored runs' cycle counts, and the deterministic runs of source X
//! (`pulsescope run` at nominal, with the default and the plain initialisation; `validate
//! --case boileau-aortic-bifurcation`; the stent probe).
//!
//! Each store is read at the paper's level of its case (ref and C1 at 5, C2 at 4) or at its
//! last complete level if that is lower; also at its highest complete level and, for C2, at
//! level 5 when it holds it (F6). Units become the paper's: PP and p_mean in mmHg.

use super::data::{
    Artery, Change, CycleRun, Input, Level, NominalRuns, Predictor, Runs, Stat, Studies, Study, Tag,
};
use crate::analysis::Qoi;
use crate::preset::Scenario;
use crate::solver::{simulate, InitialState};
use crate::study::case::{Case, Parameter};
use crate::study::convergence::{last_step, Step};
use crate::study::stats::{LevelStatistics, PointResult, StatsContext, StudyStatistics};
use crate::study::store::{self, StoredSample};
use crate::study::surrogate::Surrogate;
use crate::study::Study as LibStudy;
use crate::units::pa_to_mmhg;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Why a store cannot be scored.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{dir}: {message}")]
    Store { dir: String, message: String },
    #[error(
        "{dir}: the {tag} study must have the inputs {want}; this store's case `{case}` has {found}"
    )]
    WrongCase {
        dir: String,
        tag: &'static str,
        want: &'static str,
        case: String,
        found: String,
    },
    #[error("{dir}: no level of the study is complete, so there are no statistics")]
    NoCompleteLevel { dir: String },
    #[error("{what}: {message}")]
    Run { what: String, message: String },
}

fn store_err(dir: &Path, e: impl std::fmt::Display) -> LoadError {
    LoadError::Store {
        dir: dir.display().to_string(),
        message: e.to_string(),
    }
}

/// A store as the document's study table shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StoreInfo {
    pub dir: PathBuf,
    pub tag: Tag,
    pub case: String,
    pub network: String,
    pub program_version: String,
    pub records: usize,
    pub failed: usize,
    /// Runs that stopped at their cycle cap without reaching the periodic tolerance.
    pub at_cycle_cap: usize,
    pub mean_cycles: f64,
    pub store_bytes: u64,
    /// Summed wall time of the invocations that wrote the store [s].
    pub wall_s: f64,
}

/// The quantity's factor from SI to the paper's unit.
fn paper_unit(q: Qoi) -> f64 {
    match q {
        Qoi::PMean | Qoi::Pp | Qoi::PSys | Qoi::PDia => pa_to_mmhg(1.0),
        Qoi::Ad | Qoi::Rm | Qoi::Af | Qoi::RmRms => 1.0,
    }
}

/// The inputs each study must have (by parameter), for a clear error on a wrong store.
fn check_inputs(dir: &Path, tag: Tag, c: &Case) -> Result<(), LoadError> {
    let p: Vec<&Parameter> = c.inputs.iter().map(|i| &i.parameter).collect();
    let inflow = p.len() >= 3
        && matches!(p[0], Parameter::Period)
        && matches!(p[1], Parameter::QMean)
        && matches!(p[2], Parameter::QMax);
    let rest = &p[3.min(p.len())..];
    let (ok, want) = match tag {
        Tag::Ref => (inflow && rest.is_empty(), "T, Qmean, Qmax"),
        Tag::C1 => (
            inflow && rest.len() == 1 && matches!(rest[0], Parameter::C0 { .. }),
            "T, Qmean, Qmax and one c0 input",
        ),
        Tag::C2 => (
            inflow
                && rest.len() == 3
                && rest
                    .iter()
                    .enumerate()
                    .all(|(k, r)| matches!(r, Parameter::KlMode { mode } if *mode == k)),
            "T, Qmean, Qmax and the KL modes xi1, xi2, xi3",
        ),
    };
    if ok {
        return Ok(());
    }
    Err(LoadError::WrongCase {
        dir: dir.display().to_string(),
        tag: tag.name(),
        want,
        case: c.name.clone(),
        found: c.input_names().join(", "),
    })
}

/// The statistics of the grid up to `level` (its last complete level) and the study.
fn at_level(
    dir: &Path,
    c: &Case,
    stored: &[StoredSample],
    level: usize,
) -> Result<(LibStudy, Vec<PointResult>, StudyStatistics), LoadError> {
    let study = LibStudy::new(c.clone(), Some(level)).map_err(|e| store_err(dir, e))?;
    let points = study
        .points_from_store(stored)
        .map_err(|e| store_err(dir, e))?;
    let st = study.statistics(&points).map_err(|e| store_err(dir, e))?;
    Ok((study, points, st))
}

/// A library level's statistics in the paper's units, with the hold-out errors of `step` (the
/// step into that level, [`crate::study::convergence::last_step`]) read from the output
/// columns of `ctx`.
fn level_of(
    st: &StudyStatistics,
    l: &LevelStatistics,
    ctx: &StatsContext,
    step: Option<&Step>,
) -> Level {
    let order_of = |lv: usize| st.levels.iter().find(|s| s.level == lv).map(|s| s.order);
    Level {
        level: l.level,
        points: l.points,
        order: l.order,
        previous: l.change_from_level.map(|p| (p, order_of(p).unwrap_or(0))),
        arteries: l
            .arteries
            .iter()
            .enumerate()
            .map(|(ai, a)| Artery {
                id: a.info.id,
                name: a.info.name.clone(),
                group: a.info.group.clone(),
                path_distance_m: a.info.path_distance_m,
                generation: a.info.generation,
                stats: a
                    .quantities
                    .iter()
                    .enumerate()
                    .map(|(qi, q)| {
                        let f = paper_unit(q.qoi);
                        let s = &q.stats;
                        let stat = Stat {
                            mean: s.mean * f,
                            std: s.std * f,
                            first: s.first.clone(),
                            total: s.total.clone(),
                            correlation: s.correlation.clone(),
                            change: q.change.as_ref().map(|c| Change {
                                mean: c.mean * f,
                                std: c.std * f,
                                first: c.first,
                                total: c.total,
                            }),
                            holdout: step
                                .filter(|s| s.level == l.level)
                                .and_then(|s| s.outputs.get(ctx.artery_column(qi, ai)))
                                .map(|o| o.holdout),
                        };
                        (q.qoi, stat)
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// The library surrogate in the paper's units.
struct SurrogatePredictor(Surrogate);

impl Predictor for SurrogatePredictor {
    fn predict(&self, x: &[f64]) -> Result<Vec<(Qoi, Vec<f64>)>, String> {
        let p = self.0.predict_physical(x).map_err(|e| e.to_string())?;
        Ok(self
            .0
            .quantities
            .iter()
            .zip(p.values)
            .map(|(&q, v)| (q, v.iter().map(|x| x * paper_unit(q)).collect()))
            .collect())
    }
}

/// The store's details for the document's study table.
fn store_info(
    dir: &Path,
    tag: Tag,
    c: &Case,
    m: &store::Manifest,
    stored: &[StoredSample],
    bytes: u64,
) -> Result<StoreInfo, LoadError> {
    let cycles: Vec<usize> = stored.iter().filter_map(|s| s.cycles).collect();
    Ok(StoreInfo {
        dir: dir.to_path_buf(),
        tag,
        case: c.name.clone(),
        network: c.network.clone(),
        program_version: m.program_version.clone(),
        records: stored.len(),
        failed: stored.iter().filter(|s| !s.is_ok()).count(),
        at_cycle_cap: stored.iter().filter(|s| s.converged == Some(false)).count(),
        mean_cycles: cycles.iter().sum::<usize>() as f64 / cycles.len().max(1) as f64,
        store_bytes: bytes,
        wall_s: store::run_log_wall_s(dir).map_err(|e| store_err(dir, e))?,
    })
}

/// The case's inputs with their supports and means.
fn inputs_of(c: &Case) -> Vec<Input> {
    c.inputs
        .iter()
        .map(|i| {
            let (low, high) = i.distribution.support();
            Input {
                name: i.name.clone(),
                parameter: i.parameter.clone(),
                low,
                high,
                mean: i.distribution.mean(),
            }
        })
        .collect()
}

/// Reads one store as study `tag`.
pub fn study(dir: &Path, tag: Tag) -> Result<(Study, StoreInfo, Scenario), LoadError> {
    // The one way into a store (manifest and case hash checked, every record checked against
    // the study; rejected records are left out as everywhere else).
    let opened = store::open(dir).map_err(|e| store_err(dir, e))?;
    let m = &opened.manifest;
    let c = opened.study.case.clone();
    check_inputs(dir, tag, &c)?;
    let contents = opened.read().map_err(|e| store_err(dir, e))?;
    let (stored, rep) = (contents.samples, contents.read);
    let (_, _, top) = at_level(dir, &c, &stored, m.level)?;
    let highest =
        top.statistics
            .as_ref()
            .map(|s| s.level)
            .ok_or_else(|| LoadError::NoCompleteLevel {
                dir: dir.display().to_string(),
            })?;
    let mut wanted = vec![tag.paper_level().min(highest)];
    if tag == Tag::C2 && highest >= 5 {
        wanted.push(5);
    }
    wanted.push(highest);
    wanted.dedup();
    let mut levels = Vec::new();
    let mut predictor = None;
    for (k, &l) in wanted.iter().enumerate() {
        if levels.iter().any(|x: &Level| x.level == l) {
            continue;
        }
        let (lib, points, st) = at_level(dir, &c, &stored, l)?;
        let ls = st
            .statistics
            .as_ref()
            .ok_or_else(|| LoadError::NoCompleteLevel {
                dir: dir.display().to_string(),
            })?;
        let step = last_step(&lib.ctx, &points).map_err(|e| store_err(dir, e))?;
        levels.push(level_of(&st, ls, &lib.ctx, step.as_ref()));
        if k == 0 {
            let sur = Surrogate::from_points(&lib, &points).map_err(|e| store_err(dir, e))?;
            predictor = Some(Box::new(SurrogatePredictor(sur)) as Box<dyn Predictor>);
        }
    }
    let cold_cycles: Vec<usize> = stored
        .iter()
        .filter(|s| s.warm_from.is_none())
        .filter_map(|s| s.cycles)
        .collect();
    let info = store_info(dir, tag, &c, m, &stored, rep.bytes)?;
    let field_cv = c.field.as_ref().filter(|f| f.applied).map(|f| {
        (
            f.sigma_start_m_s / f.mu(0.0),
            f.sigma_end_m_s / f.mu(f.length_m),
        )
    });
    let inputs = inputs_of(&c);
    let s = Study {
        tag,
        case_name: c.name.clone(),
        network: c.network.clone(),
        inputs,
        field_cv,
        levels,
        predictor,
        runs: Runs {
            cold_cycles,
            records: stored.len(),
        },
    };
    Ok((s, info, c.scenario))
}

/// Adds level 5 of another proximal-distal store to `c2` (F6; `--c2-level5`).
pub fn add_level5(c2: &mut Study, dir: &Path) -> Result<StoreInfo, LoadError> {
    let (other, info, _) = study(dir, Tag::C2)?;
    let l5 = other
        .levels
        .into_iter()
        .find(|l| l.level == 5)
        .ok_or_else(|| store_err(dir, "the store has no complete level 5"))?;
    c2.levels.retain(|l| l.level != 5);
    c2.levels.push(l5);
    Ok(info)
}

fn cycle_run(sc: &Scenario) -> CycleRun {
    let max_cycles = sc.solver.max_cycles;
    match simulate(&sc.network, &sc.inflow, &sc.solver) {
        Ok(sim) => CycleRun {
            cycles: if sim.converged {
                sim.cycles
            } else {
                max_cycles.max(sim.cycles)
            },
            converged: sim.converged,
            max_cycles,
            failure: None,
        },
        Err(e) => CycleRun {
            cycles: max_cycles,
            converged: false,
            max_cycles,
            failure: Some(e.to_string()),
        },
    }
}

fn init_name(i: InitialState) -> &'static str {
    match i {
        InitialState::Windkessel => "windkessel",
        InitialState::Diastolic => "diastolic",
        InitialState::Plain => "plain",
    }
}

/// F1 (a), (c): the nominal run of a case's network (`pulsescope run --network NET`: the
/// case's base scenario) with its default initialisation and with `--init plain`.
pub fn nominal_runs(network: &str, sc: &Scenario) -> NominalRuns {
    let mut plain = sc.clone();
    plain.solver.init = InitialState::Plain;
    NominalRuns {
        network: network.into(),
        default_init: init_name(sc.solver.init).into(),
        default: cycle_run(sc),
        plain: cycle_run(&plain),
    }
}

/// What [`studies`] reads, and the store details for a document.
pub struct Loaded {
    pub studies: Studies,
    pub stores: Vec<StoreInfo>,
}

/// The directories of a score.
#[derive(Clone, Debug, Default)]
pub struct Dirs {
    pub reference: Option<PathBuf>,
    pub c1: Option<PathBuf>,
    pub c2: Option<PathBuf>,
    pub c2_level5: Option<PathBuf>,
    /// Run the deterministic sources (nominal runs, validate, stent): a few solver runs.
    pub deterministic: bool,
}

/// Reads the stores of `d` and runs the deterministic sources.
pub fn studies(d: &Dirs) -> Result<Loaded, LoadError> {
    let mut out = Studies::default();
    let mut stores = Vec::new();
    let mut scenario = None;
    for (tag, dir) in [(Tag::Ref, &d.reference), (Tag::C1, &d.c1), (Tag::C2, &d.c2)] {
        let Some(dir) = dir else { continue };
        let (s, info, sc) = study(dir, tag)?;
        if tag == Tag::Ref {
            scenario = Some((s.network.clone(), sc));
        }
        stores.push(info);
        match tag {
            Tag::Ref => out.reference = Some(s),
            Tag::C1 => out.c1 = Some(s),
            Tag::C2 => out.c2 = Some(s),
        }
    }
    if let (Some(dir), Some(c2)) = (&d.c2_level5, out.c2.as_mut()) {
        stores.push(add_level5(c2, dir)?);
    }
    if d.deterministic {
        if let Some((net, sc)) = &scenario {
            out.nominal_runs = Some(nominal_runs(net, sc));
        }
        let v = crate::validation::validate_case("boileau-aortic-bifurcation").map_err(|e| {
            LoadError::Run {
                what: "validate --case boileau-aortic-bifurcation".into(),
                message: e.to_string(),
            }
        })?;
        out.validation = Some(v.locations);
        out.stent = Some(
            crate::validation::stent_peaks().map_err(|e| LoadError::Run {
                what: "the stent probe".into(),
                message: e.to_string(),
            })?,
        );
    }
    Ok(Loaded {
        studies: out,
        stores,
    })
}
