//! The workbench's extra views and the scan's surrogate, as state of the [`App`]:
//!
//! - the path view (waveform pane): the selected quantity along the path from the aortic root
//!   to the selected artery, mean ± std and nominal, against path distance;
//! - the network view (left pane): the schematic of `preset::layout`, arteries coloured by
//!   the mean, the std or one first-order Sobol' index of the selected quantity;
//! - the surrogate in scan mode: the study's polynomial-chaos surrogate (fitted by the engine
//!   once per completed level) evaluated at the nudged inputs as soon as the key is applied,
//!   then the deterministic run's answer beside it.
//!
//! Everything here is pure state: the surrogate's prediction is computed when the scan's
//! inputs, the visible case or its surrogate change ([`App::refresh_surrogate`]), never per
//! frame.

use super::app::{App, Mode, Row};
use super::data::{PerQoi, Qoi, SurrogateFit};
use crate::preset::Layout;
use crate::study::scan::ScanParams;
use crossterm::event::{KeyCode, KeyEvent};

/// What the network view colours the arteries by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NetColor {
    #[default]
    Mean,
    Std,
    /// The first-order Sobol' index of input `i` (the visible study's order).
    Sobol(usize),
}

/// Which views are on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Views {
    /// The waveform pane shows the path view.
    pub path: bool,
    /// The left pane shows the network instead of the tree.
    pub network: bool,
    pub color: NetColor,
}

/// The tree's shape, for the path and network views.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Topology {
    /// Per artery (network order), the artery feeding it ([`Network::parent`]; `None` at the
    /// root).
    ///
    /// [`Network::parent`]: crate::network::Network::parent
    pub parent: Vec<Option<usize>>,
    /// Per artery, the arteries from the root to it ([`Network::path_to`]).
    ///
    /// [`Network::path_to`]: crate::network::Network::path_to
    pub paths: Vec<Vec<usize>>,
    /// Per artery, the distance from the aortic root to its midpoint [m].
    pub distance_m: Vec<f64>,
    /// The schematic, when the network has one (`preset::layout_of`).
    pub layout: Option<Layout>,
}

impl Topology {
    pub fn of(net: &crate::network::Network) -> Topology {
        let parent = (0..net.vessels.len()).map(|v| net.parent(v)).collect();
        let paths = (0..net.vessels.len()).map(|v| net.path_to(v)).collect();
        let distance_m = crate::study::stats::artery_info(net)
            .iter()
            .map(|a| a.path_distance_m)
            .collect();
        Topology {
            parent,
            paths,
            distance_m,
            layout: crate::preset::layout_of(net).ok(),
        }
    }

    /// The arteries from the root to `v`, root first (just `v` for an unknown artery).
    pub fn path_to(&self, v: usize) -> Vec<usize> {
        self.paths.get(v).cloned().unwrap_or_else(|| vec![v])
    }
}

/// The surrogate's answer for one scan state.
#[derive(Clone, Debug, PartialEq)]
pub struct SurrogateAnswer {
    /// The scan's inputs it answers.
    pub params: ScanParams,
    /// The case whose surrogate it is, and the fit.
    pub case: usize,
    pub fit: SurrogateFit,
    /// Per artery PP, AD, RM (SI), or why the surrogate cannot answer (inputs outside the
    /// study's ranges, a scan parameter the study has no input for).
    pub values: Result<Vec<PerQoi<f64>>, String>,
}

impl SurrogateAnswer {
    /// The level the surrogate projects.
    pub fn level(&self) -> usize {
        self.fit.0.level
    }
}

/// Where a scan-mode figure comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScanSource {
    /// The deterministic run at the current inputs.
    Run,
    /// The surrogate of level `l` at the current inputs (the run is not in yet).
    Surrogate(usize),
    /// An older run (other inputs), while neither answer for the current ones is there.
    Stale,
    Nominal,
}

impl ScanSource {
    pub fn label(self) -> String {
        match self {
            ScanSource::Run => "run".into(),
            ScanSource::Surrogate(l) => format!("surrogate L{l}"),
            ScanSource::Stale => "previous run".into(),
            ScanSource::Nominal => "nominal".into(),
        }
    }
}

impl App {
    /// The keys of the views (any mode): `v` path view, `n` network view, `c` the network's
    /// colour statistic. `None` for any other key.
    pub(super) fn view_key(&mut self, k: &KeyEvent) -> Option<()> {
        match k.code {
            KeyCode::Char('v') => self.views.path = !self.views.path,
            KeyCode::Char('n') => self.views.network = !self.views.network,
            KeyCode::Char('c') => {
                let d = self.visible().inputs.len();
                self.views.color = match self.views.color {
                    NetColor::Mean => NetColor::Std,
                    NetColor::Std if d > 0 => NetColor::Sobol(0),
                    NetColor::Sobol(i) if i + 1 < d => NetColor::Sobol(i + 1),
                    _ => NetColor::Mean,
                };
            }
            _ => return None,
        }
        Some(())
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

    /// Re-evaluates the surrogate if the scan's inputs, the visible case or its fit changed
    /// since the last answer (a few microseconds: one basis evaluation and a product).
    pub fn refresh_surrogate(&mut self) {
        let Some(fit) = self.visible().surrogate.clone() else {
            self.scan.surrogate = None;
            return;
        };
        if let Some(a) = &self.scan.surrogate {
            if a.case == self.case && a.fit == fit && a.params == self.scan.params {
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
            case: self.case,
            fit,
            values,
        });
    }

    /// The surrogate's answer for the current scan inputs, if it has one.
    pub fn surrogate_now(&self) -> Option<&[PerQoi<f64>]> {
        let a = self.scan.surrogate.as_ref()?;
        if a.params != self.scan.params || a.case != self.case {
            return None;
        }
        a.values.as_deref().ok()
    }

    /// The scan-mode figure of artery `v`: the run at the current inputs, else the surrogate
    /// at them, else the last run, else the nominal run.
    pub fn scan_value(&self, v: usize, q: Qoi) -> Option<(f64, ScanSource)> {
        let s = &self.scan;
        if let Some(r) = s.current.as_ref().filter(|r| r.params == s.params) {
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
            _ => {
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
}

/// One artery of the path view: distance [m], mean and std (or a scan value), nominal (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    pub artery: usize,
    pub distance_m: f64,
    pub mean: Option<f64>,
    pub std: Option<f64>,
    pub nominal: Option<f64>,
}

impl App {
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
