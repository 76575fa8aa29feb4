//! The workbench's extra views on a buffer: the surrogate in scan mode, the path view, the
//! lower half of the Sobol' pane, the network view and its mouse selection (how fast they
//! draw is `cargo bench --bench tui`'s, not a test's).
//!
//! References: the surrogate's numbers are checked against `Surrogate::predict` of the same
//! fit (the workbench must show exactly what `pulsescope predict` computes), the path against
//! the network's parent chain, the correlation bars against their values.

#[path = "common/close.rs"]
mod close;
use close::assert_close;

use crossterm::event::{
    Event as TermEvent, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use pulsescope::study::scan::{Knob, ScanParam};
use pulsescope::tui::data::{Qoi, StudyMsg};
use pulsescope::tui::fixture;
use pulsescope::tui::scan_mode::ScanSource;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::widgets::sobol_lower::signed_bar;
use pulsescope::tui::{ui, App, Event};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

const INFLOW: [&str; 3] = ["T", "Qmean", "Qmax"];
const INFLOW_LEVELS: [usize; 5] = [1, 7, 31, 111, 351];

fn key(app: &mut App, code: KeyCode) {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        code,
        KeyModifiers::NONE,
    ))));
}

fn text(buf: &Buffer) -> String {
    let a = buf.area;
    (a.y..a.y + a.height)
        .map(|y| {
            let l: String = (a.x..a.x + a.width).map(|x| buf[(x, y)].symbol()).collect();
            l.trim_end().to_string()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn render(app: &App, w: u16, h: u16) -> Buffer {
    let mut buf = Buffer::empty(Rect::new(0, 0, w, h));
    ui::render(app, buf.area, &mut buf);
    buf
}

/// The inflow study with levels 1-3 complete and the synthetic surrogate of level 3.
fn with_surrogate() -> App {
    with_surrogate_at(Theme::default())
}

fn with_surrogate_at(theme: Theme) -> App {
    let mut app = fixture::app(theme);
    app.start();
    app.update(Event::Input(TermEvent::Resize(120, 40)));
    let id = fixture::load_study(&mut app, 0, &INFLOW, &INFLOW_LEVELS, 31, &[]);
    app.update(Event::Study(
        id,
        StudyMsg::Surrogate(fixture::surrogate("inflow", 3)),
    ));
    for _ in 0..24 {
        key(&mut app, KeyCode::Down);
    }
    app
}

fn radial(app: &App) -> usize {
    app.arteries()
        .iter()
        .position(|a| a.name == "R. Radial")
        .expect("network55 has the right radial artery")
}

/// The surrogate's answer is on screen in the frame right after the key (issue 10; how fast
/// is `cargo bench --bench tui`'s `scan_nudge_with_surrogate` and its frames, not a test
/// here). The figures shown are `Surrogate::predict`'s of the same fit, labelled as the
/// surrogate's, then the run's with the difference.
#[test]
fn the_surrogate_answers_a_nudge_at_once_then_the_run_and_the_difference() {
    let mut app = with_surrogate();
    let v = radial(&app);
    key(&mut app, KeyCode::Char('s'));
    for i in 0..9 {
        // Up and down by one step (nine steps up would leave T's range).
        key(&mut app, KeyCode::Char(if i % 2 == 0 { '+' } else { '-' }));
        let buf = render(&app, 120, 40);
        assert!(
            text(&buf).contains("surrogate L3 of inflow"),
            "{}",
            text(&buf)
        );
    }
    // Exactly what `pulsescope predict` computes at these inputs.
    let fit = app
        .visible()
        .surrogate
        .clone()
        .expect("the surrogate arrived");
    let given = fit
        .0
        .scan_inputs(&app.scan().params)
        .expect("inside the ranges");
    let want = fit.0.predict(&given).expect("a prediction");
    let pp = want
        .value(&fit.0.quantities, v, pulsescope::study::Qoi::Pp)
        .expect("PP kept");
    let (got, src) = app
        .scan_value(v, pulsescope::study::Qoi::Pp)
        .expect("a value");
    assert_eq!(src, ScanSource::Surrogate(3));
    assert_close(got, pp, 1e-12, 0.0);
    assert!(app.figure_source().starts_with("surrogate L3"));
    let screen = text(&render(&app, 120, 40));
    assert!(screen.contains("· PP mmHg · surrogate L3"), "{screen}");
    assert!(screen.contains(&format!(
        "surrogate {:>6}",
        pulsescope::study::Qoi::Pp.format(pp)
    )));
    // The run arrives: the tree shows it, the pane the difference run − surrogate.
    let n = app.arteries().len();
    let g = app.scan().generation;
    let run = fixture::scan_result(n, app.scan().params, 1.1);
    let run_pp = run.value(v, pulsescope::study::Qoi::Pp).expect("PP");
    app.update(Event::Scan(g, Ok(Box::new(run))));
    assert_eq!(app.scan_source(), ScanSource::Run);
    assert_eq!(app.figure_source(), "run");
    let screen = text(&render(&app, 120, 40));
    let d = pulsescope::units::pa_to_mmhg(run_pp - pp);
    assert!(
        screen.contains(&format!("Δ {d:>+6.2}")),
        "Δ {d:+.2} missing:\n{screen}"
    );
    assert!(screen.contains("Δ = run − surrogate"), "{screen}");
}

/// Outside the study's range (T above 1.032 s) the surrogate is not shown, and the screen
/// gives the surrogate's own reason; the stiffness factor (no input of the inflow study)
/// likewise.
#[test]
fn outside_its_ranges_the_surrogate_is_not_shown_and_the_screen_says_why() {
    let mut app = with_surrogate();
    let v = radial(&app);
    key(&mut app, KeyCode::Char('s'));
    while app.scan().params.get(ScanParam::Period) <= 1.04 {
        key(&mut app, KeyCode::Char('+'));
    }
    let screen = text(&render(&app, 120, 40));
    assert!(
        screen.contains("surrogate not shown: input T = "),
        "{screen}"
    );
    assert!(screen.contains("outside the study's range"), "{screen}");
    assert_ne!(
        app.scan_value(v, pulsescope::study::Qoi::Pp).map(|x| x.1),
        Some(ScanSource::Surrogate(3))
    );
    key(&mut app, KeyCode::Char('0'));
    assert_eq!(app.scan_source(), ScanSource::Surrogate(3), "back inside");
    while app.scan().selected != Knob::Param(ScanParam::Stiffness) {
        key(&mut app, KeyCode::Right);
    }
    key(&mut app, KeyCode::Char('+'));
    let screen = text(&render(&app, 120, 40));
    assert!(screen.contains("the study has no input for it"), "{screen}");
    // Issue 23: two steps of 0.1 from 1 are 1.2 as written, not 1.2000000000000002.
    key(&mut app, KeyCode::Char('+'));
    let why = app.scan().surrogate.as_ref().map(|a| a.values.clone());
    let Some(Err(why)) = why else {
        panic!("no surrogate at a stiffness of 1.2: {why:?}");
    };
    assert!(why.contains("stiff = 1.2 differs"), "{why}");
    assert!(text(&render(&app, 120, 40)).contains("×1.2 aorta"));
}

#[test]
fn before_the_first_level_the_scan_pane_says_when_the_surrogate_comes() {
    let mut app = fixture::app(Theme::default());
    app.start();
    fixture::load_study(&mut app, 0, &INFLOW, &INFLOW_LEVELS, 0, &[]);
    key(&mut app, KeyCode::Char('s'));
    key(&mut app, KeyCode::Char('+'));
    let screen = text(&render(&app, 120, 40));
    assert!(
        screen.contains("surrogate: after the first complete level of inflow (0/1 runs)"),
        "{screen}"
    );
    assert_eq!(app.scan_source(), ScanSource::Nominal);
}

/// The path view: the root (no parent) first, each artery's parent before it, distances
/// increasing; `v` toggles it and the waveforms come back.
#[test]
fn the_path_view_runs_from_the_root_along_the_parents() {
    let mut app = with_surrogate();
    let v = radial(&app);
    let pts = app.path_points(v);
    assert!(
        pts.len() >= 3,
        "the radial artery is a few generations down"
    );
    assert_eq!(
        app.topology().parent[pts[0].artery],
        None,
        "starts at the root"
    );
    for w in pts.windows(2) {
        assert_eq!(app.topology().parent[w[1].artery], Some(w[0].artery));
        assert!(w[1].distance_m > w[0].distance_m);
    }
    assert_eq!(pts.last().map(|p| p.artery), Some(v));
    // Level 3's statistics along it.
    let l = app.visible().levels.last().expect("level 3");
    for p in &pts {
        assert_eq!(p.mean, Some(l.arteries[p.artery].mean[Qoi::Pp]));
    }
    key(&mut app, KeyCode::Char('v'));
    let screen = text(&render(&app, 120, 40));
    assert!(
        screen.contains("PP along the path · Ascending Aorta → R. Radial"),
        "{screen}"
    );
    assert!(
        screen.contains("path distance cm") && screen.contains("━ ±std"),
        "{screen}"
    );
    key(&mut app, KeyCode::Char('a'));
    assert!(text(&render(&app, 120, 40)).contains("AD along the path"));
    key(&mut app, KeyCode::Char('v'));
    assert!(text(&render(&app, 120, 40)).contains("p mmHg · Q ml/s · A cm²"));
}

/// The path view of the ascending aorta (a path of one artery) and of the radial artery at
/// 80×24 (issue 23: single dots on an invented 2-3 cm axis, a cut title): the axis runs from
/// the root (0) to the end of the artery, the lone artery over its own length (network55's
/// ascending aorta, `Topology::length_m`, from the preset), and the titles are whole.
#[test]
fn the_path_view_has_real_positions_and_a_whole_title() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    fixture::load_study(&mut app, 0, &INFLOW, &INFLOW_LEVELS, 31, &[]);
    assert_eq!(app.selected_artery(), Some(0));
    key(&mut app, KeyCode::Char('v'));
    let net = pulsescope::preset::resolve("network55").expect("network55");
    let len_cm = 100.0 * net.network.vessels[0].length_m;
    assert_close(100.0 * app.topology().length_m[0], len_cm, 1e-12, 0.0);
    let screen = text(&render(&app, 80, 24));
    assert!(
        screen.contains(&format!("PP along Ascending Aorta · {len_cm:.1} cm ─")),
        "{screen}"
    );
    let axis = screen
        .lines()
        .find(|l| l.contains("path distance cm") || l.contains(" 0.00 "))
        .expect("the x axis labels");
    let end = pulsescope::tui::widgets::waveform::short(len_cm);
    assert!(
        screen
            .lines()
            .any(|l| l.contains(" 0.00 ") && l.contains(&end)),
        "the axis runs 0 … {end} cm: {axis}\n{screen}"
    );
    // The value is drawn across the artery (a line, not a dot): a row of the plot holds
    // many marks.
    let marks = |l: &str| {
        l.chars()
            .filter(|c| ('\u{2801}'..='\u{28ff}').contains(c))
            .count()
    };
    assert!(screen.lines().any(|l| marks(l) >= 20), "{screen}");
    // The radial artery at 80×24: the title is shortened, not cut.
    let v = radial(&app);
    while app.selected_artery() != Some(v) {
        key(&mut app, KeyCode::Down);
    }
    let screen = text(&render(&app, 80, 24));
    let title = screen.lines().nth(1).unwrap_or_default();
    assert!(
        title.contains("PP along the path · to R. Radial · 5 arteries ─")
            || title.contains("PP · root → R. Radial · 5 arteries ─"),
        "{title}"
    );
    // Its axis starts at the root.
    assert!(screen.contains(" 0.00 "), "{screen}");
}

/// The lower half of the Sobol' pane: the signed correlations (the fixture's +0.80, -0.25,
/// +0.47 at the radial artery) and E[PP | T] (T has the largest first-order index there).
#[test]
fn the_sobol_pane_shows_correlations_and_the_conditional_mean() {
    let app = with_surrogate();
    let v = radial(&app);
    let corr = &app.visible().levels.last().expect("level").arteries[v].corr[Qoi::Pp];
    let screen = text(&render(&app, 120, 40));
    for r in corr {
        assert!(
            screen.contains(&format!("{r:>+5.2}")),
            "{r:+.2} missing:\n{screen}"
        );
    }
    assert!(screen.contains("E[PP | T] mmHg · surrogate L3"), "{screen}");
    assert_eq!(signed_bar(-0.25, 6), ("    ▐█".to_string(), String::new()));
    assert_eq!(signed_bar(0.5, 6).1, "███   ");
    assert_eq!(signed_bar(1.0, 6).1, "██████");
    // E[PP | T] is the surrogate's conditional mean: increasing in T for this fixture
    // (0.12 xi_1 dominates), from below the mean to above it.
    let fit = app.visible().surrogate.clone().expect("fit");
    let e = fit
        .0
        .conditional_mean(pulsescope::study::Qoi::Pp, v, 0, &[-1.0, 0.0, 1.0])
        .expect("PP kept");
    assert!(e[0] < e[1] && e[1] < e[2], "{e:?}");
}

/// The network view: `n` switches the left pane, a click on an artery selects it (its group
/// unfolded), `c` cycles the colour statistic.
#[test]
fn the_network_view_colours_selects_and_cycles() {
    let mut app = with_surrogate();
    key(&mut app, KeyCode::Char('n'));
    let screen = text(&render(&app, 120, 40));
    assert!(screen.contains("Network · PP mean · R. Radial"), "{screen}");
    assert!(screen.contains("PP mean mmHg"), "the legend: {screen}");
    // Click the middle of the right femoral artery's polyline.
    let v = app
        .arteries()
        .iter()
        .position(|a| a.name.contains("R. Femoral"))
        .expect("a right femoral artery");
    let layout = app
        .topology()
        .layout
        .clone()
        .expect("network55 has a layout");
    let seg = layout.segment(app.arteries()[v].id).expect("its polyline");
    // The middle of its first piece (its ends are junctions shared with other arteries).
    let (x, y) = (0.5 * (seg[0].0 + seg[1].0), 0.5 * (seg[0].1 + seg[1].1));
    let areas = pulsescope::tui::layout::layout(Rect::new(0, 0, 120, 40)).expect("big enough");
    let plot = pulsescope::tui::layout::map_plot_area(areas.tree_rows);
    let (bx, by) = pulsescope::tui::layout::map_bounds(&layout);
    let col = plot.x + ((x - bx[0]) / (bx[1] - bx[0]) * plot.width as f64) as u16;
    let row = plot.y + ((by[1] - y) / (by[1] - by[0]) * plot.height as f64) as u16;
    // Every group folded (the click must unfold the artery's group).
    key(&mut app, KeyCode::Home);
    for _ in 0..app.groups().len() {
        key(&mut app, KeyCode::Char('h'));
        key(&mut app, KeyCode::Down);
    }
    assert!(app.folded().iter().all(|&f| f));
    app.update(Event::Input(TermEvent::Mouse(MouseEvent {
        kind: MouseEventKind::Down(MouseButton::Left),
        column: col,
        row,
        modifiers: KeyModifiers::NONE,
    })));
    assert_eq!(app.selected_artery(), Some(v), "clicked at ({col}, {row})");
    // The wheel over the map moves the tree's cursor, as over the tree.
    let before = app.cursor();
    app.update(Event::Input(TermEvent::Mouse(MouseEvent {
        kind: MouseEventKind::ScrollDown,
        column: col,
        row,
        modifiers: KeyModifiers::NONE,
    })));
    assert_eq!(app.cursor(), before + 3);
    let mut labels = Vec::new();
    for _ in 0..5 {
        key(&mut app, KeyCode::Char('c'));
        labels.push(app.color_label());
    }
    assert_eq!(labels, ["std", "S1 T", "S1 Qmean", "S1 Qmax", "mean"]);
    key(&mut app, KeyCode::Char('c'));
    key(&mut app, KeyCode::Char('c'));
    let (vals, range) = app.network_values();
    assert_eq!(range, Some((0.0, 1.0)), "indices on their own scale");
    let l = app.visible().levels.last().expect("level");
    assert_eq!(vals[v], Some(l.arteries[v].sobol[Qoi::Pp].first[0]));
    key(&mut app, KeyCode::Char('n'));
    assert!(text(&render(&app, 120, 40)).contains("Arteries · PP"));
}

/// Every new view through the theme: without colour no cell has a colour, at 16 colours
/// only the 16 ANSI colours appear.
#[test]
fn the_new_views_use_the_theme_at_every_depth() {
    use pulsescope::tui::theme::Depth;
    use ratatui::style::Color;
    for depth in [Depth::None, Depth::Ansi16] {
        let mut app = with_surrogate_at(Theme::at(depth));
        let mut screens = Vec::new();
        key(&mut app, KeyCode::Char('n'));
        key(&mut app, KeyCode::Char('v'));
        screens.push(render(&app, 120, 40));
        key(&mut app, KeyCode::Char('s'));
        key(&mut app, KeyCode::Char('+'));
        screens.push(render(&app, 120, 40));
        for buf in &screens {
            for c in &buf.content {
                for col in [c.fg, c.bg] {
                    match depth {
                        Depth::None => assert_eq!(col, Color::Reset, "{:?}", c),
                        _ => assert!(
                            !matches!(col, Color::Rgb(..) | Color::Indexed(_)),
                            "{col:?} at 16 colours"
                        ),
                    }
                }
            }
        }
    }
}

/// Every view draws with the 2561-run proximal-distal study loaded, each showing what makes
/// it that view (issue 11's frame budget of 16 ms at 120×40 is measured by
/// `cargo bench --bench tui`, on a quiet machine, not asserted here).
#[test]
fn every_view_draws_with_a_large_study() {
    let mut app = fixture::app(Theme::default());
    app.start();
    key(&mut app, KeyCode::Char('3'));
    let id = fixture::load_study(
        &mut app,
        2,
        &["T", "Qmean", "Qmax", "xi1", "xi2", "xi3"],
        &[1, 13, 97, 545, 2561],
        2561,
        &[],
    );
    app.update(Event::Study(
        id,
        StudyMsg::Surrogate(fixture::surrogate("proximal-distal", 3)),
    ));
    for (keys, shows) in [
        ("", "Sobol' PP · level 5"),
        ("v", "PP along Ascending Aorta"),
        ("vn", "Network · PP mean"),
        ("ccc", "Network · PP S1 Qmean"),
        ("nvs+", "surrogate L3 of proximal-distal"),
        ("nv", "Network · PP S1 Qmean"),
    ] {
        for c in keys.chars() {
            key(&mut app, KeyCode::Char(c));
        }
        let screen = text(&render(&app, 120, 40));
        assert!(
            screen.contains(shows),
            "{keys:?}: no {shows:?} in\n{screen}"
        );
    }
}
