//! The workbench's options before any command (`pulsescope --color never`, `pulsescope
//! --no-mouse`), as the README presents them (issue 23): `pulsescope` alone opens the
//! workbench, so it takes what `pulsescope tui` takes; with a command they are refused.

use clap::Parser;
use pulsescope::cli::tui_cmd::ColorArg;
use pulsescope::cli::Cli;
use pulsescope::tui::theme::ColorChoice;
use pulsescope::tui::Options;

fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
    Cli::try_parse_from(std::iter::once("pulsescope").chain(args.iter().copied()))
}

#[test]
fn the_workbench_options_are_accepted_without_a_command() {
    let cli = parse(&["--color", "never", "--no-mouse"]).expect("accepted at top level");
    assert!(cli.command.is_none());
    assert_eq!(cli.workbench.color, ColorArg::Never);
    assert!(cli.workbench.no_mouse);
    // What the workbench is opened with.
    let o = Options::from(&cli.workbench);
    assert_eq!(o.color, ColorChoice::Never);
    assert!(!o.mouse);

    let cli = parse(&["--no-mouse"]).expect("--no-mouse alone");
    assert!(cli.workbench.no_mouse);
    assert_eq!(cli.workbench.color, ColorArg::Auto);

    let cli = parse(&["--color", "16", "--studies", "s2"]).expect("with --studies");
    assert_eq!(Options::from(&cli.workbench).color, ColorChoice::Ansi16);
    assert_eq!(cli.workbench.studies, std::path::PathBuf::from("s2"));
}

#[test]
fn no_options_open_the_default_workbench() {
    let cli = parse(&[]).expect("no arguments");
    assert!(cli.command.is_none());
    let o = Options::from(&cli.workbench);
    let d = Options::default();
    assert_eq!(
        (o.studies, o.color, o.mouse, o.watch, o.threads, o.level, o.network),
        (d.studies, d.color, d.mouse, d.watch, d.threads, d.level, d.network)
    );
}

#[test]
fn the_tui_command_still_takes_them() {
    let cli = parse(&["tui", "--color", "never", "--no-mouse"]).expect("tui takes them");
    let Some(pulsescope::cli::Command::Tui(a)) = cli.command else {
        panic!("not the tui command");
    };
    assert_eq!(a.color, ColorArg::Never);
    assert!(a.no_mouse);
}

#[test]
fn with_another_command_they_are_refused_by_name() {
    let e = parse(&["--color", "never", "run"]).expect_err("refused with a command");
    let msg = e.to_string();
    assert!(msg.contains("--color"), "{msg}");
    let e = parse(&["--no-mouse", "report", "x"]).expect_err("refused with a command");
    assert!(e.to_string().contains("--no-mouse"), "{e}");
}

#[test]
fn the_top_level_help_lists_them() {
    let help = parse(&["--help"]).expect_err("help").to_string();
    for needle in ["--color", "--no-mouse", "Workbench"] {
        assert!(help.contains(needle), "`{needle}` not in\n{help}");
    }
}
