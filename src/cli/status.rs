//! A study's levels and what its statistics are, in words (`study`'s summary and `report`).

use crate::study::stats::StudyStatistics;
use crate::study::store::ReadReport;
use std::io::Write;

/// What reading a store found besides its good records, one line each (none for a store
/// without damage): rejected records (at most `limit` named, then a count), conflicting
/// duplicates, records outside the grid, unchecked records, files not read.
/// The one-line warning of a command that uses a store's records without listing them: how
/// many were not used and where they are named (`None` when every record was used).
pub fn unused_warning(dir: &std::path::Path, rejected: usize, conflicts: usize) -> Option<String> {
    (rejected + conflicts > 0).then(|| {
        format!(
            "warning: {} records of {} are not used ({rejected} rejected, {conflicts} keys with \
             differing records): `pulsescope report {}` names them",
            rejected + conflicts,
            dir.display(),
            dir.display()
        )
    })
}

pub fn read_notes(rep: &ReadReport, limit: usize) -> Vec<String> {
    let mut out = Vec::new();
    if !rep.rejected.is_empty() {
        let open = rep.rejected.iter().filter(|r| !r.superseded).count();
        out.push(format!(
            "{} records rejected (not used{}):",
            rep.rejected.len(),
            if open > 0 {
                format!("; {open} of their points run again on a resume")
            } else {
                "; each point has a good record since".into()
            }
        ));
        for r in rep.rejected.iter().take(limit) {
            out.push(format!(
                "  rejected {}{}: {}{}",
                r.at,
                r.key
                    .as_ref()
                    .map_or(String::new(), |k| format!(" (key {k})")),
                r.reason,
                if r.superseded {
                    " (a good record of its key is used)"
                } else {
                    ""
                }
            ));
        }
        if rep.rejected.len() > limit {
            out.push(format!("  ... and {} more", rep.rejected.len() - limit));
        }
    }
    for c in rep.conflicts.iter().take(limit) {
        out.push(format!(
            "key {}: the records at {} and {} differ; the first is used",
            c.key, c.used, c.other
        ));
    }
    if rep.conflicts.len() > limit {
        out.push(format!(
            "... and {} more keys with differing records",
            rep.conflicts.len() - limit
        ));
    }
    if rep.outside_grid > 0 {
        out.push(format!(
            "{} records of points outside the study's grid (not used)",
            rep.outside_grid
        ));
    }
    if rep.unchecked > 0 {
        out.push(format!(
            "{} records without a checksum (written by an earlier version): used unchecked",
            rep.unchecked
        ));
    }
    for f in &rep.skipped {
        out.push(format!(
            "{} is {}, not a regular file: not read",
            f.file.display(),
            f.what
        ));
    }
    out
}

/// One line per level, and what the statistics are.
pub fn write_status(out: &mut impl Write, st: &StudyStatistics) -> std::io::Result<()> {
    for l in &st.levels {
        writeln!(
            out,
            "  level {}: {:>5} points, {:>5} ok, {:>3} failed, order {}{}",
            l.level,
            l.points,
            l.ok,
            l.failed,
            l.order,
            if l.complete { ", complete" } else { "" }
        )?;
    }
    writeln!(out, "{}", status_note(st))
}

/// What the statistics shown are, in words.
pub fn status_note(st: &StudyStatistics) -> String {
    let used = st.statistics.as_ref().map(|s| s.level);
    let mut s = match (st.finished, st.failures.is_empty()) {
        (true, true) => format!("finished: every point of level {} ran", st.target_level),
        (true, false) => format!(
            "finished with {} failed points: a sparse-grid projection needs every point of a level",
            st.failures.len()
        ),
        (false, _) => {
            let done: usize = st.levels.last().map_or(0, |l| l.ok + l.failed);
            format!(
                "NOT FINISHED (still running, or stopped part-way): {} of {} points of level {} done",
                done,
                st.levels.last().map_or(0, |l| l.points),
                st.target_level
            )
        }
    };
    match used {
        Some(l) if l == st.target_level => s.push_str(&format!("; statistics of level {l}")),
        Some(l) => s.push_str(&format!(
            "; statistics are those of level {l}, the last complete level"
        )),
        None => s.push_str("; no level is complete yet, so there are no statistics"),
    }
    s
}
