//! Sobol' indices: first order (stacked) and total of every artery, grouped by the network's
//! report groups (the paper's groups), and one pie per group (first order per input, the
//! second-order interactions, the rest).
//!
//! Level 1 (decision): one run gives a chaos of order 0, no variance and no indices. The
//! figures are still written, with their axes, and say "not enough levels" in the plot, so that
//! a figure set of a just-started study is complete and its captions explain the gap.

use super::data::StudyData;
use super::paths::draw_markers;
use super::style::{self, colour, font, DrawResult, Figure, LIGHT_GREY};
use super::{FigureFile, FiguresError, Sink};
use crate::uq::sobol::{first_label, total_label};
use crate::uq::OutputStatistics;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The note drawn when the level's chaos has no variance to split.
pub const NOT_ENOUGH: &str = "not enough levels: order 0 has no variance to split";

/// A group's slots on the x axis of the per-artery bars: `start..end` of [`GroupOrder::order`].
struct GroupSlots {
    name: String,
    start: usize,
    end: usize,
}

/// The arteries in group order (vessel indices), with each group's slots.
struct GroupOrder {
    order: Vec<usize>,
    groups: Vec<GroupSlots>,
}

fn group_order(data: &StudyData) -> GroupOrder {
    let mut order = Vec::new();
    let mut groups = Vec::new();
    for (name, members) in &data.study.ctx.groups {
        let start = order.len();
        order.extend(members.iter().copied());
        groups.push(GroupSlots {
            name: name.clone(),
            start,
            end: order.len(),
        });
    }
    GroupOrder { order, groups }
}

/// What a legend entry of the bars stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Swatch {
    /// Input i (its palette colour, its marker).
    Input(usize),
    /// The share of interactions (grey).
    Interactions,
}

struct Bars<'a> {
    data: &'a StudyData,
    q: usize,
    title: String,
}

impl Figure for Bars<'_> {
    fn size(&self) -> (u32, u32) {
        (1400, 900)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let root = style::titled(root, &self.title, style::TITLE)?;
        let (top, bottom) = root.split_vertically(style::sy(440));
        self.panel(&top, true)?;
        self.panel(&bottom, false)?;
        Ok(())
    }
}

impl Bars<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        first: bool,
    ) -> Result<(), FiguresError> {
        let data = self.data;
        let (strip, area) = area.split_vertically(style::sy(34));
        self.legend_strip(&strip, first)?;
        let GroupOrder { order, groups } = group_order(data);
        let n = order.len() as f64;
        let ids: Vec<u32> = order.iter().map(|&v| data.network.vessels[v].id).collect();
        let label = |x: &f64| {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < ids.len() {
                ids[k as usize].to_string()
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(&area)
            .margin(style::px(15))
            .x_label_area_size(style::px(55))
            .y_label_area_size(style::px(80))
            .build_cartesian_2d(-0.5..n - 0.5, 0.0..1.12)
            .de()?;
        chart
            .configure_mesh()
            .x_labels(ids.len() + 5)
            .x_label_formatter(&label)
            .disable_x_mesh()
            .light_line_style(WHITE.mix(0.0))
            .x_desc("artery id (grouped by the paper's groups)")
            .y_desc(if first {
                "first-order index S1 [1]"
            } else {
                "total index ST [1]"
            })
            .axis_desc_style(font(style::LABEL))
            .label_style(font(13))
            .y_label_style(font(style::TICK))
            .y_label_formatter(&|v: &f64| style::tick(*v, 1.0))
            .draw()
            .de()?;
        group_bands(&mut chart, &groups)?;
        let st =
            |v: usize| -> &OutputStatistics { &data.stats.arteries[v].quantities[self.q].stats };
        let inputs = &data.stats.inputs;
        if order.iter().all(|&v| !(st(v).variance > 0.0)) {
            chart
                .draw_series([Text::new(NOT_ENOUGH, (0.1 * n, 0.5), font(style::LABEL))])
                .de()?;
            return Ok(());
        }
        if first {
            for i in 0..inputs.len() {
                let c = colour(i);
                let rects = order.iter().enumerate().map(|(k, &v)| {
                    let base: f64 = st(v).first[..i].iter().sum();
                    let x = k as f64;
                    Rectangle::new(
                        [(x - 0.4, base), (x + 0.4, base + st(v).first[i])],
                        c.filled(),
                    )
                });
                chart.draw_series(rects).de()?;
            }
            let rest = order.iter().enumerate().map(|(k, &v)| {
                let s: f64 = st(v).first.iter().sum();
                let x = k as f64;
                Rectangle::new(
                    [(x - 0.4, s), (x + 0.4, s.max(1.0))],
                    RGBColor(180, 180, 180).filled(),
                )
            });
            chart.draw_series(rest).de()?;
        } else {
            for i in 0..inputs.len() {
                let c = colour(i);
                let pts: Vec<(f64, f64)> = order
                    .iter()
                    .enumerate()
                    .map(|(k, &v)| (k as f64, st(v).total[i]))
                    .collect();
                draw_markers(&mut chart, &pts, i, c, "")?;
            }
        }
        Ok(())
    }

    /// The legend as one row above the panel: a box per input (and the interaction share) for
    /// the first-order panel, a marker per input for the total-index panel.
    fn legend_strip<DB: DrawingBackend>(
        &self,
        strip: &DrawingArea<DB, Shift>,
        first: bool,
    ) -> Result<(), FiguresError> {
        let mut x = 100;
        let y = 20;
        let mut items: Vec<(String, Swatch)> = Vec::new();
        for (i, name) in self.data.stats.inputs.iter().enumerate() {
            let label = if first {
                first_label(name)
            } else {
                total_label(name)
            };
            items.push((label, Swatch::Input(i)));
        }
        if first {
            items.push(("interactions 1 − Σ S1".into(), Swatch::Interactions));
        }
        let left = Pos::new(HPos::Left, VPos::Center);
        for (label, swatch) in items {
            match swatch {
                Swatch::Interactions => {
                    let g = RGBColor(180, 180, 180);
                    strip
                        .draw(&Rectangle::new([(x, y - 8), (x + 16, y + 8)], g.filled()))
                        .de()?;
                }
                Swatch::Input(i) if first => {
                    strip
                        .draw(&Rectangle::new(
                            [(x, y - 8), (x + 16, y + 8)],
                            colour(i).filled(),
                        ))
                        .de()?;
                }
                Swatch::Input(i) => {
                    let st = colour(i).stroke_width(2);
                    let p = (x + 8, y);
                    match i % 4 {
                        0 => strip.draw(&Circle::new(p, 5, st)).de()?,
                        1 => strip.draw(&Cross::new(p, 6, st)).de()?,
                        2 => strip.draw(&TriangleMarker::new(p, 7, st)).de()?,
                        _ => strip
                            .draw(&Rectangle::new([(x + 3, y - 5), (x + 13, y + 5)], st))
                            .de()?,
                    }
                }
            }
            strip
                .draw_text(&label, &font(style::LEGEND).pos(left), (x + 24, y))
                .de()?;
            x += 50 + 11 * label.chars().count() as i32;
        }
        Ok(())
    }
}

/// Alternate grey bands behind the groups' arteries, each group's name on top.
fn group_bands<'a, DB: DrawingBackend + 'a>(
    chart: &mut super::paths::Chart<'a, DB>,
    groups: &[GroupSlots],
) -> Result<(), FiguresError> {
    for (g, slots) in groups.iter().enumerate() {
        let (x0, x1) = (slots.start as f64 - 0.5, slots.end as f64 - 0.5);
        if g % 2 == 1 {
            chart
                .draw_series([Rectangle::new(
                    [(x0, 0.0), (x1, 1.12)],
                    LIGHT_GREY.mix(0.5).filled(),
                )])
                .de()?;
        }
        let anchor = Pos::new(HPos::Center, VPos::Top);
        chart
            .draw_series([Text::new(
                slots.name.clone(),
                (0.5 * (x0 + x1), 1.11),
                font(13).pos(anchor),
            )])
            .de()?;
    }
    Ok(())
}

/// Slices of a pie: first order per input, second-order interactions, higher order.
fn slices(s: &OutputStatistics) -> Vec<f64> {
    let d = s.first.len();
    let mut v: Vec<f64> = s.first.clone();
    let mut second = 0.0;
    for i in 0..d {
        for j in i + 1..d {
            second += s.second[i][j];
        }
    }
    v.push(second);
    let used: f64 = v.iter().sum();
    v.push((1.0 - used).max(0.0));
    v
}

struct Pies<'a> {
    data: &'a StudyData,
    q: usize,
    title: String,
}

impl Figure for Pies<'_> {
    fn size(&self) -> (u32, u32) {
        (1400, 850)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let root = style::titled(root, &self.title, style::TITLE)?;
        let (body, legend) = root.split_vertically(style::sy(700));
        let groups = &self.data.stats.groups;
        let cols = 4usize;
        let rows = groups.len().div_ceil(cols).max(1);
        let cells = body.split_evenly((rows, cols));
        for (g, cell) in groups.iter().zip(cells.iter()) {
            let s = &g.quantities[self.q].stats;
            pie(cell, &g.name, s)?;
        }
        self.legend(&legend)
    }
}

impl Pies<'_> {
    fn legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), FiguresError> {
        let mut names: Vec<String> = self
            .data
            .stats
            .inputs
            .iter()
            .map(|n| first_label(n))
            .collect();
        names.push("second order Σ S2".into());
        names.push("higher order".into());
        let mut x = 40;
        for (k, name) in names.iter().enumerate() {
            area.draw(&Rectangle::new(
                [(x, 30), (x + 22, 52)],
                slice_colour(k, names.len()).filled(),
            ))
            .de()?;
            area.draw_text(name, &font(style::LEGEND), (x + 30, 32))
                .de()?;
            x += 60 + 11 * name.chars().count() as i32;
        }
        Ok(())
    }
}

/// Inputs take the palette; the interaction slices two greys.
fn slice_colour(k: usize, n: usize) -> RGBColor {
    if k + 2 == n {
        RGBColor(120, 120, 120)
    } else if k + 1 == n {
        RGBColor(200, 200, 200)
    } else {
        colour(k)
    }
}

/// One pie drawn as polygons (pixel coordinates of the cell), clockwise from 12 o'clock, with
/// the percentage of slices of at least 5 %.
fn pie<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    name: &str,
    s: &OutputStatistics,
) -> Result<(), FiguresError> {
    let (w, h) = cell.dim_in_pixel();
    let (cx, cy) = (w as f64 / 2.0, h as f64 / 2.0 + 12.0);
    let r = (w.min(h) as f64 / 2.0 - 30.0).max(10.0);
    let top = Pos::new(HPos::Center, VPos::Top);
    cell.draw_text(name, &font(style::LEGEND).pos(top), (w as i32 / 2, 2))
        .de()?;
    let v = slices(s);
    let total: f64 = v.iter().sum();
    if !(s.variance > 0.0) || !(total > 0.0) {
        cell.draw(&Circle::new(
            (cx as i32, cy as i32),
            r as i32,
            LIGHT_GREY.filled(),
        ))
        .de()?;
        let c = Pos::new(HPos::Center, VPos::Center);
        cell.draw_text(
            "not enough levels",
            &font(14).pos(c),
            (cx as i32, cy as i32),
        )
        .de()?;
        return Ok(());
    }
    let mut a0 = 0.0;
    let n = v.len();
    for (k, &x) in v.iter().enumerate() {
        let frac = x / total;
        if frac <= 0.0 {
            continue;
        }
        let a1 = a0 + frac * std::f64::consts::TAU;
        let steps = ((a1 - a0) / 0.05).ceil().max(1.0) as usize;
        let mut poly = vec![(cx as i32, cy as i32)];
        for t in 0..=steps {
            let a = a0 + (a1 - a0) * t as f64 / steps as f64;
            poly.push(((cx + r * a.sin()) as i32, (cy - r * a.cos()) as i32));
        }
        cell.draw(&Polygon::new(poly, slice_colour(k, n).filled()))
            .de()?;
        if frac >= 0.05 {
            let am = 0.5 * (a0 + a1);
            let p = (
                (cx + 0.62 * r * am.sin()) as i32,
                (cy - 0.62 * r * am.cos()) as i32,
            );
            let c = Pos::new(HPos::Center, VPos::Center);
            let txt = if k + 1 == n || k + 2 == n || colour(k) == RGBColor(0, 0, 0) {
                font(15).pos(c)
            } else {
                font(15).pos(c).color(&WHITE)
            };
            cell.draw_text(&format!("{:.0} %", 100.0 * frac), &txt, p)
                .de()?;
        }
        a0 = a1;
    }
    Ok(())
}

/// `sobol_<qoi>` and `pies_<qoi>`.
pub fn write(sink: &Sink, data: &StudyData, q: usize) -> Result<Vec<FigureFile>, FiguresError> {
    let qoi = data.study.case.quantities[q];
    let name = qoi.axis_name();
    let t1 = format!("Sobol' indices of {name} per artery: {}", data.title_tail());
    let bars = Bars {
        data,
        q,
        title: t1.clone(),
    };
    let c1 = format!(
        "First-order Sobol' indices of {name} (stacked, one colour per input; grey: the share of \
         interactions 1 − Σ S1) and total indices ST (markers) of every artery, grouped by the \
         paper's groups; from the chaos coefficients (Sudret 2008)."
    );
    let t2 = format!("Sobol' shares of {name} per group: {}", data.title_tail());
    let pies = Pies {
        data,
        q,
        title: t2.clone(),
    };
    let c2 = format!(
        "Variance shares of the group-averaged {name}: first-order index of each input, the \
         second-order interactions Σ S2 and the higher-order rest, one pie per group."
    );
    Ok(vec![
        sink.put(&format!("sobol_{}", qoi.name()), &bars, t1, c1)?,
        sink.put(&format!("pies_{}", qoi.name()), &pies, t2, c2)?,
    ])
}
