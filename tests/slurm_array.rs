//! A study as a job array on a real single-node Slurm (started by tests/slurm/setup.sh: munged,
//! slurmctld and slurmd as root, node on 127.0.0.1): submit 4 tasks, cancel one while it
//! runs, resubmit (only that shard), and check that the merged statistics equal a local run's
//! of the same shards.
//!
//! Skipped (with a printed `SKIPPED:` line) without sbatch/slurmctld/slurmd/munged or root,
//! unless `PULSESCOPE_REQUIRE_SLURM=1` (set by .ci/run after it installed Slurm): then a skip
//! fails. With the packages there, daemons that do not come up fail the test with their logs.
//! The outcome (`RAN`, `SKIPPED: why`, or `FAILED`) is written to
//! `$CARGO_TARGET_TMPDIR/slurm_array.status` for .ci/run to print.
//! Every wait has a deadline; the daemons are stopped by pid at the end, and their logs are
//! printed when the test fails.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::text;

fn case_text() -> String {
    common::small_inflow_case("inflow3-slurm", 3, 3, 3, r#""pp", "rm", "af""#, 16)
}

fn have(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {cmd}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Waits for a child with a deadline (its output read on the side, so a full pipe cannot
/// block it); kills it when the deadline passes.
fn wait_output(mut child: Child, limit: Duration, what: &str) -> Output {
    use std::io::Read;
    let drain = |r: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut buf);
            }
            buf
        })
    };
    let out = drain(
        child
            .stdout
            .take()
            .map(|r| Box::new(r) as Box<dyn Read + Send>),
    );
    let err = drain(
        child
            .stderr
            .take()
            .map(|r| Box::new(r) as Box<dyn Read + Send>),
    );
    let t0 = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break s,
            Ok(None) if t0.elapsed() > limit => {
                let _ = child.kill();
                let _ = child.wait();
                panic!(
                    "{what}: no answer within {limit:?}\n{}\n{}",
                    text(&out.join().unwrap_or_default()),
                    text(&err.join().unwrap_or_default())
                );
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(20)),
            Err(e) => panic!("{what}: {e}"),
        }
    };
    Output {
        status,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
    }
}

/// The daemons; stopped by pid on drop, logs printed if the test is failing.
struct Cluster {
    dir: PathBuf,
    pids: Vec<(String, u32)>,
}

impl Cluster {
    fn cmd(&self, prog: &str, args: &[&str], limit: Duration) -> Output {
        let child = Command::new(prog)
            .args(args)
            .env("SLURM_CONF", self.dir.join("slurm.conf"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("{prog}: {e}"));
        wait_output(child, limit, prog)
    }

    fn pulsescope(&self, args: &[&str]) -> Output {
        let child = Command::new(env!("CARGO_BIN_EXE_pulsescope"))
            .args(args)
            .env("SLURM_CONF", self.dir.join("slurm.conf"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("pulsescope");
        let o = wait_output(child, Duration::from_secs(300), "pulsescope");
        assert!(
            o.status.success(),
            "pulsescope {args:?}: {}\n{}",
            text(&o.stdout),
            text(&o.stderr)
        );
        o
    }

    /// Waits until no task of `job` is pending or running.
    fn wait_job(&self, job: &str, limit: Duration) {
        let t0 = Instant::now();
        loop {
            let o = self.cmd(
                "squeue",
                &["-h", "-j", job, "-o", "%i %T"],
                Duration::from_secs(20),
            );
            if o.status.success() && text(&o.stdout).trim().is_empty() {
                return;
            }
            assert!(
                t0.elapsed() < limit,
                "job {job} still queued after {limit:?}: {}{}",
                text(&o.stdout),
                text(&o.stderr)
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // The pid files too, should setup have failed before it printed the pids.
        for (name, file) in [
            ("munged", "munge/munged.pid"),
            ("slurmctld", "slurmctld.pid"),
            ("slurmd", "slurmd.pid"),
        ] {
            let pid = std::fs::read_to_string(self.dir.join(file))
                .ok()
                .and_then(|s| s.trim().parse::<u32>().ok());
            if let Some(pid) = pid {
                if !self.pids.iter().any(|(_, p)| *p == pid) {
                    self.pids.push((name.into(), pid));
                }
            }
        }
        self.pids.sort_by_key(|(n, _)| n == "munged");
        for (name, pid) in self.pids.iter() {
            if *pid > 0 {
                let _ = Command::new("kill").arg(pid.to_string()).status();
                eprintln!("stopping {name} (pid {pid})");
            }
        }
        // Wait (at most 15 s) until they are gone (or zombies), then SIGKILL what is left.
        let alive = |pid: u32| {
            std::fs::read_to_string(format!("/proc/{pid}/stat")).is_ok_and(|s| {
                s.rsplit_once(") ")
                    .is_some_and(|(_, rest)| !rest.starts_with('Z'))
            })
        };
        let t0 = Instant::now();
        while self.pids.iter().any(|(_, p)| *p > 0 && alive(*p))
            && t0.elapsed() < Duration::from_secs(15)
        {
            std::thread::sleep(Duration::from_millis(100));
        }
        for (name, pid) in &self.pids {
            if *pid > 0 && alive(*pid) {
                eprintln!("{name} (pid {pid}) ignored SIGTERM for 15 s: SIGKILL");
                let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            }
        }
        if std::thread::panicking() {
            for log in ["slurmctld.log", "slurmd.log", "munged.log", "setup.log"] {
                let body = std::fs::read_to_string(self.dir.join(log)).unwrap_or_default();
                eprintln!("===== {log} =====\n{body}");
            }
            for e in std::fs::read_dir(self.dir.join("study"))
                .into_iter()
                .flatten()
            {
                let p = e.expect("entry").path();
                if p.extension().is_some_and(|x| x == "out") {
                    let body = std::fs::read_to_string(&p).unwrap_or_default();
                    eprintln!("===== {} =====\n{body}", p.display());
                }
            }
        }
    }
}

fn lines(path: &Path) -> usize {
    std::fs::read(path)
        .map(|b| b.iter().filter(|&&c| c == b'\n').count())
        .unwrap_or(0)
}

fn report_stats(dir: &Path, c: &Cluster) -> (String, serde_json::Value) {
    let o = c.pulsescope(&["report", &dir.display().to_string(), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("report json");
    (serde_json::to_string(&v["statistics"]).expect("json"), v)
}

fn job_id(o: &Output) -> String {
    let id = text(&o.stdout).trim().to_string();
    assert!(
        !id.is_empty() && id.chars().all(|c| c.is_ascii_digit()),
        "no job id: {id}\n{}",
        text(&o.stderr)
    );
    id
}

fn status_file() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("slurm_array.status")
}

/// Writes the outcome for .ci/run; `FAILED` unless [`Status::set`] replaced it.
struct Status(String);

impl Status {
    fn set(&mut self, s: String) {
        self.0 = s;
    }
}

impl Drop for Status {
    fn drop(&mut self) {
        let s = if std::thread::panicking() {
            "FAILED (see the test's output)".to_string()
        } else {
            self.0.clone()
        };
        let _ = std::fs::write(status_file(), s + "\n");
    }
}

/// Skips (printing why), or fails when a skip is not allowed here.
fn skip(status: &mut Status, why: String) {
    let required = std::env::var("PULSESCOPE_REQUIRE_SLURM").is_ok_and(|v| v == "1");
    assert!(
        !required,
        "PULSESCOPE_REQUIRE_SLURM=1 but the Slurm test would be skipped: {why}"
    );
    println!("SKIPPED: {why}");
    status.set(format!("SKIPPED: {why}"));
}

#[test]
fn a_study_as_a_job_array_killed_resubmitted_and_merged() {
    let _ = std::fs::create_dir_all(env!("CARGO_TARGET_TMPDIR"));
    let mut status = Status("FAILED".into());
    let missing: Vec<&str> = [
        "sbatch",
        "squeue",
        "scancel",
        "sinfo",
        "slurmctld",
        "slurmd",
        "munged",
    ]
    .into_iter()
    .filter(|c| !have(c))
    .collect();
    if !missing.is_empty() {
        skip(
            &mut status,
            format!(
                "no Slurm here ({} not found; CI installs munge slurmctld slurmd slurm-client)",
                missing.join(", ")
            ),
        );
        return;
    }
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| text(&o.stdout).trim().to_string())
        .unwrap_or_default();
    if uid != "0" {
        skip(&mut status, "starting slurmctld/slurmd needs root".into());
        return;
    }
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("slurm_array");
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).expect("temp dir");
    let mut cluster = Cluster {
        dir: root.clone(),
        pids: Vec::new(),
    };
    let t0 = Instant::now();
    let setup = Command::new("bash")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/slurm/setup.sh"))
        .arg(&root)
        .arg("2")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("setup.sh");
    let o = wait_output(setup, Duration::from_secs(90), "tests/slurm/setup.sh");
    let out = text(&o.stdout);
    if let Some(line) = out.lines().find(|l| l.starts_with("PIDS ")) {
        for kv in line.split_whitespace().skip(1) {
            if let Some((k, v)) = kv.split_once('=') {
                cluster.pids.push((k.into(), v.parse().unwrap_or(0)));
            }
        }
    }
    let _ = std::fs::write(
        root.join("setup.log"),
        format!("{out}\n{}", text(&o.stderr)),
    );
    assert!(
        o.status.success() && out.contains("READY"),
        "setup failed: {out}\n{}",
        text(&o.stderr)
    );
    eprintln!(
        "slurm up in {:.1} s: {:?}",
        t0.elapsed().as_secs_f64(),
        cluster.pids
    );

    let case = root.join("inflow3.toml");
    std::fs::write(&case, case_text()).expect("case");
    let case = case.display().to_string();
    let dir = root.join("study");
    let dir_s = dir.display().to_string();
    let submit = [
        "slurm",
        "--case",
        &case,
        "--out",
        &dir_s,
        "--shards",
        "4",
        "--partition",
        "debug",
        "--time",
        "00:10:00",
    ];
    let first = job_id(&cluster.pulsescope(&submit));
    let script = std::fs::read_to_string(dir.join("slurm-array.sh")).expect("script");
    assert!(script.contains("#SBATCH --array=0-3\n"), "{script}");

    // Cancel task 1 once it has recorded a sample (it is running then).
    let shard1 = dir.join("samples-1-of-4.jsonl");
    let t1 = Instant::now();
    while lines(&shard1) < 1 {
        assert!(
            t1.elapsed() < Duration::from_secs(180),
            "task 1 recorded nothing in 180 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let task1 = format!("{first}_1");
    let o = cluster.cmd("scancel", &[&task1], Duration::from_secs(20));
    assert!(o.status.success(), "scancel: {}", text(&o.stderr));
    cluster.wait_job(&first, Duration::from_secs(300));
    let after_kill = lines(&shard1);
    eprintln!("task 1 cancelled with {after_kill} records");

    // The statistics are not complete yet (unless task 1 had just finished).
    let (_, partial) = report_stats(&dir, &cluster);
    let unfinished = !partial["status"]
        .as_str()
        .unwrap_or("")
        .starts_with("finished");

    let o = cluster.pulsescope(&submit);
    if unfinished {
        let second = job_id(&o);
        let script = std::fs::read_to_string(dir.join("slurm-array.sh")).expect("script");
        assert!(
            script.contains("#SBATCH --array=1\n"),
            "only shard 1 is resubmitted:\n{script}"
        );
        cluster.wait_job(&second, Duration::from_secs(300));
    } else {
        eprintln!("task 1 finished before it was cancelled; nothing was resubmitted");
        assert!(
            text(&o.stdout).contains("nothing to submit"),
            "{}",
            text(&o.stdout)
        );
    }
    let o = cluster.pulsescope(&submit);
    assert!(
        text(&o.stdout).contains("nothing to submit"),
        "{}",
        text(&o.stdout)
    );

    // The same study on this machine, as the same 4 shards run one after the other (a shard's
    // warm starts come from its own lower-level points, see `study::runner`: the records are
    // a function of the shard count, not of when or where the shards ran; an unsharded run
    // agrees with them within the periodic tolerance only).
    let local = root.join("local");
    for k in 0..4 {
        let shard = format!("{k}/4");
        cluster.pulsescope(&[
            "study",
            "--case",
            &case,
            "--out",
            &local.display().to_string(),
            "--threads",
            "2",
            "--quiet",
            "--shard",
            &shard,
        ]);
    }
    let (merged, mv) = report_stats(&dir, &cluster);
    let (single, lv) = report_stats(&local, &cluster);
    assert!(
        mv["status"].as_str().unwrap_or("").starts_with("finished"),
        "{}",
        mv["status"]
    );
    assert_eq!(mv["samples"]["records"], lv["samples"]["records"]);
    assert_eq!(
        merged, single,
        "merged cluster statistics differ from a local run's"
    );
    eprintln!("slurm test done in {:.1} s", t0.elapsed().as_secs_f64());
    status.set(format!(
        "RAN: 4-task array, cancel and resubmit, merged statistics equal a local run's of the same 4 shards ({:.0} s)",
        t0.elapsed().as_secs_f64()
    ));
}
