//! The index-against-level figure of `pulsescope figures` (`convergence_<q>`), from synthetic
//! stores whose verdicts are known analytically (tests/common/synthetic.rs):
//! `pp = 4 000 + 500 xi2 + k_a 1 000 |xi1|` Pa with `k_a = 1` at artery A45 (vessel 44) only.
//! Every other artery's PP is linear (in the span of every order >= 1: its indices do not move
//! and its hold-out error is round-off, so it is converged); A45's has a kink (the order-3
//! projection error of |x| is 0.25 of its std, closed form), so it is not converged and has
//! the largest index change: it must be the first panel.

mod common;
#[path = "common/synthetic.rs"]
mod synthetic;

use pulsescope::figures::{self, FigureOptions, OKABE_ITO};
use pulsescope::study::Qoi;
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figures_convergence");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn model(q: Qoi, a: usize, xi: &[f64]) -> f64 {
    let k = if a == 44 { 1.0 } else { 0.0 };
    match q {
        Qoi::Pp => 4_000.0 + 500.0 * xi[1] + k * 1_000.0 * xi[0].abs(),
        Qoi::PMean | Qoi::Ad | Qoi::Rm | Qoi::Af | Qoi::PSys | Qoi::PDia | Qoi::RmRms => f64::NAN,
    }
}

fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            n.descendants()
                .filter(|t| t.is_text())
                .filter_map(|t| t.text())
                .collect::<String>()
        })
        .map(|t| t.trim().to_string())
        .collect()
}

fn write(levels: usize, name: &str) -> (String, String) {
    let dir = tmp(name);
    let case = synthetic::two_input_case(name, 4, 3, r#""pp""#);
    synthetic::write_store(&dir, &case, levels, &model);
    let out = tmp(&format!("{name}-figures"));
    let _ = std::fs::remove_dir_all(&out);
    let opts = FigureOptions {
        out: Some(out.clone()),
        ..FigureOptions::default()
    };
    let w = figures::write_figures(&dir, &opts).expect("figures");
    let f = w
        .figures
        .iter()
        .find(|f| f.file == "convergence_pp.svg")
        .expect("the convergence figure is in the set");
    let svg = std::fs::read_to_string(out.join(&f.file)).expect("written");
    let index = std::fs::read_to_string(&w.index).expect("index");
    assert!(index.contains("convergence_pp.svg"), "{index}");
    (svg, f.caption.clone())
}

#[test]
fn index_against_level_leads_with_the_kinked_artery() {
    let (svg, caption) = write(4, "conv-fig");
    let doc = roxmltree::Document::parse(&svg).expect("SVG parses");
    let t = texts(&doc);
    let panels: Vec<&String> = t
        .iter()
        .filter(|x| x.contains(": 3 -> 4: hold-out"))
        .collect();
    assert_eq!(panels.len(), 4, "four panels: {t:?}");
    assert!(
        panels[0].starts_with("A45 ") && panels[0].ends_with("not converged"),
        "{panels:?}"
    );
    for p in &panels[1..] {
        assert!(p.ends_with(", converged"), "{p}");
    }
    assert!(caption.contains("A45"), "{caption}");
    // Per panel, per input: an ST line (solid, 3 px) over the levels of order >= 1 (2..4).
    let blue = format!(
        "#{:02X}{:02X}{:02X}",
        OKABE_ITO[0].0, OKABE_ITO[0].1, OKABE_ITO[0].2
    );
    let mut lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("stroke")
                .is_some_and(|s| s.eq_ignore_ascii_case(&blue))
        })
        .filter(|n| n.attribute("stroke-width") == Some("3"))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .collect::<Vec<_>>();
    lines.sort_unstable();
    assert_eq!(
        lines,
        [2, 3, 3, 3, 3],
        "the legend's and 4 panels' ST lines of the first input"
    );
}

#[test]
fn one_level_says_it_cannot_be_judged() {
    let (svg, _) = write(1, "conv-fig-one");
    let doc = roxmltree::Document::parse(&svg).expect("SVG parses");
    let t = texts(&doc);
    let n = t
        .iter()
        .filter(|x| x.ends_with("cannot be judged: one level"))
        .count();
    assert_eq!(n, 4, "the four --arteries panels: {t:?}");
}
