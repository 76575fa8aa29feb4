//! Group means ± std of PP, AD and RM, one bar per study side by side — the paper's group
//! statistics figure (its three cases: inflow, proximal, proximal-distal).
//!
//! A group's value is the statistics of the group-averaged quantity (as `report --by group`).
//! Which studies (decision): `DIR` and the stores `--compare` names, in that order; siblings
//! of `DIR` are not picked up on their own (a stale store next door would silently change the
//! figure). Without `--compare` the figure shows the one study.

use super::data::StudyData;
use super::paths::axis_label;
use super::style::{self, colour, font, DrawResult, Figure};
use super::{FigureFile, FiguresError, Sink};
use crate::study::Qoi;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The quantities of the figure, those kept by every study.
const QUANTITIES: [Qoi; 3] = [Qoi::Pp, Qoi::Ad, Qoi::Rm];

/// A group's mean and standard deviation of one quantity.
struct MeanStd {
    mean: f64,
    std: f64,
}

struct Groups<'a> {
    title: String,
    studies: &'a [&'a StudyData],
    quantities: Vec<Qoi>,
    groups: Vec<String>,
}

impl Figure for Groups<'_> {
    fn size(&self) -> (u32, u32) {
        (1300, 80 + 380 * self.quantities.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let root = style::titled(root, &self.title, style::TITLE)?;
        let cells = root.split_evenly((self.quantities.len().max(1), 1));
        for (k, (q, cell)) in self.quantities.iter().zip(cells.iter()).enumerate() {
            self.panel(cell, *q, k == 0)?;
        }
        Ok(())
    }
}

impl Groups<'_> {
    /// Mean and std of quantity `q` in group `g` of study `s`, in the quantity's unit.
    fn value(&self, s: &StudyData, q: Qoi, g: &str) -> Option<MeanStd> {
        let qi = s.qoi_index(q)?;
        let grp = s.stats.groups.iter().find(|x| x.name == g)?;
        let st = &grp.quantities[qi].stats;
        Some(MeanStd {
            mean: q.to_display(st.mean),
            std: q.to_display(st.std),
        })
    }

    fn panel<DB: DrawingBackend>(
        &self,
        cell: &DrawingArea<DB, Shift>,
        q: Qoi,
        legend: bool,
    ) -> Result<(), FiguresError> {
        let ng = self.groups.len() as f64;
        let ns = self.studies.len();
        let mut hi: f64 = 0.0;
        for s in self.studies {
            for g in &self.groups {
                if let Some(MeanStd { mean: m, std: sd }) = self.value(s, q, g) {
                    hi = hi.max(m + sd);
                }
            }
        }
        let hi = if hi > 0.0 { 1.12 * hi } else { 1.0 };
        let names = self.groups.clone();
        let label = move |x: &f64| {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < names.len() {
                names[k as usize].clone()
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(cell)
            .margin(style::px(12))
            .x_label_area_size(style::px(40))
            .y_label_area_size(style::px(90))
            .build_cartesian_2d(-0.5..ng - 0.5, 0.0..hi)
            .de()?;
        chart
            .configure_mesh()
            .x_labels(self.groups.len() + 2)
            .x_label_formatter(&label)
            .y_label_formatter(&|v: &f64| style::tick(*v, hi))
            .disable_x_mesh()
            .light_line_style(WHITE.mix(0.0))
            .y_desc(axis_label(q))
            .axis_desc_style(font(style::LABEL))
            .label_style(font(style::TICK))
            .draw()
            .de()?;
        let w = 0.8 / ns as f64;
        for (c, s) in self.studies.iter().enumerate() {
            let col = colour(c);
            let mut bars = Vec::new();
            let mut errs = Vec::new();
            for (g, name) in self.groups.iter().enumerate() {
                let Some(MeanStd { mean: m, std: sd }) = self.value(s, q, name) else {
                    continue;
                };
                let x = g as f64 - 0.4 + w * (c as f64 + 0.5);
                bars.push(Rectangle::new(
                    [(x - 0.45 * w, 0.0), (x + 0.45 * w, m)],
                    col.filled(),
                ));
                errs.push(PathElement::new(
                    vec![(x, (m - sd).max(0.0)), (x, m + sd)],
                    BLACK.stroke_width(2),
                ));
                errs.push(PathElement::new(
                    vec![(x - 0.2 * w, m + sd), (x + 0.2 * w, m + sd)],
                    BLACK.stroke_width(2),
                ));
                errs.push(PathElement::new(
                    vec![
                        (x - 0.2 * w, (m - sd).max(0.0)),
                        (x + 0.2 * w, (m - sd).max(0.0)),
                    ],
                    BLACK.stroke_width(2),
                ));
            }
            chart
                .draw_series(bars)
                .de()?
                .label(format!("{} (level {})", s.case, s.stats.level))
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], col.filled()));
            chart.draw_series(errs).de()?;
        }
        if legend {
            chart
                .configure_series_labels()
                .label_font(font(style::LEGEND))
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .de()?;
        }
        Ok(())
    }
}

/// `groups`: PP, AD, RM by group for every study given.
pub fn write(sink: &Sink, studies: &[&StudyData]) -> Result<Vec<FigureFile>, FiguresError> {
    let Some(first) = studies.first() else {
        return Ok(Vec::new());
    };
    let quantities: Vec<Qoi> = QUANTITIES
        .into_iter()
        .filter(|q| studies.iter().any(|s| s.qoi_index(*q).is_some()))
        .collect();
    if quantities.is_empty() {
        return Ok(Vec::new());
    }
    let groups: Vec<String> = first.stats.groups.iter().map(|g| g.name.clone()).collect();
    let cases: Vec<String> = studies.iter().map(|s| s.case.clone()).collect();
    let title = if studies.len() == 1 {
        format!("Group means ± std: {}", first.title_tail())
    } else {
        format!(
            "Group means ± std, {} cases: {} ({} network)",
            studies.len(),
            cases.join(", "),
            first.network.name
        )
    };
    let fig = Groups {
        title: title.clone(),
        studies,
        quantities,
        groups,
    };
    let caption = format!(
        "Mean (bar) ± 1 std (whisker) of the group-averaged PP, AD and RM per group, for {}; \
         each study at its last complete level.",
        cases.join(", ")
    );
    Ok(vec![sink.put("groups", &fig, title, caption)?])
}
