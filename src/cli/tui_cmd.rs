//! `pulsescope tui` (the workbench, also the default command) and `pulsescope scan`
//! (being built: see the workbench issue).

use super::CliError;
use clap::Args;

/// The terminal workbench.
#[derive(Args, Debug, Default)]
pub struct TuiArgs {}

/// Parameter sweeps of the deterministic model.
#[derive(Args, Debug)]
pub struct ScanArgs {}

pub fn tui(_a: &TuiArgs) -> Result<(), CliError> {
    Err(CliError::failed(
        "the workbench is not built yet; see `pulsescope --help`",
    ))
}

pub fn scan(_a: &ScanArgs) -> Result<(), CliError> {
    Err(CliError::failed("scan: not built yet"))
}
