//! E[q | input] for chosen arteries, with the level's samples projected onto the (input, q)
//! plane — the paper's "aortic PP dependence with respect to hr" figure (arteries 1, 18, 37,
//! 41 by default). One figure per input, one panel per artery.
//!
//! The curve is [`crate::uq::Pce::conditional_mean`] of the level's chaos at 101 points of the
//! input's range (the other inputs marginalised); the dots are the level's grid points (the
//! runs; one dot per 2-px cell), the grey cross the run at the nominal inputs.

use super::data::StudyData;
use super::paths::axis_label;
use super::style::{self, colour, font, DrawResult, Figure, NOMINAL_GREY};
use super::{FigureFile, FiguresError, Sink};
use plotters::coord::Shift;
use plotters::prelude::*;

struct Panel {
    title: String,
    samples: Vec<(f64, f64)>,
    curve: Vec<(f64, f64)>,
    nominal: Option<(f64, f64)>,
}

struct Conditional {
    title: String,
    x_label: String,
    y_label: String,
    panels: Vec<Panel>,
}

impl Figure for Conditional {
    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(2) as u32;
        (1200, 120 + 400 * rows.max(1))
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

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !(lo < hi) {
        let c = if lo.is_finite() { lo } else { 0.0 };
        let h = if c == 0.0 { 1.0 } else { 0.05 * c.abs() };
        return (c - h, c + h);
    }
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

impl Conditional {
    fn panel<DB: DrawingBackend>(
        &self,
        cell: &DrawingArea<DB, Shift>,
        p: &Panel,
        legend: bool,
    ) -> Result<(), FiguresError> {
        let pts = || p.samples.iter().chain(&p.curve).chain(p.nominal.iter());
        let (x0, x1) = range(pts().map(|q| q.0));
        let (y0, y1) = range(pts().map(|q| q.1));
        let mut chart = ChartBuilder::on(cell)
            .caption(&p.title, font(style::LABEL))
            .margin(style::px(12))
            .x_label_area_size(style::px(50))
            .y_label_area_size(style::px(80))
            .build_cartesian_2d(x0..x1, y0..y1)
            .de()?;
        let x_tick = |v: &f64| style::tick(*v, x1 - x0);
        let y_tick = |v: &f64| style::tick(*v, y1 - y0);
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&x_tick)
            .y_label_formatter(&y_tick)
            .axis_desc_style(font(style::TICK))
            .label_style(font(16))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .de()?;
        let dots = colour(5);
        let line = colour(1);
        // One dot per 2-px cell: sparse-grid runs share input values, so many dots coincide
        // on screen; drawing them once keeps the SVGs small (docs/figures) and looks the same.
        let mut seen = std::collections::HashSet::new();
        let shown: Vec<(f64, f64)> = p
            .samples
            .iter()
            .copied()
            .filter(|s| {
                let (x, y) = chart.backend_coord(s);
                seen.insert((x.div_euclid(2), y.div_euclid(2)))
            })
            .collect();
        chart
            .draw_series(
                shown
                    .into_iter()
                    .map(|s| Circle::new(s, 3, dots.mix(0.7).filled())),
            )
            .de()?
            .label("runs (projected)")
            .legend(move |(x, y)| Circle::new((x + 8, y), 4, dots.filled()));
        chart
            .draw_series(LineSeries::new(p.curve.clone(), line.stroke_width(3)))
            .de()?
            .label("E[q | input]")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], line.stroke_width(3))
            });
        if let Some(n) = p.nominal {
            chart
                .draw_series([Cross::new(n, 8, NOMINAL_GREY.stroke_width(3))])
                .de()?
                .label("nominal inputs")
                .legend(|(x, y)| Cross::new((x + 8, y), 6, NOMINAL_GREY.stroke_width(3)));
        }
        if legend {
            chart
                .configure_series_labels()
                .label_font(font(16))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .de()?;
        }
        Ok(())
    }
}

/// `conditional_<qoi>_<input>` for every input.
pub fn write(
    sink: &Sink,
    data: &StudyData,
    q: usize,
    vessels: &[usize],
) -> Result<Vec<FigureFile>, FiguresError> {
    let qoi = data.study.case.quantities[q];
    let f = |x: f64| qoi.to_display(x);
    let name = qoi.axis_name();
    let y_label = axis_label(qoi);
    let ids: Vec<String> = vessels
        .iter()
        .map(|&v| data.network.vessels[v].id.to_string())
        .collect();
    let mut out = Vec::new();
    for (i, input) in data.inputs.iter().enumerate() {
        let ts: Vec<f64> = (0..=100).map(|k| -1.0 + 0.02 * k as f64).collect();
        let xs: Vec<f64> = ts
            .iter()
            .map(|&t| input.distribution.to_physical(t))
            .collect();
        let nominal_x = input.distribution.to_physical(0.0);
        let panels = vessels
            .iter()
            .map(|&v| {
                let col = data.column(q, v);
                let cm = data.pce.conditional_mean(col, i, &ts);
                let vessel = &data.network.vessels[v];
                Panel {
                    title: format!("A{} {}", vessel.id, vessel.name),
                    samples: data
                        .rows
                        .iter()
                        .zip(&data.inputs_at)
                        .map(|(r, x)| (x[i], f(r[col])))
                        .collect(),
                    curve: xs.iter().zip(&cm).map(|(&x, &y)| (x, f(y))).collect(),
                    nominal: data.nominal_at(col).map(|y| (nominal_x, f(y))),
                }
            })
            .collect();
        let title = format!("E[{name} | {}]: {}", input.name, data.title_tail());
        let fig = Conditional {
            title: title.clone(),
            x_label: format!("{} [{}]", input.name, input.unit),
            y_label: y_label.clone(),
            panels,
        };
        let caption = format!(
            "{name} against {} at arteries {}: the runs of the level projected onto the plane \
             (dots), the conditional mean E[{name} | {}] of the chaos with the other inputs \
             marginalised (line), the run at the nominal inputs (grey cross).",
            input.name,
            ids.join(", "),
            input.name
        );
        let stem = format!("conditional_{}_{}", qoi.name(), file_safe(&input.name));
        out.push(sink.put(&stem, &fig, title, caption)?);
    }
    Ok(out)
}

/// An input name as a file-name part (letters, digits, `-`, `_`).
pub fn file_safe(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
