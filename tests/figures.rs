//! `pulsescope figures` and the network schematic layout (`preset::layout_for`).

use pulsescope::preset::{self, LayoutSource, PresetError, JOIN_TOLERANCE};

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
