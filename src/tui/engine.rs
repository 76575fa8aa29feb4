//! Carries out the App's effects: the scan job, and the studies (wired to `crate::study`).
//!
//! The study engine's events are turned into the workbench's own messages by
//! [`super::adapter::Adapter`], which also checks that every event belongs to the study the
//! slot follows (the engine's [`crate::study::StudyId`]); the workbench then tags them with its
//! own per-run id ([`RunId`]), so a case switch or a restart never mixes two runs.

use super::adapter::{level_stats, sample_msg_at, Adapter};
use super::data::{RunId, StudyMsg, SurrogateFit};
use super::event::{Effect, Event};
use super::run_loop::Engine;
use super::scan::ScanJobs;
use crate::preset::Scenario;
use crate::study::case::CaseError;
use crate::study::invocation::{StudyInvocation, ThreadsArg};
use crate::study::stats::PointResult;
use crate::study::store::{self, read_records, StoredSample};
use crate::study::{Store, StoreError, Study, StudyError, StudyEvent};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The built-in cases, in the order of the Tab key.
pub use crate::study::case::BUILTIN as CASES;

/// Why a study of the workbench stopped (shown in its pane).
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error(transparent)]
    Study(#[from] StudyError),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("{0}")]
    Thread(std::io::Error),
}

/// How the studies run.
#[derive(Clone, Debug)]
pub struct StudyConfig {
    /// Where each case's directory is: `<root>/<case name>` (the study command's default).
    pub root: PathBuf,
    /// Target level for every case (`None`: each case's default).
    pub level: Option<usize>,
    /// Worker threads of the visible study's pool.
    pub threads: usize,
    /// The network every case runs on (`None`: each case's own `network`).
    pub network: Option<String>,
}

impl StudyConfig {
    /// The study directory of case `name`: `<root>/<case>`, or `<root>/<case>-<network>` on
    /// another network than the case's own (the `study` command's default,
    /// [`crate::study::Case::dir_name`]). Resolves the case only when a network is given.
    fn dir_of(&self, name: &str) -> PathBuf {
        let dir_name = match self.network.as_deref() {
            None => name.to_string(),
            Some(net) => crate::study::case::resolve_on(name, Some(net))
                // A network whose name cannot be part of a directory name: the case's own
                // directory, which then refuses this case text (another network) by name.
                .ok()
                .and_then(|c| c.dir_name().ok())
                .unwrap_or_else(|| name.to_string()),
        };
        self.root.join(dir_name)
    }
}

/// One case's runner thread and its cancel flag.
#[derive(Default)]
struct CaseRun {
    id: RunId,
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
    /// Each case's study directory (computed once: resolving a case on another network loads
    /// it whole).
    dirs: Vec<PathBuf>,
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
        let dirs = cases.iter().map(|c| config.dir_of(c)).collect();
        Workers {
            tx,
            scenario,
            scans: ScanJobs::default(),
            config,
            dirs,
            cases: cases.iter().map(|c| c.to_string()).collect(),
            runs: cases.iter().map(|_| CaseRun::default()).collect(),
            watcher: None,
        }
    }

    /// The engine of the workbench's tabs ([`super::open_cases::resolve`]): each case's study
    /// runs from its `spec` in its directory.
    pub fn for_cases(
        tx: Sender<Event>,
        scenario: Arc<Scenario>,
        config: StudyConfig,
        cases: &[super::open_cases::OpenCase],
    ) -> Workers {
        Workers {
            tx,
            scenario,
            scans: ScanJobs::default(),
            config,
            dirs: cases.iter().map(|c| c.dir.clone()).collect(),
            cases: cases.iter().map(|c| c.spec.clone()).collect(),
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
        let dir = self.dirs[case].clone();
        let level = self.config.level;
        let threads = self.config.threads;
        let network = self.config.network.clone();
        let spawned = std::thread::Builder::new()
            .name(format!("study-{name}"))
            .spawn(move || {
                // A cancelled runner of this case may still be stopping: let it finish first.
                if let Some(h) = previous {
                    let _ = h.join();
                }
                let job = CaseJob {
                    name: &name,
                    network: network.as_deref(),
                    dir: &dir,
                    level,
                    threads,
                    replay,
                };
                if let Err(e) = job.run(&cancel, &tx, id) {
                    let _ = tx.send(Event::Study(id, StudyMsg::Error(e.to_string())));
                }
            });
        self.keep_thread(case, id, spawned);
    }

    /// Stops this process's runner of `case`, starts the case's study as a detached
    /// `pulsescope study` (see [`spawn_detached`]) and follows its directory.
    fn detach_case(&mut self, case: usize) {
        let Some(name) = self.cases.get(case).cloned() else {
            return;
        };
        let run = &mut self.runs[case];
        run.cancel.store(true, Ordering::Relaxed);
        let previous = run.thread.take();
        run.cancel = Arc::new(AtomicBool::new(false));
        run.replayed = true;
        let cancel = Arc::clone(&run.cancel);
        let id = run.id;
        let tx = self.tx.clone();
        let dir = self.dirs[case].clone();
        let (level, threads) = (self.config.level, self.config.threads);
        let network = self.config.network.clone();
        let spawned = std::thread::Builder::new()
            .name(format!("detach-{name}"))
            .spawn(move || {
                // Our runner must let go of the store's lock before the detached one starts.
                if let Some(h) = previous {
                    let _ = h.join();
                }
                let r = detach(&name, network.as_deref(), &dir, level, threads)
                    .map(|note| {
                        if let Some(n) = note {
                            let _ = tx.send(Event::Study(id, StudyMsg::Notice(n)));
                        }
                    })
                    .and_then(|()| watch_dir(&dir, &cancel, &tx, id));
                if let Err(e) = r {
                    let _ = tx.send(Event::Study(id, StudyMsg::Error(e.to_string())));
                }
            });
        self.keep_thread(case, id, spawned);
    }

    /// Keeps the runner thread of `case`, or tells study `id` why it could not start.
    fn keep_thread(&mut self, case: usize, id: RunId, spawned: std::io::Result<JoinHandle<()>>) {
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

    /// Looks, in a thread of its own, whether the study of hidden case `case` is complete on
    /// disk ([`super::on_disk::complete`]); if it is, sends `Finished` tagged `id`.
    fn peek_case(&self, case: usize, id: RunId) {
        let (Some(spec), Some(dir)) = (self.cases.get(case), self.dirs.get(case)) else {
            return;
        };
        let (spec, dir, tx) = (spec.clone(), dir.clone(), self.tx.clone());
        let (network, level) = (self.config.network.clone(), self.config.level);
        // Read only: a look still going on at quit holds nothing and is simply dropped.
        let _ = std::thread::Builder::new()
            .name(format!("peek-{spec}"))
            .spawn(move || {
                if super::on_disk::complete(&spec, network.as_deref(), &dir, level) {
                    let _ = tx.send(Event::Study(id, StudyMsg::Finished));
                }
            });
    }

    /// Follows `dir` (another process fills it) as study `id`.
    pub fn watch(&mut self, dir: PathBuf, id: RunId) {
        let stop = Arc::new(AtomicBool::new(false));
        let tx = self.tx.clone();
        let flag = Arc::clone(&stop);
        if let Ok(h) = std::thread::Builder::new()
            .name("watch".into())
            .spawn(move || {
                if let Err(e) = watch_dir(&dir, &flag, &tx, id) {
                    let _ = tx.send(Event::Study(id, StudyMsg::Error(e.to_string())));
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
            Effect::StartScan {
                generation,
                params,
                inputs,
                knobs,
            } => {
                let tx = self.tx.clone();
                self.scans.start(
                    generation,
                    Arc::clone(&self.scenario),
                    (crate::study::scan::ScanPoint { params, inputs }, knobs),
                    move |g, r| {
                        let _ = tx.send(Event::Scan(g, r.map(Box::new).map_err(|e| e.to_string())));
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
            Effect::PeekStudy { case, id } => self.peek_case(case, id),
            Effect::DetachStudy { case, id } => {
                if let Some(r) = self.runs.get_mut(case) {
                    r.id = id;
                    self.detach_case(case);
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
        let deadline = Instant::now() + SHUTDOWN_DEADLINE;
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

/// The longest [`Workers::shutdown`] waits for the studies' threads to stop (running samples
/// stop at their next poll, milliseconds; this only bounds a stuck one).
pub const SHUTDOWN_DEADLINE: Duration = Duration::from_secs(3);

/// One run (or resume) of one case's study in its directory.
struct CaseJob<'a> {
    name: &'a str,
    /// The network to run on (`None`: the case's own).
    network: Option<&'a str>,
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
    fn run(&self, cancel: &AtomicBool, tx: &Sender<Event>, id: RunId) -> Result<(), EngineError> {
        let case = crate::study::case::resolve_on(self.name, self.network)?;
        let study = Study::new(case, self.level)?;
        let opened = Store::open(self.dir, &study.case, study.level, study.grid.len(), None);
        let (mut store, stored, read) = match opened {
            // Another process (a detached study, a `pulsescope study`) writes it: follow it,
            // and say so (the App shows it watched, not running).
            Err(StoreError::Locked { .. }) => {
                let holder = store::writer_of(self.dir, None)
                    .unwrap_or_else(|| "another process".to_string());
                let _ = tx.send(Event::Study(id, StudyMsg::Following(holder)));
                return watch_dir(self.dir, cancel, tx, id);
            }
            r => r?,
        };
        store::check_start_mode(self.dir, &stored, study.warm_start)?;
        if let Some(n) = unused_notice(self.dir, read.rejected.len(), read.conflicts.len()) {
            let _ = tx.send(Event::Study(id, StudyMsg::Notice(n)));
        }
        if self.replay && !stored.is_empty() {
            let (records, _) = read_records(self.dir)?;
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
        let prior = study.points_from_store(&stored)?;
        // An adaptive study's grid grows with every generation: its fit and convergence are
        // those of the grid its records replay to (`adaptive_run::replay`), not of the root's.
        let mut seen = stored.clone();
        let (etx, erx) = std::sync::mpsc::channel::<StudyEvent>();
        let mut known = prior.clone();
        let study = &study;
        // The forwarder keeps every point's result, so that a completed level's surrogate is
        // fitted here, once (1-3 ms), and never in the UI loop.
        std::thread::scope(|s| {
            let forward = std::thread::Builder::new()
                .name("study-events".into())
                .spawn_scoped(s, move || {
                    let keys = key_index(study);
                    let mut adapter = Adapter::default();
                    for ev in erx {
                        let mut msgs = adapter.convert(&ev);
                        if study.case.adaptive.is_some() {
                            msgs.extend(adaptive_fit_msgs(study, &ev, &mut seen));
                        } else {
                            track_point(study, &keys, &ev, &mut known);
                            if let &StudyEvent::LevelCompleted { level, .. } = &ev {
                                own_level(study, &known, level, &mut msgs);
                                msgs.extend(surrogate_msg(study, &known));
                                msgs.extend(convergence_msg(study, &known));
                            }
                        }
                        for m in msgs {
                            if tx.send(Event::Study(id, m)).is_err() {
                                return;
                            }
                        }
                    }
                })
                .map_err(EngineError::Thread)?;
            let result = crate::study::run(study, prior, &mut store, self.threads, &etx, cancel);
            drop(etx);
            let _ = forward.join();
            result.map(|_| ()).map_err(EngineError::from)
        })
    }
}

/// A level completed over points read from the store (a reopened study) carries the
/// statistics of the highest complete level, not its own: replaces them with level `level`'s
/// own ([`super::on_disk::level_done`]), so that the change between the last two levels is
/// the real one.
fn own_level(study: &Study, points: &[PointResult], level: usize, msgs: &mut [StudyMsg]) {
    for m in msgs.iter_mut() {
        if matches!(m, StudyMsg::LevelDone(ls) if ls.level > level) {
            if let Some(own) = super::on_disk::level_done(study, points, level) {
                *m = own;
            }
        }
    }
}

/// Records a streamed sample's result in `points` (matched by its key).
fn track_point(
    study: &Study,
    keys: &HashMap<String, usize>,
    ev: &StudyEvent,
    points: &mut [PointResult],
) {
    let rec = match ev {
        StudyEvent::SampleFinished { sample, .. } => sample,
        _ => return,
    };
    if let Some(p) = keys.get(&rec.key).and_then(|&k| points.get_mut(k)) {
        *p = study.point_from_record(rec);
    }
}

/// The surrogate of the last complete level of `points`, as a message (none before a level is
/// complete: the scan pane then says why there is no surrogate).
fn surrogate_msg(study: &Study, points: &[PointResult]) -> Option<StudyMsg> {
    crate::study::surrogate::Surrogate::from_points(study, points)
        .ok()
        .map(|s| StudyMsg::Surrogate(SurrogateFit(Arc::new(s))))
}

/// The status bar's word on records of the store that are not used (rejected, or keys with
/// differing records): how many, and the command that names them.
fn unused_notice(dir: &Path, rejected: usize, conflicts: usize) -> Option<String> {
    (rejected + conflicts > 0).then(|| {
        format!(
            "{} records not used ({rejected} rejected, {conflicts} differing): pulsescope report {}",
            rejected + conflicts,
            dir.display()
        )
    })
}

/// Whether the indices of the last complete level of `points` are converged, as a message
/// (none before two levels are complete).
/// An adaptive study's event: a finished sample joins `seen` (as the store would read it back);
/// at the end of a generation, the surrogate and the convergence verdict of the grid `seen`
/// replays to. Nothing when the replay fails (the study itself reports why).
fn adaptive_fit_msgs(
    study: &Study,
    ev: &StudyEvent,
    seen: &mut Vec<StoredSample>,
) -> Vec<StudyMsg> {
    match ev {
        StudyEvent::SampleFinished { sample, .. } => {
            seen.push(StoredSample::from(sample.as_ref()));
            Vec::new()
        }
        StudyEvent::LevelCompleted { .. } => {
            match crate::study::adaptive_run::replay(&study.case, seen) {
                Ok(r) => (surrogate_msg(&r.study, &r.points).into_iter())
                    .chain(convergence_msg(&r.study, &r.points))
                    .collect(),
                Err(_) => Vec::new(),
            }
        }
        _ => Vec::new(),
    }
}

fn convergence_msg(study: &Study, points: &[PointResult]) -> Option<StudyMsg> {
    super::convergence::of_points(&study.ctx, points).map(StudyMsg::Convergence)
}

/// Hands the study of case `name` in `dir` to a detached process ([`spawn_detached`]) unless
/// one already writes `dir` (a second `D`): then nothing is started, and the returned notice
/// says so. A detached study that has not taken the store's lock within [`DETACH_DEADLINE`]
/// did not start: the notice quotes the last line of its log.
fn detach(
    name: &str,
    network: Option<&str>,
    dir: &Path,
    level: Option<usize>,
    threads: usize,
) -> Result<Option<String>, EngineError> {
    if let Some(holder) = store::writer_of(dir, None) {
        return Ok(Some(format!(
            "D refused: a study already writes {} ({holder}); following it",
            dir.display()
        )));
    }
    // The detached study writes its pid into the lock file once it holds the lock (read, not
    // probed: a probe could make it refuse itself); the text before is ours or a dead one's.
    let before = store::lock_text(dir, None);
    spawn_detached(name, network, dir, level, threads)?;
    let me = format!("pid {} ", std::process::id());
    let t0 = Instant::now();
    while t0.elapsed() < DETACH_DEADLINE {
        let now = store::lock_text(dir, None);
        if now != before && now.is_some_and(|t| !t.starts_with(&me)) {
            return Ok(None);
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let last = store::detached_log_tail(dir).unwrap_or_default();
    Ok(Some(format!("the detached study did not start: {last}")))
}

/// How long a detached study may take to start (to take the store's lock).
const DETACH_DEADLINE: Duration = Duration::from_secs(20);

/// Starts `pulsescope study --case NAME --out DIR` as a process of its own session (through
/// `setsid` where there is one, else in a new process group), with no terminal: stdin empty,
/// stdout and stderr appended to the directory's detached-study log
/// ([`store::detached_log`]). It outlives the workbench and a dropped SSH session; the
/// workbench (opened again, or `pulsescope tui --watch DIR`) follows it.
fn spawn_detached(
    name: &str,
    network: Option<&str>,
    dir: &Path,
    level: Option<usize>,
    threads: usize,
) -> Result<u32, EngineError> {
    use std::os::unix::process::CommandExt;
    use std::process::{Command, Stdio};
    let exe = std::env::current_exe().map_err(EngineError::Thread)?;
    let (log, file) = store::detached_log(dir)?;
    let io = |f: &std::fs::File| {
        f.try_clone().map_err(|e| {
            EngineError::Store(StoreError::Io {
                path: log.display().to_string(),
                message: e.to_string(),
            })
        })
    };
    let args = StudyInvocation {
        case: name.to_string(),
        network: network.map(str::to_string),
        level,
        out: dir.to_path_buf(),
        shard: None,
        threads: Some(ThreadsArg::Count(threads)),
        quiet: true,
        cold: false,
        batch: None,
    }
    .to_args();
    let command = |prog: &Path, pre: &[&Path]| -> Result<u32, EngineError> {
        let mut c = Command::new(prog);
        c.args(pre)
            .args(&args)
            .stdin(Stdio::null())
            .stdout(io(&file)?)
            .stderr(io(&file)?)
            .process_group(0);
        c.spawn()
            .map(|child| child.id())
            .map_err(EngineError::Thread)
    };
    match command(Path::new("setsid"), &[exe.as_path()]) {
        Err(EngineError::Thread(e)) if e.kind() == std::io::ErrorKind::NotFound => {
            command(&exe, &[])
        }
        r => r,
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

/// Follows a study directory: the manifest gives the case and level; new complete records are
/// read as they appear ([`Follower`]), and a level's statistics are computed as soon as all
/// its points are in.
fn watch_dir(
    dir: &Path,
    stop: &AtomicBool,
    tx: &Sender<Event>,
    id: RunId,
) -> Result<(), EngineError> {
    let send = |m: StudyMsg| tx.send(Event::Study(id, m)).is_ok();
    let opened = store::open(dir)?;
    let study = &opened.study;
    let level_runs: Vec<usize> = (1..=study.level).map(|l| study.ctx.points_at(l)).collect();
    if !send(StudyMsg::Planned {
        case: study.case.name.clone(),
        inputs: study.case.input_names(),
        level_runs: level_runs.clone(),
        resumed: 0,
        adding: String::new(),
    }) {
        return Ok(());
    }
    let keys = key_index(study);
    let mut points = vec![PointResult::Missing; study.grid.len()];
    let mut follower = opened.follower();
    let mut stats_level = 0;
    let mut told_caught_up = false;
    let mut told_rejected = 0;
    while !stop.load(Ordering::Relaxed) {
        let mut fresh = false;
        for rec in follower.poll()? {
            let Some(&k) = keys.get(&rec.key) else {
                continue;
            };
            // The first record of a point wins, as in `store::read_samples` (a duplicate from
            // another shard file may arrive in another poll batch).
            if !matches!(points[k], PointResult::Missing) {
                continue;
            }
            points[k] = study.point_from_record(&rec);
            if !send(sample_msg_at(&rec, k)) {
                return Ok(());
            }
            fresh = true;
        }
        if fresh {
            stats_level = send_complete_levels(study, &points, &level_runs, stats_level, &send);
        }
        let rejected = follower.rejected();
        if rejected != told_rejected {
            told_rejected = rejected;
            if let Some(n) = unused_notice(dir, rejected, 0) {
                if !send(StudyMsg::Notice(n)) {
                    return Ok(());
                }
            }
        }
        // A store larger than one poll's batch is read batch after batch without waiting.
        if follower.caught_up() {
            if !told_caught_up {
                told_caught_up = true;
                if !send(StudyMsg::CaughtUp) {
                    return Ok(());
                }
            }
            std::thread::sleep(Duration::from_millis(300));
        }
    }
    Ok(())
}

/// Sends the statistics once a level more than `stats_level` is complete; returns the number
/// of complete levels.
fn send_complete_levels(
    study: &Study,
    points: &[PointResult],
    level_runs: &[usize],
    stats_level: usize,
    send: &dyn Fn(StudyMsg) -> bool,
) -> usize {
    let complete = level_runs
        .iter()
        .take_while(|&&n| {
            points[..n]
                .iter()
                .all(|p| !matches!(p, PointResult::Missing))
        })
        .count();
    if complete <= stats_level {
        return stats_level;
    }
    if let Ok(st) = study.statistics(points) {
        if let Some(ls) = &st.statistics {
            // Levels that completed in the same batch (a finished store read at once) each
            // get their own statistics, so that the change since the previous level is real.
            for l in stats_level + 1..ls.level {
                if let Some(m) = super::on_disk::level_done(study, points, l) {
                    send(m);
                }
            }
            send(StudyMsg::LevelDone(level_stats(ls)));
            if let Some(m) = surrogate_msg(study, points) {
                send(m);
            }
            if let Some(m) = convergence_msg(study, points) {
                send(m);
            }
        }
        if st.finished {
            send(StudyMsg::Finished);
        }
    }
    complete
}
