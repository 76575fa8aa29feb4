//! `pulsescope report`: the statistics of a study directory's last complete level.
//!
//! ```text
//! pulsescope report studies/inflow [--format table|json|csv] [--by artery|group] [--qoi pp]
//!                   [--columns N]
//! ```
//!
//! `report` reads a directory (finished, running or stopped) and prints the statistics of its
//! last complete level, then their convergence ([`super::report_convergence`]).

use super::output::{self, fixed, truncate, Column, Defined, MISSING};
use super::report_convergence::{self, ConvergenceJson};
use super::status::{read_notes, status_note, write_status};
use super::{CliError, Format};
use crate::study::convergence::{StudyConvergence, Thresholds};
use crate::study::stats::{QoiStatistics, StudyStatistics};
use crate::study::store;
use crate::study::{Qoi, Study};
use crate::uq::sobol::{first_label, second_label, total_label};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// Grouping of report rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default)]
pub enum By {
    #[default]
    Artery,
    Group,
}

/// Statistics of a study directory (finished, still running, or stopped part-way).
///
/// Per artery (or group): mean, std, Sobol' first/second/total indices, correlation with each
/// input and the change from the previous complete level, for the last complete level of the
/// grid. Pressures in mmHg, AD in percent (each row names its unit). Artery rows carry the path distance from the aortic root to the
/// midpoint [m] and the bifurcation generation. Group rows are the statistics of the
/// group-averaged quantity. RM = P_b / P_f from Parker & Jones wave separation (amplitudes of
/// the separated waves over the last cycle); AF = PP / PP of artery 5 (right common carotid).
///
/// Ends with the convergence of every kept quantity: the step into the last complete level,
/// judged by the hold-out error and the level change of every statistic, with the thresholds
/// (a study with one complete level cannot be judged).
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Study directory.
    pub dir: PathBuf,
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    #[arg(long, value_enum, default_value = "artery")]
    pub by: By,
    /// Quantity (default: pp for a table, every kept quantity for json/csv).
    #[arg(long, value_parser = super::qoi_parser())]
    pub qoi: Option<Qoi>,
    /// Width of the statistics table in characters: the columns beyond it continue in
    /// further blocks, each repeating id and name [default: the terminal's width, 100 when
    /// the output is not a terminal; 0: each row on one line].
    #[arg(long, value_name = "N")]
    pub columns: Option<usize>,
    /// Another study directory B: per artery (or group) and quantity, the mean, std, S1 and
    /// ST of DIR (A) and B side by side with the differences B - A.
    #[arg(long, value_name = "B")]
    pub compare: Option<PathBuf>,
}

#[derive(Serialize)]
struct Row<'a> {
    scope: &'static str,
    id: Option<u32>,
    name: &'a str,
    group: &'a str,
    path_distance_m: Option<f64>,
    generation: Option<usize>,
    qoi: &'static str,
    unit: &'static str,
    mean: f64,
    /// `None` (JSON `null`) at order 0: one run estimates no spread ([`Defined`]).
    std: Option<f64>,
    /// Sobol' indices and correlations per input (pair): `None` where undefined (order 0,
    /// or an output of zero variance).
    first: Vec<(String, Option<f64>)>,
    second: Vec<(String, Option<f64>)>,
    total: Vec<(String, Option<f64>)>,
    correlation: Vec<(String, Option<f64>)>,
    change_mean: Option<f64>,
    change_std: Option<f64>,
    change_first: Option<f64>,
    change_total: Option<f64>,
}

#[derive(Serialize)]
struct ReportJson<'a> {
    study: String,
    case: &'a str,
    dir: String,
    program_version: &'a str,
    status: String,
    target_level: usize,
    samples: SampleCounts,
    /// Whether the records were computed on the network the case loads now.
    network: &'a store::NetworkCheck,
    levels: &'a [crate::study::LevelStatus],
    failures: &'a [crate::study::FailedPoint],
    field: Option<FieldInfo>,
    definitions: &'static str,
    statistics: Option<StatsJson<'a>>,
    convergence: ConvergenceJson,
}

#[derive(Serialize)]
struct StatsJson<'a> {
    level: usize,
    order: usize,
    points: usize,
    change_from_level: Option<usize>,
    inputs: &'a [String],
    rows: Vec<Row<'a>>,
}

#[derive(Serialize)]
struct SampleCounts {
    records: usize,
    ok: usize,
    failed: usize,
    not_converged: usize,
    torn_discarded: usize,
    /// Records of a point already read from another line or shard file (counted once).
    duplicates_skipped: usize,
    /// Good records of points outside the study's grid (not used).
    outside_grid: usize,
    /// Records used without a checksum (written by an earlier version).
    unchecked: usize,
    /// Lines not used: file, line, key, why, and whether a good record of the key is used.
    rejected: Vec<store::Rejected>,
    /// Keys with records that differ: the first is used.
    conflicts: Vec<store::Conflict>,
    /// Files named like record files that are not regular files (not read).
    skipped_files: Vec<store::Skipped>,
    store_bytes: u64,
}

#[derive(Serialize)]
struct FieldInfo {
    arteries: Vec<u32>,
    length_m: f64,
    correlation_length_m: f64,
    modes: usize,
    variance_fraction: f64,
    applied: bool,
}

const DEFINITIONS: &str = "midpoint of each artery, last cycle: p_mean = cycle mean [mmHg]; p_sys, p_dia = largest and smallest pressure [mmHg]; PP = p_sys - p_dia [mmHg]; AD = (Asys - Adia)/Adia [%]; RM = Pb/Pf [1] with Pf, Pb the amplitudes of the Parker & Jones (1990) separated waves; AF = PP / PP(artery 5, right common carotid) [1]. mean, std, change_mean and change_std are in the row's unit. Group rows: statistics of the group-averaged quantity. Sobol' indices from the PCE coefficients (Sudret 2008): first = first-order S1, second = S2 of each pair, total = ST; change = |level - previous complete level|. Undefined values are null (an empty CSV field, – in the table): std, indices and correlations of an order-0 chaos (one run: level 1), indices and correlations of a quantity of zero variance.";

/// The order of the level the change is measured from (`None` at the first complete level).
fn previous_order(st: &StudyStatistics) -> Option<usize> {
    let from = st.statistics.as_ref()?.change_from_level?;
    st.levels.iter().find(|l| l.level == from).map(|l| l.order)
}

/// The rows of level `st`; `previous` is the order of the level the change is from: a change
/// from an order-0 level (one run) has no std or index change (level 1 defines neither).
fn rows<'a>(
    st: &'a crate::study::LevelStatistics,
    previous: Option<usize>,
    by: By,
    qoi: Option<Qoi>,
) -> Vec<Row<'a>> {
    let names = &st.inputs;
    let spread_change = previous.is_some_and(|o| o > 0);
    let mk = |scope, id, name: &'a str, group: &'a str, dist, gen, q: &QoiStatistics| {
        let unit = q.qoi.unit();
        let f = |x: f64| unit.from_si(x);
        let def = Defined::of(st.order, &q.stats);
        let change = q.change.as_ref().filter(|_| spread_change && def.std);
        let pairs = |v: &[f64]| -> Vec<(String, Option<f64>)> {
            names
                .iter()
                .cloned()
                .zip(v.iter().map(|&x| def.index(x)))
                .collect()
        };
        let mut second = Vec::new();
        for i in 0..names.len() {
            for j in i + 1..names.len() {
                second.push((
                    format!("{}:{}", names[i], names[j]),
                    def.index(q.stats.second[i][j]),
                ));
            }
        }
        Row {
            scope,
            id,
            name,
            group,
            path_distance_m: dist,
            generation: gen,
            qoi: q.qoi.name(),
            unit: unit.symbol(),
            mean: f(q.stats.mean),
            std: def.std(f(q.stats.std)),
            first: pairs(&q.stats.first),
            second,
            total: pairs(&q.stats.total),
            correlation: pairs(&q.stats.correlation),
            change_mean: q.change.as_ref().map(|c| f(c.mean)),
            change_std: change.map(|c| f(c.std)),
            change_first: change.filter(|_| def.indices).map(|c| c.first),
            change_total: change.filter(|_| def.indices).map(|c| c.total),
        }
    };
    let keep = |q: &QoiStatistics| qoi.is_none_or(|x| x == q.qoi);
    let mut out = Vec::new();
    match by {
        By::Artery => {
            for a in &st.arteries {
                for q in a.quantities.iter().filter(|q| keep(q)) {
                    out.push(mk(
                        "artery",
                        Some(a.info.id),
                        &a.info.name,
                        &a.info.group,
                        Some(a.info.path_distance_m),
                        Some(a.info.generation),
                        q,
                    ));
                }
            }
        }
        By::Group => {
            for g in &st.groups {
                for q in g.quantities.iter().filter(|q| keep(q)) {
                    out.push(mk("group", None, &g.name, &g.name, None, None, q));
                }
            }
        }
    }
    out
}

/// `report DIR` (`report DIR --compare B` is `compare_cmd::compare`, dispatched by the caller).
/// The line on an adaptive study's grid ([`crate::study::adaptive_run::describe`]).
fn adaptive_note(
    study: &crate::study::Study,
    stored: &[store::StoredSample],
) -> Result<Option<String>, CliError> {
    if study.case.adaptive.is_none() {
        return Ok(None);
    }
    let r = crate::study::adaptive_run::replay(&study.case, stored)?;
    let inputs = study.case.input_names();
    Ok(Some(crate::study::adaptive_run::describe(&r.grid, &inputs)))
}

pub fn report(a: &ReportArgs) -> Result<(), CliError> {
    if let Some(n) = a.columns {
        output::check_columns(n).map_err(CliError::input)?;
    }
    let opened = store::open(&a.dir)?;
    let store::Contents {
        samples: stored,
        read: rep,
        points,
    } = opened.read()?;
    let (manifest, study) = (&opened.manifest, &opened.study);
    let st = study.statistics(&points)?;
    let conv = StudyConvergence::of_study(&study.ctx, &points, &Thresholds::DEFAULT)
        .map_err(|e| CliError::failed(format!("{}: convergence: {e}", a.dir.display())))?;
    let counts = SampleCounts {
        records: stored.len(),
        ok: stored.iter().filter(|s| s.is_ok()).count(),
        failed: stored.iter().filter(|s| !s.is_ok()).count(),
        not_converged: stored.iter().filter(|s| s.converged == Some(false)).count(),
        torn_discarded: rep.torn,
        duplicates_skipped: rep.duplicates,
        outside_grid: rep.outside_grid,
        unchecked: rep.unchecked,
        rejected: rep.rejected.clone(),
        conflicts: rep.conflicts.clone(),
        skipped_files: rep.skipped.clone(),
        store_bytes: rep.bytes,
    };
    let mut notes = read_notes(&rep, 20);
    notes.extend(opened.network.note());
    notes.extend(adaptive_note(study, &stored)?);
    let field = study.case.field.as_ref().map(|f| FieldInfo {
        arteries: f.arteries.clone(),
        length_m: f.length_m,
        correlation_length_m: f.corr_length_m,
        modes: f.modes,
        variance_fraction: f.variance_fraction(),
        applied: f.applied,
    });
    let qoi = a.qoi;
    let mut out = std::io::stdout().lock();
    let io = |e: std::io::Error| CliError::failed(e.to_string());
    match a.format {
        Format::Json => {
            let rep = ReportJson {
                study: study.id.to_string(),
                case: &study.case.name,
                dir: a.dir.display().to_string(),
                program_version: &manifest.program_version,
                status: status_note(&st),
                target_level: st.target_level,
                samples: counts,
                network: &opened.network,
                levels: &st.levels,
                failures: &st.failures,
                field,
                definitions: DEFINITIONS,
                statistics: st.statistics.as_ref().map(|s| StatsJson {
                    level: s.level,
                    order: s.order,
                    points: s.points,
                    change_from_level: s.change_from_level,
                    inputs: &s.inputs,
                    rows: rows(s, previous_order(&st), a.by, qoi),
                }),
                convergence: ConvergenceJson::new(&study.ctx, &conv),
            };
            serde_json::to_writer_pretty(&mut out, &rep)
                .map_err(|e| CliError::failed(e.to_string()))?;
            writeln!(out).map_err(io)?;
        }
        Format::Csv => {
            let Some(s) = st.statistics.as_ref() else {
                return Err(CliError::failed(status_note(&st)));
            };
            eprintln!("{}", status_note(&st));
            for n in &notes {
                eprintln!("{n}");
            }
            write_csv(&mut out, s, previous_order(&st), a.by, qoi).map_err(io)?;
        }
        Format::Table => print_table(
            &mut out,
            a,
            study,
            manifest,
            &counts,
            &notes,
            field.as_ref(),
            &st,
            qoi,
        )
        .and_then(|()| report_convergence::write_table(&mut out, &study.ctx, &conv))
        .map_err(io)?,
    }
    Ok(())
}

/// The report as a table: the study, its samples, levels and failures, then the statistics.
#[allow(clippy::too_many_arguments)]
fn print_table(
    out: &mut impl Write,
    a: &ReportArgs,
    study: &Study,
    manifest: &store::Manifest,
    counts: &SampleCounts,
    notes: &[String],
    field: Option<&FieldInfo>,
    st: &StudyStatistics,
    qoi: Option<Qoi>,
) -> std::io::Result<()> {
    writeln!(
        out,
        "study `{}` (id {}) in {}, program {}",
        study.case.name,
        study.id,
        a.dir.display(),
        manifest.program_version
    )?;
    writeln!(
        out,
        "samples: {} records ({} ok, {} failed, {} at the cycle cap), {} torn discarded, {:.1} MB",
        counts.records,
        counts.ok,
        counts.failed,
        counts.not_converged,
        counts.torn_discarded,
        counts.store_bytes as f64 / 1e6
    )?;
    for n in notes {
        writeln!(out, "{n}")?;
    }
    if let Some(f) = field {
        writeln!(
            out,
            "c0 field: arteries {:?}, l = {:.3} m, Cl = {:.3} m, {} modes keep {:.2} % of the variance{}",
            f.arteries,
            f.length_m,
            f.correlation_length_m,
            f.modes,
            100.0 * f.variance_fraction,
            if f.applied { "" } else { " (field used only to match c0 of the proximal input)" }
        )
        ?;
    }
    write_status(out, st)?;
    for f in &st.failures {
        writeln!(
            out,
            "  failed: point {} (key {}, level {}, inputs {:?}): {}",
            f.index, f.key, f.level, f.inputs, f.reason
        )?;
    }
    if let Some(s) = st.statistics.as_ref() {
        let width = a.columns.unwrap_or_else(output::default_columns);
        write_table(
            out,
            s,
            previous_order(st),
            a.by,
            qoi.unwrap_or(Qoi::Pp),
            width,
        )?;
    }
    Ok(())
}

fn write_csv(
    out: &mut impl Write,
    s: &crate::study::LevelStatistics,
    previous: Option<usize>,
    by: By,
    qoi: Option<Qoi>,
) -> std::io::Result<()> {
    let names = &s.inputs;
    let mut w = csv::Writer::from_writer(out);
    let mut header: Vec<String> = [
        "scope",
        "id",
        "name",
        "group",
        "path_distance_m",
        "generation",
        "qoi",
        "unit",
        "level",
        "order",
        "mean",
        "std",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    header.extend(names.iter().map(|n| first_label(n)));
    for i in 0..names.len() {
        for j in i + 1..names.len() {
            header.push(second_label(&names[i], &names[j]));
        }
    }
    header.extend(names.iter().map(|n| total_label(n)));
    header.extend(names.iter().map(|n| format!("rho_{n}")));
    header.extend(
        ["change_mean", "change_std", "change_first", "change_total"]
            .iter()
            .map(|x| x.to_string()),
    );
    w.write_record(&header)?;
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    for r in rows(s, previous, by, qoi) {
        let mut rec = vec![
            r.scope.to_string(),
            r.id.map_or(String::new(), |i| i.to_string()),
            r.name.to_string(),
            r.group.to_string(),
            opt(r.path_distance_m),
            r.generation.map_or(String::new(), |g| g.to_string()),
            r.qoi.to_string(),
            r.unit.to_string(),
            s.level.to_string(),
            s.order.to_string(),
            r.mean.to_string(),
            opt(r.std),
        ];
        for list in [&r.first, &r.second, &r.total, &r.correlation] {
            rec.extend(list.iter().map(|(_, v)| opt(*v)));
        }
        rec.extend([
            opt(r.change_mean),
            opt(r.change_std),
            opt(r.change_first),
            opt(r.change_total),
        ]);
        w.write_record(&rec)?;
    }
    w.flush()
}

/// The statistics of one quantity as a table at most `width` characters wide (0: no limit):
/// id and name, then the distance, generation, mean, std and their changes, then the S1, ST
/// and correlation columns, in blocks of [`output::write_wide`] that repeat id and name. One
/// format per kind of column: quantities in their unit with [`Qoi::decimals`], indices and
/// correlations with two decimals, distances in m to the cm; `–` where undefined.
fn write_table(
    out: &mut impl Write,
    s: &crate::study::LevelStatistics,
    previous: Option<usize>,
    by: By,
    qoi: Qoi,
    width: usize,
) -> std::io::Result<()> {
    let unit = qoi.unit().symbol();
    let rows = rows(s, previous, by, Some(qoi));
    let keys: Vec<String> = rows
        .iter()
        .map(|r| {
            let id = r.id.map_or(MISSING.into(), |i| i.to_string());
            format!("{id:>3} {:<24}", truncate(r.name, 24))
        })
        .collect();
    let key_header = format!("{:>3} {:<24}", "id", "name");
    let groups = table_columns(s, &rows, qoi);
    let blocks = output::blocks(key_header.chars().count(), &groups, width).len();
    let mut parts = vec![format!(
        "{} [{unit}] at level {} ({} points, order {})",
        qoi.name(),
        s.level,
        s.points,
        s.order
    )];
    parts.extend(
        s.change_from_level
            .map(|l| format!("change from level {l}")),
    );
    parts.push(format!("mean, std, d_mean, d_std in {unit}"));
    parts.push("indices and correlations to 0.01".into());
    if blocks > 1 {
        parts.push(format!(
            "{blocks} blocks of at most {width} columns (--columns)"
        ));
    }
    writeln!(out)?;
    for line in output::wrap_parts(&parts, "; ", width) {
        writeln!(out, "{line}")?;
    }
    output::write_wide(out, &key_header, &keys, &groups, width)
}

/// The value columns of the table, by kind (see [`write_table`]).
fn table_columns(s: &crate::study::LevelStatistics, rows: &[Row], qoi: Qoi) -> Vec<Vec<Column>> {
    let d = qoi.decimals();
    let col = |label: String, f: &dyn Fn(&Row) -> String| Column {
        label,
        cells: rows.iter().map(f).collect(),
    };
    let base = vec![
        col("dist_m".into(), &|r| fixed(r.path_distance_m, 2)),
        col("gen".into(), &|r| {
            r.generation.map_or(MISSING.into(), |g| g.to_string())
        }),
        col("mean".into(), &|r| fixed(Some(r.mean), d)),
        col("std".into(), &|r| fixed(r.std, d)),
        col("d_mean".into(), &|r| fixed(r.change_mean, d)),
        col("d_std".into(), &|r| fixed(r.change_std, d)),
    ];
    let names = &s.inputs;
    // Per input: S1 (k = 0), ST (1), the correlation (2).
    let pick = |r: &Row, k: usize, i: usize| match k {
        0 => r.first[i].1,
        1 => r.total[i].1,
        _ => r.correlation[i].1,
    };
    let label = |k: usize, n: &str| match k {
        0 => first_label(n),
        1 => total_label(n),
        _ => format!("r_{n}"),
    };
    let mut groups = vec![base];
    for k in 0..3 {
        groups.push(
            (0..names.len())
                .map(|i| col(label(k, &names[i]), &|r| fixed(pick(r, k, i), 2)))
                .collect(),
        );
    }
    groups
}
