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

use super::case::{Case, Parameter};
use super::record::{QoiValues, SampleOutcome, SampleOutput, SampleRecord, Waveforms};
use crate::analysis::network_quantities;
use crate::analysis::Qoi;
use crate::inflow::{Inflow, Stevens};
use crate::network::{Network, Stiffness, VesselIdx};
use crate::preset::Scenario;
use crate::solver::simulate::{resample, simulate_with};
use std::time::Instant;

/// The scenario of one point: physical inputs `x` (the case's units).
pub fn scenario_at(case: &Case, x: &[f64]) -> Result<Scenario, String> {
    let mut sc = case.scenario.clone();
    let base = match &sc.inflow {
        Inflow::Stevens(s) => Some(s.clone()),
        _ => None,
    };
    let mut inflow = base.as_ref().map(|b| (b.period_s, b.q_mean, b.q_max));
    let mut kl_xi = vec![0.0; case.field.as_ref().map_or(0, |f| f.modes)];
    for (input, &v) in case.inputs.iter().zip(x) {
        match &input.parameter {
            Parameter::Period => {
                if let Some(f) = inflow.as_mut() {
                    f.0 = v;
                }
            }
            Parameter::QMean => {
                if let Some(f) = inflow.as_mut() {
                    f.1 = v * 1e-6;
                }
            }
            Parameter::QMax => {
                if let Some(f) = inflow.as_mut() {
                    f.2 = v * 1e-6;
                }
            }
            Parameter::C0 { vessel, id } => {
                if !(v > 0.0) {
                    return Err(format!("c0 of artery {id} = {v} m/s is not > 0"));
                }
                set_c0(&mut sc.network, *vessel, &|_| v);
            }
            Parameter::KlMode { mode } => kl_xi[*mode] = v,
        }
    }
    if let (Some((t, qm, qx)), Some(b)) = (inflow, base.as_ref()) {
        if (t, qm, qx) != (b.period_s, b.q_mean, b.q_max) {
            let s = Stevens::new(t, qm, qx, case.stevens_n).map_err(|e| e.to_string())?;
            sc.inflow = Inflow::Stevens(s);
        }
    }
    if let Some(f) = case.field.as_ref().filter(|f| f.applied) {
        let rho = sc.network.blood.rho;
        for (k, tab) in f.tables.iter().enumerate() {
            let mut beta = Vec::with_capacity(tab.x_m.len());
            let v = &sc.network.vessels[tab.vessel];
            for j in 0..tab.x_m.len() {
                let fl: f64 = (0..f.modes)
                    .map(|i| tab.scaled_modes[i][j] * kl_xi[i])
                    .sum();
                let c0 = tab.mu[j] + tab.sigma[j] * fl;
                if !(c0 > 0.0) {
                    return Err(format!(
                        "the c0 field is {c0:.4} m/s (not > 0) in artery {} at x = {:.3} m",
                        f.arteries[k], tab.x_m[j]
                    ));
                }
                beta.push(2.0 * rho * c0 * c0 / v.a0_at(tab.x_m[j]).sqrt());
            }
            sc.network.vessels[tab.vessel].stiffness = Stiffness::Table {
                x_m: tab.x_m.clone(),
                beta,
            };
        }
    }
    Ok(sc)
}

/// Sets a vessel's stiffness from a c0 profile `c0(x)` [m/s]: uniform beta for an untapered
/// vessel, else a 1 cm table.
fn set_c0(net: &mut Network, vessel: VesselIdx, c0: &dyn Fn(f64) -> f64) {
    let rho = net.blood.rho;
    let v = &mut net.vessels[vessel];
    if v.a0_in_m2 == v.a0_out_m2 {
        let c = c0(0.0);
        v.stiffness = Stiffness::Uniform(2.0 * rho * c * c / v.a0_in_m2.sqrt());
    } else {
        let n = ((v.length_m / 0.01).ceil() as usize).max(1);
        let x_m: Vec<f64> = (0..=n).map(|j| v.length_m * j as f64 / n as f64).collect();
        let beta = x_m
            .iter()
            .map(|&x| 2.0 * rho * c0(x).powi(2) / v.a0_at(x).sqrt())
            .collect();
        v.stiffness = Stiffness::Table { x_m, beta };
    }
}

/// Runs point `index` of `grid` (reference coordinates `xi`, first level `level`, `key`).
/// Returns `None` if cancelled (nothing is recorded then).
pub fn run_point(
    case: &Case,
    index: usize,
    key: String,
    level: usize,
    xi: &[f64],
    cancelled: &dyn Fn() -> bool,
) -> Option<SampleRecord> {
    let x: Vec<f64> = case
        .inputs
        .iter()
        .zip(xi)
        .map(|(i, &z)| i.distribution.to_physical(z))
        .collect();
    let outcome = match scenario_at(case, &x) {
        Err(reason) => SampleOutcome::Failed { reason },
        Ok(sc) => {
            let start = Instant::now();
            match simulate_with(&sc.network, &sc.inflow, &sc.solver, cancelled) {
                Err(crate::solver::SolverError::Cancelled) => return None,
                Err(e) => SampleOutcome::Failed {
                    reason: e.to_string(),
                },
                Ok(sim) => {
                    let elapsed_s = start.elapsed().as_secs_f64();
                    let aq = network_quantities(&sim, &sc.network);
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
                    SampleOutcome::Ok(SampleOutput {
                        cycles: sim.cycles,
                        converged: sim.converged,
                        periodic_error: sim.periodic_error,
                        elapsed_s,
                        quantities,
                        waveforms: w,
                    })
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
