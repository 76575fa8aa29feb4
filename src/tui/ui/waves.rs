//! The waveform pane: p, Q and A of the selected artery over one cycle (the nominal run, the
//! study's mean ± std band and a compared study's mean behind them, the scan's runs), or in
//! the path view the selected quantity along the path from the aortic root.

use crate::tui::app::{App, Mode};
use crate::tui::data::unit_suffix;
use crate::tui::running::RunningWave;
use crate::tui::theme::Theme;
use crate::tui::views::PathPoint;
use crate::tui::widgets::pane;
use crate::tui::widgets::path::{PathChart, Series};
use crate::tui::widgets::waveform::{Curve, Waveform};
use crate::units::{m3s_to_mls, pa_to_mmhg};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

/// Display conversion of the three waveforms: pressure mmHg, flow ml/s, area cm².
const SERIES: [(&str, &str); 3] = [("p", "mmHg"), ("Q", "ml/s"), ("A", "cm²")];

fn to_display(k: usize, v: f64) -> f64 {
    match k {
        0 => pa_to_mmhg(v),
        1 => m3s_to_mls(v),
        _ => v * 1e4,
    }
}

fn conv(k: usize, d: &[f64]) -> Vec<f64> {
    d.iter().map(|&v| to_display(k, v)).collect()
}

pub(super) fn render_waves(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let v = app.selected_artery();
    let title = match v.and_then(|v| app.arteries().get(v)) {
        Some(a) => Line::from(vec![
            Span::styled(format!(" {} ", a.name), t.title()),
            Span::styled(
                format!(
                    "#{} · {} ",
                    a.id,
                    app.groups().get(a.group).map_or("", |s| s.as_str())
                ),
                t.dim(),
            ),
        ]),
        None => Line::styled(" Waveforms ", t.title()),
    };
    let title = match v {
        Some(v) if app.views().path => path_title(app, v, area.width),
        _ => title,
    };
    let b = pane(t, title);
    let inner = b.inner(area);
    b.render(area, buf);
    let Some(v) = v else { return };
    if inner.height < 4 {
        return;
    }
    if app.views().path {
        render_path(app, v, inner, buf);
        return;
    }
    let c = app.visible();
    let waves = c.waves.get(v).filter(|w| w[0].n() > 0);
    let plots = legend_rows(app, waves, c.done, inner, buf);
    let each = plots.height / 3;
    let panes: Vec<Waveform> = (0..3)
        .map(|k| {
            let (curves, band) = waves_curves(app, v, waves, k);
            Waveform {
                label: SERIES[k].0,
                curves,
                band,
                label_w: 0,
                theme: t,
            }
        })
        .collect();
    // One label width for the three, so that they share the time axis.
    let lw = panes.iter().map(Waveform::label_width).max().unwrap_or(0);
    for (k, mut w) in panes.into_iter().enumerate() {
        let extra = if k == 2 { plots.height - 3 * each } else { 0 };
        let r = Rect::new(
            plots.x,
            plots.y + k as u16 * each,
            plots.width,
            each + extra,
        );
        w.label_w = lw;
        w.render(r, buf);
    }
    time_axis(
        app,
        Rect::new(
            inner.x + lw,
            area.y + area.height - 1,
            inner.width.saturating_sub(lw),
            1,
        ),
        buf,
    );
}

/// The legend's row (two rows when the compared study's item does not fit on the first),
/// with the units on the right where there is room; returns the rows left for the plots.
fn legend_rows(
    app: &App,
    waves: Option<&[RunningWave; 3]>,
    done: usize,
    inner: Rect,
    buf: &mut Buffer,
) -> Rect {
    let t = app.theme();
    let legend = waves_legend(app, waves, done);
    let width = |l: &[Span]| l.iter().map(|s| s.width()).sum::<usize>();
    let mut compared = compared_legend(app, "(other inputs: curves only) ");
    if width(&compared) > inner.width as usize {
        compared = compared_legend(app, "(other inputs) ");
    }
    let (lw, cw) = (width(&legend), width(&compared));
    let one_row = lw + cw <= inner.width as usize;
    let mut first = legend;
    if one_row {
        first.extend(compared.iter().cloned());
    }
    let lw = width(&first);
    buf.set_line(inner.x, inner.y, &Line::from(first), inner.width);
    let units = SERIES
        .iter()
        .map(|(n, u)| format!("{n} {u}"))
        .collect::<Vec<_>>()
        .join(" · ");
    if lw + units.chars().count() + 1 < inner.width as usize {
        let x = inner.x + inner.width - units.chars().count() as u16;
        buf.set_string(x, inner.y, &units, t.dim());
    }
    let rows = if one_row || inner.height < 8 {
        1
    } else {
        buf.set_line(inner.x, inner.y + 1, &Line::from(compared), inner.width);
        2
    };
    Rect::new(inner.x, inner.y + rows, inner.width, inner.height - rows)
}

/// The compared study's legend item (`--compare`, study mode): its pen and name, and `remark`
/// when its inputs differ from the visible case's (only the curves are compared).
fn compared_legend(app: &App, remark: &'static str) -> Vec<Span<'static>> {
    let Some(b) = app.compared().filter(|_| app.mode() == Mode::Study) else {
        return Vec::new();
    };
    let t = app.theme();
    let c = app.visible();
    let (glyph, st) = t.pen_sample(Theme::COMPARED);
    let mut out = vec![
        Span::styled(glyph, st),
        Span::raw(format!(" compared: {} ", b.name)),
    ];
    if b.other_inputs(&c.input_info, &c.inputs) {
        out.push(Span::styled(remark, t.dim()));
    }
    out
}

/// The time axis of the waveforms, on the pane's bottom border under the plots: `0 s` and the
/// cycle's period (every run is drawn over its own cycle, shown at the nominal period or, in
/// scan mode, the scan's).
fn time_axis(app: &App, row: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let period = match app.mode() {
        Mode::Scan => app
            .scan()
            .current
            .as_ref()
            .map_or(app.scan().params.period_s, |r| r.params.period_s),
        Mode::Study => app.scan().nominal_params.period_s,
    };
    let (left, right) = ("0 s".to_string(), format!("{period:.2} s"));
    let w = row.width as usize;
    if w < left.len() + right.chars().count() + 2 {
        return;
    }
    buf.set_string(row.x, row.y, &left, t.dim());
    let rx = row.x + (w - right.chars().count()) as u16;
    buf.set_string(rx, row.y, &right, t.dim());
    let name = match app.mode() {
        Mode::Study => " t over one cycle (nominal T) ",
        Mode::Scan => " t over one cycle ",
    };
    let n = name.chars().count();
    if w >= left.len() + right.chars().count() + n + 4 {
        buf.set_string(row.x + ((w - n) / 2) as u16, row.y, name, t.dim());
    }
}

/// The legend of the waveform pane: which curves and band are drawn (each with its colour, or
/// without colour its glyph and attribute).
fn waves_legend(app: &App, waves: Option<&[RunningWave; 3]>, done: usize) -> Vec<Span<'static>> {
    let t = app.theme();
    let item = |tone, name: &str| {
        let (glyph, st) = t.pen_sample(tone);
        [Span::styled(glyph, st), Span::raw(format!(" {name} "))]
    };
    let mut legend: Vec<Span<'static>> = item(Theme::NOMINAL, "nominal").into();
    match app.mode() {
        Mode::Study => {
            if let Some(w) = waves {
                legend.extend(item(Theme::MEAN, "mean"));
                let band = match t.band() {
                    Some(bg) => Span::styled("  ", Style::default().bg(bg)),
                    None => Span::styled("░░", t.band_fill()),
                };
                legend.push(band);
                legend.push(Span::raw(format!(" ±std, n={} ", w[0].n())));
            } else if done > 0 {
                legend.push(Span::styled("(no waveforms in this study)", t.dim()));
            }
        }
        Mode::Scan => {
            legend.extend(item(Theme::SCAN, "scan"));
            if app.scan().previous.is_some() {
                legend.extend(item(Theme::PREVIOUS, "previous"));
            }
        }
    }
    legend
}

/// A curve of tone `tone` with its pen ([`Theme::pen`]).
fn curve(app: &App, data: Vec<f64>, tone: crate::tui::theme::Tone) -> Curve {
    let t = app.theme();
    Curve {
        data,
        color: t.curve(tone),
        pen: t.pen(tone),
    }
}

/// Lower and upper edges of a ±std band.
type Band = (Vec<f64>, Vec<f64>);

/// The curves (and band) of series `k` (p, Q, A) of artery `v` in the waveform pane.
fn waves_curves(
    app: &App,
    v: usize,
    waves: Option<&[RunningWave; 3]>,
    k: usize,
) -> (Vec<Curve>, Option<Band>) {
    let mut curves = Vec::new();
    let mut band = None;
    let series = |w: &crate::study::scan::MidpointWaveforms| conv(k, w.series()[k]);
    match app.mode() {
        Mode::Study => {
            if let Some(b) = app.compared().and_then(|b| b.mean.get(v)) {
                curves.push(curve(app, series(b), Theme::COMPARED));
            }
            if let Some(n) = app.nominal_waves(v) {
                curves.push(curve(app, series(n), Theme::NOMINAL));
            }
            if let Some(w) = waves {
                let m = w[k].mean();
                let s = w[k].std();
                let lo: Vec<f64> = m.iter().zip(&s).map(|(m, s)| m - s).collect();
                let hi: Vec<f64> = m.iter().zip(&s).map(|(m, s)| m + s).collect();
                band = Some((conv(k, &lo), conv(k, &hi)));
                curves.push(curve(app, conv(k, &m), Theme::MEAN));
            }
        }
        Mode::Scan => {
            if let Some(w) = app
                .scan()
                .previous
                .as_ref()
                .and_then(|r| r.waveforms.get(v))
            {
                curves.push(curve(app, series(w), Theme::PREVIOUS));
            }
            if let Some(n) = app.nominal_waves(v) {
                curves.push(curve(app, series(n), Theme::NOMINAL));
            }
            if let Some(w) = app.scan().current.as_ref().and_then(|r| r.waveforms.get(v)) {
                curves.push(curve(app, series(w), Theme::SCAN));
            }
        }
    }
    (curves, band)
}

/// The waveform pane as the path view of artery `v`: the x axis runs from the aortic root to
/// the end of `v`; one point per artery at its midpoint, and a path of one artery is drawn
/// as its value over the artery's own length.
fn render_path(app: &App, v: usize, inner: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let q = app.quantity();
    let pts = app.path_points(v);
    let topo = app.topology();
    let cm = |m: f64| 100.0 * m;
    // Where each point is drawn [cm]: its midpoint, or both ends of a lone artery.
    let xs = |p: &PathPoint| -> Vec<f64> {
        match topo.extent_m(p.artery) {
            Some((a, b)) if pts.len() == 1 => vec![cm(a), cm(b)],
            _ => vec![cm(p.distance_m)],
        }
    };
    let d = |y: f64| q.to_display(y);
    let line = |f: &dyn Fn(&PathPoint) -> Option<f64>| -> Vec<(f64, f64)> {
        pts.iter()
            .filter_map(|p| f(p).map(|y| (p, d(y))))
            .flat_map(|(p, y)| xs(p).into_iter().map(move |x| (x, y)))
            .collect()
    };
    let mut series = Vec::new();
    if pts.iter().any(|p| p.mean.is_some() && p.std.is_some()) {
        for (name, sign) in [("mean-std", -1.0), ("mean+std", 1.0)] {
            series.push(Series {
                name,
                points: line(&|p| Some(p.mean? + sign * p.std?)),
                color: t.band_edge(),
            });
        }
    }
    series.push(Series {
        name: "nominal",
        points: line(&|p| p.nominal),
        color: t.curve(Theme::NOMINAL),
    });
    let (name, tone) = match app.mode() {
        Mode::Study => ("mean", Theme::MEAN),
        Mode::Scan => ("scan", Theme::SCAN),
    };
    series.push(Series {
        name,
        points: line(&|p| p.mean),
        color: t.curve(tone),
    });
    let unit = unit_suffix(q);
    PathChart {
        series,
        x_bounds: topo.extent_m(v).map(|(_, end)| [0.0, cm(end)]),
        y_title: format!("{}{unit}", q.label()),
        theme: t,
    }
    .render(inner, buf);
}

/// The path view's title: the path's ends and its length in arteries, shortened until it fits
/// `width` cells (a lone artery: its name and length).
fn path_title(app: &App, v: usize, width: u16) -> Line<'static> {
    let t = app.theme();
    let path = app.topology().path_to(v);
    let name = |i: usize| app.arteries().get(i).map_or("?".into(), |a| a.name.clone());
    let q = app.quantity().label();
    let n = path.len();
    let candidates: Vec<(String, String)> = if n <= 1 {
        let len = app.topology().extent_m(v).map_or(String::new(), |(a, b)| {
            format!("· {:.1} cm ", 100.0 * (b - a))
        });
        vec![
            (format!(" {q} along {} ", name(v)), len),
            (format!(" {q} along {} ", name(v)), String::new()),
            (format!(" {q} "), format!("· {} ", name(v))),
        ]
    } else {
        let first = path.first().map_or_else(String::new, |&i| name(i));
        vec![
            (
                format!(" {q} along the path "),
                format!("· {first} → {} · {n} arteries ", name(v)),
            ),
            (
                format!(" {q} along the path "),
                format!("· to {} · {n} arteries ", name(v)),
            ),
            (
                format!(" {q} "),
                format!("· root → {} · {n} arteries ", name(v)),
            ),
            (format!(" {q} "), format!("· → {} ", name(v))),
        ]
    };
    let room = width.saturating_sub(2) as usize;
    let fits = |(a, b): &(String, String)| a.chars().count() + b.chars().count() <= room;
    let (a, b) = candidates
        .iter()
        .find(|c| fits(c))
        .or(candidates.last())
        .cloned()
        .unwrap_or_default();
    Line::from(vec![Span::styled(a, t.title()), Span::styled(b, t.dim())])
}
