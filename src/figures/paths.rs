//! Statistics along the main arterial paths from the root, against generation × distance, as
//! Brault et al. (2017) draw PP amplification (their AF figure) and the input correlations
//! (their rho_PP,T / rho_PP,Qmax figure).
//!
//! x of an artery = its bifurcation generation × the tree distance from the aortic root to its
//! midpoint [m] ([`crate::study::ArteryInfo`]), the paper's "number of bifurcations times the
//! metric distance from the heart" (0 for the ascending aorta). Paths (decision): for the
//! 55-artery networks, aorta → right leg (to 54 R. posterior tibial), → left arm (22 L. radial),
//! → right arm (8 R. radial), → head (12 R. internal carotid, through the AF reference artery
//! 5); for other networks, the (up to four) longest root-to-outlet paths. The correlation
//! figure follows the aorta → right leg path, as the paper's RM correlation figure does.

use super::data::StudyData;
use super::style::{self, colour, font, DrawResult, Figure, NOMINAL_GREY};
use super::{FigureFile, FiguresError, Sink};
use crate::network::End;
use crate::preset::LayoutSource;
use crate::study::Qoi;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// Solid line of this width.
    Line(u32),
    /// Dashed thin line.
    Dashed,
    /// Line with markers of shape k ([`marker_shape`]).
    LineMarkers(usize),
}

/// One series of a line chart; an empty label keeps it out of the legend.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub colour: RGBColor,
    pub kind: Kind,
    pub points: Vec<(f64, f64)>,
}

/// A line chart with a legend.
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed y range (e.g. [-1, 1] for correlations), else from the data.
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes (where the data leave room).
    pub legend: SeriesLabelPosition,
}

fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo < hi) {
        let c = if lo.is_finite() { lo } else { 0.0 };
        let h = if c == 0.0 { 1.0 } else { 0.05 * c.abs() };
        return (c - h, c + h);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

impl Figure for LineChart {
    fn size(&self) -> (u32, u32) {
        (1100, 750)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let root = style::titled(root, &self.title, style::TITLE)?;
        self.plot(&root, None)
    }
}

/// Line charts side by side under one title, each with its caption (the main paths when
/// some are much shorter than the longest: their own x range each).
pub struct SplitChart {
    pub title: String,
    pub panels: Vec<(String, LineChart)>,
}

impl Figure for SplitChart {
    fn size(&self) -> (u32, u32) {
        (1600, 750)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError> {
        let root = style::titled(root, &self.title, style::TITLE)?;
        let n = self.panels.len().max(1) as u32;
        let cells = root.split_evenly((1, n as usize));
        for ((caption, chart), cell) in self.panels.iter().zip(&cells) {
            chart.plot(cell, Some(caption))?;
        }
        Ok(())
    }
}

impl LineChart {
    /// The chart in `area`, under `caption` if given (the figure's title is the caller's).
    pub fn plot<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: Option<&str>,
    ) -> Result<(), FiguresError> {
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let (x0, x1) = padded_range(all().map(|p| p.0));
        let (y0, y1) = self
            .y_range
            .unwrap_or_else(|| padded_range(all().map(|p| p.1)));
        let mut builder = ChartBuilder::on(area);
        if let Some(c) = caption {
            builder.caption(c, font(style::LABEL));
        }
        let mut chart = builder
            .margin(style::px(12))
            .x_label_area_size(style::px(60))
            .y_label_area_size(style::px(90))
            .build_cartesian_2d(x0.min(0.0)..x1, y0..y1)
            .de()?;
        // Ticks without needless decimals, never "-0".
        let x_tick = |v: &f64| style::tick(*v, x1 - x0.min(0.0));
        let y_tick = |v: &f64| style::tick(*v, y1 - y0);
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&x_tick)
            .y_label_formatter(&y_tick)
            .axis_desc_style(font(style::LABEL))
            .label_style(font(style::TICK))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .de()?;
        for s in &self.series {
            let c = s.colour;
            let label = s.label.clone();
            match s.kind {
                Kind::Line(w) => {
                    let a = chart
                        .draw_series(LineSeries::new(s.points.clone(), c.stroke_width(w)))
                        .de()?;
                    if !label.is_empty() {
                        a.label(label).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(w))
                        });
                    }
                }
                Kind::Dashed => {
                    let a = chart
                        .draw_series(DashedLineSeries::new(
                            s.points.clone(),
                            8,
                            6,
                            c.stroke_width(2),
                        ))
                        .de()?;
                    if !label.is_empty() {
                        a.label(label).legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (8, 0)], c.stroke_width(2))
                                + PathElement::new(vec![(14, 0), (22, 0)], c.stroke_width(2))
                        });
                    }
                }
                Kind::LineMarkers(m) => {
                    chart
                        .draw_series(LineSeries::new(s.points.clone(), c.stroke_width(2)))
                        .de()?;
                    draw_markers(&mut chart, &s.points, m, c, &label)?;
                }
            }
        }
        chart
            .configure_series_labels()
            .label_font(font(style::LEGEND))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(self.legend.clone())
            .draw()
            .de()?;
        Ok(())
    }
}

/// The chart type of the line and bar figures.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How many series [`draw_markers`] tells apart by shape alone (greyscale print): five
/// outlines (circle, square, triangle, diamond, inverted triangle), then the same filled.
pub const MARKER_SHAPES: usize = 10;

/// The outline of marker shape `m` (cycling after [`MARKER_SHAPES`]) of radius `r` [px]
/// about its centre, and whether it is filled.
pub fn marker_shape(m: usize, r: i32) -> (Vec<(i32, i32)>, bool) {
    let k = m % MARKER_SHAPES;
    let f = f64::from(r);
    let at = |x: f64, y: f64| ((x * f).round() as i32, (y * f).round() as i32);
    let pts = match k % 5 {
        0 => (0..16)
            .map(|i| {
                let a = f64::from(i) * std::f64::consts::TAU / 16.0;
                at(a.cos(), a.sin())
            })
            .collect(),
        1 => vec![
            at(-0.85, -0.85),
            at(0.85, -0.85),
            at(0.85, 0.85),
            at(-0.85, 0.85),
        ],
        2 => vec![at(0.0, -1.1), at(1.0, 0.75), at(-1.0, 0.75)],
        3 => vec![at(0.0, -1.15), at(1.0, 0.0), at(0.0, 1.15), at(-1.0, 0.0)],
        _ => vec![at(0.0, 1.1), at(1.0, -0.75), at(-1.0, -0.75)],
    };
    (pts, k >= 5)
}

/// Markers of shape `m` ([`marker_shape`]) at `pts`, with a legend entry of the same shape
/// when `label` is not empty.
pub fn draw_markers<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    pts: &[(f64, f64)],
    m: usize,
    c: RGBColor,
    label: &str,
) -> Result<(), FiguresError> {
    let (shape, filled) = marker_shape(m, style::px(6) as i32);
    let label = label.to_string();
    let named = !label.is_empty();
    if filled {
        let st = c.filled();
        let el = move |p: (i32, i32), shape: &[(i32, i32)]| {
            EmptyElement::at(p) + Polygon::new(shape.to_vec(), st)
        };
        let a = chart
            .draw_series(
                pts.iter()
                    .map(|&p| EmptyElement::at(p) + Polygon::new(shape.clone(), st)),
            )
            .de()?;
        if named {
            a.label(label).legend(move |(x, y)| el((x + 11, y), &shape));
        }
    } else {
        let st = c.stroke_width(2);
        let mut closed = shape.clone();
        closed.push(shape[0]);
        let el = move |p: (i32, i32), closed: &[(i32, i32)]| {
            EmptyElement::at(p) + PathElement::new(closed.to_vec(), st)
        };
        let a = chart
            .draw_series(
                pts.iter()
                    .map(|&p| EmptyElement::at(p) + PathElement::new(closed.clone(), st)),
            )
            .de()?;
        if named {
            a.label(label)
                .legend(move |(x, y)| el((x + 11, y), &closed));
        }
    }
    Ok(())
}

/// A path from the aortic root, as the figures label it.
pub struct MainPath {
    /// The legend's label (`aorta → right leg (A54)`).
    pub label: String,
    /// Vessel indices from the root to the path's end.
    pub vessels: Vec<usize>,
}

/// The main paths.
pub fn main_paths(data: &StudyData) -> Vec<MainPath> {
    let net = &data.network;
    let named: [(&str, u32); 4] = [
        ("aorta → right leg", 54),
        ("→ left arm", 22),
        ("→ right arm", 8),
        ("→ head", 12),
    ];
    if matches!(data.layout.source, LayoutSource::Fixed(_))
        && named.iter().all(|(_, id)| net.index_of(*id).is_some())
    {
        return named
            .iter()
            .filter_map(|(l, id)| {
                let v = net.index_of(*id)?;
                Some(MainPath {
                    label: format!("{l} (A{id})"),
                    vessels: net.path_to(v),
                })
            })
            .collect();
    }
    // Longest root-to-outlet paths by distance.
    let info = &data.stats.arteries;
    let mut outlets: Vec<usize> = (0..net.vessels.len())
        .filter(|&v| matches!(net.vessels[v].end, End::Outlet(_)))
        .collect();
    outlets.sort_by(|&a, &b| {
        let da = info[a].info.path_distance_m;
        let db = info[b].info.path_distance_m;
        db.total_cmp(&da)
    });
    outlets
        .into_iter()
        .take(4)
        .map(|v| MainPath {
            label: format!("root → {}", net.vessels[v].id),
            vessels: net.path_to(v),
        })
        .collect()
}

/// x of vessel v: generation × path distance [m].
pub fn x_of(data: &StudyData, v: usize) -> f64 {
    let i = &data.stats.arteries[v].info;
    i.generation as f64 * i.path_distance_m
}

pub const X_LABEL: &str = "bifurcation generation × distance from the aortic root [m]";

/// The series of `paths` (colour k each, as in [`main_paths`]' order): mean, mean ± std and
/// the run at the nominal inputs (named once).
fn path_series(data: &StudyData, q: usize, paths: &[(usize, &MainPath)]) -> Vec<Series> {
    let qoi = data.study.case.quantities[q];
    let f = |x: f64| qoi.to_display(x);
    let mut series = Vec::new();
    for (
        n,
        &(
            k,
            MainPath {
                label,
                vessels: path,
            },
        ),
    ) in paths.iter().enumerate()
    {
        let c = colour(k);
        let st = |v: usize| &data.stats.arteries[v].quantities[q].stats;
        let pts = |g: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
            path.iter().map(|&v| (x_of(data, v), f(g(v)))).collect()
        };
        series.push(Series {
            label: label.clone(),
            colour: c,
            kind: Kind::Line(3),
            points: pts(&|v| st(v).mean),
        });
        for sign in [1.0, -1.0] {
            series.push(Series {
                label: String::new(),
                colour: c,
                kind: Kind::Dashed,
                points: pts(&|v| st(v).mean + sign * st(v).std),
            });
        }
        if data.nominal.is_some() {
            series.push(Series {
                label: if n == 0 {
                    "nominal inputs".into()
                } else {
                    String::new()
                },
                colour: NOMINAL_GREY,
                kind: Kind::Line(2),
                points: pts(&|v| data.nominal_at(data.column(q, v)).unwrap_or(f64::NAN)),
            });
        }
    }
    series.push(Series {
        label: "mean ± 1 std".into(),
        colour: BLACK,
        kind: Kind::Dashed,
        points: Vec::new(),
    });
    series
}

/// The path figure: one chart, or two side by side when some paths end before half the
/// longest's x (network55: the arm and head paths end near x = 3, the leg's at 16): the long
/// paths left, the short ones right on their own x range, so that none is squeezed.
enum PathFigure {
    One(LineChart),
    Split(SplitChart),
}

/// A main path with its index in [`main_paths`] (its colour).
type Numbered<'a> = (usize, &'a MainPath);

fn path_chart(data: &StudyData, q: usize, title: String) -> PathFigure {
    let qoi = data.study.case.quantities[q];
    let paths = main_paths(data);
    let end = |p: &MainPath| p.vessels.iter().map(|&v| x_of(data, v)).fold(0.0, f64::max);
    let longest = paths.iter().map(end).fold(0.0, f64::max);
    let (long, short): (Vec<Numbered>, Vec<Numbered>) = paths
        .iter()
        .enumerate()
        .partition(|(_, p)| end(p) >= 0.5 * longest);
    let chart = |series| LineChart {
        title: title.clone(),
        x_label: X_LABEL.into(),
        y_label: axis_label(qoi),
        series,
        y_range: None,
        legend: SeriesLabelPosition::LowerRight,
    };
    if short.is_empty() || long.is_empty() {
        let all: Vec<(usize, &MainPath)> = paths.iter().enumerate().collect();
        return PathFigure::One(chart(path_series(data, q, &all)));
    }
    let names = |ps: &[(usize, &MainPath)]| {
        ps.iter()
            .map(|(_, p)| p.label.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    // One y range for both panels, so that their values compare.
    let (a, b) = (path_series(data, q, &long), path_series(data, q, &short));
    let y = padded_range(
        a.iter()
            .chain(&b)
            .flat_map(|s| s.points.iter().map(|p| p.1)),
    );
    let panel = |series| LineChart {
        y_range: Some(y),
        ..chart(series)
    };
    PathFigure::Split(SplitChart {
        title: title.clone(),
        panels: vec![(names(&long), panel(a)), (names(&short), panel(b))],
    })
}

/// A quantity's axis label with its unit: `PP [mmHg]`, `AD [%]`, `RM = Pb/Pf [1]`.
pub fn axis_label(q: Qoi) -> String {
    format!("{} [{}]", q.axis_name(), q.unit().symbol())
}

/// `path_<qoi>` and, when the study keeps AF, `path_af`.
pub fn write(sink: &Sink, data: &StudyData, q: usize) -> Result<Vec<FigureFile>, FiguresError> {
    let mut out = Vec::new();
    let mut qs = vec![q];
    if let Some(af) = data.qoi_index(Qoi::Af) {
        if af != q {
            qs.push(af);
        }
    }
    for q in qs {
        let qoi = data.study.case.quantities[q];
        let title = format!(
            "{} along the main paths: {}",
            qoi.axis_name(),
            data.title_tail()
        );
        let caption = format!(
            "Mean (solid) ± 1 std (dashed) of {} at each artery's midpoint along the main paths \
             from the aortic root, against generation × distance; grey: the run at the nominal \
             inputs (every input at its mean){}.",
            qoi.axis_name(),
            if qoi == Qoi::Af {
                "; AF is relative to the right common carotid (A5), as in the paper"
            } else {
                ""
            }
        );
        let stem = format!("path_{}", qoi.name());
        out.push(match path_chart(data, q, title.clone()) {
            PathFigure::One(c) => sink.put(&stem, &c, title, caption)?,
            PathFigure::Split(c) => sink.put(&stem, &c, title, caption)?,
        });
    }
    Ok(out)
}

/// `correlation_<qoi>`: correlation with each input along aorta → right leg.
pub fn write_correlation(
    sink: &Sink,
    data: &StudyData,
    q: usize,
) -> Result<Vec<FigureFile>, FiguresError> {
    let qoi = data.study.case.quantities[q];
    let paths = main_paths(data);
    let Some(MainPath {
        label,
        vessels: path,
    }) = paths.first()
    else {
        return Ok(Vec::new());
    };
    let series = data
        .stats
        .inputs
        .iter()
        .enumerate()
        .map(|(i, name)| Series {
            label: format!("ρ({}, {name})", qoi.name().to_uppercase()),
            colour: colour(i),
            kind: Kind::LineMarkers(i),
            points: path
                .iter()
                .map(|&v| {
                    let c = data.stats.arteries[v].quantities[q].stats.correlation[i];
                    (x_of(data, v), c)
                })
                .collect(),
        })
        .collect();
    let title = format!(
        "Correlation of {} with each input, {label}: {}",
        qoi.name().to_uppercase(),
        data.title_tail()
    );
    let caption = format!(
        "Correlation coefficient of {} with each input at the arteries of the path {label}, \
         from the chaos (rho = c_(e_i) / std); markers at each artery's midpoint.",
        qoi.axis_name()
    );
    let chart = LineChart {
        title: title.clone(),
        x_label: X_LABEL.into(),
        y_label: "correlation coefficient [1]".into(),
        series,
        y_range: Some((-1.05, 1.05)),
        legend: SeriesLabelPosition::LowerRight,
    };
    Ok(vec![sink.put(
        &format!("correlation_{}", qoi.name()),
        &chart,
        title,
        caption,
    )?])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ten marker shapes differ pairwise (outline or fill), so ten inputs read apart in
    /// greyscale; the eleventh repeats the first.
    #[test]
    fn ten_distinct_marker_shapes() {
        let shapes: Vec<_> = (0..MARKER_SHAPES).map(|m| marker_shape(m, 6)).collect();
        for a in 0..shapes.len() {
            for b in a + 1..shapes.len() {
                assert_ne!(shapes[a], shapes[b], "shapes {a} and {b}");
            }
        }
        assert_eq!(marker_shape(MARKER_SHAPES, 6), shapes[0]);
    }
}
