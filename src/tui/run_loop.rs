//! The run loop of the workbench: the terminal guard, the input and tick threads, the fair
//! drain of events and the frames (see the module doc of [`crate::tui`]).

use super::app::App;
use super::event::{Effect, Event};
use super::frame_log;
use super::sgr16::TermOut;
use super::ui;
use crossterm::event as ct;
use crossterm::terminal::{self, EnterAlternateScreen, LeaveAlternateScreen};
use crossterm::{cursor, execute};
use ratatui::backend::CrosstermBackend;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::Terminal;
use std::collections::VecDeque;
use std::io::{self, Stdout};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Once};
use std::time::{Duration, Instant};

/// Time between ticks.
pub const TICK: Duration = Duration::from_millis(40);

/// The shortest time between two frames that no input asked for (about 3 frames/s: a
/// warm-started study streams ~2x more runs a second than a cold one, and at 10 frames/s the
/// stream reached the 5 KB/s target at 120x40; measured 3.1 KB/s at this rate). Keys, clicks
/// and resizes are drawn at once regardless.
pub const FRAME: Duration = Duration::from_millis(300);

/// What carries out the [`Effect`]s of the App: study runs and scan jobs.
pub trait Engine {
    fn apply(&mut self, fx: Effect);
    /// Stops everything (called once, before the terminal is restored).
    fn shutdown(&mut self);
}

/// Leaves the alternate screen and raw mode when dropped.
pub struct TerminalGuard {
    pub terminal: Terminal<CrosstermBackend<TermOut<Stdout>>>,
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
        TerminalGuard::enter_with(false)
    }

    /// [`TerminalGuard::enter`], with mouse capture if `mouse`: button presses, releases and
    /// the wheel in SGR encoding (modes 1000 and 1006; no motion tracking, which would send
    /// a report for every cell the pointer crosses over the link).
    pub fn enter_with(mouse: bool) -> io::Result<TerminalGuard> {
        TerminalGuard::enter_at(mouse, false)
    }

    /// [`TerminalGuard::enter_with`]; with `sixteen` (the 16-colour theme) the colours are
    /// written as the 16-colour SGR codes ([`TermOut`]).
    pub fn enter_at(mouse: bool, sixteen: bool) -> io::Result<TerminalGuard> {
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
        if mouse {
            use std::io::Write;
            if let Err(e) = out
                .write_all(b"\x1b[?1000h\x1b[?1006h")
                .and_then(|()| out.flush())
            {
                restore_terminal();
                return Err(e);
            }
        }
        match Terminal::new(CrosstermBackend::new(TermOut::new(out, sixteen))) {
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

/// Spawns the input thread: terminal events until `stop` is set or the receiver is gone
/// (each read stamped into `reads` for the frame log, when there is one).
fn spawn_input(
    tx: Sender<Event>,
    stop: Arc<AtomicBool>,
    reads: Option<frame_log::ReadTimes>,
) -> io::Result<()> {
    std::thread::Builder::new()
        .name("input".into())
        .spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                match ct::poll(Duration::from_millis(100)) {
                    Ok(true) => match ct::read() {
                        Ok(e) => {
                            if let Some(q) = &reads {
                                if let Ok(mut q) = q.lock() {
                                    q.push_back(Instant::now());
                                }
                            }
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

/// Spawns the ticker: a tick every [`TICK`], and [`Event::Terminate`] once a signal arrived
/// (`signal` holds its number).
fn spawn_ticker(
    tx: Sender<Event>,
    stop: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
) -> io::Result<()> {
    std::thread::Builder::new()
        .name("tick".into())
        .spawn(move || {
            let mut told = false;
            while !stop.load(Ordering::Relaxed) {
                std::thread::sleep(TICK);
                if !told && signal.load(Ordering::Relaxed) != 0 {
                    told = true;
                    if tx.send(Event::Terminate).is_err() {
                        return;
                    }
                }
                if tx.send(Event::Tick(Instant::now())).is_err() {
                    return;
                }
            }
        })
        .map(|_| ())
}

/// Sends frames to the terminal only when they changed, and no more often than [`FRAME`]
/// unless asked to.
struct Frames {
    last: Option<Buffer>,
    sent: Option<Instant>,
}

impl Frames {
    /// Draws `app` if its screen differs from the last frame sent; `now` forces the check
    /// (input), otherwise it waits until [`FRAME`] has passed since the last frame.
    /// Returns whether it rendered (`None`: too early) and then whether the frame was sent.
    fn draw(
        &mut self,
        terminal: &mut Terminal<CrosstermBackend<TermOut<Stdout>>>,
        app: &App,
        now: bool,
    ) -> io::Result<Option<bool>> {
        if !now && self.sent.is_some_and(|t| t.elapsed() < FRAME) {
            return Ok(None);
        }
        let size = terminal.size()?;
        let area = Rect::new(0, 0, size.width, size.height);
        let mut buf = Buffer::empty(area);
        ui::render(app, area, &mut buf);
        if self.last.as_ref() == Some(&buf) {
            return Ok(Some(false));
        }
        terminal.draw(|f| {
            if f.area() == area {
                f.buffer_mut().content.clone_from(&buf.content);
            } else {
                ui::draw(f, app);
            }
        })?;
        self.last = Some(buf);
        self.sent = Some(Instant::now());
        Ok(Some(true))
    }
}

/// The longest the loop applies study and scan events before it draws and looks for input
/// again. A watched store or a fast study can deliver thousands of samples in one burst
/// (~40 µs each with waveforms); applied in one go they would hold a key back for tens of
/// milliseconds. The rest waits in the loop's backlog for the next round.
const APPLY_BUDGET: Duration = Duration::from_millis(8);

/// Study events applied in a round that has input (see [`apply_backlog`]).
pub const EVENTS_WITH_INPUT: usize = 16;

/// Applies `backlog`: terminal input if there is any (in order; the frame follows at once, so
/// a key held down during a burst is answered by the next frame, with at most
/// [`EVENTS_WITH_INPUT`] study events; study messages carry their run id, so applying a key
/// before them is safe), else the other events in order for at
/// most [`APPLY_BUDGET`], stopping early when new input arrives on `rx` (looked for every
/// few events). Returns whether input was applied.
fn apply_backlog(
    app: &mut App,
    engine: &mut dyn Engine,
    backlog: &mut VecDeque<Event>,
    rx: &Receiver<Event>,
    log: &mut Option<frame_log::FrameLog>,
) -> bool {
    let (inputs, rest): (VecDeque<Event>, VecDeque<Event>) = backlog
        .drain(..)
        .partition(|e| matches!(e, Event::Input(_)));
    *backlog = rest;
    let input = !inputs.is_empty();
    for ev in inputs {
        if let Some(l) = log.as_mut() {
            l.input_applied();
        }
        for fx in app.update(ev) {
            engine.apply(fx);
        }
        if app.quit() {
            return input;
        }
    }
    if input {
        // Draw the keys' frame now; a few study events go along (each takes microseconds),
        // so that unbroken input (a held key, a wheel burst, a paste) cannot starve the study.
        for ev in backlog.drain(..backlog.len().min(EVENTS_WITH_INPUT)) {
            if let Some(l) = log.as_mut() {
                l.event_applied();
            }
            for fx in app.update(ev) {
                engine.apply(fx);
            }
        }
        return true;
    }
    let t0 = Instant::now();
    let mut applied = 0usize;
    while let Some(ev) = backlog.pop_front() {
        if let Some(l) = log.as_mut() {
            l.event_applied();
        }
        for fx in app.update(ev) {
            engine.apply(fx);
        }
        applied += 1;
        if app.quit() || t0.elapsed() >= APPLY_BUDGET {
            break;
        }
        // A key that arrives meanwhile is answered first (the next round takes it).
        if applied.is_multiple_of(16) {
            let before = backlog.len();
            backlog.extend(rx.try_iter());
            if backlog
                .iter()
                .skip(before)
                .any(|e| matches!(e, Event::Input(_)))
            {
                break;
            }
        }
    }
    input
}

/// How the workbench ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// The user quit.
    Quit,
    /// A signal (its number) asked it to: the process should exit with 128 + n.
    Signal(i32),
}

/// Runs the workbench until the user quits (or a signal asks it to): takes over the
/// terminal (with mouse capture if `mouse`), starts `engine` on the App's first effects,
/// and restores everything on the way out.
pub fn run(
    mut app: App,
    tx: Sender<Event>,
    rx: Receiver<Event>,
    engine: &mut dyn Engine,
    mouse: bool,
) -> io::Result<Ended> {
    let signal = Arc::new(AtomicUsize::new(0));
    for sig in [
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGHUP,
        signal_hook::consts::SIGINT,
    ] {
        signal_hook::flag::register_usize(sig, Arc::clone(&signal), sig as usize)?;
    }
    let stop = Arc::new(AtomicBool::new(false));
    let sixteen = app.theme().depth == super::theme::Depth::Ansi16;
    let mut guard = TerminalGuard::enter_at(mouse, sixteen)?;
    let result = (|| -> io::Result<()> {
        let mut log = frame_log::FrameLog::from_env();
        spawn_input(
            tx.clone(),
            Arc::clone(&stop),
            log.as_ref().map(frame_log::FrameLog::reads),
        )?;
        spawn_ticker(tx.clone(), Arc::clone(&stop), Arc::clone(&signal))?;
        drop(tx);
        let size = guard.terminal.size()?;
        app.update(Event::Input(ct::Event::Resize(size.width, size.height)));
        for fx in app.start() {
            engine.apply(fx);
        }
        let mut frames = Frames {
            last: None,
            sent: None,
        };
        frames.draw(&mut guard.terminal, &app, true)?;
        // Events received but not applied yet (see `apply_backlog`).
        let mut backlog = VecDeque::new();
        while !app.quit() {
            if backlog.is_empty() {
                let Ok(first) = rx.recv() else { break };
                backlog.push_back(first);
            }
            // Take the whole burst, apply it (input first, the rest within a time budget),
            // then draw once: at once after input, at most every FRAME otherwise (the ticker
            // wakes the loop for a late frame).
            backlog.extend(rx.try_iter());
            let input = apply_backlog(&mut app, engine, &mut backlog, &rx, &mut log);
            if !app.quit() {
                let t0 = Instant::now();
                let drawn = frames.draw(&mut guard.terminal, &app, input)?;
                if let (Some(l), Some(sent)) = (log.as_mut(), drawn) {
                    l.frame(t0.elapsed(), sent, backlog.len());
                }
            }
        }
        Ok(())
    })();
    stop.store(true, Ordering::Relaxed);
    engine.shutdown();
    drop(guard);
    result.map(|()| Ended {
        exit: match signal.load(Ordering::Relaxed) {
            0 => Exit::Quit,
            n => Exit::Signal(n as i32),
        },
        errors: app.errors(),
    })
}

/// How the workbench ended, and the studies that stopped with an error ([`App::errors`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ended {
    pub exit: Exit,
    pub errors: Vec<String>,
}

/// A channel for [`run`].
pub fn channel() -> (Sender<Event>, Receiver<Event>) {
    mpsc::channel()
}
