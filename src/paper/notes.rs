//! The hand-written notes' citations of the generated tables, and their resolution.
//!
//! A note cites a row as a tag in square brackets:
//!
//! ```text
//! [network55 F12: not reproduced]        a finding's verdict (reproduced | not reproduced | not scorable)
//! [network55 F12 (a): fails]             a sub-point's status (passes | fails | not scorable)
//! [network55 F21 (b) margin: -0.21]      a sub-point's margin as the table prints it
//! ```
//! ("—" is the sub-point of a finding with one criterion: `[network55 F25 —: passes]`.) Every
//! bracket that holds ` F<digit>` and a colon is a tag and must resolve; [`check`] lists the
//! ones that do not agree with the tables.

use super::markdown::{number, BEGIN, END};
use super::Scorecard;
use std::collections::BTreeMap;

/// What the tables say, by (network, finding, sub-point).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Verdicts {
    /// `(network, finding)` -> verdict word.
    pub findings: BTreeMap<(String, u8), String>,
    /// `(network, finding, sub-point label)` -> (status word, margin as printed).
    pub subpoints: BTreeMap<(String, u8, String), (String, String)>,
}

impl Verdicts {
    /// From scorecards (what the generator is about to print).
    pub fn from_cards(cards: &[(&str, &Scorecard)]) -> Verdicts {
        let mut v = Verdicts::default();
        for (net, card) in cards {
            for f in &card.findings {
                v.findings
                    .insert((net.to_string(), f.number), f.verdict.word().into());
                for s in &f.subpoints {
                    let margin = s.deciding().map_or("—".into(), |c| number(c.margin, 3));
                    v.subpoints.insert(
                        (net.to_string(), f.number, label(s.id)),
                        (s.status().word().into(), margin),
                    );
                }
            }
        }
        v
    }

    /// From a generated document's findings tables (the column order of
    /// [`super::markdown::findings_table`]).
    pub fn from_document(md: &str) -> Result<Verdicts, String> {
        let body = md
            .split_once(BEGIN)
            .and_then(|(_, rest)| rest.split_once(END))
            .map(|(b, _)| b)
            .ok_or("the document has no generated section")?;
        let mut v = Verdicts::default();
        let mut net: Option<String> = None;
        for line in body.lines() {
            if let Some(h) = line.strip_prefix("## Findings: ") {
                net = Some(h.trim().trim_matches('`').to_string());
                continue;
            }
            let (Some(n), true) = (&net, line.starts_with("| F")) else {
                continue;
            };
            let cols = split_row(line);
            if cols.len() < 7 {
                return Err(format!(
                    "a findings row with {} columns: {line}",
                    cols.len()
                ));
            }
            let f: u8 = cols[0]
                .trim_start_matches('F')
                .parse()
                .map_err(|_| format!("not a finding number: {}", cols[0]))?;
            let plain = |s: &str| s.replace("**", "");
            v.subpoints.insert(
                (n.clone(), f, cols[1].clone()),
                (plain(&cols[5]), cols[4].clone()),
            );
            if !cols[6].is_empty() {
                v.findings.insert((n.clone(), f), plain(&cols[6]));
            }
        }
        Ok(v)
    }
}

/// `(a)` or `—`.
fn label(id: &str) -> String {
    if id.is_empty() {
        "—".into()
    } else {
        format!("({id})")
    }
}

/// The cells of a Markdown table row (`\|` is a literal bar).
fn split_row(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cur = String::new();
    let mut prev = '\0';
    for ch in line.trim().trim_start_matches('|').chars() {
        if ch == '|' && prev != '\\' {
            cells.push(cur.trim().to_string());
            cur.clear();
        } else {
            cur.push(ch);
        }
        prev = ch;
    }
    cells
}

/// One citation of a note.
#[derive(Clone, Debug, PartialEq)]
pub struct Tag {
    pub text: String,
    pub network: String,
    pub finding: u8,
    /// `None` for a finding's verdict.
    pub sub: Option<String>,
    pub margin: bool,
    pub claim: String,
}

/// The tags of a notes text; an error names a bracket that looks like a tag but is not one.
pub fn tags(notes: &str) -> Result<Vec<Tag>, String> {
    let mut out = Vec::new();
    let mut rest = notes;
    while let Some(i) = rest.find('[') {
        let after = &rest[i + 1..];
        let Some(j) = after.find(']') else { break };
        let inner = &after[..j];
        rest = &after[j + 1..];
        let looks = inner.contains(':')
            && inner.split(' ').any(|w| {
                w.len() > 1 && w.starts_with('F') && w[1..].chars().all(|c| c.is_ascii_digit())
            });
        if looks {
            out.push(parse_tag(inner).map_err(|e| format!("[{inner}]: {e}"))?);
        }
    }
    Ok(out)
}

fn parse_tag(inner: &str) -> Result<Tag, String> {
    let (head, claim) = inner.split_once(':').ok_or("no colon")?;
    let mut words = head.split_whitespace();
    let network = words.next().ok_or("no network")?.to_string();
    let f = words.next().ok_or("no finding")?;
    let finding: u8 = f
        .strip_prefix('F')
        .and_then(|n| n.parse().ok())
        .ok_or(format!(
            "`{f}` is not F<number> (a tag starts with the network)"
        ))?;
    let mut sub = None;
    let mut margin = false;
    for w in words {
        match w {
            "margin" => margin = true,
            s if (s.starts_with('(') && s.ends_with(')')) || s == "—" => {
                sub = Some(s.to_string())
            }
            other => return Err(format!("unexpected `{other}`")),
        }
    }
    if margin && sub.is_none() {
        return Err("a margin belongs to a sub-point".into());
    }
    Ok(Tag {
        text: format!("[{inner}]"),
        network,
        finding,
        sub,
        margin,
        claim: claim.trim().to_string(),
    })
}

/// The tags of `notes` that do not agree with `v`, with what the tables say; an error when
/// the notes cite nothing or hold a malformed tag.
pub fn check(notes: &str, v: &Verdicts) -> Result<Vec<String>, String> {
    let tags = tags(notes)?;
    if tags.is_empty() {
        return Err("the notes cite no table row".into());
    }
    let mut bad = Vec::new();
    for t in &tags {
        let found = match &t.sub {
            None => v.findings.get(&(t.network.clone(), t.finding)).cloned(),
            Some(s) => v
                .subpoints
                .get(&(t.network.clone(), t.finding, s.clone()))
                .map(|(status, margin)| {
                    if t.margin {
                        margin.clone()
                    } else {
                        status.clone()
                    }
                }),
        };
        match found {
            Some(f) if f == t.claim => {}
            Some(f) => bad.push(format!("{}: the table says `{f}`", t.text)),
            None => bad.push(format!("{}: no such row in the tables", t.text)),
        }
    }
    Ok(bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "x\n<!-- GENERATED by examples/paper_comparison.rs: do not edit by hand (the notes are in docs/paper_comparison_notes.md) -->\n## Findings: `net`\n\n| finding | sub-point |\n|---|---|\n| F12 | — | c | ρ = -0.5 (≤ -0.7) | -0.200 | **fails** | **not reproduced** | yes | same |\n| F21 | (a) | c \\| d | v | 0.010 | passes | reproduced | | |\n<!-- END OF GENERATED TEXT -->\n";

    #[test]
    fn tags_resolve_against_the_document() {
        let v = Verdicts::from_document(DOC).expect("parsed");
        let notes = "F12 fails here [net F12 —: fails], so [net F12: not reproduced]; \
                     [net F21 (a) margin: 0.010] and a [link](x).";
        assert_eq!(check(notes, &v).expect("tags"), Vec::<String>::new());
        let wrong = "[net F12 —: passes] [net F21 (b): passes] [net F21: reproduced]";
        let bad = check(wrong, &v).expect("tags");
        assert_eq!(bad.len(), 2, "{bad:?}");
        assert!(bad[0].contains("`fails`"));
        assert!(check("[F12 (a): fails]", &v).is_err());
        assert!(check("no tags", &v).is_err());
    }
}
