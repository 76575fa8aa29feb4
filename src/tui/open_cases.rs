//! The cases the workbench opens as tabs: the built-in three, or those of `--case NAME|FILE`
//! (in the order given), each resolved and checked before the terminal is taken, with its
//! study directory `<studies>/<case name>` ([`crate::study::Case::dir_name`], as the `study`
//! command's default).

use crate::study::case::{self, Case};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most cases the workbench opens (the keys 1-9 pick them).
pub const MAX_CASES: usize = 9;

/// One tab's case: as given (a built-in name or a file, what the study jobs resolve and a
/// detached `pulsescope study --case` is given), the case itself and its study directory.
#[derive(Clone, Debug)]
pub struct OpenCase {
    pub spec: String,
    pub case: Arc<Case>,
    pub dir: PathBuf,
}

/// Why a `--case` cannot be opened: the option's value and what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("--case {value}: {message}")]
pub struct CaseOptionError {
    pub value: String,
    pub message: String,
}

/// Resolves the cases of `specs` (the built-in cases when empty) on `network` (each case's
/// own when `None`), with their directories under `root`. Refused, naming the option and the
/// value: more than [`MAX_CASES`], a name that is neither a built-in case nor a readable case
/// file, an invalid case file, a case whose directory name cannot be made, and the same case
/// (the same study directory) twice.
pub fn resolve(
    specs: &[String],
    network: Option<&str>,
    root: &Path,
) -> Result<Vec<OpenCase>, CaseOptionError> {
    let defaults: Vec<String> = case::BUILTIN.iter().map(|s| s.to_string()).collect();
    let given = !specs.is_empty();
    let specs = if given { specs } else { &defaults[..] };
    if specs.len() > MAX_CASES {
        return Err(CaseOptionError {
            value: specs[MAX_CASES].clone(),
            message: format!(
                "given {} times: the workbench opens at most {MAX_CASES} cases (keys 1-9)",
                specs.len()
            ),
        });
    }
    let mut out: Vec<OpenCase> = Vec::with_capacity(specs.len());
    for spec in specs {
        let bad = |message: String| CaseOptionError {
            value: spec.clone(),
            message,
        };
        let c = case::resolve_on(spec, network).map_err(|e| bad(e.to_string()))?;
        let dir = root.join(c.dir_name().map_err(|e| bad(e.to_string()))?);
        if let Some(first) = out.iter().find(|o| o.dir == dir) {
            return Err(bad(format!(
                "the same case as --case {} (case `{}`, study directory {}): give each case once",
                first.spec,
                c.name,
                dir.display()
            )));
        }
        out.push(OpenCase {
            spec: spec.clone(),
            case: Arc::new(c),
            dir,
        });
    }
    Ok(out)
}
