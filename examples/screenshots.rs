//! Renders the workbench's screens from real data into `screenshots/*.svg` and, with
//! `rsvg-convert` (Debian package `librsvg2-bin`), into `screenshots/*.png`:
//!
//! ```text
//! cargo run --release --example screenshots
//! ```
//!
//! The data are real and deterministic: the inflow study at level 3 (31 runs) and the
//! proximal-distal study at level 2 (13 runs) on the default network, run once into a cache
//! (`target/screenshot-studies/<case>-L<level>`, or `$PULSESCOPE_SCREENSHOT_CACHE`) and loaded
//! from it afterwards (results do not depend on the thread count), fed to the workbench as its
//! engine feeds it (the plan, every record, each level's statistics, the level's surrogate);
//! the nominal run and the scan's runs are real model runs. The only figure that depends on
//! the machine, a scan run's wall time in the status bar, is measured once and kept in the
//! cache (`scan-wall-times.txt`), so with the cache the pictures change only when the screen
//! or the model does.

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::study::scan::{run_scan_point, ScanParams, ScanResult};
use pulsescope::study::stats::PointResult;
use pulsescope::study::store::read_records;
use pulsescope::study::surrogate::Surrogate;
use pulsescope::study::{Store, Study, StudyEvent};
use pulsescope::tui::adapter::{level_stats, sample_msg_at, Adapter};
use pulsescope::tui::data::{StudyMsg, SurrogateFit};
use pulsescope::tui::export::{to_svg, BG};
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{ui, App, Event};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use std::error::Error;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

type Res<T> = Result<T, Box<dyn Error>>;

fn key(app: &mut App, code: KeyCode) {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        code,
        KeyModifiers::NONE,
    ))));
}

fn cache_dir() -> PathBuf {
    std::env::var_os("PULSESCOPE_SCREENSHOT_CACHE")
        .map_or_else(|| PathBuf::from("target/screenshot-studies"), PathBuf::from)
}

/// Runs (or resumes, or just loads) the study of `case` at `level` in the cache, and feeds it
/// to slot `slot` of the workbench as the engine would.
fn load_study(app: &mut App, slot: usize, case: &str, level: usize) -> Res<()> {
    let study = Study::new(pulsescope::study::case::resolve(case)?, Some(level))?;
    let dir = cache_dir().join(format!("{case}-L{level}"));
    let (etx, erx) = std::sync::mpsc::channel::<StudyEvent>();
    {
        let (mut store, stored, _) =
            Store::open(&dir, &study.case, study.level, study.grid.len(), None)?;
        let prior = study.points_from_store(&stored)?;
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        println!("{case} level {level}: {} runs ...", study.grid.len());
        pulsescope::study::run(
            &study,
            prior,
            &mut store,
            threads,
            &etx,
            &AtomicBool::new(false),
        )?;
    }
    drop(etx);
    let id = app.new_id();
    app.set_study_id(slot, id);
    let mut adapter = Adapter::default();
    let events: Vec<StudyEvent> = erx.into_iter().collect();
    // The plan first, then every record (as a resumed study replays them), then the levels.
    let mut msgs: Vec<StudyMsg> = Vec::new();
    for ev in events
        .iter()
        .filter(|e| matches!(e, StudyEvent::Planned(_)))
    {
        msgs.extend(adapter.convert(ev));
    }
    let keys: std::collections::HashMap<String, usize> = study
        .grid
        .key_index()
        .iter()
        .map(|(k, &i)| (k.to_string(), i))
        .collect();
    let (records, _) = read_records(&dir)?;
    let mut points = vec![PointResult::Missing; study.grid.len()];
    for r in &records {
        if let Some(&k) = keys.get(r.key.as_str()) {
            msgs.push(sample_msg_at(r, k));
            points[k] = study.point_from_record(r);
        }
    }
    // Each level's statistics, from the records of its grid (the engine's LevelDone).
    for l in 1..=study.level {
        let n = study.ctx.points_at(l);
        let mut upto = points.clone();
        upto[n..].fill(PointResult::Missing);
        if let Some(s) = study.statistics(&upto)?.statistics {
            if s.level == l {
                msgs.push(StudyMsg::LevelDone(level_stats(&s)));
            }
        }
    }
    msgs.push(StudyMsg::Surrogate(SurrogateFit(Arc::new(
        Surrogate::from_points(&study, &points)?,
    ))));
    // The verdicts of the step into the last level (the engine's Convergence message).
    if let Some(c) = pulsescope::tui::convergence::of_points(&study.ctx, &points) {
        msgs.push(StudyMsg::Convergence(c));
    }
    msgs.push(StudyMsg::Finished);
    for m in msgs {
        app.update(Event::Study(id, m));
    }
    Ok(())
}

/// Wall times of the scan runs, kept in the cache (see the module's comment).
struct WallTimes {
    path: PathBuf,
    times: Vec<f64>,
    next: usize,
}

impl WallTimes {
    fn load() -> WallTimes {
        let path = cache_dir().join("scan-wall-times.txt");
        let times = std::fs::read_to_string(&path)
            .map(|s| s.lines().filter_map(|l| l.trim().parse().ok()).collect())
            .unwrap_or_default();
        WallTimes {
            path,
            times,
            next: 0,
        }
    }

    /// The first measured time of run number `next`, kept.
    fn fix(&mut self, r: &mut ScanResult) -> Res<()> {
        match self.times.get(self.next) {
            Some(&t) => r.elapsed = Duration::from_secs_f64(t),
            None => {
                self.times.push(r.elapsed.as_secs_f64());
                let text: String = self.times.iter().map(|t| format!("{t:.3}\n")).collect();
                std::fs::create_dir_all(cache_dir())?;
                std::fs::write(&self.path, text)?;
            }
        }
        self.next += 1;
        Ok(())
    }
}

fn scan(
    sc: &pulsescope::preset::Scenario,
    p: &ScanParams,
    walls: &mut WallTimes,
) -> Res<ScanResult> {
    let mut r = run_scan_point(sc, p, &|| false)?;
    walls.fix(&mut r)?;
    Ok(r)
}

fn save(app: &App, name: &str, w: u16, h: u16) -> std::io::Result<()> {
    // What a TestBackend holds after a draw: the screen rendered into one buffer.
    let mut buf = Buffer::empty(Rect::new(0, 0, w, h));
    ui::render(app, buf.area, &mut buf);
    let svg = to_svg(&buf);
    let dir = Path::new("screenshots");
    std::fs::create_dir_all(dir)?;
    let svg_path = dir.join(format!("{name}.svg"));
    std::fs::write(&svg_path, svg)?;
    let png = dir.join(format!("{name}.png"));
    match Command::new("rsvg-convert")
        .arg("-b")
        .arg(BG)
        .arg(&svg_path)
        .arg("-o")
        .arg(&png)
        .status()
    {
        Ok(s) if s.success() => {
            std::fs::remove_file(&svg_path)?;
            println!("wrote {}", png.display());
        }
        _ => println!(
            "wrote {} (install rsvg-convert, Debian package librsvg2-bin, for the PNG)",
            svg_path.display()
        ),
    }
    Ok(())
}

/// A workbench on the default network with its real nominal run.
fn workbench(sc: &pulsescope::preset::Scenario, walls: &mut WallTimes) -> Res<App> {
    let params = ScanParams::nominal(sc);
    let mut app = App::for_network(
        &sc.network,
        pulsescope::tui::engine::CASES,
        params,
        Theme::default(),
    );
    app.set_live(false); // no engine: nothing starts by itself
    app.update(Event::Input(TermEvent::Resize(120, 40)));
    let nominal = scan(sc, &params, walls)?;
    app.update(Event::Scan(0, Ok(Box::new(nominal))));
    Ok(app)
}

fn select(app: &mut App, name: &str) {
    if let Some(v) = app.arteries().iter().position(|a| a.name == name) {
        app.select_artery(v);
    }
}

fn main() -> Res<()> {
    let sc = pulsescope::preset::resolve(pulsescope::preset::DEFAULT_NETWORK)?;
    let mut walls = WallTimes::load();
    // 1. The inflow study at level 3, the right radial artery selected: tree, mean ± std
    //    waveforms, Sobol' indices, correlations and E[PP | input].
    let mut app = workbench(&sc, &mut walls)?;
    load_study(&mut app, 0, "inflow", 3)?;
    select(&mut app, "R. Radial");
    save(&app, "workbench", 120, 40)?;
    // 2. The path view to the right anterior tibial artery and the network view coloured by
    //    the first-order index of the input with the largest one there.
    select(&mut app, "R. Anterior Tibial");
    key(&mut app, KeyCode::Char('v'));
    save(&app, "path-view", 120, 40)?;
    key(&mut app, KeyCode::Char('v'));
    key(&mut app, KeyCode::Char('n'));
    save(&app, "network-mean", 120, 40)?;
    for _ in 0..4 {
        key(&mut app, KeyCode::Char('c'));
    }
    save(&app, "network-sobol", 120, 40)?;
    key(&mut app, KeyCode::Char('n'));
    // 3. Scan mode: Qmax nudged once (a real run, then the previous curve) and again (650 ->
    //    700 ml/s, inside the study's range): the surrogate of level 3 answers at once, the
    //    real run follows, with the difference.
    select(&mut app, "R. Radial");
    key(&mut app, KeyCode::Char('s'));
    key(&mut app, KeyCode::Right);
    key(&mut app, KeyCode::Right);
    key(&mut app, KeyCode::Char('+'));
    let r = scan(&sc, &app.scan().params, &mut walls)?;
    app.update(Event::Scan(app.scan().generation, Ok(Box::new(r))));
    key(&mut app, KeyCode::Char('+'));
    save(&app, "scan-surrogate", 120, 40)?;
    let r = scan(&sc, &app.scan().params, &mut walls)?;
    app.update(Event::Scan(app.scan().generation, Ok(Box::new(r))));
    save(&app, "scan", 120, 40)?;
    // 4. The proximal-distal case (six inputs) at level 2 at the smallest size, distensibility.
    let mut app = workbench(&sc, &mut walls)?;
    key(&mut app, KeyCode::Char('3'));
    load_study(&mut app, 2, "proximal-distal", 2)?;
    key(&mut app, KeyCode::Char('a'));
    save(&app, "proximal-distal-80x24", 80, 24)?;
    // 5. Help.
    key(&mut app, KeyCode::Char('?'));
    save(&app, "help", 100, 30)?;
    Ok(())
}
