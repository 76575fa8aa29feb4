//! Fuzzed study cases (proptest, fixed seed): the built-in cases with one key set to a wrong
//! type or a bad number, removed, or joined by an unknown key; a network that does not exist;
//! truncated texts and non-UTF-8 bytes in a case file. Parsing and validation only (the case
//! and its network preset are loaded, the KL field decomposed; no solver run).
//!
//! Every case: no panic (caught, and the input printed); a rejection names the file and the
//! key and the value as written (or toml's `line:column` with the offending line); a removed
//! key is named (or its table); a file that is not UTF-8 is refused at its line and column.

#[path = "common/fuzz.rs"]
mod fuzz;

use fuzz::{has_position, key, leaves, no_panic, parent_mut, path_text};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use pulsescope::study::case;

const FILE: &str = "fuzzed-case.toml";

fn bases() -> Vec<(&'static str, toml::Table)> {
    case::BUILTIN
        .iter()
        .map(|n| {
            let text = case::builtin(n).expect("built-in case");
            (*n, toml::from_str(text).expect("a built-in case is TOML"))
        })
        .collect()
}

fn render(t: &toml::Table) -> String {
    toml::to_string(t).expect("a TOML table renders")
}

fn parse(text: &str) -> Result<Option<String>, TestCaseError> {
    let r = no_panic("case::parse", text, || case::parse(text, FILE, None))?;
    Ok(r.err().map(|e| e.to_string()))
}

/// A failed expectation: what, the message, and the mutation (not the whole text: the
/// bases are long; the mutation and the fixed seed reproduce it).
fn check(ok: bool, what: &str, msg: &str, mutation: &str) -> Result<(), TestCaseError> {
    if ok {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{what}\n  message: {msg}\n  mutation: {mutation}"
        )))
    }
}

/// One key set to a wrong type or a bad number (or, for `network`, a preset that is not there).
#[test]
fn fuzz_case_values() {
    let bases = bases();
    let strategy = (
        0..bases.len(),
        any::<prop::sample::Index>(),
        fuzz::bad_value(),
    );
    fuzz::run_all("case values", 1500, &strategy, |(b, at, bad)| {
        let (name, base) = &bases[b];
        let paths = leaves(base);
        let path = &paths[at.index(paths.len())];
        let mut t = base.clone();
        parent_mut(&mut t, path)
            .expect("the leaf's table")
            .insert(key(path).to_string(), bad.value());
        let text = render(&t);
        let mutation = format!("{name}: {} = {bad:?}", path_text(path));
        let Some(msg) = parse(&text)? else {
            return Ok(());
        };
        let k = key(path);
        check(msg.contains(FILE), "no file name", &msg, &mutation)?;
        check(msg.contains(k), &format!("no key `{k}`"), &msg, &mutation)?;
        let shown = bad.renderings();
        check(
            shown.iter().any(|s| msg.contains(s.as_str())),
            &format!("no value (one of {shown:?})"),
            &msg,
            &mutation,
        )
    });
}

/// One key removed, or an unknown key added next to it.
#[test]
fn fuzz_case_missing_and_extra_keys() {
    let bases = bases();
    let strategy = (
        0..bases.len(),
        any::<prop::sample::Index>(),
        any::<bool>(),
        "[a-z][a-z_]{0,8}",
    );
    fuzz::run_all("case keys", 1000, &strategy, |(b, at, remove, extra)| {
        let (name, base) = &bases[b];
        let paths = leaves(base);
        let path = &paths[at.index(paths.len())];
        let mut t = base.clone();
        let table = parent_mut(&mut t, path).expect("the leaf's table");
        let k = key(path).to_string();
        let extra = format!("zz_{extra}");
        if remove {
            table.remove(&k);
        } else {
            table.insert(extra.clone(), toml::Value::Integer(1));
        }
        let text = render(&t);
        let mutation = if remove {
            format!("{name}: without {}", path_text(path))
        } else {
            format!("{name}: {} next to {}", extra, path_text(path))
        };
        let msg = parse(&text)?;
        if remove {
            let Some(msg) = msg else { return Ok(()) };
            check(msg.contains(FILE), "no file name", &msg, &mutation)?;
            let named = msg.contains(&k)
                || path.iter().rev().skip(1).any(|p| msg.contains(p.as_str()))
                || msg.contains("input[");
            check(named, &format!("removed `{k}` not named"), &msg, &mutation)
        } else {
            let Some(msg) = msg else {
                return Err(TestCaseError::fail(format!(
                    "unknown key accepted\n  mutation: {mutation}"
                )));
            };
            check(msg.contains(FILE), "no file name", &msg, &mutation)?;
            check(
                msg.contains(&extra),
                &format!("no key `{extra}`"),
                &msg,
                &text,
            )
        }
    });
}

/// Truncated case files and case files with a non-UTF-8 byte, loaded from disk as
/// `study --case FILE` does.
#[test]
fn fuzz_case_truncated_and_non_utf8() {
    let dir = std::env::temp_dir().join(format!("pulsescope-fuzz-case-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join(FILE);
    let shown = path.display().to_string();
    let texts: Vec<&str> = case::BUILTIN
        .iter()
        .map(|n| case::builtin(n).expect("built-in"))
        .collect();
    let strategy = (
        0..texts.len(),
        any::<prop::sample::Index>(),
        prop_oneof![Just(0xffu8), Just(0xc3), Just(0x80), Just(0xfe)],
        any::<bool>(),
    );
    fuzz::run_all(
        "case truncated / non-UTF-8",
        500,
        &strategy,
        |(b, at, byte, truncate)| {
            let text = texts[b];
            let cut = at.index(text.len());
            let bytes = if truncate {
                text.as_bytes()[..cut].to_vec()
            } else {
                let mut v = text.as_bytes().to_vec();
                v.insert(cut, byte);
                v
            };
            std::fs::write(&path, &bytes).expect("write the fuzzed file");
            let r = no_panic("case::resolve", &shown, || case::resolve(&shown))?;
            let msg = match r {
                Ok(_) if truncate => return Ok(()),
                Ok(_) => {
                    return Err(TestCaseError::fail(format!(
                        "a non-UTF-8 case file was accepted\n  mutation: byte {byte:#x} at {cut}"
                    )))
                }
                Err(e) => e.to_string(),
            };
            let tail = if truncate {
                format!("{}: cut at {cut}", case::BUILTIN[b])
            } else {
                format!("{}: byte {byte:#x} at {cut}", case::BUILTIN[b])
            };
            check(msg.contains(&shown), "no file name", &msg, &tail)?;
            let not_utf8 = std::str::from_utf8(&bytes).is_err();
            if not_utf8 {
                check(
                    has_position(&msg, &shown),
                    "no file:line:column",
                    &msg,
                    &tail,
                )?;
                check(msg.contains("UTF-8"), "no reason (UTF-8)", &msg, &tail)?;
            }
            Ok(())
        },
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bases load, so a failure above is the mutation's.
#[test]
fn fuzz_case_bases_load() {
    for (name, t) in bases() {
        case::parse(&render(&t), FILE, None).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
