//! Carries out the App's effects: the scan job, and the studies (wired to `crate::study`).
//!
//! The study engine's events ([`StudyEvent`]) are turned into the workbench's own messages
//! ([`StudyMsg`]) by [`Adapter`], which also checks that every event belongs to the study the
//! slot follows (the engine's [`crate::study::StudyId`]); the workbench then tags them with its
//! own per-run id, so a case switch or a restart never mixes two runs.

use super::app::{Effect, Event};
use super::data::{ArteryStats, LevelStats, SampleResult, Sobol, StudyMsg, Waveforms};
use super::scan::ScanJobs;
use super::Engine;
use crate::preset::Scenario;
use crate::study::{LevelStatistics, Qoi, SampleRecord, StudyEvent};
use std::sync::mpsc::Sender;
use std::sync::Arc;

/// The live engine: one scan slot and the studies of the cases.
pub struct Workers {
    tx: Sender<Event>,
    scenario: Arc<Scenario>,
    scans: ScanJobs,
}

impl Workers {
    pub fn new(tx: Sender<Event>, scenario: Arc<Scenario>) -> Workers {
        Workers {
            tx,
            scenario,
            scans: ScanJobs::default(),
        }
    }
}

impl Engine for Workers {
    fn apply(&mut self, fx: Effect) {
        match fx {
            Effect::StartScan { generation, params } => {
                let tx = self.tx.clone();
                self.scans.start(
                    generation,
                    Arc::clone(&self.scenario),
                    params,
                    move |g, r| {
                        let _ = tx.send(Event::Scan(g, r.map(Box::new)));
                    },
                );
            }
            Effect::CancelScan => self.scans.cancel(),
            Effect::RunStudy { id, .. } => {
                let _ = self.tx.send(Event::Study(
                    id,
                    StudyMsg::Error("the study engine is not wired yet".into()),
                ));
            }
            Effect::PauseStudy { .. } | Effect::ResumeStudy { .. } => {}
        }
    }

    fn shutdown(&mut self) {
        self.scans.cancel();
    }
}

/// The three cases of the paper, in the order of the Tab key.
pub const CASES: [&str; 3] = ["inflow", "proximal", "proximal-distal"];

/// Opens the workbench for the command line's arguments.
pub fn launch(a: &crate::cli::tui_cmd::TuiArgs) -> Result<(), String> {
    let sc = crate::preset::resolve("network55").map_err(|e| e.to_string())?;
    let params = super::scan::ScanParams::nominal(&sc);
    let app = super::App::for_network(&sc.network, &CASES, params, super::theme::Theme::from_env());
    let (tx, rx) = super::channel();
    let mut workers = Workers::new(tx.clone(), Arc::new(sc));
    let _ = a;
    super::run(app, tx, rx, &mut workers).map_err(|e| format!("terminal: {e}"))
}

/// Turns one study's [`StudyEvent`]s into [`StudyMsg`]s.
#[derive(Clone, Debug, Default)]
pub struct Adapter {
    /// The engine's id of the study, from its plan; events of any other study are dropped.
    pub study: Option<crate::study::StudyId>,
}

/// The workbench's three quantities in the engine's terms.
const QOIS: [Qoi; 3] = [Qoi::Pp, Qoi::Ad, Qoi::Rm];

impl Adapter {
    /// The messages for one event (none for an event of another study).
    pub fn convert(&mut self, ev: &StudyEvent) -> Vec<StudyMsg> {
        if let StudyEvent::Planned(p) = ev {
            self.study = Some(p.study);
            return vec![StudyMsg::Planned {
                case: p.case.clone(),
                inputs: p.inputs.iter().map(|i| i.name.clone()).collect(),
                level_runs: p.points_per_level.clone(),
                resumed: p.resumed,
            }];
        }
        if self.study != Some(ev.study()) {
            return Vec::new();
        }
        match ev {
            StudyEvent::Planned(_) => Vec::new(),
            StudyEvent::SampleFinished { sample, .. } => vec![sample_msg(sample)],
            StudyEvent::SampleFailed { failure, .. } => vec![StudyMsg::SampleFailed {
                index: failure.index,
                reason: failure.reason.clone(),
            }],
            StudyEvent::LevelCompleted {
                failures,
                statistics,
                ..
            } => {
                let mut out: Vec<StudyMsg> = failures
                    .iter()
                    .map(|f| StudyMsg::SampleFailed {
                        index: f.index,
                        reason: f.reason.clone(),
                    })
                    .collect();
                if let Some(s) = statistics {
                    out.push(StudyMsg::LevelDone(level_stats(s)));
                }
                out
            }
            StudyEvent::Finished { summary, .. } => match summary.outcome {
                crate::study::Outcome::Cancelled => vec![StudyMsg::Stopped],
                _ => vec![StudyMsg::Finished],
            },
        }
    }
}

/// A stored or streamed sample record as a message.
pub fn sample_msg(r: &SampleRecord) -> StudyMsg {
    match r.output() {
        None => StudyMsg::SampleFailed {
            index: r.index,
            reason: r.failure().unwrap_or("failed").to_string(),
        },
        Some(o) => {
            let cols: Vec<Option<&[f64]>> = QOIS.iter().map(|q| o.values(*q)).collect();
            let n = cols.iter().flatten().map(|c| c.len()).max().unwrap_or(0);
            let values = (0..n)
                .map(|a| {
                    let mut v = [f64::NAN; 3];
                    for (k, c) in cols.iter().enumerate() {
                        if let Some(x) = c.and_then(|c| c.get(a)) {
                            v[k] = *x;
                        }
                    }
                    v
                })
                .collect();
            let w = &o.waveforms;
            let f64s = |s: &[f32]| s.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
            let waves: Vec<Waveforms> = (0..n)
                .map(|a| Waveforms {
                    p: f64s(w.pressure(a)),
                    q: f64s(w.flow(a)),
                    a: f64s(w.area(a)),
                })
                .collect();
            let has_waves = waves.iter().any(|w| !w.p.is_empty());
            StudyMsg::SampleDone {
                index: r.index,
                result: SampleResult {
                    values,
                    waveforms: has_waves.then_some(waves),
                },
            }
        }
    }
}

/// A level's statistics in the workbench's terms (PP, AD, RM; quantities the case does not
/// keep are NaN with empty indices).
pub fn level_stats(s: &LevelStatistics) -> LevelStats {
    let arteries = s
        .arteries
        .iter()
        .map(|a| {
            let mut st = ArteryStats {
                mean: [f64::NAN; 3],
                std: [f64::NAN; 3],
                sobol: Default::default(),
            };
            for (k, q) in QOIS.iter().enumerate() {
                let Some(qs) = a.quantities.iter().find(|x| x.qoi == *q) else {
                    continue;
                };
                let o = &qs.stats;
                st.mean[k] = o.mean;
                st.std[k] = o.std;
                let mut second = Vec::new();
                for (i, row) in o.second.iter().enumerate() {
                    for (j, v) in row.iter().enumerate().skip(i + 1) {
                        second.push(((i, j), *v));
                    }
                }
                st.sobol[k] = Sobol {
                    first: o.first.clone(),
                    second,
                    total: o.total.clone(),
                };
            }
            st
        })
        .collect();
    LevelStats {
        level: s.level,
        runs: s.points,
        arteries,
    }
}
