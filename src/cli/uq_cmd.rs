//! `pulsescope design` and `pulsescope analyze`.

use super::{CliError, Format};
use clap::Args;

#[derive(Args, Debug)]
pub struct DesignArgs {
    #[arg(long)]
    pub dim: usize,
    #[arg(long)]
    pub level: usize,
    #[arg(long, default_value = "csv")]
    pub format: Format,
}

#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    #[arg(long)]
    pub design: std::path::PathBuf,
    #[arg(long)]
    pub values: std::path::PathBuf,
}

pub fn design(_args: &DesignArgs) -> Result<(), CliError> {
    Err(CliError::failed("design: not built yet"))
}

pub fn analyze(_args: &AnalyzeArgs) -> Result<(), CliError> {
    Err(CliError::failed("analyze: not built yet"))
}
