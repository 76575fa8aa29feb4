//! The workbench under a flood: the real binary in tmux (120×40) follows (`--watch`) a store
//! of the proximal-distal case at level 5 (2561 points) that this test fills with 2561
//! synthetic records as fast as it can, while keys are held down (`tmux send-keys` in a loop:
//! j/k, arrows, Tab, case and quantity keys). A real 2561-run study takes hours; the records
//! here have the real layout (`SampleRecord`, 55 arteries, the case's five quantities, 64
//! waveform phases and a stored end state, ~71 kB a line, ~180 MB in all) and go through the same path as a study
//! another process writes: `Follower` -> `watch_dir` -> the channel -> `App`.
//!
//! The workbench logs every frame (`PULSESCOPE_FRAME_LOG`, see src/tui/frame_log.rs). Checked,
//! with counts only (no wall-clock bound: how fast the frames are is `cargo bench --bench tui`'s
//! business, and on a shared machine a frame waits for a core for reasons outside the
//! workbench):
//! - no input lost: the frames applied exactly as many input events as tmux sent keys;
//! - no input held back behind the flood: every frame that answers input applied at most
//!   [`EVENTS_WITH_INPUT`] study events after the keys (the fair drain; the old loop applied
//!   every pending event before the frame, a whole poll's batch of up to ~115 records);
//! - memory stays bounded: the peak resident set (VmHWM) stays below [`RSS_LIMIT_MB`], and
//!   the last records all arrive (2561/2561 on screen).
//!
//! Render times and key-to-frame latencies are printed (`--nocapture`), not asserted.
//! Skipped (with a message) without tmux; CI installs it.

use pulsescope::solver::PeriodicState;
use pulsescope::study::record::{QoiValues, StoredState};
use pulsescope::study::{case, store, SampleOutcome, SampleOutput, SampleRecord, Study, Waveforms};
use pulsescope::tui::EVENTS_WITH_INPUT;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The bound on the workbench's peak memory [MB]. Measured: 47 MB for the 181 MB store (with
/// warm-start end states), because the follower reads at most `Follower::POLL_BYTES` (8 MiB)
/// of a file per poll (`study::store::Follower::poll`) and the App keeps ~1.3 kB a sample.
/// Before that bound the follower read and parsed the whole store at once: ~280 MB, which
/// fails here; so would a leak per event or per frame.
const RSS_LIMIT_MB: f64 = 120.0;

#[path = "common/tmux.rs"]
mod tmux_util;
use tmux_util::{tmux, wait_for, Session};

/// The workbench's pid: the child of the pane's shell.
fn workbench_pid(name: &str) -> Option<String> {
    let sh = tmux(&["display-message", "-p", "-t", name, "#{pane_pid}"])?;
    let sh = sh.trim();
    let children = std::fs::read_to_string(format!("/proc/{sh}/task/{sh}/children")).ok()?;
    children.split_whitespace().next().map(str::to_string)
}

/// VmRSS and VmHWM of `pid` [MB].
fn memory_mb(pid: &str) -> Option<(f64, f64)> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let kb = |key: &str| {
        s.lines()
            .find(|l| l.starts_with(key))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse::<f64>().ok())
    };
    Some((kb("VmRSS:")? / 1024.0, kb("VmHWM:")? / 1024.0))
}

/// A deterministic number in [0, 1) from `i` (a hash, so that the samples differ).
fn unit(i: u64) -> f64 {
    let mut x = i.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x5bd1_e995;
    x ^= x >> 29;
    x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x ^= x >> 32;
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// Record `k` of the study: the real layout, synthetic values (pressures ~ 80-120 mmHg).
fn record(study: &Study, k: usize) -> SampleRecord {
    let case = &study.case;
    let n_art = case.scenario.network.vessels.len();
    let xi = study.grid.point(k).to_vec();
    let inputs = case
        .inputs
        .iter()
        .zip(&xi)
        .map(|(inp, x)| {
            let (a, b) = inp.distribution.support();
            a + 0.5 * (x + 1.0) * (b - a)
        })
        .collect();
    let r = |a: usize, j: u64| unit((k as u64) << 20 | (a as u64) << 4 | j);
    let quantities = case
        .quantities
        .iter()
        .enumerate()
        .map(|(j, &qoi)| QoiValues {
            qoi,
            values: (0..n_art).map(|a| 1.0 + 0.1 * r(a, j as u64)).collect(),
        })
        .collect();
    let n = case.waveform_samples;
    let wave = |a: usize, base: f64, amp: f64| -> Vec<f32> {
        (0..n)
            .map(|i| {
                let ph = std::f64::consts::TAU * i as f64 / n as f64;
                (base + amp * (1.0 + 0.2 * r(a, 9)) * ph.sin()) as f32
            })
            .collect()
    };
    let p = (0..n_art)
        .flat_map(|a| wave(a, 13_000.0, 2_500.0))
        .collect();
    let q = (0..n_art).flat_map(|a| wave(a, 5e-6, 4e-6)).collect();
    let ar = (0..n_art).flat_map(|a| wave(a, 2e-5, 1e-6)).collect();
    SampleRecord {
        index: k,
        key: study.key_text(k),
        level: study.first_level(k),
        xi,
        inputs,
        outcome: SampleOutcome::Ok(SampleOutput {
            cycles: 8,
            converged: true,
            periodic_error: 1e-3,
            elapsed_s: 1.0,
            quantities,
            waveforms: Waveforms {
                samples_per_cycle: n,
                period_s: 0.86,
                p,
                q,
                a: ar,
            },
            // An end state of the real size (816 unknowns of network55), as warm starts store.
            state: Some(Box::new(StoredState::encode(&PeriodicState {
                period_s: 0.86,
                p_estimate_pa: 1.2e4,
                layout: 0x5eed,
                y: (0..816).map(|i| 1e-4 + i as f64 * 1e-7).collect(),
            }))),
            warm_from: Some(study.key_text(0)),
            warm_refused: None,
            warm_weights: Vec::new(),
        }),
    }
}

/// Every record of `study` as its JSON line (serialised before the flood, so that writing
/// them runs at the disk's speed).
fn lines(study: &Study) -> Vec<Vec<u8>> {
    (0..study.grid.len())
        .map(|k| {
            let mut line = serde_json::to_vec(&record(study, k)).expect("a record serialises");
            line.push(b'\n');
            line
        })
        .collect()
}

/// Appends `lines` to `dir`'s record file as fast as it can (one write and flush per line,
/// as the study's writer does); returns the bytes written.
fn fill(lines: &[Vec<u8>], dir: &Path) -> u64 {
    let path = dir.join("samples.jsonl");
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .expect("the record file");
    let mut bytes = 0;
    for line in lines {
        f.write_all(line).expect("append a record");
        f.flush().expect("flush");
        bytes += line.len() as u64;
    }
    bytes
}

/// One line of the frame log.
struct Frame {
    render_ms: f64,
    keys: usize,
    /// Study events applied after the keys, before this frame.
    after_keys: usize,
    latency_ms: f64,
    backlog: usize,
}

/// The frame log's lines.
fn frames(log: &Path) -> Vec<Frame> {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    text.lines()
        .filter_map(|l| {
            let get = |k: &str| {
                l.split_whitespace()
                    .find_map(|f| f.strip_prefix(k))
                    .and_then(|v| v.parse::<f64>().ok())
            };
            Some(Frame {
                render_ms: get("render_ms=")?,
                keys: get("keys=")? as usize,
                after_keys: get("after_keys=")? as usize,
                latency_ms: get("latency_ms=")?,
                backlog: get("backlog=")? as usize,
            })
        })
        .collect()
}

fn percentile(mut xs: Vec<f64>, p: f64) -> f64 {
    if xs.is_empty() {
        return 0.0;
    }
    xs.sort_by(|a, b| a.total_cmp(b));
    xs[((xs.len() - 1) as f64 * p).round() as usize]
}

/// The keys of one held-down burst: net cursor movement 0, so the screen keeps changing.
const BURST: &[&str] = &[
    "j", "j", "j", "Down", "k", "k", "Up", "k", "Tab", "1", "p", "a", "r", "j", "k",
];

#[test]
fn flood_of_samples_and_keys() {
    if !tmux_util::available() {
        return;
    }
    let root: PathBuf =
        std::env::temp_dir().join(format!("pulsescope-flood-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let dir = root.join("proximal-distal");
    let study =
        Study::new(case::resolve("proximal-distal").expect("case"), Some(5)).expect("level 5");
    assert_eq!(study.grid.len(), 2561, "the paper's level-5 design");
    store::init(&dir, &study.case, study.level, study.grid.len()).expect("a manifest");
    let log = root.join("frames.log");
    let t_ser = Instant::now();
    let records = lines(&study);
    eprintln!(
        "flood: {} records serialised in {:.1} s",
        records.len(),
        t_ser.elapsed().as_secs_f64()
    );

    let name = format!("pulsescope-flood-{}", std::process::id());
    let session = Session(name.clone());
    let script = format!(
        "PULSESCOPE_FRAME_LOG='{}' '{}' tui --watch '{}'; echo \"workbench exited: $?\"; sleep 30",
        log.display(),
        env!("CARGO_BIN_EXE_pulsescope"),
        dir.display()
    );
    tmux(&[
        "new-session",
        "-d",
        "-s",
        &name,
        "-x",
        "120",
        "-y",
        "40",
        "sh",
        "-c",
        &script,
    ])
    .expect("tmux starts a session");
    wait_for(&name, &|s| s.contains("Arteries"), 30).expect("the workbench starts");
    let pid = workbench_pid(&name).expect("the workbench's pid");
    let (rss0, _) = memory_mb(&pid).expect("memory before");
    let keys_before: usize = frames(&log).iter().map(|f| f.keys).sum();

    // The flood: the store fills at full speed while keys are held down.
    let t0 = Instant::now();
    let writer = {
        let dir = dir.clone();
        std::thread::spawn(move || fill(&records, &dir))
    };
    let mut sent = 0usize;
    let mut peak = (0.0f64, 0.0f64);
    let mut rounds = 0;
    let mut all_in = None;
    // Keys held down until every record is on screen (the follower's last polls and the
    // level statistics included), at most 90 s.
    while all_in.is_none() && t0.elapsed() < Duration::from_secs(90) {
        let mut args = vec!["send-keys", "-t", name.as_str()];
        args.extend_from_slice(BURST);
        tmux(&args).expect("send-keys");
        sent += BURST.len();
        rounds += 1;
        if let Some((rss, hwm)) = memory_mb(&pid) {
            peak = (peak.0.max(rss), peak.1.max(hwm));
        }
        std::thread::sleep(Duration::from_millis(20));
        if writer.is_finished() && rounds % 10 == 0 {
            all_in = tmux(&["capture-pane", "-t", &name, "-p"]).filter(|s| s.contains("2561/2561"));
        }
    }
    let flood_s = t0.elapsed().as_secs_f64();
    let bytes = writer.join().expect("the writer");
    // The last keys are applied within a frame or two; wait for them (up to the time a
    // round of the loop may take at most under this load: generous, it only bounds a hang).
    let applied = |log: &Path| frames(log).iter().map(|f| f.keys).sum::<usize>() - keys_before;
    let t_keys = Instant::now();
    while applied(&log) < sent && t_keys.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(50));
    }
    let (rss_after, hwm) = memory_mb(&pid).expect("memory after");
    let log_frames = frames(&log);
    tmux(&["send-keys", "-t", &name, "q"]).expect("send q");
    let quit = wait_for(&name, &|s| s.contains("workbench exited:"), 10);

    let renders: Vec<f64> = log_frames.iter().map(|f| f.render_ms).collect();
    let latencies: Vec<f64> = log_frames
        .iter()
        .filter(|f| f.keys > 0)
        .map(|f| f.latency_ms)
        .collect();
    let keys: usize = log_frames.iter().map(|f| f.keys).sum::<usize>() - keys_before;
    let max_backlog = log_frames.iter().map(|f| f.backlog).max().unwrap_or(0);
    let max_after_keys = log_frames.iter().map(|f| f.after_keys).max().unwrap_or(0);
    let max = |xs: &[f64]| xs.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "flood: {} records ({:.0} MB) written and followed in {flood_s:.1} s; {sent} keys sent, {keys} applied; \
         {} frames: render median {:.2} ms, p99 {:.2} ms, max {:.2} ms; key-to-frame latency \
         median {:.2} ms, p99 {:.2} ms, max {:.2} ms; largest backlog {max_backlog} events; \
         memory: VmRSS {rss0:.0} MB before, peak {:.0} MB during, {rss_after:.0} MB after, \
         VmHWM {hwm:.0} MB",
        study.grid.len(),
        bytes as f64 / 1e6,
        renders.len(),
        percentile(renders.clone(), 0.5),
        percentile(renders.clone(), 0.99),
        max(&renders),
        percentile(latencies.clone(), 0.5),
        percentile(latencies.clone(), 0.99),
        max(&latencies),
        peak.0,
    );
    assert!(all_in.is_some(), "every record reached the workbench");
    assert!(
        quit.is_some_and(|s| s.contains("workbench exited: 0")),
        "the workbench quits cleanly after the flood"
    );
    assert_eq!(keys, sent, "every key sent was applied (none lost)");
    // The fair drain, counted: a frame that answers keys applied at most EVENTS_WITH_INPUT
    // study events after them, however large the backlog was.
    eprintln!("flood: at most {max_after_keys} study events between keys and their frame");
    assert!(
        max_after_keys <= EVENTS_WITH_INPUT,
        "{max_after_keys} study events applied between keys and their frame (at most {EVENTS_WITH_INPUT})"
    );
    assert!(
        hwm < RSS_LIMIT_MB,
        "peak memory {hwm:.0} MB (limit {RSS_LIMIT_MB} MB, store {:.0} MB)",
        bytes as f64 / 1e6
    );
    drop(session);
    let _ = std::fs::remove_dir_all(&root);
}
