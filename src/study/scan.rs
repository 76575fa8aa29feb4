//! Parameter scans of the deterministic model: the scan's parameters and their ranges, applying
//! them to a scenario, one run ([`run_scan_point`]) and the one- and two-parameter sweep grid
//! ([`sweep_grid`], [`run_sweep`]). The workbench's interactive scan and `pulsescope scan` are
//! two front ends of this module.
//!
//! Parameters: the Stevens inflow's period T [s], mean flow Qmean and peak flow Qmax [ml/s]
//! (SPEC §2; Stevens et al. 2003), and a stiffness factor f [1] that multiplies the wall
//! parameter beta [Pa/m] of one artery or of every aortic segment, so that the linear wave
//! speed c0 = sqrt(beta sqrt(A0) / (2 rho)) is multiplied by sqrt(f) (Sherwin et al. 2003).
//!
//! Each parameter kind is applied to the scenario by one function ([`apply_inflow`],
//! [`apply_stiffness`]), so that the scenario-editing methods of the model types can take their
//! place one by one.
//!
//! A scan can also nudge the inputs of a case ([`CaseKnobs`]): every input that is not one of
//! T, Qmean, Qmax (those are the parameters above), in the case's unit. An input's nominal
//! value is the network's own (1 for a factor, 0 for a KL variable or a time shift, the
//! network's c0, compliance, venous pressure, viscosity or density otherwise); an input at its
//! nominal value changes nothing, one away from it is written into the scenario as a study's
//! point would write it ([`crate::study::sample::scenario_at`], after T, Qmean, Qmax and the
//! stiffness factor). A KL variable away from 0 applies the case's field (the others at 0).
//!
//! Values are kept as written: a nudge lands on a multiple of its step and is then rounded to
//! 12 significant digits ([`tidy`]), so that 1 + 2 x 0.1 is 1.2 and prints as `1.2`, not
//! `1.2000000000000002`.

use crate::analysis::physiology::{physiology, Physiology};
use crate::analysis::qoi::{network_quantities, ArteryQuantities};
use crate::inflow::{Inflow, InflowError};
use crate::preset::{EditError, Scenario, StevensEdit};
use crate::solver::{simulate::simulate_from, PeriodicState, SolverError};
use crate::study::case::{Case, Parameter, Setting};
use crate::study::Qoi;
use crate::units::{m3s_to_mls, mls_to_m3s, pa_to_mmhg, PA_PER_MMHG};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Most points one sweep grid may have.
pub const MAX_POINTS: usize = 10_000;

/// Which arteries the stiffness factor applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StiffnessTarget {
    /// Every vessel of the network's aorta group.
    Aorta,
    /// One vessel (index in the network).
    Artery(usize),
}

/// A scannable parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScanParam {
    /// Period T of the Stevens inflow [s].
    Period,
    /// Mean flow Qmean of the Stevens inflow [ml/s].
    QMean,
    /// Peak flow Qmax of the Stevens inflow [ml/s].
    QMax,
    /// Factor on beta of the stiffness target [1].
    Stiffness,
}

impl ScanParam {
    pub const ALL: [ScanParam; 4] = [
        ScanParam::Period,
        ScanParam::QMean,
        ScanParam::QMax,
        ScanParam::Stiffness,
    ];

    /// The command-line name (`--param NAME=...`).
    pub fn cli_name(self) -> &'static str {
        match self {
            ScanParam::Period => "period-s",
            ScanParam::QMean => "q-mean-ml-s",
            ScanParam::QMax => "q-max-ml-s",
            ScanParam::Stiffness => "stiffness",
        }
    }

    /// The short label on screen.
    pub fn label(self) -> &'static str {
        match self {
            ScanParam::Period => "T",
            ScanParam::QMean => "Qmean",
            ScanParam::QMax => "Qmax",
            ScanParam::Stiffness => "stiff",
        }
    }

    /// The parameter of a [`ScanParam::cli_name`].
    pub fn parse(name: &str) -> Option<ScanParam> {
        ScanParam::ALL.into_iter().find(|p| p.cli_name() == name)
    }

    /// Every command-line name, comma-separated (for messages).
    pub fn names() -> String {
        ScanParam::ALL
            .iter()
            .map(|p| p.cli_name())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// One key press changes the parameter by this much (display units: s, ml/s, factor).
    pub fn step(self) -> f64 {
        match self {
            ScanParam::Period => 0.02,
            ScanParam::QMean => 5.0,
            ScanParam::QMax => 25.0,
            ScanParam::Stiffness => 0.1,
        }
    }

    /// The values a key press may reach (display units).
    pub fn range(self) -> (f64, f64) {
        match self {
            ScanParam::Period => (0.3, 2.0),
            ScanParam::QMean => (20.0, 300.0),
            ScanParam::QMax => (100.0, 2000.0),
            ScanParam::Stiffness => (0.2, 5.0),
        }
    }
}

/// Why scan parameters are not a valid model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScanError {
    #[error("preset `{preset}` has no Stevens inflow to scan")]
    NoStevensInflow { preset: String },
    #[error("T, Qmean, Qmax: {0}")]
    Inflow(#[source] InflowError),
    #[error("stiffness factor {value}: must be a positive number")]
    StiffnessFactor { value: f64 },
    #[error("no artery at index {index}")]
    NoArtery { index: usize },
    #[error("preset `{preset}` has no group named `aorta`")]
    NoAortaGroup { preset: String },
    #[error("preset `{preset}`: {reason}")]
    Edit { preset: String, reason: String },
    #[error("{count} sweeps: a scan sweeps one parameter or a grid of two")]
    TooManySweeps { count: usize },
    #[error("{param} swept twice: a grid needs two different parameters")]
    SameParameter { param: &'static str },
    #[error("the grid has {points} points; at most {MAX_POINTS}")]
    TooManyPoints { points: usize },
    #[error(transparent)]
    Size(crate::preset::SettingError),
    #[error("{name} = {value}: {message}")]
    Input {
        name: String,
        value: f64,
        message: String,
    },
    #[error("{0} is not an input of the case")]
    NoInput(String),
}

/// The values of the scan parameters (display units: s, ml/s, ml/s, factor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScanParams {
    pub period_s: f64,
    pub q_mean_ml_s: f64,
    pub q_max_ml_s: f64,
    pub stiffness: f64,
    pub target: StiffnessTarget,
}

impl ScanParams {
    /// The scenario's own values (factor 1 on the aorta).
    pub fn nominal(sc: &Scenario) -> ScanParams {
        let (period_s, q_mean_ml_s, q_max_ml_s) = match &sc.inflow {
            Inflow::Stevens(s) => (s.period_s, m3s_to_mls(s.q_mean), m3s_to_mls(s.q_max)),
            other => (other.period(), m3s_to_mls(other.mean()), f64::NAN),
        };
        ScanParams {
            period_s,
            q_mean_ml_s,
            q_max_ml_s,
            stiffness: 1.0,
            target: StiffnessTarget::Aorta,
        }
    }

    /// The network55 preset's values (T 0.86 s, Qmean 100 ml/s, Qmax 650 ml/s), for
    /// fixtures that do not load a preset.
    pub fn default_for_tests() -> ScanParams {
        ScanParams {
            period_s: 0.86,
            q_mean_ml_s: 100.0,
            q_max_ml_s: 650.0,
            stiffness: 1.0,
            target: StiffnessTarget::Aorta,
        }
    }

    pub fn get(&self, p: ScanParam) -> f64 {
        match p {
            ScanParam::Period => self.period_s,
            ScanParam::QMean => self.q_mean_ml_s,
            ScanParam::QMax => self.q_max_ml_s,
            ScanParam::Stiffness => self.stiffness,
        }
    }

    pub fn set(&mut self, p: ScanParam, v: f64) {
        match p {
            ScanParam::Period => self.period_s = v,
            ScanParam::QMean => self.q_mean_ml_s = v,
            ScanParam::QMax => self.q_max_ml_s = v,
            ScanParam::Stiffness => self.stiffness = v,
        }
    }

    /// Nudges a parameter by `steps` key steps, within its range; rounds to the step so repeated
    /// presses do not accumulate floating-point noise.
    pub fn nudge(&mut self, p: ScanParam, steps: i32) {
        let (lo, hi) = p.range();
        let s = p.step();
        let v = self.get(p) + s * steps as f64;
        let v = tidy((v / s).round() * s).clamp(lo, hi);
        self.set(p, v);
    }

    /// The scenario with these values applied: a new Stevens inflow and the stiffness factor.
    pub fn apply(&self, base: &Scenario) -> Result<Scenario, ScanError> {
        let mut sc = base.clone();
        apply_inflow(&mut sc, self.period_s, self.q_mean_ml_s, self.q_max_ml_s)?;
        apply_stiffness(&mut sc, self.target, self.stiffness)?;
        sc.check_size().map_err(ScanError::Size)?;
        Ok(sc)
    }

    /// `NAME=value` of the swept parameters, space-separated (for messages).
    pub fn describe(&self, swept: &[ScanParam]) -> String {
        swept
            .iter()
            .map(|p| format!("{}={}", p.cli_name(), self.get(*p)))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// `x` rounded to 12 significant digits: the decimal a sum of decimal steps means (`1 + 2 x
/// 0.1` is `1.2`), which then prints as written (Rust prints the shortest text that reads back
/// as the same number).
pub fn tidy(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// A step for key presses: about a quarter of `spread`, rounded down to 1, 2 or 5 times a
/// power of ten.
fn nice_step(spread: f64) -> f64 {
    if !(spread.is_finite() && spread > 0.0) {
        return 0.1;
    }
    let raw = spread / 4.0;
    let p = 10f64.powf(raw.log10().floor());
    let m = tidy(raw / p);
    let k = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    tidy(k * p)
}

/// One scannable input of a case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseKnob {
    /// Its index among the case's inputs.
    pub input: usize,
    pub name: String,
    pub unit: String,
    /// The network's own value: at it, the input changes nothing.
    pub nominal: f64,
    /// One key press changes it by this much.
    pub step: f64,
    /// The values a key press may reach: the study's range, widened to hold the nominal value.
    pub range: (f64, f64),
}

/// The inputs of a case a scan can nudge besides T, Qmean, Qmax and the stiffness factor
/// (every other input, in the case's order), with the case that writes them.
#[derive(Clone, Debug)]
pub struct CaseKnobs {
    pub case: Arc<Case>,
    pub knobs: Vec<CaseKnob>,
}

impl PartialEq for CaseKnobs {
    /// The same knobs of the same case (by name and text hash; the case has no equality).
    fn eq(&self, other: &Self) -> bool {
        self.case.name == other.case.name
            && self.case.hash == other.case.hash
            && self.knobs == other.knobs
    }
}

/// The network's own value of what `p` sets (see the module docs); `None` for T, Qmean, Qmax.
fn network_value(sc: &Scenario, p: &Parameter) -> Option<f64> {
    let net = &sc.network;
    Some(match p {
        Parameter::Period | Parameter::QMean | Parameter::QMax => return None,
        Parameter::C0 { vessel, .. } => {
            let v = net.vessels.get(*vessel)?;
            v.c0_at(0.5 * v.length_m, net.blood.rho)
        }
        Parameter::KlMode { .. } => 0.0,
        Parameter::Setting(s) => match s {
            Setting::Vessel { .. } | Setting::Outlet { .. } | Setting::InflowScale => 1.0,
            Setting::InflowShift => 0.0,
            Setting::PeripheralCompliance => net.peripheral_compliance() * PA_PER_MMHG * 1e6,
            Setting::VenousPressure => net
                .outlets
                .iter()
                .find_map(|(_, o)| o.venous_pressure())
                .map_or(0.0, pa_to_mmhg),
            Setting::BloodViscosity => 1e3 * net.blood.mu,
            Setting::BloodDensity => net.blood.rho,
        },
    })
}

impl CaseKnobs {
    /// The knobs of `case` on its own scenario.
    pub fn of_case(case: Arc<Case>) -> CaseKnobs {
        let knobs = case
            .inputs
            .iter()
            .enumerate()
            .filter_map(|(k, i)| {
                let nominal = tidy(network_value(&case.scenario, &i.parameter)?);
                let (lo, hi) = i.distribution.support();
                Some(CaseKnob {
                    input: k,
                    name: i.name.clone(),
                    unit: i.parameter.unit().to_string(),
                    nominal,
                    step: nice_step(i.distribution.std()),
                    range: (lo.min(nominal), hi.max(nominal)),
                })
            })
            .collect();
        CaseKnobs { case, knobs }
    }

    /// The knob called `name` (the case's input name, case-insensitive).
    pub fn find(&self, name: &str) -> Option<usize> {
        self.knobs
            .iter()
            .position(|k| k.name.eq_ignore_ascii_case(name))
    }

    /// Every knob at its nominal value.
    pub fn nominal(&self) -> Vec<f64> {
        self.knobs.iter().map(|k| k.nominal).collect()
    }

    /// The scenario `sc` (T, Qmean, Qmax and the stiffness already in it) with the knobs'
    /// `values` that differ from their nominal ones written in, as a study's point writes them.
    pub fn apply(&self, sc: Scenario, values: &[f64]) -> Result<Scenario, ScanError> {
        let moved: Vec<(&CaseKnob, f64)> = self
            .knobs
            .iter()
            .zip(values)
            .filter(|(k, v)| **v != k.nominal)
            .map(|(k, v)| (k, *v))
            .collect();
        if moved.is_empty() {
            return Ok(sc);
        }
        let mut case = (*self.case).clone();
        case.scenario = sc;
        case.inputs = moved
            .iter()
            .map(|(k, _)| self.case.inputs[k.input].clone())
            .collect();
        let kl = case
            .inputs
            .iter()
            .any(|i| matches!(i.parameter, Parameter::KlMode { .. }));
        if !kl {
            case.field = None;
        }
        let x: Vec<f64> = moved.iter().map(|(_, v)| *v).collect();
        crate::study::sample::scenario_at(&case, &x).map_err(|e| {
            let names: Vec<String> = moved
                .iter()
                .map(|(k, v)| format!("{}={v}", k.name))
                .collect();
            ScanError::Input {
                name: names.join(" "),
                value: x[0],
                message: e.to_string(),
            }
        })
    }
}

/// What one scan dimension sets: one of the four parameters or a case's input (by knob).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Knob {
    Param(ScanParam),
    Input(usize),
}

/// One point of a scan: the four parameters and the values of the case's knobs (empty
/// without a case).
#[derive(Clone, Debug, PartialEq)]
pub struct ScanPoint {
    pub params: ScanParams,
    pub inputs: Vec<f64>,
}

impl ScanPoint {
    /// The point of `params` alone (no case inputs).
    pub fn of(params: ScanParams) -> ScanPoint {
        ScanPoint {
            params,
            inputs: Vec::new(),
        }
    }

    pub fn get(&self, k: Knob) -> f64 {
        match k {
            Knob::Param(p) => self.params.get(p),
            Knob::Input(i) => self.inputs.get(i).copied().unwrap_or(f64::NAN),
        }
    }

    pub fn set(&mut self, k: Knob, v: f64) {
        match k {
            Knob::Param(p) => self.params.set(p, v),
            Knob::Input(i) => {
                if let Some(x) = self.inputs.get_mut(i) {
                    *x = v;
                }
            }
        }
    }

    /// Nudges `k` by `steps` key steps within its range, on multiples of its step ([`tidy`]).
    pub fn nudge(&mut self, knobs: Option<&CaseKnobs>, k: Knob, steps: i32) {
        match k {
            Knob::Param(p) => self.params.nudge(p, steps),
            Knob::Input(i) => {
                let Some(kn) = knobs.and_then(|c| c.knobs.get(i)) else {
                    return;
                };
                let s = kn.step;
                let v = self.get(k) + s * steps as f64;
                let v = tidy((v / s).round() * s).clamp(kn.range.0, kn.range.1);
                self.set(k, v);
            }
        }
    }

    /// The scenario of this point: the parameters on `base`, then the case's knobs.
    pub fn apply(&self, base: &Scenario, knobs: Option<&CaseKnobs>) -> Result<Scenario, ScanError> {
        let mut sc = base.clone();
        apply_inflow(
            &mut sc,
            self.params.period_s,
            self.params.q_mean_ml_s,
            self.params.q_max_ml_s,
        )?;
        apply_stiffness(&mut sc, self.params.target, self.params.stiffness)?;
        let sc = match knobs {
            Some(k) => k.apply(sc, &self.inputs)?,
            None => sc,
        };
        sc.check_size().map_err(ScanError::Size)?;
        Ok(sc)
    }

    /// `NAME=value` of the swept dimensions, space-separated (for messages).
    pub fn describe(&self, knobs: Option<&CaseKnobs>, swept: &[Knob]) -> String {
        swept
            .iter()
            .map(|k| format!("{}={}", knob_name(knobs, *k), self.get(*k)))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The name of a dimension: the parameter's command-line name or the case input's name.
pub fn knob_name(knobs: Option<&CaseKnobs>, k: Knob) -> String {
    match k {
        Knob::Param(p) => p.cli_name().to_string(),
        Knob::Input(i) => knobs
            .and_then(|c| c.knobs.get(i))
            .map_or_else(|| format!("input {i}"), |k| k.name.clone()),
    }
}

/// Replaces the scenario's Stevens inflow by the one of period `period_s` [s], mean flow
/// `q_mean_ml_s` and peak flow `q_max_ml_s` [ml/s], with the same number of harmonics.
pub fn apply_inflow(
    sc: &mut Scenario,
    period_s: f64,
    q_mean_ml_s: f64,
    q_max_ml_s: f64,
) -> Result<(), ScanError> {
    sc.set_stevens(StevensEdit {
        period_s: Some(period_s),
        q_mean_m3_s: Some(mls_to_m3s(q_mean_ml_s)),
        q_max_m3_s: Some(mls_to_m3s(q_max_ml_s)),
    })
    .map_err(|e| scan_error(sc, e))
}

/// Multiplies beta of the vessels `target` names by `factor` (> 0; 1 leaves them as they are).
pub fn apply_stiffness(
    sc: &mut Scenario,
    target: StiffnessTarget,
    factor: f64,
) -> Result<(), ScanError> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(ScanError::StiffnessFactor { value: factor });
    }
    if factor != 1.0 {
        let vessels = target_vessels(sc, target)?;
        sc.scale_beta(&vessels, factor)
            .map_err(|e| scan_error(sc, e))?;
    }
    Ok(())
}

/// The vessels a stiffness target names.
pub fn target_vessels(sc: &Scenario, t: StiffnessTarget) -> Result<Vec<usize>, ScanError> {
    match t {
        StiffnessTarget::Artery(v) if v < sc.network.vessels.len() => Ok(vec![v]),
        StiffnessTarget::Artery(v) => Err(ScanError::NoArtery { index: v }),
        StiffnessTarget::Aorta => sc.group_vessels("aorta").map_err(|e| scan_error(sc, e)),
    }
}

/// The scan's wording of a refused scenario edit.
fn scan_error(sc: &Scenario, e: EditError) -> ScanError {
    match e {
        EditError::NotStevens { preset } => ScanError::NoStevensInflow { preset },
        EditError::Inflow(e) => ScanError::Inflow(e),
        EditError::NoGroup { preset, .. } => ScanError::NoAortaGroup { preset },
        EditError::Network(e) => ScanError::Edit {
            preset: sc.name.clone(),
            reason: e.to_string(),
        },
    }
}

/// Last-cycle waveforms of one artery at its midpoint, on a uniform phase grid: pressure [Pa],
/// flow [m^3/s], area [m^2].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MidpointWaveforms {
    pub p: Vec<f64>,
    pub q: Vec<f64>,
    pub a: Vec<f64>,
}

impl MidpointWaveforms {
    /// The three series in the order pressure, flow, area.
    pub fn series(&self) -> [&[f64]; 3] {
        [&self.p, &self.q, &self.a]
    }
}

/// One deterministic run of a scan.
#[derive(Clone, Debug, PartialEq)]
pub struct ScanResult {
    pub params: ScanParams,
    /// The values of the case's knobs of this run (empty without a case).
    pub inputs: Vec<f64>,
    pub quantities: Vec<ArteryQuantities>,
    /// Every artery's last-cycle midpoint waveforms.
    pub waveforms: Vec<MidpointWaveforms>,
    pub cycles: usize,
    pub converged: bool,
    pub elapsed: Duration,
    /// The network's operating summary at this run (`None` in test fixtures).
    pub physiology: Option<Physiology>,
}

impl ScanResult {
    /// Whether this run is of `point`.
    pub fn is_at(&self, point: &ScanPoint) -> bool {
        self.params == point.params && self.inputs == point.inputs
    }

    /// Quantity `q` of artery `v` (SI; `None` for an unknown artery, or AF without reference).
    pub fn value(&self, v: usize, q: Qoi) -> Option<f64> {
        q.value(self.quantities.get(v)?)
    }
}

/// Why a scan point has no result.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScanFailure {
    /// A newer request superseded it.
    #[error("cancelled")]
    Cancelled,
    /// The parameters are not a valid model (e.g. no Stevens phase reaches that Qmax/Qmean).
    #[error(transparent)]
    Invalid(#[from] ScanError),
    /// The solver failed.
    #[error(transparent)]
    Solver(SolverError),
}

/// Runs the model for `params` from a cold start; `cancelled` is polled by the solver.
pub fn run_scan_point(
    base: &Scenario,
    params: &ScanParams,
    cancelled: &dyn Fn() -> bool,
) -> Result<ScanResult, ScanFailure> {
    run_scan_point_from(base, params, None, cancelled).map(|(r, _)| r)
}

/// Runs the model for `params` from `start`, the end-of-cycle state of an earlier scan run
/// (the last finished one: a key press moves the parameters a step, so its periodic state is
/// close), or cold without one. A state of another discretisation (another mesh: element
/// count, offsets, orders) is not used: the run starts cold. The fingerprint holds no material
/// data, so a state of another network with the same mesh (`network55` and
/// `network55-paper-beta`) is used; it is only a start, and the run converges to its own
/// periodic state within the tolerance either way (so a scan's answer depends on the order of
/// the nudges only within that tolerance). Returns the result and this run's end-of-cycle
/// state, the start of the next run.
pub fn run_scan_point_from(
    base: &Scenario,
    params: &ScanParams,
    start: Option<&PeriodicState>,
    cancelled: &dyn Fn() -> bool,
) -> Result<(ScanResult, PeriodicState), ScanFailure> {
    run_point_from(base, None, &ScanPoint::of(*params), start, cancelled)
}

/// [`run_scan_point_from`] of a point with the knobs of a case.
pub fn run_point_from(
    base: &Scenario,
    knobs: Option<&CaseKnobs>,
    point: &ScanPoint,
    start: Option<&PeriodicState>,
    cancelled: &dyn Fn() -> bool,
) -> Result<(ScanResult, PeriodicState), ScanFailure> {
    let t0 = Instant::now();
    let sc = point.apply(base, knobs)?;
    let failure = |e| match e {
        SolverError::Cancelled => ScanFailure::Cancelled,
        e => ScanFailure::Solver(e),
    };
    let (net, inflow, cfg) = (&sc.network, &sc.inflow, &sc.solver);
    let sim = match simulate_from(net, inflow, cfg, start, cancelled) {
        Err(SolverError::StartState(_)) => simulate_from(net, inflow, cfg, None, cancelled),
        r => r,
    }
    .map_err(failure)?;
    let quantities = network_quantities(&sim, &sc.network);
    let waveforms = sim
        .midpoints
        .iter()
        .map(|s| MidpointWaveforms {
            p: s.p.clone(),
            q: s.q(),
            a: s.a.clone(),
        })
        .collect();
    let result = ScanResult {
        params: point.params,
        inputs: point.inputs.clone(),
        quantities,
        waveforms,
        cycles: sim.cycles,
        converged: sim.converged,
        elapsed: t0.elapsed(),
        physiology: Some(physiology(&sc.network, &sim)),
    };
    Ok((result, sim.end_state))
}

/// The values one dimension of a sweep takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    pub knob: Knob,
    pub values: Vec<f64>,
}

/// `n` equally spaced values from `lo` to `hi`, ends included (`lo` alone for `n` = 1), each
/// [`tidy`] (so `0.8:1.2:5` is 0.8, 0.9, 1, 1.1, 1.2 as written).
pub fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        vec![lo]
    } else {
        (0..n)
            .map(|i| tidy(lo + (hi - lo) * i as f64 / (n - 1) as f64))
            .collect()
    }
}

/// The grid of one sweep or two (the first dimension slowest) around `base`: at most two
/// different dimensions and [`MAX_POINTS`] points.
pub fn sweep_grid(base: &ScanPoint, sweeps: &[Sweep]) -> Result<Vec<ScanPoint>, ScanError> {
    if sweeps.len() > 2 {
        return Err(ScanError::TooManySweeps {
            count: sweeps.len(),
        });
    }
    if let [a, b] = sweeps {
        if a.knob == b.knob {
            return Err(ScanError::SameParameter {
                param: match a.knob {
                    Knob::Param(p) => p.cli_name(),
                    Knob::Input(_) => "an input",
                },
            });
        }
    }
    let points: usize = sweeps.iter().map(|s| s.values.len()).product();
    if points > MAX_POINTS {
        return Err(ScanError::TooManyPoints { points });
    }
    let mut grid: Vec<ScanPoint> = vec![base.clone()];
    for s in sweeps {
        grid = grid
            .iter()
            .flat_map(|pt| {
                s.values.iter().map(move |v| {
                    let mut q = pt.clone();
                    q.set(s.knob, *v);
                    q
                })
            })
            .collect();
    }
    Ok(grid)
}

/// Runs every point of a grid on the rayon pool, in the grid's order: the first point cold,
/// then every other one from the first one's end-of-cycle state (warm starts from one fixed
/// donor, so the results do not depend on the thread count or on which run finishes first;
/// if the first point fails, the others start cold).
pub fn run_sweep(
    base: &Scenario,
    knobs: Option<&CaseKnobs>,
    points: &[ScanPoint],
) -> Vec<Result<ScanResult, ScanFailure>> {
    let Some((first, rest)) = points.split_first() else {
        return Vec::new();
    };
    let head = run_point_from(base, knobs, first, None, &|| false);
    let donor = head.as_ref().ok().map(|(_, s)| s);
    let tail: Vec<_> = rest
        .par_iter()
        .map(|pt| run_point_from(base, knobs, pt, donor, &|| false).map(|(r, _)| r))
        .collect();
    std::iter::once(head.map(|(r, _)| r)).chain(tail).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nudges_and_ranges_keep_values_as_written() {
        // Reference: the decimals themselves (1 + 2 x 0.1 = 1.2, 0.86 + 0.02 = 0.88).
        let mut p = ScanParams::default_for_tests();
        p.nudge(ScanParam::Stiffness, 1);
        p.nudge(ScanParam::Stiffness, 1);
        assert_eq!(p.stiffness.to_string(), "1.2");
        p.nudge(ScanParam::Period, 1);
        assert_eq!(p.period_s.to_string(), "0.88");
        let v: Vec<String> = linspace(0.8, 1.2, 5).iter().map(f64::to_string).collect();
        assert_eq!(v, ["0.8", "0.9", "1", "1.1", "1.2"]);
        // Without the rounding, 12 x 0.1 is not 1.2: the test can fail.
        assert_ne!((12.0 * 0.1f64).to_string(), "1.2");
        assert_eq!(tidy(12.0 * 0.1), 1.2);
    }

    #[test]
    fn steps_are_one_two_or_five_times_a_power_of_ten() {
        // Reference: a quarter of the spread, rounded down by hand.
        assert_eq!(nice_step(0.2), 0.05);
        assert_eq!(nice_step(0.447), 0.1);
        assert_eq!(nice_step(0.0993), 0.02);
        assert_eq!(nice_step(1.0), 0.2);
        assert_eq!(nice_step(40.0), 10.0);
    }
}
