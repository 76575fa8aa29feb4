//! The polynomial-chaos surrogate of a study: the projection of its last complete level,
//! evaluated at given inputs (`pulsescope predict`, the workbench's scan mode).
//!
//! ```text
//! y(x) ~ sum_t c_t Psi_t(xi(x)),   xi_i = T_i(x_i)
//! ```
//! with `T_i` the map of input i to its reference variable ([`Distribution::to_reference`]:
//! `xi = (2 x - a - b) / (b - a)` for a uniform U(a, b)), and the output columns those of the
//! statistics ([`StatsContext::artery_column`]).
//! The coefficients are those the statistics are computed from (`StatsContext::fit` of the
//! last level whose every point ran), so the surrogate's mean and Sobol' indices are exactly
//! the report's. Decisions:
//! - A surrogate is a fit on the inputs' support: an input outside `[a_i, b_i]` is refused
//!   (polynomials extrapolate badly), with the input, the value and the range in the error.
//! - Inputs not given take their distribution's mean (the study's nominal point).
//! - Inputs are named by the case's input name (`T`, `Qmean`, `xi1`; case-insensitive) or, for
//!   the inflow parameters, by the command-line name the scan uses (`period-s`,
//!   `q-mean-ml-s`, `q-max-ml-s`), in the unit of the case's input (s, ml/s, m/s, 1).

use super::case::Parameter;
use super::scan::{ScanParam, ScanParams};
use super::stats::{ArteryInfo, PointResult, StatsContext};
use super::{Qoi, Study, StudyError};
use crate::uq::{Distribution, Pce};

/// Why a surrogate cannot be built or evaluated.
#[derive(Debug, thiserror::Error)]
pub enum SurrogateError {
    #[error(
        "no level of the study is complete yet ({ok} of {needed} points of level 1 ran): the \
         surrogate needs every point of a level"
    )]
    NoCompleteLevel { ok: usize, needed: usize },
    #[error(
        "no level of the study is complete, and none can be: point {key} of level 1 failed \
         ({reason}); the surrogate needs every point of a level"
    )]
    FailedLevel { key: String, reason: String },
    #[error("{found} input values given, the study has {expected} inputs ({names})")]
    InputCount {
        found: usize,
        expected: usize,
        names: String,
    },
    #[error("unknown input `{name}`: the study's inputs are {allowed}")]
    UnknownInput { name: String, allowed: String },
    #[error("input `{name}` is given twice")]
    Duplicate { name: String },
    #[error("input {name} = {value}: not a finite number")]
    NotFinite { name: String, value: f64 },
    #[error(
        "input {name} = {value} {unit} is outside the study's range [{low}, {high}] {unit}: the \
         surrogate is a fit on that range only"
    )]
    OutOfRange {
        name: String,
        value: f64,
        unit: String,
        low: f64,
        high: f64,
    },
    #[error(
        "the scan's {param} = {value} differs from the study's fixed value {fixed}, and the study \
         has no input for it"
    )]
    NotAnInput {
        param: &'static str,
        value: f64,
        fixed: f64,
    },
    #[error(transparent)]
    Study(#[from] StudyError),
}

/// One input of the surrogate.
#[derive(Clone, Debug, PartialEq)]
pub struct SurrogateInput {
    pub name: String,
    pub unit: String,
    pub low: f64,
    pub high: f64,
    pub mean: f64,
    /// The input's distribution (its support is `[low, high]`).
    pub distribution: Distribution,
    /// The scan parameter that sets the same model parameter, if any.
    pub scan: Option<ScanParam>,
}

/// The surrogate of one complete level.
#[derive(Clone, Debug)]
pub struct Surrogate {
    /// The level projected, its grid points and the chaos order.
    pub level: usize,
    pub points: usize,
    pub order: usize,
    pub inputs: Vec<SurrogateInput>,
    pub quantities: Vec<Qoi>,
    pub arteries: Vec<ArteryInfo>,
    /// The layout of the chaos' outputs (the study's statistics context).
    ctx: StatsContext,
    pce: Pce,
    /// The study's fixed inflow values [s, ml/s, ml/s] (for [`Surrogate::scan_inputs`]).
    fixed_inflow: [f64; 3],
}

/// The surrogate's values at one input point.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Every input's value (given or mean), in the input's unit.
    pub inputs: Vec<f64>,
    /// Reference coordinates in [-1, 1].
    pub xi: Vec<f64>,
    /// `values[q][a]`: quantity q (case order) at artery a (network order), SI units.
    pub values: Vec<Vec<f64>>,
}

impl Prediction {
    /// The value of `qoi` at vessel index `a`, if the study keeps that quantity.
    pub fn value(&self, quantities: &[Qoi], a: usize, qoi: Qoi) -> Option<f64> {
        let q = quantities.iter().position(|&x| x == qoi)?;
        self.values.get(q)?.get(a).copied()
    }
}

fn scan_param_of(p: &Parameter) -> Option<ScanParam> {
    match p {
        Parameter::Period => Some(ScanParam::Period),
        Parameter::QMean => Some(ScanParam::QMean),
        Parameter::QMax => Some(ScanParam::QMax),
        Parameter::C0 { .. } | Parameter::KlMode { .. } | Parameter::Setting(_) => None,
    }
}

impl Surrogate {
    /// The surrogate of the last complete level of `points` (point results of the study's
    /// target grid, as [`Study::points_from_store`] gives them).
    pub fn from_points(study: &Study, points: &[PointResult]) -> Result<Self, SurrogateError> {
        let ctx = &study.ctx;
        let complete = |n: usize| {
            points.len() >= n && points[..n].iter().all(|p| matches!(p, PointResult::Ok(_)))
        };
        let failed_first = points[..ctx.points_at(1).min(points.len())]
            .iter()
            .find_map(|p| match p {
                PointResult::Failed(f) => Some(f),
                _ => None,
            });
        let level = (1..=study.level)
            .rev()
            .find(|&l| complete(ctx.points_at(l)))
            .ok_or_else(|| match failed_first {
                Some(f) => SurrogateError::FailedLevel {
                    key: f.key.clone(),
                    reason: f.reason.clone(),
                },
                None => SurrogateError::NoCompleteLevel {
                    ok: points[..ctx.points_at(1).min(points.len())]
                        .iter()
                        .filter(|p| matches!(p, PointResult::Ok(_)))
                        .count(),
                    needed: ctx.points_at(1),
                },
            })?;
        let rows: Vec<&[f64]> = points[..ctx.points_at(level)]
            .iter()
            .filter_map(|p| match p {
                PointResult::Ok(v) => Some(v.as_slice()),
                _ => None,
            })
            .collect();
        let fit = ctx.fit(level, &rows).map_err(StudyError::from)?;
        let inputs = study
            .case
            .inputs
            .iter()
            .map(|i| {
                let (low, high) = i.distribution.support();
                SurrogateInput {
                    name: i.name.clone(),
                    unit: i.parameter.unit().into(),
                    low,
                    high,
                    mean: i.distribution.mean(),
                    distribution: i.distribution,
                    scan: scan_param_of(&i.parameter),
                }
            })
            .collect();
        let nominal = ScanParams::nominal(&study.case.scenario);
        Ok(Surrogate {
            level,
            points: fit.points,
            order: fit.order,
            inputs,
            quantities: ctx.quantities.clone(),
            arteries: ctx.arteries.clone(),
            ctx: ctx.clone(),
            pce: fit.pce,
            fixed_inflow: [
                nominal.get(ScanParam::Period),
                nominal.get(ScanParam::QMean),
                nominal.get(ScanParam::QMax),
            ],
        })
    }

    /// The index of the input called `name` (case name, case-insensitive, or a scan name).
    pub fn input_index(&self, name: &str) -> Result<usize, SurrogateError> {
        self.inputs
            .iter()
            .position(|i| {
                i.name.eq_ignore_ascii_case(name) || i.scan.is_some_and(|s| s.cli_name() == name)
            })
            .ok_or_else(|| SurrogateError::UnknownInput {
                name: name.into(),
                allowed: self
                    .inputs
                    .iter()
                    .map(|i| match i.scan {
                        Some(s) => format!("{} ({})", i.name, s.cli_name()),
                        None => i.name.clone(),
                    })
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The prediction at named inputs (others at their mean), in the inputs' units.
    pub fn predict(&self, given: &[(String, f64)]) -> Result<Prediction, SurrogateError> {
        let mut x: Vec<Option<f64>> = vec![None; self.inputs.len()];
        for (name, v) in given {
            let i = self.input_index(name)?;
            if x[i].is_some() {
                return Err(SurrogateError::Duplicate {
                    name: self.inputs[i].name.clone(),
                });
            }
            x[i] = Some(*v);
        }
        let x: Vec<f64> = x
            .iter()
            .zip(&self.inputs)
            .map(|(v, i)| v.unwrap_or(i.mean))
            .collect();
        self.predict_physical(&x)
    }

    /// The prediction at every input's value, in order and in the inputs' units.
    pub fn predict_physical(&self, x: &[f64]) -> Result<Prediction, SurrogateError> {
        if x.len() != self.inputs.len() {
            return Err(SurrogateError::InputCount {
                found: x.len(),
                expected: self.inputs.len(),
                names: self
                    .inputs
                    .iter()
                    .map(|i| i.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let mut xi = Vec::with_capacity(x.len());
        for (&v, i) in x.iter().zip(&self.inputs) {
            if !v.is_finite() {
                return Err(SurrogateError::NotFinite {
                    name: i.name.clone(),
                    value: v,
                });
            }
            // The support's ends are inside (a relative slack of 1e-12 for rounding).
            let slack = 1e-12 * (i.high - i.low);
            if v < i.low - slack || v > i.high + slack {
                return Err(SurrogateError::OutOfRange {
                    name: i.name.clone(),
                    value: v,
                    unit: i.unit.clone(),
                    low: i.low,
                    high: i.high,
                });
            }
            // Within the slack, a value just outside maps to the support's end.
            xi.push(i.distribution.to_reference(v).clamp(-1.0, 1.0));
        }
        let y = self.pce.evaluate(&xi);
        let values = (0..self.quantities.len())
            .map(|q| {
                (0..self.arteries.len())
                    .map(|a| y[(0, self.ctx.artery_column(q, a))])
                    .collect()
            })
            .collect();
        Ok(Prediction {
            inputs: x.to_vec(),
            xi,
            values,
        })
    }

    /// `E[qoi at artery a | input = x]` at reference coordinates `ts` in [-1, 1] (the other
    /// inputs averaged out: [`Pce::conditional_mean`] of that output), SI units; `None` for a
    /// quantity the study does not keep or an index out of range.
    pub fn conditional_mean(
        &self,
        qoi: Qoi,
        artery: usize,
        input: usize,
        ts: &[f64],
    ) -> Option<Vec<f64>> {
        let q = self.ctx.quantity_index(qoi)?;
        if artery >= self.arteries.len() || input >= self.inputs.len() {
            return None;
        }
        Some(
            self.pce
                .conditional_mean(self.ctx.artery_column(q, artery), input, ts),
        )
    }

    /// The inputs that correspond to a scan state: the scan's T, Qmean, Qmax go to the inputs
    /// with those parameters; a scan parameter the study has no input for must be at the
    /// study's fixed value (stiffness at 1), or there is no surrogate of that state.
    pub fn scan_inputs(&self, p: &ScanParams) -> Result<Vec<(String, f64)>, SurrogateError> {
        let mut given = Vec::new();
        for (k, sp) in [ScanParam::Period, ScanParam::QMean, ScanParam::QMax]
            .into_iter()
            .enumerate()
        {
            let v = p.get(sp);
            match self.inputs.iter().find(|i| i.scan == Some(sp)) {
                Some(i) => given.push((i.name.clone(), v)),
                None => {
                    let fixed = self.fixed_inflow[k];
                    if (v - fixed).abs() > 1e-9 * fixed.abs().max(1.0) {
                        return Err(SurrogateError::NotAnInput {
                            param: sp.label(),
                            value: v,
                            fixed,
                        });
                    }
                }
            }
        }
        let stiff = p.get(ScanParam::Stiffness);
        if (stiff - 1.0).abs() > 1e-12 {
            return Err(SurrogateError::NotAnInput {
                param: ScanParam::Stiffness.label(),
                value: stiff,
                fixed: 1.0,
            });
        }
        Ok(given)
    }
}
