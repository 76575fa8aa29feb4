//! The workbench's front door: its [`Options`] and [`launch`].

use super::app::App;
use super::data::RunId;
use super::engine::{StudyConfig, Workers};
use super::run_loop::{channel, run, Ended, Exit};
use super::theme::{ColorChoice, Theme};
use crate::study::scan::ScanParams;
use crate::study::store;
use std::path::PathBuf;
use std::sync::Arc;

/// How the workbench opens.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// Follow a study directory that another process fills (read only; no runs here).
    pub watch: Option<PathBuf>,
    /// Where the cases' study directories are (`<studies>/<case>`).
    pub studies: PathBuf,
    /// Worker threads of the visible study (`None`: available cores).
    pub threads: Option<usize>,
    /// Target level of every case (`None`: each case's own).
    pub level: Option<usize>,
    /// The colour depth (`Auto`: detected from `NO_COLOR`, `COLORTERM`, `TERM`).
    pub color: ColorChoice,
    /// Capture the mouse (off: the terminal's own text selection works).
    pub mouse: bool,
    /// The network the cases run on (`None`: each case's own, [`crate::preset::DEFAULT_NETWORK`]
    /// for the built-in cases); the scan mode uses it too.
    pub network: Option<String>,
    /// The cases to open as tabs (`--case NAME|FILE`, in order; empty: the built-in cases).
    pub cases: Vec<String>,
    /// A study directory whose mean waveforms are drawn faintly behind the visible study's
    /// (`--compare DIR`, read once at start).
    pub compare: Option<PathBuf>,
}

impl Default for Options {
    /// What `pulsescope` alone opens: the built-in cases in `studies/<case>`.
    fn default() -> Self {
        Options {
            watch: None,
            studies: PathBuf::from("studies"),
            threads: None,
            level: None,
            color: ColorChoice::Auto,
            mouse: true,
            network: None,
            cases: Vec::new(),
            compare: None,
        }
    }
}

/// Why the workbench could not open (or closed on a terminal failure).
#[derive(Debug, thiserror::Error)]
pub enum LaunchError {
    #[error(transparent)]
    Preset(#[from] crate::preset::PresetError),
    #[error(
        "--watch {dir}: not a study directory (no {manifest}); start one with `pulsescope study --case NAME --out {dir}`"
    )]
    NotAStudy { dir: String, manifest: &'static str },
    #[error("--watch {dir}: {source}")]
    Store {
        dir: String,
        source: store::StoreError,
    },
    #[error(transparent)]
    Case(#[from] super::open_cases::CaseOptionError),
    #[error("--case and --watch: --watch follows one study directory; give one or the other")]
    CaseAndWatch,
    #[error(transparent)]
    Compare(#[from] super::compare::CompareError),
    #[error("terminal: {0}")]
    Terminal(#[from] std::io::Error),
    /// Studies stopped with an error (`case: message`, one a line); printed when the
    /// workbench closes, which then exits with a failure.
    #[error("{}", .0.join("\n"))]
    Studies(Vec<String>),
    /// A signal ended the workbench (its number): the process exits with 128 + n.
    #[error("the workbench was stopped by {}", signal_hook::low_level::signal_name(*.0).unwrap_or("a signal"))]
    Signal(i32),
}

/// Opens the workbench: the studies of the built-in cases (or of `options.cases`) under
/// `options.studies`, or the study directory `options.watch` another process fills. Every
/// case, and the `options.compare` study, is resolved and checked before the terminal is
/// taken.
pub fn launch(options: Options) -> Result<(), LaunchError> {
    if options.watch.is_some() && !options.cases.is_empty() {
        return Err(LaunchError::CaseAndWatch);
    }
    let sc = crate::preset::resolve(
        options
            .network
            .as_deref()
            .unwrap_or(crate::preset::DEFAULT_NETWORK),
    )?;
    let params = ScanParams::nominal(&sc);
    let theme = Theme::for_choice(options.color);
    let threads = options
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let config = StudyConfig {
        root: options.studies.clone(),
        level: options.level,
        threads: threads.max(1),
        network: options.network.clone(),
    };
    let compared = match &options.compare {
        Some(dir) => Some(super::compare::load(dir, &sc.network)?),
        None => None,
    };
    let (tx, rx) = channel();
    let scenario = Arc::new(sc);
    if let Some(dir) = &options.watch {
        let opened = store::open(dir).map_err(|e| match e {
            store::StoreError::NotAStudy { .. } => LaunchError::NotAStudy {
                dir: dir.display().to_string(),
                manifest: store::MANIFEST,
            },
            e => LaunchError::Store {
                dir: dir.display().to_string(),
                source: e,
            },
        })?;
        let name = dir
            .file_name()
            .map_or("study".to_string(), |n| n.to_string_lossy().into_owned());
        let mut app = App::for_network(&scenario.network, &[&name], params, theme);
        app.set_case_inputs(0, super::inputs::InputInfo::of_case(&opened.study.case));
        let id: RunId = app.watch_first_case(&opened.study.case.scenario.network.name);
        if let Some(c) = compared {
            app.set_compared(c);
        }
        let mut workers = Workers::new(tx.clone(), Arc::clone(&scenario), config, &[]);
        workers.watch(dir.clone(), id);
        return ended(run(app, tx, rx, &mut workers, options.mouse)?);
    }
    let cases =
        super::open_cases::resolve(&options.cases, options.network.as_deref(), &options.studies)?;
    let mut app = App::for_cases(&scenario.network, &cases, params, theme);
    if let Some(c) = compared {
        app.set_compared(c);
    }
    let mut workers = Workers::for_cases(tx.clone(), scenario, config, &cases);
    ended(run(app, tx, rx, &mut workers, options.mouse)?)
}

/// `Ok` when the user quit, [`LaunchError::Signal`] when a signal ended the workbench,
/// [`LaunchError::Studies`] when a study stopped with an error.
fn ended(e: Ended) -> Result<(), LaunchError> {
    match e.exit {
        Exit::Signal(n) => Err(LaunchError::Signal(n)),
        Exit::Quit if !e.errors.is_empty() => Err(LaunchError::Studies(e.errors)),
        Exit::Quit => Ok(()),
    }
}
