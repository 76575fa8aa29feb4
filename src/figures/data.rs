//! A study store read for figures: the statistics of its last complete level (the same
//! [`crate::study::Study::statistics`] as `pulsescope report`), that level's polynomial chaos
//! (for `E[q | input]`), the samples of the level and the nominal run.
//!
//! Nominal run (decision): the store's centre point, xi = 0 — every input at the mean of its
//! uniform distribution, i.e. the nominal model of the case. It is the single point of the
//! level-1 grid, so every study that has statistics has it; nothing is computed on the fly,
//! which keeps `figures` fast (< 2 s) and reproducible from the store alone.

use super::FiguresError;
use crate::network::Network;
use crate::preset::{self, Layout};
use crate::study::stats::PointResult;
use crate::study::store;
use crate::study::{LevelStatistics, Qoi, Study};
use crate::uq::{Distribution, Pce};
use std::path::{Path, PathBuf};

/// One uncertain input as the figures show it.
#[derive(Clone, Debug)]
pub struct InputAxis {
    pub name: String,
    pub unit: String,
    pub distribution: Distribution,
}

/// Everything the figures of one study need.
#[derive(Debug)]
pub struct StudyData {
    pub dir: PathBuf,
    pub case: String,
    pub network: Network,
    pub layout: Layout,
    pub study: Study,
    /// Statistics of the last complete level.
    pub stats: LevelStatistics,
    /// The target level and whether every point of it ran.
    pub target_level: usize,
    pub finished: bool,
    /// The chaos of the last complete level (output columns of `study.ctx`).
    pub pce: Pce,
    /// Output vectors of the level's points (grid order) and their physical inputs.
    pub rows: Vec<Vec<f64>>,
    pub inputs_at: Vec<Vec<f64>>,
    /// Output vector of the centre point (xi = 0), when the store has it.
    pub nominal: Option<Vec<f64>>,
    /// Every point of the target grid (for the index-against-level figure).
    pub points: Vec<PointResult>,
    /// Records of the store not used (rejected, and keys with differing records), which
    /// `pulsescope report` names.
    pub unused_records: (usize, usize),
    pub inputs: Vec<InputAxis>,
}

impl StudyData {
    /// Loads a study directory (finished or not). Errors: not a study directory, no complete
    /// level yet, or a store that does not match its case.
    pub fn load(dir: &Path) -> Result<StudyData, FiguresError> {
        let shown = dir.display().to_string();
        let bad = |message: String| FiguresError::Study {
            dir: shown.clone(),
            message,
        };
        if !dir.is_dir() {
            return Err(bad("no such directory".into()));
        }
        let opened = store::open(dir).map_err(|e| bad(e.to_string()))?;
        let contents = opened.read().map_err(|e| bad(e.to_string()))?;
        let unused_records = (contents.read.rejected.len(), contents.read.conflicts.len());
        let points = contents.points;
        let study = opened.study;
        let st = study.statistics(&points).map_err(|e| bad(e.to_string()))?;
        let Some(stats) = st.statistics else {
            return Err(bad(
                "no level of the grid is complete yet, so there are no statistics to draw".into(),
            ));
        };
        let n = study.ctx.points_at(stats.level);
        let rows: Vec<Vec<f64>> = points[..n]
            .iter()
            .filter_map(|p| match p {
                PointResult::Ok(v) => Some(v.clone()),
                PointResult::Missing | PointResult::Failed(_) => None,
            })
            .collect();
        let refs: Vec<&[f64]> = rows.iter().map(|r| r.as_slice()).collect();
        let fit = study
            .ctx
            .fit(stats.level, &refs)
            .map_err(|e| bad(e.to_string()))?;
        let inputs: Vec<InputAxis> = study
            .case
            .inputs
            .iter()
            .map(|i| InputAxis {
                name: i.name.clone(),
                unit: i.parameter.unit().to_string(),
                distribution: i.distribution,
            })
            .collect();
        let inputs_at = (0..n)
            .map(|k| {
                let xi = study.grid.point(k);
                inputs
                    .iter()
                    .zip(xi)
                    .map(|(i, &x)| i.distribution.to_physical(x))
                    .collect()
            })
            .collect();
        // The centre point: every reference coordinate 0.
        let nominal = (0..n)
            .find(|&k| study.grid.point(k).iter().all(|x| x.abs() < 1e-12))
            .map(|k| rows[k].clone());
        let network = study.case.scenario.network.clone();
        let layout = preset::layout_of(&network).map_err(|e| bad(e.to_string()))?;
        Ok(StudyData {
            dir: dir.to_path_buf(),
            case: study.case.name.clone(),
            network,
            layout,
            target_level: st.target_level,
            finished: st.finished,
            stats,
            pce: fit.pce,
            rows,
            inputs_at,
            nominal,
            points,
            unused_records,
            inputs,
            study,
        })
    }

    /// Index of `q` among the case's kept quantities.
    pub fn qoi_index(&self, q: Qoi) -> Option<usize> {
        self.study.ctx.quantity_index(q)
    }

    /// The kept quantities' names, for error messages.
    pub fn kept(&self) -> String {
        let v: Vec<&str> = self
            .study
            .case
            .quantities
            .iter()
            .map(|q| q.name())
            .collect();
        v.join(", ")
    }

    /// The words every title ends with: case, network, level and run count.
    pub fn title_tail(&self) -> String {
        let partial = if self.finished || self.stats.level == self.target_level {
            String::new()
        } else {
            format!(" of {}, not finished", self.target_level)
        };
        format!(
            "{}, {}, level {}{} ({} runs)",
            self.case, self.network.name, self.stats.level, partial, self.stats.points
        )
    }

    /// Output column of quantity index `q` at vessel index `v`.
    pub fn column(&self, q: usize, v: usize) -> usize {
        self.study.ctx.artery_column(q, v)
    }

    /// The nominal value of column `col`, if the centre point is in the store.
    pub fn nominal_at(&self, col: usize) -> Option<f64> {
        self.nominal.as_ref().map(|r| r[col])
    }
}
