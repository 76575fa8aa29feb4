//! The workbench's state and its one way of changing: [`App::update`] applies an [`Event`] and
//! returns the [`Effect`]s the run loop must carry out (start a scan, pause a study, ...).
//! Nothing here does IO or looks at a clock, so a test drives the whole App with scripted
//! events, and drawing ([`super::ui::draw`]) is a pure function of `&App` that reads it
//! through the accessors here and in `app/query.rs` (the fields are private).
//!
//! The keys come from [`super::keys`]'s table; a click is placed with [`super::layout`]'s
//! geometry (the same the drawing uses), never by asking the renderer.

pub use super::case::{CaseState, CaseView, Row, TreeArtery};
use super::data::{Qoi, RunId, StudyMsg};
use super::event::{Effect, Event};
use super::keys::{self, Action, Fold, Move};
use super::layout::{self, Hit, LeftPane};
use super::scan_mode::ScanState;
use super::theme::Theme;
use super::views::{Topology, Views};
use crate::study::scan::{ScanParams, ScanResult};
use crossterm::event::{
    Event as TermEvent, KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent,
    MouseEventKind,
};
use ratatui::layout::Rect;
use ratatui::text::Span;

mod query;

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
    network: String,
    arteries: Vec<TreeArtery>,
    groups: Vec<String>,
    /// Per group, its arteries in network order.
    members: Vec<Vec<usize>>,
    folded: Vec<bool>,
    cursor: usize,
    quantity: Qoi,
    cases: Vec<CaseView>,
    case: usize,
    mode: Mode,
    help: bool,
    /// The first line of the help box shown (it scrolls when it is taller than the screen).
    help_scroll: usize,
    quit: bool,
    theme: Theme,
    /// The nominal run (the preset's parameters), shown in every waveform pane.
    nominal: Option<Box<ScanResult>>,
    scan: ScanState,
    /// Whether the engine starts studies itself (false when watching a directory).
    live: bool,
    /// The screen's size, from the terminal's resize events (the run loop sends one at
    /// start): where the mouse's clicks land ([`layout::hit`]).
    area: Option<Rect>,
    /// Path view, network view, the network's colour statistic.
    views: Views,
    /// Parents, path distances and the schematic layout (empty without a network).
    topology: Topology,
    /// A second study drawn faintly behind the visible one (`--compare`).
    compared: Option<std::sync::Arc<super::compare::Compared>>,
    next_id: RunId,
}

/// Rows the mouse wheel moves the tree's cursor per notch.
pub const WHEEL_ROWS: isize = 3;
/// Rows PgUp and PgDn move the tree's cursor.
pub const PAGE_ROWS: isize = 10;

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
            help_scroll: 0,
            quit: false,
            theme,
            nominal: None,
            scan: ScanState::new(nominal_params),
            live: true,
            area: None,
            views: Views::default(),
            topology: Topology::default(),
            compared: None,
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

    /// A workbench for the cases of the tabs ([`super::open_cases::resolve`]), named by their
    /// case names, each with its inputs.
    pub fn for_cases(
        net: &crate::network::Network,
        cases: &[super::open_cases::OpenCase],
        nominal_params: ScanParams,
        theme: Theme,
    ) -> App {
        let names: Vec<&str> = cases.iter().map(|c| c.case.name.as_str()).collect();
        let mut app = App::for_network(net, &names, nominal_params, theme);
        for (view, c) in app.cases.iter_mut().zip(cases) {
            view.input_info = super::inputs::InputInfo::of_case(&c.case);
            let knobs = crate::study::scan::CaseKnobs::of_case(std::sync::Arc::clone(&c.case));
            view.knobs = (!knobs.knobs.is_empty()).then(|| std::sync::Arc::new(knobs));
        }
        let first = app.cases.first().and_then(|c| c.knobs.clone());
        app.scan.set_knobs(first);
        app
    }

    /// Gives case `case` its inputs' descriptions (the help lists them).
    pub fn set_case_inputs(&mut self, case: usize, inputs: Vec<super::inputs::InputInfo>) {
        if let Some(c) = self.cases.get_mut(case) {
            c.input_info = inputs;
        }
    }

    /// Draws study `c` faintly behind the visible study's waveforms (`--compare`).
    pub fn set_compared(&mut self, c: super::compare::Compared) {
        self.compared = Some(std::sync::Arc::new(c));
    }

    /// Turns the workbench into a follower of one study directory that another process fills
    /// (`--watch`): no study starts here, the first case is watched; `network` names the
    /// study's network in the tab line. Returns the id its events must carry.
    pub fn watch_first_case(&mut self, network: &str) -> RunId {
        self.live = false;
        self.network = network.to_string();
        let id = self.new_id();
        self.set_study_id(0, id);
        self.cases[0].state = CaseState::Watching;
        id
    }

    /// Whether the engine starts studies itself; `false` for a workbench without one (the
    /// screenshots, a watched directory).
    pub fn set_live(&mut self, live: bool) {
        self.live = live;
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
        fx.push(self.scan.start());
        if self.live {
            // The hidden cases: a look at their stores, so that a complete one says so in its
            // tab before it is visited.
            let visible = self.case;
            for case in (0..self.cases.len()).filter(|&c| c != visible) {
                let id = self.new_id();
                self.cases[case].peek = Some(id);
                fx.push(Effect::PeekStudy { case, id });
            }
        }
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

    /// The nominal run, as if its scan job had answered (fixtures and tests).
    #[doc(hidden)]
    pub fn set_nominal(&mut self, r: Box<ScanResult>) {
        self.nominal = Some(r);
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
                for c in &mut self.cases {
                    if c.counting() {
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
                if let Some(n) = self.scan.result(generation, result) {
                    self.nominal = Some(n);
                }
                Vec::new()
            }
            Event::Terminate => self.quit_now(),
        }
    }

    fn study(&mut self, id: RunId, msg: StudyMsg) {
        let Some(slot) = self.cases.iter().position(|c| c.id == Some(id)) else {
            // A look at a hidden case's store that found it complete (before its study starts).
            if let (Some(c), StudyMsg::Finished) = (
                self.cases
                    .iter_mut()
                    .find(|c| c.id.is_none() && c.peek == Some(id)),
                &msg,
            ) {
                c.state = CaseState::Finished;
            }
            return; // otherwise a run that is no longer followed
        };
        let visible = slot == self.case;
        let c = &mut self.cases[slot];
        match msg {
            StudyMsg::Planned {
                case: _,
                inputs,
                level_runs,
                resumed,
                adding,
            } => {
                // Every point of the target level already on disk: nothing will run.
                let complete = level_runs.last().is_some_and(|&n| resumed >= n);
                c.inputs = inputs;
                c.level_runs = level_runs;
                c.adding = adding;
                if c.state != CaseState::Watching {
                    c.state = if complete {
                        CaseState::Finished
                    } else if c.user_paused || !visible {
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
            // Watched or run here: a study whose every point is in is done.
            StudyMsg::Finished => c.state = CaseState::Finished,
            StudyMsg::Error(e) => c.state = CaseState::Error(e),
            StudyMsg::Notice(n) => c.notice = Some(n),
            StudyMsg::Surrogate(f) => c.surrogate = Some(f),
            StudyMsg::Following(holder) => {
                c.state = CaseState::Watching;
                c.caught_up = false;
                c.rate.reset();
                c.notice = Some(format!("followed: {holder} runs it"));
            }
            StudyMsg::CaughtUp => {
                c.caught_up = true;
                c.rate.reset();
            }
            StudyMsg::Convergence(v) => c.convergence = Some(v),
        }
    }

    fn quit_now(&mut self) -> Vec<Effect> {
        self.quit = true;
        vec![Effect::CancelScan]
    }

    fn key(&mut self, k: KeyEvent) -> Vec<Effect> {
        if k.kind == KeyEventKind::Release {
            return Vec::new();
        }
        let ctrl = k.modifiers.contains(KeyModifiers::CONTROL);
        if ctrl && matches!(k.code, KeyCode::Char('c') | KeyCode::Char('d')) {
            return self.quit_now();
        }
        if self.help {
            // The arrows and page keys scroll the help; any other key closes it; q still
            // quits.
            let (now, max) = (self.help_scroll, self.help_lines());
            let page = PAGE_ROWS as usize;
            let scroll = match k.code {
                KeyCode::Down | KeyCode::Char('j') => Some((now + 1).min(max)),
                KeyCode::Up | KeyCode::Char('k') => Some(now.saturating_sub(1)),
                KeyCode::PageDown => Some((now + page).min(max)),
                KeyCode::PageUp => Some(now.saturating_sub(page)),
                KeyCode::Home => Some(0),
                _ => None,
            };
            if let Some(s) = scroll {
                self.help_scroll = s;
                return Vec::new();
            }
            self.help = false;
            if k.code == KeyCode::Char('q') {
                return self.quit_now();
            }
            return Vec::new();
        }
        match keys::action(k.code, self.mode == Mode::Scan, self.cases.len()) {
            Some(a) => self.act(a),
            None => Vec::new(),
        }
    }

    /// Carries out a key's action.
    fn act(&mut self, a: Action) -> Vec<Effect> {
        match a {
            Action::Quit => return self.quit_now(),
            Action::Help => {
                self.help = true;
                self.help_scroll = 0;
            }
            Action::NextCase => return self.switch_case((self.case + 1) % self.cases.len()),
            Action::PrevCase => {
                let n = self.cases.len();
                return self.switch_case((self.case + n - 1) % n);
            }
            Action::Case(i) => return self.switch_case(i),
            Action::Quantity(q) => self.quantity = q,
            Action::Pause => return self.toggle_pause(),
            Action::Detach => return self.detach(),
            Action::ScanMode => {
                self.mode = match self.mode {
                    Mode::Study => Mode::Scan,
                    Mode::Scan => Mode::Study,
                }
            }
            Action::LeaveScan => self.mode = Mode::Study,
            Action::Move(m) => self.move_key(m),
            Action::Fold(Fold::Toggle) => self.toggle_fold(None),
            Action::Fold(Fold::Close) => self.toggle_fold(Some(true)),
            Action::Fold(Fold::Open) => self.toggle_fold(Some(false)),
            Action::View(v) => {
                let inputs = self.visible().inputs.len();
                self.views.act(v, inputs);
            }
            Action::Scan(s) => {
                let selected = self.selected_artery();
                return self.scan.act(s, selected);
            }
        }
        Vec::new()
    }

    fn move_key(&mut self, m: Move) {
        match m {
            Move::Down => self.move_cursor(1),
            Move::Up => self.move_cursor(-1),
            Move::PageDown => self.move_cursor(PAGE_ROWS),
            Move::PageUp => self.move_cursor(-PAGE_ROWS),
            Move::Home => self.cursor = 0,
            Move::End => self.cursor = self.rows().len().saturating_sub(1),
        }
    }

    fn detach(&mut self) -> Vec<Effect> {
        let c = &mut self.cases[self.case];
        let why = if c.state == CaseState::Finished {
            Some("D: the study is complete; nothing to detach")
        } else if !self.live {
            Some("D: this study runs in another process; it is only followed here")
        } else {
            None
        };
        if let Some(why) = why {
            c.notice = Some(why.to_string());
            return Vec::new();
        }
        let case = self.case;
        let id = self.new_id();
        self.set_study_id(case, id);
        self.cases[case].state = CaseState::Watching;
        self.cases[case].notice = None;
        vec![Effect::DetachStudy { case, id }]
    }

    /// The widths of the tabs' labels, for the tab line's geometry ([`layout::tab_rects`]).
    pub fn tab_widths(&self) -> Vec<u16> {
        self.cases
            .iter()
            .enumerate()
            .map(|(i, c)| Span::raw(c.tab_label(i)).width() as u16)
            .collect()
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
        let ids = self.artery_ids();
        let left = if self.views.network {
            LeftPane::Map {
                schematic: self.topology.layout.as_ref(),
                ids: &ids,
            }
        } else {
            LeftPane::Tree {
                rows: self.rows().len(),
                cursor: self.cursor,
            }
        };
        let hit = layout::hit(area, &self.tab_widths(), left, m.column, m.row);
        match m.kind {
            MouseEventKind::ScrollDown if hit.in_tree() => self.move_cursor(WHEEL_ROWS),
            MouseEventKind::ScrollUp if hit.in_tree() => self.move_cursor(-WHEEL_ROWS),
            _ if !click => {}
            _ => match hit {
                Hit::Tab(i) => return self.switch_case(i),
                Hit::TreeRow(i) => {
                    self.cursor = i;
                    if matches!(self.rows().get(i), Some(Row::Group(_))) {
                        self.toggle_fold(None);
                    }
                }
                Hit::Artery(v) => self.select_artery(v),
                Hit::Tree | Hit::Elsewhere => {}
            },
        }
        Vec::new()
    }

    /// Puts the cursor on artery `v`'s row (unfolding its group).
    pub fn select_artery(&mut self, v: usize) {
        let Some(a) = self.arteries.get(v) else {
            return;
        };
        if let Some(f) = self.folded.get_mut(a.group) {
            *f = false;
        }
        if let Some(i) = self.rows().iter().position(|r| *r == Row::Artery(v)) {
            self.cursor = i;
        }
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
        let from = self.case;
        self.case = to;
        // The scan nudges the visible case's inputs.
        let mut fx = self.scan.set_knobs(self.cases[to].knobs.clone());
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
        match self.cases[to].id {
            None => {
                let id = self.new_id();
                self.cases[to].id = Some(id);
                fx.push(Effect::RunStudy { case: to, id });
            }
            Some(_) if self.cases[to].state == CaseState::Paused && !self.cases[to].user_paused => {
                let c = &mut self.cases[to];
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
        let case = self.case;
        let c = &mut self.cases[case];
        // What space cannot do, it says (never a frozen screen over a running study).
        let why = match c.state {
            CaseState::Watching => Some(
                "␣ cannot pause: another process runs this study and the workbench only follows it (stop that process to pause it)",
            ),
            CaseState::Finished => Some("␣: the study is complete; nothing to pause"),
            CaseState::Error(_) => Some("␣: the study stopped with an error (below)"),
            CaseState::Waiting | CaseState::Running | CaseState::Paused => None,
        };
        if let Some(why) = why {
            c.notice = Some(why.to_string());
            return Vec::new();
        }
        if !self.live {
            return Vec::new();
        }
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
            CaseState::Finished | CaseState::Watching | CaseState::Error(_) => Vec::new(),
        }
    }

    /// Every case that stopped with an error, as `case: message` (printed when the workbench
    /// closes, which then exits with a failure).
    pub fn errors(&self) -> Vec<String> {
        self.cases
            .iter()
            .filter_map(|c| match &c.state {
                CaseState::Error(e) => Some(format!("{}: {e}", c.name)),
                CaseState::Waiting
                | CaseState::Running
                | CaseState::Paused
                | CaseState::Finished
                | CaseState::Watching => None,
            })
            .collect()
    }
}
