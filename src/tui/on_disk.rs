//! What the engine learns from a study's store without running anything: whether a hidden
//! case is complete on disk ([`complete`], for its tab), and each complete level's own
//! statistics from the points of a store read at once ([`level_done`], so that a reopened
//! study shows the change between its last two levels).

use super::adapter::level_stats;
use super::data::StudyMsg;
use crate::study::stats::PointResult;
use crate::study::store;
use crate::study::Study;
use std::path::Path;

/// Whether the study of case `spec` (on `network`, to `level`: the workbench's settings) has a
/// record, ok or failed, for every point of its target grid in `dir`. Reads only and takes no
/// lock; anything that keeps the store from being read (no store, another case, a damaged
/// manifest) is "not complete": the study says why when it is visited.
pub fn complete(spec: &str, network: Option<&str>, dir: &Path, level: Option<usize>) -> bool {
    if !store::is_study_dir(dir) {
        return false;
    }
    let Ok(case) = crate::study::case::resolve_on(spec, network) else {
        return false;
    };
    if case.adaptive.is_some() {
        return adaptive_complete(case, dir);
    }
    let Ok(study) = Study::new(case, level) else {
        return false;
    };
    let Ok(opened) = store::open(dir) else {
        return false;
    };
    if opened.manifest.case_hash != format!("{:016x}", study.case.hash)
        || opened.study.level < study.level
    {
        return false;
    }
    let Ok(contents) = opened.read() else {
        return false;
    };
    let n = study.ctx.points_at(study.level);
    contents.points.len() >= n
        && contents.points[..n]
            .iter()
            .all(|p| !matches!(p, PointResult::Missing))
}

/// Whether the adaptive study of `case` in `dir` has ended: its records, replayed through
/// the grid, make the refinement stop (tolerance, budget, every direction at its top level),
/// or a point of its pending generation failed (a failure stops the refinement). A store
/// with only the first generations on disk is not complete, however many of its points are.
fn adaptive_complete(case: crate::study::case::Case, dir: &Path) -> bool {
    let Ok(opened) = store::open(dir) else {
        return false;
    };
    if opened.manifest.case_hash != format!("{:016x}", case.hash) {
        return false;
    }
    let Ok(contents) = opened.read() else {
        return false;
    };
    let Ok(r) = crate::study::adaptive_run::replay(&case, &contents.samples) else {
        return false;
    };
    r.grid.stop().is_some() || r.points.iter().any(|p| matches!(p, PointResult::Failed(_)))
}

/// The statistics of level `level` alone, from `points` of the whole grid (the points above
/// the level left out), as the message the study sent when that level completed; `None` when
/// the level is not complete.
pub fn level_done(study: &Study, points: &[PointResult], level: usize) -> Option<StudyMsg> {
    let n = study.ctx.points_at(level).min(points.len());
    let mut upto = points[..n].to_vec();
    upto.resize(points.len(), PointResult::Missing);
    let st = study.statistics(&upto).ok()?.statistics?;
    (st.level == level).then(|| StudyMsg::LevelDone(level_stats(&st)))
}
