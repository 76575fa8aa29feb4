//! `pulsescope predict`: the study's polynomial-chaos surrogate at given inputs, per artery.
//!
//! ```text
//! pulsescope predict studies/inflow --param period-s=0.7 --param q-max-ml-s=700 [--format table|json|csv]
//! ```
//!
//! The surrogate is the projection of the store's last complete level
//! ([`crate::study::surrogate`]); inputs not given are at their mean, inputs outside the
//! study's range are refused. Pressures in mmHg, AD in percent, RM and AF dimensionless
//! ([`crate::study::Qoi::unit`]; the JSON and CSV column names carry the unit: `pp_mmhg`,
//! `ad_percent`).

use super::output::{truncate, write_aligned};
use super::{CliError, Format};
use crate::study::surrogate::{Prediction, Surrogate};
use clap::Args;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// The study's polynomial-chaos surrogate of every artery's quantities at given inputs.
///
/// The surrogate is the projection of the last complete level of the study directory
/// (finished or not); it is defined on the study's input ranges only. Inputs are named by
/// the case's names (T, Qmean, Qmax, xi1, ...) or by the scan's names (period-s,
/// q-mean-ml-s, q-max-ml-s), in the case's units (s, ml/s, m/s, 1); inputs not given take
/// their mean.
#[derive(Args, Debug)]
pub struct PredictArgs {
    /// Study directory.
    pub dir: PathBuf,
    /// An input's value, NAME=VALUE (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// `NAME=VALUE` as a pair; the error names the argument and what is allowed.
fn parse_param(s: &str) -> Result<(String, f64), CliError> {
    let (name, value) = s.split_once('=').ok_or_else(|| {
        CliError::input(format!(
            "--param {s:?}: expected NAME=VALUE (e.g. --param period-s=0.7)"
        ))
    })?;
    let v: f64 = value.trim().parse().map_err(|_| {
        CliError::input(format!(
            "--param {s:?}: the value {value:?} is not a number"
        ))
    })?;
    if !v.is_finite() {
        return Err(CliError::input(format!(
            "--param {s:?}: the value {value:?} is not a finite number"
        )));
    }
    Ok((name.trim().to_string(), v))
}

#[derive(Serialize)]
struct InputJson<'a> {
    name: &'a str,
    unit: &'a str,
    value: f64,
    low: f64,
    high: f64,
}

#[derive(Serialize)]
struct ArteryJson<'a> {
    id: u32,
    name: &'a str,
    group: &'a str,
    /// Column name ([`crate::study::Qoi::column_name`]: `pp_mmhg`, `ad_percent`, `rm`) ->
    /// value in that unit.
    #[serde(flatten)]
    values: std::collections::BTreeMap<String, f64>,
}

#[derive(Serialize)]
struct PredictJson<'a> {
    study: String,
    case: &'a str,
    dir: String,
    surrogate: &'static str,
    level: usize,
    points: usize,
    order: usize,
    inputs: Vec<InputJson<'a>>,
    arteries: Vec<ArteryJson<'a>>,
}

pub fn predict(a: &PredictArgs) -> Result<(), CliError> {
    let given = a
        .params
        .iter()
        .map(|s| parse_param(s))
        .collect::<Result<Vec<_>, _>>()?;
    let opened = crate::study::store::open(&a.dir)?;
    let contents = opened.read()?;
    let r = &contents.read;
    if let Some(w) = super::status::unused_warning(&a.dir, r.rejected.len(), r.conflicts.len()) {
        eprintln!("{w}");
    }
    let points = contents.points;
    let sur = Surrogate::from_points(&opened.study, &points)
        .map_err(|e| CliError::failed(format!("{}: {e}", a.dir.display())))?;
    let pred = sur
        .predict(&given)
        .map_err(|e| CliError::input(format!("{}: {e}", a.dir.display())))?;
    if let Some(w) = constant_warning(&a.dir, &sur) {
        eprintln!("{w}");
    }
    let mut out = std::io::stdout().lock();
    let io = |e: std::io::Error| CliError::failed(e.to_string());
    match a.format {
        Format::Json => {
            let j = PredictJson {
                study: opened.study.id.to_string(),
                case: &opened.study.case.name,
                dir: a.dir.display().to_string(),
                surrogate: "polynomial chaos of the last complete level (not a model run)",
                level: sur.level,
                points: sur.points,
                order: sur.order,
                inputs: sur
                    .inputs
                    .iter()
                    .zip(&pred.inputs)
                    .map(|(i, &value)| InputJson {
                        name: &i.name,
                        unit: &i.unit,
                        value,
                        low: i.low,
                        high: i.high,
                    })
                    .collect(),
                arteries: artery_rows(&sur, &pred)
                    .into_iter()
                    .map(|(k, values)| ArteryJson {
                        id: sur.arteries[k].id,
                        name: &sur.arteries[k].name,
                        group: &sur.arteries[k].group,
                        values: values.into_iter().collect(),
                    })
                    .collect(),
            };
            serde_json::to_writer_pretty(&mut out, &j)
                .map_err(|e| CliError::failed(e.to_string()))?;
            writeln!(out).map_err(io)
        }
        Format::Csv => write_csv(&mut out, &sur, &pred).map_err(io),
        Format::Table => write_table(&mut out, a, &opened.study.case.name, &sur, &pred).map_err(io),
    }
}

/// The warning of an order-0 surrogate (only level 1, one run, complete): it is the run
/// itself at every input, whatever `--param` says.
fn constant_warning(dir: &std::path::Path, sur: &Surrogate) -> Option<String> {
    (sur.order == 0).then(|| {
        format!(
            "warning: {}: the surrogate is constant (order 0: level {} complete, {} run{}): \
             every input gives the values of that run; let the study complete level 2 for a \
             surrogate that varies with the inputs",
            dir.display(),
            sur.level,
            sur.points,
            if sur.points == 1 { "" } else { "s" }
        )
    })
}

/// Per artery (network order): `(vessel index, [(column name, value in report units)])`.
fn artery_rows(sur: &Surrogate, pred: &Prediction) -> Vec<(usize, Vec<(String, f64)>)> {
    (0..sur.arteries.len())
        .map(|k| {
            let values = sur
                .quantities
                .iter()
                .enumerate()
                .map(|(q, qoi)| (qoi.column_name(), qoi.to_display(pred.values[q][k])))
                .collect();
            (k, values)
        })
        .collect()
}

fn write_csv(out: &mut impl Write, sur: &Surrogate, pred: &Prediction) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header: Vec<String> = ["id", "name", "group", "level", "points"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(sur.quantities.iter().map(|q| q.column_name()));
    w.write_record(&header)?;
    for (k, values) in artery_rows(sur, pred) {
        let mut rec = vec![
            sur.arteries[k].id.to_string(),
            sur.arteries[k].name.clone(),
            sur.arteries[k].group.clone(),
            sur.level.to_string(),
            sur.points.to_string(),
        ];
        rec.extend(values.iter().map(|(_, v)| v.to_string()));
        w.write_record(&rec)?;
    }
    w.flush()
}

fn write_table(
    out: &mut impl Write,
    a: &PredictArgs,
    case: &str,
    sur: &Surrogate,
    pred: &Prediction,
) -> std::io::Result<()> {
    writeln!(
        out,
        "SURROGATE (polynomial chaos, not a model run) of study `{case}` in {}: level {}, {} \
         points, order {}",
        a.dir.display(),
        sur.level,
        sur.points,
        sur.order
    )?;
    let inputs: Vec<String> = sur
        .inputs
        .iter()
        .zip(&pred.inputs)
        .map(|(i, v)| format!("{} = {v} {} [{}, {}]", i.name, i.unit, i.low, i.high))
        .collect();
    writeln!(out, "at {}", inputs.join(", "))?;
    let mut header = vec!["id".to_string(), "artery".to_string()];
    header.extend(
        sur.quantities
            .iter()
            .map(|q| format!("{} [{}]", q.name(), q.unit().symbol())),
    );
    let rows: Vec<Vec<String>> = artery_rows(sur, pred)
        .into_iter()
        .map(|(k, values)| {
            let mut r = vec![
                sur.arteries[k].id.to_string(),
                truncate(&sur.arteries[k].name, 28),
            ];
            r.extend(values.iter().map(|(_, v)| format!("{v:.3}")));
            r
        })
        .collect();
    let mut s = String::new();
    write_aligned(&mut s, &header, &rows);
    out.write_all(s.as_bytes())
}
