//! The workbench: a terminal UI over studies and quick scans of the 55-artery model.
//!
//! One channel, one receiver, no async runtime: the input thread, the ticker, the study
//! workers and the scan job all send [`Event`]s on clones of one `std::sync::mpsc::Sender`.
//! The loop blocks for the next event, drains everything pending, applies it with
//! [`App::update`] (which returns the [`Effect`]s to carry out) and draws ([`ui::draw`], a
//! pure function of `&App`). Input is applied first and other events for at most
//! [`APPLY_BUDGET`] per round, so a flood of study samples never holds a key back for more
//! than a frame; `PULSESCOPE_FRAME_LOG=PATH` logs every frame's time and key latency.
//!
//! For slow links (SSH), a frame goes to the terminal only when it differs from the last one
//! sent (the screen is rendered into a scratch buffer and compared first, so an idle
//! workbench writes nothing at all), and at most every [`FRAME`] (about 3 frames/s) while only
//! the studies and the clock change it; a key, a click or a resize is answered at once.
//! ratatui sends only the cells that changed between two frames.
//!
//! The terminal is restored on every way out: a guard leaves the alternate screen and raw mode
//! on drop, a panic hook restores it before the panic message prints, Ctrl-C arrives as a key
//! in raw mode, and SIGTERM/SIGHUP/SIGINT set a flag the ticker turns into [`Event::Terminate`];
//! the workbench then ends as on `q` and [`run`] says which signal it was ([`Exit::Signal`]), so
//! that the process exits with 128 + n.

pub mod adapter;
pub mod app;
pub mod case;
pub mod compare;
pub mod convergence;
pub mod data;
pub mod engine;
pub mod event;
pub mod export;
#[doc(hidden)]
pub mod fixture;
mod frame_log;
pub mod inputs;
pub mod keys;
pub mod launch;
pub mod layout;
pub mod on_disk;
pub mod open_cases;
mod run_loop;
mod running;
pub mod scan;
pub mod scan_mode;
pub mod sgr16;
pub mod theme;
pub mod ui;
pub mod views;
pub mod widgets;

pub use app::App;
pub use event::{Effect, Event};
pub use launch::{launch, LaunchError, Options};
pub use run_loop::{
    channel, restore_terminal, run, Ended, Engine, Exit, TerminalGuard, EVENTS_WITH_INPUT, FRAME,
    TICK,
};
