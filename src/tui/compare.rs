//! A second study behind the first (`pulsescope tui --compare DIR`): the mean waveforms of a
//! finished or partial study store, read once at start (read only, no lock, as `--watch`
//! opens a store), which the waveform pane draws faintly behind the visible study's curves.
//!
//! The mean is the one the workbench shows for its own studies: the unweighted pointwise mean
//! over the store's ok runs ([`RunningWave`]). Only the curves are compared; the stored
//! study's inputs are kept to say when they differ from the visible case's.

use super::inputs::InputInfo;
use super::running::RunningWave;
use crate::network::Network;
use crate::study::scan::MidpointWaveforms;
use crate::study::store;
use std::path::Path;

/// The compared study: its name and, per artery of the workbench's network, its mean p, Q
/// and A over one cycle (SI units; empty where it has no waveforms).
#[derive(Clone, Debug, PartialEq)]
pub struct Compared {
    /// The directory's name, as `--watch` names its tab.
    pub name: String,
    /// The stored case's inputs (to tell whether the visible case has the same).
    pub inputs: Vec<InputInfo>,
    /// Ok runs with waveforms the means are over.
    pub runs: usize,
    /// Per artery, in network order.
    pub mean: Vec<MidpointWaveforms>,
}

/// Why `--compare DIR` cannot be shown.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error("--compare {dir}: no such directory")]
    Missing { dir: String },
    #[error(
        "--compare {dir}: not a study directory (no {}); give the directory of a study \
         (`pulsescope study --out DIR`)",
        store::MANIFEST
    )]
    NotAStudy { dir: String },
    #[error("--compare {dir}: {source}")]
    Store {
        dir: String,
        source: store::StoreError,
    },
    #[error(
        "--compare {dir}: its network `{theirs}` has {their_count} arteries, the workbench's \
         `{ours}` has {our_count}; only studies on the same arteries can be compared"
    )]
    ArteryCount {
        dir: String,
        theirs: String,
        their_count: usize,
        ours: String,
        our_count: usize,
    },
    #[error(
        "--compare {dir}: artery {index} is {theirs} in its network, {ours} in the \
         workbench's; only studies on the same arteries can be compared"
    )]
    Artery {
        dir: String,
        index: usize,
        /// `#id name` of network `name`.
        theirs: String,
        ours: String,
    },
    #[error(
        "--compare {dir}: none of its {records} records has waveforms (no ok run yet, or a \
         case that keeps no waveforms); nothing to draw"
    )]
    NoWaveforms { dir: String, records: usize },
}

/// Reads the study store `dir` for comparison with studies on `network` (the workbench's):
/// its arteries must be the network's (same ids, in order) and it must hold at least one ok
/// run with waveforms.
pub fn load(dir: &Path, network: &Network) -> Result<Compared, CompareError> {
    let d = dir.display().to_string();
    if dir.exists() && !dir.is_dir() {
        // A file (or anything else) where a study directory was named.
        return Err(CompareError::NotAStudy { dir: d });
    }
    if !dir.is_dir() {
        return Err(CompareError::Missing { dir: d });
    }
    let store_err = |e| match e {
        store::StoreError::NotAStudy { .. } => CompareError::NotAStudy { dir: d.clone() },
        e => CompareError::Store {
            dir: d.clone(),
            source: e,
        },
    };
    let opened = store::open(dir).map_err(store_err)?;
    same_arteries(&d, &opened.study.case.scenario.network, network)?;
    let (records, _) = opened.records().map_err(store_err)?;
    let n = network.vessels.len();
    let mut acc: Vec<[RunningWave; 3]> = vec![Default::default(); n];
    let mut runs = 0;
    for r in &records {
        let Some(w) = r.output().map(|o| &o.waveforms) else {
            continue;
        };
        if w.samples_per_cycle == 0 || w.p.len() < n * w.samples_per_cycle {
            continue;
        }
        runs += 1;
        let f64s = |s: &[f32]| s.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
        for (a, slot) in acc.iter_mut().enumerate() {
            slot[0].push(&f64s(w.pressure(a)));
            slot[1].push(&f64s(w.flow(a)));
            slot[2].push(&f64s(w.area(a)));
        }
    }
    if runs == 0 {
        return Err(CompareError::NoWaveforms {
            dir: d,
            records: records.len(),
        });
    }
    let name = dir
        .file_name()
        .map_or(d.clone(), |n| n.to_string_lossy().into_owned());
    Ok(Compared {
        name,
        inputs: InputInfo::of_case(&opened.study.case),
        runs,
        mean: acc
            .iter()
            .map(|[p, q, a]| MidpointWaveforms {
                p: p.mean(),
                q: q.mean(),
                a: a.mean(),
            })
            .collect(),
    })
}

/// Whether `theirs` has the arteries of `ours` (ids in the same order).
fn same_arteries(dir: &str, theirs: &Network, ours: &Network) -> Result<(), CompareError> {
    if theirs.vessels.len() != ours.vessels.len() {
        return Err(CompareError::ArteryCount {
            dir: dir.to_string(),
            theirs: theirs.name.clone(),
            their_count: theirs.vessels.len(),
            ours: ours.name.clone(),
            our_count: ours.vessels.len(),
        });
    }
    let differs = theirs
        .vessels
        .iter()
        .zip(&ours.vessels)
        .position(|(a, b)| a.id != b.id);
    match differs {
        None => Ok(()),
        Some(i) => {
            let at = |n: &Network| {
                let v = &n.vessels[i];
                format!("#{} {} of `{}`", v.id, v.name, n.name)
            };
            Err(CompareError::Artery {
                dir: dir.to_string(),
                index: i,
                theirs: at(theirs),
                ours: at(ours),
            })
        }
    }
}

impl Compared {
    /// Whether the visible case's inputs differ from the compared study's: by their
    /// descriptions when the case's are known (`info`), else by the names of its plan
    /// (`names`); `false` while neither is known.
    pub fn other_inputs(&self, info: &[InputInfo], names: &[String]) -> bool {
        if !info.is_empty() {
            return info != self.inputs.as_slice();
        }
        !names.is_empty() && !names.iter().eq(self.inputs.iter().map(|i| &i.name))
    }
}
