//! The convergence tables of issue 19 §1 from study stores: per case x quantity x level step,
//! the worst hold-out error, the largest index change and the verdict
//! ([`pulsescope::study::convergence`], thresholds in its docs), at the study's own order rule
//! and at every fixed PCE order 2..6 on the levels whose grid integrates that order's basis
//! exactly (the discrete Gram test, tabulated per level).
//!
//! ```text
//! tools/convergence_studies.sh DIR                      # the stores (hours on 2 cores)
//! cargo run --release --example convergence_table -- DIR/studies/proximal-distal ...
//! ```
//!
//! Each argument is a study directory; levels not yet complete are left out. Markdown on
//! stdout.

use pulsescope::study::convergence::{
    fixed_order_steps, rows_of, study_steps, summarize, Step, Thresholds,
};
use pulsescope::study::stats::PointResult;
use pulsescope::study::{case, store, Study};
use pulsescope::uq::holdout::gram_checks;
use pulsescope::uq::{Rule, SparseGrid};
use std::path::Path;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

const ORDERS: std::ops::RangeInclusive<usize> = 2..=6;

fn open(dir: &Path) -> Res<(Study, Vec<PointResult>)> {
    let m = store::read_manifest(dir)?;
    let c = case::parse(
        &m.case_text,
        &m.case_origin,
        m.case_dir.as_deref().map(Path::new),
    )?;
    let study = Study::new(c, Some(m.level))?;
    let (stored, _) = store::read_samples(dir)?;
    let points = study.points_from_store(&stored)?;
    Ok((study, points))
}

/// Rows of one step's summary, one per quantity.
fn summary_rows(study: &Study, label: &str, step: &Step, th: &Thresholds) -> Vec<String> {
    let ctx = &study.ctx;
    summarize(ctx, step, th)
        .iter()
        .map(|s| {
            format!(
                "| {} | {label} | {} | {} -> {} | {} -> {} | {:.3} (A{}) | {:.3} (A{}, {} {}) | {}/{} | {} |",
                study.case.name,
                s.qoi,
                step.from_level,
                step.level,
                step.from_order,
                step.order,
                s.worst_holdout,
                s.worst_holdout_artery,
                s.largest_index_change,
                s.worst_index_artery,
                s.largest_index.name(),
                ctx.inputs[s.largest_index_input],
                s.not_converged,
                s.arteries,
                if s.converged { "yes" } else { "no" },
            )
        })
        .collect()
}

fn gram_table(study: &Study, top: usize) -> Res<()> {
    let d = study.case.dim();
    println!(
        "\n### {}: which orders each level integrates exactly (d = {d})\n",
        study.case.name
    );
    println!(
        "| level | points | {} |",
        ORDERS
            .map(|p| format!("P = {p}"))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    println!("|---|---|{}", "---|".repeat(ORDERS.count()));
    for l in 1..=top {
        let g = SparseGrid::new(d, l, Rule::GaussPatterson)?;
        let cells: Vec<String> = gram_checks(&g, ORDERS)?
            .iter()
            .map(|c| {
                if c.exact {
                    format!("exact ({:.0e})", c.deviation)
                } else {
                    format!("no ({:.1e})", c.deviation)
                }
            })
            .collect();
        println!("| {l} | {} | {} |", g.len(), cells.join(" | "));
    }
    Ok(())
}

fn main() -> Res<()> {
    let th = Thresholds::DEFAULT;
    let dirs: Vec<String> = std::env::args().skip(1).collect();
    if dirs.is_empty() {
        return Err("usage: convergence_table STUDY_DIR...".into());
    }
    println!("Thresholds: {th:?}\n");
    println!("| case | order rule | quantity | step | order | worst hold-out (artery) | largest index change (artery, index input) | not converged | converged |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut studies = Vec::new();
    for dir in &dirs {
        let (study, points) = open(Path::new(dir))?;
        for step in study_steps(&study.ctx, &points)? {
            for r in summary_rows(&study, "study", &step, &th) {
                println!("{r}");
            }
        }
        let rows = rows_of(&points);
        for p in ORDERS {
            for step in fixed_order_steps(&study.ctx.grid, &rows, study.ctx.n_outputs(), p)? {
                for r in summary_rows(&study, &format!("P = {p}"), &step, &th) {
                    println!("{r}");
                }
            }
        }
        studies.push(study);
    }
    for s in &studies {
        gram_table(s, s.level)?;
    }
    Ok(())
}
