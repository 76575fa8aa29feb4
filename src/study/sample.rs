//! From a grid point to a scenario, and from a run to a [`SampleRecord`].
//!
//! ```text
//! x_j   = a_j + (b_j - a_j) (xi_j + 1) / 2           physical value of input j (xi_j in [-1, 1])
//! inflow: Stevens(T, Qmean, Qmax, n)                 inputs not in the case keep the preset's
//! c0 of an artery: beta = 2 rho c0^2 / sqrt(A0)      (a table if A0 tapers)
//! field:  c0(s) = mu(s) + sigma(s) sum_i sqrt(lambda_i) r_i(s) xi_i,  xi_i = sqrt(3) x_i
//!         beta(x) = 2 rho c0(s0 + x)^2 / sqrt(A0(x)) at the table nodes of each artery
//! ```
//!
//! A point whose inputs give c0 <= 0 or no Stevens phase, or whose run fails, is a failed
//! sample with the reason; a run that hits the cycle cap is kept (flagged `converged: false`).

use super::case::{C0Field, Case, Parameter};
use super::record::{QoiValues, SampleOutcome, SampleOutput, SampleRecord, StoredState, Waveforms};
use crate::analysis::network_quantities;
use crate::analysis::Qoi;
use crate::inflow::{Inflow, InflowError};
use crate::preset::{EditError, Scenario, StevensEdit};
use crate::solver::simulate::{resample, simulate_from};
use crate::solver::{Simulation, SolverError};
use crate::units::mls_to_m3s;
use std::time::Instant;

/// Why a grid point has no valid scenario (a failed sample; its message is the record's
/// reason).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SampleError {
    /// The point's (T, Qmean, Qmax) give no Stevens inflow.
    #[error("{0}")]
    Inflow(#[source] InflowError),
    /// A scenario edit was refused (e.g. c0 <= 0 for an artery).
    #[error("{0}")]
    Edit(#[source] EditError),
    #[error("the c0 field is {c0:.4} m/s (not > 0) in artery {artery} at x = {x_m:.3} m")]
    FieldNonPositive { c0: f64, artery: u32, x_m: f64 },
}

impl From<EditError> for SampleError {
    fn from(e: EditError) -> Self {
        match e {
            EditError::Inflow(e) => SampleError::Inflow(e),
            e => SampleError::Edit(e),
        }
    }
}

/// The scenario of one point: physical inputs `x` (the case's units).
pub fn scenario_at(case: &Case, x: &[f64]) -> Result<Scenario, SampleError> {
    let mut sc = case.scenario.clone();
    let mut inflow = StevensEdit::default();
    let mut kl_xi = vec![0.0; case.field.as_ref().map_or(0, |f| f.modes)];
    for (input, &v) in case.inputs.iter().zip(x) {
        match &input.parameter {
            Parameter::Period => inflow.period_s = Some(v),
            Parameter::QMean => inflow.q_mean_m3_s = Some(mls_to_m3s(v)),
            Parameter::QMax => inflow.q_max_m3_s = Some(mls_to_m3s(v)),
            Parameter::C0 { vessel, .. } => sc.set_c0(*vessel, v)?,
            Parameter::KlMode { mode } => kl_xi[*mode] = v,
        }
    }
    // The loader admits inflow inputs only for Stevens inflows.
    if !inflow.is_empty() && matches!(sc.inflow, Inflow::Stevens(_)) {
        sc.set_stevens(inflow)?;
    }
    if let Some(f) = case.field.as_ref().filter(|f| f.applied) {
        apply_field(&mut sc, f, &kl_xi)?;
    }
    Ok(sc)
}

/// Writes the c0 field at `xi` into the arteries of its path.
fn apply_field(sc: &mut Scenario, f: &C0Field, xi: &[f64]) -> Result<(), SampleError> {
    let rho = sc.network.blood.rho;
    for (k, tab) in f.tables.iter().enumerate() {
        let mut c0s = Vec::with_capacity(tab.x_m.len());
        for j in 0..tab.x_m.len() {
            let fl: f64 = (0..f.modes).map(|i| tab.scaled_modes[i][j] * xi[i]).sum();
            let c0 = tab.mu[j] + tab.sigma[j] * fl;
            if !(c0 > 0.0) {
                return Err(SampleError::FieldNonPositive {
                    c0,
                    artery: f.arteries[k],
                    x_m: tab.x_m[j],
                });
            }
            c0s.push(c0);
        }
        sc.network.vessels[tab.vessel].set_c0_table(rho, tab.x_m.clone(), &c0s);
    }
    Ok(())
}

/// A warm start offered to [`run_point`]: the donor point's key and its stored state.
#[derive(Clone, Copy, Debug)]
pub struct Donor<'a> {
    pub key: &'a str,
    pub state: &'a StoredState,
}

/// Runs point `index` of `grid` (reference coordinates `xi`, first level `level`, `key`),
/// from `donor`'s state if one is given (a warm start), else cold. A donor state that cannot
/// be decoded or does not fit this run's discretisation is not used: the run starts cold and
/// the record says why (`warm_refused`). Returns `None` if cancelled (nothing is recorded
/// then).
pub fn run_point(
    case: &Case,
    index: usize,
    key: String,
    level: usize,
    xi: &[f64],
    donor: Option<Donor<'_>>,
    cancelled: &dyn Fn() -> bool,
) -> Option<SampleRecord> {
    let x: Vec<f64> = case
        .inputs
        .iter()
        .zip(xi)
        .map(|(i, &z)| i.distribution.to_physical(z))
        .collect();
    let outcome = match scenario_at(case, &x) {
        Err(e) => SampleOutcome::Failed {
            reason: e.to_string(),
        },
        Ok(sc) => {
            let start = Instant::now();
            match run_warm(&sc, donor, cancelled) {
                Err(SolverError::Cancelled) => return None,
                Err(e) => SampleOutcome::Failed {
                    reason: e.to_string(),
                },
                Ok((sim, warm_from, warm_refused)) => {
                    let elapsed_s = start.elapsed().as_secs_f64();
                    let mut out = output_of(case, &sc, &sim, elapsed_s);
                    out.warm_from = warm_from;
                    out.warm_refused = warm_refused;
                    SampleOutcome::Ok(out)
                }
            }
        }
    };
    Some(SampleRecord {
        index,
        key,
        level,
        xi: xi.to_vec(),
        inputs: x,
        outcome,
    })
}

/// The run of a scenario from `donor`'s state, or cold when there is none or it is refused;
/// with the donor's key if its state was used, and why it was refused if it was.
fn run_warm(
    sc: &Scenario,
    donor: Option<Donor<'_>>,
    cancelled: &dyn Fn() -> bool,
) -> Result<(Simulation, Option<String>, Option<String>), SolverError> {
    let cold = || simulate_from(&sc.network, &sc.inflow, &sc.solver, None, cancelled);
    let Some(d) = donor else {
        return Ok((cold()?, None, None));
    };
    let refused = |why: String| format!("donor {}: {why}; started cold", d.key);
    let state = match d.state.decode() {
        Ok(s) => s,
        Err(e) => return Ok((cold()?, None, Some(refused(e)))),
    };
    match simulate_from(&sc.network, &sc.inflow, &sc.solver, Some(&state), cancelled) {
        Ok(sim) => Ok((sim, Some(d.key.to_string()), None)),
        Err(SolverError::StartState(e)) => Ok((cold()?, None, Some(refused(e)))),
        Err(e) => Err(e),
    }
}

/// The record's output of a finished run: the case's quantities, the resampled midpoint
/// waveforms and the end-of-cycle state (no warm-start provenance yet).
fn output_of(case: &Case, sc: &Scenario, sim: &Simulation, elapsed_s: f64) -> SampleOutput {
    let aq = network_quantities(sim, &sc.network);
    let quantities = case
        .quantities
        .iter()
        .map(|&q| QoiValues {
            qoi: q,
            values: aq
                .iter()
                .map(|a| match q {
                    Qoi::PMean => a.midpoint.p_mean,
                    Qoi::Pp => a.midpoint.pp,
                    Qoi::Ad => a.midpoint.ad,
                    Qoi::Rm => a.midpoint.rm,
                    Qoi::Af => a.af_pp.unwrap_or(f64::NAN),
                })
                .collect(),
        })
        .collect();
    let n = case.waveform_samples;
    let period = sim.period_s;
    let mut w = Waveforms {
        samples_per_cycle: n,
        period_s: period,
        p: Vec::new(),
        q: Vec::new(),
        a: Vec::new(),
    };
    if n > 0 && !sim.t.is_empty() {
        for s in &sim.midpoints {
            let f = |v: &[f64]| resample(&sim.t, v, sim.t[0], period, n);
            w.p.extend(f(&s.p).into_iter().map(|v| v as f32));
            w.q.extend(f(&s.q()).into_iter().map(|v| v as f32));
            w.a.extend(f(&s.a).into_iter().map(|v| v as f32));
        }
    }
    SampleOutput {
        cycles: sim.cycles,
        converged: sim.converged,
        periodic_error: sim.periodic_error,
        elapsed_s,
        quantities,
        waveforms: w,
        state: Some(Box::new(StoredState::encode(&sim.end_state))),
        warm_from: None,
        warm_refused: None,
    }
}
