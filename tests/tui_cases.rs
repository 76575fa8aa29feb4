//! `pulsescope tui --case NAME|FILE ...`: the cases open as tabs in the order given, each
//! with its study directory `<studies>/<case name>`; keys 1-9 pick them; bad input is refused
//! before the terminal is taken, naming the option and the value.

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent};
use pulsescope::study::scan::ScanParams;
use pulsescope::tui::open_cases::{resolve, MAX_CASES};
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{App, Effect, Event};
use std::path::{Path, PathBuf};
use std::process::Command;

const LIMBS10: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/cases/limbs10.toml");

fn specs(s: &[&str]) -> Vec<String> {
    s.iter().map(|x| x.to_string()).collect()
}

#[test]
fn given_cases_open_in_order_with_their_directories() {
    let root = Path::new("st");
    let cases = resolve(&specs(&[LIMBS10, "inflow"]), None, root).expect("both resolve");
    let names: Vec<&str> = cases.iter().map(|c| c.case.name.as_str()).collect();
    assert_eq!(names, ["limbs10", "inflow"]);
    assert_eq!(cases[0].dir, root.join("limbs10"));
    assert_eq!(cases[1].dir, root.join("inflow"));
    assert_eq!(cases[0].spec, LIMBS10);
    assert_eq!(cases[0].case.dim(), 10);
    // None given: the built-in three, as before.
    let default = resolve(&[], None, root).expect("built-in");
    let names: Vec<&str> = default.iter().map(|c| c.case.name.as_str()).collect();
    assert_eq!(names, pulsescope::study::case::BUILTIN);
    // On another network the directory is the study command's (`<case>-<network>`).
    let other = resolve(&specs(&["inflow"]), Some("network55-paper-beta"), root).expect("net");
    assert_eq!(other[0].dir, root.join("inflow-network55-paper-beta"));
}

#[test]
fn bad_cases_are_refused_naming_the_option_and_the_value() {
    let root = Path::new("st");
    let err = |s: &[&str]| {
        resolve(&specs(s), None, root)
            .expect_err("refused")
            .to_string()
    };
    let e = err(&["inflow", "nosuch"]);
    assert!(e.starts_with("--case nosuch: "), "{e}");
    assert!(e.contains("neither a built-in case"), "{e}");
    let e = err(&["inflow", "inflow"]);
    assert!(
        e.starts_with("--case inflow: the same case as --case inflow"),
        "{e}"
    );
    // The built-in case's own file is the same case (the same directory).
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/cases/inflow.toml");
    let e = err(&["inflow", file]);
    assert!(e.contains("the same case as --case inflow"), "{e}");
    let ten = vec!["inflow"; MAX_CASES + 1];
    let e = err(&ten);
    assert!(
        e.contains("given 10 times: the workbench opens at most 9 cases"),
        "{e}"
    );
    let dir = std::env::temp_dir().join(format!("pulsescope-tui-cases-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\n[grid]\nlevel = 0\n").expect("write");
    let bad_s = bad.display().to_string();
    let e = err(&[&bad_s]);
    assert!(e.starts_with(&format!("--case {bad_s}: ")), "{e}");
    assert!(e.contains("grid.max_level = 0 is not allowed"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The binary refuses before it takes the terminal (no terminal here: it would fail
/// otherwise with a terminal error), with exit code 2, at top level too.
#[test]
fn the_binary_refuses_a_bad_case_before_the_terminal() {
    for pre in [&["tui"][..], &[][..]] {
        let out = Command::new(env!("CARGO_BIN_EXE_pulsescope"))
            .args(pre)
            .args(["--studies", "/nonexistent-pulsescope", "--case", "nosuch"])
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{pre:?}: {err}");
        assert!(err.contains("--case nosuch: "), "{pre:?}: {err}");
    }
}

#[test]
fn keys_pick_the_given_cases() {
    let cases =
        resolve(&specs(&[LIMBS10, "proximal"]), None, &PathBuf::from("st")).expect("resolve");
    let sc = pulsescope::preset::resolve("network55").expect("preset");
    let mut app = App::for_cases(
        &sc.network,
        &cases,
        ScanParams::nominal(&sc),
        Theme::default(),
    );
    assert_eq!(app.case_names(), ["limbs10", "proximal"]);
    let fx = app.start();
    assert!(matches!(fx[0], Effect::RunStudy { case: 0, .. }), "{fx:?}");
    let key = |c| Event::Input(TermEvent::Key(KeyEvent::from(KeyCode::Char(c))));
    let fx = app.update(key('2'));
    assert!(
        fx.iter()
            .any(|f| matches!(f, Effect::RunStudy { case: 1, .. })),
        "{fx:?}"
    );
    assert_eq!(app.visible().name, "proximal");
    // Only two tabs: 3 picks nothing.
    assert!(app.update(key('3')).is_empty());
    assert_eq!(app.visible().name, "proximal");
    // Each tab knows its case's inputs (the help lists them).
    assert_eq!(app.cases()[0].input_info.len(), 10);
    assert_eq!(app.cases()[0].input_info[4].name, "R_rarm");
}
