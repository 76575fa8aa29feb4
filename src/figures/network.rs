//! The network schematic ([`crate::preset::layout_of`]) coloured by a per-artery statistic —
//! the paper's network figures (PP mean and std, first-order Sobol' index of each input) —
//! with a colour bar; and the dominant input of each artery (categorical, Okabe-Ito).
//!
//! Maps use viridis. Mean and std run from the smallest to the largest artery value; Sobol'
//! indices from 0 to 1 so that the maps of the inputs compare. Line width grows with the
//! artery's reference radius so that the aorta reads as the trunk.

use super::data::StudyData;
use super::style::{self, colour, font, viridis, DrawResult, Figure};
use super::{FigureFile, FiguresError, Sink};
use crate::uq::sobol::first_label;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// What colours an artery.
enum Paint {
    /// Viridis over [lo, hi], with the colour bar's label.
    Scale {
        values: Vec<f64>,
        lo: f64,
        hi: f64,
        label: String,
    },
    /// Category k of the names (the dominant input).
    Category {
        index: Vec<usize>,
        names: Vec<String>,
    },
}

struct NetworkMap<'a> {
    data: &'a StudyData,
    title: String,
    paint: Paint,
}

impl Figure for NetworkMap<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 1100)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let root = style::titled(root, &self.title, 20)?;
        let (map, side) = root.split_horizontally(style::sx(760));
        self.map(&map)?;
        match &self.paint {
            Paint::Scale { lo, hi, label, .. } => colour_bar(&side, *lo, *hi, label),
            Paint::Category { names, .. } => categories(&side, names),
        }
    }
}

impl NetworkMap<'_> {
    fn colour_of(&self, v: usize) -> RGBColor {
        match &self.paint {
            Paint::Scale { values, lo, hi, .. } => {
                let t = if hi > lo {
                    (values[v] - lo) / (hi - lo)
                } else {
                    0.5
                };
                viridis(t)
            }
            Paint::Category { index, .. } => colour(index[v]),
        }
    }

    fn map<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let l = &self.data.layout;
        let ((x0, x1), (y0, y1)) = l.bounds();
        // Same scale on both axes: pad the narrower range.
        let (w, h) = area.dim_in_pixel();
        let sx = (x1 - x0).max(1e-9) / (w as f64 - 40.0);
        let sy = (y1 - y0).max(1e-9) / (h as f64 - 40.0);
        let s = sx.max(sy);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let to_px = |(x, y): (f64, f64)| {
            (
                (w as f64 / 2.0 + (x - cx) / s) as i32,
                (h as f64 / 2.0 - (y - cy) / s) as i32,
            )
        };
        let net = &self.data.network;
        let r_max = net
            .vessels
            .iter()
            .map(|v| v.a0_in_m2.sqrt())
            .fold(0.0, f64::max)
            .max(1e-12);
        for (v, vessel) in net.vessels.iter().enumerate() {
            let Some(pts) = l.segment(vessel.id) else {
                continue;
            };
            let px: Vec<(i32, i32)> = pts.iter().map(|&p| to_px(p)).collect();
            let width = style::px(2 + (7.0 * vessel.a0_in_m2.sqrt() / r_max).round() as u32);
            area.draw(&PathElement::new(
                px.clone(),
                self.colour_of(v).stroke_width(width),
            ))
            .de()?;
            let centre = Pos::new(HPos::Center, VPos::Center);
            area.draw_text(
                &vessel.id.to_string(),
                &font(11).color(&RGBColor(60, 60, 60)).pos(centre),
                label_point(&px, width),
            )
            .de()?;
        }
        Ok(())
    }
}

/// Where an artery's id goes: beside the middle of its polyline `px`, off the line by half
/// its `width` and a text height, on the side of the normal (-dy, dx) to the middle segment.
pub fn label_point(px: &[(i32, i32)], width: u32) -> (i32, i32) {
    let k = px.len() / 2;
    let (a, b) = (px[k.saturating_sub(1)], px[k.min(px.len() - 1)]);
    let (a, b) = if a == b && px.len() >= 2 {
        (px[0], px[px.len() - 1])
    } else {
        (a, b)
    };
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let len = dx.hypot(dy);
    let (nx, ny) = if len > 0.0 {
        (-dy / len, dx / len)
    } else {
        (0.0, -1.0)
    };
    let off = 0.5 * f64::from(width) + f64::from(style::px(9));
    let (mx, my) = (0.5 * f64::from(a.0 + b.0), 0.5 * f64::from(a.1 + b.1));
    (
        (mx + off * nx).round() as i32,
        (my + off * ny).round() as i32,
    )
}

fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    label: &str,
) -> Result<(), FiguresError> {
    // At the figure's own size: x 30..70, y 120..900 of the side area's 1068 px.
    let (_, h) = area.dim_in_pixel();
    let (x0, x1) = (style::px(30) as i32, style::px(70) as i32);
    let (top, bottom) = ((h as i32) * 120 / 1068, (h as i32) * 900 / 1068);
    let n = 100;
    for k in 0..n {
        let ya = bottom - (bottom - top) * k / n;
        let yb = bottom - (bottom - top) * (k + 1) / n;
        let c = viridis((k as f64 + 0.5) / n as f64);
        area.draw(&Rectangle::new([(x0, yb), (x1, ya)], c.filled()))
            .de()?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .de()?;
    let left = Pos::new(HPos::Left, VPos::Center);
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let y = bottom - ((bottom - top) as f64 * t) as i32;
        let v = lo + t * (hi - lo);
        area.draw(&PathElement::new(
            vec![(x1, y), (x1 + style::px(8) as i32, y)],
            BLACK.stroke_width(1),
        ))
        .de()?;
        area.draw_text(
            &style::tick(v, hi - lo),
            &font(style::TICK).pos(left),
            (x1 + style::px(12) as i32, y),
        )
        .de()?;
    }
    let rot = font(style::LABEL)
        .transform(FontTransform::Rotate270)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(
        label,
        &rot,
        (x1 + style::px(110) as i32, (top + bottom) / 2),
    )
    .de()
}

fn categories<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    names: &[String],
) -> Result<(), FiguresError> {
    let p = |v: u32| style::px(v) as i32;
    area.draw_text("largest S1", &font(style::LABEL), (p(10), p(120)))
        .de()?;
    for (k, n) in names.iter().enumerate() {
        let y = p(170) + p(40) * k as i32;
        area.draw(&Rectangle::new(
            [(p(10), y), (p(40), y + p(22))],
            colour(k).filled(),
        ))
        .de()?;
        area.draw_text(n, &font(style::LEGEND), (p(50), y + p(2)))
            .de()?;
    }
    Ok(())
}

/// One map of the network figures.
struct MapSpec {
    /// The file stem after `network_<qoi>_`.
    stem: String,
    /// What the map shows, for its title.
    what: String,
    paint: Paint,
    caption: String,
}

/// `network_<qoi>_mean`, `_std`, `_S_<input>` for every input, and `_dominant`.
pub fn write(sink: &Sink, data: &StudyData, q: usize) -> Result<Vec<FigureFile>, FiguresError> {
    let qoi = data.study.case.quantities[q];
    let f = |x: f64| qoi.to_display(x);
    let name = qoi.axis_name();
    let unit_txt = format!("[{}]", qoi.unit().symbol());
    let st = |v: usize| &data.stats.arteries[v].quantities[q].stats;
    let n = data.network.vessels.len();
    let scale = |values: Vec<f64>, fixed: Option<(f64, f64)>, label: String| {
        let (lo, hi) = fixed.unwrap_or_else(|| {
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        });
        Paint::Scale {
            values,
            lo,
            hi,
            label,
        }
    };
    let mut maps: Vec<MapSpec> = vec![
        MapSpec {
            stem: "mean".into(),
            what: format!("mean {name}"),
            paint: scale(
                (0..n).map(|v| f(st(v).mean)).collect(),
                None,
                format!("mean {name} {unit_txt}"),
            ),
            caption: format!("Mean {name} of every artery over the network schematic (viridis)."),
        },
        MapSpec {
            stem: "std".into(),
            what: format!("std of {name}"),
            paint: scale(
                (0..n).map(|v| f(st(v).std)).collect(),
                None,
                format!("std of {name} {unit_txt}"),
            ),
            caption: format!(
                "Standard deviation of {name} of every artery over the network schematic."
            ),
        },
    ];
    for (i, input) in data.stats.inputs.iter().enumerate() {
        maps.push(MapSpec {
            // The file stem keeps its first name (`S_T`): links to written figures stay valid.
            stem: format!("S_{}", super::conditional::file_safe(input)),
            what: format!("first-order Sobol' index {} of {name}", first_label(input)),
            paint: scale(
                (0..n).map(|v| st(v).first[i]).collect(),
                Some((0.0, 1.0)),
                format!("{} [1]", first_label(input)),
            ),
            caption: format!(
                "First-order Sobol' index of {input} for {name} of every artery (0 to 1)."
            ),
        });
    }
    let index = (0..n)
        .map(|v| {
            let s = &st(v).first;
            (0..s.len())
                .max_by(|&a, &b| s[a].total_cmp(&s[b]))
                .unwrap_or(0)
        })
        .collect();
    maps.push(MapSpec {
        stem: "dominant".into(),
        what: format!("input with the largest first-order index for {name}"),
        paint: Paint::Category {
            index,
            names: data.stats.inputs.clone(),
        },
        caption: format!(
            "The input with the largest first-order Sobol' index of {name} at every artery \
             (all zero at level 1: the first input is shown)."
        ),
    });
    let mut out = Vec::new();
    for m in maps {
        let title = format!("Network, {}: {}", m.what, data.title_tail());
        let fig = NetworkMap {
            data,
            title: title.clone(),
            paint: m.paint,
        };
        let file = format!("network_{}_{}", qoi.name(), m.stem);
        out.push(sink.put(&file, &fig, title, m.caption)?);
    }
    Ok(out)
}
