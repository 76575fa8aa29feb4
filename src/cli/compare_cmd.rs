//! `pulsescope report A --compare B`: two studies' statistics side by side (two networks, two
//! cases, two levels): per artery (or group) and quantity, the mean, the std and each
//! input's first-order (S1) and total (ST) Sobol' index of A and of B and their difference
//! B - A, each from its study's last complete level (as `report` shows it).
//!
//! Arteries are matched by id and groups by name, inputs by name and quantities by name; one
//! that only one study has is shown with the other side empty (`-` in the table, `null` in
//! JSON, an empty CSV field), never dropped; so is a statistic a side does not define (the
//! std and indices of a one-run level, the indices of a constant: [`Defined`]).

use super::output::Defined;
use super::report_cmd::{By, ReportArgs};
use super::{CliError, Format};
use crate::study::stats::{LevelStatistics, QoiStatistics};
use crate::study::{store, Qoi, Study};
use crate::uq::sobol::{first_label, total_label};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// One study of a comparison: where it is and what its statistics are of.
#[derive(Serialize)]
struct Side {
    dir: String,
    case: String,
    network: String,
    study: String,
    level: usize,
    points: usize,
    order: usize,
    inputs: Vec<String>,
    #[serde(skip)]
    stats: LevelStatistics,
}

/// A statistic of A and B and their difference B - A (null where one side has none).
#[derive(Serialize, Clone, Copy)]
struct Pair {
    a: Option<f64>,
    b: Option<f64>,
    difference: Option<f64>,
}

impl Pair {
    fn new(a: Option<f64>, b: Option<f64>) -> Pair {
        Pair {
            a,
            b,
            difference: a.zip(b).map(|(a, b)| b - a),
        }
    }
}

/// An input's index in both studies.
#[derive(Serialize)]
struct InputPair {
    input: String,
    #[serde(flatten)]
    values: Pair,
}

/// One artery (or group) and quantity.
#[derive(Serialize)]
struct Row {
    scope: &'static str,
    id: Option<u32>,
    name: String,
    group: String,
    qoi: &'static str,
    unit: &'static str,
    mean: Pair,
    std: Pair,
    first: Vec<InputPair>,
    total: Vec<InputPair>,
}

#[derive(Serialize)]
struct CompareJson<'a> {
    a: &'a Side,
    b: &'a Side,
    difference: &'static str,
    definitions: &'static str,
    rows: &'a [Row],
}

const DEFINITIONS: &str = "per artery (or group) and quantity, each study's statistics of its last complete level (as `pulsescope report` shows them): mean and std in the row's unit, first = first-order Sobol' index S1 and total = total index ST of each input; difference = b - a; null where one study does not have the artery, group, quantity or input, or does not define the statistic (a one-run level has no std and no index, a constant quantity no index).";

/// Opens a study directory and its last complete level's statistics.
fn side(dir: &Path) -> Result<(Study, Side), CliError> {
    let opened = store::open(dir)?;
    let contents = opened.read()?;
    let r = &contents.read;
    if let Some(w) = super::status::unused_warning(dir, r.rejected.len(), r.conflicts.len()) {
        eprintln!("{w}");
    }
    let st = opened.study.statistics(&contents.points)?;
    let Some(stats) = st.statistics else {
        return Err(CliError::failed(format!(
            "{}: {}; nothing to compare",
            dir.display(),
            super::status::status_note(&st)
        )));
    };
    let study = opened.study;
    let s = Side {
        dir: dir.display().to_string(),
        case: study.case.name.clone(),
        network: study.case.network.clone(),
        study: study.id.to_string(),
        level: stats.level,
        points: stats.points,
        order: stats.order,
        inputs: stats.inputs.clone(),
        stats,
    };
    Ok((study, s))
}

/// Names in `a`'s order, then those only `b` has.
fn union<T: PartialEq + Clone>(a: &[T], b: &[T]) -> Vec<T> {
    let mut out = a.to_vec();
    out.extend(b.iter().filter(|x| !a.contains(x)).cloned());
    out
}

/// One scope's entries: `(id, name, group, its quantities)`.
type Entry<'a> = (Option<u32>, &'a str, &'a str, &'a [QoiStatistics]);

fn entries(s: &LevelStatistics, by: By) -> Vec<Entry<'_>> {
    match by {
        By::Artery => s
            .arteries
            .iter()
            .map(|a| {
                (
                    Some(a.info.id),
                    a.info.name.as_str(),
                    a.info.group.as_str(),
                    a.quantities.as_slice(),
                )
            })
            .collect(),
        By::Group => s
            .groups
            .iter()
            .map(|g| {
                (
                    None,
                    g.name.as_str(),
                    g.name.as_str(),
                    g.quantities.as_slice(),
                )
            })
            .collect(),
    }
}

/// The rows of the comparison, in A's order of arteries (or groups), then B's others.
fn rows(a: &Side, b: &Side, by: By, qoi: Option<Qoi>, quantities: &[Qoi]) -> Vec<Row> {
    let (ea, eb) = (entries(&a.stats, by), entries(&b.stats, by));
    let same = |x: &Entry, y: &Entry| match by {
        By::Artery => x.0 == y.0,
        By::Group => x.1 == y.1,
    };
    let mut keys: Vec<&Entry> = ea.iter().collect();
    keys.extend(eb.iter().filter(|y| !ea.iter().any(|x| same(x, y))));
    let inputs = union(&a.inputs, &b.inputs);
    let mut out = Vec::new();
    for key in keys {
        let qa = ea.iter().find(|x| same(x, key)).map(|x| x.3);
        let qb = eb.iter().find(|x| same(x, key)).map(|x| x.3);
        for &q in quantities.iter().filter(|q| qoi.is_none_or(|x| x == **q)) {
            let sa = qa.and_then(|v| v.iter().find(|x| x.qoi == q));
            let sb = qb.and_then(|v| v.iter().find(|x| x.qoi == q));
            let unit = q.unit();
            let mean = Pair::new(
                sa.map(|s| unit.from_si(s.stats.mean)),
                sb.map(|s| unit.from_si(s.stats.mean)),
            );
            // Undefined on a side (one run, or a constant output): null there.
            let std = |side: &Side, s: Option<&QoiStatistics>| {
                let s = s?;
                Defined::of(side.order, &s.stats).std(unit.from_si(s.stats.std))
            };
            let std = Pair::new(std(a, sa), std(b, sb));
            let index = |first: bool| -> Vec<InputPair> {
                let pick = |side: &Side, s: Option<&QoiStatistics>, name: &String| {
                    let i = side.inputs.iter().position(|n| n == name)?;
                    let s = s?;
                    Defined::of(side.order, &s.stats).index(if first {
                        s.stats.first[i]
                    } else {
                        s.stats.total[i]
                    })
                };
                inputs
                    .iter()
                    .map(|n| InputPair {
                        input: n.clone(),
                        values: Pair::new(pick(a, sa, n), pick(b, sb, n)),
                    })
                    .collect()
            };
            out.push(Row {
                scope: match by {
                    By::Artery => "artery",
                    By::Group => "group",
                },
                id: key.0,
                name: key.1.to_string(),
                group: key.2.to_string(),
                qoi: q.name(),
                unit: unit.symbol(),
                mean,
                std,
                first: index(true),
                total: index(false),
            });
        }
    }
    out
}

/// `pulsescope report A --compare B`.
pub fn compare(args: &ReportArgs, b_dir: &Path) -> Result<(), CliError> {
    let (sa, a) = side(&args.dir)?;
    let (sb, b) = side(b_dir)?;
    let quantities = union(&sa.case.quantities, &sb.case.quantities);
    let qoi = match args.format {
        Format::Table => Some(args.qoi.unwrap_or(Qoi::Pp)),
        Format::Json | Format::Csv => args.qoi,
    };
    if let Some(q) = qoi {
        if !quantities.contains(&q) {
            return Err(CliError::input(format!(
                "--qoi {}: neither study keeps it; they keep {}",
                q.name(),
                quantities
                    .iter()
                    .map(|q| q.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    let rows = rows(&a, &b, args.by, qoi, &quantities);
    let mut out = std::io::stdout().lock();
    let res = match args.format {
        Format::Json => {
            let j = CompareJson {
                a: &a,
                b: &b,
                difference: "b - a",
                definitions: DEFINITIONS,
                rows: &rows,
            };
            serde_json::to_writer_pretty(&mut out, &j)
                .map_err(std::io::Error::other)
                .and_then(|_| writeln!(out))
        }
        Format::Csv => write_csv(&mut out, &rows).map_err(std::io::Error::other),
        Format::Table => write_table(&mut out, &a, &b, &rows),
    };
    match res {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::failed(format!("writing the comparison: {e}")))
        }
        _ => Ok(()),
    }
}

/// The statistics of a row in order, each with its label: mean, std, then S1 and ST of each
/// input.
fn labelled(r: &Row) -> Vec<(String, Pair)> {
    let mut v = vec![("mean".to_string(), r.mean), ("std".to_string(), r.std)];
    v.extend(r.first.iter().map(|i| (first_label(&i.input), i.values)));
    v.extend(r.total.iter().map(|i| (total_label(&i.input), i.values)));
    v
}

/// Long CSV: one line per row and statistic.
fn write_csv(out: &mut impl Write, rows: &[Row]) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "scope",
        "id",
        "name",
        "group",
        "qoi",
        "unit",
        "statistic",
        "a",
        "b",
        "difference",
    ])?;
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    for r in rows {
        for (label, p) in labelled(r) {
            w.write_record([
                r.scope.to_string(),
                r.id.map_or(String::new(), |i| i.to_string()),
                r.name.clone(),
                r.group.clone(),
                r.qoi.to_string(),
                r.unit.to_string(),
                label,
                opt(p.a),
                opt(p.b),
                opt(p.difference),
            ])?;
        }
    }
    w.flush()?;
    Ok(())
}

/// The table: the two studies, then per row its statistics as lines of A, B and B - A.
fn write_table(out: &mut impl Write, a: &Side, b: &Side, rows: &[Row]) -> std::io::Result<()> {
    for (tag, s) in [("A", a), ("B", b)] {
        writeln!(
            out,
            "{tag}: {} (case `{}` on {}, level {}: {} points, order {}; inputs {})",
            s.dir,
            s.case,
            s.network,
            s.level,
            s.points,
            s.order,
            s.inputs.join(", ")
        )?;
    }
    if let Some(r) = rows.first() {
        writeln!(
            out,
            "\n{} [{}]: mean and std in {}, Sobol' indices S1 (first order) and ST (total); \
             B - A",
            r.qoi, r.unit, r.unit
        )?;
    }
    writeln!(
        out,
        "{:>3} {:<24} {:<10} {:>11} {:>11} {:>11}",
        "id", "name", "statistic", "A", "B", "B - A"
    )?;
    let cell = |x: Option<f64>, signed: bool| match x {
        None => "-".to_string(),
        Some(v) if signed => format!("{v:+.4}"),
        Some(v) => format!("{v:.4}"),
    };
    for r in rows {
        for (k, (label, p)) in labelled(r).into_iter().enumerate() {
            let (id, name) = if k == 0 {
                (
                    r.id.map_or("-".to_string(), |i| i.to_string()),
                    super::output::truncate(&r.name, 24),
                )
            } else {
                (String::new(), String::new())
            };
            writeln!(
                out,
                "{id:>3} {name:<24} {label:<10} {:>11} {:>11} {:>11}",
                cell(p.a, false),
                cell(p.b, false),
                cell(p.difference, true)
            )?;
        }
    }
    Ok(())
}
