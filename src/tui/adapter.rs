//! The adapter from the study engine's events to the workbench's messages: a
//! [`StudyEvent`] or a stored [`SampleRecord`] becomes a [`StudyMsg`], and a
//! [`LevelStatistics`] becomes [`LevelStats`] (every quantity the case keeps, keyed by
//! [`crate::study::Qoi`]).

use super::data::{ArteryStats, LevelStats, PerQoi, SampleResult, Sobol, StudyMsg};
use crate::study::scan::MidpointWaveforms;
use crate::study::{LevelStatistics, SampleRecord, StudyEvent};

/// Turns one study's [`StudyEvent`]s into [`StudyMsg`]s.
#[derive(Clone, Debug, Default)]
pub struct Adapter {
    /// The engine's id of the study, from its plan; events of any other study are dropped.
    pub study: Option<crate::study::StudyId>,
}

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
                adding: crate::study::adaptive_run::adding_text(&p.adding),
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

/// A record as the message of grid point `index` (stored indices are informative only:
/// points are matched by key).
pub fn sample_msg_at(r: &SampleRecord, index: usize) -> StudyMsg {
    match sample_msg(r) {
        StudyMsg::SampleDone { result, .. } => StudyMsg::SampleDone { index, result },
        StudyMsg::SampleFailed { reason, .. } => StudyMsg::SampleFailed { index, reason },
        other => other,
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
            let cols = PerQoi::from_fn(|q| o.values(q));
            let n = cols
                .iter()
                .filter_map(|(_, c)| c.map(<[f64]>::len))
                .max()
                .unwrap_or(0);
            let values = (0..n)
                .map(|a| {
                    PerQoi::from_fn(|q| cols[q].and_then(|c| c.get(a)).copied().unwrap_or(f64::NAN))
                })
                .collect();
            let w = &o.waveforms;
            let f64s = |s: &[f32]| s.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
            let waves: Vec<MidpointWaveforms> = (0..n)
                .map(|a| MidpointWaveforms {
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

/// A level's statistics in the workbench's terms (quantities the case does not keep are NaN
/// with empty indices).
pub fn level_stats(s: &LevelStatistics) -> LevelStats {
    let arteries = s
        .arteries
        .iter()
        .map(|a| {
            let mut st = ArteryStats {
                mean: PerQoi::from_fn(|_| f64::NAN),
                std: PerQoi::from_fn(|_| f64::NAN),
                sobol: Default::default(),
                corr: Default::default(),
            };
            for qs in &a.quantities {
                let (q, o) = (qs.qoi, &qs.stats);
                st.mean[q] = o.mean;
                st.std[q] = o.std;
                let mut second = Vec::new();
                for (i, row) in o.second.iter().enumerate() {
                    for (j, v) in row.iter().enumerate().skip(i + 1) {
                        second.push(((i, j), *v));
                    }
                }
                st.corr[q].clone_from(&o.correlation);
                st.sobol[q] = Sobol {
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
