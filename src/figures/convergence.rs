//! Index against level (issue 19 §1): the first-order and total Sobol' indices of the figure's
//! quantity at every complete level, for the arteries whose indices move most into the last
//! complete level, one panel each, titled with that step's hold-out error and verdict.
//!
//! The indices are those of the chaos of each level with the report's order rule
//! ([`crate::study::convergence::fits`] with [`crate::study::stats::StatsContext::projector`]),
//! so the last point of every line is the statistic `report` and the Sobol' figures show; the
//! verdict is [`crate::study::convergence::OutputConvergence::overall`] with
//! [`Thresholds::DEFAULT`].
//!
//! Which arteries (decision): the [`WORST`] arteries with the largest first-order or total
//! index change at the last step, constant outputs left out (ties by the hold-out error). A
//! study with one complete level has no step: its panels are the `--arteries` of the
//! conditional figures, with one point per line, titled "cannot be judged: one level".

use super::data::StudyData;
use super::style::{self, colour, font, DrawResult, Figure};
use super::{FigureFile, FiguresError, Sink};
use crate::study::convergence::{fits, rows_of, steps, Fit, Step, Thresholds, Verdict};
use crate::uq::sobol::{first_label, total_label};
use plotters::coord::Shift;
use plotters::prelude::*;

/// How many arteries the figure shows.
pub const WORST: usize = 4;

struct Panel {
    title: String,
    /// Per input: `(level, S1)` and `(level, ST)`.
    first: Vec<Vec<(f64, f64)>>,
    total: Vec<Vec<(f64, f64)>>,
}

struct IndexLevels {
    title: String,
    inputs: Vec<String>,
    levels: (usize, usize),
    panels: Vec<Panel>,
}

impl Figure for IndexLevels {
    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(2) as u32;
        (1200, 120 + 420 * rows.max(1))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let root = style::titled(root, &self.title, style::TITLE)?;
        let rows = self.panels.len().div_ceil(2).max(1);
        let cells = root.split_evenly((rows, 2));
        for (k, (p, cell)) in self.panels.iter().zip(cells.iter()).enumerate() {
            self.panel(cell, p, k == 0)?;
        }
        Ok(())
    }
}

impl IndexLevels {
    fn panel<DB: DrawingBackend>(
        &self,
        cell: &DrawingArea<DB, Shift>,
        p: &Panel,
        legend: bool,
    ) -> Result<(), FiguresError> {
        let (l0, l1) = self.levels;
        let x = (l0 as f64 - 0.3)..(l1 as f64 + 0.3);
        let mut chart = ChartBuilder::on(cell)
            .caption(&p.title, font(16))
            .margin(style::px(12))
            .x_label_area_size(style::px(50))
            .y_label_area_size(style::px(70))
            .build_cartesian_2d(x, -0.02f64..1.02)
            .de()?;
        chart
            .configure_mesh()
            .x_desc("level")
            .y_desc("Sobol' index [1]")
            .x_labels(l1 - l0 + 1)
            .x_label_formatter(&|v| format!("{}", v.round() as i64))
            .y_label_formatter(&|v: &f64| style::tick(*v, 1.0))
            .axis_desc_style(font(style::TICK))
            .label_style(font(16))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .de()?;
        for (i, name) in self.inputs.iter().enumerate() {
            let c = colour(i);
            chart
                .draw_series(LineSeries::new(p.total[i].clone(), c.stroke_width(3)))
                .de()?
                .label(total_label(name))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3))
                });
            chart
                .draw_series(p.total[i].iter().map(|&q| Circle::new(q, 5, c.filled())))
                .de()?;
            chart
                .draw_series(DashedLineSeries::new(
                    p.first[i].clone(),
                    8,
                    6,
                    c.stroke_width(2),
                ))
                .de()?
                .label(first_label(name))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 8, y)], c.stroke_width(2))
                });
            chart
                .draw_series(
                    p.first[i]
                        .iter()
                        .map(|&q| Circle::new(q, 5, c.stroke_width(2))),
                )
                .de()?;
        }
        if legend {
            chart
                .configure_series_labels()
                .label_font(font(14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .de()?;
        }
        Ok(())
    }
}

/// The vessel indices of the [`WORST`] arteries of quantity `q` at `step`.
fn worst(data: &StudyData, step: &Step, q: usize) -> Vec<usize> {
    let ctx = &data.study.ctx;
    let mut v: Vec<(f64, f64, usize)> = (0..ctx.arteries.len())
        .map(|a| {
            let o = &step.outputs[ctx.artery_column(q, a)];
            let change = o.change.first.max(o.change.total);
            let key = |x: f64| if o.constant { -1.0 } else { x };
            (key(change), key(o.holdout), a)
        })
        .collect();
    // NaN first: a non-finite statistic is the worst, never hidden.
    let rank = |x: f64| if x.is_nan() { f64::INFINITY } else { x };
    v.sort_by(|a, b| {
        rank(b.0)
            .total_cmp(&rank(a.0))
            .then(rank(b.1).total_cmp(&rank(a.1)))
    });
    v.into_iter().take(WORST).map(|(_, _, a)| a).collect()
}

fn panel_title(data: &StudyData, vessel: usize, q: usize, step: Option<&Step>) -> String {
    let v = &data.network.vessels[vessel];
    let th = Thresholds::DEFAULT;
    let verdict = step.map_or("cannot be judged: one level".to_string(), |s| {
        let o = &s.outputs[data.column(q, vessel)];
        let word = match o.overall(&th) {
            Verdict::Converged => "converged",
            Verdict::NotConverged => "not converged",
            Verdict::Constant => "constant",
        };
        format!(
            "{} -> {}: hold-out {:.3}, index change {:.3}, {word}",
            s.from_level,
            s.level,
            o.holdout,
            o.change.first.max(o.change.total)
        )
    });
    format!("A{} {}: {verdict}", v.id, v.name)
}

/// The index of `input` at every fitted level of order >= 1 (an order-0 chaos has no variance
/// to split, so no index).
fn series(fits: &[Fit], col: usize, input: usize, total: bool) -> Vec<(f64, f64)> {
    fits.iter()
        .filter(|f| f.order >= 1)
        .map(|f| {
            let s = &f.statistics[col];
            let v = if total { &s.total } else { &s.first };
            (f.level as f64, v.get(input).copied().unwrap_or(f64::NAN))
        })
        .filter(|p| p.1.is_finite())
        .collect()
}

/// `convergence_<qoi>`: index against level at the worst arteries.
pub fn write(
    sink: &Sink,
    data: &StudyData,
    q: usize,
    fallback: &[usize],
) -> Result<Vec<FigureFile>, FiguresError> {
    let ctx = &data.study.ctx;
    let qoi = ctx.quantities[q];
    let bad = |e: crate::uq::UqError| FiguresError::Study {
        dir: data.dir.display().to_string(),
        message: format!("convergence of {}: {e}", qoi.name()),
    };
    let rows = rows_of(&data.points);
    let rule = |l: usize| ctx.projector(l).map(Some);
    let fitted = fits(&ctx.grid, &rows, ctx.n_outputs(), &rule).map_err(bad)?;
    let last = steps(&ctx.grid, &rows, &fitted).map_err(bad)?.pop();
    let vessels = match &last {
        Some(s) => worst(data, s, q),
        None => fallback.iter().copied().take(WORST).collect(),
    };
    let n_inputs = ctx.inputs.len();
    let panels = vessels
        .iter()
        .map(|&v| {
            let col = data.column(q, v);
            Panel {
                title: panel_title(data, v, q, last.as_ref()),
                first: (0..n_inputs)
                    .map(|i| series(&fitted, col, i, false))
                    .collect(),
                total: (0..n_inputs)
                    .map(|i| series(&fitted, col, i, true))
                    .collect(),
            }
        })
        .collect();
    let shown = || fitted.iter().filter(|f| f.order >= 1).map(|f| f.level);
    let top = fitted.last().map_or(1, |f| f.level);
    let levels = (shown().min().unwrap_or(top), shown().max().unwrap_or(top));
    let name = qoi.axis_name();
    let title = format!(
        "Sobol' indices of {name} against level: {}",
        data.title_tail()
    );
    let fig = IndexLevels {
        title: title.clone(),
        inputs: ctx.inputs.clone(),
        levels,
        panels,
    };
    let ids: Vec<String> = vessels
        .iter()
        .map(|&v| format!("A{}", data.network.vessels[v].id))
        .collect();
    let caption = format!(
        "First-order (dashed lines, open circles) and total (solid lines, dots) Sobol' indices \
         of {name} at every complete level of order >= 1 (the report's chaos order of each \
         level), at {} — the \
         arteries whose indices change most into the last level. Each panel's title gives that \
         step's hold-out error (RMS / std of the previous level's chaos at the runs the last \
         level adds) and largest index change; converged when hold-out <= {} and every \
         statistic's change is within its threshold (index changes <= {}).",
        ids.join(", "),
        Thresholds::DEFAULT.holdout,
        Thresholds::DEFAULT.first
    );
    let stem = format!("convergence_{}", qoi.name());
    Ok(vec![sink.put(&stem, &fig, title, caption)?])
}
