//! Widgets rendered into buffers and compared with the expected lines.

use pulsescope::tui::data::Sobol;
use pulsescope::tui::export::to_svg;
use pulsescope::tui::fixture;
use pulsescope::tui::layout::scroll_offset;
use pulsescope::tui::theme::{Pen, Theme};
use pulsescope::tui::widgets::artery_tree::{ArteryTree, TreeLine};
use pulsescope::tui::widgets::sobol::{bar_cells, SobolChart};
use pulsescope::tui::widgets::status::format_duration;
use pulsescope::tui::widgets::waveform::{ends, Curve, Waveform};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::widgets::Widget;
use std::time::Duration;

fn lines(buf: &Buffer) -> Vec<String> {
    let a = buf.area;
    (0..a.height)
        .map(|y| {
            (0..a.width)
                .map(|x| buf[(x, y)].symbol())
                .collect::<String>()
        })
        .collect()
}

#[test]
fn sobol_bars_in_eighths() {
    // 0.5 of 4 cells = 16 eighths (two full cells); total 0.75 = 24 eighths.
    assert_eq!(
        bar_cells(0.5, 0.75, 4),
        vec![(8, 8), (8, 8), (0, 8), (0, 0)]
    );
    // 0.3 of 2 cells = 4.8 -> 5 eighths.
    assert_eq!(bar_cells(0.3, 0.3, 2), vec![(5, 5), (0, 0)]);
    // Out-of-range indices (PCE noise) are clamped, NaN is empty.
    assert_eq!(bar_cells(-0.1, 1.2, 2), vec![(0, 8), (0, 8)]);
    assert_eq!(bar_cells(f64::NAN, f64::NAN, 1), vec![(0, 0)]);
}

#[test]
fn sobol_chart_lines() {
    let inputs: Vec<String> = ["T", "Qmean", "Qmax"].map(String::from).to_vec();
    let s = Sobol {
        first: vec![0.5, 0.0, 0.25],
        second: vec![((0, 2), 0.03), ((0, 1), 0.01), ((1, 2), 0.0)],
        total: vec![0.75, 0.0, 0.25],
    };
    let prev = Sobol {
        first: vec![0.45, 0.0, 0.25],
        ..s.clone()
    };
    let mut buf = Buffer::empty(Rect::new(0, 0, 32, 4));
    SobolChart {
        inputs: &inputs,
        sobol: &s,
        previous: Some(&prev),
        converged: None,
        theme: Theme::plain(),
    }
    .render(buf.area, &mut buf);
    // 32 - 7 (names) - 17 (numbers) = 8 bar cells.
    let expected = Buffer::with_lines([
        "T      ████░░   0.50 0.75 +0.05 ",
        "Qmean           0.00 0.00 +0.00 ",
        "Qmax   ██       0.25 0.25 +0.00 ",
        "S_ij Σ0.04 T×Qmax 0.03          ",
    ]);
    assert_eq!(lines(&buf), lines(&expected));
    // Without a previous level the change is `–`; an unconverged index is marked `~`
    // (issue 19: T's first-order index and Qmax's total here).
    let mut buf = Buffer::empty(Rect::new(0, 0, 32, 3));
    SobolChart {
        inputs: &inputs,
        sobol: &s,
        previous: None,
        converged: Some((&[false, true, true], &[true, true, false])),
        theme: Theme::plain(),
    }
    .render(buf.area, &mut buf);
    let expected = Buffer::with_lines([
        "T      ████░░  ~0.50 0.75     – ",
        "Qmean           0.00 0.00     – ",
        "Qmax   ██       0.25~0.25     – ",
    ]);
    assert_eq!(lines(&buf), lines(&expected));
}

#[test]
fn waveform_draws_label_range_and_band() {
    let data: Vec<f64> = (0..20).map(|i| 80.0 + i as f64).collect();
    let lo: Vec<f64> = data.iter().map(|v| v - 2.0).collect();
    let hi: Vec<f64> = data.iter().map(|v| v + 2.0).collect();
    let mut buf = Buffer::empty(Rect::new(0, 0, 20, 3));
    Waveform {
        label: "p",
        curves: vec![Curve {
            data,
            color: Color::White,
            pen: Pen::Line,
        }],
        band: Some((lo, hi)),
        label_w: 0,
        theme: Theme::default(),
    }
    .render(buf.area, &mut buf);
    let l = lines(&buf);
    // Range: 78..101 padded by 5 % of 23 = 1.15: 76.85 to 102.15, a range of 25: whole
    // numbers tell the ends apart (printed 77 and 102).
    let head = |s: &str| s.chars().take(6).collect::<String>();
    assert_eq!(head(&l[0]), "  102┊");
    assert_eq!(head(&l[1]), "p    ┊");
    assert_eq!(head(&l[2]), "   77┊");
    // A rising line: braille in the bottom-left and top-right corners of the plot.
    let plot = |x: u16, y: u16| buf[(6 + x, y)].symbol().to_string();
    assert_ne!(plot(0, 2), " ");
    assert_ne!(plot(13, 0), " ");
    // The band colours the cells around the line (background), not the corners away from it.
    let band = Theme::default()
        .band()
        .expect("colour theme has a band colour");
    assert_eq!(buf[(6, 2)].bg, band);
    assert_ne!(buf[(6, 0)].bg, band);
}

#[test]
fn axis_ends_have_the_decimals_their_range_needs() {
    // Issue 23: an area axis 0.0596..0.0704 cm² read `0.06 / 0.07`; the range (0.011) needs
    // the third decimal.
    assert_eq!(ends(0.0596, 0.0704), ("0.060".into(), "0.070".into()));
    // Wide ranges keep the compact forms: pressure 41..120 mmHg, flow -8.69..41.1 ml/s.
    assert_eq!(ends(41.1, 120.4), ("41".into(), "120".into()));
    assert_eq!(ends(-8.69, 41.1), ("-8.7".into(), "41.1".into()));
    assert_eq!(ends(1.24, 1.42), ("1.24".into(), "1.42".into()));
    // A narrow range of a small artery: 0.01234..0.01266 (range 0.0003: five decimals).
    assert_eq!(ends(0.01234, 0.01266), ("0.01234".into(), "0.01266".into()));
}

#[test]
fn without_colour_each_curve_has_its_own_glyph_or_attribute() {
    let t = Theme::plain();
    let rising: Vec<f64> = (0..40).map(|i| i as f64).collect();
    let falling: Vec<f64> = (0..40).map(|i| 39.0 - i as f64).collect();
    let mut buf = Buffer::empty(Rect::new(0, 0, 46, 8));
    let curve = |data: Vec<f64>, tone| Curve {
        data,
        color: t.curve(tone),
        pen: t.pen(tone),
    };
    Waveform {
        label: "p",
        curves: vec![curve(rising, Theme::NOMINAL), curve(falling, Theme::MEAN)],
        band: None,
        label_w: 0,
        theme: t,
    }
    .render(buf.area, &mut buf);
    let cells: Vec<&ratatui::buffer::Cell> = buf.content().iter().collect();
    let dots = cells.iter().filter(|c| c.symbol() == "•").count();
    let bold_braille = cells
        .iter()
        .filter(|c| {
            c.symbol()
                .chars()
                .all(|ch| ('\u{2801}'..='\u{28ff}').contains(&ch))
                && c.modifier.contains(ratatui::style::Modifier::BOLD)
        })
        .count();
    // The nominal run one `•` a column (40 columns, less the few the mean crosses), the mean
    // a bold braille line.
    assert!((30..=40).contains(&dots), "{dots} dots");
    assert!(bold_braille >= 40, "{bold_braille} bold braille cells");
    // The four pens differ, and with colour every curve is a line.
    let pens: std::collections::HashSet<Pen> =
        [Theme::NOMINAL, Theme::MEAN, Theme::SCAN, Theme::PREVIOUS]
            .into_iter()
            .map(|c| t.pen(c))
            .collect();
    assert_eq!(pens.len(), 4);
    assert_eq!(Theme::default().pen(Theme::NOMINAL), Pen::Line);
}

#[test]
fn waveform_without_data_says_so() {
    let mut buf = Buffer::empty(Rect::new(0, 0, 24, 2));
    Waveform {
        label: "Q",
        curves: vec![],
        band: None,
        label_w: 0,
        theme: Theme::plain(),
    }
    .render(buf.area, &mut buf);
    assert_eq!(lines(&buf)[0], "Q     no data yet       ");
}

#[test]
fn tree_rows_with_figures_and_selection() {
    let artery = |id, name, fig: &str| TreeLine::Artery {
        id,
        name,
        figure: Some((fig.to_string(), 0.5)),
    };
    let rows = [
        TreeLine::Group {
            name: "aorta",
            folded: false,
            count: 10,
        },
        artery(1, "Ascending Aorta", "33.4"),
        artery(2, "Aortic Arch I", "34.0"),
        artery(14, "Aortic Arch II", "40.7"),
    ];
    let mut buf = Buffer::empty(Rect::new(0, 0, 36, 4));
    ArteryTree {
        rows: &rows,
        cursor: 1,
        theme: Theme::plain(),
    }
    .render(buf.area, &mut buf);
    let expected = Buffer::with_lines([
        "▾ aorta                           10",
        "   1 Ascending Aorta            33.4",
        "   2 Aortic Arch I              34.0",
        "  14 Aortic Arch II             40.7",
    ]);
    assert_eq!(lines(&buf), lines(&expected));
    // The cursor row (1) is reversed in the plain theme.
    assert!(buf[(0, 1)]
        .modifier
        .contains(ratatui::style::Modifier::REVERSED));
    // A figure with its std, right-aligned; a name cut with an ellipsis where it must be.
    let rows = [artery(1, "Ascending Aorta", "33.4±4.0")];
    let mut buf = Buffer::empty(Rect::new(0, 0, 36, 1));
    ArteryTree {
        rows: &rows,
        cursor: 0,
        theme: Theme::plain(),
    }
    .render(buf.area, &mut buf);
    assert_eq!(lines(&buf)[0], "   1 Ascending Aorta        33.4±4.0");
}

/// The tree of the fixture's workbench, drawn by the whole screen: the figures are the
/// nominal run's, then the level's mean ± std.
#[test]
fn the_tree_region_shows_the_nominal_then_the_level_figures() {
    let mut app = fixture::app(Theme::plain());
    let row = |app: &pulsescope::tui::App| {
        let mut buf = Buffer::empty(Rect::new(0, 0, 100, 30));
        pulsescope::tui::ui::render(app, buf.area, &mut buf);
        lines(&buf)[3].chars().skip(1).take(38).collect::<String>()
    };
    assert!(row(&app).ends_with("33.4"), "{}", row(&app));
    fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1], 1, &[]);
    assert!(row(&app).ends_with("33.4±4.0"), "{}", row(&app));
}

#[test]
fn tree_scrolls_to_keep_the_cursor_visible() {
    assert_eq!(scroll_offset(10, 9, 20), 0);
    assert_eq!(scroll_offset(62, 0, 20), 0);
    assert_eq!(scroll_offset(62, 30, 20), 20);
    assert_eq!(scroll_offset(62, 61, 20), 42);
}

#[test]
fn status_bar_line() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1, 7, 31], 9, &[4]);
    let mut buf = Buffer::empty(Rect::new(0, 0, 80, 24));
    pulsescope::tui::ui::render(&app, buf.area, &mut buf);
    // The keys that fit, most important at the right end ("⏎ fold" does not fit).
    assert_eq!(
        lines(&buf)[23],
        " inflow L3/3 · 8/31 runs · ✗ 1 failed · ▶ running        Tab case ? help q quit "
    );
    assert_eq!(format_duration(Duration::from_secs(75)), "1:15");
    assert_eq!(format_duration(Duration::from_secs(3725)), "1:02:05");
}

#[test]
fn svg_export_draws_blocks_as_rects_and_escapes_text() {
    let mut buf = Buffer::empty(Rect::new(0, 0, 4, 1));
    buf.set_string(0, 0, "<█▌", Style::default().fg(Color::Rgb(255, 0, 0)));
    buf[(3, 0)].set_symbol("⣿").set_bg(Color::Rgb(0, 0, 255));
    let svg = to_svg(&buf);
    assert!(svg.starts_with("<svg"));
    assert!(svg.contains(">&lt;</text>"));
    // Full block: one rect of the full cell in the foreground colour; half block: half width.
    assert!(svg.contains(r##"<rect x="9.00" y="0.00" width="9.00" height="19.00" fill="#ff0000""##));
    assert!(
        svg.contains(r##"<rect x="18.00" y="0.00" width="4.50" height="19.00" fill="#ff0000""##)
    );
    // Braille ⣿: eight dots, on a blue cell.
    assert_eq!(svg.matches("<circle").count(), 8);
    assert!(svg.contains(r##"fill="#0000ff"/>"##));
    assert!(!svg.contains("█"));
}

#[test]
fn a_dimensionless_input_axis_has_no_unit() {
    use pulsescope::tui::widgets::sobol_lower::{Conditional, SobolLower};
    // Issue 23: a KL mode's axis read `-1.73 1 … 1.73 1` (its unit is `1`).
    let inputs = vec!["xi1".to_string()];
    let lower = |unit: &str| {
        let mut buf = Buffer::empty(Rect::new(0, 0, 70, 6));
        SobolLower {
            inputs: &inputs,
            corr: &[0.5],
            conditional: Some(Conditional {
                title: "E[PP | xi1] mmHg".into(),
                x: vec![-1.73, 0.0, 1.73],
                y: vec![30.0, 31.0, 33.0],
                x_unit: unit.into(),
            }),
            theme: Theme::plain(),
        }
        .render(buf.area, &mut buf);
        lines(&buf).last().cloned().unwrap_or_default()
    };
    let axis = lower("1");
    assert!(axis.contains("-1.73") && axis.contains("1.73"), "{axis:?}");
    assert!(
        !axis.contains("-1.73 1") && !axis.trim_end().ends_with(" 1"),
        "{axis:?}"
    );
    // An input with a unit keeps it.
    assert!(
        lower("s").trim_end().ends_with("1.73 s"),
        "{:?}",
        lower("s")
    );
}
