//! `pulsescope export`: a study directory's data as CSV for other tools.
//!
//! ```text
//! pulsescope export studies/inflow --what samples   [--out FILE]   inputs and quantities per run
//! pulsescope export studies/inflow --what waveforms [--out FILE]   last-cycle p, Q, A per run
//! pulsescope export studies/inflow --what band      [--out FILE]   mean and std of p, Q, A
//! ```
//!
//! Every column's name carries its unit (the README's `export` section lists them). The
//! quantities are in the report's units ([`crate::study::Qoi::column_name`]); the waveforms and the band in
//! SI units, as `run --waveforms` writes them. `weight` is the point's weight in the sparse
//! grid of the level the report shows (the last complete one), so that `sum(weight * value)`
//! over an artery's rows is the report's mean; the band is the mean and std of each waveform
//! phase from the same level's polynomial chaos as the report's statistics.

use super::CliError;
use crate::study::record::SampleRecord;
use crate::study::stats::ArteryInfo;
use crate::study::store::{self, StudyDir};
use crate::study::Study;
use crate::uq::SparseGrid;
use clap::{Args, ValueEnum};
use std::collections::HashMap;
use std::io::Write;
use std::path::PathBuf;

/// What to export.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum What {
    /// One row per run and artery: the run's inputs, status and every kept quantity.
    Samples,
    /// One row per run, artery and phase: the last cycle's midpoint p, Q and A.
    Waveforms,
    /// One row per artery and phase: mean and std of p, Q and A over the study.
    Band,
}

/// The file format of an export.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default)]
pub enum ExportFormat {
    /// Comma-separated values with a header row (RFC 4180).
    #[default]
    Csv,
}

/// Writes a study directory's runs, waveforms or waveform band as CSV (columns and units: the
/// README's `export` section). Works on a study that is running or stopped part-way: the
/// runs recorded so far, and the weights and band of the last complete level.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// Study directory.
    pub dir: PathBuf,
    #[arg(long, value_enum)]
    pub what: What,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: ExportFormat,
    /// Write to this file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// The column of an input: its name and unit (`T_s`, `Qmean_ml_s`, `xi1` for a unit of 1).
pub fn input_column(name: &str, unit: &str) -> String {
    match unit {
        "1" | "" => name.to_string(),
        u => format!("{name}_{}", u.replace(['/', '^'], "_")),
    }
}

/// The store's records, with a warning on standard error when some are not used.
fn read_warned(dir: &StudyDir) -> Result<store::Contents, CliError> {
    let contents = dir.read()?;
    let r = &contents.read;
    if let Some(w) = super::status::unused_warning(&dir.dir, r.rejected.len(), r.conflicts.len()) {
        eprintln!("{w}");
    }
    Ok(contents)
}

/// The level the report shows (the last complete one), if any.
fn report_level(study: &Study, dir: &StudyDir) -> Result<Option<usize>, CliError> {
    let contents = read_warned(dir)?;
    let st = study.statistics(&contents.points)?;
    Ok(st.statistics.map(|s| s.level))
}

/// The weights of the points of `level`'s grid (the first points of the study's grid).
fn level_weights(study: &Study, level: Option<usize>) -> Result<Vec<f64>, CliError> {
    let Some(l) = level else {
        return Ok(Vec::new());
    };
    let g = &study.ctx.grid;
    SparseGrid::new(g.dim(), l, g.rule())
        .map(|g| g.weights().to_vec())
        .map_err(|e| CliError::failed(format!("the grid of level {l}: {e}")))
}

/// A number as CSV text: empty for NaN (a value that is not defined, e.g. AF without
/// artery 5).
fn num(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        x.to_string()
    }
}

pub fn export(a: &ExportArgs) -> Result<(), CliError> {
    let ExportFormat::Csv = a.format;
    let dir = store::open(&a.dir)?;
    let out: Box<dyn Write> = match &a.out {
        Some(p) => Box::new(std::fs::File::create(p).map_err(|e| {
            CliError::failed(format!("--out {}: cannot create it: {e}", p.display()))
        })?),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = csv::Writer::from_writer(out);
    let res = match a.what {
        What::Samples => samples(&dir, &mut w),
        What::Waveforms => waveforms(&dir, &mut w),
        What::Band => band(&dir, &mut w),
    };
    let res = res.and_then(|()| w.flush().map_err(|e| write_error(a, &e)));
    match res {
        Err(e) if e.message.contains("Broken pipe") => Ok(()),
        r => r,
    }
}

fn write_error(a: &ExportArgs, e: &dyn std::fmt::Display) -> CliError {
    let to = a
        .out
        .as_ref()
        .map_or("standard output".to_string(), |p| p.display().to_string());
    CliError::failed(format!("writing {to}: {e}"))
}

/// `csv::Error` as a failure of writing.
fn csv_err(e: csv::Error) -> CliError {
    CliError::failed(format!("writing the export: {e}"))
}

/// `--what samples`: one row per run and artery (a failed run: one row, its reason, no
/// artery), in the order of the study's grid.
fn samples<W: Write>(dir: &StudyDir, w: &mut csv::Writer<W>) -> Result<(), CliError> {
    let study = &dir.study;
    let contents = read_warned(dir)?;
    let level = study
        .statistics(&contents.points)?
        .statistics
        .map(|s| s.level);
    let weights = level_weights(study, level)?;
    let index = key_index(study);
    let inputs = study.input_info();
    let quantities = &study.case.quantities;
    let mut head: Vec<String> = [
        "point",
        "key",
        "level",
        "status",
        "reason",
        "converged",
        "cycles",
        "weight",
    ]
    .map(String::from)
    .to_vec();
    head.extend(inputs.iter().map(|i| format!("xi_{}", i.name)));
    head.extend(inputs.iter().map(|i| input_column(&i.name, &i.unit)));
    head.extend(["artery_id", "artery", "group"].map(String::from));
    head.extend(quantities.iter().map(|q| q.column_name()));
    w.write_record(&head).map_err(csv_err)?;
    let mut rows: Vec<(usize, &store::StoredSample)> = contents
        .samples
        .iter()
        .filter_map(|s| index.get(&s.key).map(|&k| (k, s)))
        .collect();
    rows.sort_by_key(|(k, _)| *k);
    for (k, s) in rows {
        let mut lead = vec![
            k.to_string(),
            s.key.clone(),
            s.level.to_string(),
            s.status.clone(),
            s.reason.clone().unwrap_or_default(),
            s.converged.map_or(String::new(), |c| c.to_string()),
            s.cycles.map_or(String::new(), |c| c.to_string()),
            weights.get(k).map_or(String::new(), |x| x.to_string()),
        ];
        lead.extend(s.xi.iter().map(|x| x.to_string()));
        lead.extend(s.inputs.iter().map(|x| x.to_string()));
        let values = s.quantities.as_deref().filter(|_| s.is_ok());
        let Some(values) = values else {
            lead.extend(std::iter::repeat_n(String::new(), 3 + quantities.len()));
            w.write_record(&lead).map_err(csv_err)?;
            continue;
        };
        for (a, info) in study.ctx.arteries.iter().enumerate() {
            let mut rec = lead.clone();
            rec.extend([info.id.to_string(), info.name.clone(), info.group.clone()]);
            rec.extend(quantities.iter().map(|q| {
                values
                    .iter()
                    .find(|v| v.qoi == *q)
                    .and_then(|v| v.values.get(a))
                    .map_or(String::new(), |&x| num(q.to_display(x)))
            }));
            w.write_record(&rec).map_err(csv_err)?;
        }
    }
    Ok(())
}

/// Grid index of each key text of the study's grid.
fn key_index(study: &Study) -> HashMap<String, usize> {
    study
        .grid
        .keys()
        .iter()
        .enumerate()
        .map(|(k, key)| (key.to_string(), k))
        .collect()
}

/// The full records of the study's grid, by grid index (ok runs only: a failed one has no
/// waveforms).
fn ok_records(dir: &StudyDir) -> Result<Vec<(usize, SampleRecord)>, CliError> {
    let index = key_index(&dir.study);
    let (records, _) = dir.records()?;
    let mut out: Vec<(usize, SampleRecord)> = records
        .into_iter()
        .filter(|r| r.output().is_some())
        .filter_map(|r| index.get(&r.key).map(|&k| (k, r)))
        .collect();
    out.sort_by_key(|(k, _)| *k);
    Ok(out)
}

/// The three waveforms of artery `a` of a record, checked to have `n` phases each.
fn artery_waves(rec: &SampleRecord, a: usize, n: usize) -> Result<[&[f32]; 3], CliError> {
    let Some(o) = rec.output() else {
        return Err(CliError::failed(format!(
            "record {} has no waveforms (it failed)",
            rec.key
        )));
    };
    let wf = &o.waveforms;
    let waves = [wf.pressure(a), wf.flow(a), wf.area(a)];
    if wf.samples_per_cycle != n || waves.iter().any(|w| w.len() != n) {
        return Err(CliError::failed(format!(
            "record {}: waveforms of {} phases at artery index {a}; the study keeps {n}",
            rec.key, wf.samples_per_cycle
        )));
    }
    Ok(waves)
}

/// The waveform columns after the leading ones.
const WAVE_COLUMNS: [&str; 3] = ["p_pa", "q_m3_per_s", "a_m2"];

/// `--what waveforms`: one row per ok run, artery and phase.
fn waveforms<W: Write>(dir: &StudyDir, w: &mut csv::Writer<W>) -> Result<(), CliError> {
    let n = dir.study.case.waveform_samples;
    let mut head: Vec<String> = ["point", "key", "artery_id", "artery", "phase", "t_s"]
        .map(String::from)
        .to_vec();
    head.extend(WAVE_COLUMNS.map(String::from));
    w.write_record(&head).map_err(csv_err)?;
    for (k, rec) in ok_records(dir)? {
        let period = rec.output().map_or(f64::NAN, |o| o.waveforms.period_s);
        for (a, info) in dir.study.ctx.arteries.iter().enumerate() {
            let waves = artery_waves(&rec, a, n)?;
            for j in 0..n {
                let phase = j as f64 / n as f64;
                let mut row = vec![
                    k.to_string(),
                    rec.key.clone(),
                    info.id.to_string(),
                    info.name.clone(),
                    phase.to_string(),
                    (phase * period).to_string(),
                ];
                row.extend(waves.iter().map(|v| v[j].to_string()));
                w.write_record(&row).map_err(csv_err)?;
            }
        }
    }
    Ok(())
}

/// `--what band`: per artery and phase, the mean and std of p, Q and A from the polynomial
/// chaos of the level the report shows (projected artery by artery).
fn band<W: Write>(dir: &StudyDir, w: &mut csv::Writer<W>) -> Result<(), CliError> {
    let study = &dir.study;
    let Some(level) = report_level(study, dir)? else {
        return Err(CliError::failed(format!(
            "{}: no level is complete yet, so there is no band (`pulsescope report {}` says \
             how far the study is)",
            dir.dir.display(),
            dir.dir.display()
        )));
    };
    let n = study.case.waveform_samples;
    let npts = study.ctx.points_at(level);
    let records = ok_records(dir)?;
    let by_index: HashMap<usize, &SampleRecord> = records.iter().map(|(k, r)| (*k, r)).collect();
    let level_records: Vec<&SampleRecord> = (0..npts)
        .map(|k| {
            by_index.get(&k).copied().ok_or_else(|| {
                CliError::failed(format!(
                    "point {k} of level {level} has no record with waveforms"
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let (order, projector) = study
        .ctx
        .projector(level)
        .map_err(|e| CliError::failed(format!("level {level}: {e}")))?;
    let mut head: Vec<String> = ["level", "order", "artery_id", "artery", "phase"]
        .map(String::from)
        .to_vec();
    for c in WAVE_COLUMNS {
        head.push(format!("{c}_mean"));
        head.push(format!("{c}_std"));
    }
    w.write_record(&head).map_err(csv_err)?;
    for (a, info) in study.ctx.arteries.iter().enumerate() {
        let waves: Vec<[&[f32]; 3]> = level_records
            .iter()
            .map(|r| artery_waves(r, a, n))
            .collect::<Result<_, _>>()?;
        // Columns: phase j of variable v at v * n + j.
        let m = faer::Mat::<f64>::from_fn(npts, 3 * n, |k, c| f64::from(waves[k][c / n][c % n]));
        let pce = projector
            .project(m.as_ref())
            .map_err(|e| CliError::failed(format!("level {level}: {e}")))?;
        band_rows(w, level, order, info, n, &pce)?;
    }
    Ok(())
}

/// The band rows of one artery from its waveforms' chaos (column `v * n + j`).
fn band_rows<W: Write>(
    w: &mut csv::Writer<W>,
    level: usize,
    order: usize,
    info: &ArteryInfo,
    n: usize,
    pce: &crate::uq::Pce,
) -> Result<(), CliError> {
    for j in 0..n {
        let mut row = vec![
            level.to_string(),
            order.to_string(),
            info.id.to_string(),
            info.name.clone(),
            (j as f64 / n as f64).to_string(),
        ];
        for v in 0..3 {
            let s = pce.output_statistics(v * n + j);
            row.push(s.mean.to_string());
            row.push(s.std.to_string());
        }
        w.write_record(&row).map_err(csv_err)?;
    }
    Ok(())
}
