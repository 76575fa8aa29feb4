//! What the App answers the drawing and the tests: read-only accessors of its state and the
//! figures derived from it (a figure of the tree, the scan's source, the network view's
//! values, the path view's points), and the surrogate's re-evaluation when the scan's inputs
//! change ([`App::refresh_surrogate`], never per frame).

use super::{App, Mode};
use crate::study::scan::ScanResult;
use crate::tui::case::{CaseView, TreeArtery};
use crate::tui::data::{MidpointWaveforms, PerQoi, Qoi};
use crate::tui::scan_mode::{ScanSource, ScanState, SurrogateAnswer};
use crate::tui::theme::Theme;
use crate::tui::views::{NetColor, PathPoint, Topology, Views};

impl App {
    /// The network's name (the tab line).
    pub fn network(&self) -> &str {
        &self.network
    }
    /// The arteries, in network order.
    pub fn arteries(&self) -> &[TreeArtery] {
        &self.arteries
    }
    /// The user ids of the arteries, in network order.
    pub fn artery_ids(&self) -> Vec<u32> {
        self.arteries.iter().map(|a| a.id).collect()
    }
    /// The groups' names.
    pub fn groups(&self) -> &[String] {
        &self.groups
    }
    /// Per group, its arteries in network order.
    pub fn members(&self) -> &[Vec<usize>] {
        &self.members
    }
    /// Per group, whether it is folded.
    pub fn folded(&self) -> &[bool] {
        &self.folded
    }
    /// The cursor's row in [`App::rows`].
    pub fn cursor(&self) -> usize {
        self.cursor
    }
    /// The selected quantity.
    pub fn quantity(&self) -> Qoi {
        self.quantity
    }
    pub fn cases(&self) -> &[CaseView] {
        &self.cases
    }
    /// The names of the cases, in the order of the Tab key.
    pub fn case_names(&self) -> Vec<&str> {
        self.cases.iter().map(|c| c.name.as_str()).collect()
    }
    /// The index of the visible case.
    pub fn case(&self) -> usize {
        self.case
    }
    /// The first line of the help box shown (the drawing keeps it within the box's lines).
    pub fn help_scroll(&self) -> usize {
        self.help_scroll
    }

    /// At least as many lines as the help box holds at its narrowest (each key or input row
    /// wraps to at most three lines, with the notes and the physiology): how far it scrolls.
    pub(super) fn help_lines(&self) -> usize {
        let rows =
            crate::tui::keys::help(&self.case_names()).len() + self.visible().input_info.len();
        3 * rows + 30
    }

    pub fn visible(&self) -> &CaseView {
        &self.cases[self.case]
    }
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// Whether the help is open.
    pub fn help_open(&self) -> bool {
        self.help
    }
    /// Whether the user (or a signal) asked to quit.
    pub fn quit(&self) -> bool {
        self.quit
    }
    pub fn theme(&self) -> Theme {
        self.theme
    }
    /// Whether the engine starts studies itself (false when watching a directory).
    pub fn live(&self) -> bool {
        self.live
    }
    pub fn scan(&self) -> &ScanState {
        &self.scan
    }
    pub fn views(&self) -> Views {
        self.views
    }
    /// The study drawn behind the visible one (`--compare`).
    pub fn compared(&self) -> Option<&crate::tui::compare::Compared> {
        self.compared.as_deref()
    }
    pub fn topology(&self) -> &Topology {
        &self.topology
    }
    /// The nominal run, once it is in.
    pub fn nominal(&self) -> Option<&ScanResult> {
        self.nominal.as_deref()
    }

    /// The figure the tree shows for artery `v`: mean and (when known) std of the selected
    /// quantity, SI units, and where it comes from.
    pub fn figure(&self, v: usize) -> Option<(f64, Option<f64>)> {
        let q = self.quantity;
        if self.mode == Mode::Scan {
            return self.scan_value(v, q).map(|(x, _)| (x, None));
        }
        self.study_value(v, q).or_else(|| {
            self.nominal
                .as_ref()
                .and_then(|r| r.value(v, q))
                .map(|x| (x, None))
        })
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

    /// Re-evaluates the surrogate if the scan's inputs, the visible case or its fit changed
    /// since the last answer (a few microseconds: one basis evaluation and a product).
    pub(super) fn refresh_surrogate(&mut self) {
        let Some(fit) = self.visible().surrogate.clone() else {
            self.scan.surrogate = None;
            return;
        };
        if let Some(a) = &self.scan.surrogate {
            if a.case == self.case
                && a.fit == fit
                && a.params == self.scan.params
                && a.inputs == self.scan.inputs
            {
                return;
            }
        }
        let s = &fit.0;
        let n = self.arteries.len();
        let values = if s.arteries.len() != n {
            Err(format!(
                "the study's network has {} arteries, the scan's {n}",
                s.arteries.len()
            ))
        } else {
            s.scan_inputs(&self.scan.params)
                .map(|mut given| {
                    // The case's other inputs at the scan's values (the network's own ones
                    // until nudged).
                    if let Some(k) = &self.scan.knobs {
                        for (knob, v) in k.knobs.iter().zip(&self.scan.inputs) {
                            given.push((knob.name.clone(), *v));
                        }
                    }
                    given
                })
                .and_then(|given| s.predict(&given))
                .map(|p| {
                    (0..n)
                        .map(|a| {
                            PerQoi::from_fn(|q| p.value(&s.quantities, a, q).unwrap_or(f64::NAN))
                        })
                        .collect()
                })
                .map_err(|e| e.to_string())
        };
        self.scan.surrogate = Some(SurrogateAnswer {
            params: self.scan.params,
            inputs: self.scan.inputs.clone(),
            case: self.case,
            fit,
            values,
        });
    }

    /// The surrogate's answer for the current scan inputs, if it has one.
    pub fn surrogate_now(&self) -> Option<&[PerQoi<f64>]> {
        let a = self.scan.surrogate.as_ref()?;
        if a.params != self.scan.params || a.inputs != self.scan.inputs || a.case != self.case {
            return None;
        }
        a.values.as_deref().ok()
    }

    /// The scan-mode figure of artery `v`: the run at the current inputs, else the surrogate
    /// at them, else the last run, else the nominal run.
    pub fn scan_value(&self, v: usize, q: Qoi) -> Option<(f64, ScanSource)> {
        let s = &self.scan;
        if let Some(r) = s.current.as_ref().filter(|r| s.is_current(r)) {
            return r.value(v, q).map(|x| (x, ScanSource::Run));
        }
        if let Some(vals) = self.surrogate_now() {
            let level = s.surrogate.as_ref().map_or(0, SurrogateAnswer::level);
            return vals.get(v).map(|p| (p[q], ScanSource::Surrogate(level)));
        }
        if let Some(r) = &s.current {
            return r.value(v, q).map(|x| (x, ScanSource::Stale));
        }
        self.nominal
            .as_ref()
            .and_then(|r| r.value(v, q))
            .map(|x| (x, ScanSource::Nominal))
    }

    /// Where the scan-mode figures come from now (the tree's title).
    pub fn scan_source(&self) -> ScanSource {
        let v = self.selected_artery().unwrap_or(0);
        self.scan_value(v, self.quantity)
            .map_or(ScanSource::Nominal, |(_, s)| s)
    }

    /// Mean and std of quantity `q` at artery `v` in study mode: the last level's statistics,
    /// else the running ones; `None` before any sample.
    pub fn study_value(&self, v: usize, q: Qoi) -> Option<(f64, Option<f64>)> {
        let c = self.visible();
        if let (Some(l), _) = c.last_levels() {
            if let Some(a) = l.arteries.get(v) {
                return Some((a.mean[q], Some(a.std[q])));
            }
        }
        let r = c.running.get(v).map(|r| &r[q]).filter(|r| r.n > 0)?;
        Some((r.mean, (r.n > 1).then(|| r.std())))
    }

    /// The network view's value of every artery for the colour statistic (SI units for mean
    /// and std), and the range the colours span.
    pub fn network_values(&self) -> (Vec<Option<f64>>, Option<(f64, f64)>) {
        let q = self.quantity;
        let c = self.visible();
        let n = self.arteries.len();
        let vals: Vec<Option<f64>> = (0..n)
            .map(|v| match self.views.color {
                NetColor::Mean if self.mode == Mode::Scan => self.scan_value(v, q).map(|x| x.0),
                NetColor::Mean => self
                    .study_value(v, q)
                    .map(|x| x.0)
                    .or_else(|| self.nominal.as_ref().and_then(|r| r.value(v, q))),
                NetColor::Std => self.study_value(v, q).and_then(|x| x.1),
                NetColor::Sobol(i) => c
                    .levels
                    .last()
                    .and_then(|l| l.arteries.get(v))
                    .and_then(|a| a.sobol[q].first.get(i).copied()),
            })
            .map(|x| x.filter(|x| x.is_finite()))
            .collect();
        // Sobol' indices on their own scale [0, 1], so that two inputs' maps compare.
        let range = match self.views.color {
            NetColor::Sobol(_) => Some((0.0, 1.0)),
            NetColor::Mean | NetColor::Std => {
                let it = vals.iter().flatten();
                let lo = it.clone().copied().fold(f64::INFINITY, f64::min);
                let hi = it.copied().fold(f64::NEG_INFINITY, f64::max);
                (lo <= hi).then_some((lo, hi))
            }
        };
        (vals, range)
    }

    /// The label of the colour statistic.
    pub fn color_label(&self) -> String {
        match self.views.color {
            NetColor::Mean if self.mode == Mode::Scan => "scan".into(),
            NetColor::Mean => "mean".into(),
            NetColor::Std => "std".into(),
            NetColor::Sobol(i) => match self.visible().inputs.get(i) {
                Some(name) => format!("S1 {name}"),
                None => format!("S1 input {}", i + 1),
            },
        }
    }

    /// The path view's points from the root to artery `v`, for the selected quantity.
    pub fn path_points(&self, v: usize) -> Vec<PathPoint> {
        let q = self.quantity;
        self.topology
            .path_to(v)
            .into_iter()
            .map(|a| {
                let (mean, std) = match self.mode {
                    Mode::Scan => (self.scan_value(a, q).map(|x| x.0), None),
                    Mode::Study => match self.study_value(a, q) {
                        Some((m, s)) => (Some(m), s),
                        None => (None, None),
                    },
                };
                PathPoint {
                    artery: a,
                    distance_m: self.topology.distance_m.get(a).copied().unwrap_or(f64::NAN),
                    mean,
                    std,
                    nominal: self.nominal.as_ref().and_then(|r| r.value(a, q)),
                }
            })
            .collect()
    }
}
