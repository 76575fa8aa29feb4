//! Quick parameter scans of the deterministic model: the interactive scan mode (one cancellable
//! background job, superseded by the next key press) and the `pulsescope scan` sweep (a grid of
//! one or two parameters on the rayon pool).
//!
//! Parameters: the Stevens inflow's period T, mean flow Qmean and peak flow Qmax (SPEC §2), and
//! a stiffness factor f that multiplies beta (so c0 by sqrt f) of one artery or of every aortic
//! segment.

use super::data::Waveforms;
use crate::analysis::qoi::{network_quantities, ArteryQuantities};
use crate::inflow::{Inflow, Stevens};
use crate::network::Stiffness;
use crate::preset::Scenario;
use crate::solver::{simulate::simulate_with, SolverError};
use crate::units::{m3s_to_mls, mls_to_m3s};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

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
    Period,
    QMean,
    QMax,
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

    pub fn parse(name: &str) -> Option<ScanParam> {
        ScanParam::ALL.into_iter().find(|p| p.cli_name() == name)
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
        let v = ((v / s).round() * s).clamp(lo, hi);
        self.set(p, v);
    }

    /// The scenario with these values applied: a new Stevens inflow and the stiffness factor.
    pub fn apply(&self, base: &Scenario) -> Result<Scenario, String> {
        let mut sc = base.clone();
        let n = match &base.inflow {
            Inflow::Stevens(s) => s.n,
            _ => {
                return Err(format!(
                    "preset `{}` has no Stevens inflow to scan",
                    base.name
                ))
            }
        };
        let st = Stevens::new(
            self.period_s,
            mls_to_m3s(self.q_mean_ml_s),
            mls_to_m3s(self.q_max_ml_s),
            n,
        )
        .map_err(|e| format!("T, Qmean, Qmax: {e}"))?;
        sc.inflow = Inflow::Stevens(st);
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(format!(
                "stiffness factor {}: must be a positive number",
                self.stiffness
            ));
        }
        if self.stiffness != 1.0 {
            let vessels = target_vessels(&sc, self.target)?;
            for v in vessels {
                scale_stiffness(&mut sc.network.vessels[v].stiffness, self.stiffness);
            }
        }
        Ok(sc)
    }
}

/// The vessels a stiffness target names.
pub fn target_vessels(sc: &Scenario, t: StiffnessTarget) -> Result<Vec<usize>, String> {
    let net = &sc.network;
    match t {
        StiffnessTarget::Artery(v) if v < net.vessels.len() => Ok(vec![v]),
        StiffnessTarget::Artery(v) => Err(format!("no artery at index {v}")),
        StiffnessTarget::Aorta => {
            let g = aorta_group(sc)
                .ok_or_else(|| format!("preset `{}` has no group named `aorta`", sc.name))?;
            Ok((0..net.vessels.len())
                .filter(|&i| net.vessels[i].group == g)
                .collect())
        }
    }
}

/// Index of the group named "aorta" (case-insensitive).
pub fn aorta_group(sc: &Scenario) -> Option<usize> {
    sc.network
        .groups
        .iter()
        .position(|g| g.name.eq_ignore_ascii_case("aorta"))
}

/// Multiplies beta by `f` everywhere along a vessel.
pub fn scale_stiffness(s: &mut Stiffness, f: f64) {
    match s {
        Stiffness::Uniform(b) => *b *= f,
        Stiffness::Table { beta, .. } => beta.iter_mut().for_each(|b| *b *= f),
        Stiffness::Logistic { beta0, .. } => *beta0 *= f,
    }
}

/// One deterministic run of a scan.
#[derive(Clone, Debug, PartialEq)]
pub struct ScanResult {
    pub params: ScanParams,
    pub quantities: Vec<ArteryQuantities>,
    /// Every artery's last-cycle midpoint waveforms.
    pub waveforms: Vec<Waveforms>,
    pub cycles: usize,
    pub converged: bool,
    pub elapsed: Duration,
}

impl ScanResult {
    /// `[PP, AD, RM]` of artery `v`.
    pub fn values(&self, v: usize) -> Option<[f64; 3]> {
        self.quantities
            .get(v)
            .map(|q| [q.midpoint.pp, q.midpoint.ad, q.midpoint.rm])
    }
}

/// Runs the model for `params`; `cancelled` is polled by the solver.
pub fn run_point(
    base: &Scenario,
    params: &ScanParams,
    cancelled: &dyn Fn() -> bool,
) -> Result<ScanResult, ScanFailure> {
    let start = Instant::now();
    let sc = params.apply(base).map_err(ScanFailure::Invalid)?;
    let sim =
        simulate_with(&sc.network, &sc.inflow, &sc.solver, cancelled).map_err(|e| match e {
            SolverError::Cancelled => ScanFailure::Cancelled,
            e => ScanFailure::Solver(e.to_string()),
        })?;
    let quantities = network_quantities(&sim, &sc.network);
    let waveforms = sim
        .midpoints
        .iter()
        .map(|s| Waveforms {
            p: s.p.clone(),
            q: s.q(),
            a: s.a.clone(),
        })
        .collect();
    Ok(ScanResult {
        params: *params,
        quantities,
        waveforms,
        cycles: sim.cycles,
        converged: sim.converged,
        elapsed: start.elapsed(),
    })
}

/// Why a scan point has no result.
#[derive(Clone, Debug, PartialEq)]
pub enum ScanFailure {
    /// A newer request superseded it.
    Cancelled,
    /// The parameters are not a valid model (e.g. no Stevens phase reaches that Qmax/Qmean).
    Invalid(String),
    /// The solver failed.
    Solver(String),
}

impl std::fmt::Display for ScanFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScanFailure::Cancelled => f.write_str("cancelled"),
            ScanFailure::Invalid(m) | ScanFailure::Solver(m) => f.write_str(m),
        }
    }
}

/// The interactive scan's single job slot: starting a job supersedes (cancels) the one before.
///
/// Each job gets a generation number; a job is cancelled as soon as the slot's generation moves
/// on, and its result is tagged with its generation so a late result is recognised as stale.
pub struct ScanJobs {
    generation: Arc<AtomicU64>,
}

impl Default for ScanJobs {
    fn default() -> Self {
        ScanJobs {
            generation: Arc::new(AtomicU64::new(0)),
        }
    }
}

impl ScanJobs {
    /// Cancels whatever runs.
    pub fn cancel(&self) {
        self.generation.fetch_add(1, Ordering::SeqCst);
    }

    /// Starts a job for `params` as generation `gen` (which must be larger than any before) on
    /// its own thread (not the study pool: a scan must not queue behind study runs), and calls
    /// `done` with the result unless it was superseded.
    pub fn start<F>(&self, gen: u64, base: Arc<Scenario>, params: ScanParams, done: F)
    where
        F: FnOnce(u64, Result<ScanResult, String>) + Send + 'static,
    {
        self.generation.store(gen, Ordering::SeqCst);
        let current = Arc::clone(&self.generation);
        let spawned = std::thread::Builder::new()
            .name("scan".into())
            .spawn(move || {
                let cancelled = || current.load(Ordering::Relaxed) != gen;
                match run_point(&base, &params, &cancelled) {
                    Err(ScanFailure::Cancelled) => {}
                    _ if cancelled() => {}
                    Ok(r) => done(gen, Ok(r)),
                    Err(e) => done(gen, Err(e.to_string())),
                }
            });
        // Without a thread there is no result: the scan pane keeps showing "running" and the
        // next key press tries again (printing would garble the screen).
        drop(spawned);
    }
}
