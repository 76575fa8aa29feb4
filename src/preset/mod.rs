//! Preset files: TOML descriptions of a network, its inflow and the solver settings, validated
//! once into the model types ([`Network`], [`Inflow`], [`SolverConfig`]).
//!
//! # File format
//!
//! Values are SI, or carry their unit in their name (`length_m`, `a0_m2`, `beta_pa_per_m`,
//! `q_mean_ml_s`, `r1_pa_s_per_m3`, `p_venous_mmhg`, ...); the loader converts at this edge.
//! Unknown keys are errors. A preset holds:
//!
//! ```text
//! name, description, sources = [..], groups = [..], inlet_node (optional, sn/tn style)
//! [blood]    rho_kg_m3, mu_pa_s, zeta
//! [inflow.stevens]  period_s, q_mean_ml_s, q_max_ml_s, n (default 13)
//! [inflow.fourier]  period_s, mean_<u>, amplitude_<u> = [..], phase_rad = [..]
//!                   <u> = m3_s | ml_s | velocity_m_s (the last with inlet_area_m2 or inlet_radius_m)
//! [inflow.table]    t_s = [..], q_m3_s = [..] or q_ml_s = [..], period_s (default: last t)
//! [outlets]  resistance_scale, peripheral_compliance_ml_per_mmhg, p_venous_mmhg  (rule for `rt`)
//! [solver]   order, elements_per_m, quadrature_points, cfl, init, periodic_tolerance,
//!            max_cycles, samples_per_cycle, probes = [{ artery = id, fraction = 0.5 }]
//! [[artery]] id, name, group, length_m,
//!            a0_m2 | (a0_in_m2, a0_out_m2),
//!            beta_pa_per_m | (young_modulus_pa, wall_thickness_m[, poisson_ratio])
//!              | beta_table = { x_m, beta_pa_per_m } | beta_logistic = { beta0_pa_per_m, factor,
//!              x1_m, x2_m, k_per_m },
//!            p_ext_pa (default 0),
//!            topology: parent / daughters (tree style) OR sn / tn node numbers (openBF style),
//!            outlet (terminal vessels only): rt | reflection | (r_pa_s_per_m3[, p_venous_pa])
//!              | (r1_pa_s_per_m3, c_m3_per_pa, r2_pa_s_per_m3[, l_pa_s2_per_m3][, p_venous_pa])
//! ```
//!
//! `young_modulus_pa` + `wall_thickness_m` give `beta = sqrt(pi) E h / ((1 - nu^2) A0)`
//! (nu = `poisson_ratio`, default 1/2, i.e. the `(4/3) sqrt(pi) E h / A0` of Boileau et al. 2015).
//!
//! # Topology
//!
//! Tree style: every artery but the root names its `parent` and/or appears in its parent's
//! `daughters` (both may be given; they must agree). The root is the artery without a parent
//! (the first one in the file if there are several: the others are then disconnected).
//! Node style: `sn`/`tn` are start and end node numbers; the inlet is `inlet_node`, by default
//! the smallest node number at which vessels start but none ends, and exactly one vessel must
//! start there. Nodes with vessels in and out are junctions (any number of each, so merging is
//! allowed); nodes where exactly one vessel ends and none starts are outlets. Vessels are put in
//! topological order (Kahn's algorithm, ties broken by file order).
//!
//! # Outlets derived from a reflection coefficient (`rt`, network55)
//!
//! ```text
//! c0  = sqrt(beta sqrt(A0) / (2 rho)),   Z0 = rho c0 / A0      (terminal segment, at x = L)
//! R_T = Z0 (1 + rt) / (1 - rt)
//! R1  = Z0,   R2 = s R_T - Z0  (> 0 required),   s = resistance_scale
//! C_k = C_periph (1 / R_T,k) / sum_j (1 / R_T,j) (shared in proportion to flow)
//! p_venous = p_venous_mmhg
//! ```
//!
//! # Outlets given explicitly
//!
//! ```text
//! r_pa_s_per_m3 = R                   resistance: p - p_venous = R Q
//! r1_pa_s_per_m3 = R1, c_m3_per_pa = C, r2_pa_s_per_m3 = R2
//!                                      RCR windkessel: Q = (p - p_C)/R1,
//!                                      C dp_C/dt = Q - (p_C - p_venous)/R2
//!   + l_pa_s2_per_m3 = L               four-element windkessel (Stergiopulos et al. 1999):
//!                                      L parallel to R1, Q = Q_L + (p - p_C)/R1,
//!                                      L dQ_L/dt = p - p_C; steady resistance R2 alone
//! ```
//! Every value must be positive (R, R1, R2 [Pa s/m^3], C [m^3/Pa], L [Pa s^2/m^3]);
//! `p_venous_pa` defaults to the `[outlets]` rule's venous pressure, else 0.
//!
//! `reflection = Rt` is a pure reflection outlet instead
//! ([`Outlet::Reflection`](crate::network::Outlet::Reflection)).

mod artery;
mod benchmarks;
pub mod budget;
mod inflow;
mod layout;
mod outlets;
mod raw;
mod solver;
mod topology;
mod validate;

pub use benchmarks::{
    benchmark_inflow_samples, benchmark_reference, BenchmarkReference, DrReference,
    BENCHMARK_REFERENCES,
};

use crate::inflow::{Inflow, InflowError};
use crate::network::{Network, NetworkError, VesselIdx};
use crate::solver::SolverConfig;
use std::path::Path;
use validate::Validator;

pub use layout::{layout_for, layout_of, parse_layout, Layout, LayoutSource, JOIN_TOLERANCE};
pub use solver::{ProbeSetting, SettingError, SolverSettings};
pub use validate::printable;

// ---------------------------------------------------------------------------------------------
// Public types
// ---------------------------------------------------------------------------------------------

/// A validated preset: everything a run needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// Where the data come from (free text, one source a line).
    pub sources: Vec<String>,
    pub network: Network,
    pub inflow: Inflow,
    pub solver: SolverConfig,
    /// The `[outlets]` derivation rule, when the preset has one (as applied to `rt` terminals).
    pub outlet_rule: Option<OutletRule>,
    /// FNV-1a 64 of the preset text this scenario was parsed from ([`fnv1a64`]): a study's
    /// manifest keeps it, so that a store is never resumed on a network preset that changed
    /// (a new program version's built-in, an edited file) without a word.
    pub text_hash: u64,
}

/// The network-wide rule that turns terminal reflection coefficients into windkessels.
#[derive(Clone, Debug, PartialEq)]
pub struct OutletRule {
    /// Factor s on the resistances `R_T` implied by the reflection coefficients.
    pub resistance_scale: f64,
    /// Total peripheral compliance [m^3/Pa], shared between the derived terminals.
    pub peripheral_compliance_m3_per_pa: f64,
    /// Venous pressure [Pa].
    pub p_venous_pa: f64,
}

/// New values for a scenario's Stevens inflow, SI (s, m^3/s); `None` keeps the current value.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StevensEdit {
    pub period_s: Option<f64>,
    pub q_mean_m3_s: Option<f64>,
    pub q_max_m3_s: Option<f64>,
}

impl StevensEdit {
    /// Whether the edit changes anything.
    pub fn is_empty(&self) -> bool {
        self.period_s.is_none() && self.q_mean_m3_s.is_none() && self.q_max_m3_s.is_none()
    }
}

/// Why a scenario edit was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    #[error("T, Qmean and Qmax apply to Stevens inflows; preset `{preset}` has another inflow")]
    NotStevens { preset: String },
    /// The new (T, Qmean, Qmax) give no Stevens inflow (a value out of range, or no phase).
    #[error("inflow (T, Qmean, Qmax): {0}")]
    Inflow(#[source] InflowError),
    #[error("preset `{preset}` has no group named `{group}`")]
    NoGroup { preset: String, group: String },
    #[error(transparent)]
    Network(#[from] NetworkError),
}

impl Scenario {
    /// Rebuilds the Stevens inflow with new (T, Qmean, Qmax), keeping its exponent n
    /// ([`crate::inflow::Stevens::with_values`]). The one way every front end edits the inflow.
    pub fn set_stevens(&mut self, edit: StevensEdit) -> Result<(), EditError> {
        let Inflow::Stevens(st) = &self.inflow else {
            return Err(EditError::NotStevens {
                preset: self.name.clone(),
            });
        };
        let new = st
            .with_values(edit.period_s, edit.q_mean_m3_s, edit.q_max_m3_s)
            .map_err(EditError::Inflow)?;
        self.inflow = Inflow::Stevens(new);
        Ok(())
    }

    /// Multiplies beta by `factor` (> 0) along each of `vessels` ([`Network::scale_beta`]).
    pub fn scale_beta(&mut self, vessels: &[VesselIdx], factor: f64) -> Result<(), EditError> {
        Ok(self.network.scale_beta(vessels, factor)?)
    }

    /// The vessels of group `name` (case-insensitive; e.g. `aorta`).
    pub fn group_vessels(&self, name: &str) -> Result<Vec<VesselIdx>, EditError> {
        self.network
            .group_vessels(name)
            .ok_or_else(|| EditError::NoGroup {
                preset: self.name.clone(),
                group: name.to_string(),
            })
    }

    /// Sets the wave speed at rest of `vessel` to `c0` [m/s] all along it ([`Network::set_c0`]).
    pub fn set_c0(&mut self, vessel: VesselIdx, c0: f64) -> Result<(), EditError> {
        Ok(self.network.set_c0(vessel, c0)?)
    }

    /// The nominal mean pressure [Pa] `R_T * mean(Q_inlet) + p_venous` of the windkessel start
    /// (Brault et al. 2017, eq. A_init). `None` if the network has an outlet without a steady
    /// resistance, or outlets with different venous pressures.
    pub fn nominal_mean_pressure_pa(&self) -> Option<f64> {
        let r = self.network.total_resistance()?;
        let mut pv = None;
        for p_venous in self
            .network
            .outlets
            .iter()
            .filter_map(|(_, o)| o.venous_pressure())
        {
            match pv {
                None => pv = Some(p_venous),
                Some(p) if p == p_venous => {}
                Some(_) => return None,
            }
        }
        Some(r * self.inflow.mean() + pv.unwrap_or(0.0))
    }
}

/// What is wrong with a topology.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TopologyError {
    /// Two arteries share an id.
    DuplicateId,
    /// A parent or daughter id that no artery has.
    UnknownVessel,
    /// `parent` and `daughters` disagree, or tree and node styles are mixed.
    Inconsistent,
    /// The vessels form a cycle.
    Cycle,
    /// A vessel is not reached from the inlet.
    Disconnected,
    /// No inlet, or more than one vessel starting at it.
    Inlet,
    /// Several vessels end at a node where none starts.
    MergingOutlet,
}

/// Why a preset could not be loaded. Every variant names the file (`origin`); the validation
/// variants name the field path (e.g. `artery[id=12].length_m`), the value and what is allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PresetError {
    #[error("{origin}: cannot read the preset: {message}")]
    Io { origin: String, message: String },
    /// TOML syntax error, unknown key or wrong type (toml's message, 1-based line and column).
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax {
        origin: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{origin}: {field} is missing: expected {expected}")]
    Missing {
        origin: String,
        field: String,
        expected: String,
    },
    #[error("{origin}: {field} = {value} is not allowed: {allowed}")]
    Invalid {
        origin: String,
        field: String,
        value: String,
        allowed: String,
    },
    #[error("{origin}: {field} = {value}: {problem}")]
    Topology {
        origin: String,
        kind: TopologyError,
        field: String,
        value: String,
        problem: String,
    },
    #[error("{origin}: {field}: {source}")]
    Inflow {
        origin: String,
        field: String,
        #[source]
        source: InflowError,
    },
    #[error("there is no built-in preset `{name}`; the built-in presets are: {known}")]
    UnknownBuiltin { name: String, known: String },
}

// ---------------------------------------------------------------------------------------------
// Built-in presets and benchmark reference data
// ---------------------------------------------------------------------------------------------

const BUILTIN_FILES: &[(&str, &str)] = &[
    ("network55", include_str!("../../presets/network55.toml")),
    (
        "network55-paper-beta",
        include_str!("../../presets/network55-paper-beta.toml"),
    ),
    (
        "boileau-aortic-bifurcation",
        include_str!("../../presets/benchmarks/aortic_bifurcation/preset.toml"),
    ),
    (
        "boileau-common-carotid",
        include_str!("../../presets/benchmarks/common_carotid/preset.toml"),
    ),
    (
        "boileau-upper-thoracic-aorta",
        include_str!("../../presets/benchmarks/upper_thoracic_aorta/preset.toml"),
    ),
    (
        "adan56",
        include_str!("../../presets/benchmarks/adan56/preset.toml"),
    ),
    ("stent", include_str!("../../presets/stent.toml")),
];

/// The network a case, `run`, `scan` and the workbench use when none is named: the 55-artery
/// table with its beta as printed. It reproduces more of Brault et al.'s findings than the
/// physiological `network55-paper-beta` — among them the wave-timing ones (the lower-aortic PP
/// minimum at 65-70 bpm, carotid PP anticorrelated with T, the RM-T correlation falling along
/// the aorta), which pin the wave speed — at the price of a low aortic-root PP (16 mmHg): see
/// docs/paper_comparison.md and the README ("Which network").
pub const DEFAULT_NETWORK: &str = "network55";

/// Names of the built-in presets (embedded in the binary).
pub const BUILTIN: &[&str] = &[
    "network55",
    "network55-paper-beta",
    "boileau-aortic-bifurcation",
    "boileau-common-carotid",
    "boileau-upper-thoracic-aorta",
    "adan56",
    "stent",
];

/// The TOML text of a built-in preset.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN_FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

/// Loads a built-in preset by name.
pub fn load_builtin(name: &str) -> Result<Scenario, PresetError> {
    let text = builtin(name).ok_or_else(|| PresetError::UnknownBuiltin {
        name: name.to_string(),
        known: BUILTIN.join(", "),
    })?;
    parse(text, &format!("builtin:{name}"))
}

/// Loads `name_or_path`: a built-in preset name, or else a file path.
pub fn resolve(name_or_path: &str) -> Result<Scenario, PresetError> {
    if builtin(name_or_path).is_some() {
        load_builtin(name_or_path)
    } else if !Path::new(name_or_path).exists() && !name_or_path.contains(['/', '.']) {
        // Neither a built-in nor a file: say which names exist.
        Err(PresetError::UnknownBuiltin {
            name: name_or_path.to_string(),
            known: BUILTIN.join(", "),
        })
    } else {
        load(Path::new(name_or_path))
    }
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

/// Reads and validates a preset file. Errors name the file as given.
pub fn load(path: &Path) -> Result<Scenario, PresetError> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| PresetError::Io {
        origin: origin.clone(),
        message: e.to_string(),
    })?;
    let text = utf8_text(bytes, &origin)?;
    parse(&text, &origin)
}

/// The bytes of file `origin` as text; a byte sequence that is not UTF-8 is a syntax error at
/// its line and column (TOML files are UTF-8), naming the byte.
pub fn utf8_text(bytes: Vec<u8>, origin: &str) -> Result<String, PresetError> {
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let at = e.utf8_error().valid_up_to();
        // Everything before `at` is valid UTF-8.
        let before = String::from_utf8_lossy(&bytes[..at]);
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        PresetError::Syntax {
            origin: origin.to_string(),
            line,
            column,
            message: format!(
                "byte 0x{:02x} is not UTF-8 text (the file must be UTF-8 encoded TOML)",
                bytes.get(at).copied().unwrap_or(0)
            ),
        }
    })
}

/// Parses and validates preset text; `origin` is the file name shown in errors.
pub fn parse(text: &str, origin: &str) -> Result<Scenario, PresetError> {
    let raw: raw::RawPreset = toml::from_str(text).map_err(|e| syntax_error(origin, text, &e))?;
    Validator { origin }.scenario(raw, fnv1a64(text.as_bytes()))
}

/// FNV-1a 64-bit hash (stable across platforms and versions): the identity of a preset's text
/// (a case's in a study manifest, and the network's it runs on).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// A toml error as a [`PresetError::Syntax`]: 1-based line and column, and the offending line.
pub(crate) fn syntax_error(origin: &str, text: &str, e: &toml::de::Error) -> PresetError {
    let (line, column, snippet) = match e.span() {
        Some(span) => {
            let start = span.start.min(text.len());
            let before = &text[..start];
            let line = before.matches('\n').count() + 1;
            let line_start = before.rfind('\n').map_or(0, |i| i + 1);
            let column = text[line_start..start].chars().count() + 1;
            let line_end = text[line_start..]
                .find('\n')
                .map_or(text.len(), |i| line_start + i);
            (
                line,
                column,
                text[line_start..line_end].trim_end().to_string(),
            )
        }
        None => (0, 0, String::new()),
    };
    let mut message = e.message().trim().to_string();
    if !snippet.is_empty() {
        message.push_str(&format!(" (at `{snippet}`)"));
    }
    PresetError::Syntax {
        origin: origin.to_string(),
        line,
        column,
        message,
    }
}

/// A [`SettingError`] of a file's solver table as a preset error: `origin` names the file,
/// `prefix` the table (`"solver."`).
pub fn setting_error(origin: &str, prefix: &str, e: SettingError) -> PresetError {
    match e {
        SettingError::Invalid {
            field,
            value,
            allowed,
        } => PresetError::Invalid {
            origin: origin.to_string(),
            field: format!("{prefix}{field}"),
            value,
            allowed,
        },
        SettingError::Missing { field, expected } => PresetError::Missing {
            origin: origin.to_string(),
            field: format!("{prefix}{field}"),
            expected,
        },
    }
}
