//! The quantities of interest end to end: every [`Qoi`] through every front end's table (a
//! quantity without a unit, label, key decision or command-line name fails here), and the
//! systolic and diastolic pressures of a real study against the run's own stored waveform.

mod common;

use common::{run, text};
use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::analysis::qoi::{ArteryQuantities, PerQoi, Quantities, Unit};
use pulsescope::study::{store, Qoi};
use pulsescope::tui::data::unit_suffix;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{fixture, keys, ui, Event};
use pulsescope::units::pa_to_mmhg;
use ratatui::backend::TestBackend;
use ratatui::Terminal;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Each quantity's slot, name, labels and units: present, distinct where they name it, and
/// consistent with each other.
#[test]
fn every_quantity_has_its_names_units_and_labels() {
    assert_eq!(Qoi::COUNT, Qoi::ALL.len());
    let mut names = HashSet::new();
    let mut labels = HashSet::new();
    let mut columns = HashSet::new();
    for (i, q) in Qoi::ALL.into_iter().enumerate() {
        assert_eq!(q.index(), i, "{q}: its slot is its place in Qoi::ALL");
        assert!(names.insert(q.name()), "{q}: name used twice");
        assert!(labels.insert(q.label()), "{q}: label used twice");
        assert!(columns.insert(q.column_name()), "{q}: column used twice");
        assert_eq!(Qoi::from_name(q.name()), Some(q));
        // The store and the case files spell it as serde does.
        let json = serde_json::to_string(&q).expect("serialises");
        assert_eq!(json, format!("\"{}\"", q.name()));
        for (what, s) in [
            ("label", q.label()),
            ("description", q.description()),
            ("axis name", q.axis_name()),
        ] {
            assert!(!s.trim().is_empty(), "{q}: empty {what}");
        }
        let u = q.unit();
        assert!(
            ["mmHg", "%", "1"].contains(&u.symbol()),
            "{q}: {}",
            u.symbol()
        );
        assert_eq!(q.si_unit(), u.si_symbol());
        // The display factor: 1 mmHg = 133.322387415 Pa (the conventional value), 1 = 100 %.
        let expect = match u {
            Unit::Mmhg => 1.0 / 133.322_387_415,
            Unit::Percent => 100.0,
            Unit::One => 1.0,
        };
        assert!((q.to_display(1.0) - expect).abs() <= 1e-15 * expect, "{q}");
        match u.column_suffix() {
            Some(s) => assert_eq!(q.column_name(), format!("{}_{s}", q.name())),
            None => assert_eq!(q.column_name(), q.name()),
        }
        assert_eq!(q.format(f64::NAN), "–");
    }
    assert!(Qoi::DEFAULT.iter().all(|q| Qoi::ALL.contains(q)));
}

/// `Qoi::value` takes each quantity from the field of the same name of a run's result (the
/// serialised [`Quantities`] is the reference: its field names are the quantities' names),
/// AF from `af_pp`.
#[test]
fn the_value_of_a_run_is_the_field_of_the_same_name() {
    let a = ArteryQuantities {
        vessel: 0,
        id: 1,
        name: "a".into(),
        group: "g".into(),
        midpoint: Quantities {
            p_mean: 11.0,
            p_sys: 13.0,
            p_dia: 17.0,
            pp: 19.0,
            a_sys: 23.0,
            a_dia: 29.0,
            ad: 31.0,
            q_mean: 37.0,
            p_forward: 41.0,
            p_backward: 43.0,
            rm: 47.0,
        },
        af_pp: Some(53.0),
    };
    let fields = serde_json::to_value(&a.midpoint).expect("serialises");
    for q in Qoi::ALL {
        let expect = match (q, fields.get(q.name())) {
            // The smooth RM needs the separated waves: not a field of a run's result
            // (`qoi::run_values` computes it; tested below on a study).
            (Qoi::RmRms, None) => {
                assert_eq!(q.value(&a), None);
                continue;
            }
            (_, Some(v)) => v.as_f64(),
            (_, None) => a.af_pp,
        };
        assert!(expect.is_some(), "{q}: no field of that name and not AF");
        assert_eq!(q.value(&a), expect, "{q}");
    }
    let per = PerQoi::from_fn(|q| q.value(&a));
    for (q, v) in per.iter() {
        assert_eq!(per[q], *v);
    }
}

/// The command line takes every quantity's name for `--qoi` and lists them all when refused;
/// `--help` shows each with its description.
#[test]
fn every_quantity_is_a_command_line_choice() {
    let cmd = || {
        clap::Command::new("t").arg(
            clap::Arg::new("qoi")
                .long("qoi")
                .value_parser(pulsescope::cli::qoi_parser()),
        )
    };
    for q in Qoi::ALL {
        let m = cmd()
            .try_get_matches_from(["t", "--qoi", q.name()])
            .unwrap_or_else(|e| panic!("{q}: {e}"));
        assert_eq!(m.get_one::<Qoi>("qoi"), Some(&q));
    }
    let e = cmd()
        .try_get_matches_from(["t", "--qoi", "systolic"])
        .expect_err("refused")
        .to_string();
    for q in Qoi::ALL {
        assert!(e.contains(q.name()), "{q} missing from: {e}");
    }
    for command in ["report", "figures"] {
        let o = run(&[command, "--help"]);
        let help = text(&o.stdout);
        for q in Qoi::ALL {
            assert!(
                help.contains(q.name()) && help.contains(q.description()),
                "`{command} --help` lacks {q}: {help}"
            );
        }
    }
}

fn key(app: &mut pulsescope::tui::App, c: char) {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        KeyCode::Char(c),
        KeyModifiers::NONE,
    ))));
}

fn screen(app: &pulsescope::tui::App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("a test terminal");
    t.draw(|f| ui::draw(f, app)).expect("drawing succeeds");
    let buf = t.backend().buffer().clone();
    (0..h)
        .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n")
}

/// The workbench: every shown quantity's key selects it, the tree's title then names it with
/// its unit, the Sobol' pane names it, and the help box lists its key and label; every
/// quantity is either shown (with a key of its own) or deliberately not.
#[test]
fn every_shown_quantity_has_a_key_a_title_and_a_help_line() {
    let shown: Vec<Qoi> = keys::shown().collect();
    assert!(shown.contains(&Qoi::PSys) && shown.contains(&Qoi::PDia));
    let help = keys::help(pulsescope::tui::engine::CASES);
    let (line_keys, line_text) = keys::quantity_help();
    assert!(help.contains(&(line_keys.clone(), line_text.clone())));
    let mut app = fixture::app(Theme::plain());
    app.start();
    for q in shown {
        let k = keys::quantity_key(q).expect("a shown quantity has a key");
        assert!(line_keys.split(' ').any(|x| x == k.to_string()), "{q}");
        assert!(line_text.contains(q.label()), "{q}: {line_text}");
        key(&mut app, k);
        assert_eq!(app.quantity(), q, "key {k}");
        let s = screen(&app, 120, 40);
        let title = format!("· {}{} ·", q.label(), unit_suffix(q));
        assert!(s.contains(&title), "{q}: no `{title}` in\n{s}");
        assert!(s.contains(&format!("Sobol' {}", q.label())), "{q}:\n{s}");
    }
    for q in Qoi::ALL {
        if keys::quantity_key(q).is_none() {
            assert!(!keys::shown().any(|x| x == q));
        }
    }
}

/// Scan mode at the smallest size (80 × 24): the selected quantity keeps its row (here the
/// last one, Pdia) and the surrogate's line stays on screen.
#[test]
fn the_scan_pane_keeps_the_selected_quantity_at_80x24() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    key(&mut app, 'd');
    key(&mut app, 's');
    let s = screen(&app, 80, 24);
    assert!(s.contains("Pdia run"), "{s}");
    assert!(s.contains("surrogate:"), "{s}");
}

const SAMPLES: usize = 1000;

/// A one-run study (level 1: the centre point, every input at its mean) keeping PP, P_sys and
/// P_dia with 1000 waveform phases a cycle.
fn study() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("qoi");
        std::fs::create_dir_all(&root).expect("temp dir");
        let case = root.join("psys.toml");
        let case_text =
            common::small_inflow_case("psys", 1, 2, 1, r#""pp", "p_sys", "p_dia""#, SAMPLES);
        std::fs::write(&case, case_text).expect("case written");
        let dir = root.join("psys-study");
        let _ = std::fs::remove_dir_all(&dir);
        let o = run(&[
            "study",
            "--case",
            &case.display().to_string(),
            "--out",
            &dir.display().to_string(),
            "--threads",
            "1",
            "--quiet",
        ]);
        assert!(o.status.success(), "study failed: {}", text(&o.stderr));
        dir
    })
}

/// The stored P_sys and P_dia of every artery are the maximum and minimum of the run's own
/// stored pressure waveform, and PP their difference. Reference: the waveform of the same
/// record (1000 phases of the last cycle, linearly interpolated from the solver's steps, f32).
/// Resampling can only cut a peak, so P_sys >= max and P_dia <= min up to f32 rounding
/// (1e-6 relative), and by at most 1 % of PP (a phase is 0.86 ms; the systolic peak's
/// curvature, PP (2 pi / 0.1 s)^2, bounds the cut by h^2/8 |p''| ~ 4e-4 PP).
#[test]
fn systolic_and_diastolic_pressures_are_the_waveform_extrema() {
    let (recs, _) = store::read_records(study()).expect("records");
    assert_eq!(recs.len(), 1);
    let o = recs[0].output().expect("the run succeeded");
    let col = |q: Qoi| o.values(q).expect("kept").to_vec();
    let (pp, sys, dia) = (col(Qoi::Pp), col(Qoi::PSys), col(Qoi::PDia));
    assert_eq!(sys.len(), 55);
    assert_eq!(o.waveforms.samples_per_cycle, SAMPLES);
    for a in 0..55 {
        let p = o.waveforms.pressure(a);
        let (mx, mn) = p.iter().fold((f64::MIN, f64::MAX), |(x, n), &v| {
            (x.max(f64::from(v)), n.min(f64::from(v)))
        });
        let round = 1e-6 * mx;
        assert!(
            sys[a] >= mx - round && sys[a] - mx <= 0.01 * pp[a],
            "artery {a}: P_sys {} vs max {mx}",
            sys[a]
        );
        assert!(
            dia[a] <= mn + round && mn - dia[a] <= 0.01 * pp[a],
            "artery {a}: P_dia {} vs min {mn}",
            dia[a]
        );
        assert_eq!(
            pp[a],
            sys[a] - dia[a],
            "artery {a}: PP = P_sys - P_dia exactly"
        );
        assert!(sys[a] > dia[a] && dia[a] > 0.0, "artery {a}");
    }
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON")
}

/// `report --qoi p_sys|p_dia` and `predict` give the stored values in mmHg (one run: the
/// level-1 chaos is the run itself, so mean = value to round-off and the std is undefined,
/// null), each row and
/// column naming its unit; `figures --qoi p_sys` draws them on a mmHg axis.
#[test]
fn report_predict_and_figures_show_the_new_quantities_in_mmhg() {
    let dir = study();
    let d = dir.display().to_string();
    let (recs, _) = store::read_records(dir).expect("records");
    let o = recs[0].output().expect("ok");
    for q in [Qoi::PSys, Qoi::PDia] {
        let stored = o.values(q).expect("kept");
        let r = json(&["report", &d, "--format", "json", "--qoi", q.name()]);
        let rows = r["statistics"]["rows"].as_array().expect("rows");
        assert_eq!(rows.len(), 55, "{q}: one row per artery");
        for row in rows {
            let id = row["id"].as_u64().expect("id") as usize;
            let mean = row["mean"].as_f64().expect("mean");
            let want = pa_to_mmhg(stored[id - 1]);
            assert_eq!(row["qoi"], q.name());
            assert_eq!(row["unit"], "mmHg");
            assert!(
                (mean - want).abs() <= 1e-9 * want,
                "{q} at {id}: {mean} vs {want}"
            );
            assert!(row["std"].is_null(), "one run defines no std: {row}");
        }
        let t = run(&["report", &d, "--qoi", q.name()]);
        assert!(t.status.success());
        assert!(text(&t.stdout).contains(&format!("{} [mmHg] at level 1", q.name())));
    }
    let p = json(&["predict", &d, "--format", "json"]);
    let a1 = &p["arteries"][0];
    assert_eq!(a1["id"], 1);
    for q in [Qoi::Pp, Qoi::PSys, Qoi::PDia] {
        let got = a1[q.column_name()]
            .as_f64()
            .expect("a column named with its unit");
        let want = pa_to_mmhg(o.values(q).expect("kept")[0]);
        assert!((got - want).abs() <= 1e-9 * want, "{q}: {got} vs {want}");
    }
    let figs = dir.join("figs");
    let f = run(&[
        "figures",
        &d,
        "--qoi",
        "p_sys",
        "--out",
        &figs.display().to_string(),
    ]);
    assert!(f.status.success(), "{}", text(&f.stderr));
    let svg = std::fs::read_to_string(figs.join("path_p_sys.svg")).expect("path figure");
    assert!(svg.contains("systolic pressure [mmHg]"), "axis label");
    let f = run(&["figures", &d, "--qoi", "ad"]);
    assert!(!f.status.success());
    let e = text(&f.stderr);
    assert!(
        e.contains("--qoi = ad") && e.contains("pp, p_sys, p_dia"),
        "{e}"
    );
}

/// A case can keep the smooth RM (`rm_rms`): the record of a one-run study holds, at every
/// artery, `Separation::rms_reflection_magnitude` of a run of the same scenario computed here
/// (reference: the definition, applied to an independent run of the deterministic solver; to
/// 1e-12 relative). The paper's RM stays the default: no built-in case keeps `rm_rms`, nor
/// does a case that names no quantity.
#[test]
fn a_case_can_keep_the_smooth_reflection_magnitude() {
    use pulsescope::analysis::wave_separation::separate;
    use pulsescope::study::case;
    for name in ["inflow", "proximal", "proximal-distal"] {
        let c = case::resolve(name).expect("built-in case");
        assert!(!c.quantities.contains(&Qoi::RmRms), "{name} keeps rm_rms");
    }
    assert!(!Qoi::DEFAULT.contains(&Qoi::RmRms));

    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("qoi");
    std::fs::create_dir_all(&root).expect("temp dir");
    let text_case = common::small_inflow_case("rmrms", 1, 1, 1, r#""rm", "rm_rms""#, 16);
    let case_path = root.join("rmrms.toml");
    std::fs::write(&case_path, &text_case).expect("case written");
    let dir = root.join("rmrms-study");
    let _ = std::fs::remove_dir_all(&dir);
    let o = run(&[
        "study",
        "--case",
        &case_path.display().to_string(),
        "--out",
        &dir.display().to_string(),
        "--threads",
        "1",
        "--quiet",
    ]);
    assert!(o.status.success(), "study failed: {}", text(&o.stderr));
    let (records, _) = store::read_records(&dir).expect("records");
    let out = records[0].output().expect("an ok run");
    let stored = out.values(Qoi::RmRms).expect("rm_rms kept");

    let c = case::parse(&text_case, "rmrms.toml", None).expect("case");
    let sc = pulsescope::study::sample::scenario_at(&c, &records[0].inputs).expect("scenario");
    let sim = pulsescope::solver::simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    assert_eq!(stored.len(), sim.midpoints.len());
    for (a, (s, &v)) in sim.midpoints.iter().zip(stored).enumerate() {
        let sep = separate(&sim.t, &s.p, &s.u, &s.c, sc.network.blood.rho);
        let want = sep.rms_reflection_magnitude(&sim.t);
        assert!(
            (v - want).abs() <= 1e-12 * want.abs(),
            "artery {a}: stored {v}, definition {want}"
        );
        assert!(v > 0.0 && v < 2.0, "artery {a}: RM_rms {v}");
    }
    let r = json(&[
        "report",
        &dir.display().to_string(),
        "--format",
        "json",
        "--qoi",
        "rm_rms",
    ]);
    let rows = r["statistics"]["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 55);
    assert!(rows
        .iter()
        .all(|x| x["qoi"] == "rm_rms" && x["unit"] == "1"));
}
