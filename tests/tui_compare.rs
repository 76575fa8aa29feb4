//! `pulsescope tui --compare DIR` (issue 23): a second study's mean waveforms drawn faintly
//! behind the visible study's, named in the legend; a bad DIR refused before the workbench
//! opens.
//!
//! Reference: a synthetic store (no solver run) of a two-input case at level 3 whose runs'
//! waveforms are `W(a, k) * (1 + 0.2 xi1)`: the sparse grid's points are symmetric in xi1,
//! so the mean over the runs is `W(a, k)` exactly (to f32 rounding, 1e-6 relative).

#[path = "common/synthetic.rs"]
mod synthetic;

use clap::Parser;
use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::cli::{Cli, Command};
use pulsescope::tui::compare::{self, CompareError, Compared};
use pulsescope::tui::fixture;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{ui, App, Options};
use ratatui::backend::TestBackend;
use ratatui::style::Color;
use ratatui::Terminal;
use std::path::{Path, PathBuf};

const PHASES: usize = 16; // two_input_case's waveform_samples

/// The compared study's mean pressure [Pa] at artery index `a` and phase `k`.
fn w_p(a: usize, k: usize) -> f64 {
    let s = k as f64 / PHASES as f64;
    1.0e4 + 20.0 * a as f64 + 4000.0 * (std::f64::consts::PI * s).sin().powi(2)
}
fn w_q(a: usize, k: usize) -> f64 {
    1e-5 * (1.0 + 0.01 * a as f64) * (2.0 * std::f64::consts::PI * k as f64 / 16.0).cos()
}
fn w_a(a: usize, _k: usize) -> f64 {
    3e-4 / (1.0 + 0.1 * a as f64)
}

fn fresh(tag: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("tui_compare")
        .join(tag);
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).expect("temp dir");
    root
}

/// A store at `dir` with the points of levels `1..=levels` of the two-input case, each with
/// waveforms `W(a, k) * (1 + 0.2 xi1)`; returns the number of runs written.
fn store_with_waves(dir: &Path, levels: usize) -> usize {
    let text = synthetic::two_input_case("sidecase", 3, 3, r#""pp""#);
    let arteries = network55().vessels.len();
    let waves = |xi: &[f64]| {
        let f = 1.0 + 0.2 * xi[0];
        let wave = |w: fn(usize, usize) -> f64| -> Vec<f32> {
            (0..arteries)
                .flat_map(|a| (0..PHASES).map(move |j| (w(a, j) * f) as f32))
                .collect()
        };
        (wave(w_p), wave(w_q), wave(w_a))
    };
    let pp = |_: pulsescope::study::Qoi, _: usize, xi: &[f64]| 5000.0 * (1.0 + 0.2 * xi[0]);
    let study = synthetic::write_store_with_waves(dir, &text, levels, &pp, &waves);
    study.ctx.points_at(levels)
}

fn network55() -> pulsescope::network::Network {
    pulsescope::preset::resolve("network55")
        .expect("preset")
        .network
}

fn loaded(tag: &str) -> Compared {
    let dir = fresh(tag).join("before-stent");
    store_with_waves(&dir, 3);
    compare::load(&dir, &network55()).expect("the store loads for comparison")
}

#[test]
fn the_compared_mean_is_the_mean_over_the_stores_runs() {
    let dir = fresh("mean").join("before-stent");
    let runs = store_with_waves(&dir, 3);
    let c = compare::load(&dir, &network55()).expect("loads");
    assert_eq!(c.name, "before-stent");
    assert_eq!(c.runs, runs);
    assert!(
        runs > 5,
        "level 3 of two inputs has more than 5 points: {runs}"
    );
    assert_eq!(c.mean.len(), 55);
    for (a, m) in c.mean.iter().enumerate() {
        assert_eq!((m.p.len(), m.q.len(), m.a.len()), (PHASES, PHASES, PHASES));
        for k in 0..PHASES {
            let near = |got: f64, want: f64, what: &str| {
                assert!(
                    (got - want).abs() <= 1e-6 * want.abs() + 1e-12,
                    "{what} at artery {a}, phase {k}: {got} vs W = {want}"
                )
            };
            near(m.p[k], w_p(a, k), "p");
            near(m.q[k], w_q(a, k), "Q");
            near(m.a[k], w_a(a, k), "A");
        }
    }
    // A partial store (level 1: one run) compares too.
    let dir = fresh("partial").join("started");
    assert_eq!(store_with_waves(&dir, 1), 1);
    let c = compare::load(&dir, &network55()).expect("a partial store loads");
    assert_eq!(c.runs, 1);
}

fn screen(app: &App, w: u16, h: u16) -> (String, ratatui::buffer::Buffer) {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("a test terminal");
    t.draw(|f| ui::draw(f, app)).expect("drawing succeeds");
    let buf = t.backend().buffer().clone();
    let text = (0..h)
        .map(|y| {
            let line: String = (0..w).map(|x| buf[(x, y)].symbol()).collect();
            line.trim_end().to_string()
        })
        .collect::<Vec<_>>()
        .join("\n");
    (text, buf)
}

/// The inflow fixture study 31 runs in, the compared store behind it, R. Radial selected.
fn with_compared(theme: Theme, c: Compared) -> App {
    let mut app = fixture::app(theme);
    app.start();
    fixture::load_study(
        &mut app,
        0,
        &["T", "Qmean", "Qmax"],
        &[1, 7, 31, 111],
        31,
        &[],
    );
    app.set_compared(c);
    for _ in 0..24 {
        app.update(pulsescope::tui::Event::Input(TermEvent::Key(
            KeyEvent::new(KeyCode::Down, KeyModifiers::NONE),
        )));
    }
    app
}

#[test]
fn the_compared_curve_is_drawn_behind_and_named_without_colour() {
    let app = with_compared(Theme::plain(), loaded("plain"));
    assert_eq!(
        app.arteries()[app.selected_artery().unwrap()].name,
        "R. Radial"
    );
    let (s, _) = screen(&app, 100, 30);
    // The fixture's inflow case has T, Qmean, Qmax; the store's case T, Qmean.
    assert!(
        s.contains("∘∘ compared: before-stent (other inputs: curves only)"),
        "{s}"
    );
    // Its own glyph in each of the three plots (rows under the two legend rows; right of the
    // tree).
    let rings = |rows: std::ops::Range<usize>| {
        s.lines()
            .skip(rows.start)
            .take(rows.len())
            .map(|l| l.chars().skip(40).filter(|&c| c == '∘').count())
            .sum::<usize>()
    };
    for (name, rows) in [("p", 4..7), ("Q", 7..10), ("A", 10..15)] {
        assert!(rings(rows.clone()) >= 5, "{name} rows {rows:?}:\n{s}");
    }
    insta::assert_snapshot!("compared_100x30", s);
    // 80×24: the item goes to a second legend row, still named.
    let (s, _) = screen(&app, 80, 24);
    assert!(
        s.contains("∘∘ compared: before-stent (other inputs)"),
        "{s}"
    );
    insta::assert_snapshot!("compared_80x24", s);
}

#[test]
fn with_colour_the_compared_curve_has_its_dim_colour_and_same_inputs_say_nothing() {
    let c = loaded("colour");
    let app = with_compared(Theme::default(), c.clone());
    let (s, buf) = screen(&app, 100, 30);
    assert!(s.contains("compared: before-stent (other inputs"), "{s}");
    let dim = Theme::default().curve(Theme::COMPARED);
    assert_eq!(dim, Color::Rgb(95, 95, 135));
    let a = buf.area;
    let cells = (3..16)
        .flat_map(|y| (40..a.width).map(move |x| (x, y)))
        .filter(|&p| buf[p].fg == dim && buf[p].symbol() != " ")
        .count();
    assert!(cells >= 15, "{cells} cells in the compared colour:\n{s}");

    // The same inputs as the visible case (as its plan names them): no remark.
    let same = Compared {
        inputs: ["T", "Qmean", "Qmax"]
            .iter()
            .map(|n| {
                let mut i = c.inputs[0].clone();
                i.name = n.to_string();
                i
            })
            .collect(),
        ..c
    };
    let app = with_compared(Theme::default(), same);
    let (s, _) = screen(&app, 100, 30);
    assert!(s.contains("compared: before-stent"), "{s}");
    assert!(!s.contains("other inputs"), "{s}");
}

#[test]
fn a_bad_compared_directory_is_refused_by_name() {
    let root = fresh("bad");
    let net = network55();
    let missing = root.join("nowhere");
    let e = compare::load(&missing, &net).expect_err("missing");
    assert!(matches!(e, CompareError::Missing { .. }), "{e}");
    assert!(
        e.to_string().contains(&missing.display().to_string()),
        "{e}"
    );

    let empty = root.join("empty");
    std::fs::create_dir_all(&empty).expect("dir");
    let e = compare::load(&empty, &net).expect_err("not a store");
    assert!(matches!(e, CompareError::NotAStudy { .. }), "{e}");
    assert!(e.to_string().contains("manifest.json"), "{e}");

    // A file where a study directory was named: not a study, not "no such directory".
    let file = root.join("a-file.txt");
    std::fs::write(&file, "x").expect("file");
    let e = compare::load(&file, &net).expect_err("a file");
    assert!(matches!(e, CompareError::NotAStudy { .. }), "{e}");

    // Another artery count than the workbench's network.
    let b = root.join("b");
    store_with_waves(&b, 1);
    let mut small = net.clone();
    small.vessels.truncate(37);
    let e = compare::load(&b, &small).expect_err("other arteries");
    let msg = e.to_string();
    assert!(
        msg.contains("has 55 arteries") && msg.contains("has 37") && msg.contains("/b"),
        "{msg}"
    );
    // The same count, other arteries (two swapped).
    let mut swapped = net.clone();
    swapped.vessels.swap(1, 2);
    let e = compare::load(&b, &swapped).expect_err("other order");
    let (v1, v2) = (&net.vessels[1], &net.vessels[2]);
    let want = format!(
        "artery 1 is #{} {} of `network55` in its network, #{} {}",
        v1.id, v1.name, v2.id, v2.name
    );
    assert!(e.to_string().contains(&want), "{e}\nwanted: {want}");
    // Runs without waveforms (the synthetic store of tests/common keeps none).
    let text = synthetic::two_input_case("nowaves", 3, 3, r#""pp""#);
    let nw = root.join("nowaves");
    synthetic::write_store(&nw, &text, 1, &|_, _, _| 5000.0);
    let e = compare::load(&nw, &net).expect_err("no waveforms");
    assert!(
        matches!(e, CompareError::NoWaveforms { records: 1, .. }),
        "{e}"
    );

    // The command refuses before taking the terminal, with the message and exit code 2.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pulsescope"))
        .args(["tui", "--studies"])
        .arg(root.join("studies"))
        .arg("--compare")
        .arg(&empty)
        .output()
        .expect("pulsescope runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--compare") && err.contains("not a study directory"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn compare_is_an_option_of_the_workbench_with_studies_or_watch() {
    let parse = |args: &[&str]| {
        Cli::try_parse_from(std::iter::once("pulsescope").chain(args.iter().copied()))
    };
    let cli = parse(&["tui", "--studies", "s", "--compare", "old"]).expect("with --studies");
    let Some(Command::Tui(a)) = cli.command else {
        panic!("not the tui command");
    };
    assert_eq!(Options::from(&a).compare, Some(PathBuf::from("old")));
    let cli = parse(&["tui", "--watch", "w", "--compare", "old"]).expect("with --watch");
    let Some(Command::Tui(a)) = cli.command else {
        panic!("not the tui command");
    };
    let o = Options::from(&a);
    assert_eq!((o.watch, o.compare), (Some("w".into()), Some("old".into())));
    // Without a command, as the workbench's other options.
    let cli = parse(&["--compare", "old"]).expect("top level");
    assert_eq!(Options::from(&cli.workbench).compare, Some("old".into()));
    assert_eq!(Options::default().compare, None);
    // `report --compare` is still report's own.
    let cli = parse(&["report", "a", "--compare", "b"]).expect("report");
    assert!(matches!(cli.command, Some(Command::Report(_))));
}
