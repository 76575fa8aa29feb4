//! Case presets: what a study varies, how, and what it keeps (`presets/cases/*.toml`).
//!
//! # File format
//!
//! ```text
//! name, description
//! network = "network55"          built-in network preset (network55, network55-paper-beta) or a
//!                                 path (relative to the case file); default
//!                                 preset::DEFAULT_NETWORK; `study --network` overrides it
//! [grid]   rule = "gauss-patterson", level (default target), max_level (largest --level allowed)
//!          | rule = "adaptive", tolerance (> 0), budget (runs, 1..=1e6): the dimension-adaptive
//!            grid of [`crate::uq::adaptive`] (no level, no [pce] order)
//! [pce]    order                 total order of the Legendre chaos (level grids only)
//! [output] quantities = ["p_mean", "pp", "ad", "rm", "af"], waveform_samples (per cycle)
//! [solver] overrides of the network preset's solver settings: the same keys and rules as a
//!          preset's [solver] table ([`crate::preset::SolverSettings`])
//! [[input]] name, parameter = period_s | q_mean_ml_s | q_max_ml_s | c0_m_s | kl_mode
//!                              | a setting of [`setting`] (beta_factor, r_total_factor, ...),
//!           artery (c0_m_s; a setting's target, or group = "NAME" or all = true),
//!           mode (kl_mode, 1-based),
//!           distribution = "uniform" (default) | "normal" | "truncated_normal" | "lognormal"
//!                          | "beta", with
//!             uniform:           min + max | mean + std | mean + half_width_percent
//!                                | match_field = true (c0_m_s: mean and std of the [field]
//!                                  over the artery)
//!             normal, lognormal: mean + std (of the value itself)
//!             truncated_normal:  mean + std (before truncation) + min + max
//!             beta:              shape_a + shape_b + min + max
//!           kl_mode inputs are xi_i ~ U(-sqrt 3, sqrt 3) and take no distribution fields.
//! [field]  (random c0 or beta field along a path of arteries, SPEC §3)
//!          quantity = "c0" (default) | "beta"
//!          arteries = [1, 2, 14, ...]            contiguous, each starting where the last ends
//!          mean = "nominal" | { s_m = [..], c0_m_s = [..] }
//!          sigma_start_percent, sigma_end_percent   sigma linear in s between these % of the
//!                                                   local mean at the two ends
//!          correlation_length_m | correlation_length_fraction (of the path length)
//!          kernel = "gaussian" | "exponential", modes, nystrom_nodes, table_spacing_m
//! ```
//!
//! A uniform input is `U(a, b)`; `mean + std` means `mean ± sqrt(3) std`, `mean +
//! half_width_percent` means `mean (1 ± h/100)`. Every family maps to the grid's reference
//! coordinate in [-1, 1] by its CDF ([`crate::uq::distribution`]). Inputs become the
//! dimensions of the grid in file order; a point applies them in the fixed stages of
//! [`apply`]. Every grid point of an input must be a value its parameter admits
//! ([`setting::Domain`]; a total-resistance factor above R1 / (R1 + R2) of each outlet it
//! scales): a range that breaks this is refused when the case loads.
//!
//! # The c0 field
//!
//! Along the path coordinate s in [0, l] (the listed arteries end to end):
//!
//! ```text
//! c0(s, xi) = mu(s) + sigma(s) sum_{i=1..m} sqrt(lambda_i) r_i(s) xi_i
//! mu(s)     = "nominal": piecewise linear through (s_mid,k, c0_k) at each artery's midpoint,
//!             c0_k = sqrt(beta sqrt(A0) / (2 rho)) of the network (constant beyond the end
//!             midpoints)
//! sigma(s)  = sigma_0 + (sigma_l - sigma_0) s / l,  sigma_0 = p0/100 mu(0), sigma_l = pl/100 mu(l)
//! pointwise std of the truncated field  sd(s) = sigma(s) sqrt(sum_i lambda_i r_i(s)^2)
//! ```
//!
//! The field is written into each artery as `beta(x) = 2 rho c0(x)^2 / sqrt(A0(x))`, a table
//! sampled every `table_spacing_m` (and at both ends, so it is continuous across arteries).
//! It is applied only if `kl_mode` inputs are present (they must then be modes 1..=m, each
//! once); a case may define the field only to match a `c0_m_s` input to it
//! (`match_field = true`: mean = (1/L) int mu ds and std = (1/L) int sd ds over that artery, the
//! field's statistics averaged over its span, as Brault et al. 2017 do for their "proximal"
//! case). The case is rejected if some point of the grid could make c0 <= 0: the bound
//! `mu(s) - sqrt(3) sigma(s) sum_i sqrt(lambda_i) |r_i(s)| > 0` is checked at every table node.

pub mod apply;
mod field;
mod inputs;
pub mod nominal;
mod raw;
pub mod setting;
mod targets;

pub use field::{C0Field, FieldQuantity, FieldTable};
pub use setting::Setting;

use crate::analysis::Qoi;
use crate::inflow::{Inflow, Stevens};
use crate::network::VesselIdx;
use crate::preset::{self, PresetError, Scenario};
use crate::uq::adaptive::AdaptiveSettings;
use crate::uq::{Distribution, SparseGrid};
use raw::{Closed, GridRule, ParameterName, RawCase, RawGrid, RawOutput, RawPce};
use std::path::Path;

/// Errors of case presets have the shape of preset errors: file, field, value, allowed.
pub type CaseError = PresetError;

/// The built-in cases (embedded in the binary).
const BUILTIN_CASES: &[(&str, &str)] = &[
    ("inflow", include_str!("../../../presets/cases/inflow.toml")),
    (
        "proximal",
        include_str!("../../../presets/cases/proximal.toml"),
    ),
    (
        "proximal-distal",
        include_str!("../../../presets/cases/proximal-distal.toml"),
    ),
];

/// Names of the built-in cases.
pub const BUILTIN: &[&str] = &["inflow", "proximal", "proximal-distal"];

/// The TOML text of a built-in case.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN_CASES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// The model parameter an input sets.
#[derive(Clone, Debug, PartialEq)]
pub enum Parameter {
    /// Cardiac period T [s] of the Stevens inflow.
    Period,
    /// Mean inflow [ml/s].
    QMean,
    /// Peak inflow [ml/s].
    QMax,
    /// Wave speed at rest c0 [m/s] of one artery, constant along it.
    C0 { vessel: VesselIdx, id: u32 },
    /// KL variable xi_mode of the case's field (0-based mode).
    KlMode { mode: usize },
    /// Any other model setting: a factor on arteries or outlets, a network or inflow value
    /// ([`setting`]).
    Setting(Setting),
}

impl Parameter {
    /// Unit of the input's values.
    pub fn unit(&self) -> &'static str {
        match self {
            Parameter::Period => "s",
            Parameter::QMean | Parameter::QMax => "ml/s",
            Parameter::C0 { .. } => "m/s",
            Parameter::KlMode { .. } => "1",
            Parameter::Setting(s) => s.unit(),
        }
    }
}

/// One uncertain input: a dimension of the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    pub name: String,
    pub parameter: Parameter,
    /// Its distribution, in the unit of [`Parameter::unit`].
    pub distribution: Distribution,
}

/// A validated case.
#[derive(Clone, Debug)]
pub struct Case {
    pub name: String,
    pub description: String,
    /// Where the case came from (`builtin:inflow` or the file path).
    pub origin: String,
    /// The exact preset text (what the hash and the store's manifest hold).
    pub text: String,
    /// FNV-1a 64 hash of `text`.
    pub hash: u64,
    /// The network preset as written.
    pub network: String,
    /// The base scenario (network preset with the case's solver overrides).
    pub scenario: Scenario,
    pub inputs: Vec<Input>,
    /// Default target level and the largest allowed.
    pub level: usize,
    pub max_level: usize,
    /// PCE total order (an adaptive grid's chaos is its index set's, [`Case::adaptive`]:
    /// this is then the largest order any of its terms can have, 0 before a run).
    pub order: usize,
    /// `[grid] rule = "adaptive"`: the tolerance and run budget of a dimension-adaptive grid
    /// ([`crate::uq::adaptive`]); `None` for the isotropic grid of a level.
    pub adaptive: Option<AdaptiveSettings>,
    pub quantities: Vec<Qoi>,
    pub waveform_samples: usize,
    pub field: Option<C0Field>,
    /// Exponent n of the Stevens inflow (from the network preset; 13 otherwise).
    pub stevens_n: u32,
    /// Directory a relative `network` path was resolved against.
    pub base_dir: Option<String>,
}

impl Case {
    /// Number of inputs (grid dimension).
    pub fn dim(&self) -> usize {
        self.inputs.len()
    }

    /// Input names.
    pub fn input_names(&self) -> Vec<String> {
        self.inputs.iter().map(|i| i.name.clone()).collect()
    }

    /// The physical input values (units of [`Parameter::unit`]) at reference coordinates `xi`
    /// in [-1, 1]^d: what a point of the grid runs and its record keeps.
    pub fn physical(&self, xi: &[f64]) -> Vec<f64> {
        self.inputs
            .iter()
            .zip(xi)
            .map(|(i, &z)| i.distribution.to_physical(z))
            .collect()
    }

    /// Checks a requested level against the case: `1..=max_level`.
    pub fn check_level(&self, level: usize) -> Result<usize, CaseError> {
        if (1..=self.max_level).contains(&level) {
            Ok(level)
        } else {
            let n = SparseGrid::count(self.dim(), self.max_level, crate::uq::Rule::GaussPatterson);
            Err(PresetError::Invalid {
                origin: self.origin.clone(),
                field: "--level (grid.max_level of the case)".into(),
                value: level.to_string(),
                allowed: format!(
                    "a level from 1 to {} for case `{}` ({} points at level {})",
                    self.max_level, self.name, n, self.max_level
                ),
            })
        }
    }
}

pub use crate::preset::fnv1a64;

/// Loads a built-in case by name, or else a case file.
pub fn resolve(name_or_path: &str) -> Result<Case, CaseError> {
    resolve_on(name_or_path, None)
}

/// Loads a built-in case by name, or else a case file, run on `network` (a built-in network
/// preset or a network file) instead of the case's own `network` key when given.
///
/// The override is written into the case text (its `network` key), so that the study's
/// manifest and hash say which network it used and a store of the case on another network is
/// refused on resume. Giving the case's own network changes nothing.
pub fn resolve_on(name_or_path: &str, network: Option<&str>) -> Result<Case, CaseError> {
    let (text, origin, dir) = match builtin(name_or_path) {
        Some(text) => (text.to_string(), format!("builtin:{name_or_path}"), None),
        None => {
            let path = Path::new(name_or_path);
            let bytes = std::fs::read(path).map_err(|e| PresetError::Io {
                origin: name_or_path.to_string(),
                message: format!(
                    "{e} (it is neither a built-in case — {} — nor a readable file)",
                    BUILTIN.join(", ")
                ),
            })?;
            let text = preset::utf8_text(bytes, name_or_path)?;
            (text, name_or_path.to_string(), path.parent())
        }
    };
    match network {
        Some(net) => {
            let text = with_network(&text, &origin, net)?;
            parse(&text, &origin, dir)
        }
        None => parse(&text, &origin, dir),
    }
}

/// The case text with its `network` key set to `network` (unchanged when it already names it).
fn with_network(text: &str, origin: &str, network: &str) -> Result<String, CaseError> {
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| syntax_error(origin, text, &e))?;
    let own = table
        .get("network")
        .and_then(|v| v.as_str())
        .unwrap_or(DEFAULT_NETWORK);
    if own == network {
        return Ok(text.to_string());
    }
    table.insert("network".into(), toml::Value::String(network.to_string()));
    toml::to_string(&table).map_err(|e| PresetError::Invalid {
        origin: origin.to_string(),
        field: "network".into(),
        value: format!("\"{network}\""),
        allowed: format!("a network name that can be written into the case ({e})"),
    })
}

pub use crate::preset::DEFAULT_NETWORK;

/// What a case name (the default study directory's name) may be.
pub const DIR_NAME_RULE: &str = "1 to 64 ASCII letters, digits, `-`, `_` or `.`, starting with a \
     letter or digit (the name of its study directory under studies/)";

/// Whether `s` may name a directory under `studies/` (see [`DIR_NAME_RULE`]): no separator,
/// no `..`, nothing absolute, nothing empty, nothing a terminal or a shell would take apart.
pub fn is_dir_name(s: &str) -> bool {
    (1..=64).contains(&s.len())
        && s.starts_with(|c: char| c.is_ascii_alphanumeric())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

impl Case {
    /// The default study directory name: the case name, followed by the network's name when the
    /// case runs on another network than the built-in case of that name names
    /// (`studies/inflow`, `studies/inflow-network55`). Refused (naming the network and what is
    /// allowed) when the network's name cannot be part of a directory name.
    pub fn dir_name(&self) -> Result<String, CaseError> {
        let own = builtin(&self.name).and_then(|t| {
            toml::from_str::<toml::Table>(t).ok().map(|t| {
                t.get("network")
                    .and_then(|v| v.as_str())
                    .unwrap_or(DEFAULT_NETWORK)
                    .to_string()
            })
        });
        let name = match own {
            Some(n) if n == self.network => self.name.clone(),
            None => self.name.clone(),
            Some(_) => format!("{}-{}", self.name, self.scenario.network.name),
        };
        if is_dir_name(&name) {
            Ok(name)
        } else {
            Err(PresetError::Invalid {
                origin: self.origin.clone(),
                field: "the default study directory (case name and network name)".into(),
                value: format!("{name:?}"),
                allowed: format!("{DIR_NAME_RULE}; give the directory with --out"),
            })
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

pub(super) struct V<'a> {
    origin: &'a str,
}

pub(super) type Res<T> = Result<T, CaseError>;

pub(super) fn num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e7).contains(&a) || !a.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl V<'_> {
    pub(super) fn invalid(
        &self,
        field: &str,
        value: impl Into<String>,
        allowed: impl Into<String>,
    ) -> CaseError {
        PresetError::Invalid {
            origin: self.origin.to_string(),
            field: field.to_string(),
            value: value.into(),
            allowed: allowed.into(),
        }
    }

    pub(super) fn missing(&self, field: &str, expected: &str) -> CaseError {
        PresetError::Missing {
            origin: self.origin.to_string(),
            field: field.to_string(),
            expected: expected.to_string(),
        }
    }

    pub(super) fn positive(&self, x: f64, field: &str) -> Res<f64> {
        // Not subnormal either (< 2.2e-308): products with it underflow to 0.
        if x.is_normal() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(field, num(x), "a finite number > 0"))
        }
    }
}

/// Parses and validates case text. `origin` names it in errors; `base_dir` is where a relative
/// `network` path is looked up (the case file's directory).
pub fn parse(text: &str, origin: &str, base_dir: Option<&Path>) -> Result<Case, CaseError> {
    let raw: RawCase = toml::from_str(text).map_err(|e| syntax_error(origin, text, &e))?;
    let v = V { origin };
    let name = raw
        .name
        .ok_or_else(|| v.missing("name", "the case's name (a string)"))?;
    if !is_dir_name(&name) {
        return Err(v.invalid("name", format!("{name:?}"), DIR_NAME_RULE));
    }
    let network = raw.network.unwrap_or_else(|| DEFAULT_NETWORK.to_string());
    let mut scenario = network_scenario(&v, &network, base_dir)?;
    let (level, max_level, adaptive) = grid(&v, raw.grid)?;
    let order = pce_order(&v, raw.pce, adaptive.is_some())?;
    let (quantities, waveform_samples) = output(&v, raw.output)?;
    if let Some(s) = raw.solver {
        s.apply(&mut scenario.solver, &scenario.network)
            .map_err(|e| preset::setting_error(origin, "solver.", e))?;
    }
    let stevens_n = match &scenario.inflow {
        Inflow::Stevens(s) => s.n,
        _ => Stevens::DEFAULT_N,
    };
    let applied = raw
        .input
        .iter()
        .any(|i| i.parameter == Some(Closed::Known(ParameterName::KlMode)));
    let field = raw
        .field
        .map(|f| field::field(&v, f, &scenario.network, applied))
        .transpose()?;
    let inputs = inputs::inputs(&v, raw.input, &scenario, &network, field.as_ref())?;
    if adaptive.is_none()
        && SparseGrid::count(inputs.len(), max_level, crate::uq::Rule::GaussPatterson) > 1_000_000
    {
        return Err(v.invalid(
            "grid.max_level",
            max_level.to_string(),
            format!(
                "a level whose grid has at most 1e6 points in {} dimensions",
                inputs.len()
            ),
        ));
    }
    Ok(Case {
        name,
        description: raw.description.unwrap_or_default(),
        origin: origin.to_string(),
        text: text.to_string(),
        hash: fnv1a64(text.as_bytes()),
        network,
        scenario,
        inputs,
        level,
        max_level,
        order,
        adaptive,
        quantities,
        waveform_samples,
        field,
        stevens_n,
        base_dir: base_dir.map(|d| {
            std::fs::canonicalize(d)
                .unwrap_or_else(|_| d.to_path_buf())
                .display()
                .to_string()
        }),
    })
}

/// The network preset: a built-in name, or a path relative to `base_dir`.
fn network_scenario(v: &V<'_>, network: &str, base_dir: Option<&Path>) -> Res<Scenario> {
    if preset::builtin(network).is_some() {
        return preset::load_builtin(network);
    }
    let p = Path::new(network);
    let full = match base_dir {
        Some(d) if p.is_relative() => d.join(p),
        _ => p.to_path_buf(),
    };
    if !full.exists() {
        return Err(v.invalid(
            "network",
            format!("\"{network}\""),
            format!(
                "a built-in network preset ({}) or an existing preset file (looked for {})",
                preset::BUILTIN.join(", "),
                full.display()
            ),
        ));
    }
    preset::load(&full)
}

/// `[grid]`: the default level and the largest allowed, or the adaptive grid's settings
/// (level 1 and max level 1: an adaptive study has no level to choose).
fn grid(v: &V<'_>, grid: Option<RawGrid>) -> Res<(usize, usize, Option<AdaptiveSettings>)> {
    let grid = grid.ok_or_else(|| v.missing("grid", "a [grid] table with level"))?;
    match &grid.rule {
        None | Some(Closed::Known(GridRule::GaussPatterson)) => {}
        Some(Closed::Known(GridRule::Adaptive)) => return adaptive_grid(v, &grid),
        Some(Closed::Unknown(r)) => {
            return Err(v.invalid(
                "grid.rule",
                format!("\"{r}\""),
                "\"gauss-patterson\" (nested levels) or \"adaptive\" (dimension-adaptive, with \
                 tolerance and budget)",
            ))
        }
    }
    for (key, given) in [
        ("grid.tolerance", grid.tolerance.map(num)),
        ("grid.budget", grid.budget.map(|b| b.to_string())),
    ] {
        if let Some(value) = given {
            return Err(v.invalid(
                key,
                value,
                "nothing with rule = \"gauss-patterson\" (a key of rule = \"adaptive\")",
            ));
        }
    }
    let level = grid
        .level
        .ok_or_else(|| v.missing("grid.level", "the default target level (1..=7)"))?;
    let max_level = grid.max_level.unwrap_or(level);
    if !(1..=7).contains(&max_level) {
        return Err(v.invalid(
            "grid.max_level",
            max_level.to_string(),
            "1..=7 (Gauss-Patterson)",
        ));
    }
    if !(1..=max_level).contains(&level) {
        return Err(v.invalid(
            "grid.level",
            level.to_string(),
            format!("1..={max_level} (grid.max_level)"),
        ));
    }
    Ok((level, max_level, None))
}

/// `[grid] rule = "adaptive"`: `tolerance` (a number > 0) and `budget` (runs, 1..=1e6); no
/// level.
fn adaptive_grid(v: &V<'_>, grid: &RawGrid) -> Res<(usize, usize, Option<AdaptiveSettings>)> {
    for (key, given) in [
        ("grid.level", grid.level),
        ("grid.max_level", grid.max_level),
    ] {
        if let Some(l) = given {
            return Err(v.invalid(
                key,
                l.to_string(),
                "nothing with rule = \"adaptive\" (the grid grows to its tolerance or budget; \
                 give those)",
            ));
        }
    }
    let tolerance = grid.tolerance.ok_or_else(|| {
        v.missing(
            "grid.tolerance",
            "the error estimate at which the adaptive grid stops (a number > 0, e.g. 0.01)",
        )
    })?;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(v.invalid("grid.tolerance", num(tolerance), "a finite number > 0"));
    }
    let budget = grid.budget.ok_or_else(|| {
        v.missing(
            "grid.budget",
            "the largest number of runs of the adaptive grid (1..=1000000)",
        )
    })?;
    if !(1..=1_000_000).contains(&budget) {
        return Err(v.invalid(
            "grid.budget",
            budget.to_string(),
            "a number of runs in 1..=1000000",
        ));
    }
    let settings = AdaptiveSettings::new(tolerance, budget)
        .map_err(|e| v.invalid("grid", e.to_string(), "a tolerance > 0 and a budget >= 1"))?;
    Ok((1, 1, Some(settings)))
}

/// `[pce] order` (0..=10): required on a level grid; refused on an adaptive grid, whose
/// chaos is its index set's (the order is then the largest of its terms, known after a run).
fn pce_order(v: &V<'_>, pce: Option<RawPce>, adaptive: bool) -> Res<usize> {
    let order = pce.and_then(|p| p.order);
    if adaptive {
        return match order {
            None => Ok(0),
            Some(p) => Err(v.invalid(
                "pce.order",
                p.to_string(),
                "nothing with grid.rule = \"adaptive\" (its chaos is the union of its index \
                 sets' boxes, see the README)",
            )),
        };
    }
    let order =
        order.ok_or_else(|| v.missing("pce.order", "the total order of the polynomial chaos"))?;
    if order > 10 {
        return Err(v.invalid("pce.order", order.to_string(), "0..=10"));
    }
    Ok(order)
}

/// `[output]`: the quantities (each once) and the waveform samples per cycle.
fn output(v: &V<'_>, output: Option<RawOutput>) -> Res<(Vec<Qoi>, usize)> {
    let Some(o) = output else {
        return Ok((Qoi::DEFAULT.to_vec(), 64));
    };
    let q = match o.quantities {
        None => Qoi::DEFAULT.to_vec(),
        Some(names) => {
            let mut qs = Vec::new();
            for (i, n) in names.into_iter().enumerate() {
                let field = format!("output.quantities[{i}]");
                let q = match n {
                    Closed::Known(q) => q,
                    Closed::Unknown(n) => {
                        return Err(v.invalid(
                            &field,
                            format!("\"{n}\""),
                            format!("one of {}", Qoi::names()),
                        ))
                    }
                };
                if qs.contains(&q) {
                    return Err(v.invalid(
                        &field,
                        format!("\"{}\"", q.name()),
                        "each quantity once",
                    ));
                }
                qs.push(q);
            }
            if qs.is_empty() {
                return Err(v.invalid(
                    "output.quantities",
                    "[]",
                    format!("at least one of {}", Qoi::names()),
                ));
            }
            qs
        }
    };
    let w = o.waveform_samples.unwrap_or(64);
    if !(0..=1000).contains(&w) {
        return Err(v.invalid(
            "output.waveform_samples",
            w.to_string(),
            "0..=1000 phases per cycle",
        ));
    }
    Ok((q, w))
}

/// toml's error with its line, column and the offending line (as for presets).
fn syntax_error(origin: &str, text: &str, e: &toml::de::Error) -> CaseError {
    preset::syntax_error(origin, text, e)
}
