//! Raw (serde) types: the case file as written. Closed sets are enums; a value outside the set
//! is kept as [`Closed::Unknown`] so the validator can name the field, the value and the
//! allowed values.

use super::field::FieldQuantity;
use super::setting::{OutletFactor, Setting, VesselFactor};
use crate::analysis::Qoi;
use crate::preset::SolverSettings;
use serde::de::{DeserializeOwned, IntoDeserializer};
use serde::{Deserialize, Deserializer};

/// A string from a closed set `T`: the parsed member, or the unknown text.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Closed<T> {
    Known(T),
    Unknown(String),
}

impl<'de, T: DeserializeOwned> Deserialize<'de> for Closed<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
            s.as_str().into_deserializer();
        Ok(match T::deserialize(de) {
            Ok(t) => Closed::Known(t),
            Err(_) => Closed::Unknown(s),
        })
    }
}

/// `[[input]] parameter`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ParameterName {
    Period,
    QMean,
    QMax,
    C0,
    KlMode,
    Vessel(VesselFactor),
    Outlet(OutletFactor),
    /// A network-wide setting (a unit variant of [`Setting`]).
    Network(NetworkSetting),
}

/// The settings of the whole network or of the inflow (no target).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum NetworkSetting {
    PeripheralCompliance,
    VenousPressure,
    BloodViscosity,
    BloodDensity,
    InflowScale,
    InflowShift,
}

impl NetworkSetting {
    pub(super) fn setting(self) -> Setting {
        match self {
            NetworkSetting::PeripheralCompliance => Setting::PeripheralCompliance,
            NetworkSetting::VenousPressure => Setting::VenousPressure,
            NetworkSetting::BloodViscosity => Setting::BloodViscosity,
            NetworkSetting::BloodDensity => Setting::BloodDensity,
            NetworkSetting::InflowScale => Setting::InflowScale,
            NetworkSetting::InflowShift => Setting::InflowShift,
        }
    }
}

impl ParameterName {
    /// Every parameter, in the order the errors and the docs list them.
    pub(super) const ALL: [ParameterName; 20] = [
        ParameterName::Period,
        ParameterName::QMean,
        ParameterName::QMax,
        ParameterName::C0,
        ParameterName::KlMode,
        ParameterName::Vessel(VesselFactor::Beta),
        ParameterName::Vessel(VesselFactor::C0),
        ParameterName::Vessel(VesselFactor::A0),
        ParameterName::Vessel(VesselFactor::Radius),
        ParameterName::Vessel(VesselFactor::Length),
        ParameterName::Outlet(OutletFactor::R1),
        ParameterName::Outlet(OutletFactor::R2),
        ParameterName::Outlet(OutletFactor::RTotal),
        ParameterName::Outlet(OutletFactor::C),
        ParameterName::Network(NetworkSetting::PeripheralCompliance),
        ParameterName::Network(NetworkSetting::VenousPressure),
        ParameterName::Network(NetworkSetting::BloodViscosity),
        ParameterName::Network(NetworkSetting::BloodDensity),
        ParameterName::Network(NetworkSetting::InflowScale),
        ParameterName::Network(NetworkSetting::InflowShift),
    ];

    /// What `parameter` may be, for errors.
    pub(super) fn allowed() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|p| p.name()).collect();
        format!("one of {}", names.join(", "))
    }

    /// The name as written in files.
    pub(super) fn name(self) -> &'static str {
        match self {
            ParameterName::Period => "period_s",
            ParameterName::QMean => "q_mean_ml_s",
            ParameterName::QMax => "q_max_ml_s",
            ParameterName::C0 => "c0_m_s",
            ParameterName::KlMode => "kl_mode",
            ParameterName::Vessel(f) => f.name(),
            ParameterName::Outlet(f) => f.name(),
            ParameterName::Network(s) => s.setting().name(),
        }
    }
}

impl<'de> Deserialize<'de> for ParameterName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let s = String::deserialize(d)?;
        ParameterName::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| D::Error::custom(format!("unknown parameter {s:?}")))
    }
}

/// `[[input]] distribution`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum Family {
    Uniform,
    Normal,
    TruncatedNormal,
    Lognormal,
    Beta,
}

impl Family {
    /// The name as written in files.
    pub(super) fn name(self) -> &'static str {
        match self {
            Family::Uniform => "uniform",
            Family::Normal => "normal",
            Family::TruncatedNormal => "truncated_normal",
            Family::Lognormal => "lognormal",
            Family::Beta => "beta",
        }
    }
}

/// `[grid] rule`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub(super) enum GridRule {
    #[serde(rename = "gauss-patterson")]
    GaussPatterson,
    #[serde(rename = "adaptive")]
    Adaptive,
}

/// `[field] kernel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum KernelName {
    Gaussian,
    Exponential,
}

/// `[field] mean = "nominal"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum NamedMean {
    Nominal,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCase {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) network: Option<String>,
    pub(super) grid: Option<RawGrid>,
    pub(super) pce: Option<RawPce>,
    pub(super) output: Option<RawOutput>,
    /// The same settings, and rules, as a preset's `[solver]` table.
    pub(super) solver: Option<SolverSettings>,
    #[serde(default)]
    pub(super) input: Vec<RawInput>,
    pub(super) field: Option<RawField>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGrid {
    pub(super) rule: Option<Closed<GridRule>>,
    pub(super) level: Option<usize>,
    pub(super) max_level: Option<usize>,
    /// `rule = "adaptive"`: the error estimate to stop at, and the largest number of runs.
    pub(super) tolerance: Option<f64>,
    pub(super) budget: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPce {
    pub(super) order: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    pub(super) quantities: Option<Vec<Closed<Qoi>>>,
    pub(super) waveform_samples: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInput {
    pub(super) name: Option<String>,
    pub(super) parameter: Option<Closed<ParameterName>>,
    pub(super) artery: Option<u32>,
    pub(super) group: Option<String>,
    pub(super) all: Option<bool>,
    pub(super) mode: Option<usize>,
    pub(super) distribution: Option<Closed<Family>>,
    pub(super) shape_a: Option<f64>,
    pub(super) shape_b: Option<f64>,
    pub(super) min: Option<f64>,
    pub(super) max: Option<f64>,
    pub(super) mean: Option<f64>,
    pub(super) std: Option<f64>,
    pub(super) half_width_percent: Option<f64>,
    pub(super) match_field: Option<bool>,
}

impl RawInput {
    /// Whether any of min, max, mean, std, half_width_percent is given.
    pub(super) fn has_distribution(&self) -> bool {
        self.min.is_some()
            || self.max.is_some()
            || self.mean.is_some()
            || self.std.is_some()
            || self.half_width_percent.is_some()
            || self.distribution.is_some()
            || self.shape_a.is_some()
            || self.shape_b.is_some()
    }
}

/// `[field] mean`: `"nominal"` or `{ s_m = [..], c0_m_s = [..] }`.
pub(super) enum RawMean {
    Named(Closed<NamedMean>),
    Table { s_m: Vec<f64>, c0_m_s: Vec<f64> },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeanTable {
    s_m: Vec<f64>,
    c0_m_s: Vec<f64>,
}

/// By hand rather than `#[serde(untagged)]`, whose error ("data did not match any variant")
/// names neither the value nor what is allowed.
impl<'de> Deserialize<'de> for RawMean {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        const ALLOWED: &str =
            "expected \"nominal\" or a table { s_m = [..], c0_m_s = [..] } (positions in m, c0 in m/s)";
        match toml::Value::deserialize(d)? {
            toml::Value::String(s) => {
                let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
                    s.as_str().into_deserializer();
                Ok(RawMean::Named(match NamedMean::deserialize(de) {
                    Ok(n) => Closed::Known(n),
                    Err(_) => Closed::Unknown(s),
                }))
            }
            toml::Value::Table(t) => toml::Value::Table(t)
                .try_into::<MeanTable>()
                .map(|m| RawMean::Table {
                    s_m: m.s_m,
                    c0_m_s: m.c0_m_s,
                })
                .map_err(|e| {
                    D::Error::custom(format!(
                        "field.mean table: {}; {ALLOWED}",
                        e.message().trim()
                    ))
                }),
            toml::Value::Float(x) => Err(D::Error::custom(format!(
                "field.mean = {x} is not allowed: {ALLOWED}"
            ))),
            other => Err(D::Error::custom(format!(
                "field.mean = {other} ({}) is not allowed: {ALLOWED}",
                other.type_str()
            ))),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawField {
    pub(super) arteries: Option<Vec<u32>>,
    pub(super) quantity: Option<Closed<FieldQuantity>>,
    pub(super) mean: Option<RawMean>,
    pub(super) sigma_start_percent: Option<f64>,
    pub(super) sigma_end_percent: Option<f64>,
    pub(super) correlation_length_m: Option<f64>,
    pub(super) correlation_length_fraction: Option<f64>,
    pub(super) kernel: Option<Closed<KernelName>>,
    pub(super) modes: Option<usize>,
    pub(super) nystrom_nodes: Option<usize>,
    pub(super) table_spacing_m: Option<f64>,
}
