//! How large a run is, before anything is allocated: its elements, time steps per cycle and
//! the memory of one cycle's record, against the bounds the solver is given. A preset, a
//! case, `run`'s and `scan`'s options are refused past them, naming the value and the bound
//! (a length of 1e-300 m or a period of 1e4 s would otherwise run for days while memory
//! grows, and 1e9 elements per metre would abort in the allocator).
//!
//! ```text
//! elements         E = sum_v max(1, round(L_v n_e))       the mesh's rule (solver/mesh.rs)
//! step of vessel v dt_v = cfl s(p) h_v / (1.5 c0_v + 1 m/s)  h_v = L_v / E_v; s(p) the AB2
//!                                                       stability limit at order p
//!                                                       (solver::stepper::stability_limit)
//! steps per cycle  S = T / min_v dt_v
//! record           R = S (2 + 4 (V + probes)) 8 B       time, inlet flow, and u, A, p, c of
//!                                                       every recorded point, each step
//! ```
//!
//! The wave speed of a loaded artery is above its c0 at rest (the area grows with pressure;
//! about 1.1-1.3 c0 at 100 mmHg) and the flow adds its velocity: `1.5 c0 + 1 m/s` bounds
//! both. The estimate ignores the lower order of short vessels (`adapt_order`), local time
//! stepping (which records fewer, longer macro steps) and the solver's own adaptation, so it
//! is an upper estimate: 3 times the 3764 fine steps a cycle of network55 takes at its
//! defaults (`pulsescope run --format json`, `steps_last_cycle`).

use super::{Scenario, SettingError};
use crate::network::Network;
use crate::solver::stepper::stability_limit;
use crate::solver::SolverConfig;

/// The most elements a mesh may have (network55 has 104 at its defaults).
pub const MAX_ELEMENTS: usize = 200_000;
/// The most time steps per cycle a run may take.
pub const MAX_STEPS_PER_CYCLE: f64 = 1e7;
/// The most memory one cycle's record may take [bytes].
pub const MAX_RECORD_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;
/// The most phases per cycle of the resampled waveforms (`samples_per_cycle`).
pub const MAX_SAMPLES_PER_CYCLE: usize = 100_000;

/// The estimated size of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSize {
    pub elements: usize,
    /// Estimated (upper) time steps per cycle.
    pub steps_per_cycle: f64,
    /// Estimated (upper) memory of one cycle's record [bytes].
    pub record_bytes: f64,
    /// The vessel of the smallest step (index) and its step [s].
    pub limiting: (usize, f64),
}

/// Elements of vessel `v`: `max(1, round(L n_e))` (as the mesh builds them), saturating.
fn elements_of(length_m: f64, per_m: f64) -> usize {
    let n = (length_m * per_m).round();
    if n >= usize::MAX as f64 {
        usize::MAX
    } else {
        (n as usize).max(1)
    }
}

/// The size of a run of `net` with `cfg` at period `period_s` (see the module docs).
pub fn run_size(net: &Network, cfg: &SolverConfig, period_s: f64) -> RunSize {
    let rho = net.blood.rho;
    let s = stability_limit(cfg.order) * cfg.cfl;
    let mut elements: usize = 0;
    let mut limiting = (0, f64::INFINITY);
    for (i, v) in net.vessels.iter().enumerate() {
        let ne = elements_of(v.length_m, cfg.elements_per_m);
        elements = elements.saturating_add(ne);
        let h = v.length_m / ne as f64;
        let c0 = [0.0, 0.5, 1.0]
            .iter()
            .map(|f| v.c0_at(f * v.length_m, rho))
            .fold(0.0, f64::max);
        let dt = s * h / (1.5 * c0 + 1.0);
        if dt < limiting.1 {
            limiting = (i, dt);
        }
    }
    let steps_per_cycle = period_s / limiting.1;
    let points = net.vessels.len() + cfg.probes.len();
    RunSize {
        elements,
        steps_per_cycle,
        record_bytes: steps_per_cycle * (2 + 4 * points) as f64 * 8.0,
        limiting,
    }
}

/// `x` in a message: plain for ordinary magnitudes, else in exponent form.
fn num(x: f64) -> String {
    if (1e-3..1e6).contains(&x.abs()) {
        format!("{}", (x * 1e3).round() / 1e3)
    } else {
        format!("{x:.3e}")
    }
}

/// The fastest wave speed at rest an artery may have [m/s]: arteries have 3-20 m/s, a stented
/// segment some 50; past this only a wrong stiffness, area or density gets (and its time step
/// would be the whole run's).
pub const MAX_C0: f64 = 1000.0;

/// A value as errors show it (as the preset's other errors do).
fn shown(x: f64) -> String {
    super::validate::Shown::shown(&x)
}

impl Scenario {
    /// The run's size, or why the solver is not given it: the setting that most likely drives
    /// the size (`elements_per_m`, `period_s`, `cfl` or an artery's `length_m`) and its value,
    /// and the bound with the estimate and every value it depends on (see the module docs).
    pub fn check_size(&self) -> Result<RunSize, SettingError> {
        let net = &self.network;
        let cfg = &self.solver;
        let period = self.inflow.period();
        let r = run_size(net, cfg, period);
        if r.elements > MAX_ELEMENTS {
            let longest = net
                .vessels
                .iter()
                .max_by(|a, b| a.length_m.total_cmp(&b.length_m));
            let (id, name, length) = longest.map_or((0, "", 0.0), |v| (v.id, &v.name, v.length_m));
            let total: f64 = net.vessels.iter().map(|v| v.length_m).sum();
            let (field, value) = if length > 10.0 {
                (format!("artery[id={id}].length_m"), shown(length))
            } else {
                ("elements_per_m".into(), shown(cfg.elements_per_m))
            };
            return Err(SettingError::Invalid {
                field,
                value,
                allowed: format!(
                    "a mesh of at most {MAX_ELEMENTS} elements; elements_per_m = {} over the \
                     arteries' {} m (longest: artery {id} `{name}`, length_m = {}) gives {} \
                     elements",
                    shown(cfg.elements_per_m),
                    num(total),
                    shown(length),
                    num(run_elements(net, cfg))
                ),
            });
        }
        let (vi, dt) = r.limiting;
        let v = &net.vessels[vi];
        let ne = elements_of(v.length_m, cfg.elements_per_m);
        let why = format!(
            "the smallest time step, {} s = cfl {} x the order-{} limit x h / (1.5 c0 + 1 m/s), \
             is that of artery {} `{}` (length_m = {} in {ne} element(s) at elements_per_m = {}, \
             wave speed at rest c0 = {} m/s), over a period_s = {}",
            num(dt),
            shown(cfg.cfl),
            cfg.order,
            v.id,
            v.name,
            shown(v.length_m),
            shown(cfg.elements_per_m),
            num(v.c0_at(0.5 * v.length_m, net.blood.rho)),
            shown(period)
        );
        // What to name: a vessel shorter than a millimetre in one element sets the step by
        // its length; a period beyond any heartbeat; a tiny Courant number; else the mesh.
        let (field, value) = if ne == 1 && v.length_m < 1e-3 {
            (format!("artery[id={}].length_m", v.id), shown(v.length_m))
        } else if period > 100.0 {
            ("period_s".to_string(), shown(period))
        } else if cfg.cfl < 0.01 {
            ("cfl".to_string(), shown(cfg.cfl))
        } else {
            ("elements_per_m".to_string(), shown(cfg.elements_per_m))
        };
        if !(r.steps_per_cycle <= MAX_STEPS_PER_CYCLE) {
            return Err(SettingError::Invalid {
                field,
                value,
                allowed: format!(
                    "a run of at most {} time steps per cycle; it would take about {}: {why}",
                    num(MAX_STEPS_PER_CYCLE),
                    num(r.steps_per_cycle)
                ),
            });
        }
        if !(r.record_bytes <= MAX_RECORD_BYTES) {
            return Err(SettingError::Invalid {
                field,
                value,
                allowed: format!(
                    "a run whose cycle record fits in {} GiB; about {} steps per cycle at {} \
                     recorded points would need {} GiB: {why}",
                    MAX_RECORD_BYTES / (1u64 << 30) as f64,
                    num(r.steps_per_cycle),
                    net.vessels.len() + cfg.probes.len(),
                    num(r.record_bytes / (1u64 << 30) as f64)
                ),
            });
        }
        Ok(r)
    }
}

/// The elements of the mesh as a number (not saturating, for messages).
fn run_elements(net: &Network, cfg: &SolverConfig) -> f64 {
    net.vessels
        .iter()
        .map(|v| (v.length_m * cfg.elements_per_m).round().max(1.0))
        .sum()
}

#[cfg(test)]
mod tests {
    /// The estimate for network55 against the solver's own mesh and count: the elements of
    /// the mesh it builds, at its defaults and at 40 per metre; the steps within [1, 10]
    /// times the 3764 fine steps of its last cycle at the defaults (`steps_last_cycle` of
    /// `pulsescope run --format json` at commit c398a69): an upper estimate.
    #[test]
    fn network55_is_estimated_from_above() {
        let mut sc = crate::preset::resolve("network55").expect("network55");
        let r = sc.check_size().expect("within the bounds");
        let ratio = r.steps_per_cycle / 3764.0;
        assert!((1.0..10.0).contains(&ratio), "{} steps", r.steps_per_cycle);
        for per_m in [sc.solver.elements_per_m, 40.0] {
            sc.solver.elements_per_m = per_m;
            let disc =
                crate::solver::dg::Discretization::new(&sc.network, &sc.solver).expect("mesh");
            assert_eq!(sc.check_size().expect("size").elements, disc.n_el);
        }
    }
}
