//! `pulsescope study` and `pulsescope report` (being built: see the studies issue).

use super::CliError;
use clap::Args;

/// Runs a study (sparse-grid UQ of a case) into a study directory, resuming it if present.
#[derive(Args, Debug)]
pub struct StudyArgs {}

/// Statistics of a study directory (finished or still running).
#[derive(Args, Debug)]
pub struct ReportArgs {}

pub fn study(_a: &StudyArgs) -> Result<(), CliError> {
    Err(CliError::failed("study: not built yet"))
}

pub fn report(_a: &ReportArgs) -> Result<(), CliError> {
    Err(CliError::failed("report: not built yet"))
}
