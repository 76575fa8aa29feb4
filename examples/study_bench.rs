//! Study benchmark (issue 10): runs studies into a scratch study directory and prints runs/s,
//! cycles per run, warm starts, wall time and store bytes per record.
//!
//! ```text
//! cargo run --release --example study_bench                  # reduced: inflow level 3,
//!                                                            #   proximal-distal level 2
//! cargo run --release --example study_bench -- --full        # inflow level 5 (351 runs),
//!                                                            #   proximal-distal level 4 (545)
//! cargo run --release --example study_bench -- --case proximal-distal --level 5
//! options: --threads N (default 2), --cold (no warm starts), --keep (keep the directories),
//!          --batch K (points of equal period K at a time in lockstep, `study --batch`),
//!          --two-cycles (the cycle-to-cycle periodicity test alone: a warm run takes at
//!          least two cycles; by default it may stop after its first, `solver::periodic`)
//! ```
//!
//! Below each line: the histogram of cycles per run, by level (`L4:3c x110`: 110 runs of
//! level 4 took 3 cycles).
//!
//! Wall times depend on the machine's load (the solver is single-threaded per run, runs share
//! the pool); the cycle counts do not, they are a function of the case and level alone.

use pulsescope::study::case;
use pulsescope::study::store::{self, Store};
use pulsescope::study::{run, Study, StudyEvent};
use std::error::Error;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;

struct Options {
    studies: Vec<(String, Option<usize>)>,
    threads: usize,
    cold: bool,
    keep: bool,
    batch: usize,
    first_cycle: bool,
}

fn options() -> Result<Options, Box<dyn Error>> {
    let mut o = Options {
        studies: vec![
            ("inflow".into(), Some(3)),
            ("proximal-distal".into(), Some(2)),
        ],
        threads: 2,
        cold: false,
        keep: false,
        batch: 1,
        first_cycle: true,
    };
    let (mut case, mut level) = (None, None);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--full" => o.studies = vec![("inflow".into(), None), ("proximal-distal".into(), None)],
            "--case" => case = Some(value("--case")?),
            "--level" => level = Some(value("--level")?.parse()?),
            "--threads" => o.threads = value("--threads")?.parse()?,
            "--cold" => o.cold = true,
            "--keep" => o.keep = true,
            "--batch" => o.batch = value("--batch")?.parse()?,
            "--two-cycles" => o.first_cycle = false,
            other => return Err(format!("unknown argument `{other}` (see the file's docs)").into()),
        }
    }
    if let Some(c) = case {
        o.studies = vec![(c, level)];
    }
    Ok(o)
}

fn main() -> Result<(), Box<dyn Error>> {
    let o = options()?;
    println!(
        "{:<18} {:>5} {:>6} {:>9} {:>8} {:>11} {:>6} {:>9}",
        "case", "level", "runs", "wall [s]", "runs/s", "cycles/run", "warm", "kB/record"
    );
    for (name, level) in &o.studies {
        let mut study = Study::new(case::resolve(name)?, *level)?;
        study.warm_start = !o.cold;
        study.batch = o.batch.max(1);
        study.case.scenario.solver.first_cycle_test = o.first_cycle;
        let dir = std::env::temp_dir().join(format!(
            "pulsescope-bench-{}-{}-{}",
            name,
            study.level,
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        let (mut st, _, _) = Store::open(&dir, &study.case, study.level, study.grid.len(), None)?;
        let (tx, rx) = mpsc::channel();
        let cancel = AtomicBool::new(false);
        let (summary, _) = run(&study, Vec::new(), &mut st, o.threads, &tx, &cancel)?;
        drop(tx);
        let (mut failed, mut hist) = (0, std::collections::BTreeMap::new());
        for e in rx.iter() {
            match e {
                StudyEvent::SampleFailed { .. } => failed += 1,
                StudyEvent::SampleFinished { sample, .. } => {
                    if let Some(o) = sample.output() {
                        *hist.entry((sample.level, o.cycles)).or_insert(0usize) += 1;
                    }
                }
                _ => {}
            }
        }
        drop(st);
        let (_, rep) = store::read_samples(&dir)?;
        let n = summary.ran.max(1) as f64;
        println!(
            "{:<18} {:>5} {:>6} {:>9.1} {:>8.2} {:>11.2} {:>6} {:>9.1}{}",
            name,
            study.level,
            summary.ran,
            summary.wall_s,
            n / summary.wall_s,
            summary.cycles as f64 / n,
            summary.warm_started,
            rep.bytes as f64 / n / 1e3,
            if failed > 0 {
                format!("  ({failed} failed)")
            } else {
                String::new()
            }
        );
        let mut line = String::new();
        for ((level, cycles), n) in &hist {
            line += &format!(" L{level}:{cycles}c x{n}");
        }
        println!("  cycles (level:cycles x runs):{line}");
        if o.keep {
            println!("  kept {}", dir.display());
        } else {
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    Ok(())
}
