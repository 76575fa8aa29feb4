//! The README's "adaptive versus isotropic" table from real runs: per case, the runs an
//! isotropic Gauss-Patterson level needs and the runs the dimension-adaptive grid
//! ([`pulsescope::uq::adaptive`]) needs to reach the same Sobol' index accuracy.
//!
//! ```text
//! cargo run --release --example adaptive_table -- [--extra-runs N] NAME=DIR ...
//! ```
//!
//! Each `DIR` is a finished isotropic study of level `L` (the reference; read only). For it:
//!
//! ```text
//! reference  the sparse pseudo-spectral chaos of the whole level-L grid (the isotropic index
//!            set of level L, IndexSet::project): everything the deep grid knows
//! error(u)   max over arteries, over PP, p_mean and AD, over inputs i of
//!            |S_i(u) - S_i(ref)| and |S_Ti(u) - S_Ti(ref)|     (outputs with std <= 1e-9 |mean|
//!            and undefined values left out)
//! isotropic  level l = 2..L-1: the study's own statistics at l (the case's order, capped
//!            by what the level resolves, as `report` shows them) -> error, runs
//! adaptive   the grid driven by the same outputs (PP, p_mean, AD at every artery and
//!            group), tolerance 1e-12 and budget = the reference's runs; after each
//!            generation the chaos of its index set -> error; the first generation whose
//!            error is at most the isotropic level's -> runs
//! ```
//!
//! The adaptive grid's values are the reference store's records where it has the point, else
//! a fresh (cold) run of the same case; at most `--extra-runs` (default 400) such runs per
//! case, after which the row says "not reached". RM is left out of the measure: its
//! separated-wave extrema switch peaks and kink (docs/convergence.md), so no chaos converges
//! on it at these resolutions, isotropic or adaptive. Markdown on stdout, timings on stderr.

use pulsescope::study::sample::run_point;
use pulsescope::study::stats::{PointResult, StatsContext};
use pulsescope::study::{store, Qoi, Study};
use pulsescope::uq::adaptive::{AdaptiveGrid, AdaptiveSettings, IndexSet};
use pulsescope::uq::{OutputStatistics, Pce, PointKey};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// The quantities of the measure (and of the adaptive grid's indicators).
const MEASURED: [Qoi; 3] = [Qoi::Pp, Qoi::PMean, Qoi::Ad];

/// Output columns of the measured quantities: at the arteries (the measure) and the groups
/// (the indicators too).
fn columns(ctx: &StatsContext) -> (Vec<usize>, Vec<usize>) {
    let mut arteries = Vec::new();
    let mut all = Vec::new();
    for q in MEASURED.iter().filter_map(|&q| ctx.quantity_index(q)) {
        for a in 0..ctx.arteries.len() {
            arteries.push(ctx.artery_column(q, a));
        }
        all.extend((0..ctx.groups.len()).map(|g| ctx.group_column(q, g)));
    }
    all.splice(0..0, arteries.iter().copied());
    (arteries, all)
}

/// `error(u)` of the module docs over the columns `cols` of `u` and `reference`.
fn index_error(u: &[OutputStatistics], reference: &[OutputStatistics], cols: &[usize]) -> f64 {
    let mut worst: f64 = 0.0;
    for (&c, r) in cols.iter().zip(reference) {
        let s = &u[c];
        if r.std.is_nan() || r.std <= 1e-9 * r.mean.abs() || !r.std.is_finite() {
            continue;
        }
        for (a, b) in s
            .first
            .iter()
            .chain(&s.total)
            .zip(r.first.iter().chain(&r.total))
        {
            if a.is_finite() && b.is_finite() {
                worst = worst.max((a - b).abs());
            }
        }
    }
    worst
}

/// An isotropic level: its runs, the study's order there, and the index error of the study's
/// chaos (that order) and of the level's sparse pseudo-spectral chaos (no order cap).
struct Iso {
    level: usize,
    runs: usize,
    order: usize,
    study: f64,
    spa: f64,
}

struct Row {
    case: String,
    dim: usize,
    reference: String,
    iso: Vec<Iso>,
    adaptive: Vec<(usize, f64)>,
    extra: usize,
    capped: bool,
}

fn case_row(name: &str, dir: &Path, extra_cap: usize) -> Res<Row> {
    let t0 = Instant::now();
    let d = store::open(dir)?;
    let study: &Study = &d.study;
    let contents = d.read()?;
    let ctx = &study.ctx;
    let level = study.level;
    let (art_cols, drive_cols) = columns(ctx);
    let rows: Vec<Option<&[f64]>> = contents
        .points
        .iter()
        .map(|p| match p {
            PointResult::Ok(v) => Some(v.as_slice()),
            _ => None,
        })
        .collect();
    if rows.iter().any(Option::is_none) {
        return Err(format!(
            "{}: the reference has missing or failed points",
            dir.display()
        )
        .into());
    }
    let rows: Vec<&[f64]> = rows.into_iter().flatten().collect();
    // The reference: the deep grid's sparse pseudo-spectral chaos, on the measured columns.
    let pick = |v: &[f64], cols: &[usize]| cols.iter().map(|&c| v[c]).collect::<Vec<f64>>();
    let m = art_cols.len();
    let flat: Vec<f64> = rows.iter().flat_map(|r| pick(r, &art_cols)).collect();
    let set = IndexSet::isotropic(study.case.dim(), level)?;
    let reference = set.project(study.grid.keys(), &flat, m)?.statistics();
    let identity: Vec<usize> = (0..m).collect();
    // The isotropic levels below, as a study reports them.
    let mut iso = Vec::new();
    for l in 2..level {
        let fit = ctx.fit(l, &rows)?;
        let st = fit.pce.statistics();
        let n = fit.points;
        let spa = IndexSet::isotropic(study.case.dim(), l)?
            .project(&study.grid.keys()[..n], &flat[..n * m], m)?
            .statistics();
        iso.push(Iso {
            level: l,
            runs: n,
            order: fit.order,
            study: index_error(&st, &reference, &art_cols),
            spa: index_error(&spa, &reference, &identity),
        });
    }
    eprintln!(
        "{name}: reference and isotropic levels in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    let target = iso
        .iter()
        .map(|r| r.study.min(r.spa))
        .fold(f64::INFINITY, f64::min);
    let columns = Columns {
        drive: &drive_cols,
        measured: m,
    };
    let (adaptive, extra, capped) =
        trajectory(study, &rows, &columns, &reference, target, extra_cap)?;
    eprintln!(
        "{name}: adaptive trajectory ({} generations, {extra} runs beyond the reference) in \
         {:.1} s",
        adaptive.len(),
        t0.elapsed().as_secs_f64()
    );
    Ok(Row {
        case: name.to_string(),
        dim: study.case.dim(),
        reference: format!("isotropic level {level}, {} runs", study.grid.len()),
        iso,
        adaptive,
        extra,
        capped,
    })
}

/// The output columns the adaptive grid is driven by (the measured artery columns first).
struct Columns<'a> {
    drive: &'a [usize],
    measured: usize,
}

/// Runs and index error after each generation, fresh runs made, whether the cap stopped it.
type Trajectory = (Vec<(usize, f64)>, usize, bool);

/// The adaptive grid's trajectory (runs, error after each generation) until its error is at
/// most `target`, the budget (the reference's runs) is used or `extra_cap` fresh runs were
/// needed; with the fresh runs made and whether the cap stopped it.
fn trajectory(
    study: &Study,
    rows: &[&[f64]],
    cols: &Columns<'_>,
    reference: &[OutputStatistics],
    target: f64,
    extra_cap: usize,
) -> Res<Trajectory> {
    let pick = |v: &[f64]| cols.drive.iter().map(|&c| v[c]).collect::<Vec<f64>>();
    let identity: Vec<usize> = (0..cols.measured).collect();
    let by_key: HashMap<String, usize> = study
        .grid
        .keys()
        .iter()
        .enumerate()
        .map(|(k, key)| (key.to_string(), k))
        .collect();
    let settings = AdaptiveSettings::new(1e-12, study.grid.len())?;
    let mut grid = AdaptiveGrid::start(study.case.dim(), settings)?;
    let (mut adaptive, mut extra, mut capped) = (Vec::new(), 0usize, false);
    while let Some(batch) = grid.pending() {
        let (first, keys) = (batch.first, batch.keys.to_vec());
        let mut values = Vec::with_capacity(keys.len());
        for (i, key) in keys.iter().enumerate() {
            match by_key.get(&key.to_string()) {
                Some(&k) => values.push(rows[k].to_vec()),
                None if extra < extra_cap => {
                    extra += 1;
                    values.push(fresh_run(study, key, batch.generation + 1, first + i)?);
                }
                None => capped = true,
            }
        }
        if capped {
            break;
        }
        for (i, v) in values.iter().enumerate() {
            let row: Vec<f64> = pick(v)
                .into_iter()
                .map(|x| if x.is_finite() { x } else { 0.0 })
                .collect();
            grid.record(first + i, &row)?;
        }
        let pce: Pce = grid.pce()?;
        let st = pce.statistics();
        let err = index_error(&st, reference, &identity);
        adaptive.push((grid.weights().len(), err));
        if err <= target {
            break;
        }
    }
    Ok((adaptive, extra, capped))
}

/// A cold run of the reference's case at a point its grid does not have: its output vector.
fn fresh_run(study: &Study, key: &PointKey, level: usize, index: usize) -> Res<Vec<f64>> {
    let xi: Vec<f64> = key
        .as_slice()
        .iter()
        .map(|&i| pulsescope::uq::quadrature::gp_node(i).expect("a node of the 127-point rule"))
        .collect();
    let rec = run_point(
        &study.case,
        index,
        key.to_string(),
        level,
        &xi,
        None,
        &|| false,
    )
    .ok_or("a run was cancelled")?;
    match study.point_from_record(&rec) {
        PointResult::Ok(v) => Ok(v),
        _ => Err(format!("the run at {key} failed: {:?}", rec.failure()).into()),
    }
}

/// The adaptive runs to reach `err`, and the ratio to `runs`.
fn reach(r: &Row, err: f64, runs: usize) -> (String, String) {
    let last = r.adaptive.last().map_or(0, |a| a.0);
    match r.adaptive.iter().find(|a| a.1 <= err) {
        Some(&(n, e)) => (
            format!("{n} ({e:.4})"),
            format!("{:.2}", n as f64 / runs as f64),
        ),
        None if r.capped => (
            format!("not reached in {last} (cap of {} fresh runs)", r.extra),
            "–".into(),
        ),
        None => (format!("not reached in {last}"), "–".into()),
    }
}

fn print(rows: &[Row]) {
    println!(
        "| case (inputs) | level | runs | error, study (order) | adaptive runs (error) | ratio \
         | error, isotropic SPA | adaptive runs (error) | ratio |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        for i in &r.iso {
            let (a1, r1) = reach(r, i.study, i.runs);
            let (a2, r2) = reach(r, i.spa, i.runs);
            println!(
                "| {} ({}) | {} | {} | {:.4} ({}) | {a1} | {r1} | {:.4} | {a2} | {r2} |",
                r.case, r.dim, i.level, i.runs, i.study, i.order, i.spa
            );
        }
    }
    println!();
    for r in rows {
        println!(
            "- {}: reference {}; the adaptive grid ran {} points beyond the reference grid.",
            r.case, r.reference, r.extra
        );
    }
}

fn main() -> Res<()> {
    let mut args = std::env::args().skip(1).peekable();
    let mut extra_cap = 400;
    let mut rows = Vec::new();
    while let Some(a) = args.next() {
        if a == "--extra-runs" {
            extra_cap = args.next().ok_or("--extra-runs N")?.parse()?;
            continue;
        }
        let (name, dir) = a.split_once('=').ok_or("arguments are NAME=DIR")?;
        rows.push(case_row(name, &PathBuf::from(dir), extra_cap)?);
    }
    print(&rows);
    Ok(())
}
