//! A ten-input case (presets/cases/limbs10.toml) in the workbench at 80 × 24: the Sobol' pane
//! folds the least important inputs into one `+N more` row, `?` lists the case's inputs with
//! their distributions, and scan mode nudges any input of the case. Synthetic level
//! statistics ([`fixture::level`]); no model runs.

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::study::scan::{Knob, ScanParams};
use pulsescope::tui::app::Mode;
use pulsescope::tui::fixture;
use pulsescope::tui::open_cases::resolve;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::ui;
use pulsescope::tui::{App, Effect, Event};
use ratatui::backend::TestBackend;
use ratatui::Terminal;
use std::path::Path;

const LIMBS10: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/cases/limbs10.toml");
/// limbs10's runs per level (Gauss-Patterson, 10 dimensions): 1, 21, 241.
const LEVELS: [usize; 3] = [1, 21, 241];

fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("a test terminal");
    t.draw(|f| ui::draw(f, app)).expect("drawing succeeds");
    let buf = t.backend().buffer().clone();
    (0..h)
        .map(|y| {
            let line: String = (0..w).map(|x| buf[(x, y)].symbol()).collect();
            line.trim_end().to_string()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn key(app: &mut App, code: KeyCode) -> Vec<Effect> {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        code,
        KeyModifiers::NONE,
    ))))
}

/// The workbench with limbs10 as its only tab, levels 1 and 2 of a synthetic study done.
fn limbs10() -> App {
    let cases = resolve(&[LIMBS10.to_string()], None, Path::new("st")).expect("limbs10");
    let sc = pulsescope::preset::resolve("network55").expect("preset");
    let params = ScanParams::nominal(&sc);
    let mut app = App::for_cases(&sc.network, &cases, params, Theme::plain());
    app.set_live(false);
    let n = app.arteries().len();
    app.set_nominal(Box::new(fixture::nominal(n, params)));
    app.update(Event::Input(TermEvent::Resize(80, 24)));
    let names: Vec<String> = cases[0].case.input_names();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    fixture::load_study(&mut app, 0, &names, &LEVELS, 21, &[]);
    app
}

#[test]
fn ten_inputs_are_legible_at_80x24() {
    let app = limbs10();
    let s = screen(&app, 80, 24);
    // The fixture's indices: T, Qmax, Qmean lead (first order 0.65, 0.22, 0.05 at the root,
    // total + 0.012), then 0.02 / i; the pane keeps the largest totals and folds the rest.
    let chart: Vec<&str> = s.lines().skip_while(|l| !l.contains("ΔS1")).collect();
    assert!(!chart.is_empty(), "no Sobol' pane:\n{s}");
    let row = |name: &str| chart.iter().position(|l| l.contains(&format!("│{name} ")));
    let (t, qmax, qmean) = (row("T"), row("Qmax"), row("Qmean"));
    assert!(t < qmax && qmax < qmean, "sorted by total index:\n{s}");
    assert!(row("mu").is_none(), "the least important is folded:\n{s}");
    assert!(s.contains("more: S1 sum"), "{s}");
    insta::assert_snapshot!("limbs10_80x24", s);
}

#[test]
fn help_lists_the_inputs_and_scrolls() {
    let mut app = limbs10();
    key(&mut app, KeyCode::Char('?'));
    let mut all = String::new();
    // Scroll through the whole box (it is taller than 24 rows), collecting what it shows.
    for _ in 0..60 {
        all.push_str(&screen(&app, 80, 24));
        key(&mut app, KeyCode::Down);
    }
    assert!(app.help_scroll() > 0, "the help scrolled");
    assert!(all.contains("Inputs of limbs10 (10):"), "{all}");
    // limbs10.toml: R_lleg lognormal mean 1 std 0.2; mu beta(2, 2) on [3, 5] mPa s;
    // T uniform 0.86 ± 20 % = [0.688, 1.032] s.
    assert!(all.contains("R_lleg"), "{all}");
    assert!(all.contains("lognormal mean 1, std 0.2"), "{all}");
    // The grid's range of a lognormal: exp(mu ± sigma z) at the outermost Gauss-Patterson
    // node (z = 4.2937; sigma^2 = ln 1.04, mu = -sigma^2 / 2), to 4 digits.
    assert!(all.contains("grid [0.419, 2.295]"), "{all}");
    assert!(all.contains("beta(2, 2) on [3, 5] mPa s"), "{all}");
    assert!(all.contains("uniform [0.688, 1.032] s"), "{all}");
    assert!(
        all.contains("r_total_factor group = \"left lower limb\""),
        "{all}"
    );
    // Another key closes it.
    key(&mut app, KeyCode::Char('x'));
    assert!(!screen(&app, 80, 24).contains("Inputs of limbs10"));
}

#[test]
fn scan_mode_nudges_any_input_of_the_case() {
    let mut app = limbs10();
    key(&mut app, KeyCode::Char('s'));
    assert_eq!(app.mode(), Mode::Scan);
    let knobs = app
        .scan()
        .knobs
        .clone()
        .expect("limbs10 has inputs to nudge");
    // Ten inputs less T, Qmean, Qmax (the scan's own parameters).
    assert_eq!(knobs.knobs.len(), 7);
    let lleg = knobs.find("R_lleg").expect("R_lleg");
    // T, Qmean, Qmax, stiffness, then beta_aorta, R_rarm, R_larm, R_lleg.
    while app.scan().selected != Knob::Input(lleg) {
        key(&mut app, KeyCode::Right);
    }
    let fx = key(&mut app, KeyCode::Char('+'));
    let [Effect::StartScan {
        inputs, knobs: k, ..
    }] = &fx[..]
    else {
        panic!("one scan: {fx:?}");
    };
    assert!(k.is_some());
    // lognormal std 0.2: a step of 0.05 (a quarter of it, 1-2-5), from the network's 1.
    assert_eq!(inputs[lleg], 1.05);
    assert_eq!(app.scan().inputs[lleg].to_string(), "1.05");
    let s = screen(&app, 80, 24);
    assert!(s.contains("▸ R_lleg"), "{s}");
    assert!(s.contains("×1.05"), "{s}");
    insta::assert_snapshot!("limbs10_scan_80x24", s);
    // 0 puts every input back.
    key(&mut app, KeyCode::Char('0'));
    assert_eq!(app.scan().inputs, knobs.nominal());
}
