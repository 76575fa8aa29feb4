//! Opt-in frame-time log, for tests and for measuring over a real link: with
//! `PULSESCOPE_FRAME_LOG=PATH` the workbench appends one line per frame it renders:
//!
//! ```text
//! t_ms=1234.5 render_ms=0.81 sent=1 keys=3 after_keys=16 latency_ms=2.40 backlog=0
//! ```
//!
//! - `render_ms`: rendering the screen into a buffer, comparing it with the last frame and
//!   writing the changed cells to the terminal;
//! - `sent`: whether the frame differed from the last one (and so went to the terminal);
//! - `keys`: terminal input events (keys, clicks, resizes) applied since the previous frame;
//! - `after_keys`: other events (study, scan, ticks) applied after those inputs and before
//!   this frame: at most [`super::run_loop::EVENTS_WITH_INPUT`] (the fair drain; a count, so
//!   a test of it does not depend on the machine's load);
//! - `latency_ms`: for the oldest of those, the time from the input thread reading it to the
//!   end of this frame (key-to-frame latency; 0 without input);
//! - `backlog`: study events received but not applied yet (see `run`'s fair drain).
//!
//! Without the variable nothing is measured or kept.

use std::collections::VecDeque;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// When the input thread read each input not yet answered by a frame (oldest first).
pub(super) type ReadTimes = Arc<Mutex<VecDeque<Instant>>>;

pub(super) struct FrameLog {
    out: BufWriter<File>,
    reads: ReadTimes,
    applied: usize,
    after_keys: usize,
    t0: Instant,
}

impl FrameLog {
    /// The log of `PULSESCOPE_FRAME_LOG`, if set and the file can be created.
    pub(super) fn from_env() -> Option<FrameLog> {
        let path = std::env::var_os("PULSESCOPE_FRAME_LOG")?;
        let file = File::create(path).ok()?;
        Some(FrameLog {
            out: BufWriter::new(file),
            reads: ReadTimes::default(),
            applied: 0,
            after_keys: 0,
            t0: Instant::now(),
        })
    }

    /// The queue the input thread stamps each read into.
    pub(super) fn reads(&self) -> ReadTimes {
        Arc::clone(&self.reads)
    }

    /// One input event was applied to the App.
    pub(super) fn input_applied(&mut self) {
        self.applied += 1;
    }

    /// One other event (study, scan, tick) was applied to the App.
    pub(super) fn event_applied(&mut self) {
        if self.applied > 0 {
            self.after_keys += 1;
        }
    }

    /// A frame was rendered in `render` (and sent if `sent`); `backlog` events wait.
    pub(super) fn frame(&mut self, render: Duration, sent: bool, backlog: usize) {
        let now = Instant::now();
        let mut oldest = None;
        if let Ok(mut q) = self.reads.lock() {
            // The channel keeps order, so the inputs applied are the oldest reads.
            for _ in 0..self.applied {
                match q.pop_front() {
                    Some(t) if oldest.is_none() => oldest = Some(t),
                    Some(_) => {}
                    None => break,
                }
            }
        }
        let latency = oldest.map_or(0.0, |t| now.duration_since(t).as_secs_f64() * 1e3);
        let _ = writeln!(
            self.out,
            "t_ms={:.1} render_ms={:.3} sent={} keys={} after_keys={} latency_ms={:.3} backlog={}",
            now.duration_since(self.t0).as_secs_f64() * 1e3,
            render.as_secs_f64() * 1e3,
            u8::from(sent),
            self.applied,
            self.after_keys,
            latency,
            backlog
        );
        let _ = self.out.flush();
        self.applied = 0;
        self.after_keys = 0;
    }
}
