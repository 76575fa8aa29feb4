//! The `[[input]]` tables: which parameter each input sets and its distribution.

use super::field::{C0Field, FieldQuantity};
use super::raw::{Closed, Family, ParameterName, RawInput};
use super::setting::{Domain, Setting};
use super::targets::{self, target_key};
use super::{num, Input, Parameter, Res, V};
use crate::inflow::Inflow;
use crate::network::Network;
use crate::preset::Scenario;
use crate::units::mls_to_m3s;
use crate::uq::Distribution;

/// Every input, in file order; `network` is the network preset's name as written.
pub(super) fn inputs(
    v: &V<'_>,
    raw: Vec<RawInput>,
    scenario: &Scenario,
    network: &str,
    field: Option<&C0Field>,
) -> Res<Vec<Input>> {
    if raw.is_empty() {
        return Err(v.missing("input", "at least one [[input]] table"));
    }
    let mut inputs: Vec<Input> = Vec::new();
    let as_written: Vec<String> = raw.iter().map(written).collect();
    for (i, r) in raw.into_iter().enumerate() {
        let input = input(v, i, &r, &inputs, scenario, network, field)?;
        inputs.push(input);
    }
    check_modes(v, field, &inputs)?;
    check_inflow_corner(v, scenario, &inputs, &as_written)?;
    Ok(inputs)
}

/// Input `i`, given the inputs before it.
fn input(
    v: &V<'_>,
    i: usize,
    r: &RawInput,
    before: &[Input],
    scenario: &Scenario,
    network: &str,
    field: Option<&C0Field>,
) -> Res<Input> {
    let at = |f: &str| format!("input[{i}].{f}");
    let name = r
        .name
        .clone()
        .ok_or_else(|| v.missing(&at("name"), "a short name (e.g. \"T\")"))?;
    if let Err(c) = crate::preset::printable(&name) {
        return Err(v.invalid(
            &at("name"),
            format!("{name:?}"),
            format!(
                "text without control characters (it has U+{:04X})",
                c as u32
            ),
        ));
    }
    if before.iter().any(|x| x.name == name) {
        return Err(v.invalid(
            &at("name"),
            format!("\"{name}\""),
            "a name no other input has",
        ));
    }
    let pname = match &r.parameter {
        None => return Err(v.missing(&at("parameter"), &ParameterName::allowed())),
        Some(Closed::Unknown(other)) => {
            return Err(v.invalid(
                &at("parameter"),
                format!("\"{other}\""),
                ParameterName::allowed(),
            ))
        }
        Some(Closed::Known(p)) => *p,
    };
    let parameter = parameter(v, i, r, pname, before, scenario, field)?;
    let quoted = format!("\"{}\"", pname.name());
    if matches!(
        parameter,
        Parameter::Period | Parameter::QMean | Parameter::QMax
    ) {
        if before.iter().any(|x| x.parameter == parameter) {
            return Err(v.invalid(&at("parameter"), quoted, "each inflow parameter once"));
        }
        if !matches!(scenario.inflow, Inflow::Stevens(_)) {
            return Err(v.invalid(&at("parameter"), quoted, format!("inflow inputs need a network preset with a Stevens inflow (`{network}` has another kind)")));
        }
    }
    let distribution = input_distribution(v, i, r, &parameter, field)?;
    check_domain(v, i, r, pname, &parameter, &distribution, &scenario.network)?;
    Ok(Input {
        name,
        parameter,
        distribution,
    })
}

/// The model parameter of input `i`.
fn parameter(
    v: &V<'_>,
    i: usize,
    r: &RawInput,
    name: ParameterName,
    before: &[Input],
    scenario: &Scenario,
    field: Option<&C0Field>,
) -> Res<Parameter> {
    let at = |f: &str| format!("input[{i}].{f}");
    Ok(match name {
        ParameterName::Period => Parameter::Period,
        ParameterName::QMean => Parameter::QMean,
        ParameterName::QMax => Parameter::QMax,
        ParameterName::C0 => {
            let id = r
                .artery
                .ok_or_else(|| v.missing(&at("artery"), "the id of the artery whose c0 varies"))?;
            let vessel = scenario.network.index_of(id).ok_or_else(|| {
                v.invalid(
                    &at("artery"),
                    id.to_string(),
                    format!("an artery id of network `{}`", scenario.network.name),
                )
            })?;
            if field.is_some_and(|f| f.applied && f.arteries.contains(&id)) {
                return Err(v.invalid(
                    &at("artery"),
                    id.to_string(),
                    "an artery outside the applied [field] path",
                ));
            }
            Parameter::C0 { vessel, id }
        }
        ParameterName::Vessel(factor) => {
            let target = targets::vessels(v, i, r, &scenario.network)?;
            let clash = field.filter(|f| f.applied).and_then(|f| {
                target
                    .members
                    .iter()
                    .find(|m| f.vessels.contains(m))
                    .map(|&m| scenario.network.vessels[m].id)
            });
            if let Some(id) = clash {
                return Err(v.invalid(
                    &at(target_key(&target.scope)),
                    target.scope.written(),
                    format!("arteries outside the applied [field] path (artery {id} is on it: the field sets its wall)"),
                ));
            }
            Parameter::Setting(Setting::Vessel { factor, target })
        }
        ParameterName::Outlet(factor) => {
            let target = targets::outlets(v, i, r, factor, &scenario.network)?;
            Parameter::Setting(Setting::Outlet { factor, target })
        }
        ParameterName::Network(s) => {
            let setting = s.setting();
            targets::none(v, i, r, &setting, scenario)?;
            Parameter::Setting(setting)
        }
        ParameterName::KlMode => {
            let f =
                field.ok_or_else(|| v.missing("field", "a [field] table for kl_mode inputs"))?;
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
            if before
                .iter()
                .any(|x| x.parameter == Parameter::KlMode { mode: m - 1 })
            {
                return Err(v.invalid(&at("mode"), m.to_string(), "each mode once"));
            }
            Parameter::KlMode { mode: m - 1 }
        }
    })
}

/// Every grid point of input `i` must be a value its parameter admits (a positive flow, a
/// factor > 0, a total-resistance factor above R1 / (R1 + R2) of every outlet it scales):
/// refused here, before a study starts, rather than by a failing run.
fn check_domain(
    v: &V<'_>,
    i: usize,
    r: &RawInput,
    pname: ParameterName,
    parameter: &Parameter,
    distribution: &Distribution,
    net: &Network,
) -> Res<()> {
    let at = |f: &str| format!("input[{i}].{f}");
    let (lo, hi) = distribution.support();
    let (domain, floor, why) = match parameter {
        Parameter::KlMode { .. } => return Ok(()),
        Parameter::Period | Parameter::QMean | Parameter::QMax | Parameter::C0 { .. } => {
            (Domain::Positive, None, String::new())
        }
        Parameter::Setting(s) => {
            let floor = match s {
                Setting::Outlet { factor, target } => target
                    .members
                    .iter()
                    .map(|&k| (factor.lower_limit(&net.outlets[k].1), k))
                    .filter(|(l, _)| *l > 0.0)
                    .max_by(|a, b| a.0.total_cmp(&b.0)),
                _ => None,
            };
            let why = floor.map_or(String::new(), |(l, k)| {
                format!(
                    "; above R1 / (R1 + R2) = {} of the outlet of artery {} (R2 = x (R1 + R2) - R1 must stay > 0)",
                    num(l),
                    net.vessels[net.outlets[k].0].id
                )
            });
            (s.domain(), floor.map(|f| f.0), why)
        }
    };
    let ok = domain.admits(lo) && domain.admits(hi) && floor.is_none_or(|f| lo > f);
    if ok {
        return Ok(());
    }
    // Name what the file says: `min` when it is written, else the fields the lower
    // bound was derived from (mean with std or half_width_percent, or the field).
    let (field, value) = match r.min {
        Some(_) => (at("min"), num(lo)),
        None => (
            format!("input[{i}] ({})", written(r)),
            format!("a range [{}, {}] of its grid points", num(lo), num(hi)),
        ),
    };
    Err(v.invalid(
        &field,
        value,
        format!(
            "values {} at every grid point ({} must stay {}{why})",
            domain.describe(),
            pname.name(),
            domain.describe()
        ),
    ))
}

/// The distribution of input `i`: U(-sqrt 3, sqrt 3) for a KL variable, the field's
/// statistics over the artery for `match_field = true`, else the given one.
fn input_distribution(
    v: &V<'_>,
    i: usize,
    r: &RawInput,
    parameter: &Parameter,
    field: Option<&C0Field>,
) -> Res<Distribution> {
    let at = |f: &str| format!("input[{i}].{f}");
    match parameter {
        Parameter::KlMode { .. } => {
            if r.has_distribution() || r.match_field.is_some() {
                return Err(v.invalid(
                    &at("mean"),
                    "a distribution",
                    "no distribution fields: KL variables are U(-sqrt 3, sqrt 3)",
                ));
            }
            Ok(Distribution::unit_uniform())
        }
        Parameter::C0 { id, .. } if r.match_field == Some(true) => {
            let f = field
                .ok_or_else(|| v.missing("field", "a [field] table for match_field = true"))?;
            if f.quantity != FieldQuantity::C0 {
                return Err(v.invalid(
                    &at("match_field"),
                    "true",
                    format!(
                        "a [field] on c0 (this one is on {}): match_field sets c0 from the field",
                        f.quantity.name()
                    ),
                ));
            }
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
            if r.has_distribution() {
                return Err(v.invalid(
                    &at("match_field"),
                    "true",
                    "match_field alone, without min/max/mean/std",
                ));
            }
            let (m, s) = f.artery_average(k);
            Distribution::uniform_mean_std(m, s)
                .map_err(|e| v.invalid(&at("match_field"), "true", e.to_string()))
        }
        _ => distribution(v, r, i),
    }
}

/// An applied field needs a kl_mode input for each of its modes.
fn check_modes(v: &V<'_>, field: Option<&C0Field>, inputs: &[Input]) -> Res<()> {
    let Some(f) = field.filter(|f| f.applied) else {
        return Ok(());
    };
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
    Ok(())
}

/// The worst inflow corner (largest Qmean with smallest Qmax) must admit a Stevens phase.
/// The distribution fields of an input as written, for messages about a bound derived from
/// them (`mean = 296, half_width_percent = 10`).
fn written(r: &RawInput) -> String {
    let family = match &r.distribution {
        Some(Closed::Known(f)) => Some(format!("distribution = \"{}\"", f.name())),
        Some(Closed::Unknown(f)) => Some(format!("distribution = {f:?}")),
        None => None,
    };
    let parts: Vec<String> = family
        .into_iter()
        .chain(
            given(r)
                .iter()
                .filter_map(|(k, x)| x.map(|x| format!("{k} = {}", num(x)))),
        )
        .chain(r.match_field.map(|m| format!("match_field = {m}")))
        .collect();
    if parts.is_empty() {
        "no distribution".into()
    } else {
        parts.join(", ")
    }
}

/// The worst inflow corner (largest Qmean with smallest Qmax) must admit a Stevens phase.
/// The message names the inputs as written (`as_written`, file order) and the corner.
fn check_inflow_corner(
    v: &V<'_>,
    scenario: &Scenario,
    inputs: &[Input],
    as_written: &[String],
) -> Res<()> {
    let Inflow::Stevens(b) = &scenario.inflow else {
        return Ok(());
    };
    let named = |p: &Parameter, key: &str, nominal: f64| {
        inputs
            .iter()
            .position(|x| &x.parameter == p)
            .map_or(format!("the network's {key} = {}", num(nominal)), |i| {
                format!("input[{i}] ({key}: {})", as_written[i])
            })
    };
    let range = |p: &Parameter, nominal: f64| {
        inputs
            .iter()
            .find(|x| &x.parameter == p)
            .map_or((nominal, nominal), |x| x.distribution.support())
    };
    let (_, qmean_hi) = range(&Parameter::QMean, b.q_mean * 1e6);
    let (qmax_lo, _) = range(&Parameter::QMax, b.q_max * 1e6);
    match b.with_values(None, Some(mls_to_m3s(qmean_hi)), Some(mls_to_m3s(qmax_lo))) {
        Ok(_) => Ok(()),
        Err(e) => Err(v.invalid(
            "input (q_mean_ml_s, q_max_ml_s)",
            format!(
                "{} with {}: largest Qmean {} ml/s with smallest Qmax {} ml/s",
                named(&Parameter::QMean, "q_mean_ml_s", b.q_mean * 1e6),
                named(&Parameter::QMax, "q_max_ml_s", b.q_max * 1e6),
                num(qmean_hi),
                num(qmax_lo)
            ),
            format!("ranges for which every grid point has a Stevens phase: {e}"),
        )),
    }
}

pub(super) fn distribution(v: &V<'_>, r: &RawInput, i: usize) -> Res<Distribution> {
    let at = |f: &str| format!("input[{i}].{f}");
    let family = match &r.distribution {
        None => Family::Uniform,
        Some(Closed::Known(f)) => *f,
        Some(Closed::Unknown(f)) => {
            return Err(v.invalid(
                &at("distribution"),
                format!("\"{f}\""),
                "\"uniform\" (the default), \"normal\", \"truncated_normal\", \"lognormal\" or \"beta\"",
            ))
        }
    };
    let d = match family {
        Family::Uniform => return uniform(v, r, i),
        Family::Normal => {
            let [m, s] = fields(v, r, i, "normal", ["mean", "std"])?;
            Distribution::normal(m, v.positive(s, &at("std"))?)
        }
        Family::TruncatedNormal => {
            let [m, s, a, b] = fields(v, r, i, "truncated_normal", ["mean", "std", "min", "max"])?;
            Distribution::truncated_normal(m, v.positive(s, &at("std"))?, a, b)
        }
        Family::Lognormal => {
            let [m, s] = fields(v, r, i, "lognormal", ["mean", "std"])?;
            Distribution::lognormal_mean_std(
                v.positive(m, &at("mean"))?,
                v.positive(s, &at("std"))?,
            )
        }
        Family::Beta => {
            let [p, q, a, b] = fields(v, r, i, "beta", ["shape_a", "shape_b", "min", "max"])?;
            Distribution::beta(
                v.positive(p, &at("shape_a"))?,
                v.positive(q, &at("shape_b"))?,
                a,
                b,
            )
        }
    };
    d.map_err(|e| {
        v.invalid(
            &format!("input[{i}] ({})", written(r)),
            written(r),
            e.to_string(),
        )
    })
}

/// The distribution fields of input `i` as written, by name.
fn given(r: &RawInput) -> [(&'static str, Option<f64>); 7] {
    [
        ("min", r.min),
        ("max", r.max),
        ("mean", r.mean),
        ("std", r.std),
        ("half_width_percent", r.half_width_percent),
        ("shape_a", r.shape_a),
        ("shape_b", r.shape_b),
    ]
}

/// Exactly the fields `names` of a `family` distribution, in that order.
fn fields<const N: usize>(
    v: &V<'_>,
    r: &RawInput,
    i: usize,
    family: &str,
    names: [&str; N],
) -> Res<[f64; N]> {
    let at = |f: &str| format!("input[{i}].{f}");
    let all = given(r);
    let list = names.join(" + ");
    if let Some((k, Some(x))) = all.iter().find(|(k, x)| x.is_some() && !names.contains(k)) {
        return Err(v.invalid(
            &at(k),
            num(*x),
            format!("no {k} for a {family} distribution: it takes {list}"),
        ));
    }
    let mut out = [0.0; N];
    for (o, n) in out.iter_mut().zip(names) {
        let x = all.iter().find(|(k, _)| *k == n).and_then(|(_, x)| *x);
        *o = x.ok_or_else(|| v.missing(&at(n), &format!("{list} (a {family} distribution)")))?;
        if !o.is_finite() {
            return Err(v.invalid(&at(n), num(*o), "a finite number"));
        }
    }
    Ok(out)
}

/// A uniform input: min + max, mean + std or mean + half_width_percent.
fn uniform(v: &V<'_>, r: &RawInput, i: usize) -> Res<Distribution> {
    let at = |f: &str| format!("input[{i}].{f}");
    if let Some((k, Some(x))) = [("shape_a", r.shape_a), ("shape_b", r.shape_b)]
        .iter()
        .find(|(_, x)| x.is_some())
    {
        return Err(v.invalid(
            &at(k),
            num(*x),
            "no shape for a uniform input (shape_a and shape_b go with distribution = \"beta\")",
        ));
    }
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
    // The bounds come from several keys (mean with std or half_width_percent): name them all.
    d.map_err(|e| {
        let (lo, hi) = match (r.mean, r.std, r.half_width_percent) {
            (Some(m), Some(s), None) => (m - 3f64.sqrt() * s, m + 3f64.sqrt() * s),
            (Some(m), None, Some(h)) => (m - (m * h / 100.0).abs(), m + (m * h / 100.0).abs()),
            _ => (r.min.unwrap_or(f64::NAN), r.max.unwrap_or(f64::NAN)),
        };
        v.invalid(
            &format!("input[{i}] ({})", written(r)),
            format!("bounds [{}, {}]", num(lo), num(hi)),
            e.to_string(),
        )
    })
}
