//! A `pulsescope study` command line as data: what the tasks of `pulsescope slurm` and the
//! workbench's detached study run.
//!
//! The flags are written here once ([`StudyInvocation::to_args`]); the command line's own
//! tests (`src/cli/study_cmd.rs`) parse the result back with the real parser, so a renamed
//! flag fails a unit test rather than a cluster job.

use super::runner::Shard;
use std::path::PathBuf;

/// `pulsescope study --case CASE [--network NET] [--level L] --out DIR [--shard K/N]
/// [--threads T] [--quiet] [--cold] [--batch K]`.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyInvocation {
    /// A built-in case name or a case file path.
    pub case: String,
    /// The network to run the case on (`None`: the case's own).
    pub network: Option<String>,
    /// Target level (`None`: the case's default).
    pub level: Option<usize>,
    /// Study directory.
    pub out: PathBuf,
    pub shard: Option<ShardArg>,
    /// Worker threads (`None`: the default, the available cores).
    pub threads: Option<ThreadsArg>,
    /// No progress line.
    pub quiet: bool,
    /// Every run from the windkessel estimate (no warm starts).
    pub cold: bool,
    /// Points of equal period run K at a time in lockstep (`None`: one at a time); a resume
    /// with the same K gives the same samples.
    pub batch: Option<usize>,
}

/// The shard a process runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShardArg {
    /// This shard.
    Fixed(Shard),
    /// Shard `$SLURM_ARRAY_TASK_ID` of `count` (a task of a Slurm job array).
    ArrayTask { count: usize },
}

/// The worker threads of a process.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThreadsArg {
    Count(usize),
    /// `$SLURM_CPUS_PER_TASK` of a Slurm task, 1 when it is not set.
    CpusPerTask,
}

/// One argument: plain text, or text the shell of a batch task expands.
enum Word {
    Text(String),
    Expand(String),
}

/// The shell variable of a Slurm array task's index.
pub const ARRAY_TASK_ID: &str = "${SLURM_ARRAY_TASK_ID}";
/// The shell expansion of a Slurm task's CPU count (1 when unset).
pub const CPUS_PER_TASK: &str = "${SLURM_CPUS_PER_TASK:-1}";

impl StudyInvocation {
    /// The arguments in order, starting with the subcommand.
    fn words(&self) -> Vec<Word> {
        let text = |s: &str| Word::Text(s.to_string());
        let mut w = vec![text("study"), text("--case"), text(&self.case)];
        if let Some(n) = &self.network {
            w.extend([text("--network"), text(n)]);
        }
        if let Some(l) = self.level {
            w.extend([text("--level"), Word::Text(l.to_string())]);
        }
        w.extend([text("--out"), Word::Text(self.out.display().to_string())]);
        match self.shard {
            Some(ShardArg::Fixed(s)) => w.extend([text("--shard"), Word::Text(s.to_string())]),
            Some(ShardArg::ArrayTask { count }) => w.extend([
                text("--shard"),
                Word::Expand(format!("{ARRAY_TASK_ID}/{count}")),
            ]),
            None => {}
        }
        match self.threads {
            Some(ThreadsArg::Count(n)) => w.extend([text("--threads"), Word::Text(n.to_string())]),
            Some(ThreadsArg::CpusPerTask) => {
                w.extend([text("--threads"), Word::Expand(CPUS_PER_TASK.into())])
            }
            None => {}
        }
        if self.quiet {
            w.push(text("--quiet"));
        }
        if self.cold {
            w.push(text("--cold"));
        }
        if let Some(k) = self.batch {
            w.extend([text("--batch"), Word::Text(k.to_string())]);
        }
        w
    }

    /// The arguments after the program name, for a process to be started with them. A value
    /// the shell of a batch task fills in ([`ShardArg::ArrayTask`], [`ThreadsArg::CpusPerTask`])
    /// appears as its `${...}` expansion text: such an invocation is for [`Self::to_shell`].
    pub fn to_args(&self) -> Vec<String> {
        self.words()
            .into_iter()
            .map(|w| match w {
                Word::Text(s) | Word::Expand(s) => s,
            })
            .collect()
    }

    /// The arguments as one line of shell words: plain values single-quoted where needed
    /// ([`shell_quote`]), the batch task's variables in double quotes so that the shell
    /// expands them.
    pub fn to_shell(&self) -> String {
        let words: Vec<String> = self
            .words()
            .into_iter()
            .map(|w| match w {
                Word::Text(s) => shell_quote(&s),
                Word::Expand(s) => format!("\"{s}\""),
            })
            .collect();
        words.join(" ")
    }
}

/// A word quoted for the shell (single quotes unless plainly safe).
pub fn shell_quote(s: &str) -> String {
    let safe = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if safe {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting() {
        assert_eq!(shell_quote("/a/b-c_d.toml"), "/a/b-c_d.toml");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }

    /// The shell line of an array task, expanded by `sh` with Slurm's variables set, gives the
    /// words of the same invocation with the task's values (and 1 thread without
    /// `SLURM_CPUS_PER_TASK`); a path with a space and a quote stays one word.
    #[test]
    fn the_shell_line_expands_to_the_arguments() {
        let inv = StudyInvocation {
            case: "/home/u/my cases/it's.toml".into(),
            network: Some("network55".into()),
            level: Some(3),
            out: PathBuf::from("/scratch/u/out dir"),
            shard: Some(ShardArg::ArrayTask { count: 8 }),
            threads: Some(ThreadsArg::CpusPerTask),
            quiet: true,
            cold: false,
            batch: None,
        };
        let expand = |cpus: Option<&str>| -> Vec<String> {
            let mut c = std::process::Command::new("sh");
            c.arg("-c")
                .arg(format!("printf '%s\\n' {}", inv.to_shell()))
                .env("SLURM_ARRAY_TASK_ID", "5")
                .env_remove("SLURM_CPUS_PER_TASK");
            if let Some(n) = cpus {
                c.env("SLURM_CPUS_PER_TASK", n);
            }
            let o = c.output().expect("sh runs");
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .map(str::to_string)
                .collect()
        };
        let fixed = |threads: usize| StudyInvocation {
            shard: Some(ShardArg::Fixed(Shard::new(5, 8).expect("shard"))),
            threads: Some(ThreadsArg::Count(threads)),
            ..inv.clone()
        };
        assert_eq!(expand(Some("4")), fixed(4).to_args());
        assert_eq!(expand(None), fixed(1).to_args());
    }
}
