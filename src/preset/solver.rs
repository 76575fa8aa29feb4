//! Solver settings: the one set of rules for the `[solver]` table of a preset, the `[solver]`
//! table of a case and the command line's solver options.
//!
//! ```text
//! setting              allowed                          why
//! order                1..=8                            the modal basis and its tables stop at 8
//! elements_per_m       finite, > 0                      target mesh h = 1 / elements_per_m [1/m]
//! quadrature_points    p + 1, ceil(3 (p + 1) / 2), 2 (p + 1)   the Gauss rules the DG operators have
//! cfl                  (0, 1]                           Courant number relative to the scheme's
//!                                                       stability limit; above 1 it is unstable
//! init                 windkessel | diastolic | plain
//! periodic_tolerance   finite, > 0                      relative to the pulse pressure
//! max_cycles           >= 1
//! samples_per_cycle    2..=100000                       the resampled last cycle needs two phases
//! (and the run as a whole: elements, steps per cycle, memory; see super::budget)
//! lts_levels           0..=6                            strides up to 2^6 = 64 fine steps
//! accelerate, adapt_order   true | false
//! first_cycle_test     true | false                     a warm run may stop after its first
//!                                                       cycle (solver::periodic); default true
//! probes               [{ artery = id, fraction in [0, 1] }]  (an artery of the network)
//! ```
//!
//! Where the front doors used to disagree, these are the rules the solver itself enforces
//! (`simulate_with` rejects `cfl` outside (0, 1] and `samples_per_cycle < 2`): case files used to
//! accept any `cfl > 0` (a run then failed at set-up), ask for `samples_per_cycle >= 8` (more
//! than the solver needs) and leave `lts_levels` unchecked.
//!
//! Errors ([`SettingError`]) name the setting, the value and what is allowed; the caller adds
//! where the value came from (a file and its `solver.` table, or a command-line option).

use super::validate::{Res, Shown, Validator};
use crate::network::Network;
use crate::solver::dg::Discretization;
use crate::solver::{InitialState, Probe, SolverConfig};
use serde::Deserialize;

/// Solver settings as a file or the command line gives them: every one optional, applied over
/// a [`SolverConfig`] by [`SolverSettings::apply`].
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    pub order: Option<usize>,
    pub elements_per_m: Option<f64>,
    pub quadrature_points: Option<usize>,
    pub cfl: Option<f64>,
    #[serde(default, deserialize_with = "init_name")]
    pub init: Option<InitialState>,
    pub periodic_tolerance: Option<f64>,
    pub max_cycles: Option<usize>,
    pub samples_per_cycle: Option<usize>,
    pub lts_levels: Option<usize>,
    pub accelerate: Option<bool>,
    pub first_cycle_test: Option<bool>,
    pub adapt_order: Option<bool>,
    pub probes: Option<Vec<ProbeSetting>>,
}

/// `init` from a string only: serde's own enum reading would take a table `{ x = 1 }` for a
/// variant `x` and report "unknown variant `x`", naming neither `init` nor its value.
fn init_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<InitialState>, D::Error> {
    use serde::de::{Error, IntoDeserializer};
    const ALLOWED: &str = "expected one of \"windkessel\", \"diastolic\", \"plain\"";
    match toml::Value::deserialize(d)? {
        toml::Value::String(s) => {
            let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
                s.as_str().into_deserializer();
            InitialState::deserialize(de)
                .map(Some)
                .map_err(|_| D::Error::custom(format!("init = \"{s}\" is not allowed: {ALLOWED}")))
        }
        other => Err(D::Error::custom(format!(
            "init = {other} ({}) is not allowed: {ALLOWED}",
            other.type_str()
        ))),
    }
}

/// One extra probe: an artery id and a fraction of its length.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSetting {
    pub artery: Option<u32>,
    pub fraction: Option<f64>,
}

/// A solver setting that is missing or out of range. `field` is the setting's name as in the
/// `[solver]` table (`cfl`, `probes[0].artery`, ...).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingError {
    #[error("{field} = {value} is not allowed: {allowed}")]
    Invalid {
        field: String,
        value: String,
        allowed: String,
    },
    #[error("{field} is missing: expected {expected}")]
    Missing { field: String, expected: String },
}

impl SettingError {
    fn invalid(field: &str, value: impl Shown, allowed: impl Into<String>) -> Self {
        SettingError::Invalid {
            field: field.to_string(),
            value: value.shown(),
            allowed: allowed.into(),
        }
    }

    /// The setting's name.
    pub fn field(&self) -> &str {
        match self {
            SettingError::Invalid { field, .. } | SettingError::Missing { field, .. } => field,
        }
    }

    /// The message for a command-line option: `--elements-per-m 0: must be ...`.
    pub fn as_option(&self) -> String {
        let flag = self.field().replace('_', "-");
        match self {
            SettingError::Invalid { value, allowed, .. } => {
                format!("--{flag} {value}: must be {allowed}")
            }
            SettingError::Missing { expected, .. } => format!("--{flag} is missing: {expected}"),
        }
    }
}

type SettingRes<T> = Result<T, SettingError>;

/// `x` if finite and > 0.
fn positive(x: f64, field: &str, allowed: &str) -> SettingRes<f64> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(SettingError::invalid(field, x, allowed))
    }
}

impl SolverSettings {
    /// Checks every given setting and writes it into `cfg`; `net` is the network the probes
    /// refer to. An `order` given without `quadrature_points` resets them to the default
    /// 3/2 rule of the new order. On error `cfg` may be partly updated.
    pub fn apply(&self, cfg: &mut SolverConfig, net: &Network) -> Result<(), SettingError> {
        self.apply_discretisation(cfg)?;
        self.apply_run_control(cfg)?;
        self.apply_probes(cfg, net)
    }

    /// order, elements_per_m, quadrature_points, adapt_order, cfl, lts_levels.
    fn apply_discretisation(&self, cfg: &mut SolverConfig) -> SettingRes<()> {
        if let Some(o) = self.order {
            let orders = Discretization::supported_orders();
            if !orders.contains(&o) {
                return Err(SettingError::invalid(
                    "order",
                    o,
                    format!(
                        "a polynomial order from {} to {}",
                        orders.start(),
                        orders.end()
                    ),
                ));
            }
            cfg.order = o;
            cfg.quadrature_points = None;
        }
        if let Some(e) = self.elements_per_m {
            cfg.elements_per_m = positive(
                e,
                "elements_per_m",
                "a positive number of elements per metre",
            )?;
        }
        if let Some(q) = self.quadrature_points {
            if !Discretization::supported(cfg.order, q) {
                return Err(SettingError::invalid(
                    "quadrature_points",
                    q,
                    format!(
                        "{} Gauss points at order {} (order + 1, the 3/2 rule or 2 (order + 1))",
                        Discretization::supported_points(cfg.order),
                        cfg.order
                    ),
                ));
            }
            cfg.quadrature_points = Some(q);
        }
        if let Some(a) = self.adapt_order {
            cfg.adapt_order = a;
        }
        if let Some(cfl) = self.cfl {
            if !(cfl.is_finite() && cfl > 0.0 && cfl <= 1.0) {
                return Err(SettingError::invalid(
                    "cfl",
                    cfl,
                    "a Courant number in (0, 1]",
                ));
            }
            cfg.cfl = cfl;
        }
        if let Some(l) = self.lts_levels {
            if l > 6 {
                return Err(SettingError::invalid(
                    "lts_levels",
                    l,
                    "0 (one global step) to 6 (strides up to 64)",
                ));
            }
            cfg.lts_levels = l;
        }
        Ok(())
    }

    /// init, accelerate, first_cycle_test, periodic_tolerance, max_cycles, samples_per_cycle.
    fn apply_run_control(&self, cfg: &mut SolverConfig) -> SettingRes<()> {
        if let Some(i) = self.init {
            cfg.init = i;
        }
        if let Some(a) = self.accelerate {
            cfg.accelerate = a;
        }
        if let Some(f) = self.first_cycle_test {
            cfg.first_cycle_test = f;
        }
        if let Some(t) = self.periodic_tolerance {
            cfg.periodic_tolerance = positive(
                t,
                "periodic_tolerance",
                "a positive relative tolerance (e.g. 1e-3 of the pulse pressure)",
            )?;
        }
        if let Some(m) = self.max_cycles {
            if m == 0 {
                return Err(SettingError::invalid("max_cycles", m, "at least one cycle"));
            }
            cfg.max_cycles = m;
        }
        if let Some(s) = self.samples_per_cycle {
            let max = super::budget::MAX_SAMPLES_PER_CYCLE;
            if !(2..=max).contains(&s) {
                return Err(SettingError::invalid(
                    "samples_per_cycle",
                    s,
                    format!("2 to {max} samples per cycle"),
                ));
            }
            cfg.samples_per_cycle = s;
        }
        Ok(())
    }

    /// The extra probes (appended to the configuration's).
    fn apply_probes(&self, cfg: &mut SolverConfig, net: &Network) -> SettingRes<()> {
        for (k, pr) in self.probes.iter().flatten().enumerate() {
            let field = |name: &str| format!("probes[{k}].{name}");
            let id = pr.artery.ok_or_else(|| SettingError::Missing {
                field: field("artery"),
                expected: "an artery id".into(),
            })?;
            let vessel = net.index_of(id).ok_or_else(|| {
                SettingError::invalid(&field("artery"), id, "the id of an artery of this preset")
            })?;
            let fraction = pr.fraction.ok_or_else(|| SettingError::Missing {
                field: field("fraction"),
                expected: "a position as a fraction of the length".into(),
            })?;
            if !(0.0..=1.0).contains(&fraction) {
                return Err(SettingError::invalid(
                    &field("fraction"),
                    fraction,
                    "a fraction of the vessel length in [0, 1]",
                ));
            }
            cfg.probes.push(Probe { vessel, fraction });
        }
        Ok(())
    }
}

impl Validator<'_> {
    /// The solver configuration of a preset: the defaults with its `[solver]` table applied.
    pub(super) fn solver(&self, raw: Option<SolverSettings>, net: &Network) -> Res<SolverConfig> {
        let mut c = SolverConfig::default();
        if let Some(r) = raw {
            r.apply(&mut c, net)
                .map_err(|e| super::setting_error(self.origin, "solver.", e))?;
        }
        Ok(c)
    }
}
