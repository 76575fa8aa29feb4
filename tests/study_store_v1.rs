//! A store written before the study core was reorganised (issue 13) stays readable.
//!
//! `tests/data/store_v1/` was written by the main binary of commit c10f432 (store format 1,
//! base64 written by the program's own encoder) with
//!
//! ```text
//! pulsescope study --case tests/data/store_v1_case.toml --out tests/data/store_v1 --threads 1
//! ```
//!
//! (network55, coarse mesh, three inflow inputs, level 2: 7 points, 8 waveform phases). The
//! tests read it with the current program: `report` gives the recorded statistics and those
//! of a fresh run, `study` resumes it (so its case hash still matches), and the waveforms
//! (base64 of little-endian f32, RFC 4648) decode to the fresh run's.

mod common;

use common::{run, text};
use pulsescope::study::{case, store, Study};
use std::path::{Path, PathBuf};

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/store_v1_case.toml");
const STORE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/store_v1");

/// A fresh, empty directory under the test temp dir.
fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study_store_v1");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

/// A copy of the committed store (the tests never write into `tests/data`).
fn old_store(name: &str) -> PathBuf {
    let dst = tmp(name);
    std::fs::create_dir_all(&dst).expect("copy dir");
    for e in std::fs::read_dir(STORE).expect("tests/data/store_v1") {
        let e = e.expect("entry");
        std::fs::copy(e.path(), dst.join(e.file_name())).expect("copy");
    }
    dst
}

fn report_json(dir: &Path) -> serde_json::Value {
    let o = run(&["report", &dir.display().to_string(), "--format", "json"]);
    assert!(o.status.success(), "report failed: {}", text(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("report JSON")
}

/// The report row of quantity `qoi` at the artery with user id `id`.
fn row<'a>(report: &'a serde_json::Value, id: u64, qoi: &str) -> &'a serde_json::Value {
    report["statistics"]["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .find(|r| r["scope"] == "artery" && r["id"] == id && r["qoi"] == qoi)
        .unwrap_or_else(|| panic!("no row for artery {id} {qoi}"))
}

/// `a` and `b` agree to `rel` of the larger, or of 1 when both are smaller (the report's
/// numbers are in mmHg, percent or dimensionless, all of order 1-100; near-zero ones such as
/// small correlations or the level-to-level changes, differences of near-equal statistics,
/// would otherwise amplify round-off).
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1.0)
}

/// Every number of `a` and `b` (same shape) agrees to `rel`; strings and the rest are equal.
fn assert_same_numbers(a: &serde_json::Value, b: &serde_json::Value, rel: f64, at: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().expect("f64"), y.as_f64().expect("f64"));
            assert!(close(x, y, rel), "{at}: {x} vs {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: lengths");
            for (k, (u, v)) in x.iter().zip(y).enumerate() {
                assert_same_numbers(u, v, rel, &format!("{at}[{k}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let kx: Vec<_> = x.keys().collect();
            let ky: Vec<_> = y.keys().collect();
            assert_eq!(kx, ky, "{at}: keys");
            for (k, u) in x {
                assert_same_numbers(u, &y[k], rel, &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// The case hash and study id written into the old store are what the program computes today
/// (FNV-1a 64 of the case text; of the text and `\nlevel=2` for the id).
#[test]
fn the_old_store_hashes_are_reproduced() {
    let case = case::resolve(CASE).expect("case");
    assert_eq!(format!("{:016x}", case.hash), "0a6584670a4f0d67");
    let manifest = store::read_manifest(Path::new(STORE)).expect("manifest");
    assert_eq!(manifest.format, 1);
    assert_eq!(manifest.case_hash, format!("{:016x}", case.hash));
    assert_eq!(manifest.case_text, case.text);
    let study = Study::new(case, None).expect("study");
    assert_eq!(study.id.to_string(), "27fb91f6232db4d4");
}

/// `report` on the old store gives the numbers recorded when it was written.
#[test]
fn the_old_store_reports_the_recorded_statistics() {
    let dir = old_store("report");
    let r = report_json(&dir);
    assert_eq!(r["study"], "27fb91f6232db4d4");
    assert_eq!(r["target_level"], 2);
    assert_eq!(r["samples"]["records"], 7);
    assert_eq!(r["samples"]["ok"], 7);
    assert_eq!(r["samples"]["torn_discarded"], 0);
    assert_eq!(r["statistics"]["level"], 2);
    assert_eq!(r["statistics"]["order"], 1);
    // Ascending aorta (artery 1), in report units (mmHg for pressures, percent for AD: the
    // recorded report printed AD as a fraction, 0.1322381896141548 ± 0.011987943345518105,
    // so the percentages are those times 100; the stored SI values are unchanged).
    let recorded = [
        ("p_mean", 91.15225810396743, 5.146300532119107),
        ("pp", 16.67385885834217, 1.3599860838529425),
        ("ad", 13.22381896141548, 1.1987943345518105),
        ("rm", 0.6894047178496886, 0.07371898603347969),
        ("af", 0.8017547006206915, 0.06336318282362897),
    ];
    for (qoi, mean, std) in recorded {
        let x = row(&r, 1, qoi);
        let unit = if qoi == "ad" {
            "%"
        } else if qoi.starts_with('p') {
            "mmHg"
        } else {
            "1"
        };
        assert_eq!(x["unit"], unit, "{qoi}");
        let (m, s) = (
            x["mean"].as_f64().expect("mean"),
            x["std"].as_f64().expect("std"),
        );
        assert!(close(m, mean, 1e-12), "{qoi} mean {m} vs recorded {mean}");
        assert!(close(s, std, 1e-12), "{qoi} std {s} vs recorded {std}");
    }
    let first = &row(&r, 1, "pp")["first"];
    assert_eq!(first[0][0], "T");
    assert!(close(
        first[0][1].as_f64().expect("S1_T"),
        0.780781091722143,
        1e-12
    ));
}

/// A fresh run of the same case gives the old store's statistics, and its waveforms decode to
/// the old store's (same base64 text format; the values agree to f32 rounding). The old store
/// was run cold (before warm starts), so the fresh run is too (`--cold`): warm-started samples
/// would agree only within the periodic tolerance. Statistics to 1e-9: the junction and
/// outlet Newton solves now iterate in A^(1/4) (issue 10), which moves results at their
/// convergence level (~1e-11 relative), far below this.
#[test]
fn a_fresh_run_matches_the_old_store() {
    let old = old_store("fresh-old");
    let fresh = tmp("fresh-new");
    let o = run(&[
        "study",
        "--case",
        CASE,
        "--out",
        &fresh.display().to_string(),
        "--threads",
        "2",
        "--quiet",
        "--cold",
    ]);
    assert!(o.status.success(), "study failed: {}", text(&o.stderr));
    let (a, b) = (report_json(&old), report_json(&fresh));
    assert_eq!(a["study"], b["study"]);
    assert_same_numbers(&a["levels"], &b["levels"], 0.0, "levels");
    assert_same_numbers(&a["statistics"], &b["statistics"], 1e-9, "statistics");

    let (old_recs, _) = store::read_records(&old).expect("old records");
    let (new_recs, _) = store::read_records(&fresh).expect("new records");
    assert_eq!(old_recs.len(), 7);
    assert_eq!(new_recs.len(), 7);
    for r in &old_recs {
        let n = new_recs.iter().find(|n| n.key == r.key).expect("same keys");
        let (wo, wn) = (
            &r.output().expect("ok").waveforms,
            &n.output().expect("ok").waveforms,
        );
        assert_eq!(wo.samples_per_cycle, 8);
        assert_eq!(wo.p.len(), 55 * 8, "{}", r.key);
        assert_eq!((wo.q.len(), wo.a.len()), (55 * 8, 55 * 8), "{}", r.key);
        // Pressures of a few kPa up to ~20 kPa.
        assert!(wo.p.iter().all(|&p| p.is_finite() && p > 1e3 && p < 3e4));
        for (x, y) in [(&wo.p, &wn.p), (&wo.q, &wn.q), (&wo.a, &wn.a)] {
            let scale = x.iter().fold(0.0f32, |m, v| m.max(v.abs()));
            for (u, v) in x.iter().zip(y.iter()) {
                assert!((u - v).abs() <= 1e-5 * scale, "{}: {u} vs {v}", r.key);
            }
        }
    }
}

/// `study` with the same case on the old store resumes it: the hash matches, nothing runs.
#[test]
fn the_old_store_resumes() {
    let dir = old_store("resume");
    let o = run(&[
        "study",
        "--case",
        CASE,
        "--out",
        &dir.display().to_string(),
        "--threads",
        "1",
        "--quiet",
    ]);
    let out = text(&o.stdout);
    assert!(
        o.status.success(),
        "study failed: {out}\n{}",
        text(&o.stderr)
    );
    assert!(out.contains("ran 0 samples"), "{out}");
    assert!(out.contains("(7 resumed)"), "{out}");
}

/// The old store resumed to a higher level: its records have no state, so they are no donors
/// and the new points start cold (without a refusal: there is nothing to refuse); the new
/// records carry states.
#[test]
fn the_old_store_resumes_to_a_higher_level_cold() {
    let dir = old_store("resume-higher");
    let o = run(&[
        "study",
        "--case",
        CASE,
        "--out",
        &dir.display().to_string(),
        "--level",
        "3",
        "--threads",
        "2",
        "--quiet",
    ]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{out}\n{}", text(&o.stderr));
    assert!(
        out.contains("ran 24 samples") && out.contains("(7 resumed)"),
        "{out}"
    );
    assert!(out.contains("0 of 24 samples warm-started"), "{out}");
    let (recs, _) = store::read_records(&dir).expect("records");
    assert_eq!(recs.len(), 31);
    for r in &recs {
        let o = r.output().expect("ok");
        assert!(
            o.warm_from.is_none() && o.warm_refused.is_none(),
            "{}",
            r.key
        );
        assert_eq!(o.state.is_some(), r.level == 3, "{}", r.key);
    }
}

/// FNV-1a 64 (the case and study hashes) against the published test vectors of the FNV
/// reference test suite (L. C. Noll, `test_fnv.c`, http://www.isthe.com/chongo/tech/comp/fnv/),
/// reproduced in Fowler, Noll, Vo, Eastlake & Hansen, "The FNV Non-Cryptographic Hash
/// Algorithm", IETF draft-eastlake-fnv. The offset basis is the hash of "" (14695981039346656037);
/// the code is FNV-1a (xor the byte, then multiply by the prime 2^40 + 2^8 + 0xb3).
#[test]
fn fnv1a64_matches_the_published_vectors() {
    let vectors: [(&str, u64); 3] = [
        ("", 0xcbf2_9ce4_8422_2325),
        ("a", 0xaf63_dc4c_8601_ec8c),
        ("foobar", 0x8594_4171_f739_67e8),
    ];
    for (s, h) in vectors {
        assert_eq!(case::fnv1a64(s.as_bytes()), h, "FNV-1a 64 of {s:?}");
    }
}
