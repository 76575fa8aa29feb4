//! The convergence section of `pulsescope report` (table and JSON): the verdict of
//! [`crate::study::convergence::StudyConvergence`] on the step into the last complete level,
//! per quantity, printed with the thresholds it applies.

use crate::study::convergence::{failing_checks, Check, Status, StudyConvergence, Thresholds};
use crate::study::stats::StatsContext;
use crate::uq::sobol::{first_label, total_label};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;

/// The `convergence` object of `report --format json`.
#[derive(Serialize)]
pub struct ConvergenceJson {
    /// `judged`, `one_level` or `no_level`.
    status: Status,
    /// The status in words (`cannot be judged: one level`).
    note: &'static str,
    /// Every quantity converged; `null` when the study cannot be judged.
    converged: Option<bool>,
    thresholds: Thresholds,
    from_level: Option<usize>,
    from_order: Option<usize>,
    level: Option<usize>,
    order: Option<usize>,
    /// Runs of the level judged, and the runs level `level` adds (the hold-out set).
    points: Option<usize>,
    holdout_points: Option<usize>,
    quantities: Vec<QuantityJson>,
}

/// One quantity's verdict.
#[derive(Serialize)]
struct QuantityJson {
    qoi: &'static str,
    converged: bool,
    not_converged: usize,
    arteries: usize,
    worst_holdout_artery: u32,
    worst_holdout: f64,
    worst_index_artery: u32,
    largest_index_change: f64,
    /// The index that changed most, `S1_<input>` or `ST_<input>`.
    largest_index: String,
    /// Per failed check, how many arteries fail it.
    failing: BTreeMap<&'static str, usize>,
}

fn index_label(ctx: &StatsContext, check: Check, input: usize) -> String {
    let name = ctx.inputs.get(input).map_or("?", String::as_str);
    match check {
        Check::Total => total_label(name),
        Check::First
        | Check::Holdout
        | Check::Mean
        | Check::Std
        | Check::Second
        | Check::Correlation => first_label(name),
    }
}

impl ConvergenceJson {
    pub fn new(ctx: &StatsContext, c: &StudyConvergence) -> ConvergenceJson {
        let step = c.step.as_ref();
        let quantities = c
            .quantities
            .iter()
            .enumerate()
            .map(|(q, s)| QuantityJson {
                qoi: s.qoi.name(),
                converged: s.converged,
                not_converged: s.not_converged,
                arteries: s.arteries,
                worst_holdout_artery: s.worst_holdout_artery,
                worst_holdout: s.worst_holdout,
                worst_index_artery: s.worst_index_artery,
                largest_index_change: s.largest_index_change,
                largest_index: index_label(ctx, s.largest_index, s.largest_index_input),
                failing: step.map_or_else(BTreeMap::new, |st| {
                    failing_checks(ctx, st, q, &c.thresholds)
                        .into_iter()
                        .map(|(k, n)| (k.name(), n))
                        .collect()
                }),
            })
            .collect();
        ConvergenceJson {
            status: c.status,
            note: c.status.note(),
            converged: c.converged(),
            thresholds: c.thresholds,
            from_level: step.map(|s| s.from_level),
            from_order: step.map(|s| s.from_order),
            level: step.map(|s| s.level),
            order: step.map(|s| s.order),
            points: step.map(|s| s.points),
            holdout_points: step.map(|s| s.holdout_points()),
            quantities,
        }
    }
}

/// The section as a table: a header with the step and the thresholds, one line per quantity.
pub fn write_table(
    out: &mut impl Write,
    ctx: &StatsContext,
    c: &StudyConvergence,
) -> std::io::Result<()> {
    let Some(step) = c.step.as_ref() else {
        return writeln!(out, "\nconvergence: {}", c.status.note());
    };
    writeln!(
        out,
        "\nconvergence: level {} -> {} (order {} -> {}), hold-out error of the level-{} chaos \
         at the {} runs level {} adds",
        step.from_level,
        step.level,
        step.from_order,
        step.order,
        step.from_level,
        step.holdout_points(),
        step.level
    )?;
    writeln!(
        out,
        "converged when at every artery: {}",
        c.thresholds_text()
    )?;
    writeln!(
        out,
        "{:<7} {:>9} {:>10} {:>18} {:>26}  failing checks (arteries)",
        "qoi", "converged", "not conv.", "worst hold-out", "largest index change"
    )?;
    for (q, s) in c.quantities.iter().enumerate() {
        let failing: Vec<String> = failing_checks(ctx, step, q, &c.thresholds)
            .iter()
            .map(|(k, n)| format!("{} {n}", k.name()))
            .collect();
        let index = format!(
            "{:.3} (A{}, {})",
            s.largest_index_change,
            s.worst_index_artery,
            index_label(ctx, s.largest_index, s.largest_index_input)
        );
        writeln!(
            out,
            "{:<7} {:>9} {:>10} {:>18} {:>26}  {}",
            s.qoi.name(),
            if s.converged { "yes" } else { "no" },
            format!("{}/{}", s.not_converged, s.arteries),
            format!("{:.3} (A{})", s.worst_holdout, s.worst_holdout_artery),
            index,
            if failing.is_empty() {
                "-".to_string()
            } else {
                failing.join(", ")
            }
        )?;
    }
    Ok(())
}
