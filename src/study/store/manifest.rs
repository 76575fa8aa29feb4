//! `DIR/manifest.json`: the study's identity (its case text and hash) and target level.
//!
//! Read only as a regular file of at most [`MAX_MANIFEST`] bytes, and trusted only when its
//! case text hashes to its `case_hash` (FNV-1a 64, [`crate::study::case::fnv1a64`]): an
//! edited or damaged manifest is refused by every reader and writer, naming both hashes. What
//! stands at `manifest.json` if it is not a file (a link that cannot be followed, a
//! directory, ...) is named, and never replaced. Written through a temporary file of the
//! writer's own (`manifest.json.tmp.<pid>`) renamed over it; a temporary file left behind (a
//! full disk, a kill) is removed when the directory is opened.

use super::read::regular_file;
use super::{io_err, CaseMismatch, StoreError, FORMAT, MANIFEST};
use crate::study::case::{fnv1a64, Case};
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::Path;
use std::time::Duration;

/// The largest manifest read (its case text is a preset of a few kB).
pub const MAX_MANIFEST: u64 = 16 << 20;

/// A temporary manifest older than this is a leftover (a manifest is written and renamed
/// within milliseconds).
const STALE_TMP: Duration = Duration::from_secs(60);

/// `DIR/manifest.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: u32,
    pub program: String,
    pub program_version: String,
    pub case_name: String,
    pub case_origin: String,
    /// FNV-1a 64 of the case text, 16 hex digits.
    pub case_hash: String,
    pub case_text: String,
    pub dim: usize,
    /// `gauss-patterson` (the isotropic grid of `level`) or `adaptive` (`level` and `points`
    /// are then those of the first generation; the grid is what replaying the records gives).
    pub rule: String,
    /// Highest level requested so far (the report's target).
    pub level: usize,
    /// Points of the grid at `level`.
    pub points: usize,
    pub inputs: Vec<String>,
    /// Directory a relative `network` path of the case is resolved against (the case file's
    /// directory when it was created), if any.
    #[serde(default)]
    pub case_dir: Option<String>,
    /// FNV-1a 64 of the network preset's text the case ran on (the built-in's or the file's,
    /// [`crate::preset::Scenario::text_hash`]), 16 hex digits. The case text names the network
    /// only by name or path, so without it a changed built-in network (a new program version)
    /// or an edited network file would go unnoticed. A resume on another network text is
    /// refused; a reader says the records were computed on another network. Absent in stores
    /// written before it was kept: their network is unchecked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub network_hash: Option<String>,
}

/// Whether the network a store's records were computed on is the one its case loads now
/// (`report --format json` writes it as `network`: `{"check": "same" | "changed" |
/// "unchecked", ...}`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "check", rename_all = "snake_case")]
pub enum NetworkCheck {
    /// The manifest's network hash is the loaded network's.
    Same,
    /// The network preset's text changed since the records were written.
    Changed {
        network: String,
        stored: String,
        now: String,
    },
    /// A store written before network hashes were kept.
    Unchecked,
}

impl NetworkCheck {
    /// The check of manifest `m` against the network `case` loads now.
    pub fn of(m: &Manifest, case: &Case) -> Self {
        let now = network_hash(case);
        match &m.network_hash {
            None => NetworkCheck::Unchecked,
            Some(h) if *h == now => NetworkCheck::Same,
            Some(h) => NetworkCheck::Changed {
                network: case.network.clone(),
                stored: h.clone(),
                now,
            },
        }
    }

    /// A line for a report, when there is something to say.
    pub fn note(&self) -> Option<String> {
        match self {
            NetworkCheck::Same => None,
            NetworkCheck::Changed {
                network,
                stored,
                now,
            } => Some(format!(
                "warning: the network `{network}` changed since these records were computed \
                 (its preset text hashed {stored} then, {now} now): the statistics are of the \
                 old network, and a resume is refused"
            )),
            NetworkCheck::Unchecked => Some(
                "note: this store predates network hashes: that its records were computed on \
                 the network its case names today is not checked"
                    .into(),
            ),
        }
    }
}

/// The 16-hex-digit hash of the network preset text `case` runs on.
fn network_hash(case: &Case) -> String {
    format!("{:016x}", case.scenario.text_hash)
}

impl Manifest {
    /// The manifest of a case at a level.
    pub fn new(case: &Case, level: usize, points: usize) -> Self {
        Manifest {
            format: FORMAT,
            program: "pulsescope".into(),
            program_version: env!("CARGO_PKG_VERSION").into(),
            case_name: case.name.clone(),
            case_origin: case.origin.clone(),
            case_hash: format!("{:016x}", case.hash),
            case_text: case.text.clone(),
            dim: case.dim(),
            rule: if case.adaptive.is_some() {
                "adaptive"
            } else {
                "gauss-patterson"
            }
            .into(),
            level,
            points,
            inputs: case.input_names(),
            case_dir: case.base_dir.clone(),
            network_hash: Some(network_hash(case)),
        }
    }
}

/// Reads the manifest of a study directory and checks that its case text is the one its hash
/// names.
pub fn read_manifest(dir: &Path) -> Result<Manifest, StoreError> {
    let path = dir.join(MANIFEST);
    let shown = path.display().to_string();
    if std::fs::symlink_metadata(&path).is_err_and(|e| e.kind() == std::io::ErrorKind::NotFound) {
        return Err(StoreError::NotAStudy {
            dir: dir.display().to_string(),
        });
    }
    regular_file(&path).map_err(|what| StoreError::Manifest {
        path: shown.clone(),
        what,
    })?;
    let mut text = String::new();
    std::fs::File::open(&path)
        .and_then(|f| f.take(MAX_MANIFEST + 1).read_to_string(&mut text))
        .map_err(|e| io_err(&path, e))?;
    if text.len() as u64 > MAX_MANIFEST {
        return Err(StoreError::Manifest {
            path: shown,
            what: format!("larger than {MAX_MANIFEST} bytes, so not a manifest"),
        });
    }
    let m: Manifest = serde_json::from_str(&text).map_err(|e| io_err(&path, e))?;
    if m.format != FORMAT {
        return Err(StoreError::Format {
            path: shown,
            found: m.format,
            expected: FORMAT,
        });
    }
    let computed = format!("{:016x}", fnv1a64(m.case_text.as_bytes()));
    if computed != m.case_hash {
        return Err(StoreError::ManifestHash {
            path: shown,
            stored: m.case_hash,
            computed,
        });
    }
    Ok(m)
}

pub(super) fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), StoreError> {
    let path = dir.join(MANIFEST);
    // A name of our own: shards starting at once may each write the (same) manifest.
    let tmp = dir.join(format!("{MANIFEST}.tmp.{}", std::process::id()));
    let text = serde_json::to_string_pretty(m).map_err(|e| io_err(&path, e))?;
    let written = std::fs::write(&tmp, text + "\n")
        .map_err(|e| io_err(&tmp, e))
        .and_then(|()| std::fs::rename(&tmp, &path).map_err(|e| io_err(&path, e)));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Removes the temporary manifests of `dir` older than a minute (left by a full disk or a
/// kill between the write and the rename); one that cannot be removed is left.
pub(super) fn remove_stale_tmp(dir: &Path) {
    let prefix = format!("{MANIFEST}.tmp.");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let stale = e
            .metadata()
            .ok()
            .filter(|m| m.is_file())
            .and_then(|m| m.modified().ok())
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age > STALE_TMP);
        if stale && e.file_name().to_string_lossy().starts_with(&prefix) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Creates the study directory and its manifest for `case` at `level` if needed (what
/// [`super::Store::open`] does before opening a record file; a cluster submission does it once
/// before its shards start). Refuses a directory made from another case text, and one where
/// something other than a manifest file stands at `manifest.json`; raises the manifest's
/// level if `level` is higher. Returns the manifest.
pub fn init(dir: &Path, case: &Case, level: usize, points: usize) -> Result<Manifest, StoreError> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    remove_stale_tmp(dir);
    let mut manifest = match read_manifest(dir) {
        Ok(m) => {
            let hash = format!("{:016x}", case.hash);
            if m.case_hash != hash || m.case_text != case.text {
                return Err(StoreError::DifferentCase(Box::new(CaseMismatch {
                    dir: dir.display().to_string(),
                    stored_name: m.case_name,
                    stored_hash: m.case_hash,
                    name: case.name.clone(),
                    hash,
                    origin: case.origin.clone(),
                })));
            }
            if let NetworkCheck::Changed {
                network,
                stored,
                now,
            } = NetworkCheck::of(&m, case)
            {
                return Err(StoreError::DifferentNetwork {
                    dir: dir.display().to_string(),
                    network,
                    stored,
                    now,
                });
            }
            m
        }
        Err(StoreError::NotAStudy { .. }) => {
            let m = Manifest::new(case, level, points);
            write_manifest(dir, &m)?;
            m
        }
        Err(e) => return Err(e),
    };
    if level > manifest.level {
        manifest.level = level;
        manifest.points = points;
        write_manifest(dir, &manifest)?;
    }
    Ok(manifest)
}
