//! Case presets: what a study varies, how, and what it keeps (`presets/cases/*.toml`).
//!
//! # File format
//!
//! ```text
//! name, description
//! network = "network55"          built-in network preset, or a path (relative to the case file)
//! [grid]   rule = "gauss-patterson", level (default target), max_level (largest --level allowed)
//! [pce]    order                 total order of the Legendre chaos
//! [output] quantities = ["p_mean", "pp", "ad", "rm", "af"], waveform_samples (per cycle)
//! [solver] order, elements_per_m, cfl, periodic_tolerance, max_cycles, samples_per_cycle,
//!          init, lts_levels, accelerate           (overrides of the network preset's)
//! [[input]] name, parameter = period_s | q_mean_ml_s | q_max_ml_s | c0_m_s | kl_mode,
//!           artery (c0_m_s), mode (kl_mode, 1-based),
//!           distribution: min + max | mean + std | mean + half_width_percent
//!                         | match_field = true (c0_m_s: mean and std of the [field] over the artery)
//!           kl_mode inputs are xi_i ~ U(-sqrt 3, sqrt 3) and take no distribution fields.
//! [field]  (random c0 field along a path of arteries, SPEC §3)
//!          arteries = [1, 2, 14, ...]            contiguous, each starting where the last ends
//!          mean = "nominal" | { s_m = [..], c0_m_s = [..] }
//!          sigma_start_percent, sigma_end_percent   sigma linear in s between these % of the
//!                                                   local mean at the two ends
//!          correlation_length_m | correlation_length_fraction (of the path length)
//!          kernel = "gaussian" | "exponential", modes, nystrom_nodes, table_spacing_m
//! ```
//!
//! Every uniform input is `U(a, b)`; `mean + std` means `mean ± sqrt(3) std`, `mean +
//! half_width_percent` means `mean (1 ± h/100)`. Inputs become the dimensions of the grid in
//! file order.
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

use crate::analysis::Qoi;
use crate::inflow::{Inflow, Stevens};
use crate::network::{End, Network, Start, VesselIdx};
use crate::preset::{self, PresetError, Scenario};
use crate::solver::InitialState;
use crate::uq::{Distribution, KarhunenLoeve, Kernel, SparseGrid};
use serde::Deserialize;
use std::path::Path;

/// Errors of case presets have the shape of preset errors: file, field, value, allowed.
pub type CaseError = PresetError;

/// The built-in cases (embedded in the binary).
const BUILTIN_CASES: &[(&str, &str)] = &[
    ("inflow", include_str!("../../presets/cases/inflow.toml")),
    (
        "proximal",
        include_str!("../../presets/cases/proximal.toml"),
    ),
    (
        "proximal-distal",
        include_str!("../../presets/cases/proximal-distal.toml"),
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
}

impl Parameter {
    /// Unit of the input's values.
    pub fn unit(&self) -> &'static str {
        match self {
            Parameter::Period => "s",
            Parameter::QMean | Parameter::QMax => "ml/s",
            Parameter::C0 { .. } => "m/s",
            Parameter::KlMode { .. } => "1",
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

/// The random c0 field along a path of arteries (see the module docs).
#[derive(Clone, Debug)]
pub struct C0Field {
    /// User ids along the path.
    pub arteries: Vec<u32>,
    /// Their vessel indices.
    pub vessels: Vec<VesselIdx>,
    /// Path coordinate of each artery's inlet [m].
    pub starts_m: Vec<f64>,
    /// Path length l [m].
    pub length_m: f64,
    /// Knots of the piecewise-linear mean profile (s [m], c0 [m/s]).
    pub mean_s_m: Vec<f64>,
    pub mean_c0_m_s: Vec<f64>,
    /// sigma at s = 0 and s = l [m/s].
    pub sigma_start_m_s: f64,
    pub sigma_end_m_s: f64,
    pub corr_length_m: f64,
    pub modes: usize,
    pub kl: KarhunenLoeve,
    /// Node spacing of the beta tables [m].
    pub table_spacing_m: f64,
    /// Whether the field is applied to the arteries (the case has `kl_mode` inputs).
    pub applied: bool,
    /// Per artery of the path: local table abscissae and, at those nodes, mu, sigma and the
    /// scaled modes sqrt(lambda_i) r_i.
    pub tables: Vec<FieldTable>,
}

/// The field's precomputed values along one artery.
#[derive(Clone, Debug)]
pub struct FieldTable {
    pub vessel: VesselIdx,
    /// Local abscissae [m] from the artery inlet, both ends included.
    pub x_m: Vec<f64>,
    pub mu: Vec<f64>,
    pub sigma: Vec<f64>,
    /// `scaled_modes[i][k] = sqrt(lambda_i) r_i(s_k)`.
    pub scaled_modes: Vec<Vec<f64>>,
}

impl C0Field {
    /// Mean profile mu(s) [m/s].
    pub fn mu(&self, s: f64) -> f64 {
        crate::network::interp_linear(&self.mean_s_m, &self.mean_c0_m_s, s)
    }

    /// sigma(s) [m/s].
    pub fn sigma(&self, s: f64) -> f64 {
        let t = (s / self.length_m).clamp(0.0, 1.0);
        self.sigma_start_m_s + t * (self.sigma_end_m_s - self.sigma_start_m_s)
    }

    /// Pointwise standard deviation of the truncated field [m/s].
    pub fn std_at(&self, s: f64) -> f64 {
        self.sigma(s) * self.kl.truncated_variance(s, self.modes).sqrt()
    }

    /// Fraction of the field's (integrated) variance the `modes` modes keep.
    pub fn variance_fraction(&self) -> f64 {
        self.kl.variance_fraction(self.modes)
    }

    /// Mean of mu and of the pointwise std over artery `k` of the path (midpoint rule, 200
    /// intervals).
    pub fn artery_average(&self, k: usize) -> (f64, f64) {
        let s0 = self.starts_m[k];
        let s1 = self.starts_m.get(k + 1).copied().unwrap_or(self.length_m);
        let n = 200;
        let h = (s1 - s0) / n as f64;
        let (mut m, mut sd) = (0.0, 0.0);
        for i in 0..n {
            let s = s0 + (i as f64 + 0.5) * h;
            m += self.mu(s);
            sd += self.std_at(s);
        }
        (m / n as f64, sd / n as f64)
    }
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
    /// PCE total order.
    pub order: usize,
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

/// FNV-1a 64-bit hash (stable across platforms and versions).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Loads a built-in case by name, or else a case file.
pub fn resolve(name_or_path: &str) -> Result<Case, CaseError> {
    if let Some(text) = builtin(name_or_path) {
        return parse(text, &format!("builtin:{name_or_path}"), None);
    }
    let path = Path::new(name_or_path);
    let text = std::fs::read_to_string(path).map_err(|e| PresetError::Io {
        origin: name_or_path.to_string(),
        message: format!(
            "{e} (it is neither a built-in case — {} — nor a readable file)",
            BUILTIN.join(", ")
        ),
    })?;
    parse(&text, name_or_path, path.parent())
}

// ---------------------------------------------------------------------------------------------
// Raw types
// ---------------------------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: Option<String>,
    description: Option<String>,
    network: Option<String>,
    grid: Option<RawGrid>,
    pce: Option<RawPce>,
    output: Option<RawOutput>,
    solver: Option<RawSolver>,
    #[serde(default)]
    input: Vec<RawInput>,
    field: Option<RawField>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    rule: Option<String>,
    level: Option<usize>,
    max_level: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPce {
    order: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    quantities: Option<Vec<String>>,
    waveform_samples: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    order: Option<usize>,
    elements_per_m: Option<f64>,
    cfl: Option<f64>,
    periodic_tolerance: Option<f64>,
    max_cycles: Option<usize>,
    samples_per_cycle: Option<usize>,
    init: Option<InitialState>,
    lts_levels: Option<usize>,
    accelerate: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInput {
    name: Option<String>,
    parameter: Option<String>,
    artery: Option<u32>,
    mode: Option<usize>,
    min: Option<f64>,
    max: Option<f64>,
    mean: Option<f64>,
    std: Option<f64>,
    half_width_percent: Option<f64>,
    match_field: Option<bool>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawMean {
    Named(String),
    Table { s_m: Vec<f64>, c0_m_s: Vec<f64> },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawField {
    arteries: Option<Vec<u32>>,
    mean: Option<RawMean>,
    sigma_start_percent: Option<f64>,
    sigma_end_percent: Option<f64>,
    correlation_length_m: Option<f64>,
    correlation_length_fraction: Option<f64>,
    kernel: Option<String>,
    modes: Option<usize>,
    nystrom_nodes: Option<usize>,
    table_spacing_m: Option<f64>,
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

struct V<'a> {
    origin: &'a str,
}

type Res<T> = Result<T, CaseError>;

fn num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e7).contains(&a) || !a.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl V<'_> {
    fn invalid(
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

    fn missing(&self, field: &str, expected: &str) -> CaseError {
        PresetError::Missing {
            origin: self.origin.to_string(),
            field: field.to_string(),
            expected: expected.to_string(),
        }
    }

    fn positive(&self, x: f64, field: &str) -> Res<f64> {
        if x.is_finite() && x > 0.0 {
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
    let network = raw.network.unwrap_or_else(|| "network55".to_string());
    let mut scenario = if preset::builtin(&network).is_some() {
        preset::load_builtin(&network)?
    } else {
        let p = Path::new(&network);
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
        preset::load(&full)?
    };

    // [grid]
    let grid = raw
        .grid
        .ok_or_else(|| v.missing("grid", "a [grid] table with level"))?;
    if let Some(r) = &grid.rule {
        if r != "gauss-patterson" {
            return Err(v.invalid(
                "grid.rule",
                format!("\"{r}\""),
                "\"gauss-patterson\" (nested levels)",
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

    // [pce]
    let order = raw
        .pce
        .and_then(|p| p.order)
        .ok_or_else(|| v.missing("pce.order", "the total order of the polynomial chaos"))?;
    if order > 10 {
        return Err(v.invalid("pce.order", order.to_string(), "0..=10"));
    }

    // [output]
    let (quantities, waveform_samples) = match raw.output {
        None => (Qoi::ALL.to_vec(), 64),
        Some(o) => {
            let q = match o.quantities {
                None => Qoi::ALL.to_vec(),
                Some(names) => {
                    let mut qs = Vec::new();
                    for (i, n) in names.iter().enumerate() {
                        let q = Qoi::from_name(n).ok_or_else(|| {
                            v.invalid(
                                &format!("output.quantities[{i}]"),
                                format!("\"{n}\""),
                                "one of p_mean, pp, ad, rm, af",
                            )
                        })?;
                        if qs.contains(&q) {
                            return Err(v.invalid(
                                &format!("output.quantities[{i}]"),
                                format!("\"{n}\""),
                                "each quantity once",
                            ));
                        }
                        qs.push(q);
                    }
                    if qs.is_empty() {
                        return Err(v.invalid(
                            "output.quantities",
                            "[]",
                            "at least one of p_mean, pp, ad, rm, af",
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
            (q, w)
        }
    };

    // [solver]
    if let Some(s) = raw.solver {
        let cfg = &mut scenario.solver;
        if let Some(o) = s.order {
            if !(1..=8).contains(&o) {
                return Err(v.invalid("solver.order", o.to_string(), "1..=8"));
            }
            cfg.order = o;
        }
        if let Some(x) = s.elements_per_m {
            cfg.elements_per_m = v.positive(x, "solver.elements_per_m")?;
        }
        if let Some(x) = s.cfl {
            cfg.cfl = v.positive(x, "solver.cfl")?;
        }
        if let Some(x) = s.periodic_tolerance {
            cfg.periodic_tolerance = v.positive(x, "solver.periodic_tolerance")?;
        }
        if let Some(n) = s.max_cycles {
            if n == 0 {
                return Err(v.invalid("solver.max_cycles", "0", "at least 1"));
            }
            cfg.max_cycles = n;
        }
        if let Some(n) = s.samples_per_cycle {
            if n < 8 {
                return Err(v.invalid("solver.samples_per_cycle", n.to_string(), "at least 8"));
            }
            cfg.samples_per_cycle = n;
        }
        if let Some(i) = s.init {
            cfg.init = i;
        }
        if let Some(l) = s.lts_levels {
            cfg.lts_levels = l;
        }
        if let Some(a) = s.accelerate {
            cfg.accelerate = a;
        }
    }

    let stevens_n = match &scenario.inflow {
        Inflow::Stevens(s) => s.n,
        _ => Stevens::DEFAULT_N,
    };

    // [field]
    let n_kl = raw
        .input
        .iter()
        .filter(|i| i.parameter.as_deref() == Some("kl_mode"))
        .count();
    let field = raw
        .field
        .map(|f| field(&v, f, &scenario.network, n_kl > 0))
        .transpose()?;

    // [[input]]
    if raw.input.is_empty() {
        return Err(v.missing("input", "at least one [[input]] table"));
    }
    let mut inputs: Vec<Input> = Vec::new();
    for (i, r) in raw.input.into_iter().enumerate() {
        let at = |f: &str| format!("input[{i}].{f}");
        let name = r
            .name
            .clone()
            .ok_or_else(|| v.missing(&at("name"), "a short name (e.g. \"T\")"))?;
        if inputs.iter().any(|x| x.name == name) {
            return Err(v.invalid(
                &at("name"),
                format!("\"{name}\""),
                "a name no other input has",
            ));
        }
        let pname = r.parameter.clone().ok_or_else(|| {
            v.missing(
                &at("parameter"),
                "one of period_s, q_mean_ml_s, q_max_ml_s, c0_m_s, kl_mode",
            )
        })?;
        let parameter = match pname.as_str() {
            "period_s" => Parameter::Period,
            "q_mean_ml_s" => Parameter::QMean,
            "q_max_ml_s" => Parameter::QMax,
            "c0_m_s" => {
                let id = r.artery.ok_or_else(|| {
                    v.missing(&at("artery"), "the id of the artery whose c0 varies")
                })?;
                let vessel = scenario.network.index_of(id).ok_or_else(|| {
                    v.invalid(
                        &at("artery"),
                        id.to_string(),
                        format!("an artery id of network `{}`", scenario.network.name),
                    )
                })?;
                if field
                    .as_ref()
                    .is_some_and(|f| f.applied && f.arteries.contains(&id))
                {
                    return Err(v.invalid(
                        &at("artery"),
                        id.to_string(),
                        "an artery outside the applied [field] path",
                    ));
                }
                Parameter::C0 { vessel, id }
            }
            "kl_mode" => {
                let f = field
                    .as_ref()
                    .ok_or_else(|| v.missing("field", "a [field] table for kl_mode inputs"))?;
                let m = r
                    .mode
                    .ok_or_else(|| v.missing(&at("mode"), "the KL mode number (1-based)"))?;
                if !(1..=f.modes).contains(&m) {
                    return Err(v.invalid(
                        &at("mode"),
                        m.to_string(),
                        format!("1..={} (field.modes)", f.modes),
                    ));
                }
                if inputs
                    .iter()
                    .any(|x| x.parameter == Parameter::KlMode { mode: m - 1 })
                {
                    return Err(v.invalid(&at("mode"), m.to_string(), "each mode once"));
                }
                Parameter::KlMode { mode: m - 1 }
            }
            other => {
                return Err(v.invalid(
                    &at("parameter"),
                    format!("\"{other}\""),
                    "one of period_s, q_mean_ml_s, q_max_ml_s, c0_m_s, kl_mode",
                ))
            }
        };
        if matches!(
            parameter,
            Parameter::Period | Parameter::QMean | Parameter::QMax
        ) && inputs.iter().any(|x| x.parameter == parameter)
        {
            return Err(v.invalid(
                &at("parameter"),
                format!("\"{pname}\""),
                "each inflow parameter once",
            ));
        }
        if matches!(
            parameter,
            Parameter::Period | Parameter::QMean | Parameter::QMax
        ) && !matches!(scenario.inflow, Inflow::Stevens(_))
        {
            return Err(v.invalid(&at("parameter"), format!("\"{pname}\""), format!("inflow inputs need a network preset with a Stevens inflow (`{network}` has another kind)")));
        }
        let distribution = match &parameter {
            Parameter::KlMode { .. } => {
                if r.min.is_some()
                    || r.max.is_some()
                    || r.mean.is_some()
                    || r.std.is_some()
                    || r.half_width_percent.is_some()
                    || r.match_field.is_some()
                {
                    return Err(v.invalid(
                        &at("mean"),
                        "a distribution",
                        "no distribution fields: KL variables are U(-sqrt 3, sqrt 3)",
                    ));
                }
                Distribution::unit_uniform()
            }
            Parameter::C0 { id, .. } if r.match_field == Some(true) => {
                let f = field
                    .as_ref()
                    .ok_or_else(|| v.missing("field", "a [field] table for match_field = true"))?;
                let k = f.arteries.iter().position(|a| a == id).ok_or_else(|| {
                    v.invalid(
                        &at("artery"),
                        id.to_string(),
                        format!(
                            "an artery of field.arteries {:?} (match_field = true)",
                            f.arteries
                        ),
                    )
                })?;
                if r.min.is_some()
                    || r.max.is_some()
                    || r.mean.is_some()
                    || r.std.is_some()
                    || r.half_width_percent.is_some()
                {
                    return Err(v.invalid(
                        &at("match_field"),
                        "true",
                        "match_field alone, without min/max/mean/std",
                    ));
                }
                let (m, s) = f.artery_average(k);
                Distribution::uniform_mean_std(m, s)
                    .map_err(|e| v.invalid(&at("match_field"), "true", e.to_string()))?
            }
            _ => distribution(&v, &r, i)?,
        };
        let (lo, _) = distribution.support();
        if !matches!(parameter, Parameter::KlMode { .. }) && !(lo > 0.0) {
            return Err(v.invalid(
                &at("min"),
                num(lo),
                format!("a lower bound > 0 ({pname} must stay positive at every grid point)"),
            ));
        }
        inputs.push(Input {
            name,
            parameter,
            distribution,
        });
    }
    if let Some(f) = &field {
        if f.applied {
            for m in 0..f.modes {
                if !inputs
                    .iter()
                    .any(|x| x.parameter == Parameter::KlMode { mode: m })
                {
                    return Err(v.missing(
                        "input",
                        &format!(
                            "a kl_mode input with mode = {} (field.modes = {})",
                            m + 1,
                            f.modes
                        ),
                    ));
                }
            }
        }
    }
    // The worst inflow corner must admit a Stevens phase.
    let base = match &scenario.inflow {
        Inflow::Stevens(s) => Some(s.clone()),
        _ => None,
    };
    if let Some(b) = base {
        let range = |p: &Parameter, nominal: f64| {
            inputs
                .iter()
                .find(|x| &x.parameter == p)
                .map_or((nominal, nominal), |x| x.distribution.support())
        };
        let (_, qmean_hi) = range(&Parameter::QMean, b.q_mean * 1e6);
        let (qmax_lo, _) = range(&Parameter::QMax, b.q_max * 1e6);
        if let Err(e) = Stevens::new(b.period_s, qmean_hi * 1e-6, qmax_lo * 1e-6, b.n) {
            return Err(v.invalid(
                "input (q_mean_ml_s, q_max_ml_s)",
                format!(
                    "largest Qmean {} ml/s with smallest Qmax {} ml/s",
                    num(qmean_hi),
                    num(qmax_lo)
                ),
                format!("ranges for which every grid point has a Stevens phase: {e}"),
            ));
        }
    }
    if SparseGrid::count(inputs.len(), max_level, crate::uq::Rule::GaussPatterson) > 1_000_000 {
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

fn distribution(v: &V<'_>, r: &RawInput, i: usize) -> Res<Distribution> {
    let at = |f: &str| format!("input[{i}].{f}");
    let d = match (r.min, r.max, r.mean, r.std, r.half_width_percent) {
        (Some(a), Some(b), None, None, None) => {
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(v.invalid(&at("max"), num(b), format!("a finite number > min = {}", num(a))));
            }
            Distribution::uniform(a, b)
        }
        (None, None, Some(m), Some(s), None) => {
            v.positive(s, &at("std"))?;
            Distribution::uniform_mean_std(m, s)
        }
        (None, None, Some(m), None, Some(h)) => {
            let h = v.positive(h, &at("half_width_percent"))?;
            let half = (m * h / 100.0).abs();
            Distribution::uniform(m - half, m + half)
        }
        _ => {
            return Err(v.invalid(&at("min"), "an incomplete or over-specified distribution", "exactly one of: min + max, mean + std, mean + half_width_percent (or match_field = true for c0_m_s)"))
        }
    };
    d.map_err(|e| v.invalid(&at("mean"), r.mean.map_or("?".into(), num), e.to_string()))
}

fn field(v: &V<'_>, f: RawField, net: &Network, applied: bool) -> Res<C0Field> {
    let ids = f.arteries.ok_or_else(|| {
        v.missing(
            "field.arteries",
            "the artery ids along the path, proximal first",
        )
    })?;
    if ids.is_empty() {
        return Err(v.invalid("field.arteries", "[]", "at least one artery id"));
    }
    let mut vessels: Vec<VesselIdx> = Vec::new();
    for (k, &id) in ids.iter().enumerate() {
        let vi = net.index_of(id).ok_or_else(|| {
            v.invalid(
                &format!("field.arteries[{k}]"),
                id.to_string(),
                format!("an artery id of network `{}`", net.name),
            )
        })?;
        if let Some(&prev) = vessels.last() {
            let ok = match (net.vessels[prev].end, net.vessels[vi].start) {
                (End::Junction(a), Start::Junction(b)) => a == b,
                _ => false,
            };
            if !ok {
                return Err(v.invalid(&format!("field.arteries[{k}]"), id.to_string(), format!("an artery starting at the junction where artery {} ends (the path must be contiguous)", ids[k - 1])));
            }
        }
        vessels.push(vi);
    }
    let rho = net.blood.rho;
    let mut starts = Vec::new();
    let mut s = 0.0;
    for &vi in &vessels {
        starts.push(s);
        s += net.vessels[vi].length_m;
    }
    let length = s;
    let (mean_s, mean_c0) = match f.mean.unwrap_or(RawMean::Named("nominal".into())) {
        RawMean::Named(n) if n == "nominal" => {
            let xs: Vec<f64> = vessels
                .iter()
                .zip(&starts)
                .map(|(&vi, &s0)| s0 + 0.5 * net.vessels[vi].length_m)
                .collect();
            let cs: Vec<f64> = vessels
                .iter()
                .map(|&vi| net.vessels[vi].c0_at(0.5 * net.vessels[vi].length_m, rho))
                .collect();
            (xs, cs)
        }
        RawMean::Named(n) => {
            return Err(v.invalid(
                "field.mean",
                format!("\"{n}\""),
                "\"nominal\" or a table { s_m = [..], c0_m_s = [..] }",
            ))
        }
        RawMean::Table { s_m, c0_m_s } => {
            if s_m.len() != c0_m_s.len() || s_m.is_empty() {
                return Err(v.invalid(
                    "field.mean.c0_m_s",
                    format!("{} values", c0_m_s.len()),
                    format!("as many values as field.mean.s_m ({})", s_m.len()),
                ));
            }
            if s_m.windows(2).any(|w| !(w[1] > w[0])) {
                return Err(v.invalid(
                    "field.mean.s_m",
                    format!("{s_m:?}"),
                    "strictly increasing path coordinates [m]",
                ));
            }
            if let Some(c) = c0_m_s.iter().find(|c| !(**c > 0.0)) {
                return Err(v.invalid("field.mean.c0_m_s", num(*c), "wave speeds > 0 m/s"));
            }
            (s_m, c0_m_s)
        }
    };
    let mu = |s: f64| crate::network::interp_linear(&mean_s, &mean_c0, s);
    let p0 = f.sigma_start_percent.ok_or_else(|| {
        v.missing(
            "field.sigma_start_percent",
            "sigma at the proximal end, % of the local mean",
        )
    })?;
    let p1 = f.sigma_end_percent.ok_or_else(|| {
        v.missing(
            "field.sigma_end_percent",
            "sigma at the distal end, % of the local mean",
        )
    })?;
    for (x, name) in [
        (p0, "field.sigma_start_percent"),
        (p1, "field.sigma_end_percent"),
    ] {
        if !(0.0..100.0).contains(&x) {
            return Err(v.invalid(name, num(x), "a percentage in [0, 100)"));
        }
    }
    let corr = match (f.correlation_length_m, f.correlation_length_fraction) {
        (Some(c), None) => v.positive(c, "field.correlation_length_m")?,
        (None, Some(fr)) => v.positive(fr, "field.correlation_length_fraction")? * length,
        _ => {
            return Err(v.invalid(
                "field.correlation_length_m",
                "both or neither of correlation_length_m / correlation_length_fraction",
                "exactly one of them",
            ))
        }
    };
    let kernel = match f.kernel.as_deref().unwrap_or("gaussian") {
        "gaussian" => Kernel::Gaussian { corr_length: corr },
        "exponential" => Kernel::Exponential { corr_length: corr },
        k => {
            return Err(v.invalid(
                "field.kernel",
                format!("\"{k}\""),
                "\"gaussian\" or \"exponential\"",
            ))
        }
    };
    let modes = f
        .modes
        .ok_or_else(|| v.missing("field.modes", "the number of KL modes kept"))?;
    let nodes = f.nystrom_nodes.unwrap_or(200);
    if !(1..=2000).contains(&nodes) {
        return Err(v.invalid("field.nystrom_nodes", nodes.to_string(), "1..=2000"));
    }
    if !(1..=nodes.min(20)).contains(&modes) {
        return Err(v.invalid(
            "field.modes",
            modes.to_string(),
            format!("1..={}", nodes.min(20)),
        ));
    }
    let spacing = f.table_spacing_m.unwrap_or(0.01);
    if !(spacing.is_finite() && spacing > 0.0 && spacing <= length) {
        return Err(v.invalid(
            "field.table_spacing_m",
            num(spacing),
            format!("a spacing in (0, {}] m (the path length)", num(length)),
        ));
    }
    let kl = KarhunenLoeve::new(kernel, 0.0, length, nodes)
        .map_err(|e| v.invalid("field", "the KL expansion", e.to_string()))?;
    let sigma0 = p0 / 100.0 * mu(0.0);
    let sigma1 = p1 / 100.0 * mu(length);
    let sigma = |s: f64| sigma0 + (s / length).clamp(0.0, 1.0) * (sigma1 - sigma0);
    let lambdas: Vec<f64> = kl
        .eigenvalues()
        .iter()
        .take(modes)
        .map(|l| l.max(0.0).sqrt())
        .collect();
    let mut tables = Vec::new();
    let bound = 3f64.sqrt();
    for (k, &vi) in vessels.iter().enumerate() {
        let l = net.vessels[vi].length_m;
        let n = ((l / spacing).ceil() as usize).max(1);
        let x_m: Vec<f64> = (0..=n).map(|j| l * j as f64 / n as f64).collect();
        let ss: Vec<f64> = x_m.iter().map(|x| starts[k] + x).collect();
        let mus: Vec<f64> = ss.iter().map(|&s| mu(s)).collect();
        let sig: Vec<f64> = ss.iter().map(|&s| sigma(s)).collect();
        let scaled: Vec<Vec<f64>> = (0..modes)
            .map(|i| {
                ss.iter()
                    .map(|&s| lambdas[i] * kl.eigenfunction(i, s))
                    .collect()
            })
            .collect();
        if applied {
            for j in 0..ss.len() {
                let amp: f64 = (0..modes).map(|i| scaled[i][j].abs()).sum::<f64>();
                let low = mus[j] - bound * sig[j] * amp;
                if !(low > 0.0) {
                    return Err(v.invalid("field.sigma_start_percent", num(p0), format!("a sigma profile that keeps c0 > 0 for every xi in [-sqrt 3, sqrt 3]^{modes}: at s = {:.3} m (artery {}) c0 can reach {:.3} m/s", ss[j], ids[k], low)));
                }
            }
        }
        tables.push(FieldTable {
            vessel: vi,
            x_m,
            mu: mus,
            sigma: sig,
            scaled_modes: scaled,
        });
    }
    Ok(C0Field {
        arteries: ids,
        vessels,
        starts_m: starts,
        length_m: length,
        mean_s_m: mean_s,
        mean_c0_m_s: mean_c0,
        sigma_start_m_s: sigma0,
        sigma_end_m_s: sigma1,
        corr_length_m: corr,
        modes,
        kl,
        table_spacing_m: spacing,
        applied,
        tables,
    })
}

fn syntax_error(origin: &str, text: &str, e: &toml::de::Error) -> CaseError {
    let (line, column) = match e.span() {
        Some(span) => {
            let start = span.start.min(text.len());
            let before = &text[..start];
            let line = before.matches('\n').count() + 1;
            let line_start = before.rfind('\n').map_or(0, |i| i + 1);
            (line, text[line_start..start].chars().count() + 1)
        }
        None => (0, 0),
    };
    PresetError::Syntax {
        origin: origin.to_string(),
        line,
        column,
        message: e.message().trim().to_string(),
    }
}
