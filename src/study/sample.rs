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

use super::case::apply::{self, ApplyError, Stage};
use super::case::setting::LargestRun;
use super::case::{C0Field, Case, FieldQuantity, Parameter, Setting};
use super::record::{QoiValues, SampleOutcome, SampleOutput, SampleRecord, StoredState, Waveforms};
use crate::analysis::network_quantities;
use crate::analysis::qoi::run_values;
use crate::inflow::{Inflow, InflowError};
use crate::network::Stiffness;
use crate::preset::{EditError, Scenario, StevensEdit};
use crate::solver::dg::Discretization;
use crate::solver::init::{predict_state, WeightedState};
use crate::solver::simulate::{resample, simulate_from};
use crate::solver::{PeriodicState, Simulation, SolverError};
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
    /// The field's value (c0 [m/s] or beta [Pa/m], `quantity`) is not > 0 at a table node.
    #[error(
        "the {quantity} field is {c0:.4} {unit} (not > 0) in artery {artery} at x = {x_m:.3} m"
    )]
    FieldNonPositive {
        quantity: &'static str,
        unit: &'static str,
        c0: f64,
        artery: u32,
        x_m: f64,
    },
    /// A setting's value could not be written.
    #[error("{0}")]
    Setting(#[source] ApplyError),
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
///
/// The settings are applied in the stages of [`crate::study::case::apply`]: blood, geometry
/// and stiffness factors first, then the c0 inputs and the field, then the outlets, then the
/// inflow ((T, Qmean, Qmax), its scale, its shift).
pub fn scenario_at(case: &Case, x: &[f64]) -> Result<Scenario, SampleError> {
    let mut sc = case.scenario.clone();
    let mut settings: Vec<(&Setting, f64)> = Vec::new();
    for (input, &v) in case.inputs.iter().zip(x) {
        if let Parameter::Setting(s) = &input.parameter {
            settings.push((s, v));
        }
    }
    // A stable sort: settings of one stage keep the file's order.
    settings.sort_by_key(|(s, _)| s.stage());
    let apply = |sc: &mut Scenario, stages: &[Stage]| -> Result<(), SampleError> {
        for (s, v) in settings.iter().filter(|(s, _)| stages.contains(&s.stage())) {
            apply::apply(sc, s, *v).map_err(SampleError::Setting)?;
        }
        Ok(())
    };
    apply(&mut sc, &[Stage::Blood, Stage::Geometry, Stage::Stiffness])?;
    let mut inflow = StevensEdit::default();
    let mut kl_xi = vec![0.0; case.field.as_ref().map_or(0, |f| f.modes)];
    for (input, &v) in case.inputs.iter().zip(x) {
        match &input.parameter {
            Parameter::Period => inflow.period_s = Some(v),
            Parameter::QMean => inflow.q_mean_m3_s = Some(mls_to_m3s(v)),
            Parameter::QMax => inflow.q_max_m3_s = Some(mls_to_m3s(v)),
            Parameter::C0 { vessel, .. } => sc.set_c0(*vessel, v)?,
            Parameter::KlMode { mode } => kl_xi[*mode] = v,
            Parameter::Setting(_) => {}
        }
    }
    if let Some(f) = case.field.as_ref().filter(|f| f.applied) {
        apply_field(&mut sc, f, &kl_xi)?;
    }
    apply(&mut sc, &[Stage::Outlets])?;
    // The loader admits inflow inputs only for Stevens inflows.
    if !inflow.is_empty() && matches!(sc.inflow, Inflow::Stevens(_)) {
        sc.set_stevens(inflow)?;
    }
    apply(&mut sc, &[Stage::Inflow])?;
    Ok(sc)
}

/// Refuses a case whose largest run is larger than the solver is given
/// ([`crate::preset::budget`]): the run at the longest period and the largest wave speeds of
/// its inputs' ranges (the other inputs at their means). A point made larger still by a c0
/// field fails on its own, with the reason ([`run_point`]).
pub fn check_size(case: &Case) -> Result<(), crate::preset::PresetError> {
    let x: Vec<f64> = case
        .inputs
        .iter()
        .map(|i| {
            let (low, high) = i.distribution.support();
            let mid = 0.5 * (low + high);
            match &i.parameter {
                Parameter::Period | Parameter::C0 { .. } => high,
                Parameter::QMean | Parameter::QMax | Parameter::KlMode { .. } => mid,
                Parameter::Setting(s) => match s.largest_run() {
                    LargestRun::High => high,
                    LargestRun::Low => low,
                    LargestRun::Mean => mid,
                },
            }
        })
        .collect();
    let Ok(sc) = scenario_at(case, &x) else {
        return Ok(());
    };
    sc.check_size().map(|_| ()).map_err(|e| {
        let (field, value, allowed) = match e {
            crate::preset::SettingError::Invalid {
                field,
                value,
                allowed,
            } => (field, value, allowed),
            crate::preset::SettingError::Missing { field, expected } => {
                (field, String::new(), expected)
            }
        };
        crate::preset::PresetError::Invalid {
            origin: case.origin.clone(),
            field: format!("{field} (the case's largest run: its inputs at {x:?})"),
            value,
            allowed,
        }
    })
}

/// Writes the field at `xi` into the arteries of its path (c0 through beta = 2 rho c0^2 /
/// sqrt(A0), or beta itself).
fn apply_field(sc: &mut Scenario, f: &C0Field, xi: &[f64]) -> Result<(), SampleError> {
    let rho = sc.network.blood.rho;
    for (k, tab) in f.tables.iter().enumerate() {
        let mut c0s = Vec::with_capacity(tab.x_m.len());
        for j in 0..tab.x_m.len() {
            let fl: f64 = (0..f.modes).map(|i| tab.scaled_modes[i][j] * xi[i]).sum();
            let c0 = tab.mu[j] + tab.sigma[j] * fl;
            if !(c0 > 0.0) {
                return Err(SampleError::FieldNonPositive {
                    quantity: f.quantity.name(),
                    unit: f.quantity.unit(),
                    c0,
                    artery: f.arteries[k],
                    x_m: tab.x_m[j],
                });
            }
            c0s.push(c0);
        }
        let vessel = &mut sc.network.vessels[tab.vessel];
        match f.quantity {
            FieldQuantity::C0 => vessel.set_c0_table(rho, tab.x_m.clone(), &c0s),
            FieldQuantity::Beta => {
                vessel.stiffness = Stiffness::Table {
                    x_m: tab.x_m.clone(),
                    beta: c0s,
                }
            }
        }
    }
    Ok(())
}

/// A donor offered to [`run_point`]: the donor point's key, its reference coordinates (from
/// which its walls are rebuilt, see [`predict_state`]) and its stored state.
#[derive(Clone, Copy, Debug)]
pub struct Donor<'a> {
    pub key: &'a str,
    pub xi: &'a [f64],
    pub state: &'a StoredState,
}

/// A warm start offered to [`run_point`]: the donors, nearest first, and the weights of the
/// prediction from them (the sparse-grid interpolant, [`super::interpolant::smolyak_weights`],
/// or the linear [`prediction_weights`]; one per donor), or why there is none (then the run
/// starts from the nearest donor alone).
#[derive(Clone, Debug)]
pub struct WarmStart<'a> {
    pub donors: Vec<Donor<'a>>,
    pub weights: Result<Vec<f64>, String>,
}

/// Largest sum of |weights| of a linear prediction that is used (an affine combination with
/// weights of 1, 1, -1, the corner of a parallelogram, has 3); beyond that the prediction
/// extrapolates too far and the nearest donor is used instead.
const MAX_WEIGHT_SUM: f64 = 4.0;

/// Weights `w_j` of the first-order prediction `f(x) ~ sum_j w_j f(x_j)` of a function at `x`
/// from its values at the donor points `xs` (nearest first), exact for every affine `f`
/// whenever the donors span the directions in which they differ from `x`.
///
/// ```text
/// min_{c, g} sum_j om_j (f_j - c - g . (x_j - x))^2 + lambda |g|^2,   f(x) ~ c = sum_j w_j f_j
/// om_j = |x_0 - x|^2 / |x_j - x|^2   (the nearest donor weighs most)
/// ```
/// with a tiny ridge `lambda` (1e-12 of `sum om`) so that a direction the donors do not span
/// gets no slope rather than a singular system. Refused (with the reason) when there are
/// fewer than two donors, the weights are not finite, or `sum |w_j| > 4` (extrapolation).
pub fn prediction_weights(x: &[f64], xs: &[&[f64]]) -> Result<Vec<f64>, String> {
    let d2 = |p: &[f64]| -> f64 { p.iter().zip(x).map(|(a, b)| (a - b) * (a - b)).sum() };
    if xs.len() < 2 {
        return Err(format!(
            "{} donor(s), a linear prediction needs 2",
            xs.len()
        ));
    }
    let d0 = d2(xs[0]);
    if d0 == 0.0 {
        let mut w = vec![0.0; xs.len()];
        w[0] = 1.0;
        return Ok(w);
    }
    let n = x.len() + 1;
    let row = |p: &[f64]| -> Vec<f64> {
        std::iter::once(1.0)
            .chain(p.iter().zip(x).map(|(a, b)| a - b))
            .collect()
    };
    let om: Vec<f64> = xs.iter().map(|p| d0 / d2(p)).collect();
    let mut m = vec![vec![0.0; n]; n];
    for (p, &o) in xs.iter().zip(&om) {
        let a = row(p);
        for r in 0..n {
            for c in 0..n {
                m[r][c] += o * a[r] * a[c];
            }
        }
    }
    let lambda = 1e-12 * m[0][0];
    for (r, mr) in m.iter_mut().enumerate().skip(1) {
        mr[r] += lambda;
    }
    let mut e1 = vec![0.0; n];
    e1[0] = 1.0;
    let z = solve(m, e1).ok_or("singular least-squares system")?;
    let w: Vec<f64> = xs
        .iter()
        .zip(&om)
        .map(|(p, &o)| o * row(p).iter().zip(&z).map(|(a, b)| a * b).sum::<f64>())
        .collect();
    let sum_abs: f64 = w.iter().map(|v| v.abs()).sum();
    if !sum_abs.is_finite() || sum_abs > MAX_WEIGHT_SUM {
        return Err(format!(
            "weights sum |w| = {sum_abs:.3e} > {MAX_WEIGHT_SUM} (extrapolation)"
        ));
    }
    Ok(w)
}

/// Solves `m z = b` by Gaussian elimination with partial pivoting (`None` if singular).
fn solve(mut m: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))?;
        if m[p][k] == 0.0 || !m[p][k].is_finite() {
            return None;
        }
        m.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = m[i][k] / m[k][k];
            for j in k..n {
                m[i][j] -= f * m[k][j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut z = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| m[k][j] * z[j]).sum();
        z[k] = (b[k] - s) / m[k][k];
    }
    Some(z)
}

/// The predicted start state `sum_j w_j s_j` of every unknown, of the period and of the
/// windkessel pressure estimate (the warm start then moves it by the difference of its own
/// estimate and the predicted one); the donors' states must share one layout.
pub fn blend_states(states: &[PeriodicState], w: &[f64]) -> Result<PeriodicState, String> {
    let first = &states[0];
    if let Some(s) = states
        .iter()
        .find(|s| s.layout != first.layout || s.y.len() != first.y.len())
    {
        return Err(format!(
            "donor layouts differ ({:016x} with {} unknowns vs {:016x} with {})",
            s.layout,
            s.y.len(),
            first.layout,
            first.y.len()
        ));
    }
    let sum = |f: &dyn Fn(&PeriodicState) -> f64| -> f64 {
        states.iter().zip(w).map(|(s, &wj)| wj * f(s)).sum()
    };
    let y = (0..first.y.len()).map(|i| sum(&|s| s.y[i])).collect();
    Ok(PeriodicState {
        period_s: sum(&|s| s.period_s),
        p_estimate_pa: sum(&|s| s.p_estimate_pa),
        layout: first.layout,
        y,
    })
}

/// Runs point `index` of `grid` (reference coordinates `xi`, first level `level`, `key`),
/// warm from `warm`'s prediction if one is given, else cold. The run starts from the
/// prediction of the donors' states (the sparse-grid interpolant or the linear prediction)
/// when it has weights, the solver accepts it (positive areas, finite values) and the run
/// succeeds from it, else from the nearest donor alone (the record says why, `warm_refused`),
/// else cold when that state cannot be decoded, does not fit this run's discretisation or the
/// run fails from it (the record says why); only a cold run's failure fails the point. Returns `None` if cancelled (nothing is recorded
/// then).
pub fn run_point(
    case: &Case,
    index: usize,
    key: String,
    level: usize,
    xi: &[f64],
    warm: Option<&WarmStart<'_>>,
    cancelled: &dyn Fn() -> bool,
) -> Option<SampleRecord> {
    let x = case.physical(xi);
    // A point too large for the solver (a c0 field's extreme) fails with the reason.
    let sized = scenario_at(case, &x)
        .map_err(|e| e.to_string())
        .and_then(|sc| sc.check_size().map(|_| sc).map_err(|e| e.to_string()));
    let outcome = match sized {
        Err(reason) => SampleOutcome::Failed { reason },
        Ok(sc) => {
            let start = Instant::now();
            match run_warm(case, &sc, warm, cancelled) {
                Err(SolverError::Cancelled) => return None,
                Err(e) => SampleOutcome::Failed {
                    reason: e.to_string(),
                },
                Ok((sim, prov)) => {
                    let elapsed_s = start.elapsed().as_secs_f64();
                    let mut out = output_of(case, &sc, &sim, elapsed_s);
                    out.warm_from = prov.from;
                    out.warm_refused = prov.refused;
                    out.warm_weights = prov.weights;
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

/// Where a run's start came from: the nearest donor's key (`None`: cold), why the prediction
/// or the donor was not used, and the prediction's donors and weights if it was used.
#[derive(Default)]
struct Provenance {
    from: Option<String>,
    refused: Option<String>,
    weights: Vec<(String, f64)>,
}

/// The run of a scenario from `warm`'s prediction, else its nearest donor's state,
/// else cold (see [`run_point`]), with where its start came from.
fn run_warm(
    case: &Case,
    sc: &Scenario,
    warm: Option<&WarmStart<'_>>,
    cancelled: &dyn Fn() -> bool,
) -> Result<(Simulation, Provenance), SolverError> {
    let go = |s: Option<&PeriodicState>| {
        simulate_from(&sc.network, &sc.inflow, &sc.solver, s, cancelled)
    };
    let Some(d) = warm.and_then(|w| w.donors.first().map(|d0| (w, d0))) else {
        return Ok((go(None)?, Provenance::default()));
    };
    let (warm, d0) = d;
    let mut prov = Provenance::default();
    let refused = |why: String| format!("donor {}: {why}; started cold", d0.key);
    let nearest = match d0.state.decode() {
        Ok(s) => s,
        Err(e) => {
            prov.refused = Some(refused(e));
            return Ok((go(None)?, prov));
        }
    };
    match predicted(case, sc, warm, &nearest) {
        Ok((state, weights)) => match go(Some(&state)) {
            Ok(sim) => {
                prov.from = Some(d0.key.to_string());
                prov.weights = weights;
                return Ok((sim, prov));
            }
            Err(SolverError::Cancelled) => return Err(SolverError::Cancelled),
            // A refused start or a run that failed from it (e.g. an extrapolated prediction
            // that drives a vessel supercritical): the nearest donor, then cold, decide.
            Err(SolverError::StartState(e)) => prov.refused = Some(fallback(&e)),
            Err(e) => prov.refused = Some(fallback(&format!("the run failed from it: {e}"))),
        },
        Err(Some(e)) => prov.refused = Some(fallback(&e)),
        Err(None) => {}
    }
    match go(Some(&nearest)) {
        Ok(sim) => {
            prov.from = Some(d0.key.to_string());
            Ok((sim, prov))
        }
        Err(SolverError::Cancelled) => Err(SolverError::Cancelled),
        Err(SolverError::StartState(e)) => {
            prov.refused = Some(refused(e));
            Ok((go(None)?, prov))
        }
        // The run failed from the donor's state: only a cold run's failure is the point's.
        Err(e) => {
            prov.refused = Some(refused(format!("the run failed from it: {e}")));
            Ok((go(None)?, prov))
        }
    }
}

/// The donors' keys and weights of a prediction, as the record keeps them.
type DonorWeights = Vec<(String, f64)>;

/// The record's note when the prediction from several donors is not used.
fn fallback(why: &str) -> String {
    format!(
        "prediction from the donors (sparse-grid interpolant or linear prediction): {why}; \
         started from the nearest donor"
    )
}

/// The prediction of `warm` ([`predict_state`]: the donors' pressures blended with its weights,
/// read back through this scenario's walls) and its donors' weights; `Err(None)` when there is
/// only the nearest donor (nothing to predict from), `Err(Some(why))` when it is refused.
pub(super) fn predicted(
    case: &Case,
    sc: &Scenario,
    warm: &WarmStart<'_>,
    nearest: &PeriodicState,
) -> Result<(PeriodicState, DonorWeights), Option<String>> {
    if warm.donors.len() < 2 {
        return Err(None);
    }
    let w = warm.weights.as_ref().map_err(|e| Some(e.clone()))?;
    let mut states = vec![nearest.clone()];
    for d in &warm.donors[1..] {
        let s = d
            .state
            .decode()
            .map_err(|e| Some(format!("donor {}: {e}", d.key)))?;
        states.push(s);
    }
    let mut networks = Vec::with_capacity(warm.donors.len());
    for d in &warm.donors {
        let x = case.physical(d.xi);
        let donor = scenario_at(case, &x).map_err(|e| Some(format!("donor {}: {e}", d.key)))?;
        networks.push(donor.network);
    }
    let disc = Discretization::new(&sc.network, &sc.solver).map_err(|e| Some(e.to_string()))?;
    let weighted: Vec<WeightedState> = states
        .iter()
        .zip(&networks)
        .zip(w)
        .map(|((state, network), &weight)| WeightedState {
            state,
            network,
            weight,
        })
        .collect();
    let state = predict_state(&disc, &sc.network, &weighted).map_err(|e| Some(e.to_string()))?;
    let keys = warm.donors.iter().map(|d| d.key.to_string());
    Ok((state, keys.zip(w.iter().copied()).collect()))
}

/// The record's output of a finished run: the case's quantities, the resampled midpoint
/// waveforms and the end-of-cycle state (no warm-start provenance yet).
pub(super) fn output_of(
    case: &Case,
    sc: &Scenario,
    sim: &Simulation,
    elapsed_s: f64,
) -> SampleOutput {
    let aq = network_quantities(sim, &sc.network);
    let quantities = case
        .quantities
        .iter()
        .map(|&q| QoiValues {
            qoi: q,
            values: run_values(q, sim, &sc.network, &aq),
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
        warm_weights: Vec::new(),
    }
}
