//! Shared pieces of the fuzz tests (tests/fuzz_*.rs): the deterministic proptest config,
//! TOML-level mutations, and the checks on error texts.
//!
//! Every fuzz test runs a fixed number of cases from a fixed seed (no persistence file, no
//! shrinking time budget surprises): CI runs exactly the inputs a developer runs.

#![allow(dead_code)]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestRng, TestRunner};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A runner with `cases` cases from a fixed seed; failures are not persisted (the seed makes
/// them reproducible, so no regression file is written or needed).
pub fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        // Shrinking re-runs the property; keep it short, the failing input is printed whole.
        max_shrink_iters: 64,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x5eed_0012),
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[0x12; 32]);
    TestRunner::new_with_rng(config, rng)
}

/// Runs `f`, turning a panic into a test failure that shows the input.
pub fn no_panic<T>(what: &str, input: &str, f: impl FnOnce() -> T) -> Result<T, TestCaseError> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| {
        let msg = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        TestCaseError::fail(format!("{what} panicked ({msg}) on input:\n{input}"))
    })
}

/// A replacement value for a key: wrong types and bad numbers.
#[derive(Clone, Debug)]
pub enum Bad {
    Float(f64),
    Int(i64),
    Str(String),
    Bool(bool),
    EmptyArray,
    Array(Vec<f64>),
    Table,
}

impl Bad {
    pub fn value(&self) -> toml::Value {
        match self {
            Bad::Float(x) => toml::Value::Float(*x),
            Bad::Int(i) => toml::Value::Integer(*i),
            Bad::Str(s) => toml::Value::String(s.clone()),
            Bad::Bool(b) => toml::Value::Boolean(*b),
            Bad::EmptyArray => toml::Value::Array(Vec::new()),
            Bad::Array(xs) => toml::Value::Array(xs.iter().map(|&x| x.into()).collect()),
            Bad::Table => {
                let mut t = toml::Table::new();
                t.insert("x".into(), 1.into());
                toml::Value::Table(t)
            }
        }
    }

    /// The ways an error message may render the value (the validators show numbers plainly
    /// when short, in scientific notation otherwise).
    pub fn renderings(&self) -> Vec<String> {
        match self {
            // As the validators show it, or as written in the TOML text (nan, inf, 1e308).
            Bad::Float(x) => vec![
                format!("{x}"),
                format!("{x:e}"),
                format!("{x:?}"),
                toml::Value::Float(*x).to_string(),
            ],
            Bad::Int(i) => vec![i.to_string(), format!("{:e}", *i as f64)],
            Bad::Str(s) => vec![s.clone()],
            Bad::Bool(b) => vec![b.to_string()],
            // An array is shown as written, or by its length where the length is the fault
            // ("3 values in inflow.table.q_m3_s").
            Bad::EmptyArray => std::iter::once("[]".to_string())
                .chain(counted(0))
                .collect(),
            Bad::Array(xs) => xs
                .iter()
                .map(|x| format!("{x}"))
                .chain(counted(xs.len()))
                .collect(),
            Bad::Table => vec!["table".into(), "map".into(), "{".into()],
        }
    }

    /// Whether the value has the type of a number (so a validator, not serde, judges it).
    pub fn is_number(&self) -> bool {
        matches!(self, Bad::Float(_) | Bad::Int(_))
    }
}

/// How messages count an array's entries.
fn counted(n: usize) -> Vec<String> {
    ["values", "times", "phases", "amplitudes", "positions"]
        .iter()
        .map(|w| format!("{n} {w}"))
        .collect()
}

/// Bad numbers: negative, zero, NaN, infinities, huge, tiny, and some ordinary ones.
pub fn bad_number() -> impl Strategy<Value = Bad> {
    prop_oneof![
        Just(Bad::Float(f64::NAN)),
        Just(Bad::Float(f64::INFINITY)),
        Just(Bad::Float(f64::NEG_INFINITY)),
        Just(Bad::Float(0.0)),
        Just(Bad::Float(-0.0)),
        Just(Bad::Float(1e308)),
        Just(Bad::Float(-1e308)),
        Just(Bad::Float(5e-324)),
        Just(Bad::Int(0)),
        Just(Bad::Int(-1)),
        Just(Bad::Int(i64::MAX)),
        Just(Bad::Int(i64::MIN)),
        Just(Bad::Int(4_294_967_296)),
        (-1e6f64..1e6).prop_map(Bad::Float),
        (-1000i64..1000).prop_map(Bad::Int),
    ]
}

/// Values of the wrong type.
pub fn bad_type() -> impl Strategy<Value = Bad> {
    prop_oneof![
        "[a-z]{0,6}".prop_map(Bad::Str),
        any::<bool>().prop_map(Bad::Bool),
        Just(Bad::EmptyArray),
        proptest::collection::vec(-10.0f64..10.0, 1..4).prop_map(Bad::Array),
        Just(Bad::Table),
    ]
}

pub fn bad_value() -> impl Strategy<Value = Bad> {
    prop_oneof![3 => bad_number(), 2 => bad_type()]
}

/// The error text names the file, and either the line and column of a TOML error or the
/// field: `file:LINE:COLUMN:` or `file: ... field`.
pub fn names_file(msg: &str, file: &str) -> bool {
    msg.contains(file)
}

/// Whether `msg` has `file:LINE:COLUMN:` with numbers >= 1.
pub fn has_position(msg: &str, file: &str) -> bool {
    let Some(at) = msg.find(&format!("{file}:")) else {
        return false;
    };
    let rest = &msg[at + file.len() + 1..];
    let mut parts = rest.splitn(3, ':');
    let ok = |s: Option<&str>| s.is_some_and(|s| s.parse::<usize>().is_ok_and(|n| n >= 1));
    ok(parts.next()) && ok(parts.next())
}

/// All `(table path, key)` leaves of a TOML document whose values are scalars or arrays of
/// scalars; arrays of tables are indexed (`artery[3]`).
pub fn leaves(t: &toml::Table) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    walk(t, &mut Vec::new(), &mut out);
    out
}

fn walk(t: &toml::Table, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    for (k, v) in t {
        path.push(k.clone());
        match v {
            toml::Value::Table(sub) => walk(sub, path, out),
            toml::Value::Array(items)
                if items.iter().all(|i| i.is_table()) && !items.is_empty() =>
            {
                for (i, item) in items.iter().enumerate() {
                    path.push(format!("#{i}"));
                    if let toml::Value::Table(sub) = item {
                        walk(sub, path, out);
                    }
                    path.pop();
                }
            }
            _ => out.push(path.clone()),
        }
        path.pop();
    }
}

/// The table holding the leaf at `path` (all but its last element).
pub fn parent_mut<'a>(t: &'a mut toml::Table, path: &[String]) -> Option<&'a mut toml::Table> {
    let mut cur = t;
    let mut i = 0;
    while i + 1 < path.len() {
        let v = cur.get_mut(&path[i])?;
        cur = match v {
            toml::Value::Table(sub) => sub,
            toml::Value::Array(items) => {
                let n: usize = path.get(i + 1)?.strip_prefix('#')?.parse().ok()?;
                i += 1;
                items.get_mut(n)?.as_table_mut()?
            }
            _ => return None,
        };
        i += 1;
    }
    Some(cur)
}

/// The last element of a path: the key the error should name.
pub fn key(path: &[String]) -> &str {
    path.last().map_or("", String::as_str)
}

/// A path as text for failure messages.
pub fn path_text(path: &[String]) -> String {
    path.join(".")
}

/// Runs `cases` cases of `strategy` through `test`, collecting every failure instead of
/// stopping at the first (so one run lists all kinds of bad messages); fails at the end with
/// the number of failures and the first 12, one per distinct first line.
pub fn run_all<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: &S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let found = std::cell::RefCell::new(Vec::<String>::new());
    let t0 = std::time::Instant::now();
    runner(cases)
        .run(strategy, |v| {
            if let Err(e) = test(v) {
                found.borrow_mut().push(e.to_string());
            }
            Ok(())
        })
        .expect("the property only collects");
    let found = found.into_inner();
    eprintln!(
        "{name}: {cases} cases in {:.2} s, {} failures",
        t0.elapsed().as_secs_f64(),
        found.len()
    );
    if !found.is_empty() {
        let mut seen = std::collections::BTreeSet::new();
        let shown: Vec<&String> = found
            .iter()
            .filter(|f| seen.insert(f.lines().next().unwrap_or("").to_string()))
            .take(12)
            .collect();
        panic!(
            "{name}: {} of {cases} cases failed; the first kinds:\n{}",
            found.len(),
            shown
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join("\n---\n")
        );
    }
}

/// A failed expectation: what, the message, and the mutation (not the whole text: the bases
/// are long; the mutation and the fixed seed reproduce it).
pub fn check(ok: bool, what: &str, msg: &str, mutation: &str) -> Result<(), TestCaseError> {
    if ok {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{what}\n  message: {msg}\n  mutation: {mutation}"
        )))
    }
}

/// A TOML table as text.
pub fn render(t: &toml::Table) -> String {
    toml::to_string(t).expect("a TOML table renders")
}

/// A kind of file to mutate: its name in messages, the files to start from, and its parser
/// (the message of a refusal, if any; a panic fails the case).
pub struct Target<'a> {
    pub file: &'static str,
    pub bases: Vec<(&'static str, toml::Table)>,
    pub parse: &'a dyn Fn(&str) -> Result<Option<String>, TestCaseError>,
}

/// `cases` mutations of one key set to a wrong type or a bad number: a refusal names the
/// file, the key and the value as written, unless `excused(key, message)` (a documented
/// exception, e.g. a broken reference named at the referring field).
pub fn fuzz_values(t: &Target, label: &str, cases: u32, excused: &dyn Fn(&str, &str) -> bool) {
    let strategy = (0..t.bases.len(), any::<prop::sample::Index>(), bad_value());
    run_all(label, cases, &strategy, |(b, at, bad)| {
        let (name, base) = &t.bases[b];
        let paths = leaves(base);
        let path = &paths[at.index(paths.len())];
        let mut table = base.clone();
        parent_mut(&mut table, path)
            .expect("the leaf's table")
            .insert(key(path).to_string(), bad.value());
        let mutation = format!("{name}: {} = {bad:?}", path_text(path));
        let Some(msg) = (t.parse)(&render(&table))? else {
            return Ok(());
        };
        let k = key(path);
        check(msg.contains(t.file), "no file name", &msg, &mutation)?;
        if excused(k, &msg) {
            return Ok(());
        }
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

/// `cases` mutations of one key removed, or an unknown key added next to it: a removed key
/// is named (or, when it was one of several ways to give a value, e.g. an outlet or a
/// stiffness, the field that lacks it now); an unknown key is refused by its name.
pub fn fuzz_keys(t: &Target, label: &str, cases: u32) {
    let strategy = (
        0..t.bases.len(),
        any::<prop::sample::Index>(),
        any::<bool>(),
        "[a-z][a-z_]{0,8}",
    );
    run_all(label, cases, &strategy, |(b, at, remove, extra)| {
        let (name, base) = &t.bases[b];
        let paths = leaves(base);
        let path = &paths[at.index(paths.len())];
        let mut table = base.clone();
        let parent = parent_mut(&mut table, path).expect("the leaf's table");
        let k = key(path).to_string();
        let extra = format!("zz_{extra}");
        if remove {
            parent.remove(&k);
        } else {
            parent.insert(extra.clone(), toml::Value::Integer(1));
        }
        let text = render(&table);
        let msg = (t.parse)(&text)?;
        if remove {
            let mutation = format!("{name}: without {}", path_text(path));
            let Some(msg) = msg else { return Ok(()) };
            check(msg.contains(t.file), "no file name", &msg, &mutation)?;
            let named =
                msg.contains(&k) || path.iter().rev().skip(1).any(|p| msg.contains(p.as_str()));
            check(named, &format!("removed `{k}` not named"), &msg, &mutation)
        } else {
            let mutation = format!("{name}: {} next to {}", extra, path_text(path));
            let Some(msg) = msg else {
                return Err(TestCaseError::fail(format!(
                    "unknown key accepted\n  mutation: {mutation}"
                )));
            };
            check(msg.contains(t.file), "no file name", &msg, &mutation)?;
            check(
                msg.contains(&extra),
                &format!("no key `{extra}`"),
                &msg,
                &text,
            )
        }
    });
}
