//! `pulsescope figures` and the network schematic layout (`preset::layout_for`).

mod common;
use common::{run, text};

use pulsescope::figures::{self, FigureOptions, ImageFormat};
use pulsescope::preset::{self, LayoutSource, PresetError, JOIN_TOLERANCE};
use pulsescope::study::Qoi;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------------
// Layout
// ---------------------------------------------------------------------------------------------

/// Every artery of both 55-artery networks has a polyline of finite points in the unit square,
/// and every daughter starts where its parent ends (within `JOIN_TOLERANCE`, the loader's own
/// rule, re-checked here from the topology so that the test fails if the loader stops checking).
#[test]
fn layout_network55_covers_every_artery_and_joins() {
    for name in ["network55", "network55-paper-beta"] {
        let net = preset::load_builtin(name).expect("builtin").network;
        let layout = preset::layout_for(name).expect("layout");
        assert!(matches!(layout.source, LayoutSource::Fixed(_)), "{name}");
        assert_eq!(layout.segments.len(), 55, "{name}");
        for v in &net.vessels {
            let pts = layout.segment(v.id).expect("every artery has a segment");
            assert!(pts.len() >= 2, "artery {}", v.id);
            for (x, y) in pts {
                assert!(x.is_finite() && y.is_finite(), "artery {}", v.id);
                assert!((0.0..=1.0).contains(x) && (0.0..=1.0).contains(y));
            }
        }
        for j in &net.junctions {
            for &p in &j.incoming {
                let end = *layout.segment(net.vessels[p].id).unwrap().last().unwrap();
                for &d in &j.outgoing {
                    let start = layout.segment(net.vessels[d].id).unwrap()[0];
                    let gap = (start.0 - end.0).hypot(start.1 - end.1);
                    assert!(
                        gap <= JOIN_TOLERANCE,
                        "{} -> {}",
                        net.vessels[p].id,
                        net.vessels[d].id
                    );
                }
            }
        }
    }
}

/// Anatomical plausibility of the fixed layout (front view, patient's right on the viewer's
/// left): the head (internal carotids 12, 16) above the heart (1), the feet (tibials 48, 54)
/// below the aorta's end (41), the right arm (radial 8) left of the midline, the left arm (22)
/// right of it.
#[test]
fn layout_network55_is_anatomical() {
    let l = preset::layout_for("network55").expect("layout");
    let end = |id: u32| *l.segment(id).unwrap().last().unwrap();
    let start = |id: u32| l.segment(id).unwrap()[0];
    assert!(end(12).1 > start(1).1 + 0.2 && end(16).1 > start(1).1 + 0.2);
    assert!(end(48).1 < end(41).1 - 0.3 && end(54).1 < end(41).1 - 0.3);
    assert!(end(8).0 < 0.3 && end(22).0 > 0.7);
    assert!(
        end(54).0 < 0.5 && end(48).0 > 0.5,
        "right leg on the viewer's left"
    );
}

/// Networks without a fixed layout get a generated tree: every vessel, a daughter starts at
/// its parent's end, the root starts at the top.
#[test]
fn layout_generated_for_benchmarks_joins() {
    for name in [
        "boileau-aortic-bifurcation",
        "adan56",
        "boileau-common-carotid",
    ] {
        let net = preset::load_builtin(name).expect("builtin").network;
        let l = preset::layout_for(name).expect("layout");
        assert_eq!(l.source, LayoutSource::Generated, "{name}");
        assert_eq!(l.segments.len(), net.vessels.len());
        assert_eq!(l.segment(net.vessels[net.root].id).unwrap()[0].1, 1.0);
        for j in &net.junctions {
            for &p in &j.incoming {
                let end = *l.segment(net.vessels[p].id).unwrap().last().unwrap();
                for &d in &j.outgoing {
                    let s = l.segment(net.vessels[d].id).unwrap()[0];
                    assert!((s.0 - end.0).hypot(s.1 - end.1) <= JOIN_TOLERANCE, "{name}");
                }
            }
        }
        for (x, y) in l.segments.iter().flat_map(|(_, p)| p.iter()) {
            assert!((0.0..=1.0).contains(x) && (0.0..=1.0).contains(y), "{name}");
        }
    }
}

/// Bad layout files name the file, the field, the value and what is allowed.
#[test]
fn layout_errors_name_field_and_value() {
    let net = preset::load_builtin("network55").expect("builtin").network;
    let err = |text: &str| preset::parse_layout(text, "my-layout.toml", &net).unwrap_err();
    let e =
        err("networks = [\"network55\"]\n[[artery]]\nid = 99\npoints = [[0.1, 0.1], [0.2, 0.2]]\n");
    let msg = e.to_string();
    assert!(
        msg.contains("my-layout.toml") && msg.contains("artery[0].id") && msg.contains("99"),
        "{msg}"
    );
    let e = err("networks = []\n[[artery]]\nid = 1\npoints = [[0.1, 1.5], [0.2, 0.2]]\n");
    assert!(
        matches!(&e, PresetError::Invalid { field, value, .. } if field == "artery[id=1].points[0].y" && value == "1.5"),
        "{e}"
    );
    // A full file with one daughter moved off its parent's end.
    let good = preset::layout_for("network55").unwrap();
    let mut text = String::from("networks = [\"network55\"]\n");
    for (id, pts) in &good.segments {
        let mut pts = pts.clone();
        if *id == 5 {
            pts[0].0 += 0.01;
        }
        let p: Vec<String> = pts.iter().map(|(x, y)| format!("[{x}, {y}]")).collect();
        text.push_str(&format!(
            "[[artery]]\nid = {id}\npoints = [{}]\n",
            p.join(", ")
        ));
    }
    let msg = err(&text).to_string();
    assert!(
        msg.contains("artery[id=5].points[0]") && msg.contains("artery 3"),
        "{msg}"
    );
    // One artery missing.
    let text: String = text
        .split("[[artery]]")
        .filter(|s| !s.contains("id = 55\n"))
        .collect::<Vec<_>>()
        .join("[[artery]]");
    let msg = err(&text).to_string();
    assert!(
        msg.contains("artery[id=55]") && msg.contains("missing"),
        "{msg}"
    );
}

// ---------------------------------------------------------------------------------------------
// `pulsescope figures` on small real studies
// ---------------------------------------------------------------------------------------------

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figures");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// Runs a small coarse inflow study (tests/common: 5 elements/m) once per test binary.
fn study(name: &str, level: usize, quantities: &str) -> PathBuf {
    let dir = tmp(name);
    let _ = std::fs::remove_dir_all(&dir);
    let case = tmp(&format!("{name}.toml"));
    let text_case = common::small_inflow_case(name, level, 3, 3, quantities, 16);
    std::fs::write(&case, text_case).expect("write case");
    let o = run(&[
        "study",
        "--case",
        &case.display().to_string(),
        "--out",
        &dir.display().to_string(),
        "--threads",
        "2",
        "--quiet",
    ]);
    assert!(o.status.success(), "study failed: {}", text(&o.stderr));
    dir
}

/// Level 2 (7 runs), every quantity the figures use.
fn level2() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| study("fig-level2", 2, r#""pp", "ad", "rm", "af""#))
}

/// Level 1 (the centre point only), PP and AF only.
fn level1() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| study("fig-level1", 1, r#""pp", "af""#))
}

fn svg_texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let t: String = n
                .descendants()
                .filter(|t| t.is_text())
                .filter_map(|t| t.text())
                .collect();
            t.trim().to_string()
        })
        .collect()
}

/// Polylines of a colour (`#rrggbb`, as plotters writes strokes) and their point counts.
fn polylines(doc: &roxmltree::Document, colour: &str) -> Vec<usize> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("stroke")
                .is_some_and(|s| s.eq_ignore_ascii_case(colour))
        })
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .collect()
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Arteries on the path from the root to `id` in the network's own topology (the reference
/// the figure's series must follow).
fn path_len(net: &pulsescope::network::Network, id: u32) -> usize {
    let mut v = net.index_of(id).expect("artery");
    let mut n = 1;
    while let pulsescope::network::Start::Junction(j) = net.vessels[v].start {
        v = net.junctions[j].incoming[0];
        n += 1;
    }
    n
}

/// The SVG set of a 7-run study: every file exists and parses as XML, carries its title with
/// the case, network, level and run count; the path figure has one mean polyline per main
/// path with one point per artery of that path, the network map one polyline per artery.
#[test]
fn svg_figure_set_of_a_level2_study() {
    let out = tmp("fig-level2-svg");
    let _ = std::fs::remove_dir_all(&out);
    let opts = FigureOptions {
        out: Some(out.clone()),
        ..FigureOptions::default()
    };
    let w = figures::write_figures(level2(), &opts).expect("figures");
    let stems: Vec<&str> = w.figures.iter().map(|f| f.file.as_str()).collect();
    for want in [
        "path_pp.svg",
        "path_af.svg",
        "sobol_pp.svg",
        "pies_pp.svg",
        "conditional_pp_T.svg",
        "conditional_pp_Qmean.svg",
        "conditional_pp_Qmax.svg",
        "correlation_pp.svg",
        "groups.svg",
        "network_pp_mean.svg",
        "network_pp_std.svg",
        "network_pp_S_T.svg",
        "network_pp_dominant.svg",
    ] {
        assert!(stems.contains(&want), "{want} missing from {stems:?}");
    }
    let index = std::fs::read_to_string(out.join("README.md")).expect("index");
    for f in &w.figures {
        let body = std::fs::read_to_string(out.join(&f.file)).expect("figure file");
        let doc = roxmltree::Document::parse(&body).unwrap_or_else(|e| panic!("{}: {e}", f.file));
        let texts = svg_texts(&doc);
        assert!(
            texts.iter().any(|t| t == &f.title),
            "{}: no title {:?}",
            f.file,
            f.title
        );
        if f.file != "groups.svg" {
            assert!(
                f.title.contains("fig-level2, network55, level 2 (7 runs)"),
                "{}",
                f.title
            );
        }
        assert!(
            index.contains(&format!("]({})", f.file)),
            "index lacks {}",
            f.file
        );
    }
    let net = pulsescope::preset::load_builtin("network55")
        .unwrap()
        .network;
    let path = std::fs::read_to_string(out.join("path_pp.svg")).unwrap();
    let doc = roxmltree::Document::parse(&path).unwrap();
    for (k, id) in [54u32, 22, 8, 12].into_iter().enumerate() {
        let lines = polylines(&doc, &hex(figures::OKABE_ITO[k]));
        let n = path_len(&net, id);
        assert_eq!(
            lines.iter().filter(|&&c| c == n).count(),
            1,
            "path to {id}: {lines:?}"
        );
    }
    // The nominal run: four grey polylines along the same paths.
    let grey: Vec<usize> = polylines(&doc, "#8C8C8C");
    let mut want: Vec<usize> = [54u32, 22, 8, 12]
        .iter()
        .map(|&id| path_len(&net, id))
        .collect();
    want.sort();
    let mut got: Vec<usize> = grey.into_iter().filter(|&c| c > 2).collect();
    got.sort();
    assert_eq!(got, want, "nominal polylines");
    let map = std::fs::read_to_string(out.join("network_pp_mean.svg")).unwrap();
    let doc = roxmltree::Document::parse(&map).unwrap();
    // Arteries are drawn at least 2 px wide; the colour bar's tick marks are 1 px.
    let n_lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("stroke-width")
                .and_then(|w| w.parse::<f64>().ok())
                > Some(1.0)
        })
        .count();
    assert_eq!(n_lines, net.vessels.len());
}

fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).expect("png");
    assert_eq!(
        &b[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: PNG signature",
        path.display()
    );
    assert_eq!(&b[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

/// PNG: the signature and the figure's pixel size (path chart 1600 × 750: two panels, the
/// arm and head paths on their own x range beside the leg's; network map 1000 × 1100, as the
/// figures declare them).
#[test]
fn png_figures_have_signature_and_size() {
    let out = tmp("fig-level2-png");
    let _ = std::fs::remove_dir_all(&out);
    let opts = FigureOptions {
        out: Some(out.clone()),
        format: ImageFormat::Png,
        qoi: Qoi::Rm,
        ..FigureOptions::default()
    };
    let w = figures::write_figures(level2(), &opts).expect("figures");
    assert!(w.figures.iter().all(|f| f.file.ends_with(".png")));
    assert_eq!(png_size(&out.join("path_rm.png")), (1600, 750));
    assert_eq!(png_size(&out.join("network_rm_mean.png")), (1000, 1100));
    for f in &w.figures {
        png_size(&out.join(&f.file));
    }
}

/// A one-run study still renders: titles say level 1, the Sobol' figures say why they are
/// empty, and the group figure shows PP only (the one quantity of the three it keeps).
#[test]
fn level1_study_renders_with_a_note() {
    let out = tmp("fig-level1-svg");
    let _ = std::fs::remove_dir_all(&out);
    let opts = FigureOptions {
        out: Some(out.clone()),
        ..FigureOptions::default()
    };
    let w = figures::write_figures(level1(), &opts).expect("figures");
    for f in &w.figures {
        assert!(f.title.contains("level 1 (1 runs)"), "{}", f.title);
    }
    let sobol = std::fs::read_to_string(out.join("sobol_pp.svg")).unwrap();
    let doc = roxmltree::Document::parse(&sobol).unwrap();
    assert!(svg_texts(&doc)
        .iter()
        .any(|t| t.contains("not enough levels")));
    let pies = std::fs::read_to_string(out.join("pies_pp.svg")).unwrap();
    let doc = roxmltree::Document::parse(&pies).unwrap();
    let notes = svg_texts(&doc)
        .iter()
        .filter(|t| t.contains("not enough levels"))
        .count();
    assert_eq!(notes, 7, "one note per group of network55");
}

/// `--compare`: the group figure shows both studies (legend names them).
#[test]
fn compare_puts_studies_side_by_side() {
    let out = tmp("fig-compare");
    let _ = std::fs::remove_dir_all(&out);
    let opts = FigureOptions {
        out: Some(out.clone()),
        compare: vec![level1().to_path_buf()],
        ..FigureOptions::default()
    };
    figures::write_figures(level2(), &opts).expect("figures");
    let g = std::fs::read_to_string(out.join("groups.svg")).unwrap();
    let doc = roxmltree::Document::parse(&g).unwrap();
    let texts = svg_texts(&doc);
    assert!(
        texts.iter().any(|t| t == "fig-level2 (level 2)"),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t == "fig-level1 (level 1)"),
        "{texts:?}"
    );
}

/// Bad arguments give clear errors (exit code 2) naming the field, the value and what is
/// allowed.
#[test]
fn bad_arguments_are_refused_clearly() {
    let dir = level2().display().to_string();
    let o = run(&["figures", &dir, "--qoi", "xx"]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("xx") && e.contains("pp") && e.contains("ad") && e.contains("rm"),
        "{e}"
    );

    let missing = tmp("no-such-study").display().to_string();
    let o = run(&["figures", &missing]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains(&missing) && e.contains("no such directory"),
        "{e}"
    );

    let o = run(&[
        "figures",
        &dir,
        "--arteries",
        "1,99",
        "--out",
        &tmp("bad").display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("--arteries = 99") && e.contains("network55") && e.contains("55"),
        "{e}"
    );

    let l1 = level1().display().to_string();
    let o = run(&[
        "figures",
        &l1,
        "--qoi",
        "rm",
        "--out",
        &tmp("bad").display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("--qoi = rm") && e.contains("pp, af"), "{e}");
}

/// The attribute `name` of `n` as a number.
fn num(n: roxmltree::Node, name: &str) -> f64 {
    n.attribute(name)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

/// Distance from `p` to the polyline `pts` (pixels).
fn distance_to(p: (f64, f64), pts: &[(f64, f64)]) -> f64 {
    pts.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let l2 = dx * dx + dy * dy;
            let t = if l2 > 0.0 {
                (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

fn points(n: roxmltree::Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap_or("")
        .split_whitespace()
        .filter_map(|p| {
            let (x, y) = p.split_once(',')?;
            Some((x.parse().ok()?, y.parse().ok()?))
        })
        .collect()
}

/// Issue 23's figure items, read from the SVG text: every title sits below the 16-px margin
/// (not on the top edge); each artery id of the network map is off its vessel (its centre
/// farther from the polyline than half the stroke plus 4 px); the path figure's legend names
/// the nominal inputs plainly and the short paths have their own panel.
#[test]
fn titles_margins_labels_and_path_panels() {
    let out = tmp("fig-issue23");
    let _ = std::fs::remove_dir_all(&out);
    let opts = FigureOptions {
        out: Some(out.clone()),
        ..FigureOptions::default()
    };
    let w = figures::write_figures(level2(), &opts).expect("figures");
    for f in &w.figures {
        let body = std::fs::read_to_string(out.join(&f.file)).expect("figure");
        let doc = roxmltree::Document::parse(&body).expect("svg");
        let title = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .find(|n| n.text().map(str::trim) == Some(f.title.as_str()))
            .unwrap_or_else(|| panic!("{}: no title", f.file));
        assert!(
            num(title, "y") >= 16.0,
            "{}: title at y = {}",
            f.file,
            num(title, "y")
        );
    }
    let body = std::fs::read_to_string(out.join("path_pp.svg")).expect("path figure");
    assert!(body.contains("nominal inputs") && !body.contains("xi = 0"));
    // The arm and head paths (x up to ~3.5 m: generation <= 7) in their own panel beside the
    // leg's (x up to ~16), not squeezed into its first fifth.
    let doc = roxmltree::Document::parse(&body).expect("svg");
    assert!(
        svg_texts(&doc)
            .iter()
            .any(|t| t == "→ left arm (A22), → right arm (A8), → head (A12)"),
        "no panel of the short paths"
    );

    // Artery ids beside their vessels: each id text follows its polyline.
    let map = std::fs::read_to_string(out.join("network_pp_mean.svg")).expect("map");
    let doc = roxmltree::Document::parse(&map).expect("svg");
    let mut last: Option<(Vec<(f64, f64)>, f64)> = None;
    let mut checked = 0;
    for n in doc.descendants() {
        if n.has_tag_name("polyline") && num(n, "stroke-width") > 1.0 {
            last = Some((points(n), num(n, "stroke-width")));
        } else if n.has_tag_name("text") {
            if let Some((pts, width)) = last.take() {
                let d = distance_to((num(n, "x"), num(n, "y")), &pts);
                assert!(
                    d >= 0.5 * width + 4.0,
                    "id {:?} {d} px from its vessel",
                    n.text()
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 55, "one id per artery");
}

/// The correlation figure's inputs have markers of distinct shapes (per input colour, the
/// outlines relative to their first point differ); `--size` sets every SVG's width and height.
#[test]
fn markers_differ_and_size_sets_every_svg() {
    let out = tmp("fig-markers");
    let _ = std::fs::remove_dir_all(&out);
    let opts = FigureOptions {
        out: Some(out.clone()),
        ..FigureOptions::default()
    };
    figures::write_figures(level2(), &opts).expect("figures");
    let corr = std::fs::read_to_string(out.join("correlation_pp.svg")).expect("correlation");
    let doc = roxmltree::Document::parse(&corr).expect("svg");
    let shapes: Vec<std::collections::BTreeSet<String>> = (0..3)
        .map(|k| {
            let c = hex(figures::OKABE_ITO[k]);
            doc.descendants()
                .filter(|n| n.has_tag_name("polyline") || n.has_tag_name("polygon"))
                .filter(|n| {
                    [n.attribute("stroke"), n.attribute("fill")]
                        .iter()
                        .any(|a| a.is_some_and(|a| a.eq_ignore_ascii_case(&c)))
                })
                .map(|n| {
                    let p = points(n);
                    let (x0, y0) = p.first().copied().unwrap_or((0.0, 0.0));
                    let rel: Vec<String> = p
                        .iter()
                        .map(|(x, y)| format!("{},{}", x - x0, y - y0))
                        .collect();
                    format!("{}:{}", n.tag_name().name(), rel.join(" "))
                })
                .filter(|s| s.len() < 200)
                .collect()
        })
        .collect();
    for a in 0..3 {
        assert!(!shapes[a].is_empty(), "input {a} has markers");
        for b in a + 1..3 {
            assert!(
                shapes[a].is_disjoint(&shapes[b]),
                "inputs {a} and {b} share a marker"
            );
        }
    }

    // --size: every figure that size.
    let sized = tmp("fig-size");
    let _ = std::fs::remove_dir_all(&sized);
    let opts = FigureOptions {
        out: Some(sized.clone()),
        size: Some((800, 600)),
        ..FigureOptions::default()
    };
    let w = figures::write_figures(level2(), &opts).expect("figures");
    for f in &w.figures {
        let body = std::fs::read_to_string(sized.join(&f.file)).expect("figure");
        let doc = roxmltree::Document::parse(&body).expect("svg");
        let svg = doc.root_element();
        assert_eq!(
            (svg.attribute("width"), svg.attribute("height")),
            (Some("800"), Some("600")),
            "{}",
            f.file
        );
    }
}

/// `--size` and `--dpi` through the binary: a PNG of the size asked with its density in the
/// pHYs chunk (300 dpi = 11 811 px/m, rounded); bad values refused (exit 2) naming the option,
/// the value and what is allowed.
#[test]
fn size_and_dpi_options() {
    let dir = level2().display().to_string();
    let out = tmp("fig-dpi");
    let _ = std::fs::remove_dir_all(&out);
    let o = &out.display().to_string();
    let args = [
        "figures", &dir, "--out", o, "--format", "png", "--size", "640x480", "--dpi", "300",
    ];
    let r = run(&args);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let png = out.join("path_pp.png");
    assert_eq!(png_size(&png), (640, 480));
    let b = std::fs::read(&png).expect("png");
    let at = b
        .windows(4)
        .position(|w| w == b"pHYs")
        .expect("a pHYs chunk");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    assert_eq!((be(at + 4), be(at + 8), b[at + 12]), (11_811, 11_811, 1));

    for (bad, needles) in [
        (
            vec!["--size", "0x10"],
            vec!["--size", "0x10", "100 to 10000"],
        ),
        (vec!["--size", "wide"], vec!["--size", "WIDTHxHEIGHT"]),
        (vec!["--dpi", "300"], vec!["--dpi", "300", "--format png"]),
        (
            vec!["--format", "png", "--dpi", "5"],
            vec!["--dpi", "5", "30 to 2400"],
        ),
    ] {
        let mut args = vec!["figures", dir.as_str(), "--out", o];
        args.extend(bad.iter().copied());
        let r = run(&args);
        assert_eq!(r.status.code(), Some(2), "{bad:?}");
        let e = text(&r.stderr);
        for n in needles {
            assert!(e.contains(n), "{bad:?}: `{n}` not in {e}");
        }
    }
}
