//! The one way into a study directory for reading: [`open`] (the manifest, the case it holds
//! and the study it defines), then [`StudyDir::read`] (its records and point results).
//!
//! `report`, `predict`, `figures` and the workbench (its `--watch` and the directory a case
//! writes to) all open a directory this way; no lock is taken, so a directory another process
//! writes can be read at any time.

use super::check::RecordCheck;
use super::manifest::{remove_stale_tmp, NetworkCheck};
use super::read::{records, samples, ReadReport, StoredSample};
use super::{read_manifest, Follower, Manifest, StoreError};
use crate::study::adaptive_run::replay;
use crate::study::case;
use crate::study::record::SampleRecord;
use crate::study::stats::PointResult;
use crate::study::Study;
use std::path::{Path, PathBuf};

/// A study directory opened for reading: its manifest and the study the manifest's case
/// defines at the manifest's level (the highest level requested so far); for an adaptive
/// case, at the grid its records give ([`crate::study::adaptive_run::replay`]).
#[derive(Clone, Debug)]
pub struct StudyDir {
    pub dir: PathBuf,
    pub manifest: Manifest,
    pub study: Study,
    /// The checks of its records (its case, its grid at the manifest's level).
    pub check: RecordCheck,
    /// Whether its records were computed on the network its case loads now.
    pub network: NetworkCheck,
}

/// What a study directory's records hold.
#[derive(Clone, Debug)]
pub struct Contents {
    /// The records used (the first of each key), without waveforms.
    pub samples: Vec<StoredSample>,
    /// What reading found besides them (files, torn lines, duplicates).
    pub read: ReadReport,
    /// The result of every point of the study's grid (`Missing` where there is no record).
    pub points: Vec<PointResult>,
}

/// Opens the study directory `dir` for reading: reads its manifest (checking its case text
/// against its hash) and builds the study of the case it holds. Errors: not a study
/// directory, something else than a manifest at `manifest.json`, an unreadable or edited
/// manifest, or a stored case that no longer loads. Removes leftover temporary manifests.
pub fn open(dir: &Path) -> Result<StudyDir, StoreError> {
    let manifest = read_manifest(dir)?;
    remove_stale_tmp(dir);
    let bad = |message: String| StoreError::StoredCase {
        dir: dir.display().to_string(),
        message,
    };
    let case = case::parse(
        &manifest.case_text,
        &manifest.case_origin,
        manifest.case_dir.as_deref().map(Path::new),
    )
    .map_err(|e| bad(e.to_string()))?;
    let study = if case.adaptive.is_some() {
        // The grid is what the records give: replayed through an any-point check first.
        let any = RecordCheck::any_point(&case, &manifest.case_hash);
        let (stored, _) = samples(dir, &any)?;
        replay(&case, &stored)
            .map_err(|e| bad(e.to_string()))?
            .study
    } else {
        Study::new(case, Some(manifest.level)).map_err(|e| bad(e.to_string()))?
    };
    let check = RecordCheck::new(&study.case, &study.grid, &manifest.case_hash);
    let network = NetworkCheck::of(&manifest, &study.case);
    Ok(StudyDir {
        dir: dir.to_path_buf(),
        network,
        manifest,
        study,
        check,
    })
}

impl StudyDir {
    /// The records (without waveforms) and the point results of the study's grid.
    pub fn read(&self) -> Result<Contents, StoreError> {
        let (samples, read) = samples(&self.dir, &self.check)?;
        let points =
            self.study
                .points_from_store(&samples)
                .map_err(|e| StoreError::StoredCase {
                    dir: self.dir.display().to_string(),
                    message: e.to_string(),
                })?;
        Ok(Contents {
            samples,
            read,
            points,
        })
    }

    /// The full records (with waveforms).
    pub fn records(&self) -> Result<(Vec<SampleRecord>, ReadReport), StoreError> {
        records(&self.dir, &self.check)
    }

    /// A follower of the directory's records, from the start, with the same checks.
    pub fn follower(&self) -> Follower {
        Follower::new(&self.dir, self.check.clone())
    }
}
