//! The pre-registered findings of Brault, Dumas & Lucor (2017) (`PAPER_FINDINGS.md`) scored on
//! study stores ([`pulsescope::paper`]).
//!
//! ```text
//! # one triple of stores (ref = inflow, C1 = proximal, C2 = proximal-distal), JSON on stdout
//! cargo run --release --example paper_comparison -- score --ref DIR/inflow \
//!     --c1 DIR/proximal --c2 DIR/proximal-distal [--c2-level5 DIR2] [--no-runs]
//!
//! # docs/paper_comparison.md for networks whose stores are ROOT/NETWORK/{inflow,proximal,
//! # proximal-distal} (tools/variant_studies.sh makes them and runs this)
//! cargo run --release --example paper_comparison -- document --studies ROOT \
//!     --network network55 --network network55-paper-beta \
//!     --notes docs/paper_comparison_notes.md > docs/paper_comparison.md
//! ```
//!
//! Each store is read at the paper's level of its case (ref and C1 at 5, C2 at 4) or at its
//! last complete level if lower; a proximal-distal store holding level 5 also scores F6 (or
//! give `--c2-level5`). `score` also runs the deterministic sources (the nominal run with the
//! default and the plain initialisation, `validate --case boileau-aortic-bifurcation`, the
//! stent probe): a few solver runs, skipped with `--no-runs` (F1-F3 are then not scorable).
//! `document` refuses notes whose citations disagree with the tables it writes.

use clap::{Parser, Subcommand};
use pulsescope::paper::load::{self, Dirs, Loaded};
use pulsescope::paper::markdown::{self, NetworkResult, Provenance};
use pulsescope::paper::{notes, score, Scorecard};
use std::path::{Path, PathBuf};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(about = "Score PAPER_FINDINGS.md on study stores")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Score one triple of stores; print the result as JSON.
    Score {
        /// The inflow study (ref).
        #[arg(long = "ref")]
        reference: Option<PathBuf>,
        /// The proximal study (C1).
        #[arg(long)]
        c1: Option<PathBuf>,
        /// The proximal-distal study (C2), read at level 4.
        #[arg(long)]
        c2: Option<PathBuf>,
        /// A proximal-distal store with level 5 (F6), if the C2 store stops at level 4.
        #[arg(long)]
        c2_level5: Option<PathBuf>,
        /// Skip the deterministic runs (F1-F3 become not scorable).
        #[arg(long)]
        no_runs: bool,
    },
    /// Write docs/paper_comparison.md on stdout.
    Document {
        /// Root of the stores: ROOT/NETWORK/{inflow,proximal,proximal-distal}.
        #[arg(long)]
        studies: PathBuf,
        /// A network (repeatable, in the document's order).
        #[arg(long = "network", required = true)]
        networks: Vec<String>,
        /// The hand-written notes whose citations must agree with the tables.
        #[arg(long)]
        notes: Option<PathBuf>,
        /// The commit to name (default: `git rev-parse --short HEAD`, `-dirty` if tracked
        /// files differ from it).
        #[arg(long)]
        commit: Option<String>,
    },
}

fn load_triple(root: &Path, net: &str) -> Res<Loaded> {
    let d = root.join(net);
    Ok(load::studies(&Dirs {
        reference: Some(d.join("inflow")),
        c1: Some(d.join("proximal")),
        c2: Some(d.join("proximal-distal")),
        c2_level5: None,
        deterministic: true,
    })?)
}

fn git_commit() -> Res<String> {
    let run = |args: &[&str]| -> Res<String> {
        let o = std::process::Command::new("git").args(args).output()?;
        if !o.status.success() {
            return Err(format!(
                "git {}: {}",
                args.join(" "),
                String::from_utf8_lossy(&o.stderr)
            )
            .into());
        }
        Ok(String::from_utf8(o.stdout)?.trim().to_string())
    };
    let head = run(&["rev-parse", "--short", "HEAD"])?;
    let dirty = !run(&["status", "--porcelain", "--untracked-files=no"])?.is_empty();
    Ok(if dirty { format!("{head}-dirty") } else { head })
}

/// The commands that make the stores of `card` and the document.
fn commands(networks: &[(String, Scorecard)], argv: &str) -> Vec<String> {
    let mut c = Vec::new();
    for (net, card) in networks {
        for s in &card.studies {
            let top = s.levels.iter().map(|l| l.0).max().unwrap_or(0);
            c.push(format!(
                "pulsescope study --case {} --level {top} --network {net} --out DIR/{net}/{} --quiet",
                s.case, s.case
            ));
        }
    }
    c.push(format!(
        "cargo run --release --example paper_comparison -- {argv} > docs/paper_comparison.md"
    ));
    c
}

fn document(
    root: &Path,
    networks: &[String],
    notes_file: Option<&Path>,
    commit: Option<String>,
) -> Res<String> {
    let mut loaded = Vec::new();
    let mut cards = Vec::new();
    for net in networks {
        eprintln!("scoring {net} ...");
        let l = load_triple(root, net)?;
        cards.push((net.clone(), score(&l.studies)));
        loaded.push(l);
    }
    if let Some(p) = notes_file {
        let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
        let refs: Vec<(&str, &Scorecard)> = cards.iter().map(|(n, c)| (n.as_str(), c)).collect();
        let bad = notes::check(&text, &notes::Verdicts::from_cards(&refs))
            .map_err(|e| format!("{}: {e}", p.display()))?;
        if !bad.is_empty() {
            return Err(format!(
                "{}: citations that disagree with the tables:\n  {}",
                p.display(),
                bad.join("\n  ")
            )
            .into());
        }
    }
    let mut argv = format!(
        "document --studies DIR{}",
        networks
            .iter()
            .map(|n| format!(" --network {n}"))
            .collect::<String>()
    );
    if let Some(p) = notes_file {
        argv.push_str(&format!(" --notes {}", p.display()));
    }
    let cmds = commands(&cards, &argv);
    let commit = match commit {
        Some(c) => c,
        None => git_commit()?,
    };
    let nets: Vec<NetworkResult> = cards
        .iter()
        .zip(&loaded)
        .map(|((n, c), l)| NetworkResult {
            network: n,
            card: c,
            stores: &l.stores,
        })
        .collect();
    Ok(markdown::document(
        &nets,
        &Provenance {
            commit: &commit,
            commands: &cmds,
        },
    ))
}

fn main() -> Res<()> {
    match Cli::parse().command {
        Command::Score {
            reference,
            c1,
            c2,
            c2_level5,
            no_runs,
        } => {
            let l = load::studies(&Dirs {
                reference,
                c1,
                c2,
                c2_level5,
                deterministic: !no_runs,
            })?;
            let card = score(&l.studies);
            let out = serde_json::json!({
                "criteria": "PAPER_FINDINGS.md (Brault, Dumas & Lucor 2017), scored by pulsescope::paper",
                "stores": l.stores,
                "nominal_runs": l.studies.nominal_runs,
                "studies": card.studies,
                "counts": card.counts,
                "findings": card.findings,
            });
            println!("{}", serde_json::to_string_pretty(&out)?);
        }
        Command::Document {
            studies,
            networks,
            notes,
            commit,
        } => {
            print!(
                "{}",
                document(&studies, &networks, notes.as_deref(), commit)?
            );
        }
    }
    Ok(())
}
