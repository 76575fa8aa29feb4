//! Scan mode's state and keys: the parameters, the job generation, the last two runs and the
//! surrogate's answer ([`super::views`]).

use super::app::{App, Effect};
use super::views::SurrogateAnswer;
use crate::study::scan::{ScanParam, ScanParams, ScanResult, StiffnessTarget};
use crossterm::event::{KeyCode, KeyEvent};

/// The interactive scan.
#[derive(Clone, Debug, PartialEq)]
pub struct ScanState {
    pub params: ScanParams,
    pub nominal_params: ScanParams,
    pub selected: ScanParam,
    /// The generation of the newest request; results of other generations are stale.
    pub generation: u64,
    /// Whether the newest request is still running.
    pub running: bool,
    pub current: Option<Box<ScanResult>>,
    /// The result shown before `current`, drawn faint for comparison.
    pub previous: Option<Box<ScanResult>>,
    pub error: Option<String>,
    /// The visible study's surrogate at `params` (or why it has none there).
    pub surrogate: Option<SurrogateAnswer>,
}

impl App {
    pub(super) fn scan_result(&mut self, generation: u64, result: Result<Box<ScanResult>, String>) {
        if generation == 0 {
            if let Ok(r) = &result {
                if r.params == self.scan.nominal_params {
                    self.nominal = Some(r.clone());
                }
            }
        }
        if generation != self.scan.generation {
            return; // superseded
        }
        self.scan.running = false;
        match result {
            Ok(r) => {
                self.scan.error = None;
                if let Some(cur) = self.scan.current.take() {
                    self.scan.previous = Some(cur);
                }
                self.scan.current = Some(r);
            }
            Err(e) => self.scan.error = Some(e),
        }
    }

    pub(super) fn scan_key(&mut self, k: KeyEvent) -> Vec<Effect> {
        let all = ScanParam::ALL;
        let pos = all
            .iter()
            .position(|p| *p == self.scan.selected)
            .unwrap_or(0);
        match k.code {
            KeyCode::Left | KeyCode::Char('h') => {
                self.scan.selected = all[(pos + all.len() - 1) % all.len()]
            }
            KeyCode::Right | KeyCode::Char('l') => self.scan.selected = all[(pos + 1) % all.len()],
            KeyCode::Char('+') | KeyCode::Char('=') | KeyCode::Char(']') => return self.nudge(1),
            KeyCode::Char('-') | KeyCode::Char('_') | KeyCode::Char('[') => return self.nudge(-1),
            KeyCode::Char('g') => {
                self.scan.params.target = match self.scan.params.target {
                    StiffnessTarget::Aorta => match self.selected_artery() {
                        Some(v) => StiffnessTarget::Artery(v),
                        None => StiffnessTarget::Aorta,
                    },
                    StiffnessTarget::Artery(_) => StiffnessTarget::Aorta,
                };
                if self.scan.params.stiffness != 1.0 {
                    return self.rescan();
                }
            }
            KeyCode::Char('0') => {
                self.scan.params = self.scan.nominal_params;
                return self.rescan();
            }
            _ => {}
        }
        Vec::new()
    }

    fn nudge(&mut self, steps: i32) -> Vec<Effect> {
        let before = self.scan.params;
        self.scan.params.nudge(self.scan.selected, steps);
        if self.scan.params == before {
            return Vec::new();
        }
        self.rescan()
    }

    fn rescan(&mut self) -> Vec<Effect> {
        self.scan.generation += 1;
        self.scan.running = true;
        vec![Effect::StartScan {
            generation: self.scan.generation,
            params: self.scan.params,
        }]
    }
}
