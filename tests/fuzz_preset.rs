//! Fuzzed network presets (proptest, fixed seed): the built-in presets with one key set to a
//! wrong type or a bad number, removed, or joined by an unknown key; broken topologies (cycles,
//! dangling daughters and parents, duplicate ids); truncated texts and non-UTF-8 bytes in a
//! file. Parsing and validation only, no solver run.
//!
//! Every case: no panic (caught, and the input printed), and a rejection names the file and
//! - for a changed value: the key and the value as written (e.g. `artery[id=3].length_m = -1`,
//!   or toml's `line:column` with the offending line);
//! - for a removed key: the file and the key, or the table that is now incomplete;
//! - for an unknown key: the key;
//! - for a broken topology: the field (`parent`, `daughters`, `id`, `sn`/`tn`) and the value;
//! - for a truncated text or non-UTF-8 bytes: the file with the line and column.

#[path = "common/fuzz.rs"]
mod fuzz;

use fuzz::{check, has_position, no_panic, render};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use pulsescope::preset;

const FILE: &str = "fuzzed-preset.toml";

/// The keys of the topology.
const TOPOLOGY_KEYS: &[&str] = &["id", "parent", "daughters", "sn", "tn", "inlet_node"];

/// A changed id or node number can break another artery's reference: the error then names
/// that reference (`artery[id=1].daughters = 2: no artery has this id`).
fn topology_excuse(k: &str, msg: &str) -> bool {
    TOPOLOGY_KEYS.contains(&k) && TOPOLOGY_KEYS.iter().any(|t| msg.contains(t))
}

/// The presets to mutate: both topology styles, all inflow kinds, all stiffness forms.
fn bases() -> Vec<(&'static str, toml::Table)> {
    ["network55", "stent", "adan56", "boileau-aortic-bifurcation"]
        .iter()
        .map(|n| {
            let text = preset::builtin(n).expect("built-in preset");
            (*n, toml::from_str(text).expect("a built-in preset is TOML"))
        })
        .collect()
}

/// Parses `text`, failing the case on a panic; the message of a rejection, if any.
fn parse(text: &str) -> Result<Option<String>, TestCaseError> {
    let r = no_panic("preset::parse", text, || preset::parse(text, FILE))?;
    Ok(r.err().map(|e| e.to_string()))
}

/// The preset files to mutate, with their parser.
fn target() -> fuzz::Target<'static> {
    fuzz::Target {
        file: FILE,
        bases: bases(),
        parse: &parse,
    }
}

/// One key set to a wrong type or a bad number.
#[test]
fn fuzz_preset_values() {
    fuzz::fuzz_values(&target(), "preset values", 2500, &topology_excuse);
}

/// One key removed, or an unknown key added next to it.
#[test]
fn fuzz_preset_missing_and_extra_keys() {
    fuzz::fuzz_keys(&target(), "preset keys", 1500);
}

/// Topology breakages of the tree-style network55 and the node-style adan56.
#[derive(Clone, Debug)]
enum Topo {
    /// A daughter id no artery has.
    DanglingDaughter { artery: usize, id: i64 },
    /// A parent id no artery has.
    DanglingParent { artery: usize, id: i64 },
    /// The root's parent set to one of its descendants: a cycle.
    Cycle { artery: usize },
    /// An artery that is its own parent.
    SelfParent { artery: usize },
    /// Two arteries with one id.
    DuplicateId { a: usize, b: usize },
    /// A node-style vessel whose end node is its start node, or another vessel's start.
    NodeLoop { artery: usize, other: usize },
    /// No arteries at all.
    Empty,
}

fn topo() -> impl Strategy<Value = Topo> {
    let idx = 0usize..55;
    let id = prop_oneof![
        Just(0i64),
        Just(999),
        Just(56),
        Just(-1),
        Just(4_294_967_296)
    ];
    prop_oneof![
        (idx.clone(), id.clone()).prop_map(|(artery, id)| Topo::DanglingDaughter { artery, id }),
        (1usize..55, id).prop_map(|(artery, id)| Topo::DanglingParent { artery, id }),
        (1usize..55).prop_map(|artery| Topo::Cycle { artery }),
        idx.clone().prop_map(|artery| Topo::SelfParent { artery }),
        (idx.clone(), idx.clone()).prop_map(|(a, b)| Topo::DuplicateId { a, b }),
        (idx.clone(), idx).prop_map(|(artery, other)| Topo::NodeLoop { artery, other }),
        Just(Topo::Empty),
    ]
}

fn arteries(t: &mut toml::Table) -> &mut Vec<toml::Value> {
    t.get_mut("artery")
        .and_then(|a| a.as_array_mut())
        .expect("an artery array")
}

fn get_int(a: &toml::Value, k: &str) -> Option<i64> {
    a.get(k).and_then(toml::Value::as_integer)
}

/// Applies `m`; the key and value the error must name (`None`: any topology field).
fn break_topology(t: &mut toml::Table, m: &Topo) -> Option<(&'static str, String)> {
    let node_style = arteries(t)[0].get("sn").is_some();
    let list = arteries(t);
    let n = list.len();
    let set = |a: &mut toml::Value, k: &str, v: toml::Value| {
        if let Some(t) = a.as_table_mut() {
            t.insert(k.to_string(), v);
        }
    };
    match *m {
        Topo::DanglingDaughter { artery, id } if !node_style => {
            let a = &mut list[artery % n];
            set(a, "daughters", toml::Value::Array(vec![id.into()]));
            Some(("daughters", id.to_string()))
        }
        Topo::DanglingParent { artery, id } if !node_style => {
            let a = &mut list[artery % n];
            set(a, "parent", id.into());
            Some(("parent", id.to_string()))
        }
        Topo::Cycle { artery } if !node_style => {
            let leaf = get_int(&list[artery % n], "id")?;
            set(&mut list[0], "parent", leaf.into());
            None
        }
        Topo::SelfParent { artery } if !node_style => {
            let a = &mut list[artery % n];
            let id = get_int(a, "id")?;
            set(a, "parent", id.into());
            Some(("parent", id.to_string()))
        }
        Topo::DuplicateId { a, b } if a % n != b % n => {
            let id = get_int(&list[a % n], "id")?;
            set(&mut list[b % n], "id", id.into());
            Some(("id", id.to_string()))
        }
        Topo::NodeLoop { artery, other } if node_style => {
            let start = get_int(&list[other % n], "sn")?;
            set(&mut list[artery % n], "tn", start.into());
            None
        }
        Topo::Empty => {
            list.clear();
            // Nothing to name but the table that is now missing.
            Some(("artery", "artery".into()))
        }
        _ => None,
    }
}

#[test]
fn fuzz_preset_topology() {
    let all = bases();
    let bases: Vec<_> = all
        .iter()
        .filter(|(n, _)| matches!(*n, "network55" | "adan56"))
        .collect();
    fuzz::run_all(
        "preset topology",
        800,
        &(0..bases.len(), topo()),
        |(b, m)| {
            let mut t = bases[b].1.clone();
            let expect = break_topology(&mut t, &m);
            let text = render(&t);
            let mutation = format!("{}: {m:?}", bases[b].0);
            let Some(msg) = parse(&text)? else {
                // A node loop onto another vessel's start can still be a valid tree only if
                // nothing changed; every other breakage must be refused.
                let unchanged = text == render(&bases[b].1);
                return if unchanged || matches!(m, Topo::NodeLoop { .. }) {
                    Ok(())
                } else {
                    Err(TestCaseError::fail(format!(
                        "accepted\n  mutation: {mutation}"
                    )))
                };
            };
            check(msg.contains(FILE), "no file name", &msg, &mutation)?;
            match expect {
                Some((k, v)) => {
                    check(
                        msg.contains(k),
                        &format!("{m:?}: no `{k}`"),
                        &msg,
                        &mutation,
                    )?;
                    check(
                        msg.contains(&v),
                        &format!("{m:?}: no `{v}`"),
                        &msg,
                        &mutation,
                    )
                }
                None => check(
                    ["parent", "daughters", "sn", "tn", "inlet", "id"]
                        .iter()
                        .any(|k| msg.contains(k)),
                    &format!("{m:?}: no topology field"),
                    &msg,
                    &text,
                ),
            }
        },
    );
}

/// Truncated texts (parsed from memory) and files with a non-UTF-8 byte (loaded from disk).
#[test]
fn fuzz_preset_truncated_and_non_utf8() {
    let dir = std::env::temp_dir().join(format!("pulsescope-fuzz-preset-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join(FILE);
    let shown = path.display().to_string();
    let texts: Vec<&str> = ["network55", "stent", "adan56"]
        .iter()
        .map(|n| preset::builtin(n).expect("built-in"))
        .collect();
    let strategy = (
        0..texts.len(),
        any::<prop::sample::Index>(),
        prop_oneof![Just(0xffu8), Just(0xc3), Just(0x80), Just(0xfe)],
        any::<bool>(),
    );
    fuzz::run_all(
        "preset truncated / non-UTF-8",
        600,
        &strategy,
        |(b, at, byte, truncate)| {
            let text = texts[b];
            let cut = at.index(text.len());
            if truncate {
                // Cut at a char boundary (the presets are ASCII, but stay safe).
                let cut = (0..=cut)
                    .rev()
                    .find(|&i| text.is_char_boundary(i))
                    .unwrap_or(0);
                let t = &text[..cut];
                let Some(msg) = parse(t)? else {
                    return Ok(());
                };
                let tail: String = t
                    .chars()
                    .rev()
                    .take(80)
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect();
                check(
                    msg.contains(FILE),
                    "no file name",
                    &msg,
                    &format!("cut at {cut}: ...{tail}"),
                )
            } else {
                let mut bytes = text.as_bytes().to_vec();
                bytes.insert(cut, byte);
                std::fs::write(&path, &bytes).expect("write the fuzzed file");
                let r = no_panic("preset::load", &shown, || preset::load(&path))?;
                let msg = match r {
                    Ok(_) => {
                        return Err(TestCaseError::fail(format!(
                            "non-UTF-8 file accepted\n  mutation: byte {byte:#x} at {cut}"
                        )))
                    }
                    Err(e) => e.to_string(),
                };
                // The line and column of the byte (1-based; columns count characters).
                let before = String::from_utf8_lossy(&bytes[..cut]);
                let line = before.matches('\n').count() + 1;
                let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                check(
                    has_position(&msg, &shown)
                        && msg.contains(&format!("{shown}:{line}:{column}:")),
                    &format!("no file:{line}:{column}"),
                    &msg,
                    &format!("byte {byte:#x} at {cut}"),
                )?;
                check(
                    msg.contains("UTF-8"),
                    "no reason (UTF-8)",
                    &msg,
                    &format!("byte {byte:#x} at {cut}"),
                )
            }
        },
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The mutated texts are valid TOML of a built-in preset unless mutated: the bases load
/// (so a failure above is the mutation's, not the base's).
#[test]
fn fuzz_bases_load() {
    for (name, t) in bases() {
        preset::parse(&render(&t), FILE).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
