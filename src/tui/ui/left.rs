//! The left pane: the artery tree (groups, arteries and the selected quantity's figure of
//! each) or, in the network view, the network map coloured by a statistic.

use crate::tui::app::App;
use crate::tui::case::Row;
use crate::tui::data::unit_suffix;
use crate::tui::views::NetColor;
use crate::tui::widgets::artery_tree::{ArteryTree, TreeLine};
use crate::tui::widgets::network::NetworkMap;
use crate::tui::widgets::pane;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

/// `mean±std` (or the mean alone) of the selected quantity in display units.
pub fn format_figure(app: &App, mean: f64, std: Option<f64>) -> String {
    let q = app.quantity();
    match std {
        Some(s) => format!("{}±{}", q.format(mean), q.format(s)),
        None => q.format(mean),
    }
}

/// Every row of the tree as it is folded now, each artery with its figure coloured by where
/// its mean lies in the range over all arteries.
fn tree_lines(app: &App) -> Vec<TreeLine<'_>> {
    let figures: Vec<Option<(f64, Option<f64>)>> =
        (0..app.arteries().len()).map(|v| app.figure(v)).collect();
    let (lo, hi) = figures
        .iter()
        .flatten()
        .map(|f| f.0)
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    app.rows()
        .into_iter()
        .map(|row| match row {
            Row::Group(g) => TreeLine::Group {
                name: &app.groups()[g],
                folded: app.folded()[g],
                count: app.members()[g].len(),
            },
            Row::Artery(v) => {
                let a = &app.arteries()[v];
                TreeLine::Artery {
                    id: a.id,
                    name: &a.name,
                    figure: figures[v].map(|(m, s)| (format_figure(app, m, s), (m - lo) / span)),
                }
            }
        })
        .collect()
}

pub(super) fn render_tree(app: &App, area: Rect, rows: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let q = app.quantity();
    let unit = unit_suffix(q);
    let title = Line::from(vec![
        Span::styled(" Arteries ", t.title()),
        Span::styled(
            format!("· {}{unit} · {} ", q.label(), app.figure_source()),
            t.dim(),
        ),
    ]);
    pane(t, title)
        .border_style(t.border_focus())
        .render(area, buf);
    let lines = tree_lines(app);
    ArteryTree {
        rows: &lines,
        cursor: app.cursor(),
        theme: t,
    }
    .render(rows, buf);
}

/// The left pane as a network map.
pub(super) fn render_network(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let q = app.quantity();
    let sel = app.selected_artery();
    let mut title = vec![Span::styled(" Network ", t.title())];
    title.push(Span::styled(
        format!("· {} {} ", q.label(), app.color_label()),
        t.dim(),
    ));
    if let Some(a) = sel.and_then(|v| app.arteries().get(v)) {
        title.push(Span::styled(format!("· {} ", a.name), t.dim()));
    }
    let b = pane(t, Line::from(title)).border_style(t.border_focus());
    let inner = b.inner(area);
    b.render(area, buf);
    let Some(layout) = &app.topology().layout else {
        Paragraph::new("This network has no schematic layout.")
            .style(t.dim())
            .wrap(Wrap { trim: true })
            .render(inner, buf);
        return;
    };
    let (values, range) = app.network_values();
    let ids = app.artery_ids();
    let sobol = matches!(app.views().color, NetColor::Sobol(_));
    let unit = if sobol { String::new() } else { unit_suffix(q) };
    let format = move |x: f64| {
        if sobol {
            format!("{x:.1}")
        } else {
            q.format(x)
        }
    };
    NetworkMap {
        layout,
        ids: &ids,
        values: &values,
        range,
        selected: sel,
        legend: format!("{} {}{unit}", q.label(), app.color_label()),
        format: &format,
        theme: t,
    }
    .render(inner, buf);
}
