//! `pulsescope tui` (the workbench, also what `pulsescope` alone opens): its arguments, handed
//! to [`crate::tui::launch`] as [`crate::tui::Options`].

use super::CliError;
use crate::tui::theme::ColorChoice;
use clap::{Args, ValueEnum};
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
    /// Worker threads of the visible study (default: available cores; at most a few per core).
    #[arg(long, value_parser = super::threads_arg)]
    pub threads: Option<usize>,
    /// Target level of every case (default: each case's own; for quick checks and tests).
    #[arg(long, hide = true, value_parser = super::level_arg)]
    pub level: Option<usize>,
    /// Colours: detected from NO_COLOR, COLORTERM and TERM, or as given.
    #[arg(long, value_enum, value_name = "WHEN", default_value_t = ColorArg::Auto)]
    pub color: ColorArg,
    /// Leave the mouse to the terminal (its text selection works; no clicks in the workbench).
    #[arg(long)]
    pub no_mouse: bool,
    /// Network every case runs on: a built-in network preset (network55, network55-paper-beta)
    /// or a preset file; default: each case's own (studies then go to studies/<case>-<network>).
    #[arg(long)]
    pub network: Option<String>,
    /// Open this case as a tab (a built-in case name or a case file; again for more, at most
    /// 9, keys 1-9); default: the built-in cases. Its study is `<studies>/<case name>`.
    #[arg(long = "case", value_name = "NAME|FILE", conflicts_with = "watch")]
    pub cases: Vec<String>,
    /// Draw this study directory's mean waveforms faintly behind the visible study's (read
    /// once at start; its arteries must be the workbench network's).
    #[arg(long, value_name = "DIR")]
    pub compare: Option<PathBuf>,
}

/// The values of `--color`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColorArg {
    /// NO_COLOR set: none; COLORTERM=truecolor|24bit: RGB; TERM=*-256color: 256; else 16.
    Auto,
    /// 24-bit RGB.
    Truecolor,
    /// The xterm 256-colour palette.
    #[value(name = "256")]
    C256,
    /// The 16 ANSI colours.
    #[value(name = "16")]
    C16,
    /// No colours.
    Never,
}

impl From<ColorArg> for ColorChoice {
    fn from(c: ColorArg) -> Self {
        match c {
            ColorArg::Auto => ColorChoice::Auto,
            ColorArg::Truecolor => ColorChoice::TrueColor,
            ColorArg::C256 => ColorChoice::Ansi256,
            ColorArg::C16 => ColorChoice::Ansi16,
            ColorArg::Never => ColorChoice::Never,
        }
    }
}

impl From<ColorChoice> for ColorArg {
    fn from(c: ColorChoice) -> Self {
        match c {
            ColorChoice::Auto => ColorArg::Auto,
            ColorChoice::TrueColor => ColorArg::Truecolor,
            ColorChoice::Ansi256 => ColorArg::C256,
            ColorChoice::Ansi16 => ColorArg::C16,
            ColorChoice::Never => ColorArg::Never,
        }
    }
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
            color: o.color.into(),
            no_mouse: !o.mouse,
            network: o.network,
            cases: o.cases,
            compare: o.compare,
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
            color: a.color.into(),
            mouse: !a.no_mouse,
            network: a.network.clone(),
            cases: a.cases.clone(),
            compare: a.compare.clone(),
        }
    }
}

/// The workbench (`pulsescope` with no command opens it with the defaults).
pub fn tui(a: &TuiArgs) -> Result<(), CliError> {
    crate::tui::launch(a.into()).map_err(|e| match e {
        crate::tui::LaunchError::Signal(n) => CliError {
            code: 128 + n,
            message: e.to_string(),
        },
        e @ (crate::tui::LaunchError::Case(_)
        | crate::tui::LaunchError::CaseAndWatch
        | crate::tui::LaunchError::Compare(_)) => CliError::input(e.to_string()),
        e => CliError::failed(e.to_string()),
    })
}
