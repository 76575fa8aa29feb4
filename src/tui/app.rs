//! The workbench's state and its one way of changing: [`App::update`] applies an [`Event`] and
//! returns the [`Effect`]s the run loop must carry out (start a scan, pause a study, ...).
//! Nothing here does IO or looks at a clock, so a test drives the whole App with scripted
//! events, and drawing ([`super::ui::draw`]) is a pure function of `&App`.

use super::data::{
    LevelStats, MidpointWaveforms, PerQoi, Qoi, RunId, SampleResult, StudyMsg, SurrogateFit,
};
use super::keys;
pub use super::running::{RateMeter, Running, RunningWave};
pub use super::scan_mode::ScanState;
use super::theme::Theme;
pub use super::views::{NetColor, ScanSource, SurrogateAnswer, Topology, Views};
use crate::study::scan::{ScanParam, ScanParams, ScanResult};
use crossterm::event::{
    Event as TermEvent, KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent,
    MouseEventKind,
};
use ratatui::layout::Rect;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// Everything the run loop receives, from the input thread, the ticker, the study workers and
/// the scan job, over one channel.
#[derive(Debug)]
pub enum Event {
    /// Time to redraw (at most once per tick); carries the time, so rates need no clock here.
    Tick(Instant),
    Input(TermEvent),
    /// A message of the study run `RunId`.
    Study(RunId, StudyMsg),
    /// The result of scan job `generation`.
    Scan(u64, Result<Box<ScanResult>, String>),
    /// Ctrl-C outside raw mode, SIGTERM, SIGHUP: quit cleanly.
    Terminate,
}

/// Work the run loop must start or stop after an update.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Start (or resume from its directory) the study of case `case`, tagging its events `id`.
    RunStudy {
        case: usize,
        id: RunId,
    },
    /// Pause the study of `case` (it keeps what it has; [`Effect::ResumeStudy`] goes on).
    PauseStudy {
        case: usize,
    },
    ResumeStudy {
        case: usize,
    },
    /// Hand the study of `case` to a detached `pulsescope study` process (it outlives the
    /// workbench and the terminal) and follow its directory as `id`.
    DetachStudy {
        case: usize,
        id: RunId,
    },
    /// Run the model for `params`, superseding any scan job that runs.
    StartScan {
        generation: u64,
        params: ScanParams,
    },
    /// Stop the scan job that runs, if any.
    CancelScan,
}

/// One artery as the tree shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeArtery {
    pub id: u32,
    pub name: String,
    pub group: usize,
}

/// A visible row of the artery tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Row {
    Group(usize),
    Artery(usize),
}

/// Where a study stands.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum CaseState {
    /// Not started yet (waiting for its plan).
    #[default]
    Waiting,
    Running,
    Paused,
    Finished,
    /// Following a directory that another process fills.
    Watching,
    Error(String),
}

/// One case's study as the workbench knows it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaseView {
    pub name: String,
    /// The study run whose events are accepted; anything else is dropped.
    pub id: Option<RunId>,
    pub state: CaseState,
    /// Whether the user paused it (a hidden case is paused too, but resumes when shown).
    pub user_paused: bool,
    pub inputs: Vec<String>,
    /// Cumulative runs after each level.
    pub level_runs: Vec<usize>,
    /// Per sample index, every artery's quantities (None: not done, or failed).
    pub samples: Vec<Option<Vec<PerQoi<f64>>>>,
    pub failures: BTreeMap<usize, String>,
    pub done: usize,
    /// Per artery, per shown quantity ([`keys::shown`]), over the samples so far.
    pub running: Vec<PerQoi<Running>>,
    /// Per artery: p, Q, A.
    pub waves: Vec<[RunningWave; 3]>,
    /// Statistics of each completed level, in order.
    pub levels: Vec<LevelStats>,
    pub rate: RateMeter,
    /// The surrogate of the last complete level (from the engine).
    pub surrogate: Option<SurrogateFit>,
    /// The engine's last notice about this case ([`StudyMsg::Notice`]), shown in the status bar.
    pub notice: Option<String>,
}

impl CaseView {
    fn new(name: &str) -> Self {
        CaseView {
            name: name.to_string(),
            ..CaseView::default()
        }
    }

    /// Planned runs (of the target level).
    pub fn total(&self) -> usize {
        self.level_runs.last().copied().unwrap_or(0)
    }

    /// The level being run (1-based): the first whose runs are not all done or failed.
    pub fn current_level(&self) -> usize {
        let finished = self.done + self.failures.len();
        self.level_runs
            .iter()
            .position(|&n| finished < n)
            .map_or(self.level_runs.len(), |i| i + 1)
    }

    /// Seconds left at the current rate.
    pub fn eta(&self) -> Option<Duration> {
        let left = self.total().saturating_sub(self.done + self.failures.len());
        if left == 0 {
            return Some(Duration::ZERO);
        }
        let r = self.rate.rate()?;
        (r > 0.0).then(|| Duration::from_secs_f64(left as f64 / r))
    }

    /// The latest level's statistics and the one before (for the change since the last level).
    pub fn last_levels(&self) -> (Option<&LevelStats>, Option<&LevelStats>) {
        let n = self.levels.len();
        (
            self.levels.last(),
            n.checked_sub(2).and_then(|i| self.levels.get(i)),
        )
    }

    fn store(&mut self, index: usize, r: SampleResult) {
        if self.samples.len() <= index {
            self.samples.resize(index + 1, None);
        }
        if self.samples[index].is_some() {
            return; // replayed twice (resume): first wins
        }
        if self.running.len() < r.values.len() {
            self.running.resize(r.values.len(), Default::default());
        }
        for (acc, v) in self.running.iter_mut().zip(&r.values) {
            for q in keys::shown() {
                acc[q].push(v[q]);
            }
        }
        if let Some(w) = &r.waveforms {
            if self.waves.len() < w.len() {
                self.waves.resize(w.len(), Default::default());
            }
            for (acc, w) in self.waves.iter_mut().zip(w) {
                for (a, s) in acc.iter_mut().zip(w.series()) {
                    a.push(s);
                }
            }
        }
        self.failures.remove(&index);
        self.samples[index] = Some(r.values);
        self.done += 1;
    }
}

/// Screen modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// Studies: tree of statistics, mean ± std waveforms, Sobol' indices.
    #[default]
    Study,
    /// Parameter scan of the deterministic model.
    Scan,
}

/// The whole state of the workbench.
#[derive(Clone, Debug, PartialEq)]
pub struct App {
    /// Name of the network the studies run on (shown in the tab line).
    pub network: String,
    pub arteries: Vec<TreeArtery>,
    pub groups: Vec<String>,
    /// Per group, its arteries in network order.
    pub members: Vec<Vec<usize>>,
    pub folded: Vec<bool>,
    pub cursor: usize,
    pub quantity: Qoi,
    pub cases: Vec<CaseView>,
    pub case: usize,
    pub mode: Mode,
    pub help: bool,
    pub quit: bool,
    pub theme: Theme,
    /// The nominal run (the preset's parameters), shown in every waveform pane.
    pub nominal: Option<Box<ScanResult>>,
    pub scan: ScanState,
    /// Whether the engine starts studies itself (false when watching a directory).
    pub live: bool,
    /// The latest tick's time.
    pub now: Option<Instant>,
    /// The screen's size, from the terminal's resize events (the run loop sends one at
    /// start): where the mouse's clicks land ([`super::ui::hit`]).
    pub area: Option<Rect>,
    /// Path view, network view, the network's colour statistic.
    pub views: Views,
    /// Parents, path distances and the schematic layout (empty without a network).
    pub topology: Topology,
    next_id: RunId,
}

/// Rows the mouse wheel moves the tree's cursor per notch.
pub const WHEEL_ROWS: isize = 3;

impl App {
    /// A workbench for these arteries (network order) and groups, with one study slot per
    /// case name.
    pub fn new(
        arteries: Vec<TreeArtery>,
        groups: Vec<String>,
        cases: &[&str],
        nominal_params: ScanParams,
        theme: Theme,
    ) -> App {
        let mut members = vec![Vec::new(); groups.len()];
        for (i, a) in arteries.iter().enumerate() {
            if let Some(m) = members.get_mut(a.group) {
                m.push(i);
            }
        }
        App {
            network: String::new(),
            folded: vec![false; groups.len()],
            members,
            arteries,
            groups,
            cursor: 1,
            quantity: Qoi::Pp,
            cases: cases.iter().map(|c| CaseView::new(c)).collect(),
            case: 0,
            mode: Mode::Study,
            help: false,
            quit: false,
            theme,
            nominal: None,
            scan: ScanState {
                params: nominal_params,
                nominal_params,
                selected: ScanParam::Period,
                generation: 0,
                running: false,
                current: None,
                previous: None,
                error: None,
                surrogate: None,
            },
            live: true,
            now: None,
            area: None,
            views: Views::default(),
            topology: Topology::default(),
            next_id: 1,
        }
    }

    /// A workbench for a network (its vessels and groups).
    pub fn for_network(
        net: &crate::network::Network,
        cases: &[&str],
        nominal_params: ScanParams,
        theme: Theme,
    ) -> App {
        let arteries = net
            .vessels
            .iter()
            .map(|v| TreeArtery {
                id: v.id,
                name: v.name.clone(),
                group: v.group,
            })
            .collect();
        let groups = net.groups.iter().map(|g| g.name.clone()).collect();
        let mut app = App::new(arteries, groups, cases, nominal_params, theme);
        app.network = net.name.clone();
        app.topology = Topology::of(net);
        app
    }

    /// The effects of starting up: the visible case's study and the nominal run.
    pub fn start(&mut self) -> Vec<Effect> {
        let mut fx = Vec::new();
        if self.live {
            let id = self.new_id();
            self.cases[self.case].id = Some(id);
            fx.push(Effect::RunStudy {
                case: self.case,
                id,
            });
        }
        self.scan.running = true;
        fx.push(Effect::StartScan {
            generation: self.scan.generation,
            params: self.scan.params,
        });
        fx
    }

    /// A fresh study id (watch mode and tests assign their own through [`App::set_study_id`]).
    pub fn new_id(&mut self) -> RunId {
        let id = self.next_id;
        self.next_id += 1;
        id
    }

    /// Accept the events of study run `id` in slot `case` (and no other run's).
    pub fn set_study_id(&mut self, case: usize, id: RunId) {
        if let Some(c) = self.cases.get_mut(case) {
            c.id = Some(id);
        }
        self.next_id = self.next_id.max(id + 1);
    }

    pub fn visible(&self) -> &CaseView {
        &self.cases[self.case]
    }

    /// The rows of the tree as it is folded now.
    pub fn rows(&self) -> Vec<Row> {
        let mut rows = Vec::with_capacity(self.arteries.len() + self.groups.len());
        for (g, m) in self.members.iter().enumerate() {
            rows.push(Row::Group(g));
            if !self.folded[g] {
                rows.extend(m.iter().map(|&v| Row::Artery(v)));
            }
        }
        rows
    }

    /// The artery the panes show: the one under the cursor, or the first of the group under it.
    pub fn selected_artery(&self) -> Option<usize> {
        match self.rows().get(self.cursor)? {
            Row::Artery(v) => Some(*v),
            Row::Group(g) => self.members[*g].first().copied(),
        }
    }

    /// Applies one event.
    pub fn update(&mut self, ev: Event) -> Vec<Effect> {
        // The surrogate answers at once: re-evaluated (when its inputs changed) right after
        // the key that nudged them, or the level's fit that replaced it.
        let refresh = matches!(
            ev,
            Event::Input(_) | Event::Study(_, StudyMsg::Surrogate(_))
        );
        let fx = self.apply(ev);
        if refresh {
            self.refresh_surrogate();
        }
        fx
    }

    fn apply(&mut self, ev: Event) -> Vec<Effect> {
        match ev {
            Event::Tick(now) => {
                self.now = Some(now);
                for c in &mut self.cases {
                    if c.state == CaseState::Running || c.state == CaseState::Watching {
                        c.rate.tick(now, c.done);
                    }
                }
                Vec::new()
            }
            Event::Input(TermEvent::Key(k)) => self.key(k),
            Event::Input(TermEvent::Mouse(m)) => self.mouse(m),
            Event::Input(TermEvent::Resize(w, h)) => {
                self.area = Some(Rect::new(0, 0, w, h));
                Vec::new()
            }
            Event::Input(_) => Vec::new(),
            Event::Study(id, msg) => {
                self.study(id, msg);
                Vec::new()
            }
            Event::Scan(generation, result) => {
                self.scan_result(generation, result);
                Vec::new()
            }
            Event::Terminate => {
                self.quit = true;
                vec![Effect::CancelScan]
            }
        }
    }

    fn study(&mut self, id: RunId, msg: StudyMsg) {
        let Some(slot) = self.cases.iter().position(|c| c.id == Some(id)) else {
            return; // a run that is no longer followed
        };
        let visible = slot == self.case;
        let c = &mut self.cases[slot];
        match msg {
            StudyMsg::Planned {
                case: _,
                inputs,
                level_runs,
                resumed: _,
            } => {
                c.inputs = inputs;
                c.level_runs = level_runs;
                if c.state != CaseState::Watching {
                    c.state = if c.user_paused || !visible {
                        CaseState::Paused
                    } else {
                        CaseState::Running
                    };
                }
                c.rate.reset();
            }
            StudyMsg::SampleDone { index, result } => c.store(index, result),
            StudyMsg::SampleFailed { index, reason } => {
                let done = c.samples.get(index).is_some_and(Option::is_some);
                if !done {
                    c.failures.insert(index, reason);
                }
            }
            StudyMsg::LevelDone(stats) => {
                c.levels.retain(|l| l.level != stats.level);
                c.levels.push(stats);
                c.levels.sort_by_key(|l| l.level);
            }
            StudyMsg::Stopped => {
                if c.state == CaseState::Running {
                    c.state = CaseState::Paused;
                }
            }
            StudyMsg::Finished => {
                if c.state != CaseState::Watching {
                    c.state = CaseState::Finished;
                }
            }
            StudyMsg::Error(e) => c.state = CaseState::Error(e),
            StudyMsg::Notice(n) => c.notice = Some(n),
            StudyMsg::Surrogate(f) => c.surrogate = Some(f),
        }
    }

    fn key(&mut self, k: KeyEvent) -> Vec<Effect> {
        if k.kind == KeyEventKind::Release {
            return Vec::new();
        }
        let ctrl = k.modifiers.contains(KeyModifiers::CONTROL);
        if ctrl && matches!(k.code, KeyCode::Char('c') | KeyCode::Char('d')) {
            self.quit = true;
            return vec![Effect::CancelScan];
        }
        if self.help {
            // Any key closes the help; q still quits.
            self.help = false;
            if k.code == KeyCode::Char('q') {
                self.quit = true;
                return vec![Effect::CancelScan];
            }
            return Vec::new();
        }
        if self.view_key(&k).is_some() {
            return Vec::new();
        }
        match k.code {
            KeyCode::Char('q') => {
                self.quit = true;
                return vec![Effect::CancelScan];
            }
            KeyCode::Char('?') => self.help = true,
            KeyCode::Esc if self.mode == Mode::Scan => self.mode = Mode::Study,
            KeyCode::Tab => return self.switch_case((self.case + 1) % self.cases.len()),
            KeyCode::BackTab => {
                let n = self.cases.len();
                return self.switch_case((self.case + n - 1) % n);
            }
            KeyCode::Char(c @ '1'..='9') => {
                let i = c as usize - '1' as usize;
                if i < self.cases.len() {
                    return self.switch_case(i);
                }
            }
            KeyCode::Down | KeyCode::Char('j') => self.move_cursor(1),
            KeyCode::Up | KeyCode::Char('k') => self.move_cursor(-1),
            KeyCode::PageDown => self.move_cursor(10),
            KeyCode::PageUp => self.move_cursor(-10),
            KeyCode::Home => self.cursor = 0,
            KeyCode::End | KeyCode::Char('G') => self.cursor = self.rows().len().saturating_sub(1),
            KeyCode::Enter => self.toggle_fold(None),
            KeyCode::Char(c) if keys::quantity_for_key(c).is_some() => {
                self.quantity = keys::quantity_for_key(c).unwrap_or(self.quantity);
            }
            KeyCode::Char(' ') => return self.toggle_pause(),
            KeyCode::Char('D') if self.live => {
                let case = self.case;
                let id = self.new_id();
                self.set_study_id(case, id);
                self.cases[case].state = CaseState::Watching;
                self.cases[case].notice = None;
                return vec![Effect::DetachStudy { case, id }];
            }
            KeyCode::Char('s') => {
                self.mode = match self.mode {
                    Mode::Study => Mode::Scan,
                    Mode::Scan => Mode::Study,
                }
            }
            _ if self.mode == Mode::Scan => return self.scan_key(k),
            KeyCode::Left | KeyCode::Char('h') => self.toggle_fold(Some(true)),
            KeyCode::Right | KeyCode::Char('l') => self.toggle_fold(Some(false)),
            _ => {}
        }
        Vec::new()
    }

    /// A left click selects the artery (or folds the group) under it, or switches to the case
    /// of the tab under it; the wheel over the tree moves its cursor [`WHEEL_ROWS`] rows (the
    /// tree scrolls with it). A click closes the help. Everything else is ignored.
    fn mouse(&mut self, m: MouseEvent) -> Vec<Effect> {
        let Some(area) = self.area else {
            return Vec::new();
        };
        let click = matches!(m.kind, MouseEventKind::Down(MouseButton::Left));
        if self.help {
            if click {
                self.help = false;
            }
            return Vec::new();
        }
        let hit = super::ui::hit(self, area, m.column, m.row);
        let in_tree = matches!(
            hit,
            super::ui::Hit::Tree | super::ui::Hit::TreeRow(_) | super::ui::Hit::Artery(_)
        );
        match m.kind {
            MouseEventKind::ScrollDown if in_tree => self.move_cursor(WHEEL_ROWS),
            MouseEventKind::ScrollUp if in_tree => self.move_cursor(-WHEEL_ROWS),
            _ if !click => {}
            _ => match hit {
                super::ui::Hit::Tab(i) => return self.switch_case(i),
                super::ui::Hit::TreeRow(i) => {
                    self.cursor = i;
                    if matches!(self.rows().get(i), Some(Row::Group(_))) {
                        self.toggle_fold(None);
                    }
                }
                super::ui::Hit::Artery(v) => self.select_artery(v),
                super::ui::Hit::Tree | super::ui::Hit::Elsewhere => {}
            },
        }
        Vec::new()
    }

    fn move_cursor(&mut self, d: isize) {
        let n = self.rows().len();
        if n == 0 {
            return;
        }
        self.cursor = (self.cursor as isize + d).clamp(0, n as isize - 1) as usize;
    }

    /// Folds (`Some(true)`), unfolds (`Some(false)`) or toggles (`None`) the group under the
    /// cursor or of the artery under it; the cursor lands on the group's row when it folds.
    fn toggle_fold(&mut self, fold: Option<bool>) {
        let rows = self.rows();
        let Some(row) = rows.get(self.cursor) else {
            return;
        };
        let g = match *row {
            Row::Group(g) => g,
            Row::Artery(v) => self.arteries[v].group,
        };
        let now = fold.unwrap_or(!self.folded[g]);
        if matches!(row, Row::Artery(_)) && fold == Some(false) {
            return; // already open
        }
        self.folded[g] = now;
        if let Some(i) = self.rows().iter().position(|r| *r == Row::Group(g)) {
            if now {
                self.cursor = i;
            }
        }
        let n = self.rows().len();
        self.cursor = self.cursor.min(n.saturating_sub(1));
    }

    fn switch_case(&mut self, to: usize) -> Vec<Effect> {
        if to == self.case || to >= self.cases.len() {
            return Vec::new();
        }
        let mut fx = Vec::new();
        let from = self.case;
        self.case = to;
        if !self.live {
            return fx;
        }
        if matches!(
            self.cases[from].state,
            CaseState::Running | CaseState::Waiting
        ) && self.cases[from].id.is_some()
            && !self.cases[from].user_paused
        {
            fx.push(Effect::PauseStudy { case: from });
            self.cases[from].state = CaseState::Paused;
        }
        let c = &mut self.cases[to];
        match c.id {
            None => {
                let id = self.next_id;
                self.next_id += 1;
                self.cases[to].id = Some(id);
                fx.push(Effect::RunStudy { case: to, id });
            }
            Some(_) if c.state == CaseState::Paused && !c.user_paused => {
                c.state = if c.level_runs.is_empty() {
                    CaseState::Waiting
                } else {
                    CaseState::Running
                };
                c.rate.reset();
                fx.push(Effect::ResumeStudy { case: to });
            }
            Some(_) => {}
        }
        fx
    }

    fn toggle_pause(&mut self) -> Vec<Effect> {
        if !self.live {
            return Vec::new();
        }
        let case = self.case;
        let c = &mut self.cases[case];
        match c.state {
            CaseState::Running => {
                c.user_paused = true;
                c.state = CaseState::Paused;
                vec![Effect::PauseStudy { case }]
            }
            CaseState::Paused => {
                c.user_paused = false;
                c.state = CaseState::Running;
                c.rate.reset();
                vec![Effect::ResumeStudy { case }]
            }
            CaseState::Waiting => {
                c.user_paused = !c.user_paused;
                if c.user_paused {
                    vec![Effect::PauseStudy { case }]
                } else {
                    vec![Effect::ResumeStudy { case }]
                }
            }
            _ => Vec::new(),
        }
    }

    /// The figure the tree shows for artery `v`: mean and (when known) std of the selected
    /// quantity, SI units, and where it comes from.
    pub fn figure(&self, v: usize) -> Option<(f64, Option<f64>)> {
        let q = self.quantity;
        if self.mode == Mode::Scan {
            return self.scan_value(v, q).map(|(x, _)| (x, None));
        }
        let c = self.visible();
        if let (Some(l), _) = c.last_levels() {
            if let Some(a) = l.arteries.get(v) {
                return Some((a.mean[q], Some(a.std[q])));
            }
        }
        if let Some(r) = c.running.get(v).map(|r| &r[q]).filter(|r| r.n > 0) {
            return Some((r.mean, (r.n > 1).then(|| r.std())));
        }
        self.nominal
            .as_ref()
            .and_then(|r| r.value(v, q))
            .map(|x| (x, None))
    }

    /// Where [`App::figure`] comes from, for the tree's title.
    pub fn figure_source(&self) -> String {
        if self.mode == Mode::Scan {
            return self.scan_source().label();
        }
        let c = self.visible();
        if let (Some(l), _) = c.last_levels() {
            return format!("level {}", l.level);
        }
        if c.done > 0 {
            return format!("{} runs", c.done);
        }
        "nominal".into()
    }

    /// The nominal waveforms of artery `v`.
    pub fn nominal_waves(&self, v: usize) -> Option<&MidpointWaveforms> {
        self.nominal.as_ref().and_then(|r| r.waveforms.get(v))
    }
}
