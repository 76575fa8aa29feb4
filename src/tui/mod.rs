//! The workbench: a terminal UI over studies and quick scans of the 55-artery model.
//!
//! One channel, one receiver, no async runtime: the input thread, the ticker, the study
//! workers and the scan job all send [`Event`]s on clones of one `std::sync::mpsc::Sender`.
//! The loop blocks for the next event, drains everything pending, applies it with
//! [`App::update`] (which returns the [`Effect`]s to carry out) and draws once per tick at most
//! ([`ui::draw`], a pure function of `&App`).
//!
//! The terminal is restored on every way out: a guard leaves the alternate screen and raw mode
//! on drop, a panic hook restores it before the panic message prints, Ctrl-C arrives as a key
//! in raw mode, and SIGTERM/SIGHUP/SIGINT set a flag the ticker turns into [`Event::Terminate`].

pub mod adapter;
pub mod app;
pub mod data;
pub mod engine;
pub mod export;
#[doc(hidden)]
pub mod fixture;
pub mod launch;
mod running;
pub mod scan;
pub mod theme;
pub mod ui;
pub mod widgets;

pub use app::{App, Effect, Event};
pub use launch::{launch, LaunchError, Options};

use crossterm::event as ct;
use crossterm::terminal::{self, EnterAlternateScreen, LeaveAlternateScreen};
use crossterm::{cursor, execute};
use ratatui::backend::CrosstermBackend;
use ratatui::Terminal;
use std::io::{self, Stdout};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Once};
use std::time::{Duration, Instant};

/// Time between ticks (the redraw rate is at most one frame per tick).
pub const TICK: Duration = Duration::from_millis(40);

/// What carries out the [`Effect`]s of the App: study runs and scan jobs.
pub trait Engine {
    fn apply(&mut self, fx: Effect);
    /// Stops everything (called once, before the terminal is restored).
    fn shutdown(&mut self);
}

/// Leaves the alternate screen and raw mode when dropped.
pub struct TerminalGuard {
    pub terminal: Terminal<CrosstermBackend<Stdout>>,
}

/// Puts the terminal back: raw mode off, main screen, cursor shown. Safe to call twice.
pub fn restore_terminal() {
    let _ = terminal::disable_raw_mode();
    let _ = execute!(
        io::stdout(),
        ct::DisableMouseCapture,
        LeaveAlternateScreen,
        cursor::Show
    );
}

impl TerminalGuard {
    /// Raw mode, alternate screen, hidden cursor; and the panic hook that restores first.
    pub fn enter() -> io::Result<TerminalGuard> {
        static HOOK: Once = Once::new();
        HOOK.call_once(|| {
            let previous = std::panic::take_hook();
            std::panic::set_hook(Box::new(move |info| {
                restore_terminal();
                previous(info);
            }));
        });
        terminal::enable_raw_mode()?;
        let mut out = io::stdout();
        if let Err(e) = execute!(out, EnterAlternateScreen, cursor::Hide) {
            restore_terminal();
            return Err(e);
        }
        match Terminal::new(CrosstermBackend::new(out)) {
            Ok(terminal) => Ok(TerminalGuard { terminal }),
            Err(e) => {
                restore_terminal();
                Err(e)
            }
        }
    }
}

impl Drop for TerminalGuard {
    fn drop(&mut self) {
        restore_terminal();
    }
}

/// Spawns the input thread: terminal events until `stop` is set or the receiver is gone.
fn spawn_input(tx: Sender<Event>, stop: Arc<AtomicBool>) -> io::Result<()> {
    std::thread::Builder::new()
        .name("input".into())
        .spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                match ct::poll(Duration::from_millis(100)) {
                    Ok(true) => match ct::read() {
                        Ok(e) => {
                            if tx.send(Event::Input(e)).is_err() {
                                return;
                            }
                        }
                        Err(_) => return,
                    },
                    Ok(false) => {}
                    Err(_) => return,
                }
            }
        })
        .map(|_| ())
}

/// Spawns the ticker: a tick every [`TICK`], and [`Event::Terminate`] once a signal arrived.
fn spawn_ticker(
    tx: Sender<Event>,
    stop: Arc<AtomicBool>,
    signal: Arc<AtomicBool>,
) -> io::Result<()> {
    std::thread::Builder::new()
        .name("tick".into())
        .spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                std::thread::sleep(TICK);
                if signal.swap(false, Ordering::Relaxed) && tx.send(Event::Terminate).is_err() {
                    return;
                }
                if tx.send(Event::Tick(Instant::now())).is_err() {
                    return;
                }
            }
        })
        .map(|_| ())
}

/// Runs the workbench until the user quits (or a signal asks it to): takes over the
/// terminal, starts `engine` on the App's first effects, and restores everything on the way
/// out.
pub fn run(
    mut app: App,
    tx: Sender<Event>,
    rx: Receiver<Event>,
    engine: &mut dyn Engine,
) -> io::Result<()> {
    let signal = Arc::new(AtomicBool::new(false));
    for sig in [
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGHUP,
        signal_hook::consts::SIGINT,
    ] {
        signal_hook::flag::register(sig, Arc::clone(&signal))?;
    }
    let stop = Arc::new(AtomicBool::new(false));
    let mut guard = TerminalGuard::enter()?;
    let result = (|| -> io::Result<()> {
        spawn_input(tx.clone(), Arc::clone(&stop))?;
        spawn_ticker(tx.clone(), Arc::clone(&stop), Arc::clone(&signal))?;
        drop(tx);
        for fx in app.start() {
            engine.apply(fx);
        }
        guard.terminal.draw(|f| ui::draw(f, &app))?;
        while !app.quit {
            let Ok(first) = rx.recv() else { break };
            // Drain the burst, apply all of it, then draw once if a tick was in it.
            let mut tick = false;
            let mut next = Some(first);
            while let Some(ev) = next.take() {
                tick |= matches!(ev, Event::Tick(_));
                for fx in app.update(ev) {
                    engine.apply(fx);
                }
                if app.quit {
                    break;
                }
                next = rx.try_recv().ok();
            }
            if tick && !app.quit {
                guard.terminal.draw(|f| ui::draw(f, &app))?;
            }
        }
        Ok(())
    })();
    stop.store(true, Ordering::Relaxed);
    engine.shutdown();
    drop(guard);
    result
}

/// A channel for [`run`].
pub fn channel() -> (Sender<Event>, Receiver<Event>) {
    mpsc::channel()
}
