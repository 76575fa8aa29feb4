//! `pulsescope tui` (the workbench, also what `pulsescope` alone opens): its arguments, handed
//! to [`crate::tui::launch`] as [`crate::tui::Options`].

use super::CliError;
use clap::Args;
use std::path::PathBuf;

/// The terminal workbench: the artery tree, waveforms, Sobol' indices and live studies.
#[derive(Args, Debug)]
pub struct TuiArgs {
    /// Follow a study directory that another process fills (read only; no runs here).
    #[arg(long, value_name = "DIR")]
    pub watch: Option<PathBuf>,
    /// Where the cases' study directories are (`<DIR>/<case>`).
    #[arg(long, value_name = "DIR", default_value = "studies")]
    pub studies: PathBuf,
    /// Worker threads of the visible study (default: available cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Target level of every case (default: each case's own; for quick checks and tests).
    #[arg(long, hide = true)]
    pub level: Option<usize>,
}

impl Default for TuiArgs {
    /// What `pulsescope` alone opens: the default cases in `studies/<case>`.
    fn default() -> Self {
        let o = crate::tui::Options::default();
        TuiArgs {
            watch: o.watch,
            studies: o.studies,
            threads: o.threads,
            level: o.level,
        }
    }
}

impl From<&TuiArgs> for crate::tui::Options {
    fn from(a: &TuiArgs) -> Self {
        crate::tui::Options {
            watch: a.watch.clone(),
            studies: a.studies.clone(),
            threads: a.threads,
            level: a.level,
        }
    }
}

/// The workbench (`pulsescope` with no command opens it with the defaults).
pub fn tui(a: &TuiArgs) -> Result<(), CliError> {
    crate::tui::launch(a.into()).map_err(|e| CliError::failed(e.to_string()))
}
