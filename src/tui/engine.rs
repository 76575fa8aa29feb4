//! Carries out the App's effects: the scan job, and the studies (wired to `crate::study`).
//!
//! The study engine's events ([`StudyEvent`]) are turned into the workbench's own messages
//! ([`StudyMsg`]) by [`Adapter`], which also checks that every event belongs to the study the
//! slot follows (the engine's [`crate::study::StudyId`]); the workbench then tags them with its
//! own per-run id, so a case switch or a restart never mixes two runs.

use super::app::{Effect, Event};
use super::data::{ArteryStats, LevelStats, SampleResult, Sobol, StudyId, StudyMsg, Waveforms};
use super::scan::ScanJobs;
use super::Engine;
use crate::preset::Scenario;
use crate::study::stats::PointResult;
use crate::study::store::{read_manifest, read_records, record_files};
use crate::study::{LevelStatistics, Qoi, SampleRecord, StudyEvent};
use crate::study::{Store, StoreError, Study};
use std::collections::HashMap;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The three cases of the paper, in the order of the Tab key.
pub const CASES: [&str; 3] = ["inflow", "proximal", "proximal-distal"];

/// How the studies run.
#[derive(Clone, Debug)]
pub struct StudyConfig {
    /// Where each case's directory is: `<root>/<case name>` (the study command's default).
    pub root: PathBuf,
    /// Target level for every case (`None`: each case's default).
    pub level: Option<usize>,
    /// Worker threads of the visible study's pool.
    pub threads: usize,
}

/// One case's runner thread and its cancel flag.
#[derive(Default)]
struct CaseRun {
    id: StudyId,
    cancel: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
    /// Whether the store's records were replayed to the App already in this session.
    replayed: bool,
}

/// The live engine: one scan slot and the studies of the cases.
///
/// Only the visible case runs: a hidden (or paused) case's runner is cancelled — its finished
/// samples are in its directory — and a resume starts a new runner on the same directory,
/// which runs only the points still missing. So the whole pool always works for what is on
/// screen.
pub struct Workers {
    tx: Sender<Event>,
    scenario: Arc<Scenario>,
    scans: ScanJobs,
    config: StudyConfig,
    cases: Vec<String>,
    runs: Vec<CaseRun>,
    /// The watcher of `--watch`, if any.
    watcher: Option<(Arc<AtomicBool>, JoinHandle<()>)>,
}

impl Workers {
    pub fn new(
        tx: Sender<Event>,
        scenario: Arc<Scenario>,
        config: StudyConfig,
        cases: &[&str],
    ) -> Workers {
        Workers {
            tx,
            scenario,
            scans: ScanJobs::default(),
            config,
            cases: cases.iter().map(|c| c.to_string()).collect(),
            runs: cases.iter().map(|_| CaseRun::default()).collect(),
            watcher: None,
        }
    }

    fn start_case(&mut self, case: usize) {
        let Some(name) = self.cases.get(case).cloned() else {
            return;
        };
        let run = &mut self.runs[case];
        let previous = run.thread.take();
        run.cancel = Arc::new(AtomicBool::new(false));
        let cancel = Arc::clone(&run.cancel);
        let replay = !run.replayed;
        run.replayed = true;
        let id = run.id;
        let tx = self.tx.clone();
        let dir = self.config.root.join(&name);
        let level = self.config.level;
        let threads = self.config.threads;
        let spawned = std::thread::Builder::new()
            .name(format!("study-{name}"))
            .spawn(move || {
                // A cancelled runner of this case may still be stopping: let it finish first.
                if let Some(h) = previous {
                    let _ = h.join();
                }
                let job = CaseJob {
                    name: &name,
                    dir: &dir,
                    level,
                    threads,
                    replay,
                };
                if let Err(e) = job.run(&cancel, &tx, id) {
                    let _ = tx.send(Event::Study(id, StudyMsg::Error(e)));
                }
            });
        match spawned {
            Ok(h) => self.runs[case].thread = Some(h),
            Err(e) => {
                let _ = self.tx.send(Event::Study(
                    id,
                    StudyMsg::Error(format!("cannot start a thread: {e}")),
                ));
            }
        }
    }

    /// Follows `dir` (another process fills it) as study `id`.
    pub fn watch(&mut self, dir: PathBuf, id: StudyId) {
        let stop = Arc::new(AtomicBool::new(false));
        let tx = self.tx.clone();
        let flag = Arc::clone(&stop);
        if let Ok(h) = std::thread::Builder::new()
            .name("watch".into())
            .spawn(move || {
                if let Err(e) = watch_dir(&dir, &flag, &tx, id) {
                    let _ = tx.send(Event::Study(id, StudyMsg::Error(e)));
                }
            })
        {
            self.watcher = Some((stop, h));
        }
    }
}

impl Engine for Workers {
    fn apply(&mut self, fx: Effect) {
        match fx {
            Effect::StartScan { generation, params } => {
                let tx = self.tx.clone();
                self.scans.start(
                    generation,
                    Arc::clone(&self.scenario),
                    params,
                    move |g, r| {
                        let _ = tx.send(Event::Scan(g, r.map(Box::new)));
                    },
                );
            }
            Effect::CancelScan => self.scans.cancel(),
            Effect::RunStudy { case, id } => {
                if let Some(r) = self.runs.get_mut(case) {
                    r.id = id;
                    self.start_case(case);
                }
            }
            Effect::PauseStudy { case } => {
                if let Some(r) = self.runs.get(case) {
                    r.cancel.store(true, Ordering::Relaxed);
                }
            }
            Effect::ResumeStudy { case } => {
                if case < self.runs.len() {
                    self.start_case(case);
                }
            }
        }
    }

    fn shutdown(&mut self) {
        self.scans.cancel();
        for r in &self.runs {
            r.cancel.store(true, Ordering::Relaxed);
        }
        if let Some((stop, _)) = &self.watcher {
            stop.store(true, Ordering::Relaxed);
        }
        // Running samples stop at their next poll (milliseconds); wait a little so that the
        // stores are left tidy, but never hang the way out.
        let deadline = Instant::now() + Duration::from_secs(3);
        let mut handles: Vec<JoinHandle<()>> = self
            .runs
            .iter_mut()
            .filter_map(|r| r.thread.take())
            .collect();
        if let Some((_, h)) = self.watcher.take() {
            handles.push(h);
        }
        while Instant::now() < deadline && handles.iter().any(|h| !h.is_finished()) {
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// One run (or resume) of one case's study in its directory.
struct CaseJob<'a> {
    name: &'a str,
    dir: &'a Path,
    level: Option<usize>,
    threads: usize,
    /// Send the store's records first, so waveform bands and running statistics cover what
    /// earlier sessions computed (the runner does not re-announce them).
    replay: bool,
}

impl CaseJob<'_> {
    /// Sends everything as `Event::Study(id, ..)`: the replayed records, then the runner's
    /// events.
    fn run(&self, cancel: &AtomicBool, tx: &Sender<Event>, id: StudyId) -> Result<(), String> {
        let case = crate::study::case::resolve(self.name).map_err(|e| e.to_string())?;
        let study = Study::new(case, self.level).map_err(|e| e.to_string())?;
        let (mut store, stored, _) =
            Store::open(self.dir, &study.case, study.level, study.grid.len(), None)
                .map_err(|e| e.to_string())?;
        if self.replay && !stored.is_empty() {
            let (records, _) = read_records(self.dir).map_err(|e| e.to_string())?;
            let keys = key_index(&study);
            for r in &records {
                if cancel.load(Ordering::Relaxed) {
                    break;
                }
                if let Some(&k) = keys.get(&r.key) {
                    let _ = tx.send(Event::Study(id, sample_msg_at(r, k)));
                }
            }
        }
        let prior = study
            .points_from_store(&stored)
            .map_err(|e| e.to_string())?;
        let (etx, erx) = std::sync::mpsc::channel::<StudyEvent>();
        let ftx = tx.clone();
        let forward = std::thread::Builder::new()
            .name("study-events".into())
            .spawn(move || {
                let mut adapter = Adapter::default();
                for ev in erx {
                    for m in adapter.convert(&ev) {
                        if ftx.send(Event::Study(id, m)).is_err() {
                            return;
                        }
                    }
                }
            })
            .map_err(|e| e.to_string())?;
        let result = crate::study::run(&study, prior, &mut store, self.threads, &etx, cancel);
        drop(etx);
        let _ = forward.join();
        result.map(|_| ()).map_err(|e| e.to_string())
    }
}

/// Grid index of every point key.
fn key_index(study: &Study) -> HashMap<String, usize> {
    study
        .grid
        .key_index()
        .iter()
        .map(|(k, &i)| (k.to_string(), i))
        .collect()
}

/// Follows a study directory: the manifest gives the case and level; new complete lines of
/// every `samples*.jsonl` are read as they appear (from where the last read ended), and a
/// level's statistics are computed as soon as all its points are in.
fn watch_dir(dir: &Path, stop: &AtomicBool, tx: &Sender<Event>, id: StudyId) -> Result<(), String> {
    let send = |m: StudyMsg| tx.send(Event::Study(id, m)).is_ok();
    let manifest = read_manifest(dir).map_err(|e| e.to_string())?;
    let case = crate::study::case::parse(
        &manifest.case_text,
        &manifest.case_origin,
        manifest.case_dir.as_deref().map(Path::new),
    )
    .map_err(|e| e.to_string())?;
    let study = Study::new(case, Some(manifest.level)).map_err(|e| e.to_string())?;
    let level_runs: Vec<usize> = (1..=study.level).map(|l| study.ctx.points_at(l)).collect();
    if !send(StudyMsg::Planned {
        case: study.case.name.clone(),
        inputs: study.case.input_names(),
        level_runs: level_runs.clone(),
        resumed: 0,
    }) {
        return Ok(());
    }
    let keys = key_index(&study);
    let mut points = vec![PointResult::Missing; study.grid.len()];
    let mut offsets: HashMap<PathBuf, u64> = HashMap::new();
    let mut stats_level = 0;
    while !stop.load(Ordering::Relaxed) {
        let mut fresh = false;
        let files = match record_files(dir) {
            Ok(f) => f,
            Err(StoreError::NotAStudy { .. }) => Vec::new(),
            Err(e) => return Err(e.to_string()),
        };
        for path in files {
            let from = offsets.get(&path).copied().unwrap_or(0);
            let Ok(bytes) = read_from(&path, from) else {
                continue;
            };
            // Only complete lines; a line being written is read next time.
            let Some(end) = bytes.iter().rposition(|&b| b == b'\n') else {
                continue;
            };
            offsets.insert(path.clone(), from + end as u64 + 1);
            for line in bytes[..end].split(|&b| b == b'\n') {
                let Ok(rec) = serde_json::from_slice::<SampleRecord>(line) else {
                    continue; // torn or foreign line
                };
                let Some(&k) = keys.get(&rec.key) else {
                    continue;
                };
                points[k] = study.point_from_record(&rec);
                if !send(sample_msg_at(&rec, k)) {
                    return Ok(());
                }
                fresh = true;
            }
        }
        if fresh {
            let complete = level_runs
                .iter()
                .take_while(|&&n| {
                    points[..n]
                        .iter()
                        .all(|p| !matches!(p, PointResult::Missing))
                })
                .count();
            if complete > stats_level {
                if let Ok(st) = study.statistics(&points) {
                    if let Some(ls) = &st.statistics {
                        send(StudyMsg::LevelDone(level_stats(ls)));
                    }
                    if st.finished {
                        send(StudyMsg::Finished);
                    }
                }
                stats_level = complete;
            }
        }
        std::thread::sleep(Duration::from_millis(300));
    }
    Ok(())
}

fn read_from(path: &Path, offset: u64) -> std::io::Result<Vec<u8>> {
    let mut f = std::fs::File::open(path)?;
    f.seek(SeekFrom::Start(offset))?;
    let mut buf = Vec::new();
    f.read_to_end(&mut buf)?;
    Ok(buf)
}

/// Opens the workbench for the command line's arguments.
pub fn launch(a: &crate::cli::tui_cmd::TuiArgs) -> Result<(), String> {
    let sc = crate::preset::resolve("network55").map_err(|e| e.to_string())?;
    let params = super::scan::ScanParams::nominal(&sc);
    let theme = super::theme::Theme::from_env();
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let config = StudyConfig {
        root: a.studies.clone(),
        level: a.level,
        threads: threads.max(1),
    };
    let (tx, rx) = super::channel();
    let scenario = Arc::new(sc);
    if let Some(dir) = &a.watch {
        if !dir.join("manifest.json").is_file() {
            return Err(format!(
                "--watch {}: not a study directory (no manifest.json); start one with `pulsescope study --case NAME --out {}`",
                dir.display(),
                dir.display()
            ));
        }
        let name = dir
            .file_name()
            .map_or("study".to_string(), |n| n.to_string_lossy().into_owned());
        let mut app = super::App::for_network(&scenario.network, &[&name], params, theme);
        app.live = false;
        let id = app.new_id();
        app.set_study_id(0, id);
        app.cases[0].state = super::app::CaseState::Watching;
        let mut workers = Workers::new(tx.clone(), Arc::clone(&scenario), config, &[]);
        workers.watch(dir.clone(), id);
        return super::run(app, tx, rx, &mut workers).map_err(|e| format!("terminal: {e}"));
    }
    let app = super::App::for_network(&scenario.network, &CASES, params, theme);
    let mut workers = Workers::new(tx.clone(), scenario, config, &CASES);
    super::run(app, tx, rx, &mut workers).map_err(|e| format!("terminal: {e}"))
}

/// Turns one study's [`StudyEvent`]s into [`StudyMsg`]s.
#[derive(Clone, Debug, Default)]
pub struct Adapter {
    /// The engine's id of the study, from its plan; events of any other study are dropped.
    pub study: Option<crate::study::StudyId>,
}

/// The workbench's three quantities in the engine's terms.
const QOIS: [Qoi; 3] = [Qoi::Pp, Qoi::Ad, Qoi::Rm];

impl Adapter {
    /// The messages for one event (none for an event of another study).
    pub fn convert(&mut self, ev: &StudyEvent) -> Vec<StudyMsg> {
        if let StudyEvent::Planned(p) = ev {
            self.study = Some(p.study);
            return vec![StudyMsg::Planned {
                case: p.case.clone(),
                inputs: p.inputs.iter().map(|i| i.name.clone()).collect(),
                level_runs: p.points_per_level.clone(),
                resumed: p.resumed,
            }];
        }
        if self.study != Some(ev.study()) {
            return Vec::new();
        }
        match ev {
            StudyEvent::Planned(_) => Vec::new(),
            StudyEvent::SampleFinished { sample, .. } => vec![sample_msg(sample)],
            StudyEvent::SampleFailed { failure, .. } => vec![StudyMsg::SampleFailed {
                index: failure.index,
                reason: failure.reason.clone(),
            }],
            StudyEvent::LevelCompleted {
                failures,
                statistics,
                ..
            } => {
                let mut out: Vec<StudyMsg> = failures
                    .iter()
                    .map(|f| StudyMsg::SampleFailed {
                        index: f.index,
                        reason: f.reason.clone(),
                    })
                    .collect();
                if let Some(s) = statistics {
                    out.push(StudyMsg::LevelDone(level_stats(s)));
                }
                out
            }
            StudyEvent::Finished { summary, .. } => match summary.outcome {
                crate::study::Outcome::Cancelled => vec![StudyMsg::Stopped],
                _ => vec![StudyMsg::Finished],
            },
        }
    }
}

/// A record as the message of grid point `index` (stored indices are informative only:
/// points are matched by key).
pub fn sample_msg_at(r: &SampleRecord, index: usize) -> StudyMsg {
    match sample_msg(r) {
        StudyMsg::SampleDone { result, .. } => StudyMsg::SampleDone { index, result },
        StudyMsg::SampleFailed { reason, .. } => StudyMsg::SampleFailed { index, reason },
        other => other,
    }
}

/// A stored or streamed sample record as a message.
pub fn sample_msg(r: &SampleRecord) -> StudyMsg {
    match r.output() {
        None => StudyMsg::SampleFailed {
            index: r.index,
            reason: r.failure().unwrap_or("failed").to_string(),
        },
        Some(o) => {
            let cols: Vec<Option<&[f64]>> = QOIS.iter().map(|q| o.values(*q)).collect();
            let n = cols.iter().flatten().map(|c| c.len()).max().unwrap_or(0);
            let values = (0..n)
                .map(|a| {
                    let mut v = [f64::NAN; 3];
                    for (k, c) in cols.iter().enumerate() {
                        if let Some(x) = c.and_then(|c| c.get(a)) {
                            v[k] = *x;
                        }
                    }
                    v
                })
                .collect();
            let w = &o.waveforms;
            let f64s = |s: &[f32]| s.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
            let waves: Vec<Waveforms> = (0..n)
                .map(|a| Waveforms {
                    p: f64s(w.pressure(a)),
                    q: f64s(w.flow(a)),
                    a: f64s(w.area(a)),
                })
                .collect();
            let has_waves = waves.iter().any(|w| !w.p.is_empty());
            StudyMsg::SampleDone {
                index: r.index,
                result: SampleResult {
                    values,
                    waveforms: has_waves.then_some(waves),
                },
            }
        }
    }
}

/// A level's statistics in the workbench's terms (PP, AD, RM; quantities the case does not
/// keep are NaN with empty indices).
pub fn level_stats(s: &LevelStatistics) -> LevelStats {
    let arteries = s
        .arteries
        .iter()
        .map(|a| {
            let mut st = ArteryStats {
                mean: [f64::NAN; 3],
                std: [f64::NAN; 3],
                sobol: Default::default(),
            };
            for (k, q) in QOIS.iter().enumerate() {
                let Some(qs) = a.quantities.iter().find(|x| x.qoi == *q) else {
                    continue;
                };
                let o = &qs.stats;
                st.mean[k] = o.mean;
                st.std[k] = o.std;
                let mut second = Vec::new();
                for (i, row) in o.second.iter().enumerate() {
                    for (j, v) in row.iter().enumerate().skip(i + 1) {
                        second.push(((i, j), *v));
                    }
                }
                st.sobol[k] = Sobol {
                    first: o.first.clone(),
                    second,
                    total: o.total.clone(),
                };
            }
            st
        })
        .collect();
    LevelStats {
        level: s.level,
        runs: s.points,
        arteries,
    }
}
