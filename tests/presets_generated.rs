//! The committed presets are what `tools/gen_presets.py` generates from the project's copy of
//! the shared data tables (`tools/data/`, sources in each folder's README): the generator is
//! run into a temporary directory and every file it writes must equal the committed one byte
//! for byte. Reference: the committed files themselves; tolerance: none (exact text).

use std::path::{Path, PathBuf};
use std::process::Command;

fn files(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read dir") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(root).expect("prefix").to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn regenerated_presets_equal_the_committed_ones() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("pulsescope-gen-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let run = Command::new("python3")
        .current_dir(repo)
        .args(["tools/gen_presets.py", "tools/data", "--out"])
        .arg(&out)
        .output();
    let run = match run {
        Ok(r) => r,
        Err(e) if std::env::var_os("CI").is_none() => {
            eprintln!("SKIPPED: python3 not runnable here ({e})");
            return;
        }
        Err(e) => panic!("python3 tools/gen_presets.py: {e}"),
    };
    assert!(
        run.status.success(),
        "generator failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let generated = files(&out);
    assert!(
        generated.len() >= 20,
        "the generator wrote only {} files",
        generated.len()
    );
    for f in &generated {
        let a = std::fs::read(out.join(f)).expect("generated file");
        let b = std::fs::read(repo.join("presets").join(f)).unwrap_or_else(|e| {
            panic!(
                "presets/{} is generated but not committed: {e}",
                f.display()
            )
        });
        assert!(
            a == b,
            "presets/{} differs from what tools/gen_presets.py generates (re-run it)",
            f.display()
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}
