//! Scan mode's state and keys: the parameters (T, Qmean, Qmax, the stiffness factor and the
//! visible case's other inputs, [`CaseKnobs`]), the job generation, the last two runs and the
//! surrogate's answer at the current parameters ([`SurrogateAnswer`]).

use super::data::{PerQoi, SurrogateFit};
use super::event::Effect;
use super::keys::ScanKey;
use crate::study::scan::{
    CaseKnobs, Knob, ScanParam, ScanParams, ScanPoint, ScanResult, StiffnessTarget,
};
use std::sync::Arc;

/// The interactive scan.
#[derive(Clone, Debug, PartialEq)]
pub struct ScanState {
    pub params: ScanParams,
    pub nominal_params: ScanParams,
    pub selected: Knob,
    /// The visible case's inputs besides T, Qmean, Qmax (none without a case), and their
    /// values (`inputs[k]` of knob k).
    pub knobs: Option<Arc<CaseKnobs>>,
    pub inputs: Vec<f64>,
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

impl ScanState {
    /// A scan at the nominal parameters, nothing run yet.
    pub fn new(nominal_params: ScanParams) -> ScanState {
        ScanState {
            params: nominal_params,
            nominal_params,
            selected: Knob::Param(ScanParam::Period),
            knobs: None,
            inputs: Vec::new(),
            generation: 0,
            running: false,
            current: None,
            previous: None,
            error: None,
            surrogate: None,
        }
    }

    /// The current point (parameters and the case's inputs).
    pub fn point(&self) -> ScanPoint {
        ScanPoint {
            params: self.params,
            inputs: self.inputs.clone(),
        }
    }

    /// Whether `r` is the run of the current point.
    pub fn is_current(&self, r: &ScanResult) -> bool {
        r.params == self.params && r.inputs == self.inputs
    }

    /// Every dimension, in the order of ←→: T, Qmean, Qmax, the stiffness, the case's inputs.
    pub fn all_knobs(&self) -> Vec<Knob> {
        let n = self.knobs.as_ref().map_or(0, |k| k.knobs.len());
        ScanParam::ALL
            .into_iter()
            .map(Knob::Param)
            .chain((0..n).map(Knob::Input))
            .collect()
    }

    /// The visible case's inputs become the scan's (at their nominal values); a scan with
    /// inputs of the case before away from nominal runs again.
    pub fn set_knobs(&mut self, knobs: Option<Arc<CaseKnobs>>) -> Vec<Effect> {
        if self.knobs == knobs {
            return Vec::new();
        }
        let moved = self
            .knobs
            .as_ref()
            .is_some_and(|k| k.nominal() != self.inputs);
        self.inputs = knobs.as_ref().map_or_else(Vec::new, |k| k.nominal());
        self.knobs = knobs;
        if matches!(self.selected, Knob::Input(_)) {
            self.selected = Knob::Param(ScanParam::Period);
        }
        if moved {
            self.rescan()
        } else {
            Vec::new()
        }
    }

    /// Takes the result of job `generation`; returns it again when it is the nominal run
    /// (generation 0 at the nominal parameters), which every waveform pane shows.
    pub fn result(
        &mut self,
        generation: u64,
        result: Result<Box<ScanResult>, String>,
    ) -> Option<Box<ScanResult>> {
        let nominal = match &result {
            Ok(r) if generation == 0 && r.params == self.nominal_params => Some(r.clone()),
            _ => None,
        };
        if generation != self.generation {
            return nominal; // superseded
        }
        self.running = false;
        match result {
            Ok(r) => {
                self.error = None;
                if let Some(cur) = self.current.take() {
                    self.previous = Some(cur);
                }
                self.current = Some(r);
            }
            Err(e) => self.error = Some(e),
        }
        nominal
    }

    /// Applies a scan key; `selected` is the artery the panes show (the target of `g`).
    pub fn act(&mut self, k: ScanKey, selected: Option<usize>) -> Vec<Effect> {
        let all = self.all_knobs();
        let pos = all.iter().position(|p| *p == self.selected).unwrap_or(0);
        match k {
            ScanKey::PrevParam => self.selected = all[(pos + all.len() - 1) % all.len()],
            ScanKey::NextParam => self.selected = all[(pos + 1) % all.len()],
            ScanKey::NudgeUp => return self.nudge(1),
            ScanKey::NudgeDown => return self.nudge(-1),
            ScanKey::Target => {
                self.params.target = match self.params.target {
                    StiffnessTarget::Aorta => match selected {
                        Some(v) => StiffnessTarget::Artery(v),
                        None => StiffnessTarget::Aorta,
                    },
                    StiffnessTarget::Artery(_) => StiffnessTarget::Aorta,
                };
                if self.params.stiffness != 1.0 {
                    return self.rescan();
                }
            }
            ScanKey::Reset => {
                self.params = self.nominal_params;
                self.inputs = self.knobs.as_ref().map_or_else(Vec::new, |k| k.nominal());
                return self.rescan();
            }
        }
        Vec::new()
    }

    fn nudge(&mut self, steps: i32) -> Vec<Effect> {
        let before = self.point();
        let mut p = before.clone();
        p.nudge(self.knobs.as_deref(), self.selected, steps);
        if p == before {
            return Vec::new();
        }
        self.params = p.params;
        self.inputs = p.inputs;
        self.rescan()
    }

    fn rescan(&mut self) -> Vec<Effect> {
        self.generation += 1;
        self.running = true;
        vec![self.start()]
    }

    /// The effect that runs the current parameters as the current generation.
    pub fn start(&self) -> Effect {
        Effect::StartScan {
            generation: self.generation,
            params: self.params,
            inputs: self.inputs.clone(),
            knobs: self.knobs.clone(),
        }
    }
}

/// The surrogate's answer for one scan state.
#[derive(Clone, Debug, PartialEq)]
pub struct SurrogateAnswer {
    /// The scan's inputs it answers.
    pub params: ScanParams,
    pub inputs: Vec<f64>,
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
