//! A damaged store is read without a panic and without a silently wrong statistic (issue 24):
//! one fixture per kind of damage, made from a finished study, read back through `report`
//! (and `study` resuming it, `predict`, `figures`, the follower where they matter).
//!
//! The reference study is the small inflow case (network55 on a coarse mesh, three inputs,
//! level 2: 7 points) run once per test binary; each test damages a copy.

mod common;

use common::{run, text};
use pulsescope::study::{case, store, Study};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn case_text(name: &str, half_width_t: f64) -> String {
    common::small_inflow_case(name, 2, 3, 1, r#""p_mean", "pp", "ad", "rm", "af""#, 8).replace(
        "half_width_percent = 20.0",
        &format!("half_width_percent = {half_width_t:.1}"),
    )
}

fn root() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("store_integrity");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The case file of the reference study.
fn case_file() -> PathBuf {
    let p = root().join("integrity.toml");
    std::fs::write(&p, case_text("integrity", 20.0)).expect("case file");
    p
}

fn study_cmd(case: &Path, dir: &Path) -> std::process::Output {
    run(&[
        "study",
        "--case",
        &case.display().to_string(),
        "--out",
        &dir.display().to_string(),
        "--threads",
        "2",
        "--quiet",
    ])
}

/// The finished reference study (run once).
fn reference() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = root().join("reference");
        let _ = std::fs::remove_dir_all(&dir);
        let o = study_cmd(&case_file(), &dir);
        assert!(o.status.success(), "{}", text(&o.stderr));
        dir
    })
}

/// A copy of the reference study to damage.
fn copy(name: &str) -> PathBuf {
    let src = reference();
    let dst = root().join(name);
    let _ = std::fs::remove_dir_all(&dst);
    std::fs::create_dir_all(&dst).expect("dir");
    for e in std::fs::read_dir(src).expect("reference") {
        let e = e.expect("entry");
        std::fs::copy(e.path(), dst.join(e.file_name())).expect("copy");
    }
    dst
}

fn records(dir: &Path) -> PathBuf {
    dir.join("samples.jsonl")
}

fn lines(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(records(dir))
        .expect("records")
        .lines()
        .map(str::to_string)
        .collect()
}

fn write_lines(path: &Path, lines: &[String]) {
    std::fs::write(path, lines.join("\n") + "\n").expect("write records");
}

/// A line without its checksum field (as an earlier version wrote it).
fn unsealed(line: &str) -> String {
    let at = line.rfind(",\"checksum\":").expect("a checksum");
    format!("{}}}", &line[..at])
}

/// Every line of the record file without its checksum (an old-style store, whose records
/// are checked against the study only).
fn unseal_all(dir: &Path) -> Vec<String> {
    let l: Vec<String> = lines(dir).iter().map(|l| unsealed(l)).collect();
    write_lines(&records(dir), &l);
    l
}

/// Line `i` with `edit` applied to its JSON (the checksum is then stale unless removed).
fn edited(line: &str, edit: impl FnOnce(&mut Value)) -> String {
    let mut v: Value = serde_json::from_str(line).expect("json");
    edit(&mut v);
    serde_json::to_string(&v).expect("json")
}

fn report_json(dir: &Path) -> Value {
    let o = run(&["report", &dir.display().to_string(), "--format", "json"]);
    assert!(o.status.success(), "report failed: {}", text(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("report JSON")
}

fn report_table(dir: &Path) -> String {
    let o = run(&["report", &dir.display().to_string()]);
    assert!(o.status.success(), "report failed: {}", text(&o.stderr));
    text(&o.stdout)
}

/// The index of the PP quantity in a record's `quantities`.
fn pp(v: &mut Value) -> &mut Vec<Value> {
    v["quantities"]
        .as_array_mut()
        .expect("quantities")
        .iter_mut()
        .find(|q| q["qoi"] == "pp")
        .expect("pp")["values"]
        .as_array_mut()
        .expect("values")
}

/// The report of a damaged copy names the bad record (file, line, key, what is wrong), leaves
/// it out of the statistics (level 2 is then incomplete), and a resume runs its point again
/// to the reference statistics.
fn rejected_then_resumed(name: &str, damage: impl FnOnce(&Path, &mut Vec<String>), why: &str) {
    let dir = copy(name);
    let mut l = lines(&dir);
    let key = serde_json::from_str::<Value>(&l[3]).expect("json")["key"]
        .as_str()
        .expect("key")
        .to_string();
    damage(&dir, &mut l);
    write_lines(&records(&dir), &l);
    let r = report_json(&dir);
    let rej = &r["samples"]["rejected"];
    assert_eq!(rej.as_array().map(Vec::len), Some(1), "{rej}");
    assert_eq!(rej[0]["at"]["line"], 4, "{rej}");
    assert!(
        rej[0]["at"]["file"]
            .as_str()
            .is_some_and(|f| f.ends_with("samples.jsonl")),
        "{rej}"
    );
    assert_eq!(rej[0]["key"], key.as_str(), "{rej}");
    assert!(
        rej[0]["reason"].as_str().is_some_and(|m| m.contains(why)),
        "{rej}"
    );
    assert_eq!(r["samples"]["records"], 6);
    assert_eq!(
        r["statistics"]["level"], 1,
        "the damaged level-2 record was used"
    );
    let table = report_table(&dir);
    assert!(
        table.contains("1 records rejected") && table.contains(&format!("(key {key})")),
        "{table}"
    );
    let o = study_cmd(&case_file(), &dir);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{out}{}", text(&o.stderr));
    assert!(
        out.contains("ran 1 samples") && out.contains("(6 resumed)"),
        "{out}"
    );
    let (again, reference) = (report_json(&dir), report_json(reference()));
    assert_eq!(again["statistics"], reference["statistics"]);
    assert_eq!(again["samples"]["rejected"][0]["superseded"], true);
}

#[test]
fn a_record_with_one_value_too_many_is_rejected_and_run_again() {
    rejected_then_resumed(
        "56-values",
        |d, l| {
            *l = unseal_all(d);
            l[3] = edited(&l[3], |v| pp(v).push(Value::from(2000.0)));
        },
        "56 values of pp, the network has 55 arteries",
    );
}

#[test]
fn a_record_with_one_value_short_is_rejected_without_a_panic() {
    rejected_then_resumed(
        "54-values",
        |d, l| {
            *l = unseal_all(d);
            l[3] = edited(&l[3], |v| {
                pp(v).pop();
            });
        },
        "54 values of pp",
    );
}

#[test]
fn an_implausible_value_is_rejected() {
    rejected_then_resumed(
        "1e308",
        |d, l| {
            *l = unseal_all(d);
            l[3] = edited(&l[3], |v| pp(v)[0] = Value::from(1e308));
        },
        "pp at artery 1 = 1e308 Pa is outside the plausible range",
    );
}

/// A flipped digit of a PP value inside the plausible range: only the checksum sees it.
#[test]
fn a_flipped_digit_fails_the_checksum() {
    rejected_then_resumed(
        "flipped-digit",
        |_, l| {
            let at = l[3].find("\"values\":[").expect("values") + 10;
            let b = unsafe_flip(&l[3], at);
            l[3] = b;
        },
        "checksum",
    );
}

/// The first digit from byte `at` on, changed to another digit.
fn unsafe_flip(line: &str, at: usize) -> String {
    let mut b = line.as_bytes().to_vec();
    let k = at
        + b[at..]
            .iter()
            .position(u8::is_ascii_digit)
            .expect("a digit");
    b[k] = if b[k] == b'9' { b'1' } else { b[k] + 1 };
    String::from_utf8(b).expect("utf-8")
}

/// A changed character of a base64 waveform: the checksum sees it (statistics do not
/// decode waveforms), and the full records skip it too.
#[test]
fn a_damaged_waveform_fails_the_checksum() {
    rejected_then_resumed(
        "waveform",
        |_, l| {
            let at = l[3].find("\"p\":\"").expect("waveform") + 5;
            let mut b = l[3].clone().into_bytes();
            b[at] = if b[at] == b'A' { b'B' } else { b'A' };
            l[3] = String::from_utf8(b).expect("utf-8");
        },
        "checksum",
    );
}

/// A changed character of a stored warm-start state: rejected, so never a donor.
#[test]
fn a_damaged_state_fails_the_checksum() {
    let dir = copy("state");
    let mut l = lines(&dir);
    let at = l[0].find("\"y\":\"").expect("state") + 5;
    let mut b = l[0].clone().into_bytes();
    b[at] = if b[at] == b'A' { b'B' } else { b'A' };
    l[0] = String::from_utf8(b).expect("utf-8");
    write_lines(&records(&dir), &l);
    let (_, rep) = store::read_records(&dir).expect("records");
    assert_eq!(rep.rejected.len(), 1, "{rep:?}");
    assert!(rep.rejected[0].reason.contains("checksum"), "{rep:?}");
}

/// A record without a checksum after records with one in the same file (a damaged checksum
/// field) is rejected; an old store without any is read, and said to be unchecked.
#[test]
fn a_missing_checksum_is_rejected_where_others_have_one_and_counted_in_old_stores() {
    let dir = copy("no-checksum");
    let mut l = lines(&dir);
    l[3] = unsealed(&l[3]);
    write_lines(&records(&dir), &l);
    let r = report_json(&dir);
    assert!(
        r["samples"]["rejected"][0]["reason"]
            .as_str()
            .is_some_and(|m| m.contains("no checksum")),
        "{}",
        r["samples"]
    );
    let old = copy("old-style");
    unseal_all(&old);
    let r = report_json(&old);
    assert_eq!(r["samples"]["unchecked"], 7);
    assert_eq!(r["samples"]["rejected"].as_array().map(Vec::len), Some(0));
    assert_eq!(r["statistics"], report_json(reference())["statistics"]);
    assert!(report_table(&old).contains("7 records without a checksum"));
}

/// Two records of a key: the same content is a plain duplicate; other content is reported
/// with both places, and the first is used (its statistics are the reference's).
#[test]
fn duplicate_keys_with_different_content_are_reported() {
    let dir = copy("duplicates");
    let l = unseal_all(&dir);
    let other = edited(&l[3], |v| pp(v)[0] = Value::from(3000.0));
    write_lines(&dir.join("samples_x.jsonl"), &[l[2].clone(), other]);
    let r = report_json(&dir);
    let s = &r["samples"];
    assert_eq!(s["duplicates_skipped"], 1, "{s}");
    let c = &s["conflicts"];
    assert_eq!(c.as_array().map(Vec::len), Some(1), "{s}");
    assert_eq!(c[0]["used"]["line"], 4);
    assert!(c[0]["other"]["file"]
        .as_str()
        .is_some_and(|f| f.ends_with("samples_x.jsonl")));
    assert_eq!(r["statistics"], report_json(reference())["statistics"]);
    assert!(report_table(&dir).contains("differ; the first is used"));
}

/// A good record of a point the grid does not have is counted apart, not as a record.
#[test]
fn a_key_outside_the_grid_is_counted_apart() {
    let dir = copy("outside");
    let l = unseal_all(&dir);
    let c = case::resolve(&case_file().display().to_string()).expect("case");
    let (l2, l3) = (
        Study::new(c.clone(), Some(2)).expect("level 2"),
        Study::new(c, Some(3)).expect("level 3"),
    );
    let key = (0..l3.grid.len())
        .map(|k| l3.key_text(k))
        .find(|k| (0..l2.grid.len()).all(|j| l2.key_text(j) != *k))
        .expect("a level-3 key");
    let extra = edited(&l[3], |v| v["key"] = Value::from(key.as_str()));
    let mut all = l.clone();
    all.push(extra);
    write_lines(&records(&dir), &all);
    let r = report_json(&dir);
    assert_eq!(r["samples"]["records"], 7);
    assert_eq!(r["samples"]["outside_grid"], 1);
    assert!(report_table(&dir).contains("1 records of points outside the study's grid"));
}

/// `manifest.json` deleted, then another case with the same inputs (T +-30 % instead of
/// +-20 %) run into the directory: the old records are refused (their case hash is the old
/// one), the new case's points all run, and its statistics are a fresh study's.
#[test]
fn records_of_another_case_are_refused_naming_both_hashes() {
    let dir = copy("other-case");
    std::fs::remove_file(dir.join("manifest.json")).expect("rm manifest");
    let wide = root().join("wide.toml");
    std::fs::write(&wide, case_text("integrity", 30.0)).expect("case");
    let o = study_cmd(&wide, &dir);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert!(o.status.success(), "{err}");
    assert!(out.contains("ran 7 samples"), "{out}");
    let old = case::resolve(&case_file().display().to_string()).expect("case");
    let new = case::resolve(&wide.display().to_string()).expect("case");
    let (old_h, new_h) = (format!("{:016x}", old.hash), format!("{:016x}", new.hash));
    assert!(
        err.contains("7 records rejected") && err.contains(&old_h) && err.contains(&new_h),
        "{err}"
    );
    let fresh = root().join("other-case-fresh");
    let _ = std::fs::remove_dir_all(&fresh);
    assert!(study_cmd(&wide, &fresh).status.success());
    assert_eq!(
        report_json(&dir)["statistics"],
        report_json(&fresh)["statistics"]
    );
}

/// An edited case text under the old hash is refused by `report`, `predict`, `figures` and
/// `study`, each naming both hashes.
#[test]
fn an_edited_manifest_is_refused_everywhere_naming_both_hashes() {
    let dir = copy("edited");
    let path = dir.join("manifest.json");
    let mut m: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("manifest")).expect("json");
    let stored = m["case_hash"].as_str().expect("hash").to_string();
    let text_now = m["case_text"]
        .as_str()
        .expect("text")
        .replace("half_width_percent = 20.0", "half_width_percent = 30.0");
    let computed = format!("{:016x}", case::fnv1a64(text_now.as_bytes()));
    m["case_text"] = Value::from(text_now);
    std::fs::write(&path, serde_json::to_string_pretty(&m).expect("json")).expect("write");
    let d = dir.display().to_string();
    let case = case_file().display().to_string();
    for args in [
        vec!["report", &d],
        vec!["predict", &d],
        vec!["figures", &d, "--out", &d],
        vec!["study", "--case", &case, "--out", &d, "--quiet"],
    ] {
        let o = run(&args);
        let e = text(&o.stderr);
        assert!(!o.status.success(), "{args:?} accepted an edited manifest");
        assert!(
            e.contains(&stored) && e.contains(&computed) && e.contains("edited or damaged"),
            "{args:?}: {e}"
        );
    }
}

/// A symbolic link loop at `manifest.json` is named as such, and `study` does not replace it.
#[test]
fn a_symlink_loop_at_the_manifest_is_named_and_kept() {
    let dir = copy("loop");
    let path = dir.join("manifest.json");
    std::fs::remove_file(&path).expect("rm");
    std::os::unix::fs::symlink("manifest.json", &path).expect("symlink loop");
    let o = run(&["report", &dir.display().to_string()]);
    let e = text(&o.stderr);
    assert!(!o.status.success());
    assert!(
        e.contains("symbolic link")
            && e.contains("cannot be followed")
            && !e.contains("no manifest"),
        "{e}"
    );
    let o = study_cmd(&case_file(), &dir);
    assert!(!o.status.success(), "study ran over a symlink loop");
    let meta = std::fs::symlink_metadata(&path).expect("still there");
    assert!(meta.file_type().is_symlink(), "the link was replaced");
}

/// A last line that ends in a newline but is not a record: the reader discards it as torn,
/// `study` cuts exactly that (into `samples.jsonl.torn`), appends after it, and every later
/// reading is clean; what was cut is kept.
#[test]
fn a_resume_cuts_exactly_what_the_reader_discards() {
    let dir = copy("bad-last-line");
    let mut l = lines(&dir);
    l.pop();
    l.push("{\"index\":6,\"key\":\"gar".into());
    write_lines(&records(&dir), &l);
    let r = report_json(&dir);
    assert_eq!(r["samples"]["torn_discarded"], 1);
    assert_eq!(r["samples"]["records"], 6);
    let o = study_cmd(&case_file(), &dir);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        out.contains("Complete") && out.contains("ran 1 samples"),
        "{out}"
    );
    let r = report_json(&dir);
    assert_eq!(r["samples"]["torn_discarded"], 0);
    assert_eq!(r["samples"]["records"], 7);
    assert_eq!(r["samples"]["rejected"].as_array().map(Vec::len), Some(0));
    assert_eq!(r["statistics"], report_json(reference())["statistics"]);
    let kept = std::fs::read_to_string(dir.join("samples.jsonl.torn")).expect("side file");
    assert_eq!(kept, "{\"index\":6,\"key\":\"gar\n\n");
    // Resumed again: nothing to cut, nothing to run.
    let o = study_cmd(&case_file(), &dir);
    assert!(text(&o.stdout).contains("ran 0 samples"));
}

/// A temporary manifest left behind (a full disk) is removed when the directory is opened; a
/// fresh one (a writer in the middle of renaming it) is not.
#[test]
fn a_leftover_temporary_manifest_is_removed_on_open() {
    let dir = copy("tmp-manifest");
    let stale = dir.join("manifest.json.tmp.4242");
    let fresh = dir.join("manifest.json.tmp.4243");
    for p in [&stale, &fresh] {
        std::fs::write(p, "{\"format\":1,").expect("tmp");
    }
    let old = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
    std::fs::File::options()
        .write(true)
        .open(&stale)
        .and_then(|f| f.set_modified(old))
        .expect("backdate");
    report_json(&dir);
    assert!(!stale.exists(), "the leftover is still there");
    assert!(fresh.exists(), "a fresh temporary manifest was removed");
}

/// A FIFO named like a record file and a link to /dev/zero are not read (no hang, no
/// unbounded read); the report names them and reads the rest.
#[test]
fn only_regular_files_are_read() {
    let dir = copy("fifo");
    let fifo = dir.join("samples-f.jsonl");
    let st = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(st.success());
    std::os::unix::fs::symlink("/dev/zero", dir.join("samples-z.jsonl")).expect("symlink");
    let child = common::bin()
        .args(["report", &dir.display().to_string(), "--format", "json"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("report");
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    let Ok(o) = rx.recv_timeout(std::time::Duration::from_secs(60)) else {
        let _ = std::process::Command::new("kill")
            .args(["-9", &pid.to_string()])
            .status();
        panic!("report hangs on a FIFO or /dev/zero");
    };
    let o = o.expect("output");
    assert!(o.status.success(), "{}", text(&o.stderr));
    let r: Value = serde_json::from_slice(&o.stdout).expect("json");
    let skipped = r["samples"]["skipped_files"].to_string();
    assert!(
        skipped.contains("FIFO") && skipped.contains("character device"),
        "{skipped}"
    );
    assert_eq!(r["samples"]["records"], 7);
}

/// The follower (what `tui --watch` and the workbench read) skips a record with a value
/// short instead of handing it on (it made the watch thread panic), and its statistics'
/// input stays well formed.
#[test]
fn the_follower_skips_a_bad_record() {
    let dir = copy("follow");
    let mut l = unseal_all(&dir);
    l[3] = edited(&l[3], |v| {
        pp(v).pop();
    });
    write_lines(&records(&dir), &l);
    let opened = store::open(&dir).expect("open");
    let mut f = opened.follower();
    let got = f.poll().expect("poll");
    assert_eq!(got.len(), 6);
    assert_eq!(f.rejected(), 1);
    let n = opened.study.ctx.n_outputs();
    for r in &got {
        match opened.study.point_from_record(r) {
            pulsescope::study::stats::PointResult::Ok(v) => assert_eq!(v.len(), n),
            p => panic!("{p:?}"),
        }
    }
}

/// The network a store's records were computed on is part of its identity: a case names its
/// network only by name or path, so a changed network preset text (an edited file here; a new
/// program version's built-in alike) is refused on resume naming both hashes, and `report`
/// says the statistics are of the old network. A manifest without a network hash (a store
/// written before it was kept) is read and said to be unchecked.
#[test]
fn a_changed_network_preset_is_refused_on_resume_and_named_by_report() {
    let base = root().join("changed-network");
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).expect("dir");
    let net = base.join("net.toml");
    let original = pulsescope::preset::builtin("network55").expect("built-in network55");
    std::fs::write(&net, original).expect("network file");
    let case = base.join("on-file.toml");
    std::fs::write(
        &case,
        case_text("on-file", 20.0).replace("network = \"network55\"", "network = \"net.toml\""),
    )
    .expect("case file");
    let dir = base.join("study");
    let level = |l: &str| {
        let (c, d) = (case.display().to_string(), dir.display().to_string());
        run(&["study", "--case", &c, "--out", &d, "--level", l, "--quiet"])
    };
    let o = level("1");
    assert!(o.status.success(), "{}", text(&o.stderr));
    let old_h = format!("{:016x}", pulsescope::preset::fnv1a64(original.as_bytes()));
    let m: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("manifest.json")).expect("manifest"),
    )
    .expect("json");
    assert_eq!(m["network_hash"].as_str(), Some(old_h.as_str()));
    assert_eq!(report_json(&dir)["network"]["check"], "same");

    // The network file edited (its peripheral compliance, as the default network's was).
    let edited = original.replacen(
        "peripheral_compliance_ml_per_mmhg = 0.5",
        "peripheral_compliance_ml_per_mmhg = 0.25",
        1,
    );
    assert_ne!(edited, original, "the edit must change the preset text");
    std::fs::write(&net, &edited).expect("edit");
    let new_h = format!("{:016x}", pulsescope::preset::fnv1a64(edited.as_bytes()));
    let o = level("2");
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&old_h) && err.contains(&new_h) && err.contains("net.toml"),
        "{err}"
    );
    let r = report_json(&dir);
    assert_eq!(r["network"]["check"], "changed");
    assert_eq!(r["network"]["stored"], old_h.as_str());
    assert!(report_table(&dir).contains("changed since these records were computed"));

    // Restored: the resume goes on.
    std::fs::write(&net, original).expect("restore");
    let o = level("2");
    assert!(o.status.success(), "{}", text(&o.stderr));

    // A store written before network hashes: read, said unchecked.
    let path = dir.join("manifest.json");
    let mut m: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("manifest")).expect("json");
    m.as_object_mut().expect("object").remove("network_hash");
    std::fs::write(&path, serde_json::to_string_pretty(&m).expect("json")).expect("write");
    assert_eq!(report_json(&dir)["network"]["check"], "unchecked");
}

/// The side files are read as the records are (issue 24): a FIFO at `study.log`, at the lock
/// file or at `runs.jsonl` blocks nothing (the workbench's detach thread reads the first two,
/// the study table the third); an oversized run log is refused with its size and the bound.
#[test]
fn side_files_that_are_not_regular_are_not_read() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("store_integrity-side");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    for name in ["study.log", "samples.jsonl.lock", "runs.jsonl"] {
        let st = std::process::Command::new("mkfifo")
            .arg(dir.join(name))
            .status()
            .expect("mkfifo");
        assert!(st.success());
    }
    let d = dir.clone();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send((
            store::detached_log_tail(&d),
            store::lock_text(&d, None),
            store::run_log_wall_s(&d).map_err(|e| e.to_string()),
        ));
    });
    let (tail, lock, wall) = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("a FIFO among the side files blocks the reader");
    assert_eq!((tail, lock), (None, None));
    let e = wall.expect_err("a FIFO is not a run log");
    assert!(e.contains("runs.jsonl") && e.contains("FIFO"), "{e}");
    // A run log beyond its bound (16 MiB) is refused, not read into memory.
    std::fs::remove_file(dir.join("runs.jsonl")).expect("rm");
    let f = std::fs::File::create(dir.join("runs.jsonl")).expect("create");
    f.set_len(17 << 20).expect("set_len");
    let e = store::run_log_wall_s(&dir).expect_err("oversized");
    assert!(e.to_string().contains("at most"), "{e}");
}

/// Every command that uses a store's records says when some are not used (issue 24: the
/// exclusions were silent outside `report`, `study` and `predict`): `figures`, `export` and
/// `report --compare` warn on standard error with the count and the command that names them,
/// and the workbench following the store (`tui --watch`) says it in its status bar.
#[test]
fn every_reader_says_when_records_are_not_used() {
    let dir = copy("unused");
    let mut l = lines(&dir);
    l[3] = edited(&l[3], |v| {
        pp(v).pop();
    });
    write_lines(&records(&dir), &l);
    let d = dir.display().to_string();
    let warned = |args: &[&str]| {
        let o = run(args);
        assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
        let e = text(&o.stderr);
        assert!(
            e.contains(&format!("1 records of {d} are not used (1 rejected"))
                && e.contains(&format!("`pulsescope report {d}` names them")),
            "{args:?}: {e}"
        );
    };
    let figs = root().join("unused-figures");
    warned(&["figures", &d, "--out", &figs.display().to_string()]);
    warned(&["export", &d, "--what", "samples", "--out", "/dev/null"]);
    warned(&[
        "report",
        &d,
        "--compare",
        &reference().display().to_string(),
    ]);

    #[path = "common/tmux.rs"]
    mod tmux;
    if !tmux::available() {
        return;
    }
    let name = format!("pulsescope-unused-{}", std::process::id());
    let _session = tmux::Session(name.clone());
    let script = format!(
        "'{}' tui --watch '{d}'; sleep 30",
        env!("CARGO_BIN_EXE_pulsescope")
    );
    tmux::tmux(&[
        "new-session",
        "-d",
        "-s",
        &name,
        "-x",
        "220",
        "-y",
        "30",
        "sh",
        "-c",
        &script,
    ])
    .expect("tmux starts a session");
    tmux::wait_for(
        &name,
        &|s| s.contains("1 records not used (1 rejected, 0 differing): pulsescope report"),
        30,
    )
    .expect("the workbench says that a record is not used");
    let _ = tmux::tmux(&["send-keys", "-t", &name, "q"]);
}
