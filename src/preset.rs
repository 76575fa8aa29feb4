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
//!            outlet (terminal vessels only): rt | reflection | (r1_pa_s_per_m3, c_m3_per_pa,
//!              r2_pa_s_per_m3[, p_venous_pa])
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
//! `reflection = Rt` is a pure reflection outlet instead ([`Outlet::Reflection`]).

use crate::inflow::{Fourier, Inflow, InflowError, Stevens, Table};
use crate::network::{
    Blood, End, Group, Junction, Network, Outlet, Start, Stiffness, Vessel, VesselIdx,
};
use crate::solver::{InitialState, Probe, SolverConfig};
use crate::units::{mls_to_m3s, mmhg_to_pa, PA_PER_MMHG};
use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet, BinaryHeap, HashMap};
use std::fmt::Display;
use std::path::Path;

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

impl Scenario {
    /// The nominal mean pressure [Pa] `R_T * mean(Q_inlet) + p_venous` of the windkessel start
    /// (Brault et al. 2017, eq. A_init). `None` if the network has an outlet without a steady
    /// resistance, or outlets with different venous pressures.
    pub fn nominal_mean_pressure_pa(&self) -> Option<f64> {
        let r = self.network.total_resistance()?;
        let mut pv = None;
        for (_, o) in &self.network.outlets {
            if let Outlet::Windkessel { p_venous, .. } = o {
                match pv {
                    None => pv = Some(*p_venous),
                    Some(p) if p == *p_venous => {}
                    Some(_) => return None,
                }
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
    ("network55", include_str!("../presets/network55.toml")),
    (
        "boileau-aortic-bifurcation",
        include_str!("../presets/benchmarks/aortic_bifurcation/preset.toml"),
    ),
    (
        "boileau-common-carotid",
        include_str!("../presets/benchmarks/common_carotid/preset.toml"),
    ),
    (
        "boileau-upper-thoracic-aorta",
        include_str!("../presets/benchmarks/upper_thoracic_aorta/preset.toml"),
    ),
    (
        "adan56",
        include_str!("../presets/benchmarks/adan56/preset.toml"),
    ),
    ("stent", include_str!("../presets/stent.toml")),
];

/// Names of the built-in presets (embedded in the binary).
pub const BUILTIN: &[&str] = &[
    "network55",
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

/// How the `dr_m` column of a reference file is defined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrReference {
    /// `r - min over the cycle of r` (the 3D results).
    CycleMinimum,
    /// `r - r0`, r0 the radius at the reference pressure p0 (the 1D FV results).
    ReferenceRadius,
}

/// One reference waveform of a benchmark, embedded in the binary.
///
/// The CSV has one header row; its first four columns are always
/// `time_s, p_Pa, Q_m3_per_s, dr_m` (s, Pa, m^3/s, m), one periodic cycle starting at the
/// inflow's phase 0 (except as `time_shift_s` says). Some files carry more columns
/// (`dP_in_minus_out_Pa`, `time_original_s`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BenchmarkReference {
    /// The built-in preset the reference belongs to.
    pub case: &'static str,
    /// `aorta_mid`, `aorta_junction`, `iliac_mid`, or `mid`.
    pub location: &'static str,
    /// `3D` (Xiao et al., 3D FSI) or `FV1D` (the 1D finite-volume scheme of Boileau et al.).
    pub source: &'static str,
    /// Artery id and fraction of its length where the reference was recorded.
    pub artery_id: u32,
    pub fraction: f64,
    pub dr: DrReference,
    /// The sample at time t corresponds to inflow phase `t + time_shift_s` (mod T).
    pub time_shift_s: f64,
    /// File name inside the case's folder under `presets/benchmarks/`.
    pub file: &'static str,
    /// The CSV text.
    pub csv: &'static str,
}

macro_rules! bench_ref {
    ($case:expr, $dir:literal, $loc:expr, $src:expr, $id:expr, $frac:expr, $dr:expr, $shift:expr, $file:literal) => {
        BenchmarkReference {
            case: $case,
            location: $loc,
            source: $src,
            artery_id: $id,
            fraction: $frac,
            dr: $dr,
            time_shift_s: $shift,
            file: $file,
            csv: include_str!(concat!("../presets/benchmarks/", $dir, "/", $file)),
        }
    };
}

/// Every embedded reference waveform (Boileau et al. 2015 supplement; see the READMEs in
/// `presets/benchmarks/*/`).
pub const BENCHMARK_REFERENCES: &[BenchmarkReference] = &[
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_mid",
        "3D",
        1,
        0.5,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_aorta_mid.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_junction",
        "3D",
        1,
        1.0,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_aorta_junction.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "iliac_mid",
        "3D",
        2,
        0.5,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_iliac_mid.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_mid",
        "FV1D",
        1,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_aorta_mid.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_junction",
        "FV1D",
        1,
        1.0,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_aorta_junction.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "iliac_mid",
        "FV1D",
        2,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_iliac_mid.csv"
    ),
    bench_ref!(
        "boileau-common-carotid",
        "common_carotid",
        "mid",
        "3D",
        1,
        0.5,
        DrReference::CycleMinimum,
        0.055,
        "ref_3D_mid.csv"
    ),
    bench_ref!(
        "boileau-common-carotid",
        "common_carotid",
        "mid",
        "FV1D",
        1,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_mid.csv"
    ),
    bench_ref!(
        "boileau-upper-thoracic-aorta",
        "upper_thoracic_aorta",
        "mid",
        "3D",
        1,
        0.5,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_mid.csv"
    ),
    bench_ref!(
        "boileau-upper-thoracic-aorta",
        "upper_thoracic_aorta",
        "mid",
        "FV1D",
        1,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_mid.csv"
    ),
];

/// The CSV text of one reference waveform: `case` a built-in preset name, `location` as in
/// [`BenchmarkReference::location`], `source` `3D` or `FV1D`.
/// Columns: `time_s, p_Pa, Q_m3_per_s, dr_m` (then possibly more).
pub fn benchmark_reference(case: &str, location: &str, source: &str) -> Option<&'static str> {
    BENCHMARK_REFERENCES
        .iter()
        .find(|r| r.case == case && r.location == location && r.source == source)
        .map(|r| r.csv)
}

/// The inflow of a Fourier benchmark sampled every 1 ms by the data's authors
/// (`time_s, Q_m3_per_s`), for tests of the embedded series.
pub fn benchmark_inflow_samples(case: &str) -> Option<&'static str> {
    match case {
        "boileau-aortic-bifurcation" => Some(include_str!(
            "../presets/benchmarks/aortic_bifurcation/inflow_fourier_sampled_1ms.csv"
        )),
        "boileau-common-carotid" => Some(include_str!(
            "../presets/benchmarks/common_carotid/inflow_fourier_sampled_1ms.csv"
        )),
        "boileau-upper-thoracic-aorta" => Some(include_str!(
            "../presets/benchmarks/upper_thoracic_aorta/inflow_fourier_sampled_1ms.csv"
        )),
        _ => None,
    }
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

/// Reads and validates a preset file. Errors name the file as given.
pub fn load(path: &Path) -> Result<Scenario, PresetError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| PresetError::Io {
        origin: origin.clone(),
        message: e.to_string(),
    })?;
    parse(&text, &origin)
}

/// Parses and validates preset text; `origin` is the file name shown in errors.
pub fn parse(text: &str, origin: &str) -> Result<Scenario, PresetError> {
    let raw: RawPreset = toml::from_str(text).map_err(|e| syntax_error(origin, text, &e))?;
    Validator { origin }.scenario(raw)
}

fn syntax_error(origin: &str, text: &str, e: &toml::de::Error) -> PresetError {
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

// ---------------------------------------------------------------------------------------------
// Raw (serde) types: the file as written
// ---------------------------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPreset {
    name: Option<String>,
    description: Option<String>,
    #[serde(default)]
    sources: Vec<String>,
    groups: Option<Vec<String>>,
    inlet_node: Option<u32>,
    blood: Option<RawBlood>,
    inflow: Option<RawInflow>,
    outlets: Option<RawOutlets>,
    solver: Option<RawSolver>,
    #[serde(default)]
    artery: Vec<RawArtery>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBlood {
    rho_kg_m3: Option<f64>,
    mu_pa_s: Option<f64>,
    zeta: Option<f64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum RawInflow {
    Stevens(RawStevens),
    Fourier(RawFourier),
    Table(RawTable),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStevens {
    period_s: Option<f64>,
    q_mean_ml_s: Option<f64>,
    q_max_ml_s: Option<f64>,
    n: Option<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFourier {
    period_s: Option<f64>,
    mean_m3_s: Option<f64>,
    amplitude_m3_s: Option<Vec<f64>>,
    mean_ml_s: Option<f64>,
    amplitude_ml_s: Option<Vec<f64>>,
    mean_velocity_m_s: Option<f64>,
    amplitude_velocity_m_s: Option<Vec<f64>>,
    inlet_area_m2: Option<f64>,
    inlet_radius_m: Option<f64>,
    phase_rad: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable {
    period_s: Option<f64>,
    t_s: Option<Vec<f64>>,
    q_m3_s: Option<Vec<f64>>,
    q_ml_s: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutlets {
    resistance_scale: Option<f64>,
    peripheral_compliance_ml_per_mmhg: Option<f64>,
    p_venous_mmhg: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    order: Option<usize>,
    elements_per_m: Option<f64>,
    quadrature_points: Option<usize>,
    cfl: Option<f64>,
    init: Option<InitialState>,
    periodic_tolerance: Option<f64>,
    max_cycles: Option<usize>,
    samples_per_cycle: Option<usize>,
    lts_levels: Option<usize>,
    accelerate: Option<bool>,
    adapt_order: Option<bool>,
    probes: Option<Vec<RawProbe>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProbe {
    artery: Option<u32>,
    fraction: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArtery {
    id: Option<u32>,
    name: Option<String>,
    group: Option<String>,
    length_m: Option<f64>,
    a0_m2: Option<f64>,
    a0_in_m2: Option<f64>,
    a0_out_m2: Option<f64>,
    beta_pa_per_m: Option<f64>,
    young_modulus_pa: Option<f64>,
    wall_thickness_m: Option<f64>,
    poisson_ratio: Option<f64>,
    beta_table: Option<RawBetaTable>,
    beta_logistic: Option<RawLogistic>,
    p_ext_pa: Option<f64>,
    parent: Option<u32>,
    daughters: Option<Vec<u32>>,
    sn: Option<u32>,
    tn: Option<u32>,
    rt: Option<f64>,
    reflection: Option<f64>,
    r1_pa_s_per_m3: Option<f64>,
    c_m3_per_pa: Option<f64>,
    r2_pa_s_per_m3: Option<f64>,
    p_venous_pa: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBetaTable {
    x_m: Option<Vec<f64>>,
    beta_pa_per_m: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLogistic {
    beta0_pa_per_m: Option<f64>,
    factor: Option<f64>,
    x1_m: Option<f64>,
    x2_m: Option<f64>,
    k_per_m: Option<f64>,
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

type Res<T> = Result<T, PresetError>;

/// Compact text of a list of numbers for error messages.
fn list<T: Display>(xs: &[T]) -> String {
    let items: Vec<String> = xs.iter().map(|x| x.to_string()).collect();
    format!("[{}]", items.join(", "))
}

/// A value as shown in error messages: numbers in plain notation when that is short,
/// in scientific notation otherwise.
trait Shown {
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        let a = self.abs();
        if a == 0.0 || (1e-4..1e7).contains(&a) || !a.is_finite() {
            format!("{self}")
        } else {
            format!("{self:e}")
        }
    }
}

macro_rules! shown_display {
    ($($t:ty),*) => {$(
        impl Shown for $t {
            fn shown(&self) -> String {
                self.to_string()
            }
        }
    )*};
}
shown_display!(usize, u32, &str, String);

struct Validator<'a> {
    origin: &'a str,
}

/// Where a vessel starts and ends, before junctions are numbered.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Node {
    Inlet,
    /// The end of the artery with this id (tree style).
    EndOf(u32),
    /// A node number (sn/tn style).
    Num(u32),
    /// The private start of a parentless artery other than the root (tree style).
    Orphan(u32),
}

/// An artery after its own fields are checked, before the topology is built.
struct Checked {
    vessel: Vessel,
    outlet: Option<OutletSpec>,
}

enum OutletSpec {
    Derived {
        rt: f64,
    },
    Reflection {
        rt: f64,
    },
    Explicit {
        r1: f64,
        c: f64,
        r2: f64,
        p_venous: Option<f64>,
    },
}

impl Validator<'_> {
    fn missing(&self, field: impl Into<String>, expected: impl Into<String>) -> PresetError {
        PresetError::Missing {
            origin: self.origin.to_string(),
            field: field.into(),
            expected: expected.into(),
        }
    }

    fn invalid(
        &self,
        field: impl Into<String>,
        value: impl Shown,
        allowed: impl Into<String>,
    ) -> PresetError {
        PresetError::Invalid {
            origin: self.origin.to_string(),
            field: field.into(),
            value: value.shown(),
            allowed: allowed.into(),
        }
    }

    fn topology(
        &self,
        kind: TopologyError,
        field: impl Into<String>,
        value: impl Display,
        problem: impl Into<String>,
    ) -> PresetError {
        PresetError::Topology {
            origin: self.origin.to_string(),
            kind,
            field: field.into(),
            value: value.to_string(),
            problem: problem.into(),
        }
    }

    fn req<T>(&self, v: Option<T>, field: &str, expected: &str) -> Res<T> {
        v.ok_or_else(|| self.missing(field, expected))
    }

    /// A required, finite, strictly positive number.
    fn positive(&self, v: Option<f64>, field: &str, what: &str) -> Res<f64> {
        let x = self.req(v, field, what)?;
        self.check_positive(x, field, what)
    }

    fn check_positive(&self, x: f64, field: &str, what: &str) -> Res<f64> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(field, x, what))
        }
    }

    fn finite(&self, x: f64, field: &str, what: &str) -> Res<f64> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.invalid(field, x, what))
        }
    }

    fn scenario(&self, raw: RawPreset) -> Res<Scenario> {
        let name = self.req(raw.name, "name", "the preset's name (a string)")?;
        let description = raw.description.unwrap_or_default();
        let blood = self.blood(raw.blood)?;
        let groups = self.groups(raw.groups)?;
        let outlet_rule = raw.outlets.map(|o| self.outlet_rule(o)).transpose()?;
        let inflow = self.inflow(raw.inflow)?;
        let network = self.network(
            &name,
            blood,
            &groups,
            raw.inlet_node,
            raw.artery,
            outlet_rule.as_ref(),
        )?;
        let solver = self.solver(raw.solver, &network)?;
        Ok(Scenario {
            name,
            description,
            sources: raw.sources,
            network,
            inflow,
            solver,
            outlet_rule,
        })
    }

    fn blood(&self, raw: Option<RawBlood>) -> Res<Blood> {
        let b = self.req(
            raw,
            "blood",
            "a [blood] table with rho_kg_m3, mu_pa_s, zeta",
        )?;
        let rho = self.positive(
            b.rho_kg_m3,
            "blood.rho_kg_m3",
            "a positive density in kg/m^3",
        )?;
        let mu = self.req(b.mu_pa_s, "blood.mu_pa_s", "a dynamic viscosity in Pa s")?;
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(self.invalid("blood.mu_pa_s", mu, "a non-negative viscosity in Pa s"));
        }
        let zeta = self.req(b.zeta, "blood.zeta", "the velocity-profile parameter zeta")?;
        if !(zeta.is_finite() && zeta >= 0.0) {
            return Err(self.invalid(
                "blood.zeta",
                zeta,
                "zeta = (2 - alpha)/(alpha - 1) >= 0 (9 in Brault et al., 2 for Poiseuille)",
            ));
        }
        Ok(Blood { rho, mu, zeta })
    }

    fn groups(&self, raw: Option<Vec<String>>) -> Res<Vec<String>> {
        let groups = self.req(
            raw,
            "groups",
            "a list of group names, e.g. [\"aorta\", ...]",
        )?;
        if groups.is_empty() {
            return Err(self.invalid("groups", "[]", "at least one group name"));
        }
        let mut seen = BTreeSet::new();
        for g in &groups {
            if !seen.insert(g.as_str()) {
                return Err(self.invalid("groups", format!("{g:?}"), "each group name once"));
            }
        }
        Ok(groups)
    }

    fn outlet_rule(&self, o: RawOutlets) -> Res<OutletRule> {
        let s = self.positive(
            o.resistance_scale,
            "outlets.resistance_scale",
            "a positive factor on the terminal resistances",
        )?;
        let c = self.positive(
            o.peripheral_compliance_ml_per_mmhg,
            "outlets.peripheral_compliance_ml_per_mmhg",
            "a positive total peripheral compliance in ml/mmHg",
        )?;
        let pv = self.finite(
            o.p_venous_mmhg.unwrap_or(0.0),
            "outlets.p_venous_mmhg",
            "a finite venous pressure in mmHg",
        )?;
        Ok(OutletRule {
            resistance_scale: s,
            peripheral_compliance_m3_per_pa: c * 1e-6 / PA_PER_MMHG,
            p_venous_pa: mmhg_to_pa(pv),
        })
    }

    // ----- inflow -------------------------------------------------------------------------

    fn inflow(&self, raw: Option<RawInflow>) -> Res<Inflow> {
        let raw = self.req(
            raw,
            "inflow",
            "one of [inflow.stevens], [inflow.fourier], [inflow.table]",
        )?;
        match raw {
            RawInflow::Stevens(s) => self.stevens(s),
            RawInflow::Fourier(f) => self.fourier(f),
            RawInflow::Table(t) => self.table(t),
        }
    }

    fn stevens(&self, s: RawStevens) -> Res<Inflow> {
        let p = "inflow.stevens";
        let period = self.req(s.period_s, &format!("{p}.period_s"), "the period in s")?;
        let qmean = self.req(
            s.q_mean_ml_s,
            &format!("{p}.q_mean_ml_s"),
            "the mean flow in ml/s",
        )?;
        let qmax = self.req(
            s.q_max_ml_s,
            &format!("{p}.q_max_ml_s"),
            "the peak flow in ml/s",
        )?;
        let n = s.n.unwrap_or(Stevens::DEFAULT_N);
        match Stevens::new(period, mls_to_m3s(qmean), mls_to_m3s(qmax), n) {
            Ok(st) => Ok(Inflow::Stevens(st)),
            Err(InflowError::OutOfRange {
                field,
                value,
                allowed,
            }) => Err(self.invalid(format!("{p}.{field}"), value, allowed)),
            Err(e) => Err(PresetError::Inflow {
                origin: self.origin.to_string(),
                field: format!("{p}.q_max_ml_s = {qmax} (q_mean_ml_s = {qmean}, n = {n})"),
                source: e,
            }),
        }
    }

    fn fourier(&self, f: RawFourier) -> Res<Inflow> {
        let p = "inflow.fourier";
        let period = self.positive(
            f.period_s,
            &format!("{p}.period_s"),
            "a positive period in s",
        )?;
        let sets = [
            (f.mean_m3_s, f.amplitude_m3_s, "m3_s"),
            (f.mean_ml_s, f.amplitude_ml_s, "ml_s"),
            (
                f.mean_velocity_m_s,
                f.amplitude_velocity_m_s,
                "velocity_m_s",
            ),
        ];
        let given: Vec<_> = sets
            .into_iter()
            .filter(|(m, a, _)| m.is_some() || a.is_some())
            .collect();
        let expected = "the coefficients in one unit: mean_m3_s + amplitude_m3_s, \
                        mean_ml_s + amplitude_ml_s, or mean_velocity_m_s + amplitude_velocity_m_s";
        let (mean, amp, unit) = match given.len() {
            0 => return Err(self.missing(format!("{p}.mean_m3_s"), expected)),
            1 => given
                .into_iter()
                .next()
                .ok_or_else(|| self.missing(p, expected))?,
            _ => {
                let units: Vec<&str> = given.iter().map(|g| g.2).collect();
                return Err(self.invalid(format!("{p}.mean_*"), units.join(" and "), expected));
            }
        };
        let mean = self.req(mean, &format!("{p}.mean_{unit}"), "the mean term a0")?;
        let amp = self.req(amp, &format!("{p}.amplitude_{unit}"), "the amplitudes a_k")?;
        let phase = self.req(
            f.phase_rad,
            &format!("{p}.phase_rad"),
            "the phases phi_k in rad",
        )?;
        if phase.len() != amp.len() {
            return Err(self.invalid(
                format!("{p}.phase_rad"),
                format!("{} phases", phase.len()),
                format!("one phase per amplitude ({} amplitudes)", amp.len()),
            ));
        }
        for (k, v) in amp.iter().chain(phase.iter()).enumerate() {
            if !v.is_finite() {
                return Err(self.invalid(format!("{p} coefficient #{k}"), *v, "finite numbers"));
            }
        }
        let scale = match unit {
            "m3_s" => 1.0,
            "ml_s" => mls_to_m3s(1.0),
            _ => match (f.inlet_area_m2, f.inlet_radius_m) {
                (Some(a), None) => {
                    self.check_positive(a, &format!("{p}.inlet_area_m2"), "a positive area in m^2")?
                }
                (None, Some(r)) => {
                    let r = self.check_positive(
                        r,
                        &format!("{p}.inlet_radius_m"),
                        "a positive radius in m",
                    )?;
                    std::f64::consts::PI * r * r
                }
                (None, None) => {
                    return Err(self.missing(
                        format!("{p}.inlet_area_m2"),
                        "the inlet area (inlet_area_m2 or inlet_radius_m) for a velocity series",
                    ))
                }
                (Some(a), Some(_)) => {
                    return Err(self.invalid(
                        format!("{p}.inlet_area_m2"),
                        a,
                        "either inlet_area_m2 or inlet_radius_m, not both",
                    ))
                }
            },
        };
        if unit != "velocity_m_s" && (f.inlet_area_m2.is_some() || f.inlet_radius_m.is_some()) {
            return Err(self.invalid(
                format!("{p}.inlet_area_m2"),
                "given",
                "an inlet area only with a velocity series (mean_velocity_m_s)",
            ));
        }
        Ok(Inflow::Fourier(Fourier {
            period_s: period,
            mean: mean * scale,
            harmonics: amp
                .iter()
                .zip(phase.iter())
                .map(|(a, ph)| (a * scale, *ph))
                .collect(),
        }))
    }

    fn table(&self, t: RawTable) -> Res<Inflow> {
        let p = "inflow.table";
        let ts = self.req(t.t_s, &format!("{p}.t_s"), "the sample times in s")?;
        let q = match (t.q_m3_s, t.q_ml_s) {
            (Some(q), None) => q,
            (None, Some(q)) => q.into_iter().map(mls_to_m3s).collect(),
            (None, None) => {
                return Err(
                    self.missing(format!("{p}.q_m3_s"), "the flow samples (q_m3_s or q_ml_s)")
                )
            }
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    format!("{p}.q_ml_s"),
                    "given with q_m3_s",
                    "either q_m3_s or q_ml_s",
                ))
            }
        };
        Table::new(ts, q, t.period_s)
            .map(Inflow::Table)
            .map_err(|e| PresetError::Inflow {
                origin: self.origin.to_string(),
                field: p.to_string(),
                source: e,
            })
    }

    // ----- solver -------------------------------------------------------------------------

    fn solver(&self, raw: Option<RawSolver>, net: &Network) -> Res<SolverConfig> {
        let mut c = SolverConfig::default();
        let Some(r) = raw else { return Ok(c) };
        if let Some(o) = r.order {
            if !(1..=8).contains(&o) {
                return Err(self.invalid("solver.order", o, "a polynomial order from 1 to 8"));
            }
            c.order = o;
        }
        if let Some(e) = r.elements_per_m {
            c.elements_per_m = self.check_positive(
                e,
                "solver.elements_per_m",
                "a positive number of elements per metre",
            )?;
        }
        if let Some(q) = r.quadrature_points {
            if !crate::solver::dg::Discretization::supported(c.order, q) {
                let nm = c.order + 1;
                return Err(self.invalid(
                    "solver.quadrature_points",
                    q,
                    format!(
                        "{nm} (order + 1), {} (the 3/2 rule) or {} Gauss points at order {}",
                        (3 * nm).div_ceil(2),
                        2 * nm,
                        c.order
                    ),
                ));
            }
            c.quadrature_points = Some(q);
        }
        if let Some(cfl) = r.cfl {
            if !(cfl.is_finite() && cfl > 0.0 && cfl <= 1.0) {
                return Err(self.invalid("solver.cfl", cfl, "a Courant number in (0, 1]"));
            }
            c.cfl = cfl;
        }
        if let Some(i) = r.init {
            c.init = i;
        }
        if let Some(t) = r.periodic_tolerance {
            c.periodic_tolerance = self.check_positive(
                t,
                "solver.periodic_tolerance",
                "a positive relative tolerance (e.g. 1e-3 of the pulse pressure)",
            )?;
        }
        if let Some(m) = r.max_cycles {
            if m == 0 {
                return Err(self.invalid("solver.max_cycles", m, "at least one cycle"));
            }
            c.max_cycles = m;
        }
        if let Some(l) = r.lts_levels {
            if l > 6 {
                return Err(self.invalid(
                    "solver.lts_levels",
                    l,
                    "0 (one global step) to 6 (strides up to 64)",
                ));
            }
            c.lts_levels = l;
        }
        if let Some(a) = r.accelerate {
            c.accelerate = a;
        }
        if let Some(a) = r.adapt_order {
            c.adapt_order = a;
        }
        if let Some(s) = r.samples_per_cycle {
            if s < 2 {
                return Err(self.invalid("solver.samples_per_cycle", s, "at least 2 samples"));
            }
            c.samples_per_cycle = s;
        }
        for (k, pr) in r.probes.unwrap_or_default().into_iter().enumerate() {
            let f = format!("solver.probes[{k}]");
            let id = self.req(pr.artery, &format!("{f}.artery"), "an artery id")?;
            let vessel = net.index_of(id).ok_or_else(|| {
                self.invalid(
                    format!("{f}.artery"),
                    id,
                    "the id of an artery of this preset",
                )
            })?;
            let fraction = self.req(
                pr.fraction,
                &format!("{f}.fraction"),
                "a position as a fraction of the length",
            )?;
            if !(0.0..=1.0).contains(&fraction) {
                return Err(self.invalid(
                    format!("{f}.fraction"),
                    fraction,
                    "a fraction of the vessel length in [0, 1]",
                ));
            }
            c.probes.push(Probe { vessel, fraction });
        }
        Ok(c)
    }

    // ----- arteries -----------------------------------------------------------------------

    fn artery(&self, a: &RawArtery, id: u32, groups: &[String], blood: &Blood) -> Res<Checked> {
        let p = format!("artery[id={id}]");
        let fld = |name: &str| format!("{p}.{name}");
        let name = a.name.clone().unwrap_or_else(|| format!("artery {id}"));
        let group_name = self.req(
            a.group.as_ref(),
            &fld("group"),
            "one of the preset's groups",
        )?;
        let group = groups.iter().position(|g| g == group_name).ok_or_else(|| {
            self.invalid(
                fld("group"),
                format!("{group_name:?}"),
                format!("one of the groups {groups:?}"),
            )
        })?;
        let length = self.positive(a.length_m, &fld("length_m"), "a positive length in m")?;

        let (a0_in, a0_out) = match (a.a0_m2, a.a0_in_m2, a.a0_out_m2) {
            (Some(a0), None, None) => {
                let a0 = self.check_positive(a0, &fld("a0_m2"), "a positive area in m^2")?;
                (a0, a0)
            }
            (None, Some(ai), Some(ao)) => (
                self.check_positive(ai, &fld("a0_in_m2"), "a positive area in m^2")?,
                self.check_positive(ao, &fld("a0_out_m2"), "a positive area in m^2")?,
            ),
            (None, None, None) => {
                return Err(self.missing(
                    fld("a0_m2"),
                    "the reference area a0_m2 (or a0_in_m2 and a0_out_m2 for a taper)",
                ))
            }
            (None, Some(_), None) => {
                return Err(self.missing(fld("a0_out_m2"), "the outlet area of a tapered vessel"))
            }
            (None, None, Some(_)) => {
                return Err(self.missing(fld("a0_in_m2"), "the inlet area of a tapered vessel"))
            }
            (Some(a0), _, _) => {
                return Err(self.invalid(
                    fld("a0_m2"),
                    a0,
                    "either a0_m2 or a0_in_m2 + a0_out_m2, not both",
                ))
            }
        };

        let stiffness = self.stiffness(a, &p, length, a0_in, a0_out)?;
        let p_ext = self.finite(
            a.p_ext_pa.unwrap_or(0.0),
            &fld("p_ext_pa"),
            "a finite external pressure in Pa",
        )?;

        let vessel = Vessel {
            id,
            name,
            group,
            length_m: length,
            a0_in_m2: a0_in,
            a0_out_m2: a0_out,
            stiffness,
            p_ext_pa: p_ext,
            start: Start::Inlet,
            end: End::Outlet(0),
        };
        // c0 must be defined (positive beta) everywhere; checked by stiffness().
        debug_assert!(vessel.c0_at(0.0, blood.rho) > 0.0);
        let outlet = self.outlet_spec(a, &p)?;
        Ok(Checked { vessel, outlet })
    }

    fn stiffness(
        &self,
        a: &RawArtery,
        p: &str,
        length: f64,
        a0_in: f64,
        a0_out: f64,
    ) -> Res<Stiffness> {
        let fld = |name: &str| format!("{p}.{name}");
        let eh = a.young_modulus_pa.is_some() || a.wall_thickness_m.is_some();
        let forms = [
            ("beta_pa_per_m", a.beta_pa_per_m.is_some()),
            ("young_modulus_pa + wall_thickness_m", eh),
            ("beta_table", a.beta_table.is_some()),
            ("beta_logistic", a.beta_logistic.is_some()),
        ];
        let given: Vec<&str> = forms.iter().filter(|f| f.1).map(|f| f.0).collect();
        let expected = "the wall stiffness: beta_pa_per_m, young_modulus_pa + wall_thickness_m, \
                        beta_table or beta_logistic";
        if given.is_empty() {
            return Err(self.missing(fld("beta_pa_per_m"), expected));
        }
        if given.len() > 1 {
            return Err(self.invalid(
                fld("beta_pa_per_m"),
                given.join(" and "),
                format!("only one of {expected}"),
            ));
        }
        if a.poisson_ratio.is_some() && !eh {
            return Err(self.invalid(
                fld("poisson_ratio"),
                a.poisson_ratio.unwrap_or_default(),
                "a Poisson ratio only with young_modulus_pa + wall_thickness_m",
            ));
        }
        let beta_what = "a positive stiffness beta in Pa/m";
        if let Some(b) = a.beta_pa_per_m {
            return Ok(Stiffness::Uniform(self.check_positive(
                b,
                &fld("beta_pa_per_m"),
                beta_what,
            )?));
        }
        if eh {
            let e = self.positive(
                a.young_modulus_pa,
                &fld("young_modulus_pa"),
                "a positive Young's modulus in Pa",
            )?;
            let h = self.positive(
                a.wall_thickness_m,
                &fld("wall_thickness_m"),
                "a positive wall thickness in m",
            )?;
            let nu = a.poisson_ratio.unwrap_or(0.5);
            if !(0.0..=0.5).contains(&nu) {
                return Err(self.invalid(fld("poisson_ratio"), nu, "a Poisson ratio in [0, 0.5]"));
            }
            if a0_in != a0_out {
                return Err(self.invalid(
                    fld("young_modulus_pa"),
                    e,
                    "E and h only for an untapered vessel (give beta_table for a taper)",
                ));
            }
            let beta = std::f64::consts::PI.sqrt() * e * h / ((1.0 - nu * nu) * a0_in);
            return Ok(Stiffness::Uniform(beta));
        }
        if let Some(t) = &a.beta_table {
            let fx = fld("beta_table.x_m");
            let fb = fld("beta_table.beta_pa_per_m");
            let x = self.req(t.x_m.clone(), &fx, "the sample positions in m")?;
            let b = self.req(t.beta_pa_per_m.clone(), &fb, "the beta samples in Pa/m")?;
            if x.len() < 2 || x.len() != b.len() {
                return Err(self.invalid(
                    fb,
                    format!("{} values", b.len()),
                    format!(
                        "at least two samples, one per position ({} positions)",
                        x.len()
                    ),
                ));
            }
            if let Some(i) = x
                .windows(2)
                .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            {
                return Err(self.invalid(
                    format!("{fx}[{}]", i + 1),
                    x[i + 1],
                    format!("positions increasing strictly (after {})", x[i]),
                ));
            }
            let tol = 1e-9 * length;
            let (x0, xl) = (x[0], x[x.len() - 1]);
            if !(x0.abs() <= tol && xl >= length - tol) {
                return Err(self.invalid(
                    fx,
                    list(&[x0, xl]),
                    format!("samples covering [0, L] = [0, {length}] m"),
                ));
            }
            if let Some(i) = b.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(self.invalid(format!("{fb}[{i}]"), b[i], beta_what));
            }
            return Ok(Stiffness::Table { x_m: x, beta: b });
        }
        if let Some(l) = &a.beta_logistic {
            let f = |n: &str| format!("{p}.beta_logistic.{n}");
            let beta0 = self.positive(l.beta0_pa_per_m, &f("beta0_pa_per_m"), beta_what)?;
            let factor = self.positive(l.factor, &f("factor"), "a positive stiffening factor")?;
            let x1 = self.req(
                l.x1_m,
                &f("x1_m"),
                "the start of the stiffened section in m",
            )?;
            let x2 = self.req(l.x2_m, &f("x2_m"), "the end of the stiffened section in m")?;
            if !(x1.is_finite() && x2.is_finite() && 0.0 <= x1 && x1 < x2 && x2 <= length) {
                return Err(self.invalid(
                    f("x2_m"),
                    format!("{x2} (x1_m = {x1})"),
                    format!("0 <= x1_m < x2_m <= L = {length} m"),
                ));
            }
            let k = self.positive(l.k_per_m, &f("k_per_m"), "a positive steepness in 1/m")?;
            return Ok(Stiffness::Logistic {
                beta0,
                factor,
                x1_m: x1,
                x2_m: x2,
                k_per_m: k,
            });
        }
        Err(self.missing(fld("beta_pa_per_m"), expected))
    }

    fn outlet_spec(&self, a: &RawArtery, p: &str) -> Res<Option<OutletSpec>> {
        let fld = |name: &str| format!("{p}.{name}");
        let explicit = a.r1_pa_s_per_m3.is_some()
            || a.c_m3_per_pa.is_some()
            || a.r2_pa_s_per_m3.is_some()
            || a.p_venous_pa.is_some();
        let kinds = [
            ("rt", a.rt.is_some()),
            ("reflection", a.reflection.is_some()),
            ("r1_pa_s_per_m3/c_m3_per_pa/r2_pa_s_per_m3", explicit),
        ];
        let given: Vec<&str> = kinds.iter().filter(|k| k.1).map(|k| k.0).collect();
        if given.len() > 1 {
            return Err(self.invalid(
                fld(given[0]),
                given.join(" and "),
                "one outlet model: rt (derived windkessel), reflection, or r1/c/r2",
            ));
        }
        if let Some(rt) = a.rt {
            if !(rt.is_finite() && rt > -1.0 && rt < 1.0) {
                return Err(self.invalid(fld("rt"), rt, "a reflection coefficient in (-1, 1)"));
            }
            return Ok(Some(OutletSpec::Derived { rt }));
        }
        if let Some(rt) = a.reflection {
            if !(rt.is_finite() && (-1.0..=1.0).contains(&rt)) {
                return Err(self.invalid(
                    fld("reflection"),
                    rt,
                    "a reflection coefficient in [-1, 1]",
                ));
            }
            return Ok(Some(OutletSpec::Reflection { rt }));
        }
        if explicit {
            let r1 = self.positive(
                a.r1_pa_s_per_m3,
                &fld("r1_pa_s_per_m3"),
                "a positive resistance in Pa s/m^3",
            )?;
            let c = self.positive(
                a.c_m3_per_pa,
                &fld("c_m3_per_pa"),
                "a positive compliance in m^3/Pa",
            )?;
            let r2 = self.positive(
                a.r2_pa_s_per_m3,
                &fld("r2_pa_s_per_m3"),
                "a positive resistance in Pa s/m^3",
            )?;
            let pv = a
                .p_venous_pa
                .map(|v| self.finite(v, &fld("p_venous_pa"), "a finite pressure in Pa"))
                .transpose()?;
            return Ok(Some(OutletSpec::Explicit {
                r1,
                c,
                r2,
                p_venous: pv,
            }));
        }
        Ok(None)
    }

    // ----- network ------------------------------------------------------------------------

    fn network(
        &self,
        name: &str,
        blood: Blood,
        groups: &[String],
        inlet_node: Option<u32>,
        arteries: Vec<RawArtery>,
        rule: Option<&OutletRule>,
    ) -> Res<Network> {
        if arteries.is_empty() {
            return Err(self.missing("artery", "at least one [[artery]] table"));
        }
        // Ids, unique.
        let mut ids = Vec::with_capacity(arteries.len());
        let mut pos: HashMap<u32, usize> = HashMap::new();
        for (k, a) in arteries.iter().enumerate() {
            let id = self.req(
                a.id,
                &format!("artery[{k}].id"),
                "a unique positive integer id",
            )?;
            if let Some(&first) = pos.get(&id) {
                return Err(self.topology(
                    TopologyError::DuplicateId,
                    format!("artery[{k}].id"),
                    id,
                    format!(
                        "artery #{} (0-based) already has this id; ids must be unique",
                        first
                    ),
                ));
            }
            pos.insert(id, k);
            ids.push(id);
        }
        let checked: Vec<Checked> = arteries
            .iter()
            .zip(&ids)
            .map(|(a, &id)| self.artery(a, id, groups, &blood))
            .collect::<Res<_>>()?;

        // Start and end nodes per artery (file order).
        let (starts, ends, inlet_num) = self.nodes(&arteries, &ids, &pos, inlet_node)?;
        let n = arteries.len();

        // Vessels in and out of every node.
        let mut incoming: BTreeMap<Node, Vec<usize>> = BTreeMap::new();
        let mut outgoing: BTreeMap<Node, Vec<usize>> = BTreeMap::new();
        for k in 0..n {
            outgoing.entry(starts[k]).or_default().push(k);
            incoming.entry(ends[k]).or_default().push(k);
        }
        if let Some(v) = incoming.get(&Node::Inlet) {
            let k = v[0];
            return Err(self.topology(
                TopologyError::Inlet,
                format!("artery[id={}].tn", ids[k]),
                inlet_num.unwrap_or(0),
                "a vessel ends at the inlet node",
            ));
        }
        let roots = outgoing.get(&Node::Inlet).cloned().unwrap_or_default();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                return Err(self.topology(
                    TopologyError::Inlet,
                    "artery",
                    "(none)",
                    "no vessel starts at the inlet",
                ))
            }
            several => {
                let which: Vec<u32> = several.iter().map(|&k| ids[k]).collect();
                return Err(self.topology(
                    TopologyError::Inlet,
                    format!("artery[id={}].sn", which[1]),
                    inlet_num.map_or_else(|| "inlet".to_string(), |v| v.to_string()),
                    format!(
                        "exactly one vessel must start at the inlet, but {} do (ids {})",
                        several.len(),
                        list(&which)
                    ),
                ));
            }
        };

        // Kahn's algorithm, ties broken by file order.
        let succ = |k: usize| outgoing.get(&ends[k]).cloned().unwrap_or_default();
        let mut indeg: Vec<usize> = (0..n)
            .map(|k| incoming.get(&starts[k]).map_or(0, Vec::len))
            .collect();
        let mut heap: BinaryHeap<std::cmp::Reverse<usize>> = (0..n)
            .filter(|&k| indeg[k] == 0)
            .map(std::cmp::Reverse)
            .collect();
        let mut order = Vec::with_capacity(n);
        while let Some(std::cmp::Reverse(k)) = heap.pop() {
            order.push(k);
            for s in succ(k) {
                indeg[s] -= 1;
                if indeg[s] == 0 {
                    heap.push(std::cmp::Reverse(s));
                }
            }
        }
        if order.len() < n {
            return Err(self.cycle_error(&ids, &starts, &ends, &incoming, &indeg, &arteries));
        }

        // Reachability from the root.
        let mut reached = vec![false; n];
        let mut stack = vec![root];
        reached[root] = true;
        while let Some(k) = stack.pop() {
            for s in succ(k) {
                if !reached[s] {
                    reached[s] = true;
                    stack.push(s);
                }
            }
        }
        if let Some(k) = (0..n).find(|&k| !reached[k]) {
            let (field, value) = match starts[k] {
                Node::Num(sn) => (format!("artery[id={}].sn", ids[k]), sn.to_string()),
                _ => (
                    format!("artery[id={}].parent", ids[k]),
                    arteries[k]
                        .parent
                        .map_or_else(|| "(none)".to_string(), |p| p.to_string()),
                ),
            };
            return Err(self.topology(
                TopologyError::Disconnected,
                field,
                value,
                format!(
                    "the artery is not connected to the root artery {} (the inlet vessel)",
                    ids[root]
                ),
            ));
        }

        // Outlet nodes: vessels in, none out; exactly one vessel each.
        for (node, ins) in &incoming {
            if !outgoing.contains_key(node) && ins.len() > 1 {
                let which: Vec<u32> = ins.iter().map(|&k| ids[k]).collect();
                let tn = match node {
                    Node::Num(t) => t.to_string(),
                    _ => format!("{node:?}"),
                };
                return Err(self.topology(
                    TopologyError::MergingOutlet,
                    format!("artery[id={}].tn", which[1]),
                    tn,
                    format!(
                        "vessels {} end at a node where none starts; an outlet takes one vessel",
                        list(&which)
                    ),
                ));
            }
        }

        // Renumber in topological order; number junctions and outlets.
        let mut taken: Vec<Option<Checked>> = checked.into_iter().map(Some).collect();
        let mut junction_of: BTreeMap<Node, usize> = BTreeMap::new();
        let mut junctions: Vec<Junction> = Vec::new();
        let mut vessels: Vec<Vessel> = Vec::with_capacity(n);
        // (vessel index, file index, outlet spec) of each terminal, in topological order.
        let mut terminals: Vec<(VesselIdx, usize, Option<OutletSpec>)> = Vec::new();
        let mut junction_index = |node: Node, junctions: &mut Vec<Junction>| -> usize {
            *junction_of.entry(node).or_insert_with(|| {
                junctions.push(Junction {
                    incoming: Vec::new(),
                    outgoing: Vec::new(),
                });
                junctions.len() - 1
            })
        };
        for &k in &order {
            let Some(c) = taken[k].take() else { continue };
            let mut v = c.vessel;
            let i = vessels.len();
            v.start = match starts[k] {
                Node::Inlet => Start::Inlet,
                node => {
                    let j = junction_index(node, &mut junctions);
                    junctions[j].outgoing.push(i);
                    Start::Junction(j)
                }
            };
            if outgoing.contains_key(&ends[k]) {
                if let Some(spec) = &c.outlet {
                    let what = match spec {
                        OutletSpec::Derived { .. } => "rt",
                        OutletSpec::Reflection { .. } => "reflection",
                        OutletSpec::Explicit { .. } => "r1_pa_s_per_m3",
                    };
                    return Err(self.invalid(
                        format!("artery[id={}].{what}", ids[k]),
                        "given",
                        "outlet values only on terminal arteries (no daughters)",
                    ));
                }
                let j = junction_index(ends[k], &mut junctions);
                junctions[j].incoming.push(i);
                v.end = End::Junction(j);
            } else {
                v.end = End::Outlet(terminals.len());
                terminals.push((i, k, c.outlet));
            }
            vessels.push(v);
        }
        let outlets = self.outlets(&vessels, &ids, terminals, &blood, rule)?;
        Ok(Network {
            name: name.to_string(),
            blood,
            vessels,
            junctions,
            outlets,
            groups: groups.iter().map(|g| Group { name: g.clone() }).collect(),
            root: 0,
        })
    }

    /// Start and end node of every artery (file order), from parent/daughters or sn/tn.
    fn nodes(
        &self,
        arteries: &[RawArtery],
        ids: &[u32],
        pos: &HashMap<u32, usize>,
        inlet_node: Option<u32>,
    ) -> Res<(Vec<Node>, Vec<Node>, Option<u32>)> {
        let n = arteries.len();
        let node_style = arteries.iter().any(|a| a.sn.is_some() || a.tn.is_some());
        if node_style {
            let mut starts = Vec::with_capacity(n);
            let mut ends = Vec::with_capacity(n);
            for (a, &id) in arteries.iter().zip(ids) {
                if a.parent.is_some() || a.daughters.is_some() {
                    return Err(self.topology(
                        TopologyError::Inconsistent,
                        format!("artery[id={id}].parent"),
                        "given",
                        "this preset uses sn/tn node numbers: parent/daughters cannot be mixed in",
                    ));
                }
                let sn = self.req(
                    a.sn,
                    &format!("artery[id={id}].sn"),
                    "the start node number",
                )?;
                let tn = self.req(a.tn, &format!("artery[id={id}].tn"), "the end node number")?;
                starts.push(sn);
                ends.push(tn);
            }
            let end_set: BTreeSet<u32> = ends.iter().copied().collect();
            let inlet = match inlet_node {
                Some(v) => {
                    if !starts.contains(&v) {
                        return Err(self.topology(
                            TopologyError::Inlet,
                            "inlet_node",
                            v,
                            "no vessel starts at this node",
                        ));
                    }
                    v
                }
                None => match starts.iter().filter(|s| !end_set.contains(s)).min() {
                    Some(&v) => v,
                    None => return Err(self.topology(
                        TopologyError::Cycle,
                        "artery[*].sn",
                        list(&starts),
                        "every start node is also an end node: no inlet (the vessels form a cycle)",
                    )),
                },
            };
            let map = |v: u32| {
                if v == inlet {
                    Node::Inlet
                } else {
                    Node::Num(v)
                }
            };
            return Ok((
                starts.into_iter().map(map).collect(),
                ends.into_iter().map(map).collect(),
                Some(inlet),
            ));
        }

        // Tree style.
        let mut parent: Vec<Option<usize>> = vec![None; n];
        for (k, a) in arteries.iter().enumerate() {
            if let Some(pid) = a.parent {
                let &pk = pos.get(&pid).ok_or_else(|| {
                    self.topology(
                        TopologyError::UnknownVessel,
                        format!("artery[id={}].parent", ids[k]),
                        pid,
                        "no artery has this id",
                    )
                })?;
                if pk == k {
                    return Err(self.topology(
                        TopologyError::Cycle,
                        format!("artery[id={}].parent", ids[k]),
                        pid,
                        "an artery cannot be its own parent (cycle)",
                    ));
                }
                parent[k] = Some(pk);
            }
        }
        for (k, a) in arteries.iter().enumerate() {
            let Some(ds) = &a.daughters else { continue };
            let field = format!("artery[id={}].daughters", ids[k]);
            for &d in ds {
                let &dk = pos.get(&d).ok_or_else(|| {
                    self.topology(
                        TopologyError::UnknownVessel,
                        &field,
                        d,
                        "no artery has this id",
                    )
                })?;
                if dk == k {
                    return Err(self.topology(
                        TopologyError::Cycle,
                        &field,
                        d,
                        "an artery cannot be its own daughter (cycle)",
                    ));
                }
                match parent[dk] {
                    None => parent[dk] = Some(k),
                    Some(pk) if pk == k => {}
                    Some(pk) => {
                        return Err(self.topology(
                            TopologyError::Inconsistent,
                            &field,
                            d,
                            format!("artery {d} is already a daughter of artery {}", ids[pk]),
                        ))
                    }
                }
            }
        }
        // A parent that lists its daughters must list them all.
        for k in 0..n {
            if let Some(pk) = parent[k] {
                if let Some(ds) = &arteries[pk].daughters {
                    if !ds.contains(&ids[k]) {
                        return Err(self.topology(
                            TopologyError::Inconsistent,
                            format!("artery[id={}].parent", ids[k]),
                            ids[pk],
                            format!(
                                "artery {} lists daughters {} without {}",
                                ids[pk],
                                list(ds),
                                ids[k]
                            ),
                        ));
                    }
                }
            }
        }
        // The root: the first artery without a parent. Any other parentless artery is
        // disconnected (reported by the reachability check).
        let root = (0..n).find(|&k| parent[k].is_none());
        let Some(root) = root else {
            return Err(self.topology(
                TopologyError::Cycle,
                format!("artery[id={}].parent", ids[0]),
                arteries[0]
                    .parent
                    .map_or_else(|| "(none)".into(), |p| p.to_string()),
                "every artery has a parent: there is no root (the arteries form a cycle)",
            ));
        };
        let starts = (0..n)
            .map(|k| match parent[k] {
                Some(pk) => Node::EndOf(ids[pk]),
                None if k == root => Node::Inlet,
                // A second parentless artery starts at its own private node, so the
                // reachability check reports it as disconnected.
                None => Node::Orphan(ids[k]),
            })
            .collect();
        let ends = ids.iter().map(|&id| Node::EndOf(id)).collect();
        Ok((starts, ends, None))
    }

    /// The error for vessels left over by Kahn's algorithm: find one cycle and name it.
    fn cycle_error(
        &self,
        ids: &[u32],
        starts: &[Node],
        ends: &[Node],
        incoming: &BTreeMap<Node, Vec<usize>>,
        indeg: &[usize],
        arteries: &[RawArtery],
    ) -> PresetError {
        // Walk backwards through predecessors that are themselves left over; the walk must
        // eventually repeat a vessel.
        let left: Vec<usize> = (0..ids.len()).filter(|&k| indeg[k] > 0).collect();
        let mut k = left[0];
        let mut path = vec![k];
        loop {
            let pred = incoming
                .get(&starts[k])
                .and_then(|v| v.iter().copied().find(|&q| indeg[q] > 0));
            let Some(q) = pred else { break };
            if let Some(at) = path.iter().position(|&x| x == q) {
                path.drain(..at);
                break;
            }
            path.push(q);
            k = q;
        }
        path.reverse();
        let mut cyc: Vec<String> = path.iter().map(|&k| ids[k].to_string()).collect();
        cyc.push(ids[path[0]].to_string());
        let k = path[0];
        let (field, value) = match (starts[k], ends[k]) {
            (Node::Num(sn), _) => (format!("artery[id={}].sn", ids[k]), sn.to_string()),
            _ => (
                format!("artery[id={}].parent", ids[k]),
                arteries[k]
                    .parent
                    .map_or_else(|| "(none)".to_string(), |p| p.to_string()),
            ),
        };
        self.topology(
            TopologyError::Cycle,
            field,
            value,
            format!("the arteries {} form a cycle", cyc.join(" -> ")),
        )
    }

    /// The outlet conditions of the terminals, applying the `[outlets]` rule to `rt` terminals.
    fn outlets(
        &self,
        vessels: &[Vessel],
        ids: &[u32],
        terminals: Vec<(VesselIdx, usize, Option<OutletSpec>)>,
        blood: &Blood,
        rule: Option<&OutletRule>,
    ) -> Res<Vec<(VesselIdx, Outlet)>> {
        // R_T implied by rt, for the compliance shares.
        let mut inv_rt_sum = 0.0;
        for (i, _, spec) in &terminals {
            if let Some(OutletSpec::Derived { rt }) = spec {
                let v = &vessels[*i];
                let z0 = v.impedance_at(v.length_m, blood.rho);
                inv_rt_sum += (1.0 - rt) / (z0 * (1.0 + rt));
            }
        }
        let mut out = Vec::with_capacity(terminals.len());
        for (i, k, spec) in terminals {
            let p = format!("artery[id={}]", ids[k]);
            let outlet = match spec {
                None => {
                    return Err(self.missing(
                        format!("{p}.rt"),
                        "an outlet model for this terminal artery: rt (with [outlets]), reflection, or r1_pa_s_per_m3 + c_m3_per_pa + r2_pa_s_per_m3",
                    ))
                }
                Some(OutletSpec::Reflection { rt }) => Outlet::Reflection { rt },
                Some(OutletSpec::Explicit { r1, c, r2, p_venous }) => Outlet::Windkessel {
                    r1,
                    c,
                    r2,
                    p_venous: p_venous.unwrap_or(rule.map_or(0.0, |r| r.p_venous_pa)),
                },
                Some(OutletSpec::Derived { rt }) => {
                    let rule = rule.ok_or_else(|| {
                        self.missing(
                            "outlets",
                            format!(
                                "an [outlets] table (resistance_scale, peripheral_compliance_ml_per_mmhg) to derive {p}'s windkessel from rt"
                            ),
                        )
                    })?;
                    let v = &vessels[i];
                    let z0 = v.impedance_at(v.length_m, blood.rho);
                    let r_t = z0 * (1.0 + rt) / (1.0 - rt);
                    let s = rule.resistance_scale;
                    let r2 = s * r_t - z0;
                    if r2.is_nan() || r2 <= 0.0 {
                        return Err(self.invalid(
                            format!("{p}.rt"),
                            rt,
                            format!(
                                "R2 = resistance_scale R_T - Z0 = {r2:.4e} Pa s/m^3 must be positive (Z0 = {z0:.4e}, R_T = {r_t:.4e}, resistance_scale = {s}): rt must exceed (1 - s)/(1 + s) = {:.4}",
                                (1.0 - s) / (1.0 + s)
                            ),
                        ));
                    }
                    Outlet::Windkessel {
                        r1: z0,
                        c: rule.peripheral_compliance_m3_per_pa / r_t / inv_rt_sum,
                        r2,
                        p_venous: rule.p_venous_pa,
                    }
                }
            };
            out.push((i, outlet));
        }
        Ok(out)
    }
}
